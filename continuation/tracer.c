/* tracer.c — pseudo-arclength steps: predict, correct, adapt (see tracer.h). */
#include "cont/tracer.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cont/dense.h"
#include "cont/newton.h"
#include "internal.h"
#include "sparse.h"

struct cont_tracer {
  const cont_problem *p;
  cont_tracer_opts o;
  cont_newton *newton;
  cont_newton *fold_newton;     /* the folds' augmented system (locate.c), made on first use */
  cont_point cur, prev, next;   /* next: a step's trial point */
  double h;                   /* next step */
  /* the bordered square system of a correction */
  double *pred, *normal;
  /* a step's scratch: the current point, the predictor (weighted and not),
   * the trial point (weighted); and correct_at's start and normal */
  double *vc, *upred, *vpred, *vn, *at_start, *at_normal;
  /* scratch: n-vectors, F, the problem's J, and a dense n × n matrix
   * (dense problems) or the bordered pattern's values (sparse ones) */
  double *u, *v, *w, *F, *J, *A;
  /* sparse problems: the bordered pattern [J; cᵀ] and its factorization */
  cont_pattern bpat;
  long *bcolptr, *browind;
  cont_klu *klu;
  long evals;
};

long cont_problem_jacobian_size(const cont_problem *p)
{
  return p->pattern ? p->pattern->nnz : (long)(p->n - 1) * p->n;
}

void cont_problem_dense_jacobian(const cont_problem *p, const double *J, double *dense)
{
  const int n = p->n, m = n - 1;
  if (!p->pattern) {
    memcpy(dense, J, sizeof(double) * (size_t)m * (size_t)n);
    return;
  }
  memset(dense, 0, sizeof(double) * (size_t)m * (size_t)n);
  for (int j = 0; j < n; j++)
    for (long k = p->pattern->colptr[j]; k < p->pattern->colptr[j + 1]; k++)
      dense[p->pattern->rowind[k] + (long)m * j] = J[k];
}

int cont_point_init(cont_point *pt, const cont_problem *p)
{
  memset(pt, 0, sizeof *pt);
  pt->n = p->n;
  pt->nj = cont_problem_jacobian_size(p);
  pt->u = calloc((size_t)(2 * p->n) + (size_t)pt->nj, sizeof(double));
  if (!pt->u) return CONT_ENOMEM;
  pt->t = pt->u + p->n;
  pt->J = pt->t + p->n;
  return CONT_OK;
}

void cont_point_free(cont_point *pt)
{
  if (!pt) return;
  free(pt->u);
  pt->u = pt->t = pt->J = NULL;
}

void cont_point_copy(cont_point *dst, const cont_point *src)
{
  if (dst == src) return;
  double *u = dst->u, *t = dst->t, *J = dst->J;
  memcpy(u, src->u, sizeof(double) * (size_t)(2 * src->n + src->nj));
  *dst = *src;
  dst->u = u;
  dst->t = t;
  dst->J = J;
}

void cont_point_swap(cont_point *a, cont_point *b)
{
  cont_point x = *a;
  *a = *b;
  *b = x;
}

cont_unknowns cont_unknowns_all(void)
{
  cont_unknowns s;
  memset(&s, 0, sizeof s);
  s.count = -1;
  return s;
}

cont_unknowns cont_unknowns_none(void)
{
  cont_unknowns s;
  memset(&s, 0, sizeof s);
  return s;
}

/* j among the listed */
static int listed(const cont_unknowns *set, int j)
{
  for (int i = 0; i < set->count && i < CONT_MAX_WATCH; i++)
    if (set->k[i] == j) return 1;
  return 0;
}

/* the listed without j */
static void unlist(cont_unknowns *set, int j)
{
  int w = 0;
  for (int i = 0; i < set->count; i++)
    if (set->k[i] != j) set->k[w++] = set->k[i];
  set->count = w;
}

