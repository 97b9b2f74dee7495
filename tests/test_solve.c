/* test_solve.c — balloons against the published values (docs/model.md), against
 * themselves as tolerances tighten, against the first integral, and across
 * models that must agree. */
#include "check.h"

#include <string.h>

#include "balloon/profile.h"
#include "balloon/solve.h"
#include "balloon/status.h"

static balloon_model virgin(void)
{
  balloon_model m;
  balloon_model_default(&m);   /* γ = 33, h = 10, d_n = 0, Λ = λ_e */
  return m;
}

static balloon_model softened(double b)
{
  balloon_model m = virgin();
  m.b = b;
  return m;
}

/* the balloon at p_e nearest to Δ0 = target, and its profile */
static void solve_pe_near(const balloon_model *m, double pe, double target, double rtol,
                          balloon_solution *sol, balloon_profile *pr)
{
  balloon_solver *s = balloon_solver_create(m, BALLOON_SENS_VARIATIONAL);
  balloon_solver_set_tolerances(s, rtol, 1e-2 * rtol, 0.0);
  balloon_solution list[64];
  int n = 0;
  assert_ok(balloon_solve_pe(s, pe, list, 64, &n));
  int best = 0;
  for (int k = 1; k < n; k++)
    if (fabs(balloon_delta0_of_l0(m, list[k].shot.l0) - target)
        < fabs(balloon_delta0_of_l0(m, list[best].shot.l0) - target))
      best = k;
  *sol = list[best];
  assert_ok(balloon_profile_of(balloon_solver_shooter(s), m, &sol->shot, 101, pr, NULL, NULL));
  balloon_solver_free(s);
}

static void check_published(const balloon_model *m, double pe, double delta0, double l0, double l1)
{
  balloon_solution sol;
  balloon_profile pr;
  solve_pe_near(m, pe, delta0, 1e-8, &sol, &pr);
  assert_close(balloon_delta0_of_l0(m, sol.shot.l0), delta0, 0.002);
  assert_rel(sol.shot.l0, l0, 0.005, 0.0);
  assert_rel(pr.l1, l1, 0.005, 0.0);
  assert_true(sol.residual < 1e-7);
}

static void published_virgin_left(void **state)
{
  (void)state;
  balloon_model m = virgin();
  check_published(&m, 15, -0.676, 5.9665, 10.1);
}

static void published_softened_left(void **state)
{
  (void)state;
  balloon_model m = softened(0.527);
  check_published(&m, 15, -0.689, 5.9206, 10.1);
}

static void published_virgin_two_loop(void **state)
{
  (void)state;
  balloon_model m = virgin();
  check_published(&m, 7, 0.238, 13.123, 15.587);
}

static void published_softened_two_loop(void **state)
{
  (void)state;
  balloon_model m = softened(0.527);
  check_published(&m, 7, 0.231, 13.004, 15.723);
}

/* the straight-string start at Δ0 = −0.676 lands on the p_e = 15 balloon */
static void delta0_start_matches(void **state)
{
  (void)state;
  balloon_model m = virgin();
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution sol;
  assert_ok(balloon_solve_l0(s, balloon_l0_of_delta0(&m, -0.676), &sol));
  assert_rel(sol.shot.pe, 15.0, 0.005, 0.0);
  /* and the p_e scan at that tension finds this balloon again */
  balloon_solution list[64];
  int n = 0;
  assert_ok(balloon_solve_pe(s, sol.shot.pe, list, 64, &n));
  assert_close(list[0].shot.l0, sol.shot.l0, 1e-7);
  assert_close(list[0].shot.alpha, sol.shot.alpha, 1e-7);
  balloon_solver_free(s);
}

/* p_e and l0 settle as rtol tightens, at the rate the tolerance promises */
static void self_convergence(void **state)
{
  (void)state;
  balloon_model m = softened(0.527);
  const double l0 = balloon_l0_of_delta0(&m, -0.5);
  double ref_pe = 0.0, ref_l0 = 0.0;
  const double rtols[] = {1e-12, 1e-10, 1e-8, 1e-6};
  double err_pe[4] = {0}, err_l0[4] = {0};
  for (int k = 0; k < 4; k++) {
    balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
    balloon_solver_set_tolerances(s, rtols[k], 1e-2 * rtols[k], 0.0);
    balloon_solution a, b;
    assert_ok(balloon_solve_l0(s, l0, &a));
    /* the two-loop right balloon at p_e = 7: a longer, harder string */
    b.shot = (balloon_shot){7.0, -1.11, 0.0, 13.0};
    b.shots = b.steps = 0;
    assert_ok(balloon_solver_newton(s, BALLOON_FIX_PE, &b));
    if (k == 0) {
      ref_pe = a.shot.pe;
      ref_l0 = b.shot.l0;
    } else {
      err_pe[k] = fabs(a.shot.pe - ref_pe) / ref_pe;
      err_l0[k] = fabs(b.shot.l0 - ref_l0) / ref_l0;
      print_message("# rtol %.0e: p_e error %.2e, two-loop l0 error %.2e\n", rtols[k], err_pe[k], err_l0[k]);
      assert_true(err_pe[k] <= 50.0 * rtols[k]);
      assert_true(err_l0[k] <= 50.0 * rtols[k]);
    }
    balloon_solver_free(s);
  }
  /* and the errors fall as the tolerance does */
  assert_true(err_pe[1] < err_pe[3]);
  assert_true(err_l0[1] < err_l0[3]);
}

