/* problem.h — an underdetermined system F(u) = 0, u ∈ R^n, F ∈ R^(n−1):
 * a curve, traced by pseudo-arclength.
 *
 * The generic layer's view of a continuation problem; it knows nothing of
 * what the unknowns mean beyond their names.  fdf gives F and its exact
 * Jacobian together (J may be NULL when only F is wanted).  J is dense,
 * column-major (n−1) × n, J[i + (n−1) j] = ∂F_i/∂u_j, unless the problem
 * declares a sparsity pattern: then J holds the pattern's nonzeros in its
 * compressed-column order, and the tracer's corrector factors with KLU
 * (through KINSOL) instead of dense LU.  Any n ≥ 2. */
#ifndef CONT_PROBLEM_H
#define CONT_PROBLEM_H

#include "system.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int n;                       /* unknowns; the equations are n − 1 */
  const char *const *names;    /* a name per unknown (for reports), or NULL */
  int (*fdf)(const double *u, double *F, double *J, void *params);
  /* optional: an integer the curve keeps between folds (a count of loops,
   * say); a change with no fold in between is taken as a jump to another
   * branch */
  int (*invariant)(const double *u, void *params);
  const double *scale;         /* optional weights of the unknowns in arclength */
  /* optional: the size of F's evaluation error near u, in units of the
   * tolerance; Newton's tolerances are multiplied by it */
  double (*residual_scale)(const double *u, void *params);
  /* optional: second derivatives along v, dense (n−1) × n,
   * H[i + (n−1) j] = Σ_l v_l ∂²F_i/∂u_l∂u_j; with it, folds are located
   * by Newton (cont_fold_newton) */
  int (*fuu)(const double *u, const double *v, double *H, void *params);
  void *params;
  /* optional: the (n−1) × n pattern of J (n + 1 column pointers); NULL: dense */
  const cont_pattern *pattern;
} cont_problem;

/* Entries of J as fdf writes them: (n−1) n dense, or the pattern's nnz. */
long cont_problem_jacobian_size(const cont_problem *p);

/* J as fdf wrote it, expanded to the dense column-major (n−1) × n matrix
 * (a copy when the problem is dense). */
void cont_problem_dense_jacobian(const cont_problem *p, const double *J, double *dense);

#ifdef __cplusplus
}
#endif

#endif
