/* test_quadrature.c — the quadrature method (drag-free balloons by the
 * first integral, src/steady/shoot_quadrature.c) against CVODES shooting on the
 * published cases, against itself as its nodes double (self-convergence to
 * round-off), against the exact straight string on the axis and its branch
 * points, on long multi-loop strings, through the sampled shot (the shape
 * and the deformed length), the shot to the ground and the refusal of drag.
 * Its Jacobian against central differences is in test_jacobian.c. */
#include "check.h"

#include <string.h>

#include "balloon/profile.h"
#include "balloon/solve.h"
#include "balloon/status.h"

static balloon_model published_model(double b)
{
  balloon_model m;
  balloon_model_default(&m);   /* γ = 33, h = 10, d_n = 0, Λ = λ_e */
  m.b = b;
  return m;
}

/* the same with a fixed Λ (Lambda > 0), else Λ = λ_e */
static balloon_model softened_model(double b, double Lambda)
{
  balloon_model m = published_model(b);
  if (Lambda > 0.0) {
    m.lambda_mode = BALLOON_LAMBDA_FIXED;
    m.Lambda = Lambda;
  }
  return m;
}

static balloon_solver *solver(const balloon_model *m, balloon_sens_method method, double rtol)
{
  balloon_solver *s = balloon_solver_create(m, method);
  assert_non_null(s);
  assert_ok(balloon_solver_set_tolerances(s, rtol, 1e-2 * rtol, 0.0));
  return s;
}

/* docs/model.md's four drag-free balloons */
static const struct {
  double b, pe, delta0;
} published[] = {{0.0, 15, -0.676}, {0.527, 15, -0.689}, {0.0, 7, 0.238}, {0.527, 7, 0.231}};
enum { NPUB = sizeof published / sizeof published[0] };

/* the published balloon by method at rtol, its profile (101 points) */
static void published_solve(int c, balloon_sens_method method, double rtol, balloon_solution *sol,
                            balloon_profile *pr)
{
  const balloon_model m = published_model(published[c].b);
  balloon_solver *s = solver(&m, method, rtol);
  assert_ok(balloon_solve_pe_nearest(s, published[c].pe, 1, published[c].delta0, sol));
  assert_ok(balloon_profile_of(balloon_solver_shooter(s), &m, &sol->shot, 101, pr, NULL, NULL));
  balloon_solver_free(s);
}

/* quadrature against CVODES shooting at rtol 1e-13: l0, α, l1, the widest
 * radius and the least stretch to 1e-11 (relative); the quadrature's
 * residual at round-off, its first integral exact by construction */
static void agrees_with_shooting(void **state)
{
  (void)state;
  for (int c = 0; c < NPUB; c++) {
    balloon_solution a, q;
    balloon_profile pa, pq;
    published_solve(c, BALLOON_SENS_VARIATIONAL, 1e-13, &a, &pa);
    published_solve(c, BALLOON_SENS_QUADRATURE, 1e-13, &q, &pq);
    assert_rel(q.shot.l0, a.shot.l0, 1e-11, 1.0);
    assert_rel(q.shot.alpha, a.shot.alpha, 1e-11, 1.0);
    assert_rel(pq.l1, pa.l1, 1e-11, 1.0);
    assert_rel(pq.r_max, pa.r_max, 1e-11, 1.0);
    assert_rel(pq.lambda_min, pa.lambda_min, 1e-11, 1.0);
    assert_int_equal(pq.axis_crossings, pa.axis_crossings);
    assert_true(q.residual < 1e-13);
    assert_true(pq.first_integral_drift < 1e-13);
  }
}

/* r(l0) and the derivatives Newton uses, at fixed nodes */
static void shot_at_nodes(const balloon_model *m, const balloon_shot *shot, int nodes, balloon_shot_result *res)
{
  balloon_shooter *sh = balloon_shooter_create(m, BALLOON_SENS_QUADRATURE);
  assert_ok(balloon_shooter_set_quadrature_nodes(sh, nodes));
  assert_ok(balloon_shoot(sh, shot, BALLOON_SENS_BIT(BALLOON_PE) | BALLOON_SENS_BIT(BALLOON_ALPHA), res));
  balloon_shooter_free(sh);
}

/* the largest difference of the end position (derivatives: 0), relative to
 * the eyelet height h = 10 (z(l0) = h + ∫ dz: its round-off is h's), or of
 * its derivatives by p_e and α (1), each relative to its size (at least 1) */
static double distance_of(const balloon_shot_result *a, const balloon_shot_result *b, int derivatives)
{
  double d = 0.0;
  for (int i = 0; i < 3; i++) {
    if (!derivatives) d = fmax(d, fabs(a->r[i] - b->r[i]) / 10.0);
    else
      for (int q = BALLOON_PE; q <= BALLOON_ALPHA; q++)
        d = fmax(d, fabs(a->dr[q][i] - b->dr[q][i]) / fmax(1.0, fabs(b->dr[q][i])));
  }
  return d;
}