static int list(cont_unknowns *set, int j)
{
  if (listed(set, j)) return CONT_OK;
  if (set->count >= CONT_MAX_WATCH) return CONT_EINVAL;
  set->k[set->count++] = j;
  return CONT_OK;
}

int cont_unknowns_has(const cont_unknowns *set, int j)
{
  if (j < 0) return 0;
  if (set->count < 0) return 1;
  return set->except ? !listed(set, j) : listed(set, j);
}

int cont_unknowns_add(cont_unknowns *set, int k)
{
  if (k < 0) return CONT_EINVAL;
  if (set->count < 0) return CONT_OK;
  if (set->except) {
    unlist(set, k);
    return CONT_OK;
  }
  return list(set, k);
}

int cont_unknowns_remove(cont_unknowns *set, int k, int n)
{
  (void)n;
  if (k < 0) return CONT_EINVAL;
  if (set->count < 0) *set = (cont_unknowns){.count = 0, .except = 1};
  if (set->except) return list(set, k);
  unlist(set, k);
  return CONT_OK;
}

cont_tracer_opts cont_tracer_defaults(void)
{
  cont_tracer_opts o;
  o.h0 = 0.05;
  o.h_min = 1e-8;
  o.h_max = 0.5;
  o.max_angle = 0.4;
  o.max_miss = 0.05;
  o.newton_target = 3;
  o.newton_max = 3;
  o.ftol = 1e-10;
  o.accept = 1e-8;
  o.folds = cont_unknowns_all();
  o.quadratic = 1;
  o.fold_exact = 0;
  return o;
}

static double weight(const cont_problem *p, int j) { return p->scale ? p->scale[j] : 1.0; }

/* G(v) = [F(u); normal·(v − pred)] in weighted variables v_j = u_j / scale_j */
static int bordered_fdf(const double *v, double *G, double *JG, void *params)
{
  cont_tracer *tr = params;
  const cont_problem *p = tr->p;
  const int n = p->n, m = n - 1;
  double *u = tr->u, *F = tr->F, *J = tr->J;
  for (int j = 0; j < n; j++) u[j] = v[j] * weight(p, j);
  tr->evals++;
  if (p->fdf(u, F, JG ? J : NULL, p->params) != 0) return 1;
  double c = 0.0;
  for (int j = 0; j < n; j++) c += tr->normal[j] * (v[j] - tr->pred[j]);
  for (int i = 0; i < m; i++) G[i] = F[i];
  G[m] = c;
  if (JG && p->pattern) {
    cont_bordered_values(n, p->pattern, J, p->scale, tr->normal, JG);   /* weights: p->scale, or 1 */
  } else if (JG) {
    for (int j = 0; j < n; j++) {
      for (int i = 0; i < m; i++) JG[i + n * j] = J[i + m * j] * weight(p, j);
      JG[m + n * j] = tr->normal[j];
    }
  }
  return 0;
}

static int bordered_f(const double *v, double *G, void *params) { return bordered_fdf(v, G, NULL, params); }

int cont_tracer_check(const cont_tracer_opts *o, const char **why)
{
  const char *w = NULL;
  if (!(o->h_min > 0.0) || !(o->h_min <= o->h0) || !(o->h0 <= o->h_max) || !isfinite(o->h_max))
    w = "steps: need 0 < h_min <= h0 <= h_max < inf";
  else if (!(o->max_angle > 0.0) || !(o->max_angle < 3.2)) w = "max_angle: must lie in (0, pi]";
  else if (!(o->max_miss > 0.0)) w = "max_miss: must be > 0";
  else if (o->newton_target < 1 || o->newton_max < 1) w = "newton_target, newton_max: must be >= 1";
  else if (!(o->ftol > 0.0) || !(o->accept >= o->ftol)) w = "ftol, accept: need 0 < ftol <= accept";
  else if (o->folds.count > CONT_MAX_WATCH) w = "folds: a list of more unknowns than CONT_MAX_WATCH";
  if (why) *why = w;
  return w ? CONT_EINVAL : CONT_OK;
}

