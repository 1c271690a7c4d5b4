#!/usr/bin/env bash
# `gesturelab study simulate` (the paper observer) and `gesturelab analyze` through the
# executable: the files they write, what they print, refusals and errors (exit 1, a message naming
# the file, nothing written), an input database that never changes (SHA-256), and deterministic
# reports. The simulations are of study definitions over sets of placeholder files
# (placeholder_set.sh): each participant's trials are the set's, as the server deals them.
set -u
BIN="$1"
ROOT="$2"
T="$(mktemp -d)"
server=""
trap '[[ -n "$server" ]] && kill "$server" 2>/dev/null; rm -rf "$T"' EXIT
# shellcheck source=common.sh
source "$(dirname "$0")/common.sh"
# shellcheck source=placeholder_set.sh
source "$(dirname "$0")/placeholder_set.sh"
source "$ROOT/tests/served_url.sh"
rows() { sqlite3 -readonly "$1" "$2"; }
placeholder_set "$T/paper"
PAPER_STUDY="$ROOT/study/studies/paper.xml"

for sub in analyze study "study simulate"; do
  # shellcheck disable=SC2086
  if $BIN $sub --help >"$T/help" 2>&1 && grep -q -i "usage" "$T/help"; then ok; else bad "--help for '$sub'"; fi
done

DB="$T/study.sqlite"
# The shipped paper.xml over a set of the paper's design: 3 lists of 12 pairs, 2 per dimension.
# Seed 5 has one participant who stops early (the exclusions below need one).
if $BIN study simulate --study "$PAPER_STUDY" --stimuli "$T/paper" --observer paper --db "$DB" \
  --participants 20 --seed 5 >"$T/sim.out"; then
  grep -q "^study 'paper' over .*/paper: 36 forced-choice pairs in 3 list(s), 9 ranking groups" \
    "$T/sim.out" && ok || bad "simulate: no study line: $(head -1 "$T/sim.out")"
  grep -q "^wrote $DB: 20 participants (19 completed, 0 ended by attention checks), 500 trials" \
    "$T/sim.out" && ok || bad "simulate: no summary line: $(sed -n 2p "$T/sim.out")"
  grep -q "^  all  *41.3%" "$T/sim.out" && ok || bad "simulate: the expected table has no 'all 41.3%' row"
else
  bad "study simulate failed"
fi
hash=$(sha256sum "$DB" | cut -d' ' -f1)
expect_error "simulate over an existing file" "study.sqlite: exists already" "$T/none" \
  study simulate --stimuli "$T/paper" --observer paper --db "$DB" --participants 5
[[ $(sha256sum "$DB" | cut -d' ' -f1) == "$hash" ]] && ok || bad "simulate changed an existing database"
expect_error "simulate: no participants" "participants" "$T/zero.sqlite" \
  study simulate --stimuli "$T/paper" --observer paper --db "$T/zero.sqlite" --participants 0
expect_error "simulate: unknown observer" "--observer: unknown observer 'oracle'" "$T/o.sqlite" \
  study simulate --stimuli "$T/paper" --db "$T/o.sqlite" --participants 2 --observer oracle
expect_error "simulate: no set" "--stimuli: required without a study definition" "$T/o.sqlite" \
  study simulate --db "$T/o.sqlite" --participants 2
expect_error "simulate: the definition names no set" "--stimuli: the study definition .*paper.xml names no set" \
  "$T/o.sqlite" study simulate --study "$PAPER_STUDY" --db "$T/o.sqlite" --participants 2

# paper-test2.xml: the ranking block alone, the 9 groups for everybody; no recognition expected.
$BIN study simulate --study "$ROOT/study/studies/paper-test2.xml" --stimuli "$T/paper" --db "$T/test2.sqlite" \
  --participants 4 >"$T/test2.out" && ok || bad "simulate paper-test2: $(cat "$T/test2.out")"
