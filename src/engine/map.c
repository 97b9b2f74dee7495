/* map.c — every fold and Hopf point of a seed curve followed in a second
 * parameter (see map.h). */
#include "balloon/map.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "balloon/boundary.h"
#include "balloon/folds.h"
#include "balloon/status.h"
#include "cores.h"
#include "each.h"
#include "clock.h"
#include "vec.h"

balloon_map_spec balloon_map_spec_default(balloon_param q, double from, double to)
{
  return (balloon_map_spec){q, from, to, from, -0.8, 0.45};
}

balloon_map_opts balloon_map_defaults(void)
{
  return (balloon_map_opts){.max_steps = 400, .max_step = 0.1, .samples = 5};
}

const char *balloon_map_kind_name(balloon_map_kind kind)
{
  static const char *const names[] = {"fold-pe", "fold-delta0", "hopf", "krein"};
  return names[kind];
}

/* one curve's work and what it found */
typedef struct {
  balloon_map_curve pub;
  const balloon_trace_special *sp;
  balloon_map_row *rows;
  size_t n;
  int skipped;              /* the same curve as another's (a Hopf boundary's return) */
  balloon_map_point *gh;    /* a Hopf boundary's generalised Hopf points (curve indices set later) */
  size_t ngh;
} job;

struct balloon_map {
  balloon_map_spec spec;
  balloon_map_opts o;
  balloon_solver *s;        /* the model at q = from */
  balloon_trace *seed;
  job *jobs;
  size_t njobs;
  balloon_map_curve *curves;
  size_t ncurves;
  balloon_map_row *rows;
  size_t nrows;
  vec points;               /* balloon_map_point */
  balloon_map_sample *samples;
  vec *sample_labels;       /* per sample: balloon_map_label */
  vec labels;               /* all of them, in the samples' order */
  double seconds;
};


balloon_map *balloon_map_create(const balloon_solver *s, const balloon_map_spec *spec, const balloon_map_opts *opts,
                                int *status, const char **why)
{
  int st_local;
  const char *why_local;
  if (!status) status = &st_local;
  if (!why) why = &why_local;
  *why = NULL;
  *status = BALLOON_EINVAL;
  const balloon_map_opts o = opts ? *opts : balloon_map_defaults();
  if (!s || !spec) {
    *why = s ? "spec" : "solver";
    return NULL;
  }
  if (balloon_param_range_check(spec->q, spec->from, spec->to, why) != BALLOON_OK) return NULL;
  if (!((spec->seed - spec->from) * (spec->seed - spec->to) <= 0.0)) *why = "seed (inside from, to)";
  else if (!(spec->delta0_from < 1.0 && spec->delta0_to < 1.0) || spec->delta0_from == spec->delta0_to)
    *why = "delta0_from, delta0_to";
  else if (o.max_steps < 1) *why = "max_steps";
  else if (!(o.max_step >= 1e-4 && o.max_step <= 1.0)) *why = "max_step (1e-4 to 1)";
  else if (o.threads < 0 || o.threads > 64) *why = "threads";
  else if (o.samples < 0 || o.samples > 64) *why = "samples (0 to 64)";
  if (*why) return NULL;
  balloon_map *m = calloc(1, sizeof *m);
  if (!m || !(m->s = balloon_solver_clone(s))) {
    free(m);
    *status = BALLOON_ENOMEM;
    return NULL;
  }
  m->spec = *spec;
  m->o = o;
  m->o.threads = balloon_threads_or_cores(m->o.threads);
  m->points.size = sizeof(balloon_map_point);
  m->labels.size = sizeof(balloon_map_label);
  if (balloon_model_continued(balloon_solver_model(m->s), spec->q, spec->seed, why) != BALLOON_OK) {
    balloon_map_free(m);
    return NULL;
  }
  *status = BALLOON_OK;
  return m;
}

void balloon_map_free(balloon_map *m)
{
  if (!m) return;
  for (size_t j = 0; j < m->njobs; j++) {
    free(m->jobs[j].rows);
    free(m->jobs[j].gh);
  }
  free(m->jobs);
  free(m->curves);
  free(m->rows);
  free(m->points.items);
  free(m->labels.items);
  for (int k = 0; m->sample_labels && k < m->o.samples; k++) free(m->sample_labels[k].items);
  free(m->sample_labels);
  free(m->samples);
  balloon_trace_free(m->seed);
  balloon_solver_free(m->s);
  free(m);
}

