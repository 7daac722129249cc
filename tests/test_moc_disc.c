/* Stress discontinuities (thesis sec. 4.8, 4.9.2-4.9.3; docs/design.md sec. 5 "Discontinuities"):
   the incompatible top curve, jump conditions at every discontinuity node, psi_A -> 0, the
   convergence of the wall point D, the trends of sec. 4.9.3, the Table 4.1 sweep (N 20, 40 here;
   N 80, 160 in tests/check_disc_sweep.sh), bad input, and the printed partial derivatives
   (4.95)-(4.98) against finite differences. */
#ifndef GFT_SHARED_IMPL /* tests/run_job.sh links the implementation built once */
#define GRANFLOW_IMPLEMENTATION
#endif
#include "../granflow_moc.h"
#include "gf_test.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>
#include "moc_cases.h"

static disc_case scene(double tw, double phi, double phiw, double psi_a, int n) {
    disc_case s = disc_case_defaults();
    s.par.base.theta_w = gf_rad(tw);
    s.par.base.phi = gf_rad(phi);
    s.par.base.phi_w = gf_rad(phiw);
    s.par.psi_a = gf_rad(psi_a);
    s.cfg.n = n;
    return s;
}

/* wall normal pressure (compression positive) of a profile entry, (4.73) with the wall normal */
static double wall_pn(const gf_moc_disc *d, const gf_moc_node *o) {
    gf_real snn = 0;
    gf_moc_disc_tractions(o->p, o->psi, d->par.base.phi, d->par.base.theta_w + GF_PI / 2, &snn, NULL);
    return -snn;
}

/* the wall profile at height x (linear between entries; -1 outside) */
static double wall_at(const gf_moc_disc *d, double x) {
    int i;
    for (i = 1; i < d->n_wall; i++)
        if (d->wall[i].x <= x && d->wall[i - 1].x >= x && d->wall[i - 1].x > d->wall[i].x) {
            double t = (x - d->wall[i].x) / (d->wall[i - 1].x - d->wall[i].x);
            return wall_pn(d, &d->wall[i]) * (1 - t) + wall_pn(d, &d->wall[i - 1]) * t;
        }
    return -1;
}

/* the first wall corner D: its "+" then "-" wall entries (equal x) */
static int wall_corner(const gf_moc_disc *d, double *above, double *below) {
    int i;
    for (i = 1; i < d->n_wall; i++)
        if (d->wall[i].x == d->wall[i - 1].x && d->wall[i].y == d->wall[i - 1].y) {
            *above = wall_pn(d, &d->wall[i - 1]);
            *below = wall_pn(d, &d->wall[i]);
            return 1;
        }
    return 0;
}

static void test_top_curve_radial(void) {
    /* psi_A = 0: the integrated (4.54)/(4.12) curve is the radial beta-line (4.55) with
       p = r rho g gamma / sin phi (4.56); two independent quadratures (RK4 with 32 steps per gap
       here, Simpson with 64 panels per gap in granflow.h): both ~1e-13, tolerance 1e-10 */
    disc_case s = scene(23, 30, 11.5, 0, 20);
    gf_real x[21], y[21], p[21], psi[21], th[21], r[21];
    gf_rsf rsf;
    gf_rsf_params par = gf_rsf_params_defaults();
    char why[128];
    int i;
    GFT_CHECK(gf_moc_disc_top_curve(&s.par, &s.cfg, x, y, p, psi, why) == GF_OK, "top curve: %s", why);
    GFT_CHECK(gf_rsf_create(&par, NULL, NULL, &rsf) == GF_OK, "rsf");
    GFT_CHECK(gf_rsf_beta_line(&rsf, 7.0, 20, 64, th, r) == GF_OK, "beta line");
    for (i = 0; i <= 20; i++) {
        gf_real xe, ye, pe, psie;
        gf_rsf_point(&rsf, r[i], th[i], 1800 * 9.81, &xe, &ye, &pe, &psie);
        GFT_REL(x[i], xe, 1e-10, "x");
        GFT_NEAR(y[i], ye, 1e-10 * r[i], "y");
        GFT_REL(p[i], pe, 1e-10, "p");
        GFT_NEAR(psi[i], psie, 1e-12, "psi");
    }
    /* psi_A != 0: psi(A) = psi_A, psi(B) = psi_w exactly, p(A) = p_RSF(A) */
    s = scene(23, 30, 11.5, 5, 20);
    GFT_CHECK(gf_moc_disc_top_curve(&s.par, &s.cfg, x, y, p, psi, why) == GF_OK, "top curve: %s", why);
    GFT_NEAR(psi[0], gf_rad(5.0), 1e-15, "psi(A)");
    {
        gf_real pw = 0, pe = 0, xe, ye, psie;
        gf_wall_psi(s.par.base.theta_w, s.par.base.phi, s.par.base.phi_w, 1, &pw);
        GFT_NEAR(psi[20], pw, 1e-15, "psi(B)");
        gf_rsf_point(&rsf, 7.0, 0.0, 1800 * 9.81, &xe, &ye, &pe, &psie);
        GFT_REL(p[0], pe, 1e-15, "p(A)");
    }
    gf_rsf_destroy(&rsf);
}

