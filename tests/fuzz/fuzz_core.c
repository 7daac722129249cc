/* libFuzzer harness: the core of granflow.h (base layer and the constitutive section):
   gf_solve2, size arithmetic, stresses, Mohr-Coulomb, wall conditions, kinematics, tangents
   (gf_ds_tangent, gf_ds_loading, gf_ds_stress_rate) on decoded (often hostile) reals.
   Oracle: see gf_fuzz.h. Run by tests/check_fuzz.sh. */
#define GRANFLOW_IMPLEMENTATION
#include "granflow.h"
#include "gf_fuzz.h"

static void fuzz_solve2(gff_in *in) {
    gf_real c[6], xy[2];
    int k;
    gf_status st;
    for (k = 0; k < 6; k++) c[k] = gff_real(in, -10, 10);
    gff_fill(xy, 2);
    st = gf_solve2(c[0], c[1], c[2], c[3], c[4], c[5], &xy[0], &xy[1]);
    gff_status(st, "gf_solve2");
    if (st == GF_OK) gff_finite(xy, 2, "gf_solve2 x,y");
    else gff_untouched_or_finite(xy, 2, "gf_solve2 x,y");
    if (st != GF_OK && st != GF_ESINGULAR && st != GF_ENONFINITE) {
        gff_fail("%s%s: status %ld is not GF_OK/GF_ESINGULAR/GF_ENONFINITE (%g)", "gf_solve2", "", (long)st, 0.0);
    }
}

static void fuzz_sizes(gff_in *in) {
    size_t a = (size_t)gff_u64(in), b = (size_t)gff_u64(in), r = 0;
    if (gf_size_mul(a, b, &r)) {
        if (a != 0 && r / a != b) gff_fail("%s%s: gf_size_mul wrong (%ld, %g)", "", "", 0, 0.0);
    } else if (a == 0 || b <= (size_t)-1 / a) {
        gff_fail("%s%s: gf_size_mul false overflow (%ld, %g)", "", "", 0, 0.0);
    }
    if (gf_size_add(a, b, &r)) {
        if (r < a) gff_fail("%s%s: gf_size_add wrapped (%ld, %g)", "", "", 0, 0.0);
    } else if (b <= (size_t)-1 - a) {
        gff_fail("%s%s: gf_size_add false overflow (%ld, %g)", "", "", 0, 0.0);
    }
}

static void fuzz_wall(gff_in *in) {
    gf_real phi = gff_real(in, 0, 1.6), phi_w = gff_real(in, 0, 1.6), out = GFF_SENTINEL;
    int passive = (int)(gff_u8(in) & 1u);
    gf_status st = gf_wall_psi_bar(phi, phi_w, passive, &out);
    gff_status(st, "gf_wall_psi_bar");
    if (st == GF_OK) gff_finite(&out, 1, "gf_wall_psi_bar");
    else gff_untouched_or_finite(&out, 1, "gf_wall_psi_bar");
    gff_status(gf_wall_psi_bar(phi, phi_w, passive, NULL), "gf_wall_psi_bar(NULL)");
}

/* a stress state: mostly compressive magnitudes of a hopper (1e1..1e6 Pa), sometimes hostile */
static void get_stress(gff_in *in, gf_real s[3]) {
    s[0] = gff_real(in, -1e6, 1e3);
    s[1] = gff_real(in, -1e6, 1e3);
    s[2] = gff_real(in, -5e5, 5e5);
}

/* the status must be listed; GF_OK: outputs finite; otherwise untouched or finite */
static void check_out(gf_status st, const char *fn, const gf_real *x, size_t n) {
    gff_status(st, fn);
    if (st == GF_OK) gff_finite(x, n, fn);
    else gff_untouched_or_finite(x, n, fn);
}

