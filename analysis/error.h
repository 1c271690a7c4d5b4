// The analysis module's one error type (docs/design.md, "Errors").
#pragma once

#include <stdexcept>
#include <string>

namespace gesturelab::analysis {

// Thrown by every public function of the analysis module: a precondition of a statistic that
// the caller broke (mismatched sizes, a count out of range, a confidence level outside (0, 1)),
// or, in the database and report layers, a file, table or column that is missing or malformed.
class AnalysisError : public std::runtime_error {
 public:
  // An error with no particular subject.
  explicit AnalysisError(const std::string& message);
  // what() is "subject: message".
  AnalysisError(std::string subject, const std::string& message);

  // The function, file, table or field that failed; empty when there is none.
  const std::string& subject() const { return subject_; }
  // The message without the subject prefix.
  const std::string& message() const { return message_; }

 private:
  std::string subject_;
  std::string message_;
};

}  // namespace gesturelab::analysis
