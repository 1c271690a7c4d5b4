// The builder (docs/formats.md "Builder"), in five stages over a plan (stimuli/build_plan.h):
// (1) plan: select the shard's jobs and decide, per file, whether it is up to date — the state
// file's input hash must match, and the file must have the recorded size and modification time
// (then its recorded SHA-256 is trusted) or, failing that, the recorded SHA-256 (recomputed); a
// dry run stops here with the plan's estimate; (2) synthesize what is needed (speech once per
// utterance with flite, the planners per clip, on the workers); (3) measure the missing pair
// differences and check them against the threshold — --strict stops here, before anything is
// written; (4) render the clips, then the composites from the decoded member clips; (5) write
// manifest.json and preview.html when their bytes change.
#include "stimuli/build.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <set>
#include <thread>

#include "base/file_io.h"
#include "render/clip.h"
#include "render/composite.h"
#include "render/decoder.h"
#include "render/error.h"
#include "stimuli/build_plan.h"
#include "stimuli/error.h"
#include "stimuli/preview.h"
#include "stimuli/sha256.h"
#include "synth/apml.h"
#include "synth/compare.h"
#include "synth/error.h"
#include "synth/features.h"
#include "synth/lexicon.h"
#include "synth/speech.h"
#include "synth/synthesize.h"

namespace gesturelab::stimuli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Writes `content` to `path` unless the file already holds exactly it (a no-op rebuild touches
// nothing). True when written.
bool writeIfChanged(const std::string& path, const std::string& content) {
  std::error_code ec;
  if (fs::exists(path, ec)) {
    try {
      if (base::readFile(path) == content) return false;
    } catch (const base::FileError&) {
    }
  }
  try {
    base::writeFileAtomic(path, content);
  } catch (const base::FileError& e) {
    throw StimuliError(path, e.message());
  }
  return true;
}

Difference toDifference(const synth::ScreenDifference& s) {
  Difference d;
  d.width = s.width;
  d.height = s.height;
  d.rest_threshold_m = s.rest_threshold;
  d.frames_compared = s.frames_compared;
  d.frames_total = s.frames_total;
  d.mean_px = s.mean_px;
  d.wrist_px = s.wrist_px;
  d.p95_px = s.p95_px;
  d.max_px = s.max_px;
  d.right_hand_px = s.hand_px[0];
  d.left_hand_px = s.hand_px[1];
  d.closure_diff = s.closure_diff;
  for (const synth::FeatureDelta& f : s.features) d.feature_deltas.emplace_back(f.name, f.delta);
  return d;
}

// Runs work(i) for i in [0, n) on `threads` threads; the first exception stops the others from
// starting new items and is rethrown.
void parallelFor(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&] {
    for (;;) {
      if (failed) return;
      const std::size_t i = next++;
      if (i >= n) return;
      try {
        work(i);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  const unsigned count = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), n));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < count; ++t) pool.emplace_back(run);
  run();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

std::string formatDuration(double s) {
  char buf[32];
  if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  }
  return buf;
}

// Progress over weighted work items (weight: output pixel-frames), a bar with an ETA on a
// terminal, plain lines otherwise. Thread-safe.
class Progress {
 public:
  Progress(std::ostream* out, bool terminal, double total_weight, int total_items)
      : out_(out), terminal_(terminal), total_(total_weight), items_(total_items) {}

  void done(const std::string& what, double weight, double seconds) {
    std::lock_guard lock(mutex_);
    done_ += weight;
    ++finished_;
    if (out_ == nullptr) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = done_ > 0 ? elapsed * (total_ - done_) / done_ : 0;
    if (terminal_) {
      constexpr int kBar = 30;
      const int filled = total_ > 0 ? static_cast<int>(kBar * done_ / total_) : kBar;
      *out_ << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
            << std::string(static_cast<std::size_t>(kBar - filled), '.') << "] " << finished_ << "/"
            << items_ << "  " << formatDuration(elapsed) << " elapsed, ETA " << formatDuration(eta)
            << "   " << std::flush;
      if (finished_ == items_) *out_ << "\n";
    } else {
      char buf[64];
      std::snprintf(buf, sizeof buf, " (%.1f s, ETA %s)", seconds, formatDuration(eta).c_str());
      *out_ << "[" << finished_ << "/" << items_ << "] built " << what << buf << "\n" << std::flush;
    }
  }

