# Shared by the outside-tool checks: sourced with the arguments BIN (the gesturelab executable)
# and ROOT (the source tree) and the npm packages the check needs; sets BIN, ROOT, HERE (this
# folder) and T (a scratch folder removed on exit), and stops when a package is not installed.
BIN="$1"
ROOT="$2"
shift 2
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
for package in "$@"; do
  if [[ ! -d "$HERE/node_modules/$package" ]]; then
    echo "$package is not installed in $HERE/node_modules: run ./lab setup" >&2
    exit 1
  fi
done
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
