/* linalg_fixtures.h - FE-like test matrices for tests/test_linalg*.c (not part of the kit):
   a structured quad mesh of a silo column (2 DOF/node, bottom fixed), plane-strain Q4
   stiffness, optional mass-like shift and non-symmetric part, assembled densely as the
   reference and element by element into granflow storages. Include after granflow_fem.h and
   gf_test.h. */
#ifndef LINALG_FIXTURES_H
#define LINALG_FIXTURES_H
#include <stdlib.h>

/* ---- structured quad mesh of a silo column: nx x ny Q4 elements, 2 DOF/node ---------------- */
typedef struct mesh {
    int nx, ny, nnode, nel;
    double *x, *y;   /* node coordinates */
    int *conn;       /* nel x 4, counter-clockwise */
    int *node_id;    /* node (i,j) -> node number (numbering under test) */
} mesh;

/* column_wise: number nodes up each vertical line first (bad for a tall silo). */
static void mesh_make(mesh *m, int nx, int ny, int column_wise, double jitter,
                      unsigned long long *seed) {
    int i, j, e = 0;
    m->nx = nx;
    m->ny = ny;
    m->nnode = (nx + 1) * (ny + 1);
    m->nel = nx * ny;
    m->x = (double *)malloc(sizeof(double) * (size_t)m->nnode);
    m->y = (double *)malloc(sizeof(double) * (size_t)m->nnode);
    m->conn = (int *)malloc(sizeof(int) * 4 * (size_t)m->nel);
    m->node_id = (int *)malloc(sizeof(int) * (size_t)m->nnode);
    for (j = 0; j <= ny; ++j)
        for (i = 0; i <= nx; ++i) {
            int id = column_wise ? i * (ny + 1) + j : j * (nx + 1) + i;
            double dx = (i > 0 && i < nx) ? jitter * (gft_rand(seed) - 0.5) : 0.0;
            double dy = (j > 0 && j < ny) ? jitter * (gft_rand(seed) - 0.5) : 0.0;
            m->node_id[j * (nx + 1) + i] = id;
            m->x[id] = (double)i + dx;
            m->y[id] = (double)j + dy;
        }
    for (j = 0; j < ny; ++j)
        for (i = 0; i < nx; ++i) {
            int *c = m->conn + 4 * e++;
            c[0] = m->node_id[j * (nx + 1) + i];
            c[1] = m->node_id[j * (nx + 1) + i + 1];
            c[2] = m->node_id[(j + 1) * (nx + 1) + i + 1];
            c[3] = m->node_id[(j + 1) * (nx + 1) + i];
        }
}

static void mesh_free(mesh *m) {
    free(m->x);
    free(m->y);
    free(m->conn);
    free(m->node_id);
}

/* Plane-strain Q4 stiffness, 2x2 Gauss (E = 1, nu = 0.3), DOF order (u0,v0,u1,v1,...). */
static void q4_stiffness(const double *xe, const double *ye, double ke[64]) {
    const double nu = 0.3, c = 1.0 / ((1.0 + nu) * (1.0 - 2.0 * nu));
    const double D[3][3] = {{c * (1 - nu), c * nu, 0}, {c * nu, c * (1 - nu), 0},
                            {0, 0, c * (1 - 2 * nu) / 2}};
    const double xi[4] = {-1, 1, 1, -1}, et[4] = {-1, -1, 1, 1}, g = 0.5773502691896257;
    int gp, a, b, r, s;
    memset(ke, 0, sizeof(double) * 64);
    for (gp = 0; gp < 4; ++gp) {
        double p = xi[gp] * g, q = et[gp] * g, dxi[4], det[4], J[4], dj, B[3][8];
        for (a = 0; a < 4; ++a) {
            dxi[a] = 0.25 * xi[a] * (1 + et[a] * q);
            det[a] = 0.25 * et[a] * (1 + xi[a] * p);
        }
        J[0] = J[1] = J[2] = J[3] = 0;
        for (a = 0; a < 4; ++a) {
            J[0] += dxi[a] * xe[a];
            J[1] += dxi[a] * ye[a];
            J[2] += det[a] * xe[a];
            J[3] += det[a] * ye[a];
        }
        dj = J[0] * J[3] - J[1] * J[2];
        memset(B, 0, sizeof B);
        for (a = 0; a < 4; ++a) {
            double nx = (J[3] * dxi[a] - J[1] * det[a]) / dj;
            double ny = (-J[2] * dxi[a] + J[0] * det[a]) / dj;
            B[0][2 * a] = nx;
            B[1][2 * a + 1] = ny;
            B[2][2 * a] = ny;
            B[2][2 * a + 1] = nx;
        }
        for (a = 0; a < 8; ++a)
            for (b = 0; b < 8; ++b) {
                double sum = 0;
                for (r = 0; r < 3; ++r)
                    for (s = 0; s < 3; ++s) sum += B[r][a] * D[r][s] * B[s][b];
                ke[8 * a + b] += sum * dj;
            }
    }
}