 private:
  std::ostream* out_;
  bool terminal_;
  double total_;
  int items_;
  double done_ = 0;
  int finished_ = 0;
  std::mutex mutex_;
  Clock::time_point start_ = Clock::now();
};

// --- (2) synthesize ---------------------------------------------------------------------------

// The animations of a build, one per input hash.
using Animations = std::map<std::string, std::unique_ptr<synth::Animation>>;

const synth::Animation& animationOf(const Animations& anims, const Expansion& x,
                                    const std::string& clip_id) {
  return *anims.at(x.clip(clip_id).input_hash);
}

// The clips whose animations the later stages need, one id per input hash: those to render, the
// members of the composites to render and of the pairs to measure.
std::map<std::string, std::string> animationsNeeded(const BuildPlan& plan) {
  const Expansion& x = plan.expansion;
  std::set<std::string> anim_ids;
  for (const ClipJob* c : plan.clips) anim_ids.insert(c->id);
  for (const CompositeJob* c : plan.composites)
    for (const std::string& m : c->members) anim_ids.insert(x.clip(m).id);
  for (const PairJob* p : plan.differences)
    for (const std::string& m : p->members) anim_ids.insert(m);
  std::map<std::string, std::string> anim_by_hash;  // input hash -> clip id synthesized
  for (const std::string& id : anim_ids) anim_by_hash.emplace(x.clip(id).input_hash, id);
  return anim_by_hash;
}

// Speech once per utterance, then the planners per clip on the workers.
Animations synthesizeAnimations(const BuildPlan& plan, const StimulusSet& set,
                                const Inputs& inputs) {
  const Expansion& x = plan.expansion;
  const std::map<std::string, std::string> anim_by_hash = animationsNeeded(plan);
  Animations anims;
  if (anim_by_hash.empty()) return anims;
  std::map<std::string, synth::Apml> apml;
  std::map<std::string, synth::SpeechTiming> speech;
  std::optional<synth::Lexicon> lexicon;
  try {
    lexicon = synth::Lexicon::load(inputs.lexicon_dir);
    for (const auto& [hash, id] : anim_by_hash) {
      const std::string& utt = x.clip(id).utterance;
      if (apml.count(utt)) continue;
      const auto u = std::find_if(inputs.utterances.begin(), inputs.utterances.end(),
                                  [&](const Inputs::Utterance& v) { return v.id == utt; });
      apml.emplace(utt, synth::loadApml(u->path));
      speech.emplace(utt, synth::synthesizeSpeech(apml.at(utt).words));
    }
  } catch (const synth::SynthError& e) {
    throw StimuliError("synthesis", e.what());
  }
  std::vector<std::pair<std::string, std::string>> list(anim_by_hash.begin(), anim_by_hash.end());
  for (const auto& [hash, id] : list) anims[hash] = nullptr;
  std::mutex anims_mutex;
  parallelFor(list.size(), plan.jobs, [&](std::size_t i) {
    const ClipJob& c = x.clip(list[i].second);
    synth::SynthesisOptions so;
    so.fps = set.video.fps;
    so.seed = set.seed;
    synth::AgentProfile agent = inputs.agent;
    agent.model = c.model;
    try {
      auto a = std::make_unique<synth::Animation>(synth::synthesize(
          apml.at(c.utterance), speech.at(c.utterance), *lexicon, agent, c.expressivity, so));
      a->utterance = c.utterance;
      std::lock_guard lock(anims_mutex);
      anims[list[i].first] = std::move(a);
    } catch (const synth::SynthError& e) {
      throw StimuliError("clip " + c.id, e.what());
    }
  });
  return anims;
}

