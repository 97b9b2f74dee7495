/* refine.h — a traced point re-converged at a higher accuracy.
 *
 * Following a curve needs far less accuracy than the points one keeps:
 * the path can be traced at a loose tolerance and each kept point then
 * corrected at the tight one.  The correction is a chord iteration on
 *   [F(u); normalᵀ(v − v0)] = 0     (v the weighted unknowns)
 * with the point's own Jacobian from the path (cont_point.J), so it costs
 * residual evaluations only.  From a point the path put within ε of the
 * curve, with a Jacobian good to η, one chord step lands within ~ηε + ε²:
 * typically one step and one check.  The point returned is the one the
 * last evaluation was made at, so anything the problem computed there
 * (for balloons: the profile) belongs to it, and the correction that
 * evaluation asked for — not applied — is its error estimate.
 *
 * As with GSL's solvers the caller drives the loop (init, then iterate
 * until it stops returning CONT_CONTINUE), and may change how the problem
 * evaluates between iterations; cont_refine runs the whole loop. */
#ifndef CONT_REFINE_H
#define CONT_REFINE_H

#include "problem.h"
#include "tracer.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int max_evals;   /* residual evaluations before giving up [4] */
  double tol;      /* settled when ‖δ_j / (1 + |u_j|)‖∞ ≤ tol after a step (≤ tol/100
                      at the path's point itself) [1e-8]: the evaluation's noise floor */
} cont_refine_opts;

cont_refine_opts cont_refine_defaults(void);

typedef struct cont_klu cont_klu;

typedef struct {
  /* the state, read it after each iteration */
  double *u;                      /* the point: the next (or, when settled, last) evaluation's */
  double *correction;             /* the chord step the last evaluation asked for */
  double residual;                /* max |F_i| at the last evaluation */
  int evaluations;
  /* set up by cont_refiner_init, released by cont_refiner_free */
  const cont_problem *p;
  double *J, *normal, *F, *A;
  cont_klu *klu;                  /* sparse problems: [J; normalᵀ] factored once */
  cont_refine_opts o;
} cont_refiner;

/* Start refining pt (its u and J) on problem p, which evaluates F at the
 * higher accuracy, holding normal·(v − v_pt) = 0 (normal in weighted
 * units, as a point's tangent; e_k holds u_k).  CONT_OK or CONT_ENOMEM;
 * either way cont_refiner_free releases it. */
int cont_refiner_init(cont_refiner *r, const cont_problem *p, const cont_point *pt, const double *normal,
                      const cont_refine_opts *o);
void cont_refiner_free(cont_refiner *r);

/* One evaluation of F at r->u: CONT_OK when settled (u is the refined
 * point, correction its error), CONT_CONTINUE after a chord step (u
 * moved), CONT_EFUNC if F cannot be evaluated, CONT_ENOCONV if the steps
 * do not settle within max_evals. */
int cont_refiner_iterate(cont_refiner *r);

/* The whole loop (init and iterate; free it after). */
int cont_refine(cont_refiner *r, const cont_problem *p, const cont_point *pt, const double *normal,
                const cont_refine_opts *o);

#ifdef __cplusplus
}
#endif

#endif
