/* Regression tests for the bugs found by fuzzing and allocation-failure injection,
   one case per bug, named after it; the fuzzer's input is also kept under
   tests/fuzz/regressions/<harness>/ and replayed by tests/check_fuzz.sh. gf-test-float */
#ifndef GFT_SHARED_IMPL /* tests/run_job.sh links the implementation built once */
#define GRANFLOW_IMPLEMENTATION
#endif
#include "granflow_fem.h"
#include "granflow_moc.h"
#include "gf_test.h"
#include "moc_cases.h"
#include "fem_cases.h"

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

/* fuzz_core (float): gf_elastic_matrix returned GF_OK with D = inf: K and G were checked finite,
   but K + G (the diagonal) overflowed, here with E near the largest float/double and poisson = 0.
   It must say GF_ENONFINITE and leave D; gf_ds_tangent then also fails without writing. */
static void test_elastic_matrix_overflowing_diagonal(void) {
    gf_real D[9], s[3] = {-1000, -1000, 0};
    int i, untouched = 1;
#ifdef GRANFLOW_REAL_FLOAT
    gf_real E = GF_R(3.0e38);
#else
    gf_real E = 1.5e308;
#endif
    gf_status st;
    for (i = 0; i < 9; i++) D[i] = 7;
    st = gf_elastic_matrix(E, GF_R(0.0), D); /* G = K = E/2: K + G = E, representable */
    GFT_CHECK(st == GF_OK || st == GF_ENONFINITE, "status %s", gf_status_name(st));
    for (i = 0; i < 9; i++) GFT_CHECK(GF_ISFINITE(D[i]), "D[%d] = %g", i, (double)D[i]);
    for (i = 0; i < 9; i++) D[i] = 7;
    st = gf_elastic_matrix(E, GF_R(0.25), D); /* K = 2G: K + G = 1.2 E overflows */
    GFT_CHECK(st == GF_ENONFINITE, "status %s", gf_status_name(st));
    for (i = 0; i < 9; i++) untouched = untouched && D[i] == 7;
    GFT_CHECK(untouched, "D untouched on failure");
    st = gf_ds_tangent(s, E, GF_R(0.25), GF_R(0.5), GF_R(0.0), D);
    GFT_CHECK(st != GF_OK, "tangent status %s", gf_status_name(st));
    for (i = 0; i < 9; i++) GFT_CHECK(GF_ISFINITE(D[i]), "H[%d] = %g", i, (double)D[i]);
}

/* fuzz_core (float): gf_mc_return_ex returned GF_OK with s_yy = -inf: an isotropic state near
   the largest gf_real, s = (-big, -big, 0), q = 0, returned to the cone q = p sin phi overflows
   in s_yy = -p - q. It must say GF_ENONFINITE and leave s as it was. */
static void test_mc_return_overflowing_state(void) {
#ifdef GRANFLOW_REAL_FLOAT
    gf_real big = GF_R(-3.0e38);
#else
    gf_real big = -1.7e308;
#endif
    gf_real s[3], phi = GF_R(1.41);
    int apex = -7;
    gf_status st;
    s[0] = big;
    s[1] = big;
    s[2] = 0;
    st = gf_mc_return_ex(s, phi, &apex);
    GFT_CHECK(st == GF_ENONFINITE, "status %s", gf_status_name(st));
    GFT_CHECK(s[0] == big && s[1] == big && s[2] == 0, "s untouched: %g %g %g", (double)s[0],
              (double)s[1], (double)s[2]);
    /* a thousand times smaller it is representable and lands on the cone: q = p sin phi to a few
       roundings of p */
    s[0] = big / 1000;
    s[1] = big / 1000;
    s[2] = 0;
    st = gf_mc_return_ex(s, phi, &apex);
    GFT_CHECK(st == GF_OK && apex == 0, "status %s apex %d", gf_status_name(st), apex);
    GFT_REL((s[0] - s[1]) / 2, -(big / 1000) * GF_SIN(phi), 8 * GF_REAL_EPSILON, "q");
}

