/* vec.h — a growing array of items of one size: the rows and points a
 * library object keeps as it goes (a trace's rows and special points, a
 * fold curve's, a boundary's, a map's points).  vec_push gives the next
 * slot, zeroed, or NULL when memory runs out; the caller fills it, then
 * counts it (n++). */
#ifndef BALLOON_COMMON_VEC_H
#define BALLOON_COMMON_VEC_H

#include <stdlib.h>
#include <string.h>

typedef struct {
  void *items;
  size_t n, cap, size;
} vec;

static inline void *vec_push(vec *v)
{
  if (v->n == v->cap) {
    const size_t cap = v->cap ? 2 * v->cap : 64;
    void *p = realloc(v->items, cap * v->size);
    if (!p) return NULL;
    v->items = p;
    v->cap = cap;
  }
  void *slot = (char *)v->items + v->n * v->size;
  memset(slot, 0, v->size);
  return slot;
}

#endif
