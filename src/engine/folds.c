/* folds.c — a fold followed in a second parameter (folds.h): the first
 * fold found, then natural continuation in q on the continuation layer's
 * fold continuation (cont/foldcont.h), the policy of `balloon folds`. */
#include "balloon/folds.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cont/branch.h>
#include <cont/foldcont.h>

#include "balloon/model.h"
#include "balloon/profile.h"
#include "balloon/status.h"
#include "balloon/trace.h"
#include "vec.h"

balloon_folds_spec balloon_folds_spec_default(balloon_fold_kind fold, balloon_param q, double from, double to)
{
  return (balloon_folds_spec){.fold = fold, .q = q, .from = from, .to = to, .start = BALLOON_FOLDS_FROM_STRAIGHT,
                              .start_delta0 = -0.7};
}

balloon_folds_opts balloon_folds_defaults(void) { return (balloon_folds_opts){.max_steps = 400}; }

struct balloon_folds {
  balloon_folds_spec spec;
  balloon_folds_opts o;
  balloon_solver *s;
  balloon_curve *curve;
  cont_tracer *tr;
  cont_located fold;        /* the first */
  int k;                    /* the fold's unknown: p_e or l0 */
  balloon_model started;    /* the model at q = from */
  vec rows;                 /* balloon_fold_row */
  balloon_fold_row first;
  balloon_folds_end end;
  balloon_folds_why why;
  balloon_shot start_shot;
  double reached;
  int quadrature;
  double rtol;
  char words[400];          /* balloon_folds_why_text's */
};

balloon_folds *balloon_folds_create(const balloon_solver *s, const balloon_folds_spec *spec,
                                    const balloon_folds_opts *opts, int *status, const char **why)
{
  int st_local;
  const char *why_local;
  if (!status) status = &st_local;
  if (!why) why = &why_local;
  *why = NULL;
  *status = BALLOON_EINVAL;
  const balloon_folds_opts o = opts ? *opts : balloon_folds_defaults();
  if (!s || !spec) {
    *why = s ? "spec" : "solver";
    return NULL;
  }
  if (balloon_param_range_check(spec->q, spec->from, spec->to, why) != BALLOON_OK) return NULL;
  if (spec->fold != BALLOON_FOLD_IN_PE && spec->fold != BALLOON_FOLD_IN_DELTA0) *why = "fold";
  else if (spec->start == BALLOON_FOLDS_FROM_STRAIGHT && !(spec->start_delta0 < 1.0)) *why = "start_delta0";
  else if (spec->start == BALLOON_FOLDS_FROM_PE && !(spec->start_pe > 0.0 && isfinite(spec->start_pe)))
    *why = "start_pe";
  else if (o.max_steps < 1) *why = "max_steps";
  if (*why) return NULL;
  balloon_folds *f = calloc(1, sizeof *f);
  if (!f || !(f->s = balloon_solver_clone(s))) {
    free(f);
    *status = BALLOON_ENOMEM;
    return NULL;
  }
  f->spec = *spec;
  f->o = o;
  f->end = BALLOON_FOLDS_END_NONE;
  f->rows.size = sizeof(balloon_fold_row);
  balloon_model *m = balloon_solver_model(f->s);
  if (balloon_model_continued(m, spec->q, spec->from, why) != BALLOON_OK) {
    balloon_folds_free(f);
    return NULL;
  }
  f->started = *m;
  f->rtol = balloon_solver_rtol(s);
  f->quadrature = strcmp(balloon_sens_method_kind(balloon_solver_method(s), m), "quadrature") == 0;
  f->curve = balloon_curve_create(f->s, BALLOON_NONE, BALLOON_FIX_L0, 0.0, NULL, NULL);
  if (!f->curve || cont_located_init(&f->fold, balloon_curve_problem(f->curve)) != CONT_OK) {
    balloon_folds_free(f);
    *status = BALLOON_ENOMEM;
    return NULL;
  }
  const balloon_curve_layout at = balloon_curve_layout_of(f->curve);
  f->k = spec->fold == BALLOON_FOLD_IN_PE ? at.pe : at.l0;
  const cont_tracer_opts to = balloon_curve_tracer_opts(f->curve, f->rtol);
  f->tr = cont_tracer_create(balloon_curve_problem(f->curve), &to);
  if (!f->tr) {
    balloon_folds_free(f);
    *status = BALLOON_ENOMEM;
    return NULL;
  }
  *status = BALLOON_OK;
  return f;
}

