/* progress.h -- one updating status line on a terminal (SPEC section 7):
 *   step N  t=...  E=...  max|v|=...  ETA ...s
 * rewritten in place with '\r' at most five times a second and closed with a
 * newline by progress_finish().  Nothing is printed with --quiet or when
 * stderr is not a terminal (logs, pipes, tests).  Call progress_finish()
 * before reporting an error so the error starts on a line of its own. */
#ifndef DS_PROGRESS_H
#define DS_PROGRESS_H

#include <stddef.h>

typedef struct progress {
    int enabled;        /* stderr is a terminal and not quiet */
    int shown;          /* a line is on screen and not yet finished */
    int width;          /* length of the last line, to blank leftovers */
    double wall0;       /* wall clock at progress_init, seconds */
    double last;        /* wall clock of the last redraw */
    double t0, t_end;   /* simulated time span, for the ETA */
} progress;

/* Start: quiet or a non-terminal stderr disables all output.  t0 and t_end
 * are the simulated start and end time (the ETA is an upper bound, since a
 * run may stop earlier at equilibrium). */
void progress_init(progress *pr, int quiet, double t0, double t_end);

/* Redraw the line if ~0.2 s passed since the last redraw. */
void progress_update(progress *pr, long step, double t, double energy, double vmax);

/* Draw the final state and end the line; later calls do nothing. */
void progress_finish(progress *pr, long step, double t, double energy, double vmax);

/* Format the status line into buf (no '\r', no newline); exposed for tests.
 * elapsed is the wall time so far in seconds. */
void progress_format(char *buf, size_t cap, long step, double t, double energy, double vmax,
                     double t0, double t_end, double elapsed);

#endif
