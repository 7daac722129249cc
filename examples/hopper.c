/* hopper - stress and velocity fields in a wedge hopper by the method of characteristics
   (thesis ch. 4, sec. 4.6-4.7, 4.9.1), compared with the exact radial stress field.

   Prints ONE CSV line (after its header): n, nodes, regions, the maximum errors against the
   radial stress field and radial velocity over all nodes, and the processor time of the march.
   With --out DIR it writes nodes.csv, wall.csv, axis.csv, mesh.vtk (ParaView) and the SVGs of
   the characteristic mesh, the principal stress field and the velocity field (thesis Figs
   4.17-4.20), plus the wall and axis pressures against the radial field.

     cc -O2 -I. examples/hopper.c -o build/hopper -lm
     build/hopper --theta-w 23 --phi-w 11.5 --phi 30 --n 80 --velocity --out out/hopper

   Angles on the command line are in degrees; the files use SI units and radians. */
#define GRANFLOW_IMPLEMENTATION
#include "granflow_moc.h"
#include "gf_io.h"
#include <math.h>

#define HOPPER_PI 3.14159265358979323846

static void usage(FILE *f) {
    fprintf(f,
            "usage: hopper [flags]\n"
            "Stress (and velocity) field of a wedge hopper (or a conical one) by the method of\n"
            "characteristics, started from the beta-characteristic of the radial stress field\n"
            "(thesis ch. 4).\n"
            "Prints a CSV header and one data line to stdout. No flags = thesis case 1.\n"
            "  --geometry G         plane | axisymmetric (conical: the same): a wedge or a conical\n"
            "                       hopper, x up the axis, y the distance from it (default plane);\n"
            "                       the cone needs theta-w below Jenike's mass-flow limit\n");
    fprintf(f,
            "  --theta-w DEG        hopper half-angle, 0 < DEG < 90 (default 23)\n"
            "  --phi-w DEG          wall friction angle, 0 <= DEG <= phi (default 11.5)\n"
            "  --phi DEG            internal friction angle, 0 < DEG < 90 (default 30)\n"
            "  --n N                intervals on the initial curve, 1 <= N <= 100000 (default 80)\n"
            "  --start top|outlet   march down from the top beta-line (default) or up from the\n"
            "                       bottom one (thesis sec. 4.9.1)\n"
            "  --solver newton|fixed-point  node solver (default newton; fixed-point = thesis\n"
            "                       (4.26)-(4.33) with (4.32) corrected)\n"
            "  --velocity           also compute the velocity field (sec. 4.7)\n"
            "  --velocity-scheme second|thesis  second-order trapezoidal (default) or the thesis's\n"
            "                       first-order (4.59)-(4.65); implies --velocity\n"
            "  --richardson         also run 2N and extrapolate the wall and axis pressures\n"
            "  --no-exact           skip the comparison with the radial field (error columns empty)\n"
            "  --r-top R            axis point of the top beta-line, metres, R > 0 (default 7)\n"
            "  --r-out R            outlet radius, metres, 0 < R < r-top (default 1): the march\n"
            "                       covers M region pairs, M the least with r_top lambda^M <= R\n"
            "  --out DIR            write nodes.csv, wall.csv, axis.csv, mesh.vtk, mesh.svg,\n"
            "                       stress.svg, velocity.svg, pressure.svg (implies --velocity)\n"
            "  --switch DEG         stress discontinuity scene (thesis sec. 4.8): the top\n"
            "                       beta-line carries psi_bar_RSF + DEG (1 - theta/theta_w), psi = DEG\n"
            "                       at the axis; -45 < DEG < 45; DEG < 0 is a fan (refused, exit 2);\n"
            "                       prints its own header and data line (n, switch_deg,\n"
            "                       discontinuity_nodes, corners, strips, plain_nodes, x_D_m, y_D_m,\n"
            "                       p_ratio_D, max_rel_traction, disc_iterations_per_node, seconds);\n"
            "                       with --out: discontinuity.csv (x_m,y_m,eta_rad,p_plus_Pa,\n"
            "                       psi_plus_rad,p_minus_Pa,psi_minus_rad), wall.csv, axis.csv,\n"
            "                       mesh.svg, stress.svg, velocity.svg (Figs 4.25-4.27)\n"
            "  --step-ratio R       step along a tracked discontinuity (--switch, transition),\n"
            "                       R times the mean node spacing, 0 < R <= 100; 0 = default: 1,\n"
            "                       and a run that stops is run again at 0.5, 2, 0.25 (an explicit\n"
            "                       R is not)\n"
            "  --scene radial|transition  transition = the bin-hopper transition plane x = r-top:\n"
            "                       Janssen active state above (bin half-width r-top tan theta_w,\n"
            "                       fill --h-bin M above the plane, default 10, K = (1-sin phi)/\n"
            "                       (1+sin phi), bin wall friction = phi-w), the jump to the passive\n"
            "                       state below, Cauchy march; the beta-type discontinuity leaving\n"
            "                       the wall corner is tracked with its reflections down to --r-out\n"
            "                       (the thesis cases); --shear janssen|compatible (wall shear of\n"
            "                       the plane: Janssen's, or the one the hopper wall state needs:\n"
            "                       then no corner discontinuity, plain march of --regions K,\n"
            "                       default 2). Data line: n, x_t_m, b_m, sigma_v_Pa, tau_w_Pa,\n"
            "                       p_ratio_axis, corner_psi_minus_deg, psi_w_deg, corner_eta_deg,\n"
            "                       cauchy_nodes, wall_nodes, axis_nodes, max_rel_traction, status,\n"
            "                       seconds, discontinuity_nodes, corners, x_E_m (where the corner\n"
            "                       discontinuity meets the axis); --out (adds the velocity):\n"
            "                       discontinuity.csv (x_m,y_m,eta_rad,p_plus_Pa,psi_plus_rad,\n"
            "                       p_minus_Pa,psi_minus_rad, then line: 0 = the plane, 1 = the corner\n"
            "                       discontinuity, 2 = its reflection at the axis, ...; type: plane,\n"
            "                       alpha or beta), wall.csv, axis.csv, mesh.svg, stress.svg,\n"
            "                       velocity.svg (Figs 4.25-4.27)\n");
    fprintf(f,
            "  --help               this text\n"
            "Columns of the data line: n, nodes, regions, max_rel_err_p, max_abs_err_psi (rad),\n"
            "max_rel_err_v (empty without --velocity), seconds (processor time of the march),\n"
            "start, solver, iterations_per_node (interior nodes), max_rel_err_p_wall,\n"
            "max_rel_err_p_axis, max_rel_err_p_wall_richardson, max_rel_err_p_axis_richardson\n"
            "(empty without --richardson), max_normal_velocity (relative; empty without\n"
            "--velocity), r_bottom_m (axis point of the bottom beta-line), lambda (region-pair\n"
            "scale). Error columns are empty with --no-exact.\n"
            "Bad flags or parameters, or a scene refused (a structure not represented, a fan): message\n"
            "on stderr, exit status 2; a march that fails: exit 1. No data line and no files then.\n"
            "A flag of another scene is refused too (exit 2): --start, --richardson, --no-exact,\n"
            "--velocity, --velocity-scheme are the radial scene's; --shear, --h-bin the transition\n"
            "scene's, --regions its compatible shear's; --step-ratio the tracked scenes'.\n");
}

typedef struct options {
    double theta_w, phi_w, phi, r_top, r_out;
    int n, start, solver, velocity, scheme, richardson, exact;
    const char *out;
    double switch_deg;         /* --switch DEG */
    int have_switch, transition;
    int shear, trans_regions; /* --shear, --regions (transition scene) */
    int geometry;             /* --geometry: 0 plane, 1 axisymmetric */
    double h_bin;             /* --h-bin */
    double step_ratio;        /* --step-ratio (0: the tracker's default, with its reruns) */
} options;

/* Scene-specific flags: each scene refuses the ones it does not read (not silently ignored). */
static int scene_reads(int argc, char **argv, const options *o) {
    static const char *const radial[] = {"--start", "--richardson", "--no-exact", "--velocity",
                                         "--velocity-scheme", NULL};
    static const char *const trans[] = {"--shear", "--h-bin", "--regions", NULL};
    static const char *const regions[] = {"--regions", NULL};
    static const char *const step[] = {"--step-ratio", NULL};
    const char *why = o->transition ? "has no effect in the transition scene (see --help)"
                      : o->have_switch ? "has no effect in the switch scene (--switch) (see --help)"
                                       : "has no effect in the radial scene (no --switch, --scene radial) (see --help)";
    if (o->transition) /* --regions: the plain march below a compatible corner */
        return gfio_refuse_flags(argc, argv, radial, why) ||
                       (!o->shear && gfio_refuse_flags(argc, argv, regions,
                                                       "has no effect with --shear janssen (see --help)"))
                   ? -1 : 0;
    if (o->have_switch)
        return gfio_refuse_flags(argc, argv, radial, why) || gfio_refuse_flags(argc, argv, trans, why) ? -1 : 0;
    return gfio_refuse_flags(argc, argv, trans, why) || gfio_refuse_flags(argc, argv, step, why) ? -1 : 0;
}

