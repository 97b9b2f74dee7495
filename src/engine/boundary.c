/* boundary.c — a Hopf point followed in a second parameter (see boundary.h). */
#include "balloon/boundary.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cont/locate.h>

#include "balloon/profile.h"
#include "balloon/stability.h"
#include "balloon/status.h"
#include "balloon/trace.h"
#include "mode_tracks.h"
#include "stability_internal.h"
#include "vec.h"

/* ψ's eigenvalue refined by shooting to TRACK_TOL (1 + |σ|): far better
 * than the location needs (ψ's slope is of order 1 in the chord parameter) */
#define TRACK_TOL 1e-11
/* a refined eigenvalue further than this (1 + ω) from its start is taken
 * for another mode's (the modes of a drag curve lie 0.07 apart and less):
 * ψ is not evaluated there, and the search steps shorter */
#define SAME_MODE 0.02

/* the crossing pair at ω below this has met its conjugate: a
 * Bogdanov–Takens point, where the natural continuation ends */
#define OMEGA_MIN 1e-3
/* ψ's zero to this in the chord parameter (the trace's sigma_tol) */
#define PSI_TOL 1e-9
/* the tracer's steps each way looking for the zero where the secant fails
 * (a point further is no longer near its prediction) */
#define SEARCH_STEPS 8
/* a Krein ψ's leading modes */
enum { KREIN_MODES = 12 };
/* the eigenvalues ψ has refined in the current search, by the curve's coordinate */
enum { SEEN = 64 };

int balloon_boundary_spec_from_mode(balloon_solver *s, const balloon_shot *shot, int k, balloon_boundary_spec *spec,
                                    const char **why)
{
  enum { MODES = 12 };
  balloon_mode md[MODES];
  balloon_spectrum_info in;
  const balloon_stability_opts o = balloon_stability_resolved();
  *why = NULL;
  const int st = balloon_spectrum(s, shot, &o, md, MODES, &in);
  if (st != BALLOON_OK) return st;
  if (k < 0 || k >= in.count) *why = "mode index: past the balloon's leading modes (0 to 11)";
  else if (md[k].im == 0.0) *why = "mode index: a real mode (its change of stability is a fold in delta0: --fold delta0)";
  if (!*why) {
    spec->shot = *shot;
    spec->omega = fabs(md[k].im);
    spec->krein = !(balloon_solver_model(s)->dn > 0.0);
  }
  balloon_modes_free(md, in.count);
  return *why ? BALLOON_EINVAL : BALLOON_OK;
}

balloon_boundary_opts balloon_boundary_defaults(void)
{
  return (balloon_boundary_opts){.max_steps = 400, .max_step = 0.1, .criticality = 1, .others = 1};
}

/* A point of the boundary: q, the balloon, the crossing eigenvalue */
typedef struct {
  double q, delta0, lambda_e;
  balloon_shot shot;
  double complex sigma;
} point;

/* How a point is put on the boundary: at a fixed q on that q's p_e–Δ0
 * curve, or at a fixed l0 on the curve along which q moves (where the
 * boundary runs steeply in Δ0, or turns back in q) */
typedef enum { AT_Q, AT_L0 } corrector;

struct balloon_boundary {
  balloon_boundary_spec spec;
  balloon_boundary_opts o;
  balloon_solver *s;
  balloon_model started;    /* the model at q = from */
  double rtol;
  balloon_curve *cd, *cq;   /* the p_e–Δ0 curve at a q; the curve in q at an l0 */
  cont_tracer *td, *tq;
  balloon_curve *cur;       /* the one ψ is evaluated on, and its coordinate: l0 (cd) or q (cq) */
  /* the crossing eigenvalue: tracked from point to point (sigma, with
   * det M's slope there), and refined in the current search (by the
   * curve's coordinate) */
  double complex sigma, slope;
  double seen_x[SEEN];
  double complex seen_sigma[SEEN];
  int nseen;
  long shots;
  balloon_stability_opts krein_o;   /* a Krein ψ's spectra */
  balloon_mode modes[KREIN_MODES];
  double psi_slope[2];      /* dψ/d(coordinate) at the last point of each corrector (NAN: none) */
  point last[2];            /* the last two points kept */
  int npoints;
  vec rows;                 /* balloon_boundary_row */
  vec points;               /* balloon_boundary_point */
  balloon_boundary_end end;
  double reached;
  char why[256];
};

