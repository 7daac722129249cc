/* EN 1991-4 symmetrical silo loads (granflow.h, gf_en1991_*): the worked example, three open
   calculators (numbers committed with where they came from: docs/en1991.md), the slice
   equilibrium of the bin and the hopper for every plan shape and class, the discharge factor
   EN 1991-4 (6.21) against the kit's own radial stress field at the wall, the frictionless and
   n = 1 limits, and bad input. Cost: well under 0.1 s. */
#ifndef GFT_SHARED_IMPL /* tests/run_job.sh links the implementation built once */
#define GRANFLOW_IMPLEMENTATION
#endif
#include "granflow.h"
#include "gf_test.h"

#define D2R(d) ((d) * 3.14159265358979323846 / 180.0)
/* Peers computed in IEEE double from the same inputs: agreement to rounding (~1e-15 relative);
   the issue asks for 1e-10. */
#define PEER_TOL 1e-10

static gf_en1991_params circ(double d, double h, double gamma, double K, double mu, double phr) {
    gf_en1991_params p = gf_en1991_params_defaults();
    p.d_c = (gf_real)d;
    p.h_c = (gf_real)h;
    p.gamma = (gf_real)gamma;
    p.K = (gf_real)K;
    p.mu = (gf_real)mu;
    p.phi_r = (gf_real)D2R(phr);
    return p;
}
static void add_hopper(gf_en1991_params *p, gf_en1991_hopper_shape h, double beta_deg, double hh,
                       double mu_h, double phi_i_deg) {
    p->hopper = h;
    p->beta = (gf_real)D2R(beta_deg);
    p->h_h = (gf_real)hh;
    p->mu_h = (gf_real)mu_h;
    p->phi_i = (gf_real)D2R(phi_i_deg);
}

/* Dlubal knowledge base 001450 (circular cement silo): z0 = 6.07 m (2 decimals), p_vf(8 m) =
   69.24 kPa (the exact value; 69.27 with z0 rounded), an intermediate silo. */
static void test_worked_example(void) {
    gf_en1991_params p = gf_en1991_params_defaults();
    gf_en1991 en;
    GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK, "loads: %s", en.why);
    GFT_NEAR(en.z0, 6.07, 0.005, "z0 (published to 2 decimals)");
    GFT_NEAR(en.p_vf_t / 1000, 69.24, 0.005, "p_vf(h_c) kPa (published to 2 decimals)");
    GFT_CHECK(en.slenderness == GF_EN1991_INTERMEDIATE, "class %d", (int)en.slenderness);
    GFT_NEAR(en.C_h, 1.09, 1e-15, "C_h = 1 + 0.15 (8/5 - 1)");
    GFT_NEAR(en.C_w, 1.06, 1e-15, "C_w = 1 + 0.1 (8/5 - 1)");
}

/* keipalahniuk/silo-calcs (Python, sample/silo_calcs.py at 68517f7), run here with CPython 3.11:
   circular slender silo d_c 4 m, h_c 12 m, gamma 16 kN/m^3 (so kPa below), K 0.54, mu 0.43;
   conical hopper beta 20 deg, h_h = 2/tan 20, mu_h = mu, phi_i 28 deg, C_b 1. Tuples:
   (p_hf, p_wf, p_vf, n_zSk, p_he, p_we) at z and (p_v, p_nf, p_tf, p_v, p_ne, p_te) at x. */
