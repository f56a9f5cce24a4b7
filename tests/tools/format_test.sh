#!/usr/bin/env bash
# Every C++ source and header of the project is formatted as .clang-format says (STYLE.md).
# Usage: format_test.sh PROJECT_ROOT. Exit 0 formatted; 1 files to format (listed, with the
# command that fixes them); 77 (skipped) when clang-format is not installed.
set -euo pipefail
root="$1"
format="$(command -v clang-format || command -v clang-format-14 || true)"
if [[ -z "$format" ]]; then
  echo "format_test: clang-format not installed (Debian: clang-format); skipped"
  exit 77
fi
cd "$root"
mapfile -t files < <(find src include tests bench fuzz python -name '*.cpp' -o -name '*.hpp' | sort)
[[ ${#files[@]} -gt 0 ]] || { echo "format_test: no sources found under $root"; exit 1; }
unformatted=()
for f in "${files[@]}"; do
  "$format" --dry-run -Werror "$f" > /dev/null 2>&1 || unformatted+=("$f")
done
if [[ ${#unformatted[@]} -gt 0 ]]; then
  printf 'format_test: not formatted: %s\n' "${unformatted[@]}"
  echo "format_test: fix with: clang-format -i ${unformatted[*]}"
  exit 1
fi
echo "format_test: ${#files[@]} files formatted ($("$format" --version | head -1))"
