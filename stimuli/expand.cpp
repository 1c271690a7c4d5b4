// Set expansion: ids, roles, settings and content hashes (docs/formats.md "Stimulus set
// definition").
#include "stimuli/expand.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include "render/composite.h"
#include "render/encoder.h"
#include "stimuli/error.h"
#include "stimuli/sha256.h"
#include "synth/camera.h"
#include "synth/error.h"
#include "synth/xml_reader.h"

namespace gesturelab::stimuli {

namespace {

namespace fs = std::filesystem;

// The version of the hashed texts' layout: a change here changes every hash.
constexpr const char* kClipHashFormat = "gesturelab-stimulus-clip 1";
constexpr const char* kCompositeHashFormat = "gesturelab-stimulus-composite 1";

std::string fileSha(const std::string& path, const StimulusSet& set, int line,
                    const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw StimuliError(set.file, line, what + " '" + path + "' does not exist or is not a file");
  }
  return sha256File(path);
}

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// "0.5" style, for ids: the shortest text that reads back as the value.
std::string idNumber(double v) { return synth::formatNumber(v); }

synth::Expressivity neutralOf(const StimulusSet& set, const Inputs& inputs) {
  synth::Expressivity e = inputs.agent.defaults;
  for (std::size_t i = 0; i < synth::kDimensionCount; ++i) {
    if (set.neutral[i]) e[synth::Expressivity::kNames[i]] = *set.neutral[i];
  }
  return e;
}

std::vector<std::string> blockUtterances(const StimulusSet& set,
                                         const std::vector<std::string>& ids) {
  if (!ids.empty()) return ids;
  std::vector<std::string> all;
  for (const UtteranceSpec& u : set.utterances) all.push_back(u.id);
  return all;
}

std::string videoLine(const VideoSpec& v) {
  return "video " + std::to_string(v.width) + "x" + std::to_string(v.height) + " fps " +
         std::to_string(v.fps) + " crf " + std::to_string(v.crf) + " x264 " + v.x264_preset +
         " samples " + std::to_string(v.samples) + " audio " +
         std::to_string(render::EncodeOptions{}.audio_rate) + "\n";
}

}  // namespace

Inputs loadInputs(const StimulusSet& set, const std::string& data_root,
                  const std::string& program_version) {
  Inputs in;
  in.program_version = program_version;
  for (const UtteranceSpec& u : set.utterances) {
    Inputs::Utterance iu;
    iu.id = u.id;
    iu.path = resolvePath(set, u.file, data_root);
    iu.sha256 = fileSha(iu.path, set, u.line, "utterance file");
    in.utterances.push_back(iu);
  }
  const auto located = [&](const std::optional<PathRef>& ref, const std::string& fallback) {
    return ref ? resolvePath(set, *ref, data_root) : (fs::path(data_root) / fallback).string();
  };
  const int agent_line = set.agent ? set.agent->line : 0;
  in.agent_path = located(set.agent, "agents/default.xml");
  in.agent_sha256 = fileSha(in.agent_path, set, agent_line, "agent profile");
  in.presets_path = located(set.presets, "presets.xml");
  in.presets_sha256 =
      fileSha(in.presets_path, set, set.presets ? set.presets->line : 0, "presets file");
  in.lexicon_dir = located(set.lexicon, "lexicon");
  std::error_code ec;
  if (!fs::is_directory(in.lexicon_dir, ec)) {
    throw StimuliError(set.file, set.lexicon ? set.lexicon->line : 0,
                       "lexicon folder '" + in.lexicon_dir + "' does not exist");
  }
  for (const fs::directory_entry& e : fs::directory_iterator(in.lexicon_dir)) {
    if (!e.is_regular_file()) continue;
    in.lexicon_files.emplace_back(e.path().filename().string(), sha256File(e.path().string()));
  }
  std::sort(in.lexicon_files.begin(), in.lexicon_files.end());
  try {
    in.agent = synth::loadAgentProfile(in.agent_path);
  } catch (const synth::SynthError& e) {
    throw StimuliError(set.file, agent_line, "agent profile: " + std::string(e.what()));
  }
  try {
    in.presets = synth::loadPresets(in.presets_path);
  } catch (const synth::SynthError& e) {
    throw StimuliError(set.file, set.presets ? set.presets->line : 0,
                       "presets: " + std::string(e.what()));
  }
  return in;
}

