/* test_coupling.c -- the droplet-sheet transfer of src/coupling.c on the
 * coarse meshes: the smooth (moving least squares) weights are a partition of
 * unity (MLS, linear basis, quadratic under the base where the sheet is finer
 * than the disc), a paraboloid is read exactly there, the interpolated surface's normal is the gradient of the
 * interpolated height (central differences), velocities out through W and
 * forces back through W^T conserve power, and a flat tilted sheet is
 * reproduced exactly (height and normal) by both the barycentric and the
 * smooth transfer.  The ring transfer (--contact-transfer ring): ring().
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "coupling.h"
#include "mesh.h"
#include "testutil.h"

static double urand(unsigned *s)
{
    *s = *s * 1664525u + 1013904223u;
    return (*s >> 8) / 16777216.0;
}

/* Interpolated height at droplet point p (located afresh). */
static double height_at(sheet_contact *c, mesh *drop, double *xd, int k, const double *p,
                        const mesh *sh, const double *xs)
{
    double keep[3];
    double *q = xd + 3 * c->vtx[k];
    memcpy(keep, q, sizeof keep);
    q[0] = p[0];
    q[1] = p[1];
    ds_err err = {0};
    double z = NAN;
    if (sheet_contact_locate(c, drop, xd, sh, xs, &err) == DS_OK) {
        double *xcopy = malloc(sizeof(double) * 3 * (size_t)drop->nv);
        memcpy(xcopy, xd, sizeof(double) * 3 * (size_t)drop->nv);
        sheet_contact_follow(c, sh, xs, xs, xcopy);
        z = xcopy[3 * c->vtx[k] + 2];
        free(xcopy);
    }
    memcpy(q, keep, sizeof keep);
    return z;
}

/* Power: f . (W v) = (W^T f) . v for random f (on the base) and v (on the
 * sheet); W v is the follow of a pure displacement v from positions 0 (in
 * the plane the increment W v, the height W v_z; barycentric: W v). */
static void power_conserved(const sheet_contact *c, const mesh *sh, int nvd, unsigned seed,
                            const char *name, const char *tag)
{
    int nvs = sh->nv;
    double *v = malloc(sizeof(double) * 3 * (size_t)nvs), *fs = malloc(sizeof(double) * 3 * (size_t)nvs);
    double *fd = calloc(3 * (size_t)nvd, sizeof(double)), *vd = calloc(3 * (size_t)nvd, sizeof(double));
    double *zero = calloc(3 * (size_t)nvs, sizeof(double));
    for (int i = 0; i < 3 * nvs; i++)
        v[i] = urand(&seed) - 0.5;
    for (int k = 0; k < c->nbase; k++)
        for (int a = 0; a < 3; a++)
            fd[3 * c->vtx[k] + a] = urand(&seed) - 0.5;
    sheet_contact_follow(c, sh, zero, v, vd);
    sheet_contact_transfer(c, sh, fd, fs);
    double p1 = 0, p2 = 0;
    for (int k = 0; k < c->nbase; k++)
        for (int a = 0; a < 3; a++)
            p1 += fd[3 * c->vtx[k] + a] * vd[3 * c->vtx[k] + a];
    for (int i = 0; i < 3 * nvs; i++)
        p2 += fs[i] * v[i];
    check(fabs(p1 - p2) < 1e-12 * (fabs(p1) + 1), name, "%s: f.(W v) = %.15f, (W^T f).v = %.15f",
          tag, p1, p2);
    free(v), free(fs), free(fd), free(vd), free(zero);
}

/* rho_edges: transfer radius; line_edges > 0: contact-line vertices use
 * the ellipse rho_edges across x line_edges along the line (both in local
 * spacings: the sheet's across, the coarser of sheet and droplet along) */
