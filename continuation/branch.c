/* branch.c — the branch driver: steps, tests, rows, ends, switching (see branch.h). */
#define _POSIX_C_SOURCE 200809L
#include "cont/branch.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* A test the driver runs (branch.h): its own folds and branch points, or
 * one of the caller's, with ψ at the last row kept. */
typedef struct {
  const cont_test *t;
  cont_special_kind kind;     /* FOLD, BRANCH_POINT, or TEST */
  int index;                  /* TEST: its index in opts.tests */
  int at_row;                 /* on the step to the row (the caller's), or to the tracer's point */
  double *psi_a, *psi_b, *slope_a, *slope_b;   /* dim each, in store (swapped row by row) */
  double *store;
  int *from;
  int have_a;                 /* psi_a (and slope_a) are the last row's */
} driven;

struct cont_test_report {
  cont_branch *br;
  const driven *d;
};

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
  /* the tests run on every step: folds, branch points, the caller's */
  driven *tests;
  int ntests;
  cont_test fold_test, bp_test;
  int *fold_unknowns;         /* the fold test's component j: unknown fold_unknowns[j] */
};

static const char *const end_names[] = {"none", "target", "max-points", "stopped", "stuck", "left", "edge"};

const char *cont_end_name(cont_end end)
{
  return (unsigned)end < sizeof end_names / sizeof *end_names ? end_names[end] : "unknown";
}

cont_unknowns cont_folds_as_tracer(void)
{
  cont_unknowns s;
  memset(&s, 0, sizeof s);
  s.count = -2;
  return s;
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
  o.folds = cont_folds_as_tracer();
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
  } else if (o->ntests < 0 || (o->ntests > 0 && !o->tests)) {
    w = "tests: ntests without tests";
  } else {
    for (int i = 0; i < o->nevents; i++)
      if (o->events[i].k < 0 || (p && o->events[i].k >= p->n)) w = "events: not an unknown of the problem";
    for (int i = 0; i < o->ntests; i++) {
      const cont_test *t = &o->tests[i];
      if (t->dim < 0 || (t->dim > 0 && !t->eval) || (t->dim == 0 && !t->row))
        w = "tests: a test needs dim >= 1 with eval, or row";
      else if (!(t->floor >= 0.0) || !(t->tol >= 0.0))
        w = "tests: floor and tol must be >= 0";
    }
  }
  if (why) *why = w;
  return w ? CONT_EINVAL : CONT_OK;
}

static int tests_create(cont_branch *br);

/* ---- life cycle ----------------------------------------------------------- */

