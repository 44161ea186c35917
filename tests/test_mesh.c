/* test_mesh.c -- the committed meshes, the gmsh reader, topology and
 * geometry (src/mesh.c, src/msh_read.c).  Run from the repository root. */
#include "mesh.h"
#include "testutil.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct expected {
    const char *path;
    int kind, nv, nt;
} expected;

/* Counts of the committed meshes (meshes/generate.sh). */
static const expected meshes[] = {
    {"meshes/drop_coarse.msh", MESH_DROPLET, 306, 608},  {"meshes/drop_fine.msh", MESH_DROPLET, 1218, 2432},
    {"meshes/sheet_coarse.msh", MESH_SHEET, 514, 946},   {"meshes/sheet_fine.msh", MESH_SHEET, 1973, 3784},
    {"meshes/sphere_1.msh", MESH_DROPLET, 100, 196},     {"meshes/sphere_2.msh", MESH_DROPLET, 394, 784},
    {"meshes/sphere_3.msh", MESH_DROPLET, 1570, 3136},
    /* graded toward the contact line (sheet_graded.geo, h_cl 0.1 .. 0.0125) */
    {"meshes/sheet_g1.msh", MESH_SHEET, 916, 1750},      {"meshes/sheet_g2.msh", MESH_SHEET, 2316, 4550},
    {"meshes/sheet_g3.msh", MESH_SHEET, 6810, 13538},    {"meshes/sheet_g4.msh", MESH_SHEET, 22554, 45026},
    /* the same, at most 0.1 under the whole base (lci = 0.1) */
    {"meshes/sheet_g1i.msh", MESH_SHEET, 1071, 2060},    {"meshes/sheet_g2i.msh", MESH_SHEET, 2409, 4736},
    {"meshes/sheet_g3i.msh", MESH_SHEET, 6878, 13674},   {"meshes/sheet_g4i.msh", MESH_SHEET, 22671, 45260},
};

static int read_or_report(const char *path, int kind, mesh *m)
{
    ds_err err = {0};
    int rc = mesh_read_msh(path, kind, m, &err);
    if (rc != DS_OK)
        printf("  %s\n", err.msg);
    return rc == DS_OK;
}

static int are_neighbours(const mesh *m, int a, int b)
{
    for (int i = m->vv_start[a]; i < m->vv_start[a + 1]; i++)
        if (m->vv_list[i] == b)
            return 1;
    return 0;
}

static double loop_area_xy(const mesh *m, const int *loop, int n)
{
    double a = 0.0;
    for (int i = 0; i < n; i++) {
        const double *p = m->x0 + 3 * loop[i], *q = m->x0 + 3 * loop[(i + 1) % n];
        a += p[0] * q[1] - q[0] * p[1];
    }
    return 0.5 * a;
}

static int loop_is_closed(const mesh *m, const int *loop, int n)
{
    for (int i = 0; i < n; i++)
        if (!are_neighbours(m, loop[i], loop[(i + 1) % n]))
            return 0;
    return n >= 3;
}

static void every_mesh_reads(void)
{
    for (size_t i = 0; i < sizeof meshes / sizeof meshes[0]; i++) {
        const expected *e = &meshes[i];
        mesh m;
        char name[96];
        snprintf(name, sizeof name, "reads_%s", strrchr(e->path, '/') + 1);
        if (!check(read_or_report(e->path, e->kind, &m), name, "%s", e->path))
            continue;
        int euler = m.nv - m.ne + m.nt, want_euler = e->kind == MESH_DROPLET ? 2 : 1;
        snprintf(name, sizeof name, "counts_%s", strrchr(e->path, '/') + 1);
        check(m.nv == e->nv && m.nt == e->nt && euler == want_euler, name,
              "%d vertices (want %d), %d triangles (want %d), %d edges, V-E+F = %d (want %d)", m.nv, e->nv, m.nt,
              e->nt, m.ne, euler, want_euler);
        double amin = mesh_min_angle_deg(&m, m.x0);
        snprintf(name, sizeof name, "quality_%s", strrchr(e->path, '/') + 1);
        check(amin > 25.0, name, "mean edge %.4f, mean nearest neighbour %.4f, min angle %.1f deg (> 25)",
              mesh_mean_edge(&m, m.x0), mesh_mean_nearest_neighbour(&m, m.x0), amin);
        mesh_free(&m);
    }
}

