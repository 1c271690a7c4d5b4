#include "synth/gesture_planner.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <glm/geometric.hpp>
#include <set>
#include <string>

namespace gesturelab::synth {
namespace {

constexpr double kEps = 1e-6;

// The word whose stressed syllable the stroke ends on. An emphasis marks its own word (the last
// one when it spans several: the nuclear accent). Any other matched tag (a performative with a
// rule, say) uses the first emphasis nested inside it, or else its last word.
int affiliateWord(const Apml& apml, int tag_index) {
  const ApmlTag& tag = apml.tags[tag_index];
  if (tag.element != "emphasis") {
    for (const ApmlTag& inner : apml.tags) {
      if (&inner != &tag && inner.element == "emphasis" && inner.first_word >= tag.first_word &&
          inner.last_word <= tag.last_word && inner.last_word >= inner.first_word)
        return inner.last_word;
    }
  }
  return tag.last_word;
}

std::array<bool, 2> handsUsed(Handedness h) {
  switch (h) {
    case Handedness::Right:
      return {true, false};
    case Handedness::Left:
      return {false, true};
    case Handedness::Both:
      return {true, true};
  }
  return {true, false};
}

// The agent's settings the planning steps read: `expr` as given, `nominal` the agent's generic
// execution (spc = tmp = 0) on which the choice of gestures and repeats is made.
struct PlanSettings {
  const AgentProfile& agent;
  const Expressivity& expr;
  Expressivity nominal;
};

PlanSettings planSettings(const AgentProfile& agent, const Expressivity& expr) {
  // Which gestures are performed is decided on the agent's generic execution (spc = tmp = 0):
  // Spatial and Temporal Extent change how a gesture is performed, not whether it is.
  // Weak power's slower strokes (docs/design.md "PWR") are left out for the same reason.
  PlanSettings ps{agent, expr, expr};
  ps.nominal.spc = 0.0;
  ps.nominal.tmp = 0.0;
  ps.nominal.pwr = std::max(0.0, expr.pwr);
  return ps;
}

// Step 1, Overall Activation filter and prototype matching (GesturePlanner, §5.3): one candidate
// per tag that passes the filter, matches a prototype and has a spoken affiliate, concretized per
// hand with its stroke durations; sorted by stroke end (stable: ties keep the tag order).
std::vector<PlannedGesture> matchCandidates(const Apml& apml, const SpeechTiming& speech,
                                            const Lexicon& lexicon, const PlanSettings& ps) {
  std::vector<PlannedGesture> candidates;
  for (int i = 0; i < static_cast<int>(apml.tags.size()); ++i) {
    const ApmlTag& tag = apml.tags[i];
    if (!passesActivation(tag, ps.expr.oac)) continue;
    const GesturePrototype* proto = lexicon.match(tag);
    if (proto == nullptr) continue;
    const int word = affiliateWord(apml, i);
    if (word < 0 || word >= static_cast<int>(speech.words.size())) continue;
    const SpokenWord& w = speech.words[word];
    if (w.end <= w.start) continue;  // a silent token carries no accent
    PlannedGesture g;
    g.prototype = proto;
    g.tag = i;
    g.affiliate_word = word;
    g.intensity = tag.intensity;
    g.stroke_end = w.stress_time;
    g.uses = handsUsed(proto->hands);
    for (int s = 0; s < 2; ++s)
      if (g.uses[s]) g.keys[s] = concretize(*proto, kSides[s], ps.agent, ps.expr);
    g.stroke_duration = 0;
    g.nominal_stroke_duration = 0;
    for (int s = 0; s < 2; ++s) {
      if (!g.uses[s]) continue;
      g.stroke_duration = std::max(g.stroke_duration, strokeDuration(g.keys[s], ps.agent, ps.expr));
      g.nominal_stroke_duration =
          std::max(g.nominal_stroke_duration,
                   strokeDuration(concretize(*proto, kSides[s], ps.agent, ps.nominal), ps.agent,
                                  ps.nominal));
    }
    candidates.push_back(std::move(g));
  }
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const PlannedGesture& a, const PlannedGesture& b) { return a.stroke_end < b.stroke_end; });
  return candidates;
}