// --- (3) measure ------------------------------------------------------------------------------

// The plan's pair differences, at the clip size under the renderer's camera, into the state.
// Returns how many were measured.
int measureDifferences(BuildPlan& plan, const Animations& anims, const VideoSpec& video) {
  const Expansion& x = plan.expansion;
  std::vector<Difference> measured(plan.differences.size());
  parallelFor(plan.differences.size(), plan.jobs, [&](std::size_t i) {
    const PairJob& p = *plan.differences[i];
    synth::CompareOptions co;
    co.width = video.width;
    co.height = video.height;
    co.label_a = p.members[0];
    co.label_b = p.members[1];
    try {
      measured[i] = toDifference(synth::compareAnimations(animationOf(anims, x, p.members[0]),
                                                          animationOf(anims, x, p.members[1]), co));
    } catch (const synth::SynthError& e) {
      throw StimuliError("pair " + p.id, e.what());
    }
  });
  for (std::size_t i = 0; i < plan.differences.size(); ++i) {
    const PairJob& p = *plan.differences[i];
    plan.state.differences[differenceKey(x.clip(p.members[0]).input_hash,
                                         x.clip(p.members[1]).input_hash)] = measured[i];
    plan.state_changed = true;
  }
  return static_cast<int>(plan.differences.size());
}

// The perceptibility check of the selected pairs, per model, into result.models, and a warning
// per pair below the threshold; with --strict, any such pair is an error.
void checkPerceptibility(const BuildPlan& plan, const StimulusSet& set, const BuildOptions& options,
                         BuildResult& result) {
  const Expansion& x = plan.expansion;
  for (synth::Model model : x.models) result.models.push_back({model, 0, 0});
  for (const std::string& id : plan.selection.pairs) {
    const PairJob& p = *findById(x.pairs, id);
    const Difference& d = plan.state.differences.at(
        differenceKey(x.clip(p.members[0]).input_hash, x.clip(p.members[1]).input_hash));
    ModelCheck& check = *std::find_if(result.models.begin(), result.models.end(),
                                      [&](const ModelCheck& m) { return m.model == p.model; });
    ++check.pairs;
    if (d.mean_px < options.min_difference_px) {
      ++check.below;
      char buf[160];
      std::snprintf(buf, sizeof buf, "pair %s: mean difference %.2f px at %dx%d, below %.2f px",
                    p.id.c_str(), d.mean_px, d.width, d.height, options.min_difference_px);
      result.warnings.push_back(buf);
    }
  }
  if (options.strict && !result.warnings.empty()) {
    std::string list;
    for (const std::string& w : result.warnings) list += "\n  " + w;
    throw StimuliError(set.file, std::to_string(result.warnings.size()) +
                                     " pair(s) below the --min-difference threshold (" +
                                     modelSummary(result.models, options.min_difference_px) +
                                     "; --strict: nothing built):" + list);
  }
}

// --- (4) render -------------------------------------------------------------------------------

void createFolders(const std::string& dir) {
  std::error_code ec;
  for (const char* sub : {"", "clips", "composites", "stills"}) {
    fs::create_directories(pathIn(dir, sub), ec);
    if (ec) throw StimuliError(pathIn(dir, sub), "cannot create the folder: " + ec.message());
  }
}

// Records finished files in the plan's state and rewrites the state file after each (so that a
// killed build resumes). Thread-safe.
class StateRecorder {
 public:
  explicit StateRecorder(BuildPlan& plan) : plan_(plan) {}

  void record(const std::string& path, const std::string& input_hash, int frames,
              const std::string& still) {
    FileRecord r;
    r.input_hash = input_hash;
    r.sha256 = sha256File(pathIn(plan_.dir, path));
    const FileStat st = statFile(pathIn(plan_.dir, path));
    r.size = st.size;
    r.mtime_ns = st.mtime_ns;
    r.frames = frames;
    if (!still.empty()) r.still_sha256 = sha256File(pathIn(plan_.dir, still));
    std::lock_guard lock(mutex_);
    plan_.state.files[path] = r;
    plan_.state_changed = true;
    try {
      base::writeFileAtomic(plan_.state_path, stateJson(plan_.state));
    } catch (const base::FileError& e) {
      throw StimuliError(plan_.state_path, e.message());
    }
  }

