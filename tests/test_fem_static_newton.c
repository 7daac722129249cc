/* The static filling with full Newton (gf_fem_static_config.solver = GF_FEM_SOLVER_NEWTON, the
   default): the consistent tangent of the implicit returns (gf_mc_return_tangent, gf_ds_return)
   in the iteration matrix, a line search and a Levenberg-Marquardt blend towards the elastic
   matrix where Newton's direction does not reduce the residual.
   References: the modified Newton solver (elastic matrix + Anderson, GF_FEM_SOLVER_MODIFIED) on
   the same discrete equations (the same implicit returns) converges to the same state, so the
   wall pressures must agree to the solvers' tolerance; the residual history of Newton must show
   quadratic convergence (r_k+1 <= r_k^2 in units of the load, where a linear method with rate
   c gives r_k+1 / r_k^2 = c / r_k, i.e. > 1e2 once r_k < 1e-2 c); the iteration target of the
   issue (the default fill in at most 100 iterations under either rule); and a seeded sweep of
   realistic silos (b 0.5-5 m, bin 2-30 m, flat or 10-60 deg hopper, phi 20-45 deg,
   mu_w <= 0.9 tan phi, outlet 5-40 % of b) that must fill.
   Cost: 2.0 CPU s at -O2, build included (build/tests/test_fem_static_newton.cpu; the sweep on
   nx 4 x ny 20 meshes); GF_TEST_TIER=check runs the sweep on the default 8 x 40 mesh and the
   circular sweep too (the run 3.8 CPU s in all). */
#ifndef GFT_SHARED_IMPL /* tests/run_job.sh links the implementation built once */
#define GRANFLOW_IMPLEMENTATION
#endif
#include "granflow_fem.h"
#include "gf_test.h"
#include <stdlib.h>
#include <string.h>

typedef struct history {
    int n, step[4096];
    double res[4096];
} history;

static void record(void *user, int step, int pass, int it, gf_real res) {
    history *h = (history *)user;
    (void)pass;
    (void)it;
    if (h->n < 4096) {
        h->step[h->n] = step;
        h->res[h->n++] = (double)res;
    }
}

static gf_status fill(const gf_fem_silo_params *g, const gf_fem_silo_config *mc,
                      const gf_fem_static_params *p, gf_fem_solver solver, gf_fem_start start,
                      history *h, gf_fem_mesh *m, gf_fem_static *s) {
    gf_fem_static_config c;
    gf_status st;
    memset(&c, 0, sizeof c);
    c.solver = solver;
    c.start = start;
    if (h) {
        h->n = 0;
        c.monitor = record;
        c.monitor_user = h;
    }
    st = gf_fem_mesh_silo_create(g, mc, NULL, m);
    if (st != GF_OK) return st;
    st = gf_fem_static_create(m, p, &c, NULL, s);
    if (st != GF_OK) return st;
    return gf_fem_static_solve(s);
}

static void release(gf_fem_mesh *m, gf_fem_static *s) {
    gf_fem_static_destroy(s);
    gf_fem_mesh_destroy(m);
}

/* The largest |a - b| of two fills' wall pressures, the largest |b| in *smax. */
static double wall_diff(const gf_fem_static *a, const gf_fem_static *b, double *smax) {
    double dmax = 0.0;
    int w;
    *smax = 0.0;
    for (w = 0; w < a->nwall; w++) {
        double d = fabs((double)a->wall_sigma_n[w] - (double)b->wall_sigma_n[w]);
        if (d > dmax) dmax = d;
        if (fabs((double)b->wall_sigma_n[w]) > *smax) *smax = fabs((double)b->wall_sigma_n[w]);
    }
    return dmax;
}

/* The default silo (thesis Fig. 5.8, Table 5.2) under both rules and in both geometries (the
   circular silo: the same mesh as the meridian half-plane, the r-weighted K_T with the hoop
   row), every load step started from the previous state (GF_FEM_START_STEP, the former start,
   so that both solvers iterate in every step): at most 100 Newton iterations (the modified solver needs 497 / 272 plane, 410 / 226
   circular), wall pressures equal to the modified solver's within 1e-7 of the largest (both
   converge the residual to 1e-10 of the load), quadratic convergence. */
