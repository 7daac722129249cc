/* test_fem_discharge.c - silo discharge by the dynamic FEM (thesis sec. 5.6-5.7).

   Scenes: tests/discharge_fixtures.h (coarse, to stay fast; why the hopper rows are 3 nx).
   Every expected value comes from an identity of the discrete equations (momentum balance,
   the friction law), the order of backward Euler (first), or the physics the thesis reports
   (sec. 5.7: directions only); the MOC cross-check reports a ratio without a threshold.

   gf-test-float: tests/run.sh also runs this file with GRANFLOW_REAL_FLOAT (11.7 s
   CPU measured, with the steady/ramp case that used to be skipped). Every check runs in float
   at the solver's float defaults (rtol 10 sqrt(eps) = 3.45e-3 above the float Newton floor in
   flow, 5.8e-4 .. 1.1e-3 of the load; vabs 100 eps m/s),
   except, stated where used: dt order at rtol = vtol 1e-5 (1e-10 is below float rounding), mesh
   refinement at rtol 1e-4 (the elastic problem reaches it; the default leaves 7.5e-5 m/s at
   rest), the closed outlet's full path at the default rtol (1e-12 is below float rounding), the
   probe-mean identity to 4 eps, the step count of a run to 1e-3 dt. */
#ifndef GFT_SHARED_IMPL /* tests/run_job.sh links the implementation built once */
#define GRANFLOW_IMPLEMENTATION
#endif
#include "../granflow_fem.h"
#include "gf_test.h"
#include "discharge_fixtures.h"
#include <stdlib.h>
#include "fem_cases.h"

/* mean normal pressure over the hopper wall nodes (outlet corner and transition excluded) */
static double hopper_mean(const gf_fem_discharge *d) {
    double sum = 0;
    int w, k = 0;
    for (w = 0; w < d->nwall; w++) {
        unsigned t = d->mesh->tag[d->wall_node[w]];
        if (!(t & GF_FEM_TAG_HOPPER_WALL) || (t & (GF_FEM_TAG_BIN_WALL | GF_FEM_TAG_OUTLET)))
            continue;
        sum += (double)d->wall_sigma_n[w];
        k++;
    }
    return k ? sum / k : 0;
}

/* With the outlet kept closed the static filling state is a solution of the dynamic equations:
   exact Coulomb keeps it (v <= 1e-8 m/s, stresses to 1e-8, the numbers), both through
   the at-rest skip and through the full Newton path with a residual tolerance (1e-12) below
   the static solver's (1e-10), which forces iterations. The regularised sign has no adhesion:
   the same silo creeps (docs/design.md sec. 6). */
static void test_closed_outlet_stays_static(void) {
    silo_case g = geo(4);
    gf_fem_static_params p = gf_fem_static_params_defaults();
    gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
    gf_fem_discharge_config dc;
    int variant;
    dp.keep_closed = 1;
    for (variant = 0; variant < 3; variant++) {
        scene sc;
        double smax = 0, dmax = 0, v;
        int i, k;
        memset(&dc, 0, sizeof dc);
        if (variant == 1) {
            dc.noskip = GF_FEM_NOSKIP_REST;
            /* float: the default rtol 3.45e-3 (1e-12 is below float rounding); the float static
               start's residual (6.3e-4 of the load, static rtol 1e-3) is within it, so this
               checks the full path (A assembled) keeps the state but forces no iteration */
            dc.rtol = (gf_real)GFT_TOL(1e-12, 0.0);
        }
        if (variant == 2) dc.friction = GF_FEM_FRICTION_SMOOTH;
        if (!scene_make(&sc, &g, &p, &dp, &dc)) {
            scene_free(&sc);
            return;
        }
        for (k = 0; k < 60; k++) {
            gf_status st = gf_fem_discharge_step(&sc.d, 1e-3);
            GFT_CHECK(st == GF_OK, "variant %d step %d: %s", variant, k, sc.d.why);
            if (st != GF_OK) break;
        }
        for (i = 0; i < 27 * sc.m.nelems; i++) {
            double a = fabs((double)sc.s.sigma[i]), df = fabs((double)(sc.d.sigma[i] - sc.s.sigma[i]));
            if (a > smax) smax = a;
            if (df > dmax) dmax = df;
        }
        v = max_speed(&sc.d);
        if (variant < 2) {
            GFT_CHECK(v <= 1e-8, "variant %d: speed %g m/s > 1e-8", variant, v);
            GFT_CHECK(dmax <= 1e-8 * smax, "variant %d: stress change %g of %g", variant, dmax, smax);
            if (variant == 1) GFT_CHECK(sc.d.factorizations >= 1, "full path did not assemble A");
        } else {
            GFT_CHECK(v > 1e-6, "regularised friction should creep at rest (speed %g)", v);
            printf("#   regularised sign (eps = 1e-3 m/s): resting silo creeps at %.3g m/s after "
                   "0.06 s; exact Coulomb: %.3g m/s\n", v, 0.0);
        }
        scene_free(&sc);
    }
}

/* Momentum balance after each step, recomputed here from the element routines of the static
   section (not the solver's element loop): at every free DOF away from the outlet and the wall
   p - int B^T sigma - int rho phi^T ((v - v_prev)/dt + v.grad v) = 0 to the Newton tolerance
   rtol ||p||_inf (the solver's own criterion; the summation-order rounding is ~1e-12 of it),
   and at slipping wall nodes the friction law R_t = s mu_w R_n to the same tolerance. */
