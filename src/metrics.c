/* metrics.c -- contact-line geometry and the droplet measurements of SPEC
 * section 6 (see include/metrics.h); circle fits live in metrics_fit.c. */
#include "metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- small vector helpers ---- */

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void sub3(const double *a, const double *b, double *c)
{
    c[0] = a[0] - b[0];
    c[1] = a[1] - b[1];
    c[2] = a[2] - b[2];
}

static double normalize3(double *a)
{
    double n = sqrt(dot3(a, a));
    if (n > 0.0)
        for (int i = 0; i < 3; i++)
            a[i] /= n;
    return n;
}

/* Unnormalised outward normal (twice the area) of triangle t. */
static void tri_normal(const mesh *m, const double *x, int t, double *n)
{
    const double *a = x + 3 * m->tri[3 * t], *b = x + 3 * m->tri[3 * t + 1],
                 *c = x + 3 * m->tri[3 * t + 2];
    double e1[3], e2[3];
    sub3(b, a, e1);
    sub3(c, a, e2);
    cross3(e1, e2, n);
}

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
    sub3(x + 3 * b, x + 3 * a, e);
    normalize3(e);
    sub3(x + 3 * opposite_vertex(m, t, a, b), x + 3 * a, r);
    double s = dot3(r, e);
    for (int i = 0; i < 3; i++)
        u[i] = r[i] - s * e[i];
    normalize3(u);
}

static double edge_length(const mesh *m, const double *x, int k)
{
    double e[3];
    sub3(x + 3 * m->cl[(k + 1) % m->ncl], x + 3 * m->cl[k], e);
    return sqrt(dot3(e, e));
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
    sub3(x0, xm, dm);
    sub3(xp, x0, dp);
    double lm2 = dot3(dm, dm), lp2 = dot3(dp, dp);
    for (int i = 0; i < 3; i++)
        t[i] = lp2 * dm[i] + lm2 * dp[i];
    normalize3(t);
}

/* Solve the n x n row-major system A y = b in place (y returned in b) by
 * elimination with partial pivoting; 0 if a pivot falls below tol times the
 * largest entry. */
