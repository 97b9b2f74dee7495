/* shoot_core.c — the CVODES core of every shot: the right-hand sides CVODES
 * calls (the state with variational sensitivities, with CVODES's own, in
 * the tension clock), the root functions (kinks of the law, ground, ρ's
 * extrema, axis crossings, the clock's targets), the cache of CVODES
 * instances (one per kind of shot, re-initialised for every shot), restarts
 * past kinks, and the integration loop.  shoot.c prepares a shot and reads
 * its outputs; what a stability shooting or a method-of-lines integrator
 * would reuse is here. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "fastvec.h"
#include "shoot_core.h"
#include "sundials_flag.h"

static void quiet(int code, const char *module, const char *fn, char *msg, void *data)
{
  (void)code; (void)module; (void)fn; (void)msg; (void)data;
}

void shoot_instance_free(instance *in)
{
  if (in->cv) CVodeFree(&in->cv);
  if (in->yS) N_VDestroyVectorArray(in->yS, in->ns);
  if (in->y) N_VDestroy(in->y);
  if (in->q) N_VDestroy(in->q);
  if (in->nls) SUNNonlinSolFree(in->nls);
  if (in->LS) SUNLinSolFree(in->LS);
  if (in->A) SUNMatDestroy(in->A);
  if (in->nlsS) SUNNonlinSolFree(in->nlsS);
  memset(in, 0, sizeof *in);
}

/* The highest Adams order worth its cost: round(1 − 0.6 log10 rtol) in
 * [5, 12].  A step's Nordsieck update costs O(q²) vector operations, most
 * of a step on these short vectors, while a higher order pays only at
 * tight tolerances (docs/accuracy.md, "The Adams order cap", has the
 * measurements; CVODES's default, 12, is never better than 8 here). */
int shoot_adams_max_order(double rtol)
{
  long q = lround(1.0 - 0.6 * log10(rtol));
  return (int)(q < 5 ? 5 : q > 12 ? 12 : q);
}

/* f(y) into yd (may be NULL) and loc.  A failure (a slack string, say) is
 * kept as the shot's status and is CVODE's recoverable error: it cuts the
 * step. */
static int rhs_at(balloon_shooter *sh, const double *y, balloon_local *loc, double *yd)
{
  int st = balloon_rhs_eval(&sh->rhs, y, loc, yd);
  if (st == BALLOON_OK) return 0;
  sh->rhs_status = st;
  return 1;
}

static int f_variational(sunrealtype s, N_Vector Y, N_Vector Ydot, void *data)
{
  (void)s;
  balloon_shooter *sh = data;
  const double *y = N_VGetArrayPointer(Y);
  double *yd = N_VGetArrayPointer(Ydot);
  balloon_local loc;
  if (rhs_at(sh, y, &loc, yd)) return 1;
  const int n = sh->n;
  const int first = sh->np2 ? sh->np2 : sh->ns;
  for (int k = 0; k < first; k++)
    balloon_rhs_direction(&sh->rhs, &loc, y, y + n * (k + 1), &sh->term[k], yd + n * (k + 1));
  if (sh->np2) {
    /* Z_j' = (∂f/∂y) Z_j + f_Λ μ_vj + D²f[(S_v, μ_v, γ_v), (S_j, μ_j, γ_j)] */
    double Sv[MAX_STATES] = {0};
    for (int i = 0; i < sh->np2; i++)
      for (int c = 0; c < n; c++) Sv[c] += sh->vdir[i] * y[n * (i + 1) + c];
    for (int j = 0; j < sh->np2; j++) {
      const double *Z = y + n * (1 + sh->np2 + j);
      double *dZ = yd + n * (1 + sh->np2 + j), d2[MAX_STATES];
      balloon_param_dir t = {.Lambda = sh->mu_vj[j]};
      balloon_rhs_direction(&sh->rhs, &loc, y, Z, &t, dZ);
      balloon_rhs_second(&sh->rhs, &loc, y, Sv, sh->pv, y + n * (j + 1), sh->pdir[j], d2);
      for (int c = 0; c < n; c++) dZ[c] += d2[c];
    }
  }
  return 0;
}