/* the special point's balloon */
static balloon_shot shot_of(const balloon_trace_special *sp) { return (balloon_shot){sp->pe, sp->alpha, sp->beta, sp->l0}; }

/* a fold followed: its rows into j */
static void follow_fold(const balloon_map *m, job *j)
{
  const int in_pe = strcmp(j->sp->parameter, "pe") == 0;
  balloon_folds_spec fs = balloon_folds_spec_default(in_pe ? BALLOON_FOLD_IN_PE : BALLOON_FOLD_IN_DELTA0, m->spec.q,
                                                     m->spec.seed, j->pub.to);
  fs.start = BALLOON_FOLDS_FROM_SHOT;
  fs.shot = shot_of(j->sp);
  balloon_folds_opts fo = balloon_folds_defaults();
  fo.max_steps = m->o.max_steps;
  int st;
  balloon_folds *f = balloon_folds_create(m->s, &fs, &fo, &st, NULL);   /* (each object its own clone of m->s) */
  if (!f) {
    j->pub.end = BALLOON_FOLDS_END_FAILED;
    return;
  }
  st = balloon_folds_run(f);
  j->pub.end = balloon_folds_end_of(f);
  snprintf(j->pub.why, sizeof j->pub.why, "%s", balloon_folds_why_text(f, st));
  const size_t n = balloon_folds_rows(f);
  if (n && (j->rows = malloc(n * sizeof *j->rows)))
    for (size_t i = 0; i < n; i++) {
      const balloon_fold_row *r = balloon_folds_row_at(f, i);
      j->rows[j->n++] = (balloon_map_row){0, r->q, r->delta0, r->pe, 0.0, r->error};
    }
  balloon_folds_free(f);
}

/* a Hopf point or Krein collision followed: its rows into j */
static void follow_boundary(const balloon_map *m, job *j)
{
  const balloon_boundary_spec bs = {m->spec.q, m->spec.seed, j->pub.to, shot_of(j->sp), j->sp->frequency,
                                    j->pub.kind == BALLOON_MAP_KREIN};
  balloon_boundary_opts bo = balloon_boundary_defaults();
  bo.max_steps = m->o.max_steps;
  bo.max_step = m->o.max_step;
  bo.criticality = j->pub.kind == BALLOON_MAP_HOPF;   /* its generalised Hopf points, located */
  bo.others = 0;        /* (the map finds its other codimension-two points where the curves cross) */
  int st;
  balloon_boundary *b = balloon_boundary_create(m->s, &bs, &bo, &st, NULL);
  if (!b) {
    j->pub.end = BALLOON_BOUNDARY_END_FAILED;
    return;
  }
  balloon_boundary_run(b);
  j->pub.end = balloon_boundary_end_of(b);
  snprintf(j->pub.why, sizeof j->pub.why, "%s", balloon_boundary_why(b));
  const size_t n = balloon_boundary_rows(b);
  if (n && (j->rows = malloc(n * sizeof *j->rows)))
    for (size_t i = 0; i < n; i++) {
      const balloon_boundary_row *r = balloon_boundary_row_at(b, i);
      j->rows[j->n++] = (balloon_map_row){0, r->q, r->delta0, r->pe, r->omega, r->error};
    }
  const size_t np = balloon_boundary_points(b);
  if (np && (j->gh = malloc(np * sizeof *j->gh)))
    for (size_t i = 0; i < np; i++) {
      const balloon_boundary_point *g = balloon_boundary_point_at(b, i);
      if (g->kind == BALLOON_BOUNDARY_GENERALISED_HOPF)
        j->gh[j->ngh++] = (balloon_map_point){BALLOON_MAP_GENERALISED_HOPF, 0, 0, g->q, g->delta0, g->pe, g->omega,
                                              0.0, g->resolution, g->located};
    }
  balloon_boundary_free(b);
}

/* the seed's p_e–Δ0 curve over its Δ0 range, from its first end (the seed and the samples) */
static balloon_trace_spec seed_range(const balloon_map *m)
{
  balloon_trace_spec ts = {0};
  ts.axis = BALLOON_TRACE_DELTA0;
  ts.from = m->spec.delta0_from;
  ts.to = m->spec.delta0_to;
  ts.start = BALLOON_START_AT_FROM;
  return ts;
}

