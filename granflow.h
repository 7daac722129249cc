/* granflow.h - v0.2.0 - public domain / MIT - slow granular flow in hoppers and silos

   The core of granflow: types, status codes, allocation, stresses, Mohr-Coulomb yield, wall
   conditions, the double-shearing kinematics, elastic-plastic tangents and implicit returns
   (thesis ch. 2-3), the radial stress field of a wedge or conical hopper (thesis sec. 4.5.2),
   Jenike's mass-flow boundary from it, and the EN 1991-4 silo loads beside them.
   granflow_moc.h (method of characteristics) and granflow_fem.h (finite elements) build on it.
   The design behind it: docs/design.md.

   DO THIS
   -------
     #define GRANFLOW_IMPLEMENTATION      in exactly ONE C or C++ file, before the include
     #include "granflow.h"
   Every other file includes the header without the define. The implementation sits outside the
   include guard, so including granflow.h again after the define (e.g. after another header that
   included it first) also works. Compile: cc file.c -lm

   EXAMPLE (examples/quick_rsf.c: make test compiles and runs it and checks this copy)
   -------
     // quick_rsf.c - the radial stress field of a wedge hopper (granflow.h): the thesis's case 1.
     // Build: cc examples/quick_rsf.c -I. -lm      Run: build/quick_rsf  (no options)
     // Prints a CSV header and one line: gamma(0), the wall angle psi_bar_w and the wall's stress
     // ratios, which must satisfy tau/sigma_n = tan(phi_w) (the built-in check).
     #define GRANFLOW_IMPLEMENTATION
     #include "granflow.h"
     #include <stdio.h>
     #include <string.h>

     int main(int argc, char **argv) {
         gf_rsf_params par = gf_rsf_params_defaults(); // theta_w 23, phi 30, phi_w 11.5 deg
         gf_rsf rsf;
         gf_real tau_over_sigma_n, sigma_n_over_rho_g_r;
         gf_status st;
         if (argc > 1) { // no options: --help says so, anything else is an error
             int help = argc == 2 && strcmp(argv[1], "--help") == 0;
             fprintf(help ? stdout : stderr, "usage: %s  (no options: the thesis's case 1)\n",
                     argv[0]);
             return help ? 0 : 2;
         }

         st = gf_rsf_create(&par, NULL, NULL, &rsf); // NULL config: default numerics, NULL: malloc
         if (st != GF_OK) {
             fprintf(stderr, "gf_rsf_create: %s: %s\n", gf_status_string(st), rsf.why);
             return 1;
         }
         st = gf_rsf_wall_ratios(&rsf, &tau_over_sigma_n, &sigma_n_over_rho_g_r);
         if (st != GF_OK) {
             fprintf(stderr, "gf_rsf_wall_ratios: %s\n", gf_status_string(st));
             gf_rsf_destroy(&rsf);
             return 1;
         }

         printf("gamma0,psi_bar_w_deg,gamma_w,wall_sigma_n_over_rho_g_r,wall_tau_over_sigma_n,"
                "tan_phi_w\n");
         printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", (double)rsf.gamma0,
                (double)gf_deg(rsf.psi_bar_w), (double)rsf.gamma_w, (double)sigma_n_over_rho_g_r,
                (double)tau_over_sigma_n, (double)GF_TAN(par.phi_w));
         gf_rsf_destroy(&rsf);
         return 0;
     }

   OPTIONS
   -------
   Compile-time, the same value in EVERY translation unit:
     GRANFLOW_REAL_FLOAT     gf_real is float instead of double (default double).
     GRANFLOW_STATIC         all API functions (and file-scope data) are static; use it when the
                             implementation is private to one file. Each TU then has its own copy.
   Compile-time, only where GRANFLOW_IMPLEMENTATION is defined:
     GF_SIN GF_COS GF_TAN GF_ASIN GF_ACOS GF_ATAN GF_ATAN2 GF_SQRT GF_FABS GF_EXP GF_LOG GF_POW
     GF_FLOOR                 libm overrides; <math.h> is included only if one is left undefined.
     GF_MALLOC(sz) GF_FREE(p) the default allocator behind a NULL gf_allocator (malloc/free).
     GF_ASSERT(x)             programmer errors only (never bad input); default assert().
     GRANFLOW_ALLOW_FAST_MATH the implementation stops with an #error under -ffast-math or
                              -ffinite-math-only (the compiler may then drop NaN/Inf checks);
                              this builds it anyway. GF_ISFINITE reads bits, so NaN/Inf inputs
                              are still refused; a NaN made inside a computation may go unseen.
   Config fields (zero = the default; a NULL config pointer = every default):
     gf_rsf_config (radial stress field)   default (double)        default (float)
       method                              GF_RSF_DOPRI5           same
       steps                               RK4 256, DOPRI5 4096    same
       rtol, atol                          1e-13, 1e-15            1e-6, 1e-7
       shoot_tol                           1e-14                   1e-6
       max_shoot_iter                      200                     same
       scan_points                         200                     same
       scan_gamma_min, scan_gamma_max      1e-4, 1e4               same
       max_step                            theta_w / 16            same
     gf_en1991_config (EN 1991-4 loads)
       n_form                              GF_EN1991_N_DERIVED (slice equilibrium)
     gf_jenike_config (mass-flow boundary)
       tol                                 1e-7 rad (the boundary's resolution)
       theta_lo, theta_hi                  0.5 deg, 89.9 deg (the range searched)
       step                                5 deg (the coarse scan)
       rsf                                 the gf_rsf_config defaults above
   Physical parameters have no defaults: the gf_*_params_defaults() functions fill a published
   case, and a zero field means zero (phi_w = 0 is a frictionless wall).

   CONVENTIONS
   -----------
   - SI units; angles in radians in the API (gf_rad, gf_deg convert).
   - Plane strain, tension positive (thesis sec. 2.2). p = -(s1+s2)/2, q = (s1-s2)/2 >= 0,
     psi = angle from +x to the algebraically greatest principal stress s1.
   - Voigt order (xx, yy, xy); stress vectors hold sigma_xy, strain-rate vectors hold the
     engineering shear 2 d_xy (thesis (5.46)).
   - Poisson's ratio is `poisson` (nu_P); `nu` alone is the dilatancy angle (the thesis uses one
     letter for both; the code does not).
   - Hopper: x up the axis, apex at the origin, wall y = x tan(theta_w), gravity -x.
     Passive state: psi = 0 on the axis, psi_bar_w = (phi_w + asin(sin phi_w / sin phi))/2 (2.26).
   - Every entry point returns a gf_status (GF_OK = 0, negative codes, gf_status_string) and
     results carry `char why[GF_WHY_SIZE]` (128) naming the offending parameter; the library
     never prints, never exits, never aborts on bad input.
   - The core never mallocs behind your back: solvers offer "ask, then fill"
     (`..._workspace_size` then `..._init` on your buffer) and a convenience `..._create` taking
     a gf_allocator (NULL = malloc/free) with a user pointer, released by `..._destroy`.

   THREAD SAFETY
   -------------
   No mutable globals, no static locals: every function is reentrant and state lives in
   caller-owned structs. Functions are safe to call concurrently on different objects; one
   object must not be used by two threads at once.

   LIMITS
   ------
   - Cohesionless material (c = 0 in (2.7)), constant phi; plane strain except the conical
     radial field (gf_rsf_params.geometry = GF_GEOMETRY_AXISYMMETRIC).
   - The radial stress field is the passive one and needs 0 <= phi_w < phi; the conical field
     exists only up to Jenike's mass-flow limit (beyond: GF_ENOSOLUTION, gf_rsf_margin tells).
   - The thesis's sec. 3.4 tangent cannot be coded as printed (see (3.63) in the index); the
     dilatant elastic-plastic H is used instead. H is not symmetric and is indefinite in every
     realistic state (gf_ds_tangent WARNINGS): never factor it blindly.
   - Float builds (GRANFLOW_REAL_FLOAT) reach float accuracy, not double's.
   - EN 1991-4: the symmetrical filling and discharge loads only.

   EQUATION INDEX (thesis equation -> function; corrections of misprints noted)
   --------------
     (2.1)         gf_stress_from_pqpsi, gf_stress_to_pqpsi  sigma_xx = -p + q cos 2psi
     (2.2)         gf_stress_from_pqpsi, gf_stress_to_pqpsi  sigma_yy = -p - q cos 2psi
     (2.3)         gf_stress_from_pqpsi, gf_stress_to_pqpsi  sigma_xy = q sin 2psi
     (2.4)         gf_stress_principal, gf_stress_to_pqpsi   p = -(s1 + s2)/2
     (2.5)         gf_stress_principal, gf_stress_to_pqpsi   q = (s1 - s2)/2
     (2.7)         gf_mc_yield, gf_mc_yield_checked, gf_mc_gradient (cohesionless, c = 0),
                   gf_mc_return (drift correction at fixed p, psi; gf_mc_return_derivative
                   with its derivative), gf_mc_return_dilatant
                   (backward-Euler return of the coaxial flow with dilatancy (3.10) on d^p),
                   gf_mc_return_tangent (the same with its consistent tangent);
                   axisymmetric (three principal stresses, the hoop stress one of them):
                   gf_mc_yield_axi, gf_mc_return_axi (main plane, edges, apex, tangent),
                   gf_ds_return_axi (docs/axisymmetric.md)
     (2.12)        gf_stress_spin            (w_xy = (vx,y - vy,x)/2)
     (2.18)        gf_ds_velocity_residuals  at nu = 0 (Spencer; the same code path)
     (2.19)        gf_ds_velocity_residuals  at nu = 0
     (2.21)        gf_ds_velocity_residuals  (the dilatant velocity equations, = (3.12); the tests
                                              check the radial field's velocity against them)
     (2.22)        gf_ds_velocity_residuals  (= (3.13))
     (2.23)        gf_wall_traction          (the wall at -theta_w, mirror of (2.24))
     (2.24)        gf_wall_traction, gf_rsf_wall_ratios (tau = sigma_n tan phi_w; the radial
                                              field's built-in check |s_rt/s_tt| = tan phi_w at
                                              theta_w, from the integrated wall knot)
     (2.25)        gf_wall_psi_bar           (sin(2 psi_bar_w - phi_w) = sin phi_w / sin phi)
     (2.26)        gf_wall_psi_bar           (passive root)
     (2.27)        gf_wall_psi_bar           (active root)
     (3.10)        gf_ds_flow_residuals      (coded as sin nu [..] = cos(phi-nu) tr d, regular
                                              at nu = 0), gf_ds_return (the backward-Euler
                                              double-shearing step, docs/discharge.md sec. 9)
     (3.11)        gf_ds_flow_residuals, gf_ds_return (w_xy + Omega from (3.46))
     (3.12)        gf_ds_velocity_residuals  (the same in velocities; Butterfield-Harkness check
                                              in the tests)
     (3.13)        gf_ds_velocity_residuals
     (3.14)        gf_ds_char_angles         (d/ds_alpha)
     (3.15)        gf_ds_char_angles         (d/ds_beta)
     (3.16)        gf_ds_char_residuals      (d/dx from the characteristic derivatives: the
                                              transformation behind r28, r29 below)
     (3.17)        gf_ds_char_residuals      (d/dy likewise)
     (3.18)        gf_ds_char_velocity       (v_x from v_alpha, v_beta)
     (3.19)        gf_ds_char_velocity       (v_y)
     (3.28)        gf_ds_char_residuals, gf_ds_char_coefficients (right as printed, incl. the
                                              dphi/ds terms: r28 = -(r12+r13)/2)
     (3.29)        gf_ds_char_residuals, gf_ds_char_coefficients (r29 = -(r12-r13)/2)
     (3.30)        gf_ds_char_residuals, gf_ds_char_coefficients (constant phi, nu)
     (3.31)        gf_ds_char_residuals, gf_ds_char_coefficients (constant phi, nu)
     (3.37)        gf_stress_to_pqpsi        (C = cos 2psi, S = sin 2psi from the stress)
     (3.38)        gf_ds_flow_residuals      (derivation of (3.46); omega_xy is w_xy: misprint)
     (3.42)        gf_stress_spin            (yy entry is s_yy_dot + 2 s_xy w_xy: sign)
     (3.43)        gf_ds_flow_residuals      ((3.43)_2 and (3.44) are one relation,
                                              sr_xx - sr_yy = s_xx_dot - s_yy_dot - 4 s_xy w)
     (3.44)        gf_ds_flow_residuals      (see (3.43))
     (3.45)        gf_ds_flow_residuals      (4 q^2 Omega)
     (3.46)        gf_ds_flow_residuals      (w_xy + Omega from the Jaumann rate)
     (3.52)        gf_elastic_matrix         (plane strain, engineering shear (5.46), D33 = G),
                   gf_elastic_matrix_axi     (axisymmetric (rr, zz, rz, tt): the hoop row
                                              lambda, lambda, 0, lambda + 2G)
     (3.53)        gf_ds_tangent             (consistency a^T sigma_dot = 0; at nu = 0 the
                                              closed form H = K u m^T + Gs b b^T)
     (3.54)        gf_ds_tangent             (consistency with d^e = d - d^p)
     (3.55)        gf_ds_tangent             (the multiplier's equation)
     (3.56)        gf_ds_tangent             (alpha; D^lambda = D (I - s a^T D / lambda))
     (3.57)        gf_ds_tangent             (sigma_ring = D^lambda d + beta D^lambda s_ring)
     (3.58)        gf_ds_tangent             (the same, rearranged)
     (3.59)        gf_ds_tangent             (its matrix is D^ of the notation list, not
                                              D^lambda: misprint; with engineering shear its
                                              third column is -2D13 beta, -2D23 beta, 1 - 2D33
                                              beta)
     (3.60)        gf_ds_tangent             (sigma_ring = H d)
     (3.61)        gf_ds_tangent             (H = (D^)^-1 D^lambda; printed as the identity
                                              (D^lambda)^-1 D^lambda: misprint)
     (3.66)        gf_ds_tangent             (beta = sin(phi-nu)/(2q cos nu) of the dilatant H
                                              = Kn u w^T + Gn b b^T, Gn = G/(1 - 2G beta))
     (4.36)        gf_wall_psi               (psi_w = theta_w + psi_bar_w, passive and active)
     (4.45)        gf_rsf_rhs                (polar equilibrium; with the hoop terms for
                                              GF_GEOMETRY_AXISYMMETRIC, Jenike's cone,
                                              Haar-von Karman hoop = the major compressive
                                              stress: docs/conical.md)
     (4.46)        gf_rsf_rhs                (likewise)
     (4.47)        gf_rsf_polar_stress, gf_rsf_eval (sigma_rr)
     (4.48)        gf_rsf_polar_stress, gf_rsf_eval (sigma_tt)
     (4.49)        gf_rsf_polar_stress, gf_rsf_eval (sigma_rt)
     (4.50)        gf_rsf_polar_stress, gf_rsf_eval (q = r rho g gamma; dense output)
     (4.51)        gf_rsf_rhs                (right as printed; re-derived from polar
                                              equilibrium; tests: Cartesian equilibrium by
                                              differences)
     (4.52)        gf_rsf_rhs                (likewise)
     (4.53)        gf_rsf_init, gf_rsf_create (shooting on gamma(0): scan + Brent; RK4 or
                                              DOPRI5, cubic Hermite dense output; the cone:
                                              largest root by a downward scan and fold search,
                                              gf_rsf_margin the mass-flow limit)
     (4.54)        gf_rsf_beta_line          (the + sign is the beta family: tests check
                                              d ln r/d theta = cot(psi_bar + pi/4 + phi/2))
     (4.55)        gf_rsf_beta_line          (composite Simpson, even panel count per node gap)
     (4.56)        gf_rsf_point
     (4.71)        gf_rsf_velocity_h         (the cone: the in-plane relation unchanged)
     (4.72)        gf_rsf_velocity_h         (composite Simpson on the dense-output knot
                                              intervals; right as printed, nu = 0 only: tests
                                              check (2.21)/(2.22) by differences; the cone:
                                              v_r = h/r^2, factor 3 for 2)
     (4.73)        gf_stress_traction        (sigma_nn)
     (4.74)        gf_stress_traction        (sigma_nt)
     (5.46)        gf_elastic_matrix         (the engineering-shear convention)
   not used (cited here, implemented nowhere in granflow):
     (3.4)         (derivation only; misprint: the 2nd term is dv_eta/deta sin th_a cos th_b)
     (3.6)         (derivation only; after it cos(phi - eta) is cos(phi - nu))
     (3.63)        (sec. 3.4's d = alpha s - beta s_dot is trace-free: cannot dilate, and the
                   rigid-plastic h_ij it leads to is singular for all parameters; the printed
                   h_ij also misprint h12, h22, h32 and carry spurious -1s: tests/test_tangent.c)
     (3.64)        (sec. 3.4, as (3.63))
     (3.65)        (sec. 3.4, as (3.63))
     (3.67)        (sec. 3.4, as (3.63))

   EN 1991-4 INDEX (Eurocode 1 Part 4, EN 1991-4:2006 clause -> function; NOT thesis numbers)
   ------------------------------------------------------------------------------------------
   Every entry starts "EN 1991-4"; derivations, sources and peer comparisons: docs/en1991.md.
     EN 1991-4 1.5 (slenderness classes)      gf_en1991_loads (squat 0.4-1, intermediate 1-2,
                                              slender >= 2; h_c/d_c < 0.4 refused)
     EN 1991-4 (5.1)-(5.7) (slender, Janssen) gf_en1991_bin_at (z0 (5.5), p_h0 (5.4), Y_J
                                              (5.6), p_hf/p_wf/p_vf (5.1)-(5.3), n_zSk (5.7))
     EN 1991-4 (5.18),(5.19),(5.21),(5.22)    gf_en1991_bin_at, gf_en1991_loads (p_he = C_h p_hf,
                                              p_we = C_w p_wf; C_h 1.15, C_w 1.10)
     EN 1991-4 (5.71)-(5.81) (squat, inter.)  gf_en1991_bin_at (Y_R (5.75), n (5.76), h0
                                              (5.77)/(5.78), p_vf = gamma z_V (5.79)/(5.80))
     EN 1991-4 5.3.2 (discharge factors)      gf_en1991_loads (C_h = 1 + 0.15 C_S, C_w = 1 +
                                              0.1 C_S, C_S = h_c/d_c - 1; squat 1)
     planar silo (no EN clause)               gf_en1991_loads (A/U = d_c/2, ridge h0 (5.78))
     EN 1991-4 (6.1) steep/shallow, (6.2) p_vft = C_b p_vf      gf_en1991_loads
     EN 1991-4 (6.7) p_v(x)                   gf_en1991_hopper_pv (regular at n = 1)
     EN 1991-4 (6.8) n                        gf_en1991_loads (derived S(F mu cot b + F - 1),
                                              or as printed, S(F mu cot b + F) - 2: n_form)
     EN 1991-4 (6.9)-(6.11) S                 gf_en1991_loads
     EN 1991-4 (6.17),(6.18) filling F_f, n   gf_en1991_loads, gf_en1991_hopper_at
     EN 1991-4 (6.21)-(6.23) discharge F_e    gf_en1991_loads (cos(2 beta + eps): checked
                                              against the plane radial stress field's wall)
     EN 1991-4 (6.26)-(6.28) shallow          gf_en1991_loads (mu_heff; discharge = filling,
                                              EN 1991-4 6.4.3)

   HISTORY
   -------
     0.1.0  first release: core, radial stress field.
     0.2.0  one API shape for the kit (every header): physics in *_params, numerics in
            *_config (zero = default, a NULL config = every default), every *_workspace_size
            takes and fills `why`, every *_init takes any buffer alignment, choices are typed
            enums. GF_WHY_SIZE (128) sizes every why[].
            renamed: gf_rsf_workspace_size(par, cfg, bytes) -> (par, cfg, bytes, why); it
            also validates par now
            renamed: gf_rsf_config.method: int -> gf_rsf_method
     (next) gf_geometry (GF_GEOMETRY_PLANE / _AXISYMMETRIC); the conical radial stress field
            (gf_rsf_params.geometry, .hoop; gf_rsf_margin, gf_rsf_hoop_stress); the plane
            field unchanged to the last bit. EN 1991-4 silo loads (gf_en1991_*). Jenike's
            mass-flow boundary (gf_jenike_*; the wedge boundary of Jenike's plane-flow charts,
            gf_jenike_theta_plane, and gf_jenike.theta_plane; gf_jenike_h from the charted H
            curves: cone (130 + theta)/65, slot digitised). Implicit returns with consistent
            tangents (gf_mc_return_tangent, gf_ds_return; its ds/ds0 for a discharge whose
            step-start stress moves with the iterate). Axisymmetric stress states (rr, zz, rz,
            tt): gf_elastic_matrix_axi, gf_stress_principal_axi, gf_mc_yield_axi,
            gf_mc_return_axi, gf_ds_return_axi; gf_return_branch GF_RETURN_EDGE. The manual
            in the one layout of the three headers; the equation index one number per line.
            GF_ISFINITE reads the bits (it held nothing under -ffast-math); the implementation
            stops with an #error under -ffast-math unless GRANFLOW_ALLOW_FAST_MATH.
            gf_mc_return_derivative (the drift correction with its derivative).
*/
#ifndef GRANFLOW_H
#define GRANFLOW_H

#define GRANFLOW_VERSION_MAJOR 0
#define GRANFLOW_VERSION_MINOR 2
#define GRANFLOW_VERSION_PATCH 0
#define GRANFLOW_VERSION 200 /* major*10000 + minor*100 + patch */

#include <stddef.h> /* size_t */

#if defined(__GNUC__) || defined(__clang__)
#define GF__UNUSED __attribute__((unused))
#else
#define GF__UNUSED
#endif

#ifdef GRANFLOW_STATIC
#define GFDEF static GF__UNUSED
#else
#define GFDEF extern
#endif
/* private functions of the implementation */
#define GF__PRIVATE static GF__UNUSED
/* a private worker that is specialised at each call (a constant argument selects a branch) */
#if defined(__GNUC__) || defined(__clang__)
#define GF__INLINE inline __attribute__((always_inline))
#elif defined(_MSC_VER) && !defined(__cplusplus)
#define GF__INLINE __inline /* MSVC's C before C11 */
#else
#define GF__INLINE inline
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------------
   Real type
   ------------------------------------------------------------------------------------------ */
#ifdef GRANFLOW_REAL_FLOAT
typedef float gf_real;
#define GF_R(x) (x##f)
#define GF_REAL_EPSILON 1.1920928955078125e-07f
#else
typedef double gf_real;
#define GF_R(x) (x)
#define GF_REAL_EPSILON 2.220446049250313080847e-16
#endif
#define GF_PI GF_R(3.14159265358979323846264338327950288)

/* x is finite (neither NaN nor +-Inf), without <math.h>, decided from its bits (the IEEE 754
   exponent field is not all ones), not by arithmetic: it holds under -ffast-math and
   -ffinite-math-only too, where x - x == x - x folds to 1. x is read as a float when
   sizeof(x) == sizeof(float), else as a double. */
#if defined(__GNUC__) || defined(__clang__)
#define GF__MEMCPY __builtin_memcpy
#else
#include <string.h>
#define GF__MEMCPY memcpy
#endif
typedef char gf__finite_bits_sizes[sizeof(unsigned long long) == sizeof(double) &&
                                   sizeof(unsigned int) == sizeof(float) ? 1 : -1];
static GF__UNUSED int gf__finite_bits_d(double x) {
    unsigned long long b;
    GF__MEMCPY(&b, &x, sizeof b);
    return (b & 0x7ff0000000000000ULL) != 0x7ff0000000000000ULL;
}
static GF__UNUSED int gf__finite_bits_f(float x) {
    unsigned int b;
    GF__MEMCPY(&b, &x, sizeof b);
    return (b & 0x7f800000u) != 0x7f800000u;
}
#define GF_ISFINITE(x)                                                                          \
    (sizeof(x) == sizeof(float) ? gf__finite_bits_f((float)(x)) : gf__finite_bits_d((double)(x)))

/* ---------------------------------------------------------------------------------------------
   Status codes: one list, stable numbers (tests and users may compare against them).
   ------------------------------------------------------------------------------------------ */
#define GF_STATUS_LIST(X)                                                                      \
    X(GF_OK, 0, "ok")                                                                          \
    X(GF_EINVAL, -1, "invalid argument")                                                       \
    X(GF_ENOSOLUTION, -2, "no solution exists for these parameters")                           \
    X(GF_ENOCONV, -3, "iteration did not converge")                                            \
    X(GF_ESINGULAR, -4, "singular or numerically singular matrix")                             \
    X(GF_ENOMEM, -5, "out of memory")                                                          \
    X(GF_ETOOSMALL, -6, "buffer too small")                                                    \
    X(GF_EMESH, -7, "bad mesh (inverted or degenerate element)")                               \
    X(GF_EDOMAIN, -8, "a point left the domain")                                               \
    X(GF_ENONFINITE, -9, "a non-finite value (NaN or Inf) appeared")                           \
    X(GF_EUNSUPPORTED, -10, "case not supported")

typedef enum gf_status {
#define GF__STATUS_ENUM(name, value, text) name = value,
    GF_STATUS_LIST(GF__STATUS_ENUM)
#undef GF__STATUS_ENUM
    GF_STATUS_MIN_ = -10
} gf_status;

/* Size of every `why` buffer: results carry `char why[GF_WHY_SIZE]`, and a `char *why`
   argument (NULL allowed) must point to at least GF_WHY_SIZE bytes. */
#define GF_WHY_SIZE 128

/* A short constant English description ("out of memory"); never NULL. */
GFDEF const char *gf_status_string(gf_status s);
/* The enumerator's name ("GF_ENOMEM"); never NULL. */
GFDEF const char *gf_status_name(gf_status s);

/* ---------------------------------------------------------------------------------------------
   Geometry: one switch for the whole kit. PLANE is plane strain (a wedge hopper, a planar silo);
   AXISYMMETRIC is a body of revolution about the x axis (a conical hopper, a circular silo):
   the meridian plane carries the same in-plane fields plus the hoop (circumferential) stress.
   ------------------------------------------------------------------------------------------ */
typedef enum gf_geometry {
    GF_GEOMETRY_PLANE = 0,       /* plane strain (default) */
    GF_GEOMETRY_AXISYMMETRIC = 1 /* axisymmetric about x: conical hopper, circular silo */
} gf_geometry;

/* ---------------------------------------------------------------------------------------------
   Allocation. A NULL allocator, or NULL functions in it, mean malloc/free.
   ------------------------------------------------------------------------------------------ */
typedef struct gf_allocator {
    void *(*alloc_fn)(size_t bytes, void *user);
    void (*free_fn)(void *ptr, void *user);
    void *user;
} gf_allocator;

GFDEF void *gf_alloc(const gf_allocator *a, size_t bytes);
GFDEF void gf_free(const gf_allocator *a, void *ptr);

/* Overflow-checked size arithmetic: return 1 and set *out on success, 0 on overflow. */
GFDEF int gf_size_mul(size_t a, size_t b, size_t *out);
GFDEF int gf_size_add(size_t a, size_t b, size_t *out);

/* ---------------------------------------------------------------------------------------------
   Small shared helpers (used by every module)
   ------------------------------------------------------------------------------------------ */
/* Angles: degrees <-> radians. */
GFDEF gf_real gf_deg(gf_real radians);
GFDEF gf_real gf_rad(gf_real degrees);

/* Solve the 2x2 system [a b; c d] x = (e, f). Returns GF_ESINGULAR when |det| is below
   GF_REAL_EPSILON times the matrix scale, GF_ENONFINITE when the solution overflows (x, y are
   then left untouched). */
GFDEF gf_status gf_solve2(gf_real a, gf_real b, gf_real c, gf_real d, gf_real e, gf_real f,
                          gf_real *x, gf_real *y);

/* =============================================================================================
   BEGIN SECTION: CONSTITUTIVE (stresses, Mohr-Coulomb, wall conditions, kinematics, tangents)
   ========================================================================================== */

/* MANUAL OF THIS SECTION
   Stress vectors s = (s_xx, s_yy, s_xy), tension positive; strain-rate vectors
   e = (d_xx, d_yy, 2 d_xy) (engineering shear); 3x3 matrices row-major, M[3*i + j].
   Angles in radians. phi (internal friction) must lie in (0, pi/2), the dilatancy nu in
   [0, phi] (nu = 0 is Spencer's incompressible double shearing, nu = phi the associated
   Mohr-Coulomb flow rule), Poisson's ratio `poisson` in (-1, 1/2), Young's modulus E > 0.
   Every function that returns gf_status checks its input (NaN/Inf -> GF_EINVAL) and never
   writes NaN/Inf; the outputs are left untouched when the status is not GF_OK unless the
   function's comment says otherwise (the tangents write D with GF_ESINGULAR). */

/* (2.1)-(2.5): s <-> (p, q, psi). p = -(s1+s2)/2, q = (s1-s2)/2 >= 0, psi the angle from +x to
   s1 (the algebraically greatest principal stress) in (-pi/2, pi/2]. At q = 0 (isotropic
   state) psi is undefined and returned as 0. from_pqpsi: GF_EINVAL for q < 0 or NaN/Inf. */
GFDEF gf_status gf_stress_to_pqpsi(const gf_real s[3], gf_real *p, gf_real *q, gf_real *psi);
GFDEF gf_status gf_stress_from_pqpsi(gf_real p, gf_real q, gf_real psi, gf_real s[3]);

/* Principal stresses s1 >= s2 (in-plane; tension positive). */
GFDEF gf_status gf_stress_principal(const gf_real s[3], gf_real *s1, gf_real *s2);

/* Tractions on a plane whose unit normal n makes the angle eta with +x, (4.73)-(4.74):
   sigma_nn = n.s.n (tension positive), sigma_nt = t.s.n with t = n turned by +90 degrees. */
GFDEF gf_status gf_stress_traction(const gf_real s[3], gf_real eta, gf_real *sigma_nn,
                                   gf_real *sigma_nt);

/* The Jaumann (co-rotational) rate convention of sec. 3.3: sigma_ring = sigma_dot + s w - w s,
   w the spin tensor with w_xy = (dv_x/dy - dv_y/dx)/2 (2.12). Writes sw = s w - w s in Voigt
   form, = (-2 s_xy w_xy, 2 s_xy w_xy, (s_xx - s_yy) w_xy), so sigma_ring = sigma_dot + sw. */
GFDEF gf_status gf_stress_spin(const gf_real s[3], gf_real w_xy, gf_real sw[3]);

/* Mohr-Coulomb yield function of a cohesionless material, (2.7) with c = 0:
   f = 2q - 2p sin(phi) (f < 0 inside the cone, 0 on it; units of stress).
   gf_mc_yield is the fast unchecked form for valid input; for invalid input (NaN/Inf in s,
   phi outside (0, pi/2)) it returns GF_R(1e30), a value no valid state reaches, so that a
   caller's "f <= tol" test sends the point into a status-returning path. gf_mc_yield_checked
   returns the status instead. */
GFDEF gf_real gf_mc_yield(const gf_real s[3], gf_real phi);
GFDEF gf_status gf_mc_yield_checked(const gf_real s[3], gf_real phi, gf_real *f);

/* Gradient a = df/ds of (2.7) (docs/design.md sec. 4), s_xy counted once:
   a = (C + sin phi, -C + sin phi, 2S), C = cos 2psi = (s_xx - s_yy)/(2q), S = sin 2psi = s_xy/q.
   f is not differentiable at the apex q = 0: GF_ESINGULAR there (a not written). */
GFDEF gf_status gf_mc_gradient(const gf_real s[3], gf_real phi, gf_real a[3]);

/* Drift correction: put s back on the yield surface f = 0 keeping p and psi (q := p sin phi).
   Rules: p <= 0 (tension or zero mean stress; a cohesionless material carries none) -> s is set
   to the stress-free apex (0, 0, 0); q = 0 with p > 0 (psi undefined) -> psi = 0 is used.
   gf_mc_return_ex also reports *at_apex = 1 for the first rule (NULL allowed). Both return
   GF_OK when s was corrected, GF_EINVAL for NaN/Inf or a bad phi, GF_ENONFINITE when the
   corrected state overflows (|s| near the largest gf_real) (s untouched in both). */
GFDEF gf_status gf_mc_return(gf_real s[3], gf_real phi);
/* gf_mc_return with its derivative: out = the corrected s (gf_mc_return's numbers, s itself
   untouched), dsds = d out / d s (3x3 row-major): with (C, S) = (cos, sin) 2 psi of s and
   q' = p sin phi, out = (-p + q' C, -p - q' C, q' S), so
   dsds = (-m + sin phi n) dp^T + q' (dC, -dC, dS)^T, m = (1, 1, 0), n = (C, -C, S),
   dp = -(1, 1, 0)/2, dC = (S^2/2, -S^2/2, -C S)/q, dS = (-C S/2, C S/2, C^2)/q; at the apex
   (p <= 0) dsds = 0; at q = 0 with p > 0 (psi undefined) the psi part is dropped. The FROZEN
   double-shearing update's drift (granflow_fem.h). Errors as gf_mc_return (out, dsds
   untouched). */
GFDEF gf_status gf_mc_return_derivative(const gf_real s[3], gf_real phi, gf_real out[3],
                                        gf_real dsds[9]);

