/* rhs.c — planar and drag right-hand sides and their directional derivatives.
 *
 * See rhs.h for the equations.  With δλ = λ_p (t·S_T) + λ_q the derivative
 * of r' = λ t is δr' = (λ/p)(S_T − (t·S_T) t) + δλ t: the tangential part
 * of a tension perturbation changes the stretch, the normal part turns t. */
#include "rhs.h"

#include <math.h>

#include "balloon/status.h"

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* The inverse law's warm start: the last λ moved along its slope (the
 * integrator's p changes little from one evaluation to the next, so this
 * is good to O(Δp²) and Newton needs a step or two from it). */
static double balloon_rhs_guess(const balloon_rhs *rhs, double p)
{
  if (!(rhs->lambda_guess > 0.0)) return 0.0;
  return rhs->lambda_guess + rhs->dp_guess * (p - rhs->p_guess);
}

static void balloon_rhs_remember(balloon_rhs *rhs, double p, const balloon_stretch *st)
{
  rhs->lambda_guess = st->lambda;
  rhs->p_guess = p;
  rhs->dp_guess = isfinite(st->dp) ? st->dp : 0.0;
}

int balloon_rhs_eval(balloon_rhs *rhs, const double *y, balloon_local *loc, double *ydot)
{
  const balloon_model *m = rhs->model;
  if (balloon_model_planar(m)) {
    double Tx = y[2], Tz = y[3];
    double p = hypot(Tx, Tz);
    int st = balloon_stretch_of(&rhs->mat, p, balloon_rhs_guess(rhs, p), &loc->st);
    if (st != BALLOON_OK) return st;
    balloon_rhs_remember(rhs, p, &loc->st);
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
  int st = balloon_stretch_of(&rhs->mat, p, balloon_rhs_guess(rhs, p), &loc->st);
  if (st != BALLOON_OK) return st;
  balloon_rhs_remember(rhs, p, &loc->st);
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
static double stretch_term(const balloon_stretch *st, const balloon_param_dir *q)
{
  return q->gamma * st->dgamma + q->b * st->db + q->Lambda * st->dLambda;
}

void balloon_rhs_direction(const balloon_rhs *rhs, const balloon_local *loc,
                           const double *y, const double *S,
                           const balloon_param_dir *q, double *dS)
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
  if (rhs->model->dn != 0.0 || q->dn != 0.0) {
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
    if (q->dn != 0.0) {
      double chat = q->dn / (16.0 * l * l * l);
      for (int i = 0; i < 3; i++) dD[i] += chat * loc->nn * n[i];
    }
  }
  dS[3] = -Sr[0] + dD[0];
  dS[4] = -Sr[1] + dD[1];
  dS[5] = dD[2];
}

/* expand a planar vector (x, z, Tx, Tz) to (x, 0, z, Tx, 0, Tz) */
static void expand(int n, const double *v, double *v6)
{
  if (n == 6) {
    for (int i = 0; i < 6; i++) v6[i] = v[i];
    return;
  }
  v6[0] = v[0]; v6[1] = 0.0; v6[2] = v[1];
  v6[3] = v[2]; v6[4] = 0.0; v6[5] = v[3];
}

void balloon_rhs_second(const balloon_rhs *rhs, const balloon_local *loc, const double *y,
                        const double *a_in, balloon_param_dir aq, const double *b_in, balloon_param_dir bq,
                        double *out)
{
  const double am = aq.Lambda, bm = bq.Lambda, ag = aq.gamma, bg = bq.gamma, adn = aq.dn, bdn = bq.dn;
  const double ab = aq.b, bb = bq.b;
  const bool planar = balloon_model_planar(rhs->model);
  const int n = planar ? 4 : 6;
  double y6[6], a[6], b[6];
  expand(n, y, y6);
  expand(n, a_in, a);
  expand(n, b_in, b);
  const double *aT = a + 3, *bT = b + 3, *t = loc->t;
  const double p = loc->p, l = loc->st.lambda;
  const balloon_stretch *st = &loc->st;
  const balloon_stretch2 s2 = balloon_stretch_second(&rhs->mat, st);
  double T[3];
  for (int i = 0; i < 3; i++) T[i] = p * t[i];

  /* the law's γ-derivatives from λ = Φ(p/γ, Λ): λ_γ = −(p/γ)λ_p,
   * λ_pγ = −λ_p/γ − (p/γ)λ_pp, λ_γγ = 2(p/γ²)λ_p + (p/γ)²λ_pp, λ_γΛ = −(p/γ)λ_pΛ */
  const double g = rhs->mat.gamma, pg = p / g;
  const double lg = -pg * st->dp, lpg = -st->dp / g - pg * s2.pp;
  const double lgg = 2.0 * pg / g * st->dp + pg * pg * s2.pp, lgL = -pg * s2.pL;
  /* and in b (the law's own), with λ_bγ = −(p/γ)λ_pb likewise */
  const double lb = st->db, lpb = s2.pb, lbb = s2.bb, lbL = s2.bL, lbg = -pg * s2.pb;

  /* λ and w = φ T, φ = λ/p, to second order */
  const double tpa = dot3(t, aT), tpb = dot3(t, bT);
  const double dtp = (dot3(aT, bT) - tpa * tpb) / p;          /* δ_b (t·a_T) */
  const double phi = l / p, phi_p = (st->dp - phi) / p, phi_pp = (s2.pp - 2.0 * phi_p) / p;
  const double phi_m = st->dLambda / p, phi_pm = (s2.pL - phi_m) / p, phi_mm = s2.LL / p;
  const double phi_g = lg / p, phi_pg = (lpg - phi_g) / p, phi_gg = lgg / p, phi_gm = lgL / p;
  const double phi_b = lb / p, phi_pb = (lpb - phi_b) / p, phi_bb = lbb / p, phi_bm = lbL / p, phi_bg = lbg / p;
  const double dla = st->dp * tpa + st->dLambda * am + lg * ag + lb * ab;
  const double dlb = st->dp * tpb + st->dLambda * bm + lg * bg + lb * bb;
  const double ddl = s2.pp * tpa * tpb + s2.pL * (tpa * bm + tpb * am) + s2.LL * am * bm + st->dp * dtp
                   + lpg * (tpa * bg + tpb * ag) + lgg * ag * bg + lgL * (ag * bm + bg * am)
                   + lpb * (tpa * bb + tpb * ab) + lbb * ab * bb + lbL * (ab * bm + bb * am)
                   + lbg * (ab * bg + bb * ag);
  double dwa[3], dwb[3], ddw[3];
  for (int i = 0; i < 3; i++) {
    dwa[i] = phi_p * tpa * T[i] + phi * aT[i] + (phi_m * am + phi_g * ag + phi_b * ab) * T[i];
    dwb[i] = phi_p * tpb * T[i] + phi * bT[i] + (phi_m * bm + phi_g * bg + phi_b * bb) * T[i];
    ddw[i] = (phi_pp * tpa * tpb + phi_pm * (tpa * bm + tpb * am) + phi_mm * am * bm + phi_p * dtp
              + phi_pg * (tpa * bg + tpb * ag) + phi_gg * ag * bg + phi_gm * (ag * bm + bg * am)
              + phi_pb * (tpa * bb + tpb * ab) + phi_bb * ab * bb + phi_bm * (ab * bm + bb * am)
              + phi_bg * (ab * bg + bb * ag)) * T[i]
           + phi_p * (tpa * bT[i] + tpb * aT[i]) + phi_m * (am * bT[i] + bm * aT[i])
           + phi_g * (ag * bT[i] + bg * aT[i]) + phi_b * (ab * bT[i] + bb * aT[i]);
  }
  double r6[6] = {ddw[0], ddw[1], ddw[2], 0.0, 0.0, 0.0};   /* T' = −(x, y, 0): linear */

  if (!planar && (rhs->model->dn != 0.0 || adn != 0.0 || bdn != 0.0)) {
    const double *w = loc->w, *v = loc->v, *nv = loc->n, nn = loc->nn, c = loc->c;
    const double va[3] = {-a[1], a[0], 0.0}, vb[3] = {-b[1], b[0], 0.0};
    const double ww = l * l, wv = dot3(w, v);
    double dna[3], dnb[3], ddn[3];
    for (int i = 0; i < 3; i++) {
      dna[i] = 2.0 * dot3(w, dwa) * v[i] + ww * va[i] - (dot3(dwa, v) + dot3(w, va)) * w[i] - wv * dwa[i];
      dnb[i] = 2.0 * dot3(w, dwb) * v[i] + ww * vb[i] - (dot3(dwb, v) + dot3(w, vb)) * w[i] - wv * dwb[i];
      ddn[i] = 2.0 * (dot3(dwb, dwa) + dot3(w, ddw)) * v[i] + 2.0 * dot3(w, dwa) * vb[i]
             + 2.0 * dot3(w, dwb) * va[i]
             - (dot3(ddw, v) + dot3(dwa, vb) + dot3(dwb, va)) * w[i]
             - (dot3(dwa, v) + dot3(w, va)) * dwb[i] - (dot3(dwb, v) + dot3(w, vb)) * dwa[i] - wv * ddw[i];
    }
    /* N = |n| n and its derivatives; the 1/|n| terms vanish with n */
    double N[3], dNa[3], dNb[3], ddN[3];
    const double na = nn > 0.0 ? dot3(nv, dna) / nn : 0.0, nb = nn > 0.0 ? dot3(nv, dnb) / nn : 0.0;
    for (int i = 0; i < 3; i++) {
      N[i] = nn * nv[i];
      dNa[i] = nn * dna[i] + na * nv[i];
      dNb[i] = nn * dnb[i] + nb * nv[i];
      ddN[i] = nb * dna[i] + nn * ddn[i] + na * dnb[i];
      if (nn > 0.0)
        ddN[i] += nv[i] * (dot3(dnb, dna) + dot3(nv, ddn)) / nn - nv[i] * na * nb / nn;
    }
    const double c1 = -3.0 * c / l, c2 = 12.0 * c / (l * l);
    for (int i = 0; i < 3; i++)
      r6[3 + i] = c2 * dla * dlb * N[i] + c1 * ddl * N[i] + c1 * dla * dNb[i] + c1 * dlb * dNa[i] + c * ddN[i];
    /* the drag is d_n times ĉ |n| n, ĉ = 1/(16λ³): the d_n parts are its
     * first variations per unit d_n */
    const double ch = 1.0 / (16.0 * l * l * l), ch1 = -3.0 * ch / l;
    for (int i = 0; i < 3; i++)
      r6[3 + i] += adn * (ch1 * dlb * N[i] + ch * dNb[i]) + bdn * (ch1 * dla * N[i] + ch * dNa[i]);
  }
  (void)y6;
  if (planar) {
    out[0] = r6[0]; out[1] = r6[2]; out[2] = r6[3]; out[3] = r6[5];
  } else {
    for (int i = 0; i < 6; i++) out[i] = r6[i];
  }
}

void balloon_state_to_space(int n, const double *y, double *r, double *T)
{
  if (n == 4) {
    r[0] = y[0]; r[1] = 0.0; r[2] = y[1];
    T[0] = y[2]; T[1] = 0.0; T[2] = y[3];
  } else {
    for (int i = 0; i < 3; i++) { r[i] = y[i]; T[i] = y[3 + i]; }
  }
}