static void run(double rho_edges, double across, double line_edges, mesh *drop, mesh *sh,
                const char *sheet_name)
{
    char tag[80];
    if (rho_edges <= 0)
        snprintf(tag, sizeof tag, "%s barycentric", sheet_name);
    else if (line_edges > 0 && across > 0)
        snprintf(tag, sizeof tag, "%s smooth%.3g_across%.3g_line%.3g", sheet_name, rho_edges,
                 across, line_edges);
    else if (line_edges > 0)
        snprintf(tag, sizeof tag, "%s smooth%.3g_line%.3g", sheet_name, rho_edges, line_edges);
    else
        snprintf(tag, sizeof tag, "%s smooth%.3g", sheet_name, rho_edges);
    int nvs = sh->nv, nvd = drop->nv;
    double *xs = malloc(sizeof(double) * 3 * (size_t)nvs);
    double *xd = malloc(sizeof(double) * 3 * (size_t)nvd);
    memcpy(xs, sh->x0, sizeof(double) * 3 * (size_t)nvs);
    memcpy(xd, drop->x0, sizeof(double) * 3 * (size_t)nvd);
    sheet_contact c;
    ds_err err = {0};
    sheet_contact_init(&c, drop, &err);
    sheet_contact_set_radii(&c, sh, sh->x0, rho_edges, across, line_edges, &err);

    /* a tilted plane z = 0.1 x - 0.05 y + 0.02 */
    for (int v = 0; v < nvs; v++)
        xs[3 * v + 2] = 0.1 * xs[3 * v] - 0.05 * xs[3 * v + 1] + 0.02;
    int ok = sheet_contact_locate(&c, drop, xd, sh, xs, &err) == DS_OK;
    double *xf = malloc(sizeof(double) * 3 * (size_t)nvd);
    double *nb = malloc(sizeof(double) * 3 * (size_t)nvd);
    memcpy(xf, xd, sizeof(double) * 3 * (size_t)nvd);
    sheet_contact_follow(&c, sh, xs, xs, xf);
    for (int i = 0; i < 3 * nvd; i++)
        nb[i] = (i % 3 == 2) ? -1.0 : 0.0;
    sheet_contact_normals(&c, sh, xs, nb);
    double ez = 0, en = 0, nexact[3] = {0.1, -0.05, -1.0};
    double nl = sqrt(0.01 + 0.0025 + 1.0);
    for (int k = 0; k < c.nbase; k++) {
        const double *p = xf + 3 * c.vtx[k], *n = nb + 3 * c.vtx[k];
        ez = fmax(ez, fabs(p[2] - (0.1 * p[0] - 0.05 * p[1] + 0.02)));
        for (int a = 0; a < 3; a++)
            en = fmax(en, fabs(n[a] - nexact[a] / nl));
    }
    double tol_plane = rho_edges > 0 ? 1e-8 : 1e-13; /* MLS: difference-quotient gradient */
    check(ok && ez < 1e-13, "coupling_plane_height", "%s: max |z - plane| = %.2e", tag, ez);
    check(ok && en < tol_plane, "coupling_plane_normal", "%s: max |n - n_plane| = %.2e", tag, en);

    /* a random smooth bump: partition of unity, gradient vs central differences */
    unsigned seed = 7;
    for (int v = 0; v < nvs; v++) {
        const double *p = sh->x0 + 3 * v;
        xs[3 * v] = p[0] + 0.01 * (urand(&seed) - 0.5);
        xs[3 * v + 1] = p[1] + 0.01 * (urand(&seed) - 0.5);
        xs[3 * v + 2] = 0.2 * exp(-(p[0] * p[0] + p[1] * p[1])) + 0.01 * (urand(&seed) - 0.5);
    }
    sheet_contact_locate(&c, drop, xd, sh, xs, &err);
    double pu = 0;
    if (c.rho > 0)
        for (int k = 0; k < c.nbase; k++) {
            double sw = 0, sdx = 0, sdy = 0;
            for (int q = c.sw_start[k]; q < c.sw_start[k + 1]; q++) {
                sw += c.sw_w[q];
                sdx += c.sw_dw[2 * q];
                sdy += c.sw_dw[2 * q + 1];
            }
            pu = fmax(pu, fmax(fabs(sw - 1), fmax(fabs(sdx), fabs(sdy))));
        }
    if (c.rho > 0)
        check(pu < 1e-8, "coupling_partition_of_unity",
              "%s: max |sum w - 1|, |sum grad w| = %.2e (gradient by difference quotients)", tag,
              pu);
    for (int i = 0; i < 3 * nvd; i++)
        nb[i] = (i % 3 == 2) ? -1.0 : 0.0;
    sheet_contact_normals(&c, sh, xs, nb);
    double eg = 0;
    int tested = 0, tested_cl = 0;
    for (int k = 0; k < c.nbase && c.rho > 0; k++) {
        if (k % 7 != 0 && c.cl_prev[k] < 0)
            continue; /* every 7th base vertex and the whole contact line */
        tested_cl += c.cl_prev[k] >= 0;
        const double *p0 = xd + 3 * c.vtx[k];
        double hstep = 1e-6, p[2];
        p[0] = p0[0] + hstep, p[1] = p0[1];
        double zxp = height_at(&c, drop, xd, k, p, sh, xs);
        p[0] = p0[0] - hstep;
        double zxm = height_at(&c, drop, xd, k, p, sh, xs);
        p[0] = p0[0], p[1] = p0[1] + hstep;
        double zyp = height_at(&c, drop, xd, k, p, sh, xs);
        p[1] = p0[1] - hstep;
        double zym = height_at(&c, drop, xd, k, p, sh, xs);
        double gx = (zxp - zxm) / (2 * hstep), gy = (zyp - zym) / (2 * hstep);
        double l = sqrt(gx * gx + gy * gy + 1);
        const double *n = nb + 3 * c.vtx[k];
        eg = fmax(eg, fmax(fabs(n[0] - gx / l), fabs(n[1] - gy / l)));
        tested++;
    }
    sheet_contact_locate(&c, drop, xd, sh, xs, &err);
    if (c.rho > 0)
        check(tested > 5 && tested_cl > 5 && eg < 1e-7, "coupling_normal_is_height_gradient",
              "%s: %d points (%d on the contact line), max |n - grad z / |.|| = %.2e (central "
              "differences, h = 1e-6)",
              tag, tested, tested_cl, eg);

    power_conserved(&c, sh, nvd, seed, "coupling_power_conserved", tag);

    free(xf), free(nb), free(xs), free(xd);
    sheet_contact_free(&c);
}