static void test_psi_a_zero_is_the_plain_march(void) {
    disc_case s = scene(23, 30, 11.5, 0, 20);
    moc_case ps = moc_case_defaults();
    gf_moc_disc d;
    gf_moc moc;
    int i;
    ps.cfg.n = 20;
    ps.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS;
    GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_OK, "psi_A = 0: %s", d.why);
    GFT_CHECK(gf_moc_create(&ps.par, &ps.cfg, NULL, &moc) == GF_OK, "plain: %s", moc.why);
    GFT_CHECK(d.n_disc == 0 && d.n_wall == moc.n_wall && d.n_axis == moc.n_axis, "n_disc %d wall %d/%d axis %d/%d",
              d.n_disc, d.n_wall, moc.n_wall, d.n_axis, moc.n_axis);
    /* same march, top curves from two quadratures (1e-13): 1e-9 */
    for (i = 0; i < d.n_wall && i < moc.n_wall; i++) GFT_REL(d.wall[i].p, moc.wall[i].p, 1e-9, "wall p");
    for (i = 0; i < d.n_axis && i < moc.n_axis; i++) GFT_REL(d.axis[i].p, moc.axis[i].p, 1e-9, "axis p");
    gf_moc_destroy(&moc);
    gf_moc_disc_destroy(&d);
}

static void test_jump_conditions(void) {
    /* (4.75): sigma_nn and sigma_nt continuous at every discontinuity node to 1e-10 relative,
       from stresses built independently (gf_stress_from_pqpsi, gf_stress_traction); Mohr-Coulomb
       (2.7) on both sides. Case 1, psi_A = 5 deg, N = 40 and a steep narrow case. */
    double cases[2][3] = {{23, 30, 11.5}, {15, 20, 14.5}};
    int c, i;
    for (c = 0; c < 2; c++) {
        disc_case s = scene(cases[c][0], cases[c][1], cases[c][2], 5, 40);
        gf_moc_disc d;
        double worst_t = 0, worst_f = 0;
        gf_status st = gf_moc_disc_create(&s.par, &s.cfg, NULL, &d);
        GFT_CHECK(st == GF_OK, "create: %s %s", gf_status_name(st), d.why);
        GFT_CHECK(d.n_disc > 100 && d.n_corners >= 3, "%d nodes, %d corners", d.n_disc, d.n_corners);
        for (i = 0; i < d.n_disc; i++) {
            const gf_moc_disc_node *q = &d.disc[i];
            gf_real sp[3], sm[3], nnp, ntp, nnm, ntm, sphi = GF_SIN(s.par.base.phi), sc;
            gf_stress_from_pqpsi(q->p_plus, q->p_plus * sphi, q->psi_plus, sp);
            gf_stress_from_pqpsi(q->p_minus, q->p_minus * sphi, q->psi_minus, sm);
            gf_stress_traction(sp, q->eta, &nnp, &ntp);
            gf_stress_traction(sm, q->eta, &nnm, &ntm);
            sc = fabs(nnp);
            if (fabs(nnp - nnm) / sc > worst_t) worst_t = fabs(nnp - nnm) / sc;
            if (fabs(ntp - ntm) / sc > worst_t) worst_t = fabs(ntp - ntm) / sc;
            if (fabs(gf_mc_yield(sp, s.par.base.phi)) / q->p_plus > worst_f) worst_f = fabs(gf_mc_yield(sp, s.par.base.phi)) / q->p_plus;
            if (fabs(gf_mc_yield(sm, s.par.base.phi)) / q->p_minus > worst_f) worst_f = fabs(gf_mc_yield(sm, s.par.base.phi)) / q->p_minus;
            /* a real jump: not the trivial root psi- = psi+ */
            GFT_CHECK(fabs(q->psi_plus - q->psi_minus) > 1e-4, "node %d: trivial root", i);
        }
        { /* the beta-type discontinuities pass psi- + eps = pi/2 (tan of (4.91)/(4.92) infinite, the
             thesis's (4.101)-(4.104) branch): direction vectors take both sides without a switch */
            int above = 0, below = 0;
            double eps = GF_PI / 4 + 0.5 * (double)s.par.base.phi;
            for (i = 0; i < d.n_disc; i++)
                if (d.disc[i].type == GF_MOC_DISC_BETA) {
                    if (d.disc[i].psi_minus + eps > GF_PI / 2) above++;
                    else below++;
                }
            printf("#   beta-type nodes with psi- + eps above / below pi/2: %d / %d\n", above, below);
            GFT_CHECK(above > 0 && below > 0, "the psi- + eps = pi/2 branch is crossed: %d / %d", above, below);
        }
        printf("#   case %g/%g/%g: %d discontinuity nodes, %d corners, traction mismatch %.2g, yield %.2g\n",
               cases[c][0], cases[c][1], cases[c][2], d.n_disc, d.n_corners, worst_t, worst_f);
        GFT_CHECK(worst_t <= 1e-10, "traction mismatch %.3g", worst_t);
        GFT_CHECK(worst_f <= 1e-12, "yield %.3g", worst_f);
        /* corners alternate: A (axis), D (wall), E (axis), ... and the types alpha, beta, ... */
        for (i = 0; i < d.n_corners; i++) {
            int on_axis = d.corner[i].y == 0;
            GFT_CHECK(on_axis == (i % 2 == 0), "corner %d at (%g, %g)", i, d.corner[i].x, d.corner[i].y);
            GFT_CHECK(d.corner[i].type == (i % 2 == 0 ? GF_MOC_DISC_ALPHA : GF_MOC_DISC_BETA), "type");
            if (i) GFT_CHECK(d.corner[i].x < d.corner[i - 1].x, "corners go down");
        }
        GFT_CHECK(sqrt(d.corner[d.n_corners - 1].x * d.corner[d.n_corners - 1].x +
                       d.corner[d.n_corners - 1].y * d.corner[d.n_corners - 1].y) < s.par.base.r_out,
                  "tracked down to the outlet");
        gf_moc_disc_destroy(&d);
    }
}

