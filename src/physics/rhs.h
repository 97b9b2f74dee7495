/* rhs.h — the balloon right-hand sides and their directional derivatives
 * (internal to src/).
 *
 * Planar state  y = (x, z, Tx, Tz):        r' = λ T/p,  T' = (−x, 0).
 * Drag state    y = (x, y, z, Tx, Ty, Tz): r' = λ T/p,
 *               T' = −(x, y, 0) + (d_n/(16λ³)) |n| n,
 *               n = λ² v − (r'·v) r',  v = (−y, x, 0).
 * A sensitivity S = ∂y/∂q obeys S' = (∂f/∂y) S + ∂f/∂q.  Both terms come
 * from one directional derivative: the parametric part enters only
 * through λ_q = ∂λ/∂q at fixed p (and, for q = d_n, the drag's own
 * factor), so one routine serves every q, both CVODES sensitivity
 * methods, and the finite-difference tests. */
#ifndef BALLOON_RHS_H
#define BALLOON_RHS_H

#include <stdbool.h>

#include "balloon/material.h"
#include "balloon/model.h"

/* A direction in the model's parameters (γ, b, Λ, d_n): how a sensitivity
 * column's parameter enters at fixed p, λ_q = gamma·∂λ/∂γ + b·∂λ/∂b +
 * Lambda·∂λ/∂Λ plus dn times the explicit ∂(drag)/∂d_n, and a second
 * derivative's direction in them.  With Λ = λ_e, Λ depends on p_e and γ,
 * which puts a Lambda coefficient on those columns. */
typedef struct {
  double gamma, b, Lambda;
  double dn;             /* coefficient of the explicit ∂(drag)/∂d_n */
} balloon_param_dir;

/* Everything about one state that f and its derivatives share. */
typedef struct {
  double p, t[3];        /* |T| and T/|T| (planar: t = (tx, 0, tz)) */
  balloon_stretch st;    /* λ and its derivatives at this p */
  double w[3];           /* r' = λ t */
  double v[3], n[3];     /* drag only: v = e_z × r and the normal vector n */
  double nn, c, D[3];    /* |n|, d_n/(16λ³), drag force c|n|n */
} balloon_local;

typedef struct {
  const balloon_model *model;
  balloon_material mat;  /* Λ resolved for the current shot */
  double lambda_guess;   /* last λ, a warm start for the inverse law (0: none) */
  double p_guess, dp_guess;   /* its p and ∂λ/∂p: the start λ + ∂λ/∂p Δp */
} balloon_rhs;

/* f(y) into ydot (may be NULL) and the shared local quantities. */
int balloon_rhs_eval(balloon_rhs *rhs, const double *y, balloon_local *loc, double *ydot);

/* (∂f/∂y) S + ∂f/∂q into dS, for the term describing q. */
void balloon_rhs_direction(const balloon_rhs *rhs, const balloon_local *loc,
                           const double *y, const double *S,
                           const balloon_param_dir *q, double *dS);

/* The second directional derivative D²f[(a, a_q), (b, b_q)] of f in the
 * state and in the parameters Λ, γ, d_n and b.  The law depends on p and γ
 * only through p/γ (G ∝ γ), so its γ-derivatives follow from its
 * p-derivatives; the drag is linear in d_n.
 * Symmetric in a and b.  For locating folds by Newton. */
void balloon_rhs_second(const balloon_rhs *rhs, const balloon_local *loc, const double *y,
                        const double *a, balloon_param_dir a_q, const double *b, balloon_param_dir b_q,
                        double *out);

/* The state's layout: the position r and the tension vector T of a
 * state y of n = 4 (planar: x, z, Tx, Tz) or 6 (drag: x, y, z, Tx, Ty, Tz)
 * components; y below is never longer than BALLOON_MAX_STATES. */
enum { BALLOON_MAX_STATES = 6 };
void balloon_state_to_space(int n, const double *y, double *r, double *T);

#endif