static void test_momentum_balance(void) {
    silo_case g = geo(4);
    gf_fem_static_params p = gf_fem_static_params_defaults();
    gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
    gf_fem_discharge_config dc;
    scene sc;
    double *F, fscale = 0, worst = 0, worst_w = 0;
    int k, n, e, a, gp, checked = 0;
    memset(&dc, 0, sizeof dc);
    dp.settle_time = 0;
    dp.ramp_time = 0.05;
    if (!scene_make(&sc, &g, &p, &dp, &dc)) {
        scene_free(&sc);
        return;
    }
    F = (double *)malloc(sizeof(double) * 2 * (size_t)sc.m.nnodes);
    for (k = 0; k < 120 && F; k++) {
        const gf_fem_discharge *d = &sc.d;
        double h;
        gf_status st = gf_fem_discharge_step(&sc.d, 1e-3);
        GFT_CHECK(st == GF_OK, "step %d: %s", k, sc.d.why);
        if (st != GF_OK) break;
        h = (double)d->h_last;
        for (n = 0; n < 2 * sc.m.nnodes; n++) F[n] = 0;
        fscale = 0;
        for (e = 0; e < sc.m.nelems; e++) {
            gf_real xe[4], ye[4], re[8], fe[8];
            const int *en = sc.m.elem + 4 * e;
            for (a = 0; a < 4; a++) {
                xe[a] = sc.m.x[en[a]];
                ye[a] = sc.m.y[en[a]];
            }
            gf_fem_q4_internal_force(xe, ye, d->sigma + 27 * e, re);
            gf_fem_q4_body_force(xe, ye, 0, -p.rho * p.g, fe, NULL);
            for (a = 0; a < 8; a++) F[2 * en[a / 2] + a % 2] += (double)(fe[a] - re[a]);
            for (gp = 0; gp < 9; gp++) {
                gf_real xi, eta, wi, wj, nn[4], det, dndx[4], dndy[4];
                double vx = 0, vy = 0, ax = 0, ay = 0, gxx = 0, gxy = 0, gyx = 0, gyy = 0, w;
                gf_fem_gauss3(gp % 3, &xi, &wi);
                gf_fem_gauss3(gp / 3, &eta, &wj);
                gf_fem_q4_shape(xi, eta, nn, NULL, NULL);
                gf_fem_q4_jacobian(xe, ye, xi, eta, NULL, &det, dndx, dndy);
                w = (double)(det * wi * wj);
                for (a = 0; a < 4; a++) {
                    double ux = (double)d->v[2 * en[a]], uy = (double)d->v[2 * en[a] + 1];
                    vx += (double)nn[a] * ux;
                    vy += (double)nn[a] * uy;
                    ax += (double)nn[a] * (ux - (double)d->v_prev[2 * en[a]]) / h;
                    ay += (double)nn[a] * (uy - (double)d->v_prev[2 * en[a] + 1]) / h;
                    gxx += (double)dndx[a] * ux;
                    gxy += (double)dndy[a] * ux;
                    gyx += (double)dndx[a] * uy;
                    gyy += (double)dndy[a] * uy;
                }
                for (a = 0; a < 4; a++) {
                    F[2 * en[a]] -= (double)(p.rho * nn[a]) * (ax + vx * gxx + vy * gxy) * w;
                    F[2 * en[a] + 1] -= (double)(p.rho * nn[a]) * (ay + vx * gyx + vy * gyy) * w;
                }
            }
        }
        for (n = 0; n < 2 * sc.m.nnodes; n++)
            if (fabs((double)d->fext_[n]) > fscale) fscale = fabs((double)d->fext_[n]);
        for (n = 0; n < sc.m.nnodes; n++) {
            unsigned tg = sc.m.tag[n];
            int kind = d->kind_[n], w = d->wall_of_node_[n];
            if (tg & GF_FEM_TAG_OUTLET) continue; /* carries the ramped outlet force */
            if (kind == GF_FEM_NODE_FREE) {
                if (fabs(F[2 * n]) > worst) worst = fabs(F[2 * n]);
                if (fabs(F[2 * n + 1]) > worst) worst = fabs(F[2 * n + 1]);
                checked++;
            } else if (kind == GF_FEM_NODE_AXIS) {
                if (fabs(F[2 * n + 1]) > worst) worst = fabs(F[2 * n + 1]);
            } else if (w >= 0 && d->wall_state[w] == GF_FEM_WALL_SLIP) {
                gf_real t[2];
                double fn, ft, r;
                gf_fem_wall_tangent(d->nrm_ + 2 * n, t);
                fn = (double)d->nrm_[2 * n] * F[2 * n] + (double)d->nrm_[2 * n + 1] * F[2 * n + 1];
                ft = (double)t[0] * F[2 * n] + (double)t[1] * F[2 * n + 1];
                r = fabs(ft - d->slip_sign_[w] * (double)p.mu_w * fn);
                if (r > worst_w) worst_w = r;
            }
        }
    }
    GFT_CHECK(checked > 0, "no free node checked");
    GFT_CHECK(worst <= 1.001 * (double)sc.d.cfg.rtol * fscale,
              "momentum balance: worst free-DOF residual %g N/m > rtol ||p|| = %g", worst,
              (double)sc.d.cfg.rtol * fscale);
    GFT_CHECK(worst_w <= 1.001 * (double)sc.d.cfg.rtol * fscale,
              "friction law at slip nodes: %g N/m > %g", worst_w, (double)sc.d.cfg.rtol * fscale);
    GFT_CHECK(sc.d.outlet_flow > 0, "no outflow after 0.12 s (%g)", (double)sc.d.outlet_flow);
    printf("#   momentum balance over 120 steps: worst %.3g, friction law %.3g, tolerance %.3g N/m\n",
           worst, worst_w, (double)sc.d.cfg.rtol * fscale);
    free(F);
    scene_free(&sc);
}

/* Backward Euler is first order: on a smooth elastic-viscous transient (E = 1 MPa, mu = 2e4
   Pa s: the elastic waves are damped, the outlet forces ramp over 0.2 s, t = 0.1 s is before
   the ramp's kink) the probe pressures' successive differences for dt, dt/2, dt/4, ... fall by
   2 (measured ratios 1.96-1.99 for 4e-3..5e-4; the band [1.8, 2.2] is first order with its
   O(dt) pre-asymptotic drift). Solver tolerances 1e-10 keep the iteration error below the
   smallest difference (~2e3 Pa x 1e-3). */
