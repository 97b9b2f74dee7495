/* optable.c — one option loop and one usage printer for every command,
 * driven by the commands' tables (optable.h). */
#define _POSIX_C_SOURCE 200809L
#include "optable.h"

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "options.h"

enum { VAL_BASE = 256 };   /* getopt_long's val for entry k: VAL_BASE + k */

typedef struct {
  const cli_opt *opt;
  size_t offset;
} entry;

/* the tables' options, flattened: *n of them (NULL without memory) */
static entry *flatten(const cli_table *tables, int *n)
{
  int count = 0;
  for (const cli_table *t = tables; t->opts; t++)
    for (const cli_opt *o = t->opts; o->kind != CLI_OPT_END; o++) count += o->kind != CLI_OPT_HEADING;
  entry *e = malloc(sizeof *e * (size_t)(count ? count : 1));
  if (!e) return NULL;
  int k = 0;
  for (const cli_table *t = tables; t->opts; t++)
    for (const cli_opt *o = t->opts; o->kind != CLI_OPT_END; o++)
      if (o->kind != CLI_OPT_HEADING) e[k++] = (entry){o, t->offset};
  *n = count;
  return e;
}

int cli_tables_value(const cli_table *tables, const char *name)
{
  for (const cli_table *t = tables; t->opts; t++)
    for (const cli_opt *o = t->opts; o->kind != CLI_OPT_END; o++)
      if (o->name && strcmp(o->name, name) == 0) return o->kind != CLI_OPT_FLAG;
  return 0;
}

/* One option's value into the request: 1, or −1 said. */
static int take(const char *cmd, const entry *e, const char *value, char *request)
{
  const cli_opt *o = e->opt;
  char *base = request + e->offset;
  void *field = base + o->field;
  char opt[80];
  snprintf(opt, sizeof opt, "--%s", o->name);
  switch (o->kind) {
  case CLI_OPT_FLAG: *(int *)field = 1; break;
  case CLI_OPT_NUMBER: {
    double v;
    if (!cli_number(cmd, opt, value, &v)) return -1;
    if (!(v >= o->lo && v <= o->hi)) {
      cli_error(cmd, "%s: must lie in [%g, %g], got '%s'", opt, o->lo, o->hi, value);
      return -1;
    }
    *(double *)field = v;
    break;
  }
  case CLI_OPT_POSITIVE: {
    double v;
    if (!cli_positive(cmd, opt, value, &v)) return -1;
    if (o->hi > 0.0 && v > o->hi) {
      cli_error(cmd, "%s: must lie in (0, %g], got '%s'", opt, o->hi, value);
      return -1;
    }
    *(double *)field = v;
    break;
  }
  case CLI_OPT_DELTA0:
    if (!cli_delta0(cmd, opt, value, (double *)field)) return -1;
    break;
  case CLI_OPT_INT: {
    long v;
    if (!cli_int(cmd, opt, value, (long)o->lo, (long)o->hi, &v)) return -1;
    *(int *)field = (int)v;
    break;
  }
  case CLI_OPT_LONG:
    if (!cli_int(cmd, opt, value, (long)o->lo, (long)o->hi, (long *)field)) return -1;
    break;
  case CLI_OPT_STRING: *(const char **)field = value; break;
  case CLI_OPT_CHOICE: {
    int k = 0;
    while (o->choices[k] && strcmp(o->choices[k], value) != 0) k++;
    if (!o->choices[k]) {
      cli_bad_choice(cmd, opt, value, o->choices);
      return -1;
    }
    *(int *)field = o->values[k];
    break;
  }
  case CLI_OPT_CALL:
    if (o->call(cmd, o->name, value, base) < 0) return -1;
    break;
  case CLI_OPT_IGNORE: case CLI_OPT_HEADING: case CLI_OPT_END: break;
  }
  if (o->given != CLI_NO_FLAG) *(int *)(base + o->given) = 1;
  return 1;
}

int cli_parse(const char *cmd, int argc, char **argv, const cli_table *tables, void *request, const char *head)
{
  return cli_parse_operands(cmd, argc, argv, tables, request, head, NULL);
}

int cli_parse_operands(const char *cmd, int argc, char **argv, const cli_table *tables, void *request,
                       const char *head, int *operands)
{
  int n;
  entry *e = flatten(tables, &n);
  struct option *lo = e ? calloc((size_t)n + 2, sizeof *lo) : NULL;
  if (!lo) {
    free(e);
    cli_error(cmd, "out of memory");
    return -1;
  }
  for (int k = 0; k < n; k++) {
    const cli_opt *o = e[k].opt;
    lo[k] = (struct option){o->name, o->kind == CLI_OPT_FLAG ? no_argument : required_argument, NULL, VAL_BASE + k};
  }
  lo[n] = (struct option){"help", no_argument, NULL, 'h'};
  opterr = 0;
  optind = 1;
  int c, idx, rc = 0;
  while (rc == 0 && (c = getopt_long(argc, argv, ":h", lo, &idx)) != -1) {
    if (c == 'h') {
      cli_usage(stdout, head, tables);
      rc = 1;
    } else if (c >= VAL_BASE && c < VAL_BASE + n) {
      if (take(cmd, &e[c - VAL_BASE], optarg, request) < 0) rc = -1;
    } else {
      cli_bad_option(cmd, c, argv, lo);
      rc = -1;
    }
  }
  if (operands) *operands = optind;   /* (getopt_long has moved them to the end) */
  else if (rc == 0 && cli_no_operands(cmd, argc, argv) != 0) rc = -1;
  free(lo);
  free(e);
  return rc;
}

enum { HELP_COLUMN = 20 };

void cli_usage(FILE *fp, const char *head, const cli_table *tables)
{
  fputs(head, fp);
  for (const cli_table *t = tables; t->opts; t++)
    for (const cli_opt *o = t->opts; o->kind != CLI_OPT_END; o++) {
      if (o->kind == CLI_OPT_HEADING) {
        fprintf(fp, "%s\n", o->help);
        continue;
      }
      if (!o->help) continue;   /* (an ignored option has its own table's text) */
      char left[80];
      const int w = snprintf(left, sizeof left, "  --%s%s%s", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
      /* the first line of help beside the option (below it when the option is too long), the rest indented */
      const char *h = o->help;
      size_t first = strcspn(h, "\n");
      if (w + 1 <= HELP_COLUMN) fprintf(fp, "%-*s%.*s\n", HELP_COLUMN, left, (int)first, h);
      else if (w + 1 + (int)first <= 86) fprintf(fp, "%s %.*s\n", left, (int)first, h);
      else fprintf(fp, "%s\n%*s%.*s\n", left, HELP_COLUMN, "", (int)first, h);
      for (h += first; *h == '\n'; h += first) {
        h++;
        first = strcspn(h, "\n");
        fprintf(fp, "%*s%.*s\n", HELP_COLUMN, "", (int)first, h);
      }
    }
}
