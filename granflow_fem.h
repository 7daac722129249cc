/* granflow_fem.h - v0.1.0 - public domain / MIT - finite elements for silo filling and discharge

   Finite elements of thesis ch. 5: 4-node quadrilaterals for the static (filling) and dynamic
   (discharge) states of a silo with Coulomb wall friction and the viscous elasto-plastic
   double-shearing model, with its own dense, banded and skyline storage and solvers.
   Includes granflow.h.

   DO THIS
   -------
     #define GRANFLOW_IMPLEMENTATION      in exactly ONE C or C++ file
     #include "granflow_fem.h"

   (The module is being written; see the issue tracker. Only its conventions are fixed here.)

   CONVENTIONS: those of granflow.h; silo: x horizontal from the axis of symmetry, y vertical up,
   bin of half-width b above a symmetric hopper; the mesh covers the half x >= 0. SI units.
*/
#ifndef GRANFLOW_FEM_H
#define GRANFLOW_FEM_H
#include "granflow.h"
#if !defined(GRANFLOW_VERSION) || GRANFLOW_VERSION < 100
#error "granflow_fem.h needs granflow.h version 0.1.0 or newer next to it"
#endif
#ifdef __cplusplus
extern "C" {
#endif

/* =============================================================================================
   BEGIN SECTION: LINEAR ALGEBRA declarations (dense, banded, skyline storage; RCM; export)
   ========================================================================================== */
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
    char why[128];    /* reason of the last failure */
} gf_fem_pattern;

/* Ask, then fill: bytes for n equations; init on a caller buffer (aligned for int). Every
   equation starts coupled only to itself. */
GFDEF gf_status gf_fem_pattern_workspace_size(int n, size_t *bytes);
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
typedef struct gf_fem_matrix_desc {
    int storage;                    /* gf_fem_storage; 0 = skyline */
    int symmetric;                  /* nonzero: values symmetric. Skyline stores one triangle and
                                       factors LDL^T; dense/banded store both (LU). Assembly then
                                       reads only entries with eq[a] <= eq[b] of an element. */
    const gf_fem_pattern *pattern;  /* sizes the storage; NULL allowed for dense (use n) and
                                       banded (use n and bandwidth) */
    int n;                          /* used only when pattern == NULL */
    int bandwidth;                  /* banded without a pattern: kl = ku = bandwidth */
    gf_real pivot_tol;              /* a pivot with |p| <= pivot_tol * max|A| is "zero":
                                       GF_ESINGULAR naming the equation. 0 = default
                                       100 * GF_REAL_EPSILON. A negative value disables the guard
                                       (only exact zeros then fail). */
} gf_fem_matrix_desc;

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
    double flops;         /* floating-point operations spent (estimate for dense/banded) */
} gf_fem_factor_info;

typedef struct gf_fem_matrix {
    int storage;          /* GF_FEM_DENSE, GF_FEM_BANDED or GF_FEM_SKYLINE */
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
    char why[128];        /* reason of the last failure ("" on success) */
} gf_fem_matrix;

/* Ask, then fill: bytes for the storage desc describes; init on a caller buffer (aligned for
   double, e.g. from malloc); GF_ETOOSMALL if bytes is short. The matrix starts zero and keeps
   no pointer to the pattern. */
GFDEF gf_status gf_fem_matrix_workspace_size(const gf_fem_matrix_desc *desc, size_t *bytes);
GFDEF gf_status gf_fem_matrix_init(const gf_fem_matrix_desc *desc, void *buf, size_t bytes,
                                   gf_fem_matrix *m);
/* Convenience: allocate with alloc (NULL = malloc); release with gf_fem_matrix_destroy. */
GFDEF gf_status gf_fem_matrix_create(const gf_fem_matrix_desc *desc, const gf_allocator *alloc,
                                     gf_fem_matrix *m);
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
/* Solve A x = b with the factors (b and x may alias). GF_ENONFINITE if b or x is not finite. */
GFDEF gf_status gf_fem_matrix_solve(const gf_fem_matrix *m, const gf_real *b, gf_real *x);
/* nrhs right-hand sides stored one after another (column k at b + k*n); b and x may alias. */
GFDEF gf_status gf_fem_matrix_solve_many(const gf_fem_matrix *m, int nrhs, const gf_real *b,
                                         gf_real *x);

