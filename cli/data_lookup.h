// Where the command line finds its data directory (synth/data_dir.h describes the layout), in
// this order, the first one given wins:
//   1. --data DIR          (a global option, accepted on every subcommand)
//   2. $GESTURELAB_DATA    (when set and not empty)
//   3. next to the executable: EXE_DIR/../share/gesturelab (an install, PREFIX/bin/gesturelab),
//      then EXE_DIR/share/gesturelab (the build tree, BUILD/gesturelab)
// A directory named by 1 or 2 must be complete; nothing else is tried when it is not. The error
// names the directory, where it came from and what it lacks. When 3 finds nothing, the error lists
// the places looked.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "synth/data_dir.h"

namespace gesturelab::cli {

enum class DataSource { kOption, kEnvironment, kExecutable };

// "--data", "GESTURELAB_DATA", "the executable's location" (what --version prints).
std::string_view describe(DataSource source);

struct DataLookup {
  std::optional<std::string> option;       // --data, when given
  std::optional<std::string> environment;  // $GESTURELAB_DATA, when set (empty counts as unset)
  std::string executable;                  // the running executable's path (/proc/self/exe)
};

struct FoundData {
  synth::DataDir dir;
  DataSource source;
};

// The data directory as the order above resolves it. Throws synth::SynthError (located at the
// directory) when the chosen directory is incomplete or nothing was found. Reads nothing but the
// file system: the caller gathers the option, the environment and the executable's path.
FoundData findDataDir(const DataLookup& lookup);

// The running executable's path from /proc/self/exe; empty when it cannot be read.
std::string currentExecutable();

}  // namespace gesturelab::cli
