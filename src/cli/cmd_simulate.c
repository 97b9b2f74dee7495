/* cmd_simulate.c — `balloon simulate`: a steady balloon set in motion
 * (motion.h): disturbed along its leading mode (stability.h) or ramped in
 * its eyelet height or length; the time series and snapshots into a
 * folder. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

#include "atomic.h"
#include "outdir.h"
#include "pictures.h"
#include "shape_file.h"
#include "balloon/motion.h"
#include "balloon/simulation.h"
#include "balloon/status.h"
#include "commands.h"
#include "common.h"
#include "options.h"
#include "report.h"
#include "scene.h"

#define CMD "simulate"

static const double pi = 3.14159265358979323846;

typedef struct {
  cli_common c;
  cli_target t;
  const char *guess_path, *out_dir;
  double turns, disturb;
  long nodes, samples, snapshots;
  balloon_motion_opts mo;
  int plot, frames, animate, no_events;
  double max_output;        /* --max-output GB: the planned files' size at most */
  long disturb_mode;        /* −1: the leading */
  const char *shape_path;   /* --disturb-shape */
  balloon_shape_table shape;
  /* --ramp */
  int ramp;                 /* 0 none, 1 h, 2 l0 */
  double ramp_from, ramp_to, ramp_turns;
} request;

static int parse_ramp(const char *text, request *rq)
{
  char name[16];
  double from, to, turns;
  int used = 0;
  if (sscanf(text, "%15[^:]:%lf:%lf:%lf%n", name, &from, &to, &turns, &used) != 4 || text[used] != '\0') {
    cli_error(CMD, "--ramp: NAME:FROM:TO:TURNS (NAME h or l0), got '%s'", text);
    return -1;
  }
  if (strcmp(name, "h") == 0) rq->ramp = 1;
  else if (strcmp(name, "l0") == 0) rq->ramp = 2;
  else {
    cli_error(CMD, "--ramp: NAME is h (the fixed eyelet's height) or l0 (the string's length), got '%s'", name);
    return -1;
  }
  if (!(from > 0.0) || !(to > 0.0) || !isfinite(from) || !isfinite(to) || !(turns > 0.0) || !isfinite(turns)) {
    cli_error(CMD, "--ramp: FROM and TO must be > 0 and TURNS > 0, got '%s'", text);
    return -1;
  }
  rq->ramp_from = from;
  rq->ramp_to = to;
  rq->ramp_turns = turns;
  return 0;
}

/* --disturb-shape FILE: read whole (at most 64 MB) and parsed (libballoon's reader) */
static int read_shape(const char *path, balloon_shape_table *t)
{
  char why[4600];
  if (balloon_shape_read(path, t, why, sizeof why) == 0) return 0;
  cli_error(CMD, "--disturb-shape: %s", why);
  return -1;
}

static int ramp_option(const char *cmd, const char *name, const char *value, void *rq)
{
  (void)cmd;
  (void)name;
  return parse_ramp(value, rq) == 0 ? 1 : -1;
}

static int motion_rtol_option(const char *cmd, const char *name, const char *value, void *request_)
{
  (void)name;
  request *rq = request_;
  if (!cli_positive(cmd, "--motion-rtol", value, &rq->mo.rtol) || !(rq->mo.rtol < 1.0)) {
    cli_error(cmd, "--motion-rtol: must lie in (0, 1), got '%s'", value);
    return -1;
  }
  return 1;
}

static const char head[] =
  "usage: balloon simulate (--delta0 X | --l0 X | --pe X [--delta0-guess X] | --guess FILE)\n"
  "                        [options] --out DIR\n"
  "\n"
  "The steady balloon named as for `solve`, set in motion: the equation of\n"
  "motion (docs/model.md) on N elements (docs/motion.md), CVODE BDF with the\n"
  "exact sparse Jacobian (KLU). Time t = Ω t̃: one turn of the eyelet is 2π.\n"
  "\n";

static const char *const solvers[] = {"klu", "dense", NULL};
static const int solver_values[] = {BALLOON_MOTION_KLU, BALLOON_MOTION_DENSE};

