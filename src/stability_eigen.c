/* stability_eigen.c — the eigenvalues of the discrete quadratic problem
 * σ² φ + σ Gp φ − K φ = 0 (stability_internal.h): all of them from its
 * companion matrix by LAPACK's dgeev, or those nearest σ = 0 by
 * shift-invert Arnoldi (the companion's inverse applied by one LU of K). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "stability_internal.h"

/* LAPACK (Debian's liblapack) */
extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr,
                   double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr, double *work,
                   const int *lwork, int *info);
extern void dhseqr_(const char *job, const char *compz, const int *n, const int *ilo, const int *ihi, double *h,
                    const int *ldh, double *wr, double *wi, double *z, const int *ldz, double *work, const int *lwork,
                    int *info);
extern void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);

void eigs_free(eigs *e)
{
  free(e->wr);
  free(e->wi);
  free(e->err);
  free(e->U);
  memset(e, 0, sizeof *e);
}

static int eigs_alloc(eigs *e, int count, int m, int vectors)
{
  e->count = count;
  e->wr = malloc(sizeof(double) * (size_t)count);
  e->wi = malloc(sizeof(double) * (size_t)count);
  e->err = calloc((size_t)count, sizeof(double));
  e->U = vectors ? malloc(sizeof(double complex) * (size_t)m * count) : NULL;
  return e->wr && e->wi && e->err && (!vectors || e->U) ? BALLOON_OK : BALLOON_ENOMEM;
}

/* dgeev of a general n × n matrix (overwritten); V (n × n, dgeev's layout:
 * a complex pair as its real and imaginary columns) if not NULL */
static int dense_eigen(double *Amat, int n, double *wr, double *wi, double *V)
{
  int info = 0, lwork = -1, one = 1;
  double q;
  dgeev_("N", V ? "V" : "N", &n, Amat, &n, wr, wi, NULL, &one, V, V ? &n : &one, &q, &lwork, &info);
  lwork = (int)q;
  double *work = malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1));
  if (!work) return BALLOON_ENOMEM;
  dgeev_("N", V ? "V" : "N", &n, Amat, &n, wr, wi, NULL, &one, V, V ? &n : &one, work, &lwork, &info);
  free(work);
  return info == 0 ? BALLOON_OK : BALLOON_ENOCONV;
}

/* the eigenvalues of an upper Hessenberg n × n matrix (overwritten): dhseqr */
static int hessenberg_eigen(double *Hm, int n, double *wr, double *wi)
{
  int info = 0, lwork = -1, one = 1;
  double q, z = 0.0;
  dhseqr_("E", "N", &n, &one, &n, Hm, &n, wr, wi, &z, &one, &q, &lwork, &info);
  lwork = (int)q > n ? (int)q : n;
  double *work = malloc(sizeof(double) * (size_t)lwork);
  if (!work) return BALLOON_ENOMEM;
  dhseqr_("E", "N", &n, &one, &n, Hm, &n, wr, wi, &z, &one, work, &lwork, &info);
  free(work);
  return info == 0 ? BALLOON_OK : BALLOON_ENOCONV;
}

/* Every eigenvalue: the companion matrix [[0, I], [K, −Gp]] by dgeev. */
int all_eigen(const discrete *d, int vectors, eigs *e)
{
  const int m = d->m, M2 = 2 * m;
  double *C = calloc((size_t)M2 * M2, sizeof(double));
  double *V = vectors ? malloc(sizeof(double) * (size_t)M2 * M2) : NULL;
  int rc = C && (!vectors || V) ? eigs_alloc(e, M2, m, vectors) : BALLOON_ENOMEM;
  if (rc == BALLOON_OK) {
    for (int c = 0; c < m; c++) {
      for (int r = 0; r < m; r++) C[(m + r) + (size_t)M2 * c] = d->K[r + (size_t)m * c];
      C[c + (size_t)M2 * (m + c)] = 1.0;
    }
    for (int i = 0; i < m / 3; i++)
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) C[(m + 3 * i + a) + (size_t)M2 * (m + 3 * i + c)] = -d->Gp[9 * i + a + 3 * c];
    rc = dense_eigen(C, M2, e->wr, e->wi, V);
  }
  if (rc == BALLOON_OK && vectors)
    for (int j = 0; j < M2; j++) {
      const int pair = e->wi[j] != 0.0, first = pair && e->wi[j] > 0.0;
      const int re_col = pair && !first ? j - 1 : j;
      const double sign = pair && !first ? -1.0 : 1.0;
      for (int r = 0; r < m; r++)
        e->U[r + (size_t)m * j] = V[r + (size_t)M2 * re_col] + (pair ? sign * I * V[r + (size_t)M2 * (re_col + 1)] : 0.0);
    }
  free(C);
  free(V);
  return rc;
}

