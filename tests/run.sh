#!/bin/sh
# granflow test runner: `make test` calls it. Builds and runs
#   tests/test_*.c   C test programs (gf_test.h): also under ASan+UBSan, and in a float build
#                    when the file contains the marker  gf-test-float
#   tests/check_*.sh shell checks (build matrix, examples' command lines, fuzz replay, ...)
#   tests/*.py       Python readers/cross-checks, with Debian's /usr/bin/python3 when present
# Every case prints "ok - ...", "not ok - ..." or "skipped: ...". Extra link flags of a C test:
# a line "gf-test-ldflags: -llapack"; when such a test cannot be linked it is skipped, visibly.
# The jobs of each group run in parallel (GF_TEST_JOBS, default: the number of cores); output is
# printed in file order. C tests run first, then the shell checks, then the Python readers (which
# read files the C tests wrote). Closes with "N passed, N failed"; exits non-zero on any failure.
# Environment: CC (default cc), GF_TEST_QUICK=1 skips the sanitizer and float passes.
set -u
cd "$(dirname "$0")/.." || exit 2
CC=${CC:-cc}; export CC
B=build/tests
mkdir -p "$B"
jobs=${GF_TEST_JOBS:-$(nproc 2>/dev/null || echo 2)}
start=$(date +%s)

GF_HAVE_SAN=0
echo 'int main(void){return 0;}' > $B/san.c
if $CC -fsanitize=address,undefined $B/san.c -o $B/san >/dev/null 2>&1 && $B/san; then GF_HAVE_SAN=1; fi
export GF_HAVE_SAN

pass=0; fail=0; skip=0
group() { # files...: run them in parallel, then print their results in order and count
  [ $# -gt 0 ] || return 0
  for f in "$@"; do rm -f "$B/$(basename "$f" | sed 's/\.[a-z]*$//').result"; done
  printf '%s\n' "$@" | xargs -P "$jobs" -n 1 sh tests/run_job.sh
  for f in $(printf '%s\n' "$@" | sort); do
    n=$(basename "$f" | sed 's/\.[a-z]*$//')
    if [ ! -f "$B/$n.result" ]; then echo "not ok - $n: the job left no result"; fail=$((fail+1)); continue; fi
    cat "$B/$n.result"
    while IFS= read -r l; do case "$l" in "ok - "*) pass=$((pass+1));; "not ok - "*) fail=$((fail+1));; "skipped: "*) skip=$((skip+1));; esac; done < "$B/$n.result"
  done
}
# the slowest first, so that the parallel groups finish together
by_time() { for f in "$@"; do n=$(basename "$f" | sed 's/\.[a-z]*$//'); t=$(cat "$B/$n.time" 2>/dev/null || echo 999); echo "$t $f"; done | sort -rn | cut -d' ' -f2; }
files() { for f in "$@"; do [ -f "$f" ] && echo "$f"; done; }

group $(by_time $(files tests/test_*.c))
group $(by_time $(files tests/check_*.sh))
group $(files tests/*.py)

echo "# slowest jobs (s): $(for f in tests/test_*.c tests/check_*.sh tests/*.py; do [ -f "$f" ] || continue; n=$(basename "$f" | sed 's/\.[a-z]*$//'); echo "$(cat $B/$n.time 2>/dev/null || echo ?) $n"; done | sort -rn | head -8 | tr '\n' ',' | sed 's/,$//')"
echo "# make test took $(( $(date +%s) - start )) s with $jobs parallel jobs"
[ $skip -gt 0 ] && echo "($skip skipped: see the 'skipped:' lines above)"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
