/* material_point - one material point under a prescribed velocity-gradient history: does the
   stress at a fixed time converge as dt -> 0, and at what order, for each flow rule?

   The stress-rate law of each rule is integrated with the kit's own per-point update, the one
   the FE discharge runs at every Gauss point (examples/material_point.h): the elastic trial
   s^n + dt (D d - sw(s^n)) of (5.36) and then
     double-shearing          gf_ds_return: the implicit step of the thesis's rule with the
                              loading decision taken at the end of the step (elastic, plastic, or
                              neutral loading)
     double-shearing-frozen   H or D decided at the step start (gf_ds_loading, gf_ds_tangent) and
                              the drift return gf_mc_return: the discharge's former update
     coaxial                  gf_mc_return_dilatant (gf_mc_return_tangent)
   on dt = t_end / n, n = n_min 2^k. The error at t_end is measured against the exact solution of
   the rate law where there is one (simple shear at nu = 0, derived in docs/discharge.md) and
   otherwise against the next finer step; the observed order is log2 of the ratio of successive
   errors.

     cc -O2 -I. examples/material_point.c -o build/material_point -lm
     build/material_point --path simple-shear --rule double-shearing --out out/material_point

   Angles on the command line in degrees (rates in deg/s); CSV files in SI units. */
#define GRANFLOW_IMPLEMENTATION
#include "granflow.h"
#include "gf_io.h"
#include "material_point.h"

static const char *const mp_path_names[] = {"simple-shear", "rotating-biaxial", NULL};
static const char *const mp_rule_names[] = {"double-shearing", "double-shearing-frozen",
                                            "coaxial", NULL};

static void usage(FILE *f) {
    fprintf(f,
            "usage: material_point [flags]\n"
            "One material point under a prescribed velocity gradient; the stress at t_end for\n"
            "dt = t_end/n, n = n_min 2^k, with the kit's per-point update of each flow rule.\n"
            "Prints a CSV header and one data line (the rule of --rule) to stdout.\n"
            "  --path P            simple-shear (v_x = rate y, from the static state) |\n"
            "                      rotating-biaxial (d = rate (-k + cos 2th, -k - cos 2th,\n"
            "                      2 sin 2th), th = rotation-rate t, w = 0) (default simple-shear)\n"
            "  --rule R            double-shearing | double-shearing-frozen | coaxial\n"
            "                      (default double-shearing)\n"
            "  --t-end S           time of the comparison, 0 < S <= 1e3 (default 0.1 simple\n"
            "                      shear, 0.5 biaxial)\n"
            "  --rate R            shear or stretching rate, 1/s, 0 < R <= 1e3 (default 1)\n"
            "  --rotation-rate W   turn of the strain-rate axes, deg/s, |W| <= 1e5 (default 90)\n"
            "  --compression K     k of the biaxial path, 0 <= K <= 10 (default 0.05)\n"
            "  --phi DEG           friction angle, 0 < DEG < 90 (default 30)\n"
            "  --dilatancy DEG     dilatancy angle nu, 0 <= DEG <= phi (default 0)\n"
            "  --E PA              Young's modulus, > 0 (default 5e7); E rate t_end / n_min at most\n"
            "                      1e12 sigma_v (else the stress is lost to rounding)\n"
            "  --poisson X         Poisson's ratio, 0 <= X < 0.5 (default 0.3)\n"
            "  --sigma-v PA        vertical stress of the static start, > 0 (default 1e4)\n"
            "  --k0 X              s_xx / s_yy of the static start, 0 < X <= 1 (default 0.5)\n"
            "  --n-min N           coarsest number of steps, 1 <= N <= 1e6 (default 16)\n"
            "  --levels L          number of halvings + 1, 2 <= L <= 20 (default 13)\n"
            "  --out DIR           also write DIR/convergence.csv (every rule and level),\n"
            "                      DIR/history.csv (finest level of every rule, and the exact\n"
            "                      solution when there is one), DIR/error.svg, DIR/psi.svg\n"
            "  --help              this text\n"
            "Columns of the data line: path, rule, t_end_s, n_max, dt_min_s, sxx_Pa, syy_Pa,\n"
            "sxy_Pa, psi_deg (at t_end, finest dt), reference (exact | next-finer), error_Pa (max\n"
            "norm at the finest dt with a reference), order (observed at that level), order_min,\n"
            "order_max (over the finest four observed orders), steps_elastic, steps_plastic,\n"
            "steps_neutral, steps_apex (finest level; frozen rule: plastic = H used).\n"
            "Bad flags or parameters: message on stderr, exit status 2 (1 if a step fails).\n");
}

