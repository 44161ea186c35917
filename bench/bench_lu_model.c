/* bench_lu_model.c -- what the tuned LU (kernels/dense_lu.c) would take on P
 * free cores, from the CPU time of its pieces.  On a machine shared with other
 * jobs the wall time of a 2-thread run says more about the other jobs than
 * about the algorithm; the CPU time of one piece run alone hardly depends on
 * them.  This program runs the kernel's own step sequence on one thread,
 * times every piece (first panel; per step the look-ahead -- next panel's
 * update and factorisation -- and every column task; the final interchanges)
 * with the thread's CPU clock, and replays the schedule of the kernel on P
 * threads: thread 0 starts the step's tasks after its look-ahead, every thread
 * takes the next task when free (schedule(dynamic, 1)), a barrier ends the step.
 *
 * usage: bench_lu_model N [REPS] [P]   (one JSON object on stdout)
 * It compiles kernels/dense_lu.c into itself to reach the static pieces. */
#include "../kernels/dense_lu.c"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static double thread_cpu(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct model {
    int np, ntask_max;
    double first, swaps, busy;
    double *look;  /* np */
    int *ntask;    /* np */
    double *task;  /* np x ntask_max */
} model;

/* The kernel's step sequence on this thread (getrf_d without the region). */
static void measure(int n, double *A, int *piv, model *md)
{
    const int nb = panel_width_d(n), cw = DENSE_LU_COLS;
    double *W = malloc(sizeof(double) * 2 * (size_t)nb * nb);
    double *T = malloc(sizeof(double) * (size_t)nb * (size_t)(cw + nb));
    int bound[2 * LU_TASKS + 1], info = 0;
    const double *Linv[2];
    double t0 = thread_cpu();
    Linv[0] = factor_panel_d(n, A, n, piv, 0, n < nb ? n : nb, &info, W);
    md->first = thread_cpu() - t0;
    for (int k = 0; k < md->np; k++) {
        int k0 = k * nb, kb = n - k0 < nb ? n - k0 : nb, r1 = k0 + kb;
        int nxt = n - r1 < nb ? n - r1 : nb, b = (k + 1) & 1;
        t0 = thread_cpu();
        if (nxt > 0) {
            update_d(n, A, n, piv, k0, kb, r1, r1 + nxt, Linv[k & 1], T);
            Linv[b] = factor_panel_d(n, A, n, piv, r1, nxt, &info, W + (size_t)b * nb * nb);
        }
        md->look[k] = thread_cpu() - t0;
        md->ntask[k] = column_tasks_d(r1 + nxt, n, nb, bound);
        for (int c = 0; c < md->ntask[k]; c++) {
            t0 = thread_cpu();
            update_d(n, A, n, piv, k0, kb, bound[c], bound[c + 1], Linv[k & 1], T);
            md->task[(size_t)k * md->ntask_max + c] = thread_cpu() - t0;
        }
    }
    t0 = thread_cpu();
    for (int k = 0; k < md->np - 1; k++)
        swap_rows_d(A, n, k * nb, (k + 1) * nb, (k + 1) * nb, n, piv, 0);
    md->swaps = thread_cpu() - t0;
    free(W);
    free(T);
}

static double replay(const model *md, int P)
{
    double t = md->first, fin[64];
    for (int k = 0; k < md->np; k++) {
        for (int p = 0; p < P; p++)
            fin[p] = 0;
        fin[0] = md->look[k];
        for (int c = 0; c < md->ntask[k]; c++) {
            int q = 0;
            for (int p = 1; p < P; p++)
                if (fin[p] < fin[q])
                    q = p;
            fin[q] += md->task[(size_t)k * md->ntask_max + c];
        }
        double mx = 0;
        for (int p = 0; p < P; p++)
            mx = fmax(mx, fin[p]);
        t += mx;
    }
    return t + md->swaps / P;
}

static double sum_busy(const model *md)
{
    double s = md->first + md->swaps;
    for (int k = 0; k < md->np; k++) {
        s += md->look[k];
        for (int c = 0; c < md->ntask[k]; c++)
            s += md->task[(size_t)k * md->ntask_max + c];
    }
    return s;
}

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 0, reps = argc > 2 ? atoi(argv[2]) : 3;
    int P = argc > 3 ? atoi(argv[3]) : 2;
    if (n < 1 || reps < 1 || P < 1 || P > 64) {
        fprintf(stderr, "usage: bench_lu_model N [REPS] [P <= 64]\n");
        return 2;
    }
    openblas_set_num_threads(1);
    size_t nn = (size_t)n * n;
    double *A0 = malloc(sizeof(double) * nn), *A = malloc(sizeof(double) * nn);
    int *piv = malloc(sizeof(int) * (size_t)n);
    model md;
    md.np = (n + panel_width_d(n) - 1) / panel_width_d(n);
    md.ntask_max = 2 * LU_TASKS;
    md.look = malloc(sizeof(double) * (size_t)md.np);
    md.ntask = malloc(sizeof(int) * (size_t)md.np);
    md.task = malloc(sizeof(double) * (size_t)md.np * (size_t)md.ntask_max);
    if (!A0 || !A || !piv || !md.look || !md.ntask || !md.task) {
        fprintf(stderr, "bench_lu_model: out of memory\n");
        return 3;
    }
    unsigned long long st = 0x2545F4914F6CDD1DULL;
    for (size_t k = 0; k < nn; k++) {
        st = st * 6364136223846793005ULL + 1442695040888963407ULL;
        A0[k] = (double)(st >> 11) / 9007199254740992.0 - 0.5;
    }
    double best1 = INFINITY, bestP = INFINITY, ref = INFINITY;
    for (int r = 0; r < reps; r++) {
        memcpy(A, A0, sizeof(double) * nn);
        measure(n, A, piv, &md);
        best1 = fmin(best1, sum_busy(&md));
        bestP = fmin(bestP, replay(&md, P));
        memcpy(A, A0, sizeof(double) * nn);
        double t0 = thread_cpu();
        LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, A, n, piv);
        ref = fmin(ref, thread_cpu() - t0);
    }
    double f = 2.0 * n * (double)n * n / 3.0;
    printf("{\"n\": %d, \"nb\": %d, \"threads_modelled\": %d, \"lu_cpu_1t_s\": %.6g, "
           "\"lu_model_s\": %.6g, \"lu_model_gflops\": %.4g, \"model_speedup\": %.4g, "
           "\"dgetrf_cpu_1t_s\": %.6g, \"dgetrf_1t_gflops\": %.4g}\n",
           n, panel_width_d(n), P, best1, bestP, 1e-9 * f / bestP, best1 / bestP, ref,
           1e-9 * f / ref);
    free(A0);
    free(A);
    free(piv);
    free(md.look);
    free(md.ntask);
    free(md.task);
    return 0;
}
