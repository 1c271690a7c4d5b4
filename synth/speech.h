// Speech timing and audio from flite (US English voice): words, syllables with stress, phones
// and the 16 kHz waveform. The paper used Festival (§4); flite is its embeddable sibling.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gesturelab::synth {

struct Phone {
  std::string name;  // flite phone name ("ay", "pau", ...)
  double start = 0;  // seconds from the start of the utterance
  double end = 0;
  int word = -1;  // index into SpeechTiming::words; -1 for pauses
};

struct Syllable {
  double start = 0, end = 0;  // seconds
  double vowel_onset = 0;     // start of the syllable's vowel, seconds
  int stress = 0;             // lexical stress: 0 none, 1 primary, 2 secondary
  int word = -1;              // index into SpeechTiming::words
};

struct SpokenWord {
  std::string text;            // the APML word this entry aligns to (one entry per APML word)
  double start = 0, end = 0;   // seconds; a word that produced no speech has start == end
  std::vector<int> syllables;  // indices into SpeechTiming::syllables, in order
  // Onset of the vowel of the word's primary-stressed syllable (first syllable if none is
  // stressed); the docs/design.md stroke-synchronisation point. Equals start for silent words.
  double stress_time = 0;
};

struct SpeechTiming {
  std::vector<SpokenWord> words;  // exactly one per input word, same order
  std::vector<Syllable> syllables;
  std::vector<Phone> phones;
  double duration = 0;  // seconds
  int sample_rate = 16000;
  std::vector<int16_t> samples;  // mono PCM; empty unless audio was requested
};

struct SpeechOptions {
  bool audio = true;  // keep the waveform
};

// Runs flite on the words (APML tokens) and aligns its words back to them: punctuation,
// contractions ("that's", "thats"), numbers ("42" -> "forty two") and case are handled so that
// every input word gets the span of the speech it produced. Deterministic.
// Throws SynthError if there is no word to speak.
SpeechTiming synthesizeSpeech(const std::vector<std::string>& words,
                              const SpeechOptions& options = {});

// Writes 16-bit PCM mono WAV. Throws SynthError on I/O failure (no partial file under `path`).
void writeWav(const SpeechTiming& speech, const std::string& path);

}  // namespace gesturelab::synth
