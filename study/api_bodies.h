// The participant API's JSON bodies (docs/study-runner.md, "JSON API"), made from a participant's
// state and the study: the trial, the done and ended replies, the labelled examples, the study's
// description and a stored answer. Pure: no HTTP, no database, no lock (the server calls them
// under its own).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "study/definition.h"
#include "study/manifest.h"
#include "study/participants.h"
#include "study/randomise.h"

namespace gesturelab::study {

// The pages' English texts (WEB/text-en.json, when there are pages) with the definition's English
// texts over them, or null without pages or a readable object there; the definition's keys (of
// every language) must be texts the pages know (StudyError naming the definition otherwise).
nlohmann::json loadEnglishTexts(const std::string& web_dir, const StudyDefinition& def);

class ApiBodies {
 public:
  // Keeps references: the study outlives it. `texts_en` as loadEnglishTexts gives it.
  ApiBodies(const StudyDefinition& def, const StimulusSet& set, const StudyDesign& design,
            const nlohmann::json& texts_en)
      : def_(def), set_(set), design_(design), texts_en_(texts_en) {}

  // GET /api/trial: the first unanswered trial, or the done (or ended) reply.
  nlohmann::json trial(const Participant& p) const;
  // After the last answer: the count and questionnaire, the completion code and redirect; after
  // failed attention checks the ended reply (no code, no questionnaire).
  nlohmann::json done(const Participant& p) const;
  // GET /api/examples: one labelled pair per dimension, drawn by the participant's seed.
  nlohmann::json examples(const Participant& p) const;
  // GET /api/study: what the pages need before a session exists.
  nlohmann::json study() const;
  // A stored answer, as a 409 already_answered shows it.
  static nlohmann::json answer(const ResponseRow& r);

  // Whether the instructions show labelled examples: the definition says so and there is a
  // forced-choice block (whose pairs they are).
  bool examplesShown() const;
  // The attention check's instruction in plain words (text-en.json's attention_instruction with
  // the answer the check asks for), or a plain fallback without the page's texts.
  std::string instruction(const std::string& dim, const std::string& dir) const;
  // The ranking trial's question in English: the page's ranking_question (text-en.json with the
  // definition's English texts over it; without pages the definition's or
  // kDefaultRankingQuestion) with the intent's words (text-en's intents, else its name) in place
  // of every {intent}.
  std::string rankingQuestion(const std::string& intent) const;

 private:
  const StudyDefinition& def_;
  const StimulusSet& set_;
  const StudyDesign& design_;
  const nlohmann::json& texts_en_;
};

// `v` with every byte but [A-Za-z0-9-_.~] percent-encoded (upper-case hex).
std::string percentEncode(const std::string& v);

}  // namespace gesturelab::study
