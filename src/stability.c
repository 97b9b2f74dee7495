/* stability.c — the spectrum of a steady drag-free balloon's small motions
 * by Chebyshev collocation (see stability.h; docs/stability.md). */
#include "balloon/stability.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "rhs.h"

static const double pi = 3.14159265358979323846;

/* LAPACK (Debian's liblapack): the eigenvalues (and right eigenvectors) of a general matrix */
extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr,
                   double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr, double *work,
                   const int *lwork, int *info);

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
  balloon_stability_opts o = {32, 1e-7};
  return o;
}

/* The steady balloon at the Chebyshev points s_j = l0 (1 − cos(jπ/N))/2,
 * j = 0..N: its unit tangent t and the 3 × 3 stiffness A = g I + (p' − g) t tᵀ,
 * the state integrated from point to point (each segment from the last). */
typedef struct {
  int N;
  double *t, *A;            /* 3 (N + 1); 9 (N + 1) */
} steady;

static void steady_free(steady *b)
{
  free(b->t);
  free(b->A);
}

static int steady_at_points(balloon_solver *sv, const balloon_shot *shot, int N, steady *b)
{
  const balloon_model *m = balloon_solver_model(sv);
  balloon_shooter *sh = balloon_solver_shooter(sv);
  b->N = N;
  b->t = malloc(sizeof(double) * 3 * (size_t)(N + 1));
  b->A = malloc(sizeof(double) * 9 * (size_t)(N + 1));
  if (!b->t || !b->A) return BALLOON_ENOMEM;
  /* p, t and λ of a state as the shots' right-hand side has them (rhs.c) */
  balloon_rhs rhs = {.model = m, .mat = balloon_model_material(m, shot->pe)};
  double y[6], dy[3][6], s_prev = 0.0;
  balloon_launch_state(m, shot, y, dy);
  for (int j = 0; j <= N; j++) {
    const double s_j = 0.5 * shot->l0 * (1.0 - cos(pi * j / N));
    if (j > 0) {
      balloon_segment_result seg;
      const int st = balloon_shoot_segment(sh, shot->pe, y, s_j - s_prev, 0, NULL, NULL, &seg);
      if (st != BALLOON_OK) return st;
      memcpy(y, seg.y, sizeof y);
    }
    s_prev = s_j;
    balloon_local loc;
    const int rc = balloon_rhs_eval(&rhs, y, &loc, NULL);
    if (rc != BALLOON_OK) return rc;
    const double g = loc.p / loc.st.lambda, dp = 1.0 / loc.st.dp;   /* p'(λ) = 1/(∂λ/∂p) */
    if (!isfinite(dp)) return BALLOON_EINVAL;
    double *t = b->t + 3 * j, *A = b->A + 9 * j;
    for (int a = 0; a < 3; a++) t[a] = loc.t[a];
    for (int a = 0; a < 3; a++)
      for (int c = 0; c < 3; c++) A[a + 3 * c] = (a == c ? g : 0.0) + (dp - g) * t[a] * t[c];
  }
  return BALLOON_OK;
}

/* Chebyshev differentiation on [0, l0] at s_j (Trefethen's cheb, mapped:
 * s = l0 (1 − x)/2, d/ds = −(2/l0) d/dx), (N + 1)², column-major. */
static double *cheb(int N, double l0)
{
  const int n = N + 1;
  double *D = calloc((size_t)n * n, sizeof(double));
  if (!D) return NULL;
  for (int i = 0; i < n; i++) {
    const double xi = cos(pi * i / N), ci = (i == 0 || i == N) ? 2.0 : 1.0;
    double row = 0.0;
    for (int j = 0; j < n; j++) {
      if (i == j) continue;
      const double xj = cos(pi * j / N), cj = (j == 0 || j == N) ? 2.0 : 1.0;
      const double d = ci / cj * (((i + j) % 2) ? -1.0 : 1.0) / (xi - xj);
      D[i + n * j] = d;
      row += d;
    }
    D[i + n * i] = -row;   /* rows sum to zero: the derivative of a constant */
  }
  for (int k = 0; k < n * n; k++) D[k] *= -2.0 / l0;
  return D;
}

/* The companion matrix [[0, I], [K, −G]] of σ² φ + σ G φ − K φ = 0,
 * K = D (A ⊙ D φ) + P φ on the interior points (φ = 0 at both ends);
 * 2m × 2m, m = 3(N − 1), column-major. */