static int parse(int argc, char **argv, options *o) {
    static const char *const starts[] = {"top", "outlet", NULL};
    static const char *const solvers[] = {"newton", "fixed-point", NULL};
    static const char *const schemes[] = {"second", "thesis", NULL};
    static const char *const scenes[] = {"radial", "transition", NULL};
    static const char *const shears[] = {"janssen", "compatible", NULL};
    int i;
    for (i = 1; i < argc; i++) {
        int r = 0;
        if (gfio_is(argv[i], "--help") || gfio_is(argv[i], "-h")) return 1;
        if (gfio_is(argv[i], "--velocity")) { o->velocity = 1; continue; }
        if (gfio_is(argv[i], "--richardson")) { o->richardson = 1; continue; }
        if (gfio_is(argv[i], "--no-exact")) { o->exact = 0; continue; }
        if (!r) r = gfio_arg_geometry(argc, argv, &i, &o->geometry);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--theta-w", 0.0, 1, 90.0, 1, &o->theta_w);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--phi-w", 0.0, 0, 90.0, 1, &o->phi_w);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--phi", 0.0, 1, 90.0, 1, &o->phi);
        if (!r) r = gfio_arg_int(argc, argv, &i, "--n", 1, 100000, &o->n);
        if (!r) r = gfio_arg_choice(argc, argv, &i, "--start", starts, &o->start);
        if (!r) r = gfio_arg_choice(argc, argv, &i, "--solver", solvers, &o->solver);
        if (!r && (r = gfio_arg_choice(argc, argv, &i, "--velocity-scheme", schemes, &o->scheme)) == 1) o->velocity = 1;
        if (!r) r = gfio_arg_double(argc, argv, &i, "--r-top", 0.0, 1, 1e6, 0, &o->r_top);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--r-out", 0.0, 1, 1e6, 0, &o->r_out);
        if (!r) r = gfio_arg_string(argc, argv, &i, "--out", &o->out);
        if (!r && (r = gfio_arg_double(argc, argv, &i, "--switch", -45.0, 1, 45.0, 1, &o->switch_deg)) == 1) o->have_switch = 1;
        if (!r) r = gfio_arg_choice(argc, argv, &i, "--scene", scenes, &o->transition);
        if (!r) r = gfio_arg_choice(argc, argv, &i, "--shear", shears, &o->shear);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--h-bin", 0.0, 1, 1e6, 0, &o->h_bin);
        if (!r) r = gfio_arg_int(argc, argv, &i, "--regions", 1, 10000, &o->trans_regions);
        if (!r) r = gfio_arg_double(argc, argv, &i, "--step-ratio", 0.0, 0, 100.0, 0, &o->step_ratio);
        if (r < 0) return -1;
        if (r == 0) {
            fprintf(stderr, "error: unknown flag '%s' (see --help)\n", argv[i]);
            return -1;
        }
    }
    if (o->phi_w > o->phi) {
        fprintf(stderr, "error: --phi-w %g exceeds --phi %g: the wall condition (2.25) has no solution\n",
                o->phi_w, o->phi);
        return -1;
    }
    if (!(o->r_out < o->r_top)) {
        fprintf(stderr, "error: --r-out %g must be below --r-top %g\n", o->r_out, o->r_top);
        return -1;
    }
    if (o->have_switch && o->transition) {
        fprintf(stderr, "error: --switch and --scene transition are two scenes: give one\n");
        return -1;
    }
    return scene_reads(argc, argv, o);
}

static double rad(double d) { return d * HOPPER_PI / 180.0; }

/* exact radial field at (x, y) (4.56) */
static void exact_at(const gf_rsf *rsf, double rho_g, double x, double y, double *p, double *psi) {
    double r = sqrt(x * x + y * y), th = atan2(y, x);
    gf_real pb = 0, g = 0;
    if (th < 0) th = 0;
    if (th > (double)rsf->par.theta_w) th = (double)rsf->par.theta_w;
    gf_rsf_eval(rsf, (gf_real)th, &pb, &g);
    *p = r * rho_g * (double)g / sin((double)rsf->par.phi);
    *psi = (double)pb + th;
}

/* principal stresses (tension positive): s1 = -p + q at psi, s2 = -p - q at psi + 90 deg */
static void wall_tractions(double p, double psi, double phi, double theta_w, double *sn, double *st) {
    gf_real s[3], a = 0, b = 0;
    gf_stress_from_pqpsi((gf_real)p, (gf_real)(p * sin(phi)), (gf_real)psi, s);
    gf_wall_traction(s, (gf_real)theta_w, &a, &b);
    *sn = (double)a;
    *st = (double)b;
}

static int write_profiles(const options *o, const gf_moc *m, const gf_rsf *rsf) {
    int pass;
    double rho_g = (double)m->par.rho * (double)m->par.g;
    for (pass = 0; pass < 2; pass++) {
        const gf_moc_node *v = pass ? m->axis : m->wall, *rv = pass ? m->axis_richardson : m->wall_richardson;
        int i, nv = pass ? m->n_axis : m->n_wall;
        FILE *f = gfio_open(o->out, pass ? "axis.csv" : "wall.csv");
        if (!f) return -1;
        fprintf(f, "x_m,y_m,r_m,p_Pa,psi_rad,%s", pass ? "sigma_xx_Pa,sigma_yy_Pa" : "sigma_n_Pa,sigma_t_Pa");
        if (o->velocity) fprintf(f, ",v_alpha_m_s,v_beta_m_s,vx_m_s,vy_m_s");
        if (rsf) fprintf(f, ",p_exact_Pa,rel_err_p");
        if (rv) fprintf(f, ",x_richardson_m,y_richardson_m,p_richardson_Pa");
        fprintf(f, "\n");
        for (i = 0; i < nv; i++) {
            double x = (double)v[i].x, y = (double)v[i].y, p = (double)v[i].p, psi = (double)v[i].psi;
            double a, b;
            if (pass) {
                gf_real s[3];
                gf_stress_from_pqpsi(v[i].p, v[i].p * GF_SIN(m->par.phi), v[i].psi, s);
                a = (double)s[0];
                b = (double)s[1];
            } else
                wall_tractions(p, psi, (double)m->par.phi, (double)m->par.theta_w, &a, &b);
            gfio_num(f, x);
            gfio_csv_num(f, y);
            gfio_csv_num(f, sqrt(x * x + y * y));
            gfio_csv_num(f, p);
            gfio_csv_num(f, psi);
            gfio_csv_num(f, a);
            gfio_csv_num(f, b);
            if (o->velocity) {
                gf_real vx, vy;
                gf_moc_velocity_xy(m, &v[i], &vx, &vy);
                gfio_csv_num(f, (double)v[i].v_alpha);
                gfio_csv_num(f, (double)v[i].v_beta);
                gfio_csv_num(f, (double)vx);
                gfio_csv_num(f, (double)vy);
            }
            if (rsf) {
                double pe, pse;
                exact_at(rsf, rho_g, x, y, &pe, &pse);
                gfio_csv_num(f, pe);
                gfio_csv_num(f, (p - pe) / pe);
            }
            if (rv) {
                gfio_csv_num(f, (double)rv[i].x);
                gfio_csv_num(f, (double)rv[i].y);
                gfio_csv_num(f, (double)rv[i].p);
            }
            fputc('\n', f);
        }
        if (gfio_close(f)) return -1;
    }
    return 0;
}

