// APML reader (paper §5.1, Fig. 2).
#include "synth/apml.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "synth/xml_reader.h"
#include "tests/synth/error_expect.h"
#include "tests/test_data.h"

namespace gesturelab::synth {
namespace {

using synth::testing::expectSynthError;
using ::testing::HasSubstr;

// Fig. 2 exactly as printed (without the line numbers).
constexpr const char* kFig2 = R"(<performative type="announce">
  <rheme>
    Whatever works for
    <emphasis x-pitchaccent="Hstar" deictic="you" intensity="0.4">you</emphasis>
    <boundary type="LH"/>
    thats for
    <emphasis x-pitchaccent="LplusHstar" intensity="0.4">you</emphasis>
    <boundary type="LL"/>
  </rheme>
</performative>
)";

// Runs parseApml and returns the error it throws (fails the test if it throws none).
SynthError parseError(const std::string& text, const std::string& file = "t.apml") {
  return expectSynthError([&] { parseApml(text, file); }, text);
}

const ApmlTag* findTag(const Apml& apml, const std::string& element, int nth = 0) {
  for (const auto& tag : apml.tags) {
    if (tag.element == element && nth-- == 0) return &tag;
  }
  return nullptr;
}

void expectFig2(const Apml& apml) {
  ASSERT_EQ(apml.words.size(), 7u);
  EXPECT_EQ(apml.text(), "Whatever works for you thats for you");
  ASSERT_EQ(apml.word_locs.size(), 7u);

  ASSERT_EQ(apml.tags.size(), 4u);  // performative, rheme, emphasis, emphasis in start order
  const ApmlTag& performative = apml.tags[0];
  EXPECT_EQ(performative.element, "performative");
  EXPECT_EQ(performative.attrs.at("type"), "announce");
  EXPECT_EQ(performative.first_word, 0);
  EXPECT_EQ(performative.last_word, 6);
  EXPECT_EQ(performative.depth, 0);
  EXPECT_FALSE(performative.has_intensity);
  EXPECT_DOUBLE_EQ(performative.intensity, 0.5);

  const ApmlTag& rheme = apml.tags[1];
  EXPECT_EQ(rheme.element, "rheme");
  EXPECT_EQ(rheme.first_word, 0);
  EXPECT_EQ(rheme.last_word, 6);
  EXPECT_EQ(rheme.depth, 1);

  const ApmlTag& first = apml.tags[2];
  EXPECT_EQ(first.element, "emphasis");
  EXPECT_EQ(first.first_word, 3);
  EXPECT_EQ(first.last_word, 3);
  EXPECT_EQ(first.depth, 2);
  EXPECT_EQ(first.attrs.size(), 3u);
  EXPECT_EQ(first.attrs.at("x-pitchaccent"), "Hstar");
  EXPECT_EQ(first.attrs.at("deictic"), "you");
  EXPECT_EQ(first.attrs.at("intensity"), "0.4");
  EXPECT_TRUE(first.has_intensity);
  EXPECT_DOUBLE_EQ(first.intensity, 0.4);

  const ApmlTag& second = apml.tags[3];
  EXPECT_EQ(second.element, "emphasis");
  EXPECT_EQ(second.first_word, 6);
  EXPECT_EQ(second.last_word, 6);
  EXPECT_EQ(second.attrs.at("x-pitchaccent"), "LplusHstar");
  EXPECT_EQ(second.attrs.count("deictic"), 0u);
  EXPECT_DOUBLE_EQ(second.intensity, 0.4);

  ASSERT_EQ(apml.boundaries.size(), 2u);
  EXPECT_EQ(apml.boundaries[0].type, "LH");
  EXPECT_EQ(apml.boundaries[0].after_word, 3);
  EXPECT_EQ(apml.boundaries[1].type, "LL");
  EXPECT_EQ(apml.boundaries[1].after_word, 6);
}

TEST(Apml, Fig2ParsesAsWritten) {
  const Apml apml = parseApml(kFig2, "fig2.apml");
  expectFig2(apml);
  EXPECT_EQ(apml.file, "fig2.apml");

  // Locations: the start tag's '<', each word's first character, 1-based lines and columns.
  EXPECT_EQ(apml.tags[0].loc.line, 1);
  EXPECT_EQ(apml.tags[0].loc.column, 1);
  EXPECT_EQ(apml.tags[0].loc.file, "fig2.apml");
  EXPECT_EQ(apml.tags[1].loc.line, 2);
  EXPECT_EQ(apml.tags[1].loc.column, 3);
  EXPECT_EQ(apml.tags[2].loc.line, 4);
  EXPECT_EQ(apml.tags[2].loc.column, 5);
  EXPECT_EQ(apml.tags[3].loc.line, 7);
  EXPECT_EQ(apml.word_locs[0].line, 3);  // Whatever
  EXPECT_EQ(apml.word_locs[0].column, 5);
  EXPECT_EQ(apml.word_locs[1].column, 14);  // works
  EXPECT_EQ(apml.word_locs[3].line, 4);     // you, inside the first emphasis
  EXPECT_EQ(apml.word_locs[3].column, 67);
  EXPECT_EQ(apml.word_locs[4].line, 6);  // thats
  EXPECT_EQ(apml.boundaries[0].loc.line, 5);
  EXPECT_EQ(apml.boundaries[1].loc.line, 8);
  EXPECT_EQ(apml.boundaries[1].loc.column, 5);
}

TEST(Apml, ShippedFig2FileIsFig2) { expectFig2(loadApml(test_data::dataDir().utterance("fig2"))); }

TEST(Apml, ApmlWrapperWithSeveralPerformatives) {
  const Apml apml = parseApml(R"(<?xml version="1.0"?>
<!-- a comment -->
<apml>
  <performative type="inform"><rheme>one <emphasis>two</emphasis></rheme></performative>
  <performative type="warn">three</performative>
</apml>)");
  EXPECT_EQ(apml.text(), "one two three");
  ASSERT_EQ(apml.tags.size(), 4u);  // the wrapper itself is no tag
  EXPECT_EQ(apml.tags[0].element, "performative");
  EXPECT_EQ(apml.tags[0].depth, 0);
  EXPECT_EQ(apml.tags[0].first_word, 0);
  EXPECT_EQ(apml.tags[0].last_word, 1);
  EXPECT_EQ(apml.tags[2].element, "emphasis");
  EXPECT_EQ(apml.tags[2].depth, 2);
  EXPECT_EQ(apml.tags[3].attrs.at("type"), "warn");
  EXPECT_EQ(apml.tags[3].depth, 0);
  EXPECT_EQ(apml.tags[3].first_word, 2);
  EXPECT_EQ(apml.tags[3].last_word, 2);
  EXPECT_EQ(apml.tags[3].loc.line, 5);
}

TEST(Apml, TagWithoutIntensityHasHalf) {
  const Apml apml = parseApml(R"(<rheme><emphasis deictic="me">me</emphasis></rheme>)");
  const ApmlTag* emphasis = findTag(apml, "emphasis");
  ASSERT_NE(emphasis, nullptr);
  EXPECT_FALSE(emphasis->has_intensity);
  EXPECT_DOUBLE_EQ(emphasis->intensity, 0.5);
  EXPECT_EQ(emphasis->attrs.count("intensity"), 0u);
}

TEST(Apml, IntensityBoundsAreInclusive) {
  const Apml apml = parseApml(
      R"(<rheme><emphasis intensity="0">a</emphasis> <emphasis intensity=" 1 ">b</emphasis></rheme>)");
  EXPECT_DOUBLE_EQ(findTag(apml, "emphasis", 0)->intensity, 0.0);
  EXPECT_DOUBLE_EQ(findTag(apml, "emphasis", 1)->intensity, 1.0);
}

TEST(Apml, WordsKeepPunctuationAndSpanMultipleWords) {
  const Apml apml = parseApml(
      "<rheme>Whatever works for you,\n\tthat's <emphasis>for you.</emphasis> But&amp;so</rheme>");
  EXPECT_EQ(apml.words, (std::vector<std::string>{"Whatever", "works", "for", "you,", "that's",
                                                  "for", "you.", "But&so"}));
  const ApmlTag* emphasis = findTag(apml, "emphasis");
  EXPECT_EQ(emphasis->first_word, 5);
  EXPECT_EQ(emphasis->last_word, 6);
  EXPECT_EQ(apml.word_locs[4].line, 2);
  EXPECT_EQ(apml.word_locs[4].column, 2);  // after the tab
  EXPECT_EQ(apml.word_locs[7].line, 2);
  EXPECT_EQ(apml.word_locs[7].column, 39);  // raw position, before entity decoding
}

TEST(Apml, TagWithoutWordsOtherThanEmphasisIsAllowed) {
  const Apml apml =
      parseApml("<performative>hello <theme/> <boundary type=\"LL\"/></performative>");
  const ApmlTag* theme = findTag(apml, "theme");
  ASSERT_NE(theme, nullptr);
  EXPECT_LT(theme->last_word, theme->first_word);
  EXPECT_EQ(apml.boundaries[0].after_word, 0);
}

TEST(Apml, BoundaryBeforeFirstWord) {
  const Apml apml = parseApml("<rheme><boundary type=\"HH\"/>hi</rheme>");
  ASSERT_EQ(apml.boundaries.size(), 1u);
  EXPECT_EQ(apml.boundaries[0].after_word, -1);
}

TEST(Apml, Errors) {
  {  // unclosed tag: the document ends inside <performative>
    const SynthError e = parseError("<performative>\n  <rheme>\n    hi\n  </rheme>\n");
    EXPECT_THAT(e.what(), HasSubstr("t.apml:4:11: malformed XML: "));
    EXPECT_EQ(e.location().line, 4);
    EXPECT_EQ(e.location().column, 11);
  }
  {  // mismatched end tag, pointed at its name
    const SynthError e = parseError("<performative>\n  <rheme>\n    hi\n</performative>\n");
    EXPECT_THAT(e.what(), HasSubstr("malformed XML: Start-end tags mismatch"));
    EXPECT_EQ(e.location().file, "t.apml");
    EXPECT_EQ(e.location().line, 4);
    EXPECT_EQ(e.location().column, 3);
  }
  {  // unknown element names itself and the expected ones
    const SynthError e =
        parseError("<performative>\n  hello <pause time=\"1\"/> there\n</performative>");
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().column, 9);
    EXPECT_THAT(e.message(), HasSubstr("unknown element <pause>"));
    EXPECT_THAT(e.message(), HasSubstr("<performative>"));
    EXPECT_THAT(e.message(), HasSubstr("<emphasis>"));
    EXPECT_THAT(e.message(), HasSubstr("<boundary>"));
  }
  {  // columns count code points, not bytes
    const SynthError e = parseError("<rheme>caf\xc3\xa9 <pause/></rheme>");
    EXPECT_EQ(e.location().column, 13);
  }
  {  // intensity "abc", at the attribute
    const SynthError e = parseError(
        "<rheme>\n  <emphasis deictic=\"you\" intensity=\"abc\">you</emphasis>\n</rheme>");
    EXPECT_THAT(e.message(), HasSubstr("intensity must be a number in [0,1]"));
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().column, 27);
  }
  {  // intensity 1.5
    const SynthError e = parseError("<rheme><emphasis intensity=\"1.5\">you</emphasis></rheme>");
    EXPECT_THAT(e.what(), HasSubstr("t.apml:1:18: intensity must be a number in [0,1]"));
  }
  {  // intensity -0.1, nan
    EXPECT_THAT(parseError("<rheme intensity=\"-0.1\">x</rheme>").message(),
                HasSubstr("intensity must be"));
    EXPECT_THAT(parseError("<rheme intensity=\"nan\">x</rheme>").message(),
                HasSubstr("intensity must be"));
  }
  {  // empty document
    const SynthError e = parseError("");
    EXPECT_EQ(e.location().line, 1);
    EXPECT_EQ(e.location().column, 1);
    EXPECT_THAT(e.message(), HasSubstr("empty document"));
  }
  {  // only whitespace and a comment
    const SynthError e = parseError("\n  <!-- nothing -->\n");
    EXPECT_THAT(e.message(), HasSubstr("empty document"));
  }
  {  // no words at all
    const SynthError e =
        parseError("\n<performative type=\"announce\">\n  <rheme> </rheme>\n</performative>");
    EXPECT_THAT(e.message(), HasSubstr("no words"));
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().column, 1);
  }
  {  // emphasis with no words, named by its line
    const SynthError e = parseError("<rheme>\n  hello\n  <emphasis intensity=\"0.4\"/>\n</rheme>");
    EXPECT_THAT(e.message(), HasSubstr("<emphasis> contains no words"));
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().column, 3);
  }
  {  // boundary with text
    const SynthError e = parseError("<rheme>a <boundary type=\"LH\">b</boundary></rheme>");
    EXPECT_THAT(e.message(), HasSubstr("<boundary> must be empty"));
  }
  {  // boundary without type
    const SynthError e = parseError("<rheme>a\n<boundary/></rheme>");
    EXPECT_THAT(e.message(), HasSubstr("type"));
    EXPECT_EQ(e.location().line, 2);
  }
  {  // two roots
    const SynthError e =
        parseError("<performative>a</performative>\n<performative>b</performative>");
    EXPECT_THAT(e.message(), HasSubstr("<apml>"));
    EXPECT_EQ(e.location().line, 2);
  }
  {  // <apml> nested
    const SynthError e = parseError("<performative>a <apml>b</apml></performative>");
    EXPECT_THAT(e.message(), HasSubstr("root"));
    EXPECT_EQ(e.location().column, 17);
  }
  {  // duplicate attribute (pugixml accepts it; XML does not)
    const SynthError e =
        parseError("<rheme><emphasis intensity=\"0.2\" intensity=\"0.3\">a</emphasis></rheme>");
    EXPECT_THAT(e.message(), HasSubstr("duplicate attribute 'intensity'"));
    EXPECT_EQ(e.location().column, 34);
  }
  {  // in-memory text without a file name
    const SynthError e = expectSynthError([] { parseApml("<pause/>"); }, "<pause/>");
    EXPECT_THAT(e.what(), HasSubstr("<input>:1:1: unknown element <pause>"));
  }
}

