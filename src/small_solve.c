/* small_solve.c -- see include/small_solve.h. */
#include "small_solve.h"

#include <lapacke.h>
#include <math.h>

#define SMALL_SOLVE_MAX 64

int small_solve(int n, double *A, double *b, double tol)
{
    if (n < 1 || n > SMALL_SOLVE_MAX)
        return 0;
    double scale = 0.0;
    for (int i = 0; i < n * n; i++)
        scale = fmax(scale, fabs(A[i]));
    lapack_int ipiv[SMALL_SOLVE_MAX];
    if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, A, n, ipiv, b, 1) < 0)
        return 0;
    /* info > 0 (an exact zero pivot) fails this test too */
    for (int i = 0; i < n; i++)
        if (!(fabs(A[i * n + i]) > tol * scale))
            return 0;
    return 1;
}
