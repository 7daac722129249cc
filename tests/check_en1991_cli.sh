#!/bin/sh
# The command-line contract of examples/en1991.c: the issue's columns, one data line, the worked
# example (z0 = 6.07 m, p_vf(8 m) = 69.24 kPa), --out writes profile.csv and hopper.csv with the
# issue's columns and an SVG, --n-form printed changes n_e of a wedge only, bad input -> exit 2
# and no data line. Cost: < 1 s.
cd "$(dirname "$0")/.." || exit 2
B=build/tests/en1991_cli
mkdir -p $B
if ! ${CC:-cc} -std=c99 -pedantic -Wall -Wextra -Werror -O2 -I. examples/en1991.c -o $B/en1991 -lm > $B/build.log 2>&1; then
  echo "not ok - en1991 cli: examples/en1991.c builds"; cat $B/build.log; exit 0
fi
ok() { echo "ok - en1991 cli: $1"; }
nok() { echo "not ok - en1991 cli: $1"; }
col() { head -n 1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
val() { sed -n 2p "$1" | cut -d, -f"$(col "$1" "$2")"; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; }

$B/en1991 --shape circular --dc 5 --hc 8 --gamma 16000 --K 0.45 --mu 0.458 --phi-r 36 \
  --hopper conical --beta 25 --hh 5.3612673 --mu-h 0.35 --phi-i 30 --out $B/out > $B/ex.out 2> $B/ex.err; rc=$?
[ $rc -eq 0 ] && ok "worked example exits 0" || { nok "worked example exits 0 (rc $rc)"; cat $B/ex.err; }
missing=""
for c in z0_m class C_h C_w p_hf_transition_Pa p_vf_transition_Pa hopper n_f n_e; do
  [ -n "$(col $B/ex.out $c)" ] || missing="$missing $c"
done
[ -z "$missing" ] && ok "header has the issue's columns" || nok "header lacks:$missing"
[ "$(wc -l < $B/ex.out)" -eq 2 ] && ok "header and one data line" || nok "line count $(wc -l < $B/ex.out)"
# published: z0 = 6.07 m, p_vf(h_c) = 69.24 kPa (both to 2 decimals), intermediate
near "$(val $B/ex.out z0_m)" 6.07 0.005 && near "$(val $B/ex.out p_vf_transition_Pa)" 69240 5 \
  && [ "$(val $B/ex.out class)" = intermediate ] \
  && ok "worked example: z0 $(val $B/ex.out z0_m), p_vf $(val $B/ex.out p_vf_transition_Pa)" \
  || nok "worked example: z0 $(val $B/ex.out z0_m), p_vf $(val $B/ex.out p_vf_transition_Pa)"
[ "$(head -n 1 $B/out/profile.csv | cut -d, -f1-6)" = "z_m,p_hf_Pa,p_wf_Pa,p_vf_Pa,p_he_Pa,p_we_Pa" ] \
  && ok "profile.csv columns" || nok "profile.csv columns: $(head -n 1 $B/out/profile.csv)"
[ "$(head -n 1 $B/out/hopper.csv | cut -d, -f1-5)" = "x_m,p_nf_Pa,p_tf_Pa,p_ne_Pa,p_te_Pa" ] \
  && ok "hopper.csv columns" || nok "hopper.csv columns: $(head -n 1 $B/out/hopper.csv)"
[ -s $B/out/en1991.svg ] && ok "en1991.svg written" || nok "en1991.svg written"
if grep -qiE '(^|[^a-z])(nan|inf)([^a-z]|$)' $B/ex.out $B/out/*.csv; then nok "nan/inf in the output"; else ok "no nan/inf"; fi
# last profile row is the transition: p_vf there equals the data line's
[ "$(tail -n 1 $B/out/profile.csv | cut -d, -f4)" = "$(val $B/ex.out p_vf_transition_Pa)" ] \
  && ok "profile ends at the transition" || nok "profile's last p_vf differs from the data line"

W="--shape planar --dc 4 --hc 10 --hopper wedge --beta 20 --hh 5.5 --mu-h 0.3 --phi-i 30"
$B/en1991 $W > $B/wd.out 2>/dev/null; $B/en1991 $W --n-form printed > $B/wp.out 2>/dev/null
C="--hopper conical --beta 25 --hh 5.36 --mu-h 0.35 --phi-i 30"
$B/en1991 $C > $B/cd.out 2>/dev/null; $B/en1991 $C --n-form printed > $B/cp.out 2>/dev/null
# wedge S = 1: printed n_e = derived n_e - 1; cone S = 2: identical; n_f never changes
if near "$(val $B/wd.out n_e)" "$(awk -v a="$(val $B/wp.out n_e)" 'BEGIN{printf "%.17g", a + 1}')" 1e-12 \
   && [ "$(val $B/wd.out n_f)" = "$(val $B/wp.out n_f)" ] && [ "$(val $B/cd.out n_e)" = "$(val $B/cp.out n_e)" ] \
   && [ "$(val $B/wp.out n_form)" = printed ]; then ok "--n-form printed: wedge n_e - 1, cone unchanged"
else nok "--n-form: wedge $(val $B/wd.out n_e) / $(val $B/wp.out n_e), cone $(val $B/cd.out n_e) / $(val $B/cp.out n_e)"; fi

bad() { # description, flags...
  d=$1; shift
  $B/en1991 "$@" > $B/bad.out 2> $B/bad.err; rc=$?
  if [ $rc -ne 0 ] && [ ! -s $B/bad.out ] && [ -s $B/bad.err ]; then ok "bad input refused: $d"
  else nok "bad input accepted: $d (rc $rc, stdout $(wc -c < $B/bad.out) bytes)"; fi
}
bad "negative d_c" --dc -5
bad "zero h_c" --hc 0
bad "NaN gamma" --gamma nan
bad "infinite d_c" --dc inf
bad "K = 0" --K 0
bad "K < 0" --K -0.4
bad "mu < 0" --mu -0.1
bad "negative phi_r" --phi-r -3
bad "h_c/d_c below the squat class" --hc 1.5
bad "rect without b" --shape rect
bad "negative beta" --hopper conical --beta -20 --hh 5 --mu-h 0.3 --phi-i 30
bad "beta 90" --hopper conical --beta 90 --hh 5 --mu-h 0.3 --phi-i 30
bad "negative h_h" --hopper conical --beta 20 --hh -5 --mu-h 0.3 --phi-i 30
bad "mu_h > tan phi_i" --hopper conical --beta 20 --hh 5 --mu-h 0.9 --phi-i 30
bad "hopper without beta" --hopper conical --hh 5 --mu-h 0.3 --phi-i 30
bad "wedge under a circular plan" --hopper wedge --beta 20 --hh 5 --mu-h 0.3 --phi-i 30
bad "unknown shape" --shape hexagon
bad "unknown flag" --frobnicate 1
# out of the range of double (printed a hydrostatic bin, or empty z0/p_h0/p_hf columns, exit 0)
bad "d_c 1e-170 (the plan area underflows)" --dc 1e-170 --hc 1
bad "K = mu = 1e-200 (z0 overflows)" --K 1e-200 --mu 1e-200
bad "gamma = h_c = 1e300 (the loads overflow)" --gamma 1e300 --hc 1e300 --mu 0
# flags with no effect in the run asked for (they were ignored with exit 0)
bad "hopper flag without --hopper" --phi-i 36
bad "--b without --shape rect" --b 7
$B/en1991 --help > $B/help.out 2>&1 && grep -q -- '--n-form' $B/help.out && ok "--help" || nok "--help"

exit 0
