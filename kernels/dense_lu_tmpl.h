/* dense_lu_tmpl.h -- the body of the tuned LU, included once per precision
 * by kernels/dense_lu.c with
 *   LU_T      element type (double, float)
 *   LU_S(f)   f with a precision suffix (f##_d, f##_s)
 *   LU_GEMM, LU_TRSM, LU_TRSV   the cblas routines of that precision
 *   LU_TRTRI  LAPACKE_?trtri_work
 *   LU_NB, LU_COLS  panel width and columns per update task (blocking.h)
 *   LU_SFMIN  the smallest number whose reciprocal does not overflow
 *   LU_U, LU_ABS_MASK  unsigned integer of the same size, all bits but the sign
 * Pivot indices inside are 0-based; the public wrappers convert.
 * No include guard: it is meant to be included twice. */

/* Row interchanges k1..k2-1 of piv (row k <-> row piv[k], rows counted from
 * A), applied to the columns [c0, c1).  Column by column, so a column is read
 * once for the whole block of interchanges (LAPACK's dlaswp goes swap by swap
 * across all columns). */
/* Row interchanges k1..k2-1 of columns c0..c1-1: row k with row piv[k] - base
 * (base 0 inside the factorisation, 1 for LAPACK's pivots in getrs). */
static void LU_S(swap_rows)(LU_T *A, int lda, int c0, int c1, int k1, int k2, const int *piv,
                            int base)
{
    for (int j = c0; j < c1; j++) {
        LU_T *a = A + (size_t)j * lda;
        for (int k = k1; k < k2; k++) {
            int p = piv[k] - base;
            if (p != k) {
                LU_T t = a[k];
                a[k] = a[p];
                a[p] = t;
            }
        }
    }
}

/* The same interchanges in reverse order (the inverse permutation). */
static void LU_S(swap_rows_back)(LU_T *A, int lda, int c0, int c1, int k1, int k2,
                                 const int *piv, int base)
{
    for (int j = c0; j < c1; j++) {
        LU_T *a = A + (size_t)j * lda;
        for (int k = k2 - 1; k >= k1; k--) {
            int p = piv[k] - base;
            if (p != k) {
                LU_T t = a[k];
                a[k] = a[p];
                a[p] = t;
            }
        }
    }
}

/* Largest |a[i]|, i < m, and the first index reaching it (LAPACK's i?amax
 * rule).  Compared as the bit patterns of |a[i]| (sign bit cleared), which
 * order as the numbers do: an integer max reduction vectorises, a floating
 * one does not without -ffast-math; the scalar loops were ~40 % of a panel's
 * time.  (A NaN compares above everything, so it becomes the pivot and shows
 * up in the factors.)  The index is found by blocks of LU_LANES. */
#ifndef LU_LANES
#define LU_LANES 16
#endif
static int LU_S(iamax)(int m, const LU_T *a, LU_T *amax)
{
    LU_U v = 0;
    for (int i = 0; i < m; i++) {
        LU_U x;
        memcpy(&x, a + i, sizeof x);
        x &= LU_ABS_MASK;
        v = x > v ? x : v;
    }
    memcpy(amax, &v, sizeof v);
    int i = 0;
    for (; i + LU_LANES <= m; i += LU_LANES) {
        int hit = 0;
        for (int l = 0; l < LU_LANES; l++) {
            LU_U x;
            memcpy(&x, a + i + l, sizeof x);
            hit |= (x & LU_ABS_MASK) == v;
        }
        if (hit)
            break;
    }
    for (; i < m; i++) {
        LU_U x;
        memcpy(&x, a + i, sizeof x);
        if ((x & LU_ABS_MASK) == v)
            return i;
    }
    return 0;
}

/* Unblocked right-looking LU of an m x n leaf (m >= n, n <= DENSE_LU_LEAF):
 * the leaf stays in L2 while its n columns are swept.  A zero pivot column
 * is left as it is (its sub-column is zero) and recorded in *info as the
 * 1-based column base + j + 1 (first one only). */
