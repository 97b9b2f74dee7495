/* hopf_form.c — the critical pair of a banded ODE Jacobian and the cubic
 * coefficient of its Hopf normal form (hopf_form.h), from differences of
 * the exact Jacobian along the mode. */
#include "hopf_form.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

extern void zgbtrf_(const int *m, const int *n, const int *kl, const int *ku, double complex *ab, const int *ldab,
                    int *ipiv, int *info);
extern void zgbtrs_(const char *trans, const int *n, const int *kl, const int *ku, const int *nrhs,
                    const double complex *ab, const int *ldab, const int *ipiv, double complex *b, const int *ldb,
                    int *info);

/* a band matrix in LAPACK's factor layout: entry (i, j) at ab[off + i − j + j ldab] */
typedef struct {
  int n, kl, ku, ldab, off;
} band;

/* out = A x, A real banded, x complex */
static void band_mv(const band *b, const double *A, const double complex *x, double complex *out)
{
  for (int i = 0; i < b->n; i++) {
    double complex s = 0.0;
    const int j0 = i - b->kl > 0 ? i - b->kl : 0, j1 = i + b->ku < b->n - 1 ? i + b->ku : b->n - 1;
    for (int j = j0; j <= j1; j++) s += A[b->off + i - j + (size_t)j * b->ldab] * x[j];
    out[i] = s;
  }
}

/* A − z I in complex band storage, factored into M, ipiv */
static int factor_shifted(const band *b, const double *A, double complex z, double complex *M, int *ipiv)
{
  const size_t len = (size_t)b->ldab * b->n;
  for (size_t k = 0; k < len; k++) M[k] = A[k];
  for (int j = 0; j < b->n; j++) M[b->off + (size_t)j * b->ldab] -= z;
  int info = 0;
  zgbtrf_(&b->n, &b->n, &b->kl, &b->ku, M, &b->ldab, ipiv, &info);
  return info == 0 ? HOPF_OK : HOPF_ESINGULAR;
}

static int solve(const band *b, const char *trans, const double complex *M, const int *ipiv, double complex *x)
{
  int info = 0, one = 1;
  zgbtrs_(trans, &b->n, &b->kl, &b->ku, &one, M, &b->ldab, ipiv, x, &b->n, &info);
  for (int i = 0; i < b->n; i++)
    if (!isfinite(creal(x[i])) || !isfinite(cimag(x[i]))) return HOPF_ESINGULAR;
  return info == 0 ? HOPF_OK : HOPF_ESINGULAR;
}

static double complex dot(int n, const double complex *a, const double complex *b)   /* aᴴ b */
{
  double complex s = 0.0;
  for (int i = 0; i < n; i++) s += conj(a[i]) * b[i];
  return s;
}

static void scale(int n, double complex *x, double complex f)
{
  for (int i = 0; i < n; i++) x[i] *= f;
}

/* The pair: three inverse iterations at the guess, then the shift moved
 * by Newton's step for σ, σ += xᴴx / xᴴ(A − σ)⁻¹x, until it stops moving
 * (quadratic). */
static int eigenpair(const band *b, const double *A, double complex guess, double complex *M, int *ipiv,
                     double complex *x, double complex *sigma)
{
  const int n = b->n;
  for (int i = 0; i < n; i++) x[i] = 1.0 + 0.3 * sin(1.0 + i) + I * cos(0.7 * i);
  double complex s = guess;
  int rc = factor_shifted(b, A, s, M, ipiv);
  for (int it = 0; rc == HOPF_OK && it < 3; it++) {
    rc = solve(b, "N", M, ipiv, x);
    if (rc == HOPF_OK) scale(n, x, 1.0 / sqrt(creal(dot(n, x, x))));
  }
  double complex *z = malloc(sizeof *z * (size_t)n);
  if (!z) return HOPF_ENOMEM;
  int converged = 0;
  double last = INFINITY;
  for (int it = 0; rc == HOPF_OK && it < 40 && !converged; it++) {
    rc = factor_shifted(b, A, s, M, ipiv);
    if (rc != HOPF_OK) break;
    memcpy(z, x, sizeof *z * (size_t)n);
    rc = solve(b, "N", M, ipiv, z);
    if (rc != HOPF_OK) break;
    const double complex step = dot(n, x, x) / dot(n, x, z);
    s += step;
    memcpy(x, z, sizeof *z * (size_t)n);
    scale(n, x, 1.0 / sqrt(creal(dot(n, x, x))));
    /* converged, or at the round-off floor (A's entries grow as N²): small and no longer falling */
    const double size = cabs(step) / (1.0 + cabs(s));
    converged = size <= 1e-13 || (size <= 1e-9 && size > 0.3 * last);
    last = size;
  }
  free(z);
  if (rc != HOPF_OK) return rc;
  if (!converged) return HOPF_ENOCONV;
  *sigma = s;
  /* factored just beside σ (exactly at it a pivot may vanish), for the left vector */
  return factor_shifted(b, A, s + 1e-10 * (1.0 + cabs(s)), M, ipiv);
}

