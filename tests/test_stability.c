/* test_stability.c — the spectrum of a steady drag-free balloon against
 * exact answers (docs/model.md, "Motion"):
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
#include "mode_tracks.h"

static const double pi = 3.14159265358979323846;

/* the default model (γ = 33, h = 10) with drag d_n, softening b, a fixed
 * Λ (or, for Λ ≤ 0, Λ = λ_e) and the eyelet radius given, at rtol 1e-12 */
static balloon_solver *solver_of(double dn, double b, double Lambda, double eyelet_radius)
{
  balloon_model m;
  balloon_model_default(&m);
  m.dn = dn;
  m.b = b;
  if (Lambda > 0.0) {
    m.lambda_mode = BALLOON_LAMBDA_FIXED;
    m.Lambda = Lambda;
  }
  m.eyelet_radius = eyelet_radius;
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solver_set_tolerances(s, 1e-12, 1e-14, 0.0);
  return s;
}

/* drag-free and virgin, Λ = λ_e */
static balloon_solver *solver(double eyelet_radius) { return solver_of(0.0, 0.0, 0.0, eyelet_radius); }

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
  balloon_curve *c = balloon_curve_create(s, BALLOON_NONE, BALLOON_FIX_L0, 0.0, NULL, NULL);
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

/* σ = 0 at the folds in Δ0, not at those in p_e (docs/model.md, "Motion"):
 * planar, the two-loop family's folds (balloon trace --param pe --from 7
 * --to 3 --delta0-guess 0.238), where σ² is linear in the distance from
 * the fold, so |σ| is about the square root of the fold's location error
 * (~1e-12); with drag (d_n = 1, Λ = 2: balloon trace --dn 1 --Lambda 2
 * --param delta0 --from -0.8 --to 0.45), damped, σ itself is linear */
