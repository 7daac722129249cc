/* granflow_fem.h - v0.2.0 - public domain / MIT - finite elements for silo filling and discharge

   Finite elements of thesis ch. 5: 4-node quadrilaterals for the static (filling) and dynamic
   (discharge) states of a silo with Coulomb wall friction and the viscous elasto-plastic
   double-shearing model, with its own dense, banded and skyline storage and solvers. Three
   sections: LINEAR ALGEBRA, ELEMENTS AND STATIC SILO, DISCHARGE, each with its manual at its
   declarations. Includes granflow.h. The design behind it: docs/design.md sec. 6; the
   discharge's variants and measurements: docs/discharge.md.

   DO THIS
   -------
     #define GRANFLOW_IMPLEMENTATION      in exactly ONE C or C++ file, before the include
     #include "granflow_fem.h"           (it includes granflow.h itself)
   Every other file includes it without the define. Compile: cc file.c -lm

   EXAMPLE (examples/quick_silo.c: make test compiles and runs it and checks this copy)
   -------
     // quick_silo.c - the static (filling) state of the thesis silo by finite elements
     // (granflow_fem.h): a 2 m half-width, 8 m bin on a 30 deg hopper, Table 5.2 material.
     // Build: cc examples/quick_silo.c -I. -lm      Run: build/quick_silo  (no options)
     // Prints a CSV header and one line: the mesh, the solver's work, the largest wall pressure.
     #define GRANFLOW_IMPLEMENTATION
     #include "granflow_fem.h"
     #include <stdio.h>
     #include <string.h>

     int main(int argc, char **argv) {
         gf_fem_silo_params geo = gf_fem_silo_params_defaults(); // b 2 m, bin 8 m, hopper 30 deg
         gf_fem_static_params par = gf_fem_static_params_defaults(); // Table 5.2, mu_w 0.25
         gf_fem_mesh mesh;
         gf_fem_static s;
         gf_real pmax = GF_R(0.0);
         int w;
         if (argc > 1) { // no options: --help says so, anything else is an error
             int help = argc == 2 && strcmp(argv[1], "--help") == 0;
             fprintf(help ? stdout : stderr, "usage: %s  (no options: the thesis silo)\n", argv[0]);
             return help ? 0 : 2;
         }

         if (gf_fem_mesh_silo_create(&geo, NULL, NULL, &mesh) != GF_OK) { // NULL: 8 x 40 Q4 in the bin
             fprintf(stderr, "gf_fem_mesh_silo_create: %s\n", mesh.why);
             return 1;
         }
         if (gf_fem_static_create(&mesh, &par, NULL, NULL, &s) != GF_OK || // NULL config: defaults
             gf_fem_static_solve(&s) != GF_OK) {
             fprintf(stderr, "static silo: %s\n", s.why);
             gf_fem_static_destroy(&s);
             gf_fem_mesh_destroy(&mesh);
             return 1;
         }
         for (w = 0; w < s.nwall; w++) // the wall pressure, from the outlet up
             if (s.wall_sigma_n[w] > pmax) pmax = s.wall_sigma_n[w];

         printf("elements,dofs,iterations,plastic_points,max_wall_sigma_n_Pa,residual,"
                "weight_N_per_m\n");
         printf("%d,%d,%d,%d,%.17g,%.17g,%.17g\n", mesh.nelems, s.ndof, s.iterations,
                s.plastic_points, (double)pmax, (double)s.residual, (double)s.weight);
         gf_fem_static_destroy(&s);
         gf_fem_mesh_destroy(&mesh);
         return 0;
     }

   OPTIONS
   -------
   Compile-time: those of granflow.h (GRANFLOW_REAL_FLOAT and GRANFLOW_STATIC in every TU; libm
   and allocator overrides where the implementation is).
   Config fields (zero = the default; a NULL config pointer = every default; the table next to
   each struct says more):
     gf_fem_matrix_config    storage GF_FEM_SKYLINE; pivot_tol 100 eps relative to max|A| (< 0:
                             only exact zeros fail)
     gf_fem_rcm_config       dofs_per_node 1; always_rcm 0 (the input numbering is kept when its
                             profile is not larger)
     gf_fem_silo_config      nx 8; ny 40; nh 0 = hopper rows as tall as the bin rows; grade_x
                             0 = 1 (uniform)
     gf_fem_static_config    storage GF_FEM_BANDED; rcm 0; node_order NULL (natural);
                             load_steps 1 elastic, 10 elastic-plastic; max_iter 50 Newton,
                             2000 modified; rtol 1e-10 (float 1e-3); max_passes 20;
                             substeps 8; yield_tol 1e-9 (float 1e-4); anderson 5;
                             solver GF_FEM_SOLVER_NEWTON; ds_update GF_FEM_DS_IMPLICIT;
                             monitor NULL; start GF_FEM_START_EXTRAPOLATED
     gf_fem_discharge_config storage = the static solver's; dt 1e-3 s; dt_min dt/1024;
                             max_iter 50 Newton, 300 modified; rtol 1e-6 (float 3.45e-3);
                             vtol 1e-6 (float 1e-4); vabs 1e-12 m/s (float 1.19e-5);
                             anderson 5; max_passes 10; friction GF_FEM_FRICTION_EXACT;
                             smooth_v 1e-3 m/s; convective on; mc_in_matrix on; bbar on;
                             yield_tol 1e-9 (float 1e-4); noskip 0; clock NULL (no timing);
                             solver GF_FEM_SOLVER_NEWTON (the circular double-shearing
                             discharge under FROZEN runs MODIFIED); ds_update
                             GF_FEM_DS_FROZEN; monitor NULL
   The descriptions of a matrix (gf_fem_matrix_params: pattern or n and bandwidth, symmetric)
   and of a graph (gf_fem_rcm_params) have no defaults. Physical parameters have no defaults:
   gf_fem_silo_params_defaults(),
   gf_fem_static_params_defaults() (Table 5.2) and gf_fem_discharge_params_defaults() (sec.
   5.7) fill the thesis scene, and a zero field means zero (mu_w = 0 is a frictionless wall).

   CONVENTIONS
   -----------
   Those of granflow.h (SI units, tension positive, Voigt (xx, yy, xy) with engineering shear
   (5.46)). Silo: x horizontal from the axis of symmetry, y vertical up, a bin of half-width b
   above a symmetric hopper; the mesh covers the half x >= 0. Element DOF order (5.41)
   (u1x, u1y, ..., u4y), nodes counter-clockwise; Gauss point gp = 3 j + i, gp 4 the centroid.
   Wall pressures are reported compression positive (sigma_n = -R_n / L), unlike the kit's
   stresses. The details: the ELEMENTS AND STATIC SILO manual.

   THREAD SAFETY
   -------------
   No static or global data is written. Different solver, matrix and mesh objects may be used
   from different threads at once; one object must not be used by two threads at once (a mesh
   may be shared read-only by several solvers).

   LIMITS
   ------
   - Plane strain only; a fixed (Eulerian) mesh with no density evolution: the top inflow of
     the discharge is not forced to equal the outflow (reported, not hidden).
   - Under the thesis's double-shearing flow rule (the default) the plastic discharge does not
     converge in dt and its steady wall pressure is not mesh-converged, and the static fill with
     dilatancy nu > 0 does not converge; the coaxial rule (flow_rule = GF_FEM_FLOW_COAXIAL)
     does, and is a different constitutive model (docs/discharge.md sec. 3).
   - The discharge uses a mean-dilatation (B-bar) strain rate by default: the plain Q4 of
     thesis sec. 5.5 locks on the isochoric plastic flow (docs/discharge.md sec. 2).
   - The slow plastic flow of the non-dilatant material does not converge under mesh
     refinement: its rate problem is not elliptic (localisation) at every plastic state; in the
     wedge with a feeder (gf_fem_mesh_wedge) the wall pressure does not tend to the radial
     field as the mesh refines (docs/wedge.md).
   - The skyline LU does not pivot: fine for the elastic K and for A while M/dt + C dominates,
     not for the indefinite double-shearing tangent (GF_ESINGULAR, never NaN). Large meshes:
     export the matrix to a sparse direct solver (gf_fem_matrix_triplets / _csr).
   - Float builds reach float tolerances (the defaults above say which).

   EQUATION INDEX (thesis equation -> function; deviations from the thesis noted)
   --------------
     (3.10)        gf_mc_return_dilatant (granflow.h) via gf_fem_stress_update and
                   gf__fem_dis_element: the COAXIAL rule's dilatant flow direction
     (3.52)        gf_fem_stress_update      (elastic predictor with D; sec. 3.3: double-shearing
                                              H, drift correction gf_mc_return);
                   gf_fem_stress_return: the same predictor, then the implicit return
                   (gf_ds_return / gf_mc_return_tangent, granflow.h) and its consistent
                   tangent dsig/ddeps for Newton
     (4.47)        gf_fem_rsf_stress         (the radial stress field in the mesh frame, from
                                              gf_rsf_polar_stress; gf_fem_wedge_rsf_load; the
                                              cone's with its hoop stress:
                                              gf_fem_rsf_stress_axi)
     (4.48)        gf_fem_rsf_stress
     (4.49)        gf_fem_rsf_stress
     (4.72)        gf_fem_wedge_rsf_feeder   (the double-shearing radial flow h(theta) of the
                                              feeder, gf_rsf_velocity_h; COAXIAL: h'/h = -2 tan
                                              2 psi_bar, docs/wedge.md)
     (5.2)         gf__fem_dis_element       (tau: the Jaumann and convective stress terms,
                                              gf_stress_spin and the nodal gradient of sigma_s^n)
     (5.3)         gf__fem_dis_element       (viscous stress Gv d, Gv = mu diag(2, 2, 1): the
                                              thesis does not print Gv)
     (5.4)         gf__fem_dis_element, gf__fem_dis_accept (sigma_ring_s = H d where plastic,
                                              frozen per step, or D d; loading test
                                              gf_ds_loading, H from gf_ds_tangent)
     (5.5)         gf__fem_static_matrix     (Coulomb wall friction: slip rows
                                              row_t - s mu_w row_n), gf__fem_static_contact
                                              (stick/slip/tension states)
     (5.6)         gf__fem_static_contact, gf__fem_dis_contact (friction during filling and
                                              flow, stick/slip/open)
     (5.7)         gf_fem_node_frames        (no penetration, un = 0; at a feeder outlet un
                                              prescribed: gf__fem_dis_feeder)
     (5.10)        gf__fem_dis_element       (as (5.4))
     (5.12)        gf_fem_node_frames        (axis u_x = 0)
     (5.13)        gf_fem_node_frames, gf__fem_static_loads (closed outlet u_y = 0, a
                                              frictionless floor; top traction)
     (5.14)        gf__fem_static_matrix, gf__fem_dis_contact (the Coulomb inequality; the
                                              smoothed sign of friction = SMOOTH:
                                              gf__fem_dis_residual)
     (5.18)        gf__fem_dis_newton        (the unknowns: nodal velocities a)
     (5.22)        gf_fem_node_frames, gf_fem_wall_tangent, gf_fem_q4_rotate (rotated test
                                              functions at the wall)
     (5.25)        gf__fem_dis_element       (the Galerkin equations of the interior nodes)
     (5.26)        gf__fem_dis_element, gf_fem_q4_rotate (those of the wall nodes, in the
                                              rotated frame (5.22))
     (5.27)        gf__fem_dis_element       (M da/dt + Mc a + r = p)
     (5.31)        gf__fem_dis_matrix        (consistent mass M)
     (5.32)        gf__fem_dis_matrix        (convective mass Mc)
     (5.33)        gf_fem_q4_internal_force  (r = int B^T sigma)
     (5.34)        gf_fem_q4_body_force      (p = int phi^T X)
     (5.35)        gf__fem_dis_residual      (backward Euler)
     (5.36)        gf__fem_dis_element       (the stress update; COAXIAL: elastic trial and the
                                              implicit return, gf_fem_stress_update);
                   axisymmetric: gf__fem_dis_element_axi, gf_fem_stress_update_axi (the
                   trial on (rr, zz, rz, tt), the returns on three principal stresses)
     (5.37)        gf__fem_dis_matrix        (A = M/dt + Mc^n + C + dt K with the ELASTIC D in K:
                                              H is indefinite, docs/design.md sec. 6)
     (5.38)        gf_fem_q4_shape           (shape functions, sec. 5.5)
     (5.39)        gf_fem_q4_shape
     (5.41)        gf_fem_q4_b, gf_fem_q4_stiffness (element DOF order)
     (5.46)        gf_fem_q4_b, gf_fem_q4_strains (B with engineering shear); the discharge's
                   mean-dilatation d = Bbar v (a deviation): gf__fem_dis_element,
                   gf__fem_dis_bbar_matrix; axisymmetric (not in the thesis): the hoop row
                   N_a / r, gf_fem_q4_axi_b, gf_fem_q4_axi_strains
     (5.47)        gf_fem_q4_jacobian        (Jacobian)
     (5.48)        gf_fem_q4_jacobian        (inverse, global derivatives)
     (5.49)        gf_fem_q4_jacobian, gf_fem_mesh_check (det J > 0 at corners and Gauss points)
     (5.50)        gf_fem_gauss3             (3x3 Gauss, Table 5.1)
     (5.51)        gf__fem_dis_matrix        (element mass)
     (5.52)        gf__fem_dis_matrix        (element convective mass)
     (5.53)        gf_fem_q4_stiffness       (K = int B^T C B, any C, also non-symmetric H;
                                              gf_fem_q4_stiffness_gp: one C per Gauss point);
                   axisymmetric, the integrals with the factor r: gf_fem_q4_axi_stiffness
     (5.54)        gf_fem_q4_internal_force, gf_fem_q4_axi_internal_force
     (5.55)        gf_fem_q4_body_force, gf_fem_q4_axi_body_force
     (5.57)        gf_fem_edge_load          (consistent edge loads of a linear traction)
     (5.58)        gf_fem_edge_load
     (5.59)        gf_fem_edge_load
     (5.60)        gf_fem_edge_load, gf_fem_edge_load_axi, gf_fem_wedge_rsf_load (the
                                              radial field's traction on the wedge's top and
                                              outlet edges)
     (5.61)        gf__fem_dis_residual      (Psi)
     (5.62)        gf__fem_dis_newton        (full Newton, gf__fem_dis_jacobian_element and a
                                              line search; or modified Newton-Raphson, A kept
                                              for the step,
                                              Anderson acceleration; linear systems by
                                              gf_fem_matrix_factor / gf_fem_matrix_solve)
     (5.63)        gf_fem_static_solve, gf__fem_dis_newton (static: full Newton, A = K^(n+1)
                                              the consistent tangent of the returns
                                              (gf_fem_q4_stiffness_gp), line search; solver
                                              MODIFIED: A = the elastic K; convergence on
                                              the force residual ||r - p||_inf <= rtol ||p||_inf
                                              instead of ||da||/||a||, which passes while the
                                              residual is still large; discharge: both)

   HISTORY
   -------
     0.1.0  first release: linear algebra, elements and static silo, discharge.
     0.2.0  one API shape (see granflow.h 0.2.0): physics/description params + numerics
            config (NULL = every default) in every constructor, every workspace_size fills
            why, every init takes any buffer alignment (before: 8 bytes or GF_EINVAL), typed
            enums in typed fields: gf_fem_flow_rule (params.flow_rule), gf_fem_storage
            (cfg.storage, matrix.storage), gf_fem_friction (cfg.friction), gf_fem_wall_state
            (the values of wall_state[]), bits gf_fem_tag (unsigned tag[]), gf_fem_noskip
            (unsigned cfg.noskip); the silo mesh's nx, ny: zero = the default 8, 40.
            renamed: gf_fem_matrix_desc -> gf_fem_matrix_params {pattern, n, bandwidth,
            symmetric} + gf_fem_matrix_config {storage, pivot_tol}
            renamed: gf_fem_rcm_desc -> gf_fem_rcm_params {nverts, nel, npe, conn} +
            gf_fem_rcm_config {dofs_per_node, always_rcm}
            renamed: gf_fem_rcm_desc.keep_better (ignored) -> removed
            renamed: gf_fem_silo_geometry -> gf_fem_silo_params {half_width, bin_height,
            hopper_angle, outlet_half_width} + gf_fem_silo_config {nx, ny, nh, grade_x}
            renamed: gf_fem_silo_geometry_defaults -> gf_fem_silo_params_defaults
            renamed: gf_fem_pattern_workspace_size(n, bytes) -> (n, bytes, why)
            renamed: gf_fem_matrix_workspace_size/_init/_create(desc, ...) -> (par, cfg, ...)
            renamed: gf_fem_rcm_workspace_size/gf_fem_rcm/_alloc/_profile(d, ...) -> (par, cfg, ...)
            renamed: gf_fem_mesh_silo_workspace_size/_init/_create(g, ...) -> (par, cfg, ...)
     (next) axisymmetric Q4 (gf_fem_q4_axi_b, _stiffness, _internal_force, _body_force,
            _strains, gf_fem_edge_load_axi); circular silos: gf_fem_static_params.geometry
            (plane default; the discharge inherits it), sigma_hoop, gf_fem_stress_update_axi,
            gf_fem_discharge.sigma_hoop/_s_hoop/strain_rate_hoop; the cone with a feeder:
            gf_fem_rsf_stress_axi, and gf_fem_wedge_rsf_load / _feeder with a conical field.
            The manual in the one layout of the three
            headers (the linear-algebra manual moved to its section, one equation index, the
            measurements to docs/discharge.md). The static fill by full Newton with the
            consistent tangent of the implicit returns (gf_fem_static_config.solver,
            gf_fem_solver; ds_update, gf_fem_ds_update; monitor), gf_fem_stress_return,
            gf_fem_q4_stiffness_gp; gf_fem_static.residual_evaluations. The discharge by
            full Newton (gf_fem_discharge_config.solver, ds_update, monitor: the exact
            Jacobian of the step, a line search, an extrapolated first iterate) for the
            coaxial rule, the IMPLICIT double-shearing update and the plane FROZEN one (the
            discharge's default update; the drift return's derivative): the default solver
            of the plane double-shearing discharge is now Newton (the former modified
            solver: solver GF_FEM_SOLVER_MODIFIED). Full Newton for the axisymmetric static
            fill and discharge (the r-weighted tangent with the hoop row); the circular
            FROZEN double-shearing discharge keeps the modified solver. Each load step of
            the static fill starts from the previous state extrapolated along the load
            (gf_fem_static_config.start, gf_fem_start; GF_FEM_START_STEP the former start).
*/
#ifndef GRANFLOW_FEM_H
#define GRANFLOW_FEM_H
#include "granflow.h"
#if !defined(GRANFLOW_VERSION) || GRANFLOW_VERSION < 200
#error "granflow_fem.h needs granflow.h version 0.2.0 or newer next to it"
#endif
#ifdef __cplusplus
extern "C" {
#endif

/* =============================================================================================
   BEGIN SECTION: LINEAR ALGEBRA declarations (dense, banded, skyline storage; RCM; export)
   ========================================================================================== */
/* ---- LINEAR ALGEBRA: manual ------------------------------------------------------------------
   The linear systems of sec. 5.6 (static K a = p; discharge A da = r, A = M/dt + Mc + C + dt K,
   non-symmetric because of H and the friction rows) through one interface over three storages,
   all own code (no BLAS/LAPACK):
     GF_FEM_DENSE    n x n row-major; LU with partial pivoting (small systems, reference)
     GF_FEM_BANDED   the LAPACK dgbtrf layout (ldab = 2kl+ku+1, kl = ku = bandwidth, kl fill
                     rows); LU with partial pivoting (dgbtf2's algorithm)
     GF_FEM_SKYLINE  (default) variable band: U by columns, L by rows over the same envelope;
                     Crout LU without pivoting, or LDL^T when par.symmetric (one triangle kept)
   The envelope comes from a gf_fem_pattern built from the element equation numbers; it sizes
   every storage exactly. Use:
     gf_fem_pattern p;  gf_fem_pattern_create(neq, NULL, &p);
     gf_fem_pattern_add_elements(&p, nel, 8, eq);        // eq: nel x 8, -1 = constrained DOF
     gf_fem_matrix_params mp;  memset(&mp, 0, sizeof mp);  mp.pattern = &p; // non-symmetric
     gf_fem_matrix A;  gf_fem_matrix_create(&mp, NULL, NULL, &A);  // NULL config: skyline
     for each element e: gf_fem_matrix_add_element(&A, 8, eq + 8*e, ke);  // ke 8x8 row-major
     gf_fem_matrix_factor(&A, &info);                     // in place
     gf_fem_matrix_solve(&A, b, x, NULL);                 // as often as needed (modified NR)
     gf_fem_matrix_zero(&A); ...re-assemble...            // next matrix, no reallocation
   Renumber first (a silo numbered up its height has a huge profile): gf_fem_rcm_alloc on the
   node connectivity gives new_of_old; number eq = 2*new_of_old[node] + k; the report holds the
   profile and flop estimate before and after. Options, zero = default: gf_fem_matrix_config
   storage (skyline), pivot_tol (100 eps relative to max|A|; < 0: only exact zeros fail);
   gf_fem_rcm_config dofs_per_node (1), always_rcm (0: the input numbering is kept
   when its profile is not larger). Export: gf_fem_matrix_triplets/_csr into caller arrays
   (count first with NULL arrays); Matrix Market through a caller callback (write_mm, e.g. around
   fwrite) or into a caller buffer (format_mm): the library does no IO itself.
   WARNINGS
   - Factoring overwrites the matrix: get/mul/residual/export/add then refuse (GF_EINVAL) until
     gf_fem_matrix_zero. Keep an unfactored copy (gf_fem_matrix_copy) for residuals.
   - The skyline LU does not pivot. It suits matrices whose pivots stay away from zero (the SPD
     elastic K; A while M/dt + C dominates, docs/design.md sec. 6), not the indefinite tangent. A
     small pivot gives GF_ESINGULAR naming the equation, never NaN; info.negative_pivots (LDL^T: the
     number of negative eigenvalues), info.growth and info.pivot_ratio flag trouble early.
   - An entry outside the pattern is refused (GF_EINVAL naming (i,j)): couple extra equations
     (wall constraints, friction) with gf_fem_pattern_add before sizing the matrix.
   - NaN/Inf entries: GF_ENONFINITE at factor; solve never returns NaN/Inf (x zeroed on overflow).
   - Memory: skyline 2 x profile reals (non-symmetric) or 1 x (symmetric); banded (3 bw + 1) n.
   Speed: the skyline LU skips the band's empty envelope, so it beats a band LU on silo
   matrices; a sparse direct solver's fill-reducing order wins on large meshes: export the
   matrix (triplets/CSR) there. The measured ratios against LAPACK, OpenBLAS and UMFPACK are
   in docs/bench/REPORT.md (bench/solver_bench.c) and README.md.
   The algorithms are textbook, not thesis equations: dense LU with partial pivoting (Golub &
   Van Loan alg. 3.4.1), LAPACK dgbtf2/dgbtrs (banded), Crout LU on a profile and the
   active-column LDL^T of Bathe's COLSOL (skyline), reverse Cuthill-McKee with George & Liu's
   pseudo-peripheral start (Computer Solution of Large Sparse PD Systems, 1981). */

/* One interface over three storages. Equation numbers are 0-based ints; a negative equation
   number (a constrained DOF) is skipped everywhere. The sparsity pattern is always structurally
   symmetric (FE coupling), the values need not be (H, friction rows, §5.6). */

/* Storage kinds. 0 (GF_FEM_STORAGE_DEFAULT) means skyline. */
typedef enum gf_fem_storage {
    GF_FEM_STORAGE_DEFAULT = 0,
    GF_FEM_DENSE = 1,   /* n x n row-major; LU with partial pivoting */
    GF_FEM_BANDED = 2,  /* LAPACK band layout with kl extra rows for pivot fill; LU, pivoting */
    GF_FEM_SKYLINE = 3  /* variable band (profile); Crout LU without pivoting, or LDL^T */
} gf_fem_storage;

/* ---- sparsity pattern (the envelope) -------------------------------------------------------
   first[j] = the smallest equation coupled to equation j (first[j] <= j). It sizes every
   storage exactly: skyline column j holds rows first[j]..j of U (and row j of L the columns
   first[j]..j-1); the band half-widths are kl = ku = max_j (j - first[j]).
   profile = sum_j (j - first[j] + 1) (one triangle with the diagonal), flop estimate
   sum_j (j - first[j] + 1)^2 (about the multiply-adds of LDL^T; non-symmetric LU does twice). */
typedef struct gf_fem_pattern {
    int n;            /* equations */
    int *first;       /* n entries */
    int bandwidth;    /* max_j (j - first[j]) (kept up to date by the add functions) */
    void *mem_;       /* internal */
    gf_allocator alloc_;
    char why[GF_WHY_SIZE];    /* reason of the last failure */
} gf_fem_pattern;

/* Ask, then fill: bytes for n equations (why: NULL allowed); init on a caller buffer of any
   alignment. Every equation starts coupled only to itself. */
GFDEF gf_status gf_fem_pattern_workspace_size(int n, size_t *bytes, char *why);
GFDEF gf_status gf_fem_pattern_init(int n, void *buf, size_t bytes, gf_fem_pattern *p);
GFDEF gf_status gf_fem_pattern_create(int n, const gf_allocator *alloc, gf_fem_pattern *p);
GFDEF void gf_fem_pattern_destroy(gf_fem_pattern *p);
/* Couple all equations of one element (eq[0..ndof-1]; negative entries skipped). */
GFDEF gf_status gf_fem_pattern_add_element(gf_fem_pattern *p, int ndof, const int *eq);
/* nel elements with ndof equations each, eq row-major nel x ndof. */
GFDEF gf_status gf_fem_pattern_add_elements(gf_fem_pattern *p, int nel, int ndof, const int *eq);
/* Couple two equations i and j (any order) outside the element loop (e.g. wall constraints). */
GFDEF gf_status gf_fem_pattern_add(gf_fem_pattern *p, int i, int j);
/* Profile (stored entries of one triangle incl. diagonal) and flop estimate sum of heights^2. */
GFDEF void gf_fem_pattern_profile(const gf_fem_pattern *p, size_t *profile, double *flops);

/* ---- matrix ---------------------------------------------------------------------------------
   Layouts (documented so a user may read the arrays, e.g. to hand them to LAPACK):
   DENSE    a[i*n + j] = A(i,j), row-major.
   BANDED   LAPACK dgbtrf layout, column-major with ldab = 2 kl + ku + 1:
            a[(kl + ku + i - j) + j*ldab] = A(i,j) for max(0,j-ku) <= i <= min(n-1,j+kl); the
            first kl rows are room for the fill of row interchanges. kl = ku = bandwidth.
   SKYLINE  column j of the upper triangle (rows first[j]..j, diagonal last) contiguous:
            u[off[j] + i] = A(i,j) for first[j] <= i <= j;  non-symmetric: row j of the strict
            lower triangle with the same offsets, l[off[j] + i] = A(j,i) for first[j] <= i < j.
            symmetric: l == NULL, only the upper triangle is stored (A(i,j) = A(j,i)).
   After gf_fem_matrix_factor the arrays hold the factors (in place): dense/banded L\U with ipiv
   (LAPACK meaning, 0-based); skyline LU: unit-lower L in l, U in u; skyline LDL^T: D on the
   diagonal of u and L^T (unit) above it. */
/* What the matrix is (no defaults: describe it). */
typedef struct gf_fem_matrix_params {
    const gf_fem_pattern *pattern;  /* sizes the storage; NULL allowed for dense (use n) and
                                       banded (use n and bandwidth) */
    int n;                          /* used only when pattern == NULL */
    int bandwidth;                  /* banded without a pattern: kl = ku = bandwidth */
    int symmetric;                  /* nonzero: values symmetric. Skyline stores one triangle and
                                       factors LDL^T; dense/banded store both (LU). Assembly then
                                       reads only entries with eq[a] <= eq[b] of an element. */
} gf_fem_matrix_params;

/* How it is stored and factored (zero = default; a NULL config = every default). */
typedef struct gf_fem_matrix_config {
    gf_fem_storage storage;         /* GF_FEM_STORAGE_DEFAULT (0) = skyline */
    gf_real pivot_tol;              /* a pivot with |p| <= pivot_tol * max|A| is "zero":
                                       GF_ESINGULAR naming the equation. 0 = default
                                       100 * GF_REAL_EPSILON. A negative value disables the guard
                                       (only exact zeros then fail). */
} gf_fem_matrix_config;

/* Filled by gf_fem_matrix_factor (NULL allowed). */
typedef struct gf_fem_factor_info {
    gf_real anorm;        /* max |A(i,j)| before factoring */
    gf_real growth;       /* pivot growth max|U(i,j)| / max|A(i,j)| (LDL^T: of D L^T) */
    gf_real pivot_min;    /* smallest |pivot| */
    gf_real pivot_max;    /* largest |pivot| */
    gf_real pivot_ratio;  /* pivot_max / pivot_min: a cheap lower bound of the condition
                             number's order; large (> 1/sqrt(eps)) means ill-conditioned */
    int pivot_min_eq;     /* equation of the smallest pivot (the failing one on GF_ESINGULAR) */
    int negative_pivots;  /* number of negative pivots: for LDL^T the number of negative
                             eigenvalues (Sylvester's inertia); an SPD check for free */
    double flops;         /* floating-point operations: skyline and dense as done (dense skips
                             zero multipliers), banded the nominal count of LAPACK's dgbtf2 */
} gf_fem_factor_info;

typedef struct gf_fem_matrix {
    gf_fem_storage storage; /* GF_FEM_DENSE, GF_FEM_BANDED or GF_FEM_SKYLINE */
    int symmetric;
    int n;
    int kl, ku, ldab;     /* banded */
    gf_real *a;           /* dense and banded values; skyline: == u */
    gf_real *u, *l;       /* skyline upper (columns) and lower (rows; NULL if symmetric) */
    size_t *off;          /* skyline offsets, n entries */
    int *first;           /* skyline first[j] (copy of the pattern's) */
    int *ipiv;            /* dense/banded row interchanges */
    size_t stored;        /* reals stored in a (dense/banded) or in u (skyline) */
    size_t profile;       /* sum of column heights (skyline; dense n(n+1)/2, banded: band) */
    int factored;         /* 1 after a successful gf_fem_matrix_factor */
    gf_real pivot_tol;    /* resolved guard (defaults applied) */
    gf_fem_factor_info info; /* of the last factorisation */
    void *mem_;           /* internal */
    gf_allocator alloc_;
    char why[GF_WHY_SIZE];        /* reason of the last failure ("" on success) */
} gf_fem_matrix;

/* Ask, then fill: bytes for the storage par and cfg describe (why: NULL allowed); init on a
   caller buffer of any alignment; GF_ETOOSMALL if bytes is short. The matrix starts zero and
   keeps no pointer to the pattern. */
GFDEF gf_status gf_fem_matrix_workspace_size(const gf_fem_matrix_params *par,
                                             const gf_fem_matrix_config *cfg, size_t *bytes,
                                             char *why);
GFDEF gf_status gf_fem_matrix_init(const gf_fem_matrix_params *par, const gf_fem_matrix_config *cfg,
                                   void *buf, size_t bytes, gf_fem_matrix *m);
/* Convenience: allocate with alloc (NULL = malloc); release with gf_fem_matrix_destroy. */
GFDEF gf_status gf_fem_matrix_create(const gf_fem_matrix_params *par, const gf_fem_matrix_config *cfg,
                                     const gf_allocator *alloc, gf_fem_matrix *m);
GFDEF void gf_fem_matrix_destroy(gf_fem_matrix *m);

/* Set every value to zero (re-assembly without reallocating); clears the factored state. */
GFDEF void gf_fem_matrix_zero(gf_fem_matrix *m);
/* Copy the values of src into dst of the same storage and shape (e.g. keep the assembled A for
   residuals while factoring a copy). */
GFDEF gf_status gf_fem_matrix_copy(gf_fem_matrix *dst, const gf_fem_matrix *src);
/* Add an element matrix ke (ndof x ndof, row-major) at equations eq[] (negative = skipped).
   An entry outside the storage (not in the pattern) is GF_EINVAL naming it. */
GFDEF gf_status gf_fem_matrix_add_element(gf_fem_matrix *m, int ndof, const int *eq,
                                          const gf_real *ke);
/* A(i,j) += v (symmetric: also A(j,i), i.e. one stored entry). */
GFDEF gf_status gf_fem_matrix_add(gf_fem_matrix *m, int i, int j, gf_real v);
/* A(i,j), zero outside the storage. Unfactored matrices only (GF_EINVAL after factor). */
GFDEF gf_status gf_fem_matrix_get(const gf_fem_matrix *m, int i, int j, gf_real *v);
/* y = A x on the unfactored matrix (x, y of n entries, must not alias). */
GFDEF gf_status gf_fem_matrix_mul(const gf_fem_matrix *m, const gf_real *x, gf_real *y);
/* r = b - A x and ||r||_inf on the unfactored matrix (r: n entries, not aliasing x or b). */
GFDEF gf_status gf_fem_matrix_residual(const gf_fem_matrix *m, const gf_real *x,
                                       const gf_real *b, gf_real *r, gf_real *norm_inf);

/* Factor in place. Dense/banded: LU with partial pivoting; skyline non-symmetric: Crout LU
   without pivoting; skyline symmetric: LDL^T. Non-finite entries: GF_ENONFINITE naming the
   entry; a zero/small pivot: GF_ESINGULAR naming the equation (m->why); the values are then
   garbage: re-assemble. info may be NULL (it is also kept in m->info). */
GFDEF gf_status gf_fem_matrix_factor(gf_fem_matrix *m, gf_fem_factor_info *info);
/* Solve A x = b with the factors (b and x may alias). GF_ENONFINITE if b is not finite (x
   untouched) or the result overflows (x set to zero): never NaN/Inf in x. The reason goes to
   why (NULL allowed), never into m: m is only read, so any number of threads may solve with
   one factored matrix at once (this and the other functions taking a const gf_fem_matrix). */
GFDEF gf_status gf_fem_matrix_solve(const gf_fem_matrix *m, const gf_real *b, gf_real *x,
                                    char *why);
/* nrhs right-hand sides stored one after another (column k at b + k*n); b and x may alias. */
GFDEF gf_status gf_fem_matrix_solve_many(const gf_fem_matrix *m, int nrhs, const gf_real *b,
                                         gf_real *x, char *why);

/* ---- export (unfactored matrices) -----------------------------------------------------------
   Nonzero stored entries (diagonal always), both triangles for symmetric storage, row by row.
   Pass NULL arrays to count only (*nnz). cap = room in the arrays; GF_ETOOSMALL if short. */
GFDEF gf_status gf_fem_matrix_triplets(const gf_fem_matrix *m, size_t cap, int *row, int *col,
                                       gf_real *val, size_t *nnz, char *why);
/* CSR: row_ptr (n+1 entries), col/val (cap entries), columns ascending within a row. */
GFDEF gf_status gf_fem_matrix_csr(const gf_fem_matrix *m, size_t cap, size_t *row_ptr, int *col,
                                  gf_real *val, size_t *nnz, char *why);
/* Matrix Market "coordinate real general" text, 1-based, values %.17g, streamed through
   put(text, len, user) (return nonzero to stop: GF_EINVAL); e.g. a wrapper of fwrite. The
   library does no IO itself. */
typedef int (*gf_fem_put_fn)(const char *text, size_t len, void *user);
GFDEF gf_status gf_fem_matrix_write_mm(const gf_fem_matrix *m, gf_fem_put_fn put, void *user,
                                       char *why);
/* The same into a caller buffer (NUL-terminated); buf NULL or too small: *len = bytes needed
   (without the NUL) and GF_ETOOSMALL (NULL buf: GF_OK). */
GFDEF gf_status gf_fem_matrix_format_mm(const gf_fem_matrix *m, char *buf, size_t cap,
                                        size_t *len, char *why);

/* ---- reverse Cuthill-McKee -------------------------------------------------------------------
   Renumbers the vertices of a mesh graph (nodes, or DOFs) given by element connectivity:
   two vertices are adjacent if an element holds both. Each connected component is started at a
   pseudo-peripheral vertex (George & Liu: repeated BFS from a minimum-degree vertex of the
   deepest level), Cuthill-McKee BFS visiting neighbours by increasing degree, then reversed.
   The profile is that of the DOF matrix with dofs_per_node equations per vertex numbered
   eq = dofs_per_node * vertex + k. RCM shrinks bad numberings (a tall silo numbered column by
   column: 4-10x) but can lose on an already good one (a square grid numbered row by row: +22%,
   because its level sets from a corner are diagonals). So by default the input order is kept
   when its profile is not larger (rep->kept_input = 1): the result never has a larger profile. */
/* The graph (no defaults). */
typedef struct gf_fem_rcm_params {
    int nverts;        /* vertices 0..nverts-1 */
    int nel;           /* elements */
    int npe;           /* vertices per element (connectivity row length) */
    const int *conn;   /* nel x npe row-major; negative entries skipped */
} gf_fem_rcm_params;

/* Options (zero = default; a NULL config = every default). */
typedef struct gf_fem_rcm_config {
    int dofs_per_node; /* equations per vertex for the profile report; 0 = 1 */
    int always_rcm;    /* nonzero: return the RCM order even when the input order is better */
} gf_fem_rcm_config;

typedef struct gf_fem_rcm_report {
    size_t profile_before, profile_after; /* DOF profile (see gf_fem_pattern_profile) */
    double flops_before, flops_after;     /* sum of DOF column heights^2 */
    int bandwidth_before, bandwidth_after; /* DOF half-bandwidth */
    size_t profile_rcm;                   /* the RCM order's profile (even if not returned) */
    int components;                       /* connected components (isolated vertices count) */
    int kept_input;                       /* 1: the input order was returned (identity) */
    char why[GF_WHY_SIZE];
} gf_fem_rcm_report;

/* Ask, then fill: work of `bytes` (any alignment) for gf_fem_rcm and gf_fem_rcm_profile (why:
   NULL allowed). */
GFDEF gf_status gf_fem_rcm_workspace_size(const gf_fem_rcm_params *par, const gf_fem_rcm_config *cfg,
                                          size_t *bytes, char *why);
/* new_of_old[v] = the new number of vertex v (a permutation of 0..nverts-1). rep may be NULL. */
GFDEF gf_status gf_fem_rcm(const gf_fem_rcm_params *par, const gf_fem_rcm_config *cfg, void *work,
                           size_t bytes, int *new_of_old, gf_fem_rcm_report *rep);
/* The same with workspace from alloc (NULL = malloc), freed before return. */
GFDEF gf_status gf_fem_rcm_alloc(const gf_fem_rcm_params *par, const gf_fem_rcm_config *cfg,
                                 const gf_allocator *alloc, int *new_of_old, gf_fem_rcm_report *rep);
/* Profile of the DOF matrix of a graph under a vertex numbering (NULL = identity). */
GFDEF gf_status gf_fem_rcm_profile(const gf_fem_rcm_params *par, const gf_fem_rcm_config *cfg,
                                   const int *new_of_old, void *work, size_t bytes, size_t *profile,
                                   double *flops, int *bandwidth);

/* ===== END SECTION: LINEAR ALGEBRA declarations ===== */

/* =============================================================================================
   BEGIN SECTION: ELEMENTS AND STATIC SILO declarations (mesh, Q4, constitutive, walls, filling)
   ========================================================================================== */

/* ---- overview --------------------------------------------------------------------------------
   The element machinery of thesis sec. 5.5 and the static (filling) state of a half silo, sec.
   5.2-5.4 and 5.6 (static case). Reusable pieces, in the order a dynamic code needs them:
     mesh            gf_fem_mesh (nodes, CCW 4-node quads, node tags, boundary edges), the half
                     silo generator gf_fem_mesh_silo_*, a caller-filled mesh checked by
                     gf_fem_mesh_check (inverted/degenerate element -> GF_EMESH naming it).
     Q4 element      gf_fem_gauss3 (Table 5.1), gf_fem_q4_shape, gf_fem_q4_jacobian (5.47)-(5.48)
                     with the det > 0 check, gf_fem_q4_b (5.46), gf_fem_q4_stiffness (5.53) for
                     any 3x3 constitutive matrix (non-symmetric H allowed), gf_fem_q4_internal_force
                     (5.54), gf_fem_q4_body_force (5.55), gf_fem_edge_load (5.60),
                     gf_fem_q4_strains (strains at the 9 Gauss points).
     axisymmetric Q4 gf_fem_q4_axi_* and gf_fem_edge_load_axi: the same element for a body of
                     revolution (x = r, y = z, per radian), the hoop strain u_r / r, stresses
                     (rr, zz, rz, tt), r-weighted integrals (docs/axisymmetric.md).
     walls           gf_fem_node_frames: the boundary condition of every node and, at wall nodes,
                     the outward normal n and tangent t of the rotated DOFs (un, ut) of (5.22)
                     plus the tributary wall length used to turn nodal reactions into stresses.
     static filling  gf_fem_static_*: load steps, each point's stress the implicit return of
                     its elastic trial (gf_fem_stress_return: gf_ds_return for the thesis's
                     double-shearing rule, gf_mc_return_tangent for COAXIAL), full Newton with
                     their consistent tangent and a line search (config solver; MODIFIED is the
                     former elastic-K iteration with Anderson mixing), Coulomb wall friction by
                     stick/slip iteration with the slip friction force in the matrix. Both rules
                     fill every dilatancy nu in [0, phi]; under the double-shearing rule a few
                     low-phi silos with large plastic zones have no static state either solver
                     reaches (tests/test_fem_static_newton.c, docs/discharge.md).

   EXAMPLE: the static filling state of the thesis silo (Table 5.2, Fig. 5.8)
     gf_fem_silo_params g = gf_fem_silo_params_defaults();      // b 2, bin 8, hopper 30 deg
     gf_fem_static_params p = gf_fem_static_params_defaults();  // Table 5.2, mu_w 0.25
     gf_fem_mesh m;
     gf_fem_static s;
     int w;
     if (gf_fem_mesh_silo_create(&g, NULL, NULL, &m) != GF_OK) { puts(m.why); return 1; } // 8 x 40
     if (gf_fem_static_create(&m, &p, NULL, NULL, &s) != GF_OK) { puts(s.why); return 1; }
     if (gf_fem_static_solve(&s) != GF_OK) puts(s.why);
     for (w = 0; w < s.nwall; w++)   // wall pressure from the outlet up
         printf("%g %g\n", s.mesh->y[s.wall_node[w]], s.wall_sigma_n[w]);
     gf_fem_static_destroy(&s);
     gf_fem_mesh_destroy(&m);

   CIRCULAR SILOS: gf_fem_static_params.geometry = GF_GEOMETRY_AXISYMMETRIC reads the same mesh
   as the meridian half-plane of a body of revolution (x = r >= 0, y = z; half_width becomes the
   radius R): the axisymmetric Q4 (gf_fem_q4_axi_*), the hoop stress at every Gauss point
   (sigma_hoop), the update gf_fem_stress_update_axi (Mohr-Coulomb on three principal stresses),
   the same walls, friction, storages and solver. Units: every force (weight, reaction, f_ext,
   the section balances) is per radian of circumference (N/rad; the whole silo carries 2 pi
   times); wall_sigma_n/_t are pressures in Pa (the reaction over the node's tributary wall
   area per radian, int N r ds). Measured: docs/axisymmetric.md.

   FOR A DYNAMIC (DISCHARGE) CODE built on these pieces: gf_fem_node_frames(m, 0, ...) opens the
   outlet; gf_fem_q4_rotate turns any element matrix/vector to the wall frames; the equation
   numbering of gf_fem_static (eq_[2n + k], k = 0: x or un, k = 1: y or ut; negative =
   constrained) and its Gauss-point stresses sigma[27 e + 3 gp + c] are the initial state;
   gf_fem_stress_update is the rate-free part of (5.36). The slip-row trick (row_t - s mu_w
   row_n) applies to any matrix whose normal rows give the wall reaction.

   Gauss point order everywhere: gp = 3*j + i, xi = g[i], eta = g[j], g = (-sqrt(3/5), 0,
   +sqrt(3/5)); gp 4 is the centroid (xi = eta = 0), so "centroid stress" = Gauss point 4.
   Element DOF order (5.41): (u1x, u1y, u2x, u2y, u3x, u3y, u4x, u4y), nodes counter-clockwise.
   B (3x8) rows are (d_xx, d_yy, 2 d_xy) (5.46), row-major b[r*8 + c].

   WALL CONVENTIONS. At a wall node n = outward unit normal (out of the material), t = the unit
   tangent pointing up the wall (t = (-n_y, n_x) turned so that t_y > 0). Rotated DOFs
   un = n.u (= 0: no penetration, (5.7)/(5.22)) and ut = t.u. The nodal reaction of the wall on
   the material R = f_int - f_ext (the residual of the eliminated rows), R_n = n.R, R_t = t.R.
   Reported wall stresses (wall.csv and gf_fem_static.wall_*):
     sigma_n = -R_n / L  >= 0 for compression: the normal PRESSURE on the wall (compression
                          positive here, unlike the kit's stresses; a negative value = tension),
     sigma_t =  R_t / L  the upward friction on the material = the downward drag on the wall,
   with L the tributary wall length (half of each adjacent wall edge). Coulomb (5.5)/(5.14): at a
   slipping node R_t = s mu_w R_n exactly (s = sign(ut), so |sigma_t| = mu_w sigma_n); at an
   adhesion (stick) node dut = 0 in the load step and |R_t| <= mu_w |R_n|; a node whose wall
   reaction is tensile (R_n > 0, pulls on the wall) carries no friction.
   The closed outlet of static filling (and the flat floor of a flat-bottomed bin) is a
   FRICTIONLESS floor: v_y = 0 only. Corners floor/axis and floor/wall are fixed (u = 0). */

/* (The thesis equations of this section: the equation index at the top of the header.)
   Deviations from the thesis, on purpose: (5.63)'s convergence test on ||da||/||a|| is replaced
   by the force residual ||r - p||_inf <= rtol ||p||_inf (docs/design.md sec. 6); stresses are kept
   at the 9 Gauss points (the centroid is Gauss point 4, the thesis's output point). */

/* Node tags (bit flags; a corner node carries two). */
typedef enum gf_fem_tag {
    GF_FEM_TAG_AXIS = 1,        /* x = 0, axis of symmetry: v_x = 0, sigma_xy = 0 */
    GF_FEM_TAG_BIN_WALL = 2,    /* vertical bin wall x = b */
    GF_FEM_TAG_HOPPER_WALL = 4, /* inclined hopper wall */
    GF_FEM_TAG_TOP = 8,         /* top surface (traction: surcharge pressure) */
    GF_FEM_TAG_OUTLET = 16,     /* outlet (closed in static filling: floor v_y = 0) */
    GF_FEM_TAG_FLOOR = 32,      /* flat bottom of a flat-bottomed bin outside the outlet */
    GF_FEM_TAG_FEEDER = 64,     /* an OUTLET node of a feeder: rotated frame (un, ut), un
                                   prescribed (0 while closed, the feeder velocity when open),
                                   ut free and frictionless; with AXIS or WALL: both prescribed */
    GF_FEM_TAG_WALL = 6         /* GF_FEM_TAG_BIN_WALL | GF_FEM_TAG_HOPPER_WALL */
} gf_fem_tag;

/* A mesh. The generator fills one in memory it owns; a caller may instead point the arrays at
   its own data (mem_ = NULL, nothing is freed) and call gf_fem_mesh_check. */
typedef struct gf_fem_mesh {
    int nnodes, nelems, nedges;
    gf_real *x, *y;      /* node coordinates, nnodes each (m) */
    int *elem;           /* 4 * nelems node indices, counter-clockwise */
    unsigned *tag;       /* nnodes: GF_FEM_TAG_* bits */
    int *edge;           /* 2 * nedges boundary edges (a, b), material to the LEFT of a -> b */
    unsigned *edge_tag;  /* nedges: one GF_FEM_TAG_* bit (the side it belongs to) */
    /* structured meshes from the generator (0 otherwise): node (i, j) = j*(nx+1) + i,
       i = 0 on the axis, j = 0 at the bottom (outlet), elements row-major the same way */
    int nx, nrows;       /* nrows = element rows (node lines 0..nrows) */
    int transition_row;  /* node line of the bin-hopper transition (0: flat bottom) */
    void *mem_;          /* internal */
    gf_allocator alloc_;
    char why[GF_WHY_SIZE];
} gf_fem_mesh;

/* The half silo of thesis Fig. 5.1/5.8: a bin of half-width b and height bin_height standing on
   a symmetric wedge hopper of half-angle hopper_angle (from the vertical; 0 = flat-bottomed bin)
   down to the outlet half-width. The bin-hopper transition is at y = h_hopper =
   (b - outlet)/tan(hopper_angle), the outlet at y = 0. Nodes lie on lines x = s_i w(y), s_i in
   [0, 1] (graded towards the wall by grade_x), w(y) the half-width at height y. */
typedef struct gf_fem_silo_params {
    gf_real half_width;        /* b > 0 (m) */
    gf_real bin_height;        /* > 0 (m) */
    gf_real hopper_angle;      /* [0, pi/2) rad, from the vertical; 0 = flat bottom */
    gf_real outlet_half_width; /* [0, b) (m); hopper: > 0 */
} gf_fem_silo_params;

/* The mesh of it (zero = default; a NULL config = every default). */
typedef struct gf_fem_silo_config {
    int nx;                    /* elements across; 0 = 8 */
    int ny;                    /* element rows in the bin; 0 = 40 */
    int nh;                    /* element rows in the hopper; 0 = as tall as the bin rows
                                  (rounded, >= 1); ignored for a flat bottom */
    gf_real grade_x;           /* width of the wall column / width of the axis column; 0 = 1
                                  (uniform); < 1 refines towards the wall */
} gf_fem_silo_config;

/* Thesis Fig. 5.8: b = 2, bin 8 m, 30 deg hopper, outlet 0.25 m. */
GFDEF gf_fem_silo_params gf_fem_silo_params_defaults(void);
/* Ask, then fill (any buffer alignment); create: one block from alloc (NULL = malloc). */
GFDEF gf_status gf_fem_mesh_silo_workspace_size(const gf_fem_silo_params *par,
                                                const gf_fem_silo_config *cfg, size_t *bytes,
                                                char *why);
GFDEF gf_status gf_fem_mesh_silo_init(const gf_fem_silo_params *par, const gf_fem_silo_config *cfg,
                                      void *buf, size_t bytes, gf_fem_mesh *m);
GFDEF gf_status gf_fem_mesh_silo_create(const gf_fem_silo_params *par, const gf_fem_silo_config *cfg,
                                        const gf_allocator *alloc, gf_fem_mesh *m);
GFDEF void gf_fem_mesh_destroy(gf_fem_mesh *m);
/* The plane wedge hopper alone (no bin), for the like-for-like check against the radial stress
   field (granflow.h, sec. 4.5.2): apex (virtual) at the origin, axis x = 0 (y up), wall at the
   half-angle theta_w from the axis, between the arcs r = r_out (the outlet, a FEEDER: tags
   OUTLET | FEEDER) and r = r_top (TOP). Nodes (i, j) = j (nx + 1) + i at theta_i = i theta_w /
   nx (i = 0 axis, i = nx wall, tag HOPPER_WALL) and r_j = r_out (r_top / r_out)^(j / nrows)
   (geometric rows: every element has the same shape), x = r sin theta, y = r cos theta; the
   edges are chords of the arcs. cfg->nrows = 0: rows about as tall as wide, round(ln(r_top /
   r_out) nx / theta_w), at least 1. A structured mesh (nx, nrows; transition_row = nrows).
   NULL cfg = the defaults. */
typedef struct gf_fem_wedge_params {
    gf_real theta_w; /* wall half-angle from the axis (rad), (0, pi/2) */
    gf_real r_out;   /* outlet radius from the apex (m) > 0 */
    gf_real r_top;   /* top radius (m) > r_out */
} gf_fem_wedge_params;
/* Zero = default: nx 6, nrows about square elements. */
typedef struct gf_fem_wedge_config {
    int nx;    /* elements across (>= 1) */
    int nrows; /* element rows from r_out to r_top */
} gf_fem_wedge_config;

/* theta_w 23 deg (thesis case 1), r_out 1 m, r_top 5 m (with the default config: 6 x 24). */
GFDEF gf_fem_wedge_params gf_fem_wedge_params_defaults(void);
GFDEF gf_status gf_fem_mesh_wedge_workspace_size(const gf_fem_wedge_params *par,
                                                 const gf_fem_wedge_config *cfg, size_t *bytes,
                                                 char *why);
GFDEF gf_status gf_fem_mesh_wedge_init(const gf_fem_wedge_params *par,
                                       const gf_fem_wedge_config *cfg, void *buf, size_t bytes,
                                       gf_fem_mesh *m);
GFDEF gf_status gf_fem_mesh_wedge_create(const gf_fem_wedge_params *par,
                                         const gf_fem_wedge_config *cfg,
                                         const gf_allocator *alloc, gf_fem_mesh *m);

/* The radial stress field (gf_rsf, granflow.h) in the frame of the wedge mesh: the stress
   (xx, yy, xy) (tension positive) at (x, y), r = |(x, y)|, theta = atan2(x, y) from the axis,
   for the unit weight rho_g = rho g: sigma = s_rr e_r e_r + s_tt e_t e_t + s_rt (e_r e_t + e_t
   e_r) of (4.47), (4.48), (4.49) with e_r = (sin theta, cos theta), e_t = (cos theta, -sin
   theta).
   GF_EDOMAIN outside 0 <= theta <= rsf's theta_w (64 ulps tolerated), GF_EINVAL for bad input. */
GFDEF gf_status gf_fem_rsf_stress(const gf_rsf *rsf, gf_real x, gf_real y, gf_real rho_g,
                                  gf_real s[3]);
/* The conical radial stress field (rsf with geometry GF_GEOMETRY_AXISYMMETRIC) on the wedge
   mesh read as the meridian half-plane of a cone (x = the distance from the axis, y along it;
   spherical r = |(x, y)|, theta from the axis): (rr, zz, rz, tt) = gf_fem_rsf_stress's in-plane
   part and the hoop stress gf_rsf_hoop_stress (Haar-von Karman). GF_EINVAL for a plane field,
   else the errors of gf_fem_rsf_stress. */
GFDEF gf_status gf_fem_rsf_stress_axi(const gf_rsf *rsf, gf_real x, gf_real y, gf_real rho_g,
                                      gf_real s[4]);
/* Consistent nodal forces (5.60) of the radial stress field on the boundary of a wedge mesh
   (gf_fem_mesh_wedge with the field's theta_w): on every TOP edge the field's traction sigma n
   (n the edge's outward normal, nodal values interpolated linearly), on every OUTLET edge its
   tangential part only (the normal part is the feeder's reaction). load (2 nnodes) is
   overwritten: pass it as gf_fem_static_params.nodal_load. Errors of gf_fem_rsf_stress. A
   conical field (geometry GF_GEOMETRY_AXISYMMETRIC) gives the axisymmetric loads per radian
   (gf_fem_edge_load_axi) for a static state of that geometry. */
GFDEF gf_status gf_fem_wedge_rsf_load(const gf_fem_mesh *m, const gf_rsf *rsf, gf_real rho_g,
                                      gf_real *load);

/* The feeder profile of the field's radial flow v_r = h(theta) / r, v_theta = 0 on a wedge mesh:
   profile[n] = h(theta_n) / h(0) at the FEEDER nodes (theta_n = atan2(x, y); zero elsewhere),
   the outflow speed relative to the axis's, for gf_fem_discharge_params.feeder_profile. The
   flow rule fixes h (nu = 0): GF_FEM_FLOW_DOUBLE_SHEARING h'/h = -2 sin 2psi_bar / (cos 2psi_bar
   + sin phi) (4.72), gf_rsf_velocity_h; GF_FEM_FLOW_COAXIAL h'/h = -2 tan 2psi_bar (principal
   strain-rate axes along the stress's; derivation in docs/wedge.md), composite Simpson (256
   panels) on the dense output; GF_EDOMAIN where 2 psi_bar reaches 90 deg (phi_w near phi: no
   coaxial radial flow). A uniform feeder contradicts either rule (docs/wedge.md). A conical
   field: the cone's radial flow v_r = h / r^2 (gf_rsf_velocity_h's conical h; coaxial
   h'/h = -3 tan 2psi_bar, docs/axisymmetric.md). */
GFDEF gf_status gf_fem_wedge_rsf_feeder(const gf_fem_mesh *m, const gf_rsf *rsf, int flow_rule,
                                        gf_real *profile);

/* Node/element indices in range, finite coordinates, every element convex-positive: det J > 0
   at the 4 corners and the 9 Gauss points (GF_EMESH naming the element), edges valid. */
GFDEF gf_status gf_fem_mesh_check(const gf_fem_mesh *m, char *why);

/* ---- Q4 element (sec. 5.5) ------------------------------------------------------------------ */
/* Gauss-Legendre 3-point rule (Table 5.1): point and weight i = 0, 1, 2. */
GFDEF void gf_fem_gauss3(int i, gf_real *point, gf_real *weight);
/* Shape functions phi_1..4 and their local derivatives at (xi, eta) (sec. 5.5); NULL allowed. */
GFDEF void gf_fem_q4_shape(gf_real xi, gf_real eta, gf_real n[4], gf_real dn_dxi[4],
                           gf_real dn_deta[4]);
/* Jacobian (5.47), its determinant and the global derivatives (5.48) at (xi, eta) of the element
   with corner coordinates xe, ye (CCW). GF_EMESH when det J <= 0 (or not finite). j, dndx,
   dndy may be NULL. */
GFDEF gf_status gf_fem_q4_jacobian(const gf_real xe[4], const gf_real ye[4], gf_real xi,
                                   gf_real eta, gf_real j[4], gf_real *det_j, gf_real dndx[4],
                                   gf_real dndy[4]);
/* Strain-displacement matrix B (5.46), 3 x 8 row-major, from the global derivatives. */
GFDEF void gf_fem_q4_b(const gf_real dndx[4], const gf_real dndy[4], gf_real b[24]);
/* K_e = sum_gp B^T C B |J| w (5.53), 8 x 8 row-major, for any 3x3 row-major C (D or H).
   This and the next three return GF_ENONFINITE with the output zeroed when a result is not
   finite (NaN/Inf in C, sigma, the body force or ue, or an overflow). */
GFDEF gf_status gf_fem_q4_stiffness(const gf_real xe[4], const gf_real ye[4], const gf_real c[9],
                                    gf_real ke[64]);
/* The same with one 3x3 C per Gauss point (c[9 gp + 3 i + j], gp = 3 j + i as everywhere):
   K_e = sum_gp B^T C_gp B |J| w, e.g. a consistent tangent of the returns. */
GFDEF gf_status gf_fem_q4_stiffness_gp(const gf_real xe[4], const gf_real ye[4],
                                       const gf_real c[81], gf_real ke[64]);
/* r_e = sum_gp B^T sigma_gp |J| w (5.54); sigma holds 9 Gauss points x (xx, yy, xy). */
GFDEF gf_status gf_fem_q4_internal_force(const gf_real xe[4], const gf_real ye[4],
                                         const gf_real sigma[27], gf_real re[8]);
/* Consistent body force (5.55) of a constant force per volume (bx, by) (N/m^3), e.g. (0, -rho g),
   and the element area (NULL allowed). */
GFDEF gf_status gf_fem_q4_body_force(const gf_real xe[4], const gf_real ye[4], gf_real bx,
                                     gf_real by, gf_real fe[8], gf_real *area);
/* Strains (d_xx, d_yy, 2 d_xy) at the 9 Gauss points from element displacements ue[8]. */
GFDEF gf_status gf_fem_q4_strains(const gf_real xe[4], const gf_real ye[4], const gf_real ue[8],
                                  gf_real eps[27]);
/* Consistent nodal forces of a linearly varying traction on the edge j -> k (5.57)-(5.60):
   f = (fxj, fyj, fxk, fyk) nodal traction values (Pa), out = (Fxj, Fyj, Fxk, Fyk) (N/m). */
GFDEF void gf_fem_edge_load(gf_real xj, gf_real yj, gf_real xk, gf_real yk, const gf_real f[4],
                            gf_real out[4]);

/* ---- axisymmetric Q4 (geometry GF_GEOMETRY_AXISYMMETRIC; docs/axisymmetric.md) ---------------
   The meridian plane: x = r >= 0 the distance from the axis, y = z. Per radian of
   circumference: every element integral carries the factor r (int ... r dr dz), so nodal forces
   are N/rad and the "volume" of an element is int r dA (m^3/rad). Strains (d_rr, d_zz, 2 d_rz,
   d_tt) with the hoop strain d_tt = u_r / r = sum_a N_a u_ra / r at the Gauss point; stresses
   (s_rr, s_zz, s_rz, s_tt) (granflow.h's axisymmetric states). B is 4 x 8 row-major: the plane
   rows (5.46) and the hoop row (N_a / r, 0). The 1/r at the axis: Gauss points are interior, so
   r > 0 at every Gauss point of an element with positive area and no node at r < 0; a node ON
   the axis (r = 0) enters only through N_a / r at those points (finite) and carries u_r = 0 (the
   axis condition of the silo, GF_FEM_NODE_AXIS). A Gauss point with r <= 0 (a node at x < 0) is
   GF_EMESH. Same Gauss rule (3 x 3, gp = 3 j + i) and DOF order as the plane element. */
/* B (4 x 8) at a point with shape functions n, global derivatives dndx, dndy and radius r > 0. */
GFDEF void gf_fem_q4_axi_b(const gf_real n[4], const gf_real dndx[4], const gf_real dndy[4],
                           gf_real r, gf_real b[32]);
/* K_e = sum_gp B^T C B r |J| w, 8 x 8, for any 4x4 row-major C (elastic D of
   gf_elastic_matrix_axi, a tangent). Errors as gf_fem_q4_stiffness, GF_EMESH also for r <= 0. */
GFDEF gf_status gf_fem_q4_axi_stiffness(const gf_real xe[4], const gf_real ye[4],
                                        const gf_real c[16], gf_real ke[64]);
/* r_e = sum_gp B^T sigma_gp r |J| w; sigma holds 9 Gauss points x (rr, zz, rz, tt). */
GFDEF gf_status gf_fem_q4_axi_internal_force(const gf_real xe[4], const gf_real ye[4],
                                             const gf_real sigma[36], gf_real re[8]);
/* Consistent body force int N b r dA of a constant force per volume (bx, by) (N/m^3) and the
   element's volume per radian int r dA (NULL allowed). */
GFDEF gf_status gf_fem_q4_axi_body_force(const gf_real xe[4], const gf_real ye[4], gf_real bx,
                                         gf_real by, gf_real fe[8], gf_real *volume);
/* Strains (d_rr, d_zz, 2 d_rz, d_tt) at the 9 Gauss points from element displacements ue[8]. */
GFDEF gf_status gf_fem_q4_axi_strains(const gf_real xe[4], const gf_real ye[4],
                                      const gf_real ue[8], gf_real eps[36]);
/* Consistent nodal forces per radian, int N t r ds, of a linearly varying traction on the edge
   j -> k (r = x linear along it; exact): f = (fxj, fyj, fxk, fyk) (Pa), out (N/rad). With
   f = (1, 0, 1, 0) out[0], out[2] are the nodes' tributary wall areas per radian. */
GFDEF void gf_fem_edge_load_axi(gf_real xj, gf_real yj, gf_real xk, gf_real yk,
                                const gf_real f[4], gf_real out[4]);

/* ---- boundary conditions per node --------------------------------------------------------- */
typedef enum gf_fem_node_kind {
    GF_FEM_NODE_FREE = 0,  /* both DOFs free (interior, top) */
    GF_FEM_NODE_AXIS = 1,  /* u_x = 0 */
    GF_FEM_NODE_FLOOR = 2, /* u_y = 0 (closed outlet / flat floor, frictionless) */
    GF_FEM_NODE_WALL = 3,  /* rotated (un, ut): un = 0, ut free or stuck */
    GF_FEM_NODE_FIXED = 4, /* u = 0 (corner of floor with axis or wall); a FEEDER corner
                              (with the axis or a wall) moves with the feeder when it is open */
    GF_FEM_NODE_ROLLER = 5 /* rotated (un, ut) at a FEEDER node: un = 0 (static filling) or the
                              feeder's (discharge), ut free, no friction */
} gf_fem_node_kind;

/* Per node: kind[n], and for WALL nodes the outward normal (nrm[2n], nrm[2n+1]) (averaged over
   the two wall edges at a corner such as the bin-hopper transition) and the tributary wall
   length len[n] (half of each adjacent wall edge); zero elsewhere. outlet_closed: outlet nodes
   are floor nodes (static filling); 0: outlet nodes are free (discharge). Wall edges = edges
   tagged BIN_WALL/HOPPER_WALL. nwall (NULL allowed) = number of WALL nodes. FEEDER nodes are
   ROLLER nodes (FIXED with the axis or a wall) either way; a ROLLER's nrm is the outward normal
   averaged over its OUTLET edges (len stays 0). */
GFDEF gf_status gf_fem_node_frames(const gf_fem_mesh *m, int outlet_closed, int *kind,
                                   gf_real *nrm, gf_real *len, int *nwall);

/* Unit tangent t up the wall from the outward normal n (t = (-n_y, n_x), turned so t_y > 0). */
GFDEF void gf_fem_wall_tangent(const gf_real n[2], gf_real t[2]);
/* Rotate an element matrix to the wall frames (5.22): ke := T^T ke T with T = diag(T_a),
   T_a = [n_a t_a] (columns) where kind[node_a] is GF_FEM_NODE_WALL or GF_FEM_NODE_ROLLER, the
   identity elsewhere; the local DOFs of such a node become (un, ut). nodes = the element's 4 node indices, kind/nrm as
   filled by gf_fem_node_frames. fe (8 entries, NULL allowed) is rotated the same way:
   fe := T^T fe. Any DOF-major 8x8 element matrix works (K, M, C of a dynamic code). */
GFDEF void gf_fem_q4_rotate(const int nodes[4], const int *kind, const gf_real *nrm,
                            gf_real ke[64], gf_real fe[8]);

/* ---- static filling ----------------------------------------------------------------------- */

/* Plastic flow rule of the material (the table below the struct says what each one is). */
typedef enum gf_fem_flow_rule {
    GF_FEM_FLOW_DOUBLE_SHEARING = 0, /* the thesis (default) */
    GF_FEM_FLOW_COAXIAL = 1
} gf_fem_flow_rule;

/* Physical parameters: no silent defaults; gf_fem_static_params_defaults() = Table 5.2. */
typedef struct gf_fem_static_params {
    gf_real rho;          /* density (kg/m^3) > 0 */
    gf_real g;            /* gravity (m/s^2) >= 0, acting along -y */
    gf_real E;            /* Young's modulus (Pa) > 0 */
    gf_real poisson;      /* Poisson's ratio nu_P, [0, 0.5) */
    gf_real phi;          /* internal friction angle (rad), (0, pi/2) */
    gf_real dilatancy;    /* dilatancy angle nu (rad), [0, phi]; 0 = Spencer's double shearing */
    gf_real mu_w;         /* wall friction coefficient tan(phi_w) >= 0 (0 = frictionless) */
    gf_real top_pressure; /* surcharge on the top surface (Pa, compression positive) >= 0 */
    int elastic;          /* nonzero: linear elastic (no yield check) */
    gf_fem_flow_rule flow_rule; /* GF_FEM_FLOW_DOUBLE_SHEARING (0, the thesis) or _COAXIAL */
    const gf_real *nodal_load; /* NULL, or 2 nnodes external nodal forces (x, y) (N/m) added to
                                  gravity and the surcharge (e.g. the consistent edge loads of a
                                  boundary traction, gf_fem_edge_load; gf_fem_wedge_rsf_load),
                                  ramped with them in the load steps and kept in the discharge;
                                  copied by gf_fem_static_init (must be finite) */
    gf_geometry geometry; /* GF_GEOMETRY_PLANE (0: plane strain, a planar silo) or
                             GF_GEOMETRY_AXISYMMETRIC (a circular silo: the mesh is the meridian
                             half-plane x = r >= 0, y = z; forces and reactions per radian, wall
                             stresses in Pa; the Gauss points carry the hoop stress too) */
} gf_fem_static_params;

/* Plastic flow rule of the material, for the static filling and the discharge
   (docs/discharge.md sec. 3 ("Flow rule")):
   DOUBLE_SHEARING  the thesis: sigma_ring = H d with gf_ds_tangent's H (non-coaxial rotation
                    stiffness Gn) where gf_ds_loading says loading, D elsewhere (default);
                    integrated by gf_ds_return, the loading decided at the end of each step
                    (config ds_update GF_FEM_DS_IMPLICIT, the static fill's default) or by the
                    former tangent decided at the step start (GF_FEM_DS_FROZEN, the
                    discharge's default: docs/discharge.md sec. 13)
   COAXIAL          the same dilatant Mohr-Coulomb flow without the non-coaxial rotation term
                    (plastic-potential theory, sec. 2.2), integrated by the implicit return
                    gf_mc_return_dilatant: continuous in the strain increment. Measured: the
                    discharge converges at first order in dt with it and not with the FROZEN
                    double-shearing update (docs/discharge.md sec. 3 and sec. 4); the static
                    filling converges under both rules for every nu in [0, phi] with the
                    implicit updates and Newton (tests/test_fem_static_newton.c) */

/* Table 5.2: rho 1800, E 50 MPa, Poisson 0.3, phi 30 deg, dilatancy 0, mu_w 0.25, g 9.81,
   no surcharge, elastic-plastic. */
GFDEF gf_fem_static_params gf_fem_static_params_defaults(void);

/* Stress update at one Gauss point (sec. 3.3 and 5.1, a static increment), the former (FROZEN)
   update of the double-shearing rule; the static fill's default is gf_fem_stress_return below:
   sig = sig0 + the stress increment of the strain increment deps = (dxx, dyy, 2dxy).
   Elastic predictor sig0 + D deps (d = the elastic D of gf_elastic_matrix); where the trial
   state leaves the Mohr-Coulomb cone (f > yield_tol (|sig0| + |trial|), 1-norms), the elastic
   part up to the cone (bisection: f is convex along the segment), then the rest in `substeps`
   equal sub-increments with the double-shearing tangent H (gf_ds_tangent; D where
   gf_ds_loading says unloading, and at the apex), each followed by the return to the yield
   surface gf_mc_return (drift correction). par->flow_rule = GF_FEM_FLOW_COAXIAL: the trial
   state's implicit return gf_mc_return_dilatant instead (no tangent, no sub-increments).
   par->elastic: the predictor only. Uses E, poisson, phi, dilatancy, elastic, flow_rule of
   par. Returns 1 when the point ends plastic (on the cone), else 0.
   Small strain: no Jaumann rotation term (a dynamic code adds sigma w - w sigma itself). */
GFDEF int gf_fem_stress_update(const gf_fem_static_params *par, const gf_real d[9], int substeps,
                               gf_real yield_tol, const gf_real sig0[3], const gf_real deps[3],
                               gf_real sig[3]);
/* The axisymmetric Gauss-point update (geometry GF_GEOMETRY_AXISYMMETRIC): sig = the return of
   the trial sig0 + D deps (D of gf_elastic_matrix_axi; states (rr, zz, rz, tt), strains
   (d_rr, d_zz, 2 d_rz, d_tt)) by the material's rule: COAXIAL gf_mc_return_axi,
   DOUBLE_SHEARING gf_ds_return_axi(sig0, trial, spin 0) (granflow.h; implicit, no
   sub-increments). c = dsig/ddeps (4x4 row-major, NULL allowed). par->elastic: the predictor
   and c = D. Returns 1 when the point ends on the yield surface, 0 otherwise, a negative
   gf_status for bad input (sig, c untouched). */
GFDEF int gf_fem_stress_update_axi(const gf_fem_static_params *par, const gf_real d[16],
                                   const gf_real sig0[4], const gf_real deps[4], gf_real sig[4],
                                   gf_real c[16]);

/* The nonlinear solver of the static filling and the discharge (config field `solver`). */
typedef enum gf_fem_solver {
    GF_FEM_SOLVER_NEWTON = 0,  /* full Newton: the consistent tangent of the returns in the
                                  iteration matrix, refactored every iteration, with a
                                  backtracking line search on the residual (default) */
    GF_FEM_SOLVER_MODIFIED = 1 /* modified Newton: the elastic matrix factored once (per load
                                  step / time step), Anderson-accelerated (the kit before 0.2) */
} gf_fem_solver;

/* The per-point update of the double-shearing rule (config field `ds_update`). */
typedef enum gf_fem_ds_update {
    GF_FEM_DS_DEFAULT = 0,  /* the module's: IMPLICIT in the static fill, FROZEN in the
                               discharge (docs/discharge.md sec. 13: the implicit update fixes
                               the material point, not the discharge's dt convergence, and it
                               changes the flow) */
    GF_FEM_DS_IMPLICIT = 1, /* gf_ds_return: backward Euler with the loading decision taken at
                               the end of the step (elastic, plastic or neutral loading);
                               first order in dt at a material point (tests/test_material_point.c) */
    GF_FEM_DS_FROZEN = 2    /* H or D decided at the start of each (sub)step: the static fill's
                               `substeps` H sub-increments (gf_fem_stress_update), the
                               discharge's step-start loading test (the kit before 0.2) */
} gf_fem_ds_update;

/* Where the iteration of a load step of the static filling starts (config field `start`). */
typedef enum gf_fem_start {
    GF_FEM_START_EXTRAPOLATED = 0, /* the previous step's state extrapolated along the load,
                                      u = (k / (k - 1)) u_(k-1), stuck wall nodes at their
                                      start; where that does not converge, the step's start
                                      u_(k-1) (default; docs/discharge.md sec. 12) */
    GF_FEM_START_STEP = 1          /* the step's start u_(k-1) only (the former start) */
} gf_fem_start;

/* The implicit per-point update with its consistent tangent: sig = the return of the trial
   sig0 + D deps by the material's rule (COAXIAL: gf_mc_return_tangent; DOUBLE_SHEARING:
   gf_ds_return(sig0, trial, spin 0)), c = dsig/ddeps (3x3 row-major, NULL allowed: D on the
   elastic branch, 0 at the apex). par->elastic: the predictor and c = D. Returns 1 when the
   point ends on the cone (plastic or neutral), 0 otherwise, a negative gf_status on bad input
   (sig, c untouched). */
GFDEF int gf_fem_stress_return(const gf_fem_static_params *par, const gf_real d[9],
                               const gf_real sig0[3], const gf_real deps[3], gf_real sig[3],
                               gf_real c[9]);

/* Numerical options: zero = default (applied in gf__fem_static_config_resolve only):
     storage      GF_FEM_BANDED (dense, banded, skyline; skyline factors LDL^T when mu_w = 0)
     node_order   NULL = natural; else new_of_old[nnodes] (e.g. from gf_fem_rcm); the RCM
                  itself is computed by gf_fem_static_create when rcm != 0
     load_steps   1 for elastic, 10 elastic-plastic (gravity and surcharge ramped linearly)
     max_iter     iterations per load step and contact pass: 50 Newton, 2000 modified NR
     rtol         1e-10 (float 1e-3, the rounding floor of the nodal force sums): converged
                  when ||residual||_inf <= rtol * ||f_ext||_inf
     max_passes   20 stick/slip passes per load step
     substeps     8 sub-increments of the H integration in a plastic stress update
     yield_tol    1e-9 (float 1e-4): f(sigma) <= yield_tol * p counts as inside the cone
     anderson     5: Anderson acceleration depth (at most 20) of the modified NR iterations
                  (the fixed point u -> u + A^-1 (f_ext - f_int(u))); negative = plain
                  modified NR
     solver       GF_FEM_SOLVER_NEWTON (full Newton with the consistent tangent and a line
                  search; axisymmetric: the r-weighted K_T with the hoop row, from
                  gf_fem_stress_update_axi's tangent) or GF_FEM_SOLVER_MODIFIED (elastic K +
                  Anderson)
     ds_update    GF_FEM_DS_DEFAULT = GF_FEM_DS_IMPLICIT (gf_ds_return) or GF_FEM_DS_FROZEN
                  (`substeps` H sub-increments); the double-shearing rule only. FROZEN has no
                  consistent tangent: it runs the MODIFIED solver (Newton with the elastic
                  matrix stalled at 50 iterations)
     start        GF_FEM_START_EXTRAPOLATED (each load step from the previous state scaled
                  by the load ratio, an exact solution of the step wherever the returns are
                  homogeneous along it; else from the step's start) or GF_FEM_START_STEP
     monitor      NULL, or called after each residual of the iterations with the load step,
                  the contact pass, the iteration and ||residual||_inf / ||f_ext||_inf (the
                  library never prints; a caller may) */
typedef struct gf_fem_static_config {
    gf_fem_storage storage;
    int rcm;
    const int *node_order;
    int load_steps;
    int max_iter;
    gf_real rtol;
    int max_passes;
    int substeps;
    gf_real yield_tol;
    int anderson;
    gf_fem_solver solver;
    gf_fem_ds_update ds_update;
    void (*monitor)(void *user, int step, int pass, int iteration, gf_real residual);
    void *monitor_user;
    gf_fem_start start;
} gf_fem_static_config;

/* Wall node contact states. */
typedef enum gf_fem_wall_state {
    GF_FEM_WALL_SLIP = 0,   /* friction fully mobilised: R_t = s mu_w R_n */
    GF_FEM_WALL_STICK = 1,  /* adhesion: dut = 0 */
    GF_FEM_WALL_TENSION = 2 /* R_n > 0 (pulls on the wall): no friction */
} gf_fem_wall_state;

typedef struct gf_fem_static {
    const gf_fem_mesh *mesh;  /* not owned; must outlive the solver */
    gf_fem_static_params par;
    gf_fem_static_config cfg; /* resolved */
    int ndof;                 /* equations of the iteration matrix */
    /* results (valid after gf_fem_static_solve) */
    gf_real *u;               /* 2 * nnodes displacements (ux, uy) in x, y (m) */
    gf_real *sigma;           /* 27 * nelems Gauss-point stresses (xx, yy, xy), Pa, tension + */
    gf_real *sigma_hoop;      /* 9 * nelems hoop stresses s_tt (Pa), axisymmetric only (NULL in
                                 plane strain): (sigma[27 e + 3 gp ..], sigma_hoop[9 e + gp]) is
                                 the Gauss point's (rr, zz, rz, tt) state */
    unsigned char *plastic;   /* 9 * nelems: 1 where the point is on the yield surface */
    gf_real *reaction;        /* 2 * nnodes: R = f_int - f_ext in x, y (N/m; zero at free DOFs
                                 up to the residual) */
    int nwall;                /* wall nodes, sorted by the node index */
    int *wall_node;           /* nwall node indices */
    gf_real *wall_sigma_n;    /* nwall: normal pressure, compression positive (Pa) */
    gf_real *wall_sigma_t;    /* nwall: upward friction on the material (Pa) */
    int *wall_state;          /* nwall: GF_FEM_WALL_* */
    int iterations;           /* Newton (or modified NR) iterations in all (one per linear
                                 solve) */
    int factorizations;       /* factorizations of the iteration matrix */
    int residual_evaluations; /* stress updates of the whole mesh (line-search trials count) */
    int contact_passes;       /* stick/slip passes in all */
    int plastic_points;       /* Gauss points on the yield surface at the end */
    gf_real residual;         /* final ||residual||_inf / ||f_ext||_inf */
    gf_real weight;           /* total external vertical load (N/m): rho g area + surcharge */
    /* internal */
    int *kind_;               /* nnodes gf_fem_node_kind */
    gf_real *nrm_, *len_;     /* wall frames */
    int *eq_;                 /* 2 * nnodes equation numbers (negative = constrained) */
    int *wall_of_node_;       /* nnodes: index into wall arrays or -1 */
    int *slip_sign_;          /* nwall: s = +-1 for SLIP nodes */
    gf_real *fext_, *fint_, *du_, *rhs_, *u0_, *sigma0_, *work_, *sigma_hoop0_;
    gf_real *ax_, *hist_; /* the iterate and a copy; the Anderson ring (gf__anderson) */
    gf_real *ctan_;           /* 81 * nelems (axisymmetric 144): the consistent tangent of every
                                 Gauss point */
    gf_real *kel_;            /* 64 * nelems (Newton): the elastic element matrices */
    gf_real *geo_;            /* 117 * nelems: shape functions, derivatives, |J| w per point
                                 (axisymmetric r |J| w) */
    gf_real *rgp_;            /* 9 * nelems: r of every Gauss point (axisymmetric only) */
    unsigned char *plastic0_;
    gf_fem_pattern pattern_;
    gf_fem_matrix a_;
    void *mem_;
    gf_allocator alloc_;
    char why[GF_WHY_SIZE];
} gf_fem_static;

/* Ask, then fill. The size covers the matrix for the chosen storage (skyline: bounded by the
   band of the numbering). Bad parameters -> GF_EINVAL with why (NULL allowed) naming them. */
GFDEF gf_status gf_fem_static_workspace_size(const gf_fem_mesh *m, const gf_fem_static_params *par,
                                             const gf_fem_static_config *cfg, size_t *bytes,
                                             char *why);
GFDEF gf_status gf_fem_static_init(const gf_fem_mesh *m, const gf_fem_static_params *par,
                                   const gf_fem_static_config *cfg, void *buf, size_t bytes,
                                   gf_fem_static *s);
/* Convenience: allocate with alloc (NULL = malloc); cfg->rcm computes an RCM node order first. */
GFDEF gf_status gf_fem_static_create(const gf_fem_mesh *m, const gf_fem_static_params *par,
                                     const gf_fem_static_config *cfg, const gf_allocator *alloc,
                                     gf_fem_static *s);
GFDEF void gf_fem_static_destroy(gf_fem_static *s);
/* The static filling state (sec. 5.6, static case: A = K): load steps, contact passes, modified
   NR. GF_ENOCONV (why says which step/pass) when an iteration limit is hit; the fields then hold
   the last iterate. Frictionless walls (mu_w = 0) run no contact iteration. */
GFDEF gf_status gf_fem_static_solve(gf_fem_static *s);
/* Vertical force balance on the node line j of a generated (structured) mesh, 0 <= j < nrows:
   load_above = external vertical load of the elements above the line (rho g area + surcharge),
   wall_above = upward wall force on the nodes strictly above the line (friction and, on the
   hopper, the vertical part of the normal reaction), section = the consistent nodal section
   force of the elements above the line on its nodes (the discrete "integral of -sigma_yy"
   carried by the section). Equilibrium: section + wall_above = load_above (identity with
   consistent nodal forces up to the solver residual). GF_EUNSUPPORTED for a non-generated
   mesh. */
GFDEF gf_status gf_fem_static_section(const gf_fem_static *s, int j, gf_real *section,
                                      gf_real *wall_above, gf_real *load_above);
/* The same balance from element stresses (an approximation, not an identity): force = -sigma_yy
   integrated across the node line j with the centroid stresses of the element rows below and
   above (their mean; one row at j = 0 or j = nrows), compression positive (N/m); wall_cut = the
   upward wall force above the cut through the line: the nodes strictly above plus half the
   reaction of the wall node on the line (its tributary length straddles the cut). Compare
   force + wall_cut with load_above of gf_fem_static_section. wall_cut may be NULL. */
GFDEF gf_status gf_fem_static_section_centroids(const gf_fem_static *s, int j, gf_real *force,
                                                gf_real *wall_cut);

/* ===== END SECTION: ELEMENTS AND STATIC SILO declarations ===== */

/* =============================================================================================
   BEGIN SECTION: DISCHARGE declarations (dynamic viscous elasto-plastic flow)
   ========================================================================================== */

/* ---- overview --------------------------------------------------------------------------------
   Silo discharge, thesis sec. 5.1, 5.3-5.4, 5.6-5.7: the viscous elasto-plastic double-shearing
   flow of the material on the FIXED (Eulerian) mesh of the static filling state, unknowns the
   nodal velocities a (5.18). Per step (backward Euler, (5.35)):
     Psi(a) = p - M (a - a^n)/dt - Mc(a) a - r(sigma^(n+1)(a)) = 0                    (5.61)
   p = gravity + the released outlet forces (ramped), r = int B^T sigma (5.33), M consistent
   (5.31), Mc = int rho phi^T (v.grad) phi (5.32), and the stress update (5.36)
     sigma_s^(n+1) = sigma_s^n + dt [Hh d - (sigma_s^n w - w sigma_s^n) - v.grad sigma_s^n]
     sigma^(n+1)   = sigma_s^(n+1) + Gv d^(n+1)
   (Hh = the double-shearing H (gf_ds_tangent) at points loading plastically, D elsewhere;
   sigma_s is returned to the yield surface at plastic points (drift) and at elastic points
   whose trial state leaves the cone; Gv d is the viscous stress of (5.3), so the increment of
   sigma is (5.36)'s Hh d dt + G (d^(n+1) - d^n) + tau dt). Solved by full Newton (config
   solver NEWTON, the default where it runs: the coaxial rule and both double-shearing
   updates in the plane), A = -dPsi/da at the iterate with the returns'
   tangents (FROZEN: the drift return's derivative gf_mc_return_derivative times the trial's
   h (Hh Bbar - dsw/dw W - N grad sigma^n)), line search, from an extrapolated first iterate;
   or by modified Newton-Raphson
   (5.63) with one matrix per step, A = M/dt + Mc^n + C + dt K_D, C = int B^T Gv B, K_D the
   ELASTIC stiffness (not K from H: H is indefinite, docs/design.md sec. 6), accelerated by
   Anderson mixing (solver MODIFIED, and the axisymmetric FROZEN double-shearing update);
   converged on the force residual AND the velocity correction (docs/discharge.md
   sec. 13).

   THE MODEL'S LIMITS (stated, not hidden; the measurements behind each: docs/discharge.md):
   - The silo stays full: the mesh is fixed, the top surface is a free (traction-free) boundary
     that the material crosses; there is no density evolution, so the inflow through the top
     is not forced to equal the outflow (gf_fem_discharge.top_flow vs outlet_flow report it).
   - Gv = viscosity * diag(2, 2, 1) (sigma_v = 2 mu d in (xx, yy, 2xy) Voigt form): the thesis
     names the viscous matrix G of (5.3) but does not print it; Table 5.2's mu = 0.001 s MPa
     = 1000 Pa s. The viscous part's own Jaumann/convective terms are dropped (O(mu |d| |w| dt)).
   - Mean-dilatation strain rate (Hughes' B-bar, a deviation from sec. 5.5's plain Q4, on by
     default; cfg.bbar < 0 restores it): the stress update uses d = Bbar v, the Gauss point's
     dilatation rate replaced by the element mean (deviator kept), and A uses int B^T cm Bbar;
     the forces stay int B^T sigma (so the static state is still in equilibrium and opening
     causes no force jump). With 3x3 Gauss the plain quad LOCKS on the isochoric plastic flow
     and "unlocks" through Gauss points driven to the stress-free apex (docs/discharge.md
     sec. 2).
   - tau (the spin and convective terms) is evaluated with the step-start stresses sigma_s^n
     (the nodal values for the gradient: area-weighted element means), which keeps the
     residual linear in a apart from the return to the cone; first order like backward Euler.
   - The loading/unloading decision (H or D) is frozen for a step (docs/design.md sec. 6:
     re-testing it every iterate makes the residual jump and modified NR stall).
   - Mesh: the hopper needs rows about as tall as (at most ~2x) the outlet elements are wide.
     With the generator's default hopper rows (aspect ~7 at the outlet) the discrete system
     arches elastically over the outlet and the flow stops after the ramp: a discretisation
     artefact, not physics.
   - Flow rule (gf_fem_static_params.flow_rule: the material's, for the filling and the flow).
     DOUBLE_SHEARING (default, the thesis): sigma_ring = H d with gf_ds_tangent's H where the
     step-start loading test says loading, D d elsewhere, then the drift correction
     gf_mc_return. Its plastic probe pressures do NOT converge in dt and its steady plastic wall
     pressure is not mesh-converged: the rotation stiffness Gn (negative in every realistic
     state, gf_ds_tangent WARNINGS) switches on and off with the loading decision and jumps
     there (H d != D d at neutral loading unless Gn = G); every treatment of that term tried
     keeps it so (docs/discharge.md sec. 3 ("Flow rule")). COAXIAL: the elastic trial
     sigma^n + dt (D d - tau) and, where it leaves the cone, the implicit return
     gf_mc_return_dilatant along the dilatant flow direction (3.10): the same H without the
     non-coaxial rotation term (its rate limit is H - (Gn - G) b b^T,
     tests/test_return_dilatant.c), i.e. the plastic-potential theory of sec. 2.2 with
     dilatancy nu. It needs no loading test and no tangent, is continuous in d, converges at
     first order in dt and under mesh refinement, and is a different constitutive model, not a
     better integrator of the thesis's (tests/test_fem_discharge_coaxial.c).
   - The outlet axis is the fastest at Table 5.2's viscosity (coaxial rule: at every step;
     double shearing: in window means, not at every step), but that is not a property of the
     model: at mu = 1e4 Pa s the maximum is off the axis on every mesh (docs/discharge.md
     sec. 5).
   - Wall friction (5.6)/(5.14): exact Coulomb by default with a stick/slip/open state per wall
     node kept between iterations and steps: SLIP R_t = s mu_w R_n with s = sign(v_t) (the
     slip-row trick of the static solver in A), STICK v_t = 0 (adhesion, |R_t| <= mu_w |R_n|),
     OPEN where the wall would pull (R_n > 0). States are checked after each converged Newton
     pass and the pass repeated (up to max_passes) when one changes. The optional
     regularisation (friction = GF_FEM_FRICTION_SMOOTH) replaces sign(v_t) by
     v_t / sqrt(v_t^2 + eps^2), eps = smooth_v: it has no adhesion, so a resting silo creeps
     (tests show both).
   - Outlet: closed (frictionless floor v_y = 0, the static constraint) for t < 0, the settle
     phase of settle_time; at t = 0 it opens and the floor reaction forces of the settled state
     (consistent nodal forces, so opening causes no force jump) are applied as external loads
     ramped linearly to zero over ramp_time (sec. 5.7), then the outlet is traction-free.
   - Transition probe (probe 0, GF_FEM_PROBE_SEGMENT): the wall node next to the transition
     corner carries the static corner force concentration and hardly rises on opening, while
     the wall below it does; the segment mean over the top of the hopper wall shows the rise
     (docs/discharge.md sec. 7).

   CIRCULAR SILOS. A static state solved with geometry GF_GEOMETRY_AXISYMMETRIC makes an
   axisymmetric discharge (the geometry, like the flow rule, is the material's: it comes from
   the static solver): the axisymmetric Q4 with r-weighted M, Mc, C and K, the hoop strain rate
   d_tt = v_r / r in the mean-dilatation rate (the element mean of d_rr + d_zz + d_tt), the
   trial (5.36) on (rr, zz, rz, tt) (the hoop direction does not spin; its convective term uses
   the nodal hoop stress) and the implicit returns of granflow.h on three principal stresses
   (COAXIAL gf_mc_return_axi; DOUBLE_SHEARING gf_ds_return_axi with the spin w dt: no frozen
   H; full Newton, its Jacobian with the hoop row, for the coaxial rule and with ds_update
   IMPLICIT), the viscous stress
   mu (2, 2, 1, 2) d. Per radian: outlet_flow and top_flow in
   m^3/(s rad) (int v.n r ds; the silo discharges 2 pi times), reactions N/rad; wall stresses
   and probes in Pa. The hoop parts: sigma_hoop, sigma_s_hoop, strain_rate_hoop
   (docs/axisymmetric.md).

   EXAMPLE (after the static example above, its mesh made with g.nh = 49 hopper rows -- see
   "Mesh" above -- and s solved)
     gf_fem_discharge_params dp = gf_fem_discharge_params_defaults(); // mu 1000 Pa s, ramp 0.2
     gf_fem_discharge d;                                              // NULL config: dt 1e-3
     if (gf_fem_discharge_create(&s, &dp, NULL, NULL, &d) != GF_OK) { puts(d.why); return 1; }
     if (gf_fem_discharge_run(&d, 1.0) != GF_OK) puts(d.why);        // settle, open, 1 s flow
     printf("Q = %g m^2/s, p_transition = %g Pa\n", d.outlet_flow, d.probe_sigma_n[0]);
     gf_fem_discharge_destroy(&d);

   (The thesis equations of this section: the equation index at the top of the header.)
   Deviations: convergence on ||Psi||_inf <= rtol ||p||_inf AND ||da|| <= vtol ||a|| + vabs
   (the thesis tests only ||da||/||a||, which passes while the residual is still large). */

/* Physical scene parameters (no silent defaults; gf_fem_discharge_params_defaults = sec. 5.7). */
typedef struct gf_fem_discharge_params {
    gf_real viscosity;   /* mu of (5.3) (Pa s) >= 0; Table 5.2: 0.001 s MPa = 1000 Pa s */
    gf_real ramp_time;   /* s >= 0: the outlet forces fall linearly to zero over it (0: at once) */
    gf_real settle_time; /* s >= 0: closed-outlet dynamic steps before the opening at t = 0 */
    int keep_closed;     /* nonzero: the outlet never opens (the dynamic state must stay static) */
    gf_real feeder_velocity; /* m/s >= 0: the outflow speed through a FEEDER outlet (mesh tag
                                GF_FEM_TAG_FEEDER, e.g. gf_fem_mesh_wedge): after the opening
                                v.n rises linearly to it over ramp_time (n the outward normal of
                                the outlet edges; at its corners the node moves along the axis or
                                the wall) and the outlet's tangential load stays that of the
                                static state; 0 = the feeder stays shut. Unused without one. */
    const gf_real *feeder_profile; /* NULL (uniform), or nnodes factors: v.n = feeder_velocity *
                                      feeder_profile[n] at the feeder nodes (e.g. the radial flow
                                      of the stress field, gf_fem_wedge_rsf_feeder); copied by
                                      gf_fem_discharge_init (finite, >= 0) */
} gf_fem_discharge_params;

/* Table 5.2 viscosity 1000 Pa s, ramp 0.2 s, settle 0.1 s, outlet opening. */
GFDEF gf_fem_discharge_params gf_fem_discharge_params_defaults(void);

/* Probe 0 ("the hopper wall just below the transition", Figs 5.12-5.13) is the mean normal
   pressure over this fraction of the hopper wall length below the transition, not the nodal
   value of the node next to the transition corner: that node collects the corner's force
   concentration of the static state and hid the rise on opening (docs/discharge.md sec. 7). */
#define GF_FEM_PROBE_SEGMENT GF_R(0.1)

/* Wall friction models. */
typedef enum gf_fem_friction {
    GF_FEM_FRICTION_EXACT = 0, /* Coulomb with stick/slip/open states (default) */
    GF_FEM_FRICTION_SMOOTH = 1 /* regularised sign v_t/sqrt(v_t^2 + smooth_v^2), no adhesion */
} gf_fem_friction;
/* Wall node states during flow (the static GF_FEM_WALL_SLIP/STICK/TENSION values). */
/* noskip bits: turn a skip OFF (for the bench that measures what each skip saves). */
typedef enum gf_fem_noskip {
    GF_FEM_NOSKIP_REST = 1,    /* closed outlet at rest: still assemble and factor A (with M,
                                  Mc) and iterate every step */
    GF_FEM_NOSKIP_PLASTIC = 2, /* evaluate the loading test and H at every Gauss point */
    GF_FEM_NOSKIP_FRICTION = 4 /* run the stick/slip check also on a frictionless wall */
} gf_fem_noskip;

/* Numerical options: zero = default, applied in gf__fem_dis_config_resolve only:
     storage      0 = the static solver's storage (dense, banded, skyline: non-symmetric LU)
     dt           1e-3 s: the step gf_fem_discharge_run uses
     dt_min       dt / 1024: the smallest cut-back step; below it the step fails with a status;
                  at least 1.01 dt / GF_FEM_DIS_MAX_SUBSTEPS (65536: a step ends, see _step)
     max_iter     iterations per contact pass: 300 modified NR, 50 Newton
     rtol         1e-6 (float 10 sqrt(eps) = 3.45e-3): ||Psi||_inf <= rtol ||p||_inf (p = gravity
                  nodal forces). Float: the Newton floor in plastic flow is 5.8e-4 .. 1.1e-3 of
                  the load (measured, tests/test_fem_discharge.c); the former 1e-4 stopped the
                  flow with GF_ENOCONV; 10 sqrt(eps) is 3x above the floor. Elastic problems reach
                  1e-4 in float: set it for a tighter rest (the default leaves ~7.5e-5 m/s)
     vtol, vabs   1e-6, 1e-12 m/s (float 1e-4, 100 eps = 1.19e-5 m/s): ||da||_2 <= vtol ||a||_2
                  + vabs sqrt(n). Float vabs: the velocity-correction floor at rest is ~1e-5
                  m/s (the former 1e-7 did not converge to the elastic steady state)
     anderson     5 (depth of the Anderson mixing, at most 20; negative = plain modified NR)
     max_passes   10 stick/slip passes per step
     friction     GF_FEM_FRICTION_EXACT
     smooth_v     1e-3 m/s (regularisation width of the SMOOTH model)
     convective   on (negative: drop Mc and v.grad sigma, e.g. for a linear test problem)
     mc_in_matrix on (negative: Mc^n not in A)
     bbar         on (negative: the full 3x3-Gauss B in the stress update and A, which locks
                  on the isochoric plastic flow: see THE MODEL'S LIMITS)
     yield_tol    1e-9 (float 1e-4): |f| <= yield_tol * 2p counts as on the cone
     noskip       0 (all skips on; GF_FEM_NOSKIP_* bits turn them off)
     clock        NULL: no timing; else a clock in seconds the solver calls to split its time
                  into assembly/factorisation/solves/residuals (the library never reads a clock
                  itself)
     solver       GF_FEM_SOLVER_NEWTON: full Newton, the iteration matrix the exact Jacobian of
                  the step (the returns' consistent tangent, the spin and convective terms, the
                  convective mass of the iterate) refactored every iteration, line search on
                  ||Psi||_2; GF_FEM_SOLVER_MODIFIED: A = M/dt + Mc^n + C + dt K_D kept for the
                  step, Anderson-accelerated (the former default). The axisymmetric geometry
                  runs NEWTON under the coaxial rule and, with ds_update IMPLICIT, the
                  double-shearing rule (its returns are implicit whichever ds_update)
     ds_update    GF_FEM_DS_DEFAULT = GF_FEM_DS_FROZEN: H or D by the step-start loading test,
                  then the drift return, by `solver` (Newton: its Jacobian through the drift's
                  derivative; the same equations as MODIFIED, so the results agree to the
                  tolerances; docs/discharge.md sec. 14); the axisymmetric discharge returns
                  with gf_ds_return_axi either way and keeps MODIFIED under FROZEN (its Newton
                  cuts back: docs/axisymmetric.md sec. 8);
                  GF_FEM_DS_IMPLICIT: gf_ds_return of the elastic trial (the loading decision at
                  the end of the step) from the advected step-start stress, with Newton
     monitor      NULL, or called after each residual of the iterations with the step count,
                  the contact pass, the iteration and ||Psi||_inf / ||p||_inf */
typedef struct gf_fem_discharge_config {
    gf_fem_storage storage;
    gf_real dt, dt_min;
    int max_iter;
    gf_real rtol, vtol, vabs;
    int anderson;
    int max_passes;
    gf_fem_friction friction;
    gf_real smooth_v;
    int convective;
    int mc_in_matrix;
    int bbar;
    gf_real yield_tol;
    unsigned noskip;      /* OR of gf_fem_noskip bits */
    double (*clock)(void *user);
    void *clock_user;
    gf_fem_solver solver;
    gf_fem_ds_update ds_update;
    void (*monitor)(void *user, int step, int pass, int iteration, gf_real residual);
    void *monitor_user;
} gf_fem_discharge_config;

typedef struct gf_fem_discharge {
    const gf_fem_mesh *mesh;     /* the static solver's mesh (not owned) */
    gf_fem_static_params par;    /* material, from the static solver */
    gf_fem_discharge_params dpar;
    gf_fem_discharge_config cfg; /* resolved */
    int ndof;                    /* equations (open-outlet numbering) */
    gf_real t;                   /* time (s): -settle_time at the start, 0 at the opening */
    gf_real h_last;              /* size of the last accepted (sub)step (s) */
    int opened;                  /* 1 once the outlet has opened */
    /* state (after each accepted step) */
    gf_real *v;                  /* 2 nnodes velocities (x, y) (m/s) */
    gf_real *v_prev;             /* 2 nnodes velocities of the previous accepted step */
    gf_real *sigma;              /* 27 nelems total Gauss-point stresses sigma_s + Gv d (Pa) */
    gf_real *sigma_s;            /* 27 nelems rate-independent part (on or inside the cone) */
    gf_real *strain_rate;        /* 27 nelems d = (dxx, dyy, 2dxy) (1/s) */
    gf_real *sigma_hoop;         /* axisymmetric only (NULL in plane strain), 9 nelems each: the */
    gf_real *sigma_s_hoop;       /* hoop parts of sigma, sigma_s and strain_rate (s_tt Pa, s_tt */
    gf_real *strain_rate_hoop;   /* Pa, d_tt = v_r / r 1/s) */
    unsigned char *plastic;      /* 9 nelems: 1 = loading plastically in the next step (H) */
    gf_real *reaction;           /* 2 nnodes: R = M (a - a^n)/dt + Mc a + r - p (x, y), the
                                    constraint force on the material (zero at free DOFs up to
                                    the residual) */
    gf_real *f_outlet;           /* 2 nnodes: released outlet forces at full magnitude (N/m) */
    int nwall;                   /* wall nodes (open-outlet frames: includes the outlet corner) */
    int *wall_node;              /* nwall node indices, by node index (generated mesh: upward) */
    gf_real *wall_sigma_n;       /* normal pressure on the wall (compression +) (Pa) */
    gf_real *wall_sigma_t;       /* upward friction on the material (Pa) */
    gf_real *wall_vt;            /* tangential velocity (up the wall +) (m/s) */
    int *wall_state;             /* GF_FEM_WALL_SLIP / STICK / TENSION (= open) */
    int probe_wall[2];           /* wall indices: the hopper wall node just below the transition
                                    (the top of probe 0's segment), and the hopper wall node
                                    next to the outlet (-1: none) */
    int probe_nodes[2];          /* wall nodes in each probe: probe 0 is the segment of the
                                    hopper wall within GF_FEM_PROBE_SEGMENT of the hopper wall
                                    length below the transition (at least one node), probe 1
                                    one node */
    gf_real probe_sigma_n[2];    /* sigma_n (Pa): probe 0 the segment's mean (sum of the nodal
                                    normal forces / sum of their lengths), probe 1 the node's */
    gf_real outlet_flow;         /* int_outlet -v_y dx over the half mesh (m^2/s); the full
                                    symmetric silo discharges twice this */
    gf_real top_flow;            /* inflow through the top surface (m^2/s, half mesh) */
    gf_real axis_outlet_speed;   /* |v| at the outlet node on the axis */
    gf_real max_outlet_speed;    /* max |v| over the outlet nodes */
    gf_real step_change;         /* ||a^(n+1) - a^n||_2 / ||a^(n+1)||_2 of the last step */
    gf_real residual;            /* ||Psi||_inf / ||p||_inf at the last accepted step */
    /* counters (in all) */
    int steps, iterations, factorizations, cutbacks, contact_passes, unsettled_steps;
    int plastic_points;          /* Gauss points flagged plastic after the last step */
    int returns;                 /* returns to the cone in the last step's final residual */
    double time_assembly, time_factor, time_solve, time_residual; /* with cfg.clock */
    /* internal */
    int *kind_, *eq_, *wall_of_node_, *slip_sign_, *state0_, *sign0_;
    unsigned char *closed_dof_;  /* 2 nnodes: constrained while the outlet is closed */
    unsigned char *probe_mask_;  /* nwall: 1 = in probe 0's segment */
    gf_real *nrm_, *len_, *fext_, *geo_, *hmat_, *snode_, *sig_s_it_, *d_it_, *sig_it_;
    gf_real *dsdw_, *dsds0_;     /* 27, 81 nelems: ds/dspin, ds/ds0 of the double-shearing
                                    returns (Newton); hmat_ holds ds/dtrial then; FROZEN: hmat_
                                    the step-start H, dsds0_ the drift's ds/dtrial (Newton) */
    gf_real *sig_s_it_h_, *d_it_h_, *sig_it_h_, *snode_h_, *rgp_; /* axisymmetric: hoop, r */
    gf_real *force_, *a_, *da_, *psi_, *a0_, *hist_, *wall_fn0_, *vtmp_, *reaction0_;
    gf_real *vfeed_;             /* 2 nnodes: velocity of the feeder nodes at full speed */
    gf_real fscale_, h_matrix_, feed_;
    int matrix_ok_, matrix_open_, at_rest_, released_, feeder_;
    gf_fem_pattern pattern_;
    gf_fem_matrix a_mat_;
    void *mem_;
    gf_allocator alloc_;
    char why[GF_WHY_SIZE];
} gf_fem_discharge;

/* Ask, then fill. s must be a solved gf_fem_static (its mesh, material, equation order, Gauss
   stresses, reactions and wall states are the initial state; s must outlive nothing: its data
   are copied, only its mesh must outlive the discharge solver). Bad parameters: GF_EINVAL with
   why (NULL allowed). */
GFDEF gf_status gf_fem_discharge_workspace_size(const gf_fem_static *s,
                                                const gf_fem_discharge_params *par,
                                                const gf_fem_discharge_config *cfg,
                                                size_t *bytes, char *why);
GFDEF gf_status gf_fem_discharge_init(const gf_fem_static *s, const gf_fem_discharge_params *par,
                                      const gf_fem_discharge_config *cfg, void *buf, size_t bytes,
                                      gf_fem_discharge *d);
GFDEF gf_status gf_fem_discharge_create(const gf_fem_static *s,
                                        const gf_fem_discharge_params *par,
                                        const gf_fem_discharge_config *cfg,
                                        const gf_allocator *alloc, gf_fem_discharge *d);
GFDEF void gf_fem_discharge_destroy(gf_fem_discharge *d);
/* Advance the time by h > 0 (one backward-Euler step; on failure it is retried as halves, down
   to cfg.dt_min). A step never crosses t = 0 (the opening): h is shortened to land on it.
   h > GF_FEM_DIS_MAX_SUBSTEPS dt_min is refused (GF_EINVAL, nothing done): the cut-back may
   need h / dt_min sub-steps (64 dt at the default dt_min = dt / 1024).
   Returns GF_OK, or GF_ENOCONV / GF_ESINGULAR (why names the step, the equation or the
   residual) with the state of the last accepted step kept; never NaN/Inf. */
GFDEF gf_status gf_fem_discharge_step(gf_fem_discharge *d, gf_real h);
#define GF_FEM_DIS_MAX_SUBSTEPS GF_R(65536.0)
/* Steps of cfg.dt until t_end, landing exactly on the opening t = 0 and on t_end: the step
   that lands is the remainder r if r <= (1 + GF_FEM_DIS_MIN_LAST) dt (so a remainder below
   GF_FEM_DIS_MIN_LAST dt is absorbed into the last full step, never taken as a sliver step of
   its own), else dt; t_end counts as reached within 1e-9 dt + 64 eps (|t| + |t_end|) (the
   rounding of t accumulated over the steps: in float 50 steps of 2e-3 s end 6e-8 s short of
   0.1 s, and that sliver step diverged). */
#define GF_FEM_DIS_MIN_LAST GF_R(0.01)
GFDEF gf_status gf_fem_discharge_run(gf_fem_discharge *d, gf_real t_end);


/* ===== END SECTION: DISCHARGE declarations ===== */

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_FEM_H */

#if defined(GRANFLOW_IMPLEMENTATION) && !defined(GRANFLOW_FEM_IMPL_INCLUDED)
#define GRANFLOW_FEM_IMPL_INCLUDED
#ifdef __cplusplus
extern "C" {
#endif

/* =============================================================================================
   BEGIN SECTION: LINEAR ALGEBRA implementation
   ========================================================================================== */
#include <string.h> /* memset, memcpy */

/* Round a byte count up to 16 so that each array of a workspace starts aligned. */
GF__PRIVATE int gf__la_align16(size_t bytes, size_t *out) {
    size_t r;
    if (!gf_size_add(bytes, 15, &r)) return 0;
    *out = r & ~(size_t)15;
    return 1;
}

/* bytes += align16(count * elem); 0 on overflow. */
GF__PRIVATE int gf__la_grow(size_t *bytes, size_t count, size_t elem) {
    size_t b;
    if (!gf_size_mul(count, elem, &b) || !gf__la_align16(b, &b)) return 0;
    return gf_size_add(*bytes, b, bytes);
}

GF__PRIVATE int gf__la_misaligned(const void *buf) {
    return ((size_t)(const char *)buf & (size_t)7) != 0;
}

/* ---- sparsity pattern ---------------------------------------------------------------------- */
GFDEF gf_status gf_fem_pattern_workspace_size(int n, size_t *bytes, char *why) {
    if (why) why[0] = '\0';
    if (!bytes) {
        gf__why(why, "bytes is NULL");
        return GF_EINVAL;
    }
    *bytes = 0;
    if (n < 1) {
        gf__why(why, "n = %d: need at least one equation", n);
        return GF_EINVAL;
    }
    if (!gf_size_mul((size_t)n, sizeof(int), bytes) || !gf_size_add(*bytes, GF__ALIGN - 1u, bytes)) {
        gf__why(why, "n = %d: the size overflows size_t", n);
        return GF_EINVAL;
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_pattern_init(int n, void *buf, size_t bytes, gf_fem_pattern *p) {
    size_t need;
    int j;
    if (!p) return GF_EINVAL;
    memset(p, 0, sizeof *p);
    if (gf_fem_pattern_workspace_size(n, &need, p->why) != GF_OK) return GF_EINVAL;
    if (!buf || bytes < need) {
        gf__why(p->why, "bytes = %lu < %lu needed for n = %d", (unsigned long)bytes,
                (unsigned long)need, n);
        return GF_ETOOSMALL;
    }
    p->n = n;
    p->first = (int *)(void *)gf__align(buf);
    for (j = 0; j < n; ++j) p->first[j] = j;
    p->bandwidth = 0;
    return GF_OK;
}

GFDEF gf_status gf_fem_pattern_create(int n, const gf_allocator *alloc, gf_fem_pattern *p) {
    size_t bytes;
    void *buf;
    gf_status st;
    if (!p) return GF_EINVAL;
    memset(p, 0, sizeof *p);
    st = gf_fem_pattern_workspace_size(n, &bytes, p->why);
    if (st == GF_OK) st = gf__create_buffer(alloc, bytes, p->why, &buf);
    if (st != GF_OK) return st;
    st = gf_fem_pattern_init(n, buf, bytes, p);
    return gf__create_adopt(st, alloc, buf, 0, &p->mem_, &p->alloc_);
}

GFDEF void gf_fem_pattern_destroy(gf_fem_pattern *p) {
    if (!p) return;
    gf__release_buffer(&p->alloc_, &p->mem_);
    memset(p, 0, sizeof *p);
}

GFDEF gf_status gf_fem_pattern_add_element(gf_fem_pattern *p, int ndof, const int *eq) {
    int a, lo = -1;
    if (!p || !p->first) return GF_EINVAL;
    if (ndof < 0 || (ndof > 0 && !eq)) {
        gf__why(p->why, "ndof = %d or eq NULL", ndof);
        return GF_EINVAL;
    }
    for (a = 0; a < ndof; ++a) {
        if (eq[a] >= p->n) {
            gf__why(p->why, "eq[%d] = %d >= n = %d", a, eq[a], p->n);
            return GF_EINVAL;
        }
        if (eq[a] >= 0 && (lo < 0 || eq[a] < lo)) lo = eq[a];
    }
    if (lo < 0) return GF_OK; /* all constrained */
    for (a = 0; a < ndof; ++a) {
        int e = eq[a];
        if (e >= 0 && p->first[e] > lo) {
            p->first[e] = lo;
            if (e - lo > p->bandwidth) p->bandwidth = e - lo;
        }
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_pattern_add_elements(gf_fem_pattern *p, int nel, int ndof, const int *eq) {
    int e;
    gf_status st;
    if (!p || nel < 0 || ndof < 0 || (nel > 0 && ndof > 0 && !eq)) return GF_EINVAL;
    for (e = 0; e < nel; ++e) {
        st = gf_fem_pattern_add_element(p, ndof, eq + (size_t)e * (size_t)ndof);
        if (st != GF_OK) {
            char inner[128];
            memcpy(inner, p->why, sizeof inner);
            inner[100] = '\0';
            gf__why(p->why, "element %d: %s", e, inner);
            return st;
        }
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_pattern_add(gf_fem_pattern *p, int i, int j) {
    int eq[2];
    eq[0] = i;
    eq[1] = j;
    return gf_fem_pattern_add_element(p, 2, eq);
}

GFDEF void gf_fem_pattern_profile(const gf_fem_pattern *p, size_t *profile, double *flops) {
    size_t prof = 0;
    double fl = 0.0;
    int j;
    if (p && p->first) {
        for (j = 0; j < p->n; ++j) {
            size_t h = (size_t)(j - p->first[j]) + 1;
            prof += h;
            fl += (double)h * (double)h;
        }
    }
    if (profile) *profile = prof;
    if (flops) *flops = fl;
}

/* ---- matrix: sizes ---------------------------------------------------------------------------- */
typedef struct gf__la_shape {
    gf_fem_storage storage;
    int symmetric, n, bw;
    size_t nreal;    /* reals in the value arrays together */
    size_t profile;  /* skyline: sum of heights */
    gf_real tol;
} gf__la_shape;

GF__PRIVATE gf_status gf__la_shape_of(const gf_fem_matrix_params *d, const gf_fem_matrix_config *cfg,
                                      gf__la_shape *s, size_t *bytes, char *why) {
    size_t b = GF__ALIGN - 1u; /* slack: any caller alignment */
    gf_fem_matrix_config c0;
    memset(s, 0, sizeof *s);
    if (!d) {
        gf__why(why, "par is NULL");
        return GF_EINVAL;
    }
    if (!cfg) {
        memset(&c0, 0, sizeof c0);
        cfg = &c0;
    }
    s->storage = cfg->storage == GF_FEM_STORAGE_DEFAULT ? GF_FEM_SKYLINE : cfg->storage;
    s->symmetric = d->symmetric != 0;
    if (s->storage != GF_FEM_DENSE && s->storage != GF_FEM_BANDED && s->storage != GF_FEM_SKYLINE) {
        gf__why(why, "cfg.storage = %d is not a gf_fem_storage", (int)cfg->storage);
        return GF_EINVAL;
    }
    if (d->pattern) {
        if (!d->pattern->first || d->pattern->n < 1) {
            gf__why(why, "par.pattern is not initialised");
            return GF_EINVAL;
        }
        s->n = d->pattern->n;
        s->bw = d->pattern->bandwidth;
    } else {
        if (s->storage == GF_FEM_SKYLINE) {
            gf__why(why, "skyline storage needs par.pattern");
            return GF_EINVAL;
        }
        s->n = d->n;
        s->bw = s->storage == GF_FEM_BANDED ? d->bandwidth : 0;
        if (s->n < 1 || s->bw < 0 || s->bw >= s->n) {
            gf__why(why, "par.n = %d, par.bandwidth = %d: need n >= 1, 0 <= bandwidth < n",
                    d->n, d->bandwidth);
            return GF_EINVAL;
        }
    }
    if (!(cfg->pivot_tol == cfg->pivot_tol)) {
        gf__why(why, "cfg.pivot_tol is NaN");
        return GF_EINVAL;
    }
    s->tol = cfg->pivot_tol == GF_R(0.0) ? GF_R(100.0) * GF_REAL_EPSILON
             : cfg->pivot_tol < GF_R(0.0) ? GF_R(0.0) : cfg->pivot_tol;
    if (s->storage == GF_FEM_DENSE) {
        if (!gf_size_mul((size_t)s->n, (size_t)s->n, &s->nreal)) goto overflow;
        s->profile = (size_t)s->n * ((size_t)s->n + 1) / 2;
    } else if (s->storage == GF_FEM_BANDED) {
        size_t ldab = 3 * (size_t)s->bw + 1;
        if (!gf_size_mul(ldab, (size_t)s->n, &s->nreal)) goto overflow;
        s->profile = (size_t)s->n * ((size_t)s->bw + 1) -
                     (size_t)s->bw * ((size_t)s->bw + 1) / 2;
    } else {
        gf_fem_pattern_profile(d->pattern, &s->profile, NULL);
        s->nreal = s->profile;
        if (!s->symmetric && !gf_size_mul(s->profile, 2, &s->nreal)) goto overflow;
    }
    if (!gf__la_grow(&b, s->nreal, sizeof(gf_real))) goto overflow;
    if (s->storage == GF_FEM_SKYLINE) {
        if (!gf__la_grow(&b, (size_t)s->n, sizeof(size_t))) goto overflow;
    }
    if (!gf__la_grow(&b, (size_t)s->n, sizeof(int))) goto overflow;
    if (bytes) *bytes = b;
    return GF_OK;
overflow:
    gf__why(why, "storage size overflows size_t (n = %d)", s->n);
    return GF_EINVAL;
}

GFDEF gf_status gf_fem_matrix_workspace_size(const gf_fem_matrix_params *par,
                                             const gf_fem_matrix_config *cfg, size_t *bytes,
                                             char *why) {
    gf__la_shape s;
    if (why) why[0] = '\0';
    if (!bytes) {
        gf__why(why, "bytes is NULL");
        return GF_EINVAL;
    }
    *bytes = 0;
    return gf__la_shape_of(par, cfg, &s, bytes, why);
}

GFDEF gf_status gf_fem_matrix_init(const gf_fem_matrix_params *par, const gf_fem_matrix_config *cfg,
                                   void *buf, size_t bytes, gf_fem_matrix *m) {
    gf__la_shape s;
    size_t need, b;
    char *p;
    gf_status st;
    if (!m) return GF_EINVAL;
    memset(m, 0, sizeof *m);
    st = gf__la_shape_of(par, cfg, &s, &need, m->why);
    if (st != GF_OK) return st;
    if (!buf || bytes < need) {
        gf__why(m->why, "bytes = %lu < %lu needed", (unsigned long)bytes, (unsigned long)need);
        return GF_ETOOSMALL;
    }
    p = (char *)gf__align(buf);
    m->storage = s.storage;
    m->symmetric = s.symmetric;
    m->n = s.n;
    m->pivot_tol = s.tol;
    m->profile = s.profile;
    m->a = (gf_real *)(void *)p;
    b = 0;
    gf__la_grow(&b, s.nreal, sizeof(gf_real));
    p += b;
    if (s.storage == GF_FEM_SKYLINE) {
        size_t start = 0;
        int j;
        const int *first = par->pattern->first;
        m->u = m->a;
        m->l = s.symmetric ? NULL : m->a + s.profile;
        m->stored = s.profile;
        m->off = (size_t *)(void *)p;
        b = 0;
        gf__la_grow(&b, (size_t)s.n, sizeof(size_t));
        p += b;
        m->first = (int *)(void *)p;
        for (j = 0; j < s.n; ++j) {
            m->first[j] = first[j];
            m->off[j] = start - (size_t)first[j]; /* start >= j >= first[j]: no wrap */
            start += (size_t)(j - first[j]) + 1;
        }
    } else {
        m->stored = s.nreal;
        m->ipiv = (int *)(void *)p;
        if (s.storage == GF_FEM_BANDED) {
            m->kl = m->ku = s.bw;
            m->ldab = 2 * s.bw + s.bw + 1;
        }
    }
    gf_fem_matrix_zero(m);
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_create(const gf_fem_matrix_params *par, const gf_fem_matrix_config *cfg,
                                     const gf_allocator *alloc, gf_fem_matrix *m) {
    size_t bytes;
    void *buf;
    gf_status st;
    if (!m) return GF_EINVAL;
    memset(m, 0, sizeof *m);
    st = gf_fem_matrix_workspace_size(par, cfg, &bytes, m->why);
    if (st == GF_OK) st = gf__create_buffer(alloc, bytes, m->why, &buf);
    if (st != GF_OK) return st;
    st = gf_fem_matrix_init(par, cfg, buf, bytes, m);
    return gf__create_adopt(st, alloc, buf, 0, &m->mem_, &m->alloc_);
}

GFDEF void gf_fem_matrix_destroy(gf_fem_matrix *m) {
    if (!m) return;
    gf__release_buffer(&m->alloc_, &m->mem_);
    memset(m, 0, sizeof *m);
}

/* Number of reals in the value arrays. */
GF__PRIVATE size_t gf__la_nvalues(const gf_fem_matrix *m) {
    if (m->storage == GF_FEM_SKYLINE) return m->l ? 2 * m->stored : m->stored;
    return m->stored;
}

GFDEF void gf_fem_matrix_zero(gf_fem_matrix *m) {
    size_t k, nv;
    if (!m || !m->a) return;
    nv = gf__la_nvalues(m);
    for (k = 0; k < nv; ++k) m->a[k] = GF_R(0.0);
    m->factored = 0;
    memset(&m->info, 0, sizeof m->info);
}

GFDEF gf_status gf_fem_matrix_copy(gf_fem_matrix *dst, const gf_fem_matrix *src) {
    int j;
    if (!dst || !src || !dst->a || !src->a) return GF_EINVAL;
    if (dst->storage != src->storage || dst->n != src->n || dst->symmetric != src->symmetric ||
        dst->stored != src->stored || dst->kl != src->kl) {
        gf__why(dst->why, "copy: storage, n, symmetry or shape differ");
        return GF_EINVAL;
    }
    if (src->storage == GF_FEM_SKYLINE)
        for (j = 0; j < src->n; ++j)
            if (dst->first[j] != src->first[j]) {
                gf__why(dst->why, "copy: skyline profiles differ at column %d", j);
                return GF_EINVAL;
            }
    memcpy(dst->a, src->a, gf__la_nvalues(src) * sizeof(gf_real));
    if (src->ipiv) memcpy(dst->ipiv, src->ipiv, (size_t)src->n * sizeof(int));
    dst->factored = src->factored;
    dst->info = src->info;
    return GF_OK;
}

/* ---- matrix: entries ----------------------------------------------------------------------- */
/* Where A(i,j) is stored, or NULL outside the storage (0 <= i, j < n assumed). Symmetric skyline
   maps the lower triangle to the upper. */
GF__PRIVATE gf_real *gf__la_ref(const gf_fem_matrix *m, int i, int j) {
    switch (m->storage) {
    case GF_FEM_DENSE:
        return m->a + (size_t)i * (size_t)m->n + (size_t)j;
    case GF_FEM_BANDED:
        if (i - j > m->kl || j - i > m->ku) return NULL;
        return m->a + (size_t)(m->kl + m->ku + i - j) + (size_t)j * (size_t)m->ldab;
    default:
        if (i > j && m->symmetric) {
            int t = i;
            i = j;
            j = t;
        }
        if (i <= j) return i < m->first[j] ? NULL : m->u + m->off[j] + (size_t)i;
        return j < m->first[i] ? NULL : m->l + m->off[i] + (size_t)j;
    }
}

GFDEF gf_status gf_fem_matrix_add_element(gf_fem_matrix *m, int ndof, const int *eq,
                                          const gf_real *ke) {
    int a, b;
    if (!m || !m->a || ndof < 0 || (ndof > 0 && (!eq || !ke))) return GF_EINVAL;
    if (m->factored) {
        gf__why(m->why, "add_element on a factored matrix: call gf_fem_matrix_zero first");
        return GF_EINVAL;
    }
    for (a = 0; a < ndof; ++a)
        if (eq[a] >= m->n) {
            gf__why(m->why, "eq[%d] = %d >= n = %d", a, eq[a], m->n);
            return GF_EINVAL;
        }
    for (a = 0; a < ndof; ++a) {
        int i = eq[a];
        const gf_real *row = ke + (size_t)a * (size_t)ndof;
        if (i < 0) continue;
        for (b = 0; b < ndof; ++b) {
            int j = eq[b];
            gf_real *r;
            if (j < 0) continue;
            if (m->symmetric && m->storage == GF_FEM_SKYLINE && i > j) continue;
            r = gf__la_ref(m, i, j);
            if (!r) {
                gf__why(m->why, "entry (%d,%d) is outside the pattern (element dofs %d,%d)", i,
                        j, a, b);
                return GF_EINVAL;
            }
            *r += row[b];
        }
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_add(gf_fem_matrix *m, int i, int j, gf_real v) {
    gf_real *r;
    if (!m || !m->a) return GF_EINVAL;
    if (i < 0 || j < 0 || i >= m->n || j >= m->n) {
        gf__why(m->why, "entry (%d,%d) outside 0..%d", i, j, m->n - 1);
        return GF_EINVAL;
    }
    if (m->factored) {
        gf__why(m->why, "add on a factored matrix: call gf_fem_matrix_zero first");
        return GF_EINVAL;
    }
    r = gf__la_ref(m, i, j);
    if (!r) {
        gf__why(m->why, "entry (%d,%d) is outside the pattern", i, j);
        return GF_EINVAL;
    }
    *r += v;
    if (m->symmetric && i != j && m->storage != GF_FEM_SKYLINE) *gf__la_ref(m, j, i) += v;
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_get(const gf_fem_matrix *m, int i, int j, gf_real *v) {
    const gf_real *r;
    if (!m || !m->a || !v) return GF_EINVAL;
    *v = GF_R(0.0);
    if (i < 0 || j < 0 || i >= m->n || j >= m->n || m->factored) return GF_EINVAL;
    r = gf__la_ref(m, i, j);
    if (r) *v = *r;
    return GF_OK;
}

/* Dot product of two contiguous arrays; four partial sums let the compiler pipeline (and
   vectorise) the loop: this is the inner loop of the skyline factorisation. */
GF__PRIVATE gf_real gf__la_dot(const gf_real *x, const gf_real *y, int len) {
    gf_real s0 = GF_R(0.0), s1 = GF_R(0.0), s2 = GF_R(0.0), s3 = GF_R(0.0);
    int k = 0;
    for (; k + 4 <= len; k += 4) {
        s0 += x[k] * y[k];
        s1 += x[k + 1] * y[k + 1];
        s2 += x[k + 2] * y[k + 2];
        s3 += x[k + 3] * y[k + 3];
    }
    for (; k < len; ++k) s0 += x[k] * y[k];
    return (s0 + s2) + (s1 + s3);
}

GFDEF gf_status gf_fem_matrix_mul(const gf_fem_matrix *m, const gf_real *x, gf_real *y) {
    int n, i, j;
    if (!m || !m->a || !x || !y) return GF_EINVAL;
    if (m->factored) return GF_EINVAL;
    n = m->n;
    switch (m->storage) {
    case GF_FEM_DENSE:
        for (i = 0; i < n; ++i) y[i] = gf__la_dot(m->a + (size_t)i * (size_t)n, x, n);
        break;
    case GF_FEM_BANDED:
        for (i = 0; i < n; ++i) y[i] = GF_R(0.0);
        for (j = 0; j < n; ++j) {
            int i0 = j - m->ku < 0 ? 0 : j - m->ku, i1 = j + m->kl > n - 1 ? n - 1 : j + m->kl;
            const gf_real *col = m->a + (size_t)j * (size_t)(m->ldab - 1) + (size_t)(m->kl + m->ku); /* j ldab + kl + ku - j without a negative size_t */
            gf_real xj = x[j];
            for (i = i0; i <= i1; ++i) y[i] += col[i] * xj;
        }
        break;
    default:
        for (j = 0; j < n; ++j) {
            int f = m->first[j];
            const gf_real *uj = m->u + m->off[j];
            const gf_real *lj = m->l ? m->l + m->off[j] : uj;
            gf_real xj = x[j];
            y[j] = gf__la_dot(lj + f, x + f, j - f) + uj[j] * xj;
            for (i = f; i < j; ++i) y[i] += uj[i] * xj;
        }
        break;
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_residual(const gf_fem_matrix *m, const gf_real *x,
                                       const gf_real *b, gf_real *r, gf_real *norm_inf) {
    gf_real *y = r, nrm = GF_R(0.0);
    int i;
    gf_status st;
    if (!m || !x || !b || !r || !norm_inf) return GF_EINVAL;
    *norm_inf = GF_R(0.0);
    st = gf_fem_matrix_mul(m, x, y);
    if (st != GF_OK) return st;
    for (i = 0; i < m->n; ++i) {
        y[i] = b[i] - y[i];
        if (!GF_ISFINITE(y[i])) return GF_ENONFINITE;
        if (GF_FABS(y[i]) > nrm) nrm = GF_FABS(y[i]);
    }
    *norm_inf = nrm;
    return GF_OK;
}

/* ---- factorisation ----------------------------------------------------------------------------- */
/* max |A| over the stored values; GF_ENONFINITE naming the first non-finite entry. */
GF__PRIVATE gf_status gf__la_scan(gf_fem_matrix *m, gf_real *anorm) {
    int n = m->n, i, j;
    gf_real mx = GF_R(0.0);
    for (j = 0; j < n; ++j) {
        int i0, i1;
        const gf_real *col;
        size_t stride = 1;
        if (m->storage == GF_FEM_DENSE) {
            i0 = 0;
            i1 = n - 1;
            col = m->a + (size_t)j;
            stride = (size_t)n;
            for (i = i0; i <= i1; ++i) {
                gf_real v = col[(size_t)i * stride];
                if (!GF_ISFINITE(v)) goto bad;
                if (GF_FABS(v) > mx) mx = GF_FABS(v);
            }
        } else if (m->storage == GF_FEM_BANDED) {
            i0 = j - m->ku < 0 ? 0 : j - m->ku;
            i1 = j + m->kl > n - 1 ? n - 1 : j + m->kl;
            col = m->a + (size_t)j * (size_t)(m->ldab - 1) + (size_t)(m->kl + m->ku); /* no negative size_t */
            for (i = i0; i <= i1; ++i) {
                if (!GF_ISFINITE(col[i])) goto bad;
                if (GF_FABS(col[i]) > mx) mx = GF_FABS(col[i]);
            }
        } else {
            const gf_real *uj = m->u + m->off[j];
            for (i = m->first[j]; i <= j; ++i) {
                if (!GF_ISFINITE(uj[i])) goto bad;
                if (GF_FABS(uj[i]) > mx) mx = GF_FABS(uj[i]);
            }
            if (m->l) {
                const gf_real *lj = m->l + m->off[j];
                for (i = m->first[j]; i < j; ++i) {
                    if (!GF_ISFINITE(lj[i])) {
                        gf__why(m->why, "entry (%d,%d) is not finite", j, i);
                        return GF_ENONFINITE;
                    }
                    if (GF_FABS(lj[i]) > mx) mx = GF_FABS(lj[i]);
                }
            }
        }
        continue;
    bad:
        gf__why(m->why, "entry (%d,%d) is not finite", i, j);
        return GF_ENONFINITE;
    }
    *anorm = mx;
    return GF_OK;
}

/* Record one pivot in the info; GF_ESINGULAR if it is below the guard. */
GF__PRIVATE gf_status gf__la_pivot(gf_fem_matrix *m, gf_fem_factor_info *f, int eq, gf_real p) {
    gf_real ap = GF_FABS(p);
    if (!(ap > m->pivot_tol * f->anorm) || !GF_ISFINITE(p)) {
        f->pivot_min = ap;
        f->pivot_min_eq = eq;
        gf__why(m->why, "pivot %.3g at equation %d <= %.3g * max|A| = %.3g: singular or "
                "needs pivoting", (double)p, eq, (double)m->pivot_tol, (double)f->anorm);
        return GF_ESINGULAR;
    }
    if (eq == 0 || ap < f->pivot_min) {
        f->pivot_min = ap;
        f->pivot_min_eq = eq;
    }
    if (ap > f->pivot_max) f->pivot_max = ap;
    if (p < GF_R(0.0)) f->negative_pivots++;
    return GF_OK;
}

/* Dense LU with partial pivoting, row-major, right-looking (Golub & Van Loan alg. 3.4.1). */
GF__PRIVATE gf_status gf__la_dense_lu(gf_fem_matrix *m, gf_fem_factor_info *f) {
    int n = m->n, i, j, k;
    gf_real *a = m->a, umax = GF_R(0.0);
    double flops = 0.0;
    for (k = 0; k < n; ++k) {
        int p = k;
        gf_real best = GF_FABS(a[(size_t)k * (size_t)n + (size_t)k]), inv;
        gf_real *rk;
        gf_status st;
        for (i = k + 1; i < n; ++i) {
            gf_real v = GF_FABS(a[(size_t)i * (size_t)n + (size_t)k]);
            if (v > best) {
                best = v;
                p = i;
            }
        }
        m->ipiv[k] = p;
        if (p != k) {
            gf_real *rp = a + (size_t)p * (size_t)n, *rq = a + (size_t)k * (size_t)n;
            for (j = 0; j < n; ++j) {
                gf_real t = rp[j];
                rp[j] = rq[j];
                rq[j] = t;
            }
        }
        rk = a + (size_t)k * (size_t)n;
        st = gf__la_pivot(m, f, k, rk[k]);
        if (st != GF_OK) return st;
        for (j = k; j < n; ++j)
            if (GF_FABS(rk[j]) > umax) umax = GF_FABS(rk[j]);
        inv = GF_R(1.0) / rk[k];
        for (i = k + 1; i < n; ++i) {
            gf_real *ri = a + (size_t)i * (size_t)n;
            gf_real lik = ri[k] * inv;
            ri[k] = lik;
            if (lik != GF_R(0.0)) { /* zero multipliers (sparse FE rows) cost nothing */
                for (j = k + 1; j < n; ++j) ri[j] -= lik * rk[j];
                flops += 2.0 * (double)(n - 1 - k);
            }
        }
    }
    f->growth = f->anorm > GF_R(0.0) ? umax / f->anorm : GF_R(0.0);
    f->flops = flops; /* operations done; a full matrix: 2/3 n^3 */
    return GF_OK;
}

/* Banded LU with partial pivoting: LAPACK dgbtf2 (unblocked), 0-based. Element (r,c) of the
   working matrix sits at ab[kv + r + c*(ldab-1)], kv = kl + ku, so a row has stride ldab-1. */
GF__PRIVATE gf_status gf__la_band_lu(gf_fem_matrix *m, gf_fem_factor_info *f) {
    int n = m->n, kl = m->kl, kv = m->kl + m->ku, j, t, c, ju = 0;
    size_t ldab = (size_t)m->ldab, rs = ldab - 1;
    gf_real *ab = m->a, umax = GF_R(0.0);
    double flops = 0.0;
    /* the fill rows must start zero (they do after zero/assembly; also after copy of an
       unfactored matrix) */
    for (j = 0; j < n; ++j) {
        int km = kl < n - 1 - j ? kl : n - 1 - j, jp = 0;
        gf_real *colj = ab + (size_t)kv + (size_t)j * ldab; /* colj[t] = A(j+t, j) */
        gf_real best = GF_FABS(colj[0]), inv, piv;
        gf_status st;
        if (j + kv < n) /* fill-in column j+kv starts zero */
            for (t = 0; t < kl; ++t) ab[(size_t)t + (size_t)(j + kv) * ldab] = GF_R(0.0);
        for (t = 1; t <= km; ++t)
            if (GF_FABS(colj[t]) > best) {
                best = GF_FABS(colj[t]);
                jp = t;
            }
        m->ipiv[j] = j + jp;
        {
            int jmax = j + m->ku + jp < n - 1 ? j + m->ku + jp : n - 1;
            if (jmax > ju) ju = jmax;
        }
        if (jp != 0) /* swap rows j and j+jp over columns j..ju */
            for (c = j; c <= ju; ++c) {
                gf_real *x = ab + (size_t)kv + (size_t)j + (size_t)c * rs;
                gf_real tmp = x[0];
                x[0] = x[jp];
                x[jp] = tmp;
            }
        piv = colj[0];
        st = gf__la_pivot(m, f, j, piv);
        if (st != GF_OK) return st;
        for (c = j; c <= ju; ++c) {
            gf_real v = GF_FABS(ab[(size_t)kv + (size_t)j + (size_t)c * rs]);
            if (v > umax) umax = v;
        }
        if (km > 0) {
            inv = GF_R(1.0) / piv;
            for (t = 1; t <= km; ++t) colj[t] *= inv;
            for (c = j + 1; c <= ju; ++c) {
                gf_real *x = ab + (size_t)kv + (size_t)j + (size_t)c * rs; /* x[t] = A(j+t,c) */
                gf_real ujc = x[0];
                if (ujc != GF_R(0.0))
                    for (t = 1; t <= km; ++t) x[t] -= colj[t] * ujc;
            }
            flops += (double)km + 2.0 * (double)km * (double)(ju - j);
        }
    }
    f->growth = f->anorm > GF_R(0.0) ? umax / f->anorm : GF_R(0.0);
    f->flops = flops;
    return GF_OK;
}

/* Skyline Crout LU without pivoting (non-symmetric values, symmetric profile). Column j of U
   and row j of L are computed together, left to right:
     U(i,j) = A(i,j) - sum_k L(i,k) U(k,j),             first[j] <= i <= j,
     L(j,i) = (A(j,i) - sum_k L(j,k) U(k,i)) / U(i,i),  first[j] <= i < j,
   k over max(first[i], first[j]) .. i-1: the overlap of the two envelopes. Both sums run over
   contiguous memory (column i of U and row i of L share the offsets): no index arithmetic in the
   inner loop, and every loop stays inside the envelope.
   Speed: GF__SKY_BLOCK consecutive columns are computed together for the rows above them, so
   each column i of U / row i of L is loaded once per block instead of once per column (the
   envelope of a big mesh does not fit in cache: this cuts the memory traffic by the block size),
   with 2 x GF__SKY_BLOCK independent sums in flight. The block's own small triangle is then
   done column by column. */
#define GF__SKY_BLOCK 4
#define GF__ANDERSON_MAX 20 /* the deepest Anderson history (gf__anderson) */

/* U(i,j) and L(j,i) of one column j from the overlap k0..i-1; dinv = 1/U(i,i). */
GF__PRIVATE void gf__la_lu_pair(const gf_real *ui, const gf_real *li, gf_real *uj, gf_real *lj,
                                int k0, int i, gf_real dinv) {
    gf_real su0 = GF_R(0.0), su1 = GF_R(0.0), sl0 = GF_R(0.0), sl1 = GF_R(0.0);
    int k;
    for (k = k0; k + 2 <= i; k += 2) {
        su0 += li[k] * uj[k];
        sl0 += lj[k] * ui[k];
        su1 += li[k + 1] * uj[k + 1];
        sl1 += lj[k + 1] * ui[k + 1];
    }
    if (k < i) {
        su0 += li[k] * uj[k];
        sl0 += lj[k] * ui[k];
    }
    uj[i] -= su0 + su1;
    lj[i] = (lj[i] - (sl0 + sl1)) * dinv;
}

GF__PRIVATE gf_status gf__la_sky_lu(gf_fem_matrix *m, gf_fem_factor_info *f) {
    int n = m->n, i, j0, b;
    const int *first = m->first;
    const size_t *off = m->off;
    gf_real *u = m->u, *l = m->l;
    double flops = 0.0;
    gf_status st;
    for (j0 = 0; j0 < n; j0 += GF__SKY_BLOCK) {
        int nb = n - j0 < GF__SKY_BLOCK ? n - j0 : GF__SKY_BLOCK, fb[GF__SKY_BLOCK], fmin, fmax;
        gf_real *ub[GF__SKY_BLOCK], *lb[GF__SKY_BLOCK];
        fmin = fmax = first[j0];
        for (b = 0; b < nb; ++b) {
            fb[b] = first[j0 + b];
            ub[b] = u + off[j0 + b];
            lb[b] = l + off[j0 + b];
            if (fb[b] < fmin) fmin = fb[b];
            if (fb[b] > fmax) fmax = fb[b];
        }
        /* rows above the block */
        for (i = fmin; i < j0; ++i) {
            int fi = first[i];
            const gf_real *ui = u + off[i], *li = l + off[i];
            gf_real dinv = GF_R(1.0) / ui[i];
            if (nb == 4 && i >= fmax) { /* all four columns reach row i: one pass over col i */
                gf_real *u0 = ub[0], *u1 = ub[1], *u2 = ub[2], *u3 = ub[3];
                gf_real *l0 = lb[0], *l1 = lb[1], *l2 = lb[2], *l3 = lb[3];
                int s0 = fi > fb[0] ? fi : fb[0], s1 = fi > fb[1] ? fi : fb[1];
                int s2 = fi > fb[2] ? fi : fb[2], s3 = fi > fb[3] ? fi : fb[3], S = s0, k;
                gf_real su0 = GF_R(0.0), su1 = GF_R(0.0), su2 = GF_R(0.0), su3 = GF_R(0.0);
                gf_real sl0 = GF_R(0.0), sl1 = GF_R(0.0), sl2 = GF_R(0.0), sl3 = GF_R(0.0);
                if (s1 > S) S = s1;
                if (s2 > S) S = s2;
                if (s3 > S) S = s3;
                for (k = S; k < i; ++k) { /* common overlap */
                    gf_real a = li[k], c = ui[k];
                    su0 += a * u0[k];
                    sl0 += l0[k] * c;
                    su1 += a * u1[k];
                    sl1 += l1[k] * c;
                    su2 += a * u2[k];
                    sl2 += l2[k] * c;
                    su3 += a * u3[k];
                    sl3 += l3[k] * c;
                }
                /* columns that start higher than the others: their extra part alone */
                if (s0 < S) {
                    su0 += gf__la_dot(li + s0, u0 + s0, S - s0);
                    sl0 += gf__la_dot(l0 + s0, ui + s0, S - s0);
                }
                if (s1 < S) {
                    su1 += gf__la_dot(li + s1, u1 + s1, S - s1);
                    sl1 += gf__la_dot(l1 + s1, ui + s1, S - s1);
                }
                if (s2 < S) {
                    su2 += gf__la_dot(li + s2, u2 + s2, S - s2);
                    sl2 += gf__la_dot(l2 + s2, ui + s2, S - s2);
                }
                if (s3 < S) {
                    su3 += gf__la_dot(li + s3, u3 + s3, S - s3);
                    sl3 += gf__la_dot(l3 + s3, ui + s3, S - s3);
                }
                u0[i] -= su0;
                u1[i] -= su1;
                u2[i] -= su2;
                u3[i] -= su3;
                l0[i] = (l0[i] - sl0) * dinv;
                l1[i] = (l1[i] - sl1) * dinv;
                l2[i] = (l2[i] - sl2) * dinv;
                l3[i] = (l3[i] - sl3) * dinv;
                flops += 4.0 * (double)(4 * i - s0 - s1 - s2 - s3) + 4.0;
            } else {
                for (b = 0; b < nb; ++b)
                    if (i >= fb[b]) {
                        int k0 = fi > fb[b] ? fi : fb[b];
                        gf__la_lu_pair(ui, li, ub[b], lb[b], k0, i, dinv);
                        flops += 4.0 * (double)(i - k0) + 1.0;
                    }
            }
        }
        /* the block's own triangle, column by column, then each pivot */
        for (b = 0; b < nb; ++b) {
            int j = j0 + b;
            for (i = fb[b] > j0 ? fb[b] : j0; i < j; ++i) {
                int fi = first[i], k0 = fi > fb[b] ? fi : fb[b];
                const gf_real *ui = u + off[i];
                gf__la_lu_pair(ui, l + off[i], ub[b], lb[b], k0, i, GF_R(1.0) / ui[i]);
                flops += 4.0 * (double)(i - k0) + 1.0;
            }
            ub[b][j] -= gf__la_dot(lb[b] + fb[b], ub[b] + fb[b], j - fb[b]);
            flops += 2.0 * (double)(j - fb[b]);
            st = gf__la_pivot(m, f, j, ub[b][j]);
            if (st != GF_OK) return st;
        }
    }
    f->flops = flops;
    {
        gf_real umax = GF_R(0.0);
        size_t k;
        for (k = 0; k < m->stored; ++k)
            if (GF_FABS(u[k]) > umax) umax = GF_FABS(u[k]);
        f->growth = f->anorm > GF_R(0.0) ? umax / f->anorm : GF_R(0.0);
    }
    return GF_OK;
}

/* Skyline LDL^T (active column, Bathe's COLSOL): for column j
     g_ij = A(i,j) - sum_k L(k,i) g_kj,  first[j] < i < j   (column j keeps g while it grows)
     L(i,j) = g_ij / d_i,  d_j = A(j,j) - sum_i L(i,j) g_ij.
   Column i holds L^T (unit, above its diagonal) and d_i on the diagonal. Blocked like the LU:
   the rows above a block of GF__SKY_BLOCK columns are done for all of them in one pass. */
GF__PRIVATE gf_status gf__la_sky_ldlt(gf_fem_matrix *m, gf_fem_factor_info *f) {
    int n = m->n, i, j0, b;
    const int *first = m->first;
    const size_t *off = m->off;
    gf_real *u = m->u;
    double flops = 0.0;
    gf_real gmax = GF_R(0.0);
    gf_status st;
    for (j0 = 0; j0 < n; j0 += GF__SKY_BLOCK) {
        int nb = n - j0 < GF__SKY_BLOCK ? n - j0 : GF__SKY_BLOCK, fb[GF__SKY_BLOCK], fmin, fmax;
        gf_real *ub[GF__SKY_BLOCK];
        fmin = fmax = first[j0];
        for (b = 0; b < nb; ++b) {
            fb[b] = first[j0 + b];
            ub[b] = u + off[j0 + b];
            if (fb[b] < fmin) fmin = fb[b];
            if (fb[b] > fmax) fmax = fb[b];
        }
        /* rows above the block: g_ij; row fb[b] itself needs no sum */
        for (i = fmin + 1; i < j0; ++i) {
            int fi = first[i];
            const gf_real *ui = u + off[i];
            if (nb == 4 && i > fmax) {
                gf_real *u0 = ub[0], *u1 = ub[1], *u2 = ub[2], *u3 = ub[3];
                int s0 = fi > fb[0] ? fi : fb[0], s1 = fi > fb[1] ? fi : fb[1];
                int s2 = fi > fb[2] ? fi : fb[2], s3 = fi > fb[3] ? fi : fb[3], S = s0, k;
                gf_real g0 = GF_R(0.0), g1 = GF_R(0.0), g2 = GF_R(0.0), g3 = GF_R(0.0);
                if (s1 > S) S = s1;
                if (s2 > S) S = s2;
                if (s3 > S) S = s3;
                for (k = S; k < i; ++k) {
                    gf_real c = ui[k];
                    g0 += c * u0[k];
                    g1 += c * u1[k];
                    g2 += c * u2[k];
                    g3 += c * u3[k];
                }
                if (s0 < S) g0 += gf__la_dot(ui + s0, u0 + s0, S - s0);
                if (s1 < S) g1 += gf__la_dot(ui + s1, u1 + s1, S - s1);
                if (s2 < S) g2 += gf__la_dot(ui + s2, u2 + s2, S - s2);
                if (s3 < S) g3 += gf__la_dot(ui + s3, u3 + s3, S - s3);
                u0[i] -= g0;
                u1[i] -= g1;
                u2[i] -= g2;
                u3[i] -= g3;
                flops += 2.0 * (double)(4 * i - s0 - s1 - s2 - s3);
            } else {
                for (b = 0; b < nb; ++b)
                    if (i > fb[b]) {
                        int k0 = fi > fb[b] ? fi : fb[b];
                        ub[b][i] -= gf__la_dot(ui + k0, ub[b] + k0, i - k0);
                        flops += 2.0 * (double)(i - k0);
                    }
            }
        }
        /* the block's own triangle, then each column's normalisation and pivot */
        for (b = 0; b < nb; ++b) {
            int j = j0 + b, i0 = fb[b] + 1 > j0 ? fb[b] + 1 : j0;
            gf_real *uj = ub[b], d;
            for (i = i0; i < j; ++i) {
                int fi = first[i], k0 = fi > fb[b] ? fi : fb[b];
                uj[i] -= gf__la_dot(u + off[i] + (size_t)k0, uj + k0, i - k0);
                flops += 2.0 * (double)(i - k0);
            }
            d = uj[j];
            for (i = fb[b]; i < j; ++i) {
                gf_real g = uj[i], lij = g / u[off[i] + (size_t)i];
                if (GF_FABS(g) > gmax) gmax = GF_FABS(g);
                uj[i] = lij;
                d -= lij * g;
            }
            flops += 3.0 * (double)(j - fb[b]);
            uj[j] = d;
            if (GF_FABS(d) > gmax) gmax = GF_FABS(d);
            st = gf__la_pivot(m, f, j, d);
            if (st != GF_OK) return st;
        }
    }
    f->flops = flops;
    f->growth = f->anorm > GF_R(0.0) ? gmax / f->anorm : GF_R(0.0);
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_factor(gf_fem_matrix *m, gf_fem_factor_info *info) {
    gf_fem_factor_info f;
    gf_status st;
    if (!m || !m->a) return GF_EINVAL;
    memset(&f, 0, sizeof f);
    m->why[0] = '\0';
    if (m->factored) {
        gf__why(m->why, "matrix is already factored");
        return GF_EINVAL;
    }
    st = gf__la_scan(m, &f.anorm);
    if (st == GF_OK && !(f.anorm > GF_R(0.0))) {
        gf__why(m->why, "the matrix is zero");
        f.pivot_min_eq = 0;
        st = GF_ESINGULAR;
    }
    if (st == GF_OK) {
        if (m->storage == GF_FEM_DENSE)
            st = gf__la_dense_lu(m, &f);
        else if (m->storage == GF_FEM_BANDED)
            st = gf__la_band_lu(m, &f);
        else if (m->symmetric)
            st = gf__la_sky_ldlt(m, &f);
        else
            st = gf__la_sky_lu(m, &f);
    }
    if (st == GF_OK) {
        f.pivot_ratio = f.pivot_min > GF_R(0.0) ? f.pivot_max / f.pivot_min : GF_R(0.0);
        m->factored = 1;
    } else {
        m->factored = -1; /* values destroyed or unusable: zero and re-assemble */
    }
    m->info = f;
    if (info) *info = f;
    return st;
}

GFDEF gf_status gf_fem_matrix_solve(const gf_fem_matrix *m, const gf_real *b, gf_real *x,
                                    char *why) {
    int n, i, j;
    if (why) why[0] = '\0';
    if (!m || !m->a || !b || !x) {
        gf__why(why, "solve: a NULL argument");
        return GF_EINVAL;
    }
    if (m->factored != 1) {
        gf__why(why, "solve needs a successfully factored matrix");
        return GF_EINVAL;
    }
    n = m->n;
    for (i = 0; i < n; ++i)
        if (!GF_ISFINITE(b[i])) {
            gf__why(why, "b[%d] is not finite", i);
            return GF_ENONFINITE;
        }
    if (x != b) memcpy(x, b, (size_t)n * sizeof(gf_real));
    if (m->storage == GF_FEM_DENSE) {
        const gf_real *a = m->a;
        for (i = 0; i < n; ++i) { /* P b, then L (unit) forward */
            int p = m->ipiv[i];
            if (p != i) {
                gf_real t = x[i];
                x[i] = x[p];
                x[p] = t;
            }
        }
        for (i = 1; i < n; ++i) x[i] -= gf__la_dot(a + (size_t)i * (size_t)n, x, i);
        for (i = n - 1; i >= 0; --i) {
            const gf_real *ri = a + (size_t)i * (size_t)n;
            x[i] = (x[i] - gf__la_dot(ri + i + 1, x + i + 1, n - 1 - i)) / ri[i];
        }
    } else if (m->storage == GF_FEM_BANDED) { /* dgbtrs, no transpose */
        int kl = m->kl, kv = m->kl + m->ku, t;
        size_t ldab = (size_t)m->ldab;
        const gf_real *ab = m->a;
        for (j = 0; j < n - 1; ++j) {
            int lm = kl < n - 1 - j ? kl : n - 1 - j, p = m->ipiv[j];
            const gf_real *colj = ab + (size_t)kv + (size_t)j * ldab;
            gf_real xj;
            if (p != j) {
                gf_real tmp = x[p];
                x[p] = x[j];
                x[j] = tmp;
            }
            xj = x[j];
            if (xj != GF_R(0.0))
                for (t = 1; t <= lm; ++t) x[j + t] -= colj[t] * xj;
        }
        for (j = n - 1; j >= 0; --j) {
            int i0 = j - kv < 0 ? 0 : j - kv;
            const gf_real *col = ab + (size_t)j * (ldab - 1) + (size_t)kv; /* col[i] = U(i,j) */
            gf_real xj = x[j] / col[j];
            x[j] = xj;
            if (xj != GF_R(0.0))
                for (i = i0; i < j; ++i) x[i] -= col[i] * xj;
        }
    } else {
        const int *first = m->first;
        const size_t *off = m->off;
        const gf_real *u = m->u;
        const gf_real *lo = m->l ? m->l : m->u; /* LDL^T: row j of L = column j of L^T */
        for (j = 0; j < n; ++j) {
            int f = first[j];
            x[j] -= gf__la_dot(lo + off[j] + (size_t)f, x + f, j - f);
        }
        if (!m->l)
            for (j = 0; j < n; ++j) x[j] /= u[off[j] + (size_t)j];
        for (j = n - 1; j >= 0; --j) {
            int f = first[j];
            const gf_real *uj = u + off[j];
            gf_real xj = m->l ? x[j] / uj[j] : x[j];
            x[j] = xj;
            if (xj != GF_R(0.0))
                for (i = f; i < j; ++i) x[i] -= uj[i] * xj;
        }
    }
    for (i = 0; i < n; ++i)
        if (!GF_ISFINITE(x[i])) {
            int k;
            gf__why(why, "x[%d] is not finite (overflow): x set to 0", i);
            for (k = 0; k < n; ++k) x[k] = GF_R(0.0); /* never hand out NaN/Inf */
            return GF_ENONFINITE;
        }
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_solve_many(const gf_fem_matrix *m, int nrhs, const gf_real *b,
                                         gf_real *x, char *why) {
    int k;
    gf_status st;
    if (why) why[0] = '\0';
    if (!m || nrhs < 0 || (nrhs > 0 && (!b || !x))) {
        gf__why(why, "solve_many: a NULL argument or nrhs = %d < 0", nrhs);
        return GF_EINVAL;
    }
    for (k = 0; k < nrhs; ++k) {
        size_t o = (size_t)k * (size_t)m->n;
        st = gf_fem_matrix_solve(m, b + o, x + o, why);
        if (st != GF_OK) return st;
    }
    return GF_OK;
}

/* ---- export --------------------------------------------------------------------------------- */
/* Visit the entries of the unfactored matrix so that each row receives its columns in
   ascending order (dense: row-major; banded: column-major; skyline: at step j the row j left of
   the diagonal, then column j down to the diagonal). Nonzeros and the diagonal only. */
typedef struct gf__la_sink {
    size_t cap, count;
    int *row, *col;
    gf_real *val;
    size_t *fill;  /* CSR: next slot per row */
    int mode;      /* 0 count, 1 triplets, 2 csr-count, 3 csr-fill */
} gf__la_sink;

GF__PRIVATE void gf__la_emit(gf__la_sink *s, int i, int j, gf_real v) {
    if (v == GF_R(0.0) && i != j) return;
    if (s->mode == 1 && s->count < s->cap) {
        s->row[s->count] = i;
        s->col[s->count] = j;
        s->val[s->count] = v;
    } else if (s->mode == 2) {
        s->fill[i + 1]++;
    } else if (s->mode == 3) {
        size_t k = s->fill[i]++;
        s->col[k] = j;
        s->val[k] = v;
    }
    s->count++;
}

GF__PRIVATE void gf__la_visit(const gf_fem_matrix *m, gf__la_sink *s) {
    int n = m->n, i, j;
    if (m->storage == GF_FEM_DENSE) {
        for (i = 0; i < n; ++i)
            for (j = 0; j < n; ++j) gf__la_emit(s, i, j, m->a[(size_t)i * (size_t)n + (size_t)j]);
    } else if (m->storage == GF_FEM_BANDED) {
        for (j = 0; j < n; ++j) {
            int i0 = j - m->ku < 0 ? 0 : j - m->ku, i1 = j + m->kl > n - 1 ? n - 1 : j + m->kl;
            for (i = i0; i <= i1; ++i) gf__la_emit(s, i, j, *gf__la_ref(m, i, j));
        }
    } else {
        for (j = 0; j < n; ++j) {
            int f = m->first[j];
            const gf_real *uj = m->u + m->off[j];
            const gf_real *lj = m->l ? m->l + m->off[j] : uj;
            for (i = f; i < j; ++i) gf__la_emit(s, j, i, lj[i]);
            for (i = f; i <= j; ++i) gf__la_emit(s, i, j, uj[i]);
        }
    }
}

GF__PRIVATE gf_status gf__la_export_ok(const gf_fem_matrix *m, char *why) {
    if (why) why[0] = '\0';
    if (!m || !m->a) {
        gf__why(why, "export: the matrix is NULL or not initialised");
        return GF_EINVAL;
    }
    if (m->factored) {
        gf__why(why, "export needs the unfactored matrix");
        return GF_EINVAL;
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_triplets(const gf_fem_matrix *m, size_t cap, int *row, int *col,
                                       gf_real *val, size_t *nnz, char *why) {
    gf__la_sink s;
    gf_status st = gf__la_export_ok(m, why);
    if (st != GF_OK || !nnz) return GF_EINVAL;
    memset(&s, 0, sizeof s);
    s.mode = (row && col && val) ? 1 : 0;
    s.cap = cap;
    s.row = row;
    s.col = col;
    s.val = val;
    gf__la_visit(m, &s);
    *nnz = s.count;
    if (s.mode == 1 && s.count > cap) {
        gf__why(why, "cap = %lu < nnz = %lu", (unsigned long)cap,
                (unsigned long)s.count);
        return GF_ETOOSMALL;
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_csr(const gf_fem_matrix *m, size_t cap, size_t *row_ptr, int *col,
                                  gf_real *val, size_t *nnz, char *why) {
    gf__la_sink s;
    int i;
    gf_status st = gf__la_export_ok(m, why);
    if (st != GF_OK || !nnz) return GF_EINVAL;
    memset(&s, 0, sizeof s);
    if (!row_ptr || !col || !val) { /* count only */
        gf__la_visit(m, &s);
        *nnz = s.count;
        return GF_OK;
    }
    for (i = 0; i <= m->n; ++i) row_ptr[i] = 0;
    s.mode = 2;
    s.fill = row_ptr;
    gf__la_visit(m, &s);
    *nnz = s.count;
    if (s.count > cap) {
        gf__why(why, "cap = %lu < nnz = %lu", (unsigned long)cap,
                (unsigned long)s.count);
        return GF_ETOOSMALL;
    }
    for (i = 0; i < m->n; ++i) row_ptr[i + 1] += row_ptr[i];
    /* fill with a running pointer per row (row_ptr[i] advances), then shift back */
    s.mode = 3;
    s.count = 0;
    s.col = col;
    s.val = val;
    gf__la_visit(m, &s);
    for (i = m->n; i > 0; --i) row_ptr[i] = row_ptr[i - 1];
    row_ptr[0] = 0;
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_write_mm(const gf_fem_matrix *m, gf_fem_put_fn put, void *user,
                                       char *why) {
    gf__la_sink s;
    char line[96];
    int len, i;
    size_t nnz;
    gf_status st = gf__la_export_ok(m, why);
    if (st != GF_OK || !put) return GF_EINVAL;
    memset(&s, 0, sizeof s);
    gf__la_visit(m, &s);
    nnz = s.count;
    {
        const char *head = "%%MatrixMarket matrix coordinate real general\n"
                           "% granflow_fem.h: 0-based equation i is row i+1\n";
        if (put(head, strlen(head), user)) goto stopped;
    }
    len = snprintf(line, sizeof line, "%d %d %lu\n", m->n, m->n, (unsigned long)nnz);
    if (len < 0 || put(line, (size_t)len, user)) goto stopped;
    /* stream the entries without a triplet buffer (same filter as the count) */
    if (m->storage == GF_FEM_SKYLINE) {
        int j;
        for (j = 0; j < m->n; ++j) {
            int f = m->first[j];
            const gf_real *uj = m->u + m->off[j];
            const gf_real *lj = m->l ? m->l + m->off[j] : uj;
            for (i = f; i <= j; ++i) {
                if (uj[i] != GF_R(0.0) || i == j) {
                    len = snprintf(line, sizeof line, "%d %d %.17g\n", i + 1, j + 1, (double)uj[i]);
                    if (len < 0 || put(line, (size_t)len, user)) goto stopped;
                }
                if (i < j && lj[i] != GF_R(0.0)) {
                    len = snprintf(line, sizeof line, "%d %d %.17g\n", j + 1, i + 1, (double)lj[i]);
                    if (len < 0 || put(line, (size_t)len, user)) goto stopped;
                }
            }
        }
    } else {
        int j;
        for (i = 0; i < m->n; ++i) {
            int j0 = 0, j1 = m->n - 1;
            if (m->storage == GF_FEM_BANDED) {
                j0 = i - m->kl < 0 ? 0 : i - m->kl;
                j1 = i + m->ku > m->n - 1 ? m->n - 1 : i + m->ku;
            }
            for (j = j0; j <= j1; ++j) {
                const gf_real *r = gf__la_ref(m, i, j);
                if (*r != GF_R(0.0) || i == j) {
                    len = snprintf(line, sizeof line, "%d %d %.17g\n", i + 1, j + 1, (double)*r);
                    if (len < 0 || put(line, (size_t)len, user)) goto stopped;
                }
            }
        }
    }
    return GF_OK;
stopped:
    gf__why(why, "write_mm: the put callback stopped");
    return GF_EINVAL;
}

typedef struct gf__la_strbuf {
    char *buf;
    size_t cap, len;
} gf__la_strbuf;

GF__PRIVATE int gf__la_put_str(const char *text, size_t len, void *user) {
    gf__la_strbuf *sb = (gf__la_strbuf *)user;
    if (sb->buf && sb->len + len < sb->cap) memcpy(sb->buf + sb->len, text, len);
    sb->len += len;
    return 0;
}

GFDEF gf_status gf_fem_matrix_format_mm(const gf_fem_matrix *m, char *buf, size_t cap,
                                        size_t *len, char *why) {
    gf__la_strbuf sb;
    gf_status st;
    if (!len) return GF_EINVAL;
    *len = 0;
    sb.buf = buf;
    sb.cap = cap;
    sb.len = 0;
    st = gf_fem_matrix_write_mm(m, gf__la_put_str, &sb, why);
    if (st != GF_OK) return st;
    *len = sb.len;
    if (!buf) return GF_OK;
    if (sb.len + 1 > cap) {
        if (cap > 0) buf[0] = '\0';
        gf__why(why, "cap = %lu < %lu + 1 bytes needed",
                (unsigned long)cap, (unsigned long)sb.len);
        return GF_ETOOSMALL;
    }
    buf[sb.len] = '\0';
    return GF_OK;
}

/* ---- reverse Cuthill-McKee -------------------------------------------------------------------- */
typedef struct gf__rcm_ws {
    size_t *inc_ptr; /* vertex -> incident elements (CSR) */
    int *inc, *deg, *seen, *visit, *queue, *order, *nbr;
} gf__rcm_ws;

/* The graph checked and the options resolved (cfg NULL: every default) into *c. */
GF__PRIVATE gf_status gf__rcm_check(const gf_fem_rcm_params *d, const gf_fem_rcm_config *cfg,
                                    gf_fem_rcm_config *c, char *why) {
    if (cfg) *c = *cfg;
    else memset(c, 0, sizeof *c);
    if (!d) {
        gf__why(why, "rcm: par is NULL");
        return GF_EINVAL;
    }
    if (d->nverts < 1 || d->nel < 0 || d->npe < 0 || (d->nel > 0 && d->npe > 0 && !d->conn) ||
        c->dofs_per_node < 0) {
        gf__why(why, "rcm: nverts = %d, nel = %d, npe = %d, dofs_per_node = %d or conn NULL",
                d->nverts, d->nel, d->npe, c->dofs_per_node);
        return GF_EINVAL;
    }
    if (c->dofs_per_node == 0) c->dofs_per_node = 1;
    return GF_OK;
}

GFDEF gf_status gf_fem_rcm_workspace_size(const gf_fem_rcm_params *par, const gf_fem_rcm_config *cfg,
                                          size_t *bytes, char *why) {
    size_t b = GF__ALIGN - 1u, ninc; /* slack: any caller alignment */
    gf_fem_rcm_config c;
    int k;
    if (why) why[0] = '\0';
    if (!bytes) {
        gf__why(why, "bytes is NULL");
        return GF_EINVAL;
    }
    *bytes = 0;
    if (gf__rcm_check(par, cfg, &c, why) != GF_OK) return GF_EINVAL;
    if (!gf_size_mul((size_t)par->nel, (size_t)par->npe, &ninc) ||
        !gf__la_grow(&b, (size_t)par->nverts + 1, sizeof(size_t)) || !gf__la_grow(&b, ninc, sizeof(int)))
        goto overflow;
    for (k = 0; k < 6; ++k)
        if (!gf__la_grow(&b, (size_t)par->nverts, sizeof(int))) goto overflow;
    *bytes = b;
    return GF_OK;
overflow:
    gf__why(why, "rcm: the workspace size overflows size_t (nverts = %d, nel = %d)", par->nverts, par->nel);
    return GF_EINVAL;
}

GF__PRIVATE void gf__rcm_carve(const gf_fem_rcm_params *d, void *work, gf__rcm_ws *w) {
    char *p = (char *)gf__align(work);
    size_t b = 0;
    gf__la_grow(&b, (size_t)d->nverts + 1, sizeof(size_t));
    w->inc_ptr = (size_t *)(void *)p;
    p += b;
    b = 0;
    gf__la_grow(&b, (size_t)d->nel * (size_t)d->npe, sizeof(int));
    w->inc = (int *)(void *)p;
    p += b;
    b = 0;
    gf__la_grow(&b, (size_t)d->nverts, sizeof(int));
    w->deg = (int *)(void *)p;
    w->seen = (int *)(void *)(p + b);
    w->visit = (int *)(void *)(p + 2 * b);
    w->queue = (int *)(void *)(p + 3 * b);
    w->order = (int *)(void *)(p + 4 * b);
    w->nbr = (int *)(void *)(p + 5 * b);
}

/* DOF profile of a vertex numbering (newnum NULL = identity); fst: nverts ints scratch. */
GF__PRIVATE void gf__rcm_profile(const gf_fem_rcm_params *d, int dofs_per_node, const int *newnum, int *fst,
                                 size_t *profile, double *flops, int *bandwidth) {
    int nv = d->nverts, e, a, k, c;
    size_t dpn = (size_t)(dofs_per_node > 0 ? dofs_per_node : 1), prof = 0;
    double fl = 0.0;
    int bw = 0;
    for (k = 0; k < nv; ++k) fst[k] = k;
    for (e = 0; e < d->nel; ++e) {
        const int *ce = d->conn + (size_t)e * (size_t)d->npe;
        int lo = -1;
        for (a = 0; a < d->npe; ++a)
            if (ce[a] >= 0) {
                int v = newnum ? newnum[ce[a]] : ce[a];
                if (lo < 0 || v < lo) lo = v;
            }
        for (a = 0; a < d->npe; ++a)
            if (ce[a] >= 0) {
                int v = newnum ? newnum[ce[a]] : ce[a];
                if (fst[v] > lo) fst[v] = lo;
            }
    }
    for (k = 0; k < nv; ++k)
        for (c = 0; c < (int)dpn; ++c) {
            size_t h = dpn * (size_t)(k - fst[k]) + (size_t)c + 1;
            prof += h;
            fl += (double)h * (double)h;
            if ((int)h - 1 > bw) bw = (int)h - 1;
        }
    if (profile) *profile = prof;
    if (flops) *flops = fl;
    if (bandwidth) *bandwidth = bw;
}

/* Level structure by BFS from root over unnumbered vertices (num[v] < 0); returns the number of
   levels; queue holds the vertices in BFS order, *last_start the start of the deepest level,
   *count the vertices reached. */
GF__PRIVATE int gf__rcm_bfs(const gf_fem_rcm_params *d, gf__rcm_ws *w, const int *num, int root,
                            int stamp, int *last_start, int *count) {
    int head = 0, tail = 0, levels = 0;
    w->queue[tail++] = root;
    w->visit[root] = stamp;
    while (head < tail) {
        int level_end = tail;
        *last_start = head;
        levels++;
        while (head < level_end) {
            int v = w->queue[head++];
            size_t q;
            for (q = w->inc_ptr[v]; q < w->inc_ptr[v + 1]; ++q) {
                const int *ce = d->conn + (size_t)w->inc[q] * (size_t)d->npe;
                int a;
                for (a = 0; a < d->npe; ++a) {
                    int x = ce[a];
                    if (x >= 0 && num[x] < 0 && w->visit[x] != stamp) {
                        w->visit[x] = stamp;
                        w->queue[tail++] = x;
                    }
                }
            }
        }
    }
    *count = tail;
    return levels;
}

/* gf_fem_rcm, phase 1: the vertex -> element incidence (w->inc_ptr, w->inc) and the degrees
   (distinct neighbours); every vertex number checked against nverts. new_of_old[v] = -1. */
GF__PRIVATE gf_status gf__rcm_incidence(const gf_fem_rcm_params *d, gf__rcm_ws *wp, int *new_of_old, char *why) {
    gf__rcm_ws w = *wp;
    int nv = d->nverts, e, a, v;
    size_t q;
    for (v = 0; v <= nv; ++v) w.inc_ptr[v] = 0;
    for (e = 0; e < d->nel; ++e)
        for (a = 0; a < d->npe; ++a) {
            int x = d->conn[(size_t)e * (size_t)d->npe + (size_t)a];
            if (x >= nv) {
                gf__why(why, "rcm: element %d vertex %d = %d >= nverts = %d", e, a, x, nv);
                return GF_EINVAL;
            }
            if (x >= 0) w.inc_ptr[x + 1]++;
        }
    for (v = 0; v < nv; ++v) w.inc_ptr[v + 1] += w.inc_ptr[v];
    for (e = 0; e < d->nel; ++e)
        for (a = 0; a < d->npe; ++a) {
            int x = d->conn[(size_t)e * (size_t)d->npe + (size_t)a];
            if (x >= 0) w.inc[w.inc_ptr[x]++] = e;
        }
    for (v = nv; v > 0; --v) w.inc_ptr[v] = w.inc_ptr[v - 1];
    w.inc_ptr[0] = 0;
    /* degrees (distinct neighbours) */
    for (v = 0; v < nv; ++v) {
        w.seen[v] = -1;
        w.visit[v] = 0;
        new_of_old[v] = -1;
    }
    for (v = 0; v < nv; ++v) {
        int dg = 0;
        w.seen[v] = v;
        for (q = w.inc_ptr[v]; q < w.inc_ptr[v + 1]; ++q) {
            const int *ce = d->conn + (size_t)w.inc[q] * (size_t)d->npe;
            for (a = 0; a < d->npe; ++a)
                if (ce[a] >= 0 && w.seen[ce[a]] != v) {
                    w.seen[ce[a]] = v;
                    dg++;
                }
        }
        w.deg[v] = dg;
    }
    return GF_OK;
}

/* Phase 2: Cuthill-McKee numbering of every connected component from a pseudo-peripheral
   root (George & Liu); w->order[i] is the vertex numbered i. Returns the number of components. */
GF__PRIVATE int gf__rcm_number(const gf_fem_rcm_params *d, gf__rcm_ws *wp, int *new_of_old) {
    gf__rcm_ws w = *wp;
    int nv = d->nverts, a, v, numbered = 0, stamp = 0, comps = 0;
    size_t q;
    /* one component at a time */
    for (v = 0; v < nv; ++v) {
        int root, levels, last_start, count, head, k;
        if (new_of_old[v] >= 0) continue;
        comps++;
        /* pseudo-peripheral root (George & Liu 1979) */
        root = v;
        levels = gf__rcm_bfs(d, &w, new_of_old, root, ++stamp, &last_start, &count);
        for (;;) {
            int best = w.queue[last_start], lv2, ls2, c2;
            for (k = last_start + 1; k < count; ++k)
                if (w.deg[w.queue[k]] < w.deg[best]) best = w.queue[k];
            lv2 = gf__rcm_bfs(d, &w, new_of_old, best, ++stamp, &ls2, &c2);
            if (lv2 > levels) {
                root = best;
                levels = lv2;
                last_start = ls2;
                count = c2;
            } else {
                break;
            }
        }
        /* Cuthill-McKee from root: neighbours by increasing degree (ties: vertex number) */
        head = numbered;
        w.order[numbered] = root;
        new_of_old[root] = numbered++;
        while (head < numbered) {
            int x = w.order[head++], nn = 0, i2;
            for (q = w.inc_ptr[x]; q < w.inc_ptr[x + 1]; ++q) {
                const int *ce = d->conn + (size_t)w.inc[q] * (size_t)d->npe;
                for (a = 0; a < d->npe; ++a) {
                    int y = ce[a];
                    if (y >= 0 && new_of_old[y] < 0) {
                        new_of_old[y] = numbered + nn; /* provisional: marks it taken */
                        w.nbr[nn++] = y;
                    }
                }
            }
            for (i2 = 1; i2 < nn; ++i2) { /* insertion sort: lists are short */
                int y = w.nbr[i2], j2 = i2 - 1;
                while (j2 >= 0 && (w.deg[w.nbr[j2]] > w.deg[y] ||
                                   (w.deg[w.nbr[j2]] == w.deg[y] && w.nbr[j2] > y))) {
                    w.nbr[j2 + 1] = w.nbr[j2];
                    j2--;
                }
                w.nbr[j2 + 1] = y;
            }
            for (i2 = 0; i2 < nn; ++i2) {
                w.order[numbered] = w.nbr[i2];
                new_of_old[w.nbr[i2]] = numbered++;
            }
        }
    }
    return comps;
}

GFDEF gf_status gf_fem_rcm(const gf_fem_rcm_params *d, const gf_fem_rcm_config *cfg, void *work,
                           size_t bytes, int *new_of_old, gf_fem_rcm_report *rep) {
    gf__rcm_ws w;
    gf_fem_rcm_config c;
    size_t need;
    int nv, v, comps;
    char dummy[GF_WHY_SIZE];
    char *why = rep ? rep->why : dummy;
    if (rep) memset(rep, 0, sizeof *rep);
    if (gf_fem_rcm_workspace_size(d, cfg, &need, why) != GF_OK) return GF_EINVAL;
    gf__rcm_check(d, cfg, &c, why);
    if (!new_of_old) {
        gf__why(why, "rcm: new_of_old is NULL");
        return GF_EINVAL;
    }
    if (!work || bytes < need) {
        gf__why(why, "rcm: bytes = %lu < %lu needed", (unsigned long)bytes, (unsigned long)need);
        return GF_ETOOSMALL;
    }
    nv = d->nverts;
    gf__rcm_carve(d, work, &w);
    if (gf__rcm_incidence(d, &w, new_of_old, why) != GF_OK) return GF_EINVAL;
    comps = gf__rcm_number(d, &w, new_of_old);
    /* reverse */
    for (v = 0; v < nv; ++v) new_of_old[w.order[v]] = nv - 1 - v;
    {
        size_t pb, pa;
        double fb, fa;
        int bb, ba;
        gf__rcm_profile(d, c.dofs_per_node, NULL, w.queue, &pb, &fb, &bb);
        gf__rcm_profile(d, c.dofs_per_node, new_of_old, w.queue, &pa, &fa, &ba);
        if (rep) rep->profile_rcm = pa;
        if (!c.always_rcm && pb <= pa) {
            for (v = 0; v < nv; ++v) new_of_old[v] = v;
            pa = pb;
            fa = fb;
            ba = bb;
            if (rep) rep->kept_input = 1;
        }
        if (rep) {
            rep->profile_before = pb;
            rep->profile_after = pa;
            rep->flops_before = fb;
            rep->flops_after = fa;
            rep->bandwidth_before = bb;
            rep->bandwidth_after = ba;
            rep->components = comps;
        }
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_rcm_alloc(const gf_fem_rcm_params *par, const gf_fem_rcm_config *cfg,
                                 const gf_allocator *alloc, int *new_of_old, gf_fem_rcm_report *rep) {
    size_t bytes;
    void *buf;
    gf_status st;
    if (rep) memset(rep, 0, sizeof *rep);
    st = gf_fem_rcm_workspace_size(par, cfg, &bytes, rep ? rep->why : NULL);
    if (st != GF_OK) return st;
    st = gf__create_buffer(alloc, bytes, rep ? rep->why : NULL, &buf);
    if (st != GF_OK) return st;
    st = gf_fem_rcm(par, cfg, buf, bytes, new_of_old, rep);
    gf__release_buffer(alloc, &buf);
    return st;
}

GFDEF gf_status gf_fem_rcm_profile(const gf_fem_rcm_params *d, const gf_fem_rcm_config *cfg,
                                   const int *new_of_old, void *work, size_t bytes, size_t *profile,
                                   double *flops, int *bandwidth) {
    size_t need;
    int v;
    int *mark;
    gf_fem_rcm_config c;
    if (gf__rcm_check(d, cfg, &c, NULL) != GF_OK) return GF_EINVAL;
    if (!gf_size_mul((size_t)d->nverts, sizeof(int), &need) || !gf_size_add(need, GF__ALIGN - 1u, &need))
        return GF_EINVAL;
    if (!work || bytes < need) return GF_ETOOSMALL;
    mark = (int *)(void *)gf__align(work);
    if (new_of_old) { /* must be a permutation: check with the scratch */
        for (v = 0; v < d->nverts; ++v) mark[v] = 0;
        for (v = 0; v < d->nverts; ++v) {
            int x = new_of_old[v];
            if (x < 0 || x >= d->nverts || mark[x]) return GF_EINVAL;
            mark[x] = 1;
        }
    }
    {
        int e, a;
        for (e = 0; e < d->nel; ++e)
            for (a = 0; a < d->npe; ++a)
                if (d->conn[(size_t)e * (size_t)d->npe + (size_t)a] >= d->nverts) return GF_EINVAL;
    }
    gf__rcm_profile(d, c.dofs_per_node, new_of_old, mark, profile, flops, bandwidth);
    return GF_OK;
}

/* ===== END SECTION: LINEAR ALGEBRA implementation ===== */

/* =============================================================================================
   BEGIN SECTION: ELEMENTS AND STATIC SILO implementation
   ========================================================================================== */

/* ---- small private helpers ------------------------------------------------------------------ */

/* Carve `count` items of `size` bytes (aligned to 16) from a buffer; with base == NULL only the
   size is accumulated (the same code sizes and fills a workspace, so they cannot disagree). */
GF__PRIVATE void *gf__fem_carve(unsigned char *base, size_t *used, size_t count, size_t size,
                                int *overflow) {
    size_t bytes, start = (*used + 15u) & ~(size_t)15u;
    if (start < *used || !gf_size_mul(count, size, &bytes) || !gf_size_add(start, bytes, used)) {
        *overflow = 1;
        return NULL;
    }
    return base ? (void *)(base + start) : NULL;
}

GF__PRIVATE int gf__fem_finite(gf_real v) { return GF_ISFINITE(v); }

/* ---- mesh generator --------------------------------------------------------------------------- */

GFDEF gf_fem_silo_params gf_fem_silo_params_defaults(void) {
    gf_fem_silo_params g;
    g.half_width = GF_R(2.0);
    g.bin_height = GF_R(8.0);
    g.hopper_angle = GF_PI / GF_R(6.0);
    g.outlet_half_width = GF_R(0.25);
    return g;
}

/* The silo checked and its mesh options resolved (cfg NULL: every default) into *c. */
GF__PRIVATE gf_status gf__fem_silo_check(const gf_fem_silo_params *g, const gf_fem_silo_config *cfg,
                                         gf_fem_silo_config *c, char *why) {
    if (cfg) *c = *cfg;
    else memset(c, 0, sizeof *c);
    if (!g) {
        gf__why(why, "par is NULL");
        return GF_EINVAL;
    }
    if (!gf__fem_finite(g->half_width) || !(g->half_width > GF_R(0.0))) {
        gf__why(why, "half_width must be finite and > 0 (got %g)", (double)g->half_width);
        return GF_EINVAL;
    }
    if (!gf__fem_finite(g->bin_height) || !(g->bin_height > GF_R(0.0))) {
        gf__why(why, "bin_height must be finite and > 0 (got %g)", (double)g->bin_height);
        return GF_EINVAL;
    }
    if (!gf__fem_finite(g->hopper_angle) || g->hopper_angle < GF_R(0.0) ||
        !(g->hopper_angle < GF_R(0.5) * GF_PI * GF_R(0.999))) {
        gf__why(why, "hopper_angle must be in [0, 90) deg (got %g rad)", (double)g->hopper_angle);
        return GF_EINVAL;
    }
    if (!gf__fem_finite(g->outlet_half_width) || g->outlet_half_width < GF_R(0.0) ||
        !(g->outlet_half_width < g->half_width)) {
        gf__why(why, "outlet_half_width must be in [0, half_width = %g) (got %g)",
                (double)g->half_width, (double)g->outlet_half_width);
        return GF_EINVAL;
    }
    if (g->hopper_angle > GF_R(0.0) && !(g->outlet_half_width > GF_R(0.0))) {
        gf__why(why, "a hopper needs outlet_half_width > 0 (the apex row would be degenerate)");
        return GF_EINVAL;
    }
    if (c->nx == 0) c->nx = 8;
    if (c->ny == 0) c->ny = 40;
    if (c->nx < 1 || c->ny < 1 || c->nh < 0) {
        gf__why(why, "element counts must be nx >= 1, ny >= 1, nh >= 0 (got %d, %d, %d)", c->nx,
                c->ny, c->nh);
        return GF_EINVAL;
    }
    if (!gf__fem_finite(c->grade_x) || c->grade_x < GF_R(0.0)) {
        gf__why(why, "grade_x must be finite and >= 0 (got %g)", (double)c->grade_x);
        return GF_EINVAL;
    }
    if (c->nx > 100000 || c->ny > 1000000 || c->nh > 1000000) {
        gf__why(why, "element counts too large");
        return GF_EINVAL;
    }
    return GF_OK;
}

GF__PRIVATE gf_real gf__fem_hopper_height(const gf_fem_silo_params *g) {
    if (!(g->hopper_angle > GF_R(0.0))) return GF_R(0.0);
    return (g->half_width - g->outlet_half_width) / GF_TAN(g->hopper_angle);
}

GF__PRIVATE int gf__fem_hopper_rows(const gf_fem_silo_params *g, const gf_fem_silo_config *c) {
    gf_real hh = gf__fem_hopper_height(g), dy;
    long n;
    if (!(hh > GF_R(0.0))) return 0;
    if (c->nh > 0) return c->nh;
    dy = g->bin_height / (gf_real)c->ny;
    n = (long)(hh / dy + GF_R(0.5));
    if (n < 1) n = 1;
    if (n > 1000000) n = 1000000;
    return (int)n;
}

/* Sizes of the generated mesh; 0 on overflow. */
GF__PRIVATE int gf__fem_silo_counts(const gf_fem_silo_params *g, const gf_fem_silo_config *c, int *nn, int *ne,
                                    int *ned) {
    long nx = c->nx, nr = (long)c->ny + gf__fem_hopper_rows(g, c);
    long n1 = (nx + 1) * (nr + 1), e1 = nx * nr, d1 = 2 * nx + 2 * nr;
    if (n1 > 100000000L || e1 > 100000000L) return 0;
    *nn = (int)n1;
    *ne = (int)e1;
    *ned = (int)d1;
    return 1;
}

GF__PRIVATE gf_status gf__fem_mesh_layout(unsigned char *base, int nn, int ne, int ned,
                                          size_t *used, gf_fem_mesh *m) {
    int of = 0;
    gf_real *x, *y;
    int *elem, *edge;
    unsigned *tag, *etag;
    *used = 0;
    x = (gf_real *)gf__fem_carve(base, used, (size_t)nn, sizeof(gf_real), &of);
    y = (gf_real *)gf__fem_carve(base, used, (size_t)nn, sizeof(gf_real), &of);
    elem = (int *)gf__fem_carve(base, used, (size_t)ne * 4u, sizeof(int), &of);
    tag = (unsigned *)gf__fem_carve(base, used, (size_t)nn, sizeof(unsigned), &of);
    edge = (int *)gf__fem_carve(base, used, (size_t)ned * 2u, sizeof(int), &of);
    etag = (unsigned *)gf__fem_carve(base, used, (size_t)ned, sizeof(unsigned), &of);
    if (of) return GF_ENOMEM;
    if (m) {
        m->x = x;
        m->y = y;
        m->elem = elem;
        m->tag = tag;
        m->edge = edge;
        m->edge_tag = etag;
    }
    return GF_OK;
}

/* Elements and boundary edges of a structured mesh of nx x nr elements, node (i, j) =
   j (nx + 1) + i, the node tags set: edges with the material on the left, bottom left->right
   (FLOOR where an end node is floor, else OUTLET), wall upward (HOPPER_WALL below row nh, BIN_WALL
   above), top right->left, axis downward. */
GF__PRIVATE void gf__fem_grid_topology(gf_fem_mesh *m, int nx, int nr, int nh) {
    int i, j, k = 0;
    for (j = 0; j < nr; j++)
        for (i = 0; i < nx; i++) {
            int e = j * nx + i, n0 = j * (nx + 1) + i;
            m->elem[4 * e + 0] = n0;
            m->elem[4 * e + 1] = n0 + 1;
            m->elem[4 * e + 2] = n0 + nx + 2;
            m->elem[4 * e + 3] = n0 + nx + 1;
        }
    for (i = 0; i < nx; i++) {
        int a = i, b = i + 1;
        m->edge[2 * k] = a;
        m->edge[2 * k + 1] = b;
        m->edge_tag[k++] = (m->tag[a] & GF_FEM_TAG_FLOOR) || (m->tag[b] & GF_FEM_TAG_FLOOR)
                               ? GF_FEM_TAG_FLOOR
                               : GF_FEM_TAG_OUTLET;
    }
    for (j = 0; j < nr; j++) {
        m->edge[2 * k] = j * (nx + 1) + nx;
        m->edge[2 * k + 1] = (j + 1) * (nx + 1) + nx;
        m->edge_tag[k++] = j < nh ? GF_FEM_TAG_HOPPER_WALL : GF_FEM_TAG_BIN_WALL;
    }
    for (i = nx; i > 0; i--) {
        m->edge[2 * k] = nr * (nx + 1) + i;
        m->edge[2 * k + 1] = nr * (nx + 1) + i - 1;
        m->edge_tag[k++] = GF_FEM_TAG_TOP;
    }
    for (j = nr; j > 0; j--) {
        m->edge[2 * k] = j * (nx + 1);
        m->edge[2 * k + 1] = (j - 1) * (nx + 1);
        m->edge_tag[k++] = GF_FEM_TAG_AXIS;
    }
}

GFDEF gf_status gf_fem_mesh_silo_workspace_size(const gf_fem_silo_params *par,
                                                const gf_fem_silo_config *cfg, size_t *bytes,
                                                char *why) {
    int nn, ne, ned;
    gf_fem_silo_config c;
    gf_status st;
    if (why) why[0] = '\0';
    if (!bytes) {
        gf__why(why, "bytes is NULL");
        return GF_EINVAL;
    }
    *bytes = 0;
    st = gf__fem_silo_check(par, cfg, &c, why);
    if (st != GF_OK) return st;
    if (!gf__fem_silo_counts(par, &c, &nn, &ne, &ned)) {
        gf__why(why, "mesh too large");
        return GF_ENOMEM;
    }
    st = gf__fem_mesh_layout(NULL, nn, ne, ned, bytes, NULL);
    if (st == GF_OK && !gf_size_add(*bytes, GF__ALIGN - 1u, bytes)) st = GF_ENOMEM; /* slack: any alignment */
    if (st != GF_OK) gf__why(why, "mesh size overflows size_t");
    return st;
}

GFDEF gf_status gf_fem_mesh_silo_init(const gf_fem_silo_params *par, const gf_fem_silo_config *cfg,
                                      void *buf, size_t bytes, gf_fem_mesh *m) {
    int nn = 0, ne = 0, ned = 0, nx, nr, nh, i, j;
    size_t need;
    gf_real hh, wsum, w, q, tan_t;
    gf_fem_silo_config cf;
    const gf_fem_silo_config *c = &cf;
    const gf_fem_silo_params *g = par;
    gf_status st;
    if (!m) return GF_EINVAL;
    memset(m, 0, sizeof(*m));
    st = gf_fem_mesh_silo_workspace_size(par, cfg, &need, m->why);
    if (st != GF_OK) return st;
    if (!buf || bytes < need) {
        gf__why(m->why, "buffer of %lu bytes, need %lu", (unsigned long)bytes,
                (unsigned long)need);
        return GF_ETOOSMALL;
    }
    gf__fem_silo_check(par, cfg, &cf, NULL);
    gf__fem_silo_counts(g, c, &nn, &ne, &ned);
    gf__fem_mesh_layout(gf__align(buf), nn, ne, ned, &need, m);
    nx = c->nx;
    nh = gf__fem_hopper_rows(g, c);
    nr = c->ny + nh;
    hh = gf__fem_hopper_height(g);
    tan_t = nh > 0 ? GF_TAN(g->hopper_angle) : GF_R(0.0);
    m->nnodes = nn;
    m->nelems = ne;
    m->nedges = ned;
    m->nx = nx;
    m->nrows = nr;
    m->transition_row = nh;
    /* column fractions s_i: geometric widths, last/first = grade_x (1 = uniform) */
    q = (c->grade_x > GF_R(0.0) && nx > 1) ? GF_POW(c->grade_x, GF_R(1.0) / (gf_real)(nx - 1))
                                           : GF_R(1.0);
    wsum = GF_R(0.0);
    w = GF_R(1.0);
    for (i = 0; i < nx; i++) {
        wsum += w;
        w *= q;
    }
    for (j = 0; j <= nr; j++) {
        gf_real yj, half, s = GF_R(0.0);
        if (j <= nh && nh > 0)
            yj = hh * (gf_real)j / (gf_real)nh;
        else
            yj = hh + g->bin_height * (gf_real)(j - nh) / (gf_real)c->ny;
        if (j == nr) yj = hh + g->bin_height;
        half = (nh > 0 && j < nh) ? g->outlet_half_width + yj * tan_t : g->half_width;
        w = GF_R(1.0);
        for (i = 0; i <= nx; i++) {
            int n = j * (nx + 1) + i;
            unsigned t = 0u;
            m->x[n] = (i == nx) ? half : half * s / wsum;
            m->y[n] = yj;
            s += w;
            w *= q;
            if (i == 0) t |= GF_FEM_TAG_AXIS;
            if (i == nx) {
                if (nh > 0 && j <= nh) t |= GF_FEM_TAG_HOPPER_WALL;
                if (nh == 0 || j >= nh) t |= GF_FEM_TAG_BIN_WALL;
            }
            if (j == nr) t |= GF_FEM_TAG_TOP;
            if (j == 0) {
                if (nh > 0 || m->x[n] <= g->outlet_half_width * (GF_R(1.0) + GF_REAL_EPSILON))
                    t |= GF_FEM_TAG_OUTLET;
                else
                    t |= GF_FEM_TAG_FLOOR;
            }
            m->tag[n] = t;
        }
    }
    gf__fem_grid_topology(m, nx, nr, nh);
    m->why[0] = '\0';
    return gf_fem_mesh_check(m, m->why);
}

/* The end of a generator's create: the mesh owns buf (freed by gf_fem_mesh_destroy); on a failed
   init it is released at once (gf__create_adopt), the why kept. */
GF__PRIVATE gf_status gf__fem_mesh_adopt(gf_status st, void *buf, const gf_allocator *alloc,
                                         gf_fem_mesh *m) {
    if (st != GF_OK) {
        char why[GF_WHY_SIZE];
        memcpy(why, m->why, sizeof(why));
        memset(m, 0, sizeof(*m));
        memcpy(m->why, why, sizeof(why));
    }
    return gf__create_adopt(st, alloc, buf, 0, &m->mem_, &m->alloc_);
}

GFDEF gf_status gf_fem_mesh_silo_create(const gf_fem_silo_params *par, const gf_fem_silo_config *cfg,
                                        const gf_allocator *alloc, gf_fem_mesh *m) {
    size_t bytes;
    void *buf;
    gf_status st;
    if (!m) return GF_EINVAL;
    memset(m, 0, sizeof(*m));
    st = gf_fem_mesh_silo_workspace_size(par, cfg, &bytes, m->why);
    if (st == GF_OK) st = gf__create_buffer(alloc, bytes, m->why, &buf);
    if (st != GF_OK) return st;
    return gf__fem_mesh_adopt(gf_fem_mesh_silo_init(par, cfg, buf, bytes, m), buf, alloc, m);
}

GFDEF gf_fem_wedge_params gf_fem_wedge_params_defaults(void) {
    gf_fem_wedge_params p;
    p.theta_w = GF_R(23.0) * GF_PI / GF_R(180.0);
    p.r_out = GF_R(1.0);
    p.r_top = GF_R(5.0);
    return p;
}

/* The one place the wedge mesh defaults are applied: checks par and cfg, the resolved counts in
   *nx and *rows. */
GF__PRIVATE gf_status gf__fem_wedge_check(const gf_fem_wedge_params *g,
                                          const gf_fem_wedge_config *cfg, int *nx, int *rows,
                                          char *why) {
    gf_real n;
    gf_fem_wedge_config c;
    if (!g) {
        gf__why(why, "wedge params is NULL");
        return GF_EINVAL;
    }
    if (cfg)
        c = *cfg;
    else
        memset(&c, 0, sizeof(c));
    if (c.nx == 0) c.nx = 6;
    if (!gf__fem_finite(g->theta_w) || !(g->theta_w > GF_R(0.0)) ||
        !(g->theta_w < GF_R(0.5) * GF_PI * GF_R(0.999))) {
        gf__why(why, "theta_w must be in (0, 90) deg (got %g rad)", (double)g->theta_w);
        return GF_EINVAL;
    }
    if (!gf__fem_finite(g->r_out) || !(g->r_out > GF_R(0.0)) || !gf__fem_finite(g->r_top) ||
        !(g->r_top > g->r_out * (GF_R(1.0) + GF_R(1e-6)))) {
        gf__why(why, "need 0 < r_out < r_top, both finite (got %g, %g)", (double)g->r_out,
                (double)g->r_top);
        return GF_EINVAL;
    }
    if (c.nx < 1 || c.nx > 100000 || c.nrows < 0 || c.nrows > 1000000) {
        gf__why(why, "element counts must be 1 <= nx <= 1e5, 0 <= nrows <= 1e6 (got %d, %d)",
                c.nx, c.nrows);
        return GF_EINVAL;
    }
    n = c.nrows > 0 ? (gf_real)c.nrows
                    : GF_FLOOR(GF_LOG(g->r_top / g->r_out) * (gf_real)c.nx / g->theta_w +
                               GF_R(0.5));
    if (!(n <= GF_R(1e6))) {
        gf__why(why, "too many element rows (r_top / r_out = %g)", (double)(g->r_top / g->r_out));
        return GF_EINVAL;
    }
    *rows = n < GF_R(1.0) ? 1 : (int)n;
    *nx = c.nx;
    if ((long)(c.nx + 1) * (long)(*rows + 1) > 100000000L) {
        gf__why(why, "mesh too large");
        return GF_EINVAL;
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_mesh_wedge_workspace_size(const gf_fem_wedge_params *g,
                                                 const gf_fem_wedge_config *cfg, size_t *bytes,
                                                 char *why) {
    int rows = 0, nx = 0;
    gf_status st;
    if (why) why[0] = '\0';
    if (!bytes) {
        gf__why(why, "bytes is NULL");
        return GF_EINVAL;
    }
    *bytes = 0;
    st = gf__fem_wedge_check(g, cfg, &nx, &rows, why);
    if (st != GF_OK) return st;
    st = gf__fem_mesh_layout(NULL, (nx + 1) * (rows + 1), nx * rows, 2 * (nx + rows), bytes, NULL);
    if (st == GF_OK && !gf_size_add(*bytes, GF__ALIGN - 1u, bytes)) st = GF_ENOMEM; /* any alignment */
    if (st != GF_OK) gf__why(why, "mesh size overflows size_t");
    return st;
}

GFDEF gf_status gf_fem_mesh_wedge_init(const gf_fem_wedge_params *g,
                                       const gf_fem_wedge_config *cfg, void *buf, size_t bytes,
                                       gf_fem_mesh *m) {
    int nx = 0, nr = 0, i, j;
    size_t need;
    gf_status st;
    if (!m) return GF_EINVAL;
    memset(m, 0, sizeof(*m));
    st = gf_fem_mesh_wedge_workspace_size(g, cfg, &need, m->why);
    if (st != GF_OK) return st;
    if (!buf || bytes < need) {
        gf__why(m->why, "buffer of %lu bytes, need %lu", (unsigned long)bytes,
                (unsigned long)need);
        return GF_ETOOSMALL;
    }
    gf__fem_wedge_check(g, cfg, &nx, &nr, NULL);
    m->nnodes = (nx + 1) * (nr + 1);
    m->nelems = nx * nr;
    m->nedges = 2 * (nx + nr);
    gf__fem_mesh_layout(gf__align(buf), m->nnodes, m->nelems, m->nedges, &need, m);
    m->nx = nx;
    m->nrows = nr;
    m->transition_row = nr;
    for (j = 0; j <= nr; j++) {
        gf_real r = j == nr ? g->r_top
                            : g->r_out * GF_POW(g->r_top / g->r_out, (gf_real)j / (gf_real)nr);
        for (i = 0; i <= nx; i++) {
            int n = j * (nx + 1) + i;
            gf_real th = g->theta_w * (gf_real)i / (gf_real)nx;
            unsigned t = 0u;
            m->x[n] = i == 0 ? GF_R(0.0) : r * GF_SIN(th);
            m->y[n] = r * GF_COS(th);
            if (i == 0) t |= GF_FEM_TAG_AXIS;
            if (i == nx) t |= GF_FEM_TAG_HOPPER_WALL;
            if (j == nr) t |= GF_FEM_TAG_TOP;
            if (j == 0) t |= GF_FEM_TAG_OUTLET | GF_FEM_TAG_FEEDER;
            m->tag[n] = t;
        }
    }
    gf__fem_grid_topology(m, nx, nr, nr); /* all hopper wall */
    m->why[0] = '\0';
    return gf_fem_mesh_check(m, m->why);
}

GFDEF gf_status gf_fem_mesh_wedge_create(const gf_fem_wedge_params *g,
                                         const gf_fem_wedge_config *cfg,
                                         const gf_allocator *alloc, gf_fem_mesh *m) {
    size_t bytes;
    void *buf;
    gf_status st;
    if (!m) return GF_EINVAL;
    memset(m, 0, sizeof(*m));
    st = gf_fem_mesh_wedge_workspace_size(g, cfg, &bytes, m->why);
    if (st == GF_OK) st = gf__create_buffer(alloc, bytes, m->why, &buf);
    if (st != GF_OK) return st;
    return gf__fem_mesh_adopt(gf_fem_mesh_wedge_init(g, cfg, buf, bytes, m), buf, alloc, m);
}

GFDEF gf_status gf_fem_rsf_stress(const gf_rsf *rsf, gf_real x, gf_real y, gf_real rho_g,
                                  gf_real s[3]) {
    gf_real r, th, srr = GF_R(0.0), stt = GF_R(0.0), srt = GF_R(0.0), sn, cs;
    gf_status st;
    if (!rsf || !s || !GF_ISFINITE(x) || !GF_ISFINITE(y)) return GF_EINVAL;
    r = GF_SQRT(x * x + y * y);
    th = r > GF_R(0.0) ? GF_ATAN2(x, y) : GF_R(0.0);
    st = gf_rsf_polar_stress(rsf, r, th, rho_g, &srr, &stt, &srt);
    if (st != GF_OK) return st;
    sn = GF_SIN(th);
    cs = GF_COS(th);
    s[0] = srr * sn * sn + stt * cs * cs + GF_R(2.0) * srt * sn * cs;
    s[1] = srr * cs * cs + stt * sn * sn - GF_R(2.0) * srt * sn * cs;
    s[2] = (srr - stt) * sn * cs + srt * (cs * cs - sn * sn);
    return GF_OK;
}

GFDEF gf_status gf_fem_rsf_stress_axi(const gf_rsf *rsf, gf_real x, gf_real y, gf_real rho_g,
                                      gf_real s[4]) {
    gf_real r, th, s3[3], sw = GF_R(0.0);
    gf_status st;
    if (!rsf || !s || rsf->par.geometry != GF_GEOMETRY_AXISYMMETRIC) return GF_EINVAL;
    st = gf_fem_rsf_stress(rsf, x, y, rho_g, s3);
    if (st != GF_OK) return st;
    r = GF_SQRT(x * x + y * y);
    th = r > GF_R(0.0) ? GF_ATAN2(x, y) : GF_R(0.0);
    st = gf_rsf_hoop_stress(rsf, r, th, rho_g, &sw);
    if (st != GF_OK) return st;
    s[0] = s3[0];
    s[1] = s3[1];
    s[2] = s3[2];
    s[3] = sw;
    return GF_OK;
}

GFDEF gf_status gf_fem_wedge_rsf_load(const gf_fem_mesh *m, const gf_rsf *rsf, gf_real rho_g,
                                      gf_real *load) {
    int k, i, n;
    if (!m || !rsf || !load || !m->x || !m->y || (m->nedges > 0 && (!m->edge || !m->edge_tag)))
        return GF_EINVAL;
    for (n = 0; n < 2 * m->nnodes; n++) load[n] = GF_R(0.0);
    for (k = 0; k < m->nedges; k++) {
        int nd[2], top = m->edge_tag[k] == GF_FEM_TAG_TOP;
        gf_real dx, dy, l, f[4], out[4];
        if (!top && m->edge_tag[k] != GF_FEM_TAG_OUTLET) continue;
        nd[0] = m->edge[2 * k];
        nd[1] = m->edge[2 * k + 1];
        if (nd[0] < 0 || nd[0] >= m->nnodes || nd[1] < 0 || nd[1] >= m->nnodes) return GF_EINVAL;
        dx = m->x[nd[1]] - m->x[nd[0]];
        dy = m->y[nd[1]] - m->y[nd[0]];
        l = GF_SQRT(dx * dx + dy * dy);
        if (!(l > GF_R(0.0))) return GF_EINVAL;
        for (i = 0; i < 2; i++) { /* traction sigma n, n = (dy, -dx) / l (material on the left) */
            gf_real sg[3], tx, ty, tt;
            gf_status st = gf_fem_rsf_stress(rsf, m->x[nd[i]], m->y[nd[i]], rho_g, sg);
            if (st != GF_OK) return st;
            tx = (sg[0] * dy - sg[2] * dx) / l;
            ty = (sg[2] * dy - sg[1] * dx) / l;
            if (!top) { /* outlet: the tangential part along (dx, dy) / l */
                tt = (tx * dx + ty * dy) / l;
                tx = tt * dx / l;
                ty = tt * dy / l;
            }
            f[2 * i] = tx;
            f[2 * i + 1] = ty;
        }
        if (rsf->par.geometry == GF_GEOMETRY_AXISYMMETRIC) /* a cone: per radian */
            gf_fem_edge_load_axi(m->x[nd[0]], m->y[nd[0]], m->x[nd[1]], m->y[nd[1]], f, out);
        else
            gf_fem_edge_load(m->x[nd[0]], m->y[nd[0]], m->x[nd[1]], m->y[nd[1]], f, out);
        for (i = 0; i < 4; i++) load[2 * nd[i / 2] + i % 2] += out[i];
    }
    return GF_OK;
}

/* ln(h(theta) / h(0)) of the coaxial radial flow, h'/h = -(2 + m) tan 2 psi_bar (m = 0 wedge,
   1 cone; composite Simpson). */
GF__PRIVATE gf_status gf__fem_coaxial_lnh(const gf_rsf *rsf, gf_real theta, gf_real *lnh) {
    const int np = 256;
    gf_real acc = GF_R(0.0), hstep = theta / (gf_real)np;
    gf_real km = rsf->par.geometry == GF_GEOMETRY_AXISYMMETRIC ? GF_R(3.0) : GF_R(2.0);
    int k;
    for (k = 0; k <= np; k++) {
        gf_real pb = GF_R(0.0), c2;
        gf_status st = gf_rsf_eval(rsf, hstep * (gf_real)k, &pb, NULL);
        if (st != GF_OK) return st;
        c2 = GF_COS(GF_R(2.0) * pb);
        if (!(c2 > GF_R(1e-6))) return GF_EDOMAIN;
        acc += (k == 0 || k == np ? GF_R(1.0) : (k & 1) ? GF_R(4.0) : GF_R(2.0)) *
               (-km * GF_SIN(GF_R(2.0) * pb) / c2);
    }
    *lnh = acc * hstep / GF_R(3.0);
    return GF_OK;
}

GFDEF gf_status gf_fem_wedge_rsf_feeder(const gf_fem_mesh *m, const gf_rsf *rsf, int flow_rule,
                                        gf_real *profile) {
    int n;
    if (!m || !rsf || !profile || !m->x || !m->y || !m->tag) return GF_EINVAL;
    if (flow_rule != GF_FEM_FLOW_DOUBLE_SHEARING && flow_rule != GF_FEM_FLOW_COAXIAL)
        return GF_EINVAL;
    for (n = 0; n < m->nnodes; n++) {
        gf_real th, h = GF_R(0.0);
        gf_status st;
        profile[n] = GF_R(0.0);
        if (!(m->tag[n] & GF_FEM_TAG_FEEDER)) continue;
        th = m->x[n] > GF_R(0.0) ? GF_ATAN2(m->x[n], m->y[n]) : GF_R(0.0);
        if (flow_rule == GF_FEM_FLOW_COAXIAL) {
            st = gf__fem_coaxial_lnh(rsf, th, &h);
            h = GF_EXP(h);
        } else {
            st = gf_rsf_velocity_h(rsf, 1, &th, 0, &h); /* h(0) = -1 */
            h = -h;
        }
        if (st != GF_OK) return st;
        profile[n] = h;
    }
    return GF_OK;
}

GFDEF void gf_fem_mesh_destroy(gf_fem_mesh *m) {
    if (!m) return;
    gf__release_buffer(&m->alloc_, &m->mem_);
    memset(m, 0, sizeof(*m));
}

/* ---- Q4 element -------------------------------------------------------------------------------- */

GFDEF void gf_fem_gauss3(int i, gf_real *point, gf_real *weight) {
    /* Table 5.1: -+sqrt(3/5) with weight 5/9, 0 with 8/9 (no static table: reentrant) */
    gf_real pt = GF_R(0.0), wt = GF_R(8.0) / GF_R(9.0);
    if (i <= 0 || i >= 2) {
        pt = GF_SQRT(GF_R(0.6));
        if (i <= 0) pt = -pt;
        wt = GF_R(5.0) / GF_R(9.0);
    }
    if (point) *point = pt;
    if (weight) *weight = wt;
}

GFDEF void gf_fem_q4_shape(gf_real xi, gf_real eta, gf_real n[4], gf_real dn_dxi[4],
                           gf_real dn_deta[4]) {
    /* sec. 5.5: phi_a = (1 + xi xi_a)(1 + eta eta_a)/4, corners (-1,-1),(1,-1),(1,1),(-1,1) */
    const gf_real q = GF_R(0.25);
    if (n) {
        n[0] = q * (GF_R(1.0) - xi) * (GF_R(1.0) - eta);
        n[1] = q * (GF_R(1.0) + xi) * (GF_R(1.0) - eta);
        n[2] = q * (GF_R(1.0) + xi) * (GF_R(1.0) + eta);
        n[3] = q * (GF_R(1.0) - xi) * (GF_R(1.0) + eta);
    }
    if (dn_dxi) {
        dn_dxi[0] = -q * (GF_R(1.0) - eta);
        dn_dxi[1] = q * (GF_R(1.0) - eta);
        dn_dxi[2] = q * (GF_R(1.0) + eta);
        dn_dxi[3] = -q * (GF_R(1.0) + eta);
    }
    if (dn_deta) {
        dn_deta[0] = -q * (GF_R(1.0) - xi);
        dn_deta[1] = -q * (GF_R(1.0) + xi);
        dn_deta[2] = q * (GF_R(1.0) + xi);
        dn_deta[3] = q * (GF_R(1.0) - xi);
    }
}

GFDEF gf_status gf_fem_q4_jacobian(const gf_real xe[4], const gf_real ye[4], gf_real xi,
                                   gf_real eta, gf_real j[4], gf_real *det_j, gf_real dndx[4],
                                   gf_real dndy[4]) {
    gf_real dxi[4], deta[4], j11 = 0, j12 = 0, j21 = 0, j22 = 0, det, scale;
    int a;
    gf_fem_q4_shape(xi, eta, NULL, dxi, deta);
    for (a = 0; a < 4; a++) { /* (5.47) */
        j11 += dxi[a] * xe[a];
        j12 += dxi[a] * ye[a];
        j21 += deta[a] * xe[a];
        j22 += deta[a] * ye[a];
    }
    det = j11 * j22 - j21 * j12;
    if (j) {
        j[0] = j11;
        j[1] = j12;
        j[2] = j21;
        j[3] = j22;
    }
    if (det_j) *det_j = det;
    /* degenerate = det below rounding of the element's own scale, not an absolute number */
    scale = (GF_FABS(j11) + GF_FABS(j12)) * (GF_FABS(j21) + GF_FABS(j22));
    if (!GF_ISFINITE(det) || !(det > GF_R(100.0) * GF_REAL_EPSILON * scale)) return GF_EMESH;
    if (dndx || dndy) {
        gf_real inv = GF_R(1.0) / det;
        for (a = 0; a < 4; a++) { /* (5.48) */
            gf_real gx = inv * (j22 * dxi[a] - j12 * deta[a]);
            gf_real gy = inv * (-j21 * dxi[a] + j11 * deta[a]);
            if (dndx) dndx[a] = gx;
            if (dndy) dndy[a] = gy;
        }
    }
    return GF_OK;
}

GFDEF void gf_fem_q4_b(const gf_real dndx[4], const gf_real dndy[4], gf_real b[24]) {
    int a;
    for (a = 0; a < 4; a++) { /* (5.46) */
        b[0 * 8 + 2 * a] = dndx[a];
        b[0 * 8 + 2 * a + 1] = GF_R(0.0);
        b[1 * 8 + 2 * a] = GF_R(0.0);
        b[1 * 8 + 2 * a + 1] = dndy[a];
        b[2 * 8 + 2 * a] = dndy[a];
        b[2 * 8 + 2 * a + 1] = dndx[a];
    }
}

/* An element result with a NaN/Inf (non-finite input, or overflow): zero it, GF_ENONFINITE. */
GF__PRIVATE gf_status gf__fem_finite_or_zero(gf_real *v, int n) {
    int i;
    for (i = 0; i < n; i++)
        if (!GF_ISFINITE(v[i])) break;
    if (i == n) return GF_OK;
    for (i = 0; i < n; i++) v[i] = GF_R(0.0);
    return GF_ENONFINITE;
}

/* A failure part-way through the Gauss loop: leave no partial (possibly non-finite) sums. */
GF__PRIVATE gf_status gf__fem_zero_fail(gf_real *v, int n, gf_status st) {
    int i;
    for (i = 0; i < n; i++) v[i] = GF_R(0.0);
    return st;
}

/* B, |J| w at Gauss point gp = 3 j + i. */
GF__PRIVATE gf_status gf__fem_q4_gp(const gf_real xe[4], const gf_real ye[4], int gp,
                                    gf_real b[24], gf_real *djw, gf_real n[4]) {
    gf_real xi, eta, wi, wj, det, dndx[4], dndy[4];
    gf_status st;
    gf_fem_gauss3(gp % 3, &xi, &wi);
    gf_fem_gauss3(gp / 3, &eta, &wj);
    st = gf_fem_q4_jacobian(xe, ye, xi, eta, NULL, &det, dndx, dndy);
    if (st != GF_OK) return st;
    if (b) gf_fem_q4_b(dndx, dndy, b);
    if (n) gf_fem_q4_shape(xi, eta, n, NULL, NULL);
    *djw = det * wi * wj; /* (5.49)-(5.50) */
    return GF_OK;
}

/* (5.53) with the C of Gauss point gp at c + gp * stride (stride 0: one C for all). */
GF__PRIVATE gf_status gf__fem_q4_stiffness(const gf_real xe[4], const gf_real ye[4],
                                           const gf_real *cs, int stride, gf_real ke[64]) {
    int gp, r, k, col;
    gf_real b[24], cb[24], djw;
    for (r = 0; r < 64; r++) ke[r] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) { /* (5.53) */
        const gf_real *c = cs + gp * stride;
        gf_status st = gf__fem_q4_gp(xe, ye, gp, b, &djw, NULL);
        if (st != GF_OK) return gf__fem_zero_fail(ke, 64, st);
        for (r = 0; r < 3; r++)
            for (col = 0; col < 8; col++)
                cb[r * 8 + col] =
                    c[r * 3] * b[col] + c[r * 3 + 1] * b[8 + col] + c[r * 3 + 2] * b[16 + col];
        for (r = 0; r < 8; r++)
            for (col = 0; col < 8; col++) {
                gf_real sum = GF_R(0.0);
                for (k = 0; k < 3; k++) sum += b[k * 8 + r] * cb[k * 8 + col];
                ke[r * 8 + col] += sum * djw;
            }
    }
    return gf__fem_finite_or_zero(ke, 64); /* NaN/Inf in c, or overflow */
}

GFDEF gf_status gf_fem_q4_stiffness(const gf_real xe[4], const gf_real ye[4], const gf_real c[9],
                                    gf_real ke[64]) {
    return gf__fem_q4_stiffness(xe, ye, c, 0, ke);
}

GFDEF gf_status gf_fem_q4_stiffness_gp(const gf_real xe[4], const gf_real ye[4],
                                       const gf_real c[81], gf_real ke[64]) {
    return gf__fem_q4_stiffness(xe, ye, c, 9, ke);
}

GFDEF gf_status gf_fem_q4_internal_force(const gf_real xe[4], const gf_real ye[4],
                                         const gf_real sigma[27], gf_real re[8]) {
    int gp, r;
    gf_real b[24], djw;
    for (r = 0; r < 8; r++) re[r] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) { /* (5.54) */
        const gf_real *s = sigma + 3 * gp;
        gf_status st = gf__fem_q4_gp(xe, ye, gp, b, &djw, NULL);
        if (st != GF_OK) return gf__fem_zero_fail(re, 8, st);
        for (r = 0; r < 8; r++) re[r] += (b[r] * s[0] + b[8 + r] * s[1] + b[16 + r] * s[2]) * djw;
    }
    return gf__fem_finite_or_zero(re, 8);
}

GFDEF gf_status gf_fem_q4_body_force(const gf_real xe[4], const gf_real ye[4], gf_real bx,
                                     gf_real by, gf_real fe[8], gf_real *area) {
    int gp, a;
    gf_real n[4], djw, ar = GF_R(0.0);
    for (a = 0; a < 8; a++) fe[a] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) { /* (5.55) */
        gf_status st = gf__fem_q4_gp(xe, ye, gp, NULL, &djw, n);
        if (st != GF_OK) return gf__fem_zero_fail(fe, 8, st);
        for (a = 0; a < 4; a++) {
            fe[2 * a] += n[a] * bx * djw;
            fe[2 * a + 1] += n[a] * by * djw;
        }
        ar += djw;
    }
    if (area) *area = ar;
    return gf__fem_finite_or_zero(fe, 8);
}

GFDEF gf_status gf_fem_q4_strains(const gf_real xe[4], const gf_real ye[4], const gf_real ue[8],
                                  gf_real eps[27]) {
    int gp, r, c;
    gf_real b[24], djw;
    for (gp = 0; gp < 9; gp++) {
        gf_status st = gf__fem_q4_gp(xe, ye, gp, b, &djw, NULL);
        if (st != GF_OK) return gf__fem_zero_fail(eps, 27, st);
        for (r = 0; r < 3; r++) {
            gf_real sum = GF_R(0.0);
            for (c = 0; c < 8; c++) sum += b[r * 8 + c] * ue[c];
            eps[3 * gp + r] = sum;
        }
    }
    return gf__fem_finite_or_zero(eps, 27);
}

GFDEF void gf_fem_edge_load(gf_real xj, gf_real yj, gf_real xk, gf_real yk, const gf_real f[4],
                            gf_real out[4]) {
    gf_real dx = xk - xj, dy = yk - yj, l6 = GF_SQRT(dx * dx + dy * dy) / GF_R(6.0);
    /* (5.60): L/6 [2 0 1 0; 0 2 0 1; 1 0 2 0; 0 1 0 2] f */
    out[0] = l6 * (GF_R(2.0) * f[0] + f[2]);
    out[1] = l6 * (GF_R(2.0) * f[1] + f[3]);
    out[2] = l6 * (f[0] + GF_R(2.0) * f[2]);
    out[3] = l6 * (f[1] + GF_R(2.0) * f[3]);
}

/* ---- axisymmetric Q4 ------------------------------------------------------------------------ */

GFDEF void gf_fem_q4_axi_b(const gf_real n[4], const gf_real dndx[4], const gf_real dndy[4],
                           gf_real r, gf_real b[32]) {
    int a, c;
    gf_real pb[24];
    gf_fem_q4_b(dndx, dndy, pb); /* the plane rows (5.46) */
    for (c = 0; c < 24; c++) b[c] = pb[c];
    for (a = 0; a < 4; a++) { /* d_tt = u_r / r */
        b[24 + 2 * a] = n[a] / r;
        b[24 + 2 * a + 1] = GF_R(0.0);
    }
}

/* B (4 x 8), r |J| w and the shape functions at Gauss point gp = 3 j + i; GF_EMESH at r <= 0. */
GF__PRIVATE gf_status gf__fem_q4_axi_gp(const gf_real xe[4], const gf_real ye[4], int gp,
                                        gf_real b[32], gf_real *djw, gf_real n[4]) {
    gf_real xi, eta, wi, wj, det, dndx[4], dndy[4], nn[4], r;
    gf_status st;
    gf_fem_gauss3(gp % 3, &xi, &wi);
    gf_fem_gauss3(gp / 3, &eta, &wj);
    st = gf_fem_q4_jacobian(xe, ye, xi, eta, NULL, &det, dndx, dndy);
    if (st != GF_OK) return st;
    gf_fem_q4_shape(xi, eta, nn, NULL, NULL);
    r = nn[0] * xe[0] + nn[1] * xe[1] + nn[2] * xe[2] + nn[3] * xe[3];
    if (!(r > GF_R(0.0))) return GF_EMESH; /* the element reaches x < 0 */
    if (b) gf_fem_q4_axi_b(nn, dndx, dndy, r, b);
    if (n) {
        int a;
        for (a = 0; a < 4; a++) n[a] = nn[a];
    }
    *djw = det * wi * wj * r;
    return GF_OK;
}

GFDEF gf_status gf_fem_q4_axi_stiffness(const gf_real xe[4], const gf_real ye[4],
                                        const gf_real c[16], gf_real ke[64]) {
    int gp, r, k, col;
    gf_real b[32], cb[32], djw;
    for (r = 0; r < 64; r++) ke[r] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) {
        gf_status st = gf__fem_q4_axi_gp(xe, ye, gp, b, &djw, NULL);
        if (st != GF_OK) return gf__fem_zero_fail(ke, 64, st);
        for (r = 0; r < 4; r++)
            for (col = 0; col < 8; col++)
                cb[r * 8 + col] = c[r * 4] * b[col] + c[r * 4 + 1] * b[8 + col] +
                                  c[r * 4 + 2] * b[16 + col] + c[r * 4 + 3] * b[24 + col];
        for (r = 0; r < 8; r++)
            for (col = 0; col < 8; col++) {
                gf_real sum = GF_R(0.0);
                for (k = 0; k < 4; k++) sum += b[k * 8 + r] * cb[k * 8 + col];
                ke[r * 8 + col] += sum * djw;
            }
    }
    return gf__fem_finite_or_zero(ke, 64);
}

GFDEF gf_status gf_fem_q4_axi_internal_force(const gf_real xe[4], const gf_real ye[4],
                                             const gf_real sigma[36], gf_real re[8]) {
    int gp, r;
    gf_real b[32], djw;
    for (r = 0; r < 8; r++) re[r] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) {
        const gf_real *s = sigma + 4 * gp;
        gf_status st = gf__fem_q4_axi_gp(xe, ye, gp, b, &djw, NULL);
        if (st != GF_OK) return gf__fem_zero_fail(re, 8, st);
        for (r = 0; r < 8; r++)
            re[r] += (b[r] * s[0] + b[8 + r] * s[1] + b[16 + r] * s[2] + b[24 + r] * s[3]) * djw;
    }
    return gf__fem_finite_or_zero(re, 8);
}

GFDEF gf_status gf_fem_q4_axi_body_force(const gf_real xe[4], const gf_real ye[4], gf_real bx,
                                         gf_real by, gf_real fe[8], gf_real *volume) {
    int gp, a;
    gf_real n[4], djw, v = GF_R(0.0);
    for (a = 0; a < 8; a++) fe[a] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) {
        gf_status st = gf__fem_q4_axi_gp(xe, ye, gp, NULL, &djw, n);
        if (st != GF_OK) return gf__fem_zero_fail(fe, 8, st);
        for (a = 0; a < 4; a++) {
            fe[2 * a] += n[a] * bx * djw;
            fe[2 * a + 1] += n[a] * by * djw;
        }
        v += djw;
    }
    if (volume) *volume = v;
    return gf__fem_finite_or_zero(fe, 8);
}

GFDEF gf_status gf_fem_q4_axi_strains(const gf_real xe[4], const gf_real ye[4],
                                      const gf_real ue[8], gf_real eps[36]) {
    int gp, r, c;
    gf_real b[32], djw;
    for (gp = 0; gp < 9; gp++) {
        gf_status st = gf__fem_q4_axi_gp(xe, ye, gp, b, &djw, NULL);
        if (st != GF_OK) return gf__fem_zero_fail(eps, 36, st);
        for (r = 0; r < 4; r++) {
            gf_real sum = GF_R(0.0);
            for (c = 0; c < 8; c++) sum += b[r * 8 + c] * ue[c];
            eps[4 * gp + r] = sum;
        }
    }
    return gf__fem_finite_or_zero(eps, 36);
}

GFDEF void gf_fem_edge_load_axi(gf_real xj, gf_real yj, gf_real xk, gf_real yk,
                                const gf_real f[4], gf_real out[4]) {
    gf_real dx = xk - xj, dy = yk - yj, l = GF_SQRT(dx * dx + dy * dy);
    /* int_0^1 N t r L ds with N, t, r linear: the weights 1/4 (jjj, kkk) and 1/12 (mixed) */
    gf_real wjj = l * (xj / GF_R(4.0) + xk / GF_R(12.0)), wjk = l * (xj + xk) / GF_R(12.0);
    gf_real wkk = l * (xj / GF_R(12.0) + xk / GF_R(4.0));
    out[0] = wjj * f[0] + wjk * f[2];
    out[1] = wjj * f[1] + wjk * f[3];
    out[2] = wjk * f[0] + wkk * f[2];
    out[3] = wjk * f[1] + wkk * f[3];
}

GFDEF gf_status gf_fem_mesh_check(const gf_fem_mesh *m, char *why) {
    int e, k, a, n;
    if (!m) {
        gf__why(why, "mesh is NULL");
        return GF_EINVAL;
    }
    if (m->nnodes < 4 || m->nelems < 1 || m->nedges < 0 || !m->x || !m->y || !m->elem ||
        !m->tag || (m->nedges > 0 && (!m->edge || !m->edge_tag))) {
        gf__why(why, "mesh needs nnodes >= 4, nelems >= 1 and its arrays (got %d nodes, %d "
                     "elements)",
                m->nnodes, m->nelems);
        return GF_EINVAL;
    }
    for (n = 0; n < m->nnodes; n++)
        if (!GF_ISFINITE(m->x[n]) || !GF_ISFINITE(m->y[n])) {
            gf__why(why, "node %d has a non-finite coordinate", n);
            return GF_EINVAL;
        }
    for (e = 0; e < m->nelems; e++) {
        gf_real xe[4], ye[4], det;
        for (a = 0; a < 4; a++) {
            n = m->elem[4 * e + a];
            if (n < 0 || n >= m->nnodes) {
                gf__why(why, "element %d: node index %d out of range", e, n);
                return GF_EMESH;
            }
            xe[a] = m->x[n];
            ye[a] = m->y[n];
        }
        for (a = 0; a < 13; a++) { /* 4 corners, then the 9 Gauss points */
            gf_real xi, eta;
            if (a < 4) {
                xi = (a == 1 || a == 2) ? GF_R(1.0) : GF_R(-1.0);
                eta = (a >= 2) ? GF_R(1.0) : GF_R(-1.0);
            } else {
                gf_fem_gauss3((a - 4) % 3, &xi, NULL);
                gf_fem_gauss3((a - 4) / 3, &eta, NULL);
            }
            if (gf_fem_q4_jacobian(xe, ye, xi, eta, NULL, &det, NULL, NULL) != GF_OK) {
                gf__why(why, "element %d (nodes %d %d %d %d) is inverted or degenerate: det J = "
                             "%g at (xi, eta) = (%g, %g)",
                        e, m->elem[4 * e], m->elem[4 * e + 1], m->elem[4 * e + 2],
                        m->elem[4 * e + 3], (double)det, (double)xi, (double)eta);
                return GF_EMESH;
            }
        }
    }
    for (k = 0; k < m->nedges; k++)
        for (a = 0; a < 2; a++)
            if (m->edge[2 * k + a] < 0 || m->edge[2 * k + a] >= m->nnodes) {
                gf__why(why, "edge %d: node index %d out of range", k, m->edge[2 * k + a]);
                return GF_EMESH;
            }
    if (why) why[0] = '\0';
    return GF_OK;
}

/* ---- boundary conditions per node ------------------------------------------------------------ */

GF__PRIVATE int gf__fem_node_kind(unsigned tag, int outlet_closed) {
    int floor = ((tag & GF_FEM_TAG_FLOOR) != 0) || (outlet_closed && (tag & GF_FEM_TAG_OUTLET));
    int wall = (tag & GF_FEM_TAG_WALL) != 0, axis = (tag & GF_FEM_TAG_AXIS) != 0;
    if (tag & GF_FEM_TAG_FEEDER) return (wall || axis) ? GF_FEM_NODE_FIXED : GF_FEM_NODE_ROLLER;
    if (floor && (axis || wall)) return GF_FEM_NODE_FIXED;
    if (floor) return GF_FEM_NODE_FLOOR;
    if (wall && axis) return GF_FEM_NODE_FIXED;
    if (wall) return GF_FEM_NODE_WALL;
    if (axis) return GF_FEM_NODE_AXIS;
    return GF_FEM_NODE_FREE;
}

GFDEF gf_status gf_fem_node_frames(const gf_fem_mesh *m, int outlet_closed, int *kind,
                                   gf_real *nrm, gf_real *len, int *nwall) {
    int n, k, cnt = 0;
    if (!m || !kind || !nrm || !len) return GF_EINVAL;
    for (n = 0; n < m->nnodes; n++) {
        kind[n] = gf__fem_node_kind(m->tag[n], outlet_closed);
        nrm[2 * n] = nrm[2 * n + 1] = len[n] = GF_R(0.0);
    }
    for (k = 0; k < m->nedges; k++) {
        int a = m->edge[2 * k], b = m->edge[2 * k + 1], i;
        int wall = (m->edge_tag[k] & GF_FEM_TAG_WALL) != 0;
        gf_real dx, dy, l;
        if (!wall && !(m->edge_tag[k] & GF_FEM_TAG_OUTLET)) continue;
        dx = m->x[b] - m->x[a];
        dy = m->y[b] - m->y[a];
        l = GF_SQRT(dx * dx + dy * dy);
        if (!(l > GF_R(0.0))) return GF_EMESH;
        for (i = 0; i < 2; i++) {
            int v = i ? b : a;
            if (!wall && kind[v] != GF_FEM_NODE_ROLLER) continue; /* outlet: feeder frames */
            nrm[2 * v] += dy / l; /* outward = right of a -> b (material on the left) */
            nrm[2 * v + 1] -= dx / l;
            if (wall) len[v] += GF_R(0.5) * l;
        }
    }
    for (n = 0; n < m->nnodes; n++) {
        gf_real l = GF_SQRT(nrm[2 * n] * nrm[2 * n] + nrm[2 * n + 1] * nrm[2 * n + 1]);
        if (kind[n] == GF_FEM_NODE_WALL || kind[n] == GF_FEM_NODE_ROLLER) {
            if (!(l > GF_R(0.0))) return GF_EMESH; /* tagged wall node without a wall edge */
            cnt += kind[n] == GF_FEM_NODE_WALL;
        }
        if (l > GF_R(0.0)) {
            nrm[2 * n] /= l;
            nrm[2 * n + 1] /= l;
        }
    }
    if (nwall) *nwall = cnt;
    return GF_OK;
}

GFDEF void gf_fem_wall_tangent(const gf_real n[2], gf_real t[2]) {
    t[0] = -n[1];
    t[1] = n[0];
    if (t[1] < GF_R(0.0) || (t[1] == GF_R(0.0) && t[0] < GF_R(0.0))) { /* tie: t_x > 0 */
        t[0] = -t[0];
        t[1] = -t[1];
    }
}


GFDEF void gf_fem_q4_rotate(const int nodes[4], const int *kind, const gf_real *nrm,
                            gf_real ke[64], gf_real fe[8]) {
    int a, r, c;
    for (a = 0; a < 4; a++) {
        int n = nodes[a];
        gf_real t[2];
        const gf_real *nv = nrm + 2 * n;
        if (kind[n] != GF_FEM_NODE_WALL && kind[n] != GF_FEM_NODE_ROLLER) continue;
        gf_fem_wall_tangent(nv, t);
        if (ke) {
            for (c = 0; c < 8; c++) { /* rows 2a, 2a+1 <- T_a^T rows */
                gf_real x0 = ke[(2 * a) * 8 + c], y0 = ke[(2 * a + 1) * 8 + c];
                ke[(2 * a) * 8 + c] = nv[0] * x0 + nv[1] * y0;
                ke[(2 * a + 1) * 8 + c] = t[0] * x0 + t[1] * y0;
            }
            for (r = 0; r < 8; r++) { /* columns 2a, 2a+1 <- T_a columns */
                gf_real x0 = ke[r * 8 + 2 * a], y0 = ke[r * 8 + 2 * a + 1];
                ke[r * 8 + 2 * a] = nv[0] * x0 + nv[1] * y0;
                ke[r * 8 + 2 * a + 1] = t[0] * x0 + t[1] * y0;
            }
        }
        if (fe) {
            gf_real x0 = fe[2 * a], y0 = fe[2 * a + 1];
            fe[2 * a] = nv[0] * x0 + nv[1] * y0;
            fe[2 * a + 1] = t[0] * x0 + t[1] * y0;
        }
    }
}

/* ---- static filling ------------------------------------------------------------------------------ */

GF__PRIVATE void gf__fem_elem_xy(const gf_fem_mesh *m, int e, gf_real xe[4], gf_real ye[4]) {
    int a;
    for (a = 0; a < 4; a++) {
        xe[a] = m->x[m->elem[4 * e + a]];
        ye[a] = m->y[m->elem[4 * e + a]];
    }
}

/* The geometry of every element at its 9 Gauss points, 13 reals each (117 per element):
   N_a (4), dN_a/dx (4), dN_a/dy (4), |J| w; rgp != NULL (axisymmetric): r |J| w (every
   integral per radian) and r itself in rgp[9 e + gp]. GF_EMESH naming the element where
   det J <= 0. The static filling's and the discharge's cache. */
GF__PRIVATE gf_status gf__fem_geometry(const gf_fem_mesh *m, gf_real *geo, gf_real *rgp,
                                       char *why) {
    int e, gp, a;
    for (e = 0; e < m->nelems; e++) {
        gf_real xe[4], ye[4], b[32], n[4], djw;
        gf__fem_elem_xy(m, e, xe, ye);
        for (gp = 0; gp < 9; gp++) {
            gf_real *g = geo + 117 * e + 13 * gp;
            gf_status st = rgp ? gf__fem_q4_axi_gp(xe, ye, gp, b, &djw, n)
                               : gf__fem_q4_gp(xe, ye, gp, b, &djw, n);
            if (st == GF_OK && rgp)
                rgp[9 * e + gp] = n[0] * xe[0] + n[1] * xe[1] + n[2] * xe[2] + n[3] * xe[3];
            if (st != GF_OK) {
                gf__why(why, "element %d: det J <= 0", e);
                return st;
            }
            for (a = 0; a < 4; a++) {
                g[a] = n[a];
                g[4 + a] = b[2 * a];          /* dN_a/dx: row d_xx */
                g[8 + a] = b[8 + 2 * a + 1];  /* dN_a/dy: row d_yy */
            }
            g[12] = djw;
        }
    }
    return GF_OK;
}

/* gf_fem_q4_strains from the cached geometry (the same sums in the same order). */
GF__PRIVATE void gf__fem_geo_strains(const gf_real *geo, const gf_real ue[8], gf_real eps[27]) {
    int gp, a;
    for (gp = 0; gp < 9; gp++) {
        const gf_real *dx = geo + 13 * gp + 4, *dy = geo + 13 * gp + 8;
        gf_real exx = GF_R(0.0), eyy = GF_R(0.0), gxy = GF_R(0.0);
        for (a = 0; a < 4; a++) { /* (5.46) */
            exx += dx[a] * ue[2 * a];
            eyy += dy[a] * ue[2 * a + 1];
            gxy += dy[a] * ue[2 * a];
            gxy += dx[a] * ue[2 * a + 1];
        }
        eps[3 * gp] = exx;
        eps[3 * gp + 1] = eyy;
        eps[3 * gp + 2] = gxy;
    }
}

/* gf_fem_q4_internal_force from the cached geometry (5.54). */
GF__PRIVATE void gf__fem_geo_internal(const gf_real *geo, const gf_real sigma[27], gf_real re[8]) {
    int gp, a;
    for (a = 0; a < 8; a++) re[a] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) {
        const gf_real *g = geo + 13 * gp, *sg = sigma + 3 * gp;
        for (a = 0; a < 4; a++) {
            re[2 * a] += (g[4 + a] * sg[0] + g[8 + a] * sg[2]) * g[12];
            re[2 * a + 1] += (g[8 + a] * sg[1] + g[4 + a] * sg[2]) * g[12];
        }
    }
}

/* K_e = sum_gp B^T C_gp B |J| w (5.53) from the cached geometry, using the two non-zeros of each
   column of B: C_gp (nc x nc) at cs + gp * stride (stride 0: one C). rgp != NULL (axisymmetric,
   nc = 4): the hoop row (N_b / r, 0) of B too, r = rgp[gp], and |J| w of the cache is r |J| w.
   One worker, compiled for the plane (nc 3, rgp NULL) and the axisymmetric element. */
GF__PRIVATE GF__INLINE void gf__fem_geo_stiffness_g(const gf_real *geo, const gf_real *rgp,
                                                   const gf_real *cs, int stride, const int nc,
                                                   gf_real ke[64]) {
    int gp, a, b, r;
    for (r = 0; r < 64; r++) ke[r] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) {
        const gf_real *g = geo + 13 * gp, *c = cs + gp * stride, *dx = g + 4, *dy = g + 8;
        gf_real cb[32], hb[4]; /* C B (nc x 8); the hoop row N_b / r */
        if (nc == 4)
            for (b = 0; b < 4; b++) hb[b] = g[b] / rgp[gp];
        for (r = 0; r < nc; r++)
            for (b = 0; b < 4; b++) { /* column 2b: (dx, 0, dy[, N/r]); 2b+1: (0, dy, dx[, 0]) */
                gf_real c0 = c[nc * r] * dx[b] + c[nc * r + 2] * dy[b];
                if (nc == 4) c0 += c[nc * r + 3] * hb[b];
                cb[8 * r + 2 * b] = c0 * g[12];
                cb[8 * r + 2 * b + 1] = (c[nc * r + 1] * dy[b] + c[nc * r + 2] * dx[b]) * g[12];
            }
        for (a = 0; a < 4; a++)
            for (b = 0; b < 8; b++) { /* row 2a: dx cb0 + dy cb2 [+ N/r cb3]; 2a+1: dy cb1 + dx cb2 */
                gf_real k0 = dx[a] * cb[b] + dy[a] * cb[16 + b];
                if (nc == 4) k0 += hb[a] * cb[24 + b];
                ke[8 * (2 * a) + b] += k0;
                ke[8 * (2 * a + 1) + b] += dy[a] * cb[8 + b] + dx[a] * cb[16 + b];
            }
    }
}

GF__PRIVATE void gf__fem_geo_stiffness(const gf_real *geo, const gf_real *cs, int stride,
                                       gf_real ke[64]) {
    gf__fem_geo_stiffness_g(geo, NULL, cs, stride, 3, ke);
}

/* The axisymmetric element (4 x 4 C_gp, stride 16 or 0): int B^T C B r dA. */
GF__PRIVATE void gf__fem_geo_stiffness_axi(const gf_real *geo, const gf_real *rgp,
                                           const gf_real *cs, int stride, gf_real ke[64]) {
    gf__fem_geo_stiffness_g(geo, rgp, cs, stride, 4, ke);
}

GFDEF gf_fem_static_params gf_fem_static_params_defaults(void) {
    gf_fem_static_params p;
    p.rho = GF_R(1800.0);
    p.g = GF_R(9.81);
    p.E = GF_R(50.0e6);
    p.poisson = GF_R(0.3);
    p.phi = GF_PI / GF_R(6.0);
    p.dilatancy = GF_R(0.0);
    p.mu_w = GF_R(0.25);
    p.top_pressure = GF_R(0.0);
    p.elastic = 0;
    p.flow_rule = GF_FEM_FLOW_DOUBLE_SHEARING;
    p.nodal_load = NULL;
    p.geometry = GF_GEOMETRY_PLANE;
    return p;
}

GF__PRIVATE gf_status gf__fem_static_params_check(const gf_fem_static_params *p, char *why) {
    if (!p) {
        gf__why(why, "params is NULL");
        return GF_EINVAL;
    }
#define GF__FEM_REQ(cond, ...)                                                                 \
    do {                                                                                       \
        if (!(cond)) {                                                                         \
            gf__why(why, __VA_ARGS__);                                                         \
            return GF_EINVAL;                                                                  \
        }                                                                                      \
    } while (0)
    GF__FEM_REQ(GF_ISFINITE(p->rho) && p->rho > GF_R(0.0), "rho must be finite and > 0 (got %g)",
                (double)p->rho);
    GF__FEM_REQ(GF_ISFINITE(p->g) && p->g >= GF_R(0.0), "g must be finite and >= 0 (got %g)",
                (double)p->g);
    GF__FEM_REQ(GF_ISFINITE(p->E) && p->E > GF_R(0.0), "E must be finite and > 0 (got %g)",
                (double)p->E);
    GF__FEM_REQ(GF_ISFINITE(p->poisson) && p->poisson >= GF_R(0.0) && p->poisson < GF_R(0.5),
                "poisson must be in [0, 0.5) (got %g)", (double)p->poisson);
    GF__FEM_REQ(GF_ISFINITE(p->phi) && p->phi > GF_R(0.0) && p->phi < GF_R(0.5) * GF_PI,
                "phi must be in (0, 90) deg (got %g rad)", (double)p->phi);
    GF__FEM_REQ(GF_ISFINITE(p->dilatancy) && p->dilatancy >= GF_R(0.0) && p->dilatancy <= p->phi,
                "dilatancy must be in [0, phi] (got %g rad)", (double)p->dilatancy);
    GF__FEM_REQ(GF_ISFINITE(p->mu_w) && p->mu_w >= GF_R(0.0),
                "mu_w must be finite and >= 0 (got %g)", (double)p->mu_w);
    GF__FEM_REQ(GF_ISFINITE(p->top_pressure) && p->top_pressure >= GF_R(0.0),
                "top_pressure must be finite and >= 0 (got %g)", (double)p->top_pressure);
    GF__FEM_REQ(p->flow_rule == GF_FEM_FLOW_DOUBLE_SHEARING || p->flow_rule == GF_FEM_FLOW_COAXIAL,
                "flow_rule %d unknown (0 double shearing, 1 coaxial)", p->flow_rule);
    GF__FEM_REQ(p->geometry == GF_GEOMETRY_PLANE || p->geometry == GF_GEOMETRY_AXISYMMETRIC,
                "geometry %d unknown (0 plane, 1 axisymmetric)", (int)p->geometry);
#undef GF__FEM_REQ
    return GF_OK;
}

/* The solver and double-shearing update choices of a config (static fill and discharge):
   checked, and GF_FEM_DS_DEFAULT replaced by the module's default dflt. */
GF__PRIVATE gf_status gf__fem_solver_resolve(gf_fem_solver solver, gf_fem_ds_update *upd,
                                             gf_fem_ds_update dflt, char *why) {
    if (solver != GF_FEM_SOLVER_NEWTON && solver != GF_FEM_SOLVER_MODIFIED) {
        gf__why(why, "config: solver %d unknown (0 Newton, 1 modified)", (int)solver);
        return GF_EINVAL;
    }
    if (*upd == GF_FEM_DS_DEFAULT) *upd = dflt;
    if (*upd != GF_FEM_DS_IMPLICIT && *upd != GF_FEM_DS_FROZEN) {
        gf__why(why, "config: ds_update %d unknown (0 default, 1 implicit, 2 frozen)", (int)*upd);
        return GF_EINVAL;
    }
    return GF_OK;
}

/* The one place numerical defaults are applied. */
GF__PRIVATE gf_status gf__fem_static_config_resolve(const gf_fem_static_config *in,
                                                    const gf_fem_static_params *par,
                                                    gf_fem_static_config *out, char *why) {
    gf_fem_static_config c;
    if (in)
        c = *in;
    else
        memset(&c, 0, sizeof(c));
    if (c.storage == GF_FEM_STORAGE_DEFAULT) c.storage = GF_FEM_BANDED;
    if (c.storage != GF_FEM_DENSE && c.storage != GF_FEM_BANDED && c.storage != GF_FEM_SKYLINE) {
        gf__why(why, "storage %d unknown", c.storage);
        return GF_EINVAL;
    }
    if (c.load_steps == 0) c.load_steps = par->elastic ? 1 : 10;
    if (c.start != GF_FEM_START_EXTRAPOLATED && c.start != GF_FEM_START_STEP) {
        gf__why(why, "config: start %d unknown", (int)c.start);
        return GF_EINVAL;
    }
    if (gf__fem_solver_resolve(c.solver, &c.ds_update, GF_FEM_DS_IMPLICIT, why) != GF_OK)
        return GF_EINVAL;
    if (c.ds_update == GF_FEM_DS_FROZEN && par->flow_rule == GF_FEM_FLOW_DOUBLE_SHEARING)
        c.solver = GF_FEM_SOLVER_MODIFIED; /* no consistent tangent of the frozen sub-steps */
    if (c.max_iter == 0)
        c.max_iter = c.solver == GF_FEM_SOLVER_NEWTON ? 50 : 2000;
    if (c.max_passes == 0) c.max_passes = 20;
    if (c.substeps == 0) c.substeps = 8;
    if (c.anderson == 0) c.anderson = 5;
    if (c.anderson < 0) c.anderson = 0;
    if (c.anderson > GF__ANDERSON_MAX) {
        gf__why(why, "config: anderson depth %d > %d", c.anderson, GF__ANDERSON_MAX);
        return GF_EINVAL;
    }
#ifdef GRANFLOW_REAL_FLOAT
    if (c.rtol == GF_R(0.0)) c.rtol = GF_R(1e-3); /* float: rounding of f_int sums */
    if (c.yield_tol == GF_R(0.0)) c.yield_tol = GF_R(1e-4);
#else
    if (c.rtol == GF_R(0.0)) c.rtol = GF_R(1e-10);
    if (c.yield_tol == GF_R(0.0)) c.yield_tol = GF_R(1e-9);
#endif
    if (c.load_steps < 1 || c.max_iter < 1 || c.max_passes < 1 || c.substeps < 1 ||
        !GF_ISFINITE(c.rtol) || !(c.rtol > GF_R(0.0)) || !GF_ISFINITE(c.yield_tol) ||
        !(c.yield_tol > GF_R(0.0))) {
        gf__why(why, "config: load_steps, max_iter, max_passes, substeps, rtol, yield_tol must be "
                     "positive (or 0 = default)");
        return GF_EINVAL;
    }
    *out = c;
    return GF_OK;
}

/* Node position in the equation order. */
GF__PRIVATE int gf__fem_pos(const gf_fem_static_config *c, int v) {
    return c->node_order ? c->node_order[v] : v;
}

/* Counts and the memory-free band bound of the numbering. */
GF__PRIVATE gf_status gf__fem_static_counts(const gf_fem_mesh *m, const gf_fem_static_config *c,
                                            int *ndof, int *nwall, int *band, char *why) {
    int n, e, a, nd = 0, nw = 0, bw = 0;
    if (c->node_order) {
        for (n = 0; n < m->nnodes; n++)
            if (c->node_order[n] < 0 || c->node_order[n] >= m->nnodes) {
                gf__why(why, "node_order[%d] = %d out of range", n, c->node_order[n]);
                return GF_EINVAL;
            }
    }
    for (n = 0; n < m->nnodes; n++) {
        int k = gf__fem_node_kind(m->tag[n], 1);
        nd += (k == GF_FEM_NODE_FREE) ? 2 : (k == GF_FEM_NODE_FIXED) ? 0 : 1;
        if (k == GF_FEM_NODE_WALL) nw++;
    }
    for (e = 0; e < m->nelems; e++) {
        int lo = m->nnodes, hi = -1;
        for (a = 0; a < 4; a++) {
            int p = gf__fem_pos(c, m->elem[4 * e + a]);
            if (p < lo) lo = p;
            if (p > hi) hi = p;
        }
        if (2 * (hi - lo) + 1 > bw) bw = 2 * (hi - lo) + 1;
    }
    if (bw < 2) bw = 2;
    if (bw > nd - 1) bw = nd - 1; /* a half bandwidth: below the order (the matrix's bound) */
    *ndof = nd;
    *nwall = nw;
    *band = bw;
    return GF_OK;
}

/* Anderson mixing (type II, Walker & Ni 2011), the one mixer of the static fill and the
   discharge, of a fixed point x -> x + f(x) (f = A^-1 times the residual, A fixed):
   x_new = x + f - (dX + dF) gamma, gamma = argmin ||f - dF gamma||_2, dX and dF the differences
   of the last m = min(k, depth) consecutive pairs (x, f), solved by the normal equations with a
   ridge of 1e-10 of their largest diagonal (Cholesky). hist: 2 (depth + 1) vectors of stride
   n + 1 (the ring of iterates, then of corrections); k: pairs stored since the history
   (re)started; depth <= GF__ANDERSON_MAX. The pair (x, f) is stored, x replaced by x_new.
   Returns 0 when the small system is not positive definite (then x_new = x + f: the caller
   may restart its history), else 1. */
GF__PRIVATE int gf__anderson(int n, int depth, int k, gf_real *hist, gf_real *x, const gf_real *f) {
    int slots = depth + 1, mk, i, j, r, ok = 1;
    gf_real *xs = hist, *fs = hist + (size_t)slots * (size_t)(n + 1);
    gf_real gm[GF__ANDERSON_MAX * GF__ANDERSON_MAX], rhs[GF__ANDERSON_MAX],
        gam[GF__ANDERSON_MAX], ridge = GF_R(0.0);
    size_t col[GF__ANDERSON_MAX + 1];
    int cur = k % slots;
    for (i = 0; i < n; i++) {
        xs[(size_t)cur * (size_t)(n + 1) + (size_t)i] = x[i];
        fs[(size_t)cur * (size_t)(n + 1) + (size_t)i] = f[i];
    }
    mk = k < depth ? k : depth;
    /* column j (0..mk-1): slot k - mk + j + 1 minus slot k - mk + j; the slots' offsets once
       per call, not per entry */
    for (j = 0; j <= mk; j++) col[j] = (size_t)((k - mk + j) % slots) * (size_t)(n + 1);
#define GF__DF(j_, i_) (fs[col[(j_) + 1] + (size_t)(i_)] - fs[col[j_] + (size_t)(i_)])
#define GF__DX(j_, i_) (xs[col[(j_) + 1] + (size_t)(i_)] - xs[col[j_] + (size_t)(i_)])
    for (i = 0; i < mk; i++) {
        gf_real sum = GF_R(0.0);
        for (r = 0; r < n; r++) sum += GF__DF(i, r) * f[r];
        rhs[i] = sum;
        for (j = 0; j <= i; j++) {
            gf_real t = GF_R(0.0);
            for (r = 0; r < n; r++) t += GF__DF(i, r) * GF__DF(j, r);
            gm[i * GF__ANDERSON_MAX + j] = gm[j * GF__ANDERSON_MAX + i] = t;
        }
        if (gm[i * GF__ANDERSON_MAX + i] > ridge) ridge = gm[i * GF__ANDERSON_MAX + i];
    }
    ridge *= GF_R(1e-10);
    for (i = 0; i < mk; i++) gm[i * GF__ANDERSON_MAX + i] += ridge;
    for (j = 0; j < mk && ok; j++) { /* Cholesky in place (lower) */
        gf_real d = gm[j * GF__ANDERSON_MAX + j];
        for (r = 0; r < j; r++) d -= gm[j * GF__ANDERSON_MAX + r] * gm[j * GF__ANDERSON_MAX + r];
        if (!(d > GF_R(0.0)) || !GF_ISFINITE(d)) {
            ok = 0;
            break;
        }
        gm[j * GF__ANDERSON_MAX + j] = GF_SQRT(d);
        for (i = j + 1; i < mk; i++) {
            gf_real t = gm[i * GF__ANDERSON_MAX + j];
            for (r = 0; r < j; r++) t -= gm[i * GF__ANDERSON_MAX + r] * gm[j * GF__ANDERSON_MAX + r];
            gm[i * GF__ANDERSON_MAX + j] = t / gm[j * GF__ANDERSON_MAX + j];
        }
    }
    if (!ok) mk = 0;
    for (i = 0; i < mk; i++) { /* L L^T gamma = rhs */
        gf_real t = rhs[i];
        for (r = 0; r < i; r++) t -= gm[i * GF__ANDERSON_MAX + r] * gam[r];
        gam[i] = t / gm[i * GF__ANDERSON_MAX + i];
    }
    for (i = mk - 1; i >= 0; i--) {
        gf_real t = gam[i];
        for (r = i + 1; r < mk; r++) t -= gm[r * GF__ANDERSON_MAX + i] * gam[r];
        gam[i] = t / gm[i * GF__ANDERSON_MAX + i];
    }
    for (r = 0; r < n; r++) {
        gf_real xn = x[r] + f[r];
        for (j = 0; j < mk; j++) xn -= gam[j] * (GF__DX(j, r) + GF__DF(j, r));
        x[r] = xn;
    }
#undef GF__DF
#undef GF__DX
    return ok;
}

/* The ring of gf__anderson: 2 (depth + 1) vectors of n + 1, or 0 bytes at depth 0; 0 on
   overflow. */
GF__PRIVATE int gf__anderson_hist_size(int depth, int n, size_t *count) {
    *count = 0;
    return depth <= 0 || gf_size_mul((size_t)(2 * (depth + 1)), (size_t)n + 1, count);
}

/* The equation numbering of the static and the discharge solvers, written once. Nodes in the
   order node_order (new_of_old, NULL = natural); per node two DOFs (x or un, y or ut) by the
   node's kind (gf_fem_node_frames): x/un has an equation at FREE and FLOOR nodes, y/ut at FREE,
   AXIS, WALL and ROLLER nodes (a wall or roller node's un is constrained, its ut always has an
   equation: a stuck node gets an identity row); eq[2n + k] = -1 where constrained. Then the
   pattern of the elements' equations on its caller buffer. old_of_new: nnodes ints of scratch.
   GF_EINVAL (why names it) when node_order is not a permutation. */
GF__PRIVATE gf_status gf__fem_number_equations(const gf_fem_mesh *m, const int *node_order, const int *kind,
                                               int *old_of_new, int *eq, int nd, void *pbuf, size_t pb,
                                               gf_fem_pattern *pat, char *why) {
    int n, p, e, a, next = 0;
    gf_status st;
    for (n = 0; n < m->nnodes; n++) old_of_new[n] = -1;
    for (n = 0; n < m->nnodes; n++) {
        p = node_order ? node_order[n] : n;
        if (p < 0 || p >= m->nnodes || old_of_new[p] != -1) {
            gf__why(why, "node_order is not a permutation (position %d)", p);
            return GF_EINVAL;
        }
        old_of_new[p] = n;
    }
    for (p = 0; p < m->nnodes; p++) {
        int k = kind[old_of_new[p]];
        n = old_of_new[p];
        eq[2 * n] = (k == GF_FEM_NODE_FREE || k == GF_FEM_NODE_FLOOR) ? next++ : -1;
        eq[2 * n + 1] =
            (k == GF_FEM_NODE_FREE || k == GF_FEM_NODE_AXIS || k == GF_FEM_NODE_WALL || k == GF_FEM_NODE_ROLLER)
                ? next++
                : -1;
    }
    st = gf_fem_pattern_init(nd, pbuf, pb, pat);
    for (e = 0; e < m->nelems && st == GF_OK; e++) {
        int eqs[8];
        for (a = 0; a < 4; a++) {
            eqs[2 * a] = eq[2 * m->elem[4 * e + a]];
            eqs[2 * a + 1] = eq[2 * m->elem[4 * e + a] + 1];
        }
        st = gf_fem_pattern_add_element(pat, 8, eqs);
    }
    if (st != GF_OK) gf__why(why, "pattern: %s", pat->why);
    return st;
}

GF__PRIVATE gf_status gf__fem_static_layout(gf_fem_static *s, unsigned char *base,
                                            const gf_fem_mesh *m, const gf_fem_static_config *c,
                                            int axi, int nd, int nw, int band, size_t *used,
                                            size_t *pat_bytes, void **pat_buf, size_t *mat_bytes,
                                            void **mat_buf) {
    int of = 0;
    size_t nn = (size_t)m->nnodes, ne = (size_t)m->nelems, pb = 0, mb = 0, mb2 = 0, hist = 0;
    gf_fem_matrix_params d;
    gf_fem_matrix_config dc;
    gf_status st;
    *used = 0;
#define GF__FEM_CARVE(field, type, count)                                                      \
    do {                                                                                       \
        type *p_ = (type *)gf__fem_carve(base, used, (count), sizeof(type), &of);              \
        if (s) s->field = p_;                                                                  \
    } while (0)
    GF__FEM_CARVE(kind_, int, nn);
    GF__FEM_CARVE(nrm_, gf_real, 2 * nn);
    GF__FEM_CARVE(len_, gf_real, nn);
    GF__FEM_CARVE(eq_, int, 2 * nn);
    GF__FEM_CARVE(wall_of_node_, int, nn);
    GF__FEM_CARVE(wall_node, int, (size_t)nw);
    GF__FEM_CARVE(wall_sigma_n, gf_real, (size_t)nw);
    GF__FEM_CARVE(wall_sigma_t, gf_real, (size_t)nw);
    GF__FEM_CARVE(wall_state, int, (size_t)nw);
    GF__FEM_CARVE(slip_sign_, int, (size_t)nw);
    GF__FEM_CARVE(u, gf_real, 2 * nn);
    GF__FEM_CARVE(u0_, gf_real, 2 * nn);
    GF__FEM_CARVE(reaction, gf_real, 2 * nn);
    GF__FEM_CARVE(fext_, gf_real, 2 * nn);
    GF__FEM_CARVE(fint_, gf_real, 2 * nn);
    GF__FEM_CARVE(du_, gf_real, (size_t)nd + 1);
    GF__FEM_CARVE(rhs_, gf_real, (size_t)nd + 1);
    GF__FEM_CARVE(ax_, gf_real, 2 * ((size_t)nd + 1));
    if (!gf__anderson_hist_size(c->anderson, nd, &hist)) return GF_ENOMEM;
    GF__FEM_CARVE(hist_, gf_real, hist);
    GF__FEM_CARVE(work_, gf_real, 2 * nn);
    GF__FEM_CARVE(sigma, gf_real, 27 * ne);
    GF__FEM_CARVE(sigma0_, gf_real, 27 * ne);
    if (axi) {
        GF__FEM_CARVE(sigma_hoop, gf_real, 9 * ne);
        GF__FEM_CARVE(sigma_hoop0_, gf_real, 9 * ne);
        GF__FEM_CARVE(rgp_, gf_real, 9 * ne);
    }
    GF__FEM_CARVE(ctan_, gf_real, c->solver == GF_FEM_SOLVER_NEWTON ? (axi ? 144 : 81) * ne : 0);
    GF__FEM_CARVE(kel_, gf_real, c->solver == GF_FEM_SOLVER_NEWTON ? 64 * ne : 0);
    GF__FEM_CARVE(geo_, gf_real, 117 * ne);
    GF__FEM_CARVE(plastic, unsigned char, 9 * ne);
    GF__FEM_CARVE(plastic0_, unsigned char, 9 * ne);
#undef GF__FEM_CARVE
    st = gf_fem_pattern_workspace_size(nd, &pb, NULL);
    if (st != GF_OK) return st;
    *pat_bytes = pb;
    *pat_buf = gf__fem_carve(base, used, pb, 1, &of);
    /* matrix: dense/banded exactly; skyline bounded by the banded size of the same band (the
       band layout 3 bw + 1 per column exceeds the skyline's 2 (bw + 1) plus offsets) */
    memset(&d, 0, sizeof(d));
    memset(&dc, 0, sizeof(dc));
    dc.storage = c->storage == GF_FEM_DENSE ? GF_FEM_DENSE : GF_FEM_BANDED;
    d.n = nd;
    d.bandwidth = band;
    st = gf_fem_matrix_workspace_size(&d, &dc, &mb, NULL);
    if (st != GF_OK) return st;
    if (c->storage == GF_FEM_SKYLINE) { /* the banded size as a bound */
        mb2 = mb + 256u;
        mb = mb2;
    }
    *mat_bytes = mb;
    *mat_buf = gf__fem_carve(base, used, mb, 1, &of);
    return of ? GF_ENOMEM : GF_OK;
}

/* ---- the geometry switch: what differs between plane strain and the axisymmetric element ---- */

/* An axisymmetric mesh lies in x = r >= 0. */
GF__PRIVATE gf_status gf__fem_axi_mesh_check(const gf_fem_mesh *m, char *why) {
    int n;
    for (n = 0; n < m->nnodes; n++)
        if (m->x[n] < GF_R(0.0)) {
            gf__why(why, "axisymmetric mesh: node %d at x = r = %g < 0", n, (double)m->x[n]);
            return GF_EMESH;
        }
    return GF_OK;
}

/* Axisymmetric tributary wall areas per radian, int N_a r ds over the wall edges (they turn the
   nodal wall reaction, N/rad, into a pressure), in place of gf_fem_node_frames' lengths. */
GF__PRIVATE void gf__fem_axi_wall_areas(const gf_fem_mesh *m, gf_real *len) {
    int n, k;
    const gf_real one[4] = {GF_R(1.0), GF_R(0.0), GF_R(1.0), GF_R(0.0)};
    for (n = 0; n < m->nnodes; n++) len[n] = GF_R(0.0);
    for (k = 0; k < m->nedges; k++) {
        int a = m->edge[2 * k], b = m->edge[2 * k + 1];
        gf_real out[4];
        if (!(m->edge_tag[k] & GF_FEM_TAG_WALL)) continue;
        gf_fem_edge_load_axi(m->x[a], m->y[a], m->x[b], m->y[b], one, out);
        len[a] += out[0];
        len[b] += out[2];
    }
}

/* Body force and volume of element e for the geometry (area in plane strain). */
GF__PRIVATE gf_status gf__fem_body(const gf_fem_mesh *m, gf_geometry geo, int e, gf_real bx,
                                   gf_real by, gf_real fe[8], gf_real *vol) {
    gf_real xe[4], ye[4];
    int a;
    for (a = 0; a < 4; a++) {
        xe[a] = m->x[m->elem[4 * e + a]];
        ye[a] = m->y[m->elem[4 * e + a]];
    }
    return geo == GF_GEOMETRY_AXISYMMETRIC ? gf_fem_q4_axi_body_force(xe, ye, bx, by, fe, vol)
                                           : gf_fem_q4_body_force(xe, ye, bx, by, fe, vol);
}

/* Consistent nodal forces of a linear traction on the edge a -> b for the geometry. */
GF__PRIVATE void gf__fem_edge(const gf_fem_mesh *m, gf_geometry geo, int a, int b,
                              const gf_real f[4], gf_real out[4]) {
    if (geo == GF_GEOMETRY_AXISYMMETRIC)
        gf_fem_edge_load_axi(m->x[a], m->y[a], m->x[b], m->y[b], f, out);
    else
        gf_fem_edge_load(m->x[a], m->y[a], m->x[b], m->y[b], f, out);
}

GFDEF gf_status gf_fem_static_workspace_size(const gf_fem_mesh *m, const gf_fem_static_params *par,
                                             const gf_fem_static_config *cfg, size_t *bytes,
                                             char *why) {
    gf_fem_static_config c;
    int nd, nw, band;
    size_t pb, mb;
    void *pp, *mp;
    gf_status st;
    if (!bytes) return GF_EINVAL;
    *bytes = 0;
    st = gf__fem_static_params_check(par, why);
    if (st != GF_OK) return st;
    st = gf__fem_static_config_resolve(cfg, par, &c, why);
    if (st != GF_OK) return st;
    st = gf_fem_mesh_check(m, why);
    if (st != GF_OK) return st;
    if (par->geometry == GF_GEOMETRY_AXISYMMETRIC) {
        st = gf__fem_axi_mesh_check(m, why);
        if (st != GF_OK) return st;
    }
    st = gf__fem_static_counts(m, &c, &nd, &nw, &band, why);
    if (st != GF_OK) return st;
    if (nd < 1) {
        gf__why(why, "no free degree of freedom");
        return GF_EINVAL;
    }
    if (par->nodal_load) {
        int i;
        for (i = 0; i < 2 * m->nnodes; i++)
            if (!GF_ISFINITE(par->nodal_load[i])) {
                gf__why(why, "nodal_load of node %d is not finite", i / 2);
                return GF_EINVAL;
            }
    }
    st = gf__fem_static_layout(NULL, NULL, m, &c, par->geometry == GF_GEOMETRY_AXISYMMETRIC, nd,
                               nw, band, bytes, &pb, &pp, &mb, &mp);
    if (st == GF_OK && !gf_size_add(*bytes, GF__ALIGN - 1u, bytes)) st = GF_ENOMEM; /* any alignment */
    if (st != GF_OK) gf__why(why, "workspace size overflows size_t");
    return st;
}

/* External loads at full magnitude: body force (0, -rho g) (5.55), the surcharge on the top
   edges as a normal traction (5.60) and the caller's nodal_load. */
GF__PRIVATE gf_status gf__fem_static_loads(gf_fem_static *s) {
    const gf_fem_mesh *m = s->mesh;
    int e, a, k, nn2 = 2 * m->nnodes;
    gf_real fe[8], area, w = GF_R(0.0);
    for (a = 0; a < nn2; a++) s->fext_[a] = GF_R(0.0);
    for (e = 0; e < m->nelems; e++) { /* per radian in the axisymmetric geometry */
        const int *en = m->elem + 4 * e;
        gf_status st = gf__fem_body(m, s->par.geometry, e, GF_R(0.0), -s->par.rho * s->par.g, fe,
                                    &area);
        if (st != GF_OK) return st;
        for (a = 0; a < 4; a++) {
            s->fext_[2 * en[a]] += fe[2 * a];
            s->fext_[2 * en[a] + 1] += fe[2 * a + 1];
        }
        w += s->par.rho * s->par.g * area;
    }
    if (s->par.top_pressure > GF_R(0.0))
        for (k = 0; k < m->nedges; k++) {
            int na = m->edge[2 * k], nb = m->edge[2 * k + 1];
            gf_real dx, dy, l, f[4], out[4];
            if (m->edge_tag[k] != GF_FEM_TAG_TOP) continue;
            dx = m->x[nb] - m->x[na];
            dy = m->y[nb] - m->y[na];
            l = GF_SQRT(dx * dx + dy * dy);
            /* pressure acts along -outward normal; outward = (dy, -dx)/l */
            f[0] = f[2] = -s->par.top_pressure * dy / l;
            f[1] = f[3] = s->par.top_pressure * dx / l;
            gf__fem_edge(m, s->par.geometry, na, nb, f, out);
            s->fext_[2 * na] += out[0];
            s->fext_[2 * na + 1] += out[1];
            s->fext_[2 * nb] += out[2];
            s->fext_[2 * nb + 1] += out[3];
            w -= out[1] + out[3];
        }
    if (s->par.nodal_load)
        for (a = 0; a < nn2; a++) {
            s->fext_[a] += s->par.nodal_load[a];
            if (a & 1) w -= s->par.nodal_load[a];
        }
    s->weight = w;
    return GF_OK;
}

GFDEF gf_status gf_fem_static_init(const gf_fem_mesh *m, const gf_fem_static_params *par,
                                   const gf_fem_static_config *cfg, void *buf, size_t bytes,
                                   gf_fem_static *s) {
    gf_fem_static_config c;
    int nd, nw, band, n, w;
    size_t need, pb, mb, exact;
    void *pbuf, *mbuf;
    gf_fem_matrix_params d;
    gf_fem_matrix_config dc;
    gf_status st;
    if (!s) return GF_EINVAL;
    memset(s, 0, sizeof(*s));
    st = gf_fem_static_workspace_size(m, par, cfg, &need, s->why);
    if (st != GF_OK) return st;
    if (!buf || bytes < need) {
        gf__why(s->why, "buffer of %lu bytes, need %lu", (unsigned long)bytes,
                (unsigned long)need);
        return GF_ETOOSMALL;
    }
    gf__fem_static_config_resolve(cfg, par, &c, NULL);
    gf__fem_static_counts(m, &c, &nd, &nw, &band, NULL);
    gf__fem_static_layout(s, gf__align(buf), m, &c, par->geometry == GF_GEOMETRY_AXISYMMETRIC,
                          nd, nw, band, &need, &pb, &pbuf, &mb,
                          &mbuf);
    s->mesh = m;
    s->par = *par;
    s->cfg = c;
    s->ndof = nd;
    s->nwall = nw;
    if (c.solver != GF_FEM_SOLVER_NEWTON) s->ctan_ = s->kel_ = NULL; /* carved with no room */
    st = gf_fem_node_frames(m, 1, s->kind_, s->nrm_, s->len_, NULL);
    if (st != GF_OK) {
        gf__why(s->why, "a node tagged as wall has no wall edge");
        return st;
    }
    if (par->geometry == GF_GEOMETRY_AXISYMMETRIC) gf__fem_axi_wall_areas(m, s->len_);
    /* wall list in node order */
    w = 0;
    for (n = 0; n < m->nnodes; n++) {
        s->wall_of_node_[n] = -1;
        if (s->kind_[n] == GF_FEM_NODE_WALL) {
            s->wall_of_node_[n] = w;
            s->wall_node[w++] = n;
        }
    }
    /* equations in node order, rotated (un, ut) at wall and roller nodes, and the pattern */
    st = gf__fem_number_equations(m, c.node_order, s->kind_, (int *)(void *)s->work_, s->eq_, nd, pbuf, pb,
                                  &s->pattern_, s->why); /* nnodes ints fit in 2 nnodes reals */
    if (st != GF_OK) return st;
    memset(&d, 0, sizeof(d));
    memset(&dc, 0, sizeof(dc));
    dc.storage = c.storage;
    /* LDL^T only for the symmetric elastic matrix: Newton's tangent is not symmetric (the
       non-associated coaxial flow, the double-shearing turn) */
    d.symmetric = (par->mu_w == GF_R(0.0)) && c.storage == GF_FEM_SKYLINE &&
                  (c.solver == GF_FEM_SOLVER_MODIFIED || par->elastic);
    d.pattern = &s->pattern_;
    st = gf_fem_matrix_workspace_size(&d, &dc, &exact, NULL);
    if (st != GF_OK || exact > mb) {
        gf__why(s->why, "matrix storage: need %lu bytes, reserved %lu", (unsigned long)exact,
                (unsigned long)mb);
        return st != GF_OK ? st : GF_ETOOSMALL;
    }
    st = gf_fem_matrix_init(&d, &dc, mbuf, mb, &s->a_);
    if (st != GF_OK) {
        gf__why(s->why, "matrix: %s", s->a_.why);
        return st;
    }
    st = gf__fem_static_loads(s);
    if (st != GF_OK) {
        gf__why(s->why, "loads: bad element");
        return st;
    }
    st = gf__fem_geometry(m, s->geo_, s->rgp_, s->why); /* rgp_ NULL in the plane */
    if (st == GF_OK && s->kel_) { /* the elastic element matrices, for the elastic elements */
        gf_real dmat[16];
        int e;
        st = s->rgp_ ? gf_elastic_matrix_axi(par->E, par->poisson, dmat)
                     : gf_elastic_matrix(par->E, par->poisson, dmat);
        for (e = 0; st == GF_OK && e < m->nelems; e++)
            if (s->rgp_)
                gf__fem_geo_stiffness_axi(s->geo_ + 117 * e, s->rgp_ + 9 * e, dmat, 0,
                                          s->kel_ + 64 * e);
            else
                gf__fem_geo_stiffness(s->geo_ + 117 * e, dmat, 0, s->kel_ + 64 * e);
    }
    return st;
}

GFDEF gf_status gf_fem_static_create(const gf_fem_mesh *m, const gf_fem_static_params *par,
                                     const gf_fem_static_config *cfg, const gf_allocator *alloc,
                                     gf_fem_static *s) {
    gf_fem_static_config c;
    size_t bytes, at, ob = 0, total;
    void *buf;
    int *order = NULL;
    gf_status st;
    if (!s) return GF_EINVAL;
    memset(s, 0, sizeof(*s));
    if (cfg)
        c = *cfg;
    else
        memset(&c, 0, sizeof(c));
    st = gf_fem_mesh_check(m, s->why);
    if (st != GF_OK) return st;
    if (c.rcm && !c.node_order) {
        gf_fem_rcm_params rd;
        gf_fem_rcm_config rc;
        if (!gf_size_mul((size_t)m->nnodes, sizeof(int), &ob)) return GF_ENOMEM;
        ob = (ob + 15u) & ~(size_t)15u;
        order = (int *)gf_alloc(alloc, ob);
        if (!order) {
            gf__why(s->why, "allocation of the node order failed");
            return GF_ENOMEM;
        }
        rd.nverts = m->nnodes;
        rd.nel = m->nelems;
        rd.npe = 4;
        rd.conn = m->elem;
        memset(&rc, 0, sizeof(rc));
        rc.dofs_per_node = 2;
        st = gf_fem_rcm_alloc(&rd, &rc, alloc, order, NULL);
        if (st != GF_OK) {
            gf_free(alloc, order);
            gf__why(s->why, "reverse Cuthill-McKee failed (%s)", gf_status_name(st));
            return st;
        }
        c.node_order = order;
    }
    st = gf_fem_static_workspace_size(m, par, &c, &bytes, s->why);
    if (st != GF_OK) {
        if (order) gf_free(alloc, order);
        return st;
    }
    at = bytes;
    if (order) at = (bytes + 15u) & ~(size_t)15u; /* the order starts 16-byte aligned */
    if (at < bytes || !gf_size_add(at, ob, &total)) {
        if (order) gf_free(alloc, order);
        return GF_ENOMEM;
    }
    st = gf__create_buffer(alloc, total, s->why, &buf);
    if (st != GF_OK) {
        gf_free(alloc, order);
        return st;
    }
    if (order) { /* keep the order inside the one block */
        memcpy((unsigned char *)buf + at, order, (size_t)m->nnodes * sizeof(int));
        gf_free(alloc, order);
        c.node_order = (const int *)(void *)((unsigned char *)buf + at);
    }
    st = gf_fem_static_init(m, par, &c, buf, bytes, s);
    s->mem_ = buf;
    if (alloc) s->alloc_ = *alloc;
    if (st != GF_OK) {
        char why[GF_WHY_SIZE];
        memcpy(why, s->why, sizeof(why));
        gf_fem_static_destroy(s);
        memcpy(s->why, why, sizeof(why));
    }
    return st;
}

GFDEF void gf_fem_static_destroy(gf_fem_static *s) {
    if (!s) return;
    gf__release_buffer(&s->alloc_, &s->mem_);
    memset(s, 0, sizeof(*s));
}

/* Effective friction coefficient of a wall node in its current state. */
GF__PRIVATE gf_real gf__fem_wall_mu(const gf_fem_static *s, int w) {
    return s->wall_state[w] == GF_FEM_WALL_SLIP ? s->par.mu_w * (gf_real)s->slip_sign_[w]
                                                : GF_R(0.0);
}

/* 1 when all 9 tangents (nc x nc) of an element equal D (its points elastic): K_e is then the
   cached elastic one, bit for bit (gf__fem_geo_stiffness of D). */
GF__PRIVATE int gf__fem_is_elastic(const gf_real *ctan, const gf_real *dmat, int nc) {
    int gp, k, n2 = nc * nc;
    for (gp = 0; gp < 9; gp++, ctan += n2)
        for (k = 0; k < n2; k++)
            if (ctan[k] != dmat[k]) return 0;
    return 1;
}

/* ||v||_2 (the Newton line searches of the static fill and the discharge). */
GF__PRIVATE gf_real gf__fem_norm2(const gf_real *v, int n) {
    gf_real sum = GF_R(0.0);
    int i;
    for (i = 0; i < n; i++) sum += v[i] * v[i];
    return GF_SQRT(sum);
}

/* The element matrix of gf__fem_static_matrix before the wall frames: K_D (ctan NULL), the
   cached elastic one where every tangent is D, or int B^T (C_gp + beta D) B (r) dA. d holds
   the elastic matrix (3 x 3, axisymmetric 4 x 4). The axisymmetric K_D is
   gf_fem_q4_axi_stiffness's (the modified solver's matrix as before Newton existed there). */
GF__PRIVATE gf_status gf__fem_static_element_matrix(const gf_fem_static *s, int e,
                                                    const gf_real *d, const gf_real *ctan,
                                                    gf_real beta, gf_real ke[64]) {
    int r, nc = s->rgp_ ? 4 : 3, n2 = nc * nc, stride = n2;
    const gf_real *geo = s->geo_ + 117 * e, *cs = ctan ? ctan + 9 * n2 * e : d;
    gf_real cb[144];
    if (ctan && beta > GF_R(0.0)) { /* C_gp + beta D: towards the elastic matrix */
        for (r = 0; r < 9 * n2; r++) cb[r] = cs[r] + beta * d[r % n2];
        cs = cb;
    } else if (ctan && s->kel_ && gf__fem_is_elastic(cs, d, nc)) {
        for (r = 0; r < 64; r++) ke[r] = s->kel_[64 * e + r]; /* the same sums */
        return GF_OK;
    } else if (!ctan && s->rgp_) {
        gf_real xe[4], ye[4];
        gf__fem_elem_xy(s->mesh, e, xe, ye);
        return gf_fem_q4_axi_stiffness(xe, ye, d, ke);
    } else if (!ctan)
        stride = 0;
    if (s->rgp_)
        gf__fem_geo_stiffness_axi(geo, s->rgp_ + 9 * e, cs, stride, ke);
    else
        gf__fem_geo_stiffness(geo, cs, stride, ke);
    return GF_OK;
}

/* Iteration matrix: the elastic K (ctan NULL) or the consistent tangent K_T = int B^T C_gp B
   (ctan: 81 per element, Newton) in the rotated frames (5.22), with the slip friction force in
   the tangential rows (row_t - s mu_w row_n: R_t = s mu_w R_n, (5.14)) and identity rows for
   stuck tangential DOFs. The elastic D keeps it positive definite apart from the friction rows.
   K_T is the exact Jacobian of the implicit returns; under the double-shearing rule its rotation
   part is negative at plastic points too (about -q/s', the non-coaxial instability of
   docs/design.md sec. 6), so it is factored with pivoting (banded, dense) or the skyline's
   pivot guard, and gf__fem_static_newton blends towards K_D where its direction fails. */
GF__PRIVATE gf_status gf__fem_static_matrix(gf_fem_static *s, const gf_real dmat[9],
                                            const gf_real *ctan, gf_real beta) {
    const gf_fem_mesh *m = s->mesh;
    int e, a, b, r;
    gf_real d16[16];
    gf_status st;
    const gf_real *d = dmat;
    if (s->rgp_) { /* axisymmetric: the 4 x 4 D (checked with dmat) */
        gf_elastic_matrix_axi(s->par.E, s->par.poisson, d16);
        d = d16;
    }
    gf_fem_matrix_zero(&s->a_);
    for (e = 0; e < m->nelems; e++) {
        gf_real ke[64], kr[64];
        int eqs[8];
        st = gf__fem_static_element_matrix(s, e, d, ctan, beta, ke);
        if (st != GF_OK) {
            gf__why(s->why, "element %d: det J <= 0", e);
            return st;
        }
        /* K' = T^T K T, T = diag(T_a), T_a = [n t] at wall nodes, I elsewhere */
        for (r = 0; r < 64; r++) kr[r] = ke[r];
        gf_fem_q4_rotate(m->elem + 4 * e, s->kind_, s->nrm_, kr, NULL);
        for (a = 0; a < 4; a++) {
            int n = m->elem[4 * e + a], w = s->wall_of_node_[n];
            gf_real smu;
            if (w < 0) continue;
            if (s->wall_state[w] == GF_FEM_WALL_STICK) {
                gf_real dg = kr[(2 * a + 1) * 8 + 2 * a + 1];
                for (b = 0; b < 8; b++) kr[(2 * a + 1) * 8 + b] = kr[b * 8 + 2 * a + 1] = 0;
                kr[(2 * a + 1) * 8 + 2 * a + 1] = dg;
                continue;
            }
            smu = gf__fem_wall_mu(s, w);
            if (smu != GF_R(0.0))
                for (b = 0; b < 8; b++) kr[(2 * a + 1) * 8 + b] -= smu * kr[(2 * a) * 8 + b];
        }
        for (a = 0; a < 4; a++) {
            eqs[2 * a] = s->eq_[2 * m->elem[4 * e + a]];
            eqs[2 * a + 1] = s->eq_[2 * m->elem[4 * e + a] + 1];
        }
        st = gf_fem_matrix_add_element(&s->a_, 8, eqs, kr);
        if (st != GF_OK) {
            gf__why(s->why, "assembly: %s", s->a_.why);
            return st;
        }
    }
    st = gf_fem_matrix_factor(&s->a_, NULL);
    s->factorizations++;
    if (st != GF_OK) gf__why(s->why, "iteration matrix: %s", s->a_.why);
    return st;
}

GFDEF int gf_fem_stress_update(const gf_fem_static_params *p, const gf_real dmat[9], int substeps,
                               gf_real yield_tol, const gf_real sig0[3], const gf_real deps[3],
                               gf_real sig[3]) {
    gf_real dsig[3], trial[3], ftr, f0, pref, alpha, lo, hi, de[3], h[9], t[3];
    int i, k, it;
    if (substeps < 1) substeps = 1;
    for (i = 0; i < 3; i++)
        dsig[i] = dmat[3 * i] * deps[0] + dmat[3 * i + 1] * deps[1] + dmat[3 * i + 2] * deps[2];
    for (i = 0; i < 3; i++) sig[i] = trial[i] = sig0[i] + dsig[i];
    if (p->elastic) return 0;
    pref = GF_FABS(trial[0]) + GF_FABS(trial[1]) + GF_FABS(trial[2]) + GF_FABS(sig0[0]) +
           GF_FABS(sig0[1]) + GF_FABS(sig0[2]);
    if (!(pref > GF_R(0.0))) return 0;
    ftr = gf_mc_yield(trial, p->phi);
    if (ftr <= yield_tol * pref) return 0;
    if (p->flow_rule == GF_FEM_FLOW_COAXIAL) { /* implicit return of the whole trial */
        if (gf_mc_return_dilatant(sig, p->E, p->poisson, p->phi, p->dilatancy, NULL) != GF_OK)
            for (i = 0; i < 3; i++) sig[i] = GF_R(1e30); /* shows as a bad residual */
        return 1;
    }
    /* fraction alpha of the increment that stays elastic: f(sig0 + alpha dsig) = 0 */
    f0 = gf_mc_yield(sig0, p->phi);
    alpha = GF_R(0.0);
    if (f0 < -yield_tol * pref) {
        lo = GF_R(0.0);
        hi = GF_R(1.0);
        for (it = 0; it < 60; it++) { /* bisection: f is convex along the line, one root */
            gf_real mid = GF_R(0.5) * (lo + hi);
            for (i = 0; i < 3; i++) t[i] = sig0[i] + mid * dsig[i];
            if (gf_mc_yield(t, p->phi) > GF_R(0.0))
                hi = mid;
            else
                lo = mid;
        }
        alpha = lo;
    }
    for (i = 0; i < 3; i++) {
        sig[i] = sig0[i] + alpha * dsig[i];
        de[i] = (GF_R(1.0) - alpha) * deps[i] / (gf_real)substeps;
    }
    for (k = 0; k < substeps; k++) {
        int use_h = gf_ds_loading(sig, de, p->E, p->poisson, p->phi, p->dilatancy, GF_R(0.0)) == 1;
        /* at a singular H (apex, Gn unbounded) gf_ds_tangent writes D: use it then */
        if (use_h) gf_ds_tangent(sig, p->E, p->poisson, p->phi, p->dilatancy, h);
        for (i = 0; i < 3; i++)
            t[i] = use_h ? h[3 * i] * de[0] + h[3 * i + 1] * de[1] + h[3 * i + 2] * de[2]
                         : dmat[3 * i] * de[0] + dmat[3 * i + 1] * de[1] + dmat[3 * i + 2] * de[2];
        for (i = 0; i < 3; i++) sig[i] += t[i];
        if (gf_mc_yield(sig, p->phi) > GF_R(0.0)) gf_mc_return(sig, p->phi); /* drift */
    }
    return 1;
}

GFDEF int gf_fem_stress_update_axi(const gf_fem_static_params *p, const gf_real d[16],
                                   const gf_real sig0[4], const gf_real deps[4], gf_real sig[4],
                                   gf_real c[16]) {
    gf_real tr[4], t[16], s1[4];
    gf_return_branch br = GF_RETURN_ELASTIC;
    gf_status st;
    int i, j, k;
    if (!p || !d || !sig0 || !deps || !sig) return (int)GF_EINVAL;
    for (i = 0; i < 4; i++)
        tr[i] = sig0[i] + d[4 * i] * deps[0] + d[4 * i + 1] * deps[1] + d[4 * i + 2] * deps[2] +
                d[4 * i + 3] * deps[3];
    if (p->elastic) {
        for (i = 0; i < 4; i++) sig[i] = tr[i];
        if (c)
            for (i = 0; i < 16; i++) c[i] = d[i];
        return 0;
    }
    st = p->flow_rule == GF_FEM_FLOW_COAXIAL
             ? gf_mc_return_axi(tr, p->E, p->poisson, p->phi, p->dilatancy, s1, t, &br)
             : gf_ds_return_axi(sig0, tr, GF_R(0.0), p->E, p->poisson, p->phi, p->dilatancy, s1,
                                t, NULL, &br);
    if (st != GF_OK) return (int)st;
    for (i = 0; i < 4; i++) sig[i] = s1[i];
    if (c) /* dsig/ddeps = dsig/dtrial D */
        for (i = 0; i < 4; i++)
            for (j = 0; j < 4; j++) {
                gf_real sum = GF_R(0.0);
                for (k = 0; k < 4; k++) sum += t[4 * i + k] * d[4 * k + j];
                c[4 * i + j] = sum;
            }
    return br == GF_RETURN_ELASTIC ? 0 : 1;
}

/* gf__fem_static_internal for the axisymmetric geometry: (rr, zz, rz, tt) states from the
   in-plane sigma and sigma_hoop, gf_fem_stress_update_axi, int B^T sigma r dA. */
GF__PRIVATE gf_status gf__fem_static_internal_axi(gf_fem_static *s) {
    const gf_fem_mesh *m = s->mesh;
    int e, a, gp, c, nn2 = 2 * m->nnodes;
    gf_real d16[16];
    gf_elastic_matrix_axi(s->par.E, s->par.poisson, d16);
    for (a = 0; a < nn2; a++) s->fint_[a] = GF_R(0.0);
    for (e = 0; e < m->nelems; e++) {
        gf_real xe[4], ye[4], ue[8], eps[36], re[8], s36[36];
        const int *en = m->elem + 4 * e;
        gf_status st;
        gf__fem_elem_xy(m, e, xe, ye);
        for (a = 0; a < 4; a++) {
            ue[2 * a] = s->u[2 * en[a]] - s->u0_[2 * en[a]];
            ue[2 * a + 1] = s->u[2 * en[a] + 1] - s->u0_[2 * en[a] + 1];
        }
        st = gf_fem_q4_axi_strains(xe, ye, ue, eps);
        if (st != GF_OK) return st;
        for (gp = 0; gp < 9; gp++) {
            int g = 9 * e + gp, pl;
            gf_real s0[4], s1[4], tol;
            for (c = 0; c < 3; c++) s0[c] = s->sigma0_[3 * g + c];
            s0[3] = s->sigma_hoop0_[g];
            pl = gf_fem_stress_update_axi(&s->par, d16, s0, eps + 4 * gp, s1,
                                          s->ctan_ ? s->ctan_ + 16 * g : NULL);
            if (pl < 0) return (gf_status)pl;
            for (c = 0; c < 3; c++) s->sigma[3 * g + c] = s36[4 * gp + c] = s1[c];
            s->sigma_hoop[g] = s36[4 * gp + 3] = s1[3];
            /* "plastic" = on the pyramid: just returned to it, or was on it and still is */
            tol = s->cfg.yield_tol * (GF_FABS(s1[0]) + GF_FABS(s1[1]) + GF_FABS(s1[3]));
            s->plastic[g] = (unsigned char)(!s->par.elastic &&
                                            (pl || (s->plastic0_[g] &&
                                                    !(gf_mc_yield_axi(s1, s->par.phi) < -tol))));
        }
        st = gf_fem_q4_axi_internal_force(xe, ye, s36, re);
        if (st != GF_OK) return st;
        for (a = 0; a < 4; a++) {
            s->fint_[2 * en[a]] += re[2 * a];
            s->fint_[2 * en[a] + 1] += re[2 * a + 1];
        }
    }
    return GF_OK;
}

/* gf_fem_stress_return with sp = sin(phi) of validated parameters: a trial clearly inside the
   cone (q < p sin(phi) by a margin of 64 eps, where the returns take their elastic branch
   too: s = trial, c = D exactly) skips the return's frame and moduli; sp = 0: never. */
GF__PRIVATE int gf__fem_stress_return(const gf_fem_static_params *p, gf_real sp,
                                      const gf_real dmat[9], const gf_real sig0[3],
                                      const gf_real deps[3], gf_real sig[3], gf_real c[9]) {
    gf_real tr[3], t[9], s1[3], pm, dx, ps;
    gf_return_branch br = GF_RETURN_ELASTIC;
    gf_status st;
    int i, j;
    if (!p || !dmat || !sig0 || !deps || !sig) return (int)GF_EINVAL;
    for (i = 0; i < 3; i++)
        tr[i] = sig0[i] + dmat[3 * i] * deps[0] + dmat[3 * i + 1] * deps[1] + dmat[3 * i + 2] * deps[2];
    pm = -GF_R(0.5) * (tr[0] + tr[1]);
    dx = GF_R(0.5) * (tr[0] - tr[1]);
    ps = pm * sp;
    if (p->elastic || (sp > GF_R(0.0) && pm > GF_R(0.0) && GF_ISFINITE(ps) && GF_ISFINITE(dx) &&
                       GF_ISFINITE(tr[2]) &&
                       dx * dx + tr[2] * tr[2] < ps * ps * (GF_R(1.0) - GF_R(64.0) * GF_REAL_EPSILON))) {
        for (i = 0; i < 3; i++) sig[i] = tr[i];
        if (c)
            for (i = 0; i < 9; i++) c[i] = dmat[i];
        return 0;
    }
    st = p->flow_rule == GF_FEM_FLOW_COAXIAL
             ? gf_mc_return_tangent(tr, p->E, p->poisson, p->phi, p->dilatancy, s1, t, &br)
             : gf_ds_return(sig0, tr, GF_R(0.0), p->E, p->poisson, p->phi, p->dilatancy, s1, t,
                            NULL, NULL, &br);
    if (st != GF_OK) return (int)st;
    for (i = 0; i < 3; i++) sig[i] = s1[i];
    if (c) /* dsig/ddeps = dsig/dtrial D */
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                c[3 * i + j] = t[3 * i] * dmat[j] + t[3 * i + 1] * dmat[3 + j] +
                               t[3 * i + 2] * dmat[6 + j];
    return br == GF_RETURN_ELASTIC ? 0 : 1;
}

GFDEF int gf_fem_stress_return(const gf_fem_static_params *p, const gf_real dmat[9],
                               const gf_real sig0[3], const gf_real deps[3], gf_real sig[3],
                               gf_real c[9]) {
    return gf__fem_stress_return(p, GF_R(0.0), dmat, sig0, deps, sig, c); /* every check */
}

/* Stresses from the displacements u (increment u - u0 from the start of the load step) and the
   internal forces f_int (5.33)/(5.54). */
GF__PRIVATE gf_status gf__fem_static_internal(gf_fem_static *s, const gf_real dmat[9]) {
    const gf_fem_mesh *m = s->mesh;
    int e, a, gp, pl2, nn2 = 2 * m->nnodes;
    gf_real sp = GF_SIN(s->par.phi); /* validated at init */
    /* the implicit returns: always with Newton, and for the double-shearing rule unless FROZEN
       (the modified solver with the coaxial rule or FROZEN keeps the former update exactly) */
    int implicit = s->cfg.solver == GF_FEM_SOLVER_NEWTON ||
                   (s->par.flow_rule == GF_FEM_FLOW_DOUBLE_SHEARING &&
                    s->cfg.ds_update == GF_FEM_DS_IMPLICIT);
    if (s->cfg.ds_update == GF_FEM_DS_FROZEN && s->par.flow_rule == GF_FEM_FLOW_DOUBLE_SHEARING)
        implicit = 0;
    s->residual_evaluations++;
    if (s->par.geometry == GF_GEOMETRY_AXISYMMETRIC) return gf__fem_static_internal_axi(s);
    for (a = 0; a < nn2; a++) s->fint_[a] = GF_R(0.0);
    for (e = 0; e < m->nelems; e++) {
        gf_real ue[8], eps[27], re[8];
        const int *en = m->elem + 4 * e;
        for (a = 0; a < 4; a++) {
            ue[2 * a] = s->u[2 * en[a]] - s->u0_[2 * en[a]];
            ue[2 * a + 1] = s->u[2 * en[a] + 1] - s->u0_[2 * en[a] + 1];
        }
        gf__fem_geo_strains(s->geo_ + 117 * e, ue, eps);
        for (gp = 0; gp < 9; gp++) {
            int g = 9 * e + gp, pl;
            if (implicit) {
                gf_real *ct = s->ctan_ ? s->ctan_ + 9 * g : NULL;
                pl = gf__fem_stress_return(&s->par, sp, dmat, s->sigma0_ + 3 * g, eps + 3 * gp,
                                           s->sigma + 3 * g, ct);
                if (pl < 0) return (gf_status)pl;
            } else {
                pl = gf_fem_stress_update(&s->par, dmat, s->cfg.substeps, s->cfg.yield_tol,
                                          s->sigma0_ + 3 * g, eps + 3 * gp, s->sigma + 3 * g);
                if (s->ctan_) /* no consistent tangent: the elastic one */
                    for (pl2 = 0; pl2 < 9; pl2++) s->ctan_[9 * g + pl2] = dmat[pl2];
            }
            { /* "plastic" = on the cone: just returned to it, or was on it and still is */
                const gf_real *sg = s->sigma + 3 * g;
                gf_real tol = s->cfg.yield_tol * (GF_FABS(sg[0]) + GF_FABS(sg[1]));
                int on_cone = s->plastic0_[g] && !(gf_mc_yield(sg, s->par.phi) < -tol);
                s->plastic[g] = (unsigned char)(!s->par.elastic && (pl || on_cone));
            }
        }
        gf__fem_geo_internal(s->geo_ + 117 * e, s->sigma + 27 * e, re);
        for (a = 0; a < 4; a++) {
            s->fint_[2 * en[a]] += re[2 * a];
            s->fint_[2 * en[a] + 1] += re[2 * a + 1];
        }
    }
    return GF_OK;
}

/* Residual of the equations: G = f_int - lambda f_ext per node, rotated at wall nodes, slip rows
   G_t - s mu_w G_n, stuck rows 0. Returns ||.||_inf; rhs = -residual per equation. Fills
   s->reaction with G in x, y. */
GF__PRIVATE gf_real gf__fem_static_residual(gf_fem_static *s, gf_real lambda) {
    const gf_fem_mesh *m = s->mesh;
    int n, k, nn = m->nnodes;
    gf_real nrm = GF_R(0.0);
    for (n = 0; n < nn; n++) {
        gf_real gx = s->fint_[2 * n] - lambda * s->fext_[2 * n];
        gf_real gy = s->fint_[2 * n + 1] - lambda * s->fext_[2 * n + 1];
        int w = s->wall_of_node_[n];
        s->reaction[2 * n] = gx;
        s->reaction[2 * n + 1] = gy;
        if (w >= 0) {
            gf_real t[2], gn, gt, r;
            gf_fem_wall_tangent(s->nrm_ + 2 * n, t);
            gn = s->nrm_[2 * n] * gx + s->nrm_[2 * n + 1] * gy;
            gt = t[0] * gx + t[1] * gy;
            r = s->wall_state[w] == GF_FEM_WALL_STICK ? GF_R(0.0) : gt - gf__fem_wall_mu(s, w) * gn;
            s->rhs_[s->eq_[2 * n + 1]] = -r;
            if (GF_FABS(r) > nrm || !GF_ISFINITE(r)) nrm = GF_ISFINITE(r) ? GF_FABS(r) : r;
            continue;
        }
        for (k = 0; k < 2; k++) {
            int q = s->eq_[2 * n + k];
            gf_real r = k ? gy : gx;
            if (k == 1 && s->kind_[n] == GF_FEM_NODE_ROLLER) { /* the tangential row */
                gf_real t[2];
                gf_fem_wall_tangent(s->nrm_ + 2 * n, t);
                r = t[0] * gx + t[1] * gy;
            }
            if (q < 0) continue;
            s->rhs_[q] = -r;
            if (GF_FABS(r) > nrm || !GF_ISFINITE(r)) nrm = GF_ISFINITE(r) ? GF_FABS(r) : r;
        }
    }
    return nrm;
}

/* Equation-space unknowns x <-> nodal displacements u (wall and roller nodes: x = ut,
   u = ut t, un = 0). */
GF__PRIVATE void gf__fem_x_from_u(const gf_fem_static *s, gf_real *x) {
    int n, k;
    for (n = 0; n < s->mesh->nnodes; n++) {
        if (s->kind_[n] == GF_FEM_NODE_WALL || s->kind_[n] == GF_FEM_NODE_ROLLER) {
            gf_real t[2];
            gf_fem_wall_tangent(s->nrm_ + 2 * n, t);
            x[s->eq_[2 * n + 1]] = t[0] * s->u[2 * n] + t[1] * s->u[2 * n + 1];
            continue;
        }
        for (k = 0; k < 2; k++)
            if (s->eq_[2 * n + k] >= 0) x[s->eq_[2 * n + k]] = s->u[2 * n + k];
    }
}

GF__PRIVATE void gf__fem_u_from_x(gf_fem_static *s, const gf_real *x) {
    int n, k;
    for (n = 0; n < s->mesh->nnodes; n++) {
        if (s->kind_[n] == GF_FEM_NODE_WALL || s->kind_[n] == GF_FEM_NODE_ROLLER) {
            gf_real t[2], ut = x[s->eq_[2 * n + 1]];
            gf_fem_wall_tangent(s->nrm_ + 2 * n, t);
            s->u[2 * n] = ut * t[0];
            s->u[2 * n + 1] = ut * t[1];
            continue;
        }
        for (k = 0; k < 2; k++)
            s->u[2 * n + k] = s->eq_[2 * n + k] >= 0 ? x[s->eq_[2 * n + k]] : GF_R(0.0);
    }
}

/* Stick/slip update from the converged pass (docs/design.md sec. 6). Returns the number of
   changes. */
GF__PRIVATE int gf__fem_static_contact(gf_fem_static *s, gf_real ftol) {
    int w, changes = 0;
    for (w = 0; w < s->nwall; w++) {
        int n = s->wall_node[w], st = s->wall_state[w], ns = st, sg = s->slip_sign_[w];
        gf_real t[2], rn, rt, nf, dut;
        gf_fem_wall_tangent(s->nrm_ + 2 * n, t);
        rn = s->nrm_[2 * n] * s->reaction[2 * n] + s->nrm_[2 * n + 1] * s->reaction[2 * n + 1];
        rt = t[0] * s->reaction[2 * n] + t[1] * s->reaction[2 * n + 1];
        nf = -rn; /* compressive normal force */
        dut = t[0] * (s->u[2 * n] - s->u0_[2 * n]) + t[1] * (s->u[2 * n + 1] - s->u0_[2 * n + 1]);
        if (st == GF_FEM_WALL_SLIP) {
            if (nf < -ftol)
                ns = GF_FEM_WALL_TENSION;
            else if ((gf_real)sg * dut < GF_R(0.0))
                ns = GF_FEM_WALL_STICK; /* moved against the assumed slip: adhesion */
        } else if (st == GF_FEM_WALL_STICK) {
            if (nf < -ftol)
                ns = GF_FEM_WALL_TENSION;
            else if (GF_FABS(rt) > s->par.mu_w * nf + ftol) {
                ns = GF_FEM_WALL_SLIP; /* friction exceeded: slips opposite to R_t */
                sg = rt > GF_R(0.0) ? -1 : 1;
            }
        } else if (nf > ftol) {
            ns = GF_FEM_WALL_SLIP;
            sg = dut > GF_R(0.0) ? 1 : -1;
        }
        if (ns != st || sg != s->slip_sign_[w]) changes++;
        s->wall_state[w] = ns;
        s->slip_sign_[w] = sg;
    }
    return changes;
}

GF__PRIVATE void gf__fem_static_monitor(const gf_fem_static *s, int step, int pass, int it,
                                        gf_real res) {
    if (s->cfg.monitor) s->cfg.monitor(s->cfg.monitor_user, step, pass, it, res);
}

/* One contact pass of modified NR (5.63): the elastic matrix A kept, Anderson mixing of the
   fixed point x -> x + A^-1 (f_ext - f_int(x)), from the current u (the load step's start or
   its extrapolation). */
GF__PRIVATE gf_status gf__fem_static_modified(gf_fem_static *s, const gf_real dmat[9], int step,
                                             int pass, gf_real lambda, gf_real fnorm,
                                             int *need_factor, gf_real *res_out) {
    int it, nd = s->ndof, hist0 = 0;
    gf_real res = GF_R(0.0), prev_res = GF_R(-1.0);
    gf_status st;
    char w2[GF_WHY_SIZE];
    if (*need_factor) {
        st = gf__fem_static_matrix(s, dmat, NULL, GF_R(0.0));
        if (st != GF_OK) return st;
        *need_factor = 0;
    }
    gf__fem_x_from_u(s, s->ax_);
    for (it = 0; it <= s->cfg.max_iter; it++) { /* modified NR (5.63), A fixed */
        gf_real *x = s->ax_;
        int k;
        st = gf__fem_static_internal(s, dmat);
        if (st != GF_OK) {
            gf__why(s->why, "stress update: bad element");
            return st;
        }
        res = gf__fem_static_residual(s, lambda);
        *res_out = res;
        if (!GF_ISFINITE(res)) {
            gf__why(s->why, "non-finite residual in load step %d", step);
            return GF_ENONFINITE;
        }
        gf__fem_static_monitor(s, step, pass, it, res / (fnorm * lambda));
        if (res <= s->cfg.rtol * fnorm * lambda) return GF_OK;
        if (it == s->cfg.max_iter) break;
        /* an accelerated step that made things much worse: restart the history */
        if (prev_res > GF_R(0.0) && res > GF_R(10.0) * prev_res) hist0 = it;
        prev_res = res;
        st = gf_fem_matrix_solve(&s->a_, s->rhs_, s->du_, w2);
        if (st != GF_OK) {
            gf__why(s->why, "solve: %s", w2);
            return st;
        }
        s->iterations++;
        if (s->cfg.anderson > 0) { /* x + f mixed with the last pairs since hist0 */
            if (!gf__anderson(nd, s->cfg.anderson, it - hist0, s->hist_, x, s->du_))
                hist0 = it + 1; /* a singular small system: the history restarts */
        } else {
            for (k = 0; k < nd; k++) x[k] += s->du_[k];
        }
        gf__fem_u_from_x(s, x);
    }
    return GF_ENOCONV;
}

/* gf_fem_static_solve, the finish: plastic points and the wall stresses from the reactions. */
GF__PRIVATE void gf__fem_static_finish(gf_fem_static *s) {
    const gf_fem_mesh *m = s->mesh;
    int i;
    s->plastic_points = 0;
    for (i = 0; i < 9 * m->nelems; i++) s->plastic_points += s->plastic[i];
    for (i = 0; i < s->nwall; i++) {
        int n = s->wall_node[i];
        gf_real t[2], rn, rt, l = s->len_[n];
        gf_fem_wall_tangent(s->nrm_ + 2 * n, t);
        rn = s->nrm_[2 * n] * s->reaction[2 * n] + s->nrm_[2 * n + 1] * s->reaction[2 * n + 1];
        rt = t[0] * s->reaction[2 * n] + t[1] * s->reaction[2 * n + 1];
        s->wall_sigma_n[i] = -rn / l;
        s->wall_sigma_t[i] = rt / l;
    }
    s->why[0] = '\0';
}

/* Stresses, forces and the residual at the unknowns x; ||residual||_2 in *r2. */
GF__PRIVATE gf_status gf__fem_static_eval(gf_fem_static *s, const gf_real dmat[9], gf_real lambda,
                                         const gf_real *x, gf_real *res, gf_real *r2) {
    gf_status st;
    gf__fem_u_from_x(s, x);
    st = gf__fem_static_internal(s, dmat);
    if (st != GF_OK) {
        gf__why(s->why, "stress update: bad element");
        return st;
    }
    *res = gf__fem_static_residual(s, lambda);
    *r2 = gf__fem_norm2(s->rhs_, s->ndof);
    if (!GF_ISFINITE(*res) || !GF_ISFINITE(*r2)) return GF_ENONFINITE;
    return GF_OK;
}

/* Newton's line search: x = x0 + alpha du, alpha halved (Armijo on ||residual||_2) up to `cuts`
   times. Returns 1 when the residual fell, 0 when not (the last trial is then the state). */
GF__PRIVATE int gf__fem_static_search(gf_fem_static *s, const gf_real dmat[9], gf_real lambda,
                                      int cuts, gf_real r2, gf_real *res, gf_real *r2n,
                                      gf_status *st) {
    int k, ls, nd = s->ndof;
    gf_real *x = s->ax_, *x0 = s->ax_ + nd + 1, alpha = GF_R(1.0);
    for (ls = 0; ls <= cuts; ls++, alpha *= GF_R(0.5)) {
        for (k = 0; k < nd; k++) x[k] = x0[k] + alpha * s->du_[k];
        *st = gf__fem_static_eval(s, dmat, lambda, x, res, r2n);
        if (*st == GF_OK && *r2n <= (GF_R(1.0) - GF_R(1e-4) * alpha) * r2) return 1;
    }
    return 0;
}

/* One linear solve for the step du = A^-1 (-residual) with the matrix of ctan (NULL: the elastic
   one; a tangent that does not factor falls back to it). */
GF__PRIVATE gf_status gf__fem_static_direction(gf_fem_static *s, const gf_real dmat[9],
                                              const gf_real *ctan, gf_real beta) {
    int k;
    char w2[GF_WHY_SIZE];
    gf_status st = gf__fem_static_matrix(s, dmat, ctan, beta);
    if (st == GF_ESINGULAR && ctan) st = gf__fem_static_matrix(s, dmat, NULL, GF_R(0.0));
    if (st != GF_OK) return st;
    for (k = 0; k < s->ndof; k++) s->du_[k] = s->rhs_[k]; /* -residual (b and x may alias) */
    st = gf_fem_matrix_solve(&s->a_, s->du_, s->du_, w2);
    if (st != GF_OK) gf__why(s->why, "solve: %s", w2);
    s->iterations++;
    return st;
}

/* One contact pass of full Newton from the current u: the tangent K_T of the returns assembled
   and factored every iteration, then a backtracking line search on ||residual||_2 (Armijo,
   halving). Where the Newton direction does not reduce the residual (K_T indefinite or
   singular: points at the stress-free apex carry no stiffness) the elastic matrix's direction
   is taken instead for that iteration (a modified step). Quadratic near the solution where the
   returns are smooth (tests/test_fem_static_newton.c). */
GF__PRIVATE gf_status gf__fem_static_newton(gf_fem_static *s, const gf_real dmat[9], int step,
                                           int pass, gf_real lambda, gf_real fnorm,
                                           gf_real *res_out) {
    int it, k, nd = s->ndof;
    gf_real *x = s->ax_, *x0 = s->ax_ + nd + 1, res = GF_R(0.0), r2 = GF_R(0.0), r2n = GF_R(0.0);
    gf_real beta = GF_R(0.0);
    gf_status st;
    gf__fem_x_from_u(s, x);
    st = gf__fem_static_eval(s, dmat, lambda, x, &res, &r2);
    *res_out = res;
    if (st != GF_OK) {
        if (st == GF_ENONFINITE) gf__why(s->why, "non-finite residual in load step %d", step);
        return st;
    }
    for (it = 0;; it++) {
        int ok;
        gf__fem_static_monitor(s, step, pass, it, res / (fnorm * lambda));
        if (res <= s->cfg.rtol * fnorm * lambda) return GF_OK;
        if (it == s->cfg.max_iter) return GF_ENOCONV;
        for (k = 0; k < nd; k++) x0[k] = x[k];
        beta *= GF_R(0.25);
        if (beta < GF_R(1e-3)) beta = GF_R(0.0);
        for (;;) { /* Levenberg-Marquardt in the elastic metric: K_T + beta K_D */
            st = gf__fem_static_direction(s, dmat, s->ctan_, beta);
            if (st != GF_OK) return st;
            ok = gf__fem_static_search(s, dmat, lambda, 4, r2, &res, &r2n, &st);
            if (ok || beta > GF_R(1e3)) break;
            beta = beta > GF_R(0.0) ? GF_R(4.0) * beta : GF_R(1e-2);
            gf__fem_static_eval(s, dmat, lambda, x0, &res, &r2); /* back to x0's residual */
            for (k = 0; k < nd; k++) x[k] = x0[k];
        }
        if (!ok && st != GF_OK) {
            gf__why(s->why, "non-finite residual in load step %d", step);
            return st;
        }
        r2 = r2n;
        *res_out = res;
    }
}

/* The first start of a load step (GF_FEM_START_EXTRAPOLATED, steps >= 2): the previous step's
   state extrapolated along the load, u = (step / (step - 1)) u0, stuck wall nodes at their
   start (docs/discharge.md sec. 12); the retry starts from u0 itself. */
GF__PRIVATE void gf__fem_static_extrapolate(gf_fem_static *s, int step) {
    gf_real ratio = (gf_real)step / (gf_real)(step - 1);
    int i, w;
    for (i = 0; i < 2 * s->mesh->nnodes; i++) s->u[i] = ratio * s->u0_[i];
    for (w = 0; w < s->nwall; w++)
        if (s->wall_state[w] == GF_FEM_WALL_STICK) {
            int n = s->wall_node[w];
            s->u[2 * n] = s->u0_[2 * n];
            s->u[2 * n + 1] = s->u0_[2 * n + 1];
        }
}

GFDEF gf_status gf_fem_static_solve(gf_fem_static *s) {
    const gf_fem_mesh *m;
    gf_real dmat[9], fnorm = GF_R(0.0), res = GF_R(0.0);
    int nn2, i, step, need_factor = 1, friction, newton;
    gf_status st;
    if (!s || !s->mesh) return GF_EINVAL;
    m = s->mesh;
    nn2 = 2 * m->nnodes;
    newton = s->cfg.solver == GF_FEM_SOLVER_NEWTON;
    st = gf_elastic_matrix(s->par.E, s->par.poisson, dmat);
    if (st != GF_OK) {
        gf__why(s->why, "elastic matrix: bad E or poisson");
        return st;
    }
    friction = s->par.mu_w > GF_R(0.0);
    for (i = 0; i < nn2; i++) s->u[i] = s->u0_[i] = s->reaction[i] = GF_R(0.0);
    for (i = 0; i < 27 * m->nelems; i++) s->sigma[i] = s->sigma0_[i] = GF_R(0.0);
    for (i = 0; i < 9 * m->nelems; i++) s->plastic[i] = s->plastic0_[i] = 0;
    if (s->sigma_hoop)
        for (i = 0; i < 9 * m->nelems; i++) s->sigma_hoop[i] = s->sigma_hoop0_[i] = GF_R(0.0);
    for (i = 0; i < s->nwall; i++) { /* filling: the material settles, slides down the wall */
        s->wall_state[i] = GF_FEM_WALL_SLIP;
        s->slip_sign_[i] = -1;
    }
    s->iterations = s->factorizations = s->contact_passes = s->plastic_points = 0;
    s->residual_evaluations = 0;
    for (i = 0; i < nn2; i++)
        if (GF_FABS(s->fext_[i]) > fnorm) fnorm = GF_FABS(s->fext_[i]);
    if (!(fnorm > GF_R(0.0))) fnorm = GF_R(1.0);
    for (step = 1; step <= s->cfg.load_steps; step++) {
        gf_real lambda = (gf_real)step / (gf_real)s->cfg.load_steps;
        int pass, retry, settled = 0;
        for (i = 0; i < nn2; i++) s->u0_[i] = s->u[i];
        for (i = 0; i < 27 * m->nelems; i++) s->sigma0_[i] = s->sigma[i];
        for (i = 0; i < 9 * m->nelems; i++) s->plastic0_[i] = s->plastic[i];
        if (s->sigma_hoop)
            for (i = 0; i < 9 * m->nelems; i++) s->sigma_hoop0_[i] = s->sigma_hoop[i];
        for (pass = 1; pass <= s->cfg.max_passes && !settled; pass++) {
            s->contact_passes++;
            /* every pass from the load step's start state extrapolated along the load (the
               proportional state, an exact solution of the step wherever the returns are
               homogeneous along it), and where that does not converge from the step's start
               itself; never from the previous pass (a stuck node must keep its start position;
               warm starts from the previous pass stalled at 0.48 of the load on a steep, rough
               (mu_w 0.6), dilatant (nu 20 deg) scene of tests/discharge_fixtures.h) */
            for (retry = step == 1 || s->cfg.start == GF_FEM_START_STEP; retry < 2; retry++) {
                if (!retry)
                    gf__fem_static_extrapolate(s, step);
                else
                    for (i = 0; i < nn2; i++) s->u[i] = s->u0_[i];
                st = newton ? gf__fem_static_newton(s, dmat, step, pass, lambda, fnorm, &res)
                            : gf__fem_static_modified(s, dmat, step, pass, lambda, fnorm,
                                                      &need_factor, &res);
                if (st != GF_ENOCONV) break;
            }
            s->residual = res / (fnorm * lambda);
            if (st == GF_ENOCONV) {
                gf__why(s->why, "load step %d, contact pass %d: residual %g of the load after "
                                "%d iterations",
                        step, pass, (double)s->residual, s->cfg.max_iter);
                return GF_ENOCONV;
            }
            if (st != GF_OK) return st;
            if (!friction) break;
            if (gf__fem_static_contact(s, s->cfg.rtol * fnorm * GF_R(10.0)) == 0)
                settled = 1;
            else
                need_factor = 1;
        }
        if (friction && !settled) {
            gf__why(s->why, "load step %d: stick/slip states still changing after %d passes",
                    step, s->cfg.max_passes);
            return GF_ENOCONV;
        }
    }
    gf__fem_static_finish(s);
    return GF_OK;
}

GFDEF gf_status gf_fem_static_section(const gf_fem_static *s, int j, gf_real *section,
                                      gf_real *wall_above, gf_real *load_above) {
    const gf_fem_mesh *m;
    int i, e, a, nx, jj;
    gf_real sec = GF_R(0.0), wall = GF_R(0.0), load = GF_R(0.0);
    if (!s || !s->mesh) return GF_EINVAL;
    m = s->mesh;
    nx = m->nx;
    if (nx < 1 || m->nrows < 1 || (nx + 1) * (m->nrows + 1) != m->nnodes) return GF_EUNSUPPORTED;
    if (j < 0 || j >= m->nrows) return GF_EINVAL;
    /* section: element row j (the only one above the line touching it), bottom nodes 0, 1 */
    for (i = 0; i < nx; i++) {
        gf_real xe[4], ye[4], re[8], fe[8], s36[36];
        e = j * nx + i;
        gf__fem_elem_xy(m, e, xe, ye);
        if (s->sigma_hoop) { /* axisymmetric: per radian */
            int gp, c;
            for (gp = 0; gp < 9; gp++) {
                for (c = 0; c < 3; c++) s36[4 * gp + c] = s->sigma[27 * e + 3 * gp + c];
                s36[4 * gp + 3] = s->sigma_hoop[9 * e + gp];
            }
        }
        if ((s->sigma_hoop ? gf_fem_q4_axi_internal_force(xe, ye, s36, re)
                           : gf_fem_q4_internal_force(xe, ye, s->sigma + 27 * e, re)) != GF_OK ||
            gf__fem_body(m, s->par.geometry, e, GF_R(0.0), -s->par.rho * s->par.g, fe, NULL) !=
                GF_OK)
            return GF_EMESH;
        for (a = 0; a < 2; a++) sec += re[2 * a + 1] - fe[2 * a + 1];
    }
    /* load above the line: weight of the elements in rows >= j plus the surcharge */
    for (e = j * nx; e < m->nelems; e++) {
        gf_real fe[8];
        if (gf__fem_body(m, s->par.geometry, e, GF_R(0.0), -s->par.rho * s->par.g, fe, NULL) !=
            GF_OK)
            return GF_EMESH;
        for (a = 0; a < 4; a++) load -= fe[2 * a + 1];
    }
    {
        /* plus the surcharge: the total external load minus the whole body weight */
        gf_real body = GF_R(0.0);
        for (e = 0; e < m->nelems; e++) {
            gf_real fe[8];
            if (gf__fem_body(m, s->par.geometry, e, GF_R(0.0), -s->par.rho * s->par.g, fe,
                             NULL) != GF_OK)
                return GF_EMESH;
            for (a = 0; a < 4; a++) body -= fe[2 * a + 1];
        }
        load += s->weight - body;
    }
    /* wall force on the nodes strictly above the line: R_y = f_int - f_ext there */
    for (jj = j + 1; jj <= m->nrows; jj++) {
        int n = jj * (nx + 1) + nx;
        if (s->kind_[n] == GF_FEM_NODE_WALL) wall += s->reaction[2 * n + 1];
    }
    if (section) *section = sec;
    if (wall_above) *wall_above = wall;
    if (load_above) *load_above = load;
    return GF_OK;
}

GFDEF gf_status gf_fem_static_section_centroids(const gf_fem_static *s, int j, gf_real *force,
                                                gf_real *wall_cut) {
    const gf_fem_mesh *m;
    int i, r, nx, rows = 0, jj;
    gf_real sum = GF_R(0.0), wall = GF_R(0.0);
    if (!s || !s->mesh || !force) return GF_EINVAL;
    m = s->mesh;
    nx = m->nx;
    if (nx < 1 || m->nrows < 1 || (nx + 1) * (m->nrows + 1) != m->nnodes) return GF_EUNSUPPORTED;
    if (j < 0 || j > m->nrows) return GF_EINVAL;
    for (r = j - 1; r <= j; r++) {
        if (r < 0 || r >= m->nrows) continue;
        rows++;
        for (i = 0; i < nx; i++) {
            int e = r * nx + i, n0 = j * (nx + 1) + i;
            gf_real w = m->x[n0 + 1] - m->x[n0]; /* axisymmetric: int r dr, per radian */
            if (s->sigma_hoop) w *= GF_R(0.5) * (m->x[n0 + 1] + m->x[n0]);
            sum -= s->sigma[27 * e + 3 * 4 + 1] * w;
        }
    }
    *force = sum / (gf_real)rows;
    for (jj = j; jj <= m->nrows; jj++) {
        int n = jj * (nx + 1) + nx;
        if (s->kind_[n] == GF_FEM_NODE_WALL)
            wall += (jj == j ? GF_R(0.5) : GF_R(1.0)) * s->reaction[2 * n + 1];
    }
    if (wall_cut) *wall_cut = wall;
    return GF_OK;
}

/* ===== END SECTION: ELEMENTS AND STATIC SILO implementation ===== */

/* =============================================================================================
   BEGIN SECTION: DISCHARGE implementation
   ========================================================================================== */

/* ---- parameters and configuration ------------------------------------------------------------ */

GFDEF gf_fem_discharge_params gf_fem_discharge_params_defaults(void) {
    gf_fem_discharge_params p;
    p.viscosity = GF_R(1000.0); /* Table 5.2: 0.001 s MPa */
    p.ramp_time = GF_R(0.2);
    p.settle_time = GF_R(0.1);
    p.keep_closed = 0;
    p.feeder_velocity = GF_R(0.0);
    p.feeder_profile = NULL;
    return p;
}

GF__PRIVATE gf_status gf__fem_dis_params_check(const gf_fem_discharge_params *p, char *why) {
    if (!p) {
        gf__why(why, "discharge params is NULL");
        return GF_EINVAL;
    }
    if (!GF_ISFINITE(p->viscosity) || p->viscosity < GF_R(0.0)) {
        gf__why(why, "viscosity must be finite and >= 0 (got %g)", (double)p->viscosity);
        return GF_EINVAL;
    }
    if (!GF_ISFINITE(p->ramp_time) || p->ramp_time < GF_R(0.0)) {
        gf__why(why, "ramp_time must be finite and >= 0 (got %g)", (double)p->ramp_time);
        return GF_EINVAL;
    }
    if (!GF_ISFINITE(p->settle_time) || p->settle_time < GF_R(0.0)) {
        gf__why(why, "settle_time must be finite and >= 0 (got %g)", (double)p->settle_time);
        return GF_EINVAL;
    }
    if (!GF_ISFINITE(p->feeder_velocity) || p->feeder_velocity < GF_R(0.0)) {
        gf__why(why, "feeder_velocity must be finite and >= 0 (got %g)",
                (double)p->feeder_velocity);
        return GF_EINVAL;
    }
    return GF_OK;
}

/* The one place the discharge defaults are applied. */
GF__PRIVATE gf_status gf__fem_dis_config_resolve(const gf_fem_discharge_config *in,
                                                 const gf_fem_static *s,
                                                 gf_fem_discharge_config *out, char *why) {
    gf_fem_discharge_config c;
    if (in)
        c = *in;
    else
        memset(&c, 0, sizeof(c));
    if (c.storage == GF_FEM_STORAGE_DEFAULT) c.storage = s->cfg.storage;
    if (c.storage != GF_FEM_DENSE && c.storage != GF_FEM_BANDED && c.storage != GF_FEM_SKYLINE) {
        gf__why(why, "storage %d unknown", c.storage);
        return GF_EINVAL;
    }
    if (c.dt == GF_R(0.0)) c.dt = GF_R(1e-3);
    if (c.dt_min == GF_R(0.0)) c.dt_min = c.dt / GF_R(1024.0);
    if (gf__fem_solver_resolve(c.solver, &c.ds_update, GF_FEM_DS_FROZEN, why) != GF_OK)
        return GF_EINVAL;
    /* the axisymmetric discharge returns every point implicitly whichever ds_update and keeps
       the modified solver under FROZEN (Newton cuts back where the double-shearing step fails
       to converge: docs/axisymmetric.md sec. 8) */
    if (c.ds_update == GF_FEM_DS_FROZEN && s->par.flow_rule == GF_FEM_FLOW_DOUBLE_SHEARING &&
        s->sigma_hoop)
        c.solver = GF_FEM_SOLVER_MODIFIED;
    if (c.max_iter == 0) c.max_iter = c.solver == GF_FEM_SOLVER_NEWTON ? 50 : 300;
#ifdef GRANFLOW_REAL_FLOAT /* precision-aware (see the defaults table in the manual) */
    if (c.rtol == GF_R(0.0)) c.rtol = GF_R(10.0) * GF_SQRT(GF_REAL_EPSILON); /* 3.45e-3 */
    if (c.vtol == GF_R(0.0)) c.vtol = GF_R(1e-4);
    if (c.vabs == GF_R(0.0)) c.vabs = GF_R(100.0) * GF_REAL_EPSILON; /* 1.19e-5 m/s */
    if (c.yield_tol == GF_R(0.0)) c.yield_tol = GF_R(1e-4);
#else
    if (c.rtol == GF_R(0.0)) c.rtol = GF_R(1e-6);
    if (c.vtol == GF_R(0.0)) c.vtol = GF_R(1e-6);
    if (c.vabs == GF_R(0.0)) c.vabs = GF_R(1e-12);
    if (c.yield_tol == GF_R(0.0)) c.yield_tol = GF_R(1e-9);
#endif
    if (c.anderson == 0) c.anderson = 5;
    if (c.anderson < 0) c.anderson = 0;
    if (c.max_passes == 0) c.max_passes = 10;
    if (c.smooth_v == GF_R(0.0)) c.smooth_v = GF_R(1e-3);
    if (c.anderson > GF__ANDERSON_MAX) {
        gf__why(why, "config: anderson depth %d > %d", c.anderson, GF__ANDERSON_MAX);
        return GF_EINVAL;
    }
    if (!GF_ISFINITE(c.dt) || !(c.dt > GF_R(0.0)) || !GF_ISFINITE(c.dt_min) ||
        !(c.dt_min > GF_R(0.0)) || c.max_iter < 1 || c.max_passes < 1 || !GF_ISFINITE(c.rtol) ||
        !(c.rtol > GF_R(0.0)) || !GF_ISFINITE(c.vtol) || !(c.vtol > GF_R(0.0)) ||
        !GF_ISFINITE(c.vabs) || !(c.vabs > GF_R(0.0)) || !GF_ISFINITE(c.smooth_v) ||
        !(c.smooth_v > GF_R(0.0)) || !GF_ISFINITE(c.yield_tol) || !(c.yield_tol > GF_R(0.0))) {
        gf__why(why, "discharge config: dt, dt_min, max_iter, max_passes, rtol, vtol, vabs, "
                     "smooth_v, yield_tol must be positive (or 0 = default)");
        return GF_EINVAL;
    }
    /* else the run's steps (up to (1 + GF_FEM_DIS_MIN_LAST) dt) would be refused */
    if (!((GF_R(1.0) + GF_FEM_DIS_MIN_LAST) * c.dt <= GF_FEM_DIS_MAX_SUBSTEPS * c.dt_min)) {
        gf__why(why, "discharge config: dt %g > %g dt_min (%g)", (double)c.dt,
                (double)GF_FEM_DIS_MAX_SUBSTEPS, (double)c.dt_min);
        return GF_EINVAL;
    }
    if (c.friction != GF_FEM_FRICTION_EXACT && c.friction != GF_FEM_FRICTION_SMOOTH) {
        gf__why(why, "friction model %d unknown", c.friction);
        return GF_EINVAL;
    }
    *out = c;
    return GF_OK;
}

/* Equations of the open-outlet numbering and the band bound of the node order. */
GF__PRIVATE void gf__fem_dis_counts(const gf_fem_mesh *m, const int *order, int *ndof, int *nwall,
                                    int *band) {
    int n, e, a, nd = 0, nw = 0, bw = 0;
    for (n = 0; n < m->nnodes; n++) {
        int k = gf__fem_node_kind(m->tag[n], 0);
        nd += (k == GF_FEM_NODE_FREE) ? 2 : (k == GF_FEM_NODE_FIXED) ? 0 : 1;
        if (k == GF_FEM_NODE_WALL) nw++;
    }
    for (e = 0; e < m->nelems; e++) {
        int lo = m->nnodes, hi = -1;
        for (a = 0; a < 4; a++) {
            int v = m->elem[4 * e + a], p = order ? order[v] : v;
            if (p < lo) lo = p;
            if (p > hi) hi = p;
        }
        if (2 * (hi - lo) + 1 > bw) bw = 2 * (hi - lo) + 1;
    }
    if (bw < 2) bw = 2;
    if (bw > nd - 1) bw = nd - 1; /* a half bandwidth: below the order (the matrix's bound) */
    *ndof = nd;
    *nwall = nw;
    *band = bw;
}

GF__PRIVATE gf_status gf__fem_dis_layout(gf_fem_discharge *d, unsigned char *base,
                                         const gf_fem_mesh *m, int axi, gf_fem_storage storage, int nd, int nw,
                                         int band, int depth, size_t *used, size_t *pat_bytes,
                                         void **pat_buf, size_t *mat_bytes, void **mat_buf) {
    int of = 0;
    size_t nn = (size_t)m->nnodes, ne = (size_t)m->nelems, pb = 0, mb = 0, hist;
    gf_fem_matrix_params md;
    gf_fem_matrix_config mc;
    gf_status st;
    *used = 0;
#define GF__DIS_CARVE(field, type, count)                                                      \
    do {                                                                                       \
        type *p_ = (type *)gf__fem_carve(base, used, (count), sizeof(type), &of);              \
        if (d) d->field = p_;                                                                  \
    } while (0)
    GF__DIS_CARVE(v, gf_real, 2 * nn);
    GF__DIS_CARVE(v_prev, gf_real, 2 * nn);
    GF__DIS_CARVE(vtmp_, gf_real, 2 * nn);
    GF__DIS_CARVE(sigma, gf_real, 27 * ne);
    GF__DIS_CARVE(sigma_s, gf_real, 27 * ne);
    GF__DIS_CARVE(strain_rate, gf_real, 27 * ne);
    GF__DIS_CARVE(sig_s_it_, gf_real, 27 * ne);
    GF__DIS_CARVE(d_it_, gf_real, 27 * ne);
    GF__DIS_CARVE(sig_it_, gf_real, 27 * ne);
    GF__DIS_CARVE(hmat_, gf_real, (axi ? 144 : 81) * ne);
    GF__DIS_CARVE(dsdw_, gf_real, (axi ? 36 : 27) * ne);
    GF__DIS_CARVE(dsds0_, gf_real, 81 * ne);
    GF__DIS_CARVE(geo_, gf_real, 117 * ne);
    GF__DIS_CARVE(plastic, unsigned char, 9 * ne);
    if (axi) {
        GF__DIS_CARVE(sigma_hoop, gf_real, 9 * ne);
        GF__DIS_CARVE(sigma_s_hoop, gf_real, 9 * ne);
        GF__DIS_CARVE(strain_rate_hoop, gf_real, 9 * ne);
        GF__DIS_CARVE(sig_s_it_h_, gf_real, 9 * ne);
        GF__DIS_CARVE(d_it_h_, gf_real, 9 * ne);
        GF__DIS_CARVE(sig_it_h_, gf_real, 9 * ne);
        GF__DIS_CARVE(rgp_, gf_real, 9 * ne);
        GF__DIS_CARVE(snode_h_, gf_real, nn);
    }
    GF__DIS_CARVE(reaction, gf_real, 2 * nn);
    GF__DIS_CARVE(reaction0_, gf_real, 2 * nn);
    GF__DIS_CARVE(f_outlet, gf_real, 2 * nn);
    GF__DIS_CARVE(vfeed_, gf_real, 2 * nn);
    GF__DIS_CARVE(fext_, gf_real, 2 * nn);
    GF__DIS_CARVE(force_, gf_real, 2 * nn);
    GF__DIS_CARVE(snode_, gf_real, 4 * nn);
    GF__DIS_CARVE(nrm_, gf_real, 2 * nn);
    GF__DIS_CARVE(len_, gf_real, nn);
    GF__DIS_CARVE(kind_, int, nn);
    GF__DIS_CARVE(eq_, int, 2 * nn);
    GF__DIS_CARVE(wall_of_node_, int, nn);
    GF__DIS_CARVE(closed_dof_, unsigned char, 2 * nn);
    GF__DIS_CARVE(probe_mask_, unsigned char, (size_t)nw + 1);
    GF__DIS_CARVE(wall_node, int, (size_t)nw + 1);
    GF__DIS_CARVE(wall_sigma_n, gf_real, (size_t)nw + 1);
    GF__DIS_CARVE(wall_sigma_t, gf_real, (size_t)nw + 1);
    GF__DIS_CARVE(wall_vt, gf_real, (size_t)nw + 1);
    GF__DIS_CARVE(wall_fn0_, gf_real, (size_t)nw + 1);
    GF__DIS_CARVE(wall_state, int, (size_t)nw + 1);
    GF__DIS_CARVE(slip_sign_, int, (size_t)nw + 1);
    GF__DIS_CARVE(state0_, int, (size_t)nw + 1);
    GF__DIS_CARVE(sign0_, int, (size_t)nw + 1);
    GF__DIS_CARVE(a_, gf_real, (size_t)nd + 1);
    GF__DIS_CARVE(da_, gf_real, (size_t)nd + 1);
    GF__DIS_CARVE(psi_, gf_real, (size_t)nd + 1);
    GF__DIS_CARVE(a0_, gf_real, (size_t)nd + 1); /* Newton: the iterate before the line search */
    /* Anderson history: iterates and corrections, depth + 1 each */
    if (!gf__anderson_hist_size(depth, nd, &hist)) return GF_ENOMEM;
    GF__DIS_CARVE(hist_, gf_real, hist);
#undef GF__DIS_CARVE
    st = gf_fem_pattern_workspace_size(nd, &pb, NULL);
    if (st != GF_OK) return st;
    *pat_bytes = pb;
    *pat_buf = gf__fem_carve(base, used, pb, 1, &of);
    /* matrix: bounded by the banded storage of the same band (as the static solver does) */
    memset(&md, 0, sizeof(md));
    memset(&mc, 0, sizeof(mc));
    mc.storage = storage == GF_FEM_DENSE ? GF_FEM_DENSE : GF_FEM_BANDED;
    md.n = nd;
    md.bandwidth = band;
    st = gf_fem_matrix_workspace_size(&md, &mc, &mb, NULL);
    if (st != GF_OK) return st;
    if (storage == GF_FEM_SKYLINE) mb += 256u;
    *mat_bytes = mb;
    *mat_buf = gf__fem_carve(base, used, mb, 1, &of);
    return of ? GF_ENOMEM : GF_OK;
}

GF__PRIVATE gf_status gf__fem_dis_check_static(const gf_fem_static *s, char *why) {
    if (!s || !s->mesh || !s->sigma) {
        gf__why(why, "static solver is NULL or not initialised");
        return GF_EINVAL;
    }
    if (s->contact_passes < 1) { /* (a zero load factorizes nothing: factorizations stays 0) */
        gf__why(why, "static solver not solved (call gf_fem_static_solve first)");
        return GF_EINVAL;
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_discharge_workspace_size(const gf_fem_static *s,
                                                const gf_fem_discharge_params *par,
                                                const gf_fem_discharge_config *cfg,
                                                size_t *bytes, char *why) {
    gf_fem_discharge_config c;
    int nd, nw, band;
    size_t pb, mb;
    void *pp, *mp;
    gf_status st;
    if (!bytes) return GF_EINVAL;
    *bytes = 0;
    st = gf__fem_dis_check_static(s, why);
    if (st != GF_OK) return st;
    st = gf__fem_dis_params_check(par, why);
    if (st != GF_OK) return st;
    if (par->feeder_profile) {
        int n;
        for (n = 0; n < s->mesh->nnodes; n++)
            if (!GF_ISFINITE(par->feeder_profile[n]) || par->feeder_profile[n] < GF_R(0.0)) {
                gf__why(why, "feeder_profile[%d] must be finite and >= 0 (got %g)", n,
                        (double)par->feeder_profile[n]);
                return GF_EINVAL;
            }
    }
    st = gf__fem_dis_config_resolve(cfg, s, &c, why);
    if (st != GF_OK) return st;
    gf__fem_dis_counts(s->mesh, s->cfg.node_order, &nd, &nw, &band);
    if (nd < 1) {
        gf__why(why, "no free degree of freedom");
        return GF_EINVAL;
    }
    st = gf__fem_dis_layout(NULL, NULL, s->mesh, s->sigma_hoop != NULL, c.storage, nd, nw, band,
                            c.anderson, bytes, &pb,
                            &pp, &mb, &mp);
    if (st == GF_OK && !gf_size_add(*bytes, GF__ALIGN - 1u, bytes)) st = GF_ENOMEM; /* any alignment */
    if (st != GF_OK) gf__why(why, "workspace size overflows size_t");
    return st;
}

/* Volume flux out through the boundary edge a -> b (material on the left, outward normal
   (dy, -dx)/l): int v.n ds (m^2/s), axisymmetric int v.n r ds (m^3/(s rad)), v linear. */
GF__PRIVATE gf_real gf__fem_dis_flux(const gf_fem_discharge *d, int a, int b) {
    const gf_fem_mesh *m = d->mesh;
    gf_real dx = m->x[b] - m->x[a], dy = m->y[b] - m->y[a], f[4], o[4], l;
    if (!d->rgp_)
        return GF_R(0.5) * ((d->v[2 * a] + d->v[2 * b]) * dy -
                            (d->v[2 * a + 1] + d->v[2 * b + 1]) * dx);
    f[0] = d->v[2 * a];
    f[1] = d->v[2 * a + 1];
    f[2] = d->v[2 * b];
    f[3] = d->v[2 * b + 1];
    gf_fem_edge_load_axi(m->x[a], m->y[a], m->x[b], m->y[b], f, o); /* int N v r ds */
    l = GF_SQRT(dx * dx + dy * dy);
    return l > GF_R(0.0) ? ((o[0] + o[2]) * dy - (o[1] + o[3]) * dx) / l : GF_R(0.0);
}

/* Wall stresses, flows and probes from the reaction R and the velocities. */
GF__PRIVATE void gf__fem_dis_outputs(gf_fem_discharge *d) {
    const gf_fem_mesh *m = d->mesh;
    int w, k, n;
    gf_real q = GF_R(0.0), top = GF_R(0.0), vmax = GF_R(0.0), vaxis = GF_R(0.0);
    for (w = 0; w < d->nwall; w++) {
        gf_real t[2], rn, rt, l;
        n = d->wall_node[w];
        l = d->len_[n];
        gf_fem_wall_tangent(d->nrm_ + 2 * n, t);
        rn = d->nrm_[2 * n] * d->reaction[2 * n] + d->nrm_[2 * n + 1] * d->reaction[2 * n + 1];
        rt = t[0] * d->reaction[2 * n] + t[1] * d->reaction[2 * n + 1];
        d->wall_sigma_n[w] = -rn / l;
        d->wall_sigma_t[w] = rt / l;
        d->wall_vt[w] = t[0] * d->v[2 * n] + t[1] * d->v[2 * n + 1];
    }
    d->probe_sigma_n[1] = d->probe_wall[1] >= 0 ? d->wall_sigma_n[d->probe_wall[1]] : GF_R(0.0);
    { /* probe 0: the segment's normal force over its length */
        gf_real fsum = GF_R(0.0), lsum = GF_R(0.0);
        for (w = 0; w < d->nwall; w++)
            if (d->probe_mask_[w]) {
                fsum += d->wall_sigma_n[w] * d->len_[d->wall_node[w]];
                lsum += d->len_[d->wall_node[w]];
            }
        d->probe_sigma_n[0] = lsum > GF_R(0.0) ? fsum / lsum : GF_R(0.0);
    }
    for (k = 0; k < m->nedges; k++) {
        gf_real flux = gf__fem_dis_flux(d, m->edge[2 * k], m->edge[2 * k + 1]);
        if (m->edge_tag[k] == GF_FEM_TAG_OUTLET) q += flux;
        if (m->edge_tag[k] == GF_FEM_TAG_TOP) top -= flux;
    }
    for (n = 0; n < m->nnodes; n++) {
        gf_real sp;
        if (!(m->tag[n] & GF_FEM_TAG_OUTLET)) continue;
        sp = GF_SQRT(d->v[2 * n] * d->v[2 * n] + d->v[2 * n + 1] * d->v[2 * n + 1]);
        if (sp > vmax) vmax = sp;
        if (m->tag[n] & GF_FEM_TAG_AXIS) vaxis = sp;
    }
    d->outlet_flow = q;
    d->top_flow = top;
    d->max_outlet_speed = vmax;
    d->axis_outlet_speed = vaxis;
}

/* The plastic flags and frozen tangents H for the next step (docs/design.md sec. 6: decided once
   per step from the step-start state sigma_s^n and strain rate d^n). */
GF__PRIVATE void gf__fem_dis_flags(gf_fem_discharge *d) {
    const gf_fem_static_params *p = &d->par;
    int g, ng = 9 * d->mesh->nelems, all = (d->cfg.noskip & GF_FEM_NOSKIP_PLASTIC) != 0;
    d->plastic_points = 0;
    if (d->rgp_) { /* axisymmetric: the implicit returns decide (no frozen H) */
        for (g = 0; g < ng; g++) {
            const gf_real *sg = d->sigma_s + 3 * g;
            gf_real s4[4], pm;
            int on;
            s4[0] = sg[0];
            s4[1] = sg[1];
            s4[2] = sg[2];
            s4[3] = d->sigma_s_hoop[g];
            pm = -(s4[0] + s4[1] + s4[3]) / GF_R(3.0);
            on = !p->elastic && pm > GF_R(0.0) &&
                 !(gf_mc_yield_axi(s4, p->phi) < -d->cfg.yield_tol * GF_R(2.0) * pm);
            d->plastic[g] = (unsigned char)on; /* on the pyramid after the step */
            d->plastic_points += on;
        }
        return;
    }
    if (p->flow_rule == GF_FEM_FLOW_COAXIAL ||
        (d->cfg.ds_update == GF_FEM_DS_IMPLICIT && !d->rgp_)) { /* implicit: the return decides */
        for (g = 0; g < ng; g++) {
            const gf_real *sg = d->sigma_s + 3 * g;
            gf_real pm = -GF_R(0.5) * (sg[0] + sg[1]);
            int on = !p->elastic && pm > GF_R(0.0) &&
                     !(gf_mc_yield(sg, p->phi) < -d->cfg.yield_tol * GF_R(2.0) * pm);
            d->plastic[g] = (unsigned char)on; /* on the cone after the step */
            d->plastic_points += on;
        }
        return;
    }
    for (g = 0; g < ng; g++) {
        int pl = 0;
        if (!p->elastic)
            pl = gf_ds_loading(d->sigma_s + 3 * g, d->strain_rate + 3 * g, p->E, p->poisson,
                               p->phi, p->dilatancy, GF_R(0.0)) == 1;
        d->plastic[g] = (unsigned char)pl;
        d->plastic_points += pl;
        if (pl || all) /* skip: H only where it is used */
            gf_ds_tangent(d->sigma_s + 3 * g, p->E, p->poisson, p->phi, p->dilatancy,
                          d->hmat_ + 9 * g);
    }
}

/* Probe 0's segment: the hopper wall nodes (transition and outlet corners excluded) within
   GF_FEM_PROBE_SEGMENT x the hopper wall length (transition corner to outlet corner) of the
   transition corner, and always probe_wall[0], the top one. Without a transition corner node
   (no bin wall) only probe_wall[0]. */
GF__PRIVATE void gf__fem_dis_probe_segment(gf_fem_discharge *d) {
    const gf_fem_mesh *m = d->mesh;
    int w, tr = -1, oc = -1;
    gf_real len = GF_R(0.0);
    for (w = 0; w < d->nwall; w++) {
        unsigned tg = m->tag[d->wall_node[w]];
        d->probe_mask_[w] = 0;
        if ((tg & GF_FEM_TAG_HOPPER_WALL) && (tg & GF_FEM_TAG_BIN_WALL)) tr = d->wall_node[w];
        if ((tg & GF_FEM_TAG_HOPPER_WALL) && (tg & GF_FEM_TAG_OUTLET)) oc = d->wall_node[w];
    }
    if (d->probe_wall[0] < 0) return;
    if (tr >= 0 && oc >= 0)
        len = GF_SQRT((m->x[tr] - m->x[oc]) * (m->x[tr] - m->x[oc]) +
                      (m->y[tr] - m->y[oc]) * (m->y[tr] - m->y[oc]));
    for (w = 0; w < d->nwall; w++) {
        int n = d->wall_node[w];
        unsigned tg = m->tag[n];
        gf_real dx, dy;
        if (!(tg & GF_FEM_TAG_HOPPER_WALL) || (tg & (GF_FEM_TAG_BIN_WALL | GF_FEM_TAG_OUTLET)))
            continue;
        if (w != d->probe_wall[0]) {
            if (tr < 0 || oc < 0) continue;
            dx = m->x[n] - m->x[tr];
            dy = m->y[n] - m->y[tr];
            if (GF_SQRT(dx * dx + dy * dy) > GF_FEM_PROBE_SEGMENT * len) continue;
        }
        d->probe_mask_[w] = 1;
        d->probe_nodes[0]++;
    }
    d->probe_nodes[1] = d->probe_wall[1] >= 0;
}

/* The feeder's node velocities at full speed (vfeed_): v.n = feeder_velocity with n the
   outward outlet normal (the ROLLER frame); at a FIXED feeder corner also v.e_x = 0 (axis) or
   v.n_w = 0 (wall), i.e. v = feeder_velocity c / (c.n) with c the axis or wall direction; both
   times feeder_profile[n] when given. */
GF__PRIVATE void gf__fem_dis_feeder(gf_fem_discharge *d) {
    const gf_fem_mesh *m = d->mesh;
    gf_real vf = d->dpar.feeder_velocity;
    int n, k;
    for (n = 0; n < 2 * m->nnodes; n++) d->vfeed_[n] = GF_R(0.0);
    d->feeder_ = 0;
    for (n = 0; n < m->nnodes; n++)
        if (d->kind_[n] == GF_FEM_NODE_ROLLER) {
            gf_real v = d->dpar.feeder_profile ? vf * d->dpar.feeder_profile[n] : vf;
            d->feeder_ = vf > GF_R(0.0);
            d->vfeed_[2 * n] = v * d->nrm_[2 * n];
            d->vfeed_[2 * n + 1] = v * d->nrm_[2 * n + 1];
        }
    for (k = 0; k < m->nedges; k++) { /* corners: the outlet edge's normal */
        int a = m->edge[2 * k], b = m->edge[2 * k + 1], i;
        gf_real nx, ny, l;
        if (!(m->edge_tag[k] & GF_FEM_TAG_OUTLET)) continue;
        nx = m->y[b] - m->y[a];
        ny = m->x[a] - m->x[b];
        l = GF_SQRT(nx * nx + ny * ny);
        for (i = 0; i < 2; i++) {
            gf_real c[2], cn;
            n = i ? b : a;
            if (d->kind_[n] != GF_FEM_NODE_FIXED || !(m->tag[n] & GF_FEM_TAG_FEEDER)) continue;
            if (m->tag[n] & GF_FEM_TAG_AXIS) {
                c[0] = GF_R(0.0);
                c[1] = GF_R(1.0);
            } else
                gf_fem_wall_tangent(d->nrm_ + 2 * n, c);
            cn = (c[0] * nx + c[1] * ny) / l;
            if (GF_FABS(cn) > GF_R(1e-3)) {
                gf_real v = d->dpar.feeder_profile ? vf * d->dpar.feeder_profile[n] : vf;
                d->vfeed_[2 * n] = v * c[0] / cn;
                d->vfeed_[2 * n + 1] = v * c[1] / cn;
            }
        }
    }
}

/* gf_fem_discharge_init, the initial state: the static filling state at rest (loads, stresses,
   reactions, wall states of the static solver s). */
GF__PRIVATE void gf__fem_dis_initial_state(gf_fem_discharge *d, const gf_fem_static *s) {
    const gf_fem_mesh *m = d->mesh;
    int n, w, nw = d->nwall;
    d->fscale_ = GF_R(0.0);
    for (n = 0; n < 2 * m->nnodes; n++) {
        d->fext_[n] = s->fext_[n]; /* gravity + surcharge at full load */
        d->v[n] = d->v_prev[n] = d->vtmp_[n] = GF_R(0.0);
        d->reaction[n] = s->reaction[n];
        d->f_outlet[n] = GF_R(0.0);
        if (GF_FABS(d->fext_[n]) > d->fscale_) d->fscale_ = GF_FABS(d->fext_[n]);
    }
    if (!(d->fscale_ > GF_R(0.0))) d->fscale_ = GF_R(1.0);
    for (n = 0; n < 27 * m->nelems; n++) {
        d->sigma[n] = d->sigma_s[n] = d->sig_it_[n] = d->sig_s_it_[n] = s->sigma[n];
        d->strain_rate[n] = d->d_it_[n] = GF_R(0.0);
    }
    if (d->rgp_)
        for (n = 0; n < 9 * m->nelems; n++) {
            d->sigma_hoop[n] = d->sigma_s_hoop[n] = d->sig_it_h_[n] = d->sig_s_it_h_[n] =
                s->sigma_hoop[n];
            d->strain_rate_hoop[n] = d->d_it_h_[n] = GF_R(0.0);
        }
    for (w = 0; w < nw; w++) {
        int ws = s->wall_of_node_[d->wall_node[w]];
        d->wall_state[w] = ws >= 0 ? s->wall_state[ws] : GF_FEM_WALL_STICK;
        d->slip_sign_[w] = ws >= 0 ? s->slip_sign_[ws] : -1;
        d->wall_fn0_[w] = GF_R(0.0);
    }
}

/* gf_fem_discharge_init, the probes: the hopper wall node just below the transition, and the one
   next to the outlet (then gf__fem_dis_probe_segment). */
GF__PRIVATE void gf__fem_dis_probes(gf_fem_discharge *d) {
    const gf_fem_mesh *m = d->mesh;
    gf_real ylo = GF_R(0.0), yhi = GF_R(0.0);
    int w, nw = d->nwall;
    d->probe_wall[0] = d->probe_wall[1] = -1;
    d->probe_nodes[0] = d->probe_nodes[1] = 0;
    for (w = 0; w < nw; w++) {
        unsigned tg = m->tag[d->wall_node[w]];
        gf_real y = m->y[d->wall_node[w]];
        if (!(tg & GF_FEM_TAG_HOPPER_WALL) || (tg & (GF_FEM_TAG_BIN_WALL | GF_FEM_TAG_OUTLET)))
            continue;
        if (d->probe_wall[0] < 0 || y > yhi) {
            d->probe_wall[0] = w;
            yhi = y;
        }
        if (d->probe_wall[1] < 0 || y < ylo) {
            d->probe_wall[1] = w;
            ylo = y;
        }
    }
    gf__fem_dis_probe_segment(d);
}

GFDEF gf_status gf_fem_discharge_init(const gf_fem_static *s, const gf_fem_discharge_params *par,
                                      const gf_fem_discharge_config *cfg, void *buf, size_t bytes,
                                      gf_fem_discharge *d) {
    gf_fem_discharge_config c;
    const gf_fem_mesh *m;
    int nd, nw, band, n, w;
    size_t need, pb, mb, exact;
    void *pbuf, *mbuf;
    gf_fem_matrix_params md;
    gf_fem_matrix_config mc;
    gf_status st;
    if (!d) return GF_EINVAL;
    memset(d, 0, sizeof(*d));
    st = gf_fem_discharge_workspace_size(s, par, cfg, &need, d->why);
    if (st != GF_OK) return st;
    if (!buf || bytes < need) {
        gf__why(d->why, "buffer of %lu bytes, need %lu", (unsigned long)bytes,
                (unsigned long)need);
        return GF_ETOOSMALL;
    }
    m = s->mesh;
    gf__fem_dis_config_resolve(cfg, s, &c, NULL);
    gf__fem_dis_counts(m, s->cfg.node_order, &nd, &nw, &band);
    gf__fem_dis_layout(d, gf__align(buf), m, s->sigma_hoop != NULL, c.storage, nd, nw, band,
                       c.anderson, &need,
                       &pb, &pbuf, &mb, &mbuf);
    d->mesh = m;
    d->par = s->par;
    d->dpar = *par;
    d->cfg = c;
    d->ndof = nd;
    d->nwall = nw;
    st = gf_fem_node_frames(m, 0, d->kind_, d->nrm_, d->len_, NULL);
    if (st != GF_OK) {
        gf__why(d->why, "a node tagged as wall has no wall edge");
        return st;
    }
    if (d->rgp_) gf__fem_axi_wall_areas(m, d->len_); /* axisymmetric: per radian */
    /* wall list in node order; the released DOFs of the closed outlet */
    w = 0;
    for (n = 0; n < m->nnodes; n++) {
        int k = d->kind_[n];
        d->wall_of_node_[n] = -1;
        d->closed_dof_[2 * n] = d->closed_dof_[2 * n + 1] = 0;
        if (k == GF_FEM_NODE_WALL) {
            d->wall_of_node_[n] = w;
            d->wall_node[w++] = n;
        }
        /* outlet nodes: v_y (or, at the wall corner, v_t) = 0 while closed (a feeder: its own
           constraint, vfeed_) */
        if ((m->tag[n] & GF_FEM_TAG_OUTLET) && k != GF_FEM_NODE_FIXED && k != GF_FEM_NODE_FLOOR &&
            k != GF_FEM_NODE_ROLLER)
            d->closed_dof_[2 * n + 1] = 1;
    }
    /* equations in the static solver's node order: (x, y), or (ut) at wall nodes */
    st = gf__fem_number_equations(m, s->cfg.node_order, d->kind_, (int *)(void *)d->force_, d->eq_, nd, pbuf, pb,
                                  &d->pattern_, d->why); /* nnodes ints fit in 2 nnodes reals */
    if (st != GF_OK) return st;
    gf__fem_dis_feeder(d);
    memset(&md, 0, sizeof(md));
    memset(&mc, 0, sizeof(mc));
    mc.storage = c.storage;
    md.symmetric = 0; /* A is non-symmetric: Mc, friction rows */
    md.pattern = &d->pattern_;
    st = gf_fem_matrix_workspace_size(&md, &mc, &exact, NULL);
    if (st != GF_OK || exact > mb) {
        gf__why(d->why, "matrix storage: need %lu bytes, reserved %lu", (unsigned long)exact,
                (unsigned long)mb);
        return st != GF_OK ? st : GF_ETOOSMALL;
    }
    st = gf_fem_matrix_init(&md, &mc, mbuf, mb, &d->a_mat_);
    if (st != GF_OK) {
        gf__why(d->why, "matrix: %s", d->a_mat_.why);
        return st;
    }
    st = gf__fem_geometry(d->mesh, d->geo_, d->rgp_, d->why);
    if (st != GF_OK) return st;
    gf__fem_dis_initial_state(d, s); /* the static filling state at rest */
    gf__fem_dis_probes(d);
    d->t = -par->settle_time;
    d->at_rest_ = 1;
    gf__fem_dis_flags(d);
    gf__fem_dis_outputs(d);
    d->why[0] = '\0';
    return GF_OK;
}

GFDEF gf_status gf_fem_discharge_create(const gf_fem_static *s,
                                        const gf_fem_discharge_params *par,
                                        const gf_fem_discharge_config *cfg,
                                        const gf_allocator *alloc, gf_fem_discharge *d) {
    size_t bytes;
    void *buf;
    gf_status st;
    if (!d) return GF_EINVAL;
    memset(d, 0, sizeof(*d));
    st = gf_fem_discharge_workspace_size(s, par, cfg, &bytes, d->why);
    if (st != GF_OK) return st;
    st = gf__create_buffer(alloc, bytes, d->why, &buf);
    if (st != GF_OK) return st;
    st = gf_fem_discharge_init(s, par, cfg, buf, bytes, d);
    d->mem_ = buf;
    if (alloc) d->alloc_ = *alloc;
    if (st != GF_OK) {
        char why[GF_WHY_SIZE];
        memcpy(why, d->why, sizeof(why));
        gf_fem_discharge_destroy(d);
        memcpy(d->why, why, sizeof(why));
    }
    return st;
}

GFDEF void gf_fem_discharge_destroy(gf_fem_discharge *d) {
    if (!d) return;
    gf__release_buffer(&d->alloc_, &d->mem_);
    memset(d, 0, sizeof(*d));
}

/* ---- one step ---------------------------------------------------------------------------------- */

GF__PRIVATE double gf__fem_dis_clock(const gf_fem_discharge *d) {
    return d->cfg.clock ? d->cfg.clock(d->cfg.clock_user) : 0.0;
}

/* Nodal values of the step-start stresses sigma_s^n for the convective gradient (sec. 5.5.4):
   area-weighted element means. */
GF__PRIVATE void gf__fem_dis_project(gf_fem_discharge *d) {
    const gf_fem_mesh *m = d->mesh;
    int n, e, gp, a, c;
    for (n = 0; n < 4 * m->nnodes; n++) d->snode_[n] = GF_R(0.0);
    if (d->snode_h_)
        for (n = 0; n < m->nnodes; n++) d->snode_h_[n] = GF_R(0.0);
    for (e = 0; e < m->nelems; e++) {
        gf_real mean[3] = {GF_R(0.0), GF_R(0.0), GF_R(0.0)}, area = GF_R(0.0), mh = GF_R(0.0);
        for (gp = 0; gp < 9; gp++) {
            gf_real djw = d->geo_[117 * e + 13 * gp + 12];
            for (c = 0; c < 3; c++) mean[c] += d->sigma_s[27 * e + 3 * gp + c] * djw;
            if (d->snode_h_) mh += d->sigma_s_hoop[9 * e + gp] * djw;
            area += djw;
        }
        for (a = 0; a < 4; a++) {
            n = m->elem[4 * e + a];
            for (c = 0; c < 3; c++) d->snode_[4 * n + c] += mean[c];
            d->snode_[4 * n + 3] += area;
            if (d->snode_h_) d->snode_h_[n] += mh;
        }
    }
    for (n = 0; n < m->nnodes; n++) {
        if (d->snode_[4 * n + 3] > GF_R(0.0)) {
            for (c = 0; c < 3; c++) d->snode_[4 * n + c] /= d->snode_[4 * n + 3];
            if (d->snode_h_) d->snode_h_[n] /= d->snode_[4 * n + 3];
        }
        /* symmetry: s_xy is odd in x, so 0 on the axis; the one-sided mean of the elements
           at x > 0 is not (measured: it slowed the axis outlet node 2-3% below its neighbour
           and made the transition probe ramp dependent, 4.4e5 vs 1.1e5 Pa) */
        if (m->tag[n] & GF_FEM_TAG_AXIS) d->snode_[4 * n + 2] = GF_R(0.0);
    }
}

/* The velocity gradient, the (B-bar) strain rate (rr, zz, rz, tt) and the convective stress
   rate v.grad(s_rr, s_zz, s_rz, s_tt) at an axisymmetric Gauss point (r = rgp_). */
GF__PRIVATE void gf__fem_dis_kin_axi(const gf_fem_discharge *d, int e, int gp, const gf_real ve[8],
                                     int bbar, gf_real dvbar, int conv, gf_real vv[2],
                                     gf_real gv[4], gf_real dd[4], gf_real cv[4]) {
    const gf_real *g = d->geo_ + 117 * e + 13 * gp, *nn = g, *dx = g + 4, *dy = g + 8;
    const int *en = d->mesh->elem + 4 * e;
    gf_real r = d->rgp_[9 * e + gp];
    int a, c;
    vv[0] = vv[1] = gv[0] = gv[1] = gv[2] = gv[3] = GF_R(0.0);
    for (a = 0; a < 4; a++) {
        vv[0] += nn[a] * ve[2 * a];
        vv[1] += nn[a] * ve[2 * a + 1];
        gv[0] += dx[a] * ve[2 * a];     /* dv_r/dr */
        gv[1] += dy[a] * ve[2 * a];     /* dv_r/dz */
        gv[2] += dx[a] * ve[2 * a + 1]; /* dv_z/dr */
        gv[3] += dy[a] * ve[2 * a + 1]; /* dv_z/dz */
    }
    dd[0] = gv[0];
    dd[1] = gv[3];
    dd[2] = gv[1] + gv[2];
    dd[3] = vv[0] / r; /* hoop rate v_r / r */
    if (bbar) { /* B-bar: the dilatation replaced by the element mean, deviator kept */
        gf_real cvol = (dvbar - dd[0] - dd[1] - dd[3]) / GF_R(3.0);
        dd[0] += cvol;
        dd[1] += cvol;
        dd[3] += cvol;
    }
    for (c = 0; c < 4; c++) {
        gf_real gx = GF_R(0.0), gy = GF_R(0.0);
        cv[c] = GF_R(0.0);
        if (!conv) continue;
        for (a = 0; a < 4; a++) {
            gf_real sv = c < 3 ? d->snode_[4 * en[a] + c] : d->snode_h_[en[a]];
            gx += dx[a] * sv;
            gy += dy[a] * sv;
        }
        cv[c] = vv[0] * gx + vv[1] * gy; /* v . grad sigma (5.2), no swirl */
    }
}

/* gf__fem_dis_element for the axisymmetric geometry (per radian): the trial
   sigma_s^n + dt (D d - (s w - w s) - v.grad s) on (rr, zz, rz, tt) (the hoop direction does
   not spin), the implicit return of the material's rule (gf_mc_return_axi, or
   gf_ds_return_axi with the spin w dt), the viscous stress mu (2, 2, 1, 2) d, and
   -int (B^T sigma + rho N (dv/dt + v.grad v)) r dA. Returns the number of returns. */
GF__PRIVATE int gf__fem_dis_element_axi(gf_fem_discharge *d, int e, gf_real h, int moving) {
    const gf_fem_mesh *m = d->mesh;
    const gf_fem_static_params *p = &d->par;
    const int *en = m->elem + 4 * e;
    gf_real ve[8], v0[8], fe[8], d16[16], mu = d->dpar.viscosity, rho = p->rho, dvbar = GF_R(0.0);
    int a, gp, c, returns = 0, conv = moving && d->cfg.convective >= 0, bbar = d->cfg.bbar >= 0;
    gf_elastic_matrix_axi(p->E, p->poisson, d16);
    for (a = 0; a < 4; a++) {
        ve[2 * a] = d->v[2 * en[a]];
        ve[2 * a + 1] = d->v[2 * en[a] + 1];
        v0[2 * a] = d->vtmp_[2 * en[a]];
        v0[2 * a + 1] = d->vtmp_[2 * en[a] + 1];
    }
    for (a = 0; a < 8; a++) fe[a] = GF_R(0.0);
    if (bbar) { /* (1/V) int (div v + v_r / r) r dA, V = int r dA */
        gf_real vol = GF_R(0.0), sum = GF_R(0.0);
        for (gp = 0; gp < 9; gp++) {
            const gf_real *g = d->geo_ + 117 * e + 13 * gp;
            gf_real r = d->rgp_[9 * e + gp];
            for (a = 0; a < 4; a++)
                sum += (g[4 + a] * ve[2 * a] + g[a] / r * ve[2 * a] + g[8 + a] * ve[2 * a + 1]) *
                       g[12];
            vol += g[12];
        }
        dvbar = sum / vol;
    }
    for (gp = 0; gp < 9; gp++) {
        const gf_real *g = d->geo_ + 117 * e + 13 * gp, *nn = g, *dx = g + 4, *dy = g + 8;
        int gi = 9 * e + gp;
        gf_real s0[4], tr[4], sn[4], st[4], vv[2], gv[4], dd[4], cv[4], sw[3], wxy, r, djw = g[12];
        gf_real *tt = d->hmat_ + 16 * gi, *ww = d->dsdw_ + 4 * gi; /* ds/dtrial, ds/dspin */
        gf_return_branch br = GF_RETURN_ELASTIC;
        gf_status rs = GF_OK;
        gf__fem_dis_kin_axi(d, e, gp, ve, bbar, dvbar, conv, vv, gv, dd, cv);
        r = d->rgp_[gi];
        for (c = 0; c < 3; c++) s0[c] = d->sigma_s[3 * gi + c];
        s0[3] = d->sigma_s_hoop[gi];
        wxy = GF_R(0.5) * (gv[1] - gv[2]); /* sec. 5.5.3 */
        gf_stress_spin(s0, wxy, sw);       /* in-plane only: the hoop axis does not turn */
        for (c = 0; c < 4; c++) {
            gf_real inc = d16[4 * c] * dd[0] + d16[4 * c + 1] * dd[1] + d16[4 * c + 2] * dd[2] +
                          d16[4 * c + 3] * dd[3];
            tr[c] = s0[c] + h * (inc - (c < 3 ? sw[c] : GF_R(0.0)) - cv[c]); /* (5.36) */
            sn[c] = tr[c];
        }
        for (c = 0; c < 16; c++) tt[c] = c % 5 == 0 ? GF_R(1.0) : GF_R(0.0);
        for (c = 0; c < 4; c++) ww[c] = GF_R(0.0);
        if (!p->elastic) {
            rs = p->flow_rule == GF_FEM_FLOW_COAXIAL
                     ? gf_mc_return_axi(tr, p->E, p->poisson, p->phi, p->dilatancy, sn, tt, &br)
                     : gf_ds_return_axi(s0, tr, wxy * h, p->E, p->poisson, p->phi, p->dilatancy,
                                        sn, tt, ww, &br);
            if (rs != GF_OK)
                for (c = 0; c < 4; c++) sn[c] = GF_R(1e30); /* shows as a bad residual */
            if (rs != GF_OK || br != GF_RETURN_ELASTIC) returns++;
        }
        for (c = 0; c < 4; c++) /* + viscous mu (2, 2, 1, 2) d (5.3) */
            st[c] = sn[c] + (c == 2 ? GF_R(1.0) : GF_R(2.0)) * mu * dd[c];
        for (c = 0; c < 3; c++) {
            d->sig_s_it_[3 * gi + c] = sn[c];
            d->sig_it_[3 * gi + c] = st[c];
            d->d_it_[3 * gi + c] = dd[c];
        }
        d->sig_s_it_h_[gi] = sn[3];
        d->sig_it_h_[gi] = st[3];
        d->d_it_h_[gi] = dd[3];
        for (a = 0; a < 4; a++) { /* -B^T sigma r (per radian: djw carries r) */
            fe[2 * a] -= (dx[a] * st[0] + dy[a] * st[2] + nn[a] / r * st[3]) * djw;
            fe[2 * a + 1] -= (dy[a] * st[1] + dx[a] * st[2]) * djw;
        }
        if (moving) { /* -rho N ((v - v^n)/dt + v.grad v) (5.25), (5.35) */
            gf_real ix = GF_R(0.0), iy = GF_R(0.0);
            for (a = 0; a < 4; a++) {
                ix += nn[a] * (ve[2 * a] - v0[2 * a]);
                iy += nn[a] * (ve[2 * a + 1] - v0[2 * a + 1]);
            }
            ix /= h;
            iy /= h;
            if (conv) {
                ix += vv[0] * gv[0] + vv[1] * gv[1];
                iy += vv[0] * gv[2] + vv[1] * gv[3];
            }
            for (a = 0; a < 4; a++) {
                fe[2 * a] -= rho * nn[a] * ix * djw;
                fe[2 * a + 1] -= rho * nn[a] * iy * djw;
            }
        }
    }
    for (a = 0; a < 4; a++) {
        d->force_[2 * en[a]] += fe[2 * a];
        d->force_[2 * en[a] + 1] += fe[2 * a + 1];
    }
    return returns;
}

/* The rate-independent stress of Gauss point gi at the end of the step (5.36): the elastic
   trial s^n + h (D d - sw - cv) and the rule's update. The implicit updates (COAXIAL, and the
   double-shearing rule with ds_update IMPLICIT) return it with gf_mc_return_tangent /
   gf_ds_return and keep ds/dtrial in hmat_ and ds/dspin in dsdw_ (Newton's Jacobian); FROZEN:
   s^n + h (H d - sw - cv) with the step-start H or D, then the drift return where it leaves
   the cone (with Newton its derivative in dsds0_: gf_mc_return_derivative, I where the point
   is not returned). Returns 1 when the point was returned. */
GF__PRIVATE int gf__fem_dis_point(gf_fem_discharge *d, int gi, gf_real h, const gf_real dmat[9],
                                  const gf_real dd[3], gf_real wxy, const gf_real cv[3],
                                  gf_real sn[3]) {
    const gf_fem_static_params *p = &d->par;
    const gf_real *s0 = d->sigma_s + 3 * gi;
    int coax = p->flow_rule == GF_FEM_FLOW_COAXIAL, c, ret;
    int implicit = coax || d->cfg.ds_update == GF_FEM_DS_IMPLICIT;
    const gf_real *hh = d->plastic[gi] && !implicit ? d->hmat_ + 9 * gi : dmat;
    gf_real sw[3], f, pm, tol, *tt = d->hmat_ + 9 * gi, *ww = d->dsdw_ + 3 * gi;
    gf_stress_spin(s0, wxy, sw); /* sigma w - w sigma (5.2) */
    for (c = 0; c < 3; c++) /* (5.36) */
        sn[c] = s0[c] + h * (hh[3 * c] * dd[0] + hh[3 * c + 1] * dd[1] + hh[3 * c + 2] * dd[2] -
                             sw[c] - cv[c]);
    if (p->elastic || implicit) {
        gf_real tr[3], s0a[3]; /* the trial; the material's step-start stress, advected */
        gf_return_branch br = GF_RETURN_ELASTIC;
        gf_status rs = GF_OK;
        for (c = 0; c < 3; c++) {
            tr[c] = sn[c];
            s0a[c] = s0[c] - h * cv[c];
        }
        ww[0] = ww[1] = ww[2] = GF_R(0.0);
        if (p->elastic) {
            for (c = 0; c < 9; c++) tt[c] = c % 4 == 0 ? GF_R(1.0) : GF_R(0.0);
            for (c = 0; c < 9; c++) d->dsds0_[9 * gi + c] = GF_R(0.0);
            return 0;
        }
        rs = coax ? gf_mc_return_tangent(tr, p->E, p->poisson, p->phi, p->dilatancy, sn, tt, &br)
                  : gf_ds_return(s0a, tr, h * wxy, p->E, p->poisson, p->phi, p->dilatancy, sn, tt,
                                 ww, d->dsds0_ + 9 * gi, &br);
        if (coax)
            for (c = 0; c < 9; c++) d->dsds0_[9 * gi + c] = GF_R(0.0);
        if (rs != GF_OK)
            for (c = 0; c < 3; c++) sn[c] = GF_R(1e30); /* shows as a bad residual */
        return rs != GF_OK || br != GF_RETURN_ELASTIC;
    }
    /* FROZEN double shearing: outside the cone (any stress at p <= 0 is: a cohesionless
       material carries no tension); points loading with H stay on the cone (drift correction
       either way), the others are returned only if they leave it */
    pm = -GF_R(0.5) * (sn[0] + sn[1]);
    f = gf_mc_yield(sn, p->phi);
    tol = d->cfg.yield_tol * GF_R(2.0) * pm;
    ret = pm <= GF_R(0.0) ? (sn[0] != GF_R(0.0) || sn[1] != GF_R(0.0) || sn[2] != GF_R(0.0))
                          : (d->plastic[gi] ? GF_FABS(f) > tol : f > tol);
    if (d->cfg.solver == GF_FEM_SOLVER_NEWTON) { /* ds/dtrial for the Jacobian: the drift's */
        gf_real *pj = d->dsds0_ + 9 * gi, s1[3];
        ww[0] = ww[1] = ww[2] = GF_R(0.0);
        for (c = 0; c < 9; c++) pj[c] = c % 4 == 0 ? GF_R(1.0) : GF_R(0.0);
        if (ret && gf_mc_return_derivative(sn, p->phi, s1, pj) == GF_OK) {
            for (c = 0; c < 3; c++) sn[c] = s1[c];
            return ret;
        }
    }
    if (ret && gf_mc_return(sn, p->phi) != GF_OK)
        for (c = 0; c < 3; c++) sn[c] = GF_R(1e30);
    return ret;
}

/* One element: stress update (5.36) at its 9 Gauss points from the iterate v, and its force
   contribution -(int B^T sigma + int rho phi^T (dv/dt + v.grad v)) (5.25) added to force_.
   Returns the number of returns to the cone. */
GF__PRIVATE int gf__fem_dis_element(gf_fem_discharge *d, int e, gf_real h, const gf_real dmat[9],
                                    int moving) {
    const gf_fem_mesh *m = d->mesh;
    const gf_fem_static_params *p = &d->par;
    const int *en = m->elem + 4 * e;
    gf_real ve[8], v0[8], fe[8], mu = d->dpar.viscosity, rho = p->rho;
    int a, gp, c, returns = 0, conv = moving && d->cfg.convective >= 0, bbar = d->cfg.bbar >= 0;
    gf_real dvbar = GF_R(0.0);
    for (a = 0; a < 4; a++) {
        ve[2 * a] = d->v[2 * en[a]];
        ve[2 * a + 1] = d->v[2 * en[a] + 1];
        v0[2 * a] = d->vtmp_[2 * en[a]];
        v0[2 * a + 1] = d->vtmp_[2 * en[a] + 1];
    }
    for (a = 0; a < 8; a++) fe[a] = GF_R(0.0);
    if (bbar) { /* element-mean dilatation rate (1/A) int div v dA (Hughes' B-bar, 1980) */
        gf_real area = GF_R(0.0);
        for (gp = 0; gp < 9; gp++) {
            const gf_real *g = d->geo_ + 117 * e + 13 * gp;
            for (a = 0; a < 4; a++) dvbar += (g[4 + a] * ve[2 * a] + g[8 + a] * ve[2 * a + 1]) * g[12];
            area += g[12];
        }
        dvbar /= area;
    }
    for (gp = 0; gp < 9; gp++) {
        const gf_real *g = d->geo_ + 117 * e + 13 * gp, *nn = g, *dx = g + 4, *dy = g + 8;
        int gi = 9 * e + gp;
        gf_real *sn = d->sig_s_it_ + 3 * gi, *st = d->sig_it_ + 3 * gi, *dd = d->d_it_ + 3 * gi;
        gf_real vx = 0, vy = 0, ax = 0, ay = 0, uxx = 0, uxy = 0, uyx = 0, uyy = 0, wxy,
                cv[3] = {GF_R(0.0), GF_R(0.0), GF_R(0.0)};
        gf_real djw = g[12];
        for (a = 0; a < 4; a++) {
            vx += nn[a] * ve[2 * a];
            vy += nn[a] * ve[2 * a + 1];
            ax += nn[a] * (ve[2 * a] - v0[2 * a]);
            ay += nn[a] * (ve[2 * a + 1] - v0[2 * a + 1]);
            uxx += dx[a] * ve[2 * a];
            uxy += dy[a] * ve[2 * a];
            uyx += dx[a] * ve[2 * a + 1];
            uyy += dy[a] * ve[2 * a + 1];
        }
        dd[0] = uxx; /* (5.46) */
        dd[1] = uyy;
        dd[2] = uxy + uyx;
        if (bbar) { /* the point's dilatation replaced by the element mean, deviator kept */
            gf_real cvol = GF_R(0.5) * (dvbar - uxx - uyy);
            dd[0] += cvol;
            dd[1] += cvol;
        }
        wxy = GF_R(0.5) * (uxy - uyx); /* sec. 5.5.3 */
        if (conv)
            for (c = 0; c < 3; c++) {
                gf_real gx = 0, gy = 0;
                for (a = 0; a < 4; a++) {
                    gx += dx[a] * d->snode_[4 * en[a] + c];
                    gy += dy[a] * d->snode_[4 * en[a] + c];
                }
                cv[c] = vx * gx + vy * gy; /* v . grad sigma (5.2) */
            }
        returns += gf__fem_dis_point(d, gi, h, dmat, dd, wxy, cv, sn);
        /* total stress: + viscous Gv d, Gv = mu diag(2, 2, 1) (5.3) */
        st[0] = sn[0] + GF_R(2.0) * mu * dd[0];
        st[1] = sn[1] + GF_R(2.0) * mu * dd[1];
        st[2] = sn[2] + mu * dd[2];
        for (a = 0; a < 4; a++) { /* -B^T sigma (5.54) */
            fe[2 * a] -= (dx[a] * st[0] + dy[a] * st[2]) * djw;
            fe[2 * a + 1] -= (dy[a] * st[1] + dx[a] * st[2]) * djw;
        }
        if (moving) { /* -rho phi^T ((v - v^n)/dt + v.grad v) (5.25), (5.35) */
            gf_real ix = ax / h, iy = ay / h;
            if (conv) {
                ix += vx * uxx + vy * uxy;
                iy += vx * uyx + vy * uyy;
            }
            for (a = 0; a < 4; a++) {
                fe[2 * a] -= rho * nn[a] * ix * djw;
                fe[2 * a + 1] -= rho * nn[a] * iy * djw;
            }
        }
    }
    for (a = 0; a < 4; a++) {
        d->force_[2 * en[a]] += fe[2 * a];
        d->force_[2 * en[a] + 1] += fe[2 * a + 1];
    }
    return returns;
}

/* Residual (5.61) per equation in psi_ (rotated frames, friction rows), the nodal out-of-balance
   force F = p - M dv/dt - Mc v - r in force_ and R = -F in reaction. Returns ||psi||_inf
   (non-finite propagates). */
GF__PRIVATE gf_real gf__fem_dis_residual(gf_fem_discharge *d, gf_real h, int open_now,
                                         gf_real ramp, int moving, const gf_real dmat[9]) {
    const gf_fem_mesh *m = d->mesh;
    int n, e, k, nn = m->nnodes, smooth = d->cfg.friction == GF_FEM_FRICTION_SMOOTH;
    gf_real nrm = GF_R(0.0), mu = d->par.mu_w, eps = d->cfg.smooth_v;
    double t0 = gf__fem_dis_clock(d);
    for (n = 0; n < 2 * nn; n++) d->force_[n] = d->fext_[n] + ramp * d->f_outlet[n];
    d->returns = 0;
    for (e = 0; e < m->nelems; e++)
        d->returns += d->rgp_ ? gf__fem_dis_element_axi(d, e, h, moving)
                              : gf__fem_dis_element(d, e, h, dmat, moving);
    for (n = 0; n < nn; n++) {
        gf_real fx = d->force_[2 * n], fy = d->force_[2 * n + 1];
        int w = d->wall_of_node_[n];
        d->reaction[2 * n] = -fx;
        d->reaction[2 * n + 1] = -fy;
        if (w >= 0) {
            gf_real t[2], fn, ft, r, vt;
            int q = d->eq_[2 * n + 1];
            gf_fem_wall_tangent(d->nrm_ + 2 * n, t);
            fn = d->nrm_[2 * n] * fx + d->nrm_[2 * n + 1] * fy; /* = -R_n: > 0 compression */
            ft = t[0] * fx + t[1] * fy;
            if ((!open_now && d->closed_dof_[2 * n + 1]))
                r = GF_R(0.0);
            else if (smooth) { /* regularised (5.6): R_t = sg(v_t) mu_w R_n, |R_n| = fn+ */
                vt = t[0] * d->v[2 * n] + t[1] * d->v[2 * n + 1];
                r = ft - vt / GF_SQRT(vt * vt + eps * eps) * mu * (fn > GF_R(0.0) ? fn : GF_R(0.0));
            } else if (d->wall_state[w] == GF_FEM_WALL_STICK)
                r = GF_R(0.0);
            else if (d->wall_state[w] == GF_FEM_WALL_SLIP) /* R_t = s mu_w R_n (5.14) */
                r = ft - (gf_real)d->slip_sign_[w] * mu * fn;
            else
                r = ft; /* open: no friction */
            d->psi_[q] = r;
            if (!(GF_FABS(r) <= nrm)) nrm = GF_ISFINITE(r) ? GF_FABS(r) : r;
            continue;
        }
        for (k = 0; k < 2; k++) {
            int q = d->eq_[2 * n + k];
            gf_real r = k ? fy : fx;
            if (q < 0) continue;
            if (k == 1 && d->kind_[n] == GF_FEM_NODE_ROLLER) { /* the tangential row */
                gf_real t[2];
                gf_fem_wall_tangent(d->nrm_ + 2 * n, t);
                r = t[0] * fx + t[1] * fy;
            }
            if (!open_now && d->closed_dof_[2 * n + k]) r = GF_R(0.0);
            d->psi_[q] = r;
            if (!(GF_FABS(r) <= nrm)) nrm = GF_ISFINITE(r) ? GF_FABS(r) : r;
        }
    }
    d->time_residual += gf__fem_dis_clock(d) - t0;
    return nrm;
}

/* int B^T cm Bbar over element e into ke (8 x 8, rows: test functions): the linearisation of
   the residual's B^T sigma with the mean-dilatation strain rate Bbar v of gf__fem_dis_element. */
GF__PRIVATE void gf__fem_dis_bbar_matrix(const gf_fem_discharge *d, int e, const gf_real cm[9],
                                         gf_real ke[64]) {
    gf_real bx[4], by[4], area = GF_R(0.0);
    int gp, a, k, l, r, c;
    for (a = 0; a < 4; a++) bx[a] = by[a] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) {
        const gf_real *g = d->geo_ + 117 * e + 13 * gp;
        for (a = 0; a < 4; a++) {
            bx[a] += g[4 + a] * g[12];
            by[a] += g[8 + a] * g[12];
        }
        area += g[12];
    }
    for (a = 0; a < 4; a++) {
        bx[a] /= area;
        by[a] /= area;
    }
    for (r = 0; r < 64; r++) ke[r] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) {
        const gf_real *g = d->geo_ + 117 * e + 13 * gp, *dx = g + 4, *dy = g + 8;
        gf_real bm[24], bb[24]; /* B and Bbar, 3 x 8 row-major */
        for (a = 0; a < 4; a++) {
            gf_real cx = GF_R(0.5) * (bx[a] - dx[a]), cy = GF_R(0.5) * (by[a] - dy[a]);
            bm[2 * a] = dx[a];
            bm[8 + 2 * a] = GF_R(0.0);
            bm[16 + 2 * a] = dy[a];
            bm[2 * a + 1] = GF_R(0.0);
            bm[8 + 2 * a + 1] = dy[a];
            bm[16 + 2 * a + 1] = dx[a];
            bb[2 * a] = dx[a] + cx;
            bb[8 + 2 * a] = cx;
            bb[16 + 2 * a] = dy[a];
            bb[2 * a + 1] = cy;
            bb[8 + 2 * a + 1] = dy[a] + cy;
            bb[16 + 2 * a + 1] = dx[a];
        }
        for (r = 0; r < 8; r++)
            for (k = 0; k < 3; k++) {
                gf_real bk = bm[8 * k + r] * g[12];
                if (bk == GF_R(0.0)) continue;
                for (l = 0; l < 3; l++) {
                    gf_real w = bk * cm[3 * k + l];
                    for (c = 0; c < 8; c++) ke[8 * r + c] += w * bb[8 * l + c];
                }
            }
    }
}

/* The axisymmetric gf__fem_dis_bbar_matrix: int B^T cm Bbar r dA, cm 4 x 4, Bbar = B with
   (bvol_mean - bvol)/3 added to the rows rr, zz, tt (bvol = (dN/dr + N/r, dN/dz) the
   dilatation row, its mean over the element's volume per radian). */
GF__PRIVATE void gf__fem_dis_bbar_matrix_axi(const gf_fem_discharge *d, int e, const gf_real cm[16],
                                             gf_real ke[64]) {
    gf_real bx[4], by[4], vol = GF_R(0.0);
    int gp, a, k, l, r, c;
    for (a = 0; a < 4; a++) bx[a] = by[a] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) {
        const gf_real *g = d->geo_ + 117 * e + 13 * gp;
        gf_real rr = d->rgp_[9 * e + gp];
        for (a = 0; a < 4; a++) {
            bx[a] += (g[4 + a] + g[a] / rr) * g[12];
            by[a] += g[8 + a] * g[12];
        }
        vol += g[12];
    }
    for (a = 0; a < 4; a++) {
        bx[a] /= vol;
        by[a] /= vol;
    }
    for (r = 0; r < 64; r++) ke[r] = GF_R(0.0);
    for (gp = 0; gp < 9; gp++) {
        const gf_real *g = d->geo_ + 117 * e + 13 * gp, *dx = g + 4, *dy = g + 8;
        gf_real bm[32], bb[32], rr = d->rgp_[9 * e + gp]; /* B and Bbar, 4 x 8 row-major */
        gf_fem_q4_axi_b(g, dx, dy, rr, bm);
        for (c = 0; c < 32; c++) bb[c] = bm[c];
        for (a = 0; a < 4; a++) {
            gf_real cx = (bx[a] - dx[a] - g[a] / rr) / GF_R(3.0), cy = (by[a] - dy[a]) / GF_R(3.0);
            for (k = 0; k < 4; k++) {
                if (k == 2) continue;
                bb[8 * k + 2 * a] += cx;
                bb[8 * k + 2 * a + 1] += cy;
            }
        }
        for (r = 0; r < 8; r++)
            for (k = 0; k < 4; k++) {
                gf_real bk = bm[8 * k + r] * g[12];
                if (bk == GF_R(0.0)) continue;
                for (l = 0; l < 4; l++) {
                    gf_real w = bk * cm[4 * k + l];
                    for (c = 0; c < 8; c++) ke[8 * r + c] += w * bb[8 * l + c];
                }
            }
    }
}

/* Newton's element matrix -dPsi/da of the step at the iterate, the exact linearisation of
   gf__fem_dis_element (nc 3) and gf__fem_dis_element_axi (nc 4: the hoop row N/r of B, the
   mean dilatation over int r dA shared by rr, zz, tt, per radian): int B^T (ds/dtrial
   dtrial/da + ds/dspin h W + Gv Bbar) with dtrial/da = h (D Bbar - (ds_w/dw) W - N grad
   sigma^n) (the spin term sw = 2 q^n b^n w_xy, in-plane only; the convective v.grad sigma^n),
   W = dw_xy/da, + ds/ds0 d(s^n - h v.grad sigma^n)/da (plane: the double-shearing reference is
   the advected step-start stress; the axisymmetric update takes s^n itself), plus the mass
   rho N N/h and the convective mass of the iterate rho N (v.grad N + N grad v). hmat_, dsdw_,
   dsds0_ hold the returns' derivatives of the last residual (nc x nc, nc per point). One worker
   compiled for each geometry (nc constant). */
GF__PRIVATE GF__INLINE void gf__fem_dis_jacobian_g(const gf_fem_discharge *d, int e, gf_real h,
                                                  int moving, const gf_real *dm, gf_real ke[64],
                                                  const int nc) {
    const int *en = d->mesh->elem + 4 * e;
    gf_real ve[8], bx[4] = {0, 0, 0, 0}, by[4] = {0, 0, 0, 0}, area = GF_R(0.0);
    gf_real mu = d->dpar.viscosity, rho = d->par.rho;
    int a, b, gp, r, c, k, conv = moving && d->cfg.convective >= 0, bbar = d->cfg.bbar >= 0;
    int frozen = nc == 3 && !d->par.elastic && d->par.flow_rule == GF_FEM_FLOW_DOUBLE_SHEARING &&
                 d->cfg.ds_update == GF_FEM_DS_FROZEN; /* elastic: hmat_ = I, as implicit */
    for (a = 0; a < 4; a++) {
        ve[2 * a] = d->v[2 * en[a]];
        ve[2 * a + 1] = d->v[2 * en[a] + 1];
    }
    for (r = 0; r < 64; r++) ke[r] = GF_R(0.0);
    for (gp = 0; gp < 9 && bbar; gp++) { /* the dilatation row's mean (axisymmetric: + N/r) */
        const gf_real *g = d->geo_ + 117 * e + 13 * gp;
        for (a = 0; a < 4; a++) {
            bx[a] += (nc == 4 ? g[4 + a] + g[a] / d->rgp_[9 * e + gp] : g[4 + a]) * g[12];
            by[a] += g[8 + a] * g[12];
        }
        area += g[12];
    }
    for (a = 0; a < 4 && bbar; a++) {
        bx[a] /= area;
        by[a] /= area;
    }
    for (gp = 0; gp < 9; gp++) {
        const gf_real *g = d->geo_ + 117 * e + 13 * gp, *nn = g, *dx = g + 4, *dy = g + 8;
        int gi = 9 * e + gp;
        /* FROZEN: sn = drift(s^n + h (H d - sw - cv)), H (or D) of the step start in hmat_,
           the drift's derivative in dsds0_ (no ds/ds0 term) */
        const gf_real *s0 = d->sigma_s + 3 * gi;
        const gf_real *dmg = frozen && d->plastic[gi] ? d->hmat_ + 9 * gi : dm;
        const gf_real *tt = frozen ? d->dsds0_ + 9 * gi : d->hmat_ + nc * nc * gi;
        const gf_real *ww = d->dsdw_ + nc * gi, *t0 = d->dsds0_ + 9 * gi;
        gf_real bb[32], wr[8], gs[8] = {0, 0, 0, 0, 0, 0, 0, 0}, tr[32], ds[32], swp[4];
        gf_real gv[4] = {0, 0, 0, 0}, hb[4] = {0, 0, 0, 0}, vx = 0, vy = 0;
        for (a = 0; a < 4; a++) { /* Bbar (mean dilatation), W, v and grad v at the point */
            gf_real cx = GF_R(0.0), cy = GF_R(0.0);
            if (nc == 4) hb[a] = nn[a] / d->rgp_[gi]; /* the hoop row N_a / r */
            if (bbar && nc == 4) { /* (mean - point) / 3 on rr, zz, tt */
                cx = (bx[a] - dx[a] - hb[a]) / GF_R(3.0);
                cy = (by[a] - dy[a]) / GF_R(3.0);
            } else if (bbar) { /* (mean - point) / 2 on xx, yy */
                cx = GF_R(0.5) * (bx[a] - dx[a]);
                cy = GF_R(0.5) * (by[a] - dy[a]);
            }
            bb[2 * a] = dx[a] + cx, bb[8 + 2 * a] = cx, bb[16 + 2 * a] = dy[a];
            bb[2 * a + 1] = cy, bb[8 + 2 * a + 1] = dy[a] + cy, bb[16 + 2 * a + 1] = dx[a];
            if (nc == 4) bb[24 + 2 * a] = hb[a] + cx, bb[24 + 2 * a + 1] = cy;
            wr[2 * a] = GF_R(0.5) * dy[a], wr[2 * a + 1] = -GF_R(0.5) * dx[a];
            vx += nn[a] * ve[2 * a], vy += nn[a] * ve[2 * a + 1];
            gv[0] += dx[a] * ve[2 * a], gv[1] += dy[a] * ve[2 * a];
            gv[2] += dx[a] * ve[2 * a + 1], gv[3] += dy[a] * ve[2 * a + 1];
            for (c = 0; c < nc && conv; c++) {
                gf_real sv = c < 3 ? d->snode_[4 * en[a] + c] : d->snode_h_[en[a]];
                gs[c] += dx[a] * sv;
                gs[4 + c] += dy[a] * sv;
            }
        }
        swp[0] = -GF_R(2.0) * s0[2], swp[1] = GF_R(2.0) * s0[2], swp[2] = s0[0] - s0[1];
        swp[3] = GF_R(0.0); /* the hoop axis does not spin */
        for (c = 0; c < nc; c++) /* dtrial/da (nc x 8) */
            for (k = 0; k < 8; k++) {
                gf_real v = dmg[nc * c] * bb[k] + dmg[nc * c + 1] * bb[8 + k] +
                            dmg[nc * c + 2] * bb[16 + k];
                if (nc == 4) v += dmg[nc * c + 3] * bb[24 + k];
                v -= swp[c] * wr[k];
                if (conv) v -= nn[k / 2] * gs[(k % 2) * 4 + c];
                tr[8 * c + k] = h * v;
            }
        for (c = 0; c < nc; c++) /* dsigma/da = ds/dtrial dtrial/da + ds/dspin h W + Gv Bbar */
            for (k = 0; k < 8; k++) {
                gf_real v = tt[nc * c] * tr[k] + tt[nc * c + 1] * tr[8 + k] +
                            tt[nc * c + 2] * tr[16 + k];
                if (nc == 4) v += tt[nc * c + 3] * tr[24 + k];
                ds[8 * c + k] = v + ww[c] * h * wr[k] +
                                (c == 2 ? mu : GF_R(2.0) * mu) * bb[8 * c + k];
            }
        if (conv && nc == 3 && !frozen) /* the advected step-start stress s0 - h v.grad s^n */
            for (c = 0; c < 3; c++)
                for (k = 0; k < 8; k++) {
                    gf_real sum = GF_R(0.0);
                    int l;
                    for (l = 0; l < 3; l++) sum += t0[3 * c + l] * nn[k / 2] * gs[(k % 2) * 4 + l];
                    ds[8 * c + k] -= h * sum;
                }
        for (a = 0; a < 4; a++)
            for (k = 0; k < 8; k++) { /* B^T: row 2a (dx, 0, dy[, N/r]), 2a+1 (0, dy, dx[, 0]) */
                gf_real v = dx[a] * ds[k] + dy[a] * ds[16 + k];
                if (nc == 4) v += hb[a] * ds[24 + k];
                ke[8 * (2 * a) + k] += v * g[12];
                ke[8 * (2 * a + 1) + k] += (dy[a] * ds[8 + k] + dx[a] * ds[16 + k]) * g[12];
            }
        if (!moving) continue;
        for (a = 0; a < 4; a++)
            for (b = 0; b < 4; b++) { /* rho N_a (N_b/h + v.grad N_b) + rho N_a N_b grad v */
                gf_real m0 = rho * nn[a] * g[12], mab = m0 * nn[b] / h;
                if (conv) mab += m0 * (vx * dx[b] + vy * dy[b]);
                ke[8 * (2 * a) + 2 * b] += mab;
                ke[8 * (2 * a + 1) + 2 * b + 1] += mab;
                if (!conv) continue;
                ke[8 * (2 * a) + 2 * b] += m0 * nn[b] * gv[0];
                ke[8 * (2 * a) + 2 * b + 1] += m0 * nn[b] * gv[1];
                ke[8 * (2 * a + 1) + 2 * b] += m0 * nn[b] * gv[2];
                ke[8 * (2 * a + 1) + 2 * b + 1] += m0 * nn[b] * gv[3];
            }
    }
}

/* The plane and the axisymmetric Newton element matrix (d16 the 4 x 4 D). */
GF__PRIVATE void gf__fem_dis_jacobian_element(const gf_fem_discharge *d, int e, gf_real h,
                                              int moving, const gf_real dmat[9],
                                              const gf_real d16[16], gf_real ke[64]) {
    if (d->rgp_)
        gf__fem_dis_jacobian_g(d, e, h, moving, d16, ke, 4);
    else
        gf__fem_dis_jacobian_g(d, e, h, moving, dmat, ke, 3);
}

/* The modified solver's element matrix (5.37): dt K_D + C with the strain rate of the stress
   update (Bbar), M/dt and the convective mass of the step-start velocities Mc^n (mc). */
GF__PRIVATE gf_status gf__fem_dis_modified_element(gf_fem_discharge *d, int e, gf_real h,
                                                  const gf_real cm[9], const gf_real cm16[16],
                                                  int mc, gf_real ke[64]) {
    const gf_fem_mesh *m = d->mesh;
    const int *en = m->elem + 4 * e;
    gf_real xe[4], ye[4], rho = d->par.rho;
    int a, b, gp;
    gf_status st;
    gf__fem_elem_xy(m, e, xe, ye);
    st = d->rgp_ ? gf_fem_q4_axi_stiffness(xe, ye, cm16, ke) : gf_fem_q4_stiffness(xe, ye, cm, ke);
    if (st != GF_OK) {
        gf__why(d->why, "element %d: det J <= 0", e);
        return st;
    }
    if (d->cfg.bbar >= 0) {
        if (d->rgp_)
            gf__fem_dis_bbar_matrix_axi(d, e, cm16, ke);
        else
            gf__fem_dis_bbar_matrix(d, e, cm, ke);
    }
    for (gp = 0; gp < 9; gp++) { /* M/dt (5.51) and Mc^n (5.52) */
        const gf_real *g = d->geo_ + 117 * e + 13 * gp;
        gf_real vx = 0, vy = 0;
        if (mc)
            for (a = 0; a < 4; a++) {
                vx += g[a] * d->vtmp_[2 * en[a]];
                vy += g[a] * d->vtmp_[2 * en[a] + 1];
            }
        for (a = 0; a < 4; a++)
            for (b = 0; b < 4; b++) {
                gf_real mab = rho * g[a] * (g[b] / h + vx * g[4 + b] + vy * g[8 + b]) * g[12];
                ke[(2 * a) * 8 + 2 * b] += mab;
                ke[(2 * a + 1) * 8 + 2 * b + 1] += mab;
            }
    }
    return GF_OK;
}

/* Iteration matrix A = M/dt + Mc^n + C + dt K_D (5.37), (5.63) in the rotated frames, with the
   slip rows row_t - s mu_w row_n, identity rows at stuck and closed DOFs; factored. */
GF__PRIVATE gf_status gf__fem_dis_matrix(gf_fem_discharge *d, gf_real h, int open_now, int moving,
                                         const gf_real dmat[9], int jac) {
    const gf_fem_mesh *m = d->mesh;
    gf_real cm[9], cm16[16], d16[16], mu = d->dpar.viscosity, eps = d->cfg.smooth_v;
    int e, a, b, i, w, smooth = d->cfg.friction == GF_FEM_FRICTION_SMOOTH;
    int mc = moving && d->cfg.convective >= 0 && d->cfg.mc_in_matrix >= 0;
    double t0 = gf__fem_dis_clock(d), t1;
    gf_status st;
    for (i = 0; i < 9; i++) cm[i] = h * dmat[i]; /* dt K_D + C: B^T (dt D + Gv) B */
    cm[0] += GF_R(2.0) * mu;
    cm[4] += GF_R(2.0) * mu;
    cm[8] += mu;
    if (d->rgp_) { /* axisymmetric: dt D + mu diag(2, 2, 1, 2) on (rr, zz, rz, tt) */
        gf_elastic_matrix_axi(d->par.E, d->par.poisson, d16);
        for (i = 0; i < 16; i++) cm16[i] = h * d16[i];
        for (i = 0; i < 4; i++) cm16[5 * i] += (i == 2 ? GF_R(1.0) : GF_R(2.0)) * mu;
    }
    gf_fem_matrix_zero(&d->a_mat_);
    for (e = 0; e < m->nelems; e++) {
        gf_real ke[64];
        const int *en = m->elem + 4 * e;
        int eqs[8];
        if (jac) /* Newton: the exact Jacobian of the iterate */
            gf__fem_dis_jacobian_element(d, e, h, moving, dmat, d16, ke);
        else if ((st = gf__fem_dis_modified_element(d, e, h, cm, cm16, mc, ke)) != GF_OK)
            return st;
        gf_fem_q4_rotate(en, d->kind_, d->nrm_, ke, NULL);
        for (a = 0; a < 4; a++) {
            int n = en[a], r = 2 * a + 1, ident;
            gf_real smu = GF_R(0.0);
            w = d->wall_of_node_[n];
            ident = !open_now && d->closed_dof_[2 * n + 1];
            if (!ident && w >= 0 && !smooth) {
                ident = d->wall_state[w] == GF_FEM_WALL_STICK;
                if (d->wall_state[w] == GF_FEM_WALL_SLIP)
                    smu = (gf_real)d->slip_sign_[w] * d->par.mu_w;
            } else if (!ident && w >= 0 && smooth && d->wall_fn0_[w] > GF_R(0.0)) {
                gf_real vt = d->wall_vt[w];
                smu = vt / GF_SQRT(vt * vt + eps * eps) * d->par.mu_w;
            }
            if (ident) { /* identity row/column, the element diagonal kept (sums to > 0) */
                gf_real dg = ke[r * 8 + r];
                for (b = 0; b < 8; b++) ke[r * 8 + b] = ke[b * 8 + r] = GF_R(0.0);
                ke[r * 8 + r] = dg;
            } else if (smu != GF_R(0.0) && w >= 0) {
                for (b = 0; b < 8; b++) ke[r * 8 + b] -= smu * ke[(2 * a) * 8 + b];
            }
        }
        for (a = 0; a < 4; a++) {
            eqs[2 * a] = d->eq_[2 * en[a]];
            eqs[2 * a + 1] = d->eq_[2 * en[a] + 1];
        }
        st = gf_fem_matrix_add_element(&d->a_mat_, 8, eqs, ke);
        if (st != GF_OK) {
            gf__why(d->why, "assembly: %s", d->a_mat_.why);
            return st;
        }
    }
    if (smooth) /* d/dv_t of the regularised friction: mu_w fn eps^2 / (v_t^2 + eps^2)^(3/2) */
        for (w = 0; w < d->nwall; w++) {
            int n = d->wall_node[w];
            gf_real vt = d->wall_vt[w], q = vt * vt + eps * eps;
            if ((!open_now && d->closed_dof_[2 * n + 1]) || !(d->wall_fn0_[w] > GF_R(0.0))) continue;
            gf_fem_matrix_add(&d->a_mat_, d->eq_[2 * n + 1], d->eq_[2 * n + 1],
                              d->par.mu_w * d->wall_fn0_[w] * eps * eps / (q * GF_SQRT(q)));
        }
    t1 = gf__fem_dis_clock(d);
    d->time_assembly += t1 - t0;
    st = gf_fem_matrix_factor(&d->a_mat_, NULL);
    d->time_factor += gf__fem_dis_clock(d) - t1;
    d->factorizations++;
    if (st != GF_OK) {
        gf__why(d->why, "iteration matrix (dt %g): %s", (double)h, d->a_mat_.why);
        d->matrix_ok_ = 0;
        return st;
    }
    d->matrix_ok_ = 1;
    d->h_matrix_ = h;
    d->matrix_open_ = open_now;
    return GF_OK;
}

/* a (equations) <-> nodal velocities v. */
GF__PRIVATE void gf__fem_dis_gather(gf_fem_discharge *d, gf_real *a) {
    int n;
    for (n = 0; n < d->mesh->nnodes; n++) {
        int qx = d->eq_[2 * n], qy = d->eq_[2 * n + 1];
        if (d->kind_[n] == GF_FEM_NODE_WALL || d->kind_[n] == GF_FEM_NODE_ROLLER) {
            gf_real t[2];
            gf_fem_wall_tangent(d->nrm_ + 2 * n, t);
            a[qy] = t[0] * d->v[2 * n] + t[1] * d->v[2 * n + 1];
            continue;
        }
        if (qx >= 0) a[qx] = d->v[2 * n];
        if (qy >= 0) a[qy] = d->v[2 * n + 1];
    }
}

GF__PRIVATE void gf__fem_dis_scatter(gf_fem_discharge *d, const gf_real *a) {
    int n;
    for (n = 0; n < d->mesh->nnodes; n++) {
        int qx = d->eq_[2 * n], qy = d->eq_[2 * n + 1];
        gf_real fx = d->feed_ * d->vfeed_[2 * n], fy = d->feed_ * d->vfeed_[2 * n + 1];
        if (d->kind_[n] == GF_FEM_NODE_WALL || d->kind_[n] == GF_FEM_NODE_ROLLER) {
            gf_real t[2];
            gf_fem_wall_tangent(d->nrm_ + 2 * n, t);
            d->v[2 * n] = a[qy] * t[0] + fx; /* the feeder's v_n n at a roller, else 0 */
            d->v[2 * n + 1] = a[qy] * t[1] + fy;
            continue;
        }
        d->v[2 * n] = qx >= 0 ? a[qx] : fx;
        d->v[2 * n + 1] = qy >= 0 ? a[qy] : fy;
    }
}

/* Stick/slip/open update of the wall states from the converged pass (exact Coulomb); apply = 0
   only counts. Returns the number of changes. */
GF__PRIVATE int gf__fem_dis_contact(gf_fem_discharge *d, int open_now, int apply) {
    int w, changes = 0;
    gf_real ftol = GF_R(10.0) * d->cfg.rtol * d->fscale_, vtl = GF_R(1e3) * d->cfg.vabs;
    for (w = 0; w < d->nwall; w++) {
        int n = d->wall_node[w], s0 = d->wall_state[w], ns = s0, sg = d->slip_sign_[w];
        gf_real t[2], rn, rt, vt;
        if (!open_now && d->closed_dof_[2 * n + 1]) continue;
        gf_fem_wall_tangent(d->nrm_ + 2 * n, t);
        rn = d->nrm_[2 * n] * d->reaction[2 * n] + d->nrm_[2 * n + 1] * d->reaction[2 * n + 1];
        rt = t[0] * d->reaction[2 * n] + t[1] * d->reaction[2 * n + 1];
        vt = t[0] * d->v[2 * n] + t[1] * d->v[2 * n + 1];
        if (s0 == GF_FEM_WALL_SLIP) {
            if (rn > ftol)
                ns = GF_FEM_WALL_TENSION; /* the wall would pull: open */
            else if ((gf_real)sg * vt < -vtl)
                ns = GF_FEM_WALL_STICK; /* moved against the friction direction: adhesion */
        } else if (s0 == GF_FEM_WALL_STICK) {
            if (rn > ftol)
                ns = GF_FEM_WALL_TENSION;
            else if (GF_FABS(rt) > d->par.mu_w * (-rn) + ftol) {
                ns = GF_FEM_WALL_SLIP; /* friction exceeded: slips opposite to R_t */
                sg = rt > GF_R(0.0) ? -1 : 1;
            }
        } else if (rn < -ftol) { /* open node pressed again */
            if (GF_FABS(vt) > vtl) {
                ns = GF_FEM_WALL_SLIP;
                sg = vt > GF_R(0.0) ? 1 : -1;
            } else
                ns = GF_FEM_WALL_STICK;
        }
        if (ns != s0 || sg != d->slip_sign_[w]) {
            changes++;
            if (apply) {
                d->wall_state[w] = ns;
                d->slip_sign_[w] = sg;
                if (ns == GF_FEM_WALL_STICK) d->v[2 * n] = d->v[2 * n + 1] = GF_R(0.0);
            }
        }
    }
    return changes;
}

GF__PRIVATE void gf__fem_dis_monitor(const gf_fem_discharge *d, int pass, int it, gf_real res) {
    if (d->cfg.monitor) d->cfg.monitor(d->cfg.monitor_user, d->steps, pass, it, res / d->fscale_);
}

GF__PRIVATE gf_status gf__fem_dis_solve_step(gf_fem_discharge *d) {
    char w2[GF_WHY_SIZE];
    double t0 = gf__fem_dis_clock(d);
    gf_status st = gf_fem_matrix_solve(&d->a_mat_, d->psi_, d->da_, w2);
    d->time_solve += gf__fem_dis_clock(d) - t0;
    if (st != GF_OK) gf__why(d->why, "solve: %s", w2);
    return st;
}

/* One contact pass of modified Newton-Raphson (5.63): A kept, Anderson mixing. *res_out = the
   last ||Psi||_inf. */
GF__PRIVATE gf_status gf__fem_dis_pass_modified(gf_fem_discharge *d, gf_real h, int open_now,
                                               gf_real ramp, int moving, const gf_real dmat[9],
                                               int pass, gf_real *res_out) {
    int it = 0, n = d->ndof, conv;
    gf_real ftol = d->cfg.rtol * d->fscale_, res, res0;
    gf_status st;
    if (!d->matrix_ok_) {
        st = gf__fem_dis_matrix(d, h, open_now, moving, dmat, 0);
        if (st != GF_OK) return st;
    }
    gf__fem_dis_gather(d, d->a_);
    res = res0 = gf__fem_dis_residual(d, h, open_now, ramp, moving, dmat);
    *res_out = res;
    if (!GF_ISFINITE(res)) {
        gf__why(d->why, "non-finite residual at t = %g (dt %g)", (double)(d->t + h), (double)h);
        return GF_ENONFINITE;
    }
    conv = res <= ftol;
    gf__fem_dis_monitor(d, pass, it, res);
    while (!conv) {
        gf_real dn = GF_R(0.0), an = GF_R(0.0);
        int i;
        if (it >= d->cfg.max_iter) {
            gf__why(d->why, "no convergence at t = %g (dt %g): residual %g of the load after "
                            "%d iterations",
                    (double)(d->t + h), (double)h, (double)(res / d->fscale_), it);
            return GF_ENOCONV;
        }
        st = gf__fem_dis_solve_step(d);
        if (st != GF_OK) return st;
        for (i = 0; i < n; i++) d->psi_[i] = d->a_[i]; /* keep the old iterate */
        if (d->cfg.anderson > 0)
            (void)gf__anderson(n, d->cfg.anderson, it, d->hist_, d->a_, d->da_);
        else
            for (i = 0; i < n; i++) d->a_[i] += d->da_[i];
        for (i = 0; i < n; i++) {
            gf_real c = d->a_[i] - d->psi_[i];
            dn += c * c;
            an += d->a_[i] * d->a_[i];
        }
        gf__fem_dis_scatter(d, d->a_);
        it++;
        d->iterations++;
        res = gf__fem_dis_residual(d, h, open_now, ramp, moving, dmat);
        *res_out = res;
        gf__fem_dis_monitor(d, pass, it, res);
        if (!GF_ISFINITE(res) || res > GF_R(1e8) * (res0 > ftol ? res0 : ftol)) {
            gf__why(d->why, "diverged at t = %g (dt %g) after %d iterations", (double)(d->t + h),
                    (double)h, it);
            return GF_ENOCONV;
        }
        conv = res <= ftol && GF_SQRT(dn) <= d->cfg.vtol * GF_SQRT(an) +
                                                 d->cfg.vabs * GF_SQRT((gf_real)n);
    }
    return GF_OK;
}

/* One contact pass of full Newton from the extrapolated velocities: the Jacobian of the
   iterate (gf__fem_dis_jacobian_element) assembled and factored every iteration, a = a + alpha da with alpha halved (up to 4 times)
   until ||Psi||_2 falls by the Armijo factor (else the last trial is kept); converged as the
   modified pass (residual and velocity correction). Quadratic near the solution where the
   returns are smooth (tests/test_fem_discharge_newton.c). */
GF__PRIVATE gf_status gf__fem_dis_pass_newton(gf_fem_discharge *d, gf_real h, int open_now,
                                             gf_real ramp, int moving, const gf_real dmat[9],
                                             int pass, gf_real *res_out) {
    int it = 0, n = d->ndof, i, ls;
    gf_real ftol = d->cfg.rtol * d->fscale_, res, res0, r2, *a0 = d->a0_;
    gf_status st;
    if (d->cfg.noskip & GF_FEM_NOSKIP_REST) { /* the bench's full path: a matrix every step */
        st = gf__fem_dis_matrix(d, h, open_now, moving, dmat, 0);
        if (st != GF_OK) return st;
    }
    if (pass == 1 && moving && d->opened && d->h_last == h) {
        /* the first iterate extrapolated, v^n + (v^n - v^(n-1)) (constraints re-applied by the
           gather/scatter): the initial residual of the developed flow falls from ~0.4 to
           ~0.03 of the load (0.7 fewer iterations per step) */
        int q;
        for (q = 0; q < 2 * d->mesh->nnodes; q++) d->v[q] = GF_R(2.0) * d->vtmp_[q] - d->v_prev[q];
        for (q = 0; q < d->nwall; q++) /* a stuck node stays at rest (its identity row) */
            if (d->wall_state[q] == GF_FEM_WALL_STICK)
                d->v[2 * d->wall_node[q]] = d->v[2 * d->wall_node[q] + 1] = GF_R(0.0);
        gf__fem_dis_gather(d, d->a_);
        gf__fem_dis_scatter(d, d->a_);
    }
    gf__fem_dis_gather(d, d->a_);
    res = res0 = gf__fem_dis_residual(d, h, open_now, ramp, moving, dmat);
    *res_out = res;
    if (!GF_ISFINITE(res)) {
        gf__why(d->why, "non-finite residual at t = %g (dt %g)", (double)(d->t + h), (double)h);
        return GF_ENONFINITE;
    }
    r2 = gf__fem_norm2(d->psi_, n);
    gf__fem_dis_monitor(d, pass, it, res);
    if (res <= ftol) return GF_OK;
    for (;;) {
        gf_real alpha = GF_R(1.0), used = GF_R(1.0), dn, an, r2n = r2;
        if (it >= d->cfg.max_iter) {
            gf__why(d->why, "no convergence at t = %g (dt %g): residual %g of the load after "
                            "%d iterations",
                    (double)(d->t + h), (double)h, (double)(res / d->fscale_), it);
            return GF_ENOCONV;
        }
        st = gf__fem_dis_matrix(d, h, open_now, moving, dmat, 1);
        if (st != GF_OK) return st;
        d->matrix_ok_ = 0; /* the Jacobian is the iterate's */
        st = gf__fem_dis_solve_step(d);
        if (st != GF_OK) return st;
        for (i = 0; i < n; i++) a0[i] = d->a_[i];
        for (ls = 0; ls <= 4; ls++, alpha *= GF_R(0.5)) {
            used = alpha;
            for (i = 0; i < n; i++) d->a_[i] = a0[i] + alpha * d->da_[i];
            gf__fem_dis_scatter(d, d->a_);
            res = gf__fem_dis_residual(d, h, open_now, ramp, moving, dmat);
            r2n = gf__fem_norm2(d->psi_, n);
            if (GF_ISFINITE(res) && r2n <= (GF_R(1.0) - GF_R(1e-4) * alpha) * r2) break;
        }
        it++;
        d->iterations++;
        *res_out = res;
        gf__fem_dis_monitor(d, pass, it, res);
        if (!GF_ISFINITE(res) || res > GF_R(1e8) * (res0 > ftol ? res0 : ftol)) {
            gf__why(d->why, "diverged at t = %g (dt %g) after %d iterations", (double)(d->t + h),
                    (double)h, it);
            return GF_ENOCONV;
        }
        dn = used * gf__fem_norm2(d->da_, n); /* the step taken */
        an = gf__fem_norm2(d->a_, n);
        r2 = r2n;
        if (res <= ftol && dn <= d->cfg.vtol * an + d->cfg.vabs * GF_SQRT((gf_real)n)) return GF_OK;
    }
}

/* Newton-Raphson (full or modified) with stick/slip passes. */
GF__PRIVATE gf_status gf__fem_dis_newton(gf_fem_discharge *d, gf_real h, int open_now,
                                         gf_real ramp, int moving, const gf_real dmat[9]) {
    int pass, exact = d->cfg.friction == GF_FEM_FRICTION_EXACT;
    int contact = exact && (d->par.mu_w > GF_R(0.0) || (d->cfg.noskip & GF_FEM_NOSKIP_FRICTION));
    int newton = d->cfg.solver == GF_FEM_SOLVER_NEWTON;
    gf_real res = GF_R(0.0);
    gf_status st;
    for (pass = 1; pass <= d->cfg.max_passes; pass++) {
        d->contact_passes++;
        st = newton ? gf__fem_dis_pass_newton(d, h, open_now, ramp, moving, dmat, pass, &res)
                    : gf__fem_dis_pass_modified(d, h, open_now, ramp, moving, dmat, pass, &res);
        if (st != GF_OK) return st;
        d->residual = res / d->fscale_;
        if (!contact) return GF_OK;
        if (pass == d->cfg.max_passes) {
            if (gf__fem_dis_contact(d, open_now, 0) > 0) d->unsettled_steps++;
            return GF_OK;
        }
        if (gf__fem_dis_contact(d, open_now, 1) == 0) return GF_OK;
        d->matrix_ok_ = 0; /* the friction rows changed */
    }
    return GF_OK;
}

/* Accept the converged step: iterates become the state, flags and tangents for the next step. */
GF__PRIVATE void gf__fem_dis_accept(gf_fem_discharge *d, gf_real h, int open_now) {
    const gf_fem_mesh *m = d->mesh;
    int i, n2 = 2 * m->nnodes, ng = 27 * m->nelems, rest = 1;
    gf_real num = GF_R(0.0), den = GF_R(0.0);
    for (i = 0; i < ng; i++) {
        d->sigma_s[i] = d->sig_s_it_[i];
        d->strain_rate[i] = d->d_it_[i];
        d->sigma[i] = d->sig_it_[i];
    }
    if (d->rgp_)
        for (i = 0; i < 9 * m->nelems; i++) {
            d->sigma_s_hoop[i] = d->sig_s_it_h_[i];
            d->strain_rate_hoop[i] = d->d_it_h_[i];
            d->sigma_hoop[i] = d->sig_it_h_[i];
        }
    for (i = 0; i < n2; i++) {
        gf_real c = d->v[i] - d->vtmp_[i];
        num += c * c;
        den += d->v[i] * d->v[i];
        d->v_prev[i] = d->vtmp_[i];
        if (d->v[i] != GF_R(0.0)) rest = 0;
    }
    d->step_change = den > GF_R(0.0) ? GF_SQRT(num / den) : GF_R(0.0);
    d->at_rest_ = rest;
    d->t += h;
    d->h_last = h;
    d->steps++;
    if (open_now) d->opened = 1;
    gf__fem_dis_flags(d);
    gf__fem_dis_outputs(d);
    for (i = 0; i < d->nwall; i++) d->wall_fn0_[i] = d->wall_sigma_n[i] * d->len_[d->wall_node[i]];
}

/* Restore the step-start state after a failed attempt. */
GF__PRIVATE void gf__fem_dis_restore(gf_fem_discharge *d) {
    int i;
    for (i = 0; i < 2 * d->mesh->nnodes; i++) {
        d->v[i] = d->vtmp_[i];
        d->reaction[i] = d->reaction0_[i]; /* of the last accepted step */
    }
    for (i = 0; i < d->nwall; i++) {
        d->wall_state[i] = d->state0_[i];
        d->slip_sign_[i] = d->sign0_[i];
    }
    d->matrix_ok_ = 0;
}

/* One backward-Euler step of size h, no cut-back. */
GF__PRIVATE gf_status gf__fem_dis_try(gf_fem_discharge *d, gf_real h, const gf_real dmat[9]) {
    const gf_fem_mesh *m = d->mesh;
    gf_real t1 = d->t + h, ramp = GF_R(0.0);
    int open_now = !d->dpar.keep_closed && t1 > GF_R(1e-9) * h, i, moving;
    int rest_skip = !(d->cfg.noskip & GF_FEM_NOSKIP_REST) && d->cfg.friction == GF_FEM_FRICTION_EXACT;
    gf_status st;
    if (open_now && !d->released_) { /* the floor reactions of the settled state: loads */
        d->released_ = 1; /* once: a retried first open step must not re-read R */
        for (i = 0; i < m->nnodes; i++) {
            gf_real rx = d->reaction[2 * i], ry = d->reaction[2 * i + 1];
            d->f_outlet[2 * i] = d->f_outlet[2 * i + 1] = GF_R(0.0);
            if (!d->closed_dof_[2 * i + 1]) continue;
            if (d->kind_[i] == GF_FEM_NODE_WALL) { /* released: the tangential component */
                gf_real t[2], rt;
                gf_fem_wall_tangent(d->nrm_ + 2 * i, t);
                rt = t[0] * rx + t[1] * ry;
                d->f_outlet[2 * i] = rt * t[0];
                d->f_outlet[2 * i + 1] = rt * t[1];
            } else
                d->f_outlet[2 * i + 1] = ry;
        }
    }
    if (open_now)
        ramp = d->dpar.ramp_time > GF_R(0.0) ? GF_R(1.0) - t1 / d->dpar.ramp_time : GF_R(0.0);
    if (ramp < GF_R(0.0)) ramp = GF_R(0.0);
    for (i = 0; i < 2 * m->nnodes; i++) {
        d->vtmp_[i] = d->v[i];
        d->reaction0_[i] = d->reaction[i];
    }
    d->feed_ = open_now ? GF_R(1.0) - ramp : GF_R(0.0); /* the feeder speeds up as R falls */
    if (open_now && d->feeder_) { /* its velocity at t^(n+1) into v before the first residual */
        gf__fem_dis_gather(d, d->a_);
        gf__fem_dis_scatter(d, d->a_);
    }
    for (i = 0; i < d->nwall; i++) {
        d->state0_[i] = d->wall_state[i];
        d->sign0_[i] = d->slip_sign_[i];
    }
    moving = !(d->at_rest_ && !open_now && rest_skip);
    if (!moving) {
        /* closed outlet at rest (the skip): v = 0 solves the step if the residual of the
           unchanged state is within the tolerance; no matrix, no mass terms */
        gf_real res = gf__fem_dis_residual(d, h, 0, GF_R(0.0), 0, dmat);
        if (GF_ISFINITE(res) && res <= d->cfg.rtol * d->fscale_) {
            d->residual = res / d->fscale_;
            gf__fem_dis_accept(d, h, 0);
            return GF_OK;
        }
        moving = 1;
    }
    if (d->cfg.convective >= 0) gf__fem_dis_project(d);
    if (d->matrix_ok_ && (d->h_matrix_ != h || d->matrix_open_ != open_now ||
                          (!d->at_rest_ && d->cfg.mc_in_matrix >= 0 && d->cfg.convective >= 0) ||
                          d->cfg.friction == GF_FEM_FRICTION_SMOOTH ||
                          (d->cfg.noskip & GF_FEM_NOSKIP_REST)))
        d->matrix_ok_ = 0;
    st = gf__fem_dis_newton(d, h, open_now, ramp, moving, dmat);
    if (st != GF_OK) return st;
    gf__fem_dis_accept(d, h, open_now);
    return GF_OK;
}

GFDEF gf_status gf_fem_discharge_step(gf_fem_discharge *d, gf_real h) {
    gf_real dmat[9], remaining, cur;
    gf_status st;
    if (!d || !d->mesh) return GF_EINVAL;
    if (!GF_ISFINITE(h) || !(h > GF_R(0.0))) {
        gf__why(d->why, "step h must be finite and > 0 (got %g)", (double)h);
        return GF_EINVAL;
    }
    /* the cut-back can need h / dt_min sub-steps: bounded, so that a step ends (found by
       fuzz_fem_discharge: h 3e38 overflowed A, cut back to a size that converged, then
       ~1e38 sub-steps of it) */
    if (!(h <= GF_FEM_DIS_MAX_SUBSTEPS * d->cfg.dt_min)) {
        gf__why(d->why, "step h %g > %g dt_min (%g): too many possible sub-steps", (double)h,
                (double)GF_FEM_DIS_MAX_SUBSTEPS, (double)d->cfg.dt_min);
        return GF_EINVAL;
    }
    if (gf_elastic_matrix(d->par.E, d->par.poisson, dmat) != GF_OK) {
        gf__why(d->why, "elastic matrix: bad E or poisson");
        return GF_EINVAL;
    }
    /* never step across the opening t = 0 */
    if (!d->opened && d->t < GF_R(0.0) && d->t + h > GF_R(0.0)) h = -d->t;
    remaining = h;
    cur = h;
    while (remaining > GF_R(0.0)) {
        gf_real hh = cur < remaining ? cur : remaining;
        /* absorb a rounding remainder (no sliver sub-step: in float, h - sum of the halved
           sub-steps leaves ~2^-29 s of h = 0.1 s, and that sub-step diverged) */
        if (remaining - hh <= (GF_R(1e-9) + GF_R(64.0) * GF_REAL_EPSILON) * h) hh = remaining;
        st = gf__fem_dis_try(d, hh, dmat);
        if (st == GF_OK) {
            remaining -= hh;
            continue;
        }
        gf__fem_dis_restore(d);
        d->cutbacks++;
        cur = GF_R(0.5) * hh;
        if (cur < d->cfg.dt_min) {
            char why[GF_WHY_SIZE];
            memcpy(why, d->why, sizeof(why));
            gf__why(d->why, "step failed down to dt_min %g: %s", (double)d->cfg.dt_min, why);
            return st;
        }
    }
    d->why[0] = '\0';
    return GF_OK;
}

GFDEF gf_status gf_fem_discharge_run(gf_fem_discharge *d, gf_real t_end) {
    gf_status st;
    if (!d || !d->mesh) return GF_EINVAL;
    if (!GF_ISFINITE(t_end)) {
        gf__why(d->why, "t_end must be finite");
        return GF_EINVAL;
    }
    /* no hang: at most 1e9 steps, and each one advances t (dt above the rounding of t) */
    if (!((t_end - d->t) / d->cfg.dt <= GF_R(1e9)) ||
        !(d->cfg.dt > GF_R(4.0) * GF_REAL_EPSILON * (GF_FABS(d->t) + GF_FABS(t_end)))) {
        gf__why(d->why, "t_end %g: more than 1e9 steps of dt %g from t %g, or dt below its "
                "rounding", (double)t_end, (double)d->cfg.dt, (double)d->t);
        return GF_EINVAL;
    }
    for (;;) {
        /* the next landmark: the opening t = 0 (gf_fem_discharge_step never crosses it), then
           t_end; h = dt, except that the step which lands on it absorbs a remainder below
           GF_FEM_DIS_MIN_LAST dt (no sliver step: t accumulated in float falls short of a
           landmark by rounding, 6e-8 s after 50 steps of 2e-3 s, and such a step diverged:
           M/h amplifies the rounding of a) */
        gf_real target = (!d->opened && d->t < GF_R(0.0) && t_end > GF_R(0.0)) ? GF_R(0.0) : t_end;
        gf_real r = target - d->t, h = d->cfg.dt;
        gf_real round_t = GF_R(1e-9) * d->cfg.dt +
                          GF_R(64.0) * GF_REAL_EPSILON * (GF_FABS(d->t) + GF_FABS(t_end));
        if (target == t_end && !(r > round_t)) break; /* at t_end up to the rounding of t */
        if (r <= (GF_R(1.0) + GF_FEM_DIS_MIN_LAST) * d->cfg.dt) h = r;
        st = gf_fem_discharge_step(d, h);
        if (st != GF_OK) return st;
    }
    return GF_OK;
}


/* ===== END SECTION: DISCHARGE implementation ===== */

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_IMPLEMENTATION */
/* Licence: see the end of granflow.h (dual MIT / public domain). */
