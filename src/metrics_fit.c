/* metrics_fit.c -- the fits behind the measurements: the least-squares
 * plane of the contact line, and the circle fits to vertical cross sections
 * of the droplet that give the macroscopic angles (paper, Sect. "Clamped elastic
 * sheet": "assuming spherical caps for the two parts and fitting circle
 * segments to vertical cross sections of the droplets, we define upper and
 * lower opening angles").
 *
 * A section is the vertical plane (containing the mean-plane normal) through
 * the contact-line centre at azimuth phi; it cuts the contact line in two
 * contact points, whose chord carries the frame of the fit, and the cap and
 * base triangles in two polylines, fitted separately.
 *
 * Work is done in the chord frame of a section scaled by the half-chord c,
 * so that the contact points sit at (-1, 0) and (1, 0) and every number is of
 * order one.  The circle is written in the parametrisation of Karimaki
 * (Nucl. Instr. Meth. A 305 (1991) 187) about a reference point O on the
 * data: curvature kappa, signed distance of closest approach d and direction
 * phi of the unit vector n = (cos phi, sin phi) from O towards the closest
 * point and on to the centre.  With p' = p - O,
 *
 *     F(p) = (kappa/2)(|p'|^2 + d^2) - (1 + kappa d)(p'.n) + d,
 *
 * is zero on the circle and tends to the line p'.n = d as kappa -> 0, and the
 * geometric distance from the circle is delta = 2F / (1 + sqrt(1 + 2 kappa F)),
 * regular through kappa = 0.  A flat base (collinear points) is therefore an
 * ordinary fit with kappa = 0 instead of a circle of infinite radius.
 */
#include "metrics.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

#include "small_solve.h"
#include "vec3.h"

#define FIT_MAX_ITER 100
#define FIT_FLAT 1e-12   /* |kappa c| below this is a straight section */

/* Circle parameters of the geometric fit, in the scaled chord frame. */
typedef struct karimaki {
    double kappa, d, phi;
    double o[2];   /* reference point O */
} karimaki;

/* Algebraic (Kasa) circle: minimise sum wt (u^2 + w^2 + B u + C w + D)^2.
 * Returns 0 if the points are (nearly) collinear or the radius is huge. */
static int kasa_circle(int n, const double *q, const double *wt, double centre[2], double *radius)
{
    double A[3][3] = {{0}}, b[3] = {0};
    for (int i = 0; i < n; i++) {
        double u = q[2 * i], w = q[2 * i + 1], wi = wt ? wt[i] : 1.0;
        double row[3] = {u, w, 1.0}, rhs = -(u * u + w * w);
        for (int r = 0; r < 3; r++) {
            for (int s = 0; s < 3; s++)
                A[r][s] += wi * row[r] * row[s];
            b[r] += wi * row[r] * rhs;
        }
    }
    if (!small_solve(3, &A[0][0], b, 1e-12))
        return 0;
    const double *y = b;
    centre[0] = -0.5 * y[0];
    centre[1] = -0.5 * y[1];
    double r2 = centre[0] * centre[0] + centre[1] * centre[1] - y[2];
    if (!(r2 > 0.0) || r2 > 1e16)
        return 0;
    *radius = sqrt(r2);
    return 1;
}

/* Start for a (nearly) straight section: the weighted principal line. */
static void line_start(int n, const double *q, const double *wt, karimaki *k)
{
    double sw = 0.0, mu = 0.0, mw = 0.0;
    for (int i = 0; i < n; i++) {
        double wi = wt ? wt[i] : 1.0;
        sw += wi;
        mu += wi * q[2 * i];
        mw += wi * q[2 * i + 1];
    }
    mu /= sw;
    mw /= sw;
    double suu = 0.0, suw = 0.0, sww = 0.0;
    for (int i = 0; i < n; i++) {
        double wi = wt ? wt[i] : 1.0, du = q[2 * i] - mu, dw = q[2 * i + 1] - mw;
        suu += wi * du * du;
        suw += wi * du * dw;
        sww += wi * dw * dw;
    }
    double along = 0.5 * atan2(2.0 * suw, suu - sww);   /* direction of the line */
    double nrm[2] = {-sin(along), cos(along)};
    if (nrm[1] > 0.0) {
        nrm[0] = -nrm[0];
        nrm[1] = -nrm[1];
    }
    k->kappa = 0.0;
    k->phi = atan2(nrm[1], nrm[0]);
    k->d = (mu - k->o[0]) * nrm[0] + (mw - k->o[1]) * nrm[1];
}

