/* solve.c — the shooting residual as a square system for Newton, and the
 * strategies that find balloons without a guessed angle (see solve.h). */
#include "balloon/solve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "multishoot.h"
#include "solver_twin.h"
#include "cont/newton.h"
#include "sundials_flag.h"

#include <kinsol/kinsol.h>

enum { U_PE = BALLOON_U_PE, U_ALPHA = BALLOON_U_ALPHA, U_BETA = BALLOON_U_BETA, U_L0 = BALLOON_U_L0, NU };

struct balloon_solver {
  balloon_model model;
  balloon_shooter *sh;
  balloon_sens_method method;
  cont_newton *newton[4];        /* by system size 2 or 3 */
  double rtol, atol, ftol;
  double l0_max;
  balloon_progress_fn progress;  /* told how far a long search has come */
  void *progress_ctx;
  balloon_interrupt_fn interrupt;   /* asked between a long search's steps whether to stop */
  void *interrupt_ctx;
  int interrupted;                  /* it said so */
  balloon_shooting shooting;
  int segments;
  double max_growth;

  /* the reduced system being solved */
  double full[NU];
  int active[4], nact;
  double constraints[4];         /* KINSOL's, by active unknown: 2 (> 0) for p_e and l0 */
  int neq;
  int status;                    /* why the last residual evaluation failed */
  balloon_solver *twin;          /* solver_twin.h, or NULL */
};


balloon_solver *balloon_solver_create(const balloon_model *m, balloon_sens_method method)
{
  balloon_solver *s = calloc(1, sizeof *s);
  if (!s) return NULL;
  s->model = *m;
  s->method = method;
  s->sh = balloon_shooter_create(&s->model, method);
  if (!s->sh) {
    free(s);
    return NULL;
  }
  s->l0_max = 0.0;
  balloon_shooter_set_clock(s->sh, BALLOON_CLOCK_TENSION);
  balloon_solver_set_shooting(s, BALLOON_SHOOTING_SINGLE, 0, 0.0);
  balloon_solver_set_tolerances(s, 1e-8, 1e-10, 0.0);
  return s;
}

void balloon_solver_free(balloon_solver *s)
{
  if (!s) return;
  balloon_solver_free(s->twin);
  for (int k = 0; k < 4; k++) cont_newton_free(s->newton[k]);
  balloon_shooter_free(s->sh);
  free(s);
}

/* to's settings (shooter, tolerances, shooting) made from's, each set only
 * where it differs */
static void copy_settings(balloon_solver *to, const balloon_solver *from)
{
  const balloon_shooter *f = from->sh;
  balloon_shooter *t = to->sh;
  if (balloon_shooter_integrator(t) != balloon_shooter_integrator(f))
    balloon_shooter_set_integrator(t, balloon_shooter_integrator(f));
  if (balloon_shooter_clock(t) != balloon_shooter_clock(f)) balloon_shooter_set_clock(t, balloon_shooter_clock(f));
  if (balloon_shooter_quadrature_nodes(t) != balloon_shooter_quadrature_nodes(f))
    balloon_shooter_set_quadrature_nodes(t, balloon_shooter_quadrature_nodes(f));
  if (to->rtol != from->rtol || to->atol != from->atol || to->ftol != from->ftol)
    balloon_solver_set_tolerances(to, from->rtol, from->atol, from->ftol);
  to->l0_max = from->l0_max;
  to->shooting = from->shooting;
  to->segments = from->segments;
  to->max_growth = from->max_growth;
}

balloon_solver *balloon_solver_clone(const balloon_solver *s)
{
  balloon_solver *c = balloon_solver_create(&s->model, s->method);
  if (c) copy_settings(c, s);
  return c;
}

balloon_solver *balloon_solver_twin(balloon_solver *s)
{
  if (!s->twin && !(s->twin = balloon_solver_clone(s))) return NULL;
  s->twin->model = s->model;   /* (its shooter reads twin->model) */
  copy_settings(s->twin, s);
  return s->twin;
}

balloon_model *balloon_solver_model(balloon_solver *s) { return &s->model; }
balloon_shooter *balloon_solver_shooter(balloon_solver *s) { return s->sh; }
balloon_sens_method balloon_solver_method(const balloon_solver *s) { return s->method; }
double balloon_solver_rtol(const balloon_solver *s) { return s->rtol; }

