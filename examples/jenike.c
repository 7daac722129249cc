/* jenike - Jenike's mass-flow boundary, flow factor and critical outlet from the kit's own radial
   stress field (granflow.h: gf_jenike_*, gf_rsf with geometry plane or axisymmetric).

   Prints a CSV header and one data line: theta_w_max (the largest hopper half-angle at which the
   passive radial stress field exists, to 1e-7 rad), the published approximate cone boundary,
   Jenike's wedge (plane-flow) boundary as charted by Schulze (docs/jenike.md), the mass-flow
   boundary of the chosen geometry, the flow factor at --theta-w and, with a flow function
   (--ff-a, --ff-b), the critical outlet.
   The reason the field fails beyond theta_w_max goes to stderr. With --out DIR: the design chart
   (the boundaries against phi_w for delta = 30, 40, 50, 60 deg, or the one of --chart-delta,
   both geometries) as DIR/jenike_chart.csv and DIR/jenike_chart.svg.

     cc -O2 -I. examples/jenike.c -o build/jenike -lm
     build/jenike --phi 30 --phi-w 11.5 --geometry axisymmetric --ff-a 0.25 --ff-b 500 --rho 1500

   Angles on the command line are in degrees; the CSV files use degrees too (say so in names). */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L /* isatty: progress on stderr only when it is a terminal */
#include <unistd.h>
#define JENIKE_TTY() isatty(2)
#else
#define JENIKE_TTY() 0
#endif
#define GRANFLOW_IMPLEMENTATION
#include "granflow.h"
#include "gf_io.h"
#include <math.h>

static void usage(FILE *f) {
    fprintf(f,
            "usage: jenike [flags]\n"
            "Jenike's mass-flow boundary: the largest hopper half-angle theta_w_max at which\n"
            "the passive radial stress field exists (a cone's mass-flow limit; in the plane it\n"
            "exists much further, and a wedge's limit is Jenike's plane-flow chart), the flow\n"
            "factor ff and the critical outlet for a flow function sigma_c = a sigma_1 + b.\n"
            "CSV header + one data line.\n"
            "  --phi DEG        effective angle of internal friction delta, (0, 90) (default 30)\n"
            "  --phi-w DEG      wall friction angle, [0, phi) (default 11.5)\n"
            "  --geometry G     plane (wedge) | axisymmetric (cone; 'conical' accepted)\n"
            "                   (default axisymmetric)\n"
            "  --theta-w DEG    half-angle of the flow factor, (0, theta_w_max] (default\n"
            "                   theta_mass_flow - 3)\n"
            "  --ff-a A         flow function slope a >= 0 (with --ff-b)\n"
            "  --ff-b PA        flow function intercept b (Pa)\n"
            "  --rho RHO        bulk density kg/m^3 > 0 for the outlet (default 1500)\n"
            "  --g G            gravity m/s^2 > 0 (default 9.81)\n"
            "  --chart-step DEG phi_w step of the chart, [1, 20] (default 10)\n"
            "  --chart-delta D  chart only delta = D: 30 | 40 | 50 | 60 (default all four)\n"
            "  --out DIR        write DIR/jenike_chart.csv (geometry, delta_deg, phi_w_deg,\n"
            "                   theta_w_max_deg, bounded, theta_c_approx_deg,\n"
            "                   theta_plane_chart_deg; theta_w_max 0: no field even at\n"
            "                   0.5 deg) and DIR/jenike_chart.svg\n"
            "  --help           this text\n"
            "Columns: phi_deg, phi_w_deg, geometry, theta_w_max_deg, bounded (1: the field ends\n"
            "there; 0: it exists up to 89.9 deg, the search range), theta_c_approx_deg (the\n"
            "published cone formula; 0 for delta < 19.47 deg where it has no value),\n"
            "theta_plane_chart_deg (Jenike's wedge boundary as charted by Schulze for delta\n"
            "25-60 deg; 0 outside the charts or with phi_w above the boundary: funnel flow),\n"
            "theta_mass_flow_deg (cone: theta_w_max; wedge: theta_plane_chart_deg),\n"
            "theta_w_ff_deg, ff, s_wall (p/(rho g r) at the wall), H, sigma_c_crit_Pa, B_crit_m\n"
            "(0 without --ff-a/--ff-b), solves.\n"
            "Bad flags or parameters: message on stderr, exit status 2, no data line.\n");
}

