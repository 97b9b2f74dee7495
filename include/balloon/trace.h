/* trace.h — a whole balloon curve with the command line's policy: the
 * trace object under `balloon trace`.
 *
 * What it owns (each a numerical decision a caller of curve.h would
 * otherwise have to make, and make as the command line does):
 *   - the starting balloon: at --from (Δ0 or l0: the balloon of that l0;
 *     p_e: the one of that tension nearest a Δ0 guess; a model parameter:
 *     the balloon of the held l0 or p_e), or from a given shot or the
 *     balloon of another tension, corrected and stepped to --from along
 *     its branch;
 *   - the path: followed at path_rtol (default: the solver's rtol), the
 *     rows, folds and branch points at rtol; with a looser path, every row
 *     refined at rtol/10 by a pool of threads, and the whole curve traced
 *     again at rtol throughout when a row cannot be corrected (the path
 *     strayed from the curve: lost_path_rtol says so);
 *   - the ends: the target, the point budget, a continued parameter's
 *     domain edge (d_n, b, the eyelet radius ≥ 0; Λ ≥ 1), and the runaway
 *     to unbounded tension (λ_e > BALLOON_LAMBDA_RUNAWAY);
 *   - each special point's error: the locator's spread in the located
 *     value plus the integration's share (balloon_location_error);
 *   - with stability, every row's leading spectrum and every change of
 *     stability between rows located (curve_stability.h), with no cap on
 *     how many lie between two rows.
 * NULL options are the command line's defaults: a program that passes
 * NULL gets exactly the rows and special points `balloon trace` writes.
 *
 * Life cycle: create (it finds nothing yet), then either run, or start and
 * iterate until it stops returning CONT_CONTINUE (a loop the caller
 * drives; the rows and special points so far are readable at any time,
 * though with a loose path a row's values are final only after the end);
 * read the rows, special points, end and cost; free. */
#ifndef BALLOON_TRACE_H
#define BALLOON_TRACE_H

#include <stddef.h>

#include "balloon/curve.h"
#include "balloon/criticality.h"
#include "balloon/curve_stability.h"
#include "balloon/solve.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What is traced: Δ0, l0 or p_e along the p_e–Δ0 curve, or a model
 * parameter (balloon_param) with l0 or p_e held fixed. */
typedef enum {
  BALLOON_TRACE_DELTA0,
  BALLOON_TRACE_L0,
  BALLOON_TRACE_PE,
  BALLOON_TRACE_MODEL
} balloon_trace_axis;

/* Where the trace starts. */
typedef enum {
  BALLOON_START_AT_FROM,    /* the balloon at `from` (see above) */
  BALLOON_START_SHOT,       /* spec.shot (a previous solve), corrected, stepped to from */
  BALLOON_START_PE          /* the balloon of tension spec.start_pe nearest the Δ0 guess, stepped to from */
} balloon_trace_start;

/* The curve to trace (required: there are no defaults for it). */
typedef struct {
  balloon_trace_axis axis;
  balloon_param q;          /* with BALLOON_TRACE_MODEL: the parameter */
  double from, to;          /* in the traced quantity (Δ0 for BALLOON_TRACE_DELTA0) */
  balloon_fix hold;         /* with a model parameter: l0 or p_e held fixed ... */
  double held;              /* ... at this value */
  balloon_trace_start start;
  balloon_shot shot;        /* BALLOON_START_SHOT */
  double start_pe;          /* BALLOON_START_PE */
  int has_delta0_guess;     /* pick among the balloons of one tension by Δ0 */
  double delta0_guess;
} balloon_trace_spec;

/* How to trace it; balloon_trace_defaults() are the command line's. */
typedef struct {
  double path_rtol;         /* the path's tolerance (0: the solver's rtol) [0] */
  double h0, h_min, h_max;  /* arclength steps [0.05, 1e-7, 1] */
  long max_points;          /* rows per branch [2000] */
  int switch_branches;      /* trace the branches through every branch point [0] */
  int threads;              /* rows refined by this many (with a loose path); with
                               stability, ≥ 2 takes each spectrum's two resolutions
                               at once [0: the cores online, at most 8] */
  int segments;             /* multiple shooting over this many (2..256; 0: single) [0] */
  int stability;            /* the leading spectrum of every row, changes located [0] */
  int stability_modes;      /* leading modes per row, by |σ| [12] */
  int stability_points;     /* Chebyshev intervals to start from [32] */
  double stability_tol;     /* raise them (× 1.5) until each mode's error is below
                               tol (1 + |σ|); 0: keep them [1e-6] */
  int stability_max_points; /* but not past this [108] */
  double sigma_tol;         /* a change's location in the chord parameter [1e-9] */
  int criticality;          /* with stability: each located Hopf point's first Lyapunov
                               coefficient, on the motion model (criticality.h) [1] */
} balloon_trace_opts;

balloon_trace_opts balloon_trace_defaults(void);

