/* bench_motion.c — what the string in motion costs (motion.h): one turn
 * (t = 2π) of the published left balloon (p_e = 15), disturbed along its
 * lowest mode, at rtol 1e-6, against N with KLU and with dense LU; medians.
 * Run with `meson test -C build --benchmark` (or build/bench/bench_motion).
 * Prints figures; never fails on timing. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "balloon/motion.h"
#include "balloon/solve.h"
#include "timing.h"

static const double pi = 3.14159265358979323846;

/* seconds for one turn (median of repeat), and its steps */
static double one_turn(const balloon_model *m, balloon_solver *s, const balloon_shot *shot, int N,
                       balloon_motion_solver solver, int repeat, long *steps)
{
  double t[15];
  for (int k = 0; k < repeat; k++) {
    balloon_motion_opts o = balloon_motion_defaults();
    o.elements = N;
    o.solver = solver;
    int st;
    balloon_motion *mo = balloon_motion_create(m, shot, &o, &st);
    if (!mo || balloon_motion_disturb_mode(mo, s, shot, 1e-3, 0, NULL, NULL) != 0) {
      balloon_motion_free(mo);
      return NAN;
    }
    const double t0 = bench_now();
    balloon_motion_advance(mo, 2 * pi);
    t[k] = bench_now() - t0;
    balloon_motion_info in;
    balloon_motion_info_of(mo, &in);
    *steps = in.steps;
    balloon_motion_free(mo);
  }
  return bench_median(t, repeat);
}

int main(void)
{
  balloon_model m;
  balloon_model_default(&m);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);
  balloon_solution sol;
  if (balloon_solve_pe_nearest(s, 15.0, 1, -0.676, &sol) != 0) return 1;
  printf("one turn (t = 2π) of the p_e = 15 balloon, disturbed along its lowest mode (A = 1e-3), rtol = atol = 1e-6,\n"
         "BDF to order 2; the integration only (medians)\n");
  printf("%8s %12s %8s %12s %8s %8s\n", "N", "KLU ms", "steps", "dense ms", "steps", "ratio");
  const int Ns[] = {50, 100, 200, 400, 800, 1600};
  for (size_t i = 0; i < sizeof Ns / sizeof Ns[0]; i++) {
    long ks = 0, ds = 0;
    const int repeat = Ns[i] <= 400 ? 7 : 3;
    const double k = one_turn(&m, s, &sol.shot, Ns[i], BALLOON_MOTION_KLU, repeat, &ks);
    const double d = Ns[i] <= 400 ? one_turn(&m, s, &sol.shot, Ns[i], BALLOON_MOTION_DENSE, Ns[i] <= 200 ? 5 : 1, &ds) : NAN;
    printf("%8d %12.2f %8ld %12.2f %8ld %8.1f\n", Ns[i], 1e3 * k, ks, 1e3 * d, ds, d / k);
  }
  balloon_solver_free(s);
  return 0;
}
