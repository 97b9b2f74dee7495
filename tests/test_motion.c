/* test_motion.c — the string in motion (motion.h): the exact sparse
 * Jacobian against central differences, KLU against a dense solve, the
 * discrete steady state converging to the shooting solution at second
 * order (virgin, drag, softened with Λ = λ_e), the discrete energy
 * conserved without drag (also softened with Λ = λ_e), small oscillations
 * at the frequency `balloon stability` computes, and with drag a stable
 * balloon returning to itself. */
#define _GNU_SOURCE
#include "check.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/motion.h"
#include "balloon/simulation.h"
#include "record.h"
#include "balloon/solve.h"
#include "balloon/stability.h"
#include "balloon/status.h"

static const double pi = 3.14159265358979323846;

/* the balloon of model m at p_e (> 0) nearest the Δ0 guess, or else of
 * length l0, solved at rtol */
static void solve_at(const balloon_model *m, double pe, double guess, double l0, double rtol, balloon_solution *sol)
{
  balloon_solver *s = balloon_solver_create(m, BALLOON_SENS_AUTO);
  assert_ok(balloon_solver_set_tolerances(s, rtol, 1e-2 * rtol, 0.0));
  if (pe > 0.0) assert_ok(balloon_solve_pe_nearest(s, pe, 1, guess, sol));
  else assert_ok(balloon_solve_l0(s, l0, sol));
  balloon_solver_free(s);
}

/* the published virgin left balloon (p_e = 15) (kind 0); with drag and a
 * fixed Λ (1); softened with Λ = λ_e, the published b = 0.527 ones: left,
 * p_e = 15 (2), and of the two-loop family, p_e = 7 (3) */
static void steady(balloon_model *m, balloon_solution *sol, int kind)
{
  balloon_model_default(m);
  if (kind == 1) {
    m->dn = 1.0;
    m->b = 0.527;
    m->lambda_mode = BALLOON_LAMBDA_FIXED;
    m->Lambda = 2.0;
  }
  if (kind >= 2) {
    m->b = 0.527;
    m->lambda_mode = BALLOON_LAMBDA_EYELET;
  }
  if (kind == 1) solve_at(m, 0.0, 0.0, balloon_l0_of_delta0(m, -0.5), 1e-11, sol);
  else if (kind == 3) solve_at(m, 7.0, 0.231, 0.0, 1e-11, sol);
  else solve_at(m, 15.0, kind == 2 ? -0.689 : -0.676, 0.0, 1e-11, sol);
}

/* the motion of the balloon shot with options base (NULL: the defaults),
 * N elements, rtol = atol */
static balloon_motion *motion_with(const balloon_model *m, const balloon_shot *shot, int N, double rtol,
                                   const balloon_motion_opts *base)
{
  balloon_motion_opts o = base ? *base : balloon_motion_defaults();
  o.elements = N;
  o.rtol = o.atol = rtol;
  int st;
  balloon_motion *mo = balloon_motion_create(m, shot, &o, &st);
  if (!mo) fail_msg("balloon_motion_create: %s", balloon_strerror(st));
  return mo;
}

static balloon_motion *motion(const balloon_model *m, const balloon_shot *shot, int N, double rtol,
                              balloon_motion_solver solver)
{
  balloon_motion_opts o = balloon_motion_defaults();
  o.solver = solver;
  return motion_with(m, shot, N, rtol, &o);
}

/* a smooth disturbance: out of the plane and in it, zero at the eyelets */
static void disturb(balloon_motion *mo, double A)
{
  const int n = balloon_motion_nodes(mo);
  double *dr = calloc(3 * (size_t)n, sizeof(double)), *dv = calloc(3 * (size_t)n, sizeof(double));
  for (int i = 0; i < n; i++) {
    const double u = (double)i / (n - 1);
    dr[3 * i + 1] = A * sin(pi * u);
    dr[3 * i + 0] = 0.3 * A * sin(2 * pi * u);
    dv[3 * i + 2] = 0.2 * A * sin(pi * u);
  }
  assert_ok(balloon_motion_disturb(mo, dr, dv));
  free(dr);
  free(dv);
}

/* ∂f/∂y against central differences at a disturbed state (velocities
 * non-zero), without drag and with drag and softening */
