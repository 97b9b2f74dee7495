/* stability.h — the linear stability of a steady balloon: the spectrum of
 * its small motions (docs/model.md, "Motion"; docs/model.md, "Linear
 * stability"; docs/stability.md).
 *
 * About a steady balloon r0(s), u = φ(s) e^{σt} with φ(0) = φ(l0) = 0 solves
 *   (A φ')' = σ² φ + σ (G + C1) φ + Jtt A φ' + Jtr φ,
 *   A = g (I − t tᵀ) + p'(λ) t tᵀ,  g = p/λ,  G φ = 2 e_z × φ,
 * t = r0'/λ the unit tangent, Jtr and Jtt the steady right-hand side's
 * change with r and T (−(φ_x, φ_y, 0) and the drag's change), C1 the
 * drag's change with the string's velocity: a quadratic eigenvalue problem
 * in σ, for drag and drag-free, virgin and softened balloons.  It is
 * discretised by staggered Chebyshev collocation: φ on the N + 1 Lobatto
 * points of [0, l0], the tension change A φ' on the N Gauss points between
 * them (so A, infinite at a softened string's fixed eyelet when Λ = λ_e,
 * is never needed at an end), the steady state landed on at every point.
 * The companion eigenproblem is solved whole by LAPACK's dgeev
 * (BALLOON_SPECTRUM_ALL) or for the modes nearest σ = 0 by shift-invert
 * Arnoldi (BALLOON_SPECTRUM_LEADING, the default); each eigenvalue's error
 * is its distance to the nearest eigenvalue at a second resolution (about
 * 1.5 N points), so an eigenvalue of an under-resolved discretisation
 * shows a large error.  Without drag the problem is gyroscopic and
 * conservative: the spectrum is symmetric under σ → −σ and σ → σ̄, and a
 * balloon is spectrally stable when every σ is imaginary. */
#ifndef BALLOON_STABILITY_H
#define BALLOON_STABILITY_H

#include "balloon/solve.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a mode mostly moves: transverse in the balloon's plane (the plane
 * of t and e_z × … for a planar balloon: x–z), out of it (y), or along
 * the string. */
typedef enum { BALLOON_MODE_IN_PLANE, BALLOON_MODE_OUT_OF_PLANE, BALLOON_MODE_AXIAL } balloon_mode_kind;

const char *balloon_mode_kind_name(balloon_mode_kind kind);   /* "in-plane", "out-of-plane", "axial" */

typedef struct {
  double re, im;            /* σ: growth rate and frequency, per unit t = Ω t̃ */
  double error;             /* distance to the nearest eigenvalue at the second resolution */
  balloon_mode_kind kind;
  int nodes;                /* sign changes of its main component inside (0, l0) */
  int growing;              /* Re σ above unstable_tol and above its error */
  double *shape;            /* with opts.shapes: 7 values per Lobatto point (s, Re φ, Im φ),
                               info.shape_points of them, max |φ| = 1; else NULL */
} balloon_mode;

/* A mode is resolved when its error is at most BALLOON_MODE_RESOLVED (1 + |σ|). */
#define BALLOON_MODE_RESOLVED 1e-6

/* The most Chebyshev intervals a spectrum takes (its check included),
 * and the command line's cap on the answer's (the first resolution; the
 * check at 1.5 times it may pass the cap). */
enum { BALLOON_MAX_POINTS = 400, BALLOON_POINTS_CAP = 108 };
int balloon_mode_resolved(const balloon_mode *m);

typedef enum {
  BALLOON_SPECTRUM_LEADING,   /* the modes nearest σ = 0: shift-invert Arnoldi */
  BALLOON_SPECTRUM_ALL        /* every eigenvalue of the discretisation: dgeev */
} balloon_spectrum_method;

typedef struct {
  int points;               /* Chebyshev intervals N (8..400) [32] */
  double unstable_tol;      /* Re σ above this (and above its error) is growth [1e-7] */
  balloon_spectrum_method method;   /* [LEADING] */
  int shapes;               /* fill balloon_mode.shape [0] */
  double tol;               /* > 0: raise the points (× 1.5, to max_points) until every mode's
                               error is below tol (1 + |σ|) [0: the points as given] */
  int max_points;           /* the cap on the first resolution, the answer's (its check, 1.5
                               times finer, may pass it, not BALLOON_MAX_POINTS) [400] */
  int resolutions;          /* 2: each error from a second resolution [2]; 1: the eigensolver's
                               own estimate only (faster, and blind to the discretisation) */
  int threads;              /* 2: the first two resolutions at once, on two threads (the same
                               numbers); 1: one after the other; 0: 2 when the machine has
                               two cores or more [0] */
} balloon_stability_opts;

/* The points as given (tol 0): a spectrum at one resolution, checked by
 * a second. */
balloon_stability_opts balloon_stability_defaults(void);
/* The command line's (balloon stability, trace --stability): the points
 * raised from 32 until every mode is resolved (tol BALLOON_MODE_RESOLVED),
 * the first resolution at most BALLOON_POINTS_CAP. */
balloon_stability_opts balloon_stability_resolved(void);

typedef struct {
  int count;                /* modes returned, by increasing |σ| */
  int unstable;             /* of those growing */
  int leading;              /* the index of the one that grows fastest, or −1 */
  int unresolved;           /* of those not resolved (balloon_mode_resolved): raise points */
  int stable;               /* none unstable, and every one resolved */
  double max_re;            /* the largest Re σ among them */
  int shape_points;         /* points per shape (the Lobatto points, N + 1) */
  int points;               /* the resolution N the modes come from */
} balloon_spectrum_info;

/* The lowest max modes (by |σ|, each conjugate and ± counted) of the
 * balloon shot (a solution of s's model), the steady state at the
 * solver's tolerances.  BALLOON_EINVAL for bad options.  With o->shapes,
 * free the shapes by balloon_modes_free. */
int balloon_spectrum(balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *o,
                     balloon_mode *modes, int max, balloon_spectrum_info *info);

void balloon_modes_free(balloon_mode *modes, int count);

/* The second, independent method (src/stability/stability_shoot.c): the eigenvalue
 * σ = re + i im near the given start as a zero of the shooting
 * characteristic function det M(σ), the linearised motion integrated with
 * CVODES together with the steady balloon (rtol min(1e-12, the solver's)),
 * by the secant method in complex σ.  On BALLOON_OK re and im hold it and
 * *step (if not NULL) the secant's last step; BALLOON_ENOCONV when the
 * steps did not settle.  Every model the collocation takes. */
int balloon_spectrum_shoot(balloon_solver *s, const balloon_shot *shot, double *re, double *im, double *step);

/* The second method on the modes that decide stability: every growing
 * one and the lowest two of md[0 .. count) (by balloon_spectrum_shoot,
 * from the collocation's value; the problem is real, so a mode whose
 * conjugate was just shot takes that answer, conjugated).  A mode is
 * confirmed when shooting converged within max(1e-6, 100 × its error) of
 * the collocation.  out[k].checked says which were shot; the count of
 * growing modes not confirmed into *unconfirmed.  Always BALLOON_OK (a
 * failed shot is a mode not confirmed: out[k].status). */
typedef struct {
  int checked;              /* shot (a growing mode, or one of the lowest two) */
  int status;               /* the shot's status */
  double re, im;            /* what shooting gave */
  double difference;        /* |σ_shot − σ| (NAN when the shot failed) */
  int confirmed;
} balloon_mode_check;

int balloon_spectrum_confirm(balloon_solver *s, const balloon_shot *shot, const balloon_mode *md, int count,
                             balloon_mode_check *out, int *unconfirmed);

/* Past the lowest skip modes, every resolved mode of the whole
 * discretisation (dgeev) with Re σ > −eps: *out (malloc'ed, *n of them;
 * free with free()), *growing of them growing, *unresolved passed over
 * (the top of a discretisation never is).  BALLOON_OK or the spectrum's
 * status. */
int balloon_spectrum_window(balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *o, int skip,
                            double eps, balloon_mode **out, int *n, int *growing, int *unresolved);

#ifdef __cplusplus
}
#endif

#endif