static int write_nodes(const options *o, const gf_moc *m, const gf_rsf *rsf) {
    FILE *f = gfio_open(o->out, "nodes.csv");
    double rho_g = (double)m->par.rho * (double)m->par.g;
    int r, j, k, n = m->n;
    if (!f) return -1;
    fprintf(f, "region,row,node,x_m,y_m,r_m,p_Pa,psi_rad");
    if (o->velocity) fprintf(f, ",v_alpha_m_s,v_beta_m_s,vx_m_s,vy_m_s");
    if (rsf) fprintf(f, ",p_exact_Pa,psi_exact_rad");
    fprintf(f, "\n");
    for (r = 0; r < m->regions; r++)
        for (j = (r ? 1 : 0); j <= n; j++)
            for (k = 0; k <= n - j; k++) {
                size_t id = 0;
                const gf_moc_node *v;
                double x, y;
                gf_moc_node_index(m, r, j, k, &id);
                v = &m->mesh[id];
                x = (double)v->x;
                y = (double)v->y;
                fprintf(f, "%d,%d,%d", r, j, k);
                gfio_csv_num(f, x);
                gfio_csv_num(f, y);
                gfio_csv_num(f, sqrt(x * x + y * y));
                gfio_csv_num(f, (double)v->p);
                gfio_csv_num(f, (double)v->psi);
                if (o->velocity) {
                    gf_real vx, vy;
                    gf_moc_velocity_xy(m, v, &vx, &vy);
                    gfio_csv_num(f, (double)v->v_alpha);
                    gfio_csv_num(f, (double)v->v_beta);
                    gfio_csv_num(f, (double)vx);
                    gfio_csv_num(f, (double)vy);
                }
                if (rsf) {
                    double pe, pse;
                    exact_at(rsf, rho_g, x, y, &pe, &pse);
                    gfio_csv_num(f, pe);
                    gfio_csv_num(f, pse);
                }
                fputc('\n', f);
            }
    return gfio_close(f);
}

/* legacy VTK: every node, triangles (two per characteristic quadrilateral, one at a boundary) */
static int write_vtk(const options *o, const gf_moc *m) {
    FILE *f = gfio_open(o->out, "mesh.vtk");
    size_t i, nn = m->n_mesh, nt = (size_t)m->regions * (size_t)m->n * (size_t)m->n;
    double *x = (double *)malloc(7 * nn * sizeof(double));
    int *conn = (int *)malloc(3 * nt * sizeof(int));
    int r, j, k, n = m->n, c = 0;
    gfio_vtk v;
    if (!f || !x || !conn) {
        free(x);
        free(conn);
        if (f) fclose(f);
        if (f) fprintf(stderr, "error: out of memory for the VTK file\n");
        return -1;
    }
    for (i = 0; i < nn; i++) {
        gf_real vx = 0, vy = 0;
        x[i] = (double)m->mesh[i].x;
        x[nn + i] = (double)m->mesh[i].y;
        x[2 * nn + i] = (double)m->mesh[i].p;
        x[3 * nn + i] = (double)m->mesh[i].psi;
        if (o->velocity) gf_moc_velocity_xy(m, &m->mesh[i], &vx, &vy);
        x[4 * nn + i] = (double)vx;
        x[5 * nn + i] = (double)vy;
    }
    for (r = 0; r < m->regions; r++)
        for (j = 1; j <= n; j++)
            for (k = 0; k <= n - j; k++) {
                size_t a, b, cc, d;
                /* (j-1,k), (j-1,k+1), (j,k) and, for k >= 1, (j,k-1) */
                gf_moc_node_index(m, r, j - 1, k, &a);
                gf_moc_node_index(m, r, j - 1, k + 1, &b);
                gf_moc_node_index(m, r, j, k, &cc);
                conn[c++] = (int)a;
                conn[c++] = (int)b;
                conn[c++] = (int)cc;
                if (k >= 1) {
                    gf_moc_node_index(m, r, j, k - 1, &d);
                    conn[c++] = (int)a;
                    conn[c++] = (int)cc;
                    conn[c++] = (int)d;
                }
            }
    gfio_vtk_begin(&v, f, "granflow hopper MOC mesh", (int)nn, x, x + nn);
    gfio_vtk_cells(&v, c / 3, 3, conn, 5 /* VTK_TRIANGLE */);
    gfio_vtk_point_scalars(&v, "p_Pa", x + 2 * nn);
    gfio_vtk_point_scalars(&v, "psi_rad", x + 3 * nn);
    if (o->velocity) gfio_vtk_point_vectors(&v, "v_m_s", x + 4 * nn, x + 5 * nn);
    free(x);
    free(conn);
    return gfio_close(f);
}

/* the hopper outline and the bounding box of the mesh */
static void bbox(const gf_moc *m, double *x0, double *x1, double *y0, double *y1) {
    size_t i;
    *x0 = *y0 = 1e300;
    *x1 = *y1 = -1e300;
    for (i = 0; i < m->n_mesh; i++) {
        double x = (double)m->mesh[i].x, y = (double)m->mesh[i].y;
        if (x < *x0) *x0 = x;
        if (x > *x1) *x1 = x;
        if (y < *y0) *y0 = y;
        if (y > *y1) *y1 = y;
    }
}

/* plot in the thesis's orientation: horizontal y, vertical x (up the axis) */
static void open_field(gfio_svg *s, FILE *f, const gf_moc *m, const char *title) {
    double x0, x1, y0, y1, wx[3], wy[3];
    bbox(m, &x0, &x1, &y0, &y1);
    gfio_svg_begin(s, f, 700.0, 800.0, 0.0, y1 * 1.08, 0.0, x1 * 1.04, 1, title, "y (m)", "x (m), up the axis");
    wx[0] = x1 * 1.04;
    wy[0] = wx[0] * tan((double)m->par.theta_w);
    wx[1] = 0.0;
    wy[1] = 0.0;
    gfio_svg_polyline(s, 2, wy, wx, "#000000", 1.5, 0);
    (void)wx[2];
    (void)wy[2];
}