balloon_boundary *balloon_boundary_create(const balloon_solver *s, const balloon_boundary_spec *spec,
                                          const balloon_boundary_opts *opts, int *status, const char **why)
{
  int st_local;
  const char *why_local;
  if (!status) status = &st_local;
  if (!why) why = &why_local;
  *why = NULL;
  *status = BALLOON_EINVAL;
  const balloon_boundary_opts o = opts ? *opts : balloon_boundary_defaults();
  if (!s || !spec) {
    *why = s ? "spec" : "solver";
    return NULL;
  }
  if (balloon_param_range_check(spec->q, spec->from, spec->to, why) != BALLOON_OK) return NULL;
  if (!(spec->shot.pe > 0.0 && spec->shot.l0 > 0.0 && isfinite(spec->shot.alpha))) *why = "shot";
  else if (!(spec->omega > 0.0 && isfinite(spec->omega))) *why = "omega";
  else if (spec->krein != 0 && spec->krein != 1) *why = "krein";
  else if (o.max_steps < 1) *why = "max_steps";
  else if (!(o.max_step >= 1e-4 && o.max_step <= 1.0)) *why = "max_step (1e-4 to 1)";
  if (*why) return NULL;
  balloon_boundary *b = calloc(1, sizeof *b);
  if (!b || !(b->s = balloon_solver_clone(s))) {
    free(b);
    *status = BALLOON_ENOMEM;
    return NULL;
  }
  b->spec = *spec;
  b->o = o;
  b->end = BALLOON_BOUNDARY_END_NONE;
  b->rows.size = sizeof(balloon_boundary_row);
  b->points.size = sizeof(balloon_boundary_point);
  balloon_model *m = balloon_solver_model(b->s);
  if (balloon_model_continued(m, spec->q, spec->from, why) == BALLOON_OK && !spec->krein && !(m->dn > 0.0))
    *why = "dn (the model has no drag: no Hopf points)";
  else if (!*why && spec->krein && (m->dn != 0.0 || spec->q == BALLOON_DN))
    *why = "dn (a Krein collision is the drag-free string's: d_n = 0, not continued)";
  if (*why) {
    balloon_boundary_free(b);
    return NULL;
  }
  b->started = *m;
  b->rtol = balloon_solver_rtol(s);
  b->krein_o = balloon_stability_resolved();
  b->krein_o.threads = 1;
  b->cd = balloon_curve_create(b->s, BALLOON_NONE, BALLOON_FIX_L0, 0.0, NULL, NULL);
  b->cq = balloon_curve_create(b->s, spec->q, BALLOON_FIX_L0, spec->shot.l0, status, why);
  if (!b->cq && *status == BALLOON_EINVAL) {
    balloon_boundary_free(b);
    return NULL;
  }
  if (b->cd && b->cq) {
    const cont_tracer_opts od = balloon_curve_tracer_opts(b->cd, b->rtol), oq = balloon_curve_tracer_opts(b->cq, b->rtol);
    b->td = cont_tracer_create(balloon_curve_problem(b->cd), &od);
    b->tq = cont_tracer_create(balloon_curve_problem(b->cq), &oq);
  }
  if (!b->td || !b->tq) {
    balloon_boundary_free(b);
    *status = BALLOON_ENOMEM;
    return NULL;
  }
  *status = BALLOON_OK;
  return b;
}

void balloon_boundary_free(balloon_boundary *b)
{
  if (!b) return;
  cont_tracer_free(b->td);
  cont_tracer_free(b->tq);
  balloon_curve_free(b->cd);
  balloon_curve_free(b->cq);
  balloon_solver_free(b->s);
  free(b->rows.items);
  free(b->points.items);
  free(b);
}

/* ψ's start at x (the curve's coordinate): the eigenvalue refined nearest
 * it in this search (interpolated between the nearest on either side),
 * else sigma */
static double complex start_at(const balloon_boundary *b, double x)
{
  int lo = -1, hi = -1;
  for (int k = 0; k < b->nseen && k < SEEN; k++) {
    if (b->seen_x[k] <= x && (lo < 0 || b->seen_x[k] > b->seen_x[lo])) lo = k;
    if (b->seen_x[k] >= x && (hi < 0 || b->seen_x[k] < b->seen_x[hi])) hi = k;
  }
  if (lo >= 0 && hi >= 0 && b->seen_x[hi] > b->seen_x[lo])
    return b->seen_sigma[lo] +
           (b->seen_sigma[hi] - b->seen_sigma[lo]) * (x - b->seen_x[lo]) / (b->seen_x[hi] - b->seen_x[lo]);
  return lo >= 0 ? b->seen_sigma[lo] : hi >= 0 ? b->seen_sigma[hi] : b->sigma;
}

/* A Krein ψ at shot (collision_psi of the two eigenvalues nearest
 * start in the upper half plane), their mean into *z; NAN when the
 * spectrum fails */
static double psi_krein(balloon_boundary *b, const balloon_shot *shot, double complex start, double complex *z)
{
  balloon_spectrum_info in;
  if (spectrum_compute(balloon_curve_solver(b->cur), shot, &b->krein_o, ARNOLDI_TOL, b->modes, KREIN_MODES, &in) !=
      BALLOON_OK)
    return NAN;
  return collision_psi(b->modes, in.count, start, 1, z);
}

/* the refined eigenvalue z kept as ψ's at x, the curve's coordinate */
static void seen_keep(balloon_boundary *b, double x, double complex z)
{
  b->sigma = z;
  const int k = b->nseen++ % SEEN;
  b->seen_x[k] = x;
  b->seen_sigma[k] = z;
}

/* ψ at pt of the current curve: a Hopf point's Re σ of the tracked
 * eigenvalue, refined by shooting from its start there; a Krein
 * collision's psi_krein; NAN where it fails or lands on another mode */
