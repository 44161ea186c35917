/* contact_line.c -- the geometry of the contact line evaluated every time
 * step by the dynamics (include/contact_line.h). */
#include "contact_line.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "small_solve.h"
#include "vec3.h"

/* The vertex of triangle t that is neither a nor b. */
static int opposite_vertex(const mesh *m, int t, int a, int b)
{
    for (int k = 0; k < 3; k++) {
        int v = m->tri[3 * t + k];
        if (v != a && v != b)
            return v;
    }
    return m->tri[3 * t];
}

/* ---- contact line ---- */

void contact_line_edges_free(contact_line_edges *ce)
{
    free(ce->cap_tri);
    free(ce->base_tri);
    free(ce->ring_start);
    free(ce->ring);
    memset(ce, 0, sizeof *ce);
}

/* Mark triangle t as the tag side of contact-line edge k. */
static int claim_edge(const mesh *m, contact_line_edges *ce, int t, int k, ds_err *err)
{
    int *slot = m->tri_tag[t] == MESH_TAG_CAP ? &ce->cap_tri[k]
              : m->tri_tag[t] == MESH_TAG_BASE ? &ce->base_tri[k] : NULL;
    if (!slot)
        return DS_FAIL(err, DS_EINPUT, "contact line: triangle %d at edge (%d,%d) is neither cap nor base",
                       t, m->cl[k], m->cl[(k + 1) % m->ncl]);
    if (*slot >= 0)
        return DS_FAIL(err, DS_EINPUT, "contact line: edge (%d,%d) has two %s triangles (%d, %d)",
                       m->cl[k], m->cl[(k + 1) % m->ncl],
                       m->tri_tag[t] == MESH_TAG_CAP ? "cap" : "base", *slot, t);
    *slot = t;
    return DS_OK;
}

/* One pass over the triangles: every triangle edge joining two consecutive
 * contact-line vertices belongs to the contact-line edge between them. */
static int find_edge_triangles(const mesh *m, const int *pos, contact_line_edges *ce, ds_err *err)
{
    int ncl = m->ncl;
    for (int t = 0; t < m->nt; t++)
        for (int e = 0; e < 3; e++) {
            int ka = pos[m->tri[3 * t + e]], kb = pos[m->tri[3 * t + (e + 1) % 3]];
            if (ka < 0 || kb < 0)
                continue;
            int k = (ka + 1) % ncl == kb ? ka : (kb + 1) % ncl == ka ? kb : -1;
            if (k >= 0)
                DS_TRY(claim_edge(m, ce, t, k, err));
        }
    for (int k = 0; k < ncl; k++)
        if (ce->cap_tri[k] < 0 || ce->base_tri[k] < 0)
            return DS_FAIL(err, DS_EINPUT, "contact line: edge (%d,%d) lacks a %s triangle",
                           m->cl[k], m->cl[(k + 1) % ncl], ce->cap_tri[k] < 0 ? "cap" : "base");
    return DS_OK;
}

/* Growing list of vertex indices. */
typedef struct int_list {
    int n, cap;
    int *v;
} int_list;

static int int_list_push(int_list *l, int v)
{
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 256;
        int *nv = realloc(l->v, (size_t)cap * sizeof *nv);
        if (!nv)
            return 0;
        l->v = nv;
        l->cap = cap;
    }
    l->v[l->n++] = v;
    return 1;
}

/* Append the unmarked vertices of the triangles of tag around vertex v,
 * marking them with stamp. */
static int push_ring(const mesh *m, const int *vt_start, const int *vt, int v, int tag, int stamp,
                     int *mark, int_list *l)
{
    for (int j = vt_start[v]; j < vt_start[v + 1]; j++) {
        if (m->tri_tag[vt[j]] != tag)
            continue;
        for (int c = 0; c < 3; c++) {
            int w = m->tri[3 * vt[j] + c];
            if (mark[w] == stamp)
                continue;
            mark[w] = stamp;
            if (!int_list_push(l, w))
                return 0;
        }
    }
    return 1;
}

/* Vertices within two triangle rings of every contact-line vertex, on the
 * cap side and on the base side separately (the quadratic fits of
 * side_tangent); vertex -> triangle incidence is built here so that only the
 * triangle list of the mesh is needed. */
