/* trace.c — the trace object (trace.h): a whole balloon curve with its
 * special points, stability along it if asked, and the policy that makes
 * the answers good (starting balloon, tolerances of path and rows, stops,
 * errors), on the branch driver of the continuation layer. */
#define _POSIX_C_SOURCE 200809L
#include "balloon/trace.h"

#include "cores.h"
#include "clock.h"
#include "vec.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cont/branch.h>

#include "balloon/model.h"
#include "balloon/status.h"


balloon_trace_opts balloon_trace_defaults(void)
{
  return (balloon_trace_opts){
    .path_rtol = 0.0, .h0 = 0.05, .h_min = 1e-7, .h_max = 1.0, .max_points = 2000,
    .switch_branches = 0, .threads = 0, .segments = 0,
    .stability = 0, .stability_modes = 12, .stability_points = 32, .stability_tol = BALLOON_MODE_RESOLVED,
    .stability_max_points = BALLOON_POINTS_CAP, .sigma_tol = 1e-9, .criticality = 1,
  };
}

int balloon_trace_fit_steps(balloon_trace_opts *o, int given_h0, int given_h_min, int given_h_max)
{
  if (!given_h0) {
    if (given_h_max && o->h0 > o->h_max) o->h0 = o->h_max;
    if (given_h_min && o->h0 < o->h_min) o->h0 = o->h_min;
  }
  if (!given_h_max && o->h_max < o->h0) o->h_max = o->h0;
  if (!given_h_min && o->h_min > o->h0) o->h_min = o->h0;
  return o->h_min <= o->h0 && o->h0 <= o->h_max ? BALLOON_OK : BALLOON_EINVAL;
}

static const char *const end_names[] = {"target", "max-points", "runaway", "stuck", "left", "edge", "stopped"};

const char *balloon_trace_end_name(balloon_trace_end end)
{
  if (end < 0 || (size_t)end >= sizeof end_names / sizeof *end_names) return "none";
  return end_names[end];
}

int balloon_trace_end_complete(balloon_trace_end end)
{
  return end == BALLOON_TRACE_END_TARGET || end == BALLOON_TRACE_END_LEFT || end == BALLOON_TRACE_END_RUNAWAY ||
         end == BALLOON_TRACE_END_EDGE;
}

const char *balloon_special_type_name(balloon_special_type type)
{
  switch (type) {
  case BALLOON_SPECIAL_FOLD: return "fold";
  case BALLOON_SPECIAL_BRANCH_POINT: return "branch_point";
  case BALLOON_SPECIAL_STABILITY_CHANGE: return "stability_change";
  }
  return "";
}

double balloon_param_edge(balloon_param q)
{
  switch (q) {
  case BALLOON_DN: case BALLOON_B: case BALLOON_EYELET_RADIUS: return 0.0;
  case BALLOON_LAMBDA: return 1.0;
  default: return NAN;
  }
}

double balloon_location_error(double spread, double rtol, double value, int quadrature)
{
  return spread + (quadrature ? 1.0 : 50.0) * rtol * fabs(value);
}

/* ---- the object ----------------------------------------------------------- */

typedef struct {
  balloon_trace_row pub;
  double u[BALLOON_CURVE_MAX_N];
  balloon_profile prof;
  long job;                 /* its refinement at rtol, or −1: already there */
  double pe_correction;     /* |the refinement's last correction of p_e| */
} row;


struct balloon_trace {
  balloon_trace_spec spec;
  balloon_trace_opts o;
  balloon_trace_observer obs;
  balloon_solver *tmpl;     /* the caller's configuration (a clone) */
  double rtol, atol;        /* the rows' */
  const char *param_name;   /* "delta0", "l0", "pe" or the model parameter's */
  double h;                 /* the model's h as given */
  int quadrature;           /* drag-free balloons by quadrature: their errors */
  /* one attempt's */
  int refine;               /* the path is looser than the rows */
  double path_rtol;
  balloon_solver *s, *sf;   /* the path's (the start's too) and the fine side's */
  balloon_curve *curve, *fine;
  cont_pool *pool;
  cont_branch *br;
  cont_branch_opts bo;
  balloon_curve_layout at;
  balloon_stability_watch *watch;
  cont_test stability_test;    /* the watch as the driver's test function */
  balloon_stability_change changes[BALLOON_STABILITY_ROW_CHANGES];
  int have_changes;
  balloon_row_stability row_stability;   /* the row about to be kept: its stability ... */
  int found[BALLOON_STABILITY_ROW_CHANGES], nfound;   /* ... and the changes before it */
  int row_failed, runaway, user_stopped;
  long points;
  vec rows, specials, dropped;
  balloon_trace_end end;
  double reached, reached_pe;
  size_t failed_row;
  double failed_residual;
  int started;
  balloon_trace_cost cost;
  double t0, t_start, t_path;
};

static void attempt_free(balloon_trace *t)
{
  if (t->have_changes)
    for (int k = 0; k < BALLOON_STABILITY_ROW_CHANGES; k++) balloon_stability_change_free(&t->changes[k]);
  t->have_changes = 0;
  balloon_stability_watch_free(t->watch);
  cont_branch_free(t->br);
  cont_pool_free(t->pool);
  balloon_curve_free(t->fine);
  balloon_solver_free(t->sf);
  balloon_curve_free(t->curve);
  balloon_solver_free(t->s);
  t->watch = NULL;
  t->br = NULL;
  t->pool = NULL;
  t->fine = t->curve = NULL;
  t->sf = t->s = NULL;
  t->rows.n = t->specials.n = t->dropped.n = 0;
  t->row_failed = t->runaway = t->user_stopped = 0;
  t->points = 0;
  t->end = BALLOON_TRACE_END_NONE;
}

