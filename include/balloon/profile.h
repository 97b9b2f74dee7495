/* profile.h — what a converged balloon looks like, and how well it was computed.
 *
 * One sampled shot along the solution gives the deformed length
 * l1 = ∫ λ ds, the largest radius, the stretch range, the axis crossings
 * and the drift of the first integral (docs/model.md)
 *   I(s) = λp − ∫_{λ_e}^{λ} p dξ − λ_e p_e + (x² + y²)/2,
 * which vanishes on an exact solution; the work integral is computed by
 * quadrature in ξ, independently of the ODE. */
#ifndef BALLOON_PROFILE_H
#define BALLOON_PROFILE_H

#include <stdbool.h>

#include "balloon/model.h"
#include "balloon/shoot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double lambda_e;              /* eyelet stretch λ(p_e) */
  double l1, delta1;            /* deformed length and Δ1 = (l1 − h)/l1 */
  double r_max;                 /* largest distance from the axis */
  double lambda_min, lambda_max;
  int axis_crossings;           /* planar: sign changes of x; drag: interior minima of ρ below 1/2 */
  double first_integral_drift;  /* max |I(s)| / (λ_e p_e) over the samples */
  bool outside_model;           /* λ_max > 3: the law is being extrapolated */
} balloon_profile;

/* n uniform samples (plus extrema); fn/ctx, if fn is not NULL, also see
 * every sample, in order (for writing the shape). */
int balloon_profile_of(balloon_shooter *sh, const balloon_model *m, const balloon_shot *shot,
                       int n, balloon_profile *out, balloon_sample_fn fn, void *ctx);

#ifdef __cplusplus
}
#endif

#endif
