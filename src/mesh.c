/* mesh.c -- topology of triangle meshes: build, validate, free (see mesh.h).
 *
 * Topology is built once from the triangle list and validated, because every
 * operator downstream (BEM blocks, sheet forces, constraints) silently
 * assumes a manifold, consistently oriented, connected surface: a defect
 * found here is a one-line input error instead of a wrong answer later.
 *
 * Geometry on moving positions is in mesh_geometry.c.
 */
#include "mesh.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "vec3.h"

/* ---- error reporting with the offending triangle ---- */

static int topo_fail(ds_err *err, int *bad_tri, int t, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int topo_fail(ds_err *err, int *bad_tri, int t, const char *fmt, ...)
{
    if (bad_tri)
        *bad_tri = t;
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
        err->code = DS_EINPUT;
    }
    return DS_EINPUT;
}

/* ---- topology ---- */

static void free_topology(mesh *m)
{
    free(m->edge);
    free(m->edge_tri);
    free(m->tri_edge);
    free(m->vt_start);
    free(m->vt_list);
    free(m->vv_start);
    free(m->vv_list);
    free(m->vclass);
    free(m->cl);
    free(m->bnd);
    m->edge = m->edge_tri = m->tri_edge = NULL;
    m->vt_start = m->vt_list = m->vv_start = m->vv_list = NULL;
    m->vclass = m->cl = m->bnd = NULL;
    m->ne = m->ncl = m->nbnd = 0;
}

/* Indices in range, finite coordinates, no degenerate triangles; tags
 * normalised to the kind (untagged droplet triangles are cap, every sheet
 * triangle is sheet). */
static int check_triangles(mesh *m, int *bad_tri, ds_err *err)
{
    for (int i = 0; i < 3 * m->nv; i++)
        if (!isfinite(m->x0[i]))
            return topo_fail(err, bad_tri, -1, "vertex %d has a non-finite coordinate", i / 3);
    for (int t = 0; t < m->nt; t++) {
        const int *v = m->tri + 3 * t;
        for (int k = 0; k < 3; k++)
            if (v[k] < 0 || v[k] >= m->nv)
                return topo_fail(err, bad_tri, t, "triangle %d: vertex index %d out of range 0..%d", t,
                                 v[k], m->nv - 1);
        if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0])
            return topo_fail(err, bad_tri, t, "degenerate triangle %d: repeated vertex", t);
        /* zero area relative to its longest edge: collinear corners */
        double c[3], e[3], lmax = 0.0;
        mesh_tri_cross(m, m->x0, t, c);
        for (int k = 0; k < 3; k++) {
            vsub(m->x0 + 3 * v[(k + 1) % 3], m->x0 + 3 * v[k], e);
            lmax = fmax(lmax, vdot(e, e));
        }
        if (vnorm(c) <= 1e-12 * lmax)
            return topo_fail(err, bad_tri, t, "degenerate triangle %d: zero area (collinear vertices)", t);
        int *tag = m->tri_tag + t;
        if (m->kind == MESH_SHEET)
            *tag = MESH_TAG_SHEET;
        else if (*tag == MESH_TAG_NONE)
            *tag = MESH_TAG_CAP;
        else if (*tag != MESH_TAG_CAP && *tag != MESH_TAG_BASE)
            return topo_fail(err, bad_tri, t,
                             "triangle %d has physical tag %d; droplet meshes use 1 (cap) and 2 (base)", t,
                             *tag);
    }
    return DS_OK;
}

typedef struct half_edge {
    int lo, hi; /* vertex pair, lo < hi */
    int t, k;   /* triangle and local edge: tri[3t+k] -> tri[3t+(k+1)%3] */
} half_edge;

static int half_edge_cmp(const void *pa, const void *pb)
{
    const half_edge *a = pa, *b = pb;
    if (a->lo != b->lo)
        return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi)
        return a->hi < b->hi ? -1 : 1;
    return a->t < b->t ? -1 : (a->t > b->t);
}

