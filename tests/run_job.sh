#!/bin/sh
# One job of tests/run.sh (run in parallel by it): build and run one test file, write what it
# printed to build/tests/<name>.result and its run time to build/tests/<name>.time.
#   sh tests/run_job.sh tests/test_x.c | tests/check_x.sh | tests/x.py
set -u
cd "$(dirname "$0")/.." || exit 2
CC=${CC:-cc}
B=build/tests
src=$1
WARN="-std=c99 -pedantic -Wall -Wextra -Werror -Wshadow -Wdouble-promotion -Wstrict-prototypes -Wmissing-prototypes"
now() { date +%s; }
t0=$(now)

ldflags_of() { sed -n 's/.*gf-test-ldflags:[ ]*\(.*\)$/\1/p' "$1" | head -n 1 | sed 's/\*\/.*$//'; }

build_c() { # src, exe, extra cflags -> 0 built, 1 compile error, 2 link error (skip)
  bsrc=$1; exe=$2; shift 2
  ld=$(ldflags_of "$bsrc")
  if ! $CC $WARN -O2 -g -I. "$@" -c "$bsrc" -o "$exe.o" > "$exe.build" 2>&1; then return 1; fi
  if ! $CC "$@" "$exe.o" -o "$exe" $ld -lm >> "$exe.build" 2>&1; then
    [ -n "$ld" ] && return 2
    return 1
  fi
  return 0
}

run_limited() { # out, command...: runs with a time limit; returns its status
  o=$1; shift
  if command -v timeout >/dev/null 2>&1; then timeout 900 "$@" > "$o" 2>&1; else "$@" > "$o" 2>&1; fi
}

case "$src" in
*.c)
  name=$(basename "$src" .c)
  res=$B/$name.result
  : > "$res"
  build_c "$src" "$B/$name"; rc=$?
  if [ $rc -eq 1 ]; then cat "$B/$name.build" >> "$res"; echo "not ok - $name does not compile" >> "$res"
  elif [ $rc -eq 2 ]; then echo "skipped: $name (cannot link: $(ldflags_of "$src"); see $B/$name.build)" >> "$res"
  else
    run_limited "$B/$name.out" "$B/$name"; rc=$?
    cat "$B/$name.out" >> "$res"
    if [ $rc -ne 0 ] && ! grep -q '^not ok - ' "$B/$name.out"; then echo "not ok - $name exited with status $rc" >> "$res"; fi
    if [ "${GF_TEST_QUICK:-0}" != 1 ]; then
      if [ "${GF_HAVE_SAN:-0}" = 1 ]; then
        if build_c "$src" "$B/$name.san" -O1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all; then
          if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1 run_limited "$B/$name.san.out" "$B/$name.san" && ! grep -q '^not ok' "$B/$name.san.out"; then
            echo "ok - asan+ubsan: $name" >> "$res"
          else
            grep -v '^ok - ' "$B/$name.san.out" | head -40 >> "$res"; echo "not ok - asan+ubsan: $name" >> "$res"
          fi
        else cat "$B/$name.san.build" >> "$res"; echo "not ok - asan+ubsan: $name does not compile" >> "$res"; fi
      fi
      if grep -q 'gf-test-float' "$src"; then
        if build_c "$src" "$B/$name.float" -DGRANFLOW_REAL_FLOAT; then
          run_limited "$B/$name.float.out" "$B/$name.float"; frc=$?
          sed 's/^ok - /ok - float: /; s/^not ok - /not ok - float: /; s/^skipped: /skipped: float: /' "$B/$name.float.out" >> "$res"
          if [ $frc -ne 0 ] && ! grep -q '^not ok' "$B/$name.float.out"; then echo "not ok - float: $name exited with $frc" >> "$res"; fi
        else cat "$B/$name.float.build" >> "$res"; echo "not ok - float: $name does not compile" >> "$res"; fi
      fi
    fi
  fi;;
*.sh)
  name=$(basename "$src" .sh)
  res=$B/$name.result
  CC=$CC sh "$src" > "$res" 2>&1; rc=$?
  if [ $rc -ne 0 ] && ! grep -q '^not ok' "$res"; then echo "not ok - $name exited with $rc" >> "$res"; fi;;
*.py)
  name=$(basename "$src" .py)
  res=$B/$name.result
  if [ ! -x /usr/bin/python3 ]; then echo "skipped: $name (no /usr/bin/python3)" > "$res"
  else
    /usr/bin/python3 "$src" > "$res" 2>&1; rc=$?
    if [ $rc -ne 0 ] && ! grep -q '^not ok' "$res"; then echo "not ok - $name exited with $rc" >> "$res"; fi
  fi;;
esac
echo "$(( $(now) - t0 ))" > "$B/$name.time"
exit 0
