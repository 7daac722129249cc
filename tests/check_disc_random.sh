#!/bin/sh
# The discontinuity scenes on random hoppers, not only Table 4.1's: build/hopper_study --sweep N
# --seed S runs N hoppers (theta_w 10-45, phi 20-45, phi_w 5 .. 0.9 phi deg, each with a radial
# stress field; psi_A 0.5-10 deg) as the switch scene and as the bin-hopper transition scene.
# Seed 19, 50 hoppers, n 40 (2.1 s CPU; the shared build of tests/gft.sh): >= 90% of the runs of
# each kind end "ok" (GF_OK, tractions continuous to 1e-10 at every discontinuity node), and NO
# run stops in the march: every run that is not ok is refused before it with a reason (the
# transition scene's corner discontinuity leaving up into the bin). A tracking with the default
# step that stops is run again at other steps (half, twice, a quarter: docs/moc.md sec. 11).
# The CSV has one line per run and the map file is written.
# With GF_TEST_TIER=check also 100 hoppers of seed 19 at n 40 and 80 and of seeds 1, 2, 3 at n 40
# (39 s CPU with the sweep above), none stopping in the march either (docs/moc.md sec. 11: at
# 70c3c0a, before the twice/quarter-step runs and the corner snap, 1, 1, 2, 3, 1 switch and
# 0, 2, 1, 0, 1 transition runs of these five sweeps stopped in the march, and 1 switch run of
# the 50 above).
# At 5d11529 (before the rows that end early, the robust layout and the bin refusal) the same
# seed gave 42 and 39 ok of 50 (8 switch and 11 transition runs stopped in the march).
cd "$(dirname "$0")/.." || exit 2
B=build/tests/disc_random
mkdir -p $B
. tests/gft.sh
EXE=$(gft_example hopper_study) || { echo "not ok - hopper_study builds"; cat "$GFT_BIN/hopper_study.build"; exit 0; }
sweep() { # count n max_switch_failed max_transition_failed seed
  rm -rf $B/out; $EXE --sweep $1 --seed $5 --n $2 --out $B/out > $B/s.csv 2> $B/s.err
  lines=$(($(wc -l < $B/s.csv) - 1))
  count() { awk -F, -v k="$1" -v o="$2" 'NR > 1 && $2 == k && $8 == o' $B/s.csv | wc -l; }
  so=$(count switch ok); sf=$(count switch failed); to=$(count transition ok); tr=$(count transition refused)
  tf=$(count transition failed)
  noreason=$(awk -F, 'NR > 1 && $8 == "refused" && $14 == ""' $B/s.csv | wc -l)
  badtrac=$(awk -F, 'NR > 1 && $8 == "ok" && $12 > 1e-10' $B/s.csv | wc -l)
  need=$(( ($1 * 9 + 9) / 10 ))
  if [ $lines -eq $(($1 * 2)) ] && [ $so -ge $need ] && [ $to -ge $need ] && [ $tf -le $4 ] && [ $sf -le $3 ] &&
     [ $noreason -eq 0 ] && [ $badtrac -eq 0 ] && [ -s $B/out/sweep_map.svg ] && [ -s $B/out/sweep.csv ]; then
    echo "ok - random hoppers (seed $5, $1, n $2): switch $so ok, $sf stopped in the march; transition $to ok, $tr refused before the march, $tf stopped in it; map written"
  else
    echo "not ok - random hoppers (seed $5, $1, n $2): $lines lines; switch $so ok, $sf failed (at most $3); transition $to ok, $tr refused, $tf failed (at most $4); need $need ok each; $noreason refusals without a reason, $badtrac ok runs with tractions > 1e-10"
    grep ',failed,' $B/s.csv | cut -d, -f2-6,14 | head -5
  fi
}
sweep 50 40 0 0 19
if [ "${GF_TEST_TIER:-test}" = check ]; then
  sweep 100 40 0 0 19
  sweep 100 80 0 0 19
  for seed in 1 2 3; do sweep 100 40 0 0 $seed; done
fi
