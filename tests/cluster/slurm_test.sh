#!/usr/bin/env bash
# The documented cluster path on a real Slurm cluster: a one-node cluster on localhost (munged,
# slurmctld, slurmd; its configuration, state, spool and logs in a temporary folder, its ports
# free ones), docs/formats.md's Slurm scripts submitted as they stand there (taken from the
# document by their markers), then the merged set against a one-machine build of the same set.
#   slurm_test.sh BIN ROOT
# Exit status 77 (ctest: skipped, with the reason) only when slurm-wlm and munge cannot be
# installed (./lab setup-slurm).
set -u
t0=$EPOCHREALTIME
BIN="$(realpath "$1")"
ROOT="$(realpath "$2")"
SET="$ROOT/tests/cluster/cluster.xml"  # the set the test builds: see that file
SHARDS=4
WAIT_S=240  # the longest the jobs may take: the test fails after it, before ctest's timeout

if ! log=$("$ROOT/lab" setup-slurm 2>&1); then
  echo "SKIPPED: slurm-wlm and munge cannot be installed (./lab setup-slurm):"
  echo "$log" | tail -5 | sed 's/^/  /'
  exit 77
fi
echo "$log"

T="$(mktemp -d)"
# shellcheck source=../cli/common.sh
source "$(dirname "$0")/../cli/common.sh"
pids=()  # the daemons this test started, stopped on exit in reverse order

