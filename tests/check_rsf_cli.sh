#!/bin/sh
# The command-line contract of examples/rsf.c: header columns present, exactly one
# data line, the thesis numbers, bad input -> non-zero exit and no data line, --out writes
# rsf.csv (with its columns) and an .svg, no nan/inf anywhere; --geometry axisymmetric (the conical field).
cd "$(dirname "$0")/.." || exit 2
B=build/tests/rsf_cli
mkdir -p $B
if ! ${CC:-cc} -std=c99 -pedantic -Wall -Wextra -Werror -O2 -I. examples/rsf.c -o $B/rsf -lm > $B/build.log 2>&1; then
  echo "not ok - rsf cli: examples/rsf.c builds"; cat $B/build.log; exit 0
fi
ok() { echo "ok - rsf cli: $1"; }
nok() { echo "not ok - rsf cli: $1"; }

# column index (1-based) of a header name in file $1, or empty
col() { head -n 1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }

$B/rsf --theta-w 23 --phi-w 11.5 --phi 30 > $B/case1.out 2> $B/case1.err; rc=$?
[ $rc -eq 0 ] && ok "thesis case exits 0" || nok "thesis case exits 0 (rc $rc)"
missing=""
for c in theta_w_deg phi_w_deg phi_deg gamma0 psi_bar_w_deg gamma_w wall_sigma_n_over_rho_g_r wall_tau_over_sigma_n; do
  [ -n "$(col $B/case1.out $c)" ] || missing="$missing $c"
done
[ -z "$missing" ] && ok "header has the issue's columns" || nok "header lacks:$missing"
[ "$(wc -l < $B/case1.out)" -eq 2 ] && ok "header and exactly one data line" || nok "line count $(wc -l < $B/case1.out)"
# near FILE COLUMN VALUE TOL: |the data line's COLUMN - VALUE| <= TOL
near() { v=$(sed -n 2p "$1" | cut -d, -f"$(col "$1" "$2")")
  awk -v v="$v" -v r="$3" -v t="$4" 'BEGIN { d = v - r; if (d < 0) d = -d; exit !(v != "" && d <= t) }'; }
val() { sed -n 2p "$1" | cut -d, -f"$(col "$1" "$2")"; }
# gamma(0) = 0.358818327961 (independent solution) to 1e-10 relative
near $B/case1.out gamma0 0.358818327961 3.58818327961e-11 && ok "gamma0 = 0.358818327961 ($(val $B/case1.out gamma0))" \
  || nok "gamma0 = $(val $B/case1.out gamma0)"
# tan(11.5 deg) = 0.20345229942369936; the wall check holds to 1e-12
near $B/case1.out wall_tau_over_sigma_n 0.20345229942369936 1e-12 \
  && ok "wall tau/sigma_n = tan phi_w ($(val $B/case1.out wall_tau_over_sigma_n))" \
  || nok "wall tau/sigma_n = $(val $B/case1.out wall_tau_over_sigma_n)"
if sed -n 2p $B/case1.out | grep -q '\.[0-9]\{15,\}'; then ok "round-trip precision"; else nok "numbers not printed with %.17g"; fi

$B/rsf > $B/default.out 2>/dev/null && [ "$(sed -n 2p $B/default.out | cut -d, -f1-3)" = "23,11.5,30" ] \
  && ok "no flags: the thesis case" || nok "no flags: the thesis case"

$B/rsf --help > $B/help.out 2>&1; rc=$?
missing=""
for f in --geometry --theta-w --phi-w --phi --method --steps --rtol --n --r-top --out --help; do
  grep -q -- "$f " $B/help.out || missing="$missing $f"
done
[ $rc -eq 0 ] && [ -z "$missing" ] && ok "--help documents every flag" || nok "--help (rc $rc) lacks:$missing"

