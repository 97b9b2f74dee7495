/* test_clock.c — shots in the tension clock (dτ = (p_e/p) ds), and their
 * sensitivities, against shots in s and against an independent reference: classical RK4 in long
 * double on the planar virgin equations, written here from docs/model.md, with
 * one Richardson step (fifth order, ~1e-17 at the step counts used). */
#include "check.h"

#include "balloon/profile.h"
#include "balloon/shoot.h"
#include "balloon/status.h"

typedef long double real;

/* the virgin law's inverse: λ³ − (3p/γ)λ² − 1 = 0, by bisection then Newton */
static real ref_stretch(real gamma, real p)
{
  real c = 3 * p / gamma, lo = c > 1 ? c : 1, hi = c + 1;
  for (int i = 0; i < 64; i++) {
    real mid = (lo + hi) / 2;
    if (mid * mid * (mid - c) - 1 > 0) hi = mid; else lo = mid;
  }
  real l = (lo + hi) / 2;
  for (int i = 0; i < 3; i++) l -= (l * l * (l - c) - 1) / (l * (3 * l - 2 * c));
  return l;
}

/* y = (x, z, Tx, Tz, l1): x' = λTx/p, z' = λTz/p, Tx' = −x, Tz' = 0, l1' = λ */
static void ref_f(real gamma, const real *y, real *d)
{
  real p = sqrtl(y[2] * y[2] + y[3] * y[3]), l = ref_stretch(gamma, p);
  d[0] = l * y[2] / p;
  d[1] = l * y[3] / p;
  d[2] = -y[0];
  d[3] = 0;
  d[4] = l;
}

static void ref_rk4(const balloon_model *m, const balloon_shot *shot, long N, real *y)
{
  y[0] = 0;
  y[1] = m->h;
  y[2] = shot->pe * sinl(shot->alpha);
  y[3] = -shot->pe * cosl(shot->alpha);
  y[4] = 0;
  real h = (real)shot->l0 / N, k[4][5], t[5];
  for (long i = 0; i < N; i++) {
    ref_f(m->gamma, y, k[0]);
    for (int j = 0; j < 5; j++) t[j] = y[j] + h / 2 * k[0][j];
    ref_f(m->gamma, t, k[1]);
    for (int j = 0; j < 5; j++) t[j] = y[j] + h / 2 * k[1][j];
    ref_f(m->gamma, t, k[2]);
    for (int j = 0; j < 5; j++) t[j] = y[j] + h * k[2][j];
    ref_f(m->gamma, t, k[3]);
    for (int j = 0; j < 5; j++) y[j] += h / 6 * (k[0][j] + 2 * k[1][j] + 2 * k[2][j] + k[3][j]);
  }
}

/* the end (x, z) of a shot and its deformed length l1, to ~1e-17 */
static void reference_end_l1(const balloon_model *m, const balloon_shot *shot, double *x, double *z, double *l1)
{
  enum { N = 40000 };
  real a[5], b[5];
  ref_rk4(m, shot, N, a);
  ref_rk4(m, shot, 2 * N, b);
  *x = (double)(b[0] + (b[0] - a[0]) / 15);
  *z = (double)(b[1] + (b[1] - a[1]) / 15);
  if (l1) *l1 = (double)(b[4] + (b[4] - a[4]) / 15);
}

static void reference_end(const balloon_model *m, const balloon_shot *shot, double *x, double *z)
{
  reference_end_l1(m, shot, x, z, NULL);
}

static balloon_model virgin(void)
{
  balloon_model m;
  balloon_model_default(&m);   /* γ = 33, h = 10, planar, Λ = λ_e */
  return m;
}

/* two balloons of the virgin single-loop branch: the largest of the
 * benchmark (l0 = 10.3: p from 108 at the eyelet to 10 at r_max = 32.7)
 * and the smallest (l0 = 5.9, nearly straight) */
static const balloon_shot big = {108.190065032424, 1.4760945787191728, 0.0, 10.3};
static const balloon_shot small = {15.270313543949044, 0.21412385898762784, 0.0, 5.9};