/* The supports follow the local spacing: across the line 1.25 hs(p) (the
 * sheet's), along it 2.5 max(hs, hd) (the coarser of sheet and droplet
 * line); finer: the contact-line vertices see a sheet finer than their own
 * spacing (required on a graded sheet, reported on the uniform one). */
static void local_spacing(mesh *drop, mesh *sh, const char *name, int finer)
{
    sheet_contact c;
    ds_err err = {0};
    sheet_contact_init(&c, drop, &err);
    sheet_contact_set_radii(&c, sh, sh->x0, 1.25, 0, 2.5, &err);
    int ok = sheet_contact_locate(&c, drop, drop->x0, sh, sh->x0, &err) == DS_OK;
    double worst = 0;
    for (int k = 0; ok && k < c.nbase; k++) {
        double hs = c.hsg[3 * k], want;
        if (c.cl_prev[k] >= 0)
            want = 2.5 * fmax(hs, c.hd[k]) * (1 + 1e-5);
        else
            want = 1.25 * fmax(hs, c.hd[k]) * (1 + 1e-5);
        worst = fmax(worst, fabs(c.reach[k] / want - 1));
    }
    check(ok && worst < 1e-12, "coupling_radius_from_local_spacing",
          "%s: reach of every base vertex = its local radius to %.1e; sheet spacing under the "
          "line %.4f..%.4f, the droplet line's own %.4f", name, worst, c.hs_cl_min, c.hs_cl_max,
          c.hd_cl_min);
    if (finer)
        check(ok && c.hs_cl_max < c.hd_cl_min, "coupling_sheet_finer_than_line",
              "%s: sheet spacing under the contact line <= %.4f < the line's own spacing %.4f "
              "(ratio %.2f)", name, c.hs_cl_max, c.hd_cl_min, c.hs_cl_max / c.hd_cl_min);
    else
        printf("   %s: sheet spacing under the contact line %.4f..%.4f, the line's own %.4f "
               "(ratio %.2f: not finer; the ridge is then rounded over the sheet's spacing)\n",
               name, c.hs_cl_min, c.hs_cl_max, c.hd_cl_min, c.hs_cl_max / c.hd_cl_min);
    sheet_contact_free(&c);
}

/* A paraboloid z = kappa/2 (x^2 + y^2) + 0.1 x on sheet_g3i (the sheet under
 * the base at 0.1, the coarse droplet's disc 1.25 x 0.196: ratio 2.45, all
 * quadratic): the interior base vertices read it exactly with the quadratic
 * basis; the linear one lies kappa rho^2 m2 / 2 above it (m2 = 0.139). */