typedef struct options {
    mp_params par;
    int rule, path, levels, t_set, n_min;
    const char *out;
} options;

static int parse(int argc, char **argv, options *o) {
    double phi = 30.0, nu = 0.0, rot = 90.0, t_end = 0.0;
    int i;
    o->path = 0;
    o->rule = 0;
    o->levels = 13;
    o->n_min = 16;
    o->out = NULL;
    o->t_set = 0;
    o->par = mp_params_defaults(MP_SIMPLE_SHEAR);
    for (i = 1; i < argc; i++) {
        int r = 0;
        if (gfio_is(argv[i], "--help") || gfio_is(argv[i], "-h")) return 1;
        if (!r) r = gfio_arg_choice(argc, argv, &i, "--path", mp_path_names, &o->path);
        if (!r) r = gfio_arg_choice(argc, argv, &i, "--rule", mp_rule_names, &o->rule);
        if (!r && gfio_is(argv[i], "--t-end")) {
            r = gfio_arg_double(argc, argv, &i, "--t-end", 0.0, 1, 1e3, 0, &t_end);
            o->t_set = 1;
        }
        if (!r) r = gfio_arg_double(argc, argv, &i, "--rate", 0.0, 1, 1e3, 0, &o->par.rate);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--rotation-rate", -1e5, 0, 1e5, 0, &rot);
        if (!r)
            r = gfio_arg_double(argc, argv, &i, "--compression", 0.0, 0, 10.0, 0,
                                &o->par.compression);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--phi", 0.0, 1, 90.0, 1, &phi);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--dilatancy", 0.0, 0, 90.0, 1, &nu);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--E", 0.0, 1, 1e300, 0, &o->par.E);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--poisson", 0.0, 0, 0.5, 1, &o->par.poisson);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--sigma-v", 0.0, 1, 1e300, 0, &o->par.sigma_v);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--k0", 0.0, 1, 1.0, 0, &o->par.k0);
        if (!r) r = gfio_arg_int(argc, argv, &i, "--n-min", 1, 1000000, &o->n_min);
        if (!r) r = gfio_arg_int(argc, argv, &i, "--levels", 2, 20, &o->levels);
        if (!r) r = gfio_arg_string(argc, argv, &i, "--out", &o->out);
        if (r < 0) return -1;
        if (r == 0) {
            fprintf(stderr, "error: unknown flag '%s' (see --help)\n", argv[i]);
            return -1;
        }
    }
    if (o->path == 0) {
        static const char *const biaxial[] = {"--rotation-rate", "--compression", NULL};
        if (gfio_refuse_flags(argc, argv, biaxial, "is the rotating-biaxial path's (no effect in simple shear)"))
            return -1;
    }
    if (!(nu <= phi)) {
        fprintf(stderr, "error: --dilatancy %g must not exceed --phi %g\n", nu, phi);
        return -1;
    }
    if ((double)o->n_min * pow(2.0, (double)(o->levels - 1)) > 1e8) {
        fprintf(stderr, "error: --n-min %d with --levels %d exceeds 1e8 steps\n", o->n_min,
                o->levels);
        return -1;
    }
    o->par.path = (mp_path)o->path;
    o->par.phi = phi * GF_PI / 180.0;
    o->par.nu = nu * GF_PI / 180.0;
    o->par.rotation_rate = rot * GF_PI / 180.0;
    o->par.t_end = o->t_set ? t_end : mp_params_defaults(o->par.path).t_end;
    /* the elastic trial of the coarsest step, E rate dt, beside the stress scale sigma_v: above
       1e12 of it the start state is rounded away in double precision (E 1e30 returned every
       step to the apex: zero stress with exit 0) */
    if (o->par.E * o->par.rate * o->par.t_end / (double)o->n_min > 1e12 * o->par.sigma_v) {
        fprintf(stderr, "error: --E %g x --rate %g x the coarsest step %g s exceeds 1e12 x --sigma-v %g: the "
                        "stress would be lost to rounding\n",
                o->par.E, o->par.rate, o->par.t_end / (double)o->n_min, o->par.sigma_v);
        return -1;
    }
    return 0;
}