double balloon_solver_residual_scale(const balloon_solver *s, double pe, double l0)
{
  if (strcmp(balloon_sens_method_kind(s->method, &s->model), "quadrature") == 0) return 1.0;
  return balloon_model_residual_scale(&s->model, pe, l0);
}
double balloon_solver_atol(const balloon_solver *s) { return s->atol; }
balloon_shooting balloon_solver_shooting(const balloon_solver *s) { return s->shooting; }

int balloon_solver_set_tolerances(balloon_solver *s, double rtol, double atol, double ftol)
{
  if (!(rtol > 0.0 && rtol < 1.0) || !(atol > 0.0 && isfinite(atol)) || !(ftol >= 0.0 && isfinite(ftol)))
    return BALLOON_EINVAL;
  s->rtol = rtol;
  s->atol = atol;
  /* The computed residual is smooth in the unknowns only down to a floor
   * between rtol/100 and rtol (the integrator's step sequence changes with
   * them; measured: ~1e-10 planar, ~3e-9 with drag, at rtol 1e-8).  Below
   * that Newton would chase noise, not the balloon: stop at rtol, which is
   * also the accuracy of the end position itself. */
  s->ftol = ftol > 0.0 ? ftol : fmax(rtol, 1e-15);
  return balloon_shooter_set_tolerances(s->sh, rtol, atol);
}

double balloon_solver_l0_max(const balloon_solver *s) { return s->l0_max > 0.0 ? s->l0_max : 4.0 * s->model.h; }

int balloon_solver_set_l0_max(balloon_solver *s, double l0_max)
{
  if (!(l0_max >= 0.0 && isfinite(l0_max))) return BALLOON_EINVAL;
  s->l0_max = l0_max;
  return BALLOON_OK;
}

void balloon_solver_set_progress(balloon_solver *s, balloon_progress_fn fn, void *ctx)
{
  s->progress = fn;
  s->progress_ctx = ctx;
}

void balloon_solver_report(balloon_solver *s, const char *stage, double fraction)
{
  if (s->progress) s->progress(s->progress_ctx, stage, fraction);
}

void balloon_solver_set_interrupt(balloon_solver *s, balloon_interrupt_fn fn, void *ctx)
{
  s->interrupt = fn;
  s->interrupt_ctx = ctx;
  s->interrupted = 0;
}

int balloon_solver_interrupted(balloon_solver *s)
{
  if (!s->interrupted && s->interrupt && s->interrupt(s->interrupt_ctx)) s->interrupted = 1;
  return s->interrupted;
}

int balloon_solver_set_shooting(balloon_solver *s, balloon_shooting mode, int segments, double max_growth)
{
  if ((mode != BALLOON_SHOOTING_SINGLE && mode != BALLOON_SHOOTING_MULTIPLE && mode != BALLOON_SHOOTING_AUTO)
      || segments < 0 || segments > 100000 || isnan(max_growth) || max_growth == INFINITY)
    return BALLOON_EINVAL;
  s->shooting = mode;
  s->segments = segments >= 2 ? segments : 0;
  s->max_growth = max_growth > 0.0 ? max_growth : 100.0;
  return BALLOON_OK;
}


const char *balloon_shooting_why_name(balloon_shooting_why why)
{
  switch (why) {
  case BALLOON_WHY_SINGLE: return "single shooting";
  case BALLOON_WHY_REQUESTED: return "requested";
  case BALLOON_WHY_GROWTH: return "single shooting's growth above --max-growth";
  case BALLOON_WHY_NOCONV: return "single shooting did not converge";
  }
  return "?";
}


static balloon_shot shot_of(const balloon_solver *s, const double *full)
{
  balloon_shot shot = {full[U_PE], full[U_ALPHA], 0.0, full[U_L0]};
  if (!balloon_model_planar(&s->model)) shot.beta = full[U_BETA];
  return shot;
}