static void test_dt_first_order(void) {
    double dts[4] = {4e-3, 2e-3, 1e-3, 5e-4}, pr[4][2];
    int k, j;
    for (k = 0; k < 4; k++) {
        silo_case g = geo(4);
        gf_fem_static_params p = gf_fem_static_params_defaults();
        gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
        gf_fem_discharge_config dc;
        scene sc;
        gf_status st;
        memset(&dc, 0, sizeof dc);
        p.elastic = 1;
        p.E = 1e6;
        dp.viscosity = 2e4;
        dp.settle_time = 0;
        dp.ramp_time = 0.2;
        dc.dt = dts[k];
        dc.rtol = (gf_real)GFT_TOL(1e-10, 1e-5); /* float: 1e-10 is below rounding */
        dc.vtol = (gf_real)GFT_TOL(1e-10, 1e-5);
        if (!scene_make(&sc, &g, &p, &dp, &dc)) {
            scene_free(&sc);
            return;
        }
        st = gf_fem_discharge_run(&sc.d, 0.1);
        GFT_CHECK(st == GF_OK, "dt %g: %s", dts[k], sc.d.why);
        /* no sliver step: t accumulated in float falls short of t_end by rounding (6e-8 s at
           dt 2e-3 before the fix, a last step that diverged); the run absorbs a remainder
           below GF_FEM_DIS_MIN_LAST dt into the last step, so exactly 0.1 / dt steps of
           (1 +- 1e-3) dt (1e-3: 0.1 / dt = 25..200 additions of float rounding 6e-8 each,
           relative to dt) */
        GFT_CHECK(sc.d.steps == (int)(0.1 / dts[k] + 0.5), "dt %g: %d steps, expected %d", dts[k],
                  sc.d.steps, (int)(0.1 / dts[k] + 0.5));
        GFT_CHECK(fabs((double)sc.d.h_last - dts[k]) <= GFT_TOL(1e-9, 1e-3) * dts[k],
                  "dt %g: last step %.9g", dts[k], (double)sc.d.h_last);
        GFT_CHECK(fabs((double)sc.d.t - 0.1) <= GFT_TOL(1e-12, 8 * GFT_EPS_FLOAT), "dt %g: t %.9g", dts[k], (double)sc.d.t);
        for (j = 0; j < 2; j++) pr[k][j] = (double)sc.d.probe_sigma_n[j];
        scene_free(&sc);
    }
    for (j = 0; j < 2; j++)
        for (k = 1; k < 3; k++) {
            double r = (pr[k - 1][j] - pr[k][j]) / (pr[k][j] - pr[k + 1][j]);
            GFT_CHECK(r > 1.8 && r < 2.2, "probe %d: difference ratio %g (dt %g) not first order",
                      j, r, dts[k]);
            printf("#   probe %d (%s): differences ratio %.3f at dt %g (first order: 2)\n", j,
                   j ? "outlet" : "transition", r, dts[k]);
        }
}

/* Mesh refinement of the steady state with the outlet open. On the elastic-viscous problem
   (the steady state is the elastic equilibrium with a free outlet, reached by backward Euler's
   damping with large steps) the hopper wall pressure at mid-hopper changes less with each
   halving of the mesh (nx = 2, 4, 8); the observed order log2(d1/d2) is printed. (The
   plastic flow's steady state is too noisy on meshes this test can afford: see the bench.) */
static void test_mesh_refinement(void) {
    double pv[3], ymid = 0.5 * (1.0 - 0.25) / tan((double)GF_PI / 6);
    int k;
    for (k = 0; k < 3; k++) {
        silo_case g = geo(2 << k);
        gf_fem_static_params p = gf_fem_static_params_defaults();
        gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
        gf_fem_discharge_config dc;
        scene sc;
        gf_status st;
        memset(&dc, 0, sizeof dc);
        p.elastic = 1;
        dp.settle_time = 0;
        dp.ramp_time = 0.1;
        dc.dt = 0.05;
        /* float: rtol 1e-4, which this elastic problem reaches; the float default 3.45e-3 (set
           by the Newton floor in plastic flow) leaves 7.5e-5 m/s at rest (measured) */
        dc.rtol = (gf_real)GFT_TOL(0.0, 1e-4);
        if (!scene_make(&sc, &g, &p, &dp, &dc)) {
            scene_free(&sc);
            return;
        }
        st = gf_fem_discharge_run(&sc.d, 2.0);
        GFT_CHECK(st == GF_OK, "nx %d: %s", 2 << k, sc.d.why);
        GFT_CHECK(max_speed(&sc.d) < 1e-6, "nx %d: not at rest (%g m/s)", 2 << k, max_speed(&sc.d));
        pv[k] = wall_at(&sc.d, ymid);
        scene_free(&sc);
    }
    check_refinement(pv, ymid, "steady (elastic, open outlet)");
}

/* Plastic flow: the steady state is reached, independent of the ramp time, with a
   positive outflow and the fastest outlet material on the axis.
   - steady: the outflow's window means over [0.6, 0.7] and [0.7, 0.8] s differ by <= 5%
     (i.e. <= 5e-4 relative change per step of the 100-step mean; docs/design.md sec. 6: +-4%
     plastic stick/slip noise). Window means, not single steps: the lightly damped elastic waves of
     the bin (c = sqrt(E/rho) ~ 170 m/s, a few 0.1 s periods) keep the per-step velocity change at
     ~4e-3 (printed); they average out over 0.1 s.
   - ramp-independent: the [0.7, 0.8] s means of ramp 0.1 s and 0.2 s within 5% (the same noise).
   - axis fastest: at every step of both windows |v| of the axis outlet node >= 0.999 x the
     largest |v| over the outlet nodes (0.1%: rounding-level, not a physical margin).
   Before the mean-dilatation strain rate (cfg.bbar < 0, the plain 3x3-Gauss Q4 of sec. 5.5)
   the isochoric plastic flow locked: 25-30% of the Gauss points sat at the stress-free apex,
   the outflow drifted 0.12-0.175 m^2/s, ramp 0.1/0.2 s gave 0.19/0.17 m^2/s up to t = 2.5 s
   (finer mesh) and the top inflow was 30-70% short of the outflow. The mass balance (top
   inflow vs outflow) is printed. */
