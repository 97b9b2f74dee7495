/* report.c — JSON and CSV output of solutions, and guesses read back. */
#include "report.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "atomic.h"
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

static int get_number(json_t *obj, const char *key, double *out)
{
  json_t *v = json_object_get(obj, key);
  if (!json_is_number(v)) return -1;
  *out = json_number_value(v);
  return isfinite(*out) ? 0 : -1;
}

int report_read_guess(const char *path, balloon_shot *shot, char *err, size_t errlen)
{
  json_error_t je;
  json_t *root = json_load_file(path, 0, &je);
  if (!root) {
    if (je.line > 0)
      snprintf(err, errlen, "%s:%d: %s", path, je.line, je.text);
    else
      snprintf(err, errlen, "%s: %s", path, je.text);
    return -1;
  }
  json_t *obj = json_is_array(root) ? json_array_get(root, 0) : root;
  int rc = 0;
  const char *missing = NULL;
  if (!json_is_object(obj)) {
    snprintf(err, errlen, "%s: expected a JSON object written by 'balloon solve'", path);
    rc = -1;
  } else if (get_number(obj, "pe", &shot->pe)) missing = "pe";
  else if (get_number(obj, "alpha", &shot->alpha)) missing = "alpha";
  else if (get_number(obj, "l0", &shot->l0)) missing = "l0";
  else if (get_number(obj, "beta", &shot->beta)) shot->beta = 0.0;
  if (missing) {
    snprintf(err, errlen, "%s: no number '%s' in the guess", path, missing);
    rc = -1;
  }
  json_decref(root);
  return rc;
}

int report_print(json_t *j)
{
  int rc = json_dumpf(j, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
  fputc('\n', stdout);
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
