/* The bin-hopper transition scene (issue 4 item 1(b); DESIGN sec. 5 "Discontinuities", last
   bullet): the jump across the transition plane (closed form, checked here from the Cartesian
   components with gf_moc_disc_tractions), the axis ratio (1 + sin phi)/(1 - sin phi), the wall
   corner refusal of the thesis case, the Cauchy march and the plain march below it in the
   compatible verification scene (theta_w 5, phi 30, phi_w 0 deg), refinement, bad input. */
#define GRANFLOW_IMPLEMENTATION
#include "../granflow_moc.h"
#include "gf_test.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

/* the compatible verification scene: the corner can carry psi_w, 6 regions run at n 20 */
static gf_moc_trans_scene verification(int n) {
    gf_moc_trans_scene s = gf_moc_trans_scene_defaults();
    s.base.theta_w = gf_rad(5.0);
    s.base.phi_w = 0.0;
    s.phi_wb = 0.0;
    s.shear = GF_MOC_TRANS_COMPATIBLE;
    s.base.n = n;
    return s;
}

/* (4.75) across the plane (normal +x, eta = 0) and yield on both sides; tolerance 1e-10
   relative (issue 4), the closed form gives ~1e-16. */
static void check_plane(const gf_moc_trans *t) {
    int i;
    double phi = (double)t->scene.base.phi, sp = sin(phi);
    for (i = 0; i <= t->n; i++) {
        const gf_moc_disc_node *o = &t->plane[i];
        gf_real nnp, ntp, nnm, ntm;
        double sxx, syy, sxy, f;
        gf_moc_disc_tractions(o->p_plus, o->psi_plus, (gf_real)phi, 0, &nnp, &ntp);
        gf_moc_disc_tractions(o->p_minus, o->psi_minus, (gf_real)phi, 0, &nnm, &ntm);
        GFT_REL(nnm, nnp, 1e-10, "sigma_nn continuous");
        GFT_NEAR(ntm, ntp, 1e-10 * fabs((double)nnp), "sigma_nt continuous");
        /* the "+" traction is Janssen's: sigma_xx = -sigma_v, sigma_xy = tau_w y / b */
        GFT_REL(nnp, -t->sigma_v, 1e-12, "sigma_xx = -sigma_v");
        GFT_NEAR(-ntp, t->tau_w * o->y / t->b, 1e-12 * t->sigma_v, "sigma_xy = tau_w y/b");
        /* yield (2.7) from the Cartesian components of each side */
        sxx = -o->p_minus + o->p_minus * sp * cos(2 * o->psi_minus);
        syy = -o->p_minus - o->p_minus * sp * cos(2 * o->psi_minus);
        sxy = o->p_minus * sp * sin(2 * o->psi_minus);
        f = sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy) + 0.5 * (sxx + syy) * sp;
        GFT_NEAR(f / o->p_minus, 0, 1e-12, "yield below");
        GFT_CHECK(o->p_minus > o->p_plus, "passive p- %g > active p+ %g", (double)o->p_minus, (double)o->p_plus);
        GFT_CHECK(fabs((double)o->psi_minus) < GF_PI / 4 && o->psi_plus > GF_PI / 4,
                  "branches: psi- %g in (-pi/4, pi/4), psi+ %g > pi/4", (double)o->psi_minus, (double)o->psi_plus);
        GFT_CHECK(o->eta == 0 && o->x == t->scene.x_t, "plane point %d: eta %g, x %g", i, (double)o->eta, (double)o->x);
    }
    GFT_CHECK(t->max_rel_traction < 1e-10 && t->max_yield < 1e-10, "reported mismatch %g, yield %g",
              (double)t->max_rel_traction, (double)t->max_yield);
}

