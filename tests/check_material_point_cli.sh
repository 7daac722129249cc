#!/bin/sh
# build/material_point command line, bad input: a message on stderr, exit 2 and no data line, also
# for a flag the chosen path does not read (--rotation-rate and --compression are the
# rotating-biaxial path's: with the default simple shear they were ignored with exit 0), and an
# --E so large beside --sigma-v that the stress is lost to rounding; the path flags on their own
# path run. Cost: the shared link of build/material_point and ~0.1 s of runs.
cd "$(dirname "$0")/.." || exit 2
B=build/tests/material_point_cli
mkdir -p $B
. tests/gft.sh
if ! EXE=$(gft_example material_point); then
  echo "not ok - material_point builds"; cat "$GFT_BIN/material_point.build"; exit 0
fi
ok() { echo "ok - material_point: $1"; }
nok() { echo "not ok - material_point: $1"; }
bad() { # description, args...
  d=$1; shift
  "$EXE" "$@" > $B/bad.out 2> $B/bad.err; rc=$?
  if [ $rc -eq 2 ] && [ ! -s $B/bad.out ] && [ -s $B/bad.err ]; then ok "refuses $d"
  else nok "refuses $d (rc $rc, stdout $(wc -l < $B/bad.out) lines)"; fi
}
bad "--levels 1" --levels 1
bad "--dilatancy above --phi" --phi 30 --dilatancy 31
bad "an unknown path" --path twist
bad "--rotation-rate in simple shear" --levels 2 --rotation-rate 10
bad "--compression in simple shear" --levels 2 --compression 0.1
# E rate dt above 1e12 sigma_v: the start state is rounded away (E 1e30 printed sxx = syy = sxy =
# 0, every step at the apex, exit 0; the exact simple-shear stress is about 1e4 Pa)
bad "--E 1e30 (the stress lost to rounding)" --levels 2 --E 1e30
if $EXE --levels 2 --path rotating-biaxial --rotation-rate 10 --compression 0.1 > $B/ok.out 2> $B/ok.err &&
   [ "$(wc -l < $B/ok.out)" -eq 2 ]; then ok "--rotation-rate, --compression on the rotating-biaxial path run"
else nok "--rotation-rate, --compression on the rotating-biaxial path: $(head -c 120 $B/ok.err)"; fi
exit 0