static void test_silo_calcs(void) {
    static const double z3[6] = {18.668778889559523, 8.027574922510594, 34.571812758443556,
                                 13.428187241556444, 21.469095722993448, 8.830332414761655};
    static const double z12[6] = {34.91561939450784, 15.013716339638371, 64.65855443427378,
                                  127.34144556572622, 40.15296230368401, 16.51508797360221};
    static const double x1[6] = {16.610747567307335, 14.8115311368467, 6.368958388844081,
                                 17.993571287571292, 15.644878044743699, 6.727297559239791};
    static const double xh[6] = {64.65855443427378, 57.65497238376183, 24.791638125017585,
                                 64.65855443427378, 56.21870069630708, 24.174041299412043};
    double hh = 2.0 / tan(D2R(20.0));
    gf_en1991_params p = circ(4, 12, 16, 0.54, 0.43, 30);
    gf_en1991 en;
    gf_en1991_bin_point b;
    gf_en1991_hopper_point h;
    int k;
    add_hopper(&p, GF_EN1991_HOPPER_CONICAL, 20, hh, 0.43, 28);
    GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK, "loads: %s", en.why);
    GFT_REL(en.z0, 4.306632213608958, PEER_TOL, "z0");
    GFT_CHECK(en.steep == 1, "steep");
    for (k = 0; k < 2; k++) {
        const double *v = k ? z12 : z3;
        gf_en1991_bin_at(&en, k ? 12.0 : 3.0, &b);
        GFT_REL(b.p_hf, v[0], PEER_TOL, "p_hf");
        GFT_REL(b.p_wf, v[1], PEER_TOL, "p_wf");
        GFT_REL(b.p_vf, v[2], PEER_TOL, "p_vf");
        GFT_REL(b.n_zsk, v[3], PEER_TOL, "n_zSk");
        GFT_REL(b.p_he, v[4], PEER_TOL, "p_he");
        GFT_REL(b.p_we, v[5], PEER_TOL, "p_we");
    }
    for (k = 0; k < 2; k++) {
        const double *v = k ? xh : x1;
        gf_en1991_hopper_at(&en, k ? hh : 1.0, &h);
        GFT_REL(h.p_v_fill, v[0], PEER_TOL, "p_v filling");
        GFT_REL(h.p_nf, v[1], PEER_TOL, "p_nf");
        GFT_REL(h.p_tf, v[2], PEER_TOL, "p_tf");
        GFT_REL(h.p_v_dis, v[3], PEER_TOL, "p_v discharge");
        GFT_REL(h.p_ne, v[4], PEER_TOL, "p_ne");
        GFT_REL(h.p_te, v[5], PEER_TOL, "p_te");
    }
    /* shallow (beta 35 deg): silo-calcs overwrites mu with mu_heff (6.26) before it computes
       p_vft, so its bin Janssen runs with mu_heff: 12% off EN; with the bin mu set to
       mu_heff = (1 - K)/(2 tan beta) here, every filling value agrees. Its discharge takes F_e
       with mu_heff (50.733 kPa), EN 1991-4 6.4.3 the filling loads. */
    add_hopper(&p, GF_EN1991_HOPPER_CONICAL, 35, 2.0 / tan(D2R(35.0)), 0.43, 28);
    GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK, "loads: %s", en.why);
    GFT_CHECK(en.steep == 0, "shallow");
    gf_en1991_hopper_at(&en, 1.0, &h);
    GFT_CHECK(fabs(h.p_nf / 51.808599810967515 - 1) > 0.1, "EN p_nf vs silo-calcs' (its mu bug)");
    GFT_REL(h.p_ne, h.p_nf, 1e-15, "shallow discharge = filling (EN 1991-4 6.4.3)");
    p.mu = (gf_real)((1 - 0.54) / (2 * tan(D2R(35.0))));
    GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK, "loads: %s", en.why);
    gf_en1991_hopper_at(&en, 1.0, &h);
    GFT_REL(h.p_v_fill, 55.342974461070305, PEER_TOL, "shallow p_v, bin mu = mu_heff");
    GFT_REL(h.p_nf, 51.808599810967515, PEER_TOL, "shallow p_nf, bin mu = mu_heff");
    GFT_REL(h.p_tf, 17.017780166990622, PEER_TOL, "shallow p_tf, bin mu = mu_heff");
    GFT_CHECK(fabs(h.p_ne / 50.73341820270049 - 1) > 0.02, "silo-calcs' shallow discharge");
}

/* S. Thanheiser, sandTES engineering manual, @Silo/Silo.m (doi:10.5281/zenodo.10207330), its
   cylinder and hopper formulas evaluated in CPython (MATLAB is not installed here): T1 the
   worked example with a steep cone (beta 25, mu_h 0.35, phi_i 30), T2 a squat silo d_c 10,
   h_c 6, gamma 9 kN, K 0.5, mu 0.4, phi_r 30 with a shallow cone (beta 50, mu_h 0.4, phi_i 32). */