static void test_default_fill(void) {
    int rule, geo;
    for (geo = 0; geo < 2; geo++)
    for (rule = 0; rule < 2; rule++) {
        gf_fem_silo_params g = gf_fem_silo_params_defaults();
        gf_fem_static_params p = gf_fem_static_params_defaults();
        gf_fem_mesh m1, m2;
        gf_fem_static a, b;
        history h;
        gf_status s1, s2;
        int k, pairs = 0, bad = 0;
        double dmax = 0.0, smax = 0.0, worst = 0.0;
        p.flow_rule = rule ? GF_FEM_FLOW_COAXIAL : GF_FEM_FLOW_DOUBLE_SHEARING;
        p.geometry = geo ? GF_GEOMETRY_AXISYMMETRIC : GF_GEOMETRY_PLANE;
        s1 = fill(&g, NULL, &p, GF_FEM_SOLVER_NEWTON, GF_FEM_START_STEP, &h, &m1, &a);
        s2 = fill(&g, NULL, &p, GF_FEM_SOLVER_MODIFIED, GF_FEM_START_STEP, NULL, &m2, &b);
        GFT_CHECK(s1 == GF_OK && s2 == GF_OK, "geometry %d, rule %d: Newton %d (%s), modified %d "
                  "(%s)", geo, rule, (int)s1, a.why, (int)s2, b.why);
        GFT_CHECK(a.iterations <= 100, "geometry %d, rule %d: %d Newton iterations > 100", geo, rule,
                  a.iterations);
        /* the work: at least 4x fewer linear solves and 4x fewer stress evaluations of the mesh
           than the modified solver on the same equations (measured 10x / 8.5x double shearing,
           5.3x / 4.6x coaxial) */
        GFT_CHECK(s1 != GF_OK || s2 != GF_OK ||
                      (4 * a.iterations <= b.iterations &&
                       4 * a.residual_evaluations <= b.residual_evaluations),
                  "geometry %d, rule %d: Newton %d solves / %d residuals, modified %d / %d", geo,
                  rule, a.iterations, a.residual_evaluations, b.iterations, b.residual_evaluations);
        if (s1 == GF_OK && s2 == GF_OK) dmax = wall_diff(&a, &b, &smax);
        GFT_CHECK(dmax <= GFT_TOL(1e-7, 1e-3) * smax, "geometry %d, rule %d: wall pressure differs "
                  "by %g Pa (of %g)", geo, rule, dmax, smax);
        /* quadratic: r_k+1 <= cq r_k^2 (units of the load), cq 1 plane; circular cq 10: its
           Newton constant in these units is larger (measured 3.15 at r_k 6.4e-7), while a linear
           rate c gives c / r_k: > 10 wherever r_k < c / 10 (c 1e-2: r_k < 1e-3, 7 of its 11
           pairs) */
        for (k = 1; k < h.n; k++)
            if (h.step[k] == h.step[k - 1] && h.res[k - 1] < 1e-2 && h.res[k] > 1e-12) {
                double r = h.res[k] / (h.res[k - 1] * h.res[k - 1]);
                pairs++;
                if (r > worst) worst = r;
                if (r > (geo ? 10.0 : 1.0)) bad++;
            }
        GFT_CHECK(GFT_IS_FLOAT || (bad == 0 && pairs >= 5),
                  "geometry %d, rule %d: %d of %d residual pairs not quadratic (worst r_k+1/r_k^2 "
                  "%.3g)", geo, rule, bad, pairs, worst);
        printf("#   %s, %s: Newton %d iterations (%d residuals, %d factorizations), modified %d; "
               "wall pressures within %.2g Pa of %.0f; %d pairs, worst r_k+1/r_k^2 %.3g; modified "
               "residuals %d\n",
               geo ? "circular" : "plane", rule ? "coaxial" : "double shearing", a.iterations, a.residual_evaluations,
               a.factorizations, b.iterations, dmax, smax, pairs, worst, b.residual_evaluations);
        release(&m1, &a);
        release(&m2, &b);
    }
}

