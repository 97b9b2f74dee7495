/* balloon.h — the balloon library in one include: steady balloons of a
 * rotating rubber string (docs/model.md), found by shooting and traced
 * with libcont (<cont/cont.h>).
 *   model.h, material.h  the scene's physics
 *   shoot.h              one shot, with forward sensitivities
 *   solve.h              balloons: Newton and the strategies that need no guess
 *   curve.h              a balloon curve as a cont_problem, and its row pool
 *   profile.h            what a balloon looks like (stretch, radius, crossings)
 *   stability.h          the spectrum of its small motions
 *   motion.h             the string in motion (method of lines, CVODE BDF, KLU)
 *   criticality.h        whether a Hopf point is gentle or violent (first Lyapunov coefficient)
 *   status.h             the status codes and their words
 * Compile with `pkg-config --cflags --libs balloon`; docs/library.md. */
#ifndef BALLOON_BALLOON_H
#define BALLOON_BALLOON_H

#include <cont/cont.h>   /* the continuation layer the curves are traced with */

/* balloon and libcont are released together: one version */
#define BALLOON_VERSION_STRING CONT_VERSION
#define BALLOON_VERSION_MAJOR CONT_VERSION_MAJOR
#define BALLOON_VERSION_MINOR CONT_VERSION_MINOR
#define BALLOON_VERSION_PATCH CONT_VERSION_PATCH
#define BALLOON_VERSION_NUMBER CONT_VERSION_NUMBER

#include "balloon/status.h"
#include "balloon/material.h"
#include "balloon/model.h"
#include "balloon/shoot.h"
#include "balloon/solve.h"
#include "balloon/profile.h"
#include "balloon/curve.h"
#include "balloon/motion.h"
#include "balloon/criticality.h"
#include "balloon/stability.h"
#include "balloon/curve_stability.h"
#include "balloon/trace.h"
#include "balloon/folds.h"
#include "balloon/boundary.h"
#include "balloon/map.h"
#include "balloon/find.h"
#include "balloon/settings.h"
#include "balloon/simulation.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The version of the library linked (BALLOON_VERSION_STRING is the headers'). */
const char *balloon_version(void);

#ifdef __cplusplus
}
#endif

#endif