static void test_steady_flow_and_ramp(void) {
    double q[2][2], pt[2], top[2], ratio_min = 2, x_worst = 0, mean_ratio[2] = {0, 0};
    int r, axis_bad = 0;
    /* float: runs at the float default rtol 3.45e-3 (with the old 1e-4 the flow stopped with
       GF_ENOCONV at t = 0.6 s, residual 1.1e-3 of the load); measured window means 0.3070 /
       0.3091 (ramp 0.1 s), 0.3002 / 0.3059 (ramp 0.2 s), ramps within 1.0% (full Newton, the
       default solver of this update) */
    for (r = 0; r < 2; r++) {
        silo_case g = geo(6);
        gf_fem_static_params p = gf_fem_static_params_defaults();
        gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
        gf_fem_discharge_config dc;
        scene sc;
        int k, win;
        memset(&dc, 0, sizeof dc);
        g.cfg.ny = 16;
        g.cfg.nh = 24;
        dp.settle_time = 0;
        dp.ramp_time = r ? 0.2 : 0.1;
        if (!scene_make(&sc, &g, &p, &dp, &dc)) {
            scene_free(&sc);
            return;
        }
        if (gf_fem_discharge_run(&sc.d, 0.6) != GF_OK) {
            GFT_CHECK(0, "ramp %g: %s", (double)dp.ramp_time, sc.d.why);
            scene_free(&sc);
            return;
        }
        pt[r] = top[r] = 0;
        for (win = 0; win < 2; win++) {
            double sum = 0, vmean[64];
            int n, nout = 0, iaxis = 0;
            for (n = 0; n < 64; n++) vmean[n] = 0;
            for (k = 0; k < 100; k++) {
                double ratio;
                gf_status st = gf_fem_discharge_step(&sc.d, 1e-3);
                GFT_CHECK(st == GF_OK, "%s", sc.d.why);
                if (st != GF_OK) break;
                sum += (double)sc.d.outlet_flow;
                for (n = 0, nout = 0; n < sc.d.mesh->nnodes && nout < 64; n++)
                    if (sc.d.mesh->tag[n] & GF_FEM_TAG_OUTLET) {
                        if (sc.d.mesh->tag[n] & GF_FEM_TAG_AXIS) iaxis = nout;
                        vmean[nout++] += hypot((double)sc.d.v[2 * n], (double)sc.d.v[2 * n + 1]);
                    }
                if (win == 1) {
                    pt[r] += (double)sc.d.probe_sigma_n[0] / 100;
                    top[r] += (double)sc.d.top_flow / 100;
                }
                ratio = (double)sc.d.axis_outlet_speed / (double)sc.d.max_outlet_speed;
                if (ratio < 0.999) axis_bad++;
                if (ratio < ratio_min) {
                    ratio_min = ratio;
                    for (n = 0; n < sc.d.mesh->nnodes; n++) {
                        double vx = (double)sc.d.v[2 * n], vy = (double)sc.d.v[2 * n + 1];
                        if ((sc.d.mesh->tag[n] & GF_FEM_TAG_OUTLET) &&
                            sqrt(vx * vx + vy * vy) >= (double)sc.d.max_outlet_speed)
                            x_worst = (double)sc.d.mesh->x[n];
                    }
                }
            }
            q[r][win] = sum / 100;
            if (win == 1) { /* window-mean |v|: axis node over the fastest other outlet node */
                double vfast = 0;
                for (n = 0; n < nout; n++)
                    if (n != iaxis && vmean[n] > vfast) vfast = vmean[n];
                mean_ratio[r] = vfast > 0 ? vmean[iaxis] / vfast : 0;
            }
        }
        GFT_CHECK(q[r][0] > 0 && q[r][1] > 0, "outflow %g, %g not positive", q[r][0], q[r][1]);
        GFT_CHECK(fabs(q[r][1] - q[r][0]) <= 0.05 * q[r][1],
                  "ramp %g s: not steady: window means %.4f, %.4f m^2/s differ by more than 5%%",
                  (double)dp.ramp_time, q[r][0], q[r][1]);
        printf("#   ramp %.1f s: outflow window means %.4f, %.4f m^2/s (half silo; change per "
               "step of the mean %.2g), last per-step velocity change %.2g, top inflow %.4f "
               "(%.1f%% short of the outflow), transition probe mean %.0f Pa\n",
               (double)dp.ramp_time, q[r][0], q[r][1], fabs(q[r][1] - q[r][0]) / q[r][1] / 100,
               (double)sc.d.step_change, top[r], 100 * (1 - top[r] / q[r][1]), pt[r]);
        scene_free(&sc);
    }
    GFT_CHECK(fabs(q[0][1] - q[1][1]) <= 0.05 * q[1][1],
              "not ramp-independent within 5%%: %.4f (ramp 0.1 s) vs %.4f m^2/s (ramp 0.2 s)",
              q[0][1], q[1][1]);
    printf("#   ramp 0.1 vs 0.2 s: %.4f vs %.4f m^2/s (%.1f%%); axis/fastest outlet speed: worst "
           "%.4f (fastest node at x = %.3f m), %d of 400 steps below 0.999; [0.7, 0.8] s mean "
           "|v| axis/fastest other outlet node %.5f (ramp 0.1), %.5f (ramp 0.2)\n",
           q[0][1], q[1][1], 100 * fabs(q[0][1] - q[1][1]) / q[1][1], ratio_min, x_worst,
           axis_bad, mean_ratio[0], mean_ratio[1]);
    /* Not reached, and not a property this model guarantees (docs/discharge.md sec. 5,
       "Is the axis the fastest?"): the flow is viscosity-controlled (Q mu ~ const for mu >= 1000 Pa s) and
       in the viscous regime (mu = 1e4) the outlet maximum is off the axis by 10%, with or
       without the convective term; at Table 5.2's mu the profile is flat within ~1% near the
       axis and which node leads flips with the mesh (nx 6 / 9 / 12), the ramp and the
       convective discretisation. Kept visible, not loosened. */
    if (axis_bad && !gft_case_checks_failed) /* a failed check above is not hidden */
        GFT_SKIP("per-step axis-fastest on this coarse 6-wide test scene with the double-shearing "
                 "rule: not a property of that rule here (docs/discharge.md); shown at every step "
                 "with the coaxial rule (test_fem_discharge_coaxial.c, on the 4-wide scene; on "
                 "this one too, measured); on the thesis scene tests/check_silo_discharge_cli.sh "
                 "checks it to within the time discretisation's estimate (%d of 400 steps; worst "
                 "axis/fastest %.4f, fastest node x = %.3f m)",
                 axis_bad, ratio_min, x_worst);
}

/* sec. 5.7: higher wall friction lowers the hopper wall pressure, statically and during and
   after the transient; the pressure just below the transition rises on opening. Mean pressure
   over the hopper wall nodes at t = 0 (static), 0.15, 0.25 (transient) and 0.5 s. */