static double psi(const cont_point *pt, void *ctx)
{
  balloon_boundary *b = ctx;
  balloon_shot shot;
  balloon_curve_shot_at(b->cur, pt->u, &shot);
  const int q_at = balloon_curve_layout_of(b->cur).q;
  const double x = q_at >= 0 ? pt->u[q_at] : shot.l0;
  const double complex start = start_at(b, x);
  double re = creal(start), im = cimag(start);
  b->shots++;
  double complex z;
  if (b->spec.krein) {
    re = psi_krein(b, &shot, start, &z);
    if (isnan(re) || !(fabs(cimag(z) - cimag(start)) < SAME_MODE * (1.0 + cimag(start)))) return NAN;
    seen_keep(b, x, z);
    return re;
  }
  if (spectrum_shoot(balloon_curve_solver(b->cur), &shot, &re, &im, NULL, &b->slope, TRACK_TOL) != BALLOON_OK)
    return NAN;
  z = re + I * fabs(im);
  if (!(cabs(z - start) < SAME_MODE * (1.0 + cimag(start)))) {
    b->slope = 0.0;
    return NAN;
  }
  if (im < 0.0) b->slope = 0.0;   /* (det M's slope at the conjugate) */
  seen_keep(b, x, z);
  return re;
}

/* The secant method on ψ in the curve's coordinate u_k, from u (each
 * point put on the curve at its u_k by one correction): 0 with *at the
 * point it converged at (ψ evaluated there last: b->sigma its eigenvalue)
 * and *width its last step, below PSI_TOL (1 + |u_k|); −1 when it fails
 * or strays further than 5 % from its start (the caller falls back to
 * stepping along the curve) */
static int secant_zero(balloon_boundary *b, cont_tracer *tr, const double *u, int k, const double *dir,
                       double *slope, cont_point *at, double *width)
{
  const cont_problem *p = cont_tracer_problem(tr);
  const int n = p->n;
  cont_point P0 = {0}, P1 = {0};
  double *v = calloc((size_t)n, sizeof *v);
  int rc = -1;
  if (!v || cont_point_init(&P0, p) != CONT_OK || cont_point_init(&P1, p) != CONT_OK) goto done;
  const double x0 = u[k], reach = 0.05 * (1.0 + fabs(x0));
  double xa = x0, xb = x0 + 1e-4 * (1.0 + fabs(x0));
  if (cont_tracer_correct_at(tr, u, k, xa, dir, &P0) != CONT_OK) goto done;
  double fa = psi(&P0, b);
  /* the first step with the slope of the last point's secant (the same
   * corrector's), where it is small enough to trust */
  if (isfinite(*slope) && *slope != 0.0 && fabs(fa / *slope) < 0.1 * reach) xb = xa - fa / *slope;
  if (xb == xa) xb = xa + 1e-4 * (1.0 + fabs(x0));
  if (isnan(fa) || cont_tracer_correct_at(tr, P0.u, k, xb, dir, &P1) != CONT_OK) goto done;
  double fb = psi(&P1, b);
  for (int it = 0; it < 12 && !isnan(fb) && fb != fa; it++) {
    const double xc = xb - fb * (xb - xa) / (fb - fa);
    if (!(fabs(xc - x0) <= reach)) break;
    if (fabs(xc - xb) <= PSI_TOL * (1.0 + fabs(xb)) || fb == 0.0) {
      cont_point_copy(at, &P1);
      *width = fabs(xc - xb);
      *slope = (fb - fa) / (xb - xa);
      rc = 0;
      break;
    }
    for (int j = 0; j < n; j++) v[j] = P1.u[j] + (P1.u[j] - P0.u[j]) * (xc - xb) / (xb - xa);
    cont_point_swap(&P0, &P1);
    xa = xb;
    fa = fb;
    xb = xc;
    if (cont_tracer_correct_at(tr, v, k, xb, dir, &P1) != CONT_OK) break;
    fb = psi(&P1, b);
  }
done:
  cont_point_free(&P0);
  cont_point_free(&P1);
  free(v);
  return rc;
}

/* a new search for ψ's zero on the current curve, from the eigenvalue sigma */
static void search_from(balloon_boundary *b, double complex sigma)
{
  b->sigma = sigma;
  b->slope = 0.0;
  b->nseen = 0;
}

/* The boundary's point nearest the prediction (q, shot, sigma) by
 * corrector c: 0 with *out (its q, balloon, eigenvalue) and the bracket's
 * width in the curve's coordinate (l0 or q) in *spread; −1 none near it */