int balloon_residual(balloon_solver *s, const balloon_shot *shot, double R[3], double J[3][4])
{
  unsigned mask = 0;
  if (J) mask = BALLOON_SENS_BIT(BALLOON_PE) | BALLOON_SENS_BIT(BALLOON_ALPHA)
              | BALLOON_SENS_BIT(BALLOON_BETA);
  balloon_shot_result res;
  int st = balloon_shoot(s->sh, shot, mask, &res);
  if (st != BALLOON_OK) return st;
  balloon_residual_rows(&s->model, &res, R, J);
  return BALLOON_OK;
}

/* ---- the reduced square system ------------------------------------------ */

static const balloon_param sens_of_unknown[NU] = {BALLOON_PE, BALLOON_ALPHA, BALLOON_BETA,
                                                 BALLOON_NONE};   /* l0: r'(l0), no sensitivity */

static int reduced_fdf(const double *u, double *F, double *J, void *params)
{
  balloon_solver *s = params;
  double full[NU];
  memcpy(full, s->full, sizeof full);
  unsigned mask = 0;
  for (int j = 0; j < s->nact; j++) {
    full[s->active[j]] = u[j];
    if (J && s->active[j] != U_L0) mask |= BALLOON_SENS_BIT(sens_of_unknown[s->active[j]]);
  }
  balloon_shot shot = shot_of(s, full);
  balloon_shot_result res;
  int st = balloon_shoot(s->sh, &shot, mask, &res);
  if (st != BALLOON_OK) {
    s->status = st;
    return 1;
  }
  double R[3], Jr[3][4];
  balloon_residual_rows(&s->model, &res, R, J ? Jr : NULL);
  for (int i = 0; i < s->neq; i++) {
    F[i] = R[i];
    if (J)
      for (int j = 0; j < s->nact; j++) J[i + s->neq * j] = Jr[i][s->active[j]];
  }
  return 0;
}

static int reduced_f(const double *u, double *F, void *params) { return reduced_fdf(u, F, NULL, params); }

static void setup_reduced(balloon_solver *s, balloon_fix fix, const balloon_shot *shot)
{
  const bool planar = balloon_model_planar(&s->model);
  s->full[U_PE] = shot->pe;
  s->full[U_ALPHA] = shot->alpha;
  s->full[U_BETA] = planar ? 0.0 : shot->beta;
  s->full[U_L0] = shot->l0;
  s->nact = balloon_launch_unknowns(&s->model, fix, s->active);
  for (int j = 0; j < s->nact; j++) s->constraints[j] = s->active[j] == U_PE || s->active[j] == U_L0 ? 2.0 : 0.0;
  int eq[3];
  s->neq = balloon_residual_components(&s->model, eq);
}

/* Newton's stopping rules for a solve near shot, u the unknowns (n). */
static cont_newton_opts newton_opts(const balloon_solver *s, const balloon_shot *shot, const double *u,
                                    int n, int max_iter)
{
  cont_newton_opts o = cont_newton_defaults();
  /* positions carry an integration error of about rtol times the deformed
   * length of the string (λ_e l0, hundreds at high stretch) when shot */
  const double size = balloon_solver_residual_scale(s, shot->pe, shot->l0);
  o.ftol = size * s->ftol;
  o.accept = size * fmax(100.0 * s->ftol, 10.0 * s->rtol);
  o.max_iter = max_iter;
  /* KINSOL's default cap (1000 |u|) lets one bad step throw the angles
   * through hundreds of turns and l0 to thousands: each such shot is then
   * hugely expensive and useless. */
  double unorm = 0.0;
  for (int j = 0; j < n; j++) unorm += u[j] * u[j];
  o.max_step = 0.5 * (1.0 + sqrt(unorm));
  o.steptol = 1e-2 * s->ftol * (1.0 + sqrt(unorm));
  return o;
}

/* The growth G of solve.h from a residual Jacobian J[i][BALLOON_U_*]. */
static double growth_of(const balloon_solver *s, const balloon_shot *x, const double J[3][4], const int *cols,
                        int ncols)
{
  double le = balloon_model_eyelet_stretch(&s->model, x->pe);
  double L = fmax(1.0, (isfinite(le) ? le : 1.0) * x->l0), G = 0.0;
  for (int c = 0; c < ncols; c++) {
    const int j = cols[c];
    const double sigma = j == U_PE ? x->pe : j == U_L0 ? x->l0 : 1.0;
    for (int i = 0; i < s->neq; i++) G = fmax(G, sigma * fabs(J[i][j]) / L);
  }
  return G;
}