const ClipJob& Expansion::clip(const std::string& id) const {
  const auto it = std::lower_bound(clips.begin(), clips.end(), id,
                                   [](const ClipJob& c, const std::string& k) { return c.id < k; });
  if (it == clips.end() || it->id != id) throw StimuliError(id, "no such clip in the set");
  return *it;
}

std::vector<synth::Model> blockModels(const StimulusSet& set, const ModelList& block,
                                      const Inputs& inputs) {
  if (!block.models.empty()) return block.models;
  if (!set.models.models.empty()) return set.models.models;
  return {inputs.agent.model};
}

std::string clipHashText(const Inputs& inputs, const StimulusSet& set, const std::string& utterance,
                         const synth::Expressivity& e, synth::Model model) {
  const auto u = std::find_if(inputs.utterances.begin(), inputs.utterances.end(),
                              [&](const Inputs::Utterance& x) { return x.id == utterance; });
  if (u == inputs.utterances.end()) throw StimuliError(utterance, "unknown utterance");
  std::string t = std::string(kClipHashFormat) + "\n";
  t += "program " + inputs.program_version + "\n";
  t += "utterance " + u->sha256 + "\n";
  t += "agent " + inputs.agent_sha256 + "\n";
  t += "presets " + inputs.presets_sha256 + "\n";
  for (const auto& [name, sha] : inputs.lexicon_files) t += "lexicon " + name + " " + sha + "\n";
  t += "expressivity";
  for (std::string_view n : synth::Expressivity::kNames)
    t += " " + std::string(n) + "=" + g17(e[n]);
  t += "\n";
  t += "camera " + set.camera + " height " + g17(synth::kCameraHeight) + " distance " +
       g17(synth::kCameraDistance) + " box " + g17(synth::kFrameHalfWidth) + " " +
       g17(synth::kFrameBottom) + " " + g17(synth::kFrameTop) + " planes " +
       g17(synth::kNearPlane) + " " + g17(synth::kFarPlane) + "\n";
  t += videoLine(set.video);
  t +=
      "synthesis fps " + std::to_string(set.video.fps) + " seed " + std::to_string(set.seed) + "\n";
  if (model != inputs.agent.model) t += "model " + std::string(synth::toString(model)) + "\n";
  return t;
}

std::string clipHashText(const Inputs& inputs, const StimulusSet& set, const std::string& utterance,
                         const synth::Expressivity& e) {
  return clipHashText(inputs, set, utterance, e, inputs.agent.model);
}

namespace {

// One expansion in the making: the clips by id (and the line each comes from, for errors), the
// composites' lines, and the expansion the blocks add to.
class Expander {
 public:
  Expander(const StimulusSet& set, const Inputs& inputs)
      : set_(set), inputs_(inputs), neutral_(neutralOf(set, inputs)) {
    try {
      neutral_.validate("the neutral setting");
    } catch (const synth::SynthError& e) {
      throw StimuliError(set.file, set.neutral_line, e.message());
    }
    // The models of the blocks; more than one between them puts the model into every id.
    if (set.single) single_models_ = blockModels(set, set.single->models, inputs);
    if (set.combined) combined_models_ = blockModels(set, set.combined->models, inputs);
    for (synth::Model m : synth::kModels) {
      const auto uses = [m](const std::vector<synth::Model>& v) {
        return std::find(v.begin(), v.end(), m) != v.end();
      };
      if (uses(single_models_) || uses(combined_models_)) x_.models.push_back(m);
    }
    x_.model_in_ids = x_.models.size() > 1;
  }

  // The single-parameter test: per model and utterance, the neutral clip, every modified clip and
  // its pairs in the orders asked for.
  void singleParameter(const SingleParameterSpec& s) {
    for (const DimensionSpec& d : s.dimensions) {
      checkDirections(set_, d, neutral_[d.name]);
    }
    for (synth::Model model : single_models_)
      for (const std::string& utt : blockUtterances(set_, s.utterances)) {
        const std::string n_id = neutralClip(model, utt, s.line);
        for (const DimensionSpec& d : s.dimensions) {
          for (const char* dir : {"increase", "decrease"}) {
            const std::vector<double>& values =
                std::string_view(dir) == "increase" ? d.increase : d.decrease;
            for (double v : values) {
              const ClipJob c = modifiedClip(model, utt, d, dir, v, values.size() > 1);
              addPairs(s, c, n_id, v, d.line);
            }
          }
        }
      }
  }

