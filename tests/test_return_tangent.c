/* The implicit returns with their consistent tangents (granflow.h CONSTITUTIVE):
   gf_mc_return_tangent (the coaxial rule) and gf_ds_return (the double-shearing rule with the
   loading decision taken at the end of the step).
   References, independent of the code under test:
   - finite differences of the returned stress (Richardson-extrapolated central differences,
     truncation O(h^4)) for ds/de = dsdt D and ds/dspin: agreement to 1e-7 of the largest entry;
   - the returned stress of gf_mc_return_dilatant (the coaxial return the kit already tested in
     tests/test_return_dilatant.c): gf_mc_return_tangent must give the same numbers;
   - the closed form of the coaxial tangent derived on paper (docs/discharge.md):
     dsdt D = Kn u w^T + (q/q_trial) G b b^T;
   - the double-shearing rule itself, written out here from (3.10)/(3.11): on the PLASTIC branch
     the stress is on the cone, the coaxial multiplier is >= 0 and the non-coaxial plastic shear
     gamma = q_trial sin 2(psi_trial - psi)/G equals -2 sin(phi - nu)/cos(nu) (psi - psi_ref);
     on the NEUTRAL branch the stress is on the cone with p = p_trial (no coaxial flow) and the
     PLASTIC candidate (found here by bisection) would need a negative multiplier; the rate
     limit of a small step on a loading state is gf_ds_tangent's H (the thesis's closed form).
   Tolerances say where they come from at each check. */
#ifndef GFT_SHARED_IMPL /* tests/run_job.sh links the implementation built once */
#define GRANFLOW_IMPLEMENTATION
#endif
#include "granflow.h"
#include "gf_test.h"

#define EPS ((double)GF_REAL_EPSILON)
#define NRAND 4000

static unsigned long long seed = 0x243f6a8885a308d3ULL;
static double urand(double a, double b) { return a + (b - a) * gft_rand(&seed); }

typedef struct mat {
    double E, poisson, phi, nu, K, G, sp, t, sq;
} mat;

static void random_mat(mat *m, int k) {
    m->phi = urand(0.2, 1.2);
    m->nu = k % 3 == 0 ? 0.0 : k % 7 == 0 ? m->phi : m->phi * urand(0.0, 1.0);
    m->E = pow(10.0, urand(6.0, 9.0));
    m->poisson = urand(0.0, 0.45);
    m->G = m->E / (2 * (1 + m->poisson));
    m->K = m->G / (1 - 2 * m->poisson);
    m->sp = sin(m->phi);
    m->t = sin(m->nu) / cos(m->phi - m->nu);
    m->sq = sin(m->phi - m->nu) / cos(m->nu);
}

static void pqpsi(const double s[3], double *p, double *q, double *psi) {
    double hd = 0.5 * (s[0] - s[1]);
    *p = -0.5 * (s[0] + s[1]);
    *q = sqrt(hd * hd + s[2] * s[2]);
    *psi = 0.5 * atan2(s[2], hd);
}

static void dmul(const mat *m, const double e[3], double r[3]) {
    r[0] = (m->K + m->G) * e[0] + (m->K - m->G) * e[1];
    r[1] = (m->K - m->G) * e[0] + (m->K + m->G) * e[1];
    r[2] = m->G * e[2];
}

/* A start state: p in [1e2, 1e6] Pa, q a fraction of p sin(phi) (on the cone for frac = 1). */
static void start_state(const mat *m, double frac, double s0[3]) {
    double p = pow(10.0, urand(2.0, 6.0)), q = p * m->sp * frac, psi = urand(-3.2, 3.2);
    s0[0] = -p + q * cos(2 * psi);
    s0[1] = -p - q * cos(2 * psi);
    s0[2] = q * sin(2 * psi);
}

/* The trial of a step: s0 + D e - sw(s0, spin) (gf_stress_spin's convention). */
static void trial_of(const mat *m, const double s0[3], const double e[3], double spin,
                     double tr[3]) {
    double de[3];
    dmul(m, e, de);
    tr[0] = s0[0] + de[0] + 2 * s0[2] * spin;
    tr[1] = s0[1] + de[1] - 2 * s0[2] * spin;
    tr[2] = s0[2] + de[2] - (s0[0] - s0[1]) * spin;
}

