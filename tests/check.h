/* check.h — cmocka plus assertions on numbers that print what they compared. */
#ifndef BALLOON_TEST_CHECK_H
#define BALLOON_TEST_CHECK_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

/* |a − b| ≤ tol, printing both on failure */
#define assert_close(a, b, tol)                                                         \
  do {                                                                                  \
    double a_ = (a), b_ = (b), t_ = (tol);                                              \
    if (!(fabs(a_ - b_) <= t_))                                                         \
      fail_msg("%s = %.17g and %s = %.17g differ by %.3g > %.3g", #a, a_, #b, b_,       \
               fabs(a_ - b_), t_);                                                      \
  } while (0)

/* |a − b| ≤ rel·max(|a|, |b|, floor) */
#define assert_rel(a, b, rel, floor)                                                    \
  do {                                                                                  \
    double a_ = (a), b_ = (b);                                                          \
    double s_ = fmax(fmax(fabs(a_), fabs(b_)), (floor));                                \
    if (!(fabs(a_ - b_) <= (rel) * s_))                                                 \
      fail_msg("%s = %.17g and %s = %.17g differ by %.3g relative > %.3g", #a, a_, #b,  \
               b_, fabs(a_ - b_) / s_, (double)(rel));                                  \
  } while (0)

#define assert_ok(expr)                                                                 \
  do {                                                                                  \
    int st_ = (expr);                                                                   \
    if (st_ != 0) fail_msg("%s returned status %d", #expr, st_);                        \
  } while (0)

#endif
