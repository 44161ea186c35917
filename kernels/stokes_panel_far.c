/* stokes_panel_far.c -- the far pass of the tuned Stokes assembly (see
 * stokes_panel.c) and its micro-kernel.
 *
 * Micro-kernel far_cell, contract (BLIS style: the one loop nest that does
 * nearly all of the flops, kept apart from the code that feeds it):
 *   inputs   n source points of one cell j in structure-of-arrays form v
 *            (x, y, z, wo, wnx, wny, wnz; weights with the prefactors of
 *            Eq. friction_droplet folded in, stokes_panel_impl.h), and
 *            STOKES_TARGET_BLOCK targets (tx, ty, tz), padded with a real
 *            target (no coincident point: r > 0 for every pair).
 *   outputs  acc[m][b], overwritten: for target b the sums over the points
 *            of wo O(r - r_b) (m = 0..5: xx xy xz yy yz zz) and of the
 *            stresslet (d . wn) d d / r^5 (m = 6..11), d = r - r_b.
 *   loops    points outer, targets inner: the inner loop is branch-free,
 *            unit stride and vectorised (omp simd) across the targets; acc
 *            stays in L1 (12 x STOKES_TARGET_BLOCK doubles).
 *   exactness the far rule only: the correction pass (stokes_panel_near.c)
 *            has already replaced it where a pair is not far.
 */
#include "stokes_panel_impl.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

/* The far pass for one cell: its n far points against the block's targets
 * (tx, ty, tz), vectorised across the targets; acc[m][b] as in sum_points. */
static void far_cell(point_soa v, int n, const double *tx, const double *ty, const double *tz,
                     double acc[12][STOKES_TARGET_BLOCK])
{
    for (int m = 0; m < 12; m++)
        for (int b = 0; b < STOKES_TARGET_BLOCK; b++)
            acc[m][b] = 0.0;
    for (int q = 0; q < n; q++) {
        const double x0 = v.x[q], y0 = v.y[q], z0 = v.z[q], w = v.wo[q];
        const double nx = v.wnx[q], ny = v.wny[q], nz = v.wnz[q];
#pragma omp simd
        for (int b = 0; b < STOKES_TARGET_BLOCK; b++) {
            double dx = x0 - tx[b], dy = y0 - ty[b], dz = z0 - tz[b];
            double r2 = dx * dx + dy * dy + dz * dz;
            double rinv = 1.0 / sqrt(r2), rinv2 = rinv * rinv;
            double wo = w * rinv, wo3 = wo * rinv2;
            double st = (dx * nx + dy * ny + dz * nz) * rinv2 * rinv2 * rinv;
            double xx = dx * dx, xy = dx * dy, xz = dx * dz, yy = dy * dy, yz = dy * dz, zz = dz * dz;
            acc[0][b] += wo + wo3 * xx, acc[1][b] += wo3 * xy, acc[2][b] += wo3 * xz;
            acc[3][b] += wo + wo3 * yy, acc[4][b] += wo3 * yz, acc[5][b] += wo + wo3 * zz;
            acc[6][b] += st * xx, acc[7][b] += st * xy, acc[8][b] += st * xz;
            acc[9][b] += st * yy, acc[10][b] += st * yz, acc[11][b] += st * zz;
        }
    }
}


static const int sym_a[6] = {0, 0, 0, 1, 1, 2}, sym_b[6] = {0, 1, 2, 1, 2, 2};

/* Copy n doubles into X or Y with non-temporal stores where the target has
 * them: the 2 x 9 nv^2 doubles of X and Y are written once and do not fit in
 * any cache, and bypassing it saves the read-for-ownership (twice the write
 * bandwidth on the test machine).  Plain memcpy elsewhere. */
static void copy_out(double *dst, const double *src, size_t n)
{
#ifdef __SSE2__
    size_t k = 0;
    if (n && ((uintptr_t)dst & 15u))
        dst[k] = src[k], k++;
    for (; k + 2 <= n; k += 2)
        _mm_stream_pd(dst + k, _mm_loadu_pd(src + k));
    if (k < n)
        dst[k] = src[k];
#else
    memcpy(dst, src, n * sizeof *dst);
#endif
}

/* Far rule for all cells plus the block's corrections, staged by chunks of
 * cells and copied into the block's rows. */
void stokes_far_pass(const assembly *as, const int *tg, int nb, const scratch *s, double *X,
                     double *Y)
{
    enum { TB = STOKES_TARGET_BLOCK, CB = STOKES_CELL_BLOCK };
    double tx[TB], ty[TB], tz[TB], acc[12][TB];
    double sx[3 * TB][3 * CB], sy[3 * TB][3 * CB];
    size_t N = 3 * (size_t)as->nv;
    for (int b = 0; b < TB; b++) {
        const double *r = as->x + 3 * tg[b < nb ? b : nb - 1]; /* pad with a real target */
        tx[b] = r[0], ty[b] = r[1], tz[b] = r[2];
    }
    for (int j0 = 0; j0 < as->nv; j0 += CB) {
        int nc = as->nv - j0 < CB ? as->nv - j0 : CB;
        for (int jj = 0; jj < nc; jj++) {
            int j = j0 + jj, p0 = QUAD_FAR_POINTS * as->vt_start[j];
            far_cell(soa_view(as->far, as->nfar, (size_t)p0),
                     QUAD_FAR_POINTS * as->vt_start[j + 1] - p0, tx, ty, tz, acc);
            if (s->slot[j] >= 0) {
                const double *c = s->corr + 12 * TB * (size_t)s->slot[j];
                for (int m = 0; m < 12; m++)
#pragma omp simd
                    for (int b = 0; b < TB; b++)
                        acc[m][b] += c[m * TB + b];
            }
            if (s->lane[j] >= 0) /* cell j has only triangles incident to j: Y_jj = 0 */
                for (int m = 6; m < 12; m++)
                    acc[m][s->lane[j]] = 0.0;
            for (int b = 0; b < nb; b++)
                for (int m = 0; m < 6; m++) {
                    int ra = 3 * b + sym_a[m], rb = 3 * b + sym_b[m];
                    int ca = 3 * jj + sym_a[m], cb = 3 * jj + sym_b[m];
                    sx[ra][cb] = sx[rb][ca] = acc[m][b];
                    sy[ra][cb] = sy[rb][ca] = acc[6 + m][b];
                }
        }
        for (int r = 0; r < 3 * nb; r++) {
            size_t row = (3 * (size_t)tg[r / 3] + r % 3) * N + 3 * (size_t)j0;
            copy_out(X + row, sx[r], 3 * (size_t)nc);
            copy_out(Y + row, sy[r], 3 * (size_t)nc);
        }
    }
#ifdef __SSE2__
    _mm_sfence(); /* the streamed rows are complete before the block is done */
#endif
}