static void jacobian(void **state)
{
  (void)state;
  for (int drag = 0; drag < 2; drag++) {
    balloon_model m;
    balloon_solution sol;
    steady(&m, &sol, drag);
    balloon_motion *mo = motion(&m, &sol.shot, 12, 1e-6, BALLOON_MOTION_KLU);
    disturb(mo, 0.05);
    const int n = balloon_motion_states(mo);
    double *y = malloc(sizeof(double) * n), *J = malloc(sizeof(double) * n * n);
    double *fp = malloc(sizeof(double) * n), *fm = malloc(sizeof(double) * n);
    memcpy(y, balloon_motion_state(mo), sizeof(double) * n);
    assert_ok(balloon_motion_jacobian(mo, 0.0, y, J));
    double worst = 0.0;
    for (int c = 0; c < n; c++) {
      const double e = 1e-6 * (1.0 + fabs(y[c])), keep = y[c];
      y[c] = keep + e;
      assert_ok(balloon_motion_rhs(mo, 0.0, y, fp));
      y[c] = keep - e;
      assert_ok(balloon_motion_rhs(mo, 0.0, y, fm));
      y[c] = keep;
      for (int i = 0; i < n; i++) {
        const double fd = (fp[i] - fm[i]) / (2 * e);
        worst = fmax(worst, fabs(fd - J[(size_t)c * n + i]) / (1.0 + fabs(fd)));
      }
    }
    print_message("# %s: the Jacobian against central differences, worst %.1e\n", drag ? "drag" : "drag-free", worst);
    assert_true(worst < 1e-6);
    free(y);
    free(J);
    free(fp);
    free(fm);
    balloon_motion_free(mo);
  }
}

/* KLU and dense LU integrate the same equations: one turn agrees to the
 * tolerance */
static void klu_against_dense(void **state)
{
  (void)state;
  balloon_model m;
  balloon_solution sol;
  steady(&m, &sol, 1);
  double *r[2];
  for (int k = 0; k < 2; k++) {
    balloon_motion *mo = motion(&m, &sol.shot, 30, 1e-9, k ? BALLOON_MOTION_DENSE : BALLOON_MOTION_KLU);
    disturb(mo, 0.01);
    assert_ok(balloon_motion_advance(mo, 2 * pi));
    r[k] = malloc(sizeof(double) * 3 * balloon_motion_nodes(mo));
    balloon_motion_positions(mo, r[k]);
    balloon_motion_free(mo);
  }
  double d = 0.0;
  for (int i = 0; i < 3 * 31; i++) d = fmax(d, fabs(r[0][i] - r[1][i]));
  print_message("# KLU against dense after one turn: %.1e\n", d);
  assert_true(d < 1e-7);
  free(r[0]);
  free(r[1]);
}

typedef struct {
  double *r;
  int n;
} sampled;

static int take(void *ctx, const balloon_sample *smp)
{
  sampled *a = ctx;
  if (smp->kind != BALLOON_SAMPLE_GRID) return 0;
  memcpy(a->r + 3 * a->n++, smp->r, 3 * sizeof(double));
  return 0;
}

/* The discrete steady state against the shooting solution at the nodes:
 * second order in N (the errors fall 4 times as N doubles) */
static void steady_state_order(void **state)
{
  (void)state;
  static const char *const name[] = {"drag-free", "drag", "softened, Lambda = lambda_e"};
  for (int kind = 0; kind < 3; kind++) {
    balloon_model m;
    balloon_solution sol;
    steady(&m, &sol, kind);
    double last = 0.0;
    for (int N = 25; N <= 200; N *= 2) {
      balloon_motion *mo = motion(&m, &sol.shot, N, 1e-6, BALLOON_MOTION_KLU);
      double *r = malloc(sizeof(double) * 3 * (N + 1)), *s = malloc(sizeof(double) * (N + 1));
      sampled a = {malloc(sizeof(double) * 3 * (N + 1)), 0};
      balloon_motion_positions(mo, r);
      for (int i = 0; i <= N; i++) s[i] = sol.shot.l0 * i / N;
      s[N] = sol.shot.l0;
      balloon_shooter *sh = balloon_shooter_create(&m, BALLOON_SENS_VARIATIONAL);
      balloon_shooter_set_tolerances(sh, 1e-12, 1e-14);
      assert_ok(balloon_shoot_at(sh, &sol.shot, N + 1, s, take, &a));
      double err = 0.0;
      for (int i = 0; i < 3 * (N + 1); i++) err = fmax(err, fabs(r[i] - a.r[i]));
      print_message("# %s, N = %d: the discrete steady state %.2e from the shooting solution%s", name[kind], N, err,
                    last > 0.0 ? "" : "\n");
      if (last > 0.0) {
        const double order = log2(last / err);
        print_message(" (order %.2f)\n", order);
        assert_true(order > 1.8 && order < 2.2);
      }
      last = err;
      balloon_shooter_free(sh);
      free(a.r);
      free(r);
      free(s);
      balloon_motion_free(mo);
    }
  }
}

/* the largest relative change of the energy from now over turns turns,
 * looked at per_turn times a turn; the last info into *in */
