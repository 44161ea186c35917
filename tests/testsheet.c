/* testsheet.c -- see testsheet.h */
#include "testsheet.h"
#include "testutil.h"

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

int testsheet_relax(sheet_sim *s, const unsigned char *hold, const double *f_ext,
                    const sheet_relax_opts *o, sheet_relax_stats *st, const char *what)
{
    ds_err err = {0};
    int rc = sheet_relax(s, hold, f_ext, o, st, &err);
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
