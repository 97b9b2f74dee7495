/* shoot.c — shots from the fixed eyelet with CVODES, with forward sensitivities:
 * the shooter's life cycle, and each kind of shot (plain, with
 * sensitivities, second order, a segment, to the ground, sampled) as its
 * set-up and its finish around the CVODES core of shoot_core.c.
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

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "shoot_core.h"
#include "shoot_quadrature.h"

const char *balloon_sens_method_name(balloon_sens_method m)
{
  return m == BALLOON_SENS_CVODES ? "cvodes" : m == BALLOON_SENS_QUADRATURE ? "quadrature"
       : m == BALLOON_SENS_AUTO ? "auto" : "variational";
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

void balloon_shooter_free(balloon_shooter *sh)
{
  if (!sh) return;
  for (int k = 0; k < NINST; k++) shoot_instance_free(&sh->inst[k]);
  quadrature_free(sh->quad);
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
  for (int k = 0; k < NINST; k++) shoot_instance_free(&sh->inst[k]);
  return BALLOON_OK;
}

int balloon_shooter_set_quadrature_nodes(balloon_shooter *sh, int nodes)
{
  if (nodes != 0 && (nodes < 2 || nodes > 128)) return BALLOON_EINVAL;
  sh->quad_nodes = nodes;
  quadrature_free(sh->quad);
  sh->quad = NULL;
  return BALLOON_OK;
}

int balloon_shooter_quadrature_nodes(const balloon_shooter *sh) { return sh->quad_nodes; }

void balloon_shooter_quadrature_counts(const balloon_shooter *sh, long *quadrature, long *fallbacks)
{
  if (quadrature) *quadrature = sh->quad_shots;
  if (fallbacks) *fallbacks = sh->quad_fallbacks;
}

const char *balloon_sens_method_kind(balloon_sens_method method, const balloon_model *m)
{
  return method == BALLOON_SENS_QUADRATURE || (method == BALLOON_SENS_AUTO && balloon_model_planar(m)) ? "quadrature"
                                                                                                       : "shooting";
}

int balloon_shooter_set_tolerances(balloon_shooter *sh, double rtol, double atol)
{
  if (!(rtol > 0.0 && rtol < 1.0) || !(atol > 0.0 && isfinite(atol))) return BALLOON_EINVAL;
  const double old_rtol = sh->rtol;
  sh->rtol = rtol;
  sh->atol = atol;
  /* CVODES cannot raise an instance's maximum order: rebuild them then */
  if (sh->integrator == BALLOON_ADAMS && shoot_adams_max_order(rtol) > shoot_adams_max_order(old_rtol))
    for (int k = 0; k < NINST; k++) shoot_instance_free(&sh->inst[k]);
  for (int k = 0; k < NINST; k++)
    if (sh->inst[k].cv) {
      if (!sh->inst[k].l1) CVodeSStolerances(sh->inst[k].cv, rtol, atol);   /* ewt_l1 reads sh's */
      if (sh->integrator == BALLOON_ADAMS) CVodeSetMaxOrd(sh->inst[k].cv, shoot_adams_max_order(rtol));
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

/* ---- set-up of one shot ------------------------------------------------ */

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
  const run_segment *seg = &o->u.seg;
  sh->ns = seg->ncols;
  for (int k = 0; k < sh->ns; k++) {
    memcpy(S0[k], seg->S0[k], sizeof(double) * sh->n);
    balloon_param_dir t = {.Lambda = seg->dLambda ? seg->dLambda[k] : 0.0};
    sh->term[k] = t;
  }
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

/* Whether the shot steps in the tension clock (Adams, with variational
 * first-order sensitivities or none; segments and second-order shots step
 * in s), and the root functions it needs. */
static void choose_clock_and_roots(balloon_shooter *sh, const balloon_shot *shot, const run_opts *o)
{
  sh->clocked = sh->clock == BALLOON_CLOCK_TENSION && sh->integrator == BALLOON_ADAMS
             && (sh->ns == 0 || shoot_variational(sh)) && o->kind != RUN_SEGMENT && o->kind != RUN_SECOND;
  sh->inv_pe = 1.0 / shot->pe;
  sh->l1_state = sh->clocked && o->kind == RUN_SAMPLED && sh->ns == 0;
  if (o->kind == RUN_TO_GROUND) sh->roots[sh->nroots++] = ROOT_GROUND;
  if (o->kind == RUN_SAMPLED) {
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
  shoot_current(sh, in, g->y, S);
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
    balloon_state_to_space(sh->n, S[np + j], q->z[sh->pidx[j]], tmp);
    balloon_rhs_direction(&sh->rhs, loc, y, S[j], &sh->term[j], d);
    balloon_state_to_space(sh->n, d, q->sdot[sh->pidx[j]], tmp);
  }
  const balloon_param_dir none = {0.0, 0.0, 0.0, 0.0};
  balloon_rhs_direction(&sh->rhs, loc, y, Sv, &sh->pv, d);
  balloon_state_to_space(sh->n, d, q->svdot, tmp);
  balloon_rhs_direction(&sh->rhs, loc, y, yd, &none, d);
  balloon_state_to_space(sh->n, d, q->fdot, tmp);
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
  shoot_current(sh, in, y, S);
  balloon_state_to_space(sh->n, y, out->r, out->T);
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
    balloon_state_to_space(sh->n, S[k], out->dr[sh->q_of[k]], Tdummy);
  }
  if (beta_by_symmetry) {
    out->dr[BALLOON_BETA][0] = -out->r[1];
    out->dr[BALLOON_BETA][1] = out->r[0];
    out->dr[BALLOON_BETA][2] = 0.0;
  }
  out->s_end = s;
  out->steps = steps;
  if (o->kind == RUN_SECOND) finish_second(sh, &loc, y, S, yd, o->u.second);
  if (o->kind == RUN_TO_GROUND && !(y[sh->n == 4 ? 1 : 2] <= 0.0 || fabs(y[sh->n == 4 ? 1 : 2]) < 1e-9))
    return BALLOON_ENOTFOUND;
  return BALLOON_OK;
}

