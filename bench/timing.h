/* timing.h — the benchmarks' clock and median (header only). */
#ifndef BALLOON_BENCH_TIMING_H
#define BALLOON_BENCH_TIMING_H

#include <stdlib.h>
#include <time.h>

/* wall-clock seconds (monotonic) */
static inline double bench_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static inline int bench_cmp(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* the median of v[0..n) (v is sorted in place) */
static inline double bench_median(double *v, int n)
{
  qsort(v, (size_t)n, sizeof *v, bench_cmp);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

#endif
