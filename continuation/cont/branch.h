/* branch.h — the branch driver: a whole curve of a cont_problem, with its
 * special points located, from one call or from a loop the caller drives.
 *
 * The driver owns a tracer (cont_tracer, tracer.h) and steps it; on every
 * accepted step a → b it runs the tests of locate.h:
 *   - a fold in each unknown of opts.folds: t_k changes sign (and is not
 *     round-off at either end), located by cont_locate_fold;
 *   - a simple branch point: det [J; tᵀ] changes sign, located by Brent;
 *   - each event u_k = value of opts.events, located by cont_locate_event;
 *   - the target: u_param = target ends the branch there;
 *   - the caller's test functions (opts.tests, cont_test below), of which
 *     the folds and branch points are the driver's own two.
 * Each special point goes to the observer's special(); each accepted
 * point (a row) to its row(), which may ask the branch to stop.  A
 * branch ends at the target, after max_points rows, when the observer
 * stops it, when the step falls below h_min (stuck; within end_tol of
 * the target or of a domain edge it is finished there instead), or, for
 * a branch switched onto at a branch point, when it leaves the interval
 * between from and target.  With switch_branches, the branches through
 * every branch point of the first branch are traced after it, both ways.
 *
 * Loose path, tight rows: with a fine problem (the same curve evaluated
 * more accurately), special points are located again on it (a fold by a
 * Newton step or two from the path's) and the last row is corrected onto
 * it; with a pool (pool.h), every other row is handed to the pool to be
 * refined onto the fine curve while the path goes on.
 *
 * Life cycle: create, start (any number of times: each start is a new
 * trace), iterate until it stops returning CONT_CONTINUE (or run), free. */
#ifndef CONT_BRANCH_H
#define CONT_BRANCH_H

#include "locate.h"
#include "pool.h"
#include "tracer.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How a branch ended. */
typedef enum {
  CONT_END_NONE,         /* not ended (yet) */
  CONT_END_TARGET,       /* u_param reached the target */
  CONT_END_MAX_POINTS,   /* max_points rows: the curve is incomplete */
  CONT_END_STOPPED,      /* the observer stopped it (a real end it knows of) */
  CONT_END_STUCK,        /* the step fell below h_min (or the start failed) */
  CONT_END_LEFT,         /* a switched branch left [from, target] */
  CONT_END_EDGE          /* it reached opts.edge, the end of u_param's domain */
} cont_end;

/* "target", "max-points", "stopped", "stuck", "left", "edge" ("none"). */
const char *cont_end_name(cont_end end);

typedef enum { CONT_SPECIAL_FOLD, CONT_SPECIAL_BRANCH_POINT, CONT_SPECIAL_EVENT, CONT_SPECIAL_TEST } cont_special_kind;

typedef struct {
  cont_special_kind kind;
  int k;                       /* the fold's or event's unknown (−1 for a branch point); a
                                  test's component (the ψ_j that changed sign) */
  int event;                   /* the event's index in opts.events, or the test's in
                                  opts.tests (−1 otherwise) */
  int branch;                  /* 0: the first branch; 1, 2, …: switched ones */
  const cont_located *loc;     /* where, with its bracket */
  const cont_problem *on;      /* the problem it was located on: the fine one, if any, for folds,
                                  branch points and tests; the path's for events */
} cont_special;

typedef struct {
  int branch;                  /* as above */
  long index;                  /* the row's number on its branch, from 0 */
  const cont_point *pt;        /* the row */
  const cont_point *prev;      /* the accepted point before it (NULL for a branch's first) */
  const cont_problem *on;      /* the problem pt lies on (path or fine) */
  long job;                    /* its refinement in opts.pool, or −1 (none: pt is final) */
  int last;                    /* the branch's last row */
} cont_row;

typedef struct {
  /* a row; non-zero asks the branch to end after it (CONT_END_STOPPED;
   * at the target it ends there anyway).  May be NULL. */
  int (*row)(void *ctx, const cont_row *row);
  /* a special point; non-zero likewise ends the branch.  May be NULL. */
  int (*special)(void *ctx, const cont_special *sp);
  void *ctx;
} cont_observer;

typedef struct {
  int k;                       /* unknown */
  double value;
} cont_event_at;

/* ---- test functions ------------------------------------------------------
 *
 * A test function of the caller's own, run by the driver on every row, as
 * it runs its own for folds (ψ = the tangent's components) and branch
 * points (ψ = det [J; tᵀ]):
 *   - ψ may be vector-valued (dim components: one per tracked mode, say),
 *     evaluated at every row by eval(); match() (optional) says, after
 *     each evaluation, which component of the last row's each one
 *     continues, so that components may be re-ordered, born or lost
 *     between rows;
 *   - a component whose sign changes between two rows (neither end below
 *     floor in modulus) is located by locate() (optional; by default
 *     Brent on that component, cont_locate_from, to tol in the chord
 *     parameter, on the fine side's curve when there is one) and handed
 *     to the observer as CONT_SPECIAL_TEST (event: the test's index, k:
 *     the component);
 *   - with slope() (dψ/ds along the unit tangent), a component that keeps
 *     its sign but whose cubic Hermite interpolant between the rows turns
 *     and crosses zero is checked at the turn: two sign changes between
 *     two rows (a mode going unstable and back) are both located;
 *   - row() (optional) is called with the row and the one before it on
 *     the branch (NULL at a branch's first row), for a test that does its
 *     own detection and location: it reports what it found with
 *     cont_test_found(), and may ask for a shorter next step with
 *     cont_test_limit_step().
 * Every test runs after the driver's own, before the row reaches the
 * observer, on the step from the last row to this row (at the target:
 * to the row on the target).  A non-zero status from any callback ends
 * the branch as stuck. */
