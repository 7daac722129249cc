#!/bin/sh
# build/silo command line: the default scene prints a CSV header with the promised
# columns and exactly one data line; --out writes wall.csv (y_m,sigma_n_Pa,sigma_t_Pa,state, then more),
# fields.vtk and an SVG; --help documents every flag; bad input (also a bad --discharge flag;
# the discharge mode itself: check_silo_discharge_cli.sh) goes to stderr with a non-zero exit and
# no data line; the three storages
# print the same wall pressure.
cd "$(dirname "$0")/.." || exit 2
B=build/tests/silo_cli
mkdir -p $B
. tests/gft.sh
if ! EXE=$(gft_example silo); then
  echo "not ok - silo builds"; cat "$GFT_BIN/silo.build"; exit 0
fi
echo "ok - silo builds"

ok() { echo "ok - silo: $1"; }
nok() { echo "not ok - silo: $1"; }

# default scene (no flags = --static, elastic-plastic)
if $EXE > $B/default.out 2> $B/default.err; then
  lines=$(wc -l < $B/default.out)
  hdr=$(head -n 1 $B/default.out)
  miss=""
  for c in elements dofs iterations plastic_points max_wall_sigma_n_Pa seconds; do
    echo "$hdr" | tr ',' '\n' | grep -qx "$c" || miss="$miss $c"
  done
  if [ "$lines" -eq 2 ] && [ -z "$miss" ]; then ok "default scene: header + one data line"
  else nok "default scene: $lines lines, missing columns:$miss"; fi
  nf=$(echo "$hdr" | awk -F, '{print NF}'); nd=$(sed -n 2p $B/default.out | awk -F, '{print NF}')
  [ "$nf" = "$nd" ] && ok "data line has as many fields as the header" || nok "fields $nd vs header $nf"
  pp=$(sed -n 2p $B/default.out | cut -d, -f4)
  [ "${pp:-0}" -gt 0 ] 2>/dev/null && ok "default scene is elastic-plastic ($pp plastic points)" || nok "no plastic points"
else
  nok "default scene exits non-zero"; cat $B/default.err
fi

