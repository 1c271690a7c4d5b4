#!/usr/bin/env bash
# A whole participant session in Chromium (Debian's, driven by playwright-core) against
# `gesturelab study serve` on an ephemeral port: a tiny stimulus set of real MP4s (ffmpeg's
# testsrc, 64x48, 0.6 s) under a study definition with one attention check: consent,
# instructions with their labelled examples, practice, forced choice and the attention check
# (answered as it asks), a reload in the middle (it must resume at the right trial), a ranking by
# drag and drop and by keyboard, the questionnaire and the completion code; then the database
# rows (study_chromium_check.mjs).
# On every page kind, at 1280x800 and 390x844: axe-core (no serious or critical violations), no
# horizontal scroll, no black bars; forced choice side by side / stacked, the four ranking places
# in the 1280x800 viewport. The screenshots go to SHOTS=DIR, by default study_chromium-shots in
# the working folder (ctest's: build/tests); the check prints their paths.
set -euo pipefail
source "$(dirname "$0")/common.sh" "$1" "$2" playwright-core axe-core
source "$HERE/study_set.sh"

cat >"$T/study.xml" <<'XML'
<study name="chromium">
  <stimuli dir="set"/>
  <forced-choice><attention-checks count="1"/></forced-choice>
  <ranking/>
  <completion code="TESTCODE"/>
</study>
XML
"$BIN" study serve --study "$T/study.xml" --db "$T/study.sqlite" --port 0 --quiet \
  --web "$ROOT/study/web" --admin-token adm >"$T/serve.out" 2>"$T/serve.err" &
server=$!
trap 'kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -rf "$T"' EXIT
url=$(served_url "$T/serve.out")
[[ -n "$url" ]] || { cat "$T/serve.err" >&2; exit 1; }
shots="${SHOTS:-$PWD/study_chromium-shots}"
mkdir -p "$shots"
rm -f "$shots"/*.png
node "$HERE/study_chromium_check.mjs" "$url" "$T/study.sqlite" "$shots"
kill -INT "$server"
wait "$server"
grep -q '^stopped' "$T/serve.out"
