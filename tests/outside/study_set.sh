# Shared by the study's browser checks (sourced after common.sh): a tiny stimulus set of real MP4s
# in $T/set — ffmpeg's testsrc, 64x48 (4:3; the ranking group's strong, slight and inconsistent
# clips 64x36, 16:9), 0.6 s, each clip a different hue — with a neutral clip, two
# spc and two tmp modifications and an abrupt ranking group (strong, slight, inconsistent), and
# its manifest.json (docs/formats.md section 14).
mkdir -p "$T/set/clips"
clips=(u-neutral:neutral:: u-spc-increase:modified:spc:increase u-spc-decrease:modified:spc:decrease
       u-tmp-increase:modified:tmp:increase u-tmp-decrease:modified:tmp:decrease
       u-abrupt-strong:strong:: u-abrupt-slight:slight:: u-abrupt-inconsistent:inconsistent::)
entries=()
i=0
for c in "${clips[@]}"; do
  IFS=: read -r id role dim dir <<<"$c"
  # The ranking group's own clips are 16:9, the rest 4:3: the pages must follow each clip's ratio.
  size=64x48
  [[ "$id" == u-abrupt-* ]] && size=64x36
  ffmpeg -v error -f lavfi -i "testsrc=size=$size:rate=25:duration=0.6" -vf "hue=h=$((i * 40))" \
    -c:v libx264 -pix_fmt yuv420p -movflags +faststart -y "$T/set/clips/$id.mp4"
  sha=$(sha256sum "$T/set/clips/$id.mp4" | cut -d' ' -f1)
  j() { [[ -n "$1" ]] && echo "\"$1\"" || echo null; }
  intent=null
  [[ "$role" == strong || "$role" == slight || "$role" == inconsistent ]] && intent='"abrupt"'
  entries+=("{\"id\":\"$id\",\"path\":\"clips/$id.mp4\",\"sha256\":\"$sha\",\"duration\":0.6,\"utterance\":\"u\",\"expressivity\":{\"oac\":0.5,\"spc\":0,\"tmp\":0,\"flt\":0,\"pwr\":0,\"rep\":0},\"role\":\"$role\",\"dimension\":$(j "$dim"),\"direction\":$(j "$dir"),\"intent\":$intent}")
  i=$((i + 1))
done
(IFS=,; echo "{\"version\":1,\"clips\":[${entries[*]}],\"composites\":[]}") >"$T/set/manifest.json"

source "$ROOT/tests/served_url.sh"