static int put_on(balloon_boundary *b, corrector c, double q, const balloon_shot *shot, double complex sigma,
                  point *out, double *spread)
{
  balloon_curve *cv = c == AT_Q ? b->cd : b->cq;
  cont_tracer *tr = c == AT_Q ? b->td : b->tq;
  if (c == AT_Q && balloon_curve_set(cv, b->spec.q, q) != BALLOON_OK) return -1;   /* past the model's range */
  if (c == AT_L0) balloon_curve_set_held(cv, shot->l0);
  const balloon_curve_layout at = balloon_curve_layout_of(cv);
  const int n = cont_tracer_problem(tr)->n;
  double *u = calloc(2 * (size_t)n, sizeof *u), *dir = u ? u + n : NULL;
  cont_located loc;
  if (!u || cont_located_init(&loc, cont_tracer_problem(tr)) != CONT_OK) {
    free(u);
    return -1;
  }
  int rc = -1;
  if (balloon_curve_pack(cv, shot, u) == BALLOON_OK) {
    if (c == AT_L0) u[at.q] = q;
    dir[c == AT_Q ? at.l0 : at.q] = 1.0;
    b->cur = cv;
    search_from(b, sigma);
    const int k = c == AT_Q ? at.l0 : at.q;
    /* the secant from the prediction (a few ψ), else the tracer's steps
     * along the curve to ψ's sign change and Brent */
    int found = secant_zero(b, tr, u, k, dir, &b->psi_slope[c], &loc.at, spread) == 0;
    if (!found) {
      search_from(b, sigma);
      found = cont_zero_near(tr, u, dir, psi, b, PSI_TOL, SEARCH_STEPS, &loc) == CONT_OK && !isnan(psi(&loc.at, b));
      if (found) *spread = fabs(loc.lo.u[k] - loc.hi.u[k]);
    }
    if (found) {
      out->sigma = b->sigma;
      balloon_curve_unpack(cv, loc.at.u, &out->shot);
      out->q = c == AT_Q ? q : loc.at.u[at.q];
      out->delta0 = balloon_delta0_of_l0(balloon_curve_model(cv), out->shot.l0);   /* (the model at its q: psi's shot) */
      balloon_profile prof;
      if (balloon_curve_profile(cv, loc.at.u, &prof) == BALLOON_OK) {
        out->lambda_e = prof.lambda_e;
        rc = 0;
      }
    }
  }
  cont_located_free(&loc);
  free(u);
  return rc;
}

/* a point kept as a row, its errors from its corrector's bracket */
static int keep(balloon_boundary *b, corrector c, const point *p, double spread)
{
  balloon_boundary_row *r = vec_push(&b->rows);
  if (!r) return BALLOON_ENOMEM;
  balloon_curve *cv = c == AT_Q ? b->cd : b->cq;
  const double h = balloon_curve_model(cv)->h, l0 = p->shot.l0;
  const double delta0_spread = c == AT_Q ? spread * h / (l0 * l0) : 0.0;
  *r = (balloon_boundary_row){
    p->q, p->delta0, p->shot.pe, p->lambda_e, l0, p->shot.alpha, p->shot.beta, cimag(p->sigma),
    balloon_location_error(delta0_spread, b->rtol, p->delta0, 0),
    c == AT_L0 ? balloon_location_error(spread, b->rtol, p->q, 0) : 0.0, -1, {0}, -2};
  b->rows.n++;
  b->last[0] = b->last[1];
  b->last[1] = *p;
  b->npoints++;
  b->reached = p->q;
  return BALLOON_OK;
}

/* the boundary's coordinates, scaled: q over its range, Δ0 over a quarter */
static double scaled_q(const balloon_boundary *b, double q) { return q / fabs(b->spec.to - b->spec.from); }
static double scaled_delta0(double delta0) { return delta0 / 0.25; }

/* n, found from the prediction (q, Δ0) a step from p1, is the boundary
 * followed: within `near` of the prediction (scaled), its ω within 20 %
 * (+ 0.05) of p1's and not fallen to zero */
static int accepted(const balloon_boundary *b, const point *n, const point *p1, double q, double delta0, double near)
{
  const double omega = cimag(n->sigma), last = cimag(p1->sigma);
  /* ahead of the last point, not back along the boundary (where the
   * boundary ends on a fold in Δ0 a corrector may find the way it came) */
  const point *p0 = &b->last[0];
  const double ahead = b->npoints < 2 ? 1.0
                       : scaled_q(b, n->q - p1->q) * scaled_q(b, p1->q - p0->q) +
                           scaled_delta0(n->delta0 - p1->delta0) * scaled_delta0(p1->delta0 - p0->delta0);
  return fabs(omega - last) < 0.2 * last + 0.05 && omega > OMEGA_MIN && ahead > 0.0 &&
         hypot(scaled_q(b, n->q - q), scaled_delta0(n->delta0 - delta0)) < near;
}

/* One step of length h along the unit direction (tq, td) (dist: the last
 * two points' distance, 0 with one point), predicted from the last two
 * and put on the boundary: 1 with the point in *n, its corrector in *c
 * and its bracket's width in *spread, and in *end how the step ends the
 * boundary (at q = to, back at q = from, or not); 0 when it failed */
