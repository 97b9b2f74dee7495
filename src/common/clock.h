/* clock.h — monotonic wall time in seconds: what every cost figure
 * (a trace's, a search's, a simulation's, a map's, a batch job's) is
 * measured in. */
#ifndef BALLOON_COMMON_CLOCK_H
#define BALLOON_COMMON_CLOCK_H

#include <time.h>

static inline double balloon_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif
