/* motion.h — the string in motion: docs/model.md's equation of motion in the
 * rotating frame by the method of lines (docs/motion.md).
 *
 * The string is cut into N elements of reference length l0/N; its N − 1
 * interior nodes carry positions and velocities (6 states each), the
 * eyelets are prescribed.  Node i moves by
 *   r̈_i = (T_{i+1} − T_i)/h − 2 e_z × ṙ_i + (x_i, y_i, 0) − D_i,
 * T_e = p(λ_e) (r_e − r_{e−1})/|r_e − r_{e−1}|, λ_e = |r_e − r_{e−1}|/h (the
 * string slack, p = 0, below λ = 1), D_i the normal drag with r' = (r_{i+1}
 * − r_{i−1})/(2h) and the velocity relative to still air ṙ_i + e_z × r_i:
 * second order in h = l0/N.  Without drag the discrete energy
 *   E = Σ_i h (½|ṙ_i|² − ½ρ_i²) + Σ_e h W(λ_e)
 * is an exact invariant of the semi-discrete system (the Coriolis force
 * does no work).  CVODE integrates it by BDF with the exact Jacobian, sparse
 * (block tridiagonal), factored by KLU (or dense LU, for comparison).
 *
 * The fixed eyelet's height and the string's length may follow linear
 * ramps in time; a length ramp rescales every element alike (the string's
 * reference length changes uniformly: a slow ramp passes through the
 * steady balloons of each length, which is what a hysteresis loop needs;
 * it is not a string fed through the eyelet).  The law's Λ is the
 * starting model's, held during the motion; with softening and Λ = λ_e it
 * is the discrete string's own eyelet stretch, its first element's at the
 * discrete steady state (λ_e + O(h²)), found with it. */
#ifndef BALLOON_MOTION_H
#define BALLOON_MOTION_H

#include <stddef.h>

#include "balloon/model.h"
#include "balloon/shoot.h"
#include "balloon/solve.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { BALLOON_MOTION_KLU, BALLOON_MOTION_DENSE } balloon_motion_solver;

typedef struct {
  int elements;             /* N (4..100000) [200] */
  double rtol, atol;        /* CVODE's [1e-6; atol 0: the rtol, positions being O(1)] */
  balloon_motion_solver solver;   /* [KLU] */
  int max_order;            /* BDF's (1..5) [2: A-stable; the string's modes are undamped] */
  int history;              /* with softening, each element's Λ the largest stretch it has seen
                               (the Mullins effect in motion; raised after every step) [0: held] */
  /* linear ramps from t = 0 to ramp_time (0: none): the fixed eyelet's
   * height h and the string's length l0 from their starting values */
  double h_to, l0_to, ramp_time;
  int ramp_h, ramp_l0;
  int events;               /* locate events in time by CVODE's root finding (below) [0: off] */
} balloon_motion_opts;

balloon_motion_opts balloon_motion_defaults(void);

typedef struct balloon_motion balloon_motion;

/* The string of model m (copied) at rest in the discrete steady state
 * nearest the steady balloon shot (solved by Newton on the discrete
 * equations from the shot's positions at the nodes).  NULL with *status
 * set on failure (BALLOON_EINVAL, BALLOON_ENOMEM, BALLOON_ENOCONV). */
balloon_motion *balloon_motion_create(const balloon_model *m, const balloon_shot *steady, const balloon_motion_opts *o,
                                      int *status);
void balloon_motion_free(balloon_motion *mo);

/* Nodes N + 1, and the reference arclength of node i. */
int balloon_motion_nodes(const balloon_motion *mo);
double balloon_motion_s(const balloon_motion *mo, int i);

/* The state: positions (N + 1) × 3 of every node (the eyelets included)
 * and velocities (the eyelets' zero), at the current time. */
void balloon_motion_positions(const balloon_motion *mo, double *r);
void balloon_motion_velocities(const balloon_motion *mo, double *v);

/* Add dr_i and dv_i ((N + 1) × 3, the eyelets' ignored) to the state and
 * restart the integrator there.  BALLOON_EINVAL (the state unchanged)
 * when the result is not finite, or slackens or inverts an element
 * (stretch ≤ 1). */
int balloon_motion_disturb(balloon_motion *mo, const double *dr, const double *dv);

/* A disturbance given as a shape: n points s[0] < … < s[n−1] spanning
 * the steady string's [0, l0] (to 1e-6 l0) and the columns dx, dy, dz, vx,
 * vy, vz there (cols[c] NULL: zero), linear between the points, sampled
 * at the nodes and scaled to a largest displacement of |A| (or, with no
 * displacement, a largest velocity), then added as balloon_motion_disturb
 * does.  BALLOON_OK; BALLOON_EINVAL with *why (static text) for s not over
 * the string or a shape zero at every node; BALLOON_ENOMEM;
 * BALLOON_EINTEGRATE when the integrator does not restart. */
