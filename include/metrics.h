/* metrics.h -- the measurements of SPEC section 6 on a droplet mesh (and the
 * stress profiles on a sheet mesh), evaluated on current positions x.
 *
 * Only these fields of struct mesh are read: nv, nt, tri, tri_tag, vclass,
 * ncl, cl (no topology), so the module works on any droplet mesh whose
 * triangles are tagged MESH_TAG_CAP (liquid-gas) / MESH_TAG_BASE (wetted
 * base), oriented outward, with the contact line cl ordered counter-clockwise
 * seen from the cap side.  All angles are in radians.
 *
 * Geometry of the measurements (paper, Sect. Results, "Clamped elastic
 * sheet"): the contact line defines a mean plane (least squares through the
 * contact-line vertices, normal pointing towards the cap).  Heights are
 * measured along its normal, cross sections are vertical planes (containing
 * the normal) through the contact-line centre, and the in-plane frame
 * (e1, e2) has e1 along the global x axis projected on the plane, so that
 * "along x" and "along y" keep their meaning for the uniaxial protocol.
 */
#ifndef DS_METRICS_H
#define DS_METRICS_H

#include "contact_line.h"
#include "mesh.h"

/* ---- circle fits to cross sections (metrics_fit.c) ---- */

/* A circular arc fitted to points of one cross section, given in the chord
 * frame of that section: the contact points at (-c, 0) and (c, 0), the arc
 * expected on the side w > 0. */
typedef struct arc_fit {
    double kappa;     /* signed curvature, > 0 when the arc bulges towards +w, 0 for a line */
    double opening;   /* opening angle between chord and arc at the chord ends: cos = -w_centre kappa,
                         signed like kappa (0 for a line along the chord) */
    double rms;       /* weighted rms geometric distance of the points from the circle */
    int iterations;   /* Gauss-Newton iterations used */
} arc_fit;

/* Fit a circle to n points (u_i, w_i) = p[2i], p[2i+1] with weights wt[i]
 * (NULL: equal) in the chord frame of half-chord c > 0: the algebraic (Kasa)
 * least-squares circle as the start, then Gauss-Newton on the geometric
 * distances with the curvature parametrisation of Karimaki (curvature,
 * distance of closest approach, direction), which stays regular through
 * zero curvature, so a flat base gives kappa = 0 and opening = 0 (|kappa c|
 * below 1e-12 counts as flat).
 * DS_ENUMERIC if n < 3 or the data are not finite. */
int arc_fit_chord(int n, const double *p, const double *wt, double c, arc_fit *out, ds_err *err);

/* ---- the droplet measurements of SPEC section 6 ---- */

typedef struct metrics_opts {
    int nsections;   /* vertical cross sections through the centre at azimuths pi j / nsections,
                        j = 0..nsections-1 (each covers two opposite half-planes); default 8 */
    double n_lens;   /* refractive index for the focal length; default 1.46 */
} metrics_opts;

void metrics_opts_default(metrics_opts *o);

typedef struct metrics {
    /* mean plane of the contact line */
    double centre[3];         /* length-weighted centroid of the contact line */
    double normal[3];         /* unit normal of the least-squares plane, towards the cap */
    double e1[3], e2[3];      /* in-plane frame, e1 ~ global x, e2 = normal x e1 */
    /* heights (SPEC 6) */
    double h_l;               /* depth of the lowest droplet point below the plane */
    double h_u;               /* height of the highest droplet point above the plane */
    double h;                 /* h_l + h_u */
    /* macroscopic angles from circle fits, averaged over the sections; each
     * opening angle is taken against the chord joining the two contact points
     * of its section (the mean plane when the contact line is planar) */
    double theta_u, theta_l;  /* opening angles of the upper (cap) and lower (base) part */
    double theta_macro;       /* theta_u + theta_l */
    double theta_u_x, theta_l_x, theta_u_y, theta_l_y;  /* the sections along e1 and e2 only */
    double kappa_upper, kappa_lower;  /* mean fitted curvatures, > 0 for a convex outward part */
    double R_upper, R_lower;  /* 1/kappa of the mean curvatures; INFINITY for a flat part */
    /* contact line */
    double theta_micro;       /* length-weighted mean of contact_line_angles */
    double contact_radius;    /* length-weighted mean in-plane distance of cl from the centre */
    double dx, dy;            /* footprint: extents of the projected contact line along e1, e2 */
    double aspect_ratio;      /* dx / dy */
    double dtheta_rel;        /* (theta_x - theta_y) / ((theta_x + theta_y)/2), theta_x = theta_u_x + theta_l_x */
    /* lens and volume */
    double focal_length;      /* thick-lens maker's equation, INFINITY if 1/f = 0 */
    double volume;
    int nsections_used;       /* sections that cut the contact line twice and gave both fits */
} metrics;