static double distance(const balloon_shot_result *a, const balloon_shot_result *b)
{
  return fmax(distance_of(a, b, 0), distance_of(a, b, 1));
}

/* Self-convergence: at the published balloons, the end state and its
 * derivatives as the Chebyshev intervals double (8 … 64) against 128, each
 * relative to its size: the error falls at least geometrically until it
 * reaches round-off (1e-14), and the adaptive choice at rtol 1e-14 lands
 * within 1e-13 of 128.  Prints the count each case needs for the position
 * to a few ulps, 3e-15 of h (docs/accuracy.md). */
static void self_convergence(void **state)
{
  (void)state;
  for (int c = 0; c < NPUB; c++) {
    balloon_solution sol;
    balloon_profile pr;
    published_solve(c, BALLOON_SENS_QUADRATURE, 1e-12, &sol, &pr);
    const balloon_model m = published_model(published[c].b);
    balloon_shot_result ref, res;
    shot_at_nodes(&m, &sol.shot, 128, &ref);
    double last = INFINITY;
    int need = 0;
    printf("# case %d (b = %g, p_e = %g), end position / its derivatives:", c, published[c].b, published[c].pe);
    for (int n = 8; n <= 64; n *= 2) {
      shot_at_nodes(&m, &sol.shot, n, &res);
      const double d = distance(&res, &ref), dr = distance_of(&res, &ref, 0);
      printf(" n = %d: %.1e / %.1e;", n, dr, distance_of(&res, &ref, 1));
      if (!need && dr <= 3e-15) need = n;   /* a few ulps */
      if (last > 5e-14) assert_true(d <= 0.5 * last);   /* converging, until round-off */
      last = d;
    }
    printf(" the position to 3e-15 h from n = %d\n", need ? need : 128);
    assert_true(need > 0 && last <= 5e-14);
    /* the adaptive count at rtol 1e-14 */
    balloon_shooter *sh = balloon_shooter_create(&m, BALLOON_SENS_QUADRATURE);
    assert_ok(balloon_shooter_set_tolerances(sh, 1e-14, 1e-16));
    assert_ok(balloon_shoot(sh, &sol.shot, BALLOON_SENS_BIT(BALLOON_PE) | BALLOON_SENS_BIT(BALLOON_ALPHA), &res));
    assert_true(distance(&res, &ref) <= 1e-13);
    balloon_shooter_free(sh);
  }
}

/* The straight string on the axis (eyelet radius 0, α = 0): x ≡ 0, z = h −
 * λ_e l0 exactly; the linearised transverse motion x'' = −(λ/p) x gives
 * ∂x(l0)/∂α = √(λ_e p_e) sin(√(λ_e/p_e) l0), which vanishes at the branch
 * points l0 = kπ √(p_e/λ_e) (docs/model.md) — to round-off. */
static void straight_string(void **state)
{
  (void)state;
  balloon_model m = published_model(0.0);
  m.eyelet_radius = 0.0;
  const double pe = 12.0, le = balloon_virgin_stretch(m.gamma, pe), omega = sqrt(le / pe);
  balloon_shooter *sh = balloon_shooter_create(&m, BALLOON_SENS_QUADRATURE);
  assert_ok(balloon_shooter_set_tolerances(sh, 1e-12, 1e-14));
  const unsigned mask = BALLOON_SENS_BIT(BALLOON_PE) | BALLOON_SENS_BIT(BALLOON_ALPHA);
  for (int k = 1; k <= 5; k++) {
    const double at = k * 3.14159265358979323846 / omega;   /* the k-th branch point */
    const double l0s[3] = {at, 0.7 * at, 1.2 * at};
    for (int j = 0; j < 3; j++) {
      balloon_shot shot = {pe, 0.0, 0.0, l0s[j]};
      balloon_shot_result res;
      assert_ok(balloon_shoot(sh, &shot, mask, &res));
      assert_true(res.r[0] == 0.0);
      assert_close(res.r[2], m.h - le * l0s[j], 1e-13 * (m.h + le * l0s[j]));
      assert_close(res.dr[BALLOON_ALPHA][0], sqrt(le * pe) * sin(omega * l0s[j]), 2e-14 * sqrt(le * pe));
      assert_close(res.dr[BALLOON_ALPHA][2], 0.0, 1e-14);
      assert_close(res.dr[BALLOON_PE][0], 0.0, 1e-14);
      if (j == 0) assert_close(res.dr[BALLOON_ALPHA][0], 0.0, 2e-14 * sqrt(le * pe));
    }
  }
  balloon_shooter_free(sh);
}