/* The return under test: mode 0 coaxial, 1 double shearing. */
static int ret(int mode, const mat *m, const double s0[3], const double e[3], double spin,
               double s[3], gf_return_branch *br) {
    double tr[3];
    trial_of(m, s0, e, spin, tr);
    if (mode == 0) return (int)gf_mc_return_tangent(tr, m->E, m->poisson, m->phi, m->nu, s, NULL, br);
    return (int)gf_ds_return(s0, tr, spin, m->E, m->poisson, m->phi, m->nu, s, NULL, NULL, NULL, br);
}

/* Richardson-extrapolated central difference of the returned stress along the strain
   component j (j < 3) or the spin (j = 3); 0 if a stencil point changes branch. */
static int fd_column(int mode, const mat *m, const double s0[3], const double e[3], double spin,
                     int j, double h, gf_return_branch br, double col[3]) {
    /* the spin's step: a small part of the step's elastic turn G |e| / q (radians); h < 0:
       that step / 16 */
    int small = h < 0;
    if (small) h = -h; /* already divided by 16 by the caller */
    if (j == 3) {
        double pt, qt, pst, tr[3];
        trial_of(m, s0, e, spin, tr);
        pqpsi(tr, &pt, &qt, &pst);
        h = 1e-3 * m->G * (fabs(e[0]) + fabs(e[1]) + fabs(e[2])) / (qt + 1e-300);
        if (h > 1e-3) h = 1e-3;
        if (small) h /= 16;
    }
    double d1[3], d2[3];
    int pass, i, k;
    for (pass = 0; pass < 2; pass++) {
        double hh = pass ? 0.5 * h : h, *d = pass ? d2 : d1;
        double sp_[3], sm_[3];
        for (k = 0; k < 2; k++) {
            double ee[3] = {e[0], e[1], e[2]}, ww = spin, *out = k ? sm_ : sp_;
            gf_return_branch b;
            if (j < 3)
                ee[j] += k ? -hh : hh;
            else
                ww += k ? -hh : hh;
            if (ret(mode, m, s0, ee, ww, out, &b) != GF_OK || b != br) return 0;
        }
        for (i = 0; i < 3; i++) d[i] = (sp_[i] - sm_[i]) / (2 * hh);
    }
    for (i = 0; i < 3; i++) col[i] = (4 * d2[i] - d1[i]) / 3;
    return 1;
}

/* The tangent ds/de = dsdt D and ds/dspin against finite differences, both returns, random
   materials (nu = 0, phi and between), start states inside and on the cone, strain increments
   from a small fraction to several times the yield strain p/G, spins of the same size. */
