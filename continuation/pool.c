/* pool.c — worker threads that re-converge rows (see pool.h). */
#include "cont/pool.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  cont_point pt;
  double *normal;
  cont_pool_result res;
} job;

typedef struct {
  void *state;
  const cont_problem *p;
  cont_tracer *tr;          /* the fallback: a full Newton correction */
  cont_point c;
} worker;

struct cont_pool {
  pthread_mutex_t lock;
  pthread_cond_t more;
  job **jobs;
  long n, cap, next;
  int closed;
  int threads;
  worker *w;                /* threads of them; w[0] is the caller's */
  pthread_t *tid;           /* threads − 1 */
  int started;
  cont_pool_worker hooks;
  cont_pool_opts o;
  long evaluations;
};

cont_pool_opts cont_pool_defaults(void)
{
  cont_pool_opts o;
  o.threads = 1;
  o.refine = cont_refine_defaults();
  o.fallback = cont_tracer_defaults();
  return o;
}

static void worker_free(cont_pool *pool, worker *w)
{
  cont_point_free(&w->c);
  cont_tracer_free(w->tr);
  if (w->state && pool->hooks.destroy) pool->hooks.destroy(w->state);
}

static int worker_init(cont_pool *pool, worker *w, int k)
{
  memset(w, 0, sizeof *w);
  w->state = pool->hooks.create(pool->hooks.ctx, k);
  if (!w->state) return -1;
  w->p = pool->hooks.problem(w->state);
  if (!w->p) return -1;
  w->tr = cont_tracer_create(w->p, &pool->o.fallback);
  if (!w->tr || cont_point_init(&w->c, w->p) != CONT_OK) return -1;
  return 0;
}

static int keep(cont_pool *pool, worker *w, const double *u, void *extra)
{
  return pool->hooks.keep ? pool->hooks.keep(w->state, u, extra) : CONT_OK;
}

/* One row: chord steps from the path's point; if they do not settle, a
 * full Newton correction on the same hyperplane. */
static void refine_one(cont_pool *pool, worker *w, job *jb)
{
  const cont_problem *p = w->p;
  const size_t n = (size_t)p->n;
  cont_pool_result *r = &jb->res;
  if (pool->hooks.prepare) pool->hooks.prepare(w->state, jb->pt.u);
  cont_refiner it;
  int rc = cont_refiner_init(&it, p, &jb->pt, jb->normal, &pool->o.refine);
  if (pool->hooks.evaluation) pool->hooks.evaluation(w->state, 0);
  if (rc == CONT_OK)
    while ((rc = cont_refiner_iterate(&it)) == CONT_CONTINUE)
      if (pool->hooks.evaluation) pool->hooks.evaluation(w->state, it.evaluations);
  r->evaluations = it.evaluations;
  if (rc == CONT_OK) {
    /* the last correction applied: the row is within ~(chord contraction
     * × correction) of the curve, what keep() takes within the correction */
    for (size_t j = 0; j < n; j++) r->u[j] = it.u[j] - it.correction[j];
    memcpy(r->correction, it.correction, sizeof(double) * n);
    r->residual = it.residual;
    r->status = keep(pool, w, it.u, r->extra);
    cont_refiner_free(&it);
    return;
  }
  if (cont_tracer_correct(w->tr, jb->pt.u, jb->normal, jb->pt.t, &w->c) != CONT_OK) {
    if (it.u) memcpy(r->u, it.u, sizeof(double) * n);
    r->residual = it.residual;
    r->status = rc == CONT_ENOMEM ? CONT_ENOMEM : CONT_ENOCONV;
    cont_refiner_free(&it);
    return;
  }
  cont_refiner_free(&it);
  r->evaluations += w->c.iterations + 1;
  memcpy(r->u, w->c.u, sizeof(double) * n);
  memset(r->correction, 0, sizeof(double) * n);
  r->residual = w->c.residual;
  r->status = keep(pool, w, r->u, r->extra);
}

/* Take jobs until the queue is closed and empty. */
static void work(cont_pool *pool, worker *w)
{
  for (;;) {
    pthread_mutex_lock(&pool->lock);
    while (pool->next == pool->n && !pool->closed) pthread_cond_wait(&pool->more, &pool->lock);
    if (pool->next == pool->n) {
      pthread_mutex_unlock(&pool->lock);
      return;
    }
    job *jb = pool->jobs[pool->next++];
    pthread_mutex_unlock(&pool->lock);
    refine_one(pool, w, jb);
  }
}

typedef struct { cont_pool *pool; worker *w; } thread_arg;

