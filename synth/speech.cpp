// Speech timing and audio from flite.
//
// The paper (Hartmann, Mancini & Pelachaud, §4) drives its agent with Festival, which gives the
// timing of words, syllables and phonemes that the gesture planner synchronises with. We use
// flite 2.2 (Black & Lenzo, CMU), Festival's small embeddable sibling with the same utterance
// structure (relations Token, Word, SylStructure, Segment), and its US English voice cmu_us_slt
// (16 kHz). docs/design.md "Stroke sync": a stroke ends on the onset of the stressed vowel of the
// accented word; SpokenWord::stress_time is that point.
//
// Alignment of flite's words back to the APML tokens:
//  * Every input token is split at white space into pieces (normally one per token) and the
//    pieces are joined by single spaces into the text flite reads; flite_synth_text makes one
//    utterance of it.
//  * flite's tokenizer makes one Token item per white-space separated piece (its "whitespace"
//    feature holds the white space before it; tokens without any were split off the previous
//    one), with punctuation moved into "prepunctuation"/"punc". Text analysis turns each Token
//    into zero or more Words: "42" -> "forty two", "I'll" -> "i 'll", "--" -> nothing. Each Word
//    is a daughter of its Token, so a Word's input token is item_parent(item_as(word, "Token")).
//  * The token-to-piece mapping is checked (the piece must contain the tokens' letters and
//    digits, in order); if that check fails, or a Word has no Token, a greedy alignment on
//    normalised (lower-case letters and digits) strings is used instead, which stays monotone.
//  * An input word gets all syllables of the flite words aligned to it; its span runs from its
//    first segment's start to its last segment's end. A word that produced no speech has
//    start == end == the previous word's end (0 for a leading one).
// Determinism: timing is deterministic by itself; the waveform is not, because flite's MLSA
// vocoder draws its noise excitation from the C library's rand(). We reseed rand() with a fixed
// seed before each synthesis (under the flite mutex), so the same words give the same samples.
// Times: a segment starts where the previous one in the Segment relation ends ("end" feature).
// Vowels are the segments whose phoneset feature ph_vc is "+"; a syllable without a vowel
// ("'ll" -> "l") has its vowel onset at its start.
#include "synth/speech.h"

#include <flite/flite.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "synth/error.h"
#include "synth/export.h"

extern "C" cst_voice* register_cmu_us_slt(const char* voxdir);

namespace gesturelab::synth {
namespace {

constexpr unsigned kRandSeed = 20060306;

// flite keeps global state (and is not documented as thread-safe): synthesis is serialised.
std::mutex& fliteMutex() {
  static std::mutex m;
  return m;
}

// Called with fliteMutex() held.
cst_voice* sltVoice() {
  static std::once_flag initOnce;
  std::call_once(initOnce, [] { flite_init(); });
  // Registering the voice loads its models: done once, the voice is reused for every utterance.
  static cst_voice* const voice = register_cmu_us_slt(nullptr);
  if (voice == nullptr) throw SynthError("flite: cannot register the cmu_us_slt voice");
  return voice;
}

struct UttDeleter {
  void operator()(cst_utterance* u) const { delete_utterance(u); }
};
using UttPtr = std::unique_ptr<cst_utterance, UttDeleter>;

std::string str(const char* s) { return s == nullptr ? std::string() : std::string(s); }

std::string featString(const cst_item* item, const char* name) {
  if (item == nullptr || !item_feat_present(item, name)) return {};
  return str(item_feat_string(item, name));
}

// Lower-case ASCII letters and digits only: the form used to compare flite's strings with ours.
std::string normalise(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c < 0x80 && std::isalnum(c)) out.push_back(static_cast<char>(std::tolower(c)));
  }
  return out;
}

struct Piece {
  std::string text;  // a white-space free part of an input word
  int word = -1;     // index of the input word
};

