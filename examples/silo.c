/* silo.c - the static (filling) state of a plane-strain silo by finite elements (thesis ch. 5).

   build/silo --static [options] [--out DIR]
   build/silo --geometry axisymmetric ...: a circular silo (the same mesh as the meridian
   half-plane, --half-width the radius; docs/axisymmetric.md)

   A bin of half-width b over a symmetric wedge hopper (half mesh, x from the axis), 4-node
   quads with 3x3 Gauss points, Table 5.2 material, Coulomb wall friction with the stick/slip
   state iterated to consistency, a closed outlet (frictionless floor), elastic or elastic-plastic
   (double shearing, sec. 3.3; --flow-rule coaxial: the coaxial rule) filling by load steps and
   modified Newton-Raphson.
   Prints a CSV header and one data line (elements, dofs, iterations, plastic points, the largest
   wall pressure, seconds, ...); with --out DIR writes wall.csv, fields.vtk, wall_pressure.svg.
   build/silo --discharge [options] [--dt S --t-end S --ramp S --probe-every K]
   [--flow-rule double-shearing|coaxial] [--out DIR]: the dynamic discharge
   (examples/silo_discharge.h): one CSV line, wall_t.csv, probes.csv.
   build/silo --discharge --scene wedge --theta-w DEG --phi-w DEG --phi DEG [--r-top M --r-out M
   --feeder-velocity M_S] [--out DIR]: the wedge hopper with a feeder against the radial stress
   field (examples/silo_wedge.h, docs/wedge.md): one CSV line, wall.csv (r_m,sigma_n_Pa,
   sigma_t_Pa).

   Compile: cc -O2 -I. examples/silo.c -o build/silo -lm */
#define GRANFLOW_IMPLEMENTATION
#include "granflow_fem.h"
#include "gf_io.h"
#include "silo_discharge.h"
#include "silo_wedge.h"
#include <math.h>

