// The camera observer (study/observer.h) on a tiny real set: the paper's Fig. 2 utterance
// synthesised at its neutral setting and with one dimension moved, projected as `compare`
// measures. A noise-free observer names the manipulated dimension and direction of clear pairs;
// with noise the rates fall towards chance as sigma grows; the cues are what the camera shows
// (errors for tracks that are not a clip). Then simulated participants through the HTTP API of an
// in-process server: every trial answered, the database's rows as a browser's would be.
#include "study/observer.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli/study_simulate_command.h"
#include "study/error.h"
#include "study/server.h"
#include "study/simulate.h"
#include "study/simulate_http.h"
#include "synth/agent.h"
#include "synth/lexicon.h"
#include "synth/synthesize.h"
#include "temp_dir.h"
#include "test_data.h"

namespace gesturelab {
namespace {

using study::Cues;

constexpr int kWidth = 320, kHeight = 240;  // px, the paper set's clip size

struct Setting {
  std::string name;  // "neutral" or DIM-DIRECTION
  int dimension = -1;
  bool increase = false;
  double value = 0;
};

// The tiny set: neutral and the clear single-dimension pairs the tests use.
const std::vector<Setting>& settings() {
  static const std::vector<Setting> s = {{"neutral", -1, false, 0},
                                         {"spc-increase", 1, true, 1},
                                         {"spc-decrease", 1, false, -1},
                                         {"tmp-increase", 2, true, 1},
                                         {"tmp-decrease", 2, false, -1},
                                         {"abrupt-strong", -1, false, 0},
                                         {"abrupt-inconsistent", -1, false, 0}};
  return s;
}

synth::Expressivity expressivityOf(const Setting& s) {
  synth::Expressivity e;  // oac 0.5, the others 0: the paper set's neutral
  if (s.name == "abrupt-strong") {
    e.tmp = 1, e.flt = -1, e.pwr = 1, e.rep = -1;  // presets.xml "abrupt" at strength 1
  } else if (s.name == "abrupt-inconsistent") {
    e.tmp = -1, e.flt = 1, e.pwr = -1, e.rep = 1;  // its opposite
  } else if (s.dimension == 1) {
    e.spc = s.value;
  } else if (s.dimension == 2) {
    e.tmp = s.value;
  }
  return e;
}

// The tracks of every setting (synthesised once for the whole suite).
const std::map<std::string, synth::Animation>& animations() {
  static const std::map<std::string, synth::Animation> a = [] {
    const synth::DataDir& data = test_data::dataDir();
    const synth::Lexicon lexicon = synth::Lexicon::load(data.lexiconDir());
    const synth::AgentProfile agent = synth::loadAgentProfile(data.agentFile());
    std::map<std::string, synth::Animation> out;
    for (const Setting& s : settings())
      out.emplace(s.name, synth::synthesizeFile(data.utterance("fig2"), lexicon, agent,
                                                expressivityOf(s), false));
    return out;
  }();
  return a;
}

const Cues& cuesOf(const std::string& name) {
  static std::map<std::string, Cues> cache;
  if (!cache.count(name))
    cache[name] = study::screenCues(cli::handTracks(animations().at(name), kWidth, kHeight));
  return cache.at(name);
}

// The clear pairs, both orders, labelled with the change from A to B.
std::vector<study::LabelledPair> clearPairs() {
  std::vector<study::LabelledPair> pairs;
  for (const Setting& s : settings()) {
    if (s.dimension < 0) continue;
    pairs.push_back({cuesOf("neutral"), cuesOf(s.name), s.dimension, s.increase});
    pairs.push_back({cuesOf(s.name), cuesOf("neutral"), s.dimension, !s.increase});
  }
  return pairs;
}

study::ObserverModel noiseFree() {
  study::ObserverModel m = study::cameraObserverModel();
  m.sigma = 0;
  return m;
}

TEST(CameraObserver, NoiseFreeNamesTheManipulatedDimensionAndDirection) {
  const study::ObserverModel m = noiseFree();
  study::ObserverNoise noise(7);
  for (const study::LabelledPair& p : clearPairs()) {
    const study::Choice c = study::choose(m, p.a, p.b, noise);
    EXPECT_EQ(study::kDimensions[c.dimension], study::kDimensions[p.dimension])
        << "pair of " << study::kDimensions[p.dimension]
        << (p.increase ? " increase" : " decrease");
    EXPECT_EQ(c.increase, p.increase) << study::kDimensions[p.dimension];
  }
}

TEST(CameraObserver, TheCuesMoveWithTheirDimension) {
  // Each manipulation moves its own cue the way it goes, by more than one jnd.
  const study::ObserverModel m = study::cameraObserverModel();
  for (const Setting& s : settings()) {
    if (s.dimension < 0) continue;
    const double delta = cuesOf(s.name)[s.dimension] - cuesOf("neutral")[s.dimension];
    EXPECT_GT(s.increase ? delta : -delta, m.jnd[s.dimension]) << s.name << ": " << delta;
  }
}

TEST(CameraObserver, RatesFallWithSigmaTowardsChance) {
  const std::vector<study::LabelledPair> pairs = clearPairs();
  study::ObserverModel m = study::cameraObserverModel();
  double previous = 2, previous_direction = 2;
  for (const double sigma : {0.0, 0.5, 1.0, 2.0, 4.0, 16.0, 64.0}) {
    m.sigma = sigma;
    const study::ExpectedRates r = study::expectedRates(m, pairs, 2000, 3);
    if (sigma == 0) {
      EXPECT_DOUBLE_EQ(r.all_rate, 1.0);
      EXPECT_DOUBLE_EQ(r.all_direction, 1.0);
    }
    EXPECT_LT(r.all_rate, previous) << "sigma " << sigma;
    EXPECT_LE(r.all_direction, previous_direction) << "sigma " << sigma;
    previous = r.all_rate;
    previous_direction = r.all_direction;
  }
  // Far from the signal: the six dimensions about equally likely, the direction a coin.
  EXPECT_NEAR(previous, 1.0 / 6, 0.05);
  EXPECT_NEAR(previous_direction, 0.5, 0.08);
}

TEST(CameraObserver, ExpectedRatesMatchSimulatedChoices) {
  // The expectation is what choose() does on average (same model, other draws).
  study::ObserverModel m = study::cameraObserverModel();
  m.sigma = 1;
  const std::vector<study::LabelledPair> pairs = clearPairs();
  const study::ExpectedRates r = study::expectedRates(m, pairs, 4000, 11);
  study::ObserverNoise noise(99);
  int right = 0, n = 0;
  for (int k = 0; k < 4000; ++k)
    for (const study::LabelledPair& p : pairs) {
      right += study::choose(m, p.a, p.b, noise).dimension == p.dimension ? 1 : 0;
      ++n;
    }
  EXPECT_NEAR(static_cast<double>(right) / n, r.all_rate, 0.01);
}

TEST(CameraObserver, CalibrationApproachesItsTarget) {
  const std::vector<study::LabelledPair> pairs = clearPairs();
  const study::ObserverModel start = study::cameraObserverModel();
  std::array<double, 6> target{};
  target[1] = 0.6;  // spc
  target[2] = 0.4;  // tmp
  const auto error = [&](const study::ObserverModel& m) {
    const study::ExpectedRates r = study::expectedRates(m, pairs, 400, 5);
    return std::abs(r.rate[1] - target[1]) + std::abs(r.rate[2] - target[2]);
  };
  const study::ObserverModel fitted = study::calibrate(start, pairs, target, 40, 400, 5);
  EXPECT_LT(error(fitted), error(start) / 3) << error(start);
  EXPECT_LT(error(fitted), 0.15);
  for (int d : {0, 3, 4, 5}) EXPECT_EQ(fitted.jnd[d], start.jnd[d]) << "no pairs, no change";
}

TEST(CameraObserver, RanksByTheIntentsCues) {
  // Noise-free: the strong abrupt clip is ranked more abrupt than its opposite.
  const study::ObserverModel m = noiseFree();
  study::ObserverNoise noise(1);
  const std::vector<Cues> clips = {cuesOf("abrupt-inconsistent"), cuesOf("neutral"),
                                   cuesOf("abrupt-strong")};
  const std::vector<int> order = study::rank(m, study::intentIndex("abrupt"), clips, noise);
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order.front(), 2);
  EXPECT_EQ(order.back(), 0);
  // Sluggish weighs the same cues the other way.
  const std::vector<int> slow = study::rank(m, study::intentIndex("sluggish"), clips, noise);
  EXPECT_EQ(slow.front(), 0);
  EXPECT_THROW(study::intentIndex("cheerful"), study::StudyError);
}

TEST(CameraObserver, CueDifferencesDoNotDependOnTheResolution) {
  // What the observer compares is relative: twice the pixels, the same differences.
  const auto small = [](const std::string& n) {
    return study::screenCues(cli::handTracks(animations().at(n), kWidth, kHeight));
  };
  const auto large = [](const std::string& n) {
    return study::screenCues(cli::handTracks(animations().at(n), 2 * kWidth, 2 * kHeight));
  };
  for (const std::string n : {"spc-increase", "tmp-decrease"})
    for (int d = 0; d < 6; ++d)
      EXPECT_NEAR(large(n)[d] - large("neutral")[d], small(n)[d] - small("neutral")[d], 1e-6)
          << n << " " << study::kDimensions[d];
}

TEST(CameraObserver, RefusesTracksThatAreNotAClip) {
  study::HandTracks t = cli::handTracks(animations().at("neutral"), kWidth, kHeight);
  const auto refused = [](const study::HandTracks& x, const std::string& what) {
    try {
      study::screenCues(x);
      ADD_FAILURE() << "accepted " << what;
    } catch (const study::StudyError& e) {
      EXPECT_EQ(e.subject(), "tracks") << what;
    }
  };
  study::HandTracks short_clip = t;
  short_clip.frames.resize(study::kMinTrackFrames - 1);
  refused(short_clip, "too few frames");
  study::HandTracks no_fps = t;
  no_fps.fps = 0;
  refused(no_fps, "no frame rate");
  study::HandTracks nan = t;
  nan.frames[3][0][0] = std::nan("");
  refused(nan, "a non-finite point");
  study::HandTracks still = t;  // nothing moves: finite cues, no gesture seen
  for (auto& f : still.frames) f = still.frames[0];
  const Cues c = study::screenCues(still);
  for (double v : c) EXPECT_TRUE(std::isfinite(v));
}

// --- through the HTTP API ---------------------------------------------------------------------

// A set of the tiny settings: a manifest (formats.md section 14) whose files are placeholders
// (the runner never decodes them); the observer re-derives the clips from utterance and
// expressivity, as `study simulate --stimuli` does.
std::map<std::string, Cues> writeSet(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir / "clips");
  nlohmann::json clips = nlohmann::json::array();
  std::map<std::string, Cues> by_sha;
  const double duration = static_cast<double>(animations().at("neutral").frames.size()) / 25;
  const std::vector<std::pair<std::string, std::string>> ranking = {
      {"abrupt-strong", "strong"},
      {"abrupt-slight", "slight"},
      {"abrupt-inconsistent", "inconsistent"}};
  auto add = [&](const std::string& name, const std::string& role, const nlohmann::json& dim,
                 const nlohmann::json& direction, const nlohmann::json& intent,
                 const std::string& cues_of) {
    const std::string id = "fig2-" + name;
    const std::string bytes = "placeholder of " + id;
    std::ofstream(dir / "clips" / (id + ".mp4"), std::ios::binary) << bytes;
    const std::string sha = study::sha256Hex(bytes);
    by_sha[sha] = cuesOf(cues_of);
    clips.push_back({{"id", id},
                     {"path", "clips/" + id + ".mp4"},
                     {"sha256", sha},
                     {"duration", duration},
                     {"utterance", "fig2"},
                     {"expressivity",
                      {{"oac", 0.5}, {"spc", 0}, {"tmp", 0}, {"flt", 0}, {"pwr", 0}, {"rep", 0}}},
                     {"role", role},
                     {"dimension", dim},
                     {"direction", direction},
                     {"intent", intent}});
  };
  add("neutral", "neutral", nullptr, nullptr, nullptr, "neutral");
  for (const Setting& s : settings())
    if (s.dimension >= 0)
      add(s.name, "modified", std::string(study::kDimensions[s.dimension]),
          s.increase ? "increase" : "decrease", nullptr, s.name);
  for (const auto& [name, role] : ranking)
    add(name, role, nullptr, nullptr, "abrupt", name == "abrupt-slight" ? "abrupt-strong" : name);
  nlohmann::json m{{"version", 1}, {"clips", clips}, {"composites", nlohmann::json::array()}};
  std::ofstream(dir / "manifest.json") << m.dump(2);
  return by_sha;
}

