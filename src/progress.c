/* progress.c -- the terminal status line (see include/progress.h). */
#include "progress.h"

#include <stddef.h>
#include <stdio.h>
#include <time.h>
#include <unistd.h>

#define PROGRESS_INTERVAL_S 0.2

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void progress_init(progress *pr, int quiet, double t0, double t_end)
{
    pr->enabled = !quiet && isatty(fileno(stderr));
    pr->shown = 0;
    pr->width = 0;
    pr->wall0 = wall_now();
    pr->last = -1e30;
    pr->t0 = t0;
    pr->t_end = t_end;
}

void progress_format(char *buf, size_t cap, long step, double t, double energy, double vmax,
                     double t0, double t_end, double elapsed)
{
    int n = snprintf(buf, cap, "step %ld  t=%.4g  E=%.8g  max|v|=%.3g", step, t, energy, vmax);
    if (n < 0 || (size_t)n >= cap)
        return;
    /* ETA from the simulated-time rate so far, towards t_end. */
    double done = t - t0, left = t_end - t;
    if (done > 0.0 && left >= 0.0 && elapsed > 0.0)
        snprintf(buf + n, cap - (size_t)n, "  ETA %.0fs", elapsed * left / done);
    else
        snprintf(buf + n, cap - (size_t)n, "  ETA ?");
}

static void draw(progress *pr, long step, double t, double energy, double vmax, double now)
{
    char line[160];
    progress_format(line, sizeof line, step, t, energy, vmax, pr->t0, pr->t_end, now - pr->wall0);
    int n = fprintf(stderr, "\r%s", line) - 1;
    for (int i = n; i < pr->width; i++)
        fputc(' ', stderr);
    fflush(stderr);
    pr->width = n > 0 ? n : 0;
    pr->shown = 1;
    pr->last = now;
}

void progress_update(progress *pr, long step, double t, double energy, double vmax)
{
    if (!pr->enabled)
        return;
    double now = wall_now();
    if (now - pr->last < PROGRESS_INTERVAL_S)
        return;
    draw(pr, step, t, energy, vmax, now);
}

void progress_finish(progress *pr, long step, double t, double energy, double vmax)
{
    if (!pr->enabled)
        return;
    draw(pr, step, t, energy, vmax, wall_now());
    fputc('\n', stderr);
    fflush(stderr);
    pr->shown = 0;
    pr->width = 0;
    pr->enabled = 0;
}
