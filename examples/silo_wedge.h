/* silo_wedge.h - the wedge-hopper-with-feeder scene of examples/silo.c (--discharge --scene
   wedge): the like-for-like check of the FE discharge against the radial stress field. The mesh
   is the plane wedge alone (gf_fem_mesh_wedge), the top carries the field's traction, the wall
   Coulomb friction mu_w = tan phi_w, the outlet a feeder (prescribed normal velocity, by default
   the flow rule's radial flow of the field) and the field's shear traction. Writes wall.csv
   (r_m,sigma_n_Pa,sigma_t_Pa) and wall_rsf.svg; prints one CSV line. Example code (static
   functions), not part of the kit. Needs granflow_fem.h (with the implementation), gf_io.h and
   silo_discharge.h included before it. Measurements and derivations: docs/wedge.md. */
#ifndef SILO_WEDGE_H
#define SILO_WEDGE_H
#include <math.h>
#include <stdlib.h>

typedef struct silo_wedge_opts {
    int on;                 /* --scene wedge */
    double theta_w, phi_w;  /* degrees */
    double r_top, r_out;    /* m */
    double feeder_velocity; /* m/s: outflow speed on the axis */
    int uniform_feeder;     /* --uniform-feeder: v.n the same across the outlet */
} silo_wedge_opts;

/* Scene defaults (docs/wedge.md): the strain per step at the outlet, the steps of a run and the
   viscosity: the non-dilatant flow localises (its rate problem is not elliptic) and only a
   viscous stress of mu v >= ~3000 Pa m/s at the feeder keeps it plastic everywhere and
   mesh-convergent (docs/wedge.md sec. 5); Table 5.2's 1000 Pa s does not. */
#define SILO_WEDGE_STEP_STRAIN 1e-4
#define SILO_WEDGE_STEPS 500
#define SILO_WEDGE_VISCOSITY 3e5

GFIO_FN void silo_wedge_defaults(silo_wedge_opts *w) {
    memset(w, 0, sizeof *w);
    w->theta_w = 23;
    w->phi_w = 11.5;
    w->r_top = 5;
    w->r_out = 1;
    w->feeder_velocity = 0.01;
}

GFIO_FN void silo_wedge_usage(FILE *f) {
    fprintf(f,
            "wedge hopper with a feeder (--discharge --scene wedge; docs/wedge.md):\n"
            "  --scene S              silo (default: the bin over a hopper above) | wedge: the\n"
            "                         plane wedge alone, apex at the origin, wall at theta_w, from\n"
            "                         r_out to r_top; the top carries the radial stress field's\n"
            "                         traction, the wall Coulomb friction mu_w = tan phi_w, the\n"
            "                         outlet a feeder and the field's shear traction\n"
            "  --geometry axisymmetric  the cone: the same mesh as the meridian half-plane of a\n"
            "                         conical hopper, the conical radial stress field (Jenike,\n"
            "                         hoop = major principal stress), its top traction and its\n"
            "                         radial flow v_r = h/r^2 at the feeder; flows per radian\n"
            "  --theta-w DEG          wall half-angle, (0, 89] (default 23)\n"
            "  --phi-w DEG            wall friction angle, [0, phi) (default 11.5); --mu-w is\n"
            "                         refused in this scene\n"
            "  --phi DEG              internal friction angle (as above; default 30)\n"
            "  --r-top M, --r-out M   top and outlet radius, 0 < r_out < r_top (defaults 5, 1)\n"
            "  --feeder-velocity V    outflow speed at the axis m/s, > 0 (default 0.01); the\n"
            "                         profile across the outlet is the flow rule's radial flow of\n"
            "                         the field (--uniform-feeder: the same speed everywhere)\n"
            "  --nx N, --ny N         elements across (default 6) and rows (default 0: about\n"
            "                         square elements, 24 at theta_w 23 deg)\n"
            "  defaults of this scene: --dt = 1e-4 r_out / V (strain 1e-4 per step at the\n"
            "  outlet), --t-end = 500 dt, --ramp = 100 dt, --settle 0, --viscosity 3e5 (the\n"
            "  regularisation this flow needs: below mu v ~ 3000 Pa m/s it localises and does\n"
            "  not converge under refinement; docs/wedge.md)\n"
            "wedge stdout: a CSV header and one data line\n"
            "  elements,dofs,steps,newton_iterations,seconds,flow_rule,theta_w_deg,phi_w_deg,\n"
            "  phi_deg,feeder_velocity_m_s,viscosity_Pa_s,rsf_sigma_n_over_rho_g_r,\n"
            "  fe_sigma_n_over_rho_g_r,err_mean,err_max,err_mean_window,err_max_window,\n"
            "  plastic_fraction,outlet_flow_m2_s,top_inflow_m2_s,residual\n"
            "  (fe_: mean over the middle third of the wall at t-end; err_: |sigma_n / sigma_n of\n"
            "  the field - 1| over the wall nodes of the middle third at t-end, mean and largest;\n"
            "  _window: the same of sigma_n averaged over the last 20%% of the steps)\n"
            "wedge --out DIR: wall.csv (r_m,sigma_n_Pa,sigma_t_Pa: r from the apex, outlet first,\n"
            "  at t-end), wall_rsf.svg (sigma_n / (rho g r) along the wall with the field's).\n");
}

