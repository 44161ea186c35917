/* test_accuracy.c -- the exact volume and the heights between vertices
 * (issue 11, docs/model.md sections 7 and 8):
 *  - droplet_volume_smooth (polyhedron + sag volume) converges faster than
 *    the polyhedron's volume on the nested spheres and on the droplets;
 *  - surface_extremum finds the bottom of a spherical lower cap that no
 *    vertex sits on (the coarse droplet's base), where the lowest vertex
 *    misses it by d^2/(2R). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "droplet.h"
#include "mesh.h"
#include "metrics.h"
#include "testutil.h"

static void volume_orders(void)
{
    const char *f[] = {"meshes/sphere_1.msh", "meshes/sphere_2.msh", "meshes/sphere_3.msh"};
    double ep[3], es[3];
    for (int l = 0; l < 3; l++) {
        mesh m;
        ds_err err = {0};
        if (mesh_read_msh(f[l], MESH_DROPLET, &m, &err) != DS_OK) {
            check(0, "smooth_volume_meshes", "%s", err.msg);
            return;
        }
        double V = 4 * M_PI / 3;
        ep[l] = fabs(mesh_volume(&m, m.x0) / V - 1);
        es[l] = fabs(droplet_volume_smooth(&m, m.x0) / V - 1);
        mesh_free(&m);
    }
    double pp = log2(ep[1] / ep[2]), ps = log2(es[1] / es[2]);
    /* the polyhedron is second order; the sag volume removes the h^2 term
     * (its remainder: the O(h^2) error of the vertex normals times h^2 on
     * these irregular meshes, measured 2.35 / 2.77) */
    check(pp > 1.9 && ps > 2.5 && es[2] < 0.05 * ep[2], "smooth_volume_converges_faster",
          "unit sphere, sphere_1..3: polyhedron |dV/V| %.2e %.2e %.2e (order %.2f), + sag %.2e %.2e "
          "%.2e (order %.2f)", ep[0], ep[1], ep[2], pp, es[0], es[1], es[2], ps);
    const char *g[] = {"meshes/drop_coarse.msh", "meshes/drop_fine.msh"};
    double dp[2], ds[2];
    for (int l = 0; l < 2; l++) {
        mesh m;
        ds_err err = {0};
        if (mesh_read_msh(g[l], MESH_DROPLET, &m, &err) != DS_OK) {
            check(0, "smooth_volume_meshes", "%s", err.msg);
            return;
        }
        dp[l] = fabs(mesh_volume(&m, m.x0) / (2 * M_PI / 3) - 1);
        ds[l] = fabs(droplet_volume_smooth(&m, m.x0) / (2 * M_PI / 3) - 1);
        mesh_free(&m);
    }
    check(ds[0] < 0.1 * dp[0] && ds[1] < 0.1 * dp[1] && ds[1] < ds[0] / 4,
          "smooth_volume_of_the_droplets",
          "hemisphere coarse / fine: polyhedron |dV/V| %.2e / %.2e, + sag %.2e / %.2e (the cap "
          "and the base each with their own vertex normals at the line)",
          dp[0], dp[1], ds[0], ds[1]);
}

/* The coarse droplet with its base bent into the lower cap of a lens,
 * z = -h + R - sqrt(R^2 - r^2), R = 2.14 (the Neumann lens at T = 2). */
static void bottom_between_vertices(void)
{
    mesh m;
    ds_err err = {0};
    if (mesh_read_msh("meshes/drop_coarse.msh", MESH_DROPLET, &m, &err) != DS_OK) {
        check(0, "extremum_mesh", "%s", err.msg);
        return;
    }
    double R = 2.14, h = 1 * (R - sqrt(R * R - 1)), dmin = INFINITY, zv = INFINITY;
    double *x = malloc(sizeof(double) * 3 * (size_t)m.nv);
    memcpy(x, m.x0, sizeof(double) * 3 * (size_t)m.nv);
    for (int v = 0; v < m.nv; v++)
        if (m.vclass[v] == VTX_BASE) {
            double r2 = x[3 * v] * x[3 * v] + x[3 * v + 1] * x[3 * v + 1];
            x[3 * v + 2] = -h + R - sqrt(R * R - r2);
            dmin = fmin(dmin, sqrt(r2));
            zv = fmin(zv, x[3 * v + 2]);
        }
    double c[3] = {0, 0, 0}, n[3] = {0, 0, 1}, e1[3] = {1, 0, 0}, e2[3] = {0, 1, 0};
    double ze = surface_extremum(&m, x, c, n, e1, e2, VTX_BASE, -1);
    double zt = surface_extremum(&m, x, c, n, e1, e2, VTX_CAP, +1);
    /* vertex: misses by ~dmin^2/(2R); the quadratic fit's rise leaves
     * O(d^2 L^2 / R^3) */
    check(fabs(ze + h) < 0.05 * fabs(zv + h) && fabs(zt - 1) < 1e-15, "extremum_between_vertices",
          "lens bottom -%.6f: lowest vertex (%.3f off the centre) %+.2e, fit %+.2e; top at the apex "
          "vertex %+.1e", h, dmin, zv + h, ze + h, zt - 1);
    free(x);
    mesh_free(&m);
}

int main(void)
{
    volume_orders();
    bottom_between_vertices();
    return test_summary();
}