/* The shift-invert operator x = (C − τ)⁻¹ b of the companion C:
 *   x1 = (K − τ Gp − τ²)⁻¹ (b2 + (Gp + τ) b1),  x2 = b1 + τ x1. */
typedef struct {
  const discrete *d;
  double tau;
  double *LU;
  int *piv;
} shift_invert;

static int shift_invert_factor(shift_invert *op)
{
  const int m = op->d->m;
  memcpy(op->LU, op->d->K, sizeof(double) * (size_t)m * m);
  const double t = op->tau;
  for (int i = 0; i < m / 3; i++)
    for (int a = 0; a < 3; a++)
      for (int c = 0; c < 3; c++)
        op->LU[(3 * i + a) + (size_t)m * (3 * i + c)] -= t * op->d->Gp[9 * i + a + 3 * c] + (a == c ? t * t : 0.0);
  int info = 0;
  dgetrf_(&m, &m, op->LU, &m, op->piv, &info);
  return info;
}

/* (AVX2 where the machine has it, chosen when the program loads: its
 * loops are axpys, so each element is the same product and difference
 * either way, to the last bit) */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
static void shift_invert_apply(const shift_invert *op, const double *b, double *x)
{
  const int m = op->d->m;
  const double *b1 = b, *b2 = b + m;
  double *x1 = x, *x2 = x + m;
  for (int i = 0; i < m / 3; i++)
    for (int a = 0; a < 3; a++) {
      double sum = b2[3 * i + a] + op->tau * b1[3 * i + a];
      for (int c = 0; c < 3; c++) sum += op->d->Gp[9 * i + a + 3 * c] * b1[3 * i + c];
      x1[3 * i + a] = sum;
    }
  /* P L U x1 = rhs by hand (dgetrs's general dtrsm is slow for one column) */
  const double *LU = op->LU;
  for (int r = 0; r < m; r++) {
    const int p = op->piv[r] - 1;
    if (p != r) {
      const double t = x1[r];
      x1[r] = x1[p];
      x1[p] = t;
    }
  }
  for (int c = 0; c < m; c++) {            /* L, unit lower, by columns */
    const double xc = x1[c], *col = LU + (size_t)m * c;
    for (int r = c + 1; r < m; r++) x1[r] -= col[r] * xc;
  }
  for (int c = m - 1; c >= 0; c--) {       /* U, by columns */
    const double *col = LU + (size_t)m * c;
    x1[c] /= col[c];
    const double xc = x1[c];
    for (int r = 0; r < c; r++) x1[r] -= col[r] * xc;
  }
  for (int r = 0; r < m; r++) x2[r] = b1[r] + op->tau * x1[r];
}

/* k steps of Arnoldi on op (dimension n = 2m), re-orthogonalised
 * (classical Gram–Schmidt twice): V (n × (k + 1)), H ((k + 1) × k); w
 * (n) and h (k + 1) are scratch.  Returns the steps taken (fewer at an
 * invariant subspace). */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))   /* (as shift_invert_apply) */
#endif
static int arnoldi(const shift_invert *op, int n, int k, double *V, double *H, double *w, double *h)
{
  double nv = 0.0;
  for (int r = 0; r < n; r++) {   /* a fixed start: every component, no symmetry */
    V[r] = 1.0 + 0.5 * sin(1.0 + 7.3 * r);
    nv += V[r] * V[r];
  }
  for (int r = 0; r < n; r++) V[r] /= sqrt(nv);
  for (int j = 0; j < k; j++) {
    double *Hj = H + (size_t)(k + 1) * j;
    for (int i = 0; i <= k; i++) Hj[i] = 0.0;
    shift_invert_apply(op, V + (size_t)n * j, w);
    for (int pass = 0; pass < 2; pass++) {
      for (int i = 0; i <= j; i++) {
        const double *vi = V + (size_t)n * i;
        double dot = 0.0;
        for (int r = 0; r < n; r++) dot += vi[r] * w[r];
        h[i] = dot;
      }
      for (int i = 0; i <= j; i++) {
        const double *vi = V + (size_t)n * i;
        for (int r = 0; r < n; r++) w[r] -= h[i] * vi[r];
        Hj[i] += h[i];
      }
    }
    double nw = 0.0;
    for (int r = 0; r < n; r++) nw += w[r] * w[r];
    nw = sqrt(nw);
    Hj[j + 1] = nw;
    if (!(nw > 1e-14 * fabs(Hj[j]) + 1e-300)) return j + 1;
    for (int r = 0; r < n; r++) V[r + (size_t)n * (j + 1)] = w[r] / nw;
  }
  return k;
}

