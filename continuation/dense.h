/* dense.h — the small dense linear algebra the tracer needs (n ≤ CONT_MAX_N):
 * LU with partial pivoting and its determinant, and the null space of a
 * (n−1) × n matrix at a branch point. */
#ifndef CONT_DENSE_H
#define CONT_DENSE_H

/* Solve A x = b in place (A column-major n × n, overwritten by its LU).
 * Returns 0, or −1 if A is singular to working precision. *det (if not
 * NULL) receives det A. */
int cont_lu_solve(int n, double *A, double *b, double *det);

/* Eigen-decomposition of a symmetric n × n matrix by Jacobi rotations:
 * eigenvalues ascending in w, eigenvectors as columns of V. */
void cont_sym_eigen(int n, const double *A, double *w, double *V);

#endif
