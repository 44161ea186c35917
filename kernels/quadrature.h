/* quadrature.h -- the quadrature rules of the Stokes panel integrals
 * (SPEC section 4), shared by the tuned kernel and its reference twin so that
 * both evaluate the same rule and differ only by rounding.
 *
 *   gauss_legendre01   Gauss-Legendre nodes and weights on [0,1]
 *   tri_rule_get       symmetric rules on a triangle (barycentric points)
 *   dual_subtriangle   the six sub-triangles of a triangle that make up the
 *                      barycentric dual cells of its corners
 *   quad_tier          which rule a (target, triangle) pair gets
 *
 * Everything here is pure (no state); the rule tables are constants.
 * The accuracy study that fixed the choices below is in docs/kernels.md.
 */
#ifndef DS_QUADRATURE_H
#define DS_QUADRATURE_H

/* pi, spelled out: kernels include no project header and -std=c11 hides M_PI. */
#define QUAD_PI 3.14159265358979323846

/* Largest Gauss-Legendre order gauss_legendre01 accepts. */
#define QUAD_GL_MAX 64

/* Points per sub-triangle of the rule used on medium-distance panels and on
 * the leaves of the adaptive subdivision of near panels (a tri_rule_get size). */
#ifndef QUAD_MEDIUM_POINTS
#define QUAD_MEDIUM_POINTS 6
#endif
/* Points per dual quadrilateral of the far-field rule (a quad_rule_get size).
 * Both may be set on the compiler's command line for the accuracy study only. */
#ifndef QUAD_FAR_POINTS
#define QUAD_FAR_POINTS 4
#endif

/* Gauss-Legendre rule with n points on [0,1] (weights sum to 1).
 * Returns 0, or -1 if n is outside 1..QUAD_GL_MAX. */
int gauss_legendre01(int n, double *x, double *w);

/* A symmetric rule on a triangle: point q is sum_k bary[q][k] * vertex k,
 * weight w[q] (the weights sum to 1: multiply by the triangle's area).
 * Exact for polynomials up to total degree `degree`. */
typedef struct tri_rule {
    int n;
    int degree;
    const double (*bary)[3];
    const double *w;
} tri_rule;

/* The rule with n points, n in {1, 3, 6, 7, 12}; any other n gives n = 0. */
tri_rule tri_rule_get(int n);

/* A rule on the dual quadrilateral of a corner: point q is
 *   v_k + xi[q] (v_{k+1} - v_k) + eta[q] (v_{k+2} - v_k),
 * weight w[q] (the weights sum to 1: multiply by the quadrilateral's area, a
 * third of the triangle's).  In these coordinates the quadrilateral
 * (v_k, m_{k,k+1}, c, m_{k-1,k}) is the same for every triangle and corner,
 * and an affine map keeps polynomial degree, so one table serves all.  The
 * rules are symmetric under xi <-> eta, so orientation does not matter. */
typedef struct quad_rule {
    int n;
    int degree;
    const double *xi, *eta, *w;
} quad_rule;

/* n = 1: the quadrilateral's centroid; 2: the centroids of its two
 * sub-triangles; 3: degree 2; 4: degree 3.  Any other n gives n = 0. */
quad_rule quad_rule_get(int n);

/* Sub-triangle s (0 or 1) of the dual quadrilateral of corner k (0..2) of the
 * triangle v[0], v[1], v[2]:  s = 0: (v_k, m_{k,k+1}, c),  s = 1: (v_k, c, m_{k-1,k}),
 * with m the edge midpoints and c the centroid.  Both have the orientation
 * of the triangle and one sixth of its area (SPEC section 4). */
void dual_subtriangle(const double *v0, const double *v1, const double *v2, int k, int s,
                      double S[3][3]);

/* Area and size (longest edge) of the triangle S[0], S[1], S[2].  Shared by
 * both twins: every decision of the rule is taken on these numbers. */
double quad_tri_area(const double S[3][3]);
double quad_tri_size(const double S[3][3]);

/* Quadrature tiers of a (target, triangle) pair. */
enum quad_tier { QUAD_INCIDENT = 0, QUAD_NEAR = 1, QUAD_MEDIUM = 2, QUAD_FAR = 3 };

/* Tier of a non-incident pair from the squared distance d2 between target and
 * triangle centroid and the triangle size h (its longest edge): near below
 * near_ratio * h, far from far_ratio * h on.  Written once so that both twins
 * take the same decision bit for bit. */
static inline int quad_tier(double d2, double h, double near_ratio, double far_ratio)
{
    double hn = near_ratio * h, hf = far_ratio * h;
    if (d2 < hn * hn)
        return QUAD_NEAR;
    if (d2 < hf * hf)
        return QUAD_MEDIUM;
    return QUAD_FAR;
}

#endif