/* Backward-Euler return of the COAXIAL plastic-potential flow with dilatancy nu (the plastic
   flow rule of sec. 2.2 with the dilatancy relation (3.10) applied to d^p, no double-shearing
   rotation term): a trial state s outside the cone (f > 0) becomes s - dgamma D m with the
   plastic strain direction m = (C + t, -C + t, 2S) (engineering shear), t = sin nu/cos(phi-nu)
   (tr d^p = t (d^p_1 - d^p_2)), at the trial's psi, and dgamma = f / (4 (G + K t sin phi)),
   which makes f = 0 exactly: D m = 2 (K t + G C, K t - G C, G S) keeps psi and moves p up by
   2 K t dgamma and q down by 2 G dgamma (closed form, no iteration). Its rate limit is the
   non-associated tangent D - D m a^T D / (a^T D m) = gf_ds_tangent's H with the rotation
   stiffness Gn replaced by G (tests/test_return_dilatant.c); at nu = 0 it is gf_mc_return
   (fixed p and psi). Where the return passes the apex (q < 0 after it) s becomes the
   stress-free apex (0, 0, 0) and *at_apex = 1 (NULL allowed). A state on or inside the cone
   (f <= 0) is left as it is. GF_EINVAL for NaN/Inf in s or a bad phi, nu (outside [0, phi]),
   E or poisson; GF_ENONFINITE when the result overflows (s untouched in both). */
GFDEF gf_status gf_mc_return_dilatant(gf_real s[3], gf_real E, gf_real poisson, gf_real phi,
                                      gf_real nu, int *at_apex);
GFDEF gf_status gf_mc_return_ex(gf_real s[3], gf_real phi, int *at_apex);

/* Which way an implicit return went (gf_mc_return_tangent, gf_ds_return). */
typedef enum gf_return_branch {
    GF_RETURN_ELASTIC = 0, /* the trial is on or inside the cone: kept */
    GF_RETURN_PLASTIC = 1, /* returned to the cone with plastic flow (multiplier > 0) */
    GF_RETURN_NEUTRAL = 2, /* double shearing only: on the cone at neutral loading (no coaxial
                              plastic flow), the principal axes turned back onto the cone */
    GF_RETURN_APEX = 3,    /* past the apex: the stress-free state (0, 0, 0) */
    GF_RETURN_EDGE = 4     /* three principal stresses only (gf_mc_return_axi): returned to an
                              edge of the Mohr-Coulomb pyramid, two principal stresses equal,
                              two multipliers > 0 (the Haar-von Karman state when the hoop
                              stress is one of the two) */
} gf_return_branch;

/* gf_mc_return_dilatant with its consistent tangent: s = the return of the trial state
   (trial untouched) and dsdt = ds/dtrial (3x3 row-major, NULL allowed), so that the
   derivative of the returned stress with respect to a strain increment de of
   trial = s0 + D de is dsdt D (gf_elastic_matrix's D). Closed form (docs/discharge.md,
   "Returns and their tangents"): on the plastic branch dsdt D = Kn u w^T + (q/q_trial) G b b^T
   (the continuum tangent of the coaxial rule with its rotation stiffness G scaled by
   q/q_trial); the identity on the elastic branch, zero at the apex. *branch (NULL allowed) says
   which. Errors as gf_mc_return_dilatant (s, dsdt untouched). */
GFDEF gf_status gf_mc_return_tangent(const gf_real trial[3], gf_real E, gf_real poisson,
                                     gf_real phi, gf_real nu, gf_real s[3], gf_real dsdt[9],
                                     gf_return_branch *branch);

/* Implicit (backward-Euler) step of the DOUBLE-SHEARING rule with dilatancy nu, the loading
   decision taken at the end of the step: s0 = the stress at the step start, trial = s0 + the
   elastic increment (a time step: s0 + dt (D d - sw(s0)) with gf_stress_spin's sw; a static
   increment: s0 + D de), spin = w_xy dt (0 in a static increment). The plastic strain increment
   is the coaxial flow (3.10) along m = (C + t, -C + t, 2S) PLUS the non-coaxial shear of
   (3.11): gamma_p = -2 sin(phi - nu)/cos(nu) (w_xy dt + dpsi), dpsi the turn of the principal
   axes in the step. Exactly one branch is consistent (docs/discharge.md):
     ELASTIC  the trial is on or inside the cone;
     PLASTIC  s on the cone, coaxial multiplier >= 0, the axes turned by the implicit (3.11):
              2 G s' (theta + delta) = q_trial sin 2 theta (s' = sin(phi - nu)/cos nu, theta
              the turn from the trial, delta = psi_trial - psi_ref, psi_ref = the angle where
              the step reaches the cone less its share of the spin);
     NEUTRAL  where the PLASTIC solution would need a negative multiplier: s on the cone with
              no coaxial plastic flow (neutral loading), p = p_trial, the axes turned just onto
              the cone. Its limit dt -> 0 is the sliding (Filippov) solution of the rate law of
              gf_ds_stress_rate at neutral loading, where that law has no classical solution;
     APEX     past the apex: (0, 0, 0).
   When s0 is inside the cone the part of the step up to the cone is elastic (the yield point
   on the segment s0 -> trial). dsdt = ds/dtrial, dsdw = ds/dspin (NULL allowed each; exact
   derivatives of this map; dsds0 = ds/ds0 (NULL allowed: s0 enters through psi_ref only,
   e.g. a discharge whose step-start stress is advected); at nu = phi (no rotation term) and
   when s0 has no principal
   direction (q0 = 0) the step is gf_mc_return_tangent's). GF_EINVAL for NaN/Inf or bad
   parameters, GF_ENONFINITE on overflow (outputs untouched). */
GFDEF gf_status gf_ds_return(const gf_real s0[3], const gf_real trial[3], gf_real spin,
                             gf_real E, gf_real poisson, gf_real phi, gf_real nu, gf_real s[3],
                             gf_real dsdt[9], gf_real dsdw[3], gf_real dsds0[9],
                             gf_return_branch *branch);

/* ---- axisymmetric stress states (geometry GF_GEOMETRY_AXISYMMETRIC) ---------------------------
   Stress vectors s = (s_rr, s_zz, s_rz, s_tt) in the meridian plane (r = x from the axis, z = y)
   plus the hoop stress s_tt, tension positive; strain vectors (d_rr, d_zz, 2 d_rz, d_tt),
   d_tt = u_r / r; 4x4 matrices row-major, M[4*i + j]. The in-plane part is the plane Voigt
   vector, so p, q, psi of the first three components are the meridian-plane invariants; the
   hoop direction is a principal direction (no s_rt, s_zt by symmetry). Derivations and checks:
   docs/axisymmetric.md. */

/* Isotropic elasticity for (rr, zz, rz, tt): D = [K+G, K-G, 0, K-G; K-G, K+G, 0, K-G;
   0, 0, G, 0; K-G, K-G, 0, K+G] with gf_elastic_matrix's K (= lambda + G) and G: its in-plane
   3x3 block is gf_elastic_matrix's D. Errors as gf_elastic_matrix. */
GFDEF gf_status gf_elastic_matrix_axi(gf_real E, gf_real poisson, gf_real D[16]);

/* Principal stresses of an axisymmetric state, sorted s1 >= s2 >= s3 (the two in-plane ones and
   s_tt). GF_EINVAL for NaN/Inf, GF_ENONFINITE on overflow. */
GFDEF gf_status gf_stress_principal_axi(const gf_real s[4], gf_real sp[3]);

/* Mohr-Coulomb (2.7) on the three principal stresses: f = (s1 - s3) + (s1 + s3) sin phi with
   s1 >= s3 the greatest and least of the in-plane pair and s_tt (c = 0). With s_tt between the
   in-plane pair it is gf_mc_yield of the first three components. GF_R(1e30) for invalid input
   (as gf_mc_yield). */
GFDEF gf_real gf_mc_yield_axi(const gf_real s[4], gf_real phi);

/* The coaxial implicit return (gf_mc_return_tangent) on the three principal stresses: plastic
   potential (s1 - s3) + t (s1 + s3), t = sin nu / cos(phi - nu) (the dilatancy relation (3.10),
   as the plane return), backward Euler in principal-stress space with the principal directions
   of the trial (de Souza Neto, Peric & Owen 2008, ch. 8): the main plane of the greatest and
   least principal stress (PLASTIC; with s_tt between the in-plane pair this is exactly
   gf_mc_return_tangent of the in-plane part, the hoop stress changed by the elastic coupling
   of the plastic dilatation); where that return would reorder the principal stresses, the edge
   s1 = s2 or s2 = s3 with two multipliers (EDGE); past the apex (0, 0, 0, 0) (APEX). s = the
   returned stress (trial untouched), dsdt = ds/dtrial (4x4, NULL allowed): the derivative with
   respect to a strain increment of trial = s0 + D de is dsdt D (gf_elastic_matrix_axi's D);
   the principal-value part is the inverse of each branch's linear system, the in-plane axes'
   part the rotation term (q/q_trial) of the plane return. *branch NULL allowed. GF_EINVAL for
   NaN/Inf or bad parameters, GF_ENONFINITE on overflow (outputs untouched). */
GFDEF gf_status gf_mc_return_axi(const gf_real trial[4], gf_real E, gf_real poisson,
                                 gf_real phi, gf_real nu, gf_real s[4], gf_real dsdt[16],
                                 gf_return_branch *branch);

/* The double-shearing step (gf_ds_return) where it carries over to the axisymmetric state: the
   plane implicit step on the meridian-plane part (its non-coaxial turn of the in-plane axes,
   its loading decision), with no plastic hoop strain (as plane strain has none out of plane) so
   that s_tt changes by the elastic coupling of the in-plane plastic dilatation; then, where the
   hoop stress has left the in-plane pair's range and the three-principal-stress yield function
   is positive, gf_mc_return_axi of that state (the hoop stress held on the pyramid: an EDGE
   return puts it equal to an in-plane principal stress, the Haar-von Karman state). With s_tt
   between the in-plane pair it is exactly gf_ds_return. dsdt (4x4) and dsdw = ds/dspin (4)
   by the chain rule through both parts (NULL allowed). The reasoning and its limits:
   docs/axisymmetric.md. Errors as gf_ds_return. */
GFDEF gf_status gf_ds_return_axi(const gf_real s0[4], const gf_real trial[4], gf_real spin,
                                 gf_real E, gf_real poisson, gf_real phi, gf_real nu,
                                 gf_real s[4], gf_real dsdt[16], gf_real dsdw[4],
                                 gf_return_branch *branch);

/* Wall condition of a wedge hopper (2.25)-(2.27): psi_bar_w, the angle from the radial direction
   to s1 at the wall, with fully mobilised Coulomb friction. passive != 0: (2.26), else (2.27).
   GF_ENOSOLUTION when phi_w > phi; GF_EINVAL for phi outside (0, pi/2), phi_w < 0, NaN/Inf. */
GFDEF gf_status gf_wall_psi_bar(gf_real phi, gf_real phi_w, int passive, gf_real *psi_bar_w);

/* The same in hopper (x, y) coordinates, (4.36): psi_w = theta_w + psi_bar_w for the wall
   y = x tan(theta_w), 0 <= theta_w < pi/2 (theta_w = 0: a vertical bin wall). The value is not
   reduced modulo pi (the active one exceeds pi/2), so it is continuous with psi = 0 (passive)
   or pi/2 (active) on the axis. Errors as gf_wall_psi_bar, plus GF_EINVAL for theta_w. */
GFDEF gf_status gf_wall_psi(gf_real theta_w, gf_real phi, gf_real phi_w, int passive,
                            gf_real *psi_w);

/* Tractions of the state s on the wall y = x tan(theta_w) (any finite theta_w): the wall
   pressure sigma_n = -s_thth (compression positive) and tau = s_rth, the shear traction the
   wall exerts on the material along +e_r (up the wall, away from the apex; positive when it
   opposes flow towards the outlet). With fully mobilised friction (2.24): tau = sigma_n tan phi_w. */
GFDEF gf_status gf_wall_traction(const gf_real s[3], gf_real theta_w, gf_real *sigma_n,
                                 gf_real *tau);

/* Double-shearing kinematics with dilatancy nu (3.12)/(3.13) (Mehrabadi & Cowin, Harris), in the
   coded form that stays regular at nu = 0 (docs/design.md sec. 4):
     r[0] = sin nu [(vx,x - vy,y) C + (vy,x + vx,y) S] - cos(phi - nu)(vx,x + vy,y)   (3.12)
     r[1] = cos nu [(vx,x - vy,y) S - (vy,x + vx,y) C] - sin(phi - nu)(vx,y - vy,x + 2 Omega)
                                                                                      (3.13)
   grad_v = (dvx/dx, dvx/dy, dvy/dx, dvy/dy) (row-major L_ij = dv_i/dx_j), C = cos 2psi,
   S = sin 2psi, Omega = D psi/Dt the rate of rotation of the principal axes. At nu = 0,
   r[0] = -cos(phi) div v (2.18) and r[1] = -(2.19) (Spencer): the same code path. */
GFDEF gf_status gf_ds_velocity_residuals(const gf_real grad_v[4], gf_real psi, gf_real omega,
                                         gf_real phi, gf_real nu, gf_real r[2]);

/* The same relations (3.10)/(3.11) on a plastic strain rate ep = (d_xx, d_yy, 2 d_xy) at the
   stress s, with w_xy + Omega taken from the Jaumann stress rate by (3.46):
   w_xy + Omega = [(s_xx - s_yy) sr_xy - s_xy (sr_xx - sr_yy)] / (4 q^2).
     r[0] = sin nu [(d_xx - d_yy) C + 2 d_xy S] - cos(phi - nu)(d_xx + d_yy)          (3.10)
     r[1] = cos nu [(d_xx - d_yy) S - 2 d_xy C] - 2 sin(phi - nu)(w_xy + Omega)       (3.11)
   GF_ESINGULAR at q = 0. Used by the tests and by a FEM to check a plastic point. */
GFDEF gf_status gf_ds_flow_residuals(const gf_real s[3], const gf_real sigma_ring[3],
                                     const gf_real ep[3], gf_real phi, gf_real nu, gf_real r[2]);

/* Characteristic form (3.14)-(3.19), (3.28)-(3.31). The alpha- and beta-lines make the angles
   theta_alpha = psi - eps and theta_beta = psi + eps with +x, eps = pi/4 + phi/2 (3.14)/(3.15);
   velocities split as v = v_alpha t_alpha + v_beta t_beta (3.18)/(3.19) (not orthogonal:
   det = sin 2eps = cos phi > 0). */
GFDEF gf_status gf_ds_char_angles(gf_real psi, gf_real phi, gf_real *theta_alpha,
                                  gf_real *theta_beta);
GFDEF gf_status gf_ds_char_velocity(gf_real vx, gf_real vy, gf_real psi, gf_real phi,
                                    gf_real *v_alpha, gf_real *v_beta);

/* Coefficients of the velocity equations (3.28)-(3.31) for constant phi, nu:
     (3.30) along beta: c_phi_nu dv_b/ds_b - s_nu dv_a/ds_b
                        + v_a [c_nu dpsi/ds_b + s_phi_nu dpsi/ds_a] = 0
     (3.31) along alpha: c_phi_nu dv_a/ds_a - s_nu dv_b/ds_a
                        - v_b [c_nu dpsi/ds_a + s_phi_nu dpsi/ds_b] = 0 */
typedef struct gf_ds_char_coef {
    gf_real c_phi_nu; /* cos(phi - nu) */
    gf_real s_phi_nu; /* sin(phi - nu) */
    gf_real c_nu;     /* cos nu */
    gf_real s_nu;     /* sin nu */
    gf_real eps;      /* pi/4 + phi/2 */
} gf_ds_char_coef;
GFDEF gf_status gf_ds_char_coefficients(gf_real phi, gf_real nu, gf_ds_char_coef *c);

/* Local values along the characteristics at a point for the residuals of (3.28)/(3.29): the
   velocity components, their derivatives along s_alpha/s_beta, those of psi (and dpsi/dt) and
   of phi (zero for constant phi; (3.30)/(3.31) are the steady constant-phi case). */
typedef struct gf_ds_char_point {
    gf_real v_alpha, v_beta;
    gf_real dva_dsa, dva_dsb, dvb_dsa, dvb_dsb;
    gf_real dpsi_dsa, dpsi_dsb, dpsi_dt;
    gf_real dphi_dsa, dphi_dsb;
} gf_ds_char_point;
/* r[0] = residual of (3.28) (beta-line equation), r[1] = of (3.29) (alpha-line equation). They
   are exact combinations of the Cartesian residuals of gf_ds_velocity_residuals:
   r28 = -(r12 + r13)/2, r29 = -(r12 - r13)/2 (checked in tests/test_kinematics.c). */
GFDEF gf_status gf_ds_char_residuals(const gf_ds_char_point *pt, gf_real phi, gf_real nu,
                                     gf_real r[2]);

/* Plane-strain isotropic elasticity (thesis (3.52), (5.46) convention): s_rate = D e with
   D = [K+G, K-G, 0; K-G, K+G, 0; 0, 0, G], G = E/(2(1+poisson)),
   K = E/(2(1+poisson)(1-2poisson)) (the plane-strain bulk modulus lambda + G).
   GF_EINVAL for E <= 0, poisson outside (-1, 1/2), NaN/Inf. */
GFDEF gf_status gf_elastic_matrix(gf_real E, gf_real poisson, gf_real D[9]);

/* Elastic-plastic double-shearing tangent: sigma_ring = H e on the yield surface, loading.
   Closed form (derived in the principal frame, checked against a 6x6 first-principles solve):
     t = sin nu / cos(phi - nu),  beta = sin(phi - nu) / (2 q cos nu),
     Kn = K G / (G + K t sin phi),  Gn = G / (1 - 2 G beta),
     u = (1 - sin phi C, 1 + sin phi C, -sin phi S),  w = (1 - t C, 1 + t C, -t S),
     b = (-S, S, C),      H = Kn u w^T + Gn b b^T.
   nu = 0 is sec. 3.3 (H = K u m^T + Gs b b^T, m = (1,1,0), Gs = G q/(q - G sin phi)); nu = phi is
   the associated Mohr-Coulomb tangent D - D a a^T D / (a^T D a).
   WARNINGS: H is not symmetric (nu < phi); it has rank 2 (null vector (C + t, -C + t, 2S), the
   plastic strain rate; (C, -C, 2S) at nu = 0); it is singular at q cos nu = G sin(phi - nu) (q = G sin phi at nu = 0);
   for q cos nu < G sin(phi - nu) -- every realistic state (E = 50 MPa, p ~ 10 kPa) -- Gn < 0:
   the rotation mode has negative stiffness and H is indefinite (the theory's non-coaxial
   instability, not a bug): never factor a stiffness built from H blindly.
   Status: GF_OK; GF_ESINGULAR with H := D written when q is at the apex (q <= 64 eps |p| or
   q = 0: psi undefined) or |q cos nu - G sin(phi - nu)| < sqrt(eps) (q cos nu + G sin(phi - nu))
   (Gn unbounded); GF_ENONFINITE if an entry overflows; GF_EINVAL for bad input
   (H untouched). The state s need not be exactly on the yield surface (only q, psi enter). */
GFDEF gf_status gf_ds_tangent(const gf_real s[3], gf_real E, gf_real poisson, gf_real phi,
                              gf_real nu, gf_real H[9]);

/* Loading test (docs/design.md sec. 4; the thesis gives no criterion): returns 1 (plastic: use H)
   when p > 0, q is off the apex, f >= -yield_tol * 2p (on the cone within the tolerance; states
   outside it count as on it: the drift correction brings them back) and the plastic multiplier
   lambda_dot = a^T D e / (4 (G + K t sin phi)) > 0; 0 otherwise (use D). yield_tol is relative
   (f / 2p, i.e. q/p - sin phi); 0 means the default 1e-6 (float: 1e-4). Returns a negative
   gf_status (GF_EINVAL) for bad input, so `== 1` tests are safe. */
GFDEF int gf_ds_loading(const gf_real s[3], const gf_real d[3], gf_real E, gf_real poisson,
                        gf_real phi, gf_real nu, gf_real yield_tol);

/* Convenience: the Jaumann stress rate for the strain rate e: H e where gf_ds_loading says 1,
   D e otherwise; *plastic (NULL allowed) = 1 when H was used, else 0. GF_EINVAL for bad input
   (nothing written); GF_ESINGULAR when H is singular at a loading state (sigma_ring = D e and
   *plastic = 0 are then written). The material rate is sigma_dot = sigma_ring - sw
   (gf_stress_spin). */
GFDEF gf_status gf_ds_stress_rate(const gf_real s[3], const gf_real e[3], gf_real E,
                                  gf_real poisson, gf_real phi, gf_real nu, gf_real yield_tol,
                                  gf_real sigma_ring[3], int *plastic);

/* ===== END SECTION: CONSTITUTIVE declarations ===== */

/* =============================================================================================
   BEGIN SECTION: RADIAL STRESS FIELD (thesis sec. 4.5.2)
   ========================================================================================== */

/* The radial stress field of a wedge hopper in the passive state: sigma depends on theta and is
   proportional to r, (4.47)-(4.50): psi = psi_bar(theta) + theta, q = r rho g gamma(theta). The
   two-point problem psi_bar(0) = 0, psi_bar(theta_w) = psi_bar_w (2.26) is solved by shooting on
   gamma(0): a scan upward from small gamma(0) takes the first sign change, integrations that
   leave the admissible set (gamma <= 0 or sin phi + cos 2 psi_bar <= 0) counting as "no value"
   (the scan runs with a coarse 32-step RK4 first; its bracket is used only when the chosen
   integrator confirms the sign change at both ends, else the scan is repeated with it); then
   Brent's safeguarded secant / inverse quadratic / bisection. Every accepted root is an
   admissible integration over all of [0, theta_w]. A final integration stores the knots (with
   DOPRI5 its steps also control the dense-output error; up to 4 secant polish steps keep
   |psi_bar(theta_w) - psi_bar_w| <= shoot_tol). Dense output: cubic Hermite with the RHS slopes
   at the knots (its measured error against rtol: docs/bench/REPORT.md, bench/rsf_bench.c).

   CONICAL HOPPER (geometry = GF_GEOMETRY_AXISYMMETRIC; Jenike's conical radial stress field;
   derivation in docs/conical.md). r, theta are spherical coordinates in a meridian plane, theta
   from the axis; the in-plane stresses keep the form (4.47)-(4.50) and the hoop stress closes
   the equilibrium equations by the Haar-von Karman hypothesis: it equals one in-plane principal
   stress, by default (GF_RSF_HOOP_MAJOR) the major compressive one, s_ww = -p - q. Only that
   choice is regular on the axis in the passive state (there s_tt = s_ww by symmetry, and
   s_tt = -p - q because psi_bar(0) = 0); GF_RSF_HOOP_MINOR (s_ww = -p + q) makes the hoop term
   (s_tt - s_ww) cot theta infinite at theta = 0: gf_rsf_rhs evaluates it for theta > 0, and
   the shooting returns GF_ENOSOLUTION saying so. Equilibrium with the hoop terms gives (m = 1,
   k = +1 for MAJOR, -1 for MINOR; m = 0 is (4.51), (4.52)):
     d gamma/d theta = {gamma [(1 - m k s) S + m s (k C - 1) cot theta] + s sin(2 psi_bar + theta)}
                       / (s + C)
     d psi_bar/d theta = {gamma [csc phi - (2+m) C - m k (1 + s C) - (3+m) s - m (1 + k s) S cot theta]
                         + cos theta + s cos(2 psi_bar + theta)} / (2 gamma (s + C))
   with s = sin phi, C = cos 2psi_bar, S = sin 2psi_bar; on the axis (the removable singularity)
   d gamma/d theta = 0 and d psi_bar/d theta = (gamma (csc phi - 3 - 2m) + 1) / (2 gamma (1 + m)).
   The shooting takes the LARGEST root: near Jenike's mass-flow limit a second, smaller root
   appears and merges with the physical one at the limit (an upward scan would pick the wrong
   one), so the scan runs downward from scan_gamma_max; when it sees no sign change, the local
   maxima of the residual F(gamma0) = psi_bar(theta_w) - psi_bar_w are refined (golden section)
   and a positive one brackets the root just above it. Beyond the limit (every maximum of F
   negative) GF_ENOSOLUTION names the largest F reached. The beta-line (4.55) keeps its form;
   the radial velocity is v_r = h(theta)/r^2 (gf_rsf_velocity_h). */
typedef enum gf_rsf_hoop {
    GF_RSF_HOOP_MAJOR = 0, /* hoop stress = the major compressive principal stress -p - q */
    GF_RSF_HOOP_MINOR = 1  /* hoop stress = the minor compressive principal stress -p + q */
} gf_rsf_hoop;

typedef struct gf_rsf_params {
    gf_real theta_w; /* hopper half-angle, 0 < theta_w < pi/2 (rad) */
    gf_real phi;     /* internal (effective) angle of friction, 0 < phi < pi/2 (rad) */
    gf_real phi_w;   /* wall friction angle, 0 <= phi_w < phi (rad); phi_w > phi has no wall
                        solution (2.25), phi_w = phi makes the wall a characteristic where (4.51)
                        is singular: both GF_ENOSOLUTION */
    gf_geometry geometry; /* GF_GEOMETRY_PLANE (wedge, default) or _AXISYMMETRIC (cone) */
    gf_rsf_hoop hoop;     /* Haar-von Karman closure of the cone (ignored in the plane) */
} gf_rsf_params;

/* Thesis case 1: theta_w = 23 deg, phi = 30 deg, phi_w = 11.5 deg; plane, hoop MAJOR. */
GFDEF gf_rsf_params gf_rsf_params_defaults(void);

typedef enum gf_rsf_method {
    GF_RSF_DOPRI5 = 0, /* adaptive embedded Dormand-Prince 5(4) (default) */
    GF_RSF_RK4 = 1     /* classical fixed-step Runge-Kutta, `steps` equal steps on [0, theta_w] */
} gf_rsf_method;

/* Numerical options. Zero in any field means its default; the defaults are applied in one place
   (gf__rsf_config_resolve) and are:
     field            default (double)         default (float)   meaning
     method           GF_RSF_DOPRI5            same              integrator
     steps            RK4: 256                 same              RK4: number of equal steps;
                      DOPRI5: 4096             same              DOPRI5: max accepted steps
     rtol, atol       1e-13, 1e-15             1e-6, 1e-7        DOPRI5 local error per step
     shoot_tol        1e-14                    1e-6              |psi_bar(theta_w) - psi_bar_w|
     max_shoot_iter   200                      same              Brent iterations after the scan
     scan_points      200                      same              gamma(0) values of the scan
     scan_gamma_min   1e-4                     same              scan range of gamma(0),
     scan_gamma_max   1e4                      same              log-spaced, upward; a
                                                                 default scan without a
                                                                 bracket at theta_w < 1 deg
                                                                 scans [1e-4 theta_w/1 deg,
                                                                 1e-4] next (gamma(0) ~
                                                                 theta_w in a narrow hopper)
     max_step         theta_w / 16             same              DOPRI5 step limit (rad)
   The knot arrays hold steps + 1 knots (workspace = 5 (steps + 1) sizeof(gf_real) + slack).
   DOPRI5 needing more than `steps` accepted steps fails with GF_ENOCONV (raise steps or loosen
   rtol); a buffer smaller than gf_rsf_workspace_size gives GF_ETOOSMALL. When it stores the knots,
   DOPRI5 also limits its steps so that the cubic Hermite dense output meets rtol/atol (its
   missing quartic term, Hairer's continuous extension, is estimated at mid-step); RK4 dense
   output is 4th order in steps like the solution itself. Negative values, NaN/Inf, an unknown
   method, scan_points = 1 or scan_gamma_min >= scan_gamma_max: GF_EINVAL.
   A root is accepted when |psi_bar(theta_w) - psi_bar_w| <= shoot_tol, or, once the bracket has
   shrunk to rounding, when it is <= max(100 shoot_tol, 1000 eps) (F is steep where the root sits
   at the edge of the admissible set, e.g. phi_w near phi); otherwise GF_ENOCONV. */
typedef struct gf_rsf_config {
    gf_rsf_method method; /* integrator */
    int steps;           /* RK4: number of steps; DOPRI5: max accepted steps */
    gf_real rtol, atol;  /* DOPRI5 tolerances */
    gf_real shoot_tol;   /* target |psi_bar(theta_w) - psi_bar_w| */
    int max_shoot_iter;  /* Brent (secant / inverse quadratic / bisection) iterations */
    int scan_points;     /* gamma(0) values tried in the bracketing scan */
    gf_real scan_gamma_min, scan_gamma_max; /* scan range of gamma(0) (log-spaced) */
    gf_real max_step;    /* DOPRI5 largest step (rad) */
} gf_rsf_config;

typedef struct gf_rsf {
    gf_rsf_params par;
    gf_real psi_bar_w;     /* the wall value (2.26) the shooting hit */
    gf_real gamma0;        /* gamma(0), (4.50) */
    gf_real gamma_w;       /* gamma(theta_w) */
    gf_real residual;      /* psi_bar(theta_w) - psi_bar_w reached */
    int shoot_iterations;  /* Brent iterations after the scan */
    int integrations;      /* ODE integrations in all (scans, shooting, slope, final); kept
                              when the solve fails (the other fields are cleared) */
    int nknots;            /* dense-output knots (accepted steps + 1) */
    int max_knots;         /* capacity of the knot arrays */
    gf_real *theta, *psi_bar, *gamma, *dpsi_bar, *dgamma; /* knots: values and slopes */
    /* internal */
    void *mem_;
    gf_allocator alloc_;
    char why[GF_WHY_SIZE];         /* reason of the last failure ("" on success) */
} gf_rsf;

/* Right-hand sides (4.51), (4.52) (plane) or their conical form (axisymmetric, see above):
   d psi_bar/d theta and d gamma/d theta (par->phi, geometry and hoop are used). GF_EDOMAIN (both
   outputs 0) outside the admissible set gamma > 0, sin phi + cos 2 psi_bar > 0, and in the cone
   for theta < 0, theta >= pi, theta = 0 with psi_bar != 0 or with hoop MINOR (singular there);
   GF_EINVAL for NULL pointers, NaN/Inf, phi outside (0, pi/2), an unknown geometry or hoop. */
GFDEF gf_status gf_rsf_rhs(const gf_rsf_params *par, gf_real theta, gf_real psi_bar, gf_real gamma,
                      gf_real *dpsi_bar, gf_real *dgamma);

/* The field's existence test (Jenike's mass-flow limit of a cone): *margin = the largest value of
   the shooting residual F(gamma0) = psi_bar(theta_w) - psi_bar_w (rad) over the scan range of
   gamma(0) (the downward scan of the shooting with the chosen integrator, its largest local
   maximum refined by golden section), *gamma0_at_max (NULL allowed) where it is taken. In a cone
   F is negative at large gamma(0) (gravity-free limit), so the field exists iff margin > 0; the
   margin falls continuously through 0 at the limit theta_w, so a root finder on it locates the
   limit to rounding. GF_ENOSOLUTION when no integration is admissible; GF_EINVAL for bad
   parameters or config (why, NULL allowed, names it). Costs about one scan plus ~40 integrations.
   Meaningful for geometry AXISYMMETRIC; for PLANE it returns the same maximum. */
GFDEF gf_status gf_rsf_margin(const gf_rsf_params *par, const gf_rsf_config *cfg, gf_real *margin,
                              gf_real *gamma0_at_max, char *why);

/* Ask, then fill: bytes needed for the knot arrays under cfg; then solve into caller memory. */
GFDEF gf_status gf_rsf_workspace_size(const gf_rsf_params *par, const gf_rsf_config *cfg,
                                      size_t *bytes, char *why);
GFDEF gf_status gf_rsf_init(const gf_rsf_params *par, const gf_rsf_config *cfg, void *buf,
                            size_t bytes, gf_rsf *rsf);
/* Convenience: allocate with `alloc` (NULL = malloc) and solve; release with gf_rsf_destroy. */
GFDEF gf_status gf_rsf_create(const gf_rsf_params *par, const gf_rsf_config *cfg,
                              const gf_allocator *alloc, gf_rsf *rsf);
GFDEF void gf_rsf_destroy(gf_rsf *rsf);

/* Dense output at 0 <= theta <= theta_w (cubic Hermite on the accepted steps; theta up to
   64 ulps outside is clamped). GF_EDOMAIN outside, GF_EINVAL for an unsolved rsf. Output
   pointers may be NULL. The functions below share these rules for theta. */
GFDEF gf_status gf_rsf_eval(const gf_rsf *rsf, gf_real theta, gf_real *psi_bar, gf_real *gamma);

/* Polar stresses (4.47)-(4.50) at (r, theta) for unit weight rho_g = rho*g (tension positive),
   in the meridian plane of a cone too (spherical r, theta). Here, in gf_rsf_hoop_stress and in
   gf_rsf_point: GF_EINVAL for r < 0, rho_g < 0 (negative density) or NaN/Inf;
   GF_ENONFINITE (outputs untouched) when r rho_g overflows. */
GFDEF gf_status gf_rsf_polar_stress(const gf_rsf *rsf, gf_real r, gf_real theta, gf_real rho_g,
                                    gf_real *s_rr, gf_real *s_tt, gf_real *s_rt);

/* The hoop stress s_ww of a cone (Haar-von Karman: -p - q for hoop MAJOR, -p + q for MINOR;
   tension positive); GF_EINVAL for the plane field (plane strain has no hoop closure here). */
GFDEF gf_status gf_rsf_hoop_stress(const gf_rsf *rsf, gf_real r, gf_real theta, gf_real rho_g,
                                   gf_real *s_ww);

/* Cartesian point and stress state (4.56): x = r cos theta, y = r sin theta,
   p = r rho_g gamma / sin phi, psi = psi_bar + theta. */
GFDEF gf_status gf_rsf_point(const gf_rsf *rsf, gf_real r, gf_real theta, gf_real rho_g,
                             gf_real *x, gf_real *y, gf_real *p, gf_real *psi);