static void test_design_reference(void) {
    /* docs/design.md sec. 5: case 1, psi_A = 5 deg: AD inside ABC meets the wall at D between B and
       C; wall normal pressure drops by ~20% at D (p ratio ~0.89 applied twice) */
    disc_case s = scene(23, 30, 11.5, 5, 40);
    gf_moc_disc d;
    moc_case ps = moc_case_defaults();
    gf_moc top;
    double above = 0, below = 0, rD, rB, rC;
    GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_OK, "%s", d.why);
    /* C: the last wall node of region 0 of the plain march */
    ps.cfg.n = 40;
    ps.cfg.regions = 1;
    ps.cfg.outputs = GF_MOC_OUT_WALL;
    GFT_CHECK(gf_moc_create(&ps.par, &ps.cfg, NULL, &top) == GF_OK, "plain");
    rD = sqrt(d.corner[1].x * d.corner[1].x + d.corner[1].y * d.corner[1].y);
    rB = sqrt(top.wall[0].x * top.wall[0].x + top.wall[0].y * top.wall[0].y);
    rC = sqrt(top.wall[top.n_wall - 1].x * top.wall[top.n_wall - 1].x + top.wall[top.n_wall - 1].y * top.wall[top.n_wall - 1].y);
    GFT_CHECK(rD < rB && rD > rC, "D at r %g, B %g, C %g", rD, rB, rC);
    GFT_CHECK(wall_corner(&d, &above, &below), "wall corner in the profile");
    printf("#   D at (%.4f, %.4f) m, r_D %.4f between C %.4f and B %.4f; wall sigma_nn %.0f -> %.0f Pa (x %.3f); "
           "p ratios %.4f (AD) %.4f (DE)\n", d.corner[1].x, d.corner[1].y, rD, rC, rB, above, below, below / above,
           d.disc[d.strips[0].disc0 + d.strips[0].ndisc - 1].p_minus / d.disc[d.strips[0].disc0 + d.strips[0].ndisc - 1].p_plus,
           d.corner[1].p_minus / d.corner[1].p_plus);
    GFT_CHECK(below / above > 0.75 && below / above < 0.85, "drop at D %.3f, DESIGN ~0.8", below / above);
    GFT_CHECK(fabs(d.corner[1].p_minus / d.corner[1].p_plus - 0.89) < 0.01, "DE ratio %.4f", d.corner[1].p_minus / d.corner[1].p_plus);
    gf_moc_destroy(&top);
    gf_moc_disc_destroy(&d);
}

static void test_psi_a_to_zero(void) {
    /* the jump -> 0 linearly in psi_A and the wall pressure -> the continuous field's */
    double psis[4] = {4, 2, 1, 0.5}, jump[4], dev[4];
    double hx[5] = {6.5, 5.5, 4.5, 3.5, 2.5};
    disc_case s0 = scene(23, 30, 11.5, 0, 40);
    gf_moc_disc d0;
    int k, j;
    GFT_CHECK(gf_moc_disc_create(&s0.par, &s0.cfg, NULL, &d0) == GF_OK, "%s", d0.why);
    for (k = 0; k < 4; k++) {
        disc_case s = scene(23, 30, 11.5, psis[k], 40);
        gf_moc_disc d;
        gf_status st = gf_moc_disc_create(&s.par, &s.cfg, NULL, &d);
        GFT_CHECK(st == GF_OK, "psi_A %g: %s", psis[k], d.why);
        jump[k] = fabs(d.corner[0].p_minus / d.corner[0].p_plus - 1);
        dev[k] = 0;
        for (j = 0; j < 5; j++) {
            double a = wall_at(&d, hx[j]), b = wall_at(&d0, hx[j]);
            if (fabs(a - b) / b > dev[k]) dev[k] = fabs(a - b) / b;
        }
        printf("#   psi_A %.2f deg: jump at A |p-/p+ - 1| = %.3g, wall sigma_nn vs continuous (5 heights) %.3g\n",
               psis[k], jump[k], dev[k]);
        if (k) {
            GFT_CHECK(jump[k] < 0.6 * jump[k - 1], "jump %g after %g", jump[k], jump[k - 1]);
            GFT_CHECK(dev[k] < 0.75 * dev[k - 1], "deviation %g after %g", dev[k], dev[k - 1]);
        }
        gf_moc_disc_destroy(&d);
    }
    GFT_CHECK(dev[3] < 0.02, "psi_A 0.5 deg: %g", dev[3]);
    gf_moc_disc_destroy(&d0);
}

/* A vanishing incompatibility: the discontinuity tends to a characteristic, where the chord from
   P_I meets it at an angle that goes to zero with the jump (intersecting them is then
   ill-conditioned: case 1 at n 160 with psi_A = 0.001 deg stopped with GF_ENOCONV at a
   discontinuity node of strip 0). The tracker must run down to psi_A = 1e-6 deg, tractions
   continuous to 1e-10, and the jump at the wall point D be linear in psi_A: it is
   e(h) + c psi_A, e(h) = O(h^2) the mismatch of the two discrete fields ("+" interpolated in
   the region ABC, "-" marched in strip 0) that remains when psi_A -> 0 (measured: 1.72e-5 rad at
   n 80, 4.07e-6 at n 160: order 2.1), so the slopes between successive psi_A agree (1e-4
   relative here, the jump being 1e-8 of psi_A at 1e-6 deg). */
