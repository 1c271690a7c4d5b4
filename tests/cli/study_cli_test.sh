#!/usr/bin/env bash
# `gesturelab study serve --study FILE` and `gesturelab study export` through the executable: a
# definition's errors (FILE:LINE, no database created) and clashes with options, two
# participants driven through the HTTP API (one passes the attention checks and completes, one
# fails the check that ends the session), the export command's bytes equal to /admin/export.csv,
# its refusals (nothing written), `gesturelab analyze` showing the failed check, and a restart
# with another definition refused. The stimulus files are bytes, not videos (the runner never
# decodes them).
set -u
BIN="$1"
ROOT="$2"
T="$(mktemp -d)"
server=""
trap '[[ -n "$server" ]] && kill "$server" 2>/dev/null; rm -rf "$T"' EXIT
# shellcheck source=common.sh
source "$(dirname "$0")/common.sh"
source "$ROOT/tests/served_url.sh"

# A set of 2 utterances x (spc, tmp, pwr) x 2 directions = 12 pairs and 2 ranking groups.
python3 - "$T/set" <<'PY'
import hashlib, json, os, sys
d = sys.argv[1]
os.makedirs(d + "/clips")
clips = []
def add(cid, utt, role, dim=None, dirn=None, intent=None):
    data = hashlib.sha256(cid.encode()).digest() * 100
    open(f"{d}/clips/{cid}.mp4", "wb").write(data)
    clips.append({"id": cid, "path": f"clips/{cid}.mp4", "sha256": hashlib.sha256(data).hexdigest(),
                  "duration": 1.0, "utterance": utt, "role": role,
                  "expressivity": {k: 0 for k in ("oac", "spc", "tmp", "flt", "pwr", "rep")},
                  "dimension": dim, "direction": dirn, "intent": intent})
for u in ("u1", "u2"):
    add(f"{u}-neutral", u, "neutral")
    for dim in ("spc", "tmp", "pwr"):
        for dirn in ("increase", "decrease"):
            add(f"{u}-{dim}-{dirn}", u, "modified", dim, dirn)
    for role in ("strong", "slight", "inconsistent"):
        add(f"{u}-abrupt-{role}", u, role, intent="abrupt")
json.dump({"version": 1, "clips": clips, "composites": []}, open(d + "/manifest.json", "w"))
PY

cat >"$T/study.xml" <<'XML'
<study name="cli-test">
  <stimuli dir="set"/>
  <forced-choice lists="2">
    <attention-checks count="2" max-failures="1"/>
  </forced-choice>
  <ranking/>
  <completion code="CLI42"/>
</study>
XML
cat >"$T/bad.xml" <<'XML'
<study>
  <forced-choice lists="2"/>
  <blocks/>
</study>
XML
cat >"$T/other.xml" <<'XML'
<study><stimuli dir="set"/><forced-choice lists="3"/><ranking/></study>
XML

expect_error "a bad definition" "bad.xml:3: unknown element <blocks>" "$T/db.sqlite" \
  study serve --study "$T/bad.xml" --stimuli "$T/set" --db "$T/db.sqlite" --port 0 --quiet
expect_error "--lists with a definition" "--lists: the study definition .*study.xml sets this" \
  "$T/db.sqlite" study serve --study "$T/study.xml" --lists 2 --db "$T/db.sqlite" --port 0 --quiet
expect_error "--stimuli twice" "--stimuli: the study definition .* names its set" "$T/db.sqlite" \
  study serve --study "$T/study.xml" --stimuli "$T/set" --db "$T/db.sqlite" --port 0 --quiet
expect_error "no set at all" "--stimuli: required without a study definition" "$T/db.sqlite" \
  study serve --db "$T/db.sqlite" --port 0 --quiet

DB="$T/study.sqlite"
"$BIN" study serve --study "$T/study.xml" --db "$DB" --port 0 --quiet --admin-token adm \
  >"$T/serve.out" 2>"$T/serve.err" &
server=$!
url=$(served_url "$T/serve.out")
[[ -n "$url" ]] && ok || { bad "the server did not start: $(cat "$T/serve.err")"; finish study_cli; exit 1; }

# Participant 1 answers every check as asked and completes; participant 2 fails the first check.
if python3 - "$url" >"$T/drive.out" 2>&1 <<'PY'
import json, sys, urllib.error, urllib.request
base = sys.argv[1].rstrip("/")
def call(method, path, token=None, body=None):
    req = urllib.request.Request(base + path, method=method,
                                 data=b"" if body is None and method == "POST" else
                                 (json.dumps(body).encode() if body is not None else None))
    req.add_header("Content-Type", "application/json")
    if token:
        req.add_header("Authorization", "Bearer " + token)
    try:
        with urllib.request.urlopen(req) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())
