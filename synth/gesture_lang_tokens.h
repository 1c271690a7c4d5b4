// The gesture language's tokens (synth/gesture_lang.h): the tables of every token's spelling,
// and the lexer, which splits a gesture file into lines of blank-separated tokens without
// comments. Internal to the gesture language's files (gesture_lang_tokens.cpp, gesture_lang.cpp:
// the parser and the public functions).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "synth/gesture_lang.h"

namespace gesturelab::synth {

namespace detail {

// ---------------------------------------------------------------------------------------------
// Token tables. Each table lists the file spelling of every value; the "expected" phrases in
// error messages are built from the same tables so they can never disagree with the parser.

template <typename E>
struct Entry {
  std::string_view token;
  E value;
};

inline constexpr Entry<FrameType> kFrameTypes[] = {
    {"preparation", FrameType::Preparation},  {"pre_stroke_hold", FrameType::PreStrokeHold},
    {"stroke_start", FrameType::StrokeStart}, {"stroke", FrameType::Stroke},
    {"stroke_end", FrameType::StrokeEnd},     {"post_stroke_hold", FrameType::PostStrokeHold},
    {"retraction", FrameType::Retraction},    {"rest", FrameType::Rest},
};
inline constexpr Entry<SectorX> kSectorX[] = {
    {"XEP", SectorX::EP}, {"XP", SectorX::P},       {"XC", SectorX::C},
    {"XCC", SectorX::CC}, {"XOppC", SectorX::OppC},
};
inline constexpr Entry<SectorY> kSectorY[] = {
    {"YUpperEP", SectorY::UpperEP}, {"YUpperP", SectorY::UpperP}, {"YUpperC", SectorY::UpperC},
    {"YCC", SectorY::CC},           {"YLowerC", SectorY::LowerC}, {"YLowerP", SectorY::LowerP},
    {"YLowerEP", SectorY::LowerEP},
};
inline constexpr Entry<SectorZ> kSectorZ[] = {
    {"ZNear", SectorZ::Near},
    {"ZMiddle", SectorZ::Middle},
    {"ZFar", SectorZ::Far},
};
inline constexpr Entry<HandForm> kHandForms[] = {
    {"form_open", HandForm::Open},   {"form_flat", HandForm::Flat}, {"form_fist", HandForm::Fist},
    {"form_index", HandForm::Index}, {"form_cup", HandForm::Cup},   {"form_pinch", HandForm::Pinch},
    {"form_thumb", HandForm::Thumb},
};
inline constexpr Entry<ThumbForm> kThumbForms[] = {
    {"thumb_default", ThumbForm::Default},
    {"thumb_away", ThumbForm::Away},
    {"thumb_over", ThumbForm::Over},
};
inline constexpr Entry<Direction> kDirections[] = {
    {"Up", Direction::Up},           {"Down", Direction::Down},
    {"Inwards", Direction::Inwards}, {"Outwards", Direction::Outwards},
    {"Away", Direction::Away},       {"Towards", Direction::Towards},
};
inline constexpr Entry<Handedness> kHandedness[] = {
    {"right", Handedness::Right},
    {"left", Handedness::Left},
    {"both", Handedness::Both},
};

template <typename E, std::size_t N>
std::optional<E> lookup(const Entry<E> (&table)[N], std::string_view token) {
  for (const auto& e : table)
    if (e.token == token) return e.value;
  return std::nullopt;
}

template <typename E, std::size_t N>
std::string_view nameOf(const Entry<E> (&table)[N], E value) {
  for (const auto& e : table)
    if (e.value == value) return e.token;
  return "?";
}

// "a, b, c or d", each item prefixed.
template <typename E, std::size_t N>
std::string alternatives(const Entry<E> (&table)[N], std::string_view prefix = "") {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out += (i + 1 == N) ? " or " : ", ";
    out += prefix;
    out += table[i].token;
  }
  return out;
}

// Phase rank for the ordering check (rest is handled separately).
int phaseRank(FrameType t);

// The axis a direction lies on: 0 vertical, 1 lateral, 2 frontal.
int axisOf(Direction d);

// ---------------------------------------------------------------------------------------------
// Lexing.

struct Token {
  std::string_view text;
  int column = 0;  // 1-based
};

struct Line {
  int number = 0;  // 1-based
  std::vector<Token> tokens;
};

// The lines of `text` that hold a token, numbered from 1, without comments.
std::vector<Line> splitLines(std::string_view text);

// A sector/direction/number token with an optional `:fixed` suffix.
struct Suffixed {
  std::string_view base;
  bool fixed = false;
};

}  // namespace detail

// The gesture language's files use these names as they would their own anonymous namespace's.
using namespace detail;  // NOLINT(google-build-using-namespace)

}  // namespace gesturelab::synth