static void LU_S(leaf)(int m, int n, LU_T *A, int lda, int *piv, int *info, int base)
{
    for (int j = 0; j < n; j++) {
        LU_T *a = A + (size_t)j * lda;
        LU_T amax;
        int p = j + LU_S(iamax)(m - j, a + j, &amax);
        piv[j] = p;
        if (amax == 0) {
            if (*info == 0)
                *info = base + j + 1;
            continue;
        }
        if (p != j)
            for (int c = 0; c < n; c++) {
                LU_T *ac = A + (size_t)c * lda;
                LU_T t = ac[j];
                ac[j] = ac[p];
                ac[p] = t;
            }
        LU_T d = a[j];
        if ((d < 0 ? -d : d) >= LU_SFMIN) {
            LU_T r = 1 / d;
            for (int i = j + 1; i < m; i++)
                a[i] *= r;
        } else {
            for (int i = j + 1; i < m; i++)
                a[i] /= d;
        }
        for (int c = j + 1; c < n; c++) {
            LU_T *ac = A + (size_t)c * lda;
            LU_T u = ac[j];
            for (int i = j + 1; i < m; i++)
                ac[i] -= a[i] * u;
        }
    }
}

/* Recursive LU of an m x n panel, m >= n (Toledo 1997): factor the left
 * half, update the right half by TRSM + GEMM, factor it, and swap the left
 * half's rows by the right half's pivots.  Pivots relative to A's top row. */
static void LU_S(panel)(int m, int n, LU_T *A, int lda, int *piv, int *info, int base)
{
    if (n <= DENSE_LU_LEAF) {
        LU_S(leaf)(m, n, A, lda, piv, info, base);
        return;
    }
    int n1 = n / 2 >= DENSE_LU_LEAF ? (n / 2) / DENSE_LU_LEAF * DENSE_LU_LEAF : n / 2;
    int n2 = n - n1;
    LU_T *A12 = A + (size_t)n1 * lda, *A21 = A + n1, *A22 = A12 + n1;
    LU_S(panel)(m, n1, A, lda, piv, info, base);
    LU_S(swap_rows)(A, lda, n1, n, 0, n1, piv, 0);
    LU_TRSM(CblasColMajor, CblasLeft, CblasLower, CblasNoTrans, CblasUnit, n1, n2, 1, A, lda,
            A12, lda);
    LU_GEMM(CblasColMajor, CblasNoTrans, CblasNoTrans, m - n1, n2, n1, -1, A21, lda, A12, lda, 1,
            A22, lda);
    LU_S(panel)(m - n1, n2, A22, lda, piv + n1, info, base + n1);
    for (int k = n1; k < n; k++)
        piv[k] += n1;
    LU_S(swap_rows)(A, lda, 0, n1, n1, n, piv, 0);
}

/* Inverse of the panel's unit lower triangle L11 (kb x kb) into W (leading
 * dimension kb, zero above the diagonal) by TRTRI; returns max |W(i,j)|.
 * Multiplying by it turns the update's TRSM into a GEMM: OpenBLAS's TRSM of
 * this shape runs at 11-15 GFLOP/s on one core, its GEMM at ~70. */
static LU_T LU_S(invert_l11)(int kb, const LU_T *L, int lda, LU_T *W)
{
    for (int j = 0; j < kb; j++) {
        LU_T *w = W + (size_t)j * kb;
        const LU_T *l = L + (size_t)j * lda;
        for (int i = 0; i < j; i++)
            w[i] = 0;
        w[j] = 1;
        for (int i = j + 1; i < kb; i++)
            w[i] = l[i];
    }
    LU_TRTRI(LAPACK_COL_MAJOR, 'L', 'U', kb, W, kb);
    LU_T g = 0;
    for (size_t k = 0; k < (size_t)kb * kb; k++) {
        LU_T a = W[k] < 0 ? -W[k] : W[k];
        g = a > g ? a : g;
    }
    return g;
}


/* Trailing update of the columns [c0, c1) by the factored panel at column
 * k0 (width kb): apply its interchanges, U12 = L11^-1 A12, A22 -= L21 U12.
 * With Linv (L11^-1, see invert_l11) and scratch T (kb x (c1 - c0)):
 * U12 = Linv A12 by GEMM into T, T copied to U12 and used as the GEMM's B. */
