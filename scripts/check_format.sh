#!/usr/bin/env bash
# Fails, naming the files, when clang-format (the repository's .clang-format) would change any C++
# file of the tree, tracked or new. `clang-format -i FILE` formats a file in place.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.h' '*.cc' | sort -u)
# clang-format names each file it would change in its diagnostics ("FILE:LINE:COL: error: ...");
# it runs on batches of files, one batch per core at a time (a process per file costs ten times more).
existing=()
for file in "${files[@]}"; do [ -f "$file" ] && existing+=("$file"); done
report="$(mktemp)"
trap 'rm -f "$report"' EXIT
status=0
printf '%s\0' "${existing[@]}" | xargs -0 -P "$(nproc)" -n 32 clang-format --dry-run --Werror >"$report" 2>&1 || status=$?
mapfile -t unformatted < <(sed -n -E 's/^(.*):[0-9]+:[0-9]+: error: code should be clang-formatted.*/\1/p' "$report" | sort -u)
if [ "$status" -ne 0 ] && [ ${#unformatted[@]} -eq 0 ]; then
  echo "format: clang-format failed (exit $status) without naming a file to format; its output:" >&2
  cat "$report" >&2
  exit 1
fi
if [ ${#unformatted[@]} -gt 0 ]; then
  echo "format: ${#unformatted[@]} of ${#files[@]} C++ files are not formatted as .clang-format says:" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  echo "format: fix with: clang-format -i ${unformatted[*]}" >&2
  exit 1
fi
echo "format: ${#files[@]} C++ files formatted as .clang-format says ($(clang-format --version | grep -Eo '[0-9]+\.[0-9.]+' | head -1))"
