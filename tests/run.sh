#!/bin/sh
# granflow test runner: `make test` calls it. Builds and runs
#   tests/test_*.c   C test programs (gf_test.h): also under ASan+UBSan, and in a float build
#                    when the file contains the marker  gf-test-float
#   tests/check_*.sh shell checks (build matrix, examples' command lines, ...)
#   tests/*.py       Python readers/cross-checks, with Debian's /usr/bin/python3 when present
# Every case prints "ok - ...", "not ok - ..." or "skipped: ...". Extra link flags of a C test:
# a line "gf-test-ldflags: -llapack"; when such a test cannot be linked it is skipped, visibly.
# Closes with the line "N passed, N failed" and exits non-zero on any failure.
# Environment: CC (default cc), GF_TEST_QUICK=1 skips the sanitizer and float passes.
set -u
cd "$(dirname "$0")/.." || exit 2
CC=${CC:-cc}
B=build/tests
mkdir -p "$B"
WARN="-std=c99 -pedantic -Wall -Wextra -Werror -Wshadow -Wdouble-promotion -Wstrict-prototypes -Wmissing-prototypes"
LOG=$B/run.log
: > "$LOG"
pass=0; fail=0; skip=0
run_one() { # name, command...: runs with a time limit, shows the output
  name=$1; shift
  out=$B/$name.out
  if command -v timeout >/dev/null 2>&1; then timeout 900 "$@" > "$out" 2>&1; rc=$?; else "$@" > "$out" 2>&1; rc=$?; fi
  cat "$out"
  if [ $rc -ne 0 ] && ! grep -q '^not ok - ' "$out"; then
    echo "not ok - $name exited with status $rc"; fail=$((fail+1))
  fi
}

ldflags_of() { sed -n 's/.*gf-test-ldflags:[ ]*\(.*\)$/\1/p' "$1" | head -n 1 | sed 's/\*\/.*$//'; }

build_c() { # src, exe, extra cflags -> 0 built, 1 compile error, 2 link error (skip)
  src=$1; exe=$2; shift 2
  ld=$(ldflags_of "$src")
  if ! $CC $WARN -O2 -g -I. "$@" -c "$src" -o "$exe.o" > "$exe.build" 2>&1; then return 1; fi
  if ! $CC "$@" "$exe.o" -o "$exe" $ld -lm >> "$exe.build" 2>&1; then
    [ -n "$ld" ] && return 2
    return 1
  fi
  return 0
}

have_san=0
echo 'int main(void){return 0;}' > $B/san.c
if $CC -fsanitize=address,undefined $B/san.c -o $B/san >/dev/null 2>&1 && $B/san; then have_san=1; fi

for src in tests/test_*.c; do
  [ -f "$src" ] || continue
  name=$(basename "$src" .c)
  build_c "$src" "$B/$name"; rc=$?
  if [ $rc -eq 1 ]; then cat "$B/$name.build"; echo "not ok - $name does not compile"; fail=$((fail+1)); continue; fi
  if [ $rc -eq 2 ]; then echo "skipped: $name (cannot link: $(ldflags_of "$src"); see $B/$name.build)"; skip=$((skip+1)); continue; fi
  run_one "$name" "$B/$name"
  while IFS= read -r l; do case "$l" in "ok - "*) pass=$((pass+1));; "not ok - "*) fail=$((fail+1));; "skipped: "*) skip=$((skip+1));; esac; done < "$B/$name.out"
  if [ "${GF_TEST_QUICK:-0}" = 1 ]; then continue; fi
  if [ $have_san = 1 ]; then
    if build_c "$src" "$B/$name.san" -O1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all; then
      if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1 "$B/$name.san" > "$B/$name.san.out" 2>&1 && ! grep -q '^not ok' "$B/$name.san.out"; then
        echo "ok - asan+ubsan: $name"; pass=$((pass+1))
      else
        grep -v '^ok - ' "$B/$name.san.out" | head -40; echo "not ok - asan+ubsan: $name"; fail=$((fail+1))
      fi
    else cat "$B/$name.san.build"; echo "not ok - asan+ubsan: $name does not compile"; fail=$((fail+1)); fi
  fi
  if grep -q 'gf-test-float' "$src"; then
    if build_c "$src" "$B/$name.float" -DGRANFLOW_REAL_FLOAT; then
      "$B/$name.float" > "$B/$name.float.out" 2>&1; frc=$?
      sed 's/^ok - /ok - float: /; s/^not ok - /not ok - float: /; s/^skipped: /skipped: float: /' "$B/$name.float.out" > "$B/$name.float.shown"
      cat "$B/$name.float.shown"
      while IFS= read -r l; do case "$l" in "ok - "*) pass=$((pass+1));; "not ok - "*) fail=$((fail+1));; "skipped: "*) skip=$((skip+1));; esac; done < "$B/$name.float.shown"
      if [ $frc -ne 0 ] && ! grep -q '^not ok' "$B/$name.float.out"; then echo "not ok - float: $name exited with $frc"; fail=$((fail+1)); fi
    else cat "$B/$name.float.build"; echo "not ok - float: $name does not compile"; fail=$((fail+1)); fi
  fi
done

for chk in tests/check_*.sh; do
  [ -f "$chk" ] || continue
  name=$(basename "$chk" .sh)
  CC=$CC sh "$chk" > "$B/$name.out" 2>&1; rc=$?
  cat "$B/$name.out"
  while IFS= read -r l; do case "$l" in "ok - "*) pass=$((pass+1));; "not ok - "*) fail=$((fail+1));; "skipped: "*) skip=$((skip+1));; esac; done < "$B/$name.out"
  if [ $rc -ne 0 ] && ! grep -q '^not ok' "$B/$name.out"; then echo "not ok - $name exited with $rc"; fail=$((fail+1)); fi
done

for py in tests/*.py; do
  [ -f "$py" ] || continue
  name=$(basename "$py" .py)
  if [ ! -x /usr/bin/python3 ]; then echo "skipped: $name (no /usr/bin/python3)"; skip=$((skip+1)); continue; fi
  /usr/bin/python3 "$py" > "$B/$name.out" 2>&1; rc=$?
  cat "$B/$name.out"
  while IFS= read -r l; do case "$l" in "ok - "*) pass=$((pass+1));; "not ok - "*) fail=$((fail+1));; "skipped: "*) skip=$((skip+1));; esac; done < "$B/$name.out"
  if [ $rc -ne 0 ] && ! grep -q '^not ok' "$B/$name.out"; then echo "not ok - $name exited with $rc"; fail=$((fail+1)); fi
done

[ $skip -gt 0 ] && echo "($skip skipped: see the 'skipped:' lines above)"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