static int attempt(balloon_boundary *b, double h, double tq, double td, double dist, point *n, corrector *cor,
                   double *spread, balloon_boundary_end *end)
{
  const balloon_boundary_spec *sp = &b->spec;
  const double toward = sp->to > sp->from ? 1.0 : -1.0;
  const point *p1 = &b->last[1], *p0 = &b->last[0];
  int ok = 0;
  const double r = b->npoints >= 2 ? h / dist : 0.0;
  double q = p1->q + h * tq * fabs(sp->to - sp->from);
  int past_to = (q - sp->to) * toward >= 0.0, past_from = (q - sp->from) * toward <= 0.0;
  corrector c = fabs(tq) >= fabs(td) ? AT_Q : AT_L0;
  double rr = r;
  if (past_to || past_from) {   /* the range's end: there, at that q */
    const double qe = past_to ? sp->to : sp->from;
    rr = r * (qe - p1->q) / (q - p1->q);
    q = qe;
    c = AT_Q;
  }
  balloon_shot pred = p1->shot;
  double complex sigma = p1->sigma;
  if (b->npoints >= 2) {
    pred.pe += rr * (p1->shot.pe - p0->shot.pe);
    pred.alpha += rr * (p1->shot.alpha - p0->shot.alpha);
    pred.beta += rr * (p1->shot.beta - p0->shot.beta);
    pred.l0 += rr * (p1->shot.l0 - p0->shot.l0);
    sigma += rr * (p1->sigma - p0->sigma);
    if (c == AT_L0) q = p1->q + rr * (p1->q - p0->q);
  }
  /* the corrector the direction asks for, then (not at the range's
   * end) the other: near a turn in q the predicted q may lie past it,
   * where only the predicted l0 finds the boundary */
  const double delta0_pred = p1->delta0 + (b->npoints >= 2 ? rr * (p1->delta0 - p0->delta0) : 0.0);
  for (int k = 0; k < (past_to || past_from ? 1 : 2) && !ok; k++) {
    const corrector ck = k ? (c == AT_Q ? AT_L0 : AT_Q) : c;
    ok = put_on(b, ck, q, &pred, sigma, n, spread) == 0 && accepted(b, n, p1, q, delta0_pred, 2.0 * h);
    if (ok) c = ck;
    /* put on at an l0 past an end of the range: that end, at its q, instead */
    const int beyond = ok && ck == AT_L0 ? (n->q - sp->to) * toward > 0.0 ? 1 : (n->q - sp->from) * toward < 0.0 ? -1 : 0 : 0;
    if (beyond) {
      past_to = beyond > 0;
      past_from = beyond < 0;
      const double qe = past_to ? sp->to : sp->from;
      ok = put_on(b, AT_Q, qe, &pred, sigma, n, spread) == 0 && accepted(b, n, p1, qe, n->delta0, 2.0 * h);
      c = AT_Q;
    }
  }
  *cor = c;
  *end = !ok ? BALLOON_BOUNDARY_END_NONE
         : past_to ? BALLOON_BOUNDARY_END_COMPLETE
         : past_from ? BALLOON_BOUNDARY_END_BACK
                     : BALLOON_BOUNDARY_END_NONE;
  return ok;
}

static int follow(balloon_boundary *b)
{
  const balloon_boundary_spec *sp = &b->spec;
  b->rows.n = 0;
  b->npoints = 0;
  b->psi_slope[AT_Q] = b->psi_slope[AT_L0] = NAN;
  b->end = BALLOON_BOUNDARY_END_NO_START;
  b->reached = sp->from;
  /* the first point: the balloon given, on the curve at q = from, and the
   * zero of ψ nearest it along the curve */
  balloon_solution sol;
  memset(&sol, 0, sizeof sol);
  sol.shot = sp->shot;
  if (balloon_solver_newton(b->s, BALLOON_FIX_L0, &sol) != BALLOON_OK) return BALLOON_OK;
  point p;
  double spread;
  if (put_on(b, AT_Q, sp->from, &sol.shot, I * sp->omega, &p, &spread) != 0) return BALLOON_OK;
  int st = keep(b, AT_Q, &p, spread);
  if (st != BALLOON_OK) {
    b->end = BALLOON_BOUNDARY_END_FAILED;
    return st;
  }
  /* then steps along the boundary in (q, Δ0), scaled: each predicted from
   * the last two points (the first along q), put on at the predicted q
   * where the boundary runs more along q than along Δ0, else at the
   * predicted l0; the step grows by 1.3 after a success (to max_step) and
   * halves after a failure (to 1e-6) */
  const double toward = sp->to > sp->from ? 1.0 : -1.0;
  double h = fmin(0.02, b->o.max_step);
  b->end = BALLOON_BOUNDARY_END_NONE;
  for (long step = 0; b->end == BALLOON_BOUNDARY_END_NONE; step++) {
    if (step >= b->o.max_steps) {
      b->end = BALLOON_BOUNDARY_END_STEPS;
      break;
    }
    const point *p1 = &b->last[1], *p0 = &b->last[0];
    double tq = toward, td = 0.0, dist = 0.0;
    if (b->npoints >= 2) {
      tq = scaled_q(b, p1->q - p0->q);
      td = scaled_delta0(p1->delta0 - p0->delta0);
      dist = hypot(tq, td);
      tq /= dist;
      td /= dist;
    }
    int ok = 0;
    while (!ok && h >= 1e-6) {
      point n;
      corrector c;
      balloon_boundary_end end;
      ok = attempt(b, h, tq, td, dist, &n, &c, &spread, &end);
      if (ok) {
        if ((st = keep(b, c, &n, spread)) != BALLOON_OK) {
          b->end = BALLOON_BOUNDARY_END_FAILED;
          return st;
        }
        b->end = end;
        h = fmin(1.3 * h, b->o.max_step);
      } else {
        h *= 0.5;
      }
    }
    if (!ok) b->end = BALLOON_BOUNDARY_END_LOST;
  }
  return BALLOON_OK;
}

/* the model at the boundary's q */
static balloon_model model_at(const balloon_boundary *b, double q)
{
  balloon_model m = b->started;
  *balloon_param_slot(&m, b->spec.q) = q;
  return m;
}