/* 1 = consumed, 0 = not a wedge flag, -1 = error (message printed). */
GFIO_FN int silo_wedge_parse(int argc, char **argv, int *i, silo_wedge_opts *w) {
    static const char *const scenes[] = {"silo", "wedge", NULL};
    double v;
    int r, k;
    if (gfio_is(argv[*i], "--uniform-feeder")) {
        w->uniform_feeder = 1;
        return 1;
    }
    if ((r = gfio_arg_choice(argc, argv, i, "--scene", scenes, &k)) != 0) {
        if (r < 0) return -1;
        w->on = k == 1;
        return 1;
    }
#define SILO_WEDGE_DBL(flag, lo, olo, hi, ohi, target)                                         \
    if ((r = gfio_arg_double(argc, argv, i, flag, lo, olo, hi, ohi, &v)) != 0) {               \
        if (r < 0) return -1;                                                                  \
        target = v;                                                                            \
        return 1;                                                                              \
    }
    SILO_WEDGE_DBL("--theta-w", 0, 1, 89, 0, w->theta_w)
    SILO_WEDGE_DBL("--phi-w", 0, 0, 89, 0, w->phi_w)
    SILO_WEDGE_DBL("--r-top", 0, 1, 1e6, 0, w->r_top)
    SILO_WEDGE_DBL("--r-out", 0, 1, 1e6, 0, w->r_out)
    SILO_WEDGE_DBL("--feeder-velocity", 0, 1, 1e3, 0, w->feeder_velocity)
#undef SILO_WEDGE_DBL
    return 0;
}

typedef struct silo_wedge_result {
    int flow_rule, elements, dofs, steps, iterations, nwall, cone;
    double seconds, ratio_rsf, ratio_fe, err_mean, err_max, err_mean_w, err_max_w, plastic;
    double outlet_flow, top_flow, residual, viscosity, feeder_velocity, r_out, r_top;
    double *r, *sn, *st, *sn_mean; /* nwall each (t-end and window mean) */
} silo_wedge_result;

GFIO_FN void silo_wedge_free(silo_wedge_result *r) {
    free(r->r);
    memset(r, 0, sizeof *r);
}

/* The field's wall pressure at a wall node as the kit reports it: its consistent nodal force
   over the node's tributary length (wedge) or area per radian (cone, the wall's distance from
   the axis proportional to r): a, b the wall edges below and above, pressure c r.
   Wedge: int N c r ds / int N ds = c (r + (b - a) / 3). Cone: int N c r r ds / int N r ds with
   int N r = [a (3r - a) + b (3r + b)] / 6 and int N r^2 = a [(r - a)^2 / 2 + 2 (r - a) a / 3 +
   a^2 / 4] + b [r^2 / 2 + r b / 3 + b^2 / 12] (exact for the linear pressure). */
