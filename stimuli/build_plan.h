// The builder's plan (docs/formats.md "Builder", step 1): what a build of a set into a folder
// will make, decided before anything is synthesized — the shard's selection, the records of what
// is built already, and the clips, composites and pair differences still to do. The dry run is
// the plan's estimate. buildSet() (stimuli/build.h) then synthesizes, measures, renders and
// writes the manifest over it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "stimuli/build.h"
#include "stimuli/build_state.h"
#include "stimuli/expand.h"
#include "stimuli/set.h"

namespace gesturelab::stimuli {

struct BuildPlan {
  Expansion expansion;
  Selection selection;  // the shard's ids
  std::string dir;      // the output folder
  std::string state_path, manifest_path;
  unsigned jobs = 1;  // worker threads
  // What is recorded: the state file, else the old manifest's entries (SHA-256 only: no stat);
  // planning adds a record for every file it looks at.
  State state;
  bool state_changed = false;  // a record differs from the state file's
  // To do, in the selection's order (pointers into `expansion`): the clips that own a file, the
  // composites, and the pairs whose difference at the set's clip size is not recorded.
  std::vector<const ClipJob*> clips;
  std::vector<const CompositeJob*> composites;
  std::vector<const PairJob*> differences;
  int clips_skipped = 0, composites_skipped = 0;  // up to date

  BuildPlan() = default;
  BuildPlan(BuildPlan&&) = default;  // moving keeps the pointers' targets (the vectors' buffers)
  BuildPlan(const BuildPlan&) = delete;
  BuildPlan& operator=(const BuildPlan&) = delete;
};

// Expands the set, selects the shard, checks the options and reads the records. Writes nothing.
// Throws StimuliError for bad options (no --out, --out not a folder, a bad --min-difference).
BuildPlan planBuild(const StimulusSet& set, const Inputs& inputs, const BuildOptions& options);

// The dry run: what the plan builds ("clip ID -> PATH", "composite ID -> PATH"), the up-to-date
// counts, the differences to measure and the estimated seconds, from the speech durations (flite
// without audio, per utterance needed) and kEstimatedSecondsPerMegapixelFrame.
BuildResult estimateBuild(const BuildPlan& plan, const StimulusSet& set, const Inputs& inputs);

// Output frames of a composite whose members have `member_frames` frames, at `fps`.
std::size_t compositeFrames(const CompositeJob& c, const std::vector<int>& member_frames, int fps);

// Output pixels of a composite relative to one cell.
int compositeCells(const CompositeJob& c);

// The element of `v` (sorted by id) with `id`; nullptr when absent.
template <typename T>
const T* findById(const std::vector<T>& v, const std::string& id) {
  const auto it = std::lower_bound(v.begin(), v.end(), id,
                                   [](const T& a, const std::string& k) { return a.id < k; });
  return it != v.end() && it->id == id ? &*it : nullptr;
}

}  // namespace gesturelab::stimuli
