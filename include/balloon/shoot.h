/* shoot.h — one shot: integrate the balloon ODEs from the fixed eyelet.
 *
 * A shot starts at r(0) = (0, 0, h) with tension vector
 *   T(0) = p_e (sin α cos β, sin α sin β, −cos α)
 * (α from the downward vertical, β the azimuth; β = 0 when planar) and
 * integrates r' = λ(|T|) T/|T|, T' = −(x, y, 0) + drag to s = l0.  On
 * request it also integrates the forward sensitivities of the end state
 * with respect to any of p_e, α, β, γ, h, d_n, b, Λ (each costs about one
 * more integration, so ask only for what the task needs); ∂r(l0)/∂l0 is
 * r'(l0) and comes free.  The shooter is one opaque handle with a life
 * cycle: create, set tolerances, shoot any number of times, free. */
#ifndef BALLOON_SHOOT_H
#define BALLOON_SHOOT_H

#include "balloon/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double pe;     /* eyelet tension p_e = p(0) */
  double alpha;  /* angle of T(0) from −e_z, radians */
  double beta;   /* azimuth of T(0), radians (0 when planar) */
  double l0;     /* undeformed length: the shot ends at s = l0 */
} balloon_shot;

/* The quantities a balloon depends on, in one enumeration: the shot's
 * launch (p_e, α, β), the model's parameters a shot can be differentiated
 * by (γ, h, d_n, b, Λ), and the eyelet radius, which moves only the
 * shooting target.  Shots take sensitivities by the first BALLOON_NSENS
 * (BALLOON_SENS_BIT); a curve continues a model parameter, BALLOON_GAMMA
 * to BALLOON_EYELET_RADIUS, or none (BALLOON_NONE). */
typedef enum {
  BALLOON_NONE = -1,
  BALLOON_PE, BALLOON_ALPHA, BALLOON_BETA,
  BALLOON_GAMMA, BALLOON_H, BALLOON_DN, BALLOON_B, BALLOON_LAMBDA,
  BALLOON_EYELET_RADIUS
} balloon_param;

/* the quantities a shot differentiates by: BALLOON_PE … BALLOON_LAMBDA */
#define BALLOON_NSENS ((int)BALLOON_EYELET_RADIUS)

#define BALLOON_SENS_BIT(q) (1u << (q))

/* How a shot and its sensitivities are computed (docs/model.md compares
 * them). */
typedef enum {
  BALLOON_SENS_VARIATIONAL, /* variational equations appended to the state */
  BALLOON_SENS_CVODES,      /* CVODES's forward-sensitivity module */
  BALLOON_SENS_QUADRATURE,  /* drag-free (planar) models only: no ODE, two
                               quadratures of the first integral in the phase
                               along the loop, the derivatives carried through
                               them exactly (src/steady/shoot_quadrature.c); second-order
                               shots and segments integrate the variational
                               equations; a model with drag gives BALLOON_EINVAL */
  BALLOON_SENS_AUTO         /* each shot by quadrature when the model is planar,
                               else (and should the quadrature not converge: a
                               near-singular integrand, docs/model.md) variational */
} balloon_sens_method;


/* The integration formula: Adams (fixed-point iteration; the default, the
 * problem is not stiff) or BDF (Newton with a dense linear solver and the
 * analytic Jacobian; for comparison and for stiff extremes). */
typedef enum { BALLOON_ADAMS, BALLOON_BDF } balloon_integrator;

typedef struct {
  double r[3], T[3];               /* state at the end of the shot */
  double slope[3];                 /* r'(s_end) = ∂r(l0)/∂l0 */
  double dr[BALLOON_NSENS][3];     /* ∂r(l0)/∂q for each q asked for */
  double s_end;                    /* where the shot ended */
  long steps;                      /* integrator steps taken */
} balloon_shot_result;

