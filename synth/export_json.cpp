// The animation JSON (docs/formats.md, "Animation JSON"); the field names there are the contract.
#include <nlohmann/json.hpp>

#include "synth/error.h"
#include "synth/export.h"

namespace gesturelab::synth {
namespace {

using nlohmann::json;

json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

const char* handsName(Handedness h) {
  switch (h) {
    case Handedness::Right:
      return "right";
    case Handedness::Left:
      return "left";
    case Handedness::Both:
      return "both";
  }
  return "right";
}

}  // namespace

json animationToJson(const Animation& anim) {
  json j;
  j["fps"] = anim.fps;
  j["duration"] = anim.duration;
  j["utterance"] = anim.utterance;
  json ex = json::object();
  for (std::string_view name : Expressivity::kNames)
    ex[std::string(name)] = anim.expressivity[name];
  j["expressivity"] = ex;
  j["model"] = std::string(toString(anim.model));
  j["solar_plexus"] = vec(anim.solar_plexus);

  json words = json::array();
  for (size_t i = 0; i < anim.speech.words.size(); ++i) {
    const SpokenWord& w = anim.speech.words[i];
    json jw = {{"text", w.text}, {"start", w.start}, {"end", w.end}, {"stress", w.stress_time}};
    if (i < anim.word_accents.size() && !anim.word_accents[i].empty())
      jw["accent"] = anim.word_accents[i];
    words.push_back(std::move(jw));
  }
  j["speech"] = {{"words", words}};

  json gestures = json::array();
  for (const AnimatedGesture& g : anim.gestures) {
    json phases = json::array();
    for (const PhaseSpan& p : g.phases)
      phases.push_back(
          {{"type", std::string(toString(p.type))}, {"start", p.start}, {"end", p.end}});
    gestures.push_back({{"id", g.id},
                        {"prototype", g.prototype},
                        {"hands", handsName(g.hands)},
                        {"tag_intensity", g.tag_intensity},
                        {"affiliate_word", g.affiliate_word},
                        {"phases", phases},
                        {"stroke_ends", g.stroke_ends},
                        {"retracts", g.retracts},
                        {"retract_hands", {g.retract_hand[0], g.retract_hand[1]}},
                        {"retract_fractions", {g.retract_fraction[0], g.retract_fraction[1]}}});
  }
  j["gestures"] = gestures;

  json skel = json::array();
  for (const Joint& jt : anim.skeleton.joints)
    skel.push_back({{"name", jt.name},
                    {"parent", jt.parent},
                    {"offset", vec(jt.offset)},
                    {"end_site", vec(jt.end_site)},
                    {"bap", jt.bap}});
  j["skeleton"] = skel;

  json frames = json::array();
  for (const AnimationFrame& f : anim.frames) {
    json joints = json::object();
    for (size_t k = 0; k < f.euler.size() && k < anim.skeleton.joints.size(); ++k)
      joints[anim.skeleton.joints[k].name] = vec(f.euler[k]);
    frames.push_back({{"t", f.t},
                      {"root", vec(f.root)},
                      {"joints", joints},
                      {"wrist_r", vec(f.wrist[0])},
                      {"wrist_l", vec(f.wrist[1])},
                      {"elbow_r", vec(f.elbow[0])},
                      {"elbow_l", vec(f.elbow[1])},
                      {"shoulder_r", vec(f.shoulder[0])},
                      {"shoulder_l", vec(f.shoulder[1])},
                      {"hand_closure_r", f.hand_closure[0]},
                      {"hand_closure_l", f.hand_closure[1]},
                      {"finger_curl_r", f.curl[0]},
                      {"finger_curl_l", f.curl[1]},
                      {"blink", f.blink}});
  }
  j["frames"] = frames;
  return j;
}

// --- reading ---------------------------------------------------------------------------------
// Every value is read through a Field, which knows its path in the document ("frames[3].root"),
// so that a missing field or one of the wrong type is an error naming it.

namespace {

const std::string kNotOurs = "not a GestureLab animation JSON: ";

class Field {
 public:
  Field(const json& value, std::string path) : value_(&value), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  const json& value() const { return *value_; }

  bool has(const char* key) const { return object().contains(key); }
  // The member `key`: "missing required field PATH.key" when it is absent.
  Field operator[](const char* key) const {
    const json& obj = object();
    const auto it = obj.find(key);
    if (it == obj.end()) throw SynthError(kNotOurs + "missing required field " + child(key));
    return Field(*it, child(key));
  }
  // The elements of an array, each with its index in the path.
  std::vector<Field> elements() const {
    if (!value_->is_array()) fail("an array");
    std::vector<Field> out;
    out.reserve(value_->size());
    for (std::size_t i = 0; i < value_->size(); ++i)
      out.emplace_back((*value_)[i], path_ + "[" + std::to_string(i) + "]");
    return out;
  }

