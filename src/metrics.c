/* metrics.c -- the droplet measurements of SPEC section 6 (see
 * include/metrics.h); the contact-line geometry they use is in
 * contact_line.c, circle fits in metrics_fit.c. */
#include "metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vec3.h"

/* ---- the droplet measurements ---- */

void metrics_opts_default(metrics_opts *o)
{
    o->nsections = 8;
    o->n_lens = 1.46;
}

double lens_focal_length(double kappa_upper, double kappa_lower, double h, double n_lens)
{
    /* 1/f = (n-1)[1/R1 - 1/R2 + (n-1) h/(n R1 R2)], 1/R1 = kappa_u, 1/R2 = -kappa_l */
    double inv = (n_lens - 1.0)
               * (kappa_upper + kappa_lower - (n_lens - 1.0) * h * kappa_upper * kappa_lower / n_lens);
    return inv != 0.0 ? 1.0 / inv : INFINITY;
}

static void metrics_all_nan(metrics *out)
{
    double *fields[] = {&out->h_l, &out->h_u, &out->h, &out->theta_u, &out->theta_l,
                        &out->theta_macro, &out->theta_u_x, &out->theta_l_x, &out->theta_u_y,
                        &out->theta_l_y, &out->kappa_upper, &out->kappa_lower, &out->R_upper,
                        &out->R_lower, &out->theta_micro, &out->contact_radius, &out->dx, &out->dy,
                        &out->aspect_ratio, &out->dtheta_rel, &out->focal_length, &out->volume};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
        *fields[i] = NAN;
    for (int i = 0; i < 3; i++)
        out->centre[i] = out->normal[i] = out->e1[i] = out->e2[i] = NAN;
    out->nsections_used = 0;
}

/* h_l, h_u over all vertices; contact radius and footprint over the line. */
static void heights_and_footprint(const mesh *m, const double *x, const double *l, metrics *out)
{
    double zmin = 0.0, zmax = 0.0, r[3];
    for (int v = 0; v < m->nv; v++) {
        vsub(x + 3 * v, out->centre, r);
        double z = vdot(r, out->normal);
        zmin = v == 0 ? z : fmin(zmin, z);
        zmax = v == 0 ? z : fmax(zmax, z);
    }
    /* between the vertices: the quadratic fit's extremum on the surface
     * whose vertex is extremal (metrics_extremum.c) */
    for (int v = 0; v < m->nv; v++) {
        vsub(x + 3 * v, out->centre, r);
        double z = vdot(r, out->normal);
        if (z == zmin && m->vclass[v] == VTX_BASE)
            zmin = fmin(zmin, surface_extremum(m, x, out->centre, out->normal, out->e1, out->e2,
                                               VTX_BASE, -1));
        else if (z == zmax && m->vclass[v] == VTX_CAP)
            zmax = fmax(zmax, surface_extremum(m, x, out->centre, out->normal, out->e1, out->e2,
                                               VTX_CAP, +1));
    }
    out->h_l = 0.0 - zmin;   /* not -0 for a flat base */
    out->h_u = zmax;
    out->h = out->h_l + out->h_u;

    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, sr = 0.0, sw = 0.0;
    for (int k = 0; k < m->ncl; k++) {
        vsub(x + 3 * m->cl[k], out->centre, r);
        double s[2] = {vdot(r, out->e1), vdot(r, out->e2)};
        for (int i = 0; i < 2; i++) {
            lo[i] = fmin(lo[i], s[i]);
            hi[i] = fmax(hi[i], s[i]);
        }
        sr += l[k] * hypot(s[0], s[1]);
        sw += l[k];
    }
    out->contact_radius = sr / sw;
    out->dx = hi[0] - lo[0];
    out->dy = hi[1] - lo[1];
    out->aspect_ratio = out->dx / out->dy;
}


static double mean_contact_angle(const mesh *m, const double *x, const double *l, double *theta,
                                 const contact_line_edges *ce)
{
    contact_line_angles(m, ce, x, theta);
    double s = 0.0, sw = 0.0;
    for (int k = 0; k < m->ncl; k++) {
        s += l[k] * theta[k];
        sw += l[k];
    }
    return s / sw;
}

