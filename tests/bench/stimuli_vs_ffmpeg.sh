#!/usr/bin/env bash
# Whole-set timing of `gesturelab stimuli build` (targets: a cold build of the built-in set
# paper.xml under 4 minutes on the reference 2-core machine and within 1.3x the time ffmpeg
# takes to encode the same output frames alone; a no-op rebuild under 2 s).
#
# 1. Cold build of SET into an empty folder (default -j: the number of cores), timed.
# 2. No-op rebuild of the same folder, timed (nothing may change).
# 3. ffmpeg alone: every output video of the build (clips and composites) is decoded to raw
#    RGBA frames in a scratch folder (not timed), then `ffmpeg -f rawvideo ... -c:v libx264
#    -preset P -crf C -pix_fmt yuv420p` encodes exactly those frames at the set's settings (one
#    file at a time, x264's own threads on every core) and its wall times are summed. The frames
#    are the decoded ones, not the builder's before encoding: the same count and size, so the
#    same work for the encoder.
# Usage: stimuli_vs_ffmpeg.sh GESTURELAB [SET] [RUNS]   (SET default: paper; RUNS of the cold
# build, default 1; the median is reported)
set -euo pipefail
gl="$1"
set_arg="${2:-paper}"
runs="${3:-1}"
tmp="$(mktemp -d)"
scratch="$(mktemp -d -p /dev/shm 2>/dev/null || mktemp -d)"
trap 'rm -rf "$tmp" "$scratch"' EXIT

measure() { /usr/bin/time -f "%e %U %S" -o "$tmp/t" "$@" >/dev/null 2>"$tmp/err" || { cat "$tmp/err" >&2; exit 1; }; cat "$tmp/t"; }
median() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

: >"$tmp/cold"
for _ in $(seq "$runs"); do
  rm -rf "$tmp/set"
  measure "$gl" stimuli build "$set_arg" --out "$tmp/set" -q >>"$tmp/cold"
done
find "$tmp/set" -type f -printf '%p %T@\n' | sort >"$tmp/before"
measure "$gl" stimuli build "$set_arg" --out "$tmp/set" -q >"$tmp/noop"
find "$tmp/set" -type f -printf '%p %T@\n' | sort >"$tmp/after"
cmp -s "$tmp/before" "$tmp/after" || { echo "the no-op rebuild changed files" >&2; exit 1; }

# The set's video settings, from the manifest.
read -r crf preset < <(python3 - "$tmp/set/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
print(m["video"]["crf"], m["video"]["x264_preset"])
PY
)
frames=0
ff_total=0
while read -r rel; do
  f="$tmp/set/$rel"
  read -r w h fps < <(ffprobe -v error -select_streams v:0 -show_entries stream=width,height,r_frame_rate \
    -of csv=p=0 "$f" | awk -F, '{split($3, r, "/"); print $1, $2, r[1] / r[2]}')
  ffmpeg -nostdin -v error -y -i "$f" -f rawvideo -pix_fmt rgba "$scratch/frames.rgba"
  n=$(( $(stat -c %s "$scratch/frames.rgba") / (w * h * 4) ))
  frames=$((frames + n))
  t=$(measure ffmpeg -nostdin -y -v error -f rawvideo -pix_fmt rgba -s "${w}x${h}" -r "$fps" \
    -i "$scratch/frames.rgba" -c:v libx264 -preset "$preset" -crf "$crf" -pix_fmt yuv420p \
    "$scratch/out.mp4" | cut -d' ' -f1)
  ff_total=$(awk -v a="$ff_total" -v b="$t" 'BEGIN {print a + b}')
  rm -f "$scratch/frames.rgba" "$scratch/out.mp4"
done < <(python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); [print(p) for p in sorted({e["path"] for e in m["clips"] + m["composites"]})]' "$tmp/set/manifest.json")

cold=$(cut -d' ' -f1 "$tmp/cold" | median)
cpu=$(awk '{print $2 + $3}' "$tmp/cold" | median)
noop=$(cut -d' ' -f1 "$tmp/noop")
files=$(python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); print(len({e["path"] for e in m["clips"] + m["composites"]}))' "$tmp/set/manifest.json")
awk -v c="$cold" -v u="$cpu" -v n="$noop" -v x="$ff_total" -v f="$frames" -v k="$files" -v s="$set_arg" -v r="$runs" -v cores="$(nproc)" 'BEGIN {
  printf "stimuli build %s: %d videos, %d output frames, %d core(s)\n", s, k, f, cores
  printf "cold build   median of %d: %.1f s wall (user+sys %.1f s, %.2f cores busy) = %.0f output frames/s (target < 240 s)\n", r, c, u, u / c, f / c
  printf "no-op build  %.2f s (target < 2 s)\n", n
  printf "ffmpeg alone %.1f s (libx264 on the same frames, one file at a time)\n", x
  printf "ratio        %.2f (target <= 1.3)\n", c / x
}'
