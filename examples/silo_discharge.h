/* silo_discharge.h - the discharge mode shared by examples/silo.c (--discharge) and
   examples/silo_study.c: run the static filling, settle, open the outlet, record probes and wall
   profiles, write wall_t.csv, probes.csv, flow.csv, VTK snapshots and SVG plots. Example code
   (static functions), not part of the kit. Needs granflow_fem.h (with the implementation) and
   gf_io.h included before it. */
#ifndef SILO_DISCHARGE_H
#define SILO_DISCHARGE_H
#include <math.h>
#include <stdlib.h>

typedef struct silo_dis_opts {
    int on;                      /* --discharge given */
    gf_fem_discharge_params par; /* viscosity, ramp, settle */
    gf_fem_discharge_config cfg; /* dt, friction model, ... */
    double t_end;                /* s after the opening */
    int probe_every;             /* probes.csv row every K steps */
    int snapshots;               /* wall profiles / VTK snapshots after the opening */
    int no_vtk;
} silo_dis_opts;

GFIO_FN void silo_dis_defaults(silo_dis_opts *o) {
    memset(o, 0, sizeof *o);
    o->par = gf_fem_discharge_params_defaults();
    o->cfg.dt = 1e-3;
    o->t_end = 2.0;
    o->probe_every = 1;
    o->snapshots = 10;
}

GFIO_FN void silo_dis_usage(FILE *f) {
    fprintf(f,
            "discharge (--discharge; thesis sec. 5.6-5.7; geometry and material flags as above):\n"
            "  --dt S                 time step s, (0, 1] (default 1e-3); failed steps are cut\n"
            "                         back down to dt/1024, then the run stops with a status\n"
            "  --t-end S              simulated time after the opening s, > 0 (default 2)\n"
            "  --ramp S               outlet forces fall linearly to zero over S s, >= 0 (0.2)\n"
            "  --settle S             closed-outlet dynamic steps before the opening s, >= 0 (0.1)\n"
            "  --viscosity MU         viscosity of (5.3) Pa s, >= 0 (Table 5.2: 1000)\n"
            "  --friction M           exact (Coulomb stick/slip/open, default) | smooth\n"
            "                         (sign(v_t) ~ v_t/sqrt(v_t^2 + eps^2), eps = --smooth-v)\n"
            "  --smooth-v V           regularisation velocity m/s, > 0 (default 1e-3)\n"
            "  --probe-every K        a probes.csv row every K steps, >= 1 (default 1)\n"
            "  --snapshots N          wall profiles and VTK snapshots after the opening (10)\n"
            "  --no-vtk               no VTK snapshots with --out\n"
            "  --full-b               the full 3x3-Gauss B in the flow instead of the default\n"
            "                         mean-dilatation B-bar (it locks on isochoric plastic flow:\n"
            "                         granflow_fem.h DISCHARGE manual; docs/wedge.md)\n"
            "  In discharge mode --nh 0 (the default) means hopper rows about twice as tall as\n"
            "  the outlet elements are wide (nh = ceil(nx h_hopper / (2 r_outlet))): coarser\n"
            "  hopper rows let the discrete system arch elastically over the outlet and stop.\n"
            "  The mesh is fixed and the silo stays full: the top is a free surface the material\n"
            "  crosses (top_inflow vs outlet_flow shows the imbalance of the fixed-mesh model).\n"
            "discharge stdout: a CSV header and one data line\n"
            "  elements,dofs,steps,newton_iterations,max_wall_sigma_n_Pa,outlet_flow_m2_s,seconds,\n"
            "  factorizations,cutbacks,contact_passes,top_inflow_m2_s,sigma_n_transition_Pa,\n"
            "  sigma_n_outlet_Pa,sigma_n_transition_static_Pa,sigma_n_outlet_static_Pa,\n"
            "  plastic_points,residual,unsettled_steps,sigma_n_transition_max_Pa,\n"
            "  transition_max_over_static,outlet_axis_speed_m_s,outlet_other_max_speed_m_s,\n"
            "  min_axis_over_max_outlet_speed,flow_rule (outlet speeds: means over the last\n"
            "  10%%, the largest over the outlet nodes off the axis; the ratio: smallest per\n"
            "  step; flow_rule: double_shearing | coaxial)\n"
            "  flows are over the half mesh (the symmetric silo discharges twice), means over the\n"
            "  last 10%% of the steps (the plastic flow is noisy step to step); the probes are the\n"
            "  hopper wall just below the transition (mean over the top 10%% of the hopper wall\n"
            "  length: the node next to the corner carries the static corner force) and the\n"
            "  hopper wall node next to the outlet, at t-end (_max: largest after the opening;\n"
            "  empty, also in probes.csv, where the mesh has no such node: a flat-bottomed bin,\n"
            "  one hopper row); max_wall_sigma_n_Pa = the largest wall pressure over the run.\n"
            "discharge --out DIR: wall.csv (y_m,sigma_n_Pa at t-end,en_fill_Pa,en_discharge_Pa:\n"
            "  the EN 1991-4 pressures as in --static, sigma_n_static_Pa; silo only),\n"
            "  wall_t.csv (t_s,y_m,x_m,sigma_n_Pa,sigma_t_Pa,v_t_m_s,state at\n"
            "  the static start and the snapshot times), probes.csv (t_s,sigma_n_transition_Pa,\n"
            "  sigma_n_outlet_Pa), flow.csv (t_s,outlet_flow_m2_s,top_inflow_m2_s),\n"
            "  fields_NN.vtk, wall_pressure_t.svg (Figs 5.9-5.11), probes.svg (Figs 5.12-5.13).\n");
}

