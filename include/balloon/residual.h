/* residual.h — the shooting residual's layout, shared by every solver
 * (Newton, multiple shooting, the curves): which quantity is held, the
 * launch unknowns in their one order, the residual's rows from a finished
 * shot, a solution's record, the canonical form of a shot, and Δ0.
 * Pure functions of the model: no solver here (solve.h has those). */
#ifndef BALLOON_RESIDUAL_H
#define BALLOON_RESIDUAL_H

#include "balloon/model.h"
#include "balloon/shoot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  BALLOON_FIX_L0,   /* l0 given; unknowns p_e, α (, β) */
  BALLOON_FIX_PE,   /* p_e given; unknowns α (, β), l0 */
  BALLOON_FIX_NONE  /* neither (a curve's launch unknowns: p_e, α (, β), l0) */
} balloon_fix;

typedef enum {
  BALLOON_SHOOTING_SINGLE,    /* one shot over the whole string */
  BALLOON_SHOOTING_MULTIPLE,  /* always M segments */
  BALLOON_SHOOTING_AUTO       /* single, unless ill-conditioned or not converging */
} balloon_shooting;

/* Why the final Newton used the shooting it did. */
typedef enum {
  BALLOON_WHY_SINGLE,         /* single shooting, well conditioned (or asked for) */
  BALLOON_WHY_REQUESTED,      /* multiple shooting was asked for */
  BALLOON_WHY_GROWTH,         /* auto: single shooting's growth exceeded the limit */
  BALLOON_WHY_NOCONV          /* auto: single-shooting Newton did not converge */
} balloon_shooting_why;

typedef struct {
  balloon_shot shot;       /* the balloon: p_e, α, β, l0 */
  int newton_iterations;   /* of the final Newton solve */
  double residual;         /* max |R_i| at the solution */
  long shots, steps;       /* work spent on the whole solve */
  /* how the final Newton shot (balloon_solver_newton) */
  int segments;            /* 1: single shooting; M: multiple shooting */
  balloon_shooting_why why;
  double growth;           /* single shooting's amplification at the answer (NaN: not measured) */
  double single_residual;  /* multiple shooting: one shot's end residual from the launch found */
  double continuity;       /* multiple shooting: largest continuity defect */
} balloon_solution;

/* Where p_e, α, β, l0 stand in the columns of a residual's Jacobian. */
enum { BALLOON_U_PE, BALLOON_U_ALPHA, BALLOON_U_BETA, BALLOON_U_L0 };

/* The launch unknowns of the shooting residual, in the one order every
 * solver lays them out in (Newton, multiple shooting, the curves):
 * p_e (unless held), α, β (with drag only), l0 (unless held), as
 * BALLOON_U_* into unknowns.  Returns their number. */
int balloon_launch_unknowns(const balloon_model *m, balloon_fix fix, int unknowns[4]);

/* Which components of r(l0) the residual holds: x, z planar; x, y, z with
 * drag.  Returns their number. */
int balloon_residual_components(const balloon_model *m, int eq[3]);

/* The residual R = r(l0) − (ρ_e, 0, 0) of a finished shot, in those
 * components, and (J not NULL) its derivatives by (p_e, α, β, l0) from the
 * shot's sensitivities (zero for any not asked of the shot) and r'(l0).
 * The one place a shot becomes a residual.  Returns the row count. */
int balloon_residual_rows(const balloon_model *m, const balloon_shot_result *res, double R[3],
                          double J[3][4]);

/* (α, β) and (−α, β + π) launch the same string: with drag, rewrite a
 * shot with α ≥ 0 and β in (−π, π] (planar shots are left alone). */
void balloon_shot_canonical(const balloon_model *m, balloon_shot *x);

/* Δ0 = (l0 − h)/l0 and back. */
double balloon_delta0_of_l0(const balloon_model *m, double l0);
double balloon_l0_of_delta0(const balloon_model *m, double delta0);

#ifdef __cplusplus
}
#endif

#endif
