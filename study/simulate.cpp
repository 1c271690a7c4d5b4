#include "study/simulate.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string_view>
#include <vector>

#include "base/iso_time.h"
#include "study/error.h"
#include "study/runner_db.h"
#include "study/server.h"

namespace gesturelab::study {
namespace {

// xoshiro256** (Blackman & Vigna 2018), seeded through splitmix64: the draws are explicit so
// that a seed gives the same study with every standard library (std::*_distribution is
// implementation-defined).
class Draws {
 public:
  explicit Draws(std::uint64_t seed) {
    for (std::uint64_t& s : s_) s = splitmix(seed);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform on [0, 1): the top 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform on {0, ..., n-1}, n >= 1 (rejection sampling, no modulo bias).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x = next();
    while (x >= limit) x = next();
    return x % n;
  }
  bool chance(double p) { return uniform() < p; }
  // Approximately standard normal: the Irwin-Hall sum of 12 uniforms less 6 (range ±6).
  double normal() {
    double sum = 0;
    for (int i = 0; i < 12; ++i) sum += uniform();
    return sum - 6;
  }
  // Index drawn with probability weights[i] / sum(weights) (weights >= 0, some > 0).
  template <class Weights>
  std::size_t categorical(const Weights& weights) {
    double total = 0;
    for (double w : weights) total += w;
    double u = uniform() * total;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      if (u < weights[i]) return i;
      u -= weights[i];
    }
    for (std::size_t i = weights.size(); i-- > 0;)  // rounding: the last positive weight
      if (weights[i] > 0) return i;
    return 0;
  }
  template <class T>
  void shuffle(std::vector<T>& v) {  // Fisher-Yates
    for (std::size_t i = v.size(); i > 1; --i) {
      const std::size_t j = below(i);
      T tmp = v[i - 1];
      v[i - 1] = v[j];
      v[j] = tmp;
    }
  }