static double psi_deg(const double s[3]) {
    double p, q, psi = 0.0;
    gf_stress_to_pqpsi(s, &p, &q, &psi);
    return psi * 180.0 / GF_PI;
}

/* The finest level with an error (the next-finer reference has none at the last level). */
static int finest_with_error(const mp_study *st) {
    int k = st->nlev - 1;
    while (k > 0 && !(st->err[k] >= 0.0)) k--;
    return k;
}

static void print_line(const options *o, const mp_study *st) {
    int k = finest_with_error(st), f = st->nlev - 1, j, lo = k - 3;
    double omin = 0.0, omax = 0.0;
    if (lo < 1) lo = 1;
    for (j = lo; j <= k; j++) {
        if (j == lo || st->order[j] < omin) omin = st->order[j];
        if (j == lo || st->order[j] > omax) omax = st->order[j];
    }
    printf("path,rule,t_end_s,n_max,dt_min_s,sxx_Pa,syy_Pa,sxy_Pa,psi_deg,reference,error_Pa,"
           "order,order_min,order_max,steps_elastic,steps_plastic,steps_neutral,steps_apex\n");
    printf("%s,%s", mp_path_names[o->path], mp_rule_names[o->rule]);
    gfio_csv_num(stdout, o->par.t_end);
    gfio_csv_int(stdout, st->n[f]);
    gfio_csv_num(stdout, o->par.t_end / (double)st->n[f]);
    for (j = 0; j < 3; j++) gfio_csv_num(stdout, st->s[f][j]);
    gfio_csv_num(stdout, psi_deg(st->s[f]));
    gfio_csv_str(stdout, st->exact ? "exact" : "next-finer");
    gfio_csv_num(stdout, st->err[k]);
    gfio_csv_num(stdout, st->order[k]);
    gfio_csv_num(stdout, omin);
    gfio_csv_num(stdout, omax);
    for (j = 0; j < 4; j++) gfio_csv_int(stdout, st->steps[f][j]);
    fputc('\n', stdout);
}

typedef struct history {
    FILE *f;
    const char *rule;
    long every, count;
} history;

static void observe(void *user, double t, const double s[3]) {
    history *h = (history *)user;
    if (h->count++ % h->every) return;
    fprintf(h->f, "%s", h->rule);
    gfio_csv_num(h->f, t);
    gfio_csv_num(h->f, s[0]);
    gfio_csv_num(h->f, s[1]);
    gfio_csv_num(h->f, s[2]);
    gfio_csv_num(h->f, psi_deg(s));
    fputc('\n', h->f);
}

