// HTML text escaping, shared by the pages the modules write (the stimulus set's preview.html,
// the analysis's report.html, the study server's admin page).
#pragma once

#include <string>
#include <string_view>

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

}  // namespace gesturelab::base
