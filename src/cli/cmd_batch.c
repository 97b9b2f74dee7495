/* cmd_batch.c — `balloon batch`: the paper's figures from scene files.
 *
 * Every curve of every scene is a job: a child process of this program
 * running the curve's command (trace, folds or solve --shape), so that
 * getopt's and PLplot's global state never meet.  Worker threads, one per
 * core unless --jobs says otherwise, take jobs from a shared queue.  A
 * job whose command line (and the program version) hashes to the value
 * stored beside its outputs is current and skipped: re-running a batch,
 * or resuming an interrupted one, redoes only what is missing or stale.
 * Each scene then gets its picture (`balloon plot`), redrawn whenever its
 * inputs' hash changed, and run.json with its metadata; every file is
 * written whole or not at all.  One batch at a time holds an output
 * folder (flock), and children die with the batch. */
#define _GNU_SOURCE
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#include "atomic.h"
#include "commands.h"
#include "options.h"
#include "report.h"
#include "optable.h"
#include "scene.h"

#ifdef BALLOON_HAVE_MPI
#include <mpi.h>
#endif

static const char *const CMD = "batch";

/* A growing, NULL-terminated argument vector of malloc'ed strings. */
typedef struct {
  char **v;
  int n, cap;
} argvec;

typedef struct {
  const scene *sc;
  const scene_curve *cv;
  char *dir;               /* the curve's output folder */
  argvec args;
  unsigned long long hash;
  int skipped, status;     /* status: 0 ok, else the child's exit code (128 + signal if killed) */
  char why[9000];          /* what went wrong before or around the child, if anything */
  double seconds;
} job;

typedef struct {
  job *jobs;
  int njobs, next, done, mine;   /* mine: jobs of this rank */
  int rank, size;          /* MPI: this process runs jobs j ≡ rank (mod size) */
  int progress;
  pthread_mutex_t lock;
} queue;