static int local_at(balloon_shooter *sh, const double *y, double *yd)
{
  if (rhs_at(sh, y, &sh->cache_loc, yd)) {
    sh->cache_valid = 0;
    return 1;
  }
  memcpy(sh->cache_y, y, sizeof(double) * sh->n);
  sh->cache_valid = 1;
  return 0;
}

static int f_state(sunrealtype s, N_Vector Y, N_Vector Ydot, void *data)
{
  (void)s;
  return local_at(data, N_VGetArrayPointer(Y), N_VGetArrayPointer(Ydot));
}

/* The state in the tension clock, dy/dτ = g f(y) and ds/dτ = g with
 * g = p/p_e (1/p_e a constant of the shot, not differentiated), and the
 * variational columns in blocks of n + 1, (S, σ) = ∂(y, s)/∂q:
 *   S' = g (f_y S + f_q) + f (∇g·S),   σ' = ∇g·S,   ∇g·S = (t·S_T)/p_e. */
static int f_clocked(sunrealtype t, N_Vector Y, N_Vector Ydot, void *data)
{
  (void)t;
  balloon_shooter *sh = data;
  const double *y = N_VGetArrayPointer(Y);
  double *yd = N_VGetArrayPointer(Ydot);
  balloon_local loc;
  if (rhs_at(sh, y, &loc, yd)) return 1;
  const int n = sh->n, nb = n + 1;
  const double g = loc.p * sh->inv_pe;
  for (int k = 0; k < sh->ns; k++) {
    const double *S = y + nb * (k + 1);
    double *dS = yd + nb * (k + 1);
    balloon_rhs_direction(&sh->rhs, &loc, y, S, &sh->term[k], dS);
    const double gS = (n == 4 ? loc.t[0] * S[2] + loc.t[2] * S[3]
                              : loc.t[0] * S[3] + loc.t[1] * S[4] + loc.t[2] * S[5]) * sh->inv_pe;
    for (int i = 0; i < n; i++) dS[i] = g * dS[i] + yd[i] * gS;
    dS[n] = gS;
  }
  for (int i = 0; i < n; i++) yd[i] *= g;
  yd[n] = g;
  if (sh->l1_state) yd[n + 1] = loc.st.lambda * g;   /* the deformed length, dl1/ds = λ */
  return 0;
}

static int f_sens(int Ns, sunrealtype s, N_Vector Y, N_Vector Ydot, N_Vector *yS,
                  N_Vector *ySdot, void *data, N_Vector tmp1, N_Vector tmp2)
{
  (void)s; (void)Ydot; (void)tmp1; (void)tmp2;
  balloon_shooter *sh = data;
  const double *y = N_VGetArrayPointer(Y);
  if (!sh->cache_valid || memcmp(sh->cache_y, y, sizeof(double) * sh->n) != 0)
    if (local_at(sh, y, NULL)) return 1;
  for (int k = 0; k < Ns; k++)
    balloon_rhs_direction(&sh->rhs, &sh->cache_loc, y, N_VGetArrayPointer(yS[k]),
                          &sh->term[k], N_VGetArrayPointer(ySdot[k]));
  return 0;
}

/* BDF's Newton matrix: the state's exact Jacobian, one directional
 * derivative per state, repeated down the diagonal for each sensitivity
 * block of the variational system (whose coupling to the state, second
 * derivatives of f, Newton does without) */
static int jac_dense(sunrealtype s, N_Vector Y, N_Vector fy, SUNMatrix J, void *data, N_Vector t1,
                     N_Vector t2, N_Vector t3)
{
  (void)s; (void)fy; (void)t1; (void)t2; (void)t3;
  balloon_shooter *sh = data;
  const double *y = N_VGetArrayPointer(Y);
  balloon_local loc;
  if (rhs_at(sh, y, &loc, NULL)) return 1;
  const int n = sh->n;
  const long len = SUNDenseMatrix_Rows(J);
  SUNMatZero(J);
  balloon_param_dir none = {0.0, 0.0, 0.0, 0.0};
  for (int j = 0; j < n; j++) {
    double e[MAX_STATES] = {0}, col[MAX_STATES];
    e[j] = 1.0;
    balloon_rhs_direction(&sh->rhs, &loc, y, e, &none, col);
    for (long b = 0; b < len / n; b++)
      for (int i = 0; i < n; i++) SM_ELEMENT_D(J, b * n + i, b * n + j) = col[i];
  }
  return 0;
}

