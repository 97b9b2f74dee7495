/* dense.c — LU solve, and null vectors by pivoted Householder QR. */
#include "cont/dense.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int cont_lu_solve(int n, double *A, double *b, double *det)
{
  double d = 1.0;
  for (int k = 0; k < n; k++) {
    int piv = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(A[i + n * k]) > fabs(A[piv + n * k])) piv = i;
    if (A[piv + n * k] == 0.0) {
      if (det) *det = 0.0;
      return -1;
    }
    if (piv != k) {
      for (int j = 0; j < n; j++) {
        double t = A[k + n * j];
        A[k + n * j] = A[piv + n * j];
        A[piv + n * j] = t;
      }
      double t = b[k];
      b[k] = b[piv];
      b[piv] = t;
      d = -d;
    }
    d *= A[k + n * k];
    for (int i = k + 1; i < n; i++) {
      double l = A[i + n * k] / A[k + n * k];
      A[i + n * k] = l;
      for (int j = k + 1; j < n; j++) A[i + n * j] -= l * A[k + n * j];
      b[i] -= l * b[k];
    }
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = b[i];
    for (int j = i + 1; j < n; j++) s -= A[i + n * j] * b[j];
    b[i] = s / A[i + n * i];
  }
  if (det) *det = d;
  return 0;
}

int cont_qr_null(int p, int q, const double *B, int k, double *out)
{
  if (k < 1 || k > p || q < 0) return -1;
  double *R = malloc(sizeof(double) * (size_t)p * (size_t)(q > 0 ? q : 1));
  double *V = malloc(sizeof(double) * (size_t)p * (size_t)(q > 0 ? q : 1));   /* the reflectors' vectors */
  double *beta = malloc(sizeof(double) * (size_t)(q > 0 ? q : 1));
  double *norms = malloc(sizeof(double) * (size_t)(q > 0 ? q : 1));
  if (!R || !V || !beta || !norms) {
    free(R); free(V); free(beta); free(norms);
    return -1;
  }
  memcpy(R, B, sizeof(double) * (size_t)p * (size_t)q);
  const int steps = q < p ? q : p;
  for (int j = 0; j < q; j++) {
    double s = 0.0;
    for (int i = 0; i < p; i++) s += R[i + p * j] * R[i + p * j];
    norms[j] = s;
  }
  for (int c = 0; c < steps; c++) {
    /* pivot: the remaining column of largest norm (below row c) */
    int piv = c;
    for (int j = c + 1; j < q; j++)
      if (norms[j] > norms[piv]) piv = j;
    if (piv != c) {
      for (int i = 0; i < p; i++) {
        const double t = R[i + p * c];
        R[i + p * c] = R[i + p * piv];
        R[i + p * piv] = t;
      }
      const double t = norms[c];
      norms[c] = norms[piv];
      norms[piv] = t;
    }
    /* the reflector H = I − β v vᵀ taking R[c.., c] to ∓‖·‖ e_c */
    double alpha = 0.0;
    for (int i = c; i < p; i++) alpha += R[i + p * c] * R[i + p * c];
    alpha = sqrt(alpha);
    double *v = V + (size_t)p * c;
    for (int i = 0; i < p; i++) v[i] = i < c ? 0.0 : R[i + p * c];
    if (alpha == 0.0) {
      beta[c] = 0.0;
    } else {
      if (v[c] > 0.0) alpha = -alpha;
      v[c] -= alpha;
      double vv = 0.0;
      for (int i = c; i < p; i++) vv += v[i] * v[i];
      beta[c] = vv > 0.0 ? 2.0 / vv : 0.0;
    }
    for (int j = c; j < q; j++) {
      double d = 0.0;
      for (int i = c; i < p; i++) d += v[i] * R[i + p * j];
      d *= beta[c];
      for (int i = c; i < p; i++) R[i + p * j] -= d * v[i];
    }
    /* the remaining columns' norms below row c (recomputed: cheap, and exact) */
    for (int j = c + 1; j < q; j++) {
      double s = 0.0;
      for (int i = c + 1; i < p; i++) s += R[i + p * j] * R[i + p * j];
      norms[j] = s;
    }
  }
  /* Q's last k columns: Q e_j = H_0 H_1 … H_{steps−1} e_j */
  for (int l = 0; l < k; l++) {
    double *x = out + (size_t)p * l;
    for (int i = 0; i < p; i++) x[i] = i == p - k + l ? 1.0 : 0.0;
    for (int c = steps - 1; c >= 0; c--) {
      const double *v = V + (size_t)p * c;
      double d = 0.0;
      for (int i = c; i < p; i++) d += v[i] * x[i];
      d *= beta[c];
      for (int i = c; i < p; i++) x[i] -= d * v[i];
    }
  }
  free(R); free(V); free(beta); free(norms);
  return 0;
}