static void test_plane_jump_case1(void) {
    gf_moc_trans_scene s = gf_moc_trans_scene_defaults();
    gf_moc_trans t;
    gf_status st = gf_moc_trans_create(&s, NULL, &t);
    double sp = sin((double)s.base.phi), b = 7 * tan(gf_rad(23.0)), z, sv;
    /* the thesis case: the wall corner needs a discontinuity that is not tracked */
    GFT_CHECK(st == GF_EUNSUPPORTED, "case 1: %s (%s)", gf_status_name(st), t.why);
    GFT_CHECK(strstr(t.why, "corner") != NULL, "why names the corner: %s", t.why);
    GFT_CHECK(t.n_cauchy == 0 && !t.have_below, "no field after the refusal");
    GFT_CHECK(t.plane != NULL, "plane data kept");
    if (!t.plane) return;
    check_plane(&t);
    /* exact: p-/p+ = (1 + sin phi)/(1 - sin phi) = 3 at phi 30 deg, psi+ = pi/2, psi- = 0 */
    GFT_REL(t.plane[0].p_minus / t.plane[0].p_plus, (1 + sp) / (1 - sp), 1e-12, "axis ratio");
    GFT_REL(t.plane[0].p_minus / t.plane[0].p_plus, 3.0, 1e-12, "axis ratio = 3 at phi 30");
    GFT_NEAR(t.plane[0].psi_plus, GF_PI / 2, 1e-15, "psi+ = pi/2 on the axis");
    GFT_NEAR(t.plane[0].psi_minus, 0, 1e-15, "psi- = 0 on the axis");
    /* Janssen, independently: z = mu K h / b */
    z = tan(gf_rad(11.5)) * (1 - sp) / (1 + sp) * 10 / b;
    sv = 1800 * 9.81 * b / (tan(gf_rad(11.5)) * (1 - sp) / (1 + sp)) * (1 - exp(-z));
    GFT_REL(t.sigma_v, sv, 1e-12, "Janssen sigma_v");
    GFT_REL(t.plane[0].p_plus * (1 + sp), sv, 1e-12, "active on the axis: sigma_v = p+ (1 + sin phi)");
    /* the corner: psi- ~ 1.95 deg against psi_w = 40.5 deg, the corner disc. (4.94) */
    GFT_NEAR(gf_deg(t.corner_psi_minus), 1.949, 5e-3, "corner psi- (printed to 4 digits)");
    GFT_CHECK(t.corner_eta > -GF_PI / 2 && t.corner_eta < 0, "corner eta %g in (-pi/2, 0)", (double)t.corner_eta);
    gf_moc_trans_destroy(&t);
    gf_moc_trans_destroy(&t); /* twice is safe */
}

