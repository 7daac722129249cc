/* The bin-hopper transition scene (docs/design.md sec. 5 "Discontinuities", last
   bullet): the jump across the transition plane (closed form, checked here from the Cartesian
   components with gf_moc_disc_tractions), the axis ratio (1 + sin phi)/(1 - sin phi), the
   tracked beta-type corner discontinuity of the thesis case from the wall corner L_N (its
   starting slope against an independent root of the jump conditions, traction continuity and
   yield at every discontinuity node, convergence of the point E where it meets the axis), the
   Cauchy march and the plain march below it in the compatible verification scene (theta_w 5,
   phi 30, phi_w 0 deg), refinement, ask-then-fill, bad input.
   gf-test-float: the float build runs the same checks at float resolution (TOL_* below); the
   convergence studies (differences below float resolution), the tracker beyond n 40 and the
   velocity (DESIGN: needs double) are visible skips there. */
#ifndef GFT_SHARED_IMPL /* tests/run_job.sh links the implementation built once */
#define GRANFLOW_IMPLEMENTATION
#endif
#include "../granflow_moc.h"
#include "gf_test.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "moc_cases.h"

/* Tolerances. Double: the 1e-10 for the jump conditions (4.75), rounding level for
   closed forms. Float: tractions of magnitude p built from angles rounded to ~eps (sigma_nt ~ p
   sin phi 2 d psi): 32 eps relative; closed forms and yield 16 eps; node positions against the
   wall line 64 eps; exact identities of double constants 4 eps. */
#define TOL_JUMP GFT_TOL(1e-10, 32 * GFT_EPS_FLOAT)
#define TOL_ROUND GFT_TOL(1e-12, 16 * GFT_EPS_FLOAT)
#define TOL_EXACT GFT_TOL(1e-15, 4 * GFT_EPS_FLOAT)
#define TOL_POS GFT_TOL(1e-9, 64 * GFT_EPS_FLOAT)
/* psi of profile entries interpolated in a cell at a corner: the bilinear local coordinates come
   from a Newton solve that stops at float resolution (measured up to 4.7e-6 rad, ~40 eps) */
#define TOL_INTERP GFT_TOL(1e-12, 256 * GFT_EPS_FLOAT)

/* the compatible verification scene: the corner can carry psi_w, 6 regions run at n 20 */
static trans_case verification(int n) {
    trans_case s = trans_case_defaults();
    s.par.base.theta_w = gf_rad(5.0);
    s.par.base.phi_w = 0.0;
    s.par.phi_wb = 0.0;
    s.par.shear = GF_MOC_TRANS_COMPATIBLE;
    s.cfg.n = n;
    return s;
}

/* (4.75) across the plane (normal +x, eta = 0) and yield on both sides; tolerance 1e-10
   relative (docs/design.md sec. 7, level 4), the closed form gives ~1e-16. */
static void check_plane(const gf_moc_trans *t) {
    int i;
    double phi = (double)t->par.base.phi, sp = sin(phi);
    for (i = 0; i <= t->n; i++) {
        const gf_moc_disc_node *o = &t->plane[i];
        gf_real nnp, ntp, nnm, ntm;
        double sxx, syy, sxy, f;
        gf_moc_disc_tractions(o->p_plus, o->psi_plus, (gf_real)phi, 0, &nnp, &ntp);
        gf_moc_disc_tractions(o->p_minus, o->psi_minus, (gf_real)phi, 0, &nnm, &ntm);
        GFT_REL(nnm, nnp, TOL_JUMP, "sigma_nn continuous");
        GFT_NEAR(ntm, ntp, TOL_JUMP * fabs((double)nnp), "sigma_nt continuous");
        /* the "+" traction is Janssen's: sigma_xx = -sigma_v, sigma_xy = tau_w y / b */
        GFT_REL(nnp, -t->sigma_v, TOL_ROUND, "sigma_xx = -sigma_v");
        GFT_NEAR(-ntp, (double)(t->tau_w * o->y / t->b), TOL_JUMP * (double)t->sigma_v, "sigma_xy = tau_w y/b");
        /* yield (2.7) from the Cartesian components of each side */
        sxx = -(double)o->p_minus + (double)o->p_minus * sp * cos(2 * (double)o->psi_minus);
        syy = -(double)o->p_minus - (double)o->p_minus * sp * cos(2 * (double)o->psi_minus);
        sxy = (double)o->p_minus * sp * sin(2 * (double)o->psi_minus);
        f = sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy) + 0.5 * (sxx + syy) * sp;
        GFT_NEAR(f / (double)o->p_minus, 0, TOL_ROUND, "yield below");
        GFT_CHECK(o->p_minus > o->p_plus, "passive p- %g > active p+ %g", (double)o->p_minus, (double)o->p_plus);
        GFT_CHECK(fabs((double)o->psi_minus) < (double)GF_PI / 4 && (double)o->psi_plus > (double)GF_PI / 4,
                  "branches: psi- %g in (-pi/4, pi/4), psi+ %g > pi/4", (double)o->psi_minus, (double)o->psi_plus);
        GFT_CHECK(o->eta == 0 && o->x == t->par.x_t, "plane point %d: eta %g, x %g", i, (double)o->eta, (double)o->x);
    }
    GFT_CHECK((double)t->max_rel_traction < TOL_JUMP && (double)t->max_yield < TOL_JUMP, "reported mismatch %g, yield %g",
              (double)t->max_rel_traction, (double)t->max_yield);
}

/* Refinement: nested nodes (node (j, k) of n and (2j, 2k) of 2n are the same point in the
   limit, docs/design.md sec. 5): the last wall node of the first region below (its wall corner),
   the middle wall node, and the axis end of beta-line N, n = 20, 40, 80, 160. The scheme is
   second order (docs/design.md sec. 5): accept an observed order >= 1.8 on the last triple. */
static double order(const double *v) {
    return log(fabs(v[1] - v[2]) / fabs(v[2] - v[3])) / log(2.0);
}

/* The tangential/normal traction ratio mismatch of two yield states on a plane of normal eta
   (4.73)/(4.74) with p factored out: zero where a jump between psi_p and psi_m is possible. */
static double jump_g(double psi_p, double psi_m, double eta, double sp) {
    return sin(2 * (psi_p - eta)) * (-1 + sp * cos(2 * (psi_m - eta))) -
           sin(2 * (psi_m - eta)) * (-1 + sp * cos(2 * (psi_p - eta)));
}

/* (4.75) from the Cartesian components of both sides of a node (normal (cos eta, sin eta)):
   the relative mismatch of (sigma_nn, sigma_nt), and |f|/p (2.7) of both sides. Independent of
   gf_moc_disc_tractions and of the closed forms in the library. */
static void node_jump(const gf_moc_disc_node *o, double phi, double *trac, double *yield) {
    double sp = sin(phi), nx = cos((double)o->eta), ny = sin((double)o->eta), nn[2], nt[2];
    int i;
    *yield = 0;
    for (i = 0; i < 2; i++) {
        double p = i ? (double)o->p_minus : (double)o->p_plus, ps = i ? (double)o->psi_minus : (double)o->psi_plus;
        double sxx = -p + p * sp * cos(2 * ps), syy = -p - p * sp * cos(2 * ps), sxy = p * sp * sin(2 * ps);
        double tx = sxx * nx + sxy * ny, ty = sxy * nx + syy * ny;
        double f = fabs(sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy) + 0.5 * (sxx + syy) * sp) / p;
        nn[i] = tx * nx + ty * ny;
        nt[i] = -tx * ny + ty * nx;
        if (f > *yield) *yield = f;
    }
    *trac = fmax(fabs(nn[0] - nn[1]), fabs(nt[0] - nt[1])) / fmax(fabs(nn[0]), fabs(nn[1]));
}

