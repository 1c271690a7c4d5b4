#!/usr/bin/env bash
# Whole-command timing (target: at most 1.5x ffmpeg): `gesturelab render` (APML -> MP4: synthesis, flite, render,
# encode) against `ffmpeg` encoding the same raw RGBA frames with the same codec settings
# (libx264 veryfast crf 23 yuv420p, 640x480, 25 fps), alternated in one run; medians of RUNS.
# Targets: gesturelab >= 250 frames/s, wall time <= 1.5x ffmpeg's, peak memory < 300 MB.
# `gesturelab render --gl egl` (the EGL backend instead of the default's OSMesa) is timed too.
# Usage: render_vs_ffmpeg.sh GESTURELAB [UTTERANCE.apml] [RUNS]
set -euo pipefail
gl="$1"
root="$(cd "$(dirname "$0")/../.." && pwd)"
utt="${2:-$root/stimuli/data/utterances/gurley_brown.apml}"
runs="${3:-7}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

"$gl" render "$utt" --raw "$tmp/frames.rgba" >/dev/null
frames=$(( $(stat -c %s "$tmp/frames.rgba") / (640 * 480 * 4) ))

# "wall_seconds max_rss_kb" of one command.
measure() { /usr/bin/time -f "%e %M" -o "$tmp/t" "$@" >/dev/null 2>&1; cat "$tmp/t"; }

: >"$tmp/gl"; : >"$tmp/egl"; : >"$tmp/ff"
for _ in $(seq "$runs"); do
  measure "$gl" render "$utt" --out "$tmp/clip.mp4" >>"$tmp/gl"
  measure "$gl" render "$utt" --gl egl --out "$tmp/clip.mp4" >>"$tmp/egl"
  measure ffmpeg -nostdin -y -v error -f rawvideo -pix_fmt rgba -s 640x480 -r 25 \
    -i "$tmp/frames.rgba" -c:v libx264 -preset veryfast -crf 23 -pix_fmt yuv420p \
    "$tmp/ffmpeg.mp4" >>"$tmp/ff"
done
median() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
gl_wall=$(cut -d' ' -f1 "$tmp/gl" | median)
ff_wall=$(cut -d' ' -f1 "$tmp/ff" | median)
egl_wall=$(cut -d' ' -f1 "$tmp/egl" | median)
gl_rss=$(cut -d' ' -f2 "$tmp/gl" | sort -n | tail -1)
awk -v f="$frames" -v g="$gl_wall" -v e="$egl_wall" -v x="$ff_wall" -v m="$gl_rss" -v n="$runs" -v gs="$(tr '\n' ' ' <"$tmp/gl")" -v es="$(tr '\n' ' ' <"$tmp/egl")" -v fs="$(tr '\n' ' ' <"$tmp/ff")" 'BEGIN {
  printf "frames %d, %d runs each, alternated (wall s, max RSS kB per run)\n", f, n
  printf "  gesturelab render: %s\n  ... --gl egl:      %s\n  ffmpeg:            %s\n", gs, es, fs
  printf "gesturelab render  median %.2f s = %.0f frames/s (target >= 250)\n", g, f / g
  printf "  with --gl egl    median %.2f s = %.0f frames/s\n", e, f / e
  printf "ffmpeg (raw frames) median %.2f s\n", x
  printf "ratio %.2f (target <= 1.5)\n", g / x
  printf "peak RSS %.0f MB (target < 300)\n", m / 1024
}'
