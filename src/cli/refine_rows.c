/* refine_rows.c — the pool that re-converges a trace's rows (see refine_rows.h). */
#include "refine_rows.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "refine.h"

typedef struct {
  cont_point pt;
  double normal[CONT_MAX_N];
  refine_result res;
} job;

typedef struct {
  balloon_solver *s;
  balloon_curve *curve;
  cont_tracer *tr;          /* the fallback: a full Newton correction */
  double rtol, atol;        /* the rows' tolerances, before row_tightening */
} worker;

struct refine_rows {
  pthread_mutex_t lock;
  pthread_cond_t more;
  job **jobs;
  long n, cap, next;
  int closed;
  int threads;
  worker *w;                /* threads of them; w[0] is the caller's */
  pthread_t *tid;           /* threads − 1 */
  int started;
  cont_refine_opts ro;
  long evaluations;
};

static void worker_free(worker *w)
{
  cont_tracer_free(w->tr);
  balloon_curve_free(w->curve);
  balloon_solver_free(w->s);
}

static int worker_init(worker *w, const cli_common *fine, balloon_param q, balloon_fix fix, double fixed_value)
{
  memset(w, 0, sizeof *w);
  w->s = cli_common_solver("trace", fine);
  if (!w->s) return -1;
  w->rtol = fine->rtol;
  w->atol = fine->atol;
  w->curve = balloon_curve_create(w->s, q, fix, fixed_value);
  if (!w->curve) return -1;
  cont_tracer_opts o = cont_tracer_defaults();
  o.ftol = fine->rtol;
  o.accept = 100.0 * fine->rtol;
  o.newton_max = 8;
  w->tr = cont_tracer_create(balloon_curve_problem(w->curve), &o);
  return w->tr ? 0 : -1;
}

/* How much tighter than the rows' rtol a row's shots go: a shot's end
 * position carries an error of about rtol times the deformed length,
 * which λ_e l0 bounds (λ ≤ λ_e), and its p_e error grows with it.  Plain
 * shots at rtol/10 kept within the rows' pe_error on the planar branch
 * (λ_e l0 ≤ 101) but missed it by up to 2.6 times on the softened branch's
 * run to unbounded tension (b = 0.527, λ_e 25–30, λ_e l0 ≈ 280; within
 * 0.5 of it with this factor, measured against solves at rtol 1e-14). */
static double row_tightening(worker *w, const double *u)
{
  balloon_shot shot;
  balloon_curve_unpack(w->curve, u, &shot);
  const balloon_model *m = balloon_curve_model(w->curve);
  balloon_material mat = balloon_model_material(m, shot.pe);
  balloon_stretch st;
  if (balloon_stretch_of(&mat, shot.pe, 0.0, &st) != BALLOON_OK) return 1.0;
  return fmax(1.0, st.lambda * shot.l0 / 50.0);
}

/* One row: chord steps from the path's point, the first a plain shot and
 * the rest sampled ones (so the settling one leaves the profile); if they
 * do not settle, a full Newton correction on the same hyperplane, then
 * its profile. */
static void refine_one(refine_rows *rr, worker *w, job *jb)
{
  const cont_problem *p = balloon_curve_problem(w->curve);
  const double tighter = row_tightening(w, jb->pt.u);
  if (balloon_solver_rtol(w->s) != w->rtol / tighter)
    balloon_solver_set_tolerances(w->s, w->rtol / tighter, w->atol / tighter, 0.0);
  cont_refiner it;
  refine_result *r = &jb->res;
  cont_refiner_init(&it, p, &jb->pt, jb->normal, &rr->ro);
  balloon_curve_sample_residuals(w->curve, 0);
  int rc;
  while ((rc = cont_refiner_iterate(&it)) == CONT_CONTINUE) balloon_curve_sample_residuals(w->curve, 1);
  r->evaluations = it.evaluations;
  if (rc == CONT_OK) {
    /* the last correction applied: the row is within ~(chord contraction
     * × correction) of the curve, its profile within the correction */
    for (int j = 0; j < p->n; j++) r->u[j] = it.u[j] - it.correction[j];
    memcpy(r->correction, it.correction, sizeof r->correction);
    r->residual = it.residual;
    r->status = balloon_curve_profile(w->curve, it.u, &r->prof);
    return;
  }
  cont_point c;
  if (cont_tracer_correct(w->tr, jb->pt.u, jb->normal, jb->pt.t, &c) != CONT_OK) {
    memcpy(r->u, it.u, sizeof r->u);
    r->residual = it.residual;
    r->status = BALLOON_ENOCONV;
    return;
  }
  r->evaluations += c.iterations + 1;
  memcpy(r->u, c.u, sizeof r->u);
  memset(r->correction, 0, sizeof r->correction);
  r->residual = c.residual;
  r->status = balloon_curve_profile(w->curve, r->u, &r->prof);
}

