#!/bin/sh
# build/hopper command line: the default scene prints a CSV header with the promised
# columns and exactly one data line; --no-exact leaves the error columns empty; max_rel_err_v is
# empty without --velocity and filled with it; --out writes nodes.csv, wall.csv (SI column
# names), axis.csv, mesh.vtk and the SVGs, none with nan/inf; --help documents every flag; bad
# input goes to stderr with a non-zero exit and no data line.
cd "$(dirname "$0")/.." || exit 2
B=build/tests/hopper_cli
mkdir -p $B
. tests/gft.sh
if ! EXE=$(gft_example hopper); then
  echo "not ok - hopper builds"; cat "$GFT_BIN/hopper.build"; exit 0
fi
echo "ok - hopper builds"

ok() { echo "ok - hopper: $1"; }
nok() { echo "not ok - hopper: $1"; }
col() { # file, column name -> value on the data line
  awk -F, -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i } NR == 2 { print $k }' "$1"
}

# default scene = the thesis case (theta_w 23, phi 30, phi_w 11.5, N 80)
if $EXE > $B/default.out 2> $B/default.err; then
  lines=$(wc -l < $B/default.out)
  hdr=$(head -n 1 $B/default.out)
  miss=""
  for c in n nodes regions max_rel_err_p max_abs_err_psi max_rel_err_v seconds; do
    echo "$hdr" | tr ',' '\n' | grep -qx "$c" || miss="$miss $c"
  done
  if [ "$lines" -eq 2 ] && [ -z "$miss" ]; then ok "default scene: header + one data line"
  else nok "default scene: $lines lines, missing columns:$miss"; fi
  nf=$(echo "$hdr" | awk -F, '{print NF}'); nd=$(sed -n 2p $B/default.out | awk -F, '{print NF}')
  [ "$nf" = "$nd" ] && ok "data line has as many fields as the header" || nok "fields $nd vs header $nf"
  [ "$(col $B/default.out n)" = 80 ] && [ "$(col $B/default.out nodes)" = 26001 ] && ok "N 80: 26001 nodes" \
    || nok "n/nodes: $(col $B/default.out n) $(col $B/default.out nodes)"
  e=$(col $B/default.out max_rel_err_p)
  awk -v e="$e" 'BEGIN { exit !(e > 0 && e < 1e-4) }' && ok "max_rel_err_p $e (second order, ~2e-5 at N 80)" || nok "max_rel_err_p '$e'"
  [ -z "$(col $B/default.out max_rel_err_v)" ] && ok "max_rel_err_v empty without --velocity" || nok "max_rel_err_v not empty"
else
  nok "default scene exits non-zero"; cat $B/default.err
fi

# a scene whose march crosses at n 80 on the smooth radial field (phi_w near phi): it runs on more
# nodes, says so on stderr with the estimated error, and that estimate matches the true error on
# the wall and the axis (the radial field) within a factor 2 (measured 1.08: 0.0189 against 0.0175)
if $EXE --theta-w 19.2775 --phi-w 44.7421 --phi 45.339 > $B/refined.out 2> $B/refined.err; then
  est=$(sed -n 's/.*estimated max rel error of p on the wall and the axis \([0-9.e+-]*\).*/\1/p' $B/refined.err)
  ew=$(col $B/refined.out max_rel_err_p_wall); ea=$(col $B/refined.out max_rel_err_p_axis)
  if [ "$(wc -l < $B/refined.out)" -eq 2 ] && [ -n "$est" ] &&
     awk -v e="$est" -v w="$ew" -v a="$ea" 'BEGIN { t = w > a ? w : a; exit !(e > 0 && t <= 2 * e && e <= 2 * t) }'; then
    ok "refined scene (19.2775/44.7421/45.339): one data line, the note on stderr, estimate $est against $ew / $ea"
  else nok "refined scene: $(cat $B/refined.err) / wall $ew axis $ea"; fi
else
  nok "refined scene exits non-zero: $(cat $B/refined.err)"
fi

# --velocity fills max_rel_err_v; --no-exact empties the error columns
$EXE --n 20 --velocity > $B/vel.out 2>&1 || nok "--velocity fails"
v=$(col $B/vel.out max_rel_err_v)
awk -v e="$v" 'BEGIN { exit !(e > 0 && e < 1e-2) }' && ok "--velocity: max_rel_err_v $v" || nok "--velocity: '$v'"
$EXE --n 20 --velocity --no-exact > $B/noex.out 2>&1 || nok "--no-exact fails"
if [ -z "$(col $B/noex.out max_rel_err_p)" ] && [ -z "$(col $B/noex.out max_abs_err_psi)" ] && [ -z "$(col $B/noex.out max_rel_err_v)" ] \
   && [ "$(col $B/noex.out nodes)" = 1701 ]; then ok "--no-exact: error columns empty, nodes 1701"
else nok "--no-exact: $(sed -n 2p $B/noex.out)"; fi
# the outlet start is worse than the top start (sec. 4.9.1); Richardson improves the wall
$EXE --n 40 --start outlet > $B/outlet.out 2>&1 || nok "--start outlet fails"
$EXE --n 40 --richardson > $B/rich.out 2>&1 || nok "--richardson fails"
awk -v a="$(col $B/outlet.out max_rel_err_p)" -v b="$(col $B/rich.out max_rel_err_p)" 'BEGIN { exit !(a > 5 * b) }' \
  && ok "outlet start worse than top" || nok "outlet vs top"
awk -v a="$(col $B/rich.out max_rel_err_p_wall)" -v b="$(col $B/rich.out max_rel_err_p_wall_richardson)" 'BEGIN { exit !(b > 0 && b < a / 10) }' \
  && ok "--richardson: wall error $(col $B/rich.out max_rel_err_p_wall_richardson) < plain/10" || nok "--richardson"
