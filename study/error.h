// The study layer's one error type: the study database (creating, opening, writing it) and the
// simulated participants. Like render::RenderError it carries what failed apart from why: the
// subject is the database file or the option ("--participants") that failed, the message says
// what was expected or what went wrong (SQLite's own message where it gave one).
#pragma once

#include <stdexcept>
#include <string>

namespace gesturelab::study {

class StudyError : public std::runtime_error {
 public:
  // An error with no particular subject.
  explicit StudyError(const std::string& message);
  // what() is "subject: message".
  StudyError(std::string subject, const std::string& message);

  // The file or option that failed; empty when there is none.
  const std::string& subject() const { return subject_; }
  // The message without the subject prefix.
  const std::string& message() const { return message_; }

 private:
  std::string subject_;
  std::string message_;
};

}  // namespace gesturelab::study