/* 1 = consumed, 0 = not a discharge flag, -1 = error (message printed). */
GFIO_FN int silo_dis_parse(int argc, char **argv, int *i, silo_dis_opts *o) {
    static const char *const models[] = {"exact", "smooth", NULL};
    double v;
    int r, k;
    const char *a = argv[*i];
    if (gfio_is(a, "--discharge")) {
        o->on = 1;
        return 1;
    }
    if (gfio_is(a, "--no-vtk")) {
        o->no_vtk = 1;
        return 1;
    }
    if (gfio_is(a, "--full-b")) {
        o->cfg.bbar = -1;
        return 1;
    }
#define SILO_DIS_DBL(flag, lo, olo, hi, ohi, target)                                           \
    if ((r = gfio_arg_double(argc, argv, i, flag, lo, olo, hi, ohi, &v)) != 0) {               \
        if (r < 0) return -1;                                                                  \
        target;                                                                                \
        return 1;                                                                              \
    }
    SILO_DIS_DBL("--dt", 0, 1, 1, 0, o->cfg.dt = (gf_real)v)
    SILO_DIS_DBL("--t-end", 0, 1, 1e4, 0, o->t_end = v)
    SILO_DIS_DBL("--ramp", 0, 0, 1e4, 0, o->par.ramp_time = (gf_real)v)
    SILO_DIS_DBL("--settle", 0, 0, 1e4, 0, o->par.settle_time = (gf_real)v)
    SILO_DIS_DBL("--viscosity", 0, 0, 1e12, 0, o->par.viscosity = (gf_real)v)
    SILO_DIS_DBL("--smooth-v", 0, 1, 1e3, 0, o->cfg.smooth_v = (gf_real)v)
#undef SILO_DIS_DBL
    if ((r = gfio_arg_int(argc, argv, i, "--probe-every", 1, 100000000, &o->probe_every)) != 0)
        return r < 0 ? -1 : 1;
    if ((r = gfio_arg_int(argc, argv, i, "--snapshots", 1, 1000, &o->snapshots)) != 0)
        return r < 0 ? -1 : 1;
    if ((r = gfio_arg_choice(argc, argv, i, "--friction", models, &k)) != 0) {
        if (r < 0) return -1;
        o->cfg.friction = k ? GF_FEM_FRICTION_SMOOTH : GF_FEM_FRICTION_EXACT;
        return 1;
    }
    return 0;
}

/* EN 1991-4 beside the model: the same silo as a planar EN 1991-4 silo (d_c = 2b, h_c = the bin
   height; the top is flat, so phi_r = 0 and the equivalent surface is the top), gamma = rho g,
   K = en_K (silo: --en-K) if > 0, else EN's 1.1 (1 - sin phi), mu = mu_w; with a hopper a wedge
   of apex half-angle hopper_angle, h_h = b / tan(hopper_angle), mu_h = mu_w, phi_i = phi.
   Axisymmetric: the circular silo of diameter d_c = 2R with a conical hopper. Returns 0, or -1 with
   en->why set when EN 1991-4 does not cover the case (the curves are then left out). The
   surcharge --top-pressure has no EN counterpart and is not in the EN curves. */
