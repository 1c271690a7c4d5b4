#!/usr/bin/env bash
# `gesturelab study simulate --stimuli DIR` as a researcher runs it, on the tiny test set (built
# here at 128x96): simulated participants with the camera observer through an in-process server
# (--db) and through a running `study serve` (--url); the printed tables; the database rows; the
# option errors, which create nothing.
set -u
BIN="$1"
ROOT="$2"
T="$(mktemp -d)"
server=""
trap '[[ -n "$server" ]] && kill "$server" 2>/dev/null; rm -rf "$T"' EXIT
# shellcheck source=common.sh
source "$(dirname "$0")/common.sh"
"$BIN" stimuli build "$ROOT/tests/stimuli/data/tiny.xml" --out "$T/set" --min-difference 1 -q \
  >/dev/null 2>&1 || { echo "FAIL: building the tiny set"; exit 1; }
rows() { sqlite3 -readonly "$1" "$2"; }

source "$ROOT/tests/served_url.sh"
# --- an in-process server over a new database ---------------------------------------------------
if "$BIN" study simulate --stimuli "$T/set" --db "$T/a.sqlite" --participants 8 --seed 4 \
  >"$T/a.out" 2>"$T/a.err"; then ok; else bad "simulate --db: $(cat "$T/a.err")"; fi
grep -q "^Expected recognition (observer 'camera', sigma 1" "$T/a.out" && ok ||
  bad "no expected table: $(head -3 "$T/a.out")"
grep -q "^simulated 8 participants through http://127.0.0.1:[0-9]*/ (in process" "$T/a.out" && ok ||
  bad "no run line: $(cat "$T/a.out")"
grep -q "^Recorded recognition" "$T/a.out" && ok || bad "no recorded table"
trials=$(rows "$T/a.sqlite" "SELECT count(*) FROM trials")
[[ "$trials" -gt 0 && "$(rows "$T/a.sqlite" "SELECT count(*) FROM responses")" == "$trials" ]] && ok ||
  bad "responses $(rows "$T/a.sqlite" "SELECT count(*) FROM responses") for $trials trials"
[[ "$(rows "$T/a.sqlite" "SELECT count(*) FROM participants WHERE completed_at IS NOT NULL")" == 8 ]] &&
  ok || bad "not every participant completed"
[[ "$(rows "$T/a.sqlite" "SELECT count(*) FROM questionnaire")" == 8 ]] && ok || bad "questionnaire rows"
# The same seed gives the same answers: a second run over a new database.
"$BIN" study simulate --stimuli "$T/set" --db "$T/b.sqlite" --participants 8 --seed 4 >/dev/null 2>&1
# Trial orders and A/B orders come from the server's own seeds; a participant's answer to the
# same two clips in the same order does not: compare those (practice trials included: 8
# participants x 3 pairs, each in the same order in both runs with probability 1/2, so that some
# pair to compare is all but certain).
same_sql="ATTACH '$T/b.sqlite' AS b;
  WITH x AS (SELECT s.prolific_pid p, t.stimulus_ids ids, r.dimension d, r.direction dir
             FROM responses r JOIN sessions s USING (participant_id) JOIN trials t
             ON t.participant_id = r.participant_id AND t.idx = r.trial_idx WHERE t.kind IN ('forced_choice', 'practice')),
       y AS (SELECT s.prolific_pid p, t.stimulus_ids ids, r.dimension d, r.direction dir
             FROM b.responses r JOIN b.sessions s USING (participant_id) JOIN b.trials t
             ON t.participant_id = r.participant_id AND t.idx = r.trial_idx WHERE t.kind IN ('forced_choice', 'practice'))
  SELECT count(*), sum(x.d = y.d AND x.dir = y.dir) FROM x JOIN y USING (p, ids);"
read -r n same <<<"$(sqlite3 -separator ' ' "$T/a.sqlite" "$same_sql")"
[[ "$n" -gt 0 && "$n" == "$same" ]] && ok || bad "the same seed answered differently ($same of $n)"

