/* stability_linear.c — the coefficients of the linearised motion about a
 * steady balloon at one of its states (stability_internal.h). */
#include <string.h>

#include "balloon/status.h"
#include "stability_internal.h"

void lin_ctx_init(lin_ctx *c, const balloon_model *m, double pe)
{
  memset(c, 0, sizeof *c);
  c->model = *m;
  c->model.kind = BALLOON_KIND_DRAG;   /* (x, y, z, Tx, Ty, Tz); with d_n = 0 no drag term */
  c->rhs.model = &c->model;
  c->rhs.mat = balloon_model_material(&c->model, pe);
  c->pe = pe;
}

int lin_local(lin_ctx *c, const double *y, balloon_local *loc, double *ydot)
{
  const int rc = balloon_rhs_eval(&c->rhs, y, loc, ydot);
  if (rc == BALLOON_OK && c->model.lambda_mode == BALLOON_LAMBDA_EYELET && c->model.b > 0.0 &&
      loc->p >= c->pe * (1.0 - 1e-12))
    loc->st.dp = 0.0;
  return rc;
}

void lin_apply(const lin_ctx *c, const balloon_local *loc, const double *y, const double *uq, double *out)
{
  static const balloon_param_dir held = {0.0, 0.0, 0.0, 0.0};   /* l0 and Λ held */
  balloon_rhs_direction(&c->rhs, loc, y, uq, &held, out);
}

void lin_drag_velocity(const lin_ctx *c, const balloon_local *loc, const double *u, double *out)
{
  out[0] = out[1] = out[2] = 0.0;
  if (c->model.dn == 0.0 || !(loc->nn > 0.0)) return;
  const double *w = loc->w, *n = loc->n, ww = loc->st.lambda * loc->st.lambda;
  const double wu = w[0] * u[0] + w[1] * u[1] + w[2] * u[2];
  double dn[3];
  for (int i = 0; i < 3; i++) dn[i] = ww * u[i] - wu * w[i];
  const double ndn = (n[0] * dn[0] + n[1] * dn[1] + n[2] * dn[2]) / loc->nn;
  for (int i = 0; i < 3; i++) out[i] = loc->c * (loc->nn * dn[i] + ndn * n[i]);
}

int lin_point_at(lin_ctx *c, const double *r, const double *T, lin_point *pt)
{
  double y[6] = {r[0], r[1], r[2], T[0], T[1], T[2]};
  balloon_local loc;
  const int rc = lin_local(c, y, &loc, NULL);
  if (rc != BALLOON_OK) return rc;
  memcpy(pt->t, loc.t, sizeof pt->t);
  pt->g = loc.p / loc.st.lambda;
  pt->dlam = loc.st.dp;
  for (int j = 0; j < 3; j++) {
    double e[6] = {0}, out[6], v[3];
    e[j] = 1.0;                       /* u = e_j: Jtr's column j */
    lin_apply(c, &loc, y, e, out);
    for (int a = 0; a < 3; a++) pt->Jtr[a + 3 * j] = out[3 + a];
    e[j] = 0.0;
    e[3 + j] = 1.0;                   /* q = e_j: Jtt's column j */
    lin_apply(c, &loc, y, e, out);
    for (int a = 0; a < 3; a++) pt->Jtt[a + 3 * j] = out[3 + a];
    double uj[3] = {0.0, 0.0, 0.0};
    uj[j] = 1.0;
    lin_drag_velocity(c, &loc, uj, v);
    for (int a = 0; a < 3; a++) pt->C1[a + 3 * j] = v[a];
  }
  return BALLOON_OK;
}