/* Cap normals point away from the centre, base normals along -z. */
static void droplet_is_outward(void)
{
    mesh m;
    if (!read_or_report("meshes/drop_coarse.msh", MESH_DROPLET, &m))
        return;
    double *n = malloc((size_t)3 * m.nt * sizeof(double));
    int bad = 0, ncap = 0, nbase = 0;
    mesh_tri_normals(&m, m.x0, n, NULL);
    for (int t = 0; t < m.nt; t++) {
        double c[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++)
                c[d] += m.x0[3 * m.tri[3 * t + k] + d] / 3.0;
        if (m.tri_tag[t] == MESH_TAG_BASE) {
            nbase++;
            bad += n[3 * t + 2] > -1.0 + 1e-12;
        } else {
            ncap++;
            bad += c[0] * n[3 * t] + c[1] * n[3 * t + 1] + c[2] * n[3 * t + 2] <= 0.0;
        }
    }
    check(bad == 0 && ncap > 0 && nbase > 0, "droplet_normals_outward",
          "%d cap and %d base triangles, %d pointing inward", ncap, nbase, bad);
    free(n);
    mesh_free(&m);
}

static void droplet_volume_converges(void)
{
    const double v0 = 2.0 * M_PI / 3.0;
    double ev[2], ecap[2], ebase[2];
    const char *path[2] = {"meshes/drop_coarse.msh", "meshes/drop_fine.msh"};
    for (int l = 0; l < 2; l++) {
        mesh m;
        if (!read_or_report(path[l], MESH_DROPLET, &m))
            return;
        ev[l] = rel_err(mesh_volume(&m, m.x0), v0);
        ecap[l] = rel_err(mesh_area(&m, m.x0, MESH_TAG_CAP), 2.0 * M_PI);
        ebase[l] = rel_err(mesh_area(&m, m.x0, MESH_TAG_BASE), M_PI);
        mesh_free(&m);
    }
    check(ev[1] < ev[0] && ev[0] < 0.02, "droplet_volume_vs_2pi_over_3",
          "relative error coarse %.3e, fine %.3e, ratio %.2f (4 for second order)", ev[0], ev[1], ev[0] / ev[1]);
    check(ecap[1] < ecap[0] && ebase[1] < ebase[0], "droplet_areas_vs_2pi_and_pi",
          "cap error %.3e -> %.3e, base error %.3e -> %.3e", ecap[0], ecap[1], ebase[0], ebase[1]);
}

static void sphere_converges(void)
{
    const char *path[3] = {"meshes/sphere_1.msh", "meshes/sphere_2.msh", "meshes/sphere_3.msh"};
    double ea[3], ev[3], h[3];
    for (int l = 0; l < 3; l++) {
        mesh m;
        if (!read_or_report(path[l], MESH_DROPLET, &m))
            return;
        h[l] = mesh_mean_edge(&m, m.x0);
        ea[l] = rel_err(mesh_area(&m, m.x0, -1), 4.0 * M_PI);
        ev[l] = rel_err(mesh_volume(&m, m.x0), 4.0 * M_PI / 3.0);
        mesh_free(&m);
    }
    double pa1 = log(ea[0] / ea[1]) / log(h[0] / h[1]), pa2 = log(ea[1] / ea[2]) / log(h[1] / h[2]);
    double pv1 = log(ev[0] / ev[1]) / log(h[0] / h[1]), pv2 = log(ev[1] / ev[2]) / log(h[1] / h[2]);
    check(pa2 > 1.8 && pa2 < 2.2, "sphere_area_second_order",
          "h %.4f %.4f %.4f, error vs 4pi %.3e %.3e %.3e, observed order %.2f %.2f", h[0], h[1], h[2], ea[0],
          ea[1], ea[2], pa1, pa2);
    check(pv2 > 1.8 && pv2 < 2.2, "sphere_volume_second_order",
          "error vs 4pi/3 %.3e %.3e %.3e, observed order %.2f %.2f", ev[0], ev[1], ev[2], pv1, pv2);
}

