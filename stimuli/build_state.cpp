// The builder's state file (stimuli/build_state.h).
#include "stimuli/build_state.h"

#include <sys/stat.h>

#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "base/file_io.h"
#include "stimuli/difference_json.h"

namespace gesturelab::stimuli {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

}  // namespace

std::string differenceKey(const std::string& a, const std::string& b) { return a + " " + b; }

std::string stateJson(const State& s) {
  Json root;
  root["version"] = 1;
  Json files = Json::object();
  for (const auto& [path, r] : s.files) {
    files[path] = {
        {"input_hash", r.input_hash}, {"sha256", r.sha256}, {"size", r.size},
        {"mtime_ns", r.mtime_ns},     {"frames", r.frames}, {"still_sha256", r.still_sha256}};
  }
  root["files"] = files;
  Json diffs = Json::object();
  for (const auto& [key, d] : s.differences) diffs[key] = differenceToJson(d);
  root["differences"] = diffs;
  return root.dump(1) + "\n";
}

State readState(const std::string& path) {
  State s;
  std::error_code ec;
  if (!fs::exists(path, ec)) return s;
  try {
    const Json root = Json::parse(base::readFile(path));
    for (const auto& [p, r] : root.at("files").items()) {
      FileRecord f;
      f.input_hash = r.at("input_hash").get<std::string>();
      f.sha256 = r.at("sha256").get<std::string>();
      f.size = r.at("size").get<std::int64_t>();
      f.mtime_ns = r.at("mtime_ns").get<std::int64_t>();
      f.frames = r.at("frames").get<int>();
      f.still_sha256 = r.at("still_sha256").get<std::string>();
      s.files[p] = f;
    }
    for (const auto& [k, d] : root.at("differences").items())
      s.differences[k] = differenceFromJson(d);
  } catch (const std::exception&) {
    return State{};
  }
  return s;
}

FileStat statFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return {};
  return {true, static_cast<std::int64_t>(st.st_size),
          static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec};
}

std::string pathIn(const std::string& dir, const std::string& rel) {
  return (fs::path(dir) / rel).string();
}

}  // namespace gesturelab::stimuli