static void test_thanheiser(void) {
    gf_en1991_params p = gf_en1991_params_defaults();
    gf_en1991 en;
    gf_en1991_bin_point b;
    gf_en1991_hopper_point h;
    double hh = 2.5 / tan(D2R(25.0));
    add_hopper(&p, GF_EN1991_HOPPER_CONICAL, 25, hh, 0.35, 30);
    GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK, "loads: %s", en.why);
    GFT_REL(en.h0, 0.6054521066711341, PEER_TOL, "T1 h0");
    gf_en1991_bin_at(&en, 8.0, &b);
    GFT_REL(b.p_hf, 32128.619407245584, PEER_TOL, "T1 p_hf(8)");
    GFT_REL(b.p_vf, 69242.75574272107, PEER_TOL, "T1 p_vf(8)");
    GFT_REL(b.p_he, 35020.19515389769, PEER_TOL, "T1 p_he(8)");
    GFT_REL(b.p_we, 15597.802149829588, PEER_TOL, "T1 p_we(8)");
    gf_en1991_bin_at(&en, 3.0, &b);
    GFT_REL(b.p_hf, 18854.07478152211, PEER_TOL, "T1 p_hf(3)");
    GFT_REL(b.p_vf, 38458.185466812145, PEER_TOL, "T1 p_vf(3)");
    GFT_REL(en.F_f, 0.9142480175204867, PEER_TOL, "T1 F_f");
    GFT_REL(en.n_f, 1.200923875485353, PEER_TOL, "T1 n_f");
    GFT_REL(en.F_e, 1.0585294001523888, PEER_TOL, "T1 F_e");
    GFT_REL(en.n_e, 1.7060753372375181, PEER_TOL, "T1 n_e (S = 2: both forms)");
    gf_en1991_hopper_at(&en, 1.0, &h);
    GFT_REL(h.p_nf, 29275.22016091513, PEER_TOL, "T1 p_nf(1)");
    GFT_REL(h.p_tf, 10246.327056320295, PEER_TOL, "T1 p_tf(1)");
    GFT_REL(h.p_ne, 20834.882120785045, PEER_TOL, "T1 p_ne(1)");
    GFT_REL(h.p_te, 7292.208742274765, PEER_TOL, "T1 p_te(1)");
    gf_en1991_hopper_at(&en, hh, &h);
    GFT_REL(h.p_nf, 63305.052165438035, PEER_TOL, "T1 p_nf(h_h)");
    GFT_REL(h.p_ne, 73295.49270124092, PEER_TOL, "T1 p_ne(h_h)");
    p = circ(10, 6, 9000, 0.5, 0.4, 30);
    add_hopper(&p, GF_EN1991_HOPPER_CONICAL, 50, 5.0 / tan(D2R(50.0)), 0.4, 32);
    GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK, "loads: %s", en.why);
    GFT_CHECK(en.slenderness == GF_EN1991_SQUAT && en.steep == 0, "T2 squat, shallow");
    GFT_CHECK(en.C_h == 1 && en.C_w == 1, "T2 squat C_h = C_w = 1");
    gf_en1991_bin_at(&en, 6.0, &b);
    GFT_REL(b.p_hf, 23057.56252862048, PEER_TOL, "T2 p_hf(6)");
    GFT_REL(b.p_vf, 43338.59763010466, PEER_TOL, "T2 p_vf(6)");
    gf_en1991_bin_at(&en, 2.0, &b);
    GFT_REL(b.p_hf, 6629.07001560828, PEER_TOL, "T2 p_hf(2)");
    GFT_REL(b.p_vf, 17430.26086984586, PEER_TOL, "T2 p_vf(2)");
    GFT_REL(en.F_f, 0.9700648388190227, PEER_TOL, "T2 F_f");
    GFT_REL(en.n_f, 0.2816352764167389, PEER_TOL, "T2 n_f");
    gf_en1991_hopper_at(&en, 2.0, &h);
    GFT_REL(h.p_nf, 51204.12624312658, PEER_TOL, "T2 p_nf(2)");
    GFT_REL(h.p_tf, 10741.340861340599, PEER_TOL, "T2 p_tf(2)");
    GFT_REL(h.p_ne, 51204.12624312658, PEER_TOL, "T2 p_ne(2) = filling");
}

