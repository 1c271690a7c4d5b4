#!/usr/bin/env bash
# Keyboard-only participant sessions of `gesturelab study serve` in Firefox (Debian's firefox-esr,
# WebDriver BiDi) and Chromium, both through puppeteer-core, at 390x844 (a phone) and 1280x800:
# no horizontal scroll, no black bars, A and B stacked / side by side, the four ranking places in
# view at 1280x800 and 1280x720, every control reached by Tab, and the database rows of each session
# (study_firefox_check.mjs). The set: the Chromium test's tiny set of real MP4s (ffmpeg's testsrc,
# 64x48 and 64x36, 0.6 s). SHOTS=DIR keeps the screenshots to look at.
set -euo pipefail
source "$(dirname "$0")/common.sh" "$1" "$2" puppeteer-core
for exe in /usr/bin/firefox-esr /usr/bin/chromium; do
  [[ -x "$exe" ]] || { echo "$exe is not installed: run ./lab setup" >&2; exit 1; }
done
source "$HERE/study_set.sh"

"$BIN" study serve --stimuli "$T/set" --db "$T/study.sqlite" --port 0 --quiet --rate-limit 0 \
  --web "$ROOT/study/web" --completion-code TESTCODE --admin-token adm >"$T/serve.out" 2>"$T/serve.err" &
server=$!
trap 'kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -rf "$T"' EXIT
url=$(served_url "$T/serve.out")
[[ -n "$url" ]] || { cat "$T/serve.err" >&2; exit 1; }
# Firefox keeps its profile in HOME; a scratch one keeps the test from touching the user's.
mkdir -p "$T/home"
HOME="$T/home" node "$HERE/study_firefox_check.mjs" "$url" "$T/study.sqlite" "${SHOTS:-}"
kill -INT "$server"
wait "$server"
grep -q '^stopped' "$T/serve.out"
