# Sourced by the command-line tests: placeholder_set DIR [MODEL...] writes a stimulus set of the
# paper set's design (stimuli/sets/paper.xml: its utterances, every dimension in both
# directions, the three intents' strong, slight and inconsistent clips) as a manifest.json
# (docs/formats.md section 14) over files of a few placeholder bytes, without rendering: what
# `gesturelab study simulate --observer paper` and `study serve` read of a set is its manifest.
# With MODELs the clips are made once per model (ids MODEL-..., "model" recorded), as
# stimuli/sets/paper-models.xml's are. PSET_UTTERANCES, PSET_DIMENSIONS and PSET_INTENTS
# (space-separated; empty: none) change the design.
placeholder_set() {
  local dir="$1"
  shift
  local models=("$@")
  [[ ${#models[@]} -eq 0 ]] && models=("")
  local utterances=(${PSET_UTTERANCES-gurley_brown weekend small_box})
  local dimensions=(${PSET_DIMENSIONS-oac spc tmp flt pwr rep})
  local intents=(${PSET_INTENTS-abrupt vigorous sluggish})
  mkdir -p "$dir/clips"
  local entries=() m u d dir_ i role
  # clip ID UTTERANCE ROLE DIMENSION DIRECTION INTENT MODEL ("" for null)
  clip() {
    local id="$1" q
    printf 'placeholder %s\n' "$id" >"$dir/clips/$id.mp4"
    q() { [[ -n "$1" ]] && printf '"%s"' "$1" || printf null; }
    local entry
    entry="{\"id\":\"$id\",\"path\":\"clips/$id.mp4\",\"sha256\":\"$(sha256sum "$dir/clips/$id.mp4" | cut -d' ' -f1)\""
    entry+=",\"duration\":2.0,\"utterance\":\"$2\",\"expressivity\":{\"oac\":0.5,\"spc\":0,\"tmp\":0,\"flt\":0,\"pwr\":0,\"rep\":0}"
    entry+=",\"role\":\"$3\",\"dimension\":$(q "$4"),\"direction\":$(q "$5"),\"intent\":$(q "$6")"
    [[ -n "$7" ]] && entry+=",\"model\":\"$7\""
    entries+=("$entry}")
  }
  for m in "${models[@]}"; do
    local prefix=""
    [[ -n "$m" ]] && prefix="$m-"
    for u in "${utterances[@]}"; do
      clip "$prefix$u-neutral" "$u" neutral "" "" "" "$m"
      for d in "${dimensions[@]}"; do
        for dir_ in increase decrease; do
          clip "$prefix$u-$d-$dir_" "$u" modified "$d" "$dir_" "" "$m"
        done
      done
      for i in "${intents[@]}"; do
        for role in strong slight inconsistent; do
          clip "$prefix$u-$i-$role" "$u" "$role" "" "" "$i" "$m"
        done
      done
    done
  done
  (IFS=,; echo "{\"version\":1,\"clips\":[${entries[*]}],\"composites\":[]}") >"$dir/manifest.json"
}