typedef struct options {
    double phi, phi_w, theta_w, a, b, rho, g, step;
    int geometry, have_a, have_b, chart_delta; /* chart_delta: 0 all, k + 1 the k-th of deltas */
    const char *out;
} options;

static int parse(int argc, char **argv, options *o) {
    static const char *const geos[] = {"plane", "axisymmetric", "conical", NULL};
    static const char *const chart_deltas[] = {"30", "40", "50", "60", NULL};
    int i;
    for (i = 1; i < argc; i++) {
        int r = 0, k = 0;
        if (gfio_is(argv[i], "--help") || gfio_is(argv[i], "-h")) return 1;
        if (!r) r = gfio_arg_double(argc, argv, &i, "--phi", 0.0, 1, 90.0, 1, &o->phi);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--phi-w", 0.0, 0, 90.0, 1, &o->phi_w);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--theta-w", 0.0, 1, 90.0, 1, &o->theta_w);
        if (!r && (r = gfio_arg_double(argc, argv, &i, "--ff-a", 0.0, 0, 1e6, 0, &o->a)) > 0)
            o->have_a = 1;
        if (!r && (r = gfio_arg_double(argc, argv, &i, "--ff-b", -1e12, 0, 1e12, 0, &o->b)) > 0)
            o->have_b = 1;
        if (!r) r = gfio_arg_double(argc, argv, &i, "--rho", 0.0, 1, 1e6, 0, &o->rho);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--g", 0.0, 1, 1e3, 0, &o->g);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--chart-step", 1.0, 0, 20.0, 0, &o->step);
        if (!r && (r = gfio_arg_choice(argc, argv, &i, "--geometry", geos, &k)) > 0)
            o->geometry = k ? 1 : 0;
        if (!r && (r = gfio_arg_choice(argc, argv, &i, "--chart-delta", chart_deltas, &k)) > 0)
            o->chart_delta = k + 1;
        if (!r) r = gfio_arg_string(argc, argv, &i, "--out", &o->out);
        if (r < 0) return -1;
        if (r == 0) {
            fprintf(stderr, "error: unknown flag '%s' (see --help)\n", argv[i]);
            return -1;
        }
    }
    if (!(o->phi_w < o->phi)) {
        fprintf(stderr, "error: --phi-w %g must be below --phi %g\n", o->phi_w, o->phi);
        return -1;
    }
    if (o->have_a != o->have_b) {
        fprintf(stderr, "error: --ff-a and --ff-b go together\n");
        return -1;
    }
    {
        static const char *const outlet[] = {"--rho", "--g", NULL};
        static const char *const chart[] = {"--chart-step", "--chart-delta", NULL};
        if (!o->have_a && gfio_refuse_flags(argc, argv, outlet, "is for the critical outlet (no effect without --ff-a, --ff-b)"))
            return -1;
        if (!o->out && gfio_refuse_flags(argc, argv, chart, "shapes the chart of --out (no effect without it)"))
            return -1;
    }
    return 0;
}

#define CHART_MAX 64
typedef struct chart_row {
    int geometry;
    double delta, phi_w, theta_max, theta_c, theta_p;
    int bounded;
} chart_row;

/* The design chart: theta_w_max against phi_w = 0, step, ... < delta for delta 30...60 (or the
   one of --chart-delta). */
