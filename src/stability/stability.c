/* stability.c — the spectrum of a steady balloon's small motions (see
 * stability.h; docs/stability.md): the collocation at two resolutions
 * (stability_grid.c), their eigenvalues (stability_eigen.c), each one's
 * error from the other resolution, and what each mode moves. */
#define _POSIX_C_SOURCE 200809L   /* sysconf */
#include "balloon/stability.h"

#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "balloon/status.h"
#include "solver_twin.h"
#include "stability_internal.h"

const char *balloon_mode_kind_name(balloon_mode_kind kind)
{
  switch (kind) {
  case BALLOON_MODE_IN_PLANE: return "in-plane";
  case BALLOON_MODE_OUT_OF_PLANE: return "out-of-plane";
  case BALLOON_MODE_AXIAL: return "axial";
  }
  return "?";
}

balloon_stability_opts balloon_stability_defaults(void)
{
  balloon_stability_opts o = {32, 1e-7, BALLOON_SPECTRUM_LEADING, 0, 0.0, BALLOON_MAX_POINTS, 2, 0};
  return o;
}

balloon_stability_opts balloon_stability_resolved(void)
{
  balloon_stability_opts o = balloon_stability_defaults();
  o.tol = BALLOON_MODE_RESOLVED;
  o.max_points = BALLOON_POINTS_CAP;
  return o;
}

int balloon_mode_resolved(const balloon_mode *m)
{
  return m->error <= BALLOON_MODE_RESOLVED * (1.0 + hypot(m->re, m->im));
}

void balloon_modes_free(balloon_mode *modes, int count)
{
  for (int k = 0; k < count; k++) {
    free(modes[k].shape);
    modes[k].shape = NULL;
  }
}

/* ---- what a mode moves ------------------------------------------------------- */

/* its kind (the energy of its parts: along t, out of the plane e_y, the
 * rest in the plane), its nodes (sign changes of the main component, the
 * phase turned so its largest value is real) and, with shape, its shape;
 * φ at every Lobatto point */
static double complex main_component(balloon_mode_kind kind, const double *t, const double complex *f)
{
  return kind == BALLOON_MODE_AXIAL ? t[0] * f[0] + t[1] * f[1] + t[2] * f[2]
       : kind == BALLOON_MODE_OUT_OF_PLANE ? f[1] : f[0] * t[2] - f[2] * t[0];
}

static void classify(const grid *g, const double complex *phi, balloon_mode *md, double *shape)
{
  const int nl = g->nl;
  double energy[3] = {0.0, 0.0, 0.0};   /* in-plane, out-of-plane, axial */
  for (int i = 1; i + 1 < nl; i++) {
    const double *t = g->lob[i].t;
    const double complex *f = phi + 3 * i;
    const double complex along = t[0] * f[0] + t[1] * f[1] + t[2] * f[2];
    const double ax = creal(along * conj(along)), out = creal(f[1] * conj(f[1]));
    const double all = creal(f[0] * conj(f[0]) + f[1] * conj(f[1]) + f[2] * conj(f[2]));
    energy[2] += ax;
    energy[1] += out;
    energy[0] += fmax(0.0, all - ax - out);
  }
  md->kind = energy[2] >= energy[0] && energy[2] >= energy[1] ? BALLOON_MODE_AXIAL
           : energy[1] > energy[0] ? BALLOON_MODE_OUT_OF_PLANE : BALLOON_MODE_IN_PLANE;
  double complex big = 0.0, biggest = 0.0;
  for (int i = 1; i + 1 < nl; i++) {
    const double complex c = main_component(md->kind, g->lob[i].t, phi + 3 * i);
    if (cabs(c) > cabs(big)) big = c;
    for (int a = 0; a < 3; a++)
      if (cabs(phi[3 * i + a]) > cabs(biggest)) biggest = phi[3 * i + a];
  }
  const double complex turn = big != 0.0 ? conj(big) / cabs(big) : 1.0;
  int nodes = 0;
  double last = 0.0;
  for (int i = 1; i + 1 < nl; i++) {
    const double v = creal(main_component(md->kind, g->lob[i].t, phi + 3 * i) * turn);
    if (fabs(v) < 1e-6 * cabs(big)) continue;
    if (last != 0.0 && (v > 0.0) != (last > 0.0)) nodes++;
    last = v;
  }
  md->nodes = nodes;
  if (!shape) return;
  /* max |φ| = 1, its largest component real and positive */
  const double complex norm = biggest != 0.0 ? conj(biggest) / (cabs(biggest) * cabs(biggest)) : 1.0;
  for (int j = 0; j < nl; j++) {
    double *row = shape + 7 * j;
    row[0] = g->s_l[j];
    for (int a = 0; a < 3; a++) {
      const double complex f = phi[3 * j + a] * norm;
      row[1 + a] = creal(f);
      row[4 + a] = cimag(f);
    }
  }
}

/* ---- the spectrum ------------------------------------------------------------ */

typedef struct { double re, im; int index; } eig;