static void usage(FILE *f) {
    fprintf(f,
            "usage: silo [--static] [options] [--out DIR]\n"
            "  The static filling state of a plane-strain silo (thesis ch. 5): bin over a wedge\n"
            "  hopper, half mesh, Q4 elements, Coulomb wall friction, closed outlet.\n"
            "mode:\n"
            "  --static               static filling (default)\n"
            "  --discharge            dynamic discharge from the settled static state (below)\n"
            "geometry (m, degrees):\n"
            "  --geometry G           plane (a planar silo, plane strain; default) |\n"
            "                         axisymmetric (a circular silo with a conical hopper:\n"
            "                         --half-width is the radius R, --outlet-half-width the\n"
            "                         outlet radius; conical is the same)\n"
            "  --half-width B         bin half-width b > 0 (default 2)\n"
            "  --bin-height H         bin height > 0 (default 8)\n"
            "  --hopper-angle DEG     hopper half-angle from the vertical, [0, 89]; 0 = flat-\n"
            "                         bottomed bin (default 30)\n"
            "  --outlet-half-width R  outlet half-width, [0, b) (> 0 with a hopper) (default 0.25)\n"
            "mesh:\n"
            "  --nx N                 elements across (default 8)\n"
            "  --ny N                 element rows in the bin (default 40)\n"
            "  --nh N                 element rows in the hopper; 0 = as tall as the bin rows\n"
            "                         (default 0)\n"
            "  --grade-x G            wall column width / axis column width, > 0 (default 1)\n"
            "material (Table 5.2 defaults):\n"
            "  --rho RHO              density kg/m^3 (default 1800)\n"
            "  --g G                  gravity m/s^2, >= 0 (default 9.81)\n"
            "  --E E                  Young's modulus Pa (default 50e6)\n"
            "  --poisson NU           Poisson's ratio, [0, 0.5) (default 0.3)\n"
            "  --phi DEG              internal friction angle, (0, 90) (default 30)\n"
            "  --dilatancy DEG        dilatancy angle, [0, phi] (default 0)\n"
            "  --mu-w MU              wall friction coefficient >= 0 (0 = frictionless; default\n"
            "                         0.25)\n"
            "  --top-pressure P       surcharge on the top surface Pa, >= 0 (default 0)\n"
            "  --en-K K               lateral pressure ratio of the EN 1991-4 curves, > 0\n"
            "                         (default EN's 1.1 (1 - sin phi))\n"
            "  --elastic              linear elastic (no yield); default elastic-plastic\n"
            "  --flow-rule R          plastic flow rule of the filling and the discharge:\n"
            "                         double-shearing (the thesis: sigma_ring = H d with the\n"
            "                         non-coaxial rotation term, default) | coaxial (the same\n"
            "                         dilatant Mohr-Coulomb flow without it, implicit return)\n"
            "numerics:\n"
            "  --load-steps N         load steps (default 1 elastic, 10 elastic-plastic)\n"
            "  --storage S            dense | banded | skyline (default banded)\n"
            "  --rcm                  reverse Cuthill-McKee node order\n"
            "  --solver S             newton (the consistent tangent of the implicit returns,\n"
            "                         line search; default) | modified (the elastic matrix with\n"
            "                         Anderson mixing, the former default); fill and discharge\n"
            "  --ds-update U          implicit (gf_ds_return: the loading decision at the end\n"
            "                         of each step) | frozen (H or D decided at the start of\n"
            "                         each step, the former update, by --solver; a circular\n"
            "                         discharge uses the modified solver); the double-shearing\n"
            "                         rule only; default: implicit in the fill, frozen in the\n"
            "                         discharge\n"
            "  --anderson N           Anderson acceleration depth of the modified Newton-\n"
            "                         Raphson iterations, 1..10; -1 = off (default 5)\n");
    fprintf(f,
            "output:\n"
            "  --out DIR              write DIR/wall.csv (y_m, sigma_n_Pa, sigma_t_Pa, state,\n"
            "                         en_fill_Pa, en_discharge_Pa),\n"
            "                         DIR/fields.vtk (mesh, centroid stresses, displacement),\n"
            "                         DIR/wall_pressure.svg\n"
            "  --help                 this text\n"
            "stdout: a CSV header and one data line\n"
            "  elements,dofs,iterations,plastic_points,max_wall_sigma_n_Pa,seconds,\n"
            "  contact_passes,factorizations,slip_nodes,adhesion_nodes,residual,weight_N_per_m\n"
            "wall.csv: one row per wall node from the outlet up; sigma_n_Pa = normal PRESSURE on\n"
            "  the wall (compression positive), sigma_t_Pa = upward friction on the material\n"
            "  (= downward drag on the wall), both from the nodal wall reactions over the\n"
            "  tributary wall length; state = slip (|sigma_t| = mu_w sigma_n) or adhesion\n"
            "  (|sigma_t| < mu_w sigma_n); a node pulling on the wall (sigma_n < 0, near the top)\n"
            "  carries no friction and is listed as slip. en_fill_Pa, en_discharge_Pa: the EN\n"
            "  1991-4 normal wall pressures of the same silo (planar, d_c = 2b, h_c = bin height,\n"
            "  flat top, gamma = rho g, K = --en-K, mu = mu_w; wedge hopper h_h = b/tan(angle),\n"
            "  mu_h = mu_w, phi_i = phi): p_hf, p_he in the bin, p_nf, p_ne in the hopper; empty\n"
            "  when EN 1991-4 does not cover the silo (stderr says why).\n"
            "axisymmetric: forces are per radian of circumference (weight_N_per_m is then N/rad,\n"
            "  the silo's weight is 2 pi times); wall.csv pressures are in Pa as in the plane\n"
            "  case; the EN 1991-4 curves are those of the circular silo (d_c = 2R) with a\n"
            "  conical hopper, the Janssen curve rho g R/(2 mu_w) (1 - exp(-2 K mu_w z/R)); in\n"
            "  --discharge the flow columns (outlet_flow_m2_s, top_inflow_m2_s, flow.csv) are per\n"
            "  radian, m^3/(s rad) (the silo discharges 2 pi times).\n"
            "seconds = processor time of mesh + assembly + solve. Errors: stderr, exit status 1\n"
            "(bad computation) or 2 (bad command line, also a flag of another mode: a discharge\n"
            "flag without --discharge, a wedge flag outside --scene wedge, --half-width, --bin-height,\n"
            "--hopper-angle, --outlet-half-width, --nh, --grade-x, --en-K, --snapshots, --no-vtk,\n"
            "--probe-every in it, --static with --discharge), no data line.\n");
    silo_dis_usage(f);
    silo_wedge_usage(f);
}

