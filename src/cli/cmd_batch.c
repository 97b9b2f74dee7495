/* cmd_batch.c — `balloon batch`: the paper's figures from scene files.
 *
 * Every curve of every scene is a job: a child process of this program
 * running the curve's command (trace, folds or solve --shape), so that
 * getopt's and PLplot's global state never meet.  Worker threads, one per
 * core unless --jobs says otherwise, take jobs from a shared queue.  A
 * job whose command line (and the program version) hashes to the value
 * stored beside its outputs is current and skipped: re-running a batch,
 * or resuming an interrupted one, redoes only what is missing or stale.
 * Each scene then gets its picture (`balloon plot`) and run.json with its
 * metadata; every file is written whole or not at all. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <pthread.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#include "commands.h"
#include "options.h"
#include "report.h"
#include "scene.h"

#ifdef BALLOON_HAVE_MPI
#include <mpi.h>
#endif

extern char **environ;

static const char *const CMD = "batch";

enum { MAX_SCENES = 64, MAX_ARGS = 160 };

typedef struct {
  const scene *sc;
  const scene_curve *cv;
  char dir[4200];          /* the curve's output folder */
  char *argv[MAX_ARGS];
  int argc;
  unsigned long long hash;
  int skipped, status;     /* status: 0 ok, else the child's exit code or −1 */
  double seconds;
} job;

typedef struct {
  job *jobs;
  int njobs, next, done, mine;   /* mine: jobs of this rank */
  int rank, size;          /* MPI: this process runs jobs j ≡ rank (mod size) */
  int progress;
  pthread_mutex_t lock;
} queue;

static char *dupf(const char *fmt, const char *a, const char *b)
{
  size_t n = strlen(fmt) + strlen(a) + (b ? strlen(b) : 0) + 1;
  char *s = malloc(n);
  snprintf(s, n, fmt, a, b ? b : "");
  return s;
}

static void push(job *j, char *s)
{
  if (j->argc < MAX_ARGS - 1) j->argv[j->argc++] = s;
  j->argv[j->argc] = NULL;
}

static void push_kv(job *j, const scene_kv *kv)
{
  if (strcmp(kv->key, "switch") == 0) {
    if (strcmp(kv->value, "false") != 0 && strcmp(kv->value, "0") != 0) push(j, strdup("--switch"));
    return;
  }
  push(j, dupf("--%s%s", kv->key, NULL));
  push(j, strdup(kv->value));
}

static unsigned long long fnv(unsigned long long h, const char *s)
{
  for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ull;
  return (h ^ 0xff) * 1099511628211ull;
}

static void build_job(job *j, const char *self, const scene *sc, const scene_curve *cv,
                      const char *out, const char *rtol)
{
  memset(j, 0, sizeof *j);
  j->sc = sc;
  j->cv = cv;
  snprintf(j->dir, sizeof j->dir, "%s/%s/curves/%s", out, sc->name, cv->name);
  push(j, strdup(self));
  push(j, strdup(scene_command(sc)));
  for (int k = 0; k < sc->ncommon; k++) push_kv(j, &sc->common[k]);
  for (int k = 0; k < cv->nkv; k++) push_kv(j, &cv->kv[k]);
  if (rtol) {
    push(j, strdup("--rtol"));
    push(j, strdup(rtol));
  }
  if (sc->kind == SCENE_SHAPES) {
    push(j, strdup("--shape"));
    push(j, dupf("%s/shape.csv", j->dir, NULL));
  } else {
    push(j, strdup("--out"));
    push(j, strdup(j->dir));
  }
  unsigned long long h = fnv(1469598103934665603ull, BALLOON_VERSION);
  for (int k = 1; k < j->argc; k++) h = fnv(h, j->argv[k]);
  j->hash = h;
}

static const char *main_output(const scene *sc)
{
  return sc->kind == SCENE_TRACE ? "branch.csv" : sc->kind == SCENE_FOLDS ? "folds.csv" : "shape.csv";
}

static int is_current(const job *j)
{
  char path[4300], buf[64];
  snprintf(path, sizeof path, "%s/%s", j->dir, main_output(j->sc));
  if (access(path, F_OK) != 0) return 0;
  snprintf(path, sizeof path, "%s/.hash", j->dir);
  FILE *fp = fopen(path, "r");
  if (!fp) return 0;
  int ok = fgets(buf, sizeof buf, fp) && strtoull(buf, NULL, 16) == j->hash;
  fclose(fp);
  return ok;
}

static int write_text(const char *path, const char *text)
{
  char tmp[4400];
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
  FILE *fp = fopen(tmp, "w");
  if (!fp) return -1;
  fputs(text, fp);
  if (fclose(fp) != 0 || rename(tmp, path) != 0) {
    unlink(tmp);
    return -1;
  }
  return 0;
}

