/* provenance.h -- what built and ran this result (SPEC section 7): the code
 * version (release and git commit, "unknown" outside a git checkout), the
 * compiler and its flags, the BLAS library and version, the threads used.
 * The commit and flags come from BUILD/ds_build_info.h, which the Makefile
 * rewrites whenever they change. */
#ifndef DS_PROVENANCE_H
#define DS_PROVENANCE_H

#include "output.h"

#define DS_RELEASE "0.1.0"

/* "0.1.0+<commit>" (the commit as git describe --always --dirty gives it,
 * or "unknown"): a checkpoint is resumed only by the same code version. */
const char *provenance_version(void);

/* Threads an OpenMP parallel region of this process gets. */
int provenance_omp_threads(void);

/* "provenance": {version, commit, compiler, cflags, blas, blas_core,
 * omp_threads, blas_threads} into j. */
void provenance_json(out_json *j);

#endif
