/* bench_stability.c — what the spectrum of one steady balloon costs.
 *
 * Run with `meson test -C build --benchmark` (or build/bench/bench_stability).
 * For five balloons (planar virgin, the two-loop family's unstable one,
 * drag with Λ = 2, softened with Λ = λ_e, and a long looped drag balloon
 * whose collocation is cut into subdomains) it prints the median time of
 * the lowest 20 modes by shift-invert Arnoldi (the default) and by dgeev
 * on the whole companion matrix, at N = 32 (N = 64 and 108 with drag),
 * their largest error estimate, and the cost of one eigenvalue by the
 * second method (shooting on det M(σ)).  It never fails on timing. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "balloon/balloon.h"
#include "timing.h"

enum { REPEAT = 21, K = 20 };

static double time_spectrum(balloon_solver *s, const balloon_shot *shot, balloon_stability_opts o, double *err)
{
  double t[REPEAT];
  balloon_mode md[K];
  balloon_spectrum_info in;
  *err = NAN;
  for (int r = 0; r < REPEAT; r++) {
    const double t0 = bench_now();
    if (balloon_spectrum(s, shot, &o, md, K, &in) != BALLOON_OK) return NAN;
    t[r] = bench_now() - t0;
  }
  *err = 0.0;
  for (int k = 0; k < in.count; k++) *err = fmax(*err, md[k].error);
  return bench_median(t, REPEAT);
}

int main(void)
{
  const struct { const char *name; double dn, b, Lambda, pe, delta0; int points; } cases[] = {
    {"planar virgin, p_e 15 left", 0.0, 0.0, 0.0, 15.0, -0.676, 32},
    {"planar virgin, two-loop p_e 7 (unstable)", 0.0, 0.0, 0.0, 7.0, -0.2, 32},
    {"drag d_n 1, Lambda 2, Delta0 -0.5", 1.0, 0.0, 2.0, 9.0, -0.5, 32},
    {"drag d_n 1, Lambda 2, Delta0 -0.5, N 64", 1.0, 0.0, 2.0, 9.0, -0.5, 64},
    {"softened b 0.527, Lambda = lambda_e, p_e 15", 0.0, 0.527, 0.0, 15.0, -0.689, 32},
    {"drag, long looped (l0 15.6, Delta0 0.359), N 108", 1.0, 0.0, 2.0, 3.74023, 0.359, 108},
  };
  printf("# the lowest %d modes of one balloon (rtol 1e-10 steady state), median of %d\n", K, REPEAT);
  printf("%-46s %4s %12s %10s %12s %10s %12s\n", "balloon", "N", "Arnoldi_ms", "error", "dgeev_ms", "ratio", "shoot_ms/eig");
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    balloon_model m;
    balloon_model_default(&m);
    m.dn = cases[c].dn;
    m.b = cases[c].b;
    if (cases[c].Lambda > 0.0) {
      m.lambda_mode = BALLOON_LAMBDA_FIXED;
      m.Lambda = cases[c].Lambda;
    }
    balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
    balloon_solver_set_tolerances(s, 1e-10, 1e-12, 0.0);
    balloon_solution sol;
    if (balloon_solve_pe_nearest(s, cases[c].pe, 1, cases[c].delta0, &sol) != BALLOON_OK) {
      printf("%-46s solve failed\n", cases[c].name);
      balloon_solver_free(s);
      continue;
    }
    balloon_stability_opts o = balloon_stability_defaults();
    o.points = cases[c].points;
    double err_lead, err_all;
    const double t_lead = time_spectrum(s, &sol.shot, o, &err_lead);
    o.method = BALLOON_SPECTRUM_ALL;
    const double t_all = time_spectrum(s, &sol.shot, o, &err_all);
    /* the second method on the lowest mode */
    balloon_mode md[2];
    o.method = BALLOON_SPECTRUM_LEADING;
    double t_shoot = NAN;
    if (balloon_spectrum(s, &sol.shot, &o, md, 2, NULL) == BALLOON_OK) {
      double t[5];
      for (int r = 0; r < 5; r++) {
        double re = md[0].re, im = md[0].im;
        const double t0 = bench_now();
        balloon_spectrum_shoot(s, &sol.shot, &re, &im, NULL);
        t[r] = bench_now() - t0;
      }
      t_shoot = bench_median(t, 5);
    }
    printf("%-46s %4d %12.2f %10.1e %12.2f %10.1f %12.2f\n", cases[c].name, cases[c].points, 1e3 * t_lead, err_lead,
           1e3 * t_all, t_all / t_lead, 1e3 * t_shoot);
    balloon_solver_free(s);
  }
  return 0;
}