static void test_plane_jump_case1(void) {
    trans_case s = trans_case_defaults();
    gf_moc_trans t;
    gf_status st = gf_moc_trans_create(&s.par, &s.cfg, NULL, &t);
    double sp = sin((double)s.par.base.phi), b = 7 * tan((double)gf_rad(23.0)), z, sv, lo = (double)gf_rad(-40.0), hi = (double)gf_rad(-1.0);
    double pw = (double)gf_rad(23.0) + 0.5 * ((double)gf_rad(11.5) + asin(sin((double)gf_rad(11.5)) / sp));
    int i;
    /* the thesis case: the corner discontinuity is tracked */
    GFT_CHECK(st == GF_OK && t.have_track && !t.have_below, "case 1: %s (%s)", gf_status_name(st), t.why);
    GFT_CHECK(t.plane != NULL, "plane data");
    if (!t.plane) return;
    check_plane(&t);
    /* exact: p-/p+ = (1 + sin phi)/(1 - sin phi) = 3 at phi 30 deg, psi+ = pi/2, psi- = 0 */
    GFT_REL(t.plane[0].p_minus / t.plane[0].p_plus, (1 + sp) / (1 - sp), TOL_ROUND, "axis ratio");
    GFT_REL(t.plane[0].p_minus / t.plane[0].p_plus, 3.0, TOL_ROUND, "axis ratio = 3 at phi 30");
    GFT_NEAR(t.plane[0].psi_plus, GF_PI / 2, TOL_EXACT, "psi+ = pi/2 on the axis");
    GFT_NEAR(t.plane[0].psi_minus, 0, TOL_EXACT, "psi- = 0 on the axis");
    /* Janssen, independently: z = mu K h / b */
    z = tan((double)gf_rad(11.5)) * (1 - sp) / (1 + sp) * 10 / b;
    sv = 1800 * 9.81 * b / (tan((double)gf_rad(11.5)) * (1 - sp) / (1 + sp)) * (1 - exp(-z));
    GFT_REL(t.sigma_v, sv, TOL_ROUND, "Janssen sigma_v");
    GFT_REL((double)t.plane[0].p_plus * (1 + sp), sv, TOL_ROUND, "active on the axis: sigma_v = p+ (1 + sin phi)");
    GFT_NEAR(t.psi_w, pw, TOL_ROUND, "psi_w (4.36)");
    /* the corner: psi- ~ 1.95 deg against psi_w = 40.5 deg; the starting slope of the corner
       discontinuity is the root of the jump conditions in (-40, -1) deg, found here by bisection
       (the library uses the closed form (4.94)); agreement to 1e-12 rad (bisection to 1e-15) */
    GFT_NEAR(gf_deg(t.corner_psi_minus), 1.949, 5e-3, "corner psi- (printed to 4 digits)");
    GFT_CHECK(jump_g((double)t.corner_psi_minus, pw, lo, sp) * jump_g((double)t.corner_psi_minus, pw, hi, sp) < 0,
              "a root in (-40, -1) deg");
    for (i = 0; i < 200 && hi - lo > 1e-15; i++) {
        double m = 0.5 * (lo + hi);
        if (jump_g((double)t.corner_psi_minus, pw, lo, sp) * jump_g((double)t.corner_psi_minus, pw, m, sp) <= 0) hi = m;
        else lo = m;
    }
    GFT_NEAR(t.corner_eta, 0.5 * (lo + hi), TOL_ROUND, "corner eta = root of the jump conditions");
    GFT_NEAR(gf_deg(t.corner_eta), -12.27, 5e-3, "corner eta -12.27 deg");
    if (t.have_track && t.track.n_corners > 1) {
        const gf_moc_disc_node *c0 = &t.track.corner[0], *c1 = &t.track.corner[1];
        GFT_NEAR(c0->eta, t.corner_eta, TOL_EXACT, "tracked corner starts at the (4.94) slope");
        GFT_CHECK(c0->x == t.par.x_t && fabs((double)c0->y - b) < TOL_POS * b && c0->type == GF_MOC_DISC_BETA,
                  "corner L_N, beta type: (%g, %g) type %d", (double)c0->x, (double)c0->y, c0->type);
        GFT_NEAR(c0->psi_minus, pw, TOL_ROUND, "corner '-' state psi_w");
        GFT_NEAR(c0->psi_plus, t.corner_psi_minus, TOL_EXACT, "corner '+' state = the plane's passive state");
        /* it reaches the axis (E) below the plane, above beta-line N's axis end, and reflects */
        GFT_CHECK(c1->y == 0 && c1->type == GF_MOC_DISC_ALPHA && c1->x < t.par.x_t && c1->x > t.axis[t.n].x,
                  "E on the axis between the plane and beta-line N: (%g, %g), beta-line N at x %g", (double)c1->x,
                  (double)c1->y, (double)t.axis[t.n].x);
    }
    gf_moc_trans_destroy(&t);
    gf_moc_trans_destroy(&t); /* twice is safe */
}

/* Every discontinuity node of the transition scene (plane and tracked): (4.75)
   continuous to 1e-10 relative and yield on both sides (1e-12: the states are built on the
   yield surface, rounding ~1e-16); fields finite, inside the hopper; wall psi = psi_w and
   axis psi = 0 below the corner; the Cauchy nodes above the corner discontinuity on its "+" side. */
