/* granflow_moc.h: the method of characteristics against the exact radial stress field
   (docs/design.md sec. 7, level 3), node-solver units, boundary conditions, velocity orders, memory
   rules and a robustness sweep (thesis Table 4.1 and extremes).
   Expected values: the radial stress field (4.47)-(4.56) and radial velocity (4.72) are exact
   solutions of the equations the march discretises; the orders are the schemes' (docs/design.md
   sec. 5: second order in p and psi from the top, first order for the thesis velocity scheme,
   second for the trapezoidal one). */
#define GRANFLOW_IMPLEMENTATION
#include "granflow_moc.h"
#include "gf_test.h"
#include <time.h>
#include <string.h>
#include "moc_cases.h"

static moc_case scene_case(int which, int n) {
    moc_case s = moc_case_defaults();
    if (which == 2) { /* thesis case 2 (sec. 4.9.1) */
        s.par.theta_w = gf_rad(57.0);
        s.par.phi_w = gf_rad(14.5);
    }
    s.cfg.n = n;
    s.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS | GF_MOC_OUT_EXACT_ERROR;
    return s;
}

static gf_status run(const moc_case *s, gf_moc *m) {
    gf_status st = gf_moc_create(&s->par, &s->cfg, NULL, m);
    if (st != GF_OK) printf("#   create: %s: %s\n", gf_status_name(st), m->why);
    return st;
}

static double order(double e1, double e2) { return log(e1 / e2) / log(2.0); }

/* ---------------------------------------------------------------------------------------- */

static void test_defaults_and_validation(void) {
    moc_case s = moc_case_defaults(), b;
    gf_moc m;
    size_t bytes = 0;
    /* the thesis case, physics from the function */
    GFT_NEAR(s.par.theta_w, gf_rad(23.0), 1e-15, "theta_w");
    GFT_NEAR(s.par.phi, gf_rad(30.0), 1e-15, "phi");
    GFT_NEAR(s.par.phi_w, gf_rad(11.5), 1e-15, "phi_w");
    GFT_CHECK(s.par.rho == 1800.0 && s.par.g == 9.81 && s.par.r_top == 7.0 && s.par.nu == 0.0, "rho g r_top nu");
    GFT_CHECK(s.cfg.n == 0 && s.cfg.outputs == 0 && s.cfg.tol == 0.0, "numerics zero = default");
    GFT_CHECK(gf_moc_workspace_size(&s.par, &s.cfg, &bytes, NULL) == GF_OK && bytes > 0, "defaults are valid");
    b = s; b.par.phi_w = gf_rad(31.0);
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_ENOSOLUTION && strstr(m.why, "phi_w"), "phi_w > phi: %s", m.why);
    gf_moc_destroy(&m);
    b = s; b.par.theta_w = 0.0;
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EINVAL && strstr(m.why, "theta_w"), "theta_w 0: %s", m.why);
    b = s; b.par.phi = (gf_real)NAN;
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EINVAL && strstr(m.why, "phi"), "phi NaN");
    b = s; b.cfg.n = -3;
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EINVAL && strstr(m.why, "n ="), "n < 0");
    b = s; b.par.rho = 0.0;
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EINVAL && strstr(m.why, "rho"), "rho = 0 is not defaulted");
    b = s; b.par.r_out = 8.0;
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EINVAL && strstr(m.why, "r_out"), "r_out > r_top");
    b = s; b.cfg.start = 7;
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EINVAL, "bad start");
    b = s; b.cfg.solver = -1;
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EINVAL, "bad solver");
    b = s; b.cfg.tol = -1.0;
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EINVAL && strstr(m.why, "tol"), "tol < 0");
    b = s; b.cfg.panels = 3;
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EINVAL && strstr(m.why, "panels"), "odd panels");
    b = s; b.par.nu = gf_rad(10.0); b.cfg.outputs = GF_MOC_OUT_VELOCITY;
    GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EUNSUPPORTED && strstr(m.why, "nu"), "nu > 0 velocity from (4.72)");
    {
        gf_real x[3] = {1, 2, 3};
        b = s; b.cfg.n = 2; b.cfg.init_x = x; b.cfg.init_y = x; b.cfg.init_p = x; b.cfg.init_psi = x;
        GFT_CHECK(gf_moc_create(&b.par, &b.cfg, NULL, &m) == GF_EINVAL && strstr(m.why, "regions"), "user curve needs regions");
    }
    GFT_CHECK(gf_moc_create(NULL, NULL, NULL, &m) == GF_EINVAL, "NULL par");
    GFT_CHECK(gf_moc_workspace_size(&s.par, &s.cfg, NULL, NULL) == GF_EINVAL, "NULL bytes");
    gf_moc_destroy(NULL);
}

/* A node solve on exact data: P and Q on the radial field at a mesh-like spacing. */
static void exact_pq(const gf_rsf *rsf, double r, double th, double rho_g, gf__moc_wn *w) {
    gf_real x, y, p, psi;
    memset(w, 0, sizeof *w);
    gf_rsf_point(rsf, r, th, rho_g, &x, &y, &p, &psi);
    w->x = x; w->y = y; w->p = p; w->psi = psi;
}

