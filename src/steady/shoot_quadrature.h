/* shoot_quadrature.h — the drag-free quadrature's entry points
 * (shoot_quadrature.c), for shoot.c.  Private to libballoon. */
#ifndef BALLOON_SHOOT_QUADRATURE_H
#define BALLOON_SHOOT_QUADRATURE_H

#include "shoot_internal.h"

balloon_quadrature *quadrature_create(int nodes);
void quadrature_free(balloon_quadrature *q);
/* A shot of a planar model by quadrature: RUN_ENDS (sensitivities in
 * mask), RUN_TO_GROUND or RUN_SAMPLED (its n, grid, kinks, fn and l1; no
 * dense steps); BALLOON_EINVAL with drag. */
int quadrature_run(balloon_shooter *sh, balloon_quadrature *q, const balloon_shot *shot, unsigned mask,
                   const run_opts *o, balloon_shot_result *out);
/* the law's evaluations of q's last shot (the shooter's steps) */
long quadrature_evals(const balloon_quadrature *q);

#endif
