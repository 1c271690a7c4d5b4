#include "stimuli/manifest.h"

#include <nlohmann/json.hpp>

#include "base/file_io.h"
#include "stimuli/difference_json.h"
#include "stimuli/error.h"
#include "synth/error.h"

namespace gesturelab::stimuli {

namespace {

using Json = nlohmann::ordered_json;

Json optional(const std::optional<std::string>& s) { return s ? Json(*s) : Json(nullptr); }

// Field access with errors naming the manifest and the field.
class Fields {
 public:
  Fields(const Json& j, std::string file, std::string where)
      : j_(j), file_(std::move(file)), where_(std::move(where)) {
    if (!j_.is_object()) fail("is not an object");
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw StimuliError(file_, where_ + " " + message);
  }
  const Json& at(const char* key) const {
    if (!j_.contains(key)) fail("has no field '" + std::string(key) + "'");
    return j_.at(key);
  }
  std::string str(const char* key) const {
    const Json& v = at(key);
    if (!v.is_string()) fail("field '" + std::string(key) + "' is not a string");
    return v.get<std::string>();
  }
  std::string strOr(const char* key, const std::string& fallback) const {
    return j_.contains(key) ? str(key) : fallback;
  }
  std::optional<std::string> optStr(const char* key) const {
    if (!j_.contains(key) || j_.at(key).is_null()) return std::nullopt;
    return str(key);
  }
  double num(const char* key) const {
    const Json& v = at(key);
    if (!v.is_number()) fail("field '" + std::string(key) + "' is not a number");
    return v.get<double>();
  }
  double numOr(const char* key, double fallback) const {
    return j_.contains(key) ? num(key) : fallback;
  }
  int integer(const char* key) const { return static_cast<int>(num(key)); }
  std::vector<std::string> strings(const char* key) const {
    const Json& v = at(key);
    if (!v.is_array()) fail("field '" + std::string(key) + "' is not an array");
    std::vector<std::string> out;
    for (const Json& e : v) {
      if (!e.is_string())
        fail("field '" + std::string(key) + "' has an entry that is not a string");
      out.push_back(e.get<std::string>());
    }
    return out;
  }
  template <std::size_t N>
  std::array<std::string, N> fixed(const char* key) const {
    const std::vector<std::string> v = strings(key);
    if (v.size() != N)
      fail("field '" + std::string(key) + "' needs " + std::to_string(N) + " entries");
    std::array<std::string, N> out;
    std::copy(v.begin(), v.end(), out.begin());
    return out;
  }
  // "model": a name of synth::kModelNames; absent: kModelBeforeModels.
  synth::Model model() const {
    if (!j_.contains("model")) return kModelBeforeModels;
    const std::string name = str("model");
    try {
      return synth::parseModel(name, "field 'model'");
    } catch (const synth::SynthError& e) {
      fail(e.message());
    }
  }
  const Json& json() const { return j_; }
  const std::string& file() const { return file_; }