static void test_weak_discontinuity(void) {
    static const double psis[4] = {1e-4, 1e-5, 1e-6, 1e-3};
    double j[3], slope[2];
    int k;
    for (k = 0; k < 4; k++) {
        disc_case s = scene(23, 30, 11.5, psis[k], k < 3 ? 80 : 160);
        gf_moc_disc d;
        gf_status st = gf_moc_disc_create(&s.par, &s.cfg, NULL, &d);
        GFT_CHECK(st == GF_OK, "psi_A %g deg, n %d: %s (%s)", psis[k], s.cfg.n, gf_status_name(st), d.why);
        if (st == GF_OK) {
            GFT_CHECK(d.max_rel_traction < 1e-10 && d.n_corners > 2, "psi_A %g deg: traction %g, %d corners", psis[k],
                      (double)d.max_rel_traction, d.n_corners);
            if (k < 3) j[k] = (double)(d.corner[1].psi_minus - d.corner[1].psi_plus);
            printf("#   psi_A %g deg, n %d: %d strips, %d discontinuity nodes (%.1f Newton iterations each), traction %.2g, "
                   "jump at D psi- - psi+ = %.6e rad\n", psis[k], s.cfg.n, d.n_strips, d.n_disc,
                   (double)d.disc_iterations / d.n_disc, (double)d.max_rel_traction,
                   (double)(d.corner[1].psi_minus - d.corner[1].psi_plus));
        } else if (k < 3)
            j[k] = 0;
        gf_moc_disc_destroy(&d);
    }
    slope[0] = (j[0] - j[1]) / (double)gf_rad(psis[0] - psis[1]);
    slope[1] = (j[1] - j[2]) / (double)gf_rad(psis[1] - psis[2]);
    printf("#   n 80: d(jump at D)/d psi_A %.6f, %.6f (1e-4..1e-5, 1e-5..1e-6 deg); jump as psi_A -> 0: %.4g rad\n", slope[0],
           slope[1], j[2] - slope[1] * (double)gf_rad(psis[2]));
    GFT_CHECK(slope[0] > 1 && fabs(slope[0] - slope[1]) < 1e-4 * slope[1], "slopes %.8g %.8g", slope[0], slope[1]);
}

static void test_position_converges(void) {
    /* the wall point D as N doubles (case 1, psi_A = 5 deg): successive differences must fall at
       least like order 1.5 (ratio 2.8); measured ~5 and ~7 (order 2.3-2.8, DESIGN: 2nd order) */
    int ns[4] = {20, 40, 80, 160}, k;
    double xd[4], yd[4];
    for (k = 0; k < 4; k++) {
        disc_case s = scene(23, 30, 11.5, 5, ns[k]);
        gf_moc_disc d;
        GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_OK, "N %d: %s", ns[k], d.why);
        xd[k] = d.n_corners > 1 ? d.corner[1].x : 0;
        yd[k] = d.n_corners > 1 ? d.corner[1].y : 0;
        gf_moc_disc_destroy(&d);
    }
    for (k = 0; k + 2 < 4; k++) {
        double d1 = hypot(xd[k] - xd[k + 1], yd[k] - yd[k + 1]), d2 = hypot(xd[k + 1] - xd[k + 2], yd[k + 1] - yd[k + 2]);
        printf("#   D: N %d -> %d moves %.3g m, %d -> %d %.3g m: observed order %.2f\n", ns[k], ns[k + 1], d1,
               ns[k + 1], ns[k + 2], d2, log(d1 / d2) / log(2.0));
        GFT_CHECK(d1 / d2 > 2.8, "ratio %.3g", d1 / d2);
    }
}

static void test_trends(void) {
    /* sec. 4.9.3 at N = 40: wall sigma_nn at the height x = 6 m (above every D) and the jump at D */
    double tw[3] = {15, 23, 30}, ph[3] = {20, 30, 35}, pw[3] = {11.5, 13, 14.5};
    double v[3], jmp[3];
    int k;
    for (k = 0; k < 3; k++) { /* theta_w up: sigma_nn up, jump up */
        disc_case s = scene(tw[k], 30, 11.5, 5, 40);
        gf_moc_disc d;
        double a = 0, b = 0;
        GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_OK, "%s", d.why);
        v[k] = wall_at(&d, 6.0);
        GFT_CHECK(wall_corner(&d, &a, &b), "corner");
        jmp[k] = a - b;
        printf("#   theta_w %g: wall sigma_nn(x = 6 m) %.0f Pa, jump at D %.0f Pa\n", tw[k], v[k], jmp[k]);
        if (k) GFT_CHECK(v[k] > v[k - 1] && jmp[k] > jmp[k - 1], "theta_w trend");
        gf_moc_disc_destroy(&d);
    }
    for (k = 0; k < 3; k++) { /* phi up: sigma_nn down (smaller phi raises it) */
        disc_case s = scene(23, ph[k], 11.5, 5, 40);
        gf_moc_disc d;
        GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_OK, "%s", d.why);
        v[k] = wall_at(&d, 6.0);
        printf("#   phi %g: wall sigma_nn(x = 6 m) %.0f Pa\n", ph[k], v[k]);
        if (k) GFT_CHECK(v[k] < v[k - 1], "phi trend");
        gf_moc_disc_destroy(&d);
    }
    for (k = 0; k < 3; k++) { /* phi_w up: sigma_nn down */
        disc_case s = scene(23, 30, pw[k], 5, 40);
        gf_moc_disc d;
        GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_OK, "%s", d.why);
        v[k] = wall_at(&d, 6.0);
        printf("#   phi_w %g: wall sigma_nn(x = 6 m) %.0f Pa\n", pw[k], v[k]);
        if (k) GFT_CHECK(v[k] < v[k - 1], "phi_w trend");
        gf_moc_disc_destroy(&d);
    }
}