static void fuzz_stress(gff_in *in) {
    gf_real s[3], o[3], t[3];
    gf_status st;
    get_stress(in, s);
    gff_fill(o, 3);
    st = gf_stress_to_pqpsi(s, &o[0], &o[1], &o[2]);
    check_out(st, "gf_stress_to_pqpsi", o, 3);
    if (st == GF_OK && o[1] < GF_R(0.0)) gff_fail("%s%s: q < 0 (%ld, %g)", "gf_stress_to_pqpsi", "", 0, (double)o[1]);
    gff_fill(t, 3);
    st = gf_stress_from_pqpsi(gff_real(in, -1e6, 1e6), gff_real(in, 0, 1e6), gff_real(in, -4, 4), t);
    check_out(st, "gf_stress_from_pqpsi", t, 3);
    gff_fill(o, 3);
    st = gf_stress_principal(s, &o[0], &o[1]);
    check_out(st, "gf_stress_principal", o, 2);
    if (st == GF_OK && o[0] < o[1]) gff_fail("%s%s: s1 < s2 (%ld, %g)", "gf_stress_principal", "", 0, (double)o[0]);
    gff_fill(o, 3);
    st = gf_stress_traction(s, gff_real(in, -7, 7), &o[0], &o[1]);
    check_out(st, "gf_stress_traction", o, 2);
    gff_fill(o, 3);
    st = gf_stress_spin(s, gff_real(in, -10, 10), o);
    check_out(st, "gf_stress_spin", o, 3);
}

static void fuzz_yield(gff_in *in) {
    gf_real s[3], phi, o[3], f;
    gf_status st;
    int apex = -7;
    get_stress(in, s);
    phi = gff_real(in, 0, 1.6);
    GFF_T("yield s = %a %a %a phi = %a\n", (double)s[0], (double)s[1], (double)s[2], (double)phi);
    f = gf_mc_yield(s, phi);
    if (!GF_ISFINITE(f)) gff_fail("%s%s: gf_mc_yield not finite (%ld, %g)", "", "", 0, (double)f);
    gff_fill(o, 3);
    st = gf_mc_yield_checked(s, phi, &o[0]);
    check_out(st, "gf_mc_yield_checked", o, 1);
    gff_fill(o, 3);
    st = gf_mc_gradient(s, phi, o);
    check_out(st, "gf_mc_gradient", o, 3);
    memcpy(o, s, sizeof o);
    st = gf_mc_return_ex(o, phi, &apex);
    gff_status(st, "gf_mc_return_ex");
    if (st == GF_OK) {
        gf_real fy = gf_mc_yield(o, phi), p = -(o[0] + o[1]) / GF_R(2.0);
        gff_finite(o, 3, "gf_mc_return_ex");
        if (apex != 0 && apex != 1) gff_fail("%s%s: at_apex = %ld (%g)", "gf_mc_return_ex", "", (long)apex, 0.0);
        /* back on the cone, to rounding relative to p (the function's promise) */
        if (!(GF_FABS(fy) <= GF_R(64.0) * GF_REAL_EPSILON * (GF_FABS(p) + GF_FABS(s[0]) + GF_FABS(s[1]) + GF_FABS(s[2]))))
            gff_fail("%s%s: f = %ld? %g after the return", "gf_mc_return_ex", "", 0, (double)fy);
    } else if (memcmp(o, s, sizeof o) != 0) {
        gff_fail("%s%s: s changed on failure (%ld, %g)", "gf_mc_return_ex", "", 0, 0.0);
    }
}

static void fuzz_wall2(gff_in *in) {
    gf_real s[3], o[2];
    gf_status st;
    gf_real tw = gff_real(in, 0, 1.6), phi = gff_real(in, 0, 1.6), phiw = gff_real(in, 0, 1.6);
    gff_fill(o, 2);
    st = gf_wall_psi(tw, phi, phiw, (int)(gff_u8(in) & 1u), &o[0]);
    check_out(st, "gf_wall_psi", o, 1);
    get_stress(in, s);
    gff_fill(o, 2);
    st = gf_wall_traction(s, tw, &o[0], &o[1]);
    check_out(st, "gf_wall_traction", o, 2);
}

