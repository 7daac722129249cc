/* en1991 - EN 1991-4:2006 symmetrical silo loads: filling and discharge on the vertical walls and
   the hopper (granflow.h, gf_en1991_*).

   Prints a CSV header and one data line (z0, class, discharge factors, transition pressures,
   hopper coefficients); with --out DIR writes DIR/profile.csv (down the bin), DIR/hopper.csv (up
   the hopper, with --hopper) and DIR/en1991.svg. Defaults: the worked example of a circular
   cement silo (d_c 5 m, h_c 8 m, gamma 16 kN/m^3, K 0.45, mu 0.458, phi_r 36 deg).

     cc -O2 -I. examples/en1991.c -o build/en1991 -lm
     build/en1991 --shape circular --dc 5 --hc 8 --gamma 16000 --K 0.45 --mu 0.458 --phi-r 36 \
         --hopper conical --beta 25 --hh 5.36 --mu-h 0.35 --phi-i 30 --out out/en1991

   Angles on the command line are in degrees; the CSV files use SI units. */
#define GRANFLOW_IMPLEMENTATION
#include "granflow.h"
#include "gf_io.h"
#include <math.h>

static void usage(FILE *f) {
    fprintf(f,
            "usage: en1991 [flags]\n"
            "EN 1991-4:2006 symmetrical loads of a silo: filling and discharge on the vertical\n"
            "walls (Janssen for slender silos, the modified depth function for squat and\n"
            "intermediate ones) and on the hopper. Prints a CSV header and one data line.\n"
            "Defaults: the worked example, circular d_c 5 m, h_c 8 m, gamma 16000 N/m^3, K 0.45,\n"
            "mu 0.458, phi_r 36 deg, no hopper.\n"
            "  --shape S       circular | rect | planar (a long silo of width d_c, per unit length:\n"
            "                  EN 1991-4 has no clause; A/U = d_c/2 is used) (default circular)\n"
            "  --dc M          circular: inner diameter; rect: the SHORTER side; planar: width\n"
            "  --b M           rect: the longer side, >= d_c\n"
            "  --hc M          height of the vertical walls, transition to equivalent surface;\n"
            "                  h_c/d_c >= 0.4 (below: a retaining silo, refused)\n"
            "  --gamma N_M3    unit weight of the solid (N/m^3)\n"
            "  --K K           lateral pressure ratio, > 0 (EN: K = 1.1 (1 - sin phi_im))\n"
            "  --mu MU         wall friction coefficient, >= 0\n"
            "  --phi-r DEG     angle of repose (squat and intermediate silos), [0, 90)\n"
            "  --hopper H      none | conical (circular plan) | pyramidal (square plan) |\n"
            "                  wedge (planar or rect plan) | rect (rect plan) (default none)\n"
            "  --beta DEG      hopper apex half-angle from the vertical, (0, 90)\n"
            "  --hh M          hopper height from the apex to the transition, > 0\n"
            "  --mu-h MU       hopper wall friction coefficient, [0, tan phi_i]\n"
            "  --phi-i DEG     angle of internal friction, (0, 90)\n"
            "  --Cb C          bottom load magnifier of EN 1991-4 (6.2), >= 1 (default 1)\n"
            "  --n-form F      derived | printed: the discharge exponent of EN 1991-4 (6.8) by\n"
            "                  slice equilibrium, S (F mu cot beta + F - 1) (default), or as\n"
            "                  printed, S (F mu cot beta + F) - 2 (equal for S = 2)\n"
            "  --n N           rows of profile.csv and hopper.csv - 1, 2..100000 (default 100)\n"
            "  --out DIR       write DIR/profile.csv (z_m, p_hf_Pa, p_wf_Pa, p_vf_Pa, p_he_Pa,\n"
            "                  p_we_Pa, n_zSk_N_m; z down from the equivalent surface),\n"
            "                  DIR/hopper.csv with --hopper (x_m, p_nf_Pa, p_tf_Pa, p_ne_Pa,\n"
            "                  p_te_Pa, p_v_fill_Pa, p_v_dis_Pa; x up from the apex) and\n"
            "                  DIR/en1991.svg\n"
            "  --help          this text\n"
            "Columns of the data line: shape, d_c_m, h_c_m, hc_over_dc, A_over_U_m, z0_m (0 when\n"
            "mu = 0: infinite), class (squat|intermediate|slender), h0_m, p_h0_Pa, C_h, C_w,\n"
            "p_hf_transition_Pa, p_vf_transition_Pa, hopper, steep (1 steep, 0 shallow), S,\n"
            "mu_heff, p_vft_Pa, F_f, n_f, F_e, n_e, n_form (the hopper columns are 0 without one).\n"
            "Bad flags or parameters: message on stderr, exit status 2, no data line.\n");
}

