#include "cli/data_lookup.h"

#include <filesystem>
#include <system_error>
#include <utility>
#include <vector>

#include "synth/error.h"

namespace gesturelab::cli {

namespace fs = std::filesystem;

namespace {

std::string joinMissing(const std::vector<std::string>& missing) {
  std::string out;
  for (const std::string& m : missing) out += (out.empty() ? "" : ", ") + m;
  return out;
}

// The named directory must be complete; no other place is tried.
FoundData requireComplete(const std::string& root, DataSource source) {
  if (root.empty()) {
    throw synth::SynthError("empty data directory name (from " + std::string(describe(source)) +
                            ")");
  }
  synth::DataDir dir(root);
  const std::vector<std::string> missing = dir.missing();
  if (!missing.empty()) {
    throw synth::SynthError(synth::SourceLocation{root, 0, 0},
                            "not a GestureLab data directory (from " +
                                std::string(describe(source)) + "): missing " +
                                joinMissing(missing));
  }
  return FoundData{std::move(dir), source};
}

}  // namespace

std::string_view describe(DataSource source) {
  switch (source) {
    case DataSource::kOption:
      return "--data";
    case DataSource::kEnvironment:
      return "GESTURELAB_DATA";
    case DataSource::kExecutable:
      return "the executable's location";
  }
  return "?";
}

FoundData findDataDir(const DataLookup& lookup) {
  if (lookup.option) return requireComplete(*lookup.option, DataSource::kOption);
  if (lookup.environment && !lookup.environment->empty())
    return requireComplete(*lookup.environment, DataSource::kEnvironment);
  std::vector<std::string> looked;
  if (!lookup.executable.empty()) {
    const fs::path exe_dir = fs::path(lookup.executable).parent_path();
    for (const fs::path& candidate :
         {exe_dir.parent_path() / "share/gesturelab", exe_dir / "share/gesturelab"}) {
      synth::DataDir dir(candidate.lexically_normal().string());
      if (dir.missing().empty()) return FoundData{std::move(dir), DataSource::kExecutable};
      looked.push_back(dir.root());
    }
  }
  std::string places;
  for (const std::string& p : looked) places += (places.empty() ? "" : ", ") + p;
  throw synth::SynthError(
      "no GestureLab data directory found (" +
      (places.empty() ? std::string("the executable's path is unknown") : "looked in " + places) +
      "); give --data DIR or set GESTURELAB_DATA");
}

std::string currentExecutable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.string();
}

}  // namespace gesturelab::cli
