/* problem.h — an underdetermined system F(u) = 0, u ∈ R^n, F ∈ R^(n−1):
 * a curve, traced by pseudo-arclength.
 *
 * The generic layer's view of a continuation problem; it knows nothing of
 * what the unknowns mean beyond their names.  fdf gives F and its exact
 * Jacobian together (column-major (n−1) × n: J[i + (n−1) j] = ∂F_i/∂u_j;
 * J may be NULL when only F is wanted). */
#ifndef CONT_PROBLEM_H
#define CONT_PROBLEM_H

#include "system.h"

enum { CONT_MAX_N = 8 };

typedef struct {
  int n;                       /* unknowns; the equations are n − 1 */
  const char *const *names;    /* a name per unknown (for reports), or NULL */
  int (*fdf)(const double *u, double *F, double *J, void *params);
  /* optional: an integer the curve keeps between folds (for balloons the
   * number of axis crossings); a change with no fold in between is taken
   * as a jump to another branch */
  int (*invariant)(const double *u, void *params);
  const double *scale;         /* optional weights of the unknowns in arclength */
  /* optional: the size of F's evaluation error near u, in units of the
   * tolerance (for shooting: the length of the string); Newton's
   * tolerances are multiplied by it */
  double (*residual_scale)(const double *u, void *params);
  /* optional: second derivatives along v, H[i + (n−1) j] = Σ_l v_l ∂²F_i/∂u_l∂u_j;
   * with it, folds are located by Newton (cont_fold_newton) */
  int (*fuu)(const double *u, const double *v, double *H, void *params);
  void *params;
} cont_problem;

#endif
