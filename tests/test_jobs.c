/* test_jobs.c — the program's job runner (src/jobs/) and its files
 * (src/files/): commands run as children by a pool of threads, a job
 * skipped when its hash is current and redone when it is not, stdout
 * captured whole or not at all, a failure's cause read from its log, and
 * the output folder's checks and lock. */
#define _GNU_SOURCE
#include "check.h"

#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "jobs.h"
#include "outdir.h"

static char root[256];

static void make_job(jobs_job *j, const char *name, const char *script, const char *capture)
{
  memset(j, 0, sizeof *j);
  j->dir = jobs_str("%s/%s", root, name);
  assert_int_equal(outdir_make(j->dir), 0);
  assert_int_equal(jobs_argv_push(&j->args, strdup("/bin/sh")), 0);
  assert_int_equal(jobs_argv_push(&j->args, strdup("-c")), 0);
  assert_int_equal(jobs_argv_push(&j->args, jobs_str(script, j->dir)), 0);
  j->output = capture ? capture : "out.txt";
  j->capture = capture;
  j->exit_io = 4;
  j->hash = jobs_hash(&j->args, 1, "test");
}

static void free_job(jobs_job *j)
{
  jobs_argv_free(&j->args);
  free(j->dir);
}

static int file_has(const char *path, const char *text)
{
  char buf[256] = "";
  FILE *fp = fopen(path, "r");
  if (!fp) return 0;
  const size_t n = fread(buf, 1, sizeof buf - 1, fp);
  fclose(fp);
  buf[n] = '\0';
  return strstr(buf, text) != NULL;
}

static void pool(void **state)
{
  (void)state;
  jobs_job j[4];
  make_job(&j[0], "a", "echo one > %s/out.txt", NULL);
  make_job(&j[1], "b", "echo two", "captured.txt");                         /* stdout captured */
  make_job(&j[2], "c", "echo 'balloon trace: no starting balloon' >&2; exit 3", NULL);   /* fails, says why */
  make_job(&j[3], "d", "kill -9 $$", NULL);                                 /* killed */
  int rank, size;
  jobs_begin(&rank, &size);
  assert_int_equal(rank, 0);
  assert_int_equal(jobs_run(j, 4, 2, 0, "test"), 0);
  char path[512];
  snprintf(path, sizeof path, "%s/out.txt", j[0].dir);
  assert_true(file_has(path, "one") && j[0].status == 0 && !j[0].skipped);
  snprintf(path, sizeof path, "%s/captured.txt", j[1].dir);
  assert_true(file_has(path, "two") && j[1].status == 0);
  char why[512];
  assert_int_equal(j[2].status, 3);
  jobs_failure_cause(&j[2], why, sizeof why);
  assert_string_equal(why, "balloon trace: no starting balloon");
  assert_int_equal(j[3].status, 128 + 9);
  assert_non_null(strstr(j[3].why, "signal 9"));
  /* a second run: the current jobs skipped, the failed ones run again */
  for (int k = 0; k < 4; k++) j[k].skipped = j[k].status = 0;
  assert_int_equal(jobs_run(j, 4, 2, 0, "test"), 0);
  assert_true(j[0].skipped && j[1].skipped && !j[2].skipped && !j[3].skipped);
  /* a changed command line is stale: redone */
  j[0].hash ^= 1;
  j[0].skipped = 0;
  assert_int_equal(jobs_run(j, 1, 1, 0, "test"), 0);
  assert_false(j[0].skipped);
  jobs_end();
  for (int k = 0; k < 4; k++) free_job(&j[k]);
}

/* a failed capture leaves no file; the hash is not written */
static void capture_whole(void **state)
{
  (void)state;
  jobs_job j;
  make_job(&j, "e", "echo partial; exit 2", "captured.txt");
  assert_int_equal(jobs_run(&j, 1, 1, 0, "test"), 0);
  char path[512];
  snprintf(path, sizeof path, "%s/captured.txt", j.dir);
  assert_int_equal(j.status, 2);
  assert_int_equal(access(path, F_OK), -1);
  snprintf(path, sizeof path, "%s/.hash", j.dir);
  assert_int_equal(access(path, F_OK), -1);
  free_job(&j);
}

/* the output folder: made, refused through a link, one run at a time */
static void folders(void **state)
{
  (void)state;
  char dir[300], why[600], link[320];
  snprintf(dir, sizeof dir, "%s/out/deep", root);
  const char *const names[] = {"x.csv", NULL};
  assert_int_equal(outdir_check("--out", dir, names, why, sizeof why), 0);
  snprintf(link, sizeof link, "%s/x.csv", dir);
  assert_int_equal(symlink("/etc/passwd", link), 0);
  assert_int_equal(outdir_check("--out", dir, names, why, sizeof why), -1);
  assert_non_null(strstr(why, "symbolic link"));
  int fd1, fd2;
  assert_int_equal(outdir_lock("--out", dir, &fd1, why, sizeof why), 0);
  assert_int_equal(outdir_lock("--out", dir, &fd2, why, sizeof why), -1);
  assert_non_null(strstr(why, "in use by another run"));
  close(fd1);
  assert_int_equal(outdir_lock("--out", dir, &fd2, why, sizeof why), 0);
  close(fd2);
}

int main(void)
{
  snprintf(root, sizeof root, "/tmp/test_jobs.%ld", (long)getpid());
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(pool),
    cmocka_unit_test(capture_whole),
    cmocka_unit_test(folders),
  };
  const int rc = cmocka_run_group_tests(tests, NULL, NULL);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
  if (system(cmd) != 0) return 1;
  return rc;
}
