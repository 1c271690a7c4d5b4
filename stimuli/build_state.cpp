// The builder's state file (stimuli/build_state.h).
#include "stimuli/build_state.h"

#include <sys/stat.h>

#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "base/file_io.h"

namespace gesturelab::stimuli {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

Json differenceToJson(const Difference& d) {
  Json j;
  j["width"] = d.width;
  j["height"] = d.height;
  j["rest_threshold_m"] = d.rest_threshold_m;
  j["frames_compared"] = d.frames_compared;
  j["frames_total"] = d.frames_total;
  for (const auto& [k, v] : {std::pair{"mean_px", d.mean_px},
                             {"wrist_px", d.wrist_px},
                             {"p95_px", d.p95_px},
                             {"max_px", d.max_px},
                             {"right_hand_px", d.right_hand_px},
                             {"left_hand_px", d.left_hand_px},
                             {"closure_diff", d.closure_diff}})
    j[k] = v;
  Json f = Json::array();
  for (const auto& [name, v] : d.feature_deltas) f.push_back({name, v});
  j["feature_deltas"] = f;
  return j;
}

Difference differenceFromJson(const Json& j) {
  Difference d;
  d.width = j.at("width").get<int>();
  d.height = j.at("height").get<int>();
  d.rest_threshold_m = j.at("rest_threshold_m").get<double>();
  d.frames_compared = j.at("frames_compared").get<int>();
  d.frames_total = j.at("frames_total").get<int>();
  d.mean_px = j.at("mean_px").get<double>();
  d.wrist_px = j.at("wrist_px").get<double>();
  d.p95_px = j.at("p95_px").get<double>();
  d.max_px = j.at("max_px").get<double>();
  d.right_hand_px = j.at("right_hand_px").get<double>();
  d.left_hand_px = j.at("left_hand_px").get<double>();
  d.closure_diff = j.at("closure_diff").get<double>();
  for (const Json& e : j.at("feature_deltas"))
    d.feature_deltas.emplace_back(e.at(0).get<std::string>(), e.at(1).get<double>());
  return d;
}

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
