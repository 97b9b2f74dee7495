/* locate.c — zeros of test functions along the curve, and branch switching. */
#include "cont/locate.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cont/dense.h"
#include "cont/newton.h"
#include "internal.h"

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

int cont_located_init(cont_located *loc, const cont_problem *p)
{
  memset(loc, 0, sizeof *loc);
  loc->chord = calloc((size_t)p->n, sizeof(double));
  if (!loc->chord || cont_point_init(&loc->at, p) || cont_point_init(&loc->lo, p) || cont_point_init(&loc->hi, p)) {
    cont_located_free(loc);
    return CONT_ENOMEM;
  }
  return CONT_OK;
}

void cont_located_free(cont_located *loc)
{
  if (!loc) return;
  cont_point_free(&loc->at);
  cont_point_free(&loc->lo);
  cont_point_free(&loc->hi);
  free(loc->chord);
  loc->chord = NULL;
}

void cont_located_copy(cont_located *dst, const cont_located *src)
{
  if (dst == src) return;
  cont_point_copy(&dst->at, &src->at);
  cont_point_copy(&dst->lo, &src->lo);
  cont_point_copy(&dst->hi, &src->hi);
  memcpy(dst->chord, src->chord, sizeof(double) * (size_t)src->at.n);
  dst->psi_lo = src->psi_lo;
  dst->psi_hi = src->psi_hi;
  dst->evaluations = src->evaluations;
}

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

int cont_chord_init(cont_chord *c, cont_tracer *tr, const cont_point *a, const cont_point *b)
{
  const cont_problem *p = cont_tracer_problem(tr);
  *c = (cont_chord){tr, a, p->n, calloc(3 * (size_t)p->n, sizeof(double)), NULL, NULL, 0.0};
  if (!c->d) return CONT_ENOMEM;
  c->normal = c->d + c->n;
  c->u = c->normal + c->n;
  for (int j = 0; j < c->n; j++) {
    c->d[j] = b->u[j] - a->u[j];
    c->normal[j] = c->d[j] / weight(p, j);
    c->dd += c->d[j] * c->normal[j];
  }
  return CONT_OK;
}

void cont_chord_free(cont_chord *c)
{
  free(c->d);
  c->d = c->normal = c->u = NULL;
}

int cont_chord_point(cont_chord *c, double sigma, cont_point *out)
{
  for (int j = 0; j < c->n; j++) c->u[j] = c->a->u[j] + sigma * c->d[j];
  return cont_tracer_correct(c->tr, c->u, c->normal, c->a->t, out);
}

double cont_chord_param(const cont_chord *c, const cont_point *pt)
{
  double t = 0.0;
  for (int j = 0; j < c->n; j++) t += (pt->u[j] - c->a->u[j]) * c->normal[j];
  return t / c->dd;
}

/* Brent's chord, with its corrections counted */
typedef struct {
  cont_chord ch;
  int evaluations;
} chord;

static int point_at(chord *c, double sigma, cont_point *out)
{
  c->evaluations++;
  return cont_chord_point(&c->ch, sigma, out);
}

/* Brent's zeroin on σ ∈ [0, 1] from ψ(a) = fa and ψ(b) = fb, keeping the
 * curve points with the σs (pa, pb, pc initialised for the problem); at
 * the end ψ at pb and pc in *psi_b, *psi_c.  With near, done as soon as an
 * interpolation step would be below the tolerance, before the step of the
 * tolerance that brackets the zero that closely. */
