/* test_material.c — the law, its inverse to round-off, its derivatives
 * against central differences, and the work integral. */
#include "check.h"

#include "balloon/material.h"
#include "balloon/status.h"

/* λ(p(λ)) = λ for stretches across the whole range, virgin and softened */
static void inverse_roundtrip(void **state)
{
  (void)state;
  const double bs[] = {0.0, 0.527, 0.75, 2.0};
  const double Ls[] = {1.0, 1.5, 2.0, 3.0};
  for (size_t ib = 0; ib < 4; ib++)
    for (size_t iL = 0; iL < 4; iL++) {
      balloon_material m;
      balloon_material_init(&m, 33.0, bs[ib], Ls[iL]);
      for (int k = 0; k <= 400; k++) {
        double l = 1.0 + 1e-9 + 4.0 * k / 400.0;   /* 1⁺ … 5 */
        double p = balloon_tension(&m, l);
        balloon_stretch st;
        assert_ok(balloon_stretch_of(&m, p, 0.0, &st));
        assert_rel(st.lambda, l, 1e-15, 1.0);   /* a few ulps */
        /* and the tension it implies, to round-off in λ times the slope
         * (p is ill-conditioned in λ near λ = 1, where p → 0) */
        if (st.dp > 0.0)
          assert_close(balloon_tension(&m, st.lambda), p, 8e-16 * l / st.dp + 4e-16 * p);
      }
    }
}

/* approaching Λ from below, where dp/dλ is infinite */
static void inverse_near_Lambda(void **state)
{
  (void)state;
  balloon_material m;
  balloon_material_init(&m, 33.0, 0.527, 2.0);
  for (int k = 1; k <= 15; k++) {
    double l = 2.0 - pow(10.0, -k);
    double p = balloon_tension(&m, l);
    balloon_stretch st;
    assert_ok(balloon_stretch_of(&m, p, 0.0, &st));
    assert_close(st.lambda, l, 4e-16 * 2.0 + 1e-15);
    assert_true(st.dp >= 0.0 && st.dp < 1.0);
    assert_true(st.dLambda > 0.0 && st.dLambda <= 1.0 + 1e-12);
  }
  /* exactly at the kink: dλ/dp is 0 on the softened side */
  balloon_stretch st;
  assert_ok(balloon_stretch_of(&m, m.p_Lambda * (1.0 - 1e-15), 0.0, &st));
  assert_true(st.dp < 1e-6);
  assert_close(st.dLambda, 1.0, 1e-6);
}

static void inverse_extremes(void **state)
{
  (void)state;
  balloon_material m;
  balloon_material_init(&m, 1e4, 0.75, 2.0);
  balloon_stretch st;
  /* nearly slack: λ − 1 ≈ p/γ for the virgin law (below Λ: softened, so larger) */
  assert_ok(balloon_stretch_of(&m, 1e-12, 0.0, &st));
  assert_true(st.lambda >= 1.0 && st.lambda < 1.0 + 1e-12);
  balloon_material_init(&m, 33.0, 0.0, 1.0);
  assert_ok(balloon_stretch_of(&m, 1e8, 0.0, &st));
  assert_rel(balloon_tension(&m, st.lambda), 1e8, 1e-14, 1.0);
  assert_int_equal(balloon_stretch_of(&m, 0.0, 0.0, &st), BALLOON_ESLACK);
  assert_int_equal(balloon_stretch_of(&m, -1.0, 0.0, &st), BALLOON_ESLACK);
  assert_int_equal(balloon_stretch_of(&m, NAN, 0.0, &st), BALLOON_ESLACK);
}

