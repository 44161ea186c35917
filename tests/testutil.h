/* testutil.h -- tiny test harness: every check prints one line
 *   PASS name: what was measured
 *   FAIL name: what was measured
 * and tests/run_tests.sh counts them.  A test program exits 1 if any check failed. */
#ifndef DS_TESTUTIL_H
#define DS_TESTUTIL_H

#include <stdio.h>

/* Record a check; returns cond.  fmt describes the measured numbers. */
int check(int cond, const char *name, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Exit status for main(): 0 if all checks passed. */
int test_summary(void);

/* Non-zero when DS_VALIDATE is set (long validations) / DS_TEST_QUICK (sanitizer runs). */
int test_validate(void);
int test_quick(void);

/* Relative difference |a-b|/max(|b|, tiny). */
double rel_err(double a, double b);

#endif