/* ---- the regions' labels, from sample curves ---------------------------------------- */

/* each row's sheet: 0 from the first row, one more at each turn of Δ0 (a fold in Δ0) */
static int *sheets_of(const balloon_trace *t, size_t n)
{
  int *sheet = malloc(sizeof(int) * (n ? n : 1)), dir = 0;
  for (size_t i = 0; sheet && i < n; i++) {
    const double d = i ? balloon_trace_row_at(t, i)->delta0 - balloon_trace_row_at(t, i - 1)->delta0 : 0.0;
    const int now = d > 0.0 ? 1 : d < 0.0 ? -1 : 0;
    sheet[i] = i ? sheet[i - 1] + (dir && now && now != dir) : 0;
    if (now) dir = now;
  }
  return sheet;
}

/* the stretch of rows a..b (of one sheet and count), checked at its middle row */
static int add_label(const balloon_trace *t, balloon_solver *s, size_t sample, double q, int sheet, size_t a, size_t b,
                     vec *out)
{
  const balloon_trace_row *r = balloon_trace_row_at(t, (a + b) / 2);
  balloon_map_label *l = vec_push(out);
  if (!l) return BALLOON_ENOMEM;
  *l = (balloon_map_label){sample, q, sheet, balloon_trace_row_at(t, a)->delta0, balloon_trace_row_at(t, b)->delta0,
                           b - a + 1, balloon_trace_row_at(t, a)->stability.unstable, r->delta0, r->pe, -1, 0};
  const int modes = balloon_trace_opts_of(t)->stability_modes;
  balloon_mode *md = malloc(sizeof *md * (size_t)modes);
  const balloon_stability_opts o = balloon_stability_resolved();
  balloon_spectrum_info in;
  const balloon_shot shot = {r->pe, r->alpha, r->beta, r->l0};
  if (md && balloon_spectrum(s, &shot, &o, md, modes, &in) == BALLOON_OK) {
    l->check_unstable = in.unstable;
    l->check_resolved = in.unresolved == 0;
    balloon_modes_free(md, in.count);
  }
  free(md);
  out->n++;
  return BALLOON_OK;
}

/* the stretches of one sheet and one count of resolved rows (the first branch's) */
static int label_stretches(const balloon_trace *t, balloon_solver *s, size_t sample, double q, vec *out)
{
  size_t n = 0;
  while (n < balloon_trace_rows(t) && balloon_trace_row_at(t, n)->branch == 0) n++;
  int *sheet = sheets_of(t, n);
  if (!sheet) return BALLOON_ENOMEM;
  int rc = BALLOON_OK;
  size_t a = 0;
  for (size_t i = 0; rc == BALLOON_OK && i <= n; i++) {
    const balloon_row_stability *st = i < n ? &balloon_trace_row_at(t, i)->stability : NULL;
    const int ok = st && st->unstable >= 0 && st->unresolved == 0;
    const balloon_row_stability *sa = a < n ? &balloon_trace_row_at(t, a)->stability : NULL;
    const int same = ok && a < i && sheet[i] == sheet[a] && st->unstable == sa->unstable;
    if (same) continue;
    if (a < i && sa && sa->unstable >= 0 && sa->unresolved == 0) rc = add_label(t, s, sample, q, sheet[a], a, i - 1, out);
    a = i;
  }
  free(sheet);
  return rc;
}

/* sample k: the seed's curve at its q, traced with stability, labelled */
static void trace_sample(const balloon_map *m, int k)
{
  balloon_map_sample *info = &m->samples[k];
  info->q = m->spec.from + (k + 0.5) / m->o.samples * (m->spec.to - m->spec.from);
  balloon_solver *s = balloon_solver_clone(m->s);
  info->status = s ? BALLOON_OK : BALLOON_ENOMEM;
  if (!s) return;
  *balloon_param_slot(balloon_solver_model(s), m->spec.q) = info->q;
  const balloon_trace_spec ts = seed_range(m);
  balloon_trace_opts to = balloon_trace_defaults();
  to.stability = 1;
  to.criticality = 0;
  to.threads = 1;   /* (the samples and curves share the map's threads) */
  const char *why;
  balloon_trace *t = balloon_trace_create(s, &ts, &to, NULL, &info->status, &why);
  if (t && (info->status = balloon_trace_run(t)) == BALLOON_OK) {
    info->end = balloon_trace_end_of(t);
    info->rows = balloon_trace_rows(t);
    info->status = label_stretches(t, s, (size_t)k, info->q, &m->sample_labels[k]);
    info->labels = m->sample_labels[k].n;
  }
  balloon_trace_free(t);
  balloon_solver_free(s);
}

