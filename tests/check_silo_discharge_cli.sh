#!/bin/sh
# build/silo --discharge command line: a CSV header with the promised columns and
# exactly one data line; --out writes wall_t.csv, probes.csv (exactly t_s,sigma_n_transition_Pa,
# sigma_n_outlet_Pa), flow.csv, VTK snapshots and the SVG plots, no nan/inf; --help documents
# the discharge flags; bad discharge input exits non-zero with a message and no data line.
# A coarse scene (b = 1 m, 6 m bin, 4 x (12 + 12) elements, 0.2 s) keeps it fast.
cd "$(dirname "$0")/.." || exit 2
B=build/tests/silo_discharge_cli
mkdir -p $B
. tests/gft.sh
if ! EXE=$(gft_example silo); then
  echo "not ok - silo (discharge) builds"; cat "$GFT_BIN/silo.build"; exit 0
fi
ok() { echo "ok - silo --discharge: $1"; }
nok() { echo "not ok - silo --discharge: $1"; }
SCENE="--discharge --half-width 1 --bin-height 6 --nx 4 --ny 12 --nh 12 --t-end 0.2 --settle 0.02 --ramp 0.1"
rm -rf $B/out
# shellcheck disable=SC2086
if $EXE $SCENE --probe-every 5 --snapshots 4 --out $B/out > $B/run.out 2> $B/run.err; then
  lines=$(wc -l < $B/run.out); hdr=$(head -n 1 $B/run.out); miss=""
  for c in elements dofs steps newton_iterations max_wall_sigma_n_Pa outlet_flow_m2_s seconds; do
    echo "$hdr" | tr ',' '\n' | grep -qx "$c" || miss="$miss $c"
  done
  if [ "$lines" -eq 2 ] && [ -z "$miss" ]; then ok "header + one data line"; else nok "$lines lines, missing:$miss"; fi
  nf=$(echo "$hdr" | awk -F, '{print NF}'); nd=$(sed -n 2p $B/run.out | awk -F, '{print NF}')
  [ "$nf" = "$nd" ] && ok "data line has as many fields as the header" || nok "fields $nd vs $nf"
  q=$(sed -n 2p $B/run.out | cut -d, -f6)
  awk -v q="$q" 'BEGIN { exit !(q > 0) }' && ok "outlet flow positive ($q m^2/s)" || nok "outlet flow '$q'"
  # the transition probe (mean over the top 10% of the hopper wall) rises on opening (sec. 5.7)
  col=$(echo "$hdr" | tr ',' '\n' | grep -nx transition_max_over_static | cut -d: -f1)
  rise=$(sed -n 2p $B/run.out | cut -d, -f"${col:-999}")
  awk -v r="$rise" 'BEGIN { exit !(r > 1) }' && ok "transition probe rises on opening (max/static $rise)" || nok "transition_max_over_static '$rise'"
  [ "$(head -n 1 $B/out/probes.csv)" = "t_s,sigma_n_transition_Pa,sigma_n_outlet_Pa" ] && ok "probes.csv columns" || nok "probes.csv header '$(head -n 1 $B/out/probes.csv)'"
  np=$(($(wc -l < $B/out/probes.csv) - 1))
  [ "$np" -eq 41 ] && ok "probes.csv: a row every 5 steps plus t = 0 (41 rows)" || nok "probes.csv has $np rows"
  head -n 1 $B/out/wall_t.csv | grep -q '^t_s,y_m,' && grep -q sigma_n_Pa $B/out/wall_t.csv && ok "wall_t.csv columns" || nok "wall_t.csv header"
  nt=$(tail -n +2 $B/out/wall_t.csv | cut -d, -f1 | sort -u | wc -l)
  [ "$nt" -ge 5 ] && ok "wall_t.csv holds $nt saved times" || nok "wall_t.csv holds $nt times"
  [ "$(head -n 1 $B/out/flow.csv)" = "t_s,outlet_flow_m2_s,top_inflow_m2_s" ] && ok "flow.csv columns" || nok "flow.csv header"
  ls $B/out/fields_*.vtk > /dev/null 2>&1 && grep -q velocity_m_s $B/out/fields_01.vtk && ok "VTK snapshots with velocity" || nok "VTK snapshots"
  grep -q '</svg>' $B/out/wall_pressure_t.svg 2>/dev/null && grep -q '</svg>' $B/out/probes.svg 2>/dev/null && ok "SVG plots" || nok "SVG plots"
  if grep -rilE '(^|[^a-z])(nan|inf)([^a-z]|$)' $B/out/*.csv $B/run.out > /dev/null 2>&1; then nok "nan/inf in output"; else ok "no nan/inf"; fi
else
  nok "scene exits non-zero"; cat $B/run.err
fi
# "the axis velocity the largest" in the flow of the default (thesis) scene, over the last 10%
# of the steps ([0.9, 1] s). min_axis_over_max_outlet_speed is the smallest per-step ratio
# |v axis node| / max |v outlet node| of that window; outlet_axis_speed_m_s and
# outlet_other_max_speed_m_s are the window means of the axis node and of the fastest other
# outlet node. The accurately solved step equations do NOT have the axis node fastest at every
# step (min ratio 0.998483 by Newton, and by the modified solver converged to rtol = vtol =
# 1e-10: docs/discharge.md sec. 14), so "ratio >= 1" would check a solver tolerance. What they
# do have is the axis node fastest to within the time discretisation's effect on those speeds:
# the check asserts
#     min_axis_over_max_outlet_speed >= 1 - delta,
#     delta = (|va(dt) - va(2 dt)| + |vo(dt) - vo(2 dt)|) / vo(dt),
# va, vo the two window means at the default dt 1e-3 and at 2e-3 (backward Euler is first
# order: the difference of the two runs estimates the dt run's error of each mean). Every-step
# ratio >= 1 - delta implies the same for the window means (va >= (1 - delta) vo). delta is an
# estimate, not a bound: this rule's flow does not converge in dt (docs/discharge.md sec. 13;
# dt 5e-4 moves va by 0.054 m/s, more than 2e-3 does), and the smaller estimate makes the check
# the stricter. Measured (build/silo --discharge --t-end 1 [--dt 2e-3]): va 1.44676 / 1.43222,
# vo 1.44663 / 1.43612 m/s, delta 0.0173, min ratio 0.998483. It fails where the model puts the
# maximum off the axis: --viscosity 1e4 gives min ratio 0.968 against delta 0.0077 (va 0.11437,
# vo 0.11705 m/s: the off-axis node 2.3% faster on average; docs/discharge.md sec. 5). And
# delta < 0.1: a larger estimate could not tell the axis from an off-axis maximum of the size the
# model has at that viscosity on the sec. 5 scene (10%). ~18 CPU s. make check also runs it at
# --viscosity 1e4 and asserts that it fails there.
# axis_check TAG [FLAGS]: the two runs of the default scene (with FLAGS), then the inequality;
# returns 0 when it holds, 1 when not, 2 when a run fails; the measured values in $axis_msg.
axis_check() {
  t=$1; shift
  # shellcheck disable=SC2086
  if ! $EXE --discharge --t-end 1 "$@" > $B/$t.out 2> $B/$t.err ||
     ! $EXE --discharge --t-end 1 --dt 2e-3 "$@" > $B/${t}2.out 2> $B/${t}2.err; then
    axis_msg="runs exit non-zero: $(cat $B/$t.err $B/${t}2.err)"; return 2
  fi
  hdr=$(head -n 1 $B/$t.out)
  cm=$(echo "$hdr" | tr ',' '\n' | grep -nx min_axis_over_max_outlet_speed | cut -d: -f1)
  ca=$(echo "$hdr" | tr ',' '\n' | grep -nx outlet_axis_speed_m_s | cut -d: -f1)
  co=$(echo "$hdr" | tr ',' '\n' | grep -nx outlet_other_max_speed_m_s | cut -d: -f1)
  mr=$(sed -n 2p $B/$t.out | cut -d, -f"${cm:-999}")
  va=$(sed -n 2p $B/$t.out | cut -d, -f"${ca:-999}"); va2=$(sed -n 2p $B/${t}2.out | cut -d, -f"${ca:-999}")
  vo=$(sed -n 2p $B/$t.out | cut -d, -f"${co:-999}"); vo2=$(sed -n 2p $B/${t}2.out | cut -d, -f"${co:-999}")
  q=$(sed -n 2p $B/$t.out | cut -d, -f6)
  delta=$(awk -v a="$va" -v a2="$va2" -v o="$vo" -v o2="$vo2" 'function abs(x) { return x < 0 ? -x : x }
    BEGIN { if (o > 0) printf "%.6g", (abs(a - a2) + abs(o - o2)) / o; else print "none" }')
  axis_msg="min per-step ratio $mr, 1 - delta $(awk -v d="$delta" 'BEGIN { print 1 - d }') (delta $delta; means $va vs $vo m/s, at 2 dt $va2 vs $vo2), outflow $q m^2/s"
  awk -v r="$mr" -v d="$delta" -v a="$va" -v o="$vo" -v q="$q" \
    'BEGIN { exit !(d != "none" && d + 0 < 0.1 && r >= 1 - d && a >= (1 - d) * o && q > 0) }'
}
axis_check default; rc=$?
[ $rc -eq 0 ] && ok "default scene, t 0.9-1 s: axis outlet node fastest to within the dt estimate: $axis_msg" || nok "default scene, axis fastest to within the dt estimate: $axis_msg"
# make check: the same check on the scene where the model's maximum is off the axis must fail
# (~13 CPU s more)
if [ "${GF_TEST_TIER:-test}" = check ]; then
  axis_check viscous --viscosity 1e4; rc=$?
  [ $rc -eq 1 ] && ok "the axis check fails at --viscosity 1e4 (the maximum off the axis): $axis_msg" || nok "the axis check at --viscosity 1e4 should fail (exit $rc): $axis_msg"
fi
$EXE --help > $B/help.out 2>&1
miss=""
for f in --discharge --dt --t-end --ramp --settle --viscosity --friction --smooth-v --flow-rule --probe-every --snapshots --no-vtk; do
  grep -q -- "$f" $B/help.out || miss="$miss $f"
done
[ -z "$miss" ] && ok "--help documents the discharge flags" || nok "--help misses:$miss"
for args in "--dt 0" "--dt 2" "--t-end 0" "--ramp -1" "--friction foo" "--probe-every 0" "--viscosity nan" "--dt" "--flow-rule bogus" "--flow-rule"; do
  # shellcheck disable=SC2086
  $EXE --discharge $args > $B/bad.out 2> $B/bad.err; rc=$?
  if [ $rc -ne 0 ] && [ ! -s $B/bad.out ] && [ -s $B/bad.err ]; then ok "rejects '$args'"; else nok "'$args': exit $rc"; fi
done
# smooth friction and a frictionless wall also run
# shellcheck disable=SC2086
$EXE $SCENE --friction smooth > $B/smooth.out 2>&1 && [ "$(wc -l < $B/smooth.out)" -eq 2 ] && ok "--friction smooth runs" || nok "--friction smooth"
# shellcheck disable=SC2086
$EXE $SCENE --mu-w 0 > $B/mu0.out 2>&1 && [ "$(wc -l < $B/mu0.out)" -eq 2 ] && ok "--mu-w 0 runs" || nok "--mu-w 0"
# --flow-rule coaxial (GF_FEM_FLOW_COAXIAL: the dilatant flow without the non-coaxial rotation
# term, implicit return; filling and discharge) on the coarse scene: exit 0, one data line, a finite positive outlet
# flow, flow_rule column "coaxial" (the default run above says "double_shearing"). ~1 CPU s.
# shellcheck disable=SC2086
if $EXE $SCENE --flow-rule coaxial > $B/coax.out 2> $B/coax.err; then
  q=$(sed -n 2p $B/coax.out | cut -d, -f6)
  hdr=$(head -n 1 $B/coax.out)
  col=$(echo "$hdr" | tr ',' '\n' | grep -nx flow_rule | cut -d: -f1)
  fr=$(sed -n 2p $B/coax.out | cut -d, -f"${col:-999}")
  fr0=$(sed -n 2p $B/run.out | cut -d, -f"${col:-999}")
  # q - q == 0 only for a finite number (awk reads nan/inf as such or as 0, which fails q > 0)
  if [ "$(wc -l < $B/coax.out)" -eq 2 ] && awk -v q="$q" 'BEGIN { exit !(q > 0 && q - q == 0 && q < 1e30) }'; then
    ok "--flow-rule coaxial runs, outlet flow $q m^2/s"
  else
    nok "--flow-rule coaxial: outlet flow '$q', $(wc -l < $B/coax.out) lines"
  fi
  [ "$fr" = coaxial ] && [ "$fr0" = double_shearing ] && ok "flow_rule column (coaxial / default double_shearing)" || nok "flow_rule column '$fr' / default '$fr0'"
else
  nok "--flow-rule coaxial exits non-zero"; cat $B/coax.err
fi
# the flow rule is the material's (gf_fem_static_params.flow_rule): the static filling takes it too
$EXE --static --nx 4 --ny 12 --flow-rule coaxial > $B/coax_static.out 2>&1 && [ "$(wc -l < $B/coax_static.out)" -eq 2 ] && ok "--static --flow-rule coaxial runs" || nok "--static --flow-rule coaxial: $(tail -n 1 $B/coax_static.out)"
$EXE --discharge --flow-rule bogus > $B/bad.out 2> $B/bad.err; rc=$?
[ $rc -eq 2 ] && grep -q -- "--flow-rule" $B/bad.err && ok "--flow-rule bogus: exit 2, '$(head -n 1 $B/bad.err)'" || nok "--flow-rule bogus: exit $rc, stderr '$(head -n 1 $B/bad.err)'"
# --g 0 (documented >= 0) with no surcharge: the static fill has no load and factorizes nothing,
# which the discharge took for "static solver not solved (call gf_fem_static_solve first)" (exit
# 1); both geometries run: exit 0, one data line, no nan/inf, no flow
for g in plane axisymmetric; do
  $EXE --discharge --g 0 --geometry $g --nx 2 --ny 4 --t-end 0.02 --settle 0.005 --ramp 0.005 > $B/g0.out 2> $B/g0.err; rc=$?
  q=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "outlet_flow_m2_s") k = i } NR == 2 { print $k }' $B/g0.out)
  if [ $rc -eq 0 ] && [ "$(wc -l < $B/g0.out)" -eq 2 ] && ! grep -qiE '(^|,)[-+]?(nan|inf)' $B/g0.out && [ "$q" = 0 ]; then
    ok "--g 0 --geometry $g: runs, outlet flow 0"
  else nok "--g 0 --geometry $g: exit $rc, outlet flow '$q': $(head -c 120 $B/g0.err)"; fi
done
# a flat-bottomed bin (--hopper-angle 0) has no hopper wall node for the two probes: their columns
# (and the ratio) are empty, not a 0 Pa the run never measured; the other columns are filled
$EXE --discharge --hopper-angle 0 --nx 2 --ny 4 --t-end 0.02 --settle 0.005 --ramp 0.005 > $B/flat.out 2> $B/flat.err; rc=$?
pr=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i ~ /^sigma_n_(transition|outlet)/ || $i == "transition_max_over_static") k[i] = 1 }
              NR == 2 { for (i in k) if ($i != "") bad = bad " " i; print (bad == "" ? "empty" : "filled:" bad) }' $B/flat.out)
if [ $rc -eq 0 ] && [ "$(wc -l < $B/flat.out)" -eq 2 ] && [ "$pr" = empty ]; then ok "flat-bottomed bin: probe columns empty (no hopper wall)"
else nok "flat-bottomed bin: exit $rc, probe columns $pr"; fi
exit 0
