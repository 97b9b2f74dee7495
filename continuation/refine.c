/* refine.c — chord correction of a traced point at a higher accuracy (see refine.h). */
#include "cont/refine.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cont/dense.h"
#include "sparse.h"

cont_refine_opts cont_refine_defaults(void)
{
  cont_refine_opts o = {4, 1e-8};
  return o;
}

static double weight(const cont_problem *p, int j) { return p->scale ? p->scale[j] : 1.0; }

int cont_refiner_init(cont_refiner *r, const cont_problem *p, const cont_point *pt, const double *normal,
                      const cont_refine_opts *o)
{
  memset(r, 0, sizeof *r);
  r->p = p;
  r->o = o ? *o : cont_refine_defaults();
  const size_t n = (size_t)p->n, nj = (size_t)cont_problem_jacobian_size(p);
  r->u = calloc(4 * n + nj, sizeof(double));
  if (!r->u) return CONT_ENOMEM;
  r->correction = r->u + n;
  r->normal = r->correction + n;
  r->F = r->normal + n;
  r->J = r->F + n;
  memcpy(r->u, pt->u, sizeof(double) * n);
  memcpy(r->J, pt->J, sizeof(double) * nj);
  for (int j = 0; j < p->n; j++) r->normal[j] = normal[j] / weight(p, j);
  if (p->pattern) {
    /* [J; normalᵀ] is the same at every chord step: factor it once */
    long *cp, *ri;
    if (cont_bordered_pattern(p->n, p->pattern, &cp, &ri) != 0) return CONT_ENOMEM;
    r->A = malloc(sizeof(double) * (size_t)cp[n]);
    r->klu = r->A ? cont_klu_create(p->n, cp, ri) : NULL;
    free(cp);
    free(ri);
    if (!r->klu) return CONT_ENOMEM;
    cont_bordered_values(p->n, p->pattern, r->J, NULL, r->normal, r->A);
    if (cont_klu_factor(r->klu, r->A) != 0) {
      cont_klu_free(r->klu);
      r->klu = NULL;   /* singular: iterate says so */
    }
  } else {
    r->A = malloc(sizeof(double) * n * n);
    if (!r->A) return CONT_ENOMEM;
  }
  return CONT_OK;
}

void cont_refiner_free(cont_refiner *r)
{
  if (!r) return;
  cont_klu_free(r->klu);
  free(r->A);
  free(r->u);
  r->klu = NULL;
  r->A = r->u = r->correction = r->normal = r->F = r->J = NULL;
}

int cont_refiner_iterate(cont_refiner *r)
{
  const cont_problem *p = r->p;
  const int n = p->n, m = n - 1;
  if (!r->u || !r->A) return CONT_ENOMEM;
  double *F = r->F, *A = r->A, *d = r->correction;
  if (p->fdf(r->u, F, NULL, p->params) != 0) return CONT_EFUNC;
  r->evaluations++;
  /* [J; normal_j / w_j] δ = [F; 0]: the hyperplane is linear, so every
   * chord step stays on it */
  r->residual = 0.0;
  for (int i = 0; i < m; i++) {
    d[i] = F[i];
    r->residual = fmax(r->residual, fabs(F[i]));
  }
  d[m] = 0.0;
  if (p->pattern) {
    if (!r->klu || cont_klu_solve(r->klu, d) != 0) return CONT_ENOCONV;
  } else {
    for (int j = 0; j < n; j++) {
      for (int i = 0; i < m; i++) A[i + n * j] = r->J[i + m * j];
      A[m + n * j] = r->normal[j];
    }
    if (cont_lu_solve(n, A, d, NULL) != 0) return CONT_ENOCONV;
  }
  double size = 0.0;
  for (int j = 0; j < n; j++) size = fmax(size, fabs(d[j]) / (1.0 + fabs(r->u[j])));
  if (!isfinite(size)) return CONT_ENOCONV;
  /* settled: a correction within tol after a step, or one within tol/100
   * at the path's point itself (the path was already as good) */
  if (size <= (r->evaluations > 1 ? r->o.tol : 0.01 * r->o.tol)) return CONT_OK;
  if (r->evaluations >= r->o.max_evals) return CONT_ENOCONV;
  for (int j = 0; j < n; j++) r->u[j] -= d[j];
  return CONT_CONTINUE;
}

int cont_refine(cont_refiner *r, const cont_problem *p, const cont_point *pt, const double *normal,
                const cont_refine_opts *o)
{
  int rc = cont_refiner_init(r, p, pt, normal, o);
  if (rc != CONT_OK) return rc;
  while ((rc = cont_refiner_iterate(r)) == CONT_CONTINUE) {}
  return rc;
}