static int finite_node(const gf_moc_node *o) {
    return isfinite(o->x) && isfinite(o->y) && isfinite(o->p) && isfinite(o->psi) && o->p > 0;
}

static void test_sweep_small(void) {
    /* Table 4.1 x N in {20, 40}: every case tracks to the outlet, nothing non-finite
       (N 80 and 160: tests/check_disc_sweep.sh, outside the sanitizer passes) */
    double tw[3] = {23, 15, 30}, ph[3] = {30, 20, 35}, pw[3] = {11.5, 13, 14.5};
    int ns[2] = {20, 40}, q, a, b, c, i, ok = 0, all = 0;
    for (q = 0; q < 2; q++)
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                for (c = 0; c < 3; c++) {
                    disc_case s = scene(tw[a], ph[b], pw[c], 5, ns[q]);
                    gf_moc_disc d;
                    gf_status st = gf_moc_disc_create(&s.par, &s.cfg, NULL, &d);
                    int good = st == GF_OK;
                    all++;
                    for (i = 0; good && i < d.n_disc; i++)
                        good = isfinite(d.disc[i].x) && isfinite(d.disc[i].y) && isfinite(d.disc[i].eta) &&
                               d.disc[i].p_plus > 0 && d.disc[i].p_minus > 0 && isfinite(d.disc[i].psi_minus);
                    for (i = 0; good && i < d.n_wall; i++) good = finite_node(&d.wall[i]);
                    for (i = 0; good && i < d.n_axis; i++) good = finite_node(&d.axis[i]);
                    for (i = 0; good && (size_t)i < d.n_strip_nodes; i++) good = finite_node(&d.strip_nodes[i]);
                    GFT_CHECK(good, "N %d, %g/%g/%g: %s %s", ns[q], tw[a], ph[b], pw[c], gf_status_name(st), d.why);
                    ok += good;
                    gf_moc_disc_destroy(&d);
                }
    printf("#   sweep: %d of %d cases tracked to the outlet\n", ok, all);
}

static void test_bad_input(void) {
    disc_case s = scene(23, 30, 11.5, -2, 20);
    gf_moc_disc d;
    gft_failing_alloc fa;
    gf_allocator al;
    size_t bytes = 0;
    char buf[64];
    GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_EUNSUPPORTED && strstr(d.why, "fan"), "psi_A < 0: %s", d.why);
    gf_moc_disc_destroy(&d);
    s = scene(23, 30, 35, 5, 20);
    GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_ENOSOLUTION, "phi_w > phi: %s", d.why);
    gf_moc_disc_destroy(&d);
    s = scene(23, 30, 11.5, 50, 20);
    GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_EINVAL, "psi_A 50 deg: %s", d.why);
    gf_moc_disc_destroy(&d);
    GFT_CHECK(gf_moc_disc_create(NULL, NULL, NULL, &d) == GF_EINVAL, "NULL par");
    s = scene(23, 30, 11.5, 5, 20);
    GFT_CHECK(gf_moc_disc_workspace_size(&s.par, &s.cfg, &bytes, NULL) == GF_OK && bytes > 0, "size");
    GFT_CHECK(gf_moc_disc_init(&s.par, &s.cfg, buf, sizeof buf, &d) == GF_ETOOSMALL, "too small");
    memset(&fa, 0, sizeof fa);
    fa.fail_at = 1;
    al.alloc_fn = gft_fail_alloc;
    al.free_fn = gft_fail_free;
    al.user = &fa;
    GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, &al, &d) == GF_ENOMEM && fa.live == 0, "ENOMEM");
    gf_moc_disc_destroy(&d);
    fa.fail_at = 0;
    GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, &al, &d) == GF_OK, "with allocator");
    gf_moc_disc_destroy(&d);
    GFT_CHECK(fa.live == 0, "leak");
}

/* (4.88) F1 and (4.83) p- with psi+ and p+ held fixed, (4.85) x */
static double F1(double psip, double psim, double eta, double sphi) {
    return sin(2 * psip - 2 * eta) - sin(2 * psim - 2 * eta) + sphi * sin(2 * psim - 2 * psip);
}
static double pminus(double pp, double psip, double psim, double eta) {
    return pp * sin(2 * psip - 2 * eta) / sin(2 * psim - 2 * eta);
}
static double x485(double xp, double yp, double xd, double yd, double psim, double eta, double eps) {
    double ta = tan(psim - eps), tz = tan(eta + GF_PI / 2);
    return (xp * ta - xd * tz + yd - yp) / (ta - tz);
}