static const cli_opt target_opts[] = {
  CLI_HEADING("which balloon (as for `solve`):"),
  CLI_CALL("delta0", cli_target_call, "X", "the one reached from the straight string at Δ0 = X"),
  CLI_CALL("l0", cli_target_call, "X", "the same, giving l0"),
  CLI_CALL("pe", cli_target_call, "X", "the one of that eyelet tension (nearest --delta0-guess)"),
  CLI_CALL("delta0-guess", cli_target_call, "X", NULL),
  CLI_END,
};

static const cli_opt simulate_opts[] = {
  CLI_STRING("guess", request, guess_path, "FILE", "a solve's JSON"),
  CLI_HEADING("the motion:"),
  {CLI_OPT_POSITIVE, "turns", offsetof(request, turns), CLI_NO_FLAG, 0, 1e6, NULL, NULL, NULL, "T", "how long [10]"},
  CLI_LONG("nodes", request, nodes, CLI_NO_FLAG, 4, 100000, "N", "elements along the string [200]"),
  CLI_LONG("samples", request, samples, CLI_NO_FLAG, 1, 100000, "K", "rows of series.csv per turn [16]"),
  CLI_LONG("snapshots", request, snapshots, CLI_NO_FLAG, 1, 100000000, "K",
           "a snapshot of r(s) every K rows [K = --samples: once a turn]"),
  CLI_NUMBER("disturb", request, disturb, CLI_NO_FLAG, -HUGE_VAL, HUGE_VAL, "A",
             "add A times the leading mode (`balloon stability`: the one\n"
             "that grows fastest, else the lowest), its velocity σ φ too"),
  CLI_LONG("disturb-mode", request, disturb_mode, CLI_NO_FLAG, 0, 7, "K", "along the K-th lowest mode instead (0..7)"),
  CLI_STRING("disturb-shape", request, shape_path, "FILE",
             "along a given shape instead: CSV with columns s and any\n"
             "of dx, dy, dz, vx, vy, vz (s from 0 to l0; linear between\n"
             "its points), scaled to a largest displacement of A"),
  CLI_CALL("ramp", ramp_option, "NAME:FROM:TO:TURNS",
           "move h or l0 linearly from FROM to TO over TURNS\n"
           "turns: the balloon is found at h = FROM, or at l0 = FROM\n"
           "(a target or --guess must name one of that length)"),
  CLI_CALL("motion-rtol", motion_rtol_option, "X", "CVODE's relative tolerance [1e-6]"),
  CLI_POSITIVE("motion-atol", request, mo.atol, CLI_NO_FLAG, "X",
               "and absolute (positions are O(1)) [the relative]"),
  CLI_CHOICE("solver", request, mo.solver, solvers, solver_values, "S",
             "klu | dense [klu]: the Newton matrix's factorisation"),
  CLI_FLAG("no-events", request, no_events, "do not locate events in time (the loop count is then\n"
           "compared row by row)"),
  CLI_FLAG("history", request, mo.history, "with softening, each element's Λ the largest stretch it has\n"
           "seen (the Mullins effect in motion) [Λ held at the start's]"),
  CLI_HEADING("output:"),
  CLI_FLAG("plot", request, plot, "DIR/series.png: p_e against the turns"),
  CLI_FLAG("animate", request, animate, "an animated GIF, DIR/animation.gif: the string from the side\n"
           "(x–z) and from above (x–y) at every snapshot, the axes fixed\n"
           "(at most 2000 snapshots: raise --snapshots)"),
  CLI_POSITIVE("max-output", request, max_output, CLI_NO_FLAG, "GB",
               "refuse a run whose files would be larger than GB gigabytes [2]"),
  CLI_FLAG("frames", request, frames, "an animation's frames at every snapshot: DIR/frames/side-NNNN\n"
           "(x–z) and top-NNNN (x–y), PNG and SVG, the axes fixed"),
  CLI_STRING("out", request, out_dir, "DIR", "series.csv (t, turns, pe, r_max, lambda_max, energy,\n"
             "axis_crossings, distance, h, l0, Lambda_max, front, steps),\n"
             "snapshots.csv (t, s, x, y, z, vx, vy, vz, Lambda), events.csv\n"
             "(passages through the axis, loop-count changes, located\n"
             "in time), run.json [simulate]"),
  CLI_END,
};

static const cli_table tables[] = {
  {cli_common_opts, offsetof(request, c)},
  {scene_opts, 0},
  {target_opts, offsetof(request, t)},
  {simulate_opts, 0},
  {NULL, 0},
};