static void LU_S(update)(int n, LU_T *A, int lda, const int *piv, int k0, int kb, int c0,
                         int c1, const LU_T *Linv, LU_T *T)
{
    LIKWID_MARKER_START("dense_lu_update");
    int r1 = k0 + kb, w = c1 - c0;
    LU_S(swap_rows)(A, lda, c0, c1, k0, r1, piv, 0);
    LU_T *L11 = A + k0 + (size_t)k0 * lda, *U12 = A + k0 + (size_t)c0 * lda;
    const LU_T *B = U12;
    int ldb = lda;
    if (Linv && T) {
        LU_GEMM(CblasColMajor, CblasNoTrans, CblasNoTrans, kb, w, kb, 1, Linv, kb, U12, lda, 0,
                T, kb);
        for (int j = 0; j < w; j++)
            memcpy(U12 + (size_t)j * lda, T + (size_t)j * kb, sizeof(LU_T) * (size_t)kb);
        B = T;
        ldb = kb;
    } else {
        LU_TRSM(CblasColMajor, CblasLeft, CblasLower, CblasNoTrans, CblasUnit, kb, w, 1, L11,
                lda, U12, lda);
    }
    if (n > r1)
        LU_GEMM(CblasColMajor, CblasNoTrans, CblasNoTrans, n - r1, w, kb, -1, L11 + kb, lda, B,
                ldb, 1, A + r1 + (size_t)c0 * lda, lda);
    LIKWID_MARKER_STOP("dense_lu_update");
}

/* Factor the panel of columns [k0, k0 + kb), rows k0..n-1; pivots absolute.
 * With W, also L11^-1 into W; returns W, or NULL when there is none or its
 * entries exceed DENSE_LU_INV_GROWTH (then the update solves by TRSM). */
static const LU_T *LU_S(factor_panel)(int n, LU_T *A, int lda, int *piv, int k0, int kb,
                                      int *info, LU_T *W)
{
    LIKWID_MARKER_START("dense_lu_panel");
    LU_T *P = A + k0 + (size_t)k0 * lda;
    LU_S(panel)(n - k0, kb, P, lda, piv + k0, info, k0);
    for (int k = k0; k < k0 + kb; k++)
        piv[k] += k0;
    if (W && !(LU_S(invert_l11)(kb, P, lda, W) <= DENSE_LU_INV_GROWTH))
        W = NULL;
    LIKWID_MARKER_STOP("dense_lu_panel");
    return W;
}

/* Panel width for order n: LU_NB, but at least ~8 panels, so that the
 * look-ahead panel (one thread) does not hold up the other threads at the
 * end of small orders (n = 500: 32, 1037: 128, 2000: 224; chosen with the
 * schedule model of docs/kernels.md: n = 1037 on 2 threads 55 -> 68 GFLOP/s
 * from n/6 to n/8). */
static int LU_S(panel_width)(int n)
{
    int nb = n / 8 / 32 * 32;
    return nb < 32 ? 32 : nb > LU_NB ? LU_NB : nb;
}

/* Column tasks of one step's trailing update, [bound[c], bound[c+1]):
 * guided -- a quarter of what is left, at least nb and at most LU_COLS
 * columns, a remainder under nb/2 joining the last task -- so that the early
 * tasks amortise the GEMM's packing of L21 and the late ones balance the
 * threads.  A function of (rest, n, nb) only, not of the thread count.  At
 * most 2 * LU_TASKS tasks: none narrower than 1/LU_TASKS of the columns. */
#ifndef LU_TASKS
#define LU_TASKS 256
#endif
static int LU_S(column_tasks)(int rest, int n, int nb, int *bound)
{
    int nt = 0, wmin = (n - rest + LU_TASKS - 1) / LU_TASKS;
    wmin = wmin > nb ? wmin : nb;
    for (int c0 = rest; c0 < n;) {
        int left = n - c0, w = (left / 4 + 31) / 32 * 32;
        w = w < wmin ? wmin : w > LU_COLS ? LU_COLS : w;
        if (left - w < nb / 2)
            w = left;
        bound[nt++] = c0;
        c0 += w;
    }
    bound[nt] = n;
    return nt;
}

/* The same factorisation without tasks or scratch (L11 by TRSM), on the
 * calling thread: only where the task schedule's memory could not be had. */