typedef struct opts {
    double en_K; /* EN 1991-4 lateral pressure ratio; 0 = 1.1 (1 - sin phi) */
    gf_fem_silo_params geo;
    gf_fem_silo_config mesh;
    gf_fem_static_params par;
    gf_fem_static_config cfg;
    const char *out;
    silo_dis_opts dis;
    silo_wedge_opts wedge;
} opts;

/* 1 = go on, 0 = --help printed, -1 = error */
/* Flags a mode does not read are refused (exit 2), not silently ignored: the discharge's in the
   static fill, the wedge scene's outside it, the silo geometry's and the discharge output's in
   the wedge scene, --static with --discharge. 1 (message on stderr) or 0. */
static int silo_refuse_flags(const opts *o, int argc, char **argv) {
    static const char *const dis[] = {"--dt", "--t-end", "--ramp", "--settle", "--viscosity", "--friction",
                                      "--smooth-v", "--probe-every", "--snapshots", "--no-vtk", "--full-b", NULL};
    static const char *const wedge[] = {"--theta-w", "--phi-w", "--r-top", "--r-out", "--feeder-velocity",
                                        "--uniform-feeder", NULL};
    static const char *const silo[] = {"--half-width", "--bin-height", "--hopper-angle", "--outlet-half-width",
                                       "--nh", "--grade-x", "--en-K", "--probe-every", "--snapshots", "--no-vtk",
                                       NULL};
    if (o->dis.on && gfio_given(argc, argv, "--static")) {
        fprintf(stderr, "error: --static and --discharge are two modes: give one\n");
        return 1;
    }
    return (!o->dis.on && gfio_refuse_flags(argc, argv, dis, "is a --discharge flag (no effect on the static fill)")) ||
           (!o->wedge.on && gfio_refuse_flags(argc, argv, wedge, "is a --scene wedge flag (no effect on the silo)")) ||
           (o->wedge.on && gfio_refuse_flags(argc, argv, silo, "has no effect in --scene wedge (see --help)"));
}