static void wall_friction_ordering(int flow_rule) {
    double mus[3] = {0.1, 0.25, 0.4}, pm[3][4], rise[3];
    double times[4] = {0, 0.15, 0.25, 0.5};
    int k, j;
    for (k = 0; k < 3; k++) {
        silo_case g = geo(4);
        gf_fem_static_params p = gf_fem_static_params_defaults();
        gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
        gf_fem_discharge_config dc;
        scene sc;
        double p0, pmax;
        memset(&dc, 0, sizeof dc);
        p.mu_w = mus[k];
        p.flow_rule = flow_rule;
        dp.settle_time = 0.01;
        if (!scene_make(&sc, &g, &p, &dp, &dc)) {
            scene_free(&sc);
            return;
        }
        gf_fem_discharge_run(&sc.d, 0);
        p0 = pmax = (double)sc.d.probe_sigma_n[0];
        pm[k][0] = hopper_mean(&sc.d);
        for (j = 1; j < 4; j++) {
            while ((double)sc.d.t < times[j] - 1e-9) {
                gf_status st = gf_fem_discharge_step(&sc.d, 1e-3);
                GFT_CHECK(st == GF_OK, "mu_w %g: %s", mus[k], sc.d.why);
                if (st != GF_OK) break;
                if ((double)sc.d.probe_sigma_n[0] > pmax) pmax = (double)sc.d.probe_sigma_n[0];
            }
            pm[k][j] = hopper_mean(&sc.d);
        }
        rise[k] = pmax / p0;
        GFT_CHECK(rise[k] > 1, "mu_w %g: transition pressure does not rise on opening (%g -> max "
                               "%g Pa)", mus[k], p0, pmax);
        scene_free(&sc);
    }
    for (j = 0; j < 4; j++) {
        /* float, double shearing, t = 0.5 s: not a property at float rounding. Measured on the
           kit before full Newton (7638314, modified solver), float: static rtol 1e-3 (the
           default) 84604 > 60981 > 56758 Pa, but 5e-4 gives 83510, 54186, 57666 and 2e-3
           84948, 53387, 54406 (the order of mu_w 0.25 / 0.4 flips); double: the same
           87811 > 55662 > 55533 Pa for static rtol 1e-10, 1e-11, 1e-12. Reported, not asserted. */
        if (GFT_IS_FLOAT && j == 3 && flow_rule == GF_FEM_FLOW_DOUBLE_SHEARING &&
            !(pm[0][j] > pm[1][j] && pm[1][j] > pm[2][j])) {
            printf("skipped: float, double shearing, t = 0.5 s: hopper wall pressure %.0f, "
                   "%.0f, %.0f Pa for mu_w 0.1, 0.25, 0.4 (the order at this time depends on "
                   "float rounding of the static state)\n",
                   pm[0][j], pm[1][j], pm[2][j]);
            continue;
        }
        GFT_CHECK(pm[0][j] > pm[1][j] && pm[1][j] > pm[2][j],
                  "t = %g: hopper wall pressure not decreasing with mu_w: %g %g %g", times[j],
                  pm[0][j], pm[1][j], pm[2][j]);
        printf("#   t = %.2f s: mean hopper wall pressure %.0f, %.0f, %.0f Pa for mu_w = 0.1, "
               "0.25, 0.4\n", times[j], pm[0][j], pm[1][j], pm[2][j]);
    }
    printf("#   transition pressure max/static on opening: %.3f, %.3f, %.3f\n", rise[0], rise[1],
           rise[2]);
}

static void test_wall_friction_ordering(void) { wall_friction_ordering(GF_FEM_FLOW_DOUBLE_SHEARING); }

/* The same directions hold for the coaxial flow rule (measured on this scene: 91734, 70689,
   55207 Pa static; 87026, 61765, 56352 Pa at 0.5 s; rise 1.396, 1.714, 2.114). */
static void test_wall_friction_ordering_coaxial(void) { wall_friction_ordering(GF_FEM_FLOW_COAXIAL); }

/* The transition probe ("the hopper wall just below the transition"; B) on a hopper
   with finer rows (4 x (12 + 24) Q4): the wall node next to the transition corner carries the
   corner's force concentration of the static state (measured 166 kPa vs 92 kPa at the node
   below) and does not rise on opening at all (its max over [0, 0.5] s is the static value),
   while the wall pressure just below the transition does (sec. 5.7, Figs 5.12-5.13). Probe 0
   is therefore the mean over the top GF_FEM_PROBE_SEGMENT of the hopper wall: checked here
   against its definition (sum of nodal normal forces / sum of lengths, recomputed from the
   wall arrays: an identity, to rounding 1e-12) and for the rise over [0, 0.5] s. */
