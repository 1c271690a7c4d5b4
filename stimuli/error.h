// The stimulus layer's one error type: what failed (a file with its line where known, an option,
// a stimulus id) and why. The layers below (synth::SynthError, render::RenderError,
// base::FileError) are translated to it where the stimulus code calls them.
#pragma once

#include <stdexcept>
#include <string>

namespace gesturelab::stimuli {

class StimuliError : public std::runtime_error {
 public:
  // what() is "SUBJECT: MESSAGE", or MESSAGE alone for an empty subject.
  StimuliError(std::string subject, const std::string& message);
  // A located error: what() is "FILE:LINE: MESSAGE" (":LINE" left out when line is 0).
  StimuliError(std::string file, int line, const std::string& message);

  const std::string& subject() const { return subject_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string subject_;
  int line_ = 0;
  std::string message_;
};

}  // namespace gesturelab::stimuli
