// The six expressivity dimensions (§3) and the named presets of §5.4 (docs/design.md, "Presets").
#include "synth/expressivity.h"

#include <set>

#include "synth/xml_reader.h"

namespace gesturelab::synth {

namespace {

std::string nameList() {
  std::string out;
  for (auto name : Expressivity::kNames) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

std::size_t indexOf(std::string_view name) {
  for (std::size_t i = 0; i < Expressivity::kNames.size(); ++i) {
    if (Expressivity::kNames[i] == name) return i;
  }
  throw SynthError("unknown expressivity dimension \"" + std::string(name) +
                   "\"; expected one of " + nameList());
}

}  // namespace

double& Expressivity::operator[](std::string_view name) {
  switch (indexOf(name)) {
    case 0:
      return oac;
    case 1:
      return spc;
    case 2:
      return tmp;
    case 3:
      return flt;
    case 4:
      return pwr;
    default:
      return rep;
  }
}

double Expressivity::operator[](std::string_view name) const {
  return const_cast<Expressivity&>(*this)[name];
}

std::pair<double, double> Expressivity::range(std::string_view name) {
  // §3 / docs/design.md: oac in [0,1] (0 = no nonverbal behaviour); the others in [-1,1], 0 =
  // generic.
  return indexOf(name) == 0 ? std::pair{0.0, 1.0} : std::pair{-1.0, 1.0};
}

void Expressivity::validate(const std::string& where) const {
  for (auto name : kNames) {
    const double value = (*this)[name];
    const auto [lo, hi] = range(name);
    if (value >= lo && value <= hi) continue;  // false for NaN
    const std::string message = std::string(name) + " = " + formatNumber(value) +
                                " is out of range [" + formatNumber(lo) + ", " + formatNumber(hi) +
                                "]";
    if (where.empty()) throw SynthError(message);
    throw SynthError(SourceLocation{where, 0, 0}, message);
  }
}

// ---------------------------------------------------------------------------------------------
// Presets. Format (synth/data/presets.xml):
//   <presets>
//     <preset name="abrupt" description="..."> <tmp>1</tmp> <flt>-1</flt> ... </preset>
//   </presets>
// A dimension that a preset leaves out keeps the base value when the preset is applied.

std::vector<Preset> loadPresets(const std::string& path) {
  const XmlDocument xml(readTextFile(path, "preset file"), path);
  const pugi::xml_node root = xml.root("presets");

  std::vector<Preset> presets;
  std::set<std::string> names;
  xml.forEachElement(root, [&](pugi::xml_node el) {
    if (std::string_view(el.name()) != "preset") {
      throw SynthError(xml.locOf(el),
                       "unknown element <" + std::string(el.name()) + ">; expected <preset>");
    }
    Preset preset;
    for (pugi::xml_attribute attr : el.attributes()) {
      const std::string_view attr_name = attr.name();
      if (attr_name == "name") {
        preset.name = attr.value();
      } else if (attr_name == "description") {
        preset.description = attr.value();
      } else {
        throw SynthError(xml.locOf(attr), "unknown attribute '" + std::string(attr_name) +
                                              "' on <preset>; expected name, description");
      }
    }
    if (preset.name.empty()) throw SynthError(xml.locOf(el), "<preset> needs a name attribute");
    if (preset.name.find(':') != std::string::npos) {
      throw SynthError(xml.locOf(el), "preset name \"" + preset.name + "\" must not contain ':'");
    }
    if (!names.insert(preset.name).second) {
      throw SynthError(xml.locOf(el), "duplicate preset \"" + preset.name + "\"");
    }
    xml.forEachElement(el, [&](pugi::xml_node dim) {
      const std::string dim_name = dim.name();
      std::size_t index = Expressivity::kNames.size();
      for (std::size_t i = 0; i < Expressivity::kNames.size(); ++i) {
        if (Expressivity::kNames[i] == dim_name) index = i;
      }
      if (index == Expressivity::kNames.size()) {
        throw SynthError(xml.locOf(dim), "unknown element <" + dim_name + "> in preset \"" +
                                             preset.name + "\"; expected one of " + nameList());
      }
      if (preset.values[index]) {
        throw SynthError(xml.locOf(dim),
                         "duplicate <" + dim_name + "> in preset \"" + preset.name + "\"");
      }
      if (pugi::xml_attribute attr = dim.first_attribute()) {
        throw SynthError(xml.locOf(attr), "unexpected attribute '" + std::string(attr.name()) +
                                              "' on <" + dim_name + ">");
      }
      const std::optional<double> value = parseNumber(dim.child_value());
      if (!value) {
        throw SynthError(xml.locOf(dim), "<" + dim_name + "> must contain a number, got \"" +
                                             std::string(dim.child_value()) + "\"");
      }
      const auto [lo, hi] = Expressivity::range(dim_name);
      if (*value < lo || *value > hi) {
        throw SynthError(xml.locOf(dim), dim_name + " = " + formatNumber(*value) +
                                             " is out of range [" + formatNumber(lo) + ", " +
                                             formatNumber(hi) + "]");
      }
      preset.values[index] = *value;
    });
    presets.push_back(std::move(preset));
  });
  return presets;
}

Expressivity applyPreset(const Expressivity& base, const std::vector<Preset>& presets,
                         std::string_view spec) {
  const std::size_t colon = spec.find(':');
  const std::string name(spec.substr(0, colon));
  double strength = 1.0;
  if (colon != std::string_view::npos) {
    const std::string_view strength_text = spec.substr(colon + 1);
    const std::optional<double> value = parseNumber(strength_text);
    if (!value || *value < 0.0 || *value > 1.0) {
      throw SynthError("preset \"" + std::string(spec) +
                       "\": strength must be a number in [0,1], got \"" +
                       std::string(strength_text) + "\"");
    }
    strength = *value;
  }
  const Preset* preset = nullptr;
  for (const auto& p : presets) {
    if (p.name == name) preset = &p;
  }
  if (preset == nullptr) {
    std::string known;
    for (const auto& p : presets) known += (known.empty() ? "" : ", ") + p.name;
    throw SynthError("unknown preset \"" + name +
                     "\"; known presets: " + (known.empty() ? std::string("(none)") : known));
  }
  base.validate("base expressivity");
  // §5.4: "slightly abrupt" interpolates the pertinent parameters between the base and the
  // preset; the parameters the preset disregards are left unchanged.
  Expressivity out = base;
  for (std::size_t i = 0; i < Expressivity::kNames.size(); ++i) {
    if (!preset->values[i]) continue;
    double& value = out[Expressivity::kNames[i]];
    // Written so that strength 1 gives the preset value and 0 the base value exactly.
    value = (1.0 - strength) * value + strength * *preset->values[i];
  }
  return out;
}

}  // namespace gesturelab::synth
