/* curve_stability.h — stability along a traced balloon curve: the leading
 * spectrum of every row (stability.h), and every change in the number of
 * growing modes between two rows located on the curve by Brent's method
 * on a test function ψ that changes sign there (docs/stability.md):
 *   - a real eigenvalue through σ = 0 with drag: ψ = that eigenvalue;
 *   - a Hopf point (drag: a complex pair through the imaginary axis):
 *     ψ = the pair's Re σ;
 *   (with drag ψ's zero is found first from the collocation alone, then
 *   by the secant method with the eigenvalue refined by shooting);
 *   - without drag, where the system is gyroscopic and conservative, a
 *     collision of two eigenvalues on the imaginary axis that then leave
 *     it: at σ = 0 (a divergence: "real") or at σ = ±iω (a Krein
 *     collision, flutter): ψ = Re (σ1 − σ2)², σ1 and σ2 the two nearest
 *     the collision, negative while they are apart on the axis and
 *     positive once they have left it.
 * The rows are the caller's (a cont_branch observer's, say): a loop the
 * caller drives. */
#ifndef BALLOON_CURVE_STABILITY_H
#define BALLOON_CURVE_STABILITY_H

#include <cont/locate.h>

#include "balloon/curve.h"
#include "balloon/stability.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One row's stability. */
typedef struct {
  int stable;               /* no mode grows, every one resolved */
  int unstable;             /* growing modes among the leading */
  int unresolved;
  double max_re;            /* the leading mode's growth rate (the largest Re σ) */
  double omega;             /* its frequency |Im σ| */
  balloon_mode_kind kind;   /* its shape: mainly in-plane, out-of-plane or axial */
  int mode;                 /* its track: the number a mode keeps from row to row (from 1) */
} balloon_row_stability;

typedef enum { BALLOON_CHANGE_REAL, BALLOON_CHANGE_HOPF, BALLOON_CHANGE_KREIN } balloon_change_kind;

const char *balloon_change_kind_name(balloon_change_kind kind);   /* "real", "hopf", "krein" */

/* A change of stability between two rows. */
typedef struct {
  balloon_change_kind kind;
  int located;              /* 1: ψ's zero by Brent, in loc; 0: ψ did not change sign
                               (changes that cancel in it): only bracketed, loc.lo
                               and loc.hi the ends */
  cont_located loc;         /* where (and the final bracket) */
  double re, im;            /* the crossing or colliding eigenvalue there (im ≥ 0) */
  int unstable_before, unstable_after;   /* growing modes at the two rows */
  int direction;            /* +1: its mode starts to grow there; −1: it stops */
  int mode;                 /* the crossing mode's track (balloon_row_stability's mode): two changes of
                               one mode (out and back) share it; 0 when no row holds the mode */
  balloon_mode_kind mode_kind;   /* its shape */
  double discretisation_l0; /* drag-free: the discretisation's share of the location's error, in l0
                               (ψ from 1.5 times the resolution at the zero, moved along ψ's
                               slope); 0 with drag (located on the eigenvalue refined by
                               shooting, independent of the collocation) */
} balloon_stability_change;

/* The most changes balloon_stability_row finds between two rows (one by
 * ψ's zero, then on either side of it, three levels deep: 15; in each of
 * the at most four parts of a step split by tracking, below): a changes
 * buffer of this size drops none. */
enum { BALLOON_STABILITY_ROW_CHANGES = 64 };

typedef struct balloon_stability_watch balloon_stability_watch;

/* A watch over the rows of curve c (not owned), modes leading modes each
 * (2..400), the spectrum's options o (NULL: the defaults).  NULL on
 * failure, with *status (if not NULL) BALLOON_EINVAL and *why (if not
 * NULL; static text) naming the argument, or BALLOON_ENOMEM. */
balloon_stability_watch *balloon_stability_watch_create(balloon_curve *c, const balloon_stability_opts *o, int modes,
                                                        int *status, const char **why);
void balloon_stability_watch_free(balloon_stability_watch *w);

/* The stability of row pt (on the watch's curve) into *out.  With prev
 * (the row before it on the same branch, whose stability the watch holds
 * from the last call) and a different count of growing modes, the
 * changes between them are located on tracer tr (the curve's) to
 * sigma_tol in the chord parameter, into changes[0 .. *nchanges), at most
 * max, in the order of the curve: one by ψ's zero, then, on either side
 * of it, any left (several modes crossing between two rows: where the
 * growing modes other than the crossing one differ between the zero's
 * bracket and the row).  A count change taken for noise gives none
 * (balloon_stability_watch_noise).  BALLOON_OK or a status (the spectrum
 * failed at pt). */
int balloon_stability_row(balloon_stability_watch *w, cont_tracer *tr, const cont_point *prev, const cont_point *pt,
                          double sigma_tol, balloon_row_stability *out, balloon_stability_change *changes, int max,
                          int *nchanges);

/* Tracking (on by default, with drag): a step whose counts agree but
 * where a mode moved further than half its two distances to the axis
 * (so that it could have crossed and come back) is split at its middle,
 * twice at most, the spectrum taken there, and any changes in its parts
 * located: two changes between two rows are not passed over.  The steps
 * split so, counted. */
void balloon_stability_watch_set_tracking(balloon_stability_watch *w, int on);
long balloon_stability_watch_splits(const balloon_stability_watch *w);
/* Steps split because a mode's Re σ, interpolated through the last three
 * rows (the quadratic through them, the mode followed by its track), has
 * its vertex inside the step on the axis's other side or within the
 * modes' errors of it: a change out and back the rows may have stepped
 * over, or a tangency.  Into *unresolved (if not NULL): those still so at
 * the splits' last depth (a pair the step cannot separate, or a mode
 * touching the axis; no change reported for it). */
long balloon_stability_watch_tangencies(const balloon_stability_watch *w, long *unresolved);

/* Count changes not taken for changes of stability: ψ kept its sign and
 * one of the two rows has modes it does not resolve (a mode at the edge
 * of its error flips the count, the balloon does not change). */
long balloon_stability_watch_noise(const balloon_stability_watch *w);

/* Storage for a change's located point (cont_located_init on the curve's
 * problem), and its release. */
int balloon_stability_change_init(balloon_stability_change *ch, balloon_curve *c);
void balloon_stability_change_free(balloon_stability_change *ch);

#ifdef __cplusplus
}
#endif

#endif
