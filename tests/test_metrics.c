/* test_metrics.c -- the measurements of SPEC section 6 on droplets whose
 * answers are known: lens-shaped droplets made of two spherical caps glued
 * at a circular contact line (a spherical cap on a flat base is the case
 * theta_l = 0), built here in polar rings at several resolutions. */
#include "metrics.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define DEG (M_PI / 180.0)

/* ---- a lens-shaped droplet in polar rings ---- */

/* Ring j (1..nr) of a cap has 6j vertices at azimuths 2 pi k / 6j; ring 0 is
 * the apex.  Ring nr is the contact line, shared by cap and base. */
typedef struct lens {
    mesh m;
    double *x;
    int nr;
    double a, theta_u, theta_l;
    double jitter;       /* irregular mesh: random shifts of the vertices along the surfaces, */
    unsigned long seed;  /* in units of the ring spacing (0: the regular rings) */
} lens;

/* Uniform in [-1/2, 1/2), deterministic (a 64-bit linear congruential generator). */
static double jitter_draw(lens *L)
{
    L->seed = L->seed * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(L->seed >> 11) / 9007199254740992.0 - 0.5;
}

static int ring_size(int j) { return j == 0 ? 1 : 6 * j; }

static int cap_index(int j, int k) { return j == 0 ? 0 : 1 + 3 * j * (j - 1) + k % ring_size(j); }

static int base_index(const lens *L, int j, int k)
{
    int offset = 1 + 3 * L->nr * (L->nr + 1);
    return j == L->nr ? cap_index(j, k) : offset + cap_index(j, k);
}

/* Point at fraction rho of the arc from the apex of a spherical cap with
 * contact radius a and angle theta (theta = 0: flat disc), on the side sign. */
static void cap_point(double a, double theta, double rho, double phi, double sign, double *p)
{
    double r = a * rho, z = 0.0;
    if (theta > 0.0) {
        r = a * sin(rho * theta) / sin(theta);
        z = a * (cos(rho * theta) - cos(theta)) / sin(theta);
    }
    p[0] = r * cos(phi);
    p[1] = r * sin(phi);
    p[2] = sign * z;
}

static void add_tri(lens *L, int *nt, int a, int b, int c, int tag)
{
    int *t = L->m.tri + 3 * *nt;
    t[0] = a;
    if (tag == MESH_TAG_CAP) {
        t[1] = b, t[2] = c;
    } else {   /* the base faces -z: reverse to keep the normals outward */
        t[1] = c, t[2] = b;
    }
    L->m.tri_tag[(*nt)++] = tag;
}

/* Triangles between ring j-1 and ring j, walking both rings by azimuth. */
static void join_rings(lens *L, int *nt, int j, int tag)
{
    int nA = ring_size(j - 1), nB = ring_size(j), i = 0, k = 0;
#define IDX(jj, kk) (tag == MESH_TAG_CAP ? cap_index(jj, kk) : base_index(L, jj, kk))
    if (nA == 1) {
        for (k = 0; k < nB; k++)
            add_tri(L, nt, IDX(0, 0), IDX(j, k), IDX(j, k + 1), tag);
        return;
    }
    while (i < nA || k < nB) {
        if (k < nB && (i >= nA || (k + 1) * nA <= (i + 1) * nB)) {
            add_tri(L, nt, IDX(j - 1, i), IDX(j, k), IDX(j, k + 1), tag);
            k++;
        } else {
            add_tri(L, nt, IDX(j - 1, i), IDX(j, k), IDX(j - 1, i + 1), tag);
            i++;
        }
    }
#undef IDX
}

