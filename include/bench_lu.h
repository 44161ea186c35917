/* bench_lu.h -- `dropsheet bench-lu`: the dense LU kernels (kernels/dense_lu.h)
 * against LAPACKE dgetrf on a random matrix or on the enhanced system of a
 * droplet scene, timed in one process (docs/kernels.md). */
#ifndef DS_BENCH_LU_H
#define DS_BENCH_LU_H

#include "common.h"

/* The enhanced matrix K and right-hand side b of the first solve of the
 * clamped scene (default parameters, coarse n = 1037 or fine n = 4092 mesh):
 * *K (n*n, row-major, i.e. column-major K^T: factor it and solve with 'T')
 * and *b (n) are new arrays the caller frees. */
int bench_lu_enhanced(int fine, double **K, double **b, int *n, ds_err *err);

/* bench-lu [--n N] [--threads T] [--matrix random|enhanced] [--mesh coarse|fine]
 * [--reps R]: one JSON object on stdout; returns the exit status (0, 2, 3). */
int bench_lu_main(int argc, char **argv);

#endif
