/* small_solve.h -- a small dense system A y = b (n up to a few dozen) by
 * LAPACK's dgesv (LU with partial pivoting), with the fits' singularity
 * test: the solve is refused when a pivot of U falls below tol times the
 * largest entry of A.  Shared by the contact-line fits (contact_line.c) and
 * the circle fits (metrics_fit.c), which had a hand-written elimination
 * each. */
#ifndef DS_SMALL_SOLVE_H
#define DS_SMALL_SOLVE_H

/* A: n x n row-major (overwritten by its LU factors), b: n (overwritten by
 * y).  Returns 1 if solved, 0 if singular to tol (b is then undefined). */
int small_solve(int n, double *A, double *b, double tol);

#endif
