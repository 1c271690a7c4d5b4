// Speech timing from flite: alignment of flite's words to APML tokens, timing invariants,
// determinism, audio, errors and WAV output.
#include "synth/speech.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "synth/error.h"

namespace gs = gesturelab::synth;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kFig2 = {"Whatever", "works", "for", "you", "thats", "for", "you"};

// The Gurley Brown utterance used by the paper's examples (39 APML tokens).
std::vector<std::string> gurleyBrown() {
  const std::string text =
      "Whatever works for you, that's for you. But please don't tell me what works for me. "
      "Would you just please mind your own business and I'll mind my business and let's get on "
      "with the rest of our lives.";
  std::vector<std::string> out;
  size_t a = 0;
  while (a < text.size()) {
    size_t b = text.find(' ', a);
    if (b == std::string::npos) b = text.size();
    if (b > a) out.push_back(text.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

// Every invariant of a SpeechTiming that does not depend on the words.
void expectWellFormed(const gs::SpeechTiming& s, const std::vector<std::string>& input) {
  ASSERT_EQ(s.words.size(), input.size());
  for (size_t i = 0; i < input.size(); ++i) {
    const gs::SpokenWord& w = s.words[i];
    EXPECT_EQ(w.text, input[i]) << i;
    EXPECT_LE(w.start, w.end) << w.text;
    EXPECT_GE(w.stress_time, w.start) << w.text;
    EXPECT_LE(w.stress_time, w.end) << w.text;
    if (i + 1 < input.size()) {
      EXPECT_LE(w.end, s.words[i + 1].start + 1e-9) << w.text;
    }
    for (size_t k = 0; k < w.syllables.size(); ++k) {
      const int si = w.syllables[k];
      ASSERT_GE(si, 0);
      ASSERT_LT(si, static_cast<int>(s.syllables.size()));
      const gs::Syllable& syl = s.syllables[static_cast<size_t>(si)];
      EXPECT_EQ(syl.word, static_cast<int>(i));
      EXPECT_GE(syl.start, w.start - 1e-9);
      EXPECT_LE(syl.end, w.end + 1e-9);
      if (k > 0) {
        EXPECT_EQ(si, w.syllables[k - 1] + 1);
      }
    }
  }
  for (size_t k = 0; k < s.syllables.size(); ++k) {
    const gs::Syllable& syl = s.syllables[k];
    EXPECT_LT(syl.start, syl.end) << k;
    EXPECT_GE(syl.vowel_onset, syl.start) << k;
    EXPECT_LT(syl.vowel_onset, syl.end) << k;
    EXPECT_GE(syl.stress, 0);
    EXPECT_LE(syl.stress, 2);
    if (k > 0) {
      EXPECT_LE(s.syllables[k - 1].end, syl.start + 1e-9) << k;
    }
  }
  ASSERT_FALSE(s.phones.empty());
  EXPECT_DOUBLE_EQ(s.phones.front().start, 0.0);
  for (size_t k = 0; k < s.phones.size(); ++k) {
    const gs::Phone& p = s.phones[k];
    EXPECT_FALSE(p.name.empty());
    EXPECT_LE(p.start, p.end);
    if (k > 0) {
      EXPECT_DOUBLE_EQ(p.start, s.phones[k - 1].end);
    }
    if (p.name == "pau") {
      EXPECT_EQ(p.word, -1) << k;
    } else {
      ASSERT_GE(p.word, 0) << p.name;
      ASSERT_LT(p.word, static_cast<int>(s.words.size()));
      const gs::SpokenWord& w = s.words[static_cast<size_t>(p.word)];
      EXPECT_GE(p.start, w.start - 1e-9);
      EXPECT_LE(p.end, w.end + 1e-9);
    }
  }
  EXPECT_DOUBLE_EQ(s.duration, s.phones.back().end);
}

gs::SpeechTiming synth(const std::vector<std::string>& words, bool audio = false) {
  gs::SpeechOptions o;
  o.audio = audio;
  return gs::synthesizeSpeech(words, o);
}

uint32_t le32(const std::string& b, size_t at) {
  return static_cast<uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8 |
         static_cast<uint32_t>(static_cast<unsigned char>(b[at + 2])) << 16 |
         static_cast<uint32_t>(static_cast<unsigned char>(b[at + 3])) << 24;
}
uint16_t le16(const std::string& b, size_t at) {
  return static_cast<uint16_t>(static_cast<unsigned char>(b[at]) |
                               static_cast<unsigned char>(b[at + 1]) << 8);
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gesturelab_speech_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Speech, Fig2UtteranceIsAlignedAndOrdered) {
  const gs::SpeechTiming s = synth(kFig2);
  expectWellFormed(s, kFig2);
  ASSERT_EQ(s.words.size(), 7u);
  for (const gs::SpokenWord& w : s.words) {
    EXPECT_LT(w.start, w.end) << w.text;
    EXPECT_FALSE(w.syllables.empty()) << w.text;
  }
  // "Whatever" has three syllables, the others one.
  EXPECT_EQ(s.words[0].syllables.size(), 3u);
  for (size_t i = 1; i < 7; ++i) EXPECT_EQ(s.words[i].syllables.size(), 1u) << s.words[i].text;
  EXPECT_GT(s.duration, 1.0);
  EXPECT_LT(s.duration, 6.0);
  EXPECT_GE(s.duration, s.words.back().end);
  // Leading and trailing pauses.
  EXPECT_EQ(s.phones.front().name, "pau");
  EXPECT_EQ(s.phones.back().name, "pau");
}

TEST(Speech, StressTimeIsTheStressedVowelOnset) {
  const gs::SpeechTiming s = synth(kFig2);
  for (const gs::SpokenWord& w : s.words) {
    ASSERT_FALSE(w.syllables.empty());
    int expected = w.syllables.front();
    for (int k : w.syllables) {
      if (s.syllables[static_cast<size_t>(k)].stress == 1) {
        expected = k;
        break;
      }
    }
    EXPECT_DOUBLE_EQ(w.stress_time, s.syllables[static_cast<size_t>(expected)].vowel_onset)
        << w.text;
  }
  // "works": w-er-k-s; the vowel "er" starts after the onset "w", so stress_time > start.
  EXPECT_GT(s.words[1].stress_time, s.words[1].start);
  // The stress time is the start of a vowel phone of that word.
  for (const gs::SpokenWord& w : s.words) {
    bool found = false;
    for (const gs::Phone& p : s.phones)
      if (p.start == w.stress_time && p.word == static_cast<int>(&w - s.words.data())) found = true;
    EXPECT_TRUE(found) << w.text;
  }
}

struct AlignCase {
  std::vector<std::string> words;
  std::vector<bool> speakable;  // per word
  int number_index = -1;        // a word that is a number, spoken as >= 2 syllables
  std::vector<size_t>
      syllables;  // expected syllable count per word (flite 2.2 lexicon); empty: unchecked
};

void PrintTo(const AlignCase& c, std::ostream* os) {
  *os << "{";
  for (size_t i = 0; i < c.words.size(); ++i) *os << (i ? " " : "") << '"' << c.words[i] << '"';
  *os << "}";
}

class SpeechAlignment : public ::testing::TestWithParam<AlignCase> {};

TEST_P(SpeechAlignment, OneWordPerToken) {
  const AlignCase& c = GetParam();
  ASSERT_EQ(c.words.size(), c.speakable.size());
  const gs::SpeechTiming s = synth(c.words);
  expectWellFormed(s, c.words);
  for (size_t i = 0; i < c.words.size(); ++i) {
    const gs::SpokenWord& w = s.words[i];
    if (c.speakable[i]) {
      EXPECT_GT(w.end - w.start, 0.02) << w.text;
      EXPECT_FALSE(w.syllables.empty()) << w.text;
    } else {
      EXPECT_EQ(w.start, w.end) << w.text;
      EXPECT_EQ(w.stress_time, w.start) << w.text;
      EXPECT_TRUE(w.syllables.empty()) << w.text;
      const double prevEnd = i == 0 ? 0.0 : s.words[i - 1].end;
      EXPECT_DOUBLE_EQ(w.start, prevEnd) << w.text;
    }
  }
  if (!c.syllables.empty()) {
    ASSERT_EQ(c.syllables.size(), c.words.size());
    for (size_t i = 0; i < c.words.size(); ++i)
      EXPECT_EQ(s.words[i].syllables.size(), c.syllables[i]) << c.words[i];
  }
  if (c.number_index >= 0) {
    EXPECT_GE(s.words[static_cast<size_t>(c.number_index)].syllables.size(), 2u);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Tokens, SpeechAlignment,
    ::testing::Values(
        AlignCase{{"Whatever", "works", "for", "you,", "that's", "for", "you."},
                  {true, true, true, true, true, true, true},
                  -1,
                  {3, 1, 1, 1, 2, 1, 1}},
        AlignCase{{"that's", "don't", "I'll", "let's", "thats"},
                  {true, true, true, true, true},
                  -1,
                  {2, 1, 2, 2, 1}},
        AlignCase{
            {"I", "am", "42", "years", "old"}, {true, true, true, true, true}, 2, {1, 1, 3, 1, 1}},
        AlignCase{{"the", "rest", "of", "our", "lives."}, {true, true, true, true, true}, -1, {}},
        AlignCase{{"WHATEVER", "Works", "fOr", "YOU"}, {true, true, true, true}, -1, {3, 1, 1, 1}},
        AlignCase{{"please", "--", "mind", "...", "your", "business!"},
                  {true, false, true, false, true, true},
                  -1,
                  {1, 0, 1, 0, 1, 2}},
        AlignCase{{"--", "hello", "there"}, {false, true, true}, -1, {0, 2, 1}},
        AlignCase{{"the", "the", "the"}, {true, true, true}, -1, {1, 1, 1}},
        AlignCase{{"Mr.", "Smith", "paid", "(42)", "dollars"},
                  {true, true, true, true, true},
                  3,
                  {2, 1, 1, 3, 2}},
        AlignCase{{"in", "1990", "we", "left"}, {true, true, true, true}, 1, {1, 4, 1, 1}},
        // A token holding white space stays one word.
        AlignCase{{"New York", "is", "big"}, {true, true, true}, -1, {}}));

TEST(Speech, GurleyBrownUtterance) {
  const std::vector<std::string> words = gurleyBrown();
  ASSERT_EQ(words.size(), 39u);
  const gs::SpeechTiming s = synth(words);
  expectWellFormed(s, words);
  for (const gs::SpokenWord& w : s.words) EXPECT_GT(w.end - w.start, 0.02) << w.text;
  // Sentence punctuation gives pauses inside the utterance.
  int pauses = 0;
  for (const gs::Phone& p : s.phones) pauses += p.name == "pau" ? 1 : 0;
  EXPECT_GE(pauses, 3);
}

TEST(Speech, Deterministic) {
  const std::vector<std::string> words = gurleyBrown();
  const gs::SpeechTiming a = synth(words, true);
  const gs::SpeechTiming b = synth(words, true);
  ASSERT_EQ(a.words.size(), b.words.size());
  for (size_t i = 0; i < a.words.size(); ++i) {
    EXPECT_EQ(a.words[i].start, b.words[i].start);
    EXPECT_EQ(a.words[i].end, b.words[i].end);
    EXPECT_EQ(a.words[i].stress_time, b.words[i].stress_time);
    EXPECT_EQ(a.words[i].syllables, b.words[i].syllables);
  }
  ASSERT_EQ(a.syllables.size(), b.syllables.size());
  for (size_t i = 0; i < a.syllables.size(); ++i) {
    EXPECT_EQ(a.syllables[i].start, b.syllables[i].start);
    EXPECT_EQ(a.syllables[i].vowel_onset, b.syllables[i].vowel_onset);
    EXPECT_EQ(a.syllables[i].stress, b.syllables[i].stress);
  }
  ASSERT_EQ(a.phones.size(), b.phones.size());
  for (size_t i = 0; i < a.phones.size(); ++i) {
    EXPECT_EQ(a.phones[i].name, b.phones[i].name);
    EXPECT_EQ(a.phones[i].end, b.phones[i].end);
    EXPECT_EQ(a.phones[i].word, b.phones[i].word);
  }
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.samples, b.samples);
}

TEST(Speech, ConcurrentCallsGiveTheSameResult) {
  const gs::SpeechTiming ref = synth(kFig2, true);
  std::vector<gs::SpeechTiming> got(4);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < got.size(); ++t)
    threads.emplace_back([&got, t] { got[t] = synth(kFig2, true); });
  for (std::thread& th : threads) th.join();
  for (const gs::SpeechTiming& g : got) {
    ASSERT_EQ(g.words.size(), ref.words.size());
    for (size_t i = 0; i < ref.words.size(); ++i) {
      EXPECT_EQ(g.words[i].start, ref.words[i].start);
      EXPECT_EQ(g.words[i].stress_time, ref.words[i].stress_time);
    }
    EXPECT_EQ(g.samples, ref.samples);
  }
}

TEST(Speech, AudioOnAndOffGiveTheSameTiming) {
  const gs::SpeechTiming on = synth(kFig2, true);
  const gs::SpeechTiming off = synth(kFig2, false);
  EXPECT_TRUE(off.samples.empty());
  ASSERT_FALSE(on.samples.empty());
  EXPECT_EQ(on.sample_rate, 16000);
  EXPECT_EQ(off.sample_rate, 16000);
  EXPECT_NEAR(static_cast<double>(on.samples.size()) / on.sample_rate, on.duration, 0.05);
  EXPECT_EQ(on.duration, off.duration);
  ASSERT_EQ(on.words.size(), off.words.size());
  for (size_t i = 0; i < on.words.size(); ++i) {
    EXPECT_EQ(on.words[i].start, off.words[i].start);
    EXPECT_EQ(on.words[i].end, off.words[i].end);
    EXPECT_EQ(on.words[i].stress_time, off.words[i].stress_time);
  }
  ASSERT_EQ(on.phones.size(), off.phones.size());
  for (size_t i = 0; i < on.phones.size(); ++i) EXPECT_EQ(on.phones[i].end, off.phones[i].end);
  // Not silence.
  int peak = 0;
  for (int16_t v : on.samples) peak = std::max(peak, std::abs(static_cast<int>(v)));
  EXPECT_GT(peak, 1000);
}

TEST(Speech, NothingToSpeakThrows) {
  EXPECT_THROW(gs::synthesizeSpeech({}), gs::SynthError);
  EXPECT_THROW(gs::synthesizeSpeech({"...", "--"}), gs::SynthError);
  EXPECT_THROW(gs::synthesizeSpeech({"", " "}), gs::SynthError);
}

TEST(Speech, WriteWav) {
  const gs::SpeechTiming s = synth({"hello", "world"}, true);
  ASSERT_FALSE(s.samples.empty());
  const fs::path dir = tempDir("wav");
  const fs::path path = dir / "out.wav";
  gs::writeWav(s, path.string());
  ASSERT_TRUE(fs::exists(path));
  const std::string b = readAll(path);
  const size_t n = s.samples.size();
  ASSERT_EQ(b.size(), 44 + 2 * n);
  EXPECT_EQ(b.substr(0, 4), "RIFF");
  EXPECT_EQ(le32(b, 4), 36 + 2 * n);
  EXPECT_EQ(b.substr(8, 4), "WAVE");
  EXPECT_EQ(b.substr(12, 4), "fmt ");
  EXPECT_EQ(le32(b, 16), 16u);
  EXPECT_EQ(le16(b, 20), 1u);  // PCM
  EXPECT_EQ(le16(b, 22), 1u);  // mono
  EXPECT_EQ(le32(b, 24), 16000u);
  EXPECT_EQ(le32(b, 28), 32000u);
  EXPECT_EQ(le16(b, 32), 2u);
  EXPECT_EQ(le16(b, 34), 16u);
  EXPECT_EQ(b.substr(36, 4), "data");
  EXPECT_EQ(le32(b, 40), 2 * n);
  // Samples, little-endian.
  for (size_t i = 0; i < n; i += n / 17 + 1)
    EXPECT_EQ(static_cast<int16_t>(le16(b, 44 + 2 * i)), s.samples[i]) << i;
  // Only the target is left in the directory (the temporary was renamed).
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(entries, 1u);
  fs::remove_all(dir);
}

TEST(Speech, WriteWavFailures) {
  const fs::path dir = tempDir("wavfail");
  const fs::path missing = dir / "no_such_dir" / "out.wav";
  const gs::SpeechTiming s = synth({"hello"}, true);
  EXPECT_THROW(gs::writeWav(s, missing.string()), gs::SynthError);
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_FALSE(fs::exists(missing.parent_path()));
  EXPECT_TRUE(fs::is_empty(dir));
  // No audio: nothing is written.
  const gs::SpeechTiming silent = synth({"hello"}, false);
  const fs::path target = dir / "silent.wav";
  EXPECT_THROW(gs::writeWav(silent, target.string()), gs::SynthError);
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(Speech, GurleyBrownTiming) {
  const std::vector<std::string> words = gurleyBrown();
  (void)synth(words, true);  // warm-up: voice registration
  const auto t0 = std::chrono::steady_clock::now();
  const gs::SpeechTiming s = synth(words, true);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(s.samples.empty());
  RecordProperty("synthesize_ms", std::to_string(ms));
  std::printf("synthesizeSpeech(Gurley Brown, %zu words, audio): %.1f ms\n", words.size(), ms);
  // Generous bound (debug builds, busy CI machines); the target is < 300 ms.
  EXPECT_LT(ms, 3000.0);
}
