#!/usr/bin/env bash
# The figures of docs/figures drawn by scripts/plot_study.py are current: each study that scripts/make_figures.sh
# plots with it (its `studies=(...)` list, read from the script) is run with this build and drawn again, and the
# numbers of every figure (PREFIX_KIND.json, scripts/plot_study.py figure_data: each plotted line, 7 digits) must
# match the file stored beside the PNG. Tolerance 1 % of the larger value, or 1 % of the line's largest |y| for
# values near a zero crossing (tracks): a run is bit-identical for any thread count, so only another compiler or
# RELMC_ARCH moves a value, by far less; the stale separation-sweep figure this test was written against was off by
# 1e4 (zhang_exact). When it fails: `make figures` (or the plot_study.py lines of scripts/make_figures.sh) and commit
# docs/figures. Figures of the other scripts (truth ladder, drag assessment, Hou control, J2 assessment) take
# minutes to recompute and are not checked here.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
entries=$(sed -n '/^studies=(/,/^)/p' "$src/scripts/make_figures.sh" | grep -o '"[a-z0-9_]* [a-z_,]*"' | tr -d '"')
[ "$(wc -l <<<"$entries")" -ge 4 ] || fail "could not read the studies of scripts/make_figures.sh: $entries"
mkdir -p "$tmp/figures"
while read -r name kinds; do
    "$relmc" run "$src/studies/$name.toml" --output "$tmp/$name.h5" --force --quiet >"$tmp/$name.log" 2>&1 ||
        fail "run $name exited $?: $(tail -3 "$tmp/$name.log")"
    "$py" "$src/scripts/plot_study.py" "$tmp/$name.h5" --out "$tmp/figures" --figures "$kinds" >"$tmp/$name.png.list" ||
        fail "plot_study.py $name exited $?"
done <<<"$entries"
cat >"$tmp/compare.py" <<'PY'
import json, math, os, sys

fresh_dir, stored_dir = sys.argv[1], sys.argv[2]
names = sorted(n for n in os.listdir(fresh_dir) if n.endswith(".json"))
assert len(names) >= 8, names
worst, bad = (0.0, ""), []
for name in names:
    path = os.path.join(stored_dir, name)
    if not os.path.exists(path):
        bad.append(f"{name}: no stored data beside docs/figures/{name[:-5]}.png")
        continue
    fresh, stored = json.load(open(os.path.join(fresh_dir, name))), json.load(open(path))
    if [(e["axes"], e["label"], e["n"]) for e in fresh] != [(e["axes"], e["label"], e["n"]) for e in stored]:
        bad.append(f"{name}: other panels, lines or lengths than the stored figure")
        continue
    for a, b in zip(fresh, stored):
        for key in ("x", "y", "range"):
            u, v = a.get(key, []), b.get(key, [])
            scale = max([abs(x) for x in u + v if x is not None] or [0.0])
            for p, q in zip(u, v):
                if (p is None) != (q is None):
                    bad.append(f"{name}: {a['axes']} / {a['label']} {key}: {p} against {q} stored")
                    break
                if p is None:
                    continue
                d = abs(p - q) / max(abs(p), abs(q), 1e-300)
                if abs(p - q) > 1e-2 * max(abs(p), abs(q)) and abs(p - q) > 1e-2 * scale:
                    bad.append(f"{name}: {a['axes']} / {a['label']} {key}: {p:.6g} now, {q:.6g} stored")
                    break
                if abs(p - q) > 1e-2 * scale and d > worst[0]:
                    worst = (d, f"{name}: {a['label']}")
for b in bad[:20]:
    print("FAIL:", b)
print(f"figures: {len(names)} compared with docs/figures, largest relative difference {worst[0]:.2e} {worst[1]}")
sys.exit(1 if bad else 0)
PY
"$py" "$tmp/compare.py" "$tmp/figures" "$src/docs/figures" || fail "a figure in docs/figures is stale: run make figures"
# The comparison can fail: stored data with zhang_exact's errors 1e4 times larger, as in the stale separation-sweep
# figure, is refused.
mkdir "$tmp/stale" && cp "$src"/docs/figures/*.json "$tmp/stale/"
"$py" - "$tmp/stale/separation_sweep_sweep_rho_m.json" <<'PY' || fail "could not make the stale copy"
import json, sys
d = json.load(open(sys.argv[1]))
n = 0
for e in d:
    if e["label"] == "zhang_exact":
        e["y"] = [None if y is None else y * 1e4 for y in e["y"]]
        n += 1
assert n >= 2, n
json.dump(d, open(sys.argv[1], "w"))
PY
if "$py" "$tmp/compare.py" "$tmp/figures" "$tmp/stale" >"$tmp/stale.out"; then
    fail "the comparison accepted zhang_exact 1e4 times off: $(tail -2 "$tmp/stale.out")"
fi
echo "figures current: ok"