static void test_node_solvers(void) {
    moc_case sc = moc_case_defaults();
    gf_rsf_params par = gf_rsf_params_defaults();
    gf_rsf_config cfg;
    gf_rsf rsf;
    gf__moc_k k, kf;
    gf__moc_wn P, Q, Rn, Rf;
    gf_real psi_w;
    int itn = 0, itf = 0, i;
    memset(&cfg, 0, sizeof cfg);
    GFT_CHECK(gf_rsf_create(&par, &cfg, NULL, &rsf) == GF_OK, "rsf");
    gf_wall_psi(sc.par.theta_w, sc.par.phi, sc.par.phi_w, 1, &psi_w);
    sc.cfg.tol = 1e-15;
    sc.cfg.max_iter = 100;
    gf__moc_setk(&k, &sc.par, &sc.cfg, psi_w);
    kf = k;
    kf.solver = GF_MOC_FIXED_POINT;
    exact_pq(&rsf, 5.0, 0.10, sc.par.rho * sc.par.g, &P);
    exact_pq(&rsf, 5.1, 0.12, sc.par.rho * sc.par.g, &Q);
    GFT_CHECK(gf__moc_interior_node(&k, &P, &Q, NULL, &Rn, &itn) == GF_OK, "Newton");
    GFT_CHECK(gf__moc_interior_node(&kf, &P, &Q, NULL, &Rf, &itf) == GF_OK, "fixed point");
    /* same discrete equations: agreement to rounding (a few ulps of p ~ 1e5 Pa) */
    GFT_REL(Rf.p, Rn.p, 1e-13, "p: fixed point = Newton");
    GFT_NEAR(Rf.psi, Rn.psi, 1e-13, "psi: fixed point = Newton");
    GFT_CHECK(itn < itf, "Newton %d < fixed point %d iterations", itn, itf);
    {   /* the residuals vanish at the Newton solution (relative to the terms, ~ cos phi p) */
        gf__moc_ns s;
        gf_real F[2], a, b, D;
        s.p = Rn.p; s.psi = Rn.psi;
        a = 0.5 * (P.psi + s.psi) - k.eps; b = 0.5 * (Q.psi + s.psi) + k.eps;
        s.ca = cos(a); s.sa = sin(a); s.cb = cos(b); s.sb = sin(b);
        D = sin(a - b);
        gf__moc_interior_residual(&k, &P, &Q, &s, D, F, NULL, 0);
        GFT_NEAR(F[0] / Rn.p, 0.0, 1e-14, "F1 = 0");
        GFT_NEAR(F[1] / Rn.p, 0.0, 1e-14, "F2 = 0");
        /* R is on both chords */
        GFT_NEAR((Rn.x - P.x) * sin(a) - (Rn.y - P.y) * cos(a), 0.0, 1e-14, "R on the alpha chord");
        GFT_NEAR((Rn.x - Q.x) * sin(b) - (Rn.y - Q.y) * cos(b), 0.0, 1e-14, "R on the beta chord");
    }
    {   /* the printed (4.32) (with -q_alpha psi_P) does not converge from the same start
           (docs/design.md sec. 5: it diverges at every node); the corrected one does (above) */
        gf_real p = 0.5 * (P.p + Q.p), psi = 0.5 * (P.psi + Q.psi), last = 0;
        int conv = 0;
        for (i = 0; i < 100; i++) {
            gf__moc_ns s;
            gf_real a = 0.5 * (P.psi + psi) - k.eps, b = 0.5 * (Q.psi + psi) + k.eps;
            gf_real sa2, sb2, Aa, Ab, qa, qb, pn, psin;
            s.p = p; s.psi = psi; s.ca = cos(a); s.sa = sin(a); s.cb = cos(b); s.sb = sin(b);
            gf__moc_chords(&P, &Q, &s, sin(a - b), NULL, NULL);
            sa2 = sin(a + 2 * k.eps); sb2 = sin(b - 2 * k.eps);
            Aa = k.X * sa2 * s.s_a; Ab = -k.X * sb2 * s.s_b;
            qa = (P.p + p) * k.sphi; qb = (Q.p + p) * k.sphi;
            psin = (Aa - Ab - qa * P.psi + qb * Q.psi - k.cphi * (Q.p - P.p)) / (qa + qb);
            pn = (qb * Aa + qa * Ab + k.cphi * (qb * P.p + qa * Q.p) + qa * qb * (P.psi - Q.psi)) / ((qa + qb) * k.cphi);
            last = fabs(psin - psi);
            p = pn; psi = psin;
            if (!isfinite(p) || !isfinite(psi)) break;
            if (last < 1e-12) { conv = 1; break; }
        }
        GFT_CHECK(!conv || fabs(psi - Rn.psi) > 1e-3, "printed (4.32) should not give the solution (psi %g vs %g)", psi, Rn.psi);
    }
    {   /* wall node along alpha from P: on the wall, psi_w, the relation (4.23) holds */
        gf__moc_region rg;
        gf__moc_wn W;
        gf_real c, G, s;
        rg.index = 0; rg.wall = 1; rg.f_alpha = 1; rg.theta_b = sc.par.theta_w; rg.psi_b = psi_w;
        exact_pq(&rsf, 5.0, sc.par.theta_w - 0.02, sc.par.rho * sc.par.g, &P);
        GFT_CHECK(gf__moc_boundary_node(&k, &rg, &P, NULL, NULL, &W) == GF_OK, "wall node");
        GFT_NEAR(W.y * cos(sc.par.theta_w) - W.x * sin(sc.par.theta_w), 0.0, 1e-14 * 5, "on the wall");
        GFT_CHECK(W.psi == psi_w, "psi_w exactly");
        c = 0.5 * (P.psi + W.psi) - k.eps;
        s = W.sf;
        G = k.X * sin(c + 2 * k.eps);
        GFT_NEAR((k.cphi * (W.p - P.p) + k.sphi * (P.p + W.p) * (W.psi - P.psi) - G * s) / W.p, 0.0, 1e-15, "(4.23) at the wall");
        /* the wall node of exact data is close to the exact field (one step: O(h^3)) */
        {
            gf_real pb, ga, r = sqrt(W.x * W.x + W.y * W.y);
            gf_rsf_eval(&rsf, sc.par.theta_w, &pb, &ga);
            GFT_REL(W.p, r * sc.par.rho * sc.par.g * ga / sin(sc.par.phi), 1e-5, "wall p near exact (one step, h ~ 0.1 m)");
        }
        rg.wall = 0; rg.f_alpha = 0; rg.theta_b = 0; rg.psi_b = 0;
        exact_pq(&rsf, 5.0, 0.02, sc.par.rho * sc.par.g, &Q);
        GFT_CHECK(gf__moc_boundary_node(&k, &rg, &Q, NULL, NULL, &W) == GF_OK, "axis node");
        GFT_CHECK(W.y == 0.0 && W.psi == 0.0, "axis: y = 0, psi = 0");
        c = 0.5 * (Q.psi + W.psi) + k.eps;
        GFT_NEAR((k.cphi * (W.p - Q.p) - k.sphi * (Q.p + W.p) * (W.psi - Q.psi) + k.X * sin(c - 2 * k.eps) * W.sf) / W.p, 0.0, 1e-15, "(4.24) at the axis");
    }
    gf_rsf_destroy(&rsf);
}

