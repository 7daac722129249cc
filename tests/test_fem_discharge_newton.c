/* The discharge with full Newton (gf_fem_discharge_config.solver = GF_FEM_SOLVER_NEWTON, the
   default): each iteration matrix the exact Jacobian of the step at the iterate (the returns'
   consistent tangents, the spin and convective stress terms, the convective mass of the
   iterate), a line search on ||Psi||_2.
   References: the modified solver (GF_FEM_SOLVER_MODIFIED, A = M/dt + Mc^n + C + dt K_D kept
   for the step, Anderson) solves the same discrete step equations, so the two must agree to the
   solvers' tolerance (rtol 1e-6 of the load, vtol 1e-6 of |a|: relative differences of the
   probes ~1e-6); quadratic convergence where the Jacobian is exact (the coaxial rule: r_k+1 <=
   r_k^2 in units of the load; a linear method with rate c gives c / r_k > 1e2 once r_k < 1e-2 c);
   the target of at most 5 Newton iterations per step at dt 1e-3 in developed flow.
   Scene: tests/discharge_fixtures.h's (b 1 m, 6 m bin, 30 deg hopper, outlet 0.25 m, nx 4,
   ny = nh = 12, Table 5.2), settle 0, ramp 0.2 s, to t = 0.3 s; "developed" = t in (0.25, 0.3].
   Cost: 3.7 CPU s at -O2 (the circular and frozen runs add 2.7: 1.4 -> 4.1 s, one run
   each). */
#ifndef GFT_SHARED_IMPL /* tests/run_job.sh links the implementation built once */
#define GRANFLOW_IMPLEMENTATION
#endif
#include "granflow_fem.h"
#include "gf_test.h"
#include "discharge_fixtures.h"
#include <string.h>

typedef struct record {
    int n, step[8192], it[8192];
    double res[8192];
} record;

static void monitor(void *user, int step, int pass, int it, gf_real res) {
    record *r = (record *)user;
    (void)pass;
    if (r->n < 8192) {
        r->step[r->n] = step;
        r->it[r->n] = it;
        r->res[r->n++] = (double)res;
    }
}

typedef struct run {
    gf_status st;
    int steps, iterations, developed_steps, developed_iterations, max_per_step, cutbacks;
    double probe0, probe1, flow;
    int mid_cutbacks; /* at step MID */
    double mid_probe0, mid_probe1, mid_flow;
} run;

#define MID 150 /* the double-shearing comparison: t = 0.15 s, before any cut-back (measured) */

static run discharge_g(int rule, gf_fem_solver solver, gf_fem_ds_update upd, record *rec,
                       int nsteps, gf_geometry geometry) {
    gf_fem_silo_params g = gf_fem_silo_params_defaults();
    gf_fem_silo_config mc;
    gf_fem_static_params p = gf_fem_static_params_defaults();
    gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
    gf_fem_discharge_config dc;
    gf_fem_mesh m;
    gf_fem_static s;
    gf_fem_discharge d;
    run r;
    int k, it0 = 0;
    memset(&r, 0, sizeof r);
    g.half_width = 1;
    g.bin_height = 6;
    g.outlet_half_width = GF_R(0.25);
    memset(&mc, 0, sizeof mc);
    mc.nx = 4;
    mc.ny = mc.nh = 12;
    p.flow_rule = rule ? GF_FEM_FLOW_COAXIAL : GF_FEM_FLOW_DOUBLE_SHEARING;
    p.geometry = geometry;
    dp.settle_time = 0;
    dp.ramp_time = GF_R(0.2);
    memset(&dc, 0, sizeof dc);
    dc.solver = solver;
    dc.ds_update = upd;
    if (rec) {
        rec->n = 0;
        dc.monitor = monitor;
        dc.monitor_user = rec;
    }
    r.st = gf_fem_mesh_silo_create(&g, &mc, NULL, &m);
    if (r.st == GF_OK) r.st = gf_fem_static_create(&m, &p, NULL, NULL, &s);
    if (r.st == GF_OK) r.st = gf_fem_static_solve(&s);
    if (r.st == GF_OK) r.st = gf_fem_discharge_create(&s, &dp, &dc, NULL, &d);
    for (k = 0; r.st == GF_OK && k < nsteps; k++) {
        int before = d.iterations;
        r.st = gf_fem_discharge_step(&d, GF_R(1e-3));
        if (k == MID - 1) {
            r.mid_cutbacks = d.cutbacks;
            r.mid_probe0 = (double)d.probe_sigma_n[0];
            r.mid_probe1 = (double)d.probe_sigma_n[1];
            r.mid_flow = (double)d.outlet_flow;
        }
        if (k == 250) it0 = before;
        if (k >= 250 && d.iterations - before > r.max_per_step)
            r.max_per_step = d.iterations - before;
    }
    if (r.st == GF_OK) {
        r.steps = d.steps;
        r.iterations = d.iterations;
        r.developed_steps = 50;
        r.developed_iterations = d.iterations - it0;
        r.cutbacks = d.cutbacks;
        r.probe0 = (double)d.probe_sigma_n[0];
        r.probe1 = (double)d.probe_sigma_n[1];
        r.flow = (double)d.outlet_flow;
    }
    gf_fem_discharge_destroy(&d);
    gf_fem_static_destroy(&s);
    gf_fem_mesh_destroy(&m);
    return r;
}

