/* remesh.h -- tangential redistribution of the droplet's vertices so that
 * long runs keep good triangles (SPEC section 4, "mesh upkeep").
 *
 * Only tangential moves are made, so the shape is unchanged to second order
 * in the mesh size: contact-line vertices slide along the line to equal arc
 * length, wetted-base vertices relax in the substrate plane, cap vertices
 * relax in their tangent planes (Laplacian smoothing projected with
 * I - n n^T).  The caller restores the volume afterwards. */
#ifndef DS_REMESH_H
#define DS_REMESH_H

#include "mesh.h"

typedef struct remesh_opts {
    double relax;     /* fraction of the way to the neighbour mean per sweep (0..1) */
    int sweeps;       /* smoothing sweeps per call */
    int base_planar;  /* base lies in z = 0: keep z = 0 exactly */
} remesh_opts;

void remesh_defaults(remesh_opts *o);

/* Redistribute in place.  work: 6*nv doubles. */
void remesh_droplet(const mesh *m, double *x, const remesh_opts *o, double *work);

#endif
