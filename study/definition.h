// A study definition (docs/formats.md section 17, docs/study-runner.md "Study definition"): the
// XML file that says which stimulus set a study shows, its blocks and their order, how the pairs
// are dealt into lists, the practice trials, the attention checks and how many failures end a
// session, whether the instructions show labelled examples, the texts (the ranking question among
// them), the questionnaire, the completion code and redirect, and how long an unfinished session
// holds its list slot. Without a file the runner uses defaultDefinition():
// the default study of the set, as before definitions existed.
//
// Reading checks the file alone (elements, attributes, numbers); checking it against the set
// (a block with no trials, more trials than pairs) happens when the design is built
// (randomise.h designFromDefinition), with the same FILE:LINE errors.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gesturelab::study {

// The questionnaire's items, in the order the page asks them (docs/study-runner.md).
inline constexpr const char* kQuestionnaireItems[] = {"age_range", "gender", "agent_experience"};
// How long an unfinished session keeps its list slot after its last activity (min) by default.
inline constexpr double kDefaultSlotHoldMinutes = 60;
// Failed attention checks that end a session by default (Prolific rejects only after two).
inline constexpr int kDefaultMaxAttentionFailures = 2;
inline constexpr int kMaxPracticeTrials = 20;
inline constexpr int kMaxAttentionChecks = 50;
inline constexpr double kMaxSlotHoldMinutes = 7 * 24 * 60;  // a week
inline constexpr const char* kDefaultRedirectUrl =
    "https://app.prolific.com/submissions/complete?cc=CODE";
// The ranking trial's question: the text key a definition may give (per language, in <texts>),
// the placeholder its text must contain (the trial's intent goes there), and the English text
// without one (the pages' text-en.json has the same).
inline constexpr const char* kRankingQuestionKey = "ranking_question";
inline constexpr const char* kIntentPlaceholder = "{intent}";
inline constexpr const char* kDefaultRankingQuestion =
    "Which performance looks most {intent}? Put the most {intent} one first.";

struct StudyDefinition {
  std::string file;  // the definition's path; empty for the default study
  int version = 1;
  std::string name = "default";
  // The built stimulus set: the <stimuli dir> resolved against the file's folder, or empty
  // (then the runner's --stimuli gives it).
  std::string stimuli_dir;
  // The blocks in the order they run: "forced_choice", "ranking"; either may be absent.
  std::vector<std::string> blocks = {"forced_choice", "ranking"};
  int lists = 1;              // balanced lists the forced-choice pairs are dealt into
  std::optional<int> trials;  // forced-choice trials per participant, when stated
  int practice_trials = 1;    // recorded as kind 'practice', before the first block
  std::optional<std::string> practice_utterance;  // its pairs are for practice only
  int attention_checks = 0;                       // spread through the forced-choice block
  int max_attention_failures = kDefaultMaxAttentionFailures;  // failures that end the session
  // Labelled examples in the instructions (GET /api/examples: one pair per dimension, from pairs
  // outside the participant's list): <forced-choice examples="true|false">, true by default.
  bool examples = true;
  // Text overrides per language: lang -> text-LANG.json key -> text. Empty: the page's own. A
  // kRankingQuestionKey text contains kIntentPlaceholder.
  std::map<std::string, std::map<std::string, std::string>> texts;
  std::vector<std::string> questionnaire = {"age_range", "gender", "agent_experience"};
  std::string completion_code;                 // empty: no code, no redirect
  std::string redirect = kDefaultRedirectUrl;  // CODE is replaced by the completion code
  double slot_hold_minutes = kDefaultSlotHoldMinutes;
  // Where each part was given (line numbers of the file; 0 when absent or default).
  int forced_choice_line = 0, ranking_line = 0, practice_line = 0, attention_line = 0;

  // The definition as canonical JSON (every resolved setting except the stimulus set's path):
  // its SHA-256 is what the study database records (runner_info.definition_sha256). Settings
  // added after databases were first recorded ("examples") appear only when they differ from
  // their default, so a definition that does not use them keeps its SHA-256.
  std::string canonicalJson() const;

  // The ranking question's text in language `lang`, {intent} unfilled: the definition's text of
  // that language, else kDefaultRankingQuestion.
  std::string rankingQuestion(const std::string& lang = "en") const;
};

// The default study: both blocks (forced choice first), `lists` lists, one practice trial, no
// attention checks, labelled examples, the page's texts, the whole questionnaire, the given
// completion code and redirect, kDefaultSlotHoldMinutes.
StudyDefinition defaultDefinition(int lists, const std::string& completion_code,
                                  const std::string& redirect);

// Which of the definition and the command line names the set a study shows: with `study_file`,
// exactly one of the definition's <stimuli dir> (`definition_stimuli_dir`) and --stimuli
// (`stimuli_dir`); without it (the default study), --stimuli. Throws StudyError (subject
// "--stimuli") otherwise. The server and the simulation both ask it.
void checkStudySet(const std::string& study_file, const std::string& definition_stimuli_dir,
                   const std::string& stimuli_dir);

// Reads and checks a definition file. Throws StudyError whose subject is "FILE:LINE" (the element
// or attribute at fault) for unknown elements or attributes, bad numbers, values out of range,
// a boolean other than true or false, a repeated element, an unreadable or malformed text file,
// a ranking question without {intent}.
StudyDefinition readDefinition(const std::string& path);
// The same from text (`file` names it in errors and is the base of relative paths).
StudyDefinition parseDefinition(const std::string& text, const std::string& file);

}  // namespace gesturelab::study
