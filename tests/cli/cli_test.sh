#!/usr/bin/env bash
# The command line's view: every subcommand has --help; synth writes what it is asked for; bad
# input exits non-zero, names the file (and line), and writes no output file.
set -u
BIN="$1"
ROOT="$2"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
# shellcheck source=common.sh
source "$(dirname "$0")/common.sh"

# --help everywhere.
for sub in "" synth features compare render demo; do
  if $BIN $sub --help >"$T/help" 2>&1 && grep -q -i "usage" "$T/help"; then ok; else bad "--help for '$sub'"; fi
done

UTT="$ROOT/stimuli/data/utterances/fig2.apml"
# synth writes JSON, BVH, BAP and WAV.
if $BIN synth "$UTT" --preset abrupt:0.5 --out "$T/a.json" --out "$T/a.bvh" --out "$T/a.bap" --wav "$T/a.wav"; then
  for f in a.json a.bvh a.bap a.wav; do [[ -s "$T/$f" ]] && ok || bad "synth did not write $f"; done
  head -c 4 "$T/a.wav" | grep -q RIFF && ok || bad "a.wav is not RIFF"
  grep -q '^HIERARCHY' "$T/a.bvh" && ok || bad "a.bvh has no HIERARCHY"
else
  bad "synth failed on $UTT"
fi
# features on the JSON and on the APML agree on the gesture count.
g1=$($BIN features "$T/a.json" --csv | awk -F, '$1=="gesture_count"{print $2}')
g2=$($BIN features "$UTT" --preset abrupt:0.5 --csv | awk -F, '$1=="gesture_count"{print $2}')
[[ -n "$g1" && "$g1" == "$g2" ]] && ok || bad "features: json says '$g1', apml says '$g2'"

# compare: a file with itself differs by 0; two settings of one utterance agree with the same
# settings written to files first.
if $BIN compare "$T/a.json" "$T/a.json" --csv >"$T/self.csv"; then
  mean=$(awk -F, 'NR==2{print $8}' "$T/self.csv")
  head -1 "$T/self.csv" | cut -d, -f8 | grep -qx mean_px && ok || bad "compare --csv: column 8 is not mean_px"
  [[ "$mean" == "0" ]] && ok || bad "compare of a file with itself: mean_px '$mean'"
else
  bad "compare of a file with itself failed"
fi
$BIN compare "$T/a.json" "$T/a.json" | grep -q "640x480 px" && ok || bad "compare does not state the resolution"
$BIN synth "$UTT" --spc 1 --out "$T/spc.json" && $BIN synth "$UTT" --out "$T/neutral.json" || bad "synth for compare"
f=$($BIN compare "$T/neutral.json" "$T/spc.json" --csv | awk -F, 'NR==2{print $8}')
s=$($BIN compare "$UTT" --a neutral --b spc=1 --csv | awk -F, 'NR==2{print $8}')
[[ -n "$f" && "$f" == "$s" && "$f" != "0" ]] && ok || bad "compare: files say '$f', settings say '$s'"
# --sweep: one row per dimension and value (oac 0.2 and 1, the others -1 and 1).
if $BIN compare "$UTT" --sweep --csv --size 320x240 >"$T/sweep.csv"; then
  [[ $(wc -l <"$T/sweep.csv") -eq 13 ]] && ok || bad "compare --sweep: $(wc -l <"$T/sweep.csv") lines, expected 13"
  for dv in oac,0.2 oac,1 spc,-1 spc,1 tmp,-1 tmp,1 flt,-1 flt,1 pwr,-1 pwr,1 rep,-1 rep,1; do
    grep -q "^fig2,$dv,320,240," "$T/sweep.csv" && ok || bad "compare --sweep: no row fig2,$dv"
  done
else
  bad "compare --sweep failed"
fi
$BIN compare "$UTT" --sweep | grep -c "^fig2 " | grep -qx 12 && ok || bad "compare --sweep table: not 12 rows"
$BIN synth "$UTT" --fps 30 --out "$T/fps30.json" || bad "synth --fps 30"

printf '<performative type="announce">\n  <rheme>Hello\n    <emphasis intensity="0.4">you\n  </rheme>\n</performative>\n' >"$T/broken.apml"
printf '<performative type="announce">\n  <emphasis intensity="2">you</emphasis>\n</performative>\n' >"$T/range.apml"
printf '<performative>\n  <shout>hey</shout>\n</performative>\n' >"$T/unknown.apml"
printf '<agent>\n  <spatial horiz="banana"/>\n</agent>\n' >"$T/agent.xml"