static int write_svgs(const options *o, const gf_moc *m, const gf_rsf *rsf) {
    int n = m->n, r, j, k, step = n / 40 > 1 ? n / 40 : 1;
    double *px = (double *)malloc(4 * (size_t)(n + 1) * sizeof(double)), *py = px ? px + (n + 1) : NULL;
    double x0, x1, y0, y1;
    char title[200];
    gfio_svg s;
    FILE *f;
    if (!px) {
        fprintf(stderr, "error: out of memory\n");
        return -1;
    }
    bbox(m, &x0, &x1, &y0, &y1);
    /* characteristic mesh (Fig. 4.18): rows and f-lines of every region */
    if (!(f = gfio_open(o->out, "mesh.svg"))) goto fail;
    snprintf(title, sizeof title, "mesh (Fig. 4.18): %g/%g/%g deg, N %d, %d regions%s",
             o->theta_w, o->phi, o->phi_w, n, m->regions, step > 1 ? " (every few lines)" : "");
    open_field(&s, f, m, title);
    for (r = 0; r < m->regions; r++) {
        int wall_region = (r % 2 == 0) == (o->start == 0);
        for (j = 0; j <= n; j += step) { /* rows: the family of the initial curve */
            int c = 0;
            for (k = 0; k <= n - j; k++) {
                size_t id = 0;
                gf_moc_node_index(m, r, j, k, &id);
                px[c] = (double)m->mesh[id].y;
                py[c++] = (double)m->mesh[id].x;
            }
            gfio_svg_polyline(&s, c, px, py, (r % 2 == 0) ? gfio_color(0) : gfio_color(1), 0.7, 0);
        }
        for (k = 0; k <= n; k += step) { /* f-lines j + node = k */
            int c = 0;
            for (j = 0; j <= k; j++) {
                size_t id = 0;
                gf_moc_node_index(m, r, j, k - j, &id);
                px[c] = (double)m->mesh[id].y;
                py[c++] = (double)m->mesh[id].x;
            }
            gfio_svg_polyline(&s, c, px, py, (r % 2 == 0) ? gfio_color(1) : gfio_color(0), 0.7, 0);
        }
        (void)wall_region;
    }
    gfio_svg_legend(&s, "beta-lines", gfio_color(0), 0);
    gfio_svg_legend(&s, "alpha-lines", gfio_color(1), 0);
    gfio_svg_close(&s);
    if (gfio_close(f)) goto fail;

    /* principal stress field (Fig. 4.19): crosses along s1 and s2, length ~ magnitude */
    if (!(f = gfio_open(o->out, "stress.svg"))) goto fail;
    snprintf(title, sizeof title, "principal stresses (Fig. 4.19): %g/%g/%g deg",
             o->theta_w, o->phi, o->phi_w);
    open_field(&s, f, m, title);
    {
        int sub = n / 8 > 1 ? n / 8 : 1;
        double pmax = 0.0, L = 0.35 * x1 / (double)(n / sub + 1) / (double)(m->regions > 4 ? 2 : 1);
        size_t i;
        for (i = 0; i < m->n_mesh; i++)
            if ((double)m->mesh[i].p > pmax) pmax = (double)m->mesh[i].p;
        for (r = 0; r < m->regions; r++)
            for (j = 0; j <= n; j += sub)
                for (k = 0; k <= n - j; k += sub) {
                    size_t id = 0;
                    const gf_moc_node *v;
                    double c1, s1, a1, a2, X, Y, sph = sin((double)m->par.phi);
                    if (r && j == 0) continue;
                    gf_moc_node_index(m, r, j, k, &id);
                    v = &m->mesh[id];
                    X = (double)v->y;
                    Y = (double)v->x;
                    c1 = cos((double)v->psi);
                    s1 = sin((double)v->psi);
                    a1 = L * (double)v->p * (1.0 - sph) / pmax; /* |s1| = p - q */
                    a2 = L * (double)v->p * (1.0 + sph) / pmax; /* |s2| = p + q */
                    /* s1 along (cos psi, sin psi) in (x, y); plotted as (y, x) */
                    gfio_svg_segment(&s, X - a1 * s1, Y - a1 * c1, X + a1 * s1, Y + a1 * c1, gfio_color(1), 1.2);
                    gfio_svg_segment(&s, X - a2 * c1, Y + a2 * s1, X + a2 * c1, Y - a2 * s1, gfio_color(0), 1.2);
                }
    }
    gfio_svg_legend(&s, "s2 (major)", gfio_color(0), 0);
    gfio_svg_legend(&s, "s1 (minor)", gfio_color(1), 0);
    gfio_svg_close(&s);
    if (gfio_close(f)) goto fail;

    /* velocity field (Fig. 4.20) */
    if (o->velocity) {
        int sub = n / 8 > 1 ? n / 8 : 1;
        size_t i;
        double vmax = 0.0, L = 0.6 * x1 / (double)(n / sub + 1) / (double)(m->regions > 4 ? 2 : 1);
        if (!(f = gfio_open(o->out, "velocity.svg"))) goto fail;
        snprintf(title, sizeof title, "velocity (Fig. 4.20): %g/%g/%g deg, %s",
                 o->theta_w, o->phi, o->phi_w, o->scheme ? "thesis scheme" : "2nd order");
        open_field(&s, f, m, title);
        for (i = 0; i < m->n_mesh; i++) {
            gf_real vx, vy;
            double sp;
            gf_moc_velocity_xy(m, &m->mesh[i], &vx, &vy);
            sp = sqrt((double)vx * (double)vx + (double)vy * (double)vy);
            if ((double)m->mesh[i].x > 0.3 * x1 && sp > vmax) vmax = sp; /* speed ~ 1/r: scale away from the apex */
        }
        for (r = 0; r < m->regions; r++)
            for (j = 0; j <= n; j += sub)
                for (k = 0; k <= n - j; k += sub) {
                    size_t id = 0;
                    gf_real vx, vy;
                    double sp, sc;
                    if (r && j == 0) continue;
                    gf_moc_node_index(m, r, j, k, &id);
                    gf_moc_velocity_xy(m, &m->mesh[id], &vx, &vy);
                    sp = sqrt((double)vx * (double)vx + (double)vy * (double)vy);
                    sc = sp > vmax ? L / sp : L / vmax;
                    gfio_svg_arrow(&s, (double)m->mesh[id].y, (double)m->mesh[id].x, sc * (double)vy, sc * (double)vx,
                                   gfio_color(0), 1.0);
                }
        gfio_svg_close(&s);
        if (gfio_close(f)) goto fail;
    }

    /* wall and axis pressure against the radial field (Fig. 4.17) */
    if (!(f = gfio_open(o->out, "pressure.svg"))) goto fail;
    {
        int pass, cnt = m->n_wall > m->n_axis ? m->n_wall : m->n_axis;
        double *a = (double *)malloc(4 * (size_t)cnt * sizeof(double)), pmax = 0.0;
        double rho_g = (double)m->par.rho * (double)m->par.g;
        if (!a) {
            fclose(f);
            goto fail;
        }
        for (pass = 0; pass < 2; pass++) {
            const gf_moc_node *v = pass ? m->axis : m->wall;
            int i, nv = pass ? m->n_axis : m->n_wall;
            for (i = 0; i < nv; i++)
                if ((double)v[i].p > pmax) pmax = (double)v[i].p;
        }
        snprintf(title, sizeof title, "p on the wall and the axis: MOC (N %d) and radial field (Fig. 4.17)", n);
        gfio_svg_open(&s, f, 1300.0, 520.0);
        gfio_svg_axes(&s, 0.0, 0.0, 650.0, 520.0, 0.0, x1 * 1.25, 0.0, pmax * 1.05 / 1000.0, 0, title, "r (m)", "p (kPa)");
        for (pass = 0; pass < 2; pass++) {
            const gf_moc_node *v = pass ? m->axis : m->wall;
            int i, nv = pass ? m->n_axis : m->n_wall;
            for (i = 0; i < nv; i++) {
                double x = (double)v[i].x, y = (double)v[i].y, pe = 0, pse = 0;
                a[i] = sqrt(x * x + y * y);
                a[cnt + i] = (double)v[i].p / 1000.0;
                if (rsf) exact_at(rsf, rho_g, x, y, &pe, &pse);
                a[2 * cnt + i] = rsf ? pe / 1000.0 : (double)NAN;
            }
            gfio_svg_points(&s, nv, a, a + cnt, 2.0, gfio_color(pass));
            if (rsf) gfio_svg_polyline(&s, nv, a, a + 2 * cnt, gfio_color(pass + 2), 1.5, 1);
            gfio_svg_legend(&s, pass ? "axis: MOC" : "wall: MOC", gfio_color(pass), 0);
            if (rsf) gfio_svg_legend(&s, pass ? "axis: radial field" : "wall: radial field", gfio_color(pass + 2), 1);
        }
        if (rsf) { /* relative error against the radial field (Figs 4.21, 4.22) */
            double lo = 0.0, hi = -30.0;
            for (pass = 0; pass < 2; pass++) {
                const gf_moc_node *v = pass ? m->axis : m->wall;
                int i, nv = pass ? m->n_axis : m->n_wall;
                for (i = 0; i < nv; i++) {
                    double x = (double)v[i].x, y = (double)v[i].y, pe = 0, pse = 0, e;
                    exact_at(rsf, rho_g, x, y, &pe, &pse);
                    e = fabs((double)v[i].p - pe) / pe;
                    if (!(e > 0)) continue; /* exact (initial curve ends): not plotted */
                    e = log10(e);
                    if (e < lo) lo = e;
                    if (e > hi) hi = e;
                }
            }
            if (hi < lo) { /* every error exactly zero */
                lo = -17.0;
                hi = 0.0;
            }
            gfio_svg_axes(&s, 650.0, 0.0, 650.0, 520.0, 0.0, x1 * 1.25, lo - 0.2, hi + 0.2, 0,
                          "relative error of p against the radial field (Figs 4.21/4.22)", "r (m)",
                          "log10 |p - p_radial| / p_radial");
            for (pass = 0; pass < 2; pass++) {
                const gf_moc_node *v = pass ? m->axis : m->wall;
                int i, nv = pass ? m->n_axis : m->n_wall;
                for (i = 0; i < nv; i++) {
                    double x = (double)v[i].x, y = (double)v[i].y, pe = 0, pse = 0, e;
                    exact_at(rsf, rho_g, x, y, &pe, &pse);
                    e = fabs((double)v[i].p - pe) / pe;
                    a[i] = sqrt(x * x + y * y);
                    a[cnt + i] = e > 0 ? log10(e) : (double)NAN;
                }
                gfio_svg_points(&s, nv, a, a + cnt, 2.0, gfio_color(pass));
                gfio_svg_legend(&s, pass ? "axis" : "wall", gfio_color(pass), 0);
            }
        }
        free(a);
    }
    gfio_svg_close(&s);
    if (gfio_close(f)) goto fail;
    free(px);
    return 0;
fail:
    free(px);
    return -1;
}

/* The hopper and the mesh size from the command line (degrees -> radians), shared by the
   plain, switch and transition scenes. */
static void scene_physics(gf_moc_params *s, gf_moc_config *c, const options *o) {
    s->theta_w = (gf_real)rad(o->theta_w);
    s->phi = (gf_real)rad(o->phi);
    s->phi_w = (gf_real)rad(o->phi_w);
    s->r_top = (gf_real)o->r_top;
    s->r_out = (gf_real)o->r_out;
    s->geometry = o->geometry ? GF_GEOMETRY_AXISYMMETRIC : GF_GEOMETRY_PLANE;
    memset(c, 0, sizeof *c);
    c->n = o->n;
    c->solver = (gf_moc_solver)o->solver; /* the node solver of every scene */
}

/* ---- scene with a stress discontinuity (granflow_moc.h DISCONTINUITIES) -------------------
   --switch DEG: the top beta-line carries psi_bar_RSF + psi_A (1 - theta/theta_w), psi_A = DEG;
   the tracker follows the discontinuity from A through its reflections down to r_out. Prints
   its own header and ONE data line; --out writes discontinuity.csv (one row per discontinuity
   node), wall.csv, axis.csv, mesh.svg (Fig. 4.25: the discontinuity thick), stress.svg (Fig.
   4.26), velocity.svg (Fig. 4.27: velocity continuous across the discontinuities, sec. 4.8.2). */
