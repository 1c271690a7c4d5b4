#!/usr/bin/env bash
# Builds the tiny test set and has Chromium (Debian's, driven by playwright-core) open its
# preview.html: no console error, every still decoded, the videos playable
# (stimuli_preview_check.mjs). `./lab setup` installs chromium and tests/outside's npm packages.
set -euo pipefail
source "$(dirname "$0")/common.sh" "$1" "$2" playwright-core
"$BIN" stimuli build "$ROOT/tests/stimuli/data/tiny.xml" --out "$T/set" --min-difference 1 -q >/dev/null
node "$HERE/stimuli_preview_check.mjs" "$T/set" ${3:+"$3"}
