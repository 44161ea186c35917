/* mesh.h -- triangle meshes of the droplet surface and the elastic sheet:
 * connectivity read from gmsh files, topology built once, geometry evaluated
 * on any set of vertex positions (the positions move, the topology does not).
 *
 * Conventions
 *   positions   double x[3*nv], vertex i at x[3i..3i+2]
 *   triangles   int tri[3*nt], counter-clockwise seen from outside, so that
 *               (x1-x0) x (x2-x0) points along the outward normal
 *   tags        gmsh physical surface tag of each triangle (MESH_TAG_*)
 *
 * Droplet meshes carry two physical surfaces: the liquid-gas cap
 * (MESH_TAG_CAP) and the flat base that wets the substrate (MESH_TAG_BASE).
 * Vertices shared by both form the contact line.  A droplet mesh without tags
 * (e.g. a sphere for the free drop) is all cap.  Sheet meshes are open, with
 * one boundary loop.
 */
#ifndef DS_MESH_H
#define DS_MESH_H

#include "common.h"

enum mesh_tag { MESH_TAG_NONE = 0, MESH_TAG_CAP = 1, MESH_TAG_BASE = 2, MESH_TAG_SHEET = 3 };

/* Vertex classes of a droplet mesh. */
enum vertex_class { VTX_CAP = 1, VTX_BASE = 2, VTX_CONTACT = 3, VTX_SHEET = 4 };

enum mesh_kind { MESH_DROPLET = 1, MESH_SHEET = 2 };

typedef struct mesh {
    char path[256];
    int kind;        /* MESH_DROPLET (closed) or MESH_SHEET (open) */
    int nv, nt, ne;
    double *x0;      /* positions as read (reference configuration), 3*nv */
    int *tri;        /* 3*nt, outward orientation */
    int *tri_tag;    /* nt, MESH_TAG_* */

    /* topology, built by mesh_build_topology() */
    int *edge;       /* 2*ne vertex pairs, edge[2e] < edge[2e+1] */
    int *edge_tri;   /* 2*ne adjacent triangles, second is -1 on a boundary edge */
    int *tri_edge;   /* 3*nt, tri_edge[3t+k] joins tri[3t+k] and tri[3t+(k+1)%3] */
    int *vt_start;   /* nv+1, CSR vertex -> incident triangles */
    int *vt_list;
    int *vv_start;   /* nv+1, CSR vertex -> neighbouring vertices */
    int *vv_list;
    int *vclass;     /* nv, VTX_* */

    /* droplet: contact line, ordered counter-clockwise seen from +z */
    int ncl;
    int *cl;         /* ncl vertex indices */
    /* sheet: the boundary loop, ordered */
    int nbnd;
    int *bnd;        /* nbnd vertex indices */
} mesh;

/* Read a gmsh ASCII file (format 2.2 or 4.1), keep its triangles, build the
 * topology and validate it for the given kind.  Errors (DS_EINPUT) name the
 * file, the line and what is wrong. */
int mesh_read_msh(const char *path, int kind, mesh *m, ds_err *err);

/* Build topology from nv, nt, tri, tri_tag (x0 must be set) and validate:
 * indices in range, no degenerate or non-manifold edges, consistent
 * orientation, closed and outward for MESH_DROPLET, one boundary loop for
 * MESH_SHEET, finite coordinates. */
int mesh_build_topology(mesh *m, ds_err *err);

/* As mesh_build_topology, but the message does not name the mesh and, where
 * one triangle is at fault, *bad_tri (if non-NULL) is its index, else -1, so
 * a reader can point at the file line of that element.  Any topology arrays
 * already in m are freed first (so m must start zero-initialised).  A
 * droplet whose triangles all point inward, or a sheet whose triangles all
 * run clockwise seen from +z, is flipped as a whole. */
int mesh_build_topology_at(mesh *m, int *bad_tri, ds_err *err);

/* Make a mesh from arrays (copied); builds topology. */
int mesh_from_arrays(mesh *m, int kind, int nv, const double *x, int nt, const int *tri,
                     const int *tri_tag, ds_err *err);

void mesh_free(mesh *m);

/* ---- geometry on positions x (3*nv) ---- */

/* Triangle unit normals (3*nt) and areas (nt); either output may be NULL. */
void mesh_tri_normals(const mesh *m, const double *x, double *n, double *area);

/* Barycentric dual-cell area of every vertex: A_i = sum over incident
 * triangles of area/3. */
void mesh_vertex_areas(const mesh *m, const double *x, double *A);

/* Area-weighted unit vertex normals (3*nv). */
void mesh_vertex_normals(const mesh *m, const double *x, double *n);

/* Enclosed volume (1/3) sum over triangles of centroid . n area (closed meshes). */
double mesh_volume(const mesh *m, const double *x);

/* A vertex of the wetted base (contact line included). */
static inline int vtx_is_base(const mesh *m, int i)
{
    return m->vclass[i] == VTX_BASE || m->vclass[i] == VTX_CONTACT;
}

/* Total area, or the area of triangles carrying tag (tag < 0: all). */
double mesh_area(const mesh *m, const double *x, int tag);

/* Gradient of mesh_area(m, x, tag) with respect to x (3*nv, overwritten). */
void mesh_area_gradient(const mesh *m, const double *x, int tag, double *g);

/* Gradient of mesh_volume with respect to x (3*nv, overwritten). */
void mesh_volume_gradient(const mesh *m, const double *x, double *g);

/* Smallest interior angle of any triangle, in degrees. */
double mesh_min_angle_deg(const mesh *m, const double *x);

/* (x1 - x0) x (x2 - x0) of triangle t: twice its area along its normal. */
void mesh_tri_cross(const mesh *m, const double *x, int t, double *c);

/* Shortest edge length (INFINITY for a mesh without edges). */
double mesh_min_edge(const mesh *m, const double *x);

/* Mean edge length. */
double mesh_mean_edge(const mesh *m, const double *x);

/* Mean over vertices of the distance to the nearest neighbour (the paper's
 * "mean nearest-neighbour distance" of its meshes). */
double mesh_mean_nearest_neighbour(const mesh *m, const double *x);

#endif
