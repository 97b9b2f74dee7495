/* stability_shoot.c — the second, independent method for the spectrum: an
 * eigenvalue σ is a zero of the shooting characteristic function
 *   f(σ) = det M(σ),   M(σ) = [φ_1(l0) φ_2(l0) φ_3(l0)],
 * φ_k the solution of the linearised motion with φ(0) = 0 and δT(0) = e_k,
 * integrated with CVODES together with the steady balloon itself (no
 * collocation, no interpolation of the steady state); the zero is found by
 * the secant method in complex σ from a start (the collocation's value).
 *
 * In first-order form (stability_internal.h), with q = δT:
 *   (φ, q)' = J (φ, q) + (0, σ² φ + σ (G + C1) φ),
 * J the steady right-hand side's Jacobian (rhs.c's directional derivative,
 * so drag, softening and Λ held come with it), and the steady state
 * r' = λ(p) T/p, T' = −(x, y, 0) + drag by the shots' own right-hand side,
 * all in the 6-state layout. */
#include "balloon/stability.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "balloon/status.h"
#include "fastvec.h"
#include "stability_internal.h"

enum { NSTEADY = 6, NCOL = 3, NPER = 12, NY = NSTEADY + NCOL * NPER };   /* per column: φ, q complex: 12 reals */

typedef struct {
  lin_ctx lin;              /* the solver's model in the 6-state layout */
  double complex sigma;
  int failed;
} shot_ctx;

static int rhs(sunrealtype s, N_Vector Y, N_Vector Ydot, void *data)
{
  (void)s;
  shot_ctx *c = data;
  const double *y = N_VGetArrayPointer(Y);
  double *yd = N_VGetArrayPointer(Ydot);
  balloon_local loc;
  if (lin_local(&c->lin, y, &loc, yd) != BALLOON_OK) {   /* the steady state's f into yd[0..5] */
    c->failed = 1;
    return 1;
  }
  const double complex s2 = c->sigma * c->sigma, s1 = c->sigma;
  for (int k = 0; k < NCOL; k++) {
    const double *v = y + NSTEADY + NPER * k;
    double *vd = yd + NSTEADY + NPER * k;
    /* J (φ, q) on the real and the imaginary parts */
    const double re[6] = {v[0], v[1], v[2], v[6], v[7], v[8]}, im[6] = {v[3], v[4], v[5], v[9], v[10], v[11]};
    double Jre[6], Jim[6], Cre[3], Cim[3];
    lin_apply(&c->lin, &loc, y, re, Jre);
    lin_apply(&c->lin, &loc, y, im, Jim);
    lin_drag_velocity(&c->lin, &loc, re, Cre);
    lin_drag_velocity(&c->lin, &loc, im, Cim);
    double complex phi[3], dq[3];
    for (int a = 0; a < 3; a++) phi[a] = re[a] + I * im[a];
    const double complex Gphi[3] = {-2.0 * phi[1], 2.0 * phi[0], 0.0};   /* 2 e_z × φ */
    for (int a = 0; a < 3; a++)
      dq[a] = Jre[3 + a] + I * Jim[3 + a] + s2 * phi[a] + s1 * (Gphi[a] + Cre[a] + I * Cim[a]);
    for (int a = 0; a < 3; a++) {
      vd[a] = Jre[a];
      vd[3 + a] = Jim[a];
      vd[6 + a] = creal(dq[a]);
      vd[9 + a] = cimag(dq[a]);
    }
  }
  return 0;
}

static void quiet(int code, const char *module, const char *fn, char *msg, void *data)
{
  (void)code; (void)module; (void)fn; (void)msg; (void)data;
}

/* det M(σ), or NAN when the integration fails */
static double complex characteristic(void *cv, N_Vector y, shot_ctx *c, const balloon_shot *shot,
                                     double complex sigma)
{
  double *v = N_VGetArrayPointer(y);
  memset(v, 0, sizeof(double) * NY);
  double dy[3][6];
  balloon_launch_state(&c->lin.model, shot, v, dy);   /* r(0), T(0) in the 6-state layout */
  for (int k = 0; k < NCOL; k++) v[NSTEADY + NPER * k + 6 + k] = 1.0;   /* q(0) = e_k, φ(0) = 0 */
  c->sigma = sigma;
  c->failed = 0;
  c->lin.rhs.lambda_guess = 0.0;
  if (CVodeReInit(cv, 0.0, y) != CV_SUCCESS) return NAN;
  double t = 0.0;
  if (CVode(cv, shot->l0, y, &t, CV_NORMAL) < 0 || c->failed) return NAN;
  double complex M[3][3];
  for (int k = 0; k < NCOL; k++)
    for (int a = 0; a < 3; a++) M[a][k] = v[NSTEADY + NPER * k + a] + I * v[NSTEADY + NPER * k + 3 + a];
  return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
       + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
}

