/* sheet_elastic.c -- tuned Skalak and bending kernels of the elastic sheet and
 * the set-up of their per-element data.  Contract: sheet_elastic.h; the
 * derivations: docs/kernels.md, "Sheet kernels".
 *
 * Both tuned kernels avoid write races the same way: each triangle writes the
 * forces on its three corners into its own slots of a buffer, and a second
 * loop over vertices adds up the slots listed for it in a vertex -> corner
 * CSR.  The sums run in a fixed order, so the forces are bitwise the same for
 * any number of threads. */
#include "sheet_elastic.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "blocking.h"
#include "vec3.h"

/* ---- shared helpers ---------------------------------------------------- */

static void sheet_corners_free(sheet_corners *c)
{
    free(c->corner);
    free(c->vc_start);
    free(c->vc_list);
    memset(c, 0, sizeof *c);
}

/* SoA corners and the CSR vertex -> corner offsets 3k*nt + t, ascending per
 * vertex (so the gather order, hence the rounding, is fixed). */
static int sheet_corners_init(sheet_corners *c, int nv, int nt, const int *tri)
{
    c->nv = nv;
    c->nt = nt;
    c->corner = malloc((size_t)3 * nt * sizeof *c->corner);
    c->vc_start = calloc((size_t)nv + 1, sizeof *c->vc_start);
    c->vc_list = malloc((size_t)3 * nt * sizeof *c->vc_list);
    int *fill = calloc((size_t)nv + 1, sizeof *fill);
    if (!c->corner || !c->vc_start || !c->vc_list || !fill) {
        free(fill);
        sheet_corners_free(c);
        return SHEET_ENOMEM;
    }
    for (int t = 0; t < nt; t++)
        for (int k = 0; k < 3; k++) {
            c->corner[k * nt + t] = tri[3 * t + k];
            c->vc_start[tri[3 * t + k] + 1]++;
        }
    for (int v = 0; v < nv; v++)
        c->vc_start[v + 1] += c->vc_start[v];
    for (int k = 0; k < 3; k++) /* k outer: offsets come out ascending */
        for (int t = 0; t < nt; t++) {
            int v = tri[3 * t + k];
            c->vc_list[c->vc_start[v] + fill[v]++] = 3 * k * nt + t;
        }
    free(fill);
    return 0;
}
static int check_indices(int nv, int nt, const int *tri)
{
    if (nv <= 0 || nt <= 0)
        return SHEET_EMESH;
    for (int c = 0; c < 3 * nt; c++)
        if (tri[c] < 0 || tri[c] >= nv)
            return SHEET_EMESH;
    for (int t = 0; t < nt; t++)
        if (tri[3 * t] == tri[3 * t + 1] || tri[3 * t + 1] == tri[3 * t + 2] ||
            tri[3 * t + 2] == tri[3 * t])
            return SHEET_EMESH;
    return 0;
}

/* force[v] = sum over the corners of v of their slots in work (SoA, 9*nt).
 * Called inside a parallel region (orphaned worksharing loop). */
static void gather_corners(const sheet_corners *c, const double *restrict work,
                           double *restrict force)
{
    const int nt = c->nt;
#pragma omp for schedule(static)
    for (int v = 0; v < c->nv; v++) {
        double f0 = 0.0, f1 = 0.0, f2 = 0.0;
        for (int p = c->vc_start[v]; p < c->vc_start[v + 1]; p++) {
            const double *w = work + c->vc_list[p];
            f0 += w[0];
            f1 += w[nt];
            f2 += w[2 * nt];
        }
        force[3 * v] = f0;
        force[3 * v + 1] = f1;
        force[3 * v + 2] = f2;
    }
}

/* ---- Skalak ------------------------------------------------------------- */

void skalak_tris_free(skalak_tris *s)
{
    if (!s)
        return;
    free(s->tri);
    free(s->x_ref);
    free(s->shape);
    sheet_corners_free(&s->cn);
    free(s->work);
    memset(s, 0, sizeof *s);
}