static int LU_S(getrf_plain)(int n, LU_T *A, int lda, int *piv)
{
    const int nb = LU_S(panel_width)(n);
    int np = (n + nb - 1) / nb, info = 0;
    for (int k = 0; k < np; k++) {
        int k0 = k * nb, kb = n - k0 < nb ? n - k0 : nb;
        LU_S(factor_panel)(n, A, lda, piv, k0, kb, &info, NULL);
        if (k0 + kb < n)
            LU_S(update)(n, A, lda, piv, k0, kb, k0 + kb, n, NULL, NULL);
    }
    for (int k = 0; k < np - 1; k++)
        LU_S(swap_rows)(A, lda, k * nb, (k + 1) * nb, (k + 1) * nb, n, piv, 0);
    return info;
}

/* Blocked right-looking LU with look-ahead, scheduled as a data flow in one
 * parallel region without a barrier between steps (docs/kernels.md, "The
 * schedule").  The work is one fixed sequence of tasks (lu_task):
 *   LU_FIRST       factor panel 0;
 *   LU_LOOK k      update the next panel's columns by panel k, factor that
 *                  panel (the critical path, first in its step);
 *   LU_TRAIL k     the update of one column task [c0, c1) of the rest of the
 *                  trailing matrix by panel k (column_tasks);
 *   LU_SWAPS k     the later panels' interchanges on panel k's L columns.
 * Threads claim tasks in sequence order from an atomic counter and wait,
 * spinning briefly and then asleep (lu_wait), for what a task reads: the
 * progress of its 32-column chunks (how many steps have been applied to
 * them; panel j's columns reach j + 1 when factored).  Dependencies point only
 * to earlier tasks, all of them claimed by running threads, so the earliest
 * unfinished task can always run.  No thread spins for long, so a core that
 * another job shares is handed over instead of burnt (the OpenMP barriers of
 * the former schedule spun up to GOMP_SPINCOUNT, ~3 ms, at every step).
 * Each task is the same sequence of single-threaded OpenBLAS calls on the same
 * data whatever thread runs it and whenever, so the factors do not depend on
 * the thread count. */
static void LU_S(run_task)(const lu_task *t, int n, LU_T *A, int lda, int *piv, int nb,
                           int *info, LU_T *W, const LU_T **Linv, LU_T *T, lu_sched *s)
{
    int k = t->k, k0 = k * nb, kb = n - k0 < nb ? n - k0 : nb, r1 = k0 + kb;
    switch (t->kind) {
    case LU_FIRST:
        Linv[0] = LU_S(factor_panel)(n, A, lda, piv, 0, kb, info, W);
        lu_set(s, 0, kb, 1);
        break;
    case LU_LOOK: {
        int nxt = n - r1 < nb ? n - r1 : nb;
        lu_wait(s, k0, k0 + 1, k + 1);  /* panel k factored */
        lu_wait(s, r1, r1 + nxt, k);    /* the next panel's columns at step k */
        LU_S(update)(n, A, lda, piv, k0, kb, r1, r1 + nxt, Linv[k], T);
        Linv[k + 1] = LU_S(factor_panel)(n, A, lda, piv, r1, nxt, info,
                                         W ? W + (size_t)(k + 1) * nb * nb : NULL);
        lu_set(s, r1, r1 + nxt, k + 2);
        break;
    }
    case LU_TRAIL:
        lu_wait(s, k0, k0 + 1, k + 1);
        lu_wait(s, t->c0, t->c1, k);
        LU_S(update)(n, A, lda, piv, k0, kb, t->c0, t->c1, Linv[k], T);
        lu_set(s, t->c0, t->c1, k + 1);
        break;
    case LU_SWAPS:
        lu_wait_all(s);
        LU_S(swap_rows)(A, lda, k0, r1, r1, n, piv, 0);
        return;
    }
    lu_done(s);
}