void balloon_trace_free(balloon_trace *t)
{
  if (!t) return;
  attempt_free(t);
  free(t->rows.items);
  free(t->specials.items);
  free(t->dropped.items);
  balloon_solver_free(t->tmpl);
  free(t);
}

static balloon_solver *solver_at(const balloon_trace *t, double rtol, double atol)
{
  balloon_solver *s = balloon_solver_clone(t->tmpl);
  if (s && balloon_solver_set_tolerances(s, rtol, atol, 0.0) != BALLOON_OK) {
    balloon_solver_free(s);
    return NULL;
  }
  return s;
}

static int check(const balloon_trace_spec *sp, const balloon_trace_opts *o, const balloon_solver *s,
                 const char **why)
{
#define REFUSE(w) do { *why = (w); return BALLOON_EINVAL; } while (0)
  const double rtol = balloon_solver_rtol(s);
  if (!(isfinite(sp->from) && isfinite(sp->to)) || sp->from == sp->to) REFUSE("from, to");
  if (sp->axis == BALLOON_TRACE_DELTA0 && (sp->from >= 1.0 || sp->to >= 1.0)) REFUSE("from, to (delta0 < 1)");
  if ((sp->axis == BALLOON_TRACE_L0 || sp->axis == BALLOON_TRACE_PE) && (sp->from <= 0.0 || sp->to <= 0.0))
    REFUSE("from, to (> 0)");
  if (sp->axis == BALLOON_TRACE_MODEL) {
    if (!*balloon_param_name(sp->q)) REFUSE("q");
    if (sp->hold != BALLOON_FIX_L0 && sp->hold != BALLOON_FIX_PE) REFUSE("hold");
    if (!(sp->held > 0.0 && isfinite(sp->held))) REFUSE("held");
  } else if (sp->axis != BALLOON_TRACE_DELTA0 && sp->axis != BALLOON_TRACE_L0 && sp->axis != BALLOON_TRACE_PE) {
    REFUSE("axis");
  }
  if (sp->start != BALLOON_START_AT_FROM && sp->start != BALLOON_START_SHOT && sp->start != BALLOON_START_PE)
    REFUSE("start");
  if (sp->start == BALLOON_START_PE && !(sp->start_pe > 0.0 && isfinite(sp->start_pe))) REFUSE("start_pe");
  if (!(o->h_min > 0.0 && o->h_min <= o->h0 && o->h0 <= o->h_max && isfinite(o->h_max))) REFUSE("h_min, h0, h_max");
  if (o->max_points < 2) REFUSE("max_points");
  if (o->threads < 0 || o->threads > 64) REFUSE("threads");
  if (o->segments != 0 && (o->segments < 2 || o->segments > 256)) REFUSE("segments");
  if (!(o->path_rtol == 0.0 || (o->path_rtol >= rtol && o->path_rtol <= 1e-2))) REFUSE("path_rtol");
  const int loose = o->path_rtol > rtol;
  if (o->segments && (sp->axis == BALLOON_TRACE_MODEL || loose)) REFUSE("segments");
  if (o->stability) {
    if (o->segments || loose) REFUSE("stability (not with segments or a loose path)");
    if (o->stability_modes < 2 || o->stability_modes > 400) REFUSE("stability_modes");
    if (o->stability_points < 8 || o->stability_points > 400) REFUSE("stability_points");
    if (o->stability_max_points < 8 || o->stability_max_points > 400) REFUSE("stability_max_points");
    if (!(o->stability_tol >= 0.0 && o->stability_tol <= 1e-2)) REFUSE("stability_tol");
    if (!(o->sigma_tol > 0.0)) REFUSE("sigma_tol");
  }
  return BALLOON_OK;
#undef REFUSE
}

balloon_trace *balloon_trace_create(const balloon_solver *s, const balloon_trace_spec *spec,
                                    const balloon_trace_opts *opts, const balloon_trace_observer *obs,
                                    int *status, const char **why)
{
  const char *dummy;
  if (!why) why = &dummy;
  *why = NULL;
  int st_local;
  if (!status) status = &st_local;
  *status = BALLOON_EINVAL;
  if (!s || !spec) {
    *why = s ? "spec" : "solver";
    return NULL;
  }
  const balloon_trace_opts o = opts ? *opts : balloon_trace_defaults();
  if ((*status = check(spec, &o, s, why)) != BALLOON_OK) return NULL;
  balloon_trace *t = calloc(1, sizeof *t);
  if (!t || !(t->tmpl = balloon_solver_clone(s))) {
    free(t);
    *status = BALLOON_ENOMEM;
    return NULL;
  }
  t->spec = *spec;
  t->o = o;
  if (obs) t->obs = *obs;
  t->o.threads = balloon_threads_or_cores(t->o.threads);
  t->rows.size = sizeof(row);
  t->specials.size = t->dropped.size = sizeof(balloon_trace_special);
  t->end = BALLOON_TRACE_END_NONE;
  t->rtol = balloon_solver_rtol(s);
  t->atol = balloon_solver_atol(s);
  balloon_model *m = balloon_solver_model(t->tmpl);
  if (spec->axis == BALLOON_TRACE_MODEL) {
    /* the model starts at from; d_n continued: the 6-state model all along, even at d_n = 0 */
    if (spec->q == BALLOON_DN) {
      if (m->kind == BALLOON_KIND_PLANAR) {
        balloon_trace_free(t);
        *status = BALLOON_EINVAL;
        *why = "q (the planar model has no drag)";
        return NULL;
      }
      m->kind = BALLOON_KIND_DRAG;
    }
    double *slot = balloon_param_slot(m, spec->q);
    if (slot) *slot = spec->from;
  }
  t->h = m->h;
  t->param_name = spec->axis == BALLOON_TRACE_DELTA0 ? "delta0"
                  : spec->axis == BALLOON_TRACE_L0   ? "l0"
                  : spec->axis == BALLOON_TRACE_PE   ? "pe"
                                                     : balloon_param_name(spec->q);
  t->quadrature = !o.segments && strcmp(balloon_sens_method_kind(balloon_solver_method(s), m), "quadrature") == 0;
  t->path_rtol = o.path_rtol > 0.0 ? o.path_rtol : t->rtol;
  *status = BALLOON_OK;
  return t;
}