static void paraboloid(mesh *drop, mesh *sh)
{
    int nvs = sh->nv, nvd = drop->nv;
    double *xs = malloc(sizeof(double) * 3 * (size_t)nvs);
    double *xd = malloc(sizeof(double) * 3 * (size_t)nvd);
    memcpy(xs, sh->x0, sizeof(double) * 3 * (size_t)nvs);
    memcpy(xd, drop->x0, sizeof(double) * 3 * (size_t)nvd);
    const double kappa = 0.5;
    for (int v = 0; v < nvs; v++) {
        double x = xs[3 * v], y = xs[3 * v + 1];
        xs[3 * v + 2] = 0.5 * kappa * (x * x + y * y) + 0.1 * x;
    }
    double err_basis[2] = {0, 0};
    int ok = 1, ninner = 0;
    for (int quad = 0; quad < 2; quad++) {
        sheet_contact c;
        ds_err err = {0};
        sheet_contact_init(&c, drop, &err);
        sheet_contact_set_radii(&c, sh, sh->x0, 1.25, 0, 2.5, &err);
        c.quad = quad;
        ok &= sheet_contact_locate(&c, drop, xd, sh, xs, &err) == DS_OK;
        double *xf = malloc(sizeof(double) * 3 * (size_t)nvd);
        memcpy(xf, xd, sizeof(double) * 3 * (size_t)nvd);
        sheet_contact_follow(&c, sh, xs, xs, xf);
        ninner = 0;
        for (int k = 0; k < c.nbase; k++) {
            const double *p = xf + 3 * c.vtx[k];
            if (c.cl_prev[k] >= 0 || hypot(p[0], p[1]) > 0.75)
                continue; /* the line's ellipse stays linear; the disc of the
                           * outer rows reaches the line */
            double f = 0.5 * kappa * (p[0] * p[0] + p[1] * p[1]) + 0.1 * p[0];
            err_basis[quad] = fmax(err_basis[quad], fabs(p[2] - f));
            ninner++;
        }
        free(xf);
        sheet_contact_free(&c);
    }
    double bias = 0.5 * kappa * 0.139 * pow(1.25 * 0.196, 2);
    check(ok && ninner > 0 && err_basis[1] < 1e-12, "coupling_quadratic_reproduced",
          "sheet_g3i: %d interior base vertices, max |z - paraboloid| = %.2e with the quadratic "
          "basis, %.2e with the linear one (kappa rho^2 m2 / 2 = %.2e)",
          ninner, err_basis[1], err_basis[0], bias);
    free(xs);
    free(xd);
}

/* --contact-transfer ring on meshes/sheet_r2.msh: the ring follows a wavy
 * contact line (every ring vertex on the droplet's line polygon, no sheet
 * triangle inverted, the inside of the ring inside the line), the base
 * reads a tilted plane exactly off the ring and on it to the second order
 * of the line's spacing (the weights are linear in the angle, a plane is
 * not), the ring's normals of a plane are the plane's, and the transfer
 * conserves power. */