typedef struct cont_test_report cont_test_report;

/* From row(): a located special point (component: which ψ, the mode,
 * say), handed to the observer now; its wish to stop. */
int cont_test_found(cont_test_report *rep, int component, const cont_located *loc);
/* From row(): the next step at most h (the tracer's weighted arclength;
 * not below its h_min). */
void cont_test_limit_step(cont_test_report *rep, double h);

typedef struct {
  int dim;                     /* ψ's components (0: none; only row()) */
  int (*eval)(void *ctx, const cont_point *pt, double *psi);        /* psi[0..dim): 0 or a status */
  int (*slope)(void *ctx, const cont_point *pt, double *dpsi);      /* dψ/ds, or NULL */
  int (*match)(void *ctx, int *from);   /* from[j]: the last row's component that j continues (−1: new); NULL: j */
  int (*locate)(void *ctx, cont_tracer *tr, const cont_point *a, const cont_point *b, int j, double psi_a,
                double psi_b, cont_located *out);                  /* NULL: Brent on ψ_j */
  double floor;                /* |ψ_j| below this at either end is round-off: no zero [0] */
  double tol;                  /* Brent's tolerance in the chord parameter (0: 1e-12) */
  int (*row)(void *ctx, cont_tracer *tr, const cont_point *prev, const cont_point *pt, cont_test_report *rep);
  void *ctx;
} cont_test;

typedef struct {
  cont_tracer_opts tracer;     /* the path's steps and tolerances */
  int param;                   /* the unknown the branch runs in (−1: none; no target) */
  double target;               /* end where u_param = target (NaN: no target) */
  double from;                 /* the start's u_param (NaN: the start point's) */
  double edge;                 /* a closed end of u_param's domain (NaN: none) */
  double end_tol;              /* "within a hair" of target or edge (0: 1e-6 max(1, |target − from|)) */
  long max_points;             /* rows per branch [2000] */
  cont_unknowns folds;         /* unknowns whose folds are located [CONT_FOLDS_AS_TRACER:
                                  tracer.folds, the set that shapes the steps] */
  double fold_floor;           /* |t_k| below this at either end is round-off, no fold [1e-9] */
  int branch_points;           /* locate simple branch points [1] */
  double branch_tol;           /* Brent's tolerance in the chord parameter [1e-12] */
  int switch_branches;         /* trace the branches through them [0] */
  int max_branch_points;       /* switched at most [16] */
  double switch_eps;           /* distance along the other branch to start it [tracer.h0] */
  const cont_event_at *events; /* events located along the way (not ending it) */
  int nevents;
  const cont_test *tests;      /* test functions of the caller's own (above) */
  int ntests;
  /* the fine side: the same curve evaluated at the rows' accuracy, and
   * its tracer's options (NULL: the path is the rows) */
  const cont_problem *fine;
  cont_tracer_opts fine_tracer;
  cont_pool *pool;             /* refine rows in it (the caller finishes and frees it); NULL: none */
} cont_branch_opts;

cont_branch_opts cont_branch_defaults(void);

/* opts.folds as the tracer's own (tracer.folds): one set to set, unless
 * the branch locates fewer folds than shape its steps. */
cont_unknowns cont_folds_as_tracer(void);
#define CONT_FOLDS_AS_TRACER cont_folds_as_tracer()

/* Set an option by its name (the field's, e.g. "max_points", "h_max" for
 * tracer.h_max, "switch_branches"): CONT_OK, or CONT_EINVAL for a name it
 * does not know or a value out of the option's range. */
int cont_branch_opts_set(cont_branch_opts *o, const char *name, double value);

/* The names cont_branch_opts_set knows, NULL-terminated. */
const char *const *cont_branch_opts_names(void);

/* CONT_OK, or CONT_EINVAL with *why naming the option at fault. */
int cont_branch_check(const cont_branch_opts *o, const cont_problem *p, const char **why);

typedef struct cont_branch cont_branch;

/* NULL if the problem or the options are malformed, or without memory. */
cont_branch *cont_branch_create(const cont_problem *p, const cont_branch_opts *o, const cont_observer *obs);
void cont_branch_free(cont_branch *br);

/* Start a trace at u0 (corrected onto the curve holding direction·(u − u0)
 * = 0), going along direction: the first row.  Not CONT_OK: the start
 * failed (the branch ends CONT_END_STUCK with no rows). */
int cont_branch_start(cont_branch *br, const double *u0, const double *direction);

/* One step (and its tests and row): CONT_CONTINUE while there is more to
 * trace, CONT_OK when every branch has ended, CONT_ENOMEM. */
int cont_branch_iterate(cont_branch *br);

/* Iterate to the end. */
int cont_branch_run(cont_branch *br);

/* How the first branch ended, and its tracer's last point. */
cont_end cont_branch_end(const cont_branch *br);
const cont_point *cont_branch_last(const cont_branch *br);

typedef struct {
  long rows;                   /* on every branch */
  long branches;               /* traced (the first and the switched ones) */
  long evaluations;            /* of the first branch's tracer */
  double fold_seconds;         /* wall clock spent locating folds */
} cont_branch_stats;
cont_branch_stats cont_branch_stats_of(const cont_branch *br);

/* The path's tracer (its problem, evaluations, options). */
cont_tracer *cont_branch_tracer(const cont_branch *br);

#ifdef __cplusplus
}
#endif

#endif