static void check_tracked(const gf_moc_trans *t, const char *name) {
    const gf_moc_disc *d = &t->track;
    double phi = (double)t->par.base.phi, worst_t = 0, worst_y = 0, tw = tan((double)t->par.base.theta_w);
    size_t i;
    int k, bad = 0, n_above = 0;
    for (k = 0; k <= t->n; k++) {
        double tr, yi;
        node_jump(&t->plane[k], phi, &tr, &yi);
        worst_t = fmax(worst_t, tr);
        worst_y = fmax(worst_y, yi);
    }
    for (k = 0; k < d->n_disc; k++) {
        double tr, yi;
        const gf_moc_disc_node *o = &d->disc[k];
        node_jump(o, phi, &tr, &yi);
        worst_t = fmax(worst_t, tr);
        worst_y = fmax(worst_y, yi);
        if (!(GF_ISFINITE(o->x) && GF_ISFINITE(o->p_minus) && o->p_minus > 0 && o->p_plus > 0 && o->x <= t->par.x_t &&
              o->y >= 0 && (double)o->y <= (double)o->x * tw * (1 + TOL_POS)))
            bad++;
    }
    GFT_CHECK(worst_t < TOL_JUMP && worst_y < TOL_ROUND, "%s: %d + %d discontinuity nodes: traction mismatch %.3g, yield %.3g",
              name, t->n + 1, d->n_disc, worst_t, worst_y);
    GFT_CHECK((double)t->max_rel_traction < TOL_JUMP && (double)t->max_yield < TOL_ROUND, "%s: reported %g %g", name,
              (double)t->max_rel_traction, (double)t->max_yield);
    GFT_CHECK(bad == 0, "%s: %d discontinuity nodes not finite or outside the hopper", name, bad);
    for (i = 0, bad = 0; i < d->n_strip_nodes; i++) {
        const gf_moc_node *v = &d->strip_nodes[i];
        if (!(GF_ISFINITE(v->x) && GF_ISFINITE(v->y) && GF_ISFINITE(v->p) && GF_ISFINITE(v->psi) && v->p > 0 &&
              v->x > 0 && (double)v->y >= -TOL_POS * (double)v->x && (double)v->y <= (double)v->x * tw * (1 + TOL_POS)))
            bad++;
    }
    GFT_CHECK(bad == 0 && d->n_strip_nodes > 0, "%s: %d of %lu strip nodes not finite or outside", name, bad,
              (unsigned long)d->n_strip_nodes);
    /* entry 0: the corner's "+" (plane) state; the "+" entries of later wall corners are
       interpolated on the wall edge of a strip, psi_w to rounding */
    for (k = 1, bad = 0; k < d->n_wall; k++)
        if (fabs((double)(d->wall[k].psi - t->psi_w)) > TOL_INTERP) bad++;
    GFT_CHECK(bad == 0 && fabs((double)(d->wall[0].psi - t->corner_psi_minus)) < TOL_EXACT, "%s: %d wall entries off psi_w", name, bad);
    for (k = 0, bad = 0; k < d->n_axis; k++)
        if (fabs((double)d->axis[k].y) > TOL_ROUND || fabs((double)d->axis[k].psi) > TOL_INTERP) bad++;
    GFT_CHECK(bad == 0, "%s: %d axis entries off the axis or psi != 0", name, bad);
    for (k = 1, bad = 0; k < d->n_wall; k++) bad += d->wall[k].x > d->wall[k - 1].x;
    for (k = 1; k < d->n_axis; k++) bad += d->axis[k].x > d->axis[k - 1].x;
    GFT_CHECK(bad == 0, "%s: profiles in order of decreasing height", name);
    for (i = 0; i < t->n_cauchy; i++) n_above += gf_moc_trans_above_corner(t, t->cauchy[i].x, t->cauchy[i].y);
    GFT_CHECK(n_above > t->n && (size_t)n_above < t->n_cauchy, "%s: %d of %lu Cauchy nodes above the corner discontinuity",
              name, n_above, (unsigned long)t->n_cauchy);
    GFT_CHECK((double)d->corner[d->n_corners - 1].x < (double)t->par.base.r_out * 1.0001, "%s: tracked down to r_out", name);
}

static void test_tracked_case1(void) {
    int n;
    for (n = 10; n <= 40; n *= 2) {
        trans_case s = trans_case_defaults();
        gf_moc_trans t;
        gf_status st;
        char name[32];
        s.cfg.n = n;
        st = gf_moc_trans_create(&s.par, &s.cfg, NULL, &t);
        snprintf(name, sizeof name, "case 1, n %d", n);
        GFT_CHECK(st == GF_OK && t.have_track, "%s: %s %s", name, gf_status_name(st), t.why);
        if (st == GF_OK) check_tracked(&t, name);
        if (n == 40)
            printf("# case 1 n 40: %d plane + %d tracked discontinuity nodes, %d corners (E at x %.9g m), traction "
                   "mismatch %.2g, yield %.2g\n", t.n + 1, t.track.n_disc, t.track.n_corners, (double)t.track.corner[1].x,
                   (double)t.max_rel_traction, (double)t.max_yield);
        gf_moc_trans_destroy(&t);
    }
}

/* The corner discontinuity's axis point E (and the next wall point F) converge as n grows:
   n = 20, 40, 80, 160 (the steps along a discontinuity follow the plane spacing b/n). Measured:
   E differences 1.02e-6, 1.8e-7, 3.5e-8 m (order 2.5, 2.4); F order ~1.4-1.5 (the strip's
   first-order corner start). Accept order >= 2 for E and >= 1 for F on the last triple, and
   |E(160) - E(80)| < 1e-7 m. */
static void test_corner_convergence(void) {
    double e[4], f[4];
    int i, n = 20;
    if (GFT_IS_FLOAT) GFT_SKIP("float: the tracker's finite-difference Newton is tuned for double (n 80 ends in GF_ESINGULAR)");
    for (i = 0; i < 4; i++, n *= 2) {
        trans_case s = trans_case_defaults();
        gf_moc_trans t;
        gf_status st;
        s.cfg.n = n;
        st = gf_moc_trans_create(&s.par, &s.cfg, NULL, &t);
        GFT_CHECK(st == GF_OK && t.track.n_corners > 2, "n %d: %s %s", n, gf_status_name(st), t.why);
        if (st != GF_OK || t.track.n_corners <= 2) { gf_moc_trans_destroy(&t); return; }
        e[i] = (double)t.track.corner[1].x;
        f[i] = (double)t.track.corner[2].x;
        gf_moc_trans_destroy(&t);
    }
    printf("# corner discontinuity meets the axis at E: x %.12g %.12g %.12g %.12g m (n 20..160), orders %.3g %.3g;"
           " next wall point F order %.3g\n", e[0], e[1], e[2], e[3], log(fabs(e[0] - e[1]) / fabs(e[1] - e[2])) / log(2.0),
           order(e), order(f));
    GFT_CHECK(order(e) >= 2 && order(f) >= 1 && fabs(e[3] - e[2]) < 1e-7, "orders E %g, F %g; |dE| %g", order(e), order(f),
              fabs(e[3] - e[2]));
}

/* Table 4.1 (theta_w 15/23/30, phi 20/30/35, phi_w 11.5/13/14.5 deg) x n 20: the transition
   scene with the Janssen plane data is tracked to r_out in all 27 cases. theta_w 30, phi 20,
   phi_w 14.5 (psi_w 60.8 deg > eps = 55 deg: the "-" alpha-lines of the wall state point to the
   axis, so the rows of strip 0 next to E cross the axis and the last ones end on it) needs the
   rows that end on the other boundary and below the outlet (it stopped with GF_EDOMAIN before). */
static void test_table41(void) {
    static const double TW[3] = {15, 23, 30}, PH[3] = {20, 30, 35}, PW[3] = {11.5, 13, 14.5};
    int a, b, c, ok = 0;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++)
            for (c = 0; c < 3; c++) {
                trans_case s = trans_case_defaults();
                gf_moc_trans t;
                gf_status st;
                char name[64];
                s.cfg.n = 20;
                s.par.base.theta_w = gf_rad(TW[a]);
                s.par.base.phi = gf_rad(PH[b]);
                s.par.base.phi_w = s.par.phi_wb = gf_rad(PW[c]);
                s.par.k_janssen = (gf_real)((1 - sin((double)gf_rad(PH[b]))) / (1 + sin((double)gf_rad(PH[b]))));
                st = gf_moc_trans_create(&s.par, &s.cfg, NULL, &t);
                snprintf(name, sizeof name, "theta_w %g phi %g phi_w %g", TW[a], PH[b], PW[c]);
                GFT_CHECK(st == GF_OK, "%s: %s (%s)", name, gf_status_name(st), t.why);
                if (st == GF_OK) {
                    check_tracked(&t, name);
                    ok++;
                }
                gf_moc_trans_destroy(&t);
            }
    printf("# Table 4.1 x n 20: %d of 27 cases tracked to r_out\n", ok);
}