/* Start from the Kasa circle (centre, radius), n pointing downwards. */
static void circle_start(const double centre[2], double radius, karimaki *k)
{
    double v[2] = {centre[0] - k->o[0], centre[1] - k->o[1]};
    double dist = hypot(v[0], v[1]);
    if (v[1] <= 0.0) {   /* centre below O: arc bulges towards +w */
        k->kappa = 1.0 / radius;
        k->phi = atan2(v[1], v[0]);
        k->d = dist - radius;
    } else {
        k->kappa = -1.0 / radius;
        k->phi = atan2(-v[1], -v[0]);
        k->d = radius - dist;
    }
}

/* Geometric distance of point q from the circle and, if J is non-NULL, its
 * derivatives with respect to (kappa, d, phi). */
static double karimaki_distance(const karimaki *k, const double *q, double J[3])
{
    double n[2] = {cos(k->phi), sin(k->phi)}, nt[2] = {-n[1], n[0]};
    double p[2] = {q[0] - k->o[0], q[1] - k->o[1]};
    double pp = p[0] * p[0] + p[1] * p[1], pn = p[0] * n[0] + p[1] * n[1];
    double ptn = p[0] * nt[0] + p[1] * nt[1];
    double F = 0.5 * k->kappa * (pp + k->d * k->d) - (1.0 + k->kappa * k->d) * pn + k->d;
    double S = sqrt(fmax(1.0 + 2.0 * k->kappa * F, 0.0));   /* = 1 + kappa delta */
    double delta = 2.0 * F / (1.0 + S);
    if (J) {
        double Sinv = S > 1e-300 ? 1.0 / S : 0.0;
        J[0] = (0.5 * (pp + k->d * k->d) - k->d * pn - 0.5 * delta * delta) * Sinv;
        J[1] = (1.0 + k->kappa * (k->d - pn)) * Sinv;
        J[2] = -(1.0 + k->kappa * k->d) * ptn * Sinv;
    }
    return delta;
}

static double karimaki_cost(const karimaki *k, int n, const double *q, const double *wt)
{
    double c = 0.0;
    for (int i = 0; i < n; i++) {
        double r = karimaki_distance(k, q + 2 * i, NULL);
        c += (wt ? wt[i] : 1.0) * r * r;
    }
    return c;
}

/* Levenberg-Marquardt-damped Gauss-Newton on the weighted geometric
 * distances; returns the iterations used. */
static int karimaki_refine(karimaki *k, int n, const double *q, const double *wt)
{
    double cost = karimaki_cost(k, n, q, wt), lambda = 1e-6;
    int it;
    for (it = 0; it < FIT_MAX_ITER; it++) {
        double A[3][3] = {{0}}, g[3] = {0}, J[3], step[3];
        for (int i = 0; i < n; i++) {
            double wi = wt ? wt[i] : 1.0, r = karimaki_distance(k, q + 2 * i, J);
            for (int a = 0; a < 3; a++) {
                for (int b = 0; b < 3; b++)
                    A[a][b] += wi * J[a] * J[b];
                g[a] -= wi * J[a] * r;
            }
        }
        int accepted = 0;
        while (!accepted && lambda < 1e12) {
            double Ad[3][3], gd[3];
            for (int a = 0; a < 3; a++) {
                for (int b = 0; b < 3; b++)
                    Ad[a][b] = A[a][b];
                Ad[a][a] += lambda * (A[a][a] > 0.0 ? A[a][a] : 1.0);
                gd[a] = g[a];
            }
            if (!small_solve(3, &Ad[0][0], gd, 1e-15)) {
                lambda *= 10.0;
                continue;
            }
            for (int a = 0; a < 3; a++)
                step[a] = gd[a];
            karimaki trial = *k;
            trial.kappa += step[0];
            trial.d += step[1];
            trial.phi += step[2];
            double c = karimaki_cost(&trial, n, q, wt);
            if (c <= cost) {
                *k = trial;
                accepted = 1;
                lambda = fmax(lambda * 0.1, 1e-12);
                double change = cost - c;
                cost = c;
                double sz = fabs(step[0]) + fabs(step[1]) + fabs(step[2]);
                if (sz < 1e-13 || change <= 1e-15 * cost)
                    return it + 1;
            } else {
                lambda *= 10.0;
            }
        }
        if (!accepted)
            break;   /* no descent direction left: at the minimum to rounding */
    }
    return it;
}

/* Opening angle at the chord ends w = 0, signed like the curvature relative
 * to a bulge towards +w: cos(theta) = -w_centre kappa_s, written through
 * w_centre kappa = O_w kappa + (1 + kappa d) n_w, which is regular at 0. */
