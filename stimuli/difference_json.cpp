// The JSON form of a screen difference (stimuli/difference_json.h).
#include "stimuli/difference_json.h"

#include <string>
#include <utility>

namespace gesturelab::stimuli {

using Json = nlohmann::ordered_json;

Json differenceToJson(const Difference& d) {
  Json j;
  j["width"] = d.width;
  j["height"] = d.height;
  j["rest_threshold_m"] = d.rest_threshold_m;
  j["frames_compared"] = d.frames_compared;
  j["frames_total"] = d.frames_total;
  j["mean_px"] = d.mean_px;
  j["wrist_px"] = d.wrist_px;
  j["p95_px"] = d.p95_px;
  j["max_px"] = d.max_px;
  j["right_hand_px"] = d.right_hand_px;
  j["left_hand_px"] = d.left_hand_px;
  j["closure_diff"] = d.closure_diff;
  Json f = Json::object();
  for (const auto& [name, delta] : d.feature_deltas) f[name] = delta;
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
  const Json& f = j.at("feature_deltas");
  if (f.is_array()) {  // the earlier state files' form
    for (const Json& e : f)
      d.feature_deltas.emplace_back(e.at(0).get<std::string>(), e.at(1).get<double>());
  } else {
    for (const auto& [name, delta] : f.items())
      d.feature_deltas.emplace_back(name, delta.get<double>());
  }
  return d;
}

}  // namespace gesturelab::stimuli