/* l1' = λ, for shots in s (a clocked shot carries l1 as a state) */
static int f_quad(sunrealtype s, N_Vector Y, N_Vector qdot, void *data)
{
  (void)s;
  balloon_local loc;
  if (rhs_at(data, N_VGetArrayPointer(Y), &loc, NULL)) return 1;
  NV_Ith_S(qdot, 0) = loc.st.lambda;
  return 0;
}

static int g_roots(sunrealtype s, N_Vector Y, sunrealtype *g, void *data)
{
  (void)s;
  balloon_shooter *sh = data;
  if (sh->dense) shot_dense_keep(sh->dense, sh->dense_cv);   /* (called after every step) */
  const double *y = N_VGetArrayPointer(Y);
  const bool planar = sh->n == 4;
  double x = y[0], yy = planar ? 0.0 : y[1], z = planar ? y[1] : y[2];
  const double *T = planar ? y + 2 : y + 3;
  double Tx = T[0], Ty = planar ? 0.0 : T[1], Tz = planar ? T[1] : T[2];
  for (int i = 0; i < sh->nroots; i++) {
    switch (sh->roots[i]) {
    case ROOT_KINK: g[i] = sqrt(Tx * Tx + Ty * Ty + Tz * Tz) - sh->rhs.mat.p_Lambda; break;
    case ROOT_GROUND: g[i] = z; break;
    /* the tiny biases keep a string that lies on the axis (x ≡ 0 up to
     * round-off, with both eyelets on it) from triggering a root at every
     * step; a real crossing is found as before, 1e-12 off */
    case ROOT_SIGMA: g[i] = x * Tx + yy * Ty + 1e-12 * sh->rhs.mat.gamma; break;
    case ROOT_AXIS: g[i] = x + 1e-12; break;
    case ROOT_TARGET: g[i] = y[sh->n] - sh->s_target; break;
    }
  }
  return 0;
}

/* Error weights of a clocked shot carrying l1: the usual 1/(rtol|y_i| +
 * atol), and l1's times √N, so that in CVODE's RMS norm over the N
 * components it weighs as it would tested on its own (as a quadrature
 * under error control is); with l1 as one component among N its error
 * came out 2.6e-11 relative at rtol 1e-12, against 7.3e-12 as a
 * quadrature (the l0 = 10.3 balloon, long-double reference). */
static int ewt_l1(N_Vector Y, N_Vector W, void *data)
{
  const balloon_shooter *sh = data;
  const double *y = N_VGetArrayPointer(Y);
  double *w = N_VGetArrayPointer(W);
  const long n = N_VGetLength(Y);
  for (long i = 0; i < n; i++) w[i] = 1.0 / (sh->rtol * fabs(y[i]) + sh->atol);
  w[n - 1] *= sqrt((double)n);
  return 0;
}

