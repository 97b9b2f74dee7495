/* simulation.c — a balloon set in motion and sampled: the start, the
 * disturbance and the output's schedule (simulation.h). */
#define _POSIX_C_SOURCE 200809L
#include "balloon/simulation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cont/system.h>

#include "balloon/status.h"

static const double two_pi = 6.28318530717958647692;

struct balloon_simulation {
  balloon_simulation_spec spec;
  balloon_solver *s;        /* the caller's (the spectrum of a mode disturbance) */
  balloon_shot start;
  balloon_motion *mo;
  balloon_motion_info in;
  long rows, row;
  int complete, failed;
  double e0, seconds, mode_re, mode_im;
  double *r, *v;            /* a snapshot's positions and velocities */
};

balloon_simulation_spec balloon_simulation_defaults(void)
{
  balloon_simulation_spec sp;
  memset(&sp, 0, sizeof sp);
  sp.turns = 10.0;
  sp.samples = 16;
  sp.motion = balloon_motion_defaults();
  sp.mode = -1;
  return sp;
}

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

balloon_simulation *balloon_simulation_create(balloon_solver *s, const balloon_shot *start,
                                              const balloon_simulation_spec *spec, int *status)
{
  int st = BALLOON_OK;
  balloon_simulation *sim = NULL;
  if (!(spec->turns > 0.0 && spec->turns <= 1e6) || spec->samples < 1 || spec->snapshots < 0 ||
      spec->turns * (double)spec->samples > 1e7 || spec->mode < -1 || spec->mode > 7) {
    st = BALLOON_EINVAL;
    goto out;
  }
  sim = calloc(1, sizeof *sim);
  if (!sim) {
    st = BALLOON_ENOMEM;
    goto out;
  }
  sim->spec = *spec;
  if (sim->spec.snapshots == 0) sim->spec.snapshots = sim->spec.samples;
  sim->s = s;
  sim->start = *start;
  sim->rows = (long)ceil(spec->turns * (double)spec->samples);
  sim->mo = balloon_motion_create(balloon_solver_model(s), start, &spec->motion, &st);
  if (!sim->mo) goto out;
  const int n = balloon_motion_nodes(sim->mo);
  sim->r = malloc(sizeof(double) * 3 * (size_t)n);
  sim->v = malloc(sizeof(double) * 3 * (size_t)n);
  if (!sim->r || !sim->v) {
    st = BALLOON_ENOMEM;
    goto out;
  }
  balloon_motion_info_of(sim->mo, &sim->in);
  sim->e0 = sim->in.energy;
out:
  if (status) *status = st;
  if (st != BALLOON_OK) {
    balloon_simulation_free(sim);
    return NULL;
  }
  return sim;
}

void balloon_simulation_free(balloon_simulation *sim)
{
  if (!sim) return;
  balloon_motion_free(sim->mo);
  free(sim->r);
  free(sim->v);
  free(sim);
}

int balloon_simulation_disturb(balloon_simulation *sim, const char **why)
{
  const balloon_simulation_spec *sp = &sim->spec;
  if (why) *why = NULL;
  int st = BALLOON_OK;
  if (sp->amplitude == 0.0) return BALLOON_OK;
  if (sp->shape_s)
    st = balloon_motion_disturb_shape(sim->mo, sim->start.l0, sp->shape_n, sp->shape_s, sp->shape_cols,
                                      sp->amplitude, why);
  else
    st = balloon_motion_disturb_mode(sim->mo, sim->s, &sim->start, sp->amplitude, sp->mode, &sim->mode_re,
                                     &sim->mode_im);
  balloon_motion_info_of(sim->mo, &sim->in);
  sim->e0 = sim->in.energy;
  return st;
}

int balloon_simulation_step(balloon_simulation *sim)
{
  if (sim->failed) return BALLOON_EINTEGRATE;
  if (sim->row >= sim->rows) return BALLOON_OK;
  const long k = sim->row + 1;
  const double t = k == sim->rows ? two_pi * sim->spec.turns : two_pi * (double)k / (double)sim->spec.samples;
  const double t0 = now();
  const int st = balloon_motion_advance(sim->mo, t);
  sim->seconds += now() - t0;
  balloon_motion_info_of(sim->mo, &sim->in);
  if (st != BALLOON_OK) {
    sim->failed = 1;
    return BALLOON_EINTEGRATE;
  }
  sim->row = k;
  sim->complete = k == sim->rows;
  return sim->complete ? BALLOON_OK : CONT_CONTINUE;
}

long balloon_simulation_rows(const balloon_simulation *sim) { return sim->rows; }
long balloon_simulation_row(const balloon_simulation *sim) { return sim->row; }
int balloon_simulation_complete(const balloon_simulation *sim) { return sim->complete; }

int balloon_simulation_snapshot_due(const balloon_simulation *sim)
{
  return sim->row == 0 || sim->row % sim->spec.snapshots == 0 || sim->row == sim->rows;
}

void balloon_simulation_series(const balloon_simulation *sim, double v[BALLOON_SERIES_COLUMNS])
{
  const balloon_motion_info *in = &sim->in;
  const double row[BALLOON_SERIES_COLUMNS] = {in->t, in->t / two_pi, in->pe, in->r_max, in->lambda_max, in->energy,
                                              in->axis_crossings, in->distance, in->h, in->l0, in->Lambda_max,
                                              in->front, (double)in->steps};
  memcpy(v, row, sizeof row);
}

void balloon_simulation_snapshot(const balloon_simulation *sim, double *out)
{
  const balloon_motion *mo = sim->mo;
  const int n = balloon_motion_nodes(mo);
  balloon_motion_positions(mo, sim->r);
  balloon_motion_velocities(mo, sim->v);
  for (int i = 0; i < n; i++) {
    double *o = out + (size_t)BALLOON_SNAPSHOT_COLUMNS * (size_t)i;
    o[0] = balloon_motion_s(mo, i);
    memcpy(o + 1, sim->r + 3 * i, 3 * sizeof(double));
    memcpy(o + 4, sim->v + 3 * i, 3 * sizeof(double));
    o[7] = balloon_motion_Lambda(mo, i > 0 ? i : 1);
  }
}

int balloon_simulation_nodes(const balloon_simulation *sim) { return balloon_motion_nodes(sim->mo); }
balloon_motion *balloon_simulation_motion(balloon_simulation *sim) { return sim->mo; }
const balloon_simulation_spec *balloon_simulation_spec_of(const balloon_simulation *sim) { return &sim->spec; }
const balloon_motion_info *balloon_simulation_info(const balloon_simulation *sim) { return &sim->in; }
double balloon_simulation_energy_start(const balloon_simulation *sim) { return sim->e0; }
double balloon_simulation_integration_seconds(const balloon_simulation *sim) { return sim->seconds; }

void balloon_simulation_mode_sigma(const balloon_simulation *sim, double *re, double *im)
{
  *re = sim->mode_re;
  *im = sim->mode_im;
}