static void karimaki_opening(const karimaki *k, double *kappa_s, double *opening)
{
    double nw = sin(k->phi);
    double s = nw <= 0.0 ? 1.0 : -1.0;   /* n points to the centre when kappa > 0 */
    double wck = k->o[1] * k->kappa + (1.0 + k->kappa * k->d) * nw;
    double cs = fmin(1.0, fmax(-1.0, -s * wck));
    *kappa_s = s * k->kappa;
    *opening = (*kappa_s > 0.0 ? 1.0 : (*kappa_s < 0.0 ? -1.0 : 0.0)) * acos(cs);
}

int arc_fit_chord(int n, const double *p, const double *wt, double c, arc_fit *out, ds_err *err)
{
    if (n < 3 || !(c > 0.0) || !isfinite(c))
        return DS_FAIL(err, DS_ENUMERIC, "arc_fit_chord: %d points, half-chord %g (need 3, > 0)",
                       n, c);
    double *q = malloc(2 * (size_t)n * sizeof *q);
    if (!q)
        return DS_FAIL(err, DS_ENUMERIC, "arc_fit_chord: out of memory (%d points)", n);
    for (int i = 0; i < 2 * n; i++)
        q[i] = p[i] / c;
    int iref = 0;   /* reference point: the one nearest the middle of the chord */
    for (int i = 0; i < n; i++) {
        if (!isfinite(q[2 * i]) || !isfinite(q[2 * i + 1]) || (wt && !(wt[i] >= 0.0))) {
            free(q);
            return DS_FAIL(err, DS_ENUMERIC, "arc_fit_chord: point %d not finite", i);
        }
        if (fabs(q[2 * i]) < fabs(q[2 * iref]))
            iref = i;
    }
    karimaki k = {.o = {p[2 * iref] / c, p[2 * iref + 1] / c}};
    double centre[2], radius;
    if (kasa_circle(n, q, wt, centre, &radius))
        circle_start(centre, radius, &k);
    else
        line_start(n, q, wt, &k);
    int iterations = karimaki_refine(&k, n, q, wt);

    double sw = 0.0;
    for (int i = 0; i < n; i++)
        sw += wt ? wt[i] : 1.0;
    double cost = karimaki_cost(&k, n, q, wt);
    free(q);
    if (!isfinite(k.kappa) || !isfinite(k.d) || !isfinite(k.phi) || !(sw > 0.0))
        return DS_FAIL(err, DS_ENUMERIC, "arc_fit_chord: fit diverged (%d points)", n);
    double kappa_s;
    karimaki_opening(&k, &kappa_s, &out->opening);
    if (fabs(kappa_s) < FIT_FLAT) {   /* flat to rounding: a straight section */
        kappa_s = 0.0;
        out->opening = 0.0;
    }
    out->kappa = kappa_s / c;
    out->rms = sqrt(cost / sw) * c;
    out->iterations = iterations;
    return DS_OK;
}

/* ---- the mean plane of the contact line ---- */

int contact_line_plane(const mesh *m, const double *x, const double *l, metrics *out, ds_err *err)
{
    double sw = 0.0, c[3] = {0, 0, 0};
    for (int k = 0; k < m->ncl; k++) {
        sw += l[k];
        for (int i = 0; i < 3; i++)
            c[i] += l[k] * x[3 * m->cl[k] + i];
    }
    if (!(sw > 0.0))
        return DS_FAIL(err, DS_ENUMERIC, "metrics: contact line of zero length");
    double M[9] = {0}, ev[3];
    for (int i = 0; i < 3; i++)
        c[i] /= sw;
    for (int k = 0; k < m->ncl; k++) {
        double r[3];
        vsub(x + 3 * m->cl[k], c, r);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                M[3 * i + j] += l[k] * r[i] * r[j];
    }
    if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', 3, M, 3, ev) != 0)
        return DS_FAIL(err, DS_ENUMERIC, "metrics: eigen-decomposition of the contact-line plane failed");
    double n[3] = {M[0], M[3], M[6]};   /* eigenvalues ascending: column 0 */
    /* towards the cap: the area-weighted cap centroid lies above the plane */
    double up = 0.0;
    for (int t = 0; t < m->nt; t++) {
        if (m->tri_tag[t] != MESH_TAG_CAP)
            continue;
        const double *a = x + 3 * m->tri[3 * t], *b = x + 3 * m->tri[3 * t + 1],
                     *d = x + 3 * m->tri[3 * t + 2];
        double e1[3], e2[3], nt[3], g[3];
        vsub(b, a, e1);
        vsub(d, a, e2);
        vcross(e1, e2, nt);
        for (int i = 0; i < 3; i++)
            g[i] = (a[i] + b[i] + d[i]) / 3.0 - c[i];
        up += sqrt(vdot(nt, nt)) * vdot(g, n);
    }
    double s = up < 0.0 ? -1.0 : 1.0;
    double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, *ref = fabs(n[0]) < 0.9 ? ex : ey;
    for (int i = 0; i < 3; i++) {
        out->centre[i] = c[i];
        out->normal[i] = s * n[i];
    }
    double p = vdot(ref, out->normal);
    for (int i = 0; i < 3; i++)
        out->e1[i] = ref[i] - p * out->normal[i];
    double len = sqrt(vdot(out->e1, out->e1));
    for (int i = 0; i < 3; i++)
        out->e1[i] /= len;
    vcross(out->normal, out->e1, out->e2);
    return DS_OK;
}