/* ---- the starting balloon ------------------------------------------------- */

static int start_balloon(const balloon_trace *t, balloon_solver *s, balloon_solution *sol)
{
  const balloon_trace_spec *sp = &t->spec;
  const balloon_model *m = balloon_solver_model(s);
  memset(sol, 0, sizeof *sol);
  const int model = sp->axis == BALLOON_TRACE_MODEL;
  const double l0_from = sp->axis == BALLOON_TRACE_DELTA0 ? balloon_l0_of_delta0(m, sp->from) : sp->from;
  if (sp->start != BALLOON_START_AT_FROM) {
    int st;
    if (sp->start == BALLOON_START_SHOT) {
      sol->shot = sp->shot;
    } else {
      st = balloon_solve_pe_nearest(s, sp->start_pe, sp->has_delta0_guess, sp->delta0_guess, sol);
      if (st != BALLOON_OK) return st;
    }
    const balloon_fix fix =
      (sp->axis == BALLOON_TRACE_PE || (model && sp->hold == BALLOON_FIX_PE)) ? BALLOON_FIX_PE : BALLOON_FIX_L0;
    st = balloon_solver_newton(s, fix, sol);
    const double target = sp->axis == BALLOON_TRACE_PE ? sp->from : model ? sp->held : l0_from;
    if (st == BALLOON_OK) st = balloon_solver_step(s, fix, target, sol);
    return st;
  }
  if (sp->axis == BALLOON_TRACE_DELTA0 || sp->axis == BALLOON_TRACE_L0) return balloon_solve_l0(s, l0_from, sol);
  if (model && sp->hold == BALLOON_FIX_L0) return balloon_solve_l0(s, sp->held, sol);
  const double pe = sp->axis == BALLOON_TRACE_PE ? sp->from : sp->held;
  return balloon_solve_pe_nearest(s, pe, sp->has_delta0_guess, sp->delta0_guess, sol);
}

/* ---- rows and special points ---------------------------------------------- */

static row *row_at(const balloon_trace *t, size_t i) { return (row *)t->rows.items + i; }

/* branch.csv's columns of w from its unknowns and profile */
static void publish(const balloon_trace *t, row *w)
{
  const balloon_curve_layout at = t->at;
  balloon_trace_row *p = &w->pub;
  const double l0 = w->u[at.l0];
  const double h = at.q >= 0 && t->spec.q == BALLOON_H ? w->u[at.q] : t->h;
  p->delta0 = (l0 - h) / l0;
  p->pe = w->u[at.pe];
  p->lambda_e = w->prof.lambda_e;
  p->l0 = l0;
  p->l1 = w->prof.l1;
  p->alpha = w->u[at.alpha];
  p->beta = at.beta >= 0 ? w->u[at.beta] : 0.0;
  p->r_max = w->prof.r_max;
  p->lambda_max = w->prof.lambda_max;
  p->axis_crossings = w->prof.axis_crossings;
  /* a bound on p_e's error, 100 rtol |p_e|: rows re-converged at rtol
   * 1e-12 missed by 2–41 rtol on the planar branch (most on the climb to
   * the asymptote), at most 11 rtol on the drag curve (accuracy.md); a
   * solve measures its own, a trace would pay a shot or two per row; a
   * row refined at rtol (a loose path) adds its last correction */
  p->pe_error = 100.0 * t->rtol * fabs(w->u[at.pe]) + w->pe_correction;
  p->lambda_min = w->prof.lambda_min;
  p->delta1 = w->prof.delta1;
  p->q = at.q >= 0 ? w->u[at.q] : NAN;
}

/* A row at pt, on the curve c it was computed on.  A row the driver gave
 * the pool (job ≥ 0) takes its profile from the refinement; any other
 * takes it on c now. */
static int add_row(balloon_trace *t, balloon_curve *c, const cont_point *pt, int branch, long job)
{
  row *w = vec_push(&t->rows);
  if (!w) return BALLOON_ENOMEM;
  w->pub.branch = branch;
  /* the curve's own unknowns (multiple shooting's interior states are not kept) */
  memcpy(w->u, pt->u, sizeof(double) * (size_t)balloon_curve_layout_of(c).n);
  w->pub.newton_iterations = pt->iterations;
  w->job = job;
  if (job < 0) {
    int st = balloon_curve_profile(c, pt->u, &w->prof);
    if (st != BALLOON_OK) return st;
  } else {
    w->prof = (balloon_profile){.lambda_e = NAN, .l1 = NAN, .r_max = NAN, .lambda_max = NAN, .lambda_min = NAN,
                                .delta1 = NAN};
  }
  publish(t, w);
  t->rows.n++;
  return BALLOON_OK;
}