/* Edges, edge_tri, tri_edge by sorting half-edges; rejects edges shared by
 * more than two triangles and neighbours that traverse their shared edge in
 * the same direction (inconsistent orientation). */
static int build_edges(mesh *m, int *bad_tri, ds_err *err)
{
    int nh = 3 * m->nt;
    half_edge *h = malloc((size_t)nh * sizeof *h);
    m->edge = ds_calloc((size_t)nh, 2 * sizeof(int));
    m->edge_tri = ds_calloc((size_t)nh, 2 * sizeof(int));
    m->tri_edge = ds_calloc((size_t)nh, sizeof(int));
    if (!h || !m->edge || !m->edge_tri || !m->tri_edge) {
        free(h);
        return ds_fail(err, DS_ENUMERIC, "out of memory building mesh edges");
    }
    for (int t = 0; t < m->nt; t++)
        for (int k = 0; k < 3; k++) {
            int a = m->tri[3 * t + k], b = m->tri[3 * t + (k + 1) % 3];
            h[3 * t + k] = (half_edge){a < b ? a : b, a < b ? b : a, t, k};
        }
    qsort(h, (size_t)nh, sizeof *h, half_edge_cmp);

    int rc = DS_OK, ne = 0;
    for (int i = 0, j; i < nh && rc == DS_OK; i = j) {
        for (j = i + 1; j < nh && h[j].lo == h[i].lo && h[j].hi == h[i].hi; j++)
            ;
        if (j - i > 2) {
            rc = topo_fail(err, bad_tri, h[i + 2].t,
                           "non-manifold edge (%d,%d) shared by %d triangles (%d, %d, %d, ...)", h[i].lo,
                           h[i].hi, j - i, h[i].t, h[i + 1].t, h[i + 2].t);
            break;
        }
        if (j - i == 2) {
            int fwd0 = m->tri[3 * h[i].t + h[i].k] == h[i].lo;
            int fwd1 = m->tri[3 * h[i + 1].t + h[i + 1].k] == h[i + 1].lo;
            if (fwd0 == fwd1) {
                rc = topo_fail(err, bad_tri, h[i + 1].t,
                               "inconsistent orientation: triangles %d and %d run through their shared "
                               "edge (%d,%d) in the same direction",
                               h[i].t, h[i + 1].t, h[i].lo, h[i].hi);
                break;
            }
        }
        m->edge[2 * ne] = h[i].lo;
        m->edge[2 * ne + 1] = h[i].hi;
        m->edge_tri[2 * ne] = h[i].t;
        m->edge_tri[2 * ne + 1] = j - i == 2 ? h[i + 1].t : -1;
        for (int q = i; q < j; q++)
            m->tri_edge[3 * h[q].t + h[q].k] = ne;
        ne++;
    }
    m->ne = ne;
    free(h);
    return rc;
}

/* Reverse every triangle (swap its last two corners) and rebuild the edges. */
static int flip_all(mesh *m, int *bad_tri, ds_err *err)
{
    for (int t = 0; t < m->nt; t++) {
        int s = m->tri[3 * t + 1];
        m->tri[3 * t + 1] = m->tri[3 * t + 2];
        m->tri[3 * t + 2] = s;
    }
    free(m->edge);
    free(m->edge_tri);
    free(m->tri_edge);
    m->edge = m->edge_tri = m->tri_edge = NULL;
    return build_edges(m, bad_tri, err);
}

static double bbox_diagonal(const mesh *m)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < m->nv; i++)
        for (int d = 0; d < 3; d++) {
            lo[d] = fmin(lo[d], m->x0[3 * i + d]);
            hi[d] = fmax(hi[d], m->x0[3 * i + d]);
        }
    double e[3];
    vsub(hi, lo, e);
    return vnorm(e);
}

/* Closed and outward for a droplet; +z for a sheet.  A droplet whose
 * triangles all point inward (negative volume) and a sheet whose triangles
 * all run clockwise seen from +z are flipped as a whole, since that only
 * reflects a gmsh convention, not a defect. */