/* work item k: the samples first (each is a whole trace), then the curves */
static void work_on(void *ctx, int k)
{
  balloon_map *m = ctx;
  if (k < m->o.samples) {
    trace_sample(m, k);
    return;
  }
  job *j = &m->jobs[k - m->o.samples];
  if (balloon_map_boundary(j->pub.kind)) follow_boundary(m, j);
  else follow_fold(m, j);
}

/* A Hopf boundary that returned to q = seed at another Hopf point of the
 * seed (within 1e-6 in Δ0) is that point's too, that way: that one is
 * skipped. */
static void skip_returns(balloon_map *m)
{
  for (size_t a = 0; a < m->njobs; a++) {
    const job *ja = &m->jobs[a];
    if (!balloon_map_boundary(ja->pub.kind) || ja->skipped || ja->pub.end != BALLOON_BOUNDARY_END_BACK || !ja->n) continue;
    for (size_t b = 0; b < m->njobs; b++)
      if (b != a && m->jobs[b].pub.kind == ja->pub.kind && m->jobs[b].pub.to == ja->pub.to &&
          fabs(m->jobs[b].sp->delta0 - ja->rows[ja->n - 1].delta0) < 1e-6)
        m->jobs[b].skipped = 1;
  }
}

const char *balloon_map_point_kind_name(balloon_map_point_kind kind)
{
  static const char *const names[] = {"double-hopf", "fold-hopf", "cusp", "generalised-hopf"};
  return names[kind];
}

static int add_point(balloon_map *m, const balloon_map_point *p)
{
  balloon_map_point *slot = vec_push(&m->points);
  if (!slot) return BALLOON_ENOMEM;
  *slot = *p;
  m->points.n++;
  return BALLOON_OK;
}

/* Where the segments a0–a1 and b0–b1 cross in (q, Δ0): 1 with the
 * parameters along each in *s, *t (in [0, 1]) */
static int crossing(const balloon_map_row *a0, const balloon_map_row *a1, const balloon_map_row *b0,
                    const balloon_map_row *b1, double *s, double *t)
{
  const double ax = a1->q - a0->q, ay = a1->delta0 - a0->delta0, bx = b1->q - b0->q, by = b1->delta0 - b0->delta0;
  const double det = ax * by - ay * bx;
  if (det == 0.0) return 0;
  const double cx = b0->q - a0->q, cy = b0->delta0 - a0->delta0;
  *s = (cx * by - cy * bx) / det;
  *t = (cx * ay - cy * ax) / det;
  return *s >= 0.0 && *s <= 1.0 && *t >= 0.0 && *t <= 1.0;
}

static double lerp(double x0, double x1, double s) { return x0 + s * (x1 - x0); }

/* the double Hopf and fold–Hopf points: every crossing of a Hopf curve's
 * polyline with another Hopf curve's or a fold in Δ0's, on one sheet */
static int find_crossings(balloon_map *m)
{
  for (size_t a = 0; a < m->ncurves; a++) {
    const balloon_map_curve *ca = &m->curves[a];
    if (!balloon_map_boundary(ca->kind)) continue;
    for (size_t b = 0; b < m->ncurves; b++) {
      const balloon_map_curve *cb = &m->curves[b];
      const int two = balloon_map_boundary(cb->kind);   /* two boundaries; else a fold in Δ0 */
      if (b == a || (two && b < a) || cb->kind == BALLOON_MAP_FOLD_PE) continue;
      for (size_t i = ca->first; i + 1 < ca->first + ca->count; i++)
        for (size_t j = cb->first; j + 1 < cb->first + cb->count; j++) {
          const balloon_map_row *a0 = &m->rows[i], *a1 = a0 + 1, *b0 = &m->rows[j], *b1 = b0 + 1;
          double s, t;
          if (!crossing(a0, a1, b0, b1, &s, &t)) continue;
          const double pa = lerp(a0->pe, a1->pe, s), pb = lerp(b0->pe, b1->pe, t);
          const double wa = lerp(a0->omega, a1->omega, s), wb = lerp(b0->omega, b1->omega, t);
          if (!(fabs(pa - pb) < 1e-3 * pa)) continue;   /* another sheet */
          if (two && fabs(wa - wb) < 1e-3 * (1.0 + wa)) continue;   /* one pair */
          const balloon_map_point p = {two ? BALLOON_MAP_DOUBLE_HOPF : BALLOON_MAP_FOLD_HOPF,
                                       a, b, lerp(a0->q, a1->q, s), lerp(a0->delta0, a1->delta0, s), 0.5 * (pa + pb), wa,
                                       two ? wb : 0.0,
                                       fmax(fabs(a1->delta0 - a0->delta0), fabs(b1->delta0 - b0->delta0)), 0};
          if (add_point(m, &p) != BALLOON_OK) return BALLOON_ENOMEM;
        }
    }
  }
  return BALLOON_OK;
}

