/* Radial stress field of granflow.h (thesis sec. 4.5.2): shooting, integrators, dense output,
   beta-characteristic (4.55), radial velocity (4.72), wall check, bad input, allocation.
   gf-test-float

   Independent references used here:
   - gamma(0) of the two thesis cases from an independent solution (scipy DOP853, rtol 1e-13,
     brentq on the same two-point problem): case 1 0.358818327961, case 2 0.360091725931572.
   - A reference integrator of this file (classical RK4 in long double, 16384 steps) of the
     system (4.51), (4.52) augmented by ln r (4.55) and ln|h| (4.72), started from the library's
     gamma(0): it checks the dense output, the Simpson quadratures and the shooting root.
   - Cartesian equilibrium and Spencer's velocity equations (2.21)/(2.22) (nu = 0) by central
     differences: they check the polar derivation and its sign conventions end to end.
   Float build: tolerances are multiples of GF_REAL_EPSILON (see tol()); the order and
   finite-difference tests pick their steps from epsilon too. */
#ifndef GFT_SHARED_IMPL /* tests/run_job.sh links the implementation built once */
#define GRANFLOW_IMPLEMENTATION
#endif
#include "granflow.h"
#include "gf_test.h"

#define DEG(x) gf_rad(GF_R(x))

/* The double tolerance, or k float epsilons in the float build (whichever is larger): results
   computed in gf_real cannot be better than a few roundings per step of the integration. */
static double tol(double dbl, double k) {
    double f = k * (double)GF_REAL_EPSILON;
    return dbl > f ? dbl : f;
}

static gf_rsf_params case_params(double tw, double pw, double ph) {
    gf_rsf_params p = gf_rsf_params_defaults();
    p.theta_w = gf_rad((gf_real)tw);
    p.phi_w = gf_rad((gf_real)pw);
    p.phi = gf_rad((gf_real)ph);
    return p;
}

static gf_rsf_config cfg_zero(void) {
    gf_rsf_config c;
    memset(&c, 0, sizeof c);
    return c;
}

/* ---- reference integrator: y = (psi_bar, gamma, ln r, ln|h|), long double RK4 ---- */
typedef long double ld;
static void ref_rhs(ld phi, ld t, const ld *y, ld *dy) {
    ld s = sinl(phi), c2 = cosl(2 * y[0]), s2 = sinl(2 * y[0]);
    ld a = y[0] + 3.14159265358979323846264338327950288L / 4 + phi / 2;
    dy[0] = ((1 / s - 2 * c2 - 3 * s) * y[1] + cosl(t) + s * cosl(2 * y[0] + t)) /
            (2 * (c2 + s) * y[1]);                    /* (4.51) */
    dy[1] = (s2 * y[1] + s * sinl(2 * y[0] + t)) / (s + c2); /* (4.52) */
    dy[2] = cosl(a) / sinl(a);                        /* (4.55) */
    dy[3] = -2 * s2 / (c2 + s);                       /* (4.72) */
}
/* Integrates over [0, theta_w] in n steps; out[4*(j)] holds y at theta_j = j theta_w / n.
   Returns 0 if the solution left the admissible set. */
static int ref_solve(const gf_rsf_params *par, double gamma0, int n, ld *out) {
    ld y[4] = {0, 0, 0, 0}, k1[4], k2[4], k3[4], k4[4], yt[4], tw = (ld)par->theta_w, phi = (ld)par->phi;
    int i, j;
    y[1] = (ld)gamma0;
    for (j = 0; j < 4; j++) out[j] = y[j];
    for (i = 0; i < n; i++) {
        ld t = tw * i / n, h = tw / n;
        ref_rhs(phi, t, y, k1);
        for (j = 0; j < 4; j++) yt[j] = y[j] + h / 2 * k1[j];
        ref_rhs(phi, t + h / 2, yt, k2);
        for (j = 0; j < 4; j++) yt[j] = y[j] + h / 2 * k2[j];
        ref_rhs(phi, t + h / 2, yt, k3);
        for (j = 0; j < 4; j++) yt[j] = y[j] + h * k3[j];
        ref_rhs(phi, t + h, yt, k4);
        for (j = 0; j < 4; j++) y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
        if (!(y[1] > 0) || !(sinl(phi) + cosl(2 * y[0]) > 0)) return 0;
        for (j = 0; j < 4; j++) out[4 * (i + 1) + j] = y[j];
    }
    return 1;
}
#define REF_N 16384
static ld ref_buf[4 * (REF_N + 1)];

static int solve(const gf_rsf_params *p, const gf_rsf_config *c, gf_rsf *r) {
    gf_status st = gf_rsf_create(p, c, NULL, r);
    GFT_CHECK(st == GF_OK, "create: %s (%s)", gf_status_name(st), r->why);
    return st == GF_OK;
}

/* The thesis cases 1 and 2 (theta_w, phi_w, phi in degrees). */
static const double thesis_cases[2][3] = {{23, 11.5, 30}, {57, 14.5, 30}};

/* One row of a case table {theta_w, phi_w, phi} (degrees), solved with the default config. */
static int solve_case(const double deg[3], gf_rsf_params *p, gf_rsf *r) {
    gf_rsf_config c = cfg_zero();
    *p = case_params(deg[0], deg[1], deg[2]);
    return solve(p, &c, r);
}

/* Points of n+1 equally spaced angles on [0, theta_w] where the field cannot be evaluated or
   leaves the admissible set (sin phi + cos 2 psi_bar > 0 and gamma > 0, sec. 4.5.2). */
static int inadmissible_points(const gf_rsf *r, const gf_rsf_params *p, int n) {
    int i, bad = 0;
    for (i = 0; i <= n; i++) {
        gf_real t = p->theta_w * (gf_real)i / (gf_real)n, pb = 0, g = 0;
        if (gf_rsf_eval(r, t, &pb, &g) != GF_OK || !(GF_SIN(p->phi) + GF_COS(2 * pb) > 0) ||
            !(g > 0))
            bad++;
    }
    return bad;
}

/* The reference integrator (n steps) started from the library's gamma(0) must stay admissible
   and land on psi_bar_w: a spurious root misses by O(1). */
