/* test_stability.c — the spectrum of a steady drag-free balloon against
 * exact answers (MODEL.md, "Motion"):
 *   - the straight string on the axis (eyelet radius 0): transverse
 *     σ = i(±1 ± kπ√(p/λ)/l0) and axial σ = ±i kπ√p'(λ)/l0, k = 1…5, to
 *     1e-10, and σ = 0 at its branch points kπ√(p/λ)/l0 = 1;
 *   - a bent balloon (the published one at p_e = 15): the gyroscopic
 *     symmetry σ → −σ, σ → σ̄, and every low eigenvalue converged;
 *   - a fold in Δ0 (planar, virgin): a zero eigenvalue there, none at
 *     the fold in p_e;
 *   - the second method (shooting on det M(σ)) agreeing with the first. */
#include "check.h"

#include <stdlib.h>

#include "balloon/balloon.h"

static const double pi = 3.14159265358979323846;

static balloon_solver *solver(double eyelet_radius)
{
  balloon_model m;
  balloon_model_default(&m);
  m.eyelet_radius = eyelet_radius;
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solver_set_tolerances(s, 1e-12, 1e-14, 0.0);
  return s;
}

/* the straight string of length l0 between eyelets on the axis */
static balloon_shot straight(const balloon_model *m, double l0, double *g, double *dp)
{
  const double lambda = m->h / l0;
  const balloon_material mat = balloon_model_material(m, 1.0);
  const double p = balloon_tension(&mat, lambda);
  balloon_stretch st;
  balloon_stretch_of(&mat, p, 0.0, &st);
  *g = p / lambda;
  *dp = 1.0 / st.dp;
  return (balloon_shot){p, 0.0, 0.0, l0};
}

static double nearest(const balloon_mode *md, int n, double re, double im)
{
  double d = INFINITY;
  for (int k = 0; k < n; k++) d = fmin(d, hypot(md[k].re - re, md[k].im - im));
  return d;
}

static void straight_string_exact(void **state)
{
  (void)state;
  balloon_solver *s = solver(0.0);
  const balloon_model *m = balloon_solver_model(s);
  double g, dp;
  const double l0 = 8.0;
  const balloon_shot shot = straight(m, l0, &g, &dp);
  enum { MAX = 80 };
  balloon_mode md[MAX];
  balloon_spectrum_info in;
  assert_ok(balloon_spectrum(s, &shot, NULL, md, MAX, &in));
  double worst = 0.0;
  for (int k = 1; k <= 5; k++) {
    const double c = k * pi * sqrt(g) / l0, a = k * pi * sqrt(dp) / l0;
    const double want[6][2] = {{0, -1 + c}, {0, 1 - c}, {0, 1 + c}, {0, -1 - c}, {0, a}, {0, -a}};
    for (int w = 0; w < 6; w++) {
      const double d = nearest(md, in.count, want[w][0], want[w][1]);
      worst = fmax(worst, d);
      if (!(d < 1e-10)) fail_msg("k = %d, sigma = %.14f i: nearest computed %.3g away", k, want[w][1], d);
    }
  }
  print_message("# straight string (l0 = %g): the exact modes k = 1..5 within %.1e\n", l0, worst);
  assert_int_equal(in.unstable, 0);   /* (its 80th mode is past what 32 points resolve: not "stable") */
  /* its branch point: kπ√(p/λ)/l0 = 1 at k = 1 (bisection in l0) puts σ = 0 */
  double lo = 5.0, hi = 9.9;
  for (int it = 0; it < 200; it++) {
    const double mid = 0.5 * (lo + hi);
    double gm, dm;
    straight(m, mid, &gm, &dm);
    if (pi * sqrt(gm) / mid > 1.0) lo = mid; else hi = mid;
  }
  const balloon_shot bp = straight(m, 0.5 * (lo + hi), &g, &dp);
  assert_ok(balloon_spectrum(s, &bp, NULL, md, 4, &in));
  print_message("# at the first branch point (l0 = %.12f): |sigma| = %.1e\n", bp.l0, hypot(md[0].re, md[0].im));
  assert_true(hypot(md[0].re, md[0].im) < 1e-10);
  balloon_solver_free(s);
}

static void bent_balloon_symmetric_and_converged(void **state)
{
  (void)state;
  balloon_solver *s = solver(1.0);
  balloon_solution sol;
  assert_ok(balloon_solve_pe_nearest(s, 15.0, 1, -0.676, &sol));
  enum { MAX = 40 };
  balloon_mode md[MAX];
  balloon_spectrum_info in;
  assert_ok(balloon_spectrum(s, &sol.shot, NULL, md, MAX, &in));
  double asym = 0.0, worst_err = 0.0;
  for (int k = 0; k < 24; k++) {   /* the lowest 24: their partners are among the 40 */
    /* −σ and σ̄ (for an imaginary σ, −σ̄ is σ itself: no check) */
    asym = fmax(asym, nearest(md, in.count, -md[k].re, -md[k].im));
    asym = fmax(asym, nearest(md, in.count, md[k].re, -md[k].im));
    worst_err = fmax(worst_err, md[k].error);
  }
  print_message("# p_e = 15 balloon: lowest |sigma| %.10f, symmetry to %.1e, resolution change %.1e, %s\n",
                hypot(md[0].re, md[0].im), asym, worst_err, in.stable ? "stable" : "unstable");
  assert_true(asym < 1e-9);
  assert_true(worst_err < 1e-8);
  balloon_solver_free(s);
}

/* the smallest |σ| of the balloon at the fold of the p_e–Δ0 curve near
 * guess, the fold in u_k located by Newton (cont_fold_near) */