/* fuzz_fem_linalg (UBSan): banded mul, the finiteness scan of factor and the banded back
   substitution formed the column pointer as a + j ldab + (size_t)(kl + ku - j): for j > kl + ku
   the size_t wraps, "addition of unsigned offset overflowed" (undefined behaviour; the result
   was right only because the wrap cancelled). Rearranged as j (ldab - 1) + kl + ku. This case
   runs those paths with j up to 11 > kl + ku = 2 (the sanitizer pass of tests/run.sh catches
   the old code); the values check the tridiagonal [-1 2 -1] system against its exact solution
   x = (1, ..., 1): b = (1, 0, ..., 0, 1). */
static void test_banded_column_pointer(void) {
    matrix_case desc;
    gf_fem_matrix m;
    gf_real x[12], b[12], y[12];
    int i;
    gf_status st;
    memset(&desc, 0, sizeof desc);
    desc.cfg.storage = GF_FEM_BANDED;
    desc.par.n = 12;
    desc.par.bandwidth = 1;
    st = gf_fem_matrix_create(&desc.par, &desc.cfg, NULL, &m);
    GFT_CHECK(st == GF_OK, "create %s", gf_status_name(st));
    if (st != GF_OK) return;
    for (i = 0; i < 12; i++) {
        gf_fem_matrix_add(&m, i, i, 2);
        if (i > 0) gf_fem_matrix_add(&m, i, i - 1, -1);
        if (i < 11) gf_fem_matrix_add(&m, i, i + 1, -1);
        x[i] = 1;
    }
    st = gf_fem_matrix_mul(&m, x, y);
    GFT_CHECK(st == GF_OK, "mul %s", gf_status_name(st));
    for (i = 0; i < 12; i++) {
        b[i] = (i == 0 || i == 11) ? 1 : 0;
        GFT_NEAR(y[i], b[i], 0, "A x, exact in floating point (small integers)");
    }
    st = gf_fem_matrix_factor(&m, NULL);
    GFT_CHECK(st == GF_OK, "factor %s", gf_status_name(st));
    st = gf_fem_matrix_solve(&m, b, x, NULL);
    GFT_CHECK(st == GF_OK, "solve %s", gf_status_name(st));
    /* LU of an SPD tridiagonal with condition ~ 60: error a few hundred eps */
    for (i = 0; i < 12; i++) GFT_NEAR(x[i], 1.0, 1000 * GF_REAL_EPSILON, "x");
    gf_fem_matrix_destroy(&m);
}

/* fuzz_fem_static: gf_fem_q4_stiffness returned GF_OK with ke = NaN for a NaN entry of C (and
   likewise the internal force, body force and strains for NaN/Inf input or an overflow). They
   must say GF_ENONFINITE and leave the output zero (finite). */
