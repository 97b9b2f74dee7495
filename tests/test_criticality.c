/* test_criticality.c — whether a Hopf point is gentle or violent
 * (criticality.h): the normal form's cubic coefficient exact on a planar
 * system (Guckenheimer and Holmes' formula), the first Lyapunov
 * coefficient of the motion model converging at second order in 1/N, and
 * validated by simulation: past a supercritical point the balloon settles
 * on the oscillation whose squared size the coefficient predicts, and at
 * the model's own Hopf point (Re σ = 0) a disturbance along the mode
 * shrinks (supercritical) or grows (subcritical) at the rate ż = c1 z|z|²
 * gives; where the law has a kink nothing is computed, and why is said. */
#include "check.h"

#include <complex.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/criticality.h"
#include "balloon/motion.h"
#include "balloon/solve.h"
#include "balloon/status.h"
#include "hopf_form.h"

static const double pi = 3.14159265358979323846;

/* ---- the generic normal form on a planar system ---------------------------------- */

/* ẋ = μ x − ω y + f(x, y), ẏ = ω x + μ y + g(x, y), with
 * f = x² − xy + 2y² + x³/2 − xy² + 0.3 (sin x − x),
 * g = x²/2 + 3xy − y² + x²y − 2y³ + 0.2 (e^y − 1 − y − y²/2) */
typedef struct { double mu, omega; } planar;

static int planar_jacobian(void *ctx, const double *u, double *ab, int ldab, int off)
{
  const planar *p = ctx;
  const double x = u[0], y = u[1];
  const double J[2][2] = {
    {p->mu + 2 * x - y + 1.5 * x * x - y * y + 0.3 * (cos(x) - 1), -p->omega - x + 4 * y - 2 * x * y},
    {p->omega + x + 3 * y + 2 * x * y, p->mu + 3 * x - 2 * y + x * x - 6 * y * y + 0.2 * (exp(y) - 1 - y)}};
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) ab[off + i - j + j * ldab] = J[i][j];
  return 0;
}

/* the size of Re(d e^{iθ}) over a period: the largest Euclidean norm */
static double planar_size(void *ctx, const double complex *d)
{
  (void)ctx;
  const double nn = creal(d[0] * conj(d[0]) + d[1] * conj(d[1]));
  return sqrt(0.5 * (nn + cabs(d[0] * d[0] + d[1] * d[1])));
}

static void planar_normal_form(void **state)
{
  (void)state;
  for (int k = 0; k < 2; k++) {
    planar p = {0.0, k == 0 ? 1.0 : 2.5};
    const double w = p.omega;
    /* a = (f_xxx + f_xyy + g_xxy + g_yyy)/16
     *   + (f_xy (f_xx + f_yy) − g_xy (g_xx + g_yy) − f_xx g_xx + f_yy g_yy)/(16 ω) */
    const double fxx = 2, fxy = -1, fyy = 4, fxxx = 3 - 0.3, fxyy = -2;
    const double gxx = 1, gxy = 3, gyy = -2, gxxy = 2, gyyy = -12 + 0.2;
    const double a = (fxxx + fxyy + gxxy + gyyy) / 16.0 +
                     (fxy * (fxx + fyy) - gxy * (gxx + gyy) - fxx * gxx + fyy * gyy) / (16.0 * w);
    hopf_system sys = {.n = 2, .kl = 1, .ku = 1, .jacobian = planar_jacobian, .size = planar_size, .ctx = &p};
    hopf_form h;
    const double origin[2] = {0.0, 0.0};
    assert_int_equal(hopf_form_at(&sys, origin, 0.01 + 0.97 * w * I, &h), HOPF_OK);
    print_message("# planar, omega %g: c1 %.15f %+.15fi (error %.1e) against Guckenheimer-Holmes a = %.15f\n", w,
                  creal(h.c1), cimag(h.c1), h.c1_error, a);
    assert_close(creal(h.sigma), 0.0, 1e-13);
    assert_close(cimag(h.sigma), w, 1e-13);
    assert_close(creal(h.c1), a, fmax(h.c1_error, 1e-12));   /* the estimate holds */
    assert_true(h.c1_error < 1e-8);
    hopf_form_free(&h);
  }
}

