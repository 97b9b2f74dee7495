/* shoot.c — shots from the fixed eyelet with CVODES, with forward sensitivities.
 *
 * Two ways to integrate S = ∂y/∂q are offered behind one interface:
 *  - variational: the n·(1 + N_s) system (y, S_1, …, S_Ns) as one CVODE
 *    vector, every component under error control;
 *  - cvodes: CVODES's own forward-sensitivity module (staggered,
 *    with error control on the sensitivities).
 * Both use Adams with fixed-point iteration (the problem is not stiff) and
 * the same directional derivative from rhs.c.  One CVODE memory block is
 * kept per sensitivity count, re-initialised for every shot.
 *
 * With Λ a number the law has a kink at p = p_Λ; a root function stops
 * the integrator there and it restarts, rather than stepping across.
 *
 * Shots without sensitivities may step in the tension clock τ instead of
 * s (balloon_shooter_set_clock): ds/dτ = p/p_e, s carried as one more
 * state, and root functions s − s_target stop the integration at each
 * point of s it must reach, where one Taylor step of y' = f puts the state
 * exactly at s_target. */
#include "balloon/shoot.h"

#include "sundials_flag.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "balloon/status.h"
#include "sundials_flag.h"
#include "cont/fastvec.h"
#include "rhs.h"

enum { MAX_STATES = 6, MAX_ROOTS = 5, CLOCKED = BALLOON_NSENS + 1, CLOCKED_L1 = 2 * (BALLOON_NSENS + 1),
       NINST = CLOCKED_L1 + 1 };

typedef enum { ROOT_KINK, ROOT_GROUND, ROOT_SIGMA, ROOT_AXIS, ROOT_TARGET } root_kind;

typedef struct {
  void *cv;
  int n, ns;               /* states and sensitivities it was built for */
  int clocked;             /* steps in τ, with s as state n */
  int l1;                  /* clocked, no sensitivities, l1 = ∫ λ ds as state n + 1 */
  N_Vector y;
  N_Vector *yS;            /* cvodes method only */
  SUNNonlinearSolver nls, nlsS;
  SUNMatrix A;             /* BDF only: Newton's matrix and its solver */
  SUNLinearSolver LS;
  int nroots;
  N_Vector q;              /* quadrature l1 = ∫ λ ds, sampled shots only */
  int quad_on;
} instance;

struct balloon_shooter {
  SUNContext ctx;
  const balloon_model *model;
  balloon_sens_method method;
  balloon_integrator integrator;
  double rtol, atol;
  instance inst[NINST];     /* by sensitivity count, the clocked ones from CLOCKED on, and
                               CLOCKED_L1: clocked with l1 as a state */
  balloon_clock clock;

  /* the shot in progress */
  balloon_rhs rhs;
  int n, ns;
  balloon_param q_of[BALLOON_NSENS];       /* sensitivity column → quantity */
  balloon_param_dir term[BALLOON_NSENS];
  root_kind roots[MAX_ROOTS];
  int nroots;
  int rhs_status;
  int clocked;                            /* this shot steps in τ */
  int l1_state;                           /* ... and carries l1 as state n + 1 */
  double inv_pe;                          /* 1/p_e: ds/dτ = p/p_e */
  double s_target;                        /* ROOT_TARGET: the next s to stop at */
  double cache_y[MAX_STATES];             /* cvodes method: f and fS share loc */
  balloon_local cache_loc;
  int cache_valid;

  /* second-order shots: the first np columns are S_i (i over p_e, α, β),
   * the next np the Z_j = ∂S_v/∂p_j along S_v = Σ v_i S_i */
  int np2;                                /* np, or 0 for an ordinary shot */
  double vdir[4];                         /* v over the first-order columns */
  /* each column's parameter part (Λ's dependence on p_e, or on q; γ, d_n,
   * b when q is one of them), v's combination of them, and μ_vj =
   * ∂(v's Λ part)/∂p_j */
  balloon_param_dir pdir[4], pv;
  double mu_vj[4];
  int pidx[4];                            /* column → index in (p_e, α, β, q) */

  long shots, steps;
};

const char *balloon_sens_method_name(balloon_sens_method m)
{
  return m == BALLOON_SENS_CVODES ? "cvodes" : "variational";
}

static void quiet(int code, const char *module, const char *fn, char *msg, void *data)
{
  (void)code; (void)module; (void)fn; (void)msg; (void)data;
}