static double energy_drift(balloon_motion *mo, int turns, int per_turn, balloon_motion_info *in)
{
  balloon_motion_info_of(mo, in);
  const double e0 = in->energy, t0 = in->t;
  double worst = 0.0;
  for (int k = 1; k <= turns * per_turn; k++) {
    assert_ok(balloon_motion_advance(mo, t0 + 2 * pi * k / per_turn));
    balloon_motion_info_of(mo, in);
    worst = fmax(worst, fabs(in->energy - e0) / fabs(e0));
  }
  return worst;
}

/* Without drag the discrete energy is an invariant: over 100 turns of a
 * disturbed balloon it moves by no more than the integration's error */
static void energy(void **state)
{
  (void)state;
  balloon_model m;
  balloon_solution sol;
  steady(&m, &sol, 0);
  balloon_motion *mo = motion(&m, &sol.shot, 60, 1e-8, BALLOON_MOTION_KLU);
  disturb(mo, 0.02);
  balloon_motion_info in;
  const double worst = energy_drift(mo, 100, 1, &in);
  print_message("# energy over 100 turns at rtol 1e-8: drift %.1e relative (%ld steps)\n", worst, in.steps);
  assert_true(worst < 1e-6);
  assert_true(in.distance > 1e-3);   /* it did move */
  balloon_motion_free(mo);
}

/* A small disturbance along the lowest mode oscillates at its frequency:
 * the zero crossings of the out-of-plane displacement at the string's
 * middle over six periods, against |Im σ| of `balloon stability`, to 1e-3
 * at N = 200 */
static void frequency(void **state)
{
  (void)state;
  balloon_model m;
  balloon_solution sol;
  steady(&m, &sol, 0);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);
  balloon_solver_set_tolerances(s, 1e-11, 1e-13, 0.0);
  balloon_motion *mo = motion(&m, &sol.shot, 200, 1e-9, BALLOON_MOTION_KLU);
  const int n = balloon_motion_nodes(mo), mid = n / 2;
  double *r0 = malloc(sizeof(double) * 3 * n), *dr = malloc(sizeof(double) * 3 * n);
  balloon_motion_positions(mo, r0);
  double re, im;
  /* the lowest mode; an amplitude that is small (its frequency shifts by
   * O(A²)) but well above the tolerance on the O(1) positions */
  assert_ok(balloon_motion_disturb_mode(mo, s, &sol.shot, 1e-3, 0, &re, &im));
  balloon_solver_free(s);
  const double omega = fabs(im);
  /* its largest component at the middle */
  balloon_motion_positions(mo, dr);
  int comp = 0;
  for (int c = 1; c < 3; c++)
    if (fabs(dr[3 * mid + c] - r0[3 * mid + c]) > fabs(dr[3 * mid + comp] - r0[3 * mid + comp])) comp = c;
  double *r = malloc(sizeof(double) * 3 * n), last = dr[3 * mid + comp] - r0[3 * mid + comp], t_last = 0.0;
  double first = NAN, latest = NAN;
  int crossings = 0;
  const double period = 2 * pi / omega, dt = period / 200;
  for (int k = 1; k <= 1300 && crossings < 13; k++) {
    assert_ok(balloon_motion_advance(mo, k * dt));
    balloon_motion_positions(mo, r);
    const double y = r[3 * mid + comp] - r0[3 * mid + comp];
    if ((y > 0.0) != (last > 0.0)) {
      const double tc = t_last + (k * dt - t_last) * last / (last - y);   /* linear interpolation */
      if (crossings == 0) first = tc;
      latest = tc;
      crossings++;
    }
    last = y;
    t_last = k * dt;
  }
  assert_true(crossings >= 13);
  const double measured = pi * (crossings - 1) / (latest - first);
  print_message("# the lowest mode: %.8f measured, %.8f from the spectrum (%.1e relative)\n", measured, omega,
                fabs(measured - omega) / omega);
  assert_true(fabs(measured - omega) < 1e-3 * omega);
  free(dr);
  free(r0);
  free(r);
  balloon_motion_free(mo);
}

/* An unstable balloon disturbed along its growing mode leaves along it at
 * its spectrum's growth rate: drag-free, the two-loop balloon just past
 * its fold in Δ0 (p_e = 7); with drag, the middle of the drag curve's S
 * (p_e = 8, Δ0 = −0.1292, between its folds).  The rate from the distance
 * between two times, and the displacement's shape at the end against the
 * start's (the mode's, as it grows): their cosine near 1 */
