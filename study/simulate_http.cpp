// Simulated participants through the HTTP API (study/simulate_http.h).
#include "study/simulate_http.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "study/error.h"
#include "study/simulate.h"

namespace gesturelab::study {
namespace {

using nlohmann::json;

// The questionnaire's answers (docs/study-runner.md, POST /api/questionnaire), drawn uniformly.
constexpr std::array<const char*, 7> kAgeRanges = {"18-24", "25-34", "35-44",    "45-54",
                                                   "55-64", "65+",   "no_answer"};
constexpr std::array<const char*, 5> kGenders = {"woman", "man", "non_binary", "self_described",
                                                 "no_answer"};
constexpr std::array<const char*, 5> kExperience = {"none", "some", "regular", "expert",
                                                    "no_answer"};

// SplitMix64 (Steele, Lea & Flood 2014): participant k's seed from the run's seed.
std::uint64_t participantSeed(std::uint64_t seed, int k) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(k + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

template <class Array>
const char* pick(const Array& a, ObserverNoise& noise) {
  const auto i = static_cast<std::size_t>(noise.uniform() * static_cast<double>(a.size()));
  return a[std::min(i, a.size() - 1)];
}

// "/media/<sha256>.mp4" -> "<sha256>".
std::string mediaHash(const std::string& url) {
  const std::size_t slash = url.rfind('/');
  const std::size_t dot = url.rfind('.');
  if (slash == std::string::npos || dot == std::string::npos || dot < slash) return url;
  return url.substr(slash + 1, dot - slash - 1);
}

class Participant {
 public:
  Participant(const ServerUrl& url, const std::map<std::string, Cues>& cues,
              const ApiSimulationOptions& o, int k)
      : client_(url), cues_(cues), o_(o), seed_(participantSeed(o.seed, k)), noise_(seed_) {
    char pid[48];
    std::snprintf(pid, sizeof pid, "sim-%llu-%05d", static_cast<unsigned long long>(o.seed), k + 1);
    pid_ = pid;
  }

  // Runs the whole session; fills `out` (its answers, whether it completed).
  void run(ApiSimulationResult& out) {
    ApiReply r = call(
        true,
        "/api/session?PROLIFIC_PID=" + pid_ + "&STUDY_ID=" + o_.study_id + "&SESSION_ID=" + pid_,
        nullptr);
    expect(r, 201, "POST /api/session");
    client_.setToken(r.body.at("token").get<std::string>());
    participant_ = r.body.at("participant").get<std::string>();
    const int count = r.body.at("count").get<int>();
    const std::int64_t budget = static_cast<std::int64_t>(count + 2) * kMaxRequestsPerTrial;
    json trial = fetchTrial();
    while (!trial.at("done").get<bool>()) {
      if (requests_ > budget)
        throw StudyError("participant " + participant_,
                         "gave up after " + std::to_string(requests_) + " requests");
      trial = step(trial);
    }
    finish(trial, out);
  }

  std::int64_t requests() const { return requests_; }
  int conflicts() const { return conflicts_; }

 private:
  // FNV-1a (Fowler, Noll & Vo) over the clips' hashes, mixed into the participant's seed.
  std::uint64_t trialSeed(const std::vector<std::string>& media) const {
    std::uint64_t h = 14695981039346656037ULL;
    for (const std::string& m : media)
      for (const char c : m + "/") h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
    return participantSeed(seed_ ^ h, 0);
  }

  ApiReply call(bool post, const std::string& path, const json& body) {
    ++requests_;
    return post ? client_.post(path, body) : client_.get(path);
  }

  void expect(const ApiReply& r, int status, const std::string& what) {
    if (r.status == status && r.body.is_object()) return;
    throw StudyError(what, "expected " + std::to_string(status) + ", got " +
                               std::to_string(r.status) + " " +
                               (r.body.is_null() ? std::string("(no JSON)") : r.body.dump()));
  }

  json fetchTrial() {
    ApiReply r = call(false, "/api/trial", nullptr);
    expect(r, 200, "GET /api/trial");
    return r.body;
  }

  bool conflict(const ApiReply& r) {
    if (r.status != 409) return false;
    ++conflicts_;
    return true;
  }

  // Plays every clip not yet ended, answers; returns the next trial body.
  json step(const json& trial) {
    const int index = trial.at("index").get<int>();
    const std::string where = "trial " + std::to_string(index);
    std::vector<std::string> media;
    std::vector<int> positions;
    for (const json& clip : trial.at("clips")) {
      media.push_back(mediaHash(clip.at("url").get<std::string>()));
      positions.push_back(clip.at("position").get<int>());
      if (!cues_.count(media.back()))
        throw StudyError(where, "shows " + clip.at("url").get<std::string>() +
                                    ", which is not a clip of the stimulus set");
      if (clip.value("ended", false)) continue;
      for (const char* type : {"play", "ended"}) {
        const double t = std::string(type) == "ended" ? clip.value("duration", 0.0) : 0.0;
        ApiReply r = call(true, "/api/event",
                          json{{"trial", index},
                               {"position", clip.at("position")},
                               {"type", type},
                               {"media_time", t}});
        if (conflict(r)) return fetchTrial();  // not_current_trial: the page reloads the trial
        expect(r, 200, where + " event");
      }
    }
    // The answer's draws: from the participant's seed and the clips in their order, so that a
    // participant answers a pair alike whatever order the server's own seed deals the trials in.
    ObserverNoise noise(trialSeed(media));
    SimulatedAnswer a;
    a.participant = participant_;
    a.trial = index;
    a.kind = trial.at("kind").get<std::string>();
    a.media = media;
    json body{{"trial", index}};
    if (trial.contains("intent")) {
      a.intent = trial.at("intent").get<std::string>();
      std::vector<Cues> clips;
      for (const std::string& m : media) clips.push_back(cues_.at(m));
      for (int i : rank(o_.model, intentIndex(a.intent), clips, noise))
        a.order.push_back(positions[static_cast<std::size_t>(i)]);
      body["order"] = a.order;
    } else if (a.kind == "attention" && trial.contains("required")) {
      answerAttention(trial.at("required"), a, noise);
      body["dimension"] = a.dimension;
      body["direction"] = a.direction;
    } else {
      if (media.size() != 2)
        throw StudyError(where, "a " + a.kind + " trial with " + std::to_string(media.size()) +
                                    " clips and no intent");
      const Choice c = choose(o_.model, cues_.at(media[0]), cues_.at(media[1]), noise);
      a.dimension = std::string(kDimensions[c.dimension]);
      a.direction = c.increase ? "increase" : "decrease";
      body["dimension"] = a.dimension;
      body["direction"] = a.direction;
    }
    ApiReply r = call(true, "/api/answer", body);
    if (r.status == 200) {
      answers_.push_back(a);
      return r.body.at("next");
    }
    if (conflict(r)) {
      // already_answered: a retried answer that was recorded (the stored one stands);
      // not_current_trial, clips_not_played: re-read the trial as the page would.
      if (r.body.is_object() && r.body.value("error", "") == "already_answered")
        answers_.push_back(a);
      return fetchTrial();
    }
    expect(r, 200, where + " answer");
    return nullptr;
  }

  // An attention trial states its answer (`required`); with P(attention_lapse) the participant
  // answers another dimension instead, in either direction.
  void answerAttention(const json& required, SimulatedAnswer& a, ObserverNoise& noise) {
    a.dimension = required.at("dimension").get<std::string>();
    a.direction = required.at("direction").get<std::string>();
    if (noise.uniform() >= o_.model.attention_lapse) return;
    std::vector<std::string> others;
    for (std::string_view d : kDimensions)
      if (d != a.dimension) others.emplace_back(d);
    a.dimension = others[std::min<std::size_t>(
        static_cast<std::size_t>(noise.uniform() * static_cast<double>(others.size())),
        others.size() - 1)];
    a.direction = noise.uniform() < 0.5 ? "increase" : "decrease";
  }

  void finish(const json& done, ApiSimulationResult& out) {
    const bool attention_failed = done.value("ended", "") == "attention_failed";
    if (!attention_failed && !done.value("questionnaire", false)) {
      ApiReply r = call(true, "/api/questionnaire",
                        json{{"age_range", pick(kAgeRanges, noise_)},
                             {"gender", pick(kGenders, noise_)},
                             {"agent_experience", pick(kExperience, noise_)}});
      if (!conflict(r)) expect(r, 200, "POST /api/questionnaire");
    }
    std::lock_guard lock(out_mutex());
    out.answers.insert(out.answers.end(), answers_.begin(), answers_.end());
    ++out.participants;
    if (attention_failed)
      ++out.attention_ended;
    else
      ++out.completed;
    out.requests += requests_;
    out.conflicts += conflicts_;
  }

  static std::mutex& out_mutex() {
    static std::mutex m;
    return m;
  }

  ApiClient client_;
  const std::map<std::string, Cues>& cues_;
  const ApiSimulationOptions& o_;
  std::uint64_t seed_;
  ObserverNoise noise_;  // the questionnaire's draws
  std::string pid_, participant_;
  std::vector<SimulatedAnswer> answers_;
  std::int64_t requests_ = 0;
  int conflicts_ = 0;
};

}  // namespace

ApiSimulationResult simulateThroughApi(const ServerUrl& url,
                                       const std::map<std::string, Cues>& cues,
                                       const ApiSimulationOptions& o) {
  if (o.participants < 1 || o.participants > kMaxSimulatedParticipants)
    throw StudyError("--participants", std::to_string(o.participants) + " is outside 1.." +
                                           std::to_string(kMaxSimulatedParticipants));
  ApiSimulationResult result;
  std::atomic<int> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  const int threads = std::clamp(o.concurrency, 1, o.participants);
  std::vector<std::thread> workers;
  for (int w = 0; w < threads; ++w)
    workers.emplace_back([&] {
      for (int k = next++; k < o.participants; k = next++) {
        try {
          Participant(url, cues, o, k).run(result);
        } catch (...) {
          std::lock_guard lock(error_mutex);
          if (!error) error = std::current_exception();
          next = o.participants;  // the others stop after their current participant
        }
      }
    });
  for (std::thread& t : workers) t.join();
  if (error) std::rethrow_exception(error);
  std::sort(result.answers.begin(), result.answers.end(),
            [](const SimulatedAnswer& a, const SimulatedAnswer& b) {
              return std::tie(a.participant, a.trial) < std::tie(b.participant, b.trial);
            });
  return result;
}

}  // namespace gesturelab::study