void balloon_folds_free(balloon_folds *f)
{
  if (!f) return;
  cont_located_free(&f->fold);
  cont_tracer_free(f->tr);
  balloon_curve_free(f->curve);
  balloon_solver_free(f->s);
  free(f->rows.items);
  free(f);
}

/* ---- the first fold --------------------------------------------------------- */

/* The straight-string search: the branch driver up in l0 from the start,
 * stopping at the first fold in u_k it locates, or where the branch runs
 * off to unbounded tension (λ_e > BALLOON_LAMBDA_RUNAWAY). */
typedef struct {
  const balloon_curve *curve;
  cont_located *fold;
  int found;
} first_search;

static int search_row(void *ctx, const cont_row *r)
{
  const first_search *fs = ctx;
  const balloon_curve_layout at = balloon_curve_layout_of(fs->curve);
  return r->index > 0 &&
         balloon_model_eyelet_stretch(balloon_curve_model(fs->curve), r->pt->u[at.pe]) > BALLOON_LAMBDA_RUNAWAY;
}

static int search_special(void *ctx, const cont_special *sp)
{
  first_search *fs = ctx;
  cont_located_copy(fs->fold, sp->loc);
  fs->found = 1;
  return 1;
}

/* a fold's row: its balloon and the located value's error */
static int fold_row(const balloon_folds *f, double q, const cont_located *loc, balloon_fold_row *out)
{
  const balloon_curve_layout at = balloon_curve_layout_of(f->curve);
  const balloon_model *m = balloon_curve_model(f->curve);
  balloon_profile prof;
  if (balloon_curve_profile(f->curve, loc->at.u, &prof) != BALLOON_OK) return BALLOON_EINTEGRATE;
  const double l0 = loc->at.u[at.l0];
  double spread = fabs(loc->lo.u[f->k] - loc->hi.u[f->k]), value = loc->at.u[f->k];
  if (f->spec.fold == BALLOON_FOLD_IN_DELTA0) {
    spread *= m->h / (l0 * l0);
    value = (l0 - m->h) / l0;
  }
  *out = (balloon_fold_row){q, (l0 - m->h) / l0, loc->at.u[at.pe], prof.lambda_e, l0, loc->at.u[at.alpha],
                            at.beta >= 0 ? loc->at.u[at.beta] : 0.0,
                            balloon_location_error(spread, f->rtol, value, f->quadrature)};
  return BALLOON_OK;
}