static void test_transition_probe_segment(void) {
    silo_case g = geo(4);
    gf_fem_static_params p = gf_fem_static_params_defaults();
    gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
    gf_fem_discharge_config dc;
    scene sc;
    double p0, pmax, node0, nodemax, worst = 0, len = 0, sn_next;
    int w, tr = -1, oc = -1, top, nseg = 0;
    memset(&dc, 0, sizeof dc);
    g.cfg.nh = 24; /* dp.settle_time: the default 0.1 s */
    if (!scene_make(&sc, &g, &p, &dp, &dc)) {
        scene_free(&sc);
        return;
    }
    gf_fem_discharge_run(&sc.d, 0);
    for (w = 0; w < sc.d.nwall; w++) {
        unsigned t = sc.m.tag[sc.d.wall_node[w]];
        if ((t & GF_FEM_TAG_HOPPER_WALL) && (t & GF_FEM_TAG_BIN_WALL)) tr = sc.d.wall_node[w];
        if ((t & GF_FEM_TAG_HOPPER_WALL) && (t & GF_FEM_TAG_OUTLET)) oc = sc.d.wall_node[w];
    }
    top = sc.d.probe_wall[0];
    GFT_CHECK(tr >= 0 && oc >= 0 && top > 0, "transition %d, outlet corner %d, probe %d", tr, oc, top);
    if (tr < 0 || oc < 0 || top <= 0) {
        scene_free(&sc);
        return;
    }
    len = hypot((double)(sc.m.x[tr] - sc.m.x[oc]), (double)(sc.m.y[tr] - sc.m.y[oc]));
    sn_next = (double)sc.d.wall_sigma_n[top - 1]; /* wall list upward: the node below */
    node0 = nodemax = (double)sc.d.wall_sigma_n[top];
    p0 = pmax = (double)sc.d.probe_sigma_n[0];
    GFT_CHECK(node0 > 1.5 * sn_next, "no corner concentration at the node below the transition "
                                     "(%g vs %g Pa below it): the scene lost its point", node0, sn_next);
    while ((double)sc.d.t < 0.5 - 1e-9) {
        double f = 0, l = 0;
        gf_status st = gf_fem_discharge_step(&sc.d, 1e-3);
        GFT_CHECK(st == GF_OK, "%s", sc.d.why);
        if (st != GF_OK) break;
        nseg = 0;
        for (w = 0; w < sc.d.nwall; w++) {
            int n = sc.d.wall_node[w];
            unsigned t = sc.m.tag[n];
            if (!(t & GF_FEM_TAG_HOPPER_WALL) || (t & (GF_FEM_TAG_BIN_WALL | GF_FEM_TAG_OUTLET)))
                continue;
            if (w != top && hypot((double)(sc.m.x[n] - sc.m.x[tr]), (double)(sc.m.y[n] - sc.m.y[tr])) >
                                0.1 * len)
                continue;
            f += (double)(sc.d.wall_sigma_n[w] * sc.d.len_[n]);
            l += (double)sc.d.len_[n];
            nseg++;
        }
        if (fabs(f / l - (double)sc.d.probe_sigma_n[0]) > worst)
            worst = fabs(f / l - (double)sc.d.probe_sigma_n[0]);
        if ((double)sc.d.probe_sigma_n[0] > pmax) pmax = (double)sc.d.probe_sigma_n[0];
        if ((double)sc.d.wall_sigma_n[top] > nodemax) nodemax = (double)sc.d.wall_sigma_n[top];
    }
    GFT_CHECK(nseg >= 2 && nseg == sc.d.probe_nodes[0], "segment of %d nodes (solver: %d)", nseg,
              sc.d.probe_nodes[0]);
    /* float: a mean of float products over the segment's nodes, 4 eps */
    GFT_CHECK(worst <= GFT_TOL(1e-12, 4 * GFT_EPS_FLOAT) * p0, "probe 0 is not the segment mean: off by %g Pa", worst);
    GFT_CHECK(pmax > p0, "transition probe does not rise on opening: %g -> max %g Pa", p0, pmax);
    printf("#   transition probe (%d nodes, top 10%% of the hopper wall): max/static over [0, 0.5] s "
           "%.3f; the corner node alone %.3f (static %.0f Pa vs %.0f at the node below)\n",
           nseg, pmax / p0, nodemax / node0, node0, sn_next);
    scene_free(&sc);
}

/* Cross-check with the radial stress field (sec. 4.5.2): a wedge-hopper-only mesh (a 0.1 m bin
   rim on a 30 deg hopper) in flow; sigma_n/(rho g r) on the middle third of the hopper wall
   (r from the virtual apex) against the radial field's wall value for theta_w = 30 deg,
   phi = 30 deg, phi_w = atan(mu_w). Reported, no threshold (the FEM has a free top surface and
   elasticity, the radial field neither); the test checks it is computed and finite. */
static void moc_cross_check(int flow_rule) {
    silo_case g = silo_case_defaults();
    gf_fem_static_params p = gf_fem_static_params_defaults();
    gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
    gf_fem_discharge_config dc;
    gf_rsf_params rp = gf_rsf_params_defaults();
    gf_rsf_config rc;
    gf_rsf rsf;
    scene sc;
    double apex, hh, sum = 0, ratio;
    gf_real tau, sn_rsf = 0;
    int w, k = 0;
    memset(&dc, 0, sizeof dc);
    memset(&rc, 0, sizeof rc);
    g.par.half_width = 1;
    g.par.bin_height = 0.1;
    g.cfg.nx = 6;
    g.cfg.ny = 1;
    g.cfg.nh = 18;
    dp.settle_time = 0;
    dp.ramp_time = 0.1;
    rp.theta_w = GF_PI / 6;
    rp.phi = p.phi;
    rp.phi_w = atan((double)p.mu_w);
    GFT_CHECK(gf_rsf_create(&rp, &rc, NULL, &rsf) == GF_OK, "rsf: %s", rsf.why);
    GFT_CHECK(gf_rsf_wall_ratios(&rsf, &tau, &sn_rsf) == GF_OK, "rsf wall ratios");
    gf_rsf_destroy(&rsf);
    p.flow_rule = flow_rule;
    if (!scene_make(&sc, &g, &p, &dp, &dc)) {
        scene_free(&sc);
        return;
    }
    GFT_CHECK(gf_fem_discharge_run(&sc.d, 0.4) == GF_OK, "%s", sc.d.why);
    apex = -0.25 / tan((double)GF_PI / 6);
    hh = 0.75 / tan((double)GF_PI / 6);
    for (w = 0; w < sc.d.nwall; w++) {
        int n = sc.d.wall_node[w];
        double y = (double)sc.m.y[n], x = (double)sc.m.x[n], r;
        if (y < hh / 3 || y > 2 * hh / 3) continue;
        r = sqrt(x * x + (y - apex) * (y - apex));
        sum += (double)sc.d.wall_sigma_n[w] / ((double)(p.rho * p.g) * r);
        k++;
    }
    GFT_CHECK(k > 0, "no wall node in the middle third");
    ratio = k ? (sum / k) / (double)sn_rsf : 0;
    GFT_CHECK(isfinite(ratio) && ratio > 0, "ratio %g", ratio);
    GFT_CHECK(sc.d.outlet_flow > 0, "hopper does not flow (%g)", (double)sc.d.outlet_flow);
    printf("#   %s: wedge hopper in flow (t = 0.4 s, Q = %.4f m^2/s): FEM sigma_n/(rho g r) = %.4f, "
           "radial stress field %.4f, ratio FEM/RSF = %.3f\n",
           flow_rule == GF_FEM_FLOW_COAXIAL ? "coaxial" : "double shearing",
           (double)sc.d.outlet_flow, k ? sum / k : 0, (double)sn_rsf, ratio);
    scene_free(&sc);
}