static double *companion(const steady *b, const double *D, int *size)
{
  const int N = b->N, n = N + 1, m = 3 * (N - 1), M2 = 2 * m;
  double *C = calloc((size_t)M2 * M2, sizeof(double));
  if (!C) return NULL;
  /* DA[i, k] = D_ik A_k (a 3 × 3 block per pair), then K = DA · D */
  for (int i = 1; i < N; i++)
    for (int j = 1; j < N; j++)
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) {
          double sum = 0.0;
          for (int k = 0; k < n; k++) sum += D[i + n * k] * b->A[9 * k + a + 3 * c] * D[k + n * j];
          const int row = 3 * (i - 1) + a, col = 3 * (j - 1) + c;
          C[(m + row) + (size_t)M2 * col] = sum + (row == col && a < 2 ? 1.0 : 0.0);
        }
  for (int r = 0; r < m; r++) C[r + (size_t)M2 * (m + r)] = 1.0;   /* σ φ */
  for (int i = 1; i < N; i++) {   /* −G: G φ = 2 e_z × φ = 2 (−φ_y, φ_x, 0) */
    const int x = 3 * (i - 1), y = x + 1;
    C[(m + x) + (size_t)M2 * (m + y)] = 2.0;
    C[(m + y) + (size_t)M2 * (m + x)] = -2.0;
  }
  *size = M2;
  return C;
}

/* The eigenvalues of the N-point discretisation (and, with V, the right
 * eigenvectors): 0 or a status. */
static int eigen(const steady *b, double l0, double *wr, double *wi, double *V)
{
  const int N = b->N;
  double *D = cheb(N, l0);
  int M2 = 0;
  double *C = D ? companion(b, D, &M2) : NULL;
  free(D);
  if (!C) return BALLOON_ENOMEM;
  int info = 0, lwork = -1, one = 1;
  double q;
  dgeev_("N", V ? "V" : "N", &M2, C, &M2, wr, wi, NULL, &one, V, V ? &M2 : &one, &q, &lwork, &info);
  lwork = (int)q;
  double *work = malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1));
  if (!work) {
    free(C);
    return BALLOON_ENOMEM;
  }
  dgeev_("N", V ? "V" : "N", &M2, C, &M2, wr, wi, NULL, &one, V, V ? &M2 : &one, work, &lwork, &info);
  free(work);
  free(C);
  return info == 0 ? BALLOON_OK : BALLOON_ENOCONV;
}

/* what mode (its eigenvector column(s) at index e) moves, and its nodes */
static void classify(const steady *b, const double *V, int M2, const double *wi, int e, balloon_mode *md)
{
  const int N = b->N;
  /* φ at the interior points: column e (+ i column e + 1 for the first of a pair) */
  const int pair = wi[e] != 0.0;
  const int re_col = pair && e > 0 && wi[e] < 0.0 && wi[e - 1] > 0.0 ? e - 1 : e;
  const double sign = pair && re_col != e ? -1.0 : 1.0;
  double energy[3] = {0.0, 0.0, 0.0};   /* in-plane, out-of-plane, axial */
  double complex *phi = malloc(sizeof(double complex) * 3 * (size_t)(N - 1));
  if (!phi) return;
  for (int i = 1; i < N; i++)
    for (int a = 0; a < 3; a++) {
      const int r = 3 * (i - 1) + a;
      phi[r] = V[r + (size_t)M2 * re_col] + (pair ? sign * I * V[r + (size_t)M2 * (re_col + 1)] : 0.0);
    }
  /* in-plane: ⊥ t in the plane of t and ẑ × … — taken as the part ⊥ t
   * and ⊥ e_y; out-of-plane: e_y's; axial: t's */
  for (int i = 1; i < N; i++) {
    const double *t = b->t + 3 * i;
    const double complex *f = phi + 3 * (i - 1);
    const double complex along = t[0] * f[0] + t[1] * f[1] + t[2] * f[2];
    const double ax = creal(along * conj(along)), out = creal(f[1] * conj(f[1]));
    const double all = creal(f[0] * conj(f[0]) + f[1] * conj(f[1]) + f[2] * conj(f[2]));
    energy[2] += ax;
    energy[1] += out;
    energy[0] += fmax(0.0, all - ax - out);
  }
  md->kind = energy[2] >= energy[0] && energy[2] >= energy[1] ? BALLOON_MODE_AXIAL
           : energy[1] > energy[0] ? BALLOON_MODE_OUT_OF_PLANE : BALLOON_MODE_IN_PLANE;
  /* nodes: sign changes of the main component's real part, its phase
   * turned so the largest value is real; the component at point i + 1
   * overwrites φ_x there (read no more) */
  double complex big = 0.0;
  const int np = N - 1;
  for (int i = 0; i < np; i++) {
    const double *t = b->t + 3 * (i + 1);
    double complex *f = phi + 3 * i;
    const double complex c = md->kind == BALLOON_MODE_AXIAL ? t[0] * f[0] + t[1] * f[1] + t[2] * f[2]
                           : md->kind == BALLOON_MODE_OUT_OF_PLANE ? f[1] : f[0] * t[2] - f[2] * t[0];
    if (cabs(c) > cabs(big)) big = c;
    f[0] = c;
  }
  const double complex turn = big != 0.0 ? conj(big) / cabs(big) : 1.0;
  int nodes = 0;
  double last = 0.0;
  for (int i = 0; i < np; i++) {
    const double v = creal(phi[3 * i] * turn);
    if (fabs(v) < 1e-6 * cabs(big)) continue;
    if (last != 0.0 && (v > 0.0) != (last > 0.0)) nodes++;
    last = v;
  }
  md->nodes = nodes;
  free(phi);
}