TEST(Apml, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/dir/nothing.apml";
  const SynthError e = expectSynthError([&] { loadApml(path); }, path);
  EXPECT_THAT(e.what(), HasSubstr(path));
  EXPECT_EQ(e.location().file, path);
  EXPECT_THROW(loadApml(test_data::dataDir().root()), SynthError);  // a directory
}

TEST(Apml, LoadedFileRecordsItsPath) {
  const std::string path = test_data::dataDir().utterance("short_offer");
  const Apml apml = loadApml(path);
  EXPECT_EQ(apml.file, path);
  EXPECT_EQ(apml.tags.front().loc.file, path);
}

TEST(Apml, GurleyBrownIsTheWholeUtterance) {
  const Apml apml = loadApml(test_data::dataDir().utterance("gurley_brown"));
  EXPECT_EQ(apml.text(),
            "Whatever works for you thats for you But please don't tell me what works for me "
            "Would you just please mind your own business and I'll mind my business and let's "
            "get on with the rest of our lives");
  // It starts exactly like Fig. 2.
  const Apml fig2 = parseApml(kFig2);
  for (std::size_t i = 0; i < fig2.tags.size(); ++i) {
    EXPECT_EQ(apml.tags[i].element, fig2.tags[i].element);
    EXPECT_EQ(apml.tags[i].attrs, fig2.tags[i].attrs);
    EXPECT_EQ(apml.tags[i].first_word, fig2.tags[i].first_word);
    EXPECT_EQ(apml.tags[i].last_word, fig2.tags[i].last_word);
  }
  EXPECT_EQ(apml.boundaries[0].after_word, 3);
  EXPECT_EQ(apml.boundaries[1].after_word, 6);

  // Every emphasis spans one word, carries a pitch accent and an intensity in [0.2, 0.9].
  std::vector<double> levels;
  for (const auto& tag : apml.tags) {
    if (tag.element != "emphasis") continue;
    EXPECT_EQ(tag.first_word, tag.last_word);
    EXPECT_EQ(tag.attrs.count("x-pitchaccent"), 1u) << apml.words[tag.first_word];
    EXPECT_TRUE(tag.has_intensity);
    EXPECT_GE(tag.intensity, 0.2);
    EXPECT_LE(tag.intensity, 0.9);
    levels.push_back(tag.intensity);
  }
  EXPECT_EQ(levels.size(), 10u);
  // Stepping oac 0.2, 0.3, ..., 0.9 adds at least one gesture at every step.
  for (int step = 2; step <= 9; ++step) {
    const double oac = step / 10.0;
    EXPECT_TRUE(std::any_of(levels.begin(), levels.end(),
                            [&](double v) { return v > oac - 0.1 + 1e-9 && v <= oac + 1e-9; }))
        << "no tag at intensity " << oac;
  }

  auto emphasisWith = [&](const std::string& attr, const std::string& value) -> const ApmlTag* {
    for (const auto& tag : apml.tags) {
      auto it = tag.attrs.find(attr);
      if (tag.element == "emphasis" && it != tag.attrs.end() && it->second == value) return &tag;
    }
    return nullptr;
  };
  const ApmlTag* me = emphasisWith("deictic", "me");
  ASSERT_NE(me, nullptr);
  EXPECT_EQ(apml.words[me->first_word], "me");
  EXPECT_EQ(me->first_word, 11);
  const ApmlTag* reject = emphasisWith("metaphor", "reject");
  ASSERT_NE(reject, nullptr);
  EXPECT_EQ(apml.words[reject->first_word], "business");
  EXPECT_EQ(apml.words[reject->first_word - 1], "own");
  const ApmlTag* round = emphasisWith("iconic", "round");
  ASSERT_NE(round, nullptr);
  EXPECT_EQ(apml.words[round->first_word], "business");
  EXPECT_EQ(apml.words[round->first_word - 1], "my");
  EXPECT_EQ(apml.boundaries.back().after_word, static_cast<int>(apml.words.size()) - 1);
}