/* whether sh's ordinary and sampled shots go by quadrature (first, with auto) */
static bool by_quadrature(const balloon_shooter *sh)
{
  return sh->method == BALLOON_SENS_QUADRATURE || (sh->method == BALLOON_SENS_AUTO && balloon_model_planar(sh->model));
}

static int run(balloon_shooter *sh, const balloon_shot *shot, unsigned mask,
               const run_opts *o, balloon_shot_result *out)
{
  double y0[MAX_STATES], S0[BALLOON_NSENS][MAX_STATES];
  if (!(shot->pe > 0.0) || !(shot->l0 > 0.0) || !isfinite(shot->alpha) || !isfinite(shot->beta))
    return BALLOON_EINVAL;
  const bool quadrature = by_quadrature(sh);
  if (quadrature && !balloon_model_planar(sh->model)) return BALLOON_EINVAL;   /* (no quadrature with drag) */
  if (quadrature && o->kind != RUN_SEGMENT && o->kind != RUN_SECOND) {
    if (!sh->quad && !(sh->quad = quadrature_create(sh->quad_nodes))) return BALLOON_ENOMEM;
    balloon_shot_result scratch;
    const int st = quadrature_run(sh, sh->quad, shot, mask, o, out ? out : &scratch);
    sh->quad_shots++;
    sh->steps += quadrature_evals(sh->quad);
    /* auto: a quadrature that does not converge gives way to the ODE (which counts the shot) */
    if (st != BALLOON_EINTEGRATE || sh->method != BALLOON_SENS_AUTO) {
      sh->shots++;
      return st;
    }
    sh->quad_fallbacks++;
  }
  /* With drag the equations are equivariant under rotations about the
   * axis, which fixes the eyelet: the shot of azimuth β is the one of
   * azimuth 0 turned by β, so ∂y/∂β = e_z × y exactly, for r and T alike.
   * An ordinary shot takes that column from the end state instead of
   * integrating it (a quarter of the variational system). */
  const int beta_by_symmetry = o->kind != RUN_SEGMENT && o->kind != RUN_SECOND && !balloon_model_planar(sh->model)
                            && (mask & BALLOON_SENS_BIT(BALLOON_BETA));
  if (beta_by_symmetry) mask &= ~BALLOON_SENS_BIT(BALLOON_BETA);
  if (o->kind == RUN_SEGMENT)
    prepare_segment(sh, shot->pe, o->u.seg.y0, o, y0, S0);
  else
    prepare(sh, shot, mask, y0, S0);
  sh->np2 = 0;
  if (o->kind == RUN_SECOND) second_order_setup(sh, shot, o->u.second, S0);
  choose_clock_and_roots(sh, shot, o);
  instance *in;
  int st = shoot_instance_get(sh, &in);
  if (st != BALLOON_OK) return st;
  const double l0 = shot->l0;
  const run_samples *smp = run_sampling(o);
  const int quad = smp != NULL;
  st = shoot_restart(sh, in, 0.0, 0.0, y0, S0, l0, quad, 0.0);
  if (st != BALLOON_OK) return st;
  sh->shots++;

  double s = 0.0, end_ds = 0.0;
  long steps = 0;
  if (smp && smp->dense) {
    shot_dense_start(smp->dense, sh->n, in->clocked, in->y);
    sh->dense = smp->dense;
    sh->dense_cv = in->cv;
  }
  st = shoot_integrate(sh, in, l0, o, &s, &steps, &end_ds);
  sh->dense = NULL;
  if (st != BALLOON_OK) return st;
  if (smp && smp->l1) finish_length(sh, in, end_ds, smp->l1);
  if (o->kind == RUN_SEGMENT && (st = finish_segment(sh, in, steps, o->u.seg.out)) != BALLOON_OK) return st;

  return out ? finish_shot(sh, in, o, beta_by_symmetry, s, steps, out) : BALLOON_OK;
}