static void test_exactness_case1(void) {
    gf_moc m80, m160, m320;
    moc_case s;
    s = scene_case(1, 80);
    if (run(&s, &m80) != GF_OK) return;
    s.cfg.n = 160;
    if (run(&s, &m160) != GF_OK) return;
    s.cfg.n = 320;
    if (run(&s, &m320) != GF_OK) return;
    printf("#   case 1 top: max rel err p %.3e %.3e %.3e, psi %.3e %.3e %.3e (N 80 160 320, %d regions, r_bottom %.4f m)\n",
           m80.max_rel_err_p, m160.max_rel_err_p, m320.max_rel_err_p, m80.max_abs_err_psi,
           m160.max_abs_err_psi, m320.max_abs_err_psi, m80.regions, m80.r_bottom);
    /* acceptance: <= 3e-6 at N = 320; order >= 1.9 between 80 and 160 */
    GFT_CHECK(m320.max_rel_err_p <= 3e-6, "max rel err p at N=320: %.3e", m320.max_rel_err_p);
    GFT_CHECK(order(m80.max_rel_err_p, m160.max_rel_err_p) >= 1.9, "order p %.3f", order(m80.max_rel_err_p, m160.max_rel_err_p));
    GFT_CHECK(order(m80.max_abs_err_psi, m160.max_abs_err_psi) >= 1.9, "order psi %.3f", order(m80.max_abs_err_psi, m160.max_abs_err_psi));
    GFT_CHECK(m80.regions == m320.regions && m80.regions == 8, "same domain for every N (%d regions)", m80.regions);
    /* the same domain: the bottom beta-line at r_top lambda^M <= r_out = 1 m */
    GFT_CHECK(m80.r_bottom <= 1.0 && m80.r_bottom > m80.lambda * 1.0, "r_bottom %.6f", m80.r_bottom);
    /* nodes: (N+1) + regions N(N+1)/2 */
    GFT_CHECK(m80.nodes == 81u + 8u * 80u * 81u / 2u, "node count %lu", (unsigned long)m80.nodes);
    /* profiles: (N+1)... one per region of their kind plus the top end */
    GFT_CHECK(m80.n_wall == 1 + 4 * 80 && m80.n_axis == 1 + 4 * 80, "profile lengths %d %d", m80.n_wall, m80.n_axis);
    gf_moc_destroy(&m80);
    gf_moc_destroy(&m160);
    gf_moc_destroy(&m320);
}

static void test_exactness_case2(void) {
    gf_moc a, b;
    moc_case s = scene_case(2, 80);
    if (run(&s, &a) != GF_OK) return;
    s.cfg.n = 160;
    if (run(&s, &b) != GF_OK) return;
    printf("#   case 2 top: max rel err p %.3e %.3e (order %.3f), psi %.3e %.3e (order %.3f), %d regions\n",
           a.max_rel_err_p, b.max_rel_err_p, order(a.max_rel_err_p, b.max_rel_err_p), a.max_abs_err_psi,
           b.max_abs_err_psi, order(a.max_abs_err_psi, b.max_abs_err_psi), a.regions);
    GFT_CHECK(order(a.max_rel_err_p, b.max_rel_err_p) >= 1.9, "order p");
    GFT_CHECK(order(a.max_abs_err_psi, b.max_abs_err_psi) >= 1.9, "order psi");
    gf_moc_destroy(&a);
    gf_moc_destroy(&b);
}

/* thesis sec. 4.9.1: from the outlet is worse than from the top; refining helps in both */
static void test_outlet_vs_top(void) {
    int c, n;
    for (c = 1; c <= 2; c++) {
        double e[2][2];
        for (n = 0; n < 2; n++) {
            int st;
            for (st = 0; st < 2; st++) {
                gf_moc m;
                moc_case s = scene_case(c, n ? 80 : 40);
                s.cfg.start = st;
                if (run(&s, &m) != GF_OK) return;
                e[st][n] = m.max_rel_err_p;
                gf_moc_destroy(&m);
            }
        }
        printf("#   case %d: top %.3e -> %.3e, outlet %.3e -> %.3e (N 40 -> 80)\n", c, e[0][0], e[0][1], e[1][0], e[1][1]);
        GFT_CHECK(e[1][0] > 5 * e[0][0] && e[1][1] > 5 * e[0][1], "outlet worse than top (case %d)", c);
        /* refinement helps: at least the factor 3 of an order > 1.5 */
        GFT_CHECK(e[0][1] < e[0][0] / 3 && e[1][1] < e[1][0] / 3, "refining helps (case %d)", c);
    }
}

/* wall nodes on the wall with psi_w, axis nodes psi = 0, zero normal velocity: to 1e-12 */
static void test_boundaries(void) {
    int c, st, scheme;
    for (c = 1; c <= 2; c++)
        for (st = 0; st < 2; st++)
            for (scheme = 0; scheme < 2; scheme++) {
                gf_moc m;
                int i;
                double dw = 0, dpsi = 0, da = 0, vn = 0;
                moc_case s = scene_case(c, 24);
                s.cfg.start = st;
                s.cfg.velocity_scheme = scheme;
                s.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS | GF_MOC_OUT_VELOCITY;
                if (run(&s, &m) != GF_OK) return;
                for (i = 0; i < m.n_wall; i++) {
                    gf_moc_node *w = &m.wall[i];
                    gf_real vx, vy, r = sqrt(w->x * w->x + w->y * w->y);
                    dw = fmax(dw, fabs(w->y * cos(s.par.theta_w) - w->x * sin(s.par.theta_w)) / r);
                    dpsi = fmax(dpsi, fabs(w->psi - m.psi_w));
                    gf_moc_velocity_xy(&m, w, &vx, &vy);
                    vn = fmax(vn, fabs(vy * cos(s.par.theta_w) - vx * sin(s.par.theta_w)) / sqrt(vx * vx + vy * vy));
                }
                for (i = 0; i < m.n_axis; i++) {
                    gf_moc_node *w = &m.axis[i];
                    gf_real vx, vy;
                    da = fmax(da, fabs(w->y) + fabs(w->psi));
                    gf_moc_velocity_xy(&m, w, &vx, &vy);
                    vn = fmax(vn, fabs(vy) / sqrt(vx * vx + vy * vy));
                }
                GFT_CHECK(dw <= 1e-12 && dpsi <= 1e-12 && da <= 1e-12 && vn <= 1e-12 && m.max_abs_vn <= 1e-12,
                          "case %d start %d scheme %d: wall %.2e psi %.2e axis %.2e vn %.2e", c, st, scheme, dw, dpsi, da, vn);
                gf_moc_destroy(&m);
            }
}