/* The beta-characteristic (4.55) from the axis point r0 (theta = 0) to the wall at the n+1 angles
   theta_i = i theta_w / n (n >= 1): r_i by composite Simpson with `panels` (even; 0 = 8) panels
   per node gap. theta and r have n+1 entries. GF_EINVAL for r0 <= 0, n < 1, odd/negative
   panels, NULL arrays. */
GFDEF gf_status gf_rsf_beta_line(const gf_rsf *rsf, gf_real r0, int n, int panels,
                                 gf_real *theta, gf_real *r);

/* Radial velocity (4.72), v_r = h(theta)/r, v_theta = 0, normalised so that h(0) = -1 (C = -1);
   in a cone v_r = h(theta)/r^2 with d ln|h|/d theta = -3 sin 2psi_bar / (cos 2psi_bar + sin phi)
   (incompressible with the hoop rate, the in-plane relation of (4.71) unchanged: docs/conical.md),
   at the m given angles (any order, each in [0, theta_w]): [0, theta] is split at the
   dense-output knots and each piece integrated by composite Simpson with `panels` (even; 0 = 8)
   panels (the Hermite cubic is smooth on each piece). Cost O((knots + m) panels) for ascending
   angles, up to O(m knots panels) otherwise; the result does not depend on the order. Exact for
   dilatancy nu = 0 only. GF_EINVAL for odd/negative panels, m < 0. */
GFDEF gf_status gf_rsf_velocity_h(const gf_rsf *rsf, int m, const gf_real *theta, int panels,
                                  gf_real *h);

/* The built-in check at the wall: tau/sigma_n = |s_rt/s_tt| (= tan phi_w) and
   sigma_n/(rho g r) = -s_tt/(rho g r) at theta_w (compression positive in this ratio). */
GFDEF gf_status gf_rsf_wall_ratios(const gf_rsf *rsf, gf_real *tau_over_sigma_n,
                                   gf_real *sigma_n_over_rho_g_r);

/* END SECTION: RADIAL STRESS FIELD declarations */

/* =============================================================================================
   BEGIN SECTION: EN 1991-4 SILO LOADS (Eurocode 1, Part 4: symmetrical filling and discharge)
   ========================================================================================== */

/* The code of practice beside the models: the symmetrical wall loads of EN 1991-4:2006 on the
   vertical walls of a silo (Janssen for slender silos, the modified depth function for squat and
   intermediate ones) and on its hopper, for the same geometry and material as a model result.
   EN clause numbers are written "EN 1991-4 (5.1)" and listed in the EN 1991-4 INDEX at the top,
   apart from the thesis's equation index. Depth z is measured down from the equivalent surface,
   x up from the hopper apex; pressures in Pa, compression positive. Derivations and the
   comparison with published calculators: docs/en1991.md.
   Where EN 1991-4 is silent or its print disagrees with the slice equilibrium it rests on, the
   choice made here is stated in docs/en1991.md:
   - planar silo (a long silo of width d_c): EN 1991-4 has no clause; A/U = d_c/2 and the ridge
     h0 = d_c tan(phi_r)/4 of EN 1991-4 (5.78) are used;
   - above h0 (squat and intermediate silos: no wall contact) p_hf = p_wf = 0 and p_vf = gamma z;
   - the exponent n of EN 1991-4 (6.8) printed, S (F mu cot beta + F) - 2, holds only for S = 2;
     slice equilibrium gives S (F mu cot beta + F - 1) (the default; config.n_form selects the
     printed one). The filling exponent EN 1991-4 (6.18) agrees with both for S = 2 and with slice
     equilibrium for every S, so it is used in both forms. */
typedef enum gf_en1991_shape {
    GF_EN1991_CIRCULAR = 0,    /* circular plan, diameter d_c */
    GF_EN1991_RECTANGULAR = 1, /* rectangular plan d_c x b, d_c the shorter side */
    GF_EN1991_PLANAR = 2       /* a long silo of width d_c (per unit length): not in EN 1991-4 */
} gf_en1991_shape;

typedef enum gf_en1991_hopper_shape {
    GF_EN1991_HOPPER_NONE = 0,       /* no hopper (the bin loads only) */
    GF_EN1991_HOPPER_CONICAL = 1,    /* S = 2, EN 1991-4 (6.9); circular plan */
    GF_EN1991_HOPPER_PYRAMIDAL = 2,  /* square pyramid, S = 2, EN 1991-4 (6.9); square plan */
    GF_EN1991_HOPPER_WEDGE = 3,      /* S = 1, EN 1991-4 (6.10); planar or rectangular plan */
    GF_EN1991_HOPPER_RECTANGULAR = 4 /* rectangular planform, S = 1 + d_c/b, EN 1991-4 (6.11) */
} gf_en1991_hopper_shape;

/* Slenderness class from h_c/d_c (EN 1991-4 1.5): squat 0.4 <= h_c/d_c <= 1, intermediate
   1 < h_c/d_c < 2, slender h_c/d_c >= 2. Below 0.4 (retaining silos) is refused. */
typedef enum gf_en1991_class {
    GF_EN1991_CLASS_NONE = 0,
    GF_EN1991_SQUAT = 1,
    GF_EN1991_INTERMEDIATE = 2,
    GF_EN1991_SLENDER = 3
} gf_en1991_class;

/* The hopper exponent n of EN 1991-4 (6.8) used for the discharge (and for nothing else: the
   filling exponent is EN 1991-4 (6.18) or (6.28) in both forms). */
typedef enum gf_en1991_n_form {
    GF_EN1991_N_DERIVED = 0, /* slice equilibrium: n = S (F mu cot beta + F - 1) (default) */
    GF_EN1991_N_PRINTED = 1  /* as printed: n = S (F mu cot beta + F) - 2 */
} gf_en1991_n_form;

/* Physical inputs (zero means zero: mu = 0 is a frictionless wall, whose Janssen depth z0 is
   infinite; the loads are then the limits, slender p_hf = gamma K z). */
typedef struct gf_en1991_params {
    gf_en1991_shape shape;
    gf_real d_c;   /* circular: inner diameter; rectangular: shorter inner side; planar: width (m) */
    gf_real b;     /* rectangular: longer inner side, b >= d_c (m); not used otherwise */
    gf_real h_c;   /* height of the vertical walls, transition to equivalent surface (m) */
    gf_real gamma; /* unit weight of the stored solid (N/m^3), > 0 */
    gf_real K;     /* lateral pressure ratio, > 0 (EN 1991-4 (4.7): K = 1.1 (1 - sin phi_im)) */
    gf_real mu;    /* wall friction coefficient of the vertical walls, >= 0 */
    gf_real phi_r; /* angle of repose (rad), 0 <= phi_r < pi/2: squat/intermediate silos */
    gf_en1991_hopper_shape hopper;
    gf_real beta;  /* hopper apex half-angle from the vertical (rad), 0 < beta < pi/2 */
    gf_real h_h;   /* hopper height from the apex to the transition (m), > 0 */
    gf_real mu_h;  /* hopper wall friction coefficient, 0 <= mu_h <= tan phi_i */
    gf_real phi_i; /* angle of internal friction (rad), 0 < phi_i < pi/2: EN 1991-4 (6.21) */
    gf_real C_b;   /* bottom load magnifier of EN 1991-4 (6.2), >= 1 */
} gf_en1991_params;

/* The worked example of a circular cement silo: d_c 5 m, h_c 8 m, gamma 16 kN/m^3, K 0.45,
   mu 0.458, phi_r 36 deg (intermediate, z0 = 6.065 m); no hopper; C_b = 1. */
GFDEF gf_en1991_params gf_en1991_params_defaults(void);

/* Formula choices; zero = default. */
typedef struct gf_en1991_config {
    gf_en1991_n_form n_form; /* hopper discharge exponent (default GF_EN1991_N_DERIVED) */
} gf_en1991_config;

typedef struct gf_en1991 {
    gf_en1991_params par;
    gf_en1991_config cfg;
    gf_en1991_class slenderness;
    gf_real A, U;       /* plan area and perimeter (planar: per unit length, A = d_c, U = 2) */
    gf_real ratio;      /* h_c / d_c */
    gf_real z0;         /* Janssen depth A/(K mu U), EN 1991-4 (5.5); 0 when mu = 0 (infinite) */
    gf_real p_h0;       /* gamma K z0 = gamma A/(mu U), EN 1991-4 (5.4); 0 when mu = 0 */
    gf_real h0;         /* squat/intermediate: depth of the highest wall contact, EN 1991-4
                           (5.77)/(5.78); 0 for slender silos */
    gf_real n_r;        /* squat/intermediate: exponent of Y_R, EN 1991-4 (5.76); 0 otherwise */
    gf_real C_S;        /* intermediate: h_c/d_c - 1; 0 otherwise */
    gf_real C_h, C_w;   /* discharge factors (EN 1991-4 (5.21)/(5.22); intermediate 1 + 0.15 C_S,
                           1 + 0.1 C_S; squat 1) */
    gf_real p_hf_t, p_vf_t; /* filling p_hf and p_vf at the transition z = h_c */
    /* hopper (zero without one) */
    gf_real S;          /* EN 1991-4 (6.9)-(6.11) */
    int steep;          /* 1: steep by EN 1991-4 (6.1), tan beta < (1 - K)/(2 mu_h); 0: shallow */
    gf_real mu_heff;    /* mobilised friction: mu_h (steep) or EN 1991-4 (6.26) (shallow) */
    gf_real p_vft;      /* C_b p_vf(h_c), EN 1991-4 (6.2) */
    gf_real F_f, n_f;   /* filling, EN 1991-4 (6.17)/(6.18) (steep) or (6.27)/(6.28) (shallow) */
    gf_real eps;        /* EN 1991-4 (6.22) (steep); 0 for a shallow hopper */
    gf_real F_e, n_e;   /* discharge, EN 1991-4 (6.21) and (6.8) in cfg.n_form (steep); a shallow
                           hopper's discharge loads are its filling loads (EN 1991-4 6.4.3) */
    char why[GF_WHY_SIZE]; /* reason of the last failure ("" on success) */
} gf_en1991;

/* Loads at depth z below the equivalent surface (0 <= z <= h_c). */
typedef struct gf_en1991_bin_point {
    gf_real p_hf, p_wf, p_vf; /* filling: horizontal, wall friction, vertical (Pa) */
    gf_real p_he, p_we;       /* discharge: C_h p_hf, C_w p_wf (Pa) */
    gf_real n_zsk;            /* vertical wall force per unit perimeter from friction, EN 1991-4
                                 (5.7) / its squat form (N/m) */
} gf_en1991_bin_point;

/* Loads at height x above the hopper apex (0 <= x <= h_h). */
typedef struct gf_en1991_hopper_point {
    gf_real p_v_fill, p_nf, p_tf; /* filling: mean vertical stress (6.7), normal, friction (Pa) */
    gf_real p_v_dis, p_ne, p_te;  /* discharge, the same (Pa) */
} gf_en1991_hopper_point;

/* Checks par (GF_EINVAL with a why naming the parameter: negative or non-finite sizes and
   angles, K <= 0, mu < 0, h_c/d_c < 0.4, a hopper shape that does not fit the plan, K >= 1 with
   a hopper, mu_h > tan phi_i, z0 <= h0, a plan area or a mu > 0 Janssen depth z0 that underflows
   or overflows gf_real; GF_ENONFINITE when the loads at the transition overflow) and fills en.
   cfg NULL = defaults; en->why names the reason on failure. */
GFDEF gf_status gf_en1991_loads(const gf_en1991_params *par, const gf_en1991_config *cfg,
                                gf_en1991 *en);
/* The bin loads at depth z. GF_EDOMAIN outside [0, h_c] (64 ulps of h_c are clamped). */
GFDEF gf_status gf_en1991_bin_at(const gf_en1991 *en, gf_real z, gf_en1991_bin_point *pt);
/* The hopper loads at height x above the apex. GF_EDOMAIN outside [0, h_h], and at x = 0 when an
   exponent n < 0 makes p_v unbounded there (the printed (6.8) for S < 2). */
GFDEF gf_status gf_en1991_hopper_at(const gf_en1991 *en, gf_real x, gf_en1991_hopper_point *pt);
/* Mean vertical stress EN 1991-4 (6.7) for exponent n at t = x/h_h in [0, 1], for any n
   (n = 1 by its limit gamma h_h t ln(1/t) + p_vft t); GF_EDOMAIN at t = 0 for n < 0. */
GFDEF gf_status gf_en1991_hopper_pv(gf_real gamma, gf_real h_h, gf_real p_vft, gf_real n,
                                    gf_real t, gf_real *p_v);

/* END SECTION: EN 1991-4 SILO LOADS declarations */

/* =============================================================================================
   BEGIN SECTION: MASS-FLOW BOUNDARY (Jenike, from the kit's radial stress field)
   ========================================================================================== */

/* Jenike's hopper design from the kit's own radial stress field (gf_rsf, plane or conical):
   theta_w_max, the largest hopper half-angle at which the passive radial stress field exists
   for an effective angle of friction delta (= phi) and wall friction phi_w (the mass-flow
   boundary of a cone; in the plane the field exists much further, for phi 30-40 deg up to
   90 deg); the flow factor from the field; the critical outlet for a linear flow function.
   Derivations, sources and measured boundaries: docs/jenike.md. */
typedef struct gf_jenike_params {
    gf_geometry geometry; /* GF_GEOMETRY_PLANE (wedge) or GF_GEOMETRY_AXISYMMETRIC (cone) */
    gf_real phi;          /* effective angle of internal friction delta (rad), (0, pi/2) */
    gf_real phi_w;        /* wall friction angle (rad), 0 <= phi_w < phi */
} gf_jenike_params;

/* A cone, delta = 30 deg, phi_w = 11.5 deg (the thesis's first material and wall). */
GFDEF gf_jenike_params gf_jenike_params_defaults(void);

/* Numerical options; zero = default: tol 1e-7 rad (the boundary's resolution), theta_lo 0.5 deg
   and theta_hi 89.9 deg (the range searched), step 5 deg (the coarse scan), rsf the numerics of
   each radial field (its own zero defaults). */
typedef struct gf_jenike_config {
    gf_real tol, theta_lo, theta_hi, step;
    gf_rsf_config rsf;
} gf_jenike_config;

typedef struct gf_jenike {
    gf_jenike_params par;
    gf_real theta_max;  /* largest theta_w (rad) at which the field exists, to cfg.tol; theta_hi
                           when it exists on the whole range (bounded = 0) */
    int bounded;        /* 1: the field ends at theta_max; 0: it exists up to theta_hi */
    gf_real theta_c;    /* the published approximate cone boundary (gf_jenike_theta_c), rad */
    gf_real theta_plane; /* Jenike's wedge boundary (gf_jenike_theta_plane), rad; 0 without a
                            chart for this delta or when phi_w is above it */
    gf_real margin_in, margin_out; /* cone: gf_rsf_margin 0.01 deg inside / outside (rad) */
    int solves;         /* radial-field solves and margins used */
    char reason[GF_WHY_SIZE]; /* why the field fails 0.01 deg beyond theta_max ("" unbounded) */
    char why[GF_WHY_SIZE];    /* reason of the last failure ("" on success) */
} gf_jenike;

/* The boundary: a coarse scan upward from theta_lo by `step` to the first theta_w without a
   field, then bisection (plane: on the existence of the field; cone: on the sign of
   gf_rsf_margin, which falls continuously through 0 there) to tol; then the field is checked to
   exist 0.01 deg inside and not 0.01 deg outside (GF_ENOCONV if not: the existence set is not
   an interval there). GF_ENOSOLUTION when no field exists at theta_lo; GF_EINVAL for bad
   parameters (why names it). */
GFDEF gf_status gf_jenike_limit(const gf_jenike_params *par, const gf_jenike_config *cfg,
                                gf_jenike *out);

/* The published approximate boundary for cones (Leung et al., J. Pharm. Sci. 108 (2019)
   464, eqs. 5-6): theta_c = 90 deg - 1/2 arccos[(1 - sin delta)/(2 sin delta)] -
   beta_J, beta_J = 1/2 [phi_w + arcsin(sin phi_w / sin delta)] (rad in and out). GF_EDOMAIN
   when (1 - sin delta)/(2 sin delta) > 1 (delta < 19.47 deg: the formula has no value). */
GFDEF gf_status gf_jenike_theta_c(gf_real phi, gf_real phi_w, gf_real *theta_c);

/* Jenike's flow factor at half-angle theta_w from the radial field:
   ff = H(theta_w) (1 + sin delta) s(theta_w) / (2 sin theta_w), s = p / (rho g r) the field's
   mean stress at the wall, H Jenike's arching function (gf_jenike_h). s_w may be NULL.
   Errors of gf_rsf_create (no field: GF_ENOSOLUTION with why). */
GFDEF gf_status gf_jenike_flow_factor(const gf_jenike_params *par, gf_real theta_w,
                                      const gf_rsf_config *rsf_cfg, gf_real *ff, gf_real *s_w,
                                      char *why);
/* Jenike's arching function H(theta) (theta in rad, [0, pi/2)), B = H sigma_c / (rho g).
   Cone (circular outlet): H = (130 + theta)/65, theta in deg (Leung et al., J. Pharm. Sci. 108
   (2019) 464, eq. 3, as quoted by an open implementation); it follows Jenike's H curve as charted
   by Schulze, Powders and Bulk Solids (2021) Fig. 10.13, to 0.03 over 0-40 deg, where the chart
   ends. Wedge (slot outlet): that chart's curve, digitised at 5 deg steps over 0-60 deg and
   interpolated linearly, its last segment continued beyond 60 deg. Sources and digitisation:
   docs/jenike.md. */
GFDEF gf_real gf_jenike_h(gf_geometry geometry, gf_real theta_w);

/* Jenike's mass-flow boundary for wedge (plane-flow) hoppers, as charted by Schulze, Powders and
   Bulk Solids (2021) Figs. 10.38-10.45 (effective angle of friction delta = 25, 30, ... 60 deg),
   digitised (docs/jenike.md): the largest half-angle theta_p (rad) of a wedge hopper in mass flow
   for delta = phi and wall friction phi_w (rad). Each chart's boundary is a straight line
   phi_w = a - b theta_p, capped at phi_w = delta - 3 deg and closed by the charts' edge
   theta_p = 60 deg; a and b are interpolated linearly in delta between the charts. theta_p = 0
   when phi_w lies above the boundary at theta_p = 0 (funnel flow at every angle). GF_EDOMAIN for
   delta outside [25, 60] deg (no chart: theta_p = 0); GF_EINVAL for non-finite or out-of-range
   input (0 <= phi_w <= phi < pi/2). */
GFDEF gf_status gf_jenike_theta_plane(gf_real phi, gf_real phi_w, gf_real *theta_p);

/* The critical outlet (arching) for a flow function sigma_c = a sigma_1 + b (Pa): the flow factor
   line sigma_1/ff meets it at sigma_1 = b/(1/ff - a), sigma_c_crit = sigma_1/ff, and the outlet
   (cone: diameter; wedge: slot width) B = H(theta_w) sigma_c_crit / (rho g). b <= 0: no
   cohesive arch, B = 0. GF_ENOSOLUTION when a >= 1/ff and b > 0 (the flow function never falls
   below the ff line: an arch at every outlet); GF_EINVAL for non-finite or out-of-range input. */
GFDEF gf_status gf_jenike_outlet(gf_geometry geometry, gf_real theta_w, gf_real ff, gf_real a,
                                 gf_real b, gf_real rho_g, gf_real *sigma_c_crit, gf_real *B,
                                 char *why);

/* END SECTION: MASS-FLOW BOUNDARY declarations */

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_H */

/* ============================================================================================
   IMPLEMENTATION
   ========================================================================================= */
#if defined(GRANFLOW_IMPLEMENTATION) && !defined(GRANFLOW_IMPL_INCLUDED)
#define GRANFLOW_IMPL_INCLUDED

#if (defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)) &&       \
    !defined(GRANFLOW_ALLOW_FAST_MATH)
#error "granflow: GRANFLOW_IMPLEMENTATION compiled with -ffast-math or -ffinite-math-only (__FAST_MATH__ / __FINITE_MATH_ONLY__): the compiler may then assume no NaN or Inf and drop the checks behind the kit's statuses. Compile this one file without those flags (the headers alone are fine in fast-math code), or define GRANFLOW_ALLOW_FAST_MATH to build it anyway (GF_ISFINITE still refuses NaN and Inf inputs; a NaN made inside a computation may go unseen)."
#endif

#if !defined(GF_SIN) || !defined(GF_COS) || !defined(GF_TAN) || !defined(GF_ASIN) ||             \
    !defined(GF_ACOS) || !defined(GF_ATAN) || !defined(GF_ATAN2) || !defined(GF_SQRT) ||        \
    !defined(GF_FABS) || !defined(GF_EXP) || !defined(GF_LOG) || !defined(GF_POW) ||            \
    !defined(GF_FLOOR)
#include <math.h>
#endif
#ifdef GRANFLOW_REAL_FLOAT
#define GF__M(fn) fn##f
#else
#define GF__M(fn) fn
#endif
#ifndef GF_SIN
#define GF_SIN(x) GF__M(sin)(x)
#endif
#ifndef GF_COS
#define GF_COS(x) GF__M(cos)(x)
#endif
#ifndef GF_TAN
#define GF_TAN(x) GF__M(tan)(x)
#endif
#ifndef GF_ASIN
#define GF_ASIN(x) GF__M(asin)(x)
#endif
#ifndef GF_ACOS
#define GF_ACOS(x) GF__M(acos)(x)
#endif
#ifndef GF_ATAN
#define GF_ATAN(x) GF__M(atan)(x)
#endif
#ifndef GF_ATAN2
#define GF_ATAN2(y, x) GF__M(atan2)(y, x)
#endif
#ifndef GF_SQRT
#define GF_SQRT(x) GF__M(sqrt)(x)
#endif
#ifndef GF_FABS
#define GF_FABS(x) GF__M(fabs)(x)
#endif
#ifndef GF_EXP
#define GF_EXP(x) GF__M(exp)(x)
#endif
#ifndef GF_LOG
#define GF_LOG(x) GF__M(log)(x)
#endif
#ifndef GF_POW
#define GF_POW(x, y) GF__M(pow)(x, y)
#endif
#ifndef GF_FLOOR
#define GF_FLOOR(x) GF__M(floor)(x)
#endif

#if !defined(GF_MALLOC) || !defined(GF_FREE)
#include <stdlib.h>
#endif
#ifndef GF_MALLOC
#define GF_MALLOC(sz) malloc(sz)
#endif
#ifndef GF_FREE
#define GF_FREE(p) free(p)
#endif
#ifndef GF_ASSERT
#include <assert.h>
#define GF_ASSERT(x) assert(x)
#endif
#include <stdarg.h>
#include <stdio.h> /* vsnprintf into caller buffers only: the library never prints */
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

GFDEF const char *gf_status_string(gf_status s) {
    switch (s) {
#define GF__STATUS_CASE(name, value, text)                                                     \
    case name:                                                                                 \
        return text;
        GF_STATUS_LIST(GF__STATUS_CASE)
#undef GF__STATUS_CASE
    default:
        return "unknown status";
    }
}

GFDEF const char *gf_status_name(gf_status s) {
    switch (s) {
#define GF__STATUS_CASE(name, value, text)                                                     \
    case name:                                                                                 \
        return #name;
        GF_STATUS_LIST(GF__STATUS_CASE)
#undef GF__STATUS_CASE
    default:
        return "GF_UNKNOWN";
    }
}

