#!/usr/bin/env bash
# A damaged file (docs/targets.md section 4, bad input and faults): 4 KiB of random bytes over a trajectory chunk of an interrupted run.
# `relmc info --verify` and `relmc run --resume` must refuse it (non-zero exit, one line naming the damaged
# dataset) and --resume must leave it unchanged (never marked complete). The Fletcher32 checksum of every chunked
# dataset is what makes the damage visible; an undamaged interrupted file passes --verify (the check can pass).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/interrupt.toml"
"$relmc" run "$study" --output "$tmp/d.h5" --threads 2 --quiet >/dev/null 2>&1 &
pid=$!
# Stop once the trajectory chunks (first two run chunks) are on disk.
for _ in $(seq 400); do
  n=$("$relmc" info "$tmp/d.h5" 2>/dev/null | sed -n 's/^samples: *\([0-9]*\) .*/\1/p')
  [ -n "$n" ] && [ "$n" -ge 768 ] && break
  sleep 0.05
done
kill -INT "$pid"; wait "$pid"
"$relmc" info "$tmp/d.h5" --verify >/dev/null 2>"$tmp/ok.err" || fail "undamaged interrupted file fails --verify: $(cat "$tmp/ok.err")"
read -r offset size < <("$py" - "$tmp/d.h5" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    ds = f["/trajectories/cw_no_drift/truth/r_DC_H"]
    info = ds.id.get_chunk_info(0)
    print(info.byte_offset, info.size)
PY
) || fail "cannot locate a trajectory chunk"
[ "$size" -ge 4096 ] || fail "trajectory chunk of $size bytes is smaller than the 4 KiB of damage"
head -c 4096 /dev/urandom | dd of="$tmp/d.h5" bs=1 seek="$((offset + 16))" conv=notrunc status=none
sum0=$(md5sum <"$tmp/d.h5")
err=$("$relmc" info "$tmp/d.h5" --verify 2>&1 >/dev/null); rc=$?
[ "$rc" -ne 0 ] || fail "info --verify accepted the damaged file"
grep -q "/trajectories/cw_no_drift/truth/r_DC_H" <<<"$err" || fail "info --verify does not name the damaged dataset: $err"
[ "$(wc -l <<<"$err")" -eq 1 ] || fail "info --verify: more than one line: $err"
echo "ok   info --verify: exit $rc: $err"
err=$("$relmc" run "$study" --output "$tmp/d.h5" --resume --quiet 2>&1 >/dev/null); rc=$?
[ "$rc" -ne 0 ] || fail "--resume accepted the damaged file"
grep -q "/trajectories/cw_no_drift/truth/r_DC_H" <<<"$err" || fail "--resume does not name the damaged dataset: $err"
[ "$(md5sum <"$tmp/d.h5")" = "$sum0" ] || fail "--resume changed the damaged file"
echo "ok   --resume refused: exit $rc: $err"
echo "corrupt chunk: ok"
