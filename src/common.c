/* common.c -- error reporting helpers (see include/common.h). */
#include "common.h"

#include <stdlib.h>

int ds_fail(ds_err *err, int code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
        err->code = code;
    }
    return code;
}

int ds_fail_at(ds_err *err, int code, const char *func, const char *file, int line,
               const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
        if (n >= 0 && (size_t)n < sizeof err->msg)
            snprintf(err->msg + n, sizeof err->msg - (size_t)n, " [%s, %s:%d]", func, file, line);
        err->code = code;
    }
    return code;
}

void *ds_calloc(size_t n, size_t size)
{
    if (n == 0)
        n = 1;
    return calloc(n, size);
}