/* Write a reason into a caller's why[GF_WHY_SIZE] buffer (NULL allowed). Pass floats as (double). */
GF__PRIVATE void gf__why(char *why, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
GF__PRIVATE void gf__why(char *why, const char *fmt, ...) {
    va_list ap;
    if (!why) return;
    va_start(ap, fmt);
    vsnprintf(why, GF_WHY_SIZE, fmt, ap);
    va_end(ap);
}

GFDEF void *gf_alloc(const gf_allocator *a, size_t bytes) {
    if (bytes == 0) bytes = 1;
    if (a && a->alloc_fn) return a->alloc_fn(bytes, a->user);
    return GF_MALLOC(bytes);
}

GFDEF void gf_free(const gf_allocator *a, void *ptr) {
    if (!ptr) return;
    if (a && a->free_fn) {
        a->free_fn(ptr, a->user);
        return;
    }
    GF_FREE(ptr);
}

GFDEF int gf_size_mul(size_t a, size_t b, size_t *out) {
    if (a != 0 && b > (size_t)-1 / a) return 0;
    *out = a * b;
    return 1;
}

GFDEF int gf_size_add(size_t a, size_t b, size_t *out) {
    if (b > (size_t)-1 - a) return 0;
    *out = a + b;
    return 1;
}

/* The one block behind every ..._create/..._destroy. Each solver object owns at most one block:
   ..._create asks ..._workspace_size, takes the block from the caller's allocator with
   gf__create_buffer, runs ..._init on it and keeps block and allocator (mem_, alloc_);
   ..._destroy hands them to gf__release_buffer. Written once so that every module fails an
   allocation the same way (GF_ENOMEM, why names the size, nothing allocated) and frees through
   the allocator it was given; a zeroed alloc_ (no allocator given) means malloc/free, as in
   gf_free, so no module needs a special case for it. */
GF__PRIVATE gf_status gf__create_buffer(const gf_allocator *alloc, size_t bytes, char *why,
                                        void **buf) {
    *buf = gf_alloc(alloc, bytes);
    if (*buf) return GF_OK;
    gf__why(why, "allocation of %lu bytes failed", (unsigned long)bytes);
    return GF_ENOMEM;
}

/* Frees a block from gf__create_buffer (NULL: nothing to do) and forgets it. */
GF__PRIVATE void gf__release_buffer(const gf_allocator *alloc, void **buf) {
    gf_free(alloc, *buf);
    *buf = NULL;
}

/* The end of every ..._create, after ..._init ran on the block of gf__create_buffer: on success
   the object adopts block and allocator (*mem_out, *alloc_out: its ..._destroy hands them to
   gf__release_buffer). On failure the block is released at once (nothing left to destroy),
   unless keep_on_failure: objects whose failed run leaves outputs in the block (the MOC march
   and trackers keep what was computed with its status) adopt it too. Returns st. */
GF__PRIVATE gf_status gf__create_adopt(gf_status st, const gf_allocator *alloc, void *mem,
                                       int keep_on_failure, void **mem_out,
                                       gf_allocator *alloc_out) {
    if (st != GF_OK && !keep_on_failure) {
        gf__release_buffer(alloc, &mem);
        return st;
    }
    *mem_out = mem;
    if (alloc) *alloc_out = *alloc;
    return st;
}

/* Caller buffers of any alignment: every ..._workspace_size includes GF__ALIGN - 1 bytes of
   slack, and ..._init starts its layout at the first GF__ALIGN-aligned byte of the buffer. */
#define GF__ALIGN 16u
GF__PRIVATE unsigned char *gf__align(void *buf) {
    unsigned char *p = (unsigned char *)buf;
    return p + ((GF__ALIGN - ((size_t)p & (GF__ALIGN - 1u))) & (GF__ALIGN - 1u));
}

GFDEF gf_real gf_deg(gf_real radians) { return radians * (GF_R(180.0) / GF_PI); }
GFDEF gf_real gf_rad(gf_real degrees) { return degrees * (GF_PI / GF_R(180.0)); }

GFDEF gf_status gf_solve2(gf_real a, gf_real b, gf_real c, gf_real d, gf_real e, gf_real f,
                          gf_real *x, gf_real *y) {
    gf_real det = a * d - b * c;
    gf_real scale = (GF_FABS(a) + GF_FABS(b)) * (GF_FABS(c) + GF_FABS(d));
    gf_real xs, ys;
    if (!GF_ISFINITE(det) || !(GF_FABS(det) > GF_REAL_EPSILON * scale) || scale == GF_R(0.0))
        return GF_ESINGULAR;
    xs = (e * d - b * f) / det;
    ys = (a * f - e * c) / det;
    if (!GF_ISFINITE(xs) || !GF_ISFINITE(ys)) return GF_ENONFINITE; /* solution overflows */
    *x = xs;
    *y = ys;
    return GF_OK;
}

/* =============================================================================================
   BEGIN SECTION: CONSTITUTIVE implementation
   ========================================================================================== */

/* ---- private helpers ---- */
GF__PRIVATE int gf__finite3(const gf_real v[3]) {
    return GF_ISFINITE(v[0]) && GF_ISFINITE(v[1]) && GF_ISFINITE(v[2]);
}
GF__PRIVATE int gf__phi_ok(gf_real phi) {
    return GF_ISFINITE(phi) && phi > GF_R(0.0) && phi < GF_PI / GF_R(2.0);
}
GF__PRIVATE int gf__nu_ok(gf_real phi, gf_real nu) {
    return GF_ISFINITE(nu) && nu >= GF_R(0.0) && nu <= phi;
}
GF__PRIVATE int gf__elastic_ok(gf_real E, gf_real poisson) {
    return GF_ISFINITE(E) && GF_ISFINITE(poisson) && E > GF_R(0.0) && poisson > GF_R(-1.0) &&
           poisson < GF_R(0.5);
}
/* Radius of Mohr's circle q = sqrt(((s_xx - s_yy)/2)^2 + s_xy^2) (2.5), scaled so that it neither
   overflows nor underflows for any finite s. */
GF__PRIVATE gf_real gf__mohr_radius(gf_real half_diff, gf_real sxy) {
    gf_real a = GF_FABS(half_diff), b = GF_FABS(sxy), m = a > b ? a : b, r;
    if (m == GF_R(0.0)) return GF_R(0.0);
    a /= m;
    b /= m;
    r = m * GF_SQRT(a * a + b * b);
    return r;
}
/* p, q and (C, S) = (cos 2psi, sin 2psi) of s, (3.37); C = 1, S = 0 when q = 0. */
GF__PRIVATE void gf__pq_cs(const gf_real s[3], gf_real *p, gf_real *q, gf_real *C, gf_real *S) {
    gf_real hd = GF_R(0.5) * s[0] - GF_R(0.5) * s[1]; /* halves first: no overflow */
    *p = -(GF_R(0.5) * s[0] + GF_R(0.5) * s[1]);      /* (2.4) */
    *q = gf__mohr_radius(hd, s[2]);                  /* (2.5) */
    if (*q > GF_R(0.0)) {
        *C = hd / *q;                                /* (3.37)_2 */
        *S = s[2] / *q;                              /* (3.37)_1 */
    } else {
        *C = GF_R(1.0);
        *S = GF_R(0.0);
    }
}
/* The moduli of gf_elastic_matrix: G and the plane-strain bulk modulus K = lambda + G. */
GF__PRIVATE void gf__moduli(gf_real E, gf_real poisson, gf_real *K, gf_real *G) {
    *G = E / (GF_R(2.0) * (GF_R(1.0) + poisson));
    *K = *G / (GF_R(1.0) - GF_R(2.0) * poisson);
}

/* ---- stresses (2.1)-(2.5), (4.73)-(4.74) ---- */
GFDEF gf_status gf_stress_to_pqpsi(const gf_real s[3], gf_real *p, gf_real *q, gf_real *psi) {
    gf_real pp, qq, hd, ang;
    if (!s || !p || !q || !psi || !gf__finite3(s)) return GF_EINVAL;
    hd = GF_R(0.5) * s[0] - GF_R(0.5) * s[1]; /* halves first: no overflow for finite s */
    pp = -(GF_R(0.5) * s[0] + GF_R(0.5) * s[1]); /* (2.4) */
    qq = gf__mohr_radius(hd, s[2]);  /* (2.5) */
    if (!GF_ISFINITE(pp) || !GF_ISFINITE(qq)) return GF_ENONFINITE; /* |s| near overflow */
    /* tan 2psi = 2 s_xy/(s_xx - s_yy) (3.37)_3, quadrant from (2.1)-(2.3): atan2 in (-pi, pi] */
    ang = (qq > GF_R(0.0)) ? GF_R(0.5) * GF_ATAN2(s[2], hd) : GF_R(0.0);
    if (ang <= -GF_PI / GF_R(2.0)) ang += GF_PI; /* atan2(-0, x<0) = -pi: keep (-pi/2, pi/2] */
    *p = pp;
    *q = qq;
    *psi = ang;
    return GF_OK;
}

/* (2.1)-(2.3) from p, q and (C, S) = (cos 2psi, sin 2psi): the one place the stress is built
   from its invariants; GF_ENONFINITE (s untouched) when it overflows. */
GF__PRIVATE gf_status gf__stress_from_pqcs(gf_real p, gf_real q, gf_real C, gf_real S,
                                           gf_real s[3]) {
    gf_real r[3];
    r[0] = -p + q * C; /* (2.1) */
    r[1] = -p - q * C; /* (2.2) */
    r[2] = q * S;      /* (2.3) */
    if (!gf__finite3(r)) return GF_ENONFINITE;
    s[0] = r[0];
    s[1] = r[1];
    s[2] = r[2];
    return GF_OK;
}

GFDEF gf_status gf_stress_from_pqpsi(gf_real p, gf_real q, gf_real psi, gf_real s[3]) {
    if (!s || !GF_ISFINITE(p) || !GF_ISFINITE(q) || !GF_ISFINITE(psi) || q < GF_R(0.0))
        return GF_EINVAL;
    return gf__stress_from_pqcs(p, q, GF_COS(GF_R(2.0) * psi), GF_SIN(GF_R(2.0) * psi), s);
}

GFDEF gf_status gf_stress_principal(const gf_real s[3], gf_real *s1, gf_real *s2) {
    gf_real p, q, C, S;
    if (!s || !s1 || !s2 || !gf__finite3(s)) return GF_EINVAL;
    gf__pq_cs(s, &p, &q, &C, &S);
    if (!GF_ISFINITE(p - q) || !GF_ISFINITE(p + q)) return GF_ENONFINITE;
    *s1 = -p + q; /* (2.4), (2.5) solved for s1, s2 */
    *s2 = -p - q;
    return GF_OK;
}

GFDEF gf_status gf_stress_traction(const gf_real s[3], gf_real eta, gf_real *sigma_nn,
                                   gf_real *sigma_nt) {
    gf_real c2, s2, m, hd, nn, nt;
    if (!s || !sigma_nn || !sigma_nt || !gf__finite3(s) || !GF_ISFINITE(eta)) return GF_EINVAL;
    c2 = GF_COS(GF_R(2.0) * eta);
    s2 = GF_SIN(GF_R(2.0) * eta);
    m = GF_R(0.5) * s[0] + GF_R(0.5) * s[1];
    hd = GF_R(0.5) * s[0] - GF_R(0.5) * s[1];
    nn = m + hd * c2 + s[2] * s2; /* (4.73) */
    nt = s[2] * c2 - hd * s2;     /* (4.74) */
    if (!GF_ISFINITE(nn) || !GF_ISFINITE(nt)) return GF_ENONFINITE;
    *sigma_nn = nn;
    *sigma_nt = nt;
    return GF_OK;
}

GFDEF gf_status gf_stress_spin(const gf_real s[3], gf_real w_xy, gf_real sw[3]) {
    gf_real r[3];
    if (!s || !sw || !gf__finite3(s) || !GF_ISFINITE(w_xy)) return GF_EINVAL;
    /* (s w - w s) with w = [0 w_xy; -w_xy 0]: the corrected (3.42) (yy entry +2 s_xy w_xy) */
    r[0] = -GF_R(2.0) * s[2] * w_xy;
    r[1] = GF_R(2.0) * s[2] * w_xy;
    r[2] = (s[0] - s[1]) * w_xy;
    if (!gf__finite3(r)) return GF_ENONFINITE;
    sw[0] = r[0];
    sw[1] = r[1];
    sw[2] = r[2];
    return GF_OK;
}

/* ---- Mohr-Coulomb (2.7) ---- */
GFDEF gf_status gf_mc_yield_checked(const gf_real s[3], gf_real phi, gf_real *f) {
    gf_real p, q, C, S, ff;
    if (!s || !f || !gf__finite3(s) || !gf__phi_ok(phi)) return GF_EINVAL;
    gf__pq_cs(s, &p, &q, &C, &S);
    ff = GF_R(2.0) * q - GF_R(2.0) * p * GF_SIN(phi); /* (2.7), c = 0 */
    if (!GF_ISFINITE(ff)) return GF_ENONFINITE;
    *f = ff;
    return GF_OK;
}

GFDEF gf_real gf_mc_yield(const gf_real s[3], gf_real phi) {
    gf_real f = GF_R(0.0);
    if (gf_mc_yield_checked(s, phi, &f) != GF_OK) return GF_R(1e30);
    return f;
}

GFDEF gf_status gf_mc_gradient(const gf_real s[3], gf_real phi, gf_real a[3]) {
    gf_real p, q, C, S, sp;
    if (!s || !a || !gf__finite3(s) || !gf__phi_ok(phi)) return GF_EINVAL;
    gf__pq_cs(s, &p, &q, &C, &S);
    if (!(q > GF_R(0.0))) return GF_ESINGULAR; /* apex: dq/ds undefined */
    sp = GF_SIN(phi);
    /* df/ds_xx = 2 dq/ds_xx - 2 sin(phi) dp/ds_xx = C + sin(phi), ...; dq/ds_xy = S */
    a[0] = C + sp;
    a[1] = -C + sp;
    a[2] = GF_R(2.0) * S;
    return GF_OK;
}

GFDEF gf_status gf_mc_return_ex(gf_real s[3], gf_real phi, int *at_apex) {
    gf_real p, q, C, S;
    if (!s || !gf__finite3(s) || !gf__phi_ok(phi)) return GF_EINVAL;
    gf__pq_cs(s, &p, &q, &C, &S);
    if (at_apex) *at_apex = 0;
    if (!(p > GF_R(0.0))) { /* no tension in a cohesionless material: the apex */
        s[0] = s[1] = s[2] = GF_R(0.0);
        if (at_apex) *at_apex = 1;
        return GF_OK;
    }
    /* f = 0 at the same p; (C, S) keep psi (C = 1, S = 0 if q = 0); |s| near overflow:
       GF_ENONFINITE, s untouched */
    return gf__stress_from_pqcs(p, p * GF_SIN(phi), C, S, s);
}

GFDEF gf_status gf_mc_return(gf_real s[3], gf_real phi) { return gf_mc_return_ex(s, phi, NULL); }

GFDEF gf_status gf_mc_return_derivative(const gf_real s[3], gf_real phi, gf_real out[3],
                                        gf_real dsds[9]) {
    gf_real t[3], p, q, C, S, sp, qn, m[3], n[3], dc[3], ds[3];
    int i, j, apex = 0;
    gf_status st;
    if (!s || !out || !dsds) return GF_EINVAL;
    for (i = 0; i < 3; i++) t[i] = s[i];
    st = gf_mc_return_ex(t, phi, &apex);
    if (st != GF_OK) return st;
    gf__pq_cs(s, &p, &q, &C, &S);
    sp = GF_SIN(phi);
    qn = p * sp;
    m[0] = m[1] = GF_R(1.0), m[2] = GF_R(0.0);
    n[0] = C, n[1] = -C, n[2] = S;
    for (i = 0; i < 3; i++) dc[i] = ds[i] = GF_R(0.0);
    if (q > GF_R(0.0)) {
        dc[0] = GF_R(0.5) * S * S / q, dc[1] = -dc[0], dc[2] = -C * S / q;
        ds[0] = -GF_R(0.5) * C * S / q, ds[1] = -ds[0], ds[2] = C * C / q;
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            gf_real dpj = j < 2 ? GF_R(-0.5) : GF_R(0.0), dpsi = i == 0 ? dc[j]
                                                                 : i == 1 ? -dc[j] : ds[j];
            dsds[3 * i + j] = apex ? GF_R(0.0) : (-m[i] + sp * n[i]) * dpj + qn * dpsi;
        }
    for (i = 0; i < 3; i++) out[i] = t[i];
    return GF_OK;
}

GFDEF gf_status gf_mc_return_dilatant(gf_real s[3], gf_real E, gf_real poisson, gf_real phi,
                                      gf_real nu, int *at_apex) {
    gf_real p, q, C, S, K, G, sp, t, f, dg, pn, qn;
    if (at_apex) *at_apex = 0;
    if (!s || !gf__finite3(s) || !gf__phi_ok(phi) || !gf__nu_ok(phi, nu) ||
        !gf__elastic_ok(E, poisson))
        return GF_EINVAL;
    gf__pq_cs(s, &p, &q, &C, &S);
    gf__moduli(E, poisson, &K, &G);
    sp = GF_SIN(phi);
    t = GF_SIN(nu) / GF_COS(phi - nu); /* (3.10) on d^p */
    f = q - p * sp;                    /* half of (2.7) */
    if (!(f > GF_R(0.0))) return GF_OK; /* on or inside the cone */
    dg = f / (G + K * t * sp); /* = 2 dgamma (manual): q - G dg = (p + K t dg) sin phi */
    qn = q - G * dg;
    pn = p + K * t * dg;
    if (!(qn > GF_R(0.0)) || !(pn > GF_R(0.0))) { /* past the apex: stress free */
        s[0] = s[1] = s[2] = GF_R(0.0);
        if (at_apex) *at_apex = 1;
        return GF_OK;
    }
    return gf__stress_from_pqcs(pn, qn, C, S, s); /* at the trial's psi */
}

/* ---- implicit returns with their tangents (docs/discharge.md, "Returns and their tangents")
   The design, in three parts that extend to three principal stresses: (1) the frame of the
   trial, its invariants (p, q, psi) with their derivative rows; (2) the return in invariant
   space, a few scalar equations, with the rows of the result propagated by the chain rule;
   (3) the stress rebuilt from (p, q, psi) and ds/dtrial = -m dp^T + n dq^T + 2 q b dpsi^T
   (m = (1, 1, 0), n = (C, -C, S), b = (-S, S, C): d s/dp, d s/dq, d s/dpsi / (2q)). ---- */
typedef struct gf__frame {
    gf_real p, q, C, S;             /* invariants, (C, S) = (cos, sin) 2 psi */
    gf_real dp[3], dq[3], dpsi[3];  /* their rows d/ds; dpsi zero at q = 0 */
} gf__frame;

GF__PRIVATE void gf__frame_of(const gf_real s[3], gf__frame *f) {
    gf__pq_cs(s, &f->p, &f->q, &f->C, &f->S);
    f->dp[0] = f->dp[1] = GF_R(-0.5); /* p = -(s_xx + s_yy)/2 */
    f->dp[2] = GF_R(0.0);
    f->dq[0] = GF_R(0.5) * f->C; /* dq = (C/2, -C/2, S) ds */
    f->dq[1] = GF_R(-0.5) * f->C;
    f->dq[2] = f->S;
    f->dpsi[0] = f->dpsi[1] = f->dpsi[2] = GF_R(0.0);
    if (f->q > GF_R(0.0)) { /* 2 q dpsi = (-S/2, S/2, C) ds */
        gf_real r = GF_R(0.5) / f->q;
        f->dpsi[0] = -GF_R(0.5) * f->S * r;
        f->dpsi[1] = GF_R(0.5) * f->S * r;
        f->dpsi[2] = f->C * r;
    }
}

/* Part (3): s from (p, q) at the angle of (C, S), and ds/dtrial from the rows. */
GF__PRIVATE gf_status gf__rebuild(gf_real p, gf_real q, gf_real C, gf_real S, const gf_real dp[3],
                                  const gf_real dq[3], const gf_real dpsi[3], gf_real s[3],
                                  gf_real dsdt[9]) {
    gf_real r[9], n[3], b[3], m[3] = {GF_R(1.0), GF_R(1.0), GF_R(0.0)};
    int i, j;
    n[0] = C;
    n[1] = -C;
    n[2] = S;
    b[0] = -S;
    b[1] = S;
    b[2] = C;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            r[3 * i + j] = -m[i] * dp[j] + n[i] * dq[j] + GF_R(2.0) * q * b[i] * dpsi[j];
    for (i = 0; i < 9; ++i)
        if (!GF_ISFINITE(r[i])) return GF_ENONFINITE;
    if (gf__stress_from_pqcs(p, q, C, S, s) != GF_OK) return GF_ENONFINITE;
    if (dsdt)
        for (i = 0; i < 9; ++i) dsdt[i] = r[i];
    return GF_OK;
}

/* Part (2), shared: the coaxial return of (p, q) along D m in a fixed frame, rows propagated:
   dl = (q - p sin phi)/(G + K t sin phi) (twice the multiplier), p1 = p + K t dl,
   q1 = q - G dl. Returns 0 past the apex (p1 or q1 not > 0). */
GF__PRIVATE int gf__cone_pq(gf_real K, gf_real G, gf_real sp, gf_real t, gf_real *p, gf_real *q,
                            gf_real dp[3], gf_real dq[3], gf_real *dpw, gf_real *dqw) {
    gf_real kt = G + K * t * sp, dl = (*q - *p * sp) / kt, p1 = *p + K * t * dl, q1 = *q - G * dl;
    int i;
    if (!(p1 > GF_R(0.0)) || !(q1 > GF_R(0.0))) return 0;
    for (i = 0; i < 3; ++i) {
        gf_real ddl = (dq[i] - sp * dp[i]) / kt;
        dp[i] += K * t * ddl;
        dq[i] -= G * ddl;
    }
    if (dpw && dqw) { /* the same for the derivative along the spin */
        gf_real ddl = (*dqw - sp * *dpw) / kt;
        *dpw += K * t * ddl;
        *dqw -= G * ddl;
    }
    *p = p1;
    *q = q1;
    return 1;
}

GF__PRIVATE gf_status gf__return_args(const gf_real trial[3], gf_real E, gf_real poisson,
                                      gf_real phi, gf_real nu, const gf_real s[3]) {
    if (!trial || !s || !gf__finite3(trial) || !gf__phi_ok(phi) || !gf__nu_ok(phi, nu) ||
        !gf__elastic_ok(E, poisson))
        return GF_EINVAL;
    return GF_OK;
}

/* The elastic or apex branch: s = trial with dsdt = I, or s = 0 with dsdt = 0. */
GF__PRIVATE gf_status gf__return_trivial(const gf_real trial[3], int apex, gf_real s[3],
                                         gf_real dsdt[9], gf_real dsdw[3],
                                         gf_return_branch *branch) {
    int i;
    for (i = 0; i < 3; ++i) s[i] = apex ? GF_R(0.0) : trial[i];
    if (dsdt)
        for (i = 0; i < 9; ++i) dsdt[i] = (!apex && i % 4 == 0) ? GF_R(1.0) : GF_R(0.0);
    if (dsdw) dsdw[0] = dsdw[1] = dsdw[2] = GF_R(0.0);
    if (branch) *branch = apex ? GF_RETURN_APEX : GF_RETURN_ELASTIC;
    return GF_OK;
}

GFDEF gf_status gf_mc_return_tangent(const gf_real trial[3], gf_real E, gf_real poisson,
                                     gf_real phi, gf_real nu, gf_real s[3], gf_real dsdt[9],
                                     gf_return_branch *branch) {
    gf__frame f;
    gf_real K, G, sp, t, p, q;
    gf_status st = gf__return_args(trial, E, poisson, phi, nu, s);
    if (st != GF_OK) return st;
    gf__frame_of(trial, &f);
    gf__moduli(E, poisson, &K, &G);
    sp = GF_SIN(phi);
    t = GF_SIN(nu) / GF_COS(phi - nu); /* (3.10) on d^p */
    if (!(f.q - f.p * sp > GF_R(0.0))) return gf__return_trivial(trial, 0, s, dsdt, NULL, branch);
    p = f.p;
    q = f.q;
    if (!gf__cone_pq(K, G, sp, t, &p, &q, f.dp, f.dq, NULL, NULL))
        return gf__return_trivial(trial, 1, s, dsdt, NULL, branch);
    st = gf__rebuild(p, q, f.C, f.S, f.dp, f.dq, f.dpsi, s, dsdt); /* psi kept: q dpsi_trial */
    if (st == GF_OK && branch) *branch = GF_RETURN_PLASTIC;
    return st;
}

/* The yield point on the segment s0 -> trial (s0 strictly inside the cone, trial outside):
   alpha in (0, 1) with q = p sin phi at s0 + alpha (trial - s0), the root of the quadratic
   Q(alpha) = |dev|^2 - sin^2 phi p^2 nearest 0 from above, and its row dalpha/dtrial
   (implicit function theorem on Q). */
GF__PRIVATE gf_real gf__yield_point(const gf_real s0[3], const gf_real tr[3], gf_real sp,
                                    gf_real dal[3]) {
    gf_real a0 = GF_R(0.5) * (s0[0] - s0[1]), b0 = s0[2], p0 = -GF_R(0.5) * (s0[0] + s0[1]);
    gf_real da = GF_R(0.5) * (tr[0] - tr[1]) - a0, db = tr[2] - b0;
    gf_real dpp = -GF_R(0.5) * (tr[0] + tr[1]) - p0, s2 = sp * sp;
    gf_real A = da * da + db * db - s2 * dpp * dpp, B = GF_R(2.0) * (a0 * da + b0 * db - s2 * p0 * dpp);
    gf_real Cq = a0 * a0 + b0 * b0 - s2 * p0 * p0, disc = B * B - GF_R(4.0) * A * Cq, qq, r1, r2, al;
    gf_real ay, by, py, dQda;
    if (disc < GF_R(0.0)) disc = GF_R(0.0);
    qq = -GF_R(0.5) * (B + (B < GF_R(0.0) ? -GF_SQRT(disc) : GF_SQRT(disc)));
    r1 = qq != GF_R(0.0) ? Cq / qq : GF_R(-1.0);
    r2 = A != GF_R(0.0) ? qq / A : GF_R(-1.0);
    al = GF_R(2.0);
    if (r1 > GF_R(0.0) && r1 < al) al = r1;
    if (r2 > GF_R(0.0) && r2 < al) al = r2;
    if (!(al <= GF_R(1.0))) al = GF_R(1.0); /* rounding at the far end */
    ay = a0 + al * da;
    by = b0 + al * db;
    py = p0 + al * dpp;
    dQda = GF_R(2.0) * A * al + B; /* > 0 at the crossing (Q rises through 0) */
    dal[0] = dal[1] = dal[2] = GF_R(0.0);
    if (dQda > GF_R(0.0)) {
        dal[0] = -al * (ay + s2 * py) / dQda;
        dal[1] = -al * (-ay + s2 * py) / dQda;
        dal[2] = -al * GF_R(2.0) * by / dQda;
    }
    return al;
}

/* The turn theta of the principal axes from the trial on the PLASTIC branch: the root of
   F(theta) = 2 G s' (theta + delta) - q sin 2 theta, bracketed in [-delta - q/(G s'), -delta]
   (delta > 0; mirrored for delta < 0) and clipped to |theta| <= pi/2; F increases on the
   bracket when G s' > q (every realistic state), safeguarded Newton otherwise bisection. */
GF__PRIVATE gf_real gf__ds_turn(gf_real gs, gf_real q, gf_real delta) {
    gf_real lo, hi, th, a = GF_R(2.0) * gs, hpi = GF_R(0.5) * GF_PI;
    int it;
    if (delta == GF_R(0.0) || !(gs > GF_R(0.0))) return GF_R(0.0);
    if (delta > GF_R(0.0)) {
        hi = -delta;
        lo = -delta - q / gs;
        if (lo < -hpi) lo = -hpi;
    } else {
        lo = -delta;
        hi = -delta + q / gs;
        if (hi > hpi) hi = hpi;
    }
    th = a > GF_R(2.0) * q ? -delta * a / (a - GF_R(2.0) * q) : GF_R(0.5) * (lo + hi);
    if (!(th > lo && th < hi)) th = GF_R(0.5) * (lo + hi);
    for (it = 0; it < 100; ++it) {
        gf_real F = a * (th + delta) - q * GF_SIN(GF_R(2.0) * th);
        gf_real dF = a - GF_R(2.0) * q * GF_COS(GF_R(2.0) * th), nt;
        if (F > GF_R(0.0))
            hi = th;
        else
            lo = th;
        nt = dF > GF_R(0.0) ? th - F / dF : GF_R(0.5) * (lo + hi);
        if (!(nt > lo && nt < hi)) nt = GF_R(0.5) * (lo + hi);
        if (GF_FABS(nt - th) <= GF_R(4.0) * GF_REAL_EPSILON * (GF_FABS(th) + GF_FABS(delta))) {
            th = nt;
            break;
        }
        th = nt;
    }
    return th;
}

/* psi_ref of gf_ds_return and its rows: the stress where the step reaches the cone (s0, or the
   yield point), its angle less the share (1 - alpha) of the spin. Returns 0 when that stress
   has no principal direction (the coaxial return is used then). */
GF__PRIVATE int gf__ds_reference(const gf_real s0[3], const gf_real tr[3], gf_real spin,
                                 gf_real sp, gf_real *Cr, gf_real *Sr, gf_real dref[3],
                                 gf_real *dref_w, gf_real dref0[3]) {
    gf_real p0, q0, C0, S0, al = GF_R(0.0), dal[3] = {GF_R(0.0), GF_R(0.0), GF_R(0.0)}, sy[3];
    gf_real c2, s2, rest;
    gf__frame fy;
    int i, j;
    gf__pq_cs(s0, &p0, &q0, &C0, &S0);
    if (p0 > GF_R(0.0) && q0 - p0 * sp < -GF_R(64.0) * GF_REAL_EPSILON * p0)
        al = gf__yield_point(s0, tr, sp, dal);
    for (i = 0; i < 3; ++i) sy[i] = s0[i] + al * (tr[i] - s0[i]);
    gf__frame_of(sy, &fy);
    if (!(fy.q > GF_R(64.0) * GF_REAL_EPSILON * GF_FABS(fy.p))) return 0;
    rest = GF_R(1.0) - al;
    c2 = GF_COS(GF_R(2.0) * rest * spin); /* 2 psi_ref = 2 psi_y - 2 (1 - alpha) spin */
    s2 = GF_SIN(GF_R(2.0) * rest * spin);
    *Cr = fy.C * c2 + fy.S * s2;
    *Sr = fy.S * c2 - fy.C * s2;
    /* dpsi_ref = dpsi_y (alpha I + (tr - s0) dalpha) + spin dalpha along the trial; along s0
       the same with (1 - alpha) I and dalpha/ds0 = dalpha/dtrial (1 - alpha)/alpha (Q depends
       on s0 and the trial through s0 + alpha (trial - s0) only) */
    for (j = 0; j < 3; ++j) {
        gf_real v = al * fy.dpsi[j] + spin * dal[j], d0 = al > GF_R(0.0) ? dal[j] * rest / al : GF_R(0.0);
        gf_real v0 = rest * fy.dpsi[j] + spin * d0;
        for (i = 0; i < 3; ++i) {
            v += fy.dpsi[i] * (tr[i] - s0[i]) * dal[j];
            v0 += fy.dpsi[i] * (tr[i] - s0[i]) * d0;
        }
        dref[j] = v;
        dref0[j] = v0;
    }
    *dref_w = -rest;
    return 1;
}

GFDEF gf_status gf_ds_return(const gf_real s0[3], const gf_real trial[3], gf_real spin,
                             gf_real E, gf_real poisson, gf_real phi, gf_real nu, gf_real s[3],
                             gf_real dsdt[9], gf_real dsdw[3], gf_real dsds0[9],
                             gf_return_branch *branch) {
    gf__frame f;
    gf_real K, G, sp, t, gs, Cr = GF_R(1.0), Sr = GF_R(0.0), dref[3], drefw = GF_R(0.0);
    gf_real dref0[3] = {GF_R(0.0), GF_R(0.0), GF_R(0.0)}, kref = GF_R(0.0);
    gf_real delta = GF_R(0.0), th, c2, s2, qh, dth[3], dqh[3], dthw = GF_R(0.0), dqhw, dpw;
    gf_real p, C1, S1, dpsi1[3], d[3], r[9];
    gf_return_branch br = GF_RETURN_PLASTIC;
    gf_status st = gf__return_args(trial, E, poisson, phi, nu, s);
    int i, j, ref;
    if (st != GF_OK) return st;
    if (!s0 || !gf__finite3(s0) || !GF_ISFINITE(spin)) return GF_EINVAL;
    gf__frame_of(trial, &f);
    gf__moduli(E, poisson, &K, &G);
    sp = GF_SIN(phi);
    t = GF_SIN(nu) / GF_COS(phi - nu);       /* (3.10) on d^p */
    gs = G * GF_SIN(phi - nu) / GF_COS(nu);  /* G s' of (3.11) on d^p */
    if (dsds0)
        for (i = 0; i < 9; ++i) dsds0[i] = GF_R(0.0);
    if (!(f.q - f.p * sp > GF_R(0.0))) return gf__return_trivial(trial, 0, s, dsdt, dsdw, branch);
    /* a trial in tension (p <= 0) has no defined rotation: the coaxial return (apex rule) */
    ref = gs > GF_R(0.0) && f.p > GF_R(0.0) &&
          gf__ds_reference(s0, trial, spin, sp, &Cr, &Sr, dref, &drefw, dref0);
    if (ref) /* delta = psi_trial - psi_ref in (-pi/2, pi/2] */
        delta = GF_R(0.5) * GF_ATAN2(f.S * Cr - f.C * Sr, f.C * Cr + f.S * Sr);
    th = gf__ds_turn(gs, f.q, delta);
    c2 = GF_COS(GF_R(2.0) * th);
    s2 = GF_SIN(GF_R(2.0) * th);
    qh = f.q * c2; /* the trial's normal stress difference in the turned frame */
    if (qh >= f.p * sp) { /* PLASTIC: (3.11) implicit; dtheta from dF = 0 */
        gf_real dF = GF_R(2.0) * gs - GF_R(2.0) * f.q * c2;
        for (j = 0; j < 3; ++j) {
            dth[j] = ref ? (s2 * f.dq[j] - GF_R(2.0) * gs * (f.dpsi[j] - dref[j])) / dF : GF_R(0.0);
            dqh[j] = c2 * f.dq[j] - GF_R(2.0) * f.q * s2 * dth[j];
        }
        kref = ref ? GF_R(2.0) * gs / dF : GF_R(0.0); /* dtheta / dpsi_ref */
        dthw = kref * drefw;
    } else { /* NEUTRAL: cos 2 theta = p sin(phi)/q, theta on the side of the plastic turn */
        gf_real c = f.p * sp / f.q, sg = delta > GF_R(0.0) ? GF_R(-1.0) : GF_R(1.0), sn;
        th = sg * GF_R(0.5) * GF_ACOS(c);
        c2 = c;
        s2 = GF_SIN(GF_R(2.0) * th);
        sn = s2 != GF_R(0.0) ? s2 : GF_REAL_EPSILON;
        qh = f.p * sp;
        for (j = 0; j < 3; ++j) {
            gf_real dc = (sp * f.dp[j] - c * f.dq[j]) / f.q; /* c = p sin(phi)/q */
            dth[j] = -dc / (GF_R(2.0) * sn);
            dqh[j] = sp * f.dp[j];
        }
        br = GF_RETURN_NEUTRAL;
    }
    p = f.p;
    dqhw = br == GF_RETURN_PLASTIC ? -GF_R(2.0) * f.q * s2 * dthw : GF_R(0.0);
    dpw = GF_R(0.0);
    for (j = 0; j < 3; ++j) d[j] = f.dp[j];
    if (!gf__cone_pq(K, G, sp, t, &p, &qh, d, dqh, &dpw, &dqhw))
        return gf__return_trivial(trial, 1, s, dsdt, dsdw, branch);
    C1 = f.C * c2 - f.S * s2; /* psi_1 = psi_trial + theta */
    S1 = f.S * c2 + f.C * s2;
    for (j = 0; j < 3; ++j) dpsi1[j] = f.dpsi[j] + dth[j];
    st = gf__rebuild(p, qh, C1, S1, d, dqh, dpsi1, s, r);
    if (st != GF_OK) return st;
    if (dsdt)
        for (i = 0; i < 9; ++i) dsdt[i] = r[i];
    if (dsdw) { /* -m dp/dw + n dq/dw + 2 q b dpsi/dw */
        dsdw[0] = -dpw + C1 * dqhw - GF_R(2.0) * qh * S1 * dthw;
        dsdw[1] = -dpw - C1 * dqhw + GF_R(2.0) * qh * S1 * dthw;
        dsdw[2] = S1 * dqhw + GF_R(2.0) * qh * C1 * dthw;
    }
    if (dsds0 && kref != GF_R(0.0)) { /* s0 moves psi_ref only: ds/dpsi_ref x dpsi_ref/ds0 */
        gf_real dq = -GF_R(2.0) * f.q * s2 * kref, dl = dq / (G + K * t * sp);
        gf_real dp1 = K * t * dl, dq1 = dq - G * dl, col[3];
        col[0] = -dp1 + C1 * dq1 - GF_R(2.0) * qh * S1 * kref;
        col[1] = -dp1 - C1 * dq1 + GF_R(2.0) * qh * S1 * kref;
        col[2] = S1 * dq1 + GF_R(2.0) * qh * C1 * kref;
        for (i = 0; i < 3; ++i)
            for (j = 0; j < 3; ++j) dsds0[3 * i + j] = col[i] * dref0[j];
    }
    if (branch) *branch = br;
    return GF_OK;
}

/* ---- axisymmetric states: three principal stresses (docs/axisymmetric.md) ---- */
GF__PRIVATE int gf__finite4(const gf_real v[4]) { return gf__finite3(v) && GF_ISFINITE(v[3]); }

GFDEF gf_status gf_elastic_matrix_axi(gf_real E, gf_real poisson, gf_real D[16]) {
    gf_real d3[9];
    int i, j;
    gf_status st;
    if (!D) return GF_EINVAL;
    st = gf_elastic_matrix(E, poisson, d3);
    if (st != GF_OK) return st;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) D[4 * i + j] = d3[3 * i + j];
    D[3] = D[7] = D[12] = D[13] = d3[1]; /* lambda = K - G couples the hoop strain */
    D[11] = D[14] = GF_R(0.0);
    D[15] = d3[0]; /* lambda + 2G */
    return GF_OK;
}

/* The principal values of an axisymmetric state with their labels (0: the greater in-plane
   one -p + q, 1: the lesser -p - q, 2: s_tt), sorted v[0] >= v[1] >= v[2]; ties keep the label
   order, so label 0 always comes before label 1. */
typedef struct gf__princ3 {
    gf_real v[3];
    int lab[3];
} gf__princ3;

GF__PRIVATE void gf__princ3_of(gf_real p, gf_real q, gf_real stt, gf__princ3 *o) {
    gf_real v[3];
    int i, j;
    v[0] = -p + q;
    v[1] = -p - q;
    v[2] = stt;
    for (i = 0; i < 3; ++i) o->lab[i] = i;
    for (i = 1; i < 3; ++i) /* insertion sort, stable */
        for (j = i; j > 0 && v[o->lab[j]] > v[o->lab[j - 1]]; --j) {
            int t = o->lab[j];
            o->lab[j] = o->lab[j - 1];
            o->lab[j - 1] = t;
        }
    for (i = 0; i < 3; ++i) o->v[i] = v[o->lab[i]];
}

GFDEF gf_status gf_stress_principal_axi(const gf_real s[4], gf_real sp[3]) {
    gf_real p, q, C, S;
    gf__princ3 o;
    if (!s || !sp || !gf__finite4(s)) return GF_EINVAL;
    gf__pq_cs(s, &p, &q, &C, &S);
    gf__princ3_of(p, q, s[3], &o);
    if (!gf__finite3(o.v)) return GF_ENONFINITE;
    sp[0] = o.v[0];
    sp[1] = o.v[1];
    sp[2] = o.v[2];
    return GF_OK;
}

GFDEF gf_real gf_mc_yield_axi(const gf_real s[4], gf_real phi) {
    gf_real p, q, C, S, f;
    gf__princ3 o;
    if (!s || !gf__finite4(s) || !gf__phi_ok(phi)) return GF_R(1e30);
    gf__pq_cs(s, &p, &q, &C, &S);
    gf__princ3_of(p, q, s[3], &o);
    f = (o.v[0] - o.v[2]) + (o.v[0] + o.v[2]) * GF_SIN(phi); /* (2.7), c = 0 */
    return GF_ISFINITE(f) ? f : GF_R(1e30);
}

/* Part (2) in sorted principal space: the return of v (v[0] >= v[1] >= v[2]) for the yield
   planes a_k . v = 0 and the flows D n_k, D = lambda 1 1^T + 2 G I (principal form of
   gf_elastic_matrix_axi). The main plane a = (1 + s, 0, -(1 - s)), n = (1 + t, 0, -(1 - t));
   the edges add the plane of (v1, v3) (edge s1 = s2) or of (v0, v1) (edge s2 = s3). Writes the
   returned values and J = dv/dv_trial (3x3); returns the branch (PLASTIC, EDGE or APEX). */
GF__PRIVATE gf_return_branch gf__return_princ3(const gf_real v[3], gf_real K, gf_real G,
                                               gf_real sp, gf_real t, gf_real out[3],
                                               gf_real J[9]) {
    gf_real lam = K - G, A[2][3], Dn[2][3], M[4], dg[2], r[3];
    int nk, k, i, j, edge;
    for (edge = 0; edge < 3; ++edge) { /* 0: main plane, 1: edge s1 = s2, 2: edge s2 = s3 */
        nk = edge ? 2 : 1;
        for (k = 0; k < 2; ++k)
            for (i = 0; i < 3; ++i) A[k][i] = Dn[k][i] = GF_R(0.0);
        A[0][0] = GF_R(1.0) + sp; /* the plane of the greatest and least */
        A[0][2] = -(GF_R(1.0) - sp);
        Dn[0][0] = GF_R(1.0) + t;
        Dn[0][2] = -(GF_R(1.0) - t);
        if (edge == 1) { /* and of the middle and least */
            A[1][1] = GF_R(1.0) + sp;
            A[1][2] = -(GF_R(1.0) - sp);
            Dn[1][1] = GF_R(1.0) + t;
            Dn[1][2] = -(GF_R(1.0) - t);
        } else if (edge == 2) { /* and of the greatest and middle */
            A[1][0] = GF_R(1.0) + sp;
            A[1][1] = -(GF_R(1.0) - sp);
            Dn[1][0] = GF_R(1.0) + t;
            Dn[1][1] = -(GF_R(1.0) - t);
        }
        for (k = 0; k < nk; ++k) { /* D n = lambda tr(n) 1 + 2 G n */
            gf_real tr = Dn[k][0] + Dn[k][1] + Dn[k][2];
            for (i = 0; i < 3; ++i) Dn[k][i] = lam * tr + GF_R(2.0) * G * Dn[k][i];
        }
        for (k = 0; k < nk; ++k)
            for (j = 0; j < nk; ++j)
                M[2 * k + j] = A[k][0] * Dn[j][0] + A[k][1] * Dn[j][1] + A[k][2] * Dn[j][2];
        for (k = 0; k < nk; ++k) dg[k] = A[k][0] * v[0] + A[k][1] * v[1] + A[k][2] * v[2];
        if (nk == 1) {
            dg[0] /= M[0];
        } else {
            gf_real det = M[0] * M[3] - M[1] * M[2], f0 = dg[0], f1 = dg[1];
            dg[0] = (M[3] * f0 - M[1] * f1) / det; /* M > 0 definite: det > 0 */
            dg[1] = (-M[2] * f0 + M[0] * f1) / det;
            if (!(dg[0] >= GF_R(0.0)) || !(dg[1] >= GF_R(0.0))) continue;
        }
        for (i = 0; i < 3; ++i) r[i] = v[i] - dg[0] * Dn[0][i] - (nk > 1 ? dg[1] * Dn[1][i] : 0);
        if (edge == 1) r[1] = r[0]; /* exactly on the edge */
        if (edge == 2) r[2] = r[1];
        if (!(r[0] >= r[1] && r[1] >= r[2])) continue; /* reordered: not this branch */
        if (!(r[2] < GF_R(0.0))) break;                  /* past the apex */
        for (i = 0; i < 3; ++i) out[i] = r[i];
        /* J = I - N M^-1 A^T (N the columns D n_k) */
        {
            gf_real mi[4];
            if (nk == 1)
                mi[0] = GF_R(1.0) / M[0];
            else {
                gf_real det = M[0] * M[3] - M[1] * M[2];
                mi[0] = M[3] / det;
                mi[1] = -M[1] / det;
                mi[2] = -M[2] / det;
                mi[3] = M[0] / det;
            }
            for (i = 0; i < 3; ++i)
                for (j = 0; j < 3; ++j) {
                    gf_real sum = GF_R(0.0);
                    int a, b;
                    for (a = 0; a < nk; ++a)
                        for (b = 0; b < nk; ++b) sum += Dn[a][i] * mi[nk * a + b] * A[b][j];
                    J[3 * i + j] = (i == j ? GF_R(1.0) : GF_R(0.0)) - sum;
                }
        }
        return edge ? GF_RETURN_EDGE : GF_RETURN_PLASTIC;
    }
    out[0] = out[1] = out[2] = GF_R(0.0);
    for (i = 0; i < 9; ++i) J[i] = GF_R(0.0);
    return GF_RETURN_APEX;
}