static int solve_small(int n, double *A, double *b, double tol)
{
    double scale = 0.0;
    for (int i = 0; i < n * n; i++)
        scale = fmax(scale, fabs(A[i]));
    for (int c = 0; c < n; c++) {
        int piv = c;
        for (int i = c + 1; i < n; i++)
            if (fabs(A[i * n + c]) > fabs(A[piv * n + c]))
                piv = i;
        if (!(fabs(A[piv * n + c]) > tol * scale))
            return 0;
        for (int j = 0; j < n && piv != c; j++) {
            double tmp = A[c * n + j];
            A[c * n + j] = A[piv * n + j];
            A[piv * n + j] = tmp;
        }
        double tmp = b[c];
        b[c] = b[piv];
        b[piv] = tmp;
        for (int i = c + 1; i < n; i++) {
            double f = A[i * n + c] / A[c * n + c];
            for (int j = c; j < n; j++)
                A[i * n + j] -= f * A[c * n + j];
            b[i] -= f * b[c];
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        for (int j = i + 1; j < n; j++)
            b[i] -= A[i * n + j] * b[j];
        b[i] /= A[i * n + i];
    }
    return 1;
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
    double p = dot3(u, t);
    for (int i = 0; i < 3; i++)
        u[i] -= p * t[i];
    normalize3(u);

    const double *x0 = x + 3 * m->cl[k];
    int b = ce->ring_start[2 * k + side], e = ce->ring_start[2 * k + side + 1];
    if (e - b < 6)
        return;
    double hs = 0.0, d[3];
    for (int j = b; j < e; j++) {
        sub3(x + 3 * ce->ring[j], x0, d);
        hs += sqrt(dot3(d, d));
    }
    hs /= e - b;   /* scale the local coordinates to order one */
    cross3(t, u, n);
    double A[25] = {0}, r[5] = {0};
    for (int j = b; j < e; j++) {
        sub3(x + 3 * ce->ring[j], x0, d);
        double s = dot3(d, t) / hs, sg = dot3(d, u) / hs, eta = dot3(d, n) / hs;
        double phi[5] = {s, sg, 0.5 * s * s, s * sg, 0.5 * sg * sg};
        for (int a = 0; a < 5; a++) {
            for (int c = 0; c < 5; c++)
                A[5 * a + c] += phi[a] * phi[c];
            r[a] += phi[a] * eta;
        }
    }
    if (!solve_small(5, A, r, 1e-10))
        return;
    for (int i = 0; i < 3; i++)
        u[i] += r[1] * n[i];   /* d eta / d sigma = g */
    normalize3(u);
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
    cross3(uc, ub, c);
    double ang = atan2(sqrt(dot3(c, c)), dot3(uc, ub));
    tri_normal(m, x, ce->base_tri[km], n1);
    tri_normal(m, x, ce->base_tri[k], n2);
    normalize3(n1);
    normalize3(n2);
    double outward = dot3(uc, n1) + dot3(uc, n2);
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

/* ---- the droplet measurements ---- */

void metrics_opts_default(metrics_opts *o)
{
    o->nsections = 8;
    o->n_lens = 1.46;
}

double lens_focal_length(double kappa_upper, double kappa_lower, double h, double n_lens)
{
    /* 1/f = (n-1)[1/R1 - 1/R2 + (n-1) h/(n R1 R2)], 1/R1 = kappa_u, 1/R2 = -kappa_l */
    double inv = (n_lens - 1.0)
               * (kappa_upper + kappa_lower - (n_lens - 1.0) * h * kappa_upper * kappa_lower / n_lens);
    return inv != 0.0 ? 1.0 / inv : INFINITY;
}

static void metrics_all_nan(metrics *out)
{
    double *fields[] = {&out->h_l, &out->h_u, &out->h, &out->theta_u, &out->theta_l,
                        &out->theta_macro, &out->theta_u_x, &out->theta_l_x, &out->theta_u_y,
                        &out->theta_l_y, &out->kappa_upper, &out->kappa_lower, &out->R_upper,
                        &out->R_lower, &out->theta_micro, &out->contact_radius, &out->dx, &out->dy,
                        &out->aspect_ratio, &out->dtheta_rel, &out->focal_length, &out->volume};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
        *fields[i] = NAN;
    for (int i = 0; i < 3; i++)
        out->centre[i] = out->normal[i] = out->e1[i] = out->e2[i] = NAN;
    out->nsections_used = 0;
}

/* h_l, h_u over all vertices; contact radius and footprint over the line. */
static void heights_and_footprint(const mesh *m, const double *x, const double *l, metrics *out)
{
    double zmin = 0.0, zmax = 0.0, r[3];
    for (int v = 0; v < m->nv; v++) {
        sub3(x + 3 * v, out->centre, r);
        double z = dot3(r, out->normal);
        zmin = v == 0 ? z : fmin(zmin, z);
        zmax = v == 0 ? z : fmax(zmax, z);
    }
    /* between the vertices: the quadratic fit's extremum on the surface
     * whose vertex is extremal (metrics_extremum.c) */
    for (int v = 0; v < m->nv; v++) {
        sub3(x + 3 * v, out->centre, r);
        double z = dot3(r, out->normal);
        if (z == zmin && m->vclass[v] == VTX_BASE)
            zmin = fmin(zmin, surface_extremum(m, x, out->centre, out->normal, out->e1, out->e2,
                                               VTX_BASE, -1));
        else if (z == zmax && m->vclass[v] == VTX_CAP)
            zmax = fmax(zmax, surface_extremum(m, x, out->centre, out->normal, out->e1, out->e2,
                                               VTX_CAP, +1));
    }
    out->h_l = 0.0 - zmin;   /* not -0 for a flat base */
    out->h_u = zmax;
    out->h = out->h_l + out->h_u;

    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, sr = 0.0, sw = 0.0;
    for (int k = 0; k < m->ncl; k++) {
        sub3(x + 3 * m->cl[k], out->centre, r);
        double s[2] = {dot3(r, out->e1), dot3(r, out->e2)};
        for (int i = 0; i < 2; i++) {
            lo[i] = fmin(lo[i], s[i]);
            hi[i] = fmax(hi[i], s[i]);
        }
        sr += l[k] * hypot(s[0], s[1]);
        sw += l[k];
    }
    out->contact_radius = sr / sw;
    out->dx = hi[0] - lo[0];
    out->dy = hi[1] - lo[1];
    out->aspect_ratio = out->dx / out->dy;
}


static double mean_contact_angle(const mesh *m, const double *x, const double *l, double *theta,
                                 const contact_line_edges *ce)
{
    contact_line_angles(m, ce, x, theta);
    double s = 0.0, sw = 0.0;
    for (int k = 0; k < m->ncl; k++) {
        s += l[k] * theta[k];
        sw += l[k];
    }
    return s / sw;
}

int droplet_metrics(const mesh *m, const double *x, const metrics_opts *opts, metrics *out,
                    ds_err *err)
{
    metrics_opts o;
    if (opts)
        o = *opts;
    else
        metrics_opts_default(&o);
    if (o.nsections < 1)
        return DS_FAIL(err, DS_EINPUT, "metrics: nsections = %d (need >= 1)", o.nsections);
    metrics_all_nan(out);
    out->volume = mesh_volume(m, x);
    if (m->ncl < 3)
        return DS_OK;   /* free drop: no contact line, only the volume */

    contact_line_edges ce;
    DS_TRY(contact_line_edges_init(m, &ce, err));
    double *l = malloc(2 * (size_t)m->ncl * sizeof *l);
    if (!l) {
        contact_line_edges_free(&ce);
        return DS_FAIL(err, DS_ENUMERIC, "metrics: out of memory");
    }
    contact_line_lengths(m, x, l);
    int rc = contact_line_plane(m, x, l, out, err);
    if (rc == DS_OK) {
        heights_and_footprint(m, x, l, out);
        out->theta_micro = mean_contact_angle(m, x, l, l + m->ncl, &ce);
        rc = metrics_cross_sections(m, x, o.nsections, out, err);
    }
    if (rc == DS_OK)
        out->focal_length = lens_focal_length(out->kappa_upper, out->kappa_lower, out->h, o.n_lens);
    free(l);
    contact_line_edges_free(&ce);
    return rc;
}

/* ---- sheet stress profile ---- */

void stress_profile(const mesh *sheet, const double *xs, const double *T, const double centre[3],
                    int nbins, double rmax, double *r_mean, double *T_rr, double *T_phiphi,
                    double *area, int *count)
{
    for (int b = 0; b < nbins; b++) {
        T_rr[b] = T_phiphi[b] = area[b] = 0.0;
        if (r_mean)
            r_mean[b] = 0.0;
        if (count)
            count[b] = 0;
    }
    if (nbins < 1 || !(rmax > 0.0))
        return;
    double width = rmax / nbins;
    for (int t = 0; t < sheet->nt; t++) {
        double n[3], g[3];
        tri_normal(sheet, xs, t, n);
        double A = 0.5 * normalize3(n);
        for (int i = 0; i < 3; i++)
            g[i] = (xs[3 * sheet->tri[3 * t] + i] + xs[3 * sheet->tri[3 * t + 1] + i]
                    + xs[3 * sheet->tri[3 * t + 2] + i]) / 3.0;
        double er[3] = {g[0] - centre[0], g[1] - centre[1], 0.0};
        double r = normalize3(er);
        if (!(r < rmax) || !(A > 0.0))
            continue;
        int b = (int)(r / width);
        if (r == 0.0)
            er[0] = 1.0;   /* on the axis any direction is radial */
        double ephi[3] = {-er[1], er[0], 0.0}, ert[3], Te[3];
        double p = dot3(er, n);
        for (int i = 0; i < 3; i++)
            ert[i] = er[i] - p * n[i];   /* e_r~: radial, tangential to the triangle */
        normalize3(ert);
        const double *Tt = T + 9 * t;
        for (int i = 0; i < 3; i++)
            Te[i] = dot3(Tt + 3 * i, ert);
        T_rr[b] += A * dot3(ert, Te);
        for (int i = 0; i < 3; i++)
            Te[i] = dot3(Tt + 3 * i, ephi);
        T_phiphi[b] += A * dot3(ephi, Te);
        if (r_mean)
            r_mean[b] += A * r;
        if (count)
            count[b]++;
        area[b] += A;
    }
    for (int b = 0; b < nbins; b++) {
        int empty = !(area[b] > 0.0);
        T_rr[b] = empty ? NAN : T_rr[b] / area[b];
        T_phiphi[b] = empty ? NAN : T_phiphi[b] / area[b];
        if (r_mean)
            r_mean[b] = empty ? NAN : r_mean[b] / area[b];
    }
}