/* a problem the tracer can trace: n ≥ 2, an fdf, a pattern of n columns
 * and n − 1 rows whose row indices lie in range and ascend */
static int problem_ok(const cont_problem *p)
{
  if (!p || p->n < 2 || !p->fdf) return 0;
  const cont_pattern *q = p->pattern;
  if (!q) return 1;
  if (!q->colptr || !q->rowind || q->colptr[0] != 0 || q->colptr[p->n] != q->nnz || q->nnz <= 0) return 0;
  for (int j = 0; j < p->n; j++) {
    if (q->colptr[j + 1] < q->colptr[j]) return 0;
    for (long k = q->colptr[j]; k < q->colptr[j + 1]; k++)
      if (q->rowind[k] < 0 || q->rowind[k] >= p->n - 1 || (k > q->colptr[j] && q->rowind[k] <= q->rowind[k - 1]))
        return 0;
  }
  return 1;
}

cont_tracer *cont_tracer_create(const cont_problem *p, const cont_tracer_opts *o)
{
  if (!problem_ok(p)) return NULL;
  cont_tracer_opts opts = o ? *o : cont_tracer_defaults();
  if (cont_tracer_check(&opts, NULL) != CONT_OK) return NULL;
  cont_tracer *tr = calloc(1, sizeof *tr);
  if (!tr) return NULL;
  const size_t n = (size_t)p->n;
  tr->p = p;
  tr->o = opts;
  tr->pred = calloc(11 * n, sizeof(double));
  tr->F = calloc(n, sizeof(double));
  tr->J = calloc((size_t)cont_problem_jacobian_size(p), sizeof(double));
  if (!tr->pred || !tr->F || !tr->J) goto fail;
  tr->normal = tr->pred + n;
  tr->u = tr->normal + n;
  tr->v = tr->u + n;
  tr->w = tr->v + n;
  tr->vc = tr->w + n;
  tr->upred = tr->vc + n;
  tr->vpred = tr->upred + n;
  tr->vn = tr->vpred + n;
  tr->at_start = tr->vn + n;
  tr->at_normal = tr->at_start + n;
  if (p->pattern) {
    if (cont_bordered_pattern(p->n, p->pattern, &tr->bcolptr, &tr->browind) != 0) goto fail;
    tr->bpat = (cont_pattern){tr->bcolptr[n], tr->bcolptr, tr->browind};
    tr->A = calloc((size_t)tr->bpat.nnz, sizeof(double));
    tr->klu = cont_klu_create(p->n, tr->bcolptr, tr->browind);
    tr->newton = cont_newton_create_sparse(p->n, &tr->bpat);
  } else {
    tr->A = calloc(n * n, sizeof(double));
    tr->newton = cont_newton_create(p->n);
  }
  if (!tr->A || !tr->newton || (p->pattern && !tr->klu)) goto fail;
  if (cont_point_init(&tr->cur, p) || cont_point_init(&tr->prev, p) || cont_point_init(&tr->next, p)) goto fail;
  tr->h = tr->o.h0;
  return tr;
fail:
  cont_tracer_free(tr);
  return NULL;
}

void cont_tracer_free(cont_tracer *tr)
{
  if (!tr) return;
  cont_newton_free(tr->newton);
  cont_newton_free(tr->fold_newton);
  cont_klu_free(tr->klu);
  cont_point_free(&tr->cur);
  cont_point_free(&tr->prev);
  cont_point_free(&tr->next);
  free(tr->pred);
  free(tr->F);
  free(tr->J);
  free(tr->A);
  free(tr->bcolptr);
  free(tr->browind);
  free(tr);
}

static void to_weighted(const cont_problem *p, const double *u, double *v)
{
  for (int j = 0; j < p->n; j++) v[j] = u[j] / weight(p, j);
}

