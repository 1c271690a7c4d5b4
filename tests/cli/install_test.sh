#!/usr/bin/env bash
# An installed gesturelab finds its data relative to itself: `cmake --install` into a prefix,
# the prefix moved elsewhere, run from another directory with GESTURELAB_DATA unset. --data and
# GESTURELAB_DATA override that (cli/data_lookup.h); a directory without the data is an error
# naming it. `cpack -G DEB` packages the same layout under /usr.
#   install_test.sh BUILD_BINARY BUILD_DIR
set -u
BIN="$1"
BUILD="$2"
T="$(cd "$(mktemp -d)" && pwd -P)"  # physical path: /proc/self/exe resolves links
trap 'rm -rf "$T"' EXIT
# shellcheck source=common.sh
source "$(dirname "$0")/common.sh"
unset GESTURELAB_DATA

if ! cmake --install "$BUILD" --prefix "$T/a" >"$T/install.log" 2>&1; then
  cat "$T/install.log"
  bad "cmake --install failed"
  finish install
  exit 1
fi
mv "$T/a" "$T/b"
P="$T/b"
DATA="$P/share/gesturelab"
mkdir "$T/elsewhere"
cd "$T/elsewhere" || exit 1

# The install holds exactly the executable, the data and the documents.
others=$(cd "$P" && find . -type f | grep -v -E '^\./(bin/gesturelab|share/gesturelab/.+|share/doc/gesturelab/.+)$')
[[ -z "$others" ]] && ok || bad "unexpected installed files: $others"
for f in lexicon/functions.xml lexicon/beat.gesture presets.xml agents/default.xml \
         utterances/fig2.apml utterances/gurley_brown.apml utterances/short_offer.apml; do
  [[ -f "$DATA/$f" && ! -L "$DATA/$f" ]] && ok || bad "not installed as a file: share/gesturelab/$f"
done

# --version names the moved data directory and where it was found. (Standard output only: under
# the sanitizers, LeakSanitizer's summary goes to standard error.)
if "$P/bin/gesturelab" --version >"$T/version" 2>"$T/version.err"; then
  head -1 "$T/version" | grep -q -E '^gesturelab [0-9]+\.[0-9]+\.[0-9]+$' && ok ||
    bad "--version first line: $(head -1 "$T/version")"
  grep -q -x -F "data: $DATA (from the executable's location)" "$T/version" && ok ||
    bad "--version data line: $(cat "$T/version")"
  # ... and the GL backend that --gl auto takes, then what each backend is here.
  grep -q -x -E 'GL backend auto: (osmesa|egl)' "$T/version" && ok ||
    bad "--version GL line: $(cat "$T/version")"
  grep -q -E '^  osmesa: (OSMesa: |unavailable)' "$T/version" && grep -q -E '^  egl: (EGL |unavailable)' "$T/version" && ok ||
    bad "--version backend lines: $(cat "$T/version")"
else
  bad "--version failed: $(cat "$T/version" "$T/version.err")"
fi

# synth of the installed utterance works and equals the build tree's output.
UTT="$DATA/utterances/fig2.apml"
if "$P/bin/gesturelab" synth "$UTT" --preset abrupt --out "$T/inst.json" --out "$T/inst.bvh"; then
  "$BIN" synth "$UTT" --preset abrupt --out "$T/build.json" --out "$T/build.bvh"
  cmp -s "$T/inst.json" "$T/build.json" && ok || bad "installed JSON differs from the build tree's"
  cmp -s "$T/inst.bvh" "$T/build.bvh" && ok || bad "installed BVH differs from the build tree's"
else
  bad "installed synth failed"
fi

# render of it to an MP4 that ffprobe accepts.
if "$P/bin/gesturelab" render "$UTT" --out "$T/inst.mp4" --size 160x120 &&
   ffprobe -v error -show_entries stream=codec_name -of csv=p=0 "$T/inst.mp4" >"$T/probe"; then
  grep -q -x h264 "$T/probe" && grep -q -x aac "$T/probe" && ok || bad "ffprobe: $(cat "$T/probe")"
else
  bad "installed render to MP4 failed"
fi

# A copy of the data with one more preset: --data (before or after the subcommand) and
# GESTURELAB_DATA use it; the installed data does not have it.
cp -r "$DATA" "$T/mod"
sed -i 's|</presets>|  <preset name="install_test" description="only in the copy"><spc>1</spc></preset>\n</presets>|' \
  "$T/mod/presets.xml"
