#!/usr/bin/env bash
# Model domains in a study's result file (docs/studies.md "Model domains", docs/hdf5-schema.md "Sample status"): a
# chief outside a model's declared domain (models.hpp outside_domain) gets status 5 (outside_domain) in that model's
# table only, and the model's summary counts it in `excluded`, not in `count`; the study is
# tests/data/studies/e2e/model_domains.toml (tests/engine/evaluate/test_evaluate.cpp checks the same statuses through evaluate_chunk).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
study="$src/tests/data/studies/e2e/model_domains.toml"
"$relmc" run "$study" --output "$tmp/r.h5" >"$tmp/run.out" 2>"$tmp/run.err" || fail "run exited $?: $(cat "$tmp/run.err")"
# The printed table's valid column: 8, 4, 4 and 0 of the 8 samples.
for want in "yamanaka_ankersen +8 " "koenig_j2 +4 " "gim_alfriend +4 " "koenig_j2_drag_eccentric +0 "; do
    grep -Eq "given +$want" "$tmp/run.out" || fail "run summary lacks 'given $want': $(cat "$tmp/run.out")"
done
"$py" - "$tmp/r.h5" <<'PY' || fail "status checks"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    i_deg = f["/samples"]["i_deg"]
    truth = f["/results/given/truth/samples"]["status"]
    assert np.all(truth == 0), truth
    critical = np.isclose(i_deg, 63.4)
    outside = np.where(critical, 5, 0)
    want = {"yamanaka_ankersen": np.zeros(8), "koenig_j2": outside, "gim_alfriend": outside,
            "koenig_j2_drag_eccentric": np.full(8, 5)}
    for model, w in want.items():
        st = f[f"/results/given/{model}/samples"]["status"]
        assert np.array_equal(st, w), (model, st, w)
        s = f[f"/results/given/{model}/summary"][()]
        row = s[s["column"] == b"pos_err_max"][0]
        assert row["count"] == (w == 0).sum() and row["excluded"] == (w != 0).sum(), (model, row)
        print(f"{model}: status {list(st)}, summary count {row['count']}, excluded {row['excluded']}")
PY
echo "model domains in a study: ok"