static void test_velocity_orders(void) {
    int c, scheme;
    for (c = 1; c <= 2; c++)
        for (scheme = 0; scheme < 2; scheme++) {
            double e[2];
            int i;
            for (i = 0; i < 2; i++) {
                gf_moc m;
                moc_case s = scene_case(c, i ? 160 : 80);
                s.cfg.outputs = GF_MOC_OUT_VELOCITY | GF_MOC_OUT_EXACT_ERROR;
                s.cfg.velocity_scheme = scheme;
                if (run(&s, &m) != GF_OK) return;
                e[i] = m.max_rel_err_v;
                gf_moc_destroy(&m);
            }
            printf("#   case %d %s velocity: max rel err %.3e -> %.3e, order %.3f\n", c,
                   scheme ? "thesis" : "second-order", e[0], e[1], order(e[0], e[1]));
            if (scheme) /* first order: the observed order at these N (0.9-1.1) */
                GFT_CHECK(order(e[0], e[1]) >= 0.85 && order(e[0], e[1]) <= 1.3, "thesis scheme first order (case %d): %.3f", c, order(e[0], e[1]));
            else
                GFT_CHECK(order(e[0], e[1]) >= 1.9, "second-order scheme (case %d): %.3f", c, order(e[0], e[1]));
        }
}

static void test_solvers_agree(void) {
    int c;
    for (c = 1; c <= 2; c++) {
        gf_moc a, b;
        size_t i;
        double dp = 0, dpsi = 0, dx = 0;
        moc_case s = scene_case(c, 60);
        s.cfg.outputs = GF_MOC_OUT_MESH;
        if (run(&s, &a) != GF_OK) return;
        s.cfg.solver = GF_MOC_FIXED_POINT;
        if (run(&s, &b) != GF_OK) return;
        for (i = 0; i < a.n_mesh; i++) {
            dp = fmax(dp, fabs(a.mesh[i].p - b.mesh[i].p) / a.mesh[i].p);
            dpsi = fmax(dpsi, fabs(a.mesh[i].psi - b.mesh[i].psi));
            dx = fmax(dx, fabs(a.mesh[i].x - b.mesh[i].x) + fabs(a.mesh[i].y - b.mesh[i].y));
        }
        printf("#   case %d: Newton %.3f, fixed point %.3f iterations per interior node; max diff p %.2e psi %.2e xy %.2e\n", c,
               (double)a.iterations / (double)a.interior_nodes, (double)b.iterations / (double)b.interior_nodes, dp, dpsi, dx);
        GFT_CHECK(dp <= 1e-12 && dpsi <= 1e-12 && dx <= 1e-12, "same field to 1e-12 (case %d)", c);
        GFT_CHECK(a.iterations < b.iterations, "Newton needs fewer iterations (%ld vs %ld)", a.iterations, b.iterations);
        GFT_CHECK(a.n_mesh == b.n_mesh && a.n_mesh == a.nodes, "mesh holds every node");
        gf_moc_destroy(&a);
        gf_moc_destroy(&b);
    }
}

static void test_richardson(void) {
    gf_moc m;
    moc_case s = scene_case(1, 160);
    s.cfg.richardson = 1;
    if (run(&s, &m) != GF_OK) return;
    printf("#   case 1 Richardson 160->320: wall p %.3e (plain %.3e), axis p %.3e (plain %.3e)\n",
           m.max_rel_err_p_wall_richardson, m.max_rel_err_p_wall, m.max_rel_err_p_axis_richardson, m.max_rel_err_p_axis);
    /* second-order errors cancel: at least 20x better than the N run (measured ~100x) */
    GFT_CHECK(m.max_rel_err_p_wall_richardson < m.max_rel_err_p_wall / 20, "wall extrapolation");
    GFT_CHECK(m.max_rel_err_p_axis_richardson < m.max_rel_err_p_axis / 20, "axis extrapolation");
    GFT_CHECK(m.wall_richardson && m.axis_richardson && m.wall_richardson[3].p > 0, "profiles present");
    gf_moc_destroy(&m);
    {   /* a scene whose march is refined (docs/moc.md sec. 12) has no 2N partner: a clear status,
           not the crash of the Richardson profiles read from a 2N run that crossed (seen before) */
        moc_case r = moc_case_defaults();
        gf_status st;
        r.par.theta_w = gf_rad(9.5359); r.par.phi_w = gf_rad(22.9654); r.par.phi = gf_rad(24.0587);
        r.cfg.n = 40;
        r.cfg.richardson = 1;
        r.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_EXACT_ERROR;
        st = gf_moc_create(&r.par, &r.cfg, NULL, &m);
        GFT_CHECK(st == GF_EUNSUPPORTED && strstr(m.why, "richardson") && !m.wall_richardson && !m.wall,
                  "richardson on a refined scene: %s (%s)", gf_status_name(st), m.why);
        gf_moc_destroy(&m);
    }
}

