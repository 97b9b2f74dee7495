/* jobs.h — commands run as child processes, many at once: the engine
 * under `balloon batch`, which knows nothing of scenes.
 *
 * A job is one command line and the folder its outputs go in.  A pool of
 * worker threads takes the jobs in order and runs each in a child that
 * dies with this process; a job whose command line hashes to the value
 * stored beside its outputs (DIR/.hash) is current and skipped, so that a
 * run resumed redoes only what is missing or stale.  Under MPI each rank
 * runs the jobs j ≡ rank (mod size), and jobs_gather tells every rank
 * every outcome. */
#ifndef BALLOON_JOBS_H
#define BALLOON_JOBS_H

#include <stddef.h>

/* A growing, NULL-terminated argument vector of malloc'ed strings. */
typedef struct {
  char **v;
  int n, cap;
} jobs_argv;

/* s (malloc'ed; NULL counts as memory run out) appended: 0, or −1 with s freed. */
int jobs_argv_push(jobs_argv *a, char *s);
void jobs_argv_free(jobs_argv *a);

/* printf into a new string; NULL only when memory runs out */
char *jobs_str(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* FNV-1a of the words a->v[from ..], salted (the program's version: a new
 * program makes every output stale), and h extended by one word */
unsigned long long jobs_hash(const jobs_argv *a, int from, const char *salt);
unsigned long long jobs_hash_word(unsigned long long h, const char *s);
#define JOBS_HASH_SEED 1469598103934665603ull   /* FNV's offset basis: a hash of no words */

/* Whether the file path holds h, and h written there (atomically): the
 * hash files beside a job's outputs. */
int jobs_has_hash(const char *path, unsigned long long h);
int jobs_write_hash(const char *path, unsigned long long h);

/* Where a child's stdout goes: a path, or one of these. */
#define JOBS_TO_NULL NULL          /* /dev/null */
#define JOBS_TO_LOG ""             /* the log, beside its stderr */
extern const char JOBS_TO_STDERR[];   /* this process's stderr */

/* Run program with argv (argv[0] its name) and wait: its stdout to out,
 * its stderr to the file log (NULL: this process's stderr).  The child
 * dies with this process (a killed run leaves nothing running on).
 * Returns its exit code, 128 + the signal that killed it, or −1 with why
 * said. */
int jobs_spawn(const char *program, char *const *argv, const char *out, const char *log, char *why, size_t len);

typedef struct {
  jobs_argv args;          /* args.v[0] the program */
  char *dir;               /* its outputs' folder: DIR.log its log, DIR/.hash its hash */
  const char *output;      /* the file in dir whose presence (with the hash) makes it current */
  const char *capture;     /* a file in dir its stdout goes to, whole or not at all (NULL: none) */
  unsigned long long hash; /* of args from v[1] (jobs_hash) */
  int skipped, status;     /* status: 0 ok, else the child's exit code (128 + signal if killed) */
  int exit_io;             /* the status for an output this process could not write */
  char why[9000];          /* what went wrong before or around the child, if anything */
  double seconds;
  void *user;              /* the caller's */
} jobs_job;

/* The jobs of this rank (jobs_begin) run by nthreads workers, a progress
 * bar on stderr when progress is set (label: "batch"), then (under MPI)
 * every rank told every outcome.  0, or −1 when memory ran out. */
int jobs_run(jobs_job *jobs, int njobs, int nthreads, int progress, const char *label);

/* This process's place among MPI's ranks (0 of 1 without MPI): jobs_begin
 * initialises MPI if no one has; jobs_share gives every rank rank 0's
 * *value; jobs_end finalises what jobs_begin initialised. */
void jobs_begin(int *rank, int *size);
void jobs_share(int *value);
void jobs_end(void);

/* Why a job failed, as its log tells it: the log's last line of the
 * program's own ("balloon CMD: …") that is not a warning or a note, else
 * its first line; with an empty log from a child that could not write
 * on a file system with no room left, that.  "" if nothing is known. */
void jobs_failure_cause(const jobs_job *j, char *out, size_t len);

#endif
