/* material.h — the string's constitutive law (docs/model.md, "The string and its law").
 *
 * Neo-Hookean tension with Zuniga–Beatty exponential stress softening:
 *   p(λ) = (γ/3)(λ − λ⁻²) F(λ),   F = exp(−b √(Θ − θ(λ))) for λ < Λ, else 1,
 *   θ(λ) = √(λ⁴ + 2λ⁻²),          Θ = θ(Λ).
 * The shooting equations need the inverse λ(p) and its derivatives with
 * respect to p and to the parameters γ, b, Λ; the first-integral check
 * needs the work W = ∫ p dλ.  Λ here is always a number: the case Λ = λ_e
 * is resolved by the caller (balloon_eyelet_stretch) before each shot. */
#ifndef BALLOON_MATERIAL_H
#define BALLOON_MATERIAL_H

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double gamma;    /* γ = Y/(ρ a² Ω²) */
  double b;        /* softening parameter b ≥ 0 */
  double Lambda;   /* Λ ≥ 1, maximum previous stretch */
  bool want_db;    /* compute ∂λ/∂b even where b = 0 (continuation in b) */
  /* derived by balloon_material_init */
  double Theta;    /* Θ = θ(Λ) */
  double dTheta;   /* θ'(Λ) */
  double p_Lambda; /* tension at λ = Λ, where the law has its kink */
} balloon_material;

/* The stretch at one tension and its first derivatives, all at fixed p
 * except dp.  Outside the softened range db = dLambda = 0. */
typedef struct {
  double lambda;   /* λ(p) */
  double dp;       /* ∂λ/∂p (→ 0 as p → p_Λ from below when b > 0) */
  double dgamma;   /* ∂λ/∂γ */
  double db;       /* ∂λ/∂b */
  double dLambda;  /* ∂λ/∂Λ (→ 1 as λ → Λ from below) */
} balloon_stretch;

void balloon_material_init(balloon_material *m, double gamma, double b,
                           double Lambda);

/* p(λ) for λ ≥ 1. */
double balloon_tension(const balloon_material *m, double lambda);

/* dp/dλ for λ ≥ 1: the virgin slope (γ/3)(1 + 2λ⁻³) at or above Λ; below
 * it F (G' + G b θ'/(2u)), u = √(Θ − θ), which grows without bound as
 * λ → Λ⁻ (the law's √ singularity): INFINITY at λ = Λ⁻ exactly. */
double balloon_tension_slope(const balloon_material *m, double lambda);

/* ∂p/∂Λ at fixed λ ≥ 1: 0 at or above Λ; below it −b p θ'(Λ)/(2u),
 * unbounded as λ → Λ⁻ like the slope (−INFINITY at λ = Λ⁻ exactly). */
double balloon_tension_dLambda(const balloon_material *m, double lambda);

/* λ(p) for p > 0, to round-off.  guess (≤ 0 for none) only speeds it up.
 * Returns BALLOON_OK, or BALLOON_ESLACK for p ≤ 0 or p not finite. */
int balloon_stretch_of(const balloon_material *m, double p, double guess,
                       balloon_stretch *out);

/* Second derivatives of λ(p; b, Λ) at fixed γ (for locating folds by
 * Newton, which needs the shot's second derivatives; those in γ follow
 * from these, λ depending on p/γ).  On the softened side they come from
 * differentiating the pair
 *   ln G(λ) − b u = ln p,   u² = Θ(Λ) − θ(λ)
 * in (λ, u), whose Jacobian stays regular at u = 0: no 1/u appears. */
typedef struct { double pp, pL, LL, pb, bb, bL; } balloon_stretch2;
balloon_stretch2 balloon_stretch_second(const balloon_material *m, const balloon_stretch *st);

/* d²λ_e/dp_e² for Λ = λ_e (the virgin law's). */
double balloon_eyelet_stretch_second(double gamma, double pe);

/* Virgin (b = 0) stretch: the root λ > 1 of λ³ − (3p/γ)λ² − 1 = 0.
 * With Λ = λ_e this is the eyelet stretch, since F(λ_e) = 1 there. */
double balloon_virgin_stretch(double gamma, double p);

/* The eyelet stretch for Λ = λ_e and its derivatives: λ_e = λ_virgin(p_e, γ). */
typedef struct { double lambda_e, dpe, dgamma; } balloon_eyelet_stretch;
balloon_eyelet_stretch balloon_eyelet_stretch_of(double gamma, double pe);

/* W = ∫_lo^hi p(ξ) dξ, exact on the virgin part, Gauss–Legendre in
 * w = √(Λ − ξ) on the softened part, where the integrand is smooth. */
double balloon_tension_work(const balloon_material *m, double lo, double hi);

#ifdef __cplusplus
}
#endif

#endif