/* ---- the motion model ---------------------------------------------------------- */

/* Fig. 3's drag setting: d_n = 1, Λ = 2 fixed, γ = 33, softening b */
static balloon_model drag_model(double b)
{
  balloon_model m;
  balloon_model_default(&m);
  m.dn = 1.0;
  m.b = b;
  m.lambda_mode = BALLOON_LAMBDA_FIXED;
  m.Lambda = 2.0;
  return m;
}

/* Hopf points that `trace --stability` locates on its curves (Δ0 from
 * −0.8 to 0.45): b = 0, Δ0 = −0.0843259 (0 → 2 growing, supercritical),
 * and b = 0.527, Δ0 = 0.2098684 (2 → 0, subcritical) */
static const balloon_shot super_shot = {4.38841204389196, 0.44923704515114854, -3.1825361375148966,
                                        9.222319630927776};
static const double super_omega = 0.3347093590887147;
static const balloon_shot sub_shot = {2.727882875833049, 0.9964722854381396, -7.191158481280301, 12.656119245749455};
static const double sub_omega = 0.651201108975403;

/* the motion model of N elements at the balloon shot, its length moved by dl0 */
static balloon_motion *motion_at(const balloon_model *m, balloon_shot shot, double dl0, int N, double rtol)
{
  shot.l0 += dl0;
  balloon_motion_opts o = balloon_motion_defaults();
  o.elements = N;
  o.rtol = rtol;
  int st;
  balloon_motion *mo = balloon_motion_create(m, &shot, &o, &st);
  assert_non_null(mo);
  return mo;
}

static double model_re(const balloon_model *m, const balloon_shot *shot, double dl0, int N, double omega)
{
  balloon_motion *mo = motion_at(m, *shot, dl0, N, 1e-6);
  balloon_motion_hopf h;
  assert_ok(balloon_motion_hopf_at(mo, 0.0, omega, NULL, &h));
  balloon_motion_free(mo);
  return h.re;
}

static void converges_in_N(void **state)
{
  (void)state;
  const balloon_model m = drag_model(0.0);
  double l1[5], re[5];
  for (int k = 0; k < 5; k++) {
    balloon_motion *mo = motion_at(&m, super_shot, 0.0, 40 << k, 1e-6);
    balloon_motion_hopf h;
    assert_ok(balloon_motion_hopf_at(mo, 0.0, super_omega, NULL, &h));
    assert_null(h.why);
    assert_true(h.residual < 1e-14);
    l1[k] = h.lyapunov;
    re[k] = h.re;
    balloon_motion_free(mo);
  }
  const double best = l1[4] + (l1[4] - l1[3]) / 3.0;
  print_message("# l1 at N = 40..640: %.6f %.6f %.6f %.6f %.6f (extrapolated %.6f); Re sigma %.2e .. %.2e\n", l1[0],
                l1[1], l1[2], l1[3], l1[4], best, re[0], re[4]);
  for (int k = 1; k < 4; k++) {
    const double ratio = (l1[k] - l1[k - 1]) / (l1[k + 1] - l1[k]);
    assert_true(ratio > 2.8 && ratio < 5.0);   /* second order: 4 */
    assert_rel(re[k - 1] / re[k], 4.0, 0.05, 0.0);   /* the model's Hopf point O(1/N²) from the steady one */
  }
  balloon_criticality c;
  assert_ok(balloon_criticality_at(&m, &super_shot, 0.0, super_omega, NULL, &c));
  print_message("# balloon_criticality_at: %s, l1 %.6f +- %.1e at N = %d\n", balloon_criticality_name(c.kind),
                c.lyapunov, c.error, c.elements);
  assert_int_equal(c.kind, BALLOON_SUPERCRITICAL);
  assert_close(c.lyapunov, best, c.error);
  assert_true(c.error <= 1e-2 * fabs(c.lyapunov));
  const balloon_model sub = drag_model(0.527);
  assert_ok(balloon_criticality_at(&sub, &sub_shot, 0.0, sub_omega, NULL, &c));
  assert_int_equal(c.kind, BALLOON_SUBCRITICAL);
}

