#!/usr/bin/env bash
# Renders the Fig. 2 utterance to MP4 and to raw frames and has Chromium (Debian's, driven by
# playwright-core) play the MP4 and compare its frames with ours (mp4_chromium_check.mjs).
# `./lab setup` installs chromium and tests/outside's npm packages.
set -euo pipefail
source "$(dirname "$0")/common.sh" "$1" "$2" playwright-core
"$BIN" render "$ROOT/stimuli/data/utterances/fig2.apml" --out "$T/fig2.mp4"
"$BIN" render "$ROOT/stimuli/data/utterances/fig2.apml" --raw "$T/fig2.rgba"
node "$HERE/mp4_chromium_check.mjs" "$T/fig2.mp4" "$T/fig2.rgba" 640 480 25
