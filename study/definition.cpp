// Study definition reader (docs/formats.md section 17). Every check names the file and line of
// the element or attribute at fault; lines come from pugixml's byte offsets (offset_debug).
#include "study/definition.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include "study/error.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;

bool validKey(const std::string& k) {
  if (k.empty() || k.size() > 64) return false;
  return std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

bool validLang(const std::string& l) {
  return l.size() >= 2 && l.size() <= 8 &&
         std::all_of(l.begin(), l.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '-'; });
}

// The code may go into a URL and onto the page: printable ASCII without spaces or quotes.
bool validCode(const std::string& c) {
  if (c.empty() || c.size() > 64) return false;
  return std::all_of(c.begin(), c.end(), [](char ch) {
    return (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
           ch == '_' || ch == '-';
  });
}

// A text that the page fills in keeps its placeholder: the ranking question names the trial's
// intent, which a participant cannot rank by otherwise.
bool placeholdersKept(const std::string& key, const std::string& text) {
  return key != kRankingQuestionKey || text.find(kIntentPlaceholder) != std::string::npos;
}

class Parser {
 public:
  Parser(const std::string& text, std::string file) : text_(text), file_(std::move(file)) {}

  StudyDefinition parse() {
    const pugi::xml_parse_result ok =
        doc_.load_buffer(text_.data(), text_.size(), pugi::parse_default);
    if (!ok) fail(lineAt(static_cast<std::size_t>(ok.offset)), ok.description());
    const pugi::xml_node root = doc_.document_element();
    if (std::string(root.name()) != "study")
      fail(root, "the root element is <" + std::string(root.name()) + ">, not <study>");
    StudyDefinition d;
    d.file = file_;
    d.blocks.clear();
    d.practice_trials = 0;
    attributes(root, {"version", "name"});
    if (root.attribute("version")) {
      d.version = integer(root.attribute("version"), 1, 1, 1);
    }
    if (root.attribute("name")) {
      d.name = root.attribute("name").value();
      if (!validCode(d.name))
        fail(root.attribute("name"), "name: letters, digits, '_' and '-' only (1..64)");
    }
    std::set<std::string> seen;
    for (pugi::xml_node n : root.children()) {
      if (n.type() == pugi::node_pcdata || n.type() == pugi::node_cdata) {
        if (std::string(n.value()).find_first_not_of(" \t\r\n") != std::string::npos)
          fail(n, "text outside an element");
        continue;
      }
      if (n.type() != pugi::node_element) continue;
      const std::string name = n.name();
      if (name != "texts" && !seen.insert(name).second) fail(n, "<" + name + "> given twice");
      if (name == "stimuli") {
        attributes(n, {"dir"});
        const std::string dir = required(n, "dir");
        const fs::path p(dir);
        d.stimuli_dir =
            p.is_absolute() ? dir : (fs::path(file_).parent_path() / p).lexically_normal().string();
        if (d.stimuli_dir.empty()) d.stimuli_dir = ".";
      } else if (name == "practice") {
        attributes(n, {"trials", "utterance"});
        d.practice_line = line(n);
        d.practice_trials = integer(n.attribute("trials"), 0, kMaxPracticeTrials, 1);
        if (n.attribute("utterance")) d.practice_utterance = required(n, "utterance");
      } else if (name == "forced-choice") {
        attributes(n, {"lists", "trials", "examples"});
        d.forced_choice_line = line(n);
        d.blocks.push_back("forced_choice");
        d.lists = integer(n.attribute("lists"), 1, 64, 1);
        d.examples = boolean(n.attribute("examples"), true);
        if (n.attribute("trials")) d.trials = integer(n.attribute("trials"), 1, 100000, 1);
        for (pugi::xml_node c : n.children()) {
          if (c.type() != pugi::node_element) continue;
          if (std::string(c.name()) != "attention-checks")
            fail(c, "unknown element <" + std::string(c.name()) +
                        "> in <forced-choice> (allowed: <attention-checks>)");
          if (d.attention_line != 0) fail(c, "<attention-checks> given twice");
          attributes(c, {"count", "max-failures"});
          d.attention_line = line(c);
          if (!c.attribute("count")) fail(c, "<attention-checks> needs count");
          d.attention_checks = integer(c.attribute("count"), 1, kMaxAttentionChecks, 0);
          d.max_attention_failures = integer(c.attribute("max-failures"), 1, kMaxAttentionChecks,
                                             kDefaultMaxAttentionFailures);
        }
      } else if (name == "ranking") {
        attributes(n, {});
        noChildren(n);
        d.ranking_line = line(n);
        d.blocks.push_back("ranking");
      } else if (name == "texts") {
        texts(n, d);
      } else if (name == "questionnaire") {
        attributes(n, {"enabled", "items"});
        const bool enabled = boolean(n.attribute("enabled"), true);
        if (const pugi::xml_attribute a = n.attribute("items")) {
          if (!enabled) fail(a, "items of a questionnaire that is not enabled");
          d.questionnaire.clear();
          std::istringstream words(a.value());
          for (std::string w; words >> w;) {
            if (std::find(std::begin(kQuestionnaireItems), std::end(kQuestionnaireItems), w) ==
                std::end(kQuestionnaireItems))
              fail(a, "items: '" + w + "' is not one of age_range, gender, agent_experience");
            if (std::find(d.questionnaire.begin(), d.questionnaire.end(), w) !=
                d.questionnaire.end())
              fail(a, "items: '" + w + "' listed twice");
            d.questionnaire.push_back(w);
          }
          if (d.questionnaire.empty()) fail(a, "items: empty (use enabled=\"false\")");
        }
        if (!enabled) d.questionnaire.clear();
      } else if (name == "completion") {
        attributes(n, {"code", "redirect"});
        d.completion_code = required(n, "code");
        if (!validCode(d.completion_code))
          fail(n.attribute("code"), "code: letters, digits, '_' and '-' only (1..64)");
        if (n.attribute("redirect")) {
          d.redirect = required(n, "redirect");
          if (d.redirect.rfind("https://", 0) != 0 && d.redirect.rfind("http://", 0) != 0)
            fail(n.attribute("redirect"), "redirect: not an http:// or https:// URL");
        }
      } else if (name == "slot-hold") {
        attributes(n, {"minutes"});
        if (!n.attribute("minutes")) fail(n, "<slot-hold> needs minutes");
        d.slot_hold_minutes = number(n.attribute("minutes"), 0, kMaxSlotHoldMinutes);
      } else {
        fail(n, "unknown element <" + name +
                    "> (allowed: stimuli, practice, forced-choice, ranking, texts, "
                    "questionnaire, completion, slot-hold)");
      }
    }
    if (d.blocks.empty()) fail(root, "no <forced-choice> and no <ranking> block: nothing to ask");
    if (d.forced_choice_line == 0 && d.practice_line != 0 && d.practice_trials > 0)
      fail(d.practice_line, "practice trials need a <forced-choice> block (they are pairs)");
    if (d.practice_line == 0 && d.forced_choice_line != 0) d.practice_trials = 1;
    return d;
  }

 private:
  const std::string& text_;
  std::string file_;
  pugi::xml_document doc_;

  int lineAt(std::size_t offset) const {
    offset = std::min(offset, text_.size());
    return 1 + static_cast<int>(std::count(text_.begin(), text_.begin() + offset, '\n'));
  }
  // An element's line is its name's; a text's, its first character that is not white space.
  int line(pugi::xml_node n) const {
    if (n.offset_debug() < 0) return 0;
    auto at = static_cast<std::size_t>(n.offset_debug());
    if (n.type() == pugi::node_pcdata) {
      const auto first = text_.find_first_not_of(" \t\r\n", at);
      if (first != std::string::npos) at = first;
    }
    return lineAt(at);
  }
  // pugixml keeps no offset for attributes: the line of the attribute's name in its element.
  // The line of attribute `a` of `owner`; `occurrence` 2: of its second writing.
  int line(pugi::xml_attribute a, pugi::xml_node owner, int occurrence = 1) const {
    const int start = line(owner);
    if (owner.offset_debug() < 0) return start;
    const auto from = static_cast<std::size_t>(owner.offset_debug());
    const auto end = text_.find('>', from);
    const std::string name = std::string(a.name()) + "=";
    auto at = text_.find(name, from);
    for (int k = 1; k < occurrence && at != std::string::npos; ++k) at = text_.find(name, at + 1);
    if (at == std::string::npos || at > end) return start;
    return lineAt(at);
  }
  [[noreturn]] void fail(int at, const std::string& message) const {
    throw StudyError(file_ + ":" + std::to_string(at), message);
  }
  [[noreturn]] void fail(pugi::xml_node n, const std::string& message) const {
    fail(line(n), message);
  }
  [[noreturn]] void fail(pugi::xml_attribute a, const std::string& message) const {
    // The owner is found through the document (pugixml attributes do not know their element).
    fail(line(a, ownerOf(a)), message);
  }
  pugi::xml_node ownerOf(pugi::xml_attribute a) const {
    const pugi::xml_node n = doc_.find_node([&](pugi::xml_node x) {
      for (pugi::xml_attribute b : x.attributes())
        if (b == a) return true;
      return false;
    });
    return n;
  }

  // Every element's attributes: each one known, and none written twice (XML forbids it, and
  // pugixml would keep both and read the first).
  void attributes(pugi::xml_node n, std::initializer_list<std::string_view> allowed) {
    std::vector<std::string_view> seen;
    for (pugi::xml_attribute a : n.attributes()) {
      if (std::find(seen.begin(), seen.end(), std::string_view(a.name())) != seen.end())
        fail(line(a, n, 2), "duplicate attribute '" + std::string(a.name()) + "' on <" +
                                std::string(n.name()) + ">");
      seen.emplace_back(a.name());
    }
    for (pugi::xml_attribute a : n.attributes())
      if (std::find(allowed.begin(), allowed.end(), std::string_view(a.name())) == allowed.end()) {
        std::string list;
        for (const std::string_view s : allowed)
          list += (list.empty() ? "" : ", ") + std::string(s);
        fail(line(a, n), "unknown attribute '" + std::string(a.name()) + "' of <" +
                             std::string(n.name()) + ">" +
                             (list.empty() ? " (it has none)" : " (allowed: " + list + ")"));
      }
  }
  void noChildren(pugi::xml_node n) {
    for (pugi::xml_node c : n.children())
      if (c.type() == pugi::node_element ||
          std::string(c.value()).find_first_not_of(" \t\r\n") != std::string::npos)
        fail(c.type() == pugi::node_element ? c : n,
             "<" + std::string(n.name()) + "> has no content");
  }
  std::string required(pugi::xml_node n, const char* attr) {
    const pugi::xml_attribute a = n.attribute(attr);
    if (!a) fail(n, "<" + std::string(n.name()) + "> needs " + attr);
    const std::string v = a.value();
    if (v.empty()) fail(line(a, n), std::string(attr) + ": empty");
    return v;
  }
  int integer(pugi::xml_attribute a, int lo, int hi, int fallback) {
    if (!a) return fallback;
    const std::string v = a.value();
    char* end = nullptr;
    errno = 0;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || errno != 0 || v.find_first_of(" \t+") != std::string::npos)
      fail(a, std::string(a.name()) + ": '" + v + "' is not an integer");
    if (x < lo || x > hi)
      fail(a, std::string(a.name()) + ": " + v + " is outside " + std::to_string(lo) + ".." +
                  std::to_string(hi));
    return static_cast<int>(x);
  }
  bool boolean(pugi::xml_attribute a, bool fallback) {
    if (!a) return fallback;
    const std::string v = a.value();
    if (v != "true" && v != "false")
      fail(a, std::string(a.name()) + ": 'true' or 'false', not '" + v + "'");
    return v == "true";
  }
  double number(pugi::xml_attribute a, double lo, double hi) {
    const std::string v = a.value();
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || errno != 0 || !std::isfinite(x) ||
        v.find_first_of(" \t") != std::string::npos)
      fail(a, std::string(a.name()) + ": '" + v + "' is not a number");
    if (x < lo || x > hi) {
      std::ostringstream s;
      s << a.name() << ": " << v << " is outside " << lo << ".." << hi;
      fail(a, s.str());
    }
    return x;
  }

  // <texts lang="en" file="F.json"/> or <texts lang="en"><text key="K">…</text>…</texts>.
  void texts(pugi::xml_node n, StudyDefinition& d) {
    attributes(n, {"lang", "file"});
    const std::string lang = n.attribute("lang") ? required(n, "lang") : "en";
    if (!validLang(lang)) fail(n.attribute("lang"), "lang: '" + lang + "' is not a language tag");
    std::map<std::string, std::string>& out = d.texts[lang];
    if (const pugi::xml_attribute a = n.attribute("file")) {
      const fs::path p = fs::path(file_).parent_path() / a.value();
      std::ifstream in(p, std::ios::binary);
      if (!in) fail(a, "file: cannot read '" + p.string() + "'");
      std::stringstream s;
      s << in.rdbuf();
      const nlohmann::json j = nlohmann::json::parse(s.str(), nullptr, false);
      if (j.is_discarded() || !j.is_object())
        fail(a, "file: '" + p.string() + "' is not one JSON object");
      for (const auto& [k, v] : j.items()) {
        if (!validKey(k) || !v.is_string())
          fail(a, "file: '" + p.string() + "': key '" + k +
                      "' is not a text key ([a-z0-9_]) with a string value");
        out[k] = v.get<std::string>();
        if (!placeholdersKept(k, out[k]))
          fail(a, "file: '" + p.string() + "': key '" + k + "' has no " + kIntentPlaceholder +
                      " (the ranking trial's intent goes there)");
      }
    }
    for (pugi::xml_node c : n.children()) {
      if (c.type() != pugi::node_element) {
        if (std::string(c.value()).find_first_not_of(" \t\r\n") != std::string::npos)
          fail(c, "text outside <text>");
        continue;
      }
      if (std::string(c.name()) != "text")
        fail(c, "unknown element <" + std::string(c.name()) + "> in <texts> (allowed: <text>)");
      attributes(c, {"key"});
      const std::string key = required(c, "key");
      if (!validKey(key)) fail(c, "key: '" + key + "' is not a text key ([a-z0-9_])");
      if (out.count(key) != 0 && !n.attribute("file"))
        fail(c, "key '" + key + "' given twice for language '" + lang + "'");
      std::string value = c.child_value();
      const auto b = value.find_first_not_of(" \t\r\n");
      const auto e = value.find_last_not_of(" \t\r\n");
      value = b == std::string::npos ? "" : value.substr(b, e - b + 1);
      if (value.empty()) fail(c, "text '" + key + "' is empty");
      if (!placeholdersKept(key, value))
        fail(c, "text key '" + key + "' has no " + kIntentPlaceholder +
                    " (the ranking trial's intent goes there)");
      out[key] = value;
    }
  }
};

}  // namespace