static void lens_build_jittered(lens *L, int nr, double a, double theta_u, double theta_l, double jitter)
{
    memset(L, 0, sizeof *L);
    L->nr = nr, L->a = a, L->theta_u = theta_u, L->theta_l = theta_l;
    L->jitter = jitter, L->seed = 12345;
    int ncap = 1 + 3 * nr * (nr + 1);
    mesh *m = &L->m;
    m->kind = MESH_DROPLET;
    m->nv = ncap + 1 + 3 * (nr - 1) * nr;
    m->nt = 2 * 6 * nr * nr;
    m->tri = malloc(3 * (size_t)m->nt * sizeof *m->tri);
    m->tri_tag = malloc((size_t)m->nt * sizeof *m->tri_tag);
    m->vclass = malloc((size_t)m->nv * sizeof *m->vclass);
    m->ncl = 6 * nr;
    m->cl = malloc((size_t)m->ncl * sizeof *m->cl);
    L->x = malloc(3 * (size_t)m->nv * sizeof *L->x);
    for (int j = 0; j <= nr; j++)
        for (int k = 0; k < ring_size(j); k++) {
            double phi = 2.0 * M_PI * (k + (j > 0) * jitter * jitter_draw(L)) / ring_size(j);
            double rho = (j + (j > 0 && j < nr) * jitter * jitter_draw(L)) / nr;
            cap_point(a, theta_u, rho, phi, 1.0, L->x + 3 * cap_index(j, k));
            m->vclass[cap_index(j, k)] = j == nr ? VTX_CONTACT : VTX_CAP;
            if (j < nr) {
                phi = 2.0 * M_PI * (k + (j > 0) * jitter * jitter_draw(L)) / ring_size(j);
                rho = (j + (j > 0) * jitter * jitter_draw(L)) / nr;
                cap_point(a, theta_l, rho, phi, -1.0, L->x + 3 * base_index(L, j, k));
                m->vclass[base_index(L, j, k)] = VTX_BASE;
            }
        }
    for (int k = 0; k < m->ncl; k++)
        m->cl[k] = cap_index(nr, k);
    int nt = 0;
    for (int j = 1; j <= nr; j++) {
        join_rings(L, &nt, j, MESH_TAG_CAP);
        join_rings(L, &nt, j, MESH_TAG_BASE);
    }
}

static void lens_build(lens *L, int nr, double a, double theta_u, double theta_l)
{
    lens_build_jittered(L, nr, a, theta_u, theta_l, 0.0);
}

static void lens_free(lens *L)
{
    free(L->m.tri);
    free(L->m.tri_tag);
    free(L->m.vclass);
    free(L->m.cl);
    free(L->x);
}

