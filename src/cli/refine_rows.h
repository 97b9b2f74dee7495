/* refine_rows.h — a trace's rows re-converged at the requested accuracy.
 *
 * `balloon trace` follows the path at a loose tolerance (--path-rtol) and
 * hands every row here: each is corrected at --rtol by cont_refine (chord
 * steps with the path's Jacobian, one sampled shot per step, so the last
 * one is also the row's profile).  Rows are refined by a pool of workers,
 * each with its own solver, while the path goes on; with one thread the
 * caller refines them all in refine_rows_finish.  Results come back in the
 * order rows were submitted. */
#ifndef BALLOON_CLI_REFINE_ROWS_H
#define BALLOON_CLI_REFINE_ROWS_H

#include <stddef.h>

#include "balloon/curve.h"
#include "common.h"
#include "tracer.h"

typedef struct {
  double u[CONT_MAX_N];      /* the row, refined */
  balloon_profile prof;      /* its profile at --rtol */
  double correction[CONT_MAX_N];   /* the last chord step asked for there (not applied) */
  int evaluations;           /* residual evaluations it took */
  int status;                /* BALLOON_OK, or why the row could not be refined */
  double residual;           /* max |F_i| at u */
} refine_result;

typedef struct refine_rows refine_rows;

/* Workers solve the curve (q, fix, fixed_value as balloon_curve_create)
 * with the options fine (the requested accuracy); threads ≥ 1 counts the
 * caller.  NULL if a solver or a thread cannot be made. */
refine_rows *refine_rows_create(const cli_common *fine, balloon_param q, balloon_fix fix, double fixed_value,
                                int threads);

/* Queue pt for refinement, holding normal·(v − v_pt) = 0 (a point's
 * tangent, or e_k to keep u_k).  Returns its index, or −1 (no memory). */
long refine_rows_submit(refine_rows *rr, const cont_point *pt, const double *normal);

/* Refine what is left (in the caller's thread too) and wait for all. */
void refine_rows_finish(refine_rows *rr);

/* After finish: result i, and the shots, steps and evaluations spent. */
const refine_result *refine_rows_result(const refine_rows *rr, long i);
void refine_rows_counts(const refine_rows *rr, long *shots, long *steps, long *evaluations);

void refine_rows_free(refine_rows *rr);

#endif