/* the Jacobians along the differences' directions d_k at ±step */
typedef struct {
  double *J0;               /* at y0 */
  double *Jp[4], *Jm[4];    /* at y0 ± step d_k: d = a, b, a + b, a − b (q = a + i b) */
  double step;
} jacobians;

static int jacobians_at(const hopf_system *sys, const band *b, const double *y0, const double complex *q, double step,
                        jacobians *J, double *y)
{
  const int n = b->n;
  J->step = step;
  for (int k = 0; k < 4; k++)
    for (int sign = 1; sign >= -1; sign -= 2) {
      for (int i = 0; i < n; i++) {
        const double a = creal(q[i]), bb = cimag(q[i]);
        const double d = k == 0 ? a : k == 1 ? bb : k == 2 ? a + bb : a - bb;
        y[i] = y0[i] + sign * step * d;
      }
      double *ab = sign > 0 ? J->Jp[k] : J->Jm[k];
      if (sys->jacobian(sys->ctx, y, ab, b->ldab, b->off) != 0) return HOPF_EJAC;
    }
  return HOPF_OK;
}

/* out = (J(y0 + εd) − J(y0 − εd)) w / (2ε) ≈ B(d, w), or with second,
 * (J(y0 + εd) − 2 J(y0) + J(y0 − εd)) w / ε² ≈ C(d, d, w) */
static void difference(const band *b, const jacobians *J, int k, int second, const double complex *w,
                       double complex *out, double complex *tmp)
{
  const int n = b->n;
  const double e = J->step;
  band_mv(b, J->Jp[k], w, out);
  band_mv(b, J->Jm[k], w, tmp);
  if (!second) {
    for (int i = 0; i < n; i++) out[i] = (out[i] - tmp[i]) / (2.0 * e);
    return;
  }
  for (int i = 0; i < n; i++) out[i] += tmp[i];
  band_mv(b, J->J0, w, tmp);
  for (int i = 0; i < n; i++) out[i] = (out[i] - 2.0 * tmp[i]) / (e * e);
}

/* B(q, w) (conjugate: B(q̄, w)) into out */
static void bilinear(const band *b, const jacobians *J, int conjugate, const double complex *w, double complex *out,
                     double complex *t1, double complex *t2)
{
  difference(b, J, 0, 0, w, out, t2);
  difference(b, J, 1, 0, w, t1, t2);
  const double complex f = conjugate ? -I : I;
  for (int i = 0; i < b->n; i++) out[i] += f * t1[i];
}

/* c1 at one step of the differences */
static int cubic_coefficient(const band *b, const jacobians *J, double complex sigma, const double complex *q,
                             const double complex *p, double complex *M, int *ipiv, double complex *work,
                             double complex *c1)
{
  const int n = b->n;
  double complex *qb = work, *Bqq = work + n, *Bqqb = work + 2 * n, *h20 = work + 3 * n, *h11 = work + 4 * n;
  double complex *sum = work + 5 * n, *t1 = work + 6 * n, *t2 = work + 7 * n, *t3 = work + 8 * n;
  for (int i = 0; i < n; i++) qb[i] = conj(q[i]);
  bilinear(b, J, 0, q, Bqq, t1, t2);
  bilinear(b, J, 0, qb, Bqqb, t1, t2);
  /* h20 = (2σ − A)⁻¹ B(q, q) = −(A − 2σ)⁻¹ B(q, q); h11 likewise at 2 Re σ */
  int rc = factor_shifted(b, J->J0, 2.0 * sigma, M, ipiv);
  for (int i = 0; i < n; i++) h20[i] = -Bqq[i];
  if (rc == HOPF_OK) rc = solve(b, "N", M, ipiv, h20);
  if (rc == HOPF_OK) rc = factor_shifted(b, J->J0, 2.0 * creal(sigma), M, ipiv);
  for (int i = 0; i < n; i++) h11[i] = -creal(Bqqb[i]);   /* (B(q, q̄) is real) */
  if (rc == HOPF_OK) rc = solve(b, "N", M, ipiv, h11);
  if (rc != HOPF_OK) return rc;
  /* C(q, q, q̄) = C(a, a, q̄) − C(b, b, q̄) + 2i C(a, b, q̄),
   * C(a, b, w) = (C(a + b, a + b, w) − C(a − b, a − b, w)) / 4 */
  difference(b, J, 0, 1, qb, sum, t3);
  difference(b, J, 1, 1, qb, t1, t3);
  for (int i = 0; i < n; i++) sum[i] -= t1[i];
  difference(b, J, 2, 1, qb, t1, t3);
  difference(b, J, 3, 1, qb, t2, t3);
  for (int i = 0; i < n; i++) sum[i] += 0.5 * I * (t1[i] - t2[i]);
  bilinear(b, J, 1, h20, t1, t2, t3);
  for (int i = 0; i < n; i++) sum[i] += t1[i];
  bilinear(b, J, 0, h11, t1, t2, t3);
  for (int i = 0; i < n; i++) sum[i] += 2.0 * t1[i];
  *c1 = 0.5 * dot(n, p, sum);
  return HOPF_OK;
}

