/* rsf - the radial stress field of a wedge hopper (thesis sec. 4.5.2) or of a conical hopper
   (Jenike's, --geometry axisymmetric; docs/conical.md), passive state.

   Solves the two-point problem (4.51)-(4.53) by shooting on gamma(0), then prints ONE CSV line
   (after its header) with the wall values: gamma(0), psi_bar_w (2.26), gamma(theta_w), the wall
   normal stress sigma_n/(rho g r) and the wall check tau/sigma_n (= tan phi_w).
   With --out DIR it also writes DIR/rsf.csv (psi_bar, gamma, the top beta-characteristic (4.55)
   and the radial velocity h (4.72) at n+1 angles) and DIR/rsf.svg.

     cc -O2 -I. examples/rsf.c -o build/rsf -lm
     build/rsf --theta-w 23 --phi-w 11.5 --phi 30 --out out/rsf
     build/rsf --geometry axisymmetric --theta-w 23 --phi-w 11.5 --phi 30

   Angles on the command line are in degrees; the CSV files use SI units and radians. */
#define GRANFLOW_IMPLEMENTATION
#include "granflow.h"
#include "gf_io.h"
#include <math.h>

static void usage(FILE *f) {
    fprintf(f,
            "usage: rsf [flags]\n"
            "The radial stress field of a wedge hopper (thesis sec. 4.5.2) or of a conical\n"
            "hopper (Jenike's; hoop stress = the major compressive principal stress), passive\n"
            "state. Prints a CSV header and one data line to stdout. Defaults: thesis case 1.\n"
            "  --geometry G    plane | axisymmetric (conical: the same) (default plane)\n"
            "  --theta-w DEG   hopper half-angle, 0 < DEG < 90 (default 23)\n"
            "  --phi-w DEG     wall friction angle, 0 <= DEG < phi (default 11.5)\n"
            "  --phi DEG       internal friction angle, 0 < DEG < 90 (default 30)\n"
            "  --method M      rk4 | dopri5 (default dopri5, adaptive Dormand-Prince 5(4))\n"
            "  --steps N       rk4: number of steps; dopri5: max accepted steps\n"
            "                  (1 <= N <= 10000000; default 256 for rk4, 4096 for dopri5)\n"
            "  --rtol X        dopri5 relative tolerance, 0 < X < 1 (default 1e-13)\n"
            "  --n N           angles of the output table / beta-line nodes - 1, 1 <= N <= 100000\n"
            "                  (default 64)\n"
            "  --r-top R       distance from the apex of the top beta-line's axis point, metres,\n"
            "                  R > 0 (default 1)\n"
            "  --out DIR       also write DIR/rsf.csv (theta_rad, psi_bar_rad, gamma, r_m, h,\n"
            "                  x_m, y_m, psi_rad, p_over_rho_g_m) and DIR/rsf.svg\n"
            "  --help          this text\n"
            "Columns of the data line: theta_w_deg, phi_w_deg, phi_deg, gamma0 (gamma(0), q =\n"
            "r rho g gamma), psi_bar_w_deg (2.26), gamma_w (gamma at the wall),\n"
            "wall_sigma_n_over_rho_g_r, wall_tau_over_sigma_n (= tan phi_w: the built-in check),\n"
            "tan_phi_w, residual_rad (psi_bar(theta_w) - psi_bar_w), method, steps, knots,\n"
            "shoot_iterations, integrations, seconds (processor time of the solve); the same\n"
            "columns for both geometries.\n"
            "In a cone v_r = h/r^2 (h(0) = -1) and the field exists only up to Jenike's mass-flow\n"
            "limit of theta_w: beyond it the message names it and there is no data line.\n"
            "Bad flags or parameters: message on stderr, exit status 2 (1 if the solve fails).\n");
}

typedef struct options {
    double theta_w, phi_w, phi, rtol, r_top;
    int method, steps, n, geometry;
    const char *out;
} options;