typedef struct { double re, im; int index; } eig;

static int by_modulus(const void *a, const void *b)
{
  const eig *x = a, *y = b;
  const double mx = hypot(x->re, x->im), my = hypot(y->re, y->im);
  if (mx != my) return (mx > my) - (mx < my);
  if (x->im != y->im) return (x->im > y->im) - (x->im < y->im);
  return (x->re > y->re) - (x->re < y->re);
}

int balloon_spectrum(balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *opts,
                     balloon_mode *modes, int max, balloon_spectrum_info *info)
{
  const balloon_stability_opts o = opts ? *opts : balloon_stability_defaults();
  const balloon_model *m = balloon_solver_model(s);
  if (o.points < 8 || o.points > 400 || max < 1 || !(shot->l0 > 0.0) || !(shot->pe > 0.0)) return BALLOON_EINVAL;
  if (m->dn != 0.0 || m->b != 0.0) return BALLOON_EINVAL;   /* drag and softening: not yet */
  const int Ns[2] = {o.points, o.points + o.points / 2};
  steady b[2] = {{0}, {0}};
  double *wr[2] = {NULL, NULL}, *wi[2] = {NULL, NULL}, *V = NULL;
  eig *order = NULL;
  int rc = BALLOON_OK;
  for (int r = 0; r < 2 && rc == BALLOON_OK; r++) {
    const int M2 = 6 * (Ns[r] - 1);
    wr[r] = malloc(sizeof(double) * (size_t)M2);
    wi[r] = malloc(sizeof(double) * (size_t)M2);
    if (r == 0) V = malloc(sizeof(double) * (size_t)M2 * M2);
    if (!wr[r] || !wi[r] || (r == 0 && !V)) rc = BALLOON_ENOMEM;
    if (rc == BALLOON_OK) rc = steady_at_points(s, shot, Ns[r], &b[r]);
    if (rc == BALLOON_OK) rc = eigen(&b[r], shot->l0, wr[r], wi[r], r == 0 ? V : NULL);
  }
  const int M2 = 6 * (Ns[0] - 1), M2b = 6 * (Ns[1] - 1);
  if (rc == BALLOON_OK && !(order = malloc(sizeof *order * (size_t)M2))) rc = BALLOON_ENOMEM;
  if (rc == BALLOON_OK) {
    for (int k = 0; k < M2; k++) order[k] = (eig){wr[0][k], wi[0][k], k};
    qsort(order, (size_t)M2, sizeof *order, by_modulus);
    balloon_spectrum_info in = {.leading = -1, .max_re = -INFINITY};
    for (int k = 0; k < M2 && in.count < max; k++) {
      balloon_mode *md = &modes[in.count++];
      md->re = order[k].re;
      md->im = order[k].im;
      double err = INFINITY;
      for (int j = 0; j < M2b; j++) err = fmin(err, hypot(wr[1][j] - md->re, wi[1][j] - md->im));
      md->error = err;
      classify(&b[0], V, M2, wi[0], order[k].index, md);
      in.max_re = fmax(in.max_re, md->re);
      md->growing = md->re > o.unstable_tol && md->re > md->error;
      if (md->growing) {
        if (in.leading < 0 || md->re > modes[in.leading].re) in.leading = in.count - 1;
        in.unstable++;
      }
      if (!(md->error <= 1e-6 * (1.0 + hypot(md->re, md->im)))) in.unresolved++;
    }
    in.stable = in.unstable == 0 && in.unresolved == 0;
    if (info) *info = in;
  }
  free(order);
  free(V);
  for (int r = 0; r < 2; r++) {
    free(wr[r]);
    free(wi[r]);
    steady_free(&b[r]);
  }
  return rc;
}