/* The library's spec of the request (the shape's arrays stay the request's). */
static balloon_simulation_spec spec_of(const request *rq)
{
  balloon_simulation_spec sp = balloon_simulation_defaults();
  sp.turns = rq->turns;
  sp.samples = rq->samples;
  sp.snapshots = rq->snapshots;
  sp.motion = rq->mo;
  sp.amplitude = rq->disturb;
  sp.mode = (int)rq->disturb_mode;
  if (rq->shape_path) {
    sp.shape_n = rq->shape.n;
    sp.shape_s = rq->shape.s;
    for (int c = 0; c < 3; c++) {
      sp.shape_cols[c] = rq->shape.d[c];
      sp.shape_cols[3 + c] = rq->shape.v[c];
    }
  }
  return sp;
}

static int parse(int argc, char **argv, request *rq)
{
  memset(rq, 0, sizeof *rq);
  cli_common_init(&rq->c);
  rq->out_dir = "simulate";
  const balloon_simulation_spec d = balloon_simulation_defaults();   /* the library's defaults */
  rq->turns = d.turns;
  rq->samples = d.samples;
  rq->snapshots = d.snapshots;
  rq->mo = d.motion;
  rq->disturb_mode = d.mode;
  rq->nodes = d.motion.elements;
  rq->max_output = 2.0;
  const int rc = cli_parse(CMD, argc, argv, tables, rq, head);
  if (rc != 0) return rc;
  rq->mo.events = !rq->no_events;
  if ((rq->shape_path || rq->disturb_mode >= 0) && rq->disturb == 0.0) {
    cli_error(CMD, "%s: give the amplitude, --disturb A", rq->shape_path ? "--disturb-shape" : "--disturb-mode");
    return -1;
  }
  if (rq->shape_path && rq->disturb_mode >= 0) {
    cli_error(CMD, "--disturb-shape and --disturb-mode: one disturbance, not both");
    return -1;
  }
  /* the ramp's FROM is the start */
  if (rq->ramp == 1) {
    char v[64];
    snprintf(v, sizeof v, "%.17g", rq->ramp_from);
    if (cli_common_option(CMD, "h", v, &rq->c) < 0) return -1;
  }
  const int targets = rq->t.has_delta0 + rq->t.has_l0 + rq->t.has_pe + (rq->guess_path != NULL);
  if (rq->ramp == 2 && targets == 0) {   /* the balloon of length FROM */
    rq->t.has_l0 = 1;
    rq->t.l0 = rq->ramp_from;
  }
  if (cli_target_check(CMD, &rq->t, rq->guess_path) != 0) return -1;
  if (cli_common_finish(CMD, &rq->c) != 0) return -1;
  rq->mo.elements = (int)rq->nodes;
  if (rq->ramp) {
    rq->mo.ramp_time = 2.0 * pi * rq->ramp_turns;
    if (rq->ramp == 1) {
      rq->mo.ramp_h = 1;
      rq->mo.h_to = rq->ramp_to;
    } else {
      rq->mo.ramp_l0 = 1;
      rq->mo.l0_to = rq->ramp_to;
    }
  }
  /* the planned output refused up front past --max-output, then the run's own ranges */
  const balloon_simulation_spec sp = spec_of(rq);
  const double bytes = balloon_simulation_output_bytes(&sp, rq->frames || rq->animate);
  char why[200];
  if (bytes > rq->max_output * 1e9)
    cli_error(CMD, "the planned output is %.3g GB (--turns %g × --samples %ld rows, a snapshot of --nodes %ld every "
              "--snapshots %ld rows), more than --max-output %g GB: raise it, or fewer of them", bytes / 1e9,
              rq->turns, rq->samples, rq->nodes, rq->snapshots ? rq->snapshots : rq->samples, rq->max_output);
  else if (balloon_simulation_check(&sp, why, sizeof why) != BALLOON_OK)
    cli_error(CMD, "%s", why);
  else
    return 0;
  return -1;
}

/* a series row and a snapshot of the simulation now (libballoon's records) */
static void series_row(FILE *fp, const balloon_simulation *sim)
{
  double v[BALLOON_SERIES_COLUMNS];
  balloon_simulation_series(sim, v);
  balloon_record_series_row(fp, v);
}