# --- a running server (--url) -------------------------------------------------------------------
"$BIN" study serve --stimuli "$T/set" --db "$T/c.sqlite" --port 0 --quiet >"$T/serve.out" 2>&1 &
server=$!
url=$(served_url "$T/serve.out")
if "$BIN" study simulate --stimuli "$T/set" --url "$url" --participants 2 >"$T/c.out" 2>"$T/c.err"; then
  ok
else
  bad "simulate --url: $(cat "$T/c.err")"
fi
grep -q "^simulated 2 participants through ${url}: 2 completed" "$T/c.out" && ok ||
  bad "no run line for --url: $(grep simulated "$T/c.out")"
kill -INT "$server"
wait "$server"
server=""
[[ "$(rows "$T/c.sqlite" "SELECT count(*) FROM participants WHERE completed_at IS NOT NULL")" == 2 ]] &&
  ok || bad "--url: participants not in the server's database"

# --- a running server under a study definition with an attention check --------------------------
# The simulated participants answer the check as it asks (lapse 0), or never (lapse 1: the
# definition's one allowed failure ends every session, with no completion).
cat >"$T/study.xml" <<XML
<study name="simulate">
  <stimuli dir="$T/set"/>
  <forced-choice><attention-checks count="1" max-failures="1"/></forced-choice>
  <ranking/>
</study>
XML
"$BIN" study serve --study "$T/study.xml" --db "$T/d.sqlite" --port 0 --quiet >"$T/serve.out" 2>&1 &
server=$!
url=$(served_url "$T/serve.out")
"$BIN" study simulate --stimuli "$T/set" --url "$url" --participants 2 --attention-lapse 0 \
  >"$T/d.out" 2>"$T/d.err" && ok || bad "simulate --url under a definition: $(cat "$T/d.err")"
"$BIN" study simulate --stimuli "$T/set" --url "$url" --participants 2 --attention-lapse 1 --seed 9 \
  >"$T/e.out" 2>"$T/e.err" && ok || bad "simulate --url, lapse 1: $(cat "$T/e.err")"
kill -INT "$server"
wait "$server"
server=""
[[ "$(rows "$T/d.sqlite" "SELECT count(*) FROM responses r JOIN trials t ON t.participant_id = r.participant_id AND t.idx = r.trial_idx WHERE t.kind = 'attention' AND r.attention_passed = 1")" == 2 ]] &&
  ok || bad "lapse 0: the two attention checks not passed"
[[ "$(rows "$T/d.sqlite" "SELECT count(*) FROM session_ends WHERE reason = 'attention_failed'")" == 2 ]] &&
  ok || bad "lapse 1: the two sessions did not end on the failed check"
[[ "$(rows "$T/d.sqlite" "SELECT count(*) FROM participants WHERE completed_at IS NOT NULL")" == 2 ]] &&
  ok || bad "only the two lapse-0 participants complete"

# --- errors: nothing is created ------------------------------------------------------------------
expect_error "both --db and --url" "exactly one of --db FILE" "$T/e.sqlite" \
  study simulate --stimuli "$T/set" --db "$T/e.sqlite" --url "$url"
expect_error "camera observer with a definition" "--study: the camera observer simulates the default study" \
  "$T/e.sqlite" study simulate --stimuli "$T/set" --db "$T/e.sqlite" --study "$T/study.xml" --observer camera
expect_error "camera without a set" "--observer: the camera observer needs --stimuli" "$T/e.sqlite" \
  study simulate --db "$T/e.sqlite" --participants 2 --observer camera
expect_error "--url without a set" "--url: the paper observer writes a database itself" "$T/e.sqlite" \
  study simulate --url http://127.0.0.1:1 --participants 2
expect_error "not an http URL" "--url: 'https://x' is not an http:// URL" "$T/e.sqlite" \
  study simulate --stimuli "$T/set" --url https://x
expect_error "no set there" "manifest" "$T/e.sqlite" \
  study simulate --stimuli "$T/nowhere" --db "$T/e.sqlite"
finish study_simulate_cli
