/* test_equilibrium.c -- the residual of the equilibrium conditions
 * (include/equilibrium.h) on the coarse hemisphere on the rigid plane:
 * at theta_eq = 90 deg the hemisphere is the exact equilibrium, so what is
 * left is the discretisation's: on the line the discrete Young force, small;
 * on the cap the gmsh mesh's vertex-to-vertex scatter of the cotangent
 * curvature, 9 % of p (not a shape error: the flow removes it by moving the
 * vertices an O(h^2) distance, to 1e-4 .. 1e-3 at rest, docs/model.md
 * section 7, which the scene tests see); at theta_eq =
 * 60 deg the line carries Young's unbalanced force |cos 90 - cos 60| = 0.5
 * per unit length, which the line part must measure (to the coarse mesh's
 * first-order error at the line), while the cap part stays what it was
 * (theta_eq enters only the base's energy). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "contact_line.h"
#include "droplet.h"
#include "equilibrium.h"
#include "mesh.h"
#include "testutil.h"

static int residual_at(const mesh *m, const contact_line_edges *ce, double theta_deg,
                       eq_residual *r)
{
    int nv = m->nv;
    double *F = malloc(sizeof(double) * 3 * nv), *gV = malloc(sizeof(double) * 3 * nv);
    double *work = malloc(sizeof(double) * 4 * nv);
    double *nu = malloc(sizeof(double) * 3 * m->ncl), *l = malloc(sizeof(double) * m->ncl);
    if (!F || !gV || !work || !nu || !l)
        return -1;
    droplet_capillary_force(m, m->x0, cos(theta_deg * M_PI / 180), F, work);
    mesh_volume_gradient(m, m->x0, gV);
    contact_line_lengths(m, m->x0, l);
    contact_line_normals(m, ce, m->x0, nu);
    equilibrium_residual(m, m->x0, F, gV, nu, l, work, r);
    free(F), free(gV), free(work), free(nu), free(l);
    return 0;
}

int main(void)
{
    mesh m;
    ds_err err = {0};
    if (mesh_read_msh("meshes/drop_coarse.msh", MESH_DROPLET, &m, &err) != DS_OK) {
        check(0, "equilibrium_mesh", "%s", err.msg);
        return test_summary();
    }
    contact_line_edges ce;
    if (contact_line_edges_init(&m, &ce, &err) != DS_OK) {
        check(0, "equilibrium_line", "%s", err.msg);
        return test_summary();
    }
    eq_residual r90, r60;
    residual_at(&m, &ce, 90, &r90);
    residual_at(&m, &ce, 60, &r60);
    /* the hemisphere of radius 1: Laplace pressure 2 (gamma = 1) */
    check(fabs(r90.pressure - 2) < 0.05, "equilibrium_pressure_hemisphere",
          "least-squares pressure %.4f (Laplace 2, coarse mesh within 2.5 %%)", r90.pressure);
    check(r90.line_rms < 0.05, "equilibrium_line_residual_hemisphere_at_90",
          "line rms %.3e (< 0.05, a tenth of the 60 deg case's Young force); cap %.3e of p "
          "(the initial mesh's curvature scatter)", r90.line_rms, r90.cap_rms / r90.pressure);
    check(fabs(r60.line_rms - 0.5) < 0.05, "equilibrium_line_residual_is_young_force",
          "line rms %.4f at theta_eq 60 on the 90 deg cap (Young: |cos 90 - cos 60| = 0.5, "
          "within 10 %%)", r60.line_rms);
    check(fabs(r60.cap_rms - r90.cap_rms) < 1e-12 * (1 + r90.cap_rms),
          "equilibrium_cap_residual_independent_of_theta_eq", "cap rms %.6e at 60, %.6e at 90",
          r60.cap_rms, r90.cap_rms);
    contact_line_edges_free(&ce);
    mesh_free(&m);
    return test_summary();
}