static void test_verification_march(void) {
    gf_moc_trans t;
    gf_moc_trans_scene s = verification(20);
    gf_status st = gf_moc_trans_create(&s, NULL, &t);
    size_t i;
    int k, b;
    GFT_CHECK(st == GF_OK, "%s: %s", gf_status_name(st), t.why);
    if (st != GF_OK) { gf_moc_trans_destroy(&t); return; }
    check_plane(&t);
    GFT_REL(t.plane[0].p_minus / t.plane[0].p_plus, (1 + sin(gf_rad(30.0))) / (1 - sin(gf_rad(30.0))), 1e-12, "axis ratio");
    GFT_NEAR(t.corner_psi_minus, t.psi_w, 1e-12, "compatible corner: psi-(L_N) = psi_w");
    GFT_NEAR(t.psi_w, gf_rad(5.0), 1e-15, "psi_w = theta_w on a smooth wall (4.36)");
    GFT_CHECK(t.n_cauchy == (size_t)21 * 21 && t.have_below, "field sizes");
    for (i = 0; i < t.n_cauchy; i++)
        GFT_CHECK(GF_ISFINITE(t.cauchy[i].x) && GF_ISFINITE(t.cauchy[i].p) && GF_ISFINITE(t.cauchy[i].psi) &&
                  t.cauchy[i].p > 0 && t.cauchy[i].x < t.scene.x_t + 1e-12, "Cauchy node %lu finite, below the plane",
                  (unsigned long)i);
    for (b = 0; b <= t.n; b++) {
        GFT_NEAR(t.axis[b].psi, 0, 1e-12, "Cauchy axis psi = 0");
        GFT_NEAR(t.axis[b].y, 0, 1e-12, "Cauchy axis y = 0");
        if (b) GFT_CHECK(t.axis[b].x < t.axis[b - 1].x, "axis nodes descend");
    }
    for (k = 0; k < t.below.n_axis; k++) GFT_NEAR(t.below.axis[k].psi, 0, 1e-12, "axis psi below");
    for (k = 0; k < t.below.n_wall; k++) {
        const gf_moc_node *o = &t.below.wall[k];
        GFT_CHECK(GF_ISFINITE(o->p) && o->p > 0, "wall node %d finite", k);
        GFT_NEAR(o->psi, t.psi_w, 1e-12, "wall psi = psi_w");
        GFT_NEAR(o->y, o->x * tan(gf_rad(5.0)), 1e-12 * o->x, "wall node on the wall");
    }
    /* beta-line N is the plain march's initial curve: its axis end is the last Cauchy axis node */
    GFT_NEAR(t.below.axis[0].x, t.axis[t.n].x, 1e-12, "hand-over at the axis");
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
    gf_moc_trans_scene s = verification(40);
    gf_status st;
    size_t i;
    double sp = sin(gf_rad(30.0)), worst = 0;
    s.shear = GF_MOC_TRANS_JANSSEN;
    s.corner_tol = 0.1;
    s.regions = 1;
    st = gf_moc_trans_create(&s, NULL, &t);
    /* the plain march below stops at the incompatible corner (a status, GF_EMESH); the Cauchy
       field is kept */
    GFT_CHECK(st == GF_EMESH && strstr(t.why, "below") && t.n_cauchy == (size_t)41 * 41, "%s: %s",
              gf_status_name(st), t.why);
    if (t.n_cauchy) {
        GFT_REL(t.sigma_v, 1800 * 9.81 * 10, 1e-12, "hydrostatic sigma_v without wall friction");
        for (i = 0; i < t.n_cauchy; i++) {
            const gf_moc_node *v = &t.cauchy[i];
            double pe = ((double)t.sigma_v + 1800 * 9.81 * (7 - (double)v->x)) / (1 - sp);
            double e = fabs((double)v->p - pe) / pe;
            if (e > worst) worst = e;
            GFT_NEAR(v->psi, 0, 1e-12, "psi = 0");
        }
        printf("# Cauchy march, exact uniform-psi field: max rel error in p %.3g over %lu nodes\n", worst,
               (unsigned long)t.n_cauchy);
        GFT_CHECK(worst < 1e-12, "max rel error %g", worst);
    }
    gf_moc_trans_destroy(&t);
}

/* Refinement: nested nodes (node (j, k) of n and (2j, 2k) of 2n are the same point in the
   limit, DESIGN sec. 5): the last wall node of the first region below (its wall corner), the
   middle wall node, and the axis end of beta-line N, n = 20, 40, 80, 160. The scheme is
   second order (DESIGN sec. 5): accept an observed order >= 1.8 on the last triple. */
static double order(const double *v) {
    return log(fabs(v[1] - v[2]) / fabs(v[2] - v[3])) / log(2.0);
}

