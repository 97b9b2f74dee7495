/* bratu_numerov.h — the Bratu problem u'' + λ eᵘ = 0, u(0) = u(1) = 0, by
 * Numerov's fourth-order differences on N interior points, as a libcont
 * problem (unknowns u_1..u_N, λ; N equations):
 *   F_i = u_{i−1} − 2u_i + u_{i+1} + (h²λ/12)(e^{u_{i−1}} + 10 e^{u_i} + e^{u_{i+1}}),
 * h = 1/(N + 1), u_0 = u_{N+1} = 0.  Its Jacobian is tridiagonal in u with
 * a dense λ column: 4N − 2 nonzeros, given as a sparsity pattern or dense;
 * the second derivatives too (folds by Newton).  Shared by
 * examples/bratu_sparse.c and bench/bench_sparse.c. */
#ifndef BRATU_NUMEROV_H
#define BRATU_NUMEROV_H

#include <cont/cont.h>
#include <math.h>
#include <stdlib.h>

typedef struct {
  int N;
  double h;
  long *colptr, *rowind;
  cont_pattern pattern;
} bratu;

/* ∂F_i/∂x_j (zero off the tridiagonal and the λ column) */
static double bratu_jacobian_entry(const bratu *b, const double *x, int i, int j)
{
  const int N = b->N;
  const double lam = x[N], c = b->h * b->h / 12.0;
  if (j == N) {
    const double um = i > 0 ? x[i - 1] : 0.0, up = i < N - 1 ? x[i + 1] : 0.0;
    return c * (exp(um) + 10.0 * exp(x[i]) + exp(up));
  }
  if (abs(i - j) > 1) return 0.0;
  return (i == j ? -2.0 : 1.0) + c * lam * (i == j ? 10.0 : 1.0) * exp(x[j]);
}

static void bratu_residual(const bratu *b, const double *x, double *F)
{
  const int N = b->N;
  const double lam = x[N], c = b->h * b->h / 12.0;
  for (int i = 0; i < N; i++) {
    const double um = i > 0 ? x[i - 1] : 0.0, up = i < N - 1 ? x[i + 1] : 0.0;
    F[i] = um - 2.0 * x[i] + up + c * lam * (exp(um) + 10.0 * exp(x[i]) + exp(up));
  }
}

/* J as the pattern's nonzeros */
static int bratu_fdf_sparse(const double *x, double *F, double *J, void *params)
{
  const bratu *b = params;
  bratu_residual(b, x, F);
  if (J)
    for (int j = 0; j <= b->N; j++)
      for (long k = b->colptr[j]; k < b->colptr[j + 1]; k++) J[k] = bratu_jacobian_entry(b, x, (int)b->rowind[k], j);
  return 0;
}

/* J dense, N × (N + 1) column-major */
static int bratu_fdf_dense(const double *x, double *F, double *J, void *params)
{
  const bratu *b = params;
  bratu_residual(b, x, F);
  if (J)
    for (int j = 0; j <= b->N; j++)
      for (int i = 0; i < b->N; i++) J[i + (long)b->N * j] = bratu_jacobian_entry(b, x, i, j);
  return 0;
}

/* H[i + N j] = Σ_l v_l ∂²F_i/∂x_l∂x_j (dense N × (N + 1)) */
static int bratu_fuu(const double *x, const double *v, double *H, void *params)
{
  const bratu *b = params;
  const int N = b->N;
  const double lam = x[N], c = b->h * b->h / 12.0;
  for (long k = 0; k < (long)N * (N + 1); k++) H[k] = 0.0;
  for (int i = 0; i < N; i++)
    for (int j = i - 1; j <= i + 1; j++) {
      if (j < 0 || j >= N) continue;
      const double e = c * (j == i ? 10.0 : 1.0) * exp(x[j]);
      H[i + (long)N * j] = v[j] * lam * e + v[N] * e;
      H[i + (long)N * N] += v[j] * e;
    }
  return 0;
}

/* The pattern for N points: 0, or −1 without memory. */
static int bratu_init(bratu *b, int N)
{
  b->N = N;
  b->h = 1.0 / (N + 1);
  b->colptr = malloc(sizeof(long) * (size_t)(N + 2));
  b->rowind = malloc(sizeof(long) * (size_t)(4 * N - 2));
  if (!b->colptr || !b->rowind) return -1;
  long k = 0;
  for (int j = 0; j < N; j++) {         /* column u_j: rows j−1, j, j+1 */
    b->colptr[j] = k;
    for (int i = j - 1; i <= j + 1; i++)
      if (i >= 0 && i < N) b->rowind[k++] = i;
  }
  b->colptr[N] = k;
  for (int i = 0; i < N; i++) b->rowind[k++] = i;   /* column λ: every row */
  b->colptr[N + 1] = k;
  b->pattern = (cont_pattern){k, b->colptr, b->rowind};
  return 0;
}

static void bratu_free(bratu *b)
{
  free(b->colptr);
  free(b->rowind);
}

/* The problem, its Jacobian sparse or dense, with or without second derivatives. */
static cont_problem bratu_problem(bratu *b, int sparse, int second)
{
  cont_problem p = {0};
  p.n = b->N + 1;
  p.fdf = sparse ? bratu_fdf_sparse : bratu_fdf_dense;
  p.fuu = second ? bratu_fuu : NULL;
  p.params = b;
  p.pattern = sparse ? &b->pattern : NULL;
  return p;
}

#endif
