#!/usr/bin/env bash
# `gesturelab render` as a user runs it: an MP4 that ffprobe accepts (H.264 yuv420p 25 fps + AAC,
# index first), a still and a contact sheet; bad input exits non-zero with a clear message and
# leaves no file under the final name.
set -u
BIN="$1"
ROOT="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
# shellcheck source=common.sh
source "$(dirname "$0")/common.sh"
UTT="$ROOT/stimuli/data/utterances/fig2.apml"

if "$BIN" render "$UTT" --preset abrupt --out "$T/clip.mp4" --still "$T/still.png" \
     --contact-sheet "$T/sheet.png" --size 320x240; then
  ok
  probe=$(ffprobe -v error -show_entries stream=codec_type,codec_name,pix_fmt,avg_frame_rate,width,height \
          -of compact=p=0:nk=1 "$T/clip.mp4")
  grep -q '^h264|video|320|240|yuv420p|25/1$' <<<"$probe" && ok || bad "video stream: $probe"
  grep -q '^aac|audio|' <<<"$probe" && ok || bad "audio stream: $probe"
  # faststart: the moov box comes before mdat.
  moov=$(grep -abo moov "$T/clip.mp4" | head -1 | cut -d: -f1)
  mdat=$(grep -abo mdat "$T/clip.mp4" | head -1 | cut -d: -f1)
  [[ -n "$moov" && -n "$mdat" && "$moov" -lt "$mdat" ]] && ok || bad "moov at $moov, mdat at $mdat"
  for f in still.png sheet.png; do
    head -c 8 "$T/$f" | od -An -c | grep -q 'P   N   G' && ok || bad "$f is not a PNG"
  done
else
  bad "render failed on $UTT"
fi

# A clip's bytes are the inputs' alone: bound to one CPU (x264 would pick fewer threads by
# itself) the encoder writes the same file.
if command -v taskset >/dev/null && "$BIN" render "$UTT" --size 160x120 --out "$T/all_cpus.mp4" 2>"$T/stderr" &&
  taskset -c 0 "$BIN" render "$UTT" --size 160x120 --out "$T/one_cpu.mp4" 2>>"$T/stderr"; then
  cmp -s "$T/all_cpus.mp4" "$T/one_cpu.mp4" && ok || bad "the MP4 differs when bound to one CPU"
else
  bad "render for the CPU-affinity check failed: $(cat "$T/stderr")"
fi
rm -f "$T/all_cpus.mp4" "$T/one_cpu.mp4"

# Both GL backends give the same frames (flat colours, raw RGBA).
for gl in osmesa egl; do
  if ! "$BIN" render "$UTT" --flat --size 160x120 --gl "$gl" --raw "$T/$gl.rgba" 2>"$T/stderr"; then
    bad "--gl $gl failed: $(cat "$T/stderr")"
  fi
done
if [[ -s "$T/osmesa.rgba" ]] && cmp -s "$T/osmesa.rgba" "$T/egl.rgba"; then ok; else bad "--gl osmesa and --gl egl frames differ"; fi
rm -f "$T/osmesa.rgba" "$T/egl.rgba"

# --raw writes the frames instead of the MP4 (--help, docs/formats.md "Raw RGBA"): with --out as
# well, one of the two files asked for would not be written, so the pair is refused, in either
# order, before anything is written.
for order in "--raw $T/both.rgba --out $T/both.mp4" "--out $T/both.mp4 --raw $T/both.rgba"; do
  rm -f "$T/both.rgba"
  # shellcheck disable=SC2086
  expect_error "--raw with --out ($order)" "--raw.*--out.*not both" "$T/both.mp4" \
    render "$UTT" --flat --size 160x120 $order
  [[ ! -e "$T/both.rgba" ]] && ok || bad "--raw with --out ($order) wrote the raw file"
done
# What --raw does combine with: a still and a contact sheet, from the same frames.
if "$BIN" render "$UTT" --flat --size 160x120 --raw "$T/raw.rgba" --still "$T/raw.png" \
     --contact-sheet "$T/raw-sheet.png" 2>"$T/stderr"; then
  frames=$(( $(stat -c %s "$T/raw.rgba") / (160 * 120 * 4) ))
  [[ $frames -gt 0 && $(( frames * 160 * 120 * 4 )) -eq $(stat -c %s "$T/raw.rgba") ]] && ok ||
    bad "--raw with --still: $(stat -c %s "$T/raw.rgba") bytes is not whole 160x120 frames"
  for f in raw.png raw-sheet.png; do
    head -c 8 "$T/$f" | od -An -c | grep -q 'P   N   G' && ok || bad "--raw with --still: $f is not a PNG"
  done
else
  bad "--raw with --still and --contact-sheet failed: $(cat "$T/stderr")"
fi
rm -f "$T/raw.rgba"

printf '<performative type="announce">\n  <rheme> </rheme>\n</performative>\n' >"$T/empty.apml"
expect_error "odd width" "width" "$T/out.mp4" render "$UTT" --size 641x480 --out "$T/out.mp4"
expect_error "bad size syntax" "--size" "$T/out.mp4" render "$UTT" --size big --out "$T/out.mp4"
expect_error "fps 0" "fps" "$T/out.mp4" render "$UTT" --fps 0 --out "$T/out.mp4"
expect_error "crf 60" "crf" "$T/out.mp4" render "$UTT" --crf 60 --out "$T/out.mp4"
expect_error "unknown GL backend" "--gl.*bogus" "$T/out.mp4" render "$UTT" --gl bogus --out "$T/out.mp4"
expect_error "unwritable output" "nonexistent" "/nonexistent/dir/out.mp4" render "$UTT" --out /nonexistent/dir/out.mp4
expect_error "not mp4" "out.avi" "$T/out.avi" render "$UTT" --out "$T/out.avi"
expect_error "no words" "empty.apml" "$T/out.mp4" render "$T/empty.apml" --out "$T/out.mp4"
expect_error "spc out of range" "spc" "$T/out.mp4" render "$UTT" --spc 2 --out "$T/out.mp4"
finish "render cli"
