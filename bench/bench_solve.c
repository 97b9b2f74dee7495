/* bench_solve.c — what a shot and a solve cost, by sensitivity method.
 *
 * Run with `meson test -C build --benchmark` (or build/bench/bench_solve).
 * Prints medians over repeated runs: a plain shot, a shot with the
 * sensitivities Newton needs, and a converged solve from a nearby guess
 * (the neighbour at ΔΔ0 = 0.01), planar and with drag, at rtol 1e-8; the
 * planar model also by the quadrature method. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/shoot.h"
#include "balloon/solve.h"
#include "timing.h"

enum { REPEAT = 301 };

static double time_shot(balloon_shooter *sh, const balloon_shot *shot, unsigned mask, long *steps)
{
  double t[REPEAT];
  balloon_shot_result res;
  for (int k = 0; k < REPEAT; k++) {
    double t0 = bench_now();
    balloon_shoot(sh, shot, mask, &res);
    t[k] = bench_now() - t0;
  }
  *steps = res.steps;
  return bench_median(t, REPEAT);
}

static void bench_model(const char *name, const balloon_model *m)
{
  const double d0 = -0.45, d_guess = -0.44;
  /* variational, cvodes, and without drag the quadrature */
  for (int method = 0; method < (balloon_model_planar(m) ? 3 : 2); method++) {
    balloon_solver *s = balloon_solver_create(m, (balloon_sens_method)method);
    balloon_solution sol, guess;
    if (balloon_solve_l0(s, balloon_l0_of_delta0(m, d_guess), &guess) != 0
        || balloon_solve_l0(s, balloon_l0_of_delta0(m, d0), &sol) != 0) {
      printf("%s: start failed\n", name);
      balloon_solver_free(s);
      return;
    }
    balloon_shooter *sh = balloon_solver_shooter(s);
    long steps_plain, steps_sens;
    unsigned sens = BALLOON_SENS_BIT(BALLOON_PE) | BALLOON_SENS_BIT(BALLOON_ALPHA)
                  | (balloon_model_planar(m) ? 0u : BALLOON_SENS_BIT(BALLOON_BETA));
    double plain = time_shot(sh, &sol.shot, 0, &steps_plain);
    double with = time_shot(sh, &sol.shot, sens, &steps_sens);

    double t[REPEAT];
    int iters = 0;
    long shots = 0;
    for (int k = 0; k < REPEAT; k++) {
      balloon_solution x = guess;
      x.shot.l0 = sol.shot.l0;       /* the neighbour's p_e and angles, this l0 */
      x.shots = x.steps = 0;
      double t0 = bench_now();
      balloon_solver_newton(s, BALLOON_FIX_L0, &x);
      t[k] = bench_now() - t0;
      iters = x.newton_iterations;
      shots = x.shots;
    }
    double solve = bench_median(t, REPEAT);
    printf("%-7s %-11s  shot %7.1f us (%4ld steps)  with sensitivities %7.1f us (%4ld steps, x%.2f)"
           "  solve %7.3f ms (%d Newton, %ld shots)\n",
           name, balloon_sens_method_name((balloon_sens_method)method), 1e6 * plain, steps_plain,
           1e6 * with, steps_sens, with / plain, 1e3 * solve, iters, shots);
    balloon_solver_free(s);
  }
}

int main(void)
{
  balloon_model m;
  balloon_model_default(&m);
  printf("medians of %d runs, rtol 1e-8, atol 1e-10, at Δ0 = -0.45 from the solution at Δ0 = -0.44\n", REPEAT);
  bench_model("planar", &m);
  m.b = 0.527;
  m.lambda_mode = BALLOON_LAMBDA_FIXED;
  m.Lambda = 2.0;
  m.dn = 1.0;
  bench_model("drag", &m);
  return 0;
}