GFIO_FN double silo_wedge_nodal(int cone, double r, double a, double b) {
    double c0 = r - a, i1, i2;
    if (!cone) return r + (b - a) / 3;
    i1 = (a * (3 * r - a) + b * (3 * r + b)) / 6;
    i2 = a * (c0 * c0 / 2 + 2 * c0 * a / 3 + a * a / 4) + b * (r * r / 2 + r * b / 3 + b * b / 12);
    return i2 / i1;
}

/* Is node n a wall node of the middle third of the wall (r_out + (r_top - r_out) / 3 to r_out +
   2 (r_top - r_out) / 3) with a wall node below and above it (where fe_ and err_ are measured)? */
GFIO_FN int silo_wedge_in_third(const gf_fem_mesh *m, int n, double r_out, double r_top) {
    double r = hypot((double)m->x[n], (double)m->y[n]);
    int step = m->nx + 1;
    return r >= r_out + (r_top - r_out) / 3 && r <= r_out + 2 * (r_top - r_out) / 3 && n - step >= 0 &&
           n + step < m->nnodes;
}

/* |sigma_n / sigma_n,field - 1| over the wall nodes of the middle third: mean and largest (the
   field's value at a node: silo_wedge_nodal, ratio rho g times it). */
GFIO_FN void silo_wedge_error(const gf_fem_mesh *m, const gf_fem_discharge *d, const double *sn,
                              double ratio, double rho_g, double r_out, double r_top,
                              double *mean, double *max, double *fe_ratio) {
    int cone = d->par.geometry == GF_GEOMETRY_AXISYMMETRIC;
    double s = 0, mx = 0, fr = 0;
    int w, c = 0, step = m->nx + 1;
    for (w = 0; w < d->nwall; w++) {
        int n = d->wall_node[w];
        double r = hypot((double)m->x[n], (double)m->y[n]), a, b, e;
        if (!silo_wedge_in_third(m, n, r_out, r_top)) continue;
        a = r - hypot((double)m->x[n - step], (double)m->y[n - step]);
        b = hypot((double)m->x[n + step], (double)m->y[n + step]) - r;
        e = fabs(sn[w] / (ratio * rho_g * silo_wedge_nodal(cone, r, a, b)) - 1);
        s += e;
        fr += sn[w] / (rho_g * r);
        if (e > mx) mx = e;
        c++;
    }
    *mean = c ? s / c : 0;
    *max = mx;
    *fe_ratio = c ? fr / c : 0;
}

/* The scene: field, mesh, loads, static filling with the feeder shut, then the feeder. Returns 0,
   1 on a computation error, 2 for a mesh without a wall node in the middle third (message on
   stderr). */
