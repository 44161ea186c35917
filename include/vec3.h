/* vec3.h -- the small 3-vector helpers the geometry code shares. */
#ifndef DS_VEC3_H
#define DS_VEC3_H

#include <math.h>

static inline void vsub(const double *a, const double *b, double *c)
{
    c[0] = a[0] - b[0];
    c[1] = a[1] - b[1];
    c[2] = a[2] - b[2];
}

static inline void vcross(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static inline double vdot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double vnorm(const double *a) { return sqrt(vdot(a, a)); }

/* a <- a / |a| unless a = 0; returns |a|. */
static inline double vnormalize(double *a)
{
    double n = vnorm(a);
    if (n > 0.0)
        for (int i = 0; i < 3; i++)
            a[i] /= n;
    return n;
}

/* (x1 - x0) x (x2 - x0) of the triangle with vertex indices v[0..2] in the
 * position array x: twice its area along its normal. */
static inline void tri_cross_at(const int *v, const double *x, double *c)
{
    double e1[3], e2[3];
    vsub(x + 3 * v[1], x + 3 * v[0], e1);
    vsub(x + 3 * v[2], x + 3 * v[0], e2);
    vcross(e1, e2, c);
}

#endif