/* "ask, then fill"; O(N) without mesh and velocity; failing allocator; too small buffer */
static void test_memory(void) {
    moc_case s = scene_case(1, 200);
    size_t b1 = 0, b2 = 0, bg = 0;
    gf_moc m;
    void *buf;
    s.cfg.outputs = GF_MOC_OUT_WALL;
    gf_moc_workspace_size(&s.par, &s.cfg, &b1, NULL);
    s.cfg.n = 400;
    gf_moc_workspace_size(&s.par, &s.cfg, &b2, NULL);
    s.cfg.outputs = GF_MOC_OUT_VELOCITY;
    gf_moc_workspace_size(&s.par, &s.cfg, &bg, NULL);
    printf("#   workspace: front N=200 %lu B, N=400 %lu B; velocity N=400 %lu B\n", (unsigned long)b1, (unsigned long)b2, (unsigned long)bg);
    /* O(N): doubling N less than triples the bytes (the radial field's part is fixed) */
    /* linear growth: 200 more intervals add the front (200 nodes) and the profiles (2 x 4 x 200
       nodes) - well under 2 kB per interval; the grid of one region is (N+1)(N+2)/2 nodes */
    GFT_CHECK(b2 - b1 < 200u * 2048u, "front memory O(N): %lu -> %lu", (unsigned long)b1, (unsigned long)b2);
    GFT_CHECK(bg >= 401u * 402u / 2u * sizeof(gf__moc_wn), "velocity keeps one region's grid O(N^2)");
    {
        gft_failing_alloc f = {0, 1, 0};
        gf_allocator a;
        a.alloc_fn = gft_fail_alloc; a.free_fn = gft_fail_free; a.user = &f;
        s.cfg.outputs = GF_MOC_OUT_WALL;
        s.cfg.n = 20;
        GFT_CHECK(gf_moc_create(&s.par, &s.cfg, &a, &m) == GF_ENOMEM, "failing allocator");
        gf_moc_destroy(&m);
        f.fail_at = 0;
        GFT_CHECK(gf_moc_create(&s.par, &s.cfg, &a, &m) == GF_OK, "counting allocator");
        gf_moc_destroy(&m);
        GFT_CHECK(f.live == 0, "no leak");
    }
    s.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_EXACT_ERROR;
    gf_moc_workspace_size(&s.par, &s.cfg, &b1, NULL);
    buf = malloc(b1 + 1);
    GFT_CHECK(gf_moc_init(&s.par, &s.cfg, (char *)buf + 1, b1 - 1, &m) == GF_ETOOSMALL, "too small");
    GFT_CHECK(gf_moc_init(&s.par, &s.cfg, (char *)buf + 1, b1, &m) == GF_OK && m.max_rel_err_p > 0, "unaligned caller buffer: %s", m.why);
    GFT_CHECK(m.axis == NULL && m.mesh == NULL && m.n_axis == 0, "what is not asked for is not stored");
    free(buf);
}

/* the caller-supplied curve: the radial field's own beta-line gives the same march */
static void test_user_curve(void) {
    gf_moc a, b;
    moc_case s = scene_case(1, 30);
    gf_real th[31], r[31], x[31], y[31], p[31], psi[31], h[31], va[31], vb[31];
    gf_rsf_params par = gf_rsf_params_defaults();
    gf_rsf_config cfg;
    gf_rsf rsf;
    int i;
    double d = 0;
    s.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_VELOCITY;
    if (run(&s, &a) != GF_OK) return;
    memset(&cfg, 0, sizeof cfg);
    gf_rsf_create(&par, &cfg, NULL, &rsf);
    gf_rsf_beta_line(&rsf, 7.0, 30, 8, th, r);
    gf_rsf_velocity_h(&rsf, 31, th, 8, h);
    for (i = 0; i <= 30; i++) {
        gf_real vr, vx, vy, ta, tb;
        gf_rsf_point(&rsf, r[i], th[i], s.par.rho * s.par.g, &x[i], &y[i], &p[i], &psi[i]);
        if (i == 0) y[i] = 0;
        if (i == 30) psi[i] = a.psi_w;
        vr = h[i] / r[i]; vx = vr * cos(th[i]); vy = vr * sin(th[i]);
        ta = psi[i] - GF_PI / 4 - s.par.phi / 2; tb = psi[i] + GF_PI / 4 + s.par.phi / 2;
        va[i] = (vx * sin(tb) - vy * cos(tb)) / sin(tb - ta);
        vb[i] = (vy * cos(ta) - vx * sin(ta)) / sin(tb - ta);
    }
    s.cfg.init_x = x; s.cfg.init_y = y; s.cfg.init_p = p; s.cfg.init_psi = psi; s.cfg.init_va = va; s.cfg.init_vb = vb;
    s.cfg.regions = a.regions;
    if (run(&s, &b) != GF_OK) return;
    for (i = 0; i < a.n_wall; i++) d = fmax(d, fabs(a.wall[i].p - b.wall[i].p) / a.wall[i].p + fabs(a.wall[i].v_beta - b.wall[i].v_beta));
    GFT_CHECK(d < 1e-13, "same march from the same curve: %.2e", d);
    {   /* incompatible data: psi raised by 5 deg at the axis end (docs/design.md sec. 5,
           discontinuities): the axis region's characteristics overlap; the march reports where, not
           a wrong field */
        gf_real psi2[31];
        gf_moc c;
        gf_status st;
        for (i = 0; i <= 30; i++) psi2[i] = psi[i] + gf_rad(5.0) * (1 - th[i] / s.par.theta_w);
        s.cfg.init_psi = psi2;
        st = gf_moc_create(&s.par, &s.cfg, NULL, &c);
        GFT_CHECK(st == GF_EMESH && c.fail_region >= 1 && c.fail_row >= 1 && strstr(c.why, "cross"),
                  "incompatible curve: %s region %d row %d node %d: %s", gf_status_name(st), c.fail_region, c.fail_row, c.fail_node, c.why);
        gf_moc_destroy(&c);
        s.cfg.init_psi = psi;
    }
    /* a non-finite point is refused */
    gf_moc_destroy(&b);
    p[3] = (gf_real)NAN;
    GFT_CHECK(gf_moc_create(&s.par, &s.cfg, NULL, &b) == GF_EINVAL && strstr(b.why, "point 3"), "NaN on the curve: %s", b.why);
    gf_moc_destroy(&a);
    gf_moc_destroy(&b);
    gf_rsf_destroy(&rsf);
}

static void test_mesh_index(void) {
    gf_moc m;
    moc_case s = scene_case(1, 12);
    size_t i0, i1;
    int r, k, wi = 1;
    s.cfg.outputs = GF_MOC_OUT_MESH | GF_MOC_OUT_WALL;
    if (run(&s, &m) != GF_OK) return;
    GFT_CHECK(m.n_mesh == 13u + (size_t)m.regions * 78u, "mesh size");
    for (r = 1; r < m.regions; r++)
        for (k = 0; k <= 12; k++) {
            gf_moc_node_index(&m, r, 0, k, &i0);
            gf_moc_node_index(&m, r - 1, k, 12 - k, &i1);
            GFT_CHECK(i0 == i1, "row 0 of region %d = far side of region %d", r, r - 1);
        }
    /* wall regions (even, top start): boundary nodes (j, 0) are the wall profile */
    for (r = 0; r < m.regions; r += 2)
        for (k = 1; k <= 12; k++) {
            gf_moc_node_index(&m, r, k, 0, &i0);
            GFT_CHECK(m.mesh[i0].p == m.wall[wi].p && m.mesh[i0].x == m.wall[wi].x, "wall node %d", wi);
            wi++;
        }
    GFT_CHECK(gf_moc_node_index(&m, m.regions, 0, 0, &i0) == GF_EINVAL, "region out of range");
    GFT_CHECK(gf_moc_node_index(&m, 0, 3, 10, &i0) == GF_EINVAL, "node out of range");
    gf_moc_destroy(&m);
}

