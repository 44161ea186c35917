/* coupling.h -- the droplet's wetted base on the elastic sheet (SPEC section
 * 4): each base vertex sits on the sheet at the point below it (Monge form,
 * as the paper's z_sh(x, y)), located in a sheet triangle with barycentric
 * weights W.  Sheet positions reach the droplet through W, droplet forces
 * reach the sheet through W^T, so the transfer conserves power. */
#ifndef DS_COUPLING_H
#define DS_COUPLING_H

#include "coupling_ring.h"
#include "mesh.h"

typedef struct sheet_contact {
    int nbase;          /* base vertices of the droplet (contact line included) */
    int *vtx;           /* nbase droplet vertex indices */
    int *tri;           /* nbase sheet triangle holding each */
    double *w;          /* 3*nbase barycentric weights in that triangle */
    /* uniform bucket grid over the sheet's xy bounding box */
    int gx, gy;
    double x0, y0, hx, hy;
    int *cell_start, *cell_tri, *cell_fill; /* grid work, kept between calls */
    int cell_cap;       /* capacity of cell_tri */
    /* smooth transfer (rho > 0): moving least squares with a linear basis
     * (quadratic under the base where the sheet is finer than the disc,
     * `quad`) and the Wendland C2 kernel over the sheet vertices, CSR per base
     * vertex: sheet vertex, weight, xy gradient of the weight.  Radii in
     * LOCAL spacings (sheet_contact_set_radii): a base vertex at p uses the
     * disc of radius rho max(hs(p), hd), hs(p) the sheet's spacing
     * interpolated at p, hd the droplet's own base spacing there. */
    double rho;
    /* contact-line vertices: elliptic support, rho_n hs(p) across the line
     * and rho_t max(hs(p), hd) along it (rho_t = 0: the disc like the rest) */
    double rho_t, rho_n;
    int quad;           /* 1: the disc's basis turns quadratic where the sheet is
                         * finer than the disc (mls_shape; default), 0: linear */
    double *hs;         /* per sheet vertex: mean xy length of its edges */
    int nhs;            /* sheet vertices in hs */
    double *hd;         /* per base vertex: mean length of its base (or, on
                         * the contact line, its two line) edges, initial mesh */
    double *reach;      /* per base vertex: largest radius at the last locate */
    double *hsg;        /* per base vertex: hs(p) and its xy gradient, last locate */
    double hs_cl_min, hs_cl_max, hd_cl_min; /* sheet spacing under the contact line
                                             * and the line's own spacing, last locate */
    int *cl_prev, *cl_next; /* per base vertex: its contact-line neighbours, or -1 */
    int *sw_start, *sw_vtx, sw_cap;
    double *sw_w, *sw_dw, *sw_tmp;
    int vg;             /* vertex grid vg x vg of cell size >= rho */
    double vx0, vy0, vh;
    int *vcell_start, *vcell_v, *vcell_fill, vcell_cap, vnv;
    /* --contact-transfer ring (coupling_ring.h): the contact-line vertices
     * sit on the sheet's ring (their hat functions along the line over the
     * ring vertices), the rest of the base reads the sheet inside the ring only */
    int use_ring;
    sheet_ring ring;
    int *ring_j;        /* per base vertex: 1 if it sits on the ring, else -1 */
    double *ring_n;     /* 3 n: the ring's bisector normals (work) */
} sheet_contact;

int sheet_contact_init(sheet_contact *c, const mesh *drop, ds_err *err);

/* Transfer radii in local spacings (docs/model.md section 8): radius, the
 * disc of every base vertex (0: barycentric); across and line, the widths of
 * the contact-line vertices' ellipse across the line (0: the radius) and
 * along it (0: the disc).  The sheet's local spacing is taken from
 * positions xs (its mesh at rest). */
int sheet_contact_set_radii(sheet_contact *c, const mesh *sheet, const double *xs, double radius,
                            double across, double line, ds_err *err);
void sheet_contact_free(sheet_contact *c);

/* Switch to the ring transfer (--contact-transfer ring) on a sheet mesh
 * that holds the ring; DS_EINPUT (one line) if it has none. */
int sheet_contact_use_ring(sheet_contact *c, const mesh *sheet, ds_err *err);

/* Mean spacing of the sheet (hs) under the droplet's contact line at the
 * last locate: the sheet's resolution where the ridge is. */
double sheet_spacing_at_line(const sheet_contact *c, const mesh *sheet);

/* Locate every base vertex (its x, y) in the sheet at positions xs.
 * DS_ENUMERIC if a base vertex left the sheet. */
int sheet_contact_locate(sheet_contact *c, const mesh *drop, const double *xd, const mesh *sheet,
                         const double *xs, ds_err *err);

/* Put the base vertices on the sheet after it moved from xs_old to xs:
 * barycentric, x_i = sum_k W_ik xs_k; smooth, the height is the
 * interpolated sheet height sum_k W_ik z_k and the in-plane position moves
 * with the interpolated in-plane sheet displacement (the base is glued to
 * the sheet material, Navier slip l_s = 1e-5). */
void sheet_contact_follow(const sheet_contact *c, const mesh *sheet, const double *xs_old,
                          const double *xs, double *xd);

/* Forces on the sheet from forces on the base vertices: f_sh = W^T f
 * (fs 3*nv_sheet, overwritten). */
void sheet_contact_transfer(const sheet_contact *c, const mesh *sheet, const double *fd,
                            double *fs);

/* Normal of the sheet's own triangles at each base vertex: the sheet's
 * area-weighted vertex normals interpolated in the triangle below it
 * (barycentric), unsmoothed by the transfer; contact-line vertices only,
 * oriented and stored as sheet_contact_normals (src/coupling_own.c). */
void sheet_contact_own_normals(const sheet_contact *c, const mesh *sheet, const double *xs,
                               double *n);

/* Normal of the interpolated sheet surface z(x, y) = sum_k W_k(x, y) z_k
 * at each base vertex (barycentric: the holding triangle's normal): the
 * direction the base vertex may not move in.  n holds the droplet's base
 * normals on entry, only to orient the result the same way (out of the
 * droplet); 3*nv, non-base entries untouched. */
void sheet_contact_normals(const sheet_contact *c, const mesh *sheet, const double *xs,
                           double *n);

#endif