/* Velocity (GF_MOC_OUT_VELOCITY, sec. 4.8.2): the bin's plug flow v = (-1, 0) enters
   through the plane. A rigid translation is NOT an exact solution of the double-shearing
   equations (3.30)/(3.31) unless psi is constant along the flow (their tan(phi - nu) term ties
   the spin to the rotation of the stress axes), so the Cauchy field stays close to the plug flow
   (psi <= 2 deg there: |v - v_plug| < 1e-3) without reproducing it; the thesis scheme
   (4.59)-(4.65) is first order: the nested Cauchy node (a, b) = (n/4, n/2) (above the corner
   discontinuity) must converge with difference ratio > 1.6 over n 20-40-80. Below the corner
   discontinuity: every strip node finite and flowing down (v_x < 0), zero normal velocity on the
   wall (1e-12 relative) after the corner's three entries (its "+" and "-" states and the corner
   row's wall end carry the corner's plug velocity: the velocity's own corner incompatibility),
   v_y = 0 on the axis. */
static double velocity_run(int n, double *plug_err) {
    trans_case s = trans_case_defaults();
    gf_moc_trans t;
    double eps = (double)GF_PI / 4 + 0.5 * (double)s.par.base.phi, tw = tan((double)s.par.base.theta_w), vy_node = 0;
    size_t i;
    int k, bad = 0, up = 0;
    s.cfg.n = n;
    s.cfg.outputs = GF_MOC_OUT_VELOCITY;
    *plug_err = 1;
    if (gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) != GF_OK) {
        GFT_CHECK(0, "velocity run n %d: %s", n, t.why);
        gf_moc_trans_destroy(&t);
        return 0;
    }
    *plug_err = 0;
    for (i = 0; i < t.n_cauchy; i++) {
        const gf_moc_node *v = &t.cauchy[i];
        double ps = (double)v->psi, va = (double)v->v_alpha, vb = (double)v->v_beta;
        double vx = va * cos(ps - eps) + vb * cos(ps + eps), vy = va * sin(ps - eps) + vb * sin(ps + eps);
        if (gf_moc_trans_above_corner(&t, v->x, v->y)) *plug_err = fmax(*plug_err, hypot(vx + 1, vy));
        if (i == gf_moc_trans_index(n, n / 4, n / 2)) {
            GFT_CHECK(gf_moc_trans_above_corner(&t, v->x, v->y), "node (n/4, n/2) above the corner discontinuity");
            vy_node = vy;
        }
    }
    for (i = 0; i < t.track.n_strip_nodes; i++) {
        const gf_moc_node *v = &t.track.strip_nodes[i];
        double ps = (double)v->psi, va = (double)v->v_alpha, vb = (double)v->v_beta;
        double vx = va * cos(ps - eps) + vb * cos(ps + eps);
        if (!GF_ISFINITE(v->v_alpha) || !GF_ISFINITE(v->v_beta)) bad++;
        if (!(vx < 0)) up++;
    }
    GFT_CHECK(bad == 0 && up == 0, "n %d: %d strip velocities not finite, %d not downward", n, bad, up);
    for (k = 3, bad = 0; k < t.track.n_wall; k++) {
        const gf_moc_node *v = &t.track.wall[k];
        double ps = (double)v->psi, va = (double)v->v_alpha, vb = (double)v->v_beta;
        double vx = va * cos(ps - eps) + vb * cos(ps + eps), vy = va * sin(ps - eps) + vb * sin(ps + eps);
        if (fabs(-vx * tw + vy) / sqrt(1 + tw * tw) > 1e-12 * hypot(vx, vy)) bad++;
    }
    for (k = 0; k < t.track.n_axis; k++) {
        const gf_moc_node *v = &t.track.axis[k];
        double ps = (double)v->psi, va = (double)v->v_alpha, vb = (double)v->v_beta;
        double vx = va * cos(ps - eps) + vb * cos(ps + eps), vy = va * sin(ps - eps) + vb * sin(ps + eps);
        if (fabs(vy) > 1e-12 * fabs(vx)) bad++;
    }
    GFT_CHECK(bad == 0, "n %d: %d wall/axis entries with a normal velocity", n, bad);
    gf_moc_trans_destroy(&t);
    return vy_node;
}

static void test_velocity(void) {
    double e[3], v[3];
    int i;
    if (GFT_IS_FLOAT) GFT_SKIP("float: the MOC velocity needs double (granflow_moc.h LIMITS); n 80 tracking ends in GF_ESINGULAR");
    for (i = 0; i < 3; i++) v[i] = velocity_run(20 << i, &e[i]);
    printf("# velocity: v_y at Cauchy node (n/4, n/2) %.10g %.10g %.10g (n 20, 40, 80), difference ratio %.3g;"
           " max |v - v_plug| above the corner discontinuity %.3g\n", v[0], v[1], v[2], (v[0] - v[1]) / (v[1] - v[2]), e[2]);
    GFT_CHECK((v[0] - v[1]) / (v[1] - v[2]) > 1.6 && e[0] < 1e-3 && e[1] < 1e-3 && e[2] < 1e-3, "ratio %g, plug errors %g %g %g",
              (v[0] - v[1]) / (v[1] - v[2]), e[0], e[1], e[2]);
}

/* ask, then fill: the same field in a caller buffer; a buffer one byte short is refused */
static void test_ask_then_fill(void) {
    trans_case s = trans_case_defaults();
    gf_moc_trans t, u;
    size_t bytes = 0;
    void *buf;
    gf_status st;
    s.cfg.n = 12;
    GFT_CHECK(gf_moc_trans_workspace_size(&s.par, &s.cfg, &bytes, NULL) == GF_OK && bytes > 0, "workspace size %lu", (unsigned long)bytes);
    buf = malloc(bytes);
    GFT_CHECK(gf_moc_trans_init(&s.par, &s.cfg, buf, bytes - 1, &u) == GF_ETOOSMALL && strstr(u.why, "needed"), "short buffer: %s", u.why);
    st = gf_moc_trans_init(&s.par, &s.cfg, buf, bytes, &u);
    GFT_CHECK(st == GF_OK, "init: %s", u.why);
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_OK, "create: %s", t.why);
    if (st == GF_OK) {
        int k, same = t.track.n_disc == u.track.n_disc && t.track.n_strip_nodes == u.track.n_strip_nodes;
        for (k = 0; same && k < t.track.n_disc; k++) /* field by field: the structs have padding */
            same = t.track.disc[k].x == u.track.disc[k].x && t.track.disc[k].y == u.track.disc[k].y &&
                   t.track.disc[k].p_minus == u.track.disc[k].p_minus && t.track.disc[k].psi_minus == u.track.disc[k].psi_minus;
        GFT_CHECK(same, "init and create agree bit for bit");
    }
    gf_moc_trans_destroy(&u); /* no block of its own: a no-op */
    gf_moc_trans_destroy(&t);
    free(buf);
    s = verification(10);
    GFT_CHECK(gf_moc_trans_workspace_size(&s.par, &s.cfg, &bytes, NULL) == GF_OK, "compatible scene size");
    buf = malloc(bytes);
    GFT_CHECK(gf_moc_trans_init(&s.par, &s.cfg, buf, bytes, &u) == GF_OK && u.have_below, "compatible scene in a caller buffer: %s", u.why);
    gf_moc_trans_destroy(&u);
    free(buf);
}