/* run argv with stdout to out_path (or /dev/null) and stderr to log_path */
static int spawn_wait(char **argv, const char *out_path, const char *log_path)
{
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_path ? out_path : "/dev/null", O_WRONLY | O_CREAT | O_TRUNC, 0666);
  posix_spawn_file_actions_addopen(&fa, 2, log_path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
  pid_t pid;
  int rc = posix_spawn(&pid, argv[0], &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static void run_job(job *j)
{
  if (is_current(j)) {
    j->skipped = 1;
    return;
  }
  if (cli_make_dirs(j->dir) != 0) {
    j->status = -1;
    return;
  }
  char log[4300], out[4300], tmp[4400], hashfile[4300], hash[32];
  snprintf(log, sizeof log, "%s.log", j->dir);
  snprintf(out, sizeof out, "%s/solution.json", j->dir);
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", out, (long)getpid());
  double t0 = cli_now();
  int rc = spawn_wait(j->argv, j->sc->kind == SCENE_SHAPES ? tmp : NULL, log);
  j->seconds = cli_now() - t0;
  if (j->sc->kind == SCENE_SHAPES) {
    if (rc == 0) rename(tmp, out);
    else unlink(tmp);
  }
  j->status = rc;
  if (rc == 0) {
    snprintf(hashfile, sizeof hashfile, "%s/.hash", j->dir);
    snprintf(hash, sizeof hash, "%016llx\n", j->hash);
    write_text(hashfile, hash);
  }
}

static void show_progress(queue *q)
{
  if (!q->progress) return;
  int width = 40, filled = q->mine ? q->done * width / q->mine : width;
  char bar[64];
  for (int k = 0; k < width; k++) bar[k] = k < filled ? '#' : '.';
  bar[width] = '\0';
  fprintf(stderr, "\rbatch: [%s] %d/%d curves", bar, q->done, q->mine);
  if (q->done == q->mine) fputc('\n', stderr);
}

static void *worker(void *arg)
{
  queue *q = arg;
  for (;;) {
    pthread_mutex_lock(&q->lock);
    int k = -1;
    while (q->next < q->njobs && k < 0) {
      int j = q->next++;
      if (j % q->size == q->rank) k = j;
    }
    pthread_mutex_unlock(&q->lock);
    if (k < 0) return NULL;
    run_job(&q->jobs[k]);
    pthread_mutex_lock(&q->lock);
    q->done++;
    show_progress(q);
    pthread_mutex_unlock(&q->lock);
  }
}

static int plot_scene(const char *self, const scene *sc, const char *out)
{
  char *argv[MAX_ARGS];
  int n = 0;
  char fig[4200], log[4300];
  snprintf(fig, sizeof fig, "%s/%s/figure", out, sc->name);
  snprintf(log, sizeof log, "%s/%s/plot.log", out, sc->name);
  argv[n++] = (char *)self;
  argv[n++] = "plot";
  argv[n++] = "--file";
  argv[n++] = (char *)main_output(sc);
  argv[n++] = "--x";
  argv[n++] = (char *)sc->x;
  argv[n++] = "--y";
  argv[n++] = (char *)sc->y;
  if (sc->title[0]) { argv[n++] = "--title"; argv[n++] = (char *)sc->title; }
  if (sc->xlim[0]) { argv[n++] = "--xlim"; argv[n++] = (char *)sc->xlim; }
  if (sc->ylim[0]) { argv[n++] = "--ylim"; argv[n++] = (char *)sc->ylim; }
  for (int k = 0; k < sc->ncurves; k++)
    if (sc->curves[k].label[0]) { argv[n++] = "--label"; argv[n++] = (char *)sc->curves[k].label; }
  argv[n++] = "--out";
  argv[n++] = fig;
  char dirs[SCENE_MAX_CURVES][4200];
  for (int k = 0; k < sc->ncurves && n < MAX_ARGS - 1; k++) {
    snprintf(dirs[k], sizeof dirs[k], "%s/%s/curves/%s", out, sc->name, sc->curves[k].name);
    argv[n++] = dirs[k];
  }
  argv[n] = NULL;
  return spawn_wait(argv, NULL, log);
}

static int list_scenes(const char *dir, char paths[][1024], int max)
{
  DIR *d = opendir(dir);
  if (!d) return -1;
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)) && n < max) {
    size_t l = strlen(e->d_name);
    if (l > 4 && strcmp(e->d_name + l - 4, ".ini") == 0) snprintf(paths[n++], 1024, "%s/%s", dir, e->d_name);
  }
  closedir(d);
  /* a stable order: by name */
  for (int i = 0; i < n; i++)
    for (int k = i + 1; k < n; k++)
      if (strcmp(paths[k], paths[i]) < 0) {
        char t[1024];
        memcpy(t, paths[i], 1024);
        memcpy(paths[i], paths[k], 1024);
        memcpy(paths[k], t, 1024);
      }
  return n;
}

