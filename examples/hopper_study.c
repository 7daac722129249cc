/* hopper_study - the parametric study of thesis sec. 4.9.2-4.9.3 (Table 4.1, Figs 4.28-4.33):
   stress discontinuities in a wedge hopper for the 27 cases of Table 4.1, wall and axis normal
   pressure profiles.

   Every case: the incompatible top curve of granflow_moc.h (the switch scene, psi_A =
   5 deg by default: the top beta-line carries psi_bar_RSF + psi_A (1 - theta/theta_w)), tracked
   through its reflections down to the outlet radius 1 m (r_top 7 m, rho 1800 kg/m^3).

   Prints a CSV header and one line per case. With --out DIR also wall.csv and axis.csv (every
   profile entry of every case; a corner appears twice: its upper then its lower state) and
   fig4_28_wall_theta_w.svg, fig4_29_axis_theta_w.svg, fig4_30_wall_phi.svg, fig4_31_axis_phi.svg,
   fig4_32_wall_phi_w.svg, fig4_33_axis_phi_w.svg.
   --sweep N1,N2,...: the 27 cases at each N, one status line each; exit 1 if any case fails
   or writes a non-finite value (a robustness sweep).
   --sweep N --seed S: N random hoppers (theta_w 10-45, phi 20-45, phi_w 5 .. 0.9 phi deg, each
   with a radial stress field; psi_A 0.5-10 deg), each run as the switch scene and as the
   bin-hopper transition scene at --n: one CSV line per run on stdout (the success map), with
   --out DIR also sweep.csv and sweep_map.svg (theta_w against phi, coloured by outcome). An
   outcome is "ok" (GF_OK, every value finite, tractions continuous to 1e-10 at every
   discontinuity node), "refused" (a status before the march: nothing tracked, no Cauchy node)
   or "failed" (stopped in the march); exit 1 if any run failed.

     cc -O2 -I. examples/hopper_study.c -o build/hopper_study -lm
     build/hopper_study --out out/hopper_study

   The normal pressure is sigma_nn of (4.73) on the wall plane (normal at theta_w + 90 deg) and
   on the axis plane (normal along y), compression positive, Pa. Angles on the command line in
   degrees. Note: the text of sec. 4.9.3 quotes theta_w = 13 deg for Figs 4.32/4.33, a value not
   in Table 4.1; the phi_w figures here use theta_w = 23 deg. */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L /* isatty: progress on stderr only when it is a terminal */
#include <unistd.h>
#define STUDY_TTY() isatty(2)
#else
#define STUDY_TTY() 0
#endif
#define GRANFLOW_IMPLEMENTATION
#include "granflow_moc.h"
#include "gf_io.h"
#include <math.h>

static const double TW[3] = {15, 23, 30}, PH[3] = {20, 30, 35}, PW[3] = {11.5, 13, 14.5};

static void usage(FILE *f) {
    fprintf(f, "usage: hopper_study [--n N] [--psi-a DEG] [--out DIR] [--sweep N1,N2,...]\n"
               "       hopper_study --sweep N --seed S [--n N] [--out DIR]\n"
               "The 27 cases of thesis Table 4.1 (theta_w 15/23/30, phi 20/30/35, phi_w 11.5/13/14.5 deg)\n"
               "with a stress discontinuity from the axis point of the top surface (granflow_moc.h).\n"
               "  --n N          intervals on the top curve, 2 <= N <= 2000 (default 40)\n"
               "  --psi-a DEG    psi at the axis point A of the top curve, 0 < DEG < 45 (default 5)\n"
               "  --out DIR      write wall.csv, axis.csv and the SVGs of Figs 4.28-4.33\n"
               "  --sweep LIST   run the 27 cases for each N of the comma-separated list, print a\n"
               "                 status line each, exit 1 if any fails (no other output)\n"
               "  --sweep N --seed S  N random hoppers (theta_w 10-45, phi 20-45, phi_w 5..0.9 phi deg,\n"
               "                 each with a radial stress field; psi_A 0.5-10 deg), each as the switch\n"
               "                 scene and as the transition scene (bin wall friction phi_w, K Rankine\n"
               "                 active, h_bin 10 m) at --n; S >= 0 picks the sequence. Prints one CSV\n"
               "                 line per run: scene, kind (switch or transition), theta_w_deg, phi_deg,\n"
               "                 phi_w_deg, psi_a_deg (empty for transition), n, outcome (ok: GF_OK and\n"
               "                 tractions continuous to 1e-10 at every discontinuity node; refused: a\n"
               "                 status before the march; failed: stopped in the march), status, strips,\n"
               "                 discontinuity_nodes, max_rel_traction, seconds, reason; --out DIR\n"
               "                 also writes sweep.csv (the same) and sweep_map.svg (theta_w against phi\n"
               "                 per kind, coloured by outcome). Exit 1 if any run failed.\n"
               "Columns: theta_w_deg, phi_deg, phi_w_deg, status, discontinuity_nodes, corners,\n"
               "x_D_m, y_D_m (first wall reflection), wall_sigma_nn_6m_Pa (wall normal pressure at\n"
               "height x = 6 m), jump_D_Pa (drop of the wall normal pressure at D), seconds.\n"
               "Errors: message on stderr, exit status 2 for bad flags (also --n or --out with --sweep LIST,\n"
               "--psi-a with --seed: they have no effect there), 1 for a failed case.\n");
}