static void disc_cross(gfio_svg *s, const gf_moc_node *v, double phi, double len) {
    /* principal directions: sigma_1 (algebraically greatest, the minor compression) at psi */
    double c = cos((double)v->psi), sn = sin((double)v->psi), q = (double)v->p * sin(phi);
    double a = len * ((double)v->p - q) / ((double)v->p + q), b = len;
    gfio_svg_segment(s, (double)v->y - a * sn, (double)v->x - a * c, (double)v->y + a * sn, (double)v->x + a * c, "#d62728", 0.8);
    gfio_svg_segment(s, (double)v->y - b * c, (double)v->x + b * sn, (double)v->y + b * c, (double)v->x - b * sn, "#1f77b4", 0.8);
}

static int run_switch(const options *o) {
    gf_moc_disc_params ds = gf_moc_disc_params_defaults();
    gf_moc_config dc;
    gf_moc_disc d;
    gf_status st;
    double t0, t1;
    int i, rc = 0;
    scene_physics(&ds.base, &dc, o);
    ds.psi_a = (gf_real)rad(o->switch_deg);
    dc.step_ratio = (gf_real)o->step_ratio;
    dc.outputs = GF_MOC_OUT_MESH | (o->out ? GF_MOC_OUT_VELOCITY : 0u);
    t0 = gfio_seconds();
    st = gf_moc_disc_create(&ds, &dc, NULL, &d);
    t1 = gfio_seconds();
    if (st != GF_OK) {
        fprintf(stderr, "error: %s: %s\n", gf_status_string(st), d.why);
        gf_moc_disc_destroy(&d);
        return st == GF_EINVAL || st == GF_ENOSOLUTION || st == GF_EUNSUPPORTED ? 2 : 1;
    }
    printf("n,switch_deg,discontinuity_nodes,corners,strips,plain_nodes,x_D_m,y_D_m,p_ratio_D,max_rel_traction,"
           "disc_iterations_per_node,seconds\n");
    printf("%d", d.n);
    gfio_csv_num(stdout, o->switch_deg);
    gfio_csv_int(stdout, d.n_disc);
    gfio_csv_int(stdout, d.n_corners);
    gfio_csv_int(stdout, d.n_strips);
    gfio_csv_int(stdout, (long)d.plain_nodes);
    gfio_csv_num(stdout, d.n_corners > 1 ? (double)d.corner[1].x : (double)NAN);
    gfio_csv_num(stdout, d.n_corners > 1 ? (double)d.corner[1].y : (double)NAN);
    gfio_csv_num(stdout, d.n_corners > 1 ? (double)(d.corner[1].p_minus / d.corner[1].p_plus) : (double)NAN);
    gfio_csv_num(stdout, d.n_disc ? (double)d.max_rel_traction : (double)NAN);
    gfio_csv_num(stdout, d.n_disc ? (double)d.disc_iterations / (double)d.n_disc : (double)NAN);
    gfio_csv_num(stdout, t1 - t0);
    printf("\n");
    if (o->out) {
        FILE *f = gfio_open(o->out, "discontinuity.csv");
        gfio_svg s;
        double xmax = 0, ymax = 0;
        size_t q;
        int k, pass;
        if (!f) rc = 1;
        if (f) {
            fprintf(f, "x_m,y_m,eta_rad,p_plus_Pa,psi_plus_rad,p_minus_Pa,psi_minus_rad\n");
            for (i = 0; i < d.n_disc; i++) {
                double v[7];
                v[0] = (double)d.disc[i].x; v[1] = (double)d.disc[i].y; v[2] = (double)d.disc[i].eta;
                v[3] = (double)d.disc[i].p_plus; v[4] = (double)d.disc[i].psi_plus;
                v[5] = (double)d.disc[i].p_minus; v[6] = (double)d.disc[i].psi_minus;
                gfio_csv_row(f, 7, v);
            }
            if (gfio_close(f)) rc = 1;
        }
        for (pass = 0; pass < 2 && rc == 0; pass++) {
            const gf_moc_node *v = pass ? d.axis : d.wall;
            int nv = pass ? d.n_axis : d.n_wall;
            f = gfio_open(o->out, pass ? "axis.csv" : "wall.csv");
            if (!f) { rc = 1; break; }
            fprintf(f, "x_m,y_m,p_Pa,psi_rad,sigma_nn_Pa\n");
            for (i = 0; i < nv; i++) {
                gf_real snn = 0;
                double w[5];
                gf_moc_disc_tractions(v[i].p, v[i].psi, ds.base.phi, pass ? GF_PI / 2 : ds.base.theta_w + GF_PI / 2, &snn, NULL);
                w[0] = (double)v[i].x; w[1] = (double)v[i].y; w[2] = (double)v[i].p; w[3] = (double)v[i].psi;
                w[4] = -(double)snn;
                gfio_csv_row(f, 5, w);
            }
            if (gfio_close(f)) rc = 1;
        }
        for (i = 0; i <= d.n; i++) {
            if ((double)d.top_x[i] > xmax) xmax = (double)d.top_x[i];
            if ((double)d.top_y[i] > ymax) ymax = (double)d.top_y[i];
        }
        for (pass = 0; pass < 2 && rc == 0; pass++) { /* mesh.svg (Fig. 4.25), stress.svg (Fig. 4.26) */
            double wx[2], wy[2], *px, *py;
            int n = d.n, step = n / 20 > 1 ? n / 20 : 1;
            f = gfio_open(o->out, pass ? "stress.svg" : "mesh.svg");
            if (!f) { rc = 1; break; }
            gfio_svg_begin(&s, f, 700.0, 800.0, 0.0, ymax * 1.08, 0.0, xmax * 1.04, 1,
                           pass ? "principal stresses with discontinuities (Fig. 4.26)"
                                : "characteristic mesh, discontinuities thick (Fig. 4.25)",
                           "y (m)", "x (m), up the axis");
            wx[0] = xmax * 1.04; wy[0] = wx[0] * tan((double)ds.base.theta_w); wx[1] = 0; wy[1] = 0;
            gfio_svg_polyline(&s, 2, wy, wx, "#000000", 1.5, 0);
            px = (double *)malloc(2 * (size_t)(n + 2) * sizeof(double));
            py = px ? px + (n + 2) : NULL;
            if (!px) { gfio_svg_close(&s); gfio_close(f); rc = 1; break; }
            if (!pass) {
                /* S0: rows of region ABC (plain numbering), then every strip's rows */
                for (k = 0; k <= n; k += step) {
                    int c = 0, j;
                    for (j = 0; j <= n - k; j++) {
                        const gf_moc_node *v = &d.mesh[(size_t)k * (size_t)(n + 1) - (size_t)k * (size_t)(k - 1) / 2 + (size_t)j];
                        px[c] = (double)v->y; py[c++] = (double)v->x;
                    }
                    gfio_svg_polyline(&s, c, px, py, "#9e9e9e", 0.5, 0);
                }
                for (k = 0; k < d.n_strips; k++) {
                    const gf_moc_disc_strip *sp = &d.strips[k];
                    int r, rstep = sp->rows / 40 > 1 ? sp->rows / 40 : 1;
                    for (r = 0; r < sp->rows; r += rstep) {
                        int c;
                        for (c = 0; c < sp->cols; c++) {
                            const gf_moc_node *v = &d.strip_nodes[sp->first + (size_t)r * (size_t)sp->cols + (size_t)c];
                            px[c] = (double)v->y; py[c] = (double)v->x;
                        }
                        gfio_svg_polyline(&s, sp->cols, px, py, k % 2 ? "#7fa7d0" : "#9ecf9e", 0.5, 0);
                    }
                }
            } else {
                for (q = 0; q < d.n_mesh; q += (size_t)step)
                    disc_cross(&s, &d.mesh[q], (double)ds.base.phi, 0.003 * xmax);
                for (k = 0; k < d.n_strips; k++) {
                    const gf_moc_disc_strip *sp = &d.strips[k];
                    int r, c, rstep = sp->rows / 25 > 1 ? sp->rows / 25 : 1;
                    for (r = 0; r < sp->rows; r += rstep)
                        for (c = 0; c < sp->cols; c += step)
                            disc_cross(&s, &d.strip_nodes[sp->first + (size_t)r * (size_t)sp->cols + (size_t)c],
                                       (double)ds.base.phi, 0.003 * xmax);
                }
            }
            for (k = 0; k < d.n_strips; k++) { /* the discontinuities, thick */
                const gf_moc_disc_strip *sp = &d.strips[k];
                int c = 0;
                double *qx = (double *)malloc(2 * (size_t)(sp->ndisc + 1) * sizeof(double)), *qy;
                if (!qx) continue;
                qy = qx + (sp->ndisc + 1);
                for (i = 0; i < sp->ndisc; i++) {
                    qx[c] = (double)d.disc[sp->disc0 + i].y;
                    qy[c++] = (double)d.disc[sp->disc0 + i].x;
                }
                gfio_svg_polyline(&s, c, qx, qy, "#000000", 2.5, 0);
                free(qx);
            }
            free(px);
            gfio_svg_close(&s);
            if (gfio_close(f)) rc = 1;
        }
        if (!rc && (f = gfio_open(o->out, "velocity.svg")) != NULL) { /* Fig. 4.27 */
            double eps = 0.25 * HOPPER_PI + 0.5 * (double)ds.base.phi, vmax = 0, L = 0.025 * xmax, wx[2], wy[2];
            int n = d.n, step = n / 20 > 1 ? n / 20 : 1, r, c2;
            gfio_svg_begin(&s, f, 700.0, 800.0, 0.0, ymax * 1.08, 0.0, xmax * 1.04, 1,
                           "velocity across the discontinuities (Fig. 4.27), arrows ~ |v| r",
                           "y (m)", "x (m), up the axis");
            wx[0] = xmax * 1.04; wy[0] = wx[0] * tan((double)ds.base.theta_w); wx[1] = 0; wy[1] = 0;
            gfio_svg_polyline(&s, 2, wy, wx, "#000000", 1.5, 0);
            for (pass = 0; pass < 2; pass++) /* pass 0: scale, pass 1: draw (arrows of |v| r, flow speed x distance) */
                for (k = -1; k < d.n_strips; k++) {
                    int rows = k < 0 ? n + 1 : d.strips[k].rows;
                    double lx = 1e300, ly = 1e300; /* rows at least 3% of the height apart */
                    for (r = 0; r < rows; r += k < 0 ? step : 1) {
                        if (k >= 0) {
                            const gf_moc_node *h0 = &d.strip_nodes[d.strips[k].first + (size_t)r * (size_t)d.strips[k].cols];
                            const gf_moc_node *h1 = h0 + (d.strips[k].cols - 1);
                            if (hypot((double)h0->x - lx, (double)h0->y - ly) < 0.03 * xmax) continue;
                            if (hypot((double)(h1->x - h0->x), (double)(h1->y - h0->y)) < 0.08 * xmax) continue;
                            lx = (double)h0->x;
                            ly = (double)h0->y;
                        }
                        for (c2 = 0; c2 < (k < 0 ? n + 1 - r : d.strips[k].cols); c2 += step) {
                            const gf_moc_node *v = k < 0 ? &d.mesh[(size_t)r * (size_t)(n + 1) - (size_t)r * (size_t)(r - 1) / 2 + (size_t)c2]
                                                         : &d.strip_nodes[d.strips[k].first + (size_t)r * (size_t)d.strips[k].cols + (size_t)c2];
                            double vx = (double)v->v_alpha * cos((double)v->psi - eps) + (double)v->v_beta * cos((double)v->psi + eps);
                            double vy = (double)v->v_alpha * sin((double)v->psi - eps) + (double)v->v_beta * sin((double)v->psi + eps);
                            double rr = sqrt((double)v->x * (double)v->x + (double)v->y * (double)v->y), sp = sqrt(vx * vx + vy * vy) * rr;
                            if (!pass) { if (sp > vmax) vmax = sp; continue; }
                            if (vmax > 0 && sp > 0)
                                gfio_svg_arrow(&s, (double)v->y, (double)v->x, L * vy / sqrt(vx * vx + vy * vy) * sp / vmax,
                                               L * vx / sqrt(vx * vx + vy * vy) * sp / vmax, k % 2 ? "#1f77b4" : "#2ca02c", 0.8);
                        }
                    }
                }
            for (k = 0; k < d.n_strips; k++) {
                const gf_moc_disc_strip *sp = &d.strips[k];
                double *qx = (double *)malloc(2 * (size_t)(sp->ndisc + 1) * sizeof(double)), *qy;
                if (!qx) continue;
                qy = qx + (sp->ndisc + 1);
                for (i = 0; i < sp->ndisc; i++) {
                    qx[i] = (double)d.disc[sp->disc0 + i].y;
                    qy[i] = (double)d.disc[sp->disc0 + i].x;
                }
                gfio_svg_polyline(&s, sp->ndisc, qx, qy, "#000000", 2.0, 0);
                free(qx);
            }
            gfio_svg_close(&s);
            if (gfio_close(f)) rc = 1;
        } else if (!rc)
            rc = 1;
        if (!rc)
            fprintf(stderr, "wrote %s/discontinuity.csv, wall.csv, axis.csv, mesh.svg, stress.svg, velocity.svg\n", o->out);
    }
    gf_moc_disc_destroy(&d);
    return rc;
}