/* Returns 0 to run, 1 for --help, -1 on a bad command line. */
static int parse(int argc, char **argv, options *o) {
    static const char *const methods[] = {"dopri5", "rk4", NULL};
    int i;
    for (i = 1; i < argc; i++) {
        int r = 0;
        if (gfio_is(argv[i], "--help") || gfio_is(argv[i], "-h")) return 1;
        if (!r) r = gfio_arg_double(argc, argv, &i, "--theta-w", 0.0, 1, 90.0, 1, &o->theta_w);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--phi-w", 0.0, 0, 90.0, 1, &o->phi_w);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--phi", 0.0, 1, 90.0, 1, &o->phi);
        if (!r) r = gfio_arg_choice(argc, argv, &i, "--method", methods, &o->method);
        if (!r) r = gfio_arg_geometry(argc, argv, &i, &o->geometry);
        if (!r) r = gfio_arg_int(argc, argv, &i, "--steps", 1, 10000000, &o->steps);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--rtol", 0.0, 1, 1.0, 1, &o->rtol);
        if (!r) r = gfio_arg_int(argc, argv, &i, "--n", 1, 100000, &o->n);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--r-top", 0.0, 1, 1e300, 0, &o->r_top);
        if (!r) r = gfio_arg_string(argc, argv, &i, "--out", &o->out);
        if (r < 0) return -1;
        if (r == 0) {
            fprintf(stderr, "error: unknown flag '%s' (see --help)\n", argv[i]);
            return -1;
        }
    }
    if (!(o->phi_w < o->phi)) {
        fprintf(stderr, "error: --phi-w %g must be below --phi %g (no radial field otherwise)\n",
                o->phi_w, o->phi);
        return -1;
    }
    if (o->method == 1) {
        static const char *const dopri5_only[] = {"--rtol", NULL};
        return gfio_refuse_flags(argc, argv, dopri5_only, "is the dopri5 method's tolerance (no effect with --method rk4)");
    }
    return 0;
}

/* DIR/rsf.csv: the field at n+1 angles, the top beta-line from (r_top, 0) and h. */
static int write_table(const options *o, const gf_rsf *rsf, const gf_real *th, const gf_real *r,
                       const gf_real *h) {
    FILE *f = gfio_open(o->out, "rsf.csv");
    int i;
    if (!f) return -1;
    fprintf(f, "theta_rad,psi_bar_rad,gamma,r_m,h,x_m,y_m,psi_rad,p_over_rho_g_m\n");
    for (i = 0; i <= o->n; i++) {
        gf_real pb = 0, g = 0, x = 0, y = 0, p = 0, psi = 0;
        double v[9];
        if (gf_rsf_eval(rsf, th[i], &pb, &g) != GF_OK ||
            gf_rsf_point(rsf, r[i], th[i], GF_R(1.0), &x, &y, &p, &psi) != GF_OK) {
            fprintf(stderr, "error: evaluating the field at theta = %g failed\n", (double)th[i]);
            fclose(f);
            return -1;
        }
        v[0] = (double)th[i];
        v[1] = (double)pb;
        v[2] = (double)g;
        v[3] = (double)r[i];
        v[4] = (double)h[i];
        v[5] = (double)x;
        v[6] = (double)y;
        v[7] = (double)psi;
        v[8] = (double)p; /* p/(rho g) in metres: rho_g = 1 */
        gfio_csv_row(f, 9, v);
    }
    return gfio_close(f);
}

/* One panel of a quantity against theta (degrees). */
static void plot_vs_theta(gfio_svg *s, double left, double top, int m, const double *td,
                          const double *v, double theta_w_deg, const char *title,
                          const char *ylabel, const char *color) {
    double lo, hi;
    gfio_range(m, v, 0.05, &lo, &hi);
    gfio_svg_axes(s, left, top, 550.0, 360.0, 0.0, theta_w_deg, lo, hi, 0, title,
                  "theta (deg, from the axis)", ylabel);
    gfio_svg_polyline(s, m, td, v, color, 2.0, 0);
}

