/* residual.c — the shooting residual's layout (residual.h): its unknowns,
 * its rows from a finished shot, the canonical shot, Δ0 and l0. */
#include "balloon/residual.h"

#include <math.h>

enum { U_PE = BALLOON_U_PE, U_ALPHA = BALLOON_U_ALPHA, U_BETA = BALLOON_U_BETA, U_L0 = BALLOON_U_L0 };

double balloon_delta0_of_l0(const balloon_model *m, double l0) { return (l0 - m->h) / l0; }
double balloon_l0_of_delta0(const balloon_model *m, double delta0) { return m->h / (1.0 - delta0); }

int balloon_launch_unknowns(const balloon_model *m, balloon_fix hold, int unknowns[4])
{
  int n = 0;
  if (hold != BALLOON_FIX_PE) unknowns[n++] = BALLOON_U_PE;
  unknowns[n++] = BALLOON_U_ALPHA;
  if (!balloon_model_planar(m)) unknowns[n++] = BALLOON_U_BETA;
  if (hold != BALLOON_FIX_L0) unknowns[n++] = BALLOON_U_L0;
  return n;
}

int balloon_residual_components(const balloon_model *m, int eq[3])
{
  int n = 0;
  eq[n++] = 0;
  if (!balloon_model_planar(m)) eq[n++] = 1;
  eq[n++] = 2;
  return n;
}

int balloon_residual_rows(const balloon_model *m, const balloon_shot_result *res, double R[3],
                          double J[3][4])
{
  int eq[3];
  const int neq = balloon_residual_components(m, eq);
  const double target[3] = {m->eyelet_radius, 0.0, 0.0};
  for (int i = 0; i < neq; i++) {
    R[i] = res->r[eq[i]] - target[eq[i]];
    if (!J) continue;
    J[i][U_PE] = res->dr[BALLOON_PE][eq[i]];
    J[i][U_ALPHA] = res->dr[BALLOON_ALPHA][eq[i]];
    J[i][U_BETA] = balloon_model_planar(m) ? 0.0 : res->dr[BALLOON_BETA][eq[i]];
    J[i][U_L0] = res->slope[eq[i]];
  }
  for (int i = neq; i < 3; i++) {
    R[i] = 0.0;
    if (J)
      for (int j = 0; j < 4; j++) J[i][j] = 0.0;
  }
  return neq;
}

/* (α, β) and (−α, β + π) launch the same string: with drag, report α ≥ 0
 * and β in (−π, π]. */
void balloon_shot_canonical(const balloon_model *m, balloon_shot *x)
{
  if (balloon_model_planar(m)) return;
  const double pi = 3.14159265358979323846;
  if (x->alpha < 0.0) {
    x->alpha = -x->alpha;
    x->beta += pi;
  }
  x->beta = remainder(x->beta, 2.0 * pi);
  if (x->beta <= -pi) x->beta += 2.0 * pi;
}
