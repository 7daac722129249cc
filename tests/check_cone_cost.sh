#!/bin/sh
# The cost per node of the conical march (granflow_moc.h, geometry AXISYMMETRIC) within 1.3x of
# the wedge's (the same angles, the default domain): callgrind instructions of
# `build/moc_bench --only CASE:N:CONFIG`, per node as the difference between N = 160 and N = 80
# (the radial field and process start cancel), case 1 (wedge) against case 3 (its cone), stress
# only (newton) and with velocity (newton+v2). Measured: 1284 / 1001 = 1.283x and 1673 / 1312 =
# 1.275x (docs/conical.md sec. 9). Four callgrind runs (~40 s): make check only (GF_TEST_TIER=check).
# gf-test-tier: check
cd "$(dirname "$0")/.." || exit 2
if [ "${GF_TEST_TIER:-test}" != check ]; then echo "skipped: cone cost per node (callgrind, make check only)"; exit 0; fi
if ! command -v valgrind >/dev/null 2>&1; then echo "skipped: cone cost per node (valgrind not installed)"; exit 0; fi
B=build/tests/cone_cost
mkdir -p $B
W="-std=c99 -pedantic -Wall -Wextra -Werror -Wshadow -Wdouble-promotion -Wstrict-prototypes -Wmissing-prototypes"
if ! CC="${CC:-cc}" CFLAGS="-O2" WFLAGS="$W" sh bench/build.sh bench/moc_bench.c $B/moc_bench > $B/build.log 2>&1; then
  echo "not ok - cone cost: moc_bench builds"; tail -5 $B/build.log; exit 0
fi
ir() { # case n config -> instructions
  valgrind --tool=callgrind --callgrind-out-file=$B/cg.out $B/moc_bench --only "$1:$2:$3" > $B/nodes.out 2> $B/cg.err
  sed -n 's/.*Collected : \([0-9]*\).*/\1/p' $B/cg.err
}
nodes80=26001; nodes160=103201 # both geometries: 8 regions (tests/test_moc_conical.c)
for conf in newton newton+v2; do
  p80=$(ir 1 80 $conf); p160=$(ir 1 160 $conf); c80=$(ir 3 80 $conf); c160=$(ir 3 160 $conf)
  r=$(awk -v a="$p80" -v b="$p160" -v c="$c80" -v d="$c160" -v n1=$nodes80 -v n2=$nodes160 \
      'BEGIN { if (a == "" || b == "" || c == "" || d == "") { print "x"; exit } printf "%.0f %.0f %.3f", (b - a) / (n2 - n1), (d - c) / (n2 - n1), (d - c) / (b - a) }')
  set -- $r
  if [ "$1" = x ]; then echo "not ok - cone cost ($conf): callgrind gave no count"; continue; fi
  if awk -v q="$3" 'BEGIN { exit !(q <= 1.3) }'; then echo "ok - cone cost ($conf): $2 vs $1 instructions per node = ${3}x <= 1.3x"
  else echo "not ok - cone cost ($conf): $2 vs $1 instructions per node = ${3}x > 1.3x"; fi
done
exit 0