static double pn(const gf_moc_disc *d, const gf_moc_node *o, double eta) {
    gf_real snn = 0;
    gf_moc_disc_tractions(o->p, o->psi, d->par.base.phi, (gf_real)eta, &snn, NULL);
    return -(double)snn;
}
static double wall_pn(const gf_moc_disc *d, const gf_moc_node *o) {
    return pn(d, o, (double)d->par.base.theta_w + 0.5 * 3.14159265358979323846);
}
static double axis_pn(const gf_moc_disc *d, const gf_moc_node *o) {
    return pn(d, o, 0.5 * 3.14159265358979323846);
}

static gf_status run_case(int a, int b, int c, int n, double psi_a, gf_moc_disc *d, double *secs) {
    gf_moc_disc_params s = gf_moc_disc_params_defaults();
    gf_moc_config cfg;
    double t0 = gfio_seconds();
    gf_status st;
    s.base.theta_w = gf_rad((gf_real)TW[a]);
    s.base.phi = gf_rad((gf_real)PH[b]);
    s.base.phi_w = gf_rad((gf_real)PW[c]);
    memset(&cfg, 0, sizeof cfg);
    cfg.n = n;
    s.psi_a = gf_rad((gf_real)psi_a);
    st = gf_moc_disc_create(&s, &cfg, NULL, d);
    *secs = gfio_seconds() - t0;
    return st;
}

static int all_finite(const gf_moc_disc *d) {
    int i;
    for (i = 0; i < d->n_disc; i++)
        if (!gfio_isfinite(d->disc[i].x + d->disc[i].y + d->disc[i].eta + d->disc[i].p_plus + d->disc[i].psi_plus +
                           d->disc[i].p_minus + d->disc[i].psi_minus))
            return 0;
    for (i = 0; i < d->n_wall; i++)
        if (!gfio_isfinite(d->wall[i].x + d->wall[i].y + d->wall[i].p + d->wall[i].psi)) return 0;
    for (i = 0; i < d->n_axis; i++)
        if (!gfio_isfinite(d->axis[i].x + d->axis[i].y + d->axis[i].p + d->axis[i].psi)) return 0;
    return 1;
}

static double wall_at(const gf_moc_disc *d, double x) {
    int i;
    for (i = 1; i < d->n_wall; i++)
        if (d->wall[i].x <= x && d->wall[i - 1].x >= x && d->wall[i - 1].x > d->wall[i].x) {
            double t = (x - d->wall[i].x) / (d->wall[i - 1].x - d->wall[i].x);
            return wall_pn(d, &d->wall[i]) * (1 - t) + wall_pn(d, &d->wall[i - 1]) * t;
        }
    return (double)NAN;
}

static double jump_d(const gf_moc_disc *d) {
    int i;
    for (i = 1; i < d->n_wall; i++)
        if (d->wall[i].x == d->wall[i - 1].x && d->wall[i].y == d->wall[i - 1].y)
            return wall_pn(d, &d->wall[i - 1]) - wall_pn(d, &d->wall[i]);
    return (double)NAN;
}