/* Parts (1) and (3) around gf__return_princ3: the in-plane frame of the trial, the principal
   values' rows, and ds/dtrial = 1/2 m (dv_a + dv_b) + 1/2 n (dv_a - dv_b) + 2 q_1 b dpsi (in-plane)
   and dv_t (hoop), with m = (1, 1, 0, 0), n = (C, -C, S, 0), b = (-S, S, C, 0). */
GFDEF gf_status gf_mc_return_axi(const gf_real trial[4], gf_real E, gf_real poisson,
                                 gf_real phi, gf_real nu, gf_real s[4], gf_real dsdt[16],
                                 gf_return_branch *branch) {
    gf__frame f;
    gf__princ3 o;
    gf_real K, G, sp, t, out[3], J[9], vl[3], R[3][4], dv[3][4], r[16], res[4], q1;
    gf_return_branch br;
    int i, j, k;
    if (gf__return_args(trial, E, poisson, phi, nu, s) != GF_OK || !GF_ISFINITE(trial[3]))
        return GF_EINVAL;
    gf__frame_of(trial, &f);
    gf__moduli(E, poisson, &K, &G);
    sp = GF_SIN(phi);
    t = GF_SIN(nu) / GF_COS(phi - nu); /* (3.10) on d^p */
    gf__princ3_of(f.p, f.q, trial[3], &o);
    if (!((o.v[0] - o.v[2]) + (o.v[0] + o.v[2]) * sp > GF_R(0.0))) { /* elastic */
        for (i = 0; i < 4; ++i) s[i] = trial[i];
        if (dsdt)
            for (i = 0; i < 16; ++i) dsdt[i] = i % 5 == 0 ? GF_R(1.0) : GF_R(0.0);
        if (branch) *branch = GF_RETURN_ELASTIC;
        return GF_OK;
    }
    br = gf__return_princ3(o.v, K, G, sp, t, out, J);
    for (k = 0; k < 3; ++k) vl[o.lab[k]] = out[k];
    for (j = 0; j < 4; ++j) { /* rows of the labelled trial values: -dp + dq, -dp - dq, e_tt */
        R[0][j] = j < 3 ? -f.dp[j] + f.dq[j] : GF_R(0.0);
        R[1][j] = j < 3 ? -f.dp[j] - f.dq[j] : GF_R(0.0);
        R[2][j] = j == 3 ? GF_R(1.0) : GF_R(0.0);
    }
    for (i = 0; i < 3; ++i) /* dv_label_i = sum_k J[sorted] R_label */
        for (j = 0; j < 4; ++j) {
            gf_real sum = GF_R(0.0);
            for (k = 0; k < 3; ++k) sum += J[3 * i + k] * R[o.lab[k]][j];
            dv[o.lab[i]][j] = sum;
        }
    q1 = GF_R(0.5) * (vl[0] - vl[1]); /* >= 0: the labels keep their order */
    for (j = 0; j < 4; ++j) {
        gf_real dm = GF_R(0.5) * (dv[0][j] + dv[1][j]), dd = GF_R(0.5) * (dv[0][j] - dv[1][j]);
        gf_real rot = j < 3 ? GF_R(2.0) * q1 * f.dpsi[j] : GF_R(0.0);
        r[j] = dm + f.C * dd - f.S * rot;
        r[4 + j] = dm - f.C * dd + f.S * rot;
        r[8 + j] = f.S * dd + f.C * rot;
        r[12 + j] = dv[2][j];
    }
    res[0] = GF_R(0.5) * (vl[0] + vl[1]) + f.C * q1;
    res[1] = GF_R(0.5) * (vl[0] + vl[1]) - f.C * q1;
    res[2] = f.S * q1;
    res[3] = vl[2];
    for (i = 0; i < 16; ++i)
        if (!GF_ISFINITE(r[i])) return GF_ENONFINITE;
    if (!gf__finite4(res)) return GF_ENONFINITE;
    for (i = 0; i < 4; ++i) s[i] = br == GF_RETURN_APEX ? GF_R(0.0) : res[i];
    if (dsdt)
        for (i = 0; i < 16; ++i) dsdt[i] = r[i];
    if (branch) *branch = br;
    return GF_OK;
}

GFDEF gf_status gf_ds_return_axi(const gf_real s0[4], const gf_real trial[4], gf_real spin,
                                 gf_real E, gf_real poisson, gf_real phi, gf_real nu,
                                 gf_real s[4], gf_real dsdt[16], gf_real dsdw[4],
                                 gf_return_branch *branch) {
    gf_real x[4], t3[9], w3[3], dx[16], dxw[4], J[16], K, G, c, lo, hi;
    gf_return_branch b1, b2;
    gf_status st;
    int i, j, k;
    if (!s0 || !trial || !s || !gf__finite4(s0) || !gf__finite4(trial)) return GF_EINVAL;
    st = gf_ds_return(s0, trial, spin, E, poisson, phi, nu, x, t3, w3, NULL, &b1);
    if (st != GF_OK) return st;
    gf__moduli(E, poisson, &K, &G);
    c = (K - G) / (GF_R(2.0) * K); /* s_tt -= lambda tr(d^p), tr(d^p) = (ds_xx + ds_yy)/(2K) */
    x[3] = trial[3] - c * ((trial[0] - x[0]) + (trial[1] - x[1]));
    for (i = 0; i < 16; ++i) dx[i] = GF_R(0.0);
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) dx[4 * i + j] = t3[3 * i + j];
    for (j = 0; j < 3; ++j)
        dx[12 + j] = -c * ((j < 2 ? GF_R(1.0) : GF_R(0.0)) - t3[j] - t3[3 + j]);
    dx[15] = GF_R(1.0);
    for (i = 0; i < 3; ++i) dxw[i] = w3[i];
    dxw[3] = c * (w3[0] + w3[1]);
    if (!GF_ISFINITE(x[3])) return GF_ENONFINITE;
    gf_stress_principal(x, &hi, &lo);
    if (x[3] >= lo && x[3] <= hi) { /* hoop between the in-plane pair: the plane step */
        for (i = 0; i < 4; ++i) s[i] = x[i];
        if (dsdt)
            for (i = 0; i < 16; ++i) dsdt[i] = dx[i];
        if (dsdw)
            for (i = 0; i < 4; ++i) dsdw[i] = dxw[i];
        if (branch) *branch = b1;
        return GF_OK;
    }
    st = gf_mc_return_axi(x, E, poisson, phi, nu, s, J, &b2);
    if (st != GF_OK) return st;
    if (dsdt)
        for (i = 0; i < 4; ++i)
            for (j = 0; j < 4; ++j) {
                gf_real sum = GF_R(0.0);
                for (k = 0; k < 4; ++k) sum += J[4 * i + k] * dx[4 * k + j];
                dsdt[4 * i + j] = sum;
            }
    if (dsdw)
        for (i = 0; i < 4; ++i) {
            gf_real sum = GF_R(0.0);
            for (k = 0; k < 4; ++k) sum += J[4 * i + k] * dxw[k];
            dsdw[i] = sum;
        }
    if (branch) *branch = b2 == GF_RETURN_ELASTIC ? b1 : b2;
    return GF_OK;
}

/* ---- wall conditions (2.25)-(2.27), (4.36) ---- */
GFDEF gf_status gf_wall_psi_bar(gf_real phi, gf_real phi_w, int passive, gf_real *psi_bar_w) {
    gf_real omega;
    if (!psi_bar_w) return GF_EINVAL;
    if (!GF_ISFINITE(phi) || !GF_ISFINITE(phi_w) || !(phi > GF_R(0.0)) ||
        !(phi < GF_PI / GF_R(2.0)) || phi_w < GF_R(0.0))
        return GF_EINVAL;
    if (phi_w > phi) return GF_ENOSOLUTION; /* sin(phi_w)/sin(phi) > 1: (2.25) has no root */
    omega = GF_ASIN(GF_SIN(phi_w) / GF_SIN(phi));
    *psi_bar_w = passive ? GF_R(0.5) * (phi_w + omega)           /* (2.26) */
                         : GF_R(0.5) * (phi_w + GF_PI - omega); /* (2.27) */
    return GF_OK;
}

GFDEF gf_status gf_wall_psi(gf_real theta_w, gf_real phi, gf_real phi_w, int passive,
                            gf_real *psi_w) {
    gf_real pb = GF_R(0.0);
    gf_status st;
    if (!psi_w || !GF_ISFINITE(theta_w) || theta_w < GF_R(0.0) || !(theta_w < GF_PI / GF_R(2.0)))
        return GF_EINVAL;
    st = gf_wall_psi_bar(phi, phi_w, passive, &pb);
    if (st != GF_OK) return st;
    *psi_w = theta_w + pb; /* (4.36): psi measured from +x, psi_bar from the radial direction */
    return GF_OK;
}

GFDEF gf_status gf_wall_traction(const gf_real s[3], gf_real theta_w, gf_real *sigma_n,
                                 gf_real *tau) {
    gf_real nn, nt;
    gf_status st;
    if (!sigma_n || !tau || !GF_ISFINITE(theta_w)) return GF_EINVAL;
    /* The wall normal e_theta makes the angle theta_w + pi/2 with +x; (4.74)'s tangent (normal
       turned by +90 deg) is then -e_r, so s_rth = -sigma_nt. */
    st = gf_stress_traction(s, theta_w + GF_PI / GF_R(2.0), &nn, &nt);
    if (st != GF_OK) return st;
    *sigma_n = -nn;
    *tau = -nt;
    return GF_OK;
}

/* ---- double-shearing kinematics (3.10)-(3.13), (3.14)-(3.19), (3.28)-(3.31) ---- */
GFDEF gf_status gf_ds_velocity_residuals(const gf_real grad_v[4], gf_real psi, gf_real omega,
                                         gf_real phi, gf_real nu, gf_real r[2]) {
    gf_real C, S, sn, cn, cpn, spn, ext, shr, div, spin, r0, r1;
    int i;
    if (!grad_v || !r || !GF_ISFINITE(psi) || !GF_ISFINITE(omega) || !gf__phi_ok(phi) ||
        !gf__nu_ok(phi, nu))
        return GF_EINVAL;
    for (i = 0; i < 4; ++i)
        if (!GF_ISFINITE(grad_v[i])) return GF_EINVAL;
    C = GF_COS(GF_R(2.0) * psi);
    S = GF_SIN(GF_R(2.0) * psi);
    sn = GF_SIN(nu);
    cn = GF_COS(nu);
    cpn = GF_COS(phi - nu);
    spn = GF_SIN(phi - nu);
    ext = grad_v[0] - grad_v[3];  /* vx,x - vy,y */
    shr = grad_v[2] + grad_v[1];  /* vy,x + vx,y */
    div = grad_v[0] + grad_v[3];  /* vx,x + vy,y */
    spin = grad_v[1] - grad_v[2]; /* vx,y - vy,x = 2 w_xy */
    r0 = sn * (ext * C + shr * S) - cpn * div;                         /* (3.12) x sin nu */
    r1 = cn * (ext * S - shr * C) - spn * (spin + GF_R(2.0) * omega); /* (3.13) x cos nu */
    if (!GF_ISFINITE(r0) || !GF_ISFINITE(r1)) return GF_ENONFINITE;
    r[0] = r0;
    r[1] = r1;
    return GF_OK;
}

GFDEF gf_status gf_ds_flow_residuals(const gf_real s[3], const gf_real sigma_ring[3],
                                     const gf_real ep[3], gf_real phi, gf_real nu, gf_real r[2]) {
    gf_real p, q, C, S, rot, r0, r1;
    if (!s || !sigma_ring || !ep || !r || !gf__finite3(s) || !gf__finite3(sigma_ring) ||
        !gf__finite3(ep) || !gf__phi_ok(phi) || !gf__nu_ok(phi, nu))
        return GF_EINVAL;
    gf__pq_cs(s, &p, &q, &C, &S);
    if (!(q > GF_R(0.0))) return GF_ESINGULAR;
    /* (3.46) with s_xx - s_yy = 2qC, s_xy = qS: w_xy + Omega = (2C sr_xy - S (sr_xx - sr_yy))/(4q) */
    rot = (GF_R(2.0) * C * sigma_ring[2] - S * (sigma_ring[0] - sigma_ring[1])) / (GF_R(4.0) * q);
    r0 = GF_SIN(nu) * ((ep[0] - ep[1]) * C + ep[2] * S) - GF_COS(phi - nu) * (ep[0] + ep[1]);
    r1 = GF_COS(nu) * ((ep[0] - ep[1]) * S - ep[2] * C) - GF_R(2.0) * GF_SIN(phi - nu) * rot;
    if (!GF_ISFINITE(r0) || !GF_ISFINITE(r1)) return GF_ENONFINITE;
    r[0] = r0; /* (3.10) x sin nu */
    r[1] = r1; /* (3.11) x cos nu */
    return GF_OK;
}

GFDEF gf_status gf_ds_char_angles(gf_real psi, gf_real phi, gf_real *theta_alpha,
                                  gf_real *theta_beta) {
    gf_real eps;
    if (!theta_alpha || !theta_beta || !GF_ISFINITE(psi) || !gf__phi_ok(phi)) return GF_EINVAL;
    eps = GF_PI / GF_R(4.0) + GF_R(0.5) * phi;
    *theta_alpha = psi - eps; /* (3.14) */
    *theta_beta = psi + eps;  /* (3.15) */
    return GF_OK;
}

GFDEF gf_status gf_ds_char_velocity(gf_real vx, gf_real vy, gf_real psi, gf_real phi,
                                    gf_real *v_alpha, gf_real *v_beta) {
    gf_real ta, tb, ca, sa, cb, sb, det, va, vb;
    if (!v_alpha || !v_beta || !GF_ISFINITE(vx) || !GF_ISFINITE(vy)) return GF_EINVAL;
    if (gf_ds_char_angles(psi, phi, &ta, &tb) != GF_OK) return GF_EINVAL;
    ca = GF_COS(ta);
    sa = GF_SIN(ta);
    cb = GF_COS(tb);
    sb = GF_SIN(tb);
    /* (3.18)/(3.19): [ca cb; sa sb] (va, vb) = (vx, vy); det = sin(tb - ta) = cos phi */
    det = GF_COS(phi);
    va = (vx * sb - vy * cb) / det;
    vb = (vy * ca - vx * sa) / det;
    if (!GF_ISFINITE(va) || !GF_ISFINITE(vb)) return GF_ENONFINITE;
    *v_alpha = va;
    *v_beta = vb;
    return GF_OK;
}

GFDEF gf_status gf_ds_char_coefficients(gf_real phi, gf_real nu, gf_ds_char_coef *c) {
    if (!c || !gf__phi_ok(phi) || !gf__nu_ok(phi, nu)) return GF_EINVAL;
    c->c_phi_nu = GF_COS(phi - nu);
    c->s_phi_nu = GF_SIN(phi - nu);
    c->c_nu = GF_COS(nu);
    c->s_nu = GF_SIN(nu);
    c->eps = GF_PI / GF_R(4.0) + GF_R(0.5) * phi;
    return GF_OK;
}

GFDEF gf_status gf_ds_char_residuals(const gf_ds_char_point *pt, gf_real phi, gf_real nu,
                                     gf_real r[2]) {
    gf_ds_char_coef c;
    gf_real r28, r29;
    if (!pt || !r || gf_ds_char_coefficients(phi, nu, &c) != GF_OK) return GF_EINVAL;
    if (!GF_ISFINITE(pt->v_alpha) || !GF_ISFINITE(pt->v_beta) || !GF_ISFINITE(pt->dva_dsa) ||
        !GF_ISFINITE(pt->dva_dsb) || !GF_ISFINITE(pt->dvb_dsa) || !GF_ISFINITE(pt->dvb_dsb) ||
        !GF_ISFINITE(pt->dpsi_dsa) || !GF_ISFINITE(pt->dpsi_dsb) || !GF_ISFINITE(pt->dpsi_dt) ||
        !GF_ISFINITE(pt->dphi_dsa) || !GF_ISFINITE(pt->dphi_dsb))
        return GF_EINVAL;
    r28 = pt->dvb_dsb * c.c_phi_nu - pt->dva_dsb * c.s_nu +
          pt->v_alpha * (pt->dpsi_dsb * c.c_nu + pt->dpsi_dsa * c.s_phi_nu) +
          pt->dpsi_dt * c.s_phi_nu -
          GF_R(0.5) * (pt->v_alpha * c.c_nu + pt->v_beta * c.s_phi_nu) * pt->dphi_dsb; /* (3.28) */
    r29 = pt->dva_dsa * c.c_phi_nu - pt->dvb_dsa * c.s_nu -
          pt->v_beta * (pt->dpsi_dsa * c.c_nu + pt->dpsi_dsb * c.s_phi_nu) -
          pt->dpsi_dt * c.s_phi_nu -
          GF_R(0.5) * (pt->v_alpha * c.s_phi_nu + pt->v_beta * c.c_nu) * pt->dphi_dsa; /* (3.29) */
    if (!GF_ISFINITE(r28) || !GF_ISFINITE(r29)) return GF_ENONFINITE; /* overflow */
    r[0] = r28;
    r[1] = r29;
    return GF_OK;
}

/* ---- elasticity and tangents (sec. 3.3, dilatant form of docs/design.md sec. 4) ---- */
GFDEF gf_status gf_elastic_matrix(gf_real E, gf_real poisson, gf_real D[9]) {
    gf_real K, G;
    int i;
    if (!D || !gf__elastic_ok(E, poisson)) return GF_EINVAL;
    gf__moduli(E, poisson, &K, &G);
    if (!GF_ISFINITE(K + G)) return GF_ENONFINITE; /* K + G overflows before K, G do */
    for (i = 0; i < 9; ++i) D[i] = GF_R(0.0);
    D[0] = D[4] = K + G; /* lambda + 2G = E(1-nu)/((1+nu)(1-2nu)) */
    D[1] = D[3] = K - G; /* lambda */
    D[8] = G;            /* engineering shear: s_xy = G (2 d_xy) */
    return GF_OK;
}

/* The pieces of the dilatant tangent shared by gf_ds_tangent and gf_ds_loading. */
typedef struct gf__ds_parts {
    gf_real p, q, C, S, K, G, sp, t, kt; /* kt = G + K t sin phi (> 0 for 0 <= nu <= phi) */
} gf__ds_parts;

GF__PRIVATE void gf__ds_prepare(const gf_real s[3], gf_real E, gf_real poisson, gf_real phi,
                                gf_real nu, gf__ds_parts *d) {
    gf__pq_cs(s, &d->p, &d->q, &d->C, &d->S);
    gf__moduli(E, poisson, &d->K, &d->G);
    d->sp = GF_SIN(phi);
    d->t = GF_SIN(nu) / GF_COS(phi - nu); /* (3.10) on d^p: tr d^p = t (d^p_1 - d^p_2) */
    d->kt = d->G + d->K * d->t * d->sp;
}

/* Apex: psi (hence C, S) is rounding noise when q is below a few ulps of |p|. */
GF__PRIVATE int gf__ds_at_apex(const gf__ds_parts *d) {
    return !(d->q > GF_R(64.0) * GF_REAL_EPSILON * GF_FABS(d->p)) || !(d->q > GF_R(0.0));
}

GFDEF gf_status gf_ds_tangent(const gf_real s[3], gf_real E, gf_real poisson, gf_real phi,
                              gf_real nu, gf_real H[9]) {
    gf__ds_parts d;
    gf_real u[3], w[3], b[3], Kn, Gn, qc, gsn, R[9];
    int i, j;
    if (!s || !H || !gf__finite3(s) || !gf__phi_ok(phi) || !gf__nu_ok(phi, nu) ||
        !gf__elastic_ok(E, poisson))
        return GF_EINVAL;
    gf__ds_prepare(s, E, poisson, phi, nu, &d);
    qc = d.q * GF_COS(nu);
    gsn = d.G * GF_SIN(phi - nu);
    /* 1 - 2 G beta = (q cos nu - G sin(phi - nu)) / (q cos nu) */
    if (gf__ds_at_apex(&d) ||
        !(GF_FABS(qc - gsn) >= GF_SQRT(GF_REAL_EPSILON) * (qc + gsn))) {
        if (gf_elastic_matrix(E, poisson, H) != GF_OK) return GF_ENONFINITE;
        return GF_ESINGULAR;
    }
    Kn = d.K * d.G / d.kt; /* volumetric stiffness with the dilatant plastic flow */
    Gn = d.G * qc / (qc - gsn); /* = G/(1 - 2G beta), beta = sin(phi-nu)/(2q cos nu) (3.66) */
    u[0] = GF_R(1.0) - d.sp * d.C; /* stress-rate direction tangent to the cone, fixed psi */
    u[1] = GF_R(1.0) + d.sp * d.C;
    u[2] = -d.sp * d.S;
    w[0] = GF_R(1.0) - d.t * d.C; /* tr e - t (e_1 - e_2): volumetric part not taken by d^p */
    w[1] = GF_R(1.0) + d.t * d.C;
    w[2] = -d.t * d.S;
    b[0] = -d.S; /* rotation of the principal axes (stress) / shear in them (strain) */
    b[1] = d.S;
    b[2] = d.C;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) R[3 * i + j] = Kn * u[i] * w[j] + Gn * b[i] * b[j];
    for (i = 0; i < 9; ++i)
        if (!GF_ISFINITE(R[i])) return GF_ENONFINITE;
    for (i = 0; i < 9; ++i) H[i] = R[i];
    return GF_OK;
}

GFDEF int gf_ds_loading(const gf_real s[3], const gf_real d[3], gf_real E, gf_real poisson,
                        gf_real phi, gf_real nu, gf_real yield_tol) {
    gf__ds_parts c;
    gf_real f, aDe, tol = yield_tol;
    if (!s || !d || !gf__finite3(s) || !gf__finite3(d) || !gf__phi_ok(phi) ||
        !gf__nu_ok(phi, nu) || !gf__elastic_ok(E, poisson) || !GF_ISFINITE(yield_tol) ||
        yield_tol < GF_R(0.0))
        return (int)GF_EINVAL;
#ifdef GRANFLOW_REAL_FLOAT
    if (tol == GF_R(0.0)) tol = GF_R(1e-4);
#else
    if (tol == GF_R(0.0)) tol = GF_R(1e-6);
#endif
    gf__ds_prepare(s, E, poisson, phi, nu, &c);
    if (!(c.p > GF_R(0.0)) || gf__ds_at_apex(&c)) return 0;
    f = GF_R(2.0) * c.q - GF_R(2.0) * c.p * c.sp; /* (2.7) */
    if (f < -tol * GF_R(2.0) * c.p) return 0;      /* inside the cone: elastic */
    /* a^T D e with a = (C+sp, -C+sp, 2S): D a = 2 (K sp + G C, K sp - G C, G S) */
    aDe = GF_R(2.0) * (c.K * c.sp * (d[0] + d[1]) + c.G * (c.C * (d[0] - d[1]) + c.S * d[2]));
    /* lambda_dot = aDe / (4 kt), kt > 0: the sign of aDe decides */
    return aDe / (GF_R(4.0) * c.kt) > GF_R(0.0) ? 1 : 0;
}

GFDEF gf_status gf_ds_stress_rate(const gf_real s[3], const gf_real e[3], gf_real E,
                                  gf_real poisson, gf_real phi, gf_real nu, gf_real yield_tol,
                                  gf_real sigma_ring[3], int *plastic) {
    gf_real M[9], r[3];
    gf_status st = GF_OK;
    int load, i;
    if (!sigma_ring) return GF_EINVAL;
    load = gf_ds_loading(s, e, E, poisson, phi, nu, yield_tol);
    if (load < 0) return (gf_status)load;
    if (load == 1) {
        st = gf_ds_tangent(s, E, poisson, phi, nu, M); /* M = D when GF_ESINGULAR */
        if (st != GF_OK && st != GF_ESINGULAR) return st;
    } else if (gf_elastic_matrix(E, poisson, M) != GF_OK) {
        return GF_EINVAL;
    }
    for (i = 0; i < 3; ++i) r[i] = M[3 * i] * e[0] + M[3 * i + 1] * e[1] + M[3 * i + 2] * e[2];
    if (!gf__finite3(r)) return GF_ENONFINITE;
    for (i = 0; i < 3; ++i) sigma_ring[i] = r[i];
    if (plastic) *plastic = (load == 1 && st == GF_OK) ? 1 : 0;
    return st;
}

/* ===== END SECTION: CONSTITUTIVE implementation ===== */

/* =============================================================================================
   BEGIN SECTION: RADIAL STRESS FIELD implementation
   ========================================================================================== */

/* DOPRI5's default step limit is theta_w / GF__RSF_MAX_STEP_DIV. */
#ifndef GF__RSF_MAX_STEP_DIV
#define GF__RSF_MAX_STEP_DIV 16
#endif

/* --- Numerical options: the ONE place where the zero-means-default rule of gf_rsf_config is
   applied (the table is repeated in the declaration of gf_rsf_config). ------------------------ */
typedef struct gf__rsf_num {
    gf_rsf_method method;
    int steps, max_shoot_iter, scan_points;
    gf_real rtol, atol, shoot_tol, scan_gamma_min, scan_gamma_max, max_step;
    gf_real scan_below; /* > 0: where a default scan without a bracket scans again, up to
                           scan_gamma_min (theta_w < 1 deg: gamma(0) ~ theta_w); 0: no rescan */
} gf__rsf_num;

GF__PRIVATE gf_status gf__rsf_config_resolve(const gf_rsf_config *cfg, gf_real theta_w,
                                             gf__rsf_num *nm, char *why) {
    gf_rsf_config z;
    if (!cfg) {
        memset(&z, 0, sizeof z);
        cfg = &z;
    }
    if (cfg->method != GF_RSF_DOPRI5 && cfg->method != GF_RSF_RK4) {
        gf__why(why, "cfg.method = %d is neither GF_RSF_DOPRI5 (0) nor GF_RSF_RK4 (1)",
                cfg->method);
        return GF_EINVAL;
    }
    if (cfg->steps < 0 || cfg->max_shoot_iter < 0 || cfg->scan_points < 0 ||
        cfg->scan_points == 1) {
        gf__why(why, "cfg.steps/max_shoot_iter/scan_points must be >= 0 (scan_points != 1)");
        return GF_EINVAL;
    }
    if (!GF_ISFINITE(cfg->rtol) || !GF_ISFINITE(cfg->atol) || !GF_ISFINITE(cfg->shoot_tol) ||
        !GF_ISFINITE(cfg->scan_gamma_min) || !GF_ISFINITE(cfg->scan_gamma_max) ||
        !GF_ISFINITE(cfg->max_step) || cfg->rtol < GF_R(0.0) || cfg->atol < GF_R(0.0) ||
        cfg->shoot_tol < GF_R(0.0) || cfg->scan_gamma_min < GF_R(0.0) ||
        cfg->scan_gamma_max < GF_R(0.0) || cfg->max_step < GF_R(0.0)) {
        gf__why(why, "cfg tolerances, scan bounds and max_step must be finite and >= 0");
        return GF_EINVAL;
    }
    nm->method = cfg->method;
    nm->steps = cfg->steps ? cfg->steps : (cfg->method == GF_RSF_RK4 ? 256 : 4096);
    nm->max_shoot_iter = cfg->max_shoot_iter ? cfg->max_shoot_iter : 200;
    nm->scan_points = cfg->scan_points ? cfg->scan_points : 200;
#ifdef GRANFLOW_REAL_FLOAT
    nm->rtol = cfg->rtol > GF_R(0.0) ? cfg->rtol : GF_R(1e-6);
    nm->atol = cfg->atol > GF_R(0.0) ? cfg->atol : GF_R(1e-7);
    nm->shoot_tol = cfg->shoot_tol > GF_R(0.0) ? cfg->shoot_tol : GF_R(1e-6);
#else
    nm->rtol = cfg->rtol > GF_R(0.0) ? cfg->rtol : GF_R(1e-13);
    nm->atol = cfg->atol > GF_R(0.0) ? cfg->atol : GF_R(1e-15);
    nm->shoot_tol = cfg->shoot_tol > GF_R(0.0) ? cfg->shoot_tol : GF_R(1e-14);
#endif
    nm->scan_gamma_min = cfg->scan_gamma_min > GF_R(0.0) ? cfg->scan_gamma_min : GF_R(1e-4);
    nm->scan_gamma_max = cfg->scan_gamma_max > GF_R(0.0) ? cfg->scan_gamma_max : GF_R(1e4);
    nm->scan_below = cfg->scan_gamma_min > GF_R(0.0) || !(theta_w < GF_PI / GF_R(180.0))
                         ? GF_R(0.0)
                         : GF_R(1e-4) * theta_w / (GF_PI / GF_R(180.0));
    nm->max_step =
        cfg->max_step > GF_R(0.0) ? cfg->max_step : theta_w / (gf_real)GF__RSF_MAX_STEP_DIV;
    if (!(nm->scan_gamma_min < nm->scan_gamma_max)) {
        gf__why(why, "cfg.scan_gamma_min = %g must be below cfg.scan_gamma_max = %g",
                (double)nm->scan_gamma_min, (double)nm->scan_gamma_max);
        return GF_EINVAL;
    }
    if (nm->steps >= 0x7ffffffe) {
        gf__why(why, "cfg.steps = %d too large", nm->steps);
        return GF_EINVAL;
    }
    return GF_OK;
}

/* Constants of one field: angles and sin/csc phi, computed once; cone = 1 for the axisymmetric
   field, hoop_k = +1 (hoop MAJOR) or -1 (MINOR). */
typedef struct gf__rsf_phys {
    gf_real theta_w, phi, sphi, csc, psi_bar_w, hoop_k;
    int cone;
} gf__rsf_phys;

