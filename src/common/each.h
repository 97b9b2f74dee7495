/* each.h — fn(ctx, k) for k = 0 .. count − 1 on up to threads threads (the
 * caller's among them; 0: the cores online, at most 8), each k taken by
 * the next free thread: the map's curves, the criticality of many Hopf
 * points.  fn must be safe to run on several threads at once. */
#ifndef BALLOON_COMMON_EACH_H
#define BALLOON_COMMON_EACH_H

#include <pthread.h>

#include "cores.h"

typedef struct {
  void (*fn)(void *ctx, int k);
  void *ctx;
  int count, next;
  pthread_mutex_t lock;
} balloon_each_queue;

static void *balloon_each_worker(void *arg)
{
  balloon_each_queue *q = arg;
  for (;;) {
    pthread_mutex_lock(&q->lock);
    const int k = q->next++;
    pthread_mutex_unlock(&q->lock);
    if (k >= q->count) return NULL;
    q->fn(q->ctx, k);
  }
}

static inline void balloon_each(int count, int threads, void (*fn)(void *ctx, int k), void *ctx)
{
  balloon_each_queue q = {fn, ctx, count, 0, PTHREAD_MUTEX_INITIALIZER};
  enum { MAX_THREADS = 64 };
  int n = balloon_threads_or_cores(threads);
  if (n > count) n = count;
  if (n > MAX_THREADS) n = MAX_THREADS;
  pthread_t th[MAX_THREADS];
  int started = 0;
  while (started < n - 1 && pthread_create(&th[started], NULL, balloon_each_worker, &q) == 0) started++;
  balloon_each_worker(&q);
  for (int k = 0; k < started; k++) pthread_join(th[k], NULL);
  pthread_mutex_destroy(&q.lock);
}

#endif
