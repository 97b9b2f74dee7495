/* dense.h — the dense linear algebra of the generic layer: LU with partial
 * pivoting and its determinant, and null vectors by QR (at folds and
 * branch points).  Any n; the caller owns every array. */
#ifndef CONT_DENSE_H
#define CONT_DENSE_H

#ifdef __cplusplus
extern "C" {
#endif

/* Solve A x = b in place (A column-major n × n, overwritten by its LU).
 * Returns 0, or −1 if A is singular to working precision. *det (if not
 * NULL) receives det A. */
int cont_lu_solve(int n, double *A, double *b, double *det);

/* Null vectors by QR: B (p × q, column-major) factored B P = Q R by
 * Householder reflections with column pivoting; the last k columns of Q
 * (p each, orthonormal) into out.  For B = Aᵀ of an m × n matrix A of
 * rank n − k they span A's null space, to the accuracy of A itself (no
 * normal equations: the condition number is not squared).  0, or −1
 * (bad sizes, no memory). */
int cont_qr_null(int p, int q, const double *B, int k, double *out);

#ifdef __cplusplus
}
#endif

#endif