cont_branch *cont_branch_create(const cont_problem *p, const cont_branch_opts *o, const cont_observer *obs)
{
  cont_branch_opts opts = o ? *o : cont_branch_defaults();
  if (!p || cont_branch_check(&opts, p, NULL) != CONT_OK) return NULL;
  cont_branch *br = calloc(1, sizeof *br);
  if (!br) return NULL;
  br->p = p;
  if (opts.folds.count == -2) opts.folds = opts.tracer.folds;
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
  if (tests_create(br) != CONT_OK) goto fail;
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
  for (int i = 0; br->tests && i < br->ntests; i++) {
    free(br->tests[i].store);
    free(br->tests[i].from);
  }
  free(br->tests);
  free(br->fold_unknowns);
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

/* A special point located on tracer tr's problem, to the observer. */
static int special_on(cont_branch *br, const cont_tracer *tr, cont_special_kind kind, int k, int event,
                      const cont_located *loc)
{
  cont_special sp = {kind, k, event, br->branch, loc, cont_tracer_problem(tr)};
  return br->obs.special ? br->obs.special(br->obs.ctx, &sp) != 0 : 0;
}

/* folds, branch points and tests are located on the fine side's tracer */
static int special(cont_branch *br, cont_special_kind kind, int k, int event, const cont_located *loc)
{
  return special_on(br, br->trf, kind, k, event, loc);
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

/* ---- the tests ------------------------------------------------------------- */

/* the driver's own: a fold in u_k where t_k changes sign, a simple
 * branch point where det [J; tᵀ] does */
static int fold_eval(void *ctx, const cont_point *pt, double *psi)
{
  const cont_branch *br = ctx;
  for (int j = 0; j < br->fold_test.dim; j++) psi[j] = pt->t[br->fold_unknowns[j]];
  return 0;
}

static int fold_locate(void *ctx, cont_tracer *tr, const cont_point *a, const cont_point *b, int j, double psi_a,
                       double psi_b, cont_located *out)
{
  (void)tr;
  (void)psi_a;
  (void)psi_b;
  cont_branch *br = ctx;
  const double started = now();
  const int located = locate_fold(br, a, b, br->fold_unknowns[j], out);
  br->stats.fold_seconds += now() - started;
  return located;
}

static int bp_eval(void *ctx, const cont_point *pt, double *psi)
{
  (void)ctx;
  psi[0] = pt->det;
  return 0;
}

static int bp_locate(void *ctx, cont_tracer *tr, const cont_point *a, const cont_point *b, int j, double psi_a,
                     double psi_b, cont_located *out)
{
  (void)j;
  (void)psi_a;
  (void)psi_b;
  const cont_branch *br = ctx;
  return cont_locate(tr, a, b, cont_test_branch, NULL, br->o.branch_tol, out);
}

static int add_test(cont_branch *br, const cont_test *t, cont_special_kind kind, int index, int at_row)
{
  driven *d = &br->tests[br->ntests++];
  *d = (driven){.t = t, .kind = kind, .index = index, .at_row = at_row};
  const size_t dim = t->dim > 0 ? (size_t)t->dim : 0;
  d->psi_a = d->store = calloc(4 * dim + 1, sizeof(double));
  d->from = calloc(dim + 1, sizeof(int));
  if (!d->store || !d->from) return CONT_ENOMEM;
  d->psi_b = d->psi_a + dim;
  d->slope_a = d->psi_b + dim;
  d->slope_b = d->slope_a + dim;
  return CONT_OK;
}

/* the driver's own tests first (folds, then branch points), the caller's after */
static int tests_create(cont_branch *br)
{
  const int n = br->p->n;
  br->tests = calloc((size_t)br->o.ntests + 2, sizeof *br->tests);
  br->fold_unknowns = calloc((size_t)n + 1, sizeof(int));
  if (!br->tests || !br->fold_unknowns) return CONT_ENOMEM;
  int dim = 0;
  for (int k = 0; k < n; k++)
    if (cont_unknowns_has(&br->o.folds, k)) br->fold_unknowns[dim++] = k;
  br->fold_test = (cont_test){.dim = dim, .eval = fold_eval, .locate = fold_locate, .floor = br->o.fold_floor,
                              .ctx = br};
  br->bp_test = (cont_test){.dim = 1, .eval = bp_eval, .locate = bp_locate, .ctx = br};
  int rc = dim ? add_test(br, &br->fold_test, CONT_SPECIAL_FOLD, -1, 0) : CONT_OK;
  if (rc == CONT_OK && br->o.branch_points) rc = add_test(br, &br->bp_test, CONT_SPECIAL_BRANCH_POINT, -1, 0);
  for (int i = 0; rc == CONT_OK && i < br->o.ntests; i++) rc = add_test(br, &br->o.tests[i], CONT_SPECIAL_TEST, i, 1);
  return rc;
}

/* a special point a test located: to the observer (a branch point also
 * kept to switch at) */
static void found(cont_branch *br, const driven *d, int j, const cont_located *loc)
{
  if (d->kind == CONT_SPECIAL_FOLD) {
    br->stop |= special(br, CONT_SPECIAL_FOLD, br->fold_unknowns[j], -1, loc);
  } else if (d->kind == CONT_SPECIAL_BRANCH_POINT) {
    br->stop |= special(br, CONT_SPECIAL_BRANCH_POINT, -1, -1, loc);
    if (br->branch == 0 && br->o.switch_branches && br->nbp < br->o.max_branch_points)
      cont_located_copy(&br->bps[br->nbp++], loc);
  } else {
    br->stop |= special(br, CONT_SPECIAL_TEST, j, d->index, loc);
  }
}

int cont_test_found(cont_test_report *rep, int component, const cont_located *loc)
{
  const int before = rep->br->stop;
  rep->br->stop = 0;
  found(rep->br, rep->d, component, loc);
  const int wants = rep->br->stop;
  rep->br->stop |= before;
  return wants;
}

void cont_test_limit_step(cont_test_report *rep, double h) { cont_tracer_limit_step(rep->br->cur, h); }

/* Brent's ψ: component j of a test at a point between two rows */
typedef struct {
  const driven *d;
  int j;
  double *scratch;
  int failed;
} component_at;

static double psi_component(const cont_point *pt, void *ctx)
{
  component_at *c = ctx;
  if (c->d->t->eval(c->d->t->ctx, pt, c->scratch) != 0) {
    c->failed = 1;
    return NAN;
  }
  return c->scratch[c->j];
}

static int locate_component(cont_branch *br, const driven *d, const cont_point *a, const cont_point *b, int j,
                            double pa, double pb, cont_located *out)
{
  const cont_test *t = d->t;
  if (t->locate) return t->locate(t->ctx, br->trf, a, b, j, pa, pb, out);
  double *scratch = calloc((size_t)t->dim, sizeof(double));
  if (!scratch) return CONT_ENOMEM;
  component_at c = {d, j, scratch, 0};
  int rc = cont_locate_from(br->trf, a, b, pa, pb, psi_component, &c, t->tol > 0.0 ? t->tol : 1e-12, out);
  free(scratch);
  return c.failed && rc == CONT_OK ? CONT_EFUNC : rc;
}

/* Two zeros of ψ_j between a and b, of the same sign at both: where its
 * cubic Hermite interpolant in the chord parameter (slopes times the
 * step's length) turns past zero, the curve's point there, and each half
 * located when ψ_j there has the other sign.  The number found. */
static int zero_pair(cont_branch *br, const driven *d, const cont_point *a, const cont_point *b, int j)
{
  const double pa = d->psi_a[j], pb = d->psi_b[j], len = b->h;
  const double ma = d->slope_a[j] * len, mb = d->slope_b[j] * len;
  /* p(σ) = h00 pa + h10 ma + h01 pb + h11 mb; p'(σ) = A σ² + B σ + C */
  const double A = 6.0 * pa + 3.0 * ma - 6.0 * pb + 3.0 * mb, B = -6.0 * pa - 4.0 * ma + 6.0 * pb - 2.0 * mb, C = ma;
  double roots[2];
  int nr = 0;
  if (fabs(A) < 1e-300) {
    if (fabs(B) > 0.0) roots[nr++] = -C / B;
  } else {
    const double disc = B * B - 4.0 * A * C;
    if (disc >= 0.0) {
      const double q = -0.5 * (B + copysign(sqrt(disc), B));
      roots[nr++] = q / A;
      if (q != 0.0) roots[nr++] = C / q;
    }
  }
  double best = NAN, value = 0.0;
  for (int r = 0; r < nr; r++) {
    const double x = roots[r];
    if (!(x > 0.0 && x < 1.0)) continue;
    const double x2 = x * x, x3 = x2 * x;
    const double p = (2 * x3 - 3 * x2 + 1) * pa + (x3 - 2 * x2 + x) * ma + (-2 * x3 + 3 * x2) * pb + (x3 - x2) * mb;
    if ((p > 0.0) != (pa > 0.0) && fabs(p) > value) {
      best = x;
      value = fabs(p);
    }
  }
  if (isnan(best)) return 0;
  const cont_problem *p = cont_tracer_problem(br->trf);
  cont_chord ch;
  cont_point m = {0};
  double *psi_m = calloc((size_t)d->t->dim, sizeof(double));
  int found_n = 0;
  if (psi_m && cont_point_init(&m, p) == CONT_OK && cont_chord_init(&ch, br->trf, a, b) == CONT_OK) {
    if (cont_chord_point(&ch, best, &m) == CONT_OK && d->t->eval(d->t->ctx, &m, psi_m) == 0 &&
        (psi_m[j] > 0.0) != (pa > 0.0)) {
      for (int half = 0; half < 2; half++) {
        const cont_point *lo = half ? &m : a, *hi = half ? b : &m;
        const double plo = half ? psi_m[j] : pa, phi = half ? pb : psi_m[j];
        if (locate_component(br, d, lo, hi, j, plo, phi, &br->loc) == CONT_OK) {
          found(br, d, j, &br->loc);
          found_n++;
        }
      }
    }
    cont_chord_free(&ch);
  }
  cont_point_free(&m);
  free(psi_m);
  return found_n;
}

/* One test on the step a → b (b the new row, or the tracer's point):
 * ψ at b, every sign change of a component located; the caller's row().
 * CONT_OK, or a callback's failure. */
static int run_test(cont_branch *br, driven *d, const cont_point *a, const cont_point *b)
{
  const cont_test *t = d->t;
  if (t->dim > 0) {
    if (!d->have_a || !d->at_row) {
      if (t->eval(t->ctx, a, d->psi_a) != 0 || (t->slope && t->slope(t->ctx, a, d->slope_a) != 0)) return CONT_EFUNC;
    }
    if (t->eval(t->ctx, b, d->psi_b) != 0 || (t->slope && t->slope(t->ctx, b, d->slope_b) != 0)) return CONT_EFUNC;
    for (int j = 0; j < t->dim; j++) d->from[j] = j;
    if (t->match && t->match(t->ctx, d->from) != 0) return CONT_EFUNC;
    for (int j = 0; j < t->dim; j++) {
      const int i = d->from[j];
      if (i < 0 || i >= t->dim) continue;
      const double pa = d->psi_a[i], pb = d->psi_b[j];
      if ((pa > 0.0) == (pb > 0.0)) {
        if (t->slope && i == j) zero_pair(br, d, a, b, j);
        continue;
      }
      /* a "sign change" to or from round-off is no zero (folds: where
       * u_k stops depending on the curve t_k is zero up to noise; a true
       * fold has |t_k| of order h·curvature at both ends) */
      if (fabs(pa) < t->floor || fabs(pb) < t->floor) continue;
      if (locate_component(br, d, a, b, j, pa, pb, &br->loc) == CONT_OK) found(br, d, j, &br->loc);
    }
  }
  if (t->row) {
    cont_test_report rep = {br, d};
    if (t->row(t->ctx, br->trf, a, b, &rep) != 0) return CONT_EFUNC;
  }
  return CONT_OK;
}

/* ψ of the caller's tests at a row with no step before it (a branch's
 * first, or its last on the target after a failed step), and their
 * row() with prev NULL */
static int tests_at_row(cont_branch *br, const cont_point *pt)
{
  for (int i = 0; i < br->ntests; i++) {
    driven *d = &br->tests[i];
    if (!d->at_row) continue;
    const cont_test *t = d->t;
    d->have_a = 0;
    if (t->dim > 0) {
      if (t->eval(t->ctx, pt, d->psi_a) != 0 || (t->slope && t->slope(t->ctx, pt, d->slope_a) != 0)) return CONT_EFUNC;
      d->have_a = 1;
    }
    if (t->row) {
      cont_test_report rep = {br, d};
      if (t->row(t->ctx, br->trf, NULL, pt, &rep) != 0) return CONT_EFUNC;
    }
  }
  return CONT_OK;
}

/* after a test's step: b's ψ becomes the last row's */
static void tests_advance(cont_branch *br)
{
  for (int i = 0; i < br->ntests; i++) {
    driven *d = &br->tests[i];
    if (!d->at_row || d->t->dim <= 0) continue;
    double *t = d->psi_a;
    d->psi_a = d->psi_b;
    d->psi_b = t;
    t = d->slope_a;
    d->slope_a = d->slope_b;
    d->slope_b = t;
    d->have_a = 1;
  }
}

/* The tests on one step a → b: folds, branch points, events, the target,
 * then the caller's tests on the step to the row.  1 when the target was
 * reached (its point in br->end), 0, or −1 when a test failed. */
static int tests_on_step(cont_branch *br, const cont_point *a, const cont_point *b)
{
  for (int i = 0; i < br->ntests; i++)
    if (!br->tests[i].at_row) run_test(br, &br->tests[i], a, b);
  for (int e = 0; e < br->o.nevents; e++) {
    const cont_event_at *ev = &br->o.events[e];
    if (!crossed(a->u[ev->k], b->u[ev->k], ev->value)) continue;
    if (cont_locate_event(br->cur, a, b, ev->k, ev->value, &br->loc) == CONT_OK)
      br->stop |= special_on(br, br->cur, CONT_SPECIAL_EVENT, ev->k, e, &br->loc);   /* located on the path */
  }
  const int k = br->o.param;
  int done = 0;
  if (k >= 0 && !isnan(br->o.target) && crossed(a->u[k], b->u[k], br->o.target)) {
    if (cont_locate_event(br->cur, a, b, k, br->o.target, &br->loc) == CONT_OK) cont_point_copy(&br->end, &br->loc.at);
    else cont_point_copy(&br->end, b);
    done = 1;
  }
  const cont_point *rowp = done ? &br->end : b;
  for (int i = 0; i < br->ntests; i++)
    if (br->tests[i].at_row && run_test(br, &br->tests[i], a, rowp) != CONT_OK) return -1;
  tests_advance(br);
  return done;
}

/* The last row, on the hyperplane u_param = value, by one correction on
 * the fine curve from the current point. */
static int finish_at(cont_branch *br, double value)
{
  const cont_point *c = cont_tracer_point(br->cur);
  if (cont_tracer_correct_at(br->trf, c->u, br->o.param, value, c->t, &br->end) != CONT_OK) return -1;
  if (tests_at_row(br, &br->end) != CONT_OK) return -1;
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
  if (tests_at_row(br, first) != CONT_OK) {
    end_branch(br, CONT_END_STUCK);
    return CONT_OK;
  }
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
  if (done < 0) {
    end_branch(br, CONT_END_STUCK);
    return CONT_CONTINUE;
  }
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