/* printf into a new string; NULL only when memory runs out */
static char *str(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static char *str(const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (!s) return NULL;
  va_start(ap, fmt);
  vsnprintf(s, (size_t)n + 1, fmt, ap);
  va_end(ap);
  return s;
}

static void oom(void)
{
  cli_error(CMD, "out of memory");
  exit(EXIT_NOSOLVE);
}

static void push(argvec *a, char *s)
{
  if (!s) oom();
  if (a->n + 2 > a->cap) {
    int cap = a->cap ? 2 * a->cap : 32;
    char **v = realloc(a->v, (size_t)cap * sizeof *v);
    if (!v) oom();
    a->v = v;
    a->cap = cap;
  }
  a->v[a->n++] = s;
  a->v[a->n] = NULL;
}

static void argvec_free(argvec *a)
{
  for (int k = 0; k < a->n; k++) free(a->v[k]);
  free(a->v);
}

static void push_kv(argvec *a, const scene_kv *kv)
{
  if (balloon_scene_flag_key(kv->key)) {
    if (balloon_scene_flag_on(kv)) push(a, cli_option_name(kv->key));
    return;
  }
  push(a, cli_option_name(kv->key));
  push(a, strdup(kv->value));
}

static unsigned long long fnv(unsigned long long h, const char *s)
{
  for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ull;
  return (h ^ 0xff) * 1099511628211ull;
}

static unsigned long long hash_args(const argvec *a, int from)
{
  unsigned long long h = fnv(1469598103934665603ull, BALLOON_VERSION);
  for (int k = from; k < a->n; k++) h = fnv(h, a->v[k]);
  return h;
}

static void build_job(job *j, const char *self, const scene *sc, const scene_curve *cv,
                      const char *out, const char *rtol, int with_stability)
{
  memset(j, 0, sizeof *j);
  j->sc = sc;
  j->cv = cv;
  j->dir = str("%s/%s/curves/%s", out, sc->name, cv->name);
  if (!j->dir) oom();
  push(&j->args, strdup(self));
  push(&j->args, strdup(balloon_scene_command(sc)));
  for (int k = 0; k < sc->ncommon; k++) push_kv(&j->args, &sc->common[k]);
  for (int k = 0; k < cv->nkv; k++) push_kv(&j->args, &cv->kv[k]);
  if (sc->kind == SCENE_TRACE && sc->stability && with_stability) push(&j->args, strdup("--stability"));
  if (rtol) {
    push(&j->args, strdup("--rtol"));
    push(&j->args, strdup(rtol));
  }
  if (sc->kind == SCENE_SHAPES) {
    push(&j->args, strdup("--shape"));
    push(&j->args, str("%s/shape.csv", j->dir));
  } else {
    push(&j->args, strdup("--out"));
    push(&j->args, strdup(j->dir));
  }
  j->hash = hash_args(&j->args, 1);
}


/* whether path holds the hash h (as written by write_hash) */
static int has_hash(const char *path, unsigned long long h)
{
  char buf[64];
  FILE *fp = fopen(path, "r");
  if (!fp) return 0;
  int ok = fgets(buf, sizeof buf, fp) && strtoull(buf, NULL, 16) == h;
  fclose(fp);
  return ok;
}

static int write_hash(const char *path, unsigned long long h)
{
  atomic_file af;
  if (atomic_open_here(&af, path) != 0) return -1;
  fprintf(af.fp, "%016llx\n", h);
  return atomic_commit(&af) == 0 ? 0 : -1;
}

static int is_current(const job *j)
{
  char path[8300];
  snprintf(path, sizeof path, "%s/%s", j->dir, balloon_scene_output(j->sc));
  if (access(path, F_OK) != 0) return 0;
  snprintf(path, sizeof path, "%s/.hash", j->dir);
  return has_hash(path, j->hash);
}

/* Run argv with stdout to out_path (NULL: /dev/null; "" : the log too)
 * and stderr to log_path, and wait.  The child dies with this process
 * (PR_SET_PDEATHSIG: a killed batch leaves no curve running on).
 * Returns the exit code, 128 + the signal that killed it, or −1 with
 * why said. */
static int spawn_wait(char **argv, const char *out_path, const char *log_path, char *why, size_t whylen)
{
  int log = open(log_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (log < 0) {
    snprintf(why, whylen, "cannot write its log '%s': %s", log_path, strerror(errno));
    return -1;
  }
  int out = out_path && !*out_path ? log : open(out_path ? out_path : "/dev/null", O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (out < 0) {
    snprintf(why, whylen, "cannot write '%s': %s", out_path, strerror(errno));
    close(log);
    return -1;
  }
  const pid_t parent = getpid();
  pid_t pid = fork();
  if (pid == 0) {           /* only async-signal-safe calls until exec */
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    dup2(out, 1);
    dup2(log, 2);
    execv(argv[0], argv);
    _exit(127);
  }
  int err = errno;
  close(log);
  if (out != log) close(out);
  if (pid < 0) {
    snprintf(why, whylen, "cannot start '%s': %s", argv[0], strerror(err));
    return -1;
  }
  int status;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      snprintf(why, whylen, "lost its process: %s", strerror(errno));
      return -1;
    }
  if (WIFSIGNALED(status)) {
    snprintf(why, whylen, "killed by signal %d (%s)", WTERMSIG(status), strsignal(WTERMSIG(status)));
    return 128 + WTERMSIG(status);
  }
  return WEXITSTATUS(status);
}

static void run_job(job *j)
{
  if (is_current(j)) {
    j->skipped = 1;
    return;
  }
  char log[8300], out[8300], tmp[8400], hashfile[8300];
  snprintf(log, sizeof log, "%s.log", j->dir);
  snprintf(out, sizeof out, "%s/solution.json", j->dir);
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", out, (long)getpid());
  const int shapes = j->sc->kind == SCENE_SHAPES;
  double t0 = cli_now();
  int rc = spawn_wait(j->args.v, shapes ? tmp : NULL, log, j->why, sizeof j->why);
  j->seconds = cli_now() - t0;
  if (shapes) {
    if (rc == 0 && rename(tmp, out) != 0) {
      snprintf(j->why, sizeof j->why, "cannot write '%s': %s", out, strerror(errno));
      rc = EXIT_IO;
    }
    if (rc != 0) unlink(tmp);
  }
  if (rc == 0) {
    snprintf(hashfile, sizeof hashfile, "%s/.hash", j->dir);
    if (write_hash(hashfile, j->hash) != 0) {
      snprintf(j->why, sizeof j->why, "cannot write '%s': %s", hashfile, strerror(errno));
      rc = EXIT_IO;
    }
  }
  j->status = rc < 0 ? EXIT_IO : rc;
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

/* The picture's command line; its hash, with the curves', decides whether
 * the picture is current. */
static void plot_args(argvec *a, const char *self, const scene *sc, const char *out)
{
  push(a, strdup(self));
  push(a, strdup("plot"));
  push(a, strdup("--file"));
  push(a, strdup(balloon_scene_output(sc)));
  push(a, strdup("--x"));
  push(a, strdup(sc->x));
  push(a, strdup("--y"));
  push(a, strdup(sc->y));
  if (sc->title[0]) { push(a, strdup("--title")); push(a, strdup(sc->title)); }
  if (sc->xlim[0]) { push(a, strdup("--xlim")); push(a, strdup(sc->xlim)); }
  if (sc->ylim[0]) { push(a, strdup("--ylim")); push(a, strdup(sc->ylim)); }
  if (sc->legend[0]) { push(a, strdup("--legend")); push(a, strdup(sc->legend)); }
  /* a label for every curve, in order (plot pairs them by position; an
   * empty one is the curve's default) */
  for (int k = 0; k < sc->ncurves; k++) {
    push(a, strdup("--label"));
    push(a, strdup(sc->curves[k].label));
  }
  push(a, strdup("--out"));
  push(a, str("%s/%s/figure", out, sc->name));
  push(a, strdup("--"));   /* the folders after it: a path that starts with '-' is no option */
  for (int k = 0; k < sc->ncurves; k++) push(a, str("%s/%s/curves/%s", out, sc->name, sc->curves[k].name));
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
    if (l > 4 && strcmp(e->d_name + l - 4, ".ini") == 0) push(paths, str("%s/%s", dir, e->d_name));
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
      if (cli_make_dirs(dir) != 0) {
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
      argvec_free(&paths);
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
  argvec_free(&paths);
  if (rc) free(scenes);
  else *out = scenes;
  return rc;
}

#ifdef BALLOON_HAVE_MPI
/* Every job's outcome on every rank: its status, skipped or not, and its
 * time (each job is one rank's, the others contribute zeros). */
static void gather(queue *q)
{
  const int njobs = q->njobs;
  int *mine = calloc((size_t)(2 * njobs), sizeof *mine), *all = calloc((size_t)(2 * njobs), sizeof *all);
  double *secs = calloc((size_t)njobs, sizeof *secs), *secs_all = calloc((size_t)njobs, sizeof *secs_all);
  if (!mine || !all || !secs || !secs_all) oom();
  for (int j = 0; j < njobs; j++)
    if (j % q->size == q->rank) {
      mine[j] = q->jobs[j].status;
      mine[njobs + j] = q->jobs[j].skipped;
      secs[j] = q->jobs[j].seconds;
    }
  MPI_Allreduce(mine, all, 2 * njobs, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(secs, secs_all, njobs, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  for (int j = 0; j < njobs; j++)
    if (j % q->size != q->rank) {
      q->jobs[j].status = all[j];
      q->jobs[j].skipped = all[njobs + j];
      q->jobs[j].seconds = secs_all[j];
    }
  free(mine);
  free(all);
  free(secs);
  free(secs_all);
}
#endif

/* A failed curve, said: the scene's line, and why (the command's own
 * first words, or what went wrong around it). */
/* The cause a curve's log gives: its last line of the program's own
 * ("balloon CMD: ...") that is not a warning or a note, else its first
 * line; with an empty log from a child that could not write (exit 4) on
 * a file system with no room left, that, said. */
static void failure_cause(const char *logp, const char *dir, int status, char *out, size_t len)
{
  char line[512];
  out[0] = '\0';
  FILE *lf = fopen(logp, "r");
  if (lf) {
    for (int k = 0; fgets(line, sizeof line, lf); k++) {
      line[strcspn(line, "\n")] = '\0';
      const int own = strncmp(line, "balloon ", 8) == 0 && !strstr(line, ": warning:") && !strstr(line, ": note:");
      if (own || (k == 0 && line[0])) snprintf(out, len, "%s", line);
    }
    fclose(lf);
  }
  struct statvfs fs;
  if (!out[0] && status == EXIT_IO && statvfs(dir, &fs) == 0 && (double)fs.f_bavail * (double)fs.f_frsize < 65536.0)
    snprintf(out, len, "no space left on the file system of '%s' (the log could not be written either)", dir);
}

static void say_failed(const scene *sc, const job *jb)
{
  char logp[8300], first[9000] = "", parent[8300];
  snprintf(logp, sizeof logp, "%s.log", jb->dir);
  snprintf(parent, sizeof parent, "%s", jb->dir);
  char *slash = strrchr(parent, '/');
  if (slash) *slash = '\0';
  failure_cause(logp, parent, jb->status, first, sizeof first);
  if (jb->why[0] && !first[0])
    cli_error(CMD, "%s:%d: [curve %s] failed: %s", sc->path, jb->cv->line, jb->cv->name, jb->why);
  else
    cli_error(CMD, "%s:%d: [curve %s] failed (exit %d)%s%s; log: %s", sc->path, jb->cv->line, jb->cv->name,
              jb->status, first[0] ? ": " : "", first[0] ? first : jb->why, logp);
}

/* A curve's entry in run.json. */
static json_t *curve_json(const job *jb, int rank)
{
  char hs[32];
  snprintf(hs, sizeof hs, "%016llx", jb->hash);
  json_t *o = json_object();
  json_object_set_new(o, "name", json_string(jb->cv->name));
  json_object_set_new(o, "label", json_string(jb->cv->label));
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
  plot_args(&pa, self, sc, out);
  fig_hash = fnv(fig_hash ^ hash_args(&pa, 1), "figure");
  char fig[8300], svg[8300], fig_hash_path[8300];
  snprintf(fig, sizeof fig, "%s/%s/figure.png", out, sc->name);
  snprintf(svg, sizeof svg, "%s/%s/figure.svg", out, sc->name);
  snprintf(fig_hash_path, sizeof fig_hash_path, "%s/%s/.figure-hash", out, sc->name);
  const int current = !redone && access(fig, F_OK) == 0 && access(svg, F_OK) == 0 && has_hash(fig_hash_path, fig_hash);
  int failed = 0;
  if (!current) {
    char log[8300], why[512] = "";
    snprintf(log, sizeof log, "%s/%s/plot.log", out, sc->name);
    unlink(fig_hash_path);
    const int prc = spawn_wait(pa.v, "", log, why, sizeof why);
    if (prc != 0) {
      if (why[0] && prc < 0) cli_error(CMD, "%s: the picture failed: %s", sc->path, why);
      else cli_error(CMD, "%s: the picture failed (exit %d); see %s", sc->path, prc, log);
      failed = 1;
      *io_failed |= prc == EXIT_IO || prc < 0;
    } else if (write_hash(fig_hash_path, fig_hash) != 0) {
      cli_error(CMD, "--out: cannot write '%s': %s", fig_hash_path, strerror(errno));
      failed = *io_failed = 1;
    }
  }
  argvec_free(&pa);
  return failed;
}

/* One scene's outcome (its curves from jobs[0 ..)): the failures said,
 * the picture, run.json.  1 when anything of it failed. */
static int finish_scene(const char *self, const scene *sc, const job *jobs, int first_job, const queue *q,
                        const batch_request *rq, int *io_failed)
{
  int failed = 0, redone = 0;
  json_t *curves = json_array();
  unsigned long long fig_hash = 1469598103934665603ull;
  for (int c = 0; c < sc->ncurves; c++) {
    const job *jb = &jobs[c];
    if (jb->status != 0) {
      say_failed(sc, jb);
      failed = 1;
      *io_failed |= jb->status == EXIT_IO;
    }
    redone |= !jb->skipped;
    char hs[32];
    snprintf(hs, sizeof hs, "%016llx", jb->hash);
    fig_hash = fnv(fig_hash, hs);
    json_array_append_new(curves, curve_json(jb, (first_job + c) % q->size));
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

/* the curves computed by the jobs' worker threads */
static void run_jobs(queue *q, long jobs)
{
  for (int j = 0; j < q->njobs; j++) q->mine += j % q->size == q->rank;
  const int nthreads = (int)jobs;
  pthread_t *th = calloc((size_t)nthreads, sizeof *th);
  if (!th) oom();
  for (int k = 0; k < nthreads; k++) pthread_create(&th[k], NULL, worker, q);
  for (int k = 0; k < nthreads; k++) pthread_join(th[k], NULL);
  free(th);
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
  queue q = {calloc((size_t)njobs, sizeof(job)), njobs, 0, 0, 0, 0, 1, isatty(2), PTHREAD_MUTEX_INITIALIZER};
  if (!q.jobs) oom();
#ifdef BALLOON_HAVE_MPI
  int mpi_on = 0, provided;
  MPI_Initialized(&mpi_on);
  /* worker threads never call MPI: the main thread does, after joining them */
  if (!mpi_on) MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &q.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &q.size);
  if (q.rank != 0) q.progress = 0;
#endif
  /* rank 0 checks and locks the output (and, alone, may remove every
   * temporary in it); the others wait for its word */
  int lock_fd = -1;
  rc = q.rank == 0 ? prepare_output(rq.out, scenes, nsc, q.size == 1, &lock_fd) : 0;
#ifdef BALLOON_HAVE_MPI
  MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  if (rc == 0) {
    for (int k = 0, j = 0; k < nsc; k++)
      for (int c = 0; c < scenes[k].ncurves; c++)
        build_job(&q.jobs[j++], self, &scenes[k], &scenes[k].curves[c], rq.out, rq.rtol_text, !rq.no_stability);
    const double t0 = cli_now();
    run_jobs(&q, rq.jobs);
#ifdef BALLOON_HAVE_MPI
    gather(&q);
#endif
    if (q.rank == 0) {
      int io_failed = 0, failed_any = 0;
      for (int k = 0, j = 0; k < nsc; j += scenes[k].ncurves, k++)
        failed_any |= finish_scene(self, &scenes[k], &q.jobs[j], j, &q, &rq, &io_failed);
      rc = io_failed ? EXIT_IO : failed_any ? EXIT_NOSOLVE : 0;
      if (q.progress || rc) fprintf(stderr, "batch: %d scenes, %d curves, %.1f s\n", nsc, njobs, cli_now() - t0);
    }
#ifdef BALLOON_HAVE_MPI
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  }
#ifdef BALLOON_HAVE_MPI
  if (!mpi_on) MPI_Finalize();
#endif
  if (lock_fd >= 0) close(lock_fd);
  for (int j = 0; j < njobs; j++) {
    argvec_free(&q.jobs[j].args);
    free(q.jobs[j].dir);
  }
  free(q.jobs);
  free(scenes);
  return rc;
}
