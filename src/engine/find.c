/* find.c — the balloons a solve names, and each one's error estimate
 * (find.h): the searches of solve.c and solve_all.c, the final Newton,
 * the estimates by re-convergence at rtol/100. */
#include "balloon/find.h"

#include "balloon/curve.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cont/dense.h>

#include "balloon/model.h"
#include "balloon/profile.h"
#include "balloon/status.h"
#include "clock.h"

balloon_find_spec balloon_find_l0(double l0)
{
  return (balloon_find_spec){.target = BALLOON_FIX_L0, .l0 = l0, .crossings = -1};
}

balloon_find_spec balloon_find_pe(double pe)
{
  return (balloon_find_spec){.target = BALLOON_FIX_PE, .pe = pe, .crossings = -1};
}

void balloon_found_free(balloon_found *f)
{
  if (!f) return;
  free(f->solutions);
  free(f->errors);
  memset(f, 0, sizeof *f);
}


/* One Newton step at x with the solver's tolerances: x += −J⁻¹R in the
 * unknowns fix leaves free. */
static int newton_step(balloon_solver *s, balloon_fix fix, balloon_shot *x)
{
  double R[3], J[3][4];
  if (balloon_residual(s, x, R, J) != BALLOON_OK) return BALLOON_EINTEGRATE;
  const balloon_model *m = balloon_solver_model(s);
  int eq[3], cols[4];
  const int n = balloon_residual_components(m, eq);
  if (balloon_launch_unknowns(m, fix, cols) != n) return BALLOON_EINVAL;
  double A[9], d[3];   /* column-major, as cont_lu_solve takes it */
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++) A[i + n * j] = J[i][cols[j]];
    d[i] = -R[i];
  }
  if (cont_lu_solve(n, A, d, NULL) != 0) return BALLOON_ENOCONV;
  double *u[4] = {&x->pe, &x->alpha, &x->beta, &x->l0};
  for (int j = 0; j < n; j++) *u[cols[j]] += d[j];
  return BALLOON_OK;
}

/* the estimate at the solver's (tight) tolerances: Newton from the answer */
static int estimate(balloon_solver *s, balloon_fix fix, const balloon_solution *sol, balloon_error_estimate *out)
{
  const balloon_model *m = balloon_solver_model(s);
  memset(out, 0, sizeof *out);
  balloon_solution x = *sol;
  int st = balloon_solver_newton(s, fix, &x);
  if (st != BALLOON_OK) return st;
  /* already within the tight tolerance, Newton did not move: the first
   * Newton step there is then the estimate */
  if (x.newton_iterations == 0 && (st = newton_step(s, fix, &x.shot)) != BALLOON_OK) return st;
  balloon_shot_canonical(m, &x.shot);
  /* the change when re-converged at rtol/100; never below the value's own
   * round-off, a few ulps (an exact 0 would be no estimate: it means
   * Newton found nothing to move at the tighter tolerance, as with the
   * quadrature, whose balloons are at round-off at any rtol) */
  const balloon_shot *a = &sol->shot, *b = &x.shot;
  const double da = balloon_delta0_of_l0(m, a->l0), db = balloon_delta0_of_l0(m, b->l0);
  const double eps = 4.0 * DBL_EPSILON;
  out->have = 1;
  out->pe = fmax(fabs(a->pe - b->pe), eps * fabs(a->pe));
  out->l0 = fmax(fabs(a->l0 - b->l0), eps * fabs(a->l0));
  out->delta0 = fmax(fabs(da - db), eps * fmax(fabs(da), m->h / a->l0));
  out->alpha = fmax(fabs(a->alpha - b->alpha), eps * fmax(1.0, fabs(a->alpha)));
  /* planar, β ≡ 0 by symmetry: exactly */
  out->beta = balloon_model_planar(m) ? 0.0 : fmax(fabs(a->beta - b->beta), eps * fmax(1.0, fabs(a->beta)));
  return BALLOON_OK;
}

/* the solver at rtol/100 (atol in proportion), and back */
static void tighten(balloon_solver *s, double rtol)
{
  const double rt = fmax(1e-2 * rtol, 1e-14);
  balloon_solver_set_tolerances(s, rt, 1e-2 * rt, 0.0);
}

