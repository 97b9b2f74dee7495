/* dense.c — LU solve and symmetric eigenproblems for tiny matrices. */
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

int cont_sym_eigen(int n, const double *A, double *w, double *V)
{
  double *a = malloc(sizeof(double) * (size_t)n * (size_t)n);
  if (!a) return -1;
  memcpy(a, A, sizeof(double) * (size_t)n * (size_t)n);
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) V[i + n * j] = i == j;
  for (int sweep = 0; sweep < 100; sweep++) {
    double off = 0.0;
    for (int p = 0; p < n; p++)
      for (int q = p + 1; q < n; q++) off += a[p + n * q] * a[p + n * q];
    if (off < 1e-300) break;
    for (int p = 0; p < n; p++)
      for (int q = p + 1; q < n; q++) {
        double apq = a[p + n * q];
        if (apq == 0.0) continue;
        double theta = (a[q + n * q] - a[p + n * p]) / (2.0 * apq);
        double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < n; k++) {
          double akp = a[k + n * p], akq = a[k + n * q];
          a[k + n * p] = c * akp - s * akq;
          a[k + n * q] = s * akp + c * akq;
        }
        for (int k = 0; k < n; k++) {
          double apk = a[p + n * k], aqk = a[q + n * k];
          a[p + n * k] = c * apk - s * aqk;
          a[q + n * k] = s * apk + c * aqk;
        }
        for (int k = 0; k < n; k++) {
          double vkp = V[k + n * p], vkq = V[k + n * q];
          V[k + n * p] = c * vkp - s * vkq;
          V[k + n * q] = s * vkp + c * vkq;
        }
      }
  }
  for (int i = 0; i < n; i++) w[i] = a[i + n * i];
  /* sort ascending */
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++)
      if (w[j] < w[i]) {
        double t = w[i];
        w[i] = w[j];
        w[j] = t;
        for (int k = 0; k < n; k++) {
          double v = V[k + n * i];
          V[k + n * i] = V[k + n * j];
          V[k + n * j] = v;
        }
      }
  free(a);
  return 0;
}