// Monotone greedy alignment of flite strings (token or word names) to pieces. A name found in
// the current piece (after what was already matched there) or in one of the next few pieces goes
// there; one found nowhere (e.g. "forty" for "42") stays in the current piece unless that piece
// is already completely matched, in which case it starts the next one.
std::vector<int> greedyAlign(const std::vector<std::string>& names,
                             const std::vector<Piece>& pieces) {
  constexpr size_t kLookahead = 4;
  std::vector<std::string> norm;
  norm.reserve(pieces.size());
  for (const Piece& p : pieces) norm.push_back(normalise(p.text));
  std::vector<int> out;
  out.reserve(names.size());
  size_t cur = 0;     // current piece
  size_t offset = 0;  // characters of norm[cur] already matched
  bool used = false;  // something was aligned to the current piece
  for (const std::string& name : names) {
    const std::string n = normalise(name);
    bool matched = false;
    if (!n.empty()) {
      for (size_t j = cur; j < pieces.size() && j < cur + kLookahead; ++j) {
        const size_t from = (j == cur) ? offset : 0;
        const size_t pos = norm[j].find(n, from);
        if (pos != std::string::npos) {
          if (j != cur) used = false;
          cur = j;
          offset = pos + n.size();
          matched = true;
          break;
        }
      }
    }
    if (!matched && used && offset >= norm[cur].size() && cur + 1 < pieces.size()) {
      ++cur;
      offset = 0;
    }
    used = true;
    out.push_back(static_cast<int>(cur));
  }
  return out;
}

// Maps Token items to pieces by their white space; empty if that does not fit the pieces.
std::unordered_map<const cst_item*, int> mapTokensByWhitespace(cst_relation* tokens,
                                                               const std::vector<Piece>& pieces) {
  std::unordered_map<const cst_item*, int> map;
  std::vector<std::vector<const cst_item*>> perPiece(pieces.size());
  long p = -1;
  for (cst_item* t = relation_head(tokens); t != nullptr; t = item_next(t)) {
    if (p < 0 || !featString(t, "whitespace").empty()) ++p;
    if (p >= static_cast<long>(pieces.size())) return {};
    perPiece[static_cast<size_t>(p)].push_back(t);
    map[t] = static_cast<int>(p);
  }
  if (p + 1 != static_cast<long>(pieces.size())) return {};
  // Check: the piece's text is its tokens' surfaces put together, or at least contains their
  // letters and digits in order (flite may drop a period: "Mr." -> token "Mr").
  for (size_t i = 0; i < pieces.size(); ++i) {
    std::string surface;
    for (const cst_item* t : perPiece[i])
      surface += featString(t, "prepunctuation") + featString(t, "name") + featString(t, "punc");
    if (surface == pieces[i].text) continue;
    const std::string norm = normalise(pieces[i].text);
    size_t offset = 0;
    for (const cst_item* t : perPiece[i]) {
      const std::string n = normalise(featString(t, "name"));
      if (n.empty()) continue;
      const size_t pos = norm.find(n, offset);
      if (pos == std::string::npos) return {};
      offset = pos + n.size();
    }
  }
  return map;
}