int skalak_tris_set_reference(skalak_tris *s, const double *x_ref)
{
    const int nt = s->nt, *tri = s->tri;
    memcpy(s->x_ref, x_ref, (size_t)3 * s->nv * sizeof *x_ref);
    for (int t = 0; t < nt; t++) {
        const double *X0 = x_ref + 3 * tri[3 * t], *X1 = x_ref + 3 * tri[3 * t + 1],
                     *X2 = x_ref + 3 * tri[3 * t + 2];
        double E1[3], E2[3];
        vsub(X1, X0, E1);
        vsub(X2, X0, E2);
        /* D_ref = [[a, b], [0, c]] in the frame e1 = E1/a, e2 _|_ e1 in-plane */
        double a = sqrt(vdot(E1, E1));
        double b = a > 0.0 ? vdot(E1, E2) / a : 0.0;
        double c2 = vdot(E2, E2) - b * b;
        double c = c2 > 0.0 ? sqrt(c2) : 0.0;
        if (!(a > 0.0) || !(c > 1e-12 * a))
            return SHEET_EMESH;
        s->shape[t] = 1.0 / a;
        s->shape[nt + t] = -b / (a * c);
        s->shape[2 * nt + t] = 1.0 / c;
        s->shape[3 * nt + t] = 0.5 * a * c;
    }
    return 0;
}

int skalak_tris_init(skalak_tris *s, int nv, int nt, const int *tri, const double *x_ref)
{
    memset(s, 0, sizeof *s);
    int rc = check_indices(nv, nt, tri);
    if (rc)
        return rc;
    s->nv = nv;
    s->nt = nt;
    s->tri = malloc((size_t)3 * nt * sizeof *s->tri);
    s->x_ref = malloc((size_t)3 * nv * sizeof *s->x_ref);
    s->shape = malloc((size_t)4 * nt * sizeof *s->shape);
    s->work = malloc((size_t)9 * nt * sizeof *s->work);
    if (!s->tri || !s->x_ref || !s->shape || !s->work) {
        skalak_tris_free(s);
        return SHEET_ENOMEM;
    }
    memcpy(s->tri, tri, (size_t)3 * nt * sizeof *tri);
    if (skalak_tris_set_reference(s, x_ref)) {
        skalak_tris_free(s);
        return SHEET_EMESH;
    }
    rc = sheet_corners_init(&s->cn, nv, nt, tri);
    if (rc) {
        skalak_tris_free(s);
        return rc;
    }
    return 0;
}

/* The Skalak density and its derivative S = dw/dC, a 2x2 symmetric matrix:
 *   dI1/dC = 1, dI2/dC = adj C  =>  S = (kS/6)(I1 + 1) 1 + ((kA I2 - kS)/6) adj C,
 * adj C = [[C22, -C12], [-C12, C11]]. */
static inline double skalak_density(double C11, double C12, double C22, double kS, double kA,
                                    double *S11, double *S12, double *S22)
{
    double I1 = C11 + C22 - 2.0;
    double I2 = C11 * C22 - C12 * C12 - 1.0;
    double ws = kS / 6.0 * (I1 + 1.0);
    double wa = (kA * I2 - kS) / 6.0;
    *S11 = ws + wa * C22;
    *S22 = ws + wa * C11;
    *S12 = -wa * C12;
    return kS / 12.0 * (I1 * I1 + 2.0 * I1 - 2.0 * I2) + kA / 12.0 * I2 * I2;
}

/* Deformation-gradient form: F = [x1-x0, x2-x0] B with B = D_ref^{-1} upper
 * triangular, so F_1 = b11 d1 and F_2 = b12 d1 + b22 d2.  dW/dF = 2 A F S
 * (first Piola stress times area) and dW/d[d1 d2] = (dW/dF) B^T.
 * Written component by component over structure-of-arrays data so that the
 * triangle loop vectorises across triangles (gathers of x, unit-stride rest). */
