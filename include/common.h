/* common.h -- error reporting shared by every module of dropsheet.
 *
 * Functions that can fail return an int status (DS_OK, DS_EINPUT, DS_ENUMERIC)
 * and fill a caller-owned ds_err with one line naming what and where.  The
 * program maps DS_EINPUT to exit status 2 and DS_ENUMERIC, DS_EIO to exit status 3
 * (SPEC section 7).  Inside OpenMP regions set a flag and report after the
 * region; never return out of a parallel loop.
 */
#ifndef DS_COMMON_H
#define DS_COMMON_H

#include <stdarg.h>
#include <stdio.h>

/* DS_EIO: an output file could not be written during a run (disk full, too
 * many open files); a run-time failure like DS_ENUMERIC, exit status 3, but
 * summary.json says "I/O failure" */
enum ds_status { DS_OK = 0, DS_EINPUT = 2, DS_ENUMERIC = 3, DS_EIO = 4 };

#define DS_ERRLEN 512

typedef struct ds_err {
    int code;             /* one of ds_status */
    char msg[DS_ERRLEN];  /* one line, no trailing newline */
} ds_err;

/* Set err (if non-NULL) to code and a printf-formatted message; returns code. */
int ds_fail(ds_err *err, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* As ds_fail, with the location of the check appended to the message,
 * CLASS-style: "what went wrong [function, file:line]", still one line. */
int ds_fail_at(ds_err *err, int code, const char *func, const char *file, int line,
               const char *fmt, ...) __attribute__((format(printf, 6, 7)));

/* Fail with the location of the check appended (ds_fail_at). */
#define DS_FAIL(err, code, ...) ds_fail_at((err), (code), __func__, __FILE__, __LINE__, __VA_ARGS__)

/* Propagate a failing call unchanged. */
#define DS_TRY(call)                      \
    do {                                  \
        int ds_try_rc_ = (call);          \
        if (ds_try_rc_ != DS_OK)          \
            return ds_try_rc_;            \
    } while (0)

/* Allocation that reports failure as a numerical error (out of memory). */
void *ds_calloc(size_t n, size_t size);

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#endif