 private:
  const Json& j_;
  std::string file_, where_;
};

const Json& arrayField(const Json& root, const char* key, const std::string& file) {
  if (!root.contains(key)) {
    static const Json kEmpty = Json::array();
    return kEmpty;
  }
  if (!root.at(key).is_array())
    throw StimuliError(file, std::string("'") + key + "' is not an array");
  return root.at(key);
}

}  // namespace

std::string manifestJson(const Manifest& m) {
  Json root;
  root["version"] = m.version;
  root["set"] = m.set;
  root["program"] = m.program;
  root["set_hash"] = m.set_hash;
  if (m.shard) root["shard"] = *m.shard;
  root["min_difference_px"] = m.min_difference_px;
  root["video"] = {{"width", m.video.width},
                   {"height", m.video.height},
                   {"fps", m.video.fps},
                   {"crf", m.video.crf},
                   {"x264_preset", m.video.x264_preset}};
  Json clips = Json::array();
  for (const ManifestClip& c : m.clips) {
    Json j;
    j["id"] = c.id;
    j["path"] = c.path;
    j["sha256"] = c.sha256;
    j["duration"] = c.duration;
    j["frames"] = c.frames;
    j["utterance"] = c.utterance;
    j["model"] = std::string(synth::toString(c.model));
    Json e;
    for (std::string_view n : synth::Expressivity::kNames) e[std::string(n)] = c.expressivity[n];
    j["expressivity"] = e;
    j["role"] = c.role;
    j["dimension"] = optional(c.dimension);
    j["direction"] = optional(c.direction);
    j["intent"] = optional(c.intent);
    j["input_hash"] = c.input_hash;
    j["still"] = c.still;
    j["still_sha256"] = c.still_sha256;
    clips.push_back(j);
  }
  root["clips"] = clips;
  Json composites = Json::array();
  for (const ManifestComposite& c : m.composites) {
    Json j;
    j["id"] = c.id;
    j["path"] = c.path;
    j["sha256"] = c.sha256;
    j["duration"] = c.duration;
    j["frames"] = c.frames;
    j["kind"] = c.kind;
    j["layout"] = c.layout;
    j["model"] = std::string(synth::toString(c.model));
    j["members"] = c.members;
    j["input_hash"] = c.input_hash;
    composites.push_back(j);
  }
  root["composites"] = composites;
  Json pairs = Json::array();
  for (const ManifestPair& p : m.pairs) {
    Json j;
    j["id"] = p.id;
    j["utterance"] = p.utterance;
    j["dimension"] = p.dimension;
    j["direction"] = p.direction;
    j["model"] = std::string(synth::toString(p.model));
    j["value"] = p.value;
    j["order"] = p.order;
    j["members"] = p.members;
    j["composite"] = optional(p.composite);
    j["member_hashes"] = p.member_hashes;
    j["difference"] = differenceToJson(p.difference);
    j["perceptible"] = p.perceptible;
    pairs.push_back(j);
  }
  root["pairs"] = pairs;
  Json rankings = Json::array();
  for (const ManifestRanking& r : m.rankings) {
    Json j;
    j["id"] = r.id;
    j["utterance"] = r.utterance;
    j["intent"] = r.intent;
    j["model"] = std::string(synth::toString(r.model));
    j["order"] = r.order;
    j["members"] = r.members;
    j["conditions"] = r.conditions;
    j["composite"] = optional(r.composite);
    rankings.push_back(j);
  }
  root["rankings"] = rankings;
  return root.dump(2) + "\n";
}

Manifest parseManifest(const std::string& text, const std::string& file) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw StimuliError(file, std::string("malformed JSON: ") + e.what());
  }
  const Fields top(root, file, "the manifest");
  Manifest m;
  m.version = top.integer("version");
  if (m.version != kManifestVersion) {
    throw StimuliError(file, "manifest version " + std::to_string(m.version) +
                                 " is not supported (expected " + std::to_string(kManifestVersion) +
                                 ")");
  }
  m.set = top.strOr("set", "");
  m.program = top.strOr("program", "");
  m.set_hash = top.strOr("set_hash", "");
  m.shard = top.optStr("shard");
  m.min_difference_px = top.numOr("min_difference_px", 0);
  if (root.contains("video")) {
    const Fields v(root.at("video"), file, "the manifest's video");
    m.video.width = v.integer("width");
    m.video.height = v.integer("height");
    m.video.fps = v.integer("fps");
    m.video.crf = v.integer("crf");
    m.video.x264_preset = v.str("x264_preset");
  }
  for (const Json& j : arrayField(root, "clips", file)) {
    const Fields f(j, file, "clip " + (j.is_object() && j.contains("id") ? j["id"].dump() : "?"));
    ManifestClip c;
    c.id = f.str("id");
    c.path = f.str("path");
    c.sha256 = f.str("sha256");
    c.duration = f.num("duration");
    c.frames = static_cast<int>(f.numOr("frames", 0));
    c.utterance = f.str("utterance");
    c.model = f.model();
    const Fields e(f.at("expressivity"), file, "clip \"" + c.id + "\" expressivity");
    for (std::string_view n : synth::Expressivity::kNames) {
      c.expressivity[n] = e.num(std::string(n).c_str());
    }
    c.role = f.str("role");
    c.dimension = f.optStr("dimension");
    c.direction = f.optStr("direction");
    c.intent = f.optStr("intent");
    c.input_hash = f.strOr("input_hash", "");
    c.still = f.strOr("still", "");
    c.still_sha256 = f.strOr("still_sha256", "");
    m.clips.push_back(c);
  }
  for (const Json& j : arrayField(root, "composites", file)) {
    const Fields f(j, file,
                   "composite " + (j.is_object() && j.contains("id") ? j["id"].dump() : "?"));
    ManifestComposite c;
    c.id = f.str("id");
    c.path = f.str("path");
    c.sha256 = f.str("sha256");
    c.duration = f.num("duration");
    c.frames = static_cast<int>(f.numOr("frames", 0));
    c.kind = f.str("kind");
    c.layout = f.str("layout");
    c.model = f.model();
    c.members = f.strings("members");
    c.input_hash = f.strOr("input_hash", "");
    m.composites.push_back(c);
  }
  for (const Json& j : arrayField(root, "pairs", file)) {
    const Fields f(j, file, "pair " + (j.is_object() && j.contains("id") ? j["id"].dump() : "?"));
    ManifestPair p;
    p.id = f.str("id");
    p.utterance = f.str("utterance");
    p.dimension = f.str("dimension");
    p.direction = f.str("direction");
    p.model = f.model();
    p.value = f.num("value");
    p.order = f.str("order");
    p.members = f.fixed<2>("members");
    p.composite = f.optStr("composite");
    p.member_hashes = f.fixed<2>("member_hashes");
    const Fields d(f.at("difference"), file, "pair \"" + p.id + "\" difference");
    p.difference.width = d.integer("width");
    p.difference.height = d.integer("height");
    p.difference.rest_threshold_m = d.num("rest_threshold_m");
    p.difference.frames_compared = d.integer("frames_compared");
    p.difference.frames_total = d.integer("frames_total");
    p.difference.mean_px = d.num("mean_px");
    p.difference.wrist_px = d.num("wrist_px");
    p.difference.p95_px = d.num("p95_px");
    p.difference.max_px = d.num("max_px");
    p.difference.right_hand_px = d.num("right_hand_px");
    p.difference.left_hand_px = d.num("left_hand_px");
    p.difference.closure_diff = d.num("closure_diff");
    const Json& fd = d.at("feature_deltas");
    if (!fd.is_object()) d.fail("field 'feature_deltas' is not an object");
    for (const auto& [name, v] : fd.items()) {
      if (!v.is_number()) d.fail("feature delta '" + name + "' is not a number");
      p.difference.feature_deltas.emplace_back(name, v.get<double>());
    }
    const Json& perceptible = f.at("perceptible");
    if (!perceptible.is_boolean()) f.fail("field 'perceptible' is not true or false");
    p.perceptible = perceptible.get<bool>();
    m.pairs.push_back(p);
  }
  for (const Json& j : arrayField(root, "rankings", file)) {
    const Fields f(j, file,
                   "ranking " + (j.is_object() && j.contains("id") ? j["id"].dump() : "?"));
    ManifestRanking r;
    r.id = f.str("id");
    r.utterance = f.str("utterance");
    r.intent = f.str("intent");
    r.model = f.model();
    r.order = f.integer("order");
    r.members = f.fixed<4>("members");
    r.conditions = f.fixed<4>("conditions");
    r.composite = f.optStr("composite");
    m.rankings.push_back(r);
  }
  return m;
}

Manifest readManifest(const std::string& path) {
  std::string text;
  try {
    text = base::readFile(path);
  } catch (const base::FileError& e) {
    throw StimuliError(path, e.message());
  }
  return parseManifest(text, path);
}

}  // namespace gesturelab::stimuli
