/* model.h — one balloon scene's physical parameters (docs/model.md), in one struct.
 *
 * A parameter travels from the command line or a scene file into this
 * struct and from here into the right-hand side: nothing copies it.  The
 * scene decides the model: no drag means the planar 4-state system; b = 0
 * means the softening law is never evaluated. */
#ifndef BALLOON_MODEL_H
#define BALLOON_MODEL_H

#include <stdbool.h>

#include "balloon/material.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  BALLOON_LAMBDA_FIXED,  /* Λ is a number */
  BALLOON_LAMBDA_EYELET  /* Λ = λ_e: preconditioned to its own eyelet stretch */
} balloon_lambda_mode;

typedef enum {
  BALLOON_KIND_AUTO,     /* planar when d_n = 0, drag otherwise */
  BALLOON_KIND_PLANAR,   /* 4 states (x, z, Tx, Tz); requires d_n = 0 */
  BALLOON_KIND_DRAG      /* 6 states (x, y, z, Tx, Ty, Tz) */
} balloon_kind;

typedef struct {
  double gamma;                    /* γ = Y/(ρ a² Ω²), > 0 */
  double h;                        /* eyelet height H/a, > 0 */
  double dn;                       /* drag coefficient d_n ≥ 0 */
  double b;                        /* softening b ≥ 0 */
  balloon_lambda_mode lambda_mode;
  double Lambda;                   /* Λ ≥ 1 when lambda_mode is FIXED */
  balloon_kind kind;               /* requested; see balloon_model_planar */
  double eyelet_radius;            /* radius of the rotating eyelet, units of a (1; ≥ 0) */
} balloon_model;

/* The eyelet stretch past which a branch is taken to run off to unbounded
 * tension: λ_e > 30, ten times the model's range (trace, folds and the
 * strategies stop there). */
#define BALLOON_LAMBDA_RUNAWAY 30.0

/* The defaults of `balloon solve`: γ = 33, h = 10, d_n = 0, b = 0, Λ = λ_e,
 * eyelet radius 1. */
void balloon_model_default(balloon_model *m);

/* BALLOON_OK, or BALLOON_EINVAL with *why naming the parameter at fault. */
int balloon_model_check(const balloon_model *m, const char **why);

/* Whether shots use the planar system. */
bool balloon_model_planar(const balloon_model *m);

/* Number of ODE states: 4 planar, 6 with drag. */
int balloon_model_states(const balloon_model *m);

/* The material seen by a shot with eyelet tension pe (Λ resolved). */
balloon_material balloon_model_material(const balloon_model *m, double pe);

/* λ_e for eyelet tension pe (equals the virgin stretch when Λ = λ_e). */
double balloon_model_eyelet_stretch(const balloon_model *m, double pe);

/* The size of a shot's end-position error in units of the integration
 * tolerance: about rtol times the deformed length λ_e l0 of the string
 * (hundreds at high stretch), as max(1, λ_e l0 / 10); 1 where p_e or l0
 * is not positive.  Newton's tolerances on the shooting residual scale
 * with it (solve, multiple shooting, the curves). */
double balloon_model_residual_scale(const balloon_model *m, double pe, double l0);

/* The least eyelet tension any balloon can have, from the first integral
 * (docs/model.md; drag included): Φ(λ) = λ p(λ) − ∫₁^λ p grows with λ from
 * Φ(1) = 0, and Φ(λ) = Φ(λ_e) − ρ²/2 along the string, so the rotating
 * eyelet at ρ = ρ_e is reached with p ≥ 0 only if Φ(λ_e) ≥ ρ_e²/2.
 * 0 for an eyelet on the axis. */
double balloon_model_pe_min(const balloon_model *m);

/* A lower estimate of how often a balloon with eyelet tension pe crosses
 * the axis: the string is at least h/λ_e long, and a loop of it at most
 * about π√p_e (the zeros of x'' + (λ/p) x = 0 with λ ≥ 1, p ≤ p_e, by
 * Sturm comparison). */
double balloon_model_crossings_min(const balloon_model *m, double pe);

#ifdef __cplusplus
}
#endif

#endif
