/* coupling_ring.c -- the ring of sheet edges that follows the contact line
 * (include/coupling_ring.h; docs/model.md section 8, "A sheet that carries
 * the kink"). */
#include "coupling_ring.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* the circle the ring lies on in meshes/sheet_r*.msh (the droplet's initial
 * contact line) and the band that moves with it */
#define RING_R0 1.0
#define RING_TOL 1e-9
#define RING_R_IN 0.5
#define RING_R_OUT 1.6
/* the ring may move at most this share of the way to the band's edges */
#define RING_REACH 0.8

void sheet_ring_free(sheet_ring *r)
{
    free(r->v);
    free(r->idx);
    free(r->phi);
    free(r->R);
    free(r->band);
    free(r->band_r);
    free(r->band_phi);
    free(r->side);
    free(r->etri);
    memset(r, 0, sizeof *r);
}

static const double *g_phi; /* qsort key */
static int by_angle(const void *a, const void *b)
{
    double pa = g_phi[*(const int *)a], pb = g_phi[*(const int *)b];
    return (pa > pb) - (pa < pb);
}

static int third_vertex(const mesh *m, int t, int a, int b)
{
    for (int k = 0; k < 3; k++) {
        int v = m->tri[3 * t + k];
        if (v != a && v != b)
            return v;
    }
    return -1;
}