static void test_tangent_matches_finite_differences(void) {
    int mode, k, count[2][4] = {{0}}, skipped = 0, bad = 0, total = 0;
    double worst = 0.0, worst_w = 0.0, worst_0 = 0.0;
    int bad0 = 0;
    for (mode = 0; mode < 2; mode++)
        for (k = 0; k < NRAND; k++) {
            mat m;
            double s0[3], e[3], tr[3], s[3], T[9], W[3], T0[9], C[9], sc, scale = 0.0, err = 0.0;
            double hs, spin, wscale = 1.0;
            gf_return_branch br;
            int i, j, r;
            random_mat(&m, k);
            start_state(&m, k % 5 == 0 ? 1.0 : urand(0.2, 1.0), s0);
            sc = -0.5 * (s0[0] + s0[1]) / m.G * pow(10.0, urand(-2.0, 0.7));
            for (i = 0; i < 3; i++) e[i] = sc * urand(-1.0, 1.0);
            spin = k % 2 ? sc * urand(-1.0, 1.0) : 0.0;
            trial_of(&m, s0, e, spin, tr);
            r = mode == 0 ? (int)gf_mc_return_tangent(tr, m.E, m.poisson, m.phi, m.nu, s, T, &br)
                          : (int)gf_ds_return(s0, tr, spin, m.E, m.poisson, m.phi, m.nu, s, T, W,
                                              T0, &br);
            GFT_CHECK(r == GF_OK, "mode %d case %d: status %d", mode, k, r);
            if (r != GF_OK) continue;
            count[mode][br]++;
            for (i = 0; i < 3; i++) /* C = dsdt D (D symmetric: row i of dsdt times D) */
                for (j = 0; j < 3; j++) {
                    double col[3] = {0, 0, 0}, dj[3];
                    col[j] = 1.0;
                    dmul(&m, col, dj);
                    C[3 * i + j] = T[3 * i] * dj[0] + T[3 * i + 1] * dj[1] + T[3 * i + 2] * dj[2];
                }
            for (i = 0; i < 9; i++)
                if (fabs(C[i]) > scale) scale = fabs(C[i]);
            if (scale < m.G * 1e-12) scale = m.G * 1e-12;
            {
                double pt, qt, pst;
                pqpsi(tr, &pt, &qt, &pst);
                wscale = 2 * qt + fabs(W[0]) + fabs(W[1]) + fabs(W[2]);
            }
            hs = 1e-4 * sc; /* Richardson: truncation (h/sc)^4 ~ 1e-16, rounding eps/1e-4 ~ 2e-12 */
            total++;
            for (j = 0; j < 4; j++) {
                double col[3], col2[3];
                if (j == 3 && (mode == 0 || spin == 0.0)) continue;
                /* two step sizes (h, h/16): near the neutral branch's square-root edge the
                   higher derivatives are large and only the smaller step resolves them */
                if (!fd_column(mode, &m, s0, e, spin, j, hs, br, col) ||
                    !fd_column(mode, &m, s0, e, spin, j, -hs / 16, br, col2)) {
                    skipped++;
                    break;
                }
                for (i = 0; i < 3; i++) {
                    /* the spin also turns the trial: d trial/d spin = (2 s_xy, -2 s_xy,
                       -(s_xx - s_yy)) of s0; W is the derivative at a fixed trial */
                    double dtw[3] = {2 * s0[2], -2 * s0[2], -(s0[0] - s0[1])};
                    double an = j < 3 ? C[3 * i + j]
                                      : W[i] + T[3 * i] * dtw[0] + T[3 * i + 1] * dtw[1] +
                                            T[3 * i + 2] * dtw[2];
                    /* spin: ds/dspin is a stress per radian, of size 2 q_trial at most */
                    double d = fabs(col[i] - an), d2 = fabs(col2[i] - an);
                    d = (d < d2 ? d : d2) / (j < 3 ? scale : wscale);
                    if (j < 3 && d > err) err = d;
                    if (j == 3 && d > worst_w) worst_w = d;
                    if (d > 1e-7) bad++;
                }
            }
            if (err > worst) worst = err;
            /* ds/ds0 at a fixed trial, for starts strictly inside the cone: on it (k % 5 == 0)
               the map has a kink in s0 (the yield point appears on one side only) */
            if (mode == 1 && br == GF_RETURN_PLASTIC && k % 5 != 0) {
                double h0 = 1e-5 * (fabs(s0[0]) + fabs(s0[1]) + fabs(s0[2])), col[3], sc0;
                sc0 = 2 * sqrt(0.25 * (tr[0] - tr[1]) * (tr[0] - tr[1]) + tr[2] * tr[2]) /
                          (fabs(s0[0]) + fabs(s0[1]) + fabs(s0[2]) + 1e-300) +
                      fabs(T0[0]) + fabs(T0[4]) + fabs(T0[8]);
                for (j = 0; j < 3; j++) {
                    double cd[2][3];
                    int lev, okb = 1;
                    for (lev = 0; lev < 2; lev++) { /* Richardson: h0 and h0/2 */
                        double hh = lev ? 0.5 * h0 : h0;
                        double a1[3] = {s0[0], s0[1], s0[2]}, a2[3] = {s0[0], s0[1], s0[2]}, x1[3], x2[3];
                        gf_return_branch b1, b2;
                        a1[j] += hh;
                        a2[j] -= hh;
                        gf_ds_return(a1, tr, spin, m.E, m.poisson, m.phi, m.nu, x1, NULL, NULL, NULL, &b1);
                        gf_ds_return(a2, tr, spin, m.E, m.poisson, m.phi, m.nu, x2, NULL, NULL, NULL, &b2);
                        if (b1 != br || b2 != br) okb = 0;
                        for (i = 0; i < 3; i++) cd[lev][i] = (x1[i] - x2[i]) / (2 * hh);
                    }
                    if (!okb) continue;
                    for (i = 0; i < 3; i++) {
                        double d0;
                        col[i] = (4 * cd[1][i] - cd[0][i]) / 3;
                        d0 = fabs(col[i] - T0[3 * i + j]) / sc0;
                        if (d0 > worst_0) worst_0 = d0;
                        if (d0 > 1e-7) bad0++;
                    }
                }
            }
        }
    /* the bound: 1e-7 of the tangent's scale (measured worst ~1e-9 here) */
    GFT_CHECK(bad == 0, "%d tangent entries differ from finite differences by > 1e-7 (worst "
                        "%.3g, spin %.3g)", bad, worst, worst_w);
    GFT_CHECK(bad0 == 0, "%d entries of ds/ds0 differ from finite differences by > 1e-7 of the "
                         "scale (worst %.3g)", bad0, worst_0);
    GFT_CHECK(skipped < total / 20, "%d of %d cases skipped (branch change inside the stencil)",
              skipped, total);
    GFT_CHECK(count[0][1] > 100 && count[1][1] > 100 && count[1][2] > 20 && count[1][0] > 100 &&
                  count[1][3] > 20,
              "branches not all exercised: coaxial E %d P %d A %d, ds E %d P %d N %d A %d",
              count[0][0], count[0][1], count[0][3], count[1][0], count[1][1], count[1][2],
              count[1][3]);
    printf("#   ds/ds0: worst %.2e of the scale\n", worst_0);
    printf("#   %d returns: worst |fd - tangent| %.2e (de), %.2e (spin) of the scale; coaxial "
           "E/P/A %d/%d/%d, double shearing E/P/N/A %d/%d/%d/%d; %d skipped\n",
           total, worst, worst_w, count[0][0], count[0][1], count[0][3], count[1][0],
           count[1][1], count[1][2], count[1][3], skipped);
}

