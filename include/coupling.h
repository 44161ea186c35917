/* coupling.h -- the droplet's wetted base on the elastic sheet (SPEC section
 * 4): each base vertex sits on the sheet at the point below it (Monge form,
 * as the paper's z_sh(x, y)), located in a sheet triangle with barycentric
 * weights W.  Sheet positions reach the droplet through W, droplet forces
 * reach the sheet through W^T, so the transfer conserves power. */
#ifndef DS_COUPLING_H
#define DS_COUPLING_H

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
} sheet_contact;

int sheet_contact_init(sheet_contact *c, const mesh *drop, ds_err *err);
void sheet_contact_free(sheet_contact *c);

/* Locate every base vertex (its x, y) in the sheet at positions xs.
 * DS_ENUMERIC if a base vertex left the sheet. */
int sheet_contact_locate(sheet_contact *c, const mesh *drop, const double *xd, const mesh *sheet,
                         const double *xs, ds_err *err);

/* Put the base vertices on the sheet: x_i = sum_k W_ik xs_k. */
void sheet_contact_follow(const sheet_contact *c, const mesh *sheet, const double *xs,
                          double *xd);

/* Forces on the sheet from forces on the base vertices: f_sh = W^T f
 * (fs 3*nv_sheet, overwritten). */
void sheet_contact_transfer(const sheet_contact *c, const mesh *sheet, const double *fd,
                            double *fs);

/* Unit normal of the wetted base at every base vertex, pointing out of the
 * droplet (into the sheet), from the base triangles only (3*nv, entries of
 * non-base vertices untouched). */
void base_vertex_normals(const mesh *drop, const double *xd, double *n);

#endif