static void check_reference_lands(const gf_rsf_params *p, const gf_rsf *r, int n,
                                  double tolerance, const char *what) {
    if (ref_solve(p, (double)r->gamma0, n, ref_buf)) {
        GFT_CHECK(fabs((double)ref_buf[4 * n] - (double)r->psi_bar_w) <= tolerance,
                  "%s: the reference from gamma(0) ends at %.17g, psi_bar_w %.17g (tol %.3g)",
                  what, (double)ref_buf[4 * n], (double)r->psi_bar_w, tolerance);
    } else {
        GFT_CHECK(0, "%s: the reference left the admissible set", what);
    }
}

/* ------------------------------------------------------------------------------------------ */

static void test_case1_gamma0_and_boundary_values(void) {
    gf_rsf_params p = gf_rsf_params_defaults();
    gf_rsf_config c = cfg_zero();
    gf_rsf r;
    gf_real pb = GF_R(1.0), g = GF_R(0.0), pbw = GF_R(0.0);
    if (!solve(&p, &c, &r)) return;
    /* independent solution (scipy DOP853 + brentq), quoted to 12 digits */
    GFT_REL(r.gamma0, 0.358818327961, tol(1e-10, 512), "gamma(0)");
    GFT_CHECK(gf_rsf_eval(&r, GF_R(0.0), &pb, &g) == GF_OK, "eval at the axis");
    GFT_NEAR(pb, 0.0, 0.0, "psi_bar(0) = 0 exactly (initial value)");
    GFT_CHECK(gf_wall_psi_bar(p.phi, p.phi_w, 1, &pbw) == GF_OK, "wall condition");
    GFT_NEAR(r.psi_bar_w, pbw, 0.0, "the target is (2.26)");
    GFT_CHECK(gf_rsf_eval(&r, p.theta_w, &pb, &g) == GF_OK, "eval at the wall");
    /* shoot_tol 1e-14; float: a few roundings of psi_bar ~ 0.3 */
    GFT_NEAR(pb, pbw, tol(1e-12, 16), "psi_bar(theta_w) = psi_bar_w");
    GFT_NEAR(r.residual, pb - pbw, 4 * GF_REAL_EPSILON, "reported residual");
    GFT_NEAR(r.gamma_w, g, 0.0, "gamma_w is the wall knot");
    GFT_CHECK(r.nknots >= 2 && r.nknots <= r.max_knots, "knots %d of %d", r.nknots, r.max_knots);
    GFT_CHECK(r.why[0] == '\0', "why empty on success: %s", r.why);
    gf_rsf_destroy(&r);
    GFT_CHECK(r.theta == NULL && r.nknots == 0, "destroy clears");
}

static void test_wall_ratio_is_tan_phi_w(void) {
    /* (2.24): at the wall tau/sigma_n = tan phi_w, to rounding once psi_bar(theta_w) = psi_bar_w */
    const double cases[3][3] = {{23, 11.5, 30}, {57, 14.5, 30}, {10, 0, 35}};
    int k;
    for (k = 0; k < 3; k++) {
        gf_rsf_params p;
        gf_rsf r;
        gf_real t = 0, sn = 0, srr = 0, stt = 0, srt = 0;
        if (!solve_case(cases[k], &p, &r)) continue;
        GFT_CHECK(gf_rsf_wall_ratios(&r, &t, &sn) == GF_OK, "wall ratios");
        GFT_NEAR(t, tan((double)p.phi_w), tol(1e-12, 32), "|s_rt/s_tt| = tan phi_w");
        GFT_CHECK(gf_rsf_polar_stress(&r, GF_R(2.0), p.theta_w, GF_R(3.0), &srr, &stt, &srt) ==
                      GF_OK, "polar stress at the wall");
        GFT_CHECK(stt < 0, "sigma_tt compressive at the wall (%g)", (double)stt);
        /* r = 2, rho g = 3: sigma_n / (rho g r) from polar_stress = the ratio */
        GFT_REL(-stt / 6, sn, tol(1e-14, 8), "sigma_n/(rho g r)");
        GFT_NEAR(fabs((double)srt / (double)stt), tan((double)p.phi_w), tol(1e-12, 32),
                 "polar stress ratio");
        gf_rsf_destroy(&r);
    }
}

/* Narrow hoppers (theta_w 1e-3 and 1e-4 deg, wedge and cone, case 1's phi and phi_w): gamma(0)
   lies below the default scan's 1e-4 (a sliver of width 2 r theta_w carries the weight, so the
   stress scale gamma(0) is proportional to theta_w as theta_w -> 0: the two ratios 10 to 1e-3);
   the default config rescans below it. Before: GF_ENOSOLUTION, "no sign change ... in [0.0001,
   10000]" for the wedge and "theta_w beyond the mass-flow limit" for the cone. The wall check
   (2.24) holds. */
static void test_narrow_hopper(void) {
    int g;
    for (g = 0; g < 2; g++) {
        gf_real g0[2] = {0, 0};
        int k;
        for (k = 0; k < 2; k++) {
            gf_rsf_params p = case_params(k ? 1e-4 : 1e-3, 11.5, 30);
            gf_rsf r;
            gf_real t = 0, sn = 0;
            gf_status st;
            p.geometry = g ? GF_GEOMETRY_AXISYMMETRIC : GF_GEOMETRY_PLANE;
            st = gf_rsf_create(&p, NULL, NULL, &r);
            GFT_CHECK(st == GF_OK, "%s theta_w %g deg: %s %s", g ? "cone" : "wedge", k ? 1e-4 : 1e-3,
                      gf_status_name(st), r.why);
            if (st != GF_OK) continue;
            g0[k] = r.gamma0;
            GFT_CHECK(gf_rsf_wall_ratios(&r, &t, &sn) == GF_OK, "wall ratios");
            GFT_NEAR(t, tan((double)p.phi_w), tol(1e-12, 32), "narrow hopper: |s_rt/s_tt| = tan phi_w");
            gf_rsf_destroy(&r);
        }
        if (g0[1] > 0)
            GFT_NEAR((double)(g0[0] / g0[1]), 10.0, 1e-3, g ? "cone: gamma(0) ~ theta_w" : "wedge: gamma(0) ~ theta_w");
    }
}

