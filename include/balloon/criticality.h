/* criticality.h — whether a Hopf point of a steady balloon is gentle or
 * violent: the first Lyapunov coefficient of its oscillating pair
 * (docs/stability.md, "Criticality").
 *
 * It is computed on the N-element motion model (motion.h), the
 * discretisation whose motions `balloon simulate` integrates: at its
 * discrete steady state y0 the pair σ, σ̄ of the Jacobian A nearest the
 * steady spectrum's, its right and left vectors, and the centre
 * manifold's cubic coefficient c1 of ż = σ z + c1 z|z|², from the second
 * and third derivatives of the model's right-hand side (differences of
 * its exact Jacobian along the mode, ε² extrapolated).  The mode is
 * scaled so that the motion y0 + 2 Re(z q) has largest node displacement
 * |z| over a period (simulate's `distance`); then
 *   l1 = Re c1 / Im σ,
 * and where Re σ > 0 is small and l1 < 0 (supercritical) the balloon
 * settles on an oscillation of that largest displacement
 *   A ≈ √(−Re σ / Re c1),
 * while for l1 > 0 (subcritical) it leaves; below the point a
 * subcritical Hopf's unstable cycle of that size bounds the balloons
 * that come back.  The model's own Hopf point lies O(1/N²) from the steady
 * one; c1 converges at second order in 1/N: from N/2 and N it is
 * extrapolated, the extrapolation's change its error, and N is doubled
 * until that error is below a tolerance.  Where the right-hand side is not three times
 * differentiable along the mode (an element at the law's kink: softened
 * with Λ = λ_e, or a fixed Λ crossed inside the string; a slack element;
 * the drag where n = 0) nothing is computed and the reason is given. */
#ifndef BALLOON_CRITICALITY_H
#define BALLOON_CRITICALITY_H

#include "balloon/model.h"
#include "balloon/motion.h"
#include "balloon/shoot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  BALLOON_SUPERCRITICAL,    /* l1 < 0 beyond its error */
  BALLOON_SUBCRITICAL,      /* l1 > 0 beyond its error */
  BALLOON_CRITICALITY_UNDECIDED,   /* |l1| within its error (near a generalised Hopf point) */
  BALLOON_CRITICALITY_NONSMOOTH    /* the equation of motion not smooth enough: see why */
} balloon_criticality_kind;

const char *balloon_criticality_name(balloon_criticality_kind k);   /* "supercritical", …, "nonsmooth" */

/* The pair and its normal form on one motion model, at its current state
 * (a motion just made: at rest in its discrete steady state). */
typedef struct {
  double re, im;            /* σ, the pair's upper member */
  double c1_re, c1_im;      /* the cubic coefficient */
  double c1_error;          /* the differences' share in c1 */
  double lyapunov;          /* Re c1 / Im σ */
  double residual;          /* of the eigenpair, relative to |A| */
  const char *why;          /* not NULL: not smooth there (static text), nothing else set */
} balloon_motion_hopf;

/* The pair nearest re ± i im (im > 0); with mode not NULL, its vectors
 * there (4 n doubles: Re q, Im q, Re p, Im p; n = balloon_motion_states):
 * q scaled so that the motion y0 + 2 Re(z q e^{iσt}) has largest node
 * displacement |z|, p the left vector with pᴴ q = 1, so that pᴴ (y − y0)
 * is the mode's z in a state y near y0.
 * BALLOON_OK (with why set when not smooth), BALLOON_ENOMEM,
 * BALLOON_ENOCONV (the pair not found). */
int balloon_motion_hopf_at(balloon_motion *mo, double re, double im, double *mode, balloon_motion_hopf *out);

typedef struct {
  int elements;             /* N of the first model (≥ 8) [80], checked against N/2 */
  int max_elements;         /* N doubled until the error is below tol |l1|, at most to this [2560] */
  double tol;               /* [1e-2] */
  double atol;              /* or below this (near a generalised Hopf point, where l1 → 0) [0] */
} balloon_criticality_opts;

balloon_criticality_opts balloon_criticality_defaults(void);

typedef struct {
  balloon_criticality_kind kind;
  const char *why;          /* NONSMOOTH: why (static text); else NULL */
  int elements;             /* the finest N used */
  double re, im;            /* the motion model's pair at that N */
  double lyapunov;          /* l1, extrapolated from N/2 and N (second order) */
  double lyapunov_coarse;   /* l1 at N/2 */
  double error;             /* the extrapolation's change plus the differences' share */
  double c1_re;             /* Re c1 likewise: the cycle's A² = −Re σ / Re c1 */
} balloon_criticality;

/* At the steady balloon shot of model m whose spectrum has the pair re ±
 * i im (a located Hopf point: re ≈ 0).  BALLOON_OK (kind set), or the
 * motion model's status (no discrete steady state, the pair not found). */
int balloon_criticality_at(const balloon_model *m, const balloon_shot *shot, double re, double im,
                           const balloon_criticality_opts *o, balloon_criticality *out);

/* A Hopf point as balloon_criticality_at takes it: the model, the
 * balloon, the pair re ± i im. */
typedef struct {
  balloon_model model;
  balloon_shot shot;
  double re, im;
} balloon_hopf_point;

/* balloon_criticality_at for count points on up to threads threads (0:
 * the cores online, at most 8), each one's status into st[k]. */
void balloon_criticality_many(int count, const balloon_hopf_point *pts, const balloon_criticality_opts *o, int threads,
                              balloon_criticality *out, int *st);

#ifdef __cplusplus
}
#endif

#endif