GFIO_FN int silo_dis_en(const gf_fem_silo_params *geo, const gf_fem_static_params *par,
                        double en_K, gf_en1991 *en) {
    gf_en1991_params p = gf_en1991_params_defaults();
    double phi = (double)par->phi;
    int circ = par->geometry == GF_GEOMETRY_AXISYMMETRIC;
    p.shape = circ ? GF_EN1991_CIRCULAR : GF_EN1991_PLANAR;
    p.d_c = 2 * geo->half_width;
    p.h_c = geo->bin_height;
    p.gamma = par->rho * par->g;
    p.K = (gf_real)(en_K > 0 ? en_K : 1.1 * (1 - sin(phi)));
    p.mu = par->mu_w;
    p.phi_r = 0;
    if (geo->hopper_angle > 0) {
        p.hopper = circ ? GF_EN1991_HOPPER_CONICAL : GF_EN1991_HOPPER_WEDGE;
        p.beta = geo->hopper_angle;
        p.h_h = geo->half_width / (gf_real)tan((double)geo->hopper_angle);
        p.mu_h = par->mu_w;
        p.phi_i = par->phi;
    }
    return gf_en1991_loads(&p, NULL, en) == GF_OK ? 0 : -1;
}

/* The EN 1991-4 normal wall pressures (filling, discharge) at wall height y: p_hf, p_he in the
   bin (depth top - y), p_nf, p_ne in the hopper (x = y - the apex height). */
GFIO_FN void silo_dis_en_at(const gf_en1991 *en, double y, double top, double ytr, double *fill,
                           double *dis) {
    *fill = *dis = 0;
    if (y >= ytr || en->par.hopper == GF_EN1991_HOPPER_NONE) {
        gf_en1991_bin_point b;
        double z = top - y;
        if (gf_en1991_bin_at(en, (gf_real)(z < 0 ? 0 : z > (double)en->par.h_c ? (double)en->par.h_c : z),
                             &b) != GF_OK)
            return;
        *fill = (double)b.p_hf;
        *dis = (double)b.p_he;
    } else {
        gf_en1991_hopper_point h;
        double x = y - (ytr - (double)en->par.h_h);
        if (gf_en1991_hopper_at(en, (gf_real)(x < 0 ? 0 : x), &h) != GF_OK) return;
        *fill = (double)h.p_nf;
        *dis = (double)h.p_ne;
    }
}

/* The discharge default of the hopper rows (see the usage text). */
GFIO_FN void silo_dis_geometry(const gf_fem_silo_params *g, gf_fem_silo_config *c) {
    if (c->nh == 0 && g->hopper_angle > 0 && g->outlet_half_width > 0) {
        double hh = (double)(g->half_width - g->outlet_half_width) / tan((double)g->hopper_angle);
        double n = ceil((double)c->nx * hh / (2.0 * (double)g->outlet_half_width));
        c->nh = n < 1 ? 1 : n > 20000 ? 20000 : (int)n;
    }
}

/* A probe's pressure, NaN (an empty CSV field) when the mesh has no hopper wall node for it (a
   flat-bottomed bin, a single hopper row): a probe that does not exist reads no 0 Pa. */
GFIO_FN double silo_dis_probe(const gf_fem_discharge *d, int k) {
    return d->probe_nodes[k] > 0 ? (double)d->probe_sigma_n[k] : (double)NAN;
}

typedef struct silo_dis_result {
    int flow_rule; /* GF_FEM_FLOW_* of the run (the material's, gf_fem_static_params) */
    int elements, dofs, nwall, steps, iterations, factorizations, cutbacks, passes, plastic;
    int unsettled;
    double max_sigma_n, outlet_flow, top_flow, p_tr, p_out, p_tr0, p_out0, residual, seconds;
    double p_tr_max; /* largest transition probe pressure after the opening */
    /* outlet speeds over the last 10% of the steps: mean |v| of the axis node, the largest
       mean |v| of the other outlet nodes, the smallest per-step |v_axis| / max |v_outlet| */
    double v_axis, v_other, axis_ratio_min;
    /* histories (only with record != 0) */
    int nrow, caprow;
    double *row; /* nrow x 5: t, p_tr, p_out, q, top */
    int nsnap;
    double *snap_t, *snap_sn, *wall_y; /* nsnap, nsnap x nwall, nwall */
    unsigned *wall_tag;
    /* optional, the caller's (not freed here): EN 1991-4 filling and discharge normal wall
       pressures at wall_y, drawn on the wall panel when set */
    const double *en_fill, *en_dis;
} silo_dis_result;

