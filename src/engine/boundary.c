/* boundary.c — a Hopf point followed in a second parameter (see boundary.h). */
#include "balloon/boundary.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cont/foldcont.h>
#include <cont/locate.h>

#include "balloon/profile.h"
#include "balloon/status.h"
#include "balloon/trace.h"
#include "stability_internal.h"

/* ψ's eigenvalue refined by shooting to TRACK_TOL (1 + |σ|): far better
 * than the location needs (ψ's slope is of order 1 in the chord parameter) */
#define TRACK_TOL 1e-11
/* a refined eigenvalue further than this (1 + ω) from its start is taken
 * for another mode's (the modes of a drag curve lie 0.07 apart and less):
 * ψ is not evaluated there, and the search steps shorter */
#define SAME_MODE 0.02
/* the eigenvalues ψ has refined in the current search, by l0 */
enum { SEEN = 64 };
/* the crossing pair at ω below this has met its conjugate: a
 * Bogdanov–Takens point, where the natural continuation ends */
#define OMEGA_MIN 1e-3
/* ψ's zero to this in the chord parameter (the trace's sigma_tol) */
#define PSI_TOL 1e-9

balloon_boundary_opts balloon_boundary_defaults(void) { return (balloon_boundary_opts){.max_steps = 400}; }

struct balloon_boundary {
  balloon_boundary_spec spec;
  balloon_boundary_opts o;
  balloon_solver *s;
  balloon_curve *curve;
  cont_tracer *tr;
  balloon_model started;    /* the model at q = from */
  double rtol;
  /* the crossing eigenvalue: tracked from point to point (sigma, with
   * det M's slope there), at the last zero located (at), and at the last
   * two points kept (their q), for the prediction */
  double complex sigma, slope, at;
  double seen_l0[SEEN];
  double complex seen_sigma[SEEN];
  int nseen;
  double complex hist_sigma[2];
  double hist_q[2];
  int nhist;
  long shots;
  balloon_boundary_row *rows;
  size_t n, cap;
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
  else if (o.max_steps < 1) *why = "max_steps";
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
  balloon_model *m = balloon_solver_model(b->s);
  if (balloon_model_continued(m, spec->q, spec->from, why) == BALLOON_OK && !(m->dn > 0.0))
    *why = "dn (the model has no drag: no Hopf points)";
  if (*why) {
    balloon_boundary_free(b);
    return NULL;
  }
  b->started = *m;
  b->rtol = balloon_solver_rtol(s);
  b->curve = balloon_curve_create(b->s, BALLOON_NONE, BALLOON_FIX_L0, 0.0, NULL, NULL);
  const cont_tracer_opts to = b->curve ? balloon_curve_tracer_opts(b->curve, b->rtol) : cont_tracer_defaults();
  if (!b->curve || !(b->tr = cont_tracer_create(balloon_curve_problem(b->curve), &to))) {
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
  cont_tracer_free(b->tr);
  balloon_curve_free(b->curve);
  balloon_solver_free(b->s);
  free(b->rows);
  free(b);
}

/* ψ's start at l0: the eigenvalue refined nearest it in this search
 * (interpolated between the nearest on either side), else sigma */
static double complex start_at(const balloon_boundary *b, double l0)
{
  int lo = -1, hi = -1;
  for (int k = 0; k < b->nseen && k < SEEN; k++) {
    if (b->seen_l0[k] <= l0 && (lo < 0 || b->seen_l0[k] > b->seen_l0[lo])) lo = k;
    if (b->seen_l0[k] >= l0 && (hi < 0 || b->seen_l0[k] < b->seen_l0[hi])) hi = k;
  }
  if (lo >= 0 && hi >= 0 && b->seen_l0[hi] > b->seen_l0[lo])
    return b->seen_sigma[lo] +
           (b->seen_sigma[hi] - b->seen_sigma[lo]) * (l0 - b->seen_l0[lo]) / (b->seen_l0[hi] - b->seen_l0[lo]);
  return lo >= 0 ? b->seen_sigma[lo] : hi >= 0 ? b->seen_sigma[hi] : b->sigma;
}

/* ψ = Re σ of the tracked eigenvalue at pt, refined by shooting from its
 * start there; NAN where the shooting fails or lands on another mode */
static double psi(const cont_point *pt, void *ctx)
{
  balloon_boundary *b = ctx;
  balloon_shot shot;
  balloon_curve_shot_at(b->curve, pt->u, &shot);
  const double complex start = start_at(b, shot.l0);
  double re = creal(start), im = cimag(start);
  b->shots++;
  if (spectrum_shoot(balloon_curve_solver(b->curve), &shot, &re, &im, NULL, &b->slope, TRACK_TOL) != BALLOON_OK)
    return NAN;
  const double complex z = re + I * fabs(im);
  if (!(cabs(z - start) < SAME_MODE * (1.0 + cimag(start)))) {
    b->slope = 0.0;
    return NAN;
  }
  if (im < 0.0) b->slope = 0.0;   /* (det M's slope at the conjugate) */
  b->sigma = z;
  const int k = b->nseen++ % SEEN;
  b->seen_l0[k] = shot.l0;
  b->seen_sigma[k] = z;
  return re;
}

/* q into the curve's model, and the crossing eigenvalue predicted there
 * from the last two points kept (the last one's after one) */
static void set_param(void *ctx, double q)
{
  balloon_boundary *b = ctx;
  balloon_curve_set(b->curve, b->spec.q, q);
  if (b->nhist >= 2)
    b->sigma = b->hist_sigma[1] + (b->hist_sigma[1] - b->hist_sigma[0]) * (q - b->hist_q[1]) /
                                      (b->hist_q[1] - b->hist_q[0]);
  else if (b->nhist == 1)
    b->sigma = b->hist_sigma[1];
  b->slope = 0.0;
  b->nseen = 0;   /* a new curve: its own search */
}

/* the eigenvalue at a located zero (ψ evaluated there last), into b->at: 0, or −1 */
static int sigma_at(balloon_boundary *b, const cont_located *loc)
{
  return isnan(psi(&loc->at, b)) ? -1 : (b->at = b->sigma, 0);
}

/* the point found from the prediction is the one followed: within 0.5 in
 * l0 and 20 % (+ 0.5) in p_e of it, its ω within 20 % (+ 0.05) of the
 * last point's, and ω not fallen to zero */
static int same_point(void *ctx, const double *pred, const cont_located *loc)
{
  balloon_boundary *b = ctx;
  const balloon_curve_layout at = balloon_curve_layout_of(b->curve);
  if (!(fabs(loc->at.u[at.l0] - pred[at.l0]) < 0.5 && fabs(loc->at.u[at.pe] - pred[at.pe]) < 0.2 * pred[at.pe] + 0.5))
    return 0;
  const double last = cimag(b->hist_sigma[1]);
  return sigma_at(b, loc) == 0 && fabs(cimag(b->at) - last) < 0.2 * last + 0.05 && cimag(b->at) > OMEGA_MIN;
}

/* a located point kept as a row (its eigenvalue in b->at) */
static int keep_point(void *ctx, double q, const cont_located *loc)
{
  balloon_boundary *b = ctx;
  if (b->n == b->cap) {
    const size_t cap = b->cap ? 2 * b->cap : 64;
    balloon_boundary_row *r = realloc(b->rows, cap * sizeof *r);
    if (!r) return BALLOON_ENOMEM;
    b->rows = r;
    b->cap = cap;
  }
  const balloon_curve_layout at = balloon_curve_layout_of(b->curve);
  const balloon_model *m = balloon_curve_model(b->curve);
  balloon_profile prof;
  if (balloon_curve_profile(b->curve, loc->at.u, &prof) != BALLOON_OK) return BALLOON_EINTEGRATE;
  const double l0 = loc->at.u[at.l0], delta0 = (l0 - m->h) / l0;
  const double spread = fabs(loc->lo.u[at.l0] - loc->hi.u[at.l0]) * m->h / (l0 * l0);
  b->rows[b->n++] = (balloon_boundary_row){q, delta0, loc->at.u[at.pe], prof.lambda_e, l0, loc->at.u[at.alpha],
                                           at.beta >= 0 ? loc->at.u[at.beta] : 0.0, cimag(b->at),
                                           balloon_location_error(spread, b->rtol, delta0, 0)};
  b->hist_sigma[0] = b->hist_sigma[1];
  b->hist_q[0] = b->hist_q[1];
  b->hist_sigma[1] = b->at;
  b->hist_q[1] = q;
  b->nhist++;
  b->reached = q;
  return 0;
}

int balloon_boundary_run(balloon_boundary *b)
{
  const balloon_curve_layout at = balloon_curve_layout_of(b->curve);
  b->n = 0;
  b->nhist = 0;
  b->end = BALLOON_BOUNDARY_END_NO_START;
  b->reached = b->spec.from;
  /* the first point: the balloon given, on the curve at q = from, and the
   * zero of ψ nearest it along the curve */
  balloon_solution sol;
  memset(&sol, 0, sizeof sol);
  sol.shot = b->spec.shot;
  if (balloon_solver_newton(b->s, BALLOON_FIX_L0, &sol) != BALLOON_OK) return BALLOON_OK;
  balloon_curve_set(b->curve, b->spec.q, b->spec.from);
  const int n = cont_tracer_problem(b->tr)->n;
  double *u = calloc(2 * (size_t)n, sizeof *u), *dir = u ? u + n : NULL;
  cont_located first;
  if (!u || cont_located_init(&first, cont_tracer_problem(b->tr)) != CONT_OK) {
    free(u);
    b->end = BALLOON_BOUNDARY_END_FAILED;
    return BALLOON_ENOMEM;
  }
  balloon_curve_pack(b->curve, &sol.shot, u);
  dir[at.l0] = 1.0;
  b->sigma = I * b->spec.omega;
  b->slope = 0.0;
  b->nseen = 0;
  int st = BALLOON_OK;
  if (cont_zero_near(b->tr, u, dir, psi, b, PSI_TOL, 60, &first) == CONT_OK && sigma_at(b, &first) == 0) {
    cont_foldcont_opts fo = cont_foldcont_defaults();
    fo.psi = psi;
    fo.psi_tol = PSI_TOL;
    fo.from = b->spec.from;
    fo.to = b->spec.to;
    fo.max_steps = b->o.max_steps;
    fo.set = set_param;
    fo.accept = same_point;
    fo.fold = keep_point;
    fo.ctx = b;
    double reached;
    const int fc = cont_foldcont_run(b->tr, &first, &fo, &reached);
    switch (fc) {
    case CONT_OK: b->end = BALLOON_BOUNDARY_END_COMPLETE; break;
    case CONT_CONTINUE: b->end = BALLOON_BOUNDARY_END_STEPS; break;
    case CONT_ENOCONV: b->end = BALLOON_BOUNDARY_END_LOST; break;
    default: b->end = BALLOON_BOUNDARY_END_FAILED; st = fc; break;
    }
  }
  cont_located_free(&first);
  free(u);
  return st;
}

size_t balloon_boundary_rows(const balloon_boundary *b) { return b->n; }
const balloon_boundary_row *balloon_boundary_row_at(const balloon_boundary *b, size_t i)
{
  return i < b->n ? &b->rows[i] : NULL;
}
balloon_boundary_end balloon_boundary_end_of(const balloon_boundary *b) { return b->end; }
double balloon_boundary_reached(const balloon_boundary *b) { return b->reached; }
long balloon_boundary_evaluations(const balloon_boundary *b) { return cont_tracer_evals(b->tr); }
long balloon_boundary_shots(const balloon_boundary *b) { return b->shots; }
const balloon_model *balloon_boundary_model(const balloon_boundary *b) { return &b->started; }

const char *balloon_boundary_why(const balloon_boundary *b)
{
  balloon_boundary *w = (balloon_boundary *)b;   /* (its words, made here) */
  const char *q = balloon_param_name(b->spec.q);
  const double omega = b->n ? b->rows[b->n - 1].omega : b->spec.omega;
  switch (b->end) {
  case BALLOON_BOUNDARY_END_NO_START:
    snprintf(w->why, sizeof w->why, "no Hopf point near the balloon given (Δ0 = %.8g, ω = %.6g) at %s = %g",
             balloon_delta0_of_l0(&b->started, b->spec.shot.l0), b->spec.omega, q, b->spec.from);
    break;
  case BALLOON_BOUNDARY_END_STEPS:
    snprintf(w->why, sizeof w->why, "incomplete: max_steps ran out at %s = %.6g", q, b->reached);
    break;
  case BALLOON_BOUNDARY_END_LOST: case BALLOON_BOUNDARY_END_FAILED:
    snprintf(w->why, sizeof w->why, "lost the Hopf point at %s = %.6g, ω = %.4g (the boundary may turn back in %s "
             "here, or ω fall to zero: a Bogdanov–Takens point)", q, b->reached, omega, q);
    break;
  default: w->why[0] = '\0';
  }
  return b->why;
}