/* a warm start never changes the answer */
static void inverse_guess_independent(void **state)
{
  (void)state;
  balloon_material m;
  balloon_material_init(&m, 50.0, 0.75, 2.0);
  for (int k = 1; k < 50; k++) {
    double p = m.p_Lambda * k / 50.0;
    balloon_stretch a, b, c;
    assert_ok(balloon_stretch_of(&m, p, 0.0, &a));
    assert_ok(balloon_stretch_of(&m, p, 1.01, &b));
    assert_ok(balloon_stretch_of(&m, p, 1.999, &c));
    assert_rel(a.lambda, b.lambda, 1e-15, 1.0);   /* a few ulps */
    assert_rel(a.lambda, c.lambda, 1e-15, 1.0);
  }
}

/* on the virgin side the warm start lands on the cold start's root from
 * either side of it, near or far, and falls back to the cold start from a
 * guess where the cubic is not monotone */
static void virgin_guess_independent(void **state)
{
  (void)state;
  balloon_material m;
  balloon_material_init(&m, 33.0, 0.0, 1.0);
  for (int k = 0; k <= 200; k++) {
    double l = 1.0 + 1e-6 + 9.0 * k / 200.0;   /* 1⁺ … 10 */
    double p = balloon_tension(&m, l);
    balloon_stretch cold;
    assert_ok(balloon_stretch_of(&m, p, 0.0, &cold));
    const double guesses[] = {l * (1 - 1e-12), l * (1 + 1e-12), 0.9 * l, 1.1 * l, 3.0 * l, 0.05 * l, -1.0, NAN};
    for (size_t g = 0; g < sizeof guesses / sizeof *guesses; g++) {
      balloon_stretch warm;
      assert_ok(balloon_stretch_of(&m, p, guesses[g], &warm));
      assert_rel(warm.lambda, cold.lambda, 1e-15, 1.0);
      assert_rel(warm.dp, cold.dp, 1e-14, 0.0);
    }
  }
}

static double lambda_at(double gamma, double b, double Lambda, double p)
{
  balloon_material m;
  balloon_material_init(&m, gamma, b, Lambda);
  balloon_stretch st;
  balloon_stretch_of(&m, p, 0.0, &st);
  return st.lambda;
}

/* every derivative of λ(p; γ, b, Λ) against a central difference */
static void derivatives_fd(void **state)
{
  (void)state;
  const double g = 33.0;
  const double cases[][3] = {{0.527, 2.0, 0}, {0.75, 2.0, 0}, {0.0, 2.0, 0}, {0.527, 1.3, 0}};
  for (size_t c = 0; c < 4; c++) {
    double b = cases[c][0], L = cases[c][1];
    balloon_material m;
    balloon_material_init(&m, g, b, L);
    m.want_db = true;
    for (int k = 1; k <= 12; k++) {
      double p = m.p_Lambda * (0.05 + 1.2 * k / 12.0);   /* both sides of the kink */
      if (fabs(p - m.p_Lambda) < 0.05 * m.p_Lambda) continue;
      balloon_stretch st;
      assert_ok(balloon_stretch_of(&m, p, 0.0, &st));
      double e = 1e-6;
      double dp = (lambda_at(g, b, L, p * (1 + e)) - lambda_at(g, b, L, p * (1 - e))) / (2 * e * p);
      double dg = (lambda_at(g * (1 + e), b, L, p) - lambda_at(g * (1 - e), b, L, p)) / (2 * e * g);
      double dL = (lambda_at(g, b, L + e, p) - lambda_at(g, b, L - e, p)) / (2 * e);
      assert_rel(st.dp, dp, 1e-6, 1e-3);
      assert_rel(st.dgamma, dg, 1e-6, 1e-4);
      assert_rel(st.dLambda, dL, 1e-5, 1e-3);
      /* ∂p/∂Λ at fixed λ (the motion's tied Λ) */
      balloon_material mp, mm;
      balloon_material_init(&mp, g, b, L + e);
      balloon_material_init(&mm, g, b, L - e);
      const double dpL = (balloon_tension(&mp, st.lambda) - balloon_tension(&mm, st.lambda)) / (2 * e);
      assert_rel(balloon_tension_dLambda(&m, st.lambda), dpL, 1e-6, 1e-4);
      if (p > m.p_Lambda || b == 0.0) assert_true(balloon_tension_dLambda(&m, st.lambda) == 0.0);
      if (b > 0.0) {
        double db = (lambda_at(g, b + e, L, p) - lambda_at(g, b - e, L, p)) / (2 * e);
        assert_rel(st.db, db, 1e-6, 1e-4);
      } else if (p < m.p_Lambda) {
        /* at b = 0 the one-sided difference must agree with want_db */
        double db = (lambda_at(g, 2 * e, L, p) - lambda_at(g, e, L, p)) / e;
        assert_rel(st.db, db, 1e-4, 1e-4);
      }
    }
  }
}

