/* axisym_functional.h -- the discrete energy of the axisymmetric model as a
 * sum of integrals over meridian segments, and its exact gradient and
 * Hessian (docs/axisym.md, "Discretisation").
 *
 * Each meridian segment carries fields (r, z or the polar radius rho of the
 * cap) as values at the n Chebyshev-Lobatto points of a parameter s in
 * [0, 1] (ax_basis).  A term is an integral  scale * sum_q w_q f(y_q, s_q)
 * over Gauss-Legendre points s_q, where the integrand f depends on a few
 * local quantities y_k = (row_k(s_q) . x[off_k ...]): a field's value or
 * derivative at s_q, or a global scalar unknown.  A point term (nq = 1, no
 * weight) is the same with rows taken at an end of a segment.
 *
 * Derivatives of f with respect to its locals are taken by the complex step
 * (f is written once, in double complex arithmetic): exact to rounding, so
 * the gradient of the discrete energy, which certifies the equilibrium, is
 * exact.  Second derivatives are central differences of those (relative
 * error ~1e-10), enough for Newton's quadratic phase.
 */
#ifndef DS_AXISYM_FUNCTIONAL_H
#define DS_AXISYM_FUNCTIONAL_H

#include <complex.h>

#include "common.h"

/* ---- Chebyshev-Lobatto basis on [0,1] (src/axisym_basis.c) ---- */

typedef struct ax_basis {
    int n;           /* nodes; polynomial degree n - 1 */
    double *node;    /* node[j] = (1 - cos(pi j/(n-1)))/2: 0 ... 1, clustered at both ends */
    double *cheb;    /* n x n: Chebyshev coefficients c = cheb . values (DCT-I) */
    int nq;          /* Gauss-Legendre points */
    double *sq, *wq; /* their parameters in (0, 1) and weights (sum 1) */
    double *D[3];    /* nq x n each: value, d/ds, d2/ds2 of the interpolant at sq */
    double *end[2][3]; /* rows at s = 0 and s = 1: value, d/ds, d2/ds2 */
} ax_basis;

/* n nodes (3 <= n <= 129), nq Gauss points (1..64). */
int ax_basis_init(ax_basis *b, int n, int nq, ds_err *err);
void ax_basis_free(ax_basis *b);

/* Rows (n each) of value, d/ds and d2/ds2 at s; any row may be NULL. */
void ax_basis_rows(const ax_basis *b, double s, double *r0, double *r1, double *r2);

/* The interpolant of values v (n) and its derivatives at s. */
void ax_basis_eval(const ax_basis *b, const double *v, double s, double *f, double *df,
                   double *d2f);

/* ---- terms and functionals (src/axisym_functional.c) ---- */

#define AX_KMAX 8   /* locals of one integrand */
#define AX_PMAX 6   /* constant parameters of one integrand */
#define AX_TMAX 8   /* terms of one functional */

typedef double complex (*ax_integrand)(const double complex *y, double s, const double *par);

/* Local k at point q: sum_j rows[q*stride + j] x[off + j], j < n. */
typedef struct ax_ref {
    int off, n, stride;
    const double *rows;
} ax_ref;

typedef struct ax_term {
    ax_integrand f;
    int k;
    ax_ref ref[AX_KMAX];
    int nq;                 /* points; 1 and w == NULL for a point term */
    const double *s, *w;    /* parameters passed to f, weights (NULL: 1) */
    double par[AX_PMAX];
    double scale;
} ax_term;

typedef struct ax_functional {
    int nterm;
    ax_term term[AX_TMAX];
} ax_functional;

/* Locals that ax_term_* builders refer to. */
ax_ref ax_ref_field(const ax_basis *b, int off, int deriv);     /* at the Gauss points */
ax_ref ax_ref_end(const ax_basis *b, int off, int end, int deriv); /* at s = end (0 or 1) */
ax_ref ax_ref_scalar(int off);

/* Add an integral over b's Gauss points / a point term; returns the term to
 * fill (its refs and par), or NULL if the functional is full. */
ax_term *ax_add_integral(ax_functional *F, const ax_basis *b, ax_integrand f, double scale);
ax_term *ax_add_point(ax_functional *F, ax_integrand f, double scale);

/* Value of F at x; adds its gradient to g (n) and its Hessian times hs to H
 * (n x n, row-major) where they are non-NULL. */
double ax_functional_eval(const ax_functional *F, const double *x, int n, double *g, double *H,
                          double hs);

#endif
