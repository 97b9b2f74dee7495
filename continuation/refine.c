/* refine.c — chord correction of a traced point at a higher accuracy (see refine.h). */
#include "refine.h"

#include <math.h>
#include <string.h>

#include "dense.h"

cont_refine_opts cont_refine_defaults(void)
{
  cont_refine_opts o = {4, 1e-8};
  return o;
}

static double weight(const cont_problem *p, int j) { return p->scale ? p->scale[j] : 1.0; }

void cont_refiner_init(cont_refiner *r, const cont_problem *p, const cont_point *pt, const double *normal,
                       const cont_refine_opts *o)
{
  memset(r, 0, sizeof *r);
  r->p = p;
  r->o = o ? *o : cont_refine_defaults();
  memcpy(r->u, pt->u, sizeof(double) * p->n);
  memcpy(r->J, pt->J, sizeof(double) * (p->n - 1) * p->n);
  for (int j = 0; j < p->n; j++) r->normal[j] = normal[j] / weight(p, j);
}

int cont_refiner_iterate(cont_refiner *r)
{
  const cont_problem *p = r->p;
  const int n = p->n, m = n - 1;
  double F[CONT_MAX_N], A[CONT_MAX_N * CONT_MAX_N], d[CONT_MAX_N];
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
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < m; i++) A[i + n * j] = r->J[i + m * j];
    A[m + n * j] = r->normal[j];
  }
  if (cont_lu_solve(n, A, d, NULL) != 0) return CONT_ENOCONV;
  double size = 0.0;
  for (int j = 0; j < n; j++) {
    r->correction[j] = d[j];
    size = fmax(size, fabs(d[j]) / (1.0 + fabs(r->u[j])));
  }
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
  cont_refiner_init(r, p, pt, normal, o);
  int rc;
  while ((rc = cont_refiner_iterate(r)) == CONT_CONTINUE) {}
  return rc;
}
