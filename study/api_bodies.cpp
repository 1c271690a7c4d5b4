#include "study/api_bodies.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "study/error.h"
#include "study/media.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

}  // namespace

json loadEnglishTexts(const std::string& web_dir, const StudyDefinition& def) {
  if (web_dir.empty()) return nullptr;
  std::ifstream in(fs::path(web_dir) / "text-en.json", std::ios::binary);
  if (!in) return nullptr;
  std::stringstream text;
  text << in.rdbuf();
  json texts = json::parse(text.str(), nullptr, false);
  if (texts.is_discarded() || !texts.is_object()) return nullptr;
  for (const auto& [lang, keys] : def.texts)
    for (const auto& [key, value] : keys) {
      if (!texts.contains(key) || !texts[key].is_string())
        throw StudyError(def.file, "<texts lang=\"" + lang + "\">: '" + key +
                                       "' is not a text of " + web_dir + "/text-en.json");
      if (lang == "en") texts[key] = value;
    }
  return texts;
}

std::string percentEncode(const std::string& v) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (const char c : v) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += c;
    } else {
      out += '%';
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

std::string ApiBodies::instruction(const std::string& dim, const std::string& dir) const {
  if (texts_en_.is_object() && texts_en_.contains("attention_instruction") &&
      texts_en_.contains("dimensions") && texts_en_["dimensions"].contains(dim)) {
    std::string t = texts_en_["attention_instruction"].get<std::string>();
    const json& d = texts_en_["dimensions"][dim];
    for (const auto& [key, value] :
         {std::pair<std::string, std::string>{"{answer}", d.value(dir, dir)},
          {"{dimension}", d.value("name", dim)}}) {
      const auto at = t.find(key);
      if (at != std::string::npos) t.replace(at, key.size(), value);
    }
    return t;
  }
  return "Attention check: for this pair, choose the dimension '" + dim + "' and the direction '" +
         dir + "'.";
}

std::string ApiBodies::rankingQuestion(const std::string& intent) const {
  std::string words = intent;
  std::string text = def_.rankingQuestion("en");
  if (texts_en_.is_object()) {
    const json& i = texts_en_.value("intents", json::object());
    if (i.is_object() && i.contains(intent) && i[intent].is_string())
      words = i[intent].get<std::string>();
    if (texts_en_.contains(kRankingQuestionKey) && texts_en_[kRankingQuestionKey].is_string())
      text = texts_en_[kRankingQuestionKey].get<std::string>();
  }
  const std::string ph = kIntentPlaceholder;
  for (auto at = text.find(ph); at != std::string::npos; at = text.find(ph, at + words.size()))
    text.replace(at, ph.size(), words);
  return text;
}

bool ApiBodies::examplesShown() const {
  return def_.examples && std::find(design_.blocks.begin(), design_.blocks.end(),
                                    "forced_choice") != design_.blocks.end();
}

json ApiBodies::answer(const ResponseRow& r) {
  json a{{"trial", r.trial_idx}, {"answered_at", r.answered_at}};
  if (r.dimension) a["dimension"] = *r.dimension;
  if (r.direction) a["direction"] = *r.direction;
  if (r.ranking) a["ranking"] = *r.ranking;
  return a;
}

json ApiBodies::done(const Participant& p) const {
  json j{{"done", true}, {"count", p.trials.size()}, {"questionnaire", p.questionnaire}};
  if (p.ended) {
    // Ended early: no completion code, no questionnaire.
    j["ended"] = *p.ended;
    j["attention_failed"] = p.attention_failed;
    j["max_attention_failures"] = def_.max_attention_failures;
    j["questionnaire_items"] = json::array();
    return j;
  }
  j["questionnaire_items"] = def_.questionnaire;
  if (!def_.completion_code.empty()) {
    j["completion_code"] = def_.completion_code;
    std::string url = def_.redirect;
    const auto at = url.find("CODE");
    if (at != std::string::npos) url.replace(at, 4, percentEncode(def_.completion_code));
    j["redirect"] = url;
  }
  return j;
}

json ApiBodies::trial(const Participant& p) const {
  const std::size_t i = p.current();
  if (i == p.trials.size() || p.ended) return done(p);
  const TrialState& t = p.trials[i];
  json clips = json::array();
  for (std::size_t k = 0; k < t.row.stimulus_ids.size(); ++k) {
    const SetEntry& e = set_.entry(t.row.stimulus_ids[k]);
    clips.push_back({{"position", k},
                     {"url", mediaUrl(e)},
                     {"duration", e.duration},
                     {"ended", static_cast<bool>(t.ended[k])}});
  }
  std::size_t practice = 0;
  for (const TrialState& s : p.trials) practice += s.row.kind == "practice" ? 1 : 0;
  json j{{"done", false},
         {"index", i},
         {"count", p.trials.size()},
         {"practice_count", practice},
         {"kind", t.row.kind},
         {"clips", clips},
         {"answerable", static_cast<bool>(t.opened_ms)}};
  if (t.row.intent) j["intent"] = *t.row.intent;
  if (t.row.kind == "ranking" && t.row.intent) j["question"] = rankingQuestion(*t.row.intent);
  if (t.row.kind == "attention") {
    j["instruction"] = instruction(*t.row.correct_dimension, *t.row.correct_direction);
    j["required"] = {{"dimension", *t.row.correct_dimension},
                     {"direction", *t.row.correct_direction}};
  }
  return j;
}

// One labelled example per dimension of the design: a pair, neutral clip first, with its
// dimension and direction. Drawn by the participant's seed among the pairs outside their list
// (the practice pairs and the other lists'), or among the list's own when no pair of that
// dimension lies outside it ("from_own_list": true then). None when the definition has them
// off (<forced-choice examples="false">).
json ApiBodies::examples(const Participant& p) const {
  if (!examplesShown()) return json{{"examples", json::array()}};
  const int list = static_cast<int>(p.session.list);
  std::map<std::string, std::vector<const ChoicePair*>> outside, own;
  for (const ChoicePair& c : design_.practice_pairs) outside[c.dimension].push_back(&c);
  for (std::size_t k = 0; k < design_.pairs.size(); ++k) {
    const ChoicePair& c = design_.pairs[k];
    (static_cast<int>(k % design_.lists) == list ? own : outside)[c.dimension].push_back(&c);
  }
  std::set<std::string> dims;
  for (const auto& [d, v] : outside) dims.insert(d);
  for (const auto& [d, v] : own) dims.insert(d);
  // A stream of its own (the seed's trial sequence is not disturbed).
  Rng rng(static_cast<std::uint64_t>(p.row.seed.value_or(0)) ^ 0x6578616d706c6573ULL);
  json out = json::array();
  for (const std::string& d : dims) {
    const bool spare = outside.count(d) != 0;
    const auto& from = spare ? outside.at(d) : own.at(d);
    const ChoicePair& c = *from[rng.below(from.size())];
    json clips = json::array();
    std::size_t k = 0;
    for (const std::string& id : {c.neutral, c.modified}) {
      const SetEntry& e = set_.entry(id);
      clips.push_back({{"position", k++}, {"url", mediaUrl(e)}, {"duration", e.duration}});
    }
    out.push_back({{"dimension", c.dimension},
                   {"direction", c.direction},
                   {"from_own_list", !spare},
                   {"clips", clips}});
  }
  return json{{"examples", out}};
}

json ApiBodies::study() const {
  return json{{"name", def_.name},
              {"texts", def_.texts},
              {"questionnaire_items", def_.questionnaire},
              {"blocks", design_.blocks},
              {"practice_trials", design_.practice_trials},
              {"attention_checks", design_.attention_checks},
              {"max_attention_failures", def_.max_attention_failures},
              {"examples", examplesShown()}};
}

}  // namespace gesturelab::study
