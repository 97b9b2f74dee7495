/* shoot_dense.c — a shot's steps kept as polynomials (shoot_dense.h), and
 * the state at any s along the string from them.
 *
 * After a step to t_n of order q, CVODES's interpolant on [t_n − h, t_n]
 * is the Nordsieck polynomial, y(t) = Σ_{k ≤ q} y⁽ᵏ⁾(t_n) (t − t_n)^k / k!,
 * its derivatives at t_n given by CVodeGetDky.  The steps are kept from
 * the root function, which CVODES calls after every step (a shot kept this
 * way takes the same steps as any other).  In a clocked shot the variable
 * is τ and s a state: the τ of a given s is found by Newton's method on the
 * step's polynomial. */
#include "shoot_dense.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>

#include "balloon/status.h"
#include "rhs.h"

void shot_dense_free(shot_dense *d)
{
  free(d->step);
  free(d->c);
  if (d->work) N_VDestroy(d->work);
  memset(d, 0, sizeof *d);
}

void shot_dense_start(shot_dense *d, int n, int clocked, N_Vector like)
{
  d->n = n;
  d->clocked = clocked;
  d->ny = (int)N_VGetLength(like);
  d->nsteps = 0;
  d->nc = 0;
  d->last_nst = 0;
  if (d->work && N_VGetLength(d->work) != d->ny) {
    N_VDestroy(d->work);
    d->work = NULL;
  }
  if (!d->work && !(d->work = N_VClone(like))) d->failed = 1;
  else d->failed = 0;
}

/* component i of step st's polynomial at t, and its derivative if dy */
static double poly(const shot_dense *d, const dense_step *st, int i, double t, double *dy)
{
  const double *c = d->c + st->at, x = t - st->tn;
  double v = 0.0, dv = 0.0;
  for (int k = st->q; k >= 0; k--) {
    dv = dv * x + v;
    v = v * x + c[(size_t)d->ny * k + i];
  }
  if (dy) *dy = dv;
  return v;
}

static double s_of(const shot_dense *d, const dense_step *st, double t)
{
  return d->clocked ? poly(d, st, d->n, t, NULL) : t;
}

void shot_dense_keep(shot_dense *d, void *cv)
{
  long nst = 0;
  if (d->failed || CVodeGetNumSteps(cv, &nst) != CV_SUCCESS || nst == 0 || nst == d->last_nst) return;
  d->last_nst = nst;
  double tn, hu;
  int q;
  if (CVodeGetCurrentTime(cv, &tn) != CV_SUCCESS || CVodeGetLastStep(cv, &hu) != CV_SUCCESS ||
      CVodeGetLastOrder(cv, &q) != CV_SUCCESS) {
    d->failed = 1;
    return;
  }
  const size_t need = d->nc + (size_t)(q + 1) * d->ny;
  if (d->nsteps == d->cap) {
    const int cap = d->cap ? 2 * d->cap : 256;
    dense_step *s = realloc(d->step, sizeof *s * (size_t)cap);
    if (!s) {
      d->failed = 1;
      return;
    }
    d->step = s;
    d->cap = cap;
  }
  if (need > d->ccap) {
    const size_t cap = need > 2 * d->ccap ? need + 4096 : 2 * d->ccap;
    double *c = realloc(d->c, sizeof *c * cap);
    if (!c) {
      d->failed = 1;
      return;
    }
    d->c = c;
    d->ccap = cap;
  }
  dense_step *st = &d->step[d->nsteps];
  *st = (dense_step){tn - hu, tn, tn, 0.0, 0.0, q, d->nc};
  double factorial = 1.0;
  for (int k = 0; k <= q; k++) {
    if (k > 0) factorial *= k;
    if (CVodeGetDky(cv, tn, k, d->work) != CV_SUCCESS) {
      d->failed = 1;
      return;
    }
    const double *v = N_VGetArrayPointer(d->work);
    double *c = d->c + d->nc + (size_t)d->ny * k;
    for (int i = 0; i < d->ny; i++) c[i] = v[i] / factorial;
  }
  d->nc = need;
  st->s0 = s_of(d, st, st->t0);
  st->s1 = s_of(d, st, st->t1);
  d->nsteps++;
}

void shot_dense_restart(shot_dense *d, double t)
{
  d->last_nst = 0;   /* (CVodeReInit counts the steps from 0) */
  if (d->nsteps == 0) return;
  dense_step *st = &d->step[d->nsteps - 1];
  if (st->t1 > t) {
    st->t1 = t;
    st->s1 = s_of(d, st, t);
  }
}

int shot_dense_at(const shot_dense *d, double s, double r[3], double T[3])
{
  if (d->failed || d->nsteps == 0) return BALLOON_EINVAL;
  /* the first step that reaches s (the steps in order of s) */
  int lo = 0, hi = d->nsteps - 1;
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (d->step[mid].s1 < s) lo = mid + 1;
    else hi = mid;
  }
  const dense_step *st = &d->step[lo];
  const double span = st->t1 - st->t0;
  if (!(s >= st->s0 - 1e-12 * (1.0 + fabs(s)) && s <= st->s1 + 1e-12 * (1.0 + fabs(s)))) return BALLOON_EINVAL;
  double t = s;
  if (d->clocked) {   /* s(τ) = s: Newton from the chord */
    t = st->s1 > st->s0 ? st->t0 + span * (s - st->s0) / (st->s1 - st->s0) : st->t1;
    for (int it = 0; it < 20; it++) {
      double ds;
      const double f = poly(d, st, d->n, t, &ds) - s;
      if (!(ds > 0.0)) return BALLOON_EINVAL;
      const double step = f / ds;
      t -= step;
      if (fabs(step) <= 4.0 * DBL_EPSILON * (fabs(t) + span)) break;
    }
  }
  double y[BALLOON_MAX_STATES];
  for (int i = 0; i < d->n; i++) y[i] = poly(d, st, i, t, NULL);
  balloon_state_to_space(d->n, y, r, T);
  return BALLOON_OK;
}
