/* material.c — the softened neo-Hookean law, its inverse and its work.
 *
 * The inverse λ(p) is the hot spot of every right-hand side.  On the
 * softened side (λ < Λ) dp/dλ is infinite at λ = Λ, so Newton in λ loses
 * its quadratic convergence exactly where Λ = λ_e starts every shot.  We
 * solve instead in w = √(Λ − λ): then u = √(Θ − θ) = w √Q(λ) with Q smooth
 * and positive, ln p is smooth in w with a non-zero slope at w = 0, and a
 * bracketed Newton converges quadratically all the way to λ = Λ. */
#include "balloon/material.h"
#include "balloon/status.h"

#include <float.h>
#include <math.h>

static double theta_of(double l) { return sqrt(l * l * l * l + 2.0 / (l * l)); }

/* θ'(λ) given θ(λ) */
static double dtheta_of(double l, double th)
{
  return 2.0 * (l * l * l - 1.0 / (l * l * l)) / th;
}

/* G(λ) = (γ/3)(λ − λ⁻²), the virgin tension, and G'(λ). */
static double virgin_tension(double gamma, double l) { return gamma / 3.0 * (l - 1.0 / (l * l)); }
static double virgin_slope(double gamma, double l) { return gamma / 3.0 * (1.0 + 2.0 / (l * l * l)); }

void balloon_material_init(balloon_material *m, double gamma, double b, double Lambda)
{
  m->gamma = gamma;
  m->b = b;
  m->Lambda = Lambda;
  m->want_db = false;
  m->Theta = theta_of(Lambda);
  m->dTheta = dtheta_of(Lambda, m->Theta);
  m->p_Lambda = virgin_tension(gamma, Lambda);
}

/* Q(λ) = (Θ − θ)/(Λ − λ), written so that it has no cancellation:
 * Θ² − θ² = (Λ² − λ²)(Λ² + λ² − 2/(Λλ)²). */
static double gap_ratio(const balloon_material *m, double l, double th)
{
  double L = m->Lambda;
  return (L + l) * (L * L + l * l - 2.0 / (L * L * l * l)) / (m->Theta + th);
}

/* dQ/dλ */
static double gap_ratio_slope(const balloon_material *m, double l, double th, double Q)
{
  double L = m->Lambda;
  double N1 = (L * L + l * l - 2.0 / (L * L * l * l))
            + (L + l) * (2.0 * l + 4.0 / (L * L * l * l * l));
  return (N1 - Q * dtheta_of(l, th)) / (m->Theta + th);
}

double balloon_tension(const balloon_material *m, double l)
{
  double G = virgin_tension(m->gamma, l);
  if (m->b == 0.0 || l >= m->Lambda)
    return G;
  double th = theta_of(l);
  double u = sqrt((m->Lambda - l) * gap_ratio(m, l, th));
  return G * exp(-m->b * u);
}

double balloon_tension_slope(const balloon_material *m, double l)
{
  const double Gp = virgin_slope(m->gamma, l);
  if (m->b == 0.0 || l >= m->Lambda) return Gp;
  const double th = theta_of(l), u = sqrt((m->Lambda - l) * gap_ratio(m, l, th));
  if (!(u > 0.0)) return INFINITY;
  const double G = virgin_tension(m->gamma, l), F = exp(-m->b * u);
  return F * (Gp + G * m->b * dtheta_of(l, th) / (2.0 * u));
}

double balloon_tension_dLambda(const balloon_material *m, double l)
{
  if (m->b == 0.0 || l >= m->Lambda) return 0.0;
  const double u = sqrt((m->Lambda - l) * gap_ratio(m, l, theta_of(l)));
  if (!(u > 0.0)) return -INFINITY;
  return -m->b * balloon_tension(m, l) * m->dTheta / (2.0 * u);
}

/* λ³ − cλ² − 1 = 0 by Newton from l, which lies right of the root: on
 * λ > c/3 the cubic is convex, so the iterates decrease monotonically onto
 * it and stop where they no longer decrease (the root to round-off). */
static double virgin_descent(double c, double l)
{
  for (int it = 0; it < 100; it++) {
    double phi = l * l * (l - c) - 1.0;
    double dphi = l * (3.0 * l - 2.0 * c);
    double step = phi / dphi;
    double next = l - step;
    if (!(next < l)) break;          /* monotone descent has stalled: root */
    l = next;
    if (step <= 2.0 * DBL_EPSILON * l) break;
  }
  return l;
}

