/* lu_plan.h -- which dense LU factors the enhanced system on this machine
 * (docs/kernels.md, "The planner"): the own LU in double, the mixed path
 * (own single-precision LU refined in double) or LAPACKE dgetrf, measured
 * once per machine and matrix-size bucket and remembered, as FFTW's wisdom.
 *
 * Key: CPU model (/proc/cpuinfo), threads the LU would use, the order's
 * bucket (half octaves: round(2 log2 n)) and the build (code version and
 * OpenBLAS core).  The cache is one text file, one line per plan, appended
 * (a later line for the same key wins):
 *   $DROPSHEET_LU_PLAN           if set ("" or "none": no file, measure per process)
 *   $XDG_CACHE_HOME/dropsheet/lu_plan.txt, else ~/.cache/dropsheet/lu_plan.txt
 * The measurement (random matrix of the order met first in the bucket, the
 * three paths interleaved, best of 2-3) takes ~0.1 s at n = 1037, ~3 s at
 * 4092.  A run records the plans it used in its checkpoint, so a resume
 * repeats them whatever the cache says by then, and in summary.json
 * ("lu_plan"). */
#ifndef DS_LU_PLAN_H
#define DS_LU_PLAN_H

enum { LU_PATH_OWN = 0, LU_PATH_MIXED = 1, LU_PATH_DGETRF = 2, LU_NPATH = 3 };
/* --lu: auto (planned), or one path forced */
enum { LU_MODE_AUTO = 0, LU_MODE_MIXED = 1, LU_MODE_DOUBLE = 2, LU_MODE_DGETRF = 3 };

typedef struct lu_plan {
    int bucket;  /* lu_plan_bucket(n) */
    int n;       /* the order it was measured at */
    int threads; /* threads of the LU when measured */
    int path;    /* LU_PATH_*: the fastest */
    int dpath;   /* LU_PATH_OWN or LU_PATH_DGETRF: the faster double LU (the
                    mixed path's fallback) */
    double t[LU_NPATH]; /* best seconds of each path (inf: failed) */
} lu_plan;

int lu_plan_bucket(int n);
const char *lu_path_name(int path);
const char *lu_mode_name(int mode);
/* Threads the tuned LU uses in serial code: omp_get_max_threads(), at most
 * the processors. */
int lu_plan_threads(void);
/* CPU model name ("unknown" if not found). */
const char *lu_plan_cpu(void);
/* The build part of the key: "<version>/<OpenBLAS core>". */
const char *lu_plan_build(void);
/* The cache file's path, or "" when there is none. */
const char *lu_plan_cache(void);

/* The plan for order n at this thread count: from the cache, or measured
 * now and appended to it.  *measured = 1 if it was measured here. */
void lu_plan_get(int n, lu_plan *pl, int *measured);

/* The test matrix of the measurement and of bench-lu --matrix random:
 * uniform entries in [-1/2, 1/2) (pivoting needed), b_i = 1 + (i mod 7)/4. */
void lu_plan_random_matrix(int n, double *A, double *b);

/* Measure the three paths at order n (best of reps) into pl. */
void lu_plan_measure(int n, int reps, lu_plan *pl);

#endif
