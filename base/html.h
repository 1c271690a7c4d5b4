// HTML text escaping and a small builder, shared by the pages the modules write (the stimulus
// set's preview.html, the analysis's report.html and its SVG charts, the study server's admin
// page).
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gesturelab::base {

// `s` with &, <, >, " and ' replaced by their character references: safe as HTML text and
// inside an attribute value quoted either way.
inline std::string htmlEscape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// One attribute, name="value"; the value is escaped when written.
struct HtmlAttribute {
  std::string_view name;
  std::string value;
};
using HtmlAttributes = std::vector<HtmlAttribute>;

// Markup appended to one string: tags with escaped attribute values, escaped text, and raw markup
// where the caller has it already (a style sheet, an SVG made elsewhere). It writes exactly what
// it is told, with no whitespace or newlines of its own, and does not check that tags nest.
class HtmlBuilder {
 public:
  // <tag name="value" ...>
  HtmlBuilder& open(std::string_view tag, const HtmlAttributes& attributes = {}) {
    startTag(tag, attributes);
    out_ += '>';
    return *this;
  }
  // <tag name="value" .../>, an element without content (SVG's line, say).
  HtmlBuilder& empty(std::string_view tag, const HtmlAttributes& attributes = {}) {
    startTag(tag, attributes);
    out_ += "/>";
    return *this;
  }
  // </tag>
  HtmlBuilder& close(std::string_view tag) {
    out_ += "</";
    out_ += tag;
    out_ += '>';
    return *this;
  }
  // Escaped text.
  HtmlBuilder& text(std::string_view s) {
    out_ += htmlEscape(s);
    return *this;
  }
  // Markup as it is.
  HtmlBuilder& raw(std::string_view markup) {
    out_ += markup;
    return *this;
  }
  // <tag ...>text</tag>, the text escaped.
  HtmlBuilder& element(std::string_view tag, std::string_view text,
                       const HtmlAttributes& attributes = {}) {
    return open(tag, attributes).text(text).close(tag);
  }
  // A table row, <tr><C>cell</C>...</tr> with C the cell tag (th or td), each cell escaped text.
  HtmlBuilder& row(std::string_view cell_tag, std::initializer_list<std::string_view> cells) {
    open("tr");
    for (const std::string_view c : cells) element(cell_tag, c);
    return close("tr");
  }

  const std::string& str() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  void startTag(std::string_view tag, const HtmlAttributes& attributes) {
    out_ += '<';
    out_ += tag;
    for (const HtmlAttribute& a : attributes) {
      out_ += ' ';
      out_ += a.name;
      out_ += "=\"";
      out_ += htmlEscape(a.value);
      out_ += '"';
    }
  }

  std::string out_;
};

}  // namespace gesturelab::base
