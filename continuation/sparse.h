/* sparse.h — the sparse linear algebra the tracer needs for problems that
 * declare a pattern: the bordered pattern [J; cᵀ] (J's rows and a dense
 * last row), and LU of such a matrix by KLU, with its determinant.
 * Private to libcont. */
#ifndef CONT_SPARSE_H
#define CONT_SPARSE_H

#include "cont/system.h"

/* The n × n pattern of [J; cᵀ], J (n−1) × n with pattern p: column j is
 * J's column j then row n − 1.  colptr (n + 1) and rowind (p->nnz + n)
 * are allocated; 0, or −1 without memory. */
int cont_bordered_pattern(int n, const cont_pattern *p, long **colptr, long **rowind);

/* [J·diag(w); cᵀ] into values in the bordered pattern's order (w NULL: 1). */
void cont_bordered_values(int n, const cont_pattern *p, const double *J, const double *w, const double *c,
                          double *values);

typedef struct cont_klu cont_klu;

/* A factorization for one n × n pattern (copied; its symbolic analysis
 * is kept from one matrix to the next). */
cont_klu *cont_klu_create(int n, const long *colptr, const long *rowind);
void cont_klu_free(cont_klu *k);

/* Factor the matrix with these values: 0, or −1 when it is singular. */
int cont_klu_factor(cont_klu *k, const double *values);

/* x ← A⁻¹ x with the last factorization. */
int cont_klu_solve(cont_klu *k, double *x);

/* det A of the last factorization (its sign exact; ±∞ or 0 past double's range). */
double cont_klu_det(cont_klu *k);

#endif