static void ring(mesh *drop, const char *sheet_path)
{
    mesh sh;
    ds_err err = {0};
    if (mesh_read_msh(sheet_path, MESH_SHEET, &sh, &err) != DS_OK) {
        check(0, "coupling_ring_mesh", "%s", err.msg);
        return;
    }
    int nvs = sh.nv, nvd = drop->nv;
    double *xs = malloc(sizeof(double) * 3 * (size_t)nvs), *xr = malloc(sizeof(double) * 3 * (size_t)nvs);
    double *xd = malloc(sizeof(double) * 3 * (size_t)nvd), *xf = malloc(sizeof(double) * 3 * (size_t)nvd);
    double *nb = malloc(sizeof(double) * 3 * (size_t)nvd);
    memcpy(xs, sh.x0, sizeof(double) * 3 * (size_t)nvs);
    memcpy(xr, sh.x0, sizeof(double) * 3 * (size_t)nvs);
    /* the droplet's base stretched into r = 1 + 0.04 cos 3 psi + 0.02 sin psi */
    memcpy(xd, drop->x0, sizeof(double) * 3 * (size_t)nvd);
    for (int i = 0; i < nvd; i++) {
        double *p = xd + 3 * i, psi = atan2(p[1], p[0]);
        double f = 1 + 0.04 * cos(3 * psi) + 0.02 * sin(psi);
        p[0] *= f, p[1] *= f;
    }
    sheet_contact c;
    sheet_contact_init(&c, drop, &err);
    sheet_contact_set_radii(&c, &sh, sh.x0, 1.25, 0, 2.5, &err);
    int ok = sheet_contact_use_ring(&c, &sh, &err) == DS_OK;
    ok = ok && sheet_ring_follow(&c.ring, drop, xd, xs, xr, &err) == DS_OK;
    check(ok, "coupling_ring_follows", "%s: %s", sheet_path, ok ? "ring moved" : err.msg);
    if (!ok)
        goto done;
    /* every ring vertex on the droplet's line polygon */
    double don = INFINITY, dmax = 0;
    for (int j = 0; j < c.ring.n; j++) {
        const double *q = xs + 3 * c.ring.v[j];
        don = INFINITY;
        for (int e = 0; e < drop->ncl; e++) {
            const double *a = xd + 3 * drop->cl[e], *b = xd + 3 * drop->cl[(e + 1) % drop->ncl];
            double ex = b[0] - a[0], ey = b[1] - a[1];
            double t = ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / (ex * ex + ey * ey);
            t = t < 0 ? 0 : (t > 1 ? 1 : t);
            don = fmin(don, hypot(q[0] - a[0] - t * ex, q[1] - a[1] - t * ey));
        }
        dmax = fmax(dmax, don);
    }
    check(dmax < 1e-12, "coupling_ring_on_line", "%s: %d ring vertices, max distance from the line polygon %.2e",
          sheet_path, c.ring.n, dmax);
    double amin = INFINITY;
    for (int t = 0; t < sh.nt; t++) {
        const double *a = xs + 3 * sh.tri[3 * t], *b = xs + 3 * sh.tri[3 * t + 1], *d = xs + 3 * sh.tri[3 * t + 2];
        double A = 0.5 * ((b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]));
        const double *a0 = sh.x0 + 3 * sh.tri[3 * t], *b0 = sh.x0 + 3 * sh.tri[3 * t + 1], *d0 = sh.x0 + 3 * sh.tri[3 * t + 2];
        double A0 = 0.5 * ((b0[0] - a0[0]) * (d0[1] - a0[1]) - (d0[0] - a0[0]) * (b0[1] - a0[1]));
        amin = fmin(amin, A / A0);
    }
    int same = 1;
    for (int i = 0; i < 3 * nvs; i++)
        same = same && (i % 3 == 2 || xs[i] == xr[i]);
    check(amin > 0.5 && same, "coupling_ring_mesh_valid",
          "%s: smallest area ratio of a moved sheet triangle %.3f (want > 0.5), reference moved "
          "with it: %s", sheet_path, amin, same ? "yes" : "no");
    /* a tilted plane */
    const double gx = 0.1, gy = -0.05;
    for (int v = 0; v < nvs; v++)
        xs[3 * v + 2] = gx * xs[3 * v] + gy * xs[3 * v + 1] + 0.02;
    ok = sheet_contact_locate(&c, drop, xd, &sh, xs, &err) == DS_OK;
    check(ok, "coupling_ring_locate", "%s: %s", sheet_path, ok ? "located" : err.msg);
    if (!ok)
        goto done;
    memcpy(xf, xd, sizeof(double) * 3 * (size_t)nvd);
    sheet_contact_follow(&c, &sh, xs, xs, xf);
    for (int i = 0; i < 3 * nvd; i++)
        nb[i] = (i % 3 == 2) ? -1.0 : 0.0;
    sheet_contact_normals(&c, &sh, xs, nb);
    double eb = 0, el = 0, en = 0, pu = 0, span = 0, nl = sqrt(gx * gx + gy * gy + 1);
    int outside = 0;
    for (int k = 0; k < c.nbase; k++) {
        const double *p = xf + 3 * c.vtx[k], *n = nb + 3 * c.vtx[k];
        double e = fabs(p[2] - (gx * p[0] + gy * p[1] + 0.02)), sw = 0;
        for (int q = c.sw_start[k]; q < c.sw_start[k + 1]; q++) {
            sw += c.sw_w[q];
            outside += c.cl_prev[k] < 0 && c.ring.side[c.sw_vtx[q]] > 0;
        }
        pu = fmax(pu, fabs(sw - 1));
        if (c.cl_prev[k] < 0) {
            eb = fmax(eb, e);
            continue;
        }
        el = fmax(el, e);
        double nx[3] = {gx / nl, gy / nl, -1 / nl};
        for (int a = 0; a < 3; a++)
            en = fmax(en, fabs(n[a] - nx[a]));
        const double *a = xd + 3 * c.cl_prev[k], *b = xd + 3 * c.cl_next[k];
        span = fmax(span, fmax(hypot(p[0] - a[0], p[1] - a[1]), hypot(p[0] - b[0], p[1] - b[1])));
    }
    /* a plane along the line is z0 + |g| r cos(psi - psi0): its second
     * derivative in the arc length is ~|g| / r, so a fit linear in the angle
     * over one line spacing h errs by at most ~|g| h^2 / (2 r) per unit of
     * curvature; the bound takes |g| h^2 (r >= 0.9 here, a factor 2 spare) */
    double bound = sqrt(gx * gx + gy * gy) * span * span;
    check(pu < 1e-13 && eb < 1e-13 && outside == 0, "coupling_ring_base_plane",
          "%s: off the ring max |z - plane| %.2e, max |sum w - 1| %.2e, weights outside the "
          "ring %d", sheet_path, eb, pu, outside);
    check(el < bound, "coupling_ring_line_plane",
          "%s: on the ring max |z - plane| %.2e < |g| h^2 = %.2e (line spacing h = %.3f)",
          sheet_path, el, bound, span);
    check(en < 1e-10, "coupling_ring_normal_plane", "%s: max |n - n_plane| on the ring %.2e",
          sheet_path, en);
    power_conserved(&c, &sh, nvd, 11, "coupling_ring_power_conserved", sheet_path);