static int build_side_rings(const mesh *m, contact_line_edges *ce)
{
    int nv = m->nv, ok = 1;
    int *vt_start = calloc((size_t)nv + 1, sizeof *vt_start), *vt = malloc(3 * (size_t)m->nt * sizeof *vt);
    int *mark = malloc((size_t)nv * sizeof *mark);
    ce->ring_start = malloc((2 * (size_t)m->ncl + 1) * sizeof *ce->ring_start);
    int_list l = {0};
    if (!vt_start || !vt || !mark || !ce->ring_start)
        ok = 0;
    for (int t = 0; ok && t < m->nt; t++)
        for (int c = 0; c < 3; c++)
            vt_start[m->tri[3 * t + c] + 1]++;
    for (int v = 0; ok && v < nv; v++) {
        vt_start[v + 1] += vt_start[v];
        mark[v] = -1;
    }
    for (int t = 0; ok && t < m->nt; t++)
        for (int c = 0; c < 3; c++)
            vt[vt_start[m->tri[3 * t + c]]++] = t;
    for (int v = nv; ok && v > 0; v--)
        vt_start[v] = vt_start[v - 1];   /* undo the shift of the filling pass */
    if (ok)
        vt_start[0] = 0;
    for (int slot = 0; ok && slot < 2 * m->ncl; slot++) {
        int v = m->cl[slot / 2], tag = slot % 2 ? MESH_TAG_BASE : MESH_TAG_CAP;
        ce->ring_start[slot] = l.n;
        mark[v] = slot;   /* the vertex itself is not in its ring */
        ok = push_ring(m, vt_start, vt, v, tag, slot, mark, &l);
        for (int j = ce->ring_start[slot], end = l.n; ok && j < end; j++)
            ok = push_ring(m, vt_start, vt, l.v[j], tag, slot, mark, &l);
    }
    if (ok)
        ce->ring_start[2 * m->ncl] = l.n;
    ce->ring = l.v;
    free(vt_start);
    free(vt);
    free(mark);
    return ok;
}

int contact_line_edges_init(const mesh *m, contact_line_edges *ce, ds_err *err)
{
    memset(ce, 0, sizeof *ce);
    if (m->ncl < 3 || !m->cl || !m->tri_tag)
        return DS_FAIL(err, DS_EINPUT, "contact line: mesh has %d contact-line vertices or no tags",
                       m->ncl);
    int *pos = malloc((size_t)m->nv * sizeof *pos);
    ce->cap_tri = malloc((size_t)m->ncl * sizeof *ce->cap_tri);
    ce->base_tri = malloc((size_t)m->ncl * sizeof *ce->base_tri);
    if (!pos || !ce->cap_tri || !ce->base_tri) {
        free(pos);
        contact_line_edges_free(ce);
        return DS_FAIL(err, DS_ENUMERIC, "contact line: out of memory");
    }
    ce->ncl = m->ncl;
    for (int v = 0; v < m->nv; v++)
        pos[v] = -1;
    int rc = DS_OK;
    for (int k = 0; k < m->ncl && rc == DS_OK; k++) {
        int v = m->cl[k];
        ce->cap_tri[k] = ce->base_tri[k] = -1;
        if (v < 0 || v >= m->nv || pos[v] >= 0)
            rc = DS_FAIL(err, DS_EINPUT, "contact line: entry %d (vertex %d) out of range or repeated", k, v);
        else if (m->vclass && m->vclass[v] != VTX_CONTACT)
            rc = DS_FAIL(err, DS_EINPUT, "contact line: vertex %d is not classified as contact", v);
        else
            pos[v] = k;
    }
    if (rc == DS_OK)
        rc = find_edge_triangles(m, pos, ce, err);
    if (rc == DS_OK && !build_side_rings(m, ce))
        rc = DS_FAIL(err, DS_ENUMERIC, "contact line: out of memory for the side rings");
    free(pos);
    if (rc != DS_OK)
        contact_line_edges_free(ce);
    return rc;
}

/* Unit vector from the contact-line edge (a, b) into triangle t, in the
 * plane of t and perpendicular to the edge. */
static void into_triangle(const mesh *m, const double *x, int t, int a, int b, double *u)
{
    double e[3], r[3];
    vsub(x + 3 * b, x + 3 * a, e);
    vnormalize(e);
    vsub(x + 3 * opposite_vertex(m, t, a, b), x + 3 * a, r);
    double s = vdot(r, e);
    for (int i = 0; i < 3; i++)
        u[i] = r[i] - s * e[i];
    vnormalize(u);
}

static double edge_length(const mesh *m, const double *x, int k)
{
    double e[3];
    vsub(x + 3 * m->cl[(k + 1) % m->ncl], x + 3 * m->cl[k], e);
    return vnorm(e);
}

/* Tangent of the contact line at vertex k: derivative of the quadratic
 * through the vertex and its two neighbours (second order also for unequal
 * edges), t ~ l+^2 (x_k - x_k-1) + l-^2 (x_k+1 - x_k). */
static void line_tangent(const mesh *m, const double *x, int k, double *t)
{
    int ncl = m->ncl;
    const double *xm = x + 3 * m->cl[(k + ncl - 1) % ncl], *x0 = x + 3 * m->cl[k],
                 *xp = x + 3 * m->cl[(k + 1) % ncl];
    double dm[3], dp[3];
    vsub(x0, xm, dm);
    vsub(xp, x0, dp);
    double lm2 = vdot(dm, dm), lp2 = vdot(dp, dp);
    for (int i = 0; i < 3; i++)
        t[i] = lp2 * dm[i] + lm2 * dp[i];
    vnormalize(t);
}