GFIO_FN int silo_wedge_run(const silo_wedge_opts *w, const gf_fem_static_params *par_in,
                           const gf_fem_static_config *scfg, const silo_dis_opts *dis_in,
                           const gf_fem_silo_config *mesh, int argc, char **argv,
                           silo_wedge_result *r) {
    gf_rsf_params rp = gf_rsf_params_defaults();
    gf_rsf rsf;
    gf_fem_wedge_params g = gf_fem_wedge_params_defaults();
    gf_fem_wedge_config gc;
    gf_fem_static_params par = *par_in;
    gf_fem_discharge_params dp = dis_in->par;
    gf_fem_discharge_config dc = dis_in->cfg;
    gf_fem_mesh m;
    gf_fem_static s;
    gf_fem_discharge d;
    gf_real *load = NULL, *prof = NULL, tau = 0, ratio = 0;
    double t0 = gfio_seconds(), rho_g = (double)(par_in->rho * par_in->g), dt, t_end, *acc = NULL;
    int rc = 1, k, nstep, tail, nacc = 0, i;
    gf_status st;
    memset(r, 0, sizeof *r);
    memset(&m, 0, sizeof m);
    memset(&s, 0, sizeof s);
    memset(&d, 0, sizeof d);
    rp.theta_w = gf_rad((gf_real)w->theta_w);
    rp.phi = par_in->phi;
    rp.phi_w = gf_rad((gf_real)w->phi_w);
    rp.geometry = par_in->geometry; /* axisymmetric: the cone and its conical field */
    st = gf_rsf_create(&rp, NULL, NULL, &rsf);
    if (st != GF_OK) {
        fprintf(stderr, "error: radial stress field: %s: %s\n", gf_status_string(st), rsf.why);
        return 1;
    }
    gf_rsf_wall_ratios(&rsf, &tau, &ratio);
    g.theta_w = rp.theta_w;
    g.r_out = (gf_real)w->r_out;
    g.r_top = (gf_real)w->r_top;
    gc.nx = gfio_given(argc, argv, "--nx") ? mesh->nx : 0;
    gc.nrows = gfio_given(argc, argv, "--ny") ? mesh->ny : 0;
    st = gf_fem_mesh_wedge_create(&g, &gc, NULL, &m);
    if (st != GF_OK) {
        fprintf(stderr, "error: mesh: %s: %s\n", gf_status_string(st), m.why);
        goto done;
    }
    for (k = 0, i = 0; k <= m.nrows; k++) /* the wall node of node line k: k (nx + 1) + nx */
        i += silo_wedge_in_third(&m, k * (m.nx + 1) + m.nx, w->r_out, w->r_top);
    if (i == 0) {
        fprintf(stderr, "error: --scene wedge: no wall node of the %d-row mesh lies in the middle third of "
                        "the wall, where fe_ and err_ are measured (more rows: --ny)\n", m.nrows);
        rc = 2;
        goto done;
    }
    load = (gf_real *)calloc((size_t)(3 * m.nnodes), sizeof(gf_real));
    if (!load) {
        fprintf(stderr, "error: out of memory\n");
        goto done;
    }
    prof = load + 2 * m.nnodes;
    st = gf_fem_wedge_rsf_load(&m, &rsf, par.rho * par.g, load);
    if (st == GF_OK && !w->uniform_feeder) st = gf_fem_wedge_rsf_feeder(&m, &rsf, par.flow_rule, prof);
    if (st != GF_OK) {
        fprintf(stderr, "error: field on the mesh: %s\n", gf_status_string(st));
        goto done;
    }
    par.mu_w = (gf_real)tan((double)rp.phi_w);
    par.nodal_load = load;
    st = gf_fem_static_create(&m, &par, scfg, NULL, &s);
    if (st == GF_OK) st = gf_fem_static_solve(&s);
    if (st != GF_OK) {
        fprintf(stderr, "error: static filling: %s: %s\n", gf_status_string(st), s.why);
        goto done;
    }
    dt = gfio_given(argc, argv, "--dt") ? (double)dis_in->cfg.dt
                                              : SILO_WEDGE_STEP_STRAIN * w->r_out / w->feeder_velocity;
    t_end = gfio_given(argc, argv, "--t-end") ? dis_in->t_end : SILO_WEDGE_STEPS * dt;
    dc.dt = (gf_real)dt;
    if (!gfio_given(argc, argv, "--ramp")) dp.ramp_time = (gf_real)(100 * dt);
    if (!gfio_given(argc, argv, "--settle")) dp.settle_time = 0;
    if (!gfio_given(argc, argv, "--viscosity")) dp.viscosity = (gf_real)SILO_WEDGE_VISCOSITY;
    dp.feeder_velocity = (gf_real)w->feeder_velocity;
    dp.feeder_profile = w->uniform_feeder ? NULL : prof;
    st = gf_fem_discharge_create(&s, &dp, &dc, NULL, &d);
    if (st != GF_OK) {
        fprintf(stderr, "error: discharge solver: %s: %s\n", gf_status_string(st), d.why);
        goto done;
    }
    r->nwall = d.nwall;
    r->r = (double *)calloc((size_t)(4 * d.nwall + 4), sizeof(double));
    acc = (double *)calloc((size_t)(d.nwall + 1), sizeof(double));
    if (!r->r || !acc) {
        fprintf(stderr, "error: out of memory\n");
        goto done;
    }
    r->sn = r->r + d.nwall;
    r->st = r->sn + d.nwall;
    r->sn_mean = r->st + d.nwall;
    st = gf_fem_discharge_run(&d, 0);
    nstep = (int)ceil(t_end / dt - 1e-9);
    tail = nstep / 5 > 0 ? nstep / 5 : 1;
    for (k = 1; k <= nstep && st == GF_OK; k++) {
        double h = t_end - (double)d.t;
        if (h > dt) h = dt;
        if (h <= 1e-12 * dt) break;
        st = gf_fem_discharge_step(&d, (gf_real)h);
        if (st == GF_OK && k > nstep - tail) {
            for (i = 0; i < d.nwall; i++) acc[i] += (double)d.wall_sigma_n[i];
            nacc++;
        }
        if (gfio_stderr_tty() && k % 50 == 0) fprintf(stderr, "\rwedge: step %d of %d", k, nstep);
    }
    if (gfio_stderr_tty()) fprintf(stderr, "\r%40s\r", "");
    if (st != GF_OK) {
        fprintf(stderr, "error: flow at t = %g s: %s: %s\n", (double)d.t, gf_status_string(st), d.why);
        goto done;
    }
    for (i = 0; i < d.nwall; i++) {
        int n = d.wall_node[i];
        r->r[i] = hypot((double)m.x[n], (double)m.y[n]);
        r->sn[i] = (double)d.wall_sigma_n[i];
        r->st[i] = (double)d.wall_sigma_t[i];
        r->sn_mean[i] = nacc ? acc[i] / nacc : r->sn[i];
    }
    silo_wedge_error(&m, &d, r->sn, (double)ratio, rho_g, w->r_out, w->r_top, &r->err_mean,
                     &r->err_max, &r->ratio_fe);
    {
        double fr;
        silo_wedge_error(&m, &d, r->sn_mean, (double)ratio, rho_g, w->r_out, w->r_top,
                         &r->err_mean_w, &r->err_max_w, &fr);
    }
    r->flow_rule = par.flow_rule;
    r->cone = par.geometry == GF_GEOMETRY_AXISYMMETRIC;
    r->elements = m.nelems;
    r->dofs = d.ndof;
    r->steps = d.steps;
    r->iterations = d.iterations;
    r->ratio_rsf = (double)ratio;
    r->plastic = (double)d.plastic_points / (9.0 * m.nelems);
    r->outlet_flow = (double)d.outlet_flow;
    r->top_flow = (double)d.top_flow;
    r->residual = (double)d.residual;
    r->viscosity = (double)dp.viscosity;
    r->feeder_velocity = w->feeder_velocity;
    r->r_out = w->r_out;
    r->r_top = w->r_top;
    rc = 0;
done:
    r->seconds = gfio_seconds() - t0;
    free(acc);
    free(load);
    gf_fem_discharge_destroy(&d);
    gf_fem_static_destroy(&s);
    gf_fem_mesh_destroy(&m);
    gf_rsf_destroy(&rsf);
    if (rc) silo_wedge_free(r);
    return rc;
}

