/* cmd_batch.c — `balloon batch`: the paper's figures from scene files.
 *
 * Every curve of every scene is a job (src/jobs/): a child process of
 * this program running the curve's command (trace, folds or solve
 * --shape), so that getopt's and PLplot's global state never meet, run
 * by worker threads, one per core unless --jobs says otherwise.  A job
 * whose command line (and the program version) hashes to the value
 * stored beside its outputs is current and skipped: re-running a batch,
 * or resuming an interrupted one, redoes only what is missing or stale.
 * Each scene then gets its picture (`balloon plot`), redrawn whenever its
 * inputs' hash changed, and run.json with its metadata; every file is
 * written whole or not at all.  One batch at a time holds an output
 * folder (flock), and children die with the batch. */
#define _GNU_SOURCE
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "atomic.h"
#include "commands.h"
#include "jobs.h"
#include "optable.h"
#include "options.h"
#include "outdir.h"
#include "pictures.h"
#include "report.h"
#include "scene.h"

static const char *const CMD = "batch";

typedef jobs_argv argvec;

/* a scene's curve, the job that computes it */
typedef struct {
  const scene *sc;
  const scene_curve *cv;
} curve_job;

static void oom(void)
{
  cli_error(CMD, "out of memory");
  exit(EXIT_NOSOLVE);
}

static void push(argvec *a, char *s)
{
  if (jobs_argv_push(a, s) != 0) oom();
}

static void build_job(jobs_job *j, curve_job *cj, const char *self, const char *out, const char *rtol,
                      int with_stability)
{
  const scene *sc = cj->sc;
  const scene_curve *cv = cj->cv;
  memset(j, 0, sizeof *j);
  j->user = cj;
  j->exit_io = EXIT_IO;
  j->output = balloon_scene_output(sc);
  j->dir = jobs_str("%s/%s/curves/%s", out, sc->name, cv->name);
  if (!j->dir) oom();
  jobs_argv *a = &j->args;
  int bad = jobs_argv_push(a, strdup(self)) | jobs_argv_push(a, strdup(balloon_scene_command(sc)));
  for (int k = 0; k < sc->ncommon; k++) bad |= scene_push_kv(a, &sc->common[k]);
  for (int k = 0; k < cv->nkv; k++) bad |= scene_push_kv(a, &cv->kv[k]);
  const char *own = balloon_scene_option(sc);   /* (--no-stability: a trace scene's left out) */
  if (own && (with_stability || strcmp(own, "--stability") != 0)) bad |= jobs_argv_push(a, strdup(own));
  if (rtol) bad |= jobs_argv_push(a, strdup("--rtol")) | jobs_argv_push(a, strdup(rtol));
  if (sc->kind == SCENE_SHAPES) j->capture = "solution.json";
  bad |= jobs_argv_push(a, strdup(j->capture ? "--shape" : "--out"));
  bad |= jobs_argv_push(a, j->capture ? jobs_str("%s/shape.csv", j->dir) : strdup(j->dir));
  if (bad) oom();
  j->hash = jobs_hash(&j->args, 1, BALLOON_VERSION);
}

