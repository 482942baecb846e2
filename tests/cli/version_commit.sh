#!/usr/bin/env bash
# `relmc --version` names the commit the binary was built from (cmake/relmc_commit.cmake stamps it at build time),
# the commit every result file records as engine_commit. Run by ctest after the build, so the two must agree; a
# configure-time stamp fails here after any commit made since the last cmake run. Outside a git clone (a source
# archive) relmc says "unknown", which is checked instead.
set -uo pipefail
relmc="$1"
root="$2"
line="$("$relmc" --version | head -1)"
if commit="$(git -C "$root" rev-parse --short=12 HEAD 2>/dev/null)"; then
  want="($commit)"
else
  want="(unknown)"
fi
case "$line" in
  *"$want"*) echo "ok: relmc --version says '$line', the source tree is at $want" ;;
  *) echo "FAIL: relmc --version says '$line', but the source tree is at $want"; exit 1 ;;
esac
