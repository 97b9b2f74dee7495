/* test_folds.c — balloon folds located by Newton on the minimally augmented
 * system: the second derivatives it needs against differences of the exact
 * Jacobian, its quadratic convergence from a crude start, and its agreement
 * with Brent's location along the curve. */
#include "check.h"

#include <string.h>

#include "balloon/curve.h"
#include "balloon/solve.h"
#include "cont/locate.h"

typedef struct {
  const char *name;
  double b, dn, Lambda;    /* Lambda ≤ 0: eyelet */
  double delta0;           /* start of the trace */
} scene;

static const scene scenes[] = {
  {"planar virgin", 0.0, 0.0, 0.0, -0.7},
  {"planar softened, Lambda = eyelet", 0.527, 0.0, 0.0, -0.7},
  {"drag, Lambda = 2", 0.527, 1.0, 2.0, -0.8},
};

static balloon_solver *solver_of(const scene *sc, double rtol)
{
  balloon_model m;
  balloon_model_default(&m);
  m.b = sc->b;
  m.dn = sc->dn;
  if (sc->Lambda > 0) {
    m.lambda_mode = BALLOON_LAMBDA_FIXED;
    m.Lambda = sc->Lambda;
  }
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solver_set_tolerances(s, rtol, 1e-2 * rtol, 0.0);
  return s;
}

/* F_uu[v, e_j] against the difference of J(u ± ε e_j) v, on the p_e–Δ0
 * curve and with a continued h, eyelet radius, fixed Λ, γ, d_n or b */
static void second_derivatives(void **state)
{
  (void)state;
  const balloon_param qs[] = {BALLOON_NONE, BALLOON_H, BALLOON_EYELET_RADIUS, BALLOON_LAMBDA,
                              BALLOON_GAMMA, BALLOON_DN, BALLOON_B};
  for (size_t c = 0; c < sizeof scenes / sizeof *scenes; c++)
  for (size_t iq = 0; iq < sizeof qs / sizeof *qs; iq++) {
    if (qs[iq] == BALLOON_LAMBDA && !(scenes[c].Lambda > 0)) continue;
    if (qs[iq] == BALLOON_DN && !(scenes[c].dn > 0)) continue;
    if (qs[iq] == BALLOON_B && !(scenes[c].b > 0)) continue;     /* b ≥ 0: no central difference at 0 */
    balloon_solver *s = solver_of(&scenes[c], 1e-12);
    balloon_curve *cv = balloon_curve_create(s, qs[iq], BALLOON_FIX_L0, 8.0, NULL, NULL);
    const cont_problem *p = balloon_curve_problem(cv);
    assert_non_null(p->fuu);
    const int n = p->n, m = n - 1;
    balloon_shot shot = {12.0, 0.7, 0.4, 8.0};
    double u[BALLOON_CURVE_MAX_N], v[BALLOON_CURVE_MAX_N] = {0.3, -0.5, 0.2, 0.7, 0.4};
    balloon_curve_pack(cv, &shot, u);
    double H[BALLOON_CURVE_MAX_N * BALLOON_CURVE_MAX_N];
    assert_ok(p->fuu(u, v, H, p->params));
    for (int j = 0; j < n; j++) {
      double e = 1e-4 * (j == 0 ? u[0] : 1.0), up[BALLOON_CURVE_MAX_N], um[BALLOON_CURVE_MAX_N];
      memcpy(up, u, sizeof up);
      memcpy(um, u, sizeof um);
      up[j] += e;
      um[j] -= e;
      double F[BALLOON_CURVE_MAX_N], Jp[BALLOON_CURVE_MAX_N * BALLOON_CURVE_MAX_N], Jm[BALLOON_CURVE_MAX_N * BALLOON_CURVE_MAX_N];
      assert_ok(p->fdf(up, F, Jp, p->params));
      assert_ok(p->fdf(um, F, Jm, p->params));
      for (int i = 0; i < m; i++) {
        double dp = 0.0, dm = 0.0;
        for (int l = 0; l < n; l++) {
          dp += Jp[i + m * l] * v[l];
          dm += Jm[i + m * l] * v[l];
        }
        double fd = (dp - dm) / (2 * e);
        if (!(fabs(H[i + m * j] - fd) <= 1e-5 * (1.0 + fabs(fd))))
          fail_msg("%s, continued parameter %d: F_uu[v, e_%d]_%d = %.10g, difference %.10g", scenes[c].name,
                   (int)qs[iq], j, i, H[i + m * j], fd);
      }
    }
    balloon_curve_free(cv);
    balloon_solver_free(s);
  }
}