static void contact_line_is_ccw_unit_circle(const char *path, int ncl_expected)
{
    mesh m;
    if (!read_or_report(path, MESH_DROPLET, &m))
        return;
    double zmax = 0.0, rdev = 0.0;
    for (int i = 0; i < m.ncl; i++) {
        const double *p = m.x0 + 3 * m.cl[i];
        zmax = fmax(zmax, fabs(p[2]));
        rdev = fmax(rdev, fabs(hypot(p[0], p[1]) - 1.0));
    }
    int ncontact = 0, base_off_plane = 0;
    for (int v = 0; v < m.nv; v++) {
        ncontact += m.vclass[v] == VTX_CONTACT;
        base_off_plane += m.vclass[v] == VTX_BASE && fabs(m.x0[3 * v + 2]) > 1e-12;
    }
    double area = loop_area_xy(&m, m.cl, m.ncl);
    char name[96];
    snprintf(name, sizeof name, "contact_line_%s", strrchr(path, '/') + 1);
    check(m.ncl == ncl_expected && ncontact == m.ncl && loop_is_closed(&m, m.cl, m.ncl) && area > 0 &&
              zmax < 1e-12 && rdev < 1e-12 && base_off_plane == 0,
          name,
          "%d vertices (want %d, %d classed contact), closed loop %d, xy area %.4f (> 0: ccw; pi = %.4f), "
          "max |z| %.1e, max |r-1| %.1e",
          m.ncl, ncl_expected, ncontact, loop_is_closed(&m, m.cl, m.ncl), area, M_PI, zmax, rdev);
    mesh_free(&m);
}

static void sheet_boundary_is_the_square(const char *path, int nbnd_expected)
{
    mesh m;
    if (!read_or_report(path, MESH_SHEET, &m))
        return;
    double off = 0.0;
    for (int i = 0; i < m.nbnd; i++) {
        const double *p = m.x0 + 3 * m.bnd[i];
        off = fmax(off, fabs(fmax(fabs(p[0]), fabs(p[1])) - 2.0));
    }
    double *n = malloc((size_t)3 * m.nt * sizeof(double)), nzmin = 1.0;
    mesh_tri_normals(&m, m.x0, n, NULL);
    for (int t = 0; t < m.nt; t++)
        nzmin = fmin(nzmin, n[3 * t + 2]);
    free(n);
    double area = loop_area_xy(&m, m.bnd, m.nbnd);
    char name[96];
    snprintf(name, sizeof name, "sheet_boundary_%s", strrchr(path, '/') + 1);
    check(m.nbnd == nbnd_expected && loop_is_closed(&m, m.bnd, m.nbnd) && off < 1e-12 &&
              fabs(area - 16.0) < 1e-9 && nzmin > 1.0 - 1e-12,
          name, "%d vertices (want %d), max distance from the square's edges %.1e, loop area %.6f (16), "
          "min normal z %.6f (+1)",
          m.nbnd, nbnd_expected, off, area, nzmin);
    mesh_free(&m);
}

/* Central differences of f at x along every coordinate, against g;
 * returns ||g - g_fd|| / ||g||. */
static double gradient_error(const mesh *m, double *x, const double *g, int tag, int volume)
{
    const double h = 1e-6;
    double num = 0.0, den = 0.0;
    for (int i = 0; i < 3 * m->nv; i++) {
        double xi = x[i];
        x[i] = xi + h;
        double fp = volume ? mesh_volume(m, x) : mesh_area(m, x, tag);
        x[i] = xi - h;
        double fm = volume ? mesh_volume(m, x) : mesh_area(m, x, tag);
        x[i] = xi;
        double fd = (fp - fm) / (2.0 * h);
        num += (g[i] - fd) * (g[i] - fd);
        den += g[i] * g[i];
    }
    return sqrt(num / den);
}

