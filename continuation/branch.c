/* branch.c — the branch driver: steps, tests, rows, ends, switching (see branch.h). */
#define _POSIX_C_SOURCE 200809L
#include "cont/branch.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

struct cont_branch {
  const cont_problem *p;
  cont_branch_opts o;
  cont_observer obs;
  cont_tracer *tr;            /* the first branch's path */
  cont_tracer *trf;           /* the fine side's (tr when there is none) */
  cont_tracer *cur;           /* the branch being traced: tr, or a switched branch's */
  cont_point a, b, end;       /* a step's ends, and the point a target or an edge ends it at */
  cont_located loc;
  double *ek;                 /* e_param: rows keep u_param */
  double *us, *ds;            /* a switched branch's start and direction */
  double lo, hi;              /* [from, target] */
  double end_tol;             /* opts.end_tol, or its default for this start */
  /* where the trace is */
  int active;                 /* a branch is being stepped */
  int branch;                 /* its number */
  long points;                /* its rows */
  int stop;                   /* the observer asked it to end */
  cont_end first_end;
  cont_point last;            /* the first branch's tracer's last point */
  /* branch points of the first branch, and the next to switch at */
  cont_located *bps;
  int nbp, next_bp, next_side;
  cont_branch_stats stats;
};

static const char *const end_names[] = {"none", "target", "max-points", "stopped", "stuck", "left", "edge"};

const char *cont_end_name(cont_end end)
{
  return (unsigned)end < sizeof end_names / sizeof *end_names ? end_names[end] : "unknown";
}

cont_branch_opts cont_branch_defaults(void)
{
  cont_branch_opts o;
  memset(&o, 0, sizeof o);
  o.tracer = cont_tracer_defaults();
  o.fine_tracer = o.tracer;
  o.param = -1;
  o.target = NAN;
  o.from = NAN;
  o.edge = NAN;
  o.end_tol = 0.0;
  o.max_points = 2000;
  o.folds = o.tracer.folds;
  o.fold_floor = 1e-9;
  o.branch_points = 1;
  o.branch_tol = 1e-12;
  o.switch_branches = 0;
  o.max_branch_points = 16;
  o.switch_eps = 0.0;
  return o;
}

/* ---- options by name ----------------------------------------------------- */

typedef enum { T_DOUBLE, T_INT, T_LONG } opt_type;
typedef struct {
  const char *name;
  size_t offset;
  opt_type type;
  double lo, hi;              /* the value's closed range */
} opt_entry;

#define TR(f) offsetof(cont_branch_opts, tracer) + offsetof(cont_tracer_opts, f)
#define BR(f) offsetof(cont_branch_opts, f)
#define TINY 0x1p-1074
/* every option a name sets: name, where, type, closed range */
#define OPTIONS(X)                                                                                 \
  X("h0", TR(h0), T_DOUBLE, TINY, INFINITY) X("h_min", TR(h_min), T_DOUBLE, TINY, INFINITY)          \
  X("h_max", TR(h_max), T_DOUBLE, TINY, INFINITY) X("max_angle", TR(max_angle), T_DOUBLE, TINY, 3.2) \
  X("max_miss", TR(max_miss), T_DOUBLE, TINY, INFINITY)                                             \
  X("newton_target", TR(newton_target), T_INT, 1, 1000) X("newton_max", TR(newton_max), T_INT, 1, 1000) \
  X("ftol", TR(ftol), T_DOUBLE, TINY, INFINITY) X("accept", TR(accept), T_DOUBLE, TINY, INFINITY)    \
  X("quadratic", TR(quadratic), T_INT, 0, 1) X("fold_exact", TR(fold_exact), T_INT, 0, 1)            \
  X("param", BR(param), T_INT, -1, 2147483647.0) X("target", BR(target), T_DOUBLE, -INFINITY, INFINITY) \
  X("from", BR(from), T_DOUBLE, -INFINITY, INFINITY) X("edge", BR(edge), T_DOUBLE, -INFINITY, INFINITY) \
  X("end_tol", BR(end_tol), T_DOUBLE, 0, INFINITY) X("max_points", BR(max_points), T_LONG, 1, 1e15)  \
  X("fold_floor", BR(fold_floor), T_DOUBLE, 0, INFINITY) X("branch_points", BR(branch_points), T_INT, 0, 1) \
  X("branch_tol", BR(branch_tol), T_DOUBLE, TINY, 1) X("switch_branches", BR(switch_branches), T_INT, 0, 1) \
  X("max_branch_points", BR(max_branch_points), T_INT, 0, 1000000)                                  \
  X("switch_eps", BR(switch_eps), T_DOUBLE, 0, INFINITY)