static int all_finite(const gf_moc *m) {
    int i;
    for (i = 0; i < m->n_wall; i++)
        if (!isfinite(m->wall[i].x) || !isfinite(m->wall[i].y) || !isfinite(m->wall[i].p) || !isfinite(m->wall[i].psi) ||
            !isfinite(m->wall[i].v_alpha) || !isfinite(m->wall[i].v_beta)) return 0;
    for (i = 0; i < m->n_axis; i++)
        if (!isfinite(m->axis[i].x) || !isfinite(m->axis[i].p) || !isfinite(m->axis[i].psi) || !isfinite(m->axis[i].v_alpha)) return 0;
    return isfinite(m->max_rel_err_p) && isfinite(m->max_abs_err_psi) && isfinite(m->max_rel_err_v);
}

/* every case of thesis Table 4.1 and extremes: finite output or a clear status */
static void test_robustness_sweep(void) {
    static const double t41[9][2] = {{23, 30}, {23, 20}, {23, 35}, {15, 30}, {15, 20}, {15, 35}, {30, 30}, {30, 20}, {30, 35}};
    static const double pw[3] = {11.5, 13, 14.5};
    static const double tw_x[] = {5, 10, 40, 50, 60}, phi_x[] = {20, 25, 40, 45}, fr_x[] = {0, 0.5, 0.9, 0.99};
    int i, j, q, ok = 0, failed = 0, nn[] = {2, 3, 5, 17};
    clock_t t0 = clock();
    for (i = 0; i < 9; i++)
        for (j = 0; j < 3; j++)
            for (q = 0; q < 2; q++) {
                gf_moc m;
                gf_status st;
                moc_case s = moc_case_defaults();
                s.par.theta_w = gf_rad(t41[i][0]); s.par.phi = gf_rad(t41[i][1]); s.par.phi_w = gf_rad(pw[j]);
                s.cfg.n = 24; s.cfg.start = q;
                s.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS | GF_MOC_OUT_VELOCITY | GF_MOC_OUT_EXACT_ERROR;
                st = gf_moc_create(&s.par, &s.cfg, NULL, &m);
                /* Table 4.1 cases are all regular hoppers: they must complete */
                GFT_CHECK(st == GF_OK && all_finite(&m), "Table 4.1 %g/%g/%g start %d: %s %s", t41[i][0], t41[i][1], pw[j], q, gf_status_name(st), m.why);
                /* top start, second order: measured 8.5e-5 .. 6.8e-3 over the table at N = 24
                   (phi = 20 deg the largest); 1e-2 flags a broken march. The outlet start is
                   not bounded: its error grows exponentially (sec. 4.9.1), up to 3 at 15/35/14.5 */
                if (st == GF_OK && q == 0) GFT_CHECK(m.max_rel_err_p < 1e-2, "Table 4.1 %g/%g/%g: err %.2e", t41[i][0], t41[i][1], pw[j], m.max_rel_err_p);
                gf_moc_destroy(&m);
            }
    for (i = 0; i < 5; i++)
        for (j = 0; j < 4; j++)
            for (q = 0; q < 4; q++) {
                int z;
                for (z = 0; z < 4; z++) {
                    gf_moc m;
                    gf_status st;
                    moc_case s = moc_case_defaults();
                    s.par.theta_w = gf_rad(tw_x[i]); s.par.phi = gf_rad(phi_x[j]); s.par.phi_w = fr_x[q] * s.par.phi;
                    s.cfg.n = nn[z]; s.cfg.start = z % 2;
                    s.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS | GF_MOC_OUT_VELOCITY;
                    st = gf_moc_create(&s.par, &s.cfg, NULL, &m);
                    if (st == GF_OK) {
                        ok++;
                        GFT_CHECK(all_finite(&m), "finite output %g/%g/%g n %d", tw_x[i], phi_x[j], fr_x[q], nn[z]);
                    } else {
                        failed++;
                        GFT_CHECK(m.why[0] != '\0' && st != GF_ENONFINITE, "clear status %g/%g/%g n %d: %s '%s'", tw_x[i], phi_x[j], fr_x[q], nn[z], gf_status_name(st), m.why);
                        GFT_CHECK(m.wall == NULL || m.n_wall == 0, "no partial output on failure");
                    }
                    gf_moc_destroy(&m);
                }
            }
    {   /* N from 2 to 2000 (front mode at 2000) */
        gf_moc m;
        moc_case s = scene_case(1, 2000);
        s.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS;
        GFT_CHECK(gf_moc_create(&s.par, &s.cfg, NULL, &m) == GF_OK && all_finite(&m), "N = 2000: %s", m.why);
        gf_moc_destroy(&m);
        s.cfg.n = 2;
        s.cfg.outputs = 31;
        GFT_CHECK(gf_moc_create(&s.par, &s.cfg, NULL, &m) == GF_OK && all_finite(&m), "N = 2 with everything: %s", m.why);
        gf_moc_destroy(&m);
    }
    printf("#   sweep: extremes %d completed, %d clear statuses; %.2f s\n", ok, failed, (double)(clock() - t0) / CLOCKS_PER_SEC);
}

/* Smooth data the march must follow: the radial field's own initial curve, whose exact solution is
   smooth wherever the radial field exists. Where the top-start problem amplifies the march's
   errors from region to region (narrow hoppers, phi_w near phi: docs/moc.md sec. 12) the N run's
   characteristics crossed (GF_EMESH at n 80 and 160 for the two scenes below, before the
   refinement); the march is then run on K times the nodes and its nested nodes are the outputs:
   they must equal the direct run on K n at every K-th profile entry, bit for bit. A seeded
   sample of the hoppers of the sweep that found it (theta_w 1-70, phi 10-50, phi_w < phi deg,
   each with a radial field; n 40): 36 have a field; with refinements up to 8 x the nodes 3
   stopped (theta_w 2.05 and 8.78 deg, and phi_w/phi 0.96 at phi 45); from the top up to
   K n = 1280 x 2 = 2560 intervals the two latter finish (K = 16); the narrow hopper theta_w
   2.05 deg (66 regions), whose crossing moves ~3 regions per doubling of the nodes (region 35
   at n 40, 41 at 160, 47 at 640, 53 at 2560, measured), would need ~2^9 x the nodes: the
   refinement stops after two doublings and the field is marched up from the outlet, where
   the errors do not grow as they do downward (docs/moc.md sec. 13): 4 x the nodes, 0.48%
   (measured). So all 36 finish, never GF_OK on a crossed mesh. A real crossing (the
   incompatible top curve of the switch scene as the caller's curve) is refused at once, with
   its reason. */
