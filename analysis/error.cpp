#include "analysis/error.h"

#include <utility>

namespace gesturelab::analysis {

AnalysisError::AnalysisError(const std::string& message)
    : std::runtime_error(message), message_(message) {}

AnalysisError::AnalysisError(std::string subject, const std::string& message)
    : std::runtime_error(subject + ": " + message),
      subject_(std::move(subject)),
      message_(message) {}

}  // namespace gesturelab::analysis