void hopf_form_free(hopf_form *h)
{
  if (!h) return;
  free(h->q);
  free(h->p);
  h->q = h->p = NULL;
}

int hopf_form_at(const hopf_system *sys, const double *y0, double complex guess, hopf_form *out)
{
  memset(out, 0, sizeof *out);
  const int n = sys->n;
  band b = {n, sys->kl, sys->ku, 2 * sys->kl + sys->ku + 1, sys->kl + sys->ku};
  const size_t len = (size_t)b.ldab * n;
  jacobians J;
  double *store = calloc(len * 9, sizeof(double)), *y = malloc(sizeof(double) * (size_t)n);
  double complex *M = malloc(sizeof *M * len), *work = malloc(sizeof *work * 9 * (size_t)n);
  int *ipiv = malloc(sizeof(int) * (size_t)n);
  out->q = malloc(sizeof *out->q * (size_t)n);
  out->p = malloc(sizeof *out->p * (size_t)n);
  int rc = HOPF_ENOMEM;
  if (!store || !y || !M || !work || !ipiv || !out->q || !out->p) goto done;
  J.J0 = store;   /* (one set of differences at a time: 9 bands, not 17) */
  for (int k = 0; k < 4; k++) {
    J.Jp[k] = store + len * (1 + 2 * k);
    J.Jm[k] = store + len * (2 + 2 * k);
  }
  rc = sys->jacobian(sys->ctx, y0, store, b.ldab, b.off) == 0 ? HOPF_OK : HOPF_EJAC;
  if (rc != HOPF_OK) goto done;
  double complex sigma;
  if (cimag(guess) < 0.0) guess = conj(guess);
  rc = eigenpair(&b, store, guess, M, ipiv, out->q, &sigma);
  if (rc != HOPF_OK) goto done;
  /* the residual, and the left vector: (A − σ)ᴴ p = 0 by two solves */
  double complex *Aq = work;
  band_mv(&b, store, out->q, Aq);
  double res = 0.0, qn = 0.0, an = 0.0;
  for (int i = 0; i < n; i++) {
    res += pow(cabs(Aq[i] - sigma * out->q[i]), 2);
    qn += pow(cabs(out->q[i]), 2);
  }
  for (size_t k = 0; k < len; k++) an = fmax(an, fabs(store[k]));
  out->residual = sqrt(res / qn) / (an > 0.0 ? an : 1.0);
  for (int i = 0; i < n; i++) out->p[i] = out->q[i];
  for (int it = 0; rc == HOPF_OK && it < 2; it++) {
    rc = solve(&b, "C", M, ipiv, out->p);
    if (rc == HOPF_OK) scale(n, out->p, 1.0 / sqrt(creal(dot(n, out->p, out->p))));
  }
  if (rc != HOPF_OK) goto done;
  /* q of size ½ (the motion 2 Re(z q) has size |z|), pᴴ q = 1 */
  const double size = sys->size(sys->ctx, out->q);
  if (!(size > 0.0)) {
    rc = HOPF_ESINGULAR;
    goto done;
  }
  scale(n, out->q, 0.5 / size);
  const double complex pq = dot(n, out->p, out->q);
  if (cabs(pq) == 0.0) {
    rc = HOPF_ESINGULAR;
    goto done;
  }
  scale(n, out->p, 1.0 / conj(pq));
  out->sigma = sigma;
  const double eps = sys->eps > 0.0 ? sys->eps : 1e-3;
  double complex c1[2];
  for (int s = 0; s < 2 && rc == HOPF_OK; s++) {
    rc = jacobians_at(sys, &b, y0, out->q, eps * (1 + s), &J, y);
    if (rc == HOPF_OK) rc = cubic_coefficient(&b, &J, sigma, out->q, out->p, M, ipiv, work, &c1[s]);
  }
  if (rc != HOPF_OK) goto done;
  out->c1 = c1[0] + (c1[0] - c1[1]) / 3.0;
  out->c1_error = cabs(c1[0] - c1[1]) / 3.0;
done:
  free(store);
  free(y);
  free(M);
  free(work);
  free(ipiv);
  if (rc != HOPF_OK) hopf_form_free(out);
  return rc;
}