int balloon_folds_start_run(balloon_folds *f)
{
  const balloon_folds_spec *sp = &f->spec;
  balloon_curve *curve = f->curve;
  const balloon_model *m = balloon_curve_model(curve);
  const balloon_curve_layout at = balloon_curve_layout_of(curve);
  const int k = f->k;
  balloon_solution sol;
  memset(&sol, 0, sizeof sol);
  f->rows.n = 0;
  f->end = BALLOON_FOLDS_END_NO_START;
  f->why = BALLOON_FOLDS_NO_BALLOON;
  int st;
  double u[BALLOON_CURVE_MAX_N], dir[BALLOON_CURVE_MAX_N] = {0};
  if (sp->start != BALLOON_FOLDS_FROM_STRAIGHT) {
    /* at (or near) a fold in u_k, u_k is a poor thing to hold or to step
     * along: hold and step along the other of p_e and l0 */
    dir[k == at.l0 ? at.pe : at.l0] = 1.0;
    const balloon_fix hold = k == at.l0 ? BALLOON_FIX_PE : BALLOON_FIX_L0;
    if (sp->start == BALLOON_FOLDS_FROM_SHOT) {
      sol.shot = sp->shot;
      st = balloon_solver_newton(f->s, hold, &sol);
    } else {
      st = balloon_solve_pe_nearest(f->s, sp->start_pe, sp->has_delta0_guess, sp->delta0_guess, &sol);
    }
    f->start_shot = sol.shot;
    if (st != BALLOON_OK) return st;
    balloon_curve_pack(curve, &sol.shot, u);
    if (cont_fold_near(f->tr, u, dir, k, 60, &f->fold) != CONT_OK) {
      f->why = BALLOON_FOLDS_NO_FOLD_NEAR;
      return BALLOON_ENOTFOUND;
    }
  } else {
    dir[at.l0] = 1.0;
    st = balloon_solve_l0(f->s, balloon_l0_of_delta0(m, sp->start_delta0), &sol);
    f->start_shot = sol.shot;
    if (st != BALLOON_OK) return st;
    balloon_curve_pack(curve, &sol.shot, u);
    cont_branch_opts bo = cont_branch_defaults();
    bo.tracer = *cont_tracer_options(f->tr);
    bo.folds = cont_unknowns_none();
    cont_unknowns_add(&bo.folds, k);
    bo.fold_floor = 0.0;        /* any sign change of t_k */
    bo.branch_points = 0;
    bo.max_points = 4001;       /* 4000 steps */
    first_search fs = {curve, &f->fold, 0};
    const cont_observer obs = {search_row, search_special, &fs};
    cont_branch *br = cont_branch_create(cont_tracer_problem(f->tr), &bo, &obs);
    if (!br) return BALLOON_ENOMEM;
    if (cont_branch_start(br, u, dir) == CONT_OK) cont_branch_run(br);
    cont_branch_free(br);
    if (!fs.found) {
      f->why = BALLOON_FOLDS_NO_FOLD_ON_BRANCH;
      return BALLOON_ENOTFOUND;
    }
  }
  st = fold_row(f, sp->from, &f->fold, &f->first);
  if (st != BALLOON_OK) return st;
  f->end = BALLOON_FOLDS_END_NONE;
  return BALLOON_OK;
}

/* ---- the fold curve ------------------------------------------------------------ */

static void set_param(void *ctx, double value)
{
  balloon_folds *f = ctx;
  balloon_curve_set(f->curve, f->spec.q, value);
}

/* the fold found from the prediction is the one followed, not a jump to
 * another: within 0.5 in l0, and 20 % (+ 0.5) in p_e */
static int same_fold(void *ctx, const double *pred, const cont_located *fold)
{
  const balloon_folds *f = ctx;
  const balloon_curve_layout at = balloon_curve_layout_of(f->curve);
  return fabs(fold->at.u[at.l0] - pred[at.l0]) < 0.5 && fabs(fold->at.u[at.pe] - pred[at.pe]) < 0.2 * pred[at.pe] + 0.5;
}

static int keep_fold(void *ctx, double q, const cont_located *loc)
{
  balloon_folds *f = ctx;
  balloon_fold_row *r = vec_push(&f->rows);
  if (!r) return BALLOON_ENOMEM;
  const int st = fold_row(f, q, loc, r);
  if (st != BALLOON_OK) return st;
  f->rows.n++;
  return 0;
}

