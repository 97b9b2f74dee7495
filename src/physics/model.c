/* model.c — defaults, validation and derived facts of a balloon_model. */
#include "balloon/model.h"
#include "balloon/status.h"

#include <math.h>
#include <stddef.h>

void balloon_model_default(balloon_model *m)
{
  m->gamma = 33.0;
  m->h = 10.0;
  m->dn = 0.0;
  m->b = 0.0;
  m->lambda_mode = BALLOON_LAMBDA_EYELET;
  m->Lambda = 1.0;
  m->kind = BALLOON_KIND_AUTO;
  m->eyelet_radius = 1.0;
}

int balloon_model_check(const balloon_model *m, const char **why)
{
  const char *w = NULL;
  if (!(m->gamma > 0.0) || !isfinite(m->gamma)) w = "gamma must be a positive number";
  else if (!(m->h > 0.0) || !isfinite(m->h)) w = "h must be a positive number";
  else if (!(m->dn >= 0.0) || !isfinite(m->dn)) w = "dn must be a number >= 0";
  else if (!(m->b >= 0.0) || !isfinite(m->b)) w = "b must be a number >= 0";
  else if (m->lambda_mode == BALLOON_LAMBDA_FIXED && (!(m->Lambda >= 1.0) || !isfinite(m->Lambda)))
    w = "Lambda must be a number >= 1 or 'eyelet'";
  else if (!(m->eyelet_radius >= 0.0) || !isfinite(m->eyelet_radius))
    w = "eyelet-radius must be a number >= 0";
  else if (m->kind == BALLOON_KIND_PLANAR && m->dn != 0.0)
    w = "the planar model has no drag: dn must be 0";
  if (why) *why = w;
  return w ? BALLOON_EINVAL : BALLOON_OK;
}

bool balloon_model_planar(const balloon_model *m)
{
  if (m->kind == BALLOON_KIND_AUTO) return m->dn == 0.0;
  return m->kind == BALLOON_KIND_PLANAR;
}

int balloon_model_states(const balloon_model *m) { return balloon_model_planar(m) ? 4 : 6; }


balloon_material balloon_model_material(const balloon_model *m, double pe)
{
  balloon_material mat;
  double Lambda = m->lambda_mode == BALLOON_LAMBDA_EYELET
                ? balloon_virgin_stretch(m->gamma, pe) : m->Lambda;
  balloon_material_init(&mat, m->gamma, m->b, Lambda);
  return mat;
}

double balloon_model_eyelet_stretch(const balloon_model *m, double pe)
{
  balloon_material mat = balloon_model_material(m, pe);
  balloon_stretch st;
  if (balloon_stretch_of(&mat, pe, 0.0, &st) != BALLOON_OK) return NAN;
  return st.lambda;
}

/* Φ(λ_e) − ρ_e²/2 at eyelet tension pe */
static double reach(const balloon_model *m, double pe)
{
  balloon_material mat = balloon_model_material(m, pe);
  double le = balloon_model_eyelet_stretch(m, pe);
  return le * pe - balloon_tension_work(&mat, 1.0, le) - 0.5 * m->eyelet_radius * m->eyelet_radius;
}

double balloon_model_pe_min(const balloon_model *m)
{
  if (!(m->eyelet_radius > 0.0)) return 0.0;
  /* Φ(λ_e) ≈ p_e²·3/(2γ) for small p_e and ≈ λ_e p_e for large: bracket,
   * then bisect (Φ grows with p_e) */
  double lo = 0.0, hi = fmax(1e-3, m->eyelet_radius * m->eyelet_radius);
  while (reach(m, hi) < 0.0 && hi < 1e12) {
    lo = hi;
    hi *= 2.0;
  }
  for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; k++) {
    double mid = 0.5 * (lo + hi);
    if (reach(m, mid) < 0.0) lo = mid;
    else hi = mid;
  }
  return lo;
}

double balloon_model_crossings_min(const balloon_model *m, double pe)
{
  const double pi = 3.14159265358979323846;
  double le = balloon_model_eyelet_stretch(m, pe);
  return floor(m->h / le / (pi * sqrt(pe)));
}

double balloon_model_residual_scale(const balloon_model *m, double pe, double l0)
{
  if (!(pe > 0.0) || !(l0 > 0.0)) return 1.0;
  const double le = balloon_model_eyelet_stretch(m, pe);
  return isfinite(le) ? fmax(1.0, le * l0 / 10.0) : 1.0;
}
