/* dense_lu.c -- tuned dense LU with partial pivoting (kernels/dense_lu.h):
 * blocked right-looking with look-ahead, recursive panel, trailing updates by
 * OpenBLAS GEMM/TRSM on one thread per call, scheduled as a data flow of
 * tasks whose waits yield the core (lu_wait).  The algorithm is written once
 * in dense_lu_tmpl.h and instantiated here for double and float. */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* syscall() for the futex */
#endif
#include <cblas.h>
#include <lapacke.h>
#include <float.h>
#include <limits.h>
#include <omp.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifdef __linux__
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "blocking.h"
#include "dense_lu.h"

#ifdef LIKWID_PERFMON
#include <likwid-marker.h>
#else
#define LIKWID_MARKER_START(region) ((void)0)
#define LIKWID_MARKER_STOP(region) ((void)0)
#endif


/* ---- the task schedule's synchronisation (both precisions) ----
 * Progress counters per 32-column chunk, waits that spin for at most
 * LU_SPIN pauses (37 us on the Zen 5 host, ~100 us on Intel) and then sleep
 * on a futex until the next task completes; a waiting thread so gives its
 * core to whoever can use it (the partner thread, or another job's) instead
 * of spinning for GOMP_SPINCOUNT as an OpenMP barrier does in the default
 * environment. */
#define LU_CHUNK 32
#ifndef LU_SPIN
#define LU_SPIN 2000
#endif

enum { LU_FIRST, LU_LOOK, LU_TRAIL, LU_SWAPS };
typedef struct lu_task {
    int kind, k, c0, c1;
} lu_task;

typedef struct lu_sched {
    atomic_int next;     /* next task to claim */
    atomic_int epoch;    /* bumped at every completion: the futex word */
    atomic_int sleepers; /* threads asleep on epoch (or about to be) */
    atomic_int done;     /* update tasks completed */
    atomic_int left;     /* threads that have left the task loop */
    int nupdate;         /* update tasks (all but the final interchanges) */
    atomic_int *progress;
} lu_sched;

static int lu_sched_init(lu_sched *s, int n, int nupdate)
{
    int nc = (n + LU_CHUNK - 1) / LU_CHUNK;
    s->progress = malloc(sizeof(atomic_int) * (size_t)(nc > 0 ? nc : 1));
    if (!s->progress)
        return -1;
    for (int c = 0; c < nc; c++)
        atomic_init(&s->progress[c], 0);
    atomic_init(&s->next, 0);
    atomic_init(&s->epoch, 0);
    atomic_init(&s->sleepers, 0);
    atomic_init(&s->done, 0);
    atomic_init(&s->left, 0);
    s->nupdate = nupdate;
    return 0;
}

static void lu_sched_free(lu_sched *s)
{
    free(s->progress);
}