/* The criticality at the point p (the model at its q), l1 to atol at least */
static int criticality_of(const balloon_boundary *b, const point *p, double atol, balloon_criticality *c)
{
  const balloon_model m = model_at(b, p->q);
  balloon_criticality_opts o = balloon_criticality_defaults();
  o.atol = atol;
  return balloon_criticality_at(&m, &p->shot, creal(p->sigma), cimag(p->sigma), &o, c);
}

/* A test function along the boundary at its point p: its value and that
 * value's error; 0, or −1 where it cannot be had */
typedef int (*along_test)(balloon_boundary *b, const point *p, void *ctx, double *value, double *error);

/* The zero of a test function between rows a and r (values f0, f1 of
 * opposite signs there), by regula falsi (Illinois) along the boundary:
 * each point put on at the length interpolated between theirs (the
 * corrector at a held l0, which passes the boundary's turns in q);
 * located when the value is within its error of zero (resolution that
 * error in Δ0 along its slope, at most the bracket's width) or the
 * bracket is below 1e-6 in Δ0; g (interpolated) otherwise as it was */
static void locate_along(balloon_boundary *b, const balloon_boundary_row *a, const balloon_boundary_row *r, double f0,
                         double f1, along_test test, void *ctx, balloon_boundary_point *g)
{
  double t0 = 0.0, t1 = 1.0;
  const double span = fabs(r->delta0 - a->delta0);
  int side = 0;
  for (int it = 0; it < 8; it++) {
    const double t = t0 + f0 * (t1 - t0) / (f0 - f1);
    const balloon_shot guess = {a->pe + t * (r->pe - a->pe), a->alpha + t * (r->alpha - a->alpha),
                                a->beta + t * (r->beta - a->beta), a->l0 + t * (r->l0 - a->l0)};
    point p;
    double spread, f, err;
    if (put_on(b, AT_L0, a->q + t * (r->q - a->q), &guess, I * (a->omega + t * (r->omega - a->omega)), &p, &spread) != 0 ||
        test(b, &p, ctx, &f, &err) != 0)
      return;   /* (stays as it was) */
    g->q = p.q, g->delta0 = p.delta0, g->pe = p.shot.pe, g->omega = cimag(p.sigma);
    if (fabs(f) <= err) {   /* within its error of zero: located to what that allows */
      const double width = span * (t1 - t0), slope = fabs(f1 - f0) / width;
      g->located = 1;
      g->resolution = fmin(width, (fabs(f) + err) / slope);
      return;
    }
    if ((f > 0.0) == (f0 > 0.0)) {
      t0 = t, f0 = f;
      if (side == -1) f1 *= 0.5;
      side = -1;
    } else {
      t1 = t, f1 = f;
      if (side == 1) f0 *= 0.5;
      side = 1;
    }
    g->resolution = span * (t1 - t0);
    if (g->resolution < 1e-6) {
      g->located = 1;
      return;
    }
  }
}

/* l1 at p, to a hundredth of the rows' smaller |l1| at least (ctx: that atol) */
static int lyapunov_test(balloon_boundary *b, const point *p, void *ctx, double *value, double *error)
{
  balloon_criticality c;
  if (criticality_of(b, p, *(const double *)ctx, &c) != BALLOON_OK || c.kind == BALLOON_CRITICALITY_NONSMOOTH)
    return -1;
  *value = c.lyapunov;
  *error = c.error;
  return 0;
}

/* Each point's criticality (on threads), and the generalised Hopf points
 * between rows of opposite criticality */
static int criticality_along(balloon_boundary *b)
{
  const size_t n = b->rows.n;
  balloon_hopf_point *pts = calloc(n, sizeof *pts);
  balloon_criticality *out = malloc(sizeof *out * n);
  int *st = malloc(sizeof(int) * n);
  int rc = pts && out && st ? BALLOON_OK : BALLOON_ENOMEM;
  if (rc == BALLOON_OK) {
    for (size_t i = 0; i < n; i++) {
      const balloon_boundary_row *r = (const balloon_boundary_row *)b->rows.items + i;
      pts[i] = (balloon_hopf_point){model_at(b, r->q), {r->pe, r->alpha, r->beta, r->l0}, 0.0, r->omega};
    }
    balloon_criticality_many((int)n, pts, NULL, 0, out, st);
  }
  for (size_t i = 0; rc == BALLOON_OK && i < n; i++) {
    balloon_boundary_row *r = (balloon_boundary_row *)b->rows.items + i;
    r->criticality_status = st[i];
    r->criticality = out[i];
    const balloon_boundary_row *a = r - 1;
    const int decided = st[i] == BALLOON_OK && (out[i].kind == BALLOON_SUPERCRITICAL || out[i].kind == BALLOON_SUBCRITICAL);
    if (i == 0 || !decided || a->criticality_status != BALLOON_OK || a->criticality.kind == out[i].kind ||
        (a->criticality.kind != BALLOON_SUPERCRITICAL && a->criticality.kind != BALLOON_SUBCRITICAL))
      continue;
    balloon_boundary_point *g = vec_push(&b->points);
    if (!g) {
      rc = BALLOON_ENOMEM;
      break;
    }
    const double f = a->criticality.lyapunov / (a->criticality.lyapunov - out[i].lyapunov);
    *g = (balloon_boundary_point){i, a->q + f * (r->q - a->q), a->delta0 + f * (r->delta0 - a->delta0),
                                  a->pe + f * (r->pe - a->pe), a->omega + f * (r->omega - a->omega),
                                  fabs(r->delta0 - a->delta0), 0, BALLOON_BOUNDARY_GENERALISED_HOPF, 0.0};
    double atol = 1e-2 * fmin(fabs(a->criticality.lyapunov), fabs(out[i].lyapunov));
    locate_along(b, a, r, a->criticality.lyapunov, out[i].lyapunov, lyapunov_test, &atol, g);
    b->points.n++;
  }
  free(pts);
  free(out);
  free(st);
  return rc;
}