GFIO_FN void silo_dis_free(silo_dis_result *r) {
    free(r->row);
    free(r->snap_t);
    free(r->snap_sn);
    free(r->wall_y);
    free(r->wall_tag);
    memset(r, 0, sizeof *r);
}

/* The flow_rule column value (the --flow-rule spelling with '_'). */
GFIO_FN const char *silo_dis_rule_name(int rule) {
    return rule == GF_FEM_FLOW_COAXIAL ? "coaxial" : "double_shearing";
}

static const char *silo_dis_state(int s) {
    return s == GF_FEM_WALL_STICK ? "adhesion" : s == GF_FEM_WALL_SLIP ? "slip" : "open";
}

GFIO_FN int silo_dis_vtk(const char *dir, int k, const gf_fem_discharge *d) {
    const gf_fem_mesh *m = d->mesh;
    int nn = m->nnodes, ne = m->nelems, i, c;
    double *buf = (double *)malloc(sizeof(double) * (size_t)(4 * nn + 5 * ne));
    char name[64];
    gfio_vtk v;
    FILE *f;
    if (!buf) return -1;
    for (i = 0; i < nn; i++) {
        buf[i] = (double)m->x[i];
        buf[nn + i] = (double)m->y[i];
        buf[2 * nn + i] = (double)d->v[2 * i];
        buf[3 * nn + i] = (double)d->v[2 * i + 1];
    }
    for (i = 0; i < ne; i++) {
        const gf_real *s = d->sigma + 27 * i + 12; /* centroid = Gauss point 4 */
        int pl = 0, g;
        for (g = 0; g < 9; g++) pl += d->plastic[9 * i + g];
        for (c = 0; c < 3; c++) buf[4 * nn + c * ne + i] = (double)s[c];
        buf[4 * nn + 3 * ne + i] = -0.5 * (double)(s[0] + s[1]);
        buf[4 * nn + 4 * ne + i] = pl / 9.0;
    }
    snprintf(name, sizeof name, "fields_%02d.vtk", k);
    f = gfio_open(dir, name);
    if (!f) {
        free(buf);
        return -1;
    }
    snprintf(name, sizeof name, "granflow silo discharge t = %.6g s (SI, tension +)", (double)d->t);
    gfio_vtk_begin(&v, f, name, nn, buf, buf + nn);
    gfio_vtk_cells(&v, ne, 4, m->elem, GFIO_VTK_QUAD);
    gfio_vtk_point_vectors(&v, "velocity_m_s", buf + 2 * nn, buf + 3 * nn);
    gfio_vtk_cell_scalars(&v, "sigma_xx_Pa", buf + 4 * nn);
    gfio_vtk_cell_scalars(&v, "sigma_yy_Pa", buf + 4 * nn + ne);
    gfio_vtk_cell_scalars(&v, "sigma_xy_Pa", buf + 4 * nn + 2 * ne);
    gfio_vtk_cell_scalars(&v, "p_Pa", buf + 4 * nn + 3 * ne);
    gfio_vtk_cell_scalars(&v, "plastic_fraction", buf + 4 * nn + 4 * ne);
    free(buf);
    return gfio_close(f);
}

GFIO_FN void silo_dis_wall_rows(FILE *f, const gf_fem_discharge *d) {
    int w;
    for (w = 0; w < d->nwall; w++) {
        int n = d->wall_node[w];
        gfio_num(f, (double)d->t);
        gfio_csv_num(f, (double)d->mesh->y[n]);
        gfio_csv_num(f, (double)d->mesh->x[n]);
        gfio_csv_num(f, (double)d->wall_sigma_n[w]);
        gfio_csv_num(f, (double)d->wall_sigma_t[w]);
        gfio_csv_num(f, (double)d->wall_vt[w]);
        gfio_csv_str(f, silo_dis_state(d->wall_state[w]));
        fputc('\n', f);
    }
}

GFIO_FN int silo_dis_snapshot(silo_dis_result *r, const gf_fem_discharge *d, FILE *wall_csv,
                              const char *dir, int vtk) {
    int w;
    r->snap_t[r->nsnap] = (double)d->t;
    for (w = 0; w < d->nwall; w++) r->snap_sn[(size_t)r->nsnap * (size_t)d->nwall + (size_t)w] =
        (double)d->wall_sigma_n[w];
    if (wall_csv) silo_dis_wall_rows(wall_csv, d);
    if (dir && vtk && silo_dis_vtk(dir, r->nsnap, d)) return -1;
    r->nsnap++;
    return 0;
}