static int parse(int argc, char **argv, opts *o) {
    static const char *const storages[] = {"dense", "banded", "skyline", NULL};
    static const char *const rules[] = {"double-shearing", "coaxial", NULL};
    static const char *const solvers[] = {"newton", "modified", NULL};
    static const char *const updates[] = {"implicit", "frozen", NULL};
    double v;
    int i, k, r;
    o->geo = gf_fem_silo_params_defaults();
    memset(&o->mesh, 0, sizeof(o->mesh));
    o->mesh.nx = 8; /* the --help defaults, explicit */
    o->mesh.ny = 40;
    o->par = gf_fem_static_params_defaults();
    memset(&o->cfg, 0, sizeof(o->cfg));
    o->out = NULL;
    o->en_K = 0;
    silo_dis_defaults(&o->dis);
    silo_wedge_defaults(&o->wedge);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (gfio_is(a, "--help") || gfio_is(a, "-h")) {
            usage(stdout);
            return 0;
        }
        if (gfio_is(a, "--static")) continue;
        if (gfio_is(a, "--elastic")) {
            o->par.elastic = 1;
            continue;
        }
        if (gfio_is(a, "--rcm")) {
            o->cfg.rcm = 1;
            continue;
        }
#define DBL(flag, lo, olo, hi, ohi, target)                                                    \
    if ((r = gfio_arg_double(argc, argv, &i, flag, lo, olo, hi, ohi, &v)) != 0) {              \
        if (r < 0) return -1;                                                                  \
        target;                                                                                \
        continue;                                                                              \
    }
        DBL("--half-width", 0, 1, 1e6, 0, o->geo.half_width = (gf_real)v)
        DBL("--bin-height", 0, 1, 1e6, 0, o->geo.bin_height = (gf_real)v)
        DBL("--hopper-angle", 0, 0, 89, 0, o->geo.hopper_angle = gf_rad((gf_real)v))
        DBL("--outlet-half-width", 0, 0, 1e6, 0, o->geo.outlet_half_width = (gf_real)v)
        DBL("--grade-x", 0, 1, 1e6, 0, o->mesh.grade_x = (gf_real)v)
        DBL("--rho", 0, 1, 1e6, 0, o->par.rho = (gf_real)v)
        DBL("--g", 0, 0, 1e3, 0, o->par.g = (gf_real)v)
        DBL("--E", 0, 1, 1e15, 0, o->par.E = (gf_real)v)
        DBL("--poisson", 0, 0, 0.5, 1, o->par.poisson = (gf_real)v)
        DBL("--phi", 0, 1, 90, 1, o->par.phi = gf_rad((gf_real)v))
        DBL("--dilatancy", 0, 0, 90, 1, o->par.dilatancy = gf_rad((gf_real)v))
        DBL("--mu-w", 0, 0, 1e3, 0, o->par.mu_w = (gf_real)v)
        DBL("--top-pressure", 0, 0, 1e12, 0, o->par.top_pressure = (gf_real)v)
        DBL("--en-K", 0, 1, 1e3, 0, o->en_K = v)
#undef DBL
        if ((r = gfio_arg_int(argc, argv, &i, "--nx", 1, 2000, &o->mesh.nx)) != 0) {
            if (r < 0) return -1;
            continue;
        }
        if ((r = gfio_arg_int(argc, argv, &i, "--ny", 1, 20000, &o->mesh.ny)) != 0) {
            if (r < 0) return -1;
            continue;
        }
        if ((r = gfio_arg_int(argc, argv, &i, "--nh", 0, 20000, &o->mesh.nh)) != 0) {
            if (r < 0) return -1;
            continue;
        }
        if ((r = gfio_arg_int(argc, argv, &i, "--load-steps", 1, 100000, &o->cfg.load_steps)) !=
            0) {
            if (r < 0) return -1;
            continue;
        }
        if ((r = gfio_arg_int(argc, argv, &i, "--anderson", -1, 10, &o->cfg.anderson)) != 0) {
            if (r < 0) return -1;
            if (o->cfg.anderson == 0) {
                fprintf(stderr, "error: --anderson must be 1..10 or -1 (off), got 0\n");
                return -1;
            }
            continue;
        }
        if ((r = gfio_arg_choice(argc, argv, &i, "--storage", storages, &k)) != 0) {
            if (r < 0) return -1;
            o->cfg.storage = k == 0 ? GF_FEM_DENSE : k == 1 ? GF_FEM_BANDED : GF_FEM_SKYLINE;
            continue;
        }
        if ((r = gfio_arg_choice(argc, argv, &i, "--solver", solvers, &k)) != 0) {
            if (r < 0) return -1;
            o->cfg.solver = k ? GF_FEM_SOLVER_MODIFIED : GF_FEM_SOLVER_NEWTON;
            o->dis.cfg.solver = o->cfg.solver;
            continue;
        }
        if ((r = gfio_arg_choice(argc, argv, &i, "--ds-update", updates, &k)) != 0) {
            if (r < 0) return -1;
            o->cfg.ds_update = k ? GF_FEM_DS_FROZEN : GF_FEM_DS_IMPLICIT;
            o->dis.cfg.ds_update = o->cfg.ds_update;
            continue;
        }
        if ((r = gfio_arg_choice(argc, argv, &i, "--flow-rule", rules, &k)) != 0) {
            if (r < 0) return -1;
            o->par.flow_rule = k ? GF_FEM_FLOW_COAXIAL : GF_FEM_FLOW_DOUBLE_SHEARING;
            continue;
        }
        if ((r = gfio_arg_string(argc, argv, &i, "--out", &o->out)) != 0) {
            if (r < 0) return -1;
            continue;
        }
        if ((r = gfio_arg_geometry(argc, argv, &i, &k)) != 0) {
            if (r < 0) return -1;
            o->par.geometry = k ? GF_GEOMETRY_AXISYMMETRIC : GF_GEOMETRY_PLANE;
            continue;
        }
        if ((r = silo_dis_parse(argc, argv, &i, &o->dis)) != 0) {
            if (r < 0) return -1;
            continue;
        }
        if ((r = silo_wedge_parse(argc, argv, &i, &o->wedge)) != 0) {
            if (r < 0) return -1;
            continue;
        }
        fprintf(stderr, "error: unknown argument '%s' (see --help)\n", a);
        return -1;
    }
    if (o->wedge.on && !o->dis.on) {
        fprintf(stderr, "error: --scene wedge is a discharge scene (add --discharge)\n");
        return -1;
    }
    if (o->wedge.on && gfio_given(argc, argv, "--mu-w")) {
        fprintf(stderr, "error: --scene wedge: the wall friction is mu_w = tan(phi_w) (--phi-w)\n");
        return -1;
    }
    if (o->wedge.on && !(o->wedge.r_out < o->wedge.r_top)) {
        fprintf(stderr, "error: --scene wedge needs --r-out < --r-top (got %g, %g)\n",
                o->wedge.r_out, o->wedge.r_top);
        return -1;
    }
    if (o->wedge.on && !(gf_rad((gf_real)o->wedge.phi_w) < o->par.phi)) {
        fprintf(stderr, "error: --scene wedge needs --phi-w < --phi (no radial field otherwise)\n");
        return -1;
    }
    if (silo_refuse_flags(o, argc, argv)) return -1;
    if (o->wedge.on && !(o->par.g > 0)) { /* the field's pressures and the errors are per rho g r */
        fprintf(stderr, "error: --scene wedge needs --g > 0 (the radial field is a pressure rho g r times its ratio)\n");
        return -1;
    }
    return 1;
}

