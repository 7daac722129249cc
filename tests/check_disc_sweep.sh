#!/bin/sh
# Robustness: nothing in the sweep thesis Table 4.1 (27 cases) x N in {20, 40, 80, 160} crashes,
# stalls or writes a NaN: build/hopper_study --sweep runs every case with the discontinuity
# tracker down to the outlet and prints "ok"/"not ok" per run (a run fails on any status other
# than GF_OK or on a non-finite value in any output). Outside the sanitizer passes because the
# N = 160 runs take ~0.2 s each; test_moc_disc.c covers N 20 and 40 under the sanitizers.
cd "$(dirname "$0")/.." || exit 2
B=build/tests/disc_sweep
mkdir -p $B
. tests/gft.sh
if ! EXE=$(gft_example hopper_study); then
  echo "not ok - hopper_study builds"; cat "$GFT_BIN/hopper_study.build"; exit 0
fi
echo "ok - hopper_study builds"
$EXE --sweep 20,40,80,160 > $B/sweep.out 2> $B/sweep.err
rc=$?
runs=$(grep -c '^ok - ' $B/sweep.out)
bad=$(grep -c '^not ok - ' $B/sweep.out)
if [ "$rc" -eq 0 ] && [ "$runs" -eq 108 ] && [ "$bad" -eq 0 ]; then
  echo "ok - Table 4.1 x N 20/40/80/160: 108 of 108 runs track to the outlet, no NaN"
else
  echo "not ok - sweep: exit $rc, $runs ok, $bad failed"; grep '^not ok' $B/sweep.out | head -5
fi
# a bad entry anywhere in the list is refused before any run: exit 2, a message, no stdout line
# (a bad second entry was found only after the first N's 27 status lines had been printed)
for l in 20,x 4,,6 4,2001; do
  $EXE --sweep $l > $B/bad.out 2> $B/bad.err; rc=$?
  if [ $rc -eq 2 ] && [ -s $B/bad.err ] && [ ! -s $B/bad.out ]; then echo "ok - bad --sweep list '$l' rejected, nothing printed"
  else echo "not ok - bad --sweep list '$l': exit $rc, $(wc -l < $B/bad.out) stdout lines"; fi
done
# a flag the mode does not read is refused (exit 2, nothing printed), not ignored: --n and --out
# with a list of N (the list gives the N, the list mode writes no files), --psi-a with --seed
# (each random hopper draws its psi_A); all three ran with exit 0 and no effect
for a in "--sweep 4 --n 10" "--sweep 4 --out $B/none" "--sweep 1 --seed 1 --n 4 --psi-a 3"; do
  # shellcheck disable=SC2086
  $EXE $a > $B/bad.out 2> $B/bad.err; rc=$?
  if [ $rc -eq 2 ] && [ -s $B/bad.err ] && [ ! -s $B/bad.out ]; then echo "ok - hopper_study $a: refused"
  else echo "not ok - hopper_study $a: exit $rc, $(wc -l < $B/bad.out) stdout lines"; fi
done