/* arturopala/encalmo (Scala), CircularSilos.scala at 2b1103f, its formulas evaluated in CPython
   with K_u = K_l = 0.54, mu_l = mu_u = 0.43 and its C_b = 1.2 (the silo of test_silo_calcs).
   The bin and the filling agree; its discharge uses cos(beta + eps) in F_e (0.99169 against
   (6.21)'s cos(2 beta + eps)) and the filling p_v for p_ne. */
static void test_encalmo(void) {
    gf_en1991_params p = circ(4, 12, 16000, 0.54, 0.43, 30);
    gf_en1991 en;
    gf_en1991_bin_point b;
    gf_en1991_hopper_point h;
    double fe_peer = 0.9916902172421949;
    add_hopper(&p, GF_EN1991_HOPPER_CONICAL, 20, 2.0 / tan(D2R(20.0)), 0.43, 28);
    p.C_b = 1.2;
    GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK, "loads: %s", en.why);
    gf_en1991_bin_at(&en, 3.0, &b);
    GFT_REL(b.p_hf, 18668.77888955952, PEER_TOL, "p_hf(3)");
    GFT_REL(b.p_vf, 34571.81275844354, PEER_TOL, "p_vf(3)");
    GFT_REL(b.p_he, 21469.095722993443, PEER_TOL, "p_he(3)");
    GFT_REL(b.p_we, 8830.332414761653, PEER_TOL, "p_we(3)");
    GFT_REL(en.p_vft, 77590.26532112852, PEER_TOL, "p_vft = 1.2 p_vf(h_c)");
    GFT_REL(en.F_f, 0.8916835968296943, PEER_TOL, "F_f");
    GFT_REL(en.n_f, 1.8902644645847804, PEER_TOL, "n_f");
    gf_en1991_hopper_at(&en, 1.0, &h);
    GFT_REL(h.p_nf, 15271.934904440413, PEER_TOL, "p_nf(1)");
    GFT_REL(h.p_tf, 6566.932008909377, PEER_TOL, "p_tf(1)");
    {
        double si = sin(D2R(28.0)), e = (double)en.eps, beta = D2R(20.0);
        double fe_b = (1 + si * cos(e)) / (1 - si * cos(beta + e));
        GFT_REL(fe_b, fe_peer, PEER_TOL, "encalmo's F_e is (6.21) with cos(beta + eps)");
        printf("# encalmo F_e %.6f vs EN (6.21) %.6f (%+.1f%%)\n", fe_peer, (double)en.F_e,
               100 * (fe_peer / (double)en.F_e - 1));
        GFT_CHECK(fabs(fe_peer / (double)en.F_e - 1) > 0.05, "the cos(beta + eps) form differs");
    }
}

/* 5-point central difference of a bin quantity (0 p_vf, 1 n_zsk) at z. */
static double bin_val(const gf_en1991 *en, double z, int which) {
    gf_en1991_bin_point b;
    gf_en1991_bin_at(en, (gf_real)z, &b);
    return which ? (double)b.n_zsk : (double)b.p_vf;
}
static double bin_deriv(const gf_en1991 *en, double z, double h, int which) {
    return (bin_val(en, z - 2 * h, which) - 8 * bin_val(en, z - h, which) +
            8 * bin_val(en, z + h, which) - bin_val(en, z + 2 * h, which)) /
           (12 * h);
}

/* Vertical equilibrium of a horizontal slice, dp_vf/dz = gamma - (U/A) mu p_hf, and of the
   wall's friction resultant, dn_zSk/dz = p_wf, for each plan shape and class at 7 depths (the
   squat/intermediate ones below h0). Tolerance 1e-8 gamma: 5-point stencil with h = h_c/400,
   truncation ~ (h/z0)^4 gamma ~ 1e-10 gamma, rounding ~ eps p_vf / h ~ 1e-12 gamma. */
