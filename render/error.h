// The render layer's one error type: GL context and framebuffer failures, invalid render or
// encode options, video, image and font input/output. Like synth::SynthError it carries what
// failed apart from why: the subject is the file path, the option ("encode option fps",
// "--size") or the component ("OSMesa", "EGL", "shader") that failed, the message says what was
// expected or what went wrong.
#pragma once

#include <stdexcept>
#include <string>

namespace gesturelab::render {

class RenderError : public std::runtime_error {
 public:
  // An error with no particular subject.
  explicit RenderError(const std::string& message);
  // what() is "subject: message".
  RenderError(std::string subject, const std::string& message);

  // The file, option or component that failed; empty when there is none.
  const std::string& subject() const { return subject_; }
  // The message without the subject prefix.
  const std::string& message() const { return message_; }

 private:
  std::string subject_;
  std::string message_;
};

}  // namespace gesturelab::render
