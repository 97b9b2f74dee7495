/* stability.c — the spectrum of a steady balloon's small motions by
 * staggered Chebyshev collocation (see stability.h; docs/stability.md):
 * the steady state at the points, the discrete operator, its eigenvalues
 * (whole by dgeev, or nearest 0 by shift-invert Arnoldi), and what each
 * mode moves. */
#include "balloon/stability.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "stability_internal.h"

static const double pi = 3.14159265358979323846;

/* LAPACK (Debian's liblapack) */
extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr,
                   double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr, double *work,
                   const int *lwork, int *info);
extern void dhseqr_(const char *job, const char *compz, const int *n, const int *ilo, const int *ihi, double *h,
                    const int *ldh, double *wr, double *wi, double *z, const int *ldz, double *work, const int *lwork,
                    int *info);
extern void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);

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
  balloon_stability_opts o = {32, 1e-7, BALLOON_SPECTRUM_LEADING, 0};
  return o;
}

void balloon_modes_free(balloon_mode *modes, int count)
{
  for (int k = 0; k < count; k++) {
    free(modes[k].shape);
    modes[k].shape = NULL;
  }
}

/* ---- the steady balloon at the points ------------------------------------ */

/* Lobatto points x_j = cos(jπ/N), j = 0..N, and Gauss points x_k =
 * cos((2k + 1)π/(2N)), k = 0..N − 1, on [0, l0] by s = l0 (1 − x)/2: in s
 * they interleave, Lobatto j, Gauss j, Lobatto j + 1, … */
typedef struct {
  int N;
  double l0;
  lin_point *lob, *gau;     /* N + 1; N */
  int filled;               /* points landed on so far */
  lin_ctx lin;
  int status;
} grid;

static double lobatto_x(int N, int j) { return cos(pi * j / N); }
static double gauss_x(int N, int k) { return cos(pi * (2 * k + 1) / (2.0 * N)); }

static int on_point(void *ctx, const balloon_sample *smp)
{
  grid *g = ctx;
  if (smp->kind != BALLOON_SAMPLE_GRID) return 0;
  const int i = g->filled++;
  lin_point *pt = (i % 2 == 0) ? &g->lob[i / 2] : &g->gau[i / 2];
  const int rc = lin_point_at(&g->lin, smp->r, smp->T, pt);
  return rc;
}

static int grid_fill(balloon_solver *sv, const balloon_shot *shot, int N, grid *g)
{
  g->N = N;
  g->l0 = shot->l0;
  g->lob = malloc(sizeof *g->lob * (size_t)(N + 1));
  g->gau = malloc(sizeof *g->gau * (size_t)N);
  double *s = malloc(sizeof *s * (size_t)(2 * N + 1));
  if (!g->lob || !g->gau || !s) {
    free(s);
    return BALLOON_ENOMEM;
  }
  for (int i = 0; i <= 2 * N; i++) {
    const double x = (i % 2 == 0) ? lobatto_x(N, i / 2) : gauss_x(N, i / 2);
    s[i] = 0.5 * shot->l0 * (1.0 - x);
  }
  s[0] = 0.0;
  s[2 * N] = shot->l0;
  lin_ctx_init(&g->lin, balloon_solver_model(sv), shot->pe);
  g->filled = 0;
  int rc = balloon_shoot_at(balloon_solver_shooter(sv), shot, 2 * N + 1, s, on_point, g);
  free(s);
  if (rc == BALLOON_OK && g->filled != 2 * N + 1) rc = BALLOON_EINTEGRATE;
  /* the tension change is needed at the Gauss points: a finite slope there */
  for (int k = 0; rc == BALLOON_OK && k < N; k++)
    if (!(g->gau[k].dlam > 0.0)) rc = BALLOON_EINVAL;
  return rc;
}

static void grid_free(grid *g)
{
  free(g->lob);
  free(g->gau);
}

/* ---- the discrete operator -------------------------------------------------- */

/* Rows: the Lagrange interpolant through (x_j, w_j) evaluated (or, with
 * deriv, differentiated) at the targets y_i; (ny × nx), column-major. */
static void bary(int nx, const double *x, const double *w, int ny, const double *y, int deriv, double *M)
{
  for (int i = 0; i < ny; i++) {
    double den = 0.0, S = 0.0;
    for (int j = 0; j < nx; j++) {
      den += w[j] / (y[i] - x[j]);
      S += 1.0 / (y[i] - x[j]);
    }
    for (int j = 0; j < nx; j++) {
      const double L = w[j] / (y[i] - x[j]) / den;
      M[i + (size_t)ny * j] = deriv ? L * (S - 1.0 / (y[i] - x[j])) : L;
    }
  }
}