/* A special point located at loc on curve c (the path's or the fine one):
 * into the list, or the dropped list when its balloon has no profile.
 * component: the located unknown (−1: a branch point, all of them). */
static balloon_trace_special *add_special(balloon_trace *t, balloon_curve *c, balloon_special_type type,
                                          const char *parameter, const cont_located *loc, int component, int branch,
                                          double extra_spread)
{
  const balloon_curve_layout at = balloon_curve_layout_of(c);
  balloon_shot shot;
  balloon_curve_unpack(c, loc->at.u, &shot);
  balloon_profile pr;
  const int have_profile = balloon_curve_profile(c, loc->at.u, &pr) == BALLOON_OK;
  balloon_trace_special *j = vec_push(have_profile ? &t->specials : &t->dropped);
  if (!j) return NULL;
  j->type = type;
  j->parameter = parameter;
  j->pe = shot.pe;
  if (!have_profile) {
    /* no profile, no entry: a special point is reported with its balloon or not at all */
    t->dropped.n++;
    return NULL;
  }
  const double h = balloon_curve_model(c)->h;
  j->delta0 = (shot.l0 - h) / shot.l0;
  j->lambda_e = pr.lambda_e;
  j->l0 = shot.l0;
  j->alpha = shot.alpha;
  j->beta = shot.beta;
  j->q = at.q >= 0 ? loc->at.u[at.q] : NAN;
  /* error: the locator's spread in the located value plus the
   * integration's share */
  double spread, value;
  if (component >= 0) {
    /* (extra: a share of the error the bracket does not show, in the component) */
    spread = fabs(loc->lo.u[component] - loc->hi.u[component]) + extra_spread;
    value = loc->at.u[component];
    if (component == at.l0 && strcmp(parameter, "delta0") == 0) {
      spread *= h / (value * value);
      value = (value - h) / value;
    }
  } else {
    spread = 0.0;
    value = 0.0;
    for (int k = 0; k < at.n; k++) {   /* the balloon's own quantities */
      spread = fmax(spread, fabs(loc->lo.u[k] - loc->hi.u[k]));
      value = fmax(value, fabs(loc->at.u[k]));
    }
  }
  j->value = value;
  j->error = balloon_location_error(spread, t->rtol, value, t->quadrature);
  /* the nearer of the last two rows */
  const size_t n = t->rows.n;
  size_t nearest = n ? n - 1 : 0;
  if (n >= 2) {
    double d1 = 0.0, d2 = 0.0;
    for (int k = 0; k < at.n; k++) {
      d1 += pow(row_at(t, n - 1)->u[k] - loc->at.u[k], 2);
      d2 += pow(row_at(t, n - 2)->u[k] - loc->at.u[k], 2);
    }
    if (d2 < d1) nearest = n - 2;
  }
  j->row = nearest;
  j->branch = branch;
  j->axis_crossings = pr.axis_crossings;
  j->evaluations = loc->evaluations;
  t->specials.n++;
  return j;
}

static const char *component_name(const balloon_trace *t, int k)
{
  if (k == t->at.l0) return "delta0";
  if (k == t->at.pe) return "pe";
  return t->param_name;
}

static int tell_special(balloon_trace *t)
{
  return t->obs.special && t->obs.special(t->obs.ctx, t, t->specials.n - 1) ? 1 : 0;
}

/* The stability test (cont_test's row()): the row's spectrum, and every
 * change since the row before it located and handed to the driver; kept
 * for the row, which the observer sees next. */
static int stability_row(void *ctx, cont_tracer *tr, const cont_point *prev, const cont_point *pt,
                         cont_test_report *rep)
{
  balloon_trace *t = ctx;
  int nchanges = 0;
  const double t0 = balloon_now();
  t->nfound = 0;
  const int st = balloon_stability_row(t->watch, tr, prev, pt, t->o.sigma_tol, &t->row_stability, t->changes,
                                       BALLOON_STABILITY_ROW_CHANGES, &nchanges);
  t->cost.stability_seconds += balloon_now() - t0;
  if (st != BALLOON_OK) {
    t->row_stability = (balloon_row_stability){0, -1, 0, NAN, NAN, BALLOON_MODE_IN_PLANE, 0};
    t->cost.stability_failed++;
    return 0;
  }
  for (int k = 0; k < nchanges; k++) cont_test_found(rep, k, &t->changes[k].loc);
  return 0;
}

/* the row's stability and the changes found before it, now that it is kept */
static int row_stability(balloon_trace *t, const cont_row *r)
{
  row_at(t, t->rows.n - 1)->pub.stability = t->row_stability;
  int stop = 0;
  for (int i = 0; i < t->nfound; i++) {
    const balloon_stability_change *ch = &t->changes[t->found[i]];
    balloon_trace_special *j =
      add_special(t, t->curve, BALLOON_SPECIAL_STABILITY_CHANGE, "delta0", &ch->loc, t->at.l0, r->branch,
                  ch->discretisation_l0);
    if (!j) continue;
    j->kind = ch->kind;
    j->located = ch->located;
    j->frequency = ch->im;
    j->growth_rate = ch->re;
    j->unstable_before = ch->unstable_before;
    j->unstable_after = ch->unstable_after;
    j->mode = ch->mode;
    j->mode_kind = ch->mode_kind;
    j->criticality_status = -1;
    stop |= tell_special(t);
  }
  t->nfound = 0;
  return stop;
}

