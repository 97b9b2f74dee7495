/* stability_check.c — what decides a balloon's stability, checked: the
 * growing modes and the lowest pair confirmed by the second method, and
 * the modes past the lowest that the whole discretisation finds near the
 * axis (stability.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/stability.h"
#include "balloon/status.h"

int balloon_spectrum_confirm(balloon_solver *s, const balloon_shot *shot, const balloon_mode *md, int count,
                             balloon_mode_check *out, int *unconfirmed)
{
  const balloon_mode *shot_mode = NULL;   /* the last mode shot, and what shooting gave for it */
  double shot_re = 0.0, shot_im = 0.0;
  int shot_st = BALLOON_OK;
  *unconfirmed = 0;
  for (int k = 0; k < count; k++) {
    balloon_mode_check *c = &out[k];
    memset(c, 0, sizeof *c);
    const int growing = md[k].growing;
    if (!growing && k >= 2) continue;
    const int conjugate = shot_mode && md[k].im != 0.0 && md[k].re == shot_mode->re && md[k].im == -shot_mode->im;
    double re = md[k].re, im = md[k].im;
    int sh;
    if (conjugate) {
      re = shot_re;
      im = -shot_im;
      sh = shot_st;
    } else {
      sh = balloon_spectrum_shoot(s, shot, &re, &im, NULL);
      shot_mode = &md[k];
      shot_re = re;
      shot_im = im;
      shot_st = sh;
    }
    const double d = hypot(re - md[k].re, im - md[k].im);
    *c = (balloon_mode_check){1, sh, re, im, sh == BALLOON_OK ? d : NAN,
                              sh == BALLOON_OK && d <= fmax(1e-6, 100.0 * md[k].error)};
    if (growing && !c->confirmed) ++*unconfirmed;
  }
  return BALLOON_OK;
}

int balloon_spectrum_window(balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *o, int skip,
                            double eps, balloon_mode **out, int *n, int *growing, int *unresolved)
{
  *out = NULL;
  *n = *growing = *unresolved = 0;
  balloon_stability_opts wo = *o;
  wo.method = BALLOON_SPECTRUM_ALL;
  wo.shapes = 0;
  const int all = 6 * o->points;   /* the discretisation has 2·3(N − 1) */
  balloon_mode *wm = calloc((size_t)all, sizeof *wm);
  if (!wm) return BALLOON_ENOMEM;
  balloon_spectrum_info wi = {0};
  const int st = balloon_spectrum(s, shot, &wo, wm, all, &wi);
  if (st != BALLOON_OK) {
    free(wm);
    return st;
  }
  int w = 0;
  for (int k = skip; k < wi.count; k++) {
    if (!(wm[k].re > -eps)) continue;
    if (!balloon_mode_resolved(&wm[k])) {
      ++*unresolved;
      continue;
    }
    wm[w++] = wm[k];
    *growing += wm[k].growing;
  }
  *out = wm;
  *n = w;
  return BALLOON_OK;
}