  // The combined test: per model, utterance and intent, the strong, slight and inconsistent clips
  // (and the neutral one) and the Latin square's ranking groups.
  void combined(const CombinedSpec& cb) {
    for (synth::Model model : combined_models_)
      for (const std::string& utt : blockUtterances(set_, cb.utterances)) {
        const std::string n_id = neutralClip(model, utt, cb.line);
        for (const IntentSpec& intent : cb.intents) {
          std::array<std::string, 4> by_condition;
          by_condition[0] = n_id;
          for (int k = 1; k < 4; ++k)
            by_condition[static_cast<std::size_t>(k)] = intentClip(model, utt, intent, k);
          addRankings(cb, model, utt, intent, by_condition);
        }
      }
  }

  // Identical settings are built once: the first id (in sorted order) of each hash owns the file.
  // Then the composites' paths and hashes, and everything sorted by id.
  Expansion finish() {
    std::map<std::string, std::string> owner;  // input hash -> clip id
    for (auto& [id, c] : clips_) {
      auto [it, fresh] = owner.emplace(c.input_hash, id);
      c.primary = fresh;
      c.path = "clips/" + it->second + ".mp4";
      c.still = "stills/" + it->second + ".png";
      x_.clips.push_back(c);
    }
    for (CompositeJob& c : x_.composites) {
      c.path = "composites/" + c.id + ".mp4";
      std::string t = std::string(kCompositeHashFormat) + "\n";
      t += "program " + inputs_.program_version + "\n";
      t += "kind " + c.kind + " layout " + c.layout + "\n";
      for (const std::string& m : c.members) t += "member " + x_.clip(m).input_hash + "\n";
      t += videoLine(set_.video);
      t += "gap " + g17(render::kGapSeconds) + "\n";
      c.input_hash = sha256Hex(t);
    }
    auto byId = [](const auto& a, const auto& b) { return a.id < b.id; };
    std::sort(x_.composites.begin(), x_.composites.end(), byId);
    std::sort(x_.pairs.begin(), x_.pairs.end(), byId);
    std::sort(x_.rankings.begin(), x_.rankings.end(), byId);
    return std::move(x_);
  }

 private:
  // The prefix of a clip's id below which its kind-specific part follows: [MODEL-]UTTERANCE.
  std::string stem(synth::Model m, const std::string& utt) const {
    return x_.model_in_ids ? std::string(synth::toString(m)) + "-" + utt : utt;
  }

  // Hashes the clip and adds it; the same id again must have the same hash and role.
  void addClip(ClipJob c, int line) {
    c.input_hash = sha256Hex(clipHashText(inputs_, set_, c.utterance, c.expressivity, c.model));
    if (auto it = clips_.find(c.id); it != clips_.end()) {
      if (it->second.input_hash != c.input_hash || it->second.role != c.role) {
        throw StimuliError(set_.file, line,
                           "duplicate id '" + c.id + "' (also made at line " +
                               std::to_string(clip_lines_[c.id]) + " with other settings)");
      }
      return;
    }
    clip_lines_[c.id] = line;
    clips_.emplace(c.id, std::move(c));
  }

  void addComposite(CompositeJob c, int line) {
    if (clips_.count(c.id) || composite_lines_.count(c.id)) {
      throw StimuliError(set_.file, line, "duplicate id '" + c.id + "'");
    }
    composite_lines_[c.id] = line;
    x_.composites.push_back(std::move(c));
  }

  // Adds the neutral clip of an utterance under a model; returns its id.
  std::string neutralClip(synth::Model m, const std::string& utt, int line) {
    ClipJob c;
    c.id = stem(m, utt) + "-neutral";
    c.utterance = utt;
    c.model = m;
    c.expressivity = neutral_;
    c.role = "neutral";
    addClip(c, line);
    return c.id;
  }

  // Adds the neutral setting with dimension d at value v (the value in the id when the direction
  // has several).
  ClipJob modifiedClip(synth::Model model, const std::string& utt, const DimensionSpec& d,
                       const char* dir, double v, bool value_in_id) {
    ClipJob c;
    c.id = stem(model, utt) + "-" + d.name + "-" + dir + (value_in_id ? "-" + idNumber(v) : "");
    c.utterance = utt;
    c.model = model;
    c.expressivity = neutral_;
    c.expressivity[d.name] = v;
    c.role = "modified";
    c.dimension = d.name;
    c.direction = dir;
    addClip(c, d.line);
    return c;
  }