def run(pid, fail_checks):
    status, s = call("POST", "/api/session?PROLIFIC_PID=" + pid)
    assert status == 201, s
    tok = s["token"]
    _, t = call("GET", "/api/trial", tok)
    while not t["done"]:
        for c in t["clips"]:
            call("POST", "/api/event", tok, {"trial": t["index"], "position": c["position"], "type": "play"})
            call("POST", "/api/event", tok, {"trial": t["index"], "position": c["position"], "type": "ended"})
        if t["kind"] == "ranking":
            body = {"trial": t["index"], "order": [0, 1, 2, 3]}
        elif t["kind"] == "attention":
            req = t["required"]
            dim = req["dimension"] if not fail_checks else ("spc" if req["dimension"] != "spc" else "tmp")
            body = {"trial": t["index"], "dimension": dim, "direction": req["direction"]}
        else:
            body = {"trial": t["index"], "dimension": "spc", "direction": "increase"}
        status, r = call("POST", "/api/answer", tok, body)
        assert status == 200, r
        t = r["next"]
    return t
done = run("P-ONE", False)
assert done.get("completion_code") == "CLI42" and "ended" not in done, done
ended = run("P-TWO", True)
assert ended.get("ended") == "attention_failed" and "completion_code" not in ended, ended
print("driven")
PY
then ok; else bad "driving the API: $(cat "$T/drive.out")"; fi

# The export command gives the admin route's bytes (while the server runs: through its WAL).
python3 -c 'import sys, urllib.request
req = urllib.request.Request(sys.argv[1], headers={"Authorization": "Bearer adm"})
sys.stdout.buffer.write(urllib.request.urlopen(req).read())' "${url%/}/admin/export.csv" >"$T/route.csv"
if "$BIN" study export --db "$DB" --out "$T/export.csv" >"$T/export.out" 2>&1; then
  cmp -s "$T/route.csv" "$T/export.csv" && ok || bad "study export differs from /admin/export.csv"
  [[ $(wc -l <"$T/export.csv") -gt 10 ]] && ok || bad "study export: too few rows"
else
  bad "study export failed: $(cat "$T/export.out")"
fi
"$BIN" study export --db "$DB" >"$T/stdout.csv" 2>/dev/null && cmp -s "$T/stdout.csv" "$T/route.csv" &&
  ok || bad "study export to standard output differs"
echo "not a database" >"$T/notes.txt"
expect_error "export: missing database" "missing.sqlite: no such file" "$T/x.csv" \
  study export --db "$T/missing.sqlite" --out "$T/x.csv"
expect_error "export: not SQLite" "notes.txt: not a SQLite database" "$T/x.csv" \
  study export --db "$T/notes.txt" --out "$T/x.csv"
sqlite3 "$T/plain.sqlite" "CREATE TABLE x(a);"
expect_error "export: not a study database" "plain.sqlite: not a study database" "$T/x.csv" \
  study export --db "$T/plain.sqlite" --out "$T/x.csv"

kill -INT "$server"
wait "$server"
server=""
grep -q '^stopped' "$T/serve.out" && ok || bad "the server did not stop cleanly"
expect_error "another definition over the database" "was served with another study definition" \
  "$T/none" study serve --study "$T/other.xml" --db "$DB" --port 0 --quiet

# The analysis sees the failed check (participants.csv: attention_checks, attention_failed).
if "$BIN" analyze --db "$DB" --out "$T/report" --max-failed-checks 0 --include-incomplete \
  --bootstrap 0 >"$T/analyze.out" 2>&1; then
  python3 - "$T/report/participants.csv" "$DB" <<'PY' && ok || bad "analyze: the attention failure does not show"
import csv, sqlite3, sys
ext = dict(sqlite3.connect(sys.argv[2]).execute("SELECT id, external_id FROM participants"))
rows = {ext[r["participant_id"]]: r for r in csv.DictReader(open(sys.argv[1]))}
one, two = rows["P-ONE"], rows["P-TWO"]
assert (one["attention_checks"], one["attention_failed"], one["included"]) == ("2", "0", "TRUE"), one
assert (two["attention_checks"], two["attention_failed"], two["included"]) == ("1", "1", "FALSE"), two
assert "attention" in two["exclusion"], two
PY
else
  bad "analyze failed: $(cat "$T/analyze.out")"
fi
finish study_cli
