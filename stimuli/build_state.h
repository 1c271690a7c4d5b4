// The stimulus builder's state file (kStateName, docs/formats.md "Builder"): per built file its
// input hash, SHA-256, size, modification time and frames, and the measured pair differences,
// by the members' input hashes. Internal to the builder (build.cpp, build_plan.cpp).
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "stimuli/manifest.h"

namespace gesturelab::stimuli {

struct FileRecord {
  std::string input_hash, sha256;
  std::int64_t size = -1, mtime_ns = -1;
  int frames = 0;
  std::string still_sha256;  // clips: the still's
};

struct State {
  std::map<std::string, FileRecord> files;        // by path relative to the set folder
  std::map<std::string, Difference> differences;  // by differenceKey()
};

// "HASH_A HASH_B": the key of a pair's difference, from its members' input hashes.
std::string differenceKey(const std::string& a, const std::string& b);

// The state file's text (JSON, version 1).
std::string stateJson(const State& s);

// A state file that cannot be read is ignored (everything is then checked by SHA-256 or built).
State readState(const std::string& path);

struct FileStat {
  bool exists = false;
  std::int64_t size = -1, mtime_ns = -1;
};

// A regular file's size and modification time (nanoseconds); exists is false otherwise.
FileStat statFile(const std::string& path);

// `rel` inside the set folder `dir`.
std::string pathIn(const std::string& dir, const std::string& rel);

}  // namespace gesturelab::stimuli