  static std::uint64_t splitmix(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

constexpr int kUnknown = -1;

// Response time (ms) past watching every clip of the trial once (their durations in the set):
// log-normal, median and log-sd below.
constexpr double kForcedChoiceMedianExtraMs = 4000, kRankingMedianExtraMs = 9000;
constexpr double kResponseTimeLogSd = 0.5;
// Replays: each further play happens with this probability, up to the maximum.
constexpr double kReplayChance = 0.25;
constexpr int kMaxReplays = 4;
// The first participant registers at this time; each next one kParticipantSpacingS later. They
// read the consent and instructions for kInstructionsMs; the next trial loads kTrialLoadMs after
// an answer.
constexpr std::int64_t kStudyStartEpochS = 1767258000;  // 2026-01-01T09:00:00Z
constexpr std::int64_t kParticipantSpacingS = 900;
constexpr std::int64_t kInstructionsMs = 60000, kTrialLoadMs = 1500;
// The observer's draws are seeded with the participant's seed xor this ("answers"): xoshiro's
// state from SplitMix64 of the seed itself would be the first draws of planTrials' own stream.
constexpr std::uint64_t kAnswerStream = 0x616e7377657273ULL;
// What the simulated sessions send as STUDY_ID (PROLIFIC_PID is participants.external_id).
constexpr const char* kSimulatedStudyId = "simulate";

std::string str(std::string_view v) { return std::string(v); }
std::string opposite(const std::string& direction) {
  return direction == "increase" ? "decrease" : "increase";
}

template <std::size_t N>
int indexOf(const std::array<std::string_view, N>& names, const std::optional<std::string>& v) {
  if (!v) return kUnknown;
  for (std::size_t i = 0; i < N; ++i)
    if (names[i] == *v) return static_cast<int>(i);
  return kUnknown;
}

std::int64_t responseTimeMs(Draws& rng, double clips_ms, double median_extra_ms) {
  const double extra = median_extra_ms * std::exp(kResponseTimeLogSd * rng.normal());
  return static_cast<std::int64_t>(std::llround(clips_ms + extra));
}

std::int64_t plays(Draws& rng, std::size_t clips) {
  auto n = static_cast<std::int64_t>(clips);
  for (int i = 0; i < kMaxReplays && rng.chance(kReplayChance); ++i) ++n;
  return n;
}

// The observer's answer to trial `idx` of the plan (docs/design.md, "Simulated participants").
ResponseRow answer(const PlannedTrial& p, std::int64_t idx, const StimulusSet& set,
                   const Observer& o, Draws& rng) {
  ResponseRow r;
  r.trial_idx = idx;
  double clips_ms = 0;
  for (const std::string& id : p.stimulus_ids) clips_ms += 1000 * set.entry(id).duration;
  if (p.kind == "ranking") {
    // Plackett-Luce over the roles shown: the first place drawn with probability worth / (sum
    // of the worths left), then the next among the rest (Luce 1959; Plackett 1975).
    const int intent = indexOf(kIntents, p.intent);
    std::vector<int> left;
    for (const std::string& id : p.stimulus_ids)
      left.push_back(indexOf(kRoles, set.entry(id).role));
    std::sort(left.begin(), left.end());
    std::vector<std::string> ranking;
    while (!left.empty()) {
      std::vector<double> w;
      for (int role : left) w.push_back(o.worths[intent][role]);
      const std::size_t k = rng.categorical(w);
      ranking.push_back(str(kRoles[left[k]]));
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
    }
    r.ranking = ranking;
    r.rt_ms = responseTimeMs(rng, clips_ms, kRankingMedianExtraMs);
    r.plays = plays(rng, p.stimulus_ids.size());
    return r;
  }
  const int t = indexOf(kDimensions, p.correct_dimension);
  if (p.kind == "attention") {
    const bool pass = rng.chance(o.attention_pass);
    if (pass) {
      r.dimension = p.correct_dimension;
      r.direction = p.correct_direction;
    } else {  // any other dimension, either direction
      int a = static_cast<int>(rng.below(5));
      if (a >= t) ++a;
      r.dimension = str(kDimensions[a]);
      r.direction = rng.chance(0.5) ? "increase" : "decrease";
    }
    r.attention_passed = pass;
  } else {  // forced choice and practice
    const int a = static_cast<int>(rng.categorical(o.confusion[t]));
    r.dimension = str(kDimensions[a]);
    const bool right = a == t ? rng.chance(o.direction_accuracy[t]) : rng.chance(0.5);
    r.direction = right ? *p.correct_direction : opposite(*p.correct_direction);
  }
  r.rt_ms = responseTimeMs(rng, clips_ms, kForcedChoiceMedianExtraMs);
  r.plays = plays(rng, p.stimulus_ids.size());
  return r;
}

// A session as the server's slot count sees it over time (docs/study-runner.md, "Slot hold"):
// it holds its list's slot once completed, and while unfinished until the hold time has passed
// since its last activity (its start or an answer); a session ended by attention checks holds
// none.
struct Session {
  int list = 0;
  std::int64_t start_ms = 0;
  std::vector<std::int64_t> answers_ms;      // in order
  std::optional<std::int64_t> completed_ms;  // the last answer's time
  std::optional<std::int64_t> ended_ms;      // the failing answer's time
};

// The server's held slots per list at `now`, over the sessions started so far. Sessions whose
// part is settled for every later time (completed, ended, or idle past the hold) leave `active`:
// completed ones count in `settled` for good.
class SlotCount {
 public:
  SlotCount(int lists, double hold_minutes)
      : settled_(static_cast<std::size_t>(lists), 0),
        hold_ms_(static_cast<std::int64_t>(hold_minutes * 60000.0)) {}

  std::vector<int> held(std::int64_t now) {
    std::vector<int> held = settled_;
    std::vector<Session> still;
    for (Session& s : active_) {
      const bool completed = s.completed_ms && *s.completed_ms <= now;
      const bool ended = s.ended_ms && *s.ended_ms <= now;
      const auto it = std::upper_bound(s.answers_ms.begin(), s.answers_ms.end(), now);
      const std::int64_t last = it == s.answers_ms.begin() ? s.start_ms : *(it - 1);
      if (holdsSlot(completed, ended, now, last, hold_ms_))
        ++held[static_cast<std::size_t>(s.list)];
      if (completed) {
        ++settled_[static_cast<std::size_t>(s.list)];  // holds its slot for good
        continue;
      }
      if (ended) continue;  // holds none, for good
      if (now - last >= hold_ms_ && it == s.answers_ms.end() && !s.completed_ms && !s.ended_ms)
        continue;  // abandoned, idle past the hold: never again
      still.push_back(std::move(s));
    }
    active_ = std::move(still);
    return held;
  }
  void add(Session s) { active_.push_back(std::move(s)); }

 private:
  std::vector<int> settled_;
  std::int64_t hold_ms_;
  std::vector<Session> active_;
};

}  // namespace

SimulatedStudy loadSimulatedStudy(const std::string& study_file, const std::string& stimuli_dir) {
  SimulatedStudy s;
  if (study_file.empty()) {
    checkStudySet("", "", stimuli_dir);
    s.definition = defaultDefinition(1, "", kDefaultRedirectUrl);
  } else {
    s.definition = readDefinition(study_file);
    checkStudySet(study_file, s.definition.stimuli_dir, stimuli_dir);
  }
  s.set =
      loadStimulusSet(s.definition.stimuli_dir.empty() ? stimuli_dir : s.definition.stimuli_dir);
  s.design = designFromDefinition(s.set, s.definition);
  return s;
}

std::array<int, 6> pairsPerDimension(const StudyDesign& design) {
  std::array<int, 6> n{};
  for (const ChoicePair& p : design.pairs) {
    const int d = indexOf(kDimensions, p.dimension);
    if (d != kUnknown) ++n[static_cast<std::size_t>(d)];
  }
  return n;
}

SimulationSummary simulate(const std::string& db_path, const SimulatedStudy& study,
                           const SimulationOptions& options) {
  if (options.participants < 1 || options.participants > kMaxSimulatedParticipants)
    throw StudyError("--participants", std::to_string(options.participants) + " is outside 1.." +
                                           std::to_string(kMaxSimulatedParticipants));
  const Observer& observer = observerNamed(options.observer);
  const StudyDesign& design = study.design;
  const StudyDefinition& def = study.definition;
  std::array<bool, 3> intents{};
  for (const RankingGroup& g : design.rankings) {
    const int i = indexOf(kIntents, g.intent);
    if (i != kUnknown) intents[static_cast<std::size_t>(i)] = true;
  }
  SimulationSummary summary;
  std::vector<SessionRow> sessions;
  std::vector<SessionEndRow> ends;
  createComplete(db_path, [&](Store& store) {
    // One transaction: the file is not visible under its name until it is complete anyway.
    store.transaction([&] {
      store.setSimulationInfo("observer", observer.name);
      store.setSimulationInfo("seed", std::to_string(options.seed));
      store.setSimulationInfo("participants", std::to_string(options.participants));
      store.setSimulationInfo("study", def.name);
      store.setSimulationInfo("stimuli", study.set.dir);
      for (const ExpectationRow& e : expectedRecognition(observer, pairsPerDimension(design)))
        store.addExpectation(e);
      for (const RankingExpectationRow& e : expectedRanking(observer, intents))
        store.addRankingExpectation(e);
      for (const SetEntry& e : study.set.entries) store.addStimulus(stimulusRow(e));
      SlotCount slots(design.lists, def.slot_hold_minutes);
      std::uint64_t seeds = options.seed;
      for (int i = 0; i < options.participants; ++i) {
        const std::uint64_t seed = Draws::splitmix(seeds) >> 1;  // fits SQLite's signed INTEGER
        Draws rng(seed ^ kAnswerStream);
        char id[32];
        std::snprintf(id, sizeof id, "sim-%05d", i + 1);
        const std::int64_t start_ms = (kStudyStartEpochS + i * kParticipantSpacingS) * 1000;
        char external[24];
        std::snprintf(external, sizeof external, "%016llx",
                      static_cast<unsigned long long>(rng.next()));
        // The server's list and sequence for a participant arriving now with this seed.
        const int list = leastFilledList(slots.held(start_ms));
        const std::vector<PlannedTrial> plan = planTrials(design, list, seed);
        store.addParticipant({id, std::string(external), static_cast<std::int64_t>(seed),
                              base::isoMs(start_ms), std::nullopt});
        for (std::size_t k = 0; k < plan.size(); ++k)
          store.addTrial({id, static_cast<std::int64_t>(k), plan[k].kind, plan[k].stimulus_ids,
                          plan[k].correct_dimension, plan[k].correct_direction, plan[k].intent});
        sessions.push_back({sha256Hex(std::string("simulated session ") + id), id, list,
                            std::string(external), std::string(kSimulatedStudyId), std::nullopt,
                            base::isoMs(start_ms)});
        // An incomplete participant answers the first `answered` trials only (at least one).
        std::size_t answered = plan.size();
        if (rng.chance(observer.incomplete) && plan.size() > 1)
          answered = 1 + rng.below(plan.size() - 1);
        Session session;
        session.list = list;
        session.start_ms = start_ms;
        std::int64_t now_ms = start_ms + kInstructionsMs;
        int failed = 0;
        std::size_t k = 0;
        for (; k < answered; ++k) {
          ResponseRow r = answer(plan[k], static_cast<std::int64_t>(k), study.set, observer, rng);
          r.participant_id = id;
          now_ms += *r.rt_ms;
          r.answered_at = base::isoMs(now_ms);
          store.addResponse(r);
          session.answers_ms.push_back(now_ms);
          // The server ends the session when the failed checks reach the definition's limit.
          if (r.attention_passed == false && design.attention_checks > 0 &&
              ++failed >= def.max_attention_failures) {
            session.ended_ms = now_ms;
            ends.push_back({id, "attention_failed", r.answered_at});
            ++k;
            break;
          }
          now_ms += kTrialLoadMs;
        }
        if (!session.ended_ms && k == plan.size()) {
          session.completed_ms = session.answers_ms.empty() ? start_ms : session.answers_ms.back();
          store.setCompleted(id, base::isoMs(*session.completed_ms));
          ++summary.completed;
        }
        summary.attention_ended += session.ended_ms ? 1 : 0;
        slots.add(std::move(session));
        ++summary.participants;
        summary.trials += static_cast<std::int64_t>(plan.size());
        summary.responses += static_cast<std::int64_t>(k);
      }
    });
    // The runner's tables, as `study serve` writes them (a second connection, as the server's).
    RunnerDb rdb = RunnerDb::open(store.path());
    rdb.transaction([&] {
      const std::string canonical = def.canonicalJson();
      rdb.setInfo("definition_sha256", sha256Hex(canonical));
      rdb.setInfo("definition_name", def.name);
      rdb.setInfo("definition", canonical);
      for (const SessionRow& s : sessions) rdb.addSession(s);
      for (const SessionEndRow& e : ends) rdb.addSessionEnd(e);
    });
  });
  return summary;
}

}  // namespace gesturelab::study