grep -q "Expected recognition" "$T/test2.out" && bad "paper-test2: an expected recognition table" || ok
[[ "$(rows "$T/test2.sqlite" "SELECT DISTINCT count(*) || ' ' || group_concat(DISTINCT kind) FROM trials GROUP BY participant_id")" == \
   "9 ranking" && "$(rows "$T/test2.sqlite" "SELECT count(*) FROM simulation_ranking")" == 12 ]] && ok ||
  bad "paper-test2: not 9 ranking trials a participant with the ranking model"

# --- a small set and definition: the set's pairs, the definition's counts ----------------------
PSET_UTTERANCES="u1 u2" PSET_DIMENSIONS="spc tmp pwr" PSET_INTENTS="abrupt sluggish" \
  placeholder_set "$T/small"
cat >"$T/small.xml" <<XML
<study name="small">
  <stimuli dir="$T/small"/>
  <practice trials="1"/>
  <forced-choice lists="2"><attention-checks count="1"/></forced-choice>
  <ranking/>
</study>
XML
SMALL="$T/small.sqlite"
# The definition names its set: the paper observer is the default without --stimuli.
$BIN study simulate --study "$T/small.xml" --db "$SMALL" --participants 12 --seed 8 >"$T/small.out" &&
  ok || bad "simulate the small study: $(cat "$T/small.out")"
# Every clip of the set shown, none outside it (the manifest's ids against the trials').
grep -o '"id":"[^"]*"' "$T/small/manifest.json" | cut -d'"' -f4 | sort >"$T/set_ids"
rows "$SMALL" "SELECT DISTINCT j.value FROM trials, json_each(trials.stimulus_ids) j ORDER BY 1" >"$T/shown_ids"
[[ -s "$T/set_ids" ]] && diff "$T/set_ids" "$T/shown_ids" >/dev/null && ok ||
  bad "the trials do not show exactly the set's clips: $(diff "$T/set_ids" "$T/shown_ids" | head -5)"
# Each forced-choice pair is one of the set's: the utterance's neutral clip and a modified clip
# of the trial's dimension.
[[ "$(rows "$SMALL" "SELECT count(*) FROM trials t JOIN stimuli a ON a.id = json_extract(t.stimulus_ids, '\$[0]')
  JOIN stimuli b ON b.id = json_extract(t.stimulus_ids, '\$[1]') WHERE t.kind = 'forced_choice'
  AND NOT (a.utterance = b.utterance AND ((a.role = 'neutral' AND b.role = 'modified' AND b.dimension = t.correct_dimension)
        OR (b.role = 'neutral' AND a.role = 'modified' AND a.dimension = t.correct_dimension)))")" == 0 ]] &&
  ok || bad "a forced-choice trial is not a pair of the set"
# Per participant what the definition asks for: 1 practice, 12 pairs / 2 lists, 1 check, the 4
# ranking groups.
[[ "$(rows "$SMALL" "SELECT DISTINCT group_concat(kind || '=' || n, ' ') FROM (SELECT participant_id, kind, count(*) n
  FROM trials GROUP BY participant_id, kind ORDER BY participant_id, kind) GROUP BY participant_id")" == \
   "attention=1 forced_choice=6 practice=1 ranking=4" ]] && ok || bad "trials per participant: $(rows "$SMALL" \
   "SELECT participant_id, kind, count(*) FROM trials GROUP BY 1, 2" | head -8)"
[[ "$(rows "$SMALL" "SELECT count(DISTINCT list) FROM sessions")" == 2 ]] && ok ||
  bad "the participants are not dealt into both lists"