static double end_error(balloon_shooter *sh, const balloon_shot *shot, double x, double z, long *steps)
{
  balloon_shot_result res;
  assert_ok(balloon_shoot(sh, shot, 0, &res));
  assert_true(res.s_end == shot->l0);        /* landed on l0 exactly */
  if (steps) *steps = res.steps;
  return fmax(fabs(res.r[0] - x), fabs(res.r[2] - z));
}

/* Against the reference, the clock's end error stays within 30 rtol of
 * the balloon's size over five decades of rtol.  On the large balloon it
 * lands closer than a shot in s, in fewer steps: by a factor that varies
 * from 1 to 30 with rtol (CVODE's step sequence changes with the last digit
 * of rtol), so the check is on the geometric mean of the five ratios and
 * the total of the steps. */
static void planar_against_reference(void **state)
{
  (void)state;
  balloon_model m = virgin();
  balloon_shooter *sh = balloon_shooter_create(&m, BALLOON_SENS_VARIATIONAL);
  const balloon_shot *shots[] = {&big, &small};
  const double r_max[] = {32.72, 1.093};
  const double rtols[] = {1e-10, 1e-11, 1e-12, 1e-13, 1e-14};
  for (int k = 0; k < 2; k++) {
    double x, z, log_ratio = 0.0;
    long steps[2] = {0, 0};
    reference_end(&m, shots[k], &x, &z);
    for (int i = 0; i < 5; i++) {
      double e[2];
      balloon_shooter_set_tolerances(sh, rtols[i], rtols[i] / 100);
      for (int c = 0; c < 2; c++) {
        long n;
        balloon_shooter_set_clock(sh, c ? BALLOON_CLOCK_TENSION : BALLOON_CLOCK_ARCLENGTH);
        e[c] = end_error(sh, shots[k], x, z, &n);
        steps[c] += n;
      }
      if (!(e[1] <= 30 * rtols[i] * (1 + r_max[k])))
        fail_msg("l0 %g rtol %g: clocked end error %.3g", shots[k]->l0, rtols[i], e[1]);
      log_ratio += log(e[0] / e[1]) / 5;
    }
    print_message("# l0 %g: the clock lands %.3g times closer (geometric mean), %ld steps against %ld\n",
                  shots[k]->l0, exp(log_ratio), steps[1], steps[0]);
    if (k == 0 && (!(exp(log_ratio) > 2.0) || !(steps[1] < steps[0])))
      fail_msg("l0 10.3: the clock lands %.3g times closer (geometric mean) in %ld steps, s in %ld",
               exp(log_ratio), steps[1], steps[0]);
  }
  balloon_shooter_free(sh);
}

/* The landing on s = l0: in τ the equations do not depend on l0, so shots
 * to l0 and l0 + δ take the same steps and differ only in where they stop;
 * their ends must differ by δ r'(l0) to round-off, where stopping at the
 * root of s − l0 alone would leave CVODE's root tolerance (~1e-13) in it */
static void landing_is_exact(void **state)
{
  (void)state;
  balloon_model m = virgin();
  balloon_shooter *sh = balloon_shooter_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_shooter_set_tolerances(sh, 1e-12, 1e-14);
  balloon_shooter_set_clock(sh, BALLOON_CLOCK_TENSION);
  const double delta = 1e-9;
  balloon_shot longer = big;
  longer.l0 += delta;
  balloon_shot_result a, b;
  assert_ok(balloon_shoot(sh, &big, 0, &a));
  assert_ok(balloon_shoot(sh, &longer, 0, &b));
  assert_int_equal(a.steps, b.steps);
  for (int j = 0; j < 3; j += 2) {
    const double d = b.r[j] - a.r[j], expect = delta * 0.5 * (a.slope[j] + b.slope[j]);
    assert_close(d, expect, 1e-5 * fabs(expect) + 1e-15);
  }
  balloon_shooter_free(sh);
}

typedef struct {
  int n;
  balloon_sample s[64];
} samples;

static int collect(void *ctx, const balloon_sample *smp)
{
  samples *a = ctx;
  if (a->n < 64) a->s[a->n++] = *smp;
  return 0;
}