static int by_modulus(const void *a, const void *b)
{
  const eig *x = a, *y = b;
  const double mx = hypot(x->re, x->im), my = hypot(y->re, y->im);
  if (mx != my) return (mx > my) - (mx < my);
  if (x->im != y->im) return (x->im > y->im) - (x->im < y->im);
  return (x->re > y->re) - (x->re < y->re);
}

/* the eigenvalues of one resolution, on cuts found */
static int resolve(balloon_solver *s, const balloon_shot *shot, int N, const balloon_stability_opts *o, int want,
                   int vectors, double ritz_tol, const grid_cuts *cuts, grid *g, discrete *d, eigs *e)
{
  int rc = grid_fill(s, shot, N, cuts, g);
  if (rc == BALLOON_OK) rc = discretise(g, d);
  if (rc == BALLOON_OK && d->m < 6) rc = BALLOON_EINVAL;
  if (rc == BALLOON_OK) {
    if (want > 2 * d->m) want = 2 * d->m;
    eigs_free(e);
    rc = o->method == BALLOON_SPECTRUM_ALL ? all_eigen(d, vectors, e) : leading_eigen(d, want, vectors, ritz_tol, e);
  }
  return rc;
}

/* one resolution, as a thread's work */
typedef struct {
  balloon_solver *s;
  const balloon_shot *shot;
  int N;
  const balloon_stability_opts *o;
  int want, vectors;
  double ritz_tol;
  const grid_cuts *cuts;
  grid *g;
  discrete *d;
  eigs *e;
  int rc;
} resolution;

static void *resolve_job(void *arg)
{
  resolution *r = arg;
  r->rc = resolve(r->s, r->shot, r->N, r->o, r->want, r->vectors, r->ritz_tol, r->cuts, r->g, r->d, r->e);
  return NULL;
}

static long cores;
static void count_cores(void) { cores = sysconf(_SC_NPROCESSORS_ONLN); }

/* whether resolution N1, the second, may become the first (its vectors
 * are then needed): with a tolerance, unless it is beyond the cap, or its
 * own check would pass the grid's limit (the loop in balloon_spectrum
 * stops there).  The cap bounds the first resolution, the answer's; its
 * check, 1.5 times finer, may pass it. */
static int may_become_first(const balloon_stability_opts *o, int N1)
{
  return o->tol > 0.0 && N1 <= o->max_points && N1 + N1 / 2 <= BALLOON_MAX_POINTS;
}

/* Arnoldi's tolerance at resolution N1, the second: one that only checks
 * the first's eigenvalues to o->tol needs them to a thousandth of it */
static double check_tol(const balloon_stability_opts *o, int N1, double ritz_tol)
{
  return may_become_first(o, N1) ? ritz_tol : fmax(ritz_tol, 1e-3 * o->tol);
}

/* the first two resolutions (on cuts found): at once, the second on s's
 * twin, when o->threads allows; else one after the other */
/* The checking resolution computes a few modes more than asked: its
 * eigenvalue nearest each of the first's is then found even where the
 * finer discretisation orders the modes by |σ| otherwise (a spurious
 * mode of it, or a neighbour, among the lowest), which left a mode of
 * the first without its partner and its error at the distance to the
 * next one (2.8e-2 on the Λ = 1.3 balloon's quartet with --count 4) */
static int check_count(int want) { return want + 4; }

static int resolve_two(balloon_solver *s, const balloon_shot *shot, int N, int N1, const balloon_stability_opts *o,
                       int want, double ritz_tol, const grid_cuts *cuts, grid *g, discrete *d, eigs *e)
{
  static pthread_once_t once = PTHREAD_ONCE_INIT;
  pthread_once(&once, count_cores);
  const int two = o->threads >= 2 || (o->threads == 0 && cores >= 2);
  resolution first = {s, shot, N, o, want, 1, ritz_tol, cuts, &g[0], &d[0], &e[0], BALLOON_OK};
  resolution second = {NULL,    shot,  N1,    o,     check_count(want), may_become_first(o, N1), check_tol(o, N1, ritz_tol),
                       cuts,    &g[1], &d[1], &e[1], BALLOON_OK};
  pthread_t thread;
  if (two && (second.s = balloon_solver_twin(s)) && pthread_create(&thread, NULL, resolve_job, &second) == 0) {
    resolve_job(&first);
    pthread_join(thread, NULL);
  } else {
    second.s = s;
    resolve_job(&first);
    if (first.rc == BALLOON_OK) resolve_job(&second);
  }
  return first.rc != BALLOON_OK ? first.rc : second.rc;
}

int balloon_spectrum(balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *opts,
                     balloon_mode *modes, int max, balloon_spectrum_info *info)
{
  return spectrum_compute(s, shot, opts, ARNOLDI_TOL, modes, max, info);
}

