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

/* The eigenvalues of the upper Hessenberg n × n matrix h (leading
 * dimension n, overwritten) by the Francis double-shift QR iteration on
 * its active block (EISPACK's hqr: no Schur form, no vectors; exceptional
 * shifts at the 10th and 20th iteration): 0, or −1 after 30 iterations on
 * one eigenvalue.  A complex pair comes out as p ∓ iq, adjacent.  (For
 * Arnoldi's Hessenberg matrices, 36 to 48 square, reference LAPACK's
 * dhseqr spent two thirds of its time in its calls of dlarfg, dlamch and
 * lsame: 10 % of a drag curve's stability work.) */
static int francis_qr(double *h, int n, double *wr, double *wi)
{
#define A(i, j) h[((i) - 1) + (size_t)n * ((j) - 1)]   /* (1-based, as hqr is written) */
  double anorm = 0.0, t = 0.0, p = 0.0, q = 0.0, r = 0.0, s, u, v, w, x, y, z;
  for (int i = 1; i <= n; i++)
    for (int j = i > 1 ? i - 1 : 1; j <= n; j++) anorm += fabs(A(i, j));
  int nn = n;
  while (nn >= 1) {
    int its = 0, l;
    do {
      for (l = nn; l >= 2; l--) {   /* a negligible subdiagonal element splits the matrix */
        s = fabs(A(l - 1, l - 1)) + fabs(A(l, l));
        if (s == 0.0) s = anorm;
        if (fabs(A(l, l - 1)) + s == s) {
          A(l, l - 1) = 0.0;
          break;
        }
      }
      x = A(nn, nn);
      if (l == nn) {                /* one root */
        wr[nn - 1] = x + t;
        wi[nn - 1] = 0.0;
        nn--;
      } else {
        y = A(nn - 1, nn - 1);
        w = A(nn, nn - 1) * A(nn - 1, nn);
        if (l == nn - 1) {          /* two */
          p = 0.5 * (y - x);
          q = p * p + w;
          z = sqrt(fabs(q));
          x += t;
          if (q >= 0.0) {
            z = p + copysign(z, p);
            wr[nn - 2] = wr[nn - 1] = x + z;
            if (z != 0.0) wr[nn - 1] = x - w / z;
            wi[nn - 2] = wi[nn - 1] = 0.0;
          } else {
            wr[nn - 2] = wr[nn - 1] = x + p;
            wi[nn - 2] = -z;
            wi[nn - 1] = z;
          }
          nn -= 2;
        } else {
          if (its == 30) return -1;
          if (its == 10 || its == 20) {   /* an exceptional shift */
            t += x;
            for (int i = 1; i <= nn; i++) A(i, i) -= x;
            s = fabs(A(nn, nn - 1)) + fabs(A(nn - 1, nn - 2));
            y = x = 0.75 * s;
            w = -0.4375 * s * s;
          }
          ++its;
          int m;
          for (m = nn - 2; m >= l; m--) {   /* where the double shift can start */
            z = A(m, m);
            r = x - z;
            s = y - z;
            p = (r * s - w) / A(m + 1, m) + A(m, m + 1);
            q = A(m + 1, m + 1) - z - r - s;
            r = A(m + 2, m + 1);
            s = fabs(p) + fabs(q) + fabs(r);
            p /= s;
            q /= s;
            r /= s;
            if (m == l) break;
            u = fabs(A(m, m - 1)) * (fabs(q) + fabs(r));
            v = fabs(p) * (fabs(A(m - 1, m - 1)) + fabs(z) + fabs(A(m + 1, m + 1)));
            if (u + v == v) break;
          }
          for (int i = m + 2; i <= nn; i++) {
            A(i, i - 2) = 0.0;
            if (i != m + 2) A(i, i - 3) = 0.0;
          }
          for (int k = m; k <= nn - 1; k++) {   /* the bulge chased down */
            if (k != m) {
              p = A(k, k - 1);
              q = A(k + 1, k - 1);
              r = k != nn - 1 ? A(k + 2, k - 1) : 0.0;
              if ((x = fabs(p) + fabs(q) + fabs(r)) != 0.0) {
                p /= x;
                q /= x;
                r /= x;
              }
            }
            if ((s = copysign(sqrt(p * p + q * q + r * r), p)) != 0.0) {
              if (k == m) {
                if (l != m) A(k, k - 1) = -A(k, k - 1);
              } else {
                A(k, k - 1) = -s * x;
              }
              p += s;
              x = p / s;
              y = q / s;
              z = r / s;
              q /= p;
              r /= p;
              for (int j = k; j <= nn; j++) {   /* rows k, k + 1, k + 2 */
                p = A(k, j) + q * A(k + 1, j);
                if (k != nn - 1) {
                  p += r * A(k + 2, j);
                  A(k + 2, j) -= p * z;
                }
                A(k + 1, j) -= p * y;
                A(k, j) -= p * x;
              }
              const int top = nn < k + 3 ? nn : k + 3;
              for (int i = l; i <= top; i++) {   /* columns k, k + 1, k + 2 */
                p = x * A(i, k) + y * A(i, k + 1);
                if (k != nn - 1) {
                  p += z * A(i, k + 2);
                  A(i, k + 2) -= p * r;
                }
                A(i, k + 1) -= p * q;
                A(i, k) -= p;
              }
            }
          }
        }
      }
    } while (l < nn - 1);
  }
  return 0;
#undef A
}