done:
    sheet_contact_free(&c);
    free(xs), free(xr), free(xd), free(xf), free(nb);
    mesh_free(&sh);
}

int main(void)
{
    mesh drop, sh;
    ds_err err = {0};
    if (mesh_read_msh("meshes/drop_coarse.msh", MESH_DROPLET, &drop, &err) != DS_OK ||
        mesh_read_msh("meshes/sheet_coarse.msh", MESH_SHEET, &sh, &err) != DS_OK) {
        check(0, "coupling_meshes", "%s", err.msg);
        return test_summary();
    }
    run(0.0, 0, 0.0, &drop, &sh, "sheet_coarse");
    run(1.25, 0, 0.0, &drop, &sh, "sheet_coarse");
    run(2.0, 0, 0.0, &drop, &sh, "sheet_coarse");
    run(1.25, 0, 2.5, &drop, &sh, "sheet_coarse"); /* the default: elliptic on the contact line */
    local_spacing(&drop, &sh, "sheet_coarse", 0);
    mesh_free(&sh);
    /* a sheet graded toward the contact line: radii from the local spacing */
    if (mesh_read_msh("meshes/sheet_g3.msh", MESH_SHEET, &sh, &err) != DS_OK) {
        check(0, "coupling_meshes", "%s", err.msg);
        mesh_free(&drop);
        return test_summary();
    }
    run(1.25, 0, 2.5, &drop, &sh, "sheet_g3");
    run(1.25, 2.5, 2.5, &drop, &sh, "sheet_g3"); /* --coupling-across 2.5 */
    local_spacing(&drop, &sh, "sheet_g3", 1);
    mesh_free(&sh);
    if (mesh_read_msh("meshes/sheet_g3i.msh", MESH_SHEET, &sh, &err) != DS_OK) {
        check(0, "coupling_meshes", "%s", err.msg);
        mesh_free(&drop);
        return test_summary();
    }
    paraboloid(&drop, &sh);
    ring(&drop, "meshes/sheet_r2.msh");
    /* a sheet without the ring: one clear line */
    sheet_contact c;
    sheet_contact_init(&c, &drop, &err);
    int rc = sheet_contact_use_ring(&c, &sh, &err);
    check(rc == DS_EINPUT, "coupling_ring_missing", "sheet_g3i: status %d (want %d): %s", rc,
          DS_EINPUT, err.msg);
    sheet_contact_free(&c);
    mesh_free(&drop);
    mesh_free(&sh);
    return test_summary();
}