static int newton_budget(balloon_solver *s, balloon_fix fix, balloon_solution *sol, int max_iter)
{
  setup_reduced(s, fix, &sol->shot);
  const int n = s->nact;
  if (!s->newton[n] && !(s->newton[n] = cont_newton_create(n))) return BALLOON_ENOMEM;
  double u[3];
  for (int j = 0; j < n; j++) u[j] = s->full[s->active[j]];
  cont_system sys = {n, reduced_f, reduced_fdf, s, NULL};
  cont_newton_opts o = newton_opts(s, &sol->shot, u, n, max_iter);
  /* p_e > 0 and l0 > 0: KINSOL shortens a step that would leave them,
   * instead of a shot refusing the point (the reduced system's unknowns) */
  o.constraints = s->constraints;
  cont_newton_stats stats;
  long shots0, steps0, shots1, steps1;
  balloon_shooter_counts(s->sh, &shots0, &steps0);
  s->status = BALLOON_OK;
  int st = cont_newton_solve(s->newton[n], &sys, u, &o, &stats);
  balloon_shooter_counts(s->sh, &shots1, &steps1);
  sol->shots += shots1 - shots0;
  sol->steps += steps1 - steps0;
  sol->newton_iterations = stats.iterations;
  sol->residual = stats.residual;
  if (st != CONT_OK && stats.kinsol_flag < 0) {
    /* KINSOL's own word for the failure, kept for the error report */
    char *name = KINGetReturnFlagName(stats.kinsol_flag);
    balloon_note_sundials_flag(name);
    free(name);
  }
  sol->segments = 1;
  sol->why = BALLOON_WHY_SINGLE;
  sol->growth = NAN;
  if (st != CONT_OK)
    return st == CONT_EFUNC && s->status != BALLOON_OK ? s->status : BALLOON_ENOCONV;
  for (int j = 0; j < n; j++) s->full[s->active[j]] = u[j];
  sol->shot = shot_of(s, s->full);
  if (!(sol->shot.pe > 0.0) || !(sol->shot.l0 > 0.0)) return BALLOON_ENOCONV;
  /* the Jacobian at the answer is at hand: measure the growth */
  const double *Jr = cont_newton_jacobian(s->newton[n]);
  if (Jr) {
    double J[3][4] = {{0}};
    for (int i = 0; i < s->neq; i++)
      for (int j = 0; j < n; j++) J[i][s->active[j]] = Jr[i + s->neq * j];
    sol->growth = growth_of(s, &sol->shot, (const double(*)[4])J, s->active, n);
  }
  return BALLOON_OK;
}

/* One single shot with sensitivities at x: the growth G and, if miss is
 * not NULL, the end's miss max |R_i|.  G is NaN if the shot fails. */
static double single_check(balloon_solver *s, balloon_fix fix, const balloon_shot *x, double *miss)
{
  double R[3], J[3][4];
  if (miss) *miss = NAN;
  if (balloon_residual(s, x, R, J) != BALLOON_OK) return NAN;
  setup_reduced(s, fix, x);
  if (miss) {
    *miss = 0.0;
    for (int i = 0; i < s->neq; i++) *miss = fmax(*miss, fabs(R[i]));
  }
  return growth_of(s, x, (const double(*)[4])J, s->active, s->nact);
}

double balloon_solver_growth(balloon_solver *s, balloon_fix fix, const balloon_shot *x)
{
  return single_check(s, fix, x, NULL);
}

int balloon_solver_newton_single(balloon_solver *s, balloon_fix fix, balloon_solution *sol)
{
  return newton_budget(s, fix, sol, 30);
}

/* Segments of a quarter wavelength: near the axis x'' ≈ −(λ/p) x, so the
 * string's loops have undeformed length about π √(p/λ); measured on a
 * 30-loop balloon, Newton converges from a launch 1 % off with 64 such
 * segments and diverges with 16 or 2 (each spanning loops).  At least 4. */