static void test_verification_march(void) {
    gf_moc_trans t;
    trans_case s = verification(20);
    gf_status st = gf_moc_trans_create(&s.par, &s.cfg, NULL, &t);
    size_t i;
    int k, b;
    GFT_CHECK(st == GF_OK, "%s: %s", gf_status_name(st), t.why);
    if (st != GF_OK) { gf_moc_trans_destroy(&t); return; }
    check_plane(&t);
    GFT_REL(t.plane[0].p_minus / t.plane[0].p_plus, (1 + sin((double)gf_rad(30.0))) / (1 - sin((double)gf_rad(30.0))), TOL_ROUND, "axis ratio");
    GFT_NEAR(t.corner_psi_minus, t.psi_w, TOL_ROUND, "compatible corner: psi-(L_N) = psi_w");
    GFT_NEAR(t.psi_w, gf_rad(5.0), TOL_EXACT, "psi_w = theta_w on a smooth wall (4.36)");
    GFT_CHECK(t.n_cauchy == (size_t)21 * 21 && t.have_below, "field sizes");
    for (i = 0; i < t.n_cauchy; i++)
        GFT_CHECK(GF_ISFINITE(t.cauchy[i].x) && GF_ISFINITE(t.cauchy[i].p) && GF_ISFINITE(t.cauchy[i].psi) &&
                  t.cauchy[i].p > 0 && (double)t.cauchy[i].x < (double)t.par.x_t * (1 + TOL_ROUND), "Cauchy node %lu finite, below the plane",
                  (unsigned long)i);
    for (b = 0; b <= t.n; b++) {
        GFT_NEAR(t.axis[b].psi, 0, TOL_ROUND, "Cauchy axis psi = 0");
        GFT_NEAR(t.axis[b].y, 0, TOL_ROUND, "Cauchy axis y = 0");
        if (b) GFT_CHECK(t.axis[b].x < t.axis[b - 1].x, "axis nodes descend");
    }
    for (k = 0; k < t.below.n_axis; k++) GFT_NEAR(t.below.axis[k].psi, 0, TOL_ROUND, "axis psi below");
    for (k = 0; k < t.below.n_wall; k++) {
        const gf_moc_node *o = &t.below.wall[k];
        GFT_CHECK(GF_ISFINITE(o->p) && o->p > 0, "wall node %d finite", k);
        GFT_NEAR(o->psi, t.psi_w, TOL_ROUND, "wall psi = psi_w");
        GFT_NEAR(o->y, (double)o->x * tan((double)gf_rad(5.0)), TOL_ROUND * (double)o->x, "wall node on the wall");
    }
    /* beta-line N is the plain march's initial curve: its axis end is the last Cauchy axis node */
    GFT_NEAR(t.below.axis[0].x, t.axis[t.n].x, TOL_ROUND * (double)t.axis[t.n].x, "hand-over at the axis");
    gf_moc_trans_destroy(&t);
}

/* Exact solution of the Cauchy march: a smooth bin wall (phi_wb = 0) gives T = 0 on the plane,
   psi- = 0 everywhere; then psi = 0, p = (sigma_v + rho g (x_t - x))/(1 - sin phi) solves the
   equilibrium equations exactly (sigma_xx = -p (1 - sin phi), d sigma_xx/dx = rho g, sigma_xy = 0)
   and is linear in x, so the second-order scheme must reproduce it to rounding (1e-12 rel).
   The corner is then psi- = 0 against psi_w = theta_w = 5 deg: corner_tol 0.1 rad lets the
   march run; the plain march below then meets the corner jump and stops (GF_EMESH). */
static void test_cauchy_exact(void) {
    gf_moc_trans t;
    trans_case s = verification(40);
    gf_status st;
    size_t i;
    double sp = sin((double)gf_rad(30.0)), worst = 0;
    s.par.shear = GF_MOC_TRANS_JANSSEN;
    s.cfg.corner_tol = 0.1;
    s.cfg.regions = 1;
    st = gf_moc_trans_create(&s.par, &s.cfg, NULL, &t);
    /* the plain march below stops at the incompatible corner (a status, GF_EMESH); the Cauchy
       field is kept */
    GFT_CHECK(st == GF_EMESH && strstr(t.why, "below") && t.n_cauchy == (size_t)41 * 41, "%s: %s",
              gf_status_name(st), t.why);
    if (t.n_cauchy) {
        GFT_REL(t.sigma_v, 1800 * 9.81 * 10, TOL_ROUND, "hydrostatic sigma_v without wall friction");
        for (i = 0; i < t.n_cauchy; i++) {
            const gf_moc_node *v = &t.cauchy[i];
            double pe = ((double)t.sigma_v + 1800 * 9.81 * (7 - (double)v->x)) / (1 - sp);
            double e = fabs((double)v->p - pe) / pe;
            if (e > worst) worst = e;
            GFT_NEAR(v->psi, 0, TOL_ROUND, "psi = 0");
        }
        printf("# Cauchy march, exact uniform-psi field: max rel error in p %.3g over %lu nodes\n", worst,
               (unsigned long)t.n_cauchy);
        /* float: rounding accumulates along the ~2n steps of a characteristic (n 40): 80 eps */
        GFT_CHECK(worst < GFT_TOL(1e-12, 80 * GFT_EPS_FLOAT), "max rel error %g", worst);
    }
    gf_moc_trans_destroy(&t);
}

static void test_refinement(void) {
    double pw[4], xw[4], pm[4], pa[4], xa[4];
    int i, n = 20;
    if (GFT_IS_FLOAT) GFT_SKIP("float: the n 80/160 differences (1e-7 relative) are below float resolution");
    for (i = 0; i < 4; i++, n *= 2) {
        gf_moc_trans t;
        trans_case s = verification(n);
        gf_status st;
        s.cfg.regions = 1;
        st = gf_moc_trans_create(&s.par, &s.cfg, NULL, &t);
        GFT_CHECK(st == GF_OK, "n %d: %s %s", n, gf_status_name(st), t.why);
        if (st != GF_OK) { gf_moc_trans_destroy(&t); return; }
        pw[i] = (double)t.below.wall[t.below.n_wall - 1].p;
        xw[i] = (double)t.below.wall[t.below.n_wall - 1].x;
        pm[i] = (double)t.below.wall[(t.below.n_wall - 1) / 2].p;
        pa[i] = (double)t.axis[n].p;
        xa[i] = (double)t.axis[n].x;
        gf_moc_trans_destroy(&t);
    }
    printf("# last wall node p n 20..160: %.12g %.12g %.12g %.12g Pa, order %.3g; x order %.3g\n",
           pw[0], pw[1], pw[2], pw[3], order(pw), order(xw));
    printf("# middle wall node p: order %.3g; axis end of beta-line N p %.12g (n 160), order %.3g, x order %.3g\n",
           order(pm), pa[3], order(pa), order(xa));
    GFT_CHECK(order(pw) >= 1.8 && order(xw) >= 1.8 && order(pm) >= 1.8 && order(pa) >= 1.8 && order(xa) >= 1.8,
              "orders %g %g %g %g %g >= 1.8", order(pw), order(xw), order(pm), order(pa), order(xa));
    GFT_REL(pw[3], pw[2], 1e-7, "wall p converged to 1e-7 (difference n 80/160 measured 2.7e-8)");
}