/* The unit tangent τ of [J; orientᵀ] τ = [0; 1] and det [J; τᵀ], J the
 * weighted m × n Jacobian with leading dimension ld (rows 0..m−1); A and
 * b scratch of n × n and n. */
static int tangent_det(int n, const double *J, int ld, const double *orient, cont_point *out, double *A,
                       double *b)
{
  const int m = n - 1;
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < m; i++) A[i + n * j] = J[i + ld * j];
    A[m + n * j] = orient[j];
    b[j] = 0.0;
  }
  b[m] = 1.0;
  if (cont_lu_solve(n, A, b, NULL) != 0) return -1;
  double norm = 0.0;
  for (int j = 0; j < n; j++) norm += b[j] * b[j];
  norm = sqrt(norm);
  if (!(norm > 0.0)) return -1;
  for (int j = 0; j < n; j++) out->t[j] = b[j] / norm;
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < m; i++) A[i + n * j] = J[i + ld * j];
    A[m + n * j] = out->t[j];
    b[j] = 0.0;
  }
  cont_lu_solve(n, A, b, &out->det);
  return 0;
}

/* The same for a sparse problem: J the weighted nonzeros in the problem's
 * pattern, [J; cᵀ] factored by KLU. */
static int tangent_det_sparse(cont_tracer *tr, const double *J, const double *orient, cont_point *out)
{
  const cont_problem *p = tr->p;
  const int n = p->n, m = n - 1;
  double *b = tr->v;
  cont_bordered_values(n, p->pattern, J, NULL, orient, tr->A);
  if (cont_klu_factor(tr->klu, tr->A) != 0) return -1;
  for (int j = 0; j < n; j++) b[j] = 0.0;
  b[m] = 1.0;
  if (cont_klu_solve(tr->klu, b) != 0) return -1;
  double norm = 0.0;
  for (int j = 0; j < n; j++) norm += b[j] * b[j];
  norm = sqrt(norm);
  if (!(norm > 0.0)) return -1;
  for (int j = 0; j < n; j++) out->t[j] = b[j] / norm;
  cont_bordered_values(n, p->pattern, J, NULL, out->t, tr->A);
  out->det = cont_klu_factor(tr->klu, tr->A) == 0 ? cont_klu_det(tr->klu) : 0.0;
  return 0;
}

/* the weighted Jacobian's nonzeros, from the bordered matrix's (rows 0..m−1) */
static void unborder(const cont_problem *p, const double *JG, double *J)
{
  long k = 0, l = 0;
  for (int j = 0; j < p->n; j++) {
    for (long e = p->pattern->colptr[j]; e < p->pattern->colptr[j + 1]; e++) J[l++] = JG[k++];
    k++;   /* row m */
  }
}

