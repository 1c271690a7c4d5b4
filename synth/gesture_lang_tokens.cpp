// The gesture language's token helpers and lexer (synth/gesture_lang_tokens.h).
#include "synth/gesture_lang_tokens.h"

#include <utility>

namespace gesturelab::synth::detail {

// Phase rank for the ordering check (rest is handled separately).
int phaseRank(FrameType t) {
  switch (t) {
    case FrameType::Preparation:
      return 0;
    case FrameType::PreStrokeHold:
      return 1;
    case FrameType::StrokeStart:
      return 2;
    case FrameType::Stroke:
      return 3;
    case FrameType::StrokeEnd:
      return 4;
    case FrameType::PostStrokeHold:
      return 5;
    case FrameType::Retraction:
      return 6;
    case FrameType::Rest:
      return 7;
  }
  return 7;
}

// The axis a direction lies on: 0 vertical, 1 lateral, 2 frontal.
int axisOf(Direction d) {
  switch (d) {
    case Direction::Up:
    case Direction::Down:
      return 0;
    case Direction::Inwards:
    case Direction::Outwards:
      return 1;
    case Direction::Away:
    case Direction::Towards:
      return 2;
  }
  return 0;
}

std::vector<Line> splitLines(std::string_view text) {
  std::vector<Line> lines;
  int number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view raw = text.substr(pos, end - pos);
    ++number;
    if (std::size_t hash = raw.find('#'); hash != std::string_view::npos) raw = raw.substr(0, hash);
    Line line;
    line.number = number;
    std::size_t i = 0;
    auto blank = [](char c) {
      return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
    };
    while (i < raw.size()) {
      while (i < raw.size() && blank(raw[i])) ++i;
      std::size_t start = i;
      while (i < raw.size() && !blank(raw[i])) ++i;
      if (i > start)
        line.tokens.push_back({raw.substr(start, i - start), static_cast<int>(start) + 1});
    }
    if (!line.tokens.empty()) lines.push_back(std::move(line));
    if (end == text.size()) break;
    pos = end + 1;
  }
  return lines;
}

}  // namespace gesturelab::synth::detail
