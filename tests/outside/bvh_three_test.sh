#!/usr/bin/env bash
# Synthesizes two settings of the Gurley Brown utterance and has three.js's BVHLoader read each
# BVH back (bvh_three_check.mjs). `./lab setup` installs three into tests/outside/node_modules.
set -euo pipefail
source "$(dirname "$0")/common.sh" "$1" "$2" three
for args in "--preset vigorous" "--preset abrupt --oac 1 --rep 1"; do
  # shellcheck disable=SC2086
  "$BIN" synth "$ROOT/stimuli/data/utterances/gurley_brown.apml" $args --out "$T/a.json" --out "$T/a.bvh"
  node "$HERE/bvh_three_check.mjs" "$T/a.bvh" "$T/a.json"
done
