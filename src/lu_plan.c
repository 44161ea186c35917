/* lu_plan.c -- the dense LU planner (include/lu_plan.h). */
#include "lu_plan.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dense_lu.h"
#include "provenance.h"

char *openblas_get_corename(void);

/* the acceptance of the enhanced-system solve (REFINE_TOL, system_solve.c) */
#define PLAN_TOL 1e-12
#define PLAN_MAXIT 10

int lu_plan_bucket(int n)
{
    return n < 1 ? 0 : (int)floor(2.0 * log2((double)n) + 0.5);
}

const char *lu_path_name(int path)
{
    return path == LU_PATH_MIXED ? "mixed" : path == LU_PATH_DGETRF ? "dgetrf" : "own";
}

const char *lu_mode_name(int mode)
{
    return mode == LU_MODE_MIXED    ? "mixed"
           : mode == LU_MODE_DOUBLE ? "double"
           : mode == LU_MODE_DGETRF ? "dgetrf"
                                    : "auto";
}

int lu_plan_threads(void)
{
    int t = omp_get_max_threads(), p = omp_get_num_procs();
    return t < p ? t : p;
}

const char *lu_plan_cpu(void)
{
    static char model[128];
    if (model[0])
        return model;
    snprintf(model, sizeof model, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    char line[512];
    while (f && fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) != 0)
            continue;
        const char *v = strchr(line, ':');
        if (!v)
            continue;
        v++;
        while (*v == ' ' || *v == '\t')
            v++;
        size_t len = strcspn(v, "\n");
        while (len > 0 && v[len - 1] == ' ')
            len--;
        snprintf(model, sizeof model, "%.*s", (int)len, v);
        break;
    }
    if (f)
        fclose(f);
    return model;
}

const char *lu_plan_build(void)
{
    static char build[160];
    if (!build[0]) {
        const char *core = openblas_get_corename();
        snprintf(build, sizeof build, "%s/%s", provenance_version(), core ? core : "unknown");
        for (char *c = build; *c; c++)
            if (*c == ' ' || *c == '\t')
                *c = '_';
    }
    return build;
}

const char *lu_plan_cache(void)
{
    static char path[1024]; /* read anew each call: the environment may change */
    path[0] = 0;
    const char *e = getenv("DROPSHEET_LU_PLAN"), *x = getenv("XDG_CACHE_HOME"),
               *h = getenv("HOME");
    if (e)
        snprintf(path, sizeof path, "%s", strcmp(e, "none") ? e : "");
    else if (x && *x)
        snprintf(path, sizeof path, "%s/dropsheet/lu_plan.txt", x);
    else if (h && *h)
        snprintf(path, sizeof path, "%s/.cache/dropsheet/lu_plan.txt", h);
    return path;
}

void lu_plan_random_matrix(int n, double *A, double *b)
{
    unsigned long long st = 0x2545F4914F6CDD1DULL;
    for (size_t k = 0; k < (size_t)n * (size_t)n; k++) {
        st = st * 6364136223846793005ULL + 1442695040888963407ULL;
        A[k] = (double)(st >> 11) / 9007199254740992.0 - 0.5;
    }
    for (int i = 0; i < n; i++)
        b[i] = 1.0 + (i % 7) * 0.25;
}

static void choose(lu_plan *pl)
{
    pl->dpath = pl->t[LU_PATH_DGETRF] < pl->t[LU_PATH_OWN] ? LU_PATH_DGETRF : LU_PATH_OWN;
    pl->path = pl->t[LU_PATH_MIXED] < pl->t[pl->dpath] ? LU_PATH_MIXED : pl->dpath;
}