/* Rotate by angle about the unit axis (Rodrigues), then translate. */
static void move_rigidly(double *x, int nv, const double axis[3], double angle, const double shift[3])
{
    double c = cos(angle), s = sin(angle), R[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[i][j] = c * (i == j) + (1.0 - c) * axis[i] * axis[j];
    R[0][1] -= s * axis[2], R[0][2] += s * axis[1];
    R[1][0] += s * axis[2], R[1][2] -= s * axis[0];
    R[2][0] -= s * axis[1], R[2][1] += s * axis[0];
    for (int v = 0; v < nv; v++) {
        double p[3];
        for (int i = 0; i < 3; i++)
            p[i] = R[i][0] * x[3 * v] + R[i][1] * x[3 * v + 1] + R[i][2] * x[3 * v + 2] + shift[i];
        memcpy(x + 3 * v, p, sizeof p);
    }
}

/* ---- exact values of the lens ---- */

static double cap_height(double a, double theta) { return theta > 0.0 ? a * (1.0 - cos(theta)) / sin(theta) : 0.0; }

static double cap_curvature(double a, double theta) { return sin(theta) / a; }

static double cap_volume(double a, double theta)
{
    if (theta == 0.0)
        return 0.0;
    double R = a / sin(theta), h = cap_height(a, theta);
    return M_PI * h * h * (3.0 * R - h) / 3.0;
}

/* Errors of the measured lens against the exact one. */
typedef struct lens_errors {
    double h_u, h_l, theta_u, theta_l, kappa_u, kappa_l, theta_micro, radius, volume;
    double theta_vertex;   /* largest error of a single contact-line angle */
} lens_errors;

static double max_vertex_angle_error(const mesh *m, const double *x, double exact)
{
    contact_line_edges ce;
    if (contact_line_edges_init(m, &ce, NULL) != DS_OK)
        return INFINITY;
    double *theta = malloc((size_t)m->ncl * sizeof *theta), e = 0.0;
    contact_line_angles(m, &ce, x, theta);
    for (int k = 0; k < m->ncl; k++)
        e = fmax(e, fabs(theta[k] - exact));
    free(theta);
    contact_line_edges_free(&ce);
    return e;
}

static lens_errors lens_compare(const lens *L, const metrics *g)
{
    double a = L->a, tu = L->theta_u, tl = L->theta_l;
    lens_errors e = {
        .h_u = fabs(g->h_u - cap_height(a, tu)),
        .h_l = fabs(g->h_l - cap_height(a, tl)),
        .theta_u = fabs(g->theta_u - tu),
        .theta_l = fabs(g->theta_l - tl),
        .kappa_u = fabs(g->kappa_upper - cap_curvature(a, tu)) / cap_curvature(a, tu),
        .kappa_l = tl > 0.0 ? fabs(g->kappa_lower - cap_curvature(a, tl)) / cap_curvature(a, tl)
                            : fabs(g->kappa_lower),
        .theta_micro = fabs(g->theta_micro - (tu + tl)),
        .radius = fabs(g->contact_radius - a),
        .volume = rel_err(g->volume, cap_volume(a, tu) + cap_volume(a, tl)),
        .theta_vertex = max_vertex_angle_error(&L->m, L->x, tu + tl),
    };
    return e;
}

/* ---- tests ---- */

static void arc_fit_recovers_circles_and_lines(void)
{
    double worst = 0.0;
    int iters = 0;
    const double openings[] = {40 * DEG, 90 * DEG, 150 * DEG, -30 * DEG};
    for (int c = 0; c < 4; c++) {
        /* arc over the chord (-1,0)-(1,0) with opening angle t, 9 points */
        double t = openings[c], R = 1.0 / sin(fabs(t)), wc = -R * cos(fabs(t)) * (t > 0 ? 1 : -1);
        double p[18];
        for (int i = 0; i < 9; i++) {
            double a = (t > 0 ? 1 : -1) * (-fabs(t) + 2.0 * fabs(t) * i / 8.0);
            p[2 * i] = R * sin(a);
            p[2 * i + 1] = wc + (t > 0 ? R : -R) * cos(a);
        }
        arc_fit f;
        int rc = arc_fit_chord(9, p, NULL, 1.0, &f, NULL);
        double ek = fabs(f.kappa - (t > 0 ? 1 : -1) / R), et = fabs(f.opening - t);
        worst = fmax(worst, rc == DS_OK ? fmax(ek, et) : INFINITY);
        iters = iters > f.iterations ? iters : f.iterations;
    }
    check(worst < 1e-10, "arc_fit_recovers_exact_arcs",
          "openings 40, 90, 150, -30 deg: max error in kappa and angle %.2e (max %d iterations)", worst, iters);

    double line[14];
    for (int i = 0; i < 7; i++)
        line[2 * i] = -1.0 + i / 3.0, line[2 * i + 1] = 0.0;
    arc_fit f;
    int rc = arc_fit_chord(7, line, NULL, 1.0, &f, NULL);
    check(rc == DS_OK && f.kappa == 0.0 && f.opening == 0.0, "arc_fit_flat_section_is_a_line",
          "collinear points: kappa %.3e, opening %.3e", f.kappa, f.opening);
    for (int i = 0; i < 7; i++)
        line[2 * i + 1] = 1e-4 * (1.0 - line[2 * i] * line[2 * i]);   /* sagitta 1e-4 */
    rc = arc_fit_chord(7, line, NULL, 1.0, &f, NULL);
    double t_exact = 2.0 * atan(1e-4);   /* opening of the arc with sagitta s over half-chord 1 */
    check(rc == DS_OK && rel_err(f.opening, t_exact) < 1e-3, "arc_fit_nearly_flat_section",
          "sagitta 1e-4: opening %.6e (circle through the ends and apex %.6e)", f.opening, t_exact);
}

/* Measure the lens at resolutions nr = 4, 8, 16, print the errors, check the
 * finest and that they shrink under refinement. */
static void lens_converges(const char *name, double a, double tu, double tl, double jitter)
{
    const int levels[] = {4, 8, 16};
    lens_errors e[3];
    for (int l = 0; l < 3; l++) {
        lens L;
        lens_build_jittered(&L, levels[l], a, tu, tl, jitter);
        metrics g;
        ds_err err = {0};
        int rc = droplet_metrics(&L.m, L.x, NULL, &g, &err);
        if (rc != DS_OK)
            printf("   %s\n", err.msg);
        e[l] = lens_compare(&L, &g);
        printf("   %s nr=%2d ncl=%3d: |dh_u| %.2e |dh_l| %.2e |dtheta_u| %.2e |dtheta_l| %.2e "
               "dkappa_u %.2e dkappa_l %.2e |dtheta_micro| %.2e (max at a vertex %.2e) |da| %.2e "
               "dV %.2e (rad, rel)\n",
               name, levels[l], L.m.ncl, e[l].h_u, e[l].h_l, e[l].theta_u, e[l].theta_l,
               e[l].kappa_u, e[l].kappa_l, e[l].theta_micro, e[l].theta_vertex, e[l].radius,
               e[l].volume);
        lens_free(&L);
    }
    const lens_errors *f = &e[2];
    char nm[128];
    snprintf(nm, sizeof nm, "%s_recovers_heights_radius_volume", name);
    check(f->h_u < 1e-12 && f->h_l < 1e-12 && f->radius < 2e-3 && f->volume < 1e-2
              && e[2].volume < 0.3 * e[1].volume && e[1].volume < 0.3 * e[0].volume,
          nm, "nr=16: |dh_u| %.1e |dh_l| %.1e |da| %.2e; dV/V %.2e %.2e %.2e at nr=4,8,16", f->h_u,
          f->h_l, f->radius, e[0].volume, e[1].volume, f->volume);
    snprintf(nm, sizeof nm, "%s_recovers_macroscopic_angles", name);
    check(fmax(f->theta_u, f->theta_l) < 1e-3 && fmax(f->kappa_u, f->kappa_l) < 1e-3, nm,
          "nr=16: theta_u err %.2e, theta_l err %.2e rad, kappa rel err %.2e %.2e", f->theta_u,
          f->theta_l, f->kappa_u, f->kappa_l);
    snprintf(nm, sizeof nm, "%s_theta_micro_is_angle_between_caps", name);
    check(f->theta_micro < 1e-3 && e[2].theta_micro < 0.3 * e[1].theta_micro
              && e[1].theta_micro < 0.3 * e[0].theta_micro,
          nm, "errors %.3e %.3e %.3e rad at nr=4,8,16 (observed orders %.2f %.2f)",
          e[0].theta_micro, e[1].theta_micro, e[2].theta_micro, log2(e[0].theta_micro / e[1].theta_micro),
          log2(e[1].theta_micro / e[2].theta_micro));
    snprintf(nm, sizeof nm, "%s_vertex_angles_converge", name);
    check(e[2].theta_vertex < 2e-3 && e[2].theta_vertex < 0.4 * e[1].theta_vertex
              && e[1].theta_vertex < 0.4 * e[0].theta_vertex,
          nm, "max |theta_i - exact| %.3e %.3e %.3e rad at nr=4,8,16 (observed orders %.2f %.2f)",
          e[0].theta_vertex, e[1].theta_vertex, e[2].theta_vertex,
          log2(e[0].theta_vertex / e[1].theta_vertex), log2(e[1].theta_vertex / e[2].theta_vertex));
}

static void spherical_caps_on_flat_base(void)
{
    lens_converges("cap60", 1.0, 60 * DEG, 0.0, 0.0);
    lens_converges("cap90", 1.0, 90 * DEG, 0.0, 0.0);
    lens_converges("cap120", 1.0, 120 * DEG, 0.0, 0.0);
    lens L;
    lens_build(&L, 8, 1.0, 90 * DEG, 0.0);
    metrics g;
    droplet_metrics(&L.m, L.x, NULL, &g, NULL);
    check(g.theta_l == 0.0 && isinf(g.R_lower) && g.kappa_lower == 0.0, "flat_base_has_zero_angle",
          "theta_l %.3e, kappa_l %.3e, R_lower %g", g.theta_l, g.kappa_lower, g.R_lower);
    lens_free(&L);
}

/* Base-side normals nu and lengths of the contact line of a lens with base
 * angle theta_l; returns the max deviation of nu from the exact base tangent
 * (cos theta_l e_r + sin theta_l e_z) and sets *sum to the summed lengths. */
static double contact_line_normal_error(int nr, double tl, double *sum)
{
    lens L;
    lens_build(&L, nr, 1.0, 70 * DEG, tl);
    contact_line_edges ce;
    if (contact_line_edges_init(&L.m, &ce, NULL) != DS_OK) {
        lens_free(&L);
        return INFINITY;
    }
    int ncl = L.m.ncl;
    double *l = malloc((size_t)ncl * sizeof *l), *nu = malloc(3 * (size_t)ncl * sizeof *nu);
    contact_line_lengths(&L.m, L.x, l);
    contact_line_normals(&L.m, &ce, L.x, nu);
    double dev = 0.0;
    *sum = 0.0;
    for (int k = 0; k < ncl; k++) {
        const double *p = L.x + 3 * L.m.cl[k];
        double r = hypot(p[0], p[1]);
        double ex[3] = {cos(tl) * p[0] / r, cos(tl) * p[1] / r, sin(tl)};
        *sum += l[k];
        for (int i = 0; i < 3; i++)
            dev = fmax(dev, fabs(nu[3 * k + i] - ex[i]));
    }
    contact_line_edges_free(&ce);
    free(l);
    free(nu);
    lens_free(&L);
    return dev;
}

static void contact_line_geometry(void)
{
    lens L;
    lens_build(&L, 8, 1.0, 70 * DEG, 40 * DEG);
    contact_line_edges ce;
    ds_err err = {0};
    int rc = contact_line_edges_init(&L.m, &ce, &err);
    int nring = rc == DS_OK ? ce.ring_start[1] - ce.ring_start[0] : 0;
    check(rc == DS_OK, "contact_line_edges_found", "%s (cap-side ring of vertex 0: %d vertices)",
          rc == DS_OK ? "cap and base triangle on every edge" : err.msg, nring);
    if (rc == DS_OK)
        contact_line_edges_free(&ce);

    double sum, dflat = contact_line_normal_error(8, 0.0, &sum);
    double perimeter = 2.0 * 48 * sin(M_PI / 48);
    check(fabs(sum - perimeter) < 1e-12, "contact_line_lengths_sum_to_perimeter",
          "sum l_i %.12f, polygon perimeter %.12f", sum, perimeter);
    check(dflat < 1e-12, "contact_line_normals_radial_on_flat_base", "max |nu - e_r| %.2e", dflat);
    double d4 = contact_line_normal_error(4, 40 * DEG, &sum), d8 = contact_line_normal_error(8, 40 * DEG, &sum),
           d16 = contact_line_normal_error(16, 40 * DEG, &sum);
    check(d16 < 2e-3 && d16 < 0.5 * d8 && d8 < 0.5 * d4, "contact_line_normals_tangent_to_curved_base",
          "theta_l 40 deg: max |nu - exact base tangent| %.2e %.2e %.2e at nr=4,8,16 (ratios %.1f %.1f)",
          d4, d8, d16, d4 / d8, d8 / d16);

    /* a cap tag on a base triangle of the contact line is an input error */
    for (int t = 0; t < L.m.nt; t++) {
        int ncv = 0;
        for (int c = 0; c < 3; c++)
            ncv += L.m.vclass[L.m.tri[3 * t + c]] == VTX_CONTACT;
        if (L.m.tri_tag[t] == MESH_TAG_BASE && ncv == 2) {
            L.m.tri_tag[t] = MESH_TAG_CAP;
            break;
        }
    }
    rc = contact_line_edges_init(&L.m, &ce, &err);
    check(rc == DS_EINPUT, "contact_line_bad_tags_rejected", "status %d: %s", rc, err.msg);
    lens_free(&L);
}

/* The dynamics evaluate the angles every step: time them on a contact line
 * of 96 vertices (the coarse production mesh has fewer). */
static void contact_line_angles_are_cheap(void)
{
    lens L;
    lens_build(&L, 16, 1.0, 90 * DEG, 0.0);
    contact_line_edges ce;
    contact_line_edges_init(&L.m, &ce, NULL);
    double theta[96], nu[3 * 96], t0, t1, sum = 0.0;
    struct timespec ts;
    const int reps = 200;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    t0 = ts.tv_sec + 1e-9 * ts.tv_nsec;
    for (int r = 0; r < reps; r++) {
        contact_line_angles(&L.m, &ce, L.x, theta);
        contact_line_normals(&L.m, &ce, L.x, nu);
        sum += theta[r % 96];
    }
    clock_gettime(CLOCK_MONOTONIC, &ts);
    t1 = ts.tv_sec + 1e-9 * ts.tv_nsec;
    double us = 1e6 * (t1 - t0) / reps;
    /* timing is information only (shared, noisy machine): the check is the value */
    check(fabs(sum / reps - M_PI / 2) < 1e-3, "contact_line_angles_repeatable",
          "mean angle %.6f rad over %d calls (pi/2 = 1.570796); %.1f us per call (info)",
          sum / reps, reps, us);
    contact_line_edges_free(&ce);
    lens_free(&L);
}

static void lens_shapes(void)
{
    lens_converges("lens70_40", 1.0, 70 * DEG, 40 * DEG, 0.0);
    lens_converges("jittered_lens70_40", 1.0, 70 * DEG, 40 * DEG, 0.4);
    lens_converges("lens50_50", 1.0, 50 * DEG, 50 * DEG, 0.0);

    /* symmetric lens: the thick-lens maker's equation with R1 = R, R2 = -R */
    lens L;
    lens_build(&L, 16, 1.0, 50 * DEG, 50 * DEG);
    metrics g;
    droplet_metrics(&L.m, L.x, NULL, &g, NULL);
    double n = 1.46, R = 1.0 / sin(50 * DEG), h = 2.0 * cap_height(1.0, 50 * DEG);
    double f_exact = 1.0 / ((n - 1.0) * (2.0 / R - (n - 1.0) * h / (n * R * R)));
    check(rel_err(g.focal_length, f_exact) < 2e-3
              && rel_err(lens_focal_length(1 / R, 1 / R, h, n), f_exact) < 1e-14,
          "focal_length_of_symmetric_lens", "f %.6f, lens maker (exact R = %.4f, h = %.4f) %.6f, rel err %.2e",
          g.focal_length, R, h, f_exact, rel_err(g.focal_length, f_exact));
    lens_free(&L);
}

static void stretched_lens_is_anisotropic(void)
{
    lens L;
    lens_build(&L, 16, 1.0, 70 * DEG, 40 * DEG);
    for (int v = 0; v < L.m.nv; v++)
        L.x[3 * v] *= 1.1;
    metrics g;
    int rc = droplet_metrics(&L.m, L.x, NULL, &g, NULL);
    check(rc == DS_OK && fabs(g.aspect_ratio - 1.1) < 1e-12, "stretched_lens_aspect_ratio",
          "dx %.6f dy %.6f aspect %.12f (exact 1.1)", g.dx, g.dy, g.aspect_ratio);
    check(g.dtheta_rel < 0.0 && g.theta_u_x < g.theta_u_y && g.theta_l_x < g.theta_l_y,
          "stretched_lens_flatter_along_x",
          "theta_u x/y %.3f/%.3f, theta_l x/y %.3f/%.3f deg, dtheta_rel %.4f", g.theta_u_x / DEG,
          g.theta_u_y / DEG, g.theta_l_x / DEG, g.theta_l_y / DEG, g.dtheta_rel);
    lens_free(&L);
}

static void tilted_droplet_same_metrics(void)
{
    lens L;
    lens_build(&L, 8, 1.0, 70 * DEG, 40 * DEG);
    metrics g0, g1;
    droplet_metrics(&L.m, L.x, NULL, &g0, NULL);
    double axis[3] = {1.0, 2.0, 0.5}, shift[3] = {0.3, -0.7, 1.2}, s = sqrt(5.25);
    for (int i = 0; i < 3; i++)
        axis[i] /= s;
    move_rigidly(L.x, L.m.nv, axis, 25 * DEG, shift);
    int rc = droplet_metrics(&L.m, L.x, NULL, &g1, NULL);
    double dlen = fmax(fmax(fabs(g1.h_u - g0.h_u), fabs(g1.h_l - g0.h_l)),
                       fmax(fabs(g1.contact_radius - g0.contact_radius), fabs(g1.volume - g0.volume)));
    double dmicro = fabs(g1.theta_micro - g0.theta_micro);
    double dmacro = fmax(fabs(g1.theta_u - g0.theta_u), fabs(g1.theta_l - g0.theta_l));
    double dc = 0.0;
    for (int i = 0; i < 3; i++)
        dc = fmax(dc, fabs(g1.centre[i] - shift[i]));
    check(rc == DS_OK && dlen < 1e-12 && dmicro < 1e-12 && dc < 1e-12, "tilted_droplet_same_heights",
          "rotated 25 deg and shifted: max change of h_u, h_l, a, V %.1e, theta_micro %.1e, centre off %.1e",
          dlen, dmicro, dc);
    check(dmacro < 2e-3 && fabs(g1.aspect_ratio - g0.aspect_ratio) < 5e-3, "tilted_droplet_same_angles",
          "theta_u %.4f -> %.4f, theta_l %.4f -> %.4f deg (sections at other azimuths of the mesh), "
          "aspect %.4f -> %.4f",
          g0.theta_u / DEG, g1.theta_u / DEG, g0.theta_l / DEG, g1.theta_l / DEG, g0.aspect_ratio,
          g1.aspect_ratio);
    lens_free(&L);
}

/* A saddle-shaped warp z += eps (x^2 - y^2) makes the contact line
 * non-planar (z = eps cos 2 phi): the mean plane stays z = 0, the apex keeps
 * its height and the lowest points are the contact-line vertices at y = +-1. */
static void saddle_contact_line(void)
{
    lens L;
    lens_build(&L, 8, 1.0, 90 * DEG, 0.0);
    const double eps = 0.1;
    for (int v = 0; v < L.m.nv; v++)
        L.x[3 * v + 2] += eps * (L.x[3 * v] * L.x[3 * v] - L.x[3 * v + 1] * L.x[3 * v + 1]);
    metrics g;
    int rc = droplet_metrics(&L.m, L.x, NULL, &g, NULL);
    check(rc == DS_OK && g.nsections_used == 8 && fabs(g.normal[2] - 1.0) < 1e-12
              && fabs(g.h_u - 1.0) < 1e-12 && fabs(g.h_l - eps) < 1e-12,
          "saddle_contact_line_mean_plane",
          "%d sections, normal z %.12f, h_u %.12f (1), h_l %.12f (%.1f); theta_u x/y %.2f/%.2f deg, "
          "theta_micro %.2f deg",
          g.nsections_used, g.normal[2], g.h_u, g.h_l, eps, g.theta_u_x / DEG, g.theta_u_y / DEG,
          g.theta_micro / DEG);
    lens_free(&L);
}

static void droplet_without_contact_line(void)
{
    lens L;
    lens_build(&L, 4, 1.0, 90 * DEG, 0.0);
    int ncl = L.m.ncl;
    L.m.ncl = 0;
    metrics g;
    int rc = droplet_metrics(&L.m, L.x, NULL, &g, NULL);
    check(rc == DS_OK && isnan(g.theta_u) && isnan(g.h_u) && rel_err(g.volume, 2.0 * M_PI / 3.0) < 0.07,
          "free_drop_gets_only_volume", "status %d, volume %.4f (hemisphere 2 pi/3 at nr=4), theta_u %f",
          rc, g.volume, g.theta_u);
    L.m.ncl = ncl;
    lens_free(&L);
}

/* A square sheet [-2,2]^2 of n x n cells, heights z(x, y). */
static void sheet_build(mesh *s, double **xs, int n, double bump)
{
    memset(s, 0, sizeof *s);
    s->kind = MESH_SHEET;
    s->nv = (n + 1) * (n + 1);
    s->nt = 2 * n * n;
    s->tri = malloc(3 * (size_t)s->nt * sizeof *s->tri);
    s->tri_tag = malloc((size_t)s->nt * sizeof *s->tri_tag);
    *xs = malloc(3 * (size_t)s->nv * sizeof **xs);
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++) {
            double *p = *xs + 3 * (j * (n + 1) + i);
            p[0] = -2.0 + 4.0 * i / n;
            p[1] = -2.0 + 4.0 * j / n;
            p[2] = -bump * exp(-(p[0] * p[0] + p[1] * p[1]));
        }
    int t = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            int v = j * (n + 1) + i, q[6] = {v, v + 1, v + n + 2, v, v + n + 2, v + n + 1};
            memcpy(s->tri + 3 * t, q, sizeof q);
            s->tri_tag[t++] = MESH_TAG_SHEET;
            s->tri_tag[t++] = MESH_TAG_SHEET;
        }
}