static int auto_segments(const balloon_solver *s, const balloon_shot *x)
{
  double le = balloon_model_eyelet_stretch(&s->model, x->pe);
  if (!isfinite(le) || !(le > 0.0)) le = 1.0;
  const double period = 2.0 * 3.14159265358979323846 * sqrt(x->pe / le);
  double M = ceil(4.0 * x->l0 / period);
  return (int)fmin(fmax(M, 4.0), 256.0);
}

/* Multiple shooting from sol->shot, then one single shot from the launch
 * found: its end residual and growth go into the report. */
static int newton_multiple(balloon_solver *s, balloon_fix fix, balloon_solution *sol, balloon_shooting_why why)
{
  setup_reduced(s, fix, &sol->shot);
  double u[3];
  for (int j = 0; j < s->nact; j++) u[j] = s->full[s->active[j]];
  const cont_newton_opts o = newton_opts(s, &sol->shot, u, s->nact, 40);
  long shots0, steps0, shots1, steps1;
  balloon_shooter_counts(s->sh, &shots0, &steps0);
  const int M = s->segments ? s->segments : auto_segments(s, &sol->shot);
  sol->continuity = NAN;
  int st = balloon_multishoot_newton(s->sh, &s->model, fix, M, &o, sol, &sol->continuity);
  sol->segments = M;
  sol->why = why;
  sol->growth = NAN;
  sol->single_residual = NAN;
  if (st == BALLOON_OK) sol->growth = single_check(s, fix, &sol->shot, &sol->single_residual);
  balloon_shooter_counts(s->sh, &shots1, &steps1);
  sol->shots += shots1 - shots0;
  sol->steps += steps1 - steps0;
  return st;
}

int balloon_solver_newton(balloon_solver *s, balloon_fix fix, balloon_solution *sol)
{
  switch (s->shooting) {
  case BALLOON_SHOOTING_SINGLE: return balloon_solver_newton_single(s, fix, sol);
  case BALLOON_SHOOTING_MULTIPLE: return newton_multiple(s, fix, sol, BALLOON_WHY_REQUESTED);
  case BALLOON_SHOOTING_AUTO: break;
  }
  balloon_solution single = *sol;
  int st = balloon_solver_newton_single(s, fix, &single);
  if (st == BALLOON_OK && !(single.growth > s->max_growth)) {
    *sol = single;
    return BALLOON_OK;
  }
  /* from single shooting's answer when it has one, else from the guess */
  balloon_solution multi = st == BALLOON_OK ? single : *sol;
  if (st != BALLOON_OK) {
    multi.shots = single.shots;
    multi.steps = single.steps;
  }
  int ms = newton_multiple(s, fix, &multi, st == BALLOON_OK ? BALLOON_WHY_GROWTH : BALLOON_WHY_NOCONV);
  if (ms == BALLOON_OK || st != BALLOON_OK) {
    *sol = multi;
    return ms;
  }
  *sol = single;        /* multiple shooting failed where single converged: keep single's */
  return BALLOON_OK;
}

/* ---- natural-parameter stepping ---------------------------------------- */

static double fixed_value(balloon_fix fix, const balloon_shot *x) { return fix == BALLOON_FIX_L0 ? x->l0 : x->pe; }

static void set_fixed(balloon_fix fix, balloon_shot *x, double q)
{
  if (fix == BALLOON_FIX_L0) x->l0 = q; else x->pe = q;
}

/* The eyelet stretch beyond which a branch is taken to run off to infinite
 * tension (ten times the model's range). */

/* Natural-parameter continuation of a solution in l0 or p_e, with a
 * secant predictor, step control by Newton's count, and a guard against
 * landing on another branch.  It cannot pass a fold in the quantity: the
 * step then shrinks below its minimum and BALLOON_EFOLD is returned with
 * *sol at the last point reached. */
