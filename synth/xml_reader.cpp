#include "synth/xml_reader.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <set>

#include "synth/file_io.h"

namespace gesturelab::synth {

TextPositions::TextPositions(std::string_view text, std::string file)
    : text_(text), file_(std::move(file)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
}

SourceLocation TextPositions::at(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  // The last line start <= offset.
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const std::size_t line_index = static_cast<std::size_t>(it - line_starts_.begin()) - 1;
  const std::size_t start = line_starts_[line_index];
  int column = 1;
  for (std::size_t i = start; i < offset; ++i) {
    // Count code points: skip UTF-8 continuation bytes (10xxxxxx).
    if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
  }
  return SourceLocation{file_, static_cast<int>(line_index) + 1, column};
}

std::optional<double> parseNumber(std::string_view text) {
  auto is_space = [](char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  if (text.size() > 1 && text.front() == '+' && text[1] != '-') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string formatNumber(double value) {
  if (std::isnan(value)) return "nan";
  std::array<char, 64> buf{};
  auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  if (ec != std::errc()) return std::to_string(value);
  return std::string(buf.data(), ptr);
}

std::string readTextFile(const std::string& path, const std::string& what) {
  return readFile(path, what);
}

bool isTextNode(pugi::xml_node node) {
  return node.type() == pugi::node_pcdata || node.type() == pugi::node_cdata;
}

bool isXmlWhitespace(std::string_view s) { return s.find_first_not_of(" \t\r\n") == s.npos; }

// ---------------------------------------------------------------------------------------------
// XmlDocument

XmlDocument::XmlDocument(std::string_view text, const std::string& file,
                         std::string_view empty_message)
    : text_(text), buffer_(text), positions_(text_, file) {
  const pugi::xml_parse_result result = doc_.load_buffer_inplace(
      buffer_.data(), buffer_.size(), pugi::parse_default, pugi::encoding_utf8);
  if (result) {
    checkDuplicateAttributes();
    return;
  }
  const auto offset = static_cast<std::size_t>(result.offset);
  if (result.status == pugi::status_no_document_element && !empty_message.empty()) {
    throw SynthError(positions_.at(offset), std::string(empty_message));
  }
  std::string message = std::string("malformed XML: ") + result.description();
  // pugixml reports an element left open at the end of the text as a tag mismatch there.
  if (result.status == pugi::status_end_element_mismatch &&
      isXmlWhitespace(text_.substr(std::min(text_.size(), offset)))) {
    message += " (the document ends before an element is closed)";
  }
  throw SynthError(positions_.at(offset), message);
}

pugi::xml_node XmlDocument::root(std::string_view expected) const {
  const pugi::xml_node root = doc_.document_element();
  if (std::string_view(root.name()) != expected) {
    throw SynthError(locOf(root), "expected the root element <" + std::string(expected) +
                                      ">, found <" + root.name() + ">");
  }
  return root;
}

std::size_t XmlDocument::offsetOf(const char* p) const {
  const auto begin = reinterpret_cast<std::uintptr_t>(buffer_.data());
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  if (p == nullptr || at < begin || at > begin + buffer_.size()) return 0;  // not in the buffer
  return static_cast<std::size_t>(at - begin);
}

SourceLocation XmlDocument::locOf(pugi::xml_node node) const {
  if (node.type() != pugi::node_element) return positions_.at(offsetOf(node.value()));
  const std::size_t name = offsetOf(node.name());  // just after the '<'
  return positions_.at(name > 0 ? name - 1 : 0);
}

SourceLocation XmlDocument::locOf(pugi::xml_attribute attr) const {
  return positions_.at(offsetOf(attr.name()));
}

void XmlDocument::checkDuplicateAttributes() const {
  // The first element at or after `n` among its siblings.
  const auto element_from = [](pugi::xml_node n) {
    while (n && n.type() != pugi::node_element) n = n.next_sibling();
    return n;
  };
  // Every element in document order, without recursion (a document may nest deeply).
  pugi::xml_node element = doc_.document_element();
  while (element) {
    std::set<std::string_view> seen;
    for (pugi::xml_attribute attr : element.attributes()) {
      if (!seen.insert(attr.name()).second) {
        throw SynthError(locOf(attr), "duplicate attribute '" + std::string(attr.name()) +
                                          "' on <" + element.name() + ">");
      }
    }
    pugi::xml_node next = element_from(element.first_child());
    for (pugi::xml_node up = element; !next && up.type() == pugi::node_element; up = up.parent())
      next = element_from(up.next_sibling());
    element = next;
  }
}

}  // namespace gesturelab::synth