/* --scene transition: the bin-hopper transition plane x = r_top, Janssen
   active state above, the jump to the passive state below, the Cauchy march; the thesis cases
   (Janssen shear) track the beta-type corner discontinuity from the wall corner L_N and its
   reflections down to r_out, the compatible scene marches the plain field below beta-line N
   (granflow_moc.h TRANSITION SCENE). discontinuity.csv: the contract columns, then `line`
   (0 = the transition plane, k >= 1 = the k-th tracked discontinuity: 1 leaves the wall corner
   L_N, 2 is its reflection at the axis point E, ...) and `type` (plane, alpha, beta). */
static void trans_disc_row(FILE *f, const gf_moc_disc_node *o, int line, const char *type) {
    double v[7];
    v[0] = (double)o->x; v[1] = (double)o->y; v[2] = (double)o->eta;
    v[3] = (double)o->p_plus; v[4] = (double)o->psi_plus;
    v[5] = (double)o->p_minus; v[6] = (double)o->psi_minus;
    gfio_num(f, v[0]);
    gfio_csv_num(f, v[1]); gfio_csv_num(f, v[2]); gfio_csv_num(f, v[3]); gfio_csv_num(f, v[4]);
    gfio_csv_num(f, v[5]); gfio_csv_num(f, v[6]);
    gfio_csv_int(f, line);
    gfio_csv_str(f, type);
    fputc('\n', f);
}

/* a Cartesian velocity from (v_alpha, v_beta) at psi, (3.18)/(3.19) */
static void trans_vxy(const gf_moc_node *v, double eps, double *vx, double *vy) {
    *vx = (double)v->v_alpha * cos((double)v->psi - eps) + (double)v->v_beta * cos((double)v->psi + eps);
    *vy = (double)v->v_alpha * sin((double)v->psi - eps) + (double)v->v_beta * sin((double)v->psi + eps);
}

/* the Cauchy node is part of the solution: above the corner discontinuity (always without one) */
static int trans_shown(const gf_moc_trans *t, const gf_moc_node *v) {
    return gf_moc_trans_above_corner(t, v->x, v->y);
}

/* the plane and every tracked discontinuity, thick */
static void trans_discs(gfio_svg *s, const gf_moc_trans *t, double *px, double *py, int cap) {
    int i, k;
    for (i = 0; i <= t->n && i < cap; i++) {
        px[i] = (double)t->plane[i].y; py[i] = (double)t->plane[i].x;
    }
    gfio_svg_polyline(s, i, px, py, "#000000", 2.5, 0);
    for (k = 0; t->have_track && k < t->track.n_strips; k++) {
        const gf_moc_disc_strip *sp = &t->track.strips[k];
        double *qx = (double *)malloc(2 * (size_t)(sp->ndisc + 1) * sizeof(double)), *qy;
        if (!qx) continue;
        qy = qx + (sp->ndisc + 1);
        for (i = 0; i < sp->ndisc; i++) {
            qx[i] = (double)t->track.disc[sp->disc0 + i].y;
            qy[i] = (double)t->track.disc[sp->disc0 + i].x;
        }
        gfio_svg_polyline(s, sp->ndisc, qx, qy, "#000000", 2.5, 0);
        free(qx);
    }
}

