// APML (Affective Presentation Markup Language, DeCarolis et al. 2004) as the paper's Fig. 2
// uses it: performative / theme / rheme / emphasis / boundary around the spoken text.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "synth/error.h"

namespace gesturelab::synth {

// One communicative-function tag that spans words of the utterance.
struct ApmlTag {
  std::string element;  // "performative", "theme", "rheme", "emphasis", ...
  std::map<std::string, std::string>
      attrs;           // every attribute as written (x-pitchaccent, deictic, ...)
  int first_word = 0;  // index into Apml::words, inclusive
  int last_word = -1;  // inclusive; last_word < first_word: the tag spans no word
  int depth = 0;       // nesting depth (0 = outermost)
  SourceLocation loc;  // where the start tag is
  // docs/design.md, OAC filter: a tag without `intensity` has 0.5. Range [0,1], checked at parse
  // time.
  double intensity = 0.5;
  bool has_intensity = false;
};

struct ApmlBoundary {
  std::string type;     // "LH", "LL", "HH", ...
  int after_word = -1;  // index of the word the boundary follows (-1: before the first word)
  SourceLocation loc;
};

struct Apml {
  std::string file;
  std::vector<std::string> words;  // spoken tokens in order, punctuation attached as written
  std::vector<SourceLocation> word_locs;
  std::vector<ApmlTag> tags;  // document order (start-tag order)
  std::vector<ApmlBoundary> boundaries;

  std::string text() const;  // the words joined by single spaces
};

// Parses APML text. `file` is used in error locations only. Throws SynthError naming
// file:line:column and what was expected (malformed XML, unknown element, bad intensity, no words).
Apml parseApml(std::string_view text, const std::string& file = "");
// Reads and parses a file; a missing or unreadable file is a SynthError naming it.
Apml loadApml(const std::string& path);

}  // namespace gesturelab::synth
