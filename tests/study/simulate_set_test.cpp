// The paper observer's simulation (study/simulate.h) of a built-in set's own manifest, without
// rendering it: stimuli/sets/paper-models.xml expanded by the builder's expandSet (ids, roles,
// models, composites) and written as a manifest over placeholder files, then the shipped
// paper-test1.xml simulated over it. Each stimuli row carries its model, no trial mixes models,
// and both models' pairs are shown.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "stimuli/expand.h"
#include "stimuli/manifest.h"
#include "stimuli/set.h"
#include "study/runner_db.h"
#include "study/server.h"
#include "study/simulate.h"
#include "synth/model.h"
#include "temp_dir.h"
#include "test_data.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;

// Writes DIR/manifest.json of the expanded set, every clip and composite a placeholder file.
void writePlaceholderManifest(const std::string& set_file, const fs::path& dir) {
  const stimuli::StimulusSet set = stimuli::loadStimulusSet(set_file);
  const stimuli::Inputs inputs =
      stimuli::loadInputs(set, test_data::dataDir().root(), "gesturelab test");
  const stimuli::Expansion x = stimuli::expandSet(set, inputs);
  stimuli::Manifest m;
  m.set = set.name;
  m.program = "gesturelab test";
  m.video = {set.video.width, set.video.height, set.video.fps, set.video.crf,
             set.video.x264_preset};
  const auto placeholder = [&](const std::string& path) {
    const std::string bytes = "placeholder " + path + "\n";
    fs::create_directories((dir / path).parent_path());
    std::ofstream(dir / path, std::ios::binary) << bytes;
    return sha256Hex(bytes);
  };
  for (const stimuli::ClipJob& c : x.clips) {
    stimuli::ManifestClip mc;
    mc.id = c.id;
    mc.path = c.path;
    mc.sha256 = placeholder(c.path);
    mc.duration = 2;
    mc.frames = 2 * set.video.fps;
    mc.utterance = c.utterance;
    mc.model = c.model;
    mc.expressivity = c.expressivity;
    mc.role = c.role;
    mc.dimension = c.dimension;
    mc.direction = c.direction;
    mc.intent = c.intent;
    mc.input_hash = c.input_hash;
    m.clips.push_back(mc);
  }
  for (const stimuli::CompositeJob& c : x.composites) {
    stimuli::ManifestComposite mc;
    mc.id = c.id;
    mc.path = c.path;
    mc.sha256 = placeholder(c.path);
    mc.duration = 4;
    mc.frames = 4 * set.video.fps;
    mc.kind = c.kind;
    mc.layout = c.layout;
    mc.model = c.model;
    mc.members = c.members;
    mc.input_hash = c.input_hash;
    m.composites.push_back(mc);
  }
  std::ofstream(dir / stimuli::kManifestName) << stimuli::manifestJson(m);
}

TEST(SimulateBuiltInSet, PaperModelsUnderPaperTest1KeepsEachStimulusModel) {
  const testing::TempDir dir("gesturelab_sim_models");
  writePlaceholderManifest(test_data::sourcePath("stimuli/sets/paper-models.xml"),
                           dir.path() / "set");
  const SimulatedStudy study = loadSimulatedStudy(
      test_data::sourcePath("study/studies/paper-test1.xml"), (dir.path() / "set").string());
  // paper-test1's 36 pairs per model: 72, 12 a participant, so 6 lists.
  ASSERT_EQ(study.design.pairs.size(), 72u);
  EXPECT_EQ(study.design.lists, 6);
  const std::string db = dir.file("s.sqlite");
  SimulationOptions so;
  so.participants = 12;
  so.seed = 6;
  simulate(db, study, so);

  // The stimuli rows are the manifest's entries, each with the manifest's model (composites
  // included).
  std::map<std::string, std::string> manifest_model;
  const stimuli::Manifest m =
      stimuli::readManifest((dir.path() / "set" / "manifest.json").string());
  for (const stimuli::ManifestClip& c : m.clips)
    manifest_model[c.id] = std::string(synth::toString(c.model));
  for (const stimuli::ManifestComposite& c : m.composites)
    manifest_model[c.id] = std::string(synth::toString(c.model));
  ASSERT_FALSE(m.composites.empty()) << "paper-models has side-by-side composites";
  std::map<std::string, std::string> model;  // the database's stimuli.model
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(h, "SELECT id, model FROM stimuli", -1, &q, nullptr), SQLITE_OK);
  while (sqlite3_step(q) == SQLITE_ROW) {
    const auto text = [&](int col) {
      const unsigned char* t = sqlite3_column_text(q, col);
      return t == nullptr ? std::string("NULL") : std::string(reinterpret_cast<const char*>(t));
    };
    model[text(0)] = text(1);
  }
  sqlite3_finalize(q);
  sqlite3_close(h);
  EXPECT_EQ(model, manifest_model);
  std::set<std::string> models_listed;
  for (const auto& [id, name] : model) models_listed.insert(name);
  EXPECT_EQ(models_listed, (std::set<std::string>{"paper2005", "gesturelab"}));

  RunnerDb rdb = RunnerDb::open(db);
  // Every trial shows one model; both models are shown.
  std::set<std::string> shown_models;
  int forced_choice = 0;
  for (const TrialRow& t : rdb.trials()) {
    std::set<std::string> models;
    for (const std::string& id : t.stimulus_ids) models.insert(model.at(id));
    EXPECT_EQ(models.size(), 1u) << t.participant_id << " trial " << t.idx;
    shown_models.insert(models.begin(), models.end());
    forced_choice += t.kind == "forced_choice";
  }
  EXPECT_EQ(shown_models, (std::set<std::string>{"paper2005", "gesturelab"}));
  EXPECT_EQ(forced_choice, 12 * 12);
}

}  // namespace
}  // namespace gesturelab::study