#define ENTRY(name, offset, type, lo, hi) {name, offset, type, lo, hi},
#define NAME(name, offset, type, lo, hi) name,
static const opt_entry opt_table[] = {OPTIONS(ENTRY)};
static const char *const opt_names[] = {OPTIONS(NAME) NULL};
#undef ENTRY
#undef NAME
#undef TINY
#undef BR
#undef TR

int cont_branch_opts_set(cont_branch_opts *o, const char *name, double value)
{
  for (size_t i = 0; i < sizeof opt_table / sizeof *opt_table; i++) {
    const opt_entry *e = &opt_table[i];
    if (strcmp(e->name, name) != 0) continue;
    /* NaN is "none" for the doubles that may be absent */
    const int may_be_nan = e->offset == offsetof(cont_branch_opts, target)
                        || e->offset == offsetof(cont_branch_opts, from) || e->offset == offsetof(cont_branch_opts, edge);
    if (!(value >= e->lo && value <= e->hi) && !(may_be_nan && isnan(value))) return CONT_EINVAL;
    if (e->type != T_DOUBLE && value != floor(value)) return CONT_EINVAL;
    char *at = (char *)o + e->offset;
    switch (e->type) {
    case T_DOUBLE: *(double *)at = value; break;
    case T_INT: *(int *)at = (int)value; break;
    case T_LONG: *(long *)at = (long)value; break;
    }
    return CONT_OK;
  }
  return CONT_EINVAL;
}

const char *const *cont_branch_opts_names(void) { return opt_names; }

int cont_branch_check(const cont_branch_opts *o, const cont_problem *p, const char **why)
{
  const char *w = NULL;
  if (cont_tracer_check(&o->tracer, &w) != CONT_OK) {
  } else if (o->fine && cont_tracer_check(&o->fine_tracer, &w) != CONT_OK) {
  } else if (o->param < -1 || (p && o->param >= p->n)) {
    w = "param: not an unknown of the problem";
  } else if (o->param < 0 && !isnan(o->target)) {
    w = "target: needs a param";
  } else if (o->max_points < 1) {
    w = "max_points: must be >= 1";
  } else if (!(o->fold_floor >= 0.0) || !(o->end_tol >= 0.0) || !(o->switch_eps >= 0.0)) {
    w = "fold_floor, end_tol, switch_eps: must be >= 0";
  } else if (!(o->branch_tol > 0.0)) {
    w = "branch_tol: must be > 0";
  } else if (o->nevents < 0 || (o->nevents > 0 && !o->events)) {
    w = "events: nevents without events";
  } else if (o->fine && p && o->fine->n != p->n) {
    w = "fine: a problem of another size";
  } else if (o->folds.count > CONT_MAX_WATCH) {
    w = "folds: more unknowns than CONT_MAX_WATCH";
  } else if (o->max_branch_points < 0) {
    w = "max_branch_points: must be >= 0";
  } else {
    for (int i = 0; i < o->nevents; i++)
      if (o->events[i].k < 0 || (p && o->events[i].k >= p->n)) w = "events: not an unknown of the problem";
  }
  if (why) *why = w;
  return w ? CONT_EINVAL : CONT_OK;
}

/* ---- life cycle ----------------------------------------------------------- */