/* Unit direction u into one side (0 cap, 1 base) of contact-line vertex k,
 * tangent to that surface and perpendicular to the line tangent t.  Start:
 * the mean direction into the two adjacent triangles of that side (first
 * order: they are chords).  Then the surface over the frame (t, u, n = t x u)
 * is fitted by eta = g_s s + g sigma + A s^2/2 + B s sigma + C sigma^2/2
 * through the vertices within two triangle rings on that side (all on the
 * surface, so the slope g, hence u, becomes second order); the start is kept
 * if the fit is singular. */
static void side_tangent(const mesh *m, const contact_line_edges *ce, const double *x, int k, int side,
                         const double *t, double *u)
{
    int ncl = m->ncl, km = (k + ncl - 1) % ncl;
    const int *tri = side ? ce->base_tri : ce->cap_tri;
    double u1[3], u2[3], n[3];
    into_triangle(m, x, tri[km], m->cl[km], m->cl[k], u1);
    into_triangle(m, x, tri[k], m->cl[k], m->cl[(k + 1) % ncl], u2);
    for (int i = 0; i < 3; i++)
        u[i] = u1[i] + u2[i];
    double p = vdot(u, t);
    for (int i = 0; i < 3; i++)
        u[i] -= p * t[i];
    vnormalize(u);

    const double *x0 = x + 3 * m->cl[k];
    int b = ce->ring_start[2 * k + side], e = ce->ring_start[2 * k + side + 1];
    if (e - b < 6)
        return;
    double hs = 0.0, d[3];
    for (int j = b; j < e; j++) {
        vsub(x + 3 * ce->ring[j], x0, d);
        hs += vnorm(d);
    }
    hs /= e - b;   /* scale the local coordinates to order one */
    vcross(t, u, n);
    double A[25] = {0}, r[5] = {0};
    for (int j = b; j < e; j++) {
        vsub(x + 3 * ce->ring[j], x0, d);
        double s = vdot(d, t) / hs, sg = vdot(d, u) / hs, eta = vdot(d, n) / hs;
        double phi[5] = {s, sg, 0.5 * s * s, s * sg, 0.5 * sg * sg};
        for (int a = 0; a < 5; a++) {
            for (int c = 0; c < 5; c++)
                A[5 * a + c] += phi[a] * phi[c];
            r[a] += phi[a] * eta;
        }
    }
    if (!small_solve(5, A, r, 1e-10))
        return;
    for (int i = 0; i < 3; i++)
        u[i] += r[1] * n[i];   /* d eta / d sigma = g */
    vnormalize(u);
}

/* Interior angle at contact-line vertex k between the cap and base tangent
 * directions, measured through the liquid; beyond pi when the cap lies on
 * the outer side of the base. */
static double vertex_angle(const mesh *m, const contact_line_edges *ce, const double *x, int k,
                           double *ub)
{
    int km = (k + m->ncl - 1) % m->ncl;
    double t[3], uc[3], c[3], n1[3], n2[3];
    line_tangent(m, x, k, t);
    side_tangent(m, ce, x, k, 0, t, uc);
    side_tangent(m, ce, x, k, 1, t, ub);
    vcross(uc, ub, c);
    double ang = atan2(vnorm(c), vdot(uc, ub));
    mesh_tri_cross(m, x, ce->base_tri[km], n1);
    mesh_tri_cross(m, x, ce->base_tri[k], n2);
    vnormalize(n1);
    vnormalize(n2);
    double outward = vdot(uc, n1) + vdot(uc, n2);
    return outward > 0.0 ? 2.0 * M_PI - ang : ang;
}

void contact_line_angles(const mesh *m, const contact_line_edges *ce, const double *x, double *theta)
{
    double ub[3];
    for (int k = 0; k < m->ncl; k++)
        theta[k] = vertex_angle(m, ce, x, k, ub);
}

void contact_line_lengths(const mesh *m, const double *x, double *l)
{
    int ncl = m->ncl;
    double prev = edge_length(m, x, ncl - 1);
    for (int k = 0; k < ncl; k++) {
        double len = edge_length(m, x, k);
        l[k] = 0.5 * (prev + len);
        prev = len;
    }
}

void contact_line_normals(const mesh *m, const contact_line_edges *ce, const double *x, double *nu)
{
    for (int k = 0; k < m->ncl; k++) {
        double t[3], ub[3];
        line_tangent(m, x, k, t);
        side_tangent(m, ce, x, k, 1, t, ub);
        for (int i = 0; i < 3; i++)
            nu[3 * k + i] = -ub[i];   /* away from the droplet */
    }
}

void contact_line_cap_tangents(const mesh *m, const contact_line_edges *ce, const double *x,
                               double *uc, double *t)
{
    for (int k = 0; k < m->ncl; k++) {
        line_tangent(m, x, k, t + 3 * k);
        side_tangent(m, ce, x, k, 0, t + 3 * k, uc + 3 * k);
    }
}

void contact_line_vertex_centroid(const mesh *m, const double *x, double c[3])
{
    c[0] = c[1] = c[2] = 0.0;
    for (int k = 0; k < m->ncl; k++)
        for (int a = 0; a < 3; a++)
            c[a] += x[3 * m->cl[k] + a];
    for (int a = 0; a < 3; a++)
        c[a] /= m->ncl > 0 ? m->ncl : 1;
}
