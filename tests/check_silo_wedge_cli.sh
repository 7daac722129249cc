#!/bin/sh
# build/silo --discharge --scene wedge (docs/wedge.md): the CSV header with the promised columns
# and one data line; --out writes wall.csv with exactly r_m,sigma_n_Pa,sigma_t_Pa (r from the
# apex, outlet first) and wall_rsf.svg; bad input (no --discharge, --mu-w, phi_w >= phi,
# r_out >= r_top, an unknown scene) goes to stderr with exit 2 and no data line; the issue's
# command on the scene's defaults is within 3% of the radial field over the middle third of the
# wall (below). Cost: the shared build of build/silo (tests/gft.sh) and ~4 s of runs.
cd "$(dirname "$0")/.." || exit 2
B=build/tests/silo_wedge_cli
mkdir -p $B
. tests/gft.sh
if ! EXE=$(gft_example silo); then
  echo "not ok - silo (wedge) builds"; cat "$GFT_BIN/silo.build"; exit 0
fi
ok() { echo "ok - silo --scene wedge: $1"; }
nok() { echo "not ok - silo --scene wedge: $1"; }
col() { # file, column name -> value of the data line
  awk -F, -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i } NR == 2 { print $k }' "$1"
}

# a short run: the contract
rm -rf $B/out
if $EXE --discharge --scene wedge --theta-w 23 --phi-w 11.5 --phi 30 --t-end 0.2 --out $B/out \
     > $B/short.out 2> $B/short.err; then
  miss=""
  for c in elements dofs steps newton_iterations seconds flow_rule theta_w_deg phi_w_deg phi_deg \
           feeder_velocity_m_s viscosity_Pa_s rsf_sigma_n_over_rho_g_r fe_sigma_n_over_rho_g_r \
           err_mean err_max err_mean_window err_max_window plastic_fraction outlet_flow_m2_s \
           top_inflow_m2_s residual; do
    head -n 1 $B/short.out | tr ',' '\n' | grep -qx "$c" || miss="$miss $c"
  done
  nf=$(head -n 1 $B/short.out | awk -F, '{print NF}'); nd=$(sed -n 2p $B/short.out | awk -F, '{print NF}')
  [ "$(wc -l < $B/short.out)" -eq 2 ] && [ -z "$miss" ] && [ "$nf" = "$nd" ] &&
    ok "header + one data line ($nf fields)" || nok "stdout: missing$miss, fields $nd vs $nf"
  [ "$(head -n 1 $B/out/wall.csv)" = "r_m,sigma_n_Pa,sigma_t_Pa" ] && ok "wall.csv header" ||
    nok "wall.csv header: $(head -n 1 $B/out/wall.csv)"
  # 24 wall nodes (the outlet corner is a feeder corner), r ascending from r_out to r_top = 5
  awk -F, 'NR > 1 { if (NR > 2 && $1 <= r) bad = 1; r = $1; n++ } END { exit !(n == 24 && !bad && r == 5) }' \
    $B/out/wall.csv && ok "wall.csv: 24 wall nodes, r ascending to 5 m" || nok "wall.csv rows"
  [ -s $B/out/wall_rsf.svg ] && ok "wall_rsf.svg written" || nok "no wall_rsf.svg"
  rr=$(col $B/short.out rsf_sigma_n_over_rho_g_r)
  awk -v r="$rr" 'BEGIN { exit !(r > 1.3141 && r < 1.3142) }' && ok "field ratio $rr (1.31410, gf_rsf)" ||
    nok "field ratio $rr"
  grep -qiE '(^|[^a-z])(nan|inf)([^a-z]|$)' $B/short.out $B/out/wall.csv && nok "nan/inf in the output" ||
    ok "no nan/inf"
else nok "short run exits non-zero"; cat $B/short.err; fi

bad() { # expected exit 2, a message, no data line
  "$EXE" "$@" > $B/bad.out 2> $B/bad.err; rc=$?
  if [ $rc -eq 2 ] && [ -s $B/bad.err ] && [ ! -s $B/bad.out ]; then ok "refused: $*"
  else nok "not refused (exit $rc): $*"; fi
}
bad --scene wedge
bad --discharge --scene wedge --mu-w 0.2
bad --discharge --scene wedge --phi-w 31 --phi 30
bad --discharge --scene wedge --r-out 5 --r-top 5
bad --discharge --scene cone
bad --discharge --scene wedge --feeder-velocity 0
# meshes with no wall node in the middle third of the wall, where fe_ and err_ are measured (they
# printed fe_ 0 and err_ 0, a perfect agreement, with exit 0): 1 and 2 rows from r 1 to 5 m
bad --discharge --scene wedge --nx 2 --ny 1 --t-end 0.001
bad --discharge --scene wedge --nx 2 --ny 2 --t-end 0.001
# no gravity: the field's wall pressure is rho g r times its ratio (the fe_ ratio was 0/0)
bad --discharge --scene wedge --g 0 --t-end 0.001
$EXE --help | grep -q -- '--feeder-velocity' && $EXE --help | grep -q -- '--theta-w' &&
  ok "--help documents the scene's flags" || nok "--help"

# the issue's command (build/silo's default rule, double shearing) on the scene's defaults for
# both cases, and case 1 with the coaxial rule: within 3% of the field (the issue's bound on the
# default mesh; measured 0.57% / 1.08%, 0.96% / 2.35%, 1.38% / 1.93%: docs/wedge.md sec. 4)
dflt() { # label, flags...
  lab=$1; shift
  if $EXE --discharge --scene wedge "$@" > $B/default.out 2> $B/default.err; then
    em=$(col $B/default.out err_mean); ex=$(col $B/default.out err_max)
    awk -v e="$ex" 'BEGIN { exit !(e <= 0.03) }' && ok "$lab: error $em mean, $ex largest <= 3%" ||
      nok "$lab: error $em mean, $ex largest > 3%"
  else nok "$lab: exits non-zero"; cat $B/default.err; fi
}
dflt "default scene, case 23/11.5/30" --theta-w 23 --phi-w 11.5 --phi 30
dflt "default scene, case 30/14.5/35" --theta-w 30 --phi-w 14.5 --phi 35
dflt "default scene, case 23/11.5/30, coaxial" --theta-w 23 --phi-w 11.5 --phi 30 --flow-rule coaxial
