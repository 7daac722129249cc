/* granflow.h - v0.1.0 - public domain / MIT - slow granular flow in hoppers and silos

   The core of granflow: types, status codes, allocation, stresses, Mohr-Coulomb yield, wall
   conditions, the double-shearing kinematics and elastic-plastic tangents (thesis ch. 2-3) and
   the radial stress field of a wedge hopper (thesis sec. 4.5.2). granflow_moc.h (method of
   characteristics) and granflow_fem.h (finite elements) build on it.

   DO THIS
   -------
     #define GRANFLOW_IMPLEMENTATION      in exactly ONE C or C++ file, before the include
     #include "granflow.h"

   Every other file includes the header without the define. The implementation sits outside the
   include guard, so including granflow.h again after the define (e.g. after another header that
   included it first) also works.

   QUICK EXAMPLE: the radial stress field of the thesis's first hopper
   --------------------------------------------------------------------
     #define GRANFLOW_IMPLEMENTATION
     #include "granflow.h"
     #include <stdio.h>
     int main(void) {
         gf_rsf_params par = gf_rsf_params_defaults();   // theta_w 23, phi 30, phi_w 11.5 deg
         gf_rsf_config cfg = {0};                         // zero = default numerics
         gf_rsf rsf;
         gf_status st = gf_rsf_create(&par, &cfg, NULL, &rsf);
         if (st != GF_OK) { fprintf(stderr, "%s: %s\n", gf_status_string(st), rsf.why); return 1; }
         printf("gamma(0) = %.12f\n", rsf.gamma0);        // 0.358818327961
         gf_rsf_destroy(&rsf);
         return 0;
     }
   Compile: cc example.c -lm

   COMPILE-TIME OPTIONS
   --------------------
   Same value in EVERY translation unit:
     GRANFLOW_REAL_FLOAT     gf_real is float instead of double (default double).
     GRANFLOW_STATIC         all API functions (and file-scope data) are static; use it when the
                             implementation is private to one file. Each TU then has its own copy.
   Only where GRANFLOW_IMPLEMENTATION is defined:
     GF_SIN GF_COS GF_TAN GF_ASIN GF_ACOS GF_ATAN GF_ATAN2 GF_SQRT GF_FABS GF_EXP GF_LOG GF_POW
     GF_FLOOR                 libm overrides; <math.h> is included only if one is left undefined.
     GF_MALLOC(sz) GF_FREE(p) the default allocator behind a NULL gf_allocator (malloc/free).
     GF_ASSERT(x)             programmer errors only (never bad input); default assert().

   RULES (and why)
   ---------------
   - No mutable globals, no static locals: every function is reentrant; state lives in
     caller-owned structs. Two threads may use granflow at once on different objects.
   - The library never prints, never exits, never aborts on bad input: every entry point returns
     a gf_status; results carry `char why[128]` naming the offending parameter.
   - The core never mallocs behind your back: solvers offer "ask, then fill"
     (`..._workspace_size` then `..._init` on your buffer) and a convenience `..._create` taking a
     gf_allocator (NULL = malloc/free) with a user pointer.
   - Numerical options (tolerances, iteration limits, step counts, output flags) in config
     structs: zero means "default", applied in one place, listed below. Physical parameters are
     never defaulted silently (phi_w = 0 is a real frictionless wall): `..._defaults()` functions
     fill the thesis case.

   CONVENTIONS
   -----------
   - SI units; angles in radians in the API.
   - Plane strain, tension positive (thesis sec. 2.2). p = -(s1+s2)/2, q = (s1-s2)/2 >= 0,
     psi = angle from +x to the algebraically greatest principal stress s1.
   - Voigt order (xx, yy, xy); stress vectors hold sigma_xy, strain-rate vectors hold the
     engineering shear 2 d_xy (thesis (5.46)).
   - Poisson's ratio is `poisson` (nu_P); `nu` alone is the dilatancy angle (the thesis uses one
     letter for both; the code does not).
   - Hopper: x up the axis, apex at the origin, wall y = x tan(theta_w), gravity -x.
     Passive state: psi = 0 on the axis, psi_bar_w = (phi_w + asin(sin phi_w / sin phi))/2 (2.26).

   THREAD SAFETY
   -------------
   No static or global data is written. Functions are safe to call concurrently on different
   objects; one object must not be used by two threads at once.

   REVISION HISTORY
   ----------------
     0.1.0  first release: core, radial stress field.

   EQUATION INDEX (thesis equation -> function; corrections of misprints noted)
   -----------------------------------------------------------------------------
     (2.1)-(2.5)   gf_stress_from_pqpsi, gf_stress_to_pqpsi
     (2.7)         gf_mc_yield, gf_mc_gradient
     (2.26),(2.27) gf_wall_psi_bar
     (4.47)-(4.49) gf_rsf_polar_stress
     (4.51),(4.52) gf_rsf_rhs                (right as printed; re-derived from polar equilibrium)
     (4.55)        gf_rsf_beta_line          (composite Simpson, even panel count per node gap)
     (4.56)        gf_rsf_point
     (4.72)        gf_rsf_velocity_h         (composite Simpson)
   (more rows are added with each section below)
*/
#ifndef GRANFLOW_H
#define GRANFLOW_H

