// `gesturelab compare`: the screen-space visibility of a manipulation (synth/compare.h) between
// two animation files, between two expressivity settings of one utterance, or for every dimension
// at both ends against neutral (--sweep, the study's visibility table). docs/formats.md
// "Comparison output" gives the output; docs/design.md "Visibility" the rules.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "cli/expressivity_options.h"
#include "synth/compare.h"
#include "synth/data_dir.h"
#include "synth/signature.h"
#include "synth/synthesize.h"

namespace gesturelab::cli {

// SETTING: a comma-separated list of KEY=VALUE, KEY one of the dimensions (oac, spc, tmp, flt,
// pwr, rep) or `preset` (NAME or NAME:STRENGTH); the empty string or "neutral" for the agent's
// defaults. The preset applies first, then the explicit values, over the agent's defaults
// (ExpressivityOptions::resolve). `what` names the option in errors ("--a"). Throws
// synth::SynthError naming the option, the setting and the key for an unknown or repeated key, a
// value that is not a number or is outside the dimension's range, or an item without '='.
ExpressivityOptions parseSetting(const std::string& setting, const std::string& what);

// The dimension values --sweep compares against neutral: oac 0.2 and 1, the others -1 and +1.
std::vector<double> sweepValues(std::string_view dimension);

// One comparison of the output: what A and B are (file names, or utterance and setting) and the
// difference.
struct ComparisonRow {
  std::string utterance;  // --sweep: the utterance's file name without extension
  std::string dimension;  // --sweep: the dimension varied in B
  double value = 0;       // --sweep: its value in B
  std::string a, b;       // otherwise: what A and B are
  synth::ScreenDifference diff;
};

// Writes rows as docs/formats.md "Comparison output" describes them: `sweep` selects the sweep
// table (utterance, dimension, value, the dimension's own feature deltas) over the one-comparison
// report; `csv` CSV over the aligned text.
void printComparisons(std::ostream& out, const std::vector<ComparisonRow>& rows, bool sweep,
                      bool csv);

// One utterance's signature matrix (synth/signature.h): the neutral cues, one row per dimension
// end, and the ownership check of its model.
struct SignatureTable {
  std::string utterance;  // file name without extension
  std::string model;      // synth::toString of the model
  synth::CueValues neutral{};
  std::vector<synth::SignatureRow> rows;
  synth::Ownership ownership;
};
// As docs/formats.md "Signature matrix" describes: aligned text, or CSV.
void printSignatures(std::ostream& out, const std::vector<SignatureTable>& tables, bool csv);

// The camera observer's view (study/observer.h) of one utterance's sweep: the screen cues of
// neutral and of each dimension end, at the --size the observer's tracks are projected to.
struct ObserverTable {
  std::string utterance;  // file name without extension
  std::string model;      // synth::toString of the model
  std::array<double, 6> neutral{};
  struct Row {
    int dimension = 0;  // index into study::kDimensions
    double value = 0;
    bool increase = false;  // value is above the agent's own (neutral) value
    std::array<double, 6> cues{};
  };
  std::vector<Row> rows;
};
// Aligned text: per utterance, each end's cue change in jnds of the default camera observer
// (|z| without noise; the own dimension's column starred); then, over every table, the
// observer's expected confusion of the single-parameter pairs (both orders, against neutral),
// as `study simulate --stimuli` computes it for a built set. CSV: one row per end and cue.
void printObserver(std::ostream& out, const std::vector<ObserverTable>& tables, bool csv);

struct CompareCommand {
  std::vector<std::string> inputs;  // two ANIMATION.json, or UTTERANCE.apml (several for --sweep)
  std::string a, b;                 // SETTINGs of A and B (apml input)
  bool sweep = false, csv = false;
  bool signatures = false;  // --signatures: the cue signature matrix per utterance
  bool observer = false;    // --observer: the camera observer's view of every sweep pair
  std::string size = std::to_string(synth::CompareOptions{}.width) + "x" +
                     std::to_string(synth::CompareOptions{}.height);
  double rest_threshold = synth::CompareOptions{}.rest_threshold;
  std::string lexicon, agent_file;
  std::string model;  // --model; empty: the agent profile's
  int fps = synth::SynthesisOptions{}.fps;
  std::uint64_t seed = synth::SynthesisOptions{}.seed;

  CLI::App* add(CLI::App& app);
  // Runs the command, printing to `out` only once every comparison is done; `data` finds the data
  // directory (called only for utterance input). Throws synth::SynthError for bad input.
  int run(const std::function<synth::DataDir()>& data, std::ostream& out) const;

 private:
  CLI::Option* a_opt_ = nullptr;
  CLI::Option* b_opt_ = nullptr;
};

}  // namespace gesturelab::cli