balloon_shooter *balloon_shooter_create(const balloon_model *m, balloon_sens_method method)
{
  balloon_shooter *sh = calloc(1, sizeof *sh);
  if (!sh) return NULL;
  if (SUNContext_Create(NULL, &sh->ctx) != 0) {
    free(sh);
    return NULL;
  }
  sh->model = m;
  sh->method = method;
  sh->rtol = 1e-8;
  sh->atol = 1e-10;
  sh->rhs.model = m;
  return sh;
}

static void instance_free(instance *in)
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

void balloon_shooter_free(balloon_shooter *sh)
{
  if (!sh) return;
  for (int k = 0; k < NINST; k++) instance_free(&sh->inst[k]);
  SUNContext_Free(&sh->ctx);
  free(sh);
}

const char *balloon_integrator_name(balloon_integrator integrator)
{
  return integrator == BALLOON_BDF ? "bdf" : "adams";
}

int balloon_shooter_set_clock(balloon_shooter *sh, balloon_clock clock)
{
  if (clock != BALLOON_CLOCK_ARCLENGTH && clock != BALLOON_CLOCK_TENSION) return BALLOON_EINVAL;
  sh->clock = clock;
  return BALLOON_OK;
}
balloon_clock balloon_shooter_clock(const balloon_shooter *sh) { return sh->clock; }
balloon_integrator balloon_shooter_integrator(const balloon_shooter *sh) { return sh->integrator; }

const char *balloon_clock_name(balloon_clock clock) { return clock == BALLOON_CLOCK_TENSION ? "tension" : "s"; }

int balloon_shooter_set_integrator(balloon_shooter *sh, balloon_integrator integrator)
{
  if (integrator != BALLOON_ADAMS && integrator != BALLOON_BDF) return BALLOON_EINVAL;
  if (sh->integrator == integrator) return BALLOON_OK;
  sh->integrator = integrator;
  for (int k = 0; k < NINST; k++) instance_free(&sh->inst[k]);
  return BALLOON_OK;
}

/* The highest Adams order worth its cost: round(1 − 0.6 log10 rtol) in
 * [5, 12].  A step's Nordsieck update costs O(q²) vector operations, most
 * of a step on these short vectors, while a higher order pays only at
 * tight tolerances (docs/accuracy.md, "The Adams order cap", has the
 * measurements; CVODES's default, 12, is never better than 8 here). */
static int adams_max_order(double rtol)
{
  long q = lround(1.0 - 0.6 * log10(rtol));
  return (int)(q < 5 ? 5 : q > 12 ? 12 : q);
}

int balloon_shooter_set_tolerances(balloon_shooter *sh, double rtol, double atol)
{
  if (!(rtol > 0.0 && rtol < 1.0) || !(atol > 0.0 && isfinite(atol))) return BALLOON_EINVAL;
  const double old_rtol = sh->rtol;
  sh->rtol = rtol;
  sh->atol = atol;
  /* CVODES cannot raise an instance's maximum order: rebuild them then */
  if (sh->integrator == BALLOON_ADAMS && adams_max_order(rtol) > adams_max_order(old_rtol))
    for (int k = 0; k < NINST; k++) instance_free(&sh->inst[k]);
  for (int k = 0; k < NINST; k++)
    if (sh->inst[k].cv) {
      if (!sh->inst[k].l1) CVodeSStolerances(sh->inst[k].cv, rtol, atol);   /* ewt_l1 reads sh's */
      if (sh->integrator == BALLOON_ADAMS) CVodeSetMaxOrd(sh->inst[k].cv, adams_max_order(rtol));
      if (sh->inst[k].yS) {
        double abstol[BALLOON_NSENS];
        for (int j = 0; j < sh->inst[k].ns; j++) abstol[j] = atol;
        CVodeSensSStolerances(sh->inst[k].cv, rtol, abstol);
      }
    }
  return BALLOON_OK;
}

void balloon_shooter_counts(const balloon_shooter *sh, long *shots, long *steps)
{
  if (shots) *shots = sh->shots;
  if (steps) *steps = sh->steps;
}

/* ---- CVODE callbacks ------------------------------------------------- */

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

/* ---- set-up of one shot ------------------------------------------------ */

static int instance_get(balloon_shooter *sh, instance **out)
{
  instance *in = &sh->inst[sh->l1_state ? CLOCKED_L1 : sh->clocked ? CLOCKED + sh->ns : sh->ns];
  if (in->cv && in->n == sh->n) {
    *out = in;
    return BALLOON_OK;
  }
  instance_free(in);
  in->n = sh->n;
  in->ns = sh->ns;
  in->clocked = sh->clocked;
  in->l1 = sh->l1_state;
  const bool var = sh->method == BALLOON_SENS_VARIATIONAL;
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
  if (!bdf) CVodeSetMaxOrd(in->cv, adams_max_order(sh->rtol));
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
  instance_free(in);
  return BALLOON_ENOMEM;
}