/* gf_mc_return_tangent returns what gf_mc_return_dilatant returns (same arithmetic: exactly),
   and on the plastic branch its tangent is the paper's closed form. */
static void test_coaxial_same_as_dilatant_and_closed_form(void) {
    int k, diff = 0, bad_cf = 0, n_pl = 0;
    double worst = 0.0;
    for (k = 0; k < NRAND; k++) {
        mat m;
        double s0[3], e[3], tr[3], s[3], T[9], sc;
        gf_real r[3];
        gf_return_branch br;
        int i, j, apex = 0;
        random_mat(&m, k);
        start_state(&m, urand(0.2, 1.0), s0);
        sc = -0.5 * (s0[0] + s0[1]) / m.G * pow(10.0, urand(-2.0, 0.7));
        for (i = 0; i < 3; i++) e[i] = sc * urand(-1.0, 1.0);
        trial_of(&m, s0, e, 0.0, tr);
        for (i = 0; i < 3; i++) r[i] = tr[i];
        gf_mc_return_tangent(tr, m.E, m.poisson, m.phi, m.nu, s, T, &br);
        gf_mc_return_dilatant(r, m.E, m.poisson, m.phi, m.nu, &apex);
        for (i = 0; i < 3; i++)
            if (s[i] != r[i]) diff++;
        GFT_CHECK((br == GF_RETURN_APEX) == (apex == 1), "case %d: branch %d apex %d", k, (int)br,
                  apex);
        if (br == GF_RETURN_PLASTIC) { /* Kn u w^T + (q/q_tr) G b b^T */
            double p, q, psi, pt, qt, psit, C, S, u[3], w[3], b[3], Kn, cf[9], sc2 = 0.0;
            pqpsi(s, &p, &q, &psi);
            pqpsi(tr, &pt, &qt, &psit);
            C = cos(2 * psit);
            S = sin(2 * psit);
            u[0] = 1 - m.sp * C, u[1] = 1 + m.sp * C, u[2] = -m.sp * S;
            w[0] = 1 - m.t * C, w[1] = 1 + m.t * C, w[2] = -m.t * S;
            b[0] = -S, b[1] = S, b[2] = C;
            Kn = m.K * m.G / (m.G + m.K * m.t * m.sp);
            for (i = 0; i < 3; i++)
                for (j = 0; j < 3; j++) cf[3 * i + j] = Kn * u[i] * w[j] + q / qt * m.G * b[i] * b[j];
            for (i = 0; i < 9; i++) sc2 = fabs(cf[i]) > sc2 ? fabs(cf[i]) : sc2;
            for (i = 0; i < 3; i++)
                for (j = 0; j < 3; j++) {
                    double col[3] = {0, 0, 0}, dj[3], c;
                    col[j] = 1.0;
                    dmul(&m, col, dj);
                    c = T[3 * i] * dj[0] + T[3 * i + 1] * dj[1] + T[3 * i + 2] * dj[2];
                    /* two roundings of products of size K: 100 eps of the scale */
                    if (fabs(c - cf[3 * i + j]) > 100 * EPS * sc2) bad_cf++;
                    if (fabs(c - cf[3 * i + j]) / sc2 > worst) worst = fabs(c - cf[3 * i + j]) / sc2;
                }
            n_pl++;
        }
    }
    GFT_CHECK(diff == 0, "%d components differ from gf_mc_return_dilatant", diff);
    GFT_CHECK(bad_cf == 0 && n_pl > 100, "%d entries off the closed form (worst %.3g eps) in %d "
                                         "plastic returns", bad_cf, worst / EPS, n_pl);
}

