#!/usr/bin/env bash
# Simulates a study (the shipped paper.xml over a set of the paper's design, placeholder files:
# tests/cli/placeholder_set.sh), analyses it and has Chromium (Debian's, driven by playwright-core) open the
# HTML report: no console errors, nothing fetched from outside, every chart drawn
# (report_chromium_check.mjs); then the same for the hand-made two-model database of the analysis
# tests (tests/analysis/fixtures/models/two_models.sql), whose report adds the chart of both
# models' recognition beside the paper's. SCREENSHOT=FILE keeps a full-page screenshot of each
# (FILE and FILE's name with -models before its extension) to look at.
set -euo pipefail
source "$(dirname "$0")/common.sh" "$1" "$2" playwright-core
source "$ROOT/tests/cli/placeholder_set.sh"
placeholder_set "$T/set"
"$BIN" study simulate --study "$ROOT/study/studies/paper.xml" --stimuli "$T/set" --observer paper \
  --db "$T/study.sqlite" --participants 30 --seed 7 >/dev/null
"$BIN" analyze --db "$T/study.sqlite" --out "$T/report" --bootstrap 200 >/dev/null
node "$HERE/report_chromium_check.mjs" "$T/report/report.html" "${SCREENSHOT:-}"
sqlite3 "$T/models.sqlite" <"$ROOT/tests/analysis/fixtures/models/two_models.sql"
"$BIN" analyze --db "$T/models.sqlite" --out "$T/models" --bootstrap 200 >/dev/null
shot="${SCREENSHOT:-}"
[[ -n "$shot" ]] && shot="${shot%.*}-models.${shot##*.}"
node "$HERE/report_chromium_check.mjs" "$T/models/report.html" "$shot" recognition-models