/* the largest node displacement from the start over one period (T/64 apart) */
static double period_size(balloon_motion *mo, double *t, double T)
{
  double big = 0.0;
  for (int k = 1; k <= 64; k++) {
    *t += T / 64;
    assert_ok(balloon_motion_advance(mo, *t));
    balloon_motion_info in;
    balloon_motion_info_of(mo, &in);
    big = fmax(big, in.distance);
  }
  return big;
}

/* add 2 Re(z q) (positions and velocities) to the state */
static void disturb_along(balloon_motion *mo, const double *mode, double z)
{
  const int n = balloon_motion_states(mo), nodes = balloon_motion_nodes(mo);
  double *dr = calloc(3 * (size_t)nodes, sizeof(double)), *dv = calloc(3 * (size_t)nodes, sizeof(double));
  for (int i = 1; i < nodes - 1; i++)
    for (int a = 0; a < 3; a++) {
      dr[3 * i + a] = 2.0 * z * mode[6 * (i - 1) + a];
      dv[3 * i + a] = 2.0 * z * mode[6 * (i - 1) + 3 + a];
    }
  (void)n;
  assert_ok(balloon_motion_disturb(mo, dr, dv));
  free(dr);
  free(dv);
}

/* Past the supercritical point (the N = 40 model is past its own Hopf
 * point at the steady one's balloon already), started at 0.93 times the
 * predicted size, the balloon settles on A² = −Re σ / Re c1, to O(A²)
 * relative */
static void supercritical_settles(void **state)
{
  (void)state;
  const balloon_model m = drag_model(0.0);
  const double dl0[2] = {-0.001, 0.0};
  double A2[2], pred[2], re[2], c1[2];
  for (int k = 0; k < 2; k++) {
    balloon_motion *mo = motion_at(&m, super_shot, dl0[k], 40, 1e-6);
    const int n = balloon_motion_states(mo);
    double *mode = malloc(sizeof(double) * 4 * (size_t)n);
    balloon_motion_hopf h;
    assert_ok(balloon_motion_hopf_at(mo, 0.0, super_omega, mode, &h));
    assert_true(h.re > 0.0 && h.c1_re < 0.0);
    re[k] = h.re;
    c1[k] = h.c1_re;
    pred[k] = -h.re / h.c1_re;
    disturb_along(mo, mode, 0.93 * sqrt(pred[k]));
    const double T = 2.0 * pi / h.im;
    double t = 0.0, A = 0.0;
    for (int p = 0; p < 250; p++) A = period_size(mo, &t, T);
    A2[k] = A * A;
    print_message("# dl0 %+.3f: Re sigma %.4e, Re c1 %.5f: settled A^2 %.5e against %.5e (%.2f%%)\n", dl0[k], h.re,
                  h.c1_re, A2[k], pred[k], 100.0 * (A2[k] / pred[k] - 1.0));
    assert_rel(A2[k], pred[k], 0.03, 0.0);
    free(mode);
    balloon_motion_free(mo);
  }
  /* the squared size grows linearly with the distance past the point, at the rate 1/|c1| */
  const double slope = (A2[1] - A2[0]) / (re[1] - re[0]), want = -2.0 / (c1[0] + c1[1]);
  print_message("# dA^2/dRe sigma %.3f against -1/Re c1 %.3f\n", slope, want);
  assert_rel(slope, want, 0.05, 0.0);
}

/* the mode's amplitude |pᴴ (y − y0)|, averaged over one period */
static double period_amplitude(balloon_motion *mo, const double *y0, const double *mode, double *t, double T)
{
  const int n = balloon_motion_states(mo);
  double sum = 0.0;
  for (int k = 1; k <= 32; k++) {
    *t += T / 32;
    assert_ok(balloon_motion_advance(mo, *t));
    const double *y = balloon_motion_state(mo);
    double complex z = 0.0;
    for (int i = 0; i < n; i++) z += (mode[2 * n + i] - I * mode[3 * n + i]) * (y[i] - y0[i]);
    sum += cabs(z);
  }
  return sum / 32;
}