/* DIR/rsf.svg: psi_bar, gamma and h against theta; the beta-line in the hopper. */
static int write_plot(const options *o, const gf_rsf *rsf, const gf_real *th, const gf_real *r,
                      const gf_real *h) {
    const double deg = 180.0 / 3.14159265358979323846;
    FILE *f = gfio_open(o->out, "rsf.svg");
    gfio_svg s;
    int i, m = o->n + 1;
    double *td, *pd, *gd, *hd, *xd, *yd, wall_x[2], wall_y[2], rmax = 0.0;
    char title[160];
    if (!f) return -1;
    td = (double *)malloc(6 * (size_t)m * sizeof(double));
    if (!td) {
        fclose(f);
        fprintf(stderr, "error: out of memory\n");
        return -1;
    }
    pd = td + m;
    gd = pd + m;
    hd = gd + m;
    xd = hd + m;
    yd = xd + m;
    for (i = 0; i < m; i++) {
        gf_real pb = 0, g = 0;
        gf_rsf_eval(rsf, th[i], &pb, &g);
        td[i] = (double)th[i] * deg;
        pd[i] = (double)pb * deg;
        gd[i] = (double)g;
        hd[i] = (double)h[i];
        xd[i] = (double)r[i] * cos((double)th[i]);
        yd[i] = (double)r[i] * sin((double)th[i]);
        if ((double)r[i] > rmax) rmax = (double)r[i];
    }
    gfio_svg_open(&s, f, 1100.0, 720.0);
    snprintf(title, sizeof title, "psi_bar (%s, theta_w %g, phi_w %g, phi %g deg)",
             o->geometry ? "cone" : "wedge", o->theta_w, o->phi_w, o->phi);
    plot_vs_theta(&s, 0.0, 0.0, m, td, pd, o->theta_w, title, "psi_bar (deg)", gfio_color(0));
    plot_vs_theta(&s, 550.0, 0.0, m, td, gd, o->theta_w, "gamma = q / (rho g r)", "gamma",
                  gfio_color(1));
    plot_vs_theta(&s, 0.0, 360.0, m, td, hd, o->theta_w,
                  o->geometry ? "radial velocity v_r = h/r^2 (cone), h(0) = -1"
                              : "radial velocity (4.72), h(0) = -1",
                  o->geometry ? "h = r^2 v_r" : "h = r v_r", gfio_color(3));
    wall_x[0] = 0.0;
    wall_y[0] = 0.0;
    wall_x[1] = 1.05 * rmax * cos(o->theta_w / deg);
    wall_y[1] = 1.05 * rmax * sin(o->theta_w / deg);
    gfio_svg_axes(&s, 550.0, 360.0, 550.0, 360.0, 0.0, 1.05 * rmax, 0.0,
                  wall_y[1] > 0.0 ? 1.05 * wall_y[1] : 1.0, 1, "top beta-characteristic (4.55)",
                  "x (m, up the axis)", "y (m)");
    gfio_svg_polyline(&s, 2, wall_x, wall_y, "black", 2.0, 0);
    gfio_svg_polyline(&s, m, xd, yd, gfio_color(2), 2.0, 0);
    gfio_svg_legend(&s, "wall", "black", 0);
    gfio_svg_legend(&s, "beta-line", gfio_color(2), 0);
    gfio_svg_close(&s);
    free(td);
    return gfio_close(f);
}