/* The FE-like system of a mesh: equation numbers from a node numbering (new_of_old, NULL =
   mesh numbering), bottom nodes fixed (eq -1). Element matrices: Q4 stiffness + shift * I
   (mass-like, as M/dt in A = M/dt + ... of sec. 5.6) + nonsym * (random non-symmetric part). */
typedef struct fe_system {
    int n;
    int *eq;         /* nel x 8 */
    double *ke;      /* nel x 64 */
    double *dense;   /* n x n assembled */
} fe_system;

static void fe_make(fe_system *s, const mesh *m, const int *new_of_old, double shift,
                    double nonsym, unsigned long long *seed) {
    int *num = (int *)malloc(sizeof(int) * (size_t)m->nnode), *order;
    int v, e, a, b, k = 0;
    order = (int *)malloc(sizeof(int) * (size_t)m->nnode);
    for (v = 0; v < m->nnode; ++v) order[new_of_old ? new_of_old[v] : v] = v;
    for (v = 0; v < m->nnode; ++v) { /* free DOFs numbered in the node order */
        int node = order[v];
        if (m->y[node] == 0.0) {
            num[node] = -1;
        } else {
            num[node] = k;
            k += 2;
        }
    }
    s->n = k;
    s->eq = (int *)malloc(sizeof(int) * 8 * (size_t)m->nel);
    s->ke = (double *)malloc(sizeof(double) * 64 * (size_t)m->nel);
    s->dense = (double *)calloc((size_t)k * (size_t)k, sizeof(double));
    for (e = 0; e < m->nel; ++e) {
        double xe[4], ye[4], *ke = s->ke + 64 * e;
        int *eq = s->eq + 8 * e;
        for (a = 0; a < 4; ++a) {
            int nd = m->conn[4 * e + a];
            xe[a] = m->x[nd];
            ye[a] = m->y[nd];
            eq[2 * a] = num[nd] < 0 ? -1 : num[nd];
            eq[2 * a + 1] = num[nd] < 0 ? -1 : num[nd] + 1;
        }
        q4_stiffness(xe, ye, ke);
        for (a = 0; a < 8; ++a) {
            ke[9 * a] += shift;
            for (b = 0; b < 8; ++b) ke[8 * a + b] += nonsym * (gft_rand(seed) - 0.5);
        }
        for (a = 0; a < 8; ++a)
            for (b = 0; b < 8; ++b)
                if (eq[a] >= 0 && eq[b] >= 0)
                    s->dense[(size_t)eq[a] * (size_t)k + (size_t)eq[b]] += ke[8 * a + b];
    }
    free(num);
    free(order);
}

static void fe_free(fe_system *s) {
    free(s->eq);
    free(s->ke);
    free(s->dense);
}

static gf_status fe_pattern(const fe_system *s, const mesh *m, gf_fem_pattern *p) {
    gf_status st = gf_fem_pattern_create(s->n, NULL, p);
    if (st != GF_OK) return st;
    return gf_fem_pattern_add_elements(p, m->nel, 8, s->eq);
}

/* Assemble the element matrices into storage (converted to gf_real). */
static gf_status fe_assemble(const fe_system *s, const mesh *m, gf_fem_matrix *A) {
    int e, a;
    gf_real ke[64];
    gf_status st;
    for (e = 0; e < m->nel; ++e) {
        for (a = 0; a < 64; ++a) ke[a] = (gf_real)s->ke[64 * e + a];
        st = gf_fem_matrix_add_element(A, 8, s->eq + 8 * e, ke);
        if (st != GF_OK) return st;
    }
    return GF_OK;
}

static double rel_diff(const gf_real *x, const gf_real *y, int n) {
    double num = 0, den = 0;
    int i;
    for (i = 0; i < n; ++i) {
        double d = fabs((double)x[i] - (double)y[i]);
        if (d > num || d != d) num = d;
        if (fabs((double)y[i]) > den) den = fabs((double)y[i]);
    }
    return den > 0 ? num / den : num;
}

#endif