/* The double-shearing turn of the PLASTIC branch, found here by bisection of (3.11) with the
   trial's q (the test's own solve): 2 G s' (th + delta) = q_tr sin 2 th. */
static double turn_by_bisection(double gs, double qt, double delta) {
    double lo = -0.5 * GF_PI, hi = 0.5 * GF_PI;
    int it;
    if (delta > 0) hi = -delta; else lo = -delta;
    for (it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi), F = 2 * gs * (mid + delta) - qt * sin(2 * mid);
        if (F > 0) hi = mid; else lo = mid;
    }
    return 0.5 * (lo + hi);
}

static double wrap_half(double a) { /* into (-pi/2, pi/2] */
    while (a > 0.5 * GF_PI) a -= GF_PI;
    while (a <= -0.5 * GF_PI) a += GF_PI;
    return a;
}

/* Start states ON the cone (no yield point inside the step): the branch conditions of the rule
   checked from their definitions, and exactly one branch consistent. */
static void test_ds_branches_are_the_rule(void) {
    int k, n[4] = {0, 0, 0, 0}, bad_p = 0, bad_n = 0, bad_e = 0;
    double worst_p = 0.0;
    for (k = 0; k < NRAND; k++) {
        mat m;
        double s0[3], e[3], tr[3], s[3], sc, spin, p0, q0, psi0, pt, qt, psit, p, q, psi, delta;
        gf_return_branch br;
        int i;
        random_mat(&m, k);
        if (m.nu == m.phi) m.nu = 0.5 * m.phi, m.t = sin(m.nu) / cos(m.phi - m.nu),
                           m.sq = sin(m.phi - m.nu) / cos(m.nu);
        if (m.G * m.sq < 10 * m.E * 1e-6) continue;
        start_state(&m, 1.0, s0);
        pqpsi(s0, &p0, &q0, &psi0);
        if (m.G * m.sq < 2 * p0) continue; /* the realistic regime G s' >> q (monotone F) */
        sc = p0 / m.G * pow(10.0, urand(-2.0, 0.5));
        for (i = 0; i < 3; i++) e[i] = sc * urand(-1.0, 1.0);
        spin = sc * urand(-1.0, 1.0);
        trial_of(&m, s0, e, spin, tr);
        if (gf_ds_return(s0, tr, spin, m.E, m.poisson, m.phi, m.nu, s, NULL, NULL, NULL, &br) != GF_OK)
            continue;
        n[br]++;
        pqpsi(tr, &pt, &qt, &psit);
        pqpsi(s, &p, &q, &psi);
        delta = wrap_half(psit - (psi0 - spin));
        if (br == GF_RETURN_ELASTIC) {
            if (!(qt <= pt * m.sp * (1 + 1e-12)) || s[0] != tr[0] || s[1] != tr[1] || s[2] != tr[2])
                bad_e++;
        } else if (br == GF_RETURN_PLASTIC && pt > 0) { /* (a trial in tension: coaxial) */
            /* on the cone (rounding of numbers of size q_trial: 100 eps), multiplier >= 0
               (p moves by + K t dl >= 0 ... and q_hat = q_tr cos 2(psi - psi_tr) >= p_tr sin phi),
               and (3.11): gamma = q_tr sin 2(psi_tr - psi)/G = -2 s' (psi - psi_ref) */
            double th = wrap_half(psi - psit), gam = qt * sin(-2 * th) / m.G;
            double rhs = -2 * m.sq * (th + delta), res = fabs(gam - rhs);
            /* angles from atan2 carry ~eps absolute: 100 eps (q_tr/G + 2 s') */
            double tol = 1e-10 * (fabs(gam) + fabs(rhs)) + 100 * EPS * (qt / m.G + 2 * m.sq);
            if (fabs(q - p * m.sp) > 100 * EPS * qt || qt * cos(2 * th) < pt * m.sp * (1 - 1e-12) ||
                res > tol)
                bad_p++;
            if (res / tol > worst_p) worst_p = res / tol;
        } else if (br == GF_RETURN_NEUTRAL) {
            /* on the cone at p = p_trial (no coaxial flow), the turn between 0 and the PLASTIC
               candidate's, which is inconsistent (its multiplier would be negative) */
            double th = wrap_half(psi - psit), thp = turn_by_bisection(m.G * m.sq, qt, delta);
            int inside = fabs(th) <= fabs(thp) * (1 + 1e-9) && th * thp >= 0;
            if (fabs(q - p * m.sp) > 100 * EPS * qt || fabs(p - pt) > 100 * EPS * (fabs(pt) + qt) ||
                !inside || !(qt * cos(2 * thp) < pt * m.sp))
                bad_n++;
        }
    }
    GFT_CHECK(bad_e == 0 && bad_p == 0 && bad_n == 0,
              "branch conditions violated: elastic %d, plastic %d (worst (3.11) residual %.3g of "
              "its tolerance), neutral %d",
              bad_e, bad_p, worst_p, bad_n);
    GFT_CHECK(n[0] > 50 && n[1] > 50 && n[2] > 50, "branches E %d P %d N %d A %d", n[0], n[1],
              n[2], n[3]);
    printf("#   on-cone starts: E %d P %d N %d A %d; worst (3.11) residual %.3g of its tolerance\n",
           n[0], n[1], n[2], n[3], worst_p);
}