if "$P/bin/gesturelab" --data "$T/mod" synth "$UTT" --preset install_test --out "$T/mod1.json" &&
   "$P/bin/gesturelab" synth "$UTT" --data "$T/mod" --preset install_test --out "$T/mod2.json" &&
   GESTURELAB_DATA="$T/mod" "$P/bin/gesturelab" synth "$UTT" --preset install_test --out "$T/mod3.json"; then
  cmp -s "$T/mod1.json" "$T/mod2.json" && cmp -s "$T/mod1.json" "$T/mod3.json" && ok ||
    bad "--data before/after the subcommand and GESTURELAB_DATA disagree"
  "$P/bin/gesturelab" synth "$UTT" --spc 1 --out "$T/spc1.json"
  cmp -s "$T/mod1.json" "$T/spc1.json" && ok || bad "the copy's preset (spc 1) was not applied"
else
  bad "the modified data copy was not used"
fi
expect_error "preset only in the copy" "install_test" "$T/x.json" synth "$UTT" --preset install_test --out "$T/x.json"
# --data wins over GESTURELAB_DATA.
GESTURELAB_DATA="$T/nowhere" "$P/bin/gesturelab" --version --data "$T/mod" >"$T/version" 2>&1
grep -q -x -F "data: $T/mod (from --data)" "$T/version" && ok || bad "--data over GESTURELAB_DATA: $(cat "$T/version")"
GESTURELAB_DATA="$T/mod" "$P/bin/gesturelab" --version >"$T/version" 2>&1
grep -q -x -F "data: $T/mod (from GESTURELAB_DATA)" "$T/version" && ok || bad "GESTURELAB_DATA: $(cat "$T/version")"

# A directory without the data is an error naming it and its source; no output is written.
mkdir "$T/empty"
BIN="$P/bin/gesturelab"
expect_error "--data empty dir" "$T/empty.*--data.*presets.xml" "$T/x.json" synth "$UTT" --data "$T/empty" --out "$T/x.json"
GESTURELAB_DATA="$T/empty" expect_error "GESTURELAB_DATA empty dir" "$T/empty.*GESTURELAB_DATA" "$T/x.json" synth "$UTT" --out "$T/x.json"
expect_error "render --data empty dir" "$T/empty.*--data" "$T/x.mp4" render "$UTT" --data "$T/empty" --out "$T/x.mp4"
# An executable with no data next to it lists the places it looked.
mkdir -p "$T/lone/bin" && cp "$P/bin/gesturelab" "$T/lone/bin/"
BIN="$T/lone/bin/gesturelab"
expect_error "no data anywhere" "$T/lone/share/gesturelab.*$T/lone/bin/share/gesturelab" "$T/x.json" synth "$UTT" --out "$T/x.json"

# The Debian package: /usr/bin/gesturelab, /usr/share/gesturelab/..., Depends with the libraries
# (dpkg-shlibdeps, plus those opened at run time) and the label font.
if command -v dpkg-deb >/dev/null && (cd "$BUILD" && cpack -G DEB -B "$T/pkg" >"$T/cpack.log" 2>&1); then
  deb=$(ls "$T"/pkg/gesturelab_*.deb 2>/dev/null | head -1)
  if [[ -n "$deb" ]]; then
    dpkg-deb -c "$deb" | awk '{print $6}' >"$T/contents"
    for f in ./usr/bin/gesturelab ./usr/share/gesturelab/presets.xml ./usr/share/gesturelab/lexicon/functions.xml \
             ./usr/share/gesturelab/agents/default.xml ./usr/share/gesturelab/utterances/fig2.apml; do
      grep -q -x -F "$f" "$T/contents" && ok || bad "the package lacks $f"
    done
    depends=$(dpkg-deb -f "$deb" Depends)
    # libosmesa6 and libavcodec are opened at run time (dlopen): named explicitly, not by shlibdeps.
    grep -q fonts-dejavu-core <<<"$depends" && grep -q libavcodec <<<"$depends" &&
      grep -q libosmesa <<<"$depends" && grep -q libswresample <<<"$depends" && ok ||
      bad "package Depends: $depends"
  else
    bad "cpack wrote no gesturelab_*.deb: $(cat "$T/cpack.log")"
  fi
else
  bad "cpack -G DEB failed: $(cat "$T/cpack.log" 2>/dev/null)"
fi
finish install