double balloon_virgin_stretch(double gamma, double p)
{
  /* λ0 = c + 1/max(c,1)² lies right of the root */
  double c = 3.0 * p / gamma;
  double cm = c > 1.0 ? c : 1.0;
  return virgin_descent(c, c + 1.0 / (cm * cm));
}

/* The same root from a nearby guess (the last λ of a shot, moved along its
 * slope): two or three steps instead of five to eight.  A guess left of the
 * root but right of 2c/3, where the cubic rises and is convex, is first
 * taken across it by one Newton step. */
static double virgin_stretch_near(double gamma, double p, double guess)
{
  double c = 3.0 * p / gamma;
  if (!(guess > 2.0 * c / 3.0) || !(guess > 0.0) || !isfinite(guess)) return balloon_virgin_stretch(gamma, p);
  double l = guess, phi = l * l * (l - c) - 1.0;
  if (phi < 0.0) l -= phi / (l * (3.0 * l - 2.0 * c));
  return virgin_descent(c, l);
}

balloon_eyelet_stretch balloon_eyelet_stretch_of(double gamma, double pe)
{
  balloon_eyelet_stretch e;
  e.lambda_e = balloon_virgin_stretch(gamma, pe);
  double slope = virgin_slope(gamma, e.lambda_e);
  e.dpe = 1.0 / slope;
  e.dgamma = -(e.lambda_e - 1.0 / (e.lambda_e * e.lambda_e)) / (3.0 * slope);
  return e;
}

static void virgin_derivatives(const balloon_material *m, double l, balloon_stretch *out)
{
  double slope = virgin_slope(m->gamma, l);
  out->lambda = l;
  out->dp = 1.0 / slope;
  out->dgamma = -(l - 1.0 / (l * l)) / (3.0 * slope);
  out->db = 0.0;
  out->dLambda = 0.0;
}

/* Derivatives on the softened side from D = 2uG' + bGθ' (see docs/model.md):
 * ∂λ/∂p = 2u/(F D), ∂λ/∂γ = −2uG/(γD), ∂λ/∂b = 2u²G/D, ∂λ/∂Λ = bGΘ'/D. */
static void softened_derivatives(const balloon_material *m, double l, double th,
                                 double u, balloon_stretch *out)
{
  double G = virgin_tension(m->gamma, l);
  double D = 2.0 * u * virgin_slope(m->gamma, l) + m->b * G * dtheta_of(l, th);
  if (!(D > 0.0)) {            /* u = 0 with b = 0: exactly at Λ, virgin */
    virgin_derivatives(m, l, out);
    return;
  }
  double F = exp(-m->b * u);
  out->lambda = l;
  out->dp = 2.0 * u / (F * D);
  out->dgamma = -2.0 * u * G / (m->gamma * D);
  out->db = 2.0 * u * u * G / D;
  out->dLambda = m->b * G * m->dTheta / D;
}