static int orient_outward(mesh *m, int *bad_tri, ds_err *err)
{
    int first_boundary = -1;
    for (int e = 0; e < m->ne && first_boundary < 0; e++)
        if (m->edge_tri[2 * e + 1] < 0)
            first_boundary = e;
    if (m->kind == MESH_DROPLET) {
        if (first_boundary >= 0) {
            int e = first_boundary;
            return topo_fail(err, bad_tri, m->edge_tri[2 * e],
                             "droplet surface is open: edge (%d,%d) of triangle %d has no neighbour",
                             m->edge[2 * e], m->edge[2 * e + 1], m->edge_tri[2 * e]);
        }
        double vol = mesh_volume(m, m->x0), L = bbox_diagonal(m);
        if (fabs(vol) <= 1e-9 * L * L * L)
            return topo_fail(err, bad_tri, -1, "droplet surface encloses no volume (V = %g)", vol);
        return vol < 0 ? flip_all(m, bad_tri, err) : DS_OK;
    }
    if (first_boundary < 0)
        return topo_fail(err, bad_tri, -1, "sheet mesh is closed; expected one boundary loop");
    double az = 0.0, c[3];
    for (int t = 0; t < m->nt; t++) {
        mesh_tri_cross(m, m->x0, t, c);
        az += c[2];
    }
    return az < 0 ? flip_all(m, bad_tri, err) : DS_OK;
}

/* Vertex -> triangle CSR; every vertex must belong to a triangle. */
static int build_vertex_triangles(mesh *m, int *bad_tri, ds_err *err)
{
    m->vt_start = ds_calloc((size_t)m->nv + 1, sizeof(int));
    m->vt_list = ds_calloc((size_t)3 * m->nt, sizeof(int));
    if (!m->vt_start || !m->vt_list)
        return ds_fail(err, DS_ENUMERIC, "out of memory building vertex triangles");
    for (int i = 0; i < 3 * m->nt; i++)
        m->vt_start[m->tri[i] + 1]++;
    for (int v = 0; v < m->nv; v++) {
        if (m->vt_start[v + 1] == 0)
            return topo_fail(err, bad_tri, -1, "vertex %d belongs to no triangle", v);
        m->vt_start[v + 1] += m->vt_start[v];
    }
    int *fill = ds_calloc((size_t)m->nv, sizeof(int));
    if (!fill)
        return ds_fail(err, DS_ENUMERIC, "out of memory building vertex triangles");
    for (int t = 0; t < m->nt; t++)
        for (int k = 0; k < 3; k++) {
            int v = m->tri[3 * t + k];
            m->vt_list[m->vt_start[v] + fill[v]++] = t;
        }
    free(fill);
    return DS_OK;
}

static int local_corner(const mesh *m, int t, int v)
{
    return m->tri[3 * t] == v ? 0 : m->tri[3 * t + 1] == v ? 1 : 2;
}

static int across(const mesh *m, int e, int t) { return m->edge_tri[2 * e] == t ? m->edge_tri[2 * e + 1] : m->edge_tri[2 * e]; }

/* Every vertex's triangles must form one fan (two surface sheets touching
 * at a single vertex pass the edge checks but have no tangent plane there). */
static int check_fans(const mesh *m, int *bad_tri, ds_err *err)
{
    for (int v = 0; v < m->nv; v++) {
        int deg = m->vt_start[v + 1] - m->vt_start[v];
        int t0 = m->vt_list[m->vt_start[v]], count = 1, open = 0;
        for (int t = t0; count <= deg;) {
            int next = across(m, m->tri_edge[3 * t + local_corner(m, t, v)], t);
            if (next < 0) {
                open = 1;
                break;
            }
            if (next == t0)
                break;
            t = next;
            count++;
        }
        for (int t = t0; open && count <= deg;) {
            int next = across(m, m->tri_edge[3 * t + (local_corner(m, t, v) + 2) % 3], t);
            if (next < 0)
                break;
            t = next;
            count++;
        }
        if (count != deg)
            return topo_fail(err, bad_tri, t0,
                             "non-manifold vertex %d: its %d triangles form more than one fan", v, deg);
    }
    return DS_OK;
}