static void test_bad_input(void) {
    gf_moc_trans t;
    trans_case s;
    gf_moc_disc_node o;
    gft_failing_alloc fa;
    gf_allocator al;
    char why[128];
    GFT_CHECK(gf_moc_trans_create(NULL, NULL, NULL, &t) == GF_EINVAL && t.why[0], "NULL par");
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, NULL) == GF_EINVAL, "NULL result");
    s = verification(10); s.par.h_bin = 0;
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EINVAL && strstr(t.why, "h_bin"), "h_bin 0: %s", t.why);
    s = verification(10); s.par.k_janssen = 0;
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EINVAL && strstr(t.why, "k_janssen"), "K 0: %s", t.why);
    s = verification(10); s.par.phi_wb = s.par.base.phi;
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EINVAL && strstr(t.why, "phi_wb"), "phi_wb = phi: %s", t.why);
    s = verification(10); s.par.shear = 7;
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EINVAL && strstr(t.why, "shear"), "shear 7: %s", t.why);
    s = verification(10); s.par.x_t = -1;
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EINVAL && strstr(t.why, "x_t"), "x_t < 0: %s", t.why);
    s = verification(10); s.cfg.regions = -2;
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EINVAL && strstr(t.why, "regions"), "regions: %s", t.why);
    s = verification(10); s.cfg.corner_tol = (gf_real)NAN;
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EINVAL, "corner_tol NaN: %s", t.why);
    s = verification(10); s.cfg.n = -3;
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EINVAL && strstr(t.why, "n ="), "n < 0: %s", t.why);
    s = verification(10); s.par.base.phi_w = gf_rad(40.0);
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_ENOSOLUTION, "phi_w > phi: %s", t.why);
    /* |T/S| = tan(phi_wb) K > tan phi at the wall: no yield state carries the Janssen traction */
    s = trans_case_defaults(); s.par.k_janssen = 10; s.par.phi_wb = gf_rad(29.0);
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_ENOSOLUTION && t.fail_b > 0 && strstr(t.why, "tan phi"), "|T/S| > tan phi: %s", t.why);
    gf_moc_trans_destroy(&t);
    s = verification(10);
    GFT_CHECK(gf_moc_trans_plane_point(&s.par, -0.1, &o, why) == GF_EINVAL && strstr(why, "outside"), "y < 0: %s", why);
    GFT_CHECK(gf_moc_trans_plane_point(&s.par, 100, &o, why) == GF_EINVAL, "y > b");
    GFT_CHECK(gf_moc_trans_plane_point(NULL, 0, &o, why) == GF_EINVAL, "NULL scene");
    /* gf_moc_trans_plane_point uses the scene as given: an infinite x_t gave GF_OK with x = inf,
       an overflowing sigma_v^2 the misleading "|T/S| > tan phi" */
    s = trans_case_defaults(); s.par.x_t = (gf_real)INFINITY;
    GFT_CHECK(gf_moc_trans_plane_point(&s.par, 1, &o, why) == GF_EINVAL && strstr(why, "x_t"), "x_t inf: %s", why);
    s = trans_case_defaults(); s.par.base.rho = (gf_real)(GFT_IS_FLOAT ? 1e30 : 1e300);
    GFT_CHECK(gf_moc_trans_plane_point(&s.par, 1, &o, why) == GF_EDOMAIN && strstr(why, "overflows"), "rho huge: %s", why);
    /* beta-lines crossing in the Cauchy march: a status naming the node, no field */
    s = verification(20); s.par.base.theta_w = gf_rad(15.0);
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EMESH && t.fail_b > 0 && t.n_cauchy == 0, "theta_w 15: %s", t.why);
    gf_moc_trans_destroy(&t);
    /* n far outside [2, 20000] with the tracker's defaults: the default max_rows 16 n + 64 was
       computed before the validation and overflowed int (UBSan, fuzz_moc_trans regression
       huge-n-default-max-rows-overflow); now EINVAL naming n, in both scenes */
    {
        disc_case ds = disc_case_defaults();
        size_t bytes = 0;
        s = trans_case_defaults();
        s.cfg.n = 2000000000;
        GFT_CHECK(gf_moc_trans_workspace_size(&s.par, &s.cfg, &bytes, NULL) == GF_EINVAL, "trans: n 2e9 refused");
        GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EINVAL && strstr(t.why, "n ="), "trans: n 2e9: %s", t.why);
        ds.cfg.n = 2000000000;
        GFT_CHECK(gf_moc_disc_workspace_size(&ds.par, &ds.cfg, &bytes, NULL) == GF_EINVAL, "disc: n 2e9 refused");
    }
    /* allocator failure: one block (the Cauchy mesh and the march below or the tracker) */
    for (fa.fail_at = 1; fa.fail_at <= 2; fa.fail_at++) {
        gf_status st;
        fa.calls = fa.live = 0;
        al.alloc_fn = gft_fail_alloc; al.free_fn = gft_fail_free; al.user = &fa;
        s = fa.fail_at == 1 ? verification(10) : trans_case_defaults();
        s.cfg.n = 10;
        st = gf_moc_trans_create(&s.par, &s.cfg, &al, &t);
        GFT_CHECK(fa.fail_at == 1 ? st == GF_ENOMEM : st == GF_OK, "allocation %ld fails: %s (%s)", fa.fail_at,
                  gf_status_name(st), t.why);
        gf_moc_trans_destroy(&t);
        GFT_CHECK(fa.live == 0, "allocation %ld: %ld blocks leaked", fa.fail_at, fa.live);
    }
    /* a wall corner fan (psi-(L_N) > psi_w) is not tracked: a status, no field; here the
       compatible shear with a slightly rougher bin wall puts psi- above psi_w */
    s = verification(10);
    s.par.shear = GF_MOC_TRANS_JANSSEN;
    s.par.phi_wb = gf_rad(25.0);
    s.par.k_janssen = 1;
    GFT_CHECK(gf_moc_trans_create(&s.par, &s.cfg, NULL, &t) == GF_EUNSUPPORTED && strstr(t.why, "fan") && !t.have_track &&
              t.corner_psi_minus > t.psi_w, "corner fan: %s (psi- %g, psi_w %g)", t.why, (double)t.corner_psi_minus,
              (double)t.psi_w);
    gf_moc_trans_destroy(&t);
}

/* Allocation-failure injection: gf_moc_trans_create on the compatible path (the plain
   march below lives in the same block) and on the tracked path, the k-th allocation failing for
   k = 1, 2, ... until one run succeeds. Every failure: GF_ENOMEM, why names the allocation, no
   field (n_cauchy 0, have_track/have_below 0), nothing live; destroy (twice) leaves nothing
   leaked; the run that succeeds holds exactly one block until destroy. A loop bound of 16 fails
   the test if the count of allocations ever grows without the loop reaching a success. */
