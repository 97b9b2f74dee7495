/* solver_twin.h — a second solver kept by a solver, for work done beside
 * it on another thread (the spectrum's two resolutions at once,
 * stability.c).  Private to libballoon. */
#ifndef BALLOON_SOLVER_TWIN_H
#define BALLOON_SOLVER_TWIN_H

#include "balloon/solve.h"

/* s's twin, created on first use and freed with s: a clone whose model,
 * tolerances and shooter settings are brought to s's at each call.  NULL
 * without memory.  Not for use on two threads at once (as s). */
balloon_solver *balloon_solver_twin(balloon_solver *s);

#endif