/* y with (H − θ) y ≈ 0, |y| = 1: inverse iteration (two steps) on the
 * k × k upper Hessenberg H (leading dimension ld), complex Gaussian
 * elimination with partial pivoting between neighbouring rows.  work:
 * k (k + 1) complex, then k ints (the complex first: their alignment). */
static void hessenberg_vector(const double *H, int ld, int k, double complex theta, double complex *y,
                              double complex *work)
{
  double complex *R = work, *mult = work + (size_t)k * k;   /* k × k, column-major; the multipliers */
  int *swapped = (int *)(mult + k);
  for (int j = 0; j < k; j++)
    for (int i = 0; i < k; i++) R[i + (size_t)k * j] = (i <= j + 1 ? H[i + (size_t)ld * j] : 0.0) - (i == j ? theta : 0.0);
  /* eliminate the subdiagonal, row i + 1 against row i */
  for (int i = 0; i + 1 < k; i++) {
    const double complex a = R[i + (size_t)k * i], b = R[(i + 1) + (size_t)k * i];
    swapped[i] = cabs(b) > cabs(a);
    if (swapped[i])
      for (int j = i; j < k; j++) {
        const double complex t = R[i + (size_t)k * j];
        R[i + (size_t)k * j] = R[(i + 1) + (size_t)k * j];
        R[(i + 1) + (size_t)k * j] = t;
      }
    const double complex piv = R[i + (size_t)k * i];
    mult[i] = piv != 0.0 ? R[(i + 1) + (size_t)k * i] / piv : 0.0;
    for (int j = i; j < k; j++) R[(i + 1) + (size_t)k * j] -= mult[i] * R[i + (size_t)k * j];
  }
  const double tiny = 1e-300;
  for (int i = 0; i < k; i++) y[i] = 1.0;
  for (int it = 0; it < 2; it++) {
    for (int i = 0; i + 1 < k; i++) {   /* the row operations on the right side */
      if (swapped[i]) {
        const double complex t = y[i];
        y[i] = y[i + 1];
        y[i + 1] = t;
      }
      y[i + 1] -= mult[i] * y[i];
    }
    for (int i = k - 1; i >= 0; i--) {  /* back substitution */
      double complex sum = y[i];
      for (int j = i + 1; j < k; j++) sum -= R[i + (size_t)k * j] * y[j];
      const double complex d = R[i + (size_t)k * i];
      y[i] = sum / (cabs(d) > tiny ? d : tiny);
    }
    double ny = 0.0;
    for (int i = 0; i < k; i++) ny += creal(y[i] * conj(y[i]));
    ny = sqrt(ny);
    for (int i = 0; i < k; i++) y[i] /= ny;
  }
}

typedef struct { double mod; int index; } by_mod;

static int by_mod_cmp(const void *a, const void *b)
{
  const by_mod *x = a, *y = b;
  return (x->mod > y->mod) - (x->mod < y->mod);
}

/* The eigenvalues nearest τ (the want lowest by |σ − τ|, ± and conjugates
 * counted, and the partner of the last): shift-invert Arnoldi, the Krylov
 * space doubled until each of them is converged (Ritz residual below
 * 1e-11 (1 + |σ|)); σ = τ + 1/θ, error ≈ residual/|θ|². */
