/* ring_kernel.h -- axisymmetric (ring) Stokes kernels: the free-space Oseen
 * tensor and stresslet integrated over the azimuth, in meridian (r, z)
 * components (Pozrikidis 1992, sections 2.4 and 7.2; docs/axisym_bem.md).
 *
 * Geometry of one evaluation: the target x0 = (r0, 0, z0) (azimuth 0), the
 * source ring of radius r at height z; x - x0 = (r cos phi - r0, r sin phi, dz).
 * The caller gives the differences dr = r - r0, dz = z - z0 and the normal
 * offset ndx = n . (x - x0) at phi = 0 (= nr dr + nz dz) *accurately*: on a
 * panel through the target they are small differences of nearly equal
 * numbers and must be formed from the panel's local polynomial
 * (src/axisym_bem.c), not by subtracting coordinates.
 *
 * Outputs (ring_out), all including the ring's length element r dphi:
 *   M[a][b]  single layer: r int_0^2pi e_a(x0) . O(x - x0) . e_b(phi) dphi,
 *            O = I/rho + xh xh/rho^3; a = target component (0 = r, 1 = z),
 *            b = force component on the ring.  Log-singular on the diagonal:
 *            M_aa = -2 log|x - x0| + bounded as x -> x0 (r0 > 0).
 *   Q[a][b]  double layer: r int e_a(x0) . [e_b(phi) . T(x - x0) . n(phi)] dphi,
 *            T_ijk = -6 xh_i xh_j xh_k / rho^5, b = velocity component on the
 *            ring, n = nr e_r(phi) + nz e_z the ring's unit normal.
 *   Q1[a]    the same with the ring's velocity the constant Cartesian vector
 *            e_x (an m = 1 field, not axisymmetric): with Q[a][1] (velocity
 *            e_z) it gives the jump coefficient through the rigid-translation
 *            identity (1/8 pi) PV int T.n dS = -c (src/axisym_bem.c).
 * Contract: r > 0 or r0 > 0 and (dr, dz) != (0, 0).  The tuned kernel
 * computes the azimuthal moments W_mn = int w^n rho^-m dphi, w = 1 - cos phi,
 * from K(k), E(k) for k^2 >= RING_KSPLIT and by a 2 x RING_NTRAP - point
 * periodic trapezoidal rule (spectrally accurate there) for k^2 < RING_KSPLIT,
 * where the K/E forms lose digits to cancellation; the twin integrates the
 * Cartesian tensors over phi by adaptive Gauss-Kronrod without K or E.
 * Pure functions, no state, thread safe.
 */
#ifndef DS_RING_KERNEL_H
#define DS_RING_KERNEL_H

/* k^2 below which the moments come from the trapezoidal rule; points of that
 * rule per quarter period (error ~ exp(-4 RING_NTRAP acosh(1/k)) < 1e-16). */
#define RING_KSPLIT 0.5
#define RING_NTRAP 10 /* the table of sin^2 in ring_kernel.c has RING_NTRAP + 1 entries */

typedef struct ring_geom {
    double r0;       /* target radius (>= 0) */
    double r;        /* source ring radius (>= 0) */
    double dr, dz;   /* r - r0, z - z0 */
    double nr, nz;   /* unit normal of the meridian at the source */
    double ndx;      /* nr dr + nz dz, accurate */
} ring_geom;

typedef struct ring_out {
    double M[2][2];
    double Q[2][2];
    double Q1[2];
} ring_out;

/* Complete elliptic integrals of the first and second kind, K(k) and E(k),
 * from the complementary parameter kp2 = 1 - k^2 in (0, 1] (given directly so
 * that k -> 1 keeps its digits): arithmetic-geometric mean, ~1e-16 relative. */
void ring_elliptic_KE(double kp2, double *K, double *E);

/* Tuned kernel (K/E moments). */
void ring_kernel_eval(const ring_geom *g, ring_out *o);

/* Reference twin: direct adaptive quadrature of the Cartesian Oseen tensor
 * and stresslet over the azimuth to relative tolerance tol (1e-13 is a good
 * choice); no elliptic integrals. */
void ring_kernel_eval_ref(const ring_geom *g, double tol, ring_out *o);

/* A row block of points: out[10*q ...] = M (4, row-major), Q (4), Q1 (2) for
 * the target (r0, z0) and n source points (r[q], z[q], normals, with dr, dz,
 * ndx formed by subtraction: only for points away from the target).  The hot
 * loop of operator assembly. */
void ring_kernel_points(double r0, double z0, int n, const double *r, const double *z,
                        const double *nr, const double *nz, double *out);

#endif