/* T = a I + b e e per triangle, e the horizontal radial direction at the
 * centroid, made tangent to the triangle if tangent. */
static void synthetic_stress(const mesh *s, const double *xs, double a, double b, int tangent, double *T)
{
    for (int t = 0; t < s->nt; t++) {
        const double *p0 = xs + 3 * s->tri[3 * t], *p1 = xs + 3 * s->tri[3 * t + 1], *p2 = xs + 3 * s->tri[3 * t + 2];
        double g[3], e[3], u[3], w[3], n[3];
        for (int i = 0; i < 3; i++) {
            g[i] = (p0[i] + p1[i] + p2[i]) / 3.0;
            u[i] = p1[i] - p0[i];
            w[i] = p2[i] - p0[i];
        }
        n[0] = u[1] * w[2] - u[2] * w[1], n[1] = u[2] * w[0] - u[0] * w[2], n[2] = u[0] * w[1] - u[1] * w[0];
        double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), r = hypot(g[0], g[1]);
        e[0] = g[0] / r, e[1] = g[1] / r, e[2] = 0.0;
        if (tangent) {
            double pe = (e[0] * n[0] + e[1] * n[1]) / (nn * nn), en;
            for (int i = 0; i < 3; i++)
                e[i] -= pe * n[i];
            en = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
            for (int i = 0; i < 3; i++)
                e[i] /= en;
        }
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                T[9 * t + 3 * i + j] = a * (i == j) + b * e[i] * e[j];
    }
}