/* One connected piece: flood fill over triangle neighbours. */
static int check_connected(const mesh *m, int *bad_tri, ds_err *err)
{
    int *seen = ds_calloc((size_t)m->nt, sizeof(int));
    int *stack = ds_calloc((size_t)m->nt, sizeof(int));
    if (!seen || !stack) {
        free(seen);
        free(stack);
        return ds_fail(err, DS_ENUMERIC, "out of memory checking connectivity");
    }
    int top = 0, nseen = 1;
    stack[top++] = 0;
    seen[0] = 1;
    while (top > 0) {
        int t = stack[--top];
        for (int k = 0; k < 3; k++) {
            int s = across(m, m->tri_edge[3 * t + k], t);
            if (s >= 0 && !seen[s]) {
                seen[s] = 1;
                nseen++;
                stack[top++] = s;
            }
        }
    }
    int first_unseen = -1;
    for (int t = 0; t < m->nt && first_unseen < 0; t++)
        if (!seen[t])
            first_unseen = t;
    free(seen);
    free(stack);
    if (first_unseen >= 0)
        return topo_fail(err, bad_tri, first_unseen,
                         "mesh is not connected: triangle %d is not reachable from triangle 0 (%d of %d are)",
                         first_unseen, nseen, m->nt);
    return DS_OK;
}