/* two folds of a kind lost together (their ends within 1e-3 of the range
 * in q and 1e-3 in Δ0, p_e within 1e-2): a cusp, at their last points */
static int find_cusps(balloon_map *m)
{
  const double span = fabs(m->spec.to - m->spec.from);
  for (size_t a = 0; a < m->ncurves; a++)
    for (size_t b = a + 1; b < m->ncurves; b++) {
      const balloon_map_curve *ca = &m->curves[a], *cb = &m->curves[b];
      if (balloon_map_boundary(ca->kind) || ca->kind != cb->kind || ca->to != cb->to || !ca->count || !cb->count ||
          ca->end != BALLOON_FOLDS_END_LOST || cb->end != BALLOON_FOLDS_END_LOST)
        continue;
      const balloon_map_row *ea = &m->rows[ca->first + ca->count - 1], *eb = &m->rows[cb->first + cb->count - 1];
      if (!(fabs(ea->q - eb->q) < 1e-3 * span && fabs(ea->delta0 - eb->delta0) < 1e-3 &&
            fabs(ea->pe - eb->pe) < 1e-2 * ea->pe))
        continue;
      const balloon_map_point p = {BALLOON_MAP_CUSP, a, b, 0.5 * (ea->q + eb->q), 0.5 * (ea->delta0 + eb->delta0),
                                   0.5 * (ea->pe + eb->pe), 0.0, 0.0, hypot(ea->q - eb->q, ea->delta0 - eb->delta0), 0};
      if (add_point(m, &p) != BALLOON_OK) return BALLOON_ENOMEM;
    }
  return BALLOON_OK;
}