void skalak_energy_forces(skalak_tris *s, const double *x, double kS, double kA,
                          double *force, double *energy)
{
    const int nt = s->nt;
    const int *restrict c0 = s->cn.corner, *restrict c1 = c0 + nt, *restrict c2 = c0 + 2 * nt;
    const double *restrict B11 = s->shape, *restrict B12 = s->shape + nt,
                           *restrict B22 = s->shape + 2 * nt, *restrict Aref = s->shape + 3 * nt;
    double *restrict work = s->work;
    const double ks6 = kS / 6.0, ka6 = kA / 6.0, ks12 = kS / 12.0, ka12 = kA / 12.0;
    double e_sum = 0.0;
#pragma omp parallel if (nt >= SHEET_PAR_MIN_TRIS)
    {
#pragma omp for simd schedule(simd : static) reduction(+ : e_sum)
        for (int t = 0; t < nt; t++) {
            const int i0 = 3 * c0[t], i1 = 3 * c1[t], i2 = 3 * c2[t];
            const double b11 = B11[t], b12 = B12[t], b22 = B22[t], A = Aref[t];
            const double d1x = x[i1] - x[i0], d1y = x[i1 + 1] - x[i0 + 1],
                         d1z = x[i1 + 2] - x[i0 + 2];
            const double d2x = x[i2] - x[i0], d2y = x[i2 + 1] - x[i0 + 1],
                         d2z = x[i2 + 2] - x[i0 + 2];
            const double F1x = b11 * d1x, F1y = b11 * d1y, F1z = b11 * d1z;
            const double F2x = b12 * d1x + b22 * d2x, F2y = b12 * d1y + b22 * d2y,
                         F2z = b12 * d1z + b22 * d2z;
            const double C11 = F1x * F1x + F1y * F1y + F1z * F1z;
            const double C12 = F1x * F2x + F1y * F2y + F1z * F2z;
            const double C22 = F2x * F2x + F2y * F2y + F2z * F2z;
            /* S = dw/dC, see skalak_density */
            const double I1 = C11 + C22 - 2.0, I2 = C11 * C22 - C12 * C12 - 1.0;
            const double ws = ks6 * (I1 + 1.0), wa = ka6 * I2 - ks6;
            const double S11 = ws + wa * C22, S22 = ws + wa * C11, S12 = -wa * C12;
            e_sum += A * (ks12 * (I1 * I1 + 2.0 * I1 - 2.0 * I2) + ka12 * I2 * I2);
            const double A2 = 2.0 * A;
            const double P1x = A2 * (F1x * S11 + F2x * S12), P2x = A2 * (F1x * S12 + F2x * S22);
            const double P1y = A2 * (F1y * S11 + F2y * S12), P2y = A2 * (F1y * S12 + F2y * S22);
            const double P1z = A2 * (F1z * S11 + F2z * S12), P2z = A2 * (F1z * S12 + F2z * S22);
            const double g1x = P1x * b11 + P2x * b12, g2x = P2x * b22; /* dW/dx1, dW/dx2 */
            const double g1y = P1y * b11 + P2y * b12, g2y = P2y * b22;
            const double g1z = P1z * b11 + P2z * b12, g2z = P2z * b22;
            work[t] = g1x + g2x; /* -dW/dx0 by translation invariance */
            work[nt + t] = g1y + g2y;
            work[2 * nt + t] = g1z + g2z;
            work[3 * nt + t] = -g1x;
            work[4 * nt + t] = -g1y;
            work[5 * nt + t] = -g1z;
            work[6 * nt + t] = -g2x;
            work[7 * nt + t] = -g2y;
            work[8 * nt + t] = -g2z;
        }
        gather_corners(&s->cn, work, force);
    }
    if (energy)
        *energy = e_sum;
}

void skalak_stress(const skalak_tris *s, const double *x, double kS, double kA, double *T)
{
    const int nt = s->nt;
    const int *restrict c0 = s->cn.corner, *restrict c1 = c0 + nt, *restrict c2 = c0 + 2 * nt;
    const double *restrict B11 = s->shape, *restrict B12 = s->shape + nt,
                           *restrict B22 = s->shape + 2 * nt;
#pragma omp parallel for schedule(static) if (nt >= SHEET_PAR_MIN_TRIS)
    for (int t = 0; t < nt; t++) {
        const double *x0 = x + 3 * c0[t], *x1 = x + 3 * c1[t], *x2 = x + 3 * c2[t];
        double d1[3], d2[3], F1[3], F2[3];
        vsub(x1, x0, d1);
        vsub(x2, x0, d2);
        for (int i = 0; i < 3; i++) {
            F1[i] = B11[t] * d1[i];
            F2[i] = B12[t] * d1[i] + B22[t] * d2[i];
        }
        double C11 = vdot(F1, F1), C12 = vdot(F1, F2), C22 = vdot(F2, F2);
        double S11, S12, S22;
        (void)skalak_density(C11, C12, C22, kS, kA, &S11, &S12, &S22);
        /* T = (2/Delta) F S F^T, Delta = |F1 x F2| = sqrt(det C) */
        double two_over_delta = 2.0 / sqrt(C11 * C22 - C12 * C12);
        double *Tt = T + 9 * t;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                Tt[3 * i + j] = two_over_delta * (S11 * F1[i] * F1[j] +
                                                  S12 * (F1[i] * F2[j] + F2[i] * F1[j]) +
                                                  S22 * F2[i] * F2[j]);
    }
}