static void test_case2_solves(void) {
    gf_rsf_params p;
    gf_rsf_config c = cfg_zero();
    gf_rsf r;
    gf_real pb = 0, g = 0;
    if (!solve_case(thesis_cases[1], &p, &r)) return;
    /* independent solution (scipy DOP853 rtol 1e-13 + brentq): 0.36009172593157157 */
    GFT_REL(r.gamma0, 0.360091725931572, tol(1e-10, 512), "case 2 gamma(0)");
    GFT_CHECK(gf_rsf_eval(&r, p.theta_w, &pb, &g) == GF_OK, "eval");
    GFT_NEAR(pb, r.psi_bar_w, tol(1e-12, 16), "case 2 psi_bar(theta_w)");
    c.method = GF_RSF_RK4;
    c.steps = 1024;
    {
        gf_rsf r4;
        if (solve(&p, &c, &r4)) {
            /* RK4 at 1024 steps: error ~ C h^4 with h = 1e-3 (observed below at order 4) */
            GFT_REL(r4.gamma0, r.gamma0, tol(1e-11, 512), "case 2 RK4 vs DOPRI5");
            gf_rsf_destroy(&r4);
        }
    }
    gf_rsf_destroy(&r);
}

/* The root must be a real root of an admissible integration: the reference integrator from the
   library's gamma(0) stays admissible and lands on psi_bar_w; the field is admissible at many
   points; and no other sign change of the residual sits below gamma(0) (first root). */
static void test_no_spurious_root(void) {
    unsigned long long seed = 12345;
    int k, checked = 0;
    for (k = 0; k < 24; k++) {
        double ph = 10 + 50 * gft_rand(&seed);
        double tw = 3 + 80 * gft_rand(&seed);
        double pw = (k % 6 == 0) ? 0.0 : 0.95 * ph * gft_rand(&seed);
        gf_rsf_params p = case_params(tw, pw, ph);
        gf_rsf_config c = cfg_zero();
        gf_rsf r;
        gf_status st = gf_rsf_create(&p, &c, NULL, &r);
        char what[80];
        int bad;
        snprintf(what, sizeof what, "case tw %g pw %g phi %g", tw, pw, ph);
        if (st == GF_ENOSOLUTION) continue; /* allowed: a case without a radial field */
        GFT_CHECK(st == GF_OK, "%s: %s (%s)", what, gf_status_name(st), r.why);
        if (st != GF_OK) continue;
        checked++;
        bad = inadmissible_points(&r, &p, 2000);
        GFT_CHECK(bad == 0, "%s: %d inadmissible points", what, bad);
        /* RK4 at 4096 steps is accurate to ~1e-13 here */
        check_reference_lands(&p, &r, 4096, tol(1e-10, 1024), what);
        {
            /* first root: below gamma(0), the residual has no value or keeps one sign */
            double g0 = (double)r.gamma0, sgn = 0;
            int j, changes = 0;
            for (j = 1; j <= 40; j++) {
                double gj = g0 * (0.02 + 0.975 * j / 40.0);
                ld end;
                if (!ref_solve(&p, gj, 1024, ref_buf)) {
                    sgn = 0;
                    continue;
                }
                end = ref_buf[4 * 1024] - (ld)r.psi_bar_w;
                if (sgn != 0 && (end > 0) != (sgn > 0)) changes++;
                sgn = end > 0 ? 1 : -1;
            }
            GFT_CHECK(changes == 0, "%s: sign change below gamma(0)", what);
        }
        gf_rsf_destroy(&r);
    }
    GFT_CHECK(checked >= 12, "only %d of 24 random cases solved", checked);
}

/* phi_w near phi: psi_bar_w is near the singular value pi/4 + phi/2 and the root sits right at
   the edge of the admissible set (the neighbouring scan point has no value, the next admissible
   one already the wrong sign); the edge search must find it, and it must be a real root. */
static void test_root_at_the_edge_of_the_admissible_set(void) {
    const double cases[3][3] = {{23, 29.99, 30}, {60, 44, 45}, {85, 30, 60}};
    int k;
    for (k = 0; k < 3; k++) {
        gf_rsf_params p;
        gf_rsf r;
        gf_real t = 0, sn = 0;
        char what[32];
        int bad;
        snprintf(what, sizeof what, "edge case %d", k);
        if (!solve_case(cases[k], &p, &r)) continue;
        /* F is steep at the edge: the residual is limited by the resolution of gamma(0); the
           library accepts such a root up to max(100 shoot_tol, 1000 eps) (gf_rsf_config) */
        GFT_NEAR(r.residual, 0.0, tol(1e-12, 1000), "residual at the edge");
        gf_rsf_wall_ratios(&r, &t, &sn);
        GFT_NEAR(t, tan((double)p.phi_w), tol(1e-12, 1000), "wall ratio at the edge");
        bad = inadmissible_points(&r, &p, 1000);
        GFT_CHECK(bad == 0, "%s: %d inadmissible points", what, bad);
        /* near the singular wall the reference is less accurate */
        check_reference_lands(&p, &r, REF_N, tol(1e-8, 1e4), what);
        gf_rsf_destroy(&r);
    }
}

/* Dense output against the long-double reference on its grid (16384 steps: RK4 error ~1e-17). */
static void test_dense_output_accuracy(void) {
    int k;
    for (k = 0; k < 2; k++) {
        gf_rsf_params p;
        gf_rsf r;
        double e_psi = 0, e_g = 0;
        int j;
        if (!solve_case(thesis_cases[k], &p, &r)) continue;
        if (!ref_solve(&p, (double)r.gamma0, REF_N, ref_buf)) {
            GFT_CHECK(0, "reference failed");
            continue;
        }
        for (j = 0; j <= REF_N; j += 7) {
            gf_real t = (gf_real)((ld)p.theta_w * j / REF_N), pb = 0, g = 0;
            GFT_CHECK(gf_rsf_eval(&r, t, &pb, &g) == GF_OK, "eval");
            double dp = fabs((double)((ld)pb - ref_buf[4 * j]));
            double dg = fabs((double)((ld)g - ref_buf[4 * j + 1]));
            if (dp > e_psi) e_psi = dp;
            if (dg > e_g) e_g = dg;
        }
        /* DOPRI5 rtol 1e-13 with the dense output under the same control: a few rtol globally
           (measured 1e-14..1e-13); float: rtol 1e-6 */
        printf("# case %d dense output: max error psi_bar %.3g gamma %.3g (%d knots)\n", k + 1,
               e_psi, e_g, r.nknots);
        GFT_CHECK(e_psi <= tol(2e-13, 64) && e_g <= tol(2e-13, 64),
                  "case %d: dense output error psi_bar %.3g gamma %.3g", k + 1, e_psi, e_g);
        gf_rsf_destroy(&r);
    }
}

