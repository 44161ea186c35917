/* coupling.c -- base vertices on the sheet: location, interpolation W and
 * the transposed force transfer W^T. */
#include "coupling.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int sheet_contact_init(sheet_contact *c, const mesh *drop, ds_err *err)
{
    memset(c, 0, sizeof *c);
    for (int i = 0; i < drop->nv; i++)
        if (drop->vclass[i] == VTX_BASE || drop->vclass[i] == VTX_CONTACT)
            c->nbase++;
    c->vtx = malloc(sizeof(int) * (size_t)(c->nbase + 1));
    c->tri = malloc(sizeof(int) * (size_t)(c->nbase + 1));
    c->w = malloc(sizeof(double) * 3 * (size_t)(c->nbase + 1));
    c->sw_start = calloc((size_t)(c->nbase + 1), sizeof(int));
    c->cl_prev = malloc(sizeof(int) * (size_t)(c->nbase + 1));
    c->cl_next = malloc(sizeof(int) * (size_t)(c->nbase + 1));
    if (!c->vtx || !c->tri || !c->w || !c->sw_start || !c->cl_prev || !c->cl_next) {
        sheet_contact_free(c);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    int k = 0;
    for (int i = 0; i < drop->nv; i++)
        if (drop->vclass[i] == VTX_BASE || drop->vclass[i] == VTX_CONTACT)
            c->vtx[k++] = i;
    /* contact-line neighbours of each base vertex (-1: not on the line) */
    for (k = 0; k < c->nbase; k++) {
        c->cl_prev[k] = c->cl_next[k] = -1;
        for (int q = 0; q < drop->ncl; q++)
            if (drop->cl[q] == c->vtx[k]) {
                c->cl_prev[k] = drop->cl[(q + drop->ncl - 1) % drop->ncl];
                c->cl_next[k] = drop->cl[(q + 1) % drop->ncl];
            }
    }
    /* the droplet's own spacing at each base vertex, from its initial mesh:
     * the contact line's two edges on the line, base edges elsewhere */
    c->hd = calloc((size_t)(c->nbase + 1), sizeof(double));
    c->reach = calloc((size_t)(c->nbase + 1), sizeof(double));
    c->hsg = calloc(3 * (size_t)(c->nbase + 1), sizeof(double));
    int *kof = malloc(sizeof(int) * (size_t)(drop->nv + 1)), *cnt = calloc((size_t)(c->nbase + 1), sizeof(int));
    if (!c->hd || !c->reach || !c->hsg || !kof || !cnt) {
        free(kof), free(cnt);
        sheet_contact_free(c);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    for (int i = 0; i < drop->nv; i++)
        kof[i] = -1;
    for (k = 0; k < c->nbase; k++)
        kof[c->vtx[k]] = k;
    for (int e = 0; e < drop->ne; e++) {
        int a = kof[drop->edge[2 * e]], b = kof[drop->edge[2 * e + 1]];
        if (a < 0 || b < 0)
            continue;
        int online = c->cl_prev[a] >= 0 && c->cl_prev[b] >= 0 &&
                     (c->cl_prev[a] == c->vtx[b] || c->cl_next[a] == c->vtx[b]);
        const double *pa = drop->x0 + 3 * c->vtx[a], *pb = drop->x0 + 3 * c->vtx[b];
        double l = sqrt((pa[0] - pb[0]) * (pa[0] - pb[0]) + (pa[1] - pb[1]) * (pa[1] - pb[1]) +
                        (pa[2] - pb[2]) * (pa[2] - pb[2]));
        for (int s2 = 0; s2 < 2; s2++) {
            int q = s2 ? b : a;
            if ((c->cl_prev[q] >= 0) != online)
                continue; /* a line vertex counts only its line edges */
            c->hd[q] += l;
            cnt[q]++;
        }
    }
    for (k = 0; k < c->nbase; k++)
        c->hd[k] = cnt[k] ? c->hd[k] / cnt[k] : 0;
    free(kof), free(cnt);
    return DS_OK;
}

int sheet_contact_set_radii(sheet_contact *c, const mesh *sheet, const double *xs, double radius,
                            double across, double line, ds_err *err)
{
    free(c->hs);
    c->hs = calloc((size_t)sheet->nv + 1, sizeof(double));
    int *cnt = calloc((size_t)sheet->nv + 1, sizeof(int));
    if (!c->hs || !cnt) {
        free(cnt);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    c->nhs = sheet->nv;
    for (int e = 0; e < sheet->ne; e++) {
        int a = sheet->edge[2 * e], b = sheet->edge[2 * e + 1];
        double l = hypot(xs[3 * a] - xs[3 * b], xs[3 * a + 1] - xs[3 * b + 1]);
        c->hs[a] += l, c->hs[b] += l;
        cnt[a]++, cnt[b]++;
    }
    for (int v = 0; v < sheet->nv; v++)
        c->hs[v] = cnt[v] ? c->hs[v] / cnt[v] : 0;
    free(cnt);
    c->rho = radius;
    c->rho_n = across > 0 ? across : radius;
    c->rho_t = radius > 0 ? line : 0;
    c->quad = 1;
    return DS_OK;
}

void sheet_contact_free(sheet_contact *c)
{
    free(c->vtx);
    free(c->tri);
    free(c->w);
    free(c->cell_start);
    free(c->cell_tri);
    free(c->cell_fill);
    free(c->sw_start);
    free(c->cl_prev);
    free(c->cl_next);
    free(c->sw_vtx);
    free(c->sw_w);
    free(c->sw_dw);
    free(c->sw_tmp);
    free(c->vcell_start);
    free(c->vcell_v);
    free(c->vcell_fill);
    free(c->hs);
    free(c->hd);
    free(c->reach);
    free(c->hsg);
    free(c->ring_j);
    free(c->ring_n);
    sheet_ring_free(&c->ring);
    memset(c, 0, sizeof *c);
}

int sheet_contact_use_ring(sheet_contact *c, const mesh *sheet, ds_err *err)
{
    DS_TRY(sheet_ring_init(&c->ring, sheet, err));
    c->ring_j = malloc(sizeof(int) * (size_t)(c->nbase + 1));
    c->ring_n = malloc(3 * sizeof(double) * (size_t)c->ring.n);
    if (!c->ring_j || !c->ring_n)
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    for (int k = 0; k < c->nbase; k++)
        c->ring_j[k] = -1;
    c->use_ring = 1;
    return DS_OK;
}

static void xy_bounds(const mesh *sh, const double *xs, double *xmin, double *xmax, double *ymin,
                      double *ymax)
{
    *xmin = *ymin = INFINITY;
    *xmax = *ymax = -INFINITY;
    for (int i = 0; i < sh->nv; i++) {
        *xmin = fmin(*xmin, xs[3 * i]);
        *xmax = fmax(*xmax, xs[3 * i]);
        *ymin = fmin(*ymin, xs[3 * i + 1]);
        *ymax = fmax(*ymax, xs[3 * i + 1]);
    }
}

/* Bucket the sheet triangles by their xy bounding boxes. */
static int build_grid(sheet_contact *c, const mesh *sh, const double *xs)
{
    double xmin, xmax, ymin, ymax;
    xy_bounds(sh, xs, &xmin, &xmax, &ymin, &ymax);
    /* the grid size depends on the triangle count only: allocate once */
    int g = (int)sqrt((double)sh->nt / 2.0) + 1;
    if (!c->cell_start) {
        c->cell_start = malloc(sizeof(int) * (size_t)(g * g + 1));
        c->cell_fill = malloc(sizeof(int) * (size_t)(g * g));
        if (!c->cell_start || !c->cell_fill)
            return -1;
    }
    c->gx = c->gy = g;
    c->x0 = xmin;
    c->y0 = ymin;
    c->hx = (xmax - xmin) / g * (1 + 1e-12) + 1e-300;
    c->hy = (ymax - ymin) / g * (1 + 1e-12) + 1e-300;
    memset(c->cell_start, 0, sizeof(int) * (size_t)(g * g + 1));
    memset(c->cell_fill, 0, sizeof(int) * (size_t)(g * g));
    for (int pass = 0; pass < 2; pass++) {
        for (int t = 0; t < sh->nt; t++) {
            double bx0 = INFINITY, bx1 = -INFINITY, by0 = INFINITY, by1 = -INFINITY;
            for (int k = 0; k < 3; k++) {
                const double *p = xs + 3 * sh->tri[3 * t + k];
                bx0 = fmin(bx0, p[0]);
                bx1 = fmax(bx1, p[0]);
                by0 = fmin(by0, p[1]);
                by1 = fmax(by1, p[1]);
            }
            int i0 = (int)((bx0 - c->x0) / c->hx), i1 = (int)((bx1 - c->x0) / c->hx);
            int j0 = (int)((by0 - c->y0) / c->hy), j1 = (int)((by1 - c->y0) / c->hy);
            i1 = i1 < g ? i1 : g - 1;
            j1 = j1 < g ? j1 : g - 1;
            for (int j = j0; j <= j1; j++)
                for (int i = i0; i <= i1; i++) {
                    int cell = j * g + i;
                    if (!pass)
                        c->cell_start[cell + 1]++;
                    else
                        c->cell_tri[c->cell_start[cell] + c->cell_fill[cell]++] = t;
                }
        }
        if (!pass) {
            for (int q = 0; q < g * g; q++)
                c->cell_start[q + 1] += c->cell_start[q];
            int need = c->cell_start[g * g] + 1;
            if (need > c->cell_cap) {
                free(c->cell_tri);
                c->cell_cap = 2 * need;
                c->cell_tri = malloc(sizeof(int) * (size_t)c->cell_cap);
                if (!c->cell_tri)
                    return -1;
            }
        }
    }
    return 0;
}

/* growth of a disc that the ring cuts (smooth_weights) */
#define RING_GROW 1.5

/* Bucket the sheet vertices by xy in cells of size >= rho (the largest
 * reach, grown twice by RING_GROW with the ring). */
static int build_vertex_grid(sheet_contact *c, const mesh *sh, const double *xs)
{
    double xmin, xmax, ymin, ymax;
    xy_bounds(sh, xs, &xmin, &xmax, &ymin, &ymax);
    double span = fmax(xmax - xmin, ymax - ymin), rmax = 0;
    for (int k = 0; k < c->nbase; k++)
        rmax = fmax(rmax, c->reach[k]);
    if (c->use_ring)
        rmax *= RING_GROW * RING_GROW;
    int g = (int)(span / rmax);
    g = g < 1 ? 1 : (g > 512 ? 512 : g);
    if (g * g > c->vcell_cap) {
        free(c->vcell_start);
        free(c->vcell_fill);
        c->vcell_cap = g * g;
        c->vcell_start = malloc(sizeof(int) * (size_t)(g * g + 1));
        c->vcell_fill = malloc(sizeof(int) * (size_t)(g * g));
        if (!c->vcell_start || !c->vcell_fill)
            return -1;
    }
    if (sh->nv > c->vnv) {
        free(c->vcell_v);
        c->vnv = sh->nv;
        c->vcell_v = malloc(sizeof(int) * (size_t)sh->nv);
        if (!c->vcell_v)
            return -1;
    }
    c->vg = g;
    c->vx0 = xmin;
    c->vy0 = ymin;
    c->vh = span / g * (1 + 1e-12) + 1e-300;
    memset(c->vcell_start, 0, sizeof(int) * (size_t)(g * g + 1));
    memset(c->vcell_fill, 0, sizeof(int) * (size_t)(g * g));
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < sh->nv; i++) {
            int ci = (int)((xs[3 * i] - xmin) / c->vh), cj = (int)((xs[3 * i + 1] - ymin) / c->vh);
            ci = ci < g ? ci : g - 1;
            cj = cj < g ? cj : g - 1;
            int cell = cj * g + ci;
            if (!pass)
                c->vcell_start[cell + 1]++;
            else
                c->vcell_v[c->vcell_start[cell] + c->vcell_fill[cell]++] = i;
        }
        if (!pass)
            for (int q = 0; q < g * g; q++)
                c->vcell_start[q + 1] += c->vcell_start[q];
    }
    return 0;
}

static double wendland(double q)
{
    if (q >= 1)
        return 0;
    double om = 1 - q, om2 = om * om;
    return om2 * om2 * (4 * q + 1);
}

/* Moving-least-squares shape functions at xy point p over the n neighbours
 * nb (positions xs): N_k = phi_k b_k . M^-1 e_1 with b_k the basis at A (x_k
 * - p) and M = sum phi_k b_k b_k^T, phi_k = phi(|A (x_k - p)|).  A
 * (row-major 2x2) scales the plane to the kernel's support: I/rho for a disc
 * of radius rho, rows t/rho_t and n/rho_n for an ellipse.  The shape
 * functions are the blend (1 - alpha) N_lin + alpha N_quad of the linear
 * basis (1, dx, dy) and the quadratic one (1, dx, dy, dx^2, dx dy, dy^2)
 * (alpha = 0: linear alone).  Both reproduce linear fields exactly for any
 * invertible A, so does the blend; at alpha = 1 they reproduce quadratics,
 * and a curved sheet is read without the linear fit's bias kappa rho^2
 * m2 / 2 (docs/model.md section 8, "The sheet under the base").  C2 in p
 * for fixed alpha (Wendland C2 weights phi).  Returns 0, or 1 if the
 * linear M is singular (fewer than three non-collinear neighbours in
 * reach); a singular quadratic M falls back to the linear basis. */
static int mls_shape(const double *p, int n, const int *nb, const double *xs, const double A[4],
                     double alpha, double *N)
{
    double M[6][6] = {{0}};
    int nb6 = alpha > 0 ? 6 : 3;
    for (int k = 0; k < n; k++) {
        double ex = xs[3 * nb[k]] - p[0], ey = xs[3 * nb[k] + 1] - p[1];
        double dx = A[0] * ex + A[1] * ey, dy = A[2] * ex + A[3] * ey;
        double phi = wendland(sqrt(dx * dx + dy * dy));
        double b[6] = {1, dx, dy, dx * dx, dx * dy, dy * dy};
        for (int i = 0; i < nb6; i++)
            for (int j = i; j < nb6; j++)
                M[i][j] += phi * b[i] * b[j];
    }
    /* linear: c = M3^-1 e_1, the first column of the inverse, by cofactors */
    double c0 = M[1][1] * M[2][2] - M[1][2] * M[1][2], c1 = M[0][2] * M[1][2] - M[0][1] * M[2][2],
           c2 = M[0][1] * M[1][2] - M[0][2] * M[1][1];
    double det = M[0][0] * c0 + M[0][1] * c1 + M[0][2] * c2;
    if (!(fabs(det) > 1e-10 * M[0][0] * M[0][0] * M[0][0]))
        return 1;
    c0 /= det, c1 /= det, c2 /= det;
    /* quadratic: c = M6^-1 e_1 by Cholesky (M6 is SPD when its 6 basis
     * functions are independent on the neighbours) */
    double q[6] = {0};
    if (alpha > 0) {
        double L[6][6] = {{0}};
        for (int j = 0; j < 6 && alpha > 0; j++) {
            double d = M[j][j];
            for (int m = 0; m < j; m++)
                d -= L[j][m] * L[j][m];
            if (!(d > 1e-12 * M[0][0])) {
                alpha = 0; /* degenerate: the linear basis alone */
                break;
            }
            L[j][j] = sqrt(d);
            for (int i = j + 1; i < 6; i++) {
                double v = M[j][i];
                for (int m = 0; m < j; m++)
                    v -= L[i][m] * L[j][m];
                L[i][j] = v / L[j][j];
            }
        }
        if (alpha > 0) {
            double y[6];
            for (int i = 0; i < 6; i++) { /* L y = e_1 */
                double v = i == 0 ? 1 : 0;
                for (int m = 0; m < i; m++)
                    v -= L[i][m] * y[m];
                y[i] = v / L[i][i];
            }
            for (int i = 5; i >= 0; i--) { /* L^T q = y */
                double v = y[i];
                for (int m = i + 1; m < 6; m++)
                    v -= L[m][i] * q[m];
                q[i] = v / L[i][i];
            }
        }
    }
    for (int k = 0; k < n; k++) {
        double ex = xs[3 * nb[k]] - p[0], ey = xs[3 * nb[k] + 1] - p[1];
        double dx = A[0] * ex + A[1] * ey, dy = A[2] * ex + A[3] * ey;
        double lin = c0 + c1 * dx + c2 * dy;
        double quad = alpha > 0 ? q[0] + q[1] * dx + q[2] * dy + q[3] * dx * dx + q[4] * dx * dy +
                                      q[5] * dy * dy
                                : 0;
        N[k] = wendland(sqrt(dx * dx + dy * dy)) * ((1 - alpha) * lin + alpha * quad);
    }
    return 0;
}

/* Quadratic share alpha of the disc at ratio R = its radius / hs(p): the
 * quadratic basis (6 coefficients) needs the disc to hold enough sheet
 * vertices, ~3.6 R^2 on a mesh of equilateral triangles: 8 at R = 1.5, 15
 * at 2; it gains where the sheet is finer than the disc.  0 up to R =
 * QUAD_R0, 1 from QUAD_R1, C1 between. */
#define QUAD_R0 1.5
#define QUAD_R1 2.0
static double quad_share(double R)
{
    if (R <= QUAD_R0)
        return 0;
    if (R >= QUAD_R1)
        return 1;
    double t = (R - QUAD_R0) / (QUAD_R1 - QUAD_R0);
    return t * t * (3 - 2 * t);
}

/* Kernel matrix A (mls_shape) of base vertex k where the sheet's local
 * spacing is hsv, its support widened by scale (1 but where the ring cuts
 * the disc): the disc of radius rho max(hsv, hd_k), or on the contact
 * line the ellipse rho_n hsv across the line and rho_t max(hsv, hd_k)
 * along it (direction from its two neighbours; a collapsed line keeps the
 * disc).  The transfer resolves the coarser of the two meshes along the
 * line and the sheet across it.  Returns the quadratic share of the basis:
 * quad_share on the disc of an interior base vertex (under the base, where
 * the sheet is smooth), 0 on the contact line (across the ridge). */
static double kernel_matrix(const sheet_contact *c, int k, const double *xd, double hsv,
                            double scale, double A[4])
{
    double hmax = fmax(hsv, c->hd[k]);
    A[0] = A[3] = 1 / (c->rho * hmax * scale);
    A[1] = A[2] = 0;
    if (c->rho_t > 0 && c->cl_prev[k] >= 0) {
        const double *a = xd + 3 * c->cl_prev[k], *b = xd + 3 * c->cl_next[k];
        double tx = b[0] - a[0], ty = b[1] - a[1], tl = sqrt(tx * tx + ty * ty);
        if (tl > 0) {
            double rt = c->rho_t * hmax * scale, rn = c->rho_n * hsv * scale;
            tx /= tl, ty /= tl;
            A[0] = tx / rt, A[1] = ty / rt;
            A[2] = -ty / rn, A[3] = tx / rn;
            return 0;
        }
    }
    /* the contact line keeps the linear basis even on its disc (--coupling-line 0) */
    return c->quad && c->cl_prev[k] < 0 ? quad_share(c->rho * hmax / hsv) : 0;
}

/* Largest radius of base vertex k's support at sheet spacing hsv. */
static double kernel_reach(const sheet_contact *c, int k, double hsv)
{
    double f = (c->rho_t > 0 && c->cl_prev[k] >= 0) ? fmax(c->rho_t, c->rho_n) : c->rho;
    return f * fmax(hsv, c->hd[k]);
}

/* Ring transfer of contact-line vertex k (--contact-transfer ring): its
 * height is the mean of the ring's heights under its own hat function N_k
 * along the droplet's line (angles about the origin), W_kj = N_k(phi_j)
 * l_j / sum, l_j the ring vertex's angular share; its force goes back
 * through the same weights.  The load of one droplet vertex is so spread
 * over the ring vertices between its two line neighbours, as the
 * droplet's own piecewise-linear line load is, instead of raising a tent
 * at one ring vertex.  The weights are corrected to reproduce fields
 * linear in the angle (a one-dimensional moving least squares with weight
 * N_k l_j), so that an unevenly spaced line does not shift the point it
 * reads by (d2 - d1) / 3 along itself.  A ring coarser than the line (no ring vertex
 * strictly between the neighbours) falls back to the two ring vertices
 * around the droplet vertex.  Writes the ring vertices and weights if vtx
 * is non-NULL; returns their count. */
static double ang_from(double a, double from)
{
    double d = fmod(a - from, 2 * M_PI);
    return d < 0 ? d + 2 * M_PI : d;
}
#define RING_WMAX 256 /* ring vertices under one droplet vertex's hat */
static int ring_weights(const sheet_contact *c, int k, const double *xd, int *vtx, double *w)
{
    double dphi[RING_WMAX];
    const sheet_ring *r = &c->ring;
    const double *p = xd + 3 * c->vtx[k], *a = xd + 3 * c->cl_prev[k], *b = xd + 3 * c->cl_next[k];
    double pa = atan2(a[1], a[0]), pk = atan2(p[1], p[0]), pb = atan2(b[1], b[0]);
    double dk = ang_from(pk, pa), db = ang_from(pb, pa); /* 0 < dk < db going round */
    int j0, n = 0;
    double s0, sum = 0;
    sheet_ring_at(r, pa, &j0, &s0);
    for (int q = 1; q <= r->n; q++) {
        int j = (j0 + q) % r->n;
        double d = ang_from(r->phi[j], pa);
        if (d >= db || (q > 1 && d == 0))
            break;
        if (d <= 0)
            continue;
        double N = d <= dk ? d / dk : (db - d) / (db - dk);
        double l = 0.5 * ang_from(r->phi[(j + 1) % r->n], r->phi[(j + r->n - 1) % r->n]);
        if (vtx) {
            vtx[n] = r->v[j];
            w[n] = N * l;
            dphi[n < RING_WMAX ? n : RING_WMAX - 1] = d - dk;
        }
        n++;
    }
    if (n < 2) {
        int j;
        double sr;
        sheet_ring_at(r, pk, &j, &sr);
        if (vtx) {
            vtx[0] = r->v[j], vtx[1] = r->v[(j + 1) % r->n];
            w[0] = 1 - sr, w[1] = sr;
        }
        return 2;
    }
    if (!vtx)
        return n;
    if (n > RING_WMAX)
        return -1;
    /* linear in the angle: w_j (m2 - m1 d_j) / (m0 m2 - m1^2) with the
     * moments m_i = sum w_j d_j^i, d_j = phi_j - psi_k */
    double m0 = 0, m1 = 0, m2 = 0;
    for (int q = 0; q < n; q++) {
        m0 += w[q];
        m1 += w[q] * dphi[q];
        m2 += w[q] * dphi[q] * dphi[q];
    }
    double det = m0 * m2 - m1 * m1;
    if (n == 2 || !(det > 1e-12 * m0 * m2)) {
        for (int q = 0; q < n; q++)
            sum += w[q];
        for (int q = 0; q < n; q++)
            w[q] /= sum; /* the constant fit alone */
        return n;
    }
    for (int q = 0; q < n; q++)
        w[q] *= (m2 - m1 * dphi[q]) / det;
    return n;
}

/* The sheet vertices within base vertex k's support widened by scale
 * (with the ring: inside the ring only), into nb if non-NULL; their count. */
static int disc_vertices(const sheet_contact *c, int k, const double *p, const double *xs,
                         double scale, int *nb)
{
    double reach = c->reach[k] * scale;
    int ci = (int)floor((p[0] - c->vx0) / c->vh), cj = (int)floor((p[1] - c->vy0) / c->vh), n = 0;
    for (int j = cj - 1; j <= cj + 1; j++)
        for (int i = ci - 1; i <= ci + 1; i++) {
            if (i < 0 || j < 0 || i >= c->vg || j >= c->vg)
                continue;
            int cell = j * c->vg + i;
            for (int m = c->vcell_start[cell]; m < c->vcell_start[cell + 1]; m++) {
                int v = c->vcell_v[m];
                double dx = p[0] - xs[3 * v], dy = p[1] - xs[3 * v + 1];
                if (dx * dx + dy * dy >= reach * reach)
                    continue;
                if (c->use_ring && c->ring.side[v] > 0)
                    continue;
                if (nb)
                    nb[n] = v;
                n++;
            }
        }
    return n;
}

/* MLS shape functions of base vertex k over its n support vertices at
 * c->sw_vtx + q0 (support widened by scale), into c->sw_w, and their xy
 * gradients into c->sw_dw (central differences, step 1e-5 of the
 * narrowest reach; the radii follow hs(p) in the quotients too).  1 if
 * the MLS is singular. */
static int disc_shape(sheet_contact *c, int k, const double *xd, const double *xs, int q0, int n,
                      double scale)
{
    const double *p = xd + 3 * c->vtx[k], *hg = c->hsg + 3 * k;
    const int *nb = c->sw_vtx + q0;
    double *N = c->sw_w + q0, *G = c->sw_tmp, A[4], pp[2];
    double hstep = 1e-5 * c->rho_n * hg[0];
    double alpha = kernel_matrix(c, k, xd, hg[0], scale, A);
    if (mls_shape(p, n, nb, xs, A, alpha, N))
        return 1;
    for (int d = 0; d < 2; d++) {
        pp[0] = p[0], pp[1] = p[1];
        pp[d] += hstep;
        alpha = kernel_matrix(c, k, xd, hg[0] + hstep * hg[1 + d], scale, A);
        if (mls_shape(pp, n, nb, xs, A, alpha, G))
            return 1;
        pp[d] -= 2 * hstep;
        alpha = kernel_matrix(c, k, xd, hg[0] - hstep * hg[1 + d], scale, A);
        if (mls_shape(pp, n, nb, xs, A, alpha, G + n))
            return 1;
        for (int q = 0; q < n; q++)
            c->sw_dw[2 * (q0 + q) + d] = (G[q] - G[n + q]) / (2 * hstep);
    }
    return 0;
}

/* Smooth transfer weights of every base vertex: the MLS shape functions
 * of the sheet vertices in its support, and their xy gradients (central
 * differences of the shape functions, step 1e-5 of the narrowest radius: ~1e-9
 * accurate; the support follows the sheet's spacing hs(p), linear in the
 * sheet triangle below p, so the radii move with p in the quotients too). */
static int smooth_weights(sheet_contact *c, const double *xd, const double *xs)
{
    int nnz = 0;
    for (int pass = 0; pass < 2; pass++) {
        nnz = 0;
        for (int k = 0; k < c->nbase; k++) {
            const double *p = xd + 3 * c->vtx[k];
            int q0 = nnz;
            if (c->use_ring && c->cl_prev[k] >= 0) {
                int nr = ring_weights(c, k, xd, pass ? c->sw_vtx + q0 : NULL,
                                      pass ? c->sw_w + q0 : NULL);
                if (nr < 0)
                    return 1;
                nnz += nr;
                if (pass) {
                    c->ring_j[k] = 1;
                    c->sw_start[k] = q0;
                    c->sw_start[k + 1] = nnz;
                    for (int q = 2 * q0; q < 2 * nnz; q++)
                        c->sw_dw[q] = 0;
                }
                continue;
            }
            /* ring: the rest of the base reads the sheet inside the ring; a
             * disc that the ring cuts may hold too few vertices, then it
             * grows by RING_GROW up to twice (the vertex grid is built for
             * that reach) */
            int ntry = c->use_ring ? 3 : 1, singular = 1;
            double scale = 1;
            for (int tr = 0; tr < ntry && singular; tr++, scale *= RING_GROW) {
                nnz = q0 + disc_vertices(c, k, p, xs, scale, pass ? c->sw_vtx + q0 : NULL);
                if (!pass) {
                    singular = tr + 1 < ntry; /* count the widest disc */
                    continue;
                }
                c->sw_start[k] = q0;
                c->sw_start[k + 1] = nnz;
                singular = disc_shape(c, k, xd, xs, q0, nnz - q0, scale);
            }
            if (singular)
                return 1;
        }
        if (!pass && nnz > c->sw_cap) {
            free(c->sw_vtx);
            free(c->sw_w);
            free(c->sw_dw);
            free(c->sw_tmp);
            c->sw_cap = 2 * nnz;
            c->sw_vtx = malloc(sizeof(int) * (size_t)c->sw_cap);
            c->sw_w = malloc(sizeof(double) * (size_t)c->sw_cap);
            c->sw_dw = malloc(2 * sizeof(double) * (size_t)c->sw_cap);
            c->sw_tmp = malloc(2 * sizeof(double) * (size_t)c->sw_cap);
            if (!c->sw_vtx || !c->sw_w || !c->sw_dw || !c->sw_tmp)
                return -1;
        }
    }
    return 0;
}

/* The sheet's spacing hs and its xy gradient at base vertex k, linear in
 * its sheet triangle (barycentric weights c->w). */
static void spacing_at(sheet_contact *c, int k, const mesh *sh, const double *xs)
{
    const int *v = sh->tri + 3 * c->tri[k];
    const double *a = xs + 3 * v[0], *b = xs + 3 * v[1], *d = xs + 3 * v[2];
    double det = (b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]);
    double h0 = c->hs[v[0]], h1 = c->hs[v[1]], h2 = c->hs[v[2]];
    double *g = c->hsg + 3 * k;
    g[0] = c->w[3 * k] * h0 + c->w[3 * k + 1] * h1 + c->w[3 * k + 2] * h2;
    g[1] = ((h1 - h0) * (d[1] - a[1]) - (h2 - h0) * (b[1] - a[1])) / det;
    g[2] = (-(h1 - h0) * (d[0] - a[0]) + (h2 - h0) * (b[0] - a[0])) / det;
}