/* the first integral drifts in proportion to rtol */
static void first_integral(void **state)
{
  (void)state;
  const double rtols[] = {1e-6, 1e-8, 1e-10};
  double drift[3];
  for (int k = 0; k < 3; k++) {
    balloon_model m = softened(0.75);
    balloon_solution sol;
    balloon_profile pr;
    solve_pe_near(&m, 7, 0.23, rtols[k], &sol, &pr);
    drift[k] = pr.first_integral_drift;
    print_message("# rtol %.0e: first-integral drift %.2e\n", rtols[k], drift[k]);
    assert_true(drift[k] <= 100.0 * rtols[k]);
  }
  assert_true(drift[2] < drift[0]);
}

/* the 6-state model with d_n = 0 finds the planar balloon */
static void planar_equals_nonplanar(void **state)
{
  (void)state;
  balloon_model p = softened(0.527), d = softened(0.527);
  d.kind = BALLOON_KIND_DRAG;
  balloon_solver *sp = balloon_solver_create(&p, BALLOON_SENS_VARIATIONAL);
  balloon_solver *sd = balloon_solver_create(&d, BALLOON_SENS_VARIATIONAL);
  balloon_solver_set_tolerances(sp, 1e-11, 1e-13, 0.0);
  balloon_solver_set_tolerances(sd, 1e-11, 1e-13, 0.0);
  balloon_solution a, b;
  double l0 = balloon_l0_of_delta0(&p, -0.3);
  assert_ok(balloon_solve_l0(sp, l0, &a));
  assert_ok(balloon_solve_l0(sd, l0, &b));
  assert_rel(a.shot.pe, b.shot.pe, 1e-9, 1.0);
  assert_close(a.shot.alpha, b.shot.alpha, 1e-9);
  assert_close(b.shot.beta, 0.0, 1e-9);
  balloon_solver_free(sp);
  balloon_solver_free(sd);
}

/* at Λ = 1 every stretch is ≥ Λ: the response is virgin whatever b is */
static void softening_vanishes_at_Lambda_one(void **state)
{
  (void)state;
  double pe[2];
  const double bs[2] = {0.0, 0.75};
  for (int k = 0; k < 2; k++) {
    balloon_model m = softened(bs[k]);
    m.lambda_mode = BALLOON_LAMBDA_FIXED;
    m.Lambda = 1.0;
    balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
    balloon_solution sol;
    assert_ok(balloon_solve_l0(s, balloon_l0_of_delta0(&m, -0.3), &sol));
    pe[k] = sol.shot.pe;
    balloon_solver_free(s);
  }
  /* equal to the integration's noise: the virgin law alone warm-starts its
   * inverse, which moves λ by an ulp and CVODE's steps with it */
  assert_rel(pe[0], pe[1], 1e-10, 1.0);
  /* while Λ = λ_e with the same b does soften the string */
  balloon_model m = softened(0.75);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution sol;
  assert_ok(balloon_solve_l0(s, balloon_l0_of_delta0(&m, -0.3), &sol));
  assert_true(fabs(sol.shot.pe - pe[0]) > 1e-3 * pe[0]);
  balloon_solver_free(s);
}

/* with drag the balloon lags: β ≠ 0, and the scan by p_e finds it again */
static void drag_balloon(void **state)
{
  (void)state;
  balloon_model m = softened(0.527);
  m.dn = 1.0;
  m.lambda_mode = BALLOON_LAMBDA_FIXED;
  m.Lambda = 2.0;
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution sol;
  assert_ok(balloon_solve_l0(s, balloon_l0_of_delta0(&m, -0.4), &sol));
  assert_true(fabs(sol.shot.beta) > 1e-3);
  assert_true(sol.residual < 1e-7);
  balloon_solution list[64];
  int n = 0;
  assert_ok(balloon_solve_pe(s, sol.shot.pe, list, 64, &n));
  assert_close(list[0].shot.l0, sol.shot.l0, 1e-6);
  assert_close(list[0].shot.beta, sol.shot.beta, 1e-6);
  balloon_solver_free(s);
}

/* beyond the single-loop family's asymptote the start says so */
static void runaway_is_reported(void **state)
{
  (void)state;
  balloon_model m = virgin();
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution sol;
  int st = balloon_solve_l0(s, balloon_l0_of_delta0(&m, 0.3), &sol);
  assert_int_equal(st, BALLOON_EUNBOUNDED);
  /* the family ends near l0 = π√(γ/3) */
  assert_true(sol.shot.l0 > 10.0 && sol.shot.l0 < 3.14159265358979 * sqrt(11.0));
  balloon_solver_free(s);
}

