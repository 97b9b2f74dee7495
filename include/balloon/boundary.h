/* boundary.h — a stability boundary in two parameters: a Hopf point of the
 * p_e–Δ0 curve (with drag: a pair of eigenvalues σ = ±iω crossing the
 * axis) followed as a second parameter q moves, with the command line's
 * policy: the object under `balloon folds --from-special` given a Hopf
 * point.  (A real stability change is a fold in Δ0: balloon_folds
 * follows it.)
 *
 * The method: steps along the boundary in the plane of q and Δ0 (scaled,
 * q by its range and Δ0 by a quarter), each Hopf point (its balloon and
 * ω) predicted from the last two and put on the boundary by one of two
 * correctors: at the predicted q, on that q's p_e–Δ0 curve, where the
 * boundary runs more along q than along Δ0; else at the predicted l0, on
 * the curve along which q moves at that length — so it passes the points
 * where the boundary turns back in q.  Either way the point is the zero
 * of ψ = Re σ of the crossing eigenvalue (cont_zero_near), tracked from
 * point to point and refined at each by shooting the linear motion on
 * det M(σ) = 0 (docs/stability.md), to the curve's tolerance; a point is
 * accepted only near its prediction (not a jump to another Hopf point).
 * It ends at q = to, back at q = from when the boundary turns back and
 * returns there, or lost where ω falls to zero (a Bogdanov–Takens point,
 * where it meets a real change) or a point cannot be found again.
 *
 * Life cycle: create, run, read the rows and how it ended, free. */
#ifndef BALLOON_BOUNDARY_H
#define BALLOON_BOUNDARY_H

#include <stddef.h>

#include "balloon/curve.h"
#include "balloon/criticality.h"
#include "balloon/solve.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  balloon_param q;          /* the second parameter (a model parameter) */
  double from, to;          /* its range; the model starts at from */
  balloon_shot shot;        /* the Hopf point's balloon at q = from (a trace's special.json) */
  double omega;             /* its frequency there (> 0) */
  int krein;                /* 1: a Krein collision without drag instead (two pairs meeting on
                               the imaginary axis at ±iω and leaving it as a quartet): ψ is
                               Re (σ_a − σ_b)² of the two nearest iω, from the collocation
                               (balloon_stability_resolved's options) [0] */
} balloon_boundary_spec;

/* A boundary's start from a balloon and one of its modes: the balloon
 * shot (a solution of s's model) and its mode k (from 0, by |σ| among the
 * leading 12 of balloon_spectrum with balloon_stability_resolved's
 * options, as `balloon stability` lists them): spec's shot, omega (the
 * mode's |Im σ|) and krein (without drag); q, from and to are left as
 * they are.  The first point is then the zero of that pair's test
 * function nearest the balloon along its p_e–Δ0 curve.  BALLOON_OK,
 * BALLOON_EINVAL with *why (k past the modes; a real mode: its change
 * is a fold in Δ0), or the spectrum's status. */
int balloon_boundary_spec_from_mode(balloon_solver *s, const balloon_shot *shot, int k, balloon_boundary_spec *spec,
                                    const char **why);

typedef struct {
  long max_steps;           /* steps at most [400] */
  double max_step;          /* a step at most, in the plane of q over its range and Δ0 over 0.25 [0.1] */
  int criticality;          /* a Hopf boundary: each point's first Lyapunov coefficient
                               (criticality.h), and where it changes sign, generalised Hopf
                               points [1] */
  int others;               /* a Hopf boundary: each point's leading spectrum, its other growing
                               modes counted, and where another mode crosses the axis, double
                               Hopf and fold–Hopf points [1] */
} balloon_boundary_opts;

balloon_boundary_opts balloon_boundary_defaults(void);

/* One Hopf point on the boundary (boundary.csv's columns). */
typedef struct {
  double q, delta0, pe, lambda_e, l0, alpha, beta;
  double omega;             /* the crossing pair's frequency */
  double error;             /* Δ0's error bound (balloon_location_error) */
  double q_error;           /* q's (0 where the point was put on at its q) */
  /* with opts.criticality (a Hopf boundary): BALLOON_OK and the answer, or
   * the status that stopped it (−1: not asked) */
  int criticality_status;
  balloon_criticality criticality;
  /* with opts.others: the growing modes besides the crossing pair among the
   * leading 12 (−1: no spectrum or one unresolved; −2: not asked); the
   * boundary bounds a stable region only where it is 0 */
  int others_unstable;
} balloon_boundary_row;

