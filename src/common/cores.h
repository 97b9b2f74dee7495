/* cores.h — what a threads option of 0 means: every core online, at least
 * one and at most eight (the trace's rows, the map's curves). */
#ifndef BALLOON_COMMON_CORES_H
#define BALLOON_COMMON_CORES_H

#include <unistd.h>

static inline int balloon_threads_or_cores(int threads)
{
  if (threads != 0) return threads;
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  return cores < 1 ? 1 : cores > 8 ? 8 : (int)cores;
}

#endif