/* One point along a sampled shot. */
typedef enum {
  BALLOON_SAMPLE_GRID,     /* a point of the uniform s grid (first: s = 0, last: s = l0) */
  BALLOON_SAMPLE_RHO_MIN,  /* interior minimum of ρ = √(x² + y²) */
  BALLOON_SAMPLE_RHO_MAX,  /* interior maximum of ρ */
  BALLOON_SAMPLE_AXIS,     /* x changes sign (planar only): the string crosses the axis */
  BALLOON_SAMPLE_KINK      /* the stretch crosses Λ, the law's kink (balloon_shoot_at only) */
} balloon_sample_kind;

typedef struct {
  double s, r[3], T[3], p, lambda;
  balloon_sample_kind kind;
} balloon_sample;

typedef int (*balloon_sample_fn)(void *ctx, const balloon_sample *sample);

typedef struct balloon_shooter balloon_shooter;

/* The model is read at every shot, not copied: change it between shots
 * (continuation in γ, say) and the next shot sees the change. */
balloon_shooter *balloon_shooter_create(const balloon_model *m, balloon_sens_method method);
void balloon_shooter_free(balloon_shooter *sh);

/* The setters return BALLOON_OK, or BALLOON_EINVAL (and change nothing)
 * for a value out of range. */
int balloon_shooter_set_integrator(balloon_shooter *sh, balloon_integrator integrator);
balloon_integrator balloon_shooter_integrator(const balloon_shooter *sh);
const char *balloon_integrator_name(balloon_integrator integrator);

/* The variable a shot steps in: the arclength s (a new shooter's), or the
 * tension clock τ, dτ = (p_e/p) ds (a solver's, balloon_solver_create):
 * steps in τ are short in s where the tension is low and the string turns
 * fastest (near the balloon's widest point), which spreads the integration
 * error evenly along the string; at equal rtol a tension-clock shot lands
 * up to several times closer to the exact end state (docs/model.md).
 * Adams only, with variational first-order sensitivities or none;
 * segments, second-order shots, BDF and the cvodes method step in s. */
typedef enum { BALLOON_CLOCK_ARCLENGTH, BALLOON_CLOCK_TENSION } balloon_clock;
int balloon_shooter_set_clock(balloon_shooter *sh, balloon_clock clock);
balloon_clock balloon_shooter_clock(const balloon_shooter *sh);
const char *balloon_clock_name(balloon_clock clock);   /* "tension" or "s" */

/* The quadrature method's Chebyshev intervals per piece of the quarter
 * loop: 2..128, or 0 (the default) to double them from 8 until the
 * interpolants' coefficients fall below rtol/10 (at least 2e-15). */
int balloon_shooter_set_quadrature_nodes(balloon_shooter *sh, int nodes);
int balloon_shooter_quadrature_nodes(const balloon_shooter *sh);

/* The shots of the quadrature method, and of the auto method those that
 * fell back to the variational equations, since creation. */
void balloon_shooter_quadrature_counts(const balloon_shooter *sh, long *quadrature, long *fallbacks);

/* What the shots of a method on model m are: "quadrature" or "shooting". */
const char *balloon_sens_method_kind(balloon_sens_method method, const balloon_model *m);

/* Integrator tolerances (defaults rtol = 1e-8, atol = 1e-10): 0 < rtol < 1, atol > 0. */
int balloon_shooter_set_tolerances(balloon_shooter *sh, double rtol, double atol);

/* Integrate to s = shot->l0, with sensitivities for each bit in sens_mask. */
int balloon_shoot(balloon_shooter *sh, const balloon_shot *shot, unsigned sens_mask,
                  balloon_shot_result *out);

