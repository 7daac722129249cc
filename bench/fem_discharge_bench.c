/* fem_discharge_bench.c - silo discharge: cost per step, time-step error, skips.

   build/fem_discharge_bench --out-dir DIR [--quick]

   Scene: docs/design.md sec. 6 prototype silo scaled to the bench (b = 1 m, 6 m bin, 30 deg hopper,
   outlet half-width 0.25 m, Table 5.2, mu_w = 0.25), nx elements across, 3 nx bin rows and
   3 nx hopper rows.
   1. cost: 0.1 s of flow after an immediate opening (ramp 0.1 s) on nx = 4, 6, 8 (dense only
      up to 6) with each storage: processor seconds per step split into assembly,
      factorisation, linear solves and residuals (the solver's clock hook), the fraction of the
      time in the linear solver (factor + solves), Newton iterations and factorisations per step.
   2. dt: error of the probe pressures (transition, outlet) at t = 0.1 s vs dt and time, on the
      elastic-viscous transient of the test (E = 1 MPa, mu = 2e4 Pa s; reference: Richardson
      extrapolation 2 p(dt_min) - p(2 dt_min), first order) and on the plastic flow at
      t = 0.3 s (reference: the smallest dt; no order claimed: stick/slip and loading switches),
      and on the same plastic flow with the coaxial flow rule (GF_FEM_FLOW_COAXIAL, implicit
      return; reference: the smallest dt as for the plastic rows, not Richardson: in this scene
      (ramp 0.1 s, t = 0.3 s) the dt range is pre-asymptotic, the md note gives the measured
      ratios of successive probe differences; 2 would be first order); the coaxial rows run
      full Newton (the default solver), and again with the modified solver (elastic A +
      Anderson) against the same reference: the two solve the same step equations, so their
      errors agree and the processor seconds compare the solvers at each error level; the
      double-shearing rows likewise: full Newton (the default solver of its FROZEN update)
      and the modified solver (case plastic_modified) against the Newton rows' reference.
   3. skips: what each skip saves (same scene, same steps, default vs the skip turned off):
      closed outlet at rest, plastic tangents only at plastic points, no friction iteration on
      a frictionless wall, no history/VTK without --out (the CLI driver), Anderson on/off (the
      modified solver's).
   Writes DIR/fem_discharge_bench.csv, .md, .svg (log error vs log dt and vs log seconds) and
   fem_discharge_bench_cost.svg (ms per step and its linear-solver part vs DOF). */
#define _POSIX_C_SOURCE 199309L /* clock_gettime for gfio_cpu_seconds */
#define GRANFLOW_IMPLEMENTATION
#include "granflow_fem.h"
#include "examples/gf_io.h"
#include "examples/silo_discharge.h"
#include <math.h>
#include "../tests/fem_cases.h"

static double bench_clock(void *user) {
    (void)user;
    return gfio_cpu_seconds();
}

typedef struct scene {
    gf_fem_mesh m;
    gf_fem_static s;
    gf_fem_discharge d;
} scene;

static silo_case geo(int nx) {
    silo_case g = silo_case_defaults();
    g.par.half_width = 1;
    g.par.bin_height = 6;
    g.cfg.nx = nx;
    g.cfg.ny = 3 * nx;
    g.cfg.nh = 3 * nx;
    return g;
}

static int make(scene *sc, int nx, const gf_fem_static_params *p, int storage,
                const gf_fem_discharge_params *dp, const gf_fem_discharge_config *dc) {
    silo_case g = geo(nx);
    gf_fem_static_config c;
    gf_fem_discharge_config d2 = *dc;
    memset(&c, 0, sizeof c);
    c.storage = storage;
    d2.clock = bench_clock;
    memset(sc, 0, sizeof *sc);
    if (gf_fem_mesh_silo_create(&g.par, &g.cfg, NULL, &sc->m) != GF_OK) return -1;
    if (gf_fem_static_create(&sc->m, p, &c, NULL, &sc->s) != GF_OK ||
        gf_fem_static_solve(&sc->s) != GF_OK) {
        fprintf(stderr, "static: %s\n", sc->s.why);
        return -1;
    }
    if (gf_fem_discharge_create(&sc->s, dp, &d2, NULL, &sc->d) != GF_OK) {
        fprintf(stderr, "discharge: %s\n", sc->d.why);
        return -1;
    }
    return 0;
}