int balloon_solver_step(balloon_solver *s, balloon_fix fix, double target, balloon_solution *sol)
{
  balloon_solution cur = *sol, prev = cur;
  int have_prev = 0;
  double q = fixed_value(fix, &cur.shot), q_prev = q;
  const double span = fabs(target - q);
  double h = fmin(span, fmax(0.05 * span, 0.02 * fabs(target)));
  /* near a fold the accepted steps shrink geometrically: stop at 1e-5 of
   * the span rather than creep toward it for thousands of shots */
  const double hmax = fmax(0.25 * span, 1e-3), hmin = 1e-5 * fmax(span, 1e-3);
  const double dir = target >= q ? 1.0 : -1.0;
  long shots = sol->shots, steps = sol->steps;
  int st = BALLOON_OK;
  /* a start already past the guard (a tall string, say) is not a runaway */
  const double runaway = fmax(BALLOON_LAMBDA_RUNAWAY, 3.0 * balloon_model_eyelet_stretch(&s->model, cur.shot.pe));

  for (int count = 0; fabs(target - q) > 0.0; count++) {
    if (count > 1000) {
      st = BALLOON_EFOLD;
      break;
    }
    if (balloon_solver_interrupted(s)) {
      st = BALLOON_EINTERRUPTED;
      break;
    }
    /* at most doubling the stepped quantity a step: a target far beyond it
     * (Δ0 = 1 − 1e-10 is l0 = 1e11 h) is reached, or refused at its fold,
     * by shots of strings near the last one's length, not by shooting a
     * string of 5e9 first (10 s of a refusal before) */
    h = fmin(h, fmax(fabs(q), 1e-3));
    double dq = fmin(h, fabs(target - q));
    double qn = fabs(target - q) - dq <= 1e-3 * hmin ? target : q + dir * dq;
    balloon_solution trial = cur;
    trial.shots = trial.steps = 0;
    if (have_prev) {
      /* secant predictor through the last two points */
      double ratio = (qn - q) / (q - q_prev);
      trial.shot.pe = cur.shot.pe + ratio * (cur.shot.pe - prev.shot.pe);
      trial.shot.alpha = cur.shot.alpha + ratio * (cur.shot.alpha - prev.shot.alpha);
      trial.shot.beta = cur.shot.beta + ratio * (cur.shot.beta - prev.shot.beta);
      trial.shot.l0 = cur.shot.l0 + ratio * (cur.shot.l0 - prev.shot.l0);
      if (!(trial.shot.pe > 0.0)) trial.shot.pe = cur.shot.pe;
      if (!(trial.shot.l0 > 0.0)) trial.shot.l0 = cur.shot.l0;
    }
    set_fixed(fix, &trial.shot, qn);
    balloon_shot predicted = trial.shot;
    st = newton_budget(s, fix, &trial, 10);
    shots += trial.shots;
    steps += trial.steps;
    /* a corrector that lands far from the predictor has jumped branch */
    int jumped = st == BALLOON_OK
              && (fabs(trial.shot.alpha - predicted.alpha) > 0.2
                  || fabs(trial.shot.beta - predicted.beta) > 0.3
                  || fabs(trial.shot.pe - predicted.pe) > 0.3 * predicted.pe + 0.1
                  || fabs(trial.shot.l0 - predicted.l0) > 0.3 * predicted.l0);
    if (st == BALLOON_OK && !jumped && trial.newton_iterations <= 8) {
      prev = cur;
      q_prev = q;
      cur = trial;
      have_prev = 1;
      q = qn;
      if (trial.newton_iterations <= 3) h = fmin(1.6 * h, hmax);
      if (balloon_model_eyelet_stretch(&s->model, cur.shot.pe) > runaway) {
        st = BALLOON_EUNBOUNDED;
        break;
      }
    } else {
      h *= 0.4;
      if (h < fmin(hmin, 1e-5 * fmax(fabs(q), 1e-3))) {   /* (relative to the span, or to q when that is less) */
        if (st == BALLOON_OK || st == BALLOON_ENOCONV) st = BALLOON_EFOLD;
        break;
      }
      st = BALLOON_OK;
    }
  }
  cur.shots = shots;
  cur.steps = steps;
  *sol = cur;
  return st;
}

/* ---- from the straight string ------------------------------------------ */

/* tension at stretch l for a string whose eyelet stretch is about l */
static double straight_tension(const balloon_model *m, double l)
{
  if (m->lambda_mode == BALLOON_LAMBDA_EYELET) return m->gamma / 3.0 * (l - 1.0 / (l * l));
  balloon_material mat;
  balloon_material_init(&mat, m->gamma, m->b, m->Lambda);
  return balloon_tension(&mat, l);
}

