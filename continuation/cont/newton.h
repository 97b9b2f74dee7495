/* newton.h — Newton's method on a cont_system, through KINSOL, with the
 * system's exact Jacobian (never a difference quotient).
 *
 * One opaque handle per size, reused across solves: create, solve any
 * number of times, free.  A dense handle solves with LU (SUNDIALS dense);
 * a sparse one, made for one sparsity pattern, with KLU. */
#ifndef CONT_NEWTON_H
#define CONT_NEWTON_H

#include "system.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double ftol;      /* stop when max |F_i| ≤ ftol */
  double accept;    /* a stalled iteration with max |F_i| ≤ accept still counts */
  double steptol;   /* scaled step below which the iteration is stalled */
  double max_step;  /* largest Newton step (∞-norm); ≤ 0: KINSOL's default */
  int max_iter;
  int linesearch;   /* 1: KINSOL's line search (a global strategy); 0: plain Newton steps */
  /* optional, n entries as KINSOL takes them: 0 none, 1 u_i ≥ 0, 2 u_i > 0,
   * −1 u_i ≤ 0, −2 u_i < 0; a step that would break one is shortened
   * (KINSetConstraints).  NULL: none */
  const double *constraints;
} cont_newton_opts;

typedef struct {
  int iterations;   /* Newton iterations */
  long evals;       /* calls of fdf */
  double residual;  /* max |F_i| at the returned u */
  int kinsol_flag;  /* KINSOL's own return value, for diagnostics */
} cont_newton_stats;

typedef struct cont_newton cont_newton;

cont_newton_opts cont_newton_defaults(void);
cont_newton *cont_newton_create(int n);

/* A handle for systems with this pattern (copied); J by KLU. */
cont_newton *cont_newton_create_sparse(int n, const cont_pattern *pattern);
void cont_newton_free(cont_newton *nw);

/* Solve F(u) = 0 from the guess in u; on CONT_OK u holds the solution.
 * On failure u holds the last iterate and stats the residual there. */
int cont_newton_solve(cont_newton *nw, const cont_system *sys, double *u,
                      const cont_newton_opts *opts, cont_newton_stats *stats);

/* The Jacobian of the system at the last point evaluated (after a
 * successful cont_newton_solve: at the solution), column-major n × n
 * (sparse handles: the nonzeros in pattern order). */
const double *cont_newton_jacobian(const cont_newton *nw);

/* F at that same point (n values), or NULL. */
const double *cont_newton_residual(const cont_newton *nw);

#ifdef __cplusplus
}
#endif

#endif