int balloon_map_run(balloon_map *m)
{
  const double t0 = balloon_now();
  /* the seed, with its stability */
  const balloon_trace_spec ts = seed_range(m);
  balloon_trace_opts to = balloon_trace_defaults();
  to.stability = 1;
  int st;
  const char *why;
  m->seed = balloon_trace_create(m->s, &ts, &to, NULL, &st, &why);
  if (!m->seed) return st;
  if ((st = balloon_trace_run(m->seed)) != BALLOON_OK) return st;
  /* a job a fold or a located Hopf point */
  const size_t ns = balloon_trace_specials(m->seed);
  const double ends[2] = {m->spec.to, m->spec.from};
  const int ways = m->spec.seed == m->spec.from || m->spec.seed == m->spec.to ? 1 : 2;
  if (!(m->jobs = calloc(2 * ns + 1, sizeof *m->jobs))) return BALLOON_ENOMEM;
  for (size_t i = 0; i < 2 * ns; i++) {
    const int way = (int)(i / ns);
    if (way >= ways) break;
    const balloon_trace_special *sp = balloon_trace_special_at(m->seed, i % ns);
    const int fold = sp->type == BALLOON_SPECIAL_FOLD && sp->parameter &&
                     (strcmp(sp->parameter, "pe") == 0 || strcmp(sp->parameter, "delta0") == 0);
    const int boundary = sp->type == BALLOON_SPECIAL_STABILITY_CHANGE && sp->located &&
                     (sp->kind == BALLOON_CHANGE_HOPF || sp->kind == BALLOON_CHANGE_KREIN);
    if (!fold && !boundary) continue;
    job *j = &m->jobs[m->njobs++];
    j->sp = sp;
    j->pub.entry = i % ns;
    j->pub.to = ends[way] == m->spec.seed ? ends[1 - way] : ends[way];
    j->pub.kind = !boundary ? strcmp(sp->parameter, "pe") == 0 ? BALLOON_MAP_FOLD_PE : BALLOON_MAP_FOLD_DELTA0
                  : sp->kind == BALLOON_CHANGE_KREIN ? BALLOON_MAP_KREIN
                                                      : BALLOON_MAP_HOPF;
  }
  /* the sample curves */
  m->samples = calloc((size_t)m->o.samples + 1, sizeof *m->samples);
  m->sample_labels = calloc((size_t)m->o.samples + 1, sizeof *m->sample_labels);
  if (!m->samples || !m->sample_labels) return BALLOON_ENOMEM;
  for (int k = 0; k < m->o.samples; k++) m->sample_labels[k].size = sizeof(balloon_map_label);
  /* followed on the threads */
  balloon_each((int)m->njobs + m->o.samples, m->o.threads, work_on, m);
  skip_returns(m);
  /* the curves and their rows, in the seed's order */
  size_t total = 0;
  for (size_t j = 0; j < m->njobs; j++) total += m->jobs[j].skipped ? 0 : m->jobs[j].n;
  m->curves = calloc(m->njobs ? m->njobs : 1, sizeof *m->curves);
  m->rows = calloc(total ? total : 1, sizeof *m->rows);
  if (!m->curves || !m->rows) return BALLOON_ENOMEM;
  for (size_t j = 0; j < m->njobs; j++) {
    job *jb = &m->jobs[j];
    if (jb->skipped) continue;
    jb->pub.first = m->nrows;
    jb->pub.count = jb->n;
    for (size_t i = 0; i < jb->n; i++) {
      m->rows[m->nrows] = jb->rows[i];
      m->rows[m->nrows++].curve = m->ncurves;
    }
    for (size_t i = 0; i < jb->ngh; i++) {
      balloon_map_point p = jb->gh[i];
      p.curve = p.curve2 = m->ncurves;
      if (add_point(m, &p) != BALLOON_OK) return BALLOON_ENOMEM;
    }
    m->curves[m->ncurves++] = jb->pub;
  }
  for (int k = 0; k < m->o.samples; k++)
    for (size_t i = 0; i < m->sample_labels[k].n; i++) {
      balloon_map_label *l = vec_push(&m->labels);
      if (!l) return BALLOON_ENOMEM;
      *l = ((const balloon_map_label *)m->sample_labels[k].items)[i];
      m->labels.n++;
    }
  const int st2 = find_crossings(m) == BALLOON_OK ? find_cusps(m) : BALLOON_ENOMEM;
  m->seconds = balloon_now() - t0;
  return st2;
}

const balloon_trace *balloon_map_seed(const balloon_map *m) { return m->seed; }
size_t balloon_map_curves(const balloon_map *m) { return m->ncurves; }
const balloon_map_curve *balloon_map_curve_at(const balloon_map *m, size_t i)
{
  return i < m->ncurves ? &m->curves[i] : NULL;
}
size_t balloon_map_rows(const balloon_map *m) { return m->nrows; }
const balloon_map_row *balloon_map_row_at(const balloon_map *m, size_t i) { return i < m->nrows ? &m->rows[i] : NULL; }
const balloon_model *balloon_map_model(const balloon_map *m) { return balloon_solver_model(m->s); }
double balloon_map_seconds(const balloon_map *m) { return m->seconds; }
const balloon_map_spec *balloon_map_spec_of(const balloon_map *m) { return &m->spec; }
size_t balloon_map_points(const balloon_map *m) { return m->points.n; }
const balloon_map_point *balloon_map_point_at(const balloon_map *m, size_t i)
{
  return i < m->points.n ? (const balloon_map_point *)m->points.items + i : NULL;
}
size_t balloon_map_labels(const balloon_map *m) { return m->labels.n; }
const balloon_map_label *balloon_map_label_at(const balloon_map *m, size_t i)
{
  return i < m->labels.n ? (const balloon_map_label *)m->labels.items + i : NULL;
}
size_t balloon_map_samples(const balloon_map *m) { return m->samples ? (size_t)m->o.samples : 0; }
const balloon_map_sample *balloon_map_sample_at(const balloon_map *m, size_t i)
{
  return m->samples && i < (size_t)m->o.samples ? &m->samples[i] : NULL;
}