/* Integrators and step sizes agree; RK4 converges at order 4 (gamma(0), psi_bar at mid-angle
   through the dense output, and the wall ratio). */
static void test_integrators_agree_and_rk4_order(void) {
    gf_rsf_params p = gf_rsf_params_defaults();
    gf_rsf_config c = cfg_zero();
    gf_rsf ref, r;
    if (!solve(&p, &c, &ref)) return;
    c.rtol = GF_R(1e-9);
    c.atol = GF_R(1e-11);
    if (solve(&p, &c, &r)) {
        /* a looser DOPRI5 agrees to about its tolerance */
        GFT_REL(r.gamma0, ref.gamma0, tol(1e-8, 512), "DOPRI5 rtol 1e-9 vs 1e-13");
        gf_rsf_destroy(&r);
    }
#ifdef GRANFLOW_REAL_FLOAT
    gf_rsf_destroy(&ref);
    GFT_SKIP("float: RK4 errors reach rounding before the order can be seen");
#else
    {
    double e[4], em[4];
    int i, n;
    c = cfg_zero();
    c.method = GF_RSF_RK4;
    for (i = 0, n = 8; i < 4; i++, n *= 2) {
        gf_real pm = 0, pr = 0;
        c.steps = n;
        if (!solve(&p, &c, &r)) return;
        e[i] = fabs(r.gamma0 - ref.gamma0);
        gf_rsf_eval(&r, p.theta_w / 2, &pm, NULL);
        gf_rsf_eval(&ref, p.theta_w / 2, &pr, NULL);
        em[i] = fabs(pm - pr);
        gf_rsf_destroy(&r);
    }
    for (i = 0; i < 3; i++) {
        double o = log(e[i] / e[i + 1]) / log(2.0), om = log(em[i] / em[i + 1]) / log(2.0);
        /* classical RK4: order 4 (asymptotic band 3.7..4.3 for these step counts) */
        printf("# RK4 %d->%d steps: error gamma(0) %.3g -> %.3g, order %.3f; psi_bar mid %.3f\n",
               8 << i, 16 << i, e[i], e[i + 1], o, om);
        GFT_CHECK(o > 3.7 && o < 4.3, "RK4 order in gamma(0) %d->%d steps: %.3f", 8 << i,
                  16 << i, o);
        GFT_CHECK(om > 3.6 && om < 4.4, "RK4 order of psi_bar(theta_w/2): %.3f", om);
    }
    c.steps = 2048;
    if (solve(&p, &c, &r)) {
        /* e(64) * (64/2048)^4 ~ 1e-14: fine RK4 agrees with DOPRI5 to ~1e-13 */
        GFT_REL(r.gamma0, ref.gamma0, 1e-12, "RK4 2048 steps vs DOPRI5");
        GFT_NEAR(r.residual, 0.0, 1e-12, "RK4 residual");
        gf_rsf_destroy(&r);
    }
    gf_rsf_destroy(&ref);
    }
#endif
}

/* (4.55) by Simpson against the reference's ln r, the Simpson order, and the line is a
   beta-characteristic: d ln r / d theta = cot(psi_bar + pi/4 + phi/2) (4.54) and, in Cartesian
   form, its direction is psi + eps (eps = pi/4 + phi/2), the beta direction of sec. 4.2. */
static void test_beta_line(void) {
    gf_rsf_params p = gf_rsf_params_defaults();
    gf_rsf_config c = cfg_zero();
    gf_rsf r;
    enum { N = 32, NF = 4000 };
    gf_real th[N + 1], rr[N + 1];
    static gf_real thf[NF + 1], rf[NF + 1];
    double emax = 0, ep[3];
    int i, k;
    if (!solve(&p, &c, &r)) return;
    if (!ref_solve(&p, (double)r.gamma0, REF_N, ref_buf)) return;
    GFT_CHECK(gf_rsf_beta_line(&r, GF_R(2.5), N, 0, th, rr) == GF_OK, "beta line");
    GFT_NEAR(th[0], 0.0, 0.0, "starts on the axis");
    GFT_NEAR(th[N], p.theta_w, 0.0, "ends on the wall");
    GFT_NEAR(rr[0], 2.5, 0.0, "r0");
    for (i = 0; i <= N; i++) {
        double ref = 2.5 * (double)expl(ref_buf[4 * (i * (REF_N / N)) + 2]);
        double e = fabs((double)rr[i] - ref) / ref;
        if (e > emax) emax = e;
    }
    /* 8 Simpson panels per gap of theta_w/32: h^4/180 |f''''| theta_w ~ 1e-14 (measured) */
    printf("# beta line: max rel error of r %.3g\n", emax);
    GFT_CHECK(emax <= tol(1e-12, 64), "beta line r vs reference: rel err %.3g", emax);
    for (k = 0; k < 3; k++) { /* Simpson order: 2, 4, 8 panels on 2 gaps */
        gf_real t2[3], r2[3];
        gf_rsf_beta_line(&r, GF_R(1.0), 2, 2 << k, t2, r2);
        ep[k] = fabs((double)r2[2] - (double)expl(ref_buf[4 * REF_N + 2]));
    }
#ifndef GRANFLOW_REAL_FLOAT
    for (k = 0; k < 2; k++) {
        double o = log(ep[k] / ep[k + 1]) / log(2.0);
        GFT_CHECK(o > 3.6 && o < 4.4, "Simpson order %.3f (%d->%d panels)", o, 2 << k, 4 << k);
    }
#else
    (void)ep; /* float: the Simpson errors are below rounding already at 2 panels */
#endif
    GFT_CHECK(gf_rsf_beta_line(&r, GF_R(1.0), NF, 2, thf, rf) == GF_OK, "fine line");
    {
        double ed = 0, ec = 0, eps = 3.14159265358979323846 / 4 + (double)p.phi / 2;
        for (i = 1; i < NF; i++) {
            gf_real pb = 0, x0 = 0, y0 = 0, x1 = 0, y1 = 0, psi = 0;
            double dl = (log((double)rf[i + 1]) - log((double)rf[i - 1])) /
                        ((double)thf[i + 1] - (double)thf[i - 1]);
            double a, cr, dx, dy;
            gf_rsf_eval(&r, thf[i], &pb, NULL);
            a = (double)pb + eps;
            if (fabs(dl - cos(a) / sin(a)) > ed) ed = fabs(dl - cos(a) / sin(a));
            /* chord direction vs the beta direction psi + eps at the midpoint node */
            gf_rsf_point(&r, rf[i - 1], thf[i - 1], 1, &x0, &y0, NULL, NULL);
            gf_rsf_point(&r, rf[i + 1], thf[i + 1], 1, &x1, &y1, NULL, NULL);
            gf_rsf_point(&r, rf[i], thf[i], 1, NULL, NULL, NULL, &psi);
            dx = (double)x1 - (double)x0;
            dy = (double)y1 - (double)y0;
            cr = (dx * sin((double)psi + eps) - dy * cos((double)psi + eps)) / sqrt(dx * dx + dy * dy);
            if (fabs(cr) > ec) ec = fabs(cr);
        }
        /* central differences with dtheta = 1e-4: O(dtheta^2) ~ 1e-8 (measured 3e-9); float:
           rounding of ln r over 2 dtheta, ~ eps / dtheta = 1e4 eps (measured 5e-4) */
        printf("# beta line: (4.54) residual %.3g, direction residual %.3g\n", ed, ec);
        GFT_CHECK(ed <= tol(1e-7, 1e5), "d ln r/d theta vs (4.54): %.3g", ed);
        GFT_CHECK(ec <= tol(1e-7, 1e5), "chord direction vs psi + eps: %.3g", ec);
    }
    gf_rsf_destroy(&r);
}