int balloon_folds_run(balloon_folds *f)
{
  int st = balloon_folds_start_run(f);
  if (st != BALLOON_OK) return st;
  cont_foldcont_opts fo = cont_foldcont_defaults();
  fo.k = f->k;
  fo.from = f->spec.from;
  fo.to = f->spec.to;
  fo.max_steps = f->o.max_steps;
  fo.set = set_param;
  fo.accept = same_fold;
  fo.fold = keep_fold;
  fo.ctx = f;
  f->reached = f->spec.from;
  const int fc = cont_foldcont_run(f->tr, &f->fold, &fo, &f->reached);
  switch (fc) {
  case CONT_OK: f->end = BALLOON_FOLDS_END_COMPLETE; return BALLOON_OK;
  case CONT_CONTINUE: f->end = BALLOON_FOLDS_END_STEPS; return BALLOON_OK;
  case CONT_ENOCONV: f->end = BALLOON_FOLDS_END_LOST; return BALLOON_OK;
  default: f->end = BALLOON_FOLDS_END_FAILED; return fc;
  }
}

size_t balloon_folds_rows(const balloon_folds *f) { return f->rows.n; }
const balloon_fold_row *balloon_folds_row_at(const balloon_folds *f, size_t i)
{
  return i < f->rows.n ? (const balloon_fold_row *)f->rows.items + i : NULL;
}
balloon_folds_end balloon_folds_end_of(const balloon_folds *f) { return f->end; }
balloon_folds_why balloon_folds_why_of(const balloon_folds *f) { return f->why; }
const balloon_shot *balloon_folds_start_shot(const balloon_folds *f) { return &f->start_shot; }
const balloon_fold_row *balloon_folds_first(const balloon_folds *f) { return &f->first; }
double balloon_folds_reached(const balloon_folds *f) { return f->reached; }
long balloon_folds_evaluations(const balloon_folds *f) { return cont_tracer_evals(f->tr); }
const balloon_model *balloon_folds_model(const balloon_folds *f) { return &f->started; }
const balloon_folds_spec *balloon_folds_spec_of(const balloon_folds *f) { return &f->spec; }

const char *balloon_folds_why_text(const balloon_folds *f, int st)
{
  char *w = ((balloon_folds *)f)->words;   /* (its words, made here) */
  const size_t len = sizeof f->words;
  const char *q = balloon_param_name(f->spec.q), *kind = f->spec.fold == BALLOON_FOLD_IN_PE ? "p_e" : "delta0";
  const balloon_shot *x = &f->start_shot;
  w[0] = '\0';
  if (f->end == BALLOON_FOLDS_END_NO_START && f->why == BALLOON_FOLDS_NO_BALLOON) {
    if (f->spec.start != BALLOON_FOLDS_FROM_STRAIGHT)
      snprintf(w, len, "no starting balloon at %s = %g: %s", q, f->spec.from, balloon_strerror(st));
    else
      snprintf(w, len, "no starting balloon at Δ0 = %g: %s; start from a fold a trace found instead, or from a "
               "tension", f->spec.start_delta0, balloon_strerror(st));
  } else if (f->end == BALLOON_FOLDS_END_NO_START && f->why == BALLOON_FOLDS_NO_FOLD_NEAR) {
    snprintf(w, len, "no fold in %s near the starting balloon (p_e = %.6g, Δ0 = %.6g) at %s = %g", kind, x->pe,
             balloon_delta0_of_l0(&f->started, x->l0), q, f->spec.from);
  } else if (f->end == BALLOON_FOLDS_END_NO_START) {
    snprintf(w, len, "no fold in %s on the branch from the straight string at %s = %g", kind, q, f->spec.from);
  } else if (f->end == BALLOON_FOLDS_END_STEPS) {
    snprintf(w, len, "incomplete: stopped after %ld steps at %s = %.6g, before %s = %.6g (run.json: complete false)",
             f->o.max_steps, q, f->reached, q, f->spec.to);
  } else if (f->end == BALLOON_FOLDS_END_LOST) {
    snprintf(w, len, "lost the fold at %s = %.6g (the fold curve may turn back in %s here)", q, f->reached, q);
  } else if (f->end == BALLOON_FOLDS_END_FAILED) {
    snprintf(w, len, "no profile of the fold at %s = %.6g: %s", q, f->reached, balloon_strerror(st));
  }
  return w;
}
