// preview.html beside the manifest: every forced-choice pair and ranking group with its stills,
// settings, measured difference and playable videos, for the researcher to look at before a
// study. Self-contained (inline CSS, no script, no network), paths relative to the set folder.
#pragma once

#include <string>

#include "stimuli/manifest.h"

namespace gesturelab::stimuli {

// The page for `m` (deterministic: the same manifest gives the same bytes).
std::string previewHtml(const Manifest& m);

}  // namespace gesturelab::stimuli