typedef struct {
  int n_grid;              /* sampled mode: grid points, else 0 */
  balloon_sample_fn fn;
  void *ctx;
  int stop_at_ground;
  double *l1;              /* sampled mode: deformed length ∫ λ ds */
  balloon_shot_second *second;   /* second-order shot: v and its outputs */
  const double *seg_y0;          /* a segment: its start state (shot->l0 is its length) */
  int seg_ncols;                 /* a segment: its sensitivity columns */
  const double (*seg_S0)[6];
  const double *seg_dLambda;
  balloon_segment_result *seg;   /* a segment: its outputs */
} run_opts;

int balloon_launch_state(const balloon_model *m, const balloon_shot *shot, double y[6], double dy[3][6])
{
  const bool planar = balloon_model_planar(m);
  const int n = planar ? 4 : 6;
  double ca = cos(shot->alpha), sa = sin(shot->alpha);
  double cb = planar ? 1.0 : cos(shot->beta), sb = planar ? 0.0 : sin(shot->beta);
  const double pe = shot->pe;
  /* full 6-vectors T(0) = p_e (sin α cos β, sin α sin β, −cos α), then
   * packed to the planar layout if needed */
  double full[4][6] = {{0.0, 0.0, m->h, pe * sa * cb, pe * sa * sb, -pe * ca},
                       {0.0, 0.0, 0.0, sa * cb, sa * sb, -ca},
                       {0.0, 0.0, 0.0, pe * ca * cb, pe * ca * sb, pe * sa},
                       {0.0, 0.0, 0.0, -pe * sa * sb, pe * sa * cb, 0.0}};
  static const int pack[4] = {0, 2, 3, 5};
  for (int i = 0; i < n; i++) {
    y[i] = planar ? full[0][pack[i]] : full[0][i];
    if (dy)
      for (int k = 0; k < 3; k++) dy[k][i] = planar ? full[1 + k][pack[i]] : full[1 + k][i];
  }
  if (dy && planar)
    for (int i = 0; i < n; i++) dy[2][i] = 0.0;
  return n;
}

/* The material of a shot with eyelet tension pe, and the root at the kink. */
static void prepare_material(balloon_shooter *sh, double pe, bool want_db)
{
  const balloon_model *m = sh->model;
  sh->n = balloon_model_states(m);
  sh->rhs.mat = balloon_model_material(m, pe);
  sh->rhs.mat.want_db = want_db;
  sh->rhs.lambda_guess = 0.0;
  sh->rhs_status = BALLOON_OK;
  sh->cache_valid = 0;
  sh->nroots = 0;
  if (m->lambda_mode != BALLOON_LAMBDA_EYELET && (m->b > 0.0 || want_db)) sh->roots[sh->nroots++] = ROOT_KINK;
}

/* Resolve Λ, the sensitivity columns and the initial state. */
static void prepare(balloon_shooter *sh, const balloon_shot *shot, unsigned mask,
                    double *y0, double S0[][MAX_STATES])
{
  const balloon_model *m = sh->model;
  const bool planar = balloon_model_planar(m);
  const bool eyelet = m->lambda_mode == BALLOON_LAMBDA_EYELET;
  prepare_material(sh, shot->pe, (mask & BALLOON_SENS_BIT(BALLOON_B)) != 0);
  balloon_eyelet_stretch es = {0};
  if (eyelet) es = balloon_eyelet_stretch_of(m->gamma, shot->pe);
  double dy0[3][6];
  balloon_launch_state(m, shot, y0, dy0);

  sh->ns = 0;
  for (int q = 0; q < BALLOON_NSENS; q++) {
    if (!(mask & BALLOON_SENS_BIT(q))) continue;
    if (planar && q == BALLOON_BETA) continue;
    int k = sh->ns++;
    sh->q_of[k] = (balloon_param)q;
    balloon_param_dir t = {0.0, 0.0, 0.0, 0.0};
    for (int i = 0; i < sh->n; i++) S0[k][i] = 0.0;
    switch ((balloon_param)q) {
    case BALLOON_PE:
      memcpy(S0[k], dy0[0], sizeof(double) * sh->n);
      if (eyelet) t.Lambda = es.dpe;
      break;
    case BALLOON_ALPHA: memcpy(S0[k], dy0[1], sizeof(double) * sh->n); break;
    case BALLOON_BETA: memcpy(S0[k], dy0[2], sizeof(double) * sh->n); break;
    case BALLOON_GAMMA:
      t.gamma = 1.0;
      if (eyelet) t.Lambda = es.dgamma;
      break;
    case BALLOON_H: S0[k][planar ? 1 : 2] = 1.0; break;
    case BALLOON_DN: t.dn = 1.0; break;
    case BALLOON_B: t.b = 1.0; break;
    case BALLOON_LAMBDA:
      if (!eyelet) t.Lambda = 1.0;   /* with Λ = λ_e, Λ is not a free parameter */
      break;
    case BALLOON_EYELET_RADIUS: case BALLOON_NONE: break;   /* not a shot's */
    }
    sh->term[k] = t;
  }
}