int cmd_batch(int argc, char **argv)
{
  static const struct option opts[] = {
    {"out", required_argument, NULL, 'o'}, {"jobs", required_argument, NULL, 'j'},
    {"rtol", required_argument, NULL, 'r'}, {"help", no_argument, NULL, 'h'}, {NULL, 0, NULL, 0}};
  const char *out = "figures", *rtol = NULL;
  long jobs = sysconf(_SC_NPROCESSORS_ONLN);
  int c, idx;
  opterr = 0;
  optind = 1;
  while ((c = getopt_long(argc, argv, ":", opts, &idx)) != -1) {
    switch (c) {
    case 'o': out = optarg; break;
    case 'j': if (!cli_int(CMD, "--jobs", optarg, 1, 1024, &jobs)) return EXIT_USAGE; break;
    case 'r': {
      double v;
      if (!cli_number(CMD, "--rtol", optarg, &v) || !(v >= 1e-14 && v <= 1e-2)) {
        cli_error(CMD, "--rtol: must lie in [1e-14, 1e-2], got '%s'", optarg);
        return EXIT_USAGE;
      }
      rtol = optarg;
      break;
    }
    case 'h':
      puts("usage: balloon batch [--out DIR] [--jobs N] [--rtol X] [SCENE.ini...]\n"
           "\n"
           "  SCENE.ini...  scene files [every one in data/scenes/]\n"
           "  --out DIR     one sub-folder per scene [figures]\n"
           "  --jobs N      curves computed at once [the number of cores]\n"
           "  --rtol X      override every scene's accuracy (e.g. a fast check)");
      return 0;
    default: cli_bad_option(CMD, c, argv); return EXIT_USAGE;
    }
  }
  static char paths[MAX_SCENES][1024];
  int nsc = 0;
  if (optind < argc) {
    for (int k = optind; k < argc && nsc < MAX_SCENES; k++) snprintf(paths[nsc++], 1024, "%s", argv[k]);
  } else {
    const char *dir = access("data/scenes", F_OK) == 0 ? "data/scenes" : BALLOON_SCENES_DIR;
    nsc = list_scenes(dir, paths, MAX_SCENES);
    if (nsc <= 0) {
      cli_error(CMD, "no scene files in '%s'", dir);
      return EXIT_USAGE;
    }
  }
  scene *scenes = calloc((size_t)nsc, sizeof *scenes);
  int njobs = 0;
  for (int k = 0; k < nsc; k++) {
    char err[1400];
    if (scene_load(paths[k], &scenes[k], err, sizeof err) != 0) {
      cli_error(CMD, "%s", err);
      free(scenes);
      return EXIT_USAGE;
    }
    njobs += scenes[k].ncurves;
  }
  char self[4096];
  ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
  if (len <= 0) {
    cli_error(CMD, "cannot find this program's own path");
    free(scenes);
    return EXIT_IO;
  }
  self[len] = '\0';

  queue q = {calloc((size_t)njobs, sizeof(job)), njobs, 0, 0, 0, 0, 1, isatty(2), PTHREAD_MUTEX_INITIALIZER};
#ifdef BALLOON_HAVE_MPI
  int mpi_on = 0;
  MPI_Initialized(&mpi_on);
  int provided;
  /* worker threads never call MPI: the main thread does, after joining them */
  if (!mpi_on) MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &q.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &q.size);
  if (q.rank != 0) q.progress = 0;
#endif
  for (int k = 0, j = 0; k < nsc; k++)
    for (int c2 = 0; c2 < scenes[k].ncurves; c2++)
      build_job(&q.jobs[j++], self, &scenes[k], &scenes[k].curves[c2], out, rtol);

  for (int j = 0; j < njobs; j++) q.mine += j % q.size == q.rank;
  double t0 = cli_now();
  int nthreads = (int)jobs;
  pthread_t *th = calloc((size_t)nthreads, sizeof *th);
  for (int k = 0; k < nthreads; k++) pthread_create(&th[k], NULL, worker, &q);
  for (int k = 0; k < nthreads; k++) pthread_join(th[k], NULL);
  free(th);

  int rc = 0;
