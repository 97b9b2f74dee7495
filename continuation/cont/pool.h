/* pool.h — rows of a curve re-converged at a higher accuracy by a pool
 * of worker threads, while the path that found them goes on.
 *
 * Following a curve needs far less accuracy than the points one keeps
 * (refine.h).  The branch driver (branch.h) hands each row it accepts on
 * the loose path to a pool; each worker has its own copy of the problem
 * at the rows' accuracy (made by the caller's create(), once per worker)
 * and corrects rows by cont_refine, falling back to a full Newton
 * correction on the same hyperplane when the chord steps do not settle.
 * Results come back in the order rows were submitted, the same for any
 * number of threads.  With one thread the caller refines them all in
 * cont_pool_finish. */
#ifndef CONT_POOL_H
#define CONT_POOL_H

#include <stddef.h>

#include "refine.h"
#include "tracer.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  /* worker k's state (k = 0 is the caller's thread); NULL if it cannot be made */
  void *(*create)(void *ctx, int worker);
  void (*destroy)(void *state);
  /* the problem the worker refines on, at the rows' accuracy */
  const cont_problem *(*problem)(void *state);
  /* optional: before a row, at the path's point u (tighten the worker's
   * evaluation for it, say) */
  void (*prepare)(void *state, const double *u);
  /* optional: before each evaluation of F alone; done counts those so far */
  void (*evaluation)(void *state, int done);
  /* optional: the row settled, its last evaluation at u: keep what that
   * evaluation computed (extra_size bytes at extra).  A non-zero return
   * is the row's status. */
  int (*keep)(void *state, const double *u, void *extra);
  size_t extra_size;
  void *ctx;
} cont_pool_worker;

typedef struct {
  int threads;                 /* ≥ 1, the caller's included [1] */
  cont_refine_opts refine;     /* the chord steps */
  cont_tracer_opts fallback;   /* the full correction's Newton */
} cont_pool_opts;

cont_pool_opts cont_pool_defaults(void);

typedef struct {
  double *u;                   /* the row, refined */
  double *correction;          /* the last chord step asked for there (not applied) */
  int evaluations;             /* residual evaluations it took */
  int status;                  /* CONT_OK, CONT_ENOCONV, or keep()'s status */
  double residual;             /* max |F_i| at u */
  void *extra;                 /* what keep() kept */
} cont_pool_result;

typedef struct cont_pool cont_pool;

/* NULL if a worker or a thread cannot be made. */
cont_pool *cont_pool_create(const cont_pool_worker *w, const cont_pool_opts *o);

/* Queue pt for refinement, holding normal·(v − v_pt) = 0 (a point's
 * tangent, or e_k to keep u_k).  Returns its index, or −1 (no memory). */
long cont_pool_submit(cont_pool *pool, const cont_point *pt, const double *normal);

/* Refine what is left (in the caller's thread too) and wait for all. */
void cont_pool_finish(cont_pool *pool);

/* After finish: result i; worker k's state; residual evaluations in all. */
const cont_pool_result *cont_pool_result_of(const cont_pool *pool, long i);
void *cont_pool_state(const cont_pool *pool, int worker);
int cont_pool_threads(const cont_pool *pool);
long cont_pool_evaluations(const cont_pool *pool);

void cont_pool_free(cont_pool *pool);

#ifdef __cplusplus
}
#endif

#endif