static void test_q4_nonfinite_results(void) {
    gf_real xe[4] = {0, 1, 1, 0}, ye[4] = {0, 0, 1, 1}, c[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    gf_real ke[64], sg[27], re[8], fe[8], ue[8], eps[27], area = 0, big;
    int i, fin;
    gf_status st;
#ifdef GRANFLOW_REAL_FLOAT
    big = GF_R(3e38);
#else
    big = 1.7e308;
#endif
    c[4] = (gf_real)NAN;
    st = gf_fem_q4_stiffness(xe, ye, c, ke);
    GFT_CHECK(st == GF_ENONFINITE, "stiffness NaN C: %s", gf_status_name(st));
    for (fin = 1, i = 0; i < 64; i++) fin = fin && ke[i] == 0;
    GFT_CHECK(fin, "ke zeroed");
    { /* finite C whose product overflows: a 1000 x 0.001 element has dN/dy ~ 1e3, area 1 */
        gf_real xs[4] = {0, 1000, 1000, 0}, ys[4] = {0, 0, GF_R(0.001), GF_R(0.001)};
        c[4] = big;
        st = gf_fem_q4_stiffness(xs, ys, c, ke);
        GFT_CHECK(st == GF_ENONFINITE, "stiffness overflow: %s", gf_status_name(st));
    }
    c[4] = 1;
    st = gf_fem_q4_stiffness(xe, ye, c, ke);
    GFT_CHECK(st == GF_OK, "stiffness regular: %s", gf_status_name(st));
    for (i = 0; i < 27; i++) sg[i] = 0;
    sg[13] = (gf_real)INFINITY;
    st = gf_fem_q4_internal_force(xe, ye, sg, re);
    GFT_CHECK(st == GF_ENONFINITE, "internal force Inf sigma: %s", gf_status_name(st));
    for (fin = 1, i = 0; i < 8; i++) fin = fin && re[i] == 0;
    GFT_CHECK(fin, "re zeroed");
    st = gf_fem_q4_body_force(xe, ye, 0, (gf_real)NAN, fe, &area);
    GFT_CHECK(st == GF_ENONFINITE, "body force NaN: %s", gf_status_name(st));
    for (i = 0; i < 8; i++) ue[i] = 0;
    ue[3] = (gf_real)NAN;
    st = gf_fem_q4_strains(xe, ye, ue, eps);
    GFT_CHECK(st == GF_ENONFINITE, "strains NaN ue: %s", gf_status_name(st));
    for (fin = 1, i = 0; i < 27; i++) fin = fin && GF_ISFINITE(eps[i]);
    GFT_CHECK(fin, "eps finite");
}

/* The MOC march had no bound on its work: theta_w -> 0 needs ~1/theta_w regions of
   N(N+1)/2 nodes (theta_w = 1e-4 rad: 32,288 regions at N = 80). scene.max_nodes (0 = 1e8)
   bounds it: beyond it gf_moc_workspace_size / gf_moc_create say GF_EINVAL naming max_nodes
   before anything is allocated (the counting allocator sees no call, so no march ran: the
   march needs its workspace) and promptly (the region count comes from a fixed 64-step RK4
   field; a work bound, not a time bound, so no machine is too slow for it). The count is exact: case 1, N = 80 is
   8 regions x 3240 + 81 = 26001 nodes (moc.nodes), refused at max_nodes = 26000. */
static void test_moc_max_nodes(void) {
    gft_failing_alloc f = {0, 0, 0};
    gf_allocator al;
    moc_case s = moc_case_defaults();
    gf_moc m;
    size_t bytes = 0;
    gf_status st;
    al.alloc_fn = gft_fail_alloc;
    al.free_fn = gft_fail_free;
    al.user = &f;
    s.par.theta_w = GF_R(1e-4);
    s.cfg.n = 160; /* 4.2e8 nodes */
    st = gf_moc_workspace_size(&s.par, &s.cfg, &bytes, NULL);
    GFT_CHECK(st == GF_EINVAL, "workspace_size: %s", gf_status_name(st));
    st = gf_moc_create(&s.par, &s.cfg, &al, &m);
    GFT_CHECK(st == GF_EINVAL && strstr(m.why, "max_nodes"), "create: %s %s", gf_status_name(st), m.why);
    GFT_CHECK(f.calls == 0 && f.live == 0, "%ld allocations before the refusal", f.calls);
    gf_moc_destroy(&m);
    s.cfg.n = 80; /* 1.05e8 nodes: just over the default */
    st = gf_moc_create(&s.par, &s.cfg, &al, &m);
    GFT_CHECK(st == GF_EINVAL && strstr(m.why, "max_nodes"), "create n 80: %s %s", gf_status_name(st), m.why);
    GFT_CHECK(f.calls == 0, "%ld allocations before the refusal at n 80", f.calls);
    printf("# theta_w 1e-4 rad refused before any allocation: %s\n", m.why);
    gf_moc_destroy(&m);
    s = moc_case_defaults();
    s.cfg.max_nodes = 26000;
    st = gf_moc_create(&s.par, &s.cfg, &al, &m);
    GFT_CHECK(st == GF_EINVAL && strstr(m.why, "max_nodes"), "26000: %s %s", gf_status_name(st), m.why);
    gf_moc_destroy(&m);
    s.cfg.max_nodes = 26001;
    st = gf_moc_create(&s.par, &s.cfg, &al, &m);
    GFT_CHECK(st == GF_OK && m.nodes == 26001, "26001: %s %s, %lu nodes", gf_status_name(st), m.why,
              (unsigned long)m.nodes);
    gf_moc_destroy(&m);
    GFT_CHECK(f.live == 0, "leak %ld", f.live);
}

/* fuzz_rsf (a deterministic short run): gf_rsf_create with a subnormal
   theta_w (4.9e-324 double, 1.4e-45 float; phi 1.4 rad) crawled through 200 scan integrations
   of cfg.steps DOPRI5 steps each (0.2 s natively, over the 5 s hang limit under ASan) and then
   said GF_ENOCONV. A subnormal theta_w is refused at once: GF_EINVAL naming theta_w, after no
   integration at all (r.integrations, which a failed solve keeps: a work count, the same on
   every machine, where a time bound of 0.05 s was not). The smallest normal value still
   solves. */
static void test_rsf_subnormal_theta_w(void) {
    gf_rsf_params p = gf_rsf_params_defaults();
    gf_rsf r;
    gf_status st;
#ifdef GRANFLOW_REAL_FLOAT
    gf_real sub = GF_R(1.4e-45), normal = GF_R(1.17549435e-38);
#else
    gf_real sub = 4.9406564584124654e-324, normal = 2.2250738585072014e-308;
#endif
    p.theta_w = sub;
    p.phi = GF_R(1.4);
    p.phi_w = GF_R(0.0);
    st = gf_rsf_create(&p, NULL, NULL, &r);
    GFT_CHECK(st == GF_EINVAL && strstr(r.why, "theta_w"), "subnormal: %s %s", gf_status_name(st), r.why);
    GFT_CHECK(r.integrations == 0, "refused after %d integrations", r.integrations);
    gf_rsf_destroy(&r);
    p.theta_w = normal;
    st = gf_rsf_create(&p, NULL, NULL, &r);
    GFT_CHECK(st == GF_OK, "smallest normal theta_w: %s %s", gf_status_name(st), r.why);
    gf_rsf_destroy(&r);
}

/* fuzz_rsf (deterministic short run): theta_w = phi = 1.9e-300 rad: the edge search of
   gf_rsf's scan bisected every edge of the admissible set 60 times, and at such tiny angles
   rounding makes that set flip at dozens of the 200 scan points: 3549 integrations (1e-30:
   0.43 s natively, over 5 s in the ASan fuzz build) before GF_ENOSOLUTION. The edge search now
   spends at most one scan's worth (scan_points integrations) in all. The status is the same;
   the bound is on the work, the same on every machine and build (it was a CPU-time bound of
   0.25 s, 3x the 0.08 s measured, which a slower machine could miss): the integrations of
   the coarse RK4 scan, the scan with the chosen integrator, the edge walk's own scan (each
   scan_points = 200 at the default) and its bisection budget (scan_points), plus the two
   confirmations of a bracket: at most 4 scan_points + 2 = 802 per scanned range (measured 800).
   The default config scans a second range below gamma(0) = 1e-4 when theta_w < 1 deg finds no
   bracket (a narrow hopper's gamma(0) ~ theta_w: test_rsf test_narrow_hopper), so this scene
   scans two: at most 2 (4 scan_points + 2) = 1604 (measured 1600). */
static void test_rsf_tiny_angles_edge_search(void) {
    gf_rsf_params p = gf_rsf_params_defaults();
    gf_rsf r;
    gf_status st;
    p.theta_w = GF_R(1e-30);
    p.phi = GF_R(1e-30);
    p.phi_w = GF_R(0.0);
    st = gf_rsf_create(&p, NULL, NULL, &r);
    GFT_CHECK(st == GF_ENOSOLUTION, "status %s %s", gf_status_name(st), r.why);
    GFT_CHECK(r.integrations > 0 && r.integrations <= 2 * (4 * 200 + 2),
              "%d integrations (two ranges of at most 4 scan_points + 2 = 802; before the fix 3549)",
              r.integrations);
    printf("# theta_w = phi = 1e-30: %s after %d integrations\n", gf_status_name(st), r.integrations);
    gf_rsf_destroy(&r);
}

int main(void) {
    (void)gft_rand; /* gf_test.h helpers this file does not need */
    GFT_RUN(test_solve2_overflowing_solution);
    GFT_RUN(test_elastic_matrix_overflowing_diagonal);
    GFT_RUN(test_mc_return_overflowing_state);
    GFT_RUN(test_banded_column_pointer);
    GFT_RUN(test_q4_nonfinite_results);
    GFT_RUN(test_moc_max_nodes);
    GFT_RUN(test_rsf_subnormal_theta_w);
    GFT_RUN(test_rsf_tiny_angles_edge_search);
    return gft_summary("test_hardening");
}