static void test_refinement(void) {
    double pw[4], xw[4], pm[4], pa[4], xa[4];
    int i, n = 20;
    for (i = 0; i < 4; i++, n *= 2) {
        gf_moc_trans t;
        gf_moc_trans_scene s = verification(n);
        gf_status st;
        s.regions = 1;
        st = gf_moc_trans_create(&s, NULL, &t);
        GFT_CHECK(st == GF_OK, "n %d: %s %s", n, gf_status_name(st), t.why);
        if (st != GF_OK) { gf_moc_trans_destroy(&t); return; }
        pw[i] = t.below.wall[t.below.n_wall - 1].p;
        xw[i] = t.below.wall[t.below.n_wall - 1].x;
        pm[i] = t.below.wall[(t.below.n_wall - 1) / 2].p;
        pa[i] = t.axis[n].p;
        xa[i] = t.axis[n].x;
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
    gf_moc_trans_scene s;
    gf_moc_disc_node o;
    gft_failing_alloc fa;
    gf_allocator al;
    char why[128];
    GFT_CHECK(gf_moc_trans_create(NULL, NULL, &t) == GF_EINVAL && t.why[0], "NULL scene");
    GFT_CHECK(gf_moc_trans_create(&s, NULL, NULL) == GF_EINVAL, "NULL result");
    s = verification(10); s.h_bin = 0;
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_EINVAL && strstr(t.why, "h_bin"), "h_bin 0: %s", t.why);
    s = verification(10); s.k_janssen = 0;
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_EINVAL && strstr(t.why, "k_janssen"), "K 0: %s", t.why);
    s = verification(10); s.phi_wb = s.base.phi;
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_EINVAL && strstr(t.why, "phi_wb"), "phi_wb = phi: %s", t.why);
    s = verification(10); s.shear = 7;
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_EINVAL && strstr(t.why, "shear"), "shear 7: %s", t.why);
    s = verification(10); s.x_t = -1;
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_EINVAL && strstr(t.why, "x_t"), "x_t < 0: %s", t.why);
    s = verification(10); s.regions = -2;
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_EINVAL && strstr(t.why, "regions"), "regions: %s", t.why);
    s = verification(10); s.corner_tol = (gf_real)NAN;
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_EINVAL, "corner_tol NaN: %s", t.why);
    s = verification(10); s.base.n = -3;
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_EINVAL && strstr(t.why, "n ="), "n < 0: %s", t.why);
    s = verification(10); s.base.phi_w = gf_rad(40.0);
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_ENOSOLUTION, "phi_w > phi: %s", t.why);
    /* |T/S| = tan(phi_wb) K > tan phi at the wall: no yield state carries the Janssen traction */
    s = gf_moc_trans_scene_defaults(); s.k_janssen = 10; s.phi_wb = gf_rad(29.0);
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_ENOSOLUTION && t.fail_b > 0 && strstr(t.why, "tan phi"), "|T/S| > tan phi: %s", t.why);
    gf_moc_trans_destroy(&t);
    s = verification(10);
    GFT_CHECK(gf_moc_trans_plane_point(&s, -0.1, &o, why) == GF_EINVAL && strstr(why, "outside"), "y < 0: %s", why);
    GFT_CHECK(gf_moc_trans_plane_point(&s, 100, &o, why) == GF_EINVAL, "y > b");
    GFT_CHECK(gf_moc_trans_plane_point(NULL, 0, &o, why) == GF_EINVAL, "NULL scene");
    /* beta-lines crossing in the Cauchy march: a status naming the node, no field */
    s = verification(20); s.base.theta_w = gf_rad(15.0);
    GFT_CHECK(gf_moc_trans_create(&s, NULL, &t) == GF_EMESH && t.fail_b > 0 && t.n_cauchy == 0, "theta_w 15: %s", t.why);
    gf_moc_trans_destroy(&t);
    /* allocator failures: first (Cauchy block) and second (the plain march below) */
    for (fa.fail_at = 1; fa.fail_at <= 2; fa.fail_at++) {
        gf_status st;
        fa.calls = fa.live = 0;
        al.alloc_fn = gft_fail_alloc; al.free_fn = gft_fail_free; al.user = &fa;
        s = verification(10);
        st = gf_moc_trans_create(&s, &al, &t);
        GFT_CHECK(st == GF_ENOMEM, "allocation %ld fails: %s (%s)", fa.fail_at, gf_status_name(st), t.why);
        gf_moc_trans_destroy(&t);
        GFT_CHECK(fa.live == 0, "allocation %ld: %ld blocks leaked", fa.fail_at, fa.live);
    }
}

int main(void) {
    GFT_RUN(test_plane_jump_case1);
    GFT_RUN(test_verification_march);
    GFT_RUN(test_cauchy_exact);
    GFT_RUN(test_refinement);
    GFT_RUN(test_bad_input);
    return gft_summary("test_moc_transition");
}