int shoot_instance_get(balloon_shooter *sh, instance **out)
{
  instance *in = &sh->inst[sh->l1_state ? CLOCKED_L1 : sh->clocked ? CLOCKED + sh->ns : sh->ns];
  if (in->cv && in->n == sh->n) {
    *out = in;
    return BALLOON_OK;
  }
  shoot_instance_free(in);
  in->n = sh->n;
  in->ns = sh->ns;
  in->clocked = sh->clocked;
  in->l1 = sh->l1_state;
  const bool var = shoot_variational(sh);
  long len = in->clocked ? (long)(sh->n + 1) * (1 + sh->ns) + in->l1 : var ? (long)sh->n * (1 + sh->ns) : sh->n;
  in->y = cont_fastvec_new(len, sh->ctx);
  const bool bdf = sh->integrator == BALLOON_BDF;
  in->cv = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, sh->ctx);
  if (!in->y || !in->cv) goto fail;
  N_VConst(0.0, in->y);
  CVRhsFn f = in->clocked ? f_clocked : var ? f_variational : f_state;
  if (CVodeInit(in->cv, f, 0.0, in->y) != CV_SUCCESS) goto fail;
  CVodeSetErrHandlerFn(in->cv, quiet, NULL);
  CVodeSetUserData(in->cv, sh);
  if (in->l1) CVodeWFtolerances(in->cv, ewt_l1);
  else CVodeSStolerances(in->cv, sh->rtol, sh->atol);
  CVodeSetMaxNumSteps(in->cv, 100000);
  if (!bdf) CVodeSetMaxOrd(in->cv, shoot_adams_max_order(sh->rtol));
  if (bdf) {
    in->A = SUNDenseMatrix(len, len, sh->ctx);
    in->LS = in->A ? SUNLinSol_Dense(in->y, in->A, sh->ctx) : NULL;
    if (!in->LS || CVodeSetLinearSolver(in->cv, in->LS, in->A) != CV_SUCCESS) goto fail;
    CVodeSetJacFn(in->cv, jac_dense);
  } else {
    in->nls = SUNNonlinSol_FixedPoint(in->y, 0, sh->ctx);
    if (!in->nls || CVodeSetNonlinearSolver(in->cv, in->nls) != CV_SUCCESS) goto fail;
  }
  if (!var && sh->ns > 0) {
    in->yS = N_VCloneVectorArray(sh->ns, in->y);
    if (!in->yS) goto fail;
    for (int k = 0; k < sh->ns; k++) N_VConst(0.0, in->yS[k]);
    if (CVodeSensInit(in->cv, sh->ns, CV_STAGGERED, f_sens, in->yS) != CV_SUCCESS) goto fail;
    double abstol[BALLOON_NSENS];
    for (int k = 0; k < sh->ns; k++) abstol[k] = sh->atol;
    CVodeSensSStolerances(in->cv, sh->rtol, abstol);
    CVodeSetSensErrCon(in->cv, SUNTRUE);
    if (!bdf) {   /* with BDF the sensitivities share the state's Newton and linear solver */
      in->nlsS = SUNNonlinSol_FixedPointSens(sh->ns, in->y, 0, sh->ctx);
      if (!in->nlsS || CVodeSetNonlinearSolverSensStg(in->cv, in->nlsS) != CV_SUCCESS) goto fail;
    }
  }
  *out = in;
  return BALLOON_OK;
fail:
  shoot_instance_free(in);
  return BALLOON_ENOMEM;
}

/* Load y0 and S0 into the instance and restart CVODE at t (s, at
 * arclength s).  A clocked instance restarts at the start from y0, S0
 * (s = 0, σ = 0), and elsewhere (y0 NULL) from its vector as it stands. */
int shoot_restart(balloon_shooter *sh, instance *in, double t, double s, const double *y0,
                   double S0[][MAX_STATES], double s_stop, int quad, double q0)
{
  double *y = N_VGetArrayPointer(in->y);
  const int n = sh->n;
  if (in->clocked) {
    if (y0) {
      memcpy(y, y0, sizeof(double) * n);
      y[n] = s;
      if (in->l1) y[n + 1] = q0;
      for (int k = 0; k < sh->ns; k++) {
        memcpy(y + (n + 1) * (k + 1), S0[k], sizeof(double) * n);
        y[(n + 1) * (k + 1) + n] = 0.0;
      }
    }
  } else if (shoot_variational(sh)) {
    memcpy(y, y0, sizeof(double) * n);
    for (int k = 0; k < sh->ns; k++) memcpy(y + n * (k + 1), S0[k], sizeof(double) * n);
  } else {
    memcpy(y, y0, sizeof(double) * n);
    for (int k = 0; k < sh->ns; k++) memcpy(N_VGetArrayPointer(in->yS[k]), S0[k], sizeof(double) * n);
  }
  if (CVodeReInit(in->cv, t, in->y) != CV_SUCCESS) return BALLOON_EINTEGRATE;
  if (in->yS && CVodeSensReInit(in->cv, CV_STAGGERED, in->yS) != CV_SUCCESS) return BALLOON_EINTEGRATE;
  if (quad && !in->l1) {
    if (!in->q && !(in->q = cont_fastvec_new(1, sh->ctx))) return BALLOON_ENOMEM;
    NV_Ith_S(in->q, 0) = q0;
    int qf = in->quad_on ? CVodeQuadReInit(in->cv, in->q) : CVodeQuadInit(in->cv, f_quad, in->q);
    if (qf != CV_SUCCESS) return BALLOON_EINTEGRATE;
    in->quad_on = 1;
    CVodeQuadSStolerances(in->cv, sh->rtol, sh->atol);
    CVodeSetQuadErrCon(in->cv, SUNTRUE);
  } else if (in->quad_on) {
    CVodeQuadFree(in->cv);
    in->quad_on = 0;
  }
  if (in->nroots != sh->nroots || sh->nroots > 0) {
    if (CVodeRootInit(in->cv, sh->nroots, sh->nroots ? g_roots : NULL) != CV_SUCCESS)
      return BALLOON_EINTEGRATE;
    in->nroots = sh->nroots;
    if (sh->nroots) {
      int dir[MAX_ROOTS];
      for (int i = 0; i < sh->nroots; i++)
        dir[i] = sh->roots[i] == ROOT_GROUND ? -1 : sh->roots[i] == ROOT_TARGET ? 1 : 0;
      CVodeSetRootDirection(in->cv, dir);
      CVodeSetNoInactiveRootWarn(in->cv);
    }
  }
  if (!in->clocked) CVodeSetStopTime(in->cv, s_stop);
  return BALLOON_OK;
}