/* the eigenvalues of the upper Hessenberg n × n matrix H (leading
 * dimension ld, not changed) into wr, wi: the Francis iteration on a copy
 * in hk (n × n), or LAPACK's dhseqr on a fresh copy should it not converge */
static int hessenberg_eigen(const double *H, int ld, int n, double *hk, double *wr, double *wi)
{
  for (int c = 0; c < n; c++) memcpy(hk + (size_t)n * c, H + (size_t)ld * c, sizeof(double) * (size_t)n);
  if (francis_qr(hk, n, wr, wi) == 0) return BALLOON_OK;
  for (int c = 0; c < n; c++) memcpy(hk + (size_t)n * c, H + (size_t)ld * c, sizeof(double) * (size_t)n);
  int info = 0, lwork = -1, one = 1;
  double q, z = 0.0;
  dhseqr_("E", "N", &n, &one, &n, hk, &n, wr, wi, &z, &one, &q, &lwork, &info);
  lwork = (int)q > n ? (int)q : n;
  double *work = malloc(sizeof(double) * (size_t)lwork);
  if (!work) return BALLOON_ENOMEM;
  dhseqr_("E", "N", &n, &one, &n, hk, &n, wr, wi, &z, &one, work, &lwork, &info);
  free(work);
  return info == 0 ? BALLOON_OK : BALLOON_ENOCONV;
}

