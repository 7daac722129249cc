#!/bin/sh
# `make demo`: run each example's default scene, writing its files under out/<name>/.
cd "$(dirname "$0")/.." || exit 2
status=0
for src in examples/*.c; do
  [ -f "$src" ] || continue
  name=$(basename "$src" .c)
  mkdir -p out/$name
  echo "== build/$name --out out/$name"
  if ./build/$name --out out/$name; then echo "   wrote: $(ls out/$name | tr '\n' ' ')"; else status=1; fi
done
[ $status = 0 ] && echo "demo done: results in out/"
exit $status