int leading_eigen(const discrete *d, int want, int vectors, eigs *e)
{
  const int m = d->m, n = 2 * m;
  shift_invert op = {d, 0.0, malloc(sizeof(double) * (size_t)m * m), malloc(sizeof(int) * (size_t)m)};
  int rc = op.LU && op.piv ? BALLOON_OK : BALLOON_ENOMEM;
  /* σ = 0 exactly an eigenvalue (a fold): shift off it */
  if (rc == BALLOON_OK && shift_invert_factor(&op) != 0) {
    op.tau = 1e-3;
    if (shift_invert_factor(&op) != 0) rc = BALLOON_ENOCONV;
  }
  int k = 2 * want + 24;
  if (k > n) k = n;
  const int kmax = n;
  double *V = malloc(sizeof(double) * (size_t)n * (kmax + 1)), *H = NULL, *Hk = NULL, *tr = NULL, *ti = NULL;
  double *w = malloc(sizeof(double) * (size_t)n), *h = malloc(sizeof(double) * (size_t)(kmax + 1));
  double complex *y = NULL, *work = NULL;
  by_mod *order = NULL;
  if (!V || !w || !h) rc = BALLOON_ENOMEM;
  int steps = 0;
  while (rc == BALLOON_OK) {
    free(H); free(Hk); free(tr); free(ti); free(y); free(work); free(order);
    H = malloc(sizeof(double) * (size_t)(k + 1) * k);
    Hk = malloc(sizeof(double) * (size_t)k * k);
    tr = malloc(sizeof(double) * (size_t)k);
    ti = malloc(sizeof(double) * (size_t)k);
    y = malloc(sizeof(double complex) * (size_t)k * (want + 2));
    work = malloc(sizeof(double complex) * ((size_t)k * k + (size_t)k) + sizeof(int) * (size_t)k);
    order = malloc(sizeof *order * (size_t)k);
    if (!H || !Hk || !tr || !ti || !y || !work || !order) {
      rc = BALLOON_ENOMEM;
      break;
    }
    steps = arnoldi(&op, n, k, V, H, w, h);
    for (int c = 0; c < steps; c++)
      for (int r = 0; r < steps; r++) Hk[r + (size_t)steps * c] = H[r + (size_t)(k + 1) * c];
    rc = hessenberg_eigen(Hk, steps, tr, ti);
    if (rc != BALLOON_OK) break;
    const double beta = steps < k || steps == n ? 0.0 : H[steps + (size_t)(k + 1) * (steps - 1)];
    for (int j = 0; j < steps; j++) {
      const double complex theta = tr[j] + I * ti[j];
      order[j] = (by_mod){theta != 0.0 ? cabs(1.0 / theta) : INFINITY, j};
    }
    qsort(order, (size_t)steps, sizeof *order, by_mod_cmp);
    int keep = want < steps ? want : steps;
    const int need = keep;   /* converged: the want; the last one's conjugate, if it is next, comes along */
    if (keep < steps) {
      const int last = order[keep - 1].index, next = order[keep].index;
      if (ti[last] != 0.0 && tr[next] == tr[last] && ti[next] == -ti[last]) keep++;
    }
    eigs_free(e);
    rc = eigs_alloc(e, keep, m, vectors);
    if (rc != BALLOON_OK) break;
    double worst = 0.0;
    for (int q = 0; q < keep; q++) {
      const int j = order[q].index;
      const double complex theta = tr[j] + I * ti[j], sigma = op.tau + 1.0 / theta;
      double complex *yq = y + (size_t)k * q;
      hessenberg_vector(H, k + 1, steps, theta, yq, work);
      const double t2 = creal(theta * conj(theta));
      e->wr[q] = creal(sigma);
      e->wi[q] = cimag(sigma);
      e->err[q] = beta * cabs(yq[steps - 1]) / t2;
      if (q < need) worst = fmax(worst, e->err[q] / (1e-11 * (1.0 + cabs(sigma))));
    }
    if (worst <= 1.0 || steps < k || k == n) {
      if (vectors)   /* Ritz vectors V_k y: their first m components */
        for (int q = 0; q < keep; q++)
          for (int r = 0; r < m; r++) {
            double complex sum = 0.0;
            for (int i = 0; i < steps; i++) sum += V[r + (size_t)n * i] * y[i + (size_t)k * q];
            e->U[r + (size_t)m * q] = sum;
          }
      break;
    }
    k = 2 * k > n ? n : 2 * k;
  }
  free(V); free(H); free(Hk); free(tr); free(ti); free(w); free(h); free(y); free(work); free(order);
  free(op.LU);
  free(op.piv);
  return rc;
}