static void test_printed_jacobians(void) {
    /* (4.95), (4.96), dp-/d eta, dp-/d psi-, dx/d eta, dx/d psi- of sec. 4.8.1 against central
       differences (h = 1e-6: truncation ~1e-12, rounding ~1e-10): they hold WITH psi+, p+ FIXED.
       The tracker's residual interpolates psi+, p+ at the moving point, so its Jacobian has the
       extra terms dF/d psi+ * d psi+/d(eta, psi-) that the printed formulas drop; dF1/d psi+ is
       not small (checked below), hence the finite-difference Jacobian of the full residual. */
    double sphi = 0.5, eps = GF_PI / 4 + GF_PI / 12, h = 1e-6;
    unsigned long long seed = 7;
    int t;
    for (t = 0; t < 50; t++) {
        double psip = 0.1 + 0.4 * gft_rand(&seed), psim = psip - 0.05 - 0.1 * gft_rand(&seed);
        double eta = 0.5 * (psip + psim) + 0.5 * acos(sphi * cos(psip - psim)) + 0.05 * (gft_rand(&seed) - 0.5);
        double pp = 1e5, xp = 5, yp = 1, xd = 5.2, yd = 0.8, z = eta + GF_PI / 2, c2, s2;
        double fe = (F1(psip, psim, eta + h, sphi) - F1(psip, psim, eta - h, sphi)) / (2 * h);
        double fm = (F1(psip, psim + h, eta, sphi) - F1(psip, psim - h, eta, sphi)) / (2 * h);
        double fpl = (F1(psip + h, psim, eta, sphi) - F1(psip - h, psim, eta, sphi)) / (2 * h);
        double pe = (pminus(pp, psip, psim, eta + h) - pminus(pp, psip, psim, eta - h)) / (2 * h);
        double pm = (pminus(pp, psip, psim + h, eta) - pminus(pp, psip, psim - h, eta)) / (2 * h);
        double xe = (x485(xp, yp, xd, yd, psim, eta + h, eps) - x485(xp, yp, xd, yd, psim, eta - h, eps)) / (2 * h);
        double xm = (x485(xp, yp, xd, yd, psim + h, eta, eps) - x485(xp, yp, xd, yd, psim - h, eta, eps)) / (2 * h);
        double ta = tan(psim - eps), tz = tan(z);
        s2 = sin(2 * psim - 2 * eta);
        c2 = cos(2 * psim - 2 * eta);
        GFT_NEAR(fe, 2 * (cos(2 * psim - 2 * eta) - cos(2 * psip - 2 * eta)), 1e-8, "(4.95)");
        GFT_NEAR(fm, 2 * (sphi * cos(2 * psip - 2 * psim) - cos(2 * psim - 2 * eta)), 1e-8, "(4.96)");
        GFT_REL(pe, 2 * pp * sin(2 * psip - 2 * psim) / (s2 * s2), 1e-7, "dp-/d eta");
        GFT_REL(pm, -2 * pp * c2 * sin(2 * psip - 2 * eta) / (s2 * s2), 1e-7, "dp-/d psi-");
        /* d zeta = d eta: sec^2 zeta */
        GFT_REL(xe, (1 + tz * tz) * ((xp - xd) * ta + yd - yp) / ((ta - tz) * (ta - tz)), 1e-6, "dx/d eta");
        GFT_REL(xm, (1 + ta * ta) * ((xd - xp) * tz - yd + yp) / ((ta - tz) * (ta - tz)), 1e-6, "dx/d psi-");
        GFT_CHECK(fabs(fpl) > 0.3 * fabs(fm), "dF1/d psi+ = %g vs dF1/d psi- = %g: not negligible", fpl, fm);
    }
}

static void vxy(const gf_moc_disc *d, const gf_moc_node *o, double *vx, double *vy) {
    double eps = GF_PI / 4 + 0.5 * (double)d->par.base.phi;
    *vx = (double)o->v_alpha * cos((double)o->psi - eps) + (double)o->v_beta * cos((double)o->psi + eps);
    *vy = (double)o->v_alpha * sin((double)o->psi - eps) + (double)o->v_beta * sin((double)o->psi + eps);
}