// Step 2, selection by hand availability: drops the candidates (sorted by stroke end) that
// cannot be performed. A hand is busy until the previous stroke end plus the minimal hold; the
// next stroke must start after it with a minimal preparation (judged on the generic timing; the
// MotorPlanner shortens a slower stroke that would not fit). Earlier gestures win (they are
// already under way).
std::vector<PlannedGesture> selectByHandAvailability(std::vector<PlannedGesture> candidates) {
  std::vector<PlannedGesture> selected;
  std::array<double, 2> busy_until{0.0, 0.0};
  for (PlannedGesture& g : candidates) {
    const double stroke_start = g.stroke_end - g.nominal_stroke_duration;
    bool fits = stroke_start >= kMinPreparation * 0.5;
    for (int s = 0; s < 2; ++s)
      if (g.uses[s] && stroke_start < busy_until[s] + kMinPreparation) fits = false;
    if (!fits) continue;
    for (int s = 0; s < 2; ++s)
      if (g.uses[s]) busy_until[s] = g.stroke_end + kMinHold;
    selected.push_back(std::move(g));
  }
  return selected;
}

// Whether a repeat of g's stroke with amplitude f, ending at t (s), has time for its return and
// stroke after `prev` (s) plus the minimal hold; with `generic`, on the agent's generic timing
// (spc = tmp = 0).
bool repeatFits(const PlannedGesture& g, double t, double prev, double f, const PlanSettings& ps,
                bool generic) {
  double need = 0;
  for (int s = 0; s < 2; ++s) {
    if (!g.uses[s]) continue;
    const RepeatTiming rt =
        generic ? repeatTiming(concretize(*g.prototype, kSides[s], ps.agent, ps.nominal), f,
                               ps.agent, ps.nominal)
                : repeatTiming(g.keys[s], f, ps.agent, ps.expr);
    need = std::max(need, rt.stroke + rt.back);
  }
  return t - need >= prev + kMinHold;
}

// Step 3a, superposition of beats (§5.1: "a beat superimposed onto the post-stroke hold of the
// deictic gesture"): each beat that directly follows gesture i on the same hand(s) within the
// horizon is removed from `gestures` and returned as a repetition of gesture i's stroke, with the
// largest amplitude of kRepeatAmplitudes that fits in time; the first beat that fits none stops
// the superposition. Like the choice of gestures, this is decided on the generic timing (the
// MotorPlanner squeezes a slower repeat into the time there is).
std::vector<Repetition> superimposeBeats(std::vector<PlannedGesture>& gestures, int i,
                                         double horizon, const PlanSettings& ps) {
  const PlannedGesture& g = gestures[i];
  std::vector<Repetition> superimposed;
  while (i + 1 < static_cast<int>(gestures.size())) {
    const PlannedGesture& b = gestures[i + 1];
    const bool same_hands = (!b.uses[0] || g.uses[0]) && (!b.uses[1] || g.uses[1]);
    if (!isBeat(*b.prototype) || !same_hands || b.stroke_end > g.stroke_end + horizon + kEps) break;
    const double prev = superimposed.empty() ? g.stroke_end : superimposed.back().t;
    double amplitude = 0;
    for (double f : kRepeatAmplitudes) {
      if (repeatFits(g, b.stroke_end, prev, f, ps, true)) {
        amplitude = f;
        break;
      }
    }
    if (amplitude == 0) break;
    superimposed.push_back({b.stroke_end, repetitionAmplitude(amplitude, ps.expr.rep)});
    gestures.erase(gestures.begin() + i + 1);
  }
  return superimposed;
}

// Latest stroke end (s) for a full repeat of gesture i: within the horizon, and early enough
// that the next gesture on each of its hands keeps its preparation and the hold before it.
double repetitionLimit(const std::vector<PlannedGesture>& gestures, int i, double horizon) {
  const PlannedGesture& g = gestures[i];
  double limit = g.stroke_end + horizon;
  for (int s = 0; s < 2; ++s) {
    if (!g.uses[s]) continue;
    if (const int j = nextOnHand(gestures, i, s); j >= 0)
      limit = std::min(
          limit, gestures[j].stroke_end - gestures[j].stroke_duration - kMinPreparation - kMinHold);
  }
  return limit;
}

// English function words (articles, pronouns, prepositions, conjunctions, auxiliaries and
// modals, with their contractions): their syllables carry no stroke repetition unless the word
// has a pitch accent (docs/design.md "REP"). Lower case, apostrophes removed.
bool isFunctionWord(std::string word) {
  static const std::set<std::string> kWords = {
      "a",      "an",     "the",    "and",   "or",    "but",   "nor",    "if",       "of",
      "to",     "in",     "on",     "at",    "for",   "with",  "by",     "from",     "up",
      "about",  "into",   "over",   "as",    "than",  "so",    "that",   "thats",    "this",
      "these",  "those",  "what",   "which", "who",   "whom",  "whose",  "whatever", "when",
      "where",  "why",    "how",    "i",     "im",    "ill",   "ive",    "id",       "me",
      "my",     "mine",   "myself", "you",   "youre", "youll", "your",   "yours",    "yourself",
      "he",     "him",    "his",    "she",   "her",   "hers",  "it",     "its",      "we",
      "us",     "our",    "ours",   "they",  "them",  "their", "theirs", "is",       "am",
      "are",    "was",    "were",   "be",    "been",  "being", "do",     "does",     "did",
      "dont",   "doesnt", "didnt",  "have",  "has",   "had",   "will",   "would",    "shall",
      "should", "can",    "cant",   "could", "may",   "might", "must",   "lets",     "not",
      "just",   "there",  "then"};
  std::string w;
  for (char c : word)
    if (std::isalpha(static_cast<unsigned char>(c)))
      w += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return kWords.count(w) > 0;
}

