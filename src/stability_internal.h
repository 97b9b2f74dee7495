/* stability_internal.h — the linearised motion's coefficients at one state
 * of a steady balloon, shared by the collocation (stability.c) and the
 * shooting method (stability_shoot.c); internal to src/.
 *
 * In first-order form, with u the displacement and q = δT the change of
 * the tension vector, a mode u e^{σt} obeys (docs/model.md, "Linear
 * stability")
 *   (u, q)' = J (u, q) + (0, σ² u + σ (G + C1) u),
 * J the Jacobian of the steady right-hand side (r, T)' = f (rhs.c) with
 * l0 and Λ held:
 *   u' = Jrt q        (the compliance ∂r'/∂T = (λ/p)(I − t tᵀ) + ∂λ/∂p t tᵀ),
 *   q' = Jtr u + Jtt q  (−(u_x, u_y, 0) and the drag's change with r and r'),
 * G u = 2 e_z × u (Coriolis) and C1 = ∂(drag)/∂w the drag's change with the
 * string's velocity w = r_t + e_z × r:
 *   C1 u = c (|n| δn + (n·δn) n/|n|),  δn = λ² u − (r'·u) r',
 * which tends to 0 with |n| (|n| n is once, not twice, differentiable at
 * n = 0: at the fixed eyelet and along an on-axis string its linearisation
 * is 0). */
#ifndef BALLOON_STABILITY_INTERNAL_H
#define BALLOON_STABILITY_INTERNAL_H

#include "balloon/model.h"
#include "rhs.h"

typedef struct {
  balloon_model model;      /* the solver's, in the 6-state layout */
  balloon_rhs rhs;          /* reads model: never copy a lin_ctx */
  double pe;                /* the balloon's eyelet tension */
} lin_ctx;

void lin_ctx_init(lin_ctx *c, const balloon_model *m, double pe);

/* The local quantities of the 6-state y = (r, T) (and, if ydot is not
 * NULL, the steady right-hand side): BALLOON_OK or a status.  With
 * softening and Λ = λ_e the fixed eyelet sits at the law's kink: there,
 * and wherever p is within round-off (1e-12) of p_e, the compliance ∂λ/∂p is the
 * softened side's limit 0 (the side the string unloads on; the two sides
 * differ at the one point s = 0 only, which the continuous problem does
 * not see, while an integrator flipping between them stalls). */
int lin_local(lin_ctx *c, const double *y, balloon_local *loc, double *ydot);

/* out = J (u, q) for the 6-vector uq (real). */
void lin_apply(const lin_ctx *c, const balloon_local *loc, const double *y, const double *uq, double *out);

/* out = C1 u (real). */
void lin_drag_velocity(const lin_ctx *c, const balloon_local *loc, const double *u, double *out);

/* The coefficients at one point, 3 × 3 column-major. */
typedef struct {
  double t[3];              /* unit tangent */
  double g, dlam;           /* p/λ and ∂λ/∂p (0 where the law's slope is infinite) */
  double Jtr[9], Jtt[9], C1[9];
} lin_point;

int lin_point_at(lin_ctx *c, const double *r, const double *T, lin_point *pt);

#endif
