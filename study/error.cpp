#include "study/error.h"

#include <utility>

namespace gesturelab::study {

StudyError::StudyError(const std::string& message)
    : std::runtime_error(message), message_(message) {}

StudyError::StudyError(std::string subject, const std::string& message)
    : std::runtime_error(subject + ": " + message),
      subject_(std::move(subject)),
      message_(message) {}

}  // namespace gesturelab::study
