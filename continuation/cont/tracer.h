/* tracer.h — pseudo-arclength continuation of a cont_problem's curve.
 *
 * The caller drives the loop (as with GSL's iterate): start once, then
 * step() advances one point and the caller decides what to do with it.
 * Each step predicts along the tangent, corrects by Newton (KINSOL, exact
 * Jacobian) on F(u) = 0 with t·(u − u_pred) = 0, and adapts the step from
 * the tangent's turning angle, the predictor's miss and Newton's count.
 * A step is refused, and retried shorter, when Newton fails, when the
 * tangent turns too far, when the corrected point lies behind the last one
 * along the old tangent, when the step's cubic Hermite interpolant shows
 * two folds of a watched unknown inside it, or when the problem's
 * invariant changes with no fold in between.  The corrector takes plain
 * Newton steps (at most newton_max).  Unknowns may be weighted
 * (problem->scale). */
#ifndef CONT_TRACER_H
#define CONT_TRACER_H

#include "problem.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A point of the curve.  Its arrays are the point's own (cont_point_init
 * allocates them for a problem, cont_point_free releases them); copy one
 * point into another with cont_point_copy, never by assignment. */
typedef struct {
  int n;                  /* unknowns */
  long nj;                /* entries of J (cont_problem_jacobian_size) */
  double *u;              /* the point */
  double *t;              /* unit tangent (in weighted units), continuously oriented */
  double det;             /* det [J; tᵀ]: changes sign at simple branch points only */
  double h;               /* arclength step that reached it */
  int iterations;         /* Newton iterations of its correction */
  double residual;        /* max |F_i| there */
  int invariant;          /* the problem's invariant at accepted points (0 without one) */
  /* F's Jacobian that gave t and det (Newton's last, within a correction
   * of u): as the problem's fdf writes it (dense m × n column-major, or
   * the pattern's nonzeros), in the unknowns' own units; what cont_refine
   * corrects the point with at another accuracy */
  double *J;
} cont_point;

/* Storage for a point of p (contents zero): CONT_OK or CONT_ENOMEM. */
int cont_point_init(cont_point *pt, const cont_problem *p);
void cont_point_free(cont_point *pt);
/* dst (initialised for the same problem) takes src's contents. */
void cont_point_copy(cont_point *dst, const cont_point *src);
/* Exchange two points' contents (and storage): no copy. */
void cont_point_swap(cont_point *a, cont_point *b);

/* A set of unknowns, by index: every unknown (count < 0); the count
 * listed in k; or, with except, every unknown but the count listed.  So
 * "all but a few" is a set for any number of unknowns; a list holds at
 * most CONT_MAX_WATCH, and add and remove say when one would not fit.
 * A value, copied with the options. */
enum { CONT_MAX_WATCH = 16 };
typedef struct {
  int count;
  int k[CONT_MAX_WATCH];
  int except;               /* the listed are the ones left out */
} cont_unknowns;

cont_unknowns cont_unknowns_all(void);
cont_unknowns cont_unknowns_none(void);
/* Add k: CONT_OK, or CONT_EINVAL when k < 0 or the list is full. */
int cont_unknowns_add(cont_unknowns *set, int k);
/* Take k out ("all" becomes "all but k"): CONT_OK, or CONT_EINVAL when
 * k < 0 or the list of those left out is full.  (n: unused, kept for
 * the callers of 0.1.) */
int cont_unknowns_remove(cont_unknowns *set, int k, int n);
int cont_unknowns_has(const cont_unknowns *set, int j);

typedef struct {
  double h0, h_min, h_max;    /* arclength steps, in weighted units */
  double max_angle;           /* largest turn of the tangent per step (rad) */
  double max_miss;            /* largest predictor miss |u − u_pred| (weighted) */
  int newton_target;          /* iterations a step should take (steps grow below it) */
  int newton_max;             /* iterations before a correction is given up */
  double ftol, accept;        /* Newton: stop at max|F| ≤ ftol; accept a stall ≤ accept */
  cont_unknowns folds;        /* unknowns watched for folds: a fold pair inside a step
                                 refuses it, a fold excuses a change of the invariant [all] */
  int quadratic;              /* predict with the curvature of the last step (1) or tangent only (0) */
  int fold_exact;             /* fold Newton: second derivatives at every iterate (1), or only
                                 while the residual falls slowly (0, locate.h) */
} cont_tracer_opts;