static void test_velocity(void) {
    /* sec. 4.8.2: velocity continuous across the discontinuities, strip by strip. (a) psi_A = 0:
       the plain march's velocity (same top curve, (4.72) by two Simpson codes: 1e-8); (b) psi_A 5:
       finite everywhere, material moves down (v_x < 0), zero normal velocity (4.57)/(4.58) at
       every wall and axis node to 1e-12 (closed-form boundary solver), and the axis speed times
       x stays within 20% of the radial field's 1 (v_r = -1/r on the axis, (4.72) with C = -1) */
    disc_case s = scene(23, 30, 11.5, 0, 20);
    moc_case ps = moc_case_defaults();
    gf_moc_disc d;
    gf_moc moc;
    size_t q;
    int i, bad = 0;
    double vn = 0, worst_axis = 0;
    s.cfg.outputs = GF_MOC_OUT_VELOCITY;
    ps.cfg.n = 20;
    ps.cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS | GF_MOC_OUT_VELOCITY;
    GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_OK, "psi_A 0: %s", d.why);
    GFT_CHECK(gf_moc_create(&ps.par, &ps.cfg, NULL, &moc) == GF_OK, "plain: %s", moc.why);
    for (i = 0; i < d.n_wall && i < moc.n_wall; i++) {
        GFT_REL(d.wall[i].v_alpha, moc.wall[i].v_alpha, 1e-8, "wall v_alpha");
        GFT_REL(d.wall[i].v_beta, moc.wall[i].v_beta, 1e-8, "wall v_beta");
    }
    gf_moc_destroy(&moc);
    gf_moc_disc_destroy(&d);
    s = scene(23, 30, 11.5, 5, 40);
    s.cfg.outputs = GF_MOC_OUT_VELOCITY;
    GFT_CHECK(gf_moc_disc_create(&s.par, &s.cfg, NULL, &d) == GF_OK, "psi_A 5: %s", d.why);
    for (q = 0; q < d.n_strip_nodes; q++) {
        double vx, vy;
        vxy(&d, &d.strip_nodes[q], &vx, &vy);
        if (!(isfinite(vx) && isfinite(vy) && vx < 0)) bad++;
    }
    for (i = 0; i < d.n_wall; i++) {
        double vx, vy, t = (double)d.par.base.theta_w;
        vxy(&d, &d.wall[i], &vx, &vy);
        if (fabs(vy * cos(t) - vx * sin(t)) / hypot(vx, vy) > vn) vn = fabs(vy * cos(t) - vx * sin(t)) / hypot(vx, vy);
    }
    for (i = 0; i < d.n_axis; i++) {
        double vx, vy;
        vxy(&d, &d.axis[i], &vx, &vy);
        if (fabs(vy) / hypot(vx, vy) > vn) vn = fabs(vy) / hypot(vx, vy);
        if (fabs(-vx * (double)d.axis[i].x - 1) > worst_axis) worst_axis = fabs(-vx * (double)d.axis[i].x - 1);
    }
    printf("#   velocity: %lu strip nodes, %d not finite or not downward; max |v_n|/|v| on wall and axis %.2g; "
           "axis |v_x| x deviates from 1 by <= %.3f\n", (unsigned long)d.n_strip_nodes, bad, vn, worst_axis);
    GFT_CHECK(bad == 0, "%d bad velocities", bad);
    GFT_CHECK(vn < 1e-12, "normal velocity %.3g", vn);
    GFT_CHECK(worst_axis < 0.2, "axis speed %.3g", worst_axis);
    gf_moc_disc_destroy(&d);
}

/* The half-step run: a wide hopper with phi > 40 deg (seed 19's hopper 13 of
   build/hopper_study --sweep) stopped in strip 2 (GF_ENOCONV at a discontinuity node) with the
   standard step along the discontinuities; run again at half the step it finishes, tractions
   continuous, d.cfg.step_ratio saying so. A caller's explicit step_ratio is kept (the same scene
   at step_ratio 1 stops, with its reason), and a run that finishes with the default step keeps
   it (case 1: step_ratio 1). */
static void test_half_step_retry(void) {
    disc_case s = scene(44.441416452744555, 43.367845412957735, 34.193883181452968, 2.6351148698607605, 40), c1 = scene(23, 30, 11.5, 5, 40);
    gf_moc_disc d;
    gf_status st = gf_moc_disc_create(&s.par, &s.cfg, NULL, &d);
    GFT_CHECK(st == GF_OK && d.cfg.step_ratio == 0.5 && d.max_rel_traction < 1e-10, "default step: %s (%s), step_ratio %g, traction %g",
              gf_status_name(st), d.why, (double)d.cfg.step_ratio, (double)d.max_rel_traction);
    printf("#   44.44/43.37/34.19, psi_A 2.635 deg: %s at step_ratio %g, %d strips, traction %.2g\n", gf_status_name(st),
           (double)d.cfg.step_ratio, d.n_strips, (double)d.max_rel_traction);
    gf_moc_disc_destroy(&d);
    s.cfg.step_ratio = 1;
    st = gf_moc_disc_create(&s.par, &s.cfg, NULL, &d);
    GFT_CHECK(st == GF_ENOCONV && d.cfg.step_ratio == 1 && d.why[0] && d.fail_strip == 2, "explicit step_ratio 1: %s (%s), strip %d",
              gf_status_name(st), d.why, d.fail_strip);
    printf("#   the same at step_ratio 1: %s (%s)\n", gf_status_name(st), d.why);
    gf_moc_disc_destroy(&d);
    st = gf_moc_disc_create(&c1.par, &c1.cfg, NULL, &d);
    GFT_CHECK(st == GF_OK && d.cfg.step_ratio == 1, "case 1: %s, step_ratio %g", gf_status_name(st), (double)d.cfg.step_ratio);
    gf_moc_disc_destroy(&d);
}

/* The twice-the-step run: seed 19's hopper 12 of build/hopper_study --sweep (theta_w 12.27,
   phi 43.71, phi_w 22.31, psi_A 1.995 deg), a narrow hopper where the discontinuity reflects 18
   times: its jump decays (|psi+ - psi-| at the wall corners 1.375, 0.780, ... 0.028 deg) below
   the mismatch of the two discrete fields and changes sign, and the standard step stopped with
   GF_ENOCONV in strip 17 (half the step is not tried: the stop is not in the first four strips).
   With the default step it is now run again at twice the step and finishes, tractions
   continuous, wall profile down to r_out. Its wall point D agrees with the failed standard run's
   (kept: every strip before the failure) to 1e-4 relative (measured 7e-6); an explicit
   step_ratio 1 is kept and stops as before. ~1.5 CPU s. */