static void test_slice_equilibrium(void) {
    static const gf_en1991_shape shapes[3] = {GF_EN1991_CIRCULAR, GF_EN1991_RECTANGULAR,
                                              GF_EN1991_PLANAR};
    static const double hc[3] = {3.0, 6.0, 15.0}; /* d_c 4: squat, intermediate, slender */
    int s, c, k, classes = 0;
    for (s = 0; s < 3; s++)
        for (c = 0; c < 3; c++) {
            gf_en1991_params p = circ(4, hc[c], 15000, 0.5, 0.45, 32);
            gf_en1991 en;
            p.shape = shapes[s];
            p.b = 6;
            GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK, "loads: %s", en.why);
            GFT_CHECK((int)en.slenderness == c + 1, "shape %d, h_c %g: class %d, want %d", s,
                      hc[c], (int)en.slenderness, c + 1);
            classes |= 1 << (int)en.slenderness;
            for (k = 1; k <= 7; k++) {
                double z = en.h0 + (hc[c] - en.h0) * k / 8.0, h = hc[c] / 400;
                gf_en1991_bin_point b;
                gf_en1991_bin_at(&en, (gf_real)z, &b);
                GFT_NEAR(bin_deriv(&en, z, h, 0),
                         15000 - (double)(en.U / en.A) * 0.45 * (double)b.p_hf, 1e-8 * 15000,
                         "dp_v/dz = gamma - (U/A) mu p_h");
                GFT_NEAR(bin_deriv(&en, z, h, 1), (double)b.p_wf, 1e-8 * 15000,
                         "dn_zSk/dz = p_wf");
            }
        }
    GFT_CHECK(classes == 14, "all three classes seen (%d)", classes);
}

/* The hopper slice, A ~ x^S and wall area P dx / cos(beta), P/A = S/(x tan beta):
   d(p_v A)/dx = -gamma A + F p_v (tan beta + mu) P, i.e. dp_v/dx = -gamma + S (F (1 + mu cot beta)
   - 1) p_v / x. Slice equilibrium holds for the filling (6.18) and the derived discharge exponent
   for every S; the printed (6.8) misses it by (2 - S) p_v/x. Tolerance 1e-8 gamma: h = h_h/4000,
   truncation (h/x)^4 p_v/x <= 1e-6 Pa/m at x >= h_h/8, rounding eps p_v/h ~ 1e-8 Pa/m. */
static void test_hopper_equilibrium(void) {
    static const gf_en1991_hopper_shape hs[3] = {GF_EN1991_HOPPER_CONICAL, GF_EN1991_HOPPER_WEDGE,
                                                 GF_EN1991_HOPPER_RECTANGULAR};
    static const gf_en1991_shape ps[3] = {GF_EN1991_CIRCULAR, GF_EN1991_PLANAR,
                                          GF_EN1991_RECTANGULAR};
    int s, f, k;
    for (s = 0; s < 3; s++)
        for (f = 0; f < 2; f++) {
            gf_en1991_params p = circ(4, 10, 15000, 0.5, 0.45, 32);
            gf_en1991_config cfg;
            gf_en1991 en;
            double hh = 2.0 / tan(D2R(20.0)), cb = 1 / tan(D2R(20.0)), worst = 0;
            p.shape = ps[s];
            p.b = 7;
            add_hopper(&p, hs[s], 20, hh, 0.3, 30);
            cfg.n_form = f ? GF_EN1991_N_PRINTED : GF_EN1991_N_DERIVED;
            GFT_CHECK(gf_en1991_loads(&p, &cfg, &en) == GF_OK, "loads: %s", en.why);
            for (k = 1; k <= 7; k++) {
                double x = hh * k / 8.0, h = hh / 4000, d[2], v[2], F[2], r[2];
                gf_en1991_hopper_point a[4], m;
                int j, q;
                for (j = 0; j < 4; j++)
                    gf_en1991_hopper_at(&en, (gf_real)(x + (j < 2 ? j - 2 : j - 1) * h), &a[j]);
                gf_en1991_hopper_at(&en, (gf_real)x, &m);
                d[0] = (a[0].p_v_fill - 8 * a[1].p_v_fill + 8 * a[2].p_v_fill - a[3].p_v_fill) / (12 * h);
                d[1] = (a[0].p_v_dis - 8 * a[1].p_v_dis + 8 * a[2].p_v_dis - a[3].p_v_dis) / (12 * h);
                v[0] = m.p_v_fill;
                v[1] = m.p_v_dis;
                F[0] = en.F_f;
                F[1] = en.F_e;
                for (q = 0; q < 2; q++) {
                    r[q] = d[q] - (-15000 + (double)en.S * (F[q] * (1 + 0.3 * cb) - 1) * v[q] / x);
                    if (q == 0 || !f || s == 0) GFT_NEAR(r[q], 0, 1e-8 * 15000, "hopper slice");
                }
                if (fabs(r[1]) > worst) worst = fabs(r[1]);
            }
            if (f && s > 0) /* printed form, S < 2: off by (2 - S) p_v / x */
                GFT_CHECK(worst > 0.05 * 15000, "printed (6.8) with S = %g satisfies the slice?",
                          (double)en.S);
        }
}