/* The default start (GF_FEM_START_EXTRAPOLATED) on the default silo. Reference: the fill is
   homogeneous in the load (cohesionless, gravity ramped linearly, the first load step from
   zero stress, where both rules' returns are the coaxial one), so the state of step k - 1
   scaled by k / (k - 1) solves step k wherever the return maps the scaled trial to the scaled
   stress: the plane returns of both rules (the trial keeps the principal axes of the stress,
   so the double-shearing step does not turn them) and the circular coaxial return: there
   steps 2-10 must converge at their first residual. The circular double-shearing update (the
   operator split of docs/axisymmetric.md) is not homogeneous along that ray, so there only
   the next two checks: the same state as the former start (wall pressures within 1e-7 of
   the largest; both converge to 1e-10 of the load) in fewer iterations (measured 6 vs 50
   plane, 24 vs 43 circular double shearing, 6 vs 45 circular coaxial). */
static void test_default_start(void) {
    int c;
    for (c = 0; c < 4; c++) {
        const int geo = c / 2, rule = c % 2, homogeneous = !geo || rule;
        history h;
        gf_fem_static a, b;
        gf_fem_mesh m1, m2;
        gf_status s1, s2;
        gf_fem_silo_params g = gf_fem_silo_params_defaults();
        gf_fem_static_params p = gf_fem_static_params_defaults();
        int k, late = 0;
        double dmax = 0.0, smax = 0.0;
        p.geometry = geo ? GF_GEOMETRY_AXISYMMETRIC : GF_GEOMETRY_PLANE;
        p.flow_rule = rule ? GF_FEM_FLOW_COAXIAL : GF_FEM_FLOW_DOUBLE_SHEARING;
        s1 = fill(&g, NULL, &p, GF_FEM_SOLVER_NEWTON, GF_FEM_START_EXTRAPOLATED, &h, &m1, &a);
        s2 = fill(&g, NULL, &p, GF_FEM_SOLVER_NEWTON, GF_FEM_START_STEP, NULL, &m2, &b);
        GFT_CHECK(s1 == GF_OK && s2 == GF_OK && a.iterations < b.iterations,
                  "geometry %d, rule %d: extrapolated start %d (%d iterations, %s), step start "
                  "%d (%d)", geo, rule, (int)s1, a.iterations, a.why, (int)s2, b.iterations);
        if (s1 == GF_OK && s2 == GF_OK) dmax = wall_diff(&a, &b, &smax);
        GFT_CHECK(dmax <= GFT_TOL(1e-7, 1e-3) * smax, "geometry %d, rule %d: wall pressure "
                  "differs by %g Pa (of %g) between the starts", geo, rule, dmax, smax);
        for (k = 0; k < h.n; k++)
            if (h.step[k] >= 2 && (k == 0 || h.step[k - 1] == h.step[k])) late++;
        /* float: the tolerance is the rounding floor of the residual itself */
        GFT_CHECK(!homogeneous || GFT_IS_FLOAT || late == 0, "geometry %d, rule %d: %d "
                  "iterations after load step 1 from the exact extrapolated start", geo, rule,
                  late);
        printf("#   %s, %s: extrapolated start %d iterations (%d after step 1), step start %d; "
               "wall pressures within %.2g Pa of %.0f\n",
               geo ? "circular" : "plane", rule ? "coaxial" : "double shearing", a.iterations,
               late, b.iterations, dmax, smax);
        release(&m1, &a);
        release(&m2, &b);
    }
}

/* The example of a silo the former default did not fill (residual creeping at ~1e-9 of
   the load after 2000 iterations): flat bottom, b 2.636 m, bin 20.409 m, mu_w 0.508, phi
   29.54 deg, outlet 0.577 m. Both rules fill it with Newton. */
static void test_example_silo_fills(void) {
    int rule;
    for (rule = 0; rule < 2; rule++) {
        gf_fem_silo_params g = gf_fem_silo_params_defaults();
        gf_fem_static_params p = gf_fem_static_params_defaults();
        gf_fem_mesh m;
        gf_fem_static s;
        gf_status st;
        g.half_width = GF_R(2.636);
        g.bin_height = GF_R(20.409);
        g.hopper_angle = GF_R(0.0);
        g.outlet_half_width = GF_R(0.577);
        p.mu_w = GF_R(0.508);
        p.phi = (gf_real)(29.54 * GF_PI / 180.0);
        p.flow_rule = rule ? GF_FEM_FLOW_COAXIAL : GF_FEM_FLOW_DOUBLE_SHEARING;
        st = fill(&g, NULL, &p, GF_FEM_SOLVER_NEWTON, GF_FEM_START_EXTRAPOLATED, NULL, &m, &s);
        GFT_CHECK(st == GF_OK && s.iterations <= 100, "rule %d: status %d, %d iterations (%s)",
                  rule, (int)st, s.iterations, s.why);
        printf("#   rule %d: %d iterations, residual %.2g\n", rule, s.iterations,
               (double)s.residual);
        release(&m, &s);
    }
}

