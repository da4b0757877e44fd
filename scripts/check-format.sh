#!/usr/bin/env bash
# Fails when a C++ source of the tree is not formatted as .clang-format says, and lists
# the files. Fix them with: scripts/check-format.sh --fix
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.hpp' '*.cc')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
# One clang-format run over every file; its warnings start with the file's path.
if ! report="$(clang-format --dry-run --Werror "${files[@]}" 2>&1)"; then
  mapfile -t bad < <(printf '%s\n' "$report" | grep -oE '^[^:]+:[0-9]+:[0-9]+: (error|warning)' | cut -d: -f1 | sort -u)
  echo "error: ${#bad[@]} file(s) not formatted as .clang-format says; run scripts/check-format.sh --fix:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