int spectrum_compute(balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *opts, double ritz_tol,
                     balloon_mode *modes, int max, balloon_spectrum_info *info)
{
  const balloon_stability_opts o = opts ? *opts : balloon_stability_defaults();
  if (o.points < 8 || o.points > 400 || max < 1 || !(shot->l0 > 0.0) || !(shot->pe > 0.0)) return BALLOON_EINVAL;
  if (o.method != BALLOON_SPECTRUM_LEADING && o.method != BALLOON_SPECTRUM_ALL) return BALLOON_EINVAL;
  if (!(o.tol >= 0.0) || o.resolutions < 1 || o.resolutions > 2 || o.max_points > 400) return BALLOON_EINVAL;
  if (o.threads < 0 || o.threads > 2) return BALLOON_EINVAL;
  /* resolutions N, 1.5 N, 2.25 N, …: the first whose eigenvalues the next
   * confirms to o.tol (or the first, with tol 0), its errors from the next */
  grid g[2] = {{0}, {0}};
  discrete d[2] = {{0}, {0}};
  eigs e[2] = {{0}, {0}};
  eig *order = NULL;
  double complex *phi = NULL;
  grid_cuts cuts = {0};
  int N = o.points;
  /* the subdomains' ends and the steady balloon, one shot for every resolution */
  int rc = grid_find_cuts(s, shot, &cuts);
  if (rc == BALLOON_OK)
    rc = o.resolutions == 2 ? resolve_two(s, shot, N, N + N / 2, &o, max, ritz_tol, &cuts, g, d, e)
                            : resolve(s, shot, N, &o, max, 1, ritz_tol, &cuts, &g[0], &d[0], &e[0]);
  balloon_spectrum_info in = {0};
  for (int level = 0;; level++) {
    const int N1 = N + N / 2;
    /* (the first two resolve_two's) */
    if (rc == BALLOON_OK && o.resolutions == 2 && level > 0)
      rc = resolve(s, shot, N1, &o, check_count(max), may_become_first(&o, N1), check_tol(&o, N1, ritz_tol), &cuts, &g[1], &d[1],
                   &e[1]);
    free(order);
    free(phi);
    order = NULL;
    phi = NULL;
    if (rc == BALLOON_OK && (!(order = malloc(sizeof *order * (size_t)e[0].count)) ||
                             !(phi = malloc(sizeof *phi * 3 * (size_t)g[0].nl))))
      rc = BALLOON_ENOMEM;
    if (rc != BALLOON_OK) break;
    const int m = d[0].m;
    for (int k = 0; k < e[0].count; k++) order[k] = (eig){e[0].wr[k], e[0].wi[k], k};
    qsort(order, (size_t)e[0].count, sizeof *order, by_modulus);
    balloon_modes_free(modes, in.count);
    in = (balloon_spectrum_info){.leading = -1, .max_re = -INFINITY, .shape_points = g[0].nl, .points = N};
    double worst = 0.0;
    for (int k = 0; k < e[0].count && in.count < max && rc == BALLOON_OK; k++) {
      balloon_mode *md = &modes[in.count++];
      memset(md, 0, sizeof *md);
      md->re = order[k].re;
      md->im = order[k].im;
      double err = o.resolutions == 2 ? INFINITY : 0.0;
      for (int j = 0; j < e[1].count; j++) err = fmin(err, hypot(e[1].wr[j] - md->re, e[1].wi[j] - md->im));
      md->error = fmax(err, e[0].err[order[k].index]);
      worst = fmax(worst, md->error / (1.0 + hypot(md->re, md->im)));
      if (o.shapes && !(md->shape = malloc(sizeof(double) * 7 * (size_t)g[0].nl))) rc = BALLOON_ENOMEM;
      discrete_expand(&d[0], &g[0], e[0].U + (size_t)m * order[k].index, phi);
      classify(&g[0], phi, md, md->shape);
      in.max_re = fmax(in.max_re, md->re);
      md->growing = md->re > o.unstable_tol && md->re > md->error;
      if (md->growing) {
        if (in.leading < 0 || md->re > modes[in.leading].re) in.leading = in.count - 1;
        in.unstable++;
      }
      if (!balloon_mode_resolved(md)) in.unresolved++;
    }
    in.stable = in.unstable == 0 && in.unresolved == 0;
    if (rc != BALLOON_OK || !(o.tol > 0.0) || o.resolutions == 1 || worst <= o.tol || !may_become_first(&o, N1)) break;
    /* the finer resolution becomes the first */
    eigs_free(&e[0]);
    discrete_free(&d[0]);
    grid_free(&g[0]);
    e[0] = e[1];
    d[0] = d[1];
    g[0] = g[1];
    memset(&e[1], 0, sizeof e[1]);
    memset(&d[1], 0, sizeof d[1]);
    memset(&g[1], 0, sizeof g[1]);
    N = N1;
  }
  if (rc != BALLOON_OK) balloon_modes_free(modes, in.count);
  else if (info) *info = in;
  free(order);
  free(phi);
  for (int r = 0; r < 2; r++) {
    eigs_free(&e[r]);
    discrete_free(&d[r]);
    grid_free(&g[r]);
  }
  grid_cuts_free(&cuts);
  return rc;
}