#ifdef GRANFLOW_REAL_FLOAT
#define GF__RSF_MIN_NORMAL GF_R(1.17549435e-38) /* FLT_MIN */
#else
#define GF__RSF_MIN_NORMAL GF_R(2.2250738585072014e-308) /* DBL_MIN */
#endif
GF__PRIVATE gf_status gf__rsf_params_check(const gf_rsf_params *par, gf__rsf_phys *c,
                                           char *why) {
    const gf_real half_pi = GF_PI / GF_R(2.0);
    if (!par) {
        gf__why(why, "par is NULL");
        return GF_EINVAL;
    }
    if (!GF_ISFINITE(par->theta_w) || !(par->theta_w > GF_R(0.0)) ||
        !(par->theta_w < half_pi)) {
        gf__why(why, "theta_w = %g rad must be finite and in (0, pi/2)", (double)par->theta_w);
        return GF_EINVAL;
    }
    /* a subnormal theta_w (found by tests/fuzz/fuzz_rsf.c): the steps theta_w/N lose their
       precision and the scan crawled through 200 x cfg.steps DOPRI5 steps */
    if (!(par->theta_w >= GF__RSF_MIN_NORMAL)) {
        gf__why(why, "theta_w = %g rad is subnormal (below %g)", (double)par->theta_w,
                (double)GF__RSF_MIN_NORMAL);
        return GF_EINVAL;
    }
    if (!GF_ISFINITE(par->phi) || !(par->phi > GF_R(0.0)) || !(par->phi < half_pi)) {
        gf__why(why, "phi = %g rad must be finite and in (0, pi/2)", (double)par->phi);
        return GF_EINVAL;
    }
    if (!GF_ISFINITE(par->phi_w) || !(par->phi_w >= GF_R(0.0))) {
        gf__why(why, "phi_w = %g rad must be finite and >= 0", (double)par->phi_w);
        return GF_EINVAL;
    }
    if (par->geometry != GF_GEOMETRY_PLANE && par->geometry != GF_GEOMETRY_AXISYMMETRIC) {
        gf__why(why, "geometry = %d is neither GF_GEOMETRY_PLANE (0) nor _AXISYMMETRIC (1)",
                (int)par->geometry);
        return GF_EINVAL;
    }
    if (par->hoop != GF_RSF_HOOP_MAJOR && par->hoop != GF_RSF_HOOP_MINOR) {
        gf__why(why, "hoop = %d is neither GF_RSF_HOOP_MAJOR (0) nor GF_RSF_HOOP_MINOR (1)",
                (int)par->hoop);
        return GF_EINVAL;
    }
    if (par->phi_w > par->phi) {
        gf__why(why, "phi_w = %g > phi = %g rad: (2.25) has no wall solution",
                (double)par->phi_w, (double)par->phi);
        return GF_ENOSOLUTION;
    }
    if (par->phi_w == par->phi) {
        /* psi_bar_w = pi/4 + phi/2: sin phi + cos 2 psi_bar_w = 0, (4.51) is singular there */
        gf__why(why, "phi_w = phi = %g rad: the wall is a characteristic, (4.51) is singular",
                (double)par->phi);
        return GF_ENOSOLUTION;
    }
    c->theta_w = par->theta_w;
    c->phi = par->phi;
    c->sphi = GF_SIN(par->phi);
    c->csc = GF_R(1.0) / c->sphi;
    c->cone = par->geometry == GF_GEOMETRY_AXISYMMETRIC;
    c->hoop_k = par->hoop == GF_RSF_HOOP_MINOR ? GF_R(-1.0) : GF_R(1.0);
    if (c->cone && par->hoop == GF_RSF_HOOP_MINOR) {
        /* on the axis s_tt = s_ww by symmetry but s_tt = -p - q there (psi_bar(0) = 0): with
           s_ww = -p + q the hoop term (s_tt - s_ww) cot theta = -2q cot theta is infinite */
        gf__why(why, "hoop = MINOR: the hoop term -2q cot(theta) is singular on the axis, no "
                     "regular passive cone field");
        return GF_ENOSOLUTION;
    }
    if (gf_wall_psi_bar(par->phi, par->phi_w, 1, &c->psi_bar_w) != GF_OK) {
        gf__why(why, "wall condition (2.26) failed for phi = %g, phi_w = %g rad",
                (double)par->phi, (double)par->phi_w);
        return GF_ENOSOLUTION;
    }
    return GF_OK;
}

/* The conical field (m = 1, docs/conical.md): the plane right sides plus the hoop terms of
   spherical equilibrium, closed by s_ww = -p - k q. On the axis the removable singularity's limit
   (psi_bar(0) = 0: sin 2psi_bar cot theta -> 2 psi_bar'(0), (k C - 1) cot theta -> 0 for k = 1).
   Returns 0 outside the admissible set, off (0, pi) or at a singular axis point, else 1. */
GF__PRIVATE int gf__rsf_f_cone(const gf__rsf_phys *c, gf_real theta, gf_real psi_bar,
                               gf_real gamma, gf_real *dpsi_bar, gf_real *dgamma) {
    gf_real sp = GF_SIN(psi_bar), cp = GF_COS(psi_bar);
    gf_real C = cp * cp - sp * sp, S = GF_R(2.0) * sp * cp, s = c->sphi, k = c->hoop_k;
    gf_real den = s + C, ct, st, cot, kc, Sc;
    if (!(gamma > GF_R(0.0)) || !(den > GF_R(0.0))) return 0;
    if (theta == GF_R(0.0)) {
        if (psi_bar != GF_R(0.0) || k < GF_R(0.0)) return 0;
        *dpsi_bar = (gamma * (c->csc - GF_R(5.0)) + GF_R(1.0)) / (GF_R(4.0) * gamma);
        *dgamma = GF_R(0.0);
        return 1;
    }
    if (!(theta > GF_R(0.0)) || !(theta < GF_PI)) return 0;
    ct = GF_COS(theta);
    st = GF_SIN(theta);
    cot = ct / st;
    Sc = S * cot;
    /* (k C - 1) cot theta without cancellation: -2 sin^2 psi_bar (k = 1), -2 cos^2 (k = -1) */
    kc = GF_R(-2.0) * (k > GF_R(0.0) ? sp * sp : cp * cp) * cot;
    *dgamma = (gamma * ((GF_R(1.0) - k * s) * S + s * kc) + s * (S * ct + C * st)) / den;
    *dpsi_bar = (gamma * (c->csc - GF_R(3.0) * C - k * (GF_R(1.0) + s * C) - GF_R(4.0) * s -
                          (GF_R(1.0) + k * s) * Sc) +
                 ct + s * (C * ct - S * st)) /
                (GF_R(2.0) * gamma * den);
    return GF_ISFINITE(*dpsi_bar) && GF_ISFINITE(*dgamma);
}

/* (4.51), (4.52). Returns 0 outside the admissible set (gamma <= 0 or sin phi + cos 2 psi_bar
   <= 0, where q would be negative or the theta-equation singular), else 1. */
GF__PRIVATE int gf__rsf_f_plane(const gf__rsf_phys *c, gf_real theta, gf_real psi_bar,
                                gf_real gamma, gf_real *dpsi_bar, gf_real *dgamma) {
    gf_real c2 = GF_COS(GF_R(2.0) * psi_bar), s2 = GF_SIN(GF_R(2.0) * psi_bar);
    gf_real ct = GF_COS(theta), st = GF_SIN(theta);
    gf_real den = c->sphi + c2;
    gf_real cos2t = c2 * ct - s2 * st; /* cos(2 psi_bar + theta) */
    gf_real sin2t = s2 * ct + c2 * st; /* sin(2 psi_bar + theta) */
    if (!(gamma > GF_R(0.0)) || !(den > GF_R(0.0))) return 0;
    *dpsi_bar = ((c->csc - GF_R(2.0) * c2 - GF_R(3.0) * c->sphi) * gamma + ct + c->sphi * cos2t) /
                (GF_R(2.0) * den * gamma);                   /* (4.51) */
    *dgamma = (s2 * gamma + c->sphi * sin2t) / den;          /* (4.52) */
    return GF_ISFINITE(*dpsi_bar) && GF_ISFINITE(*dgamma);
}

/* The right sides of the field's geometry. */
GF__PRIVATE int gf__rsf_f(const gf__rsf_phys *c, gf_real theta, gf_real psi_bar, gf_real gamma,
                          gf_real *dpsi_bar, gf_real *dgamma) {
    return c->cone ? gf__rsf_f_cone(c, theta, psi_bar, gamma, dpsi_bar, dgamma)
                   : gf__rsf_f_plane(c, theta, psi_bar, gamma, dpsi_bar, dgamma);
}

GFDEF gf_status gf_rsf_rhs(const gf_rsf_params *par, gf_real theta, gf_real psi_bar,
                           gf_real gamma, gf_real *dpsi_bar, gf_real *dgamma) {
    gf__rsf_phys c;
    gf_real d1 = GF_R(0.0), d2 = GF_R(0.0);
    gf_status st = GF_EDOMAIN;
    if (dpsi_bar) *dpsi_bar = GF_R(0.0);
    if (dgamma) *dgamma = GF_R(0.0);
    if (!par || !dpsi_bar || !dgamma || !GF_ISFINITE(theta) || !GF_ISFINITE(psi_bar) ||
        !GF_ISFINITE(gamma) || !GF_ISFINITE(par->phi) || !(par->phi > GF_R(0.0)) ||
        !(par->phi < GF_PI / GF_R(2.0)) ||
        (par->geometry != GF_GEOMETRY_PLANE && par->geometry != GF_GEOMETRY_AXISYMMETRIC) ||
        (par->hoop != GF_RSF_HOOP_MAJOR && par->hoop != GF_RSF_HOOP_MINOR))
        return GF_EINVAL;
    c.phi = par->phi;
    c.sphi = GF_SIN(par->phi);
    c.csc = GF_R(1.0) / c.sphi;
    c.theta_w = par->theta_w;
    c.psi_bar_w = GF_R(0.0);
    c.cone = par->geometry == GF_GEOMETRY_AXISYMMETRIC;
    c.hoop_k = par->hoop == GF_RSF_HOOP_MINOR ? GF_R(-1.0) : GF_R(1.0);
    if (gf__rsf_f(&c, theta, psi_bar, gamma, &d1, &d2)) {
        *dpsi_bar = d1;
        *dgamma = d2;
        st = GF_OK;
    }
    return st;
}

/* Knot storage of one integration (NULL = do not store). */
GF__PRIVATE void gf__rsf_store(gf_rsf *s, int k, gf_real t, const gf_real *y, const gf_real *dy) {
    if (!s) return;
    s->theta[k] = t;
    s->psi_bar[k] = y[0];
    s->gamma[k] = y[1];
    s->dpsi_bar[k] = dy[0];
    s->dgamma[k] = dy[1];
    s->nknots = k + 1;
}

/* Classical RK4 with nm->steps equal steps on [0, theta_w] from (psi_bar, gamma) = (0, gamma0).
   GF_EDOMAIN when a stage leaves the admissible set. */
GF__PRIVATE gf_status gf__rsf_rk4(const gf__rsf_phys *c, const gf__rsf_num *nm, gf_real gamma0,
                                  gf_rsf *s, gf_real *yend) {
    gf_real y[2], yt[2], k1[2], k2[2], k3[2], k4[2];
    int i, n = nm->steps;
    y[0] = GF_R(0.0);
    y[1] = gamma0;
    if (!gf__rsf_f(c, GF_R(0.0), y[0], y[1], &k1[0], &k1[1])) return GF_EDOMAIN;
    gf__rsf_store(s, 0, GF_R(0.0), y, k1);
    for (i = 0; i < n; ++i) {
        gf_real t0 = c->theta_w * (gf_real)i / (gf_real)n;
        gf_real t1 = (i + 1 == n) ? c->theta_w : c->theta_w * (gf_real)(i + 1) / (gf_real)n;
        gf_real h = t1 - t0, hh = GF_R(0.5) * h;
        yt[0] = y[0] + hh * k1[0];
        yt[1] = y[1] + hh * k1[1];
        if (!gf__rsf_f(c, t0 + hh, yt[0], yt[1], &k2[0], &k2[1])) return GF_EDOMAIN;
        yt[0] = y[0] + hh * k2[0];
        yt[1] = y[1] + hh * k2[1];
        if (!gf__rsf_f(c, t0 + hh, yt[0], yt[1], &k3[0], &k3[1])) return GF_EDOMAIN;
        yt[0] = y[0] + h * k3[0];
        yt[1] = y[1] + h * k3[1];
        if (!gf__rsf_f(c, t1, yt[0], yt[1], &k4[0], &k4[1])) return GF_EDOMAIN;
        y[0] += h / GF_R(6.0) * (k1[0] + GF_R(2.0) * (k2[0] + k3[0]) + k4[0]);
        y[1] += h / GF_R(6.0) * (k1[1] + GF_R(2.0) * (k2[1] + k3[1]) + k4[1]);
        /* the slope at the new knot: dense output now, first stage of the next step */
        if (!gf__rsf_f(c, t1, y[0], y[1], &k1[0], &k1[1])) return GF_EDOMAIN;
        gf__rsf_store(s, i + 1, t1, y, k1);
    }
    yend[0] = y[0];
    yend[1] = y[1];
    return GF_OK;
}

/* Dormand-Prince 5(4) (Hairer, Norsett, Wanner, Solving ODEs I, table 5.2), FSAL, local
   extrapolation, standard step control. When storing knots (s != NULL) the step is also limited
   so that the cubic Hermite dense output meets rtol/atol. A stage outside the admissible set rejects the step
   (the true solution may still be admissible); a step below 1000 eps theta_w means the solution
   runs into the singular set: GF_EDOMAIN. More than nm->steps accepted steps: GF_ENOCONV. */
GF__PRIVATE gf_status gf__rsf_dopri5(const gf__rsf_phys *c, const gf__rsf_num *nm,
                                     gf_real gamma0, gf_rsf *s, gf_real *yend) {
    const gf_real a21 = GF_R(1.0) / GF_R(5.0);
    const gf_real a31 = GF_R(3.0) / GF_R(40.0), a32 = GF_R(9.0) / GF_R(40.0);
    const gf_real a41 = GF_R(44.0) / GF_R(45.0), a42 = GF_R(-56.0) / GF_R(15.0),
                         a43 = GF_R(32.0) / GF_R(9.0);
    const gf_real a51 = GF_R(19372.0) / GF_R(6561.0), a52 = GF_R(-25360.0) / GF_R(2187.0),
                         a53 = GF_R(64448.0) / GF_R(6561.0), a54 = GF_R(-212.0) / GF_R(729.0);
    const gf_real a61 = GF_R(9017.0) / GF_R(3168.0), a62 = GF_R(-355.0) / GF_R(33.0),
                         a63 = GF_R(46732.0) / GF_R(5247.0), a64 = GF_R(49.0) / GF_R(176.0),
                         a65 = GF_R(-5103.0) / GF_R(18656.0);
    const gf_real b1 = GF_R(35.0) / GF_R(384.0), b3 = GF_R(500.0) / GF_R(1113.0),
                         b4 = GF_R(125.0) / GF_R(192.0), b5 = GF_R(-2187.0) / GF_R(6784.0),
                         b6 = GF_R(11.0) / GF_R(84.0);
    const gf_real e1 = GF_R(71.0) / GF_R(57600.0), e3 = GF_R(-71.0) / GF_R(16695.0),
                         e4 = GF_R(71.0) / GF_R(1920.0), e5 = GF_R(-17253.0) / GF_R(339200.0),
                         e6 = GF_R(22.0) / GF_R(525.0), e7 = GF_R(-1.0) / GF_R(40.0);
    /* quartic term of the continuous extension (Hairer's contd5): dense = Hermite + s^2(1-s)^2 r5 */
    const gf_real d1 = GF_R(-12715105075.0) / GF_R(11282082432.0),
                  d3 = GF_R(87487479700.0) / GF_R(32700410799.0),
                  d4 = GF_R(-10690763975.0) / GF_R(1880347072.0),
                  d5 = GF_R(701980252875.0) / GF_R(199316789632.0),
                  d6 = GF_R(-1453857185.0) / GF_R(822651844.0),
                  d7 = GF_R(69997945.0) / GF_R(29380423.0);
    gf_real y[2], yt[2], yn[2], k1[2], k2[2], k3[2], k4[2], k5[2], k6[2], k7[2];
    gf_real t = GF_R(0.0), tw = c->theta_w, h, hmin = GF_R(1000.0) * GF_REAL_EPSILON * tw;
    gf_real facmax = GF_R(5.0);
    int accepted = 0, tries = 0, i, last, dense = s != NULL;
    y[0] = GF_R(0.0);
    y[1] = gamma0;
    if (!gf__rsf_f(c, t, y[0], y[1], &k1[0], &k1[1])) return GF_EDOMAIN;
    gf__rsf_store(s, 0, t, y, k1);
    h = nm->max_step < tw / GF_R(64.0) ? nm->max_step : tw / GF_R(64.0);
    while (t < tw) {
        gf_real err = GF_R(0.0), errd = GF_R(0.0), fac, facd;
        int ok = 1;
        if (++tries > 8 * nm->steps + 100) return GF_ENOCONV;
        last = 0;
        if (t + GF_R(1.0001) * h >= tw) {
            h = tw - t;
            last = 1;
        }
        for (i = 0; i < 2; ++i) yt[i] = y[i] + h * a21 * k1[i];
        ok = ok && gf__rsf_f(c, t + h / GF_R(5.0), yt[0], yt[1], &k2[0], &k2[1]);
        if (ok) {
            for (i = 0; i < 2; ++i) yt[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
            ok = gf__rsf_f(c, t + GF_R(0.3) * h, yt[0], yt[1], &k3[0], &k3[1]);
        }
        if (ok) {
            for (i = 0; i < 2; ++i) yt[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
            ok = gf__rsf_f(c, t + GF_R(0.8) * h, yt[0], yt[1], &k4[0], &k4[1]);
        }
        if (ok) {
            for (i = 0; i < 2; ++i)
                yt[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
            ok = gf__rsf_f(c, t + h * (GF_R(8.0) / GF_R(9.0)), yt[0], yt[1], &k5[0], &k5[1]);
        }
        if (ok) {
            for (i = 0; i < 2; ++i)
                yt[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] +
                                    a65 * k5[i]);
            ok = gf__rsf_f(c, t + h, yt[0], yt[1], &k6[0], &k6[1]);
        }
        if (ok) {
            for (i = 0; i < 2; ++i)
                yn[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
            ok = gf__rsf_f(c, last ? tw : t + h, yn[0], yn[1], &k7[0], &k7[1]);
        }
        if (!ok) { /* a stage left the admissible set: shorter step */
            h *= GF_R(0.25);
            facmax = GF_R(1.0);
            if (h < hmin) return GF_EDOMAIN;
            continue;
        }
        for (i = 0; i < 2; ++i) {
            gf_real ei = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] +
                              e7 * k7[i]);
            gf_real ay = GF_FABS(y[i]) > GF_FABS(yn[i]) ? GF_FABS(y[i]) : GF_FABS(yn[i]);
            gf_real sc = nm->atol + nm->rtol * ay;
            /* the cubic Hermite dense output misses the quartic term, largest (1/16 r5) at
               mid-step: control it with the same tolerances, so eval meets rtol/atol */
            gf_real ed = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] +
                              d7 * k7[i]) / GF_R(16.0);
            err += (ei / sc) * (ei / sc);
            errd += (ed / sc) * (ed / sc);
        }
        err = GF_SQRT(GF_R(0.5) * err);
        errd = dense ? GF_SQRT(GF_R(0.5) * errd) : GF_R(0.0);
        fac = err > GF_R(1e-30) ? GF_R(0.9) * GF_POW(err, GF_R(-0.2)) : facmax;
        facd = errd > GF_R(1e-30) ? GF_R(0.9) * GF_POW(errd, GF_R(-0.25)) : facmax;
        if (facd < fac) fac = facd;
        if (fac > facmax) fac = facmax;
        if (fac < GF_R(0.2)) fac = GF_R(0.2);
        if (err <= GF_R(1.0) && errd <= GF_R(1.0)) {
            t = last ? tw : t + h;
            y[0] = yn[0];
            y[1] = yn[1];
            k1[0] = k7[0];
            k1[1] = k7[1];
            if (++accepted > nm->steps) return GF_ENOCONV;
            gf__rsf_store(s, accepted, t, y, k1);
            facmax = GF_R(5.0);
        } else {
            facmax = GF_R(1.0);
        }
        h *= fac;
        if (h > nm->max_step) h = nm->max_step;
        if (t < tw && h < hmin) return GF_EDOMAIN;
    }
    yend[0] = y[0];
    yend[1] = y[1];
    return GF_OK;
}

GF__PRIVATE gf_status gf__rsf_integrate(const gf__rsf_phys *c, const gf__rsf_num *nm,
                                        gf_real gamma0, gf_rsf *s, gf_real *yend) {
    gf_status st = nm->method == GF_RSF_RK4 ? gf__rsf_rk4(c, nm, gamma0, s, yend)
                                            : gf__rsf_dopri5(c, nm, gamma0, s, yend);
    if (st == GF_OK && (!GF_ISFINITE(yend[0]) || !GF_ISFINITE(yend[1]))) st = GF_ENONFINITE;
    return st;
}

/* The shooting residual F(gamma0) = psi_bar(theta_w) - psi_bar_w; GF_OK when it has a value. */
GF__PRIVATE gf_status gf__rsf_residual(const gf__rsf_phys *c, const gf__rsf_num *nm,
                                       gf_real gamma0, int *count, gf_real *F) {
    gf_real yend[2] = {GF_R(0.0), GF_R(0.0)};
    gf_status st = gf__rsf_integrate(c, nm, gamma0, NULL, yend);
    ++*count;
    *F = yend[0] - c->psi_bar_w;
    return st;
}

/* The bracketing scan: log-spaced gamma(0) upward from scan_gamma_min, the first sign change
   between two neighbouring admissible integrations; an integration without a value (left the
   admissible set, step limit) separates neighbours. Returns 1 with the bracket, else 0
   (*step_limited counts the integrations that hit the step limit). */
GF__PRIVATE int gf__rsf_scan(const gf__rsf_phys *c, const gf__rsf_num *nm, gf_rsf *rsf,
                             gf_real *ga, gf_real *fa, gf_real *gb, gf_real *fb,
                             int *step_limited) {
    gf_real ratio = GF_LOG(nm->scan_gamma_max / nm->scan_gamma_min);
    gf_real gp = GF_R(0.0), fp = GF_R(0.0);
    int k, have_prev = 0;
    for (k = 0; k < nm->scan_points; ++k) {
        gf_real g = nm->scan_gamma_min *
                    GF_EXP(ratio * (gf_real)k / (gf_real)(nm->scan_points - 1));
        gf_real F;
        gf_status st = gf__rsf_residual(c, nm, g, &rsf->integrations, &F);
        if (st != GF_OK) {
            have_prev = 0; /* no value: a bracket must not straddle it */
            *step_limited += st == GF_ENOCONV;
            continue;
        }
        if (have_prev && (fp > GF_R(0.0)) != (F > GF_R(0.0))) {
            *ga = gp;
            *fa = fp;
            *gb = g;
            *fb = F;
            return 1;
        }
        gp = g;
        fp = F;
        have_prev = 1;
    }
    return 0;
}

/* Fallback when the scan finds no sign change: a root may hide between a scan point without a
   value and its admissible neighbour (e.g. phi_w near phi, where psi_bar_w is near the singular
   pi/4 + phi/2 and F rises steeply from the edge of the admissible set). Walk the scan points
   upward again and bisect each such edge for an admissible gamma(0) whose residual has the sign
   opposite to the admissible neighbour's. Returns 1 with a bracket, else 0. */
GF__PRIVATE int gf__rsf_scan_edges(const gf__rsf_phys *c, const gf__rsf_num *nm, gf_rsf *rsf,
                                   gf_real *ga, gf_real *fa, gf_real *gb, gf_real *fb) {
    gf_real ratio = GF_LOG(nm->scan_gamma_max / nm->scan_gamma_min);
    gf_real gp = GF_R(0.0), fp = GF_R(0.0);
    int k, prev_ok = -1; /* -1: no previous point, 0: previous without value, 1: with value */
    /* the bisections of all edges together spend at most scan_points integrations (one more
       scan's worth): at tiny theta_w and phi (1e-30) rounding makes the admissible set flip at
       dozens of scan points and 60 bisections per edge cost 3549 integrations (fuzz_rsf) */
    int budget = nm->scan_points;
    for (k = 0; k < nm->scan_points; ++k) {
        gf_real g = nm->scan_gamma_min *
                    GF_EXP(ratio * (gf_real)k / (gf_real)(nm->scan_points - 1));
        gf_real F = GF_R(0.0);
        int ok = gf__rsf_residual(c, nm, g, &rsf->integrations, &F) == GF_OK;
        if (prev_ok >= 0 && ok != prev_ok) {
            /* an edge: bad end `lo` (no value), good end `hi` with residual fh */
            gf_real lo = ok ? gp : g, hi = ok ? g : gp, fh = ok ? F : fp;
            int it;
            for (it = 0; it < 60 && budget > 0; ++it, --budget) {
                gf_real mid = GF_R(0.5) * (lo + hi), fm = GF_R(0.0);
                if (!(GF_FABS(hi - lo) > GF_R(4.0) * GF_REAL_EPSILON * GF_FABS(hi))) break;
                if (gf__rsf_residual(c, nm, mid, &rsf->integrations, &fm) != GF_OK) {
                    lo = mid;
                } else if ((fm > GF_R(0.0)) != (fh > GF_R(0.0))) {
                    *ga = mid;
                    *fa = fm;
                    *gb = hi;
                    *fb = fh;
                    return 1;
                } else {
                    hi = mid;
                    fh = fm;
                }
            }
        }
        gp = g;
        fp = F;
        prev_ok = ok;
    }
    return 0;
}

/* The chosen integrator confirms a bracket found by a coarse scan: both ends have a value and
   their residuals (stored in *fa, *fb) differ in sign. */
GF__PRIVATE int gf__rsf_confirm(const gf__rsf_phys *c, const gf__rsf_num *nm, gf_rsf *rsf,
                                gf_real ga, gf_real *fa, gf_real gb, gf_real *fb) {
    return gf__rsf_residual(c, nm, ga, &rsf->integrations, fa) == GF_OK &&
           gf__rsf_residual(c, nm, gb, &rsf->integrations, fb) == GF_OK &&
           (*fa > GF_R(0.0)) != (*fb > GF_R(0.0));
}

/* The bracket of the plane field's root. The scan first runs with a coarse RK4 (32
   steps, cheap: most scan integrations end in the inadmissible set, where an adaptive method
   crawls); its bracket is accepted only if the chosen integrator confirms the sign change at
   both ends, otherwise the scan is repeated with the chosen integrator, and if that finds none,
   the edges of the admissible set between scan points are searched (gf__rsf_scan_edges). */
GF__PRIVATE gf_status gf__rsf_bracket_plane(const gf__rsf_phys *c, const gf__rsf_num *nm,
                                            gf_rsf *rsf, gf_real *ga, gf_real *fa, gf_real *gb,
                                            gf_real *fb) {
    int found = 0, step_limited = 0;
    if (!(nm->method == GF_RSF_RK4 && nm->steps <= 32)) {
        gf__rsf_num coarse = *nm;
        int unused = 0;
        coarse.method = GF_RSF_RK4;
        coarse.steps = 32;
        if (gf__rsf_scan(c, &coarse, rsf, ga, fa, gb, fb, &unused))
            found = gf__rsf_confirm(c, nm, rsf, *ga, fa, *gb, fb);
    }
    if (!found) found = gf__rsf_scan(c, nm, rsf, ga, fa, gb, fb, &step_limited);
    if (!found && !step_limited) found = gf__rsf_scan_edges(c, nm, rsf, ga, fa, gb, fb);
    if (!found && step_limited) {
        gf__why(rsf->why,
                "no bracket; %d scan integrations hit cfg.steps = %d accepted steps (raise "
                "steps or loosen rtol)",
                step_limited, nm->steps);
        return GF_ENOCONV;
    }
    if (!found) {
        gf__why(rsf->why,
                "no sign change of psi_bar(theta_w) - psi_bar_w for gamma(0) in [%g, %g] "
                "(%d points)",
                (double)nm->scan_gamma_min, (double)nm->scan_gamma_max, nm->scan_points);
        return GF_ENOSOLUTION;
    }
    return GF_OK;
}

/* The cone's root (docs/conical.md): the LARGEST gamma(0) with F = 0. Near the mass-flow limit
   a smaller second root appears and merges with it at the limit, so the scan walks downward and
   takes the first sign change from the top; where two roots hide between scan points, the
   discrete local maxima of F are refined (a positive maximum brackets the root above it). */
#define GF__RSF_MAXIMA 8
typedef struct gf__rsf_down {
    int maxima[GF__RSF_MAXIMA]; /* scan indices of discrete local maxima of F, from the top */
    int nmax;
    int kbest;                  /* scan index of the largest F (-1: no value anywhere) */
    gf_real fbest;
    int step_limited;           /* integrations that hit the step limit */
} gf__rsf_down;

/* gamma(0) of scan point k (log-spaced on [scan_gamma_min, scan_gamma_max]). */
GF__PRIVATE gf_real gf__rsf_scan_g(const gf__rsf_num *nm, int k) {
    gf_real ratio = GF_LOG(nm->scan_gamma_max / nm->scan_gamma_min);
    return nm->scan_gamma_min * GF_EXP(ratio * (gf_real)k / (gf_real)(nm->scan_points - 1));
}

/* The downward scan: returns 1 with the bracket of the first sign change from the top between
   neighbours with values (unless `full`, which scans everything), else 0; records the maxima. */
GF__PRIVATE int gf__rsf_scan_down(const gf__rsf_phys *c, const gf__rsf_num *nm, gf_rsf *rsf,
                                  int full, gf_real *ga, gf_real *fa, gf_real *gb, gf_real *fb,
                                  gf__rsf_down *dn) {
    gf_real f1 = GF_R(0.0), f2 = GF_R(0.0); /* F at k+1 and k+2 when they have values */
    int k, have = 0;                        /* consecutive points with values above k */
    dn->nmax = 0;
    dn->kbest = -1;
    dn->fbest = GF_R(0.0);
    dn->step_limited = 0;
    for (k = nm->scan_points - 1; k >= 0; --k) {
        gf_real g = gf__rsf_scan_g(nm, k), F = GF_R(0.0);
        gf_status st = gf__rsf_residual(c, nm, g, &rsf->integrations, &F);
        if (st != GF_OK) {
            have = 0; /* no value: neither a bracket nor a maximum straddles it */
            dn->step_limited += st == GF_ENOCONV;
            continue;
        }
        if (dn->kbest < 0 || F > dn->fbest) {
            dn->kbest = k;
            dn->fbest = F;
        }
        if (!full && have >= 1 && (f1 > GF_R(0.0)) != (F > GF_R(0.0))) {
            *ga = g;
            *fa = F;
            *gb = gf__rsf_scan_g(nm, k + 1);
            *fb = f1;
            return 1;
        }
        if (have >= 2 && f1 > F && f1 >= f2 && dn->nmax < GF__RSF_MAXIMA)
            dn->maxima[dn->nmax++] = k + 1;
        f2 = f1;
        f1 = F;
        if (have < 2) ++have;
    }
    return 0;
}

/* Golden-section search for the maximum of F on [lo, hi] (in ln gamma(0), to 1e-9): an
   integration without a value counts as -infinity. Returns 0 if no point had a value. */
GF__PRIVATE int gf__rsf_golden_max(const gf__rsf_phys *c, const gf__rsf_num *nm, gf_rsf *rsf,
                                   gf_real lo, gf_real hi, gf_real *gmax, gf_real *fmax) {
    const gf_real r = GF_R(0.6180339887498949);
    gf_real a = GF_LOG(lo), b = GF_LOG(hi), u1, u2, f1 = GF_R(0.0), f2 = GF_R(0.0);
    int ok1, ok2, it, any = 0;
    u1 = b - r * (b - a);
    u2 = a + r * (b - a);
    ok1 = gf__rsf_residual(c, nm, GF_EXP(u1), &rsf->integrations, &f1) == GF_OK;
    ok2 = gf__rsf_residual(c, nm, GF_EXP(u2), &rsf->integrations, &f2) == GF_OK;
    for (it = 0; it < 60 && b - a > GF_R(1e-9); ++it) {
        if (ok1 && (!ok2 || f1 >= f2)) { /* the maximum lies in [a, u2] */
            b = u2;
            u2 = u1;
            f2 = f1;
            ok2 = ok1;
            u1 = b - r * (b - a);
            ok1 = gf__rsf_residual(c, nm, GF_EXP(u1), &rsf->integrations, &f1) == GF_OK;
        } else {
            a = u1;
            u1 = u2;
            f1 = f2;
            ok1 = ok2;
            u2 = a + r * (b - a);
            ok2 = gf__rsf_residual(c, nm, GF_EXP(u2), &rsf->integrations, &f2) == GF_OK;
        }
        if (ok1 && (!any || f1 > *fmax)) {
            *gmax = GF_EXP(u1);
            *fmax = f1;
            any = 1;
        }
        if (ok2 && (!any || f2 > *fmax)) {
            *gmax = GF_EXP(u2);
            *fmax = f2;
            any = 1;
        }
    }
    return any;
}

/* The refined local maxima of a downward scan, from the top: the first positive one whose upper
   scan neighbour is negative gives the bracket (returns 1; `all` refines every maximum and
   returns 0); *best is the largest F seen, at *gbest. */
GF__PRIVATE int gf__rsf_fold_search(const gf__rsf_phys *c, const gf__rsf_num *nm, gf_rsf *rsf,
                                    const gf__rsf_down *dn, int all, gf_real *ga, gf_real *fa,
                                    gf_real *gb, gf_real *fb, gf_real *best, gf_real *gbest) {
    int j;
    *best = dn->fbest;
    *gbest = dn->kbest >= 0 ? gf__rsf_scan_g(nm, dn->kbest) : GF_R(0.0);
    for (j = 0; j < dn->nmax; ++j) {
        int kk = dn->maxima[j];
        gf_real gm = GF_R(0.0), fm = GF_R(0.0), gu = gf__rsf_scan_g(nm, kk + 1), fu = GF_R(0.0);
        if (!gf__rsf_golden_max(c, nm, rsf, gf__rsf_scan_g(nm, kk - 1), gu, &gm, &fm)) continue;
        if (fm > *best) {
            *best = fm;
            *gbest = gm;
        }
        if (!all && fm > GF_R(0.0) && gf__rsf_residual(c, nm, gu, &rsf->integrations, &fu) == GF_OK &&
            fu < GF_R(0.0)) {
            *ga = gm;
            *fa = fm;
            *gb = gu;
            *fb = fu;
            return 1;
        }
    }
    return 0;
}

