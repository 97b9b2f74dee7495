/* curve.h — the balloon problem as the generic continuation layer sees it.
 *
 * Unknowns u = (p_e, α, [β,] l0 [, q]): the shot inputs (β only with
 * drag) and, when a model parameter q is continued, q itself.  Equations:
 * the shooting residual r(l0) − (ρ_e, 0, 0) (2 planar, 3 with drag) and,
 * with q, one more that holds l0 or p_e at its value.  The Jacobian is
 * exact (forward sensitivities, including ∂/∂q).  The invariant is the
 * number of axis crossings.  The adapter writes q into the solver's model
 * before each shot, so the model stays the one place parameters live. */
#ifndef BALLOON_CURVE_H
#define BALLOON_CURVE_H

#include "balloon/profile.h"
#include "balloon/solve.h"
#include "problem.h"

typedef enum {
  BALLOON_Q_NONE,           /* the p_e–Δ0 curve itself */
  BALLOON_Q_GAMMA, BALLOON_Q_H, BALLOON_Q_DN, BALLOON_Q_B, BALLOON_Q_LAMBDA,
  BALLOON_Q_EYELET_RADIUS
} balloon_param;

/* "gamma", "h", "dn", "b", "Lambda", "eyelet-radius" → the enum; −1 if none */
int balloon_param_of(const char *name);

/* Where q lives in the model (NULL for BALLOON_Q_NONE). */
double *balloon_param_slot(balloon_model *m, balloon_param q);

typedef struct balloon_curve balloon_curve;

/* fix says which of l0, p_e the extra equation holds (only with a q). */
balloon_curve *balloon_curve_create(balloon_solver *s, balloon_param q, balloon_fix fix,
                                    double fixed_value);
void balloon_curve_free(balloon_curve *c);

const cont_problem *balloon_curve_problem(const balloon_curve *c);

/* Where each quantity sits in u (−1 when absent); held: with a continued
 * q, the one of l0 and p_e that an equation holds fixed (it cannot fold). */
typedef struct { int pe, alpha, beta, l0, q, held; } balloon_curve_layout;
balloon_curve_layout balloon_curve_layout_of(const balloon_curve *c);

/* shot (and q's current model value) → u, and back (u → shot, model q). */
void balloon_curve_pack(const balloon_curve *c, const balloon_shot *shot, double *u);
void balloon_curve_unpack(balloon_curve *c, const double *u, balloon_shot *shot);

/* The model the curve's shots use (the solver's; q is written into it). */
const balloon_model *balloon_curve_model(const balloon_curve *c);

/* With on, an evaluation of F alone (no Jacobian) is one sampled shot
 * that also takes the profile at u, cached for balloon_curve_profile:
 * refining a point (cont_refine) then leaves its profile at hand. */
void balloon_curve_sample_residuals(balloon_curve *c, int on);

/* Profile of the balloon at u (cached: the invariant has usually just
 * computed it). */
int balloon_curve_profile(balloon_curve *c, const double *u, balloon_profile *out);

#endif