static void unstable_leaves(void **state)
{
  (void)state;
  for (int drag = 0; drag < 2; drag++) {
    balloon_model m;
    balloon_model_default(&m);
    if (drag) {
      m.dn = 1.0;
      m.lambda_mode = BALLOON_LAMBDA_FIXED;
      m.Lambda = 2.0;
    }
    balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);
    balloon_solver_set_tolerances(s, 1e-11, 1e-13, 0.0);
    balloon_solution sol;
    assert_ok(balloon_solve_pe_nearest(s, drag ? 8.0 : 7.0, 1, drag ? -0.128 : -0.2, &sol));
    const int N = 200;
    balloon_motion *mo = motion(&m, &sol.shot, N, drag ? 1e-10 : 1e-11, BALLOON_MOTION_KLU);
    double re, im;
    const double A = drag ? 1e-6 : 1e-5;
    double *r0 = malloc(sizeof(double) * 3 * (N + 1)), *r1 = malloc(sizeof(double) * 3 * (N + 1));
    double *rs = malloc(sizeof(double) * 3 * (N + 1));
    balloon_motion_positions(mo, rs);   /* the discrete steady state */
    assert_ok(balloon_motion_disturb_mode(mo, s, &sol.shot, A, -1, &re, &im));   /* the leading: it grows */
    balloon_solver_free(s);
    assert_true(re > 0.01 && fabs(im) < 1e-9);
    balloon_motion_positions(mo, r0);
    const double t0 = drag ? 40.0 : 20.0, t1 = drag ? 120.0 : 60.0;
    balloon_motion_info a, b;
    assert_ok(balloon_motion_advance(mo, t0));
    balloon_motion_info_of(mo, &a);
    assert_ok(balloon_motion_advance(mo, t1));
    balloon_motion_info_of(mo, &b);
    balloon_motion_positions(mo, r1);
    const double rate = log(b.distance / a.distance) / (t1 - t0);
    double dot = 0.0, n0 = 0.0, n1 = 0.0;
    for (int k = 0; k < 3 * (N + 1); k++) {
      const double d0 = r0[k] - rs[k], d1 = r1[k] - rs[k];
      dot += d0 * d1;
      n0 += d0 * d0;
      n1 += d1 * d1;
    }
    const double cosine = dot / sqrt(n0 * n1);
    print_message("# %s: grows at %.6f, its spectrum's %.6f (%.1e relative), along its mode (cosine %.6f)\n",
                  drag ? "drag, the middle of the S" : "the two-loop balloon past its fold", rate, re,
                  fabs(rate - re) / re, cosine);
    assert_true(fabs(rate - re) < 0.03 * re);
    assert_true(cosine > 0.99);
    assert_true(b.distance > 5.0 * a.distance);
    free(r0);
    free(r1);
    free(rs);
    balloon_motion_free(mo);
  }
}

/* the published left balloon softened (b = 0.527) with a fixed Λ = 1.7,
 * which its stretch just crosses (1.707 at the eyelet to 1.700) */
static void softened_crossed(balloon_model *m, balloon_solution *sol)
{
  balloon_model_default(m);
  m->b = 0.527;
  m->lambda_mode = BALLOON_LAMBDA_FIXED;
  m->Lambda = 1.7;
  solve_at(m, 15.0, -0.68, 0.0, 1e-10, sol);
}

/* History (the Mullins effect in motion): a softened string with a fixed
 * Λ = 1.7 that its balloon just crosses (λ from 1.707 at the eyelet to
 * 1.700), stretched by raising the fixed eyelet from 10 to 10.4 over six
 * turns: with history every element's Λ never falls and stays at or above
 * its stretch (to the steps' granularity: the check is after each output),
 * and the largest reaches the largest stretch seen; without, Λ is held */
static void history(void **state)
{
  (void)state;
  balloon_model m;
  balloon_solution sol;
  softened_crossed(&m, &sol);
  for (int with = 0; with < 2; with++) {
    balloon_motion_opts o = balloon_motion_defaults();
    o.history = with;
    o.ramp_h = 1;
    o.h_to = 10.4;
    o.ramp_time = 2 * pi * 6;
    balloon_motion *mo = motion_with(&m, &sol.shot, 60, o.rtol, &o);
    double last[61], seen = 0.0, r[3 * 61];
    for (int e = 1; e <= 60; e++) last[e] = balloon_motion_Lambda(mo, e);
    for (int k = 1; k <= 32; k++) {
      assert_ok(balloon_motion_advance(mo, 2 * pi * k / 4));
      balloon_motion_info in;
      balloon_motion_info_of(mo, &in);
      seen = fmax(seen, in.lambda_max);
      balloon_motion_positions(mo, r);
      const double hs = in.l0 / 60;
      for (int e = 1; e <= 60; e++) {
        const double L = balloon_motion_Lambda(mo, e);
        double d2 = 0.0;
        for (int a = 0; a < 3; a++) d2 += (r[3 * e + a] - r[3 * (e - 1) + a]) * (r[3 * e + a] - r[3 * (e - 1) + a]);
        if (with) {
          assert_true(L >= last[e]);                       /* never falls */
          assert_true(L >= sqrt(d2) / hs * (1 - 1e-12));   /* at or above the stretch now */
        } else {
          assert_true(L == 1.7);
        }
        last[e] = L;
      }
      if (k == 32) {
        print_message("# history %s: the largest stretch seen %.6f, the largest Λ %.6f, grown as far as s = %.4f\n",
                      with ? "on" : "off", seen, in.Lambda_max, in.front);
        if (with) assert_true(fabs(in.Lambda_max - seen) < 1e-3 && in.front > 0.0);
        else assert_true(in.Lambda_max == 1.7 && in.front == 0.0);
      }
    }
    balloon_motion_free(mo);
  }
}