// For each item of the Word relation (in order), the index of the piece it belongs to.
std::vector<int> alignWords(cst_utterance* utt, const std::vector<cst_item*>& fliteWords,
                            const std::vector<Piece>& pieces) {
  std::vector<const cst_item*> parents;
  parents.reserve(fliteWords.size());
  bool allHaveTokens = true;
  for (cst_item* w : fliteWords) {
    const cst_item* asToken = item_as(w, "Token");
    const cst_item* tok = asToken != nullptr ? item_parent(asToken) : nullptr;
    if (tok == nullptr) allHaveTokens = false;
    parents.push_back(tok);
  }
  cst_relation* tokens = utt_relation(utt, "Token");
  if (allHaveTokens && tokens != nullptr) {
    const auto map = mapTokensByWhitespace(tokens, pieces);
    if (!map.empty()) {
      std::vector<int> out;
      out.reserve(fliteWords.size());
      bool ok = true;
      for (const cst_item* tok : parents) {
        const auto it = map.find(tok);
        if (it == map.end()) {
          ok = false;
          break;
        }
        out.push_back(it->second);
      }
      if (ok) return out;
    }
    // Greedy on the token names; the words follow their tokens.
    std::vector<const cst_item*> tokenItems;
    std::vector<std::string> names;
    for (cst_item* t = relation_head(tokens); t != nullptr; t = item_next(t)) {
      tokenItems.push_back(t);
      names.push_back(featString(t, "name"));
    }
    const std::vector<int> tokenPiece = greedyAlign(names, pieces);
    std::unordered_map<const cst_item*, int> map2;
    for (size_t i = 0; i < tokenItems.size(); ++i) map2[tokenItems[i]] = tokenPiece[i];
    std::vector<int> out;
    out.reserve(fliteWords.size());
    bool ok = true;
    for (const cst_item* tok : parents) {
      const auto it = map2.find(tok);
      if (it == map2.end()) {
        ok = false;
        break;
      }
      out.push_back(it->second);
    }
    if (ok) return out;
  }
  // Last resort: the word names themselves.
  std::vector<std::string> names;
  names.reserve(fliteWords.size());
  for (const cst_item* w : fliteWords) names.push_back(featString(w, "name"));
  return greedyAlign(names, pieces);
}

int parseStress(const char* s) {
  if (s == nullptr || s[0] < '0' || s[0] > '9') return 0;
  return std::clamp(s[0] - '0', 0, 2);
}

}  // namespace

SpeechTiming synthesizeSpeech(const std::vector<std::string>& words, const SpeechOptions& options) {
  if (words.empty()) throw SynthError("speech: no words to speak (empty utterance)");

  std::vector<Piece> pieces;
  std::string text;
  for (size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    size_t a = 0;
    while (a < w.size()) {
      while (a < w.size() && std::isspace(static_cast<unsigned char>(w[a]))) ++a;
      size_t b = a;
      while (b < w.size() && !std::isspace(static_cast<unsigned char>(w[b]))) ++b;
      if (b > a) {
        pieces.push_back(Piece{w.substr(a, b - a), static_cast<int>(i)});
        if (!text.empty()) text.push_back(' ');
        text.append(w, a, b - a);
      }
      a = b;
    }
  }
  if (pieces.empty()) throw SynthError("speech: no words to speak (only white space)");

  SpeechTiming out;
  out.words.resize(words.size());
  for (size_t i = 0; i < words.size(); ++i) out.words[i].text = words[i];

  {
    std::lock_guard<std::mutex> lock(fliteMutex());
    cst_voice* voice = sltVoice();
    std::srand(kRandSeed);  // flite's vocoder noise comes from rand(): see the top of the file
    UttPtr utt(flite_synth_text(text.c_str(), voice));
    if (!utt) throw SynthError("flite: synthesis failed for \"" + text + "\"");

    // Phones from the Segment relation, start = previous end.
    std::unordered_map<const cst_item*, size_t> phoneOf;  // Segment item -> index in phones
    if (cst_relation* segs = utt_relation(utt.get(), "Segment")) {
      double prevEnd = 0;
      for (cst_item* s = relation_head(segs); s != nullptr; s = item_next(s)) {
        Phone ph;
        ph.name = featString(s, "name");
        ph.start = prevEnd;
        ph.end = std::max(prevEnd, static_cast<double>(item_feat_float(s, "end")));
        prevEnd = ph.end;
        phoneOf[s] = out.phones.size();
        out.phones.push_back(std::move(ph));
      }
    }

    std::vector<cst_item*> fliteWords;
    if (cst_relation* wr = utt_relation(utt.get(), "Word")) {
      for (cst_item* w = relation_head(wr); w != nullptr; w = item_next(w)) fliteWords.push_back(w);
    }
    const std::vector<int> wordPiece = alignWords(utt.get(), fliteWords, pieces);

    for (size_t k = 0; k < fliteWords.size(); ++k) {
      const int wi = pieces[static_cast<size_t>(wordPiece[k])].word;
      const cst_item* sw = item_as(fliteWords[k], "SylStructure");
      for (cst_item* syl = sw != nullptr ? item_daughter(sw) : nullptr; syl != nullptr;
           syl = item_next(syl)) {
        Syllable sy;
        sy.word = wi;
        sy.stress = parseStress(ffeature_string(syl, "stress"));
        bool any = false, vowel = false;
        for (cst_item* seg = item_daughter(syl); seg != nullptr; seg = item_next(seg)) {
          const auto it = phoneOf.find(item_as(seg, "Segment"));
          if (it == phoneOf.end()) continue;
          Phone& ph = out.phones[it->second];
          ph.word = wi;
          if (!any) sy.start = ph.start;
          sy.end = ph.end;
          any = true;
          if (!vowel && std::strcmp(ffeature_string(seg, "ph_vc"), "+") == 0) {
            sy.vowel_onset = ph.start;
            vowel = true;
          }
        }
        if (!any) continue;
        if (!vowel) sy.vowel_onset = sy.start;
        out.words[static_cast<size_t>(wi)].syllables.push_back(
            static_cast<int>(out.syllables.size()));
        out.syllables.push_back(sy);
      }
    }

    if (out.syllables.empty()) throw SynthError("speech: nothing speakable in \"" + text + "\"");

    out.duration = out.phones.empty() ? 0.0 : out.phones.back().end;

    if (const cst_wave* wave = utt_wave(utt.get())) {
      out.sample_rate = wave->sample_rate;
      if (options.audio && wave->num_samples > 0 && wave->samples != nullptr) {
        const int ch = std::max(1, wave->num_channels);
        out.samples.resize(static_cast<size_t>(wave->num_samples));
        for (size_t i = 0; i < out.samples.size(); ++i)
          out.samples[i] = wave->samples[i * static_cast<size_t>(ch)];
      }
    }
  }

  double prevEnd = 0;
  for (SpokenWord& w : out.words) {
    if (w.syllables.empty()) {
      w.start = w.end = w.stress_time = prevEnd;
      continue;
    }
    const Syllable& first = out.syllables[static_cast<size_t>(w.syllables.front())];
    w.start = first.start;
    w.end = out.syllables[static_cast<size_t>(w.syllables.back())].end;
    w.stress_time = first.vowel_onset;
    for (int s : w.syllables) {
      if (out.syllables[static_cast<size_t>(s)].stress == 1) {
        w.stress_time = out.syllables[static_cast<size_t>(s)].vowel_onset;
        break;
      }
    }
    prevEnd = w.end;
  }
  return out;
}