/* ---- export (unfactored matrices) -----------------------------------------------------------
   Nonzero stored entries (diagonal always), both triangles for symmetric storage, row by row.
   Pass NULL arrays to count only (*nnz). cap = room in the arrays; GF_ETOOSMALL if short. */
GFDEF gf_status gf_fem_matrix_triplets(const gf_fem_matrix *m, size_t cap, int *row, int *col,
                                       gf_real *val, size_t *nnz);
/* CSR: row_ptr (n+1 entries), col/val (cap entries), columns ascending within a row. */
GFDEF gf_status gf_fem_matrix_csr(const gf_fem_matrix *m, size_t cap, size_t *row_ptr, int *col,
                                  gf_real *val, size_t *nnz);
/* Matrix Market "coordinate real general" text, 1-based, values %.17g, streamed through
   put(text, len, user) (return nonzero to stop: GF_EINVAL); e.g. a wrapper of fwrite. The
   library does no IO itself. */
typedef int (*gf_fem_put_fn)(const char *text, size_t len, void *user);
GFDEF gf_status gf_fem_matrix_write_mm(const gf_fem_matrix *m, gf_fem_put_fn put, void *user);
/* The same into a caller buffer (NUL-terminated); buf NULL or too small: *len = bytes needed
   (without the NUL) and GF_ETOOSMALL (NULL buf: GF_OK). */
GFDEF gf_status gf_fem_matrix_format_mm(const gf_fem_matrix *m, char *buf, size_t cap,
                                        size_t *len);

/* ---- reverse Cuthill-McKee -------------------------------------------------------------------
   Renumbers the vertices of a mesh graph (nodes, or DOFs) given by element connectivity:
   two vertices are adjacent if an element holds both. Each connected component is started at a
   pseudo-peripheral vertex (George & Liu: repeated BFS from a minimum-degree vertex of the
   deepest level), Cuthill-McKee BFS visiting neighbours by increasing degree, then reversed.
   The profile is that of the DOF matrix with dofs_per_node equations per vertex numbered
   eq = dofs_per_node * vertex + k. RCM usually, not always, shrinks the profile: keep_better
   returns the identity when the input order is already better. */
typedef struct gf_fem_rcm_desc {
    int nverts;        /* vertices 0..nverts-1 */
    int nel;           /* elements */
    int npe;           /* vertices per element (connectivity row length) */
    const int *conn;   /* nel x npe row-major; negative entries skipped */
    int dofs_per_node; /* for the profile report; 0 = 1 */
    int keep_better;   /* nonzero: return the identity if it has the smaller profile */
} gf_fem_rcm_desc;

typedef struct gf_fem_rcm_report {
    size_t profile_before, profile_after; /* DOF profile (see gf_fem_pattern_profile) */
    double flops_before, flops_after;     /* sum of DOF column heights^2 */
    int bandwidth_before, bandwidth_after; /* DOF half-bandwidth */
    int components;                       /* connected components (isolated vertices count) */
    char why[128];
} gf_fem_rcm_report;

GFDEF gf_status gf_fem_rcm_workspace_size(const gf_fem_rcm_desc *d, size_t *bytes);
/* new_of_old[v] = the new number of vertex v (a permutation of 0..nverts-1). rep may be NULL. */
GFDEF gf_status gf_fem_rcm(const gf_fem_rcm_desc *d, void *work, size_t bytes, int *new_of_old,
                           gf_fem_rcm_report *rep);
/* The same with workspace from alloc (NULL = malloc), freed before return. */
GFDEF gf_status gf_fem_rcm_alloc(const gf_fem_rcm_desc *d, const gf_allocator *alloc,
                                 int *new_of_old, gf_fem_rcm_report *rep);
/* Profile of the DOF matrix of a graph under a vertex numbering (NULL = identity). */
GFDEF gf_status gf_fem_rcm_profile(const gf_fem_rcm_desc *d, const int *new_of_old, void *work,
                                   size_t bytes, size_t *profile, double *flops, int *bandwidth);