static int brent(chord *c, const cont_point *a, const cont_point *b, double fa, double fb, cont_test_fn psi,
                 void *ctx, double sigma_tol, int near, cont_point *pa, cont_point *pb, cont_point *pc, double *psi_b,
                 double *psi_c)
{
  double sa = 0.0, sb = 1.0;
  cont_point_copy(pa, a);
  cont_point_copy(pb, b);
  if ((fa > 0.0) == (fb > 0.0) && fa != 0.0 && fb != 0.0) return CONT_EINVAL;
  double sc = sa, fc = fa, d = sb - sa, e = d;
  cont_point_copy(pc, pa);
  for (int it = 0; it < 100; it++) {
    if ((fb > 0.0) == (fc > 0.0)) {
      sc = sa; fc = fa; cont_point_copy(pc, pa);
      d = e = sb - sa;
    }
    if (fabs(fc) < fabs(fb)) {
      sa = sb; fa = fb; cont_point_copy(pa, pb);
      sb = sc; fb = fc; cont_point_copy(pb, pc);
      sc = sa; fc = fa; cont_point_copy(pc, pa);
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
        if (near && fabs(d) <= tol1) break;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    sa = sb; fa = fb; cont_point_copy(pa, pb);
    sb += fabs(d) > tol1 ? d : (xm > 0.0 ? tol1 : -tol1);
    int rc = point_at(c, sb, pb);
    if (rc != CONT_OK) return rc;
    fb = psi(pb, ctx);
  }
  *psi_b = fb;
  *psi_c = fc;
  return CONT_OK;
}

int cont_locate(cont_tracer *tr, const cont_point *a, const cont_point *b, cont_test_fn psi,
                void *ctx, double sigma_tol, cont_located *out)
{
  const double fa = psi(a, ctx), fb = psi(b, ctx);
  return cont_locate_from(tr, a, b, fa, fb, psi, ctx, sigma_tol, out);
}

static int locate_from(cont_tracer *tr, const cont_point *a, const cont_point *b, double psi_a, double psi_b,
                       cont_test_fn psi, void *ctx, double sigma_tol, int near, cont_located *out)
{
  const cont_problem *p = cont_tracer_problem(tr);
  chord c = {{0}, 0};
  cont_point pa, pb, pc;
  int rc = CONT_ENOMEM;
  const int ic0 = cont_chord_init(&c.ch, tr, a, b);
  const int ia = cont_point_init(&pa, p), ib = cont_point_init(&pb, p), ic = cont_point_init(&pc, p);
  if (ic0 == CONT_OK && !ia && !ib && !ic) {
    double fb = 0.0, fc = 0.0;
    rc = brent(&c, a, b, psi_a, psi_b, psi, ctx, sigma_tol, near, &pa, &pb, &pc, &fb, &fc);
    if (rc == CONT_OK) {
      cont_point_copy(&out->at, &pb);
      cont_point_copy(&out->lo, &pb);
      cont_point_copy(&out->hi, &pc);
      out->psi_lo = fb;
      out->psi_hi = fc;
      unit_chord(p, a, b, out->chord);
      out->evaluations = c.evaluations;
    }
  }
  cont_point_free(&pa);
  cont_point_free(&pb);
  cont_point_free(&pc);
  cont_chord_free(&c.ch);
  return rc;
}

int cont_locate_from(cont_tracer *tr, const cont_point *a, const cont_point *b, double psi_a, double psi_b,
                     cont_test_fn psi, void *ctx, double sigma_tol, cont_located *out)
{
  return locate_from(tr, a, b, psi_a, psi_b, psi, ctx, sigma_tol, 0, out);
}

int cont_locate_near(cont_tracer *tr, const cont_point *a, const cont_point *b, double psi_a, double psi_b,
                     cont_test_fn psi, void *ctx, double sigma_tol, cont_located *out)
{
  return locate_from(tr, a, b, psi_a, psi_b, psi, ctx, sigma_tol, 1, out);
}

/* n·k doubles, zeroed; NULL without memory */
static double *scratch(size_t count) { return calloc(count ? count : 1, sizeof(double)); }

/* F and the dense (n−1) × n Jacobian of p at u (J of fdf's layout in raw) */
static int dense_fdf(const cont_problem *p, const double *u, double *F, double *J, double *raw)
{
  if (!p->pattern) return p->fdf(u, F, J, p->params);
  if (p->fdf(u, F, raw, p->params) != 0) return 1;
  cont_problem_dense_jacobian(p, raw, J);
  return 0;
}

int cont_switch(cont_tracer *tr, const cont_located *loc, double eps, int side, double *u_start,
                double *direction)
{
  const cont_problem *p = cont_tracer_problem(tr);
  const cont_point *bp = &loc->at;
  const size_t n = (size_t)p->n, m = n - 1;
  double *F = scratch(n), *J = scratch(m * n), *raw = scratch((size_t)cont_problem_jacobian_size(p));
  double *JtJ = scratch(n * m), *V = scratch(2 * n), *phi = scratch(n), *u = scratch(n);
  cont_point pt = {0};
  int rc = CONT_ENOMEM;
  if (!F || !J || !raw || !JtJ || !V || !phi || !u || cont_point_init(&pt, p)) goto done;
  rc = CONT_EFUNC;
  if (dense_fdf(p, bp->u, F, J, raw) != 0) goto done;
  /* null space of J (weighted): two vectors by QR of Jᵀ (n × m), not the
   * eigenvectors of JᵀJ, whose condition is J's squared */
  for (size_t i = 0; i < n; i++)
    for (size_t k = 0; k < m; k++) JtJ[i + n * k] = J[k + m * i] * weight(p, (int)i);   /* (J W)ᵀ */
  if (cont_qr_null((int)n, (int)m, JtJ, 2, V) != 0) {
    rc = CONT_ENOMEM;
    goto done;
  }
  /* the direction in span{V0, V1} orthogonal to the current tangent */
  double a0 = 0.0, a1 = 0.0;
  for (size_t j = 0; j < n; j++) {
    a0 += V[j] * loc->chord[j];
    a1 += V[j + n] * loc->chord[j];
  }
  double norm = 0.0;
  for (size_t j = 0; j < n; j++) {
    phi[j] = a1 * V[j] - a0 * V[j + n];
    norm += phi[j] * phi[j];
  }
  norm = sqrt(norm);
  rc = CONT_EINVAL;
  if (!(norm > 0.0)) goto done;
  for (size_t j = 0; j < n; j++) phi[j] = side * phi[j] / norm;
  for (size_t j = 0; j < n; j++) u[j] = bp->u[j] + eps * phi[j] * weight(p, (int)j);
  rc = cont_tracer_correct(tr, u, phi, phi, &pt);
  if (rc == CONT_OK) {
    memcpy(u_start, pt.u, sizeof(double) * n);
    for (size_t j = 0; j < n; j++) direction[j] = pt.t[j] * weight(p, (int)j);
  }
done:
  cont_point_free(&pt);
  free(F); free(J); free(raw); free(JtJ); free(V); free(phi); free(u);
  return rc;
}

typedef struct {
  const cont_problem *p;
  int k;
  double *b, *c;                /* n − 1 each */
  cont_fold_stats *stats;
  double *last[3];              /* the last three points evaluated with J: Newton's iterates */
  int nlast;
  double *J, F_res;             /* ∂F/∂u (dense) and max |F| at the last of them */
  /* the second derivative D²F[ṽ, ·] the test function's gradient is made
   * of, kept from the point it was evaluated at (a chord in that row
   * alone: F's rows are exact at every iterate) and evaluated again only
   * when the residual stops falling fast */
  double *H;
  int have_H;
  double last_res, floor;   /* the residual at the last iterate; its noise floor */
  int exact;                /* second derivatives at every iterate */
  /* scratch: F, J, M (n × n), vg, wg, vt, fdf's raw J */
  double *sF, *sJ, *M, *vg, *wg, *vt, *raw;
  double *block;            /* everything above, one allocation */
} fold_system;

static int fold_system_init(fold_system *fs, const cont_problem *p)
{
  const size_t n = (size_t)p->n, m = n - 1;
  const size_t count = 2 * m + 3 * n + 2 * m * n + m * n + n + m * n + n * n + 3 * n
                     + (size_t)cont_problem_jacobian_size(p);
  fs->block = scratch(count);
  if (!fs->block) return CONT_ENOMEM;
  double *x = fs->block;
  fs->b = x; x += m;
  fs->c = x; x += m;
  for (int i = 0; i < 3; i++) { fs->last[i] = x; x += n; }
  fs->J = x; x += m * n;
  fs->H = x; x += m * n;
  fs->sF = x; x += n;
  fs->sJ = x; x += m * n;
  fs->M = x; x += n * n;
  fs->vg = x; x += n;
  fs->wg = x; x += n;
  fs->vt = x; x += n;
  fs->raw = x;
  return CONT_OK;
}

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
  double *F = fs->sF, *J = fs->sJ, *M = fs->M, *vg = fs->vg, *wg = fs->wg;
  if (dense_fdf(p, u, F, J, fs->raw) != 0) return 1;
  memset(vg, 0, sizeof(double) * (size_t)n);
  memset(wg, 0, sizeof(double) * (size_t)n);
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
  double *oldest = fs->last[0];
  fs->last[0] = fs->last[1];
  fs->last[1] = fs->last[2];
  fs->last[2] = oldest;
  memcpy(fs->last[2], u, sizeof(double) * n);
  fs->nlast++;
  memcpy(fs->J, J, sizeof(double) * (size_t)(m * n));
  fs->F_res = 0.0;
  for (int i = 0; i < m; i++) fs->F_res = fmax(fs->F_res, fabs(F[i]));
  /* ṽ: v with a zero in slot k */
  if (fs->exact || !fs->have_H || (res > fs->floor && !(res < 0.1 * fs->last_res))) {
    double *vt = fs->vt;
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

/* b, c: left and right null vectors of A = J without column k (m × m),
 * by QR of A and of Aᵀ (cont_qr_null) */
static int fold_null_vectors(fold_system *fs, const double *J)
{
  const int n = fs->p->n, m = n - 1, k = fs->k;
  const size_t mm = (size_t)m * (size_t)m;
  double *A = scratch(mm), *At = scratch(mm);
  int rc = CONT_ENOMEM;
  if (A && At) {
    for (int i = 0; i < m; i++)
      for (int jj = 0, j = 0; j < n; j++)
        if (j != k) {
          A[i + m * jj] = J[i + m * j];
          At[jj + m * i] = J[i + m * j];
          jj++;
        }
    if (cont_qr_null(m, m, At, 1, fs->c) == 0 && cont_qr_null(m, m, A, 1, fs->b) == 0) rc = CONT_OK;
  }
  free(A);
  free(At);
  return rc;
}

int cont_fold_newton(cont_tracer *tr, int k, const cont_point *start, cont_point *out,
                     cont_fold_stats *stats)
{
  const cont_problem *p = cont_tracer_problem(tr);
  const int n = p->n;
  if (!p->fuu) return CONT_EINVAL;
  fold_system fs = {.p = p, .k = k, .stats = stats, .last_res = INFINITY,
                    .exact = cont_tracer_options(tr)->fold_exact};
  if (stats) memset(stats, 0, sizeof *stats);
  if (fold_system_init(&fs, p) != CONT_OK) return CONT_ENOMEM;
  double *u = scratch((size_t)n);
  cont_newton *nw = cont_tracer_fold_newton(tr);
  int rc = CONT_ENOMEM;
  if (!u || !nw) goto done;
  /* b, c: left and right null vectors of A at the start */
  rc = CONT_EFUNC;
  if (dense_fdf(p, start->u, fs.sF, fs.sJ, fs.raw) != 0) goto done;
  if ((rc = fold_null_vectors(&fs, fs.sJ)) != CONT_OK) goto done;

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
  rc = cont_newton_solve(nw, &sys, u, &o, &ns);
  if (stats) {
    stats->iterations = ns.iterations;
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
  if (rc != CONT_OK) goto done;
  /* the point with its tangent, from the Jacobian of Newton's last
   * evaluation, which was at u (the converged iterate) */
  if (fs.nlast >= 1 && memcmp(fs.last[2], u, sizeof(double) * n) == 0 && !p->pattern) {
    double *orient = fs.vt;
    for (int j = 0; j < n; j++) orient[j] = start->t[j] * (p->scale ? p->scale[j] : 1.0);
    rc = cont_tracer_point_at(tr, u, fs.J, orient, fs.F_res, out);
  } else {
    rc = cont_tracer_correct(tr, u, start->t, start->t, out);
  }
done:
  free(u);
  free(fs.block);
  return rc;
}

/* Newton on the minimally augmented system from coarse->at (locate.h);
 * the bracket's spread in u_k is Newton's error estimate. */
int cont_fold_refine(cont_tracer *tr, const cont_located *coarse, int k, cont_located *out)
{
  cont_point fold;
  cont_fold_stats st;
  if (cont_point_init(&fold, cont_tracer_problem(tr)) != CONT_OK) return CONT_ENOMEM;
  int rc = cont_fold_newton(tr, k, &coarse->at, &fold, &st) == CONT_OK ? CONT_OK : CONT_ENOCONV;
  if (rc == CONT_OK) {
    cont_located_copy(out, coarse);
    cont_point_copy(&out->at, &fold);
    cont_point_copy(&out->lo, &fold);
    cont_point_copy(&out->hi, &fold);
    out->hi.u[k] += st.error;         /* the spread is Newton's error estimate */
    out->evaluations += st.evaluations;
  }
  cont_point_free(&fold);
  return rc;
}

/* Newton's fold from start, kept when it lies on the step a → b (a jump
 * would be to another fold, or none): its chord parameter within [0, 1],
 * give or take.  On success out->lo and out->hi differ in u_k by Newton's
 * last correction. */
static int newton_on_step(cont_tracer *tr, const cont_point *a, const cont_point *b, int k,
                          const cont_point *start, cont_located *out)
{
  const cont_problem *p = cont_tracer_problem(tr);
  cont_located from, fold;
  int ia = cont_located_init(&from, p), ib = cont_located_init(&fold, p);
  int rc = CONT_ENOMEM;
  if (!ia && !ib) {
    cont_located_copy(&from, out);
    cont_point_copy(&from.at, start);
    rc = CONT_ENOCONV;
    if (cont_fold_refine(tr, &from, k, &fold) == CONT_OK) {
      double sigma = 0.0, cc = 0.0;
      for (int j = 0; j < p->n; j++) {
        const double d = b->u[j] - a->u[j];
        sigma += (fold.at.u[j] - a->u[j]) * d;
        cc += d * d;
      }
      sigma = cc > 0.0 ? sigma / cc : 0.0;
      if (sigma > -0.01 && sigma < 1.01) {
        cont_located_copy(out, &fold);
        rc = CONT_OK;
      }
    }
  }
  cont_located_free(&from);
  cont_located_free(&fold);
  return rc;
}

/* zero a point's contents, keeping its storage */
static void point_clear(cont_point *pt)
{
  memset(pt->u, 0, sizeof(double) * (size_t)(2 * pt->n + pt->nj));
  pt->det = pt->h = pt->residual = 0.0;
  pt->iterations = pt->invariant = 0;
}

static void located_clear(cont_located *loc)
{
  point_clear(&loc->at);
  point_clear(&loc->lo);
  point_clear(&loc->hi);
  memset(loc->chord, 0, sizeof(double) * (size_t)loc->at.n);
  loc->evaluations = 0;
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
  located_clear(out);
  unit_chord(p, a, b, out->chord);
  if (sig > 0.0 && sig < 1.0) {
    cont_point start;
    if (cont_point_init(&start, p) != CONT_OK) return CONT_ENOMEM;
    cont_point_copy(&start, a);
    cont_hermite_at(tr, a, b, h, sig, start.u, start.t);
    const int rc = newton_on_step(tr, a, b, k, &start, out);
    cont_point_free(&start);
    if (rc == CONT_OK) return CONT_OK;
  }
  int rc = cont_locate(tr, a, b, cont_test_fold, &k, 3e-2, out);
  if (rc != CONT_OK) return rc;
  cont_located brent;
  if (cont_located_init(&brent, p) != CONT_OK) return CONT_ENOMEM;
  cont_located_copy(&brent, out);
  rc = newton_on_step(tr, a, b, k, &brent.at, out);
  cont_located_free(&brent);
  if (rc == CONT_OK) return CONT_OK;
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
    double *u = scratch((size_t)n);
    if (!u) return CONT_ENOMEM;
    for (int j = 0; j < n; j++) u[j] = a->u[j] + sigma * (b->u[j] - a->u[j]);
    located_clear(out);
    const int rc = cont_tracer_correct_at(tr, u, k, value, a->t, &out->at);
    free(u);
    if (rc == CONT_OK) {
      cont_point_copy(&out->lo, &out->at);
      cont_point_copy(&out->hi, &out->at);
      unit_chord(p, a, b, out->chord);
      out->evaluations = 1;
      return CONT_OK;
    }
  }
  cont_event ev = {k, value};
  return cont_locate(tr, a, b, cont_test_event, &ev, 1e-12, out);
}

int cont_fold_near(cont_tracer *tr, const double *u, const double *dir, int k, int max_steps,
                   cont_located *out)
{
  const int n = cont_tracer_problem(tr)->n;
  double *d = scratch((size_t)n);
  if (!d) return CONT_ENOMEM;
  int rc = CONT_ENOCONV;
  for (int way = 1; way >= -1 && rc == CONT_ENOCONV; way -= 2) {
    for (int j = 0; j < n; j++) d[j] = way * dir[j];
    if (cont_tracer_start(tr, u, d) != CONT_OK) break;
    double t0 = fabs(cont_tracer_point(tr)->t[k]);
    for (int step = 0; step < max_steps; step++) {
      if (cont_tracer_step(tr) != CONT_OK) break;
      const cont_point *a = cont_tracer_previous(tr), *b = cont_tracer_point(tr);
      if ((a->t[k] > 0.0) != (b->t[k] > 0.0)) {
        rc = cont_locate_fold(tr, a, b, k, out);
        way = -3;   /* located or not, no other way */
        break;
      }
      if (step == 1 && fabs(b->t[k]) > t0) break;   /* going away from it: turn round */
    }
  }
  free(d);
  return rc;
}

int cont_zero_near(cont_tracer *tr, const double *u, const double *dir, cont_test_fn psi, void *ctx,
                   double sigma_tol, int max_steps, cont_located *out)
{
  const cont_problem *p = cont_tracer_problem(tr);
  const int n = p->n;
  double *d = scratch(2 * (size_t)n), *ua = d ? d + n : NULL;
  if (!d) return CONT_ENOMEM;
  int rc = CONT_ENOCONV;
  for (int way = 1; way >= -1 && rc == CONT_ENOCONV; way -= 2) {
    for (int j = 0; j < n; j++) d[j] = way * dir[j];
    if (cont_tracer_start(tr, u, d) != CONT_OK) break;
    double fa = psi(cont_tracer_point(tr), ctx);
    const double f0 = fabs(fa);
    int shrinks = 0;
    for (int step = 0; step < max_steps && !isnan(fa); step++) {
      const double h = cont_tracer_next_step(tr);
      if (cont_tracer_step(tr) != CONT_OK) break;
      const cont_point *a = cont_tracer_previous(tr), *b = cont_tracer_point(tr);
      const double fb = psi(b, ctx);
      if (isnan(fb)) {
        /* psi could not follow so long a step: from a again, a quarter of it */
        if (++shrinks > 6) break;
        for (int j = 0; j < n; j++) {
          d[j] = b->u[j] - a->u[j];
          ua[j] = a->u[j];
        }
        if (cont_tracer_start(tr, ua, d) != CONT_OK) break;
        cont_tracer_limit_step(tr, 0.25 * h);
        continue;
      }
      if ((fa > 0.0) != (fb > 0.0)) {
        rc = cont_locate_from(tr, a, b, fa, fb, psi, ctx, sigma_tol, out);
        way = -3;   /* located or not, no other way */
        break;
      }
      if (step == 1 && fabs(fb) > f0) break;   /* going away from it: turn round */
      fa = fb;
    }
  }
  free(d);
  return rc;
}
