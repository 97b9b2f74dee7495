/* rhs.c — planar and drag right-hand sides and their directional derivatives.
 *
 * See rhs.h for the equations.  With δλ = λ_p (t·S_T) + λ_q the derivative
 * of r' = λ t is δr' = (λ/p)(S_T − (t·S_T) t) + δλ t: the tangential part
 * of a tension perturbation changes the stretch, the normal part turns t. */
#include "rhs.h"

#include <math.h>

#include "balloon/status.h"

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

int balloon_rhs_eval(balloon_rhs *rhs, const double *y, balloon_local *loc, double *ydot)
{
  const balloon_model *m = rhs->model;
  if (balloon_model_planar(m)) {
    double Tx = y[2], Tz = y[3];
    double p = hypot(Tx, Tz);
    int st = balloon_stretch_of(&rhs->mat, p, rhs->lambda_guess, &loc->st);
    if (st != BALLOON_OK) return st;
    rhs->lambda_guess = loc->st.lambda;
    loc->p = p;
    loc->t[0] = Tx / p; loc->t[1] = 0.0; loc->t[2] = Tz / p;
    double l = loc->st.lambda;
    loc->w[0] = l * loc->t[0]; loc->w[1] = 0.0; loc->w[2] = l * loc->t[2];
    if (ydot) {
      ydot[0] = loc->w[0];
      ydot[1] = loc->w[2];
      ydot[2] = -y[0];
      ydot[3] = 0.0;
    }
    return BALLOON_OK;
  }

  const double *r = y, *T = y + 3;
  double p = sqrt(dot3(T, T));
  int st = balloon_stretch_of(&rhs->mat, p, rhs->lambda_guess, &loc->st);
  if (st != BALLOON_OK) return st;
  rhs->lambda_guess = loc->st.lambda;
  double l = loc->st.lambda;
  loc->p = p;
  for (int i = 0; i < 3; i++) {
    loc->t[i] = T[i] / p;
    loc->w[i] = l * loc->t[i];
  }
  loc->v[0] = -r[1]; loc->v[1] = r[0]; loc->v[2] = 0.0;
  double ww = l * l, wv = dot3(loc->w, loc->v);
  for (int i = 0; i < 3; i++) loc->n[i] = ww * loc->v[i] - wv * loc->w[i];
  loc->nn = sqrt(dot3(loc->n, loc->n));
  loc->c = m->dn / (16.0 * l * l * l);
  for (int i = 0; i < 3; i++) loc->D[i] = loc->c * loc->nn * loc->n[i];
  if (ydot) {
    for (int i = 0; i < 3; i++) ydot[i] = loc->w[i];
    ydot[3] = -r[0] + loc->D[0];
    ydot[4] = -r[1] + loc->D[1];
    ydot[5] = loc->D[2];
  }
  return BALLOON_OK;
}

/* λ_q at fixed p for the parameter described by q */
static double stretch_term(const balloon_stretch *st, const balloon_sens_term *q)
{
  return q->gamma * st->dgamma + q->b * st->db + q->Lambda * st->dLambda;
}

void balloon_rhs_direction(const balloon_rhs *rhs, const balloon_local *loc,
                           const double *y, const double *S,
                           const balloon_sens_term *q, double *dS)
{
  const double l = loc->st.lambda, lp = l / loc->p;
  const double *t = loc->t;

  if (balloon_model_planar(rhs->model)) {
    double tS = t[0] * S[2] + t[2] * S[3];
    double dl = loc->st.dp * tS + stretch_term(&loc->st, q);
    dS[0] = lp * (S[2] - tS * t[0]) + dl * t[0];
    dS[1] = lp * (S[3] - tS * t[2]) + dl * t[2];
    dS[2] = -S[0];
    dS[3] = 0.0;
    return;
  }

  (void)y;
  const double *Sr = S, *ST = S + 3;
  double tS = dot3(t, ST);
  double dl = loc->st.dp * tS + stretch_term(&loc->st, q);
  double dw[3];
  for (int i = 0; i < 3; i++) dw[i] = lp * (ST[i] - tS * t[i]) + dl * t[i];
  for (int i = 0; i < 3; i++) dS[i] = dw[i];

  double dD[3] = {0.0, 0.0, 0.0};
  if (rhs->model->dn != 0.0 || q->dn) {
    const double *w = loc->w, *v = loc->v, *n = loc->n;
    double dv[3] = {-Sr[1], Sr[0], 0.0};
    double ww = l * l, wv = dot3(w, v);
    double wdw = dot3(w, dw), dwv = dot3(dw, v) + dot3(w, dv);
    double dn[3];
    for (int i = 0; i < 3; i++)
      dn[i] = 2.0 * wdw * v[i] + ww * dv[i] - dwv * w[i] - wv * dw[i];
    /* δ(|n| n) = |n| δn + n (n·δn)/|n|, which tends to 0 with n */
    double ndn = loc->nn > 0.0 ? dot3(n, dn) / loc->nn : 0.0;
    for (int i = 0; i < 3; i++)
      dD[i] = loc->c * (loc->nn * dn[i] + ndn * n[i]) - 3.0 * loc->D[i] * dl / l;
    if (q->dn) {
      double chat = 1.0 / (16.0 * l * l * l);
      for (int i = 0; i < 3; i++) dD[i] += chat * loc->nn * n[i];
    }
  }
  dS[3] = -Sr[0] + dD[0];
  dS[4] = -Sr[1] + dD[1];
  dS[5] = dD[2];
}