/* Every eigenvalue: the companion matrix [[0, I], [K, −Gp]] by dgeev. */
int all_eigen(discrete *d, int vectors, eigs *e)
{
  const int m = d->m, M2 = 2 * m;
  if (discrete_condense(d) != BALLOON_OK) return BALLOON_ENOMEM;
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
 *   x1 = (K − τ Gp − τ²)⁻¹ (b2 + (Gp + τ) b1),  x2 = b1 + τ x1,
 * with K = K_bb + K_bi R never formed: A = Kf shifted on its unknowns'
 * diagonal blocks, and A [x1; xi] = [rhs; 0] solved by blocks.  Each
 * subdomain's block B_k = (K_bb − τ Gp − τ²)_k is factored, with
 * Z_k = B_k⁻¹ (K_bi)_k on its two interfaces; the interfaces' Schur
 * complement S = K_ii − K_ib Z solves for xi, and x1 = B⁻¹ rhs − Z xi.
 * (One subdomain: B_1 is the whole K − τ Gp − τ².) */
typedef struct {
  const discrete *d;
  double tau;
  double *LU;    /* B_k's LU, one after another (n_k² each) */
  int *piv;      /* their pivots (n_k each, 1-based within the block) */
  double *Z;     /* n_k × 6 each: the left interface's 3 columns, then the right one's */
  double *W;     /* 6 × n_k each, by rows: K_ib's rows of the two interfaces on the block */
  double *S;     /* mi × mi, its LU */
  int *spiv;
  double *xi;    /* mi */
} shift_invert;

static size_t block_squares(const discrete *d)
{
  size_t n2 = 0;
  for (int k = 0; k < d->D; k++) {
    const size_t n = (size_t)(d->first[k + 1] - d->first[k]);
    n2 += n * n;
  }
  return n2;
}

static int shift_invert_init(shift_invert *op, const discrete *d)
{
  const size_t m = (size_t)d->m, mi = (size_t)d->mi;
  *op = (shift_invert){d, 0.0, malloc(sizeof(double) * (block_squares(d) + 1)), malloc(sizeof(int) * (m + 1)),
                       calloc(6 * m + 1, sizeof(double)), calloc(6 * m + 1, sizeof(double)),
                       malloc(sizeof(double) * (mi * mi + 1)), malloc(sizeof(int) * (mi + 1)),
                       malloc(sizeof(double) * (mi + 1))};
  return op->LU && op->piv && op->Z && op->W && op->S && op->spiv && op->xi ? BALLOON_OK : BALLOON_ENOMEM;
}

static void shift_invert_free(shift_invert *op)
{
  free(op->LU);
  free(op->piv);
  free(op->Z);
  free(op->W);
  free(op->S);
  free(op->spiv);
  free(op->xi);
}

/* P L U x = x in place: one block's factors (n × n; dgetrs's general dtrsm
 * is slow for one column) */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
static void lu_solve(const double *LU, const int *piv, int n, double *x)
{
  for (int r = 0; r < n; r++) {
    const int p = piv[r] - 1;
    if (p != r) {
      const double t = x[r];
      x[r] = x[p];
      x[p] = t;
    }
  }
  for (int c = 0; c < n; c++) {            /* L, unit lower, by columns */
    const double xc = x[c], *col = LU + (size_t)n * c;
    for (int r = c + 1; r < n; r++) x[r] -= col[r] * xc;
  }
  for (int c = n - 1; c >= 0; c--) {       /* U, by columns */
    const double *col = LU + (size_t)n * c;
    x[c] /= col[c];
    const double xc = x[c];
    for (int r = 0; r < c; r++) x[r] -= col[r] * xc;
  }
}

/* P A = L U in place, A n × n column-major, partial pivoting (piv
 * 1-based, as dgetrf's): right-looking, each step a rank-one update by
 * columns (axpys), for the blocks' small n where LAPACK's blocked
 * dgetrf spends its time in calls.  1 + the step of a zero pivot, or 0. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
static int lu_factor(double *A, int n, int *piv)
{
  for (int k = 0; k < n; k++) {
    double *ck = A + (size_t)n * k;
    int p = k;
    for (int r = k + 1; r < n; r++)
      if (fabs(ck[r]) > fabs(ck[p])) p = r;
    piv[k] = p + 1;
    if (ck[p] == 0.0) return k + 1;
    if (p != k)
      for (int c = 0; c < n; c++) {
        double *col = A + (size_t)n * c;
        const double t = col[k];
        col[k] = col[p];
        col[p] = t;
      }
    const double inv = 1.0 / ck[k];
    for (int r = k + 1; r < n; r++) ck[r] *= inv;
    for (int c = k + 1; c < n; c++) {
      double *col = A + (size_t)n * c;
      const double f = col[k];
      if (f != 0.0)
        for (int r = k + 1; r < n; r++) col[r] -= ck[r] * f;
    }
  }
  return 0;
}

/* Subdomain k's interface on its side (0 left, 1 right): its index, or −1
 * at an end of the string. */
static int face_of(const discrete *d, int k, int side)
{
  const int face = k - 1 + side;
  return face >= 0 && face < d->D - 1 ? face : -1;
}

/* 0, or 1 + the step of a zero pivot when a block or S is singular */
static int shift_invert_factor(shift_invert *op)
{
  const discrete *d = op->d;
  const int m = d->m, mi = d->mi, M = m + mi;
  const double t = op->tau;
  double *LU = op->LU;
  int info = 0;
  for (int j = 0; j < mi * mi; j++) op->S[j] = d->Kf[(m + j % mi) + (size_t)M * (m + j / mi)];
  for (int k = 0; k < d->D && info == 0; k++) {
    const int r0 = d->first[k], n = d->first[k + 1] - r0;
    for (int c = 0; c < n; c++)
      for (int r = 0; r < n; r++) LU[r + (size_t)n * c] = d->Kf[(r0 + r) + (size_t)M * (r0 + c)];
    for (int i = 0; i < n / 3; i++) {
      const double *Gp = d->Gp + 9 * (r0 / 3 + i);
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) LU[(3 * i + a) + (size_t)n * (3 * i + c)] -= t * Gp[a + 3 * c] + (a == c ? t * t : 0.0);
    }
    info = lu_factor(LU, n, op->piv + r0);
    if (info != 0 || mi == 0) break;
    /* Z_k and W_k on the interfaces k − 1 (left) and k (right) */
    double *Z = op->Z + 6 * (size_t)r0, *W = op->W + 6 * (size_t)r0;
    for (int side = 0; side < 2; side++) {
      const int face = face_of(d, k, side);
      if (face < 0) continue;
      for (int a = 0; a < 3; a++) {
        const int col = m + 3 * face + a;
        for (int r = 0; r < n; r++) {
          Z[r + (size_t)n * (3 * side + a)] = d->Kf[(r0 + r) + (size_t)M * col];
          W[(3 * side + a) * (size_t)n + r] = d->Kf[col + (size_t)M * (r0 + r)];
        }
      }
    }
    for (int c = 0; c < 6; c++) lu_solve(LU, op->piv + r0, n, Z + (size_t)n * c);
    /* S −= K_ib Z on the interfaces next to the block */
    for (int rs = 0; rs < 2; rs++)
      for (int cs = 0; cs < 2; cs++) {
        const int rf = face_of(d, k, rs), cf = face_of(d, k, cs);
        if (rf < 0 || cf < 0) continue;
        for (int a = 0; a < 3; a++)
          for (int b = 0; b < 3; b++) {
            const double *w = W + (3 * rs + a) * (size_t)n, *z = Z + (size_t)n * (3 * cs + b);
            double sum = 0.0;
            for (int r = 0; r < n; r++) sum += w[r] * z[r];
            op->S[(3 * rf + a) + (size_t)mi * (3 * cf + b)] -= sum;
          }
      }
    LU += (size_t)n * n;
  }
  if (info == 0 && mi > 0) info = lu_factor(op->S, mi, op->spiv);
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
  const discrete *d = op->d;
  const int m = d->m, mi = d->mi;
  const double *b1 = b, *b2 = b + m;
  double *x1 = x, *x2 = x + m;
  for (int i = 0; i < m / 3; i++)
    for (int a = 0; a < 3; a++) {
      double sum = b2[3 * i + a] + op->tau * b1[3 * i + a];
      for (int c = 0; c < 3; c++) sum += d->Gp[9 * i + a + 3 * c] * b1[3 * i + c];
      x1[3 * i + a] = sum;
    }
  /* y = B⁻¹ rhs, block by block; xi = S⁻¹ (−K_ib y) */
  const double *LU = op->LU;
  for (int j = 0; j < mi; j++) op->xi[j] = 0.0;
  for (int k = 0; k < d->D; k++) {
    const int r0 = d->first[k], n = d->first[k + 1] - r0;
    lu_solve(LU, op->piv + r0, n, x1 + r0);
    LU += (size_t)n * n;
    const double *W = op->W + 6 * (size_t)r0;
    for (int side = 0; side < 2; side++) {
      const int face = face_of(d, k, side);
      if (face < 0) continue;
      for (int a = 0; a < 3; a++) {
        const double *w = W + (3 * side + a) * (size_t)n;
        double sum = 0.0;
        for (int r = 0; r < n; r++) sum += w[r] * x1[r0 + r];
        op->xi[3 * face + a] -= sum;
      }
    }
  }
  if (mi > 0) {
    lu_solve(op->S, op->spiv, mi, op->xi);
    /* x1 = y − Z xi */
    for (int k = 0; k < d->D; k++) {
      const int r0 = d->first[k], n = d->first[k + 1] - r0;
      const double *Z = op->Z + 6 * (size_t)r0;
      for (int side = 0; side < 2; side++) {
        const int face = face_of(d, k, side);
        if (face < 0) continue;
        for (int a = 0; a < 3; a++) {
          const double xf = op->xi[3 * face + a], *z = Z + (size_t)n * (3 * side + a);
          for (int r = 0; r < n; r++) x1[r0 + r] -= z[r] * xf;
        }
      }
    }
  }
  for (int r = 0; r < m; r++) x2[r] = b1[r] + op->tau * x1[r];
}