GF__PRIVATE gf_status gf__rsf_bracket_cone(const gf__rsf_phys *c, const gf__rsf_num *nm,
                                           gf_rsf *rsf, gf_real *ga, gf_real *fa, gf_real *gb,
                                           gf_real *fb) {
    gf__rsf_down dn;
    gf_real best = GF_R(0.0), gbest = GF_R(0.0);
    int found = 0;
    dn.kbest = -1;
    dn.step_limited = 0;
    if (!(nm->method == GF_RSF_RK4 && nm->steps <= 32)) { /* coarse first, as in the plane */
        gf__rsf_num coarse = *nm;
        coarse.method = GF_RSF_RK4;
        coarse.steps = 32;
        if (gf__rsf_scan_down(c, &coarse, rsf, 0, ga, fa, gb, fb, &dn))
            found = gf__rsf_confirm(c, nm, rsf, *ga, fa, *gb, fb);
    }
    if (!found) found = gf__rsf_scan_down(c, nm, rsf, 0, ga, fa, gb, fb, &dn);
    if (!found) found = gf__rsf_fold_search(c, nm, rsf, &dn, 0, ga, fa, gb, fb, &best, &gbest);
    if (!found && !dn.step_limited) found = gf__rsf_scan_edges(c, nm, rsf, ga, fa, gb, fb);
    if (found) return GF_OK;
    if (dn.step_limited) {
        gf__why(rsf->why, "no bracket; %d scan integrations hit cfg.steps = %d accepted steps "
                          "(raise steps or loosen rtol)", dn.step_limited, nm->steps);
        return GF_ENOCONV;
    }
    if (dn.kbest < 0)
        gf__why(rsf->why, "no admissible integration for gamma(0) in [%g, %g]",
                (double)nm->scan_gamma_min, (double)nm->scan_gamma_max);
    else if (best < GF_R(0.0))
        gf__why(rsf->why, "no conical field: theta_w beyond the mass-flow limit (max of "
                          "psi_bar(theta_w) - psi_bar_w is %.3g rad < 0)", (double)best);
    else
        gf__why(rsf->why, "no sign change of psi_bar(theta_w) - psi_bar_w (> 0) for gamma(0) "
                          "in [%g, %g]", (double)nm->scan_gamma_min, (double)nm->scan_gamma_max);
    return GF_ENOSOLUTION;
}

/* Brent's zeroin on the bracket [ga, gb] (inverse quadratic / secant steps kept inside the
   bracket, bisection fallback); *slope = dF/dgamma(0) at the root for the polish of init. */
GF__PRIVATE gf_status gf__rsf_brent(const gf__rsf_phys *c, const gf__rsf_num *nm, gf_rsf *rsf,
                                    gf_real ga, gf_real fa, gf_real gb, gf_real fb,
                                    gf_real *root, gf_real *slope) {
    gf_real gc, fc, d, e;
    int iter;
    /* Brent: b is the best estimate, [b, c] brackets the root, a the previous b. */
    gc = ga;
    fc = fa;
    d = e = gb - ga;
    for (iter = 0; iter < nm->max_shoot_iter; ++iter) {
        gf_real tol1, xm, gnew, fnew = GF_R(0.0);
        if ((fb > GF_R(0.0)) == (fc > GF_R(0.0))) {
            gc = ga;
            fc = fa;
            d = e = gb - ga;
        }
        if (GF_FABS(fc) < GF_FABS(fb)) {
            ga = gb; gb = gc; gc = ga;
            fa = fb; fb = fc; fc = fa;
        }
        tol1 = GF_R(2.0) * GF_REAL_EPSILON * GF_FABS(gb);
        xm = GF_R(0.5) * (gc - gb);
        if (GF_FABS(fb) <= nm->shoot_tol || fb == GF_R(0.0) || GF_FABS(xm) <= tol1) break;
        if (GF_FABS(e) >= tol1 && GF_FABS(fa) > GF_FABS(fb)) {
            gf_real p, q, r, sr = fb / fa;
            if (ga == gc) { /* secant */
                p = GF_R(2.0) * xm * sr;
                q = GF_R(1.0) - sr;
            } else { /* inverse quadratic interpolation */
                q = fa / fc;
                r = fb / fc;
                p = sr * (GF_R(2.0) * xm * q * (q - r) - (gb - ga) * (r - GF_R(1.0)));
                q = (q - GF_R(1.0)) * (r - GF_R(1.0)) * (sr - GF_R(1.0));
            }
            if (p > GF_R(0.0)) q = -q;
            p = GF_FABS(p);
            {
                gf_real m1 = GF_R(3.0) * xm * q - GF_FABS(tol1 * q), m2 = GF_FABS(e * q);
                if (GF_R(2.0) * p < (m1 < m2 ? m1 : m2)) {
                    e = d;
                    d = p / q;
                } else {
                    d = xm;
                    e = d;
                }
            }
        } else {
            d = xm;
            e = d;
        }
        ga = gb;
        fa = fb;
        gnew = gb + (GF_FABS(d) > tol1 ? d : (xm > GF_R(0.0) ? tol1 : -tol1));
        if (gf__rsf_residual(c, nm, gnew, &rsf->integrations, &fnew) != GF_OK) {
            /* no value inside the bracket: fall back to its midpoint */
            gnew = gb + xm;
            d = e = xm;
            if (gf__rsf_residual(c, nm, gnew, &rsf->integrations, &fnew) != GF_OK) {
                gf__why(rsf->why, "integration left the admissible set inside the bracket "
                                  "at gamma(0) = %.17g",
                        (double)gnew);
                return GF_ENOCONV;
            }
        }
        gb = gnew;
        fb = fnew;
        rsf->shoot_iterations = iter + 1;
    }
    if (iter >= nm->max_shoot_iter) {
        gf__why(rsf->why, "shooting: %d iterations, |residual| = %g > shoot_tol = %g",
                nm->max_shoot_iter, (double)GF_FABS(fb), (double)nm->shoot_tol);
        return GF_ENOCONV;
    }
    {
        /* The bracket collapsed to rounding: accept only a residual near rounding level; a
           larger one is a jump of F (changed step sequence), not a root. */
        gf_real lim = GF_R(100.0) * nm->shoot_tol;
        if (lim < GF_R(1000.0) * GF_REAL_EPSILON) lim = GF_R(1000.0) * GF_REAL_EPSILON;
        if (GF_FABS(fb) > lim) {
            gf__why(rsf->why, "shooting: bracket collapsed at gamma(0) = %.17g with residual %g",
                    (double)gb, (double)fb);
            return GF_ENOCONV;
        }
    }
    *root = gb;
    {
        /* dF/dgamma(0) by a forward difference, for the polishing secant steps in init */
        gf_real dg = GF_SQRT(GF_REAL_EPSILON) * gb, F2 = GF_R(0.0);
        *slope = GF_R(0.0);
        if (gf__rsf_residual(c, nm, gb + dg, &rsf->integrations, &F2) == GF_OK)
            *slope = (F2 - fb) / dg;
    }
    return GF_OK;
}

/* Shooting on gamma(0): the bracket of the geometry's root, then Brent. */
GF__PRIVATE gf_status gf__rsf_shoot(const gf__rsf_phys *c, const gf__rsf_num *nm, gf_rsf *rsf,
                                    gf_real *root, gf_real *slope) {
    gf_real ga = GF_R(0.0), fa = GF_R(0.0), gb = GF_R(0.0), fb = GF_R(0.0);
    gf_status st = c->cone ? gf__rsf_bracket_cone(c, nm, rsf, &ga, &fa, &gb, &fb)
                           : gf__rsf_bracket_plane(c, nm, rsf, &ga, &fa, &gb, &fb);
    if (st == GF_ENOSOLUTION && nm->scan_below > GF_R(0.0)) { /* a narrow hopper: below the scan */
        gf__rsf_num low = *nm;
        char first[GF_WHY_SIZE];
        memcpy(first, rsf->why, sizeof first);
        low.scan_gamma_min = nm->scan_below;
        low.scan_gamma_max = nm->scan_gamma_min;
        st = c->cone ? gf__rsf_bracket_cone(c, &low, rsf, &ga, &fa, &gb, &fb)
                     : gf__rsf_bracket_plane(c, &low, rsf, &ga, &fa, &gb, &fb);
        if (st == GF_ENOSOLUTION) memcpy(rsf->why, first, sizeof first); /* the default range's why */
    }
    if (st != GF_OK) return st;
    return gf__rsf_brent(c, nm, rsf, ga, fa, gb, fb, root, slope);
}

GFDEF gf_rsf_params gf_rsf_params_defaults(void) {
    gf_rsf_params p;
    p.theta_w = gf_rad(GF_R(23.0));
    p.phi = gf_rad(GF_R(30.0));
    p.phi_w = gf_rad(GF_R(11.5));
    p.geometry = GF_GEOMETRY_PLANE;
    p.hoop = GF_RSF_HOOP_MAJOR;
    return p;
}

GFDEF gf_status gf_rsf_margin(const gf_rsf_params *par, const gf_rsf_config *cfg, gf_real *margin,
                              gf_real *gamma0_at_max, char *why) {
    gf__rsf_phys c;
    gf__rsf_num nm;
    gf__rsf_down dn;
    gf_rsf scratch; /* counts the integrations; its knot arrays stay unused */
    gf_real g0 = GF_R(0.0), f0 = GF_R(0.0), best = GF_R(0.0), gbest = GF_R(0.0);
    gf_status st;
    if (why) why[0] = '\0';
    if (!margin) {
        gf__why(why, "margin is NULL");
        return GF_EINVAL;
    }
    st = gf__rsf_params_check(par, &c, why);
    if (st == GF_OK) st = gf__rsf_config_resolve(cfg, c.theta_w, &nm, why);
    if (st != GF_OK) return st;
    memset(&scratch, 0, sizeof scratch);
    gf__rsf_scan_down(&c, &nm, &scratch, 1, &g0, &f0, &g0, &f0, &dn);
    if (dn.kbest < 0) {
        gf__why(why, "no admissible integration for gamma(0) in [%g, %g]",
                (double)nm.scan_gamma_min, (double)nm.scan_gamma_max);
        return GF_ENOSOLUTION;
    }
    gf__rsf_fold_search(&c, &nm, &scratch, &dn, 1, &g0, &f0, &g0, &f0, &best, &gbest);
    *margin = best;
    if (gamma0_at_max) *gamma0_at_max = gbest;
    return GF_OK;
}

/* Bytes of the five knot arrays plus alignment slack. */
GF__PRIVATE gf_status gf__rsf_bytes(const gf__rsf_num *nm, size_t *bytes) {
    size_t n;
    if (!gf_size_mul((size_t)nm->steps + 1, 5 * sizeof(gf_real), &n) ||
        !gf_size_add(n, sizeof(gf_real), &n))
        return GF_EINVAL;
    *bytes = n;
    return GF_OK;
}

/* Checks par and cfg and sizes the knot arrays: the common start of gf_rsf_create (to size its
   block) and gf__rsf_solve (to check the caller's). */
GF__PRIVATE gf_status gf__rsf_prepare(const gf_rsf_params *par, const gf_rsf_config *cfg,
                                      gf__rsf_phys *c, gf__rsf_num *nm, size_t *bytes,
                                      char *why) {
    gf_status st = gf__rsf_params_check(par, c, why);
    if (st != GF_OK) return st;
    st = gf__rsf_config_resolve(cfg, c->theta_w, nm, why);
    if (st != GF_OK) return st;
    if (gf__rsf_bytes(nm, bytes) != GF_OK) {
        gf__why(why, "cfg.steps = %d: workspace size overflows", nm->steps);
        return GF_EINVAL;
    }
    return GF_OK;
}

GFDEF gf_status gf_rsf_workspace_size(const gf_rsf_params *par, const gf_rsf_config *cfg,
                                      size_t *bytes, char *why) {
    gf__rsf_num nm;
    gf__rsf_phys c;
    if (why) why[0] = '\0';
    if (!bytes) {
        gf__why(why, "bytes is NULL");
        return GF_EINVAL;
    }
    *bytes = 0;
    return gf__rsf_prepare(par, cfg, &c, &nm, bytes, why);
}

/* Clears the results of rsf but keeps its allocator and block (set by gf_rsf_create). */
GF__PRIVATE void gf__rsf_clear(gf_rsf *rsf) {
    gf_allocator a = rsf->alloc_;
    void *mem = rsf->mem_;
    memset(rsf, 0, sizeof *rsf);
    rsf->alloc_ = a;
    rsf->mem_ = mem;
}

/* gf_rsf_init on an rsf whose allocator fields are already set (zero for caller memory). */
GF__PRIVATE gf_status gf__rsf_solve(const gf_rsf_params *par, const gf_rsf_config *cfg,
                                    void *buf, size_t bytes, gf_rsf *rsf) {
    gf__rsf_phys c;
    gf__rsf_num nm;
    gf_status st;
    size_t need, off, cap;
    char *p;
    gf_real yend[2], root = GF_R(0.0), slope = GF_R(0.0);
    int polish;
    if (!rsf) return GF_EINVAL;
    gf__rsf_clear(rsf);
    st = gf__rsf_prepare(par, cfg, &c, &nm, &need, rsf->why);
    if (st != GF_OK) return st;
    if (!buf || bytes < need) {
        gf__why(rsf->why, "workspace of %lu bytes is smaller than the %lu asked for",
                (unsigned long)bytes, (unsigned long)need);
        return GF_ETOOSMALL;
    }
    p = (char *)buf;
    off = (size_t)p % sizeof(gf_real); /* align the knot arrays for gf_real */
    if (off) p += sizeof(gf_real) - off;
    cap = (size_t)nm.steps + 1;
    rsf->theta = (gf_real *)(void *)p;
    rsf->psi_bar = rsf->theta + cap;
    rsf->gamma = rsf->psi_bar + cap;
    rsf->dpsi_bar = rsf->gamma + cap;
    rsf->dgamma = rsf->dpsi_bar + cap;
    rsf->max_knots = (int)cap;
    rsf->par = *par;
    rsf->psi_bar_w = c.psi_bar_w;
    st = gf__rsf_shoot(&c, &nm, rsf, &root, &slope);
    /* The final integration stores the knots. With DOPRI5 its steps also control the dense
       output, so its step sequence (and F) differs slightly from the shooting's: polish with
       up to 4 secant steps of the known slope. */
    for (polish = 0; st == GF_OK && polish < 5; ++polish) {
        gf_real F;
        st = gf__rsf_integrate(&c, &nm, root, rsf, yend);
        ++rsf->integrations;
        if (st != GF_OK) {
            gf__why(rsf->why, "final integration at gamma(0) = %.17g failed (%s)", (double)root,
                    gf_status_name(st));
            break;
        }
        F = yend[0] - c.psi_bar_w;
        if (GF_FABS(F) <= nm.shoot_tol || polish == 4 || !(slope < GF_R(0.0) || slope > GF_R(0.0)))
            break;
        root -= F / slope;
    }
    if (st == GF_OK) {
        gf_real lim = GF_R(100.0) * nm.shoot_tol;
        if (lim < GF_R(1000.0) * GF_REAL_EPSILON) lim = GF_R(1000.0) * GF_REAL_EPSILON;
        if (!(GF_FABS(yend[0] - c.psi_bar_w) <= lim)) {
            gf__why(rsf->why, "final residual %g at gamma(0) = %.17g above %g",
                    (double)(yend[0] - c.psi_bar_w), (double)root, (double)lim);
            st = GF_ENOCONV;
        }
    }
    if (st == GF_OK) {
        rsf->gamma0 = root;
        rsf->gamma_w = yend[1];
        rsf->residual = yend[0] - c.psi_bar_w;
        if (!GF_ISFINITE(rsf->gamma_w) || !GF_ISFINITE(rsf->residual)) st = GF_ENONFINITE;
    }
    if (st == GF_ENOCONV && nm.method == GF_RSF_DOPRI5 && rsf->why[0] == '\0')
        gf__why(rsf->why, "DOPRI5 needs more than cfg.steps = %d accepted steps at rtol %g",
                nm.steps, (double)nm.rtol);
    if (st != GF_OK) {
        char why[GF_WHY_SIZE];
        int integrations = rsf->integrations;
        memcpy(why, rsf->why, sizeof why);
        if (why[0] == '\0') gf__why(why, "radial stress field failed (%s)", gf_status_name(st));
        gf__rsf_clear(rsf);
        memcpy(rsf->why, why, sizeof why);
        rsf->integrations = integrations;
        return st;
    }
    rsf->why[0] = '\0';
    return GF_OK;
}

GFDEF gf_status gf_rsf_init(const gf_rsf_params *par, const gf_rsf_config *cfg, void *buf,
                            size_t bytes, gf_rsf *rsf) {
    if (!rsf) return GF_EINVAL;
    memset(rsf, 0, sizeof *rsf); /* the caller's memory: destroy will not free it */
    return gf__rsf_solve(par, cfg, buf, bytes, rsf);
}

GFDEF gf_status gf_rsf_create(const gf_rsf_params *par, const gf_rsf_config *cfg,
                              const gf_allocator *alloc, gf_rsf *rsf) {
    size_t bytes = 0;
    void *mem;
    gf_status st;
    gf__rsf_num nm;
    gf__rsf_phys c;
    if (!rsf) return GF_EINVAL;
    memset(rsf, 0, sizeof *rsf);
    st = gf__rsf_prepare(par, cfg, &c, &nm, &bytes, rsf->why);
    if (st != GF_OK) return st;
    st = gf__create_buffer(alloc, bytes, rsf->why, &mem);
    if (st != GF_OK) return st;
    if (alloc) rsf->alloc_ = *alloc; /* gf__rsf_solve keeps alloc_ and mem_ (NULL) */
    st = gf__rsf_solve(par, cfg, mem, bytes, rsf);
    return gf__create_adopt(st, alloc, mem, 0, &rsf->mem_, &rsf->alloc_);
}

GFDEF void gf_rsf_destroy(gf_rsf *rsf) {
    if (!rsf) return;
    gf__release_buffer(&rsf->alloc_, &rsf->mem_);
    memset(rsf, 0, sizeof *rsf);
}

/* theta inside [0, theta_w] up to a few ulps (clamped), else 0. */
GF__PRIVATE int gf__rsf_in_range(const gf_rsf *rsf, gf_real *theta) {
    gf_real tw = rsf->par.theta_w, slack = GF_R(64.0) * GF_REAL_EPSILON * tw;
    if (!GF_ISFINITE(*theta) || *theta < -slack || *theta > tw + slack) return 0;
    if (*theta < GF_R(0.0)) *theta = GF_R(0.0);
    if (*theta > tw) *theta = tw;
    return 1;
}

/* Knot interval holding theta (binary search). */
GF__PRIVATE int gf__rsf_interval(const gf_rsf *rsf, gf_real theta) {
    int lo = 0, hi = rsf->nknots - 1;
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (rsf->theta[mid] <= theta) lo = mid;
        else hi = mid;
    }
    return lo;
}

/* Cubic Hermite on knot interval k: values and RHS slopes at both ends. */
GF__PRIVATE void gf__rsf_hermite(const gf_rsf *rsf, int k, gf_real theta, gf_real *psi_bar,
                                 gf_real *gamma) {
    gf_real t0 = rsf->theta[k], h = rsf->theta[k + 1] - t0, s = (theta - t0) / h;
    gf_real u = GF_R(1.0) - s;
    gf_real h00 = (GF_R(1.0) + GF_R(2.0) * s) * u * u, h10 = s * u * u * h;
    gf_real h01 = s * s * (GF_R(3.0) - GF_R(2.0) * s), h11 = -s * s * u * h;
    *psi_bar = h00 * rsf->psi_bar[k] + h10 * rsf->dpsi_bar[k] + h01 * rsf->psi_bar[k + 1] +
               h11 * rsf->dpsi_bar[k + 1];
    *gamma = h00 * rsf->gamma[k] + h10 * rsf->dgamma[k] + h01 * rsf->gamma[k + 1] +
             h11 * rsf->dgamma[k + 1];
}

GFDEF gf_status gf_rsf_eval(const gf_rsf *rsf, gf_real theta, gf_real *psi_bar, gf_real *gamma) {
    gf_real pb, g;
    if (!rsf || rsf->nknots < 2 || !rsf->theta) return GF_EINVAL;
    if (!gf__rsf_in_range(rsf, &theta)) return GF_EDOMAIN;
    gf__rsf_hermite(rsf, gf__rsf_interval(rsf, theta), theta, &pb, &g);
    if (!GF_ISFINITE(pb) || !GF_ISFINITE(g)) return GF_ENONFINITE;
    if (psi_bar) *psi_bar = pb;
    if (gamma) *gamma = g;
    return GF_OK;
}

GFDEF gf_status gf_rsf_polar_stress(const gf_rsf *rsf, gf_real r, gf_real theta, gf_real rho_g,
                                    gf_real *s_rr, gf_real *s_tt, gf_real *s_rt) {
    gf_real pb = GF_R(0.0), g = GF_R(0.0), q, c2, csc;
    gf_status st;
    if (!GF_ISFINITE(r) || r < GF_R(0.0) || !GF_ISFINITE(rho_g) || rho_g < GF_R(0.0))
        return GF_EINVAL;
    st = gf_rsf_eval(rsf, theta, &pb, &g);
    if (st != GF_OK) return st;
    q = r * rho_g * g; /* (4.50) */
    c2 = GF_COS(GF_R(2.0) * pb);
    csc = GF_R(1.0) / GF_SIN(rsf->par.phi);
    if (!GF_ISFINITE(q * (csc + GF_R(1.0)))) return GF_ENONFINITE; /* r rho_g overflows */
    if (s_rr) *s_rr = -q * (csc - c2);                /* (4.47) */
    if (s_tt) *s_tt = -q * (csc + c2);                /* (4.48) */
    if (s_rt) *s_rt = q * GF_SIN(GF_R(2.0) * pb);     /* (4.49) */
    return GF_OK;
}

GFDEF gf_status gf_rsf_hoop_stress(const gf_rsf *rsf, gf_real r, gf_real theta, gf_real rho_g,
                                   gf_real *s_ww) {
    gf_real g = GF_R(0.0), q, k;
    gf_status st;
    if (!GF_ISFINITE(r) || r < GF_R(0.0) || !GF_ISFINITE(rho_g) || rho_g < GF_R(0.0) || !rsf ||
        rsf->par.geometry != GF_GEOMETRY_AXISYMMETRIC)
        return GF_EINVAL;
    st = gf_rsf_eval(rsf, theta, NULL, &g);
    if (st != GF_OK) return st;
    q = r * rho_g * g;
    k = rsf->par.hoop == GF_RSF_HOOP_MINOR ? GF_R(-1.0) : GF_R(1.0);
    if (!GF_ISFINITE(q / GF_SIN(rsf->par.phi) + q)) return GF_ENONFINITE;
    if (s_ww) *s_ww = -(q / GF_SIN(rsf->par.phi) + k * q); /* -p - k q */
    return GF_OK;
}

GFDEF gf_status gf_rsf_point(const gf_rsf *rsf, gf_real r, gf_real theta, gf_real rho_g,
                             gf_real *x, gf_real *y, gf_real *p, gf_real *psi) {
    gf_real pb = GF_R(0.0), g = GF_R(0.0), pp;
    gf_status st;
    if (!GF_ISFINITE(r) || r < GF_R(0.0) || !GF_ISFINITE(rho_g) || rho_g < GF_R(0.0))
        return GF_EINVAL;
    st = gf_rsf_eval(rsf, theta, &pb, &g);
    if (st != GF_OK) return st;
    if (!gf__rsf_in_range(rsf, &theta)) return GF_EDOMAIN;
    pp = r * rho_g * g / GF_SIN(rsf->par.phi);
    if (!GF_ISFINITE(pp)) return GF_ENONFINITE; /* r rho_g overflows */
    /* (4.56) */
    if (x) *x = r * GF_COS(theta);
    if (y) *y = r * GF_SIN(theta);
    if (p) *p = pp;
    if (psi) *psi = pb + theta;
    return GF_OK;
}

/* Integrand of (4.55): d ln r / d theta along a beta-line, cot(psi_bar + pi/4 + phi/2). */
GF__PRIVATE gf_real gf__rsf_beta_slope(const gf_rsf *rsf, gf_real theta) {
    gf_real pb, g, a;
    gf__rsf_hermite(rsf, gf__rsf_interval(rsf, theta), theta, &pb, &g);
    a = pb + GF_PI / GF_R(4.0) + GF_R(0.5) * rsf->par.phi;
    return GF_COS(a) / GF_SIN(a);
}

GFDEF gf_status gf_rsf_beta_line(const gf_rsf *rsf, gf_real r0, int n, int panels,
                                 gf_real *theta, gf_real *r) {
    gf_real tw, lnr = GF_R(0.0), ri;
    int i, j;
    if (!rsf || rsf->nknots < 2 || !theta || !r || n < 1 || panels < 0 || panels % 2 != 0 ||
        !GF_ISFINITE(r0) || !(r0 > GF_R(0.0)))
        return GF_EINVAL;
    if (panels == 0) panels = 8;
    tw = rsf->par.theta_w;
    theta[0] = GF_R(0.0);
    r[0] = r0;
    for (i = 0; i < n; ++i) {
        gf_real a = tw * (gf_real)i / (gf_real)n;
        gf_real b = (i + 1 == n) ? tw : tw * (gf_real)(i + 1) / (gf_real)n;
        gf_real hp = (b - a) / (gf_real)panels, sum;
        /* composite Simpson on [a, b] with `panels` panels, (4.55) */
        sum = gf__rsf_beta_slope(rsf, a) + gf__rsf_beta_slope(rsf, b);
        for (j = 1; j < panels; ++j)
            sum += (j % 2 ? GF_R(4.0) : GF_R(2.0)) *
                   gf__rsf_beta_slope(rsf, a + hp * (gf_real)j);
        lnr += sum * hp / GF_R(3.0);
        ri = r0 * GF_EXP(lnr);
        if (!GF_ISFINITE(ri)) return GF_ENONFINITE; /* r0 too large: never write Inf */
        theta[i + 1] = b;
        r[i + 1] = ri;
    }
    return GF_OK;
}

/* Integrand of (4.72): d ln|h| / d theta = -2 sin 2psi_bar / (cos 2psi_bar + sin phi); -3 in
   place of -2 in a cone (v_r = h/r^2: d_tt - d_rr = 3h/r^3 instead of 2h/r^2). */
GF__PRIVATE gf_real gf__rsf_h_slope(const gf_rsf *rsf, int k, gf_real theta) {
    gf_real pb, g;
    gf_real fac = rsf->par.geometry == GF_GEOMETRY_AXISYMMETRIC ? GF_R(-3.0) : GF_R(-2.0);
    gf__rsf_hermite(rsf, k, theta, &pb, &g);
    return fac * GF_SIN(GF_R(2.0) * pb) /
           (GF_COS(GF_R(2.0) * pb) + GF_SIN(rsf->par.phi));
}

/* Composite Simpson of the (4.72) integrand on [a, b] inside knot interval k. */
GF__PRIVATE gf_real gf__rsf_h_simpson(const gf_rsf *rsf, int k, gf_real a, gf_real b,
                                      int panels) {
    gf_real hp = (b - a) / (gf_real)panels, sum;
    int j;
    if (!(b > a)) return GF_R(0.0);
    sum = gf__rsf_h_slope(rsf, k, a) + gf__rsf_h_slope(rsf, k, b);
    for (j = 1; j < panels; ++j)
        sum += (j % 2 ? GF_R(4.0) : GF_R(2.0)) * gf__rsf_h_slope(rsf, k, a + hp * (gf_real)j);
    return sum * hp / GF_R(3.0);
}

GFDEF gf_status gf_rsf_velocity_h(const gf_rsf *rsf, int m, const gf_real *theta, int panels,
                                  gf_real *h) {
    gf_real cum = GF_R(0.0); /* integral over [0, theta[kc]] */
    int j, k, kc = 0;
    if (!rsf || rsf->nknots < 2 || m < 0 || (m > 0 && (!theta || !h)) || panels < 0 ||
        panels % 2 != 0)
        return GF_EINVAL;
    if (panels == 0) panels = 8;
    for (j = 0; j < m; ++j) {
        gf_real t = theta[j], integral;
        int kt;
        if (!gf__rsf_in_range(rsf, &t)) return GF_EDOMAIN;
        kt = gf__rsf_interval(rsf, t);
        /* [0, t] split at the dense-output knots: the integrand is smooth on each piece. The
           sum over whole knot intervals is carried over from the previous angle when it is not
           smaller (ascending input costs O(knots + m)); the same additions in the same order
           either way, so h does not depend on the order of the angles. */
        if (kt < kc) {
            kc = 0;
            cum = GF_R(0.0);
        }
        for (k = kc; k < kt; ++k)
            cum += gf__rsf_h_simpson(rsf, k, rsf->theta[k], rsf->theta[k + 1], panels);
        kc = kt;
        integral = cum + gf__rsf_h_simpson(rsf, kt, rsf->theta[kt], t, panels);
        integral = -GF_EXP(integral); /* (4.72) with C = -1 */
        if (!GF_ISFINITE(integral)) return GF_ENONFINITE;
        h[j] = integral;
    }
    return GF_OK;
}

GFDEF gf_status gf_rsf_wall_ratios(const gf_rsf *rsf, gf_real *tau_over_sigma_n,
                                   gf_real *sigma_n_over_rho_g_r) {
    gf_real pb, g, s_tt, s_rt, csc;
    int k;
    if (!rsf || rsf->nknots < 2 || !rsf->theta) return GF_EINVAL;
    k = rsf->nknots - 1; /* the wall knot: the integrated values, not the target */
    pb = rsf->psi_bar[k];
    g = rsf->gamma[k];
    csc = GF_R(1.0) / GF_SIN(rsf->par.phi);
    s_tt = -g * (csc + GF_COS(GF_R(2.0) * pb)); /* (4.48) per unit rho g r */
    s_rt = g * GF_SIN(GF_R(2.0) * pb);          /* (4.49) */
    if (!(s_tt < GF_R(0.0))) return GF_EDOMAIN;  /* sigma_tt must be compressive */
    if (tau_over_sigma_n) *tau_over_sigma_n = GF_FABS(s_rt / s_tt);
    if (sigma_n_over_rho_g_r) *sigma_n_over_rho_g_r = -s_tt;
    return GF_OK;
}


/* END SECTION: RADIAL STRESS FIELD implementation */

/* =============================================================================================
   BEGIN SECTION: EN 1991-4 SILO LOADS implementation
   ========================================================================================== */
/* exp(u) - 1 and log(1 + s) without cancellation for small arguments (C99's expm1/log1p are not
   among the overridable libm calls). Series to the 12th power below 0.05: truncation < 1e-17
   relative; above it the direct forms lose at most eps/0.05. */
GF__PRIVATE gf_real gf__expm1(gf_real u) {
    if (GF_FABS(u) < GF_R(0.05)) {
        gf_real s = GF_R(0.0), t = GF_R(1.0);
        int k;
        for (k = 12; k >= 1; k--) t = GF_R(1.0) + t * u / (gf_real)(k + 1);
        s = u * t; /* u (1 + u/2 (1 + u/3 (...))) */
        return s;
    }
    return GF_EXP(u) - GF_R(1.0);
}
GF__PRIVATE gf_real gf__log1p(gf_real s) {
    if (GF_FABS(s) < GF_R(0.05)) {
        gf_real t = GF_R(0.0);
        int k;
        for (k = 14; k >= 1; k--) t = GF_R(1.0) / (gf_real)k - s * t; /* sum (-s)^(k-1)/k */
        return s * t;
    }
    return GF_LOG(GF_R(1.0) + s);
}
/* exp(u) - 1 - u, for z - z0 Y_J of EN 1991-4 (5.7) at small z/z0. */
GF__PRIVATE gf_real gf__expm1mx(gf_real u) {
    if (GF_FABS(u) < GF_R(0.1)) {
        gf_real t = GF_R(1.0);
        int k;
        for (k = 13; k >= 2; k--) t = GF_R(1.0) + t * u / (gf_real)(k + 1);
        return u * u * GF_R(0.5) * t; /* u^2/2 (1 + u/3 (1 + u/4 (...))) */
    }
    return GF_EXP(u) - GF_R(1.0) - u;
}
/* expm1(a L)/a, its limit L at a = 0. */
GF__PRIVATE gf_real gf__expm1_over(gf_real a, gf_real L) {
    return a == GF_R(0.0) ? L : gf__expm1(a * L) / a;
}

GFDEF gf_en1991_params gf_en1991_params_defaults(void) {
    gf_en1991_params p;
    memset(&p, 0, sizeof p);
    p.shape = GF_EN1991_CIRCULAR;
    p.d_c = GF_R(5.0);
    p.h_c = GF_R(8.0);
    p.gamma = GF_R(16000.0);
    p.K = GF_R(0.45);
    p.mu = GF_R(0.458);
    p.phi_r = gf_rad(GF_R(36.0));
    p.hopper = GF_EN1991_HOPPER_NONE;
    p.C_b = GF_R(1.0);
    return p;
}

GF__PRIVATE int gf__en_pos(gf_real v) { return GF_ISFINITE(v) && v > GF_R(0.0); }
GF__PRIVATE int gf__en_angle(gf_real v, int open_lo) {
    return GF_ISFINITE(v) && (open_lo ? v > GF_R(0.0) : v >= GF_R(0.0)) && v < GF_PI / GF_R(2.0);
}

