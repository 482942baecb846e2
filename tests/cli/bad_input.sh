#!/usr/bin/env bash
# Every kind of bad input gets exit code 2 and a one-line message naming the bad field.
set -uo pipefail
relmc="$1"
chief="a_m=7e6,e=0.01"
dep="x_m=100,y_m=0,z_m=50,vx_mps=0,vy_mps=-0.2,vz_mps=0.1"
fail=0
expect() { # expect "description" "needle in stderr" command...
  local what="$1" needle="$2"; shift 2
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  if [ "$rc" -ne 2 ]; then echo "FAIL ($what): exit $rc, expected 2: $err"; fail=1; return; fi
  if ! grep -qF -- "$needle" <<<"$err"; then echo "FAIL ($what): message '$err' does not name '$needle'"; fail=1; return; fi
  if [ "$(wc -l <<<"$err")" -ne 1 ]; then echo "FAIL ($what): message is not one line: $err"; fail=1; return; fi
  echo "ok   ($what): $err"
}
expect "unknown rule" "--rule" "$relmc" init --rule nope --chief "$chief" --deputy "$dep"
expect "unknown model" "--model" "$relmc" propagate --model nope --chief "$chief" --deputy "$dep" --t_s 1
expect "unknown model option" "mean_mapp" "$relmc" propagate --model koenig_j2 --option mean_mapp=0 --chief "$chief" --deputy "$dep" --t_s 1
expect "option of a model without options" "cw has no option" "$relmc" propagate --model cw --option gain=1 --chief "$chief" --deputy "$dep" --t_s 1
expect "switch option not whole" "mean_map = 0.5" "$relmc" propagate --model koenig_j2 --option mean_map=0.5 --chief "$chief" --deputy "$dep" --t_s 1
expect "option not a number" "mean_map" "$relmc" propagate --model koenig_j2 --option mean_map=yes --chief "$chief" --deputy "$dep" --t_s 1
expect "option for the truth" "--option" "$relmc" propagate --model truth --option mean_map=0 --chief "$chief" --deputy "$dep" --t_s 1
expect "missing component" "vz_mps" "$relmc" init --rule j2_rule1 --chief "$chief" --deputy x_m=1,y_m=2,z_m=3
expect "e above 1" "e = 1.2" "$relmc" init --rule given --chief a_m=7e6,e=1.2 --deputy "$dep"
expect "e negative" "e = -0.1" "$relmc" init --rule given --chief a_m=7e6,e=-0.1 --deputy "$dep"
expect "perigee inside Earth" "perigee" "$relmc" init --rule given --chief a_m=7e6,e=0.5 --deputy "$dep"
expect "non-number" "x_m" "$relmc" init --rule given --chief "$chief" --deputy x_m=abc,y_m=0,z_m=0,vx_mps=0,vy_mps=0,vz_mps=0
expect "NaN" "y_m" "$relmc" init --rule given --chief "$chief" --deputy x_m=1,y_m=nan,z_m=0,vx_mps=0,vy_mps=0,vz_mps=0
expect "NaN element" "a_m" "$relmc" init --rule given --chief a_m=NaN,e=0 --deputy "$dep"
expect "unknown chief key" "q_deg" "$relmc" init --rule given --chief a_m=7e6,e=0,q_deg=3 --deputy "$dep"
expect "missing chief a" "a_m" "$relmc" init --rule given --chief e=0 --deputy "$dep"
expect "bad time" "--t_s" "$relmc" propagate --model cw --chief "$chief" --deputy "$dep" --t_s 1,x
expect "bad velocity frame" "--velocity" "$relmc" init --rule given --chief "$chief" --deputy "$dep" --velocity sideways
expect "bad preset" "--constants" "$relmc" init --rule given --chief "$chief" --deputy "$dep" --constants mars
expect "missing rho" "rho_m" "$relmc" init --rule zhang_circle --chief "$chief"
expect "missing flag" "--chief" "$relmc" init --rule given --deputy "$dep"
# Non-finite numbers through every flag that reads one (CLI::Range alone lets NaN through), and empty list items.
tr=(propagate --model truth --chief "$chief" --deputy "$dep" --t_s 0,3000)
expect "accuracy NaN" "--accuracy" "$relmc" "${tr[@]}" --accuracy nan
expect "accuracy inf" "--accuracy" "$relmc" "${tr[@]}" --accuracy inf
expect "accuracy -NaN" "--accuracy" "$relmc" "${tr[@]}" --accuracy -nan
expect "rtol NaN" "--rtol" "$relmc" "${tr[@]}" --rtol nan
expect "mu NaN" "--mu" "$relmc" "${tr[@]}" --mu nan
expect "mu subnormal" "--mu" "$relmc" "${tr[@]}" --mu 1e-320
expect "re inf" "--re" "$relmc" "${tr[@]}" --re inf
expect "j2 NaN" "--j2" "$relmc" "${tr[@]}" --j2 nan
expect "moon phase inf" "--moon_phase_deg" "$relmc" "${tr[@]}" --moon_phase_deg inf
expect "moon inclination NaN" "--moon_inclination_deg" "$relmc" "${tr[@]}" --moon_inclination_deg nan
expect "drag coefficient NaN" "--cd_area_over_mass" "$relmc" "${tr[@]}" --forces two_body,drag --epoch 2026-03-20T12:00:00Z --cd_area_over_mass nan,0
expect "drag coefficient beyond bound" "--cd_area_over_mass" "$relmc" "${tr[@]}" --forces two_body,drag --epoch 2026-03-20T12:00:00Z --cd_area_over_mass 0,101
expect "option list of commas" "--option" "$relmc" propagate --model koenig_j2 --option ,,, --chief "$chief" --deputy "$dep" --t_s 1
expect "chief with trailing commas" "--chief" "$relmc" init --rule given --chief "$chief$(printf ',%.0s' $(seq 1000))" --deputy "$dep"
expect "deputy with an empty item" "--deputy" "$relmc" init --rule given --chief "$chief" --deputy "x_m=1,,y_m=0,z_m=0,vx_mps=0,vy_mps=0,vz_mps=0"
expect "time list with an empty item" "--t_s" "$relmc" propagate --model cw --chief "$chief" --deputy "$dep" --t_s 0,,10
expect "force listed twice" "two_body is listed twice" "$relmc" "${tr[@]}" --forces two_body,two_body
expect "force list with an empty item" "--forces" "$relmc" "${tr[@]}" --forces two_body,
expect "empty force list" "--forces" "$relmc" "${tr[@]}" --forces ""
expect "anomaly beyond bound" "f_deg" "$relmc" init --rule given --chief a_m=7e6,e=0,f_deg=2e6 --deputy "$dep"
expect "offset beyond bound" "x_m" "$relmc" init --rule given --chief "$chief" --deputy x_m=2e8,y_m=0,z_m=0,vx_mps=0,vy_mps=0,vz_mps=0
exit $fail
