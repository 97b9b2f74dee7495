/* simulation.h — a steady balloon set in motion and sampled, with the
 * command line's policy: the object under `balloon simulate` (and the
 * Python module's simulate).
 *
 * What it owns: the discrete string at rest in the steady state nearest
 * the balloon (motion.h), the disturbance (a mode of the balloon's
 * spectrum, or a shape, scaled to an amplitude), and the schedule of the
 * output: a row of the series every 1/samples of a turn (t = 2π k /
 * samples, the last row at the end), a snapshot of the whole string every
 * `snapshots` rows and at the end, the start being row 0 and a snapshot.
 * Life cycle: create, disturb (once, or not at all), then step until it
 * stops returning CONT_CONTINUE, reading each row as it comes; free. */
#ifndef BALLOON_SIMULATION_H
#define BALLOON_SIMULATION_H

#include <stddef.h>

#include "balloon/motion.h"
#include "balloon/solve.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double turns;             /* how long, in turns of the eyelet (2π each) [10] */
  long samples;             /* rows of the series per turn [16] */
  long snapshots;           /* a snapshot every this many rows [0: samples, once a turn] */
  balloon_motion_opts motion;   /* [balloon_motion_defaults()] */
  double amplitude;         /* the disturbance's A (0: none) [0] */
  int mode;                 /* along the K-th lowest mode (0..7); −1 the leading [−1] */
  size_t shape_n;           /* or, with shape_s, along a shape: its points s ... */
  const double *shape_s;
  const double *shape_cols[6];   /* ... and dx, dy, dz, vx, vy, vz there (NULL: zero) */
} balloon_simulation_spec;

balloon_simulation_spec balloon_simulation_defaults(void);

/* Whether spec can run: BALLOON_OK, or BALLOON_EINVAL with one line in why
 * (may be NULL) naming the field at fault and its range: turns in
 * (0, 1e6], samples ≥ 1, snapshots ≥ 0, turns × samples at most 1e7
 * rows, mode −1..7. */
int balloon_simulation_check(const balloon_simulation_spec *spec, char *why, size_t len);

/* The snapshots a run of spec takes, the start's and the end's included. */
long balloon_simulation_snapshot_count(const balloon_simulation_spec *spec);

/* The files a run of spec on `elements` elements writes, in bytes, about:
 * the series' rows of 13 numbers and the snapshots' 9 at every node (the
 * frames' as many again when frames is set), at 24 bytes a number. */
double balloon_simulation_output_bytes(const balloon_simulation_spec *spec, int frames);

/* The columns of a series row and of a snapshot's node (the files'). */
enum { BALLOON_SERIES_COLUMNS = 13, BALLOON_SNAPSHOT_COLUMNS = 8 };

typedef struct balloon_simulation balloon_simulation;

/* The string of s's model at rest in the discrete steady state nearest
 * start (s's balloon), for spec (copied; the shape's arrays are the
 * caller's until disturb).  NULL with *status: BALLOON_EINVAL (turns,
 * samples or snapshots out of range, or the motion's options),
 * BALLOON_ENOMEM, or the discrete steady state's (BALLOON_ENOCONV). */
balloon_simulation *balloon_simulation_create(balloon_solver *s, const balloon_shot *start,
                                              const balloon_simulation_spec *spec, int *status);
void balloon_simulation_free(balloon_simulation *sim);

/* The spec's disturbance added (none when its amplitude is 0): along a
 * shape (balloon_motion_disturb_shape) or a mode (balloon_motion_disturb_mode).
 * BALLOON_OK, or their status with *why (may be NULL) its reason in words,
 * valid until sim is freed: BALLOON_EINVAL a shape or amplitude refused
 * (the user's to change), another an integrator or spectrum failure. */
int balloon_simulation_disturb(balloon_simulation *sim, const char **why);

/* The next row: CONT_CONTINUE while there are more, BALLOON_OK after the
 * last, BALLOON_EINTEGRATE where the integration failed (the run stops
 * there: the rows so far are the answer's, complete says no). */
int balloon_simulation_step(balloon_simulation *sim);

long balloon_simulation_rows(const balloon_simulation *sim);   /* planned: ceil(turns × samples) */
long balloon_simulation_row(const balloon_simulation *sim);    /* made so far (0: only the start) */
int balloon_simulation_complete(const balloon_simulation *sim);
/* Whether the last row made is a snapshot's (the start's is). */
int balloon_simulation_snapshot_due(const balloon_simulation *sim);

/* The last row's series values (t, turns, pe, r_max, lambda_max, energy,
 * axis_crossings, distance, h, l0, Lambda_max, front, steps), and the
 * string now: nodes × 8 (s, x, y, z, vx, vy, vz, Lambda: the law's Λ of
 * the element ending at the node, node 0 the first's). */
void balloon_simulation_series(const balloon_simulation *sim, double v[BALLOON_SERIES_COLUMNS]);
void balloon_simulation_snapshot(const balloon_simulation *sim, double *nodes8);
int balloon_simulation_nodes(const balloon_simulation *sim);

balloon_motion *balloon_simulation_motion(balloon_simulation *sim);
const balloon_simulation_spec *balloon_simulation_spec_of(const balloon_simulation *sim);
const balloon_motion_info *balloon_simulation_info(const balloon_simulation *sim);   /* now */
double balloon_simulation_energy_start(const balloon_simulation *sim);
double balloon_simulation_integration_seconds(const balloon_simulation *sim);
/* The mode disturbed along: its σ (0 without one). */
void balloon_simulation_mode_sigma(const balloon_simulation *sim, double *re, double *im);

#ifdef __cplusplus
}
#endif

#endif