// Whether a syllable can carry a repeated stroke (docs/design.md "REP"): the stressed syllable
// of a word with a pitch accent (an emphasis ends on it), or a primary-stressed syllable of a
// content word. Secondary stress and function words without an accent do not count.
bool carriesRepetition(const Syllable& syl, const SpeechTiming& speech,
                       const std::vector<bool>& accented) {
  if (syl.word < 0 || syl.word >= static_cast<int>(speech.words.size())) return false;
  const SpokenWord& w = speech.words[syl.word];
  if (accented[syl.word]) return std::abs(syl.vowel_onset - w.stress_time) < kEps;
  return syl.stress == 1 && !isFunctionWord(w.text);
}

// Per word: whether an emphasis ends on it (its pitch accent).
std::vector<bool> accentedWords(const Apml& apml, const SpeechTiming& speech) {
  std::vector<bool> accented(speech.words.size(), false);
  for (const ApmlTag& tag : apml.tags)
    if (tag.element == "emphasis" && tag.last_word >= 0 &&
        tag.last_word < static_cast<int>(accented.size()))
      accented[tag.last_word] = true;
  return accented;
}

// Step 3b, stroke expansion (§5.3 Repetition): fills g.repetitions in time order with the
// superimposed beats and with repeats whose stroke ends fall on the syllables after the
// affiliate that carry a repetition (carriesRepetition), up to `limit` (s), each with the
// largest amplitude of kRepeatAmplitudes whose return and stroke fit in the time since the last
// stroke end (then scaled by repetitionAmplitude), leaving every superimposed beat its time.
void expandStroke(PlannedGesture& g, const std::vector<Repetition>& superimposed, double limit,
                  const SpeechTiming& speech, const std::vector<bool>& accented,
                  const PlanSettings& ps) {
  // A repeat on another stressed syllable must leave each superimposed beat its time.
  auto blocksSuperimposed = [&](double t) {
    for (const Repetition& b : superimposed)
      if (b.t > t + kEps && !repeatFits(g, b.t, t, b.amplitude, ps, true)) return true;
    return false;
  };
  double last = g.stroke_end;
  size_t next_beat = 0;
  for (const Syllable& syl : speech.syllables) {
    const double t = syl.vowel_onset;
    if (next_beat < superimposed.size() && t >= superimposed[next_beat].t - kEps) {
      g.repetitions.push_back(superimposed[next_beat]);
      last = superimposed[next_beat++].t;
      continue;
    }
    if (!carriesRepetition(syl, speech, accented) || syl.word == g.affiliate_word) continue;
    if (t <= g.stroke_end + kEps) continue;
    if (t > limit + kEps) break;
    if (blocksSuperimposed(t)) continue;
    // The largest amplitude whose return and stroke fit (the whole stroke when there is time).
    double fit = 0;
    for (double f : kRepeatAmplitudes) {
      if (repeatFits(g, t, last, f, ps, false)) {
        fit = f;
        break;
      }
    }
    if (fit == 0) continue;
    g.repetitions.push_back({t, repetitionAmplitude(fit, ps.expr.rep)});
    last = t;
  }
  for (; next_beat < superimposed.size(); ++next_beat)
    g.repetitions.push_back(superimposed[next_beat]);
}