typedef struct options {
    gf_en1991_params par;
    gf_en1991_config cfg;
    int n, have_beta, have_hh, have_muh, have_phii;
    const char *out;
} options;

static int parse_number(int argc, char **argv, int *i, options *o) {
    double v = 0;
    int r;
#define NUM(flag, target)                                                                      \
    if ((r = gfio_arg_double(argc, argv, i, flag, -1e300, 0, 1e300, 0, &v)) != 0) {           \
        if (r > 0) target;                                                                     \
        return r;                                                                              \
    }
    NUM("--dc", o->par.d_c = (gf_real)v)
    NUM("--b", o->par.b = (gf_real)v)
    NUM("--hc", o->par.h_c = (gf_real)v)
    NUM("--gamma", o->par.gamma = (gf_real)v)
    NUM("--K", o->par.K = (gf_real)v)
    NUM("--mu", o->par.mu = (gf_real)v)
    NUM("--phi-r", o->par.phi_r = gf_rad((gf_real)v))
    NUM("--beta", (o->par.beta = gf_rad((gf_real)v), o->have_beta = 1))
    NUM("--hh", (o->par.h_h = (gf_real)v, o->have_hh = 1))
    NUM("--mu-h", (o->par.mu_h = (gf_real)v, o->have_muh = 1))
    NUM("--phi-i", (o->par.phi_i = gf_rad((gf_real)v), o->have_phii = 1))
    NUM("--Cb", o->par.C_b = (gf_real)v)
#undef NUM
    return 0;
}

/* Returns 0 to run, 1 for --help, -1 on a bad command line. */
static int parse(int argc, char **argv, options *o) {
    static const char *const shapes[] = {"circular", "rect", "planar", NULL};
    static const char *const hoppers[] = {"none", "conical", "pyramidal", "wedge", "rect", NULL};
    static const char *const forms[] = {"derived", "printed", NULL};
    int i, k = 0;
    for (i = 1; i < argc; i++) {
        int r;
        if (gfio_is(argv[i], "--help") || gfio_is(argv[i], "-h")) return 1;
        r = parse_number(argc, argv, &i, o);
        if (!r && (r = gfio_arg_choice(argc, argv, &i, "--shape", shapes, &k)) > 0)
            o->par.shape = (gf_en1991_shape)k;
        if (!r && (r = gfio_arg_choice(argc, argv, &i, "--hopper", hoppers, &k)) > 0)
            o->par.hopper = (gf_en1991_hopper_shape)k;
        if (!r && (r = gfio_arg_choice(argc, argv, &i, "--n-form", forms, &k)) > 0)
            o->cfg.n_form = (gf_en1991_n_form)k;
        if (!r) r = gfio_arg_int(argc, argv, &i, "--n", 2, 100000, &o->n);
        if (!r) r = gfio_arg_string(argc, argv, &i, "--out", &o->out);
        if (r < 0) return -1;
        if (r == 0) {
            fprintf(stderr, "error: unknown flag '%s' (see --help)\n", argv[i]);
            return -1;
        }
    }
    if (o->par.hopper != GF_EN1991_HOPPER_NONE &&
        !(o->have_beta && o->have_hh && o->have_muh && o->have_phii)) {
        fprintf(stderr, "error: --hopper needs --beta, --hh, --mu-h and --phi-i\n");
        return -1;
    }
    {
        static const char *const hopper[] = {"--beta", "--hh", "--mu-h", "--phi-i", "--Cb", "--n-form", NULL};
        static const char *const rect[] = {"--b", NULL};
        if (o->par.hopper == GF_EN1991_HOPPER_NONE &&
            gfio_refuse_flags(argc, argv, hopper, "is a hopper flag (no effect without --hopper)"))
            return -1;
        if (o->par.shape != GF_EN1991_RECTANGULAR &&
            gfio_refuse_flags(argc, argv, rect, "is the rect plan's longer side (no effect without --shape rect)"))
            return -1;
    }
    return 0;
}

static const char *class_name(gf_en1991_class c) {
    return c == GF_EN1991_SLENDER ? "slender" : c == GF_EN1991_INTERMEDIATE ? "intermediate"
                                                                            : "squat";
}