/* Static filling, settle, discharge to o->t_end. record: keep histories (for --out / plots);
   dir: write the files there (NULL: none). Returns 0, 1 on a computation error (message on
   stderr). */
GFIO_FN int silo_dis_run(const gf_fem_silo_params *geo, const gf_fem_silo_config *mesh_in,
                         const gf_fem_static_params *par,
                         const gf_fem_static_config *scfg, const silo_dis_opts *o, int record,
                         const char *dir, silo_dis_result *r) {
    gf_fem_silo_config mc = *mesh_in;
    gf_fem_mesh m;
    gf_fem_static s;
    gf_fem_discharge d;
    gf_status st;
    FILE *wall_csv = NULL, *probes = NULL, *flow = NULL;
    double t0 = gfio_seconds(), next_snap, qsum = 0, tsum = 0, *vout = NULL;
    int rc = 1, w, nstep, tail, k, total;
    memset(r, 0, sizeof *r);
    silo_dis_geometry(geo, &mc);
    st = gf_fem_mesh_silo_create(geo, &mc, NULL, &m);
    if (st != GF_OK) {
        fprintf(stderr, "error: mesh: %s: %s\n", gf_status_string(st), m.why);
        return 1;
    }
    st = gf_fem_static_create(&m, par, scfg, NULL, &s);
    if (st == GF_OK) st = gf_fem_static_solve(&s);
    if (st != GF_OK) {
        fprintf(stderr, "error: static filling: %s: %s\n", gf_status_string(st), s.why);
        gf_fem_static_destroy(&s);
        gf_fem_mesh_destroy(&m);
        return 1;
    }
    st = gf_fem_discharge_create(&s, &o->par, &o->cfg, NULL, &d);
    if (st != GF_OK) {
        fprintf(stderr, "error: discharge solver: %s: %s\n", gf_status_string(st), d.why);
        gf_fem_static_destroy(&s);
        gf_fem_mesh_destroy(&m);
        return 1;
    }
    r->flow_rule = par->flow_rule;
    r->elements = m.nelems;
    r->dofs = d.ndof;
    r->nwall = d.nwall;
    r->p_tr0 = silo_dis_probe(&d, 0);
    r->p_out0 = silo_dis_probe(&d, 1);
    vout = (double *)calloc((size_t)m.nnodes, sizeof(double)); /* tail sums of |v| */
    if (!vout) {
        fprintf(stderr, "error: out of memory\n");
        goto done;
    }
    r->axis_ratio_min = 1;
    nstep = (int)ceil(o->t_end / (double)d.cfg.dt - 1e-9);
    total = nstep;
    tail = nstep / 10 > 0 ? nstep / 10 : 1;
    if (record) {
        r->caprow = total / (o->probe_every > 0 ? o->probe_every : 1) + 4;
        r->row = (double *)malloc(sizeof(double) * 5 * (size_t)r->caprow);
        r->snap_t = (double *)malloc(sizeof(double) * (size_t)(o->snapshots + 3));
        r->snap_sn = (double *)malloc(sizeof(double) * (size_t)(o->snapshots + 3) * (size_t)(d.nwall + 1));
        r->wall_y = (double *)malloc(sizeof(double) * (size_t)(d.nwall + 1));
        r->wall_tag = (unsigned *)malloc(sizeof(unsigned) * (size_t)(d.nwall + 1));
        if (!r->row || !r->snap_t || !r->snap_sn || !r->wall_y || !r->wall_tag) {
            fprintf(stderr, "error: out of memory\n");
            goto done;
        }
        for (w = 0; w < d.nwall; w++) {
            r->wall_y[w] = (double)m.y[d.wall_node[w]];
            r->wall_tag[w] = m.tag[d.wall_node[w]];
        }
    }
    if (dir) {
        wall_csv = gfio_open(dir, "wall_t.csv");
        probes = gfio_open(dir, "probes.csv");
        flow = gfio_open(dir, "flow.csv");
        if (!wall_csv || !probes || !flow) goto done;
        fprintf(wall_csv, "t_s,y_m,x_m,sigma_n_Pa,sigma_t_Pa,v_t_m_s,state\n");
        fprintf(probes, "t_s,sigma_n_transition_Pa,sigma_n_outlet_Pa\n");
        fprintf(flow, "t_s,outlet_flow_m2_s,top_inflow_m2_s\n");
    }
    r->max_sigma_n = 0;
    for (w = 0; w < d.nwall; w++)
        if ((double)d.wall_sigma_n[w] > r->max_sigma_n) r->max_sigma_n = (double)d.wall_sigma_n[w];
    if (record && silo_dis_snapshot(r, &d, wall_csv, dir, !o->no_vtk)) goto done; /* static */
    st = gf_fem_discharge_run(&d, 0); /* settle with the outlet closed */
    if (st != GF_OK) {
        fprintf(stderr, "error: settling: %s: %s\n", gf_status_string(st), d.why);
        goto done;
    }
    next_snap = o->t_end / o->snapshots;
    for (k = 0; k <= nstep; k++) {
        if (k > 0) {
            double h = o->t_end - (double)d.t;
            if (h > (double)d.cfg.dt) h = (double)d.cfg.dt;
            if (h <= 1e-12 * (double)d.cfg.dt) break;
            st = gf_fem_discharge_step(&d, (gf_real)h);
            if (st != GF_OK) {
                fprintf(stderr, "error: discharge at t = %g s: %s: %s\n", (double)d.t,
                        gf_status_string(st), d.why);
                goto done;
            }
            if (silo_dis_probe(&d, 0) > r->p_tr_max) r->p_tr_max = silo_dis_probe(&d, 0);
            for (w = 0; w < d.nwall; w++)
                if ((double)d.wall_sigma_n[w] > r->max_sigma_n)
                    r->max_sigma_n = (double)d.wall_sigma_n[w];
            if (k > nstep - tail) {
                int n;
                qsum += (double)d.outlet_flow;
                tsum += (double)d.top_flow;
                for (n = 0; n < m.nnodes; n++)
                    if (m.tag[n] & GF_FEM_TAG_OUTLET)
                        vout[n] += sqrt((double)(d.v[2 * n] * d.v[2 * n] + d.v[2 * n + 1] * d.v[2 * n + 1]));
                if (d.max_outlet_speed > 0 &&
                    (double)(d.axis_outlet_speed / d.max_outlet_speed) < r->axis_ratio_min)
                    r->axis_ratio_min = (double)(d.axis_outlet_speed / d.max_outlet_speed);
            }
        }
        if (record && (k % o->probe_every == 0 || k == nstep) && r->nrow < r->caprow) {
            double *row = r->row + 5 * r->nrow++;
            row[0] = (double)d.t;
            row[1] = silo_dis_probe(&d, 0);
            row[2] = silo_dis_probe(&d, 1);
            row[3] = (double)d.outlet_flow;
            row[4] = (double)d.top_flow;
            if (probes) {
                gfio_csv_row(probes, 3, row);
                gfio_num(flow, row[0]);
                gfio_csv_num(flow, row[3]);
                gfio_csv_num(flow, row[4]);
                fputc('\n', flow);
            }
        }
        if (record && k > 0 && (double)d.t >= next_snap - 1e-9 && r->nsnap < o->snapshots + 2) {
            if (silo_dis_snapshot(r, &d, wall_csv, dir, !o->no_vtk)) goto done;
            next_snap += o->t_end / o->snapshots;
        }
    }
    r->steps = d.steps;
    r->iterations = d.iterations;
    r->factorizations = d.factorizations;
    r->cutbacks = d.cutbacks;
    r->passes = d.contact_passes;
    r->plastic = d.plastic_points;
    r->unsettled = d.unsettled_steps;
    r->outlet_flow = qsum / tail;
    r->top_flow = tsum / tail;
    for (w = 0; w < m.nnodes; w++) {
        if (!(m.tag[w] & GF_FEM_TAG_OUTLET)) continue;
        if (m.tag[w] & GF_FEM_TAG_AXIS)
            r->v_axis = vout[w] / tail;
        else if (vout[w] / tail > r->v_other)
            r->v_other = vout[w] / tail;
    }
    r->p_tr = silo_dis_probe(&d, 0);
    r->p_out = silo_dis_probe(&d, 1);
    if (d.probe_nodes[0] == 0) r->p_tr_max = (double)NAN;
    r->residual = (double)d.residual;
    rc = 0;
done:
    free(vout);
    r->seconds = gfio_seconds() - t0;
    if (wall_csv && gfio_close(wall_csv)) rc = 1;
    if (probes && gfio_close(probes)) rc = 1;
    if (flow && gfio_close(flow)) rc = 1;
    if (dir && (!wall_csv || !probes || !flow)) rc = 1;
    gf_fem_discharge_destroy(&d);
    gf_fem_static_destroy(&s);
    gf_fem_mesh_destroy(&m);
    return rc;
}