$EXE --n 20 --solver fixed-point --velocity-scheme thesis > $B/fp.out 2>&1 && ok "--solver fixed-point --velocity-scheme thesis runs" \
  || nok "fixed point / thesis scheme"

# --out DIR
rm -rf $B/out
if $EXE --n 16 --out $B/out > $B/out.out 2> $B/out.err; then
  for f in nodes.csv wall.csv axis.csv mesh.vtk mesh.svg stress.svg velocity.svg pressure.svg; do
    [ -s $B/out/$f ] && ok "--out wrote $f" || nok "--out did not write $f"
  done
  h=$(head -n 1 $B/out/wall.csv | cut -d, -f1-7)
  [ "$h" = "x_m,y_m,r_m,p_Pa,psi_rad,sigma_n_Pa,sigma_t_Pa" ] && ok "wall.csv columns" || nok "wall.csv header '$h'"
  h=$(head -n 1 $B/out/axis.csv | cut -d, -f1-5)
  [ "$h" = "x_m,y_m,r_m,p_Pa,psi_rad" ] && ok "axis.csv columns" || nok "axis.csv header '$h'"
  n=$(tail -n +2 $B/out/nodes.csv | wc -l)
  [ "$n" = "$(col $B/out.out nodes)" ] && ok "nodes.csv has every node ($n)" || nok "nodes.csv rows $n"
  # wall friction is fully mobilised: sigma_t/sigma_n = tan(11.5 deg) on every wall row
  bad=$(tail -n +2 $B/out/wall.csv | awk -F, '{ r = $7 / $6 - 0.20345229942369126; if (r < 0) r = -r; if (r > 1e-12) print }' | wc -l)
  [ "$bad" -eq 0 ] && ok "wall.csv: sigma_t/sigma_n = tan phi_w on every row" || nok "$bad wall rows off tan phi_w"
  head -n 1 $B/out/mesh.vtk | grep -q '# vtk DataFile' && grep -q p_Pa $B/out/mesh.vtk && grep -q psi_rad $B/out/mesh.vtk \
    && grep -q v_m_s $B/out/mesh.vtk && ok "mesh.vtk with p, psi, v" || nok "mesh.vtk"
  grep -q '</svg>' $B/out/mesh.svg && grep -q '</svg>' $B/out/velocity.svg && ok "SVGs closed" || nok "SVG not closed"
  if grep -rilE '(^|[^a-z])(nan|inf)([^a-z]|$)' $B/out $B/out.out > /dev/null 2>&1; then nok "nan/inf in output"
  else ok "no nan/inf in the outputs"; fi
else
  nok "--out run exits non-zero"; cat $B/out.err
fi

# --help documents every flag the parser knows
$EXE --help > $B/help.out 2>&1 || nok "--help exits non-zero"
miss=""
for f in --theta-w --phi-w --phi --n --start --solver --velocity --velocity-scheme --richardson --no-exact \
         --r-top --r-out --out --help --geometry; do
  grep -q -- "$f" $B/help.out || miss="$miss $f"
done
[ -z "$miss" ] && ok "--help documents every flag" || nok "--help misses:$miss"

# the conical hopper (--geometry axisymmetric, conical its synonym): the same columns, one data
# line, the error against the conical radial field second order (1.106e-4 at N 80, 2.555e-5 at
# N 160: tests/test_moc_conical.c); beyond the field's mass-flow limit a message, no data line
$EXE --geometry axisymmetric > $B/cone.out 2> $B/cone.err; rc=$?
$EXE --geometry conical --n 160 > $B/cone160.out 2>&1
if [ $rc -eq 0 ] && [ "$(wc -l < $B/cone.out)" -eq 2 ] && [ "$(head -n 1 $B/cone.out)" = "$(head -n 1 $B/default.out)" ]; then
  ok "--geometry axisymmetric: the same header, one data line"; else nok "--geometry axisymmetric (rc $rc)"; fi
e1=$(col $B/cone.out max_rel_err_p); e2=$(col $B/cone160.out max_rel_err_p)
awk -v a="$e1" -v b="$e2" 'BEGIN { exit !(a > 0 && b > 0 && log(a / b) / log(2) >= 1.9) }' \
  && ok "cone: max_rel_err_p $e1 -> $e2 (N 80 -> 160, order >= 1.9)" || nok "cone orders: '$e1' '$e2'"
$EXE --geometry axisymmetric --theta-w 44 > $B/bad.out 2> $B/bad.err; rc=$?
if [ $rc -ne 0 ] && [ ! -s $B/bad.out ] && grep -q "mass-flow limit" $B/bad.err; then ok "cone beyond the mass-flow limit: message, no data line"
else nok "cone 44 deg: exit $rc, stdout $(wc -c < $B/bad.out) bytes, '$(cat $B/bad.err)'"; fi

# bad input: non-zero exit, message on stderr, nothing on stdout
for args in "--theta-w 0" "--theta-w 90" "--phi-w 31" "--phi-w -1" "--phi 0" "--n 0" "--n 2.5" "--start middle" \
            "--velocity-scheme third" "--solver lu" "--r-out 8" "--r-top -1" "--theta-w nan" "--bogus" "--n" \
            "--phi 20 --phi-w 25" "--geometry cone" "--geometry"; do
  # shellcheck disable=SC2086
  $EXE $args > $B/bad.out 2> $B/bad.err; rc=$?
  if [ $rc -ne 0 ] && [ ! -s $B/bad.out ] && [ -s $B/bad.err ]; then ok "rejects '$args'"
  else nok "'$args': exit $rc, stdout $(wc -c < $B/bad.out) bytes"; fi
done
exit 0