int cont_tracer_correct(cont_tracer *tr, const double *u_pred, const double *normal,
                        const double *orient, cont_point *out)
{
  const cont_problem *p = tr->p;
  const int n = p->n;
  double *v = tr->v;
  to_weighted(p, u_pred, tr->pred);
  memcpy(v, tr->pred, sizeof(double) * n);
  memcpy(tr->normal, normal, sizeof(double) * n);
  cont_system sys = {n, bordered_f, bordered_fdf, tr, p->pattern ? &tr->bpat : NULL};
  cont_newton_opts no = cont_newton_defaults();
  double rs = p->residual_scale ? p->residual_scale(u_pred, p->params) : 1.0;
  no.ftol = rs * tr->o.ftol;
  no.accept = rs * tr->o.accept;
  no.max_iter = tr->o.newton_max;
  /* a corrector that does not converge from the predictor within a few
   * plain Newton steps means the step was too long: shrinking it is far
   * cheaper than a line search's trial points (a failed search measured
   * 40–76 evaluations) */
  no.linesearch = 0;
  double vnorm = 0.0;
  for (int j = 0; j < n; j++) vnorm += v[j] * v[j];
  no.max_step = 0.5 * (1.0 + sqrt(vnorm));   /* KINSOL's default (1000|v|) can throw angles through turns */
  /* Newton converges quadratically here: after a step of size δ the error
   * is ~δ², so a step below 1e-2 √ftol leaves u converged far below ftol.
   * Stopping there (accepting if F is below opts.accept) saves the
   * iterations that would only chase the residual's evaluation noise,
   * which at rtol 1e-12 lies above ftol (measured 1–2e-11) */
  no.steptol = 1e-2 * sqrt(no.ftol) * (1.0 + sqrt(vnorm));
  cont_newton_stats st;
  int rc = cont_newton_solve(tr->newton, &sys, v, &no, &st);
  if (rc != CONT_OK) return rc;
  const double *JG = cont_newton_jacobian(tr->newton);
  if (!JG) return CONT_EFUNC;
  for (int j = 0; j < n; j++) out->u[j] = v[j] * weight(p, j);
  if (p->pattern) {
    unborder(p, JG, tr->J);
    if (tangent_det_sparse(tr, tr->J, orient, out) != 0) return CONT_ENOCONV;
    for (int j = 0; j < n; j++)
      for (long k = p->pattern->colptr[j]; k < p->pattern->colptr[j + 1]; k++) out->J[k] = tr->J[k] / weight(p, j);
  } else {
    if (tangent_det(n, JG, n, orient, out, tr->A, tr->u) != 0) return CONT_ENOCONV;
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n - 1; i++) out->J[i + (n - 1) * j] = JG[i + n * j] / weight(p, j);
  }
  out->iterations = st.iterations;
  out->residual = st.residual;
  out->invariant = 0;      /* evaluated by the step, and only for a point it would accept */
  return CONT_OK;
}

int cont_tracer_correct_at(cont_tracer *tr, const double *u, int k, double value, const double *orient,
                           cont_point *out)
{
  const int n = tr->p->n;
  double *start = tr->at_start, *normal = tr->at_normal;
  memcpy(start, u, sizeof(double) * n);
  memset(normal, 0, sizeof(double) * n);
  start[k] = value;
  normal[k] = 1.0;     /* e_k, weighted or not: the hyperplane v_k = const */
  int rc = cont_tracer_correct(tr, start, normal, orient, out);
  if (rc != CONT_OK) return rc;
  /* the hyperplane's equation is linear: Newton meets it to round-off */
  if (!(fabs(out->u[k] - value) <= 1e-12 * (1.0 + fabs(value)))) return CONT_ENOCONV;
  out->u[k] = value;
  return CONT_OK;
}

int cont_tracer_point_at(cont_tracer *tr, const double *u, const double *J, const double *orient,
                         double residual, cont_point *out)
{
  const cont_problem *p = tr->p;
  const int n = p->n, m = n - 1;
  double *Jw = tr->J, *o = tr->w;
  to_weighted(p, orient, o);
  memcpy(out->u, u, sizeof(double) * n);
  memcpy(out->J, J, sizeof(double) * (size_t)out->nj);
  if (p->pattern) {
    for (int j = 0; j < n; j++)
      for (long k = p->pattern->colptr[j]; k < p->pattern->colptr[j + 1]; k++) Jw[k] = J[k] * weight(p, j);
    if (tangent_det_sparse(tr, Jw, o, out) != 0) return CONT_ENOCONV;
  } else {
    for (int j = 0; j < n; j++)
      for (int i = 0; i < m; i++) Jw[i + m * j] = J[i + m * j] * weight(p, j);
    if (tangent_det(n, Jw, m, o, out, tr->A, tr->u) != 0) return CONT_ENOCONV;
  }
  out->h = 0.0;
  out->iterations = 0;
  out->residual = residual;
  out->invariant = 0;
  return CONT_OK;
}