GFIO_FN void silo_dis_header(FILE *f) {
    fprintf(f, "elements,dofs,steps,newton_iterations,max_wall_sigma_n_Pa,outlet_flow_m2_s,seconds,"
               "factorizations,cutbacks,contact_passes,top_inflow_m2_s,sigma_n_transition_Pa,"
               "sigma_n_outlet_Pa,sigma_n_transition_static_Pa,sigma_n_outlet_static_Pa,"
               "plastic_points,residual,unsettled_steps,sigma_n_transition_max_Pa,"
               "transition_max_over_static,outlet_axis_speed_m_s,outlet_other_max_speed_m_s,"
               "min_axis_over_max_outlet_speed,flow_rule\n");
}

GFIO_FN void silo_dis_line(FILE *f, const silo_dis_result *r) {
    fprintf(f, "%d,%d,%d,%d,", r->elements, r->dofs, r->steps, r->iterations);
    gfio_num(f, r->max_sigma_n);
    gfio_csv_num(f, r->outlet_flow);
    gfio_csv_num(f, r->seconds);
    fprintf(f, ",%d,%d,%d", r->factorizations, r->cutbacks, r->passes);
    gfio_csv_num(f, r->top_flow);
    gfio_csv_num(f, r->p_tr);
    gfio_csv_num(f, r->p_out);
    gfio_csv_num(f, r->p_tr0);
    gfio_csv_num(f, r->p_out0);
    fprintf(f, ",%d", r->plastic);
    gfio_csv_num(f, r->residual);
    fprintf(f, ",%d", r->unsettled);
    gfio_csv_num(f, r->p_tr_max);
    gfio_csv_num(f, r->p_tr0 > 0 ? r->p_tr_max / r->p_tr0 : (double)NAN);
    gfio_csv_num(f, r->v_axis);
    gfio_csv_num(f, r->v_other);
    gfio_csv_num(f, r->axis_ratio_min);
    gfio_csv_str(f, silo_dis_rule_name(r->flow_rule));
    fputc('\n', f);
}

