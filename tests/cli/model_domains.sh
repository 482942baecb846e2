#!/usr/bin/env bash
# A model's declared domain (models.hpp, outside_domain): relmc propagate flags a chief outside it with one warning
# line on stderr and still exits 0: koenig_j2 and gim_alfriend within 1 deg of the critical inclination 63.435 /
# 116.565 deg (their mean-element map is singular there), and not at 62.2 or 51.6 deg; a model without the limit
# (yamanaka_ankersen) is never flagged.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib/setup.sh" "$@"
dep="x_m=100,y_m=200,z_m=50,vx_mps=0,vy_mps=-0.2,vz_mps=0"
run() { # model i_deg -> stderr in $tmp/err, exit code checked
    "$relmc" propagate --model "$1" --chief "a_m=7.0e6,e=0.05,i_deg=$2" --deputy "$dep" --t_s 0,1000 \
        >"$tmp/out" 2>"$tmp/err" || fail "propagate --model $1 at i = $2 exited $?: $(cat "$tmp/err")"
}
for m in koenig_j2 gim_alfriend; do
    for i in 63.4 62.6 116.9; do
        run "$m" "$i"
        [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "^relmc: warning: $m is outside its domain.*critical inclination" \
            "$tmp/err" || fail "$m at i = $i deg: no one-line domain warning: $(cat "$tmp/err")"
    done
    for i in 62.2 51.6; do
        run "$m" "$i"
        [ ! -s "$tmp/err" ] || fail "$m at i = $i deg: unexpected warning: $(cat "$tmp/err")"
    done
done
run yamanaka_ankersen 63.4
[ ! -s "$tmp/err" ] || fail "yamanaka_ankersen flagged at the critical inclination: $(cat "$tmp/err")"
echo "model domains: ok"