static void snapshot_rows(FILE *fp, const balloon_simulation *sim, double *nodes8)
{
  balloon_simulation_snapshot(sim, nodes8);
  balloon_record_snapshot_rows(fp, balloon_simulation_info(sim)->t, balloon_simulation_nodes(sim), nodes8);
}

/* every event, in the order of time, into path (CSV, atomically) */
static int write_events(const char *path, const balloon_motion *mo)
{
  atomic_file af;
  if (atomic_open_here(&af, path) != 0) return -1;
  balloon_record_events_csv(mo, af.fp);   /* a write error: the commit finds it, and its reason */
  return atomic_commit(&af) == 0 ? 0 : -1;
}

static int run(int argc, char **argv);

int cmd_simulate(int argc, char **argv) { return scene_run(CMD, argc, argv, run, tables); }

static int simulate(const request *given);

static int run(int argc, char **argv)
{
  request rq;
  const int pr = parse(argc, argv, &rq);
  if (pr != 0) return pr > 0 ? 0 : EXIT_USAGE;
  if (rq.shape_path && read_shape(rq.shape_path, &rq.shape) != 0) return EXIT_USAGE;
  const int rc = simulate(&rq);
  balloon_shape_table_free(&rq.shape);
  return rc;
}

/* One simulation's state: the request, the steady start, libballoon's
 * simulation, the open files and the frames. */
typedef struct {
  request rq;               /* (the shape's arrays stay the caller's) */
  balloon_solver *s;
  balloon_solution sol;
  balloon_simulation *sim;
  double *nodes8;           /* a snapshot */
  atomic_file series, snaps;
  int files_open;
  double *frame_t;          /* --frames, --animate: the frames' times */
  pictures_frames frames;   /* their files and common window */
  double t0;
} sim;

/* The balloon, the ramp's start checked, the discrete string: 0 or the exit status said. */
static int start_motion(sim *m)
{
  const request *rq = &m->rq;
  m->s = cli_common_solver(CMD, &rq->c);
  if (!m->s) return EXIT_NOSOLVE;
  const int found = cli_find_balloon(CMD, &rq->t, rq->guess_path, m->s, &m->sol, "no balloon to start from");
  if (found != 0) return found;
  if (rq->ramp == 2 && !(fabs(m->sol.shot.l0 - rq->ramp_from) <= 1e-9 * rq->ramp_from)) {
    cli_error(CMD, "--ramp l0:%.10g:…: the balloon found has l0 = %.10g; start the ramp there (or give no target: "
              "the balloon of length FROM)", rq->ramp_from, m->sol.shot.l0);
    return EXIT_USAGE;
  }
  const balloon_simulation_spec sp = spec_of(rq);
  int st;
  m->sim = balloon_simulation_create(m->s, &m->sol.shot, &sp, &st);
  if (!m->sim) {
    cli_error(CMD, "the discrete string (--nodes %ld): %s", rq->nodes, balloon_strerror(st));
    return EXIT_NOSOLVE;
  }
  m->nodes8 = malloc(sizeof(double) * BALLOON_SNAPSHOT_COLUMNS * (size_t)balloon_simulation_nodes(m->sim));
  if (!m->nodes8) {
    cli_error(CMD, "out of memory");
    return EXIT_NOSOLVE;
  }
  return 0;
}

/* The disturbance (a shape, or a mode): 0 or the exit status said. */
static int disturb(sim *m)
{
  const char *why;
  const int st = balloon_simulation_disturb(m->sim, &why);
  if (st == BALLOON_OK) return 0;
  if (m->rq.shape_path) cli_error(CMD, "--disturb-shape: %s: %s", m->rq.shape_path, why);
  else cli_error(CMD, "--disturb %g: %s", m->rq.disturb, why);
  return st == BALLOON_EINVAL || m->rq.shape_path ? EXIT_USAGE : EXIT_NOSOLVE;
}

static void abort_files(sim *m)
{
  if (!m->files_open) return;
  atomic_abort(&m->series);
  atomic_abort(&m->snaps);
  m->files_open = 0;
}

/* series.csv and snapshots.csv opened with their first rows; the frames'
 * folder and first frame (--frames, --animate): 0 or the exit status said. */