/* Second-order shot along v = (v_pe, v_α, v_β, v_q) (v_β ignored when
 * planar; v_q when there is no q): besides the first-order end
 * sensitivities, z[j] = ∂/∂p_j (Σ_i v_i ∂r(l0)/∂p_i) and the s-derivatives
 * at l0 that second derivatives in l0 need: sdot[j] = d/ds ∂r/∂p_j,
 * svdot = d/ds Σ v_i ∂r/∂p_i, fdot = r''.  p = (p_e, α, β, q), q a model
 * parameter the shot is also differentiated by: BALLOON_H, BALLOON_GAMMA,
 * BALLOON_DN (with drag), BALLOON_B, or BALLOON_LAMBDA when Λ is a number; BALLOON_PE (the zero value)
 * means none.  For locating folds by Newton.  Variational method only. */
typedef struct {
  double v[4];
  balloon_param q;
  double z[4][3], sdot[4][3], svdot[3], fdot[3];
} balloon_shot_second;
int balloon_shoot_second(balloon_shooter *sh, const balloon_shot *shot, balloon_shot_second *second,
                         balloon_shot_result *out);

/* Integrate until z falls to 0 (no sensitivities), at most to s = shot->l0.
 * BALLOON_ENOTFOUND when z stays positive. out->s_end is where z = 0. */
int balloon_shoot_to_ground(balloon_shooter *sh, const balloon_shot *shot,
                            balloon_shot_result *out);

/* Integrate to s = l0 and hand fn the state at n ≥ 2 uniform points and
 * at every extremum of ρ and axis crossing, in order of s.  A non-zero
 * return from fn stops the shot and is returned.  *l1 (if not NULL)
 * receives the deformed length ∫ λ ds, integrated under error control. */
int balloon_shoot_sampled(balloon_shooter *sh, const balloon_shot *shot, int n,
                          balloon_sample_fn fn, void *ctx, double *l1);

/* The same at the caller's n ≥ 2 points s[0] = 0 < s[1] < … < s[n−1] =
 * shot->l0 (BALLOON_EINVAL otherwise), each landed on under error
 * control, without the deformed length, and also where the stretch
 * crosses a fixed Λ (BALLOON_SAMPLE_KINK). */
int balloon_shoot_at(balloon_shooter *sh, const balloon_shot *shot, int n, const double *s,
                     balloon_sample_fn fn, void *ctx);

/* Multiple shooting's pieces (src/steady/multishoot.c).  The state vector y is
 * the model's own: (x, z, Tx, Tz) planar, (x, y, z, Tx, Ty, Tz) with drag. */

/* The launch state y(0) of a shot and its derivatives dy[k] = ∂y(0)/∂u_k
 * for u = (p_e, α, β).  Returns the state count n. */
int balloon_launch_state(const balloon_model *m, const balloon_shot *shot, double y[6], double dy[3][6]);

typedef struct {
  double y[6];         /* end state */
  double f[6];         /* y' at the end: ∂y(end)/∂(length) */
  double S[BALLOON_NSENS][6];   /* the sensitivity columns at the end */
  long steps;
} balloon_segment_result;

/* Integrate the state y0 over the given length of undeformed string, with
 * the material of eyelet tension pe, and ncols ≤ BALLOON_NSENS sensitivity
 * columns: column k starts at S0[k] and has ∂f/∂Λ · dLambda[k] as its
 * parametric term (dLambda NULL: none).  The identity as S0 gives the
 * state-transition matrix; S0 = ∂y0/∂q (with dLambda = dλ_e/dp_e for q =
 * p_e when Λ = λ_e) the derivatives of a shot by its launch.  The ODEs are
 * autonomous in s: a segment need not know where on the string it starts. */
int balloon_shoot_segment(balloon_shooter *sh, double pe, const double *y0, double length, int ncols,
                          const double (*S0)[6], const double *dLambda, balloon_segment_result *out);

/* Counters since creation: shots and integrator steps. */
void balloon_shooter_counts(const balloon_shooter *sh, long *shots, long *steps);

const char *balloon_sens_method_name(balloon_sens_method m);

#ifdef __cplusplus
}
#endif

#endif