/* EN 1991-4 (6.21) is the ratio of the wall pressure to the vertical stress at a wall point where
   the solid yields (Mohr-Coulomb, phi_i) and slips on the wall (phi_wh) in the passive state.
   The kit's plane radial stress field (thesis sec. 4.5.2, x up the axis) has exactly that state
   at its wall theta_w = beta: sigma_n / (-sigma_xx) there must be F_e, to the field's shooting
   tolerance (1e-14 in psi_bar_w, so ~1e-13 in F; tolerance 1e-11). The cos(beta + eps) form
   some calculators use does not satisfy it. */
static void test_fe_against_field(void) {
    static const double cases[3][3] = {{20, 30, 15}, {30, 40, 20}, {10, 35, 25}};
    int c;
    for (c = 0; c < 3; c++) {
        gf_rsf_params rp;
        gf_rsf rsf;
        gf_en1991_params p = circ(4, 10, 15000, 0.5, 0.45, 32);
        gf_en1991 en;
        gf_real x = 0, y = 0, pp = 0, psi = 0, s[3], sn = 0, tau = 0;
        double F, Fb, e, si;
        rp = gf_rsf_params_defaults(); /* plane */
        rp.theta_w = (gf_real)D2R(cases[c][0]);
        rp.phi = (gf_real)D2R(cases[c][1]);
        rp.phi_w = (gf_real)D2R(cases[c][2]);
        GFT_CHECK(gf_rsf_create(&rp, NULL, NULL, &rsf) == GF_OK, "rsf: %s", rsf.why);
        GFT_CHECK(gf_rsf_point(&rsf, 1, rp.theta_w, 1, &x, &y, &pp, &psi) == GF_OK, "point");
        gf_stress_from_pqpsi(pp, pp * sin(rp.phi), psi, s);
        gf_wall_traction(s, rp.theta_w, &sn, &tau);
        F = (double)sn / -(double)s[0];
        add_hopper(&p, GF_EN1991_HOPPER_CONICAL, cases[c][0], 5, tan(rp.phi_w), cases[c][1]);
        p.K = 0.3; /* steep for these angles, so F_e is (6.21) */
        GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK && en.steep, "loads: %s", en.why);
        GFT_REL(en.F_e, F, 1e-11, "F_e (6.21) = sigma_n/sigma_v at the wall of the radial field");
        e = (double)en.eps;
        si = sin(rp.phi);
        Fb = (1 + si * cos(e)) / (1 - si * cos(D2R(cases[c][0]) + e));
        printf("# theta_w %g phi %g phi_w %g: field %.12f, (6.21) %.12f, cos(beta+eps) %.6f\n",
               cases[c][0], cases[c][1], cases[c][2], F, (double)en.F_e, Fb);
        GFT_CHECK(fabs(Fb / F - 1) > 0.05, "cos(beta + eps) would pass too");
        gf_rsf_destroy(&rsf);
    }
}

/* mu -> 0: the loads tend to their frictionless limits (slender gamma K z, squat
   gamma K (1 + tan phi_r)(z - h0), p_vf = gamma z); mu = 1e-9 within 1e-7 relative (the first
   correction is O(z/z0) = O(1e-9 z/d_c)); (6.7) at n = 1 is the limit of n -> 1 +- 1e-9. */
