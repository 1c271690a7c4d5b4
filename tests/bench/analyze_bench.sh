#!/usr/bin/env bash
# Whole-command benchmark of `gesturelab analyze` on 100,000 responses: a simulated study of the
# shipped paper.xml over a set of the paper's design (placeholder files, tests/cli/
# placeholder_set.sh), 4,110 participants (25 trials each: 2 practice, 12 forced choice, 2
# attention checks, 9 rankings; 5% stop early, a few end at two failed checks: 100,077
# responses), analysed without the bootstrap (target < 2 s)
# and with the default 1,000 participant resamples (target < 10 s). Prints the median of RUNS
# runs (default 5) of each, wall time of the whole command (report files fsynced included).
#   analyze_bench.sh GESTURELAB [RUNS]
set -euo pipefail
BIN="${1:?usage: analyze_bench.sh GESTURELAB [RUNS]}"
RUNS="${2:-5}"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
HERE="$(cd "$(dirname "$0")" && pwd)"
source "$HERE/../cli/placeholder_set.sh"
placeholder_set "$T/set"
"$BIN" study simulate --study "$HERE/../../study/studies/paper.xml" --stimuli "$T/set" \
  --observer paper --db "$T/study.sqlite" --participants 4110 --seed 1 >/dev/null
responses=$(sqlite3 "$T/study.sqlite" "SELECT count(*) FROM responses")
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
# run LABEL TARGET ARGS...: the medians of RUNS runs' wall time and CPU time (user + system),
# the wall time against the target (s). On a shared machine the wall time includes waiting for
# the CPU; the CPU time does not.
run() {
  local label="$1" target="$2"
  shift 2
  : >"$T/times"
  for ((i = 0; i < RUNS; ++i)); do
    rm -rf "$T/report"
    /usr/bin/time -f "%e %U %S" -a -o "$T/times" \
      "$BIN" analyze --db "$T/study.sqlite" --out "$T/report" "$@" >/dev/null
  done
  local wall cpu
  wall=$(awk '{print $1}' "$T/times" | median)
  cpu=$(awk '{print $2 + $3}' "$T/times" | median)
  awk -v l="$label" -v t="$target" -v n="$responses" -v w="$wall" -v c="$cpu" 'BEGIN {
    printf "analyze %s on %d responses: median %.2f s wall, %.2f s CPU (target < %s s) %s\n",
           l, n, w, c, t, (w < t ? "ok" : "MISSED")}'
}
run "--bootstrap 0" 2 --bootstrap 0
run "(1,000 bootstrap resamples)" 10