static void unmake(scene *sc) {
    gf_fem_discharge_destroy(&sc->d);
    gf_fem_static_destroy(&sc->s);
    gf_fem_mesh_destroy(&sc->m);
}

/* processor seconds of gf_fem_discharge_run(t_end) on a fresh scene; -1 on failure */
static double timed(int nx, const gf_fem_static_params *p, int storage,
                    const gf_fem_discharge_params *dp, const gf_fem_discharge_config *dc,
                    double t_end, scene *keep) {
    scene sc;
    double t0, t;
    if (make(&sc, nx, p, storage, dp, dc)) {
        unmake(&sc);
        return -1;
    }
    t0 = gfio_cpu_seconds();
    if (gf_fem_discharge_run(&sc.d, (gf_real)t_end) != GF_OK) {
        fprintf(stderr, "run: %s\n", sc.d.why);
        unmake(&sc);
        return -1;
    }
    t = gfio_cpu_seconds() - t0;
    if (keep)
        *keep = sc;
    else
        unmake(&sc);
    return t;
}

int main(int argc, char **argv) {
    const char *dir = NULL;
    int quick = 0, i, r, k, nx, st;
    static const int storages[3] = {GF_FEM_DENSE, GF_FEM_BANDED, GF_FEM_SKYLINE};
    static const char *const sname[3] = {"dense", "banded", "skyline"};
    FILE *csv, *md, *svgf;
    gf_fem_static_params p = gf_fem_static_params_defaults();
    gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
    gf_fem_discharge_config dc;
    /* for the plots: dt, error of the two probes and time per dt run (problem k); cost per
       step and its linear-solver part per storage */
    double pdt[5][8], pe0[5][8], pe1[5][8], ptm[5][8], cdof[3][4], cstep[3][4], clin[3][4];
    /* the Newton references of the coaxial and the double-shearing rows, used by the modified
       rows of each */
    double cref[2] = {0.0, 0.0}, dref[2] = {0.0, 0.0};
    double cratio[2][6]; /* coaxial: successive difference ratios of the two probes */
    int nd[5] = {0, 0, 0, 0, 0}, nc[3] = {0, 0, 0}, ncr = 0;
    for (i = 1; i < argc; i++) {
        r = gfio_arg_string(argc, argv, &i, "--out-dir", &dir);
        if (!r) r = gfio_arg_flag(argv, i, "--quick", &quick);
        if (r < 0) return 2;
        if (r == 0) return gfio_arg_other(argv[i], "usage: fem_discharge_bench --out-dir DIR [--quick]\n");
    }
    if (!dir) {
        fprintf(stderr, "error: --out-dir DIR is required\n");
        return 2;
    }
    csv = gfio_open(dir, "fem_discharge_bench.csv");
    md = gfio_open(dir, "fem_discharge_bench.md");
    if (!csv || !md) return 1;
    fprintf(csv, "section,case,storage,nx,dofs,steps,seconds,s_per_step,assembly_s,factor_s,"
                 "solve_s,residual_s,linear_solver_fraction,iterations_per_step,"
                 "factorizations_per_step,dt_s,error_transition_Pa,error_outlet_Pa\n");
    fprintf(md, "# fem_discharge_bench (processor time, `build/fem_discharge_bench --out-dir %s%s`)\n\n",
            dir, quick ? " --quick" : "");

    /* 1. cost per step vs DOF and storage */
    fprintf(md, "## 1. cost per step (0.1 s of flow, dt 1e-3, mu_w 0.25)\n\n"
                "| storage | nx | dofs | ms/step | assembly | factor | solves | residuals | "
                "linear solver share | iterations/step |\n|---|---|---|---|---|---|---|---|---|---|\n");
    memset(&dc, 0, sizeof dc);
    dp.settle_time = 0;
    dp.ramp_time = 0.1;
    for (nx = 4; nx <= (quick ? 4 : 8); nx += 2)
        for (st = 0; st < 3; st++) {
            scene sc;
            double t, steps, lin;
            if (storages[st] == GF_FEM_DENSE && nx > 6) continue;
            t = timed(nx, &p, storages[st], &dp, &dc, 0.1, &sc);
            if (t < 0) continue;
            steps = sc.d.steps;
            lin = (sc.d.time_factor + sc.d.time_solve) / (t > 0 ? t : 1);
            fprintf(csv, "cost,flow,%s,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.4f,%.3f,%.3f,,,\n",
                    sname[st], nx, sc.d.ndof, sc.d.steps, t, t / steps, sc.d.time_assembly,
                    sc.d.time_factor, sc.d.time_solve, sc.d.time_residual, lin,
                    sc.d.iterations / steps, sc.d.factorizations / steps);
            fprintf(md, "| %s | %d | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.0f%% | %.1f |\n",
                    sname[st], nx, sc.d.ndof, 1e3 * t / steps, 1e3 * sc.d.time_assembly / steps,
                    1e3 * sc.d.time_factor / steps, 1e3 * sc.d.time_solve / steps,
                    1e3 * sc.d.time_residual / steps, 100 * lin, sc.d.iterations / steps);
            if (nc[st] < 4) {
                cdof[st][nc[st]] = sc.d.ndof;
                cstep[st][nc[st]] = 1e3 * t / steps;
                clin[st][nc[st]++] = 1e3 * (sc.d.time_factor + sc.d.time_solve) / steps;
            }
            unmake(&sc);
        }

    /* 2. error vs dt vs time */
    fprintf(md, "\n## 2. probe pressure error vs dt\n\n| problem | dt (s) | seconds | error "
                "transition (Pa) | error outlet (Pa) |\n|---|---|---|---|---|\n");
    /* k = 0 elastic-viscous, 1 plastic (double shearing, the thesis), 2 the same plastic scene
       with the coaxial flow rule (full Newton, the default), 3 the same with the modified solver
       (elastic A + Anderson, the former default) against the Newton rows' reference (the two
       solve the same step equations), 4 the double-shearing scene of k = 1 (full Newton, the
       default) with the modified solver against k = 1's reference */
    for (k = 0; k < 5; k++) {
        double dts[7] = {8e-3, 4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4}, pr[7][2], tm[7], ref[2];
        int n = quick ? 5 : 7, j;
        gf_fem_static_params pk = p;
        gf_fem_discharge_params dk = dp;
        double T = k == 0 ? 0.1 : 0.3;
        /* k = 0 converges at first order: Richardson reference 2 p(dt_min) - p(2 dt_min) (error
           of first-order backward Euler ~ C dt); k = 1 does not and k = 2 is not yet in its
           first-order range for dt >= 1.25e-4 here (ratios 0.86 1.69 4.65 -0.85 0.78 measured;
           1.51, 1.97 only for dt 1.25e-4 -> 3.125e-5): the smallest-dt run, no order assumed */
        int rich = k == 0;
        if (k == 2 || k == 3) pk.flow_rule = GF_FEM_FLOW_COAXIAL; /* the filling's rule too */
        if (k == 0) {
            pk.elastic = 1;
            pk.E = 1e6;
            dk.viscosity = 2e4;
            dk.ramp_time = 0.2;
        }
        for (j = 0; j < n; j++) {
            scene sc;
            memset(&dc, 0, sizeof dc);
            dc.dt = (gf_real)dts[j];
            if (k >= 3) dc.solver = GF_FEM_SOLVER_MODIFIED;
            if (k == 0) {
                dc.rtol = 1e-10;
                dc.vtol = 1e-10;
            }
            tm[j] = timed(4, &pk, GF_FEM_BANDED, &dk, &dc, T, &sc);
            if (tm[j] < 0) {
                pr[j][0] = pr[j][1] = (double)NAN;
                continue;
            }
            pr[j][0] = (double)sc.d.probe_sigma_n[0];
            pr[j][1] = (double)sc.d.probe_sigma_n[1];
            unmake(&sc);
        }
        for (j = 0; j < 2; j++)
            ref[j] = rich ? 2 * pr[n - 1][j] - pr[n - 2][j]
                     : k == 3 ? cref[j]
                     : k == 4 ? dref[j]
                              : pr[n - 1][j];
        if (k == 2) cref[0] = ref[0], cref[1] = ref[1];
        if (k == 1) dref[0] = ref[0], dref[1] = ref[1];
        if (k == 2)
            for (j = 0; j + 2 < n && ncr < 6; j++, ncr++) {
                cratio[0][ncr] = (pr[j][0] - pr[j + 1][0]) / (pr[j + 1][0] - pr[j + 2][0]);
                cratio[1][ncr] = (pr[j][1] - pr[j + 1][1]) / (pr[j + 1][1] - pr[j + 2][1]);
            }
        for (j = 0; j < n - (!rich && k < 3); j++) {
            double e0 = fabs(pr[j][0] - ref[0]), e1 = fabs(pr[j][1] - ref[1]);
            fprintf(csv, "dt,%s,banded,4,,,%.6g,,,,,,,,,%.6g,%.6g,%.6g\n",
                    k == 0   ? "elastic_viscous"
                    : k == 1 ? "plastic"
                    : k == 2 ? "coaxial"
                    : k == 3 ? "coaxial_modified"
                             : "plastic_modified",
                    tm[j], dts[j], e0,
                    e1);
            fprintf(md, "| %s%g) | %g | %.3f | %.4g | %.4g |\n",
                    k == 0   ? "elastic-viscous (Richardson ref. from dt "
                    : k == 1 ? "plastic flow, Newton (ref. dt "
                    : k == 2 ? "plastic flow, coaxial rule, Newton (ref. dt "
                    : k == 3 ? "plastic flow, coaxial rule, modified solver (ref. Newton dt "
                             : "plastic flow, modified solver (ref. Newton dt ",
                    dts[n - 1], dts[j], tm[j], e0, e1);
            if (nd[k] < 8) {
                pdt[k][nd[k]] = dts[j];
                pe0[k][nd[k]] = e0;
                pe1[k][nd[k]] = e1;
                ptm[k][nd[k]++] = tm[j];
            }
        }
    }

    /* the order the coaxial rows show: ratios of successive probe differences
       (p(dt) - p(dt/2)) / (p(dt/2) - p(dt/4)) (2 = first order) */
    fprintf(md, "\nCoaxial flow rule, ratios of successive probe differences (p(dt) - p(dt/2)) / "
                "(p(dt/2) - p(dt/4)) from dt = 8e-3 on (2 = first order): transition");
    for (k = 0; k < ncr; k++) fprintf(md, " %.3g", cratio[0][k]);
    fprintf(md, "; outlet");
    for (k = 0; k < ncr; k++) fprintf(md, " %.3g", cratio[1][k]);
    fprintf(md, ".\n");

    /* 3. what each skip saves */
    fprintf(md, "\n## 3. skips (same scene and steps; default vs the skip off)\n\n| skip | with "
                "(s) | without (s) | saving | note |\n|---|---|---|---|---|\n");
    {
        struct {
            const char *name;
            unsigned noskip;
            int closed, anderson_off;
            double mu;
            double t_end;
        } cases[4] = {{"closed outlet at rest: no A, no M/Mc, no iteration", GF_FEM_NOSKIP_REST, 1, 0, 0.25, 0.1},
                      {"H only at plastic points (loading test + tangent)", GF_FEM_NOSKIP_PLASTIC, 0, 0, 0.25, 0.1},
                      {"no friction iteration on a frictionless wall", GF_FEM_NOSKIP_FRICTION, 0, 0, 0.0, 0.1},
                      {"Anderson acceleration (depth 5) vs plain modified NR", 0, 0, 1, 0.25, 0.05}};
        for (k = 0; k < 4; k++) {
            gf_fem_static_params pk = p;
            gf_fem_discharge_params dk = dp;
            scene a, b;
            double ta, tb;
            pk.mu_w = (gf_real)cases[k].mu;
            dk.keep_closed = cases[k].closed;
            memset(&dc, 0, sizeof dc);
            if (cases[k].anderson_off) dc.solver = GF_FEM_SOLVER_MODIFIED; /* its Anderson */
            ta = timed(6, &pk, GF_FEM_BANDED, &dk, &dc, cases[k].t_end, &a);
            dc.noskip = cases[k].noskip;
            if (cases[k].anderson_off) {
                dc.anderson = -1;
                dc.max_iter = 3000;
            }
            tb = timed(6, &pk, GF_FEM_BANDED, &dk, &dc, cases[k].t_end, &b);
            if (ta < 0 || tb < 0) {
                fprintf(md, "| %s | failed | | | |\n", cases[k].name);
                if (ta >= 0) unmake(&a);
                if (tb >= 0) unmake(&b);
                continue;
            }
            fprintf(csv, "skip,%d,banded,6,%d,%d,%.6g,,,,,,,%.3f,%.3f,,,\n", k, a.d.ndof, a.d.steps,
                    ta, a.d.iterations / (double)a.d.steps, a.d.factorizations / (double)a.d.steps);
            fprintf(csv, "noskip,%d,banded,6,%d,%d,%.6g,,,,,,,%.3f,%.3f,,,\n", k, b.d.ndof, b.d.steps,
                    tb, b.d.iterations / (double)b.d.steps, b.d.factorizations / (double)b.d.steps);
            fprintf(md, "| %s | %.3f | %.3f | %.1fx | iterations/step %.1f vs %.1f, factorizations "
                        "%d vs %d, contact passes %d vs %d |\n",
                    cases[k].name, ta, tb, ta > 0 ? tb / ta : 0, a.d.iterations / (double)a.d.steps,
                    b.d.iterations / (double)b.d.steps, a.d.factorizations, b.d.factorizations,
                    a.d.contact_passes, b.d.contact_passes);
            unmake(&a);
            unmake(&b);
        }
        { /* history and VTK only with --out: the CLI driver with and without recording */
            silo_case g = geo(4);
            gf_fem_static_config c;
            silo_dis_opts o;
            silo_dis_result ra, rb;
            double t0, t1, t2;
            char sub[512];
            memset(&c, 0, sizeof c);
            silo_dis_defaults(&o);
            o.t_end = 0.1;
            o.par.settle_time = 0;
            snprintf(sub, sizeof sub, "%s/fem_discharge_bench_out", dir);
            t0 = gfio_cpu_seconds();
            if (silo_dis_run(&g.par, &g.cfg, &p, &c, &o, 0, NULL, &ra) == 0) {
                t1 = gfio_cpu_seconds();
                if (silo_dis_run(&g.par, &g.cfg, &p, &c, &o, 1, sub, &rb) == 0) {
                    t2 = gfio_cpu_seconds();
                    fprintf(md, "| no history/VTK unless asked (CLI driver, nx 4, 0.1 s) | %.3f | "
                                "%.3f | %.2fx | %d probe rows, %d snapshots written |\n",
                            t1 - t0, t2 - t1, (t2 - t1) / (t1 - t0 > 0 ? t1 - t0 : 1), rb.nrow,
                            rb.nsnap);
                    silo_dis_free(&rb);
                }
                silo_dis_free(&ra);
            }
        }
    }
    /* fem_discharge_bench.svg: probe error vs dt and vs processor time (log-log); the
       elastic-viscous transient converges at first order, the plastic flow does not settle
       (stick/slip and loading switches: no order claimed); the coaxial flow rule on the same
       plastic scene: see the difference ratios in the md */
    svgf = gfio_open(dir, "fem_discharge_bench.svg");
    if (svgf) {
        gfio_svg g;
        gfio_series sr[11];
        static const char *const lab[10] = {
            "visc. transition",           "visc. outlet",
            "plastic transition (Newton)", "plastic outlet (Newton)",
            "coaxial transition (Newton)", "coaxial outlet (Newton)",
            "coaxial transition (modified)", "coaxial outlet (modified)",
            "plastic transition (modified)", "plastic outlet (modified)"};
        double ref_x[2], ref_y[2];
        memset(sr, 0, sizeof sr);
        for (k = 0; k < 10; k++) {
            sr[k].n = nd[k / 2];
            sr[k].x = pdt[k / 2];
            sr[k].y = k % 2 ? pe1[k / 2] : pe0[k / 2];
            sr[k].label = lab[k];
            /* dashed: the double-shearing rows and the coaxial modified rows; dotted: the
               double-shearing modified rows, in the colours of their Newton rows */
            sr[k].dashed = k >= 8 ? 2 : k == 2 || k == 3 || k >= 6;
            sr[k].color = k >= 8 ? k - 5 : 1 + k;
        }
        /* slope-1 guide through the first elastic-viscous transition point */
        ref_x[0] = nd[0] ? pdt[0][0] : 1e-3;
        ref_x[1] = nd[0] ? pdt[0][nd[0] - 1] : 1e-4;
        ref_y[0] = nd[0] ? pe0[0][0] : 1;
        ref_y[1] = ref_y[0] * ref_x[1] / ref_x[0];
        sr[10].n = 2;
        sr[10].x = ref_x;
        sr[10].y = ref_y;
        sr[10].label = "slope 1 (first order)";
        sr[10].dashed = 1;
        sr[10].color = 9;
        gfio_svg_open(&g, svgf, 1200, 520);
        gfio_svg_loglog(&g, 0, 0, 600, 520, 11, sr, 3, "discharge: probe pressure error vs dt",
                        "log10 dt (s)", "log10 |error| (Pa)");
        for (k = 0; k < 10; k++) sr[k].x = ptm[k / 2];
        gfio_svg_loglog(&g, 600, 0, 600, 520, 10, sr, 2, "discharge: probe error vs processor time",
                        "log10 processor seconds (whole run)", "log10 |error| (Pa)");
        gfio_svg_close(&g);
        gfio_close(svgf);
    }
    /* fem_discharge_bench_cost.svg: processor ms per step vs DOF per storage, and the part of it
       in the linear solver (factorisations + solves) */
    svgf = gfio_open(dir, "fem_discharge_bench_cost.svg");
    if (svgf) {
        gfio_svg g;
        gfio_series sr[6];
        static const char *const lab[6] = {"dense: whole step", "banded: whole step", "skyline: whole step",
                                           "dense: linear solver", "banded: linear solver",
                                           "skyline: linear solver"};
        memset(sr, 0, sizeof sr);
        for (k = 0; k < 6; k++) {
            sr[k].n = nc[k % 3];
            sr[k].x = cdof[k % 3];
            sr[k].y = k < 3 ? cstep[k % 3] : clin[k % 3];
            sr[k].label = lab[k];
            sr[k].dashed = k >= 3;
            sr[k].color = 1 + k % 3;
        }
        gfio_svg_open(&g, svgf, 760, 520);
        gfio_svg_loglog(&g, 0, 0, 760, 520, 6, sr, 1,
                        "discharge: cost per time step vs DOF (0.1 s of flow, dt 1e-3)",
                        "log10 DOFs", "log10 processor ms per step");
        gfio_svg_close(&g);
        gfio_close(svgf);
    }
    gfio_close(csv);
    gfio_close(md);
    fprintf(stderr, "wrote %s/fem_discharge_bench.{csv,md,svg}, fem_discharge_bench_cost.svg\n", dir);
    return 0;
}
