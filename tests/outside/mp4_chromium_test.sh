#!/usr/bin/env bash
# Renders the Fig. 2 utterance to MP4 and to raw frames and has Chromium (Debian's, driven by
# playwright-core) play the MP4 and compare its frames with ours (mp4_chromium_check.mjs).
# `./lab setup` installs chromium and tests/outside's npm packages.
set -euo pipefail
BIN="$1"
ROOT="$2"
HERE="$(cd "$(dirname "$0")" && pwd)"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
if [[ ! -d "$HERE/node_modules/playwright-core" ]]; then
  echo "playwright-core is not installed in $HERE/node_modules: run ./lab setup" >&2
  exit 1
fi
"$BIN" render "$ROOT/stimuli/data/utterances/fig2.apml" --out "$T/fig2.mp4"
"$BIN" render "$ROOT/stimuli/data/utterances/fig2.apml" --raw "$T/fig2.rgba"
node "$HERE/mp4_chromium_check.mjs" "$T/fig2.mp4" "$T/fig2.rgba" 640 480 25
