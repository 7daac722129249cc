/* Regression tests for the bugs found by fuzzing and allocation-failure injection (issue 8),
   one case per bug, named after it; the fuzzer's input is also kept under
   tests/fuzz/regressions/<harness>/ and replayed by tests/check_fuzz.sh. gf-test-float */
#define GRANFLOW_IMPLEMENTATION
#include "granflow.h"
#include "gf_test.h"

/* fuzz_core: gf_solve2 returned GF_OK with x = -inf for a regular diagonal system whose
   solution overflows (a subnormal diagonal entry); it must say GF_ENONFINITE and leave x, y. */
static void test_solve2_overflowing_solution(void) {
    gf_real x = 7, y = 7;
#ifdef GRANFLOW_REAL_FLOAT
    gf_real tiny = GF_R(1e-44); /* subnormal float */
#else
    gf_real tiny = 4.9406564584124654e-324; /* smallest subnormal double */
#endif
    gf_status st = gf_solve2(tiny, 0, 0, -10, -10, GF_R(-1e30), &x, &y);
    GFT_CHECK(st == GF_ENONFINITE, "status %s", gf_status_name(st));
    GFT_CHECK(x == 7 && y == 7, "outputs untouched: %g %g", (double)x, (double)y);
    /* the same shape with a representable solution still solves: x = -10/2, y = 1e30/10 */
    st = gf_solve2(2, 0, 0, -10, -10, GF_R(-1e30), &x, &y);
    GFT_CHECK(st == GF_OK, "status %s", gf_status_name(st));
    GFT_REL(x, -5.0, 2 * GF_REAL_EPSILON, "x"); /* one rounding */
    GFT_REL(y, 1e29, 2 * GF_REAL_EPSILON, "y");
}

int main(void) {
    (void)gft_rand; /* gf_test.h helpers this file does not need */
    (void)gft_fail_alloc;
    (void)gft_fail_free;
    GFT_RUN(test_solve2_overflowing_solution);
    return gft_summary("test_hardening");
}
