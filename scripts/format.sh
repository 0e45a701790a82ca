#!/usr/bin/env bash
# Formats the project's C++ files (git ls-files '*.cc' '*.h') in place with clang-format-14 and .clang-format.
#   scripts/format.sh                  format every file in place
#   scripts/format.sh --check          write nothing; list the files that would change and exit 1 if any
#   scripts/format.sh [--check] FILE...  only these files
# CLANG_FORMAT overrides the binary; another version than 14 formats some constructs differently.
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format="${CLANG_FORMAT:-clang-format-14}"
if ! command -v "$clang_format" >/dev/null; then
  echo "format.sh: $clang_format not found (scripts/install-deps.sh installs clang-format-14)" >&2
  exit 2
fi
check=0
if [[ "${1:-}" == "--check" ]]; then check=1; shift; fi
if [[ $# -gt 0 ]]; then files=("$@"); else mapfile -t files < <(git ls-files '*.cc' '*.h'); fi

if [[ $check -eq 0 ]]; then
  printf '%s\0' "${files[@]}" | xargs -0 -r "$clang_format" -i --style=file
  exit 0
fi
differ=0
for f in "${files[@]}"; do
  if ! "$clang_format" --style=file "$f" | cmp -s - "$f"; then
    echo "$f"
    differ=$((differ + 1))
  fi
done
if [[ $differ -gt 0 ]]; then
  echo "format.sh: $differ of ${#files[@]} files differ from .clang-format (scripts/format.sh formats them)" >&2
  exit 1
fi
