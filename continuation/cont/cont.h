/* cont.h — libcont, the generic continuation layer, in one include.
 *
 * Trace the solution curve of your own F(u) = 0 (n − 1 equations in n
 * unknowns, an exact Jacobian, dense or sparse) through its folds and
 * branch points:
 *   problem.h  the problem (a size, function pointers, a pattern)
 *   branch.h   the branch driver: a whole curve, its special points, observers
 *   tracer.h   pseudo-arclength steps, a loop the caller drives
 *   locate.h   folds, branch points and events located; branch switching
 *   foldcont.h a fold followed in a second parameter
 *   refine.h   a point re-converged at a higher accuracy; pool.h, many in threads
 *   newton.h   Newton (KINSOL) on a square system; dense.h, small dense algebra
 * Compile with `pkg-config --cflags --libs cont`; docs/library.md shows it. */
#ifndef CONT_CONT_H
#define CONT_CONT_H

#include <cont/version.h>
#include "system.h"
#include "problem.h"
#include "newton.h"
#include "dense.h"
#include "tracer.h"
#include "locate.h"
#include "refine.h"
#include "pool.h"
#include "branch.h"
#include "foldcont.h"

#endif
