/* problems.h — continuation problems with exact answers, shared by the
 * tests of the generic layer: the algebraic system
 *   F = (−2x₁ + x₂ + α e^{x₁}, x₁ − 2x₂ + α e^{x₂}),
 * with a fold at α = 1/e, x = (1, 1) and a pitchfork at α = 3e⁻³,
 * x = (3, 3) on its symmetric branch x₁ = x₂. */
#ifndef BALLOON_TEST_PROBLEMS_H
#define BALLOON_TEST_PROBLEMS_H

#include <math.h>

static int alg_fdf(const double *u, double *F, double *J, void *params)
{
  (void)params;
  double x1 = u[0], x2 = u[1], a = u[2], e1 = exp(x1), e2 = exp(x2);
  F[0] = -2 * x1 + x2 + a * e1;
  F[1] = x1 - 2 * x2 + a * e2;
  if (J) {
    J[0] = -2 + a * e1; J[1] = 1;             /* column x1 */
    J[2] = 1;           J[3] = -2 + a * e2;   /* column x2 */
    J[4] = e1;          J[5] = e2;            /* column α */
  }
  return 0;
}

#endif