 private:
  BuildPlan& plan_;
  std::mutex mutex_;
};

render::ClipOptions clipOptions(const VideoSpec& video, const BuildOptions& options) {
  render::ClipOptions clip_options;
  clip_options.encode.width = video.width;
  clip_options.encode.height = video.height;
  clip_options.encode.fps = video.fps;
  clip_options.encode.crf = video.crf;
  clip_options.encode.preset = video.x264_preset;
  clip_options.render.samples = video.samples;
  clip_options.render.gl_backend = options.gl;
  return clip_options;
}

// What the render stage shares: the plan, its animations, the clip settings, the records and the
// progress; `cell_mpx` is one cell's megapixels (the progress weights are output pixel-frames).
struct RenderContext {
  BuildPlan& plan;
  const Animations& anims;
  const render::ClipOptions& clip_options;
  double cell_mpx;
  StateRecorder& recorder;
  Progress& progress;
};

// The composites' progress weights, in the plan's order.
std::vector<double> compositeWeights(const BuildPlan& plan, const Animations& anims, int fps,
                                     double cell_mpx) {
  std::vector<double> comp_weight;
  for (const CompositeJob* c : plan.composites) {
    std::vector<int> mf;
    for (const std::string& m : c->members)
      mf.push_back(static_cast<int>(animationOf(anims, plan.expansion, m).frames.size()));
    comp_weight.push_back(static_cast<double>(compositeFrames(*c, mf, fps)) * cell_mpx *
                          compositeCells(*c));
  }
  return comp_weight;
}

void renderClips(const RenderContext& r) {
  const std::string& dir = r.plan.dir;
  parallelFor(r.plan.clips.size(), r.plan.jobs, [&](std::size_t i) {
    const ClipJob& c = *r.plan.clips[i];
    const auto t0 = Clock::now();
    const synth::Animation& a = animationOf(r.anims, r.plan.expansion, c.id);
    render::ClipOptions o = r.clip_options;
    o.still_path = pathIn(dir, c.still);
    try {
      render::renderClip(a, o, pathIn(dir, c.path));
    } catch (const render::RenderError& e) {
      throw StimuliError("clip " + c.id, e.what());
    }
    r.recorder.record(c.path, c.input_hash, static_cast<int>(a.frames.size()), c.still);
    r.progress.done(c.path, a.frames.size() * r.cell_mpx,
                    std::chrono::duration<double>(Clock::now() - t0).count());
  });
}

// The composites, from their members' decoded clips (rendered before).
void renderComposites(const RenderContext& r, const std::vector<double>& comp_weight) {
  const std::string& dir = r.plan.dir;
  const Expansion& x = r.plan.expansion;
  const int fps = r.clip_options.encode.fps;
  parallelFor(r.plan.composites.size(), r.plan.jobs, [&](std::size_t i) {
    const CompositeJob& c = *r.plan.composites[i];
    const auto t0 = Clock::now();
    std::map<const synth::Animation*, std::string> source;
    std::vector<const synth::Animation*> members;
    for (const std::string& m : c.members) {
      const synth::Animation* a = &animationOf(r.anims, x, m);
      members.push_back(a);
      source[a] = pathIn(dir, x.clip(m).path);
    }
    render::ClipOptions o = r.clip_options;
    o.frame_renderer = [&](const synth::Animation& anim, const render::RenderOptions& ro) {
      return render::makeDecodedFrameRenderer(source.at(&anim), ro.width, ro.height);
    };
    try {
      if (c.kind == "paired") {
        render::renderPaired(*members[0], *members[1],
                             c.layout == "sequential" ? render::PairLayout::Sequential
                                                      : render::PairLayout::SideBySide,
                             o, pathIn(dir, c.path));
      } else {
        render::renderRanked(
            {members[0], members[1], members[2], members[3]},
            c.layout == "sequential" ? render::RankLayout::Sequential : render::RankLayout::Grid, o,
            pathIn(dir, c.path));
      }
    } catch (const render::RenderError& e) {
      throw StimuliError("composite " + c.id, e.what());
    }
    std::vector<int> mf;
    for (const synth::Animation* a : members) mf.push_back(static_cast<int>(a->frames.size()));
    r.recorder.record(c.path, c.input_hash, static_cast<int>(compositeFrames(c, mf, fps)), "");
    r.progress.done(c.path, comp_weight[i],
                    std::chrono::duration<double>(Clock::now() - t0).count());
  });
}