static void eyelet_stretch(void **state)
{
  (void)state;
  for (double pe = 0.5; pe < 100.0; pe *= 1.7) {
    balloon_eyelet_stretch e = balloon_eyelet_stretch_of(33.0, pe);
    double l = e.lambda_e;
    assert_rel(33.0 / 3.0 * (l - 1.0 / (l * l)), pe, 4e-15, 1.0);
    double h = 1e-6 * pe;
    double dpe = (balloon_eyelet_stretch_of(33.0, pe + h).lambda_e
                  - balloon_eyelet_stretch_of(33.0, pe - h).lambda_e) / (2 * h);
    double dg = (balloon_eyelet_stretch_of(33.0 + 1e-5, pe).lambda_e
                 - balloon_eyelet_stretch_of(33.0 - 1e-5, pe).lambda_e) / 2e-5;
    assert_rel(e.dpe, dpe, 1e-7, 1e-3);
    assert_rel(e.dgamma, dg, 1e-7, 1e-4);
  }
}

/* W = ∫ p dλ: exact for the virgin law; additive and with dW/dhi = p otherwise */
static void work_integral(void **state)
{
  (void)state;
  balloon_material v;
  balloon_material_init(&v, 33.0, 0.0, 2.0);
  double W = balloon_tension_work(&v, 1.2, 2.5);
  double exact = 11.0 * ((2.5 * 2.5 - 1.2 * 1.2) / 2.0 + 1.0 / 2.5 - 1.0 / 1.2);
  assert_rel(W, exact, 1e-15, 1.0);

  balloon_material m;
  balloon_material_init(&m, 33.0, 0.75, 2.0);
  double a = 1.1, b = 1.7, c = 2.6;
  assert_rel(balloon_tension_work(&m, a, c),
             balloon_tension_work(&m, a, b) + balloon_tension_work(&m, b, c), 1e-14, 1.0);
  assert_rel(balloon_tension_work(&m, c, a), -balloon_tension_work(&m, a, c), 1e-15, 1.0);
  for (double x = 1.05; x < 2.0; x += 0.1) {
    double h = 1e-5;
    double dW = (balloon_tension_work(&m, a, x + h) - balloon_tension_work(&m, a, x - h)) / (2 * h);
    assert_rel(dW, balloon_tension(&m, x), 1e-8, 1.0);
  }
  /* against a fine midpoint rule in w = √(Λ − λ), where the integrand is smooth */
  double lo = 1.3, sum = 0.0;
  int N = 200000;
  double w0 = 0.0, w1 = sqrt(2.0 - lo);
  for (int i = 0; i < N; i++) {
    double w = w0 + (i + 0.5) * (w1 - w0) / N;
    sum += balloon_tension(&m, 2.0 - w * w) * 2.0 * w * (w1 - w0) / N;
  }
  assert_rel(balloon_tension_work(&m, lo, 2.0), sum, 1e-9, 1.0);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(inverse_roundtrip),
    cmocka_unit_test(inverse_near_Lambda),
    cmocka_unit_test(inverse_extremes),
    cmocka_unit_test(inverse_guess_independent),
    cmocka_unit_test(virgin_guess_independent),
    cmocka_unit_test(derivatives_fd),
    cmocka_unit_test(eyelet_stretch),
    cmocka_unit_test(work_integral),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
