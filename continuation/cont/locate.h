/* locate.h — test functions on a traced curve, their zeros, and switching
 * branches at a branch point.
 *
 * A test function ψ maps a curve point to a number whose sign change
 * between two accepted points announces a special point: ψ = t_k (the
 * tangent's k-th component) for a fold in unknown k, ψ = det [J; tᵀ] for
 * a simple branch point, ψ = u_k − c for a user event (a target value).
 * The caller evaluates the tests on every accepted step and calls
 * cont_locate on a sign change.
 *
 * cont_locate finds the zero along the curve between the two points by
 * Brent's method (inverse quadratic interpolation with bisection as a
 * safeguard; order ≈ 1.8) in the chord parameter σ: each evaluation
 * corrects onto the curve on the hyperplane through a + σ(b − a) normal
 * to the chord, and uses the exact tangent there.  It returns the zero and
 * the points that bracket it at the end, whose spread is the error
 * estimate. */
#ifndef CONT_LOCATE_H
#define CONT_LOCATE_H

#include "tracer.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef double (*cont_test_fn)(const cont_point *pt, void *ctx);

/* ψ = t_k, with ctx pointing at the int k */
double cont_test_fold(const cont_point *pt, void *ctx);
/* ψ = det [J; tᵀ] (ctx unused) */
double cont_test_branch(const cont_point *pt, void *ctx);

typedef struct {
  int k;
  double value;
} cont_event;
/* ψ = u_k − value, with ctx pointing at a cont_event */
double cont_test_event(const cont_point *pt, void *ctx);

typedef struct {
  cont_point at;            /* the zero */
  cont_point lo, hi;        /* the final bracket */
  double *chord;            /* unit chord a → b (weighted): the branch's direction
                               through the zero, where at.t may be undefined (a
                               branch point makes the bordered matrix singular) */
  double psi_lo, psi_hi;    /* the test function at lo and hi (set by cont_locate and
                               cont_locate_from only) */
  int evaluations;          /* corrections spent */
} cont_located;

/* Storage for a located point of p, as for cont_point (every cont_located
 * *out below must be initialised so); copy with cont_located_copy. */
int cont_located_init(cont_located *loc, const cont_problem *p);
void cont_located_free(cont_located *loc);
void cont_located_copy(cont_located *dst, const cont_located *src);

/* The chord a → b of a bracket: the curve's points by the chord parameter
 * σ ∈ [0, 1], as cont_locate takes them, each corrected on the hyperplane
 * (weighted) normal to b − a through a + σ (b − a), oriented by a's
 * tangent.  For a locator of the caller's own on the same points. */
typedef struct {
  cont_tracer *tr;
  const cont_point *a;
  int n;
  double *d, *normal, *u;   /* b − a, its weighted normal, scratch */
  double dd;                /* d · normal */
} cont_chord;

int cont_chord_init(cont_chord *c, cont_tracer *tr, const cont_point *a, const cont_point *b);   /* CONT_OK, CONT_ENOMEM */
void cont_chord_free(cont_chord *c);
/* the curve's point at σ into out: CONT_OK or the corrector's status */
int cont_chord_point(cont_chord *c, double sigma, cont_point *out);
/* the chord parameter of a point: its projection on the chord, weighted */
double cont_chord_param(const cont_chord *c, const cont_point *pt);

/* Zero of psi between a and b (psi(a), psi(b) of opposite signs), to
 * sigma_tol in the chord parameter. */
int cont_locate(cont_tracer *tr, const cont_point *a, const cont_point *b, cont_test_fn psi,
                void *ctx, double sigma_tol, cont_located *out);
/* The same with psi(a) and psi(b) given (the caller has them already:
 * psi is then evaluated only between a and b). */
int cont_locate_from(cont_tracer *tr, const cont_point *a, const cont_point *b, double psi_a, double psi_b,
                     cont_test_fn psi, void *ctx, double sigma_tol, cont_located *out);
/* cont_locate_from, done as soon as an interpolation step from the best
 * point would be below sigma_tol (converging superlinearly, the zero is
 * then within about that step of it), where Brent would step by sigma_tol
 * to bracket it that closely: one evaluation fewer, the final bracket (lo
 * the zero, hi) then wider than sigma_tol.  For a first stage that only
 * starts a finer method. */
int cont_locate_near(cont_tracer *tr, const cont_point *a, const cont_point *b, double psi_a, double psi_b,
                     cont_test_fn psi, void *ctx, double sigma_tol, cont_located *out);