/* A segment's columns, as given. */
static void prepare_segment(balloon_shooter *sh, double pe, const double *y, const run_opts *o,
                            double *y0, double S0[][MAX_STATES])
{
  prepare_material(sh, pe, false);
  memcpy(y0, y, sizeof(double) * sh->n);
  sh->ns = o->seg_ncols;
  for (int k = 0; k < sh->ns; k++) {
    memcpy(S0[k], o->seg_S0[k], sizeof(double) * sh->n);
    balloon_param_dir t = {.Lambda = o->seg_dLambda ? o->seg_dLambda[k] : 0.0};
    sh->term[k] = t;
  }
}

/* Load y0 and S0 into the instance and restart CVODE at t (s, at
 * arclength s).  A clocked instance restarts at the start from y0, S0
 * (s = 0, σ = 0), and elsewhere (y0 NULL) from its vector as it stands. */
static int restart(balloon_shooter *sh, instance *in, double t, double s, const double *y0,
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
  } else if (sh->method == BALLOON_SENS_VARIATIONAL) {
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

/* The s of grid point i of a sampled shot with n points (the end if none). */
static double grid_s(int n, int i, double l0)
{
  return n == 0 || i >= n - 1 ? l0 : l0 * i / (n - 1);
}

/* Current state and sensitivities out of the instance. */
static void current(balloon_shooter *sh, instance *in, double *y, double S[][MAX_STATES])
{
  const int n = sh->n;
  const double *v = N_VGetArrayPointer(in->y);
  memcpy(y, v, sizeof(double) * n);
  if (!S) return;
  if (in->clocked) {          /* S of the τ system; at the end see end_sensitivities */
    for (int k = 0; k < sh->ns; k++) memcpy(S[k], v + (n + 1) * (k + 1), sizeof(double) * n);
  } else if (sh->method == BALLOON_SENS_VARIATIONAL) {
    for (int k = 0; k < sh->ns; k++) memcpy(S[k], v + n * (k + 1), sizeof(double) * n);
  } else if (sh->ns > 0) {
    double s;
    CVodeGetSens(in->cv, &s, in->yS);
    for (int k = 0; k < sh->ns; k++) memcpy(S[k], N_VGetArrayPointer(in->yS[k]), sizeof(double) * n);
  }
}

static void to_space(int n, const double *y, double *r, double *T)
{
  if (n == 4) {
    r[0] = y[0]; r[1] = 0.0; r[2] = y[1];
    T[0] = y[2]; T[1] = 0.0; T[2] = y[3];
  } else {
    for (int i = 0; i < 3; i++) { r[i] = y[i]; T[i] = y[3 + i]; }
  }
}


static int emit(balloon_shooter *sh, instance *in, double s, balloon_sample_kind kind,
                const run_opts *o)
{
  balloon_sample smp;
  double y[MAX_STATES];
  current(sh, in, y, NULL);
  to_space(sh->n, y, smp.r, smp.T);
  smp.s = s;
  smp.kind = kind;
  balloon_local loc;
  int st = balloon_rhs_eval(&sh->rhs, y, &loc, NULL);
  if (st != BALLOON_OK) return st;
  smp.p = loc.p;
  smp.lambda = loc.st.lambda;
  return o->fn(o->ctx, &smp);
}

/* The integration loop shared by every kind of shot. */
/* A second-order shot's set-up: the directions of its parameters and the
 * start of the columns Z_j = ∂/∂p_j (Σ v_i S_i), appended to S0 after the
 * first-order columns prepare made (columns 0..np−1: S_pe, S_α (, S_β)
 * (, S_q), in that order). */
static void second_order_setup(balloon_shooter *sh, const balloon_shot *shot, const balloon_shot_second *second,
                               double S0[][MAX_STATES])
{
  /* columns 0..np−1 are S_pe, S_α (, S_β) (, S_q) from prepare, in that
   * order; append the Z_j */
  const int np = sh->ns;
  const bool planar = sh->n == 4;
  const bool eyelet = sh->model->lambda_mode == BALLOON_LAMBDA_EYELET;
  const int with_q = second->q != BALLOON_PE;
  double ca = cos(shot->alpha), sa = sin(shot->alpha);
  double cb = planar ? 1.0 : cos(shot->beta), sb = planar ? 0.0 : sin(shot->beta), pe = shot->pe;
  /* ∂²T(0)/∂p_i∂p_j, p = (p_e, α, β, q): q (h or Λ) enters y(0) at most linearly */
  double d2[4][4][3] = {{{0, 0, 0}, {ca * cb, ca * sb, sa}, {-sa * sb, sa * cb, 0}, {0, 0, 0}},
                        {{ca * cb, ca * sb, sa}, {-pe * sa * cb, -pe * sa * sb, pe * ca}, {-pe * ca * sb, pe * ca * cb, 0}, {0, 0, 0}},
                        {{-sa * sb, sa * cb, 0}, {-pe * ca * sb, pe * ca * cb, 0}, {-pe * sa * cb, -pe * sa * sb, 0}, {0, 0, 0}},
                        {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}}};
  const int pack[4] = {0, 2, 3, 5};
  double lp = 0.0, lpp = 0.0;
  if (eyelet) {
    lp = balloon_eyelet_stretch_of(sh->model->gamma, pe).dpe;
    lpp = balloon_eyelet_stretch_second(sh->model->gamma, pe);
  }
  /* λ_e = L(3p_e/γ): its γ-derivatives from its p_e-derivatives */
  const bool q_gamma = second->q == BALLOON_GAMMA;
  const double g = sh->model->gamma, lg = -pe / g * lp, lpg = -lp / g - pe / g * lpp;
  const double lgg = 2.0 * pe / (g * g) * lp + (pe / g) * (pe / g) * lpp;
  const balloon_param q = second->q;
  double v_pe = 0.0, v_g = 0.0;
  sh->pv = (balloon_param_dir){0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < np; k++) {
    sh->pidx[k] = planar && k >= 2 ? k + 1 : k;       /* planar has no β column */
    if (with_q && k == np - 1) sh->pidx[k] = 3;
    sh->vdir[k] = second->v[sh->pidx[k]];
    const int is_q = sh->pidx[k] == 3;
    balloon_param_dir *d = &sh->pdir[k];
    /* Λ's dependence: on p_e (and γ) through λ_e, or Λ itself when q = Λ */
    d->Lambda = sh->pidx[k] == 0 ? lp : is_q && q == BALLOON_LAMBDA ? 1.0 : is_q && q_gamma ? lg : 0.0;
    d->gamma = is_q && q_gamma ? 1.0 : 0.0;
    d->dn = is_q && q == BALLOON_DN ? 1.0 : 0.0;
    d->b = is_q && q == BALLOON_B ? 1.0 : 0.0;
    sh->pv.Lambda += sh->vdir[k] * d->Lambda;
    sh->pv.gamma += sh->vdir[k] * d->gamma;
    sh->pv.dn += sh->vdir[k] * d->dn;
    sh->pv.b += sh->vdir[k] * d->b;
    if (sh->pidx[k] == 0) v_pe = sh->vdir[k];
    if (is_q && q_gamma) v_g = sh->vdir[k];
  }
  for (int j = 0; j < np; j++) {
    /* μ_vj = Σ_i v_i ∂²λ_e/∂p_i∂p_j over p_e and γ */
    sh->mu_vj[j] = sh->pidx[j] == 0 ? v_pe * lpp + v_g * lpg
                 : sh->pidx[j] == 3 && q_gamma ? v_pe * lpg + v_g * lgg : 0.0;
    double full[MAX_STATES] = {0};
    for (int i = 0; i < np; i++)
      for (int c = 0; c < 3; c++) full[3 + c] += sh->vdir[i] * d2[sh->pidx[i]][sh->pidx[j]][c];
    for (int c = 0; c < sh->n; c++) S0[np + j][c] = planar ? full[pack[c]] : full[c];
  }
  sh->np2 = np;
  sh->ns = 2 * np;
}