static void test_limits(void) {
    int c;
    for (c = 0; c < 2; c++) {
        gf_en1991_params p = circ(4, c ? 3.0 : 15.0, 15000, 0.5, 0.0, 32);
        gf_en1991 e0, e1;
        gf_en1991_bin_point b0, b1;
        GFT_CHECK(gf_en1991_loads(&p, NULL, &e0) == GF_OK, "mu = 0: %s", e0.why);
        p.mu = 1e-9;
        GFT_CHECK(gf_en1991_loads(&p, NULL, &e1) == GF_OK, "mu = 1e-9: %s", e1.why);
        gf_en1991_bin_at(&e0, p.h_c, &b0);
        gf_en1991_bin_at(&e1, p.h_c, &b1);
        GFT_REL(b0.p_hf, c ? 15000 * 0.5 * (1 + tan(D2R(32))) * (3.0 - (double)e0.h0)
                           : 15000 * 0.5 * 15.0, 1e-14, "frictionless p_hf");
        GFT_REL(b1.p_hf, b0.p_hf, 1e-7, "mu = 1e-9 vs the limit: p_hf");
        GFT_REL(b1.p_vf, b0.p_vf, 1e-7, "p_vf");
        GFT_REL(b0.p_vf, 15000 * p.h_c, 1e-14, "frictionless p_vf = gamma z");
    }
    {
        gf_real v0 = 0, vm = 0, vp = 0;
        gf_en1991_hopper_pv(15000, 3, 40000, 1, 0.4, &v0);
        gf_en1991_hopper_pv(15000, 3, 40000, 1 - 1e-9, 0.4, &vm);
        gf_en1991_hopper_pv(15000, 3, 40000, 1 + 1e-9, 0.4, &vp);
        GFT_REL(v0, 15000 * 3 * 0.4 * -log(0.4) + 40000 * 0.4, 1e-14, "(6.7) at n = 1");
        GFT_REL(vm, v0, 1e-8, "n = 1 - 1e-9");
        GFT_REL(vp, v0, 1e-8, "n = 1 + 1e-9");
        GFT_CHECK(gf_en1991_hopper_pv(15000, 3, 40000, -0.5, 0, &v0) == GF_EDOMAIN,
                  "n < 0 at the apex");
    }
}

/* Each bad input: GF_EINVAL and a why naming the parameter. */
static void test_bad_input(void) {
    struct {
        const char *word;
        int field;
        double v;
    } cases[] = {{"d_c", 0, -1},  {"d_c", 0, (double)NAN},  {"h_c", 1, -2},   {"h_c", 1, (double)INFINITY},
                 {"gamma", 2, 0}, {"K", 3, 0},      {"K", 3, -0.4},   {"mu", 4, -0.1},
                 {"mu", 4, (double)NAN},  {"phi_r", 5, -1}, {"phi_r", 5, 2.0}, {"h_c/d_c", 1, 1.5},
                 {"beta", 6, 0},  {"beta", 6, -0.3}, {"h_h", 7, -1},  {"mu_h", 8, -0.2},
                 {"mu_h", 8, 1.0}, {"phi_i", 9, (double)NAN}, {"C_b", 10, 0.5}, {"b", 11, 2.0}};
    int k, n = (int)(sizeof cases / sizeof cases[0]);
    for (k = 0; k < n; k++) {
        gf_en1991_params p = gf_en1991_params_defaults();
        gf_en1991 en;
        gf_real v = (gf_real)cases[k].v;
        add_hopper(&p, GF_EN1991_HOPPER_CONICAL, 25, 5, 0.35, 30);
        switch (cases[k].field) {
        case 0: p.d_c = v; break;
        case 1: p.h_c = v; break;
        case 2: p.gamma = v; break;
        case 3: p.K = v; break;
        case 4: p.mu = v; break;
        case 5: p.phi_r = v; break;
        case 6: p.beta = v; break;
        case 7: p.h_h = v; break;
        case 8: p.mu_h = v; break;
        case 9: p.phi_i = v; break;
        case 10: p.C_b = v; break;
        default: p.shape = GF_EN1991_RECTANGULAR; p.b = v; break;
        }
        GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_EINVAL && strstr(en.why, cases[k].word),
                  "%s = %g: accepted or why '%s'", cases[k].word, cases[k].v, en.why);
    }
    {
        gf_en1991_params p = gf_en1991_params_defaults();
        gf_en1991 en;
        gf_en1991_bin_point b;
        p.hopper = GF_EN1991_HOPPER_WEDGE; /* a wedge under a circular plan */
        p.beta = 0.4;
        p.h_h = 3;
        p.mu_h = 0.3;
        p.phi_i = 0.5;
        GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_EINVAL && strstr(en.why, "fit"),
                  "wedge under a circle: %s", en.why);
        GFT_CHECK(gf_en1991_loads(NULL, NULL, &en) == GF_EINVAL, "NULL params");
        p = gf_en1991_params_defaults();
        GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK, "defaults");
        GFT_CHECK(gf_en1991_bin_at(&en, -0.1, &b) == GF_EDOMAIN, "z < 0");
        GFT_CHECK(gf_en1991_bin_at(&en, 8.1, &b) == GF_EDOMAIN, "z > h_c");
        GFT_CHECK(gf_en1991_bin_at(&en, (gf_real)NAN, &b) == GF_EINVAL, "z NaN");
    }
}