static int chart(const options *o, chart_row *rows, int *n) {
    static const double deltas[4] = {30, 40, 50, 60};
    int g, k;
    double w;
    *n = 0;
    for (g = 1; g >= 0; g--)
        for (k = 0; k < 4; k++)
            for (w = 0; (!o->chart_delta || o->chart_delta == k + 1) && w < deltas[k] - 0.5 &&
                        *n < CHART_MAX;
                 w += o->step) {
                gf_jenike_params p;
                gf_jenike_config c;
                gf_jenike j;
                gf_status st;
                chart_row *r = rows + *n;
                memset(&c, 0, sizeof c);
                c.tol = GF_R(1e-5);
                p.geometry = g ? GF_GEOMETRY_AXISYMMETRIC : GF_GEOMETRY_PLANE;
                p.phi = gf_rad((gf_real)deltas[k]);
                p.phi_w = gf_rad((gf_real)w);
                st = gf_jenike_limit(&p, &c, &j);
                if (st == GF_ENOSOLUTION) { /* no field even at theta_lo: the limit is 0 */
                    j.theta_max = 0;
                    j.bounded = 1;
                } else if (st != GF_OK) {
                    fprintf(stderr, "error: chart point delta %g phi_w %g: %s\n", deltas[k], w,
                            j.why);
                    return -1;
                }
                r->geometry = g;
                r->delta = deltas[k];
                r->phi_w = w;
                r->theta_max = (double)gf_deg(j.theta_max);
                r->bounded = j.bounded;
                r->theta_c = j.theta_c > 0 ? (double)gf_deg(j.theta_c) : 0;
                r->theta_p = (double)gf_deg(j.theta_plane);
                (*n)++;
                if (JENIKE_TTY()) fprintf(stderr, "\rchart %d points", *n);
            }
    if (JENIKE_TTY()) fputc('\n', stderr);
    return 0;
}

static int write_chart(const char *dir, const chart_row *rows, int n) {
    static const double deltas[4] = {30, 40, 50, 60};
    FILE *f = gfio_open(dir, "jenike_chart.csv");
    gfio_svg s;
    int i, k, g;
    double x[CHART_MAX], y[CHART_MAX];
    char lab[80];
    if (!f) return -1;
    fprintf(f, "geometry,delta_deg,phi_w_deg,theta_w_max_deg,bounded,theta_c_approx_deg,"
               "theta_plane_chart_deg\n");
    for (i = 0; i < n; i++) {
        fprintf(f, "%s", rows[i].geometry ? "axisymmetric" : "plane");
        gfio_csv_num(f, rows[i].delta);
        gfio_csv_num(f, rows[i].phi_w);
        gfio_csv_num(f, rows[i].theta_max);
        gfio_csv_int(f, (long)rows[i].bounded);
        gfio_csv_num(f, rows[i].theta_c);
        gfio_csv_num(f, rows[i].theta_p);
        fputc('\n', f);
    }
    if (gfio_close(f)) return -1;
    f = gfio_open(dir, "jenike_chart.svg");
    if (!f) return -1;
    gfio_svg_begin(&s, f, 760, 600, 0, 60, 0, 92, 0,
                   "cone: field (solid), formula (dotted); wedge: chart (thick dash); "
                   "plane field (thin dash)",
                   "wall friction angle phi_w (deg)", "largest hopper half-angle theta_w (deg)");
    for (k = 0; k < 4; k++)
        for (g = 3; g >= 0; g--) { /* 3 wedge chart, 2 cone formula, 1 cone field, 0 plane field */
            static const int style[4] = {1, 0, 2, 1};
            static const double width[4] = {1.0, 2.0, 1.2, 2.0};
            int m = 0;
            for (i = 0; i < n; i++)
                if (rows[i].delta == deltas[k] && rows[i].geometry == (g == 1 || g == 2) &&
                    (g != 2 || rows[i].theta_c > 0) && (g != 3 || rows[i].theta_p > 0)) {
                    x[m] = rows[i].phi_w;
                    y[m++] = g == 3   ? rows[i].theta_p
                             : g == 2 ? rows[i].theta_c
                                      : rows[i].theta_max;
                }
            if (m == 0) continue;
            gfio_svg_polyline(&s, m, x, y, gfio_color(k), width[g], style[g]);
            if (g == 1) {
                snprintf(lab, sizeof lab, "delta = %g deg", deltas[k]);
                gfio_svg_legend(&s, lab, gfio_color(k), 0);
            }
        }
    gfio_svg_close(&s);
    return gfio_close(f);
}

