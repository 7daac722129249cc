/* silo_study.c - the wall-friction study of thesis sec. 5.7: silo discharge for mu_w = 0.1, 0.25
   and 0.4 (Figs 5.9-5.13), the wall-pressure evolution of the three side by side and the probe
   histories (hopper wall below the transition, near the outlet) overlaid.

   build/silo_study [--full] [--nx N --t-end S --dt S --flow-rule R --geometry G] [--out DIR]

   Default (no flags, for `make demo`, a few seconds): a coarse scene, the docs/design.md sec. 6
   prototype silo (b = 1 m, 6 m bin, 30 deg hopper, outlet half-width 0.25 m) with 4 elements
   across and 0.5 s of discharge. --full: the thesis silo of Fig. 5.8 (b = 2 m, 8 m bin,
   8 x 40 bin elements, hopper rows by the discharge rule) for 2 s (minutes).
   Prints a CSV header and one line per mu_w; --out DIR writes study.csv, probes_mu_*.csv,
   study_wall_pressure.svg (three panels) and study_probes.svg.

   Compile: cc -O2 -I. examples/silo_study.c -o build/silo_study -lm */
#define GRANFLOW_IMPLEMENTATION
#include "granflow_fem.h"
#include "gf_io.h"
#include "silo_discharge.h"

static void usage(FILE *f) {
    fprintf(f,
            "usage: silo_study [--full] [options] [--out DIR]\n"
            "  Silo discharge for mu_w = 0.1, 0.25, 0.4 (thesis sec. 5.7, Figs 5.9-5.13).\n"
            "  --full          the thesis silo (b 2 m, bin 8 m, nx 8, ny 40, t-end 2 s); default\n"
            "                  a coarse scene (b 1 m, bin 6 m, nx 4, ny 12, t-end 0.5 s)\n"
            "  --nx N          elements across (bin rows 3 nx (coarse) or 5 nx (full))\n"
            "  --t-end S       discharge time after the opening s (> 0)\n"
            "  --dt S          time step s, (0, 1] (default 1e-3)\n"
            "  --ramp S        outlet force ramp s (default 0.2)\n"
            "  --flow-rule R   double-shearing (the thesis, default) | coaxial (see\n"
            "                  build/silo --help)\n"
            "  --geometry G    plane (default) | axisymmetric (a circular silo over a cone, b\n"
            "                  the radius; flows per radian, m^3/(s rad); conical the same;\n"
            "                  EN 1991-4's circular curves on the wall panels)\n"
            "  --out DIR       study.csv, probes_mu_*.csv, study_wall_pressure.svg,\n"
            "                  study_probes.svg\n"
            "  --help          this text\n"
            "stdout: a CSV header and one line per mu_w:\n"
            "  mu_w,elements,dofs,steps,newton_iterations,max_wall_sigma_n_Pa,outlet_flow_m2_s,\n"
            "  seconds,sigma_n_transition_Pa,sigma_n_outlet_Pa,sigma_n_transition_static_Pa,\n"
            "  sigma_n_outlet_static_Pa,transition_max_over_static\n"
            "  (flows: half silo, mean over the last 10%% of the steps; probes at t-end)\n");
}