/* Inputs whose plan area, Janssen depth or loads leave the range of gf_real: a status, never a
   silently wrong load. A circular d_c whose area pi d_c^2/4 underflows to 0 made z0 = 0, which
   reads as mu = 0 (the hydrostatic p_hf = gamma K h_c, 7200 Pa below, instead of ~0); K mu that
   underflows made z0 = inf (p_h0, p_hf: inf and NaN, GF_OK); gamma h_c that overflows, inf. */
static void test_out_of_range(void) {
#ifdef GRANFLOW_REAL_FLOAT
    const double tiny = 1e-25, big = 1e30;
#else
    const double tiny = 1e-170, big = 1e300;
#endif
    gf_en1991_params p = circ(tiny, 1, 16000, 0.45, 0.458, 36);
    gf_en1991 en;
    gf_status st = gf_en1991_loads(&p, NULL, &en);
    GFT_CHECK(st == GF_EINVAL && strstr(en.why, "range"), "d_c %g (area underflows): %s, p_hf(h_c) %g Pa: %s", tiny,
              gf_status_name(st), (double)en.p_hf_t, en.why);
    p = circ(5, 8, 16000, tiny, tiny, 36);
    st = gf_en1991_loads(&p, NULL, &en);
    GFT_CHECK(st == GF_EINVAL && strstr(en.why, "range"), "K = mu = %g (z0 overflows): %s, p_hf(h_c) %g Pa: %s", tiny,
              gf_status_name(st), (double)en.p_hf_t, en.why);
    p = circ(5, big, big, 0.45, 0, 36);
    st = gf_en1991_loads(&p, NULL, &en);
    GFT_CHECK(st == GF_ENONFINITE && strstr(en.why, "overflow"), "gamma = h_c = %g, mu 0 (p_vf overflows): %s: %s", big,
              gf_status_name(st), en.why);
    p = circ(tiny, 1, 16000, 0.45, 0, 36); /* mu = 0: z0 = 0 means infinite, but the area is 0 */
    st = gf_en1991_loads(&p, NULL, &en);
    GFT_CHECK(st == GF_EINVAL, "d_c %g, mu 0 (area underflows): %s: %s", tiny, gf_status_name(st), en.why);
    p = circ(5, 8, 16000, 0.45, tiny, 36); /* a tiny mu alone is the mu -> 0 limit: it runs */
    GFT_CHECK(gf_en1991_loads(&p, NULL, &en) == GF_OK && GF_ISFINITE(en.z0) && GF_ISFINITE(en.p_hf_t),
              "mu = %g: %s", tiny, en.why);
}

int main(void) {
    GFT_RUN(test_worked_example);
    GFT_RUN(test_silo_calcs);
    GFT_RUN(test_thanheiser);
    GFT_RUN(test_encalmo);
    GFT_RUN(test_slice_equilibrium);
    GFT_RUN(test_hopper_equilibrium);
    GFT_RUN(test_fe_against_field);
    GFT_RUN(test_limits);
    GFT_RUN(test_bad_input);
    GFT_RUN(test_out_of_range);
    return gft_summary("test_en1991");
}