static void test_double_step_retry(void) {
    disc_case s = scene(12.267978568800739, 43.705741856086725, 22.312360155332943, 1.995044253843121, 40);
    gf_moc_disc d;
    double xd = 0, rw = 1e9;
    gf_status st = gf_moc_disc_create(&s.par, &s.cfg, NULL, &d);
    GFT_CHECK(st == GF_OK && d.cfg.step_ratio == 2 && d.max_rel_traction < 1e-10, "default step: %s (%s), step_ratio %g, traction %g",
              gf_status_name(st), d.why, (double)d.cfg.step_ratio, (double)d.max_rel_traction);
    if (st == GF_OK && d.n_corners > 1 && d.n_wall > 0) {
        xd = (double)d.corner[1].x;
        rw = hypot((double)d.wall[d.n_wall - 1].x, (double)d.wall[d.n_wall - 1].y);
    }
    GFT_CHECK(rw <= (double)d.par.base.r_out, "wall profile ends at r %g (r_out %g)", rw, (double)d.par.base.r_out);
    printf("#   12.27/43.71/22.31, psi_A 1.995 deg: %s at step_ratio %g, %d strips, traction %.2g, x_D %.6f\n", gf_status_name(st),
           (double)d.cfg.step_ratio, d.n_strips, (double)d.max_rel_traction, xd);
    gf_moc_disc_destroy(&d);
    s.cfg.step_ratio = 1;
    st = gf_moc_disc_create(&s.par, &s.cfg, NULL, &d);
    GFT_CHECK(st == GF_ENOCONV && d.cfg.step_ratio == 1 && d.why[0] && d.fail_strip == 17, "explicit step_ratio 1: %s (%s), strip %d",
              gf_status_name(st), d.why, d.fail_strip);
    GFT_CHECK(d.n_corners > 1 && fabs((double)d.corner[1].x - xd) < 1e-4 * xd, "D at x %.9g (step 1) vs %.9g (step 2)",
              d.n_corners > 1 ? (double)d.corner[1].x : 0.0, xd);
    printf("#   the same at step_ratio 1: %s (%s)\n", gf_status_name(st), d.why);
    gf_moc_disc_destroy(&d);
}

/* The one stop of the held-out sweeps (seed 8's hopper 99 of build/hopper_study --sweep 100
   --seed 8 --n 40: theta_w 42.94, phi 43.35, phi_w 37.89, psi_A 5.68 deg): at n 40 the plain march
   of region ABC (the smooth field above the discontinuity) crosses in region 0 before the first
   discontinuity node. In a caller's buffer (gf_moc_disc_init) the status says where and that it
   is that march, not a second discontinuity (GF_EMESH, the why naming region ABC and n);
   gf_moc_disc_create runs the scene again on 2n, which reaches the outlet with the tractions
   continuous, d.n = 80, the same bits as a run asked for at n 80 (x_D, strips, nodes). */
static void test_region_abc_crossing(void) {
    disc_case s = scene(42.935302601364434, 43.352488194068833, 37.886057246377568, 5.6763485611892017, 40);
    gf_moc_disc d, d80;
    size_t bytes = 0;
    void *buf;
    gf_status st = gf_moc_disc_workspace_size(&s.par, &s.cfg, &bytes, NULL);
    buf = st == GF_OK ? malloc(bytes) : NULL;
    st = buf ? gf_moc_disc_init(&s.par, &s.cfg, buf, bytes, &d) : GF_ENOMEM;
    GFT_CHECK(st == GF_EMESH && strstr(d.why, "region ABC, a smooth field") && strstr(d.why, "at n 40"),
              "init, n 40: %s (%s)", gf_status_name(st), d.why);
    printf("#   42.94/43.35/37.89, psi_A 5.68 deg, n 40 in a caller's buffer: %s (%s)\n", gf_status_name(st), d.why);
    free(buf);
    st = gf_moc_disc_create(&s.par, &s.cfg, NULL, &d);
    GFT_CHECK(st == GF_OK && d.n == 80 && d.max_rel_traction < 1e-10, "create, n 40: %s (%s), n %d, traction %g",
              gf_status_name(st), d.why, d.n, (double)d.max_rel_traction);
    s.cfg.n = 80;
    if (gf_moc_disc_create(&s.par, &s.cfg, NULL, &d80) == GF_OK && st == GF_OK && d.n_corners > 1 && d80.n_corners > 1)
        GFT_CHECK(d.corner[1].x == d80.corner[1].x && d.n_strips == d80.n_strips && d.n_disc == d80.n_disc,
                  "the 2n run = a run at n 80: x_D %.17g / %.17g, strips %d / %d", (double)d.corner[1].x,
                  (double)d80.corner[1].x, d.n_strips, d80.n_strips);
    else
        GFT_CHECK(0, "n 80: %s", d80.why);
    gf_moc_disc_destroy(&d80);
    gf_moc_disc_destroy(&d);
}

int main(void) {
    GFT_RUN(test_top_curve_radial);
    GFT_RUN(test_psi_a_zero_is_the_plain_march);
    GFT_RUN(test_jump_conditions);
    GFT_RUN(test_design_reference);
    GFT_RUN(test_psi_a_to_zero);
    GFT_RUN(test_weak_discontinuity);
    GFT_RUN(test_position_converges);
    GFT_RUN(test_trends);
    GFT_RUN(test_sweep_small);
    GFT_RUN(test_bad_input);
    GFT_RUN(test_printed_jacobians);
    GFT_RUN(test_velocity);
    GFT_RUN(test_half_step_retry);
    GFT_RUN(test_double_step_retry);
    GFT_RUN(test_region_abc_crossing);
    return gft_summary("test_moc_disc");
}