/* (4.72): h against the reference's ln|h|; h(0) = -1; and (v_r, v_theta) = (h/r, 0) satisfies
   Spencer's equations (2.21)/(2.22) with nu = 0 in Cartesian form (central differences). */
static void test_velocity_h(void) {
    int k;
    for (k = 0; k < 2; k++) {
        gf_rsf_params p;
        gf_rsf r;
        gf_real th[9], h[9];
        double emax = 0, rmax = 0;
        int i;
        if (!solve_case(thesis_cases[k], &p, &r)) continue;
        if (!ref_solve(&p, (double)r.gamma0, REF_N, ref_buf)) continue;
        for (i = 0; i < 9; i++) th[i] = (gf_real)((ld)p.theta_w * (8 - i) / 8); /* any order */
        GFT_CHECK(gf_rsf_velocity_h(&r, 9, th, 0, h) == GF_OK, "velocity h");
        GFT_NEAR(h[8], -1.0, 0.0, "h(0) = -1");
        for (i = 0; i < 9; i++) {
            double ref = -(double)expl(ref_buf[4 * ((8 - i) * (REF_N / 8)) + 3]);
            double e = fabs((double)h[i] - ref);
            if (e > emax) emax = e;
            GFT_CHECK(h[i] < 0, "h < 0 (flow toward the apex)");
        }
        {
            /* the same h whatever the order of the angles (ascending input reuses the sums) */
            gf_real ta[9], ha[9], h1 = 0;
            int same = 1;
            for (i = 0; i < 9; i++) ta[i] = th[8 - i];
            gf_rsf_velocity_h(&r, 9, ta, 0, ha);
            for (i = 0; i < 9; i++) {
                gf_rsf_velocity_h(&r, 1, &th[i], 0, &h1);
                same = same && ha[8 - i] == h[i] && h1 == h[i];
            }
            GFT_CHECK(same, "h independent of the order of the angles");
        }
        /* Simpson on the knot intervals: error far below the dense output's (~1e-13) */
        printf("# case %d h: max error %.3g\n", k + 1, emax);
        GFT_CHECK(emax <= tol(1e-12, 64), "case %d: h vs reference %.3g", k + 1, emax);
        {
            /* residuals at interior points; central differences with step d = eps^(1/3) r,
               error ~ eps^(2/3) times the derivative scale |h|/r^2 */
            double d = cbrt((double)GF_REAL_EPSILON), sphi = sin((double)p.phi);
            int a;
            for (a = 1; a < 8; a++) {
                double t = (double)p.theta_w * a / 8, rad = 1.7;
                double x = rad * cos(t), y = rad * sin(t), vx[4], vy[4], scale;
                double px[4] = {x + d * rad, x - d * rad, x, x};
                double py[4] = {y, y, y + d * rad, y - d * rad};
                gf_real tt[4], hh[4], pb = 0, h0 = 0, t0 = (gf_real)t;
                int q;
                for (q = 0; q < 4; q++) tt[q] = (gf_real)atan2(py[q], px[q]);
                if (gf_rsf_velocity_h(&r, 4, tt, 0, hh) != GF_OK) {
                    GFT_CHECK(0, "h at the stencil");
                    continue;
                }
                gf_rsf_velocity_h(&r, 1, &t0, 0, &h0);
                for (q = 0; q < 4; q++) {
                    double rq = sqrt(px[q] * px[q] + py[q] * py[q]);
                    vx[q] = (double)hh[q] / rq * px[q] / rq;
                    vy[q] = (double)hh[q] / rq * py[q] / rq;
                }
                gf_rsf_eval(&r, t0, &pb, NULL);
                {
                    double dvxdx = (vx[0] - vx[1]) / (2 * d * rad), dvydx = (vy[0] - vy[1]) / (2 * d * rad);
                    double dvxdy = (vx[2] - vx[3]) / (2 * d * rad), dvydy = (vy[2] - vy[3]) / (2 * d * rad);
                    double psi = (double)pb + t; /* psi = psi_bar + theta */
                    /* (2.21) nu = 0: incompressible; (2.22) nu = 0, Omega = v.grad psi = 0 for
                       radial v and psi(theta) */
                    double r1 = dvxdx + dvydy;
                    double r2 = (dvxdx - dvydy) * sin(2 * psi) - (dvxdy + dvydx) * cos(2 * psi) -
                                (dvxdy - dvydx) * sphi;
                    scale = fabs((double)h0) / (rad * rad);
                    if (fabs(r1) / scale > rmax) rmax = fabs(r1) / scale;
                    if (fabs(r2) / scale > rmax) rmax = fabs(r2) / scale;
                }
            }
            printf("# case %d Spencer (2.21)/(2.22) residual %.3g\n", k + 1, rmax);
            GFT_CHECK(rmax <= 100 * pow((double)GF_REAL_EPSILON, 2.0 / 3.0),
                      "case %d: Spencer residual %.3g", k + 1, rmax);
        }
        gf_rsf_destroy(&r);
    }
}