/* Panel: wall pressure (kPa) vs height at the snapshot times (Figs 5.9-5.11). Every curve is
   labelled: the static start black and dashed, the times after the opening in the colours of
   gfio_color_ramp from the first to the last, each with a legend entry when there are at most
   SILO_DIS_LEGEND_MAX of them, else (--snapshots N above that) with a time colour bar. */
#define SILO_DIS_LEGEND_MAX 16
GFIO_FN void silo_dis_panel_wall(gfio_svg *g, double left, double top, double w, double h,
                                 const silo_dis_result *r, const char *title) {
    double pmax = 1e-9, ymax = 0, *x = (double *)malloc(sizeof(double) * (size_t)(r->nwall + 1));
    int k, i, legend = r->nsnap - 1 <= SILO_DIS_LEGEND_MAX;
    char lab[64], col[8];
    if (!x) return;
    for (k = 0; k < r->nsnap; k++)
        for (i = 0; i < r->nwall; i++) {
            double v = r->snap_sn[(size_t)k * (size_t)r->nwall + (size_t)i] / 1000;
            if (v > pmax) pmax = v;
        }
    for (i = 0; i < r->nwall; i++) {
        if (r->wall_y[i] > ymax) ymax = r->wall_y[i];
        if (r->en_fill && r->en_fill[i] / 1000 > pmax) pmax = r->en_fill[i] / 1000;
        if (r->en_dis && r->en_dis[i] / 1000 > pmax) pmax = r->en_dis[i] / 1000;
    }
    gfio_svg_axes(g, left, top, w, h, 0, pmax * 1.05, 0, ymax, 0, title,
                  "normal wall pressure (kPa)", "height y (m)");
    for (k = 0; k < 2 && r->en_fill && r->en_dis; k++) { /* EN 1991-4 beside the model */
        for (i = 0; i < r->nwall; i++) x[i] = (k ? r->en_dis[i] : r->en_fill[i]) / 1000;
        gfio_svg_polyline(g, r->nwall, x, r->wall_y, k ? "#7f7f7f" : "#d62728", 2.5, k);
        gfio_svg_legend(g, k ? "EN 1991-4 discharge" : "EN 1991-4 filling",
                        k ? "#7f7f7f" : "#d62728", k);
    }
    for (k = 0; k < r->nsnap; k++) {
        for (i = 0; i < r->nwall; i++) x[i] = r->snap_sn[(size_t)k * (size_t)r->nwall + (size_t)i] / 1000;
        if (k == 0)
            snprintf(col, sizeof col, "#000000");
        else
            gfio_color_ramp(r->nsnap > 2 ? (k - 1.0) / (r->nsnap - 2.0) : 1.0, col);
        gfio_svg_polyline(g, r->nwall, x, r->wall_y, col, k == 0 ? 2 : 1.3, k == 0);
        if (k == 0 || legend) {
            snprintf(lab, sizeof lab, k == 0 ? "static (t = %.3g s)" : "t = %.3g s", r->snap_t[k]);
            gfio_svg_legend(g, lab, col, k == 0);
        }
    }
    if (!legend) gfio_svg_colorbar(g, r->snap_t[1], r->snap_t[r->nsnap - 1], "t (s)");
    free(x);
}