static run discharge(int rule, gf_fem_solver solver, gf_fem_ds_update upd, record *rec,
                     int nsteps) {
    return discharge_g(rule, solver, upd, rec, nsteps, GF_GEOMETRY_PLANE);
}

/* Quadratic pairs of the developed flow: r_k+1 <= cq r_k^2 where r_k < 1e-2 and r_k+1 is above
   the rounding floor (1e-11 of the load). Returns the number of pairs; *bad those that fail. */
static int quadratic_pairs(const record *rec, int first_step, double cq, int *bad,
                           double *worst) {
    int k, pairs = 0;
    *bad = 0;
    *worst = 0.0;
    for (k = 1; k < rec->n; k++)
        if (rec->step[k] >= first_step && rec->step[k] == rec->step[k - 1] &&
            rec->it[k] == rec->it[k - 1] + 1 && rec->res[k - 1] < 1e-2 && rec->res[k] > 1e-11) {
            double q = rec->res[k] / (rec->res[k - 1] * rec->res[k - 1]);
            pairs++;
            if (q > *worst) *worst = q;
            if (q > cq) (*bad)++;
        }
    return pairs;
}

/* The two probes and the outflow of runs a and b within tol (relative) at t = 0.15 s (mid) or at
   the end; what names the case in a failure. */
static void agree(const run *a, const run *b, int mid, double tol, const char *what) {
    GFT_REL(mid ? a->mid_probe0 : a->probe0, mid ? b->mid_probe0 : b->probe0, tol, what);
    GFT_REL(mid ? a->mid_probe1 : a->probe1, mid ? b->mid_probe1 : b->probe1, tol, what);
    GFT_REL(mid ? a->mid_flow : a->flow, mid ? b->mid_flow : b->flow, tol, what);
}

/* The coaxial rule: Newton and the modified solver give the same flow; Newton converges
   quadratically in at most 3 iterations per developed step (measured 2.0) where the modified solver
   needs 9.1;
   at most 5 per step (the target). */
static void coaxial_case(gf_geometry geometry, double cq, const char *name) {
    static record rec;
    run a = discharge_g(1, GF_FEM_SOLVER_NEWTON, GF_FEM_DS_DEFAULT, &rec, 300, geometry);
    run b = discharge_g(1, GF_FEM_SOLVER_MODIFIED, GF_FEM_DS_DEFAULT, NULL, 300, geometry);
    int bad, pairs;
    double worst;
    GFT_CHECK(a.st == GF_OK && b.st == GF_OK, "%s: status %d / %d", name, (int)a.st, (int)b.st);
    if (a.st != GF_OK || b.st != GF_OK) return;
    /* the same step equations, converged to rtol 1e-6 / vtol 1e-6 by either solver: 1e-5 */
    agree(&a, &b, 0, 1e-5, name);
    GFT_CHECK(a.max_per_step <= 5 && a.developed_iterations <= 3 * a.developed_steps,
              "%s Newton: %d iterations in the 50 developed steps (max %d per step)", name,
              a.developed_iterations, a.max_per_step);
    pairs = quadratic_pairs(&rec, 0, cq, &bad, &worst); /* the whole run: 2 per step leave few */
    /* quadratic in at least 90 % of the pairs (measured 185 of 196 plane, 225 of 240 circular
       at cq 10): an iteration in which points change branch (elastic <-> plastic, the apex)
       is only superlinear */
    GFT_CHECK(pairs >= 50 && bad * 10 <= pairs, "%s: %d of %d pairs not quadratic (worst "
                                                "r_k+1/r_k^2 %.3g)", name, bad, pairs, worst);
    printf("#   %s: Newton %d iterations in %d steps (developed: %.2f per step, max %d), "
           "modified %d (%.2f per step); probes %.1f / %.1f Pa vs %.1f / %.1f; %d quadratic "
           "pairs (%d not), worst r_k+1/r_k^2 %.3g\n",
           name, a.iterations, a.steps, (double)a.developed_iterations / a.developed_steps,
           a.max_per_step, b.iterations, (double)b.iterations / b.steps, a.probe0, a.probe1,
           b.probe0, b.probe1, pairs, bad, worst);
}