# --out DIR
rm -rf $B/out
if $EXE --static --nx 4 --ny 16 --out $B/out > $B/out.out 2> $B/out.err; then
  h=$(head -n 1 $B/out/wall.csv 2>/dev/null)
  # the contract's four columns first, in this order; columns after them may be added (the
  # EN 1991-4 columns en_fill_Pa, en_discharge_Pa follow)
  case "$h" in
    "y_m,sigma_n_Pa,sigma_t_Pa,state"|"y_m,sigma_n_Pa,sigma_t_Pa,state,"*) ok "wall.csv header starts with y_m,sigma_n_Pa,sigma_t_Pa,state";;
    *) nok "wall.csv header '$h'";;
  esac
  bad=$(tail -n +2 $B/out/wall.csv | awk -F, '$4 != "slip" && $4 != "adhesion"' | wc -l)
  [ "$bad" -eq 0 ] && ok "wall.csv states are slip/adhesion" || nok "$bad bad states"
  head -n 1 $B/out/fields.vtk 2>/dev/null | grep -q '# vtk DataFile' && grep -q displacement $B/out/fields.vtk \
    && grep -q sigma_yy $B/out/fields.vtk && ok "fields.vtk with stresses and displacement" || nok "fields.vtk"
  ls $B/out/*.svg > /dev/null 2>&1 && grep -q '</svg>' $B/out/*.svg && ok "wall pressure SVG" || nok "no SVG"
  if grep -rilE '(^|[^a-z])(nan|inf)([^a-z]|$)' $B/out $B/out.out > /dev/null 2>&1; then nok "nan/inf in output"
  else ok "no nan/inf in the outputs"; fi
else
  nok "--out run exits non-zero"; cat $B/out.err
fi

# --help documents every flag the parser knows
$EXE --help > $B/help.out 2>&1 || nok "--help exits non-zero"
miss=""
for f in --static --discharge --half-width --bin-height --hopper-angle --outlet-half-width --nx --ny \
         --nh --grade-x --rho --g --E --poisson --phi --dilatancy --mu-w --top-pressure --elastic \
         --load-steps --storage --rcm --anderson --out --help; do
  grep -q -- "$f" $B/help.out || miss="$miss $f"
done
[ -z "$miss" ] && ok "--help documents every flag" || nok "--help misses:$miss"

# bad input: non-zero exit, message on stderr, nothing on stdout
for args in "--mu-w -0.1" "--E 0" "--poisson 0.5" "--outlet-half-width 3" "--nx 0" "--rho nan" \
            "--hopper-angle 95" "--discharge --dt 0" "--bogus" "--nx" "--storage lu" "--phi 30 --dilatancy 40" "--anderson 0" \
            "--dt 0.01" "--theta-w 20" "--static --discharge" "--discharge --feeder-velocity 0.1" \
            "--discharge --scene wedge --hopper-angle 10" "--discharge --scene wedge --snapshots 3"; do
  # (the last six: a flag of another mode, which ran with exit 0 and no effect)
  # shellcheck disable=SC2086
  $EXE $args > $B/bad.out 2> $B/bad.err; rc=$?
  if [ $rc -ne 0 ] && [ ! -s $B/bad.out ] && [ -s $B/bad.err ]; then ok "rejects '$args'"
  else nok "'$args': exit $rc, stdout $(wc -c < $B/bad.out) bytes"; fi
done

# flat-bottomed bin, frictionless wall (no contact iteration: one pass, one factorization)
if $EXE --hopper-angle 0 --mu-w 0 --elastic --nx 4 --ny 10 > $B/flat.out 2>&1; then
  cp=$(sed -n 2p $B/flat.out | cut -d, -f7); fa=$(sed -n 2p $B/flat.out | cut -d, -f8)
  [ "$cp" = 1 ] && [ "$fa" = 1 ] && ok "frictionless flat bin: 1 pass, 1 factorization" || nok "flat: passes $cp, factorizations $fa"
else nok "flat bin run fails"; fi

# storages agree on the largest wall pressure (relative 1e-9: rounding of the three LUs)
for s in dense banded skyline; do
  $EXE --elastic --nx 4 --ny 16 --storage $s --rcm > $B/st_$s.out 2>&1 || nok "--storage $s fails"
done
d=$(sed -n 2p $B/st_dense.out | cut -d, -f5); bd=$(sed -n 2p $B/st_banded.out | cut -d, -f5); sk=$(sed -n 2p $B/st_skyline.out | cut -d, -f5)
if awk -v a="$d" -v b="$bd" -v c="$sk" 'BEGIN { e = 1e-9 * a; exit !((a - b < e && b - a < e) && (a - c < e && c - a < e)) }'; then
  ok "dense, banded, skyline agree ($d Pa)"
else nok "storages disagree: $d $bd $sk"; fi

# the smallest meshes (one element across, one row in the bin and in the hopper: 2 elements, 4
# equations) in every storage and both geometries: the banded one's half bandwidth is capped below
# the order (it was capped AT the order, which the matrix refuses: GF_EINVAL "workspace size
# overflows size_t"), and all three give the same largest wall pressure as the dense LU
for g in plane axisymmetric; do
  for s in dense banded skyline; do
    $EXE --nx 1 --ny 1 --nh 1 --geometry $g --storage $s > $B/tiny_$s.out 2> $B/tiny_$s.err ||
      { nok "--nx 1 --ny 1 --nh 1 --geometry $g --storage $s fails: $(cat $B/tiny_$s.err)"; continue; }
  done
  d=$(sed -n 2p $B/tiny_dense.out | cut -d, -f5); bd=$(sed -n 2p $B/tiny_banded.out | cut -d, -f5)
  sk=$(sed -n 2p $B/tiny_skyline.out | cut -d, -f5)
  if [ -n "$d" ] && awk -v a="$d" -v b="$bd" -v c="$sk" 'BEGIN { e = 1e-9 * a; exit !(a > 0 && (a - b < e && b - a < e) && (a - c < e && c - a < e)) }'; then
    ok "2-element $g silo: dense, banded, skyline agree ($d Pa)"
  else nok "2-element $g silo: storages disagree: '$d' '$bd' '$sk'"; fi
done
exit 0
