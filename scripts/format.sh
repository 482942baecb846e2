#!/usr/bin/env bash
# clang-format (the repository's .clang-format: 120 columns, 4 spaces) over relmc's own C++ files.
#
# Usage: scripts/format.sh [--check] [CLANG_FORMAT]
#   (none)    rewrite every file in place (make target `format`)
#   --check   change nothing; list each file that differs from the style and exit 1 if any does (target
#             `format-check`, ctest format_check, so `make test` and CI fail on an unformatted file)
# The files: every *.cpp / *.hpp of the repository that git tracks or would (git ls-files, new files not yet added
# too), or, outside a git checkout, those below kernels/ engine/ tests/ bench/ fuzz/ python/. Third-party code is
# not in the tree.
set -euo pipefail
check=0
if [[ "${1:-}" == "--check" ]]; then check=1; shift; fi
clang_format="${1:-clang-format}"
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$src"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    # tracked files and new ones not yet added (untracked, not ignored): a new file is checked before its commit
    mapfile -d '' files < <(git ls-files -z --cached --others --exclude-standard -- '*.cpp' '*.hpp')
else
    mapfile -d '' files < <(find kernels engine tests bench fuzz python -name '*.[ch]pp' -print0 | sort -z)
fi
if (( ! check )); then
    printf '%s\0' "${files[@]}" | xargs -0 "$clang_format" -i --style=file
    echo "format.sh: ${#files[@]} files formatted with $("$clang_format" --version)"
    exit 0
fi
# The check must be able to fail: a line against the style is caught first (else the clang-format found is unusable).
if printf 'int  f( ) {return 1;}\n' | "$clang_format" --dry-run --Werror --assume-filename=probe.cpp --style=file \
    2>/dev/null; then
    echo "format.sh: $clang_format --dry-run --Werror did not flag a misformatted line; cannot check" >&2
    exit 2
fi
# One clang-format for every file: each line against the style is a -Wclang-format-violations error naming its file.
if ! out="$(printf '%s\0' "${files[@]}" | xargs -0 "$clang_format" --dry-run --Werror --style=file 2>&1)"; then
    mapfile -t bad < <(sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' <<<"$out" | sort -u)
    printf 'format.sh: differs from .clang-format: %s\n' "${bad[@]}"
    echo "format.sh: ${#bad[@]} of ${#files[@]} files differ; \`make format\` (or cmake --build BUILD --target format) fixes them"
    exit 1
fi
echo "format.sh: all ${#files[@]} files follow .clang-format ($("$clang_format" --version))"