/* the first fold in p_e or l0 on the branch from the straight string */
static void folds_by_newton(void **state)
{
  (void)state;
  for (size_t c = 0; c < sizeof scenes / sizeof *scenes; c++) {
    balloon_solver *s = solver_of(&scenes[c], 1e-10);
    balloon_model *m = balloon_solver_model(s);
    balloon_solution sol;
    assert_ok(balloon_solve_l0(s, balloon_l0_of_delta0(m, scenes[c].delta0), &sol));
    balloon_curve *cv = balloon_curve_create(s, BALLOON_NONE, BALLOON_FIX_L0, 0.0, NULL, NULL);
    const balloon_curve_layout at = balloon_curve_layout_of(cv);
    cont_tracer_opts o = cont_tracer_defaults();
    o.ftol = 1e-10;
    o.accept = 1e-9;
    o.fold_exact = 1;            /* Newton proper: quadratic if the second derivatives are exact */
    cont_tracer *tr = cont_tracer_create(balloon_curve_problem(cv), &o);
    o.fold_exact = 0;
    cont_tracer *chord = cont_tracer_create(balloon_curve_problem(cv), &o);
    double u[BALLOON_CURVE_MAX_N], dir[BALLOON_CURVE_MAX_N] = {0};
    balloon_curve_pack(cv, &sol.shot, u);
    dir[at.l0] = 1.0;
    assert_ok(cont_tracer_start(tr, u, dir));
    int found = 0;
    const cont_problem *p = balloon_curve_problem(cv);
    cont_point a, b, fold, fold2;
    cont_located loc;
    assert_ok(cont_point_init(&a, p));
    assert_ok(cont_point_init(&b, p));
    assert_ok(cont_point_init(&fold, p));
    assert_ok(cont_point_init(&fold2, p));
    assert_ok(cont_located_init(&loc, p));
    for (int i = 0; i < 400 && !found; i++) {
      assert_ok(cont_tracer_step(tr));
      cont_point_copy(&a, cont_tracer_previous(tr));
      cont_point_copy(&b, cont_tracer_point(tr));
      int k = (a.t[at.pe] > 0) != (b.t[at.pe] > 0) ? at.pe : (a.t[at.l0] > 0) != (b.t[at.l0] > 0) ? at.l0 : -1;
      if (k < 0) continue;
      assert_ok(cont_locate(tr, &a, &b, cont_test_fold, &k, 1e-13, &loc));
      /* Newton from the far end of the step, not from Brent's answer */
      cont_fold_stats st;
      assert_ok(cont_fold_newton(tr, k, &b, &fold, &st));
      print_message("# %s: fold in %s at %.12f (Brent %.12f), %d iterations, residuals", scenes[c].name,
                    k == at.pe ? "p_e" : "l0", fold.u[k], loc.at.u[k], st.iterations);
      for (int r = 0; r < st.nresiduals; r++) print_message(" %.1e", st.residuals[r]);
      print_message("\n");
      assert_true(st.iterations <= 7);
      assert_rel(fold.u[k], loc.at.u[k], 1e-9, 1.0);
      /* quadratic: once below 1e-3, each residual is at most ~ the square of the last */
      for (int r = 1; r < st.nresiduals; r++)
        if (st.residuals[r - 1] < 1e-3 && st.residuals[r - 1] > 1e-9)
          assert_true(st.residuals[r] < 50.0 * st.residuals[r - 1] * st.residuals[r - 1] + 1e-9);
      /* the default reuses the second derivatives while the residual falls
       * fast: the same fold, with fewer second-order shots */
      cont_fold_stats st2;
      assert_ok(cont_fold_newton(chord, k, &b, &fold2, &st2));
      print_message("#   reused: %d evaluations, %d of the second derivatives (exact: %d, %d)\n",
                    st2.evaluations, st2.second_order, st.evaluations, st.second_order);
      assert_rel(fold2.u[k], fold.u[k], 1e-9, 1.0);
      assert_true(st2.second_order < st.second_order && st2.evaluations <= st.evaluations + 3);
      found = 1;
    }
    assert_true(found);
    cont_point_free(&a);
    cont_point_free(&b);
    cont_point_free(&fold);
    cont_point_free(&fold2);
    cont_located_free(&loc);
    cont_tracer_free(chord);
    cont_tracer_free(tr);
    balloon_curve_free(cv);
    balloon_solver_free(s);
  }
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(second_derivatives),
    cmocka_unit_test(folds_by_newton),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
