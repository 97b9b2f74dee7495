/* sparse.c — bordered patterns and KLU factorizations (see sparse.h). */
#include "sparse.h"

#include <stdlib.h>
#include <string.h>

#include <klu.h>

int cont_bordered_pattern(int n, const cont_pattern *p, long **colptr, long **rowind)
{
  const int m = n - 1;
  long *cp = malloc(sizeof(long) * (size_t)(n + 1)), *ri = malloc(sizeof(long) * (size_t)(p->nnz + n));
  if (!cp || !ri) {
    free(cp);
    free(ri);
    return -1;
  }
  long k = 0;
  for (int j = 0; j < n; j++) {
    cp[j] = k;
    for (long l = p->colptr[j]; l < p->colptr[j + 1]; l++) ri[k++] = p->rowind[l];
    ri[k++] = m;
  }
  cp[n] = k;
  *colptr = cp;
  *rowind = ri;
  return 0;
}

void cont_bordered_values(int n, const cont_pattern *p, const double *J, const double *w, const double *c,
                          double *values)
{
  long k = 0;
  for (int j = 0; j < n; j++) {
    const double wj = w ? w[j] : 1.0;
    for (long l = p->colptr[j]; l < p->colptr[j + 1]; l++) values[k++] = J[l] * wj;
    values[k++] = c[j];
  }
}

struct cont_klu {
  long n;
  long *colptr, *rowind;
  double *values;
  char *seen;               /* cont_klu_det's scratch, n */
  klu_l_common common;
  klu_l_symbolic *symbolic;
  klu_l_numeric *numeric;
};

cont_klu *cont_klu_create(int n, const long *colptr, const long *rowind)
{
  cont_klu *k = calloc(1, sizeof *k);
  if (!k) return NULL;
  k->n = n;
  const long nnz = colptr[n];
  k->colptr = malloc(sizeof(long) * (size_t)(n + 1));
  k->rowind = malloc(sizeof(long) * (size_t)nnz);
  k->values = malloc(sizeof(double) * (size_t)nnz);
  k->seen = malloc((size_t)n);
  if (!k->colptr || !k->rowind || !k->values || !k->seen) goto fail;
  memcpy(k->colptr, colptr, sizeof(long) * (size_t)(n + 1));
  memcpy(k->rowind, rowind, sizeof(long) * (size_t)nnz);
  klu_l_defaults(&k->common);
  k->symbolic = klu_l_analyze(n, k->colptr, k->rowind, &k->common);
  if (!k->symbolic) goto fail;
  return k;
fail:
  cont_klu_free(k);
  return NULL;
}

void cont_klu_free(cont_klu *k)
{
  if (!k) return;
  if (k->numeric) klu_l_free_numeric(&k->numeric, &k->common);
  if (k->symbolic) klu_l_free_symbolic(&k->symbolic, &k->common);
  free(k->colptr);
  free(k->rowind);
  free(k->values);
  free(k->seen);
  free(k);
}

int cont_klu_factor(cont_klu *k, const double *values)
{
  memcpy(k->values, values, sizeof(double) * (size_t)k->colptr[k->n]);
  /* the last factorization's pivots, kept (klu_l_refactor: no search, no
   * allocation), while they still suit the matrix: its reciprocal
   * condition estimate above 1e-10; a fresh factorization otherwise */
  if (k->numeric && klu_l_refactor(k->colptr, k->rowind, k->values, k->symbolic, k->numeric, &k->common)
      && k->common.status == KLU_OK && klu_l_rcond(k->symbolic, k->numeric, &k->common) && k->common.rcond > 1e-10)
    return 0;
  if (k->numeric) klu_l_free_numeric(&k->numeric, &k->common);
  k->numeric = klu_l_factor(k->colptr, k->rowind, k->values, k->symbolic, &k->common);
  return k->numeric && k->common.status == KLU_OK ? 0 : -1;
}

int cont_klu_solve(cont_klu *k, double *x)
{
  if (!k->numeric) return -1;
  return klu_l_solve(k->symbolic, k->numeric, k->n, 1, x, &k->common) ? 0 : -1;
}

/* the sign of a permutation: (−1)^(n − cycles) */
static int perm_sign(const long *p, long n, char *seen)
{
  memset(seen, 0, (size_t)n);
  long cycles = 0;
  for (long i = 0; i < n; i++) {
    if (seen[i]) continue;
    cycles++;
    for (long j = i; !seen[j]; j = p[j]) seen[j] = 1;
  }
  return (n - cycles) % 2 ? -1 : 1;
}

/* P R⁻¹ A Q = L U with L unit lower triangular: det A = ΠR · sgn P · sgn Q · Π diag U */
double cont_klu_det(cont_klu *k)
{
  if (!k->numeric || k->n <= 0) return 0.0;
  const long n = k->n;
  const double *ud = k->numeric->Udiag, *rs = k->numeric->Rs;
  double d = 1.0;
  for (long i = 0; i < n; i++) d *= ud[i] * (rs ? rs[i] : 1.0);
  return d * perm_sign(k->numeric->Pnum, n, k->seen) * perm_sign(k->symbolic->Q, n, k->seen);
}
