/* granflow_moc.h - v0.2.0 - public domain / MIT - method of characteristics in a wedge or cone

   The method of characteristics of thesis ch. 4 (sec. 4.2-4.7, 4.9.1) for the plane
   double-shearing stress and velocity fields of slow flow in a wedge hopper, on the verified
   scheme of docs/design.md sec. 5 (arc-averaged chords, Newton node solver, closed-form boundary
   nodes, second-order velocity). Includes granflow.h (the radial stress field gives the initial
   curve).

   What it computes (the full account: docs/moc.md). From an initial beta-characteristic (by
   default the radial stress field's through the axis point r_top, N intervals at equal
   angles) the march builds triangular REGIONS (thesis
   Fig. 4.5): a wall region, then an axis region, alternating, each N(N+1)/2 nodes, each
   region's far side the next one's initial curve. With regions = 0 the number of region pairs
   is fixed by r_out from the self-similar geometry, so every N covers the same domain and node
   (j, k) of N is node (2j, 2k) of 2N (Richardson). Interior nodes: Newton on the arc-averaged
   (4.23)/(4.24); wall and axis nodes in closed form. Velocity (sec. 4.7) is marched after each
   region's stress: GF_MOC_VEL_SECOND (second order, one region's grid in memory) or the
   thesis's GF_MOC_VEL_THESIS (first order).

   A conical hopper (params.geometry = GF_GEOMETRY_AXISYMMETRIC; derivation and measurements in
   docs/conical.md): x up the axis, y the distance from it; the relations (4.11), (4.12) gain
   the hoop source H = 2 sin phi sin eps p sin psi / y (hoop stress = the major compressive one,
   Haar-von Karman), trapezoidal along each chord; on the axis its symmetry limit 2 sin phi
   sin eps p d psi/dy. The initial curve and the exact reference are the conical radial field;
   the velocity relations (3.30), (3.31) gain v_y/(2y) (nu = 0), v_r = h/r^2 on the initial curve.

   DO THIS
   -------
     #define GRANFLOW_IMPLEMENTATION      in exactly ONE C or C++ file, before the include
     #include "granflow_moc.h"           (it includes granflow.h itself)
   Every other file includes it without the define. Compile: cc file.c -lm

   EXAMPLE (examples/quick_moc.c: make test compiles and runs it and checks this copy)
   -------
     // quick_moc.c - the stress field of the thesis hopper (theta_w 23, phi 30, phi_w 11.5 deg) by
     // the method of characteristics (granflow_moc.h), marched down from the top surface.
     // Build: cc examples/quick_moc.c -I. -lm      Run: build/quick_moc  (no options)
     // Prints a CSV header and one line: the mesh and the largest errors against the exact radial
     // stress field, which fall at second order in n.
     #define GRANFLOW_IMPLEMENTATION
     #include "granflow_moc.h"
     #include <stdio.h>
     #include <string.h>

     int main(int argc, char **argv) {
         gf_moc_params par = gf_moc_params_defaults(); // r_top 7 m, r_out 1 m, rho 1800, g 9.81
         gf_moc_config cfg;
         gf_moc moc;
         par.theta_w = GF_R(23.0) * GF_PI / GF_R(180.0); // the thesis case 1, in radians
         par.phi = GF_R(30.0) * GF_PI / GF_R(180.0);
         par.phi_w = GF_R(11.5) * GF_PI / GF_R(180.0);
         if (argc > 1) { // no options: --help says so, anything else is an error
             int help = argc == 2 && strcmp(argv[1], "--help") == 0;
             fprintf(help ? stdout : stderr, "usage: %s  (no options: the thesis hopper)\n",
                     argv[0]);
             return help ? 0 : 2;
         }

         memset(&cfg, 0, sizeof cfg); // zero = every default numeric option (n = 80 intervals)
         cfg.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS | GF_MOC_OUT_EXACT_ERROR;
         if (gf_moc_create(&par, &cfg, NULL, &moc) != GF_OK) {
             fprintf(stderr, "gf_moc_create: %s\n", moc.why);
             gf_moc_destroy(&moc);
             return 1;
         }

         printf("n,nodes,regions,max_rel_err_p,max_abs_err_psi,max_rel_err_p_wall,"
                "max_rel_err_p_axis,r_bottom_m,lambda\n");
         printf("%d,%lu,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", moc.n, (unsigned long)moc.nodes,
                moc.regions, (double)moc.max_rel_err_p, (double)moc.max_abs_err_psi,
                (double)moc.max_rel_err_p_wall, (double)moc.max_rel_err_p_axis,
                (double)moc.r_bottom, (double)moc.lambda);
         gf_moc_destroy(&moc);
         return 0;
     }

   OPTIONS
   -------
   Compile-time: those of granflow.h (GRANFLOW_REAL_FLOAT and GRANFLOW_STATIC in every TU; libm
   and allocator overrides where the implementation is). The inputs:
   gf_moc_params (physics from gf_moc_params_defaults(); zero means zero - phi_w =
   0 is a frictionless wall) and gf_moc_config (numerics: zero = default; a NULL config pointer
   = every default). The config also holds the tracker's fields (gf_moc_disc, gf_moc_trans);
   the march ignores them.
   ------------------------------------------------------------------------------------------
     params field     meaning                                                default
     theta_w          hopper half-angle (rad), (0, pi/2)                     defaults(): 23 deg
     phi              angle of internal friction (rad), (0, pi/2)            defaults(): 30 deg
     phi_w            wall friction angle (rad), [0, phi]; > phi: ENOSOLUTION defaults(): 11.5 deg
     rho, g           density (kg/m^3), gravity (m/s^2): X = -rho g, Y = 0    1800 (Table 5.2), 9.81
     nu               dilatancy angle (rad), [0, phi], velocity only           defaults(): 0
     r_top            axis point of the top beta-line (m)                    defaults(): 7
     r_out            outlet radius (m), 0 < r_out < r_top: fixes the domain  defaults(): 1
     geometry         GF_GEOMETRY_PLANE (wedge) / GF_GEOMETRY_AXISYMMETRIC     PLANE
                      (cone: theta_w below the conical field's mass-flow limit)
     config field
     n                intervals on the initial curve (1 .. 1000000)           80
     start            GF_MOC_START_TOP (march down) / GF_MOC_START_OUTLET      TOP
                      (moc.cfg.start: the one that ran; see LIMITS)
     solver           GF_MOC_NEWTON / GF_MOC_FIXED_POINT (thesis 4.26-4.33)    NEWTON
     velocity_scheme  GF_MOC_VEL_SECOND (docs/design.md sec. 5) / GF_MOC_VEL_THESIS    SECOND
     outputs          OR of gf_moc_output bits (unsigned)                      WALL | AXIS
     regions          number of regions (> 0 overrides the domain rule)       from r_out
     max_iter         node-solver iteration limit                              50
     tol              node-solver tolerance: estimated remaining error in      1e-15 (float 2.5e-7)
                      |dp|/p and |dpsi| (rad)
     richardson       != 0: also run 2N, extrapolate wall/axis profiles        0
                      (a march that needs refining, LIMITS: GF_EUNSUPPORTED)
     panels           Simpson panels per node gap for (4.55), (4.72)           8
     max_nodes        bound on the work (and, with MESH, the memory): the      1e8 (a 4.8 GB
                      nodes regions N(N+1)/2 (+ regions 2N(2N+1)/2 with        mesh)
                      richardson); more: GF_EINVAL naming max_nodes, before
                      anything is allocated (theta_w -> 0 needs ~1/theta_w regions)
     rsf              gf_rsf_config of the radial field                        granflow.h defaults
     init_x..init_vb  caller-supplied initial curve (n+1 entries each, index  NULL: radial field
                      0 on the axis, n on the wall); init_va/vb for velocity

   OUTPUT FLAGS (what is not asked for is not computed and not stored)
     GF_MOC_OUT_WALL      wall profile: moc.wall[0..n_wall-1] in march order
     GF_MOC_OUT_AXIS      axis profile: moc.axis[0..n_axis-1]
     GF_MOC_OUT_MESH      every node: moc.mesh[0..n_mesh-1], index via gf_moc_node_index
     GF_MOC_OUT_VELOCITY  velocity (v_alpha, v_beta) in every output node (sec. 4.7)
     GF_MOC_OUT_EXACT_ERROR  compare every node with the radial stress field (and radial
                          velocity (4.72), exact for nu = 0 only): max_rel_err_p,
                          max_abs_err_psi, max_rel_err_v, the profiles' and Richardson errors
   (0 = WALL | AXIS: a scene that wants only the error figures asks for EXACT_ERROR alone.)
   Memory: without MESH and VELOCITY the march keeps only the current front, (N+1) nodes; with
   either it keeps one region's grid, (N+1)(N+2)/2 nodes (velocity is computed region by region
   after the region's stress, docs/design.md sec. 5); MESH adds the whole mesh.

   STATUS AND FAILURES. Every entry point returns a gf_status and fills moc.why; a failure in
   the march also sets moc.fail_region, fail_row, fail_node (-1 when not in the march):
     GF_EINVAL       a bad scene field (named in why)
     GF_ENOSOLUTION  phi_w > phi, no radial field for these parameters, or a geometry whose
                     regions do not shrink towards the apex
     GF_ENOCONV      a node solver did not converge within max_iter (region, row, node named)
     GF_ESINGULAR    a degenerate intersection (parallel chords, chord parallel to a boundary)
     GF_EMESH        characteristics of one family cross (a chord turns back): the data on the
                     initial curve are incompatible with the boundaries - a stress
                     discontinuity (sec. 4.8) that this march does not track
     GF_EDOMAIN      a node left the hopper, or p <= 0
     GF_ENONFINITE   a non-finite value appeared
     GF_EUNSUPPORTED velocity from the radial field with nu > 0 ((4.72) is exact for nu = 0 only)
     GF_ETOOSMALL / GF_ENOMEM  workspace too small / allocator failed
   No NaN or Inf is ever written into an output.

   CONVENTIONS
   -----------
   Those of granflow.h. x up the axis, apex at the origin, wall y = x tan theta_w,
   gravity -x, passive state: psi = 0 on the axis, psi_w = theta_w + psi_bar_w (4.36) on the
   wall. SI units, radians. Characteristic directions theta_alpha = psi - eps, theta_beta =
   psi + eps (4.9)/(4.10), eps = pi/4 + phi/2; velocity v = v_alpha e_alpha + v_beta e_beta
   (3.18)/(3.19) (non-orthogonal components). The radial velocity on the default initial curve
   is (4.72) with C = -1: v_r = h(theta)/r (m/s with r in m), v_r = -1/r on the axis.

   THREAD SAFETY
   -------------
   No static or global data is written. Different gf_moc objects may be used
   from different threads at once; one object must not be used by two threads at once.

   LIMITS
   ------
   Passive state, cohesionless material, constant phi; the velocity initial curve of the
   radial field needs nu = 0; second-order velocity needs N >= 4 (smaller N use first-order
   stencils at the region corners); the fixed-point solver is the thesis's, kept for comparison.
   The outlet start is inherently ill-conditioned (its error grows exponentially with the march,
   thesis sec. 4.9.1). So is the TOP start in narrow hoppers and where phi_w is near phi: there
   the radial field amplifies a perturbation region pair by region pair (x 4.3 per pair at
   theta_w 9.5, phi 24.1, phi_w 23.0 deg, docs/moc.md sec. 12), and the N run's characteristics
   can cross (or a node leave the hopper) on the radial field's smooth data: the march then runs
   again on K = 2, 4, 8 times the nodes - from the top up to K = 32 while K N <= 2560 -, the
   outputs being the nested ones (moc.refine; the workspace reserves that front: (K N + 1)
   working nodes; a refined march at most 5e7 nodes, all the marches together at most
   max_nodes). The first K that finishes is checked on 2K where the bounds allow; the 2K run is
   returned, with moc.est_rel_err_p = max |p_2K - p_K| / (3 p_2K) along the wall and the axis
   (Richardson, at the same points; measured against the radial field: docs/moc.md sec. 12). A
   refined run can be several per cent off: read it. Where even that crosses, or where the crossing moves too little per doubling to
   leave the domain within those bounds (it stops early then, saying how many regions a doubling
   gained), the same field is marched up from the outlet (where the top start's errors grow
   downward the outlet start's often decay): on K = 1, 2, 4 ... times the nodes within the same
   bounds, returned (moc.cfg.start = GF_MOC_START_OUTLET, moc.refine K >= 2) once two successive
   marches finish and moc.est_rel_err_p, the finer one's Richardson estimate, is <= 1e-2
   (docs/moc.md sec. 13); not with the VELOCITY output (marched up, the velocity of these
   scenes diverges or is off by 10-1e9 x at N 80). Else GF_EMESH / GF_EDOMAIN say that the march loses the smooth field,
   the why naming both starts. A
   crossing on a caller's curve is its data's (a discontinuity: GF_EMESH saying so). Coarse meshes
   with many thin regions (theta_w <= 10 deg, N <= 5) can put a node outside the hopper:
   GF_EDOMAIN names it. Float build: p keeps second order down to float
   rounding; the second-order velocity does not, because its cross derivatives divide the
   node-to-node rounding noise of psi (a few ulps) by h and the march sums those terms over ~N
   steps per region: error ~ N x regions x ulp(psi) (measured: docs/moc.md sec. 9). Use double
   for velocity. The stress discontinuities are tracked only in the two scenes of the sections
   DISCONTINUITIES and TRANSITION SCENE (below), each with its own limits, in the wedge only
   (a cone there: GF_EUNSUPPORTED). The cone: the velocity needs nu = 0 and converges at less
   than second order next to the axis (the hoop term amplifies grid-scale errors there; measured,
   docs/conical.md); the stress is second order (docs/conical.md).
   gf_moc_create/gf_moc_init overwrite *moc: destroy a previous result first.

   EQUATION INDEX (thesis equation -> function; corrections of misprints noted)
   --------------
     (2.7)         gf__trans_check           (yield |f|/p on both sides of every discontinuity
                                              node: max_yield)
     (2.25)        gf__moc_validate          (the wall condition: no solution for phi_w > phi,
                                              GF_ENOSOLUTION)
     (2.27)        gf__trans_jump            (the active state above the transition plane)
     (3.18)        gf_moc_velocity_xy        (v_x from v_alpha, v_beta)
     (3.19)        gf_moc_velocity_xy        (v_y)
     (3.30)        gf__moc_vel_interior      (GF_MOC_VEL_SECOND: trapezoidal along QR, docs/
                                              design.md sec. 5; the cone's + v_y/(2y):
                                              gf__moc_vel_source, on the axis
                                              gf__moc_vel_axis_source)
     (3.31)        gf__moc_vel_interior      (GF_MOC_VEL_SECOND: trapezoidal along PR)
     (4.9)         gf__moc_interior_node     (alpha chord direction a = (psi_P + psi_R)/2 - eps:
                                              the arc average)
     (4.10)        gf__moc_interior_node     (beta chord direction b = (psi_Q + psi_R)/2 + eps)
     (4.11)        gf__moc_interior_residual (characteristic relation along alpha, arc-averaged,
                                              per unit signed arc length: docs/design.md sec. 5;
                                              the cone's hoop source: gf__moc_hoop_residual,
                                              docs/conical.md)
     (4.12)        gf__moc_interior_residual, gf__disc_top_rhs (along beta; the incompatible
                                              top curve's p integrated by RK4)
     (4.19)        gf__moc_chords            (signed arc lengths by intersecting the chords)
     (4.20)        gf__moc_chords            (uses psi_R where the arc average is needed)
     (4.21)        gf__moc_interior_residual (arc-averaged)
     (4.22)        gf__moc_interior_residual
     (4.23)        gf__moc_interior_residual (solved by Newton with the analytic Jacobian)
     (4.24)        gf__moc_interior_residual
     (4.25)        gf__moc_interior_residual (row 4, column 3 should read cos phi c_beta2)
     (4.26)        gf__moc_fixed_point_step  (the thesis fixed point, GF_MOC_FIXED_POINT)
     (4.27)        gf__moc_fixed_point_step
     (4.28)        gf__moc_chords            (the position in the regular direction-vector form:
                                              tan slopes are infinite where psi + eps = pi/2)
     (4.29)        gf__moc_chords
     (4.30)        gf__moc_fixed_point_step  (right side along alpha)
     (4.31)        gf__moc_fixed_point_step  (right side along beta)
     (4.32)        gf__moc_fixed_point_step  (CORRECTED: +q_alpha psi_P; the printed -q_alpha psi_P
                                              diverges at every node)
     (4.33)        gf__moc_fixed_point_step
     (4.34)        gf__moc_boundary_node, gf__trans_cauchy (axis node along beta, closed form)
     (4.35)        gf__moc_boundary_node, gf__trans_cauchy (the cone's axis node: the hoop
                                              source's symmetry limit, gf__moc_boundary_hoop)
     (4.36)        gf__moc_boundary_node     (wall node along alpha, psi_w from gf_wall_psi)
     (4.37)        gf__moc_boundary_node
     (4.38)        gf__moc_boundary_node
     (4.39)        gf__moc_boundary_node     (denominator cos phi c_alpha1: misprint)
     (4.40)        gf__moc_interior_node     (not needed: the positions are eliminated)
     (4.41)        gf__moc_interior_node     (not needed, as (4.40))
     (4.42)        gf__moc_interior_node, gf__trans_cauchy (the midpoint start, the fallback of
                                              the parallelogram rule p, psi = P + Q - S)
     (4.43)        gf__moc_interior_node     (not needed, as (4.40))
     (4.44)        gf__moc_interior_node     (not needed, as (4.40))
     (4.51)        gf__disc_top_rhs          (d psi_bar_RSF/d theta of the top curve)
     (4.54)        gf__moc_pair_ratio, gf__disc_top_rhs (region-pair scale lambda; r along the
                                              incompatible top curve)
     (4.55)        gf__moc_initial_curve     (via gf_rsf_beta_line)
     (4.56)        gf__moc_initial_curve     (via gf_rsf_point)
     (4.57)        gf__moc_vel_boundary
     (4.58)        gf__moc_vel_boundary      (zero normal velocity)
     (4.59)        gf__moc_vel_interior, gf__trans_cauchy (GF_MOC_VEL_THESIS: first order)
     (4.60)        gf__moc_vel_interior, gf__trans_cauchy
     (4.61)        gf__moc_vel_interior, gf__trans_cauchy
     (4.62)        gf__moc_vel_interior, gf__trans_cauchy
     (4.63)        gf__moc_vel_boundary      (the thesis leaves the axis node underdetermined:
                                              closed by psi = const along the boundary,
                                              d psi/ds_beta = rho d psi/ds_alpha)
     (4.64)        gf__moc_vel_boundary
     (4.65)        gf__moc_vel_boundary      (the wall node, closed likewise)
     (4.72)        gf__moc_h_line            (composite Simpson from gap to gap: the rule of
                                              gf_rsf_velocity_h in O(N); the cone's factor 3)
     (4.73)        gf_moc_disc_tractions, gf__trans_jump (sigma_nn from (p, psi) on the cone)
     (4.74)        gf_moc_disc_tractions, gf__trans_jump (sigma_nt)
     (4.75)        gf__disc_residual, gf__trans_jump (jump conditions; across the plane x = x_t
                                              in closed form, passive root "-", active "+")
     (4.76)        gf__disc_residual, gf__trans_jump
     (4.77)        gf__disc_residual, gf__trans_jump
     (4.78)        gf__disc_residual         (the discontinuity chord, direction averaged over
                                              the step)
     (4.79)        gf__disc_residual         (alpha type: arc-averaged chord)
     (4.80)        gf__disc_residual         (the arc-averaged relation: the printed one is first
                                              order)
     (4.81)        gf__disc_residual
     (4.82)        gf__disc_residual         (positions by intersecting direction vectors,
                                              regular where tan is infinite)
     (4.83)        gf__disc_residual         (p- = p+ sin(2psi+ - 2eta)/sin(2psi- - 2eta))
     (4.84)        gf__disc_residual         (F1)
     (4.85)        gf__disc_residual
     (4.86)        gf__disc_residual
     (4.87)        gf__disc_residual
     (4.88)        gf__disc_residual         (F1 divided by 2 sin(psi+ - psi-): the trivial root
                                              removed)
     (4.89)        gf__disc_residual         (beta type, as (4.78))
     (4.90)        gf__disc_residual         (as (4.80))
     (4.91)        gf__disc_residual
     (4.92)        gf__disc_residual
     (4.93)        gf__disc_residual
     (4.94)        gf__disc_corner, gf__trans_track (closed form eta = (psi+ + psi-)/2
                                              +- acos(sin phi cos(psi+ - psi-))/2, + alpha type,
                                              - beta type: the corner slopes)
     (4.105)       gf__disc_locate, gf__disc_cell (the cell of the "+" point: hint, window, all)
     (4.106)       gf__disc_local            (bilinear isoparametric / linear interpolation)
   not used (cited here, implemented otherwise):
     (4.95)        (the Jacobian of the discontinuity node: right with psi+ fixed, but it omits
                   d psi+/d(eta, psi-) of the moving "+" point; gf__disc_node uses a
                   finite-difference Jacobian of the full residual; tests/test_moc_disc.c)
     (4.96)        (as (4.95))
     (4.97)        (as (4.95))
     (4.98)        (as (4.95); s_alpha there means sin(psi- - eps))
     (4.99)        (as (4.95))
     (4.100)       (as (4.95))
     (4.101)       (the switch at psi- + eps = pi/2: not needed, the direction vectors are
                   regular there; its first limit should read sec^2 zeta (x_Q - x_D))
     (4.102)       (as (4.101))
     (4.103)       (as (4.101))
     (4.104)       (as (4.101))
   Not thesis equations: P_I of Fig. 4.14 (gf__disc_pi: quadratic in arc length); Janssen's
   sigma_v = rho g h (1 - e^-z)/z, z = mu_w K h / b (gf__trans_sigma_v).

   HISTORY
   -------
     0.2.0  one API shape (see granflow.h 0.2.0): physics params + one numerics config
            (gf_moc_config: n, start, solver, velocity_scheme, outputs, regions, max_iter, tol,
            richardson, panels, max_nodes, rsf, init_*, and the tracker's max_rows, max_strips,
            step_ratio, corner_size, disc_tol, corner_tol); x_t of the transition scene: zero
            now means zero (GF_EINVAL); typed enums gf_moc_output (bits in the unsigned
            cfg.outputs: one bit per meaning for all three objects), gf_moc_disc_type,
            gf_moc_trans_shear; results hold par and cfg (the numerics resolved).
            renamed: gf_moc_scene -> gf_moc_params (physics) + gf_moc_config (numerics)
            renamed: gf_moc_scene_defaults -> gf_moc_params_defaults
            renamed: gf_moc_disc_scene -> gf_moc_disc_params {base, psi_a} + gf_moc_config
            renamed: gf_moc_disc_scene_defaults -> gf_moc_disc_params_defaults
            renamed: gf_moc_disc_scene.scene, GF_MOC_DISC_SWITCH, GF_MOC_DISC_TRANSITION -> removed
            renamed: gf_moc_trans_scene -> gf_moc_trans_params {base, x_t, h_bin, k_janssen,
            phi_wb, shear} + gf_moc_config
            renamed: gf_moc_trans_scene_defaults -> gf_moc_trans_params_defaults
            renamed: GF_MOC_DISC_OUT_MESH (1) -> GF_MOC_OUT_MESH (4)
            renamed: GF_MOC_DISC_OUT_VELOCITY (2), GF_MOC_TRANS_OUT_VELOCITY (2) -> GF_MOC_OUT_VELOCITY (8)
            renamed: gf_moc[_disc|_trans]_workspace_size(scene, bytes) -> (par, cfg, bytes, why)
            renamed: gf_moc[_disc|_trans]_init(scene, buf, bytes, out) -> (par, cfg, buf, bytes, out)
            renamed: gf_moc[_disc|_trans]_create(scene, alloc, out) -> (par, cfg, alloc, out)
            renamed: gf_moc_disc_top_curve(scene, ...) -> (par, cfg, ...)
            renamed: gf_moc_trans_plane_point(scene, ...) -> (par, ...)
            renamed: gf_moc.scene, gf_moc_disc.scene, gf_moc_trans.scene -> .par and .cfg
            added: gf_moc.est_rel_err_p (a refined run checked on twice its nodes: the Richardson
            estimate of its pressure's error on the wall and the axis)
            changed: gf_moc_disc_create runs a switch scene whose region ABC crosses at n again
            on 2n (d.n; gf_moc_disc_init keeps GF_EMESH, its why naming region ABC)
            changed: a top start that loses the radial field's smooth data at every K is marched
            up from the outlet (moc.cfg.start says which ran); richardson on a march that needs
            refining is GF_EUNSUPPORTED (it read a 2N run that had crossed)
     0.1.0  first release.
*/
#ifndef GRANFLOW_MOC_H
#define GRANFLOW_MOC_H
#include "granflow.h"
#if !defined(GRANFLOW_VERSION) || GRANFLOW_VERSION < 200
#error "granflow_moc.h needs granflow.h version 0.2.0 or newer next to it"
#endif
#ifdef __cplusplus
extern "C" {
#endif

typedef enum gf_moc_start { GF_MOC_START_TOP = 0, GF_MOC_START_OUTLET = 1 } gf_moc_start;
typedef enum gf_moc_solver { GF_MOC_NEWTON = 0, GF_MOC_FIXED_POINT = 1 } gf_moc_solver;
typedef enum gf_moc_velocity_scheme {
    GF_MOC_VEL_SECOND = 0, /* trapezoidal along both chords, 3-point cross derivatives */
    GF_MOC_VEL_THESIS = 1  /* (4.59)-(4.65): one-sided at R, first order */
} gf_moc_velocity_scheme;

/* Output flags (bits of gf_moc_config.outputs, an unsigned): one value per meaning for the
   march, the tracked discontinuities (gf_moc_disc) and the transition scene (gf_moc_trans). */
typedef enum gf_moc_output {
    GF_MOC_OUT_WALL = 1,        /* wall profile (the tracked scenes always keep it) */
    GF_MOC_OUT_AXIS = 2,        /* axis profile (the tracked scenes always keep it) */
    GF_MOC_OUT_MESH = 4,        /* every node */
    GF_MOC_OUT_VELOCITY = 8,    /* velocity (sec. 4.7); continuous across discontinuities (4.8.2) */
    GF_MOC_OUT_EXACT_ERROR = 16 /* errors against the radial field (the plain march only) */
} gf_moc_output;

/* Physical inputs of the MOC (gf_moc_params_defaults(); zero means zero: phi_w = 0 is a
   frictionless wall). */
typedef struct gf_moc_params {
    gf_real theta_w, phi, phi_w; /* rad */
    gf_real rho, g;              /* kg/m^3, m/s^2 */
    gf_real nu;                  /* dilatancy angle (rad), velocity only */
    gf_real r_top, r_out;        /* m */
    gf_geometry geometry;        /* GF_GEOMETRY_PLANE (wedge) or _AXISYMMETRIC (cone) */
} gf_moc_params;

/* Numerical options of every MOC object (zero = default, resolved in one place per object; a
   NULL config pointer = every default). The plain march (gf_moc) uses n .. init_vb; the tracked
   discontinuities (gf_moc_disc) use n, tol, max_iter, panels, rsf, outputs (MESH, VELOCITY) and
   max_rows .. disc_tol; the transition scene (gf_moc_trans) those and regions, corner_tol. */
typedef struct gf_moc_config {
    int n;                                  /* 0: 80 (gf_moc), 40 (gf_moc_disc, gf_moc_trans) */
    gf_moc_start start;
    gf_moc_solver solver;
    gf_moc_velocity_scheme velocity_scheme;
    unsigned outputs;                       /* OR of gf_moc_output bits */
    int regions;
    int max_iter;
    gf_real tol;
    int richardson;
    int panels;
    size_t max_nodes;                       /* bound on the nodes of the march (0 = 1e8) */
    gf_rsf_config rsf;
    /* caller-supplied initial curve (a beta-characteristic, axis end first), or NULL */
    const gf_real *init_x, *init_y, *init_p, *init_psi, *init_va, *init_vb;
    /* the discontinuity tracker (gf_moc_disc, gf_moc_trans) */
    int max_rows, max_strips;
    gf_real step_ratio, corner_size, disc_tol;
    /* the transition scene (gf_moc_trans) */
    gf_real corner_tol;
} gf_moc_config;

/* The thesis case 1 (theta_w 23, phi 30, phi_w 11.5 deg, nu 0, rho 1800, g 9.81, r_top 7,
   r_out 1). */
GFDEF gf_moc_params gf_moc_params_defaults(void);

/* One node of an output: position, stress state and (with velocity) v_alpha, v_beta. */
typedef struct gf_moc_node {
    gf_real x, y, p, psi;
    gf_real v_alpha, v_beta;
} gf_moc_node;

typedef struct gf_moc {
    gf_moc_params par;  /* the physics it ran with */
    gf_moc_config cfg;  /* the numerics, defaults applied */
    int n, regions;
    gf_real psi_w;      /* wall value of psi (4.36) */
    gf_real lambda;     /* region-pair scale (0 when not from the radial field) */
    gf_real r_bottom;   /* axis point of the bottom beta-line (0 when not known) */
    size_t nodes;       /* nodes computed (initial curve included) in the N run */
    int refine;         /* 1, or K: the N run's characteristics crossed on the radial field's
                           smooth data, the march ran on K times the nodes (outputs: every K-th);
                           cfg.start OUTLET where a TOP start asked for was marched from the
                           outlet instead (LIMITS) */
    gf_real est_rel_err_p; /* refine > 1: the Richardson estimate of the relative error of p on the
                              wall and the axis, max |p_K - p_K/2| / (3 p_K) at the K/2 run's
                              wall and axis nodes (the first K/2 that finished, checked on K); -1
                              for refine 1 and where K would exceed the bounds */
    /* outputs (NULL / 0 when not asked for) */
    gf_moc_node *wall, *axis, *mesh;
    int n_wall, n_axis;
    size_t n_mesh;
    gf_moc_node *wall_richardson, *axis_richardson; /* (4 f_2N - f_N)/3 at nested nodes */
    /* node-solver statistics of the N run */
    long iterations;      /* over all interior nodes */
    long interior_nodes;
    int max_node_iterations;
    /* errors against the radial field (GF_MOC_OUT_EXACT_ERROR; -1 when not computed) */
    gf_real max_rel_err_p, max_abs_err_psi, max_rel_err_v;
    gf_real max_rel_err_p_wall, max_rel_err_p_axis;
    gf_real max_rel_err_p_wall_richardson, max_rel_err_p_axis_richardson;
    gf_real max_abs_vn;   /* max |v_n|/|v| over wall and axis nodes (velocity only; -1 without) */
    /* where a march failure happened (-1 otherwise) */
    int fail_region, fail_row, fail_node;
    char why[GF_WHY_SIZE];
    /* internal */
    void *mem_;
    gf_allocator alloc_;
} gf_moc;

/* Ask, then fill: bytes for this scene (validates it); then run the march into caller memory
   (any alignment; the bytes must stay alive while moc's outputs are used). */
GFDEF gf_status gf_moc_workspace_size(const gf_moc_params *par, const gf_moc_config *cfg,
                                      size_t *bytes, char *why);
GFDEF gf_status gf_moc_init(const gf_moc_params *par, const gf_moc_config *cfg, void *buf,
                            size_t bytes, gf_moc *moc);
/* Convenience: allocate with `alloc` (NULL = malloc) and run; release with gf_moc_destroy
   (also after a failed create: it is always safe). */
GFDEF gf_status gf_moc_create(const gf_moc_params *par, const gf_moc_config *cfg,
                              const gf_allocator *alloc, gf_moc *moc);
GFDEF void gf_moc_destroy(gf_moc *moc);

/* Index into moc->mesh of node (row, node) of region (0-based) in the numbering above (row 0 is
   the region's initial curve, shared with the previous region). GF_EINVAL without the mesh or
   out of range. */
GFDEF gf_status gf_moc_node_index(const gf_moc *moc, int region, int row, int node, size_t *index);

/* Cartesian velocity of a node from (v_alpha, v_beta), (3.18)/(3.19). */
GFDEF void gf_moc_velocity_xy(const gf_moc *moc, const gf_moc_node *nd, gf_real *vx, gf_real *vy);

/* BEGIN SECTION: DISCONTINUITIES declarations (thesis sec. 4.8, 4.9.2-4.9.3)

   STRESS DISCONTINUITIES (docs/design.md sec. 5 "Discontinuities")
   --------------------------------------------------------
   QUICK EXAMPLE
     gf_moc_disc_params ds = gf_moc_disc_params_defaults();  // case 1, psi_A = 5 deg
     gf_moc_disc d;
     if (gf_moc_disc_create(&ds, NULL, NULL, &d) == GF_OK)    // NULL config: n 40, defaults
         for (i = 0; i < d.n_disc; i++) printf("%g %g %g\n", d.disc[i].x, d.disc[i].y, d.disc[i].p_minus);
     gf_moc_disc_destroy(&d);

   THE SWITCH SCENE (gf_moc_disc: the parameterised incompatible top curve). The top curve is the
   beta-characteristic from the axis point A (x = r_top, y = 0) to the wall point B carrying
       psi_bar(theta) = psi_bar_RSF(theta) + psi_A (1 - theta/theta_w),   psi = psi_bar + theta,
   so psi(A) = psi_A and psi(B) = psi_w exactly. Along it r and p are INTEGRATED from the
   characteristic relations, starting at r(A) = r_top, p(A) = p_RSF(A) = r_top rho g gamma(0)/sin phi:
       d ln r / d theta = cot(psi_bar + eps)                                   (4.54)/(4.55)
       cos phi dp/d theta = 2 p sin phi d psi/d theta + rho g sin(psi - eps) r / sin(psi_bar + eps)
   ((4.12) with X = -rho g, Y = 0, ds = r d theta / sin(psi_bar + eps)); classical RK4 with 32
   steps per node gap on the dense output of the radial field (d psi_bar_RSF/d theta from (4.51)).
   psi_A = 0 reproduces the radial beta-line and p (the test checks 1e-10); psi_A > 0: an
   alpha-type discontinuity leaves A; psi_A < 0: the characteristics diverge at A (a fan, not
   a discontinuity): GF_EUNSUPPORTED, no field. A fan at a later reflection gives the same status.

   THE TRANSITION SCENE (bin-hopper switch, active above / passive below) is gf_moc_trans
   (section TRANSITION SCENE below: its exact definition, the Cauchy march from the transition
   plane, the tracked wall-corner discontinuity, which reuses this section's strips through
   gf__disc_reflections; the tracked part is gf_moc_trans.track, a gf_moc_disc).

   WHAT IS COMPUTED (the strip construction; in full: docs/moc.md sec. 7). Marching down from
   the top curve, region 0 of the plain march (S0) is the "+" field above the first
   discontinuity AD; below it the field is a STRIP between the discontinuity and the axis, rows
   of beta-lines whose discontinuity node is reached along alpha from the point P_I of the row
   above, so that the step along the discontinuity stays near step_ratio times the top curve's
   mean chord. Where the discontinuity meets the wall (D) a beta-type one starts, with the next
   strip between it and the wall; at E on the axis an alpha-type one again, and so on until a
   discontinuity meets a boundary at r < r_out. A discontinuity node solves the jump conditions
   (4.75)-(4.77) with the "-" characteristic relation for (psi^-, eta) by Newton with a
   finite-difference Jacobian of the full residual; a corner's slope is (4.94) in closed form.

   VELOCITY (GF_MOC_OUT_VELOCITY, sec. 4.8.2): the top curve carries the radial velocity
   (4.72) v_r = h(theta)/r decomposed on its (shifted) characteristics (initial data, not a
   solution for psi_A != 0); S0 by the plain march's velocity scheme; in the strips the velocity
   is CONTINUOUS across each discontinuity: a discontinuity node (and the corner row) takes the
   Cartesian velocity interpolated in the "+" field, re-expressed on the "-" characteristics;
   interior and boundary nodes use the thesis's first-order (4.59)-(4.65) (closed by the
   boundary relation, zero normal velocity). First order in the strips; no velocity jump.
   Without the flag the fields carry v = 0.
   LIMITS: passive state; top start only; the memory is O(strips rows n). The float
   build compiles, but the finite-difference Newton is tuned for double (float runs may end in
   GF_EDOMAIN / GF_ENOCONV; they never write NaN). Errors of D between non-nested N scatter (the
   rows along a discontinuity come from the P_I control), so measure orders on N, 2N, 4N, ...
   Structures (docs/moc.md sec. 11): a strip's row may END EARLY - on its crossing of the other
   boundary (the wall state's alpha-lines run to the axis where psi_w > eps), or below the
   outlet (r < r_out) - and the tracking ends where the last discontinuity reaches the outlet
   region; strips[k].row_nodes gives each row's valid nodes. A strip that this layout cannot
   finish is recomputed in a robust one (graded rows, the boundary approached within three
   steps, the step along a weak discontinuity prescribed, and a node within 1e-4 target steps of
   its end boundary whose boundary solve fails taken as the corner there); a run the first
   layout finishes is unchanged by it. A weak discontinuity (psi_A down to 1e-6 deg) is followed
   to the characteristic it tends to. A run with the default step that stops (GF_ENOCONV,
   GF_EDOMAIN) is run again at other steps along the discontinuities, the one that finished in
   d.cfg.step_ratio: half the step if it stopped in one of its first four strips (wide hoppers
   with phi > 40 deg, where the standard step overshoots), then twice the step (narrow hoppers
   with phi > 39 deg: many reflections, the jump decaying below the mesh's resolution, or steps
   that stall), then a quarter if that stopped in one of the first four strips too. Where the
   jump has decayed the late corners are ill-conditioned: they depend on the step ratio
   (docs/moc.md sec. 11). NOT REPRESENTED, stopping in the march with a status and the strip and row (the
   complete rows kept): a fan at a later reflection (GF_EUNSUPPORTED), and any stop that outlasts
   those runs (GF_ENOCONV / GF_EDOMAIN; none in 100 random hoppers of seeds 1, 2, 3, 19 at n 40
   and 80, docs/moc.md sec. 11). Before the tracking, region ABC's plain march can cross on its
   smooth field at n (one of 900 held-out random hoppers, at n 40 not 80): gf_moc_disc_create
   then runs the scene on 2n (n <= 320; d.n says which), gf_moc_disc_init returns GF_EMESH,
   the why naming region ABC and n.
   Accuracy and cost: tests/test_moc_disc.c (the traction mismatch, the order of D),
   docs/bench/REPORT.md (moc_disc_bench) and README.md.

   OUTPUTS: disc[0..n_disc-1] every discontinuity node in march order (corners included: A, D, E,
   ... are the first node of each discontinuity and the last of the previous one), with both
   states; corner[0..n_corners-1] the corners (A first); wall/axis profiles in order of
   decreasing height, each corner twice (its "+" then its "-" state); mesh (GF_MOC_OUT_MESH):
   S0 as the plain march numbers region 0 (gf_moc_node_index rules, region 0); strip_nodes: every
   strip row by row (strips[] says where, strips[k].row_nodes how many of each row's nodes are
   valid; always kept, each strip is the next one's "+" field; on a failure the failed strip's
   complete rows too).

   THE INPUTS: gf_moc_disc_params = `base` (a gf_moc_params: the hopper's physics) and psi_a;
   the numerics are a gf_moc_config (NULL = every default): cfg.n, tol, max_iter, rsf, panels
   are used as in the march; start, richardson, init_*, regions are ignored; then
     field        meaning                                                   default (zero)
     psi_a        (params) psi at A (rad), |psi_a| < pi/4                   defaults(): 5 deg
     n            (config) intervals on the top curve, 2 .. 20000          40
     outputs      GF_MOC_OUT_MESH | GF_MOC_OUT_VELOCITY (others ignored)   stress and profiles
     max_rows     rows per strip before GF_ENOCONV ("stalled")              16 n + 64
     max_strips   strips before GF_ENOCONV                                   64
     step_ratio   target step along a discontinuity / mean top chord        1 (0.5, 2 or 0.25
                                                                            in a rerun)
     corner_size  corner start row length / r_corner                        0.1 / n^2
     disc_tol     Newton tolerance of discontinuity nodes (|d psi|, rad)    1e-13 (float 1e-5)
   (Its thesis equations: the equation index at the top of the header.)                    */

/* Type of a discontinuity: alpha (reached along alpha from "-") or beta. */
typedef enum gf_moc_disc_type { GF_MOC_DISC_ALPHA = 1, GF_MOC_DISC_BETA = 2 } gf_moc_disc_type;

/* Physical inputs of the switch scene: the plain march's, and psi at A. */
typedef struct gf_moc_disc_params {
    gf_moc_params base;
    gf_real psi_a; /* psi at the axis point A of the top curve (rad), |psi_a| < pi/4 */
} gf_moc_disc_params;

/* thesis case 1 (gf_moc_params_defaults) with psi_A = 5 deg */
GFDEF gf_moc_disc_params gf_moc_disc_params_defaults(void);

typedef struct gf_moc_disc_node {
    gf_real x, y, eta;          /* position (m), normal angle of the discontinuity (rad) */
    gf_real p_plus, psi_plus;   /* "+" side (upstream, interpolated) */
    gf_real p_minus, psi_minus; /* "-" side */
    gf_moc_disc_type type;
    int strip, iterations;
} gf_moc_disc_node;

typedef struct gf_moc_disc_strip {
    gf_moc_disc_type type; /* GF_MOC_DISC_ALPHA (boundary: axis) or GF_MOC_DISC_BETA (wall) */
    int rows, cols;  /* rows of cols nodes */
    size_t first;    /* index of its node (0, 0) in strip_nodes (row-major, cols per row) */
    int disc0, ndisc;/* its discontinuity nodes in disc[] */
    const int *row_nodes; /* valid nodes of each row: cols, or fewer where the row ended early
                             (below the outlet); the entries past them repeat the last one */
} gf_moc_disc_strip;

typedef struct gf_moc_disc {
    gf_moc_disc_params par;   /* the physics it ran with */
    gf_moc_config cfg;        /* the numerics, defaults applied */
    int n;
    gf_real psi_w;
    gf_moc_disc_node *disc;
    int n_disc;
    gf_moc_disc_node *corner; /* A, D, E, ... */
    int n_corners;
    gf_moc_node *wall, *axis, *mesh;
    int n_wall, n_axis;
    size_t n_mesh;
    gf_moc_disc_strip *strips;
    int n_strips;
    gf_moc_node *strip_nodes; /* every strip's nodes (always kept: each is the next one's "+" field) */
    size_t n_strip_nodes;
    gf_real *top_x, *top_y, *top_p, *top_psi; /* the top curve, n+1 points, axis first */
    gf_real *top_va, *top_vb; /* its velocity (GF_MOC_OUT_VELOCITY), else NULL */
    /* statistics */
    size_t plain_nodes;     /* interior and boundary nodes of the plain solvers (S0 included) */
    long disc_iterations;   /* Newton iterations over all discontinuity nodes */
    long disc_evals;        /* residual evaluations (each one a point location) */
    gf_real max_rel_traction; /* max over nodes of the traction mismatch (4.75), relative */
    gf_real max_yield;        /* max |f|/p of both sides (yield (2.7)) */
    int fail_strip, fail_row;
    char why[GF_WHY_SIZE];
    void *mem_;
    gf_allocator alloc_;
} gf_moc_disc;

GFDEF gf_status gf_moc_disc_workspace_size(const gf_moc_disc_params *par, const gf_moc_config *cfg,
                                           size_t *bytes, char *why);
GFDEF gf_status gf_moc_disc_init(const gf_moc_disc_params *par, const gf_moc_config *cfg, void *buf,
                                 size_t bytes, gf_moc_disc *d);
GFDEF gf_status gf_moc_disc_create(const gf_moc_disc_params *par, const gf_moc_config *cfg,
                                   const gf_allocator *alloc, gf_moc_disc *d);
GFDEF void gf_moc_disc_destroy(gf_moc_disc *d);

/* The top curve alone (n+1 points, axis first): x, y, p, psi (caller arrays). */
GFDEF gf_status gf_moc_disc_top_curve(const gf_moc_disc_params *par, const gf_moc_config *cfg,
                                      gf_real *x, gf_real *y, gf_real *p, gf_real *psi, char *why);

/* Normal stress on a plane whose normal makes angle eta with +x, (4.73) from (p, psi) on the
   yield surface: sigma_nn = -p + p sin phi cos(2 (psi - eta)) (tension positive); and (4.74). */
GFDEF void gf_moc_disc_tractions(gf_real p, gf_real psi, gf_real phi, gf_real eta,
                                 gf_real *s_nn, gf_real *s_nt);

/* END SECTION: DISCONTINUITIES declarations */

/* BEGIN SECTION: TRANSITION SCENE declarations (thesis sec. 4.8, docs/design.md sec. 5)

   QUICK EXAMPLE (thesis case 1: the wall-corner discontinuity tracked down to r_out)
     gf_moc_trans_params ts = gf_moc_trans_params_defaults();
     gf_moc_trans t;
     gf_status st = gf_moc_trans_create(&ts, NULL, NULL, &t);  // NULL config: every default
     if (st == GF_OK)                                    // t.have_track: t.track is a gf_moc_disc
         for (i = 0; i < t.track.n_wall; i++) printf("%g %g\n", t.track.wall[i].x, t.track.wall[i].p);
     else fprintf(stderr, "%s: %s\n", gf_status_string(st), t.why);
     gf_moc_trans_destroy(&t);

   THE BIN-HOPPER TRANSITION SCENE (gf_moc_trans_create). Hopper coordinates (x up the axis, apex
   at the origin, wall y = x tan theta_w). The TRANSITION PLANE is x = x_t (x_t = base.r_top unless
   set); the bin above it has half-width b = x_t tan theta_w and a fill of height h_bin above the
   plane. ABOVE the plane ("+" side): the ACTIVE state (psi near pi/2: sigma_1, the algebraically
   greatest = least compressive principal stress, horizontal on the axis, (2.27)). On the plane
   the traction of the "+" state is Janssen's (slice equilibrium of the bin, tension positive):
       sigma_xx(y) = -sigma_v,  sigma_v = rho g h_bin (1 - exp(-z))/z,  z = mu_w K h_bin / b
       sigma_xy(y) = tau_w y / b,  tau_w = mu_w K sigma_v (JANSSEN, default),  mu_w = tan phi_wb
   (sigma_xy > 0: the bin wall holds the descending material up; linear shear makes the slice
   equilibrium exact). The "+" state at each plane point is the ACTIVE yield state carrying that
   traction (the smaller root p+ below); sigma_yy is therefore K sigma_v on the axis only (K =
   (1 - sin phi)/(1 + sin phi) there by yield; K is only used in sigma_v and tau_w).
   JUMP (4.73)-(4.77) across the plane (normal +x, i.e. eta = 0 in the convention of
   gf_moc_disc_tractions; the plane's own direction is pi/2): sigma_nn = sigma_xx and
   sigma_nt = sigma_xy continuous, yield on both sides. With S = sigma_xx, T = sigma_xy the Mohr
   circle (S + p)^2 + T^2 = p^2 sin^2 phi gives in closed form
       p-/+ = [ |S| +/- sqrt(S^2 sin^2 phi - T^2 cos^2 phi) ] / cos^2 phi   (passive -, active +)
       psi = atan2(T, S + p) / 2      (psi- in (-pi/4, pi/4), psi+ in (pi/4, pi/2], psi+ = pi/2 at T = 0)
   On the axis (T = 0): p-/p+ = (1 + sin phi)/(1 - sin phi) exactly, psi- = 0. No root when
   |T/S| > tan phi (GF_ENOSOLUTION naming the point). The plane is a Cauchy line for the march
   down only where both characteristics cross it downward: |psi-| < pi/4 - phi/2 (else
   GF_ENOSOLUTION).
   BELOW: the CAUCHY MARCH from the N + 1 equally spaced plane points L_0 (axis) .. L_N (wall
   corner). Node (a, b), -b <= a <= b <= N, is the crossing of the alpha-line a (from L_a, or
   for a < 0 from the axis node (a, -a)) and the beta-line b (from L_b); (b, b) = L_b. Interior
   (a, b) from (a, b-1) along alpha and (a+1, b) along beta (gf__moc_interior_node, the
   parallelogram guess through (a+1, b-1)); axis node (-b, b) along beta from (-b+1, b)
   (gf__moc_boundary_node, psi = 0). This is the triangle of determinacy 0 <= a <= b plus the
   axis region a < 0; its last line, beta-line N from the corner L_N (a = N) to the axis (a = -N),
   is a complete beta-characteristic with 2N + 1 nodes; below it the hopper follows from the wall
   corner (next paragraph).
   THE WALL CORNER L_N. The hopper wall needs psi = psi_w (4.36) at L_N. Three cases, by the
   passive psi-(L_N) of the plane against psi_w:
   (a) |psi-(L_N) - psi_w| <= corner_tol (COMPATIBLE): beta-line N is handed to the plain march
       (gf_moc, caller curve, n = 2N, `regions` regions, wall region first): `below`.
   (b) psi-(L_N) < psi_w (every Table 4.1 case with the Janssen plane): a BETA-TYPE
       DISCONTINUITY leaves L_N with the plane's passive state on its "+" side and psi_w on its
       "-" side, at the slope (4.94) eta = (psi+ + psi-)/2 - acos(sin phi cos(psi+ - psi-))/2
       (gf__disc_corner), and is TRACKED (below).
   (c) psi-(L_N) > psi_w: the characteristics diverge at L_N (a fan, not a discontinuity): not
       tracked, GF_EUNSUPPORTED after the plane data and corner figures, no field.
   Why case (b) is well posed (the geometry of case 1 worked out: docs/moc.md sec. 8): the
   "+" region between the plane and the discontinuity is the plane's domain of determinacy, so
   the Cauchy field there IS the solution; on the "-" side the wall state's beta-lines end on
   the discontinuity: unknowns eta, psi-, p- per node, equations the two jump conditions (4.75)
   and the "-" beta relation (4.90).
   TRACKING (case (b)): the Cauchy mesh is the "+" field (point location in its cells: axis
   triangles, characteristic quadrilaterals, plane triangles; bilinear / linear interpolation,
   sec. 4.8.1.1-2); then EXACTLY the switch scene's construction after its wall point D
   (DISCONTINUITIES, gf__disc_strip / gf__disc_reflections): strip 0 between the discontinuity
   and the wall (rows: alpha-lines from the discontinuity to the wall, wall nodes along alpha,
   discontinuity nodes along beta from P_I, corner start row of corner_size r_LN, target step
   step_ratio b/n along the discontinuity at L_N); it meets the axis at E (case 1: x = 6.26726 m),
   where an alpha-type discontinuity reflects with strip 0 as its "+" field, and so on until a
   reflection at r < base.r_out (case 1: 8 strips, corners L_N, E = 6.267, wall 3.938, axis
   3.578, ..., wall 0.781 m). OUTPUTS in t->track (a gf_moc_disc, memory owned by t: never pass
   it to gf_moc_disc_destroy): disc[] every tracked node (strip k = the (k+1)-th discontinuity;
   the plane's nodes are plane[]), corner[] (L_N, E, F, ...), strips[]/strip_nodes[], wall[]
   (the corner's "+" plane state first, then psi_w entries in order of decreasing height) and
   axis[] (the Cauchy axis nodes down to E, then the strips'), disc_iterations, disc_evals.
   cauchy[] holds the whole Cauchy mesh down to beta-line N; only its part above the corner
   discontinuity is the solution: gf_moc_trans_above_corner(t, x, y).
   VELOCITY (cfg.outputs GF_MOC_OUT_VELOCITY, sec. 4.8.2): the plane carries the bin's plug
   flow v = (-1, 0) (unit speed: the velocity equations are linear, scale freely), continuous
   across the plane; the Cauchy field by the thesis scheme (4.59)-(4.65) (first order, the axis
   closed as in the plain march); in the strips continuous across every discontinuity, as in the
   switch scene. The plug flow is not an exact solution of the double-shearing equations (their
   tan(phi - nu) term ties the spin to the turning of the stress axes): above the corner
   discontinuity the field stays within 5.4e-5 of it (case 1). The corner L_N itself carries the
   plug velocity (normal component sin theta_w onto the hopper wall: the velocity's own corner
   incompatibility): the first three wall entries; from then on zero normal velocity. In case (a)
   only cauchy[] has velocity (`below` is a stress march).
   Crossings are statuses (GF_EMESH: from the Cauchy march, or from the plain march below, why
   names where), never a field. COMPATIBLE shear (par.shear = GF_MOC_TRANS_COMPATIBLE) keeps
   sigma_v and the linear profile but takes tau_w from psi-(L_N) = psi_w, tau_w = -sigma_v
   sin phi sin 2psi_w/(sin phi cos 2psi_w - 1); it needs psi_w < pi/4 - phi/2 (else
   GF_EUNSUPPORTED before the plane), and more: psi-
   grows from 0 on the axis to psi_w at the corner, which makes the beta-lines from the plane
   converge, so only small theta_w and phi_w run (which: docs/moc.md sec. 8). The compatible
   tests use theta_w 5, phi 30, phi_w = phi_wb = 0 deg.

   THE INPUTS (gf_moc_trans_params_defaults(): thesis case 1 via gf_moc_params_defaults, x_t =
   r_top = 7 m, h_bin = 10 m, K = (1 - sin phi)/(1 + sin phi), phi_wb = phi_w, JANSSEN; the
   numerics a gf_moc_config, NULL = every default):
     field        meaning                                                   default
     base         (params) physics; base.r_out ends the tracking            defaults()
     x_t          (params) transition plane height (m), > 0                 defaults(): r_top
     h_bin        (params) fill height above the plane (m), > 0             defaults(): 10
     k_janssen    (params) Janssen K, (0, 10]                               defaults(): K_active
     phi_wb       (params) bin wall friction angle (rad), [0, phi)          defaults(): phi_w
     shear        (params) GF_MOC_TRANS_JANSSEN / GF_MOC_TRANS_COMPATIBLE   JANSSEN
     n            (config) plane intervals, 2 .. 20000                       40
     tol, max_iter, solver  (config) the node solvers, as in the march
     regions      (config) regions of the plain march below beta-line N,    2
                  case (a)
     corner_tol   (config) |psi-(L_N) - psi_w| taken as compatible (rad),    1e-9 (float 1e-5)
                  (0, 0.1]
     outputs      (config) GF_MOC_OUT_VELOCITY (others ignored)              stress only
     max_rows, max_strips, step_ratio, corner_size, disc_tol: (config) the tracker's, as in
                  gf_moc_disc                                 16 n + 64, 64, 1, 0.1/n^2, 1e-13
   OUTPUTS: plane[0..n] (axis first; eta = 0, "+" active, "-" passive), cauchy[] ((n+1)^2
   nodes, index gf_moc_trans_index(n, a, b) = b*b + a + b), axis[] the Cauchy axis nodes (-b, b),
   b = 0..n; case (a): `below` (a gf_moc: wall/axis profiles of the plain march, have_below = 1);
   case (b): `track` (have_track = 1). When the march below or the tracking fails, cauchy[]/axis[]
   (and what was tracked) are kept with its status (why: "march below ..." / "corner
   discontinuity: ..."). corner_tol larger than the default lets an incompatible corner through
   to the plain march, which then meets the jump (case theta_w 5, phi_w 0, corner_tol 0.1:
   GF_EMESH). max_rel_traction: max |jump of (sigma_nn, sigma_nt)| / max |sigma_nn| over the
   plane and every tracked node, max_yield: max |f|/p on both sides, both from the Cartesian
   components (gf__trans_check).
   MEMORY: ask, then fill (gf_moc_trans_workspace_size, gf_moc_trans_init on a caller buffer;
   destroy is then a no-op) or gf_moc_trans_create (one block from the allocator): the Cauchy
   mesh, about (n+1)^2 x 150 bytes, plus the plain march of 2n (case (a)) or the tracker's strip
   pool (as gf_moc_disc: 24 (3n + 64)(n + 1) nodes by default; case (b)).
   HARDENING: tests/fuzz/fuzz_moc_trans.c decodes every scene field (NaN, Inf, huge,
   tiny, out-of-range ints, every output bit, both shears; n <= 12 runs, huge n / max_rows /
   max_strips sizes only; create, or ask-then-fill on exact and 1-byte-short misaligned buffers),
   inputs that found bugs in tests/fuzz/regressions/moc_trans/; test_moc_transition fails the
   k-th allocation for every k (both paths) and offers short, NULL and misaligned buffers.
   LIMITS: REFUSED before the Cauchy march (GF_EUNSUPPORTED, no field): a fan at L_N (case
   (c)), and a corner discontinuity whose slope (4.94) gives eta >= 0: it would leave L_N at or
   above the transition plane, into the bin, where its "+" side is the bin's active state and
   not the Cauchy field (large psi_w - eps; docs/moc.md sec. 11). Below the corner the strips
   have the structures of the section DISCONTINUITIES (rows that end on the axis or below the
   outlet, the robust layout): Table 4.1 theta_w 30, phi 20, phi_w 14.5 deg (psi_w 60.8 deg >
   eps 55 deg: the "-" alpha-lines run to the axis next to E, docs/moc.md sec. 8 and 11) is
   tracked with rows that end on the axis. A tracking with the default step that stops is run
   again at other steps (as gf_moc_disc; t->cfg.step_ratio the one that finished, the Cauchy
   march not repeated). Stopping in the march with a status: a stop that outlasts those runs
   (none in 100 random hoppers of seeds 1, 2, 3, 19 at n 40 and 80, docs/moc.md sec. 11).
   Passive state below; cohesionless; the float build compiles
   but the tracker's finite-difference Newton is tuned for double (as gf_moc_disc).
   Accuracy and cost: tests/test_moc_transition.c, tests/check_trans_sweep.sh (the 27 Table 4.1
   cases tracked to r_out), tests/check_disc_random.sh, docs/moc.md sec. 8 and 11,
   docs/bench/REPORT.md (moc_disc_bench) and README.md.                                       */

/* Wall shear of the transition plane's "+" traction. */
typedef enum gf_moc_trans_shear {
    GF_MOC_TRANS_JANSSEN = 0,   /* tau_w = mu_w K sigma_v (default) */
    GF_MOC_TRANS_COMPATIBLE = 1 /* the shear whose passive corner state is the wall's psi_w */
} gf_moc_trans_shear;

/* Physical inputs of the transition scene (gf_moc_trans_params_defaults(); zero means zero). */
typedef struct gf_moc_trans_params {
    gf_moc_params base;
    gf_real x_t;       /* transition plane height (m), > 0 */
    gf_real h_bin;     /* fill height above the plane (m), > 0 */
    gf_real k_janssen; /* Janssen K, (0, 10] */
    gf_real phi_wb;    /* bin wall friction angle (rad), [0, phi) */
    gf_moc_trans_shear shear;
} gf_moc_trans_params;

GFDEF gf_moc_trans_params gf_moc_trans_params_defaults(void);

typedef struct gf_moc_trans {
    gf_moc_trans_params par;  /* the physics it ran with */
    gf_moc_config cfg;        /* the numerics, defaults applied */
    int n;
    gf_real b, sigma_v, tau_w, psi_w;
    gf_moc_disc_node *plane;  /* n + 1 plane points, axis first */
    gf_moc_node *cauchy;      /* (n+1)^2 (0 when refused) */
    size_t n_cauchy;
    gf_moc_node *axis;        /* n + 1 Cauchy axis nodes, top first */
    int n_axis;
    gf_real corner_psi_minus, corner_eta; /* psi- at L_N; eta of the (untracked) corner disc. */
    int corner_compatible;
    gf_moc below;             /* the plain march from beta-line N (have_below: compatible corner) */
    int have_below;
    gf_moc_disc track;        /* the corner discontinuity and its reflections (have_track) */
    int have_track;
    gf_real max_rel_traction, max_yield;
    long iterations;
    int fail_a, fail_b;
    char why[GF_WHY_SIZE];
    void *mem_;
    gf_allocator alloc_;
} gf_moc_trans;

GFDEF size_t gf_moc_trans_index(int n, int a, int b);
/* State on both sides of plane point y (0 <= y <= b) of the scene (the parameters are used as
   given, not validated: only what would not be finite is refused). */
GFDEF gf_status gf_moc_trans_plane_point(const gf_moc_trans_params *par, gf_real y,
                                         gf_moc_disc_node *out, char *why);
GFDEF gf_status gf_moc_trans_workspace_size(const gf_moc_trans_params *par, const gf_moc_config *cfg,
                                            size_t *bytes, char *why);
GFDEF gf_status gf_moc_trans_init(const gf_moc_trans_params *par, const gf_moc_config *cfg, void *buf,
                                  size_t bytes, gf_moc_trans *t);
GFDEF gf_status gf_moc_trans_create(const gf_moc_trans_params *par, const gf_moc_config *cfg,
                                    const gf_allocator *alloc, gf_moc_trans *t);
/* 1 when (x, y) lies on the "+" (plane) side of the corner discontinuity L_N..E, where the Cauchy
   field cauchy[] is the solution (always 1 without a tracked corner). */
GFDEF int gf_moc_trans_above_corner(const gf_moc_trans *t, gf_real x, gf_real y);
GFDEF void gf_moc_trans_destroy(gf_moc_trans *t);

/* END SECTION: TRANSITION SCENE declarations */

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_MOC_H */

#if defined(GRANFLOW_IMPLEMENTATION) && !defined(GRANFLOW_MOC_IMPL_INCLUDED)
#define GRANFLOW_MOC_IMPL_INCLUDED
#ifdef __cplusplus
extern "C" {
#endif

#ifdef GRANFLOW_REAL_FLOAT
#define GF__MOC_TOL GF_R(2.5e-7)
#else
#define GF__MOC_TOL GF_R(1e-15)
#endif
#define GF__MOC_HTAB 1024 /* intervals of the exact-velocity table (EXACT_ERROR) */
#define GF__MOC_MAX_NODES 100000000 /* default cfg.max_nodes (a 4.8 GB mesh with MESH) */
#define GF__MOC_COARSE_STEPS 64
#define GF__DISC_SNAP GF_R(1e-4) /* a node this close (in target steps) to its end boundary is the corner */
#define GF__DISC_RETRY_STRIPS 4 /* a tracking stopping in strip <= 4 is run at half the step first */
#define GF__MOC_REFINE 8 /* refinements up to K = 8 always have their front reserved */
#define GF__MOC_REFINE_TOP 32 /* from the top: up to K = 32 */
#define GF__MOC_REFINE_NF 2560 /* while K n <= 2560 intervals */
#define GF__MOC_REFINE_NODES 5e7 /* the work bound of one refined march (nodes) */

/* constants of one run */
typedef struct gf__moc_k {
    gf_real sphi, cphi, eps, ceps, seps, c2e, s2e;
    gf_real X, Y;           /* body force per unit volume (-rho g, 0) */
    gf_real theta_w, ctw, stw, psi_w, spsiw;
    gf_real m, c1, c2;      /* velocity: sin nu/cos(phi-nu), cos nu/cos(phi-nu), tan(phi-nu) */
    gf_real tol;
    int max_iter;
    gf_moc_solver solver;
    gf_moc_velocity_scheme vscheme;
    int axi;                /* 1: axisymmetric (cone): the hoop source terms are on */
    gf_real hk;             /* hoop source H = hk p sin psi / y, hk = 2 sin phi sin eps */
} gf__moc_k;

/* working node */
typedef struct gf__moc_wn {
    gf_real x, y, p, psi;
    gf_real sf, so;   /* signed chords from the f-parent and the other parent */
    gf_real va, vb;   /* velocity components */
    gf_real go, gf;   /* d psi / ds along the other family and along the f-family */
    gf_real hs;       /* cone: hoop source H = hk p sin psi / y of the characteristic relations
                         (on the axis its symmetry limit hk p d psi/dy) */
    gf_real vs;       /* cone: velocity source v_y / (2 y) (on the axis (d v_y/dy) / 2) */
    int have;         /* bit 0: go known, bit 1: gf known */
} gf__moc_wn;

/* region descriptor */
typedef struct gf__moc_region {
    int index;
    int wall;      /* 1: the region's boundary is the wall, 0: the axis */
    int f_alpha;   /* 1: the boundary is reached along alpha (f = alpha), 0: along beta */
    gf_real theta_b, psi_b;
} gf__moc_region;

/* one march (the N run or the 2N run of Richardson) */
typedef struct gf__moc_run {
    const gf__moc_k *k;
    const gf_rsf *rsf;        /* exact field for error tracking (NULL: none) */
    gf_real rho_g;
    int n, regions, grid, velocity, track;
    gf_moc_start start;
    gf__moc_wn *w;            /* front (n+1) or grid ((n+1)(n+2)/2) */
    gf_real *tmp;             /* 3 (n+1) reals: stencils */
    gf_moc_node *wall, *axis, *mesh;
    int n_wall, n_axis;
    size_t n_mesh, nodes;
    long iterations, interior;
    int max_node_iter;
    const gf_real *htab;      /* exact h on GF__MOC_HTAB+1 equal theta steps, or NULL */
    gf_real err_p, err_psi, err_v, max_vn;
    int fail_region, fail_row, fail_node;
    char *why;
    gf__moc_wn axh[2];        /* the last two axis nodes, newest in axh[1] (cone's axis nodes) */
    int nax;                  /* how many of them are set */
    gf__moc_wn axv[2];        /* the same for the velocity pass */
    int nav;
    struct gf__moc_run *nest; /* a refined march (front) feeds this run's nodes (k, k) .. */
    int nest_k;               /* .. at every nest_k-th row and node (gf__moc_nest_row) */
} gf__moc_run;

GFDEF gf_moc_params gf_moc_params_defaults(void) {
    gf_moc_params s;
    memset(&s, 0, sizeof s);
    s.theta_w = gf_rad(GF_R(23.0));
    s.phi = gf_rad(GF_R(30.0));
    s.phi_w = gf_rad(GF_R(11.5));
    s.rho = GF_R(1800.0); /* Table 5.2 */
    s.g = GF_R(9.81);
    s.nu = GF_R(0.0);
    s.r_top = GF_R(7.0); /* sec. 4.9.1: a hopper seven metres high */
    s.r_out = GF_R(1.0);
    s.geometry = GF_GEOMETRY_PLANE;
    return s;
}

/* ---------------------------------------------------------------------------------------------
   Small helpers
   ------------------------------------------------------------------------------------------ */

/* cos d, sin d for the small angle steps of the node solvers without a libm call: Taylor
   series, truncation d^9/9! < 6e-20 for |d| < 0.03 (two terms suffice below 1e-6). */
GF__PRIVATE GF__INLINE void gf__moc_cis(gf_real d, gf_real *cd, gf_real *sd) {
    gf_real d2 = d * d;
    if (GF_FABS(d) < GF_R(1e-6)) {
        *sd = d;
        *cd = GF_R(1.0) - GF_R(0.5) * d2;
    } else if (GF_FABS(d) < GF_R(0.03)) {
        *sd = d * (GF_R(1.0) - d2 / GF_R(6.0) * (GF_R(1.0) - d2 / GF_R(20.0) * (GF_R(1.0) - d2 / GF_R(42.0))));
        *cd = GF_R(1.0) - d2 / GF_R(2.0) * (GF_R(1.0) - d2 / GF_R(12.0) * (GF_R(1.0) - d2 / GF_R(30.0) * (GF_R(1.0) - d2 / GF_R(56.0))));
    } else {
        *sd = GF_SIN(d);
        *cd = GF_COS(d);
    }
}

GF__PRIVATE gf_real gf__moc_max(gf_real a, gf_real b) { return a > b ? a : b; }

GF__PRIVATE void gf__moc_setk(gf__moc_k *k, const gf_moc_params *par, const gf_moc_config *cfg,
                              gf_real psi_w) {
    k->sphi = GF_SIN(par->phi);
    k->cphi = GF_COS(par->phi);
    k->eps = GF_PI / GF_R(4.0) + par->phi / GF_R(2.0);
    k->ceps = GF_COS(k->eps);
    k->seps = GF_SIN(k->eps);
    k->c2e = -k->sphi; /* cos 2eps = cos(pi/2 + phi) */
    k->s2e = k->cphi;  /* sin 2eps */
    k->X = -par->rho * par->g;
    k->Y = GF_R(0.0);
    k->theta_w = par->theta_w;
    k->ctw = GF_COS(par->theta_w);
    k->stw = GF_SIN(par->theta_w);
    k->psi_w = psi_w;
    k->spsiw = GF_SIN(psi_w);
    k->m = GF_SIN(par->nu) / GF_COS(par->phi - par->nu);
    k->c1 = GF_COS(par->nu) / GF_COS(par->phi - par->nu);
    k->c2 = GF_TAN(par->phi - par->nu);
    k->tol = cfg->tol;
    k->max_iter = cfg->max_iter;
    k->solver = cfg->solver;
    k->vscheme = cfg->velocity_scheme;
    k->axi = par->geometry == GF_GEOMETRY_AXISYMMETRIC;
    k->hk = GF_R(2.0) * k->sphi * k->seps;
}

/* ---------------------------------------------------------------------------------------------
   Interior node (docs/design.md sec. 5; (4.21)-(4.24) arc-averaged, per unit signed arc length)
   ------------------------------------------------------------------------------------------ */

/* State of one node solve: the unknowns and the chord angles a, b with their sines/cosines. */
typedef struct gf__moc_ns {
    gf_real p, psi;
    gf_real ca, sa, cb, sb; /* a = (psi_P+psi)/2 - eps, b = (psi_Q+psi)/2 + eps */
    gf_real s_a, s_b;       /* signed arc lengths P->R along alpha, Q->R along beta */
    gf_real cr, sr;         /* cone: cos psi, sin psi (the hoop source at R) */
} gf__moc_ns;

/* (4.19)-(4.22) with arc-averaged directions: R = P + s_a (cos a, sin a) = Q + s_b (cos b, sin b).
   The determinant sin(a - b) ~ -cos phi does not depend on psi_R. ds_* = d s_* / d psi_R. */
GF__PRIVATE void gf__moc_chords(const gf__moc_wn *P, const gf__moc_wn *Q, gf__moc_ns *s,
                                gf_real D, gf_real *ds_a, gf_real *ds_b) {
    gf_real dx = Q->x - P->x, dy = Q->y - P->y;
    s->s_a = (dy * s->cb - dx * s->sb) / D;
    s->s_b = (dy * s->ca - dx * s->sa) / D;
    if (ds_a) *ds_a = GF_R(-0.5) * (dy * s->sb + dx * s->cb) / D;
    if (ds_b) *ds_b = GF_R(-0.5) * (dy * s->sa + dx * s->ca) / D;
}

/* g = sin psi / y at R (y_R = y_P + s_a sin a) and dg = d g / d psi_R. */
GF__PRIVATE gf_real gf__moc_hoop_g(const gf__moc_wn *P, const gf__moc_ns *s, gf_real ds_a,
                                   gf_real *dg) {
    gf_real iy = GF_R(1.0) / (P->y + s->s_a * s->sa), g = s->sr * iy;
    gf_real dy = ds_a * s->sa + GF_R(0.5) * s->s_a * s->ca; /* d y_R / d psi_R */
    *dg = (s->cr - g * dy) * iy;
    return g;
}

/* The cone's hoop sources, trapezoidal along both chords (docs/conical.md): the relations gain
   -(s_a/2)(H_P + H_R) and -(s_b/2)(H_Q + H_R), H = hk p g, g = sin psi / y (gf__moc_hoop_g),
   y_R = y_P + s_a sin a; with J the terms of the analytic Jacobian (y_R moves with psi_R). */
GF__PRIVATE void gf__moc_hoop_residual(const gf__moc_k *k, const gf__moc_wn *P,
                                       const gf__moc_wn *Q, const gf__moc_ns *s, gf_real ds_a,
                                       gf_real ds_b, gf_real F[2], gf_real J[4]) {
    gf_real dg = GF_R(0.0), g = gf__moc_hoop_g(P, s, ds_a, &dg), HR = k->hk * s->p * g;
    F[0] -= GF_R(0.5) * s->s_a * (P->hs + HR);
    F[1] -= GF_R(0.5) * s->s_b * (Q->hs + HR);
    if (J) {
        gf_real dH = k->hk * s->p * dg, dHp = k->hk * g;
        J[0] -= GF_R(0.5) * s->s_a * dHp;
        J[1] -= GF_R(0.5) * (ds_a * (P->hs + HR) + s->s_a * dH);
        J[2] -= GF_R(0.5) * s->s_b * dHp;
        J[3] -= GF_R(0.5) * (ds_b * (Q->hs + HR) + s->s_b * dH);
    }
}

/* Residuals of the averaged (4.23), (4.24) divided by c_alpha1, c_beta2:
   F1 = cos phi (pR-pP) + sin phi (pP+pR)(psiR-psiP) - [X sin(a+2eps) - Y cos(a+2eps)] s_a
   F2 = cos phi (pR-pQ) - sin phi (pQ+pR)(psiR-psiQ) - [Y cos(b-2eps) - X sin(b-2eps)] s_b
   and (with J != NULL) the analytic Jacobian d(F1,F2)/d(pR, psiR). */
GF__PRIVATE GF__INLINE void gf__moc_interior_residual(const gf__moc_k *k, const gf__moc_wn *P,
                                                     const gf__moc_wn *Q, gf__moc_ns *s,
                                                     gf_real D, gf_real F[2], gf_real J[4],
                                                     const int axi) {
    gf_real ds_a, ds_b;
    gf_real sa2 = s->sa * k->c2e + s->ca * k->s2e; /* sin(a + 2eps) */
    gf_real ca2 = s->ca * k->c2e - s->sa * k->s2e; /* cos(a + 2eps) */
    gf_real sb2 = s->sb * k->c2e - s->cb * k->s2e; /* sin(b - 2eps) */
    gf_real cb2 = s->cb * k->c2e + s->sb * k->s2e; /* cos(b - 2eps) */
    gf_real Ga = k->X * sa2 - k->Y * ca2;          /* right side of (4.11) */
    gf_real Gb = k->Y * cb2 - k->X * sb2;          /* right side of (4.12) */
    gf_real dP = s->psi - P->psi, dQ = s->psi - Q->psi;
    gf__moc_chords(P, Q, s, D, &ds_a, &ds_b);
    F[0] = k->cphi * (s->p - P->p) + k->sphi * (P->p + s->p) * dP - Ga * s->s_a;
    F[1] = k->cphi * (s->p - Q->p) - k->sphi * (Q->p + s->p) * dQ - Gb * s->s_b;
    if (J) {
        gf_real dGa = GF_R(0.5) * (k->X * ca2 + k->Y * sa2);
        gf_real dGb = GF_R(-0.5) * (k->Y * sb2 + k->X * cb2);
        J[0] = k->cphi + k->sphi * dP;
        J[1] = k->sphi * (P->p + s->p) - dGa * s->s_a - Ga * ds_a;
        J[2] = k->cphi - k->sphi * dQ;
        J[3] = -k->sphi * (Q->p + s->p) - dGb * s->s_b - Gb * ds_b;
    }
    if (axi) gf__moc_hoop_residual(k, P, Q, s, ds_a, ds_b, F, J);
}

/* One step of the thesis fixed point (4.26)-(4.33) with (4.32) corrected: the position from
   the chords at the current psi (regular form of (4.28)/(4.29)), then (p, psi) from the two
   relations with q_alpha, q_beta frozen. Returns the new (p, psi) in *pn, *psin. */
GF__PRIVATE GF__INLINE void gf__moc_fixed_point_step(const gf__moc_k *k, const gf__moc_wn *P,
                                                    const gf__moc_wn *Q, gf__moc_ns *s,
                                                    gf_real D, gf_real *pn, gf_real *psin,
                                                    const int axi) {
    gf_real sa2 = s->sa * k->c2e + s->ca * k->s2e, ca2 = s->ca * k->c2e - s->sa * k->s2e;
    gf_real sb2 = s->sb * k->c2e - s->cb * k->s2e, cb2 = s->cb * k->c2e + s->sb * k->s2e;
    gf_real Aa, Ab, qa, qb;
    gf__moc_chords(P, Q, s, D, NULL, NULL);                /* (4.28), (4.29) */
    Aa = (k->X * sa2 - k->Y * ca2) * s->s_a;               /* right side of (4.30) / c_alpha1 */
    Ab = (k->Y * cb2 - k->X * sb2) * s->s_b;               /* right side of (4.31) / c_beta2 */
    if (axi) { /* the hoop sources at the current iterate */
        gf_real dg, HR = k->hk * s->p * gf__moc_hoop_g(P, s, GF_R(0.0), &dg);
        Aa += GF_R(0.5) * s->s_a * (P->hs + HR);
        Ab += GF_R(0.5) * s->s_b * (Q->hs + HR);
    }
    qa = (P->p + s->p) * k->sphi;
    qb = (Q->p + s->p) * k->sphi;
    *psin = (Aa - Ab + qa * P->psi + qb * Q->psi - k->cphi * (Q->p - P->p)) / (qa + qb); /* (4.32) */
    *pn = (qb * Aa + qa * Ab + k->cphi * (qb * P->p + qa * Q->p) + qa * qb * (P->psi - Q->psi)) /
          ((qa + qb) * k->cphi); /* (4.33) */
}

/* Interior node R from P (alpha-parent) and Q (beta-parent). Initial guess: the parallelogram
   rule p, psi = P + Q - S from the opposite corner S of the characteristic quadrilateral when S
   is given (second-order accurate, one iteration fewer than (4.42)), else the midpoint (4.42).
   Stops when the estimated remaining error (from the last two updates: quadratic for Newton,
   linear for the fixed point) is below tol. Returns GF_OK, GF_ENOCONV, GF_ESINGULAR or
   GF_ENONFINITE. */
GF__PRIVATE GF__INLINE gf_status gf__moc_interior_solve_g(const gf__moc_k *k,
                                                          const gf__moc_wn *P,
                                                          const gf__moc_wn *Q, gf_real p0,
                                                          gf_real psi0, gf__moc_wn *R,
                                                          int *iters, const int axi) {
    gf__moc_ns s;
    gf_real a, b, D, e_prev = GF_R(0.0);
    int it;
    s.p = p0;
    s.psi = psi0;
    a = GF_R(0.5) * (P->psi + s.psi) - k->eps;
    b = GF_R(0.5) * (Q->psi + s.psi) + k->eps;
    s.ca = GF_COS(a);
    s.sa = GF_SIN(a);
    s.cb = GF_COS(b);
    s.sb = GF_SIN(b);
    D = s.sa * s.cb - s.ca * s.sb; /* sin(a - b), independent of psi_R */
    s.cr = GF_R(1.0);
    s.sr = GF_R(0.0);
    if (axi) { /* cos, sin psi_R without a libm call: sin psi_P from P's hoop source (off the
                  axis H = hk p sin psi / y at every node; on it psi = 0), turned by psi_R - psi_P */
        gf_real cd, sd, t, c2 = GF_R(1.0);
        if (P->y > GF_R(0.0)) {
            s.sr = P->hs * P->y / (k->hk * P->p);
            c2 = GF_R(1.0) - s.sr * s.sr;
            s.cr = GF_SQRT(c2 > GF_R(0.0) ? c2 : GF_R(0.0));
        }
        if (c2 > GF_R(0.0) && GF_ISFINITE(s.sr)) {
            gf__moc_cis(s.psi - P->psi, &cd, &sd);
            t = s.cr * cd - s.sr * sd;
            s.sr = s.sr * cd + s.cr * sd;
            s.cr = t;
        } else { /* not a state of the march (|sin psi| >= 1): from libm */
            s.cr = GF_COS(s.psi);
            s.sr = GF_SIN(s.psi);
        }
    }
    *iters = 0;
    if (!(GF_FABS(D) > GF_R(1e-3))) return GF_ESINGULAR;
    for (it = 1; it <= k->max_iter; it++) {
        gf_real dp, dpsi, e, est, cd, sd, t;
        if (k->solver == GF_MOC_FIXED_POINT) {
            gf_real pn, psin;
            gf__moc_fixed_point_step(k, P, Q, &s, D, &pn, &psin, axi);
            dp = pn - s.p;
            dpsi = psin - s.psi;
        } else { /* Newton: J (dp, dpsi) = -F by Cramer's rule */
            gf_real F[2], J[4], det;
            gf__moc_interior_residual(k, P, Q, &s, D, F, J, axi);
            det = J[0] * J[3] - J[1] * J[2];
            if (!(GF_FABS(det) > GF_REAL_EPSILON * (GF_FABS(J[0] * J[3]) + GF_FABS(J[1] * J[2]))))
                return GF_ESINGULAR;
            dp = (-F[0] * J[3] + J[1] * F[1]) / det;
            dpsi = (-J[0] * F[1] + F[0] * J[2]) / det;
        }
        if (!GF_ISFINITE(dp) || !GF_ISFINITE(dpsi)) return GF_ENONFINITE;
        s.p += dp;
        s.psi += dpsi;
        gf__moc_cis(GF_R(0.5) * dpsi, &cd, &sd); /* a and b both turn by dpsi/2 */
        t = s.ca * cd - s.sa * sd;
        s.sa = s.sa * cd + s.ca * sd;
        s.ca = t;
        t = s.cb * cd - s.sb * sd;
        s.sb = s.sb * cd + s.cb * sd;
        s.cb = t;
        if (axi) { /* psi_R itself turns by dpsi */
            gf_real c2 = cd * cd - sd * sd, s2 = GF_R(2.0) * sd * cd;
            t = s.cr * c2 - s.sr * s2;
            s.sr = s.sr * c2 + s.cr * s2;
            s.cr = t;
        }
        e = gf__moc_max(GF_FABS(dp) / gf__moc_max(GF_FABS(s.p), GF_REAL_EPSILON), GF_FABS(dpsi));
        if (e <= k->tol) est = e;
        else if (it >= 2 && e < e_prev) {
            gf_real rho = e / e_prev;
            est = (k->solver == GF_MOC_FIXED_POINT) ? e * rho / (GF_R(1.0) - rho)
                                                    : e * rho * rho; /* C e^2, C = e/e_prev^2 */
        } else
            est = GF_R(1e30);
        e_prev = e;
        if (est <= k->tol) {
            gf__moc_chords(P, Q, &s, D, NULL, NULL);
            R->x = P->x + s.s_a * s.ca;
            R->y = P->y + s.s_a * s.sa;
            R->p = s.p;
            R->psi = s.psi;
            R->sf = s.s_a; /* caller swaps sf/so by family */
            R->so = s.s_b;
            if (axi) /* y_R = y_P + s_a sin a, as in gf__moc_hoop_g */
                R->hs = k->hk * s.p * (s.sr / R->y);
            else
                R->hs = GF_R(0.0);
            *iters = it;
            if (!GF_ISFINITE(R->x) || !GF_ISFINITE(R->y)) return GF_ENONFINITE;
            return GF_OK;
        }
    }
    *iters = k->max_iter;
    return GF_ENOCONV;
}

/* The plane and the cone each get their own function of the solve (axi a constant in each), so
   the plane march carries none of the cone's hoop-source work. */
GF__PRIVATE gf_status gf__moc_interior_solve_plane(const gf__moc_k *k, const gf__moc_wn *P,
                                                   const gf__moc_wn *Q, gf_real p0, gf_real psi0,
                                                   gf__moc_wn *R, int *iters) {
    return gf__moc_interior_solve_g(k, P, Q, p0, psi0, R, iters, 0);
}

GF__PRIVATE gf_status gf__moc_interior_solve_cone(const gf__moc_k *k, const gf__moc_wn *P,
                                                  const gf__moc_wn *Q, gf_real p0, gf_real psi0,
                                                  gf__moc_wn *R, int *iters) {
    return gf__moc_interior_solve_g(k, P, Q, p0, psi0, R, iters, 1);
}

GF__PRIVATE gf_status gf__moc_interior_solve(const gf__moc_k *k, const gf__moc_wn *P,
                                             const gf__moc_wn *Q, gf_real p0, gf_real psi0,
                                             gf__moc_wn *R, int *iters) {
    if (k->axi) return gf__moc_interior_solve_cone(k, P, Q, p0, psi0, R, iters);
    return gf__moc_interior_solve_plane(k, P, Q, p0, psi0, R, iters);
}

GF__PRIVATE gf_status gf__moc_interior_node(const gf__moc_k *k, const gf__moc_wn *P,
                                            const gf__moc_wn *Q, const gf__moc_wn *S,
                                            gf__moc_wn *R, int *iters) {
    gf_status st;
    int it2 = 0;
    if (S) {
        st = gf__moc_interior_solve(k, P, Q, P->p + Q->p - S->p, P->psi + Q->psi - S->psi, R, iters);
        if (st == GF_OK || st == GF_ESINGULAR) return st;
    } else
        *iters = 0;
    /* (4.42) */
    st = gf__moc_interior_solve(k, P, Q, GF_R(0.5) * (P->p + Q->p), GF_R(0.5) * (P->psi + Q->psi), R, &it2);
    *iters += it2;
    return st;
}

/* ---------------------------------------------------------------------------------------------
   Boundary node (docs/design.md sec. 5; (4.34)-(4.39) in closed form)
   ------------------------------------------------------------------------------------------ */

/* The cone's hoop source at a boundary node R, H_R = e1 p_R. On the wall from psi_w:
   H = hk p sin psi_w / y_R. On the axis the symmetry limit H = hk p d psi/dy: g = sin psi / y is
   smooth and even in y (psi is odd), so its axis value at x_R is g(A) at the off-axis parent A
   (the axis value at x_A up to O(y_A^2)) moved to x_R with the axis slope dg/dx lagged from the
   two previous axis nodes B2, B: g_R = g_A + (g_B - g_B2)/(x_B - x_B2) (x_R - x_A), an O(h^2)
   error (O(h) at the march's first axis node, which has one). Only data from behind keeps the
   axis march stable: extrapolating g_A - g_B, or dp/dx of the axial equilibrium
   4 q d psi/dy = (1 - sin phi) dp/dx - X by a backward difference through p_R, grow
   (docs/conical.md). */
GF__PRIVATE gf_real gf__moc_boundary_hoop(const gf__moc_k *k, const gf__moc_region *rg,
                                          const gf__moc_wn *A, const gf__moc_wn *B,
                                          const gf__moc_wn *B2, gf_real xR, gf_real yR) {
    gf_real g = A->hs / (k->hk * A->p), dx;
    if (rg->wall) return k->hk * k->spsiw / yR;
    if (B && B2) {
        dx = B->x - B2->x;
        if (GF_FABS(dx) > GF_R(1e-12) * GF_FABS(B->x))
            g += (B->hs / (k->hk * B->p) - B2->hs / (k->hk * B2->p)) / dx * (xR - A->x);
    }
    return k->hk * g;
}

/* R on the boundary of angle theta_b with known psi_b, reached from the parent A along alpha
   (f_alpha = 1) or beta: chord direction c = (psi_A + psi_b)/2 -+ eps, s = (x_A sin theta_b -
   y_A cos theta_b)/sin(c - theta_b), and p_R from the linear relation (4.23) or (4.24). In a cone
   the relation gains (s/2)(H_A + H_R), H_R = e1 p_R (gf__moc_boundary_hoop; B, B2 the previous
   two axis nodes, NULL if none): still linear in p_R. */
GF__PRIVATE gf_status gf__moc_boundary_node(const gf__moc_k *k, const gf__moc_region *rg,
                                            const gf__moc_wn *A, const gf__moc_wn *B,
                                            const gf__moc_wn *B2, gf__moc_wn *R) {
    gf_real c = GF_R(0.5) * (A->psi + rg->psi_b) + (rg->f_alpha ? -k->eps : k->eps);
    gf_real cc = GF_COS(c), sc = GF_SIN(c);
    gf_real ctb = rg->wall ? k->ctw : GF_R(1.0), stb = rg->wall ? k->stw : GF_R(0.0);
    gf_real den = sc * ctb - cc * stb; /* sin(c - theta_b) */
    gf_real s, delta = rg->psi_b - A->psi, G, num, dd, e1 = GF_R(0.0);
    if (!(GF_FABS(den) > GF_R(1e-6))) return GF_ESINGULAR;
    s = (A->x * stb - A->y * ctb) / den;
    if (rg->f_alpha) { /* (4.39) with the averaged arc: along alpha */
        G = k->X * (sc * k->c2e + cc * k->s2e) - k->Y * (cc * k->c2e - sc * k->s2e);
        num = G * s + A->p * (k->cphi - k->sphi * delta);
        dd = k->cphi + k->sphi * delta;
    } else { /* (4.35): along beta */
        G = k->Y * (cc * k->c2e + sc * k->s2e) - k->X * (sc * k->c2e - cc * k->s2e);
        num = G * s + A->p * (k->cphi + k->sphi * delta);
        dd = k->cphi - k->sphi * delta;
    }
    R->x = A->x + s * cc;
    R->y = rg->wall ? A->y + s * sc : GF_R(0.0);
    if (k->axi) {
        if (rg->wall && !(R->y > GF_R(0.0))) return GF_EDOMAIN;
        e1 = gf__moc_boundary_hoop(k, rg, A, B, B2, R->x, R->y);
        num += GF_R(0.5) * s * A->hs;
        dd -= GF_R(0.5) * s * e1;
    }
    if (!(GF_FABS(dd) > GF_R(1e-6))) return GF_ESINGULAR;
    R->p = num / dd;
    R->psi = rg->psi_b;
    R->sf = s;
    R->so = GF_R(0.0);
    R->hs = k->axi ? e1 * R->p : GF_R(0.0);
    if (!GF_ISFINITE(R->x) || !GF_ISFINITE(R->y) || !GF_ISFINITE(R->p) || !GF_ISFINITE(R->hs))
        return GF_ENONFINITE;
    return GF_OK;
}

/* ---------------------------------------------------------------------------------------------
   Velocity (sec. 4.7; docs/design.md sec. 5)
   ------------------------------------------------------------------------------------------ */

/* The cone's velocity source v_y / (2y) at an off-axis node, = ca v_alpha + cb v_beta
   ((3.19): v_y = v_alpha sin(psi - eps) + v_beta sin(psi + eps)). With incompressibility
   d vx/dx + d vy/dy + vy/y = 0 for nu = 0, (3.30) and (3.31) (divided by cos phi) each gain
   + v_y/(2y): docs/conical.md. */
GF__PRIVATE void gf__moc_vel_source(const gf__moc_k *k, const gf__moc_wn *R, gf_real *ca,
                                    gf_real *cb) {
    /* sin psi from the node's hoop source hs = hk p sin psi / y (no libm call; |psi| < pi/2) */
    gf_real sp = R->hs * R->y / (k->hk * R->p), cp = GF_SQRT(GF_R(1.0) - sp * sp);
    *ca = GF_R(0.5) * (sp * k->ceps - cp * k->seps) / R->y; /* sin(psi - eps) / (2y) */
    *cb = GF_R(0.5) * (sp * k->ceps + cp * k->seps) / R->y; /* sin(psi + eps) / (2y) */
}

/* Interior node: (3.31) along P->R (alpha, arc s_a) and (3.30) along Q->R (beta, arc s_b).
   Second order: trapezoidal rule, own-family psi term as the chord difference, cross
   derivatives gb_* = d psi/ds_beta at P and R, ga_* = d psi/ds_alpha at Q and R.
   Thesis (4.59)-(4.62): the terms at R only, cross derivatives one-sided at R. */
GF__PRIVATE gf_status gf__moc_vel_interior(const gf__moc_k *k, const gf__moc_wn *P,
                                           const gf__moc_wn *Q, gf__moc_wn *R, gf_real s_a,
                                           gf_real s_b, gf_real gbP, gf_real gbR, gf_real gaQ,
                                           gf_real gaR) {
    gf_real dP = R->psi - P->psi, dQ = R->psi - Q->psi;
    gf_real A12, A21, b1, b2, det;
    if (k->vscheme == GF_MOC_VEL_THESIS) {
        gf_real d_a = k->c1 * dP + k->c2 * (s_b != GF_R(0.0) ? dQ / s_b : GF_R(0.0)) * s_a;
        gf_real d_b = k->c1 * dQ + k->c2 * (s_a != GF_R(0.0) ? dP / s_a : GF_R(0.0)) * s_b;
        A12 = -(k->m + d_a); /* (4.59) */
        b1 = P->va - k->m * P->vb;
        A21 = -(k->m - d_b); /* (4.60) */
        b2 = Q->vb - k->m * Q->va;
        (void)gbP; (void)gbR; (void)gaQ; (void)gaR;
    } else {
        A12 = -k->m - GF_R(0.5) * k->c1 * dP - GF_R(0.5) * k->c2 * s_a * gbR;
        b1 = P->va - k->m * P->vb + GF_R(0.5) * k->c1 * P->vb * dP + GF_R(0.5) * k->c2 * s_a * P->vb * gbP;
        A21 = -k->m + GF_R(0.5) * k->c1 * dQ + GF_R(0.5) * k->c2 * s_b * gaR;
        b2 = Q->vb - k->m * Q->va - GF_R(0.5) * k->c1 * Q->va * dQ - GF_R(0.5) * k->c2 * s_b * Q->va * gaQ;
    }
    if (k->axi) { /* the cone's source v_y/(2y), trapezoidal (thesis scheme: at R only) */
        gf_real A11, A22, ca, cb, w = k->vscheme == GF_MOC_VEL_THESIS ? GF_R(1.0) : GF_R(0.5);
        gf__moc_vel_source(k, R, &ca, &cb);
        A11 = GF_R(1.0) + w * s_a * ca;
        A12 += w * s_a * cb;
        A21 += w * s_b * ca;
        A22 = GF_R(1.0) + w * s_b * cb;
        if (w < GF_R(1.0)) {
            b1 -= GF_R(0.5) * s_a * P->vs;
            b2 -= GF_R(0.5) * s_b * Q->vs;
        }
        det = A11 * A22 - A12 * A21;
        if (!(GF_FABS(det) > GF_R(1e-12))) return GF_ESINGULAR;
        R->va = (b1 * A22 - A12 * b2) / det;
        R->vb = (A11 * b2 - A21 * b1) / det;
        R->vs = ca * R->va + cb * R->vb;
    } else {
        det = GF_R(1.0) - A12 * A21; /* (4.61), (4.62) */
        if (!(GF_FABS(det) > GF_R(1e-12))) return GF_ESINGULAR;
        R->va = (b1 - A12 * b2) / det;
        R->vb = (b2 - A21 * b1) / det;
    }
    if (!GF_ISFINITE(R->va) || !GF_ISFINITE(R->vb)) return GF_ENONFINITE;
    return GF_OK;
}

/* rho of docs/design.md sec. 5: psi constant along the boundary gives d psi/ds_beta = rho d
   psi/ds_alpha. */
GF__PRIVATE gf_real gf__moc_rho(const gf__moc_k *k, const gf__moc_region *rg) {
    gf_real tb = rg->wall ? k->theta_w : GF_R(0.0);
    return -GF_SIN(rg->psi_b + k->eps - tb) / GF_SIN(tb - rg->psi_b + k->eps);
}

/* Boundary node reached from A along the f-family: that family's velocity equation plus zero
   normal velocity (4.57)/(4.58): v_alpha sin(psi-eps-theta_b) + v_beta sin(psi+eps-theta_b) = 0.
   g_cross_A, g_cross_R: the cross derivative (along the other family) at A and R. */
GF__PRIVATE gf_status gf__moc_vel_boundary(const gf__moc_k *k, const gf__moc_region *rg,
                                           const gf__moc_wn *A, gf__moc_wn *R, gf_real s,
                                           gf_real g_cross_A, gf_real g_cross_R,
                                           gf_real vs_axis) {
    gf_real tb = rg->wall ? k->theta_w : GF_R(0.0);
    gf_real na = GF_SIN(rg->psi_b - k->eps - tb), nb = GF_SIN(rg->psi_b + k->eps - tb);
    gf_real d = R->psi - A->psi, a11, a12, r1, det;
    if (k->vscheme == GF_MOC_VEL_THESIS) {
        /* (4.64)/(4.65) and (4.63), cross derivative from the boundary relation */
        gf_real rho = gf__moc_rho(k, rg);
        if (rg->f_alpha) { /* (3.31): va - (m + c1 d + c2 rho d) vb = vaA - m vbA */
            a11 = GF_R(1.0);
            a12 = -(k->m + k->c1 * d + k->c2 * rho * d);
            r1 = A->va - k->m * A->vb;
        } else { /* (3.30): vb - (m - c1 d - c2 d/rho) va = vbA - m vaA */
            a12 = GF_R(1.0);
            a11 = -(k->m - k->c1 * d - k->c2 * d / rho);
            r1 = A->vb - k->m * A->va;
        }
    } else if (rg->f_alpha) {
        a11 = GF_R(1.0);
        a12 = -k->m - GF_R(0.5) * k->c1 * d - GF_R(0.5) * k->c2 * s * g_cross_R;
        r1 = A->va - k->m * A->vb + GF_R(0.5) * k->c1 * A->vb * d + GF_R(0.5) * k->c2 * s * A->vb * g_cross_A;
    } else {
        a12 = GF_R(1.0);
        a11 = -k->m + GF_R(0.5) * k->c1 * d + GF_R(0.5) * k->c2 * s * g_cross_R;
        r1 = A->vb - k->m * A->va - GF_R(0.5) * k->c1 * A->va * d - GF_R(0.5) * k->c2 * s * A->va * g_cross_A;
    }
    if (k->axi) { /* the source v_y/(2y): on the wall from R's state, on the axis vs_axis */
        gf_real w = k->vscheme == GF_MOC_VEL_THESIS ? GF_R(1.0) : GF_R(0.5), ca = GF_R(0.0), cb = GF_R(0.0);
        if (w < GF_R(1.0)) r1 -= GF_R(0.5) * s * A->vs;
        if (rg->wall) {
            gf__moc_vel_source(k, R, &ca, &cb);
            a11 += w * s * ca;
            a12 += w * s * cb;
        } else
            r1 -= w * s * vs_axis;
        det = a11 * nb - a12 * na;
        if (!(GF_FABS(det) > GF_R(1e-12))) return GF_ESINGULAR;
        R->va = r1 * nb / det;
        R->vb = -r1 * na / det;
        R->vs = rg->wall ? ca * R->va + cb * R->vb : vs_axis;
    } else {
        det = a11 * nb - a12 * na;
        if (!(GF_FABS(det) > GF_R(1e-12))) return GF_ESINGULAR;
        R->va = r1 * nb / det;
        R->vb = -r1 * na / det;
    }
    if (!GF_ISFINITE(R->va) || !GF_ISFINITE(R->vb)) return GF_ENONFINITE;
    return GF_OK;
}

/* The cone's axis velocity source, the symmetry limit of v_y/(2y) (= (d v_y/dy)/2, smooth and
   even in y): from the off-axis parent A with the axis slope lagged from the two previous axis
   nodes B2, B (as gf__moc_boundary_hoop does for the stress). */
GF__PRIVATE gf_real gf__moc_vel_axis_source(const gf__moc_wn *A, const gf__moc_wn *B,
                                            const gf__moc_wn *B2, gf_real xR, int corner) {
    gf_real v = A->vs, dx;
    if (B && B2) {
        dx = B->x - B2->x;
        if (corner) A = B, v = B->vs;
        if (GF_FABS(dx) > GF_R(1e-12) * GF_FABS(B->x)) v += (B->vs - B2->vs) / dx * (xR - A->x);
    }
    return v;
}

/* ---------------------------------------------------------------------------------------------
   Region march
   ------------------------------------------------------------------------------------------ */

/* offset of row j in the region grid (rows of n+1, n, ..., 1 nodes) */
GF__PRIVATE size_t gf__moc_off(int n, int j) {
    return (size_t)j * (size_t)(n + 1) - (size_t)j * (size_t)(j - 1) / 2;
}
#define GF__MOC_W(run, j, kk) ((run)->grid ? &(run)->w[gf__moc_off((run)->n, (j)) + (size_t)(kk)] : &(run)->w[(kk)])

GF__PRIVATE gf_status gf__moc_fail(gf__moc_run *run, gf_status st, int region, int j, int kk,
                                   const char *what) {
    run->fail_region = region;
    run->fail_row = j;
    run->fail_node = kk;
    gf__why(run->why, "%s at region %d, row %d, node %d: %s", what, region, j, kk,
            gf_status_string(st));
    return st;
}

GF__PRIVATE gf_moc_node gf__moc_out(const gf__moc_wn *w) {
    gf_moc_node o;
    o.x = w->x;
    o.y = w->y;
    o.p = w->p;
    o.psi = w->psi;
    o.v_alpha = w->va;
    o.v_beta = w->vb;
    return o;
}

/* exact h(theta) of (4.72) from the table (cubic Hermite; h' = -2 h sin 2psi_bar/(cos 2psi_bar + sin phi)) */
GF__PRIVATE gf_real gf__moc_hdash(const gf__moc_run *run, gf_real th, gf_real h) {
    gf_real pb = GF_R(0.0);
    (void)gf_rsf_eval(run->rsf, th, &pb, NULL);
    return (run->k->axi ? GF_R(-3.0) : GF_R(-2.0)) * h * GF_SIN(GF_R(2.0) * pb) /
           (GF_COS(GF_R(2.0) * pb) + run->k->sphi); /* cone: -3 (v_r = h/r^2) */
}
GF__PRIVATE gf_real gf__moc_hexact(const gf__moc_run *run, gf_real th) {
    gf_real dt = run->k->theta_w / (gf_real)GF__MOC_HTAB, u, t, h0, h1, d0, d1;
    int i = (int)(th / dt);
    if (i < 0) i = 0;
    if (i > GF__MOC_HTAB - 1) i = GF__MOC_HTAB - 1;
    u = th - (gf_real)i * dt;
    t = u / dt;
    h0 = run->htab[i];
    h1 = run->htab[i + 1];
    d0 = gf__moc_hdash(run, (gf_real)i * dt, h0) * dt;
    d1 = gf__moc_hdash(run, (gf_real)(i + 1) * dt, h1) * dt;
    return h0 * (GF_R(1.0) + t * t * (GF_R(2.0) * t - GF_R(3.0))) + d0 * t * (GF_R(1.0) - t) * (GF_R(1.0) - t) +
           h1 * t * t * (GF_R(3.0) - GF_R(2.0) * t) + d1 * t * t * (t - GF_R(1.0));
}

/* compare one node with the radial field */
GF__PRIVATE void gf__moc_track_stress(gf__moc_run *run, const gf__moc_wn *w) {
    gf_real r = GF_SQRT(w->x * w->x + w->y * w->y), th = GF_ATAN2(w->y, w->x);
    gf_real pb = GF_R(0.0), ga = GF_R(0.0), pe, e;
    if (th < GF_R(0.0)) th = GF_R(0.0);
    if (th > run->k->theta_w) th = run->k->theta_w;
    (void)gf_rsf_eval(run->rsf, th, &pb, &ga);
    pe = r * run->rho_g * ga / run->k->sphi; /* (4.56) */
    e = GF_FABS(w->p - pe) / pe;
    if (e > run->err_p) run->err_p = e;
    e = GF_FABS(w->psi - (pb + th));
    if (e > run->err_psi) run->err_psi = e;
}

GF__PRIVATE void gf__moc_vxy(const gf__moc_k *k, gf_real psi, gf_real va, gf_real vb, gf_real *vx,
                             gf_real *vy) {
    gf_real ta = psi - k->eps, tb = psi + k->eps; /* (3.18), (3.19) */
    *vx = va * GF_COS(ta) + vb * GF_COS(tb);
    *vy = va * GF_SIN(ta) + vb * GF_SIN(tb);
}

GF__PRIVATE void gf__moc_track_velocity(gf__moc_run *run, const gf__moc_wn *w) {
    gf_real r = GF_SQRT(w->x * w->x + w->y * w->y), th = GF_ATAN2(w->y, w->x);
    gf_real vx, vy, vr, ex, ey, e;
    if (th < GF_R(0.0)) th = GF_R(0.0);
    if (th > run->k->theta_w) th = run->k->theta_w;
    vr = gf__moc_hexact(run, th) / r;
    if (run->k->axi) vr /= r; /* the cone's v_r = h/r^2 */
    ex = vr * GF_COS(th);
    ey = vr * GF_SIN(th);
    gf__moc_vxy(run->k, w->psi, w->va, w->vb, &vx, &vy);
    e = GF_SQRT((vx - ex) * (vx - ex) + (vy - ey) * (vy - ey)) / GF_FABS(vr);
    if (e > run->err_v) run->err_v = e;
}

/* inside the hopper (with a rounding allowance) and p > 0 */
GF__PRIVATE int gf__moc_inside(const gf__moc_k *k, const gf__moc_wn *w) {
    gf_real r = GF_SQRT(w->x * w->x + w->y * w->y), tol = GF_R(1e-9) * r;
    if (!(w->x > GF_R(0.0)) || !(w->p > GF_R(0.0))) return 0;
    if (w->y < -tol) return 0;
    if (w->y * k->ctw - w->x * k->stw > tol) return 0;
    return 1;
}

/* the velocity history of the cone's axis nodes (the velocity pass runs after the stress) */
GF__PRIVATE void gf__moc_vel_history(gf__moc_run *run, const gf__moc_wn *w) {
    run->axv[0] = run->axv[1];
    run->axv[1] = *w;
    if (run->nav < 2) run->nav++;
}

/* the axis history of the cone's axis nodes */
GF__PRIVATE void gf__moc_axis_history(gf__moc_run *run, const gf__moc_wn *w) {
    run->axh[0] = run->axh[1];
    run->axh[1] = *w;
    if (run->nax < 2) run->nax++;
}

GF__PRIVATE void gf__moc_record_boundary(gf__moc_run *run, const gf__moc_region *rg,
                                         const gf__moc_wn *w) {
    if (rg->wall) {
        if (run->wall) run->wall[run->n_wall] = gf__moc_out(w);
        run->n_wall++;
    } else {
        if (run->axis) run->axis[run->n_axis] = gf__moc_out(w);
        run->n_axis++;
    }
}

/* signed arc from A to B along the chord of the family at +-eps (averaged psi): the projection
   used for the chords of a refined march's nested nodes */
GF__PRIVATE gf_real gf__moc_chord(const gf__moc_k *k, const gf__moc_wn *A, const gf__moc_wn *B, int alpha) {
    gf_real c = GF_R(0.5) * (A->psi + B->psi) + (alpha ? -k->eps : k->eps);
    return (B->x - A->x) * GF_COS(c) + (B->y - A->y) * GF_SIN(c);
}

/* A refined march (front mode, n_f = K n) hands its row J = K jc to the run it refines: nodes
   (jc, kc) = (K jc, K kc), the same points in the limit (nesting), with the chords to their
   nested parents (projections on the averaged chord directions, second order like the arcs) and
   the boundary node's profile entry. */
GF__PRIVATE void gf__moc_nest_row(gf__moc_run *fine, const gf__moc_region *rg, int jc) {
    gf__moc_run *c = fine->nest;
    int K = fine->nest_k, kc;
    for (kc = 0; c->grid && kc <= c->n - jc; kc++) {
        gf__moc_wn *o = GF__MOC_W(c, jc, kc);
        const gf__moc_wn *f = &fine->w[(size_t)K * (size_t)kc];
        memset(o, 0, sizeof *o);
        o->x = f->x;
        o->y = f->y;
        o->p = f->p;
        o->psi = f->psi;
        o->sf = gf__moc_chord(c->k, GF__MOC_W(c, jc - 1, kc + 1), o, rg->f_alpha);
        if (kc) o->so = gf__moc_chord(c->k, GF__MOC_W(c, jc, kc - 1), o, !rg->f_alpha);
    }
    {
        gf__moc_wn b = fine->w[0];
        gf__moc_record_boundary(c, rg, c->grid ? GF__MOC_W(c, jc, 0) : &b);
    }
}

/* The stress march of one region (sec. 4.6, Figs 4.6/4.7): rows j = 1..n, the boundary node
   (j, 0) first, then (j, k) from (j-1, k+1) along f and (j, k-1) along the other family.
   Works in place on the front or on the region grid (same accessor). */
GF__PRIVATE gf_status gf__moc_region_stress(gf__moc_run *run, const gf__moc_region *rg) {
    const gf__moc_k *k = run->k;
    int n = run->n, j, kk, it;
    gf_status st;
    /* orientation: every chord along a row runs the way the initial curve runs, every f-chord
       the way the first boundary chord runs; a chord turning back means the characteristics of
       one family cross (overlapping fields: a stress discontinuity, sec. 4.8) */
    gf_real so_sign = GF__MOC_W(run, 0, 1)->so, sf_sign = GF_R(0.0);
    for (j = 1; j <= n; j++) {
        gf__moc_wn R;
        memset(&R, 0, sizeof R);
        st = gf__moc_boundary_node(k, rg, GF__MOC_W(run, j - 1, 1), rg->wall ? NULL : &run->axh[1],
                                   rg->wall || run->nax < 2 ? NULL : &run->axh[0], &R);
        if (j == 1) sf_sign = R.sf;
        if (st == GF_OK && !(R.sf * sf_sign > GF_R(0.0))) st = GF_EMESH;
        if (st == GF_OK && !(R.p > GF_R(0.0))) st = GF_EDOMAIN;
        if (st == GF_OK && !(R.x > GF_R(0.0))) st = GF_EDOMAIN;
        if (st != GF_OK) return gf__moc_fail(run, st, rg->index, j, 0, rg->wall ? "wall node" : "axis node");
        *GF__MOC_W(run, j, 0) = R;
        if (!rg->wall) gf__moc_axis_history(run, &R);
        gf__moc_record_boundary(run, rg, &R);
        if (run->track) gf__moc_track_stress(run, &R);
        for (kk = 1; kk <= n - j; kk++) {
            const gf__moc_wn *Fp = GF__MOC_W(run, j - 1, kk + 1), *Op = GF__MOC_W(run, j, kk - 1);
            const gf__moc_wn *S = GF__MOC_W(run, j - 1, kk); /* front: the slot R replaces */
            memset(&R, 0, sizeof R);
            if (rg->f_alpha) {
                st = gf__moc_interior_node(k, Fp, Op, S, &R, &it);
            } else {
                st = gf__moc_interior_node(k, Op, Fp, S, &R, &it);
                if (st == GF_OK) { /* R.sf holds s_alpha (from Op), R.so s_beta (from Fp) */
                    gf_real t = R.sf;
                    R.sf = R.so;
                    R.so = t;
                }
            }
            run->iterations += it;
            run->interior++;
            if (it > run->max_node_iter) run->max_node_iter = it;
            if (st == GF_OK && !gf__moc_inside(k, &R)) st = GF_EDOMAIN;
            if (st == GF_OK && !(R.so * so_sign > GF_R(0.0) && R.sf * sf_sign > GF_R(0.0))) st = GF_EMESH;
            if (st != GF_OK)
                return gf__moc_fail(run, st, rg->index, j, kk,
                                    st == GF_EMESH ? "characteristics cross (a stress discontinuity?)" : "interior node");
            *GF__MOC_W(run, j, kk) = R;
            if (run->track) gf__moc_track_stress(run, &R);
        }
        run->nodes += (size_t)(n - j + 1);
        if (run->nest && j % run->nest_k == 0) gf__moc_nest_row(run, rg, j / run->nest_k);
    }
    return GF_OK;
}

/* 3-point derivative at point i (0, 1 or 2) of a quadratic through (s0,f0), (s1,f1), (s2,f2),
   written with differences of f (the weights sum to zero): psi itself is O(1) while the
   differences are O(h), so this keeps the rounding at eps |f'| instead of eps |f|/h. */
GF__PRIVATE gf_real gf__moc_d3(gf_real s0, gf_real s1, gf_real s2, gf_real f0, gf_real f1,
                               gf_real f2, int i) {
    gf_real h1 = s1 - s0, h2 = s2 - s1;
    if (i == 0) return (h1 + h2) / (h1 * h2) * (f1 - f0) - h1 / (h2 * (h1 + h2)) * (f2 - f0);
    if (i == 1) return -h2 / (h1 * (h1 + h2)) * (f0 - f1) + h1 / (h2 * (h1 + h2)) * (f2 - f1);
    return h2 / (h1 * (h1 + h2)) * (f0 - f2) - (h1 + h2) / (h1 * h2) * (f1 - f2);
}

/* derivatives along a line of m nodes: values f, cumulative arc s -> d */
GF__PRIVATE void gf__moc_line_deriv(int m, const gf_real *s, const gf_real *f, gf_real *d) {
    int i;
    if (m < 3) return;
    d[0] = gf__moc_d3(s[0], s[1], s[2], f[0], f[1], f[2], 0);
    for (i = 1; i < m - 1; i++) d[i] = gf__moc_d3(s[i - 1], s[i], s[i + 1], f[i - 1], f[i], f[i + 1], 1);
    d[m - 1] = gf__moc_d3(s[m - 3], s[m - 2], s[m - 1], f[m - 3], f[m - 2], f[m - 1], 2);
}

/* The cross derivatives of psi of one region grid for the second-order velocity scheme:
   go along rows (the other family, rows 0..n), gf along the f-lines (j + k = const) using rows
   >= 1 only: never difference across the region's initial curve (docs/design.md sec. 5). Lines with
   fewer than 3 points use the boundary relation and a 2-point quadratic. */
GF__PRIVATE void gf__moc_region_derivs(gf__moc_run *run, const gf__moc_region *rg) {
    int n = run->n, j, kk, m, i;
    gf_real *s = run->tmp, *f = run->tmp + (n + 1), *d = run->tmp + 2 * (n + 1);
    gf_real rho = gf__moc_rho(run->k, rg);
    /* ratio g_f / g_o at a boundary node: rho = g_beta/g_alpha */
    gf_real o_over_f = rg->f_alpha ? rho : GF_R(1.0) / rho;
    for (j = 0; j <= n; j++)
        for (kk = 0; kk <= n - j; kk++) GF__MOC_W(run, j, kk)->have = 0;
    /* rows */
    for (j = 0; j <= n; j++) {
        int mm = n - j + 1;
        if (mm < 3) continue;
        s[0] = GF_R(0.0);
        for (kk = 0; kk < mm; kk++) {
            gf__moc_wn *w = GF__MOC_W(run, j, kk);
            if (kk) s[kk] = s[kk - 1] + w->so;
            f[kk] = w->psi;
        }
        gf__moc_line_deriv(mm, s, f, d);
        for (kk = 0; kk < mm; kk++) {
            gf__moc_wn *w = GF__MOC_W(run, j, kk);
            w->go = d[kk];
            w->have |= 1;
        }
    }
    /* f-lines m = j + k, rows 1..m (node (j, m-j)) */
    for (m = 1; m <= n; m++) {
        if (m < 3) continue;
        s[0] = GF_R(0.0);
        for (i = 0; i < m; i++) {
            gf__moc_wn *w = GF__MOC_W(run, i + 1, m - i - 1);
            if (i) s[i] = s[i - 1] + w->sf;
            f[i] = w->psi;
        }
        gf__moc_line_deriv(m, s, f, d);
        for (i = 0; i < m; i++) {
            gf__moc_wn *w = GF__MOC_W(run, i + 1, m - i - 1);
            w->gf = d[i];
            w->have |= 2;
        }
    }
    /* boundary nodes: fill the missing one from the relation; small-N fallbacks */
    for (j = 1; j <= n; j++) {
        gf__moc_wn *w = GF__MOC_W(run, j, 0);
        if ((w->have & 1) && !(w->have & 2)) {
            w->gf = w->go / o_over_f;
            w->have |= 2;
        } else if ((w->have & 2) && !(w->have & 1)) {
            w->go = w->gf * o_over_f;
            w->have |= 1;
        } else if (!(w->have & 3)) { /* N < 4 corners: first-order chord differences */
            gf__moc_wn *A = GF__MOC_W(run, j - 1, 1);
            w->gf = w->sf != GF_R(0.0) ? (w->psi - A->psi) / w->sf : GF_R(0.0);
            w->go = w->gf * o_over_f;
            w->have |= 3;
        }
    }
    /* two-point rows (j = n-1): node (n-1, 1) from the boundary node's derivative */
    for (j = 1; j <= n; j++) {
        if (n - j + 1 == 2) {
            gf__moc_wn *w0 = GF__MOC_W(run, j, 0), *w1 = GF__MOC_W(run, j, 1);
            w1->go = w1->so != GF_R(0.0) ? GF_R(2.0) * (w1->psi - w0->psi) / w1->so - w0->go : w0->go;
            w1->have |= 1;
        }
    }
    if (n + 1 == 2) { /* n = 1: the initial row has two points */
        gf__moc_wn *w0 = GF__MOC_W(run, 0, 0), *w1 = GF__MOC_W(run, 0, 1);
        w0->go = w1->go = w1->so != GF_R(0.0) ? (w1->psi - w0->psi) / w1->so : GF_R(0.0);
        w0->have |= 1;
        w1->have |= 1;
    }
    /* two-point f-line m = 2: node (1, 1) from the boundary node (2, 0) */
    if (n >= 2) {
        gf__moc_wn *w0 = GF__MOC_W(run, 2, 0), *w1 = GF__MOC_W(run, 1, 1);
        /* arc from (1,1) to (2,0) is (2,0).sf; from the boundary node back: -sf */
        if (!(w1->have & 2)) {
            w1->gf = w0->sf != GF_R(0.0) ? GF_R(2.0) * (w1->psi - w0->psi) / (-w0->sf) - w0->gf : w0->gf;
            w1->have |= 2;
        }
    }
}

/* The velocity of one region grid (rows 1..n, march order). */
GF__PRIVATE gf_status gf__moc_region_velocity(gf__moc_run *run, const gf__moc_region *rg) {
    const gf__moc_k *k = run->k;
    int n = run->n, j, kk;
    gf_status st;
    if (k->vscheme != GF_MOC_VEL_THESIS) gf__moc_region_derivs(run, rg);
    for (j = 1; j <= n; j++) {
        gf__moc_wn *R = GF__MOC_W(run, j, 0), *A = GF__MOC_W(run, j - 1, 1);
        gf_real tb = rg->wall ? k->theta_w : GF_R(0.0), vn, vx, vy;
        gf_real vsx = GF_R(0.0);
        if (k->axi && !rg->wall)
            vsx = gf__moc_vel_axis_source(A, run->nav ? &run->axv[1] : NULL,
                                          run->nav > 1 ? &run->axv[0] : NULL, R->x, j <= 2);
        st = gf__moc_vel_boundary(k, rg, A, R, R->sf, A->go, R->go, vsx);
        if (st == GF_OK && k->axi && !rg->wall) gf__moc_vel_history(run, R);
        if (st != GF_OK) return gf__moc_fail(run, st, rg->index, j, 0, "boundary velocity");
        gf__moc_vxy(k, R->psi, R->va, R->vb, &vx, &vy);
        vn = GF_FABS(vy * GF_COS(tb) - vx * GF_SIN(tb)) / gf__moc_max(GF_SQRT(vx * vx + vy * vy), GF_REAL_EPSILON); /* (4.57) */
        if (vn > run->max_vn) run->max_vn = vn;
        if (run->track) gf__moc_track_velocity(run, R);
        for (kk = 1; kk <= n - j; kk++) {
            gf__moc_wn *Fp = GF__MOC_W(run, j - 1, kk + 1), *Op = GF__MOC_W(run, j, kk - 1);
            R = GF__MOC_W(run, j, kk);
            if (rg->f_alpha) /* P = Fp (alpha), Q = Op (beta): d/ds_beta = go, d/ds_alpha = gf */
                st = gf__moc_vel_interior(k, Fp, Op, R, R->sf, R->so, Fp->go, R->go, Op->gf, R->gf);
            else /* P = Op, Q = Fp: d/ds_beta = gf, d/ds_alpha = go */
                st = gf__moc_vel_interior(k, Op, Fp, R, R->so, R->sf, Op->gf, R->gf, Fp->go, R->go);
            if (st != GF_OK) return gf__moc_fail(run, st, rg->index, j, kk, "interior velocity");
            if (run->track) gf__moc_track_velocity(run, R);
        }
    }
    return GF_OK;
}

/* The far side (k, n-k) becomes the next initial curve u'_k, boundary end first; its chords
   along itself are the f-chords of this region. */
GF__PRIVATE void gf__moc_next_initial(gf__moc_run *run) {
    int n = run->n, kk;
    if (run->grid) {
        gf__moc_wn first = *GF__MOC_W(run, 0, n);
        for (kk = 1; kk <= n; kk++) {
            run->w[kk] = *GF__MOC_W(run, kk, n - kk);
            run->w[kk].so = run->w[kk].sf;
        }
        run->w[0] = first;
    } else { /* front: w[m] = (n-m, m); u'_k = w[n-k] */
        for (kk = 0; kk < (n + 1) / 2; kk++) {
            gf__moc_wn t = run->w[kk];
            run->w[kk] = run->w[n - kk];
            run->w[n - kk] = t;
        }
        for (kk = 1; kk <= n; kk++) run->w[kk].so = run->w[kk].sf;
    }
    run->w[0].so = GF_R(0.0);
}

GF__PRIVATE void gf__moc_region_desc(const gf__moc_run *run, int r, gf__moc_region *rg) {
    int first_wall = run->start == GF_MOC_START_TOP; /* down: wall, axis, ...; up: axis, wall */
    rg->index = r;
    rg->wall = (r % 2 == 0) ? first_wall : !first_wall;
    rg->f_alpha = (r % 2 == 0); /* first region of either start reaches its boundary along alpha */
    rg->theta_b = rg->wall ? run->k->theta_w : GF_R(0.0);
    rg->psi_b = rg->wall ? run->k->psi_w : GF_R(0.0);
}

/* The whole march from the initial curve already in w[0..n] (u_0 on the first region's boundary,
   so of each node set). With run->nest, run is a refined march (front) whose nested nodes are
   the outputs of run->nest (its initial curve in its w[0..n] too): the stress is marched on the
   fine nodes, the profiles, the mesh and the velocity belong to the nested run. */
GF__PRIVATE gf_status gf__moc_march(gf__moc_run *run) {
    gf__moc_run *out = run->nest ? run->nest : run;
    int n = out->n, r, kk;
    gf_status st;
    gf__moc_region rg;
    /* the initial curve: both ends are profile nodes, all are nodes */
    gf__moc_region_desc(run, 0, &rg);
    {
        gf__moc_region other = rg;
        other.wall = !rg.wall;
        gf__moc_record_boundary(out, rg.wall ? &rg : &other, out->w + (rg.wall ? 0 : n));
        gf__moc_record_boundary(out, rg.wall ? &other : &rg, out->w + (rg.wall ? n : 0));
    }
    run->nodes = (size_t)(run->n + 1);
    run->nax = run->nav = out->nax = out->nav = 0;
    gf__moc_axis_history(run, run->w + (rg.wall ? run->n : 0));
    gf__moc_vel_history(out, out->w + (rg.wall ? n : 0));
    for (kk = 0; kk <= n; kk++) {
        if (out->mesh) out->mesh[kk] = gf__moc_out(&out->w[kk]);
        if (out->track) {
            gf__moc_track_stress(out, &out->w[kk]);
            if (out->velocity) gf__moc_track_velocity(out, &out->w[kk]);
        }
    }
    out->n_mesh = (size_t)(n + 1);
    for (r = 0; r < run->regions; r++) {
        gf__moc_region_desc(run, r, &rg);
        st = gf__moc_region_stress(run, &rg);
        if (st != GF_OK) return st;
        if (out->velocity) {
            st = gf__moc_region_velocity(out, &rg);
            if (st != GF_OK) return st;
            /* the profiles recorded during the stress march lack the velocity: refresh */
            for (kk = 1; kk <= n; kk++) {
                gf_moc_node *o = rg.wall ? (out->wall ? &out->wall[out->n_wall - n + kk - 1] : NULL)
                                         : (out->axis ? &out->axis[out->n_axis - n + kk - 1] : NULL);
                if (o) *o = gf__moc_out(GF__MOC_W(out, kk, 0));
            }
        }
        if (out->mesh) {
            size_t i, cnt = (size_t)n * (size_t)(n + 1) / 2;
            for (i = 0; i < cnt; i++) out->mesh[out->n_mesh + i] = gf__moc_out(&out->w[(size_t)(n + 1) + i]);
            out->n_mesh += cnt;
        }
        gf__moc_next_initial(run);
        if (out != run) gf__moc_next_initial(out);
    }
    return GF_OK;
}

/* ---------------------------------------------------------------------------------------------
   Scene validation, geometry, memory
   ------------------------------------------------------------------------------------------ */

GF__PRIVATE int gf__moc_bad(gf_real v) { return !GF_ISFINITE(v); }

/* The numerics with the march's defaults in ONE place (cfg NULL: every default; a zero n
   becomes n0: 80 for the march, 40 for the tracked scenes). */
GF__PRIVATE gf_moc_config gf__moc_resolve(const gf_moc_config *cfg, int n0) {
    gf_moc_config c, *s = &c;
    if (cfg) c = *cfg;
    else memset(&c, 0, sizeof c);
    if (s->n == 0) s->n = n0;
    if (s->outputs == 0) s->outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS;
    if (s->max_iter == 0) s->max_iter = 50;
    if (s->tol == GF_R(0.0)) s->tol = GF__MOC_TOL;
    if (s->panels == 0) s->panels = 8;
    if (s->max_nodes == 0) s->max_nodes = GF__MOC_MAX_NODES;
    return c;
}

GF__PRIVATE gf_status gf__moc_validate(const gf_moc_params *par, const gf_moc_config *cfg, char *why) {
    int user = cfg->init_x || cfg->init_y || cfg->init_p || cfg->init_psi;
    if (gf__moc_bad(par->theta_w) || !(par->theta_w > GF_R(0.0)) || !(par->theta_w < GF_PI / GF_R(2.0))) {
        gf__why(why, "theta_w = %g rad must be in (0, pi/2)", (double)par->theta_w);
        return GF_EINVAL;
    }
    if (gf__moc_bad(par->phi) || !(par->phi > GF_R(0.0)) || !(par->phi < GF_PI / GF_R(2.0))) {
        gf__why(why, "phi = %g rad must be in (0, pi/2)", (double)par->phi);
        return GF_EINVAL;
    }
    if (gf__moc_bad(par->phi_w) || par->phi_w < GF_R(0.0)) {
        gf__why(why, "phi_w = %g rad must be >= 0 and finite", (double)par->phi_w);
        return GF_EINVAL;
    }
    if (par->phi_w > par->phi) {
        gf__why(why, "phi_w = %g > phi = %g: the wall condition (2.25) has no solution",
                (double)par->phi_w, (double)par->phi);
        return GF_ENOSOLUTION;
    }
    if (gf__moc_bad(par->rho) || !(par->rho > GF_R(0.0)) || gf__moc_bad(par->g) || !(par->g > GF_R(0.0))) {
        gf__why(why, "rho = %g and g = %g must be > 0 and finite", (double)par->rho, (double)par->g);
        return GF_EINVAL;
    }
    if (gf__moc_bad(par->nu) || par->nu < GF_R(0.0) || par->nu > par->phi) {
        gf__why(why, "nu = %g rad must be in [0, phi]", (double)par->nu);
        return GF_EINVAL;
    }
    if (par->geometry != GF_GEOMETRY_PLANE && par->geometry != GF_GEOMETRY_AXISYMMETRIC) {
        gf__why(why, "geometry = %d is neither GF_GEOMETRY_PLANE (0) nor _AXISYMMETRIC (1)",
                (int)par->geometry);
        return GF_EINVAL;
    }
    if (par->geometry == GF_GEOMETRY_AXISYMMETRIC && (cfg->outputs & GF_MOC_OUT_VELOCITY) &&
        par->nu != GF_R(0.0)) {
        gf__why(why, "nu = %g: the cone's velocity equations are those of nu = 0 (the split of "
                     "dilatancy into in-plane and hoop rates is not fixed)", (double)par->nu);
        return GF_EUNSUPPORTED;
    }
    if (cfg->n < 1 || cfg->n > 1000000) {
        gf__why(why, "n = %d must be in [1, 1000000]", cfg->n);
        return GF_EINVAL;
    }
    if (cfg->start != GF_MOC_START_TOP && cfg->start != GF_MOC_START_OUTLET) {
        gf__why(why, "start = %d is not a gf_moc_start", cfg->start);
        return GF_EINVAL;
    }
    if (cfg->solver != GF_MOC_NEWTON && cfg->solver != GF_MOC_FIXED_POINT) {
        gf__why(why, "solver = %d is not a gf_moc_solver", cfg->solver);
        return GF_EINVAL;
    }
    if (cfg->velocity_scheme != GF_MOC_VEL_SECOND && cfg->velocity_scheme != GF_MOC_VEL_THESIS) {
        gf__why(why, "velocity_scheme = %d is not a gf_moc_velocity_scheme", cfg->velocity_scheme);
        return GF_EINVAL;
    }
    if (cfg->outputs > 31u) {
        gf__why(why, "outputs = %u has unknown flags", cfg->outputs);
        return GF_EINVAL;
    }
    if (cfg->regions < 0 || cfg->regions > 100000) {
        gf__why(why, "regions = %d must be in [0, 100000]", cfg->regions);
        return GF_EINVAL;
    }
    if (cfg->max_iter < 1 || cfg->max_iter > 100000) {
        gf__why(why, "max_iter = %d must be in [1, 100000]", cfg->max_iter);
        return GF_EINVAL;
    }
    if (gf__moc_bad(cfg->tol) || !(cfg->tol > GF_R(0.0)) || cfg->tol > GF_R(1e-2)) {
        gf__why(why, "tol = %g must be in (0, 1e-2]", (double)cfg->tol);
        return GF_EINVAL;
    }
    if (cfg->panels < 2 || cfg->panels % 2 || cfg->panels > 4096) {
        gf__why(why, "panels = %d must be even, in [2, 4096]", cfg->panels);
        return GF_EINVAL;
    }
    if (cfg->richardson && cfg->n > 500000) {
        gf__why(why, "n = %d too large for richardson (2n runs)", cfg->n);
        return GF_EINVAL;
    }
    if (user) {
        if (!cfg->init_x || !cfg->init_y || !cfg->init_p || !cfg->init_psi) {
            gf__why(why, "a caller-supplied initial curve needs init_x, init_y, init_p and init_psi");
            return GF_EINVAL;
        }
        if ((cfg->outputs & GF_MOC_OUT_VELOCITY) && (!cfg->init_va || !cfg->init_vb)) {
            gf__why(why, "velocity from a caller-supplied curve needs init_va and init_vb");
            return GF_EINVAL;
        }
        if (cfg->regions == 0) {
            gf__why(why, "regions must be given (> 0) with a caller-supplied initial curve");
            return GF_EINVAL;
        }
        if (cfg->richardson) {
            gf__why(why, "richardson needs the radial-field initial curve (2n points)");
            return GF_EINVAL;
        }
    } else {
        if (gf__moc_bad(par->r_top) || !(par->r_top > GF_R(0.0))) {
            gf__why(why, "r_top = %g must be > 0", (double)par->r_top);
            return GF_EINVAL;
        }
        if (cfg->regions == 0 && (gf__moc_bad(par->r_out) || !(par->r_out > GF_R(0.0)) || !(par->r_out < par->r_top))) {
            gf__why(why, "r_out = %g must be in (0, r_top = %g)", (double)par->r_out, (double)par->r_top);
            return GF_EINVAL;
        }
        if ((cfg->outputs & GF_MOC_OUT_VELOCITY) && par->nu != GF_R(0.0)) {
            gf__why(why, "nu = %g: the radial velocity (4.72) is exact for nu = 0 only; supply "
                         "init_va/init_vb on a caller curve", (double)par->nu);
            return GF_EUNSUPPORTED;
        }
    }
    return GF_OK;
}

/* ln lambda: Int_0^theta_w [cot(psi_bar - eps) - cot(psi_bar + eps)] d theta (from (4.54)),
   composite Simpson on the dense output. */
GF__PRIVATE gf_status gf__moc_pair_ratio(const gf_rsf *rsf, gf_real phi, gf_real *ln_lambda) {
    int i, np = 256;
    gf_real eps = GF_PI / GF_R(4.0) + phi / GF_R(2.0), h = rsf->par.theta_w / (gf_real)np, sum = GF_R(0.0);
    for (i = 0; i <= np; i++) {
        gf_real pb = GF_R(0.0), v, w = (i == 0 || i == np) ? GF_R(1.0) : (i % 2 ? GF_R(4.0) : GF_R(2.0));
        gf_status st = gf_rsf_eval(rsf, h * (gf_real)i, &pb, NULL);
        if (st != GF_OK) return st;
        v = GF_R(1.0) / GF_TAN(pb - eps) - GF_R(1.0) / GF_TAN(pb + eps);
        sum += w * v;
    }
    *ln_lambda = sum * h / GF_R(3.0);
    if (!GF_ISFINITE(*ln_lambda)) return GF_ENONFINITE;
    return GF_OK;
}

GF__PRIVATE gf_rsf_params gf__moc_rsf_params(const gf_moc_params *s) {
    gf_rsf_params p = gf_rsf_params_defaults();
    p.theta_w = s->theta_w;
    p.phi = s->phi;
    p.phi_w = s->phi_w;
    p.geometry = s->geometry;
    return p;
}

/* number of regions from the coarse radial field (fixed RK4, stack memory) */
GF__PRIVATE gf_status gf__moc_count_regions(const gf_moc_params *par, const gf_moc_config *cfg, int *regions,
                                            char *why) {
    gf_real buf[5 * (GF__MOC_COARSE_STEPS + 8) + 16];
    gf_rsf rsf;
    gf_rsf_config rc;
    gf_rsf_params rp = gf__moc_rsf_params(par);
    size_t bytes = 0;
    gf_real lnl = GF_R(0.0), x;
    gf_status st;
    long M;
    if (cfg->regions > 0) {
        *regions = cfg->regions;
        return GF_OK;
    }
    memset(&rc, 0, sizeof rc);
    rc.method = GF_RSF_RK4;
    rc.steps = GF__MOC_COARSE_STEPS;
    memset(&rsf, 0, sizeof rsf);
    st = gf_rsf_workspace_size(&rp, &rc, &bytes, rsf.why);
    if (st == GF_OK && bytes > sizeof buf) st = GF_ETOOSMALL;
    if (st == GF_OK) st = gf_rsf_init(&rp, &rc, buf, sizeof buf, &rsf);
    if (st != GF_OK) {
        gf__why(why, "no radial stress field for theta_w %g, phi %g, phi_w %g deg (%s)",
                (double)gf_deg(par->theta_w), (double)gf_deg(par->phi), (double)gf_deg(par->phi_w), rsf.why);
        return st == GF_EDOMAIN ? GF_ENOSOLUTION : st;
    }
    st = gf__moc_pair_ratio(&rsf, par->phi, &lnl);
    if (st != GF_OK || !(lnl < GF_R(-1e-6))) {
        gf__why(why, "the regions do not shrink towards the apex (ln lambda = %g)", (double)lnl);
        return GF_ENOSOLUTION;
    }
    x = GF_LOG(par->r_out / par->r_top) / lnl; /* M >= x */
    if (!(x < GF_R(50000.0))) {
        gf__why(why, "r_out = %g needs more than 100000 regions", (double)par->r_out);
        return GF_EINVAL;
    }
    M = (long)GF_FLOOR(x);
    if ((gf_real)M < x) M++;
    if (M < 1) M = 1;
    *regions = (int)(2 * M);
    return GF_OK;
}

typedef struct gf__moc_layout {
    size_t rsf, w, tmp, wall, axis, mesh, wall2, axis2, wallr, axisr, htab, curve, fine, fcurve, wprev, total;
    int refine_max; /* the largest refinement K the reserved front allows (0: none) */
    size_t rsf_bytes;
    int n_wall, n_axis;
    size_t n_mesh, n_w;
    int grid;
} gf__moc_layout;

GF__PRIVATE int gf__moc_add(size_t *at, size_t count, size_t size, size_t *off) {
    size_t b;
    if (!gf_size_mul(count, size, &b)) return 0;
    if (!gf_size_add(b, 15, &b)) return 0;
    b &= ~(size_t)15;
    *off = *at;
    return gf_size_add(*at, b, at);
}

GF__PRIVATE gf_status gf__moc_plan(const gf_moc_params *phys, const gf_moc_config *cfg, int regions,
                                   gf__moc_layout *L, char *why) {
    size_t at = 0, n1 = (size_t)cfg->n + 1, n2 = cfg->richardson ? 2 * (size_t)cfg->n + 1 : n1;
    size_t nw, nm = 0, per, wr = (size_t)(regions + 1) / 2;
    int need_rsf = !cfg->init_x || (cfg->outputs & GF_MOC_OUT_EXACT_ERROR);
    int mesh = (cfg->outputs & GF_MOC_OUT_MESH) != 0, vel = (cfg->outputs & GF_MOC_OUT_VELOCITY) != 0;
    gf_rsf_params par = gf__moc_rsf_params(phys);
    /* the work bound (cfg.max_nodes), before any size is computed: counted in double, so
       huge n and regions cannot wrap it */
    double nodes = (double)regions * (double)cfg->n * ((double)cfg->n + 1.0) / 2.0 + (double)n1;
    if (cfg->richardson) nodes += (double)regions * (double)n2 * ((double)n2 - 1.0) / 2.0 + (double)n2;
    if (!(nodes <= (double)cfg->max_nodes)) {
        gf__why(why, "the march needs %.3g nodes (%d regions, n = %d%s) > max_nodes = %.3g",
                nodes, regions, cfg->n, cfg->richardson ? ", richardson" : "", (double)cfg->max_nodes);
        return GF_EINVAL;
    }
    memset(L, 0, sizeof *L);
    L->grid = mesh || vel;
    if (L->grid) {
        if (!gf_size_mul(n1, n1 + 1, &nw)) goto overflow;
        nw /= 2;
    } else
        nw = n1;
    if (nw < n2) nw = n2; /* the 2N run of Richardson is a front run in the same buffer */
    L->n_w = nw;
    if (need_rsf) {
        char rw[GF_WHY_SIZE];
        gf_status st = gf_rsf_workspace_size(&par, &cfg->rsf, &L->rsf_bytes, rw);
        if (st != GF_OK) {
            gf__why(why, "radial stress field: %s", rw);
            return st;
        }
    }
    if (!gf_size_mul((size_t)cfg->n, wr, &per) || !gf_size_add(per, 1, &per) || per > 2147483647u) goto overflow;
    L->n_wall = L->n_axis = (int)per;
    if (mesh) {
        size_t t;
        if (!gf_size_mul((size_t)cfg->n, n1, &t)) goto overflow;
        t /= 2;
        if (!gf_size_mul(t, (size_t)regions, &nm) || !gf_size_add(nm, n1, &nm)) goto overflow;
    }
    L->n_mesh = nm;
    /* the front and initial curve of a refined march (radial-field curve only): K = 8, or from
       the top up to 32 while K n <= 2560; K n <= 65536 */
    L->refine_max = cfg->init_x ? 0 : GF__MOC_REFINE;
    while (!cfg->init_x && cfg->start == GF_MOC_START_TOP && L->refine_max < GF__MOC_REFINE_TOP &&
           2 * (size_t)L->refine_max * (size_t)cfg->n <= GF__MOC_REFINE_NF)
        L->refine_max *= 2;
    while (L->refine_max >= 2 && (size_t)L->refine_max * (size_t)cfg->n > 65536u) L->refine_max /= 2;
    if (L->refine_max < 2) L->refine_max = 0;
    if (!gf__moc_add(&at, L->rsf_bytes, 1, &L->rsf)) goto overflow;
    if (!gf__moc_add(&at, nw, sizeof(gf__moc_wn), &L->w)) goto overflow;
    if (!gf__moc_add(&at, 3 * n1, sizeof(gf_real), &L->tmp)) goto overflow;
    /* the profiles: asked for, for Richardson, or for a refined march's error estimate (with
       the previous march's x and p on them, wprev) */
    if (!gf__moc_add(&at, (cfg->outputs & GF_MOC_OUT_WALL) || cfg->richardson || L->refine_max ? per : 0,
                     sizeof(gf_moc_node), &L->wall)) goto overflow;
    if (!gf__moc_add(&at, L->refine_max ? 4 * per : 0, sizeof(gf_real), &L->wprev)) goto overflow;
    if (!gf__moc_add(&at, (cfg->outputs & GF_MOC_OUT_AXIS) || cfg->richardson || L->refine_max ? per : 0,
                     sizeof(gf_moc_node), &L->axis)) goto overflow;
    if (!gf__moc_add(&at, nm, sizeof(gf_moc_node), &L->mesh)) goto overflow;
    {
        size_t per2 = cfg->richardson ? 2 * per : 0;
        if (!gf__moc_add(&at, per2, sizeof(gf_moc_node), &L->wall2)) goto overflow;
        if (!gf__moc_add(&at, per2, sizeof(gf_moc_node), &L->axis2)) goto overflow;
        if (!gf__moc_add(&at, cfg->richardson ? per : 0, sizeof(gf_moc_node), &L->wallr)) goto overflow;
        if (!gf__moc_add(&at, cfg->richardson ? per : 0, sizeof(gf_moc_node), &L->axisr)) goto overflow;
    }
    if (!gf__moc_add(&at, (vel && (cfg->outputs & GF_MOC_OUT_EXACT_ERROR)) ? GF__MOC_HTAB + 1 : 0, sizeof(gf_real), &L->htab)) goto overflow;
    if (!gf__moc_add(&at, 3 * n2, sizeof(gf_real), &L->curve)) goto overflow;
    if (!gf__moc_add(&at, L->refine_max ? (size_t)L->refine_max * (size_t)cfg->n + 1 : 0, sizeof(gf__moc_wn), &L->fine))
        goto overflow;
    if (!gf__moc_add(&at, L->refine_max ? 3 * ((size_t)L->refine_max * (size_t)cfg->n + 1) : 0, sizeof(gf_real), &L->fcurve))
        goto overflow;
    if (!gf_size_add(at, 16, &at)) goto overflow; /* alignment slack for the caller's buffer */
    L->total = at;
    return GF_OK;
overflow:
    gf__why(why, "workspace size overflows size_t (n = %d, regions = %d)", cfg->n, regions);
    return GF_EINVAL;
}

GFDEF gf_status gf_moc_workspace_size(const gf_moc_params *par, const gf_moc_config *cfg,
                                      size_t *bytes, char *why) {
    gf_moc_config c = gf__moc_resolve(cfg, 80);
    gf__moc_layout L;
    int regions = 0;
    gf_status st;
    if (why) why[0] = '\0';
    if (!par || !bytes) {
        gf__why(why, "%s is NULL", par ? "bytes" : "par");
        return GF_EINVAL;
    }
    *bytes = 0;
    st = gf__moc_validate(par, &c, why);
    if (st == GF_OK) st = gf__moc_count_regions(par, &c, &regions, why);
    if (st == GF_OK) st = gf__moc_plan(par, &c, regions, &L, why);
    if (st == GF_OK) *bytes = L.total;
    return st;
}

/* (4.72) at the increasing angles th[0] = 0 .. th[n]: h = -exp(L), L accumulated from gap to
   gap by composite Simpson (`panels` panels per gap) on the dense output, O(n panels) - the same
   rule as gf_rsf_velocity_h, which starts every angle from 0 (O(n^2) here). */
GF__PRIVATE gf_status gf__moc_h_line(const gf_rsf *rsf, int n, const gf_real *th, int panels,
                                     gf_real *h) {
    gf_real L = GF_R(0.0), sphi = GF_SIN(rsf->par.phi);
    gf_real f2 = rsf->par.geometry == GF_GEOMETRY_AXISYMMETRIC ? GF_R(-3.0) : GF_R(-2.0);
    int i, q;
    h[0] = GF_R(-1.0);
    for (i = 1; i <= n; i++) {
        gf_real dt = (th[i] - th[i - 1]) / (gf_real)panels, sum = GF_R(0.0);
        for (q = 0; q <= panels; q++) {
            gf_real pb = GF_R(0.0), w = (q == 0 || q == panels) ? GF_R(1.0) : (q % 2 ? GF_R(4.0) : GF_R(2.0));
            gf_status st = gf_rsf_eval(rsf, th[i - 1] + dt * (gf_real)q, &pb, NULL);
            if (st != GF_OK) return st;
            sum += w * f2 * GF_SIN(GF_R(2.0) * pb) / (GF_COS(GF_R(2.0) * pb) + sphi);
        }
        L += sum * dt / GF_R(3.0);
        h[i] = -GF_EXP(L);
        if (!GF_ISFINITE(h[i])) return GF_ENONFINITE;
    }
    return GF_OK;
}

/* The cone's hoop sources on the initial curve (w[rev ? n - i : i] is point i from the axis):
   off the axis hk p sin psi / y; on the axis hk p d psi/dy, from the radial field exactly
   (psi = psi_bar + theta: d psi/dy = (psi_bar'(0) + 1)/r) or, for a caller's curve, extrapolated
   linearly in x from points 1 and 2 (sin psi / y is even in y: error O(h^2)). */
GF__PRIVATE void gf__moc_initial_hoop(gf__moc_run *run, const gf_rsf *rsf, int rev) {
    const gf__moc_k *k = run->k;
    int n = run->n, i;
    gf__moc_wn *ax = &run->w[rev ? n : 0];
    for (i = 1; i <= n; i++) {
        gf__moc_wn *w = &run->w[rev ? n - i : i];
        w->hs = k->hk * w->p * GF_SIN(w->psi) / w->y;
    }
    if (run->velocity) { /* v_y/(2y); on the axis (d v_y/dy)/2 */
        for (i = 1; i <= n; i++) {
            gf__moc_wn *w = &run->w[rev ? n - i : i];
            gf_real ca, cb;
            gf__moc_vel_source(k, w, &ca, &cb);
            w->vs = ca * w->va + cb * w->vb;
        }
        if (rsf) { /* v = h/r^2 e_r, h(0) = -1: v_y = h y / x^3 near the axis */
            ax->vs = GF_R(-0.5) / (ax->x * ax->x * ax->x);
        } else {
            const gf__moc_wn *w1 = &run->w[rev ? n - 1 : 1], *w2 = n >= 2 ? &run->w[rev ? n - 2 : 2] : w1;
            ax->vs = w1->vs;
            if (w1 != w2 && GF_FABS(w1->x - w2->x) > GF_R(1e-12) * GF_FABS(w1->x))
                ax->vs += (w1->vs - w2->vs) * (ax->x - w1->x) / (w1->x - w2->x);
        }
    }
    if (rsf) {
        ax->hs = k->hk * ax->p * (rsf->dpsi_bar[0] + GF_R(1.0)) / ax->x;
    } else {
        const gf__moc_wn *w1 = &run->w[rev ? n - 1 : 1], *w2 = n >= 2 ? &run->w[rev ? n - 2 : 2] : w1;
        gf_real g1 = GF_SIN(w1->psi) / w1->y, g2 = GF_SIN(w2->psi) / w2->y, g = g1;
        if (w1 != w2 && GF_FABS(w1->x - w2->x) > GF_R(1e-12) * GF_FABS(w1->x))
            g = g1 + (g1 - g2) * (ax->x - w1->x) / (w1->x - w2->x);
        ax->hs = k->hk * ax->p * g;
    }
}

/* The initial curve into run->w (u_0 on the first region's boundary): from the radial field at
   axis point r0 ((4.55), (4.56), (4.72)), or the caller's arrays. */
GF__PRIVATE gf_status gf__moc_initial_curve(gf__moc_run *run, const gf_moc_config *s,
                                            const gf_rsf *rsf, gf_real r0, gf_real *th,
                                            gf_real *rr, gf_real *hh) {
    int n = run->n, i, rev = (run->start == GF_MOC_START_TOP); /* top: wall end first */
    gf_status st;
    const gf__moc_k *k = run->k;
    if (!s->init_x) {
        st = gf_rsf_beta_line(rsf, r0, n, s->panels, th, rr);
        if (st != GF_OK) return st;
        if (run->velocity) {
            st = gf__moc_h_line(rsf, n, th, s->panels, hh);
            if (st != GF_OK) return st;
        }
    }
    for (i = 0; i <= n; i++) {
        gf__moc_wn *w = &run->w[rev ? n - i : i];
        memset(w, 0, sizeof *w);
        if (s->init_x) {
            w->x = s->init_x[i];
            w->y = s->init_y[i];
            w->p = s->init_p[i];
            w->psi = s->init_psi[i];
            if (run->velocity) {
                w->va = s->init_va[i];
                w->vb = s->init_vb[i];
            }
        } else {
            st = gf_rsf_point(rsf, rr[i], th[i], run->rho_g, &w->x, &w->y, &w->p, &w->psi);
            if (st != GF_OK) return st;
            if (i == 0) w->y = GF_R(0.0);
            if (i == n) w->psi = k->psi_w; /* the shooting hits psi_bar_w to ~1e-14: use it exactly */
            if (run->velocity) { /* (4.72): v_r = h/r; components along alpha and beta, det = cos phi */
                gf_real vr = hh[i] / (k->axi ? rr[i] * rr[i] : rr[i]); /* cone: h/r^2 */
                gf_real vx = vr * GF_COS(th[i]), vy = vr * GF_SIN(th[i]);
                gf_real ta = w->psi - k->eps, tb = w->psi + k->eps;
                w->va = (vx * GF_SIN(tb) - vy * GF_COS(tb)) / GF_SIN(tb - ta);
                w->vb = (vy * GF_COS(ta) - vx * GF_SIN(ta)) / GF_SIN(tb - ta);
            }
        }
        if (!GF_ISFINITE(w->x) || !GF_ISFINITE(w->y) || !GF_ISFINITE(w->p) || !GF_ISFINITE(w->psi) ||
            !GF_ISFINITE(w->va) || !GF_ISFINITE(w->vb)) {
            gf__why(run->why, "initial curve point %d is not finite", i);
            return GF_EINVAL;
        }
        if (!(w->p > GF_R(0.0))) {
            gf__why(run->why, "initial curve point %d has p = %g <= 0", i, (double)w->p);
            return GF_EINVAL;
        }
    }
    /* chords along the initial curve (beta-line) */
    for (i = 1; i <= n; i++) {
        gf__moc_wn *a = &run->w[i - 1], *b = &run->w[i];
        gf_real c = GF_R(0.5) * (a->psi + b->psi) + k->eps;
        b->so = (b->x - a->x) * GF_COS(c) + (b->y - a->y) * GF_SIN(c);
    }
    if (k->axi) gf__moc_initial_hoop(run, s->init_x ? NULL : rsf, rev);
    return GF_OK;
}

GF__PRIVATE void gf__moc_run_setup(gf__moc_run *run, const gf__moc_k *k, const gf_moc_params *par,
                                   const gf_moc_config *cfg, int n, int regions, char *why) {
    memset(run, 0, sizeof *run);
    run->k = k;
    run->rho_g = par->rho * par->g;
    run->n = n;
    run->regions = regions;
    run->start = cfg->start;
    run->fail_region = run->fail_row = run->fail_node = -1;
    run->why = why;
}

GF__PRIVATE void gf__moc_profile_error(const gf__moc_run *run, const gf_moc_node *v, int m,
                                       gf_real *err) {
    int i;
    *err = GF_R(0.0);
    for (i = 0; i < m; i++) {
        gf__moc_run tmp = *run;
        gf__moc_wn w;
        memset(&w, 0, sizeof w);
        w.x = v[i].x;
        w.y = v[i].y;
        w.p = v[i].p;
        w.psi = v[i].psi;
        tmp.err_p = GF_R(0.0);
        gf__moc_track_stress(&tmp, &w);
        if (tmp.err_p > *err) *err = tmp.err_p;
    }
}

/* nested extrapolation (4 f_2N(2i) - f_N(i))/3 of x, y, p */
GF__PRIVATE void gf__moc_richardson(const gf_moc_node *a, int na, const gf_moc_node *b, int nb,
                                    gf_moc_node *out) {
    int i;
    for (i = 0; i < na && 2 * i < nb; i++) {
        out[i] = a[i];
        out[i].x = (GF_R(4.0) * b[2 * i].x - a[i].x) / GF_R(3.0);
        out[i].y = (GF_R(4.0) * b[2 * i].y - a[i].y) / GF_R(3.0);
        out[i].p = (GF_R(4.0) * b[2 * i].p - a[i].p) / GF_R(3.0);
    }
}

/* h of (4.72) (C = -1) at GF__MOC_HTAB+1 equal angle steps, ln|h| by cumulative Simpson (two
   panels per step) on the dense output; only for the exact-velocity comparison. */
GF__PRIVATE gf_status gf__moc_htable(const gf_rsf *rsf, gf_real *ht) {
    gf_real dt = rsf->par.theta_w / (gf_real)GF__MOC_HTAB, L = GF_R(0.0), sphi = GF_SIN(rsf->par.phi);
    gf_real f2 = rsf->par.geometry == GF_GEOMETRY_AXISYMMETRIC ? GF_R(-3.0) : GF_R(-2.0);
    gf_real fv[3];
    int i, q;
    ht[0] = GF_R(-1.0);
    for (i = 1; i <= GF__MOC_HTAB; i++) {
        for (q = 0; q < 3; q++) {
            gf_real pb = GF_R(0.0);
            gf_status st = gf_rsf_eval(rsf, dt * ((gf_real)(i - 1) + GF_R(0.5) * (gf_real)q), &pb, NULL);
            if (st != GF_OK) return st;
            fv[q] = f2 * GF_SIN(GF_R(2.0) * pb) / (GF_COS(GF_R(2.0) * pb) + sphi);
        }
        L += dt / GF_R(6.0) * (fv[0] + GF_R(4.0) * fv[1] + fv[2]);
        ht[i] = -GF_EXP(L);
        if (!GF_ISFINITE(ht[i])) return GF_ENONFINITE;
    }
    return GF_OK;
}

/* gf_moc_init, phase 1 (plan): the inputs with defaults, validated; the regions, the layout of
   the caller's buffer (aligned inside the size asked for) and the wall value psi_w (4.36). */
GF__PRIVATE gf_status gf__moc_init_plan(const gf_moc_params *par, const gf_moc_config *cfg, void *buf,
                                        size_t bytes, gf_moc *moc, gf__moc_layout *L, unsigned char **base) {
    gf_real psi_w = GF_R(0.0);
    int regions = 0;
    gf_status st;
    memset(moc, 0, sizeof *moc);
    moc->fail_region = moc->fail_row = moc->fail_node = -1;
    moc->max_rel_err_p = moc->max_abs_err_psi = moc->max_rel_err_v = GF_R(-1.0);
    moc->max_rel_err_p_wall = moc->max_rel_err_p_axis = GF_R(-1.0);
    moc->max_rel_err_p_wall_richardson = moc->max_rel_err_p_axis_richardson = GF_R(-1.0);
    moc->max_abs_vn = GF_R(-1.0);
    moc->est_rel_err_p = GF_R(-1.0);
    if (!par) {
        gf__why(moc->why, "par is NULL");
        return GF_EINVAL;
    }
    moc->par = *par;
    moc->cfg = gf__moc_resolve(cfg, 80);
    st = gf__moc_validate(par, &moc->cfg, moc->why);
    if (st == GF_OK) st = gf__moc_count_regions(par, &moc->cfg, &regions, moc->why);
    if (st == GF_OK) st = gf__moc_plan(par, &moc->cfg, regions, L, moc->why);
    if (st != GF_OK) return st;
    if (!buf || bytes < L->total) {
        gf__why(moc->why, "workspace of %lu bytes, %lu needed", (unsigned long)bytes, (unsigned long)L->total);
        return GF_ETOOSMALL;
    }
    st = gf_wall_psi(par->theta_w, par->phi, par->phi_w, 1, &psi_w); /* (4.36) */
    if (st != GF_OK) {
        gf__why(moc->why, "wall condition (4.36): %s", gf_status_string(st));
        return st;
    }
    *base = gf__align(buf);
    moc->n = moc->cfg.n;
    moc->regions = regions;
    moc->psi_w = psi_w;
    return GF_OK;
}

/* Phase 2: the radial stress field (for the initial curve and/or the exact errors), the
   region-pair scale lambda, r_bottom and the axis point r0 of the initial curve. */
GF__PRIVATE gf_status gf__moc_init_field(gf_moc *moc, const gf__moc_layout *L, unsigned char *base,
                                         gf_rsf *rsf, const gf_rsf **prsf, gf_real *r0) {
    const gf_moc_config *c = &moc->cfg;
    gf_status st;
    *prsf = NULL;
    if (!c->init_x || (c->outputs & GF_MOC_OUT_EXACT_ERROR)) {
        gf_rsf_params par = gf__moc_rsf_params(&moc->par);
        st = gf_rsf_init(&par, &c->rsf, base + L->rsf, L->rsf_bytes, rsf);
        if (st != GF_OK) {
            gf__why(moc->why, "radial stress field: %s (%s)", gf_status_string(st), rsf->why);
            return st == GF_EDOMAIN ? GF_ENOSOLUTION : st;
        }
        *prsf = rsf;
    }
    *r0 = moc->par.r_top;
    if (*prsf && !c->init_x) {
        gf_real lnl = GF_R(0.0);
        st = gf__moc_pair_ratio(*prsf, moc->par.phi, &lnl);
        if (st != GF_OK) {
            gf__why(moc->why, "region-pair scale: %s", gf_status_string(st));
            return st;
        }
        moc->lambda = GF_EXP(lnl);
        moc->r_bottom = moc->par.r_top * GF_EXP(lnl * (gf_real)(moc->regions / 2));
        if (c->start == GF_MOC_START_OUTLET) *r0 = moc->r_bottom;
        if (moc->regions % 2) moc->r_bottom = GF_R(0.0); /* an odd user count ends on an alpha-line */
    }
    return GF_OK;
}

/* Phase 3 (Richardson only): the 2N run first (front, stress only, wall and axis profiles). */
GF__PRIVATE gf_status gf__moc_init_march2(gf_moc *moc, const gf__moc_layout *L, unsigned char *base,
                                          const gf__moc_k *k, const gf_rsf *prsf, gf_real r0, int *n2_wall,
                                          int *n2_axis) {
    gf__moc_run r2;
    gf_real *curve = (gf_real *)(base + L->curve);
    int n2 = 2 * moc->n;
    gf_status st;
    gf__moc_run_setup(&r2, k, &moc->par, &moc->cfg, n2, moc->regions, moc->why);
    r2.w = (gf__moc_wn *)(base + L->w);
    r2.tmp = (gf_real *)(base + L->tmp);
    r2.wall = (gf_moc_node *)(base + L->wall2);
    r2.axis = (gf_moc_node *)(base + L->axis2);
    r2.rsf = prsf;
    st = gf__moc_initial_curve(&r2, &moc->cfg, prsf, r0, curve, curve + (n2 + 1), curve + 2 * (n2 + 1));
    if (st == GF_OK) st = gf__moc_march(&r2);
    if (st != GF_OK) {
        moc->fail_region = r2.fail_region;
        moc->fail_row = r2.fail_row;
        moc->fail_node = r2.fail_node;
        return st;
    }
    *n2_wall = r2.n_wall;
    *n2_axis = r2.n_axis;
    moc->wall_richardson = (gf_moc_node *)(base + L->wallr);
    moc->axis_richardson = (gf_moc_node *)(base + L->axisr);
    return GF_OK;
}

/* Phase 4a: the N run set up in *run, its initial curve in place. */
GF__PRIVATE gf_status gf__moc_init_run(gf_moc *moc, const gf__moc_layout *L, unsigned char *base,
                                       const gf__moc_k *k, const gf_rsf *prsf, gf_real r0, gf__moc_run *run) {
    const gf_moc_config *c = &moc->cfg;
    gf_real *curve = (gf_real *)(base + L->curve);
    size_t n1 = (size_t)c->n + 1;
    gf_status st;
    gf__moc_run_setup(run, k, &moc->par, c, c->n, moc->regions, moc->why);
    run->grid = L->grid;
    run->velocity = (c->outputs & GF_MOC_OUT_VELOCITY) != 0;
    run->track = (c->outputs & GF_MOC_OUT_EXACT_ERROR) != 0;
    run->rsf = prsf;
    run->w = (gf__moc_wn *)(base + L->w);
    run->tmp = (gf_real *)(base + L->tmp);
    if ((c->outputs & GF_MOC_OUT_WALL) || c->richardson || L->refine_max) run->wall = (gf_moc_node *)(base + L->wall);
    if ((c->outputs & GF_MOC_OUT_AXIS) || c->richardson || L->refine_max) run->axis = (gf_moc_node *)(base + L->axis);
    if (c->outputs & GF_MOC_OUT_MESH) run->mesh = (gf_moc_node *)(base + L->mesh);
    if (run->velocity && run->track) {
        st = gf__moc_htable(prsf, (gf_real *)(base + L->htab));
        if (st != GF_OK) {
            gf__why(moc->why, "radial velocity (4.72): %s", gf_status_string(st));
            return st;
        }
        run->htab = (gf_real *)(base + L->htab);
    }
    st = gf__moc_initial_curve(run, c, prsf, r0, curve, curve + n1, curve + 2 * n1);
    if (st != GF_OK && !moc->why[0]) gf__why(moc->why, "initial curve: %s", gf_status_string(st));
    return st;
}

/* Phase 4 (march): the N run into *run, its statistics into moc. */
GF__PRIVATE gf_status gf__moc_init_march(gf_moc *moc, const gf__moc_layout *L, unsigned char *base,
                                         const gf__moc_k *k, const gf_rsf *prsf, gf_real r0, gf__moc_run *run) {
    gf_status st = gf__moc_init_run(moc, L, base, k, prsf, r0, run);
    if (st != GF_OK) return st;
    st = gf__moc_march(run);
    moc->refine = 1;
    moc->nodes = run->nodes;
    moc->iterations = run->iterations;
    moc->interior_nodes = run->interior;
    moc->max_node_iterations = run->max_node_iter;
    if (st != GF_OK) {
        moc->fail_region = run->fail_region;
        moc->fail_row = run->fail_row;
        moc->fail_node = run->fail_node;
    }
    return st;
}

/* Why a refined march that crossed again on the radial field's data is the last one tried, or
   0 to go on: the crossing (its region plus the fraction of the region's rows) did not move at
   three doublings in a row (stuck), or, beyond the first region pair and after two doublings or
   more (dbl), the whole regions it gained per doubling (gain) would need more than twice the
   largest refinement the bounds allow. Within the first regions the crossing moves unevenly
   (where the alpha-lines graze the wall: at theta_w 67.0, phi 47.8, phi_w 46.7 deg row 7, 33,
   113, 337, 967 of region 0 at n 80 ... 1280, none at 2560), so it is not extrapolated there. */
GF__PRIVATE int gf__moc_refine_stop(const gf_moc *moc, int K, int kmax, int fr, int gain, int dbl, int stuck) {
    int need = K;
    if (stuck >= 3) return 1;
    if (gain <= 0 || dbl < 2 || fr < 2) return 0;
    while (need <= 4 * kmax && fr < moc->regions) {
        need *= 2;
        fr += gain;
    }
    return need > 2 * kmax ? 2 : 0;
}

/* The change of the pressure on the wall or the axis from one march (xp: x and p of its m profile
   entries) to the next, at the same points: max |p_b(x_i) - p_i| / p_b(x_i), p_b linear in x
   between the finer profile's entries (x is monotonic along both profiles, the same way). Nested
   entries are the same points only in the limit: the nodes move along the boundary as much as
   p changes. */
GF__PRIVATE gf_real gf__moc_profile_change(const gf_real *xp, int m, const gf_moc_node *b, int nb) {
    int i, j = 0;
    gf_real e = GF_R(0.0), sg;
    if (nb < 2 || m < 1) return GF_R(0.0);
    sg = b[nb - 1].x > b[0].x ? GF_R(1.0) : GF_R(-1.0);
    for (i = 0; i < m; i++) {
        gf_real x = xp[2 * i], t, pb;
        while (j < nb - 2 && sg * (b[j + 1].x - x) < GF_R(0.0)) j++;
        if (sg * (x - b[j].x) < GF_R(0.0) || sg * (x - b[j + 1].x) > GF_R(0.0)) continue; /* outside */
        t = b[j + 1].x != b[j].x ? (x - b[j].x) / (b[j + 1].x - b[j].x) : GF_R(0.0);
        pb = b[j].p + t * (b[j + 1].p - b[j].p);
        e = gf__moc_max(e, GF_FABS(pb - xp[2 * i + 1]) / GF_FABS(pb));
    }
    return e;
}

/* A march's wall and axis profiles kept as (x, p) pairs in xp (the wall's n_wall first, then
   the axis's), to be compared with the next march's (gf__moc_profile_est). */
GF__PRIVATE void gf__moc_keep_profiles(const gf__moc_run *run, gf_real *xp) {
    int i, nw = run->n_wall;
    for (i = 0; i < nw; i++) {
        xp[2 * i] = run->wall[i].x;
        xp[2 * i + 1] = run->wall[i].p;
    }
    for (i = 0; i < run->n_axis; i++) {
        xp[2 * (nw + i)] = run->axis[i].x;
        xp[2 * (nw + i) + 1] = run->axis[i].p;
    }
}

/* The Richardson estimate of the finer march's relative error in p on the wall and the axis,
   max |p_fine - p_coarse| / (3 p_fine), the coarse march's profiles in xp (nw wall and na axis
   entries, gf__moc_keep_profiles). */
GF__PRIVATE gf_real gf__moc_profile_est(const gf_real *xp, int nw, int na, const gf__moc_run *fine) {
    return gf__moc_max(gf__moc_profile_change(xp, nw, fine->wall, fine->n_wall),
                       gf__moc_profile_change(xp + 2 * nw, na, fine->axis, fine->n_axis)) / GF_R(3.0);
}

/* the nodes of a march on K n nodes (initial curve included) */
GF__PRIVATE double gf__moc_refine_nodes(const gf_moc *moc, int K) {
    double nf = (double)K * (double)moc->cfg.n;
    return (double)moc->regions * nf * (nf + 1.0) / 2.0 + nf + 1.0;
}

/* One refined march (phase 4b): the march on K n nodes from the radial field's curve, its
   nodes (K j, K k) the outputs' (j, k) in *run (gf__moc_nest_row); *fine keeps where it failed. */
GF__PRIVATE gf_status gf__moc_refine_run(gf_moc *moc, const gf__moc_layout *L, unsigned char *base,
                                         const gf__moc_k *k, const gf_rsf *prsf, gf_real r0, gf__moc_run *run,
                                         int K, gf__moc_run *fine) {
    const gf_moc_config *c = &moc->cfg;
    int n = c->n, nf = K * n, i;
    gf_real *fc = (gf_real *)(base + L->fcurve);
    gf_status st;
    moc->why[0] = '\0';
    st = gf__moc_init_run(moc, L, base, k, prsf, r0, run);
    if (st != GF_OK) return st;
    gf__moc_run_setup(fine, k, &moc->par, c, nf, moc->regions, moc->why);
    fine->track = run->track;
    fine->rsf = prsf;
    fine->w = (gf__moc_wn *)(base + L->fine);
    fine->nest = run;
    fine->nest_k = K;
    st = gf__moc_initial_curve(fine, c, prsf, r0, fc, fc + (nf + 1), fc + 2 * (nf + 1));
    if (st != GF_OK) return st;
    for (i = 0; i <= n; i++) { /* the nested run's initial curve: the refined one's nodes */
        gf__moc_wn *o = &run->w[i];
        const gf__moc_wn *f = &fine->w[(size_t)K * (size_t)i];
        o->x = f->x;
        o->y = f->y;
        o->p = f->p;
        o->psi = f->psi;
        if (i) o->so = gf__moc_chord(k, &run->w[i - 1], o, 0);
    }
    st = gf__moc_march(fine);
    moc->refine = K;
    moc->nodes = fine->nodes;
    moc->iterations = fine->iterations;
    moc->interior_nodes = fine->interior;
    moc->max_node_iterations = fine->max_node_iter;
    run->err_p = gf__moc_max(run->err_p, fine->err_p);
    run->err_psi = gf__moc_max(run->err_psi, fine->err_psi);
    return st;
}

/* Phase 4b (only where the N run's characteristics crossed, or a node left the hopper, on the
   radial field's smooth data): the march again on K = 2, 4, 8 ... times the nodes (front, stress;
   the refined march's nodes (K j, K k) are the outputs' (j, k): gf__moc_nest_row; the velocity
   is then marched on them), until one finishes, or max_nodes, GF__MOC_REFINE_NODES nodes, the
   reserved front or gf__moc_refine_stop ends it. The errors of a march grow from region to
   region where the top-start problem amplifies them (narrow hoppers, phi_w near phi: docs/moc.md
   sec. 12); refining makes them smaller where the field exists. The first K that finishes is
   checked by one more march on 2K where the bounds allow: its outputs are returned, with the
   Richardson estimate of their error, the change of p along the wall and the axis / 3
   (est_rel_err_p);
   where 2K crosses again, K is marched once more and returned without one. st: the N run's
   status. */
GF__PRIVATE gf_status gf__moc_init_refine(gf_moc *moc, const gf__moc_layout *L, unsigned char *base,
                                          const gf__moc_k *k, const gf_rsf *prsf, gf_real r0, gf__moc_run *run,
                                          gf_status st, double *spent) {
    const gf_moc_config *c = &moc->cfg;
    int K, n = c->n, fr = moc->fail_region, fj = moc->fail_row, fk = moc->fail_node, last = 1, kmax = 1, stop = 0;
    int stuck = 0, dbl = 0, first = moc->fail_region;
    gf_real *wprev = (gf_real *)(base + L->wprev);
    double pos = (double)fr + (double)fj / (double)n; /* where the last run crossed, in regions */
    /* max_nodes bounds the work of all the marches together (the N run's planned nodes first) */
    double work = gf__moc_refine_nodes(moc, 1), w2 = work;
    for (K = 2; K <= L->refine_max; K *= 2) { /* the largest K the bounds allow */
        double nd = gf__moc_refine_nodes(moc, K);
        w2 += nd;
        if (!(w2 <= (double)c->max_nodes) || !(nd <= GF__MOC_REFINE_NODES)) break;
        kmax = K;
    }
    for (K = 2; K <= kmax && !stop; K *= 2) {
        gf__moc_run fine;
        double prev = pos;
        st = gf__moc_refine_run(moc, L, base, k, prsf, r0, run, K, &fine);
        work += gf__moc_refine_nodes(moc, K);
        last = K;
        if (st == GF_OK && 2 * K <= L->refine_max && gf__moc_refine_nodes(moc, 2 * K) <= GF__MOC_REFINE_NODES &&
            work + gf__moc_refine_nodes(moc, 2 * K) + gf__moc_refine_nodes(moc, K) <= (double)c->max_nodes) {
            /* the check on 2K (and, should it cross, K once more) within the bounds */
            int nw = run->n_wall, na = run->n_axis;
            gf__moc_keep_profiles(run, wprev);
            st = gf__moc_refine_run(moc, L, base, k, prsf, r0, run, 2 * K, &fine);
            if (st == GF_OK) {
                moc->est_rel_err_p = gf__moc_profile_est(wprev, nw, na, run);
                return GF_OK;
            }
            st = gf__moc_refine_run(moc, L, base, k, prsf, r0, run, K, &fine);
        }
        if (st == GF_OK) return GF_OK;
        fr = fine.fail_region;
        fj = fine.fail_row / K;
        fk = fine.fail_node / K;
        if (st != GF_EMESH && st != GF_EDOMAIN) break;
        pos = (double)fine.fail_region + (double)fine.fail_row / (double)(K * n);
        stuck = pos > prev ? 0 : stuck + 1;
        dbl++; /* the regions gained per doubling so far, rounded up */
        stop = gf__moc_refine_stop(moc, K, kmax, fr, fr > first ? (fr - first + dbl - 1) / dbl : 0, dbl, stuck);
    }
    moc->fail_region = fr;
    moc->fail_row = fj;
    moc->fail_node = fk;
    *spent = work;
    if ((st == GF_EMESH || st == GF_EDOMAIN) && stop == 1)
        gf__why(moc->why, "%s at region %d with 1 to %d x the nodes, refining does not move it: the march loses the smooth "
                "radial field", st == GF_EMESH ? "characteristics cross" : "a node leaves the hopper", fr, last);
    else if ((st == GF_EMESH || st == GF_EDOMAIN) && stop == 2)
        gf__why(moc->why, "%s at region %d of %d with %d x the nodes (+%d regions per doubling): the march loses the "
                "smooth radial field", st == GF_EMESH ? "characteristics cross" : "a node leaves the hopper", fr,
                moc->regions, last, (fr - first + dbl - 1) / dbl);
    else if ((st == GF_EMESH || st == GF_EDOMAIN) && last > 1)
        gf__why(moc->why, "%s at region %d of %d also with %d x the nodes: the march loses the smooth radial field",
                st == GF_EMESH ? "characteristics cross" : "a node leaves the hopper",
                fr, moc->regions, last);
    else if (st == GF_EMESH || st == GF_EDOMAIN)
        gf__why(moc->why, "%s at region %d on the smooth radial field; twice the nodes exceed the work bound",
                st == GF_EMESH ? "characteristics cross" : "a node leaves the hopper", fr);
    return st;
}

#define GF__MOC_OUTLET_EST GF_R(1e-2) /* the outlet fallback's accepted error estimate (relative p) */

/* Phase 4c (only where the top start lost the smooth field, phase 4b's stop on the radial
   field's own data, and the regions end on a beta-line): the same field marched up from the
   radial field's bottom beta-line, on K = 1, 2, 4 ... times the nodes (the bounds of phase 4b,
   its marches counted in work), until two successive marches finish and the Richardson
   estimate of the finer one's error, max |p_2K - p_K| / (3 p_2K) along the wall and the axis,
   is at most GF__MOC_OUTLET_EST; that run is returned (moc.cfg.start = GF_MOC_START_OUTLET,
   moc.refine, moc.est_rel_err_p). The top-start problem amplifies the march's error downward
   where the outlet start's decays (narrow hoppers, phi_w near phi; docs/moc.md sec. 13). Not
   with the VELOCITY output (marched up, the velocity of these scenes diverges). Else the top
   start's stop is returned, its why naming both. st: the top start's status. */
GF__PRIVATE gf_status gf__moc_init_outlet(gf_moc *moc, const gf__moc_layout *L, unsigned char *base,
                                          const gf__moc_k *k, const gf_rsf *prsf, gf__moc_run *run, double work,
                                          gf_status st) {
    gf_moc_config *c = &moc->cfg;
    gf_real *wprev = (gf_real *)(base + L->wprev), est = GF_R(-1.0);
    int K, have = 0, nw = 0, na = 0, last = 0, fr = moc->fail_region, top_k = moc->refine;
    int fj = moc->fail_row, fk = moc->fail_node, ofr = -1;
    gf_status so = st;
    const char *tk = st == GF_EMESH ? "cross" : "a node leaves";
    if (c->outputs & GF_MOC_OUT_VELOCITY) { /* marched up, the velocity of these scenes diverges */
        gf__why(moc->why, "top: %s at region %d of %d (%d x nodes); no outlet try with velocity; the march loses the "
                "smooth radial field", tk, fr, moc->regions, top_k);
        return st;
    }
    c->start = GF_MOC_START_OUTLET;
    for (K = 1; K <= L->refine_max; K *= 2) {
        double nd = gf__moc_refine_nodes(moc, K);
        gf__moc_run fine;
        if ((K > 1 && !(nd <= GF__MOC_REFINE_NODES)) || !(work + nd <= (double)c->max_nodes)) break;
        work += nd;
        last = K;
        so = K == 1 ? gf__moc_init_march(moc, L, base, k, prsf, moc->r_bottom, run)
                    : gf__moc_refine_run(moc, L, base, k, prsf, moc->r_bottom, run, K, &fine);
        if (so == GF_EMESH || so == GF_EDOMAIN) {
            ofr = K == 1 ? moc->fail_region : fine.fail_region;
            have = 0;
            continue;
        }
        if (so != GF_OK) break;
        if (have) {
            est = gf__moc_profile_est(wprev, nw, na, run);
            if (est <= GF__MOC_OUTLET_EST) {
                moc->est_rel_err_p = est;
                return GF_OK;
            }
        }
        nw = run->n_wall;
        na = run->n_axis;
        gf__moc_keep_profiles(run, wprev);
        have = 1;
    }
    c->start = GF_MOC_START_TOP; /* the top start's stop, as phase 4b left it */
    moc->refine = top_k;
    moc->fail_region = fr;
    moc->fail_row = fj;
    moc->fail_node = fk;
    if (so == GF_OK && est >= GF_R(0.0))
        gf__why(moc->why, "top: %s at region %d of %d (%d x nodes); outlet: est. error %.2g at %d x; the march loses "
                "the smooth radial field", tk, fr, moc->regions, top_k, (double)est, last);
    else if (so == GF_EMESH || so == GF_EDOMAIN)
        gf__why(moc->why, "top: %s at region %d of %d (%d x nodes); outlet: at region %d (%d x); the march loses the "
                "smooth radial field", tk, fr, moc->regions, top_k, ofr, last);
    else if (so == GF_OK)
        gf__why(moc->why, "top: %s at region %d of %d (%d x nodes); outlet: not estimated; the march loses the smooth "
                "radial field", tk, fr, moc->regions, top_k);
    else
        gf__why(moc->why, "top: %s at region %d of %d (%d x nodes); outlet: %s; the march loses the smooth radial field",
                tk, fr, moc->regions, top_k, gf_status_string(so));
    return st;
}

/* Phase 5 (finish): the outputs asked for, the Richardson profiles and the exact errors. */
GF__PRIVATE void gf__moc_init_finish(gf_moc *moc, const gf__moc_run *run, const gf__moc_layout *L,
                                     unsigned char *base, int n2_wall, int n2_axis) {
    unsigned out = moc->cfg.outputs;
    if (out & GF_MOC_OUT_WALL) {
        moc->wall = run->wall;
        moc->n_wall = run->n_wall;
    }
    if (out & GF_MOC_OUT_AXIS) {
        moc->axis = run->axis;
        moc->n_axis = run->n_axis;
    }
    if (out & GF_MOC_OUT_MESH) {
        moc->mesh = run->mesh;
        moc->n_mesh = run->n_mesh;
    }
    if (run->velocity) moc->max_abs_vn = run->max_vn;
    if (moc->cfg.richardson) {
        gf__moc_richardson(run->wall, run->n_wall, (gf_moc_node *)(base + L->wall2), n2_wall, moc->wall_richardson);
        gf__moc_richardson(run->axis, run->n_axis, (gf_moc_node *)(base + L->axis2), n2_axis, moc->axis_richardson);
        moc->n_wall = run->n_wall;
        moc->n_axis = run->n_axis;
        if (!(out & GF_MOC_OUT_WALL)) moc->wall = run->wall;
        if (!(out & GF_MOC_OUT_AXIS)) moc->axis = run->axis;
    }
    if (run->track) {
        moc->max_rel_err_p = run->err_p;
        moc->max_abs_err_psi = run->err_psi;
        if (run->velocity) moc->max_rel_err_v = run->err_v;
        if (run->wall) gf__moc_profile_error(run, run->wall, run->n_wall, &moc->max_rel_err_p_wall);
        if (run->axis) gf__moc_profile_error(run, run->axis, run->n_axis, &moc->max_rel_err_p_axis);
        if (moc->cfg.richardson) {
            gf__moc_profile_error(run, moc->wall_richardson, run->n_wall, &moc->max_rel_err_p_wall_richardson);
            gf__moc_profile_error(run, moc->axis_richardson, run->n_axis, &moc->max_rel_err_p_axis_richardson);
        }
    }
    moc->why[0] = '\0';
}

GFDEF gf_status gf_moc_init(const gf_moc_params *par, const gf_moc_config *cfg, void *buf,
                            size_t bytes, gf_moc *moc) {
    gf__moc_layout L;
    gf__moc_k k;
    gf__moc_run run;
    gf_rsf rsf;
    const gf_rsf *prsf = NULL;
    unsigned char *base = NULL;
    gf_real r0 = GF_R(0.0);
    int n2_wall = 0, n2_axis = 0;
    gf_status st;
    if (!moc) return GF_EINVAL;
    st = gf__moc_init_plan(par, cfg, buf, bytes, moc, &L, &base);
    if (st != GF_OK) return st;
    gf__moc_setk(&k, &moc->par, &moc->cfg, moc->psi_w);
    st = gf__moc_init_field(moc, &L, base, &rsf, &prsf, &r0);
    if (st == GF_OK && moc->cfg.richardson)
        st = gf__moc_init_march2(moc, &L, base, &k, prsf, r0, &n2_wall, &n2_axis);
    if (st == GF_OK) st = gf__moc_init_march(moc, &L, base, &k, prsf, r0, &run);
    if ((st == GF_EMESH || st == GF_EDOMAIN) && L.refine_max >= 2 && moc->cfg.richardson) {
        /* the 2N or the N run crossed on the radial field's smooth data: a refined march has no
           2N partner of its own */
        gf__why(moc->why, "richardson: the %s run's characteristics cross on the smooth radial field (region %d); "
                "without richardson it is refined, moc.est_rel_err_p its estimate", n2_wall ? "N" : "2N",
                moc->fail_region);
        return GF_EUNSUPPORTED;
    }
    if ((st == GF_EMESH || st == GF_EDOMAIN) && L.refine_max >= 2) { /* on smooth data: the march's errors */
        double work = 0;
        st = gf__moc_init_refine(moc, &L, base, &k, prsf, r0, &run, st, &work);
        if ((st == GF_EMESH || st == GF_EDOMAIN) && moc->cfg.start == GF_MOC_START_TOP && moc->r_bottom > GF_R(0.0))
            st = gf__moc_init_outlet(moc, &L, base, &k, prsf, &run, work, st);
    }
    if (st == GF_EMESH && moc->cfg.init_x) /* a real crossing: the caller's data */
        gf__why(moc->why, "characteristics cross at region %d, row %d, node %d: the caller's initial curve is "
                "incompatible with the boundaries (a stress discontinuity, tracked by gf_moc_disc)",
                moc->fail_region, moc->fail_row, moc->fail_node);
    if (st != GF_OK) return st;
    gf__moc_init_finish(moc, &run, &L, base, n2_wall, n2_axis);
    return GF_OK;
}

GFDEF gf_status gf_moc_create(const gf_moc_params *par, const gf_moc_config *cfg,
                              const gf_allocator *alloc, gf_moc *moc) {
    size_t bytes = 0;
    void *mem;
    gf_status st;
    if (!moc) return GF_EINVAL;
    memset(moc, 0, sizeof *moc);
    st = gf_moc_workspace_size(par, cfg, &bytes, NULL);
    if (st != GF_OK) return gf_moc_init(par, cfg, NULL, 0, moc); /* fills why */
    st = gf__create_buffer(alloc, bytes, moc->why, &mem);
    if (st != GF_OK) return st;
    st = gf_moc_init(par, cfg, mem, bytes, moc);
    return gf__create_adopt(st, alloc, mem, 1, &moc->mem_, &moc->alloc_); /* destroy releases it */
}

GFDEF void gf_moc_destroy(gf_moc *moc) {
    if (!moc || !moc->mem_) return;
    gf__release_buffer(&moc->alloc_, &moc->mem_);
    moc->wall = moc->axis = moc->mesh = moc->wall_richardson = moc->axis_richardson = NULL;
}

GFDEF gf_status gf_moc_node_index(const gf_moc *moc, int region, int row, int node, size_t *index) {
    int n;
    if (!moc || !moc->mesh || !index) return GF_EINVAL;
    n = moc->n;
    if (region < 0 || region >= moc->regions || row < 0 || row > n || node < 0 || node > n - row)
        return GF_EINVAL;
    while (row == 0) { /* the initial curve of region r is the far side of region r-1 */
        if (region == 0) {
            *index = (size_t)node;
            return GF_OK;
        }
        region--;
        row = node;
        node = n - node;
    }
    *index = (size_t)(n + 1) + (size_t)region * ((size_t)n * (size_t)(n + 1) / 2) +
             gf__moc_off(n, row) - (size_t)(n + 1) + (size_t)node;
    return GF_OK;
}

GFDEF void gf_moc_velocity_xy(const gf_moc *moc, const gf_moc_node *nd, gf_real *vx, gf_real *vy) {
    gf__moc_k k;
    gf__moc_setk(&k, &moc->par, &moc->cfg, moc->psi_w);
    gf__moc_vxy(&k, nd->psi, nd->v_alpha, nd->v_beta, vx, vy);
}

/* BEGIN SECTION: DISCONTINUITIES implementation (manual in the declarations section) */

#ifdef GRANFLOW_REAL_FLOAT
#define GF__DISC_TOL GF_R(1e-5)
#else
#define GF__DISC_TOL GF_R(1e-13)
#endif
#define GF__DISC_TOP_SUB 32 /* RK4 steps per node gap of the top curve */

GFDEF gf_moc_disc_params gf_moc_disc_params_defaults(void) {
    gf_moc_disc_params s;
    memset(&s, 0, sizeof s);
    s.base = gf_moc_params_defaults();
    s.psi_a = gf_rad(GF_R(5.0));
    return s;
}

GFDEF void gf_moc_disc_tractions(gf_real p, gf_real psi, gf_real phi, gf_real eta,
                                 gf_real *s_nn, gf_real *s_nt) {
    gf_real q = p * GF_SIN(phi), c = GF_COS(GF_R(2.0) * (psi - eta)), s = GF_SIN(GF_R(2.0) * (psi - eta));
    /* (4.73), (4.74) with sxx = -p + q cos 2psi, syy = -p - q cos 2psi, sxy = q sin 2psi */
    if (s_nn) *s_nn = -p + q * c;
    if (s_nt) *s_nt = -q * s;
}

/* ---------------------------------------------------------------------------------------------
   A field for point location: rows of nodes; kind 0 = region grid (rows n+1, n, ..., 1 nodes,
   the plain march's numbering), kind 1 = strip (rows of n+1 nodes). Cells of band i (rows i and
   i+1): the triangle (i,0),(i,1),(i+1,0); the characteristic quadrilaterals (i,c),(i,c+1),
   (i+1,c),(i+1,c-1); in a strip the triangle (i,L-1),(i+1,L-2),(i+1,L-1) at the boundary.
   kind 2 = the Cauchy mesh of the transition scene (row i = beta-line b = i, 2i+1 nodes, node c
   = alpha-line a = c - i, offset i*i + c): band i has the axis triangle (i,0),(i+1,1),(i+1,0),
   the quadrilaterals (i,c-1),(i,c),(i+1,c+1),(i+1,c) for c = 1..2i and the plane triangle
   (i,2i),(i+1,2i+2),(i+1,2i+1).
   ------------------------------------------------------------------------------------------ */
typedef struct gf__disc_field {
    const gf_moc_node *nd;
    gf_real eps;  /* pi/4 + phi/2: Cartesian velocity of the nodes */
    int kind, n, rows;
    const int *len; /* kind 1: the valid nodes of each row (a row that ended early), or NULL */
    int hb, hc; /* hint: band and cell of the last hit */
} gf__disc_field;

GF__PRIVATE int gf__disc_len(const gf__disc_field *f, int i) {
    if (f->kind == 1) return f->len ? f->len[i] : f->n + 1;
    return f->kind == 2 ? 2 * i + 1 : f->n + 1 - i;
}
GF__PRIVATE const gf_moc_node *gf__disc_at(const gf__disc_field *f, int i, int c) {
    size_t o = f->kind == 2 ? (size_t)i * (size_t)i : (f->kind ? (size_t)i * (size_t)(f->n + 1) : gf__moc_off(f->n, i));
    return &f->nd[o + (size_t)c];
}
GF__PRIVATE int gf__disc_ncell(const gf__disc_field *f, int i) {
    int L0 = gf__disc_len(f, i), L1 = gf__disc_len(f, i + 1), nq = L0 - 2 < L1 - 1 ? L0 - 2 : L1 - 1;
    if (f->kind == 2) return 2 * i + 2;
    if (L0 < 2 || L1 < 1) return 0;
    if (nq < 0) nq = 0;
    if (L1 < L0 - 1) return L0 - 1; /* a strip row that ended early: + the fan below */
    return 1 + nq + (L1 == L0 ? 1 : 0);
}
/* the corners of cell c of band i (4, or 3 with v[3] = NULL) */
GF__PRIVATE void gf__disc_cell(const gf__disc_field *f, int i, int c, const gf_moc_node *v[4]) {
    int L0 = gf__disc_len(f, i), L1 = gf__disc_len(f, i + 1), nq = L0 - 2 < L1 - 1 ? L0 - 2 : L1 - 1;
    if (nq < 0) nq = 0;
    if (f->kind == 2) { /* the Cauchy mesh: axis triangle, quadrilaterals, plane triangle */
        if (c == 0) {
            v[0] = gf__disc_at(f, i, 0); v[1] = gf__disc_at(f, i + 1, 1); v[2] = gf__disc_at(f, i + 1, 0); v[3] = NULL;
        } else if (c <= 2 * i) {
            v[0] = gf__disc_at(f, i, c - 1); v[1] = gf__disc_at(f, i, c);
            v[2] = gf__disc_at(f, i + 1, c + 1); v[3] = gf__disc_at(f, i + 1, c);
        } else {
            v[0] = gf__disc_at(f, i, 2 * i); v[1] = gf__disc_at(f, i + 1, 2 * i + 2); v[2] = gf__disc_at(f, i + 1, 2 * i + 1);
            v[3] = NULL;
        }
        return;
    }
    if (c == 0) {
        v[0] = gf__disc_at(f, i, 0); v[1] = gf__disc_at(f, i, 1); v[2] = gf__disc_at(f, i + 1, 0); v[3] = NULL;
    } else if (c <= nq) {
        v[0] = gf__disc_at(f, i, c); v[1] = gf__disc_at(f, i, c + 1);
        v[2] = gf__disc_at(f, i + 1, c); v[3] = gf__disc_at(f, i + 1, c - 1);
    } else if (L1 < L0 - 1) { /* row i + 1 ended early: triangles from its last node to row i */
        v[0] = gf__disc_at(f, i, c); v[1] = gf__disc_at(f, i, c + 1); v[2] = gf__disc_at(f, i + 1, L1 - 1);
        v[3] = NULL;
    } else {
        v[0] = gf__disc_at(f, i, L0 - 1); v[1] = gf__disc_at(f, i + 1, L1 - 2); v[2] = gf__disc_at(f, i + 1, L1 - 1);
        v[3] = NULL;
    }
}

/* Local coordinates of (x, y) in a cell and how far outside it lies (0 inside); weights w[4]. */
GF__PRIVATE gf_real gf__disc_local(const gf_moc_node *const v[4], gf_real x, gf_real y, gf_real w[4]) {
    gf_real o = GF_R(0.0);
    if (!v[3]) { /* linear in the triangle (sec. 4.8.1.2, boundary cells) */
        gf_real ax = v[1]->x - v[0]->x, ay = v[1]->y - v[0]->y, bx = v[2]->x - v[0]->x, by = v[2]->y - v[0]->y;
        gf_real det = ax * by - ay * bx, px = x - v[0]->x, py = y - v[0]->y, l1, l2;
        if (!(GF_FABS(det) > GF_R(0.0))) return GF_R(1e30);
        l1 = (px * by - py * bx) / det;
        l2 = (ax * py - ay * px) / det;
        w[0] = GF_R(1.0) - l1 - l2; w[1] = l1; w[2] = l2; w[3] = GF_R(0.0);
    } else { /* bilinear isoparametric (4.106) in the quadrilateral v0 v1 v2 v3 (cyclic) */
        gf_real u = GF_R(0.5), t = GF_R(0.5);
        int it;
        for (it = 0; it < 20; it++) {
            gf_real n0 = (GF_R(1.0) - u) * (GF_R(1.0) - t), n1 = u * (GF_R(1.0) - t), n2 = u * t, n3 = (GF_R(1.0) - u) * t;
            gf_real fx = n0 * v[0]->x + n1 * v[1]->x + n2 * v[2]->x + n3 * v[3]->x - x;
            gf_real fy = n0 * v[0]->y + n1 * v[1]->y + n2 * v[2]->y + n3 * v[3]->y - y;
            gf_real xu = (GF_R(1.0) - t) * (v[1]->x - v[0]->x) + t * (v[2]->x - v[3]->x);
            gf_real yu = (GF_R(1.0) - t) * (v[1]->y - v[0]->y) + t * (v[2]->y - v[3]->y);
            gf_real xt = (GF_R(1.0) - u) * (v[3]->x - v[0]->x) + u * (v[2]->x - v[1]->x);
            gf_real yt = (GF_R(1.0) - u) * (v[3]->y - v[0]->y) + u * (v[2]->y - v[1]->y);
            gf_real det = xu * yt - xt * yu, du, dt;
            if (!(GF_FABS(det) > GF_R(0.0))) return GF_R(1e30);
            du = (fx * yt - fy * xt) / det;
            dt = (xu * fy - yu * fx) / det;
            u -= du;
            t -= dt;
            if (!GF_ISFINITE(u) || !GF_ISFINITE(t) || GF_FABS(u) > GF_R(10.0) || GF_FABS(t) > GF_R(10.0)) return GF_R(1e30);
            if (GF_FABS(du) + GF_FABS(dt) < GF_R(1e-15)) break;
        }
        w[0] = (GF_R(1.0) - u) * (GF_R(1.0) - t); w[1] = u * (GF_R(1.0) - t); w[2] = u * t; w[3] = (GF_R(1.0) - u) * t;
    }
    {
        int q;
        for (q = 0; q < (v[3] ? 4 : 3); q++) {
            gf_real e = v[3] ? (w[q] < GF_R(0.0) ? -w[q] : GF_R(0.0)) : -w[q];
            if (e > o) o = e;
        }
        if (v[3]) { /* bilinear weights are products: use the parameters' excess */
            gf_real u = w[1] + w[2], t = w[2] + w[3];
            o = gf__moc_max(gf__moc_max(-u, u - GF_R(1.0)), gf__moc_max(-t, t - GF_R(1.0)));
            if (o < GF_R(0.0)) o = GF_R(0.0);
        }
    }
    return o;
}

/* p, psi at (x, y): the hint cell's neighbourhood first, then every cell whose box (grown by a
   quarter of its size) holds the point; the least-outside cell wins (extrapolation up to 1/4 cell,
   for Newton iterates at the boundary). GF_EDOMAIN when none. */
GF__PRIVATE gf_status gf__disc_locate(gf__disc_field *f, gf_real x, gf_real y, gf_real *p, gf_real *psi,
                                      gf_real *vx, gf_real *vy) {
    const gf_moc_node *v[4], *bv[4] = {NULL, NULL, NULL, NULL};
    gf_real w[4], bw[4] = {0, 0, 0, 0}, best = GF_R(1e30);
    int pass, i, c, bi = -1, bc = -1;
    if (f->hb >= 0 && f->hb <= f->rows - 2 && f->hc >= 0 && f->hc < gf__disc_ncell(f, f->hb)) {
        gf__disc_cell(f, f->hb, f->hc, v); /* the last cell first: Newton and FD steps stay in it */
        if (gf__disc_local(v, x, y, w) <= GF_R(0.0)) {
            bi = f->hb;
            bc = f->hc;
            best = GF_R(0.0);
            for (c = 0; c < 4; c++) { bv[c] = v[c]; bw[c] = w[c]; }
        }
    }
    for (pass = 0; pass < 3 && best > GF_R(0.0); pass++) { /* windows of 5 x 7, 21 x 41 cells, all */
        int wb = pass == 0 ? 2 : 10, wc = pass == 0 ? 3 : 20;
        int i0 = pass == 2 ? 0 : f->hb - wb, i1 = pass == 2 ? f->rows - 2 : f->hb + wb;
        if (i0 < 0) i0 = 0;
        if (i1 > f->rows - 2) i1 = f->rows - 2;
        for (i = i0; i <= i1; i++) {
            int nc = gf__disc_ncell(f, i), c0 = pass == 2 ? 0 : f->hc - wc, c1 = pass == 2 ? nc - 1 : f->hc + wc;
            if (c0 < 0) c0 = 0;
            if (c1 > nc - 1) c1 = nc - 1;
            for (c = c0; c <= c1; c++) {
                gf_real xl, xh, yl, yh, g, o;
                int q, m;
                gf__disc_cell(f, i, c, v);
                m = v[3] ? 4 : 3;
                xl = xh = v[0]->x;
                yl = yh = v[0]->y;
                for (q = 1; q < m; q++) {
                    if (v[q]->x < xl) xl = v[q]->x;
                    if (v[q]->x > xh) xh = v[q]->x;
                    if (v[q]->y < yl) yl = v[q]->y;
                    if (v[q]->y > yh) yh = v[q]->y;
                }
                g = GF_R(0.25) * gf__moc_max(xh - xl, yh - yl);
                if (x < xl - g || x > xh + g || y < yl - g || y > yh + g) continue;
                o = gf__disc_local(v, x, y, w);
                if (o < best) {
                    best = o;
                    bi = i;
                    bc = c;
                    for (q = 0; q < 4; q++) { bv[q] = v[q]; bw[q] = w[q]; }
                    if (o <= GF_R(0.0)) break;
                }
            }
            if (best <= GF_R(0.0)) break;
        }
    }
    if (bi < 0 || !(best < GF_R(0.25))) return GF_EDOMAIN;
    f->hb = bi;
    f->hc = bc;
    *p = bw[0] * bv[0]->p + bw[1] * bv[1]->p + bw[2] * bv[2]->p;
    *psi = bw[0] * bv[0]->psi + bw[1] * bv[1]->psi + bw[2] * bv[2]->psi;
    if (bv[3]) {
        *p += bw[3] * bv[3]->p;
        *psi += bw[3] * bv[3]->psi;
    }
    if (vx && vy) { /* the Cartesian velocity is what is continuous: interpolate it, (3.18)/(3.19) */
        int q;
        *vx = *vy = GF_R(0.0);
        for (q = 0; q < (bv[3] ? 4 : 3); q++) {
            gf_real ta = bv[q]->psi - f->eps, tb = bv[q]->psi + f->eps;
            *vx += bw[q] * (bv[q]->v_alpha * GF_COS(ta) + bv[q]->v_beta * GF_COS(tb));
            *vy += bw[q] * (bv[q]->v_alpha * GF_SIN(ta) + bv[q]->v_beta * GF_SIN(tb));
        }
    }
    return GF_OK;
}

/* ---------------------------------------------------------------------------------------------
   The top curve (manual: scene SWITCH)
   ------------------------------------------------------------------------------------------ */
GF__PRIVATE gf_status gf__disc_top_rhs(const gf_rsf *rsf, const gf__moc_k *k, gf_real psi_a, gf_real rho_g,
                                       gf_real th, gf_real lnr, gf_real p, gf_real *dlnr, gf_real *dp) {
    gf_real pb = GF_R(0.0), ga = GF_R(0.0), dpb = GF_R(0.0), dga = GF_R(0.0), psib, psi, r;
    gf_status st = gf_rsf_eval(rsf, th, &pb, &ga);
    if (st != GF_OK) return st;
    st = gf_rsf_rhs(&rsf->par, th, pb, ga, &dpb, &dga); /* (4.51) */
    if (st != GF_OK) return st;
    psib = pb + psi_a * (GF_R(1.0) - th / k->theta_w);
    psi = psib + th;
    r = GF_EXP(lnr);
    *dlnr = GF_COS(psib + k->eps) / GF_SIN(psib + k->eps); /* (4.54) */
    *dp = (GF_R(2.0) * p * k->sphi * (dpb - psi_a / k->theta_w + GF_R(1.0)) +
           rho_g * GF_SIN(psi - k->eps) * r / GF_SIN(psib + k->eps)) / k->cphi; /* (4.12) */
    return GF_OK;
}

GF__PRIVATE gf_status gf__disc_top(const gf_rsf *rsf, const gf__moc_k *k, const gf_moc_disc_params *s, int n,
                                   gf_real *x, gf_real *y, gf_real *p, gf_real *psi) {
    int i, j;
    gf_real rho_g = s->base.rho * s->base.g, lnr = GF_LOG(s->base.r_top), pp, ga = GF_R(0.0), pb = GF_R(0.0);
    gf_real h = k->theta_w / (gf_real)(n * GF__DISC_TOP_SUB);
    gf_status st = gf_rsf_eval(rsf, GF_R(0.0), &pb, &ga);
    if (st != GF_OK) return st;
    pp = s->base.r_top * rho_g * ga / k->sphi; /* p(A) = p_RSF(A), (4.56) */
    for (i = 0; i <= n; i++) {
        gf_real th = k->theta_w * (gf_real)i / (gf_real)n, r = GF_EXP(lnr);
        if (i == n) th = k->theta_w;
        st = gf_rsf_eval(rsf, th, &pb, NULL);
        if (st != GF_OK) return st;
        x[i] = r * GF_COS(th);
        y[i] = i == 0 ? GF_R(0.0) : r * GF_SIN(th);
        p[i] = pp;
        psi[i] = i == 0 ? s->psi_a : (i == n ? k->psi_w : pb + s->psi_a * (GF_R(1.0) - th / k->theta_w) + th);
        if (!GF_ISFINITE(x[i]) || !GF_ISFINITE(y[i]) || !GF_ISFINITE(p[i]) || !(p[i] > GF_R(0.0))) return GF_ENONFINITE;
        if (i == n) break;
        for (j = 0; j < GF__DISC_TOP_SUB; j++) { /* classical RK4 in theta */
            gf_real t0 = th + h * (gf_real)j, a1, b1, a2, b2, a3, b3, a4, b4;
            if ((st = gf__disc_top_rhs(rsf, k, s->psi_a, rho_g, t0, lnr, pp, &a1, &b1)) != GF_OK) return st;
            if ((st = gf__disc_top_rhs(rsf, k, s->psi_a, rho_g, t0 + GF_R(0.5) * h, lnr + GF_R(0.5) * h * a1, pp + GF_R(0.5) * h * b1, &a2, &b2)) != GF_OK) return st;
            if ((st = gf__disc_top_rhs(rsf, k, s->psi_a, rho_g, t0 + GF_R(0.5) * h, lnr + GF_R(0.5) * h * a2, pp + GF_R(0.5) * h * b2, &a3, &b3)) != GF_OK) return st;
            if ((st = gf__disc_top_rhs(rsf, k, s->psi_a, rho_g, gf__moc_max(GF_R(0.0), t0 + h) > k->theta_w ? k->theta_w : t0 + h, lnr + h * a3, pp + h * b3, &a4, &b4)) != GF_OK) return st;
            lnr += h / GF_R(6.0) * (a1 + GF_R(2.0) * (a2 + a3) + a4);
            pp += h / GF_R(6.0) * (b1 + GF_R(2.0) * (b2 + b3) + b4);
        }
    }
    return GF_OK;
}

/* ---------------------------------------------------------------------------------------------
   Discontinuity node (4.78)-(4.93), Newton with a finite-difference Jacobian
   ------------------------------------------------------------------------------------------ */
typedef struct gf__disc_ctx {
    const gf__moc_k *k;
    gf__disc_field *plus;
    gf_moc_disc_type type;            /* GF_MOC_DISC_ALPHA / _BETA */
    gf_real xd, yd, zd, zoff;         /* previous node, its direction zeta, zeta - eta */
    const gf_moc_node *r0, *r1, *r2;  /* row i: nodes 0..2 (P_I between 0 and 1) */
    gf_real s1, s2;                   /* arc from r0 to r1, r2 */
    int hit;                          /* 1: R on the boundary (theta_b), sigma unknown */
    int fixstep;                      /* 1: R at the step tfix along the discontinuity (or, with
                                         hit, where its chord meets the boundary), sigma unknown */
    gf_real tfix;
    gf_real thb, lscale;
    long evals;
} gf__disc_ctx;

typedef struct gf__disc_state {
    gf_real psim, eta, sigma;          /* unknowns */
    gf_real x, y, pp, psip, pm;        /* R, "+" state, p^- */
    gf_real xP, yP, pP, psiP;          /* P_I */
} gf__disc_state;

/* P_I at arc fraction sigma between r0 and r1: quadratic Lagrange in arc length through r0..r2 */
GF__PRIVATE void gf__disc_pi(const gf__disc_ctx *c, gf_real sigma, gf_real *x, gf_real *y, gf_real *p, gf_real *psi) {
    gf_real t = sigma * c->s1, s1 = c->s1, s2 = c->s2;
    gf_real w0 = (t - s1) * (t - s2) / (s1 * s2), w1 = t * (t - s2) / (s1 * (s1 - s2)), w2 = t * (t - s1) / (s2 * (s2 - s1));
    *x = w0 * c->r0->x + w1 * c->r1->x + w2 * c->r2->x;
    *y = w0 * c->r0->y + w1 * c->r1->y + w2 * c->r2->y;
    *p = w0 * c->r0->p + w1 * c->r1->p + w2 * c->r2->p;
    *psi = w0 * c->r0->psi + w1 * c->r1->psi + w2 * c->r2->psi;
}

GF__PRIVATE gf_status gf__disc_residual(gf__disc_ctx *c, gf__disc_state *s, gf_real F[3]) {
    const gf__moc_k *k = c->k;
    gf_real z, dzx, dzy, ch, ex, ey, det, dx, dy, t, sl, G, d2m;
    gf_status st;
    c->evals++;
    gf__disc_pi(c, s->sigma, &s->xP, &s->yP, &s->pP, &s->psiP);
    z = GF_R(0.5) * (c->zd + s->eta + c->zoff); /* averaged direction of the discontinuity chord */
    dzx = GF_COS(z);
    dzy = GF_SIN(z);
    ch = GF_R(0.5) * (s->psiP + s->psim) + (c->type == GF_MOC_DISC_ALPHA ? -k->eps : k->eps);
    ex = GF_COS(ch);
    ey = GF_SIN(ch);
    if (c->fixstep) { /* R = D + t dz with t given (or on the boundary), sl its projection on e */
        t = c->tfix;
        if (c->hit) {
            det = dzy * GF_COS(c->thb) - dzx * GF_SIN(c->thb);
            if (!(GF_FABS(det) > GF_R(1e-12))) return GF_ESINGULAR;
            t = (c->xd * GF_SIN(c->thb) - c->yd * GF_COS(c->thb)) / det;
        }
        s->x = c->xd + t * dzx;
        s->y = c->yd + t * dzy;
        sl = (s->x - s->xP) * ex + (s->y - s->yP) * ey;
    } else { /* D + t dz = P + sl e */
        det = -dzx * ey + dzy * ex;
        if (!(GF_FABS(det) > GF_R(1e-12))) return GF_ESINGULAR;
        dx = s->xP - c->xd;
        dy = s->yP - c->yd;
        t = (-dx * ey + dy * ex) / det;
        sl = (dzx * dy - dzy * dx) / det;
        s->x = c->xd + t * dzx;
        s->y = c->yd + t * dzy;
    }
    /* below the axis: the mirror image (p even, psi odd in y), a smooth extension for the
       finite differences and Newton iterates of a node that ends on the axis */
    st = gf__disc_locate(c->plus, s->x, GF_FABS(s->y), &s->pp, &s->psip, NULL, NULL);
    if (st != GF_OK) return st;
    if (s->y < GF_R(0.0)) s->psip = -s->psip;
    /* (4.88) divided by 2 sin(psi+ - psi-): no trivial root */
    F[0] = GF_COS(s->psip + s->psim - GF_R(2.0) * s->eta) - k->sphi * GF_COS(s->psip - s->psim);
    d2m = GF_SIN(GF_R(2.0) * (s->psim - s->eta));
    if (!(GF_FABS(d2m) > GF_R(1e-9))) return GF_ESINGULAR;
    s->pm = s->pp * GF_SIN(GF_R(2.0) * (s->psip - s->eta)) / d2m; /* (4.83) */
    if (c->type == GF_MOC_DISC_ALPHA) { /* averaged (4.80) */
        G = k->X * GF_SIN(ch + GF_R(2.0) * k->eps) - k->Y * GF_COS(ch + GF_R(2.0) * k->eps);
        F[1] = (k->cphi * (s->pm - s->pP) + k->sphi * (s->pP + s->pm) * (s->psim - s->psiP) - G * sl) / s->pP;
    } else { /* averaged (4.90) */
        G = k->Y * GF_COS(ch - GF_R(2.0) * k->eps) - k->X * GF_SIN(ch - GF_R(2.0) * k->eps);
        F[1] = (k->cphi * (s->pm - s->pP) - k->sphi * (s->pP + s->pm) * (s->psim - s->psiP) - G * sl) / s->pP;
    }
    F[2] = c->hit ? (s->y * GF_COS(c->thb) - s->x * GF_SIN(c->thb)) / c->lscale : GF_R(0.0);
    if (c->fixstep) F[2] = ((s->x - s->xP) * ey - (s->y - s->yP) * ex) / c->lscale; /* R on the chord from P_I */
    if (!GF_ISFINITE(F[0]) || !GF_ISFINITE(F[1]) || !GF_ISFINITE(F[2]) || !GF_ISFINITE(s->pm)) return GF_ENONFINITE;
    return GF_OK;
}

/* 3x3 (or 2x2) solve by Gaussian elimination with partial pivoting */
GF__PRIVATE gf_status gf__disc_solve(int m, gf_real A[9], gf_real b[3]) {
    int i, j, q;
    for (i = 0; i < m; i++) {
        int pv = i;
        for (j = i + 1; j < m; j++)
            if (GF_FABS(A[j * 3 + i]) > GF_FABS(A[pv * 3 + i])) pv = j;
        if (!(GF_FABS(A[pv * 3 + i]) > GF_R(0.0))) return GF_ESINGULAR;
        if (pv != i) {
            for (q = 0; q < m; q++) { gf_real t = A[i * 3 + q]; A[i * 3 + q] = A[pv * 3 + q]; A[pv * 3 + q] = t; }
            { gf_real t = b[i]; b[i] = b[pv]; b[pv] = t; }
        }
        for (j = i + 1; j < m; j++) {
            gf_real f = A[j * 3 + i] / A[i * 3 + i];
            for (q = i; q < m; q++) A[j * 3 + q] -= f * A[i * 3 + q];
            b[j] -= f * b[i];
        }
    }
    for (i = m - 1; i >= 0; i--) {
        gf_real v = b[i];
        for (q = i + 1; q < m; q++) v -= A[i * 3 + q] * b[q];
        b[i] = v / A[i * 3 + i];
    }
    return GF_OK;
}

GF__PRIVATE gf_status gf__disc_node(gf__disc_ctx *c, gf__disc_state *s, gf_real tol, int max_iter, int *iters) {
    int it, m = (c->hit || c->fixstep) ? 3 : 2, q;
    gf_real F[3], Fq[3], A[9], b[3], hs[3];
    gf_status st;
    hs[0] = hs[1] = GF_R(1e-7);
    hs[2] = GF_R(1e-7);
#ifdef GRANFLOW_REAL_FLOAT
    hs[0] = hs[1] = hs[2] = GF_R(3e-3);
#endif
    *iters = 0;
    if (!c->hit && !c->fixstep) { /* nearly parallel chords: a long step can leave the "+" field; shorten it */
        for (it = 0; it < 40; it++) {
            if (gf__disc_residual(c, s, F) == GF_OK) break;
            s->sigma *= GF_R(0.5);
        }
    }
    for (it = 1; it <= max_iter; it++) {
        gf_real e = GF_R(0.0);
        if ((st = gf__disc_residual(c, s, F)) != GF_OK) return st;
        /* residual test too: the interpolated "+" state is only continuous across cell edges,
           where Newton with a finite-difference Jacobian can stall at rounding level */
        if (it > 1 && GF_FABS(F[0]) <= GF_R(0.01) * tol && GF_FABS(F[1]) <= GF_R(0.1) * tol &&
            GF_FABS(F[2]) <= GF_R(0.1) * tol) {
            *iters = it - 1;
            return GF_OK;
        }
        for (q = 0; q < m; q++) { /* finite-difference Jacobian of the full residual */
            gf__disc_state t = *s;
            int r;
            if (q == 0) t.psim += hs[0];
            else if (q == 1) t.eta += hs[1];
            else t.sigma += hs[2];
            if ((st = gf__disc_residual(c, &t, Fq)) != GF_OK) return st;
            for (r = 0; r < m; r++) A[r * 3 + q] = (Fq[r] - F[r]) / hs[q];
        }
        for (q = 0; q < m; q++) b[q] = -F[q];
        if ((st = gf__disc_solve(m, A, b)) != GF_OK) return st;
        for (q = 0; q < 2; q++) {
            if (b[q] > GF_R(0.1)) b[q] = GF_R(0.1);
            if (b[q] < GF_R(-0.1)) b[q] = GF_R(-0.1);
        }
        { /* backtracking: the chords meet at a small angle, so a full step can carry R out of
             the "+" field; halve it until the residual can be evaluated */
            int bt;
            for (bt = 0; bt < 30; bt++) {
                gf__disc_state t = *s;
                t.psim += b[0];
                t.eta += b[1];
                if (m == 3) {
                    t.sigma += b[2];
                    if (t.sigma < GF_R(1e-9)) t.sigma = GF_R(1e-9);
                }
                if (gf__disc_residual(c, &t, Fq) == GF_OK) break;
                for (q = 0; q < m; q++) b[q] *= GF_R(0.5);
            }
        }
        s->psim += b[0];
        s->eta += b[1];
        e = gf__moc_max(GF_FABS(b[0]), GF_FABS(b[1]));
        if (m == 3) {
            s->sigma += b[2];
            if (s->sigma < GF_R(1e-9)) s->sigma = GF_R(1e-9);
            e = gf__moc_max(e, GF_FABS(b[2]));
        }
        *iters = it;
        if (e <= tol) {
            st = gf__disc_residual(c, s, F); /* the stored state is the one of the last residual */
            if (st != GF_OK) return st;
            return GF_OK;
        }
    }
    return GF_ENOCONV;
}

/* ---------------------------------------------------------------------------------------------
   The tracker
   ------------------------------------------------------------------------------------------ */
typedef struct gf__disc_run {
    gf_moc_disc *d;
    const gf__moc_k *k;
    int n, max_rows, max_strips;
    gf_moc_node *pool;     /* strip nodes */
    size_t pool_cap, pool_used;
    int cap_disc, cap_prof;
    gf_real target, ctol;
    gf_real *arc;          /* n+1 reals: arc lengths of a row */
    int *rlen;             /* the valid nodes of every pool row (gf_moc_disc_strip.row_nodes) */
    size_t rlen_used;
    int max_iter, velocity;
    int robust;            /* the robust layout of a strip that the standard one cannot finish */
} gf__disc_run;

GF__PRIVATE gf_moc_node gf__disc_mk(gf_real x, gf_real y, gf_real p, gf_real psi) {
    gf_moc_node o;
    o.x = x; o.y = y; o.p = p; o.psi = psi; o.v_alpha = o.v_beta = GF_R(0.0);
    return o;
}

GF__PRIVATE void gf__disc_wn(const gf_moc_node *a, gf__moc_wn *w) {
    memset(w, 0, sizeof *w);
    w->x = a->x; w->y = a->y; w->p = a->p; w->psi = a->psi;
    w->va = a->v_alpha; w->vb = a->v_beta;
}

/* (v_alpha, v_beta) of a Cartesian velocity at psi, (3.18)/(3.19) inverted (det sin 2eps = cos phi) */
GF__PRIVATE void gf__disc_vab(const gf__moc_k *k, gf_real psi, gf_real vx, gf_real vy, gf_real *va, gf_real *vb) {
    gf_real ta = psi - k->eps, tb = psi + k->eps;
    *va = (vx * GF_SIN(tb) - vy * GF_COS(tb)) / k->s2e;
    *vb = (vy * GF_COS(ta) - vx * GF_SIN(ta)) / k->s2e;
}

/* velocity of the "+" field at (x, y) (mirror below the axis), as components at psi */
GF__PRIVATE gf_status gf__disc_vplus(const gf__moc_k *k, gf__disc_field *f, gf_real x, gf_real y, gf_real psi,
                                     gf_real *va, gf_real *vb) {
    gf_real p, ps, vx = GF_R(0.0), vy = GF_R(0.0);
    gf_status st = gf__disc_locate(f, x, GF_FABS(y), &p, &ps, &vx, &vy);
    if (st != GF_OK) return st;
    if (y < GF_R(0.0)) vy = -vy;
    gf__disc_vab(k, psi, vx, vy, va, vb);
    return GF_ISFINITE(*va) && GF_ISFINITE(*vb) ? GF_OK : GF_ENONFINITE;
}

GF__PRIVATE gf_status gf__disc_fail(gf__disc_run *run, gf_status st, int strip, int row, const char *what) {
    run->d->fail_strip = strip;
    run->d->fail_row = row;
    gf__why(run->d->why, "%s at strip %d, row %d: %s", what, strip, row, gf_status_string(st));
    return st;
}

/* append a profile entry (wall or axis); truncate entries below x_cut first (x_cut < 0: none) */
GF__PRIVATE gf_status gf__disc_prof(gf__disc_run *run, int wall, gf_real x_cut, const gf_moc_node *nd) {
    gf_moc_node *a = wall ? run->d->wall : run->d->axis;
    int *cnt = wall ? &run->d->n_wall : &run->d->n_axis;
    if (x_cut >= GF_R(0.0))
        while (*cnt > 0 && a[*cnt - 1].x < x_cut) (*cnt)--;
    if (!nd) return GF_OK;
    if (*cnt >= run->cap_prof) return GF_ETOOSMALL;
    a[(*cnt)++] = *nd;
    return GF_OK;
}

GF__PRIVATE gf_status gf__disc_add(gf__disc_run *run, const gf__disc_state *s, gf_moc_disc_type type, int strip, int iters) {
    gf_moc_disc *d = run->d;
    gf_moc_disc_node *o;
    gf_real a1, b1, a2, b2, sc;
    if (d->n_disc >= run->cap_disc) return GF_ETOOSMALL;
    o = &d->disc[d->n_disc++];
    o->x = s->x; o->y = s->y; o->eta = s->eta;
    o->p_plus = s->pp; o->psi_plus = s->psip; o->p_minus = s->pm; o->psi_minus = s->psim;
    o->type = type; o->strip = strip; o->iterations = iters;
    gf_moc_disc_tractions(s->pp, s->psip, d->par.base.phi, s->eta, &a1, &b1);
    gf_moc_disc_tractions(s->pm, s->psim, d->par.base.phi, s->eta, &a2, &b2);
    sc = gf__moc_max(GF_FABS(a1), GF_FABS(a2));
    sc = gf__moc_max(GF_FABS(a1 - a2), GF_FABS(b1 - b2)) / sc;
    if (sc > d->max_rel_traction) d->max_rel_traction = sc;
    return GF_OK;
}

/* The corner state: "-" side of a discontinuity of `type` leaving a boundary point with "+"
   state (pp, psip); boundary psi_b. Closed-form (4.94) and (4.83); the forward direction zeta
   (into the hopper) is returned with zoff = zeta - eta. GF_EUNSUPPORTED for a fan. */
GF__PRIVATE gf_status gf__disc_corner(const gf__moc_k *k, gf_moc_disc_type type, gf_real x, gf_real y, gf_real pp,
                                      gf_real psip, gf_real psib, gf__disc_state *s, gf_real *zeta,
                                      gf_real *zoff, char *why) {
    gf_real d = psip - psib, ac = GF_ACOS(k->sphi * GF_COS(d)), z, dzx, dzy;
    /* alpha type from the axis: a discontinuity iff psi+ > psi- (the "-" alpha-lines catch it up);
       beta type from the wall: iff psi+ < psi- (mirror image); otherwise a fan */
    if ((type == GF_MOC_DISC_ALPHA && !(d > GF_R(0.0))) || (type == GF_MOC_DISC_BETA && !(d < GF_R(0.0)))) {
        gf__why(why, "psi+ - psi_b = %g rad at the %s point (%g, %g): a fan, not a discontinuity",
                (double)d, type == GF_MOC_DISC_ALPHA ? "axis" : "wall", (double)x, (double)y);
        return GF_EUNSUPPORTED;
    }
    s->eta = GF_R(0.5) * (psip + psib) + (type == GF_MOC_DISC_ALPHA ? GF_R(0.5) : GF_R(-0.5)) * ac; /* (4.94) */
    s->psim = psib;
    s->psip = psip;
    s->pp = pp;
    s->x = x;
    s->y = y;
    s->pm = pp * GF_SIN(GF_R(2.0) * (psip - s->eta)) / GF_SIN(GF_R(2.0) * (psib - s->eta)); /* (4.83) */
    s->sigma = GF_R(1.0);
    z = s->eta + GF_PI / GF_R(2.0);
    dzx = GF_COS(z);
    dzy = GF_SIN(z);
    /* into the hopper: from the axis y grows; from the wall towards the axis */
    if ((type == GF_MOC_DISC_ALPHA && dzy < GF_R(0.0)) ||
        (type == GF_MOC_DISC_BETA && dzy * k->ctw - dzx * k->stw > GF_R(0.0)))
        z += GF_PI;
    *zeta = z;
    *zoff = z - s->eta;
    if (!GF_ISFINITE(s->pm) || !(s->pm > GF_R(0.0))) {
        gf__why(why, "corner (%g, %g): p- = %g", (double)x, (double)y, (double)s->pm);
        return GF_EDOMAIN;
    }
    return GF_OK;
}

/* Redistribute a row (a characteristic from the discontinuity to the boundary) of L + 1 nodes
   onto m + 1 nodes: first gap f1 of its arc length, the others equal; quadratic interpolation in
   arc length (x, y, p, psi, velocity), ends kept (a row of two nodes: linear); scratch holds
   L + 1 nodes. Used while the steps along the discontinuity grow from the corner (see the
   manual) and for a row that ends on the other boundary. */
GF__PRIVATE void gf__disc_resample(gf_moc_node *row, int L, int m, gf_moc_node *scr, gf_real *arc, gf_real f1) {
    int c, j = 0;
    arc[0] = GF_R(0.0);
    for (c = 1; c <= L; c++)
        arc[c] = arc[c - 1] + GF_SQRT((row[c].x - row[c - 1].x) * (row[c].x - row[c - 1].x) +
                                      (row[c].y - row[c - 1].y) * (row[c].y - row[c - 1].y));
    for (c = 0; c <= L; c++) scr[c] = row[c];
    row[m] = scr[L];
    for (c = 1; c < m; c++) {
        /* the first gap is f1 of the row, the others equal */
        gf_real t = arc[L] * (f1 + (GF_R(1.0) - f1) * (gf_real)(c - 1) / (gf_real)(m - 1)), s0, s1, s2, w0, w1, w2;
        int a;
        if (L < 2) { /* two nodes: linear */
            gf_real u = arc[1] > GF_R(0.0) ? t / arc[1] : GF_R(0.0);
            row[c].x = scr[0].x + u * (scr[1].x - scr[0].x);
            row[c].y = scr[0].y + u * (scr[1].y - scr[0].y);
            row[c].p = scr[0].p + u * (scr[1].p - scr[0].p);
            row[c].psi = scr[0].psi + u * (scr[1].psi - scr[0].psi);
            row[c].v_alpha = scr[0].v_alpha + u * (scr[1].v_alpha - scr[0].v_alpha);
            row[c].v_beta = scr[0].v_beta + u * (scr[1].v_beta - scr[0].v_beta);
            continue;
        }
        while (j < L - 1 && arc[j + 1] < t) j++;
        a = j == 0 ? 0 : (j >= L - 1 ? L - 2 : j - 1 + (t - arc[j] > arc[j + 1] - t ? 1 : 0));
        if (a > L - 2) a = L - 2;
        s0 = arc[a]; s1 = arc[a + 1]; s2 = arc[a + 2];
        w0 = (t - s1) * (t - s2) / ((s0 - s1) * (s0 - s2));
        w1 = (t - s0) * (t - s2) / ((s1 - s0) * (s1 - s2));
        w2 = (t - s0) * (t - s1) / ((s2 - s0) * (s2 - s1));
        row[c].x = w0 * scr[a].x + w1 * scr[a + 1].x + w2 * scr[a + 2].x;
        row[c].y = w0 * scr[a].y + w1 * scr[a + 1].y + w2 * scr[a + 2].y;
        row[c].p = w0 * scr[a].p + w1 * scr[a + 1].p + w2 * scr[a + 2].p;
        row[c].psi = w0 * scr[a].psi + w1 * scr[a + 1].psi + w2 * scr[a + 2].psi;
        row[c].v_alpha = w0 * scr[a].v_alpha + w1 * scr[a + 1].v_alpha + w2 * scr[a + 2].v_alpha;
        row[c].v_beta = w0 * scr[a].v_beta + w1 * scr[a + 1].v_beta + w2 * scr[a + 2].v_beta;
    }
}

/* The march state of one strip (gf__disc_strip and its phases): the boundary region, the
   discontinuity node's context, the thesis velocity constants, the corner row length delta, the
   target step, the previous discontinuity node (position, direction, eta, psi-, step) and the
   valid nodes of each row (len: m + 1, or fewer where a row ended early). */
typedef struct gf__disc_walk {
    gf__moc_region rg;
    gf__disc_ctx cx;
    gf__moc_k kv;
    gf_moc_disc_type type;
    int si;
    int *len;
    gf_real delta, target;
    gf_real xd, yd, zprev, etaprev, psimprev, step_prev, sigma_prev;
} gf__disc_walk;

/* signed distance past the boundary line of angle theta_w (wall) or 0 (axis) through the apex
   (> 0 outside the hopper) */
GF__PRIVATE gf_real gf__disc_past(const gf__moc_k *k, int wall, gf_real x, gf_real y) {
    return wall ? y * k->ctw - x * k->stw : -y;
}

/* distance from the last discontinuity node along its direction to the boundary the
   discontinuity ends on (the strip's OTHER boundary); 0 when it points away */
GF__PRIVATE gf_real gf__disc_to_end(const gf__moc_k *k, const gf__disc_walk *w) {
    gf_real ctb = w->rg.wall ? GF_R(1.0) : k->ctw, stb = w->rg.wall ? GF_R(0.0) : k->stw;
    gf_real den = GF_SIN(w->zprev) * ctb - GF_COS(w->zprev) * stb;
    return GF_FABS(den) > GF_R(1e-12) ? (w->xd * stb - w->yd * ctb) / den : GF_R(0.0);
}

/* Strip phase 1 (plan): the boundary region, row 0 (a short row from the corner carrying its
   "-" state, length delta = corner_size r_corner) and the discontinuity node's context. */
GF__PRIVATE gf_status gf__disc_strip_start(gf__disc_run *run, int si, gf_moc_disc_type type, const gf__disc_state *cs,
                                           gf_real zeta0, gf_real zoff, gf_real r_corner, gf__disc_field *plus,
                                           gf_moc_node *nodes, gf__disc_walk *w) {
    const gf__moc_k *k = run->k;
    gf_moc_disc *d = run->d;
    gf__moc_region *rg = &w->rg;
    int m = run->n, c;
    gf_status st;
    gf_real x0, y0, cc, sc, L, ch, ctb, stb;
    memset(w, 0, sizeof *w);
    w->type = type;
    w->si = si;
    w->delta = d->cfg.corner_size * r_corner;
    w->zprev = zeta0;
    /* the target step scales with the corner's distance from the apex (self-similar regions) */
    w->target = run->target * r_corner / d->par.base.r_top;
    w->sigma_prev = GF_R(1.0);
    w->kv = *k; /* velocity: the thesis's first-order (4.59)-(4.65) in the strips */
    w->kv.vscheme = GF_MOC_VEL_THESIS;
    w->xd = cs->x;
    w->yd = cs->y;
    w->etaprev = cs->eta;
    w->psimprev = cs->psim;
    rg->index = si;
    rg->wall = (type == GF_MOC_DISC_BETA);
    rg->f_alpha = rg->wall;
    rg->theta_b = rg->wall ? k->theta_w : GF_R(0.0);
    rg->psi_b = rg->wall ? k->psi_w : GF_R(0.0);
    /* row 0: a short row from the corner carrying the corner's "-" state */
    x0 = cs->x + w->delta * GF_COS(zeta0);
    y0 = cs->y + w->delta * GF_SIN(zeta0);
    ch = cs->psim + (type == GF_MOC_DISC_ALPHA ? k->eps : -k->eps); /* row family */
    ctb = rg->wall ? k->ctw : GF_R(1.0);
    stb = rg->wall ? k->stw : GF_R(0.0);
    cc = GF_COS(ch);
    sc = GF_SIN(ch);
    L = (x0 * stb - y0 * ctb) / (sc * ctb - cc * stb); /* chord to the boundary */
    /* the row family along the boundary (phi_w = phi: psi_w - eps = theta_w, the wall is an
       alpha-line; fuzz_moc_trans wall-is-a-characteristic) gives no chord: L = inf, or far
       longer than the corner's distance from the apex (the chord of a corner row is of the
       order of delta) */
    if (!(GF_FABS(L) <= r_corner))
        return gf__disc_fail(run, GF_EDOMAIN, si, 0, "corner row: its family runs along the boundary, no chord");
    for (c = 0; c <= m; c++) {
        gf_real f = (gf_real)c / (gf_real)m;
        nodes[c] = gf__disc_mk(x0 + f * L * cc, y0 + f * L * sc, cs->pm, cs->psim);
    }
    if (!rg->wall) nodes[m].y = GF_R(0.0);
    nodes[m].psi = rg->psi_b;
    w->xd = x0;
    w->yd = y0;
    if (run->velocity) { /* the corner's velocity, continuous across the discontinuity (sec. 4.8.2) */
        gf_real va = GF_R(0.0), vb = GF_R(0.0);
        st = gf__disc_vplus(k, plus, cs->x, cs->y, cs->psim, &va, &vb);
        if (st != GF_OK) return gf__disc_fail(run, st, si, 0, "corner velocity");
        for (c = 0; c <= m; c++) {
            nodes[c].v_alpha = va;
            nodes[c].v_beta = vb;
        }
    }
    gf__disc_prof(run, rg->wall, -GF_R(1.0), &nodes[m]);
    w->cx.k = k;
    w->cx.plus = plus;
    w->cx.type = type;
    w->cx.zoff = zoff;
    w->cx.thb = rg->wall ? GF_R(0.0) : k->theta_w; /* the discontinuity ends on the OTHER boundary */
    w->cx.lscale = r_corner;
    return GF_OK;
}

/* A discontinuity node with the step along the discontinuity prescribed (tfix; with cx->hit,
   where its chord meets the boundary) and sigma the third unknown (gf__disc_residual): well
   conditioned where the discontinuity and the chord from P_I meet at a small angle (a weak
   discontinuity tends to a characteristic), where intersecting them is not. sigma must stay in
   the first gap (up to 1.5 for the boundary node). *s is changed only on success. */
GF__PRIVATE gf_status gf__disc_node_fixed(gf__disc_run *run, gf__disc_ctx *cx, gf__disc_state *s, gf_real tfix,
                                          int *it) {
    gf__disc_state f = *s;
    gf_status st;
    int it2 = 0;
    cx->fixstep = 1;
    cx->tfix = tfix;
    st = gf__disc_node(cx, &f, run->ctol, run->max_iter, &it2);
    cx->fixstep = 0;
    *it += it2;
    if (st == GF_OK && !(f.sigma > GF_R(0.0) && f.sigma <= (cx->hit ? GF_R(1.5) : GF_R(1.0)))) st = GF_EDOMAIN;
    if (st == GF_OK) *s = f;
    return st;
}

/* The discontinuity node that meets the other boundary: sigma becomes the third unknown, R on
   the boundary (the prescribed-step form as the fallback). 1 with *s the node when it converged
   inside (0, 1.5] of sigma, else 0 (st the solver's status). */
GF__PRIVATE int gf__disc_strip_hit(gf__disc_run *run, gf__disc_walk *w, gf_real sigma, gf_status st0,
                                   gf__disc_state *s, int *it, gf_status *st) {
    gf__disc_state h = *s, h0;
    int it2 = 0, tries;
    /* start from the sigma that puts R on the boundary along the previous direction, the step
       being about proportional to sigma (the robust layout's approach to the boundary lets it
       start beyond sigma) */
    gf_real tw = gf__disc_to_end(run->k, w);
    if (st0 == GF_EDOMAIN) { h.psim = w->psimprev; h.eta = w->etaprev; }
    h.sigma = sigma;
    if (tw > GF_R(0.0) && w->step_prev > GF_R(0.0)) h.sigma = w->sigma_prev * tw / w->step_prev;
    if (h.sigma > sigma && !run->robust) h.sigma = sigma;
    if (h.sigma > GF_R(1.4)) h.sigma = GF_R(1.4);
    for (tries = 0; tries < 40; tries++) { /* back off while the start lies outside the "+" field */
        gf_real Ft[3];
        gf__disc_state t = h;
        w->cx.hit = 1;
        if (gf__disc_residual(&w->cx, &t, Ft) == GF_OK) break;
        h.sigma *= GF_R(0.7);
    }
    w->cx.hit = 1;
    h0 = h;
    *st = gf__disc_node(&w->cx, &h, run->ctol, run->max_iter, &it2);
    *it += it2;
    if (*st == GF_OK && !(h.sigma > GF_R(0.0) && h.sigma <= GF_R(1.5))) *st = GF_EDOMAIN;
    if (*st != GF_OK) {
        h = h0;
        *st = gf__disc_node_fixed(run, &w->cx, &h, GF_R(0.0), it);
        if (*st != GF_OK) return 0;
    }
    *s = h;
    return 1;
}

/* A discontinuity node within GF__DISC_SNAP target steps of its end boundary (the axis when
   axis_end, else the wall; out < 0 its signed distance) taken as the corner there: moved onto
   the boundary, its "+" state located there, eta re-solved from (4.88) with psi- kept (the root
   next to the node's eta, modulo pi) and p- from (4.83), so that the jump conditions hold to
   rounding at the corner. 1 with *s changed, 0 (s unchanged) where that fails. */
GF__PRIVATE int gf__disc_snap(gf__disc_ctx *cx, const gf__moc_k *k, int axis_end, gf_real out, gf__disc_state *s) {
    gf__disc_state h = *s;
    gf_real a, best = GF_R(0.0), dbest = GF_R(1e30), d2m;
    int r;
    if (axis_end) h.y = GF_R(0.0);
    else {
        h.x += out * k->stw;
        h.y -= out * k->ctw;
    }
    if (gf__disc_locate(cx->plus, h.x, GF_FABS(h.y), &h.pp, &h.psip, NULL, NULL) != GF_OK) return 0;
    a = k->sphi * GF_COS(h.psip - h.psim);
    if (!(GF_FABS(a) <= GF_R(1.0))) return 0;
    a = GF_ACOS(a);
    for (r = -1; r <= 1; r += 2) {
        gf_real e = GF_R(0.5) * (h.psip + h.psim + (gf_real)r * a);
        e += GF_PI * GF_FLOOR((s->eta - e) / GF_PI + GF_R(0.5)); /* eta is defined modulo pi */
        if (GF_FABS(e - s->eta) < dbest) {
            dbest = GF_FABS(e - s->eta);
            best = e;
        }
    }
    h.eta = best;
    d2m = GF_SIN(GF_R(2.0) * (h.psim - h.eta));
    if (!(GF_FABS(d2m) > GF_R(1e-9))) return 0;
    h.pm = h.pp * GF_SIN(GF_R(2.0) * (h.psip - h.eta)) / d2m; /* (4.83) */
    if (!(h.pm > GF_R(0.0))) return 0;
    *s = h;
    return 1;
}

/* Strip phase 2: the discontinuity node of row i+1 from row `row` (P_I control, Newton, and the
   boundary hit); *hitting = 1 when it is the node on the other boundary. The node is the
   intersection of the discontinuity's chord with the chord from P_I; where they meet at a small
   angle (a weak discontinuity, nearly a characteristic) the step along it is prescribed instead
   (gf__disc_node_fixed): first in the robust layout, as the fallback in the standard one. A node
   that cannot be found once the discontinuity is below the outlet (r < r_out) ends the strip
   there (*outlet = 1, no node). */
GF__PRIVATE gf_status gf__disc_strip_node(gf__disc_run *run, gf__disc_walk *w, int i, const gf_moc_node *row,
                                          gf__disc_state *s, int *hitting, int *it, int *outlet) {
    const gf__moc_k *k = run->k;
    gf_moc_disc *d = run->d;
    int m = run->n, lin = m < 2 || w->len[i] < 3;
    gf_real sigma, sconv, want;
    gf_status st = GF_ENOCONV;
    gf__disc_ctx *cx = &w->cx;
    *hitting = 0;
    cx->xd = w->xd;
    cx->yd = w->yd;
    cx->zd = w->zprev;
    cx->r0 = row;
    cx->r1 = row + 1;
    cx->r2 = row + (lin ? 1 : 2);
    cx->s1 = GF_SQRT((row[1].x - row[0].x) * (row[1].x - row[0].x) + (row[1].y - row[0].y) * (row[1].y - row[0].y));
    cx->s2 = cx->s1 + GF_SQRT((cx->r2->x - row[1].x) * (cx->r2->x - row[1].x) + (cx->r2->y - row[1].y) * (cx->r2->y - row[1].y));
    if (lin) cx->s2 = GF_R(2.0) * cx->s1; /* linear */
    /* P_I control: the chord from P_I meets the discontinuity at the small angle conv, so the
       step is about sigma s1 / sin(conv); aim at min(target, 1.5 x the last step) */
    {
        gf_real ca = w->psimprev + (w->type == GF_MOC_DISC_ALPHA ? -k->eps : k->eps);
        sconv = GF_FABS(GF_SIN(w->zprev - ca));
        want = w->step_prev > GF_R(0.0) ? GF_R(1.5) * w->step_prev : GF_R(2.0) * w->delta;
        if (want > w->target) want = w->target;
        sigma = cx->s1 > GF_R(0.0) ? want * sconv / cx->s1 : GF_R(1.0);
        if (sigma > GF_R(1.0)) sigma = GF_R(1.0);
        if (sigma < GF_R(1e-9)) sigma = GF_R(1e-9);
    }
    memset(s, 0, sizeof *s);
    s->psim = w->psimprev;
    s->eta = w->etaprev;
    s->sigma = sigma;
    cx->hit = 0;
    if (run->robust && sconv < GF_R(0.1)) st = gf__disc_node_fixed(run, cx, s, want, it);
    if (st != GF_OK) {
        gf__disc_state s0 = *s;
        int it2 = 0;
        st = gf__disc_node(cx, s, run->ctol, run->max_iter, &it2);
        *it += it2;
        if (st != GF_OK && st != GF_EDOMAIN) {
            *s = s0;
            st = gf__disc_node_fixed(run, cx, s, want, it);
        }
    }
    /* past the other boundary: solve the corner with sigma as the third unknown */
    if (st == GF_OK || st == GF_EDOMAIN) {
        gf_real out = w->rg.wall ? -s->y : (s->y * k->ctw - s->x * k->stw);
        int normal_ok = st == GF_OK;
        /* past the boundary, or so close that the last step would be degenerate: within 0.3 of
           the target step or of twice this node's step, the smaller (a step_ratio far above
           the steps the P_I control reaches sent every node into the three-unknown corner
           solve: max_iter wasted Newton iterations a node, fuzz_moc_trans step_ratio 71) */
        gf_real near = GF_R(2.0) * GF_SQRT((s->x - w->xd) * (s->x - w->xd) + (s->y - w->yd) * (s->y - w->yd));
        /* the robust layout also when the boundary lies within three such steps ahead (steps
           that shrink with the distance to it would never reach it) */
        gf_real tw = run->robust ? gf__disc_to_end(k, w) : GF_R(0.0);
        if (st == GF_EDOMAIN || (tw > GF_R(0.0) && tw < GF_R(3.0) * near) ||
            out > GF_R(-0.3) * (near < w->target ? near : w->target)) {
            if (gf__disc_strip_hit(run, w, sigma, st, s, it, &st)) *hitting = 1;
            else if (normal_ok && out <= GF_R(0.0)) { /* near but not past: keep the plain step */
                st = GF_OK;
                cx->hit = 0;
                /* ... unless it is within GF__DISC_SNAP target steps of the boundary: a
                   discontinuity whose rows collapse onto the boundary it approaches takes steps
                   in proportion to its distance from it and never reaches it (the corner
                   discontinuity of a wide transition scene reaching the axis, its rows ending
                   on the axis at once); the node is the corner, moved onto the boundary */
                if (run->robust && out > -GF__DISC_SNAP * w->target) *hitting = gf__disc_snap(cx, k, w->rg.wall, out, s);
            }
        }
    }
    d->disc_iterations += *it;
    d->disc_evals += cx->evals; /* residual evaluations (point locations) of this node */
    cx->evals = 0;
    if (st != GF_OK && GF_SQRT(w->xd * w->xd + w->yd * w->yd) < d->par.base.r_out) {
        *outlet = 1;
        return GF_OK;
    }
    if (st != GF_OK) return gf__disc_fail(run, st, w->si, i + 1, "discontinuity node");
    if (*hitting && w->rg.wall) s->y = GF_R(0.0); /* exactly on the boundary */
    return GF_OK;
}

/* A row ends where it crosses the OTHER boundary (the strip's field beyond it is not the
   solution; the next discontinuity lies on this side): the crossing between node c-1 (inside)
   and the computed R (outside) by linear interpolation, then the row 0..c redistributed over
   m + 1 nodes at equal arcs (gf__disc_resample); no boundary node. */
GF__PRIVATE void gf__disc_row_cross(gf__disc_run *run, const gf__disc_walk *w, gf_moc_node *nx, int c,
                                    const gf__moc_wn *R) {
    const gf__moc_k *k = run->k;
    gf_moc_node a = nx[c - 1];
    gf_real da = gf__disc_past(k, !w->rg.wall, a.x, a.y), db = gf__disc_past(k, !w->rg.wall, R->x, R->y);
    gf_real t = da / (da - db);
    nx[c].x = a.x + t * (R->x - a.x);
    nx[c].y = w->rg.wall ? GF_R(0.0) : a.y + t * (R->y - a.y); /* a wall strip's other boundary: the axis */
    nx[c].p = a.p + t * (R->p - a.p);
    nx[c].psi = a.psi + t * (R->psi - a.psi);
    nx[c].v_alpha = a.v_alpha + t * (R->va - a.v_alpha);
    nx[c].v_beta = a.v_beta + t * (R->vb - a.v_beta);
    gf__disc_resample(nx, c, run->n, nx + (run->n + 1), run->arc, GF_R(1.0) / (gf_real)run->n);
}

/* Strip phase 3 (march): row i+1 after its discontinuity node nx[0]: interior node (i+1, c) from
   (i, c+1) along the cross family and (i+1, c-1) along the row (c < len[i] - 1: a shorter row
   above ends this one too), then the boundary node (gf__disc_strip_row_end). A node that cannot
   be computed BELOW the outlet (r < r_out) ends the row there; one that crosses the other
   boundary ends it on the crossing (gf__disc_row_cross); any other failure stops the march.
   len[i+1]: m (full so far: the boundary node follows), m + 1 (ended on the other boundary) or
   the nodes kept. */
GF__PRIVATE gf_status gf__disc_strip_row(gf__disc_run *run, gf__disc_walk *w, int i, const gf_moc_node *row,
                                         gf_moc_node *nx) {
    const gf__moc_k *k = run->k;
    gf_moc_disc *d = run->d;
    int m = run->n, c, it, alpha = w->type == GF_MOC_DISC_ALPHA;
    gf__moc_wn F, O, S, R;
    gf_status st;
    for (c = 1; c < m && c + 1 < w->len[i]; c++) {
        gf__disc_wn(&row[c + 1], &F);
        gf__disc_wn(&nx[c - 1], &O);
        gf__disc_wn(&row[c], &S);
        memset(&R, 0, sizeof R);
        if (alpha) st = gf__moc_interior_node(k, &F, &O, &S, &R, &it);
        else st = gf__moc_interior_node(k, &O, &F, &S, &R, &it);
        if (st == GF_OK && run->velocity) /* (4.59)-(4.62) with the chords s_alpha = R.sf, s_beta = R.so */
            st = alpha ? gf__moc_vel_interior(&w->kv, &F, &O, &R, R.sf, R.so, 0, 0, 0, 0)
                       : gf__moc_vel_interior(&w->kv, &O, &F, &R, R.sf, R.so, 0, 0, 0, 0);
        if (st == GF_OK && !gf__moc_inside(k, &R)) {
            if (R.p > GF_R(0.0) && R.x > GF_R(0.0) && gf__disc_past(k, !w->rg.wall, R.x, R.y) > GF_R(0.0)) {
                if (c == 1) { /* the discontinuity node is on (next to) the other boundary: it alone */
                    w->len[i + 1] = 1;
                    return GF_OK;
                }
                gf__disc_row_cross(run, w, nx, c, &R);
                w->len[i + 1] = m + 1;
                return GF_OK;
            }
            st = GF_EDOMAIN;
        }
        if (st != GF_OK) {
            gf_real r_out = d->par.base.r_out;
            if (!(GF_SQRT(O.x * O.x + O.y * O.y) < r_out ||
                  (GF_ISFINITE(R.x) && GF_ISFINITE(R.y) && GF_SQRT(R.x * R.x + R.y * R.y) < r_out)))
                return gf__disc_fail(run, st, w->si, i + 1, "interior node");
            break; /* below the outlet: the row ends */
        }
        nx[c] = gf__disc_mk(R.x, R.y, R.p, R.psi);
        nx[c].v_alpha = R.va;
        nx[c].v_beta = R.vb;
        d->plain_nodes++;
    }
    w->len[i + 1] = c;
    return GF_OK;
}

/* The boundary node (i+1, m) of a full row, reached along the row's family from (i+1, m-1)
   (below the outlet a failure ends the row instead); then the nodes past the row's end repeat
   its last node (strip_nodes stays rows x cols). */
GF__PRIVATE gf_status gf__disc_strip_row_end(gf__disc_run *run, gf__disc_walk *w, int i, gf_moc_node *nx) {
    int m = run->n, c, L;
    if (w->len[i + 1] == m) {
        gf__moc_wn A, R;
        gf_status st;
        gf__disc_wn(&nx[m - 1], &A);
        memset(&R, 0, sizeof R);
        st = gf__moc_boundary_node(run->k, &w->rg, &A, NULL, NULL, &R);
        if (st == GF_OK && !(R.p > GF_R(0.0))) st = GF_EDOMAIN;
        if (st == GF_OK && run->velocity) /* (4.63)-(4.65) closed by the boundary relation, zero normal velocity */
            st = gf__moc_vel_boundary(&w->kv, &w->rg, &A, &R, R.sf, 0, 0, 0);
        if (st == GF_OK) {
            nx[m] = gf__disc_mk(R.x, R.y, R.p, R.psi);
            nx[m].v_alpha = R.va;
            nx[m].v_beta = R.vb;
            run->d->plain_nodes++;
            gf__disc_prof(run, w->rg.wall, -GF_R(1.0), &nx[m]);
            w->len[i + 1] = m + 1;
        } else if (!(GF_SQRT(A.x * A.x + A.y * A.y) < run->d->par.base.r_out))
            return gf__disc_fail(run, st, w->si, i + 1, "boundary node");
    }
    L = w->len[i + 1];
    for (c = L; c <= m; c++) nx[c] = nx[L - 1];
    return GF_OK;
}

/* Redistribute row i+1 (a full row, not the last): while the steps along the discontinuity are
   below half the target (growth from the corner, or characteristics crowding at the
   discontinuity), at equal arcs so that its first gap, and with it the natural step, follows the
   row length; in the robust layout every row, with the first gap sized for the wanted step (at
   most 4 equal gaps), which lets steps grow that equal gaps grow by ~1/m a row, and reach a
   boundary that they approach in ever shorter steps. */
GF__PRIVATE void gf__disc_strip_grade(gf__disc_run *run, const gf__disc_walk *w, int i, gf_moc_node *nx) {
    const gf__moc_k *k = run->k;
    int m = run->n, c;
    if (m < 3 || w->len[i + 1] != m + 1) return;
    if (run->robust) {
        gf_real ca = w->psimprev + (w->type == GF_MOC_DISC_ALPHA ? -k->eps : k->eps);
        gf_real sconv = GF_FABS(GF_SIN(w->zprev - ca)), L = GF_R(0.0), want = GF_R(1.5) * w->step_prev, f1;
        gf_real tw = gf__disc_to_end(k, w);
        for (c = 1; c <= m; c++)
            L += GF_SQRT((nx[c].x - nx[c - 1].x) * (nx[c].x - nx[c - 1].x) + (nx[c].y - nx[c - 1].y) * (nx[c].y - nx[c - 1].y));
        if (want > w->target) want = w->target;
        if (tw > want && tw < GF_R(3.0) * want) want = tw;
        f1 = L > GF_R(0.0) ? want * sconv / L : GF_R(1.0) / (gf_real)m;
        if (f1 < GF_R(1.0) / (gf_real)m) f1 = GF_R(1.0) / (gf_real)m;
        if (f1 > GF_R(4.0) / (gf_real)m) f1 = GF_R(4.0) / (gf_real)m;
        gf__disc_resample(nx, m, m, nx + (m + 1), run->arc, f1);
    } else if (w->step_prev < GF_R(0.5) * w->target)
        gf__disc_resample(nx, m, m, nx + (m + 1), run->arc, GF_R(1.0) / (gf_real)m);
}

/* One strip: type ALPHA (discontinuity reached along alpha, boundary = axis along beta) or BETA
   (reached along beta, boundary = wall along alpha), from the corner state cs; row lengths in
   len[]. Ends when the discontinuity meets the other boundary (the hit node in *hit) or, where
   the rows end below the outlet, when it reaches the outlet (*outlet = 1: the tracking ends).
   Phases: the corner row (gf__disc_strip_start), then per row its discontinuity node
   (gf__disc_strip_node), its interior and boundary nodes (gf__disc_strip_row,
   gf__disc_strip_row_end) and its grading (gf__disc_strip_grade), until the hit (finish). */
GF__PRIVATE gf_status gf__disc_strip(gf__disc_run *run, int si, gf_moc_disc_type type, const gf__disc_state *cs,
                                     gf_real zeta0, gf_real zoff, gf_real r_corner, gf__disc_field *plus,
                                     gf_moc_node *nodes, int *len, gf__disc_state *hit, int *rows_out, int *outlet) {
    gf__disc_walk w;
    gf_real r_out = run->d->par.base.r_out;
    int m = run->n, i, it;
    gf_status st = gf__disc_strip_start(run, si, type, cs, zeta0, zoff, r_corner, plus, nodes, &w);
    if (st != GF_OK) return st;
    w.len = len;
    len[0] = m + 1;
    *outlet = 0;
    for (i = 0; i + 1 < run->max_rows; i++) {
        gf_moc_node *row = nodes + (size_t)i * (size_t)(m + 1), *nx = row + (m + 1);
        gf__disc_state s;
        int hitting = 0;
        if (run->pool_used + (size_t)(i + 3) * (size_t)(m + 1) > run->pool_cap)
            return gf__disc_fail(run, GF_ETOOSMALL, si, i + 1, "node pool full");
        if (len[i] < 2) { /* the rows ended below the outlet: so does the strip, near it */
            if (GF_SQRT(w.xd * w.xd + w.yd * w.yd) < GF_R(1.5) * r_out) break;
            return gf__disc_fail(run, GF_EDOMAIN, si, i + 1, "the rows to the boundary end below the outlet");
        }
        it = 0;
        st = gf__disc_strip_node(run, &w, i, row, &s, &hitting, &it, outlet);
        if (st != GF_OK) return st;
        if (*outlet) break;
        st = gf__disc_add(run, &s, type, si, it);
        if (st != GF_OK) return gf__disc_fail(run, st, si, i + 1, "discontinuity output full");
        nx[0] = gf__disc_mk(s.x, s.y, s.pm, s.psim);
        if (run->velocity) { /* continuous velocity: the "+" field's at the node, at psi- */
            st = gf__disc_vplus(run->k, plus, s.x, s.y, s.psim, &nx[0].v_alpha, &nx[0].v_beta);
            if (st != GF_OK) return gf__disc_fail(run, st, si, i + 1, "discontinuity velocity");
        }
        /* the step control of P_I: aim at the target step along the discontinuity */
        w.step_prev = GF_SQRT((s.x - w.xd) * (s.x - w.xd) + (s.y - w.yd) * (s.y - w.yd));
        w.sigma_prev = s.sigma;
        w.zprev = s.eta + w.cx.zoff;
        w.xd = s.x;
        w.yd = s.y;
        w.etaprev = s.eta;
        w.psimprev = s.psim;
        st = gf__disc_strip_row(run, &w, i, row, nx);
        if (st == GF_OK) st = gf__disc_strip_row_end(run, &w, i, nx);
        if (st != GF_OK) return st;
        if (hitting) {
            *hit = s;
            *rows_out = i + 2;
            return GF_OK;
        }
        gf__disc_strip_grade(run, &w, i, nx);
    }
    if (i + 1 < run->max_rows) { /* ended on the outlet */
        *outlet = 1;
        *rows_out = i + 1;
        return GF_OK;
    }
    return gf__disc_fail(run, GF_ENOCONV, si, run->max_rows, "the discontinuity does not reach the boundary (stalled)");
}

/* One strip in the standard layout; where that cannot finish it, again in the robust one
   (gf__disc_run.robust: graded rows, the boundary approach, prescribed steps first), from the
   same corner and "+" field with the counters put back. A result that the standard layout
   finishes is the one it gave before the robust layout existed, to the last digit. */
GF__PRIVATE gf_status gf__disc_strip_layouts(gf__disc_run *run, int si, gf_moc_disc_type type, const gf__disc_state *cs,
                                             gf_real zeta, gf_real zoff, gf_real rc, gf__disc_field *plus,
                                             gf_moc_node *nodes, gf__disc_state *hit, int *rows, int *outlet) {
    gf_moc_disc *d = run->d;
    int *len = run->rlen + run->rlen_used, nd = d->n_disc, nw = d->n_wall, na = d->n_axis, hb = plus->hb, hc = plus->hc;
    size_t plain = d->plain_nodes;
    gf_status st;
    run->robust = 0;
    st = gf__disc_strip(run, si, type, cs, zeta, zoff, rc, plus, nodes, len, hit, rows, outlet);
    if (st == GF_OK || st == GF_ETOOSMALL) return st;
    d->n_disc = nd;
    d->n_wall = nw;
    d->n_axis = na;
    d->plain_nodes = plain;
    d->fail_strip = d->fail_row = -1;
    plus->hb = hb;
    plus->hc = hc;
    run->robust = 1;
    st = gf__disc_strip(run, si, type, cs, zeta, zoff, rc, plus, nodes, len, hit, rows, outlet);
    run->robust = 0;
    return st;
}

/* The tracker's settings, shared by the switch scene (gf_moc_disc_params) and the transition
   scene (gf_moc_trans_params): defaults in this one place (manual: max_rows 16 n + 64, max_strips
   64, step_ratio 1, corner_size 0.1/n^2, disc_tol GF__DISC_TOL). An n outside the tracker's
   [2, 20000] (refused by the validation) gets max_rows 4: 16 n + 64 must not overflow. */
GF__PRIVATE void gf__disc_tracker_defaults(int n, int *max_rows, int *max_strips, gf_real *step_ratio,
                                           gf_real *corner_size, gf_real *disc_tol) {
    if (*max_rows == 0) *max_rows = n >= 0 && n <= 20000 ? 16 * n + 64 : 4;
    if (*max_strips == 0) *max_strips = 64;
    if (*step_ratio == GF_R(0.0)) *step_ratio = GF_R(1.0);
    if (*corner_size == GF_R(0.0)) *corner_size = GF_R(0.1) / ((gf_real)n * (gf_real)n);
    if (*disc_tol == GF_R(0.0)) *disc_tol = GF__DISC_TOL;
}

/* ... and their ranges (the outputs flags differ per scene and are checked by the caller). */
GF__PRIVATE gf_status gf__disc_tracker_validate(int max_rows, int max_strips, gf_real step_ratio, gf_real corner_size,
                                                gf_real disc_tol, char *why) {
    if (max_rows < 4 || max_rows > 10000000 || max_strips < 1 || max_strips > 10000) {
        gf__why(why, "max_rows %d or max_strips %d out of range", max_rows, max_strips);
        return GF_EINVAL;
    }
    if (!GF_ISFINITE(step_ratio) || !(step_ratio > GF_R(0.0)) || step_ratio > GF_R(100.0) ||
        !GF_ISFINITE(corner_size) || !(corner_size > GF_R(0.0)) || corner_size > GF_R(0.025) ||
        !GF_ISFINITE(disc_tol) || !(disc_tol > GF_R(0.0)) || disc_tol > GF_R(1e-3)) {
        gf__why(why, "step_ratio %g (0, 100], corner_size %g (0, 0.025] or disc_tol %g (0, 1e-3] out of range",
                (double)step_ratio, (double)corner_size, (double)disc_tol);
        return GF_EINVAL;
    }
    return GF_OK;
}

/* The tracker's part of a workspace, shared by gf__disc_plan and gf__trans_plan: the strip pool
   (every strip is kept, each is the next one's "+" field: 3 n + 64 rows per strip on average for
   ceil(max_strips / 4) + 8 strips, and at least two full strips of max_rows), the discontinuity
   nodes, corners, wall and axis profiles (every row's boundary node, the strips' corners and
   prof_extra entries of the field above: at least prof_min), strips, a row's arc lengths.
   Appended at *at; 0 on overflow. gf__disc_run_setup points the tracker into it. */
typedef struct gf__disc_pool {
    size_t pool, disc, corner, wall, axis, strips, arc, lens, nodes;
    int cap_disc, cap_prof;
} gf__disc_pool;

GF__PRIVATE int gf__disc_pool_plan(size_t *at, int n, int max_rows, int max_strips, size_t prof_extra, size_t prof_min,
                                   gf__disc_pool *P) {
    size_t n1 = (size_t)n + 1, rows = (size_t)((max_strips + 3) / 4 + 8) * (3 * (size_t)n + 64);
    if (rows < 2 * (size_t)max_rows) rows = 2 * (size_t)max_rows;
    if (rows > 2000000000u || prof_extra > 100000u || prof_min > 2000000000u || !gf_size_mul(rows, n1, &P->nodes))
        return 0;
    P->cap_disc = (int)rows + 2 * max_strips + 4;
    P->cap_prof = (int)rows + (int)prof_extra + 4 * max_strips + 8;
    if ((size_t)P->cap_prof < prof_min) P->cap_prof = (int)prof_min;
    return gf__moc_add(at, P->nodes, sizeof(gf_moc_node), &P->pool) &&
           gf__moc_add(at, (size_t)P->cap_disc, sizeof(gf_moc_disc_node), &P->disc) &&
           gf__moc_add(at, (size_t)max_strips + 2, sizeof(gf_moc_disc_node), &P->corner) &&
           gf__moc_add(at, (size_t)P->cap_prof, sizeof(gf_moc_node), &P->wall) &&
           gf__moc_add(at, (size_t)P->cap_prof, sizeof(gf_moc_node), &P->axis) &&
           gf__moc_add(at, (size_t)max_strips + 1, sizeof(gf_moc_disc_strip), &P->strips) &&
           gf__moc_add(at, n1, sizeof(gf_real), &P->arc) &&
           gf__moc_add(at, rows, sizeof(int), &P->lens);
}

/* The tracker's run on the block of gf__disc_pool_plan, its settings from d->cfg (defaults
   applied); the caller sets run->target. */
GF__PRIVATE void gf__disc_run_setup(gf__disc_run *run, gf_moc_disc *d, const gf__moc_k *k, unsigned char *base,
                                    const gf__disc_pool *P) {
    memset(run, 0, sizeof *run);
    run->d = d;
    run->k = k;
    run->n = d->cfg.n;
    run->max_rows = d->cfg.max_rows;
    run->max_strips = d->cfg.max_strips;
    run->pool = (gf_moc_node *)(void *)(base + P->pool);
    run->pool_cap = P->nodes;
    run->cap_disc = P->cap_disc;
    run->cap_prof = P->cap_prof;
    run->ctol = d->cfg.disc_tol;
    run->max_iter = d->cfg.max_iter;
    run->arc = (gf_real *)(void *)(base + P->arc);
    run->rlen = (int *)(void *)(base + P->lens);
    run->velocity = (d->cfg.outputs & GF_MOC_OUT_VELOCITY) != 0;
    d->disc = (gf_moc_disc_node *)(void *)(base + P->disc);
    d->corner = (gf_moc_disc_node *)(void *)(base + P->corner);
    d->wall = (gf_moc_node *)(void *)(base + P->wall);
    d->axis = (gf_moc_node *)(void *)(base + P->axis);
    d->strips = (gf_moc_disc_strip *)(void *)(base + P->strips);
}

/* The numerics of a tracked scene with its defaults (n 40, the march's, the tracker's). */
GF__PRIVATE gf_moc_config gf__disc_resolve(const gf_moc_config *cfg) {
    gf_moc_config c = gf__moc_resolve(cfg, 40);
    gf__disc_tracker_defaults(c.n, &c.max_rows, &c.max_strips, &c.step_ratio, &c.corner_size, &c.disc_tol);
    return c;
}

typedef struct gf__disc_layout {
    size_t top, curve, rsf, total;
    size_t top_bytes, rsf_bytes;
    gf__disc_pool tr; /* the tracker's part */
    int regions;
} gf__disc_layout;

/* the plain march's numerics for region 0 on the top curve */
GF__PRIVATE gf_moc_config gf__disc_top_config(const gf_moc_disc_params *s, const gf_moc_config *cfg, const gf_real *x,
                                              const gf_real *y, const gf_real *p, const gf_real *psi, const gf_real *va,
                                              const gf_real *vb, int regions) {
    gf_moc_config t = *cfg;
    /* psi_A = 0: no discontinuity, the plain march over the whole domain (regions from r_out) */
    t.outputs = s->psi_a == GF_R(0.0) ? GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS : GF_MOC_OUT_MESH | GF_MOC_OUT_WALL;
    t.start = GF_MOC_START_TOP;
    t.richardson = 0;
    t.regions = s->psi_a == GF_R(0.0) ? regions : 1;
    t.init_x = x; t.init_y = y; t.init_p = p; t.init_psi = psi;
    t.init_va = t.init_vb = NULL;
    if (cfg->outputs & GF_MOC_OUT_VELOCITY) { /* the curve's velocity follows the arrays */
        t.outputs |= GF_MOC_OUT_VELOCITY | GF_MOC_OUT_MESH;
        t.init_va = va;
        t.init_vb = vb;
    }
    return t;
}

GF__PRIVATE gf_status gf__disc_plan(const gf_moc_disc_params *s, const gf_moc_config *c, gf__disc_layout *L,
                                   char *why) {
    size_t at = 0, n1 = (size_t)c->n + 1, pr = 0;
    gf_real dummy[1];
    gf_moc_config t;
    gf_rsf_params par = gf__moc_rsf_params(&s->base);
    char w2[GF_WHY_SIZE];
    gf_status st;
    int regions = 1;
    memset(L, 0, sizeof *L);
    dummy[0] = GF_R(0.0);
    if (s->psi_a == GF_R(0.0)) {
        gf_moc_config b = *c;
        b.regions = 0;
        b.init_x = b.init_y = b.init_p = b.init_psi = NULL;
        st = gf__moc_count_regions(&s->base, &b, &regions, why);
        if (st != GF_OK) return st;
    }
    L->regions = regions;
    t = gf__disc_top_config(s, c, dummy, dummy, dummy, dummy, dummy, dummy, regions); /* only the presence is read */
    st = gf_moc_workspace_size(&s->base, &t, &L->top_bytes, w2);
    if (st != GF_OK) {
        gf__why(why, "the region-0 march: %s", w2);
        return st;
    }
    st = gf_rsf_workspace_size(&par, &c->rsf, &L->rsf_bytes, w2);
    if (st != GF_OK) {
        gf__why(why, "radial stress field: %s", w2);
        return st;
    }
    /* profiles: the top curve's wall nodes and, continuous (psi_a 0), the plain march's axis */
    if (regions > 1) pr = (size_t)((regions + 1) / 2) * (size_t)c->n + 1;
    if (!gf__moc_add(&at, L->top_bytes, 1, &L->top)) goto overflow;
    if (!gf__moc_add(&at, 8 * n1, sizeof(gf_real), &L->curve)) goto overflow; /* x y p psi va vb th h */
    if (!gf__moc_add(&at, L->rsf_bytes, 1, &L->rsf)) goto overflow;
    if (!gf__disc_pool_plan(&at, c->n, c->max_rows, c->max_strips, n1, pr, &L->tr)) goto overflow;
    if (!gf_size_add(at, 32, &at)) goto overflow;
    L->total = at;
    return GF_OK;
overflow:
    gf__why(why, "workspace size overflows (n = %d)", c->n);
    return GF_EINVAL;
}

/* The physics and march settings of a tracked scene's base (switch and transition scenes): the
   plain march's validation without the fields the scene sets itself (initial curve, outputs,
   Richardson, start; regions as given). */
GF__PRIVATE gf_status gf__disc_validate_base(const gf_moc_params *base, const gf_moc_config *cfg, int regions,
                                             char *why) {
    gf_moc_config b = *cfg;
    b.init_x = b.init_y = b.init_p = b.init_psi = b.init_va = b.init_vb = NULL;
    b.outputs = GF_MOC_OUT_WALL;
    b.richardson = 0;
    b.start = GF_MOC_START_TOP;
    b.regions = regions;
    return gf__moc_validate(base, &b, why);
}

GF__PRIVATE gf_status gf__disc_validate(const gf_moc_disc_params *s, const gf_moc_config *c, char *why) {
    gf_status st = gf__disc_validate_base(&s->base, c, c->regions, why);
    if (st != GF_OK) return st;
    if (s->base.geometry == GF_GEOMETRY_AXISYMMETRIC) {
        /* docs/conical.md sec. 10: with psi(A) = psi_A != 0 the hoop source p sin psi / y grows
           like p/theta along the top curve, a regular singular point: every solution has
           p ~ theta^kappa (kappa > 0), so p(A) = 0 and the scene's p(A) = p_RSF(A) does not exist */
        gf__why(why, "cone: psi_A != 0 at the axis point A makes the hoop source p sin psi / y ~ "
                     "1/theta: p ~ theta^kappa -> 0, not p_RSF(A)");
        return GF_EUNSUPPORTED;
    }
    if (!GF_ISFINITE(s->psi_a) || !(GF_FABS(s->psi_a) < GF_PI / GF_R(4.0))) {
        gf__why(why, "psi_a = %g rad must be in (-pi/4, pi/4)", (double)s->psi_a);
        return GF_EINVAL;
    }
    if (s->psi_a < GF_R(0.0)) {
        gf__why(why, "psi_a = %g rad < 0: the characteristics diverge at A (a fan, no discontinuity)", (double)s->psi_a);
        return GF_EUNSUPPORTED;
    }
    if (c->n < 2 || c->n > 20000) {
        gf__why(why, "n = %d must be in [2, 20000] for the tracker", c->n);
        return GF_EINVAL;
    }
    if (c->outputs > 31u) {
        gf__why(why, "outputs = %u has unknown flags (GF_MOC_OUT_*)", c->outputs);
        return GF_EINVAL;
    }
    return gf__disc_tracker_validate(c->max_rows, c->max_strips, c->step_ratio, c->corner_size, c->disc_tol, why);
}

GFDEF gf_status gf_moc_disc_workspace_size(const gf_moc_disc_params *par, const gf_moc_config *cfg,
                                           size_t *bytes, char *why) {
    gf_moc_config c = gf__disc_resolve(cfg);
    gf__disc_layout L;
    gf_status st;
    if (why) why[0] = '\0';
    if (!par || !bytes) {
        gf__why(why, "%s is NULL", par ? "bytes" : "par");
        return GF_EINVAL;
    }
    *bytes = 0;
    st = gf__disc_validate(par, &c, why);
    if (st == GF_OK) st = gf__disc_plan(par, &c, &L, why);
    if (st == GF_OK) *bytes = L.total;
    return st;
}

GFDEF gf_status gf_moc_disc_top_curve(const gf_moc_disc_params *par, const gf_moc_config *cfg,
                                      gf_real *x, gf_real *y, gf_real *p, gf_real *psi, char *why) {
    gf_moc_config c = gf__disc_resolve(cfg);
    gf_rsf rsf;
    gf__moc_k k;
    gf_real psi_w = GF_R(0.0);
    gf_rsf_params rp;
    gf_status st;
    char w2[GF_WHY_SIZE];
    if (!why) why = w2;
    why[0] = '\0';
    if (!par || !x || !y || !p || !psi) {
        gf__why(why, "NULL argument");
        return GF_EINVAL;
    }
    st = gf__disc_validate(par, &c, why);
    if (st != GF_OK) return st;
    rp = gf__moc_rsf_params(&par->base);
    st = gf_wall_psi(par->base.theta_w, par->base.phi, par->base.phi_w, 1, &psi_w);
    if (st == GF_OK) st = gf_rsf_create(&rp, &c.rsf, NULL, &rsf);
    if (st != GF_OK) {
        gf__why(why, "radial stress field: %s", gf_status_string(st));
        return st == GF_EDOMAIN ? GF_ENOSOLUTION : st;
    }
    gf__moc_setk(&k, &par->base, &c, psi_w);
    st = gf__disc_top(&rsf, &k, par, c.n, x, y, p, psi);
    gf_rsf_destroy(&rsf);
    if (st != GF_OK) gf__why(why, "top curve: %s", gf_status_string(st));
    return st;
}

/* The strips from a first corner on (shared by the switch scene after A and the transition scene
   after its wall corner L_N): strip after strip, each discontinuity reflected at the boundary it
   meets, the strip becoming the next one's "+" field, until a reflection at r < r_out (or
   max_strips). run->d->psi_w, cfg.max_strips, cfg.n, par.base.r_out are used; (cvx, cvy) is the
   corner's Cartesian velocity (continuous, sec. 4.8.2) for the profile entries. */
GF__PRIVATE gf_status gf__disc_reflections(gf__disc_run *run, gf__disc_field *plus, gf_moc_disc_type type, gf__disc_state *cs0,
                                           gf_real zeta, gf_real zoff, gf_real rc, gf_real cvx, gf_real cvy) {
    gf_moc_disc *d = run->d;
    const gf_moc_config *c = &d->cfg;
    const gf__moc_k *k = run->k;
    gf_real psi_w = d->psi_w;
    gf__disc_state cs = *cs0, hit;
    gf_status st;
    int si;
    memset(&hit, 0, sizeof hit);
    for (si = 0; si < c->max_strips; si++) {
        gf_moc_disc_strip *sp = &d->strips[si];
        gf_moc_node *nodes = run->pool + run->pool_used, cm;
        gf_moc_disc_node *co = &d->corner[d->n_corners++];
        int rows = 0, wall_next, outlet = 0;
        gf_real x_cut;
        co->x = cs.x; co->y = cs.y; co->eta = cs.eta; co->p_plus = cs.pp; co->psi_plus = cs.psip;
        co->p_minus = cs.pm; co->psi_minus = cs.psim; co->type = type; co->strip = si; co->iterations = 0;
        st = gf__disc_add(run, &cs, type, si, 0);
        if (st != GF_OK) return gf__disc_fail(run, st, si, 0, "discontinuity output full");
        cm = gf__disc_mk(cs.x, cs.y, cs.pm, cs.psim);
        if (run->velocity) gf__disc_vab(k, cm.psi, cvx, cvy, &cm.v_alpha, &cm.v_beta);
        gf__disc_prof(run, type == GF_MOC_DISC_BETA, -GF_R(1.0), &cm);
        sp->type = type;
        sp->cols = c->n + 1;
        sp->first = run->pool_used;
        sp->disc0 = d->n_disc - 1;
        sp->row_nodes = run->rlen + run->rlen_used;
        st = gf__disc_strip_layouts(run, si, type, &cs, zeta, zoff, rc, plus, nodes, &hit, &rows, &outlet);
        if (st != GF_OK) { /* what was tracked is kept: the failed strip's complete rows too */
            if (d->fail_strip == si && d->fail_row >= 1 && st != GF_ETOOSMALL) {
                sp->rows = d->fail_row;
                sp->ndisc = d->n_disc - sp->disc0;
                d->n_strips = si + 1;
                d->strip_nodes = run->pool;
                d->n_strip_nodes = run->pool_used + (size_t)sp->rows * (size_t)(c->n + 1);
            }
            return st;
        }
        sp->rows = rows;
        sp->ndisc = d->n_disc - sp->disc0;
        d->n_strips = si + 1;
        run->pool_used += (size_t)rows * (size_t)(c->n + 1);
        run->rlen_used += (size_t)rows;
        d->strip_nodes = run->pool;
        d->n_strip_nodes = run->pool_used;
        if (outlet) break; /* the discontinuity reached the outlet: the tracking ends */
        /* the new corner on the other boundary */
        wall_next = (type == GF_MOC_DISC_ALPHA);
        x_cut = hit.x;
        {
            gf_moc_node hp = gf__disc_mk(hit.x, hit.y, hit.pp, wall_next ? psi_w : GF_R(0.0));
            hp.psi = hit.psip;
            if (run->velocity) {
                gf_real p_, ps_;
                if (gf__disc_locate(plus, hit.x, GF_FABS(hit.y), &p_, &ps_, &cvx, &cvy) != GF_OK) cvx = cvy = GF_R(0.0);
                gf__disc_vab(k, hp.psi, cvx, cvy, &hp.v_alpha, &hp.v_beta);
            }
            gf__disc_prof(run, wall_next, x_cut, &hp);
        }
        rc = GF_SQRT(hit.x * hit.x + hit.y * hit.y);
        /* next strip: the "+" field is this strip; the corner's "+" state its "-" state */
        plus->nd = nodes;
        plus->eps = k->eps;
        plus->kind = 1;
        plus->n = c->n;
        plus->rows = rows;
        plus->len = sp->row_nodes;
        plus->hb = rows - 2;
        plus->hc = 0;
        type = wall_next ? GF_MOC_DISC_BETA : GF_MOC_DISC_ALPHA;
        st = gf__disc_corner(k, type, hit.x, hit.y, hit.pm, hit.psim, wall_next ? psi_w : GF_R(0.0), &cs, &zeta, &zoff, d->why);
        if (st != GF_OK) return st;
        if (rc < d->par.base.r_out || si + 1 == c->max_strips) { /* the last reflection: record and stop */
            gf_moc_node m2 = gf__disc_mk(cs.x, cs.y, cs.pm, cs.psim);
            gf_moc_disc_node *c2 = &d->corner[d->n_corners++];
            if (run->velocity) gf__disc_vab(k, m2.psi, cvx, cvy, &m2.v_alpha, &m2.v_beta);
            c2->x = cs.x; c2->y = cs.y; c2->eta = cs.eta; c2->p_plus = cs.pp; c2->psi_plus = cs.psip;
            c2->p_minus = cs.pm; c2->psi_minus = cs.psim; c2->type = type; c2->strip = si + 1; c2->iterations = 0;
            gf__disc_prof(run, wall_next, -GF_R(1.0), &m2);
            if (rc >= d->par.base.r_out) {
                gf__why(d->why, "max_strips = %d reached above r_out", c->max_strips);
                return gf__disc_fail(run, GF_ENOCONV, si, rows, "max_strips reached");
            }
            break;
        }
    }
    return GF_OK;
}

/* gf_moc_disc_init, phase 1 (plan): inputs with defaults, validated; the buffer's layout (aligned
   inside the size asked for), psi_w, the run constants and the radial stress field. */
GF__PRIVATE gf_status gf__disc_init_plan(const gf_moc_disc_params *par, const gf_moc_config *cfg, void *buf,
                                         size_t bytes, gf_moc_disc *d, gf__disc_layout *L, unsigned char **base,
                                         gf__moc_k *k, gf_rsf *rsf) {
    gf_real psi_w = GF_R(0.0);
    gf_rsf_params rp;
    gf_status st;
    memset(d, 0, sizeof *d);
    d->fail_strip = d->fail_row = -1;
    if (!par) {
        gf__why(d->why, "par is NULL");
        return GF_EINVAL;
    }
    d->par = *par;
    d->cfg = gf__disc_resolve(cfg);
    d->n = d->cfg.n;
    st = gf__disc_validate(par, &d->cfg, d->why);
    if (st == GF_OK) st = gf__disc_plan(par, &d->cfg, L, d->why);
    if (st != GF_OK) return st;
    if (!buf || bytes < L->total) {
        gf__why(d->why, "workspace of %lu bytes, %lu needed", (unsigned long)bytes, (unsigned long)L->total);
        return GF_ETOOSMALL;
    }
    *base = gf__align(buf);
    st = gf_wall_psi(par->base.theta_w, par->base.phi, par->base.phi_w, 1, &psi_w);
    if (st != GF_OK) {
        gf__why(d->why, "wall condition (4.36): %s", gf_status_string(st));
        return st;
    }
    d->psi_w = psi_w;
    gf__moc_setk(k, &par->base, &d->cfg, psi_w);
    rp = gf__moc_rsf_params(&par->base);
    st = gf_rsf_init(&rp, &d->cfg.rsf, *base + L->rsf, L->rsf_bytes, rsf);
    if (st != GF_OK) {
        gf__why(d->why, "radial stress field: %s (%s)", gf_status_string(st), rsf->why);
        return st == GF_EDOMAIN ? GF_ENOSOLUTION : st;
    }
    return GF_OK;
}

/* Phase 2: the top curve, its radial velocity (4.72) when asked for, and S0 = region 0 of the
   plain march on it (the "+" field above AD); the tracker's run is set up on the rest of the
   block and the profiles get S0's wall (and, for psi_A = 0, the whole continuous field). */
GF__PRIVATE gf_status gf__disc_init_top(gf_moc_disc *d, const gf__disc_layout *L, unsigned char *base,
                                        const gf__moc_k *k, const gf_rsf *rsf, gf__disc_field *plus,
                                        gf__disc_run *run) {
    const gf_moc_config *c = &d->cfg;
    int n = c->n, i;
    gf_real chord = GF_R(0.0);
    gf_moc_config tc;
    gf_moc top;
    gf_status st;
    d->top_x = (gf_real *)(base + L->curve);
    d->top_y = d->top_x + (n + 1);
    d->top_p = d->top_y + (n + 1);
    d->top_psi = d->top_p + (n + 1);
    d->top_va = d->top_vb = NULL;
    st = gf__disc_top(rsf, k, &d->par, n, d->top_x, d->top_y, d->top_p, d->top_psi);
    if (st != GF_OK) {
        gf__why(d->why, "top curve: %s", gf_status_string(st));
        return st;
    }
    for (i = 1; i <= n; i++)
        chord += GF_SQRT((d->top_x[i] - d->top_x[i - 1]) * (d->top_x[i] - d->top_x[i - 1]) +
                         (d->top_y[i] - d->top_y[i - 1]) * (d->top_y[i] - d->top_y[i - 1]));
    if (c->outputs & GF_MOC_OUT_VELOCITY) { /* the radial velocity (4.72) through the top curve */
        gf_real *th = d->top_psi + 3 * (n + 1), *hh = d->top_psi + 4 * (n + 1);
        d->top_va = d->top_psi + (n + 1);
        d->top_vb = d->top_psi + 2 * (n + 1);
        for (i = 0; i <= n; i++) {
            th[i] = GF_ATAN2(d->top_y[i], d->top_x[i]);
            if (th[i] < GF_R(0.0) || i == 0) th[i] = GF_R(0.0);
            if (th[i] > d->par.base.theta_w || i == n) th[i] = d->par.base.theta_w;
        }
        st = gf_rsf_velocity_h(rsf, n + 1, th, c->panels, hh);
        if (st != GF_OK) {
            gf__why(d->why, "radial velocity (4.72) on the top curve: %s", gf_status_string(st));
            return st;
        }
        for (i = 0; i <= n; i++) {
            gf_real r = GF_SQRT(d->top_x[i] * d->top_x[i] + d->top_y[i] * d->top_y[i]), vr = hh[i] / r;
            gf__disc_vab(k, d->top_psi[i], vr * GF_COS(th[i]), vr * GF_SIN(th[i]), &d->top_va[i], &d->top_vb[i]);
        }
    }
    tc = gf__disc_top_config(&d->par, c, d->top_x, d->top_y, d->top_p, d->top_psi, d->top_va, d->top_vb, L->regions);
    st = gf_moc_init(&d->par.base, &tc, base + L->top, L->top_bytes, &top);
    if (st == GF_EMESH) { /* the smooth field above the discontinuity, not a second one */
        gf__why(d->why, "region ABC, a smooth field: characteristics cross at region %d, row %d, "
                "node %d at n %d (a finer n may follow it)", top.fail_region, top.fail_row,
                top.fail_node, n);
        return st;
    }
    if (st != GF_OK) {
        gf__why(d->why, "region ABC: %s", top.why);
        return st;
    }
    memset(plus, 0, sizeof *plus);
    plus->nd = top.mesh;
    plus->eps = k->eps;
    plus->kind = 0;
    plus->n = n;
    plus->rows = n + 1;
    d->plain_nodes = top.nodes;
    gf__disc_run_setup(run, d, k, base, &L->tr);
    run->target = c->step_ratio * chord / (gf_real)n;
    d->mesh = top.mesh;
    d->n_mesh = top.n_mesh;
    for (i = 0; i < top.n_wall; i++) gf__disc_prof(run, 1, -GF_R(1.0), &top.wall[i]);
    if (d->par.psi_a == GF_R(0.0)) { /* the continuous field: no discontinuity */
        for (i = 0; i < top.n_axis; i++) gf__disc_prof(run, 0, -GF_R(1.0), &top.axis[i]);
        d->mesh = NULL;
        d->n_mesh = 0;
    }
    return GF_OK;
}

/* One run of the switch scene; *tracked = 1 when it failed in the tracking (the strips). */
GF__PRIVATE gf_status gf__disc_init_once(const gf_moc_disc_params *par, const gf_moc_config *cfg, void *buf,
                                         size_t bytes, gf_moc_disc *d, int *tracked) {
    gf__disc_layout L;
    gf__disc_run run;
    gf__moc_k k;
    gf_rsf rsf;
    unsigned char *base = NULL;
    gf_real cvx = GF_R(0.0), cvy = GF_R(0.0), zeta, zoff;
    gf__disc_field plus;
    gf__disc_state cs;
    gf_moc_node a;
    gf_status st;
    if (!d) return GF_EINVAL;
    memset(&cs, 0, sizeof cs);
    st = gf__disc_init_plan(par, cfg, buf, bytes, d, &L, &base, &k, &rsf);
    if (st == GF_OK) st = gf__disc_init_top(d, &L, base, &k, &rsf, &plus, &run);
    if (st != GF_OK) return st;
    if (d->par.psi_a == GF_R(0.0)) {
        d->why[0] = '\0';
        return GF_OK;
    }
    /* corner A: the alpha-type discontinuity (4.94) and its reflections */
    st = gf__disc_corner(&k, GF_MOC_DISC_ALPHA, d->top_x[0], GF_R(0.0), d->top_p[0], d->top_psi[0], GF_R(0.0), &cs,
                         &zeta, &zoff, d->why);
    if (st != GF_OK) return st;
    a = gf__disc_mk(cs.x, cs.y, cs.pp, cs.psip);
    if (run.velocity) { /* the corner's Cartesian velocity (continuous): its profile entries */
        gf_real p_, ps_;
        if (gf__disc_locate(&plus, cs.x, cs.y, &p_, &ps_, &cvx, &cvy) != GF_OK) cvx = cvy = GF_R(0.0);
        gf__disc_vab(&k, a.psi, cvx, cvy, &a.v_alpha, &a.v_beta);
    }
    gf__disc_prof(&run, 0, -GF_R(1.0), &a);
    st = gf__disc_reflections(&run, &plus, GF_MOC_DISC_ALPHA, &cs, zeta, zoff, d->par.base.r_top, cvx, cvy);
    *tracked = st != GF_OK;
    if (st != GF_OK) return st;
    if (!(d->cfg.outputs & GF_MOC_OUT_MESH)) {
        d->mesh = NULL;
        d->n_mesh = 0;
    }
    d->why[0] = '\0';
    return GF_OK;
}

/* The step ratios a tracking with the default step along the discontinuities tries in turn
   (docs/moc.md sec. 11): after the default (1) stopped in one of the first GF__DISC_RETRY_STRIPS
   strips, half the step (wide hoppers with phi > 40 deg, where the standard step overshoots where
   a reflected discontinuity leaves the axis or the wall at a small angle to the "-"
   characteristics); after any other stop, or a half-step run that stops too, twice the step
   (narrow hoppers with phi > 39 deg, many reflections: a discontinuity whose jump decays below
   the two discrete fields' mismatch, or whose steps stall along the edge of its "+" field);
   where that stops in one of the first strips too, a quarter of the step (a strong reflected
   discontinuity running nearly along the axis whose "-" state oscillates from row to row).
   Returns the next ratio after a stop in fail_strip at ratio done, 0 when none is left. */
GF__PRIVATE gf_real gf__disc_retry_ratio(gf_real done, int fail_strip) {
    int early = fail_strip <= GF__DISC_RETRY_STRIPS;
    if (done == GF_R(1.0) && early) return GF_R(0.5);
    if (done == GF_R(1.0) || done == GF_R(0.5)) return GF_R(2.0);
    if (done == GF_R(2.0) && early) return GF_R(0.25);
    return GF_R(0.0);
}

/* A run whose tracking stops (GF_ENOCONV, GF_EDOMAIN) with the default step is run again with
   the step ratios of gf__disc_retry_ratio (the one that finished recorded in d->cfg.step_ratio).
   A run that finishes with the default step is unchanged; a caller's explicit step_ratio is
   kept. */
GFDEF gf_status gf_moc_disc_init(const gf_moc_disc_params *par, const gf_moc_config *cfg, void *buf,
                                 size_t bytes, gf_moc_disc *d) {
    int tracked = 0;
    gf_status st = gf__disc_init_once(par, cfg, buf, bytes, d, &tracked);
    gf_moc_config c2;
    if (cfg) c2 = *cfg;
    else memset(&c2, 0, sizeof c2);
    c2.step_ratio = GF_R(1.0);
    while ((st == GF_ENOCONV || st == GF_EDOMAIN) && tracked && (!cfg || cfg->step_ratio == GF_R(0.0))) {
        c2.step_ratio = gf__disc_retry_ratio(c2.step_ratio, d->fail_strip);
        if (c2.step_ratio == GF_R(0.0)) break;
        tracked = 0;
        st = gf__disc_init_once(par, &c2, buf, bytes, d, &tracked);
    }
    return st;
}

GF__PRIVATE gf_status gf__disc_create_once(const gf_moc_disc_params *par, const gf_moc_config *cfg,
                                           const gf_allocator *alloc, gf_moc_disc *d) {
    size_t bytes = 0;
    void *mem;
    gf_status st;
    memset(d, 0, sizeof *d);
    st = gf_moc_disc_workspace_size(par, cfg, &bytes, NULL);
    if (st != GF_OK) return gf_moc_disc_init(par, cfg, NULL, 0, d);
    st = gf__create_buffer(alloc, bytes, d->why, &mem);
    if (st != GF_OK) return st;
    st = gf_moc_disc_init(par, cfg, mem, bytes, d);
    return gf__create_adopt(st, alloc, mem, 1, &d->mem_, &d->alloc_); /* destroy releases it */
}

#define GF__DISC_RETRY_N 320 /* the largest n run again on 2n (the memory grows like n^2) */

/* As gf_moc_disc_init in a buffer of its own; where region ABC's plain march crosses at n
   (GF_EMESH before the tracking: the march's error on the smooth field above the
   discontinuity), the scene is run once more on 2n (d.n says which n it ran). */
GFDEF gf_status gf_moc_disc_create(const gf_moc_disc_params *par, const gf_moc_config *cfg,
                                   const gf_allocator *alloc, gf_moc_disc *d) {
    gf_status st;
    gf_moc_config c2;
    if (!d) return GF_EINVAL;
    st = gf__disc_create_once(par, cfg, alloc, d);
    if (st != GF_EMESH || d->fail_strip >= 0 || d->n < 1 || d->n > GF__DISC_RETRY_N) return st;
    if (cfg) c2 = *cfg; /* the caller's numerics (an explicit step_ratio stays explicit) */
    else memset(&c2, 0, sizeof c2);
    c2.n = 2 * d->n;
    gf_moc_disc_destroy(d);
    return gf__disc_create_once(par, &c2, alloc, d);
}

GFDEF void gf_moc_disc_destroy(gf_moc_disc *d) {
    if (!d || !d->mem_) return;
    gf__release_buffer(&d->alloc_, &d->mem_);
    d->disc = d->corner = NULL;
    d->wall = d->axis = d->mesh = NULL;
    d->strips = NULL;
}

/* END SECTION: DISCONTINUITIES implementation */

/* BEGIN SECTION: TRANSITION SCENE implementation (manual in the declarations section) */

GFDEF gf_moc_trans_params gf_moc_trans_params_defaults(void) {
    gf_moc_trans_params s;
    memset(&s, 0, sizeof s);
    s.base = gf_moc_params_defaults();
    s.x_t = s.base.r_top;
    s.h_bin = GF_R(10.0);
    s.k_janssen = (GF_R(1.0) - GF_SIN(s.base.phi)) / (GF_R(1.0) + GF_SIN(s.base.phi)); /* Rankine active */
    s.phi_wb = s.base.phi_w;
    s.shear = GF_MOC_TRANS_JANSSEN;
    return s;
}

GFDEF size_t gf_moc_trans_index(int n, int a, int b) {
    (void)n; /* size_t arithmetic: no int overflow whatever a and b (valid: -b <= a <= b <= n) */
    return (size_t)b * (size_t)b + (size_t)a + (size_t)b;
}

/* (4.36): psi_w = theta_w + (phi_w + asin(sin phi_w / sin phi)) / 2 */
GF__PRIVATE gf_real gf__trans_psi_w(const gf_moc_params *b) {
    return b->theta_w + GF_R(0.5) * (b->phi_w + GF_ASIN(GF_SIN(b->phi_w) / GF_SIN(b->phi)));
}

/* Janssen's vertical stress at depth h_bin in a bin of half-width b (slice equilibrium):
   sigma_v = rho g h (1 - e^-z)/z, z = mu K h / b (series below 1e-6: hydrostatic limit). */
GF__PRIVATE gf_real gf__trans_sigma_v(const gf_moc_trans_params *s, gf_real b) {
    gf_real z = GF_TAN(s->phi_wb) * s->k_janssen * s->h_bin / b;
    gf_real f = z < GF_R(1e-6) ? GF_R(1.0) - GF_R(0.5) * z : (GF_R(1.0) - GF_EXP(-z)) / z;
    return s->base.rho * s->base.g * s->h_bin * f;
}

/* Wall shear tau_w (> 0) of the "+" traction. */
GF__PRIVATE gf_real gf__trans_tau_w(const gf_moc_trans_params *s, gf_real sv) {
    if (s->shear == GF_MOC_TRANS_COMPATIBLE) { /* psi-(L_N) = psi_w: T/S of the passive state */
        gf_real sp = GF_SIN(s->base.phi), pw = gf__trans_psi_w(&s->base);
        return -sv * sp * GF_SIN(GF_R(2.0) * pw) / (sp * GF_COS(GF_R(2.0) * pw) - GF_R(1.0));
    }
    return GF_TAN(s->phi_wb) * s->k_janssen * sv;
}

/* The two yield states carrying traction (S, T) on a plane of normal +x: the Mohr circle
   (S + p)^2 + T^2 = p^2 sin^2 phi; passive (larger p, "-") and active (smaller p, "+"). */
GF__PRIVATE gf_status gf__trans_jump(gf_real S, gf_real T, gf_real phi, gf_moc_disc_node *o) {
    gf_real sp = GF_SIN(phi), cp = GF_COS(phi), c2 = cp * cp;
    gf_real disc = S * S * sp * sp - T * T * c2, r;
    if (!(S < GF_R(0.0)) || !(disc >= GF_R(0.0))) return GF_ENOSOLUTION;
    r = GF_SQRT(disc);
    o->p_minus = (-S + r) / c2;
    o->p_plus = (-S - r) / c2;
    if (!(o->p_plus > GF_R(0.0))) return GF_ENOSOLUTION;
    o->psi_minus = GF_R(0.5) * GF_ATAN2(T, S + o->p_minus);
    o->psi_plus = GF_R(0.5) * GF_ATAN2(T, S + o->p_plus);
    /* T = 0 on the axis: atan2(0, negative) = pi gives psi+ = pi/2 exactly; on the axis
       p-/p+ = (1 + sin phi)/(1 - sin phi) because (|S| + |S| sin phi)/(|S| - |S| sin phi). */
    o->eta = GF_R(0.0);
    return GF_OK;
}

GFDEF gf_status gf_moc_trans_plane_point(const gf_moc_trans_params *s, gf_real y,
                                         gf_moc_disc_node *o, char *why) {
    gf_real b, sv, tw, S, T;
    gf_status st;
    char w2[GF_WHY_SIZE];
    if (!why) why = w2;
    if (!s || !o) {
        gf__why(why, "NULL argument");
        return GF_EINVAL;
    }
    memset(o, 0, sizeof *o);
    b = s->x_t * GF_TAN(s->base.theta_w);
    if (!GF_ISFINITE(y) || y < GF_R(0.0) || y > b * (GF_R(1.0) + GF_R(1e-12))) {
        gf__why(why, "y = %g outside the plane [0, b = %g]", (double)y, (double)b);
        return GF_EINVAL;
    }
    /* the parameters are used as given (no validation here): refuse what would not be finite */
    if (!GF_ISFINITE(s->x_t) || !(s->x_t > GF_R(0.0)) || !GF_ISFINITE(b) || !(b > GF_R(0.0))) {
        gf__why(why, "x_t = %g, b = x_t tan theta_w = %g: both must be finite and > 0", (double)s->x_t, (double)b);
        return GF_EINVAL;
    }
    sv = gf__trans_sigma_v(s, b);
    tw = gf__trans_tau_w(s, sv);
    S = -sv;
    T = tw * y / b;
    if (!GF_ISFINITE(sv) || !(sv > GF_R(0.0)) || !GF_ISFINITE(T)) {
        gf__why(why, "plane traction sigma_v = %g, sigma_xy = %g: not finite and > 0 (rho, g, h_bin, k_janssen, "
                "phi_wb)", (double)sv, (double)T);
        return GF_EINVAL;
    }
    o->x = s->x_t;
    o->y = y;
    o->type = GF_MOC_DISC_BETA; /* not a characteristic discontinuity: a prescribed plane */
    st = gf__trans_jump(S, T, s->base.phi, o);
    if (st == GF_OK && !(GF_ISFINITE(o->p_minus) && GF_ISFINITE(o->psi_minus) && GF_ISFINITE(o->psi_plus))) {
        gf__why(why, "plane point y = %g: the yield states overflow (sigma_v = %g)", (double)y, (double)sv);
        memset(o, 0, sizeof *o);
        return GF_EDOMAIN;
    }
    if (st != GF_OK && !GF_ISFINITE(S * S)) { /* the Mohr circle's S^2 overflows gf_real */
        gf__why(why, "plane point y = %g: sigma_v = %g overflows the jump (4.73)-(4.77)", (double)y, (double)sv);
        return GF_EDOMAIN;
    }
    if (st != GF_OK) {
        gf__why(why, "plane point y = %g: |T/S| = %g > tan phi: no yield state carries the traction",
                (double)y, (double)GF_FABS(T / S));
        return st;
    }
    return GF_OK;
}

/* The transition scene's numerics with its defaults (n 40, regions 2, corner_tol; the march's
   and the tracker's). */
GF__PRIVATE gf_moc_config gf__trans_resolve(const gf_moc_config *cfg) {
    gf_moc_config c = gf__disc_resolve(cfg);
    if (c.regions == 0) c.regions = 2;
#ifdef GRANFLOW_REAL_FLOAT
    if (c.corner_tol == GF_R(0.0)) c.corner_tol = GF_R(1e-5); /* float rounding of the corner jump */
#else
    if (c.corner_tol == GF_R(0.0)) c.corner_tol = GF_R(1e-9);
#endif
    return c;
}

GF__PRIVATE gf_status gf__trans_validate(const gf_moc_trans_params *s, const gf_moc_config *c, char *why) {
    gf_status st = gf__disc_validate_base(&s->base, c, 1, why); /* cfg.regions: the march below */
    if (st != GF_OK) return st;
    if (s->base.geometry == GF_GEOMETRY_AXISYMMETRIC) {
        gf__why(why, "geometry AXISYMMETRIC: the transition scene (circular bin, tracked "
                     "discontinuity) is the wedge's only");
        return GF_EUNSUPPORTED;
    }
    if (c->n < 2 || c->n > 20000) {
        gf__why(why, "n = %d must be in [2, 20000] (the Cauchy mesh has (n+1)^2 nodes)", c->n);
        return GF_EINVAL;
    }
    if (gf__moc_bad(s->x_t) || !(s->x_t > GF_R(0.0))) {
        gf__why(why, "x_t = %g must be > 0", (double)s->x_t);
        return GF_EINVAL;
    }
    if (gf__moc_bad(s->h_bin) || !(s->h_bin > GF_R(0.0))) {
        gf__why(why, "h_bin = %g must be > 0", (double)s->h_bin);
        return GF_EINVAL;
    }
    if (gf__moc_bad(s->k_janssen) || !(s->k_janssen > GF_R(0.0)) || s->k_janssen > GF_R(10.0)) {
        gf__why(why, "k_janssen = %g must be in (0, 10]", (double)s->k_janssen);
        return GF_EINVAL;
    }
    if (gf__moc_bad(s->phi_wb) || s->phi_wb < GF_R(0.0) || !(s->phi_wb < s->base.phi)) {
        gf__why(why, "phi_wb = %g rad must be in [0, phi)", (double)s->phi_wb);
        return GF_EINVAL;
    }
    if (s->shear != GF_MOC_TRANS_JANSSEN && s->shear != GF_MOC_TRANS_COMPATIBLE) {
        gf__why(why, "shear = %d is not a gf_moc_trans_shear", (int)s->shear);
        return GF_EINVAL;
    }
    if (s->shear == GF_MOC_TRANS_COMPATIBLE &&
        !(gf__trans_psi_w(&s->base) < GF_PI / GF_R(4.0) - s->base.phi / GF_R(2.0))) {
        gf__why(why, "compatible shear needs psi_w = %.4g deg < 45 - phi/2 = %.4g deg (the plane's passive psi- "
                "stays below it)", (double)gf_deg(gf__trans_psi_w(&s->base)),
                (double)gf_deg(GF_PI / GF_R(4.0) - s->base.phi / GF_R(2.0)));
        return GF_EUNSUPPORTED;
    }
    if (c->regions < 1 || c->regions > 10000) {
        gf__why(why, "regions = %d must be in [1, 10000]", c->regions);
        return GF_EINVAL;
    }
    if (gf__moc_bad(c->corner_tol) || !(c->corner_tol > GF_R(0.0)) || c->corner_tol > GF_R(0.1)) {
        gf__why(why, "corner_tol = %g must be in (0, 0.1]", (double)c->corner_tol);
        return GF_EINVAL;
    }
    if (c->outputs > 31u) {
        gf__why(why, "outputs = %u has unknown flags (GF_MOC_OUT_*)", c->outputs);
        return GF_EINVAL;
    }
    return gf__disc_tracker_validate(c->max_rows, c->max_strips, c->step_ratio, c->corner_size, c->disc_tol, why);
}

GF__PRIVATE void gf__trans_out(const gf__moc_wn *w, gf_moc_node *o) {
    o->x = w->x;
    o->y = w->y;
    o->p = w->p;
    o->psi = w->psi;
    o->v_alpha = w->va;
    o->v_beta = w->vb;
}

/* Jump and yield checks from the Cartesian components of both sides (independent of the
   closed forms and of gf_moc_disc_tractions): the traction vector sigma n on the plane of normal
   n = (cos eta, sin eta), its normal and tangential parts (4.75), mismatch relative to
   max |sigma_nn|; |f|/p (2.7) on both sides. */
GF__PRIVATE void gf__trans_check(const gf_moc_disc_node *o, gf_real phi, gf_real *trac, gf_real *yield) {
    gf_real sp = GF_SIN(phi), ps[2], pp[2], snn[2], snt[2], f, nx = GF_COS(o->eta), ny = GF_SIN(o->eta);
    int i;
    ps[0] = o->psi_plus; pp[0] = o->p_plus;
    ps[1] = o->psi_minus; pp[1] = o->p_minus;
    for (i = 0; i < 2; i++) {
        gf_real sxx = -pp[i] + pp[i] * sp * GF_COS(GF_R(2.0) * ps[i]);
        gf_real syy = -pp[i] - pp[i] * sp * GF_COS(GF_R(2.0) * ps[i]);
        gf_real sxy = pp[i] * sp * GF_SIN(GF_R(2.0) * ps[i]);
        gf_real tx = sxx * nx + sxy * ny, ty = sxy * nx + syy * ny;
        snn[i] = tx * nx + ty * ny;
        snt[i] = -tx * ny + ty * nx;
        f = GF_SQRT(GF_R(0.25) * (sxx - syy) * (sxx - syy) + sxy * sxy) + GF_R(0.5) * (sxx + syy) * sp; /* q - p sin phi */
        f = GF_FABS(f) / pp[i];
        if (f > *yield) *yield = f;
    }
    f = gf__moc_max(GF_FABS(snn[0] - snn[1]), GF_FABS(snt[0] - snt[1])) /
        gf__moc_max(GF_FABS(snn[0]), GF_FABS(snn[1]));
    if (f > *trac) *trac = f;
}

/* The workspace: plane, Cauchy working and output nodes, axis, beta-line N; then either the
   plain march below (compatible corner) or the tracker's strips, discontinuity nodes, corners,
   profiles (as gf__disc_plan sizes them). */
typedef struct gf__trans_layout {
    size_t plane, w, cauchy, axis, curve, below, total;
    size_t below_bytes;
    gf__disc_pool tr; /* the tracker's part */
    int tracked;
} gf__trans_layout;

/* the plain march's numerics below beta-line N (compatible corner) on the curve arrays */
GF__PRIVATE gf_moc_config gf__trans_below_config(const gf_moc_config *c, const gf_real *cx, const gf_real *cy,
                                                 const gf_real *cp, const gf_real *cs) {
    gf_moc_config m = *c;
    m.n = 2 * c->n;
    m.outputs = GF_MOC_OUT_WALL | GF_MOC_OUT_AXIS;
    m.richardson = 0;
    m.start = GF_MOC_START_TOP;
    m.init_x = cx; m.init_y = cy; m.init_p = cp; m.init_psi = cs;
    m.init_va = m.init_vb = NULL;
    return m;
}

GF__PRIVATE gf_status gf__trans_plan(const gf_moc_trans_params *s, const gf_moc_config *c, gf__trans_layout *L,
                                    char *why) {
    size_t at = 0, n1 = (size_t)c->n + 1, nn = n1 * n1;
    gf_moc_disc_node o;
    gf_real b = s->x_t * GF_TAN(s->base.theta_w);
    gf_status st;
    char w2[GF_WHY_SIZE];
    memset(L, 0, sizeof *L);
    /* which path: the corner's passive psi against psi_w (a plane failure is reported by init) */
    L->tracked = gf_moc_trans_plane_point(s, b, &o, w2) == GF_OK &&
                 !(GF_FABS(o.psi_minus - gf__trans_psi_w(&s->base)) <= c->corner_tol);
    if (!gf__moc_add(&at, n1, sizeof(gf_moc_disc_node), &L->plane)) goto overflow;
    if (!gf__moc_add(&at, nn, sizeof(gf__moc_wn), &L->w)) goto overflow;
    if (!gf__moc_add(&at, nn, sizeof(gf_moc_node), &L->cauchy)) goto overflow;
    if (!gf__moc_add(&at, n1, sizeof(gf_moc_node), &L->axis)) goto overflow;
    if (!gf__moc_add(&at, 8 * n1, sizeof(gf_real), &L->curve)) goto overflow;
    if (!L->tracked) {
        gf_real dummy[1];
        gf_moc_config m;
        dummy[0] = GF_R(0.0);
        m = gf__trans_below_config(c, dummy, dummy, dummy, dummy); /* only the presence is read */
        st = gf_moc_workspace_size(&s->base, &m, &L->below_bytes, w2);
        if (st != GF_OK) {
            gf__why(why, "the march below beta-line N: %s", w2);
            return st;
        }
        if (!gf__moc_add(&at, L->below_bytes, 1, &L->below)) goto overflow;
    } else if (!gf__disc_pool_plan(&at, c->n, c->max_rows, c->max_strips, 2 * n1, 0, &L->tr)) {
        goto overflow; /* profiles: + the Cauchy axis and the corner's "+" entries */
    }
    if (!gf_size_add(at, 32, &at)) goto overflow;
    L->total = at;
    return GF_OK;
overflow:
    gf__why(why, "workspace size overflows (n = %d)", c->n);
    return GF_EINVAL;
}

GFDEF gf_status gf_moc_trans_workspace_size(const gf_moc_trans_params *par, const gf_moc_config *cfg,
                                            size_t *bytes, char *why) {
    gf_moc_config c = gf__trans_resolve(cfg);
    gf__trans_layout L;
    gf_status st;
    if (why) why[0] = '\0';
    if (!par || !bytes) {
        gf__why(why, "%s is NULL", par ? "bytes" : "par");
        return GF_EINVAL;
    }
    *bytes = 0;
    st = gf__trans_validate(par, &c, why);
    if (st == GF_OK) st = gf__trans_plan(par, &c, &L, why);
    if (st == GF_OK) *bytes = L.total;
    return st;
}

/* The Cauchy march: triangle of determinacy plus the axis region, beta-line by beta-line
   (manual: BELOW). With velocity, (4.59)-(4.65) first order as in the strips. */
GF__PRIVATE gf_status gf__trans_cauchy(gf_moc_trans *t, const gf__moc_k *k, gf__moc_wn *w, int velocity) {
    const gf_moc_trans_params *s = &t->par;
    gf__moc_region rg;
    gf__moc_k kv = *k;
    int n = t->n, a, b, it;
    gf_status st = GF_OK;
    kv.vscheme = GF_MOC_VEL_THESIS;
    memset(&rg, 0, sizeof rg);
    rg.wall = 0; rg.f_alpha = 0; rg.theta_b = GF_R(0.0); rg.psi_b = GF_R(0.0);
    for (b = 0; b <= n; b++) {
        gf__moc_wn *L = &w[gf_moc_trans_index(n, b, b)];
        L->x = s->x_t;
        L->y = t->plane[b].y;
        L->p = t->plane[b].p_minus;
        L->psi = t->plane[b].psi_minus;
        if (velocity) /* the bin's plug flow, unit speed downward: v = (-1, 0), continuous across the plane */
            gf__disc_vab(k, L->psi, -GF_R(1.0), GF_R(0.0), &L->va, &L->vb);
        for (a = b - 1; a >= -b; a--) {
            gf__moc_wn *R = &w[gf_moc_trans_index(n, a, b)];
            if (a == -b) { /* axis node along beta from (-b+1, b) */
                const gf__moc_wn *A = &w[gf_moc_trans_index(n, a + 1, b)];
                st = gf__moc_boundary_node(k, &rg, A, NULL, NULL, R);
                if (st == GF_OK && velocity) st = gf__moc_vel_boundary(&kv, &rg, A, R, R->sf, GF_R(0.0), GF_R(0.0), GF_R(0.0));
            } else {
                const gf__moc_wn *S = a + 1 <= b - 1 ? &w[gf_moc_trans_index(n, a + 1, b - 1)] : NULL;
                const gf__moc_wn *P = &w[gf_moc_trans_index(n, a, b - 1)], *Q = &w[gf_moc_trans_index(n, a + 1, b)];
                st = gf__moc_interior_node(k, P, Q, S, R, &it);
                t->iterations += it;
                if (st == GF_OK && velocity) st = gf__moc_vel_interior(&kv, P, Q, R, R->sf, R->so, 0, 0, 0, 0);
            }
            if (st == GF_OK && a > -b && R->y < GF_R(-1e-12) * s->x_t) {
                /* the node fell across the axis: two beta-lines of the plane data crossed */
                gf__why(t->why, "Cauchy march: node (a %d, b %d) at y = %g < 0: beta-lines cross (a "
                        "discontinuity forms below the plane, not tracked)", a, b, (double)R->y);
                t->fail_a = a; t->fail_b = b;
                return GF_EMESH;
            }
            if (st == GF_OK && (!(R->p > GF_R(0.0)) || R->x < GF_R(0.0) ||
                                R->y > R->x * k->stw / k->ctw * (GF_R(1.0) + GF_R(1e-9)) || R->x > s->x_t))
                st = GF_EDOMAIN;
            if (st != GF_OK) {
                gf__why(t->why, "Cauchy march: node (a %d, b %d) at (%g, %g), p %g: %s", a, b, (double)R->x,
                        (double)R->y, (double)R->p, gf_status_name(st));
                t->fail_a = a; t->fail_b = b;
                return st;
            }
        }
    }
    return GF_OK;
}

/* The corner discontinuity from L_N and its reflections (manual: THE WALL CORNER L_N): the
   Cauchy mesh is the "+" field of the beta-type discontinuity (4.94) that leaves L_N with the
   wall state psi_w on its "-" side; from there on the switch scene's strips (gf__disc_reflections). */
GF__PRIVATE gf_status gf__trans_track(gf_moc_trans *t, const gf__moc_k *k, unsigned char *base,
                                      const gf__trans_layout *L) {
    const gf_moc_trans_params *s = &t->par;
    gf_moc_disc *d = &t->track;
    gf__disc_run run;
    gf__disc_field plus;
    gf__disc_state cs;
    gf_moc_node a;
    gf_real zeta = GF_R(0.0), zoff = GF_R(0.0), rc, cvx = -GF_R(1.0), cvy = GF_R(0.0);
    int n = t->n, b;
    gf_status st;
    memset(d, 0, sizeof *d);
    memset(&cs, 0, sizeof cs);
    d->fail_strip = d->fail_row = -1;
    d->par.base = s->base;
    d->cfg = t->cfg;
    d->n = n;
    d->psi_w = t->psi_w;
    memset(&plus, 0, sizeof plus);
    plus.nd = t->cauchy;
    plus.eps = k->eps;
    plus.kind = 2;
    plus.n = n;
    plus.rows = n + 1;
    plus.hb = n - 1;
    plus.hc = 2 * n - 1;
    gf__disc_run_setup(&run, d, k, base, &L->tr);
    /* the target step along a discontinuity is the plane spacing b/n at the corner's radius
       (gf__disc_strip scales it by r_corner / r_top) */
    rc = GF_SQRT(s->x_t * s->x_t + t->b * t->b);
    run.target = t->cfg.step_ratio * (t->b / (gf_real)n) * s->base.r_top / rc;
    /* profiles: the Cauchy axis (truncated below E by the first reflection), the corner's "+" */
    for (b = 0; b <= n; b++) gf__disc_prof(&run, 0, -GF_R(1.0), &t->axis[b]);
    a = t->cauchy[gf_moc_trans_index(n, n, n)];
    gf__disc_prof(&run, 1, -GF_R(1.0), &a);
    d->plain_nodes = t->n_cauchy;
    st = gf__disc_corner(k, GF_MOC_DISC_BETA, s->x_t, t->b, t->plane[n].p_minus, t->plane[n].psi_minus, t->psi_w,
                         &cs, &zeta, &zoff, d->why);
    if (st != GF_OK) return st;
    if (run.velocity) { cvx = -GF_R(1.0); cvy = GF_R(0.0); } /* the plug flow at the corner */
    st = gf__disc_reflections(&run, &plus, GF_MOC_DISC_BETA, &cs, zeta, zoff, rc, cvx, cvy);
    if (st != GF_OK) return st;
    d->why[0] = '\0';
    return GF_OK;
}

/* The tracking of the corner discontinuity (what was tracked is kept, also on failure: have_track)
   and its checks; a tracking with the default step that stops (GF_ENOCONV, GF_EDOMAIN) is run
   again with the step ratios of gf__disc_retry_ratio (the one that finished in t->cfg.step_ratio;
   the Cauchy march is not repeated). */
GF__PRIVATE gf_status gf__trans_track_steps(gf_moc_trans *t, const gf__moc_k *k, unsigned char *base,
                                            const gf__trans_layout *L, int retry) {
    gf_real trac = t->max_rel_traction, yield = t->max_yield;
    gf_status st;
    for (;;) {
        gf_real next;
        int i;
        t->max_rel_traction = trac;
        t->max_yield = yield;
        st = gf__trans_track(t, k, base, L);
        t->have_track = 1;
        if (t->track.max_rel_traction > t->max_rel_traction) t->max_rel_traction = t->track.max_rel_traction;
        for (i = 0; i < t->track.n_disc; i++)
            gf__trans_check(&t->track.disc[i], t->par.base.phi, &t->max_rel_traction, &t->max_yield);
        if (!retry || !(st == GF_ENOCONV || st == GF_EDOMAIN)) return st;
        next = gf__disc_retry_ratio(t->cfg.step_ratio, t->track.fail_strip);
        if (next == GF_R(0.0)) return st;
        t->cfg.step_ratio = next;
    }
}

/* gf_moc_trans_init, the wall corner L_N: compatible (psi-(L_N) = psi_w within corner_tol), or
   the beta-type corner discontinuity (4.94), refused (before the Cauchy march) where it is a fan
   (psi-(L_N) > psi_w) or where its slope would take it at or above the plane, into the bin. */
GF__PRIVATE gf_status gf__trans_corner(gf_moc_trans *t, gf_real phi, int tracked) {
    int n = t->n;
    gf_real pp = t->plane[n].psi_minus, pm = t->psi_w;
    t->corner_psi_minus = pp;
    t->corner_eta = GF_R(0.5) * (pp + pm) - GF_R(0.5) * GF_ACOS(GF_SIN(phi) * GF_COS(pp - pm));
    t->corner_compatible = !tracked;
    if (tracked && !(pp < pm)) {
        gf__why(t->why, "wall corner: psi- = %.4g deg > psi_w = %.4g deg: a fan, not a discontinuity "
                "(not tracked)", (double)gf_deg(pp), (double)gf_deg(pm));
        t->fail_a = t->fail_b = n;
        return GF_EUNSUPPORTED;
    }
    if (tracked && !(t->corner_eta < GF_R(0.0))) { /* leaves at or above the plane */
        gf__why(t->why, "wall corner: the corner discontinuity would leave at eta = %.3g deg >= 0, up into the bin: "
                "not tracked", (double)gf_deg(t->corner_eta));
        t->fail_a = t->fail_b = n;
        return GF_EUNSUPPORTED;
    }
    return GF_OK;
}

GFDEF gf_status gf_moc_trans_init(const gf_moc_trans_params *par, const gf_moc_config *cfg, void *buf,
                                  size_t bytes, gf_moc_trans *t) {
    gf_moc_trans_params s;
    gf__trans_layout L;
    gf__moc_k k;
    gf__moc_wn *w = NULL;
    gf_real *cx, *cy, *cp, *cs, lim;
    unsigned char *base;
    size_t n1, nn, i;
    int n, b, velocity;
    gf_status st;
    if (!t) return GF_EINVAL;
    memset(t, 0, sizeof *t);
    t->fail_a = t->fail_b = -1;
    t->max_rel_traction = t->max_yield = GF_R(0.0);
    if (!par) {
        gf__why(t->why, "par is NULL");
        return GF_EINVAL;
    }
    s = *par;
    t->par = s;
    t->cfg = gf__trans_resolve(cfg);
    st = gf__trans_validate(&s, &t->cfg, t->why);
    if (st == GF_OK) st = gf__trans_plan(&s, &t->cfg, &L, t->why);
    if (st != GF_OK) return st;
    if (!buf || bytes < L.total) {
        gf__why(t->why, "workspace of %lu bytes, %lu needed", (unsigned long)bytes, (unsigned long)L.total);
        return GF_ETOOSMALL;
    }
    base = gf__align(buf);
    n = t->cfg.n;
    t->n = n;
    t->b = s.x_t * GF_TAN(s.base.theta_w);
    t->sigma_v = gf__trans_sigma_v(&s, t->b);
    t->tau_w = gf__trans_tau_w(&s, t->sigma_v);
    t->psi_w = gf__trans_psi_w(&s.base);
    velocity = (t->cfg.outputs & GF_MOC_OUT_VELOCITY) != 0;
    n1 = (size_t)n + 1;
    nn = n1 * n1;
    t->plane = (gf_moc_disc_node *)(void *)(base + L.plane);
    w = (gf__moc_wn *)(void *)(base + L.w);
    t->cauchy = (gf_moc_node *)(void *)(base + L.cauchy);
    t->axis = (gf_moc_node *)(void *)(base + L.axis);
    cx = (gf_real *)(void *)(base + L.curve);
    cy = cx + 2 * n1; cp = cy + 2 * n1; cs = cp + 2 * n1;
    /* 1. the plane: Janssen "+" traction, closed-form jump (4.73)-(4.77) */
    lim = GF_PI / GF_R(4.0) - s.base.phi / GF_R(2.0);
    for (b = 0; b <= n; b++) {
        gf_moc_disc_node *o = &t->plane[b];
        st = gf_moc_trans_plane_point(&s, t->b * (gf_real)b / (gf_real)n, o, t->why);
        if (st != GF_OK) { t->fail_b = b; return st; }
        if (b == n) o->y = t->b; /* exactly on the wall */
        gf__trans_check(o, s.base.phi, &t->max_rel_traction, &t->max_yield);
        if (!(GF_FABS(o->psi_minus) < lim)) {
            gf__why(t->why, "plane point %d: |psi-| = %g >= pi/4 - phi/2: not a Cauchy line for the march down",
                    b, (double)o->psi_minus);
            t->fail_b = b;
            return GF_ENOSOLUTION;
        }
    }
    /* 2. the wall corner L_N */
    st = gf__trans_corner(t, s.base.phi, L.tracked);
    if (st != GF_OK) return st;
    /* 3. the Cauchy march */
    gf__moc_setk(&k, &s.base, &t->cfg, t->psi_w);
    memset(w, 0, nn * sizeof *w);
    st = gf__trans_cauchy(t, &k, w, velocity);
    if (st != GF_OK) return st;
    for (i = 0; i < nn; i++) gf__trans_out(&w[i], &t->cauchy[i]);
    t->n_cauchy = nn;
    for (b = 0; b <= n; b++) t->axis[b] = t->cauchy[gf_moc_trans_index(n, -b, b)];
    t->n_axis = n + 1;
    if (L.tracked) { /* 4a. the corner discontinuity and its reflections, down to r_out */
        st = gf__trans_track_steps(t, &k, base, &L, !cfg || cfg->step_ratio == GF_R(0.0));
        if (st != GF_OK) {
            gf__why(t->why, "corner discontinuity: %s", t->track.why);
            return st;
        }
        t->why[0] = '\0';
        return GF_OK;
    }
    /* 4b. beta-line N (axis first, 2n+1 nodes) starts the plain march of the hopper below */
    for (i = 0; i < 2 * n1 - 1; i++) {
        const gf__moc_wn *c = &w[(size_t)n * (size_t)n + i]; /* (a = i - n, b = n) */
        cx[i] = c->x; cy[i] = c->y; cp[i] = c->p; cs[i] = c->psi;
    }
    cs[2 * n1 - 2] = t->psi_w; /* within corner_tol of the jump value */
    {
        gf_moc_config m = gf__trans_below_config(&t->cfg, cx, cy, cp, cs);
        st = gf_moc_init(&s.base, &m, base + L.below, L.below_bytes, &t->below);
        if (st != GF_OK) {
            gf__why(t->why, "march below beta-line N: %s", t->below.why);
            return st;
        }
        t->have_below = 1;
    }
    return GF_OK;
}

GFDEF gf_status gf_moc_trans_create(const gf_moc_trans_params *par, const gf_moc_config *cfg,
                                    const gf_allocator *alloc, gf_moc_trans *t) {
    size_t bytes = 0;
    void *mem;
    gf_status st;
    if (!t) return GF_EINVAL;
    memset(t, 0, sizeof *t);
    st = gf_moc_trans_workspace_size(par, cfg, &bytes, NULL);
    if (st != GF_OK) return gf_moc_trans_init(par, cfg, NULL, 0, t);
    st = gf__create_buffer(alloc, bytes, t->why, &mem);
    if (st != GF_OK) {
        t->fail_a = t->fail_b = -1;
        return st;
    }
    st = gf_moc_trans_init(par, cfg, mem, bytes, t);
    return gf__create_adopt(st, alloc, mem, 1, &t->mem_, &t->alloc_); /* destroy releases it */
}

GFDEF void gf_moc_trans_destroy(gf_moc_trans *t) {
    if (!t) return;
    gf__release_buffer(&t->alloc_, &t->mem_);
    t->have_below = t->have_track = 0;
    t->plane = NULL;
    t->cauchy = t->axis = NULL;
    t->n_cauchy = 0;
    memset(&t->track, 0, sizeof t->track);
    memset(&t->below, 0, sizeof t->below);
}

GFDEF int gf_moc_trans_above_corner(const gf_moc_trans *t, gf_real x, gf_real y) {
    const gf_moc_disc *d;
    int i, i0, i1;
    if (!t || !t->have_track || t->track.n_strips < 1) return 1;
    d = &t->track;
    i0 = d->strips[0].disc0;
    i1 = i0 + d->strips[0].ndisc - 1;
    for (i = i0; i < i1; i++) { /* L_N .. E: y falls from b to 0 */
        const gf_moc_disc_node *u = &d->disc[i], *v = &d->disc[i + 1];
        gf_real lo = u->y < v->y ? u->y : v->y, hi = u->y < v->y ? v->y : u->y;
        if (y >= lo && y <= hi) {
            gf_real xd = hi > lo ? u->x + (v->x - u->x) * (y - u->y) / (v->y - u->y) : gf__moc_max(u->x, v->x);
            return x >= xd;
        }
    }
    return y > d->disc[i0].y ? 1 : x >= d->disc[i1].x;
}

/* END SECTION: TRANSITION SCENE implementation */

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_IMPLEMENTATION */
/* Licence: see the end of granflow.h (dual MIT / public domain). */
