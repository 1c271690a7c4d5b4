// APML reader (paper §5.1, Fig. 2). The document is parsed by XmlDocument (xml_reader.h), so
// every element, attribute and text node maps back to the line:column of the original text.
#include "synth/apml.h"

#include <algorithm>
#include <array>
#include <utility>

#include "synth/xml_reader.h"

namespace gesturelab::synth {

std::string Apml::text() const {
  std::string out;
  for (const auto& word : words) {
    if (!out.empty()) out += ' ';
    out += word;
  }
  return out;
}

namespace {

constexpr std::array<std::string_view, 6> kKnownElements = {"apml",  "performative", "theme",
                                                            "rheme", "emphasis",     "boundary"};

std::string knownElementList() {
  std::string out;
  for (auto name : kKnownElements) {
    if (!out.empty()) out += ", ";
    out += "<" + std::string(name) + ">";
  }
  return out;
}

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

bool isBlank(std::string_view s) { return std::all_of(s.begin(), s.end(), isSpace); }

// Splits on whitespace; returns (offset in s, token) pairs.
std::vector<std::pair<std::size_t, std::string_view>> splitWords(std::string_view s) {
  std::vector<std::pair<std::size_t, std::string_view>> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isSpace(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !isSpace(s[i])) ++i;
    if (i > start) out.emplace_back(start, s.substr(start, i - start));
  }
  return out;
}

class ApmlReader {
 public:
  ApmlReader(std::string_view text, const std::string& file)
      : xml_(text, file, "empty document: expected an APML element (" + knownElementList() + ")") {
    apml_.file = file;
  }

  Apml read() {
    pugi::xml_node root;
    for (pugi::xml_node child : xml_.document().children()) {
      if (child.type() == pugi::node_element) {
        if (root) {
          throw SynthError(xml_.locOf(child),
                           "more than one root element; wrap several performatives in <apml>");
        }
        root = child;
      } else if (isTextNode(child)) {
        if (!isBlank(child.value()))
          throw SynthError(xml_.locOf(child), "text outside the root element");
      }
    }
    visit(root, 0, true);
    if (apml_.words.empty()) {
      throw SynthError(xml_.locOf(root),
                       "the utterance has no words: expected text to speak inside <" +
                           std::string(root.name()) + ">");
    }
    return std::move(apml_);
  }

 private:
  void visitChildren(pugi::xml_node el, int child_depth) {
    for (pugi::xml_node child : el.children()) {
      switch (child.type()) {
        case pugi::node_element:
          visit(child, child_depth, false);
          break;
        case pugi::node_pcdata:
        case pugi::node_cdata:
          addWords(child);
          break;
        default:  // comments, processing instructions
          break;
      }
    }
  }

  void visit(pugi::xml_node el, int depth, bool is_root) {
    const std::string name = el.name();
    if (name == "apml") {
      // The optional wrapper: not a communicative function, so it is no tag and adds no depth.
      if (!is_root) throw SynthError(xml_.locOf(el), "<apml> may only be the root element");
      visitChildren(el, depth);
      return;
    }
    if (name == "boundary") {
      visitBoundary(el);
      return;
    }
    if (std::find(kKnownElements.begin(), kKnownElements.end(), name) == kKnownElements.end()) {
      throw SynthError(xml_.locOf(el),
                       "unknown element <" + name + ">; expected one of " + knownElementList());
    }

    ApmlTag tag;
    tag.element = name;
    tag.depth = depth;
    tag.loc = xml_.locOf(el);
    for (pugi::xml_attribute attr : el.attributes()) tag.attrs[attr.name()] = attr.value();
    if (pugi::xml_attribute attr = el.attribute("intensity")) {
      // docs/design.md, OAC filter: intensity in [0,1]; a tag without one has 0.5.
      const std::optional<double> value = parseNumber(attr.value());
      if (!value || *value < 0.0 || *value > 1.0) {
        throw SynthError(xml_.locOf(attr), "intensity must be a number in [0,1], got \"" +
                                               std::string(attr.value()) + "\"");
      }
      tag.intensity = *value;
      tag.has_intensity = true;
    }
    tag.first_word = static_cast<int>(apml_.words.size());
    const std::size_t index = apml_.tags.size();
    apml_.tags.push_back(std::move(tag));  // start-tag order; the span is closed below

    visitChildren(el, depth + 1);

    ApmlTag& done = apml_.tags[index];
    done.last_word = static_cast<int>(apml_.words.size()) - 1;
    if (done.element == "emphasis" && done.last_word < done.first_word) {
      throw SynthError(done.loc, "<emphasis> contains no words; it must enclose the accented word");
    }
  }

  void visitBoundary(pugi::xml_node el) {
    for (pugi::xml_node child : el.children()) {
      if (child.type() == pugi::node_element || (isTextNode(child) && !isBlank(child.value()))) {
        throw SynthError(xml_.locOf(child),
                         "<boundary> must be empty (write <boundary type=\"LH\"/>)");
      }
    }
    ApmlBoundary boundary;
    boundary.type = el.attribute("type").value();
    if (boundary.type.empty()) {
      throw SynthError(xml_.locOf(el), "<boundary> needs a type attribute (e.g. type=\"LH\")");
    }
    boundary.after_word = static_cast<int>(apml_.words.size()) - 1;
    boundary.loc = xml_.locOf(el);
    apml_.boundaries.push_back(std::move(boundary));
  }

  void addWords(pugi::xml_node node) {
    const std::string_view value = node.value();  // decoded text (entities, line ends)
    const auto words = splitWords(value);
    if (words.empty()) return;
    // Word positions come from the raw text in the original document, which runs from the
    // node's start to the next '<' (PCDATA) or to "]]>" (CDATA). Entities that decode to
    // whitespace could make the two tokenizations differ; then every word gets the node start.
    const std::string_view text = xml_.text();
    const std::size_t start = xml_.offsetOf(node.value());
    std::size_t end =
        node.type() == pugi::node_cdata ? text.find("]]>", start) : text.find('<', start);
    if (end == std::string_view::npos) end = text.size();
    const auto raw = splitWords(text.substr(start, end - start));
    const bool aligned = raw.size() == words.size();
    for (std::size_t i = 0; i < words.size(); ++i) {
      apml_.words.emplace_back(words[i].second);
      apml_.word_locs.push_back(xml_.at(start + (aligned ? raw[i].first : 0)));
    }
  }

  XmlDocument xml_;
  Apml apml_;
};

}  // namespace

Apml parseApml(std::string_view text, const std::string& file) {
  return ApmlReader(text, file).read();
}

Apml loadApml(const std::string& path) { return parseApml(readTextFile(path, "APML file"), path); }

}  // namespace gesturelab::synth