/* Cartesian equilibrium (2.8) with gravity -x: d sxx/dx + d sxy/dy - rho g = 0,
   d sxy/dx + d syy/dy = 0, central differences of the stresses from gf_rsf_point (4.56); and
   gf_rsf_point agrees with gf_rsf_polar_stress rotated to x, y. */
static void test_equilibrium_and_point(void) {
    int k;
    for (k = 0; k < 2; k++) {
        gf_rsf_params p;
        gf_rsf r;
        double rho_g = 2.0, d = cbrt((double)GF_REAL_EPSILON), emax = 0, erot = 0;
        double sphi;
        int a;
        if (!solve_case(thesis_cases[k], &p, &r)) continue;
        sphi = sin((double)p.phi);
        for (a = 1; a < 10; a++) {
            double t = (double)p.theta_w * a / 10, rad = 3.0, x = rad * cos(t), y = rad * sin(t);
            double px[4] = {x + d * rad, x - d * rad, x, x}, py[4] = {y, y, y + d * rad, y - d * rad};
            double sxx[4], syy[4], sxy[4];
            int q;
            for (q = 0; q < 4; q++) {
                gf_real rq = (gf_real)sqrt(px[q] * px[q] + py[q] * py[q]);
                gf_real tq = (gf_real)atan2(py[q], px[q]), pp = 0, psi = 0;
                double qq;
                gf_rsf_point(&r, rq, tq, (gf_real)rho_g, NULL, NULL, &pp, &psi);
                qq = (double)pp * sphi; /* q = p sin phi on the yield surface */
                sxx[q] = -(double)pp + qq * cos(2 * (double)psi);
                syy[q] = -(double)pp - qq * cos(2 * (double)psi);
                sxy[q] = qq * sin(2 * (double)psi);
            }
            {
                double h2 = 2 * d * rad;
                double e1 = (sxx[0] - sxx[1]) / h2 + (sxy[2] - sxy[3]) / h2 - rho_g;
                double e2 = (sxy[0] - sxy[1]) / h2 + (syy[2] - syy[3]) / h2;
                if (fabs(e1) / rho_g > emax) emax = fabs(e1) / rho_g;
                if (fabs(e2) / rho_g > emax) emax = fabs(e2) / rho_g;
            }
            {
                gf_real srr = 0, stt = 0, srt = 0, pp = 0, psi = 0, xx = 0, yy = 0;
                double cs = cos(t), sn = sin(t), qq, ax, ay, axy;
                gf_rsf_polar_stress(&r, (gf_real)rad, (gf_real)t, (gf_real)rho_g, &srr, &stt, &srt);
                gf_rsf_point(&r, (gf_real)rad, (gf_real)t, (gf_real)rho_g, &xx, &yy, &pp, &psi);
                qq = (double)pp * sphi;
                ax = (double)srr * cs * cs + (double)stt * sn * sn - 2 * (double)srt * sn * cs;
                ay = (double)srr * sn * sn + (double)stt * cs * cs + 2 * (double)srt * sn * cs;
                axy = ((double)srr - (double)stt) * sn * cs + (double)srt * (cs * cs - sn * sn);
                erot = fmax(erot, fabs(ax - (-(double)pp + qq * cos(2 * (double)psi))) / rho_g / rad);
                erot = fmax(erot, fabs(ay - (-(double)pp - qq * cos(2 * (double)psi))) / rho_g / rad);
                erot = fmax(erot, fabs(axy - qq * sin(2 * (double)psi)) / rho_g / rad);
                GFT_NEAR(xx, x, 8 * (double)GF_REAL_EPSILON * rad, "x = r cos theta");
                GFT_NEAR(yy, y, 8 * (double)GF_REAL_EPSILON * rad, "y = r sin theta");
            }
        }
        /* central differences: eps^(2/3) relative to the stress gradient scale ~ rho g */
        printf("# case %d equilibrium residual %.3g, point vs polar %.3g\n", k + 1, emax, erot);
        GFT_CHECK(emax <= 100 * pow((double)GF_REAL_EPSILON, 2.0 / 3.0),
                  "case %d: equilibrium residual %.3g", k + 1, emax);
        GFT_CHECK(erot <= 64 * (double)GF_REAL_EPSILON, "case %d: point vs polar %.3g", k + 1, erot);
        gf_rsf_destroy(&r);
    }
}

static void test_rhs(void) {
    gf_rsf_params p = gf_rsf_params_defaults();
    gf_real d1 = 7, d2 = 7;
    double s = 0.5, c2 = cos(0.2), s2 = sin(0.2);
    /* (4.51), (4.52) at psi_bar 0.1, gamma 0.4, theta 0.3 evaluated here in double */
    double e1 = ((1 / s - 2 * c2 - 3 * s) * 0.4 + cos(0.3) + s * cos(0.5)) / (2 * (c2 + s) * 0.4);
    double e2 = (s2 * 0.4 + s * sin(0.5)) / (s + c2);
    GFT_CHECK(gf_rsf_rhs(&p, GF_R(0.3), GF_R(0.1), GF_R(0.4), &d1, &d2) == GF_OK, "rhs");
    GFT_REL(d1, e1, 16 * GF_REAL_EPSILON, "(4.51)");
    GFT_REL(d2, e2, 16 * GF_REAL_EPSILON, "(4.52)");
    GFT_CHECK(gf_rsf_rhs(&p, GF_R(0.3), GF_R(0.1), GF_R(0.0), &d1, &d2) == GF_EDOMAIN &&
                  d1 == 0 && d2 == 0, "gamma = 0 outside the admissible set");
    GFT_CHECK(gf_rsf_rhs(&p, GF_R(0.3), GF_R(1.2), GF_R(0.4), &d1, &d2) == GF_EDOMAIN,
              "sin phi + cos 2 psi_bar < 0 outside");
    GFT_CHECK(gf_rsf_rhs(&p, GF_R(0.3), GF_R(0.1), GF_R(0.4), NULL, &d2) == GF_EINVAL, "NULL");
}

