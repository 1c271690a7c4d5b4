// The builder's plan and the dry run's estimate (stimuli/build_plan.h), and the shards
// (stimuli/build.h).
#include "stimuli/build_plan.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "render/composite.h"
#include "stimuli/error.h"
#include "stimuli/sha256.h"
#include "synth/apml.h"
#include "synth/error.h"
#include "synth/speech.h"

namespace gesturelab::stimuli {

namespace {

namespace fs = std::filesystem;

// Up to date: recorded with this input hash, and the file (and still) are the recorded ones.
// `rehashed` is set when the SHA-256 had to be recomputed (the record then gets the new stat).
bool upToDate(const std::string& dir, const std::string& path, const std::string& still,
              const std::string& input_hash, FileRecord& record, bool& rehashed) {
  if (record.input_hash != input_hash || record.sha256.empty()) return false;
  const FileStat st = statFile(pathIn(dir, path));
  if (!st.exists) return false;
  if (!still.empty() && !statFile(pathIn(dir, still)).exists) return false;
  if (st.size == record.size && st.mtime_ns == record.mtime_ns) return true;
  if (st.size != record.size && record.size >= 0) return false;
  if (sha256File(pathIn(dir, path)) != record.sha256) return false;
  if (!still.empty() && sha256File(pathIn(dir, still)) != record.still_sha256) return false;
  record.size = st.size;
  record.mtime_ns = st.mtime_ns;
  rehashed = true;
  return true;
}

// Throws StimuliError for an output folder or a threshold that cannot be built with.
void checkOptions(const BuildOptions& options) {
  const std::string& dir = options.out_dir;
  if (dir.empty()) throw StimuliError("--out", "no output folder given");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw StimuliError(dir, "exists and is not a folder");
  if (!(options.min_difference_px >= 0) || !std::isfinite(options.min_difference_px)) {
    throw StimuliError("--min-difference", "must be a finite number of pixels >= 0");
  }
}

// What is recorded: the state file, else the manifest's entries (SHA-256 only: no stat).
State readRecords(const std::string& state_path, const std::string& manifest_path) {
  State state = readState(state_path);
  std::error_code ec;
  if (fs::exists(manifest_path, ec)) {
    try {
      const Manifest old = readManifest(manifest_path);
      for (const ManifestClip& c : old.clips) {
        if (state.files.count(c.path)) continue;
        state.files[c.path] = {c.input_hash, c.sha256, -1, -1, c.frames, c.still_sha256};
      }
      for (const ManifestComposite& c : old.composites) {
        if (state.files.count(c.path)) continue;
        state.files[c.path] = {c.input_hash, c.sha256, -1, -1, c.frames, ""};
      }
      for (const ManifestPair& p : old.pairs) {
        state.differences.emplace(differenceKey(p.member_hashes[0], p.member_hashes[1]),
                                  p.difference);
      }
    } catch (const StimuliError&) {
      // An unreadable manifest is rebuilt.
    }
  }
  return state;
}

// The selected clips that own a file (an alias of a clip already listed shares its file) and are
// not up to date.
void planClips(BuildPlan& plan) {
  std::set<std::string> clip_paths_seen;
  for (const std::string& id : plan.selection.clips) {
    const ClipJob& c = plan.expansion.clip(id);
    if (!clip_paths_seen.insert(c.path).second) continue;  // an alias of a clip already listed
    FileRecord& r = plan.state.files[c.path];
    bool rehashed = false;
    if (upToDate(plan.dir, c.path, c.still, c.input_hash, r, rehashed)) {
      ++plan.clips_skipped;
      plan.state_changed = plan.state_changed || rehashed;
    } else {
      plan.clips.push_back(&c);
    }
  }
}

void planComposites(BuildPlan& plan) {
  for (const std::string& id : plan.selection.composites) {
    const CompositeJob& c = *findById(plan.expansion.composites, id);
    FileRecord& r = plan.state.files[c.path];
    bool rehashed = false;
    // A member rebuilt with the same input hash is the same file again (builds are
    // deterministic), so it does not make its composites stale.
    if (upToDate(plan.dir, c.path, "", c.input_hash, r, rehashed)) {
      ++plan.composites_skipped;
      plan.state_changed = plan.state_changed || rehashed;
    } else {
      plan.composites.push_back(&c);
    }
  }
}

// The selected pairs without a recorded difference at the clip size.
void planDifferences(BuildPlan& plan, const VideoSpec& video) {
  const Expansion& x = plan.expansion;
  for (const std::string& id : plan.selection.pairs) {
    const PairJob& p = *findById(x.pairs, id);
    const std::string key =
        differenceKey(x.clip(p.members[0]).input_hash, x.clip(p.members[1]).input_hash);
    const auto it = plan.state.differences.find(key);
    if (it == plan.state.differences.end() || it->second.width != video.width ||
        it->second.height != video.height)
      plan.differences.push_back(&p);
  }
}

// Frames of each utterance that a planned clip or composite shows, from its speech duration
// (flite without audio).
std::map<std::string, int> utteranceFrames(const BuildPlan& plan, const Inputs& inputs, int fps) {
  const Expansion& x = plan.expansion;
  std::map<std::string, int> utt_frames;
  for (const Inputs::Utterance& u : inputs.utterances) {
    bool needed = false;
    for (const ClipJob* c : plan.clips) needed = needed || c->utterance == u.id;
    for (const CompositeJob* c : plan.composites)
      needed = needed || x.clip(c->members.front()).utterance == u.id;
    if (!needed) continue;
    try {
      synth::SpeechOptions so;
      so.audio = false;
      const synth::SpeechTiming speech = synth::synthesizeSpeech(synth::loadApml(u.path).words, so);
      utt_frames[u.id] = static_cast<int>(std::ceil(speech.duration * fps - 1e-9));
    } catch (const synth::SynthError& e) {
      throw StimuliError(u.path, e.message());
    }
  }
  return utt_frames;
}

}  // namespace

std::size_t compositeFrames(const CompositeJob& c, const std::vector<int>& member_frames, int fps) {
  std::size_t total = 0;
  if (c.layout == "sequential") {
    const auto gap = static_cast<std::size_t>(std::lround(render::kGapSeconds * fps));
    for (std::size_t i = 0; i < member_frames.size(); ++i)
      total += static_cast<std::size_t>(member_frames[i]) + (i > 0 ? gap : 0);
  } else {
    for (int f : member_frames) total = std::max(total, static_cast<std::size_t>(f));
  }
  return total;
}

int compositeCells(const CompositeJob& c) {
  if (c.layout == "sequential") return 1;
  return c.kind == "paired" ? 2 : 4;
}

BuildPlan planBuild(const StimulusSet& set, const Inputs& inputs, const BuildOptions& options) {
  BuildPlan plan;
  plan.expansion = expandSet(set, inputs);
  plan.selection = selectShard(plan.expansion, options.shard);
  checkOptions(options);
  plan.dir = options.out_dir;
  plan.jobs = options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  plan.state_path = pathIn(plan.dir, kStateName);
  plan.manifest_path = pathIn(plan.dir, kManifestName);
  plan.state = readRecords(plan.state_path, plan.manifest_path);
  planClips(plan);
  planComposites(plan);
  planDifferences(plan, set.video);
  return plan;
}

BuildResult estimateBuild(const BuildPlan& plan, const StimulusSet& set, const Inputs& inputs) {
  const Expansion& x = plan.expansion;
  const int fps = set.video.fps;
  const double cell_mpx = set.video.width * set.video.height / 1e6;
  std::map<std::string, int> utt_frames = utteranceFrames(plan, inputs, fps);
  BuildResult result;
  result.clips_skipped = plan.clips_skipped;
  result.composites_skipped = plan.composites_skipped;
  double cost = 0;
  for (const ClipJob* c : plan.clips) {
    result.planned.push_back("clip " + c->id + " -> " + c->path);
    cost += utt_frames[c->utterance] * cell_mpx;
  }
  for (const CompositeJob* c : plan.composites) {
    result.planned.push_back("composite " + c->id + " -> " + c->path);
    std::vector<int> mf(c->members.size(), utt_frames[x.clip(c->members.front()).utterance]);
    cost += static_cast<double>(compositeFrames(*c, mf, fps)) * cell_mpx * compositeCells(*c);
  }
  result.estimated_seconds = cost * kEstimatedSecondsPerMegapixelFrame / plan.jobs;
  result.differences_measured = static_cast<int>(plan.differences.size());
  return result;
}

Shard parseShard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &k, &slash, &n, &rest) != 3 || slash != '/' || n < 1 ||
      k < 1 || k > n) {
    throw StimuliError("--shard '" + text + "'", "expected K/N with 1 <= K <= N, e.g. 2/8");
  }
  return {k, n};
}