/* EN 1991-4 beside the model (examples/silo_discharge.h: silo_dis_en). */
static int silo_en(const opts *o, gf_en1991 *en) {
    return silo_dis_en(&o->geo, &o->par, o->en_K, en);
}

static int write_wall_csv(const char *dir, const gf_fem_static *s, const gf_en1991 *en) {
    FILE *f = gfio_open(dir, "wall.csv");
    const gf_fem_mesh *m = s->mesh;
    double top = (double)m->y[m->nnodes - 1], ytr = (double)m->y[m->transition_row * (m->nx + 1)];
    int w;
    if (!f) return -1;
    fprintf(f, "y_m,sigma_n_Pa,sigma_t_Pa,state,en_fill_Pa,en_discharge_Pa\n");
    for (w = 0; w < s->nwall; w++) {
        double y = (double)m->y[s->wall_node[w]], ef, ed;
        gfio_num(f, y);
        gfio_csv_num(f, (double)s->wall_sigma_n[w]);
        gfio_csv_num(f, (double)s->wall_sigma_t[w]);
        gfio_csv_str(f, s->wall_state[w] == GF_FEM_WALL_STICK ? "adhesion" : "slip");
        if (en) {
            silo_dis_en_at(en, y, top, ytr, &ef, &ed);
            gfio_csv_num(f, ef);
            gfio_csv_num(f, ed);
        } else {
            fputs(",,", f); /* EN 1991-4 does not cover this silo (stderr says why) */
        }
        fputc('\n', f);
    }
    return gfio_close(f);
}

/* --discharge --out: wall.csv (y_m, sigma_n_Pa at the last snapshot, en_fill_Pa,
   en_discharge_Pa, sigma_n_static_Pa) and the EN 1991-4 curves for the wall panel (*enb, freed
   by the caller; NULL when EN 1991-4 does not cover the silo). */
static int silo_dis_wall_csv(const char *dir, const opts *o, silo_dis_result *r, gf_en1991 *en,
                             double **enb) {
    FILE *f;
    double top = 0, ytr;
    int i, last = r->nsnap - 1, have = silo_en(o, en) == 0;
    *enb = NULL;
    if (!have) fprintf(stderr, "note: no EN 1991-4 curves: %s\n", en->why);
    if (r->nsnap < 1 || r->nwall < 1) return 0;
    for (i = 0; i < r->nwall; i++)
        if (r->wall_y[i] > top) top = r->wall_y[i];
    ytr = top - (double)o->geo.bin_height;
    if (have && (*enb = (double *)malloc(2 * (size_t)r->nwall * sizeof(double))) == NULL) {
        fprintf(stderr, "error: out of memory\n");
        return 1;
    }
    f = gfio_open(dir, "wall.csv");
    if (!f) return 1;
    fprintf(f, "y_m,sigma_n_Pa,en_fill_Pa,en_discharge_Pa,sigma_n_static_Pa\n");
    for (i = 0; i < r->nwall; i++) {
        gfio_num(f, r->wall_y[i]);
        gfio_csv_num(f, r->snap_sn[(size_t)last * (size_t)r->nwall + (size_t)i]);
        if (have) {
            silo_dis_en_at(en, r->wall_y[i], top, ytr, &(*enb)[i], &(*enb)[r->nwall + i]);
            gfio_csv_num(f, (*enb)[i]);
            gfio_csv_num(f, (*enb)[r->nwall + i]);
        } else {
            fputs(",,", f);
        }
        gfio_csv_num(f, r->snap_sn[i]);
        fputc('\n', f);
    }
    if (have) {
        r->en_fill = *enb;
        r->en_dis = *enb + r->nwall;
    }
    return gfio_close(f) ? 1 : 0;
}

