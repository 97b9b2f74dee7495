/* shoot_core.h — the CVODES core's entry points (shoot_core.c), for
 * shoot.c.  Private to libballoon. */
#ifndef BALLOON_SHOOT_CORE_H
#define BALLOON_SHOOT_CORE_H

#include "shoot_internal.h"

/* CVODES's largest Adams order at rtol (docs/accuracy.md). */
int shoot_adams_max_order(double rtol);

/* An instance of the shot's kind (sensitivities, clock) from the cache,
 * made on first use. */
int shoot_instance_get(balloon_shooter *sh, instance **out);
void shoot_instance_free(instance *in);

/* (Re)start in at t (s along the string) from y0 and S0 (y0 NULL: a
 * clocked vector restarts as it stands), to stop at s_stop, with the
 * quadrature of ∫ λ ds when quad (from q0). */
int shoot_restart(balloon_shooter *sh, instance *in, double t, double s, const double *y0,
                  double S0[][MAX_STATES], double s_stop, int quad, double q0);

/* The shot's integration from the restart at s = 0 to its end. */
int shoot_integrate(balloon_shooter *sh, instance *in, double l0, const run_opts *o, double *s_end, long *steps_out,
                    double *end_ds_out);

/* The state and sensitivity columns now, in s. */
void shoot_current(balloon_shooter *sh, instance *in, double *y, double S[][MAX_STATES]);

#endif