/* ---- vertical cross sections ---- */

/* Points where the triangles of one tag cut a vertical section, in section
 * coordinates (s along the section direction, z along the plane normal),
 * each end of a cut segment weighted by half the segment length. */
typedef struct section_points {
    int n;
    double *p;    /* 2 per point */
    double *wt;
} section_points;

/* The vertical plane at azimuth phi through the centre: direction d in the
 * plane of the contact line, normal mp of the section plane. */
typedef struct section_plane {
    double d[3], mp[3];
    const double *centre, *normal;
} section_plane;

static section_plane section_at(const metrics *g, double phi)
{
    section_plane sp = {.centre = g->centre, .normal = g->normal};
    for (int i = 0; i < 3; i++) {
        sp.d[i] = cos(phi) * g->e1[i] + sin(phi) * g->e2[i];
        sp.mp[i] = -sin(phi) * g->e1[i] + cos(phi) * g->e2[i];
    }
    return sp;
}

static void to_section(const section_plane *sp, const double *pt, double *sz)
{
    double r[3];
    vsub(pt, sp->centre, r);
    sz[0] = vdot(r, sp->d);
    sz[1] = vdot(r, sp->normal);
}

/* Point where the segment a-b crosses the section plane (side a <= 0 < b or
 * reverse), in section coordinates. */
static void crossing(const section_plane *sp, const double *xa, const double *xb, double sa, double sb,
                     double *sz)
{
    double t = sa / (sa - sb), q[3];
    for (int i = 0; i < 3; i++)
        q[i] = xa[i] + t * (xb[i] - xa[i]);
    to_section(sp, q, sz);
}

static void cut_triangles(const mesh *m, const double *x, int tag, const section_plane *sp,
                          section_points *pts)
{
    pts->n = 0;
    for (int t = 0; t < m->nt; t++) {
        if (m->tri_tag[t] != tag)
            continue;
        const int *v = m->tri + 3 * t;
        double side[3], r[3], seg[4];
        for (int k = 0; k < 3; k++) {
            vsub(x + 3 * v[k], sp->centre, r);
            side[k] = vdot(r, sp->mp);
        }
        int ncut = 0;
        for (int k = 0; k < 3 && ncut < 2; k++) {
            int a = k, b = (k + 1) % 3;
            if ((side[a] > 0.0) != (side[b] > 0.0))
                crossing(sp, x + 3 * v[a], x + 3 * v[b], side[a], side[b], seg + 2 * ncut++);
        }
        if (ncut < 2)
            continue;
        double len = hypot(seg[2] - seg[0], seg[3] - seg[1]);
        for (int e = 0; e < 2; e++) {
            pts->p[2 * pts->n] = seg[2 * e];
            pts->p[2 * pts->n + 1] = seg[2 * e + 1];
            pts->wt[pts->n++] = 0.5 * len;
        }
    }
}

/* The two points where the contact line crosses the section, outermost on
 * either side of the centre; 0 if a side has none. */
static int contact_points(const mesh *m, const double *x, const section_plane *sp, double neg[2],
                          double pos[2])
{
    int have_neg = 0, have_pos = 0;
    for (int k = 0; k < m->ncl; k++) {
        const double *xa = x + 3 * m->cl[k], *xb = x + 3 * m->cl[(k + 1) % m->ncl];
        double ra[3], rb[3], sz[2];
        vsub(xa, sp->centre, ra);
        vsub(xb, sp->centre, rb);
        double sa = vdot(ra, sp->mp), sb = vdot(rb, sp->mp);
        if ((sa > 0.0) == (sb > 0.0))
            continue;
        crossing(sp, xa, xb, sa, sb, sz);
        if (sz[0] > 0.0 && (!have_pos || sz[0] > pos[0])) {
            pos[0] = sz[0], pos[1] = sz[1], have_pos = 1;
        } else if (sz[0] <= 0.0 && (!have_neg || sz[0] < neg[0])) {
            neg[0] = sz[0], neg[1] = sz[1], have_neg = 1;
        }
    }
    return have_neg && have_pos;
}