/* The next N of a --sweep list at *p (moved past it and its comma); 0 when it is not an
   integer 2..2000 followed by a comma or the end. */
static long sweep_next(const char **p) {
    char *end;
    long n = strtol(*p, &end, 10);
    if (end == *p || n < 2 || n > 2000 || (*end && *end != ',')) return 0;
    *p = *end ? end + 1 : end;
    return n;
}

static int sweep(const char *list, double psi_a) {
    const char *p = list;
    int fails = 0, runs = 0;
    while (*p) /* the whole list first: a bad entry prints no status line */
        if (!sweep_next(&p)) {
            fprintf(stderr, "error: --sweep: bad N list '%s' (integers 2..2000, comma-separated)\n", list);
            return 2;
        }
    p = list;
    while (*p) {
        long n = sweep_next(&p);
        int a, b, c;
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                for (c = 0; c < 3; c++) {
                    gf_moc_disc d;
                    double secs;
                    gf_status st = run_case(a, b, c, (int)n, psi_a, &d, &secs);
                    int ok = st == GF_OK && all_finite(&d);
                    printf("%s - N %ld theta_w %g phi %g phi_w %g: %s, %d discontinuity nodes, %d corners, %.3f s%s%s\n",
                           ok ? "ok" : "not ok", n, TW[a], PH[b], PW[c], gf_status_name(st), d.n_disc, d.n_corners,
                           secs, st == GF_OK ? "" : ": ", st == GF_OK ? "" : d.why);
                    fails += !ok;
                    runs++;
                    gf_moc_disc_destroy(&d);
                }
    }
    printf("# sweep: %d runs, %d failed\n", runs, fails);
    return fails ? 1 : 0;
}

/* one figure: wall or axis profiles of three cases */
static void figure(const char *dir, const char *name, const char *title, int wall, gf_moc_disc *d3,
                   const char *const labels[3]) {
    FILE *f = gfio_open(dir, name);
    gfio_svg s;
    double xmin = 0, xmax = 8, ymax = 0;
    int k, i;
    if (!f) return;
    for (k = 0; k < 3; k++) {
        int m = wall ? d3[k].n_wall : d3[k].n_axis;
        for (i = 0; i < m; i++) {
            double v = wall ? wall_pn(&d3[k], &d3[k].wall[i]) : axis_pn(&d3[k], &d3[k].axis[i]);
            if (v / 1000 > ymax) ymax = v / 1000;
        }
    }
    gfio_svg_begin(&s, f, 720, 460, xmin, xmax, 0, ymax * 1.08 + 1, 0, title, "height x (m)",
                   wall ? "wall normal pressure (kPa)" : "axis normal pressure sigma_yy (kPa)");
    for (k = 0; k < 3; k++) {
        int m = wall ? d3[k].n_wall : d3[k].n_axis;
        double *x = (double *)malloc(sizeof(double) * (size_t)(m + 1)), *y = (double *)malloc(sizeof(double) * (size_t)(m + 1));
        if (!x || !y) {
            free(x);
            free(y);
            continue;
        }
        for (i = 0; i < m; i++) {
            const gf_moc_node *o = wall ? &d3[k].wall[i] : &d3[k].axis[i];
            x[i] = (double)o->x;
            y[i] = (wall ? wall_pn(&d3[k], o) : axis_pn(&d3[k], o)) / 1000;
        }
        gfio_svg_polyline(&s, m, x, y, gfio_color(k), 1.8, 0);
        gfio_svg_legend(&s, labels[k], gfio_color(k), 0);
        free(x);
        free(y);
    }
    gfio_svg_close(&s);
    gfio_close(f);
}

static void profiles_csv(FILE *f, int wall, const gf_moc_disc *d, int a, int b, int c) {
    int i, m = wall ? d->n_wall : d->n_axis;
    for (i = 0; i < m; i++) {
        const gf_moc_node *o = wall ? &d->wall[i] : &d->axis[i];
        double v[8];
        v[0] = TW[a];
        v[1] = PH[b];
        v[2] = PW[c];
        v[3] = (double)o->x;
        v[4] = (double)o->y;
        v[5] = (double)o->p;
        v[6] = (double)o->psi;
        v[7] = wall ? wall_pn(d, o) : axis_pn(d, o);
        gfio_csv_row(f, 8, v);
    }
}