  double number() const {
    if (!value_->is_number()) fail("a number");
    return value_->get<double>();
  }
  int integer() const {
    if (!value_->is_number_integer()) fail("an integer");
    return value_->get<int>();
  }
  bool boolean() const {
    if (!value_->is_boolean()) fail("true or false");
    return value_->get<bool>();
  }
  std::string string() const {
    if (!value_->is_string()) fail("a string");
    return value_->get<std::string>();
  }
  glm::dvec3 vec3() const {
    if (!isNumbers(3)) fail("an [x, y, z] array of numbers");
    return {(*value_)[0].get<double>(), (*value_)[1].get<double>(), (*value_)[2].get<double>()};
  }
  FingerCurl curl() const {
    if (!isNumbers(5)) fail("an array of 5 numbers");
    FingerCurl c{};
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = (*value_)[i].get<double>();
    return c;
  }
  std::vector<double> numbers() const {
    std::vector<double> out;
    for (const Field& e : elements()) out.push_back(e.number());
    return out;
  }

  [[noreturn]] void fail(const std::string& expected) const {
    throw SynthError(kNotOurs + path_ + " must be " + expected + ", got " + describe(*value_));
  }

 private:
  const json& object() const {
    if (!value_->is_object()) fail("an object");
    return *value_;
  }
  std::string child(const char* key) const {
    return path_.empty() ? std::string(key) : path_ + "." + key;
  }
  bool isNumbers(std::size_t n) const {
    if (!value_->is_array() || value_->size() != n) return false;
    for (const json& e : *value_)
      if (!e.is_number()) return false;
    return true;
  }
  static std::string describe(const json& v) {
    const std::string text = v.dump();
    return text.size() <= 40 ? text : std::string(v.type_name());
  }