/* Tables of the loads: bin rows v[7*(n+1)] (z, p_hf, p_wf, p_vf, p_he, p_we, n_zsk) and hopper
   rows h[7*(n+1)] (x, p_nf, p_tf, p_ne, p_te, p_v_fill, p_v_dis); *nh = hopper rows kept (the
   apex row is dropped when an exponent n < 0 makes p_v unbounded there). */
static int tables(const gf_en1991 *en, int n, double *v, double *h, int *nh) {
    int i;
    *nh = 0;
    for (i = 0; i <= n; i++) {
        gf_en1991_bin_point b;
        gf_real z = en->par.h_c * (gf_real)i / (gf_real)n;
        double *r = v + 7 * i;
        if (gf_en1991_bin_at(en, z, &b) != GF_OK) return -1;
        r[0] = (double)z;
        r[1] = (double)b.p_hf;
        r[2] = (double)b.p_wf;
        r[3] = (double)b.p_vf;
        r[4] = (double)b.p_he;
        r[5] = (double)b.p_we;
        r[6] = (double)b.n_zsk;
    }
    if (en->par.hopper == GF_EN1991_HOPPER_NONE) return 0;
    for (i = 0; i <= n; i++) {
        gf_en1991_hopper_point p;
        gf_real x = en->par.h_h * (gf_real)i / (gf_real)n;
        double *r = h + 7 * *nh;
        gf_status st = gf_en1991_hopper_at(en, x, &p);
        if (st == GF_EDOMAIN && i == 0) {
            fprintf(stderr, "note: n = %g < 0: p_v is unbounded at the apex; hopper.csv starts "
                            "above it\n", (double)(en->n_e < 0 ? en->n_e : en->n_f));
            continue;
        }
        if (st != GF_OK) return -1;
        r[0] = (double)x;
        r[1] = (double)p.p_nf;
        r[2] = (double)p.p_tf;
        r[3] = (double)p.p_ne;
        r[4] = (double)p.p_te;
        r[5] = (double)p.p_v_fill;
        r[6] = (double)p.p_v_dis;
        (*nh)++;
    }
    return 0;
}

static int write_csv(const char *dir, const char *name, const char *header, int rows,
                     const double *v) {
    FILE *f = gfio_open(dir, name);
    int i;
    if (!f) return -1;
    fprintf(f, "%s\n", header);
    for (i = 0; i < rows; i++) gfio_csv_row(f, 7, v + 7 * i);
    return gfio_close(f);
}

/* One panel: columns cols[] of the rows against the height y = yof(row). */
static void panel(gfio_svg *s, double left, int rows, const double *v, int bin, const char *title,
                  const char *ylabel, double ymax) {
    static const char *const bl[5] = {"p_hf filling", "p_wf filling", "p_vf filling",
                                      "p_he discharge", "p_we discharge"};
    static const char *const hl[4] = {"p_nf filling", "p_tf filling", "p_ne discharge",
                                      "p_te discharge"};
    int c, i, nc = bin ? 5 : 4;
    double pmax = 0, *x = (double *)malloc(2 * (size_t)rows * sizeof(double)), *y;
    if (!x) return;
    y = x + rows;
    for (i = 0; i < rows; i++)
        for (c = 1; c <= nc; c++)
            if (v[7 * i + c] / 1000 > pmax) pmax = v[7 * i + c] / 1000;
    gfio_svg_axes(s, left, 0.0, 560.0, 640.0, 0.0, 1.05 * pmax + 1e-9, 0.0, ymax, 0, title,
                  "pressure (kPa)", ylabel);
    for (c = 1; c <= nc; c++) {
        for (i = 0; i < rows; i++) {
            x[i] = v[7 * i + c] / 1000;
            y[i] = bin ? ymax - v[7 * i] : v[7 * i];
        }
        gfio_svg_polyline(s, rows, x, y, gfio_color(c - 1), 2.0, bin ? c > 3 : c > 2);
        gfio_svg_legend(s, bin ? bl[c - 1] : hl[c - 1], gfio_color(c - 1), bin ? c > 3 : c > 2);
    }
    free(x);
}

static int write_svg(const char *dir, const gf_en1991 *en, int n, const double *v, int nh,
                     const double *h) {
    FILE *f = gfio_open(dir, "en1991.svg");
    gfio_svg s;
    char title[160];
    if (!f) return -1;
    gfio_svg_open(&s, f, nh > 0 ? 1120.0 : 560.0, 640.0);
    snprintf(title, sizeof title, "EN 1991-4 bin, %s, z0 %.3g m", class_name(en->slenderness),
             (double)en->z0);
    panel(&s, 0.0, n + 1, v, 1, title, "height above the transition (m)", (double)en->par.h_c);
    if (nh > 0)
        panel(&s, 560.0, nh, h, 0, "EN 1991-4 hopper", "height above the apex x (m)",
              (double)en->par.h_h);
    gfio_svg_close(&s);
    return gfio_close(f);
}