/* Rate limit: s0 on the cone, a loading strain rate (a^T D d > 0 by a margin) and a spin; the
   step of size eps gives (s - s0)/eps -> H d - sw/spin..., H = gf_ds_tangent's (the thesis's
   closed form): the error falls like eps. */
static void test_ds_rate_limit_is_thesis_tangent(void) {
    int k, bad = 0, cases = 0;
    double worst_ratio = 0.0;
    for (k = 0; k < 500; k++) {
        mat m;
        double s0[3], d[3], p0, q0, psi0, C, S, aDd, H[9], rate[3], err[2];
        gf_real Hr[9], sr[3];
        int i, lev;
        random_mat(&m, k);
        if (m.nu == m.phi) continue;
        start_state(&m, 1.0, s0);
        pqpsi(s0, &p0, &q0, &psi0);
        if (m.G * m.sq < 2 * q0) continue;
        C = cos(2 * psi0), S = sin(2 * psi0);
        for (i = 0; i < 3; i++) d[i] = urand(-1.0, 1.0);
        /* loading: lambda_dot ~ K sp tr d + G (C (dxx - dyy) + S 2dxy) > 0 by 10% of its size */
        aDd = m.K * m.sp * (d[0] + d[1]) + m.G * (C * (d[0] - d[1]) + S * d[2]);
        if (!(aDd > 0.1 * (m.K * m.sp * fabs(d[0] + d[1]) + m.G * (fabs(d[0]) + fabs(d[1]) +
                                                                    fabs(d[2])))))
            continue;
        for (i = 0; i < 3; i++) sr[i] = (gf_real)s0[i];
        gf_ds_tangent(sr, m.E, m.poisson, m.phi, m.nu, Hr);
        for (i = 0; i < 9; i++) H[i] = Hr[i];
        for (i = 0; i < 3; i++) rate[i] = H[3 * i] * d[0] + H[3 * i + 1] * d[1] + H[3 * i + 2] * d[2];
        for (lev = 0; lev < 2; lev++) { /* steps eps and eps/2 in units of the yield strain */
            double eps = (lev ? 0.5 : 1.0) * 1e-4 * q0 / (m.G * (fabs(d[0]) + fabs(d[1]) + fabs(d[2])));
            double e[3], tr[3], s[3], dev = 0.0, nrm = 0.0;
            gf_return_branch br;
            for (i = 0; i < 3; i++) e[i] = eps * d[i];
            trial_of(&m, s0, e, 0.0, tr);
            gf_ds_return(s0, tr, 0.0, m.E, m.poisson, m.phi, m.nu, s, NULL, NULL, NULL, &br);
            for (i = 0; i < 3; i++) {
                double r = (s[i] - s0[i]) / eps;
                dev = fabs(r - rate[i]) > dev ? fabs(r - rate[i]) : dev;
                nrm = fabs(rate[i]) > nrm ? fabs(rate[i]) : nrm;
            }
            err[lev] = dev / (nrm + 1e-300);
            if (br != GF_RETURN_PLASTIC) err[lev] = 1.0;
        }
        cases++;
        /* first order: halving eps halves the deviation (ratio in [1.6, 2.4]; an O(1) mismatch,
           i.e. a wrong rate, would give ratio 1), or the deviation is already at rounding */
        if (!(err[0] < 1e-9) && !(err[0] / err[1] > 1.6 && err[0] / err[1] < 2.4 && err[0] < 1e-2))
            bad++;
        if (err[0] / err[1] > worst_ratio && err[0] >= 1e-9) worst_ratio = err[0] / err[1];
    }
    GFT_CHECK(bad == 0 && cases > 50, "%d of %d loading states: the small step's rate is not H d "
                                      "at first order", bad, cases);
}