TEST(Apml, ShortOffer) {
  const Apml apml = loadApml(test_data::dataDir().utterance("short_offer"));
  int emphases = 0, deictic_you = 0;
  for (const auto& tag : apml.tags) {
    if (tag.element != "emphasis") continue;
    ++emphases;
    auto it = tag.attrs.find("deictic");
    if (it != tag.attrs.end() && it->second == "you") {
      ++deictic_you;
      EXPECT_EQ(apml.words[tag.first_word], "you");
    }
  }
  EXPECT_EQ(emphases, 2);
  EXPECT_EQ(deictic_you, 1);
  EXPECT_EQ(apml.boundaries.size(), 1u);
}

TEST(TextPositions, MapsOffsets) {
  const std::string text = "ab\ncd\n\xc3\xa9x";
  const TextPositions positions(text, "f");
  EXPECT_EQ(positions.at(0).line, 1);
  EXPECT_EQ(positions.at(0).column, 1);
  EXPECT_EQ(positions.at(2).column, 3);  // the newline itself
  EXPECT_EQ(positions.at(3).line, 2);
  EXPECT_EQ(positions.at(3).column, 1);
  EXPECT_EQ(positions.at(8).line, 3);
  EXPECT_EQ(positions.at(8).column, 2);  // after a two-byte character
  EXPECT_EQ(positions.at(100).line, 3);  // past the end: clamped
  EXPECT_EQ(positions.at(100).column, 3);
}

TEST(ParseNumber, AcceptsFiniteDecimalsOnly) {
  EXPECT_EQ(parseNumber("0.4"), 0.4);
  EXPECT_EQ(parseNumber(" -1 "), -1.0);
  EXPECT_EQ(parseNumber("+0.5"), 0.5);
  EXPECT_EQ(parseNumber("1e-1"), 0.1);
  for (const char* bad : {"", " ", "abc", "0.4x", "nan", "inf", "-inf", "+-1", "1,5", "--1"}) {
    EXPECT_EQ(parseNumber(bad), std::nullopt) << bad;
  }
}

}  // namespace
}  // namespace gesturelab::synth