int cont_tracer_start(cont_tracer *tr, const double *u0, const double *direction)
{
  double *dir = malloc(sizeof(double) * (size_t)tr->p->n);
  if (!dir) return CONT_ENOMEM;
  to_weighted(tr->p, direction, dir);
  cont_point *pt = &tr->next;
  int rc = cont_tracer_correct(tr, u0, dir, dir, pt);
  free(dir);
  if (rc != CONT_OK) return rc;
  pt->h = 0.0;
  if (tr->p->invariant) pt->invariant = tr->p->invariant(pt->u, tr->p->params);
  cont_point_copy(&tr->cur, pt);
  cont_point_copy(&tr->prev, pt);
  tr->h = tr->o.h0;
  return CONT_OK;
}

/* a fold in a masked unknown between two points: its tangent changed sign */
static int fold_between(const cont_tracer *tr, const cont_point *a, const cont_point *b)
{
  for (int j = 0; j < tr->p->n; j++)
    if (cont_unknowns_has(&tr->o.folds, j) && (a->t[j] > 0.0) != (b->t[j] > 0.0)) return 1;
  return 0;
}

/* Two folds of a masked unknown inside one step (an S-pair), seen by the
 * cubic Hermite interpolant of u_j through a and b with slopes h t_j: its
 * slope, a quadratic in σ ∈ [0, 1], dips to the other sign and back while
 * both ends have the same sign.  It costs no evaluation; a step it flags
 * is retried shorter.  (Without it, the S-pair 6.6e-4 apart in Δ0 on the
 * γ = 50 drag curve was stepped over at some step caps.) */
void cont_hermite_slope(const cont_tracer *tr, const cont_point *a, const cont_point *b, double h, int k,
                        double coef[3])
{
  const double w = weight(tr->p, k), ma = h * a->t[k] * w, mb = h * b->t[k] * w, D = b->u[k] - a->u[k];
  coef[0] = -6.0 * D + 3.0 * ma + 3.0 * mb;
  coef[1] = 6.0 * D - 4.0 * ma - 2.0 * mb;
  coef[2] = ma;
}

void cont_hermite_at(const cont_tracer *tr, const cont_point *a, const cont_point *b, double h, double sigma,
                     double *u, double *t)
{
  const cont_problem *p = tr->p;
  const double s = sigma, s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  double tn = 0.0;
  for (int j = 0; j < p->n; j++) {
    const double w = weight(p, j);
    const double twj = (d00 * a->u[j] + d01 * b->u[j]) / w + d10 * h * a->t[j] + d11 * h * b->t[j];
    if (u) u[j] = h00 * a->u[j] + h10 * h * a->t[j] * w + h01 * b->u[j] + h11 * h * b->t[j] * w;
    if (t) t[j] = twj;
    tn += twj * twj;
  }
  if (t)
    for (int j = 0; j < p->n; j++) t[j] /= sqrt(tn);
}

static int fold_pair_within(const cont_tracer *tr, const cont_point *a, const cont_point *b, double h)
{
  const cont_problem *p = tr->p;
  for (int j = 0; j < p->n; j++) {
    if (!cont_unknowns_has(&tr->o.folds, j)) continue;
    double q[3];
    cont_hermite_slope(tr, a, b, h, j, q);
    const double A = q[0], B = q[1], ma = q[2];
    if ((a->t[j] > 0.0) != (b->t[j] > 0.0)) continue;   /* one fold: located as usual */
    if (A == 0.0) continue;
    const double sig = -B / (2.0 * A);
    if (!(sig > 0.0 && sig < 1.0)) continue;
    const double slope = (A * sig + B) * sig + ma;
    /* a dip of round-off size (a component that barely moves) is no pair */
    if ((slope > 0.0) != (ma > 0.0) && fabs(slope) > 1e-8 * h * weight(p, j)) return 1;
  }
  return 0;
}

void cont_tracer_limit_step(cont_tracer *tr, double h)
{
  if (h < tr->h) tr->h = fmax(tr->o.h_min, h);
}

double cont_tracer_next_step(const cont_tracer *tr) { return tr->h; }

