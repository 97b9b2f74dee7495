/* locate.c — zeros of test functions along the curve, and branch switching. */
#include "locate.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "dense.h"
#include "newton.h"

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

/* (b − a) in weighted units, normalised: a located point's branch direction */
static void unit_chord(const cont_problem *p, const cont_point *a, const cont_point *b, double *chord)
{
  double norm = 0.0;
  for (int j = 0; j < p->n; j++) {
    chord[j] = (b->u[j] - a->u[j]) / weight(p, j);
    norm += chord[j] * chord[j];
  }
  for (int j = 0; j < p->n; j++) chord[j] /= sqrt(norm);
}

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
  unit_chord(p, a, b, out->chord);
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

typedef struct {
  const cont_problem *p;
  int k;
  double b[CONT_MAX_N], c[CONT_MAX_N];
  cont_fold_stats *stats;
  double last[3][CONT_MAX_N];   /* the last three points evaluated with J: Newton's iterates */
  int nlast;
  double J[CONT_MAX_N * CONT_MAX_N], F_res;   /* ∂F/∂u and max |F| at the last of them */
  /* the second derivative D²F[ṽ, ·] the test function's gradient is made
   * of, kept from the point it was evaluated at (a chord in that row
   * alone: F's rows are exact at every iterate) and evaluated again only
   * when the residual stops falling fast */
  double H[CONT_MAX_N * CONT_MAX_N];
  int have_H;
  double last_res, floor;   /* the residual at the last iterate; its noise floor */
  int exact;                /* second derivatives at every iterate */
} fold_system;

/* rows 0..m−1 of M (or Mᵀ) = [[A, b], [cᵀ, 0]], A = J without column k */
static void bordered(const fold_system *fs, const double *J, int transpose, double *M)
{
  const int n = fs->p->n, m = n - 1;
  for (int i = 0; i < m; i++) {
    for (int jj = 0, j = 0; j < n; j++) {
      if (j == fs->k) continue;
      double a = J[i + m * j];
      if (transpose) M[jj + n * i] = a; else M[i + n * jj] = a;
      jj++;
    }
  }
  for (int i = 0; i < m; i++) {
    if (transpose) {
      M[i + n * m] = fs->c[i];
      M[m + n * i] = fs->b[i];
    } else {
      M[i + n * m] = fs->b[i];
      M[m + n * i] = fs->c[i];
    }
  }
  M[m + n * m] = 0.0;
}

static int fold_fdf(const double *u, double *G, double *JG, void *params)
{
  fold_system *fs = params;
  const cont_problem *p = fs->p;
  const int n = p->n, m = n - 1;
  double F[CONT_MAX_N], J[CONT_MAX_N * CONT_MAX_N], M[CONT_MAX_N * CONT_MAX_N];
  if (p->fdf(u, F, J, p->params) != 0) return 1;
  double vg[CONT_MAX_N] = {0}, wg[CONT_MAX_N] = {0};
  vg[m] = 1.0;
  wg[m] = 1.0;
  bordered(fs, J, 0, M);
  if (cont_lu_solve(n, M, vg, NULL) != 0) return 1;
  bordered(fs, J, 1, M);
  if (cont_lu_solve(n, M, wg, NULL) != 0) return 1;
  double g = vg[m], res = 0.0;
  for (int i = 0; i < m; i++) {
    G[i] = F[i];
    res = fmax(res, fabs(F[i]));
  }
  G[m] = g;
  res = fmax(res, fabs(g));
  if (fs->stats && fs->stats->nresiduals < 32) fs->stats->residuals[fs->stats->nresiduals++] = res;
  if (fs->stats) fs->stats->evaluations++;
  if (!JG) return 0;
  memcpy(fs->last[0], fs->last[1], sizeof fs->last[0]);
  memcpy(fs->last[1], fs->last[2], sizeof fs->last[0]);
  memcpy(fs->last[2], u, sizeof(double) * n);
  fs->nlast++;
  memcpy(fs->J, J, sizeof(double) * (size_t)(m * n));
  fs->F_res = 0.0;
  for (int i = 0; i < m; i++) fs->F_res = fmax(fs->F_res, fabs(F[i]));
  /* ṽ: v with a zero in slot k */
  if (fs->exact || !fs->have_H || (res > fs->floor && !(res < 0.1 * fs->last_res))) {
    double vt[CONT_MAX_N];
    for (int jj = 0, j = 0; j < n; j++) vt[j] = j == fs->k ? 0.0 : vg[jj++];
    if (p->fuu(u, vt, fs->H, p->params) != 0) return 1;
    fs->have_H = 1;
    if (fs->stats) fs->stats->second_order++;
  }
  fs->last_res = res;
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < m; i++) JG[i + n * j] = J[i + m * j];
    double s = 0.0;
    for (int i = 0; i < m; i++) s += wg[i] * fs->H[i + m * j];
    JG[m + n * j] = -s;
  }
  return 0;
}