/* x · y in eight partial sums (independent, so the compiler keeps them in
 * vector registers; a single running sum is a chain it may not reorder) */
static inline double dot(const double *x, const double *y, int n)
{
  double part[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  int r = 0;
  for (; r + 8 <= n; r += 8)
    for (int l = 0; l < 8; l++) part[l] += x[r + l] * y[r + l];
  double sum = 0.0;
  for (; r < n; r++) sum += x[r] * y[r];
  return sum + ((part[0] + part[4]) + (part[1] + part[5])) + ((part[2] + part[6]) + (part[3] + part[7]));
}

/* Arnoldi on op (dimension n = 2m), re-orthogonalised (classical
 * Gram–Schmidt twice), from step j0 (0: from the fixed start) to step k:
 * V (n × (k + 1)), H (k + 1 rows of leading dimension ld, k columns; the
 * first j0 columns of each as the steps before left them); w (n) and h
 * (k + 1) are scratch.  Returns the steps taken in all (fewer than k at
 * an invariant subspace). */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))   /* (as shift_invert_apply) */
#endif
static int arnoldi(const shift_invert *op, int n, int j0, int k, int ld, double *V, double *H, double *w, double *h)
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
    double *Hj = H + (size_t)ld * j;
    for (int i = 0; i < ld; i++) Hj[i] = 0.0;
    shift_invert_apply(op, V + (size_t)n * j, w);
    for (int pass = 0; pass < 2; pass++) {
      for (int i = 0; i <= j; i++) h[i] = dot(V + (size_t)n * i, w, n);
      for (int i = 0; i <= j; i++) {
        const double *vi = V + (size_t)n * i;
        for (int r = 0; r < n; r++) w[r] -= h[i] * vi[r];
        Hj[i] += h[i];
      }
    }
    const double nw = sqrt(dot(w, w, n));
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
  /* (only the Hessenberg band: the elimination and the triangle read no more) */
  for (int j = 0; j < k; j++)
    for (int i = 0; i <= j + 1 && i < k; i++) R[i + (size_t)k * j] = H[i + (size_t)ld * j] - (i == j ? theta : 0.0);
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
    for (int j = k - 1; j >= 0; j--) {  /* back substitution, by columns of R */
      const double complex d = R[j + (size_t)k * j], *col = R + (size_t)k * j;
      y[j] /= cabs(d) > tiny ? d : tiny;
      const double complex yj = y[j];
      for (int i = 0; i < j; i++) y[i] -= col[i] * yj;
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

/* The Krylov space's first size for want eigenvalues to residual tol,
 * and its next (Arnoldi goes on from the steps taken).  At ARNOLDI_TOL
 * 2 want + 24, doubled; a looser tol (a resolution that only checks
 * another, ten times or more looser) is met at want + 24 on most rows of
 * the drag curves, and the space grows by 8 to 2 want + 24, then doubles
 * (docs/stability.md, "Measured"). */
static int first_steps(int want, int n, double tol)
{
  const int k = tol > ARNOLDI_TOL ? want + 24 : 2 * want + 24;
  return k < n ? k : n;
}

static int more_steps(int k, int want, int n, double tol)
{
  const int next = tol > ARNOLDI_TOL && k < 2 * want + 24 ? k + 8 : 2 * k;
  return next < n ? next : n;
}

/* The eigenvalues nearest τ (the want lowest by |σ − τ|, ± and conjugates
 * counted, and the partner of the last): shift-invert Arnoldi, the Krylov
 * space grown (the steps taken kept) until each of them is converged (Ritz
 * residual below tol (1 + |σ|)); σ = τ + 1/θ, error ≈ residual/|θ|². */
int leading_eigen(const discrete *d, int want, int vectors, double tol, eigs *e)
{
  const int m = d->m, n = 2 * m;
  shift_invert op;
  int rc = shift_invert_init(&op, d);
  /* σ = 0 exactly an eigenvalue (a fold): shift off it */
  if (rc == BALLOON_OK && shift_invert_factor(&op) != 0) {
    op.tau = 1e-3;
    if (shift_invert_factor(&op) != 0) rc = BALLOON_ENOCONV;
  }
  int k = first_steps(want, n, tol);
  /* V and h for the whole space, allocated once.  (V grown by realloc
   * instead measured 15 times the page faults, 0.25 s of system time on
   * the drag curve: glibc then returned the spectra's large buffers to the
   * kernel between calls, where one allocation this size raises its
   * threshold for doing so.) */
  double *V = malloc(sizeof(double) * (size_t)n * (n + 1)), *h = malloc(sizeof(double) * (size_t)(n + 1));
  double *H = NULL, *Hk = NULL, *tr = NULL, *ti = NULL;
  double *w = malloc(sizeof(double) * (size_t)n);
  double complex *y = NULL, *work = NULL;
  by_mod *order = NULL;
  if (!V || !h || !w) rc = BALLOON_ENOMEM;
  int steps = 0, ld = 0;
  /* the worst scaled residual at each size of the space so far */
  int tried_k[64], tried = 0;
  double tried_worst[64];
  while (rc == BALLOON_OK) {
    /* the space grown to k: the steps taken kept, H moved to the leading dimension k + 1 */
    double *H1 = malloc(sizeof(double) * (size_t)(k + 1) * k);
    if (H1)
      for (int c = 0; c < steps; c++) memcpy(H1 + (size_t)(k + 1) * c, H + (size_t)ld * c, sizeof(double) * (size_t)ld);
    free(H);
    H = H1;
    ld = k + 1;
    free(Hk); free(tr); free(ti); free(y); free(work); free(order);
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
    steps = arnoldi(&op, n, steps, k, ld, V, H, w, h);
    rc = hessenberg_eigen(H, ld, steps, Hk, tr, ti);
    if (rc != BALLOON_OK) break;
    const double beta = steps < k || steps == n ? 0.0 : H[steps + (size_t)ld * (steps - 1)];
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
      hessenberg_vector(H, ld, steps, theta, yq, work);
      const double t2 = creal(theta * conj(theta));
      e->wr[q] = creal(sigma);
      e->wi[q] = cimag(sigma);
      e->err[q] = beta * cabs(yq[steps - 1]) / t2;
      if (q < need) worst = fmax(worst, e->err[q] / (tol * (1.0 + cabs(sigma))));
    }
    /* converged; or the space can grow no more; or at twice the size it
     * had it gained less than ten (the residuals at their floor: a
     * near-defective pair, as at a Krein collision, or the operator's
     * round-off; the estimates then stand as the modes' errors) */
    int stalled = 0;
    for (int t = tried - 1; t >= 0; t--)
      if (2 * tried_k[t] <= k) {
        stalled = worst > 0.1 * tried_worst[t];
        break;
      }
    if (tried < 64) {
      tried_k[tried] = k;
      tried_worst[tried++] = worst;
    }
    if (worst <= 1.0 || steps < k || k == n || stalled) {
      if (vectors) {   /* Ritz vectors V_k y: their first m components, V by columns */
        for (size_t j = 0; j < (size_t)m * keep; j++) e->U[j] = 0.0;
        for (int i = 0; i < steps; i++)
          for (int q = 0; q < keep; q++) {
            const double complex c = y[i + (size_t)k * q];
            const double *vi = V + (size_t)n * i;
            double complex *u = e->U + (size_t)m * q;
            for (int r = 0; r < m; r++) u[r] += vi[r] * c;
          }
      }
      break;
    }
    k = more_steps(k, want, n, tol);
  }
  free(V); free(H); free(Hk); free(tr); free(ti); free(w); free(h); free(y); free(work); free(order);
  shift_invert_free(&op);
  return rc;
}