static void zero_eigenvalue_at_folds_in_delta0(void **state)
{
  (void)state;
  const struct {
    const char *name;
    double dn, Lambda;
    balloon_shot near_delta0_fold, near_pe_fold;
    double at_delta0_max;
  } cases[] = {
    {"planar", 0.0, 0.0, {6.676153639198594, -0.5347312602275147, 0.0, 8.863946264801944},
     {3.9667560236558606, -0.5858593993888302, 0.0, 9.713809109460882}, 1e-5},
    {"drag", 1.0, 2.0, {9.43641833645191, 0.7097548199612174, -2.529773226940833, 8.885429129549218},
     {11.535458034540559, 0.5265553228824318, -0.5097633424054723, 7.400030007478072}, 1e-8},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    balloon_solver *s = solver_of(cases[c].dn, 0.0, cases[c].Lambda, 1.0);
    double v1, v2;
    const double at_delta0 = smallest_at_fold(s, cases[c].near_delta0_fold, 0, &v1);
    const double at_pe = smallest_at_fold(s, cases[c].near_pe_fold, 1, &v2);
    print_message("# %s: smallest |sigma| %.2e at the fold in delta0 (l0 = %.10f), %.2e at the fold in p_e (%.10f)\n",
                  cases[c].name, at_delta0, v1, at_pe, v2);
    assert_true(at_delta0 < cases[c].at_delta0_max);
    assert_true(at_pe > 1e-2);
    balloon_solver_free(s);
  }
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

/* the two methods on drag and softened balloons: drag (virgin and b =
 * 0.527, Λ = 2), softened Λ = λ_e (the published p_e = 15 one), and the
 * drag curve's branch between its first two folds in Δ0, where a real
 * eigenvalue has crossed zero: every growing mode confirmed */
static void two_methods_agree_drag_and_softened(void **state)
{
  (void)state;
  /* N = 64 brings the drag balloons' errors to 1e-12 (N = 32: 1e-9 to
   * 1e-8); softened with Λ = λ_e the axial stiffness p' grows like s⁻² at
   * the fixed eyelet, and round-off grows with the points (best near 32) */
  /* the fifth passes within 0.12 of the axis (its ρ minimum): its
   * collocation is split there into two subdomains */
  const struct { double dn, b, Lambda, pe, delta0; int unstable, points; double tol; } cases[] = {
    {1.0, 0.0, 2.0, 11.0, -0.6, 0, 64, 1e-10},
    {1.0, 0.527, 2.0, 9.0, -0.5, 0, 64, 1e-10},
    {0.0, 0.527, 0.0, 15.0, -0.689, 0, 32, 1e-10},
    {1.0, 0.0, 2.0, 9.0, -0.5, 1, 64, 1e-10},   /* Δ0 = −0.1259, between the folds at −0.1254 and −0.1313 */
    {1.0, 0.0, 2.0, 5.47069, -0.1, 0, 128, 1e-10},   /* (N = 64: 4.6e-9) */
    /* a fixed Λ = 1.7 crossed inside the string (λ from 1.707 to 1.684):
     * split at the crossing, where the compliance jumps (unsplit: 1e-3);
     * the softened side's stiffness grows without bound at the crossing,
     * so round-off grows with N: 32 is best, the higher of the lowest
     * eight modes at 3.4e-10 */
    {0.0, 0.527, 1.7, 15.0, -0.68, 0, 32, 1e-9},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    balloon_solver *s = solver_of(cases[c].dn, cases[c].b, cases[c].Lambda, 1.0);
    balloon_solution sol;
    assert_ok(balloon_solve_pe_nearest(s, cases[c].pe, 1, cases[c].delta0, &sol));
    balloon_mode md[8];
    balloon_spectrum_info in;
    balloon_stability_opts o = balloon_stability_defaults();
    o.points = cases[c].points;
    assert_ok(balloon_spectrum(s, &sol.shot, &o, md, 8, &in));
    double worst = 0.0, err = 0.0;
    for (int k = 0; k < 8; k++) {
      double re = md[k].re, im = md[k].im;
      assert_ok(balloon_spectrum_shoot(s, &sol.shot, &re, &im, NULL));
      worst = fmax(worst, hypot(re - md[k].re, im - md[k].im));
      err = fmax(err, md[k].error);
      if (md[k].growing) assert_true(re > 1e-3);   /* the growth confirmed */
    }
    char lam[32];
    if (cases[c].Lambda > 0) snprintf(lam, sizeof lam, "Lambda = %g", cases[c].Lambda);
    else snprintf(lam, sizeof lam, "Lambda = lambda_e");
    print_message("# d_n = %g, b = %g, %s: Delta0 %.4f, %d unstable, lowest sigma %.6f%+.6fi, methods within %.1e, "
                  "resolution %.1e\n", cases[c].dn, cases[c].b, lam,
                  balloon_delta0_of_l0(balloon_solver_model(s), sol.shot.l0), in.unstable, md[0].re, md[0].im, worst, err);
    assert_true(worst < cases[c].tol);
    assert_true(err < cases[c].tol);
    assert_int_equal(in.unstable, cases[c].unstable);
    balloon_solver_free(s);
  }
}

/* the leading modes by shift-invert Arnoldi are the whole spectrum's
 * lowest; the leading eigenvalues converge as the points grow */
static void leading_is_the_lowest_of_all(void **state)
{
  (void)state;
  balloon_solver *s = solver_of(1.0, 0.527, 2.0, 1.0);
  balloon_solution sol;
  assert_ok(balloon_solve_pe_nearest(s, 9.0, 1, -0.5, &sol));
  enum { K = 20 };
  balloon_mode lead[K], all[K];
  balloon_spectrum_info il, ia;
  balloon_stability_opts o = balloon_stability_defaults();
  assert_ok(balloon_spectrum(s, &sol.shot, &o, lead, K, &il));
  o.method = BALLOON_SPECTRUM_ALL;
  assert_ok(balloon_spectrum(s, &sol.shot, &o, all, K, &ia));
  double worst = 0.0;
  for (int k = 0; k < K; k++) worst = fmax(worst, nearest(all, K, lead[k].re, lead[k].im));
  print_message("# the lowest %d: Arnoldi and dgeev within %.1e\n", K, worst);
  assert_true(worst < 1e-10);
  /* self-convergence: the lowest 10 at N = 16, 24, 32, 48 against N = 64 */
  o.method = BALLOON_SPECTRUM_LEADING;
  o.points = 64;
  balloon_mode ref[K];
  assert_ok(balloon_spectrum(s, &sol.shot, &o, ref, K, NULL));
  const int Ns[4] = {16, 24, 32, 48};
  double last = INFINITY;
  for (int i = 0; i < 4; i++) {
    o.points = Ns[i];
    balloon_mode md[K];
    assert_ok(balloon_spectrum(s, &sol.shot, &o, md, K, NULL));
    double d = 0.0;
    for (int k = 0; k < 10; k++) d = fmax(d, nearest(ref, K, md[k].re, md[k].im));
    print_message("#   N = %d: lowest 10 within %.1e of N = 64\n", Ns[i], d);
    assert_true(d < last || d < 1e-12);
    last = d;
  }
  assert_true(last < 1e-10);
  balloon_solver_free(s);
}

/* A long looped drag balloon (the Fig. 3 curve's row at Δ0 = 0.359,
 * l0 = 15.6, passing 0.3 from the axis at s = 5.39 and 10.78): above 64
 * intervals the string is cut there and into subdomains of at most 36
 * (5 at N = 108), and the shift-invert solves by blocks
 * (stability_eigen.c).  Its lowest 20 are dgeev's on the
 * condensed operator; the errors fall as N grows, each estimate (from
 * 1.5 N) bounds the distance to N = 243; two threads give one thread's
 * numbers to the last bit. */
static void subdomains(void **state)
{
  (void)state;
  balloon_solver *s = solver_of(1.0, 0.0, 2.0, 1.0);
  balloon_solution sol;
  assert_ok(balloon_solve_pe_nearest(s, 3.74023, 1, 0.359, &sol));
  const double delta0 = balloon_delta0_of_l0(balloon_solver_model(s), sol.shot.l0);
  assert_true(fabs(delta0 - 0.359) < 1e-3);
  enum { K = 20, W = 12 };
  balloon_mode lead[K], all[K], ref[K + 4];
  balloon_stability_opts o = balloon_stability_defaults();
  o.points = 108;
  o.resolutions = 1;
  assert_ok(balloon_spectrum(s, &sol.shot, &o, lead, K, NULL));
  o.method = BALLOON_SPECTRUM_ALL;
  assert_ok(balloon_spectrum(s, &sol.shot, &o, all, K, NULL));
  double worst = 0.0;
  for (int k = 0; k < K; k++) worst = fmax(worst, nearest(all, K, lead[k].re, lead[k].im));
  print_message("# long drag balloon (l0 = %.2f), N = 108 in subdomains: block Arnoldi and dgeev within %.1e\n",
                sol.shot.l0, worst);
  assert_true(worst < 1e-11);
  /* convergence, and the estimates against N = 243 */
  o.method = BALLOON_SPECTRUM_LEADING;
  o.points = 243;
  assert_ok(balloon_spectrum(s, &sol.shot, &o, ref, K + 4, NULL));
  o.resolutions = 2;
  const int Ns[3] = {72, 108, 162};
  double last = INFINITY;
  for (int i = 0; i < 3; i++) {
    o.points = Ns[i];
    balloon_mode md[W];
    assert_ok(balloon_spectrum(s, &sol.shot, &o, md, W, NULL));
    double err = 0.0, est = 0.0, ratio = 0.0;
    for (int k = 0; k < W; k++) {
      const double e = nearest(ref, K + 4, md[k].re, md[k].im);
      err = fmax(err, e);
      est = fmax(est, md[k].error);
      ratio = fmax(ratio, e / (md[k].error + 1e-11));
    }
    print_message("#   N = %d: lowest %d within %.1e of N = 243, estimated %.1e (worst true/estimated %.2f)\n", Ns[i], W,
                  err, est, ratio);
    assert_true(err < last);
    assert_true(ratio < 2.0);
    last = err;
  }
  assert_true(last < 1e-7);
  /* one thread or two: the same numbers */
  balloon_mode one[W], two[W];
  balloon_spectrum_info i1, i2;
  o = balloon_stability_defaults();
  o.points = 72;
  o.tol = 1e-6;
  o.max_points = 108;
  o.threads = 1;
  assert_ok(balloon_spectrum(s, &sol.shot, &o, one, W, &i1));
  o.threads = 2;
  assert_ok(balloon_spectrum(s, &sol.shot, &o, two, W, &i2));
  assert_int_equal(i1.points, i2.points);
  for (int k = 0; k < W; k++) {
    assert_true(one[k].re == two[k].re && one[k].im == two[k].im);
    assert_true(one[k].error == two[k].error);
  }
  balloon_solver_free(s);
}

/* the straight string's first transverse mode is sin(π s/l0) in each
 * transverse component; shapes come with max |φ| = 1 */
static void straight_string_shape(void **state)
{
  (void)state;
  balloon_solver *s = solver(0.0);
  double g, dp;
  const double l0 = 8.0;
  const balloon_shot shot = straight(balloon_solver_model(s), l0, &g, &dp);
  balloon_stability_opts o = balloon_stability_defaults();
  o.shapes = 1;
  balloon_mode md[4];
  balloon_spectrum_info in;
  assert_ok(balloon_spectrum(s, &shot, &o, md, 4, &in));
  assert_non_null(md[0].shape);
  assert_int_equal(in.shape_points, o.points + 1);
  /* a circular mode: |φ| ∝ sin(π s/l0), φ_z = 0; the middle point (s = l0/2) gives the scale */
  const double *mid = md[0].shape + 7 * (in.shape_points / 2);
  const double scale = sqrt(mid[1] * mid[1] + mid[2] * mid[2] + mid[4] * mid[4] + mid[5] * mid[5]);
  double worst = 0.0, big = 0.0;
  for (int j = 0; j < in.shape_points; j++) {
    const double *row = md[0].shape + 7 * j;
    const double mod = sqrt(row[1] * row[1] + row[2] * row[2] + row[4] * row[4] + row[5] * row[5]);
    worst = fmax(worst, fabs(mod - scale * sin(pi * row[0] / l0)));
    worst = fmax(worst, fabs(row[3]) + fabs(row[6]));
    for (int a = 1; a < 7; a++) big = fmax(big, fabs(row[a]));
  }
  print_message("# straight string, first mode: |phi| against sin(pi s/l0) within %.1e, largest component %.3f\n", worst, big);
  assert_true(worst < 1e-10);
  assert_true(big <= 1.0 + 1e-12 && big > 0.5);
  balloon_modes_free(md, in.count);
  assert_null(md[0].shape);
  balloon_solver_free(s);
}

/* with drag, the on-axis straight string still has the drag-free modes:
 * n = 0 all along it, where |n| n's linearisation is 0 */
static void straight_string_with_drag(void **state)
{
  (void)state;
  balloon_solver *s = solver_of(1.0, 0.0, 0.0, 0.0);
  double g, dp;
  const double l0 = 8.0;
  const balloon_shot shot = straight(balloon_solver_model(s), l0, &g, &dp);
  balloon_mode md[24];
  balloon_spectrum_info in;
  assert_ok(balloon_spectrum(s, &shot, NULL, md, 24, &in));
  double worst = 0.0;
  for (int k = 1; k <= 3; k++) {
    const double c = k * pi * sqrt(g) / l0;
    worst = fmax(worst, nearest(md, in.count, 0.0, 1.0 + c));
    worst = fmax(worst, nearest(md, in.count, 0.0, c - 1.0));
  }
  print_message("# straight string with d_n = 1: the drag-free transverse modes k = 1..3 within %.1e\n", worst);
  assert_true(worst < 1e-10);
  balloon_solver_free(s);
}

static void refused(void **state)
{
  (void)state;
  balloon_solver *s = solver(1.0);
  balloon_mode md[4];
  const balloon_shot shot = {15.0, 0.5, 0.0, 6.0};
  balloon_stability_opts o = balloon_stability_defaults();
  o.points = 4;
  assert_int_equal(balloon_spectrum(s, &shot, &o, md, 4, NULL), BALLOON_EINVAL);
  o = balloon_stability_defaults();
  o.method = (balloon_spectrum_method)7;
  assert_int_equal(balloon_spectrum(s, &shot, &o, md, 4, NULL), BALLOON_EINVAL);
  assert_int_equal(balloon_spectrum(s, &shot, NULL, md, 0, NULL), BALLOON_EINVAL);
  balloon_solver_free(s);
}

/* a mode for the track tests: resolved (error 1e-9) unless given one */
static balloon_mode mode(double re, double im, double error)
{
  return (balloon_mode){.re = re, .im = im, .error = error, .kind = BALLOON_MODE_IN_PLANE};
}

/* Tracks: modes matched nearest first, one to one, a pair sharing its
 * track, a mode that moved past half way to its neighbour or entered the
 * set a new one; a point between rows names no new track. */
static void tracks_follow_modes(void **state)
{
  (void)state;
  balloon_mode a[5] = {mode(-0.1, 1.0, 1e-9), mode(-0.1, -1.0, 1e-9), mode(-0.2, 2.0, 1e-9), mode(-0.2, -2.0, 1e-9),
                       mode(0.05, 0.0, 1e-9)};
  int ida[5] = {0}, next = 1;
  spectrum A = {a, {.count = 5}, ida};
  tracks_match(NULL, &A, 0, &next);
  assert_int_equal(ida[0], ida[1]);   /* a pair, one track */
  assert_int_equal(ida[2], ida[3]);
  assert_true(ida[0] != ida[2] && ida[0] != ida[4] && ida[2] != ida[4] && next == 4);
  /* moved a little and reordered; the real one far off (past half its separation 1.02): a new track */
  balloon_mode b[5] = {mode(-0.19, 2.01, 1e-9), mode(-0.19, -2.01, 1e-9), mode(-0.09, -1.0, 1e-9),
                       mode(-0.09, 1.0, 1e-9), mode(0.05, 0.9, 1e-9)};
  int idb[5];
  spectrum B = {b, {.count = 5}, idb};
  tracks_match(&A, &B, 1, &next);
  assert_int_equal(idb[0], ida[2]);
  assert_int_equal(idb[1], ida[2]);
  assert_int_equal(idb[2], ida[0]);
  assert_int_equal(idb[3], ida[0]);
  assert_int_equal(idb[4], 4);         /* 0.05 → 0.05 + 0.9i: 0.9 > half of 1.02 (its distance to −0.1 + i) */
  /* a point between rows: an unmatched mode gets no track */
  int idm[5];
  spectrum M = {b, {.count = 5}, idm};
  tracks_match(&A, &M, 1, NULL);
  assert_int_equal(idm[4], 0);
  int m;
  balloon_mode_kind kind;
  tracks_of(&A, &B, -0.095, 1.0, &m, &kind);
  assert_int_equal(m, ida[0]);
}

/* A track's Re σ through three points by its quadratic: a vertex between
 * the last two across the axis, or within the errors of it, is seen;
 * one that stays clear of it, or lies outside the interval, is not. */
static void tracks_see_a_vertex_at_the_axis(void **state)
{
  (void)state;
  /* Re σ(x) = 0.01 (x − 0.5)² − c at x = −1, 0, 1 */
  const double x[3] = {-1.0, 0.0, 1.0};
  const double cs[4] = {0.002, -0.002, -1e-7, 1e-7};
  const int seen[4] = {1, 0, 1, 1};   /* crosses; stays clear; within the error 1e-6 of it, each side */
  for (int t = 0; t < 4; t++) {
    balloon_mode md[3][2];
    int id[3][2];
    spectrum P[3];
    for (int p = 0; p < 3; p++) {
      const double re = 0.01 * (x[p] - 0.5) * (x[p] - 0.5) - cs[t];
      md[p][0] = mode(re, 0.7, 1e-6);
      md[p][1] = mode(re, -0.7, 1e-6);
      id[p][0] = id[p][1] = 1;
      P[p] = (spectrum){md[p], {.count = 2}, id[p]};
    }
    assert_int_equal(tracks_tangent_within(&P[0], x[0], &P[1], x[1], &P[2], x[2], x[1], x[2]), seen[t]);
    assert_int_equal(tracks_tangent_within(&P[0], x[0], &P[1], x[1], &P[2], x[2], x[0], x[1]), 0);   /* not there */
  }
}

/* A change's modes: without drag both members of the colliding pair (a
 * Krein quartet just off the axis, its decaying member the one recorded)
 * and the ± pair at a fold; with drag the one nearest and its conjugate. */
static void tracks_know_a_changes_partners(void **state)
{
  (void)state;
  balloon_mode q[5] = {mode(1e-5, 0.6, 1e-9), mode(-1e-5, 0.6, 1e-9), mode(1e-5, -0.6, 1e-9), mode(-1e-5, -0.6, 1e-9),
                       mode(0.02, 1.3, 1e-9)};
  spectrum S = {q, {.count = 5}, NULL};
  const double complex z = -1e-5 + 0.6 * I;   /* the quartet's decaying member */
  for (int k = 0; k < 4; k++) assert_true(tracks_of_changes(&S, k, &z, 1, 2));
  assert_false(tracks_of_changes(&S, 4, &z, 1, 2));
  assert_false(tracks_of_changes(&S, 0, &z, 1, 1));   /* one member only: the growing partner left out */
  assert_true(tracks_of_changes(&S, 1, &z, 1, 1) && tracks_of_changes(&S, 3, &z, 1, 1));
  balloon_mode f[3] = {mode(3e-5, 0.0, 1e-9), mode(-3e-5, 0.0, 1e-9), mode(-0.01, 0.9, 1e-9)};
  spectrum F = {f, {.count = 3}, NULL};
  const double complex zero = 0.0;
  assert_true(tracks_of_changes(&F, 0, &zero, 1, 2) && tracks_of_changes(&F, 1, &zero, 1, 2));
  assert_false(tracks_of_changes(&F, 2, &zero, 1, 2));
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(straight_string_exact),
    cmocka_unit_test(bent_balloon_symmetric_and_converged),
    cmocka_unit_test(zero_eigenvalue_at_folds_in_delta0),
    cmocka_unit_test(two_methods_agree),
    cmocka_unit_test(two_methods_agree_drag_and_softened),
    cmocka_unit_test(leading_is_the_lowest_of_all),
    cmocka_unit_test(subdomains),
    cmocka_unit_test(straight_string_shape),
    cmocka_unit_test(straight_string_with_drag),
    cmocka_unit_test(refused),
    cmocka_unit_test(tracks_follow_modes),
    cmocka_unit_test(tracks_see_a_vertex_at_the_axis),
    cmocka_unit_test(tracks_know_a_changes_partners),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