/* nu = phi: no rotation term (s' = 0), the double-shearing step is the coaxial return; and a
   start state without a principal direction (s0 = 0) also uses the coaxial return. */
static void test_ds_reduces_to_coaxial(void) {
    int k, bad = 0;
    for (k = 0; k < NRAND; k++) {
        mat m;
        double s0[3], e[3], tr[3], a[3], b[3], Ta[9], Tb[9], sc;
        int i;
        random_mat(&m, k);
        m.nu = k % 2 ? m.phi : m.phi * urand(0.0, 1.0);
        m.t = sin(m.nu) / cos(m.phi - m.nu);
        start_state(&m, k % 2 ? urand(0.2, 1.0) : 0.0, s0);
        if (k % 2 == 0) s0[0] = s0[1] = s0[2] = 0.0, sc = 1e4 / m.G;
        else sc = -0.5 * (s0[0] + s0[1]) / m.G;
        for (i = 0; i < 3; i++) e[i] = sc * urand(-1.0, 1.0);
        trial_of(&m, s0, e, 0.0, tr);
        gf_mc_return_tangent(tr, m.E, m.poisson, m.phi, m.nu, a, Ta, NULL);
        gf_ds_return(s0, tr, 0.0, m.E, m.poisson, m.phi, m.nu, b, Tb, NULL, NULL, NULL);
        /* the same branch code with a zero turn: equal to rounding (10 eps of |s|) */
        for (i = 0; i < 3; i++)
            if (fabs(a[i] - b[i]) > 10 * EPS * (fabs(a[0]) + fabs(a[1]) + fabs(a[2]) + 1e-300))
                bad++;
        for (i = 0; i < 9; i++)
            if (fabs(Ta[i] - Tb[i]) > 1e-9) bad++;
    }
    GFT_CHECK(bad == 0, "%d entries differ between the double-shearing step at nu = phi (or s0 "
                        "= 0) and the coaxial return", bad);
}

/* gf_mc_return_derivative (the FROZEN double-shearing update's drift return) against
   Richardson-extrapolated central differences of gf_mc_return (truncation O(h^4), h 1e-4 of
   |s|): random phi, states with p in [1e2, 1e6] Pa outside the cone (q 1-3 p sin phi), any
   psi, to 1e-7 of the largest entry; its stress equals gf_mc_return's bit for bit; at p < 0
   (the apex) the derivative is 0. */
