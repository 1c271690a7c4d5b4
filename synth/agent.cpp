// Agent profile reader. Format (stimuli/data/agents/default.xml writes every field out):
//   <agent name="default" model="gesturelab">     model: paper2005 | gesturelab (synth/model.h)
//     <body shoulder_height=".." .../>            metres (BodyDimensions)
//     <expressivity oac=".." spc=".." .../>        the agent's own expressivity (§3)
//     <spatial horiz=".." vert=".." front=".." default_swivel=".."/>   §5.3 Spatial Extent
//     <timing fitts_a=".." fitts_b0=".." tmp_gain=".." stroke_speedup=".."/>  §5.3 Temporal Extent
//     <fluidity retract_threshold_base=".." retract_threshold_gain=".."/>   §5.3 Fluidity
//     <repetition h0=".."/>                        §5.3 Repetition
//     <hold post_stroke_hold=".."/>
//     <noise amplitude=".." frequency=".."/>
//   </agent>
// Every element and attribute is optional (defaults in agent.h); anything else is an error.
#include "synth/agent.h"

#include <functional>
#include <numbers>
#include <set>
#include <vector>

#include "synth/xml_reader.h"

namespace gesturelab::synth {

namespace {

enum class Constraint {
  kFinite,        // any finite number (an offset)
  kPositive,      // > 0 (lengths, fitts_b0)
  kNonNegative,   // >= 0 (factors, durations)
  kUnitOpen0,     // (0, 1]
  kUnitOpen1,     // [0, 1)
  kSwivel,        // [0, pi/2] radians, the clamp range of the §5.3 swivel formula
  kExpressivity,  // the dimension's range, checked by Expressivity::validate
};

struct Field {
  const char* name;
  std::function<double&(AgentProfile&)> ref;
  Constraint constraint;
};

struct Group {
  const char* element;
  std::vector<Field> fields;
};

const std::vector<Group>& groups() {
  static const std::vector<Group> kGroups = [] {
    using C = Constraint;
    std::vector<Group> g;
    g.push_back(
        {"body",
         {{"shoulder_height", [](AgentProfile& a) -> double& { return a.body.shoulder_height; },
           C::kPositive},
          {"shoulder_half_width",
           [](AgentProfile& a) -> double& { return a.body.shoulder_half_width; }, C::kPositive},
          {"solar_plexus_height",
           [](AgentProfile& a) -> double& { return a.body.solar_plexus_height; }, C::kPositive},
          {"solar_plexus_front",
           [](AgentProfile& a) -> double& { return a.body.solar_plexus_front; }, C::kFinite},
          {"upper_arm", [](AgentProfile& a) -> double& { return a.body.upper_arm; }, C::kPositive},
          {"forearm", [](AgentProfile& a) -> double& { return a.body.forearm; }, C::kPositive},
          {"hand", [](AgentProfile& a) -> double& { return a.body.hand; }, C::kPositive},
          {"hip_height", [](AgentProfile& a) -> double& { return a.body.hip_height; },
           C::kPositive},
          {"neck_height", [](AgentProfile& a) -> double& { return a.body.neck_height; },
           C::kPositive},
          {"head_height", [](AgentProfile& a) -> double& { return a.body.head_height; },
           C::kPositive}}});
    Group expressivity{"expressivity", {}};
    for (auto name : Expressivity::kNames) {
      expressivity.fields.push_back(
          {name.data(), [name](AgentProfile& a) -> double& { return a.defaults[name]; },
           C::kExpressivity});
    }
    g.push_back(std::move(expressivity));
    g.push_back(
        {"spatial",
         {{"horiz", [](AgentProfile& a) -> double& { return a.spc_horiz; }, C::kNonNegative},
          {"vert", [](AgentProfile& a) -> double& { return a.spc_vert; }, C::kNonNegative},
          {"front", [](AgentProfile& a) -> double& { return a.spc_front; }, C::kNonNegative},
          {"default_swivel", [](AgentProfile& a) -> double& { return a.default_swivel; },
           C::kSwivel}}});
    g.push_back(
        {"timing",
         {{"fitts_a", [](AgentProfile& a) -> double& { return a.fitts_a; }, C::kNonNegative},
          {"fitts_b0", [](AgentProfile& a) -> double& { return a.fitts_b0; }, C::kPositive},
          // b = (1 - tmp_gain * tmp) b0 must stay > 0 for tmp in [-1, 1].
          {"tmp_gain", [](AgentProfile& a) -> double& { return a.tmp_gain; }, C::kUnitOpen1},
          {"stroke_speedup", [](AgentProfile& a) -> double& { return a.stroke_speedup; },
           C::kUnitOpen0}}});
    g.push_back(
        {"fluidity",
         {{"retract_threshold_base",
           [](AgentProfile& a) -> double& { return a.retract_threshold_base; }, C::kPositive},
          {"retract_threshold_gain",
           [](AgentProfile& a) -> double& { return a.retract_threshold_gain; }, C::kNonNegative}}});
    g.push_back(
        {"repetition",
         {{"h0", [](AgentProfile& a) -> double& { return a.repetition_h0; }, C::kNonNegative}}});
    g.push_back(
        {"hold",
         {{"post_stroke_hold", [](AgentProfile& a) -> double& { return a.post_stroke_hold; },
           C::kNonNegative}}});
    g.push_back({"noise",
                 {{"amplitude", [](AgentProfile& a) -> double& { return a.noise_amplitude; },
                   C::kNonNegative},
                  {"frequency", [](AgentProfile& a) -> double& { return a.noise_frequency; },
                   C::kNonNegative}}});
    return g;
  }();
  return kGroups;
}

// "" when `value` satisfies `c`, else what it must be.
std::string violation(Constraint c, double value) {
  switch (c) {
    case Constraint::kFinite:
      return "";
    case Constraint::kPositive:
      return value > 0 ? "" : "must be > 0";
    case Constraint::kNonNegative:
      return value >= 0 ? "" : "must be >= 0";
    case Constraint::kUnitOpen0:
      return value > 0 && value <= 1 ? "" : "must be in (0, 1]";
    case Constraint::kUnitOpen1:
      return value >= 0 && value < 1 ? "" : "must be in [0, 1)";
    case Constraint::kSwivel:
      return value >= 0 && value <= std::numbers::pi / 2 ? "" : "must be in [0, pi/2] radians";
    case Constraint::kExpressivity:
      return "";  // checked by Expressivity::validate
  }
  return "";
}

class AgentReader {
 public:
  AgentReader(std::string_view text, const std::string& file) : xml_(text, file) {}

