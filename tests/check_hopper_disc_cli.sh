#!/bin/sh
# build/hopper discontinuity flags: --switch DEG prints a header and one data line;
# with --out it writes discontinuity.csv with EXACTLY the columns
# x_m,y_m,eta_rad,p_plus_Pa,psi_plus_rad,p_minus_Pa,psi_minus_rad (one row per discontinuity
# node), wall.csv, axis.csv, mesh.svg, stress.svg, velocity.svg, none with nan/inf;
# --switch < 0 (a fan) is refused with exit 2; --scene transition: see below (the same contract
# columns, then line,type).
cd "$(dirname "$0")/.." || exit 2
B=build/tests/hopper_disc_cli
mkdir -p $B
. tests/gft.sh
if ! EXE=$(gft_example hopper); then
  echo "not ok - hopper builds"; cat "$GFT_BIN/hopper.build"; exit 0
fi
rm -rf $B/out
if $EXE --switch 5 --n 20 --out $B/out > $B/sw.out 2> $B/sw.err; then
  [ "$(wc -l < $B/sw.out)" -eq 2 ] && ok=1 || ok=0
  [ $ok = 1 ] && echo "ok - --switch 5: header + one data line" || echo "not ok - --switch 5: $(wc -l < $B/sw.out) lines"
  h=$(head -n 1 $B/out/discontinuity.csv)
  [ "$h" = "x_m,y_m,eta_rad,p_plus_Pa,psi_plus_rad,p_minus_Pa,psi_minus_rad" ] && echo "ok - discontinuity.csv columns" \
    || echo "not ok - discontinuity.csv header '$h'"
  nd=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "discontinuity_nodes") k = i } NR == 2 { print $k }' $B/sw.out)
  rows=$(($(wc -l < $B/out/discontinuity.csv) - 1))
  [ "$rows" = "$nd" ] && [ "$rows" -gt 50 ] && echo "ok - one row per discontinuity node ($rows)" || echo "not ok - rows $rows vs nodes '$nd'"
  miss=""
  for f in wall.csv axis.csv mesh.svg stress.svg velocity.svg; do [ -s $B/out/$f ] || miss="$miss $f"; done
  [ -z "$miss" ] && echo "ok - --out files written" || echo "not ok - missing:$miss"
  if grep -qi 'nan\|inf' $B/out/*.csv; then echo "not ok - nan/inf in the CSVs"; else echo "ok - no nan/inf"; fi
else
  echo "not ok - --switch 5 fails"; cat $B/sw.err
fi
$EXE --switch -2 --n 20 > $B/fan.out 2> $B/fan.err; rc=$?
[ $rc -eq 2 ] && grep -q fan $B/fan.err && [ ! -s $B/fan.out ] && echo "ok - --switch -2: a fan, refused (exit 2)" || echo "not ok - --switch -2: rc $rc"
# --scene transition (granflow_moc.h TRANSITION SCENE): the thesis case (Janssen wall shear)
# tracks the wall-corner discontinuity: exit 0, discontinuity.csv starts with EXACTLY the contract
# columns (then line,type: line 0 = the plane, 1 = the corner discontinuity from L_N, ...), one
# row per discontinuity node (the data line's discontinuity_nodes: n + 1 plane rows plus the
# tracked ones), every file written, no nan/inf; the compatible verification scene runs too.
rm -rf $B/tr
C="x_m,y_m,eta_rad,p_plus_Pa,psi_plus_rad,p_minus_Pa,psi_minus_rad"
if $EXE --scene transition --n 20 --out $B/tr > $B/tr.out 2> $B/tr.err; then
  h=$(head -n 1 $B/tr/discontinuity.csv | cut -d, -f1-7)
  nd=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "discontinuity_nodes") k = i } NR == 2 { print $k }' $B/tr.out)
  rows=$(($(wc -l < $B/tr/discontinuity.csv) - 1))
  plane=$(awk -F, 'NR > 1 && $8 == 0 && $9 == "plane"' $B/tr/discontinuity.csv | wc -l)
  corner=$(awk -F, 'NR > 1 && $8 == 1 && $9 == "beta"' $B/tr/discontinuity.csv | wc -l)
  [ "$h" = "$C" ] && [ "$rows" = "$nd" ] && [ "$plane" -eq 21 ] && [ "$corner" -gt 20 ] && [ "$(wc -l < $B/tr.out)" -eq 2 ] \
    && echo "ok - --scene transition (case 1): tracked, discontinuity.csv contract columns, $rows rows ($plane plane, $corner corner discontinuity)" \
    || echo "not ok - --scene transition (case 1): header '$h', rows $rows vs '$nd', plane $plane, corner $corner"
  miss=""
  for f in wall.csv axis.csv mesh.svg stress.svg velocity.svg; do [ -s $B/tr/$f ] || miss="$miss $f"; done
  [ -z "$miss" ] && echo "ok - --scene transition (case 1): --out files written" || echo "not ok - transition missing:$miss"
  if grep -qi 'nan\|inf' $B/tr/*.csv; then echo "not ok - transition (case 1): nan/inf in the CSVs"; else echo "ok - transition (case 1): no nan/inf"; fi
else
  echo "not ok - --scene transition (case 1) fails"; cat $B/tr.err
fi
# the smooth 5 deg hopper (phi_w 0) with the Janssen plane: a small corner jump, tracked
$EXE --scene transition --theta-w 5 --phi-w 0 --n 20 > $B/fan2.out 2> $B/fan2.err; rc=$?
[ $rc -eq 0 ] && echo "ok - --scene transition --theta-w 5 --phi-w 0: tracked (psi- 0 < psi_w 5 deg at the corner)" \
  || { echo "not ok - --scene transition --theta-w 5 --phi-w 0: rc $rc"; cat $B/fan2.err; }
rm -rf $B/trc
if $EXE --scene transition --shear compatible --theta-w 5 --phi-w 0 --n 20 --out $B/trc > $B/trc.out 2> $B/trc.err; then
  miss=""
  for f in discontinuity.csv wall.csv axis.csv mesh.svg stress.svg; do [ -s $B/trc/$f ] || miss="$miss $f"; done
  rows=$(($(wc -l < $B/trc/discontinuity.csv) - 1))
  ratio=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "p_ratio_axis") k = i } NR == 2 { print $k }' $B/trc.out)
  h=$(head -n 1 $B/trc/discontinuity.csv | cut -d, -f1-7)
  [ -z "$miss" ] && [ "$rows" = 21 ] && [ "$h" = "$C" ] && awk -v r="$ratio" 'BEGIN { exit !(r > 3 - 1e-12 && r < 3 + 1e-12) }' \
    && echo "ok - --scene transition --shear compatible: files, 21 plane rows, p-/p+ = 3 on the axis" \
    || echo "not ok - --scene transition compatible: missing '$miss', rows $rows, ratio '$ratio'"
  if grep -qi 'nan\|inf' $B/trc/*.csv; then echo "not ok - transition: nan/inf in the CSVs"; else echo "ok - transition: no nan/inf"; fi
else
  echo "not ok - --scene transition --shear compatible fails"; cat $B/trc.err
fi
$EXE --switch 0 --n 20 > $B/zero.out 2>&1 && [ "$(wc -l < $B/zero.out)" -eq 2 ] && echo "ok - --switch 0: the continuous field" || echo "not ok - --switch 0"
# A vanishing incompatibility (the discontinuity tends to a characteristic): the command that
# stopped with "iteration did not converge" at a discontinuity node (731dba9: at 1e-3 .. 1e-6 deg,
# n 80 and 160) runs: one data line, tractions continuous to 1e-10, the wall pressure ratio at D
# within 1e-4 of 1 (tests/test_moc_disc.c shows the jump linear in psi_A down to 1e-6 deg).
$EXE --theta-w 23 --phi-w 11.5 --phi 30 --n 160 --switch 0.001 > $B/tiny.out 2> $B/tiny.err; rc=$?
tr=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "max_rel_traction") k = i; if ($i == "p_ratio_D") r = i } }
     NR == 2 { print $k, $r }' $B/tiny.out)
if [ $rc -eq 0 ] && [ "$(wc -l < $B/tiny.out)" -eq 2 ] && echo "$tr" | awk '{ exit !($1 < 1e-10 && $2 > 1 - 1e-4 && $2 < 1) }'; then
  echo "ok - --switch 0.001 --n 160 (case 1): tracked, traction and p ratio at D: $tr"
else
  echo "not ok - --switch 0.001 --n 160: rc $rc, '$tr'"; head -c 300 $B/tiny.err
fi
# No data line on failure: a scene refused before the march (the corner discontinuity would leave
# up into the bin) and one that stops in it (test_moc_disc.c's half-step scene with the step
# ratio 1 given explicitly, so not rerun: GF_ENOCONV at a discontinuity node of strip 2): exit
# != 0, the reason on stderr, nothing on stdout. Both must fail here (a run of either that
# finishes fails the check).
for a in "--scene transition --theta-w 39.829 --phi-w 28.180 --phi 31.329 --n 40" \
         "--switch 2.6351148698607605 --theta-w 44.441416452744555 --phi 43.367845412957735 --phi-w 34.193883181452968 --n 40 --step-ratio 1"; do
  # shellcheck disable=SC2086
  $EXE $a > $B/fail.out 2> $B/fail.err; rc=$?
  if [ $rc -ne 0 ] && [ ! -s $B/fail.out ] && grep -q '^error: ' $B/fail.err; then
    echo "ok - $a: exit $rc, no data line ($(head -c 90 $B/fail.err))"
  else
    echo "not ok - $a: exit $rc with $(wc -l < $B/fail.out) stdout lines (a refusal or a stop was expected)"
  fi
done
# The same scene with the default step: the stop is rerun at half the step and the run prints
# the header and one data line.
$EXE --switch 2.6351148698607605 --theta-w 44.441416452744555 --phi 43.367845412957735 --phi-w 34.193883181452968 --n 40 > $B/rerun.out 2> $B/rerun.err; rc=$?
[ $rc -eq 0 ] && [ "$(wc -l < $B/rerun.out)" -eq 2 ] && echo "ok - the half-step scene with the default step: rerun, one data line" || echo "not ok - the half-step scene with the default step: exit $rc"
# The coarsest documented n (2 and 3; --help: 1 <= N, the tracker 2 .. 20000) in both tracked
# scenes: the tracker's default corner_size 0.1/n^2 (0.025, 0.011) must pass its own range check
# (it was refused with GF_EINVAL "step_ratio, corner_size or disc_tol out of range", exit 2, at
# n 2 and 3 while n 4 ran): exit 0, a header and one data line without nan/inf.
for a in "--switch 5 --n 2" "--switch 5 --n 3" "--scene transition --n 2" "--scene transition --n 3"; do
  # shellcheck disable=SC2086
  $EXE $a > $B/coarse.out 2> $B/coarse.err; rc=$?
  if [ $rc -eq 0 ] && [ "$(wc -l < $B/coarse.out)" -eq 2 ] && ! grep -qiE '(^|,)[-+]?(nan|inf)' $B/coarse.out; then
    echo "ok - $a: runs (one data line)"
  else
    echo "not ok - $a: exit $rc, $(wc -l < $B/coarse.out) stdout lines: $(head -c 120 $B/coarse.err)"
  fi
done
# --shear compatible on the default hopper (psi_w 40.5 deg above 45 - phi/2 = 30 deg): refused
# before the march with that reason (it was refused as a corner discontinuity "would leave at
# eta = 6.36e-15 deg >= 0, up into the bin", a discontinuity this shear does not have)
$EXE --scene transition --shear compatible --n 10 > $B/cmp.out 2> $B/cmp.err; rc=$?
if [ $rc -eq 2 ] && [ ! -s $B/cmp.out ] && grep -q 'compatible shear needs psi_w' $B/cmp.err; then
  echo "ok - --scene transition --shear compatible (default hopper): refused, psi_w above 45 - phi/2"
else
  echo "not ok - --scene transition --shear compatible (default hopper): exit $rc: $(head -c 120 $B/cmp.err)"
fi
# A flag another scene reads is refused (exit 2, no data line), not silently ignored: each of
# these ran with exit 0 and the flag had no effect (the switch scene's --start outlet printed
# the same line as the top start)
for a in "--switch 5 --scene transition" "--switch 5 --start outlet" "--switch 5 --richardson" \
         "--switch 5 --velocity" "--switch 5 --h-bin 5" "--scene transition --no-exact" \
         "--scene transition --regions 3" "--h-bin 5" "--step-ratio 2" "--shear compatible"; do
  # shellcheck disable=SC2086
  $EXE $a --n 10 > $B/flag.out 2> $B/flag.err; rc=$?
  if [ $rc -eq 2 ] && [ ! -s $B/flag.out ] && grep -q '^error: ' $B/flag.err; then echo "ok - $a: refused ($(head -c 80 $B/flag.err))"
  else echo "not ok - $a: exit $rc, $(wc -l < $B/flag.out) stdout lines"; fi
done
# --solver reaches the tracked scenes' node solvers (it was dropped): fixed-point changes the
# switch scene's iterations per discontinuity node
a=$($EXE --switch 5 --n 10 | awk -F, 'NR == 2 { print $11 }'); b=$($EXE --switch 5 --n 10 --solver fixed-point | awk -F, 'NR == 2 { print $11 }')
[ -n "$a" ] && [ -n "$b" ] && [ "$a" != "$b" ] && echo "ok - --switch with --solver fixed-point: $b iterations per node (newton $a)" ||
  echo "not ok - --switch --solver fixed-point: iterations per node '$b' vs newton '$a'"