cont_branch *cont_branch_create(const cont_problem *p, const cont_branch_opts *o, const cont_observer *obs)
{
  cont_branch_opts opts = o ? *o : cont_branch_defaults();
  if (!p || cont_branch_check(&opts, p, NULL) != CONT_OK) return NULL;
  cont_branch *br = calloc(1, sizeof *br);
  if (!br) return NULL;
  br->p = p;
  br->o = opts;
  if (obs) br->obs = *obs;
  if (br->o.switch_eps == 0.0) br->o.switch_eps = br->o.tracer.h0;
  const size_t n = (size_t)p->n;
  br->tr = cont_tracer_create(p, &br->o.tracer);
  br->trf = br->o.fine ? cont_tracer_create(br->o.fine, &br->o.fine_tracer) : br->tr;
  br->ek = calloc(3 * n, sizeof(double));
  br->bps = calloc((size_t)br->o.max_branch_points + 1, sizeof *br->bps);
  if (!br->tr || !br->trf || !br->ek || !br->bps) goto fail;
  br->us = br->ek + n;
  br->ds = br->us + n;
  if (br->o.param >= 0) br->ek[br->o.param] = 1.0;
  if (cont_point_init(&br->a, p) || cont_point_init(&br->b, p) || cont_point_init(&br->end, p)
      || cont_point_init(&br->last, p) || cont_located_init(&br->loc, p))
    goto fail;
  for (int i = 0; i < br->o.max_branch_points; i++)
    if (cont_located_init(&br->bps[i], p)) goto fail;
  br->cur = br->tr;
  return br;
fail:
  cont_branch_free(br);
  return NULL;
}

void cont_branch_free(cont_branch *br)
{
  if (!br) return;
  if (br->cur && br->cur != br->tr) cont_tracer_free(br->cur);
  if (br->trf != br->tr) cont_tracer_free(br->trf);
  cont_tracer_free(br->tr);
  cont_point_free(&br->a);
  cont_point_free(&br->b);
  cont_point_free(&br->end);
  cont_point_free(&br->last);
  cont_located_free(&br->loc);
  if (br->bps)
    for (int i = 0; i < br->o.max_branch_points; i++) cont_located_free(&br->bps[i]);
  free(br->bps);
  free(br->ek);
  free(br);
}

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ---- rows ------------------------------------------------------------------ */

/* Hand a row to the observer (and, with a normal and a pool, to the pool):
 * the observer's wish to stop, or −1 without memory. */
static int row(cont_branch *br, const cont_point *pt, const cont_point *prev, const cont_problem *on,
               const double *normal, int last)
{
  long job = -1;
  if (br->o.pool && normal) {
    job = cont_pool_submit(br->o.pool, pt, normal);
    if (job < 0) return -1;
  }
  br->stats.rows++;
  cont_row r = {br->branch, br->points, pt, prev, on, job, last};
  br->points++;
  return br->obs.row ? br->obs.row(br->obs.ctx, &r) != 0 : 0;
}

static int special(cont_branch *br, cont_special_kind kind, int k, int event, const cont_located *loc)
{
  cont_special sp = {kind, k, event, br->branch, loc, cont_tracer_problem(br->trf)};
  return br->obs.special ? br->obs.special(br->obs.ctx, &sp) != 0 : 0;
}

/* A fold in u_k on the step a → b: on the path, then re-located from
 * there on the fine curve (a Newton step or two instead of the whole
 * search at the tight tolerance); the whole search on the fine curve if
 * that fails. */
static int locate_fold(cont_branch *br, const cont_point *a, const cont_point *b, int k, cont_located *loc)
{
  if (br->trf == br->cur) return cont_locate_fold(br->cur, a, b, k, loc);
  cont_located coarse;
  if (cont_located_init(&coarse, br->p) != CONT_OK) return CONT_ENOMEM;
  int rc = cont_locate_fold(br->cur, a, b, k, &coarse);
  if (rc == CONT_OK) rc = cont_fold_refine(br->trf, &coarse, k, loc);
  cont_located_free(&coarse);
  if (rc == CONT_OK) return CONT_OK;
  return cont_locate_fold(br->trf, a, b, k, loc);
}

static int crossed(double a, double b, double value) { return (a - value > 0.0) != (b - value > 0.0); }

/* The tests on one step a → b: folds, branch points, events and the
 * target.  Returns 1 when the target was reached (its point in br->end). */