/* Long strings: the 5-loop balloon of p_e = 7 and the 30-loop one of
 * p_e = 5 at h = 50 (l0 ≈ 183), both methods at rtol 1e-12: the same
 * balloon (l0 to 1e-11 relative, shooting's error there is about 1e-12
 * relative), the same axis crossings */
static void multi_loop(void **state)
{
  (void)state;
  const struct {
    double pe, h, delta0;
    int crossings;
  } cases[] = {{7.0, 10.0, 0.7138, 5}, {5.0, 50.0, 0.727, 30}};
  for (int c = 0; c < 2; c++) {
    balloon_model m = published_model(0.0);
    m.h = cases[c].h;
    balloon_solution sol[2];
    balloon_profile pr[2];
    for (int k = 0; k < 2; k++) {
      balloon_solver *s = solver(&m, k ? BALLOON_SENS_QUADRATURE : BALLOON_SENS_VARIATIONAL, 1e-12);
      balloon_solver_set_l0_max(s, 400.0);
      assert_ok(balloon_solve_pe_nearest(s, cases[c].pe, 1, cases[c].delta0, &sol[k]));
      assert_ok(balloon_profile_of(balloon_solver_shooter(s), &m, &sol[k].shot, 11, &pr[k], NULL, NULL));
      balloon_solver_free(s);
    }
    assert_int_equal(pr[0].axis_crossings, cases[c].crossings);
    assert_int_equal(pr[1].axis_crossings, cases[c].crossings);
    assert_rel(sol[1].shot.l0, sol[0].shot.l0, 1e-11, 1.0);
    assert_rel(sol[1].shot.alpha, sol[0].shot.alpha, 1e-10, 1.0);
    assert_rel(pr[1].l1, pr[0].l1, 1e-11, 1.0);
  }
}

typedef struct {
  double s[64], x[64], z[64], p[64], lambda[64];
  int n, kinds[8];
} samples;

static int take(void *ctx, const balloon_sample *smp)
{
  samples *a = ctx;
  if (a->n >= 64) return 1;
  a->s[a->n] = smp->s;
  a->x[a->n] = smp->r[0];
  a->z[a->n] = smp->r[2];
  a->p[a->n] = smp->p;
  a->lambda[a->n] = smp->lambda;
  a->kinds[smp->kind]++;
  a->n++;
  return 0;
}

/* A sampled shot (the shape output): the same samples, in the same order
 * and of the same kinds, as CVODES's, to its accuracy; on the two-loop
 * balloon (one axis crossing, two widest points) and on a string crossing a
 * fixed Λ (the kinks, balloon_shoot_at) */
static void sampled_shot(void **state)
{
  (void)state;
  const struct {
    double b, Lambda;   /* Lambda ≤ 0: eyelet */
    balloon_shot shot;
  } cases[] = {{0.0, 0.0, {7.0, -1.1037979, 0.0, 13.13}}, {0.75, 1.15, {7.0, -1.11, 0.0, 13.03}}};
  for (int c = 0; c < 2; c++) {
    balloon_model m = softened_model(cases[c].b, cases[c].Lambda);
    samples a[2];
    double l1[2];
    double at[11];
    for (int i = 0; i <= 10; i++) at[i] = cases[c].shot.l0 * i / 10.0;
    at[10] = cases[c].shot.l0;
    for (int k = 0; k < 2; k++) {
      memset(&a[k], 0, sizeof a[k]);
      balloon_shooter *sh = balloon_shooter_create(&m, k ? BALLOON_SENS_QUADRATURE : BALLOON_SENS_VARIATIONAL);
      /* CVODES across the kinks: 2.6e-10 off in p at rtol 1e-12, 1.5e-11 at 1e-13 */
      assert_ok(balloon_shooter_set_tolerances(sh, k ? 1e-12 : 1e-13, k ? 1e-14 : 1e-15));
      if (c == 0) assert_ok(balloon_shoot_sampled(sh, &cases[c].shot, 21, take, &a[k], &l1[k]));
      else assert_ok(balloon_shoot_at(sh, &cases[c].shot, 11, at, take, &a[k]));
      balloon_shooter_free(sh);
    }
    assert_int_equal(a[0].n, a[1].n);
    for (int kind = 0; kind < 8; kind++) assert_int_equal(a[0].kinds[kind], a[1].kinds[kind]);
    for (int i = 0; i < a[0].n; i++) {
      assert_close(a[1].s[i], a[0].s[i], 1e-9);
      assert_close(a[1].x[i], a[0].x[i], 1e-9);
      assert_close(a[1].z[i], a[0].z[i], 1e-9);
      assert_rel(a[1].p[i], a[0].p[i], 1e-10, 1.0);
      assert_rel(a[1].lambda[i], a[0].lambda[i], 1e-10, 1.0);
    }
    if (c == 0) {
      assert_int_equal(a[1].kinds[BALLOON_SAMPLE_AXIS], 1);
      assert_int_equal(a[1].kinds[BALLOON_SAMPLE_RHO_MAX], 2);
      assert_rel(l1[1], l1[0], 1e-10, 1.0);
    } else {
      assert_true(a[1].kinds[BALLOON_SAMPLE_KINK] >= 2);
    }
  }
}

