#include "cli/study_simulate_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <ostream>
#include <set>
#include <thread>

#include "cli/study_command.h"
#include "study/error.h"
#include "study/server.h"
#include "study/simulate.h"
#include "synth/agent.h"
#include "synth/apml.h"
#include "synth/compare.h"
#include "synth/error.h"
#include "synth/lexicon.h"
#include "synth/speech.h"
#include "synth/synthesize.h"

namespace gesturelab::cli {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

static_assert(study::kTrackPoints == synth::kComparedPoints &&
                  study::kTrackPointsPerHand == synth::kComparedPointsPerHand,
              "the observer's track layout is compare's");

namespace {

// The threads that re-synthesise clips (synthesis is pure; each clip is independent).
constexpr unsigned kMaxCueThreads = 4;

// Seconds with one decimal: "3.2 s".
std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

const stimuli::ManifestClip* clipBySha(const stimuli::Manifest& m, const std::string& sha) {
  for (const stimuli::ManifestClip& c : m.clips)
    if (c.sha256 == sha) return &c;
  return nullptr;
}

int dimensionIndex(const std::string& d) {
  for (std::size_t i = 0; i < study::kDimensions.size(); ++i)
    if (study::kDimensions[i] == d) return static_cast<int>(i);
  return -1;
}

}  // namespace

study::HandTracks handTracks(const synth::Animation& a, int width, int height) {
  study::HandTracks t;
  t.width = width;
  t.height = height;
  t.fps = a.fps;
  for (const auto& frame : synth::projectHandPoints(a, width, height)) {
    auto& row = t.frames.emplace_back();
    for (std::size_t i = 0; i < frame.size(); ++i) row[i] = {frame[i].x, frame[i].y};
  }
  return t;
}

ClipCues clipCues(const stimuli::Manifest& m, const synth::DataDir& data) {
  const auto t0 = Clock::now();
  ClipCues out;
  // One job per input hash (clips with the same inputs are the same animation).
  std::map<std::string, const stimuli::ManifestClip*> jobs;
  for (const stimuli::ManifestClip& c : m.clips)
    jobs.emplace(c.input_hash.empty() ? c.id : c.input_hash, &c);
  std::vector<const stimuli::ManifestClip*> list;
  for (const auto& [hash, c] : jobs) list.push_back(c);

  const synth::Lexicon lexicon = synth::Lexicon::load(data.lexiconDir());
  const synth::AgentProfile agent = synth::loadAgentProfile(data.agentFile());
  std::map<std::string, std::pair<synth::Apml, synth::SpeechTiming>> utterances;
  for (const stimuli::ManifestClip* c : list) {
    if (utterances.count(c->utterance)) continue;
    const std::string path = data.utterance(c->utterance);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      throw study::StudyError("clip " + c->id, "its utterance '" + c->utterance +
                                                   "' is not in the data directory (" + path + ")");
    synth::Apml apml = synth::loadApml(path);
    synth::SpeechTiming speech = synth::synthesizeSpeech(apml.words);
    utterances.emplace(c->utterance, std::pair{std::move(apml), std::move(speech)});
  }

  std::map<std::string, study::Cues> by_job;
  std::mutex mu;
  std::exception_ptr error;
  std::size_t next = 0;
  const unsigned threads =
      std::max(1u, std::min({kMaxCueThreads, std::thread::hardware_concurrency(),
                             static_cast<unsigned>(list.size())}));
  std::vector<std::thread> workers;
  for (unsigned w = 0; w < threads; ++w)
    workers.emplace_back([&] {
      for (;;) {
        const stimuli::ManifestClip* c = nullptr;
        {
          std::lock_guard lock(mu);
          if (next >= list.size() || error) return;
          c = list[next++];
        }
        try {
          synth::SynthesisOptions so;
          so.fps = m.video.fps;
          const auto& [apml, speech] = utterances.at(c->utterance);
          synth::AgentProfile clip_agent = agent;
          clip_agent.model = c->model;  // each clip with its own model, as the builder made it
          const synth::Animation a =
              synth::synthesize(apml, speech, lexicon, clip_agent, c->expressivity, so);
          if (c->frames > 0 && static_cast<int>(a.frames.size()) != c->frames)
            throw study::StudyError("clip " + c->id,
                                    "re-synthesis gives " + std::to_string(a.frames.size()) +
                                        " frames, the manifest says " + std::to_string(c->frames) +
                                        " (the set was built with other inputs than the data "
                                        "directory's lexicon and agent)");
          const study::Cues cues = study::screenCues(handTracks(a, m.video.width, m.video.height));
          std::lock_guard lock(mu);
          by_job[c->input_hash.empty() ? c->id : c->input_hash] = cues;
        } catch (...) {
          std::lock_guard lock(mu);
          if (!error) error = std::current_exception();
        }
      }
    });
  for (std::thread& t : workers) t.join();
  if (error) std::rethrow_exception(error);
  for (const stimuli::ManifestClip& c : m.clips) {
    const study::Cues& cues = by_job.at(c.input_hash.empty() ? c.id : c.input_hash);
    out.by_id[c.id] = cues;
    out.by_sha256[c.sha256] = cues;
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

std::vector<study::LabelledPair> labelledPairs(const stimuli::Manifest& m, const ClipCues& cues) {
  // (model, utterance) -> neutral clip id: a pair never mixes models.
  std::map<std::pair<synth::Model, std::string>, std::string> neutral;
  for (const stimuli::ManifestClip& c : m.clips)
    if (c.role == "neutral") neutral.emplace(std::pair{c.model, c.utterance}, c.id);
  std::vector<study::LabelledPair> pairs;
  for (const stimuli::ManifestClip& c : m.clips) {
    const std::pair key{c.model, c.utterance};
    if (c.role != "modified" || !c.dimension || !c.direction || !neutral.count(key)) continue;
    const int d = dimensionIndex(*c.dimension);
    if (d < 0) continue;
    const study::Cues& n = cues.by_id.at(neutral.at(key));
    const study::Cues& x = cues.by_id.at(c.id);
    const bool up = *c.direction == "increase";
    pairs.push_back({n, x, d, up});   // neutral first
    pairs.push_back({x, n, d, !up});  // modified first
  }
  return pairs;
}

void printExpected(const study::ObserverModel& model, const study::ExpectedRates& r,
                   std::ostream& out) {
  int pairs = 0;
  for (int n : r.pairs) pairs += n;
  out << "Expected recognition (observer '" << model.name << "', sigma " << model.sigma << "; "
      << pairs << " ordered pairs, " << kExpectationDraws << " draws each)\n";
  char buf[160];
  std::snprintf(buf, sizeof buf, "  %-9s %9s %10s %8s\n", "dimension", "rate", "direction", "jnd");
  out << buf;
  for (int d = 0; d < 6; ++d) {
    std::snprintf(buf, sizeof buf, "  %-9s %8.1f%% %9.1f%% %8.4g\n",
                  std::string(study::kDimensions[d]).c_str(), 100 * r.rate[d], 100 * r.direction[d],
                  model.jnd[d]);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, "  %-9s %8.1f%% %9.1f%%\n", "all", 100 * r.all_rate,
                100 * r.all_direction);
  out << buf;
}

void printRecorded(const stimuli::Manifest& m, const study::ApiSimulationResult& result,
                   std::ostream& out) {
  std::array<int, 6> n{}, right{}, both{};
  // ranks[intent][role] = (sum of ranks, count)
  std::map<std::string, std::map<std::string, std::pair<double, int>>> ranks;
  for (const study::SimulatedAnswer& a : result.answers) {
    if (a.kind == "forced_choice" && a.media.size() == 2) {
      const stimuli::ManifestClip* ca = clipBySha(m, a.media[0]);
      const stimuli::ManifestClip* cb = clipBySha(m, a.media[1]);
      if (ca == nullptr || cb == nullptr) continue;
      const bool neutral_first = ca->role == "neutral";
      const stimuli::ManifestClip* mod = neutral_first ? cb : ca;
      if (mod->role != "modified" || !mod->dimension || !mod->direction) continue;
      const int d = dimensionIndex(*mod->dimension);
      if (d < 0) continue;
      const std::string correct = neutral_first                   ? *mod->direction
                                  : *mod->direction == "increase" ? "decrease"
                                                                  : "increase";
      ++n[d];
      if (a.dimension == *mod->dimension) {
        ++right[d];
        if (a.direction == correct) ++both[d];
      }
    } else if (a.kind == "ranking") {
      for (std::size_t k = 0; k < a.order.size(); ++k) {
        const auto pos = static_cast<std::size_t>(a.order[k]);
        if (pos >= a.media.size()) continue;
        const stimuli::ManifestClip* c = clipBySha(m, a.media[pos]);
        if (c == nullptr) continue;
        auto& cell = ranks[a.intent][c->role];
        cell.first += static_cast<double>(k + 1);
        ++cell.second;
      }
    }
  }
  out << "Recorded recognition (the forced-choice answers sent, labelled from the manifest)\n";
  char buf[160];
  std::snprintf(buf, sizeof buf, "  %-9s %7s %9s %10s\n", "dimension", "answers", "rate",
                "direction");
  out << buf;
  int all_n = 0, all_right = 0, all_both = 0;
  for (int d = 0; d < 6; ++d) {
    all_n += n[d];
    all_right += right[d];
    all_both += both[d];
    std::snprintf(
        buf, sizeof buf, "  %-9s %7d %8.1f%% %9.1f%%\n", std::string(study::kDimensions[d]).c_str(),
        n[d], n[d] ? 100.0 * right[d] / n[d] : 0.0, right[d] ? 100.0 * both[d] / right[d] : 0.0);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, "  %-9s %7d %8.1f%% %9.1f%%\n", "all", all_n,
                all_n ? 100.0 * all_right / all_n : 0.0,
                all_right ? 100.0 * all_both / all_right : 0.0);
  out << buf;
  if (ranks.empty()) return;
  out << "Recorded ranking: mean rank (1 = most appropriate) per intent and role\n";
  for (const auto& [intent, roles] : ranks) {
    out << "  " << intent << ":";
    for (const char* role : {"strong", "slight", "neutral", "inconsistent"}) {
      const auto it = roles.find(role);
      if (it == roles.end() || it->second.second == 0) continue;
      std::snprintf(buf, sizeof buf, " %s %.2f", role, it->second.first / it->second.second);
      out << buf;
    }
    out << "\n";
  }
}

study::ApiSimulationResult simulateWithCamera(const ApiSimulationRun& run,
                                              const synth::DataDir& data, std::ostream& out) {
  const stimuli::Manifest manifest =
      stimuli::readManifest((fs::path(run.stimuli_dir) / stimuli::kManifestName).string());
  const ClipCues cues = clipCues(manifest, data);
  out << "camera observer: screen cues of " << cues.by_id.size()
      << " clips from their projected hand tracks (" << manifest.video.width << "x"
      << manifest.video.height << " px, " << manifest.video.fps << " fps) in "
      << seconds(cues.seconds) << "\n";
  const std::vector<study::LabelledPair> pairs = labelledPairs(manifest, cues);
  study::ObserverModel model = run.model;
  if (run.calibrate) {
    model = study::calibrate(model, pairs, study::paperRecognitionRates(), kCalibrationIterations,
                             kExpectationDraws, kExpectationSeed);
    out << "calibrated to §6's rates (" << kCalibrationIterations << " iterations): jnd";
    char buf[48];
    for (int d = 0; d < 6; ++d) {
      std::snprintf(buf, sizeof buf, " %s=%.4g", std::string(study::kDimensions[d]).c_str(),
                    model.jnd[d]);
      out << buf;
    }
    out << "\n";
  }
  printExpected(model, study::expectedRates(model, pairs, kExpectationDraws, kExpectationSeed),
                out);

  study::ApiSimulationOptions so;
  so.participants = run.participants;
  so.seed = run.seed;
  so.model = model;
  so.concurrency = run.concurrency;
  std::unique_ptr<study::StudyServer> server;
  std::thread serving;
  study::ServerUrl url;
  if (!run.db.empty()) {
    study::ServerOptions o;
    o.stimuli_dir = run.stimuli_dir;
    o.db_path = run.db;
    o.port = 0;
    o.rate_limit = 0;  // one client address, many participants
    server = std::make_unique<study::StudyServer>(o);
    serving = std::thread([&] { server->run(); });
    url = {"127.0.0.1", server->port(), ""};
  } else {
    url = study::parseServerUrl(run.url);
  }
  const auto t0 = Clock::now();
  study::ApiSimulationResult result;
  try {
    result = study::simulateThroughApi(url, cues.by_sha256, so);
  } catch (...) {
    if (server) {
      server->stop();
      serving.join();
    }
    throw;
  }
  if (server) {
    server->stop();
    serving.join();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  out << "simulated " << result.participants << " participants through http://" << url.host << ":"
      << url.port << url.prefix << "/" << (run.db.empty() ? "" : " (in process, " + run.db + ")")
      << ": " << result.completed << " completed, " << result.attention_ended
      << " ended by attention checks, " << result.answers.size() << " answers, " << result.requests
      << " requests, " << result.conflicts << " conflicts handled, " << seconds(wall) << "\n";
  printRecorded(manifest, result, out);
  return result;
}

CLI::App* StudySimulateCommand::add(CLI::App& study) {
  simulate_ = study.add_subcommand(
      "simulate",
      "simulated participants: through the HTTP API with the camera observer (--stimuli), or "
      "the paper observer writing the database of a study definition over a set directly");
  simulate_
      ->add_option("--stimuli", stimuli_dir,
                   "a built stimulus set (camera: simulated through the study runner's API; "
                   "paper: the set of the study, unless the definition names it)")
      ->type_name("DIR");
  simulate_
      ->add_option("--db", db,
                   "camera: the database of an in-process server (created or resumed); paper: the "
                   "new database (refuses an existing file)")
      ->type_name("FILE");
  simulate_
      ->add_option("--url", url, "camera: a running server of the set --stimuli (http://HOST:PORT)")
      ->type_name("URL");
  simulate_
      ->add_option("--participants", participants,
                   "how many participants (1.." + std::to_string(study::kMaxSimulatedParticipants) +
                       "; camera: default " + std::to_string(kDefaultApiParticipants) +
                       "; paper: required)")
      ->check(CLI::Range(1, study::kMaxSimulatedParticipants));
  simulate_->add_option("--seed", seed, "seed of the simulation")->capture_default_str();
  simulate_
      ->add_option("--study", study_file,
                   "paper: the study definition (XML; docs/formats.md section 17); default: the "
                   "default study of --stimuli")
      ->type_name("FILE");
  simulate_->add_option("--observer", observer,
                        "camera (through the API; the default with --stimuli alone) or paper "
                        "(writes --db directly; the default with --study or without --stimuli)");
  simulate_->add_option("--sigma", sigma, "camera: the perceptual noise in jnds (0: noise-free)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  simulate_
      ->add_option("--attention-lapse", attention_lapse,
                   "camera: P(an attention trial answered otherwise than instructed)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  simulate_->add_flag("--calibrate", calibrate,
                      "camera: first fit the jnds on the set to §6's recognition rates");
  simulate_->add_option("--concurrency", concurrency, "participants at the same time")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  return simulate_;
}

int StudySimulateCommand::run(const std::function<synth::DataDir()>& data,
                              std::ostream& out) const {
  if (!observer.empty() && observer != "camera" && observer != "paper")
    throw study::StudyError("--observer",
                            "unknown observer '" + observer + "' (known: camera, paper)");
  // The paper observer when asked for, and by default for a definition or without a set.
  if (observer == "paper" || (observer.empty() && (stimuli_dir.empty() || !study_file.empty()))) {
    if (!url.empty())
      throw study::StudyError("--url",
                              "the paper observer writes a database itself (--db FILE); a running "
                              "server is simulated with --observer camera");
    if (db.empty()) throw study::StudyError("--db", "required: the database to write");
    if (participants == 0)
      throw study::StudyError("--participants", "required with the paper observer");
    study::SimulationOptions so;
    so.participants = participants;
    so.seed = seed;
    so.observer = "paper";
    // The server's study: the definition (or the default study) over the set, with its errors.
    const study::SimulatedStudy study = study::loadSimulatedStudy(study_file, stimuli_dir);
    const study::Observer& o = study::observerNamed(so.observer);
    printSimulation(study::simulate(db, study, so), db, study, o, out);
    return 0;
  }
  if (stimuli_dir.empty())
    throw study::StudyError("--observer", "the camera observer needs --stimuli DIR");
  if (!study_file.empty())
    throw study::StudyError("--study",
                            "the camera observer simulates the default study of --stimuli, or a "
                            "running server's (--url); a definition's database is written by "
                            "--observer paper");
  if (db.empty() == url.empty())
    throw study::StudyError("--db",
                            "give exactly one of --db FILE (an in-process server) and "
                            "--url URL (a running one)");
  ApiSimulationRun r;
  r.stimuli_dir = stimuli_dir;
  r.db = db;
  r.url = url;
  r.participants = participants == 0 ? kDefaultApiParticipants : participants;
  r.seed = seed;
  r.model.sigma = sigma;
  r.model.attention_lapse = attention_lapse;
  r.calibrate = calibrate;
  r.concurrency = concurrency;
  simulateWithCamera(r, data(), out);
  return 0;
}

}  // namespace gesturelab::cli