#define GRANFLOW_VERSION_MAJOR 0
#define GRANFLOW_VERSION_MINOR 1
#define GRANFLOW_VERSION_PATCH 0
#define GRANFLOW_VERSION 100 /* major*10000 + minor*100 + patch */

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

/* x is finite (neither NaN nor +-Inf) without needing <math.h>. */
#define GF_ISFINITE(x) (((x) - (x)) == ((x) - (x)))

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

/* A short constant English description ("out of memory"); never NULL. */
GFDEF const char *gf_status_string(gf_status s);
/* The enumerator's name ("GF_ENOMEM"); never NULL. */
GFDEF const char *gf_status_name(gf_status s);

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

/* Wall condition of a wedge hopper (2.25)-(2.27): psi_bar_w, the angle from the radial direction
   to s1 at the wall, with fully mobilised Coulomb friction. passive != 0: (2.26), else (2.27).
   GF_ENOSOLUTION when phi_w > phi; GF_EINVAL for phi outside (0, pi/2), phi_w < 0, NaN/Inf. */
GFDEF gf_status gf_wall_psi_bar(gf_real phi, gf_real phi_w, int passive, gf_real *psi_bar_w);

/* ===== END SECTION: CONSTITUTIVE declarations ===== */

/* =============================================================================================
   BEGIN SECTION: RADIAL STRESS FIELD (thesis sec. 4.5.2)
   ========================================================================================== */

/* The radial stress field of a wedge hopper in the passive state: sigma depends on theta and is
   proportional to r, (4.47)-(4.50): psi = psi_bar(theta) + theta, q = r rho g gamma(theta). The
   two-point problem psi_bar(0) = 0, psi_bar(theta_w) = psi_bar_w (2.26) is solved by shooting on
   gamma(0): a scan upward from small gamma(0) takes the first sign change, integrations that
   leave the admissible set (gamma <= 0 or sin phi + cos 2 psi_bar <= 0) counting as "no value";
   then a safeguarded secant/bisection. Dense output by cubic Hermite on the accepted steps. */
typedef struct gf_rsf_params {
    gf_real theta_w; /* hopper half-angle, 0 < theta_w < pi/2 (rad) */
    gf_real phi;     /* internal (effective) angle of friction, 0 < phi < pi/2 (rad) */
    gf_real phi_w;   /* wall friction angle, 0 <= phi_w <= phi (rad) */
} gf_rsf_params;

/* Thesis case 1: theta_w = 23 deg, phi = 30 deg, phi_w = 11.5 deg. */
GFDEF gf_rsf_params gf_rsf_params_defaults(void);

typedef enum gf_rsf_method {
    GF_RSF_DOPRI5 = 0, /* adaptive embedded Dormand-Prince 5(4) (default) */
    GF_RSF_RK4 = 1     /* classical fixed-step Runge-Kutta, `steps` equal steps on [0, theta_w] */
} gf_rsf_method;

/* Zero in any field means its default. */
typedef struct gf_rsf_config {
    int method;          /* gf_rsf_method; default GF_RSF_DOPRI5 */
    int steps;           /* RK4: number of steps (default 256); DOPRI5: max accepted steps
                            (default 4096) */
    gf_real rtol, atol;  /* DOPRI5 tolerances (default 1e-13, 1e-15; float: 1e-6, 1e-7) */
    gf_real shoot_tol;   /* target |psi_bar(theta_w) - psi_bar_w| (default 1e-14; float 1e-6) */
    int max_shoot_iter;  /* secant/bisection iterations (default 200) */
    int scan_points;     /* gamma(0) values tried in the bracketing scan (default 200) */
} gf_rsf_config;

typedef struct gf_rsf {
    gf_rsf_params par;
    gf_real psi_bar_w;     /* the wall value (2.26) the shooting hit */
    gf_real gamma0;        /* gamma(0), (4.50) */
    gf_real gamma_w;       /* gamma(theta_w) */
    gf_real residual;      /* psi_bar(theta_w) - psi_bar_w reached */
    int shoot_iterations;  /* secant/bisection iterations after the scan */
    int integrations;      /* ODE integrations in all (scan + shooting) */
    int nknots;            /* dense-output knots (accepted steps + 1) */
    int max_knots;         /* capacity of the knot arrays */
    gf_real *theta, *psi_bar, *gamma, *dpsi_bar, *dgamma; /* knots: values and slopes */
    /* internal */
    void *mem_;
    gf_allocator alloc_;
    char why[128];         /* reason of the last failure ("" on success) */
} gf_rsf;