/* BDF (Newton, analytic Jacobian) and Adams integrate the same balloon */
static void integrators_agree(void **state)
{
  (void)state;
  for (int drag = 0; drag < 2; drag++) {
    double pe[2][2];
    for (int method = 0; method < 2; method++)
      for (int integ = 0; integ < 2; integ++) {
        balloon_model m = softened(0.527);
        if (drag) {
          m.dn = 1.0;
          m.lambda_mode = BALLOON_LAMBDA_FIXED;
          m.Lambda = 2.0;
        }
        balloon_solver *s = balloon_solver_create(&m, (balloon_sens_method)method);
        balloon_shooter_set_integrator(balloon_solver_shooter(s), (balloon_integrator)integ);
        balloon_solver_set_tolerances(s, 1e-10, 1e-12, 0.0);
        balloon_solution sol;
        assert_ok(balloon_solve_l0(s, balloon_l0_of_delta0(&m, -0.5), &sol));
        pe[method][integ] = sol.shot.pe;
        balloon_solver_free(s);
      }
    for (int method = 0; method < 2; method++) assert_rel(pe[method][0], pe[method][1], 1e-8, 1.0);
    assert_rel(pe[0][0], pe[1][0], 1e-8, 1.0);
  }
}

/* the residual's Jacobian, as Newton sees it, against central differences */
static void residual_jacobian(void **state)
{
  (void)state;
  balloon_model m = softened(0.527);
  m.dn = 1.0;
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solver_set_tolerances(s, 1e-12, 1e-14, 0.0);
  balloon_shot x = {12.0, 0.8, 0.2, 8.0};
  double R[3], J[3][4];
  assert_ok(balloon_residual(s, &x, R, J));
  for (int j = 0; j < 4; j++) {
    double e = 1e-4 * (j == 0 ? x.pe : 1.0);
    balloon_shot xp = x, xm = x;
    double *cp = j == 0 ? &xp.pe : j == 1 ? &xp.alpha : j == 2 ? &xp.beta : &xp.l0;
    double *cm = j == 0 ? &xm.pe : j == 1 ? &xm.alpha : j == 2 ? &xm.beta : &xm.l0;
    *cp += e;
    *cm -= e;
    double Rp[3], Rm[3];
    assert_ok(balloon_residual(s, &xp, Rp, NULL));
    assert_ok(balloon_residual(s, &xm, Rm, NULL));
    for (int i = 0; i < 3; i++) assert_close(J[i][j], (Rp[i] - Rm[i]) / (2 * e), 2e-6 * (1 + fabs(J[i][j])));
  }
  balloon_solver_free(s);
}

/* the interrupt hook: asked between the scan's steps, a stop says so at
 * once; without it (or when it never asks to stop) the same balloons */
static int stop_after(void *ctx)
{
  int *calls = ctx;
  return ++*calls > 10;
}

static int never(void *ctx)
{
  ++*(int *)ctx;
  return 0;
}

static void interrupt_stops_a_search(void **state)
{
  (void)state;
  balloon_model m = virgin();
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution list[64], again[64];
  int n = 0, calls = 0;
  balloon_solver_set_interrupt(s, stop_after, &calls);
  assert_int_equal(balloon_solve_pe(s, 15.0, list, 64, &n), BALLOON_EINTERRUPTED);
  assert_int_equal(calls, 11);
  assert_int_equal(balloon_solver_interrupted(s), 1);
  calls = 0;
  balloon_solver_set_interrupt(s, never, &calls);
  assert_ok(balloon_solve_pe(s, 15.0, list, 64, &n));
  assert_true(calls > 200);    /* asked at every sample of the scan */
  balloon_solver_set_interrupt(s, NULL, NULL);
  int n2 = 0;
  assert_ok(balloon_solve_pe(s, 15.0, again, 64, &n2));
  assert_int_equal(n, n2);
  for (int k = 0; k < n; k++) assert_true(list[k].shot.l0 == again[k].shot.l0);
  /* and the steps toward a target */
  balloon_solution sol;
  calls = 0;
  balloon_solver_set_interrupt(s, stop_after, &calls);
  calls = 11;
  assert_int_equal(balloon_solve_l0(s, 6.0, &sol), BALLOON_EINTERRUPTED);
  balloon_solver_free(s);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(published_virgin_left),
    cmocka_unit_test(published_softened_left),
    cmocka_unit_test(published_virgin_two_loop),
    cmocka_unit_test(published_softened_two_loop),
    cmocka_unit_test(delta0_start_matches),
    cmocka_unit_test(self_convergence),
    cmocka_unit_test(first_integral),
    cmocka_unit_test(planar_equals_nonplanar),
    cmocka_unit_test(softening_vanishes_at_Lambda_one),
    cmocka_unit_test(drag_balloon),
    cmocka_unit_test(runaway_is_reported),
    cmocka_unit_test(residual_jacobian),
    cmocka_unit_test(integrators_agree),
    cmocka_unit_test(interrupt_stops_a_search),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