cont_tracer_opts cont_tracer_defaults(void);

typedef struct cont_tracer cont_tracer;

/* NULL when p is malformed (n < 2, no fdf, a pattern of the wrong shape),
 * when the options are out of range (cont_tracer_check), or without memory. */
cont_tracer *cont_tracer_create(const cont_problem *p, const cont_tracer_opts *o);

/* CONT_OK, or CONT_EINVAL with *why (if not NULL) naming the option at fault. */
int cont_tracer_check(const cont_tracer_opts *o, const char **why);
void cont_tracer_free(cont_tracer *tr);

/* Correct u0 onto the curve (holding direction·(u − u0) = 0) and orient
 * the tangent along direction. */
int cont_tracer_start(cont_tracer *tr, const double *u0, const double *direction);

/* Advance one point: CONT_OK, or CONT_ENOCONV when the step fell below
 * h_min without an acceptable point (the tracer stays where it was). */
int cont_tracer_step(cont_tracer *tr);

/* The next step at most h (not below h_min); the steps after it adapt
 * from there as usual.  The size of the next step, before and after. */
void cont_tracer_limit_step(cont_tracer *tr, double h);
double cont_tracer_next_step(const cont_tracer *tr);

const cont_point *cont_tracer_point(const cont_tracer *tr);     /* current */
const cont_point *cont_tracer_previous(const cont_tracer *tr);  /* before it */

/* (Every cont_point *out below must be initialised for the tracer's problem.)
 *
 * Newton onto the curve from u_pred on the hyperplane normal·(u − u_pred) = 0
 * (normal in weighted units, need not be unit), tangent oriented along
 * orient.  The building block of steps, locators and branch switching. */
int cont_tracer_correct(cont_tracer *tr, const double *u_pred, const double *normal,
                        const double *orient, cont_point *out);

/* The point of the curve with u_k = value exactly, by one correction on
 * that hyperplane from u (which need not lie on it), tangent oriented
 * along orient (weighted, as a point's t).  CONT_ENOCONV if Newton fails. */
int cont_tracer_correct_at(cont_tracer *tr, const double *u, int k, double value, const double *orient,
                           cont_point *out);

/* The point u with its tangent (oriented along orient, in unknowns' units)
 * and det from a Jacobian J of F at u (m × n, column-major) already at
 * hand, without evaluating the problem; residual is recorded as given. */
int cont_tracer_point_at(cont_tracer *tr, const double *u, const double *J, const double *orient,
                         double residual, cont_point *out);

/* The step a → b of arclength h (weighted) as the cubic Hermite curve
 * through a and b with slopes h t there, σ ∈ [0, 1]: the point at σ into u
 * and its unit tangent (weighted, as a point's t) into t (either may be
 * NULL); and the slope of unknown k along it, coef[0] σ² + coef[1] σ +
 * coef[2] (in u_k per unit σ).  Zero-cost models of what happens inside a
 * step: two folds in it, or where its fold is. */
void cont_hermite_at(const cont_tracer *tr, const cont_point *a, const cont_point *b, double h, double sigma,
                     double *u, double *t);
void cont_hermite_slope(const cont_tracer *tr, const cont_point *a, const cont_point *b, double h, int k,
                        double coef[3]);

/* The Newton tolerance the tracer was given (opts.ftol). */
double cont_tracer_ftol(const cont_tracer *tr);
/* The residual below which a stalled Newton iteration still counts. */
double cont_tracer_accept(const cont_tracer *tr);
/* The options it was created with. */
const cont_tracer_opts *cont_tracer_options(const cont_tracer *tr);

/* The problem being traced. */
const cont_problem *cont_tracer_problem(const cont_tracer *tr);

/* Calls of the problem's fdf so far. */
long cont_tracer_evals(const cont_tracer *tr);

#ifdef __cplusplus
}
#endif

#endif
