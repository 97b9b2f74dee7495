/* profile.c — diagnostics of a converged balloon from one sampled shot. */
#include "balloon/profile.h"

#include <math.h>

#include "balloon/status.h"

typedef struct {
  const balloon_model *model;
  balloon_material mat;
  double pe, lambda_e;
  balloon_profile *out;
  balloon_sample_fn fn;
  void *ctx;
  int first;
} profile_acc;

static int accumulate(void *data, const balloon_sample *smp)
{
  profile_acc *a = data;
  balloon_profile *o = a->out;
  double rho = hypot(smp->r[0], smp->r[1]);
  if (a->first) {
    o->r_max = rho;
    o->lambda_min = o->lambda_max = smp->lambda;
    a->first = 0;
  }
  if (rho > o->r_max) o->r_max = rho;
  if (smp->lambda < o->lambda_min) o->lambda_min = smp->lambda;
  if (smp->lambda > o->lambda_max) o->lambda_max = smp->lambda;
  if (smp->kind == BALLOON_SAMPLE_AXIS && balloon_model_planar(a->model)) o->axis_crossings++;
  /* with drag the string passes by the axis rather than through it: count
   * the interior minima of ρ that come within half an eyelet radius of it
   * (a shallow dip near the rotating eyelet is no crossing) */
  if (smp->kind == BALLOON_SAMPLE_RHO_MIN && !balloon_model_planar(a->model) && rho < 0.5)
    o->axis_crossings++;

  double I = smp->lambda * smp->p + balloon_tension_work(&a->mat, smp->lambda, a->lambda_e)
           - a->lambda_e * a->pe + 0.5 * rho * rho;
  double drift = fabs(I) / (a->lambda_e * a->pe);
  if (!(drift <= o->first_integral_drift)) o->first_integral_drift = drift;
  return a->fn ? a->fn(a->ctx, smp) : 0;
}

int balloon_profile_of(balloon_shooter *sh, const balloon_model *m, const balloon_shot *shot,
                       int n, balloon_profile *out, balloon_sample_fn fn, void *ctx)
{
  profile_acc a = {0};
  a.model = m;
  a.mat = balloon_model_material(m, shot->pe);
  a.pe = shot->pe;
  balloon_stretch st;
  int rc = balloon_stretch_of(&a.mat, shot->pe, 0.0, &st);
  if (rc != BALLOON_OK) return rc;
  a.lambda_e = st.lambda;
  a.out = out;
  a.fn = fn;
  a.ctx = ctx;
  a.first = 1;
  *out = (balloon_profile){0};
  out->lambda_e = st.lambda;
  rc = balloon_shoot_sampled(sh, shot, n, accumulate, &a, &out->l1);
  if (rc != BALLOON_OK) return rc;
  out->delta1 = (out->l1 - m->h) / out->l1;
  out->outside_model = out->lambda_max > 3.0;
  return BALLOON_OK;
}