static int tests_on_step(cont_branch *br, const cont_point *a, const cont_point *b)
{
  const int n = br->p->n;
  for (int k = 0; k < n; k++) {
    if (!cont_unknowns_has(&br->o.folds, k)) continue;
    if ((a->t[k] > 0.0) == (b->t[k] > 0.0)) continue;
    /* a "sign change" to or from round-off is no fold: where u_k stops
     * depending on the curve t_k is zero up to noise; a true fold has
     * |t_k| of order h·curvature at both ends */
    if (fabs(a->t[k]) < br->o.fold_floor || fabs(b->t[k]) < br->o.fold_floor) continue;
    const double started = now();
    const int located = locate_fold(br, a, b, k, &br->loc);
    br->stats.fold_seconds += now() - started;
    if (located != CONT_OK) continue;
    br->stop |= special(br, CONT_SPECIAL_FOLD, k, -1, &br->loc);
  }
  if (br->o.branch_points && (a->det > 0.0) != (b->det > 0.0)) {
    if (cont_locate(br->trf, a, b, cont_test_branch, NULL, br->o.branch_tol, &br->loc) == CONT_OK) {
      br->stop |= special(br, CONT_SPECIAL_BRANCH_POINT, -1, -1, &br->loc);
      if (br->branch == 0 && br->o.switch_branches && br->nbp < br->o.max_branch_points)
        cont_located_copy(&br->bps[br->nbp++], &br->loc);
    }
  }
  for (int e = 0; e < br->o.nevents; e++) {
    const cont_event_at *ev = &br->o.events[e];
    if (!crossed(a->u[ev->k], b->u[ev->k], ev->value)) continue;
    if (cont_locate_event(br->cur, a, b, ev->k, ev->value, &br->loc) == CONT_OK)
      br->stop |= special(br, CONT_SPECIAL_EVENT, ev->k, e, &br->loc);
  }
  const int k = br->o.param;
  if (k >= 0 && !isnan(br->o.target) && crossed(a->u[k], b->u[k], br->o.target)) {
    if (cont_locate_event(br->cur, a, b, k, br->o.target, &br->loc) == CONT_OK) cont_point_copy(&br->end, &br->loc.at);
    else cont_point_copy(&br->end, b);
    return 1;
  }
  return 0;
}

/* The last row, on the hyperplane u_param = value, by one correction on
 * the fine curve from the current point. */
static int finish_at(cont_branch *br, double value)
{
  const cont_point *c = cont_tracer_point(br->cur);
  if (cont_tracer_correct_at(br->trf, c->u, br->o.param, value, c->t, &br->end) != CONT_OK) return -1;
  return row(br, &br->end, NULL, cont_tracer_problem(br->trf), NULL, 1) < 0 ? -1 : 0;
}

/* End the branch being traced. */
static void end_branch(cont_branch *br, cont_end end)
{
  if (br->branch == 0) {
    br->first_end = end;
    cont_point_copy(&br->last, cont_tracer_point(br->tr));
    br->stats.evaluations = cont_tracer_evals(br->tr);
  }
  br->active = 0;
}

/* Begin a branch on br->cur, started already: its first row keeps
 * u_param (the start's correction held it), a switched branch's first
 * point lies across its own tangent. */
static int begin_branch(cont_branch *br, int branch)
{
  br->branch = branch;
  br->points = 0;
  br->stop = 0;
  br->active = 1;
  br->stats.branches++;
  const cont_point *first = cont_tracer_point(br->cur);
  const double *normal = branch == 0 && br->o.param >= 0 ? br->ek : first->t;
  const int wants = row(br, first, NULL, br->p, normal, 0);
  if (wants < 0) {
    end_branch(br, CONT_END_STUCK);
    return CONT_ENOMEM;
  }
  if (wants) end_branch(br, CONT_END_STOPPED);   /* the observer ends it at its first row */
  return CONT_OK;
}

int cont_branch_start(cont_branch *br, const double *u0, const double *direction)
{
  if (br->cur != br->tr) cont_tracer_free(br->cur);
  br->cur = br->tr;
  br->nbp = br->next_bp = 0;
  br->next_side = -1;
  br->first_end = CONT_END_NONE;
  memset(&br->stats, 0, sizeof br->stats);
  const int k = br->o.param;
  const double from = k >= 0 && isnan(br->o.from) ? u0[k] : br->o.from;
  br->lo = fmin(from, br->o.target);
  br->hi = fmax(from, br->o.target);
  br->end_tol = br->o.end_tol;
  if (k >= 0 && br->end_tol == 0.0 && !isnan(br->o.target)) br->end_tol = 1e-6 * fmax(1.0, fabs(br->o.target - from));
  int rc = cont_tracer_start(br->tr, u0, direction);
  br->branch = 0;
  if (rc != CONT_OK) {
    br->active = 0;
    br->first_end = CONT_END_STUCK;
    cont_point_copy(&br->last, cont_tracer_point(br->tr));
    return rc;
  }
  return begin_branch(br, 0);
}