// The clips, then the composites; the state file is rewritten after every finished file.
void renderFiles(BuildPlan& plan, const Animations& anims, const StimulusSet& set,
                 const BuildOptions& options, BuildResult& result) {
  const VideoSpec& video = set.video;
  createFolders(plan.dir);
  StateRecorder recorder(plan);
  const render::ClipOptions clip_options = clipOptions(video, options);
  const double cell_mpx = video.width * video.height / 1e6;
  double total_weight = 0;
  for (const ClipJob* c : plan.clips)
    total_weight += animationOf(anims, plan.expansion, c->id).frames.size() * cell_mpx;
  const std::vector<double> comp_weight = compositeWeights(plan, anims, video.fps, cell_mpx);
  for (double w : comp_weight) total_weight += w;
  Progress progress(options.log, options.terminal, total_weight,
                    static_cast<int>(plan.clips.size() + plan.composites.size()));
  const RenderContext context{plan, anims, clip_options, cell_mpx, recorder, progress};
  renderClips(context);
  result.clips_built = static_cast<int>(plan.clips.size());
  renderComposites(context, comp_weight);
  result.composites_built = static_cast<int>(plan.composites.size());
}

// --- (5) the manifest -------------------------------------------------------------------------

ManifestClip manifestClip(const ClipJob& c, const FileRecord& r, int fps) {
  ManifestClip mc;
  mc.id = c.id;
  mc.path = c.path;
  mc.sha256 = r.sha256;
  mc.frames = r.frames;
  mc.duration = static_cast<double>(r.frames) / fps;
  mc.utterance = c.utterance;
  mc.model = c.model;
  mc.expressivity = c.expressivity;
  mc.role = c.role;
  mc.dimension = c.dimension;
  mc.direction = c.direction;
  mc.intent = c.intent;
  mc.input_hash = c.input_hash;
  mc.still = c.still;
  mc.still_sha256 = r.still_sha256;
  return mc;
}

ManifestComposite manifestComposite(const CompositeJob& c, const FileRecord& r, int fps) {
  ManifestComposite mc;
  mc.id = c.id;
  mc.path = c.path;
  mc.sha256 = r.sha256;
  mc.frames = r.frames;
  mc.duration = static_cast<double>(r.frames) / fps;
  mc.kind = c.kind;
  mc.layout = c.layout;
  mc.model = c.model;
  mc.members = c.members;
  mc.input_hash = c.input_hash;
  return mc;
}

// A pair with its members' input hashes and recorded difference.
ManifestPair manifestPair(const PairJob& p, const Expansion& x, const State& state,
                          double min_difference_px) {
  ManifestPair mp;
  mp.id = p.id;
  mp.utterance = p.utterance;
  mp.dimension = p.dimension;
  mp.direction = p.direction;
  mp.model = p.model;
  mp.order = p.order;
  mp.value = p.value;
  mp.members = p.members;
  mp.composite = p.composite;
  mp.member_hashes = {x.clip(p.members[0]).input_hash, x.clip(p.members[1]).input_hash};
  mp.difference = state.differences.at(differenceKey(mp.member_hashes[0], mp.member_hashes[1]));
  mp.perceptible = mp.difference.mean_px >= min_difference_px;
  return mp;
}

