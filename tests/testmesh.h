/* testmesh.h -- meshes made in memory for tests and benchmarks: an icosphere
 * (the icosahedron refined `level` times, every new vertex pushed onto the
 * sphere), as raw arrays in the conventions of include/mesh.h. */
#ifndef DS_TESTMESH_H
#define DS_TESTMESH_H

/* Icosphere of the given radius centred at the origin, level 0..5
 * (nv = 10 * 4^level + 2, nt = 20 * 4^level).  On success *x (3 nv) and
 * *tri (3 nt, counter-clockwise seen from outside) are new arrays the caller
 * frees with free(); returns 0, or -1 (bad level, out of memory). */
int testmesh_icosphere(int level, double radius, int *nv, double **x, int *nt, int **tri);

#endif