/* A refined run's error estimate (Richardson: the change of p along the wall and the axis from K/2
   to K times the nodes, / 3) against its true error there (the radial field, an exact solution):
   measured ratios true/estimate 0.86-1.22 over the 22 refined runs below (n 40 sample, the two
   scenes at n 80, make check's 300 draws at n 80); required within 1/2 .. 2. No estimate
   only where twice the nodes exceed the reserved front (K n <= 2560). */
static double est_lo = 1e30, est_hi = 0; /* the ratios seen */
static double prof_err(const gf_moc *m) { /* the true error of p on the wall and the axis */
    return m->max_rel_err_p_wall > m->max_rel_err_p_axis ? (double)m->max_rel_err_p_wall : (double)m->max_rel_err_p_axis;
}
static void est_check(const gf_moc *m) {
    if (m->est_rel_err_p == -1) {
        GFT_CHECK(2 * m->refine * m->n > 2560, "refine %d at n %d: no estimate", m->refine, m->n);
        return;
    }
    GFT_CHECK(m->est_rel_err_p > 0 && prof_err(m) <= 2 * m->est_rel_err_p && m->est_rel_err_p <= 2 * prof_err(m),
              "refine %d: estimated %g, true %g (wall and axis)", m->refine, (double)m->est_rel_err_p, prof_err(m));
    if (m->est_rel_err_p > 0) {
        double q = prof_err(m) / (double)m->est_rel_err_p;
        if (q < est_lo) est_lo = q;
        if (q > est_hi) est_hi = q;
    }
}

#define BIG_STOPS 2 /* measured: docs/moc.md sec. 13 (4 before the outlet fallback) */

/* Random hoppers (theta_w 1-70, phi 10-50, phi_w < phi deg, `draws` draws from `seed`) at n: each
   with a radial field finishes, or stops saying the march loses the smooth field; a stop only in
   the two kinds docs/moc.md sec. 12 measured (the narrowest hoppers, theta_w < 3.7 deg; phi_w
   within 1% of phi); every refined run's estimate checked. Counts into done/refined/stopped. */
static int smooth_outlet; /* runs of smooth_sample that the library finished from the outlet */
static void smooth_sample(unsigned long long seed, int draws, int n, int verbose, int *done, int *refined, int *stopped) {
    int i;
    for (i = 0; i < draws; i++) {
        double tw = 1 + 69 * gft_rand(&seed), ph = 10 + 40 * gft_rand(&seed), pw = ph * gft_rand(&seed);
        moc_case s = moc_case_defaults();
        gf_rsf_params rp = gf_rsf_params_defaults();
        gf_rsf r;
        gf_moc m;
        gf_status st;
        rp.theta_w = gf_rad(tw); rp.phi = gf_rad(ph); rp.phi_w = gf_rad(pw);
        st = gf_rsf_create(&rp, NULL, NULL, &r);
        gf_rsf_destroy(&r);
        if (st != GF_OK) continue;
        s.par.theta_w = rp.theta_w; s.par.phi = rp.phi; s.par.phi_w = rp.phi_w;
        s.cfg.n = n;
        s.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS | GF_MOC_OUT_EXACT_ERROR;
        st = gf_moc_create(&s.par, &s.cfg, NULL, &m);
        if (st == GF_OK) {
            int up = m.cfg.start == GF_MOC_START_OUTLET;
            (*done)++;
            *refined += m.refine > 1;
            smooth_outlet += up;
            GFT_CHECK(!up || (m.refine > 1 && m.est_rel_err_p >= 0 && m.est_rel_err_p <= 1e-2),
                      "from the outlet: refine %d, estimate %g <= 1e-2", m.refine, (double)m.est_rel_err_p);
            if (m.refine > 1) {
                if (verbose)
                    printf("#   finishes with %d x the nodes%s: theta_w %.4f phi %.4f phi_w %.4f, max rel err p %.3g (wall "
                           "%.3g, axis %.3g, estimated %.3g)\n", m.refine, up ? " from the outlet" : "", tw, ph, pw,
                           (double)m.max_rel_err_p, (double)m.max_rel_err_p_wall, (double)m.max_rel_err_p_axis,
                           (double)m.est_rel_err_p);
                est_check(&m);
            } else
                GFT_CHECK(m.est_rel_err_p == -1, "no estimate without refinement: %g", (double)m.est_rel_err_p);
        } else {
            (*stopped)++;
            GFT_CHECK(strstr(m.why, "loses the smooth radial field") != NULL, "theta_w %.4f phi %.4f phi_w %.4f: %s (%s)",
                      tw, ph, pw, gf_status_name(st), m.why);
            GFT_CHECK(tw < 3.7 || pw > 0.99 * ph, "a stop of a measured kind: theta_w %.4f phi %.4f phi_w %.4f: %s", tw, ph,
                      pw, m.why);
            GFT_CHECK(verbose != 1, "the test's own sample finishes (its narrowest hopper from the outlet): theta_w %.4f, "
                      "%d x: %s", tw, m.refine, m.why);
            printf("#   stops: theta_w %.4f phi %.4f phi_w %.4f: %s\n", tw, ph, pw, m.why);
        }
        gf_moc_destroy(&m);
    }
}

