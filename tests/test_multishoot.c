/* test_multishoot.c — multiple shooting: its block-sparse Jacobian against
 * central differences (values, and no nonzero outside the pattern), its
 * balloons against single shooting's and the published values, and the
 * solver's choice between the two (requested, by growth, reported). */
#include "check.h"

#include <stdlib.h>
#include <string.h>

#include "balloon/solve.h"
#include "balloon/status.h"
#include "multishoot.h"
#include "scenes.h"

/* J (sparse, exact) against central differences of F at a point off the
 * solution set, with the nodes moved off the trajectory */
static void check_jacobian(const scene *sc, balloon_fix fix, int M)
{
  balloon_model m;
  balloon_shot shot;
  balloon_shooter *sh = scene_shooter(sc, BALLOON_SENS_VARIATIONAL, &m, &shot);
  balloon_multishoot *h = balloon_multishoot_create(sh, &m, fix, M, &shot);
  assert_non_null(h);
  const int N = balloon_multishoot_size(h);
  const cont_pattern p = balloon_multishoot_pattern(h);
  double *u = calloc((size_t)N, sizeof(double)), *F = calloc((size_t)N, sizeof(double));
  double *Fp = calloc((size_t)N, sizeof(double)), *Fm = calloc((size_t)N, sizeof(double));
  double *J = calloc((size_t)p.nnz, sizeof(double));
  assert_ok(balloon_multishoot_guess(h, &shot, u));
  for (int i = 0; i < N; i++) u[i] *= 1.0 + 1e-3 * ((i * 7) % 5 - 2);
  assert_ok(balloon_multishoot_eval(h, u, F, J));
  for (int j = 0; j < N; j++) {
    const double e = 1e-5 * fmax(1.0, fabs(u[j])), uj = u[j];
    u[j] = uj + e;
    assert_ok(balloon_multishoot_eval(h, u, Fp, NULL));
    u[j] = uj - e;
    assert_ok(balloon_multishoot_eval(h, u, Fm, NULL));
    u[j] = uj;
    long k = p.colptr[j];
    for (int i = 0; i < N; i++) {
      const double fd = (Fp[i] - Fm[i]) / (2 * e);
      double exact = 0.0;
      if (k < p.colptr[j + 1] && p.rowind[k] == i) exact = J[k++];
      else if (fabs(fd) > 1e-6)
        fail_msg("%s, %d segments: dF_%d/du_%d = %.6g outside the pattern", sc->name, M, i, j, fd);
      if (!(fabs(exact - fd) <= 1e-5 * (1.0 + fabs(fd))))
        fail_msg("%s, %d segments, fix %s: dF_%d/du_%d exact %.12g, central difference %.12g", sc->name, M,
                 fix == BALLOON_FIX_L0 ? "l0" : "pe", i, j, exact, fd);
    }
  }
  free(u); free(F); free(Fp); free(Fm); free(J);
  balloon_multishoot_free(h);
  balloon_shooter_free(sh);
}

static void jacobian_matches_differences(void **state)
{
  (void)state;
  for (int c = 0; c < NSCENES; c++) {
    check_jacobian(&scenes[c], BALLOON_FIX_L0, 2);
    check_jacobian(&scenes[c], BALLOON_FIX_PE, 5);
  }
}

static void pattern_is_block_sparse(void **state)
{
  (void)state;
  balloon_model m;
  model_of(&scenes[0], &m);
  balloon_shooter *sh = balloon_shooter_create(&m, BALLOON_SENS_VARIATIONAL);
  const int M = 32;
  balloon_multishoot *h = balloon_multishoot_create(sh, &m, BALLOON_FIX_L0, M, &scenes[0].shot);
  const int N = balloon_multishoot_size(h);
  assert_int_equal(N, 2 + 4 * (M - 1));
  /* p_e, α: one block each (Λ = λ_e puts p_e in every block); Y_k: −I and Φ */
  const long nnz = balloon_multishoot_pattern(h).nnz;
  assert_int_equal(nnz, (long)(4 + 4 * (M - 2) + 2) + 4 + 4 * (M - 1) * (1 + 4) - 2 * 4);
  assert_true(nnz < (long)N * N / 10);
  balloon_multishoot_free(h);
  assert_null(balloon_multishoot_create(sh, &m, BALLOON_FIX_L0, 1, &scenes[0].shot));
  balloon_shooter_free(sh);
}

