/* foldcont.h — a fold of a curve (or a zero of a test function on it)
 * followed as a second parameter q moves.
 *
 * Natural continuation in q: at each new q the fold is predicted by
 * extrapolating the last two, put on the curve, and located again there
 * (cont_fold_near: tracer steps until t_k changes sign, then
 * cont_locate_fold).  The step in q grows by 1.3 after a success (to a
 * tenth of the range at most) and halves after a failure, down to 1e-6 of
 * the range.  It cannot pass a point where the fold curve itself turns
 * back in q (a cusp): there the fold is lost.
 *
 * The problem knows nothing of q: set() puts q's value into whatever the
 * problem reads (the tracer's problem must see it at the next
 * evaluation). */
#ifndef CONT_FOLDCONT_H
#define CONT_FOLDCONT_H

#include "locate.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int k;                       /* the unknown the fold is in (unused with psi) */
  /* optional: follow a zero of psi along the curve instead of a fold
   * (cont_zero_near, located to psi_tol in the chord parameter) */
  cont_test_fn psi;
  double psi_tol;              /* [1e-9] */
  double from, to;             /* q's range; the first fold is at q = from */
  long max_steps;              /* steps in q at most [400] */
  int search_steps;            /* tracer steps each way looking for the fold [60] */
  /* put q into the problem */
  void (*set)(void *ctx, double q);
  /* optional: whether a fold found from the prediction pred is the one
   * being followed (not a jump to another); NULL: every fold is */
  int (*accept)(void *ctx, const double *pred, const cont_located *fold);
  /* each fold, the first included, at its q; non-zero stops (returned) */
  int (*fold)(void *ctx, double q, const cont_located *fold);
  void *ctx;
} cont_foldcont_opts;

cont_foldcont_opts cont_foldcont_defaults(void);

/* Follow first (a fold in u_k at q = from) to q = to: CONT_OK when it got
 * there, CONT_CONTINUE when max_steps ran out first, CONT_ENOCONV when the
 * fold was lost, or the observer's non-zero.  *reached (if not NULL) is
 * the last q with a fold. */
int cont_foldcont_run(cont_tracer *tr, const cont_located *first, const cont_foldcont_opts *o, double *reached);

#ifdef __cplusplus
}
#endif

#endif
