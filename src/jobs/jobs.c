/* jobs.c — commands run as child processes by a pool of threads, current
 * ones skipped by their hash, spread over MPI's ranks (see jobs.h). */
#define _GNU_SOURCE
#include "jobs.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "atomic.h"
#include "clock.h"

#ifdef BALLOON_HAVE_MPI
#include <mpi.h>
#endif

const char JOBS_TO_STDERR[] = "(stderr)";

static int rank = 0, size = 1, mpi_ours = 0;

int jobs_argv_push(jobs_argv *a, char *s)
{
  if (!s) return -1;
  if (a->n + 2 > a->cap) {
    int cap = a->cap ? 2 * a->cap : 32;
    char **v = realloc(a->v, (size_t)cap * sizeof *v);
    if (!v) {
      free(s);
      return -1;
    }
    a->v = v;
    a->cap = cap;
  }
  a->v[a->n++] = s;
  a->v[a->n] = NULL;
  return 0;
}

void jobs_argv_free(jobs_argv *a)
{
  for (int k = 0; k < a->n; k++) free(a->v[k]);
  free(a->v);
  *a = (jobs_argv){0};
}

char *jobs_str(const char *fmt, ...)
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

unsigned long long jobs_hash_word(unsigned long long h, const char *s)
{
  for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ull;
  return (h ^ 0xff) * 1099511628211ull;
}

unsigned long long jobs_hash(const jobs_argv *a, int from, const char *salt)
{
  unsigned long long h = jobs_hash_word(JOBS_HASH_SEED, salt);
  for (int k = from; k < a->n; k++) h = jobs_hash_word(h, a->v[k]);
  return h;
}

int jobs_has_hash(const char *path, unsigned long long h)
{
  char buf[64];
  FILE *fp = fopen(path, "r");
  if (!fp) return 0;
  int ok = fgets(buf, sizeof buf, fp) && strtoull(buf, NULL, 16) == h;
  fclose(fp);
  return ok;
}

int jobs_write_hash(const char *path, unsigned long long h)
{
  atomic_file af;
  if (atomic_open_here(&af, path) != 0) return -1;
  fprintf(af.fp, "%016llx\n", h);
  return atomic_commit(&af) == 0 ? 0 : -1;
}

/* a file opened for the child's output; -2 for "this process's stderr" */
static int open_out(const char *path)
{
  if (path == JOBS_TO_STDERR) return -2;
  return open(path ? path : "/dev/null", O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
}

int jobs_spawn(const char *program, char *const *argv, const char *out_path, const char *log_path, char *why,
               size_t len)
{
  const int log = log_path ? open_out(log_path) : -2;
  if (log == -1) {
    snprintf(why, len, "cannot write its log '%s': %s", log_path, strerror(errno));
    return -1;
  }
  const int out = out_path && !*out_path ? log : open_out(out_path);   /* JOBS_TO_LOG */
  if (out == -1) {
    snprintf(why, len, "cannot write '%s': %s", out_path, strerror(errno));
    if (log >= 0) close(log);
    return -1;
  }
  fflush(stdout);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {           /* only async-signal-safe calls until exec */
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    dup2(out >= 0 ? out : 2, 1);
    if (log >= 0) dup2(log, 2);
    execv(program, argv);
    _exit(127);
  }
  const int err = errno;
  if (log >= 0) close(log);
  if (out >= 0 && out != log) close(out);
  if (pid < 0) {
    snprintf(why, len, "cannot start '%s': %s", program, strerror(err));
    return -1;
  }
  int status;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      snprintf(why, len, "lost its process: %s", strerror(errno));
      return -1;
    }
  if (WIFSIGNALED(status)) {
    snprintf(why, len, "killed by signal %d (%s)", WTERMSIG(status), strsignal(WTERMSIG(status)));
    return 128 + WTERMSIG(status);
  }
  return WEXITSTATUS(status);
}


/* One job: skipped if current; else its command, its stdout captured
 * whole (a temporary, renamed), its hash stored when it succeeded. */
static void run_one(jobs_job *j)
{
  char path[8300];
  snprintf(path, sizeof path, "%s/%s", j->dir, j->output);
  char hashfile[8300];
  snprintf(hashfile, sizeof hashfile, "%s/.hash", j->dir);
  if (access(path, F_OK) == 0 && jobs_has_hash(hashfile, j->hash)) {
    j->skipped = 1;
    return;
  }
  char log[8300], out[8300], tmp[8400];
  snprintf(log, sizeof log, "%s.log", j->dir);
  snprintf(out, sizeof out, "%s/%s", j->dir, j->capture ? j->capture : "");
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", out, (long)getpid());
  const double t0 = balloon_now();
  int rc = jobs_spawn(j->args.v[0], j->args.v, j->capture ? tmp : JOBS_TO_NULL, log, j->why, sizeof j->why);
  j->seconds = balloon_now() - t0;
  if (j->capture) {
    if (rc == 0 && rename(tmp, out) != 0) {
      snprintf(j->why, sizeof j->why, "cannot write '%s': %s", out, strerror(errno));
      rc = j->exit_io;
    }
    if (rc != 0) unlink(tmp);
  }
  if (rc == 0 && jobs_write_hash(hashfile, j->hash) != 0) {
    snprintf(j->why, sizeof j->why, "cannot write '%s': %s", hashfile, strerror(errno));
    rc = j->exit_io;
  }
  j->status = rc < 0 ? j->exit_io : rc;
}

