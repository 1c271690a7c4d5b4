#include "stimuli/error.h"

#include <utility>

namespace gesturelab::stimuli {

namespace {

std::string compose(const std::string& subject, int line, const std::string& message) {
  if (subject.empty()) return message;
  return subject + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message;
}

}  // namespace

StimuliError::StimuliError(std::string subject, const std::string& message)
    : std::runtime_error(compose(subject, 0, message)),
      subject_(std::move(subject)),
      message_(message) {}

StimuliError::StimuliError(std::string file, int line, const std::string& message)
    : std::runtime_error(compose(file, line, message)),
      subject_(std::move(file)),
      line_(line),
      message_(message) {}

}  // namespace gesturelab::stimuli