int main(int argc, char **argv) {
    options o;
    gf_rsf_params par = gf_rsf_params_defaults();
    gf_rsf_config cfg;
    gf_rsf rsf;
    gf_status st;
    gf_real tau = 0, sn = 0, *th = NULL, *r = NULL, *h = NULL;
    double t0, secs;
    int rc = 0, pr;
    o.theta_w = 23.0;
    o.phi_w = 11.5;
    o.phi = 30.0;
    o.rtol = 0.0;
    o.r_top = 1.0;
    o.method = 0;
    o.steps = 0;
    o.n = 64;
    o.geometry = 0;
    o.out = NULL;
    pr = parse(argc, argv, &o);
    if (pr == 1) {
        usage(stdout);
        return 0;
    }
    if (pr < 0) return 2;

    par.theta_w = gf_rad((gf_real)o.theta_w);
    par.phi_w = gf_rad((gf_real)o.phi_w);
    par.phi = gf_rad((gf_real)o.phi);
    par.geometry = o.geometry ? GF_GEOMETRY_AXISYMMETRIC : GF_GEOMETRY_PLANE;
    memset(&cfg, 0, sizeof cfg);
    cfg.method = o.method == 1 ? GF_RSF_RK4 : GF_RSF_DOPRI5;
    cfg.steps = o.steps;
    cfg.rtol = (gf_real)o.rtol;
    t0 = gfio_seconds();
    st = gf_rsf_create(&par, &cfg, NULL, &rsf);
    secs = gfio_seconds() - t0;
    if (st != GF_OK) {
        fprintf(stderr, "error: radial stress field: %s: %s\n", gf_status_string(st), rsf.why);
        return st == GF_EINVAL || st == GF_ENOSOLUTION ? 2 : 1;
    }
    if (gf_rsf_wall_ratios(&rsf, &tau, &sn) != GF_OK) {
        fprintf(stderr, "error: wall ratios failed\n");
        gf_rsf_destroy(&rsf);
        return 1;
    }
    if (o.out) { /* the table first, so a failure prints no data line */
        size_t m = (size_t)o.n + 1;
        th = (gf_real *)malloc(3 * m * sizeof(gf_real));
        if (!th) {
            fprintf(stderr, "error: out of memory\n");
            gf_rsf_destroy(&rsf);
            return 1;
        }
        r = th + m;
        h = r + m;
        if (gf_rsf_beta_line(&rsf, (gf_real)o.r_top, o.n, 0, th, r) != GF_OK ||
            gf_rsf_velocity_h(&rsf, o.n + 1, th, 0, h) != GF_OK) {
            fprintf(stderr, "error: beta line or velocity failed\n");
            rc = 1;
        } else if (write_table(&o, &rsf, th, r, h) != 0 || write_plot(&o, &rsf, th, r, h) != 0) {
            rc = 1;
        }
    }
    if (rc == 0) {
        printf("theta_w_deg,phi_w_deg,phi_deg,gamma0,psi_bar_w_deg,gamma_w,"
               "wall_sigma_n_over_rho_g_r,wall_tau_over_sigma_n,tan_phi_w,residual_rad,method,"
               "steps,knots,shoot_iterations,integrations,seconds\n");
        gfio_num(stdout, o.theta_w);
        gfio_csv_num(stdout, o.phi_w);
        gfio_csv_num(stdout, o.phi);
        gfio_csv_num(stdout, (double)rsf.gamma0);
        gfio_csv_num(stdout, (double)gf_deg(rsf.psi_bar_w));
        gfio_csv_num(stdout, (double)rsf.gamma_w);
        gfio_csv_num(stdout, (double)sn);
        gfio_csv_num(stdout, (double)tau);
        gfio_csv_num(stdout, tan((double)par.phi_w));
        gfio_csv_num(stdout, (double)rsf.residual);
        gfio_csv_str(stdout, cfg.method == GF_RSF_RK4 ? "rk4" : "dopri5");
        gfio_csv_int(stdout, (long)(rsf.nknots - 1));
        gfio_csv_int(stdout, (long)rsf.nknots);
        gfio_csv_int(stdout, (long)rsf.shoot_iterations);
        gfio_csv_int(stdout, (long)rsf.integrations);
        gfio_csv_num(stdout, secs);
        fputc('\n', stdout);
        if (o.out) fprintf(stderr, "wrote %s/rsf.csv and %s/rsf.svg\n", o.out, o.out);
    }
    free(th);
    gf_rsf_destroy(&rsf);
    return rc;
}