/* the same balloon by single and by multiple shooting, at tight tolerance */
static void same_balloon(const balloon_model *m, balloon_fix fix, balloon_solution start, int M)
{
  balloon_solver *s = balloon_solver_create(m, BALLOON_SENS_VARIATIONAL);
  balloon_solver_set_tolerances(s, 1e-12, 1e-14, 0.0);
  balloon_solution a = start, b = start;
  assert_ok(balloon_solver_newton(s, fix, &a));
  assert_int_equal(a.segments, 1);
  balloon_solver_set_shooting(s, BALLOON_SHOOTING_MULTIPLE, M, 0.0);
  assert_ok(balloon_solver_newton(s, fix, &b));
  assert_int_equal(b.segments, M);
  assert_int_equal(b.why, BALLOON_WHY_REQUESTED);
  assert_rel(a.shot.pe, b.shot.pe, 1e-9, 1.0);
  assert_close(a.shot.alpha, b.shot.alpha, 1e-9);
  assert_close(a.shot.beta, b.shot.beta, 1e-9);
  assert_rel(a.shot.l0, b.shot.l0, 1e-9, 1.0);
  assert_true(b.continuity < 1e-9);
  assert_true(b.single_residual < 1e-9);
  balloon_solver_free(s);
}

static void agrees_with_single_shooting(void **state)
{
  (void)state;
  balloon_model m;
  balloon_model_default(&m);
  balloon_solution x = {0};
  x.shot = (balloon_shot){13.9, 0.25, 0.0, 6.25};          /* virgin, Δ0 = −0.6 */
  same_balloon(&m, BALLOON_FIX_L0, x, 8);
  m.b = 0.527;
  m.lambda_mode = BALLOON_LAMBDA_FIXED;
  m.Lambda = 1.8;                                           /* the kink inside the string */
  x.shot = (balloon_shot){10.57, 0.4157, 0.0, 6.25};
  same_balloon(&m, BALLOON_FIX_L0, x, 16);
  m.dn = 1.0;
  m.Lambda = 2.0;                                           /* the paper's drag case */
  x.shot = (balloon_shot){4.754, 0.448, -3.086, 10.0 / 1.3};
  same_balloon(&m, BALLOON_FIX_L0, x, 8);
  m.lambda_mode = BALLOON_LAMBDA_EYELET;                    /* Λ = λ_e, p_e fixed */
  x.shot = (balloon_shot){11.31, 0.6556, -0.9069, 7.6923};
  same_balloon(&m, BALLOON_FIX_PE, x, 4);
}

/* the published virgin two-loop balloon (docs/model.md) by multiple shooting */
static void published_two_loop(void **state)
{
  (void)state;
  balloon_model m;
  balloon_model_default(&m);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution list[64];
  int n = 0;
  assert_ok(balloon_solve_pe(s, 7, list, 64, &n));
  int k = balloon_nearest_delta0(&m, list, n, 1, 0.238);
  balloon_solver_set_shooting(s, BALLOON_SHOOTING_MULTIPLE, 12, 0.0);
  balloon_solution x = list[k];
  assert_ok(balloon_solver_newton(s, BALLOON_FIX_PE, &x));
  assert_int_equal(x.segments, 12);
  assert_close(balloon_delta0_of_l0(&m, x.shot.l0), 0.238, 0.002);
  assert_rel(x.shot.l0, 13.13, 0.005, 0.0);
  balloon_solver_free(s);
}

/* auto: single while the growth is small, multiple past the limit */
static void auto_choice(void **state)
{
  (void)state;
  balloon_model m;
  balloon_model_default(&m);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution x = {0};
  x.shot = (balloon_shot){13.9, 0.25, 0.0, 6.25};
  balloon_solver_set_shooting(s, BALLOON_SHOOTING_AUTO, 6, 0.0);
  assert_ok(balloon_solver_newton(s, BALLOON_FIX_L0, &x));
  assert_int_equal(x.segments, 1);
  assert_int_equal(x.why, BALLOON_WHY_SINGLE);
  /* a straight-ish string: the growth is of order 1 */
  assert_true(x.growth > 0.1 && x.growth < 10.0);
  const double G = x.growth;
  balloon_solver_set_shooting(s, BALLOON_SHOOTING_AUTO, 6, 0.5 * G);
  assert_ok(balloon_solver_newton(s, BALLOON_FIX_L0, &x));
  assert_int_equal(x.segments, 6);
  assert_int_equal(x.why, BALLOON_WHY_GROWTH);
  assert_rel(x.growth, G, 1e-4, 0.0);
  assert_rel(x.shot.pe, 13.9042408, 1e-7, 0.0);
  balloon_solver_free(s);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(jacobian_matches_differences),
    cmocka_unit_test(pattern_is_block_sparse),
    cmocka_unit_test(agrees_with_single_shooting),
    cmocka_unit_test(published_two_loop),
    cmocka_unit_test(auto_choice),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