int droplet_metrics(const mesh *m, const double *x, const metrics_opts *opts, metrics *out,
                    ds_err *err)
{
    metrics_opts o;
    if (opts)
        o = *opts;
    else
        metrics_opts_default(&o);
    if (o.nsections < 1)
        return DS_FAIL(err, DS_EINPUT, "metrics: nsections = %d (need >= 1)", o.nsections);
    metrics_all_nan(out);
    out->volume = mesh_volume(m, x);
    if (m->ncl < 3)
        return DS_OK;   /* free drop: no contact line, only the volume */

    contact_line_edges ce;
    DS_TRY(contact_line_edges_init(m, &ce, err));
    double *l = malloc(2 * (size_t)m->ncl * sizeof *l);
    if (!l) {
        contact_line_edges_free(&ce);
        return DS_FAIL(err, DS_ENUMERIC, "metrics: out of memory");
    }
    contact_line_lengths(m, x, l);
    int rc = contact_line_plane(m, x, l, out, err);
    if (rc == DS_OK) {
        heights_and_footprint(m, x, l, out);
        out->theta_micro = mean_contact_angle(m, x, l, l + m->ncl, &ce);
        rc = metrics_cross_sections(m, x, o.nsections, out, err);
    }
    if (rc == DS_OK)
        out->focal_length = lens_focal_length(out->kappa_upper, out->kappa_lower, out->h, o.n_lens);
    free(l);
    contact_line_edges_free(&ce);
    return rc;
}

/* ---- sheet stress profile ---- */

void stress_profile(const mesh *sheet, const double *xs, const double *T, const double centre[3],
                    int nbins, double rmax, double *r_mean, double *T_rr, double *T_phiphi,
                    double *area, int *count)
{
    for (int b = 0; b < nbins; b++) {
        T_rr[b] = T_phiphi[b] = area[b] = 0.0;
        if (r_mean)
            r_mean[b] = 0.0;
        if (count)
            count[b] = 0;
    }
    if (nbins < 1 || !(rmax > 0.0))
        return;
    double width = rmax / nbins;
    for (int t = 0; t < sheet->nt; t++) {
        double n[3], g[3];
        mesh_tri_cross(sheet, xs, t, n);
        double A = 0.5 * vnormalize(n);
        for (int i = 0; i < 3; i++)
            g[i] = (xs[3 * sheet->tri[3 * t] + i] + xs[3 * sheet->tri[3 * t + 1] + i]
                    + xs[3 * sheet->tri[3 * t + 2] + i]) / 3.0;
        double er[3] = {g[0] - centre[0], g[1] - centre[1], 0.0};
        double r = vnormalize(er);
        if (!(r < rmax) || !(A > 0.0))
            continue;
        int b = (int)(r / width);
        if (r == 0.0)
            er[0] = 1.0;   /* on the axis any direction is radial */
        double ephi[3] = {-er[1], er[0], 0.0}, ert[3], Te[3];
        double p = vdot(er, n);
        for (int i = 0; i < 3; i++)
            ert[i] = er[i] - p * n[i];   /* e_r~: radial, tangential to the triangle */
        vnormalize(ert);
        const double *Tt = T + 9 * t;
        for (int i = 0; i < 3; i++)
            Te[i] = vdot(Tt + 3 * i, ert);
        T_rr[b] += A * vdot(ert, Te);
        for (int i = 0; i < 3; i++)
            Te[i] = vdot(Tt + 3 * i, ephi);
        T_phiphi[b] += A * vdot(ephi, Te);
        if (r_mean)
            r_mean[b] += A * r;
        if (count)
            count[b]++;
        area[b] += A;
    }
    for (int b = 0; b < nbins; b++) {
        int empty = !(area[b] > 0.0);
        T_rr[b] = empty ? NAN : T_rr[b] / area[b];
        T_phiphi[b] = empty ? NAN : T_phiphi[b] / area[b];
        if (r_mean)
            r_mean[b] = empty ? NAN : r_mean[b] / area[b];
    }
}
