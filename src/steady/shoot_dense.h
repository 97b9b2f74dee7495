/* shoot_dense.h — a shot's dense output kept: each CVODES step's
 * interpolating polynomial (its Nordsieck array as Taylor coefficients at
 * the step's end), so that the state can be had anywhere along the string
 * after the shot, at any number of points, without a second shot.  Within
 * a step this is the very polynomial CVodeGetDky evaluates.  Internal to
 * libballoon (the stability's grid, stability_grid.c). */
#ifndef BALLOON_SHOOT_DENSE_H
#define BALLOON_SHOOT_DENSE_H

#include <stddef.h>

#include <sundials/sundials_nvector.h>

#include "balloon/shoot.h"

typedef struct {
  double t0, t1;            /* where it holds, in the integrator's variable (cut at a restart) */
  double tn;                /* its expansion point, the step's end */
  double s0, s1;            /* s at t0 and t1 */
  int q;                    /* its degree */
  size_t at;                /* its (q + 1) × ny coefficients in shot_dense.c */
} dense_step;

typedef struct shot_dense {
  int ny;                   /* the integrator's state length */
  int n;                    /* the balloon's states, 4 (planar) or 6 */
  int clocked;              /* the variable is the tension clock τ and s is state n; else it is s */
  dense_step *step;
  int nsteps, cap;
  double *c;                /* the coefficients, y(t) = Σ_k c_k (t − tn)^k */
  size_t nc, ccap;
  long last_nst;            /* the integrator's step count at the last step kept */
  int failed;               /* out of memory, or the integrator would not say: the steps are not all kept */
  N_Vector work;
} shot_dense;

void shot_dense_free(shot_dense *d);

/* A shot as balloon_shoot_at's with the ends as its only grid points
 * (fn gets the ends, the extrema of ρ, the axis crossings and the kinks),
 * its steps kept in *d (emptied first).  With the quadrature method the
 * shot is taken but d stays empty (d->nsteps 0). */
int balloon_shoot_dense(balloon_shooter *sh, const balloon_shot *shot, balloon_sample_fn fn, void *ctx,
                        shot_dense *d);

/* whether sh's dense shots keep their steps (0: it shoots by quadrature,
 * and a dense shot is only for its samples) */
int balloon_shoot_keeps_steps(const balloon_shooter *sh);

/* r and T at s along the string (0 ≤ s ≤ the shot's l0): BALLOON_OK, or
 * BALLOON_EINVAL where no step holds s or the steps are not all kept */
int shot_dense_at(const shot_dense *d, double s, double r[3], double T[3]);

/* ---- for the CVODES core (shoot_core.c) ---- */

/* a shot begins: n balloon states, clocked or not, CVODES's vector like */
void shot_dense_start(shot_dense *d, int n, int clocked, N_Vector like);
/* the step CVODES cv has just taken, if not kept already (from the root
 * function: CVODES calls it after every step) */
void shot_dense_keep(shot_dense *d, void *cv);
/* a restart at t: the last step kept holds up to t only */
void shot_dense_restart(shot_dense *d, double t);

#endif