/* With history the energy (each element's W under its own Λ) is no longer
 * an invariant but falls: raising Λ lowers W at the stretch it has, the
 * softening dissipates. A disturbed balloon, no ramp: between outputs the
 * energy never rises past the integration's error, and over six turns it
 * falls, while the Λ rise */
static void history_dissipates(void **state)
{
  (void)state;
  balloon_model m;
  balloon_solution sol;
  softened_crossed(&m, &sol);
  balloon_motion_opts o = balloon_motion_defaults();
  o.history = 1;
  balloon_motion *mo = motion_with(&m, &sol.shot, 60, 1e-9, &o);
  disturb(mo, 0.05);
  balloon_motion_info in;
  balloon_motion_info_of(mo, &in);
  const double E0 = in.energy;
  double last = E0, rise = 0.0;
  for (int k = 1; k <= 24; k++) {
    assert_ok(balloon_motion_advance(mo, 2 * pi * k / 4));
    balloon_motion_info_of(mo, &in);
    rise = fmax(rise, in.energy - last);
    last = in.energy;
  }
  print_message("# history dissipates: energy %.8f -> %.8f, largest rise between outputs %.1e, largest Λ %.5f\n",
                E0, last, rise, in.Lambda_max);
  assert_true(rise < 1e-6 * fabs(E0));
  assert_true(last < E0 - 1e-3 * fabs(E0));
  assert_true(in.Lambda_max > 1.705);
  balloon_motion_free(mo);
}

/* Softened with Λ = λ_e: the discrete Λ is the first element's stretch
 * (that element at its kink, on the virgin side), within O(h²) of the
 * shot's λ_e; disturbed, the string moves and keeps its energy (the law,
 * kink and all, has a potential W).  The two-loop balloon: on the left one
 * every element lies within 6e-4 of Λ, on the law's steep √ side, and any
 * disturbance sends the whole string back and forth across the kink
 * (some 10⁵ steps a turn; docs/motion.md) */
static void eyelet_softened(void **state)
{
  (void)state;
  balloon_model m;
  balloon_solution sol;
  steady(&m, &sol, 3);
  const int N = 40;
  balloon_motion *mo = motion(&m, &sol.shot, N, 1e-8, BALLOON_MOTION_KLU);
  double *r = malloc(sizeof(double) * 3 * (N + 1));
  balloon_motion_positions(mo, r);
  const double h = sol.shot.l0 / N, lambda1 = sqrt(pow(r[3], 2) + pow(r[4], 2) + pow(r[5] - r[2], 2)) / h;
  const double Lambda = balloon_motion_Lambda(mo, 1), lambda_e = balloon_model_eyelet_stretch(&m, sol.shot.pe);
  print_message("# Lambda = lambda_e, N = %d: the discrete Lambda %.10f, the first element's stretch %.10f, "
                "the shot's lambda_e %.10f\n", N, Lambda, lambda1, lambda_e);
  assert_true(Lambda <= lambda1 && lambda1 - Lambda < 1e-14);
  assert_true(fabs(Lambda - lambda_e) < 1e-3 && Lambda != lambda_e);
  disturb(mo, 0.005);
  balloon_motion_info in;
  const double worst = energy_drift(mo, 1, 4, &in);
  print_message("# Lambda = lambda_e: energy over a turn at rtol 1e-8: drift %.1e relative (%ld steps), "
                "moved %.1e\n", worst, in.steps, in.distance);
  assert_true(worst < 1e-6);
  assert_true(in.distance > 1e-3);
  free(r);
  balloon_motion_free(mo);
}