static void test_allocation_failures(void) {
    int path;
    for (path = 0; path < 2; path++) {
        trans_case s = path == 0 ? verification(8) : trans_case_defaults();
        gft_failing_alloc fa;
        gf_allocator al;
        gf_moc_trans t;
        int ok = 0;
        long k;
        s.cfg.n = 8;
        al.alloc_fn = gft_fail_alloc; al.free_fn = gft_fail_free; al.user = &fa;
        for (k = 1; k <= 16 && !ok; k++) {
            gf_status st;
            fa.calls = fa.live = 0;
            fa.fail_at = k;
            st = gf_moc_trans_create(&s.par, &s.cfg, &al, &t);
            if (fa.calls < k) { /* k beyond the allocations made: this run succeeded */
                GFT_CHECK(st == GF_OK && fa.live == 1, "path %d, %ld allocations: %s, %ld live (%s)", path, fa.calls,
                          gf_status_name(st), fa.live, t.why);
                GFT_CHECK(path == 0 ? t.have_below : t.have_track, "path %d: the field is there", path);
                ok = 1;
            } else {
                GFT_CHECK(st == GF_ENOMEM && strstr(t.why, "allocation") && fa.live == 0, "path %d, allocation %ld "
                          "fails: %s, %ld live (%s)", path, k, gf_status_name(st), fa.live, t.why);
                GFT_CHECK(t.n_cauchy == 0 && !t.have_track && !t.have_below && !t.cauchy && !t.plane && !t.mem_,
                          "path %d, allocation %ld fails: no field", path, k);
            }
            gf_moc_trans_destroy(&t);
            gf_moc_trans_destroy(&t); /* a second destroy is a no-op */
            GFT_CHECK(fa.live == 0, "path %d, allocation %ld: %ld blocks leaked", path, k, fa.live);
        }
        GFT_CHECK(ok, "path %d: a run succeeded within 16 allocations", path);
    }
}

/* A step_ratio far above what the P_I step control reaches (case 1, n 6, step_ratio 71, as in
   the fuzz_moc_trans regression large-step-ratio-corner-solve-every-node): the "close to the
   boundary" test compared with 0.3 x the target step alone, so every node also ran the
   three-unknown corner solve to max_iter: 30.7 Newton iterations per discontinuity node (4231 /
   138) against 3.0 at the default step_ratio (475 / 156). Bound 8 per node: above the default
   run's mean 3.0 with room, far below the bug's 30.7. The field must still reach r_out. */
static void test_large_step_ratio(void) {
    trans_case s = trans_case_defaults();
    gf_moc_trans t;
    gf_status st;
    double per;
    s.cfg.n = 6;
    s.cfg.step_ratio = 71;
    st = gf_moc_trans_create(&s.par, &s.cfg, NULL, &t);
    per = t.track.n_disc > 0 ? (double)t.track.disc_iterations / (double)t.track.n_disc : 1e9;
    GFT_CHECK(st == GF_OK && t.have_track, "step_ratio 71: %s (%s)", gf_status_name(st), t.why);
    GFT_CHECK(per < 8.0, "step_ratio 71: %.1f Newton iterations per discontinuity node (%ld / %d)", per,
              t.track.disc_iterations, t.track.n_disc);
    printf("# step_ratio 71, n 6: %d discontinuity nodes, %.2f iterations each\n", t.track.n_disc, per);
    gf_moc_trans_destroy(&t);
}

/* phi_w = phi makes the hopper wall an alpha-line (psi_w - eps = theta_w): the corner row of
   strip 0 runs along the wall and has no chord to it. The scene of the fuzz_moc_trans regression
   wall-is-a-characteristic (phi = phi_w = nu 10.4 deg, phi_wb 6.6 deg, x_t = h_bin 11.37 m,
   K 0.227, n 8) made the chord's denominator exactly 0: wall[2] = (inf, inf) after the status.
   Now GF_EDOMAIN naming the corner row, and whatever is exposed is finite. */
static void test_wall_characteristic(void) {
    trans_case s = trans_case_defaults();
    gf_moc_trans t;
    gf_status st;
    int i, bad = 0;
    s.par.base.phi = (gf_real)0x1.74a7db0e4174bp-3;
    s.par.base.phi_w = s.par.base.phi;
    s.par.base.nu = s.par.base.phi;
    s.par.x_t = (gf_real)0x1.6bebebebebebfp+3;
    s.par.h_bin = s.par.x_t;
    s.par.k_janssen = (gf_real)0x1.d1d1d1d1d1d1dp-3;
    s.par.phi_wb = (gf_real)0x1.d0101581d0101p-4;
    s.cfg.n = 8;
    st = gf_moc_trans_create(&s.par, &s.cfg, NULL, &t);
    for (i = 0; i < t.track.n_wall; i++) bad += !(isfinite((double)t.track.wall[i].x) && isfinite((double)t.track.wall[i].y));
    for (i = 0; i < t.track.n_axis; i++) bad += !(isfinite((double)t.track.axis[i].x) && isfinite((double)t.track.axis[i].y));
    for (i = 0; i < t.track.n_disc; i++) bad += !(isfinite((double)t.track.disc[i].x) && isfinite((double)t.track.disc[i].y));
    GFT_CHECK(bad == 0, "phi_w = phi: %d non-finite entries exposed (%s)", bad, t.why);
    if (!GFT_IS_FLOAT)
        GFT_CHECK(st == GF_EDOMAIN && strstr(t.why, "corner row"), "phi_w = phi: %s (%s)", gf_status_name(st), t.why);
    gf_moc_trans_destroy(&t);
}

/* Two random hoppers of build/hopper_study --sweep 100 (bin wall friction phi_w, K Rankine
   active, as the sweep) that stopped in the march before (docs/moc.md sec. 11):
   - seed 3's hopper 91 (theta_w 40.68, phi 26.60, phi_w 19.54 deg) at n 80: the corner
     discontinuity reaches the axis with its rows ending on the axis at once, in steps that shrink
     with its distance to it (y 8e-6 ... 1e-7 m); it stopped with GF_ENOCONV in strip 0, row 187.
     Now the node within 1e-4 target steps of the axis is the corner E: tracked at the default
     step.
   - seed 3's hopper 74 (theta_w 44.66, phi 30.09, phi_w 20.25 deg) at n 40: the reflected
     discontinuity runs nearly along the axis, its "-" state oscillating row to row; it stopped
     with GF_EDOMAIN in strip 1 at the default, half and twice the step, and finishes at a
     quarter (cfg.step_ratio 0.25). Its E agrees with the n 80 run's (default step: a different
     step and mesh) to 1e-3 relative (measured 1.3e-4).
   Each (check_random): every discontinuity node continuous in the tractions (4.75) and on yield
   both sides, wall entries at psi_w and axis entries on the axis at psi = 0 (the corner E that
   was snapped onto the axis included), every strip node above the outlet inside the hopper, the
   tracking down to r_out. (Below the outlet, where the field is not part of the answer, the last
   strip's rows of these scenes have nodes past the axis and the apex, as the same strip of
   seed 19's hopper 34 at n 40 on the code before: not checked here.) ~0.4 CPU s. */
