/* axisym_functional.c -- value, gradient and Hessian of a sum of meridian
 * integrals (include/axisym_functional.h): the complex-step derivative of
 * each integrand in its locals, pulled back to the nodal unknowns through
 * the interpolation rows. */
#include "axisym_functional.h"

#include <math.h>
#include <string.h>

/* Complex step: f(y + i h e_k) = f + i h f_k + O(h^2) with no cancellation,
 * so any h far below the rounding of y will do. */
#define AX_CSTEP 1e-30
/* Central-difference step of the second derivatives, relative to 1 + |y_l|:
 * truncation ~1e-10 f''', rounding ~1e-11 f'/f'' -- both below Newton's need. */
#define AX_HSTEP 1e-5

static const double one_row = 1.0;

ax_ref ax_ref_field(const ax_basis *b, int off, int deriv)
{
    ax_ref r = {off, b->n, b->n, b->D[deriv]};
    return r;
}

ax_ref ax_ref_end(const ax_basis *b, int off, int end, int deriv)
{
    ax_ref r = {off, b->n, 0, b->end[end][deriv]};
    return r;
}

ax_ref ax_ref_scalar(int off)
{
    ax_ref r = {off, 1, 0, &one_row};
    return r;
}

static ax_term *add_term(ax_functional *F, ax_integrand f, double scale)
{
    if (F->nterm >= AX_TMAX)
        return NULL;
    ax_term *t = &F->term[F->nterm++];
    memset(t, 0, sizeof *t);
    t->f = f;
    t->scale = scale;
    t->nq = 1;
    return t;
}

ax_term *ax_add_integral(ax_functional *F, const ax_basis *b, ax_integrand f, double scale)
{
    ax_term *t = add_term(F, f, scale);
    if (t) {
        t->nq = b->nq;
        t->s = b->sq;
        t->w = b->wq;
    }
    return t;
}

ax_term *ax_add_point(ax_functional *F, ax_integrand f, double scale)
{
    return add_term(F, f, scale);
}

/* First derivatives of f in its k locals at y (real), by complex steps. */
static double complex first_derivatives(const ax_term *t, const double *y, double s, double *fk)
{
    double complex yc[AX_KMAX];
    for (int k = 0; k < t->k; k++)
        yc[k] = y[k];
    double complex f0 = t->f(yc, s, t->par);
    for (int k = 0; k < t->k; k++) {
        yc[k] = y[k] + I * AX_CSTEP;
        fk[k] = cimag(t->f(yc, s, t->par)) / AX_CSTEP;
        yc[k] = y[k];
    }
    return f0;
}

static double term_eval(const ax_term *t, const double *x, int n, double *g, double *H, double hs)
{
    double sum = 0.0;
    for (int q = 0; q < t->nq; q++) {
        const double *row[AX_KMAX];
        double y[AX_KMAX], fk[AX_KMAX], fkl[AX_KMAX][AX_KMAX];
        for (int k = 0; k < t->k; k++) {
            row[k] = t->ref[k].rows + (size_t)q * t->ref[k].stride;
            double a = 0.0;
            for (int j = 0; j < t->ref[k].n; j++)
                a += row[k][j] * x[t->ref[k].off + j];
            y[k] = a;
        }
        double s = t->s ? t->s[q] : 0.0;
        double w = t->scale * (t->w ? t->w[q] : 1.0);
        sum += w * creal(first_derivatives(t, y, s, fk));
        if (g)
            for (int k = 0; k < t->k; k++)
                for (int j = 0; j < t->ref[k].n; j++)
                    g[t->ref[k].off + j] += w * fk[k] * row[k][j];
        if (!H)
            continue;
        for (int l = 0; l < t->k; l++) {
            double yl = y[l], d = AX_HSTEP * (1.0 + fabs(yl)), fp[AX_KMAX], fm[AX_KMAX];
            y[l] = yl + d;
            first_derivatives(t, y, s, fp);
            y[l] = yl - d;
            first_derivatives(t, y, s, fm);
            y[l] = yl;
            for (int k = 0; k < t->k; k++)
                fkl[k][l] = (fp[k] - fm[k]) / (2.0 * d);
        }
        for (int k = 0; k < t->k; k++)
            for (int l = 0; l < k; l++)
                fkl[k][l] = fkl[l][k] = 0.5 * (fkl[k][l] + fkl[l][k]);
        for (int k = 0; k < t->k; k++)
            for (int l = 0; l < t->k; l++) {
                double c = hs * w * fkl[k][l];
                if (c == 0.0)
                    continue;
                const ax_ref *rk = &t->ref[k], *rl = &t->ref[l];
                for (int i = 0; i < rk->n; i++) {
                    double ci = c * row[k][i];
                    double *Hi = H + (size_t)(rk->off + i) * n + rl->off;
                    for (int j = 0; j < rl->n; j++)
                        Hi[j] += ci * row[l][j];
                }
            }
    }
    return sum;
}

double ax_functional_eval(const ax_functional *F, const double *x, int n, double *g, double *H,
                          double hs)
{
    double v = 0.0;
    for (int i = 0; i < F->nterm; i++)
        v += term_eval(&F->term[i], x, n, g, H, hs);
    return v;
}
