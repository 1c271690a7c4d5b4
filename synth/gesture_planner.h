// GesturePlanner (§4, §5.3): the Overall Activation filter, prototype matching, power's fist
// blend, stroke expansion for Repetition, and rest-phase scheduling with the Fluidity threshold.
#pragma once

#include "synth/agent.h"
#include "synth/apml.h"
#include "synth/expressivity.h"
#include "synth/lexicon.h"
#include "synth/planning.h"
#include "synth/speech.h"

namespace gesturelab::synth {

// Beats (the lexicon's `beat` prototype) carry rhythm only; within a repetition horizon they are
// superimposed on the gesture before them as a repetition of its stroke (§5.1, §5.3).
bool isBeat(const GesturePrototype& proto);

// docs/design.md OAC filter: a tag is matched iff oac > 0 and intensity <= oac.
bool passesActivation(const ApmlTag& tag, double oac);

// §5.3 Fluidity: minimum pause (seconds) for retracting to rest; rises linearly with flt.
double retractThreshold(const AgentProfile& agent, double flt);
// §5.3 Repetition: lookahead horizon h0 (1 + rep) seconds; rep = -1 never repeats.
double repetitionHorizon(const AgentProfile& agent, double rep);

GesturePlan planGestures(const Apml& apml, const SpeechTiming& speech, const Lexicon& lexicon,
                         const AgentProfile& agent, const Expressivity& expr);

}  // namespace gesturelab::synth