bad() { # description, args...
  d=$1; shift
  $B/rsf "$@" > $B/bad.out 2> $B/bad.err; rc=$?
  if [ $rc -ne 0 ] && [ ! -s $B/bad.out ] && [ -s $B/bad.err ]; then ok "rejects $d"
  else nok "rejects $d (rc $rc, stdout $(wc -l < $B/bad.out) lines, stderr $(wc -c < $B/bad.err) bytes)"; fi
}
bad "--theta-w 0" --theta-w 0
bad "--theta-w 90" --theta-w 90
bad "--theta-w -5" --theta-w -5
bad "--phi 0" --phi 0
bad "--phi 90" --phi 90
bad "--phi-w -1" --phi-w -1
bad "--phi-w > --phi" --phi-w 35 --phi 30
bad "--phi-w = --phi" --phi-w 30 --phi 30
bad "a non-number" --phi abc
bad "--rtol with --method rk4 (no effect: was ignored)" --method rk4 --rtol 1e-3
bad "nan" --theta-w nan
bad "inf" --phi inf
bad "an unknown flag" --frobnicate 3
bad "a missing value" --theta-w
bad "--method euler" --method euler
bad "--steps 0" --steps 0
bad "--steps 2.5" --steps 2.5
bad "--n 0" --n 0
bad "--r-top 0" --r-top 0
bad "--rtol 0" --rtol 0
bad "DOPRI5 with too few steps" --steps 5
bad "--geometry cone (not a spelling)" --geometry cone
bad "a cone beyond the mass-flow limit (44 deg)" --geometry axisymmetric --theta-w 44 --phi-w 11.5 --phi 30
grep -q "mass-flow limit" $B/bad.err && ok "beyond the limit: the message names the mass-flow limit" \
  || nok "beyond the limit: message '$(cat $B/bad.err)'"

# the conical field (tests/test_rsf_conical.c: a second integration in other variables gives
# gamma(0) = 0.120387342504853 for 23/11.5/30, to 1e-13)
$B/rsf --geometry axisymmetric > $B/cone.out 2> $B/cone.err; rc=$?
$B/rsf --geometry conical > $B/cone2.out 2>&1
[ $rc -eq 0 ] && [ "$(wc -l < $B/cone.out)" -eq 2 ] && [ "$(head -n 1 $B/cone.out)" = "$(head -n 1 $B/case1.out)" ] \
  && ok "--geometry axisymmetric: the same columns, one data line" || nok "--geometry axisymmetric (rc $rc)"
[ "$(sed -n 2p $B/cone.out | cut -d, -f1-15)" = "$(sed -n 2p $B/cone2.out | cut -d, -f1-15)" ] \
  && ok "--geometry conical is axisymmetric" || nok "--geometry conical differs"
near $B/cone.out gamma0 0.120387342504853 1.2e-11 \
  && ok "cone gamma0 = 0.120387342504853 ($(val $B/cone.out gamma0))" || nok "cone gamma0 = $(val $B/cone.out gamma0)"
near $B/cone.out wall_tau_over_sigma_n 0.20345229942369936 1e-12 \
  && ok "cone wall tau/sigma_n = tan phi_w ($(val $B/cone.out wall_tau_over_sigma_n))" \
  || nok "cone wall tau/sigma_n = $(val $B/cone.out wall_tau_over_sigma_n)"

rm -rf $B/out
$B/rsf --theta-w 57 --phi-w 14.5 --phi 30 --method rk4 --steps 512 --n 40 --r-top 2 --out $B/out > $B/out.stdout 2> $B/out.stderr; rc=$?
[ $rc -eq 0 ] && [ "$(wc -l < $B/out.stdout)" -eq 2 ] && ok "--out run (case 2, rk4) prints one data line" || nok "--out run (rc $rc)"
if [ -f $B/out/rsf.csv ]; then
  missing=""
  for c in theta_rad psi_bar_rad gamma r_m h; do [ -n "$(col $B/out/rsf.csv $c)" ] || missing="$missing $c"; done
  [ -z "$missing" ] && ok "rsf.csv has theta_rad,psi_bar_rad,gamma,r_m,h" || nok "rsf.csv lacks:$missing"
  [ "$(wc -l < $B/out/rsf.csv)" -eq 42 ] && ok "rsf.csv has n+1 = 41 rows" || nok "rsf.csv rows $(wc -l < $B/out/rsf.csv)"
  # every field non-empty (gf_io writes non-finite numbers as empty fields)
  if awk -F, 'NR > 1 { for (i = 1; i <= NF; i++) if ($i == "") bad = 1 } END { exit bad }' $B/out/rsf.csv; then
    ok "rsf.csv has no empty (non-finite) fields"; else nok "rsf.csv has empty fields"; fi
  r0=$(sed -n 2p $B/out/rsf.csv | cut -d, -f"$(col $B/out/rsf.csv r_m)")
  [ "$r0" = "2" ] && ok "beta line starts at --r-top" || nok "beta line r(0) = $r0"
else nok "--out wrote no rsf.csv"; fi
ls $B/out/*.svg > /dev/null 2>&1 && grep -q '<svg' $B/out/*.svg && grep -q '</svg>' $B/out/*.svg \
  && ok "--out writes an .svg" || nok "--out writes an .svg"
if grep -ilE '(^|[^a-z])(nan|inf)([^a-z]|$)' $B/out/* $B/out.stdout $B/case1.out > /dev/null 2>&1; then
  nok "nan/inf in the outputs"; else ok "no nan/inf in the outputs"; fi
exit 0
