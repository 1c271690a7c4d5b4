#!/usr/bin/env bash
# Simulates a study, analyses it and has Chromium (Debian's, driven by playwright-core) open the
# HTML report: no console errors, nothing fetched from outside, every chart drawn
# (report_chromium_check.mjs). SCREENSHOT=FILE keeps a full-page screenshot to look at.
set -euo pipefail
source "$(dirname "$0")/common.sh" "$1" "$2" playwright-core
"$BIN" study simulate --db "$T/study.sqlite" --participants 30 --seed 7 >/dev/null
"$BIN" analyze --db "$T/study.sqlite" --out "$T/report" --bootstrap 200 >/dev/null
node "$HERE/report_chromium_check.mjs" "$T/report/report.html" "${SCREENSHOT:-}"
