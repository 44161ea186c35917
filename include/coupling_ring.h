/* coupling_ring.h -- a sheet that carries the kink under the contact line
 * (--contact-transfer ring; docs/model.md section 8, "A sheet that carries
 * the kink").
 *
 * The contact line is a line load, and the sheet's slope jumps there.  A
 * piecewise-linear sheet can only kink along its own edges, so the sheet
 * mesh holds a closed chain of edges (the ring: meshes/sheet_r*.msh, the
 * circle r = 1 embedded), and after every droplet step the ring is moved
 * onto the droplet's contact line (arbitrary Lagrangian-Eulerian: the ring
 * vertices keep their angle about the origin and take the radius of the
 * droplet's contact-line polygon on that ray; the vertices of the band
 * r_in < r < r_out move radially with them, piecewise linearly in r, so
 * the topology never changes).  The droplet's contact-line vertices then
 * sit on the ring (hat weights along it), load only the ring, and are
 * constrained to the bisector of the sheet's two slopes there; the rest of
 * the base reads the sheet inside the ring only.
 *
 * The sheet model must not depend on the material points the vertices
 * carry: the constant tension of the Neumann lens (energy T x area, Monge
 * form), where moving a vertex in the plane changes the discretisation
 * only.  A Skalak sheet would need its reference positions and state
 * remapped as well; that is not built (params.c refuses it). */
#ifndef DS_COUPLING_RING_H
#define DS_COUPLING_RING_H

#include "common.h"
#include "mesh.h"

typedef struct sheet_ring {
    int n;              /* ring vertices, by increasing angle */
    int *v;             /* n sheet vertex indices */
    int *idx;           /* nv: ring index of each sheet vertex, or -1 */
    double *phi;        /* n their angles about the origin (fixed) */
    double r0;          /* the ring's radius in the mesh as read (1) */
    double r_in, r_out; /* the band that moves with the ring */
    double *R;          /* n present radii of the ring vertices */
    int nband;          /* band vertices (ring excluded) */
    int *band;          /* nband sheet vertex indices */
    double *band_r, *band_phi; /* their polar coordinates as read */
    signed char *side;  /* nv: -1 inside the ring, 0 on it, +1 outside */
    int *etri;          /* 2 n: inner and outer triangle of ring edge (j, j+1) */
} sheet_ring;

/* Find the ring (the vertices on the circle r = 1 of the sheet mesh as
 * read, x0, joined by edges into one closed chain) and the band.
 * DS_EINPUT with one line saying why if the mesh has none. */
int sheet_ring_init(sheet_ring *r, const mesh *sheet, ds_err *err);
void sheet_ring_free(sheet_ring *r);

/* Move the ring onto the droplet's contact-line polygon (xy of xd) and the
 * band with it: writes the xy of the moved vertices into xs and xref (both
 * 3 nv; heights untouched).  DS_ENUMERIC if a ray misses the polygon (a
 * line not star-shaped about the origin) or the line left the band. */
int sheet_ring_follow(sheet_ring *r, const mesh *drop, const double *xd, double *xs,
                      double *xref, ds_err *err);

/* Hat weights along the ring at angle psi: ring index j and the share s of
 * ring vertex j + 1 (mod n). */
void sheet_ring_at(const sheet_ring *r, double psi, int *j, double *s);

/* Unit normals (3 n, +z up) of the ring vertices: the bisector of the
 * sheet's normals just inside and just outside the ring, each from a
 * one-sided quadratic least-squares fit of the sheet's heights (second
 * order; the chord slope of the triangles next to the ring is first
 * order).  With equal tension on both sides (the tension model) the kink's
 * equilibrium puts the line force exactly along this bisector. */
void sheet_ring_normals(const sheet_ring *r, const mesh *sheet, const double *xs, double *nr);

#endif
