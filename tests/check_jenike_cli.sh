#!/bin/sh
# The command-line contract of examples/jenike.c: the columns phi_deg,phi_w_deg,geometry,
# theta_w_max_deg,ff in the header and exactly one finite data line; --geometry plane |
# axisymmetric | conical (a synonym); the cone's boundary 43.629 deg and the wedge's chart boundary
# of docs/jenike.md (48.08 deg at delta 30, phi_w 11.5); --out DIR writes jenike_chart.csv (both
# geometries, delta 30, 40, 50, 60) and jenike_chart.svg; bad input -> non-zero exit, a message on
# stderr and no data line; --chart-delta D charts only that delta. Cost: ~5 s CPU (the chart at
# --chart-step 20: 20 boundaries, and its 4 of delta 30 again).
cd "$(dirname "$0")/.." || exit 2
. tests/gft.sh
EXE=$(gft_example jenike) || { echo "not ok - jenike cli: examples/jenike.c builds"; cat "$GFT_BIN/jenike.build"; exit 0; }
B=build/tests/jenike_cli
mkdir -p $B
ok() { echo "ok - jenike cli: $1"; }
nok() { echo "not ok - jenike cli: $1"; }
col() { head -n 1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
val() { sed -n 2p "$1" | cut -d, -f"$(col "$1" "$2")"; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; }
finite_one_line() { [ "$(wc -l < "$1")" -eq 2 ] && ! grep -qiE '(^|,)-?(nan|inf)' "$1"; }

$EXE > $B/cone.out 2> $B/cone.err; rc=$?
[ $rc -eq 0 ] && ok "default scene exits 0" || { nok "default scene exits 0 (rc $rc)"; cat $B/cone.err; }
missing=""
for c in phi_deg phi_w_deg geometry theta_w_max_deg ff; do [ -n "$(col $B/cone.out $c)" ] || missing="$missing $c"; done
[ -z "$missing" ] && ok "header has the issue's columns" || nok "header lacks:$missing"
finite_one_line $B/cone.out && ok "header and one finite data line" || nok "not a header and one finite line"
near "$(val $B/cone.out theta_w_max_deg)" 43.629125 1e-6 && [ "$(val $B/cone.out geometry)" = axisymmetric ] \
  && ok "cone 30/11.5: theta_w_max $(val $B/cone.out theta_w_max_deg)" \
  || nok "cone 30/11.5: theta_w_max $(val $B/cone.out theta_w_max_deg), geometry $(val $B/cone.out geometry)"
$EXE --geometry conical > $B/conical.out 2> /dev/null
[ "$(sed -n 2p $B/conical.out)" = "$(sed -n 2p $B/cone.out)" ] && ok "--geometry conical = axisymmetric" \
  || nok "--geometry conical differs from the default axisymmetric"
$EXE --geometry plane > $B/wedge.out 2> $B/wedge.err
finite_one_line $B/wedge.out && [ "$(val $B/wedge.out geometry)" = plane ] \
  && near "$(val $B/wedge.out theta_mass_flow_deg)" 48.08 0.01 \
  && near "$(val $B/wedge.out theta_w_ff_deg)" 45.08 0.01 \
  && ok "wedge 30/11.5: mass-flow boundary $(val $B/wedge.out theta_mass_flow_deg) (the chart), ff at 3 deg inside" \
  || nok "wedge 30/11.5: $(sed -n 2p $B/wedge.out)"

rm -rf $B/out
$EXE --out $B/out --chart-step 20 > $B/chart.out 2> $B/chart.err
if [ -s $B/out/jenike_chart.csv ] && [ -s $B/out/jenike_chart.svg ]; then
  ok "--out writes jenike_chart.csv and jenike_chart.svg"
  want="geometry,delta_deg,phi_w_deg,theta_w_max_deg,bounded,theta_c_approx_deg,theta_plane_chart_deg"
  [ "$(head -n 1 $B/out/jenike_chart.csv)" = "$want" ] && ok "chart columns" || nok "chart columns: $(head -n 1 $B/out/jenike_chart.csv)"
  cover=$(awk -F, 'NR > 1 { s[$1 "/" $2] = 1 } END { n = 0; split("30 40 50 60", d, " ");
    for (g = 0; g < 2; g++) for (k = 1; k <= 4; k++) n += ((g ? "plane" : "axisymmetric") "/" d[k]) in s; print n }' $B/out/jenike_chart.csv)
  [ "$cover" = 8 ] && ok "chart: both geometries, delta 30, 40, 50, 60" || nok "chart covers $cover of 8 (geometry, delta) pairs"
  grep -qiE '(^|,)-?(nan|inf)' $B/out/jenike_chart.csv && nok "nan/inf in the chart" || ok "chart finite"
else
  nok "--out wrote $(ls $B/out 2>/dev/null | tr '\n' ' ')"; tail -3 $B/chart.err
fi
# --chart-delta 30: the same rows as the full chart's delta 30 rows, no other (4 boundaries; the
# cheap chart of tests/check_valgrind.sh)
rm -rf $B/out30
$EXE --out $B/out30 --chart-step 20 --chart-delta 30 > $B/chart30.out 2> $B/chart30.err
if [ -s $B/out30/jenike_chart.csv ] && [ -s $B/out/jenike_chart.csv ] &&
   [ "$(awk -F, 'NR == 1 || $2 == 30' $B/out/jenike_chart.csv)" = "$(cat $B/out30/jenike_chart.csv)" ] &&
   [ "$(wc -l < $B/out30/jenike_chart.csv)" -eq 5 ]; then
  ok "--chart-delta 30: the full chart's 4 rows of delta 30, no other"
else nok "--chart-delta 30: $(wc -l < $B/out30/jenike_chart.csv 2>/dev/null) lines"; tail -3 $B/chart30.err; fi

bad() { # description, flags...
  d=$1; shift
  $EXE "$@" > $B/bad.out 2> $B/bad.err; rc=$?
  if [ $rc -ne 0 ] && [ ! -s $B/bad.out ] && [ -s $B/bad.err ]; then ok "bad input refused: $d"
  else nok "bad input accepted: $d (rc $rc, stdout $(wc -c < $B/bad.out) bytes)"; fi
}
bad "negative phi" --phi -5
bad "phi 90" --phi 90
bad "NaN phi" --phi nan
bad "infinite phi_w" --phi-w inf
bad "negative phi_w" --phi-w -1
bad "phi_w = phi" --phi 30 --phi-w 30
bad "unknown geometry" --geometry cube
bad "--ff-a without --ff-b" --ff-a 0.2
bad "rho 0" --ff-a 0.2 --ff-b 100 --rho 0
bad "negative theta_w" --theta-w -2
bad "theta_w beyond the field" --theta-w 80
bad "flow function above the ff line" --ff-a 5 --ff-b 100
bad "a wedge without a chart (delta 20) and no --theta-w" --geometry plane --phi 20 --phi-w 5
bad "chart step 0" --chart-step 0 --out $B/out0
bad "chart delta 35 (not a charted delta)" --chart-delta 35 --out $B/out0
bad "unknown flag" --frobnicate 1
# flags with no effect in the run asked for (they were ignored with exit 0)
bad "--rho without --ff-a/--ff-b" --rho 100
bad "--chart-step without --out" --chart-step 5
$EXE --help > $B/help.out 2>&1 && grep -q -- '--geometry' $B/help.out && ok "--help" || nok "--help"
exit 0