  const json* value_;
  std::string path_;
};

Handedness handsFromName(const Field& f) {
  const std::string s = f.string();
  if (s == "right") return Handedness::Right;
  if (s == "left") return Handedness::Left;
  if (s == "both") return Handedness::Both;
  throw SynthError(f.path() + ": unknown hands '" + s + "' (expected right, left or both)");
}

FrameType frameTypeFromName(const Field& f) {
  const std::string s = f.string();
  for (FrameType t :
       {FrameType::Preparation, FrameType::PreStrokeHold, FrameType::StrokeStart, FrameType::Stroke,
        FrameType::StrokeEnd, FrameType::PostStrokeHold, FrameType::Retraction, FrameType::Rest})
    if (toString(t) == s) return t;
  throw SynthError(f.path() + ": unknown phase type '" + s + "'");
}

}  // namespace

Animation animationFromJson(const json& j, const std::string& file) {
  try {
    const Field doc(j, "");
    Animation a;
    a.fps = doc["fps"].integer();
    a.duration = doc["duration"].number();
    a.utterance = doc.has("utterance") ? doc["utterance"].string() : "";
    const Field ex = doc["expressivity"];
    for (std::string_view name : Expressivity::kNames)
      a.expressivity[name] = ex[std::string(name).c_str()].number();
    // Files written before there were two models have no "model": they were made with the
    // refined one (docs/formats.md "Animation JSON").
    a.model = parseModel(
        doc.has("model") ? doc["model"].string() : std::string(toString(Model::GestureLab)),
        "\"model\"");
    a.solar_plexus = doc["solar_plexus"].vec3();
    for (const Field& w : doc["speech"]["words"].elements()) {
      SpokenWord sw;
      sw.text = w["text"].string();
      sw.start = w["start"].number();
      sw.end = w["end"].number();
      sw.stress_time = w.has("stress") ? w["stress"].number() : sw.start;
      a.speech.words.push_back(sw);
      a.word_accents.push_back(w.has("accent") ? w["accent"].string() : "");
    }
    for (const Field& g : doc["gestures"].elements()) {
      AnimatedGesture ag;
      ag.id = g["id"].string();
      ag.prototype = g.has("prototype") ? g["prototype"].string() : "";
      ag.hands = handsFromName(g["hands"]);
      ag.tag_intensity = g.has("tag_intensity") ? g["tag_intensity"].number() : 0.5;
      ag.affiliate_word = g.has("affiliate_word") ? g["affiliate_word"].integer() : -1;
      for (const Field& p : g["phases"].elements())
        ag.phases.push_back({frameTypeFromName(p["type"]), p["start"].number(), p["end"].number()});
      ag.stroke_ends = g["stroke_ends"].numbers();
      ag.retracts = g["retracts"].boolean();
      if (g.has("retract_hands")) {
        const Field hands = g["retract_hands"];
        const std::vector<Field> both = hands.elements();
        if (both.size() != 2) hands.fail("[right, left], two booleans");
        for (int s = 0; s < 2; ++s)
          ag.retract_hand[s] = both[static_cast<std::size_t>(s)].boolean();
      } else {
        for (int s = 0; s < 2; ++s)
          ag.retract_hand[s] = ag.retracts && (ag.hands == Handedness::Both ||
                                               (s == 0) == (ag.hands == Handedness::Right));
      }
      if (g.has("retract_fractions")) {
        const Field fractions = g["retract_fractions"];
        const std::vector<Field> both = fractions.elements();
        if (both.size() != 2) fractions.fail("[right, left], two numbers");
        for (int s = 0; s < 2; ++s)
          ag.retract_fraction[s] = both[static_cast<std::size_t>(s)].number();
      } else {
        for (int s = 0; s < 2; ++s) ag.retract_fraction[s] = ag.retract_hand[s] ? 1.0 : 0.0;
      }
      a.gestures.push_back(std::move(ag));
    }
    if (doc.has("skeleton")) {
      for (const Field& jt : doc["skeleton"].elements()) {
        Joint joint;
        joint.name = jt["name"].string();
        joint.parent = jt["parent"].integer();
        joint.offset = jt["offset"].vec3();
        joint.end_site = jt["end_site"].vec3();
        joint.bap = jt.has("bap") ? jt["bap"].string() : "";
        a.skeleton.joints.push_back(std::move(joint));
      }
    }
    for (const Field& f : doc["frames"].elements()) {
      AnimationFrame fr;
      fr.t = f["t"].number();
      fr.root = f["root"].vec3();
      fr.wrist[0] = f["wrist_r"].vec3();
      fr.wrist[1] = f["wrist_l"].vec3();
      fr.elbow[0] = f["elbow_r"].vec3();
      fr.elbow[1] = f["elbow_l"].vec3();
      fr.shoulder[0] = f["shoulder_r"].vec3();
      fr.shoulder[1] = f["shoulder_l"].vec3();
      fr.hand_closure[0] = f["hand_closure_r"].number();
      fr.hand_closure[1] = f["hand_closure_l"].number();
      fr.curl[0] = f["finger_curl_r"].curl();
      fr.curl[1] = f["finger_curl_l"].curl();
      // Eyelid closure; files written before it existed have open eyes.
      fr.blink = f.has("blink") ? f["blink"].number() : 0.0;
      if (!(fr.blink >= 0.0 && fr.blink <= 1.0))
        throw SynthError(f.path() + ".blink = " + std::to_string(fr.blink) + " is outside [0, 1]");
      // The rotations of every joint the skeleton names (a file without "joints" has none).
      if (f.has("joints")) {
        const Field joints = f["joints"];
        fr.euler.reserve(a.skeleton.joints.size());
        for (const Joint& joint : a.skeleton.joints)
          fr.euler.push_back(joints[joint.name.c_str()].vec3());
      }
      a.frames.push_back(std::move(fr));
    }
    if (a.fps <= 0) throw SynthError("fps must be positive");
    return a;
  } catch (const json::exception& e) {
    throw SynthError(SourceLocation{file, 0, 0},
                     std::string("not a GestureLab animation JSON: ") + e.what());
  } catch (const SynthError& e) {
    throw SynthError(SourceLocation{file, 0, 0}, e.message());
  }
}

void writeAnimationJson(const Animation& anim, const std::string& path) {
  writeFileAtomically(path, animationToJson(anim).dump() + "\n");
}

Animation readAnimationJson(const std::string& path) {
  const std::string text = readFile(path, "animation JSON");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // nlohmann reports a byte offset; turn it into a line number.
    const size_t upto = std::min<size_t>(e.byte, text.size());
    int line = 1;
    for (size_t i = 0; i < upto; ++i)
      if (text[i] == '\n') ++line;
    throw SynthError(SourceLocation{path, line, 0}, std::string("malformed JSON: ") + e.what());
  }
  return animationFromJson(j, path);
}

}  // namespace gesturelab::synth