static void *thread_main(void *arg)
{
  thread_arg *a = arg;
  work(a->pool, a->w);
  free(a);
  return NULL;
}

cont_pool *cont_pool_create(const cont_pool_worker *hooks, const cont_pool_opts *o)
{
  if (!hooks || !hooks->create || !hooks->problem) return NULL;
  cont_pool *pool = calloc(1, sizeof *pool);
  if (!pool) return NULL;
  pthread_mutex_init(&pool->lock, NULL);
  pthread_cond_init(&pool->more, NULL);
  pool->hooks = *hooks;
  pool->o = o ? *o : cont_pool_defaults();
  pool->threads = pool->o.threads < 1 ? 1 : pool->o.threads;
  pool->w = calloc((size_t)pool->threads, sizeof *pool->w);
  pool->tid = calloc((size_t)pool->threads, sizeof *pool->tid);
  if (!pool->w || !pool->tid) goto fail;
  for (int k = 0; k < pool->threads; k++)
    if (worker_init(pool, &pool->w[k], k) != 0) goto fail;
  for (int k = 1; k < pool->threads; k++) {
    thread_arg *a = malloc(sizeof *a);
    if (!a) goto fail;
    a->pool = pool;
    a->w = &pool->w[k];
    if (pthread_create(&pool->tid[k - 1], NULL, thread_main, a) != 0) {
      free(a);
      goto fail;
    }
    pool->started++;
  }
  return pool;
fail:
  cont_pool_finish(pool);
  cont_pool_free(pool);
  return NULL;
}

static void job_free(job *jb)
{
  if (!jb) return;
  cont_point_free(&jb->pt);
  free(jb->normal);
  free(jb->res.extra);
  free(jb);
}

long cont_pool_submit(cont_pool *pool, const cont_point *pt, const double *normal)
{
  const cont_problem *p = pool->w[0].p;
  const size_t n = (size_t)p->n;
  job *jb = calloc(1, sizeof *jb);
  if (!jb) return -1;
  jb->normal = calloc(3 * n, sizeof(double));
  jb->res.extra = pool->hooks.extra_size ? calloc(1, pool->hooks.extra_size) : NULL;
  if (!jb->normal || (pool->hooks.extra_size && !jb->res.extra) || cont_point_init(&jb->pt, p) != CONT_OK) {
    job_free(jb);
    return -1;
  }
  jb->res.u = jb->normal + n;
  jb->res.correction = jb->res.u + n;
  cont_point_copy(&jb->pt, pt);
  memcpy(jb->normal, normal, sizeof(double) * n);
  pthread_mutex_lock(&pool->lock);
  if (pool->n == pool->cap) {
    long cap = pool->cap ? 2 * pool->cap : 256;
    job **j = realloc(pool->jobs, (size_t)cap * sizeof *j);
    if (!j) {
      pthread_mutex_unlock(&pool->lock);
      job_free(jb);
      return -1;
    }
    pool->jobs = j;
    pool->cap = cap;
  }
  long i = pool->n++;
  pool->jobs[i] = jb;
  pthread_cond_signal(&pool->more);
  pthread_mutex_unlock(&pool->lock);
  return i;
}

void cont_pool_finish(cont_pool *pool)
{
  pthread_mutex_lock(&pool->lock);
  pool->closed = 1;
  pthread_cond_broadcast(&pool->more);
  pthread_mutex_unlock(&pool->lock);
  if (pool->w && pool->w[0].tr) work(pool, &pool->w[0]);
  for (int k = 0; k < pool->started; k++) pthread_join(pool->tid[k], NULL);
  pool->started = 0;
  pool->evaluations = 0;
  for (long i = 0; i < pool->n; i++) pool->evaluations += pool->jobs[i]->res.evaluations;
}

const cont_pool_result *cont_pool_result_of(const cont_pool *pool, long i) { return &pool->jobs[i]->res; }
void *cont_pool_state(const cont_pool *pool, int worker) { return pool->w[worker].state; }
int cont_pool_threads(const cont_pool *pool) { return pool->threads; }
long cont_pool_evaluations(const cont_pool *pool) { return pool->evaluations; }

void cont_pool_free(cont_pool *pool)
{
  if (!pool) return;
  for (long i = 0; i < pool->n; i++) job_free(pool->jobs[i]);
  free(pool->jobs);
  if (pool->w)
    for (int k = 0; k < pool->threads; k++) worker_free(pool, &pool->w[k]);
  free(pool->w);
  free(pool->tid);
  pthread_mutex_destroy(&pool->lock);
  pthread_cond_destroy(&pool->more);
  free(pool);
}