/* Express the points in the chord frame: origin at the chord midpoint, u
 * along the chord, w perpendicular, towards the plane normal times wsign. */
static double to_chord_frame(section_points *pts, const double neg[2], const double pos[2], double wsign)
{
    double mid[2] = {0.5 * (neg[0] + pos[0]), 0.5 * (neg[1] + pos[1])};
    double u[2] = {pos[0] - neg[0], pos[1] - neg[1]}, c = 0.5 * hypot(u[0], u[1]);
    u[0] /= 2.0 * c;
    u[1] /= 2.0 * c;
    double w[2] = {-wsign * u[1], wsign * u[0]};   /* u rotated by +-90 deg, w.z has sign wsign */
    for (int i = 0; i < pts->n; i++) {
        double r[2] = {pts->p[2 * i] - mid[0], pts->p[2 * i + 1] - mid[1]};
        pts->p[2 * i] = r[0] * u[0] + r[1] * u[1];
        pts->p[2 * i + 1] = r[0] * w[0] + r[1] * w[1];
    }
    return c;
}

typedef struct section_fit {
    arc_fit upper, lower;
} section_fit;

/* Fits of the upper and lower part of the droplet in the section at azimuth
 * phi; returns 1 on success. */
static int fit_section(const mesh *m, const double *x, const metrics *g, double phi,
                       section_points *pts, section_fit *f)
{
    section_plane sp = section_at(g, phi);
    double neg[2], pos[2];
    if (!contact_points(m, x, &sp, neg, pos))
        return 0;
    cut_triangles(m, x, MESH_TAG_CAP, &sp, pts);
    double c = to_chord_frame(pts, neg, pos, 1.0);
    if (!(c > 0.0) || arc_fit_chord(pts->n, pts->p, pts->wt, c, &f->upper, NULL) != DS_OK)
        return 0;
    cut_triangles(m, x, MESH_TAG_BASE, &sp, pts);
    to_chord_frame(pts, neg, pos, -1.0);
    return arc_fit_chord(pts->n, pts->p, pts->wt, c, &f->lower, NULL) == DS_OK;
}

int metrics_cross_sections(const mesh *m, const double *x, int nsec, metrics *out, ds_err *err)
{
    section_points pts = {0};
    pts.p = malloc(4 * (size_t)m->nt * sizeof *pts.p);
    pts.wt = malloc(2 * (size_t)m->nt * sizeof *pts.wt);
    if (!pts.p || !pts.wt) {
        free(pts.p);
        free(pts.wt);
        return DS_FAIL(err, DS_ENUMERIC, "metrics: out of memory for %d triangles", m->nt);
    }
    double su = 0.0, sl = 0.0, sku = 0.0, skl = 0.0;
    int used = 0;
    section_fit f;
    for (int j = 0; j < nsec; j++) {
        if (!fit_section(m, x, out, M_PI * j / nsec, &pts, &f))
            continue;
        su += f.upper.opening;
        sl += f.lower.opening;
        sku += f.upper.kappa;
        skl += f.lower.kappa;
        used++;
    }
    int ok_x = fit_section(m, x, out, 0.0, &pts, &f);
    out->theta_u_x = ok_x ? f.upper.opening : NAN;
    out->theta_l_x = ok_x ? f.lower.opening : NAN;
    int ok_y = fit_section(m, x, out, 0.5 * M_PI, &pts, &f);
    out->theta_u_y = ok_y ? f.upper.opening : NAN;
    out->theta_l_y = ok_y ? f.lower.opening : NAN;
    free(pts.p);
    free(pts.wt);

    out->nsections_used = used;
    if (used == 0)
        return DS_FAIL(err, DS_ENUMERIC, "metrics: none of %d cross sections could be fitted", nsec);
    out->theta_u = su / used;
    out->theta_l = sl / used;
    out->theta_macro = out->theta_u + out->theta_l;
    out->kappa_upper = sku / used;
    out->kappa_lower = skl / used;
    out->R_upper = out->kappa_upper != 0.0 ? 1.0 / out->kappa_upper : INFINITY;
    out->R_lower = out->kappa_lower != 0.0 ? 1.0 / out->kappa_lower : INFINITY;
    double tx = out->theta_u_x + out->theta_l_x, ty = out->theta_u_y + out->theta_l_y;
    out->dtheta_rel = (tx - ty) / (0.5 * (tx + ty));   /* paper, Eq. of Fig. footprint (c) */
    return DS_OK;
}
