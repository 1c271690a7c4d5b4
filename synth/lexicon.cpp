// The gesture lexicon (docs/gesture-language.md, "The lexicon"): functions.xml maps APML
// communicative-function tags to gesture prototypes; each prototype is a .gesture file beside it.
#include "synth/lexicon.h"

#include <filesystem>
#include <string_view>

#include "synth/file_io.h"
#include "synth/xml_reader.h"

namespace gesturelab::synth {

namespace {

// Gesture names become file names: keep them to a safe alphabet.
bool validName(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

Lexicon Lexicon::load(const std::string& dir) {
  const std::string file = dir + "/functions.xml";
  const std::string text = readFile(file, "lexicon file");

  const XmlDocument xml(text, file);
  const pugi::xml_node root = xml.document().document_element();
  if (std::string_view(root.name()) != "lexicon")
    throw SynthError(xml.locOf(root), "unexpected root element <" + std::string(root.name()) +
                                          "> (expected <lexicon>)");

  Lexicon lex;
  std::string rest_name = "rest";
  for (pugi::xml_attribute a : root.attributes()) {
    std::string_view n = a.name();
    if (n == "rest") {
      rest_name = a.value();
      if (!validName(rest_name))
        throw SynthError(xml.locOf(root), "bad rest gesture name '" + rest_name +
                                              "' (expected letters, digits, '_' or '-')");
    } else {
      throw SynthError(xml.locOf(root),
                       "unknown attribute '" + std::string(n) + "' on <lexicon> (expected rest)");
    }
  }

  for (pugi::xml_node n : root.children()) {
    if (isTextNode(n))
      throw SynthError(xml.locOf(n),
                       "unexpected text in <lexicon> (expected <rule .../> elements)");
    if (n.type() != pugi::node_element) continue;  // processing instructions etc.
    if (std::string_view(n.name()) != "rule")
      throw SynthError(xml.locOf(n), "unknown element <" + std::string(n.name()) +
                                         "> in <lexicon> (expected <rule>)");
    LexiconRule rule;
    rule.loc = xml.locOf(n);
    bool has_element = false, has_gesture = false, has_value = false;
    for (pugi::xml_attribute a : n.attributes()) {
      std::string_view an = a.name();
      if (an == "element") {
        rule.element = a.value();
        has_element = true;
      } else if (an == "attr") {
        rule.attr = a.value();
      } else if (an == "value") {
        rule.value = a.value();
        has_value = true;
      } else if (an == "gesture") {
        rule.gesture = a.value();
        has_gesture = true;
      } else {
        throw SynthError(rule.loc, "unknown attribute '" + std::string(an) +
                                       "' on <rule> (expected element, attr, value or gesture)");
      }
    }
    if (!has_element || rule.element.empty())
      throw SynthError(rule.loc,
                       "<rule> without an element attribute (expected element=\"emphasis\" "
                       "or another APML element name)");
    if (!has_gesture)
      throw SynthError(rule.loc,
                       "<rule> without a gesture attribute (expected gesture=\"<name>\", "
                       "naming <name>.gesture in " +
                           dir + ")");
    if (!validName(rule.gesture))
      throw SynthError(rule.loc, "bad gesture name '" + rule.gesture +
                                     "' (expected letters, digits, '_' or '-')");
    if (has_value && rule.attr.empty())
      throw SynthError(rule.loc,
                       "<rule> with a value but no attr (expected attr=\"...\" naming the "
                       "APML attribute the value belongs to)");
    if (n.first_child())
      throw SynthError(rule.loc, "<rule> has content (expected an empty element <rule .../>)");
    if (rule.gesture == rest_name)
      throw SynthError(rule.loc, "<rule> names the rest gesture '" + rest_name +
                                     "' (expected a gesture with a stroke)");
    lex.rules_.push_back(std::move(rule));
  }

  // The prototypes, each once, in rule order.
  for (const LexiconRule& rule : lex.rules_) {
    if (lex.prototypes_.count(rule.gesture)) continue;
    const std::string path = dir + "/" + rule.gesture + ".gesture";
    if (!std::filesystem::is_regular_file(path))
      throw SynthError(rule.loc, "rule names gesture '" + rule.gesture + "' but its file '" + path +
                                     "' does not exist");
    GesturePrototype g = loadGesture(path);
    if (g.name != rule.gesture)
      throw SynthError(g.loc, "file declares GESTURE " + g.name + " (expected " + rule.gesture +
                                  ", the file's name)");
    if (g.isRest())
      throw SynthError(g.loc, "gesture '" + g.name +
                                  "' has only rest frames (expected a gesture with a stroke_end)");
    lex.prototypes_.emplace(rule.gesture, std::move(g));
  }

  const std::string rest_path = dir + "/" + rest_name + ".gesture";
  if (!std::filesystem::is_regular_file(rest_path))
    throw SynthError(xml.locOf(root), "rest gesture file '" + rest_path + "' does not exist");
  lex.rest_ = loadGesture(rest_path);
  if (lex.rest_.name != rest_name)
    throw SynthError(lex.rest_.loc, "file declares GESTURE " + lex.rest_.name + " (expected " +
                                        rest_name + ", the file's name)");
  if (!lex.rest_.isRest())
    throw SynthError(lex.rest_.loc, "rest gesture '" + rest_name +
                                        "' has non-rest frames (expected only FRAMETYPE rest)");
  return lex;
}

const GesturePrototype* Lexicon::match(const ApmlTag& tag) const {
  for (const LexiconRule& rule : rules_) {
    if (rule.element != tag.element) continue;
    if (!rule.attr.empty()) {
      auto it = tag.attrs.find(rule.attr);
      if (it == tag.attrs.end()) continue;
      if (!rule.value.empty() && it->second != rule.value) continue;
    }
    return find(rule.gesture);
  }
  return nullptr;
}

const GesturePrototype* Lexicon::find(const std::string& name) const {
  if (auto it = prototypes_.find(name); it != prototypes_.end()) return &it->second;
  if (!rest_.frames.empty() && rest_.name == name) return &rest_;
  return nullptr;
}

}  // namespace gesturelab::synth
