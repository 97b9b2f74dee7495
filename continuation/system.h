/* system.h — a square nonlinear system F(u) = 0 with its exact Jacobian.
 *
 * The generic layer's view of any problem: it knows nothing of balloons.
 * As in GSL's multiroots, a problem is a size, function pointers and an
 * opaque params pointer; fdf gives F and J together because computing the
 * Jacobian (here: integrating sensitivities) yields F for free.  The
 * Jacobian is dense and column-major, J[i + n*j] = ∂F_i/∂u_j, unless the
 * system has a sparsity pattern: then J holds the nonzeros in the
 * pattern's compressed-column order (J[k] is row rowind[k] of the column
 * j with colptr[j] ≤ k < colptr[j+1]). */
#ifndef CONT_SYSTEM_H
#define CONT_SYSTEM_H

typedef enum {
  CONT_OK = 0,
  CONT_EFUNC,      /* the problem's f or fdf failed at a requested point */
  CONT_ENOCONV,    /* Newton did not converge */
  CONT_ENOMEM,
  CONT_EINVAL,
  CONT_CONTINUE    /* an iteration the caller drives took a step and is not done */
} cont_status;

/* Compressed-column sparsity pattern of a Jacobian (rows sorted in each column). */
typedef struct {
  long nnz;
  const long *colptr;   /* n + 1 entries, colptr[0] = 0, colptr[n] = nnz */
  const long *rowind;   /* nnz row indices */
} cont_pattern;

typedef struct {
  int n;
  /* return 0 on success, non-zero if F (or J) cannot be evaluated at u */
  int (*f)(const double *u, double *F, void *params);
  int (*fdf)(const double *u, double *F, double *J, void *params);
  void *params;
  const cont_pattern *pattern;   /* NULL: dense J */
} cont_system;

const char *cont_strerror(int status);

#endif