/* ---- the other modes along a Hopf boundary: double Hopf and fold–Hopf points ---------- */

enum { ALONG_MODES = 12 };

typedef struct {
  int count;
  double complex sigma[ALONG_MODES];
  double error[ALONG_MODES];
} row_modes;

/* σ is the crossing pair (or its conjugate) at frequency ω */
static int is_pair(double complex z, double omega)
{
  return fabs(fabs(cimag(z)) - omega) < SAME_MODE * (1.0 + omega) && fabs(creal(z)) < SAME_MODE;
}

/* the leading modes at the boundary's point (q, shot; the pair at ω) into *out: the growing ones besides
 * the pair, or −1 (no spectrum, or a mode unresolved) */
static int others_at(balloon_solver *s, const balloon_boundary *b, double q, const balloon_shot *shot, double omega,
                     row_modes *out)
{
  *balloon_param_slot(balloon_solver_model(s), b->spec.q) = q;
  balloon_mode md[ALONG_MODES];
  balloon_spectrum_info in;
  const balloon_stability_opts o = balloon_stability_resolved();
  out->count = 0;
  if (balloon_spectrum(s, shot, &o, md, ALONG_MODES, &in) != BALLOON_OK) return -1;
  int others = 0;
  for (int k = 0; k < in.count; k++) {
    out->sigma[k] = md[k].re + I * md[k].im;
    out->error[k] = md[k].error;
    if (!is_pair(out->sigma[k], omega) && md[k].re > fmax(o.unstable_tol, md[k].error)) others++;
  }
  out->count = in.count;
  balloon_modes_free(md, in.count);
  return in.unresolved ? -1 : others;
}

/* the mode of m nearest z in the upper half plane, not the pair */
static int nearest_other(const row_modes *m, double complex z, double omega)
{
  int best = -1;
  for (int k = 0; k < m->count; k++)
    if (cimag(m->sigma[k]) >= 0.0 && !is_pair(m->sigma[k], omega) &&
        (best < 0 || cabs(m->sigma[k] - z) < cabs(m->sigma[best] - z)))
      best = k;
  return best;
}

typedef struct {
  balloon_solver *s;
  double complex target;    /* the crossing mode, followed */
} other_ctx;

/* the crossing mode's Re σ at p (the mode nearest the last one found) */
static int other_test(balloon_boundary *b, const point *p, void *ctx, double *value, double *error)
{
  other_ctx *c = ctx;
  row_modes m;
  others_at(c->s, b, p->q, &p->shot, cimag(p->sigma), &m);
  const int k = nearest_other(&m, c->target, cimag(p->sigma));
  if (k < 0 || cabs(m.sigma[k] - c->target) > SAME_MODE * (1.0 + cabs(c->target))) return -1;
  c->target = m.sigma[k];
  *value = creal(m.sigma[k]);
  *error = fmax(m.error[k], 1e-12);
  return 0;
}

/* between rows i − 1 and i, whose counts of other growing modes differ:
 * the mode that crossed (its Re σ of opposite signs at the two, beyond
 * their errors), located as a double Hopf point (a pair) or a fold–Hopf
 * point (a real mode) */
static int other_crossing(balloon_boundary *b, balloon_solver *s, size_t i, const row_modes *ma, const row_modes *mr)
{
  const balloon_boundary_row *a = balloon_boundary_row_at(b, i - 1), *r = balloon_boundary_row_at(b, i);
  for (int k = 0; k < mr->count; k++) {
    const double complex zr = mr->sigma[k];
    if (cimag(zr) < 0.0 || is_pair(zr, r->omega)) continue;
    const int j = nearest_other(ma, zr, a->omega);
    if (j < 0) continue;
    const double complex za = ma->sigma[j];
    if ((creal(za) > 0.0) == (creal(zr) > 0.0) || fabs(creal(za)) <= ma->error[j] || fabs(creal(zr)) <= mr->error[k])
      continue;
    balloon_boundary_point *g = vec_push(&b->points);
    if (!g) return BALLOON_ENOMEM;
    const double f = creal(za) / (creal(za) - creal(zr));
    const int pair = fabs(cimag(zr)) > 1e-6 && fabs(cimag(za)) > 1e-6;
    *g = (balloon_boundary_point){i, a->q + f * (r->q - a->q), a->delta0 + f * (r->delta0 - a->delta0),
                                  a->pe + f * (r->pe - a->pe), a->omega + f * (r->omega - a->omega),
                                  fabs(r->delta0 - a->delta0), 0,
                                  pair ? BALLOON_BOUNDARY_DOUBLE_HOPF : BALLOON_BOUNDARY_FOLD_HOPF, 0.0};
    other_ctx c = {s, za + f * (zr - za)};
    locate_along(b, a, r, creal(za), creal(zr), other_test, &c, g);
    g->omega2 = pair ? fabs(cimag(c.target)) : 0.0;
    b->points.n++;
    return BALLOON_OK;
  }
  return BALLOON_OK;
}

