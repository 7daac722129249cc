#!/bin/sh
# Run every benchmark built by `make bench` (build/<name> for bench/<name>.c); results go to
# bench/out/. A benchmark's default arguments are its full run.
cd "$(dirname "$0")/.." || exit 2
mkdir -p bench/out
status=0
for src in bench/*.c; do
  [ -f "$src" ] || continue
  name=$(basename "$src" .c)
  echo "== $name"
  ./build/$name --out-dir bench/out || status=1
done
sh bench/report.sh bench/out || status=1
exit $status