static void test_coaxial_newton(void) {
    coaxial_case(GF_GEOMETRY_PLANE, 1.0, "coaxial");
}

/* The double-shearing rule with the discharge's default update (ds_update DEFAULT = FROZEN:
   s^n + h (H d - sw - cv) with the step-start H or D, then the drift return where the point
   leaves the cone) and the default solver, Newton, against FROZEN by the modified solver: the
   Jacobian the drift's derivative (gf_mc_return_derivative, tests/
   test_return_tangent.c) times h (H Bbar - dsw/dw W - N grad s^n): at most 5 iterations in
   every developed step and 3 on average (the target; measured 2.58 mean, 4 the most,
   where the modified solver needs 20.4), the probes and outflow equal to the modified solver's
   to 1e-5 (both converge to rtol / vtol 1e-6), and quadratic (r_k+1 <= r_k^2) in at least 80 %
   of the pairs (measured 182 of 209: an iteration in which a point's drift decision flips, its
   f crossing the yield tolerance, is not). */
static void test_frozen_newton(void) {
    static record rec;
    run a = discharge(0, GF_FEM_SOLVER_NEWTON, GF_FEM_DS_DEFAULT, &rec, 300);
    run b = discharge(0, GF_FEM_SOLVER_MODIFIED, GF_FEM_DS_FROZEN, NULL, 300);
    int bad, pairs;
    double worst;
    GFT_CHECK(a.st == GF_OK && b.st == GF_OK, "status %d / %d", (int)a.st, (int)b.st);
    if (a.st != GF_OK || b.st != GF_OK) return;
    agree(&a, &b, 0, 1e-5, "frozen: probes, outflow");
    GFT_CHECK(a.max_per_step <= 5 && a.developed_iterations <= 3 * a.developed_steps,
              "frozen Newton: %d iterations in the 50 developed steps (max %d per step)",
              a.developed_iterations, a.max_per_step);
    pairs = quadratic_pairs(&rec, 0, 1.0, &bad, &worst);
    GFT_CHECK(pairs >= 50 && bad * 5 <= pairs, "frozen: %d of %d pairs not quadratic (worst "
                                               "r_k+1/r_k^2 %.3g)", bad, pairs, worst);
    printf("#   double shearing, frozen: Newton %d iterations in %d steps (developed: %.2f per "
           "step, max %d, %d cut-backs), modified %d (developed %.2f per step, max %d); probes "
           "%.3f / %.3f Pa vs %.3f / %.3f, flow %.9f vs %.9f; %d quadratic pairs (%d not)\n",
           a.iterations, a.steps, (double)a.developed_iterations / a.developed_steps,
           a.max_per_step, a.cutbacks, b.iterations,
           (double)b.developed_iterations / b.developed_steps, b.max_per_step, a.probe0, a.probe1,
           b.probe0, b.probe1, a.flow, b.flow, pairs, bad);
}

/* The double-shearing rule with the implicit update (ds_update IMPLICIT): at most 5 Newton iterations per developed
   step (measured 4.18 mean, 11 the most in a step); superlinear, not cleanly quadratic (many
   points move between the PLASTIC and NEUTRAL branches within a step), so no pair test.
   The modified solver on the same step equations agrees to 1e-4 relative at t = 0.15 s (the
   outlet opening, before either cuts back; measured to 1e-11); later the modified solver cuts
   back once (before t = 0.2 s, Newton not), so the two take different steps (at 0.2 s the
   probes still agree to 6.3e-5, the flow to 3.8e-5). */