void lu_plan_measure(int n, int reps, lu_plan *pl)
{
    pl->bucket = lu_plan_bucket(n);
    pl->n = n;
    pl->threads = lu_plan_threads();
    for (int k = 0; k < LU_NPATH; k++)
        pl->t[k] = INFINITY;
    size_t nn = (size_t)n * (size_t)n;
    double *A0 = malloc(sizeof(double) * nn), *A = malloc(sizeof(double) * nn);
    double *b = malloc(sizeof(double) * (size_t)n), *x = malloc(sizeof(double) * (size_t)n);
    double *w = malloc(sizeof(double) * dense_lu_mixed_work(n));
    float *S = malloc(sizeof(float) * nn);
    int *ip = malloc(sizeof(int) * (size_t)n);
    if (A0 && A && b && x && w && S && ip) {
        lu_plan_random_matrix(n, A0, b);
        /* interleaved, so that a shared machine's load falls on all alike */
        for (int r = 0; r < reps; r++)
            for (int k = 0; k < LU_NPATH; k++) {
                int rc = 0;
                double t0 = 0;
                if (k == LU_PATH_MIXED) {
                    t0 = omp_get_wtime();
                    rc = dense_lu_mixed_solve('T', n, A0, n, S, ip, b, x, w, -1, PLAN_TOL,
                                              PLAN_MAXIT) < 0;
                } else {
                    memcpy(A, A0, sizeof(double) * nn);
                    t0 = omp_get_wtime();
                    rc = k == LU_PATH_OWN ? dense_lu_dgetrf(n, A, n, ip)
                                          : dense_lu_dgetrf_ref(n, A, n, ip);
                    if (rc == 0) { /* the solve is part of the path (no refinement) */
                        memcpy(x, b, sizeof(double) * (size_t)n);
                        rc = dense_lu_dgetrs('T', n, 1, A, n, ip, x, n);
                    }
                }
                double t = omp_get_wtime() - t0;
                if (rc == 0 && t < pl->t[k])
                    pl->t[k] = t;
            }
    } else {
        pl->t[LU_PATH_MIXED] = 1; /* no memory to measure: the default path */
    }
    free(A0);
    free(A);
    free(b);
    free(x);
    free(w);
    free(S);
    free(ip);
    choose(pl);
}

static int path_of(const char *s)
{
    for (int k = 0; k < LU_NPATH; k++)
        if (!strcmp(s, lu_path_name(k)))
            return k;
    return -1;
}

/* The last line of the cache for this key, into pl; 0 if found. */
static int cache_find(const char *file, int bucket, int threads, lu_plan *pl)
{
    FILE *f = fopen(file, "r");
    if (!f)
        return -1;
    char line[1024], build[256], p1[16], p2[16];
    int found = -1;
    while (fgets(line, sizeof line, f)) {
        lu_plan q;
        int v = 0;
        char *tab = strchr(line, '\t');
        if (!tab || sscanf(line, "lu_plan %d %d %d %15s %15s %d %lf %lf %lf %255s", &v,
                           &q.bucket, &q.threads, p1, p2, &q.n, &q.t[0], &q.t[1], &q.t[2],
                           build) != 10 || v != 1)
            continue;
        tab[strcspn(tab, "\n")] = 0;
        q.path = path_of(p1);
        q.dpath = path_of(p2);
        if (q.bucket != bucket || q.threads != threads || q.path < 0 || q.dpath < 0 ||
            strcmp(build, lu_plan_build()) || strcmp(tab + 1, lu_plan_cpu()))
            continue;
        *pl = q;
        found = 0;
    }
    fclose(f);
    return found;
}

/* mkdir -p of the file's directory */
static void make_dirs(const char *file)
{
    char d[1024];
    snprintf(d, sizeof d, "%s", file);
    for (char *c = d + 1; *c; c++)
        if (*c == '/') {
            *c = 0;
            if (mkdir(d, 0755) != 0 && errno != EEXIST)
                return;
            *c = '/';
        }
}

/* One line, one write() on an O_APPEND descriptor: concurrent runs append
 * whole lines. */
static void cache_append(const char *file, const lu_plan *pl)
{
    char line[1024];
    int len = snprintf(line, sizeof line, "lu_plan 1 %d %d %s %s %d %.17g %.17g %.17g %s\t%s\n",
                       pl->bucket, pl->threads, lu_path_name(pl->path),
                       lu_path_name(pl->dpath), pl->n, pl->t[0], pl->t[1], pl->t[2],
                       lu_plan_build(), lu_plan_cpu());
    if (len <= 0 || len >= (int)sizeof line)
        return;
    make_dirs(file);
    int fd = open(file, O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd < 0)
        return;
    ssize_t wr = write(fd, line, (size_t)len);
    (void)wr;
    close(fd);
}

void lu_plan_get(int n, lu_plan *pl, int *measured)
{
    const char *file = lu_plan_cache();
    int bucket = lu_plan_bucket(n), threads = lu_plan_threads();
    *measured = 0;
    if (*file && cache_find(file, bucket, threads, pl) == 0)
        return;
    lu_plan_measure(n, n <= 1500 ? 3 : 2, pl);
    *measured = 1;
    if (*file)
        cache_append(file, pl);
}