int balloon_solve_l0(balloon_solver *s, double l0, balloon_solution *sol)
{
  const balloon_model *m = &s->model;
  if (!(l0 > 0.0) || !isfinite(l0)) return BALLOON_EINVAL;
  memset(sol, 0, sizeof *sol);
  const double L = hypot(m->h, m->eyelet_radius);   /* distance between the eyelets */
  /* Start where tension dominates the centrifugal load (p ≫ L²/8): the
   * string is then nearly straight, with stretch L/l0 and angle atan(1/h). */
  double lambda0 = balloon_virgin_stretch(m->gamma, 0.25 * L * L);
  if (lambda0 < 1.05) lambda0 = 1.05;
  double l0_start = fmin(l0, L / lambda0);
  double lambda = L / l0_start;
  sol->shot.pe = straight_tension(m, lambda);
  sol->shot.alpha = atan2(m->eyelet_radius, m->h);
  sol->shot.beta = 0.0;
  sol->shot.l0 = l0_start;
  int st = balloon_solver_newton_single(s, BALLOON_FIX_L0, sol);
  if (st != BALLOON_OK) return st;
  if (l0_start < l0) st = balloon_solver_step(s, BALLOON_FIX_L0, l0, sol);
  if (st == BALLOON_OK) balloon_shot_canonical(m, &sol->shot);
  return st;
}

/* ---- by eyelet tension: scan the launch angle --------------------------- */

/* The scan rests on a symmetry: the balloon equations, drag included, are
 * invariant under rotations about the axis, so turning β turns the whole
 * shot.  At fixed p_e the end of a shot launched at (α, 0) and stopped
 * where z = 0 therefore decides everything: it is a balloon, after a
 * rotation by β = −(its azimuth), exactly when its distance from the axis
 * is 1.  That is one equation in one angle.  Planar, the sign of x stays
 * meaningful (β is 0), so there α spans both sides and the miss is x − 1. */
typedef struct {
  double alpha, s_ground, miss, azimuth;
  int ok;
} scan_point;

static void scan_at(balloon_solver *s, double pe, double alpha, double l0_max, scan_point *pt)
{
  balloon_shot shot = {pe, alpha, 0.0, l0_max};
  balloon_shot_result res;
  pt->alpha = alpha;
  pt->ok = balloon_shoot_to_ground(s->sh, &shot, &res) == BALLOON_OK;
  if (!pt->ok) return;
  pt->s_ground = res.s_end;
  if (balloon_model_planar(&s->model)) {
    pt->miss = res.r[0] - s->model.eyelet_radius;
    pt->azimuth = 0.0;
  } else {
    pt->miss = hypot(res.r[0], res.r[1]) - s->model.eyelet_radius;
    pt->azimuth = atan2(res.r[1], res.r[0]);
  }
}


static int already_found(const balloon_solution *list, int count, const balloon_solution *x)
{
  for (int k = 0; k < count; k++)
    if (fabs(list[k].shot.alpha - x->shot.alpha) < 1e-6 && fabs(list[k].shot.l0 - x->shot.l0) < 1e-6
        && fabs(remainder(list[k].shot.beta - x->shot.beta, 2.0 * 3.14159265358979323846)) < 1e-6)
      return 1;
  return 0;
}

static int by_l0(const void *a, const void *b)
{
  double la = ((const balloon_solution *)a)->shot.l0, lb = ((const balloon_solution *)b)->shot.l0;
  return (la > lb) - (la < lb);
}

/* Refine the root of miss(α) between scan points a and b by Newton. */
static void refine(balloon_solver *s, double pe, const scan_point *a, const scan_point *b,
                   balloon_solution *list, int max, int *found)
{
  if (fabs(b->s_ground - a->s_ground) > 0.5 * fmax(a->s_ground, b->s_ground)) return; /* a jump */
  double w = a->miss / (a->miss - b->miss);
  balloon_solution sol = {0};
  sol.shot.pe = pe;
  sol.shot.alpha = a->alpha + w * (b->alpha - a->alpha);
  sol.shot.beta = -(w < 0.5 ? a->azimuth : b->azimuth);
  sol.shot.l0 = a->s_ground + w * (b->s_ground - a->s_ground);
  if (balloon_solver_newton_single(s, BALLOON_FIX_PE, &sol) != BALLOON_OK) return;
  balloon_shot_canonical(&s->model, &sol.shot);
  if (*found < max && !already_found(list, *found, &sol)) list[(*found)++] = sol;
}