/* xy barycentric coordinates of point p in triangle t; 1 if inside. */
static int bary_xy(const mesh *sh, const double *xs, int t, const double *p, double w[3])
{
    const double *a = xs + 3 * sh->tri[3 * t], *b = xs + 3 * sh->tri[3 * t + 1],
                 *d = xs + 3 * sh->tri[3 * t + 2];
    double det = (b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]);
    w[1] = ((p[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (p[1] - a[1])) / det;
    w[2] = ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])) / det;
    w[0] = 1 - w[1] - w[2];
    const double tol = -1e-10;
    return w[0] >= tol && w[1] >= tol && w[2] >= tol;
}

int sheet_contact_locate(sheet_contact *c, const mesh *drop, const double *xd, const mesh *sheet,
                         const double *xs, ds_err *err)
{
    if (build_grid(c, sheet, xs))
        return DS_FAIL(err, DS_ENUMERIC, "out of memory locating the droplet on the sheet");
    for (int k = 0; k < c->nbase; k++) {
        const double *p = xd + 3 * c->vtx[k];
        int i = (int)((p[0] - c->x0) / c->hx), j = (int)((p[1] - c->y0) / c->hy);
        int found = -1;
        if (i >= 0 && j >= 0 && i < c->gx && j < c->gy) {
            int cell = j * c->gx + i;
            for (int q = c->cell_start[cell]; q < c->cell_start[cell + 1] && found < 0; q++) {
                double w[3];
                if (bary_xy(sheet, xs, c->cell_tri[q], p, w)) {
                    found = c->cell_tri[q];
                    memcpy(c->w + 3 * k, w, sizeof w);
                }
            }
        }
        if (found < 0)
            return DS_FAIL(err, DS_ENUMERIC,
                           "droplet base vertex %d at (%.4g, %.4g) is not above the sheet",
                           c->vtx[k], p[0], p[1]);
        c->tri[k] = found;
    }
    if (c->rho > 0) {
        c->hs_cl_min = INFINITY, c->hs_cl_max = 0, c->hd_cl_min = INFINITY;
        for (int k = 0; k < c->nbase; k++) {
            spacing_at(c, k, sheet, xs);
            /* margin: the difference quotients move the support by 1e-6 */
            c->reach[k] = kernel_reach(c, k, c->hsg[3 * k]) * (1 + 1e-5);
            if (c->cl_prev[k] >= 0) {
                c->hs_cl_min = fmin(c->hs_cl_min, c->hsg[3 * k]);
                c->hs_cl_max = fmax(c->hs_cl_max, c->hsg[3 * k]);
                c->hd_cl_min = fmin(c->hd_cl_min, c->hd[k]);
            }
        }
        if (build_vertex_grid(c, sheet, xs))
            return DS_FAIL(err, DS_ENUMERIC, "out of memory locating the droplet on the sheet");
        int rc = smooth_weights(c, xd, xs);
        if (rc < 0)
            return DS_FAIL(err, DS_ENUMERIC, "out of memory locating the droplet on the sheet");
        if (rc > 0)
            return DS_FAIL(err, DS_ENUMERIC,
                           "a droplet base vertex has fewer than three sheet vertices in "
                           "reach of the coupling radius %.3g local spacings (sheet torn or "
                           "radius too small)",
                           c->rho);
    }
    return DS_OK;
}