static int fold_f(const double *u, double *G, void *params) { return fold_fdf(u, G, NULL, params); }

int cont_fold_newton(cont_tracer *tr, int k, const cont_point *start, cont_point *out,
                     cont_fold_stats *stats)
{
  const cont_problem *p = cont_tracer_problem(tr);
  const int n = p->n, m = n - 1;
  if (!p->fuu) return CONT_EINVAL;
  fold_system fs = {.p = p, .k = k, .stats = stats, .last_res = INFINITY,
                    .exact = cont_tracer_options(tr)->fold_exact};
  if (stats) memset(stats, 0, sizeof *stats);
  /* b, c: left and right null vectors of A at the start */
  double F[CONT_MAX_N], J[CONT_MAX_N * CONT_MAX_N];
  if (p->fdf(start->u, F, J, p->params) != 0) return CONT_EFUNC;
  double A[CONT_MAX_N * CONT_MAX_N], AtA[CONT_MAX_N * CONT_MAX_N], AAt[CONT_MAX_N * CONT_MAX_N];
  for (int i = 0; i < m; i++)
    for (int jj = 0, j = 0; j < n; j++)
      if (j != k) A[i + m * jj++] = J[i + m * j];
  for (int i = 0; i < m; i++)
    for (int j = 0; j < m; j++) {
      double s1 = 0.0, s2 = 0.0;
      for (int l = 0; l < m; l++) {
        s1 += A[l + m * i] * A[l + m * j];
        s2 += A[i + m * l] * A[j + m * l];
      }
      AtA[i + m * j] = s1;
      AAt[i + m * j] = s2;
    }
  double w[CONT_MAX_N], V[CONT_MAX_N * CONT_MAX_N];
  cont_sym_eigen(m, AtA, w, V);
  for (int i = 0; i < m; i++) fs.c[i] = V[i];
  cont_sym_eigen(m, AAt, w, V);
  for (int i = 0; i < m; i++) fs.b[i] = V[i];

  cont_newton *nw = cont_newton_create(n);
  if (!nw) return CONT_ENOMEM;
  double u[CONT_MAX_N];
  memcpy(u, start->u, sizeof(double) * n);
  cont_system sys = {n, fold_f, fold_fdf, &fs, NULL};
  cont_newton_opts o = cont_newton_defaults();
  double rs = p->residual_scale ? p->residual_scale(u, p->params) : 1.0;
  o.ftol = rs * cont_tracer_ftol(tr);
  /* the fold's test function carries the noise of the Jacobian's
   * sensitivities: at rtol 1e-13 its residual stalls at 1–5e-12, tens of
   * ftol.  As in the tracer's corrector, stop once a step is below
   * 1e-2 √ftol (Newton is quadratic here: the error is then far below
   * ftol) and accept a stall below the tracer's own floor, instead of
   * line searches chasing the noise (measured: 20 evaluations at rtol
   * 1e-13 where 3–4 suffice) */
  double unorm = 0.0;
  for (int j = 0; j < n; j++) unorm = fmax(unorm, fabs(u[j]));
  o.accept = fmax(10.0 * o.ftol, rs * cont_tracer_accept(tr));
  o.steptol = fmax(1e-14, 1e-2 * sqrt(o.ftol) * (1.0 + unorm));
  o.max_iter = 12;
  fs.floor = o.accept;
  cont_newton_stats ns;
  int rc = cont_newton_solve(nw, &sys, u, &o, &ns);
  cont_newton_free(nw);
  if (stats) {
    stats->iterations = ns.iterations;
    /* the last correction (an upper bound on the error once convergence is quadratic) */
    /* u_k's remaining error: the next correction would be about the last
     * one, δ, times the residual's reduction over it (tiny once Newton
     * converges quadratically); with no correction at all (the start was
     * converged) the distance from the start, 0 */
    double d = fabs(u[k] - start->u[k]);
    if (fs.nlast >= 2) d = fabs(fs.last[2][k] - fs.last[1][k]);
    const int nr = stats->nresiduals;
    double ratio = 1.0;
    if (fs.nlast >= 2 && nr >= 2 && stats->residuals[nr - 2] > 0.0)
      ratio = fmin(1.0, stats->residuals[nr - 1] / stats->residuals[nr - 2]);
    stats->error = d * ratio;
  }
  if (rc != CONT_OK) return rc;
  /* the point with its tangent, from the Jacobian of Newton's last
   * evaluation, which was at u (the converged iterate) */
  if (fs.nlast >= 1 && memcmp(fs.last[2], u, sizeof(double) * n) == 0) {
    double orient[CONT_MAX_N];
    for (int j = 0; j < n; j++) orient[j] = start->t[j] * (p->scale ? p->scale[j] : 1.0);
    return cont_tracer_point_at(tr, u, fs.J, orient, fs.F_res, out);
  }
  double normal[CONT_MAX_N];
  for (int j = 0; j < n; j++) normal[j] = start->t[j];
  return cont_tracer_correct(tr, u, normal, start->t, out);
}