void writeWav(const SpeechTiming& speech, const std::string& path) {
  if (speech.samples.empty())
    throw SynthError(SourceLocation{path, 0, 0}, "no audio to write (synthesise with audio on)");
  if (speech.sample_rate <= 0)
    throw SynthError(SourceLocation{path, 0, 0},
                     "invalid sample rate " + std::to_string(speech.sample_rate));
  const uint64_t dataBytes = 2ULL * speech.samples.size();
  if (dataBytes > 0xFFFFFFFFULL - 36)
    throw SynthError(SourceLocation{path, 0, 0}, "audio too long for a WAV file");

  std::string bytes;
  bytes.reserve(44 + dataBytes);
  auto u32 = [&bytes](uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  };
  auto u16 = [&bytes](uint32_t v) {
    for (int i = 0; i < 2; ++i) bytes.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  };
  const uint32_t rate = static_cast<uint32_t>(speech.sample_rate);
  bytes += "RIFF";
  u32(static_cast<uint32_t>(36 + dataBytes));
  bytes += "WAVE";
  bytes += "fmt ";
  u32(16);        // fmt chunk size
  u16(1);         // PCM
  u16(1);         // mono
  u32(rate);      // sample rate
  u32(rate * 2);  // byte rate
  u16(2);         // block align
  u16(16);        // bits per sample
  bytes += "data";
  u32(static_cast<uint32_t>(dataBytes));
  for (int16_t s : speech.samples) u16(static_cast<uint16_t>(s));
  writeFileAtomically(path, bytes);
}

}  // namespace gesturelab::synth