/* A row: kept (its profile on the curve it lies on: the problem's params
 * are the curve); past a branch's first row, the branch stops where it
 * runs off to unbounded tension (λ_e > BALLOON_LAMBDA_RUNAWAY). */
static int on_row(void *ctx, const cont_row *r)
{
  balloon_trace *t = ctx;
  t->points = r->index + 1;
  if (add_row(t, r->on->params, r->pt, r->branch, r->job) != BALLOON_OK) {
    t->row_failed = 1;
    return 1;
  }
  int stop = t->watch ? row_stability(t, r) : 0;
  if (t->obs.row && t->obs.row(t->obs.ctx, t, t->rows.n - 1)) stop = 1;
  if (stop) {
    t->user_stopped = 1;
    return 1;
  }
  if (r->index == 0) return 0;
  if (!r->last && balloon_model_eyelet_stretch(balloon_curve_model(t->curve), r->pt->u[t->at.pe]) >
                    BALLOON_LAMBDA_RUNAWAY) {
    t->runaway = 1;
    return 1;
  }
  return 0;
}

static int on_special(void *ctx, const cont_special *sp)
{
  balloon_trace *t = ctx;
  const balloon_trace_special *j = NULL;
  if (sp->kind == CONT_SPECIAL_TEST) {   /* a stability change: kept with its row (row_stability) */
    if (t->nfound < BALLOON_STABILITY_ROW_CHANGES) t->found[t->nfound++] = sp->k;
    return 0;
  }
  if (sp->kind == CONT_SPECIAL_FOLD)
    j = add_special(t, sp->on->params, BALLOON_SPECIAL_FOLD, component_name(t, sp->k), sp->loc, sp->k, sp->branch,
                    0.0);
  else if (sp->kind == CONT_SPECIAL_BRANCH_POINT)
    j = add_special(t, sp->on->params, BALLOON_SPECIAL_BRANCH_POINT, t->param_name, sp->loc, -1, sp->branch, 0.0);
  if (j && tell_special(t)) {
    t->user_stopped = 1;
    return 1;
  }
  return 0;
}

/* ---- one attempt -------------------------------------------------------------- */

/* The path's curve at path_rtol; the fine side's at rtol (none when the
 * path is the rows) and the pool that refines the rows; the driver. */
static int set_up(balloon_trace *t)
{
  const balloon_trace_spec *sp = &t->spec;
  const int model = sp->axis == BALLOON_TRACE_MODEL;
  const balloon_fix fix = model && sp->hold == BALLOON_FIX_PE ? BALLOON_FIX_PE : BALLOON_FIX_L0;
  const balloon_param q = model ? sp->q : BALLOON_NONE;
  const double fixed_value = model ? sp->held : 0.0;
  int st;
  t->curve = t->o.segments ? balloon_curve_create_multiple(t->s, t->o.segments, &st, NULL)
                           : balloon_curve_create(t->s, q, fix, fixed_value, &st, NULL);
  if (!t->curve) return st;
  if (t->refine) {
    t->sf = solver_at(t, t->rtol, t->atol);
    t->fine = t->sf ? balloon_curve_create(t->sf, q, fix, fixed_value, NULL, NULL) : NULL;
    /* rows are corrected by shots without sensitivities in the tension
     * clock (curve_pool.c).  At rtol/10 the planar branch's rows land
     * within 1.5e-12 of an independent reference at rtol 1e-13, where the
     * variational shots of a trace at rtol throughout land within 7.8e-12
     * (accuracy.md) */
    balloon_solver *srows = solver_at(t, 0.1 * t->rtol, 0.1 * t->atol);
    t->pool = srows ? balloon_curve_pool(srows, q, fix, fixed_value, t->o.threads) : NULL;
    balloon_solver_free(srows);
    if (!t->fine || !t->pool) return BALLOON_ENOMEM;
  }
  const balloon_curve_layout at = t->at = balloon_curve_layout_of(t->curve);
  const balloon_model *m = balloon_curve_model(t->curve);
  /* the driver: the path at path_rtol, folds, branch points and the last
   * row at rtol, the other rows refined by the pool */
  cont_branch_opts *bo = &t->bo;
  *bo = cont_branch_defaults();
  bo->tracer = balloon_curve_tracer_opts(t->curve, t->path_rtol);
  bo->tracer.h0 = t->o.h0;
  bo->tracer.h_min = t->o.h_min;
  bo->tracer.h_max = t->o.h_max;
  bo->fine_tracer = bo->tracer;
  bo->fine_tracer.ftol = t->rtol;
  bo->fine_tracer.accept = 100.0 * t->rtol;
  bo->fine = t->fine ? balloon_curve_problem(t->fine) : NULL;
  bo->pool = t->pool;
  bo->param = sp->axis == BALLOON_TRACE_PE ? at.pe : model ? at.q : at.l0;
  bo->target = sp->axis == BALLOON_TRACE_DELTA0 ? balloon_l0_of_delta0(m, sp->to) : sp->to;
  bo->from = sp->axis == BALLOON_TRACE_DELTA0 ? balloon_l0_of_delta0(m, sp->from) : sp->from;
  bo->edge = at.q == bo->param ? balloon_param_edge(sp->q) : NAN;
  bo->end_tol = 1e-6 * fmax(1.0, fabs(sp->to - sp->from));
  bo->max_points = t->o.max_points;
  bo->switch_branches = t->o.switch_branches;
  bo->switch_eps = t->o.h0;
  if (t->o.stability) {
    balloon_stability_opts so = balloon_stability_resolved();
    so.points = t->o.stability_points;
    so.tol = t->o.stability_tol;
    so.max_points = t->o.stability_max_points;
    so.threads = t->o.threads >= 2 ? 2 : 1;   /* each row's two resolutions at once */
    t->watch = balloon_stability_watch_create(t->curve, &so, t->o.stability_modes, NULL, NULL);
    t->have_changes = 1;
    int ok = t->watch != NULL;
    for (int k = 0; k < BALLOON_STABILITY_ROW_CHANGES; k++)
      ok = balloon_stability_change_init(&t->changes[k], t->curve) == BALLOON_OK && ok;
    if (!ok) return BALLOON_ENOMEM;
    t->stability_test = (cont_test){.dim = 0, .row = stability_row, .ctx = t};
    bo->tests = &t->stability_test;
    bo->ntests = 1;
  }
  const cont_observer obs = {on_row, on_special, t};
  t->br = cont_branch_create(balloon_curve_problem(t->curve), bo, &obs);
  return t->br ? BALLOON_OK : BALLOON_ENOMEM;
}