static void stress_profile_recovers_synthetic_field(void)
{
    const double a = 0.7, b = 0.25, centre[3] = {0, 0, 0};
    const int nbins = 8;
    for (int curved = 0; curved < 2; curved++) {
        mesh s;
        double *xs, r[8], trr[8], tpp[8], area[8], total_area = 0.0;
        int count[8], total = 0;
        sheet_build(&s, &xs, 40, curved ? 0.3 : 0.0);
        double *T = malloc(9 * (size_t)s.nt * sizeof *T);
        synthetic_stress(&s, xs, a, b, curved, T);
        stress_profile(&s, xs, T, centre, nbins, 2.0, r, trr, tpp, area, count);
        double err_rr = 0.0, err_pp = 0.0;
        for (int k = 0; k < nbins; k++) {
            err_rr = fmax(err_rr, fabs(trr[k] - (a + b)));
            err_pp = fmax(err_pp, fabs(tpp[k] - a));
            total += count[k];
            total_area += area[k];
        }
        printf("   %s sheet: r %.3f..%.3f, T_rr(0) %.6f, T_phiphi(0) %.6f, %d triangles of area %.4f in bins\n",
               curved ? "curved" : "flat", r[0], r[nbins - 1], trr[0], tpp[0], total, total_area);
        if (curved)
            check(err_rr < 1e-12 && err_pp < 1e-2, "stress_profile_curved_sheet",
                  "T = a I + b e_r~ e_r~ (a %.2f, b %.2f): max |T_rr - (a+b)| %.1e, max |T_phiphi - a| %.1e",
                  a, b, err_rr, err_pp);
        else
            check(err_rr < 1e-12 && err_pp < 1e-12, "stress_profile_recovers_a_and_a_plus_b",
                  "T = a I + b e_r e_r (a %.2f, b %.2f): max |T_rr - (a+b)| %.1e, max |T_phiphi - a| %.1e",
                  a, b, err_rr, err_pp);
        free(T);
        free(xs);
        free(s.tri);
        free(s.tri_tag);
    }
}