int balloon_stretch_of(const balloon_material *m, double p, double guess,
                       balloon_stretch *out)
{
  if (!(p > 0.0) || !isfinite(p))
    return BALLOON_ESLACK;

  double L = m->Lambda;
  if (p >= m->p_Lambda || m->b == 0.0) {
    /* the virgin law alone takes the warm start; with softening the
     * virgin side meets the kink at Λ, where which side λ falls on
     * decides the derivatives, and λ must not depend on the guess by an ulp */
    double l = m->b == 0.0 ? virgin_stretch_near(m->gamma, p, guess) : balloon_virgin_stretch(m->gamma, p);
    if (l < L && m->want_db) {
      double th = theta_of(l);
      softened_derivatives(m, l, th, sqrt((L - l) * gap_ratio(m, l, th)), out);
    } else {
      virgin_derivatives(m, l, out);
    }
    return BALLOON_OK;
  }

  /* Softened side, warm start away from Λ (the common case inside a shot):
   * there λ is well conditioned and Newton in λ itself converges in two or
   * three steps from the last λ; anything unusual falls through to the
   * bracketed iteration in w below. */
  const double lnp = log(p);
  if (guess > 1.0 && L - guess > 1e-2 * L) {
    double l = guess;
    for (int it = 0; it < 8; it++) {
      double th = theta_of(l), u = sqrt((L - l) * gap_ratio(m, l, th));
      double G = virgin_tension(m->gamma, l);
      double f = log(G) - m->b * u - lnp;
      double df = virgin_slope(m->gamma, l) / G + m->b * dtheta_of(l, th) / (2.0 * u);
      double step = f / df, next = l - step;
      if (!(next > 1.0 && L - next > 1e-3 * L)) break;    /* leave it to the bracket */
      l = next;
      /* quadratic convergence: after a step of 1e-9 l the next would be
       * ~1e-18 l (f''/f' is O(1) this far from Λ), below an ulp */
      if (fabs(step) <= 1e-9 * l) {
        th = theta_of(l);
        softened_derivatives(m, l, th, sqrt((L - l) * gap_ratio(m, l, th)), out);
        return BALLOON_OK;
      }
    }
  }

  /* Softened side: f(w) = ln G(Λ − w²) − b w √Q − ln p, decreasing in w,
   * f(0) = ln(p_Λ/p) > 0 and f(√(Λ − λ_virgin)) ≤ 0 because F ≤ 1. */
  double lv = balloon_virgin_stretch(m->gamma, p);
  double whi = sqrt(L - lv), wlo = 0.0;
  double w;
  if (guess > lv && guess < L)
    w = sqrt(L - guess);
  else
    w = log(m->p_Lambda / p) / (m->b * sqrt(m->dTheta));
  if (!(w > wlo && w < whi)) w = 0.5 * (wlo + whi);

  double l = L - w * w, th = theta_of(l), Q = gap_ratio(m, l, th);
  for (int it = 0; it < 100; it++) {
    double sQ = sqrt(Q);
    double G = virgin_tension(m->gamma, l);
    double f = log(G) - m->b * w * sQ - lnp;
    if (f == 0.0) break;
    if (f > 0.0) wlo = w; else whi = w;
    double df = -2.0 * w * virgin_slope(m->gamma, l) / G
              - m->b * (sQ - w * w * gap_ratio_slope(m, l, th, Q) / sQ);
    double next = w - f / df;
    if (!(next > wlo && next < whi)) next = 0.5 * (wlo + whi);
    double dl = fabs(next * next - w * w);
    w = next;
    l = L - w * w;
    th = theta_of(l);
    Q = gap_ratio(m, l, th);
    if (dl <= 2.0 * DBL_EPSILON * L || whi - wlo <= DBL_EPSILON * whi) break;
  }
  double u = w * sqrt(Q);
  if (L - l > 1e-3 * L) {
    /* Away from Λ the stretch itself is well conditioned: one Newton step
     * in λ recovers the digits that λ = Λ − w² rounds away. */
    double G = virgin_tension(m->gamma, l);
    double f = log(G) - m->b * u - lnp;
    double df = virgin_slope(m->gamma, l) / G + m->b * dtheta_of(l, th) / (2.0 * u);
    double polished = l - f / df;
    if (polished >= lv && polished < L) {
      l = polished;
      th = theta_of(l);
      u = sqrt((L - l) * gap_ratio(m, l, th));
    }
  }
  softened_derivatives(m, l, th, u, out);
  return BALLOON_OK;
}

/* 10-point Gauss–Legendre on [−1, 1] (nodes ±x_i, weights ω_i). */
static const double gl_x[5] = {0.1488743389816312108848260, 0.4333953941292471907992659,
                               0.6794095682990244062343274, 0.8650633666889845107320967,
                               0.9739065285171717200779640};
static const double gl_w[5] = {0.2955242247147528701738930, 0.2692667193099963550912269,
                               0.2190863625159820439955349, 0.1494513491505805931457763,
                               0.0666713443086881375935688};

/* ∫ p(Λ − w²) 2w dw over [w0, w1], composite Gauss–Legendre. */
static double softened_work(const balloon_material *m, double w0, double w1)
{
  enum { PANELS = 8 };
  double sum = 0.0, hpanel = (w1 - w0) / PANELS;
  for (int k = 0; k < PANELS; k++) {
    double mid = w0 + (k + 0.5) * hpanel, half = 0.5 * hpanel;
    for (int i = 0; i < 5; i++)
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        double w = mid + sgn * half * gl_x[i];
        sum += gl_w[i] * half * balloon_tension(m, m->Lambda - w * w) * 2.0 * w;
      }
  }
  return sum;
}

