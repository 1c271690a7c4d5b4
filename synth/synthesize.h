// The synthesis pipeline of §4 (Fig. 1): APML + speech timing -> GesturePlanner ->
// MotorPlanner -> Interpolator -> Animation.
#pragma once

#include <cstdint>
#include <string>

#include "synth/agent.h"
#include "synth/animation.h"
#include "synth/apml.h"
#include "synth/expressivity.h"
#include "synth/lexicon.h"
#include "synth/speech.h"

namespace gesturelab::synth {

// The frame rates synthesis accepts, frames per second (closed range).
inline constexpr int kMinSynthesisFps = 1;
inline constexpr int kMaxSynthesisFps = 240;

struct SynthesisOptions {
  int fps = 25;            // kMinSynthesisFps .. kMaxSynthesisFps
  std::uint64_t seed = 1;  // ADDNOISE
};

// Pure: from values to a value. Validates `expr` (SynthError naming the out-of-range field) and
// options.fps.
Animation synthesize(const Apml& apml, const SpeechTiming& speech, const Lexicon& lexicon,
                     const AgentProfile& agent, const Expressivity& expr,
                     const SynthesisOptions& options = {});

// Everything a caller needs for one utterance file: loads the APML, runs flite (audio kept when
// `audio` is true), synthesizes.
Animation synthesizeFile(const std::string& apml_path, const Lexicon& lexicon,
                         const AgentProfile& agent, const Expressivity& expr, bool audio,
                         const SynthesisOptions& options = {});

}  // namespace gesturelab::synth