static double smallest_at_fold(balloon_solver *s, balloon_shot guess, int in_pe, double *fold_value)
{
  balloon_curve *c = balloon_curve_create(s, BALLOON_NONE, BALLOON_FIX_L0, 0.0);
  const balloon_curve_layout at = balloon_curve_layout_of(c);
  const int k = in_pe ? at.pe : at.l0;
  cont_tracer_opts o = balloon_curve_tracer_opts(c, 1e-12);
  o.h0 = 0.01;
  cont_tracer *tr = cont_tracer_create(balloon_curve_problem(c), &o);
  cont_located loc;
  assert_ok(cont_located_init(&loc, balloon_curve_problem(c)));
  balloon_solution sol = {0};
  sol.shot = guess;
  assert_ok(balloon_solver_newton(s, in_pe ? BALLOON_FIX_L0 : BALLOON_FIX_PE, &sol));
  double u[BALLOON_CURVE_MAX_N], dir[BALLOON_CURVE_MAX_N] = {0};
  assert_ok(balloon_curve_pack(c, &sol.shot, u));
  dir[in_pe ? at.l0 : at.pe] = 1.0;
  assert_ok(cont_fold_near(tr, u, dir, k, 60, &loc));
  balloon_shot at_fold;
  balloon_curve_unpack(c, loc.at.u, &at_fold);
  *fold_value = loc.at.u[k];
  balloon_mode md[4];
  balloon_spectrum_info in;
  assert_ok(balloon_spectrum(s, &at_fold, NULL, md, 4, &in));
  cont_located_free(&loc);
  cont_tracer_free(tr);
  balloon_curve_free(c);
  return hypot(md[0].re, md[0].im);
}

static void zero_eigenvalue_at_folds_in_delta0(void **state)
{
  (void)state;
  balloon_solver *s = solver(1.0);
  /* the two-loop family's folds (balloon trace --param pe --from 7 --to 3 --delta0-guess 0.238) */
  const balloon_shot near_delta0_fold = {6.676153639198594, -0.5347312602275147, 0.0, 8.863946264801944};
  const balloon_shot near_pe_fold = {3.9667560236558606, -0.5858593993888302, 0.0, 9.713809109460882};
  double v1, v2;
  const double at_delta0 = smallest_at_fold(s, near_delta0_fold, 0, &v1);
  const double at_pe = smallest_at_fold(s, near_pe_fold, 1, &v2);
  print_message("# smallest |sigma|: %.2e at the fold in delta0 (l0 = %.10f), %.2e at the fold in p_e (%.10f)\n",
                at_delta0, v1, at_pe, v2);
  /* σ² is linear in the distance from the fold: |σ| ~ its square root */
  assert_true(at_delta0 < 1e-4);
  assert_true(at_pe > 1e-2);
  balloon_solver_free(s);
}

/* the second, independent method: the same eigenvalues as zeros of the
 * shooting characteristic function det M(σ), to 1e-10 (at rtol 1e-12),
 * the growing one included; the straight string's exact ones likewise */
static void two_methods_agree(void **state)
{
  (void)state;
  balloon_solver *s = solver(1.0);
  const double guess[2][2] = {{15.0, -0.676}, {7.0, -0.2}};
  for (int b = 0; b < 2; b++) {
    balloon_solution sol;
    assert_ok(balloon_solve_pe_nearest(s, guess[b][0], 1, guess[b][1], &sol));
    balloon_mode md[8];
    balloon_spectrum_info in;
    assert_ok(balloon_spectrum(s, &sol.shot, NULL, md, 8, &in));
    double worst = 0.0;
    for (int k = 0; k < 8; k += 2) {
      double re = md[k].re, im = md[k].im;
      assert_ok(balloon_spectrum_shoot(s, &sol.shot, &re, &im, NULL));
      worst = fmax(worst, hypot(re - md[k].re, im - md[k].im));
      if (md[k].re > 1e-3) assert_true(re > 1e-3);   /* the growth confirmed */
    }
    print_message("# p_e = %g balloon (%s): collocation and shooting within %.1e\n", guess[b][0],
                  in.stable ? "stable" : "unstable", worst);
    assert_true(worst < 1e-10);
    assert_int_equal(in.unstable, b);   /* the one between the two-loop family's folds grows */
  }
  balloon_solver_free(s);
  s = solver(0.0);
  double g, dp;
  const balloon_shot shot = straight(balloon_solver_model(s), 8.0, &g, &dp);
  for (int k = 1; k <= 3; k++) {
    double re = 0.0, im = 1.0 + k * pi * sqrt(g) / 8.0 + 1e-3;   /* a start off the exact value */
    assert_ok(balloon_spectrum_shoot(s, &shot, &re, &im, NULL));
    assert_true(hypot(re, im - (1.0 + k * pi * sqrt(g) / 8.0)) < 1e-10);
  }
  balloon_solver_free(s);
}

static void refused(void **state)
{
  (void)state;
  balloon_model m;
  balloon_model_default(&m);
  m.dn = 0.1;
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_mode md[4];
  const balloon_shot shot = {15.0, 0.5, 0.0, 6.0};
  assert_int_equal(balloon_spectrum(s, &shot, NULL, md, 4, NULL), BALLOON_EINVAL);   /* drag: not yet */
  balloon_solver_free(s);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(straight_string_exact),
    cmocka_unit_test(bent_balloon_symmetric_and_converged),
    cmocka_unit_test(zero_eigenvalue_at_folds_in_delta0),
    cmocka_unit_test(two_methods_agree),
    cmocka_unit_test(refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