static void gradients_match_finite_differences(void)
{
    mesh m;
    if (!read_or_report("meshes/drop_coarse.msh", MESH_DROPLET, &m))
        return;
    /* a reproducible random perturbation of 5 % of the edge length, so no
     * symmetry of the mesh hides an error */
    double *x = malloc((size_t)3 * m.nv * sizeof(double)), *g = malloc((size_t)3 * m.nv * sizeof(double));
    uint64_t s = 12345;
    double amp = 0.05 * mesh_mean_edge(&m, m.x0);
    for (int i = 0; i < 3 * m.nv; i++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        x[i] = m.x0[i] + amp * ((double)(s >> 11) / 9007199254740992.0 - 0.5);
    }
    mesh_area_gradient(&m, x, -1, g);
    double ea = gradient_error(&m, x, g, -1, 0);
    mesh_area_gradient(&m, x, MESH_TAG_CAP, g);
    double ec = gradient_error(&m, x, g, MESH_TAG_CAP, 0);
    mesh_volume_gradient(&m, x, g);
    double ev = gradient_error(&m, x, g, -1, 1);
    check(ea < 1e-6, "area_gradient_vs_finite_differences", "relative error %.2e (< 1e-6)", ea);
    check(ec < 1e-6, "cap_area_gradient_vs_finite_differences", "relative error %.2e (< 1e-6)", ec);
    check(ev < 1e-6, "volume_gradient_vs_finite_differences", "relative error %.2e (< 1e-6)", ev);

    /* dual areas partition the area; vertex normals of the sphere are radial */
    double *A = malloc((size_t)m.nv * sizeof(double)), sum = 0.0;
    mesh_vertex_areas(&m, x, A);
    for (int v = 0; v < m.nv; v++)
        sum += A[v];
    check(rel_err(sum, mesh_area(&m, x, -1)) < 1e-13, "dual_areas_sum_to_area", "sum %.12f, area %.12f", sum,
          mesh_area(&m, x, -1));
    free(A);
    free(x);
    free(g);
    mesh_free(&m);
}

/* Largest angle (deg) between the area-weighted vertex normal and the
 * radius on a sphere mesh; -1 if the mesh does not read. */
static double worst_normal_angle(const char *path)
{
    mesh m;
    if (!read_or_report(path, MESH_DROPLET, &m))
        return -1.0;
    double *n = malloc((size_t)3 * m.nv * sizeof(double)), worst = 0.0;
    mesh_vertex_normals(&m, m.x0, n);
    for (int v = 0; v < m.nv; v++) {
        const double *p = m.x0 + 3 * v, *q = n + 3 * v;
        double c = (p[0] * q[0] + p[1] * q[1] + p[2] * q[2]) / sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        worst = fmax(worst, acos(fmin(1.0, c)) * 180.0 / M_PI);
    }
    free(n);
    mesh_free(&m);
    return worst;
}

/* Area-weighted normals are first-order accurate on irregular meshes: the
 * worst deviation from the radius should roughly halve per refinement. */
static void sphere_vertex_normals_are_radial(void)
{
    double w2 = worst_normal_angle("meshes/sphere_2.msh"), w3 = worst_normal_angle("meshes/sphere_3.msh");
    check(w3 >= 0 && w2 > 1.5 * w3 && w3 < 2.0, "sphere_vertex_normals_radial",
          "largest angle to the radius %.3f deg (sphere_2), %.3f deg (sphere_3)", w2, w3);
}

/* Same mesh up to vertex numbering: vertices matched by exact coordinates,
 * triangles by their vertex cycle (orientation kept) and tag. */