/* A clocked shot at a root of s − s_target: the state moved onto
 * s = s_target by one step of y' = f (the root is within CVODE's root
 * tolerance, ~1e-13, so the step's error is below round-off).  Returns the
 * step in s taken. */
static double land_on_target(balloon_shooter *sh, instance *in)
{
  double *y = N_VGetArrayPointer(in->y), f[MAX_STATES];
  const double ds = sh->s_target - y[sh->n];
  balloon_local loc;
  if (balloon_rhs_eval(&sh->rhs, y, &loc, f) == BALLOON_OK)
    for (int i = 0; i < sh->n; i++) y[i] += ds * f[i];
  y[sh->n] = sh->s_target;
  return ds;
}

/* The s of grid point i of a sampled shot (the end if none): uniform, or
 * the caller's points. */
static double grid_s(const run_samples *smp, int i, double l0)
{
  if (!smp || i >= smp->n - 1) return l0;
  return smp->grid ? smp->grid[i] : l0 * i / (smp->n - 1);
}

/* Current state and sensitivities out of the instance. */
void shoot_current(balloon_shooter *sh, instance *in, double *y, double S[][MAX_STATES])
{
  const int n = sh->n;
  const double *v = N_VGetArrayPointer(in->y);
  memcpy(y, v, sizeof(double) * n);
  if (!S) return;
  if (in->clocked) {          /* S of the τ system; at the end see end_sensitivities */
    for (int k = 0; k < sh->ns; k++) memcpy(S[k], v + (n + 1) * (k + 1), sizeof(double) * n);
  } else if (shoot_variational(sh)) {
    for (int k = 0; k < sh->ns; k++) memcpy(S[k], v + n * (k + 1), sizeof(double) * n);
  } else if (sh->ns > 0) {
    double s;
    CVodeGetSens(in->cv, &s, in->yS);
    for (int k = 0; k < sh->ns; k++) memcpy(S[k], N_VGetArrayPointer(in->yS[k]), sizeof(double) * n);
  }
}

static int emit(balloon_shooter *sh, instance *in, double s, balloon_sample_kind kind,
                const run_samples *to)
{
  balloon_sample smp;
  double y[MAX_STATES];
  shoot_current(sh, in, y, NULL);
  balloon_state_to_space(sh->n, y, smp.r, smp.T);
  smp.s = s;
  smp.kind = kind;
  balloon_local loc;
  int st = balloon_rhs_eval(&sh->rhs, y, &loc, NULL);
  if (st != BALLOON_OK) return st;
  smp.p = loc.p;
  smp.lambda = loc.st.lambda;
  return to->fn(to->ctx, &smp);
}

/* The CVODES core of a shot, from the restart at s = 0 to s = l0 (or the
 * ground): steps in s or in the tension clock τ, the roots (kinks of the
 * law: restart past them; extrema of ρ and axis crossings: samples; the
 * clock's targets: land on them), the grid of a sampled shot.  On
 * BALLOON_OK *s_end is where it stopped, *steps its integrator steps and
 * *end_ds how far short of s_end a clocked shot's state lies. */