ManifestRanking manifestRanking(const RankingJob& r) {
  ManifestRanking mr;
  mr.id = r.id;
  mr.utterance = r.utterance;
  mr.intent = r.intent;
  mr.model = r.model;
  mr.order = r.order;
  mr.members = r.members;
  mr.conditions = r.conditions;
  mr.composite = r.composite;
  return mr;
}

// The manifest of the selection, from the expansion and the records.
Manifest manifestOf(const BuildPlan& plan, const StimulusSet& set, const Inputs& inputs,
                    const BuildOptions& options) {
  const Expansion& x = plan.expansion;
  const VideoSpec& video = set.video;
  Manifest m;
  m.set = set.name;
  m.program = inputs.program_version;
  m.set_hash = expansionHash(x);
  if (options.shard.count > 1)
    m.shard = std::to_string(options.shard.index) + "/" + std::to_string(options.shard.count);
  m.min_difference_px = options.min_difference_px;
  m.video = {video.width, video.height, video.fps, video.crf, video.x264_preset};
  for (const std::string& id : plan.selection.clips) {
    const ClipJob& c = x.clip(id);
    m.clips.push_back(manifestClip(c, plan.state.files.at(c.path), video.fps));
  }
  for (const std::string& id : plan.selection.composites) {
    const CompositeJob& c = *findById(x.composites, id);
    m.composites.push_back(manifestComposite(c, plan.state.files.at(c.path), video.fps));
  }
  for (const std::string& id : plan.selection.pairs)
    m.pairs.push_back(
        manifestPair(*findById(x.pairs, id), x, plan.state, options.min_difference_px));
  for (const std::string& id : plan.selection.rankings)
    m.rankings.push_back(manifestRanking(*findById(x.rankings, id)));
  return m;
}

}  // namespace

std::string expansionHash(const Expansion& x) {
  Sha256 h;
  for (const ClipJob& c : x.clips) h.update("clip " + c.id + " " + c.input_hash + "\n");
  for (const CompositeJob& c : x.composites)
    h.update("composite " + c.id + " " + c.input_hash + "\n");
  for (const PairJob& p : x.pairs)
    h.update("pair " + p.id + " " + p.members[0] + " " + p.members[1] + "\n");
  for (const RankingJob& r : x.rankings) {
    h.update("ranking " + r.id);
    for (const std::string& m : r.members) h.update(" " + m);
    h.update("\n");
  }
  return h.hexDigest();
}

std::string modelSummary(const std::vector<ModelCheck>& models, double min_difference_px) {
  std::string out;
  for (const ModelCheck& m : models) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s: %d of %d pair(s) below %.2f px",
                  std::string(synth::toString(m.model)).c_str(), m.below, m.pairs,
                  min_difference_px);
    out += (out.empty() ? "" : "; ") + std::string(buf);
  }
  return out;
}

BuildResult buildSet(const StimulusSet& set, const Inputs& inputs, const BuildOptions& options) {
  BuildPlan plan = planBuild(set, inputs, options);
  if (options.dry_run) return estimateBuild(plan, set, inputs);
  BuildResult result;
  result.clips_skipped = plan.clips_skipped;
  result.composites_skipped = plan.composites_skipped;
  const Animations anims = synthesizeAnimations(plan, set, inputs);
  result.differences_measured = measureDifferences(plan, anims, set.video);
  checkPerceptibility(plan, set, options, result);
  renderFiles(plan, anims, set, options, result);
  const Manifest m = manifestOf(plan, set, inputs, options);
  // The state first: a manifest is only ever written over complete files.
  if (plan.state_changed) writeIfChanged(plan.state_path, stateJson(plan.state));
  result.manifest_written = writeIfChanged(plan.manifest_path, manifestJson(m));
  writeIfChanged(pathIn(plan.dir, kPreviewName), previewHtml(m));
  return result;
}

}  // namespace gesturelab::stimuli