static void test_ask_then_fill(void) {
    gf_rsf_params p = gf_rsf_params_defaults();
    gf_rsf_config c = cfg_zero();
    gf_rsf a, b;
    size_t bytes = 0;
    char *buf;
    int i;
    c.method = GF_RSF_RK4;
    c.steps = 100;
    GFT_CHECK(gf_rsf_workspace_size(&p, &c, &bytes, NULL) == GF_OK && bytes > 0, "size");
    buf = (char *)malloc(bytes + 1);
    /* an odd offset: init aligns inside the buffer (the size includes the slack) */
    GFT_CHECK(gf_rsf_init(&p, &c, buf + 1, bytes, &a) == GF_OK, "init: %s", a.why);
    GFT_CHECK(gf_rsf_init(&p, &c, buf + 1, bytes - 1 - sizeof(gf_real), &b) == GF_ETOOSMALL,
              "small buffer -> GF_ETOOSMALL");
    GFT_CHECK(b.why[0] != '\0', "why for small buffer");
    GFT_CHECK(gf_rsf_init(&p, &c, buf + 1, bytes, &a) == GF_OK, "init again");
    if (solve(&p, &c, &b)) {
        GFT_CHECK(a.nknots == 101 && b.nknots == 101, "RK4 100 steps: 101 knots");
        for (i = 0; i < a.nknots && i < b.nknots; i++)
            GFT_CHECK(a.psi_bar[i] == b.psi_bar[i] && a.gamma[i] == b.gamma[i], "same knots");
        gf_rsf_destroy(&b);
    }
    gf_rsf_destroy(&a); /* init memory is the caller's: destroy must not free it */
    free(buf);
}

static void check_status(gf_rsf_params p, gf_status want, const char *what) {
    gf_rsf_config c = cfg_zero();
    gf_rsf r;
    gf_status st = gf_rsf_create(&p, &c, NULL, &r);
    GFT_CHECK(st == want, "%s: got %s, want %s (%s)", what, gf_status_name(st),
              gf_status_name(want), r.why);
    GFT_CHECK(st == GF_OK || r.why[0] != '\0', "%s: a reason", what);
    GFT_CHECK(st == GF_OK || (r.mem_ == NULL && r.nknots == 0), "%s: nothing kept", what);
    gf_rsf_destroy(&r);
}