/* every row's other growing modes, and where their count changes, the mode that crossed */
static int others_along(balloon_boundary *b)
{
  balloon_solver *s = balloon_solver_clone(b->s);
  row_modes *m = calloc(b->rows.n, sizeof *m);
  int rc = s && m ? BALLOON_OK : BALLOON_ENOMEM;
  for (size_t i = 0; rc == BALLOON_OK && i < b->rows.n; i++) {
    balloon_boundary_row *r = (balloon_boundary_row *)b->rows.items + i;
    r->others_unstable = others_at(s, b, r->q, &(balloon_shot){r->pe, r->alpha, r->beta, r->l0}, r->omega, &m[i]);
    if (i > 0 && r->others_unstable >= 0 && r[-1].others_unstable >= 0 && r->others_unstable != r[-1].others_unstable)
      rc = other_crossing(b, s, i, &m[i - 1], &m[i]);
  }
  free(m);
  balloon_solver_free(s);
  return rc;
}

const char *balloon_boundary_point_kind_name(balloon_boundary_point_kind k)
{
  return k == BALLOON_BOUNDARY_DOUBLE_HOPF ? "double_hopf" : k == BALLOON_BOUNDARY_FOLD_HOPF ? "fold_hopf"
                                                                                          : "generalised_hopf";
}

int balloon_boundary_run(balloon_boundary *b)
{
  b->points.n = 0;
  int rc = follow(b);
  for (size_t i = 0; i < b->rows.n; i++) {
    ((balloon_boundary_row *)b->rows.items)[i].criticality_status = -1;
    ((balloon_boundary_row *)b->rows.items)[i].others_unstable = -2;
  }
  if (rc != BALLOON_OK || b->spec.krein || b->rows.n == 0) return rc;
  if (b->o.criticality) rc = criticality_along(b);
  if (rc == BALLOON_OK && b->o.others) rc = others_along(b);
  return rc;
}

size_t balloon_boundary_points(const balloon_boundary *b) { return b->points.n; }
const balloon_boundary_point *balloon_boundary_point_at(const balloon_boundary *b, size_t i)
{
  return i < b->points.n ? (const balloon_boundary_point *)b->points.items + i : NULL;
}

size_t balloon_boundary_rows(const balloon_boundary *b) { return b->rows.n; }
const balloon_boundary_row *balloon_boundary_row_at(const balloon_boundary *b, size_t i)
{
  return i < b->rows.n ? (const balloon_boundary_row *)b->rows.items + i : NULL;
}
balloon_boundary_end balloon_boundary_end_of(const balloon_boundary *b) { return b->end; }
double balloon_boundary_reached(const balloon_boundary *b) { return b->reached; }
long balloon_boundary_evaluations(const balloon_boundary *b) { return cont_tracer_evals(b->td) + cont_tracer_evals(b->tq); }
long balloon_boundary_shots(const balloon_boundary *b) { return b->shots; }
const balloon_model *balloon_boundary_model(const balloon_boundary *b) { return &b->started; }

const char *balloon_boundary_why(const balloon_boundary *b)
{
  balloon_boundary *w = (balloon_boundary *)b;   /* (its words, made here) */
  const char *q = balloon_param_name(b->spec.q);
  const balloon_boundary_row *last = balloon_boundary_row_at(b, b->rows.n - 1);
  const double omega = last ? last->omega : b->spec.omega;
  switch (b->end) {
  case BALLOON_BOUNDARY_END_NO_START:
    snprintf(w->why, sizeof w->why, "no %s near the balloon given (Δ0 = %.8g, ω = %.6g) at %s = %g",
             b->spec.krein ? "Krein collision" : "Hopf point", balloon_delta0_of_l0(&b->started, b->spec.shot.l0),
             b->spec.omega, q, b->spec.from);
    break;
  case BALLOON_BOUNDARY_END_STEPS:
    snprintf(w->why, sizeof w->why, "incomplete: max_steps ran out at %s = %.6g", q, b->reached);
    break;
  case BALLOON_BOUNDARY_END_BACK:
    snprintf(w->why, sizeof w->why, "the boundary turned back in %s and returned to %s = %g (Δ0 = %.8g)", q, q,
             b->spec.from, last ? last->delta0 : 0.0);
    break;
  case BALLOON_BOUNDARY_END_LOST: case BALLOON_BOUNDARY_END_FAILED:
    snprintf(w->why, sizeof w->why, "lost the %s at %s = %.6g, ω = %.4g (ω falling to zero, a "
             "Bogdanov–Takens point, or a model's edge)", b->spec.krein ? "Krein collision" : "Hopf point", q, b->reached,
             omega);
    break;
  default: w->why[0] = '\0';
  }
  return b->why;
}
const balloon_boundary_spec *balloon_boundary_spec_of(const balloon_boundary *b) { return &b->spec; }