/* At the model's own Hopf point (Re σ = 0, found by a secant in the
 * length), started along the mode at |z0|: 1/|z|² = 1/|z0|² − 2 Re c1 t,
 * so the mode shrinks past a supercritical point and grows past a
 * subcritical one (where the balloon leaves) */
static void cubic_rate(const balloon_model *m, const balloon_shot *shot, double omega, double z0, int periods,
                       const char *what)
{
  const int N = 40;
  double x0 = 0.0, x1 = 1e-3, f0 = model_re(m, shot, x0, N, omega), f1 = model_re(m, shot, x1, N, omega);
  for (int it = 0; it < 10 && fabs(f1) > 1e-13; it++) {
    const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = model_re(m, shot, x1, N, omega);
  }
  assert_true(fabs(f1) < 1e-11);
  balloon_motion *mo = motion_at(m, *shot, x1, N, 1e-9);
  const int n = balloon_motion_states(mo);
  double *mode = malloc(sizeof(double) * 4 * (size_t)n), *y0 = malloc(sizeof(double) * (size_t)n);
  memcpy(y0, balloon_motion_state(mo), sizeof(double) * (size_t)n);
  balloon_motion_hopf h;
  assert_ok(balloon_motion_hopf_at(mo, 0.0, omega, mode, &h));
  disturb_along(mo, mode, z0);
  const double T = 2.0 * pi / h.im;
  double t = 0.0;
  const double first = period_amplitude(mo, y0, mode, &t, T), t_first = 0.5 * T;
  for (int p = 1; p < periods - 1; p++) period_amplitude(mo, y0, mode, &t, T);
  const double last = period_amplitude(mo, y0, mode, &t, T), t_last = t - 0.5 * T;
  const double want = 1.0 / sqrt(1.0 / (first * first) - 2.0 * h.c1_re * (t_last - t_first));
  print_message("# %s: Re sigma %.1e, Re c1 %.4e: |z| %.6f -> %.6f over t = %.0f, against %.6f from c1\n", what, h.re,
                h.c1_re, first, last, t_last - t_first, want);
  assert_true((last - first) * h.c1_re > 0.0);
  assert_close(last - first, want - first, 0.1 * fabs(want - first));
  free(mode);
  free(y0);
  balloon_motion_free(mo);
}

static void cubic_rate_supercritical(void **state)
{
  (void)state;
  const balloon_model m = drag_model(0.0);
  cubic_rate(&m, &super_shot, super_omega, 0.1, 40, "supercritical (b = 0)");
}

static void cubic_rate_subcritical(void **state)
{
  (void)state;
  const balloon_model m = drag_model(0.527);
  cubic_rate(&m, &sub_shot, sub_omega, 0.05, 100, "subcritical (b = 0.527)");
}

/* Softened with Λ = λ_e the first element sits at the law's kink: no
 * coefficient, and the reason */
static void nonsmooth(void **state)
{
  (void)state;
  balloon_model m;
  balloon_model_default(&m);
  m.dn = 1.0;
  m.b = 0.527;
  m.lambda_mode = BALLOON_LAMBDA_EYELET;
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);
  balloon_solution sol;
  assert_ok(balloon_solve_l0(s, balloon_l0_of_delta0(&m, -0.5), &sol));
  balloon_solver_free(s);
  balloon_criticality c;
  assert_ok(balloon_criticality_at(&m, &sol.shot, 0.0, 0.3, NULL, &c));
  assert_int_equal(c.kind, BALLOON_CRITICALITY_NONSMOOTH);
  assert_non_null(c.why);
  assert_non_null(strstr(c.why, "kink"));
  print_message("# Lambda = lambda_e: %s (%s)\n", balloon_criticality_name(c.kind), c.why);
  balloon_criticality_opts o = balloon_criticality_defaults();
  o.elements = 4;
  assert_int_equal(balloon_criticality_at(&m, &sol.shot, 0.0, 0.3, &o, &c), BALLOON_EINVAL);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(planar_normal_form),
    cmocka_unit_test(converges_in_N),
    cmocka_unit_test(supercritical_settles),
    cmocka_unit_test(cubic_rate_supercritical),
    cmocka_unit_test(cubic_rate_subcritical),
    cmocka_unit_test(nonsmooth),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
