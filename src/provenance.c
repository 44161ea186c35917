/* provenance.c -- code version, build and run environment (include/provenance.h). */
#include "provenance.h"

#include <omp.h>
#include <stdio.h>

#if defined(__has_include)
#if __has_include("ds_build_info.h")
#include "ds_build_info.h"
#endif
#endif
#ifndef DS_COMMIT
#define DS_COMMIT "unknown"
#endif
#ifndef DS_CFLAGS
#define DS_CFLAGS "unknown"
#endif
#ifndef DS_KERNEL_CFLAGS
#define DS_KERNEL_CFLAGS "unknown"
#endif
#if defined(__clang__)
#define DS_COMPILER "clang " __clang_version__
#elif defined(__GNUC__)
#define DS_COMPILER "gcc " __VERSION__
#else
#define DS_COMPILER "unknown"
#endif

/* OpenBLAS's own queries (its header is not needed for three calls). */
char *openblas_get_config(void);
char *openblas_get_corename(void);
int openblas_get_num_threads(void);

const char *provenance_version(void)
{
    return DS_RELEASE "+" DS_COMMIT;
}

int provenance_omp_threads(void)
{
    int n = 1;
#pragma omp parallel
    {
#pragma omp single
        n = omp_get_num_threads();
    }
    return n;
}

void provenance_json(out_json *j)
{
    out_json_object_begin(j, "provenance");
    out_json_str(j, "version", provenance_version());
    out_json_str(j, "commit", DS_COMMIT);
    out_json_str(j, "compiler", DS_COMPILER);
    out_json_str(j, "cflags", DS_CFLAGS);
    out_json_str(j, "kernel_cflags", DS_KERNEL_CFLAGS);
    out_json_str(j, "blas", openblas_get_config());
    out_json_str(j, "blas_core", openblas_get_corename());
    out_json_int(j, "omp_threads", provenance_omp_threads());
    out_json_int(j, "blas_threads", openblas_get_num_threads());
    out_json_object_end(j);
}