/* Solver, starting balloon, driver, first row. */
static int attempt_start(balloon_trace *t)
{
  attempt_free(t);
  t->refine = t->path_rtol > t->rtol;
  /* the path at path_rtol (atol in the same ratio to it) */
  t->s = solver_at(t, t->path_rtol, t->atol * (t->path_rtol / t->rtol));
  if (!t->s) return BALLOON_ENOMEM;
  balloon_solution sol;
  int rc = start_balloon(t, t->s, &sol);
  if (rc != BALLOON_OK) return rc;
  if ((rc = set_up(t)) != BALLOON_OK) return rc;
  const int n = balloon_curve_problem(t->curve)->n, k = t->bo.param;
  double *u0 = calloc(2 * (size_t)n, sizeof(double)), *dir = u0 ? u0 + n : NULL;
  if (!u0) return BALLOON_ENOMEM;
  rc = balloon_curve_pack(t->curve, &sol.shot, u0);
  if (rc == BALLOON_OK) {
    dir[k] = t->bo.target > u0[k] ? 1.0 : -1.0;
    t->t_start = balloon_now();
    if (cont_branch_start(t->br, u0, dir) != CONT_OK) t->started = 2;   /* ended at once (stuck) */
    else t->started = 1;
  }
  free(u0);
  return rc;
}

/* The rows at rtol: wait for their refinement and take it.  BALLOON_OK,
 * or BALLOON_ENOCONV when a row could not be corrected (failed_row). */
static int take_rows(balloon_trace *t)
{
  if (!t->pool) return BALLOON_OK;
  cont_pool_finish(t->pool);
  long shots, steps;
  balloon_curve_pool_counts(t->pool, &shots, &steps);
  t->cost.refine_shots = shots;
  t->cost.shots += shots;
  t->cost.steps += steps;
  t->cost.refine_evaluations = cont_pool_evaluations(t->pool);
  const int n = t->at.n;
  for (size_t i = 0; i < t->rows.n; i++) {
    row *w = row_at(t, i);
    if (w->job < 0) continue;
    const cont_pool_result *res = cont_pool_result_of(t->pool, w->job);
    if (res->status != BALLOON_OK) {
      t->failed_row = i;
      t->failed_residual = res->residual;
      return BALLOON_ENOCONV;
    }
    memcpy(w->u, res->u, sizeof(double) * (size_t)n);
    w->prof = *(const balloon_profile *)res->extra;
    w->pe_correction = fabs(res->correction[t->at.pe]);
    w->job = -1;
    publish(t, w);
  }
  return BALLOON_OK;
}

/* Every located Hopf point's criticality, on threads: the model at the
 * point's parameter, the pair there (Re σ ≈ 0). */
static int hopf_criticality(balloon_trace *t)
{
  const balloon_param q = t->spec.axis == BALLOON_TRACE_MODEL ? t->spec.q : BALLOON_NONE;
  const size_t n = t->specials.n;
  balloon_hopf_point *pts = malloc(sizeof *pts * (n ? n : 1));
  size_t *which = malloc(sizeof(size_t) * (n ? n : 1));
  balloon_criticality *out = malloc(sizeof *out * (n ? n : 1));
  int *st = malloc(sizeof(int) * (n ? n : 1)), count = 0;
  const int rc = pts && which && out && st ? BALLOON_OK : BALLOON_ENOMEM;
  for (size_t i = 0; rc == BALLOON_OK && i < n; i++) {
    const balloon_trace_special *j = (const balloon_trace_special *)t->specials.items + i;
    if (j->type != BALLOON_SPECIAL_STABILITY_CHANGE || j->kind != BALLOON_CHANGE_HOPF || !j->located) continue;
    balloon_hopf_point *p = &pts[count];
    *p = (balloon_hopf_point){*balloon_curve_model(t->curve), {j->pe, j->alpha, j->beta, j->l0}, j->growth_rate,
                              j->frequency};
    if (q != BALLOON_NONE) *balloon_param_slot(&p->model, q) = j->q;
    which[count++] = i;
  }
  if (rc == BALLOON_OK && count > 0) {
    balloon_criticality_many(count, pts, NULL, t->o.threads, out, st);
    for (int k = 0; k < count; k++) {
      balloon_trace_special *j = (balloon_trace_special *)t->specials.items + which[k];
      j->criticality_status = st[k];
      j->criticality = out[k];
    }
  }
  free(pts);
  free(which);
  free(out);
  free(st);
  return rc;
}

