// report.md: the analysis as Markdown (docs/formats.md section 16, "report.md").
#pragma once

#include <string>

#include "analysis/study_data.h"
#include "analysis/tables.h"

namespace gesturelab::analysis {

std::string markdownReport(const StudyData& data, const Analysis& analysis);

}  // namespace gesturelab::analysis