/* ---- --sweep N --seed S: random hoppers, both tracked scenes (the success map) ----------- */
typedef struct sweep_run {
    double tw, ph, pw, pa; /* deg */
    int transition, outcome; /* outcome 0 ok, 1 refused, 2 failed */
    gf_status st;
    int strips, nodes;
    double trac, secs;
    char why[GF_WHY_SIZE];
} sweep_run;

static const char *const OUTCOME[3] = {"ok", "refused", "failed"};

/* xorshift64* uniform in [0, 1): the same sequence on every platform (no rand()) */
static double sweep_uniform(unsigned long long *s) {
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

/* the next random hopper with a radial stress field */
static void sweep_draw(unsigned long long *seed, sweep_run *r) {
    for (;;) {
        gf_rsf_params par;
        gf_rsf rsf;
        gf_status st;
        r->tw = 10.0 + 35.0 * sweep_uniform(seed);
        r->ph = 20.0 + 25.0 * sweep_uniform(seed);
        r->pw = 5.0 + (0.9 * r->ph - 5.0) * sweep_uniform(seed);
        r->pa = 0.5 + 9.5 * sweep_uniform(seed);
        par = gf_rsf_params_defaults();
        par.theta_w = gf_rad((gf_real)r->tw);
        par.phi = gf_rad((gf_real)r->ph);
        par.phi_w = gf_rad((gf_real)r->pw);
        st = gf_rsf_create(&par, NULL, NULL, &rsf);
        gf_rsf_destroy(&rsf);
        if (st == GF_OK) return;
    }
}

/* A status of the validation or of the planning (nothing marched) is a refusal. */
static int sweep_refusal(gf_status st) { return st == GF_EUNSUPPORTED || st == GF_ENOSOLUTION || st == GF_EINVAL; }

/* the run's hopper (degrees to radians) and n */
static void sweep_hopper(const sweep_run *r, int n, gf_moc_params *base, gf_moc_config *cfg) {
    memset(cfg, 0, sizeof *cfg);
    cfg->n = n;
    base->theta_w = gf_rad((gf_real)r->tw);
    base->phi = gf_rad((gf_real)r->ph);
    base->phi_w = gf_rad((gf_real)r->pw);
}

static void sweep_switch(sweep_run *r, int n) {
    gf_moc_disc_params s = gf_moc_disc_params_defaults();
    gf_moc_config cfg;
    gf_moc_disc d;
    double t0 = gfio_seconds();
    sweep_hopper(r, n, &s.base, &cfg);
    s.psi_a = gf_rad((gf_real)r->pa);
    r->st = gf_moc_disc_create(&s, &cfg, NULL, &d);
    r->secs = gfio_seconds() - t0;
    r->strips = d.n_strips;
    r->nodes = d.n_disc;
    r->trac = (double)d.max_rel_traction;
    snprintf(r->why, sizeof r->why, "%s", d.why);
    if (r->st == GF_OK) r->outcome = all_finite(&d) && r->trac <= 1e-10 ? 0 : 2;
    else r->outcome = sweep_refusal(r->st) && d.n_disc == 0 ? 1 : 2;
    gf_moc_disc_destroy(&d);
}

static void sweep_transition(sweep_run *r, int n) {
    gf_moc_trans_params s = gf_moc_trans_params_defaults();
    gf_moc_config cfg;
    gf_moc_trans t;
    double t0 = gfio_seconds();
    sweep_hopper(r, n, &s.base, &cfg);
    s.phi_wb = s.base.phi_w;
    s.k_janssen = (gf_real)((1.0 - sin((double)s.base.phi)) / (1.0 + sin((double)s.base.phi)));
    r->st = gf_moc_trans_create(&s, &cfg, NULL, &t);
    r->secs = gfio_seconds() - t0;
    r->strips = t.have_track ? t.track.n_strips : 0;
    r->nodes = t.have_track ? t.track.n_disc : 0;
    r->trac = (double)t.max_rel_traction;
    snprintf(r->why, sizeof r->why, "%s", t.why);
    if (r->st == GF_OK) r->outcome = (!t.have_track || all_finite(&t.track)) && r->trac <= 1e-10 ? 0 : 2;
    else r->outcome = sweep_refusal(r->st) && t.n_cauchy == 0 ? 1 : 2;
    gf_moc_trans_destroy(&t);
}

static void sweep_line(FILE *f, int scene, const sweep_run *r, int n) {
    char why[GF_WHY_SIZE];
    int i;
    for (i = 0; r->why[i] && i < (int)sizeof why - 1; i++) why[i] = r->why[i] == ',' ? ';' : r->why[i];
    why[i] = '\0';
    fprintf(f, "%d,%s", scene, r->transition ? "transition" : "switch");
    gfio_csv_num(f, r->tw);
    gfio_csv_num(f, r->ph);
    gfio_csv_num(f, r->pw);
    gfio_csv_num(f, r->transition ? (double)NAN : r->pa);
    gfio_csv_int(f, n);
    gfio_csv_str(f, OUTCOME[r->outcome]);
    gfio_csv_str(f, gf_status_name(r->st));
    gfio_csv_int(f, r->strips);
    gfio_csv_int(f, r->nodes);
    gfio_csv_num(f, r->trac);
    gfio_csv_num(f, r->secs);
    gfio_csv_str(f, why);
    fputc('\n', f);
}

static const char SWEEP_HEADER[] =
    "scene,kind,theta_w_deg,phi_deg,phi_w_deg,psi_a_deg,n,outcome,status,strips,discontinuity_nodes,"
    "max_rel_traction,seconds,reason\n";

/* sweep_map.svg: theta_w against phi, one panel per kind, a dot per run coloured by outcome */
static int sweep_map(const char *dir, const sweep_run *runs, int count, long seed, int n) {
    static const char *const colour[3] = {"#2ca02c", "#ff7f0e", "#d62728"};
    FILE *f = gfio_open(dir, "sweep_map.svg");
    gfio_svg s;
    int kind, o, i;
    double *x, *y;
    if (!f) return 1;
    x = (double *)malloc(2 * (size_t)(count + 1) * sizeof(double));
    if (!x) {
        fclose(f);
        return 1;
    }
    y = x + count + 1;
    gfio_svg_open(&s, f, 1300.0, 560.0);
    for (kind = 0; kind < 2; kind++) {
        char title[160];
        snprintf(title, sizeof title, "%s scene, %d random hoppers, seed %ld, n %d", kind ? "transition" : "switch",
                 count / 2, seed, n);
        gfio_svg_axes(&s, 650.0 * kind, 0.0, 650.0, 560.0, 8.0, 47.0, 18.0, 47.0, 0, title, "theta_w (deg)", "phi (deg)");
        for (o = 0; o < 3; o++) {
            char label[64];
            int m = 0;
            for (i = 0; i < count; i++)
                if (runs[i].transition == kind && runs[i].outcome == o) {
                    x[m] = runs[i].tw;
                    y[m++] = runs[i].ph;
                }
            gfio_svg_points(&s, m, x, y, 4.0, colour[o]);
            snprintf(label, sizeof label, "%s: %d", OUTCOME[o], m);
            gfio_svg_legend(&s, label, colour[o], 0);
        }
    }
    gfio_svg_close(&s);
    free(x);
    return gfio_close(f);
}

static int random_sweep(const char *count_s, long seed, int n, const char *out) {
    long count = 0;
    unsigned long long st = 0x9E3779B97F4A7C15ULL ^ (unsigned long long)seed;
    sweep_run *runs;
    FILE *csv = NULL;
    int i, k, failed = 0, tally[2][3] = {{0, 0, 0}, {0, 0, 0}}, rc = 0;
    if (!gfio_parse_long(count_s, &count) || count < 1 || count > 100000) {
        fprintf(stderr, "error: --sweep %s with --seed: a scene count 1..100000\n", count_s);
        return 2;
    }
    runs = (sweep_run *)calloc(2 * (size_t)count, sizeof *runs);
    if (!runs) {
        fprintf(stderr, "error: out of memory\n");
        return 1;
    }
    if (out && !(csv = gfio_open(out, "sweep.csv"))) {
        free(runs);
        return 1;
    }
    sweep_uniform(&st);
    fputs(SWEEP_HEADER, stdout);
    if (csv) fputs(SWEEP_HEADER, csv);
    for (i = 0; i < count; i++) {
        sweep_run *r = &runs[2 * i];
        sweep_draw(&st, r);
        r[1] = r[0];
        r[1].transition = 1;
        sweep_switch(&r[0], n);
        sweep_transition(&r[1], n);
        for (k = 0; k < 2; k++) {
            sweep_line(stdout, i, &r[k], n);
            if (csv) sweep_line(csv, i, &r[k], n);
            tally[k][r[k].outcome]++;
            failed += r[k].outcome == 2;
        }
        if (STUDY_TTY()) fprintf(stderr, "\rscene %d of %ld", i + 1, count);
    }
    if (STUDY_TTY()) fputc('\n', stderr);
    fprintf(stderr, "# sweep seed %ld, %ld hoppers, n %d: switch %d ok, %d refused, %d failed; transition %d ok, %d refused, %d failed\n",
            seed, count, n, tally[0][0], tally[0][1], tally[0][2], tally[1][0], tally[1][1], tally[1][2]);
    if (csv && gfio_close(csv)) rc = 1;
    if (out && !rc) rc = sweep_map(out, runs, 2 * (int)count, seed, n);
    free(runs);
    return rc ? rc : (failed ? 1 : 0);
}

int main(int argc, char **argv) {
    const char *out = NULL, *list = NULL;
    int n = 40, have_seed = 0, seed = 0, have_n = 0, have_psi_a = 0;
    double psi_a = 5;
    int i, a, b, c, failed = 0;
    FILE *fw = NULL, *fa = NULL;
    gf_moc_disc keep[3][3][3];
    int have[3][3][3];
    for (i = 1; i < argc; i++) {
        int r = 0;
        if (gfio_is(argv[i], "--help") || gfio_is(argv[i], "-h")) {
            usage(stdout);
            return 0;
        }
        if (!r && (r = gfio_arg_int(argc, argv, &i, "--n", 2, 2000, &n)) == 1) have_n = 1;
        if (!r && (r = gfio_arg_double(argc, argv, &i, "--psi-a", 0.0, 1, 45.0, 1, &psi_a)) == 1) have_psi_a = 1;
        if (!r) r = gfio_arg_string(argc, argv, &i, "--out", &out);
        if (!r) r = gfio_arg_string(argc, argv, &i, "--sweep", &list);
        if (!r && (r = gfio_arg_int(argc, argv, &i, "--seed", 0, 2147483647L, &seed)) == 1) have_seed = 1;
        if (r < 0) return 2;
        if (r == 0) {
            fprintf(stderr, "error: unknown argument '%s' (see --help)\n", argv[i]);
            return 2;
        }
    }
    if (have_seed && !list) {
        fprintf(stderr, "error: --seed needs --sweep N (the number of random hoppers)\n");
        return 2;
    }
    if (list && have_seed && have_psi_a) { /* refused, not ignored */
        fprintf(stderr, "error: --psi-a has no effect with --seed (each random hopper draws its psi_A)\n");
        return 2;
    }
    if (list && !have_seed && (have_n || out)) {
        fprintf(stderr, "error: %s has no effect with --sweep N1,N2,... (the list gives the N; no files)\n",
                have_n ? "--n" : "--out");
        return 2;
    }
    if (list && have_seed) return random_sweep(list, seed, n, out);
    if (list) return sweep(list, psi_a);
    if (out) {
        fw = gfio_open(out, "wall.csv");
        fa = gfio_open(out, "axis.csv");
        if (!fw || !fa) return 1;
        fputs("theta_w_deg,phi_deg,phi_w_deg,x_m,y_m,p_Pa,psi_rad,sigma_nn_Pa\n", fw);
        fputs("theta_w_deg,phi_deg,phi_w_deg,x_m,y_m,p_Pa,psi_rad,sigma_nn_Pa\n", fa);
    }
    printf("theta_w_deg,phi_deg,phi_w_deg,status,discontinuity_nodes,corners,x_D_m,y_D_m,wall_sigma_nn_6m_Pa,jump_D_Pa,seconds\n");
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++)
            for (c = 0; c < 3; c++) {
                gf_moc_disc *d = &keep[a][b][c];
                double secs;
                gf_status st = run_case(a, b, c, (int)n, psi_a, d, &secs);
                have[a][b][c] = st == GF_OK;
                if (st != GF_OK) {
                    fprintf(stderr, "case theta_w %g phi %g phi_w %g: %s: %s\n", TW[a], PH[b], PW[c], gf_status_name(st), d->why);
                    failed = 1;
                }
                printf("%g,%g,%g,%s,%d,%d", TW[a], PH[b], PW[c], gf_status_name(st), d->n_disc, d->n_corners);
                gfio_csv_num(stdout, d->n_corners > 1 ? (double)d->corner[1].x : (double)NAN);
                gfio_csv_num(stdout, d->n_corners > 1 ? (double)d->corner[1].y : (double)NAN);
                gfio_csv_num(stdout, st == GF_OK ? wall_at(d, 6.0) : (double)NAN);
                gfio_csv_num(stdout, st == GF_OK ? jump_d(d) : (double)NAN);
                gfio_csv_num(stdout, secs);
                printf("\n");
                if (st == GF_OK && fw) {
                    profiles_csv(fw, 1, d, a, b, c);
                    profiles_csv(fa, 0, d, a, b, c);
                }
            }
    if (out) {
        /* Figs 4.28/4.29: theta_w 15, 23, 30 (phi 30, phi_w 11.5); 4.30/4.31: phi 20, 30, 35
           (theta_w 23, phi_w 11.5); 4.32/4.33: phi_w 11.5, 13, 14.5 (theta_w 23, phi 30) */
        static const char *const lt[3] = {"theta_w 15 deg", "theta_w 23 deg", "theta_w 30 deg"};
        static const char *const lp[3] = {"phi 20 deg", "phi 30 deg", "phi 35 deg"};
        static const char *const lw[3] = {"phi_w 11.5 deg", "phi_w 13 deg", "phi_w 14.5 deg"};
        gf_moc_disc set[3];
        if (have[0][1][0] && have[1][1][0] && have[2][1][0]) {
            set[0] = keep[0][1][0]; set[1] = keep[1][1][0]; set[2] = keep[2][1][0];
            figure(out, "fig4_28_wall_theta_w.svg", "Wall normal pressure, phi 30, phi_w 11.5 deg (Fig. 4.28)", 1, set, lt);
            figure(out, "fig4_29_axis_theta_w.svg", "Axis normal pressure, phi 30, phi_w 11.5 deg (Fig. 4.29)", 0, set, lt);
        }
        if (have[1][0][0] && have[1][1][0] && have[1][2][0]) {
            set[0] = keep[1][0][0]; set[1] = keep[1][1][0]; set[2] = keep[1][2][0];
            figure(out, "fig4_30_wall_phi.svg", "Wall normal pressure, theta_w 23, phi_w 11.5 deg (Fig. 4.30)", 1, set, lp);
            figure(out, "fig4_31_axis_phi.svg", "Axis normal pressure, theta_w 23, phi_w 11.5 deg (Fig. 4.31)", 0, set, lp);
        }
        if (have[1][1][0] && have[1][1][1] && have[1][1][2]) {
            set[0] = keep[1][1][0]; set[1] = keep[1][1][1]; set[2] = keep[1][1][2];
            figure(out, "fig4_32_wall_phi_w.svg", "Wall normal pressure, theta_w 23, phi 30 deg (Fig. 4.32)", 1, set, lw);
            figure(out, "fig4_33_axis_phi_w.svg", "Axis normal pressure, theta_w 23, phi 30 deg (Fig. 4.33)", 0, set, lw);
        }
        if (gfio_close(fw) || gfio_close(fa)) failed = 1;
        fprintf(stderr, "wrote %s/wall.csv, axis.csv, fig4_28..fig4_33 SVGs\n", out);
    }
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++)
            for (c = 0; c < 3; c++) gf_moc_disc_destroy(&keep[a][b][c]);
    return failed;
}