/* the motion with events on or off, disturbed by A (if not 0) */
static balloon_motion *with_events(const balloon_model *m, const balloon_shot *shot, int N, double rtol, int events,
                                   const balloon_motion_opts *base, double A)
{
  balloon_motion_opts o = *base;
  o.events = events;
  balloon_motion *mo = motion_with(m, shot, N, rtol, &o);
  if (A != 0.0) disturb(mo, A);
  return mo;
}

/* segment e's (nodes e − 1, e) projected cross and dot products */
static void segment_products(const double *r, int e, double *cross, double *dot)
{
  const double *a = r + 3 * (e - 1), *b = r + 3 * e;
  *cross = a[0] * b[1] - a[1] * b[0];
  *dot = a[0] * b[0] + a[1] * b[1];
}

/* the distance from the axis of segment e's projection (nodes e − 1, e) */
static double segment_from_axis(const double *r, int e)
{
  const double *a = r + 3 * (e - 1), *b = r + 3 * e;
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double f = fmin(1.0, fmax(0.0, -(a[0] * dx + a[1] * dy) / (dx * dx + dy * dy)));
  return hypot(a[0] + f * dx, a[1] + f * dy);
}

/* Events located in time.  A passage through the axis (the two-loop
 * balloon disturbed: its crossing point swings through the axis) and a
 * loop-count change (the drag curve's S, ramped in l0 through its fold):
 * at each located time a second run without events, advanced there,
 * has that segment's projection on the axis (or that node at ρ = 1/2);
 * the motion is the same with events as without, to the last bit; the
 * times move by little more than the integration's error as rtol falls */
static void events(void **state)
{
  (void)state;
  for (int scene = 0; scene < 2; scene++) {
    balloon_model m;
    balloon_model_default(&m);
    balloon_motion_opts o = balloon_motion_defaults();
    balloon_solution sol;
    if (scene == 1) {
      m.dn = 1.0;
      m.lambda_mode = BALLOON_LAMBDA_FIXED;
      m.Lambda = 2.0;
      o.ramp_l0 = 1;
      o.l0_to = 8.95;
      o.ramp_time = 2 * pi * 40;
    }
    if (scene == 0) solve_at(&m, 7.0, 0.238, 0.0, 1e-11, &sol);
    else solve_at(&m, 0.0, 0.0, 8.80, 1e-11, &sol);
    const int N = scene == 0 ? 100 : 60;
    const double A = scene == 0 ? 0.01 : 0.0, t_end = 2 * pi * (scene == 0 ? 3 : 40);
    const balloon_motion_event_kind kind = scene == 0 ? BALLOON_EVENT_AXIS : BALLOON_EVENT_LOOPS;
    double t_loose = 0.0, t_tight = 0.0;
    for (int tight = 0; tight < 2; tight++) {
      const double rtol = tight ? 1e-9 : 1e-6;
      balloon_motion *mo = with_events(&m, &sol.shot, N, rtol, 1, &o, A);
      balloon_motion *plain = with_events(&m, &sol.shot, N, rtol, 0, &o, A);
      for (int k = 1; k <= 16; k++) assert_ok(balloon_motion_advance(mo, t_end * k / 16));
      const int n = balloon_motion_event_count(mo);
      int found = 0;
      double *r = malloc(sizeof(double) * 3 * (N + 1)), *r2 = malloc(sizeof(double) * 3 * (N + 1));
      for (int q = 0; q < n; q++) {
        const balloon_motion_event *ev = balloon_motion_event_at(mo, q);
        assert_non_null(ev);
        if (q > 0) assert_true(ev->t >= balloon_motion_event_at(mo, q - 1)->t);
        if (ev->kind != kind) continue;
        assert_true(ev->located);
        if (!found) *(tight ? &t_tight : &t_loose) = ev->t;
        found++;
        /* (CVODE's first step depends on the first output time: the same as mo's) */
        balloon_motion_info at;
        balloon_motion_info_of(plain, &at);
        if (at.t == 0.0) assert_ok(balloon_motion_advance(plain, t_end / 16));
        assert_true(ev->t >= t_end / 16);
        /* a bracket about it, δ on either side: the cross product changes
         * sign with the axis between the segment's ends, or the loop count
         * (balloon_motion_info's, not the events') goes from before to after */
        const double delta = 1e-4 * (1.0 + ev->t);
        balloon_motion_info before, in, after;
        double cross[2], dot[2];
        assert_ok(balloon_motion_advance(plain, ev->t - delta));
        balloon_motion_info_of(plain, &before);
        balloon_motion_positions(plain, r2);
        const int e = (int)floor(ev->s / (before.l0 / N)) + 1;
        segment_products(r2, e, &cross[0], &dot[0]);
        assert_ok(balloon_motion_advance(plain, ev->t));
        balloon_motion_info_of(plain, &in);
        balloon_motion_positions(plain, r);
        assert_ok(balloon_motion_advance(plain, ev->t + delta));
        balloon_motion_info_of(plain, &after);
        balloon_motion_positions(plain, r2);
        segment_products(r2, e, &cross[1], &dot[1]);
        if (kind == BALLOON_EVENT_AXIS) assert_true(cross[0] * cross[1] < 0.0 && dot[0] < 0.0 && dot[1] < 0.0);
        else assert_true(before.axis_crossings == ev->loops_before && after.axis_crossings == ev->loops_after);
        const double hs = in.l0 / N;
        if (kind == BALLOON_EVENT_AXIS) {
          const double off = segment_from_axis(r, e);
          print_message("# rtol %.0e: the string through the axis at t = %.10f (turn %.4f), s = %.4f: the segment "
                        "%.1e from it\n", rtol, ev->t, ev->t / (2 * pi), ev->s, off);
          assert_true(off < 1e-10);
          assert_true(hypot(ev->r[0], ev->r[1]) < 1e-10);
          assert_true(e > 1 && (e == 2 || segment_from_axis(r, e - 1) > 1e-6));
        } else {
          const int i = (int)lround(ev->s / hs);
          const double rho = hypot(r[3 * i], r[3 * i + 1]);
          print_message("# rtol %.0e: the loop count %d -> %d at t = %.10f (turn %.4f), node %d at rho %.12f\n", rtol,
                        ev->loops_before, ev->loops_after, ev->t, ev->t / (2 * pi), i, rho);
          assert_true(fabs(rho - 0.5) < 1e-10);
          assert_true(ev->loops_before == 0 && ev->loops_after == 1);
        }
      }
      assert_true(found >= 1);
      /* the same motion with events as without */
      assert_ok(balloon_motion_advance(plain, t_end));
      const double *y1 = balloon_motion_state(mo), *y2 = balloon_motion_state(plain);
      assert_memory_equal(y1, y2, sizeof(double) * (size_t)balloon_motion_states(mo));
      free(r);
      free(r2);
      balloon_motion_free(mo);
      balloon_motion_free(plain);
    }
    print_message("# %s: the first located at rtol 1e-6 and 1e-9 %.2e apart in t\n",
                  kind == BALLOON_EVENT_AXIS ? "axis" : "loops", fabs(t_loose - t_tight));
    assert_true(fabs(t_loose - t_tight) < (scene == 0 ? 1e-3 : 0.1));
  }
}

