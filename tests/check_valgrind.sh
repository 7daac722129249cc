#!/bin/sh
# valgrind on every example's default scene (issue 8): built like tests/check_examples.sh does
# (plain cc, here with -g), run as `make demo` runs it (--out DIR) under
#   valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect
# "ok" = no memory error and no leak. A run using more than GF_VALGRIND_TIMEOUT CPU seconds
# (default 60; CPU, not wall time, so a loaded machine does not skip it) is reported "skipped:"
# (valgrind is ~30-50x slower than native: silo ~20 CPU s; silo_study needs more than 120 CPU s and is
# skipped in make test: run GF_VALGRIND_TIMEOUT=900 sh tests/check_valgrind.sh for it).
# Skipped visibly when valgrind is not installed.
cd "$(dirname "$0")/.." || exit 2
B=build/tests/valgrind
mkdir -p $B
if ! command -v valgrind >/dev/null 2>&1; then echo "skipped: valgrind on the examples (valgrind not installed)"; exit 0; fi
T=${GF_VALGRIND_TIMEOUT:-60}
found=0
for src in examples/*.c; do
  [ -f "$src" ] || continue
  found=1
  n=$(basename "$src" .c)
  if ! ${CC:-cc} -O2 -g -I. "$src" -o $B/$n -lm > $B/$n.build 2>&1; then
    echo "not ok - valgrind: example $n does not build"; head -20 $B/$n.build; continue
  fi
  rm -rf $B/out-$n
  ( ulimit -t $T; exec timeout 1800 valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect \
    --log-file=$B/$n.vg $B/$n --out $B/out-$n > $B/$n.stdout 2> $B/$n.stderr )
  rc=$?
  if [ $rc = 124 ] || [ $rc = 137 ] || [ $rc = 152 ]; then echo "skipped: valgrind: example $n default scene (more than $T CPU s under valgrind)"
  elif [ $rc = 0 ] && [ ! -s $B/$n.vg ]; then echo "ok - valgrind: example $n default scene, no memory error, no leak"
  else echo "not ok - valgrind: example $n default scene (exit $rc)"; head -40 $B/$n.vg; tail -5 $B/$n.stderr; fi
done
[ $found = 1 ] || echo "skipped: valgrind on the examples (no examples yet)"
exit 0