static int write_files(const options *o, const mp_study *all) {
    FILE *f = gfio_open(o->out, "convergence.csv");
    int r, k, j, bad = 0;
    if (!f) return -1;
    fprintf(f, "path,rule,n,dt_s,sxx_Pa,syy_Pa,sxy_Pa,psi_deg,reference,error_Pa,order,"
               "steps_elastic,steps_plastic,steps_neutral,steps_apex\n");
    for (r = 0; r < MP_NRULES; r++)
        for (k = 0; k < all[r].nlev; k++) {
            fprintf(f, "%s,%s,%ld", mp_path_names[o->path], mp_rule_names[r], all[r].n[k]);
            gfio_csv_num(f, o->par.t_end / (double)all[r].n[k]);
            for (j = 0; j < 3; j++) gfio_csv_num(f, all[r].s[k][j]);
            gfio_csv_num(f, psi_deg(all[r].s[k]));
            gfio_csv_str(f, all[r].exact ? "exact" : "next-finer");
            if (all[r].err[k] >= 0.0) gfio_csv_num(f, all[r].err[k]);
            else fputc(',', f);
            if (k > 0 && all[r].err[k] >= 0.0) gfio_csv_num(f, all[r].order[k]);
            else fputc(',', f);
            for (j = 0; j < 4; j++) gfio_csv_int(f, all[r].steps[k][j]);
            fputc('\n', f);
        }
    bad |= gfio_close(f);
    f = gfio_open(o->out, "history.csv");
    if (!f) return -1;
    fprintf(f, "rule,t_s,sxx_Pa,syy_Pa,sxy_Pa,psi_deg\n");
    for (r = 0; r < MP_NRULES; r++) {
        history h;
        double s[3];
        long n = all[r].n[all[r].nlev - 1];
        h.f = f;
        h.rule = mp_rule_names[r];
        h.every = n / 1000 > 0 ? n / 1000 : 1;
        h.count = 0;
        if (mp_run(&o->par, (mp_rule)r, n, s, NULL, observe, &h) != GF_OK) bad = 1;
    }
    if (all[0].exact)
        for (r = 0; r < 2; r++)
            for (k = 0; k <= 1000; k++) {
                double t = o->par.t_end * (double)k / 1000.0, s[3];
                if (!mp_exact_simple_shear(&o->par, r ? MP_COAXIAL : MP_DOUBLE_SHEARING, t, s))
                    break;
                fprintf(f, r ? "exact-coaxial" : "exact-double-shearing");
                gfio_csv_num(f, t);
                for (j = 0; j < 3; j++) gfio_csv_num(f, s[j]);
                gfio_csv_num(f, psi_deg(s));
                fputc('\n', f);
            }
    bad |= gfio_close(f);
    { /* error vs dt, log-log */
        gfio_svg g;
        double xs[24], ys[24], xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
        f = gfio_open(o->out, "error.svg");
        if (!f) return -1;
        for (r = 0; r < MP_NRULES; r++)
            for (k = 0; k < all[r].nlev; k++) {
                double x = log10(o->par.t_end / (double)all[r].n[k]), y;
                if (!(all[r].err[k] > 0.0)) continue;
                y = log10(all[r].err[k]);
                if (x < xlo) xlo = x;
                if (x > xhi) xhi = x;
                if (y < ylo) ylo = y;
                if (y > yhi) yhi = y;
            }
        if (!(xhi > xlo)) xhi = xlo + 1.0;
        if (!(yhi > ylo)) yhi = ylo + 1.0;
        gfio_svg_begin(&g, f, 720, 480, xlo, xhi, ylo, yhi + 0.15 * (yhi - ylo), 0,
                       all[0].exact ? "error at t_end against the exact solution"
                                    : "difference at t_end to the next finer step",
                       "log10 dt (s)", "log10 max |s - ref| (Pa)");
        for (r = 0; r < MP_NRULES; r++) {
            int m = 0;
            for (k = 0; k < all[r].nlev; k++)
                if (all[r].err[k] > 0.0) {
                    xs[m] = log10(o->par.t_end / (double)all[r].n[k]);
                    ys[m++] = log10(all[r].err[k]);
                }
            gfio_svg_polyline(&g, m, xs, ys, gfio_color(r), 2.0, 0);
            gfio_svg_points(&g, m, xs, ys, 3.0, gfio_color(r));
            gfio_svg_legend(&g, mp_rule_names[r], gfio_color(r), 0);
        }
        { /* a first-order slope for the eye */
            double x0 = xlo, y0 = ylo + 0.1 * (yhi - ylo);
            gfio_svg_segment(&g, x0, y0, x0 + 0.5 * (xhi - xlo), y0 + 0.5 * (xhi - xlo), "#888888",
                             1.0);
            gfio_svg_legend(&g, "slope 1", "#888888", 1);
        }
        gfio_svg_close(&g);
        bad |= gfio_close(f);
    }
    return bad ? -1 : 0;
}