static void test_smooth_data_refined(void) {
    static const double sc[2][3] = {{9.5359, 22.9654, 24.0587}, {19.2775, 44.7421, 45.339}};
    unsigned long long seed = 20260;
    int i, done = 0, refined = 0, stopped = 0;
    /* the 300-draw sweep: make check's -O2 pass only (the same code as the 40-draw sample on
       more scenes; ~85 CPU s) */
    const char *tier = getenv("GF_TEST_TIER"), *pass = getenv("GF_TEST_PASS");
    int big = tier && strcmp(tier, "check") == 0 && !(pass && strcmp(pass, "san") == 0) && !GFT_IS_FLOAT;
    for (i = 0; i < 2; i++) {
        moc_case s = moc_case_defaults();
        gf_moc m, f;
        gf_status st;
        s.par.theta_w = gf_rad(sc[i][0]); s.par.phi_w = gf_rad(sc[i][1]); s.par.phi = gf_rad(sc[i][2]);
        s.cfg.n = 80;
        s.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS | GF_MOC_OUT_EXACT_ERROR;
        st = gf_moc_create(&s.par, &s.cfg, NULL, &m);
        GFT_CHECK(st == GF_OK && m.refine > 1, "%g/%g/%g n 80: %s (%s), refine %d", sc[i][0], sc[i][1], sc[i][2],
                  gf_status_name(st), m.why, m.refine);
        if (st == GF_OK) {
            int k, same = 1;
            s.cfg.n = 80 * m.refine;
            GFT_CHECK(gf_moc_create(&s.par, &s.cfg, NULL, &f) == GF_OK && f.refine == 1, "direct n %d: %s", s.cfg.n, f.why);
            for (k = 0; k < m.n_wall && (size_t)k * (size_t)m.refine < (size_t)f.n_wall; k++) {
                const gf_moc_node *a = &m.wall[k], *b = &f.wall[k * m.refine];
                if (a->x != b->x || a->y != b->y || a->p != b->p || a->psi != b->psi) same = 0;
            }
            GFT_CHECK(same && m.n_wall == 80 * ((m.regions + 1) / 2) + 1, "nested wall profile of the refined run: %d entries",
                      m.n_wall);
            printf("#   %g/%g/%g n 80: refined x%d (%lu nodes), max rel err p %.3g (wall %.3g, axis %.3g, estimated %.3g), "
                   "the wall profile = n %d's nested entries\n", sc[i][0], sc[i][1], sc[i][2], m.refine, (unsigned long)m.nodes,
                   (double)m.max_rel_err_p, (double)m.max_rel_err_p_wall, (double)m.max_rel_err_p_axis,
                   (double)m.est_rel_err_p, s.cfg.n);
            est_check(&m);
            gf_moc_destroy(&f);
        }
        gf_moc_destroy(&m);
    }
    smooth_sample(seed, 40, 40, 1, &done, &refined, &stopped);
    printf("#   seeded sample: %d finished (%d of them refined, %d from the outlet), %d stop with the reason; true/estimated "
           "error (wall, axis) %.3g .. %.3g\n", done, refined, smooth_outlet, stopped, est_lo, est_hi);
    /* the narrowest (theta_w 2.05 deg, 66 regions) crosses from the top at every K; up from the
       outlet it finishes on 4 x the nodes (0.48%, measured) */
    GFT_CHECK(done + stopped == 36 && stopped == 0 && smooth_outlet == 1, "%d of %d stop, %d from the outlet", stopped,
              done + stopped, smooth_outlet);
    {   /* the same narrowest hopper with the velocity asked for: marched up, its velocity diverges
           (docs/moc.md sec. 13; at n 80 and 320 the outlet start's velocity is off by 570 and 38 x),
           so the top start's stop is returned, saying why, not an outlet march's velocity */
        moc_case v = moc_case_defaults();
        gf_moc m;
        gf_status st;
        v.par.theta_w = gf_rad(2.0513); v.par.phi = gf_rad(13.3398); v.par.phi_w = gf_rad(6.32);
        v.cfg.n = 40;
        v.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_VELOCITY;
        st = gf_moc_create(&v.par, &v.cfg, NULL, &m);
        GFT_CHECK(st == GF_EMESH && strstr(m.why, "with velocity") && strstr(m.why, "loses the smooth radial field") &&
                  m.cfg.start == GF_MOC_START_TOP, "with the velocity: %s (%s)", gf_status_name(st), m.why);
        gf_moc_destroy(&m);
    }
    if (big) { /* make check (o2 pass): 300 draws at n 80 */
        done = refined = stopped = 0;
        smooth_outlet = 0;
        smooth_sample(12345, 300, 80, getenv("GFT_VERBOSE") ? 2 : 0, &done, &refined, &stopped);
        printf("#   300 draws at n 80: %d with a field, %d finished (%d of them refined, %d from the outlet), %d stop with the "
               "reason; true/estimated error (wall, axis) %.3g .. %.3g (both samples)\n", done + stopped, done, refined,
               smooth_outlet, stopped, est_lo, est_hi);
        GFT_CHECK(stopped <= BIG_STOPS, "%d of %d stop (measured %d)", stopped, done + stopped, BIG_STOPS);
    }
    {   /* a real crossing: the switch scene's incompatible top curve as the caller's curve */
        gf_moc_disc_params dp = gf_moc_disc_params_defaults();
        gf_moc_config dc;
        gf_real x[41], y[41], p[41], psi[41];
        moc_case s = moc_case_defaults();
        gf_moc m;
        gf_status st;
        memset(&dc, 0, sizeof dc);
        dc.n = 40;
        GFT_CHECK(gf_moc_disc_top_curve(&dp, &dc, x, y, p, psi, NULL) == GF_OK, "top curve");
        s.cfg.n = 40;
        s.cfg.regions = 2; /* region 0 is the switch scene's "+" field; the crossing is in region 1 */
        s.cfg.init_x = x; s.cfg.init_y = y; s.cfg.init_p = p; s.cfg.init_psi = psi;
        st = gf_moc_create(&s.par, &s.cfg, NULL, &m);
        GFT_CHECK(st == GF_EMESH && strstr(m.why, "incompatible"), "caller's incompatible curve: %s (%s)", gf_status_name(st), m.why);
        gf_moc_destroy(&m);
    }
}

int main(void) {
    (void)gft_rand;
    GFT_RUN(test_defaults_and_validation);
    GFT_RUN(test_node_solvers);
    GFT_RUN(test_exactness_case1);
    GFT_RUN(test_exactness_case2);
    GFT_RUN(test_outlet_vs_top);
    GFT_RUN(test_boundaries);
    GFT_RUN(test_velocity_orders);
    GFT_RUN(test_solvers_agree);
    GFT_RUN(test_richardson);
    GFT_RUN(test_memory);
    GFT_RUN(test_user_curve);
    GFT_RUN(test_mesh_index);
    GFT_RUN(test_robustness_sweep);
    GFT_RUN(test_smooth_data_refined);
    return gft_summary("test_moc");
}
