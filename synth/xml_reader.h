// Parsing utilities shared by the synth layer's XML readers (APML, agent profiles, expressivity
// presets, the lexicon's functions.xml): text positions, numbers, file reading, and XmlDocument,
// a pugixml document that maps every node back to the file:line:column it came from.
#pragma once

#include <cstddef>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "synth/error.h"

namespace gesturelab::synth {

// Maps byte offsets into a text (pugixml reports byte offsets) to 1-based line:column.
// Columns count UTF-8 code points; a tab counts as one column. `text` must outlive this object.
class TextPositions {
 public:
  TextPositions(std::string_view text, std::string file);
  // An offset at or past the end maps to the position just after the last character.
  SourceLocation at(std::size_t offset) const;
  const std::string& file() const { return file_; }

 private:
  std::string_view text_;
  std::string file_;
  std::vector<std::size_t> line_starts_;  // byte offset of the first character of each line
};

// A finite decimal number ("0.4", "-1", "1e-2"; surrounding whitespace allowed), or nullopt for
// anything else (empty, trailing junk, "nan", "inf").
std::optional<double> parseNumber(std::string_view text);

// The shortest text that reads back as `value` ("1.5", "-1", "nan"), for error messages.
std::string formatNumber(double value);

// Reads a whole file (synth/file_io.h's readFile); throws SynthError naming `path` (and `what`,
// e.g. "APML file") when it is missing, a directory, or unreadable.
std::string readTextFile(const std::string& path, const std::string& what);

// True for character data (PCDATA or CDATA) nodes.
bool isTextNode(pugi::xml_node node);

// True when `s` is empty or only XML white space (space, tab, CR, LF: XML 1.0 §2.3, S).
bool isXmlWhitespace(std::string_view s);

// An XML document parsed with pugixml's default options (comments, processing instructions and
// the declaration skipped). pugixml parses a private copy of the text in place, so every element
// name, attribute name and text value still points into that copy, and its byte offset maps back
// to the line:column of the original text. Not copyable or movable: the document points into the
// copy it owns.
class XmlDocument {
 public:
  // Parses `text`; `file` is used in error locations only. Throws SynthError at pugixml's error
  // offset: "malformed XML: <pugixml's description>", with a hint when the text ends before an
  // element is closed. A document without any element is malformed too, unless `empty_message`
  // is given: then that is the message. pugixml accepts an attribute written twice on one
  // element, XML does not: on any element of the document that throws
  // "duplicate attribute '<name>' on <element>" at the second one.
  XmlDocument(std::string_view text, const std::string& file, std::string_view empty_message = {});
  XmlDocument(const XmlDocument&) = delete;
  XmlDocument& operator=(const XmlDocument&) = delete;

  // The document element; throws "expected the root element <expected>, found <name>" at it
  // when it has another name.
  pugi::xml_node root(std::string_view expected) const;
  // The document node, for readers that check the top level themselves.
  const pugi::xml_document& document() const { return doc_; }

  // Elements: the position of the '<' of the start tag. Other nodes: the first character of
  // their value as written.
  SourceLocation locOf(pugi::xml_node node) const;
  // The first character of the attribute's name.
  SourceLocation locOf(pugi::xml_attribute attr) const;

  // Calls visit(child) for each element child of `parent`, in document order, for elements that
  // hold only elements: comments and processing instructions are skipped, and text other than
  // white space throws "unexpected text inside <parent>" at it.
  template <typename Visit>
  void forEachElement(pugi::xml_node parent, Visit&& visit) const {
    for (pugi::xml_node child : parent.children()) {
      if (isTextNode(child) && !isXmlWhitespace(child.value())) {
        throw SynthError(locOf(child),
                         "unexpected text inside <" + std::string(parent.name()) + ">");
      }
      if (child.type() == pugi::node_element) visit(child);
    }
  }

  // The original text, unchanged by parsing, and byte offsets into it: `p` is a name or value
  // pointer from this document (0 for any other pointer).
  std::string_view text() const { return text_; }
  std::size_t offsetOf(const char* p) const;
  SourceLocation at(std::size_t offset) const { return positions_.at(offset); }

 private:
  // Throws at the first attribute, in document order, that repeats the name of an earlier one on
  // the same element.
  void checkDuplicateAttributes() const;

  std::string text_;    // the original text; positions_ and text() refer to it
  std::string buffer_;  // a copy parsed in place; pugixml's names and values point into it
  TextPositions positions_;
  pugi::xml_document doc_;
};

}  // namespace gesturelab::synth