/* The committed droplet meshes (hemisphere of contact radius 1 on a flat
 * base, made by gmsh) measured as they are read. */
static void production_meshes_are_hemispheres(void)
{
    const char *path[2] = {"meshes/drop_coarse.msh", "meshes/drop_fine.msh"};
    for (int i = 0; i < 2; i++) {
        mesh m;
        ds_err err = {0};
        metrics g;
        int rc = mesh_read_msh(path[i], MESH_DROPLET, &m, &err);
        if (rc == DS_OK)
            rc = droplet_metrics(&m, m.x0, NULL, &g, &err);
        double eh = rc == DS_OK ? fabs(g.h_u - 1.0) + fabs(g.h_l) : INFINITY;
        double ea = rc == DS_OK ? fmax(fabs(g.theta_u - M_PI / 2), fabs(g.theta_l)) : INFINITY;
        double em = rc == DS_OK ? fabs(g.theta_micro - M_PI / 2) : INFINITY;
        double ev = rc == DS_OK ? max_vertex_angle_error(&m, m.x0, M_PI / 2) : INFINITY;
        char nm[64];
        snprintf(nm, sizeof nm, "%s_mesh_is_a_hemisphere", i ? "fine" : "coarse");
        check(rc == DS_OK && eh < 1e-3 && ea < (i ? 1e-3 : 3e-3) && em < (i ? 1e-3 : 1e-2)
                  && ev < (i ? 5e-3 : 1.5e-2) && fabs(g.aspect_ratio - 1.0) < 1e-2,
              nm, "%s (ncl %d): theta_u %.3f theta_l %.3f theta_micro %.3f deg (worst vertex off by %.3f), "
              "h_u %.5f h_l %.1e a %.5f aspect %.5f V/V0 %.5f, %d sections",
              rc == DS_OK ? path[i] : err.msg, m.ncl, g.theta_u / DEG, g.theta_l / DEG, g.theta_micro / DEG,
              ev / DEG, g.h_u, g.h_l, g.contact_radius, g.aspect_ratio, g.volume / (2 * M_PI / 3),
              g.nsections_used);
        mesh_free(&m);
    }
}

