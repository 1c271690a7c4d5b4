// `gesturelab stimuli build|merge|check`: stimulus sets (stimuli/build.h; docs/formats.md
// "Stimulus set definition" and "Stimulus builder").
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "synth/data_dir.h"

namespace gesturelab::cli {

struct StimuliCommand {
  std::string set_file;  // SET.xml, or the name of a built-in set (data directory's sets/)
  std::string out;
  unsigned jobs = 0;
  std::string shard;
  bool dry_run = false, strict = false, quiet = false;
  double min_difference = 5.0;
  std::string gl = "auto";
  std::vector<std::string> merge_dirs;
  std::string check_dir;

  // Adds `stimuli` with its three subcommands to `app`.
  CLI::App* add(CLI::App& app);
  // Runs the subcommand that was given; `data` finds the data directory. Throws
  // stimuli::StimuliError (and the lower layers' errors) for bad input.
  int run(const std::function<synth::DataDir()>& data, std::ostream& out) const;

 private:
  CLI::App* build_ = nullptr;
  CLI::App* merge_ = nullptr;
  CLI::App* check_ = nullptr;
};

// The set file an argument names: an existing path as it is; otherwise, for a bare name, the
// built-in set data/sets/NAME.xml (or NAME as given with ".xml").
std::string findSetFile(const std::string& argument, const synth::DataDir& data);

// `gesturelab demo`'s part: builds the built-in set paper.xml into OUT_DIR/stimuli and prints
// where the preview page is.
int stimuliDemo(const std::string& out_dir, const synth::DataDir& data);

}  // namespace gesturelab::cli