int main(int argc, char **argv) {
    options o;
    gf_jenike_params p;
    gf_jenike j;
    gf_status st;
    gf_real ff = 0, sw = 0, scrit = 0, B = 0, th, tm;
    chart_row rows[CHART_MAX];
    int pr, n = 0;
    char why[GF_WHY_SIZE];
    memset(&o, 0, sizeof o);
    o.phi = 30;
    o.phi_w = 11.5;
    o.geometry = 1;
    o.rho = 1500;
    o.g = 9.81;
    o.step = 10;
    pr = parse(argc, argv, &o);
    if (pr == 1) {
        usage(stdout);
        return 0;
    }
    if (pr < 0) return 2;
    p.geometry = o.geometry ? GF_GEOMETRY_AXISYMMETRIC : GF_GEOMETRY_PLANE;
    p.phi = gf_rad((gf_real)o.phi);
    p.phi_w = gf_rad((gf_real)o.phi_w);
    st = gf_jenike_limit(&p, NULL, &j);
    if (st != GF_OK) {
        fprintf(stderr, "error: mass-flow boundary: %s: %s\n", gf_status_string(st), j.why);
        return st == GF_EINVAL || st == GF_ENOSOLUTION ? 2 : 1;
    }
    /* the mass-flow boundary: a cone's is where its field ends, a wedge's is Jenike's chart */
    tm = p.geometry == GF_GEOMETRY_AXISYMMETRIC ? j.theta_max : j.theta_plane;
    if (!(o.theta_w > 0) && !(tm > gf_rad(GF_R(3.0)))) {
        fprintf(stderr, "error: no mass-flow boundary above 3 deg for a wedge at --phi %g "
                "--phi-w %g (Jenike's plane-flow charts cover delta 25-60 deg; phi_w above the "
                "boundary means funnel flow): give --theta-w\n", o.phi, o.phi_w);
        return 2;
    }
    th = o.theta_w > 0 ? gf_rad((gf_real)o.theta_w) : tm - gf_rad(GF_R(3.0));
    if (th > j.theta_max) {
        fprintf(stderr, "error: --theta-w %g is beyond theta_w_max = %.6g deg: no field there\n",
                o.theta_w, (double)gf_deg(j.theta_max));
        return 2;
    }
    st = gf_jenike_flow_factor(&p, th, NULL, &ff, &sw, why);
    if (st != GF_OK) {
        fprintf(stderr, "error: flow factor at %g deg: %s: %s\n", (double)gf_deg(th),
                gf_status_string(st), why);
        return 1;
    }
    if (o.have_a) {
        st = gf_jenike_outlet(p.geometry, th, ff, (gf_real)o.a, (gf_real)o.b,
                              (gf_real)(o.rho * o.g), &scrit, &B, why);
        if (st != GF_OK) {
            fprintf(stderr, "error: critical outlet: %s: %s\n", gf_status_string(st), why);
            return 2;
        }
    }
    if (o.out && (chart(&o, rows, &n) != 0 || write_chart(o.out, rows, n) != 0)) return 1;
    printf("phi_deg,phi_w_deg,geometry,theta_w_max_deg,bounded,theta_c_approx_deg,"
           "theta_plane_chart_deg,theta_mass_flow_deg,theta_w_ff_deg,ff,s_wall,H,"
           "sigma_c_crit_Pa,B_crit_m,solves\n");
    gfio_num(stdout, o.phi);
    gfio_csv_num(stdout, o.phi_w);
    gfio_csv_str(stdout, o.geometry ? "axisymmetric" : "plane");
    gfio_csv_num(stdout, (double)gf_deg(j.theta_max));
    gfio_csv_int(stdout, (long)j.bounded);
    gfio_csv_num(stdout, j.theta_c > 0 ? (double)gf_deg(j.theta_c) : 0.0);
    gfio_csv_num(stdout, (double)gf_deg(j.theta_plane));
    gfio_csv_num(stdout, (double)gf_deg(tm));
    gfio_csv_num(stdout, (double)gf_deg(th));
    gfio_csv_num(stdout, (double)ff);
    gfio_csv_num(stdout, (double)sw);
    gfio_csv_num(stdout, (double)gf_jenike_h(p.geometry, th));
    gfio_csv_num(stdout, (double)scrit);
    gfio_csv_num(stdout, (double)B);
    gfio_csv_int(stdout, (long)j.solves);
    fputc('\n', stdout);
    if (j.bounded) fprintf(stderr, "beyond theta_w_max: %s\n", j.reason);
    if (tm > 0 && th > tm)
        fprintf(stderr, "note: theta_w %g deg is beyond the mass-flow boundary %g deg\n",
                (double)gf_deg(th), (double)gf_deg(tm));
    if (o.out) fprintf(stderr, "wrote %s/jenike_chart.csv and %s/jenike_chart.svg\n", o.out, o.out);
    return 0;
}
