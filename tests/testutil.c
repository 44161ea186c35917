/* testutil.c -- see testutil.h */
#include "testutil.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>

static int n_fail; /* per test program; tests are single-threaded at this level */

int check(int cond, const char *name, const char *fmt, ...)
{
    va_list ap;
    printf("%s %s: ", cond ? "PASS" : "FAIL", name);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
    fflush(stdout);
    if (!cond)
        n_fail++;
    return cond;
}

int test_summary(void) { return n_fail ? 1 : 0; }

int test_validate(void)
{
    const char *v = getenv("DS_VALIDATE");
    return v && *v && *v != '0';
}

int test_quick(void)
{
    const char *v = getenv("DS_TEST_QUICK");
    return v && *v && *v != '0';
}

double rel_err(double a, double b)
{
    double s = fabs(b) > 1e-300 ? fabs(b) : 1e-300;
    return fabs(a - b) / s;
}