int balloon_spectrum_shoot(balloon_solver *s, const balloon_shot *shot, double *re, double *im, double *step)
{
  return spectrum_shoot(s, shot, re, im, step, NULL, 1e-13);
}

int spectrum_shoot(balloon_solver *s, const balloon_shot *shot, double *re, double *im, double *step,
                   double complex *slope, double tol)
{
  const balloon_model *m = balloon_solver_model(s);
  if (!(shot->l0 > 0.0) || !(shot->pe > 0.0)) return BALLOON_EINVAL;
  shot_ctx c;
  memset(&c, 0, sizeof c);
  lin_ctx_init(&c.lin, m, shot->pe);
  SUNContext ctx;
  if (SUNContext_Create(NULL, &ctx) != 0) return BALLOON_ENOMEM;
  N_Vector y = cont_fastvec_new(NY, ctx);   /* (CVODE's vector arithmetic, compiled with the toolkit: the shots') */
  void *cv = CVodeCreate(CV_ADAMS, ctx);
  SUNNonlinearSolver nls = y ? SUNNonlinSol_FixedPoint(y, 0, ctx) : NULL;
  int rc = BALLOON_ENOMEM;
  if (!y || !cv || !nls) goto done;
  N_VConst(0.0, y);
  if (CVodeInit(cv, rhs, 0.0, y) != CV_SUCCESS || CVodeSetNonlinearSolver(cv, nls) != CV_SUCCESS) goto done;
  CVodeSetUserData(cv, &c);
  CVodeSetErrHandlerFn(cv, quiet, NULL);
  CVodeSetMaxNumSteps(cv, 1000000);
  /* tighter than the solver's: the characteristic function is a
   * difference of products of the columns */
  const double rtol = fmin(1e-12, balloon_solver_rtol(s));
  CVodeSStolerances(cv, rtol, 1e-2 * rtol);
  /* secant in complex σ from σ0 and σ0 (1 + 1e-6), or from σ0 and its
   * Newton step with the slope given */
  double complex x0 = *re + I * *im, f0 = characteristic(cv, y, &c, shot, x0);
  const int given = slope && isfinite(creal(*slope)) && isfinite(cimag(*slope)) && *slope != 0.0 && isfinite(creal(f0));
  double complex x1 = given ? x0 - f0 / *slope : x0 + 1e-6 * (cabs(x0) + 1e-3);
  rc = BALLOON_ENOCONV;
  if (given && !(cabs(x1 - x0) <= 1e-2 * (1.0 + cabs(x0)))) {
    x1 = x0 + 1e-6 * (cabs(x0) + 1e-3);   /* a step too far */
  } else if (given && cabs(x1 - x0) <= tol * (1.0 + cabs(x1))) {
    /* the start within tol: Newton's step with the slope given is the
     * next step, below tol (a neighbouring point's slope, good to far
     * more than the one digit this needs) */
    *re = creal(x1);
    *im = cimag(x1);
    if (step) *step = cabs(x1 - x0);
    rc = BALLOON_OK;
    goto done;
  }
  double complex f1 = characteristic(cv, y, &c, shot, x1);
  double last = INFINITY;
  for (int it = 0; it < 40; it++) {
    if (!isfinite(creal(f0)) || !isfinite(creal(f1)) || f1 == f0) break;
    const double complex x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    if (slope) *slope = (f1 - f0) / (x1 - x0);
    const double before = last;
    last = cabs(x2 - x1);
    x0 = x1;
    f0 = f1;
    x1 = x2;
    /* converged (the next step below tol relative); or at the
     * characteristic function's noise (the steps no longer fall, below
     * 1e-10), as at σ ≈ 0 where 1e-13 is absolute */
    if (last <= tol * (1.0 + cabs(x1)) || (last <= 1e-10 * (1.0 + cabs(x1)) && last >= 0.5 * before)) {
      rc = BALLOON_OK;
      break;
    }
    f1 = characteristic(cv, y, &c, shot, x1);
  }
  *re = creal(x1);
  *im = cimag(x1);
  if (step) *step = last;
done:
  if (nls) SUNNonlinSolFree(nls);
  if (cv) CVodeFree(&cv);
  if (y) N_VDestroy(y);
  SUNContext_Free(&ctx);
  return rc;
}