double sheet_spacing_at_line(const sheet_contact *c, const mesh *sheet)
{
    double sum = 0;
    int n = 0;
    for (int k = 0; k < c->nbase && c->hs; k++) {
        if (c->cl_prev[k] < 0)
            continue;
        const int *v = sheet->tri + 3 * c->tri[k];
        for (int a = 0; a < 3; a++)
            sum += c->w[3 * k + a] * c->hs[v[a]];
        n++;
    }
    return n ? sum / n : 0;
}

void sheet_contact_follow(const sheet_contact *c, const mesh *sheet, const double *xs_old,
                          const double *xs, double *xd)
{
    for (int k = 0; k < c->nbase; k++) {
        double *p = xd + 3 * c->vtx[k];
        if (c->rho > 0) {
            double z = 0;
            for (int q = c->sw_start[k]; q < c->sw_start[k + 1]; q++) {
                int j = c->sw_vtx[q];
                double w = c->sw_w[q];
                p[0] += w * (xs[3 * j] - xs_old[3 * j]);
                p[1] += w * (xs[3 * j + 1] - xs_old[3 * j + 1]);
                z += w * xs[3 * j + 2];
            }
            p[2] = z;
            continue;
        }
        const int *v = sheet->tri + 3 * c->tri[k];
        for (int a = 0; a < 3; a++)
            p[a] = c->w[3 * k] * xs[3 * v[0] + a] + c->w[3 * k + 1] * xs[3 * v[1] + a] +
                   c->w[3 * k + 2] * xs[3 * v[2] + a];
    }
}

