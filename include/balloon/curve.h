/* curve.h — the balloon problem as the generic continuation layer sees it.
 *
 * Unknowns u = (p_e, α, [β,] l0 [, q]): the shot inputs (β only with
 * drag) and, when a model parameter q is continued, q itself.  Equations:
 * the shooting residual r(l0) − (ρ_e, 0, 0) (2 planar, 3 with drag) and,
 * with q, one more that holds l0 or p_e at its value.  The Jacobian is
 * exact (forward sensitivities, including ∂/∂q).  The invariant is the
 * number of axis crossings.
 *
 * The curve owns its model: balloon_curve_create copies the solver's
 * model and configuration (balloon_solver_clone) into a solver of its
 * own, and fixes the model's kind there (the drag system when d_n is
 * continued, even from d_n = 0), so tracing never changes the caller's
 * solver.  The adapter writes q into its own model before each shot. */
#ifndef BALLOON_CURVE_H
#define BALLOON_CURVE_H

#include "balloon/profile.h"
#include "balloon/solve.h"
#include <cont/pool.h>
#include <cont/problem.h>
#include <cont/tracer.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The most of a balloon's own unknowns a curve has: p_e, α, β, l0, q
 * (balloon_curve_layout.n; a multiple-shooting curve has more after
 * them: its problem's n). */
enum { BALLOON_CURVE_MAX_N = 5 };

/* The continued parameter q is one of balloon_param's model parameters
 * (BALLOON_GAMMA, _H, _DN, _B, _LAMBDA, _EYELET_RADIUS; shoot.h), or
 * BALLOON_NONE for the p_e–Δ0 curve itself. */

/* "gamma", "h", "dn", "b", "Lambda", "eyelet-radius" → the parameter;
 * BALLOON_NONE for any other name.  balloon_param_name is the inverse
 * ("" for the others). */
int balloon_param_of(const char *name);
const char *balloon_param_name(balloon_param q);

/* Where q lives in the model (NULL for BALLOON_NONE and the shot's p_e, α, β). */
double *balloon_param_slot(balloon_model *m, balloon_param q);

/* A continuation in the model parameter q over [from, to]: q a model
 * parameter and the range finite and not empty ("q", "from, to" in *why
 * otherwise: balloon_param_range_check), then m at its start (q = from;
 * the drag system, with β, all along when q is d_n, even at d_n = 0),
 * checked (*why the model's field at fault).  BALLOON_OK or BALLOON_EINVAL. */
int balloon_param_range_check(balloon_param q, double from, double to, const char **why);
int balloon_model_continued(balloon_model *m, balloon_param q, double from, const char **why);

typedef struct balloon_curve balloon_curve;

/* The curve of s's model (copied; see above).  fix says which of l0, p_e
 * the extra equation holds (only with a q).  NULL on failure, with
 * *status (if not NULL) BALLOON_EINVAL and *why (if not NULL; static
 * text) naming the argument at fault — q not a parameter of the model (Λ
 * when Λ = λ_e; d_n with the planar kind), fix neither l0 nor p_e — or
 * BALLOON_ENOMEM. */
balloon_curve *balloon_curve_create(const balloon_solver *s, balloon_param q, balloon_fix fix,
                                    double fixed_value, int *status, const char **why);
void balloon_curve_free(balloon_curve *c);

/* The p_e–Δ0 curve by multiple shooting over segments (2..256) of equal
 * undeformed length: unknowns the launch's, p_e, α, (β,) l0 as above, then
 * the states at the segments' ends; the Jacobian sparse (its pattern on the
 * problem: the tracer factors with KLU); no second derivatives (folds are
 * located by Brent).  Where single shooting amplifies perturbations of the
 * launch too much (long strings, strong drag) each segment's do not.
 * NULL on failure, with *status and *why as balloon_curve_create's
 * (BALLOON_EINVAL: segments out of 2..256). */
balloon_curve *balloon_curve_create_multiple(const balloon_solver *s, int segments, int *status, const char **why);

/* Its segments (1: single shooting). */
int balloon_curve_segments(const balloon_curve *c);

/* The problem (its params are the curve: problem->params == c). */
const cont_problem *balloon_curve_problem(const balloon_curve *c);

/* The curve's own solver (its shots; its counters). */
balloon_solver *balloon_curve_solver(balloon_curve *c);

/* Set a model parameter of the curve's model (one not continued: a fold
 * followed in it, say).  BALLOON_OK, or BALLOON_EINVAL (the continued q,
 * or a value the model refuses: the model is left as it was). */
int balloon_curve_set(balloon_curve *c, balloon_param q, double value);

/* The value a curve with a q holds fixed (its l0 or p_e: fix at create). */
void balloon_curve_set_held(balloon_curve *c, double value);

/* Where each quantity sits in u (−1 when absent); held: with a continued
 * q, the one of l0 and p_e that an equation holds fixed (it cannot fold);
 * n: how many these are, first in u (≤ BALLOON_CURVE_MAX_N; a
 * multiple-shooting curve's interior states follow them). */
typedef struct { int pe, alpha, beta, l0, q, held, n; } balloon_curve_layout;
balloon_curve_layout balloon_curve_layout_of(const balloon_curve *c);

/* shot (and q's current model value) → u, all balloon_curve_problem(c)->n
 * unknowns of it (a multiple-shooting curve's interior states too: size u
 * from the problem, not by BALLOON_CURVE_MAX_N); BALLOON_OK, or why a
 * multiple-shooting curve's sampled shot (its interior states) failed.
 * unpack: u → shot, nothing else changed; shot_at: the same, and the
 * curve's own model set to u's q, for a shot of the curve's solver at u. */
int balloon_curve_pack(const balloon_curve *c, const balloon_shot *shot, double *u);
void balloon_curve_unpack(const balloon_curve *c, const double *u, balloon_shot *shot);
void balloon_curve_shot_at(balloon_curve *c, const double *u, balloon_shot *shot);

/* The tracer's options for this curve with shots at tolerance rtol: Newton
 * stops at max|F| ≤ rtol (times the residual scale) and accepts a stall
 * below 100 rtol, the residual's noise floor (10–20 rtol at rtol 1e-12);
 * folds watched in p_e, l0 and q, less the one an equation holds (its
 * tangent component is round-off).  The other fields are the defaults. */
cont_tracer_opts balloon_curve_tracer_opts(const balloon_curve *c, double rtol);

/* The model the curve's shots use (its own; q is written into it). */
const balloon_model *balloon_curve_model(const balloon_curve *c);

/* With on, an evaluation of F alone (no Jacobian) is one sampled shot
 * that also takes the profile at u, cached for balloon_curve_profile:
 * refining a point (cont_refine) then leaves its profile at hand. */
void balloon_curve_sample_residuals(balloon_curve *c, int on);

/* Profile of the balloon at u (cached: the invariant has usually just
 * computed it). */
int balloon_curve_profile(balloon_curve *c, const double *u, balloon_profile *out);

/* A pool (cont/pool.h) that refines a trace's rows onto this curve at
 * fine's accuracy: each of threads workers solves with a clone of fine
 * (tightened further, row by row, where the string is long and
 * stretched), one sampled shot per chord step so the settling one leaves
 * the row's profile (the result's extra is a balloon_profile).  NULL
 * without memory or a thread. */
cont_pool *balloon_curve_pool(const balloon_solver *fine, balloon_param q, balloon_fix fix, double fixed_value,
                              int threads);

/* Every balloon found with undeformed length l0, sorted by p_e: the
 * families met by the angle scan at the tensions of stretch 1.5 and 2, each traced
 * both ways in l0 up to λ_e = 4 (src/curve/solve_all.c: curves of this header
 * and the branch driver). */
int balloon_solve_l0_all(balloon_solver *s, double l0, balloon_solution *list, int max, int *count);

/* The shots and integrator steps a pool's workers have spent. */
void balloon_curve_pool_counts(const cont_pool *pool, long *shots, long *steps);

#ifdef __cplusplus
}
#endif

#endif