static void test_double_shearing_newton(void) {
    run a = discharge(0, GF_FEM_SOLVER_NEWTON, GF_FEM_DS_IMPLICIT, NULL, 300);
    run b = discharge(0, GF_FEM_SOLVER_MODIFIED, GF_FEM_DS_IMPLICIT, NULL, MID);
    GFT_CHECK(a.st == GF_OK && b.st == GF_OK, "status %d / %d", (int)a.st, (int)b.st);
    if (a.st != GF_OK || b.st != GF_OK) return;
    GFT_CHECK(a.developed_iterations <= 5 * a.developed_steps, "Newton: %.2f iterations per step",
              (double)a.developed_iterations / a.developed_steps);
    GFT_CHECK(a.mid_cutbacks == 0 && b.mid_cutbacks == 0,
              "cut-backs before t = 0.15 s: %d / %d", a.mid_cutbacks, b.mid_cutbacks);
    agree(&a, &b, 1, 1e-4, "transition probe, outlet probe, outflow at 0.15 s");
    printf("#   double shearing: Newton %d iterations in %d steps (developed: %.2f per step, max "
           "%d, %d cut-backs); at t = 0.15 s Newton / modified: probes %.3f / %.3f vs %.3f / "
           "%.3f Pa, flow %.8f vs %.8f\n",
           a.iterations, a.steps, (double)a.developed_iterations / a.developed_steps,
           a.max_per_step, a.cutbacks, a.mid_probe0, a.mid_probe1, b.mid_probe0, b.mid_probe1,
           a.mid_flow, b.mid_flow);
}

/* The circular silo (the same scene as the meridian half-plane; the axisymmetric discharge
   returns every point implicitly, gf_mc_return_axi / gf_ds_return_axi, whichever ds_update, so
   ds_update IMPLICIT asks for Newton under the double-shearing rule): the r-weighted Jacobian
   with the hoop row. Coaxial: Newton and the modified solver give the same flow (1e-5 as in
   the plane), at most 5 iterations per developed step and 3 on average, quadratic
   (r_k+1 <= 10 r_k^2: the constant is larger in these units, typically 1-3 as in the circular
   static fill, where a linear rate c gives c / r_k > 10 wherever r_k < c / 10) in at least
   90 % of the pairs (measured 225 of 240). Double shearing: at most 5 per developed step on
   average (measured 3.62), and the probes and outflow at t = 0.15 s within 1e-4 of the
   modified solver's although Newton cuts back 4 times before then (steps where it does not
   converge in 50 iterations; the modified solver none). */
static void test_circular_newton(void) {
    run c = discharge_g(0, GF_FEM_SOLVER_NEWTON, GF_FEM_DS_IMPLICIT, NULL, 300,
                        GF_GEOMETRY_AXISYMMETRIC);
    run e = discharge_g(0, GF_FEM_SOLVER_MODIFIED, GF_FEM_DS_DEFAULT, NULL, MID,
                        GF_GEOMETRY_AXISYMMETRIC);
    coaxial_case(GF_GEOMETRY_AXISYMMETRIC, 10.0, "circular coaxial");
    GFT_CHECK(c.st == GF_OK && e.st == GF_OK, "circular double shearing: status %d / %d",
              (int)c.st, (int)e.st);
    if (c.st != GF_OK || e.st != GF_OK) return;
    GFT_CHECK(c.developed_iterations <= 5 * c.developed_steps,
              "circular double shearing Newton: %.2f iterations per step",
              (double)c.developed_iterations / c.developed_steps);
    agree(&c, &e, 1, 1e-4, "circular double shearing: probes, outflow at 0.15 s");
    printf("#   circular double shearing: Newton %d iterations in %d steps (developed: %.2f per "
           "step, max %d, %d cut-backs, %d before 0.15 s); at t = 0.15 s Newton / modified: "
           "probes %.3f / %.3f vs %.3f / %.3f Pa, flow %.8f vs %.8f (modified %d iterations in "
           "%d steps)\n",
           c.iterations, c.steps, (double)c.developed_iterations / c.developed_steps,
           c.max_per_step, c.cutbacks, c.mid_cutbacks, c.mid_probe0, c.mid_probe1, e.mid_probe0,
           e.mid_probe1, c.mid_flow, e.mid_flow, e.iterations, e.steps);
}