#ifdef BALLOON_HAVE_MPI
  /* gather every job's outcome on rank 0, which draws and writes run.json:
   * failed or not, skipped or not, and its time (each job is one rank's,
   * the others contribute zeros) */
  int *mine = calloc((size_t)(2 * njobs), sizeof *mine), *all = calloc((size_t)(2 * njobs), sizeof *all);
  double *secs = calloc((size_t)njobs, sizeof *secs), *secs_all = calloc((size_t)njobs, sizeof *secs_all);
  for (int j = 0; j < njobs; j++)
    if (j % q.size == q.rank) {
      mine[j] = q.jobs[j].status != 0 ? 1 : 0;
      mine[njobs + j] = q.jobs[j].skipped;
      secs[j] = q.jobs[j].seconds;
    }
  MPI_Allreduce(mine, all, 2 * njobs, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(secs, secs_all, njobs, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  for (int j = 0; j < njobs; j++) {
    if (j % q.size != q.rank) {
      q.jobs[j].status = all[j];
      q.jobs[j].skipped = all[njobs + j];
      q.jobs[j].seconds = secs_all[j];
    }
  }
  free(mine);
  free(all);
  free(secs);
  free(secs_all);
#endif
  if (q.rank == 0) {
    for (int k = 0, j = 0; k < nsc; k++) {
      const scene *sc = &scenes[k];
      int failed = 0, redone = 0;
      json_t *curves = json_array();
      for (int c2 = 0; c2 < sc->ncurves; c2++, j++) {
        job *jb = &q.jobs[j];
        if (jb->status != 0) {
          /* name the scene's line and the command's own first words */
          char logp[4300], first[512] = "";
          snprintf(logp, sizeof logp, "%s.log", jb->dir);
          FILE *lf = fopen(logp, "r");
          if (lf) {
            if (!fgets(first, sizeof first, lf)) first[0] = '\0';
            fclose(lf);
            first[strcspn(first, "\n")] = '\0';
          }
          cli_error(CMD, "%s:%d: [curve %s] failed (exit %d)%s%s; log: %s", sc->path, jb->cv->line,
                    jb->cv->name, jb->status, first[0] ? ": " : "", first, logp);
          failed = 1;
        }
        redone |= !jb->skipped;
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string(jb->cv->name));
        json_object_set_new(o, "label", json_string(jb->cv->label));
        char hs[32];
        snprintf(hs, sizeof hs, "%016llx", jb->hash);
        json_object_set_new(o, "hash", json_string(hs));
        json_object_set_new(o, "skipped", json_boolean(jb->skipped));
        json_object_set_new(o, "seconds", json_real(jb->seconds));
        json_object_set_new(o, "rank", json_integer(j % q.size));
        json_t *args = json_array();
        for (int a = 1; a < jb->argc; a++) json_array_append_new(args, json_string(jb->argv[a]));
        json_object_set_new(o, "command", args);
        json_array_append_new(curves, o);
      }
      char fig[4300];
      snprintf(fig, sizeof fig, "%s/%s/figure.png", out, sc->name);
      if (!failed && (redone || access(fig, F_OK) != 0)) {
        int prc = plot_scene(self, sc, out);
        if (prc != 0) {
          cli_error(CMD, "%s: the picture failed (exit %d); see %s/%s/plot.log", sc->path, prc, out, sc->name);
          failed = 1;
        }
      }
      if (failed) rc = EXIT_NOSOLVE;
      json_t *run = json_object();
      json_object_set_new(run, "program", json_string("balloon " BALLOON_VERSION));
      json_object_set_new(run, "scene", json_string(sc->path));
      char hs[32];
      snprintf(hs, sizeof hs, "%016llx", sc->hash);
      json_object_set_new(run, "scene_hash", json_string(hs));
      json_object_set_new(run, "title", json_string(sc->title));
      json_object_set_new(run, "command", json_string(scene_command(sc)));
      if (rtol) json_object_set_new(run, "rtol_override", json_string(rtol));
      json_object_set_new(run, "curves", curves);
      json_object_set_new(run, "ok", json_boolean(!failed));
      char path[4300];
      snprintf(path, sizeof path, "%s/%s/run.json", out, sc->name);
      snprintf(fig, sizeof fig, "%s/%s", out, sc->name);
      cli_make_dirs(fig);
      report_write_json(path, run);
      json_decref(run);
    }
    if (q.progress || rc) fprintf(stderr, "batch: %d scenes, %d curves, %.1f s\n", nsc, njobs, cli_now() - t0);
  }
#ifdef BALLOON_HAVE_MPI
  MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!mpi_on) MPI_Finalize();
#endif
  for (int j = 0; j < njobs; j++)
    for (int a = 0; a < q.jobs[j].argc; a++) free(q.jobs[j].argv[a]);
  free(q.jobs);
  free(scenes);
  return rc;
}