static int int_cmp(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* Vertex -> neighbour CSR from the edges, each list ascending. */
static int build_vertex_neighbours(mesh *m, ds_err *err)
{
    m->vv_start = ds_calloc((size_t)m->nv + 1, sizeof(int));
    m->vv_list = ds_calloc((size_t)2 * m->ne, sizeof(int));
    int *fill = ds_calloc((size_t)m->nv, sizeof(int));
    if (!m->vv_start || !m->vv_list || !fill) {
        free(fill);
        return ds_fail(err, DS_ENUMERIC, "out of memory building vertex neighbours");
    }
    for (int i = 0; i < 2 * m->ne; i++)
        m->vv_start[m->edge[i] + 1]++;
    for (int v = 0; v < m->nv; v++)
        m->vv_start[v + 1] += m->vv_start[v];
    for (int e = 0; e < m->ne; e++) {
        int a = m->edge[2 * e], b = m->edge[2 * e + 1];
        m->vv_list[m->vv_start[a] + fill[a]++] = b;
        m->vv_list[m->vv_start[b] + fill[b]++] = a;
    }
    for (int v = 0; v < m->nv; v++)
        qsort(m->vv_list + m->vv_start[v], (size_t)fill[v], sizeof(int), int_cmp);
    free(fill);
    return DS_OK;
}

/* Follow next[] from the lowest linked vertex into loop[] and return the
 * length of that loop; *nloops is the number of disjoint closed loops the
 * nlinks links form, or -1 if some chain does not close. */
static int chain_loop(int nv, const int *next, int nlinks, int *loop, int *nloops)
{
    int start = 0;
    while (start < nv && next[start] < 0)
        start++;
    int n = 0, v = start;
    do {
        loop[n++] = v;
        v = next[v];
    } while (v >= 0 && v != start && n < nlinks);
    if (v != start) {
        *nloops = -1;
        return n;
    }
    /* the links left over must close further loops: count them */
    *nloops = 1;
    char *used = ds_calloc((size_t)nv, 1);
    if (!used)
        return n;
    for (int i = 0; i < n; i++)
        used[loop[i]] = 1;
    for (int s = 0; s < nv; s++) {
        if (next[s] < 0 || used[s])
            continue;
        int w = s;
        while (w >= 0 && !used[w]) {
            used[w] = 1;
            w = next[w];
        }
        *nloops = w == s && *nloops > 0 ? *nloops + 1 : -1;
    }
    free(used);
    return n;
}

/* Shoelace area of a loop projected on the xy plane (> 0: counter-clockwise). */
static double loop_area_xy(const double *x, const int *loop, int n)
{
    double a = 0.0;
    for (int i = 0; i < n; i++) {
        const double *p = x + 3 * loop[i], *q = x + 3 * loop[(i + 1) % n];
        a += p[0] * q[1] - q[0] * p[1];
    }
    return 0.5 * a;
}

/* The directed edge of triangle t that is edge e: from *a to *b. */
static void directed_edge(const mesh *m, int e, int t, int *a, int *b)
{
    int k = m->tri_edge[3 * t] == e ? 0 : m->tri_edge[3 * t + 1] == e ? 1 : 2;
    *a = m->tri[3 * t + k];
    *b = m->tri[3 * t + (k + 1) % 3];
}

/* Link the contact-line edges (cap/base interfaces, in the direction of
 * their cap triangle) or the sheet's boundary edges (in the direction of
 * their triangle) into one loop, counter-clockwise seen from +z. */
static int build_loop(const mesh *m, int is_contact, int **loop, int *nloop, int *bad_tri, ds_err *err)
{
    int *next = malloc((size_t)m->nv * sizeof(int));
    *loop = ds_calloc((size_t)m->nv, sizeof(int));
    if (!next || !*loop) {
        free(next);
        return ds_fail(err, DS_ENUMERIC, "out of memory building a boundary loop");
    }
    for (int v = 0; v < m->nv; v++)
        next[v] = -1;
    const char *what = is_contact ? "contact line" : "sheet boundary";
    int nlinks = 0, rc = DS_OK;
    for (int e = 0; e < m->ne && rc == DS_OK; e++) {
        int t0 = m->edge_tri[2 * e], t1 = m->edge_tri[2 * e + 1], t, a, b;
        if (is_contact) {
            if (t1 < 0 || m->tri_tag[t0] == m->tri_tag[t1])
                continue;
            t = m->tri_tag[t0] == MESH_TAG_CAP ? t0 : t1; /* run along the cap's edge */
        } else {
            if (t1 >= 0)
                continue;
            t = t0;
        }
        directed_edge(m, e, t, &a, &b);
        if (next[a] >= 0)
            rc = topo_fail(err, bad_tri, t, "%s branches at vertex %d", what, a);
        next[a] = b;
        nlinks++;
    }
    int nloops = 0;
    if (rc == DS_OK && nlinks > 0) {
        *nloop = chain_loop(m->nv, next, nlinks, *loop, &nloops);
        if (nloops < 0)
            rc = topo_fail(err, bad_tri, -1, "%s is not a closed loop", what);
        else if (nloops != 1)
            rc = topo_fail(err, bad_tri, -1, "%s consists of %d separate loops, expected one", what, nloops);
    }
    free(next);
    if (rc == DS_OK && loop_area_xy(m->x0, *loop, *nloop) < 0)
        for (int i = 0, j = *nloop - 1; i < j; i++, j--) {
            int s = (*loop)[i];
            (*loop)[i] = (*loop)[j];
            (*loop)[j] = s;
        }
    return rc;
}

/* Vertex classes; contact line of a droplet, boundary loop of a sheet. */
static int classify_vertices(mesh *m, int *bad_tri, ds_err *err)
{
    m->vclass = ds_calloc((size_t)m->nv, sizeof(int));
    if (!m->vclass)
        return ds_fail(err, DS_ENUMERIC, "out of memory classifying vertices");
    for (int v = 0; v < m->nv; v++) {
        int cap = 0, base = 0;
        for (int i = m->vt_start[v]; i < m->vt_start[v + 1]; i++) {
            int tag = m->tri_tag[m->vt_list[i]];
            cap |= tag == MESH_TAG_CAP;
            base |= tag == MESH_TAG_BASE;
        }
        m->vclass[v] = m->kind == MESH_SHEET ? VTX_SHEET
                       : cap && base         ? VTX_CONTACT
                       : base                ? VTX_BASE
                                             : VTX_CAP;
    }
    if (m->kind == MESH_SHEET)
        return build_loop(m, 0, &m->bnd, &m->nbnd, bad_tri, err);
    DS_TRY(build_loop(m, 1, &m->cl, &m->ncl, bad_tri, err));
    int ncontact = 0;
    for (int v = 0; v < m->nv; v++)
        ncontact += m->vclass[v] == VTX_CONTACT;
    if (ncontact != m->ncl)
        return topo_fail(err, bad_tri, -1,
                         "%d vertices touch both cap and base but the contact line has %d", ncontact,
                         m->ncl);
    return DS_OK;
}

int mesh_build_topology_at(mesh *m, int *bad_tri, ds_err *err)
{
    if (bad_tri)
        *bad_tri = -1;
    free_topology(m);
    if (m->nv <= 0 || m->nt <= 0)
        return topo_fail(err, bad_tri, -1, "mesh has no triangles");
    if (m->kind != MESH_DROPLET && m->kind != MESH_SHEET)
        return topo_fail(err, bad_tri, -1, "unknown mesh kind %d", m->kind);
    int rc = check_triangles(m, bad_tri, err);
    if (rc == DS_OK)
        rc = build_edges(m, bad_tri, err);
    if (rc == DS_OK)
        rc = orient_outward(m, bad_tri, err);
    if (rc == DS_OK)
        rc = build_vertex_triangles(m, bad_tri, err);
    if (rc == DS_OK)
        rc = check_fans(m, bad_tri, err);
    if (rc == DS_OK)
        rc = check_connected(m, bad_tri, err);
    if (rc == DS_OK)
        rc = build_vertex_neighbours(m, err);
    if (rc == DS_OK)
        rc = classify_vertices(m, bad_tri, err);
    if (rc != DS_OK)
        free_topology(m);
    return rc;
}

int mesh_build_topology(mesh *m, ds_err *err)
{
    int rc = mesh_build_topology_at(m, NULL, err);
    if (rc != DS_OK && err) {
        char what[DS_ERRLEN];
        snprintf(what, sizeof what, "%s", err->msg);
        ds_fail(err, rc, "%s: %s", m->path[0] ? m->path : "mesh", what);
    }
    return rc;
}

int mesh_from_arrays(mesh *m, int kind, int nv, const double *x, int nt, const int *tri,
                     const int *tri_tag, ds_err *err)
{
    memset(m, 0, sizeof *m);
    m->kind = kind;
    m->nv = nv;
    m->nt = nt;
    if (nv <= 0 || nt <= 0)
        return ds_fail(err, DS_EINPUT, "mesh: %d vertices and %d triangles", nv, nt);
    m->x0 = malloc((size_t)3 * nv * sizeof(double));
    m->tri = malloc((size_t)3 * nt * sizeof(int));
    m->tri_tag = ds_calloc((size_t)nt, sizeof(int));
    if (!m->x0 || !m->tri || !m->tri_tag) {
        mesh_free(m);
        return ds_fail(err, DS_ENUMERIC, "out of memory copying a mesh");
    }
    memcpy(m->x0, x, (size_t)3 * nv * sizeof(double));
    memcpy(m->tri, tri, (size_t)3 * nt * sizeof(int));
    if (tri_tag)
        memcpy(m->tri_tag, tri_tag, (size_t)nt * sizeof(int));
    int rc = mesh_build_topology(m, err);
    if (rc != DS_OK)
        mesh_free(m);
    return rc;
}

void mesh_free(mesh *m)
{
    if (!m)
        return;
    free_topology(m);
    free(m->x0);
    free(m->tri);
    free(m->tri_tag);
    memset(m, 0, sizeof *m);
}