/* ---- bending ------------------------------------------------------------ */

void bending_hinges_free(bending_hinges *b)
{
    if (!b)
        return;
    free(b->hinge);
    free(b->nb);
    sheet_corners_free(&b->cn);
    free(b->normal);
    free(b->work);
    memset(b, 0, sizeof *b);
}

/* A directed side of a triangle, for finding the pairs that share an edge. */
typedef struct side {
    int lo, hi;  /* vertex indices, lo < hi */
    int t, k;    /* triangle and side: tri[3t+k] -> tri[3t+(k+1)%3] */
} side;

static int side_cmp(const void *pa, const void *pb)
{
    const side *a = pa, *b = pb;
    if (a->lo != b->lo)
        return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi)
        return a->hi < b->hi ? -1 : 1;
    if (a->t != b->t)
        return a->t < b->t ? -1 : 1;
    return 0;
}

static int same_edge(const side *a, const side *b) { return a->lo == b->lo && a->hi == b->hi; }

int bending_hinges_init(bending_hinges *b, int nv, int nt, const int *tri)
{
    memset(b, 0, sizeof *b);
    int rc = check_indices(nv, nt, tri);
    if (rc)
        return rc;
    const int ns = 3 * nt;
    side *sd = malloc((size_t)ns * sizeof *sd);
    b->nv = nv;
    b->nt = nt;
    b->nb = malloc((size_t)ns * sizeof *b->nb);
    b->hinge = malloc((size_t)(ns / 2 + 1) * 4 * sizeof *b->hinge); /* <= 3nt/2 interior edges */
    b->normal = malloc((size_t)4 * nt * sizeof *b->normal);
    b->work = malloc((size_t)9 * nt * sizeof *b->work);
    if (!sd || !b->nb || !b->hinge || !b->normal || !b->work) {
        free(sd);
        bending_hinges_free(b);
        return SHEET_ENOMEM;
    }
    for (int t = 0; t < nt; t++)
        for (int k = 0; k < 3; k++) {
            int p = tri[3 * t + k], q = tri[3 * t + (k + 1) % 3];
            sd[3 * t + k] = (side){p < q ? p : q, p < q ? q : p, t, k};
            b->nb[k * nt + t] = -1;
        }
    qsort(sd, (size_t)ns, sizeof *sd, side_cmp);
    int nh = 0;
    for (int s0 = 0; s0 < ns; s0++) {
        if (s0 + 1 >= ns || !same_edge(&sd[s0], &sd[s0 + 1]))
            continue; /* boundary edge */
        const side *A = &sd[s0], *B = &sd[s0 + 1];
        int i = tri[3 * A->t + A->k], j = tri[3 * A->t + (A->k + 1) % 3];
        int k = tri[3 * A->t + (A->k + 2) % 3];
        int jb = tri[3 * B->t + B->k], ib = tri[3 * B->t + (B->k + 1) % 3];
        int l = tri[3 * B->t + (B->k + 2) % 3];
        /* a third side on the edge (non-manifold), or both sides running the
         * same way (inconsistent orientation: n_1 . n_2 = -1 when flat) */
        if ((s0 + 2 < ns && same_edge(A, &sd[s0 + 2])) || ib != i || jb != j) {
            free(sd);
            bending_hinges_free(b);
            return SHEET_EMESH;
        }
        int *h = b->hinge + 4 * nh++;
        h[0] = i;
        h[1] = j;
        h[2] = k;
        h[3] = l;
        b->nb[A->k * nt + A->t] = B->t;
        b->nb[B->k * nt + B->t] = A->t;
        s0++; /* skip the partner side */
    }
    free(sd);
    b->nh = nh;
    rc = sheet_corners_init(&b->cn, nv, nt, tri);
    if (rc) {
        bending_hinges_free(b);
        return rc;
    }
    return 0;
}