/* The same lens through mesh_from_arrays (topology, classes and contact line
 * found by the mesh module) gives the same measurements. */
static void metrics_on_validated_mesh(void)
{
    lens L;
    lens_build(&L, 8, 1.0, 70 * DEG, 40 * DEG);
    mesh m;
    ds_err err = {0};
    int rc = mesh_from_arrays(&m, MESH_DROPLET, L.m.nv, L.x, L.m.nt, L.m.tri, L.m.tri_tag, &err);
    metrics g0, g1;
    droplet_metrics(&L.m, L.x, NULL, &g0, NULL);
    if (rc == DS_OK)
        rc = droplet_metrics(&m, L.x, NULL, &g1, &err);
    double d = rc == DS_OK ? fmax(fmax(fabs(g1.theta_u - g0.theta_u), fabs(g1.theta_l - g0.theta_l)),
                                  fmax(fabs(g1.theta_micro - g0.theta_micro), fabs(g1.h - g0.h)))
                           : INFINITY;
    check(rc == DS_OK && m.ncl == L.m.ncl && d < 1e-12, "metrics_on_mesh_from_arrays",
          "status %d (%s), ncl %d vs %d, max difference %.1e", rc, rc == DS_OK ? "ok" : err.msg,
          rc == DS_OK ? m.ncl : -1, L.m.ncl, d);
    mesh_free(&m);
    lens_free(&L);
}

int main(void)
{
    arc_fit_recovers_circles_and_lines();
    contact_line_geometry();
    contact_line_angles_are_cheap();
    spherical_caps_on_flat_base();
    lens_shapes();
    stretched_lens_is_anisotropic();
    tilted_droplet_same_metrics();
    saddle_contact_line();
    droplet_without_contact_line();
    stress_profile_recovers_synthetic_field();
    metrics_on_validated_mesh();
    production_meshes_are_hemispheres();
    return test_summary();
}
