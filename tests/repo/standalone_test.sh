#!/usr/bin/env bash
# The repository stands on its own: no tracked file refers to anything outside it (a sibling
# folder of the checkout, a design document that is not in docs/) or to the numbers of an issue
# tracker a reader of the clone cannot see. Comments say the rule or the target itself.
#   standalone_test.sh SOURCE_DIR
set -euo pipefail
cd "${1:?usage: standalone_test.sh SOURCE_DIR}"

# The patterns are assembled from pieces so that this file does not match itself.
outside='\.\./'"shared"
design='DESIGN'"\.md"
issue_no='\b[Ii]ssues?[ -]#?[0-9]+|\(#[0-9]+\)|\btask[ -]#?[0-9]+\b'

if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -d '' files < <(git ls-files -z)
else
  mapfile -d '' files < <(find . -path ./.git -prune -o -path '*/node_modules' -prune -o \
                            -path './build*' -prune -o -type f -print0)
fi
((${#files[@]} > 0)) || { echo "standalone_test: no files found" >&2; exit 1; }

status=0
for pattern in "$outside" "$design" "$issue_no"; do
  if hits=$(printf '%s\0' "${files[@]}" | xargs -0 grep -I -n -E -- "$pattern" 2>/dev/null); then
    echo "standalone_test: files refer outside the repository (pattern '$pattern'):" >&2
    echo "$hits" | sed 's/^/  /' >&2
    status=1
  fi
done
((status == 0)) && echo "standalone_test: ${#files[@]} tracked files, none refers outside the repository"
exit "$status"