/* A sampled shot gives the same samples in either variable: the grid at
 * s = l0 i/(n − 1) exactly, the extremum of ρ and the deformed length */
static void sampled_shot(void **state)
{
  (void)state;
  balloon_model m = virgin();
  balloon_shooter *sh = balloon_shooter_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_shooter_set_tolerances(sh, 1e-12, 1e-14);
  samples a[2] = {{0}, {0}};
  double l1[2];
  for (int c = 0; c < 2; c++) {
    balloon_shooter_set_clock(sh, c ? BALLOON_CLOCK_TENSION : BALLOON_CLOCK_ARCLENGTH);
    assert_ok(balloon_shoot_sampled(sh, &big, 11, collect, &a[c], &l1[c]));
  }
  assert_int_equal(a[0].n, a[1].n);
  int grid = 0, extrema = 0;
  for (int i = 0; i < a[0].n; i++) {
    const balloon_sample *p = &a[0].s[i], *q = &a[1].s[i];
    assert_int_equal(p->kind, q->kind);
    if (q->kind == BALLOON_SAMPLE_GRID) {
      assert_true(q->s == (grid == 10 ? big.l0 : big.l0 * grid / 10));
      grid++;
    } else {
      extrema++;
      assert_close(p->s, q->s, 1e-8);
    }
    for (int j = 0; j < 3; j++) assert_close(p->r[j], q->r[j], 1e-8);
    assert_rel(p->lambda, q->lambda, 1e-9, 1.0);
  }
  assert_int_equal(grid, 11);
  assert_int_equal(extrema, 1);               /* r_max, once */
  assert_rel(l1[0], l1[1], 1e-10, 0.0);
  /* l1, a state of the clocked shot (weighted as if tested alone), against
   * the reference over five decades of rtol */
  double x, z, l1_ref;
  reference_end_l1(&m, &big, &x, &z, &l1_ref);
  balloon_shooter_set_clock(sh, BALLOON_CLOCK_TENSION);
  const double rtols[] = {1e-10, 1e-11, 1e-12, 1e-13, 1e-14};
  for (int i = 0; i < 5; i++) {
    balloon_shooter_set_tolerances(sh, rtols[i], rtols[i] / 100);
    samples c = {0};
    double l1c;
    assert_ok(balloon_shoot_sampled(sh, &big, 2, collect, &c, &l1c));
    assert_rel(l1c, l1_ref, 30 * rtols[i], 0.0);
  }
  balloon_shooter_free(sh);
}

/* Landing on the ground, across the law's kink (Λ a number), and with drag
 * (six states and s), the clock and s agree */
static void ground_kink_drag(void **state)
{
  (void)state;
  balloon_model m = virgin();
  balloon_shooter *sh = balloon_shooter_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_shooter_set_tolerances(sh, 1e-12, 1e-14);
  balloon_shot longer = big;
  longer.l0 = 12.0;
  balloon_shot_result g[2];
  for (int c = 0; c < 2; c++) {
    balloon_shooter_set_clock(sh, c ? BALLOON_CLOCK_TENSION : BALLOON_CLOCK_ARCLENGTH);
    assert_ok(balloon_shoot_to_ground(sh, &longer, &g[c]));
  }
  /* z(10.3) = 5.2e-12 by the reference, with z' ≈ −0.93 there */
  assert_close(g[1].s_end, 10.3 + 5.6e-12, 1e-10);
  assert_close(g[0].s_end, g[1].s_end, 1e-9);
  balloon_shooter_free(sh);

  balloon_model ms[2] = {virgin(), virgin()};
  ms[0].b = 0.527;               /* kink at p_Λ = 19.25, crossed on the way */
  ms[0].lambda_mode = BALLOON_LAMBDA_FIXED;
  ms[0].Lambda = 2.0;
  ms[1] = ms[0];
  ms[1].dn = 1.0;                /* and with drag */
  const balloon_shot shots[2] = {{25.0, 0.5, 0.0, 7.0}, {12.0, 0.8, 0.2, 8.0}};
  for (int k = 0; k < 2; k++) {
    sh = balloon_shooter_create(&ms[k], BALLOON_SENS_VARIATIONAL);
    balloon_shooter_set_tolerances(sh, 1e-12, 1e-14);
    balloon_shot_result r[2];
    for (int c = 0; c < 2; c++) {
      balloon_shooter_set_clock(sh, c ? BALLOON_CLOCK_TENSION : BALLOON_CLOCK_ARCLENGTH);
      assert_ok(balloon_shoot(sh, &shots[k], 0, &r[c]));
    }
    assert_true(r[1].s_end == shots[k].l0);
    for (int j = 0; j < 3; j++) {
      assert_close(r[0].r[j], r[1].r[j], 1e-9);
      assert_close(r[0].T[j], r[1].T[j], 1e-9);
    }
    balloon_shooter_free(sh);
  }
}