// Step 4, rest phases with the Fluidity threshold (§5.3): after a gesture a hand retracts to
// rest only if the pause before its next gesture reaches the threshold and leaves time to get
// there; below it, the hold flows straight into the next preparation — except at low fluidity
// (flt < 0, docs/design.md "FLT"), where the hand heads towards rest as far as the time allows
// and turns into the next preparation from there (a partial retraction), if that is at least
// partialRetractionMinimum(flt) of the way. After the last gesture of a hand it always retracts.
// `rest_pose`: the rest key pose per hand.
void scheduleRests(GesturePlan& plan, const KeyPose (&rest_pose)[2], const PlanSettings& ps) {
  const AgentProfile& agent = ps.agent;
  const double b = fittsB(agent, ps.expr.tmp);
  const double min_fraction = partialRetractionMinimum(ps.expr.flt);
  for (int i = 0; i < static_cast<int>(plan.gestures.size()); ++i) {
    PlannedGesture& g = plan.gestures[i];
    const double last_end = g.repetitions.empty() ? g.stroke_end : g.repetitions.back().t;
    for (int s = 0; s < 2; ++s) {
      g.retract[s] = true;
      g.retract_fraction[s] = 1.0;
      if (!g.uses[s]) continue;
      const int j = nextOnHand(plan.gestures, i, s);
      if (j < 0) continue;
      const GestureKeys& k = g.keys[s];
      const glm::dvec3& rest = rest_pose[s].target;
      const double hold_end = last_end + postStrokeHold(agent, ps.expr.flt);
      const double to_rest = transitionStretch(ps.expr.flt) *
                             fittsTime(agent, b, glm::length(k.frames.back().target - rest));
      // Latest time the hand must leave for gesture j: its stroke start minus a preparation
      // from rest.
      const PlannedGesture& n = plan.gestures[j];
      const double stroke_start = n.stroke_end - n.stroke_duration;
      const double must_leave_by =
          stroke_start - preparationDuration(n.keys[s], rest, agent, ps.expr);
      const double pause = must_leave_by - hold_end;
      g.retract[s] = pause >= plan.retract_threshold && pause >= to_rest;
      if (g.retract[s] || min_fraction >= 1.0) continue;
      // Partial retraction: the largest fraction, in steps of 0.05, whose movement towards rest
      // and on to the next gesture's first key fits before that gesture's stroke start.
      const KeyPose& held = k.frames[firstRetraction(k) - 1];
      const glm::dvec3& next_first = n.keys[s].frames.front().target;
      for (double r = 0.95; r >= min_fraction - 1e-9; r -= 0.05) {
        const glm::dvec3 via = towardsRest(held, rest_pose[s], r).target;
        if (hold_end + viaTiming(agent, b, held.target, via, next_first).second <= stroke_start) {
          g.retract[s] = true;
          g.retract_fraction[s] = r;
          break;
        }
      }
    }
  }
}

}  // namespace

bool isBeat(const GesturePrototype& proto) { return proto.name == "beat"; }

bool passesActivation(const ApmlTag& tag, double oac) {
  // §5.3 Overall Activation: "the deictic gesture will only be matched if the agent has an
  // overall activation threshold >= 0.4"; oac = 0 means no nonverbal behaviour at all.
  return oac > 0.0 && tag.intensity <= oac;
}

double retractThreshold(const AgentProfile& agent, double flt) {
  // §5.3 Fluidity: "larger fluidity increases the minimum timing threshold for retracting arms".
  return agent.retract_threshold_base + agent.retract_threshold_gain * flt;
}

double repetitionHorizon(const AgentProfile& agent, double rep) {
  // §5.3 Repetition: rep widens or narrows the stroke-expansion lookahead (docs/design.md).
  return agent.repetition_h0 * (1.0 + rep);
}

GesturePlan planGestures(const Apml& apml, const SpeechTiming& speech, const Lexicon& lexicon,
                         const AgentProfile& agent, const Expressivity& expr) {
  const PlanSettings ps = planSettings(agent, expr);
  GesturePlan plan;
  plan.retract_threshold = retractThreshold(agent, expr.flt);
  plan.horizon = repetitionHorizon(agent, expr.rep);
  plan.gestures = selectByHandAvailability(matchCandidates(apml, speech, lexicon, ps));
  const KeyPose rest_pose[2] = {
      concretize(lexicon.rest(), Side::Right, agent, expr, true).frames.at(0),
      concretize(lexicon.rest(), Side::Left, agent, expr, true).frames.at(0)};
  // Step 3, repetition by stroke expansion (§5.3), gesture by gesture.
  if (plan.horizon > 0.0) {
    const std::vector<bool> accented = accentedWords(apml, speech);
    for (int i = 0; i < static_cast<int>(plan.gestures.size()); ++i) {
      const std::vector<Repetition> superimposed =
          superimposeBeats(plan.gestures, i, plan.horizon, ps);
      const double limit = repetitionLimit(plan.gestures, i, plan.horizon);
      expandStroke(plan.gestures[i], superimposed, limit, speech, accented, ps);
    }
  }
  scheduleRests(plan, rest_pose, ps);
  return plan;
}

}  // namespace gesturelab::synth
