/* simulation.c — a balloon set in motion and sampled: the start, the
 * disturbance and the output's schedule (simulation.h). */
#define _POSIX_C_SOURCE 200809L
#include "balloon/simulation.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cont/system.h>

#include "balloon/status.h"
#include "clock.h"

static const double two_pi = 6.28318530717958647692;

struct balloon_simulation {
  balloon_simulation_spec spec;
  char why[256];            /* a refused disturbance's reason, with its numbers */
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


int balloon_simulation_check(const balloon_simulation_spec *sp, char *why, size_t len)
{
  char buf[160];
  if (!why) {
    why = buf;
    len = sizeof buf;
  }
  if (!(sp->turns > 0.0 && sp->turns <= 1e6))
    snprintf(why, len, "turns: in (0, 1e6], got %g", sp->turns);
  else if (sp->samples < 1 || sp->snapshots < 0)
    snprintf(why, len, "%s: at least %d, got %ld", sp->samples < 1 ? "samples" : "snapshots", sp->samples < 1,
             sp->samples < 1 ? sp->samples : sp->snapshots);
  else if (sp->turns * (double)sp->samples > 1e7)
    snprintf(why, len, "turns × samples: at most 1e7 rows, got %.3g", sp->turns * (double)sp->samples);
  else if (sp->mode < -1 || sp->mode > 7)
    snprintf(why, len, "mode: −1 (the leading) or 0..7, got %d", sp->mode);
  else
    return BALLOON_OK;
  return BALLOON_EINVAL;
}

long balloon_simulation_snapshot_count(const balloon_simulation_spec *sp)
{
  const long every = sp->snapshots ? sp->snapshots : sp->samples;
  return every > 0 ? (long)(floor(ceil(sp->turns * (double)sp->samples) / (double)every) + 1) : 1;
}

double balloon_simulation_output_bytes(const balloon_simulation_spec *sp, int frames)
{
  const double rows = ceil(sp->turns * (double)sp->samples), shots = (double)balloon_simulation_snapshot_count(sp);
  return 24.0 * (13.0 * rows + 9.0 * shots * (sp->motion.elements + 1) * (frames ? 2 : 1));
}

balloon_simulation *balloon_simulation_create(balloon_solver *s, const balloon_shot *start,
                                              const balloon_simulation_spec *spec, int *status)
{
  int st = BALLOON_OK;
  balloon_simulation *sim = NULL;
  if (balloon_simulation_check(spec, NULL, 0) != BALLOON_OK) {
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
  if (sim->spec.motion.atol == 0.0) sim->spec.motion.atol = sim->spec.motion.rtol;   /* (run.json says which) */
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

/* Why the disturbance was refused (status st; motion's own reason why,
 * if it gave one), in words a user can act on. */
static const char *refusal(balloon_simulation *sim, int st, const char *why)
{
  const balloon_simulation_spec *sp = &sim->spec;
  const char *unfit = "the disturbed start is not finite or slackens or inverts an element (give a smaller amplitude)";
  if (sp->shape_s && st == BALLOON_EINVAL && why && why[0] == 's') {
    snprintf(sim->why, sizeof sim->why, "s runs from %.10g to %.10g, not over the string's [0, %.10g]",
             sp->shape_s[0], sp->shape_s[sp->shape_n - 1], sim->start.l0);
    return sim->why;
  }
  if (st == BALLOON_EINVAL && why) return why;
  if (st == BALLOON_EINVAL && sp->shape_s) return unfit;
  if (st == BALLOON_EINVAL && sp->mode >= 0)
    return "refused: past the modes the spectrum found (--disturb-mode), or the disturbed start is not finite or "
           "slackens or inverts an element (a smaller amplitude)";
  if (st == BALLOON_EINVAL) return "refused: the disturbed start is not finite or slackens or inverts an element "
                                   "(give a smaller amplitude)";
  if (st == BALLOON_EINTEGRATE) return "the integrator did not restart";
  snprintf(sim->why, sizeof sim->why, "%s%s", sp->shape_s ? "" : "no mode to disturb along: ", balloon_strerror(st));
  return sim->why;
}

int balloon_simulation_disturb(balloon_simulation *sim, const char **why)
{
  const balloon_simulation_spec *sp = &sim->spec;
  const char *reason = NULL;
  if (why) *why = NULL;
  int st = BALLOON_OK;
  if (sp->amplitude == 0.0) return BALLOON_OK;
  if (sp->shape_s)
    st = balloon_motion_disturb_shape(sim->mo, sim->start.l0, sp->shape_n, sp->shape_s, sp->shape_cols,
                                      sp->amplitude, &reason);
  else
    st = balloon_motion_disturb_mode(sim->mo, sim->s, &sim->start, sp->amplitude, sp->mode, &sim->mode_re,
                                     &sim->mode_im);
  balloon_motion_info_of(sim->mo, &sim->in);
  sim->e0 = sim->in.energy;
  if (st != BALLOON_OK && why) *why = refusal(sim, st, reason);
  return st;
}

int balloon_simulation_step(balloon_simulation *sim)
{
  if (sim->failed) return BALLOON_EINTEGRATE;
  if (sim->row >= sim->rows) return BALLOON_OK;
  const long k = sim->row + 1;
  const double t = k == sim->rows ? two_pi * sim->spec.turns : two_pi * (double)k / (double)sim->spec.samples;
  const double t0 = balloon_now();
  const int st = balloon_motion_advance(sim->mo, t);
  sim->seconds += balloon_now() - t0;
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