/* A mode picked by index past the modes the spectrum gives is refused, not
 * replaced by the last one */
static void disturb_mode_range(void **state)
{
  (void)state;
  balloon_model m;
  balloon_solution sol;
  steady(&m, &sol, 0);
  balloon_motion *mo = motion(&m, &sol.shot, 20, 1e-6, BALLOON_MOTION_KLU);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);
  double re, im;
  assert_int_equal(balloon_motion_disturb_mode(mo, s, &sol.shot, 1e-3, 8, &re, &im), BALLOON_EINVAL);
  assert_ok(balloon_motion_disturb_mode(mo, s, &sol.shot, 1e-3, 7, &re, &im));
  balloon_solver_free(s);
  balloon_motion_free(mo);
}

/* With drag a stable balloon returns to itself */
static void drag_returns(void **state)
{
  (void)state;
  balloon_model m;
  balloon_solution sol;
  steady(&m, &sol, 1);
  balloon_motion *mo = motion(&m, &sol.shot, 60, 1e-7, BALLOON_MOTION_KLU);
  disturb(mo, 0.01);
  balloon_motion_info in;
  balloon_motion_info_of(mo, &in);
  const double d0 = in.distance;
  assert_ok(balloon_motion_advance(mo, 2 * pi * 20));
  balloon_motion_info_of(mo, &in);
  print_message("# drag: the disturbance from %.1e to %.1e in 20 turns\n", d0, in.distance);
  assert_true(in.distance < 0.1 * d0);
  balloon_motion_free(mo);
}

/* The simulation's plan, said by the library: its ranges refused with
 * the field named, its snapshots and planned bytes counted as the files
 * hold them, atol following rtol unless given, a refused disturbance's
 * reason in words */
