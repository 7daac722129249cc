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
/* ||b - A x||_inf on the unfactored matrix, optionally the residual vector r (NULL allowed). */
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
