// The one JSON form of a pair's screen difference (stimuli/manifest.h Difference), as the
// manifest's pairs carry it (formats.md "Stimulus sets", `difference`) and the builder's state
// file records it: the measures by name, then `feature_deltas` as an object in featureList order.
#pragma once

#include <nlohmann/json.hpp>

#include "stimuli/manifest.h"

namespace gesturelab::stimuli {

nlohmann::ordered_json differenceToJson(const Difference& d);

// The reverse, for the state file. It also reads the state files written before the two forms
// were one, whose `feature_deltas` is an array of [name, delta] pairs. Throws nlohmann's
// exceptions for a missing or mistyped field (the state file's reader then starts afresh); the
// manifest's reader has its own, naming the pair and the field.
Difference differenceFromJson(const nlohmann::ordered_json& j);

}  // namespace gesturelab::stimuli