GFIO_FN void silo_wedge_line(FILE *f, const silo_wedge_result *r, const silo_wedge_opts *w,
                             double phi_deg) {
    int i;
    fprintf(f, "elements,dofs,steps,newton_iterations,seconds,flow_rule,theta_w_deg,phi_w_deg,"
               "phi_deg,feeder_velocity_m_s,viscosity_Pa_s,rsf_sigma_n_over_rho_g_r,"
               "fe_sigma_n_over_rho_g_r,err_mean,err_max,err_mean_window,err_max_window,"
               "plastic_fraction,outlet_flow_m2_s,top_inflow_m2_s,residual\n");
    fprintf(f, "%d,%d,%d,%d", r->elements, r->dofs, r->steps, r->iterations);
    gfio_csv_num(f, r->seconds);
    gfio_csv_str(f, silo_dis_rule_name(r->flow_rule));
    {
        const double v[15] = {w->theta_w,     w->phi_w,      phi_deg,         r->feeder_velocity,
                              r->viscosity,   r->ratio_rsf,  r->ratio_fe,     r->err_mean,
                              r->err_max,     r->err_mean_w, r->err_max_w,    r->plastic,
                              r->outlet_flow, r->top_flow,   r->residual};
        for (i = 0; i < 15; i++) gfio_csv_num(f, v[i]);
    }
    fputc('\n', f);
}

