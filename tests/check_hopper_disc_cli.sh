#!/bin/sh
# build/hopper discontinuity flags (issue 4): --switch DEG prints a header and one data line;
# with --out it writes discontinuity.csv with EXACTLY the columns
# x_m,y_m,eta_rad,p_plus_Pa,psi_plus_rad,p_minus_Pa,psi_minus_rad (one row per discontinuity
# node), wall.csv, axis.csv, mesh.svg, stress.svg, velocity.svg, none with nan/inf;
# --switch < 0 (a fan) is refused with exit 2; --scene transition: see below.
cd "$(dirname "$0")/.." || exit 2
B=build/tests/hopper_disc_cli
mkdir -p $B
EXE=$B/hopper
if ! ${CC:-cc} -O2 -I. examples/hopper.c -o $EXE -lm > $B/build.log 2>&1; then
  echo "not ok - hopper builds"; cat $B/build.log; exit 0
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
# writes the plane's discontinuity.csv (one row per plane node, n + 1) and is refused at the wall
# corner (exit 2, the untracked corner discontinuity named); the compatible verification scene
# runs and writes every file.
rm -rf $B/tr
$EXE --scene transition --n 20 --out $B/tr > $B/tr.out 2> $B/tr.err; rc=$?
h=$(head -n 1 $B/tr/discontinuity.csv 2>/dev/null)
rows=$(($(wc -l < $B/tr/discontinuity.csv 2>/dev/null || echo 0) - 1))
[ $rc -eq 2 ] && grep -q "corner" $B/tr.err && [ "$h" = "x_m,y_m,eta_rad,p_plus_Pa,psi_plus_rad,p_minus_Pa,psi_minus_rad" ] && [ "$rows" = 21 ] \
  && echo "ok - --scene transition (case 1): plane written ($rows rows), wall corner refused (exit 2)" \
  || echo "not ok - --scene transition (case 1): rc $rc, header '$h', rows $rows"
rm -rf $B/trc
if $EXE --scene transition --shear compatible --theta-w 5 --phi-w 0 --n 20 --out $B/trc > $B/trc.out 2> $B/trc.err; then
  miss=""
  for f in discontinuity.csv wall.csv axis.csv mesh.svg stress.svg; do [ -s $B/trc/$f ] || miss="$miss $f"; done
  rows=$(($(wc -l < $B/trc/discontinuity.csv) - 1))
  ratio=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "p_ratio_axis") k = i } NR == 2 { print $k }' $B/trc.out)
  [ -z "$miss" ] && [ "$rows" = 21 ] && awk -v r="$ratio" 'BEGIN { exit !(r > 3 - 1e-12 && r < 3 + 1e-12) }' \
    && echo "ok - --scene transition --shear compatible: files, 21 plane rows, p-/p+ = 3 on the axis" \
    || echo "not ok - --scene transition compatible: missing '$miss', rows $rows, ratio '$ratio'"
  if grep -qi 'nan\|inf' $B/trc/*.csv; then echo "not ok - transition: nan/inf in the CSVs"; else echo "ok - transition: no nan/inf"; fi
else
  echo "not ok - --scene transition --shear compatible fails"; cat $B/trc.err
fi
$EXE --switch 0 --n 20 > $B/zero.out 2>&1 && [ "$(wc -l < $B/zero.out)" -eq 2 ] && echo "ok - --switch 0: the continuous field" || echo "not ok - --switch 0"
