/* bench_criticality.c — what a Hopf point's first Lyapunov coefficient
 * costs (criticality.h): the motion model's pair and normal form at
 * N = 40 … 640, and balloon_criticality_at (N doubled from 80 to 1e-2
 * |l1|), on Fig. 3's first Hopf point (b = 0, Δ0 = −0.0843) and the
 * b = 0.527 curve's subcritical one (Δ0 = 0.2099); medians of 7 runs.
 * Prints figures, never fails on timing. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>

#include "balloon/balloon.h"
#include "timing.h"

enum { RUNS = 7 };

static balloon_model drag(double b)
{
  balloon_model m;
  balloon_model_default(&m);
  m.dn = 1.0;
  m.b = b;
  m.lambda_mode = BALLOON_LAMBDA_FIXED;
  m.Lambda = 2.0;
  return m;
}

int main(void)
{
  /* the located Hopf points' balloons, as trace --stability gives them */
  const struct {
    const char *name;
    double b, omega;
    balloon_shot shot;
  } pts[2] = {
    {"b = 0, delta0 -0.0843 (supercritical)", 0.0, 0.3347093590887147,
     {4.38841204389196, 0.44923704515114854, -3.1825361375148966, 9.222319630927776}},
    {"b = 0.527, delta0 0.2099 (subcritical)", 0.527, 0.651201108975403,
     {2.727882875833049, 0.9964722854381396, -7.191158481280301, 12.656119245749455}},
  };
  for (int p = 0; p < 2; p++) {
    const balloon_model m = drag(pts[p].b);
    printf("%s\n  N     model   pair+normal form   l1\n", pts[p].name);
    for (int N = 40; N <= 640; N *= 2) {
      double tc[RUNS], th[RUNS], l1 = NAN;
      for (int r = 0; r < RUNS; r++) {
        balloon_motion_opts o = balloon_motion_defaults();
        o.elements = N;
        int st;
        const double t0 = bench_now();
        balloon_motion *mo = balloon_motion_create(&m, &pts[p].shot, &o, &st);
        const double t1 = bench_now();
        balloon_motion_hopf h;
        if (mo && balloon_motion_hopf_at(mo, 0.0, pts[p].omega, NULL, &h) == BALLOON_OK) l1 = h.lyapunov;
        tc[r] = t1 - t0;
        th[r] = bench_now() - t1;
        balloon_motion_free(mo);
      }
      printf("  %-4d  %5.1f ms  %6.1f ms          %.6f\n", N, 1e3 * bench_median(tc, RUNS), 1e3 * bench_median(th, RUNS),
             l1);
    }
    double t[RUNS];
    balloon_criticality c = {0};
    for (int r = 0; r < RUNS; r++) {
      const double t0 = bench_now();
      balloon_criticality_at(&m, &pts[p].shot, 0.0, pts[p].omega, NULL, &c);
      t[r] = bench_now() - t0;
    }
    printf("  balloon_criticality_at: %s, l1 %.6f +- %.1e at N = %d, %.1f ms\n\n", balloon_criticality_name(c.kind),
           c.lyapunov, c.error, c.elements, 1e3 * bench_median(t, RUNS));
  }
  return 0;
}