/* Right-hand sides (4.51), (4.52): d psi_bar/d theta and d gamma/d theta. */
GFDEF void gf_rsf_rhs(const gf_rsf_params *par, gf_real theta, gf_real psi_bar, gf_real gamma,
                      gf_real *dpsi_bar, gf_real *dgamma);

/* Ask, then fill: bytes needed for the knot arrays under cfg; then solve into caller memory. */
GFDEF gf_status gf_rsf_workspace_size(const gf_rsf_params *par, const gf_rsf_config *cfg,
                                      size_t *bytes);
GFDEF gf_status gf_rsf_init(const gf_rsf_params *par, const gf_rsf_config *cfg, void *buf,
                            size_t bytes, gf_rsf *rsf);
/* Convenience: allocate with `alloc` (NULL = malloc) and solve; release with gf_rsf_destroy. */
GFDEF gf_status gf_rsf_create(const gf_rsf_params *par, const gf_rsf_config *cfg,
                              const gf_allocator *alloc, gf_rsf *rsf);
GFDEF void gf_rsf_destroy(gf_rsf *rsf);

/* Dense output at 0 <= theta <= theta_w (cubic Hermite on the accepted steps). */
GFDEF gf_status gf_rsf_eval(const gf_rsf *rsf, gf_real theta, gf_real *psi_bar, gf_real *gamma);

/* Polar stresses (4.47)-(4.50) at (r, theta) for unit weight rho_g = rho*g (tension positive). */
GFDEF gf_status gf_rsf_polar_stress(const gf_rsf *rsf, gf_real r, gf_real theta, gf_real rho_g,
                                    gf_real *s_rr, gf_real *s_tt, gf_real *s_rt);

/* Cartesian point and stress state (4.56): x = r cos theta, y = r sin theta,
   p = r rho_g gamma / sin phi, psi = psi_bar + theta. */
GFDEF gf_status gf_rsf_point(const gf_rsf *rsf, gf_real r, gf_real theta, gf_real rho_g,
                             gf_real *x, gf_real *y, gf_real *p, gf_real *psi);

/* The beta-characteristic (4.55) from the axis point r0 (theta = 0) to the wall at the n+1 angles
   theta_i = i theta_w / n (n >= 1): r_i by composite Simpson with `panels` (even; 0 = 8) panels
   per node gap. theta and r have n+1 entries. */
GFDEF gf_status gf_rsf_beta_line(const gf_rsf *rsf, gf_real r0, int n, int panels,
                                 gf_real *theta, gf_real *r);

/* Radial velocity (4.72), v_r = h(theta)/r, v_theta = 0, normalised so that h(0) = -1 (C = -1),
   at the m given angles (any order), by composite Simpson with `panels` (even; 0 = 8) panels per
   unit interval [0, theta] split evenly. Exact for dilatancy nu = 0 only. */
GFDEF gf_status gf_rsf_velocity_h(const gf_rsf *rsf, int m, const gf_real *theta, int panels,
                                  gf_real *h);

/* The built-in check at the wall: tau/sigma_n = |s_rt/s_tt| (= tan phi_w) and
   sigma_n/(rho g r) = -s_tt/(rho g r) at theta_w (compression positive in this ratio). */
GFDEF gf_status gf_rsf_wall_ratios(const gf_rsf *rsf, gf_real *tau_over_sigma_n,
                                   gf_real *sigma_n_over_rho_g_r);

/* END SECTION: RADIAL STRESS FIELD declarations */

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_H */

/* ============================================================================================
   IMPLEMENTATION
   ========================================================================================= */
#if defined(GRANFLOW_IMPLEMENTATION) && !defined(GRANFLOW_IMPL_INCLUDED)
#define GRANFLOW_IMPL_INCLUDED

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

/* Write a reason into a caller's why[128] buffer (NULL allowed). Pass floats as (double). */
GF__PRIVATE void gf__why(char *why, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
GF__PRIVATE void gf__why(char *why, const char *fmt, ...) {
    va_list ap;
    if (!why) return;
    va_start(ap, fmt);
    vsnprintf(why, 128, fmt, ap);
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

/* ===== END SECTION: CONSTITUTIVE implementation ===== */

/* =============================================================================================
   BEGIN SECTION: RADIAL STRESS FIELD implementation
   ========================================================================================== */

/* END SECTION: RADIAL STRESS FIELD implementation */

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
