/* hopf_form.h — the first Lyapunov coefficient of an ODE y' = f(y) at an
 * equilibrium y0 whose Jacobian A has a simple pair σ, σ̄ at or near the
 * imaginary axis: whether the oscillation born there is small and stays
 * small (supercritical) or jumps (subcritical).  Generic: it sees a
 * banded Jacobian and a measure of a motion's size; internal to src/.
 *
 * On the centre manifold y = y0 + z q + z̄ q̄ + ½ h20 z² + h11 z z̄ + …,
 * with A q = σ q, Aᴴ p = σ̄ p, pᴴ q = 1, the flow is
 *   ż = σ z + c1 z |z|² + …,
 *   c1 = ½ pᴴ [C(q, q, q̄) + B(q̄, h20) + 2 B(q, h11)],
 *   h20 = (2σ − A)⁻¹ B(q, q),  h11 = (2 Re σ − A)⁻¹ B(q, q̄),
 * B and C the second and third derivatives of f at y0 (at Re σ = 0 this
 * is the classical formula, l1 = Re c1 / Im σ, e.g. Kuznetsov's Elements
 * of Applied Bifurcation Theory, §3.5).  q is scaled so that the motion
 * y0 + 2 Re(q e^{iθ}) has size 1 by the caller's measure: the cycle
 * r² = −Re σ / Re c1 then has size r.
 *
 * B and C come from the exact Jacobian: B(d, w) = ∂(A w)/∂d by central
 * differences of the Jacobian along d, C(d, d, w) by its second
 * differences, C(d, e, w) by polarisation; at steps ε and 2ε, combined
 * to cancel the ε² error (Richardson), their difference the estimate. */
#ifndef BALLOON_HOPF_FORM_H
#define BALLOON_HOPF_FORM_H

#include <complex.h>

typedef struct {
  int n, kl, ku;            /* dimension; the Jacobian's lower and upper bandwidths */
  /* ∂f/∂y at y into band storage: entry (i, j) at ab[off + i − j + j ldab]
   * (off ≥ ku; other rows untouched); 0, or nonzero on failure */
  int (*jacobian)(void *ctx, const double *y, double *ab, int ldab, int off);
  /* the size of the motion y0 + Re(d e^{iθ}) over a period (> 0) */
  double (*size)(void *ctx, const double complex *d);
  void *ctx;
  double eps;               /* the differences' step along the mode [1e-3] */
} hopf_system;

typedef struct {
  double complex sigma;     /* the eigenvalue found (Im σ > 0) */
  double residual;          /* |A q − σ q| / (|A| |q|) */
  double complex c1;        /* the normal form's cubic coefficient (ε² extrapolated) */
  double c1_error;          /* |c1(ε) − c1(2ε)| / 3 */
  double complex *q, *p;    /* n each (hopf_form_free) */
} hopf_form;

enum { HOPF_OK = 0, HOPF_ENOMEM = 1, HOPF_ESINGULAR = 2, HOPF_ENOCONV = 3, HOPF_EJAC = 4 };

/* The pair nearest guess (Im > 0) of A = ∂f/∂y(y0), by inverse iteration
 * from guess and then shift updates, its left vector, and c1.  HOPF_OK;
 * else a code above (out then holds nothing to free). */
int hopf_form_at(const hopf_system *sys, const double *y0, double complex guess, hopf_form *out);
void hopf_form_free(hopf_form *h);

#endif