# analyze: the recognition table's answered rows are the set's dimensions, the splits its
# utterances.
if $BIN analyze --db "$SMALL" --out "$T/small_report" --bootstrap 0 >"$T/small_a.out"; then
  [[ "$(awk -F, 'NR > 1 && $2 > 0 {print $1}' "$T/small_report/recognition.csv" | tr '\n' ' ')" == "spc tmp pwr all " ]] &&
    ok || bad "recognition rows with responses: $(awk -F, 'NR > 1 {print $1, $2}' "$T/small_report/recognition.csv" | tr '\n' ' ')"
  [[ "$(awk -F, 'NR > 1 {print $1}' "$T/small_report/recognition_by_utterance.csv" | sort -u | tr '\n' ' ')" == "u1 u2 " ]] &&
    ok || bad "utterance split: $(cut -d, -f1 "$T/small_report/recognition_by_utterance.csv" | sort -u | tr '\n' ' ')"
else
  bad "analyze the small study: $(cat "$T/small_a.out")"
fi
# The server resumes the simulated database as its own: the same definition, the set's clips, the
# participants and their lists.
"$BIN" study serve --study "$T/small.xml" --db "$SMALL" --port 0 --quiet >"$T/serve.out" 2>&1 &
server=$!
url=$(served_url "$T/serve.out")
kill -INT "$server" 2>/dev/null
wait "$server"
server=""
[[ -n "$url" ]] && grep -q "^database: $SMALL (12 participants)" "$T/serve.out" && ok ||
  bad "study serve does not resume the simulated database: $(cat "$T/serve.out")"

# --- a definition the set cannot satisfy: the server's error, nothing written -------------------
sed 's|<forced-choice lists="2">|<forced-choice trials="5">|' "$T/small.xml" >"$T/bad.xml"
"$BIN" study serve --study "$T/bad.xml" --db "$T/bad_serve.sqlite" --port 0 >/dev/null 2>"$T/serve.err" &&
  bad "study serve accepted 5 trials of 12 pairs"
expect_error "simulate a definition the set cannot satisfy" "bad.xml:[0-9]+: " "$T/bad.sqlite" \
  study simulate --study "$T/bad.xml" --db "$T/bad.sqlite" --participants 2
[[ -s "$T/serve.err" ]] && diff "$T/serve.err" "$T/stderr" >/dev/null && ok ||
  bad "not the server's error: '$(cat "$T/stderr")' against '$(cat "$T/serve.err")'"
[[ ! -e "$T/bad_serve.sqlite" ]] && ok || bad "study serve wrote a database"

# --- both expressivity models (the paper-models set's ids and models), paper-test1.xml ----------
PSET_INTENTS="" placeholder_set "$T/models" paper2005 gesturelab
MODELS="$T/models.sqlite"
$BIN study simulate --study "$ROOT/study/studies/paper-test1.xml" --stimuli "$T/models" --observer paper \
  --db "$MODELS" --participants 12 --seed 2 >"$T/models.out" && ok || bad "simulate two models: $(cat "$T/models.out")"
[[ "$(rows "$MODELS" "SELECT count(*) FROM stimuli WHERE model IS NULL OR id NOT LIKE model || '-%'")" == 0 &&
   "$(rows "$MODELS" "SELECT count(DISTINCT model) FROM stimuli")" == 2 ]] && ok ||
  bad "the stimuli rows do not carry their models: $(rows "$MODELS" "SELECT id, model FROM stimuli LIMIT 3")"
[[ "$(rows "$MODELS" "SELECT count(*) FROM trials t WHERE (SELECT count(DISTINCT s.model) FROM json_each(t.stimulus_ids) j
  JOIN stimuli s ON s.id = j.value) != 1")" == 0 ]] && ok || bad "a trial mixes the models"
$BIN analyze --db "$MODELS" --out "$T/models_report" --bootstrap 0 >/dev/null &&
  [[ -s "$T/models_report/recognition_by_model.csv" && -s "$T/models_report/model_comparison.csv" ]] && ok ||
  bad "analyze of two models: no per-model tables"