int cont_tracer_step(cont_tracer *tr)
{
  const cont_problem *p = tr->p;
  const int n = p->n;
  const cont_point *c = &tr->cur;
  double *vc = tr->vc, *upred = tr->upred, *vpred = tr->vpred, *vn = tr->vn;
  int status = CONT_ENOCONV;
  to_weighted(p, c->u, vc);
  for (;;) {
    double h = tr->h;
    /* second-order predictor: the tangent's change over the last step
     * estimates the curvature, which takes the predictor's miss from
     * O(h²) to O(h³) and saves Newton iterations */
    const cont_point *pv = &tr->prev;
    double bend = c->h > 0.0 && tr->o.quadratic ? 0.5 * h * h / c->h : 0.0;
    for (int j = 0; j < n; j++) {
      vpred[j] = vc[j] + h * c->t[j] + bend * (c->t[j] - pv->t[j]);
      upred[j] = vpred[j] * weight(p, j);
    }
    cont_point *nx = &tr->next;
    int rc = cont_tracer_correct(tr, upred, c->t, c->t, nx);
    int ok = rc == CONT_OK;
    double cosang = 0.0, miss = 0.0, advance = 0.0;
    if (ok) {
      to_weighted(p, nx->u, vn);
      for (int j = 0; j < n; j++) {
        cosang += nx->t[j] * c->t[j];
        miss += (vn[j] - vpred[j]) * (vn[j] - vpred[j]);
        advance += (vn[j] - vc[j]) * c->t[j];
      }
      miss = sqrt(miss);
      double angle = acos(fmin(1.0, cosang));
      /* refuse: turned too far, went backwards, or changed invariant with
       * no fold in between (unless the step cannot shrink further) */
      if (angle > 2.0 * tr->o.max_angle || advance <= 0.0 || miss > 2.0 * tr->o.max_miss)
        ok = 0;
      else if (fold_pair_within(tr, c, nx, h) && h > 4.0 * tr->o.h_min)
        ok = 0;
      else if (p->invariant && (nx->invariant = p->invariant(nx->u, p->params)) != c->invariant
               && !fold_between(tr, c, nx) && h > 4.0 * tr->o.h_min)
        ok = 0;
      if (ok) {
        nx->h = h;
        /* prev ← cur ← next, the old prev the next trial's storage */
        cont_point_swap(&tr->prev, &tr->cur);
        cont_point_swap(&tr->cur, &tr->next);
        double f = 2.0;
        if (angle > 0.0) f = fmin(f, tr->o.max_angle / angle);
        if (miss > 0.0) f = fmin(f, sqrt(tr->o.max_miss / miss));
        const int its = tr->cur.iterations;
        if (its > tr->o.newton_target) f = fmin(f, (double)tr->o.newton_target / its);
        f = fmax(f, 0.5);
        tr->h = fmin(tr->o.h_max, fmax(tr->o.h_min, f * h));
        status = CONT_OK;
        break;
      }
    }
    if (rc == CONT_ENOMEM) {
      status = rc;
      break;
    }
    if (h <= tr->o.h_min) break;
    tr->h = fmax(tr->o.h_min, 0.4 * h);
  }
  return status;
}

cont_newton *cont_tracer_fold_newton(cont_tracer *tr)
{
  if (!tr->fold_newton) tr->fold_newton = cont_newton_create(tr->p->n);
  return tr->fold_newton;
}

const cont_point *cont_tracer_point(const cont_tracer *tr) { return &tr->cur; }
const cont_point *cont_tracer_previous(const cont_tracer *tr) { return &tr->prev; }
long cont_tracer_evals(const cont_tracer *tr) { return tr->evals; }
const cont_problem *cont_tracer_problem(const cont_tracer *tr) { return tr->p; }
double cont_tracer_ftol(const cont_tracer *tr) { return tr->o.ftol; }

double cont_tracer_accept(const cont_tracer *tr) { return tr->o.accept; }

const cont_tracer_opts *cont_tracer_options(const cont_tracer *tr) { return &tr->o; }