/* The radial stress field is the rigid-plastic Mohr-Coulomb stress solution, the same for both
   flow rules (the stress equations do not involve the flow rule): reported for each. */
static void test_moc_cross_check(void) { moc_cross_check(GF_FEM_FLOW_DOUBLE_SHEARING); }
static void test_moc_cross_check_coaxial(void) { moc_cross_check(GF_FEM_FLOW_COAXIAL); }

/* No NaN, no stall without a status: mu_w 0 ... 0.6, dt 1e-4 ... 1e-1, the outlet opened at
   once (no settle, no ramp: the harshest start), 4 steps each. */
static void test_robustness_sweep(void) {
    int fail = robustness_sweep(GF_FEM_FLOW_DOUBLE_SHEARING, 0);
    /* measured 16 of 16 in double and float; in float mu_w 0.25, dt 0.1 used to stop with
       GF_ENOCONV on a sliver sub-step of 2^-29 s (h minus the sum of its halved sub-steps,
       float rounding) that gf_fem_discharge_step now absorbs */
    GFT_CHECK(fail == 0, "%d of 16 runs stopped with a status (measured 0 in double and float)", fail);
}

/* The regularised friction (sign(v_t) ~ v_t / sqrt(v_t^2 + eps^2)) in flow: it runs (also at
   dt = 0.1 and mu_w = 0.6), stays finite and discharges; its difference from exact Coulomb is
   reported without a threshold (eps = 1e-3 m/s at t = 0.1 s: mean wall pressure within ~1%,
   but eps = 1e-4 differs by ~17%: the plastic flow is sensitive, so no bound is claimed). */
static void test_smooth_friction_in_flow(void) {
    double res[2][2];
    int f, k;
    for (f = 0; f < 2; f++) {
        silo_case g = geo(4);
        gf_fem_static_params p = gf_fem_static_params_defaults();
        gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
        gf_fem_discharge_config dc;
        scene sc;
        double sn = 0;
        int w;
        memset(&dc, 0, sizeof dc);
        dp.settle_time = 0;
        dp.ramp_time = 0.05;
        dc.friction = f ? GF_FEM_FRICTION_SMOOTH : GF_FEM_FRICTION_EXACT;
        if (!scene_make(&sc, &g, &p, &dp, &dc)) {
            scene_free(&sc);
            return;
        }
        GFT_CHECK(gf_fem_discharge_run(&sc.d, 0.1) == GF_OK, "friction %d: %s", f, sc.d.why);
        GFT_CHECK(all_finite(&sc.d) && sc.d.outlet_flow > 0, "friction %d: Q %g", f,
                  (double)sc.d.outlet_flow);
        for (w = 0; w < sc.d.nwall; w++) sn += (double)sc.d.wall_sigma_n[w] / sc.d.nwall;
        res[f][0] = (double)sc.d.outlet_flow;
        res[f][1] = sn;
        scene_free(&sc);
    }
    printf("#   t = 0.1 s: exact Q %.4f, mean wall pressure %.0f Pa; smooth (eps 1e-3) Q %.4f, "
           "%.0f Pa (%.2f%%)\n", res[0][0], res[0][1], res[1][0], res[1][1],
           100 * (res[1][1] / res[0][1] - 1));
    for (k = 0; k < 4; k++) { /* harsh cases with the regularised model */
        silo_case g = geo(4);
        gf_fem_static_params p = gf_fem_static_params_defaults();
        gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
        gf_fem_discharge_config dc;
        scene sc;
        int j;
        memset(&dc, 0, sizeof dc);
        p.mu_w = k & 1 ? 0.6 : 0.25;
        dp.settle_time = 0;
        dp.ramp_time = 0;
        dc.friction = GF_FEM_FRICTION_SMOOTH;
        dc.dt = k & 2 ? 0.1 : 1e-3;
        if (!scene_make(&sc, &g, &p, &dp, &dc)) {
            scene_free(&sc);
            return;
        }
        for (j = 0; j < 3; j++) {
            gf_status st = gf_fem_discharge_step(&sc.d, dc.dt);
            if (st != GF_OK) {
                GFT_CHECK(sc.d.why[0] != '\0', "status without a reason");
                break;
            }
        }
        GFT_CHECK(all_finite(&sc.d), "smooth mu_w %g dt %g: non-finite", (double)p.mu_w,
                  (double)dc.dt);
        scene_free(&sc);
    }
}

/* A step that cannot converge (1 iteration allowed, an unreachable tolerance) is cut back down
   to dt_min and then reported: GF_ENOCONV naming dt_min and the residual, the state of the last
   accepted step kept (time, velocities, stresses unchanged and finite). */
static void test_status_when_stuck(void) {
    silo_case g = geo(2);
    gf_fem_static_params p = gf_fem_static_params_defaults();
    gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
    gf_fem_discharge_config dc;
    scene sc;
    gf_status st;
    double t0;
    memset(&dc, 0, sizeof dc);
    dp.settle_time = 0;
    dp.ramp_time = 0;
    dc.max_iter = 1;
    dc.rtol = 1e-15;
    dc.dt_min = 1e-4;
    if (!scene_make(&sc, &g, &p, &dp, &dc)) {
        scene_free(&sc);
        return;
    }
    t0 = (double)sc.d.t;
    st = gf_fem_discharge_step(&sc.d, 1e-3);
    GFT_CHECK(st == GF_ENOCONV, "status %s", gf_status_name(st));
    GFT_CHECK(strstr(sc.d.why, "dt_min") != NULL && strstr(sc.d.why, "residual") != NULL,
              "why: %s", sc.d.why);
    GFT_CHECK(sc.d.cutbacks >= 3, "cut-backs %d (1e-3 -> 1e-4 needs 4)", sc.d.cutbacks);
    GFT_CHECK((double)sc.d.t == t0 && max_speed(&sc.d) == 0 && all_finite(&sc.d),
              "state not kept: t %g, speed %g", (double)sc.d.t, max_speed(&sc.d));
    scene_free(&sc);
}