if $BIN analyze --db "$DB" --out "$T/r1" --bootstrap 100 >"$T/a.out"; then
  grep -q "^  all " "$T/a.out" && ok || bad "analyze: no 'all' row on standard output"
  grep -q "^report: $T/r1/report.html" "$T/a.out" && ok || bad "analyze: does not say where the report is"
  for f in report.md report.html recognition.csv confusion.csv ranking.csv ranking_tests.csv responses_long.csv; do
    [[ -s "$T/r1/$f" ]] && ok || bad "analyze did not write $f"
  done
else
  bad "analyze failed: $(cat "$T/a.out")"
fi
[[ $(sha256sum "$DB" | cut -d' ' -f1) == "$hash" ]] && ok || bad "analyze changed the database"
ls "$T" | grep -q -E 'study.sqlite-(wal|shm)' && bad "analyze left a -wal or -shm beside the database" || ok
# The same database and seed: the same bytes; into an existing directory too.
$BIN analyze --db "$DB" --out "$T/r2" --bootstrap 100 >/dev/null && diff -r "$T/r1" "$T/r2" >/dev/null && ok || bad "two runs differ"
$BIN analyze --db "$DB" --out "$T/r2" --bootstrap 100 >/dev/null && diff -r "$T/r1" "$T/r2" >/dev/null && ok || bad "a rerun into the same directory differs"
# --bootstrap 0: no intervals; --include-incomplete keeps everyone.
$BIN analyze --db "$DB" --out "$T/r3" --bootstrap 0 --include-incomplete --max-failed-checks 2 >/dev/null || bad "analyze --bootstrap 0"
awk -F, 'NR==2 {print $16}' "$T/r3/recognition.csv" | grep -qx NA && ok || bad "--bootstrap 0 still wrote intervals"
# participants.csv column 3 is "included": everyone with --include-incomplete --max-failed-checks 2.
[[ $(awk -F, 'NR>1 && $3!="TRUE"' "$T/r3/participants.csv" | wc -l) -eq 0 ]] && ok || bad "--include-incomplete left someone out"
[[ $(awk -F, 'NR>1 && $2=="FALSE"' "$T/r1/participants.csv" | wc -l) -ge 1 ]] && ok || bad "the simulated study has no incomplete participant to leave out"
[[ $(awk -F, 'NR>1 && $2=="FALSE" && $3=="TRUE"' "$T/r1/participants.csv" | wc -l) -eq 0 ]] && ok || bad "an incomplete participant was kept by default"

printf 'not a database at all, just some text that is long enough to have a header......................................................\n' >"$T/notes.sqlite"
sqlite3 "$T/foreign.sqlite" "CREATE TABLE orders(id INTEGER);"
sqlite3 "$T/newer.sqlite" "PRAGMA user_version = 7;"
fh=$(sha256sum "$T/foreign.sqlite" | cut -d' ' -f1)
expect_error "analyze: missing database" "gone.sqlite: no such file" "$T/out" analyze --db "$T/gone.sqlite" --out "$T/out"
expect_error "analyze: not SQLite" "notes.sqlite: not a SQLite database" "$T/out" analyze --db "$T/notes.sqlite" --out "$T/out"
expect_error "analyze: foreign" "foreign.sqlite: not a GestureLab study database.*missing table participants" "$T/out" analyze --db "$T/foreign.sqlite" --out "$T/out"
expect_error "analyze: newer schema" "newer.sqlite: written by a newer schema version 7; this gesturelab reads up to 2" "$T/out" analyze --db "$T/newer.sqlite" --out "$T/out"
expect_error "analyze: output parent missing" "does not exist" "$T/no/out" analyze --db "$DB" --out "$T/no/out"
[[ $(sha256sum "$T/foreign.sqlite" | cut -d' ' -f1) == "$fh" ]] && ok || bad "analyze changed a foreign database"
$BIN analyze --db "$DB" --out "$T/out" --max-failed-checks -1 >/dev/null 2>&1 && bad "--max-failed-checks -1 accepted" || ok
[[ ! -e "$T/out" ]] && ok || bad "a refused command created its output"
finish analyze_cli