static int write_vtk(const char *dir, const gf_fem_static *s) {
    const gf_fem_mesh *m = s->mesh;
    int nn = m->nnodes, ne = m->nelems, i, k;
    double *buf = (double *)malloc(sizeof(double) * (size_t)(4 * nn + 7 * ne));
    double *x, *y, *ux, *uy, *c[7];
    gfio_vtk v;
    FILE *f;
    if (!buf) {
        fprintf(stderr, "error: out of memory\n");
        return -1;
    }
    x = buf;
    y = x + nn;
    ux = y + nn;
    uy = ux + nn;
    for (k = 0; k < 7; k++) c[k] = uy + nn + (size_t)k * (size_t)ne;
    for (i = 0; i < nn; i++) {
        x[i] = (double)m->x[i];
        y[i] = (double)m->y[i];
        ux[i] = (double)s->u[2 * i];
        uy[i] = (double)s->u[2 * i + 1];
    }
    for (i = 0; i < ne; i++) {
        const gf_real *sc = s->sigma + 27 * i + 12; /* Gauss point 4 = centroid */
        gf_real p = 0, q = 0, psi = 0;
        int g, pl = 0;
        gf_stress_to_pqpsi(sc, &p, &q, &psi);
        for (g = 0; g < 9; g++) pl += s->plastic[9 * i + g];
        c[0][i] = (double)sc[0];
        c[1][i] = (double)sc[1];
        c[2][i] = (double)sc[2];
        c[3][i] = (double)p;
        c[4][i] = (double)q;
        c[5][i] = pl / 9.0;
        c[6][i] = s->sigma_hoop ? (double)s->sigma_hoop[9 * i + 4] : 0.0;
    }
    f = gfio_open(dir, "fields.vtk");
    if (!f) {
        free(buf);
        return -1;
    }
    gfio_vtk_begin(&v, f, "granflow silo static filling (SI units, tension positive)", nn, x, y);
    gfio_vtk_cells(&v, ne, 4, m->elem, GFIO_VTK_QUAD);
    gfio_vtk_point_vectors(&v, "displacement_m", ux, uy);
    gfio_vtk_cell_scalars(&v, "sigma_xx_Pa", c[0]);
    gfio_vtk_cell_scalars(&v, "sigma_yy_Pa", c[1]);
    gfio_vtk_cell_scalars(&v, "sigma_xy_Pa", c[2]);
    gfio_vtk_cell_scalars(&v, "p_Pa", c[3]);
    gfio_vtk_cell_scalars(&v, "q_Pa", c[4]);
    gfio_vtk_cell_scalars(&v, "plastic_fraction", c[5]);
    if (s->sigma_hoop) gfio_vtk_cell_scalars(&v, "sigma_tt_Pa", c[6]); /* axisymmetric */
    free(buf);
    return gfio_close(f);
}

/* Wall pressure and friction vs height, with Janssen's curve for the bin part (K = nu/(1-nu),
   the elastic K0, and the full friction mu_w) as a reference. */