int balloon_motion_disturb_shape(balloon_motion *mo, double l0, size_t n, const double *s, const double *const cols[6],
                                 double A, const char **why);

/* A shape's column v (NULL: 0) at x, linear between the n points s
 * (increasing); the end values beyond them.  Finite for finite input. */
double balloon_shape_at(size_t n, const double *s, const double *v, double x);

/* Add A times a mode of the steady balloon shot (s's model, the motion's
 * start: `balloon stability`'s leading mode, the one that grows fastest,
 * else the lowest; mode ≥ 0 picks by index among the lowest 8) to the
 * state: the displacement A Re φ(s_i) (max |φ| = 1, cubic interpolation
 * between its 128-point collocation), the velocity A Re(σ φ(s_i)); its
 * σ into *re, *im (if not NULL).  BALLOON_OK, the spectrum's status, or
 * BALLOON_EINVAL for a mode index past the modes the spectrum returned. */
int balloon_motion_disturb_mode(balloon_motion *mo, balloon_solver *s, const balloon_shot *shot, double A, int mode,
                                double *re, double *im);

/* Integrate to t (> the current time).  BALLOON_OK, or BALLOON_EINTEGRATE
 * (the time reached is then the current one), also when the state leaves
 * the finite numbers. */
int balloon_motion_advance(balloon_motion *mo, double t);

typedef struct {
  double t;
  double pe;                /* the tension at the fixed eyelet (second-order extrapolation) */
  double r_max;             /* the largest distance from the axis */
  double lambda_max;        /* the largest element stretch */
  double energy;            /* E above, W each element's own law (with drag or history it decays) */
  int axis_crossings;       /* planar-like: interior minima of ρ below 1/2 */
  double distance;          /* max_i |r_i − r_i(0)|: from the starting balloon */
  double h, l0;             /* the eyelet height and the length now */
  double Lambda_max;        /* the largest element Λ (history: the largest stretch seen) */
  double front;             /* history: the largest s of an element whose Λ has grown (0: none) */
  long steps, jacobians;    /* CVODE's steps and Jacobian evaluations so far */
} balloon_motion_info;

void balloon_motion_info_of(const balloon_motion *mo, balloon_motion_info *info);

/* Events (motion.c), located with opts.events:
 *   BALLOON_EVENT_AXIS: the string passes through the axis (a segment's
 *     projection on the x–y plane sweeps over the origin): the root of
 *     x_{e−1} y_e − y_{e−1} x_e with the origin between the two ends;
 *   BALLOON_EVENT_LOOPS: the loop count (balloon_motion_info's
 *     axis_crossings) changes: located at the root of ρ_i − 1/2 that
 *     changes it.  A change no root explains (a new minimum of ρ growing
 *     below 1/2 between nodes), and without opts.events every change, is
 *     recorded unlocated, at the end of the advance it was seen in
 *     (t_from: its start).
 * Located times are CVODE's roots of the dense output: the integration's
 * accuracy.  Every event since the start is kept, in the order of time. */
typedef enum { BALLOON_EVENT_AXIS, BALLOON_EVENT_LOOPS } balloon_motion_event_kind;

typedef struct {
  balloon_motion_event_kind kind;
  double t;                 /* located: the root; else the advance's end */
  int located;
  double t_from;            /* unlocated: the advance's start (the change lies in (t_from, t]) */
  double s;                 /* AXIS: the reference arclength of the point on the axis; LOOPS: of the node at ρ = 1/2 */
  double r[3];              /* that point at t (AXIS: x, y at the root's accuracy of 0) */
  int loops_before, loops_after;   /* the loop count before and after (AXIS: the same, unless it also changes) */
} balloon_motion_event;

const char *balloon_motion_event_kind_name(balloon_motion_event_kind kind);   /* "axis", "loops" */
int balloon_motion_event_count(const balloon_motion *mo);
const balloon_motion_event *balloon_motion_event_at(const balloon_motion *mo, int k);   /* NULL outside 0..count−1 */

/* Element e's Λ (1..N): the start's, or with history the largest stretch
 * it has seen since. */
double balloon_motion_Lambda(const balloon_motion *mo, int e);

/* The right-hand side and its exact Jacobian (dense, n × n column-major,
 * n = 6(N − 1)) at time t and state y: for the tests against differences. */
int balloon_motion_states(const balloon_motion *mo);
int balloon_motion_rhs(balloon_motion *mo, double t, const double *y, double *ydot);
int balloon_motion_jacobian(balloon_motion *mo, double t, const double *y, double *J);
/* the current state vector (n) */
const double *balloon_motion_state(const balloon_motion *mo);

#ifdef __cplusplus
}
#endif

#endif