/* The angle scan's shot to the ground, through balloon_solve_pe: the same
 * balloons of p_e = 7 (their number and their l0) by both methods */
static void scan_finds_the_same(void **state)
{
  (void)state;
  const balloon_model m = published_model(0.0);
  balloon_solution list[2][32];
  int n[2];
  for (int k = 0; k < 2; k++) {
    balloon_solver *s = solver(&m, k ? BALLOON_SENS_QUADRATURE : BALLOON_SENS_VARIATIONAL, 1e-10);
    assert_ok(balloon_solve_pe(s, 7.0, list[k], 32, &n[k]));
    balloon_solver_free(s);
  }
  assert_true(n[0] >= 2);
  assert_int_equal(n[0], n[1]);
  for (int i = 0; i < n[0]; i++) assert_rel(list[1][i].shot.l0, list[0][i].shot.l0, 1e-8, 1.0);
}

/* Every derivative of the end state (by p_e, α, γ, h, b, Λ and l0) against
 * the variational sensitivities at rtol 1e-12, on the virgin string (also
 * by b at b = 0, where ∂λ/∂b ∝ √(p_e − p): the mean stretch is taken in
 * √(p_e − q)), the softened one with Λ = λ_e, a fixed Λ the string stays
 * below, and one it crosses (the quarter loop split at θ_Λ, which moves
 * with every parameter) */
static void derivatives_agree(void **state)
{
  (void)state;
  const struct {
    double b, Lambda;
    balloon_shot shot;
  } cases[] = {{0.0, 0.0, {15.0, 0.9, 0.0, 8.35}},
               {0.527, 0.0, {7.0, -1.11, 0.0, 13.03}},
               {0.75, 1.3, {7.0, -1.11, 0.0, 13.03}},
               {0.75, 1.15, {7.0, -1.11, 0.0, 13.03}}};
  for (int c = 0; c < 4; c++) {
    balloon_model m = softened_model(cases[c].b, cases[c].Lambda);
    balloon_shot_result r[2];
    for (int k = 0; k < 2; k++) {
      balloon_shooter *sh = balloon_shooter_create(&m, k ? BALLOON_SENS_QUADRATURE : BALLOON_SENS_VARIATIONAL);
      assert_ok(balloon_shooter_set_tolerances(sh, 1e-13, 1e-15));
      assert_ok(balloon_shoot(sh, &cases[c].shot, 0xffu, &r[k]));
      balloon_shooter_free(sh);
    }
    const balloon_param qs[] = {BALLOON_PE, BALLOON_ALPHA, BALLOON_GAMMA, BALLOON_H, BALLOON_B, BALLOON_LAMBDA};
    for (int i = 0; i < 3; i += 2) {
      assert_close(r[1].r[i], r[0].r[i], 1e-10);
      assert_close(r[1].slope[i], r[0].slope[i], 1e-9);
      for (size_t j = 0; j < sizeof qs / sizeof qs[0]; j++)
        if (!(fabs(r[1].dr[qs[j]][i] - r[0].dr[qs[j]][i]) <= 1e-8 * (1.0 + fabs(r[0].dr[qs[j]][i]))))
          fail_msg("case %d: d r_%d / d q%d: quadrature %.12g, variational %.12g", c, i, (int)qs[j], r[1].dr[qs[j]][i],
                   r[0].dr[qs[j]][i]);
    }
  }
}

/* With drag there is no first integral of this form: refused */
static void drag_refused(void **state)
{
  (void)state;
  balloon_model m = published_model(0.0);
  m.dn = 1.0;
  balloon_shooter *sh = balloon_shooter_create(&m, BALLOON_SENS_QUADRATURE);
  balloon_shot shot = {15.0, 0.9, 0.1, 8.35};
  balloon_shot_result res;
  assert_int_equal(balloon_shoot(sh, &shot, 0, &res), BALLOON_EINVAL);
  assert_int_equal(balloon_shooter_set_quadrature_nodes(sh, 1), BALLOON_EINVAL);
  assert_int_equal(balloon_shooter_set_quadrature_nodes(sh, 129), BALLOON_EINVAL);
  balloon_shooter_free(sh);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(agrees_with_shooting),
    cmocka_unit_test(self_convergence),
    cmocka_unit_test(straight_string),
    cmocka_unit_test(multi_loop),
    cmocka_unit_test(sampled_shot),
    cmocka_unit_test(derivatives_agree),
    cmocka_unit_test(scan_finds_the_same),
    cmocka_unit_test(drag_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
