#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Formats every tracked C++ file with .clang-format (clang-format-14, Debian's clang-format-14).
#   scripts/format.sh           rewrite the files in place
#   scripts/format.sh FILE...   rewrite only these files (e.g. the ones a change touched)
#   scripts/format.sh --check   change nothing; list the unformatted files and exit 1 (CI)
# --check also fails on a source file without its SPDX-License-Identifier line.
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT=${CLANG_FORMAT:-clang-format-14}
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
if [[ "${1:-}" == "--check" ]]; then
  status=0
  "$CLANG_FORMAT" --dry-run -Werror "${files[@]}" 2>/tmp/velbench-format.$$ || status=1
  if ((status)); then
    grep -o '^[^:]*\.[ch]pp' /tmp/velbench-format.$$ | sort -u | sed 's/^/format: not formatted: /'
    echo "format: run scripts/format.sh to fix" >&2
  fi
  rm -f /tmp/velbench-format.$$
  mapfile -t sources < <(git ls-files '*.cpp' '*.hpp' '*.py' '*.sh' '*.lcm' '*.java' '*CMakeLists.txt' scripts/lcm-spy .ci/run)
  for f in "${sources[@]}"; do
    head -n 2 "$f" | grep -q 'SPDX-License-Identifier: Apache-2.0' || { echo "format: no SPDX line: $f"; status=1; }
  done
  exit $status
fi
if (($#)); then
  files=()
  for f in "$@"; do  # clang-format takes a .py file for C++ and mangles it: C++ files only
    case "$f" in *.cpp | *.hpp) files+=("$f") ;; *) echo "format: skipped (not C++): $f" >&2 ;; esac
  done
  ((${#files[@]})) || exit 0
fi
"$CLANG_FORMAT" -i "${files[@]}"