/* Which solver a double-shearing discharge runs (the config as resolved, d.cfg): a NULL config
   in the plane is FROZEN by Newton; --solver modified is kept; the circular silo keeps the
   modified solver under FROZEN (its Newton cuts back: docs/axisymmetric.md sec. 8) and runs
   Newton with IMPLICIT asked for. */
static void test_default_solver(void) {
    static const struct {
        gf_geometry geometry;
        int null_cfg;
        gf_fem_solver solver, want;
        gf_fem_ds_update upd;
    } cases[] = {
        {GF_GEOMETRY_PLANE, 1, GF_FEM_SOLVER_NEWTON, GF_FEM_SOLVER_NEWTON, GF_FEM_DS_DEFAULT},
        {GF_GEOMETRY_PLANE, 0, GF_FEM_SOLVER_MODIFIED, GF_FEM_SOLVER_MODIFIED, GF_FEM_DS_DEFAULT},
        {GF_GEOMETRY_PLANE, 0, GF_FEM_SOLVER_NEWTON, GF_FEM_SOLVER_NEWTON, GF_FEM_DS_IMPLICIT},
        {GF_GEOMETRY_AXISYMMETRIC, 1, GF_FEM_SOLVER_NEWTON, GF_FEM_SOLVER_MODIFIED,
         GF_FEM_DS_DEFAULT},
        {GF_GEOMETRY_AXISYMMETRIC, 0, GF_FEM_SOLVER_NEWTON, GF_FEM_SOLVER_NEWTON,
         GF_FEM_DS_IMPLICIT}};
    int k;
    for (k = 0; k < (int)(sizeof cases / sizeof cases[0]); k++) {
        silo_case g = geo(2);
        gf_fem_static_params p = gf_fem_static_params_defaults();
        gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
        gf_fem_discharge_config dc;
        scene sc;
        p.geometry = cases[k].geometry;
        memset(&dc, 0, sizeof dc);
        dc.solver = cases[k].solver;
        dc.ds_update = cases[k].upd;
        if (scene_make(&sc, &g, &p, &dp, cases[k].null_cfg ? NULL : &dc))
            GFT_CHECK(sc.d.cfg.solver == cases[k].want &&
                          sc.d.cfg.ds_update == (cases[k].upd == GF_FEM_DS_DEFAULT
                                                     ? GF_FEM_DS_FROZEN
                                                     : cases[k].upd),
                      "case %d: solver %d (want %d), ds_update %d", k, (int)sc.d.cfg.solver,
                      (int)cases[k].want, (int)sc.d.cfg.ds_update);
        scene_free(&sc);
    }
}

static void test_bad_config(void) {
    gf_fem_silo_params g = gf_fem_silo_params_defaults();
    gf_fem_silo_config mc;
    gf_fem_static_params p = gf_fem_static_params_defaults();
    gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
    gf_fem_discharge_config dc;
    gf_fem_mesh m;
    gf_fem_static s;
    size_t bytes;
    char why[128];
    memset(&mc, 0, sizeof mc);
    mc.nx = 2;
    mc.ny = mc.nh = 4;
    p.elastic = 1;
    GFT_CHECK(gf_fem_mesh_silo_create(&g, &mc, NULL, &m) == GF_OK &&
                  gf_fem_static_create(&m, &p, NULL, NULL, &s) == GF_OK &&
                  gf_fem_static_solve(&s) == GF_OK,
              "static");
    memset(&dc, 0, sizeof dc);
    dc.solver = (gf_fem_solver)3;
    GFT_CHECK(gf_fem_discharge_workspace_size(&s, &dp, &dc, &bytes, why) == GF_EINVAL &&
                  strstr(why, "solver") != NULL,
              "solver 3: %s", why);
    dc.solver = GF_FEM_SOLVER_NEWTON;
    dc.ds_update = (gf_fem_ds_update)9;
    GFT_CHECK(gf_fem_discharge_workspace_size(&s, &dp, &dc, &bytes, why) == GF_EINVAL &&
                  strstr(why, "ds_update") != NULL,
              "ds_update 9: %s", why);
    gf_fem_static_destroy(&s);
    gf_fem_mesh_destroy(&m);
}

int main(void) {
    GFT_RUN(test_coaxial_newton);
    GFT_RUN(test_double_shearing_newton);
    GFT_RUN(test_frozen_newton);
    GFT_RUN(test_circular_newton);
    GFT_RUN(test_default_solver);
    GFT_RUN(test_bad_config);
    return gft_summary("test_fem_discharge_newton");
}
