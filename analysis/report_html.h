// report.html: the analysis as one self-contained HTML page (docs/formats.md section 16): inline
// CSS, inline SVG charts (recognition with intervals against chance and the paper's figures, the
// confusion heat map, mean ranks, Plackett-Luce worths), no scripts, no external resources.
#pragma once

#include <string>

#include "analysis/study_data.h"
#include "analysis/tables.h"

namespace gesturelab::analysis {

std::string htmlReport(const StudyData& data, const Analysis& analysis);

}  // namespace gesturelab::analysis