/* The CVODES core of a shot, from the restart at s = 0 to s = l0 (or the
 * ground): steps in s or in the tension clock τ, the roots (kinks of the
 * law: restart past them; extrema of ρ and axis crossings: samples; the
 * clock's targets: land on them), the grid of a sampled shot.  On
 * BALLOON_OK *s_end is where it stopped, *steps its integrator steps and
 * *end_ds how far short of s_end a clocked shot's state lies. */
static int integrate(balloon_shooter *sh, instance *in, double l0, const run_opts *o, double *s_end, long *steps_out,
                     double *end_ds_out)
{
  long steps = 0, nst;
  const int quad = o->n_grid > 0;
  int st;
  /* t is CVODE's variable: s itself, or τ in a clocked shot (τ ≥ s, as
   * p ≤ p_e along the string).  t_far, where CVODE is told to go, is
   * doubled until s reaches l0; a power of two, so that shots of nearly
   * equal l0 take the same steps in τ (CVODE's first step depends on it) */
  double t = 0.0, s = 0.0, last_kink = -1.0, t_far = exp2(ceil(log2(2.0 * l0))), end_ds = 0.0;
  int grid_i = 0, finished = 0;
  if (o->n_grid) {
    st = emit(sh, in, 0.0, BALLOON_SAMPLE_GRID, o);
    if (st) return st;
    grid_i = 1;
  }
  sh->s_target = grid_s(o->n_grid, grid_i, l0);
  while (!finished) {
    double tout = sh->clocked ? t_far : grid_s(o->n_grid, grid_i, l0);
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
          st = emit(sh, in, s, info[i] > 0 ? BALLOON_SAMPLE_RHO_MIN : BALLOON_SAMPLE_RHO_MAX, o);
          if (st) return st;
          break;
        case ROOT_AXIS:
          if (s > 1e-9 * l0) {   /* not the start, where x = 0 and leaves it */
            st = emit(sh, in, s, BALLOON_SAMPLE_AXIS, o);
            if (st) return st;
          }
          break;
        case ROOT_TARGET:
          end_ds = land_on_target(sh, in);
          s = sh->s_target;
          if (o->n_grid) {
            st = emit(sh, in, s, BALLOON_SAMPLE_GRID, o);
            if (st) return st;
            grid_i++;
          }
          if (s >= l0) finished = 1;
          else sh->s_target = grid_s(o->n_grid, grid_i, l0);
          break;
        case ROOT_KINK:
          /* restart past the kink of the law; a root re-found within
           * round-off of the last restart is the same crossing */
          if (s - last_kink > 1e-12 * l0) {
            double y[MAX_STATES], S[BALLOON_NSENS][MAX_STATES];
            if (!in->clocked) current(sh, in, y, S);   /* a clocked vector restarts as it stands */
            CVodeGetNumSteps(in->cv, &nst);
            steps += nst;
            double qv = 0.0;
            if (quad && !in->l1) {
              double sq;
              CVodeGetQuad(in->cv, &sq, in->q);
              qv = NV_Ith_S(in->q, 0);
            }
            st = restart(sh, in, t, s, in->clocked ? NULL : y, S, l0, quad, qv);
            if (st != BALLOON_OK) return st;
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
    if (o->n_grid && s >= tout) {
      st = emit(sh, in, s, BALLOON_SAMPLE_GRID, o);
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

/* Whether the shot steps in the tension clock (Adams, with variational
 * first-order sensitivities or none; segments and second-order shots step
 * in s), and the root functions it needs. */
static void choose_clock_and_roots(balloon_shooter *sh, const balloon_shot *shot, const run_opts *o)
{
  sh->clocked = sh->clock == BALLOON_CLOCK_TENSION && sh->integrator == BALLOON_ADAMS
             && (sh->ns == 0 || sh->method == BALLOON_SENS_VARIATIONAL) && !o->seg_y0 && !o->second;
  sh->inv_pe = 1.0 / shot->pe;
  sh->l1_state = sh->clocked && o->n_grid > 0 && sh->ns == 0;
  if (o->stop_at_ground) sh->roots[sh->nroots++] = ROOT_GROUND;
  if (o->n_grid) {
    sh->roots[sh->nroots++] = ROOT_SIGMA;
    if (sh->n == 4) sh->roots[sh->nroots++] = ROOT_AXIS;
  }
  if (sh->clocked) sh->roots[sh->nroots++] = ROOT_TARGET;
}

/* A sampled shot's deformed length ∫ λ ds: the clocked state's (at the
 * root, end_ds short of l0, plus that last piece) or the quadrature's. */
static void finish_length(balloon_shooter *sh, instance *in, double end_ds, double *l1)
{
  if (in->l1) {           /* the state at the root, end_ds short of l0 */
    balloon_local loc;
    *l1 = NV_Ith_S(in->y, sh->n + 1);
    if (balloon_rhs_eval(&sh->rhs, N_VGetArrayPointer(in->y), &loc, NULL) == BALLOON_OK)
      *l1 += end_ds * loc.st.lambda;
  } else {
    double sq;
    CVodeGetQuad(in->cv, &sq, in->q);
    *l1 = NV_Ith_S(in->q, 0);
  }
}

/* A segment's outputs: its end state, y' there and its sensitivity columns. */
static int finish_segment(balloon_shooter *sh, instance *in, long steps, balloon_segment_result *g)
{
  double S[BALLOON_NSENS][MAX_STATES];
  current(sh, in, g->y, S);
  balloon_local loc;
  int st = balloon_rhs_eval(&sh->rhs, g->y, &loc, g->f);
  if (st != BALLOON_OK) return st;
  for (int k = 0; k < sh->ns; k++) memcpy(g->S[k], S[k], sizeof(double) * sh->n);
  g->steps = steps;
  return BALLOON_OK;
}

/* A second-order shot's outputs at the end (y, S, y' and the local state
 * there): z_j, sdot_j, svdot and fdot (shoot.h). */
static void finish_second(balloon_shooter *sh, const balloon_local *loc, const double *y, double S[][MAX_STATES],
                          const double *yd, balloon_shot_second *q)
{
  const int np = sh->np2;
  double Sv[MAX_STATES] = {0}, tmp[3], d[MAX_STATES];
  for (int i = 0; i < np; i++)
    for (int c = 0; c < sh->n; c++) Sv[c] += sh->vdir[i] * S[i][c];
  memset(q->z, 0, sizeof q->z);
  memset(q->sdot, 0, sizeof q->sdot);
  for (int j = 0; j < np; j++) {
    to_space(sh->n, S[np + j], q->z[sh->pidx[j]], tmp);
    balloon_rhs_direction(&sh->rhs, loc, y, S[j], &sh->term[j], d);
    to_space(sh->n, d, q->sdot[sh->pidx[j]], tmp);
  }
  const balloon_param_dir none = {0.0, 0.0, 0.0, 0.0};
  balloon_rhs_direction(&sh->rhs, loc, y, Sv, &sh->pv, d);
  to_space(sh->n, d, q->svdot, tmp);
  balloon_rhs_direction(&sh->rhs, loc, y, yd, &none, d);
  to_space(sh->n, d, q->fdot, tmp);
  sh->np2 = 0;
}

/* A shot's outputs at its end s after steps: the end state, r'(l0), the
 * sensitivities of r(l0) (by rotation for β with drag), and a
 * second-order shot's; BALLOON_ENOTFOUND for a shot to the ground that
 * stopped above it. */
static int finish_shot(balloon_shooter *sh, instance *in, const run_opts *o, int beta_by_symmetry, double s,
                       long steps, balloon_shot_result *out)
{
  double y[MAX_STATES], S[BALLOON_NSENS][MAX_STATES], yd[MAX_STATES];
  current(sh, in, y, S);
  to_space(sh->n, y, out->r, out->T);
  balloon_local loc;
  const int st = balloon_rhs_eval(&sh->rhs, y, &loc, yd);
  if (st != BALLOON_OK) return st;
  for (int i = 0; i < 3; i++) out->slope[i] = loc.w[i];
  if (in->clocked) {
    /* the τ system stopped where s = l0, at τ_end(q): ∂y(l0)/∂q =
     * S − f σ, as s(τ_end) = l0 moves τ_end by −σ/g and dy/dτ = g f */
    const double *v = N_VGetArrayPointer(in->y);
    for (int k = 0; k < sh->ns; k++) {
      const double sigma = v[(sh->n + 1) * (k + 1) + sh->n];
      for (int i = 0; i < sh->n; i++) S[k][i] -= yd[i] * sigma;
    }
  }
  memset(out->dr, 0, sizeof out->dr);
  for (int k = 0; k < (sh->np2 ? sh->np2 : sh->ns); k++) {
    double Tdummy[3];
    to_space(sh->n, S[k], out->dr[sh->q_of[k]], Tdummy);
  }
  if (beta_by_symmetry) {
    out->dr[BALLOON_BETA][0] = -out->r[1];
    out->dr[BALLOON_BETA][1] = out->r[0];
    out->dr[BALLOON_BETA][2] = 0.0;
  }
  out->s_end = s;
  out->steps = steps;
  if (o->second) finish_second(sh, &loc, y, S, yd, o->second);
  if (o->stop_at_ground && !(y[sh->n == 4 ? 1 : 2] <= 0.0 || fabs(y[sh->n == 4 ? 1 : 2]) < 1e-9))
    return BALLOON_ENOTFOUND;
  return BALLOON_OK;
}

static int run(balloon_shooter *sh, const balloon_shot *shot, unsigned mask,
               const run_opts *o, balloon_shot_result *out)
{
  double y0[MAX_STATES], S0[BALLOON_NSENS][MAX_STATES];
  if (!(shot->pe > 0.0) || !(shot->l0 > 0.0) || !isfinite(shot->alpha) || !isfinite(shot->beta))
    return BALLOON_EINVAL;
  /* With drag the equations are equivariant under rotations about the
   * axis, which fixes the eyelet: the shot of azimuth β is the one of
   * azimuth 0 turned by β, so ∂y/∂β = e_z × y exactly, for r and T alike.
   * An ordinary shot takes that column from the end state instead of
   * integrating it (a quarter of the variational system). */
  const int beta_by_symmetry = !o->seg_y0 && !o->second && !balloon_model_planar(sh->model)
                            && (mask & BALLOON_SENS_BIT(BALLOON_BETA));
  if (beta_by_symmetry) mask &= ~BALLOON_SENS_BIT(BALLOON_BETA);
  if (o->seg_y0)
    prepare_segment(sh, shot->pe, o->seg_y0, o, y0, S0);
  else
    prepare(sh, shot, mask, y0, S0);
  sh->np2 = 0;
  if (o->second) second_order_setup(sh, shot, o->second, S0);
  choose_clock_and_roots(sh, shot, o);
  instance *in;
  int st = instance_get(sh, &in);
  if (st != BALLOON_OK) return st;
  const double l0 = shot->l0;
  const int quad = o->n_grid > 0;
  st = restart(sh, in, 0.0, 0.0, y0, S0, l0, quad, 0.0);
  if (st != BALLOON_OK) return st;
  sh->shots++;

  double s = 0.0, end_ds = 0.0;
  long steps = 0;
  st = integrate(sh, in, l0, o, &s, &steps, &end_ds);
  if (st != BALLOON_OK) return st;
  if (quad && o->l1) finish_length(sh, in, end_ds, o->l1);
  if (o->seg && (st = finish_segment(sh, in, steps, o->seg)) != BALLOON_OK) return st;

  return out ? finish_shot(sh, in, o, beta_by_symmetry, s, steps, out) : BALLOON_OK;
}

int balloon_shoot(balloon_shooter *sh, const balloon_shot *shot, unsigned mask,
                  balloon_shot_result *out)
{
  run_opts o = {0};
  return run(sh, shot, mask, &o, out);
}

int balloon_shoot_second(balloon_shooter *sh, const balloon_shot *shot, balloon_shot_second *second,
                         balloon_shot_result *out)
{
  if (sh->method != BALLOON_SENS_VARIATIONAL) return BALLOON_EINVAL;
  if (second->q != BALLOON_PE
      && !(second->q == BALLOON_H || second->q == BALLOON_GAMMA || second->q == BALLOON_B
           || (second->q == BALLOON_DN && !balloon_model_planar(sh->model))
           || (second->q == BALLOON_LAMBDA && sh->model->lambda_mode == BALLOON_LAMBDA_FIXED)))
    return BALLOON_EINVAL;
  run_opts o = {0};
  o.second = second;
  unsigned mask = BALLOON_SENS_BIT(BALLOON_PE) | BALLOON_SENS_BIT(BALLOON_ALPHA) | BALLOON_SENS_BIT(BALLOON_BETA);
  if (second->q != BALLOON_PE) mask |= BALLOON_SENS_BIT(second->q);
  int st = run(sh, shot, mask, &o, out);
  sh->np2 = 0;
  return st;
}

int balloon_shoot_segment(balloon_shooter *sh, double pe, const double *y0, double length, int ncols,
                          const double (*S0)[6], const double *dLambda, balloon_segment_result *out)
{
  if (ncols < 0 || ncols > BALLOON_NSENS || (ncols > 0 && !S0)) return BALLOON_EINVAL;
  for (int i = 0; i < balloon_model_states(sh->model); i++)
    if (!isfinite(y0[i])) return BALLOON_EINVAL;
  balloon_shot shot = {pe, 0.0, 0.0, length};
  run_opts o = {0};
  o.seg_y0 = y0;
  o.seg_ncols = ncols;
  o.seg_S0 = S0;
  o.seg_dLambda = dLambda;
  o.seg = out;
  return run(sh, &shot, 0, &o, NULL);
}

int balloon_shoot_to_ground(balloon_shooter *sh, const balloon_shot *shot,
                            balloon_shot_result *out)
{
  run_opts o = {0};
  o.stop_at_ground = 1;
  return run(sh, shot, 0, &o, out);
}

int balloon_shoot_sampled(balloon_shooter *sh, const balloon_shot *shot, int n,
                          balloon_sample_fn fn, void *ctx, double *l1)
{
  run_opts o = {0};
  o.l1 = l1;
  o.n_grid = n < 2 ? 2 : n;
  o.fn = fn;
  o.ctx = ctx;
  return run(sh, shot, 0, &o, NULL);
}