/* Take jobs until the queue is closed and empty. */
static void work(refine_rows *rr, worker *w)
{
  for (;;) {
    pthread_mutex_lock(&rr->lock);
    while (rr->next == rr->n && !rr->closed) pthread_cond_wait(&rr->more, &rr->lock);
    if (rr->next == rr->n) {
      pthread_mutex_unlock(&rr->lock);
      return;
    }
    job *jb = rr->jobs[rr->next++];
    pthread_mutex_unlock(&rr->lock);
    refine_one(rr, w, jb);
  }
}

typedef struct { refine_rows *rr; worker *w; } thread_arg;

static void *thread_main(void *arg)
{
  thread_arg *a = arg;
  work(a->rr, a->w);
  free(a);
  return NULL;
}

refine_rows *refine_rows_create(const cli_common *fine, balloon_param q, balloon_fix fix, double fixed_value,
                                int threads)
{
  refine_rows *rr = calloc(1, sizeof *rr);
  if (!rr) return NULL;
  pthread_mutex_init(&rr->lock, NULL);
  pthread_cond_init(&rr->more, NULL);
  rr->threads = threads < 1 ? 1 : threads;
  rr->ro = cont_refine_defaults();
  /* settled when the next chord step would move the row by less than the
   * evaluations' own noise (fine->rtol is the trace's --rtol / 10): after
   * one step from a path at 1e-8 the next asks for 1–25 rtol at rtol 1e-13,
   * and no further step makes it smaller.  That last step is applied. */
  rr->ro.tol = 1000.0 * fine->rtol;
  rr->w = calloc((size_t)rr->threads, sizeof *rr->w);
  rr->tid = calloc((size_t)rr->threads, sizeof *rr->tid);
  if (!rr->w || !rr->tid) goto fail;
  for (int k = 0; k < rr->threads; k++)
    if (worker_init(&rr->w[k], fine, q, fix, fixed_value) != 0) goto fail;
  for (int k = 1; k < rr->threads; k++) {
    thread_arg *a = malloc(sizeof *a);
    if (!a) goto fail;
    a->rr = rr;
    a->w = &rr->w[k];
    if (pthread_create(&rr->tid[k - 1], NULL, thread_main, a) != 0) {
      free(a);
      goto fail;
    }
    rr->started++;
  }
  return rr;
fail:
  refine_rows_finish(rr);
  refine_rows_free(rr);
  return NULL;
}

long refine_rows_submit(refine_rows *rr, const cont_point *pt, const double *normal)
{
  job *jb = calloc(1, sizeof *jb);
  if (!jb) return -1;
  jb->pt = *pt;
  memcpy(jb->normal, normal, sizeof jb->normal);
  pthread_mutex_lock(&rr->lock);
  if (rr->n == rr->cap) {
    long cap = rr->cap ? 2 * rr->cap : 256;
    job **j = realloc(rr->jobs, (size_t)cap * sizeof *j);
    if (!j) {
      pthread_mutex_unlock(&rr->lock);
      free(jb);
      return -1;
    }
    rr->jobs = j;
    rr->cap = cap;
  }
  long i = rr->n++;
  rr->jobs[i] = jb;
  pthread_cond_signal(&rr->more);
  pthread_mutex_unlock(&rr->lock);
  return i;
}

void refine_rows_finish(refine_rows *rr)
{
  pthread_mutex_lock(&rr->lock);
  rr->closed = 1;
  pthread_cond_broadcast(&rr->more);
  pthread_mutex_unlock(&rr->lock);
  if (rr->w && rr->w[0].tr) work(rr, &rr->w[0]);
  for (int k = 0; k < rr->started; k++) pthread_join(rr->tid[k], NULL);
  rr->started = 0;
  rr->evaluations = 0;
  for (long i = 0; i < rr->n; i++) rr->evaluations += rr->jobs[i]->res.evaluations;
}

const refine_result *refine_rows_result(const refine_rows *rr, long i) { return &rr->jobs[i]->res; }

void refine_rows_counts(const refine_rows *rr, long *shots, long *steps, long *evaluations)
{
  long sh = 0, st = 0;
  for (int k = 0; k < rr->threads; k++) {
    long a, b;
    balloon_shooter_counts(balloon_solver_shooter(rr->w[k].s), &a, &b);
    sh += a;
    st += b;
  }
  if (shots) *shots = sh;
  if (steps) *steps = st;
  if (evaluations) *evaluations = rr->evaluations;
}

void refine_rows_free(refine_rows *rr)
{
  if (!rr) return;
  for (long i = 0; i < rr->n; i++) free(rr->jobs[i]);
  free(rr->jobs);
  if (rr->w)
    for (int k = 0; k < rr->threads; k++) worker_free(&rr->w[k]);
  free(rr->w);
  free(rr->tid);
  pthread_mutex_destroy(&rr->lock);
  pthread_cond_destroy(&rr->more);
  free(rr);
}