/* E = k sum_e (1 - n_t . n_u).  With N_t = (x1-x0) x (x2-x0), n = N/|N|:
 *   d(n_t . n_u)/dN_t = (n_u - (n_t . n_u) n_t) / |N_t|,
 * summed over the neighbours u of t into one vector g_t, and for any g
 *   g . dN_t = (e2 x g) . dx1 + (g x e1) . dx2 - (both) . dx0,
 * e1 = x1-x0, e2 = x2-x0.  -dE/dx = +k d(n.n)/dx, so each triangle turns
 * k g_t into its three corner forces once, instead of once per hinge. */
void bending_energy_forces(bending_hinges *b, const double *x, double kb, double *force,
                           double *energy)
{
    const int nt = b->nt;
    const double k = BENDING_K_OVER_KB * kb;
    const int *restrict c0 = b->cn.corner, *restrict c1 = c0 + nt, *restrict c2 = c0 + 2 * nt;
    const int *restrict nb = b->nb;
    double *restrict nx = b->normal, *restrict ny = nx + nt, *restrict nz = nx + 2 * nt,
                     *restrict ninv = nx + 3 * nt;
    double *restrict work = b->work;
    double e_sum = 0.0;
#pragma omp parallel if (nt >= SHEET_PAR_MIN_TRIS)
    {
#pragma omp for simd schedule(simd : static)
        for (int t = 0; t < nt; t++) {
            const int i0 = 3 * c0[t], i1 = 3 * c1[t], i2 = 3 * c2[t];
            const double e1x = x[i1] - x[i0], e1y = x[i1 + 1] - x[i0 + 1],
                         e1z = x[i1 + 2] - x[i0 + 2];
            const double e2x = x[i2] - x[i0], e2y = x[i2 + 1] - x[i0 + 1],
                         e2z = x[i2 + 2] - x[i0 + 2];
            const double Nx = e1y * e2z - e1z * e2y, Ny = e1z * e2x - e1x * e2z,
                         Nz = e1x * e2y - e1y * e2x;
            const double inv = 1.0 / sqrt(Nx * Nx + Ny * Ny + Nz * Nz);
            nx[t] = Nx * inv;
            ny[t] = Ny * inv;
            nz[t] = Nz * inv;
            ninv[t] = inv;
        }
        /* implicit barrier: every normal is known before neighbours read it */
#pragma omp for simd schedule(simd : static) reduction(+ : e_sum)
        for (int t = 0; t < nt; t++) {
            const double mx = nx[t], my = ny[t], mz = nz[t];
            double gx = 0.0, gy = 0.0, gz = 0.0;
            for (int s = 0; s < 3; s++) {
                /* a boundary side reads t itself with weight 0: no branch */
                const int u0 = nb[s * nt + t], u = u0 >= 0 ? u0 : t;
                const double on = u0 >= 0 ? 1.0 : 0.0;
                const double ux = nx[u], uy = ny[u], uz = nz[u];
                const double c = mx * ux + my * uy + mz * uz;
                e_sum += on * 0.5 * (1.0 - c); /* each hinge is seen from both sides */
                gx += on * (ux - c * mx);
                gy += on * (uy - c * my);
                gz += on * (uz - c * mz);
            }
            const double sc = k * ninv[t];
            gx *= sc;
            gy *= sc;
            gz *= sc;
            const int i0 = 3 * c0[t], i1 = 3 * c1[t], i2 = 3 * c2[t];
            const double e1x = x[i1] - x[i0], e1y = x[i1 + 1] - x[i0 + 1],
                         e1z = x[i1 + 2] - x[i0 + 2];
            const double e2x = x[i2] - x[i0], e2y = x[i2 + 1] - x[i0 + 1],
                         e2z = x[i2 + 2] - x[i0 + 2];
            const double f1x = e2y * gz - e2z * gy, f1y = e2z * gx - e2x * gz,
                         f1z = e2x * gy - e2y * gx; /* e2 x g */
            const double f2x = gy * e1z - gz * e1y, f2y = gz * e1x - gx * e1z,
                         f2z = gx * e1y - gy * e1x; /* g x e1 */
            work[t] = -(f1x + f2x);
            work[nt + t] = -(f1y + f2y);
            work[2 * nt + t] = -(f1z + f2z);
            work[3 * nt + t] = f1x;
            work[4 * nt + t] = f1y;
            work[5 * nt + t] = f1z;
            work[6 * nt + t] = f2x;
            work[7 * nt + t] = f2y;
            work[8 * nt + t] = f2z;
        }
        gather_corners(&b->cn, work, force);
    }
    if (energy)
        *energy = k * e_sum;
}
