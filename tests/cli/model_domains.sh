#!/usr/bin/env bash
# A model's declared domain (models.hpp outside_domain) in relmc propagate, one rule for every model: a chief outside
# it gets one line on stderr naming the model and the limit; a warning with the states (exit 0) where the model still
# gives finite ones, an input error (exit 2) where it gives none, never the generic "no finite state" (exit 1) nor a
# silent state. Every registered model (relmc models --json) is run at chiefs probing each declared limit: the
# critical inclination (63.4, 62.6, 116.9 deg; not 62.2, 51.6), the equator (0, 0.5, 179.5 deg; not 1.5, 178.5),
# e = 0 and a mean e below 0.05 (osculating 0.01). Non-vacuous: the limits the registry declares are each seen where
# expected (koenig_j2 warns near the critical inclination and at 0.5 deg, gim_alfriend refuses e = 0,
# koenig_j2_drag_eccentric refuses e = 0.01), and no model warns at the inclinations outside every margin.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
dep="x_m=100,y_m=200,z_m=50,vx_mps=0,vy_mps=-0.2,vz_mps=0"
models=$("$relmc" models --json | "$py" -c 'import json, sys; print(" ".join(m["name"] for m in json.load(sys.stdin)["models"]))') ||
    fail "relmc models --json"
[ -n "$models" ] || fail "no models listed"
# outcome MODEL CHIEF -> "clean", "warn", "error" (and the line checked), or a failure
outcome() {
    "$relmc" propagate --model "$1" --chief "a_m=7.0e6,$2" --deputy "$dep" --t_s 0,1000 --json \
        >"$tmp/out" 2>"$tmp/err"
    local rc=$? lines
    lines=$(wc -l <"$tmp/err")
    if [ $rc -eq 0 ] && [ "$lines" -eq 0 ]; then
        echo clean
    elif [ $rc -eq 0 ] && [ "$lines" -eq 1 ] &&
        grep -q "^relmc: warning: $1 is outside its domain: .*; the state printed is not reliable$" "$tmp/err"; then
        grep -q '"states"' "$tmp/out" || fail "$1 at $2: a warning without the states"
        echo warn
    elif [ $rc -eq 2 ] && [ "$lines" -eq 1 ] &&
        grep -q "^relmc: --chief: $1 is outside its domain: .*; it gives no finite state there$" "$tmp/err"; then
        [ ! -s "$tmp/out" ] || fail "$1 at $2: an error with output: $(cat "$tmp/out")"
        echo error
    else
        fail "$1 at $2: exit $rc with $lines stderr lines, not the domain rule: $(cat "$tmp/err")"
    fi
}
declare -A seen
for m in $models; do
    for c in e=0.05,i_deg=63.4 e=0.05,i_deg=62.6 e=0.05,i_deg=116.9 e=0.05,i_deg=62.2 e=0.05,i_deg=51.6 \
        e=0.05,i_deg=0 e=0.05,i_deg=0.5 e=0.05,i_deg=179.5 e=0.06,i_deg=1.5 e=0.06,i_deg=178.5 \
        e=0,i_deg=40 e=0.01,i_deg=40; do
        r=$(outcome "$m" "$c") || { echo "$r"; exit 1; }
        seen["$m $c"]=$r
    done
    # outside every margin (and above mean e = 0.05): no line for any model
    for c in e=0.06,i_deg=62.2 e=0.06,i_deg=51.6 e=0.06,i_deg=1.5 e=0.06,i_deg=178.5; do
        [ "${seen["$m $c"]:-$(outcome "$m" "$c")}" = clean ] || fail "$m flagged at $c, outside every margin"
    done
    # one limit, one outcome kind: a model flagged near one end of a margin is flagged at the others
    for group in "e=0.05,i_deg=63.4 e=0.05,i_deg=62.6 e=0.05,i_deg=116.9" "e=0.05,i_deg=0.5 e=0.05,i_deg=179.5"; do
        first=""
        for c in $group; do
            r=${seen["$m $c"]}
            [ "$r" = clean ] && r=clean || r=flagged
            [ -z "$first" ] && first=$r
            [ "$r" = "$first" ] || fail "$m: flagged at some of $group only"
        done
    done
done
# the declared limits, each seen
[ "${seen["koenig_j2 e=0.05,i_deg=63.4"]}" = warn ] || fail "koenig_j2 at 63.4 deg: ${seen["koenig_j2 e=0.05,i_deg=63.4"]}"
[ "${seen["gim_alfriend e=0.05,i_deg=116.9"]}" = warn ] || fail "gim_alfriend at 116.9 deg not warned"
[ "${seen["koenig_j2 e=0.05,i_deg=0.5"]}" = warn ] || fail "koenig_j2 at 0.5 deg not warned"
[ "${seen["koenig_j2 e=0.05,i_deg=0"]}" = error ] || fail "koenig_j2 at i = 0: ${seen["koenig_j2 e=0.05,i_deg=0"]}"
[ "${seen["gim_alfriend e=0,i_deg=40"]}" = error ] || fail "gim_alfriend at e = 0: ${seen["gim_alfriend e=0,i_deg=40"]}"
[ "${seen["koenig_j2_drag_eccentric e=0.01,i_deg=40"]}" = error ] ||
    fail "koenig_j2_drag_eccentric at e = 0.01: ${seen["koenig_j2_drag_eccentric e=0.01,i_deg=40"]}"
[ "${seen["yamanaka_ankersen e=0.05,i_deg=63.4"]}" = clean ] || fail "yamanaka_ankersen flagged at 63.4 deg"
[ "${seen["yamanaka_ankersen e=0.05,i_deg=0"]}" = clean ] || fail "yamanaka_ankersen flagged at i = 0"
n=0
for k in "${!seen[@]}"; do [ "${seen[$k]}" = clean ] || n=$((n + 1)); done
echo "model domains: ok ($n of ${#seen[@]} model-chief pairs outside a declared domain, each on one line)"