/* The steps a caller gave (given_h0, given_h_min, given_h_max) kept, the
 * others fitted around them: h0 into [h_min, h_max], then h_max up to h0
 * and h_min down to it (`--h-max 0.02` alone takes h0 0.02, not a refusal
 * of the default h0 0.05).  BALLOON_OK, or BALLOON_EINVAL when the given
 * ones themselves are out of order (h_min ≤ h0 ≤ h_max). */
int balloon_trace_fit_steps(balloon_trace_opts *o, int given_h0, int given_h_min, int given_h_max);

/* How the first branch ended. */
typedef enum {
  BALLOON_TRACE_END_NONE = -1,   /* not ended (yet) */
  BALLOON_TRACE_END_TARGET,      /* the traced quantity reached `to` */
  BALLOON_TRACE_END_MAX_POINTS,  /* the point budget: the curve is incomplete */
  BALLOON_TRACE_END_RUNAWAY,     /* the branch runs off to unbounded tension: a real end */
  BALLOON_TRACE_END_STUCK,       /* the step fell below h_min: no convergence */
  BALLOON_TRACE_END_LEFT,        /* a switched branch left [from, to] */
  BALLOON_TRACE_END_EDGE,        /* the continued parameter's domain ends: a real end */
  BALLOON_TRACE_END_STOPPED      /* the caller's observer stopped it */
} balloon_trace_end;

/* "target", "max-points", "runaway", "stuck", "left", "edge", "stopped"
 * ("none"). */
const char *balloon_trace_end_name(balloon_trace_end end);

/* 1 when the curve asked for is whole (target, left, runaway, edge). */
int balloon_trace_end_complete(balloon_trace_end end);

/* One row (branch.csv's columns). */
typedef struct {
  int branch;               /* 0: the first; 1, 2, …: switched at branch points */
  double delta0, pe, lambda_e, l0, l1, alpha, beta;
  double r_max, lambda_max, lambda_min, delta1;
  int axis_crossings;
  int newton_iterations;
  double pe_error;          /* a bound on p_e's error (100 rtol |p_e|, plus a refined
                               row's last correction) */
  double q;                 /* the continued parameter (NAN without one) */
  balloon_row_stability stability;   /* with opts.stability; unstable −1: its spectrum failed */
} balloon_trace_row;

typedef enum {
  BALLOON_SPECIAL_FOLD,
  BALLOON_SPECIAL_BRANCH_POINT,
  BALLOON_SPECIAL_STABILITY_CHANGE
} balloon_special_type;

/* "fold", "branch_point", "stability_change". */
const char *balloon_special_type_name(balloon_special_type type);

/* One special point (special.json's entries). */
typedef struct {
  balloon_special_type type;
  const char *parameter;    /* a fold's: "delta0", "pe", or the parameter's name; a
                               branch point's: the traced quantity's; a change's: "delta0" */
  double delta0, pe, lambda_e, l0, alpha, beta;
  double q;                 /* the continued parameter there (NAN without one) */
  double value;             /* the located value (a fold's: of its parameter; a branch
                               point's: the largest |u_k|) */
  double error;             /* a bound on its error (the locator's spread plus the
                               integration's share) */
  size_t row;               /* the nearer of the last two rows */
  int branch;
  int axis_crossings;
  long evaluations;         /* the locator's */
  /* a stability change's (balloon_stability_change) */
  balloon_change_kind kind;
  int located;
  double frequency, growth_rate;
  int unstable_before, unstable_after;
  int mode;                 /* the crossing mode's track (balloon_stability_change's mode) */
  balloon_mode_kind mode_kind;   /* its shape */
  /* a located Hopf point's, with opts.criticality: criticality_status
   * BALLOON_OK and criticality its answer, or the status that stopped it
   * (−1: not asked) */
  int criticality_status;
  balloon_criticality criticality;
} balloon_trace_special;

/* Where the time and the shots went. */
typedef struct {
  double seconds;           /* the whole trace */
  double start_seconds;     /* the starting balloon */
  double path_seconds;      /* the path, folds and branches included */
  double fold_seconds;      /* locating folds */
  double rows_seconds;      /* waiting for the refined rows after the path */
  long evaluations;         /* the first branch's tracer's */
  long shots, steps;        /* every solver's */
  long refine_evaluations, refine_shots;   /* the row pool's (loose path) */
  double stability_seconds;
  double criticality_seconds;   /* the Hopf points' Lyapunov coefficients (opts.criticality) */
  long stability_failed;    /* rows whose spectrum failed */
  long stability_noise;     /* count changes taken for noise (curve_stability.h) */
  long stability_splits;    /* steps split by tracking (balloon_stability_watch_splits) */
  long stability_tangencies, stability_tangencies_unresolved;   /* (balloon_stability_watch_tangencies) */
  double path_rtol;         /* the path's tolerance as traced */
  double lost_path_rtol;    /* a first path's, given up (0: none) */
} balloon_trace_cost;

typedef struct balloon_trace balloon_trace;

/* Called for each row as it is added (its index among the rows) and each
 * special point (its index among them); non-zero stops the trace
 * (BALLOON_TRACE_END_STOPPED).  Either may be NULL.  With a loose path a
 * row's profile columns are NAN until the end (the pool refines it). */