/* The plan and material checks of gf_en1991_loads. */
GF__PRIVATE gf_status gf__en_check_bin(const gf_en1991_params *p, char *why) {
    if ((int)p->shape < 0 || (int)p->shape > 2) {
        gf__why(why, "shape %d is not a gf_en1991_shape", (int)p->shape);
        return GF_EINVAL;
    }
    if (!gf__en_pos(p->d_c)) {
        gf__why(why, "d_c = %g must be a finite size > 0 (m)", (double)p->d_c);
        return GF_EINVAL;
    }
    if (p->shape == GF_EN1991_RECTANGULAR && !(GF_ISFINITE(p->b) && p->b >= p->d_c)) {
        gf__why(why, "b = %g must be finite and >= d_c = %g (d_c is the shorter side)",
                (double)p->b, (double)p->d_c);
        return GF_EINVAL;
    }
    if (!gf__en_pos(p->h_c)) {
        gf__why(why, "h_c = %g must be a finite height > 0 (m)", (double)p->h_c);
        return GF_EINVAL;
    }
    if (!gf__en_pos(p->gamma)) {
        gf__why(why, "gamma = %g must be a finite unit weight > 0 (N/m^3)", (double)p->gamma);
        return GF_EINVAL;
    }
    if (!gf__en_pos(p->K)) {
        gf__why(why, "K = %g must be finite and > 0", (double)p->K);
        return GF_EINVAL;
    }
    if (!(GF_ISFINITE(p->mu) && p->mu >= GF_R(0.0))) {
        gf__why(why, "mu = %g must be finite and >= 0", (double)p->mu);
        return GF_EINVAL;
    }
    if (!gf__en_angle(p->phi_r, 0)) {
        gf__why(why, "phi_r = %g rad must be in [0, pi/2)", (double)p->phi_r);
        return GF_EINVAL;
    }
    if (p->h_c < GF_R(0.4) * p->d_c) {
        gf__why(why, "h_c/d_c = %g is below the squat class (0.4): a retaining silo, not covered",
                (double)(p->h_c / p->d_c));
        return GF_EINVAL;
    }
    return GF_OK;
}

/* The hopper checks: its shape against the plan, angles, friction, K < 1, C_b >= 1. */
GF__PRIVATE gf_status gf__en_check_hopper(const gf_en1991_params *p, char *why) {
    gf_en1991_hopper_shape h = p->hopper;
    int fits;
    if ((int)h < 0 || (int)h > 4) {
        gf__why(why, "hopper %d is not a gf_en1991_hopper_shape", (int)h);
        return GF_EINVAL;
    }
    if (h == GF_EN1991_HOPPER_NONE) return GF_OK;
    fits = (h == GF_EN1991_HOPPER_CONICAL && p->shape == GF_EN1991_CIRCULAR) ||
           (h == GF_EN1991_HOPPER_PYRAMIDAL && p->shape == GF_EN1991_RECTANGULAR &&
            p->b == p->d_c) ||
           (h == GF_EN1991_HOPPER_WEDGE && p->shape != GF_EN1991_CIRCULAR) ||
           (h == GF_EN1991_HOPPER_RECTANGULAR && p->shape == GF_EN1991_RECTANGULAR);
    if (!fits) {
        gf__why(why, "hopper shape %d does not fit plan shape %d (conical: circular; pyramidal: "
                "square; wedge: planar/rect; rect: rect)", (int)h, (int)p->shape);
        return GF_EINVAL;
    }
    if (!gf__en_angle(p->beta, 1)) {
        gf__why(why, "beta = %g rad must be in (0, pi/2)", (double)p->beta);
        return GF_EINVAL;
    }
    if (!gf__en_pos(p->h_h)) {
        gf__why(why, "h_h = %g must be a finite height > 0 (m)", (double)p->h_h);
        return GF_EINVAL;
    }
    if (!gf__en_angle(p->phi_i, 1)) {
        gf__why(why, "phi_i = %g rad must be in (0, pi/2)", (double)p->phi_i);
        return GF_EINVAL;
    }
    if (!(GF_ISFINITE(p->mu_h) && p->mu_h >= GF_R(0.0) && p->mu_h <= GF_TAN(p->phi_i))) {
        gf__why(why, "mu_h = %g must be in [0, tan phi_i = %g]: (6.22) needs phi_wh <= phi_i",
                (double)p->mu_h, (double)GF_TAN(p->phi_i));
        return GF_EINVAL;
    }
    if (!(p->K < GF_R(1.0))) {
        gf__why(why, "K = %g: the hopper rules (6.1), (6.26) need K < 1", (double)p->K);
        return GF_EINVAL;
    }
    if (!(GF_ISFINITE(p->C_b) && p->C_b >= GF_R(1.0))) {
        gf__why(why, "C_b = %g must be finite and >= 1", (double)p->C_b);
        return GF_EINVAL;
    }
    return GF_OK;
}

/* Plan geometry, class, Janssen depth, h0 and the discharge factors. */
GF__PRIVATE void gf__en_bin(gf_en1991 *en) {
    const gf_en1991_params *p = &en->par;
    gf_real t = GF_TAN(p->phi_r);
    if (p->shape == GF_EN1991_CIRCULAR) {
        en->A = GF_PI * p->d_c * p->d_c / GF_R(4.0);
        en->U = GF_PI * p->d_c;
        en->h0 = p->d_c * t / GF_R(6.0); /* (5.77): r tan(phi_r)/3 */
    } else if (p->shape == GF_EN1991_RECTANGULAR) {
        en->A = p->d_c * p->b;
        en->U = GF_R(2.0) * (p->d_c + p->b);
        en->h0 = p->d_c * t / GF_R(4.0); /* (5.78) */
    } else {                             /* planar: per unit length (EN has no clause) */
        en->A = p->d_c;
        en->U = GF_R(2.0);
        en->h0 = p->d_c * t / GF_R(4.0); /* the ridge: (5.78) */
    }
    en->ratio = p->h_c / p->d_c;
    en->slenderness = en->ratio >= GF_R(2.0)   ? GF_EN1991_SLENDER
                      : en->ratio > GF_R(1.0) ? GF_EN1991_INTERMEDIATE
                                               : GF_EN1991_SQUAT;
    en->z0 = p->mu > GF_R(0.0) ? en->A / (p->K * p->mu * en->U) : GF_R(0.0); /* (5.5) */
    en->p_h0 = p->gamma * p->K * en->z0;                                     /* (5.4) */
    if (en->slenderness == GF_EN1991_SLENDER) {
        en->h0 = GF_R(0.0);
        en->n_r = GF_R(0.0);
        en->C_S = GF_R(0.0);
        en->C_h = GF_R(1.15); /* (5.21) */
        en->C_w = GF_R(1.10); /* (5.22) */
        return;
    }
    /* (5.76); mu = 0: h0/z0 = 0 */
    en->n_r = -(GF_R(1.0) + t) * (GF_R(1.0) - (en->z0 > GF_R(0.0) ? en->h0 / en->z0 : GF_R(0.0)));
    en->C_S = en->slenderness == GF_EN1991_INTERMEDIATE ? en->ratio - GF_R(1.0) : GF_R(0.0);
    en->C_h = GF_R(1.0) + GF_R(0.15) * en->C_S; /* EN 1991-4 5.3.2: squat C_S = 0, C_h = 1 */
    en->C_w = GF_R(1.0) + GF_R(0.1) * en->C_S;
}

/* The hopper coefficients, EN 1991-4 (6.1)-(6.28). */
GF__PRIVATE void gf__en_hopper(gf_en1991 *en) {
    const gf_en1991_params *p = &en->par;
    const gf_real bcoef = GF_R(0.2); /* the empirical b of (6.17) */
    gf_real tb = GF_TAN(p->beta), cb = GF_R(1.0) / tb, F;
    switch (p->hopper) {
    case GF_EN1991_HOPPER_WEDGE: en->S = GF_R(1.0); break;                    /* (6.10) */
    case GF_EN1991_HOPPER_RECTANGULAR: en->S = GF_R(1.0) + p->d_c / p->b; break; /* (6.11) */
    default: en->S = GF_R(2.0); break;                                         /* (6.9) */
    }
    en->steep = GF_R(2.0) * p->mu_h * tb < GF_R(1.0) - p->K;                  /* (6.1) */
    en->mu_heff = en->steep ? p->mu_h : (GF_R(1.0) - p->K) / (GF_R(2.0) * tb); /* (6.26) */
    en->p_vft = p->C_b * en->p_vf_t;                                          /* (6.2) */
    en->F_f = GF_R(1.0) - bcoef * en->mu_heff / (en->mu_heff + tb); /* (6.17), (6.27) */
    en->n_f = en->S * (GF_R(1.0) - bcoef) * en->mu_heff * cb;       /* (6.18), (6.28) */
    if (!en->steep) { /* EN 1991-4 6.4.3: discharge loads = filling loads */
        en->eps = GF_R(0.0);
        en->F_e = en->F_f;
        en->n_e = en->n_f;
        return;
    }
    {
        gf_real phi_wh = GF_ATAN(p->mu_h), si = GF_SIN(p->phi_i);          /* (6.23) */
        gf_real s = GF_SIN(phi_wh) / si;
        en->eps = phi_wh + GF_ASIN(s > GF_R(1.0) ? GF_R(1.0) : s);          /* (6.22) */
        F = (GF_R(1.0) + si * GF_COS(en->eps)) /
            (GF_R(1.0) - si * GF_COS(GF_R(2.0) * p->beta + en->eps));        /* (6.21) */
        en->F_e = F;
        if (en->cfg.n_form == GF_EN1991_N_PRINTED)
            en->n_e = en->S * (F * p->mu_h * cb + F) - GF_R(2.0); /* (6.8) as printed */
        else
            en->n_e = en->S * (F * p->mu_h * cb + F - GF_R(1.0)); /* (6.8) by slice equilibrium */
    }
}

GFDEF gf_status gf_en1991_loads(const gf_en1991_params *par, const gf_en1991_config *cfg,
                                gf_en1991 *en) {
    gf_en1991_config c;
    gf_en1991_bin_point pt;
    gf_status st;
    if (!en) return GF_EINVAL;
    memset(en, 0, sizeof *en);
    if (!par) {
        gf__why(en->why, "par is NULL");
        return GF_EINVAL;
    }
    memset(&c, 0, sizeof c);
    if (cfg) c = *cfg;
    if ((int)c.n_form < 0 || (int)c.n_form > 1) {
        gf__why(en->why, "cfg.n_form %d is not a gf_en1991_n_form", (int)c.n_form);
        return GF_EINVAL;
    }
    st = gf__en_check_bin(par, en->why);
    if (st == GF_OK) st = gf__en_check_hopper(par, en->why);
    if (st != GF_OK) return st;
    en->par = *par;
    en->cfg = c;
    gf__en_bin(en);
    if (!(gf__en_pos(en->A) && gf__en_pos(en->U)) ||
        (par->mu > GF_R(0.0) && !(gf__en_pos(en->z0) && GF_ISFINITE(en->p_h0)))) {
        gf__why(en->why, "A = %g, U = %g, z0 = A/(K mu U) = %g: outside the range of gf_real (d_c, K, mu)",
                (double)en->A, (double)en->U, (double)en->z0); /* a mu > 0 z0 of 0 would read as mu = 0 */
        return GF_EINVAL;
    }
    if (en->slenderness != GF_EN1991_SLENDER && en->z0 > GF_R(0.0) && !(en->z0 > en->h0)) {
        gf__why(en->why, "z0 = %g <= h0 = %g: the modified depth function (5.75) is undefined",
                (double)en->z0, (double)en->h0);
        return GF_EINVAL;
    }
    st = gf_en1991_bin_at(en, par->h_c, &pt);
    if (st != GF_OK) {
        gf__why(en->why, "bin loads at the transition failed");
        return st;
    }
    en->p_hf_t = pt.p_hf;
    en->p_vf_t = pt.p_vf;
    if (par->hopper != GF_EN1991_HOPPER_NONE) gf__en_hopper(en);
    if (!(GF_ISFINITE(pt.p_he) && GF_ISFINITE(pt.p_we) && GF_ISFINITE(pt.p_vf) && GF_ISFINITE(pt.n_zsk) &&
          GF_ISFINITE(en->p_vft))) {
        gf__why(en->why, "the loads at the transition overflow (p_he %g, p_vf %g, C_b p_vf %g Pa)", (double)pt.p_he,
                (double)pt.p_vf, (double)en->p_vft);
        return GF_ENONFINITE;
    }
    return GF_OK;
}

/* Squat and intermediate silos below h0: EN 1991-4 (5.71)-(5.81) with the series forms above. */
GF__PRIVATE void gf__en_bin_modified(const gf_en1991 *en, gf_real z, gf_en1991_bin_point *pt) {
    const gf_en1991_params *p = &en->par;
    gf_real aou = en->A / en->U;
    if (z < en->h0) { /* above the highest wall contact: no wall load, the weight alone */
        pt->p_vf = p->gamma * z;
        return;
    }
    if (en->z0 == GF_R(0.0)) { /* mu = 0: the limits of (5.71), (5.79) as z0 -> infinity */
        pt->p_hf = p->gamma * p->K * (GF_R(1.0) + GF_TAN(p->phi_r)) * (z - en->h0);
        pt->p_vf = p->gamma * z;
        return;
    }
    {
        gf_real w = en->z0 - en->h0, L = gf__log1p((z - en->h0) / w), zv;
        pt->p_hf = -en->p_h0 * gf__expm1(en->n_r * L);         /* (5.71), (5.75) */
        pt->p_wf = p->mu * pt->p_hf;                            /* (5.72) */
        zv = en->h0 + w * gf__expm1_over(en->n_r + GF_R(1.0), L); /* (5.80) */
        pt->p_vf = p->gamma * zv;                               /* (5.79) */
        pt->n_zsk = p->gamma * aou * (z - zv);                  /* (5.81): mu p_h0 = gamma A/U */
    }
}

GFDEF gf_status gf_en1991_bin_at(const gf_en1991 *en, gf_real z, gf_en1991_bin_point *pt) {
    const gf_en1991_params *p;
    gf_real slack;
    if (!en || !pt || en->slenderness == GF_EN1991_CLASS_NONE || !GF_ISFINITE(z))
        return GF_EINVAL;
    p = &en->par;
    slack = GF_R(64.0) * GF_REAL_EPSILON * p->h_c;
    if (z < -slack || z > p->h_c + slack) return GF_EDOMAIN;
    if (z < GF_R(0.0)) z = GF_R(0.0);
    if (z > p->h_c) z = p->h_c;
    memset(pt, 0, sizeof *pt);
    if (en->slenderness != GF_EN1991_SLENDER) {
        gf__en_bin_modified(en, z, pt);
    } else if (en->z0 == GF_R(0.0)) { /* mu = 0: Janssen's limit, the hydrostatic K gamma z */
        pt->p_hf = p->gamma * p->K * z;
        pt->p_vf = p->gamma * z;
    } else {
        gf_real u = z / en->z0, Y = -gf__expm1(-u);           /* (5.6) */
        pt->p_hf = en->p_h0 * Y;                               /* (5.1) */
        pt->p_wf = p->mu * pt->p_hf;                           /* (5.2) */
        pt->p_vf = p->gamma * en->z0 * Y;                      /* (5.3): p_h0 Y / K */
        pt->n_zsk = p->gamma * (en->A / en->U) * en->z0 * gf__expm1mx(-u); /* (5.7) */
    }
    pt->p_he = en->C_h * pt->p_hf; /* (5.18) / EN 1991-4 5.3.2 */
    pt->p_we = en->C_w * pt->p_wf; /* (5.19) */
    return GF_OK;
}

GFDEF gf_status gf_en1991_hopper_pv(gf_real gamma, gf_real h_h, gf_real p_vft, gf_real n,
                                    gf_real t, gf_real *p_v) {
    gf_real L, tn;
    if (!p_v || !GF_ISFINITE(gamma) || !GF_ISFINITE(h_h) || !GF_ISFINITE(p_vft) ||
        !GF_ISFINITE(n) || !GF_ISFINITE(t))
        return GF_EINVAL;
    if (t < GF_R(0.0) || t > GF_R(1.0)) return GF_EDOMAIN;
    if (t == GF_R(0.0)) {
        if (n < GF_R(0.0)) return GF_EDOMAIN; /* t^n unbounded at the apex */
        *p_v = n == GF_R(0.0) ? gamma * h_h + p_vft : GF_R(0.0);
        return GF_OK;
    }
    L = GF_LOG(t);
    tn = GF_EXP(n * L);
    /* (6.7): gamma h_h (t - t^n)/(n - 1) + p_vft t^n, with (t - t^n)/(n - 1) =
       -t expm1((n - 1) ln t)/(n - 1), regular at n = 1 */
    *p_v = -gamma * h_h * t * gf__expm1_over(n - GF_R(1.0), L) + p_vft * tn;
    return GF_OK;
}

GFDEF gf_status gf_en1991_hopper_at(const gf_en1991 *en, gf_real x, gf_en1991_hopper_point *pt) {
    const gf_en1991_params *p;
    gf_real slack, t, vf = 0, ve = 0;
    gf_status st;
    if (!en || !pt || !GF_ISFINITE(x) || en->slenderness == GF_EN1991_CLASS_NONE ||
        en->par.hopper == GF_EN1991_HOPPER_NONE)
        return GF_EINVAL;
    p = &en->par;
    slack = GF_R(64.0) * GF_REAL_EPSILON * p->h_h;
    if (x < -slack || x > p->h_h + slack) return GF_EDOMAIN;
    t = x / p->h_h;
    if (t < GF_R(0.0)) t = GF_R(0.0);
    if (t > GF_R(1.0)) t = GF_R(1.0);
    st = gf_en1991_hopper_pv(p->gamma, p->h_h, en->p_vft, en->n_f, t, &vf); /* (6.7) */
    if (st == GF_OK) st = gf_en1991_hopper_pv(p->gamma, p->h_h, en->p_vft, en->n_e, t, &ve);
    if (st != GF_OK) return st;
    pt->p_v_fill = vf;
    pt->p_nf = en->F_f * vf;               /* EN 1991-4 6.3.2 / 6.4.2: p_nf = F_f p_v */
    pt->p_tf = en->mu_heff * en->F_f * vf; /* p_tf = mu_heff F_f p_v */
    pt->p_v_dis = ve;
    pt->p_ne = en->F_e * ve;               /* EN 1991-4 6.3.3: p_ne = F_e p_v */
    pt->p_te = en->mu_heff * en->F_e * ve; /* p_te = mu_h F_e p_v */
    return GF_OK;
}

/* END SECTION: EN 1991-4 SILO LOADS implementation */

/* =============================================================================================
   BEGIN SECTION: MASS-FLOW BOUNDARY implementation
   ========================================================================================== */
GFDEF gf_jenike_params gf_jenike_params_defaults(void) {
    gf_jenike_params p;
    memset(&p, 0, sizeof p);
    p.geometry = GF_GEOMETRY_AXISYMMETRIC;
    p.phi = gf_rad(GF_R(30.0));
    p.phi_w = gf_rad(GF_R(11.5));
    return p;
}

GFDEF gf_status gf_jenike_theta_c(gf_real phi, gf_real phi_w, gf_real *theta_c) {
    gf_real sd, c, bj;
    if (!theta_c || !gf__phi_ok(phi) || !GF_ISFINITE(phi_w) || phi_w < GF_R(0.0) || phi_w > phi)
        return GF_EINVAL;
    sd = GF_SIN(phi);
    c = (GF_R(1.0) - sd) / (GF_R(2.0) * sd);
    if (c > GF_R(1.0)) return GF_EDOMAIN;
    bj = GF_R(0.5) * (phi_w + GF_ASIN(GF_SIN(phi_w) / sd));
    *theta_c = GF_PI / GF_R(2.0) - GF_R(0.5) * GF_ACOS(c) - bj;
    return GF_OK;
}

/* One field at theta_w: 1 exists, 0 not (reason in why), -1 bad input (why). margin (NULL
   allowed) gets gf_rsf_margin for a cone. */
GF__PRIVATE int gf__jenike_exists(const gf_jenike_params *par, const gf_rsf_config *rc,
                                  gf_real theta_w, gf_real *margin, int *solves, char *why) {
    gf_rsf_params rp;
    gf_rsf rsf;
    gf_status st;
    memset(&rp, 0, sizeof rp);
    rp.theta_w = theta_w;
    rp.phi = par->phi;
    rp.phi_w = par->phi_w;
    rp.geometry = par->geometry;
    (*solves)++;
    if (margin) {
        gf_real m = GF_R(0.0);
        st = gf_rsf_margin(&rp, rc, &m, NULL, why);
        if (st == GF_EINVAL) return -1;
        *margin = st == GF_OK ? m : -GF_R(1.0);
        if (st == GF_OK && m > GF_R(0.0)) return 1;
        if (st == GF_OK) gf__why(why, "no conical field: max of psi_bar(theta_w) - psi_bar_w "
                                      "over gamma(0) is %.3g rad <= 0 (the two roots merged)",
                                 (double)m);
        return 0;
    }
    st = gf_rsf_create(&rp, rc, NULL, &rsf);
    if (st == GF_ENOCONV) { /* a field whose shooting misses its 1e-14 target by rounding (steep
                               plane hoppers): retried at 1e-10, it exists */
        gf_rsf_config r2;
        memset(&r2, 0, sizeof r2);
        if (rc) r2 = *rc;
        if (r2.shoot_tol < GF_R(1e-10)) r2.shoot_tol = GF_R(1e-10);
        gf_rsf_destroy(&rsf);
        st = gf_rsf_create(&rp, &r2, NULL, &rsf);
    }
    if (st == GF_OK) {
        gf_rsf_destroy(&rsf);
        return 1;
    }
    if (why) memcpy(why, rsf.why, GF_WHY_SIZE);
    gf_rsf_destroy(&rsf);
    return st == GF_EINVAL ? -1 : 0;
}

GFDEF gf_status gf_jenike_limit(const gf_jenike_params *par, const gf_jenike_config *cfg,
                                gf_jenike *out) {
    gf_jenike_config c;
    gf_real lo, hi, th, d = gf_rad(GF_R(0.01)), mi = 0, mo = 0, mlo, mhi, *mp;
    int e, cone, side = 0, iter = 0;
    if (!out) return GF_EINVAL;
    memset(out, 0, sizeof *out);
    if (!par) {
        gf__why(out->why, "par is NULL");
        return GF_EINVAL;
    }
    memset(&c, 0, sizeof c);
    if (cfg) c = *cfg;
    if (c.tol == GF_R(0.0)) c.tol = GF_R(1e-7);
    if (c.theta_lo == GF_R(0.0)) c.theta_lo = gf_rad(GF_R(0.5));
    if (c.theta_hi == GF_R(0.0)) c.theta_hi = gf_rad(GF_R(89.9));
    if (c.step == GF_R(0.0)) c.step = gf_rad(GF_R(5.0));
    if (!(c.tol > GF_R(0.0) && c.step > GF_R(0.0) && c.theta_lo > GF_R(0.0) &&
          c.theta_hi > c.theta_lo && c.theta_hi < GF_PI / GF_R(2.0) && GF_ISFINITE(c.tol))) {
        gf__why(out->why, "cfg: need tol, step > 0 and 0 < theta_lo < theta_hi < pi/2");
        return GF_EINVAL;
    }
    if ((int)par->geometry < 0 || (int)par->geometry > 1) {
        gf__why(out->why, "geometry %d is not a gf_geometry", (int)par->geometry);
        return GF_EINVAL;
    }
    out->par = *par;
    cone = par->geometry == GF_GEOMETRY_AXISYMMETRIC;
    mp = cone ? &mi : NULL;
    if (gf_jenike_theta_c(par->phi, par->phi_w, &out->theta_c) != GF_OK) out->theta_c = 0;
    if (gf_jenike_theta_plane(par->phi, par->phi_w, &out->theta_plane) != GF_OK)
        out->theta_plane = 0;
    e = gf__jenike_exists(par, &c.rsf, c.theta_lo, mp, &out->solves, out->why);
    if (e < 0) return GF_EINVAL;
    if (e == 0) return GF_ENOSOLUTION; /* why: the field's reason */
    lo = c.theta_lo;
    mlo = mi;
    if (cone && out->theta_c > c.theta_lo + d && out->theta_c < c.theta_hi - d) {
        /* start from the published approximation, 3 deg below it, when the field exists there */
        th = out->theta_c - gf_rad(GF_R(3.0));
        if (th > lo && gf__jenike_exists(par, &c.rsf, th, mp, &out->solves, NULL) == 1) {
            lo = th;
            mlo = mi;
        }
    }
    for (hi = lo + c.step;; hi += c.step) { /* coarse scan to the first theta_w without a field */
        if (hi > c.theta_hi) hi = c.theta_hi;
        e = gf__jenike_exists(par, &c.rsf, hi, mp, &out->solves, out->reason);
        if (e < 0) return GF_EINVAL;
        if (e == 0) break;
        lo = hi;
        mlo = mi;
        if (hi >= c.theta_hi) { /* exists on the whole range */
            out->theta_max = c.theta_hi;
            out->reason[0] = '\0';
            out->why[0] = '\0';
            return GF_OK;
        }
    }
    mhi = mi;
    while (hi - lo > c.tol) {
        /* cone: Illinois regula falsi on the margin (continuous, nearly linear through 0 at the
           limit); plane: bisection on the existence of the field */
        th = GF_R(0.5) * (lo + hi);
        if (cone && mlo > GF_R(0.0) && mhi < GF_R(0.0) && mhi > -GF_R(0.5)) {
            th = lo + (hi - lo) * mlo / (mlo - mhi);
            if (th <= lo || th >= hi) th = GF_R(0.5) * (lo + hi);
        }
        e = gf__jenike_exists(par, &c.rsf, th, mp, &out->solves, NULL);
        if (e < 0) return GF_EINVAL;
        if (e) {
            lo = th;
            mlo = mi;
            if (side == 1) mhi *= GF_R(0.5);
            side = 1;
        } else {
            hi = th;
            mhi = mi;
            if (side == -1) mlo *= GF_R(0.5);
            side = -1;
        }
        if (cone && side != 0 && GF_FABS(mi) < GF_R(1e-15)) break;
        if (++iter > 200) break;
    }
    out->theta_max = lo;
    out->bounded = 1;
    /* the check: a field 0.01 deg inside, none 0.01 deg outside (reason from there) */
    if (gf__jenike_exists(par, &c.rsf, lo - d, cone ? &mi : NULL, &out->solves, NULL) != 1 ||
        gf__jenike_exists(par, &c.rsf, lo + d, cone ? &mo : NULL, &out->solves, out->reason) !=
            0) {
        gf__why(out->why, "the field's existence is not an interval near theta_w = %.6g deg",
                (double)gf_deg(lo));
        return GF_ENOCONV;
    }
    out->margin_in = mi;
    out->margin_out = mo;
    out->why[0] = '\0';
    return GF_OK;
}

GFDEF gf_real gf_jenike_h(gf_geometry geometry, gf_real theta_w) {
    /* Schulze (2021) Fig. 10.13, rectangular (slot) outlet, at 0, 5, ... 60 deg (docs/jenike.md) */
    static const gf_real slot[13] = {GF_R(1.000), GF_R(1.015), GF_R(1.040), GF_R(1.064),
                                     GF_R(1.089), GF_R(1.115), GF_R(1.138), GF_R(1.159),
                                     GF_R(1.188), GF_R(1.210), GF_R(1.239), GF_R(1.273),
                                     GF_R(1.306)};
    gf_real t = gf_deg(theta_w), u;
    int k;
    if (geometry == GF_GEOMETRY_AXISYMMETRIC) return (GF_R(130.0) + t) / GF_R(65.0);
    if (!GF_ISFINITE(t)) return t;
    if (t <= GF_R(0.0)) return slot[0];
    u = t / GF_R(5.0);
    k = u < GF_R(11.0) ? (int)u : 11;
    return slot[k] + (u - (gf_real)k) * (slot[k + 1] - slot[k]);
}

GFDEF gf_status gf_jenike_theta_plane(gf_real phi, gf_real phi_w, gf_real *theta_p) {
    /* Schulze (2021) Figs. 10.38-10.45, the boundary phi_w = a - b theta_p (deg) at delta = 25,
       30, ... 60 deg, least-squares lines through the digitised dashed boundary (docs/jenike.md) */
    static const gf_real a[8] = {GF_R(41.57), GF_R(43.56), GF_R(43.43), GF_R(43.91),
                                 GF_R(45.08), GF_R(44.93), GF_R(46.89), GF_R(46.95)};
    static const gf_real b[8] = {GF_R(0.6188), GF_R(0.6668), GF_R(0.6771), GF_R(0.6842),
                                 GF_R(0.7269), GF_R(0.7469), GF_R(0.7807), GF_R(0.8209)};
    gf_real d, w, u, aa, bb, t;
    int k;
    if (!theta_p) return GF_EINVAL;
    *theta_p = GF_R(0.0);
    if (!gf__phi_ok(phi) || !GF_ISFINITE(phi_w) || phi_w < GF_R(0.0) || phi_w > phi)
        return GF_EINVAL;
    d = gf_deg(phi);
    w = gf_deg(phi_w);
    if (d < GF_R(25.0) - GF_R(1e-6) || d > GF_R(60.0) + GF_R(1e-6)) return GF_EDOMAIN;
    u = (d - GF_R(25.0)) / GF_R(5.0);
    if (u < GF_R(0.0)) u = GF_R(0.0);
    k = u < GF_R(6.0) ? (int)u : 6;
    u -= (gf_real)k;
    if (u > GF_R(1.0)) u = GF_R(1.0);
    aa = a[k] + u * (a[k + 1] - a[k]);
    bb = b[k] + u * (b[k + 1] - b[k]);
    if (w > d - GF_R(3.0) || w >= aa) return GF_OK; /* funnel flow at every half-angle */
    t = (aa - w) / bb;
    *theta_p = gf_rad(t < GF_R(60.0) ? t : GF_R(60.0));
    return GF_OK;
}

GFDEF gf_status gf_jenike_flow_factor(const gf_jenike_params *par, gf_real theta_w,
                                      const gf_rsf_config *rsf_cfg, gf_real *ff, gf_real *s_w,
                                      char *why) {
    gf_rsf_params rp;
    gf_rsf rsf;
    gf_real x = 0, y = 0, p = 0, psi = 0;
    gf_status st;
    if (why) why[0] = '\0';
    if (!par || !ff) {
        gf__why(why, "par or ff is NULL");
        return GF_EINVAL;
    }
    memset(&rp, 0, sizeof rp);
    rp.theta_w = theta_w;
    rp.phi = par->phi;
    rp.phi_w = par->phi_w;
    rp.geometry = par->geometry;
    st = gf_rsf_create(&rp, rsf_cfg, NULL, &rsf);
    if (st != GF_OK) {
        if (why) memcpy(why, rsf.why, GF_WHY_SIZE);
        gf_rsf_destroy(&rsf);
        return st;
    }
    st = gf_rsf_point(&rsf, GF_R(1.0), theta_w, GF_R(1.0), &x, &y, &p, &psi); /* p/(rho g r) */
    gf_rsf_destroy(&rsf);
    if (st != GF_OK) {
        gf__why(why, "the field at the wall could not be evaluated");
        return st;
    }
    /* Jenike: ff = sigma_1 / sigma_1_arch, sigma_1 = (1 + sin delta) s rho g r at the wall,
       the arch over the span B = 2 r sin theta_w carries sigma_1_arch = rho g B / H */
    *ff = gf_jenike_h(par->geometry, theta_w) * (GF_R(1.0) + GF_SIN(par->phi)) * p /
          (GF_R(2.0) * GF_SIN(theta_w));
    if (s_w) *s_w = p;
    return GF_OK;
}

GFDEF gf_status gf_jenike_outlet(gf_geometry geometry, gf_real theta_w, gf_real ff, gf_real a,
                                 gf_real b, gf_real rho_g, gf_real *sigma_c_crit, gf_real *B,
                                 char *why) {
    gf_real s1;
    if (why) why[0] = '\0';
    if (!sigma_c_crit || !B || !GF_ISFINITE(theta_w) || !GF_ISFINITE(ff) || !GF_ISFINITE(a) ||
        !GF_ISFINITE(b) || !GF_ISFINITE(rho_g) || !(ff > GF_R(0.0)) || a < GF_R(0.0) ||
        !(rho_g > GF_R(0.0)) || theta_w <= GF_R(0.0) || theta_w >= GF_PI / GF_R(2.0)) {
        gf__why(why, "need finite ff > 0, a >= 0, b, rho_g > 0, 0 < theta_w < pi/2");
        return GF_EINVAL;
    }
    if (b <= GF_R(0.0)) {
        *sigma_c_crit = GF_R(0.0);
        *B = GF_R(0.0);
        return GF_OK;
    }
    if (!(a < GF_R(1.0) / ff)) {
        gf__why(why, "a = %g >= 1/ff = %g: the flow function lies above the flow-factor line, "
                "an arch forms at every outlet", (double)a, (double)(GF_R(1.0) / ff));
        return GF_ENOSOLUTION;
    }
    s1 = b / (GF_R(1.0) / ff - a);
    *sigma_c_crit = s1 / ff;
    *B = gf_jenike_h(geometry, theta_w) * *sigma_c_crit / rho_g;
    return GF_OK;
}

/* END SECTION: MASS-FLOW BOUNDARY implementation */

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_IMPLEMENTATION */

/*
------------------------------------------------------------------------------
This software is available under 2 licenses -- choose whichever you prefer.
------------------------------------------------------------------------------
ALTERNATIVE A - MIT License
Copyright (c) 2026 the granflow authors
Permission is hereby granted, free of charge, to any person obtaining a copy of
this software and associated documentation files (the "Software"), to deal in
the Software without restriction, including without limitation the rights to
use, copy, modify, merge, publish, distribute, sublicense, and/or sell copies
of the Software, and to permit persons to whom the Software is furnished to do
so, subject to the following conditions:
The above copyright notice and this permission notice shall be included in all
copies or substantial portions of the Software.
THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE
SOFTWARE.
------------------------------------------------------------------------------
ALTERNATIVE B - Public Domain (www.unlicense.org)
This is free and unencumbered software released into the public domain.
Anyone is free to copy, modify, publish, use, compile, sell, or distribute this
software, either in source code form or as a compiled binary, for any purpose,
commercial or non-commercial, and by any means.
In jurisdictions that recognize copyright laws, the author or authors of this
software dedicate any and all copyright interest in the software to the public
domain. We make this dedication in the spirit of the public domain.
THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
AUTHORS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN
ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION
WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE SOFTWARE.
------------------------------------------------------------------------------
*/