static int open_files(sim *m)
{
  request *rq = &m->rq;
  char path[4300];
  snprintf(path, sizeof path, "%s/series.csv", rq->out_dir);
  if (atomic_open_here(&m->series, path) != 0) {
    cli_error(CMD, "cannot write '%s': %s", path, atomic_last_reason());
    return EXIT_IO;
  }
  snprintf(path, sizeof path, "%s/snapshots.csv", rq->out_dir);
  if (atomic_open_here(&m->snaps, path) != 0) {
    cli_error(CMD, "cannot write '%s': %s", path, atomic_last_reason());
    atomic_abort(&m->series);
    return EXIT_IO;
  }
  m->files_open = 1;
  balloon_record_series_header(m->series.fp);
  balloon_record_snapshots_header(m->snaps.fp);
  series_row(m->series.fp, m->sim);
  snapshot_rows(m->snaps.fp, m->sim, m->nodes8);
  pictures_frames_init(&m->frames);
  if (!rq->frames && !rq->animate) return 0;
  /* --frames: one at every snapshot (the frames' CSV: --animate's too) */
  const balloon_simulation_spec sp = spec_of(rq);
  const long most = balloon_simulation_snapshot_count(&sp) + 1;
  const long limit = rq->animate ? PICTURES_ANIMATE_MAX : 100000;
  snprintf(path, sizeof path, "%s/frames", rq->out_dir);
  struct stat lst;
  if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)) {
    cli_error(CMD, "--frames: '%s' is a symbolic link: not followed (the frames go in --out only); remove it", path);
    abort_files(m);
    return EXIT_IO;
  }
  if (most > limit || outdir_make(path) != 0 || !(m->frame_t = malloc(sizeof(double) * (size_t)most))) {
    if (most > limit)
      cli_error(CMD, "%s: %ld snapshots, more than %ld: raise --snapshots", rq->animate ? "--animate" : "--frames",
                most - 1, limit);
    else
      cli_error(CMD, "--frames: cannot make '%s'", path);
    abort_files(m);
    return most > limit ? EXIT_USAGE : EXIT_IO;
  }
  if (!rq->frames) rq->frames = 2;   /* the CSV only */
  m->frame_t[m->frames.n] = 0.0;
  if (pictures_frame_csv(&m->frames, rq->out_dir, balloon_simulation_nodes(m->sim), m->nodes8) != 0) rq->frames = -1;
  return 0;
}

/* The motion to --turns, a series row per sample, a snapshot (and frame)
 * every --snapshots rows; where the integration fails it stops, said. */
static void integrate(sim *m)
{
  request *rq = &m->rq;
  int st = CONT_CONTINUE;
  while (st == CONT_CONTINUE && (st = balloon_simulation_step(m->sim)) != BALLOON_EINTEGRATE) {
    series_row(m->series.fp, m->sim);
    if (balloon_simulation_snapshot_due(m->sim)) {
      snapshot_rows(m->snaps.fp, m->sim, m->nodes8);
      if (rq->frames > 0) {
        m->frame_t[m->frames.n] = balloon_simulation_info(m->sim)->t;
        if (pictures_frame_csv(&m->frames, rq->out_dir, balloon_simulation_nodes(m->sim), m->nodes8) != 0)
          rq->frames = -1;
      }
    }
  }
  if (!balloon_simulation_complete(m->sim)) {
    const double t = balloon_simulation_info(m->sim)->t;
    cli_error(CMD, "the integration failed at t = %.6g (turn %.4g): series.csv ends there", t, t / (2.0 * pi));
  }
}

/* events.csv, the series committed, run.json: 0 or EXIT_IO said; *run the record */
static int write_results(sim *m, json_t **run)
{
  const request *rq = &m->rq;
  char path[4300];
  if (rq->mo.events) {
    snprintf(path, sizeof path, "%s/events.csv", rq->out_dir);
    if (write_events(path, balloon_simulation_motion(m->sim)) != 0) {
      cli_error(CMD, "cannot write '%s': %s", path, atomic_last_reason());
      abort_files(m);
      return EXIT_IO;
    }
  }
  m->files_open = 0;
  if (atomic_commit(&m->series) != 0) {
    atomic_abort(&m->snaps);
    cli_error(CMD, "cannot write '%s/series.csv': %s", rq->out_dir, atomic_last_reason());
    return EXIT_IO;
  }
  if (atomic_commit(&m->snaps) != 0) {
    cli_error(CMD, "cannot write '%s/snapshots.csv': %s", rq->out_dir, atomic_last_reason());
    return EXIT_IO;
  }
  *run = balloon_record_simulation_run(m->sim, m->s, &m->sol, rq->shape_path, cli_now() - m->t0);
  snprintf(path, sizeof path, "%s/run.json", rq->out_dir);
  if (report_write_json(path, *run) != 0) {
    cli_error(CMD, "cannot write '%s': %s", path, atomic_last_reason());
    return EXIT_IO;
  }
  return 0;
}

