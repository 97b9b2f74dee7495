/* locate.c — zeros of test functions along the curve, and branch switching. */
#include "locate.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "dense.h"

double cont_test_fold(const cont_point *pt, void *ctx) { return pt->t[*(const int *)ctx]; }

double cont_test_branch(const cont_point *pt, void *ctx)
{
  (void)ctx;
  return pt->det;
}

double cont_test_event(const cont_point *pt, void *ctx)
{
  const cont_event *e = ctx;
  return pt->u[e->k] - e->value;
}

static double weight(const cont_problem *p, int j) { return p->scale ? p->scale[j] : 1.0; }

typedef struct {
  cont_tracer *tr;
  const cont_point *a;
  int n;
  double chord[CONT_MAX_N];     /* b − a in the unknowns */
  double normal[CONT_MAX_N];    /* the chord in weighted units */
  int evaluations;
} chord;

static int point_at(chord *c, double sigma, cont_point *out)
{
  double u[CONT_MAX_N];
  for (int j = 0; j < c->n; j++) u[j] = c->a->u[j] + sigma * c->chord[j];
  c->evaluations++;
  return cont_tracer_correct(c->tr, u, c->normal, c->a->t, out);
}

int cont_locate(cont_tracer *tr, const cont_point *a, const cont_point *b, cont_test_fn psi,
                void *ctx, double sigma_tol, cont_located *out)
{
  const cont_problem *p = cont_tracer_problem(tr);
  chord c = {tr, a, p->n, {0}, {0}, 0};
  for (int j = 0; j < p->n; j++) {
    c.chord[j] = b->u[j] - a->u[j];
    c.normal[j] = c.chord[j] / weight(p, j);
  }
  /* Brent's zeroin on σ ∈ [0, 1], keeping the curve points with the σs */
  double sa = 0.0, sb = 1.0, fa = psi(a, ctx), fb = psi(b, ctx);
  cont_point pa = *a, pb = *b, pc;
  if ((fa > 0.0) == (fb > 0.0) && fa != 0.0 && fb != 0.0) return CONT_EINVAL;
  double sc = sa, fc = fa, d = sb - sa, e = d;
  pc = pa;
  for (int it = 0; it < 100; it++) {
    if ((fb > 0.0) == (fc > 0.0)) {
      sc = sa; fc = fa; pc = pa;
      d = e = sb - sa;
    }
    if (fabs(fc) < fabs(fb)) {
      sa = sb; fa = fb; pa = pb;
      sb = sc; fb = fc; pb = pc;
      sc = sa; fc = fa; pc = pa;
    }
    double tol1 = 2.0 * DBL_EPSILON * fabs(sb) + 0.5 * sigma_tol, xm = 0.5 * (sc - sb);
    if (fabs(xm) <= tol1 || fb == 0.0) break;
    if (fabs(e) >= tol1 && fabs(fa) > fabs(fb)) {
      double s = fb / fa, pp, q;
      if (sa == sc) {
        pp = 2.0 * xm * s;
        q = 1.0 - s;
      } else {
        double qq = fa / fc, r = fb / fc;
        pp = s * (2.0 * xm * qq * (qq - r) - (sb - sa) * (r - 1.0));
        q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (pp > 0.0) q = -q;
      pp = fabs(pp);
      if (2.0 * pp < fmin(3.0 * xm * q - fabs(tol1 * q), fabs(e * q))) {
        e = d;
        d = pp / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    sa = sb; fa = fb; pa = pb;
    sb += fabs(d) > tol1 ? d : (xm > 0.0 ? tol1 : -tol1);
    int rc = point_at(&c, sb, &pb);
    if (rc != CONT_OK) return rc;
    fb = psi(&pb, ctx);
  }
  out->at = pb;
  out->lo = pb;
  out->hi = pc;
  double norm = 0.0;
  for (int j = 0; j < p->n; j++) norm += c.normal[j] * c.normal[j];
  for (int j = 0; j < p->n; j++) out->chord[j] = c.normal[j] / sqrt(norm);
  out->evaluations = c.evaluations;
  return CONT_OK;
}

int cont_switch(cont_tracer *tr, const cont_located *loc, double eps, int side, double *u_start,
                double *direction)
{
  const cont_problem *p = cont_tracer_problem(tr);
  const cont_point *bp = &loc->at;
  const int n = p->n, m = n - 1;
  double F[CONT_MAX_N], J[CONT_MAX_N * CONT_MAX_N];
  if (p->fdf(bp->u, F, J, p->params) != 0) return CONT_EFUNC;
  /* null space of J (weighted): the two smallest eigenvectors of JᵀJ */
  double JtJ[CONT_MAX_N * CONT_MAX_N], w[CONT_MAX_N], V[CONT_MAX_N * CONT_MAX_N];
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      double s = 0.0;
      for (int k = 0; k < m; k++) s += J[k + m * i] * weight(p, i) * J[k + m * j] * weight(p, j);
      JtJ[i + n * j] = s;
    }
  cont_sym_eigen(n, JtJ, w, V);
  /* the direction in span{V0, V1} orthogonal to the current tangent */
  double phi[CONT_MAX_N], a0 = 0.0, a1 = 0.0;
  for (int j = 0; j < n; j++) {
    a0 += V[j] * loc->chord[j];
    a1 += V[j + n] * loc->chord[j];
  }
  double norm = 0.0;
  for (int j = 0; j < n; j++) {
    phi[j] = a1 * V[j] - a0 * V[j + n];
    norm += phi[j] * phi[j];
  }
  norm = sqrt(norm);
  if (!(norm > 0.0)) return CONT_EINVAL;
  for (int j = 0; j < n; j++) phi[j] = side * phi[j] / norm;
  double u[CONT_MAX_N];
  for (int j = 0; j < n; j++) u[j] = bp->u[j] + eps * phi[j] * weight(p, j);
  cont_point pt;
  int rc = cont_tracer_correct(tr, u, phi, phi, &pt);
  if (rc != CONT_OK) return rc;
  memcpy(u_start, pt.u, sizeof(double) * n);
  for (int j = 0; j < n; j++) direction[j] = pt.t[j] * weight(p, j);
  return CONT_OK;
}
