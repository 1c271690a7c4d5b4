// The six expressivity dimensions of §3: oac in [0,1]; spc, tmp, flt, pwr, rep in [-1,1].
// Zero is the generic agent. Out-of-range values are an error, never clamped (docs/design.md).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "synth/error.h"

namespace gesturelab::synth {

struct Expressivity {
  double oac = 0.5;  // Overall Activation
  double spc = 0.0;  // Spatial Extent
  double tmp = 0.0;  // Temporal Extent
  double flt = 0.0;  // Fluidity
  double pwr = 0.0;  // Power
  double rep = 0.0;  // Repetition

  // The dimensions' names, in the order every per-dimension array uses.
  static constexpr auto kNames =
      std::to_array<std::string_view>({"oac", "spc", "tmp", "flt", "pwr", "rep"});
  double& operator[](std::string_view name);  // throws SynthError for an unknown name
  double operator[](std::string_view name) const;
  // Throws SynthError naming the field and its range when a value is outside it.
  void validate(const std::string& where = "expressivity") const;
  // The closed range of a dimension: [0, 1] for oac, [-1, 1] for the others. Throws SynthError
  // for an unknown name.
  static std::pair<double, double> range(std::string_view name);
};

// The number of expressivity dimensions (§3: oac, spc, tmp, flt, pwr, rep).
inline constexpr std::size_t kDimensionCount = Expressivity::kNames.size();

// A named combination (§5.4): the values it sets; unset dimensions keep the base value.
struct Preset {
  std::string name;
  std::string description;
  std::array<std::optional<double>, kDimensionCount> values;  // indexed like Expressivity::kNames
};

// Loads the preset file (synth/data/presets.xml).
std::vector<Preset> loadPresets(const std::string& path);

// Applies "NAME" or "NAME:STRENGTH" (strength in [0,1], default 1) on top of `base`: each
// dimension the preset sets moves linearly from base to the preset value ("slightly abrupt"
// interpolates from neutral, §5.4). Throws SynthError for an unknown name or bad strength.
Expressivity applyPreset(const Expressivity& base, const std::vector<Preset>& presets,
                         std::string_view spec);

}  // namespace gesturelab::synth