/* A point of codimension two along the boundary, between rows row − 1
 * and row: a generalised Hopf point, where the first Lyapunov coefficient
 * changes sign (supercritical on one side and subcritical on the other),
 * or another mode crossing the axis (the other growing modes' count
 * changes there: a double Hopf point for a pair, a fold–Hopf point for a
 * real mode), located by regula falsi on l1 or that mode's Re σ along
 * the boundary between them (located: the value there within its error
 * of zero, resolution what that error is in Δ0 along the value's slope,
 * at most the bracket's width; or the bracket below 1e-6 in Δ0, its
 * width), else placed by linear interpolation between the rows (located
 * 0, resolution the rows' distance in Δ0). */
typedef enum {
  BALLOON_BOUNDARY_GENERALISED_HOPF,   /* l1 changes sign */
  BALLOON_BOUNDARY_DOUBLE_HOPF,        /* another pair crosses the axis: two pairs on it (omega, omega2) */
  BALLOON_BOUNDARY_FOLD_HOPF           /* a real mode crosses σ = 0 (a fold in Δ0): a zero eigenvalue and the pair */
} balloon_boundary_point_kind;

/* "generalised_hopf", "double_hopf", "fold_hopf" */
const char *balloon_boundary_point_kind_name(balloon_boundary_point_kind k);

typedef struct {
  size_t row;
  double q, delta0, pe, omega;
  double resolution;
  int located;
  balloon_boundary_point_kind kind;
  double omega2;            /* DOUBLE_HOPF: the other pair's frequency */
} balloon_boundary_point;

typedef enum {
  BALLOON_BOUNDARY_END_NONE = -1,
  BALLOON_BOUNDARY_END_COMPLETE,   /* q reached to */
  BALLOON_BOUNDARY_END_STEPS,      /* max_steps ran out first */
  BALLOON_BOUNDARY_END_LOST,       /* the point was lost: ω → 0, a model's edge */
  BALLOON_BOUNDARY_END_NO_START,   /* no Hopf point near the start at q = from */
  BALLOON_BOUNDARY_END_FAILED,     /* a point without a profile, or no memory */
  BALLOON_BOUNDARY_END_BACK        /* the boundary turned back in q and returned to q = from */
} balloon_boundary_end;

typedef struct balloon_boundary balloon_boundary;

/* NULL with *status BALLOON_EINVAL and *why the field at fault ("q", "from,
 * to", "shot", "omega", "max_steps", or the model's), or BALLOON_ENOMEM.
 * A model without drag has no Hopf points and one with drag no Krein
 * collisions: "dn" … refused. */
balloon_boundary *balloon_boundary_create(const balloon_solver *s, const balloon_boundary_spec *spec,
                                          const balloon_boundary_opts *opts, int *status, const char **why);
void balloon_boundary_free(balloon_boundary *b);

/* The first point located at q = from, then the boundary followed to
 * q = to: BALLOON_OK (how it ended: balloon_boundary_end_of), or a failure. */
int balloon_boundary_run(balloon_boundary *b);

/* How it ended, in words naming q and where ("" when it got to q = to). */
const char *balloon_boundary_why(const balloon_boundary *b);

const balloon_boundary_spec *balloon_boundary_spec_of(const balloon_boundary *b);
size_t balloon_boundary_rows(const balloon_boundary *b);
const balloon_boundary_row *balloon_boundary_row_at(const balloon_boundary *b, size_t i);
balloon_boundary_end balloon_boundary_end_of(const balloon_boundary *b);
double balloon_boundary_reached(const balloon_boundary *b);   /* the last q with a point */
long balloon_boundary_evaluations(const balloon_boundary *b);   /* curve corrections */
long balloon_boundary_shots(const balloon_boundary *b);   /* refinements of ψ's eigenvalue by shooting */
const balloon_model *balloon_boundary_model(const balloon_boundary *b);   /* at q = from */
size_t balloon_boundary_points(const balloon_boundary *b);   /* generalised Hopf points */
const balloon_boundary_point *balloon_boundary_point_at(const balloon_boundary *b, size_t i);

#ifdef __cplusplus
}
#endif

#endif