/* --plot, --frames, --animate: 0, or EXIT_IO when the frames could not be written */
static int pictures(const sim *m)
{
  const request *rq = &m->rq;
  if (rq->plot && pictures_series(rq->out_dir) != 0) cli_error(CMD, "warning: --plot: the picture could not be drawn");
  if (rq->frames < 0) {
    cli_error(CMD, "--frames: cannot write the frames in '%s/frames': %s", rq->out_dir, atomic_last_reason());
    return EXIT_IO;
  }
  if (rq->frames == 1 && pictures_frame_views(&m->frames, rq->out_dir, m->frame_t) != 0)
    cli_error(CMD, "warning: --frames: the pictures could not be drawn (the frames' CSV are there)");
  if (rq->animate && rq->frames > 0 && pictures_animation(&m->frames, rq->out_dir, m->frame_t) != 0)
    cli_error(CMD, "warning: --animate: the animation could not be drawn (the frames' CSV are there)");
  return 0;
}

/* The files of an earlier run that this one will not write again: its
 * own names only (events.csv without events, animation.gif without
 * --animate, series.png without --plot, and every frame: a shorter run's
 * frames would sit beside a longer one's) */
static void remove_stale(const request *rq)
{
  char path[4300];
  const char *unless[][2] = {{"events.csv", rq->mo.events ? "" : NULL}, {"animation.gif", rq->animate ? "" : NULL},
                             {"series.png", rq->plot ? "" : NULL}, {"series.svg", rq->plot ? "" : NULL}};
  for (size_t k = 0; k < sizeof unless / sizeof *unless; k++) {
    if (unless[k][1]) continue;
    snprintf(path, sizeof path, "%s/%s", rq->out_dir, unless[k][0]);
    unlink(path);
  }
  pictures_remove_frames(rq->out_dir);
}

static int simulate(const request *given)
{
  static const char *const outputs[] = {"series.csv", "snapshots.csv", "events.csv", "run.json", "series.png",
                                        "animation.gif", NULL};
  if (cli_output_dir(CMD, "--out", given->out_dir, outputs) != 0) return EXIT_IO;
  int lock = -1;
  if (cli_lock_dir(CMD, "--out", given->out_dir, &lock) != 0) return EXIT_IO;
  remove_stale(given);
  sim m = {.rq = *given, .t0 = cli_now()};
  json_t *run = NULL;
  int rc = start_motion(&m);
  if (rc == 0) rc = disturb(&m);
  if (rc == 0) rc = open_files(&m);
  if (rc == 0) {
    integrate(&m);
    rc = write_results(&m, &run);
  }
  if (rc == 0) rc = pictures(&m);
  if (rc == 0) {
    const balloon_motion_info *in = balloon_simulation_info(m.sim);
    printf("simulate: %.4g turns, %d elements, %ld steps, %.3g s; energy %.10g -> %.10g; %zu loop-count changes",
           in->t / (2.0 * pi), (int)m.rq.nodes, in->steps, cli_now() - m.t0, balloon_simulation_energy_start(m.sim),
           in->energy, json_array_size(json_object_get(run, "events")));
    if (m.rq.mo.events)
      printf(", %lld passages through the axis", (long long)json_integer_value(json_object_get(run, "axis_passages")));
    printf(" -> %s\n", m.rq.out_dir);
    if (!balloon_simulation_complete(m.sim)) rc = EXIT_NOSOLVE;
  }
  abort_files(&m);
  free(m.frame_t);
  json_decref(run);
  free(m.nodes8);
  balloon_simulation_free(m.sim);
  balloon_solver_free(m.s);
  close(lock);
  return rc;
}