static void angle_roots(balloon_solver *s, double pe, balloon_solution *list, int max, int *count)
{
  enum { N = 241 };
  const bool planar = balloon_model_planar(&s->model);
  const double amax = 1.5, amin = planar ? -amax : 0.0;
  const double l0_max = balloon_solver_l0_max(s);
  scan_point pts[N];
  for (int i = 0; i < N; i++) {
    if (balloon_solver_interrupted(s)) return;
    scan_at(s, pe, amin + (amax - amin) * i / (N - 1), l0_max, &pts[i]);
    if (i % 8 == 0) balloon_solver_report(s, "scanning the launch angle", (double)i / N);
  }

  int found = 0;
  for (int i = 0; i + 1 < N && !balloon_solver_interrupted(s); i++) {
    const scan_point *a = &pts[i], *b = &pts[i + 1];
    if (!a->ok || !b->ok) continue;
    if ((a->miss > 0.0) != (b->miss > 0.0)) {
      refine(s, pe, a, b, list, max, &found);
      continue;
    }
    /* two roots can hide between samples near a fold in p_e, where |miss|
     * has a small local minimum: look inside such an interval */
    if (i == 0 || i + 2 >= N || !pts[i - 1].ok || !pts[i + 2].ok) continue;
    double m0 = fabs(pts[i - 1].miss), m1 = fabs(a->miss), m2 = fabs(b->miss), m3 = fabs(pts[i + 2].miss);
    if (!(m1 <= m0 && m2 <= m3 && fmin(m1, m2) < 0.5)) continue;
    enum { SUB = 8 };
    scan_point sub[SUB + 1];
    sub[0] = *a;
    sub[SUB] = *b;
    for (int k = 1; k < SUB; k++) scan_at(s, pe, a->alpha + (b->alpha - a->alpha) * k / SUB, l0_max, &sub[k]);
    for (int k = 0; k < SUB; k++)
      if (sub[k].ok && sub[k + 1].ok && (sub[k].miss > 0.0) != (sub[k + 1].miss > 0.0))
        refine(s, pe, &sub[k], &sub[k + 1], list, max, &found);
  }
  *count = found;
}

int balloon_solve_pe(balloon_solver *s, double pe, balloon_solution *list, int max, int *count)
{
  if (!(pe > 0.0) || !isfinite(pe)) return BALLOON_EINVAL;
  *count = 0;
  /* what the model rules out is said at once, not after a fruitless scan */
  if (pe < balloon_model_pe_min(&s->model)) return BALLOON_EIMPOSSIBLE;
  if (balloon_model_crossings_min(&s->model, pe) > BALLOON_MAX_CROSSINGS) return BALLOON_ETOOMANY;
  angle_roots(s, pe, list, max, count);
  if (balloon_solver_interrupted(s)) return BALLOON_EINTERRUPTED;
  qsort(list, (size_t)*count, sizeof *list, by_l0);
  return *count > 0 ? BALLOON_OK : BALLOON_ENOTFOUND;
}

int balloon_solve_pe_nearest(balloon_solver *s, double pe, int use_delta0, double delta0,
                             balloon_solution *sol)
{
  enum { MAXSOL = 64 };
  balloon_solution list[MAXSOL];
  int n = 0;
  int st = balloon_solve_pe(s, pe, list, MAXSOL, &n);
  if (st != BALLOON_OK) return st;
  *sol = list[balloon_nearest_delta0(&s->model, list, n, use_delta0, delta0)];
  return BALLOON_OK;
}

int balloon_nearest_delta0(const balloon_model *m, const balloon_solution *list, int n, int use_delta0,
                           double delta0)
{
  int best = 0;
  for (int k = 1; use_delta0 && k < n; k++)
    if (fabs(balloon_delta0_of_l0(m, list[k].shot.l0) - delta0)
        < fabs(balloon_delta0_of_l0(m, list[best].shot.l0) - delta0))
      best = k;
  return best;
}