std::string StudyDefinition::canonicalJson() const {
  nlohmann::json j{{"version", version},
                   {"name", name},
                   {"blocks", blocks},
                   {"lists", lists},
                   {"trials", trials ? nlohmann::json(*trials) : nlohmann::json(nullptr)},
                   {"practice_trials", practice_trials},
                   {"practice_utterance", practice_utterance ? nlohmann::json(*practice_utterance)
                                                             : nlohmann::json(nullptr)},
                   {"attention_checks", attention_checks},
                   {"max_attention_failures", max_attention_failures},
                   {"texts", texts},
                   {"questionnaire", questionnaire},
                   {"completion_code", completion_code},
                   {"redirect", redirect},
                   {"slot_hold_minutes", slot_hold_minutes}};
  if (!examples) j["examples"] = false;
  return j.dump();
}

std::string StudyDefinition::rankingQuestion(const std::string& lang) const {
  if (const auto l = texts.find(lang); l != texts.end())
    if (const auto k = l->second.find(kRankingQuestionKey); k != l->second.end()) return k->second;
  return kDefaultRankingQuestion;
}

void checkStudySet(const std::string& study_file, const std::string& definition_stimuli_dir,
                   const std::string& stimuli_dir) {
  if (study_file.empty()) {
    if (stimuli_dir.empty())
      throw StudyError("--stimuli", "required without a study definition (--study)");
    return;
  }
  if (!definition_stimuli_dir.empty() && !stimuli_dir.empty())
    throw StudyError("--stimuli", "the study definition " + study_file +
                                      " names its set (<stimuli dir>); leave --stimuli out or "
                                      "remove <stimuli> from the definition");
  if (definition_stimuli_dir.empty() && stimuli_dir.empty())
    throw StudyError("--stimuli", "the study definition " + study_file +
                                      " names no set (<stimuli dir>): give --stimuli");
}

StudyDefinition defaultDefinition(int lists, const std::string& completion_code,
                                  const std::string& redirect) {
  StudyDefinition d;
  d.lists = lists;
  d.completion_code = completion_code;
  d.redirect = redirect;
  return d;
}

StudyDefinition parseDefinition(const std::string& text, const std::string& file) {
  return Parser(text, file).parse();
}

StudyDefinition readDefinition(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StudyError(path, "cannot read the study definition");
  std::stringstream s;
  s << in.rdbuf();
  return parseDefinition(s.str(), path);
}

}  // namespace gesturelab::study
