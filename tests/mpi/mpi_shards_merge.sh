#!/usr/bin/env bash
# relmc run --shard K/N and relmc merge (docs/cluster.md "Shards and merge (job arrays)"; engine/include/relmc/engine/results/shard.hpp, result_merge.hpp):
#  - 3 shards (plain processes, one also under mpirun -np 2) merged in two orders give the bits of one process;
#  - a shard split into more shards than there are chunks (some parts hold no chunk) merges to the same bits;
#  - bad --shard specs exit 2 with one line naming the spec;
#  - merge refuses, exit 2, one line each: a missing shard, a duplicate shard, a part of another study, a part of
#    another relmc commit, an incomplete part, a file written without --shard; and writes no output file.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" "$@"
reference

for k in 0 2; do
  "$relmc" run "$study" --shard "$k/3" --output "$tmp/part_$k.h5" --threads 1 --quiet >/dev/null 2>"$tmp/part_$k.err" \
    || fail "shard $k/3 exited $?: $(cat "$tmp/part_$k.err")"
done
mpi 2 run "$study" --shard 1/3 --output "$tmp/part_1.h5" --threads 1 --quiet >/dev/null 2>"$tmp/part_1.err" \
  || fail "shard 1/3 under mpirun -np 2 exited $?: $(tail -3 "$tmp/part_1.err")"
"$py" - "$tmp/part_0.h5" <<'PY' || fail "part 0 does not hold exactly its chunks"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    w = f["/progress/chunk_written"][()]
    want = np.array([1 if j % 3 == 0 else 0 for j in range(w.size)], np.uint8)
    assert (w == want).all(), w
    assert int(f.attrs["shard_index"]) == 0 and int(f.attrs["shard_count"]) == 3
    assert f.attrs["status"] in ("running", b"running")
PY
echo "ok   part 0 holds chunks 0, 3, 6, 9 and says shard 0/3"

merge() { # NAME PARTS...: merge into $tmp/NAME.h5, must succeed
  local name="$1"; shift
  "$relmc" merge "$@" --output "$tmp/$name.h5" >"$tmp/$name.out" 2>"$tmp/$name.err" \
    || fail "merge $name exited $?: $(cat "$tmp/$name.err")"
}
merge m012 "$tmp/part_0.h5" "$tmp/part_1.h5" "$tmp/part_2.h5"
same "merge of parts 0 1 2" "$tmp/m012.h5"
merge m201 "$tmp/part_2.h5" "$tmp/part_0.h5" "$tmp/part_1.h5"
same "merge of parts 2 0 1" "$tmp/m201.h5"

# 16 shards of a 12-chunk study: shards 12..15 compute nothing.
parts=()
for k in $(seq 0 15); do
  "$relmc" run "$study" --shard "$k/16" --output "$tmp/p16_$k.h5" --threads 1 --quiet >/dev/null 2>"$tmp/p16.err" \
    || fail "shard $k/16 exited $?: $(cat "$tmp/p16.err")"
  parts+=("$tmp/p16_$k.h5")
done
merge m16 $(printf '%s\n' "${parts[@]}" | sort -r)
same "merge of 16 parts (4 empty), reverse order" "$tmp/m16.h5"

# Bad shard specs.
for spec in 3/3 -1/2 a/2 1 0/0 1/2/3 " 1/2" 1/x 2/1; do
  err=$("$relmc" run "$study" --shard "$spec" --output "$tmp/bad.h5" --quiet 2>&1 >/dev/null); rc=$?
  [ "$rc" -eq 2 ] || fail "--shard '$spec': exit $rc, expected 2 ($err)"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "--shard '$spec': message is not one line: $err"
  grep -q -- "--shard" <<<"$err" || fail "--shard '$spec': message does not name the flag: $err"
  [ ! -e "$tmp/bad.h5" ] || fail "--shard '$spec' created the output"
done
echo "ok   bad shard specs refused (exit 2): $err"

# Merge refusals.
sed 's/^seed = 1414/seed = 1415/' "$study" >"$tmp/other.toml"
"$relmc" run "$tmp/other.toml" --shard 1/3 --output "$tmp/other_1.h5" --threads 1 --quiet >/dev/null 2>&1 \
  || fail "shard of the other study failed"
cp "$tmp/part_1.h5" "$tmp/commit_1.h5"
"$py" - "$tmp/commit_1.h5" <<'PY' || fail "could not restamp the copy"
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    f.attrs["engine_commit"] = "0123456789ab"
PY
cp "$tmp/part_1.h5" "$tmp/partial_1.h5"
"$py" - "$tmp/partial_1.h5" <<'PY' || fail "could not cut the copy"
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:   # as if killed before its first checkpoint: no merged statistics
    for name in ("state_0", "state_1"):
        f["checkpoint"][name].resize((0,))
PY
refuse() { # WHAT PATTERN PARTS...
  local what="$1" pattern="$2"; shift 2
  rm -f "$tmp/refused.h5"
  err=$("$relmc" merge "$@" --output "$tmp/refused.h5" 2>&1 >/dev/null); rc=$?
  [ "$rc" -eq 2 ] || fail "merge with $what: exit $rc, expected 2 ($err)"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "merge with $what: message is not one line: $err"
  grep -q -- "$pattern" <<<"$err" || fail "merge with $what: message lacks '$pattern': $err"
  [ ! -e "$tmp/refused.h5" ] || fail "merge with $what wrote the output"
  echo "ok   merge refuses $what: $err"
}
refuse "a missing shard" "shards missing (K = 1)" "$tmp/part_0.h5" "$tmp/part_2.h5"
refuse "a duplicate shard" "are both shard 0/3" "$tmp/part_0.h5" "$tmp/part_0.h5" "$tmp/part_1.h5" "$tmp/part_2.h5"
refuse "a part of another study" "different studies" "$tmp/part_0.h5" "$tmp/other_1.h5" "$tmp/part_2.h5"
refuse "a part of another relmc commit" "different relmc versions" "$tmp/part_0.h5" "$tmp/commit_1.h5" "$tmp/part_2.h5"
refuse "an incomplete part" "is incomplete" "$tmp/part_0.h5" "$tmp/partial_1.h5" "$tmp/part_2.h5"
refuse "a file written without --shard" "not a shard part" "$tmp/ref.h5"
refuse "a mix of splits" "parts of one split have the same N" "$tmp/part_0.h5" "$tmp/p16_1.h5"
echo "shards and merge: ok"