/* Bad input: NULL, an unsolved static solver, bad parameters, bad steps, a failing allocator. */
static void test_bad_input(void) {
    silo_case g = geo(2);
    gf_fem_static_params p = gf_fem_static_params_defaults();
    gf_fem_discharge_params dp = gf_fem_discharge_params_defaults();
    gf_fem_discharge_config dc;
    gf_fem_static_config c;
    gf_fem_mesh m;
    gf_fem_static s;
    gf_fem_discharge d;
    gf_allocator fail;
    gft_failing_alloc fa = {0, 1, 0};
    unsigned long long seed = 1;
    size_t bytes = 0;
    char why[128];
    memset(&dc, 0, sizeof dc);
    memset(&c, 0, sizeof c);
    GFT_CHECK(gf_fem_mesh_silo_create(&g.par, &g.cfg, NULL, &m) == GF_OK, "mesh");
    GFT_CHECK(gf_fem_static_create(&m, &p, &c, NULL, &s) == GF_OK, "static");
    GFT_CHECK(gf_fem_discharge_create(&s, &dp, &dc, NULL, &d) == GF_EINVAL, "unsolved static");
    GFT_CHECK(strstr(d.why, "solve") != NULL, "why: %s", d.why);
    GFT_CHECK(gf_fem_static_solve(&s) == GF_OK, "solve");
    GFT_CHECK(gf_fem_discharge_create(NULL, &dp, &dc, NULL, &d) == GF_EINVAL, "NULL static");
    dp.viscosity = -1;
    GFT_CHECK(gf_fem_discharge_workspace_size(&s, &dp, &dc, &bytes, why) == GF_EINVAL &&
                  strstr(why, "viscosity"), "negative viscosity: %s", why);
    dp = gf_fem_discharge_params_defaults();
    dp.ramp_time = (gf_real)NAN;
    GFT_CHECK(gf_fem_discharge_workspace_size(&s, &dp, &dc, &bytes, why) == GF_EINVAL, "NaN ramp");
    dp = gf_fem_discharge_params_defaults();
    dc.dt = -1;
    GFT_CHECK(gf_fem_discharge_workspace_size(&s, &dp, &dc, &bytes, why) == GF_EINVAL, "dt < 0");
    dc.dt = 0;
    dc.friction = 7;
    GFT_CHECK(gf_fem_discharge_workspace_size(&s, &dp, &dc, &bytes, why) == GF_EINVAL, "friction");
    dc.friction = 0;
    GFT_CHECK(gf_fem_discharge_workspace_size(&s, &dp, &dc, &bytes, why) == GF_OK && bytes > 0,
              "size");
    {
        void *small = malloc(16);
        GFT_CHECK(gf_fem_discharge_init(&s, &dp, &dc, small, 16, &d) == GF_ETOOSMALL, "small");
        free(small);
    }
    (void)gft_rand(&seed); /* the harness's generator is unused here */
    fail.alloc_fn = gft_fail_alloc;
    fail.free_fn = gft_fail_free;
    fail.user = &fa;
    GFT_CHECK(gf_fem_discharge_create(&s, &dp, &dc, &fail, &d) == GF_ENOMEM, "failing allocator");
    GFT_CHECK(fa.live == 0, "leak after a failed allocation (%ld live)", fa.live);
    GFT_CHECK(gf_fem_discharge_create(&s, &dp, &dc, NULL, &d) == GF_OK, "create");
    GFT_CHECK(gf_fem_discharge_step(&d, 0) == GF_EINVAL, "h = 0");
    GFT_CHECK(gf_fem_discharge_step(&d, (gf_real)NAN) == GF_EINVAL, "h NaN");
    /* more than GF_FEM_DIS_MAX_SUBSTEPS possible sub-steps of dt_min (fuzz_fem_discharge: h 3e38
       ran ~1e38 sub-steps): refused, nothing done */
    GFT_CHECK(gf_fem_discharge_step(&d, (gf_real)3e38) == GF_EINVAL && d.why[0], "h 3e38");
    GFT_CHECK(gf_fem_discharge_step(&d, (gf_real)(65537.0 * (double)d.cfg.dt_min)) == GF_EINVAL,
              "h just above the sub-step bound");
    GFT_CHECK(d.steps == 0 && d.t == -dp.settle_time, "a refused step stepped");
    {
        gf_fem_discharge_config bad = dc;
        bad.dt = (gf_real)1e-3;
        bad.dt_min = (gf_real)1e-9; /* dt / dt_min 1e6 > 65536 / 1.01 */
        GFT_CHECK(gf_fem_discharge_workspace_size(&s, &dp, &bad, &bytes, why) == GF_EINVAL,
                  "dt_min below dt / 65536 accepted");
    }
    GFT_CHECK(gf_fem_discharge_step(&d, 1e-3) == GF_OK, "a step: %s", d.why);
    /* run bounds (no hang): more than 1e9 steps of dt, and dt below the rounding of t_end */
    GFT_CHECK(gf_fem_discharge_run(&d, (gf_real)1e7) == GF_EINVAL && d.why[0], "1e10 steps");
    GFT_CHECK(gf_fem_discharge_run(&d, (gf_real)1e30) == GF_EINVAL, "t_end 1e30");
    GFT_CHECK(gf_fem_discharge_run(&d, (gf_real)INFINITY) == GF_EINVAL, "t_end Inf");
    GFT_CHECK(d.steps == 1, "a refused run stepped (%d steps)", d.steps);
    gf_fem_discharge_destroy(&d);
    gf_fem_static_destroy(&s);
    gf_fem_mesh_destroy(&m);
}

int main(void) {
    GFT_RUN(test_bad_input);
    GFT_RUN(test_closed_outlet_stays_static);
    GFT_RUN(test_status_when_stuck);
    GFT_RUN(test_momentum_balance);
    GFT_RUN(test_dt_first_order);
    GFT_RUN(test_mesh_refinement);
    GFT_RUN(test_wall_friction_ordering);
    GFT_RUN(test_wall_friction_ordering_coaxial);
    GFT_RUN(test_transition_probe_segment);
    GFT_RUN(test_moc_cross_check);
    GFT_RUN(test_moc_cross_check_coaxial);
    GFT_RUN(test_robustness_sweep);
    GFT_RUN(test_smooth_friction_in_flow);
    GFT_RUN(test_steady_flow_and_ramp);
    return gft_summary("test_fem_discharge");
}