int balloon_estimate_error(balloon_solver *s, balloon_fix fix, const balloon_solution *sol,
                           balloon_error_estimate *out)
{
  const double rtol = balloon_solver_rtol(s), atol = balloon_solver_atol(s);
  tighten(s, rtol);
  const int st = estimate(s, fix, sol, out);
  balloon_solver_set_tolerances(s, rtol, atol, 0.0);
  return st;
}

/* the search: the balloons into f->solutions[0 .. f->n) */
static int search(balloon_solver *s, const balloon_find_spec *sp, balloon_found *f)
{
  const balloon_model *m = balloon_solver_model(s);
  balloon_solution *list = f->solutions;
  int st;
  if (sp->has_guess) {
    list[0].shot = sp->guess;
    st = balloon_solver_newton(s, sp->target, &list[0]);
    const double to = sp->target == BALLOON_FIX_L0 ? sp->l0 : sp->pe;
    if (st == BALLOON_OK && to > 0.0) st = balloon_solver_step(s, sp->target, to, &list[0]);
    f->n = 1;
    return st;
  }
  if (sp->target == BALLOON_FIX_L0) {
    if (sp->all) return balloon_solve_l0_all(s, sp->l0, list, BALLOON_FIND_MAX, &f->n);
    f->n = 1;
    return balloon_solve_l0(s, sp->l0, &list[0]);
  }
  st = balloon_solve_pe(s, sp->pe, list, BALLOON_FIND_MAX, &f->n);
  if (st == BALLOON_OK && sp->crossings >= 0) {
    int kept = 0;
    for (int k = 0; k < f->n; k++) {
      balloon_profile pr;
      if (balloon_profile_of(balloon_solver_shooter(s), m, &list[k].shot, 2, &pr, NULL, NULL) == BALLOON_OK &&
          pr.axis_crossings == sp->crossings)
        list[kept++] = list[k];
    }
    f->n = kept;
    if (kept == 0) st = BALLOON_ENOTFOUND;
  }
  if (st == BALLOON_OK && !sp->all) {
    list[0] = list[balloon_nearest_delta0(m, list, f->n, sp->has_delta0_guess, sp->delta0_guess)];
    f->n = 1;
  }
  return st;
}

int balloon_find(balloon_solver *s, const balloon_find_spec *sp, balloon_found *f)
{
  memset(f, 0, sizeof *f);
  if (!s || !sp || (sp->target != BALLOON_FIX_L0 && sp->target != BALLOON_FIX_PE)) return BALLOON_EINVAL;
  f->solutions = calloc(BALLOON_FIND_MAX, sizeof *f->solutions);
  f->errors = calloc(BALLOON_FIND_MAX, sizeof *f->errors);
  if (!f->solutions || !f->errors) return BALLOON_ENOMEM;
  const double t0 = balloon_now();
  int st = search(s, sp, f);
  /* the final Newton with the shooting asked for (the search shot once
   * over the string; a guess has been through it already) */
  const balloon_fix fix = sp->target;
  for (int k = 0; k < f->n && st == BALLOON_OK && !sp->has_guess; k++) {
    balloon_solution *x = &f->solutions[k];
    if (balloon_solver_shooting(s) == BALLOON_SHOOTING_SINGLE) {
      x->segments = 1;
      x->why = BALLOON_WHY_SINGLE;
      x->growth = balloon_solver_growth(s, fix, &x->shot);
    } else {
      balloon_solution y = *x;
      st = balloon_solver_newton(s, fix, &y);
      y.shots += x->shots;
      y.steps += x->steps;
      *x = y;
    }
  }
  f->seconds = balloon_now() - t0;
  if (st != BALLOON_OK) return st;
  const balloon_model *m = balloon_solver_model(s);
  for (int k = 0; k < f->n; k++) balloon_shot_canonical(m, &f->solutions[k].shot);
  const double rtol = balloon_solver_rtol(s), atol = balloon_solver_atol(s);
  tighten(s, rtol);
  for (int k = 0; k < f->n; k++) estimate(s, fix, &f->solutions[k], &f->errors[k]);
  balloon_solver_set_tolerances(s, rtol, atol, 0.0);
  balloon_shooter_quadrature_counts(balloon_solver_shooter(s), NULL, &f->fallbacks);
  return BALLOON_OK;
}
