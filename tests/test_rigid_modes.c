/* test_rigid_modes.c -- (C_d + Y) annihilates the six rigid motions on the
 * committed gmsh meshes (issue: BEM core), with the paper's jump
 * coefficients c = 1/2 (theta/2pi on the contact line) -- residual shrinking
 * under refinement -- and with c from the discrete identity, where the
 * translations vanish to rounding and the rotations at the discretisation
 * order. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "droplet.h"
#include "mesh.h"
#include "metrics.h"
#include "stokes_panel.h"
#include "system.h"
#include "testutil.h"

/* max over modes of |(C + Y) u|_inf / |u|_inf, translations and rotations
 * apart; rows of contact-line vertices skipped when skip_cl */
static void residuals(const mesh *m, const double *Y, const double *Cd, int skip_cl, double *et,
                      double *er)
{
    int n = 3 * m->nv;
    double *R = malloc(sizeof(double) * 6 * (size_t)n), *r = malloc(sizeof(double) * (size_t)n);
    droplet_rigid_modes(m->nv, m->x0, R);
    *et = *er = 0;
    for (int k = 0; k < 6; k++) {
        const double *u = R + (size_t)k * n;
        double un = 0, rn = 0;
        for (int i = 0; i < n; i++) {
            int v = i / 3, a = i % 3;
            double acc = 0;
            for (int j = 0; j < n; j++)
                acc += Y[(size_t)i * n + j] * u[j];
            for (int b = 0; b < 3; b++)
                acc += Cd[9 * v + 3 * a + b] * u[3 * v + b];
            r[i] = acc;
            if (!(skip_cl && m->vclass[v] == VTX_CONTACT))
                rn = fmax(rn, fabs(acc));
            un = fmax(un, fabs(u[i]));
        }
        if (k < 3)
            *et = fmax(*et, rn / un);
        else
            *er = fmax(*er, rn / un);
    }
    free(R);
    free(r);
}

static int run(const char *path, double *h, double *geo_t, double *geo_r, double *id_t,
               double *id_r)
{
    mesh m;
    ds_err err = {0};
    if (mesh_read_msh(path, MESH_DROPLET, &m, &err) != DS_OK) {
        printf("  %s: %s\n", path, err.msg);
        return -1;
    }
    int n = 3 * m.nv;
    double *X = malloc(sizeof(double) * (size_t)n * n), *Y = malloc(sizeof(double) * (size_t)n * n);
    double *Cd = calloc(9 * (size_t)m.nv, sizeof(double));
    stokes_quad_opts o;
    stokes_quad_defaults(&o);
    stokes_assemble(m.nv, m.x0, m.nt, m.tri, 1.0, &o, X, Y, NULL);
    /* the paper's coefficients */
    for (int i = 0; i < m.nv; i++)
        Cd[9 * i] = Cd[9 * i + 4] = Cd[9 * i + 8] = 0.5;
    if (m.ncl > 0) {
        contact_line_edges ce;
        double *th = malloc(sizeof(double) * (size_t)m.ncl);
        contact_line_edges_init(&m, &ce, &err);
        contact_line_angles(&m, &ce, m.x0, th);
        for (int k = 0; k < m.ncl; k++) {
            double *C = Cd + 9 * m.cl[k];
            C[0] = C[4] = C[8] = th[k] / (2 * M_PI);
        }
        contact_line_edges_free(&ce);
        free(th);
    }
    double cl_t, cl_r;
    residuals(&m, Y, Cd, 0, &cl_t, &cl_r);
    /* the paper's isotropic theta/2pi is not the wedge's (anisotropic)
     * coefficient: away from the line the residual converges, on it not */
    residuals(&m, Y, Cd, 1, geo_t, geo_r);
    jump_coefficients_from_identity(m.nv, Y, Cd);
    residuals(&m, Y, Cd, 0, id_t, id_r);
    if (m.ncl > 0)
        printf("  %-22s paper's c including the contact-line rows: transl %.3e rot %.3e\n", path,
               cl_t, cl_r);
    *h = mesh_mean_edge(&m, m.x0);
    printf("  %-22s nv %4d h %.4f | c = 1/2 (off the line): transl %.3e rot %.3e | identity c: "
           "transl %.1e rot %.3e\n",
           path, m.nv, *h, *geo_t, *geo_r, *id_t, *id_r);
    free(X);
    free(Y);
    free(Cd);
    mesh_free(&m);
    return 0;
}

static void family(const char *name, int nl, const char *const *paths)
{
    double h[3], gt[3], gr[3], it[3], ir[3];
    for (int k = 0; k < nl; k++)
        if (run(paths[k], &h[k], &gt[k], &gr[k], &it[k], &ir[k])) {
            check(0, name, "could not read %s", paths[k]);
            return;
        }
    int shrink = 1;
    for (int k = 1; k < nl; k++)
        shrink = shrink && gt[k] < gt[k - 1] && gr[k] < gr[k - 1] && ir[k] < ir[k - 1];
    double og = log(fmax(gt[nl - 2], gr[nl - 2]) / fmax(gt[nl - 1], gr[nl - 1])) /
                log(h[nl - 2] / h[nl - 1]);
    double oi = log(ir[nl - 2] / ir[nl - 1]) / log(h[nl - 2] / h[nl - 1]);
    char nm[96];
    snprintf(nm, sizeof nm, "rigid_modes_shrink_%s", name);
    check(shrink && og > 0.5, nm,
          "paper's c: worst residual %.3e -> %.3e (order %.2f); identity c: rotations %.3e -> "
          "%.3e (order %.2f)",
          fmax(gt[0], gr[0]), fmax(gt[nl - 1], gr[nl - 1]), og, ir[0], ir[nl - 1], oi);
    snprintf(nm, sizeof nm, "identity_c_translations_exact_%s", name);
    double w = 0;
    for (int k = 0; k < nl; k++)
        w = fmax(w, it[k]);
    check(w < 1e-12, nm, "largest translation residual %.1e with c = -sum_j Y_ij", w);
}

int main(void)
{
    const char *spheres[] = {"meshes/sphere_1.msh", "meshes/sphere_2.msh", "meshes/sphere_3.msh"};
    const char *drops[] = {"meshes/drop_coarse.msh", "meshes/drop_fine.msh"};
    family("spheres", test_quick() ? 2 : 3, spheres);
    family("droplets", 2, drops);
    return test_summary();
}