int main(int argc, char **argv) {
    static const double mus[3] = {0.1, 0.25, 0.4};
    static const char *const rules[] = {"double-shearing", "coaxial", NULL};
    gf_fem_silo_params geo = gf_fem_silo_params_defaults();
    gf_fem_silo_config mesh;
    gf_fem_static_params par = gf_fem_static_params_defaults();
    gf_fem_static_config scfg;
    silo_dis_opts o;
    silo_dis_result res[3];
    const silo_dis_result *rp[3];
    const char *labels[3] = {"mu_w = 0.1", "mu_w = 0.25", "mu_w = 0.4"};
    const char *out = NULL;
    double *enb[3] = {NULL, NULL, NULL}; /* circular silo: EN 1991-4's curves on the wall panels */
    int i, r, k, full = 0, nx = 0, rule = 0, axi = 0;
    double t_end = 0, v, dt = 1e-3, ramp = 0.2;
    FILE *f;
    for (i = 1; i < argc; i++) {
        if (gfio_is(argv[i], "--help") || gfio_is(argv[i], "-h")) {
            usage(stdout);
            return 0;
        }
        if (gfio_is(argv[i], "--full")) {
            full = 1;
            continue;
        }
        if ((r = gfio_arg_int(argc, argv, &i, "--nx", 1, 200, &nx)) != 0) {
            if (r < 0) return 2;
            continue;
        }
        if ((r = gfio_arg_double(argc, argv, &i, "--t-end", 0, 1, 1e4, 0, &v)) != 0) {
            if (r < 0) return 2;
            t_end = v;
            continue;
        }
        if ((r = gfio_arg_double(argc, argv, &i, "--dt", 0, 1, 1, 0, &v)) != 0) {
            if (r < 0) return 2;
            dt = v;
            continue;
        }
        if ((r = gfio_arg_double(argc, argv, &i, "--ramp", 0, 0, 1e4, 0, &v)) != 0) {
            if (r < 0) return 2;
            ramp = v;
            continue;
        }
        if ((r = gfio_arg_choice(argc, argv, &i, "--flow-rule", rules, &rule)) != 0) {
            if (r < 0) return 2;
            continue;
        }
        if ((r = gfio_arg_string(argc, argv, &i, "--out", &out)) != 0) {
            if (r < 0) return 2;
            continue;
        }
        if ((r = gfio_arg_geometry(argc, argv, &i, &axi)) != 0) {
            if (r < 0) return 2;
            continue;
        }
        fprintf(stderr, "error: unknown argument '%s' (see --help)\n", argv[i]);
        return 2;
    }
    memset(&scfg, 0, sizeof scfg);
    memset(&mesh, 0, sizeof mesh);
    par.flow_rule = rule ? GF_FEM_FLOW_COAXIAL : GF_FEM_FLOW_DOUBLE_SHEARING;
    par.geometry = axi ? GF_GEOMETRY_AXISYMMETRIC : GF_GEOMETRY_PLANE;
    if (!full) {
        geo.half_width = 1;
        geo.bin_height = 6;
        mesh.nx = nx ? nx : 4;
        mesh.ny = 3 * mesh.nx;
    } else {
        mesh.nx = nx ? nx : 8;
        mesh.ny = 5 * mesh.nx;
    }
    silo_dis_defaults(&o);
    o.on = 1;
    o.t_end = t_end > 0 ? t_end : full ? 2.0 : 0.5;
    o.cfg.dt = (gf_real)dt;
    o.par.ramp_time = (gf_real)ramp;
    o.snapshots = 8;
    o.no_vtk = 1;
    o.probe_every = 1;
    printf("mu_w,elements,dofs,steps,newton_iterations,max_wall_sigma_n_Pa,outlet_flow_m2_s,"
           "seconds,sigma_n_transition_Pa,sigma_n_outlet_Pa,sigma_n_transition_static_Pa,"
           "sigma_n_outlet_static_Pa,transition_max_over_static\n");
    for (k = 0; k < 3; k++) {
        double pmax = 0;
        int j;
        par.mu_w = (gf_real)mus[k];
        if (silo_dis_run(&geo, &mesh, &par, &scfg, &o, 1, NULL, &res[k])) {
            for (j = 0; j < k; j++) {
                silo_dis_free(&res[j]);
                free(enb[j]);
            }
            silo_dis_free(&res[k]);
            return 1;
        }
        for (j = 0; j < res[k].nrow; j++)
            if (res[k].row[5 * j] > 0 && res[k].row[5 * j + 1] > pmax) pmax = res[k].row[5 * j + 1];
        if (axi && res[k].nwall > 0) { /* the circular silo (d_c = 2R, conical hopper) */
            gf_en1991 en;
            double top = 0;
            if (silo_dis_en(&geo, &par, 0, &en) == 0 &&
                (enb[k] = (double *)malloc(2 * (size_t)res[k].nwall * sizeof(double))) != NULL) {
                for (j = 0; j < res[k].nwall; j++)
                    if (res[k].wall_y[j] > top) top = res[k].wall_y[j];
                for (j = 0; j < res[k].nwall; j++)
                    silo_dis_en_at(&en, res[k].wall_y[j], top, top - (double)geo.bin_height,
                                   &enb[k][j], &enb[k][res[k].nwall + j]);
                res[k].en_fill = enb[k];
                res[k].en_dis = enb[k] + res[k].nwall;
            }
        }
        gfio_num(stdout, mus[k]);
        printf(",%d,%d,%d,%d", res[k].elements, res[k].dofs, res[k].steps, res[k].iterations);
        gfio_csv_num(stdout, res[k].max_sigma_n);
        gfio_csv_num(stdout, res[k].outlet_flow);
        gfio_csv_num(stdout, res[k].seconds);
        gfio_csv_num(stdout, res[k].p_tr);
        gfio_csv_num(stdout, res[k].p_out);
        gfio_csv_num(stdout, res[k].p_tr0);
        gfio_csv_num(stdout, res[k].p_out0);
        gfio_csv_num(stdout, res[k].p_tr0 > 0 ? pmax / res[k].p_tr0 : (double)NAN);
        printf("\n");
        fflush(stdout);
        rp[k] = &res[k];
    }
    r = 0;
    if (out) {
        char name[64];
        gfio_svg g;
        for (k = 0; k < 3 && !r; k++) {
            int j;
            snprintf(name, sizeof name, "probes_mu_%.2f.csv", mus[k]);
            f = gfio_open(out, name);
            if (!f) {
                r = 1;
                break;
            }
            fprintf(f, "t_s,sigma_n_transition_Pa,sigma_n_outlet_Pa\n");
            for (j = 0; j < res[k].nrow; j++) gfio_csv_row(f, 3, res[k].row + 5 * j);
            if (gfio_close(f)) r = 1;
        }
        f = r ? NULL : gfio_open(out, "study_wall_pressure.svg");
        if (f) {
            gfio_svg_open(&g, f, 1500, 720);
            for (k = 0; k < 3; k++) {
                char title[96];
                snprintf(title, sizeof title, "wall pressure, %smu_w = %g (Fig. 5.%d)",
                         axi ? "circular silo, " : "", mus[k], 9 + k);
                silo_dis_panel_wall(&g, 500.0 * k, 0, 500, 720, &res[k], title);
            }
            gfio_svg_close(&g);
            if (gfio_close(f)) r = 1;
        } else
            r = 1;
        f = r ? NULL : gfio_open(out, "study_probes.svg");
        if (f) {
            gfio_svg_open(&g, f, 1100, 420);
            silo_dis_panel_probe(&g, 0, 0, 550, 420, rp, labels, 3, 1,
                                 "hopper wall below the transition (Fig. 5.12)");
            silo_dis_panel_probe(&g, 550, 0, 550, 420, rp, labels, 3, 2,
                                 "hopper wall near the outlet (Fig. 5.13)");
            gfio_svg_close(&g);
            if (gfio_close(f)) r = 1;
        } else
            r = 1;
        if (!r) fprintf(stderr, "wrote %s/probes_mu_*.csv, study_wall_pressure.svg, study_probes.svg\n", out);
    }
    for (k = 0; k < 3; k++) {
        silo_dis_free(&res[k]);
        free(enb[k]);
    }
    return r;
}