static int same_mesh(const mesh *a, const mesh *b)
{
    if (a->nv != b->nv || a->nt != b->nt)
        return 0;
    int *map = malloc((size_t)a->nv * sizeof(int)), ok = 1;
    for (int i = 0; i < a->nv && ok; i++) {
        map[i] = -1;
        for (int j = 0; j < b->nv && map[i] < 0; j++)
            if (!memcmp(a->x0 + 3 * i, b->x0 + 3 * j, 3 * sizeof(double)))
                map[i] = j;
        ok = map[i] >= 0;
    }
    for (int t = 0; t < a->nt && ok; t++) {
        int found = 0;
        for (int u = 0; u < b->nt && !found; u++)
            for (int r = 0; r < 3 && !found; r++)
                found = a->tri_tag[t] == b->tri_tag[u] && map[a->tri[3 * t]] == b->tri[3 * u + r] &&
                        map[a->tri[3 * t + 1]] == b->tri[3 * u + (r + 1) % 3] &&
                        map[a->tri[3 * t + 2]] == b->tri[3 * u + (r + 2) % 3];
        ok = found;
    }
    free(map);
    return ok;
}

static void format_41_reads_like_22(void)
{
    mesh a, b;
    if (!read_or_report("meshes/drop_coarse.msh", MESH_DROPLET, &a))
        return;
    if (read_or_report("tests/data/drop_coarse_v41.msh", MESH_DROPLET, &b)) {
        check(same_mesh(&a, &b) && a.ncl == b.ncl, "msh41_reads_like_msh22",
              "2.2: %d vertices %d triangles %d on the contact line; 4.1: %d %d %d", a.nv, a.nt, a.ncl, b.nv, b.nt,
              b.ncl);
        mesh_free(&b);
    } else {
        check(0, "msh41_reads_like_msh22", "tests/data/drop_coarse_v41.msh did not read");
    }
    mesh_free(&a);
}

/* A tetrahedron given inward and a sheet given clockwise are flipped. */
static void inward_meshes_are_flipped(void)
{
    const double x[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const int inward[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    mesh m;
    ds_err err = {0};
    int rc = mesh_from_arrays(&m, MESH_DROPLET, 4, x, 4, inward, NULL, &err);
    check(rc == DS_OK && fabs(mesh_volume(&m, m.x0) - 1.0 / 6.0) < 1e-15 && m.tri_tag[0] == MESH_TAG_CAP &&
              m.ncl == 0,
          "inward_droplet_is_flipped", "rc %d, volume %.6f (1/6), %s", rc, rc == DS_OK ? mesh_volume(&m, m.x0) : 0.0,
          rc == DS_OK ? "untagged triangles are cap" : err.msg);
    if (rc == DS_OK)
        mesh_free(&m);
    const double sq[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const int cw[6] = {0, 2, 1, 0, 3, 2};
    rc = mesh_from_arrays(&m, MESH_SHEET, 4, sq, 2, cw, NULL, &err);
    double n[6] = {0};
    if (rc == DS_OK)
        mesh_tri_normals(&m, m.x0, n, NULL);
    check(rc == DS_OK && n[2] > 0 && n[5] > 0 && m.nbnd == 4, "clockwise_sheet_is_flipped",
          "rc %d, normal z %.1f %.1f, %d boundary vertices", rc, n[2], n[5], rc == DS_OK ? m.nbnd : 0);
    if (rc == DS_OK)
        mesh_free(&m);
}

int main(void)
{
    every_mesh_reads();
    droplet_is_outward();
    droplet_volume_converges();
    sphere_converges();
    contact_line_is_ccw_unit_circle("meshes/drop_coarse.msh", 32);
    contact_line_is_ccw_unit_circle("meshes/drop_fine.msh", 64);
    sheet_boundary_is_the_square("meshes/sheet_coarse.msh", 80);
    sheet_boundary_is_the_square("meshes/sheet_fine.msh", 160);
    sheet_boundary_is_the_square("meshes/sheet_g2.msh", 80);
    sheet_boundary_is_the_square("meshes/sheet_g4.msh", 80);
    gradients_match_finite_differences();
    sphere_vertex_normals_are_radial();
    format_41_reads_like_22();
    inward_meshes_are_flipped();
    return test_summary();
}