/* ===== END SECTION: LINEAR ALGEBRA declarations ===== */

/* =============================================================================================
   BEGIN SECTION: ELEMENTS AND STATIC SILO declarations (mesh, Q4, constitutive, walls, filling)
   ========================================================================================== */

/* ===== END SECTION: ELEMENTS AND STATIC SILO declarations ===== */

/* =============================================================================================
   BEGIN SECTION: DISCHARGE declarations (dynamic viscous elasto-plastic flow)
   ========================================================================================== */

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
GFDEF gf_status gf_fem_pattern_workspace_size(int n, size_t *bytes) {
    if (!bytes) return GF_EINVAL;
    *bytes = 0;
    if (n < 1) return GF_EINVAL;
    if (!gf_size_mul((size_t)n, sizeof(int), bytes)) return GF_EINVAL;
    return GF_OK;
}

GFDEF gf_status gf_fem_pattern_init(int n, void *buf, size_t bytes, gf_fem_pattern *p) {
    size_t need;
    int j;
    if (!p) return GF_EINVAL;
    memset(p, 0, sizeof *p);
    if (gf_fem_pattern_workspace_size(n, &need) != GF_OK) {
        gf__why(p->why, "n = %d: need at least one equation", n);
        return GF_EINVAL;
    }
    if (!buf || gf__la_misaligned(buf)) {
        gf__why(p->why, "buf is NULL or not aligned to 8 bytes");
        return GF_EINVAL;
    }
    if (bytes < need) {
        gf__why(p->why, "bytes = %lu < %lu needed for n = %d", (unsigned long)bytes,
                (unsigned long)need, n);
        return GF_ETOOSMALL;
    }
    p->n = n;
    p->first = (int *)buf;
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
    if (gf_fem_pattern_workspace_size(n, &bytes) != GF_OK) {
        gf__why(p->why, "n = %d: need at least one equation", n);
        return GF_EINVAL;
    }
    buf = gf_alloc(alloc, bytes);
    if (!buf) {
        gf__why(p->why, "allocation of %lu bytes failed", (unsigned long)bytes);
        return GF_ENOMEM;
    }
    st = gf_fem_pattern_init(n, buf, bytes, p);
    if (st != GF_OK) {
        gf_free(alloc, buf);
        return st;
    }
    p->mem_ = buf;
    if (alloc) p->alloc_ = *alloc;
    return GF_OK;
}

GFDEF void gf_fem_pattern_destroy(gf_fem_pattern *p) {
    if (!p) return;
    if (p->mem_) gf_free(&p->alloc_, p->mem_);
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
    int storage, symmetric, n, bw;
    size_t nreal;    /* reals in the value arrays together */
    size_t profile;  /* skyline: sum of heights */
    gf_real tol;
} gf__la_shape;

