/* report.c — JSON and CSV output of solutions, and guesses read back. */
#include "report.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "atomic.h"
#include "common.h"
#include "balloon/status.h"

typedef struct {
  FILE *fp;
} csv_sink;

static int write_row(void *ctx, const balloon_sample *smp)
{
  csv_sink *c = ctx;
  double rho = hypot(smp->r[0], smp->r[1]);
  fprintf(c->fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", smp->s, smp->r[0], smp->r[1],
          smp->r[2], rho, smp->lambda, smp->p);
  return 0;
}

int report_profile(balloon_shooter *sh, const balloon_model *m, const balloon_shot *shot,
                   int points, const char *shape_path, balloon_profile *out)
{
  if (!shape_path) return balloon_profile_of(sh, m, shot, points, out, NULL, NULL);
  atomic_file af;
  if (atomic_open(&af, shape_path) != 0) return BALLOON_EIO;
  csv_sink c = {af.fp};
  fprintf(c.fp, "s,x,y,z,r,lambda,p\n");
  int st = balloon_profile_of(sh, m, shot, points, out, write_row, &c);
  if (st != BALLOON_OK) {
    atomic_abort(&af);
    return st;
  }
  return atomic_commit(&af) == 0 ? BALLOON_OK : BALLOON_EIO;
}

int report_print(const char *cmd, json_t *j)
{
  int rc = json_dumpf(j, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
  if (fputc('\n', stdout) == EOF || fflush(stdout) != 0 || ferror(stdout)) rc = -1;
  if (rc != 0) {   /* a full disk or a closed pipe: said, never a truncated answer taken for one */
    const int e = errno;
    cli_error(cmd, "cannot write the JSON to stdout: %s", e ? strerror(e) : "write error");
  }
  return rc;
}

int report_write_json(const char *path, json_t *j)
{
  atomic_file af;
  if (atomic_open_here(&af, path) != 0) return -1;
  if (json_dumpf(j, af.fp, JSON_INDENT(2) | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER) != 0) {
    atomic_abort(&af);
    return -1;
  }
  fputc('\n', af.fp);
  return atomic_commit(&af) == 0 ? 0 : -1;
}