/* The discrete problem σ² φ + σ Gp φ − K φ = 0 on the interior Lobatto
 * points, m = 3(N − 1) unknowns: K (m × m) and the 3 × 3 blocks of
 * Gp = G + C1 per interior point. */
typedef struct {
  int m;
  double *K, *Gp;
} discrete;

static void discrete_free(discrete *d)
{
  free(d->K);
  free(d->Gp);
}

static int discretise(const grid *g, discrete *d)
{
  const int N = g->N, nl = N + 1, m = 3 * (N - 1);
  double *xl = malloc(sizeof(double) * (size_t)(2 * nl + 2 * N));
  double *DLG = malloc(sizeof(double) * (size_t)N * nl), *DGL = malloc(sizeof(double) * (size_t)nl * N);
  double *IGL = malloc(sizeof(double) * (size_t)nl * N), *W = malloc(sizeof(double) * 9 * (size_t)N);
  d->m = m;
  d->K = calloc((size_t)m * m, sizeof(double));
  d->Gp = malloc(sizeof(double) * 9 * (size_t)(N - 1));
  int rc = BALLOON_OK;
  if (!xl || !DLG || !DGL || !IGL || !W || !d->K || !d->Gp) {
    rc = BALLOON_ENOMEM;
    goto done;
  }
  double *wl = xl + nl, *xg = wl + nl, *wg = xg + N;
  for (int j = 0; j < nl; j++) {
    xl[j] = lobatto_x(N, j);
    wl[j] = ((j % 2) ? -1.0 : 1.0) * ((j == 0 || j == N) ? 0.5 : 1.0);
  }
  for (int k = 0; k < N; k++) {
    xg[k] = gauss_x(N, k);
    wg[k] = ((k % 2) ? -1.0 : 1.0) * sin(pi * (2 * k + 1) / (2.0 * N));
  }
  bary(nl, xl, wl, N, xg, 1, DLG);
  bary(N, xg, wg, nl, xl, 1, DGL);
  bary(N, xg, wg, nl, xl, 0, IGL);
  const double ds = -2.0 / g->l0;   /* d/ds = −(2/l0) d/dx */
  for (size_t k = 0; k < (size_t)N * nl; k++) {
    DLG[k] *= ds;
    DGL[k] *= ds;
  }
  /* A at the Gauss points: g (I − t tᵀ) + (1/∂λ/∂p) t tᵀ */
  double *A = malloc(sizeof(double) * 9 * (size_t)N);
  if (!A) {
    rc = BALLOON_ENOMEM;
    goto done;
  }
  for (int k = 0; k < N; k++) {
    const lin_point *p = &g->gau[k];
    for (int a = 0; a < 3; a++)
      for (int c = 0; c < 3; c++)
        A[9 * k + a + 3 * c] = (a == c ? p->g : 0.0) + (1.0 / p->dlam - p->g) * p->t[a] * p->t[c];
  }
  /* K_(i,a),(j,c) = Σ_k W_ik[a,c] DLG[k, j] − Jtr_i[a,c] δ_ij,
   * W_ik = DGL[i, k] A_k − IGL[i, k] Jtt_i A_k */
  for (int i = 1; i < N; i++) {
    const lin_point *p = &g->lob[i];
    for (int k = 0; k < N; k++) {
      const double *Ak = A + 9 * k;
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) {
          double JA = 0.0;
          for (int b = 0; b < 3; b++) JA += p->Jtt[a + 3 * b] * Ak[b + 3 * c];
          W[9 * k + a + 3 * c] = DGL[i + (size_t)nl * k] * Ak[a + 3 * c] - IGL[i + (size_t)nl * k] * JA;
        }
    }
    for (int j = 1; j < N; j++)
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) {
          double sum = 0.0;
          for (int k = 0; k < N; k++) sum += W[9 * k + a + 3 * c] * DLG[k + (size_t)N * j];
          if (i == j) sum -= p->Jtr[a + 3 * c];
          d->K[(3 * (i - 1) + a) + (size_t)m * (3 * (j - 1) + c)] = sum;
        }
    static const double G[9] = {0, 2, 0, -2, 0, 0, 0, 0, 0};   /* G u = 2 (−u_y, u_x, 0), column-major */
    for (int e = 0; e < 9; e++) d->Gp[9 * (i - 1) + e] = G[e] + p->C1[e];
  }
  free(A);
