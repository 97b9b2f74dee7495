/* mode_tracks.h — which mode is which from one point of a curve to the
 * next (tracks), and what a mode's Re σ does between points; internal to
 * src/ (curve_stability.c, tests/test_stability.c). */
#ifndef BALLOON_MODE_TRACKS_H
#define BALLOON_MODE_TRACKS_H

#include <complex.h>

#include "balloon/stability.h"

/* A spectrum kept: the modes and their summary at one point, and (for
 * the rows and the points between them) each mode's track. */
typedef struct {
  balloon_mode *md;
  balloon_spectrum_info in;
  int *id;                  /* each mode's track (from 1; a pair's shared; 0 none), or NULL */
} spectrum;

static inline double complex sigma_of(const balloon_mode *m) { return m->re + I * m->im; }

/* the mode of md[0 .. count) in the closed upper half plane nearest z, or −1 */
int nearest_upper(const balloon_mode *md, int count, double complex z);

/* A collision's test function: of md[0 .. count) the two eigenvalues
 * nearest target (only those in the closed upper half plane when upper
 * is set: a Krein collision's), ψ = Re (σ_a − σ_b)² — negative while
 * they lie apart on the imaginary axis, zero where they meet, positive
 * once they leave it as a pair of opposite real parts.  Into *mean the
 * larger real part and the mean |Im| (the tracked eigenvalue); NAN with
 * fewer than two. */
double collision_psi(const balloon_mode *md, int count, double complex target, int upper, double complex *mean);

/* B's tracks from A's (continued: A is the point before B on the same
 * branch; else every mode starts a new one): the pairs (B's mode, A's)
 * nearest first, one to one, among the modes in the closed upper half
 * plane (a pair's lower member shares its upper member's track), a pair
 * kept when the eigenvalue moved less than half way to A's mode's next
 * neighbour (so that no other mode could as well be the one continued).
 * A mode none continues starts a new track numbered *next_id++ (or, with
 * next_id NULL, gets 0: a point between rows names no new track). */
void tracks_match(const spectrum *A, spectrum *B, int continued, int *next_id);

/* The track and shape of the mode of A or B (either may have no tracks)
 * nearest the eigenvalue re + i im (im ≥ 0): into *mode (0: none) and *kind. */
void tracks_of(const spectrum *A, const spectrum *B, double re, double im, int *mode, balloon_mode_kind *kind);

/* Could a track's Re σ touch or cross the axis between lo and hi, where
 * three points of the curve (at x0 < x1 < x2, spectra P0, P1, P2, with
 * tracks) see it on one side?  Re σ interpolated by the quadratic
 * through the three: its vertex inside (lo, hi), on the axis's other
 * side or within the modes' errors of it, is a pair of changes (out and
 * back) the points may have stepped over, or a tangency they cannot tell
 * from one.  1 or 0. */
int tracks_tangent_within(const spectrum *P0, double x0, const spectrum *P1, double x1, const spectrum *P2, double x2,
                          double lo, double hi);

/* Whether mode j of sp is one of the changes': at each of z[0 .. nz) (a
 * change's eigenvalue) and at its conjugate, the members modes of sp
 * nearest it.  members: 1 with drag (a real eigenvalue, a Hopf pair's
 * member in each half plane), 2 without (the spectrum is symmetric under
 * σ → −σ: the ± pair meeting at 0 at a fold in delta0, the two
 * eigenvalues colliding at i omega; a mode's Hamiltonian partner, as near
 * the axis as it is, is the change's too). */
int tracks_of_changes(const spectrum *sp, int j, const double complex *z, int nz, int members);

#endif