  AgentProfile read() {
    const pugi::xml_node root = xml_.root("agent");
    AgentProfile profile;
    for (pugi::xml_attribute attr : root.attributes()) {
      const std::string_view attr_name = attr.name();
      if (attr_name == "name") {
        profile.name = attr.value();
      } else if (attr_name == "model") {
        try {
          profile.model = parseModel(attr.value(), "<agent> model");
        } catch (const SynthError& e) {
          throw SynthError(xml_.locOf(attr), e.message());
        }
      } else {
        throw SynthError(xml_.locOf(attr), "unknown attribute '" + std::string(attr_name) +
                                               "' on <agent>; expected name, model");
      }
    }

    std::set<std::string> seen;
    xml_.forEachElement(root, [&](pugi::xml_node el) {
      const std::string name = el.name();
      const Group* group = nullptr;
      for (const auto& g : groups()) {
        if (name == g.element) group = &g;
      }
      if (group == nullptr) {
        throw SynthError(xml_.locOf(el), "unknown element <" + name +
                                             "> in <agent>; expected one of " + elementList());
      }
      if (!seen.insert(name).second) throw SynthError(xml_.locOf(el), "duplicate <" + name + ">");
      readGroup(el, *group, profile);
    });
    return profile;
  }

 private:
  static std::string elementList() {
    std::string out;
    for (const auto& g : groups())
      out += (out.empty() ? "<" : ", <") + std::string(g.element) + ">";
    return out;
  }

  void readGroup(pugi::xml_node el, const Group& group, AgentProfile& profile) const {
    const std::string element = group.element;
    for (pugi::xml_node child : el.children()) {
      if (child.type() == pugi::node_element) {
        throw SynthError(xml_.locOf(child), "unexpected element <" + std::string(child.name()) +
                                                "> inside <" + element +
                                                ">, which takes attributes only");
      }
      if (isTextNode(child) && !isXmlWhitespace(child.value())) {
        throw SynthError(xml_.locOf(child),
                         "unexpected text inside <" + element + ">, which takes attributes only");
      }
    }
    for (pugi::xml_attribute attr : el.attributes()) {
      const std::string name = attr.name();
      const Field* field = nullptr;
      for (const auto& f : group.fields) {
        if (name == f.name) field = &f;
      }
      if (field == nullptr) {
        std::string expected;
        for (const auto& f : group.fields)
          expected += (expected.empty() ? "" : ", ") + std::string(f.name);
        throw SynthError(xml_.locOf(attr), "unknown attribute '" + name + "' on <" + element +
                                               ">; expected one of " + expected);
      }
      const std::optional<double> value = parseNumber(attr.value());
      if (!value) {
        throw SynthError(xml_.locOf(attr),
                         element + " " + name + " must be a number, got \"" + attr.value() + "\"");
      }
      if (const std::string why = violation(field->constraint, *value); !why.empty()) {
        throw SynthError(xml_.locOf(attr), element + " " + name + " = " + formatNumber(*value) +
                                               " is out of range: " + why);
      }
      field->ref(profile) = *value;
      if (field->constraint == Constraint::kExpressivity) {
        try {
          profile.defaults.validate("");
        } catch (const SynthError& e) {
          throw SynthError(xml_.locOf(attr), "agent expressivity: " + e.message());
        }
      }
    }

    if (element == "fluidity") {
      // docs/design.md, FLT: the retraction threshold base + gain * flt (seconds) must stay > 0
      // over flt in [-1, 1]; with gain >= 0 its minimum is base - gain, at flt = -1.
      const double low = profile.retract_threshold_base - profile.retract_threshold_gain;
      if (!(low > 0)) {
        throw SynthError(xml_.locOf(el),
                         "retract_threshold_base + retract_threshold_gain * flt must stay "
                         "> 0 for flt in [-1, 1], but it is " +
                             formatNumber(low) + " s at flt = -1");
      }
    }
    if (element == "body") {
      const BodyDimensions& b = profile.body;
      if (!(b.hip_height < b.solar_plexus_height && b.solar_plexus_height < b.shoulder_height &&
            b.shoulder_height < b.neck_height && b.neck_height < b.head_height)) {
        throw SynthError(xml_.locOf(el),
                         "body heights must increase: hip_height (" + formatNumber(b.hip_height) +
                             ") < solar_plexus_height (" + formatNumber(b.solar_plexus_height) +
                             ") < shoulder_height (" + formatNumber(b.shoulder_height) +
                             ") < neck_height (" + formatNumber(b.neck_height) +
                             ") < head_height (" + formatNumber(b.head_height) + ")");
      }
    }
  }

  XmlDocument xml_;
};

}  // namespace

AgentProfile parseAgentProfile(std::string_view text, const std::string& file) {
  return AgentReader(text, file).read();
}

AgentProfile loadAgentProfile(const std::string& path) {
  return parseAgentProfile(readTextFile(path, "agent profile"), path);
}

}  // namespace gesturelab::synth