int balloon_shoot(balloon_shooter *sh, const balloon_shot *shot, unsigned mask,
                  balloon_shot_result *out)
{
  run_opts o = {.kind = RUN_ENDS};
  return run(sh, shot, mask, &o, out);
}

int balloon_shoot_second(balloon_shooter *sh, const balloon_shot *shot, balloon_shot_second *second,
                         balloon_shot_result *out)
{
  if (!shoot_variational(sh)) return BALLOON_EINVAL;
  if (second->q != BALLOON_PE
      && !(second->q == BALLOON_H || second->q == BALLOON_GAMMA || second->q == BALLOON_B
           || (second->q == BALLOON_DN && !balloon_model_planar(sh->model))
           || (second->q == BALLOON_LAMBDA && sh->model->lambda_mode == BALLOON_LAMBDA_FIXED)))
    return BALLOON_EINVAL;
  run_opts o = {.kind = RUN_SECOND, .u.second = second};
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
  run_opts o = {.kind = RUN_SEGMENT, .u.seg = {y0, ncols, S0, dLambda, out}};
  return run(sh, &shot, 0, &o, NULL);
}

int balloon_shoot_to_ground(balloon_shooter *sh, const balloon_shot *shot,
                            balloon_shot_result *out)
{
  run_opts o = {.kind = RUN_TO_GROUND};
  return run(sh, shot, 0, &o, out);
}

int balloon_shoot_sampled(balloon_shooter *sh, const balloon_shot *shot, int n,
                          balloon_sample_fn fn, void *ctx, double *l1)
{
  run_opts o = {.kind = RUN_SAMPLED, .u.samples = {.n = n < 2 ? 2 : n, .fn = fn, .ctx = ctx, .l1 = l1}};
  return run(sh, shot, 0, &o, NULL);
}

int balloon_shoot_keeps_steps(const balloon_shooter *sh) { return !by_quadrature(sh); }

int balloon_shoot_dense(balloon_shooter *sh, const balloon_shot *shot, balloon_sample_fn fn, void *ctx,
                        shot_dense *d)
{
  const double ends[2] = {0.0, shot->l0};
  d->nsteps = 0;
  d->nc = 0;
  run_opts o = {.kind = RUN_SAMPLED, .u.samples = {.n = 2, .grid = ends, .kinks = 1, .fn = fn, .ctx = ctx, .dense = d}};
  return run(sh, shot, 0, &o, NULL);
}

int balloon_shoot_at(balloon_shooter *sh, const balloon_shot *shot, int n, const double *s,
                     balloon_sample_fn fn, void *ctx)
{
  if (n < 2 || s[0] != 0.0 || s[n - 1] != shot->l0) return BALLOON_EINVAL;
  for (int i = 1; i < n; i++)
    if (!(s[i] > s[i - 1])) return BALLOON_EINVAL;
  run_opts o = {.kind = RUN_SAMPLED, .u.samples = {.n = n, .grid = s, .kinks = 1, .fn = fn, .ctx = ctx}};
  return run(sh, shot, 0, &o, NULL);
}