static void check_random(const gf_moc_trans *t, const char *name) {
    const gf_moc_disc *d = &t->track;
    double phi = (double)t->par.base.phi, worst_t = 0, worst_y = 0, tw = tan((double)t->par.base.theta_w);
    double r_out = (double)t->par.base.r_out;
    size_t i;
    int k, bad = 0;
    for (k = 0; k < d->n_disc; k++) {
        double tr, yi;
        node_jump(&d->disc[k], phi, &tr, &yi);
        worst_t = fmax(worst_t, tr);
        worst_y = fmax(worst_y, yi);
    }
    GFT_CHECK(worst_t < TOL_JUMP && worst_y < TOL_ROUND, "%s: %d discontinuity nodes: traction mismatch %.3g, yield %.3g", name,
              d->n_disc, worst_t, worst_y);
    for (i = 0; i < d->n_strip_nodes; i++) {
        const gf_moc_node *v = &d->strip_nodes[i];
        if (hypot((double)v->x, (double)v->y) >= r_out &&
            !(GF_ISFINITE(v->p) && v->p > 0 && (double)v->y >= -TOL_POS * (double)v->x && (double)v->y <= (double)v->x * tw * (1 + TOL_POS)))
            bad++;
    }
    GFT_CHECK(bad == 0, "%s: %d strip nodes above the outlet outside the hopper or p <= 0", name, bad);
    for (k = 1, bad = 0; k < d->n_wall; k++) bad += fabs((double)(d->wall[k].psi - t->psi_w)) > TOL_INTERP;
    GFT_CHECK(bad == 0, "%s: %d wall entries off psi_w", name, bad);
    for (k = 0, bad = 0; k < d->n_axis; k++) bad += fabs((double)d->axis[k].y) > TOL_ROUND || fabs((double)d->axis[k].psi) > TOL_INTERP;
    GFT_CHECK(bad == 0, "%s: %d axis entries off the axis or psi != 0", name, bad);
    GFT_CHECK((double)d->corner[d->n_corners - 1].x < r_out * 1.0001, "%s: tracked down to r_out", name);
}

static void test_random_hoppers(void) {
    static const double H[2][3] = {{40.679015190516211, 26.596728884378788, 19.542682708025339},
                                   {44.664910583642289, 30.090157218054628, 20.250269876736333}};
    double e[2] = {0, 0};
    int h, n;
    if (GFT_IS_FLOAT) GFT_SKIP("float: the tracker beyond n 40 ends in GF_ESINGULAR (finite-difference Newton tuned for double)");
    for (h = 0; h < 2; h++)
        for (n = 40; n <= 80; n *= 2) {
            trans_case s = trans_case_defaults();
            gf_moc_trans t;
            gf_status st;
            char name[64];
            if (h == 0 && n == 40) continue;
            s.par.base.theta_w = gf_rad((gf_real)H[h][0]);
            s.par.base.phi = gf_rad((gf_real)H[h][1]);
            s.par.base.phi_w = gf_rad((gf_real)H[h][2]);
            s.par.phi_wb = s.par.base.phi_w;
            s.par.k_janssen = (gf_real)((1.0 - sin((double)s.par.base.phi)) / (1.0 + sin((double)s.par.base.phi)));
            s.cfg.n = n;
            st = gf_moc_trans_create(&s.par, &s.cfg, NULL, &t);
            snprintf(name, sizeof name, "theta_w %.2f phi %.2f, n %d", H[h][0], H[h][1], n);
            GFT_CHECK(st == GF_OK && t.have_track, "%s: %s (%s)", name, gf_status_name(st), t.why);
            if (st == GF_OK) check_random(&t, name);
            if (h == 1 && n == 40)
                GFT_CHECK((double)t.cfg.step_ratio == 0.25, "%s: step_ratio %g", name, (double)t.cfg.step_ratio);
            else
                GFT_CHECK((double)t.cfg.step_ratio == 1, "%s: step_ratio %g", name, (double)t.cfg.step_ratio);
            if (h == 1 && st == GF_OK && t.track.n_corners > 1) e[n / 80] = (double)t.track.corner[1].x;
            printf("# %s: %s, step_ratio %g, %d strips, %d discontinuity nodes, traction %.2g\n", name, gf_status_name(st),
                   (double)t.cfg.step_ratio, t.track.n_strips, t.track.n_disc, (double)t.max_rel_traction);
            gf_moc_trans_destroy(&t);
        }
    GFT_CHECK(e[1] > 0 && fabs(e[0] - e[1]) < 1e-3 * e[1], "hopper 74: E at x %.9g (n 40) vs %.9g (n 80)", e[0], e[1]);
}

/* gf_moc_trans_workspace_size / gf_moc_trans_init with too small a buffer, on both paths: no
   size below the asked one is accepted (0, 1, half, one byte short; NULL), each GF_ETOOSMALL
   naming the sizes, no field; the asked size works also on a misaligned buffer (the 16-byte
   alignment is inside the size). A canary after the buffer stays untouched. */
static void test_short_buffers(void) {
    int path;
    for (path = 0; path < 2; path++) {
        trans_case s = path == 0 ? verification(8) : trans_case_defaults();
        gf_moc_trans t;
        size_t bytes = 0, tries[5], i;
        unsigned char *buf;
        s.cfg.n = 8;
        GFT_CHECK(gf_moc_trans_workspace_size(&s.par, &s.cfg, &bytes, NULL) == GF_OK && bytes > 64, "path %d: size %lu", path,
                  (unsigned long)bytes);
        GFT_CHECK(gf_moc_trans_workspace_size(&s.par, &s.cfg, NULL, NULL) == GF_EINVAL && gf_moc_trans_workspace_size(NULL, NULL, &bytes, NULL) ==
                  GF_EINVAL, "NULL arguments to workspace_size");
        buf = (unsigned char *)malloc(bytes + 1 + 16);
        if (!buf) { GFT_CHECK(0, "malloc"); return; }
        tries[0] = 0; tries[1] = 1; tries[2] = bytes / 2; tries[3] = bytes - 1; tries[4] = bytes - 32;
        for (i = 0; i < 5; i++) {
            memset(buf, 0xA5, bytes + 17);
            GFT_CHECK(gf_moc_trans_init(&s.par, &s.cfg, buf + 1, tries[i], &t) == GF_ETOOSMALL && strstr(t.why, "needed") &&
                      t.n_cauchy == 0 && !t.have_track && !t.have_below, "path %d, %lu of %lu bytes: %s", path,
                      (unsigned long)tries[i], (unsigned long)bytes, t.why);
            GFT_CHECK(buf[1 + tries[i]] == 0xA5 && buf[bytes + 16] == 0xA5, "path %d, %lu bytes: nothing written "
                      "past the buffer", path, (unsigned long)tries[i]);
            gf_moc_trans_destroy(&t);
        }
        GFT_CHECK(gf_moc_trans_init(&s.par, &s.cfg, NULL, bytes, &t) == GF_ETOOSMALL, "path %d: NULL buffer", path);
        memset(buf, 0xA5, bytes + 17);
        GFT_CHECK(gf_moc_trans_init(&s.par, &s.cfg, buf + 1, bytes, &t) == GF_OK && (path == 0 ? t.have_below : t.have_track),
                  "path %d: the asked size on a misaligned buffer: %s", path, t.why);
        GFT_CHECK(buf[bytes + 1] == 0xA5, "path %d: nothing written past the asked size", path);
        gf_moc_trans_destroy(&t);
        GFT_CHECK(gf_moc_trans_init(&s.par, &s.cfg, buf, bytes, NULL) == GF_EINVAL, "NULL result to init");
        free(buf);
    }
}

int main(void) {
    GFT_RUN(test_plane_jump_case1);
    GFT_RUN(test_tracked_case1);
    GFT_RUN(test_corner_convergence);
    GFT_RUN(test_table41);
    GFT_RUN(test_ask_then_fill);
    GFT_RUN(test_velocity);
    GFT_RUN(test_verification_march);
    GFT_RUN(test_cauchy_exact);
    GFT_RUN(test_refinement);
    GFT_RUN(test_bad_input);
    GFT_RUN(test_allocation_failures);
    GFT_RUN(test_short_buffers);
    GFT_RUN(test_large_step_ratio);
    GFT_RUN(test_wall_characteristic);
    GFT_RUN(test_random_hoppers);
    return gft_summary("test_moc_transition");
}
