/* dense.h — the dense linear algebra of the generic layer: LU with partial
 * pivoting and its determinant, and symmetric eigenproblems (null spaces
 * at folds and branch points).  Any n; the caller owns every array. */
#ifndef CONT_DENSE_H
#define CONT_DENSE_H

#ifdef __cplusplus
extern "C" {
#endif

/* Solve A x = b in place (A column-major n × n, overwritten by its LU).
 * Returns 0, or −1 if A is singular to working precision. *det (if not
 * NULL) receives det A. */
int cont_lu_solve(int n, double *A, double *b, double *det);

/* Eigen-decomposition of a symmetric n × n matrix by Jacobi rotations:
 * eigenvalues ascending in w, eigenvectors as columns of V.  0, or −1
 * without memory. */
int cont_sym_eigen(int n, const double *A, double *w, double *V);

#ifdef __cplusplus
}
#endif

#endif
