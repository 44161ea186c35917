/* stokes_panel_impl.h -- internals shared by the files of the tuned Stokes
 * assembly (not part of the kernel's contract, stokes_panel.h):
 *
 *   stokes_panel.c        the driver: blocks of targets, OpenMP, the two passes
 *   stokes_panel_setup.c  set-up: per-triangle geometry, the cell CSR, the
 *                         fixed far and medium rules (struct assembly)
 *   stokes_panel_near.c   the correction pass (incident, near, medium pairs)
 *   stokes_panel_far.c    the far pass and its micro-kernel (own contract)
 */
#ifndef DS_STOKES_PANEL_IMPL_H
#define DS_STOKES_PANEL_IMPL_H

#include <stddef.h>
#include <string.h>

#include "blocking.h"
#include "quadrature.h"
#include "stokes_panel.h"

/* A view of source points stored as seven arrays (x, y, z, wo, wnx, wny, wnz)
 * `stride` apart.  The weights carry the prefactors of Eq. friction_droplet:
 * a point adds wo O(r_i - r) to X_ij, wo = w / (8 pi eta A_j), and
 * (d . wn) d_a d_b / r^5 to Y_ij, wn = -6 w n / (8 pi), d = r - r_i. */
typedef struct point_soa {
    const double *x, *y, *z, *wo, *wnx, *wny, *wnz;
} point_soa;

static inline point_soa soa_view(const double *base, size_t stride, size_t first)
{
    const double *p = base + first;
    return (point_soa){p, p + stride, p + 2 * stride, p + 3 * stride,
                       p + 4 * stride, p + 5 * stride, p + 6 * stride};
}

static inline void soa_put(double *base, size_t stride, size_t q, const double *r, double wo,
                    const double *wn)
{
    double *p = base + q;
    p[0] = r[0], p[stride] = r[1], p[2 * stride] = r[2], p[3 * stride] = wo;
    p[4 * stride] = wn[0], p[5 * stride] = wn[1], p[6 * stride] = wn[2];
}

/* Points of the medium set of one corner: the medium rule of sub-triangle 0,
 * the corner's far rule with the weights negated, the medium rule of
 * sub-triangle 1.  One sum over all of it replaces the far rule of the far
 * pass by the medium rule; in this order every partial use (a sub-triangle
 * that is subdivided, or both) is one contiguous range as well. */
#define MED_PER_CORNER (2 * QUAD_MEDIUM_POINTS + QUAD_FAR_POINTS)
#define MED_FAR_OFFSET QUAD_MEDIUM_POINTS
#define MED_SUB1_OFFSET (QUAD_MEDIUM_POINTS + QUAD_FAR_POINTS)
/* Capacity of the per-thread buffer of the rules built on the fly. */
#define BUF_POINTS 1024

/* Everything the passes read, built once per call. */
typedef struct assembly {
    int nv, nt;
    const double *x;
    const int *tri;
    stokes_quad_opts op;
    double gx[QUAD_GL_MAX], gw[QUAD_GL_MAX];
    int order;
    double *cx, *cy, *cz;    /* triangle centroids (nt each) */
    double *h;               /* triangle sizes (longest edge) */
    double *nrm;             /* unit normals, 3 nt */
    double *wcell;           /* 1/(8 pi eta A_j), nv */
    int *vt_start, *vt_list; /* vertex -> corners 3t+k at it, CSR in t order */
    double *far;             /* far rule, cell j at [QUAD_FAR_POINTS vt_start[j], ..), stride nfar */
    size_t nfar;
    double *med;             /* corner c: a block of 7 MED_PER_CORNER at 7 MED_PER_CORNER c */
    double *subc;            /* corner c, sub-triangle s: centroid at 3 (2c + s) */
    double *subh;            /* ... and size at 2c + s (the first split decision) */
    int *zorder;             /* targets in Z-curve order; blocks are runs of it */
} assembly;

static inline point_soa med_view(const assembly *as, int c, int first)
{
    return soa_view(as->med + 7 * MED_PER_CORNER * (size_t)c, MED_PER_CORNER, (size_t)first);
}

static inline void tri_vertices(const assembly *as, int t, double T[3][3])
{
    for (int k = 0; k < 3; k++)
        memcpy(T[k], as->x + 3 * as->tri[3 * t + k], sizeof T[k]);
}


/* ---- per-thread scratch ----
 * The correction pass does not touch X and Y: it adds the block's
 * corrections into corr, one slot of 12 x TARGET_BLOCK numbers per cell j it
 * touches, and the far pass adds them while the rows are staged.  (Adding
 * them into X and Y directly missed the cache on every 3x3 block.) */

typedef struct scratch {
    double *buf; /* 7 x BUF_POINTS: points of the near and incident rules */
    int nbuf;
    long long evals;
    double acc[12];
    int *cand;     /* candidate triangles of the current block */
    int *slot;     /* cell j -> its slot in corr, or -1 */
    int *touched;  /* cells with a slot */
    int *lane;     /* vertex -> its lane in the current block, or -1 */
    int ntouched;
    double *corr;  /* slot k: 12 x STOKES_TARGET_BLOCK at 12 TB k */
} scratch;


/* ---- set-up (stokes_panel_setup.c) ---- */

/* Build everything the passes read for this call; 0 or -1 (out of memory). */
int stokes_assembly_init(assembly *as, int nv, const double *x, int nt, const int *tri,
                         double eta, const stokes_quad_opts *o);
void stokes_assembly_free(assembly *as);

/* ---- correction pass (stokes_panel_near.c) ---- */

/* Per-thread scratch: 0 or -1 (out of memory; free it anyway). */
int stokes_scratch_init(scratch *s, int nv, int nt);
void stokes_scratch_free(scratch *s);
/* Forget the corrections of the previous block. */
void stokes_corr_reset(scratch *s);
/* The proper rule minus the far rule for every non-far (target, corner) pair
 * of the block tg[0..nb-1] (lanes s->lane set), into s->corr. */
void stokes_correction_pass(const assembly *as, const int *tg, int nb, scratch *s);

/* ---- far pass (stokes_panel_far.c) ---- */

/* The far rule for all cells plus the block's corrections, written into the
 * block's rows of X and Y (every entry once). */
void stokes_far_pass(const assembly *as, const int *tg, int nb, const scratch *s, double *X,
                     double *Y);

#endif
