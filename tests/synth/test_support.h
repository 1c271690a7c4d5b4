// Shared fixtures for the synthesis tests: the built-in lexicon, agent and utterances, with the
// (deterministic) flite timing of each utterance computed once per process.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "synth/agent.h"
#include "synth/apml.h"
#include "synth/lexicon.h"
#include "synth/speech.h"
#include "synth/synthesize.h"
#include "tests/test_data.h"

namespace gesturelab::synth::testing {

inline const Lexicon& builtinLexicon() {
  static const Lexicon lex = Lexicon::load(test_data::dataDir().lexiconDir());
  return lex;
}

inline const AgentProfile& defaultAgent() {
  static const AgentProfile agent = loadAgentProfile(test_data::dataDir().agentFile());
  return agent;
}

inline const std::vector<std::string>& builtinUtteranceNames() {
  static const std::vector<std::string> names = {"gurley_brown", "fig2", "short_offer", "weekend",
                                                 "small_box"};
  return names;
}

struct Utterance {
  Apml apml;
  SpeechTiming speech;
};

inline const Utterance& utterance(const std::string& name) {
  static std::map<std::string, Utterance> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    Utterance u;
    u.apml = loadApml(test_data::dataDir().utterance(name));
    SpeechOptions so;
    so.audio = false;
    u.speech = synthesizeSpeech(u.apml.words, so);
    it = cache.emplace(name, std::move(u)).first;
  }
  return it->second;
}

inline Animation synthesizeBuiltin(const std::string& name, const Expressivity& expr,
                                   int fps = 25) {
  const Utterance& u = utterance(name);
  SynthesisOptions options;
  options.fps = fps;
  return synthesize(u.apml, u.speech, builtinLexicon(), defaultAgent(), expr, options);
}

}  // namespace gesturelab::synth::testing