/* Panel: probe pressures vs time (Figs 5.12-5.13). which = 1 transition, 2 outlet. */
GFIO_FN void silo_dis_panel_probe(gfio_svg *g, double left, double top, double w, double h,
                                  const silo_dis_result *const *r, const char *const *labels,
                                  int nres, int which, const char *title) {
    double pmax = 1e-9, tmin = 0, tmax = 1e-9, *x, *y;
    int k, i, cap = 0;
    for (k = 0; k < nres; k++) {
        if (r[k]->nrow > cap) cap = r[k]->nrow;
        for (i = 0; i < r[k]->nrow; i++) {
            double v = r[k]->row[5 * i + which] / 1000;
            if (v > pmax) pmax = v;
            if (r[k]->row[5 * i] > tmax) tmax = r[k]->row[5 * i];
            if (r[k]->row[5 * i] < tmin) tmin = r[k]->row[5 * i];
        }
    }
    x = (double *)malloc(sizeof(double) * (size_t)(cap + 1));
    y = (double *)malloc(sizeof(double) * (size_t)(cap + 1));
    if (!x || !y) {
        free(x);
        free(y);
        return;
    }
    gfio_svg_axes(g, left, top, w, h, tmin, tmax, 0, pmax * 1.05, 0, title, "time t (s)",
                  "normal wall pressure (kPa)");
    for (k = 0; k < nres; k++) {
        for (i = 0; i < r[k]->nrow; i++) {
            x[i] = r[k]->row[5 * i];
            y[i] = r[k]->row[5 * i + which] / 1000;
        }
        gfio_svg_polyline(g, r[k]->nrow, x, y, gfio_color(k), 1.5, 0);
        gfio_svg_legend(g, labels[k], gfio_color(k), 0);
    }
    free(x);
    free(y);
}

/* wall_pressure_t.svg and probes.svg of one run. */
GFIO_FN int silo_dis_svgs(const char *dir, const silo_dis_result *r, const char *what) {
    gfio_svg g;
    FILE *f = gfio_open(dir, "wall_pressure_t.svg");
    const silo_dis_result *one[1];
    const char *lab[1];
    char title[160];
    if (!f) return -1;
    gfio_svg_open(&g, f, 640, 720);
    snprintf(title, sizeof title, "wall pressure during discharge, %s", what);
    silo_dis_panel_wall(&g, 0, 0, 640, 720, r, title);
    gfio_svg_close(&g);
    if (gfio_close(f)) return -1;
    f = gfio_open(dir, "probes.svg");
    if (!f) return -1;
    one[0] = r;
    lab[0] = what;
    gfio_svg_open(&g, f, 1100, 420);
    silo_dis_panel_probe(&g, 0, 0, 550, 420, one, lab, 1, 1, "hopper wall below the transition");
    silo_dis_panel_probe(&g, 550, 0, 550, 420, one, lab, 1, 2, "hopper wall near the outlet");
    gfio_svg_close(&g);
    return gfio_close(f);
}

#endif /* SILO_DISCHARGE_H */
