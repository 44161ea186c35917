/* contact_line.h -- the geometry of the contact line that the dynamics
 * evaluates every time step (src/contact_line.c): contact angles, lengths
 * and normals for the friction and the jump coefficients.  The
 * measurements of SPEC section 6 built on them are in metrics.h.
 *
 * Only these fields of struct mesh are read: nv, nt, tri, tri_tag, vclass,
 * ncl, cl (no topology); triangles tagged MESH_TAG_CAP (liquid-gas) /
 * MESH_TAG_BASE (wetted base), oriented outward, the contact line cl
 * ordered counter-clockwise seen from the cap side.  Angles in radians.
 */
#ifndef DS_CONTACT_LINE_H
#define DS_CONTACT_LINE_H

#include "mesh.h"

/* The neighbourhood of the contact line, found once per mesh (the topology
 * does not change when the vertices move): the two triangles meeting at each
 * contact-line edge k, which joins cl[k] and cl[(k+1) % ncl], and the
 * vertices near each contact-line vertex on either side. */
typedef struct contact_line_edges {
    int ncl;
    int *cap_tri;     /* ncl: the MESH_TAG_CAP triangle on edge k */
    int *base_tri;    /* ncl: the MESH_TAG_BASE triangle on edge k */
    int *ring_start;  /* 2*ncl+1, CSR: slot 2k (cap side) and 2k+1 (base side) of vertex cl[k] */
    int *ring;        /* the vertices within two triangle rings of cl[k] on that side */
} contact_line_edges;

/* Find the cap and base triangle of every contact-line edge and the side
 * rings.  DS_EINPUT if the mesh has no contact line (ncl < 3), an edge of cl
 * is not an edge of exactly one cap and one base triangle, or a vertex of cl
 * is not VTX_CONTACT. */
int contact_line_edges_init(const mesh *m, contact_line_edges *ce, ds_err *err);
void contact_line_edges_free(contact_line_edges *ce);

/* Microscopic contact angle theta_i at every contact-line vertex (ncl): the
 * angle inside the liquid between the liquid-gas surface and the wetted base
 * at the vertex, from local tangents (SPEC 6): the line tangent from the
 * vertex and its two neighbours, and on each side the direction into that
 * surface perpendicular to it, from a least-squares quadratic fit of the
 * surface through the vertices within two triangle rings (second order in
 * the mesh size; where the fit is singular the adjacent triangles are used,
 * first order).  Range (0, 2 pi), beyond pi for a re-entrant wedge.  Feeds
 * c_i = theta_i / 2 pi and the contact-line friction M_ii. */
void contact_line_angles(const mesh *m, const contact_line_edges *ce, const double *x,
                         double *theta);

/* Contact-line length l_i belonging to each vertex (ncl): half of each of
 * its two contact-line edges. */
void contact_line_lengths(const mesh *m, const double *x, double *l);

/* Unit normal nu_i to the contact line in the substrate (3*ncl): tangent to
 * the wetted base, perpendicular to the contact line, pointing away from the
 * droplet; the base-side direction of contact_line_angles reversed.  P_cl of
 * the contact-line friction projects on it. */
void contact_line_normals(const mesh *m, const contact_line_edges *ce, const double *x,
                          double *nu);

/* Unit tangent of the cap at every contact-line vertex, perpendicular to
 * the line and pointing up the cap (local quadratic fit, as
 * contact_line_angles), and the unit line tangent t; 3*ncl each. */
void contact_line_cap_tangents(const mesh *m, const contact_line_edges *ce, const double *x,
                               double *uc, double *t);

/* Centroid of the contact-line vertices in the (x, y) plane (c[2]: their
 * mean z), the plain vertex mean: the line position of series.csv
 * (line_cx, line_cy, line_radius) and of the equilibrium test.  The
 * measurements of summary.json use the length-weighted centroid of the
 * line's mean plane instead (contact_line_plane, metrics.h). */
void contact_line_vertex_centroid(const mesh *m, const double *x, double c[3]);

#endif