int shoot_integrate(balloon_shooter *sh, instance *in, double l0, const run_opts *o, double *s_end, long *steps_out,
                     double *end_ds_out)
{
  long steps = 0, nst;
  const run_samples *smp = run_sampling(o);
  const int quad = smp != NULL;
  int st;
  /* t is CVODE's variable: s itself, or τ in a clocked shot (τ ≥ s, as
   * p ≤ p_e along the string).  t_far, where CVODE is told to go, is
   * doubled until s reaches l0; a power of two, so that shots of nearly
   * equal l0 take the same steps in τ (CVODE's first step depends on it) */
  double t = 0.0, s = 0.0, last_kink = -1.0, t_far = exp2(ceil(log2(2.0 * l0))), end_ds = 0.0;
  int grid_i = 0, finished = 0;
  if (smp) {
    st = emit(sh, in, 0.0, BALLOON_SAMPLE_GRID, smp);
    if (st) return st;
    grid_i = 1;
  }
  sh->s_target = grid_s(smp, grid_i, l0);
  while (!finished) {
    double tout = sh->clocked ? t_far : grid_s(smp, grid_i, l0);
    int flag = CVode(in->cv, tout, in->y, &t, CV_NORMAL);
    s = sh->clocked ? NV_Ith_S(in->y, sh->n) : t;
    if (flag < 0) {
      CVodeGetNumSteps(in->cv, &nst);
      sh->steps += steps + nst;
      /* the flag's name kept for the error report (balloon_last_sundials_flag) */
      char *name = CVodeGetReturnFlagName(flag);
      balloon_note_sundials_flag(name);
      free(name);
      return sh->rhs_status != BALLOON_OK ? sh->rhs_status : BALLOON_EINTEGRATE;
    }
    if (flag == CV_ROOT_RETURN) {
      int info[MAX_ROOTS];
      CVodeGetRootInfo(in->cv, info);
      for (int i = 0; i < sh->nroots; i++) {
        if (!info[i]) continue;
        switch (sh->roots[i]) {
        case ROOT_GROUND: finished = 1; break;
        case ROOT_SIGMA:
          st = emit(sh, in, s, info[i] > 0 ? BALLOON_SAMPLE_RHO_MIN : BALLOON_SAMPLE_RHO_MAX, smp);
          if (st) return st;
          break;
        case ROOT_AXIS:
          if (s > 1e-9 * l0) {   /* not the start, where x = 0 and leaves it */
            st = emit(sh, in, s, BALLOON_SAMPLE_AXIS, smp);
            if (st) return st;
          }
          break;
        case ROOT_TARGET:
          end_ds = land_on_target(sh, in);
          s = sh->s_target;
          if (smp) {
            st = emit(sh, in, s, BALLOON_SAMPLE_GRID, smp);
            if (st) return st;
            grid_i++;
          }
          if (s >= l0) finished = 1;
          else sh->s_target = grid_s(smp, grid_i, l0);
          break;
        case ROOT_KINK:
          /* restart past the kink of the law; a root re-found within
           * round-off of the last restart is the same crossing */
          if (s - last_kink > 1e-12 * l0) {
            if (smp && smp->kinks) {
              st = emit(sh, in, s, BALLOON_SAMPLE_KINK, smp);
              if (st) return st;
            }
            double y[MAX_STATES], S[BALLOON_NSENS][MAX_STATES];
            if (!in->clocked) shoot_current(sh, in, y, S);   /* a clocked vector restarts as it stands */
            CVodeGetNumSteps(in->cv, &nst);
            steps += nst;
            double qv = 0.0;
            if (quad && !in->l1) {
              double sq;
              CVodeGetQuad(in->cv, &sq, in->q);
              qv = NV_Ith_S(in->q, 0);
            }
            st = shoot_restart(sh, in, t, s, in->clocked ? NULL : y, S, l0, quad, qv);
            if (st != BALLOON_OK) return st;
            if (sh->dense) shot_dense_restart(sh->dense, t);
            last_kink = s;
          }
          break;
        }
      }
      continue;
    }
    if (sh->clocked) {       /* τ reached t_far before s reached its target */
      t_far *= 2.0;
      continue;
    }
    if (smp && s >= tout) {
      st = emit(sh, in, s, BALLOON_SAMPLE_GRID, smp);
      if (st) return st;
      grid_i++;
    }
    if (s >= l0) finished = 1;
  }
  CVodeGetNumSteps(in->cv, &nst);
  steps += nst;
  sh->steps += steps;
  *s_end = s;
  *steps_out = steps;
  *end_ds_out = end_ds;
  return BALLOON_OK;
}
