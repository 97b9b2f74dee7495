/* balloon_motion.c — the string in motion from an install: the published
 * left balloon (p_e = 15, γ = 33, h = 10, drag-free) released from a small
 * disturbance along its lowest mode, ten turns on 200 elements; the energy
 * is kept (an invariant of the discretisation) and the eyelet tension
 * oscillates about 15 (docs/motion.md).
 *   cc balloon_motion.c $(pkg-config --cflags --libs balloon) -lm */
#include <balloon/balloon.h>
#include <math.h>
#include <stdio.h>

int main(void)
{
  balloon_model m;
  balloon_model_default(&m);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);
  balloon_solution sol;
  if (balloon_solve_pe_nearest(s, 15.0, 1, -0.676, &sol) != BALLOON_OK) return 1;
  int st;
  balloon_motion *mo = balloon_motion_create(&m, &sol.shot, NULL, &st);
  if (!mo) return 1;
  double re, im;
  if (balloon_motion_disturb_mode(mo, s, &sol.shot, 0.01, -1, &re, &im) != BALLOON_OK) return 1;
  balloon_motion_info in;
  balloon_motion_info_of(mo, &in);
  const double e0 = in.energy;
  double pe_lo = INFINITY, pe_hi = -INFINITY;
  for (int k = 1; k <= 160; k++) {   /* ten turns, sixteen rows a turn */
    if (balloon_motion_advance(mo, 2.0 * 3.14159265358979323846 * k / 16.0) != BALLOON_OK) return 1;
    balloon_motion_info_of(mo, &in);
    pe_lo = fmin(pe_lo, in.pe);
    pe_hi = fmax(pe_hi, in.pe);
  }
  const double drift = fabs(in.energy - e0) / fabs(e0);
  printf("mode sigma = %.6f%+.6fi; ten turns, %ld steps: p_e between %.6f and %.6f, energy drift %.1e\n", re, im, in.steps,
         pe_lo, pe_hi, drift);
  balloon_motion_free(mo);
  balloon_solver_free(s);
  return drift < 1e-6 && pe_lo < 15.0 && pe_hi > 15.0 && fabs(im) > 0.5 ? 0 : 1;
}