static int run_transition(const options *o) {
    gf_moc_trans_params ts = gf_moc_trans_params_defaults();
    gf_moc_config tc;
    gf_moc_trans t;
    gf_status st;
    double t0, t1;
    int i, rc = 0, pass, n_wall, n_axis;
    scene_physics(&ts.base, &tc, o);
    ts.x_t = (gf_real)o->r_top;
    ts.phi_wb = ts.base.phi_w;
    ts.k_janssen = (gf_real)((1 - sin(rad(o->phi))) / (1 + sin(rad(o->phi))));
    ts.h_bin = (gf_real)o->h_bin;
    ts.shear = (gf_moc_trans_shear)o->shear;
    tc.regions = o->trans_regions;
    tc.step_ratio = (gf_real)o->step_ratio;
    if (o->out || o->velocity) tc.outputs = GF_MOC_OUT_VELOCITY;
    t0 = gfio_seconds();
    st = gf_moc_trans_create(&ts, &tc, NULL, &t);
    t1 = gfio_seconds();
    n_wall = t.have_track ? t.track.n_wall : (t.have_below ? t.below.n_wall : 0);
    n_axis = t.have_track ? t.track.n_axis : t.n_axis + (t.have_below ? t.below.n_axis - 1 : 0);
    if (st != GF_OK) {
        fprintf(stderr, "error: %s: %s\n", gf_status_string(st), t.why);
        gf_moc_trans_destroy(&t);
        return st == GF_EINVAL || st == GF_ENOSOLUTION || st == GF_EUNSUPPORTED ? 2 : 1;
    }
    {
        printf("n,x_t_m,b_m,sigma_v_Pa,tau_w_Pa,p_ratio_axis,corner_psi_minus_deg,psi_w_deg,corner_eta_deg,"
               "cauchy_nodes,wall_nodes,axis_nodes,max_rel_traction,status,seconds,discontinuity_nodes,corners,x_E_m\n");
        printf("%d", t.n);
        gfio_csv_num(stdout, (double)t.par.x_t);
        gfio_csv_num(stdout, (double)t.b);
        gfio_csv_num(stdout, (double)t.sigma_v);
        gfio_csv_num(stdout, (double)t.tau_w);
        gfio_csv_num(stdout, (double)(t.plane[0].p_minus / t.plane[0].p_plus));
        gfio_csv_num(stdout, (double)gf_deg(t.corner_psi_minus));
        gfio_csv_num(stdout, (double)gf_deg(t.psi_w));
        gfio_csv_num(stdout, (double)gf_deg(t.corner_eta));
        gfio_csv_int(stdout, (long)t.n_cauchy);
        gfio_csv_int(stdout, n_wall);
        gfio_csv_int(stdout, n_axis);
        gfio_csv_num(stdout, (double)t.max_rel_traction);
        gfio_csv_str(stdout, gf_status_name(st));
        gfio_csv_num(stdout, t1 - t0);
        gfio_csv_int(stdout, t.n + 1 + (t.have_track ? t.track.n_disc : 0));
        gfio_csv_int(stdout, t.have_track ? t.track.n_corners : 0);
        gfio_csv_num(stdout, t.have_track && t.track.n_corners > 1 ? (double)t.track.corner[1].x : (double)NAN);
        printf("\n");
    }
    if (o->out) { /* every discontinuity node: the plane's, then the tracked ones */
        FILE *f = gfio_open(o->out, "discontinuity.csv");
        if (!f) rc = 1;
        else {
            fprintf(f, "x_m,y_m,eta_rad,p_plus_Pa,psi_plus_rad,p_minus_Pa,psi_minus_rad,line,type\n");
            for (i = 0; i <= t.n; i++) trans_disc_row(f, &t.plane[i], 0, "plane");
            for (i = 0; t.have_track && i < t.track.n_disc; i++)
                trans_disc_row(f, &t.track.disc[i], t.track.disc[i].strip + 1,
                               t.track.disc[i].type == GF_MOC_DISC_ALPHA ? "alpha" : "beta");
            if (gfio_close(f)) rc = 1;
        }
    }
    if (o->out && !rc) {
        double xmax = (double)t.par.x_t, ymax = (double)t.b, xlo = xmax, eps = 0.25 * HOPPER_PI + 0.5 * (double)ts.base.phi;
        int n = t.n, step = n / 20 > 1 ? n / 20 : 1, cap = 2 * n + 2, k, a, b, c;
        double *px = (double *)malloc(2 * (size_t)cap * sizeof(double)), *py = px ? px + cap : NULL;
        gfio_svg s;
        FILE *f;
        if (!px) rc = 1;
        for (pass = 0; pass < 2 && !rc; pass++) { /* wall.csv, axis.csv */
            f = gfio_open(o->out, pass ? "axis.csv" : "wall.csv");
            if (!f) { rc = 1; break; }
            fprintf(f, "x_m,y_m,p_Pa,psi_rad,sigma_nn_Pa\n");
            for (k = 0; k < (pass ? n_axis : n_wall); k++) {
                const gf_moc_node *u;
                gf_real snn = 0;
                double w[5];
                if (t.have_track) u = pass ? &t.track.axis[k] : &t.track.wall[k];
                else if (pass) u = k < t.n_axis - 1 ? &t.axis[k] : &t.below.axis[k - (t.n_axis - 1)]; /* hand-over once */
                else u = &t.below.wall[k];
                gf_moc_disc_tractions(u->p, u->psi, ts.base.phi, pass ? GF_PI / 2 : ts.base.theta_w + GF_PI / 2, &snn, NULL);
                w[0] = (double)u->x; w[1] = (double)u->y; w[2] = (double)u->p; w[3] = (double)u->psi; w[4] = -(double)snn;
                gfio_csv_row(f, 5, w);
                if (w[0] < xlo) xlo = w[0];
            }
            if (gfio_close(f)) rc = 1;
        }
        if (xlo > (double)t.axis[n].x) xlo = (double)t.axis[n].x;
        xlo -= 0.02 * (xmax - xlo);
        for (pass = 0; pass < 3 && !rc; pass++) { /* mesh.svg (Fig. 4.25), stress.svg (4.26), velocity.svg (4.27) */
            static const char *const names[3] = {"mesh.svg", "stress.svg", "velocity.svg"};
            static const char *const titles[3] = {
                "transition: characteristics, the plane and the discontinuities thick (Fig. 4.25)",
                "transition: principal stresses (passive below the plane; Fig. 4.26)",
                "transition: velocity, continuous across the discontinuities (Fig. 4.27), arrows ~ |v| r"};
            double wx[2], wy[2], vmax = 0, L = 0.025 * (xmax - xlo);
            int vp;
            f = gfio_open(o->out, names[pass]);
            if (!f) { rc = 1; break; }
            gfio_svg_begin(&s, f, 700.0, 800.0, 0.0, ymax * 1.08, xlo, xmax + 0.04 * (xmax - xlo), 1, titles[pass],
                           "y (m)", "x (m), up the axis");
            wx[0] = xmax * 1.04; wy[0] = wx[0] * tan((double)ts.base.theta_w); wx[1] = 0; wy[1] = 0;
            gfio_svg_polyline(&s, 2, wy, wx, "#000000", 1.5, 0);
            if (pass == 0) {
                for (b = 0; b <= n; b += step) { /* Cauchy beta-lines b, above the corner discontinuity */
                    for (c = 0, a = b; a >= -b; a--, c++) {
                        const gf_moc_node *v = &t.cauchy[gf_moc_trans_index(n, a, b)];
                        px[c] = trans_shown(&t, v) ? (double)v->y : (double)NAN;
                        py[c] = (double)v->x;
                    }
                    gfio_svg_polyline(&s, c, px, py, "#9ecf9e", 0.5, 0);
                }
                for (a = -n; a <= n; a += step) { /* alpha-lines a */
                    for (c = 0, b = a < 0 ? -a : a; b <= n; b++, c++) {
                        const gf_moc_node *v = &t.cauchy[gf_moc_trans_index(n, a, b)];
                        px[c] = trans_shown(&t, v) ? (double)v->y : (double)NAN;
                        py[c] = (double)v->x;
                    }
                    gfio_svg_polyline(&s, c, px, py, "#7fa7d0", 0.5, 0);
                }
                if (t.have_below) { /* the plain march's wall */
                    for (c = 0; c < t.below.n_wall && c < cap; c++) {
                        px[c] = (double)t.below.wall[c].y; py[c] = (double)t.below.wall[c].x;
                    }
                    gfio_svg_polyline(&s, c, px, py, "#d62728", 1.5, 0);
                }
            }
            for (vp = pass == 2 ? 0 : 1; vp < 2; vp++) { /* velocity: a scale pass first */
                size_t q;
                for (q = 0; pass > 0 && q < t.n_cauchy; q += (size_t)step) {
                    const gf_moc_node *v = &t.cauchy[q];
                    double vx, vy, sp;
                    if (!trans_shown(&t, v)) continue;
                    if (pass == 1) { disc_cross(&s, v, (double)ts.base.phi, 0.006 * xmax); continue; }
                    trans_vxy(v, eps, &vx, &vy);
                    sp = hypot(vx, vy) * hypot((double)v->x, (double)v->y);
                    if (!vp) { if (sp > vmax) vmax = sp; continue; }
                    if (vmax > 0 && sp > 0)
                        gfio_svg_arrow(&s, (double)v->y, (double)v->x, L * vy / hypot(vx, vy) * sp / vmax,
                                       L * vx / hypot(vx, vy) * sp / vmax, "#9467bd", 0.8);
                }
                for (k = 0; t.have_track && k < t.track.n_strips; k++) { /* the strips, row by row */
                    const gf_moc_disc_strip *sp = &t.track.strips[k];
                    int r, rstep = sp->rows / (pass == 0 ? 40 : 25) > 1 ? sp->rows / (pass == 0 ? 40 : 25) : 1;
                    for (r = 0; r < sp->rows; r += rstep) {
                        const gf_moc_node *row = &t.track.strip_nodes[sp->first + (size_t)r * (size_t)sp->cols];
                        if (pass == 0) {
                            for (c = 0; c < sp->cols && c < cap; c++) { px[c] = (double)row[c].y; py[c] = (double)row[c].x; }
                            gfio_svg_polyline(&s, c, px, py, k % 2 ? "#7fa7d0" : "#9ecf9e", 0.5, 0);
                            continue;
                        }
                        for (c = 0; c < sp->cols; c += step) {
                            double vx, vy, spd;
                            if (pass == 1) { disc_cross(&s, &row[c], (double)ts.base.phi, 0.006 * xmax); continue; }
                            trans_vxy(&row[c], eps, &vx, &vy);
                            spd = hypot(vx, vy) * hypot((double)row[c].x, (double)row[c].y);
                            if (!vp) { if (spd > vmax) vmax = spd; continue; }
                            if (vmax > 0 && spd > 0)
                                gfio_svg_arrow(&s, (double)row[c].y, (double)row[c].x, L * vy / hypot(vx, vy) * spd / vmax,
                                               L * vx / hypot(vx, vy) * spd / vmax, k % 2 ? "#1f77b4" : "#2ca02c", 0.8);
                        }
                    }
                }
            }
            trans_discs(&s, &t, px, py, cap);
            gfio_svg_close(&s);
            if (gfio_close(f)) rc = 1;
        }
        free(px);
        if (!rc) fprintf(stderr, "wrote %s/discontinuity.csv, wall.csv, axis.csv, mesh.svg, stress.svg, velocity.svg\n", o->out);
    }
    gf_moc_trans_destroy(&t);
    return rc;
}