static int write_psi_svg(const options *o, const mp_study *all) {
    enum { NP = 400 };
    static double t[NP + 1], y[MP_NRULES + 1][NP + 1];
    gfio_svg g;
    FILE *f;
    int r, k;
    double lo, hi;
    for (r = 0; r < MP_NRULES; r++) {
        long n = all[r].n[all[r].nlev - 1], every = n / NP > 0 ? n / NP : 1, step;
        mp_state st;
        double h = o->par.t_end / (double)n;
        mp_initial(&o->par, st.s);
        st.d_prev[0] = st.d_prev[1] = st.d_prev[2] = 0.0;
        for (k = 0; k < 4; k++) st.steps[k] = 0;
        k = 0;
        t[0] = 0.0;
        y[r][0] = psi_deg(st.s);
        for (step = 1; step <= n && k < NP; step++) {
            if (mp_step(&o->par, (mp_rule)r, (double)step * h, h, &st) != GF_OK) return -1;
            if (step % every == 0) {
                k++;
                t[k] = (double)step * h;
                y[r][k] = psi_deg(st.s);
            }
        }
        for (; k < NP; k++) y[r][k + 1] = y[r][k];
    }
    for (k = 0; k <= NP; k++) {
        double s[3];
        t[k] = o->par.t_end * (double)k / NP;
        y[MP_NRULES][k] = mp_exact_simple_shear(&o->par, MP_DOUBLE_SHEARING, t[k], s)
                              ? psi_deg(s)
                              : (double)NAN;
    }
    gfio_range((MP_NRULES + 1) * (NP + 1), &y[0][0], 0.15, &lo, &hi);
    f = gfio_open(o->out, "psi.svg");
    if (!f) return -1;
    gfio_svg_begin(&g, f, 720, 480, 0.0, o->par.t_end, lo, hi, 0,
                   "principal stress direction at the finest dt", "t (s)",
                   "psi (deg, from +x to s1)");
    for (r = 0; r < MP_NRULES; r++) {
        gfio_svg_polyline(&g, NP + 1, t, y[r], gfio_color(r), 2.0, 0);
        gfio_svg_legend(&g, mp_rule_names[r], gfio_color(r), 0);
    }
    if (all[0].exact) {
        gfio_svg_polyline(&g, NP + 1, t, y[MP_NRULES], "#000000", 1.0, 1);
        gfio_svg_legend(&g, "exact (double shearing)", "#000000", 1);
    }
    gfio_svg_close(&g);
    return gfio_close(f);
}

int main(int argc, char **argv) {
    options o;
    static mp_study all[MP_NRULES];
    int r, rc = parse(argc, argv, &o);
    if (rc == 1) {
        usage(stdout);
        return 0;
    }
    if (rc < 0) return 2;
    for (r = 0; r < MP_NRULES; r++) {
        int st;
        if (!o.out && r != o.rule) continue;
        st = mp_convergence(&o.par, (mp_rule)r, (long)o.n_min, o.levels, &all[r]);
        if (st != GF_OK) {
            fprintf(stderr, "error: rule %s: a step failed: %s\n", mp_rule_names[r],
                    gf_status_string((gf_status)st));
            return 1;
        }
    }
    if (o.out && (write_files(&o, all) != 0 || write_psi_svg(&o, all) != 0)) return 1;
    print_line(&o, &all[o.rule]);
    return 0;
}