Selection selectShard(const Expansion& x, const Shard& shard) {
  std::set<std::string> clips, composites, pairs, rankings;
  std::size_t i = 0;
  auto mine = [&] {
    return static_cast<int>(i++ % static_cast<std::size_t>(shard.count)) + 1 == shard.index;
  };
  std::map<std::string, std::vector<std::string>> aliases;  // primary path -> clip ids
  for (const ClipJob& c : x.clips) aliases[c.path].push_back(c.id);
  auto addClip = [&](const std::string& id) {
    for (const std::string& a : aliases[x.clip(id).path]) clips.insert(a);
  };
  for (const ClipJob& c : x.clips) {
    if (c.primary && mine()) addClip(c.id);
  }
  for (const CompositeJob& c : x.composites) {
    if (!mine()) continue;
    composites.insert(c.id);
    for (const std::string& m : c.members) addClip(m);
  }
  for (const PairJob& p : x.pairs) {
    if (p.composite) {
      if (!composites.count(*p.composite)) continue;
    } else if (!mine()) {
      continue;
    }
    pairs.insert(p.id);
    for (const std::string& m : p.members) addClip(m);
  }
  for (const RankingJob& r : x.rankings) {
    if (r.composite) {
      if (!composites.count(*r.composite)) continue;
    } else if (!mine()) {
      continue;
    }
    rankings.insert(r.id);
    for (const std::string& m : r.members) addClip(m);
  }
  return {{clips.begin(), clips.end()},
          {composites.begin(), composites.end()},
          {pairs.begin(), pairs.end()},
          {rankings.begin(), rankings.end()}};
}

}  // namespace gesturelab::stimuli
