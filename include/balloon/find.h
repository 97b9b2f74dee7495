/* find.h — the balloons a solve names, with the command line's policy:
 * the object under `balloon solve` (and `solve --all`).
 *
 * What it owns: which search finds them (the balloon of a length reached
 * from the straight string; every balloon of a length on the families the
 * angle scan meets; every balloon of a tension by the angle scan, or the
 * one nearest a Δ0, or those of one family by their axis crossings; a
 * previous balloon corrected and stepped to the target), the final Newton
 * with the solver's shooting (single, multiple, auto), the canonical form
 * of each shot, and each balloon's error estimate: the change when it is
 * re-converged at rtol/100 (or, where Newton there has nothing to move,
 * its first step), never below a few ulps of the value. */
#ifndef BALLOON_FIND_H
#define BALLOON_FIND_H

#include "balloon/solve.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  balloon_fix target;       /* BALLOON_FIX_L0: the balloons of length l0; _PE: of tension pe */
  double l0, pe;
  int all;                  /* every balloon found, not the one nearest */
  int has_delta0_guess;     /* with a tension and not all: the balloon nearest this Δ0 */
  double delta0_guess;      /* (without: the shortest string) */
  int crossings;            /* with a tension: only the family crossing the axis so often (−1: any) */
  int has_guess;            /* start Newton from guess instead of searching (holding l0 or p_e as
                               target says), then step to l0 or pe (none when that is 0) */
  balloon_shot guess;
} balloon_find_spec;

/* A spec for the balloons of length l0 or of tension pe, the one nearest
 * the straight string or the shortest: crossings −1, nothing else set. */
balloon_find_spec balloon_find_l0(double l0);
balloon_find_spec balloon_find_pe(double pe);

/* A balloon's error estimate, component by component. */
typedef struct {
  int have;                 /* 0: the re-convergence failed, no estimate */
  double pe, l0, delta0, alpha, beta;
} balloon_error_estimate;

typedef struct {
  int n;                    /* how many were found */
  balloon_solution *solutions;
  balloon_error_estimate *errors;
  double seconds;           /* the search and the final Newton, not the estimates */
  long fallbacks;           /* quadrature shots that fell back to the ODE */
} balloon_found;

/* The most balloons a search keeps. */
enum { BALLOON_FIND_MAX = 64 };

/* Find what spec names with s (its model, method, tolerances and
 * shooting; its tolerances are restored after the estimates) into *out
 * (free it with balloon_found_free, whatever the status).  BALLOON_OK, or
 * the search's or Newton's status (out->solutions[0] then holds what was
 * reached, for the message). */
int balloon_find(balloon_solver *s, const balloon_find_spec *spec, balloon_found *out);
void balloon_found_free(balloon_found *f);

/* The estimate for one converged balloon, holding fix: re-converged at
 * rtol/100.  BALLOON_OK, or the status that left it without one. */
int balloon_estimate_error(balloon_solver *s, balloon_fix fix, const balloon_solution *sol,
                           balloon_error_estimate *out);

#ifdef __cplusplus
}
#endif

#endif