static int LU_S(getrf)(int n, LU_T *A, int lda, int *piv)
{
    const int nb = LU_S(panel_width)(n), cw = LU_COLS;
    int np = (n + nb - 1) / nb;
    int info = 0;
    /* the task sequence */
    int bound[2 * LU_TASKS + 1], ntask = 1;
    for (int k = 0; k < np; k++) {
        int r1 = (k + 1) * nb, nxt = n - r1 < nb ? n - r1 : nb;
        if (nxt > 0)
            ntask += 1 + LU_S(column_tasks)(r1 + nxt, n, nb, bound);
    }
    int nupdate = ntask;
    ntask += np - 1;
    lu_task *task = malloc(sizeof(lu_task) * (size_t)ntask);
    /* L11^-1 of every panel (a task of step k may still read panel k's while
     * the look-ahead factors panel k + 2) */
    LU_T *W = malloc(sizeof(LU_T) * (size_t)np * nb * nb);
    const LU_T **Linv = calloc((size_t)np, sizeof *Linv);
    lu_sched s;
    if (!task || !Linv || lu_sched_init(&s, n, nupdate)) {
        free(task);
        free(W);
        free(Linv);
        return LU_S(getrf_plain)(n, A, lda, piv);
    }
    int q = 0;
    task[q++] = (lu_task){LU_FIRST, 0, 0, 0};
    for (int k = 0; k < np; k++) {
        int r1 = (k + 1) * nb, nxt = n - r1 < nb ? n - r1 : nb;
        if (nxt <= 0)
            continue;
        task[q++] = (lu_task){LU_LOOK, k, 0, 0};
        int nt = LU_S(column_tasks)(r1 + nxt, n, nb, bound);
        for (int c = 0; c < nt; c++)
            task[q++] = (lu_task){LU_TRAIL, k, bound[c], bound[c + 1]};
    }
    for (int k = 0; k < np - 1; k++)
        task[q++] = (lu_task){LU_SWAPS, k, 0, 0};
    int nthr = lu_threads(n, np);
    if (nthr <= 1) {
        LU_T *T = W ? malloc(sizeof(LU_T) * (size_t)nb * (size_t)(cw + nb)) : NULL;
        for (int t = 0; t < ntask; t++)
            LU_S(run_task)(&task[t], n, A, lda, piv, nb, &info, W, Linv, T, &s);
        free(T);
    } else {
#pragma omp parallel num_threads(nthr) default(none) \
    shared(n, A, lda, piv, nb, cw, info, W, Linv, task, ntask, s)
        {
            LU_T *T = W ? malloc(sizeof(LU_T) * (size_t)nb * (size_t)(cw + nb)) : NULL;
            for (int t; (t = lu_claim(&s)) < ntask;)
                LU_S(run_task)(&task[t], n, A, lda, piv, nb, &info, W, Linv, T, &s);
            free(T);
            lu_leave(&s, omp_get_thread_num(), omp_get_num_threads());
        }
    }
    lu_sched_free(&s);
    free(task);
    free(W);
    free(Linv);
    return info;
}

/* op(A) X = B with the factors: 'N' P^T L U, 'T' U^T L^T P, ipiv LAPACK's
 * 1-based pivots as stored with the factors (no copy per solve: GMRES calls
 * this every iteration).  One right-hand side goes through TRSV (OpenBLAS's
 * TRSM of one column is slower). */
static void LU_S(getrs)(int trans, int n, int nrhs, const LU_T *LU, int lda, const int *ipiv,
                        LU_T *B, int ldb)
{
    if (!trans) {
        LU_S(swap_rows)(B, ldb, 0, nrhs, 0, n, ipiv, 1);
        if (nrhs == 1) {
            LU_TRSV(CblasColMajor, CblasLower, CblasNoTrans, CblasUnit, n, LU, lda, B, 1);
            LU_TRSV(CblasColMajor, CblasUpper, CblasNoTrans, CblasNonUnit, n, LU, lda, B, 1);
        } else {
            LU_TRSM(CblasColMajor, CblasLeft, CblasLower, CblasNoTrans, CblasUnit, n, nrhs, 1,
                    LU, lda, B, ldb);
            LU_TRSM(CblasColMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, n, nrhs,
                    1, LU, lda, B, ldb);
        }
    } else {
        if (nrhs == 1) {
            LU_TRSV(CblasColMajor, CblasUpper, CblasTrans, CblasNonUnit, n, LU, lda, B, 1);
            LU_TRSV(CblasColMajor, CblasLower, CblasTrans, CblasUnit, n, LU, lda, B, 1);
        } else {
            LU_TRSM(CblasColMajor, CblasLeft, CblasUpper, CblasTrans, CblasNonUnit, n, nrhs, 1,
                    LU, lda, B, ldb);
            LU_TRSM(CblasColMajor, CblasLeft, CblasLower, CblasTrans, CblasUnit, n, nrhs, 1, LU,
                    lda, B, ldb);
        }
        LU_S(swap_rows_back)(B, ldb, 0, nrhs, 0, n, ipiv, 1);
    }
}