  // The forced-choice pairs of the modified clip `c` against the neutral `n_id`, one per order
  // asked for, each with its paired composite unless the layout is separate.
  void addPairs(const SingleParameterSpec& s, const ClipJob& c, const std::string& n_id, double v,
                int line) {
    const std::string prefix = stem(c.model, c.utterance);
    const std::string m_suffix = c.id.substr(prefix.size() + 1);
    for (int order = 0; order < 2; ++order) {
      if (order == 0 && !s.neutral_first) continue;
      if (order == 1 && !s.modified_first) continue;
      PairJob p;
      p.utterance = c.utterance;
      p.model = c.model;
      p.dimension = *c.dimension;
      p.direction = *c.direction;
      p.value = v;
      p.members = order == 0 ? std::array{n_id, c.id} : std::array{c.id, n_id};
      p.order = order == 0 ? "neutral-first" : "modified-first";
      p.id = "pair-" + prefix + "-" + (order == 0 ? "neutral-" + m_suffix : m_suffix + "-neutral");
      if (s.layout != PairLayout::Separate) {
        CompositeJob cj;
        cj.id = p.id;
        cj.kind = "paired";
        cj.model = c.model;
        cj.layout = std::string(toString(s.layout));
        cj.members = {p.members[0], p.members[1]};
        addComposite(cj, line);
        p.composite = p.id;
      }
      x_.pairs.push_back(p);
    }
  }

  // Adds the clip of condition k (1 strong, 2 slight: the intent's preset at its strength over the
  // neutral; 3 inconsistent: the neutral with the intent's <inconsistent> values); returns its id.
  std::string intentClip(synth::Model model, const std::string& utt, const IntentSpec& intent,
                         int k) {
    ClipJob c;
    c.role = std::string(kRankConditions[static_cast<std::size_t>(k)]);
    c.id = stem(model, utt) + "-" + intent.name + "-" + c.role;
    c.utterance = utt;
    c.model = model;
    c.intent = intent.name;
    try {
      if (k == 3) {
        c.expressivity = neutral_;
        for (std::size_t i = 0; i < synth::kDimensionCount; ++i) {
          if (intent.inconsistent[i])
            c.expressivity[synth::Expressivity::kNames[i]] = *intent.inconsistent[i];
        }
      } else {
        const double strength = k == 1 ? intent.strong : intent.slight;
        c.expressivity =
            synth::applyPreset(neutral_, inputs_.presets, intent.name + ":" + g17(strength));
      }
      c.expressivity.validate(c.id);
    } catch (const synth::SynthError& e) {
      throw StimuliError(set_.file, k == 3 ? intent.inconsistent_line : intent.line,
                         "intent '" + intent.name + "': " + e.message());
    }
    addClip(c, intent.line);
    return c.id;
  }

  // One ranking group per row of the block's Latin square, each with its ranked composite unless
  // the layout is separate.
  void addRankings(const CombinedSpec& cb, synth::Model model, const std::string& utt,
                   const IntentSpec& intent, const std::array<std::string, 4>& by_condition) {
    for (std::size_t row = 0; row < 4; ++row) {
      RankingJob r;
      r.utterance = utt;
      r.model = model;
      r.intent = intent.name;
      r.order = static_cast<int>(row) + 1;
      r.id = "rank-" + stem(model, utt) + "-" + intent.name + "-" + std::to_string(r.order);
      for (std::size_t pos = 0; pos < 4; ++pos) {
        const auto cond = static_cast<std::size_t>(cb.orders[row][pos] - 1);
        r.members[pos] = by_condition[cond];
        r.conditions[pos] = std::string(kRankConditions[cond]);
      }
      if (cb.layout != RankLayout::Separate) {
        CompositeJob cj;
        cj.id = r.id;
        cj.kind = "ranked";
        cj.model = model;
        cj.layout = std::string(toString(cb.layout));
        cj.members.assign(r.members.begin(), r.members.end());
        addComposite(cj, intent.line);
        r.composite = r.id;
      }
      x_.rankings.push_back(r);
    }
  }

  const StimulusSet& set_;
  const Inputs& inputs_;
  synth::Expressivity neutral_;
  std::vector<synth::Model> single_models_, combined_models_;
  Expansion x_;
  std::map<std::string, ClipJob> clips_;
  std::map<std::string, int> clip_lines_;       // where each clip id comes from (for errors)
  std::map<std::string, int> composite_lines_;  // and each composite id
};

}  // namespace

Expansion expandSet(const StimulusSet& set, const Inputs& inputs) {
  Expander e(set, inputs);
  if (set.single) e.singleParameter(*set.single);
  if (set.combined) e.combined(*set.combined);
  return e.finish();
}

}  // namespace gesturelab::stimuli
