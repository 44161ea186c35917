/* testsheet.c -- see testsheet.h */
#include "testsheet.h"
#include "testutil.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *testsheet_path(int fine)
{
    return fine ? "meshes/sheet_fine.msh" : "meshes/sheet_coarse.msh";
}

const char *testsheet_name(int fine) { return fine ? "fine" : "coarse"; }

ds_params testsheet_params(int protocol, int lateral, int fine)
{
    ds_params p;
    params_defaults(&p);
    p.protocol = protocol;
    p.lateral = lateral;
    snprintf(p.sheet_mesh, sizeof p.sheet_mesh, "%s", testsheet_path(fine));
    return p;
}

int testsheet_open(sheet_sim *s, int protocol, int lateral, int fine)
{
    ds_params p = testsheet_params(protocol, lateral, fine);
    ds_err err = {0};
    if (sheet_sim_init(s, &p, &err) != DS_OK) {
        check(0, "sheet_sim_init", "%s", err.msg);
        return 0;
    }
    return 1;
}

/* the solvers of the open sheets (a test has a few at a time) */
enum { MAX_SOLVERS = 8 };
static struct {
    sheet_sim *s;
    sheet_solver w;
} solvers[MAX_SOLVERS];

sheet_solver *testsheet_solver(sheet_sim *s)
{
    int free_slot = -1;
    for (int k = 0; k < MAX_SOLVERS; k++) {
        if (solvers[k].s == s)
            return &solvers[k].w;
        if (!solvers[k].s && free_slot < 0)
            free_slot = k;
    }
    ds_err err = {0};
    if (free_slot < 0 || sheet_solver_init(&solvers[free_slot].w, s, SPARSE_CHOL_DEFAULT, &err) != DS_OK) {
        check(0, "testsheet_solver", "no solver: %s", free_slot < 0 ? "too many" : err.msg);
        return NULL;
    }
    solvers[free_slot].s = s;
    return &solvers[free_slot].w;
}

void testsheet_close(sheet_sim *s)
{
    for (int k = 0; k < MAX_SOLVERS; k++)
        if (solvers[k].s == s) {
            sheet_solver_free(&solvers[k].w);
            solvers[k].s = NULL;
        }
    sheet_sim_free(s);
}

int testsheet_relax(sheet_sim *s, const unsigned char *hold, const double *f_ext,
                    const sheet_relax_opts *o, sheet_relax_stats *st, const char *what)
{
    ds_err err = {0};
    sheet_solver *w = testsheet_solver(s);
    if (!w)
        return 0;
    int rc = sheet_relax(w, hold, f_ext, o, st, &err);
    if (rc != DS_OK)
        check(0, what, "sheet_relax: %s", err.msg);
    return rc == DS_OK;
}

int testsheet_nearest_vertex(const sheet_sim *s, double X, double Y)
{
    int best = 0;
    for (int v = 1; v < s->nv; v++) {
        double d = hypot(s->x_ref[3 * v] - X, s->x_ref[3 * v + 1] - Y);
        if (d < hypot(s->x_ref[3 * best] - X, s->x_ref[3 * best + 1] - Y))
            best = v;
    }
    return best;
}

int testsheet_refine(const mesh *m, mesh *r)
{
    const int nv = m->nv + m->ne, nt = 4 * m->nt;
    double *x = malloc(sizeof(double) * 3 * nv);
    int *tri = malloc(sizeof(int) * 3 * nt);
    memcpy(x, m->x0, sizeof(double) * 3 * m->nv);
    for (int e = 0; e < m->ne; e++)
        for (int d = 0; d < 3; d++)
            x[3 * (m->nv + e) + d] =
                0.5 * (m->x0[3 * m->edge[2 * e] + d] + m->x0[3 * m->edge[2 * e + 1] + d]);
    for (int t = 0; t < m->nt; t++) {
        const int *v = m->tri + 3 * t;
        int mid[3];
        for (int k = 0; k < 3; k++)
            mid[k] = m->nv + m->tri_edge[3 * t + k]; /* between v[k] and v[k+1] */
        int sub[4][3] = {{v[0], mid[0], mid[2]}, {mid[0], v[1], mid[1]},
                         {mid[2], mid[1], v[2]}, {mid[0], mid[1], mid[2]}};
        memcpy(tri + 12 * t, sub, sizeof sub);
    }
    ds_err err = {0};
    int rc = mesh_from_arrays(r, MESH_SHEET, nv, x, nt, tri, NULL, &err);
    if (rc != DS_OK)
        check(0, "testsheet_refine", "%s", err.msg);
    free(x);
    free(tri);
    return rc == DS_OK;
}

typedef struct matvec_ctx {
    const double *v;
    double *Hv;
} matvec_ctx;

static void matvec_sink(void *ctx, int nvert, const int *verts, const double *He)
{
    matvec_ctx *mv = ctx;
    const int ne = 3 * nvert;
    for (int a = 0; a < nvert; a++)
        for (int c = 0; c < 3; c++) {
            double sum = 0.0;
            for (int b = 0; b < nvert; b++)
                for (int d = 0; d < 3; d++)
                    sum += He[ne * (3 * a + c) + 3 * b + d] * mv->v[3 * verts[b] + d];
            mv->Hv[3 * verts[a] + c] += sum;
        }
}

void testsheet_hessian_times(const sheet_sim *s, const double *x, const double *v, double *Hv)
{
    memset(Hv, 0, (size_t)3 * s->nv * sizeof *Hv);
    matvec_ctx mv = {v, Hv};
    sheet_newton_elements(s, x, 0, matvec_sink, &mv);
}

typedef struct dense_ctx {
    const unsigned char *fixed;
    int n;
    double *H; /* n x n, column-major = row-major (symmetric) */
} dense_ctx;

static void dense_sink(void *ctx, int nvert, const int *verts, const double *He)
{
    dense_ctx *d = ctx;
    const int ne = 3 * nvert;
    for (int a = 0; a < ne; a++)
        for (int b = 0; b < ne; b++) {
            int i = 3 * verts[a / 3] + a % 3, j = 3 * verts[b / 3] + b % 3;
            if (!d->fixed[i] && !d->fixed[j])
                d->H[(size_t)i * d->n + j] += He[ne * a + b];
        }
}

int testsheet_newton_solve(const sheet_sim *s, double *v)
{
    const int n = 3 * s->nv;
    double *H = calloc((size_t)n * n, sizeof *H);
    if (!H)
        return 0;
    dense_ctx d = {s->fixed, n, H};
    sheet_newton_elements(s, s->x, 0, dense_sink, &d);
    for (int i = 0; i < n; i++)
        if (s->fixed[i]) {
            H[(size_t)i * n + i] = 1.0;
            v[i] = 0.0;
        }
    int info = LAPACKE_dposv(LAPACK_ROW_MAJOR, 'L', n, 1, H, n, v, 1);
    free(H);
    return info == 0;
}