/* After the driver: the end, the refined rows, where it got to, the cost. */
static int finish(balloon_trace *t)
{
  switch (cont_branch_end(t->br)) {
  case CONT_END_TARGET: t->end = BALLOON_TRACE_END_TARGET; break;
  case CONT_END_MAX_POINTS: t->end = BALLOON_TRACE_END_MAX_POINTS; break;
  case CONT_END_STOPPED:
    t->end = t->user_stopped ? BALLOON_TRACE_END_STOPPED
             : t->runaway && !t->row_failed ? BALLOON_TRACE_END_RUNAWAY
                                            : BALLOON_TRACE_END_STUCK;
    break;
  case CONT_END_LEFT: t->end = BALLOON_TRACE_END_LEFT; break;
  case CONT_END_EDGE: t->end = BALLOON_TRACE_END_EDGE; break;
  case CONT_END_STUCK: case CONT_END_NONE: t->end = BALLOON_TRACE_END_STUCK; break;
  }
  t->t_path = balloon_now();
  t->cost.path_seconds = t->t_path - t->t_start;
  int rc = take_rows(t);
  if (rc != BALLOON_OK) return rc;
  t->cost.rows_seconds = balloon_now() - t->t_path;
  if (t->watch && t->o.criticality) {
    const double t0 = balloon_now();
    rc = hopf_criticality(t);
    t->cost.criticality_seconds = balloon_now() - t0;
    if (rc != BALLOON_OK) return rc;
  }
  /* the first branch's last row (the tracer's own last point may lie past
   * the target, which the last row was corrected back onto) */
  const int k = t->bo.param;
  const cont_point *last = cont_branch_last(t->br);
  t->reached = last->u[k];
  t->reached_pe = last->u[t->at.pe];
  for (size_t i = t->rows.n; i-- > 0;)
    if (row_at(t, i)->pub.branch == 0) {
      t->reached = row_at(t, i)->u[k];
      break;
    }
  if (t->spec.axis == BALLOON_TRACE_DELTA0) t->reached = (t->reached - t->h) / t->reached;
  const cont_branch_stats bs = cont_branch_stats_of(t->br);
  t->cost.fold_seconds = bs.fold_seconds;
  t->cost.evaluations = cont_tracer_evals(cont_branch_tracer(t->br));
  balloon_solver *solvers[4] = {t->s, balloon_curve_solver(t->curve), t->sf,
                                t->fine ? balloon_curve_solver(t->fine) : NULL};
  for (int j = 0; j < 4; j++) {
    if (!solvers[j]) continue;
    long a, b;
    balloon_shooter_counts(balloon_solver_shooter(solvers[j]), &a, &b);
    t->cost.shots += a;
    t->cost.steps += b;
  }
  t->cost.stability_noise = t->watch ? balloon_stability_watch_noise(t->watch) : 0;
  t->cost.stability_splits = t->watch ? balloon_stability_watch_splits(t->watch) : 0;
  t->cost.stability_tangencies =
    t->watch ? balloon_stability_watch_tangencies(t->watch, &t->cost.stability_tangencies_unresolved) : 0;
  t->cost.path_rtol = t->path_rtol;
  t->cost.seconds = balloon_now() - t->t0;
  return BALLOON_OK;
}

static int to_end(balloon_trace *t);

int balloon_trace_start_run(balloon_trace *t)
{
  t->t0 = balloon_now();
  const double lost = t->cost.lost_path_rtol;
  t->cost = (balloon_trace_cost){.lost_path_rtol = lost};
  t->started = 0;
  const int rc = attempt_start(t);
  t->cost.start_seconds = balloon_now() - t->t0;
  return rc;
}

static int to_end(balloon_trace *t)
{
  int rc;
  while ((rc = balloon_trace_iterate(t)) == CONT_CONTINUE) {
  }
  return rc;
}

int balloon_trace_iterate(balloon_trace *t)
{
  if (!t->started) return BALLOON_EINVAL;
  if (t->end != BALLOON_TRACE_END_NONE) return BALLOON_OK;
  int rc = t->started == 1 ? cont_branch_iterate(t->br) : CONT_OK;
  if (rc == CONT_CONTINUE) return CONT_CONTINUE;
  if (rc == CONT_ENOMEM) return BALLOON_ENOMEM;
  rc = finish(t);
  if (rc == BALLOON_ENOCONV && t->refine) {
    /* A loose path must still follow the curve; where it did not, some
     * row cannot be corrected onto the tight curve (on a flat stretch it
     * can wander past a fold): the curve is traced again at rtol
     * throughout, and lost_path_rtol says so */
    const double t0 = t->t0;
    t->cost.lost_path_rtol = t->path_rtol;
    t->path_rtol = t->rtol;
    rc = balloon_trace_start_run(t);
    t->t0 = t0;
    if (rc == BALLOON_OK) rc = to_end(t);
  }
  return rc;
}