/* wall.csv and wall_rsf.svg. */
GFIO_FN int silo_wedge_write(const char *dir, const silo_wedge_result *r, double rho_g,
                             const char *what) {
    FILE *f = gfio_open(dir, "wall.csv");
    double *y, ymin = 1e300, ymax = -1e300, lo, hi, xs[2], ys[2];
    gfio_svg g;
    int i;
    char title[160];
    if (!f) return -1;
    fprintf(f, "r_m,sigma_n_Pa,sigma_t_Pa\n");
    for (i = 0; i < r->nwall; i++) {
        gfio_num(f, r->r[i]);
        gfio_csv_num(f, r->sn[i]);
        gfio_csv_num(f, r->st[i]);
        fputc('\n', f);
    }
    if (gfio_close(f)) return -1;
    y = (double *)malloc(sizeof(double) * (size_t)(2 * r->nwall + 1));
    if (!y) return -1;
    for (i = 0; i < r->nwall; i++) {
        y[i] = r->sn[i] / (rho_g * r->r[i]);
        y[r->nwall + i] = r->sn_mean[i] / (rho_g * r->r[i]);
    }
    for (i = 0; i < 2 * r->nwall; i++) {
        if (y[i] < ymin) ymin = y[i];
        if (y[i] > ymax) ymax = y[i];
    }
    if (r->ratio_rsf < ymin) ymin = r->ratio_rsf;
    if (r->ratio_rsf > ymax) ymax = r->ratio_rsf;
    f = gfio_open(dir, "wall_rsf.svg");
    if (!f) {
        free(y);
        return -1;
    }
    snprintf(title, sizeof title, "%s with a feeder: wall pressure vs the %sradial field, %s",
             r->cone ? "cone" : "wedge", r->cone ? "conical " : "", what);
    gfio_svg_begin(&g, f, 720, 480, r->r_out, r->r_top, ymin - 0.05 * (ymax - ymin + 1e-9),
                   ymax + 0.25 * (ymax - ymin + 1e-9), 0, title, "distance from the apex r (m)",
                   "sigma_n / (rho g r)");
    lo = r->r_out + (r->r_top - r->r_out) / 3;
    hi = r->r_out + 2 * (r->r_top - r->r_out) / 3;
    xs[0] = r->r_out;
    xs[1] = r->r_top;
    ys[0] = ys[1] = r->ratio_rsf;
    gfio_svg_polyline(&g, 2, xs, ys, "#000000", 1.5, 1);
    gfio_svg_polyline(&g, r->nwall, r->r, y, gfio_color(0), 1.8, 0);
    gfio_svg_polyline(&g, r->nwall, r->r, y + r->nwall, gfio_color(1), 1.5, 0);
    gfio_svg_segment(&g, lo, ymin, lo, ymax, "#aaaaaa", 1);
    gfio_svg_segment(&g, hi, ymin, hi, ymax, "#aaaaaa", 1);
    gfio_svg_legend(&g, "radial stress field", "#000000", 1);
    gfio_svg_legend(&g, "FE at t-end", gfio_color(0), 0);
    gfio_svg_legend(&g, "FE, last 20% of the steps", gfio_color(1), 0);
    gfio_svg_text(&g, lo + 0.01 * (hi - lo), ymin, "middle third", 11, "#555555");
    gfio_svg_close(&g);
    free(y);
    return gfio_close(f);
}

#endif /* SILO_WEDGE_H */