int main(int argc, char **argv) {
    options o;
    gf_moc_params sc = gf_moc_params_defaults();
    gf_moc_config cf;
    gf_moc m;
    gf_rsf rsf;
    int have_rsf = 0, rc;
    gf_status st;
    double t0, t1;
    memset(&o, 0, sizeof o);
    o.theta_w = 23.0;
    o.phi_w = 11.5;
    o.phi = 30.0;
    o.n = 80;
    o.r_top = 7.0;
    o.r_out = 1.0;
    o.exact = 1;
    o.h_bin = 10.0;
    rc = parse(argc, argv, &o);
    if (rc == 1) {
        usage(stdout);
        return 0;
    }
    if (rc < 0) return 2;
    if (o.transition) return run_transition(&o);
    if (o.have_switch) return run_switch(&o);
    scene_physics(&sc, &cf, &o);
    cf.start = (gf_moc_start)o.start;
    cf.solver = (gf_moc_solver)o.solver;
    cf.velocity_scheme = (gf_moc_velocity_scheme)o.scheme;
    cf.richardson = o.richardson;
    cf.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS;
    if (o.velocity) cf.outputs |= GF_MOC_OUT_VELOCITY;
    if (o.exact) cf.outputs |= GF_MOC_OUT_EXACT_ERROR;
    if (o.out) { /* the files include the velocity field (Fig. 4.20) */
        o.velocity = 1;
        cf.outputs |= GF_MOC_OUT_MESH | GF_MOC_OUT_VELOCITY;
    }
    t0 = gfio_seconds();
    st = gf_moc_create(&sc, &cf, NULL, &m);
    t1 = gfio_seconds();
    if (st != GF_OK) {
        fprintf(stderr, "error: %s: %s\n", gf_status_string(st), m.why);
        gf_moc_destroy(&m);
        return st == GF_EINVAL || st == GF_ENOSOLUTION || st == GF_EUNSUPPORTED ? 2 : 1;
    }
    if (o.exact && o.out) {
        gf_rsf_params par = gf_rsf_params_defaults();
        gf_rsf_config cfg;
        memset(&cfg, 0, sizeof cfg);
        par.theta_w = sc.theta_w;
        par.phi = sc.phi;
        par.phi_w = sc.phi_w;
        par.geometry = sc.geometry;
        have_rsf = gf_rsf_create(&par, &cfg, NULL, &rsf) == GF_OK;
    }
    printf("n,nodes,regions,max_rel_err_p,max_abs_err_psi,max_rel_err_v,seconds,start,solver,"
           "iterations_per_node,max_rel_err_p_wall,max_rel_err_p_axis,max_rel_err_p_wall_richardson,"
           "max_rel_err_p_axis_richardson,max_normal_velocity,r_bottom_m,lambda\n");
    printf("%d,%lu,%d", m.n, (unsigned long)m.nodes, m.regions);
    gfio_csv_num(stdout, o.exact ? (double)m.max_rel_err_p : (double)NAN);
    gfio_csv_num(stdout, o.exact ? (double)m.max_abs_err_psi : (double)NAN);
    gfio_csv_num(stdout, o.exact && o.velocity ? (double)m.max_rel_err_v : (double)NAN);
    gfio_csv_num(stdout, t1 - t0);
    gfio_csv_str(stdout, m.cfg.start == GF_MOC_START_OUTLET ? "outlet" : "top");
    gfio_csv_str(stdout, o.solver ? "fixed-point" : "newton");
    gfio_csv_num(stdout, m.interior_nodes ? (double)m.iterations / (double)m.interior_nodes : 0.0);
    gfio_csv_num(stdout, o.exact ? (double)m.max_rel_err_p_wall : (double)NAN);
    gfio_csv_num(stdout, o.exact ? (double)m.max_rel_err_p_axis : (double)NAN);
    gfio_csv_num(stdout, o.exact && o.richardson ? (double)m.max_rel_err_p_wall_richardson : (double)NAN);
    gfio_csv_num(stdout, o.exact && o.richardson ? (double)m.max_rel_err_p_axis_richardson : (double)NAN);
    gfio_csv_num(stdout, o.velocity ? (double)m.max_abs_vn : (double)NAN);
    gfio_csv_num(stdout, m.r_bottom > 0 ? (double)m.r_bottom : (double)NAN);
    gfio_csv_num(stdout, (double)m.lambda);
    printf("\n");
    if (m.cfg.start != cf.start) /* the top start lost the smooth field: the library marched up from the outlet */
        fprintf(stderr, "note: from the top the characteristics cross on the smooth radial field; marched up from the "
                "outlet's beta-line on %d x the nodes (outputs every %d-th), estimated max rel error of p on the wall "
                "and the axis %.3g\n", m.refine, m.refine, (double)m.est_rel_err_p);
    else if (m.refine > 1) { /* the outputs are every K-th node of a finer march: say so, with its error estimate */
        if (m.est_rel_err_p >= 0)
            fprintf(stderr, "note: the characteristics crossed at n %d on the smooth radial field; marched on %d x the "
                    "nodes (outputs every %d-th), estimated max rel error of p on the wall and the axis %.3g\n",
                    m.n, m.refine, m.refine, (double)m.est_rel_err_p);
        else
            fprintf(stderr, "note: the characteristics crossed at n %d on the smooth radial field; marched on %d x the "
                    "nodes (outputs every %d-th), its error not estimated (twice those nodes exceed the bounds)\n",
                    m.n, m.refine, m.refine);
    }
    rc = 0;
    if (o.out) {
        if (write_nodes(&o, &m, have_rsf ? &rsf : NULL) || write_profiles(&o, &m, have_rsf ? &rsf : NULL) ||
            write_vtk(&o, &m) || write_svgs(&o, &m, have_rsf ? &rsf : NULL))
            rc = 1;
        else
            fprintf(stderr, "wrote %s/{nodes,wall,axis}.csv, mesh.vtk, mesh.svg, stress.svg,%s pressure.svg\n", o.out,
                    o.velocity ? " velocity.svg," : "");
    }
    if (have_rsf) gf_rsf_destroy(&rsf);
    gf_moc_destroy(&m);
    return rc;
}