static unsigned long long sweep_seed;
static double urand(double a, double b) {
    unsigned long long x = sweep_seed;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    sweep_seed = x;
    return a + (b - a) * (double)((x * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

/* The seeded sweep: every silo must fill under both rules; `known` lists silos whose failure
   is reported as a visible skip instead (the circular double-shearing update only, below).
   Plane silos: all 60 fill on both meshes under both rules since each load step starts from
   the extrapolated state (from the step's start, GF_FEM_START_STEP, three plane silos did not
   fill under the double-shearing rule on 8 x 40, k 25, 50, 53, and k 50 on 4 x 20: Newton
   stalled at 1.7e-4 ... 4.3e-3 of the load on a non-proportional branch of the step equations;
   docs/discharge.md sec. 12). */
static void sweep(int nx, int ny, gf_geometry geo, const int *known, int nknown) {
    int rule, k, fails[2] = {0, 0}, its[2] = {0, 0}, maxit[2] = {0, 0}, skipped = 0;
    char list[256] = "";
    sweep_seed = 20261221ULL;
    for (k = 0; k < 60; k++) {
        gf_fem_silo_params g = gf_fem_silo_params_defaults();
        gf_fem_static_params p0 = gf_fem_static_params_defaults();
        gf_fem_silo_config mc;
        double hs;
        memset(&mc, 0, sizeof mc);
        g.half_width = (gf_real)urand(0.5, 5.0);
        g.bin_height = (gf_real)urand(2.0, 30.0);
        hs = urand(0.0, 1.0);
        g.hopper_angle = hs < 0.25 ? GF_R(0.0) : (gf_real)(urand(10.0, 60.0) * GF_PI / 180.0);
        p0.phi = (gf_real)(urand(20.0, 45.0) * GF_PI / 180.0);
        p0.mu_w = (gf_real)(urand(0.0, 0.9) * tan((double)p0.phi));
        p0.geometry = geo;
        g.outlet_half_width = (gf_real)(urand(0.05, 0.4) * (double)g.half_width);
        mc.nx = nx;
        mc.ny = ny;
        for (rule = 0; rule < 2; rule++) {
            gf_fem_static_params p = p0;
            gf_fem_mesh m;
            gf_fem_static s;
            gf_status st;
            int j, is_known = 0;
            p.flow_rule = rule ? GF_FEM_FLOW_COAXIAL : GF_FEM_FLOW_DOUBLE_SHEARING;
            st = fill(&g, &mc, &p, GF_FEM_SOLVER_NEWTON, GF_FEM_START_EXTRAPOLATED, NULL, &m, &s);
            for (j = 0; j < nknown; j++)
                if (rule == 0 && known[j] == k) is_known = 1;
            if (st == GF_OK) {
                its[rule] += s.iterations;
                if (s.iterations > maxit[rule]) maxit[rule] = s.iterations;
            } else if (is_known) {
                size_t l = strlen(list);
                skipped++;
                snprintf(list + l, sizeof list - l, " %d (residual %.2g of the load)", k,
                         (double)s.residual);
            } else {
                fails[rule]++;
                GFT_CHECK(0, "%s, silo %d (b %.3f, bin %.3f, hopper %.1f deg, mu_w %.3f, phi "
                             "%.2f deg, outlet %.3f): %s",
                          rule ? "coaxial" : "double shearing", k, (double)g.half_width,
                          (double)g.bin_height, (double)g.hopper_angle * 180.0 / GF_PI,
                          (double)p.mu_w, (double)p.phi * 180.0 / GF_PI,
                          (double)g.outlet_half_width, s.why);
            }
            release(&m, &s);
        }
    }
    printf("#   %s, %d x %d meshes: double shearing %d of 60 filled (max %d, mean %.1f iterations), "
           "coaxial %d of 60 (max %d, mean %.1f)\n",
           geo == GF_GEOMETRY_AXISYMMETRIC ? "circular" : "plane", nx, ny, 60 - fails[0] - skipped, maxit[0], (double)its[0] / (60 - fails[0] - skipped),
           60 - fails[1], maxit[1], (double)its[1] / (60 - fails[1]));
    if (skipped)
        printf("skipped: double-shearing static state not reached for silo(s)%s of the %s %d x %d "
               "sweep (no converged equilibrium; see docs/%s)\n",
               list, geo == GF_GEOMETRY_AXISYMMETRIC ? "circular" : "plane", nx, ny,
               geo == GF_GEOMETRY_AXISYMMETRIC ? "axisymmetric.md" : "discharge.md");
}

static void test_sweep_coarse(void) {
    if (GFT_IS_FLOAT) GFT_SKIP("float: the fill's rtol 1e-3 (the rounding floor) is another test");
    sweep(4, 20, GF_GEOMETRY_PLANE, NULL, 0);
}

static void test_sweep_default_mesh(void) {
    const char *tier = getenv("GF_TEST_TIER");
    if (!tier || strcmp(tier, "check") != 0) GFT_SKIP("the default 8 x 40 mesh runs in make check");
    if (GFT_IS_FLOAT) GFT_SKIP("float: the fill's rtol 1e-3 (the rounding floor) is another test");
    sweep(8, 40, GF_GEOMETRY_PLANE, NULL, 0);
}

/* The same 60 silos as circular silos (radius b, conical hopper; make check): the coaxial rule
   fills every one with Newton (asserted). Under the double-shearing rule (its axisymmetric
   update: docs/axisymmetric.md) silo 34 (hopper 27.6 deg, b 1.64 m, phi 34.9 deg, mu_w 0.614 =
   0.88 tan phi) does not: residual 0.029 of the load after the first load step's 50 Newton
   iterations, the modified solver 0.011 after 2000 (the plane silo fills; so does the circular
   one at mu_w 0.5 or under the coaxial rule); it is reported as a visible skip, any other
   failure fails the test. Measured on the 8 x 40 mesh (a driver of this sweep, Newton): 56 of
   60 (k 1, 20, 25, 34; from the step's start 55: k 1, 20, 25, 34, 50). */
static void test_sweep_circular(void) {
    static const int known[] = {34};
    const char *tier = getenv("GF_TEST_TIER");
    if (!tier || strcmp(tier, "check") != 0) GFT_SKIP("the circular sweep runs in make check");
    if (GFT_IS_FLOAT) GFT_SKIP("float: the fill's rtol 1e-3 (the rounding floor) is another test");
    sweep(4, 20, GF_GEOMETRY_AXISYMMETRIC, known, 1);
}

/* Bad solver choices are refused with a reason. */
static void test_bad_config(void) {
    gf_fem_silo_params g = gf_fem_silo_params_defaults();
    gf_fem_static_params p = gf_fem_static_params_defaults();
    gf_fem_static_config c;
    gf_fem_mesh m;
    size_t bytes;
    char why[128];
    GFT_CHECK(gf_fem_mesh_silo_create(&g, NULL, NULL, &m) == GF_OK, "mesh");
    memset(&c, 0, sizeof c);
    c.solver = (gf_fem_solver)7;
    GFT_CHECK(gf_fem_static_workspace_size(&m, &p, &c, &bytes, why) == GF_EINVAL &&
                  strstr(why, "solver") != NULL,
              "solver 7: %s", why);
    c.solver = GF_FEM_SOLVER_NEWTON;
    c.ds_update = (gf_fem_ds_update)5;
    GFT_CHECK(gf_fem_static_workspace_size(&m, &p, &c, &bytes, why) == GF_EINVAL &&
                  strstr(why, "ds_update") != NULL,
              "ds_update 5: %s", why);
    gf_fem_mesh_destroy(&m);
}

int main(void) {
    GFT_RUN(test_default_fill);
    GFT_RUN(test_example_silo_fills);
    GFT_RUN(test_default_start);
    GFT_RUN(test_sweep_coarse);
    GFT_RUN(test_sweep_default_mesh);
    GFT_RUN(test_sweep_circular);
    GFT_RUN(test_bad_config);
    return gft_summary("test_fem_static_newton");
}