static double virgin_work(double gamma, double lo, double hi)
{
  /* (γ/3)[λ²/2 + 1/λ] between lo and hi, arranged to keep digits */
  return gamma / 3.0 * ((hi - lo) * (hi + lo) / 2.0 + (lo - hi) / (lo * hi));
}

double balloon_tension_work(const balloon_material *m, double lo, double hi)
{
  if (hi < lo) return -balloon_tension_work(m, hi, lo);
  double L = m->Lambda;
  if (m->b == 0.0 || lo >= L)
    return virgin_work(m->gamma, lo, hi);
  double top = hi < L ? hi : L;       /* softened part is [lo, top] */
  double W = softened_work(m, sqrt(L - top), sqrt(L - lo));
  if (hi > L) W += virgin_work(m->gamma, L, hi);
  return W;
}

static double d2theta_of(double l, double th)
{
  double d = dtheta_of(l, th);
  return (6.0 * l * l + 6.0 / (l * l * l * l) - d * d) / th;
}

static double virgin_curvature(double gamma, double l) { return -2.0 * gamma / (l * l * l * l); }

balloon_stretch2 balloon_stretch_second(const balloon_material *m, const balloon_stretch *st)
{
  balloon_stretch2 r = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const double l = st->lambda, L = m->Lambda;
  const double G1 = virgin_slope(m->gamma, l), G2 = virgin_curvature(m->gamma, l);
  /* virgin (and at b = 0 without b-derivatives asked for: the law is then
   * virgin, and so are its p-derivatives) */
  if (l >= L || (m->b == 0.0 && !m->want_db)) {
    r.pp = -G2 / (G1 * G1 * G1);      /* G(λ) = p */
    return r;
  }
  /* E1 = ln G(λ) − b u − ln p, E2 = u² − Θ(Λ) + θ(λ); z = (λ, u) */
  const double G = virgin_tension(m->gamma, l), th = theta_of(l);
  const double u = sqrt((L - l) * gap_ratio(m, l, th));
  const double a1 = G1 / G, t1 = dtheta_of(l, th), t2 = d2theta_of(l, th);
  const double E1ll = (G2 * G - G1 * G1) / (G * G);
  const double det = 2.0 * u * a1 + m->b * t1;
  const double p = G * exp(-m->b * u);
  /* first derivatives of (λ, u) in p and Λ */
  const double lp = 2.0 * u / (p * det), up = -t1 / (p * det);
  const double lL = m->b * m->dTheta / det, uL = a1 * m->dTheta / det;
  const double T2 = d2theta_of(L, m->Theta);
  /* z_ξξ' = −E_z⁻¹ [E_zz(z_ξ, z_ξ') + E_ξξ'],  E_z⁻¹ = [[2u, b], [−θ', a1]] / det */
  double r1, r2;
  r1 = E1ll * lp * lp + 1.0 / (p * p);
  r2 = t2 * lp * lp + 2.0 * up * up;
  r.pp = -(2.0 * u * r1 + m->b * r2) / det;
  r1 = E1ll * lp * lL;
  r2 = t2 * lp * lL + 2.0 * up * uL;
  r.pL = -(2.0 * u * r1 + m->b * r2) / det;
  r1 = E1ll * lL * lL;
  r2 = t2 * lL * lL + 2.0 * uL * uL - T2;
  r.LL = -(2.0 * u * r1 + m->b * r2) / det;
  /* in b: E1_b = −u, ∂E1_u/∂b = −1, nothing else */
  const double lb = 2.0 * u * u / det, ub = -t1 * u / det;
  r1 = E1ll * lp * lb - up;
  r2 = t2 * lp * lb + 2.0 * up * ub;
  r.pb = -(2.0 * u * r1 + m->b * r2) / det;
  r1 = E1ll * lb * lb - 2.0 * ub;
  r2 = t2 * lb * lb + 2.0 * ub * ub;
  r.bb = -(2.0 * u * r1 + m->b * r2) / det;
  r1 = E1ll * lb * lL - uL;
  r2 = t2 * lb * lL + 2.0 * ub * uL;
  r.bL = -(2.0 * u * r1 + m->b * r2) / det;
  return r;
}

double balloon_eyelet_stretch_second(double gamma, double pe)
{
  double l = balloon_virgin_stretch(gamma, pe), G1 = virgin_slope(gamma, l);
  return -virgin_curvature(gamma, l) / (G1 * G1 * G1);
}