typedef struct {
  int (*row)(void *ctx, const balloon_trace *t, size_t index);
  int (*special)(void *ctx, const balloon_trace *t, size_t index);
  void *ctx;
} balloon_trace_observer;

/* A trace of s's model at s's configuration (method, integrator, clock,
 * tolerances; s is cloned, not kept), of spec, with opts (NULL: the
 * defaults) and obs (NULL: none).  NULL on failure, with *status (when
 * status is not NULL) BALLOON_EINVAL (why names the field at fault:
 * a static string) or BALLOON_ENOMEM. */
balloon_trace *balloon_trace_create(const balloon_solver *s, const balloon_trace_spec *spec,
                                    const balloon_trace_opts *opts, const balloon_trace_observer *obs,
                                    int *status, const char **why);
void balloon_trace_free(balloon_trace *t);

/* Find the starting balloon and the first row.  BALLOON_OK, or the
 * starting solve's status (nothing traced). */
int balloon_trace_start_run(balloon_trace *t);

/* One step: CONT_CONTINUE while there is more, BALLOON_OK at the end, or
 * a failure: BALLOON_ENOMEM, or BALLOON_ENOCONV when a row could not be
 * corrected at rtol (balloon_trace_failed_row says which). */
int balloon_trace_iterate(balloon_trace *t);

/* Start and iterate to the end: BALLOON_OK (see balloon_trace_end for how
 * it ended), or the first failure. */
int balloon_trace_run(balloon_trace *t);

size_t balloon_trace_rows(const balloon_trace *t);
const balloon_trace_row *balloon_trace_row_at(const balloon_trace *t, size_t i);
/* rows with modes unresolved at the stability points cap (0 without stability) */
size_t balloon_trace_unresolved_rows(const balloon_trace *t);
size_t balloon_trace_specials(const balloon_trace *t);
const balloon_trace_special *balloon_trace_special_at(const balloon_trace *t, size_t i);

/* Special points left out: located, but the balloon there has no profile
 * (a special point is reported with its balloon or not at all). */
size_t balloon_trace_dropped(const balloon_trace *t);
const balloon_trace_special *balloon_trace_dropped_at(const balloon_trace *t, size_t i);

balloon_trace_end balloon_trace_end_of(const balloon_trace *t);

/* The first branch's last row's value of the traced quantity (Δ0 for a
 * Δ0 trace), and its p_e; the residual of the tracer's last point. */
double balloon_trace_reached(const balloon_trace *t);
double balloon_trace_reached_pe(const balloon_trace *t);
double balloon_trace_last_residual(const balloon_trace *t);

/* With BALLOON_ENOCONV from iterate or run: the row that could not be
 * corrected, and its residual. */
size_t balloon_trace_failed_row(const balloon_trace *t, double *residual);

balloon_trace_cost balloon_trace_cost_of(const balloon_trace *t);

/* The curve traced (its layout and model). */
const balloon_curve *balloon_trace_curve(const balloon_trace *t);

/* A stretch of the first branch where the balloons are stable: rows with
 * every leading mode resolved and none growing, bounded by the located
 * stability changes beside them where there are such (else by the rows
 * themselves: the trace's ends, or a row not resolved). */
typedef struct {
  double from, to;          /* in the traced quantity (Δ0 for a Δ0 trace) */
  double delta0_from, delta0_to, pe_from, pe_to;
  int from_change, to_change;   /* the end is a located change (1), or a row (0) */
  size_t rows;              /* stable rows in it */
} balloon_stable_interval;

/* The stable stretches of the first branch, in order along it, into
 * out[0 .. max) (NULL: none); their number (with stability; 0 without). */
size_t balloon_trace_stable_intervals(const balloon_trace *t, balloon_stable_interval *out, size_t max);

/* "delta0", "l0", "pe", or the model parameter's name (balloon_param_name). */
const char *balloon_trace_param_name(const balloon_trace *t);

/* The spec and options as given (defaults filled in). */
const balloon_trace_spec *balloon_trace_spec_of(const balloon_trace *t);
const balloon_trace_opts *balloon_trace_opts_of(const balloon_trace *t);

/* The configuration it was made with (its clone of the caller's solver:
 * model, method, tolerances, integrator, clock): to read, not to use. */
const balloon_solver *balloon_trace_config(const balloon_trace *t);

/* The closed end of a continued parameter's domain (0 for d_n, b and the
 * eyelet radius; 1 for Λ); NAN where there is none. */
double balloon_param_edge(balloon_param q);

/* The error reported for a located fold, branch point or stability
 * change: the locator's own spread (Newton's estimate, or Brent's
 * bracket) plus the integration's share, 50 rtol |value|.  Measured
 * against runs at rtol/1000: 0–2.4 rtol on the drag curve's folds, 9 rtol
 * on the planar single-loop fold, 30 rtol on a fold in the eyelet radius.
 * By the quadrature (quadrature != 0), whose shots are within rtol/10
 * (their interpolants' tails), rtol |value|: measured 1e-15 relative on
 * the single-loop fold at rtol 1e-12. */
double balloon_location_error(double spread, double rtol, double value, int quadrature);

#ifdef __cplusplus
}
#endif

#endif
