#!/bin/sh
# Every example builds with plain `cc file.c -lm` (as a newcomer would) and runs its default
# scene (what `make demo` runs) with --out DIR: exit status 0, files written, no nan/inf in any
# CSV, VTK or SVG it writes.
cd "$(dirname "$0")/.." || exit 2
B=build/tests/examples
mkdir -p $B
found=0
for src in examples/*.c; do
  [ -f "$src" ] || continue
  found=1
  n=$(basename "$src" .c)
  if ! ${CC:-cc} -O2 -I. "$src" -o $B/$n -lm > $B/$n.build 2>&1; then
    echo "not ok - example $n builds with plain cc"; cat $B/$n.build; continue
  fi
  echo "ok - example $n builds with plain cc"
  rm -rf $B/out-$n
  if timeout 300 $B/$n --out $B/out-$n > $B/$n.stdout 2> $B/$n.stderr; then
    if [ -z "$(ls -A $B/out-$n 2>/dev/null)" ]; then echo "not ok - example $n --out wrote no files"
    elif grep -rilE '(^|[^a-z])(nan|inf)([^a-z]|$)' $B/out-$n $B/$n.stdout > $B/$n.bad 2>/dev/null; then
      echo "not ok - example $n default scene: nan/inf in $(tr '\n' ' ' < $B/$n.bad)"
    else echo "ok - example $n default scene runs and writes $(ls $B/out-$n | wc -l) files, no nan/inf"; fi
  else
    echo "not ok - example $n default scene exits non-zero"; tail -5 $B/$n.stderr
  fi
done
[ $found = 1 ] || echo "skipped: no examples yet"
exit 0