typedef struct {
  jobs_job *jobs;
  int njobs, next, done, mine;   /* mine: the jobs of this rank */
  int progress;
  const char *label;
  pthread_mutex_t lock;
} queue;

static void show_progress(const queue *q)
{
  if (!q->progress) return;
  const int width = 40, filled = q->mine ? q->done * width / q->mine : width;
  char bar[64];
  for (int k = 0; k < width; k++) bar[k] = k < filled ? '#' : '.';
  bar[width] = '\0';
  fprintf(stderr, "\r%s: [%s] %d/%d curves", q->label, bar, q->done, q->mine);
  if (q->done == q->mine) fputc('\n', stderr);
}

static void *worker(void *arg)
{
  queue *q = arg;
  for (;;) {
    pthread_mutex_lock(&q->lock);
    int k = -1;
    while (q->next < q->njobs && k < 0) {
      const int j = q->next++;
      if (j % size == rank) k = j;
    }
    pthread_mutex_unlock(&q->lock);
    if (k < 0) return NULL;
    run_one(&q->jobs[k]);
    pthread_mutex_lock(&q->lock);
    q->done++;
    show_progress(q);
    pthread_mutex_unlock(&q->lock);
  }
}

/* Every job's outcome on every rank: its status, skipped or not, and its
 * time (each job is one rank's, the others contribute zeros). */
static int gather(jobs_job *jobs, int njobs)
{
#ifdef BALLOON_HAVE_MPI
  int *mine = calloc((size_t)(2 * njobs), sizeof *mine), *all = calloc((size_t)(2 * njobs), sizeof *all);
  double *secs = calloc((size_t)njobs, sizeof *secs), *secs_all = calloc((size_t)njobs, sizeof *secs_all);
  const int ok = mine && all && secs && secs_all;
  if (ok) {
    for (int j = 0; j < njobs; j++)
      if (j % size == rank) {
        mine[j] = jobs[j].status;
        mine[njobs + j] = jobs[j].skipped;
        secs[j] = jobs[j].seconds;
      }
    MPI_Allreduce(mine, all, 2 * njobs, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(secs, secs_all, njobs, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    for (int j = 0; j < njobs; j++)
      if (j % size != rank) {
        jobs[j].status = all[j];
        jobs[j].skipped = all[njobs + j];
        jobs[j].seconds = secs_all[j];
      }
  }
  free(mine);
  free(all);
  free(secs);
  free(secs_all);
  return ok ? 0 : -1;
#else
  (void)jobs;
  (void)njobs;
  return 0;
#endif
}

int jobs_run(jobs_job *jobs, int njobs, int nthreads, int progress, const char *label)
{
  queue q = {.jobs = jobs, .njobs = njobs, .progress = progress && rank == 0, .label = label,
             .lock = PTHREAD_MUTEX_INITIALIZER};
  for (int j = 0; j < njobs; j++) q.mine += j % size == rank;
  pthread_t *th = calloc((size_t)nthreads, sizeof *th);
  if (!th) return -1;
  for (int k = 0; k < nthreads; k++) pthread_create(&th[k], NULL, worker, &q);
  for (int k = 0; k < nthreads; k++) pthread_join(th[k], NULL);
  free(th);
  return gather(jobs, njobs);
}

void jobs_begin(int *rank_, int *size_)
{
#ifdef BALLOON_HAVE_MPI
  int on = 0, provided;
  MPI_Initialized(&on);
  /* worker threads never call MPI: the main thread does, after joining them */
  if (!on) MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
  mpi_ours = !on;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
#endif
  *rank_ = rank;
  *size_ = size;
}

void jobs_share(int *value)
{
#ifdef BALLOON_HAVE_MPI
  MPI_Bcast(value, 1, MPI_INT, 0, MPI_COMM_WORLD);
#else
  (void)value;
#endif
}

void jobs_end(void)
{
#ifdef BALLOON_HAVE_MPI
  if (mpi_ours) MPI_Finalize();
#endif
  mpi_ours = 0;
}

void jobs_failure_cause(const jobs_job *j, char *out, size_t len)
{
  char logp[8300], line[512];
  snprintf(logp, sizeof logp, "%s.log", j->dir);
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
  char parent[8300];
  snprintf(parent, sizeof parent, "%s", j->dir);
  char *slash = strrchr(parent, '/');
  if (slash) *slash = '\0';
  struct statvfs fs;
  if (!out[0] && j->status == j->exit_io && statvfs(parent, &fs) == 0 &&
      (double)fs.f_bavail * (double)fs.f_frsize < 65536.0)
    snprintf(out, len, "no space left on the file system of '%s' (the log could not be written either)", parent);
}