static void fuzz_kinematics(gff_in *in) {
    gf_real g[4], s[3], sr[3], ep[3], o[3], phi, nu;
    gf_ds_char_coef cc;
    gf_ds_char_point pt;
    gf_status st;
    int k;
    for (k = 0; k < 4; k++) g[k] = gff_real(in, -10, 10);
    phi = gff_real(in, 0, 1.6);
    nu = gff_real(in, 0, 1.6);
    gff_fill(o, 3);
    st = gf_ds_velocity_residuals(g, gff_real(in, -4, 4), gff_real(in, -10, 10), phi, nu, o);
    check_out(st, "gf_ds_velocity_residuals", o, 2);
    get_stress(in, s);
    for (k = 0; k < 3; k++) sr[k] = gff_real(in, -1e5, 1e5);
    for (k = 0; k < 3; k++) ep[k] = gff_real(in, -10, 10);
    gff_fill(o, 3);
    st = gf_ds_flow_residuals(s, sr, ep, phi, nu, o);
    check_out(st, "gf_ds_flow_residuals", o, 2);
    gff_fill(o, 3);
    st = gf_ds_char_angles(gff_real(in, -4, 4), phi, &o[0], &o[1]);
    check_out(st, "gf_ds_char_angles", o, 2);
    gff_fill(o, 3);
    st = gf_ds_char_velocity(gff_real(in, -10, 10), gff_real(in, -10, 10), gff_real(in, -4, 4), phi, &o[0], &o[1]);
    check_out(st, "gf_ds_char_velocity", o, 2);
    cc.c_phi_nu = cc.s_phi_nu = cc.c_nu = cc.s_nu = cc.eps = GFF_SENTINEL;
    st = gf_ds_char_coefficients(phi, nu, &cc);
    check_out(st, "gf_ds_char_coefficients", &cc.c_phi_nu, 5);
    {
        gf_real *f = &pt.v_alpha;
        for (k = 0; k < (int)(sizeof pt / sizeof(gf_real)); k++) f[k] = gff_real(in, -10, 10);
    }
    gff_fill(o, 3);
    st = gf_ds_char_residuals(&pt, phi, nu, o);
    check_out(st, "gf_ds_char_residuals", o, 2);
}

static void fuzz_tangent(gff_in *in) {
    gf_real s[3], e[3], D[9], H[9], sr[3], E, poisson, phi, nu, tol;
    gf_status st;
    int k, pl = -7, ld;
    get_stress(in, s);
    if (gff_u8(in) & 1u) { /* often exactly on the yield surface, where H is used */
        gf_real p = gff_real(in, 0, 1e6), psi = gff_real(in, -2, 2);
        phi = gff_real(in, 0.05, 1.5);
        if (gf_stress_from_pqpsi(p, p * GF_SIN(phi), psi, s) != GF_OK) get_stress(in, s);
    } else {
        phi = gff_real(in, 0, 1.6);
    }
    for (k = 0; k < 3; k++) e[k] = gff_real(in, -1, 1);
    E = gff_real(in, 0, 1e9);
    poisson = gff_real(in, -1, 0.5);
    nu = gff_real(in, 0, 1.6);
    tol = gff_real(in, 0, 0.1);
    gff_fill(D, 9);
    st = gf_elastic_matrix(E, poisson, D);
    check_out(st, "gf_elastic_matrix", D, 9);
    gff_fill(H, 9);
    st = gf_ds_tangent(s, E, poisson, phi, nu, H);
    check_out(st, "gf_ds_tangent", H, 9);
    ld = gf_ds_loading(s, e, E, poisson, phi, nu, tol);
    if (ld != 0 && ld != 1) gff_status(ld, "gf_ds_loading");
    if (ld < 0 && ld != GF_EINVAL) gff_fail("%s%s: gf_ds_loading returned %ld (%g)", "", "", (long)ld, 0.0);
    gff_fill(sr, 3);
    st = gf_ds_stress_rate(s, e, E, poisson, phi, nu, tol, sr, &pl);
    check_out(st, "gf_ds_stress_rate", sr, 3);
    if (st == GF_OK && pl != 0 && pl != 1) gff_fail("%s%s: *plastic = %ld (%g)", "gf_ds_stress_rate", "", (long)pl, 0.0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    gff_in in = gff_begin(data, size);
    while (gff_left(&in)) {
        switch (gff_u8(&in) % 8) {
        case 0: fuzz_solve2(&in); break;
        case 1: fuzz_sizes(&in); break;
        case 2: fuzz_wall(&in); break;
        case 3: fuzz_stress(&in); break;
        case 4: fuzz_yield(&in); break;
        case 5: fuzz_wall2(&in); break;
        case 6: fuzz_kinematics(&in); break;
        default: fuzz_tangent(&in); break;
        }
    }
    return 0;
}