/* A fold in unknown k located by Newton on the minimally augmented system
 *   F(u) = 0,   g(u) = 0,
 * g from [[A, b], [cᵀ, 0]] [v; g] = [0; 1] with A = ∂F/∂(u without u_k)
 * and b, c the left and right null vectors of A at the start; its gradient
 * g_u = −wᵀ (∂A/∂u) v (w from the transposed system) needs the problem's
 * second derivatives (problem->fuu).  Newton runs in KINSOL with F's rows
 * of the Jacobian exact at every iterate and g_u's from the last point the
 * second derivatives were evaluated at: again only when the residual,
 * above the noise floor, falls by less than 10 times in an iteration (each
 * costs a second-order shot; from a start O(h⁴) off, the first iterate's
 * suffice and convergence is superlinear).  With the tracer's fold_exact
 * they are evaluated at every iterate: Newton proper, quadratic (the tests
 * check the second derivatives so).  residuals[] (if not NULL, room for 32)
 * receives max(|F|, |g|) at every evaluation, in order. */
typedef struct {
  int iterations, evaluations;
  int second_order;         /* evaluations of the second derivatives */
  double residuals[32];     /* (a record of the iteration, not sized by the problem) */
  int nresiduals;
  double error;             /* estimate of u_k's error: the last correction times the residual's reduction over it */
} cont_fold_stats;

int cont_fold_newton(cont_tracer *tr, int k, const cont_point *start, cont_point *out,
                     cont_fold_stats *stats);

/* A fold in unknown k between a and b.  With second derivatives: Newton on
 * the minimally augmented system from the point where the cubic Hermite
 * interpolant of the step (values and tangents at a and b) turns in u_k
 * (O(h⁴) off, found without evaluating anything), kept when its fold lies
 * on the step; failing that, from Brent's point (cont_locate on t_k to 3 %
 * of the step); failing both, or without second derivatives, Brent to
 * round-off.  After Newton out->lo and out->hi differ in u_k by its error
 * estimate (cont_fold_stats.error), after Brent they are its final
 * bracket: their spread estimates the location error either way. */
int cont_locate_fold(cont_tracer *tr, const cont_point *a, const cont_point *b, int k,
                     cont_located *out);

/* A fold located on a coarser evaluation of the same curve (the path's
 * tolerance), re-located by tr's problem: Newton on the minimally
 * augmented system from the coarse fold, a step or two.  The bracket is
 * set as cont_locate_fold's after Newton; CONT_ENOCONV if Newton fails. */
int cont_fold_refine(cont_tracer *tr, const cont_located *coarse, int k, cont_located *out);

/* At a located simple branch point: a point on the other branch, a
 * distance eps along the null direction of J orthogonal to the traced
 * branch (bp->chord), on side ±1, and the direction to trace it in. */
int cont_switch(cont_tracer *tr, const cont_located *bp, double eps, int side, double *u_start,
                double *direction);

/* Where u_k = value between a and b (on opposite sides of it): one
 * correction on the hyperplane u_k = value (exact there, up to the
 * corrector's tolerance), or Brent on cont_test_event if that fails. */
int cont_locate_event(cont_tracer *tr, const cont_point *a, const cont_point *b, int k, double value,
                      cont_located *out);

/* From u on the curve, step along it (along dir, then against it) until
 * the tangent's k-th component changes sign, and locate that fold: at
 * most max_steps steps each way, turning round when |t_k| grows over the
 * first two.  CONT_ENOCONV when there is none within reach. */
int cont_fold_near(cont_tracer *tr, const double *u, const double *dir, int k, int max_steps,
                   cont_located *out);

/* The same for a zero of a test function psi(pt, ctx): from u, step along
 * dir (then against it) until psi changes sign, and locate that zero by
 * cont_locate_from to sigma_tol; at most max_steps steps each way,
 * turning round when |psi| grows over the first two.  A point where psi
 * is NaN (it could not follow so long a step: a tracked eigenvalue, say)
 * is stepped to again from the last, in a quarter of the step (six
 * times at most).  CONT_ENOCONV when there is none within reach. */
int cont_zero_near(cont_tracer *tr, const double *u, const double *dir, cont_test_fn psi, void *ctx,
                   double sigma_tol, int max_steps,
                   cont_located *out);

#ifdef __cplusplus
}
#endif

#endif