void sheet_contact_transfer(const sheet_contact *c, const mesh *sheet, const double *fd,
                            double *fs)
{
    memset(fs, 0, sizeof(double) * 3 * (size_t)sheet->nv);
    for (int k = 0; k < c->nbase; k++) {
        const double *f = fd + 3 * c->vtx[k];
        if (c->rho > 0) {
            for (int q = c->sw_start[k]; q < c->sw_start[k + 1]; q++)
                for (int a = 0; a < 3; a++)
                    fs[3 * c->sw_vtx[q] + a] += c->sw_w[q] * f[a];
            continue;
        }
        const int *v = sheet->tri + 3 * c->tri[k];
        for (int q = 0; q < 3; q++)
            for (int a = 0; a < 3; a++)
                fs[3 * v[q] + a] += c->w[3 * k + q] * f[a];
    }
}

void sheet_contact_normals(const sheet_contact *c, const mesh *sheet, const double *xs,
                           double *n)
{
    if (c->use_ring)
        sheet_ring_normals(&c->ring, sheet, xs, c->ring_n);
    for (int k = 0; k < c->nbase; k++) {
        double N[3];
        if (c->use_ring && c->ring_j[k] >= 0) {
            /* on the ring: the bisector of the sheet's two slopes, averaged
             * with the transfer weights */
            N[0] = N[1] = N[2] = 0;
            for (int q = c->sw_start[k]; q < c->sw_start[k + 1]; q++) {
                const double *a = c->ring_n + 3 * c->ring.idx[c->sw_vtx[q]];
                for (int d = 0; d < 3; d++)
                    N[d] += c->sw_w[q] * a[d];
            }
        } else if (c->rho > 0) {
            /* grad of z = sum w_k z_k: normal (dz/dx, dz/dy, -1) */
            double gx = 0, gy = 0;
            for (int q = c->sw_start[k]; q < c->sw_start[k + 1]; q++) {
                double z = xs[3 * c->sw_vtx[q] + 2];
                gx += c->sw_dw[2 * q] * z;
                gy += c->sw_dw[2 * q + 1] * z;
            }
            N[0] = gx;
            N[1] = gy;
            N[2] = -1;
        } else {
            const int *v = sheet->tri + 3 * c->tri[k];
            const double *a = xs + 3 * v[0], *b = xs + 3 * v[1], *d = xs + 3 * v[2];
            double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            double e2[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
            N[0] = e1[1] * e2[2] - e1[2] * e2[1];
            N[1] = e1[2] * e2[0] - e1[0] * e2[2];
            N[2] = e1[0] * e2[1] - e1[1] * e2[0];
        }
        double *p = n + 3 * c->vtx[k];
        double l = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
        if (N[0] * p[0] + N[1] * p[1] + N[2] * p[2] < 0)
            l = -l; /* keep the orientation of the droplet's base normal */
        for (int q = 0; q < 3; q++)
            p[q] = N[q] / l;
    }
}
