#include "render/error.h"

#include <utility>

namespace gesturelab::render {

RenderError::RenderError(const std::string& message)
    : std::runtime_error(message), message_(message) {}

RenderError::RenderError(std::string subject, const std::string& message)
    : std::runtime_error(subject.empty() ? message : subject + ": " + message),
      subject_(std::move(subject)),
      message_(message) {}

}  // namespace gesturelab::render