static int write_svg(const char *dir, const opts *o, const gf_fem_static *s, const gf_en1991 *en) {
    const gf_fem_mesh *m = s->mesh;
    int nw = s->nwall, w, k;
    double *sn = (double *)malloc(sizeof(double) * (size_t)(6 * nw + 400)), *st, *yy, *jx, *jy;
    double *ef, *ed;
    double top = (double)m->y[m->nnodes - 1], ytr = (double)m->y[m->transition_row * (m->nx + 1)];
    double pmax = 0, pmin = 0, b = (double)o->geo.half_width, mu = (double)o->par.mu_w;
    double K0 = (double)o->par.poisson / (1 - (double)o->par.poisson),
           rg = (double)(o->par.rho * o->par.g);
    int circ = o->par.geometry == GF_GEOMETRY_AXISYMMETRIC;
    gfio_svg g;
    FILE *f;
    char title[200];
    if (!sn) {
        fprintf(stderr, "error: out of memory\n");
        return -1;
    }
    st = sn + nw;
    yy = st + nw;
    jx = yy + nw;
    jy = jx + nw + 200;
    ef = jy + 200;
    ed = ef + nw;
    for (w = 0; w < nw; w++) {
        sn[w] = (double)s->wall_sigma_n[w] / 1000;
        st[w] = (double)s->wall_sigma_t[w] / 1000;
        yy[w] = (double)m->y[s->wall_node[w]];
        if (sn[w] > pmax) pmax = sn[w];
        if (st[w] > pmax) pmax = st[w];
        if (sn[w] < pmin) pmin = sn[w];
        if (st[w] < pmin) pmin = st[w];
        if (en) {
            silo_dis_en_at(en, yy[w], top, ytr, &ef[w], &ed[w]);
            ef[w] /= 1000;
            ed[w] /= 1000;
            if (ed[w] > pmax) pmax = ed[w];
            if (ef[w] > pmax) pmax = ef[w];
        }
    }
    for (k = 0; k < 200; k++) { /* Janssen in the bin: z = depth below the top; A/U = b or R/2 */
        double z = (top - ytr) * k / 199.0, p, au = circ ? 0.5 * b : b;
        p = mu > 0 ? rg * au / mu * (1 - exp(-K0 * mu * z / au)) : rg * K0 * z;
        p += (double)o->par.top_pressure * K0 * (mu > 0 ? exp(-K0 * mu * z / au) : 1);
        jx[k] = p / 1000;
        jy[k] = top - z;
        if (jx[k] > pmax) pmax = jx[k];
    }
    f = gfio_open(dir, "wall_pressure.svg");
    if (!f) {
        free(sn);
        return -1;
    }
    snprintf(title, sizeof title, "wall pressure, %s = %g m, %s %g deg, mu_w = %g%s",
             circ ? "circular silo, R" : "b", b, circ ? "cone" : "hopper",
             (double)gf_deg(o->geo.hopper_angle), mu, o->par.elastic ? ", elastic" : "");
    gfio_svg_begin(&g, f, 640, 720, pmin * 1.05, pmax * 1.05 + 1e-9, 0, top, 0, title,
                   "stress on the wall (kPa)", "height y (m)");
    gfio_svg_polyline(&g, nw, sn, yy, gfio_color(0), 2, 0);
    gfio_svg_polyline(&g, nw, st, yy, gfio_color(1), 2, 0);
    gfio_svg_polyline(&g, 200, jx, jy, gfio_color(2), 1.5, 1);
    if (en) {
        gfio_svg_polyline(&g, nw, ef, yy, gfio_color(3), 2, 0);
        gfio_svg_polyline(&g, nw, ed, yy, gfio_color(4), 2, 1);
    }
    if (ytr > 0) {
        gfio_svg_segment(&g, pmin * 1.05, ytr, pmax * 1.05, ytr, "#888888", 1);
        gfio_svg_text(&g, pmin * 1.05 + 0.02 * (pmax - pmin), ytr + 0.01 * top,
                      "bin-hopper transition", 11, "#555555");
    }
    gfio_svg_legend(&g, "normal pressure sigma_n", gfio_color(0), 0);
    gfio_svg_legend(&g, "friction sigma_t", gfio_color(1), 0);
    gfio_svg_legend(&g, "Janssen, K = nu/(1-nu)", gfio_color(2), 1);
    if (en) {
        char lab[80];
        snprintf(lab, sizeof lab, "EN 1991-4 %sfilling (K %.3g)", circ ? "circ. " : "",
                 (double)en->par.K);
        gfio_svg_legend(&g, lab, gfio_color(3), 0);
        gfio_svg_legend(&g, circ ? "EN 1991-4 circ. discharge" : "EN 1991-4 discharge",
                        gfio_color(4), 1);
    }
    gfio_svg_close(&g);
    free(sn);
    return gfio_close(f);
}