expect_error "missing utterance" "nothere.apml" "$T/out.json" synth "$T/nothere.apml" --out "$T/out.json"
expect_error "malformed APML" "broken.apml:[0-9]+" "$T/out.json" synth "$T/broken.apml" --out "$T/out.json"
expect_error "intensity out of range" "range.apml:2" "$T/out.json" synth "$T/range.apml" --out "$T/out.json"
expect_error "unknown element" "unknown.apml:2" "$T/out.json" synth "$T/unknown.apml" --out "$T/out.json"
expect_error "spc out of range" "spc" "$T/out.json" synth "$UTT" --spc 1.5 --out "$T/out.json"
expect_error "oac out of range" "oac" "$T/out.json" synth "$UTT" --oac -0.1 --out "$T/out.json"
expect_error "unknown preset" "nosuch" "$T/out.json" synth "$UTT" --preset nosuch --out "$T/out.json"
expect_error "bad agent" "agent.xml:2" "$T/out.json" synth "$UTT" --agent "$T/agent.xml" --out "$T/out.json"
expect_error "bad extension" "out.txt" "$T/out.txt" synth "$UTT" --out "$T/out.txt"
expect_error "missing output dir" "nodir" "$T/nodir/out.json" synth "$UTT" --out "$T/nodir/out.json"
expect_error "missing animation" "gone.json" "$T/out.json" features "$T/gone.json"
expect_error "compare: missing file" "gone.json" "$T/out" compare "$T/a.json" "$T/gone.json"
expect_error "compare: different fps" "25 fps.*30 fps" "$T/out" compare "$T/a.json" "$T/fps30.json"
expect_error "compare: bad setting key" "--b 'spc=1,speed=2'.*unknown key 'speed'" "$T/out" compare "$UTT" --b spc=1,speed=2
expect_error "compare: value out of range" "--a 'pwr=3'.*pwr.*outside" "$T/out" compare "$UTT" --a pwr=3
expect_error "compare: unknown preset" "--a 'preset=nosuch'.*nosuch" "$T/out" compare "$UTT" --a preset=nosuch
expect_error "compare: --a on files" "--a" "$T/out" compare "$T/a.json" "$T/a.json" --a spc=1
expect_error "unknown model" "--model: unknown expressivity model \"literal\".*paper2005, gesturelab" "$T/out.json" synth "$UTT" --model literal --out "$T/out.json"
printf '<agent model="greta"/>\n' >"$T/agent_model.xml"
expect_error "agent model" "agent_model.xml:1:[0-9]+: <agent> model: unknown" "$T/out.json" synth "$UTT" --agent "$T/agent_model.xml" --out "$T/out.json"
expect_error "features: options on a file" "features of an animation file" "$T/out" features "$T/a.json" --pwr 1
expect_error "features: model on a file" "features of an animation file" "$T/out" features "$T/a.json" --model paper2005
expect_error "compare: --model on files" "--model" "$T/out" compare "$T/a.json" "$T/a.json" --model paper2005
expect_error "compare: --signatures with --b" "--signatures" "$T/out" compare "$UTT" --signatures --b spc=1
# The model is recorded in the JSON, and changes the animation.
$BIN synth "$UTT" --model paper2005 --out "$T/p.json" && grep -q '"model":"paper2005"' "$T/p.json" && ok || bad "synth --model paper2005: no \"model\":\"paper2005\" in the JSON"
$BIN synth "$UTT" --out "$T/g.json" && grep -q '"model":"gesturelab"' "$T/g.json" && ok || bad "synth: the default model is not gesturelab in the JSON"
[[ $($BIN compare "$T/p.json" "$T/g.json" --csv | awk -F, 'NR==2{print ($8 > 0)}') == 1 ]] && ok || bad "the two models give the same animation"
# --signatures: a matrix per utterance, the CSV's rows (neutral + 12) and its columns.
rows=$($BIN compare "$UTT" --signatures --csv | awk -F, 'NR>1 && NF==12' | wc -l)
[[ "$rows" == 13 ]] && ok || bad "compare --signatures --csv: $rows rows of 12 fields, expected 13"
$BIN compare "$UTT" --signatures --model paper2005 | grep -q "model paper2005" && ok || bad "compare --signatures --model paper2005 does not name the model"
# --observer: the camera observer's cue changes per end (12 ends x 6 cues in the CSV), with the
# extent's own cue moving with spc's sign, and an expected-answers table whose rows sum to 100 %.
expect_error "compare: --observer with --b" "--observer" "$T/out" compare "$UTT" --observer --b spc=1
$BIN compare "$UTT" --observer --size 320x240 --csv >"$T/observer.csv"
rows=$(awk -F, 'NR>1 && NF==8' "$T/observer.csv" | wc -l)
[[ "$rows" == 72 ]] && ok || bad "compare --observer --csv: $rows rows of 8 fields, expected 72"
awk -F, '$3=="spc" && $5=="spc" {if ($4 == 1 && $8 > 0) up=1; if ($4 == -1 && $8 < 0) down=1} END {exit !(up && down)}' "$T/observer.csv" && ok || bad "compare --observer: the extent cue does not follow spc's sign"
$BIN compare "$UTT" --observer --size 320x240 >"$T/observer.txt"
awk '/^Expected answers/ {on=1; next} on && $1 ~ /^(oac|spc|tmp|flt|pwr|rep)$/ {n++; s=0; for (i=2; i<=7; i++) {v=$i; sub(/\*/, "", v); s+=v} if (s < 99.5 || s > 100.5) bad_row=1} END {exit !(n == 6 && !bad_row)}' "$T/observer.txt" && ok || bad "compare --observer: the expected answers are not 6 rows summing to 100 %"
# A failed compare prints nothing on standard output.
$BIN compare "$UTT" --sweep --b spc=1 >"$T/stdout" 2>/dev/null; [[ $? -eq 1 && ! -s "$T/stdout" ]] && ok || bad "compare: a failed --sweep printed output or did not exit 1"
finish cli