/* The next switched branch, started: 1, or 0 when there is none left. */
static int next_switched(cont_branch *br)
{
  while (br->next_bp < br->nbp) {
    const int side = br->next_side;
    const cont_located *bp = &br->bps[br->next_bp];
    if (side > 0) {
      br->next_bp++;
      br->next_side = -1;
    } else {
      br->next_side = 1;
    }
    if (cont_switch(br->tr, bp, br->o.switch_eps, side, br->us, br->ds) != CONT_OK) continue;
    cont_tracer *t2 = cont_tracer_create(br->p, &br->o.tracer);
    if (!t2) continue;
    if (cont_tracer_start(t2, br->us, br->ds) != CONT_OK) {
      cont_tracer_free(t2);
      continue;
    }
    if (br->cur != br->tr) cont_tracer_free(br->cur);
    br->cur = t2;
    return begin_branch(br, br->stats.branches) == CONT_OK ? 1 : -1;
  }
  return 0;
}

int cont_branch_iterate(cont_branch *br)
{
  if (!br->active) {
    const int s = next_switched(br);
    if (s < 0) return CONT_ENOMEM;
    return s ? CONT_CONTINUE : CONT_OK;
  }
  const int k = br->o.param;
  if (br->points >= br->o.max_points) {
    end_branch(br, CONT_END_MAX_POINTS);
    return CONT_CONTINUE;
  }
  const int stepped = cont_tracer_step(br->cur);
  if (stepped == CONT_ENOMEM) return CONT_ENOMEM;
  if (stepped != CONT_OK) {
    /* a target on the edge of the parameter's domain cannot be stepped
     * across, and a branch that runs into the edge ends there: within a
     * hair of either, finish with one correction on the hyperplane
     * u_param = that value */
    const cont_point *c = cont_tracer_point(br->cur);
    cont_end end = CONT_END_STUCK;
    if (k >= 0 && fabs(c->u[k] - br->o.target) <= br->end_tol)
      end = finish_at(br, br->o.target) == 0 ? CONT_END_TARGET : CONT_END_STUCK;
    else if (k >= 0 && !isnan(br->o.edge) && fabs(c->u[k] - br->o.edge) <= br->end_tol)
      end = finish_at(br, br->o.edge) == 0 ? CONT_END_EDGE : CONT_END_STUCK;
    end_branch(br, end);
    return CONT_CONTINUE;
  }
  cont_point_copy(&br->a, cont_tracer_previous(br->cur));
  cont_point_copy(&br->b, cont_tracer_point(br->cur));
  const int done = tests_on_step(br, &br->a, &br->b);
  /* a row is refined at its own u_param (the end at u_param = target),
   * so that its other columns are what a solve at that u_param gives;
   * near a fold in u_param, where that hyperplane meets the curve at a
   * grazing angle, across the tangent instead */
  const cont_point *rowp = done ? &br->end : &br->b;
  const double *normal = k >= 0 && (done || fabs(rowp->t[k]) >= 0.1) ? br->ek : rowp->t;
  const int wants = row(br, rowp, &br->a, br->p, normal, done);
  if (wants < 0) return CONT_ENOMEM;
  if (done) end_branch(br, CONT_END_TARGET);
  else if (wants || br->stop) end_branch(br, CONT_END_STOPPED);
  else if (br->branch > 0 && k >= 0 && (br->b.u[k] < br->lo || br->b.u[k] > br->hi)) end_branch(br, CONT_END_LEFT);
  return CONT_CONTINUE;
}

int cont_branch_run(cont_branch *br)
{
  int rc;
  while ((rc = cont_branch_iterate(br)) == CONT_CONTINUE) {}
  return rc;
}

cont_end cont_branch_end(const cont_branch *br) { return br->first_end; }
const cont_point *cont_branch_last(const cont_branch *br) { return &br->last; }
cont_branch_stats cont_branch_stats_of(const cont_branch *br) { return br->stats; }
cont_tracer *cont_branch_tracer(const cont_branch *br) { return br->tr; }