/* Newton on the minimally augmented system from coarse->at (locate.h);
 * the bracket's spread in u_k is Newton's error estimate. */
int cont_fold_refine(cont_tracer *tr, const cont_located *coarse, int k, cont_located *out)
{
  cont_point fold;
  cont_fold_stats st;
  if (cont_fold_newton(tr, k, &coarse->at, &fold, &st) != CONT_OK) return CONT_ENOCONV;
  *out = *coarse;
  out->at = fold;
  out->lo = fold;
  out->hi = fold;
  out->hi.u[k] += st.error;         /* the spread is Newton's error estimate */
  out->evaluations += st.evaluations;
  return CONT_OK;
}

/* Newton's fold from start, kept when it lies on the step a → b (a jump
 * would be to another fold, or none): its chord parameter within [0, 1],
 * give or take.  On success out->lo and out->hi differ in u_k by Newton's
 * last correction. */
static int newton_on_step(cont_tracer *tr, const cont_point *a, const cont_point *b, int k,
                          const cont_point *start, cont_located *out)
{
  const cont_problem *p = cont_tracer_problem(tr);
  cont_located from = *out, fold;
  from.at = *start;
  if (cont_fold_refine(tr, &from, k, &fold) != CONT_OK) return CONT_ENOCONV;
  double sigma = 0.0, cc = 0.0;
  for (int j = 0; j < p->n; j++) {
    const double d = b->u[j] - a->u[j];
    sigma += (fold.at.u[j] - a->u[j]) * d;
    cc += d * d;
  }
  sigma = cc > 0.0 ? sigma / cc : 0.0;
  if (!(sigma > -0.01 && sigma < 1.01)) return CONT_ENOCONV;
  *out = fold;
  return CONT_OK;
}

int cont_locate_fold(cont_tracer *tr, const cont_point *a, const cont_point *b, int k,
                     cont_located *out)
{
  const cont_problem *p = cont_tracer_problem(tr);
  if (!p->fuu) return cont_locate(tr, a, b, cont_test_fold, &k, 1e-12, out);
  /* Newton from the cubic Hermite interpolant of the step (values and
   * tangents at a and b) where its u_k turns: O(h⁴) from the fold and no
   * evaluation to find it.  Brent to 3 % of the step, then Newton, if that
   * fails; Brent to round-off if both do. */
  const double h = b->h;
  double q[3];
  cont_hermite_slope(tr, a, b, h, k, q);
  const double A = q[0], B = q[1], C = q[2];
  double sig = -1.0;
  if (h > 0.0 && (a->t[k] > 0.0) != (b->t[k] > 0.0)) {
    if (fabs(A) < 1e-14 * (fabs(B) + fabs(C))) {
      sig = -C / B;
    } else {
      const double disc = sqrt(fmax(B * B - 4.0 * A * C, 0.0));
      const double q = -0.5 * (B + (B >= 0.0 ? disc : -disc));
      const double r1 = q / A, r2 = q != 0.0 ? C / q : -1.0;
      sig = r1 > 0.0 && r1 < 1.0 ? r1 : r2;
    }
  }
  memset(out, 0, sizeof *out);
  unit_chord(p, a, b, out->chord);
  if (sig > 0.0 && sig < 1.0) {
    cont_point start = *a;
    cont_hermite_at(tr, a, b, h, sig, start.u, start.t);
    if (newton_on_step(tr, a, b, k, &start, out) == CONT_OK) return CONT_OK;
  }
  int rc = cont_locate(tr, a, b, cont_test_fold, &k, 3e-2, out);
  if (rc != CONT_OK) return rc;
  cont_located brent = *out;
  if (newton_on_step(tr, a, b, k, &brent.at, out) == CONT_OK) return CONT_OK;
  return cont_locate(tr, a, b, cont_test_fold, &k, 1e-12, out);
}

int cont_locate_event(cont_tracer *tr, const cont_point *a, const cont_point *b, int k, double value,
                      cont_located *out)
{
  const cont_problem *p = cont_tracer_problem(tr);
  const int n = p->n;
  const double d = b->u[k] - a->u[k];
  if (d != 0.0 && (a->u[k] - value) * (b->u[k] - value) <= 0.0) {
    /* one correction on the hyperplane u_k = value, from the chord's point there */
    const double sigma = (value - a->u[k]) / d;
    double u[CONT_MAX_N];
    for (int j = 0; j < n; j++) u[j] = a->u[j] + sigma * (b->u[j] - a->u[j]);
    memset(out, 0, sizeof *out);
    if (cont_tracer_correct_at(tr, u, k, value, a->t, &out->at) == CONT_OK) {
      out->lo = out->hi = out->at;
      unit_chord(p, a, b, out->chord);
      out->evaluations = 1;
      return CONT_OK;
    }
  }
  cont_event ev = {k, value};
  return cont_locate(tr, a, b, cont_test_event, &ev, 1e-12, out);
}