/* The sensitivities in the clock, transformed at the end (∂y(l0)/∂q =
 * S − f σ), against those integrated in s and against central differences
 * of clocked shots: planar, and with drag across the kink at Λ */
static void sensitivities(void **state)
{
  (void)state;
  balloon_model ms[2] = {virgin(), virgin()};
  ms[1].b = 0.527;
  ms[1].lambda_mode = BALLOON_LAMBDA_FIXED;
  ms[1].Lambda = 2.0;
  ms[1].dn = 1.0;
  const balloon_shot shots[2] = {big, {25.0, 0.5, 0.2, 7.0}};
  const unsigned mask = BALLOON_SENS_BIT(BALLOON_PE) | BALLOON_SENS_BIT(BALLOON_ALPHA)
                      | BALLOON_SENS_BIT(BALLOON_GAMMA);
  for (int k = 0; k < 2; k++) {
    balloon_shooter *sh = balloon_shooter_create(&ms[k], BALLOON_SENS_VARIATIONAL);
    balloon_shooter_set_tolerances(sh, 1e-11, 1e-13);
    balloon_shot_result r[2];
    for (int c = 0; c < 2; c++) {
      balloon_shooter_set_clock(sh, c ? BALLOON_CLOCK_TENSION : BALLOON_CLOCK_ARCLENGTH);
      assert_ok(balloon_shoot(sh, &shots[k], mask, &r[c]));
    }
    const balloon_param qs[3] = {BALLOON_PE, BALLOON_ALPHA, BALLOON_GAMMA};
    for (int q = 0; q < 3; q++)
      for (int j = 0; j < 3; j++) {
        const double scale = 1.0 + fabs(r[0].dr[qs[q]][j]);
        assert_close(r[1].dr[qs[q]][j], r[0].dr[qs[q]][j], 1e-7 * scale);
      }
    /* central differences of clocked shots in p_e and α, at a tighter
     * tolerance and a step well above its noise (CVODE's steps change
     * with the shot, so the end's error is noise of ~1e-10 at rtol 1e-11) */
    balloon_shooter_set_tolerances(sh, 1e-13, 1e-15);
    for (int q = 0; q < 2; q++) {
      const double e = q == 0 ? 1e-4 * shots[k].pe : 1e-4;
      balloon_shot p = shots[k], m = shots[k];
      if (q == 0) { p.pe += e; m.pe -= e; } else { p.alpha += e; m.alpha -= e; }
      balloon_shot_result rp, rm;
      assert_ok(balloon_shoot(sh, &p, 0, &rp));
      assert_ok(balloon_shoot(sh, &m, 0, &rm));
      for (int j = 0; j < 3; j++) {
        const double fd = (rp.r[j] - rm.r[j]) / (2 * e);
        assert_close(r[1].dr[qs[q]][j], fd, 1e-5 * (1.0 + fabs(fd)));
      }
    }
    balloon_shooter_free(sh);
  }
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(planar_against_reference),
    cmocka_unit_test(landing_is_exact),
    cmocka_unit_test(sampled_shot),
    cmocka_unit_test(ground_kink_drag),
    cmocka_unit_test(sensitivities),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