static void simulation_plan(void **state)
{
  (void)state;
  balloon_simulation_spec sp = balloon_simulation_defaults();
  char why[200];
  assert_int_equal(balloon_simulation_check(&sp, why, sizeof why), BALLOON_OK);
  sp.turns = 1e6;
  sp.samples = 11;
  assert_int_equal(balloon_simulation_check(&sp, why, sizeof why), BALLOON_EINVAL);
  assert_non_null(strstr(why, "turns × samples: at most 1e7 rows"));
  sp = balloon_simulation_defaults();
  sp.mode = 8;
  assert_int_equal(balloon_simulation_check(&sp, NULL, 0), BALLOON_EINVAL);
  /* 10 turns of 16 rows, a snapshot every 5 rows: rows 0, 5, ..., 160 → 33
   * (the bytes they plan: planned_bytes, against what is written) */
  sp = balloon_simulation_defaults();
  sp.snapshots = 5;
  sp.motion.elements = 10;
  assert_int_equal(balloon_simulation_snapshot_count(&sp), 33);
  sp.snapshots = 0;   /* once a turn: 11 */
  assert_int_equal(balloon_simulation_snapshot_count(&sp), 11);
  /* atol 0 is the rtol; a shape off the string refused with its numbers */
  balloon_model m;
  balloon_solution sol;
  steady(&m, &sol, 0);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);
  sp = balloon_simulation_defaults();
  assert_true(sp.motion.atol == 0.0);
  sp.motion.elements = 20;
  sp.motion.rtol = 1e-8;
  const double shape_s[] = {0.0, 0.2, 0.4}, dy[] = {0.0, 0.1, 0.0};   /* (l0 ≈ 6) */
  sp.amplitude = 1e-3;
  sp.shape_n = 3;
  sp.shape_s = shape_s;
  sp.shape_cols[1] = dy;
  int st;
  balloon_simulation *sim = balloon_simulation_create(s, &sol.shot, &sp, &st);
  assert_non_null(sim);
  const char *reason;
  assert_int_equal(balloon_simulation_disturb(sim, &reason), BALLOON_EINVAL);
  assert_non_null(strstr(reason, "s runs from 0 to 0.4, not over the string's [0, "));
  assert_close(balloon_simulation_spec_of(sim)->motion.atol, 1e-8, 0.0);   /* (as run.json says it) */
  balloon_simulation_free(sim);
  balloon_solver_free(s);
}

/* The planned output is what the writers write: a disturbed string's
 * series.csv and snapshots.csv (libballoon's records, as simulate writes
 * them) for a turn, against balloon_simulation_output_bytes */
static void planned_bytes(void **state)
{
  (void)state;
  balloon_model m;
  balloon_solution sol;
  steady(&m, &sol, 0);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);
  balloon_simulation_spec sp = balloon_simulation_defaults();
  sp.turns = 1;
  sp.snapshots = 4;
  sp.motion.elements = 20;
  sp.amplitude = 1e-3;
  int st;
  balloon_simulation *sim = balloon_simulation_create(s, &sol.shot, &sp, &st);
  assert_non_null(sim);
  assert_ok(balloon_simulation_disturb(sim, NULL));
  char *buf = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&buf, &len);
  double *nodes8 = malloc(sizeof(double) * BALLOON_SNAPSHOT_COLUMNS * (size_t)balloon_simulation_nodes(sim));
  balloon_record_series_header(fp);
  balloon_record_snapshots_header(fp);
  /* the start, then every row, a snapshot where due (simulate's loop) */
  double v[BALLOON_SERIES_COLUMNS];
  int st2 = CONT_CONTINUE;
  do {
    balloon_simulation_series(sim, v);
    balloon_record_series_row(fp, v);
    if (balloon_simulation_row(sim) == 0 || balloon_simulation_snapshot_due(sim)) {
      balloon_simulation_snapshot(sim, nodes8);
      balloon_record_snapshot_rows(fp, balloon_simulation_info(sim)->t, balloon_simulation_nodes(sim), nodes8);
    }
  } while (st2 == CONT_CONTINUE && (st2 = balloon_simulation_step(sim)) != BALLOON_EINTEGRATE);
  assert_true(balloon_simulation_complete(sim));
  fclose(fp);
  const double planned = balloon_simulation_output_bytes(&sp, 0), ratio = (double)len / planned;
  print_message("# one turn of 20 elements: %zu bytes written, %.0f planned (%.2f)\n", len, planned, ratio);
  assert_true(ratio > 0.7 && ratio < 1.2);
  free(buf);
  free(nodes8);
  balloon_simulation_free(sim);
  balloon_solver_free(s);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(jacobian),
    cmocka_unit_test(klu_against_dense),
    cmocka_unit_test(steady_state_order),
    cmocka_unit_test(energy),
    cmocka_unit_test(frequency),
    cmocka_unit_test(unstable_leaves),
    cmocka_unit_test(history),
    cmocka_unit_test(history_dissipates),
    cmocka_unit_test(eyelet_softened),
    cmocka_unit_test(events),
    cmocka_unit_test(disturb_mode_range),
    cmocka_unit_test(drag_returns),
    cmocka_unit_test(simulation_plan),
    cmocka_unit_test(planned_bytes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
