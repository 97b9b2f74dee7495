/* multishoot.h — multiple shooting for the final Newton of a solve
 * (internal to src/; the solver chooses it, see solve.h). */
#ifndef BALLOON_MULTISHOOT_H
#define BALLOON_MULTISHOOT_H

#include "balloon/residual.h"
#include "cont/newton.h"

enum { BALLOON_MULTISHOOT_MAX = 256 };   /* most segments */

/* The M-segment system as an object, for Newton and for tests: create
 * (for a fix and with the fixed launch values of *fixed), guess, eval,
 * free.  u has balloon_multishoot_size entries: the launch unknowns in
 * the order p_e, α, β, l0 (those not fixed), then Y_1 … Y_{M−1}. */
typedef struct balloon_multishoot balloon_multishoot;
balloon_multishoot *balloon_multishoot_create(balloon_shooter *sh, const balloon_model *m, balloon_fix fix,
                                              int segments, const balloon_shot *fixed);
void balloon_multishoot_free(balloon_multishoot *h);
/* The same with neither p_e nor l0 held: a curve's system, with one more
 * unknown (balloon_multishoot_size) than rows (balloon_multishoot_rows);
 * its pattern is rows × size.  The launch unknowns come first, p_e, α,
 * (β,) l0, as a single-shooting curve lays them out. */
balloon_multishoot *balloon_multishoot_create_curve(balloon_shooter *sh, const balloon_model *m, int segments);
int balloon_multishoot_size(const balloon_multishoot *h);
int balloon_multishoot_rows(const balloon_multishoot *h);
cont_pattern balloon_multishoot_pattern(const balloon_multishoot *h);
/* u from a launch: its unknowns, and the nodes of a sampled single shot */
int balloon_multishoot_guess(balloon_multishoot *h, const balloon_shot *shot, double *u);
/* F, and (J not NULL) the Jacobian's nonzeros in pattern order */
int balloon_multishoot_eval(balloon_multishoot *h, const double *u, double *F, double *J);

/* Newton on the M-segment system from the guess sol->shot (its interior
 * states from a sampled single shot), holding l0 or p_e fixed; on success
 * sol->shot holds the launch of the balloon found and *continuity (if not
 * NULL) the largest |φ_k(Y_{k−1}) − Y_k| there. */
int balloon_multishoot_newton(balloon_shooter *sh, const balloon_model *m, balloon_fix fix, int segments,
                              const cont_newton_opts *opts, balloon_solution *sol, double *continuity);

#endif