done:
  free(xl);
  free(DLG);
  free(DGL);
  free(IGL);
  free(W);
  return rc;
}

/* ---- eigenvalues ------------------------------------------------------------- */

/* Eigenvalues of the 2m-system and (if asked) each one's φ, the first m
 * components of its eigenvector, complex. */
typedef struct {
  int count;                /* eigenvalues found */
  double *wr, *wi;          /* count */
  double *err;              /* count: the method's own error estimate (0 for dgeev) */
  double complex *U;        /* m × count, or NULL */
} eigs;

static void eigs_free(eigs *e)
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
static int all_eigen(const discrete *d, int vectors, eigs *e)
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

/* Arnoldi from step j0 to k on op (dimension n = 2m), re-orthogonalised
 * (classical Gram–Schmidt twice): V (n × (k + 1)), H ((k + 1) × k), both
 * already holding the first j0 steps.  Returns the steps taken (fewer at
 * an invariant subspace). */
static int arnoldi(const shift_invert *op, int n, int j0, int k, double *V, double *H, double *w, double *h)
{
  if (j0 == 0) {
    double nv = 0.0;
    for (int r = 0; r < n; r++) {   /* a fixed start: every component, no symmetry */
      V[r] = 1.0 + 0.5 * sin(1.0 + 7.3 * r);
      nv += V[r] * V[r];
    }
    for (int r = 0; r < n; r++) V[r] /= sqrt(nv);
  }
  for (int j = j0; j < k; j++) {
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
 * elimination with partial pivoting between neighbouring rows. */
static void hessenberg_vector(const double *H, int ld, int k, double complex theta, double complex *y,
                              double complex *work)
{
  double complex *R = work;   /* k × k, column-major */
  for (int j = 0; j < k; j++)
    for (int i = 0; i < k; i++) R[i + (size_t)k * j] = (i <= j + 1 ? H[i + (size_t)ld * j] : 0.0) - (i == j ? theta : 0.0);
  /* eliminate the subdiagonal, row i + 1 against row i */
  int *swapped = (int *)(R + (size_t)k * k);
  double complex *mult = (double complex *)(swapped + k) ;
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
static int leading_eigen(const discrete *d, int want, int vectors, eigs *e)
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
    work = malloc(sizeof(double complex) * ((size_t)k * k + 2 * (size_t)k) + sizeof(int) * (size_t)k);
    order = malloc(sizeof *order * (size_t)k);
    if (!H || !Hk || !tr || !ti || !y || !work || !order) {
      rc = BALLOON_ENOMEM;
      break;
    }
    steps = arnoldi(&op, n, 0, k, V, H, w, h);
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

/* ---- what a mode moves ------------------------------------------------------- */

/* its kind (the energy of its parts: along t, out of the plane e_y, the
 * rest in the plane), its nodes (sign changes of the main component, the
 * phase turned so its largest value is real) and, with shape, its shape */
static void classify(const grid *g, const double complex *phi, balloon_mode *md, double *shape)
{
  const int N = g->N, np = N - 1;
  double energy[3] = {0.0, 0.0, 0.0};   /* in-plane, out-of-plane, axial */
  for (int i = 1; i < N; i++) {
    const double *t = g->lob[i].t;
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
  double complex big = 0.0, biggest = 0.0;
  for (int i = 0; i < np; i++) {
    const double *t = g->lob[i + 1].t;
    const double complex *f = phi + 3 * i;
    const double complex c = md->kind == BALLOON_MODE_AXIAL ? t[0] * f[0] + t[1] * f[1] + t[2] * f[2]
                           : md->kind == BALLOON_MODE_OUT_OF_PLANE ? f[1] : f[0] * t[2] - f[2] * t[0];
    if (cabs(c) > cabs(big)) big = c;
    for (int a = 0; a < 3; a++)
      if (cabs(f[a]) > cabs(biggest)) biggest = f[a];
  }
  const double complex turn = big != 0.0 ? conj(big) / cabs(big) : 1.0;
  int nodes = 0;
  double last = 0.0;
  for (int i = 0; i < np; i++) {
    const double *t = g->lob[i + 1].t;
    const double complex *f = phi + 3 * i;
    const double complex c = md->kind == BALLOON_MODE_AXIAL ? t[0] * f[0] + t[1] * f[1] + t[2] * f[2]
                           : md->kind == BALLOON_MODE_OUT_OF_PLANE ? f[1] : f[0] * t[2] - f[2] * t[0];
    const double v = creal(c * turn);
    if (fabs(v) < 1e-6 * cabs(big)) continue;
    if (last != 0.0 && (v > 0.0) != (last > 0.0)) nodes++;
    last = v;
  }
  md->nodes = nodes;
  if (!shape) return;
  /* max |φ| = 1, its largest component real and positive */
  const double complex norm = biggest != 0.0 ? conj(biggest) / (cabs(biggest) * cabs(biggest)) : 1.0;
  for (int j = 0; j <= N; j++) {
    double *row = shape + 7 * j;
    row[0] = 0.5 * g->l0 * (1.0 - lobatto_x(N, j));
    for (int a = 0; a < 3; a++) {
      const double complex f = (j == 0 || j == N) ? 0.0 : phi[3 * (j - 1) + a] * norm;
      row[1 + a] = creal(f);
      row[4 + a] = cimag(f);
    }
  }
  shape[0] = 0.0;
  shape[7 * N] = g->l0;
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

/* the eigenvalues of one resolution */
static int resolve(balloon_solver *s, const balloon_shot *shot, int N, const balloon_stability_opts *o, int want,
                   int vectors, grid *g, eigs *e)
{
  discrete d = {0};
  int rc = grid_fill(s, shot, N, g);
  if (rc == BALLOON_OK) rc = discretise(g, &d);
  if (rc == BALLOON_OK)
    rc = o->method == BALLOON_SPECTRUM_ALL ? all_eigen(&d, vectors, e) : leading_eigen(&d, want, vectors, e);
  discrete_free(&d);
  return rc;
}

int balloon_spectrum(balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *opts,
                     balloon_mode *modes, int max, balloon_spectrum_info *info)
{
  const balloon_stability_opts o = opts ? *opts : balloon_stability_defaults();
  if (o.points < 8 || o.points > 400 || max < 1 || !(shot->l0 > 0.0) || !(shot->pe > 0.0)) return BALLOON_EINVAL;
  if (o.method != BALLOON_SPECTRUM_LEADING && o.method != BALLOON_SPECTRUM_ALL) return BALLOON_EINVAL;
  const int Ns[2] = {o.points, o.points + o.points / 2};
  const int m = 3 * (Ns[0] - 1);
  if (max > 2 * m) max = 2 * m;
  grid g[2] = {{0}, {0}};
  eigs e[2] = {{0}, {0}};
  eig *order = NULL;
  int rc = BALLOON_OK;
  for (int r = 0; r < 2 && rc == BALLOON_OK; r++)
    rc = resolve(s, shot, Ns[r], &o, max, r == 0, &g[r], &e[r]);
  if (rc == BALLOON_OK && !(order = malloc(sizeof *order * (size_t)e[0].count))) rc = BALLOON_ENOMEM;
  if (rc == BALLOON_OK) {
    for (int k = 0; k < e[0].count; k++) order[k] = (eig){e[0].wr[k], e[0].wi[k], k};
    qsort(order, (size_t)e[0].count, sizeof *order, by_modulus);
    balloon_spectrum_info in = {.leading = -1, .max_re = -INFINITY, .shape_points = Ns[0] + 1};
    for (int k = 0; k < e[0].count && in.count < max && rc == BALLOON_OK; k++) {
      balloon_mode *md = &modes[in.count++];
      memset(md, 0, sizeof *md);
      md->re = order[k].re;
      md->im = order[k].im;
      double err = INFINITY;
      for (int j = 0; j < e[1].count; j++) err = fmin(err, hypot(e[1].wr[j] - md->re, e[1].wi[j] - md->im));
      md->error = fmax(err, e[0].err[order[k].index]);
      if (o.shapes && !(md->shape = malloc(sizeof(double) * 7 * (size_t)(Ns[0] + 1)))) rc = BALLOON_ENOMEM;
      classify(&g[0], e[0].U + (size_t)m * order[k].index, md, md->shape);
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
    if (rc != BALLOON_OK) balloon_modes_free(modes, in.count);
  }
  free(order);
  for (int r = 0; r < 2; r++) {
    eigs_free(&e[r]);
    grid_free(&g[r]);
  }
  return rc;
}