std::int64_t count(sqlite3* db, const std::string& sql) {
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sql;
  std::int64_t n = -1;
  if (sqlite3_step(st) == SQLITE_ROW) n = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  return n;
}

TEST(SimulateThroughApi, NoiseFreeParticipantsAnswerEveryTrialAsTheCameraShowsIt) {
  testing::TempDir dir("gesturelab_observer_api");
  const std::map<std::string, Cues> cues = writeSet(dir.path() / "set");
  study::ServerOptions o;
  o.stimuli_dir = dir.file("set");
  o.db_path = dir.file("study.sqlite");
  o.port = 0;
  o.rate_limit = 0;
  study::StudyServer server(o);
  std::thread serving([&] { server.run(); });
  study::ApiSimulationOptions so;
  so.participants = 3;
  so.seed = 5;
  so.model = noiseFree();
  so.model.attention_lapse = 0;
  study::ApiSimulationResult r;
  try {
    r = study::simulateThroughApi({"127.0.0.1", server.port(), ""}, cues, so);
  } catch (...) {
    server.stop();
    serving.join();
    throw;
  }
  server.stop();
  serving.join();
  EXPECT_EQ(r.participants, 3);
  EXPECT_EQ(r.completed, 3);
  EXPECT_EQ(r.conflicts, 0);

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(o.db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  const std::int64_t trials = count(db, "SELECT count(*) FROM trials");
  EXPECT_GT(trials, 0);
  EXPECT_EQ(count(db, "SELECT count(*) FROM responses"), trials);
  EXPECT_EQ(static_cast<std::int64_t>(r.answers.size()), trials);
  EXPECT_EQ(count(db, "SELECT count(*) FROM participants WHERE completed_at IS NOT NULL"), 3);
  EXPECT_EQ(count(db, "SELECT count(*) FROM questionnaire"), 3);
  EXPECT_EQ(count(db, "SELECT count(DISTINCT external_id) FROM participants"), 3);
  // A play and an ended event per clip shown, as a browser reports them.
  EXPECT_EQ(count(db, "SELECT count(*) FROM playback_events WHERE type = 'ended'"),
            count(db, "SELECT count(*) FROM playback_events WHERE type = 'play'"));
  EXPECT_EQ(count(db, "SELECT count(*) FROM responses WHERE plays < 2"), 0);
  // Noise-free on clear pairs: every forced-choice answer right, the direction too.
  EXPECT_EQ(count(db,
                  "SELECT count(*) FROM responses r JOIN trials t ON t.participant_id = "
                  "r.participant_id AND t.idx = r.trial_idx WHERE t.kind IN ('forced_choice', "
                  "'practice') AND (r.dimension != t.correct_dimension OR r.direction != "
                  "t.correct_direction)"),
            0);
  // Nobody waited for the clips: every answer came faster than the clips play.
  const auto duration_ms =
      static_cast<std::int64_t>(1000.0 * animations().at("neutral").frames.size() / 25);
  EXPECT_EQ(
      count(db, "SELECT count(*) FROM responses WHERE rt_ms > " + std::to_string(duration_ms)), 0);
  sqlite3_close(db);
}

TEST(SimulateThroughApi, RefusesAClipTheSetDoesNotKnow) {
  testing::TempDir dir("gesturelab_observer_api");
  std::map<std::string, Cues> cues = writeSet(dir.path() / "set");
  cues.erase(cues.begin());
  study::ServerOptions o;
  o.stimuli_dir = dir.file("set");
  o.db_path = dir.file("study.sqlite");
  o.port = 0;
  o.rate_limit = 0;
  study::StudyServer server(o);
  std::thread serving([&] { server.run(); });
  study::ApiSimulationOptions so;
  so.participants = 1;
  so.model = noiseFree();
  std::string message;
  try {
    study::simulateThroughApi({"127.0.0.1", server.port(), ""}, cues, so);
  } catch (const study::StudyError& e) {
    message = e.what();
  }
  server.stop();
  serving.join();
  EXPECT_NE(message.find("not a clip of the stimulus set"), std::string::npos) << message;
}

TEST(SimulateThroughApi, ParsesServerUrls) {
  const study::ServerUrl u = study::parseServerUrl("http://127.0.0.1:8080/study/");
  EXPECT_EQ(u.host, "127.0.0.1");
  EXPECT_EQ(u.port, 8080);
  EXPECT_EQ(u.prefix, "/study");
  EXPECT_EQ(study::parseServerUrl("http://localhost").port, 80);
  for (const char* bad : {"https://x:1", "http://x:0", "http://x:99999", "http://:80", "ftp://x"})
    EXPECT_THROW(study::parseServerUrl(bad), study::StudyError) << bad;
}

}  // namespace
}  // namespace gesturelab