int sheet_ring_init(sheet_ring *r, const mesh *m, ds_err *err)
{
    memset(r, 0, sizeof *r);
    r->r0 = RING_R0;
    r->r_in = RING_R_IN;
    r->r_out = RING_R_OUT;
    double *ang = malloc(sizeof(double) * (size_t)m->nv);
    double *rad = malloc(sizeof(double) * (size_t)m->nv);
    r->side = malloc((size_t)m->nv);
    int *idx = malloc(sizeof(int) * (size_t)m->nv);
    if (!ang || !rad || !r->side || !idx) {
        free(ang), free(rad), free(idx);
        sheet_ring_free(r);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    int n = 0, nb = 0;
    for (int v = 0; v < m->nv; v++) {
        const double *X = m->x0 + 3 * v;
        rad[v] = hypot(X[0], X[1]);
        ang[v] = atan2(X[1], X[0]);
        int on = fabs(rad[v] - r->r0) < RING_TOL;
        r->side[v] = on ? 0 : (rad[v] < r->r0 ? -1 : 1);
        if (on)
            idx[n++] = v;
        else if (rad[v] > r->r_in && rad[v] < r->r_out)
            nb++;
    }
    if (n < 16) {
        free(ang), free(rad), free(idx);
        sheet_ring_free(r);
        return DS_FAIL(err, DS_EINPUT,
                       "sheet mesh %s has no ring of edges on the circle r = 1 (%d vertices "
                       "on it): --contact-transfer ring, the tension protocol's default, needs "
                       "one (meshes/sheet_r*.msh); or give --contact-transfer smooth",
                       m->path, n);
    }
    g_phi = ang;
    qsort(idx, (size_t)n, sizeof(int), by_angle);
    r->n = n;
    r->v = malloc(sizeof(int) * (size_t)n);
    r->phi = malloc(sizeof(double) * (size_t)n);
    r->R = malloc(sizeof(double) * (size_t)n);
    r->etri = malloc(2 * sizeof(int) * (size_t)n);
    r->idx = malloc(sizeof(int) * (size_t)m->nv);
    r->band = malloc(sizeof(int) * (size_t)(nb + 1));
    r->band_r = malloc(sizeof(double) * (size_t)(nb + 1));
    r->band_phi = malloc(sizeof(double) * (size_t)(nb + 1));
    if (!r->v || !r->idx || !r->phi || !r->R || !r->etri || !r->band || !r->band_r || !r->band_phi) {
        free(ang), free(rad), free(idx);
        sheet_ring_free(r);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    for (int v = 0; v < m->nv; v++)
        r->idx[v] = -1;
    for (int j = 0; j < n; j++) {
        r->idx[idx[j]] = j;
        r->v[j] = idx[j];
        r->phi[j] = ang[idx[j]];
        r->R[j] = r->r0;
    }
    for (int v = 0; v < m->nv; v++)
        if (r->side[v] && rad[v] > r->r_in && rad[v] < r->r_out) {
            r->band[r->nband] = v;
            r->band_r[r->nband] = rad[v];
            r->band_phi[r->nband++] = ang[v];
        }
    free(ang), free(rad), free(idx);
    /* the ring must be one closed chain of edges, each with a triangle
     * inside and one outside */
    for (int j = 0; j < n; j++) {
        int a = r->v[j], b = r->v[(j + 1) % n];
        r->etri[2 * j] = r->etri[2 * j + 1] = -1;
        for (int q = m->vt_start[a]; q < m->vt_start[a + 1]; q++) {
            int t = m->vt_list[q], c = third_vertex(m, t, a, b);
            int has_b = m->tri[3 * t] == b || m->tri[3 * t + 1] == b || m->tri[3 * t + 2] == b;
            if (!has_b || c < 0)
                continue;
            if (r->side[c] < 0)
                r->etri[2 * j] = t;
            else if (r->side[c] > 0)
                r->etri[2 * j + 1] = t;
        }
        if (r->etri[2 * j] < 0 || r->etri[2 * j + 1] < 0) {
            int va = a, vb = b;
            sheet_ring_free(r);
            return DS_FAIL(err, DS_EINPUT,
                           "sheet mesh %s: the vertices %d and %d on the circle r = 1 are not "
                           "joined by an edge between a triangle inside and one outside (no "
                           "closed ring of edges)",
                           m->path, va, vb);
        }
    }
    return DS_OK;
}

void sheet_ring_at(const sheet_ring *r, double psi, int *j, double *s)
{
    const double *phi = r->phi;
    int n = r->n;
    if (psi < phi[0] || psi >= phi[n - 1]) { /* the span across the cut at -pi */
        double span = phi[0] + 2 * M_PI - phi[n - 1];
        double d = psi >= phi[n - 1] ? psi - phi[n - 1] : psi + 2 * M_PI - phi[n - 1];
        *j = n - 1;
        *s = d / span;
        return;
    }
    int lo = 0, hi = n - 1; /* phi[lo] <= psi < phi[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (phi[mid] <= psi)
            lo = mid;
        else
            hi = mid;
    }
    *j = lo;
    *s = (psi - phi[lo]) / (phi[hi] - phi[lo]);
}

/* Radius of the polygon of the droplet's contact line (xy) on the ray at
 * angle phi from the origin; -1 if the ray misses it. */
static double polygon_radius(const mesh *drop, const double *xd, double phi)
{
    double dx = cos(phi), dy = sin(phi);
    for (int q = 0; q < drop->ncl; q++) {
        const double *a = xd + 3 * drop->cl[q], *b = xd + 3 * drop->cl[(q + 1) % drop->ncl];
        double ex = b[0] - a[0], ey = b[1] - a[1];
        double den = dx * ey - dy * ex; /* d x e */
        if (den == 0)
            continue;
        double t = (a[0] * dy - a[1] * dx) / den;   /* (a x d) / (d x e) */
        double rho = (a[0] * ey - a[1] * ex) / den; /* (a x e) / (d x e) */
        if (t >= -1e-12 && t <= 1 + 1e-12 && rho > 0)
            return rho;
    }
    return -1;
}

int sheet_ring_follow(sheet_ring *r, const mesh *drop, const double *xd, double *xs,
                      double *xref, ds_err *err)
{
    double lo = r->r0 - RING_REACH * (r->r0 - r->r_in), hi = r->r0 + RING_REACH * (r->r_out - r->r0);
    for (int j = 0; j < r->n; j++) {
        double R = polygon_radius(drop, xd, r->phi[j]);
        if (R < 0)
            return DS_FAIL(err, DS_ENUMERIC,
                           "the contact line is not star-shaped about the sheet's centre (no "
                           "crossing at angle %.4g): the sheet's ring cannot follow it",
                           r->phi[j]);
        if (R < lo || R > hi)
            return DS_FAIL(err, DS_ENUMERIC,
                           "the contact line left the band the sheet's ring moves in (radius "
                           "%.4g at angle %.4g, band %.3g-%.3g)",
                           R, r->phi[j], lo, hi);
        r->R[j] = R;
    }
    for (int j = 0; j < r->n; j++) {
        int v = r->v[j];
        xs[3 * v] = xref[3 * v] = r->R[j] * cos(r->phi[j]);
        xs[3 * v + 1] = xref[3 * v + 1] = r->R[j] * sin(r->phi[j]);
    }
    for (int b = 0; b < r->nband; b++) {
        int j, v = r->band[b];
        double s, rr = r->band_r[b], ph = r->band_phi[b];
        sheet_ring_at(r, ph, &j, &s);
        double R = (1 - s) * r->R[j] + s * r->R[(j + 1) % r->n];
        double rn = rr < r->r0 ? r->r_in + (rr - r->r_in) * (R - r->r_in) / (r->r0 - r->r_in)
                               : r->r_out - (r->r_out - rr) * (r->r_out - R) / (r->r_out - r->r0);
        xs[3 * v] = xref[3 * v] = rn * cos(ph);
        xs[3 * v + 1] = xref[3 * v + 1] = rn * sin(ph);
    }
    return DS_OK;
}

/* Gradient at ring vertex j of the sheet on one side of the ring (side
 * -1: inside, +1: outside; the ring's own vertices on both): a weighted
 * least-squares quadratic in the vertices within three edges of it on that
 * side (Wendland C2 weights over their largest distance), linear if the
 * quadratic is singular.  Second-order accurate where the chord slope of
 * the triangle next to the ring is first order (it reads the slope half a
 * triangle inward, kappa h / 2 off on a curved bowl).  0 on success. */
#define RING_FIT_DEPTH 3
#define RING_FIT_MAX 128
static int one_sided_gradient(const sheet_ring *r, const mesh *m, const double *xs, int j,
                              int side, double g[2])
{
    int pts[RING_FIT_MAX], np = 0, v0 = r->v[j];
    pts[np++] = v0;
    for (int lo = 0, depth = 0; depth < RING_FIT_DEPTH; depth++) {
        int hi = np;
        for (int q = lo; q < hi; q++)
            for (int e = m->vv_start[pts[q]]; e < m->vv_start[pts[q] + 1]; e++) {
                int v = m->vv_list[e], seen = 0;
                if (r->side[v] == -side)
                    continue;
                for (int t = 0; t < np && !seen; t++)
                    seen = pts[t] == v;
                if (!seen && np < RING_FIT_MAX)
                    pts[np++] = v;
            }
        lo = hi;
    }
    const double *p = xs + 3 * v0;
    double rho = 0;
    for (int q = 1; q < np; q++)
        rho = fmax(rho, hypot(xs[3 * pts[q]] - p[0], xs[3 * pts[q] + 1] - p[1]));
    rho *= 1.01;
    for (int nb = 6; nb >= 3; nb -= 3) {
        double M[6][7] = {{0}};
        for (int q = 0; q < np; q++) {
            const double *x = xs + 3 * pts[q];
            double dx = (x[0] - p[0]) / rho, dy = (x[1] - p[1]) / rho, d = hypot(dx, dy);
            double om = 1 - d, w = om * om * om * om * (4 * d + 1);
            double b[6] = {1, dx, dy, dx * dx, dx * dy, dy * dy};
            for (int a = 0; a < nb; a++) {
                for (int c = 0; c < nb; c++)
                    M[a][c] += w * b[a] * b[c];
                M[a][6] += w * b[a] * (x[2] - p[2]);
            }
        }
        /* Gaussian elimination with partial pivoting on [M | rhs] */
        int ok = 1;
        double scale = M[0][0];
        for (int c = 0; c < nb && ok; c++) {
            int piv = c;
            for (int a = c + 1; a < nb; a++)
                if (fabs(M[a][c]) > fabs(M[piv][c]))
                    piv = a;
            if (!(fabs(M[piv][c]) > 1e-12 * scale)) {
                ok = 0;
                break;
            }
            for (int k = 0; k < 7; k++) {
                double t = M[c][k];
                M[c][k] = M[piv][k];
                M[piv][k] = t;
            }
            for (int a = 0; a < nb; a++)
                if (a != c) {
                    double f = M[a][c] / M[c][c];
                    for (int k = c; k < 7; k++)
                        M[a][k] -= f * M[c][k];
                }
        }
        if (!ok)
            continue;
        g[0] = M[1][6] / M[1][1] / rho;
        g[1] = M[2][6] / M[2][2] / rho;
        return 0;
    }
    return 1;
}

static void tri_unit_normal(const mesh *m, const double *x, int t, double n[3])
{
    const double *a = x + 3 * m->tri[3 * t], *b = x + 3 * m->tri[3 * t + 1],
                 *c = x + 3 * m->tri[3 * t + 2];
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (n[2] < 0)
        l = -l; /* up */
    for (int k = 0; k < 3; k++)
        n[k] /= l;
}

void sheet_ring_normals(const sheet_ring *r, const mesh *m, const double *xs, double *nr)
{
    for (int j = 0; j < r->n; j++) {
        double ni[3], no[3], gi[2], go[2];
        if (one_sided_gradient(r, m, xs, j, -1, gi) == 0 &&
            one_sided_gradient(r, m, xs, j, 1, go) == 0) {
            double li = sqrt(gi[0] * gi[0] + gi[1] * gi[1] + 1),
                   lo = sqrt(go[0] * go[0] + go[1] * go[1] + 1);
            ni[0] = -gi[0] / li, ni[1] = -gi[1] / li, ni[2] = 1 / li;
            no[0] = -go[0] / lo, no[1] = -go[1] / lo, no[2] = 1 / lo;
        } else { /* too few vertices on a side: the ring edge's two triangles */
            tri_unit_normal(m, xs, r->etri[2 * j], ni);
            tri_unit_normal(m, xs, r->etri[2 * j + 1], no);
        }
        double *b = nr + 3 * j;
        for (int k = 0; k < 3; k++)
            b[k] = ni[k] + no[k];
        double l = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
        for (int k = 0; k < 3; k++)
            b[k] /= l;
    }
}