static void data_line(const gf_en1991 *en) {
    static const char *const shapes[3] = {"circular", "rect", "planar"};
    static const char *const hoppers[5] = {"none", "conical", "pyramidal", "wedge", "rect"};
    const gf_en1991_params *p = &en->par;
    printf("shape,d_c_m,h_c_m,hc_over_dc,A_over_U_m,z0_m,class,h0_m,p_h0_Pa,C_h,C_w,"
           "p_hf_transition_Pa,p_vf_transition_Pa,hopper,steep,S,mu_heff,p_vft_Pa,F_f,n_f,F_e,"
           "n_e,n_form\n");
    printf("%s", shapes[p->shape]);
    gfio_csv_num(stdout, (double)p->d_c);
    gfio_csv_num(stdout, (double)p->h_c);
    gfio_csv_num(stdout, (double)en->ratio);
    gfio_csv_num(stdout, (double)(en->A / en->U));
    gfio_csv_num(stdout, (double)en->z0);
    gfio_csv_str(stdout, class_name(en->slenderness));
    gfio_csv_num(stdout, (double)en->h0);
    gfio_csv_num(stdout, (double)en->p_h0);
    gfio_csv_num(stdout, (double)en->C_h);
    gfio_csv_num(stdout, (double)en->C_w);
    gfio_csv_num(stdout, (double)en->p_hf_t);
    gfio_csv_num(stdout, (double)en->p_vf_t);
    gfio_csv_str(stdout, hoppers[p->hopper]);
    gfio_csv_int(stdout, (long)en->steep);
    gfio_csv_num(stdout, (double)en->S);
    gfio_csv_num(stdout, (double)en->mu_heff);
    gfio_csv_num(stdout, (double)en->p_vft);
    gfio_csv_num(stdout, (double)en->F_f);
    gfio_csv_num(stdout, (double)en->n_f);
    gfio_csv_num(stdout, (double)en->F_e);
    gfio_csv_num(stdout, (double)en->n_e);
    gfio_csv_str(stdout, en->cfg.n_form == GF_EN1991_N_PRINTED ? "printed" : "derived");
    fputc('\n', stdout);
}

int main(int argc, char **argv) {
    options o;
    gf_en1991 en;
    gf_status st;
    double *v = NULL, *h;
    int pr, nh = 0, rc = 0;
    memset(&o, 0, sizeof o);
    o.par = gf_en1991_params_defaults();
    o.n = 100;
    pr = parse(argc, argv, &o);
    if (pr == 1) {
        usage(stdout);
        return 0;
    }
    if (pr < 0) return 2;
    st = gf_en1991_loads(&o.par, &o.cfg, &en);
    if (st != GF_OK) {
        fprintf(stderr, "error: EN 1991-4 loads: %s: %s\n", gf_status_string(st), en.why);
        return 2;
    }
    v = (double *)malloc(14 * ((size_t)o.n + 1) * sizeof(double));
    if (!v) {
        fprintf(stderr, "error: out of memory\n");
        return 1;
    }
    h = v + 7 * ((size_t)o.n + 1);
    if (tables(&en, o.n, v, h, &nh) != 0) {
        fprintf(stderr, "error: evaluating the loads failed\n");
        rc = 1;
    } else if (o.out &&
               (write_csv(o.out, "profile.csv",
                          "z_m,p_hf_Pa,p_wf_Pa,p_vf_Pa,p_he_Pa,p_we_Pa,n_zSk_N_m", o.n + 1, v) ||
                (nh > 0 && write_csv(o.out, "hopper.csv",
                                     "x_m,p_nf_Pa,p_tf_Pa,p_ne_Pa,p_te_Pa,p_v_fill_Pa,p_v_dis_Pa",
                                     nh, h)) ||
                write_svg(o.out, &en, o.n, v, nh, h))) {
        rc = 1;
    }
    if (rc == 0) {
        data_line(&en);
        if (o.out)
            fprintf(stderr, "wrote %s/profile.csv%s and %s/en1991.svg\n", o.out,
                    nh > 0 ? ", hopper.csv" : "", o.out);
    }
    free(v);
    return rc;
}
