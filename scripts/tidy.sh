#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# clang-tidy-14 (.clang-tidy) on the translation units of the release build's
# compile_commands.json: src/, apps/, tests/ and bench/. Zero warnings is the bar (CI).
#   scripts/tidy.sh              every translation unit (about 20 min on 2 cores)
#   TIDY_DIRS="src apps" scripts/tidy.sh   only those top folders (CI: the product code)
#   scripts/tidy.sh FILE...      only these files (e.g. the ones a change touched)
# Needs a configured release build (scripts/setup.sh makes one); generated headers
# (lcmtypes) must exist, so build first.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build/release}
[[ -f "$BUILD/compile_commands.json" ]] || { echo "tidy: no $BUILD/compile_commands.json (run scripts/setup.sh)" >&2; exit 1; }
JOBS=${JOBS:-$(nproc)}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if (($#)); then
  files=("$@")
else
  mapfile -t files < <(python3 - "$BUILD/compile_commands.json" "$PWD" "${TIDY_DIRS:-src apps tests bench}" <<'PY'
import json, sys
root = sys.argv[2] + "/"
dirs = sys.argv[3].split()
seen = set()  # a file compiled into several targets (tests/fuzz/replay_main.cpp) is checked once
for e in json.load(open(sys.argv[1])):
    f = e["file"]
    if f not in seen and f.startswith(root) and f[len(root):].split("/")[0] in dirs:
        seen.add(f)
        print(f)
PY
  )
fi
status=0
printf '%s\n' "${files[@]}" | xargs -P "$JOBS" -n 1 clang-tidy-14 -p "$BUILD" --quiet >"$log" 2>&1 || status=1
# clang-tidy prints "N warnings generated" for the suppressed ones in system headers: drop those.
grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter' "$log" || true
if ((status)); then
  echo "tidy: clang-tidy found problems in the files above (.clang-tidy)" >&2
else
  echo "tidy: ${#files[@]} translation units, no warnings"
fi
exit $status
