#!/usr/bin/env bash
# Checks that every C++ file under src/, include/ and tests/ is formatted as .clang-format says
# (issue 13). Prints the files that are not and the command that fixes them.
#   scripts/check-format.sh [ROOT]
set -u
root=${1:-$(dirname "$0")/..}
cd "$root" || exit 2
formatter=$(command -v clang-format-14 || command -v clang-format) || {
  echo "check-format: clang-format is not installed (scripts/install-deps.sh installs it)" >&2
  exit 2
}
mapfile -t files < <(find src include tests -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | sort)
bad=()
for f in "${files[@]}"; do
  "$formatter" --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if ((${#bad[@]})); then
  echo "check-format: ${#bad[@]} of ${#files[@]} files are not formatted:"
  printf '  %s\n' "${bad[@]}"
  echo "fix: clang-format -i ${bad[*]}"
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
