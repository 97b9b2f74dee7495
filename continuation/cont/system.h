/* system.h — a square nonlinear system F(u) = 0 with its exact Jacobian,
 * and the status codes every libcont function returns.
 *
 * The generic layer's view of any problem: it knows nothing of what the
 * unknowns mean.  As in GSL's multiroots, a problem is a size, function
 * pointers and an opaque params pointer; fdf gives F and J together
 * because computing the Jacobian often yields F for free.  The Jacobian
 * is dense and column-major, J[i + n*j] = ∂F_i/∂u_j, unless the system
 * has a sparsity pattern: then J holds the nonzeros in the pattern's
 * compressed-column order (J[k] is row rowind[k] of the column j with
 * colptr[j] ≤ k < colptr[j+1]). */
#ifndef CONT_SYSTEM_H
#define CONT_SYSTEM_H

#ifdef __cplusplus
extern "C" {
#endif

/* libcont's status codes occupy 0..99: a library built on it (balloon)
 * numbers its own from 100 and keeps CONT_OK as its success, so one
 * strerror can name every code a caller meets. */
typedef enum {
  CONT_OK = 0,
  CONT_EFUNC,      /* the problem's f or fdf failed at a requested point */
  CONT_ENOCONV,    /* Newton did not converge */
  CONT_ENOMEM,
  CONT_EINVAL,     /* an argument or option out of its domain */
  CONT_CONTINUE    /* an iteration the caller drives took a step and is not done */
} cont_status;

/* A phrase for a cont_status ("unknown status" outside 0..99's codes). */
const char *cont_strerror(int status);

/* Compressed-column sparsity pattern of a Jacobian (rows sorted in each column). */
typedef struct {
  long nnz;
  const long *colptr;   /* columns + 1 entries, colptr[0] = 0, colptr[columns] = nnz */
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

#ifdef __cplusplus
}
#endif

#endif