static inline void lu_pause(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

static void lu_sleep(lu_sched *s, int e)
{
#ifdef __linux__
    _Static_assert(sizeof(atomic_int) == sizeof(int), "futex word");
    syscall(SYS_futex, (int *)&s->epoch, FUTEX_WAIT_PRIVATE, e, NULL, NULL, 0);
#else
    (void)s;
    (void)e;
    sched_yield();
#endif
}

static void lu_signal(lu_sched *s)
{
    atomic_fetch_add(&s->epoch, 1);
#ifdef __linux__
    if (atomic_load(&s->sleepers) > 0)
        syscall(SYS_futex, (int *)&s->epoch, FUTEX_WAKE_PRIVATE, INT_MAX, NULL, NULL, 0);
#endif
}

/* Wait until *x >= v: spin a little, then sleep until something completes. */
static void lu_wait_ge(lu_sched *s, atomic_int *x, int v)
{
    if (atomic_load(x) >= v)
        return;
    for (int i = 0; i < LU_SPIN; i++) {
        lu_pause();
        if (atomic_load_explicit(x, memory_order_acquire) >= v)
            return;
    }
    for (;;) {
        int e = atomic_load(&s->epoch);
        if (atomic_load(x) >= v)
            return;
        atomic_fetch_add(&s->sleepers, 1);
        if (atomic_load(x) < v)
            lu_sleep(s, e);
        atomic_fetch_sub(&s->sleepers, 1);
    }
}

/* Columns [c0, c1) have had at least v steps applied. */
static void lu_wait(lu_sched *s, int c0, int c1, int v)
{
    for (int c = c0 / LU_CHUNK; c < (c1 + LU_CHUNK - 1) / LU_CHUNK; c++)
        lu_wait_ge(s, &s->progress[c], v);
}

static void lu_set(lu_sched *s, int c0, int c1, int v)
{
    for (int c = c0 / LU_CHUNK; c < (c1 + LU_CHUNK - 1) / LU_CHUNK; c++)
        atomic_store(&s->progress[c], v);
}

static void lu_done(lu_sched *s)
{
    atomic_fetch_add(&s->done, 1);
    lu_signal(s);
}

static void lu_wait_all(lu_sched *s)
{
    lu_wait_ge(s, &s->done, s->nupdate);
}

static int lu_claim(lu_sched *s)
{
    return atomic_fetch_add(&s->next, 1);
}

/* The end of the task loop: thread 0 waits (yielding) for the others, so it
 * reaches the region's closing barrier last and does not spin there. */
static void lu_leave(lu_sched *s, int tid, int nthr)
{
    if (tid != 0) {
        atomic_fetch_add(&s->left, 1);
        lu_signal(s);
    } else {
        lu_wait_ge(s, &s->left, nthr - 1);
    }
}

/* Threads for order n with np panels: omp_get_max_threads(), never more than
 * the processors this process may run on (OpenBLAS runs one thread per call
 * inside the region, so these are all the runnable threads), one where the
 * look-ahead cannot overlap anything (np < 3: the panels are the whole work)
 * or where the task sequence is too short to pay for waking a thread
 * (n < DENSE_LU_MIN_PAR, blocking.h), and one inside an active parallel
 * region (the caller's threads are busy already). */
static int lu_threads(int n, int np)
{
    int t = omp_get_max_threads(), p = omp_get_num_procs();
    if (t > p)
        t = p;
    if (np < 3 || n < DENSE_LU_MIN_PAR || omp_in_parallel())
        t = 1;
    return t < 1 ? 1 : t;
}

#define LU_T double
#define LU_S(f) f##_d
#define LU_GEMM cblas_dgemm
#define LU_TRSM cblas_dtrsm
#define LU_TRSV cblas_dtrsv
#define LU_TRTRI LAPACKE_dtrtri_work
#define LU_SFMIN DBL_MIN
#define LU_U uint64_t
#define LU_ABS_MASK 0x7fffffffffffffffULL
#define LU_NB DENSE_LU_NB
#define LU_COLS DENSE_LU_COLS
#include "dense_lu_tmpl.h"
#undef LU_T
#undef LU_S
#undef LU_GEMM
#undef LU_TRSM
#undef LU_TRSV
#undef LU_TRTRI
#undef LU_SFMIN
#undef LU_U
#undef LU_ABS_MASK
#undef LU_NB
#undef LU_COLS

#define LU_T float
#define LU_S(f) f##_s
#define LU_GEMM cblas_sgemm
#define LU_TRSM cblas_strsm
#define LU_TRSV cblas_strsv
#define LU_TRTRI LAPACKE_strtri_work
#define LU_SFMIN FLT_MIN
#define LU_U uint32_t
#define LU_ABS_MASK 0x7fffffffU
#define LU_NB DENSE_LU_NB_S
#define LU_COLS DENSE_LU_COLS_S
#include "dense_lu_tmpl.h"

static int check_args(int n, const void *A, int lda, const int *ipiv)
{
    if (n < 0)
        return -1;
    if (n > 0 && !A)
        return -2;
    if (lda < (n > 1 ? n : 1))
        return -3;
    if (n > 0 && !ipiv)
        return -4;
    return 0;
}

static int check_rs_args(char trans, int n, int nrhs, const void *LU, int lda, const int *ipiv,
                         const void *B, int ldb)
{
    if (trans != 'N' && trans != 'n' && trans != 'T' && trans != 't')
        return -1;
    if (n < 0)
        return -2;
    if (nrhs < 0)
        return -3;
    if (n > 0 && !LU)
        return -4;
    if (lda < (n > 1 ? n : 1))
        return -5;
    if (n > 0 && !ipiv)
        return -6;
    if (n > 0 && nrhs > 0 && !B)
        return -7;
    if (ldb < (n > 1 ? n : 1))
        return -8;
    return 0;
}

/* 1-based LAPACK pivots of the public face, 0-based ones inside. */
static void pivots_to_lapack(int n, int *ipiv)
{
    for (int k = 0; k < n; k++)
        ipiv[k] += 1;
}

int dense_lu_dgetrf(int n, double *A, int lda, int *ipiv)
{
    int rc = check_args(n, A, lda, ipiv);
    if (rc != 0 || n == 0)
        return rc;
    int info = getrf_d(n, A, lda, ipiv);
    pivots_to_lapack(n, ipiv);
    return info;
}

int dense_lu_sgetrf(int n, float *A, int lda, int *ipiv)
{
    int rc = check_args(n, A, lda, ipiv);
    if (rc != 0 || n == 0)
        return rc;
    int info = getrf_s(n, A, lda, ipiv);
    pivots_to_lapack(n, ipiv);
    return info;
}

int dense_lu_dgetrs(char trans, int n, int nrhs, const double *LU, int lda, const int *ipiv,
                    double *B, int ldb)
{
    int rc = check_rs_args(trans, n, nrhs, LU, lda, ipiv, B, ldb);
    if (rc != 0 || n == 0 || nrhs == 0)
        return rc;
    getrs_d(trans == 'T' || trans == 't', n, nrhs, LU, lda, ipiv, B, ldb);
    return 0;
}

int dense_lu_sgetrs(char trans, int n, int nrhs, const float *LU, int lda, const int *ipiv,
                    float *B, int ldb)
{
    int rc = check_rs_args(trans, n, nrhs, LU, lda, ipiv, B, ldb);
    if (rc != 0 || n == 0 || nrhs == 0)
        return rc;
    getrs_s(trans == 'T' || trans == 't', n, nrhs, LU, lda, ipiv, B, ldb);
    return 0;
}
