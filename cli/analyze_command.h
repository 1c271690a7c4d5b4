// `gesturelab analyze --db FILE --out DIR`: the analysis of a study database (analysis/), its
// recognition table on standard output and the report in DIR (docs/formats.md section 16). Also
// the demo's study step: simulated participants, analysed.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <string>

#include "analysis/stats_common.h"
#include "analysis/tables.h"
#include "synth/data_dir.h"

namespace gesturelab::cli {

struct AnalyzeCommand {
  std::string db, out;
  bool include_incomplete = false;
  int max_failed_checks = analysis::kDefaultMaxFailedChecks;
  std::size_t bootstrap = analysis::kDefaultBootstrapResamples;
  std::uint64_t seed = analysis::kDefaultBootstrapSeed;

  CLI::App* add(CLI::App& app);
  // Reads, analyses, writes the report, then prints the recognition table and where the report
  // is. Throws analysis::AnalysisError; nothing is written to `out` or DIR before every file is
  // computed.
  int run(std::ostream& out) const;
};

// How many participants `./lab demo` simulates, and with which seed.
inline constexpr int kDemoParticipants = 40;
inline constexpr std::uint64_t kDemoSeed = 1;

// The demo's study step, after the paper set is built into OUT_DIR/stimuli: simulates
// kDemoParticipants with the camera observer through an in-process `study serve` on an ephemeral
// loopback port over OUT_DIR/study.sqlite (replacing the demo's previous one), analyses it into
// OUT_DIR/report, prints the expected and the recorded recognition tables and the command that
// serves the study to a person.
void demoStudy(const std::string& out_dir, const synth::DataDir& data, std::ostream& out);

}  // namespace gesturelab::cli