static void test_bad_input(void) {
    gf_rsf_params p = gf_rsf_params_defaults(), q;
    volatile double zero = 0.0;
    gf_real nan_ = (gf_real)(zero / zero), inf_ = (gf_real)(1.0 / zero);
    gf_rsf_config c;
    gf_rsf r;
    gf_real v = 0, th[2], rr[2];
    q = p; q.phi_w = DEG(31.0); check_status(q, GF_ENOSOLUTION, "phi_w > phi");
    q = p; q.phi_w = q.phi; check_status(q, GF_ENOSOLUTION, "phi_w = phi");
    q = p; q.theta_w = 0; check_status(q, GF_EINVAL, "theta_w = 0");
    q = p; q.theta_w = DEG(-5.0); check_status(q, GF_EINVAL, "theta_w < 0");
    q = p; q.theta_w = GF_PI / 2; check_status(q, GF_EINVAL, "theta_w = 90 deg");
    q = p; q.theta_w = DEG(95.0); check_status(q, GF_EINVAL, "theta_w > 90 deg");
    q = p; q.phi = 0; check_status(q, GF_EINVAL, "phi = 0");
    q = p; q.phi = GF_PI / 2; check_status(q, GF_EINVAL, "phi = 90 deg");
    q = p; q.phi_w = DEG(-1.0); check_status(q, GF_EINVAL, "phi_w < 0");
    q = p; q.theta_w = nan_; check_status(q, GF_EINVAL, "theta_w NaN");
    q = p; q.phi = nan_; check_status(q, GF_EINVAL, "phi NaN");
    q = p; q.phi_w = nan_; check_status(q, GF_EINVAL, "phi_w NaN");
    q = p; q.theta_w = inf_; check_status(q, GF_EINVAL, "theta_w Inf");
    q = p; q.phi_w = inf_; check_status(q, GF_EINVAL, "phi_w Inf");
    GFT_CHECK(gf_rsf_create(NULL, NULL, NULL, &r) == GF_EINVAL, "NULL params");
    GFT_CHECK(gf_rsf_create(&p, NULL, NULL, NULL) == GF_EINVAL, "NULL rsf");
    /* config */
    c = cfg_zero(); c.method = 7;
    GFT_CHECK(gf_rsf_create(&p, &c, NULL, &r) == GF_EINVAL && r.why[0], "unknown method");
    c = cfg_zero(); c.steps = -1;
    GFT_CHECK(gf_rsf_create(&p, &c, NULL, &r) == GF_EINVAL, "negative steps");
    c = cfg_zero(); c.rtol = nan_;
    GFT_CHECK(gf_rsf_create(&p, &c, NULL, &r) == GF_EINVAL, "rtol NaN");
    c = cfg_zero(); c.scan_points = 1;
    GFT_CHECK(gf_rsf_create(&p, &c, NULL, &r) == GF_EINVAL, "scan_points 1");
    c = cfg_zero(); c.scan_gamma_min = 5; c.scan_gamma_max = 2;
    GFT_CHECK(gf_rsf_create(&p, &c, NULL, &r) == GF_EINVAL, "scan range reversed");
    /* shooting without a root in the scan range: no spurious answer */
    c = cfg_zero(); c.scan_gamma_min = GF_R(1.0); c.scan_gamma_max = GF_R(10.0);
    GFT_CHECK(gf_rsf_create(&p, &c, NULL, &r) == GF_ENOSOLUTION && r.why[0], "no root: %s",
              r.why);
    /* dense-output capacity: DOPRI5 limited to 10 accepted steps */
    c = cfg_zero(); c.steps = 10;
    GFT_CHECK(gf_rsf_create(&p, &c, NULL, &r) == GF_ENOCONV && r.why[0], "too few steps: %s",
              r.why);
    /* evaluation of a solved field */
    c = cfg_zero();
    if (!solve(&p, &c, &r)) return;
    GFT_CHECK(gf_rsf_eval(&r, -GF_R(0.1), &v, NULL) == GF_EDOMAIN, "theta < 0");
    GFT_CHECK(gf_rsf_eval(&r, p.theta_w * GF_R(1.01), &v, NULL) == GF_EDOMAIN, "theta > theta_w");
    GFT_CHECK(gf_rsf_eval(&r, nan_, &v, NULL) == GF_EDOMAIN, "theta NaN");
    GFT_CHECK(gf_rsf_eval(&r, p.theta_w * (1 + 4 * GF_REAL_EPSILON), &v, NULL) == GF_OK,
              "a few ulps beyond the wall are clamped");
    GFT_CHECK(gf_rsf_polar_stress(&r, 1, 0, -GF_R(1.0), &v, &v, &v) == GF_EINVAL, "rho_g < 0");
    GFT_CHECK(gf_rsf_polar_stress(&r, -1, 0, 1, &v, &v, &v) == GF_EINVAL, "r < 0");
    GFT_CHECK(gf_rsf_point(&r, 1, 0, nan_, &v, &v, &v, &v) == GF_EINVAL, "rho_g NaN");
    {
        /* finite inputs whose product overflows: a status, never Inf in the outputs */
#ifdef GRANFLOW_REAL_FLOAT
        gf_real big = GF_R(1e30);
#else
        gf_real big = GF_R(1e200);
#endif
        v = 7;
        GFT_CHECK(gf_rsf_point(&r, big, 0, big, NULL, NULL, &v, NULL) == GF_ENONFINITE && v == 7,
                  "r rho_g overflow (point)");
        GFT_CHECK(gf_rsf_polar_stress(&r, big, 0, big, &v, NULL, NULL) == GF_ENONFINITE &&
                      v == 7, "r rho_g overflow (polar stress)");
    }
    {
        /* r0 near the largest real: r grows along the line (case 1) and overflows; nothing
           non-finite may be written */
#ifdef GRANFLOW_REAL_FLOAT
        gf_real huge = GF_R(3.3e38);
#else
        gf_real huge = GF_R(1.7e308);
#endif
        gf_real tb[5], rb[5];
        int i, finite = 1;
        for (i = 0; i < 5; i++) tb[i] = rb[i] = 0;
        GFT_CHECK(gf_rsf_beta_line(&r, huge, 4, 2, tb, rb) == GF_ENONFINITE, "beta line overflow");
        for (i = 0; i < 5; i++) finite = finite && GF_ISFINITE(rb[i]) && GF_ISFINITE(tb[i]);
        GFT_CHECK(finite, "no Inf written by the beta line");
    }
    GFT_CHECK(gf_rsf_beta_line(&r, 1, 1, 3, th, rr) == GF_EINVAL, "odd panels");
    GFT_CHECK(gf_rsf_beta_line(&r, 1, 0, 2, th, rr) == GF_EINVAL, "n = 0");
    GFT_CHECK(gf_rsf_beta_line(&r, 0, 1, 2, th, rr) == GF_EINVAL, "r0 = 0");
    th[0] = p.theta_w * 2;
    GFT_CHECK(gf_rsf_velocity_h(&r, 1, th, 0, rr) == GF_EDOMAIN, "h outside");
    GFT_CHECK(gf_rsf_velocity_h(&r, 1, th, 5, rr) == GF_EINVAL, "h odd panels");
    gf_rsf_destroy(&r);
    GFT_CHECK(gf_rsf_eval(&r, 0, &v, NULL) == GF_EINVAL, "destroyed field");
    GFT_CHECK(gf_rsf_wall_ratios(&r, &v, &v) == GF_EINVAL, "destroyed field: ratios");
}

static void test_failing_allocator(void) {
    gf_rsf_params p = gf_rsf_params_defaults();
    gf_rsf_config c = cfg_zero();
    gft_failing_alloc f = {0, 1, 0};
    gf_allocator a;
    gf_rsf r;
    a.alloc_fn = gft_fail_alloc;
    a.free_fn = gft_fail_free;
    a.user = &f;
    GFT_CHECK(gf_rsf_create(&p, &c, &a, &r) == GF_ENOMEM && r.why[0], "ENOMEM");
    GFT_CHECK(f.live == 0 && r.mem_ == NULL && r.theta == NULL, "nothing live after ENOMEM");
    f.calls = 0;
    f.fail_at = 0;
    GFT_CHECK(gf_rsf_create(&p, &c, &a, &r) == GF_OK, "allocator that works");
    GFT_CHECK(f.live == 1, "one block");
    gf_rsf_destroy(&r);
    GFT_CHECK(f.live == 0, "destroy frees through the allocator");
    /* a failure after the allocation (no root in the scan range) frees it too */
    c.scan_gamma_min = GF_R(1.0);
    c.scan_gamma_max = GF_R(10.0);
    GFT_CHECK(gf_rsf_create(&p, &c, &a, &r) == GF_ENOSOLUTION, "no root");
    GFT_CHECK(f.live == 0, "no leak on a failed solve");
}

int main(void) {
    GFT_RUN(test_case1_gamma0_and_boundary_values);
    GFT_RUN(test_wall_ratio_is_tan_phi_w);
    GFT_RUN(test_case2_solves);
    GFT_RUN(test_narrow_hopper);
    GFT_RUN(test_no_spurious_root);
    GFT_RUN(test_root_at_the_edge_of_the_admissible_set);
    GFT_RUN(test_dense_output_accuracy);
    GFT_RUN(test_integrators_agree_and_rk4_order);
    GFT_RUN(test_beta_line);
    GFT_RUN(test_velocity_h);
    GFT_RUN(test_equilibrium_and_point);
    GFT_RUN(test_rhs);
    GFT_RUN(test_ask_then_fill);
    GFT_RUN(test_bad_input);
    GFT_RUN(test_failing_allocator);
    return gft_summary("test_rsf");
}