static void test_drift_derivative_matches_fd(void) {
    int k, i, j, bad = 0, total = 0;
    double worst = 0.0;
    for (k = 0; k < NRAND; k++) {
        mat m;
        double s[3], out[3], J[9], ref[3], h, scale = 0.0, err = 0.0;
        gf_status st;
        random_mat(&m, k);
        start_state(&m, urand(1.0, 3.0), s);
        if (k % 50 == 0)
            for (i = 0; i < 2; i++) s[i] = -s[i]; /* p < 0: the apex */
        st = gf_mc_return_derivative(s, m.phi, out, J);
        for (i = 0; i < 3; i++) ref[i] = s[i];
        GFT_CHECK(st == GF_OK && gf_mc_return(ref, m.phi) == GF_OK, "k %d: status %d", k,
                  (int)st);
        if (st != GF_OK) continue;
        GFT_CHECK(out[0] == ref[0] && out[1] == ref[1] && out[2] == ref[2],
                  "k %d: the stress differs from gf_mc_return's", k);
        h = 1e-4 * (fabs(s[0]) + fabs(s[1]) + fabs(s[2]));
        for (j = 0; j < 3; j++) {
            double d[2][3], col[3];
            int pass;
            for (pass = 0; pass < 2; pass++) {
                double hh = pass ? 0.5 * h : h, sp_[3], sm_[3];
                for (i = 0; i < 3; i++) sp_[i] = sm_[i] = s[i];
                sp_[j] += hh;
                sm_[j] -= hh;
                gf_mc_return(sp_, m.phi);
                gf_mc_return(sm_, m.phi);
                for (i = 0; i < 3; i++) d[pass][i] = (sp_[i] - sm_[i]) / (2 * hh);
            }
            for (i = 0; i < 3; i++) {
                col[i] = (4 * d[1][i] - d[0][i]) / 3;
                if (fabs(J[3 * i + j] - col[i]) > err) err = fabs(J[3 * i + j] - col[i]);
                if (fabs(col[i]) > scale) scale = fabs(col[i]);
            }
        }
        if (k % 50 == 0) {
            for (i = 0; i < 9; i++) GFT_CHECK(J[i] == 0.0, "k %d: apex derivative %g", k, J[i]);
            continue;
        }
        total++;
        if (err / scale > worst) worst = err / scale;
        if (err > GFT_TOL(1e-7, 1e-2) * scale) bad++;
    }
    GFT_CHECK(bad == 0, "%d of %d drift derivatives off finite differences (worst %.3g)", bad,
              total, worst);
    printf("#   drift return: %d states, worst |J - FD| %.3g of the largest entry\n", total, worst);
}

static void test_bad_input_refused(void) {
    double s0[3] = {-1e4, -2e4, 0}, tr[3] = {-1e4, -3e4, 5e3}, s[3] = {7, 7, 7}, T[9], W[3];
    double nan = strtod("nan", NULL);
    gf_return_branch br = GF_RETURN_APEX;
    double bad_tr[3] = {-1e4, nan, 0};
    GFT_CHECK(gf_ds_return(s0, bad_tr, 0, 5e7, 0.3, 0.5, 0, s, T, W, NULL, &br) == GF_EINVAL, "NaN trial");
    GFT_CHECK(gf_ds_return(s0, tr, nan, 5e7, 0.3, 0.5, 0, s, T, W, NULL, &br) == GF_EINVAL, "NaN spin");
    GFT_CHECK(gf_ds_return(s0, tr, 0, 5e7, 0.3, 0.5, 0.6, s, T, W, NULL, &br) == GF_EINVAL, "nu > phi");
    GFT_CHECK(gf_ds_return(NULL, tr, 0, 5e7, 0.3, 0.5, 0, s, T, W, NULL, &br) == GF_EINVAL, "NULL s0");
    GFT_CHECK(gf_mc_return_tangent(tr, -1, 0.3, 0.5, 0, s, T, &br) == GF_EINVAL, "E < 0");
    GFT_CHECK(gf_mc_return_tangent(tr, 5e7, 0.5, 0.5, 0, s, T, &br) == GF_EINVAL, "poisson 0.5");
    GFT_CHECK(s[0] == 7 && s[1] == 7 && s[2] == 7 && br == GF_RETURN_APEX, "outputs touched");
}

int main(void) {
    GFT_RUN(test_tangent_matches_finite_differences);
    GFT_RUN(test_coaxial_same_as_dilatant_and_closed_form);
    GFT_RUN(test_ds_branches_are_the_rule);
    GFT_RUN(test_ds_rate_limit_is_thesis_tangent);
    GFT_RUN(test_ds_reduces_to_coaxial);
    GFT_RUN(test_drift_derivative_matches_fd);
    GFT_RUN(test_bad_input_refused);
    return gft_summary("test_return_tangent");
}