/* All of the above for droplet mesh m at positions x (opts NULL: defaults).
 * A mesh without contact line (free drop) gets only the volume, every other
 * field NAN, and DS_OK.  DS_EINPUT for an inconsistent contact line,
 * DS_ENUMERIC if no cross section could be fitted. */
int droplet_metrics(const mesh *m, const double *x, const metrics_opts *opts, metrics *out,
                    ds_err *err);

/* The mean plane of the contact line, given the lengths l (ncl) of
 * contact_line_lengths: out->centre the length-weighted centroid, out->normal
 * the normal of the length-weighted least-squares plane (eigenvector of the
 * smallest eigenvalue of the second-moment matrix) turned towards the cap,
 * out->e1 the global x axis projected on the plane, out->e2 = normal x e1. */
int contact_line_plane(const mesh *m, const double *x, const double *l, metrics *out, ds_err *err);

/* The macroscopic part of droplet_metrics: given the mean plane in out
 * (centre, normal, e1, e2), fit the nsec sections at azimuths pi j / nsec and
 * fill theta_u, theta_l, theta_macro, kappa_*, R_*, nsections_used (means over
 * the sections), the along-e1/e2 angles theta_*_x, theta_*_y and dtheta_rel.
 * DS_ENUMERIC if no section could be fitted. */
int metrics_cross_sections(const mesh *m, const double *x, int nsec, metrics *out, ds_err *err);

/* Focal length of a thick biconvex lens from the lens maker's equation,
 * 1/f = (n-1) [1/R1 - 1/R2 + (n-1) h / (n R1 R2)] with 1/R1 = kappa_upper and
 * 1/R2 = -kappa_lower (paper, Fig. focal); curvatures may be 0 (flat side). */
/* Height along n (from c) of the extremum of the droplet's surface near
 * its extremal vertex of class vtx (VTX_BASE: sign -1, the lowest point;
 * VTX_CAP: +1, the highest): the stationary point of a least-squares
 * quadratic z(s, t) over the 12 nearest vertices of that class in the
 * plane (e1, e2), or the vertex's own height where the fit has no such
 * extremum within its reach (a flat base).  src/metrics_extremum.c. */
double surface_extremum(const mesh *m, const double *x, const double c[3], const double n[3],
                        const double e1[3], const double e2[3], int vtx, double sign);

double lens_focal_length(double kappa_upper, double kappa_lower, double h, double n_lens);

/* ---- sheet stress profile (paper, Fig. tension) ---- */

/* Azimuthal averages in nbins radial bins of width rmax / nbins around the
 * vertical axis (global z) through centre: T_rr = e_r~ . T e_r~ with e_r~ the
 * radial direction made tangent to each sheet triangle, T_phiphi =
 * e_phi . T e_phi with e_phi the horizontal azimuthal direction (paper,
 * Fig. tension).  T holds the Cauchy stress of every sheet triangle (9 per
 * triangle, 3x3 row-major); each triangle enters the bin of its centroid with
 * its current area as weight.  Outputs, nbins each: area-weighted mean radius
 * r_mean, T_rr, T_phiphi (NAN in empty bins), the sheet area and the
 * triangle count of each bin; r_mean and count may be NULL. */
void stress_profile(const mesh *sheet, const double *xs, const double *T, const double centre[3],
                    int nbins, double rmax, double *r_mean, double *T_rr, double *T_phiphi,
                    double *area, int *count);

#endif