int balloon_trace_run(balloon_trace *t)
{
  const int rc = balloon_trace_start_run(t);
  return rc == BALLOON_OK ? to_end(t) : rc;
}

/* ---- what it found ---------------------------------------------------------- */

size_t balloon_trace_rows(const balloon_trace *t) { return t->rows.n; }
const balloon_trace_row *balloon_trace_row_at(const balloon_trace *t, size_t i)
{
  return i < t->rows.n ? &row_at(t, i)->pub : NULL;
}
size_t balloon_trace_unresolved_rows(const balloon_trace *t)
{
  size_t n = 0;
  for (size_t i = 0; i < t->rows.n; i++) n += row_at(t, i)->pub.stability.unresolved > 0;
  return n;
}
size_t balloon_trace_specials(const balloon_trace *t) { return t->specials.n; }
const balloon_trace_special *balloon_trace_special_at(const balloon_trace *t, size_t i)
{
  return i < t->specials.n ? (const balloon_trace_special *)t->specials.items + i : NULL;
}
size_t balloon_trace_dropped(const balloon_trace *t) { return t->dropped.n; }
const balloon_trace_special *balloon_trace_dropped_at(const balloon_trace *t, size_t i)
{
  return i < t->dropped.n ? (const balloon_trace_special *)t->dropped.items + i : NULL;
}
balloon_trace_end balloon_trace_end_of(const balloon_trace *t) { return t->end; }
double balloon_trace_reached(const balloon_trace *t) { return t->reached; }
double balloon_trace_reached_pe(const balloon_trace *t) { return t->reached_pe; }
double balloon_trace_last_residual(const balloon_trace *t)
{
  return t->br ? cont_branch_last(t->br)->residual : NAN;
}
size_t balloon_trace_failed_row(const balloon_trace *t, double *residual)
{
  if (residual) *residual = t->failed_residual;
  return t->failed_row;
}
balloon_trace_cost balloon_trace_cost_of(const balloon_trace *t) { return t->cost; }
const balloon_curve *balloon_trace_curve(const balloon_trace *t) { return t->curve; }
const balloon_trace_spec *balloon_trace_spec_of(const balloon_trace *t) { return &t->spec; }
const balloon_trace_opts *balloon_trace_opts_of(const balloon_trace *t) { return &t->o; }

const balloon_solver *balloon_trace_config(const balloon_trace *t) { return t->tmpl; }
const char *balloon_trace_param_name(const balloon_trace *t) { return t->param_name; }

/* ---- stable stretches ------------------------------------------------------------ */

/* the traced quantity's value among a row's or a special point's */
static double traced(const balloon_trace *t, double delta0, double l0, double pe, double q)
{
  switch (t->spec.axis) {
  case BALLOON_TRACE_DELTA0: return delta0;
  case BALLOON_TRACE_L0: return l0;
  case BALLOON_TRACE_PE: return pe;
  default: return q;
  }
}

/* the located stability change between rows i − 1 and i on the first
 * branch into (entering) or out of (leaving) the stable balloons, or NULL */
static const balloon_trace_special *change_at(const balloon_trace *t, size_t i, int entering)
{
  for (size_t k = 0; k < t->specials.n; k++) {
    const balloon_trace_special *sp = (const balloon_trace_special *)t->specials.items + k;
    if (sp->type != BALLOON_SPECIAL_STABILITY_CHANGE || !sp->located || sp->branch != 0) continue;
    if (sp->row != i && sp->row + 1 != i) continue;
    if (entering ? sp->unstable_after == 0 : sp->unstable_before == 0) return sp;
  }
  return NULL;
}

static int row_stable(const balloon_trace_row *r) { return r->branch == 0 && r->stability.stable; }

size_t balloon_trace_stable_intervals(const balloon_trace *t, balloon_stable_interval *out, size_t max)
{
  if (!t->o.stability) return 0;
  size_t n = 0, i = 0;
  const size_t rows = t->rows.n;
  while (i < rows) {
    if (!row_stable(&row_at(t, i)->pub)) {
      i++;
      continue;
    }
    size_t j = i;
    while (j + 1 < rows && row_stable(&row_at(t, j + 1)->pub)) j++;
    balloon_stable_interval v = {0};
    const balloon_trace_row *a = &row_at(t, i)->pub, *b = &row_at(t, j)->pub;
    const balloon_trace_special *enter = i > 0 ? change_at(t, i, 1) : NULL;
    const balloon_trace_special *leave = j + 1 < rows ? change_at(t, j + 1, 0) : NULL;
    v.from = enter ? traced(t, enter->delta0, enter->l0, enter->pe, enter->q) : traced(t, a->delta0, a->l0, a->pe, a->q);
    v.delta0_from = enter ? enter->delta0 : a->delta0;
    v.pe_from = enter ? enter->pe : a->pe;
    v.from_change = enter != NULL;
    v.to = leave ? traced(t, leave->delta0, leave->l0, leave->pe, leave->q) : traced(t, b->delta0, b->l0, b->pe, b->q);
    v.delta0_to = leave ? leave->delta0 : b->delta0;
    v.pe_to = leave ? leave->pe : b->pe;
    v.to_change = leave != NULL;
    v.rows = j - i + 1;
    if (out && n < max) out[n] = v;
    n++;
    i = j + 1;
  }
  return n;
}