int main(int argc, char **argv) {
    opts o;
    gf_fem_mesh m;
    gf_fem_static s;
    gf_en1991 en;
    gf_status st;
    double t0, secs, pmax = 0;
    int r = parse(argc, argv, &o), w, nslip = 0, nstick = 0;
    if (r == 0) return 0;
    if (r < 0) return 2;
    memset(&en, 0, sizeof en);
    if (o.wedge.on) { /* examples/silo_wedge.h */
        silo_wedge_result wr;
        int rc = silo_wedge_run(&o.wedge, &o.par, &o.cfg, &o.dis, &o.mesh, argc, argv, &wr);
        if (rc == 0 && o.out &&
            silo_wedge_write(o.out, &wr, (double)(o.par.rho * o.par.g),
                             o.par.flow_rule == GF_FEM_FLOW_COAXIAL ? "coaxial" : "double shearing"))
            rc = 1;
        if (rc == 0) {
            silo_wedge_line(stdout, &wr, &o.wedge, (double)gf_deg(o.par.phi));
            if (o.out) fprintf(stderr, "wrote %s/wall.csv, wall_rsf.svg\n", o.out);
        }
        silo_wedge_free(&wr);
        return rc;
    }
    if (o.dis.on) { /* the discharge: examples/silo_discharge.h */
        silo_dis_result dr;
        int rc = silo_dis_run(&o.geo, &o.mesh, &o.par, &o.cfg, &o.dis, o.out != NULL, o.out, &dr);
        double *enb = NULL;
        char what[96];
        if (rc == 0 && o.out) rc = silo_dis_wall_csv(o.out, &o, &dr, &en, &enb);
        snprintf(what, sizeof what, "build/silo --discharge%s%s",
                 o.par.geometry == GF_GEOMETRY_AXISYMMETRIC ? " --geometry axisymmetric" : "",
                 o.par.flow_rule == GF_FEM_FLOW_COAXIAL ? " --flow-rule coaxial" : "");
        if (rc == 0 && o.out && silo_dis_svgs(o.out, &dr, what)) rc = 1;
        if (rc == 0) {
            silo_dis_header(stdout);
            silo_dis_line(stdout, &dr);
            if (o.out) fprintf(stderr, "wrote %s/wall.csv, wall_t.csv, probes.csv, flow.csv, *.vtk, *.svg\n", o.out);
        }
        silo_dis_free(&dr);
        free(enb);
        return rc;
    }
    t0 = gfio_seconds();
    st = gf_fem_mesh_silo_create(&o.geo, &o.mesh, NULL, &m);
    if (st != GF_OK) {
        fprintf(stderr, "error: mesh: %s: %s\n", gf_status_string(st), m.why);
        return 1;
    }
    st = gf_fem_static_create(&m, &o.par, &o.cfg, NULL, &s);
    if (st != GF_OK) {
        fprintf(stderr, "error: static solver: %s: %s\n", gf_status_string(st), s.why);
        gf_fem_mesh_destroy(&m);
        return 1;
    }
    st = gf_fem_static_solve(&s);
    secs = gfio_seconds() - t0;
    if (st != GF_OK) {
        fprintf(stderr, "error: static solve: %s: %s\n", gf_status_string(st), s.why);
        gf_fem_static_destroy(&s);
        gf_fem_mesh_destroy(&m);
        return 1;
    }
    for (w = 0; w < s.nwall; w++) {
        if ((double)s.wall_sigma_n[w] > pmax) pmax = (double)s.wall_sigma_n[w];
        if (s.wall_state[w] == GF_FEM_WALL_STICK)
            nstick++;
        else
            nslip++;
    }
    if (o.out && silo_en(&o, &en) != 0)
        fprintf(stderr, "note: no EN 1991-4 curves: %s\n", en.why);
    if (o.out && (write_wall_csv(o.out, &s, en.why[0] ? NULL : &en) || write_vtk(o.out, &s) ||
                  write_svg(o.out, &o, &s, en.why[0] ? NULL : &en))) {
        gf_fem_static_destroy(&s);
        gf_fem_mesh_destroy(&m);
        return 1;
    }
    printf("elements,dofs,iterations,plastic_points,max_wall_sigma_n_Pa,seconds,contact_passes,"
           "factorizations,slip_nodes,adhesion_nodes,residual,weight_N_per_m\n");
    printf("%d,%d,%d,%d,", m.nelems, s.ndof, s.iterations, s.plastic_points);
    gfio_num(stdout, pmax);
    gfio_csv_num(stdout, secs);
    printf(",%d,%d,%d,%d", s.contact_passes, s.factorizations, nslip, nstick);
    gfio_csv_num(stdout, (double)s.residual);
    gfio_csv_num(stdout, (double)s.weight);
    printf("\n");
    if (o.out) fprintf(stderr, "wrote %s/wall.csv, %s/fields.vtk, %s/wall_pressure.svg\n", o.out,
                       o.out, o.out);
    gf_fem_static_destroy(&s);
    gf_fem_mesh_destroy(&m);
    return 0;
}