static int by_name(const void *a, const void *b)
{
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* the .ini files of dir, by name */
static int list_scenes(const char *dir, argvec *paths)
{
  DIR *d = opendir(dir);
  if (!d) return -1;
  struct dirent *e;
  while ((e = readdir(d))) {
    size_t l = strlen(e->d_name);
    if (l > 4 && strcmp(e->d_name + l - 4, ".ini") == 0) push(paths, jobs_str("%s/%s", dir, e->d_name));
  }
  closedir(d);
  qsort(paths->v, (size_t)paths->n, sizeof *paths->v, by_name);
  return paths->n;
}

/* The output folder, before any work: writable, one batch at a time
 * (flock on OUT/.lock, held until exit), every scene's and curve's folder
 * made, and the temporaries of killed runs removed.  0 or EXIT_IO (said). */
static int prepare_output(const char *out, const scene *scenes, int nsc, int single_process, int *lock_fd)
{
  if (cli_output_dir(CMD, "--out", out, NULL) != 0) return EXIT_IO;
  if (cli_lock_dir(CMD, "--out", out, lock_fd) != 0) return EXIT_IO;
  char path[8300];
  for (int k = 0; k < nsc; k++) {
    snprintf(path, sizeof path, "%s/%s", out, scenes[k].name);
    for (int c = -1; c < scenes[k].ncurves; c++) {
      char dir[8400];
      if (c < 0) snprintf(dir, sizeof dir, "%s", path);
      else snprintf(dir, sizeof dir, "%s/curves/%s", path, scenes[k].curves[c].name);
      if (outdir_make(dir) != 0) {
        cli_error(CMD, "--out: cannot create '%s': %s", dir, strerror(errno));
        return EXIT_IO;
      }
      atomic_clean_dir(dir, single_process);
    }
    snprintf(path, sizeof path, "%s/%s/curves", out, scenes[k].name);
    atomic_clean_dir(path, single_process);
  }
  return 0;
}

/* ---- the command ------------------------------------------------------------ */

typedef struct {
  const char *out, *rtol_text;
  double rtol;
  int has_rtol, no_stability;
  long jobs;
} batch_request;

static const char head[] = "usage: balloon batch [--out DIR] [--jobs N] [--rtol X] [--no-stability] [SCENE.ini...]\n\n"
                           "  SCENE.ini...      scene files [every one in data/scenes/]\n";

static const cli_opt batch_opts[] = {
  CLI_STRING("out", batch_request, out, "DIR", "one sub-folder per scene [figures]; one batch at a time per DIR"),
  CLI_LONG("jobs", batch_request, jobs, CLI_NO_FLAG, 1, 1024, "N", "curves computed at once [the number of cores]"),
  CLI_NUMBER("rtol", batch_request, rtol, CLI_GIVEN(batch_request, has_rtol), 1e-14, 1e-2, "X",
             "override every scene's accuracy (e.g. a fast check)"),
  CLI_FLAG("no-stability", batch_request, no_stability,
           "trace without the spectra even where a scene asks for them\n(stability = true): the curves alone, faster"),
  CLI_HEADING("\nexit: 0 all done; 2 a bad scene or option; 3 a curve or picture failed;\n"
              "      4 an output could not be written (or DIR is in use)"),
  CLI_END,
};

/* The scene files named (or every one in data/scenes/), loaded; two of
 * one name refused.  0, or EXIT_USAGE said. */
static int load_scenes(const batch_request *rq, int argc, char **argv, scene **out, int *nsc, int *njobs)
{
  argvec paths = {0};
  if (optind < argc) {
    for (int k = optind; k < argc; k++) push(&paths, strdup(argv[k]));
  } else {
    const char *dir = access("data/scenes", F_OK) == 0 ? "data/scenes" : BALLOON_SCENES_DIR;
    if (list_scenes(dir, &paths) <= 0) {
      cli_error(CMD, "no scene files in '%s'", dir);
      jobs_argv_free(&paths);
      return EXIT_USAGE;
    }
  }
  scene *scenes = calloc((size_t)paths.n, sizeof *scenes);
  if (!scenes) oom();
  int rc = 0;
  *njobs = 0;
  for (int k = 0; k < paths.n && rc == 0; k++) {
    char err[1400];
    if (balloon_scene_load(paths.v[k], &scenes[k], err, sizeof err) != 0) {
      cli_error(CMD, "%s", err);
      rc = EXIT_USAGE;
      break;
    }
    /* one folder per scene name: two scenes of one name would mix */
    for (int j = 0; j < k && rc == 0; j++)
      if (strcmp(scenes[j].name, scenes[k].name) == 0) {
        cli_error(CMD, "%s and %s are both scene '%s': they would share %s/%s; rename one", scenes[j].path,
                  scenes[k].path, scenes[k].name, rq->out, scenes[k].name);
        rc = EXIT_USAGE;
      }
    *njobs += scenes[k].ncurves;
  }
  *nsc = paths.n;
  jobs_argv_free(&paths);
  if (rc) free(scenes);
  else *out = scenes;
  return rc;
}

/* A failed curve, said: the scene's line, and why (the command's own
 * first words, or what went wrong around it). */
static void say_failed(const jobs_job *jb)
{
  const curve_job *cj = jb->user;
  char first[9000];
  jobs_failure_cause(jb, first, sizeof first);
  if (jb->why[0] && !first[0])
    cli_error(CMD, "%s:%d: [curve %s] failed: %s", cj->sc->path, cj->cv->line, cj->cv->name, jb->why);
  else
    cli_error(CMD, "%s:%d: [curve %s] failed (exit %d)%s%s; log: %s.log", cj->sc->path, cj->cv->line, cj->cv->name,
              jb->status, first[0] ? ": " : "", first[0] ? first : jb->why, jb->dir);
}

/* A curve's entry in run.json. */
static json_t *curve_json(const jobs_job *jb, int rank)
{
  const scene_curve *cv = ((const curve_job *)jb->user)->cv;
  char hs[32];
  snprintf(hs, sizeof hs, "%016llx", jb->hash);
  json_t *o = json_object();
  json_object_set_new(o, "name", json_string(cv->name));
  json_object_set_new(o, "label", json_string(cv->label));
  json_object_set_new(o, "hash", json_string(hs));
  json_object_set_new(o, "status", json_integer(jb->status));
  json_object_set_new(o, "skipped", json_boolean(jb->skipped));
  json_object_set_new(o, "seconds", json_real(jb->seconds));
  json_object_set_new(o, "rank", json_integer(rank));
  json_t *args = json_array();
  for (int a = 1; a < jb->args.n; a++) json_array_append_new(args, json_string(jb->args.v[a]));
  json_object_set_new(o, "command", args);
  return o;
}

/* The scene's picture, drawn unless it is current: its inputs (its
 * command line and every curve's hash) hash to what was stored when it
 * was drawn.  0, or 1 failed (said; *io_failed for a write). */
static int draw_scene(const char *self, const scene *sc, const char *out, unsigned long long fig_hash, int redone,
                      int *io_failed)
{
  argvec pa = {0};
  if (pictures_scene_args(&pa, self, sc, out) != 0) oom();
  fig_hash = jobs_hash_word(fig_hash ^ jobs_hash(&pa, 1, BALLOON_VERSION), "figure");
  char fig[8300], svg[8300], fig_hash_path[8300];
  snprintf(fig, sizeof fig, "%s/%s/figure.png", out, sc->name);
  snprintf(svg, sizeof svg, "%s/%s/figure.svg", out, sc->name);
  snprintf(fig_hash_path, sizeof fig_hash_path, "%s/%s/.figure-hash", out, sc->name);
  const int current =
    !redone && access(fig, F_OK) == 0 && access(svg, F_OK) == 0 && jobs_has_hash(fig_hash_path, fig_hash);
  int failed = 0;
  if (!current) {
    char log[8300], why[512] = "";
    snprintf(log, sizeof log, "%s/%s/plot.log", out, sc->name);
    unlink(fig_hash_path);
    const int prc = jobs_spawn(pa.v[0], pa.v, JOBS_TO_LOG, log, why, sizeof why);
    if (prc != 0) {
      if (why[0] && prc < 0) cli_error(CMD, "%s: the picture failed: %s", sc->path, why);
      else cli_error(CMD, "%s: the picture failed (exit %d); see %s", sc->path, prc, log);
      failed = 1;
      *io_failed |= prc == EXIT_IO || prc < 0;
    } else if (jobs_write_hash(fig_hash_path, fig_hash) != 0) {
      cli_error(CMD, "--out: cannot write '%s': %s", fig_hash_path, strerror(errno));
      failed = *io_failed = 1;
    }
  }
  jobs_argv_free(&pa);
  return failed;
}

/* One scene's outcome (its curves from jobs[0 ..)): the failures said,
 * the picture, run.json.  1 when anything of it failed. */
static int finish_scene(const char *self, const scene *sc, const jobs_job *jobs, int first_job, int ranks,
                        const batch_request *rq, int *io_failed)
{
  int failed = 0, redone = 0;
  json_t *curves = json_array();
  unsigned long long fig_hash = JOBS_HASH_SEED;
  for (int c = 0; c < sc->ncurves; c++) {
    const jobs_job *jb = &jobs[c];
    if (jb->status != 0) {
      say_failed(jb);
      failed = 1;
      *io_failed |= jb->status == EXIT_IO;
    }
    redone |= !jb->skipped;
    char hs[32];
    snprintf(hs, sizeof hs, "%016llx", jb->hash);
    fig_hash = jobs_hash_word(fig_hash, hs);
    json_array_append_new(curves, curve_json(jb, (first_job + c) % ranks));
  }
  if (!failed) failed = draw_scene(self, sc, rq->out, fig_hash, redone, io_failed);
  json_t *run = json_object();
  json_object_set_new(run, "program", json_string("balloon " BALLOON_VERSION));
  json_object_set_new(run, "scene", json_string(sc->path));
  char hs[32];
  snprintf(hs, sizeof hs, "%016llx", sc->hash);
  json_object_set_new(run, "scene_hash", json_string(hs));
  json_object_set_new(run, "title", json_string(sc->title));
  json_object_set_new(run, "command", json_string(balloon_scene_command(sc)));
  if (rq->has_rtol) json_object_set_new(run, "rtol_override", json_string(rq->rtol_text));
  json_object_set_new(run, "curves", curves);
  json_object_set_new(run, "ok", json_boolean(!failed));
  char path[8300];
  snprintf(path, sizeof path, "%s/%s/run.json", rq->out, sc->name);
  if (report_write_json(path, run) != 0) {
    cli_error(CMD, "--out: cannot write '%s': %s", path, strerror(errno));
    failed = *io_failed = 1;
  }
  json_decref(run);
  return failed;
}

/* the --rtol given, as the text the curves' commands take */
static const char *rtol_text(int argc, char **argv)
{
  const char *t = NULL;
  for (int k = 1; k < argc; k++) {
    if (strcmp(argv[k], "--") == 0) break;
    if (strcmp(argv[k], "--rtol") == 0 && k + 1 < argc) t = argv[++k];
    else if (strncmp(argv[k], "--rtol=", 7) == 0) t = argv[k] + 7;
  }
  return t;
}

/* The curves computed, then (on rank 0) every scene's outcome: the exit status. */
static int run_scenes(const batch_request *rq, const char *self, scene *scenes, int nsc, int njobs, int rank,
                      int ranks)
{
  jobs_job *jobs = calloc((size_t)njobs, sizeof *jobs);
  curve_job *cj = calloc((size_t)njobs, sizeof *cj);
  if (!jobs || !cj) oom();
  for (int k = 0, j = 0; k < nsc; k++)
    for (int c = 0; c < scenes[k].ncurves; c++, j++) {
      cj[j] = (curve_job){&scenes[k], &scenes[k].curves[c]};
      build_job(&jobs[j], &cj[j], self, rq->out, rq->rtol_text, !rq->no_stability);
    }
  const double t0 = cli_now();
  const int progress = isatty(2);
  if (jobs_run(jobs, njobs, (int)rq->jobs, progress, CMD) != 0) oom();
  int rc = 0;
  if (rank == 0) {
    int io_failed = 0, failed_any = 0;
    for (int k = 0, j = 0; k < nsc; j += scenes[k].ncurves, k++)
      failed_any |= finish_scene(self, &scenes[k], &jobs[j], j, ranks, rq, &io_failed);
    rc = io_failed ? EXIT_IO : failed_any ? EXIT_NOSOLVE : 0;
    if (progress || rc) fprintf(stderr, "batch: %d scenes, %d curves, %.1f s\n", nsc, njobs, cli_now() - t0);
  }
  for (int j = 0; j < njobs; j++) {
    jobs_argv_free(&jobs[j].args);
    free(jobs[j].dir);
  }
  free(jobs);
  free(cj);
  return rc;
}

int cmd_batch(int argc, char **argv)
{
  batch_request rq = {.out = "figures", .jobs = sysconf(_SC_NPROCESSORS_ONLN)};
  const cli_table tables[] = {{batch_opts, 0}, {NULL, 0}};
  int first;
  const int pr = cli_parse_operands(CMD, argc, argv, tables, &rq, head, &first);
  if (pr != 0) return pr > 0 ? 0 : EXIT_USAGE;
  optind = first;
  rq.rtol_text = rq.has_rtol ? rtol_text(first, argv) : NULL;
  scene *scenes = NULL;
  int nsc = 0, njobs = 0;
  int rc = load_scenes(&rq, argc, argv, &scenes, &nsc, &njobs);
  if (rc) return rc;
  char self[4096];
  const ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
  if (len <= 0) {
    cli_error(CMD, "cannot find this program's own path");
    free(scenes);
    return EXIT_IO;
  }
  self[len] = '\0';
  int rank, ranks;
  jobs_begin(&rank, &ranks);
  /* rank 0 checks and locks the output (and, alone, may remove every
   * temporary in it); the others wait for its word */
  int lock_fd = -1;
  rc = rank == 0 ? prepare_output(rq.out, scenes, nsc, ranks == 1, &lock_fd) : 0;
  jobs_share(&rc);
  if (rc == 0) {
    rc = run_scenes(&rq, self, scenes, nsc, njobs, rank, ranks);
    jobs_share(&rc);
  }
  jobs_end();
  if (lock_fd >= 0) close(lock_fd);
  free(scenes);
  return rc;
}
