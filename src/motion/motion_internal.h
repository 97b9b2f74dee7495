/* motion_internal.h — what the Hopf analysis (criticality.c) reads of the
 * N-element motion model beyond motion.h: its Jacobian as a band, and
 * whether its right-hand side is smooth enough for normal forms; internal
 * to src/. */
#ifndef BALLOON_MOTION_INTERNAL_H
#define BALLOON_MOTION_INTERNAL_H

#include "balloon/motion.h"

/* The Jacobian's half-bandwidth: the state is laid out node by node (r_i,
 * v_i), and a node's acceleration reads its neighbours', so |row − col| ≤
 * 6 + 5. */
enum { MOTION_BAND = 11 };

/* ∂f/∂y at y and the current time into LAPACK band storage: entry (i, j)
 * at ab[off + i − j + j ldab] (off ≥ MOTION_BAND; the band's other rows
 * are left as they are) */
void motion_jacobian_band(balloon_motion *mo, const double *y, double *ab, int ldab, int off);

/* NULL when f is smooth (three times differentiable) at the state y, else
 * why not, in words: an element slack or at the law's kink (a fixed Λ
 * crossed, or Λ = λ_e tied to the first element), or the drag's |n| n at
 * n = 0 at a node. */
const char *motion_nonsmooth(balloon_motion *mo, const double *y);

#endif