GF__PRIVATE gf_status gf__la_shape_of(const gf_fem_matrix_desc *d, gf__la_shape *s, size_t *bytes,
                                      char *why) {
    size_t b = 0;
    memset(s, 0, sizeof *s);
    if (!d) {
        gf__why(why, "desc is NULL");
        return GF_EINVAL;
    }
    s->storage = d->storage == GF_FEM_STORAGE_DEFAULT ? GF_FEM_SKYLINE : d->storage;
    s->symmetric = d->symmetric != 0;
    if (s->storage != GF_FEM_DENSE && s->storage != GF_FEM_BANDED && s->storage != GF_FEM_SKYLINE) {
        gf__why(why, "desc.storage = %d is not a gf_fem_storage", d->storage);
        return GF_EINVAL;
    }
    if (d->pattern) {
        if (!d->pattern->first || d->pattern->n < 1) {
            gf__why(why, "desc.pattern is not initialised");
            return GF_EINVAL;
        }
        s->n = d->pattern->n;
        s->bw = d->pattern->bandwidth;
    } else {
        if (s->storage == GF_FEM_SKYLINE) {
            gf__why(why, "skyline storage needs desc.pattern");
            return GF_EINVAL;
        }
        s->n = d->n;
        s->bw = s->storage == GF_FEM_BANDED ? d->bandwidth : 0;
        if (s->n < 1 || s->bw < 0 || s->bw >= s->n) {
            gf__why(why, "desc.n = %d, desc.bandwidth = %d: need n >= 1, 0 <= bandwidth < n",
                    d->n, d->bandwidth);
            return GF_EINVAL;
        }
    }
    if (!(d->pivot_tol == d->pivot_tol)) {
        gf__why(why, "desc.pivot_tol is NaN");
        return GF_EINVAL;
    }
    s->tol = d->pivot_tol == GF_R(0.0) ? GF_R(100.0) * GF_REAL_EPSILON
             : d->pivot_tol < GF_R(0.0) ? GF_R(0.0) : d->pivot_tol;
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

GFDEF gf_status gf_fem_matrix_workspace_size(const gf_fem_matrix_desc *desc, size_t *bytes) {
    gf__la_shape s;
    if (!bytes) return GF_EINVAL;
    *bytes = 0;
    return gf__la_shape_of(desc, &s, bytes, NULL);
}

GFDEF gf_status gf_fem_matrix_init(const gf_fem_matrix_desc *desc, void *buf, size_t bytes,
                                   gf_fem_matrix *m) {
    gf__la_shape s;
    size_t need, b;
    char *p = (char *)buf;
    gf_status st;
    if (!m) return GF_EINVAL;
    memset(m, 0, sizeof *m);
    st = gf__la_shape_of(desc, &s, &need, m->why);
    if (st != GF_OK) return st;
    if (!buf || gf__la_misaligned(buf)) {
        gf__why(m->why, "buf is NULL or not aligned to 8 bytes");
        return GF_EINVAL;
    }
    if (bytes < need) {
        gf__why(m->why, "bytes = %lu < %lu needed", (unsigned long)bytes, (unsigned long)need);
        return GF_ETOOSMALL;
    }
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
        const int *first = desc->pattern->first;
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

GFDEF gf_status gf_fem_matrix_create(const gf_fem_matrix_desc *desc, const gf_allocator *alloc,
                                     gf_fem_matrix *m) {
    size_t bytes;
    void *buf;
    gf_status st;
    gf__la_shape s;
    if (!m) return GF_EINVAL;
    memset(m, 0, sizeof *m);
    st = gf__la_shape_of(desc, &s, &bytes, m->why);
    if (st != GF_OK) return st;
    buf = gf_alloc(alloc, bytes);
    if (!buf) {
        gf__why(m->why, "allocation of %lu bytes failed", (unsigned long)bytes);
        return GF_ENOMEM;
    }
    st = gf_fem_matrix_init(desc, buf, bytes, m);
    if (st != GF_OK) {
        gf_free(alloc, buf);
        return st;
    }
    m->mem_ = buf;
    if (alloc) m->alloc_ = *alloc;
    return GF_OK;
}

GFDEF void gf_fem_matrix_destroy(gf_fem_matrix *m) {
    if (!m) return;
    if (m->mem_) gf_free(&m->alloc_, m->mem_);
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
            const gf_real *col = m->a + (size_t)j * (size_t)m->ldab + (size_t)(m->kl + m->ku - j);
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
            col = m->a + (size_t)j * (size_t)m->ldab + (size_t)(m->kl + m->ku - j);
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
            if (lik != GF_R(0.0))
                for (j = k + 1; j < n; ++j) ri[j] -= lik * rk[j];
        }
    }
    f->growth = f->anorm > GF_R(0.0) ? umax / f->anorm : GF_R(0.0);
    f->flops = 2.0 / 3.0 * (double)n * (double)n * (double)n;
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
   contiguous memory (column i of U / row i of L share the offsets of column j): no index
   arithmetic in the inner loop, and the loops stay inside the envelope. */
GF__PRIVATE gf_status gf__la_sky_lu(gf_fem_matrix *m, gf_fem_factor_info *f) {
    int n = m->n, i, j;
    const int *first = m->first;
    const size_t *off = m->off;
    gf_real *u = m->u, *l = m->l;
    double flops = 0.0;
    for (j = 0; j < n; ++j) {
        int fj = first[j];
        gf_real *uj = u + off[j], *lj = l + off[j];
        gf_status st;
        if (fj < j) lj[fj] /= u[off[fj] + (size_t)fj];
        for (i = fj + 1; i < j; ++i) {
            int fi = first[i], k0 = fi > fj ? fi : fj, len = i - k0, k;
            const gf_real *ui = u + off[i], *li = l + off[i];
            gf_real su0 = GF_R(0.0), su1 = GF_R(0.0), sl0 = GF_R(0.0), sl1 = GF_R(0.0);
            /* the two dot products share k: four streams, one loop */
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
            lj[i] = (lj[i] - (sl0 + sl1)) / ui[i];
            flops += 4.0 * (double)len + 1.0;
        }
        uj[j] -= gf__la_dot(lj + fj, uj + fj, j - fj);
        flops += 2.0 * (double)(j - fj);
        st = gf__la_pivot(m, f, j, uj[j]);
        if (st != GF_OK) return st;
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
   Column i holds L^T (unit, above its diagonal) and d_i on the diagonal. */
GF__PRIVATE gf_status gf__la_sky_ldlt(gf_fem_matrix *m, gf_fem_factor_info *f) {
    int n = m->n, i, j;
    const int *first = m->first;
    const size_t *off = m->off;
    gf_real *u = m->u;
    double flops = 0.0;
    gf_real gmax = GF_R(0.0);
    for (j = 0; j < n; ++j) {
        int fj = first[j];
        gf_real *uj = u + off[j], d;
        gf_status st;
        for (i = fj + 1; i < j; ++i) {
            int fi = first[i], k0 = fi > fj ? fi : fj;
            uj[i] -= gf__la_dot(u + off[i] + (size_t)k0, uj + k0, i - k0);
            flops += 2.0 * (double)(i - k0);
        }
        d = uj[j];
        for (i = fj; i < j; ++i) {
            gf_real g = uj[i], lij = g / u[off[i] + (size_t)i];
            if (GF_FABS(g) > gmax) gmax = GF_FABS(g);
            uj[i] = lij;
            d -= lij * g;
        }
        flops += 3.0 * (double)(j - fj);
        uj[j] = d;
        if (GF_FABS(d) > gmax) gmax = GF_FABS(d);
        st = gf__la_pivot(m, f, j, d);
        if (st != GF_OK) return st;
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

GFDEF gf_status gf_fem_matrix_solve(const gf_fem_matrix *m, const gf_real *b, gf_real *x) {
    int n, i, j;
    if (!m || !m->a || !b || !x) return GF_EINVAL;
    if (m->factored != 1) {
        gf__why(((gf_fem_matrix *)m)->why, "solve needs a successfully factored matrix");
        return GF_EINVAL;
    }
    n = m->n;
    for (i = 0; i < n; ++i)
        if (!GF_ISFINITE(b[i])) {
            gf__why(((gf_fem_matrix *)m)->why, "b[%d] is not finite", i);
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
            const gf_real *col = ab + (size_t)j * ldab + (size_t)(kv - j); /* col[i] = U(i,j) */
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
            gf__why(((gf_fem_matrix *)m)->why, "x[%d] is not finite (overflow)", i);
            return GF_ENONFINITE;
        }
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_solve_many(const gf_fem_matrix *m, int nrhs, const gf_real *b,
                                         gf_real *x) {
    int k;
    gf_status st;
    if (!m || nrhs < 0 || (nrhs > 0 && (!b || !x))) return GF_EINVAL;
    for (k = 0; k < nrhs; ++k) {
        size_t o = (size_t)k * (size_t)m->n;
        st = gf_fem_matrix_solve(m, b + o, x + o);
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

GF__PRIVATE gf_status gf__la_export_ok(const gf_fem_matrix *m) {
    if (!m || !m->a) return GF_EINVAL;
    if (m->factored) {
        gf__why(((gf_fem_matrix *)m)->why, "export needs the unfactored matrix");
        return GF_EINVAL;
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_triplets(const gf_fem_matrix *m, size_t cap, int *row, int *col,
                                       gf_real *val, size_t *nnz) {
    gf__la_sink s;
    gf_status st = gf__la_export_ok(m);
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
        gf__why(((gf_fem_matrix *)m)->why, "cap = %lu < nnz = %lu", (unsigned long)cap,
                (unsigned long)s.count);
        return GF_ETOOSMALL;
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_matrix_csr(const gf_fem_matrix *m, size_t cap, size_t *row_ptr, int *col,
                                  gf_real *val, size_t *nnz) {
    gf__la_sink s;
    int i;
    gf_status st = gf__la_export_ok(m);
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
        gf__why(((gf_fem_matrix *)m)->why, "cap = %lu < nnz = %lu", (unsigned long)cap,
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

GFDEF gf_status gf_fem_matrix_write_mm(const gf_fem_matrix *m, gf_fem_put_fn put, void *user) {
    gf__la_sink s;
    char line[96];
    int len, i;
    size_t nnz;
    gf_status st = gf__la_export_ok(m);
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
    gf__why(((gf_fem_matrix *)m)->why, "write_mm: the put callback stopped");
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
                                        size_t *len) {
    gf__la_strbuf sb;
    gf_status st;
    if (!len) return GF_EINVAL;
    *len = 0;
    sb.buf = buf;
    sb.cap = cap;
    sb.len = 0;
    st = gf_fem_matrix_write_mm(m, gf__la_put_str, &sb);
    if (st != GF_OK) return st;
    *len = sb.len;
    if (!buf) return GF_OK;
    if (sb.len + 1 > cap) {
        if (cap > 0) buf[0] = '\0';
        gf__why(((gf_fem_matrix *)m)->why, "cap = %lu < %lu + 1 bytes needed",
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

GF__PRIVATE gf_status gf__rcm_check(const gf_fem_rcm_desc *d, char *why) {
    if (!d) return GF_EINVAL;
    if (d->nverts < 1 || d->nel < 0 || d->npe < 0 || (d->nel > 0 && d->npe > 0 && !d->conn) ||
        d->dofs_per_node < 0) {
        gf__why(why, "rcm: nverts = %d, nel = %d, npe = %d, dofs_per_node = %d or conn NULL",
                d->nverts, d->nel, d->npe, d->dofs_per_node);
        return GF_EINVAL;
    }
    return GF_OK;
}

GFDEF gf_status gf_fem_rcm_workspace_size(const gf_fem_rcm_desc *d, size_t *bytes) {
    size_t b = 0, ninc;
    if (!bytes) return GF_EINVAL;
    *bytes = 0;
    if (gf__rcm_check(d, NULL) != GF_OK) return GF_EINVAL;
    if (!gf_size_mul((size_t)d->nel, (size_t)d->npe, &ninc)) return GF_EINVAL;
    if (!gf__la_grow(&b, (size_t)d->nverts + 1, sizeof(size_t))) return GF_EINVAL;
    if (!gf__la_grow(&b, ninc, sizeof(int))) return GF_EINVAL;
    {
        int k;
        for (k = 0; k < 6; ++k)
            if (!gf__la_grow(&b, (size_t)d->nverts, sizeof(int))) return GF_EINVAL;
    }
    *bytes = b;
    return GF_OK;
}

GF__PRIVATE void gf__rcm_carve(const gf_fem_rcm_desc *d, void *work, gf__rcm_ws *w) {
    char *p = (char *)work;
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
GF__PRIVATE void gf__rcm_profile(const gf_fem_rcm_desc *d, const int *newnum, int *fst,
                                 size_t *profile, double *flops, int *bandwidth) {
    int nv = d->nverts, e, a, k, c;
    size_t dpn = (size_t)(d->dofs_per_node > 0 ? d->dofs_per_node : 1), prof = 0;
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
GF__PRIVATE int gf__rcm_bfs(const gf_fem_rcm_desc *d, gf__rcm_ws *w, const int *num, int root,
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

GFDEF gf_status gf_fem_rcm(const gf_fem_rcm_desc *d, void *work, size_t bytes, int *new_of_old,
                           gf_fem_rcm_report *rep) {
    gf__rcm_ws w;
    size_t need, q;
    int nv, e, a, v, numbered = 0, stamp = 0, comps = 0;
    char dummy[128];
    char *why = rep ? rep->why : dummy;
    if (rep) memset(rep, 0, sizeof *rep);
    if (gf__rcm_check(d, why) != GF_OK) return GF_EINVAL;
    if (!new_of_old) {
        gf__why(why, "rcm: new_of_old is NULL");
        return GF_EINVAL;
    }
    if (gf_fem_rcm_workspace_size(d, &need) != GF_OK) {
        gf__why(why, "rcm: workspace size overflows");
        return GF_EINVAL;
    }
    if (!work || gf__la_misaligned(work)) {
        gf__why(why, "rcm: work is NULL or not aligned to 8 bytes");
        return GF_EINVAL;
    }
    if (bytes < need) {
        gf__why(why, "rcm: bytes = %lu < %lu needed", (unsigned long)bytes, (unsigned long)need);
        return GF_ETOOSMALL;
    }
    nv = d->nverts;
    gf__rcm_carve(d, work, &w);
    /* incidence: vertex -> elements */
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
    /* reverse */
    for (v = 0; v < nv; ++v) new_of_old[w.order[v]] = nv - 1 - v;
    {
        size_t pb, pa;
        double fb, fa;
        int bb, ba;
        gf__rcm_profile(d, NULL, w.queue, &pb, &fb, &bb);
        gf__rcm_profile(d, new_of_old, w.queue, &pa, &fa, &ba);
        if (d->keep_better && pb <= pa) {
            for (v = 0; v < nv; ++v) new_of_old[v] = v;
            pa = pb;
            fa = fb;
            ba = bb;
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

GFDEF gf_status gf_fem_rcm_alloc(const gf_fem_rcm_desc *d, const gf_allocator *alloc,
                                 int *new_of_old, gf_fem_rcm_report *rep) {
    size_t bytes;
    void *buf;
    gf_status st;
    if (rep) memset(rep, 0, sizeof *rep);
    st = gf_fem_rcm_workspace_size(d, &bytes);
    if (st != GF_OK) {
        if (rep) gf__rcm_check(d, rep->why);
        return st;
    }
    buf = gf_alloc(alloc, bytes);
    if (!buf) {
        if (rep) gf__why(rep->why, "rcm: allocation of %lu bytes failed", (unsigned long)bytes);
        return GF_ENOMEM;
    }
    st = gf_fem_rcm(d, buf, bytes, new_of_old, rep);
    gf_free(alloc, buf);
    return st;
}

GFDEF gf_status gf_fem_rcm_profile(const gf_fem_rcm_desc *d, const int *new_of_old, void *work,
                                   size_t bytes, size_t *profile, double *flops, int *bandwidth) {
    size_t need;
    int v;
    if (gf__rcm_check(d, NULL) != GF_OK) return GF_EINVAL;
    if (!gf_size_mul((size_t)d->nverts, sizeof(int), &need)) return GF_EINVAL;
    if (!work || gf__la_misaligned(work)) return GF_EINVAL;
    if (bytes < need) return GF_ETOOSMALL;
    if (new_of_old) { /* must be a permutation: check with the scratch */
        int *mark = (int *)work;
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
    gf__rcm_profile(d, new_of_old, (int *)work, profile, flops, bandwidth);
    return GF_OK;
}

/* ===== END SECTION: LINEAR ALGEBRA implementation ===== */

/* =============================================================================================
   BEGIN SECTION: ELEMENTS AND STATIC SILO implementation
   ========================================================================================== */

/* ===== END SECTION: ELEMENTS AND STATIC SILO implementation ===== */

/* =============================================================================================
   BEGIN SECTION: DISCHARGE implementation
   ========================================================================================== */

/* ===== END SECTION: DISCHARGE implementation ===== */

#ifdef __cplusplus
}
#endif
#endif /* GRANFLOW_IMPLEMENTATION */
/* Licence: see the end of granflow.h (dual MIT / public domain). */