# Stops the jobs (their steps are not the daemons' children), then the daemons, by their ids.
cleanup() {
  if [[ -n "${SLURM_CONF:-}" && -f "$SLURM_CONF" ]] && ((${#pids[@]} > 1)); then
    scancel --quiet --user="$(id -un)" 2>/dev/null
    for _ in $(seq 50); do
      [[ -z "$(squeue -h -o %i 2>/dev/null)" ]] && break
      sleep 0.2
    done
  fi
  local i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill "${pids[i]}" 2>/dev/null
    for _ in $(seq 50); do
      kill -0 "${pids[i]}" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "${pids[i]}" 2>/dev/null
    wait "${pids[i]}" 2>/dev/null
  done
  rm -rf "$T"
}
trap cleanup EXIT
trap 'echo "slurm_test: interrupted"; exit 1' INT TERM

# What the daemons said, on a failure.
show_logs() {
  local f
  for f in "$T"/munge/munged.log "$T"/slurm/slurmctld.log "$T"/slurm/slurmd.log \
    "$T"/work/slurm-*.out; do
    [[ -f "$f" ]] && { echo "--- $f (end)"; tail -20 "$f"; }
  done
}
die() {
  bad "$*"
  show_logs
  finish slurm_test
  exit 1
}

# No Slurm settings of a surrounding job (the test may itself run in one).
while read -r v; do
  unset "$v"
done < <(env | sed -n 's/^\(S\(LURM\|BATCH\|ALLOC\)_[A-Z_]*\)=.*/\1/p')

# --- munged: its own key, socket, pid, seed and log ---------------------------------------------
# munged wants the socket's folders searchable by all and the key's private.
mkdir -p "$T/munge/key" "$T/munge/run" "$T/slurm/state" "$T/slurm/spool" "$T/work"
chmod 711 "$T" "$T/munge"
chmod 755 "$T/munge/run"
chmod 700 "$T/munge/key"
dd if=/dev/urandom of="$T/munge/key/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/key/munge.key"
SOCKET="$T/munge/run/munge.socket"
munged -F --key-file="$T/munge/key/munge.key" --socket="$SOCKET" --pid-file="$T/munge/munged.pid" \
  --seed-file="$T/munge/munged.seed" --log-file="$T/munge/munged.log" >"$T/munge/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  [[ -S "$SOCKET" ]] && break
  sleep 0.1
done
echo x | munge --socket="$SOCKET" | unmunge --socket="$SOCKET" >/dev/null 2>&1 ||
  die "munged does not answer on $SOCKET"

# --- slurmctld and slurmd: one node, localhost, free ports --------------------------------------
read -r CTLD_PORT SLURMD_PORT < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
# The node offers 8 CPUs whatever the machine has (config_overrides): the docs' script asks 4 per
# array task, so two shards run at once.
export SLURM_CONF="$T/slurm/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=gesturelab-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
StateSaveLocation=$T/slurm/state
SlurmdSpoolDir=$T/slurm/spool
SlurmctldPidFile=$T/slurm/slurmctld.pid
SlurmdPidFile=$T/slurm/slurmd.pid
SlurmctldLogFile=$T/slurm/slurmctld.log
SlurmdLogFile=$T/slurm/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SwitchType=switch/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
SlurmdParameters=config_overrides
NodeName=localhost NodeAddr=127.0.0.1 CPUs=8 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -c -f "$SLURM_CONF" >"$T/slurm/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" >"$T/slurm/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 150); do
  state=$(sinfo -h -n localhost -o %T 2>/dev/null)
  [[ "$state" == idle ]] && break
  sleep 0.2
done
[[ "$state" == idle ]] && ok || die "the node is not idle after 30 s (state '$state')"

# --- docs/formats.md's scripts, as they stand there ---------------------------------------------
# Each is the fenced block after its marker line.
extract() {
  awk -v marker="<!-- slurm-example: $1 -->" '
    $0 == marker { found = 1; next }
    found && /^```/ { if (inside) exit; inside = 1; next }
    inside { print }' "$ROOT/docs/formats.md"
}
for script in stimuli.sh merge.sh; do
  extract "$script" >"$T/work/$script"
  [[ -s "$T/work/$script" ]] || die "docs/formats.md has no '<!-- slurm-example: $script -->' block"
done
grep -q 'stimuli build' "$T/work/stimuli.sh" && grep -q 'stimuli merge' "$T/work/merge.sh" && ok ||
  bad "the extracted scripts do not build and merge: $(cat "$T/work/stimuli.sh" "$T/work/merge.sh")"

# gesturelab on the PATH, SET in the environment: sbatch passes both on to the jobs (the test's
# only inputs to the scripts). The array's size on sbatch's command line, as the docs say.
PATH="$(dirname "$BIN"):$PATH"
export PATH
export SET
cd "$T/work" || die "no work folder"
start=$EPOCHREALTIME
jobid=$(sbatch --parsable --array=1-$SHARDS stimuli.sh) || die "sbatch stimuli.sh failed"
merge_id=$(sbatch --parsable --dependency=afterok:"$jobid" merge.sh) || die "sbatch merge.sh failed"
# Until the queue is empty, or holds only jobs that can never start (the merge after a failed
# task: pending for DependencyNeverSatisfied, which the checks below report).
left=""
for _ in $(seq $((WAIT_S * 2))); do
  left=$(squeue -h -o '%i %r' 2>&1) || die "squeue failed: $left"
  left=$(echo "$left" | grep -v ' DependencyNeverSatisfied$')
  [[ -z "$left" ]] && break
  sleep 0.5
done
[[ -z "$left" ]] || die "jobs still queued or running after $WAIT_S s: $(squeue 2>&1)"
cluster_s=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { print b - a }')

# Every array task and the merge completed with exit code 0 (slurmctld keeps finished jobs for
# MinJobAge, 300 s, which is long enough: no accounting database is needed).
# One line per job: id, array task (- for none), name, state, exit code.
states=$(scontrol -o show job | awk '{
  delete f
  for (i = 1; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] }
  task = "ArrayTaskId" in f ? f["ArrayTaskId"] : "-"
  print f["JobId"], task, f["JobName"], f["JobState"], f["ExitCode"]
}' | sort -n)
echo "$states" | sed 's/^/  job /'
n_ok=$(echo "$states" | grep -c -E "^[0-9]+ [0-9]+ stimuli COMPLETED 0:0$")
[[ "$n_ok" == "$SHARDS" ]] && ok || die "$n_ok of $SHARDS array tasks completed with exit code 0"
echo "$states" | grep -q "^$merge_id - stimuli-merge COMPLETED 0:0$" && ok ||
  die "the merge job $merge_id did not complete with exit code 0"
cat slurm-*.out | sed 's/^/  /'
for k in $(seq "$SHARDS"); do
  grep -q "\"shard\": \"$k/$SHARDS\"" "shards/$k/manifest.json" 2>/dev/null && ok ||
    bad "shards/$k has no manifest of shard $k/$SHARDS"
done
"$BIN" stimuli check set >"$T/out" 2>&1 && ok || bad "check of the merged set: $(cat "$T/out")"

# --- the same set on one machine, outside Slurm ---------------------------------------------------
start=$EPOCHREALTIME
"$BIN" stimuli build "$SET" --out single -q >"$T/out" 2>&1 ||
  die "one-machine build failed: $(cat "$T/out")"
single_s=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { print b - a }')

# What identifies the set and every file must be equal: the set's name, set_hash (every id, input
# hash and member list), the program version, the threshold and video settings; per clip and
# composite its path, input_hash (the content hash of its inputs) and sha256, and a clip's still
# and still_sha256; the pairs (with their measured differences) and ranking groups. The SHA-256s
# are equal on any machine too: the encoder fixes x264's thread count (render::kX264Threads),
# which the bytes depend on, whatever CPUs a task is given. The merged
# manifest has no "shard". Then the docs' claim itself: the folders are equal byte for byte, the
# state file aside.
python3 - set/manifest.json single/manifest.json <<'PY' && ok ||
  bad "the merged set's manifest differs from the one-machine build's"
import json, sys
merged, single = (json.load(open(p)) for p in sys.argv[1:3])
problems = []
if "shard" in merged:
    problems.append("the merged manifest has a shard: %r" % merged["shard"])
for key in ("set", "set_hash", "program", "min_difference_px", "video"):
    if merged.get(key) != single.get(key):
        problems.append("%s: %r (merged) != %r (one machine)" %
                        (key, merged.get(key), single.get(key)))
fields = {"clips": ("path", "input_hash", "sha256", "still", "still_sha256"),
          "composites": ("path", "input_hash", "sha256")}
for kind, keys in fields.items():
    a = {e["id"]: e for e in merged[kind]}
    b = {e["id"]: e for e in single[kind]}
    if a.keys() != b.keys():
        problems.append("%s: ids %s (merged) != %s" % (kind, sorted(a), sorted(b)))
    for i in sorted(a.keys() & b.keys()):
        for k in keys:
            if a[i].get(k) != b[i].get(k):
                problems.append("%s %s: %s %r != %r" % (kind, i, k, a[i].get(k), b[i].get(k)))
for kind in ("pairs", "rankings"):
    if merged[kind] != single[kind]:
        problems.append("%s differ" % kind)
if merged != single and not problems:
    problems.append("the manifests differ elsewhere")
print("manifests: %d clip(s), %d composite(s), %d pair(s), %d ranking group(s); set_hash %s" %
      (len(merged["clips"]), len(merged["composites"]), len(merged["pairs"]),
       len(merged["rankings"]), merged["set_hash"][:16]))
for p in problems:
    print("  " + p)
sys.exit(1 if problems else 0)
PY
if diff -r -x .stimuli-state.json set single >"$T/diff" 2>&1; then
  ok
else
  bad "the merged folder differs from the one-machine build: $(head -5 "$T/diff")"
fi

total_s=$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { print b - a }')
printf 'slurm_test: %d shards and the merge on Slurm %.1f s, ' "$SHARDS" "$cluster_s"
printf 'the one-machine build %.1f s; %.1f s in all\n' "$single_s" "$total_s"
((fails > 0)) && show_logs
finish slurm_test
