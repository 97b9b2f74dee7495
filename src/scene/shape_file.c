/* shape_file.c — a disturbance's shape from CSV (see shape_csv.h): the
 * header's columns, then each line's fields, parsed from a buffer that
 * need not end in NUL (each field copied out, bounded, for strtod). */
#include "shape_file.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const names[] = {"s", "dx", "dy", "dz", "vx", "vy", "vz"};
enum { COLUMNS = 7, FIELD = 64 };

static int fail(char *why, size_t whylen, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(why, whylen, fmt, ap);
  va_end(ap);
  return -1;
}

/* the next line of text from *at: [*line, *line + *n), CR stripped */
static int next_line(const char *text, size_t len, size_t *at, const char **line, size_t *n)
{
  if (*at >= len) return 0;
  const char *start = text + *at, *nl = memchr(start, '\n', len - *at);
  size_t k = nl ? (size_t)(nl - start) : len - *at;
  *at += k + (nl != NULL);
  if (k > 0 && start[k - 1] == '\r') k--;
  *line = start;
  *n = k;
  return 1;
}

/* the field of a line starting at *pos, up to a comma or the end, trimmed of spaces */
static size_t field(const char *line, size_t n, size_t *pos, const char **f)
{
  size_t a = *pos, b = a;
  while (b < n && line[b] != ',') b++;
  *pos = b < n ? b + 1 : n + 1;
  while (a < b && (line[a] == ' ' || line[a] == '\t')) a++;
  while (b > a && (line[b - 1] == ' ' || line[b - 1] == '\t')) b--;
  *f = line + a;
  return b - a;
}

static int blank(const char *line, size_t n)
{
  for (size_t k = 0; k < n; k++)
    if (line[k] != ' ' && line[k] != '\t') return 0;
  return 1;
}

void balloon_shape_table_free(balloon_shape_table *t)
{
  free(t->s);
  for (int a = 0; a < 3; a++) {
    free(t->d[a]);
    free(t->v[a]);
  }
  memset(t, 0, sizeof *t);
}

int balloon_shape_parse(const char *text, size_t len, balloon_shape_table *t, char *why, size_t whylen)
{
  memset(t, 0, sizeof *t);
  size_t at = 0, n = 0;
  const char *line = NULL;
  long lineno = 0;
  int col[COLUMNS], ncol = 0, seen[COLUMNS] = {0};
  /* the header */
  for (;;) {
    if (!next_line(text, len, &at, &line, &n)) return fail(why, whylen, "no header line (s, dx, dy, dz, ...)");
    lineno++;
    if (!blank(line, n)) break;
  }
  for (size_t pos = 0; pos <= n;) {
    const char *f;
    const size_t k = field(line, n, &pos, &f);
    int c = 0;
    while (c < COLUMNS && !(strlen(names[c]) == k && memcmp(names[c], f, k) == 0)) c++;
    if (c == COLUMNS)
      return fail(why, whylen, "line %ld: column '%.*s' is not one of s, dx, dy, dz, vx, vy, vz", lineno,
                  (int)(k < FIELD ? k : FIELD), f);
    if (seen[c]) return fail(why, whylen, "line %ld: column '%s' twice", lineno, names[c]);   /* (so ncol ≤ COLUMNS) */
    seen[c] = 1;
    col[ncol++] = c;
  }
  if (!seen[0]) return fail(why, whylen, "line %ld: no column s", lineno);
  if (ncol < 2) return fail(why, whylen, "line %ld: no displacement or velocity column", lineno);
  /* the rows */
  size_t cap = 0;
  double *val[COLUMNS] = {0};
  int rc = 0;
  while (rc == 0 && next_line(text, len, &at, &line, &n)) {
    lineno++;
    if (blank(line, n)) continue;
    if (t->n == cap) {
      cap = cap ? 2 * cap : 64;
      for (int c = 0; c < COLUMNS && rc == 0; c++) {
        if (!seen[c]) continue;
        double *grown = realloc(val[c], sizeof(double) * cap);
        if (!grown) rc = fail(why, whylen, "out of memory at line %ld", lineno);
        else val[c] = grown;
      }
      if (rc) break;
    }
    size_t pos = 0;
    for (int q = 0; q < ncol && rc == 0; q++) {
      if (pos > n) {
        rc = fail(why, whylen, "line %ld: %d fields, the header has %d", lineno, q, ncol);
        break;
      }
      const char *f;
      const size_t k = field(line, n, &pos, &f);
      char buf[FIELD + 1];
      if (k == 0 || k > FIELD) {
        rc = fail(why, whylen, "line %ld: field %d (%s) is %s", lineno, q + 1, names[col[q]],
                  k == 0 ? "empty" : "too long for a number");
        break;
      }
      memcpy(buf, f, k);
      buf[k] = '\0';
      char *end;
      const double x = strtod(buf, &end);
      if (*end || !isfinite(x)) {
        rc = fail(why, whylen, "line %ld: field %d (%s): '%s' is not a finite number", lineno, q + 1, names[col[q]], buf);
        break;
      }
      val[col[q]][t->n] = x;
    }
    if (rc == 0 && pos <= n) rc = fail(why, whylen, "line %ld: more fields than the header's %d", lineno, ncol);
    if (rc == 0 && t->n > 0 && !(val[0][t->n] > val[0][t->n - 1]))
      rc = fail(why, whylen, "line %ld: s = %.17g does not increase (the line before: %.17g)", lineno, val[0][t->n],
                val[0][t->n - 1]);
    if (rc == 0) t->n++;
  }
  if (rc == 0 && t->n < 2) rc = fail(why, whylen, "%zu point%s: at least two are needed", t->n, t->n == 1 ? "" : "s");
  t->s = val[0];
  for (int a = 0; a < 3; a++) {
    t->d[a] = val[1 + a];
    t->v[a] = val[4 + a];
  }
  if (rc != 0) balloon_shape_table_free(t);
  return rc;
}

int balloon_shape_read(const char *path, balloon_shape_table *t, char *why, size_t whylen)
{
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    snprintf(why, whylen, "cannot read '%s': %s", path, strerror(errno));
    return -1;
  }
  size_t cap = 1 << 16, len = 0;
  char *text = malloc(cap);
  int rc = 0;
  if (!text) {
    snprintf(why, whylen, "out of memory for '%s'", path);
    rc = -1;
  }
  while (rc == 0) {
    if (len == cap) {
      char *grown = cap < ((size_t)64 << 20) ? realloc(text, 2 * cap) : NULL;
      if (!grown) {
        snprintf(why, whylen, "'%s' is larger than 64 MB", path);
        rc = -1;
        break;
      }
      text = grown;
      cap *= 2;
    }
    const size_t got = fread(text + len, 1, cap - len, fp);
    len += got;
    if (got == 0) {
      if (ferror(fp)) {
        snprintf(why, whylen, "cannot read '%s'", path);
        rc = -1;
      }
      break;
    }
  }
  fclose(fp);
  char parse_why[256];
  if (rc == 0 && balloon_shape_parse(text, len, t, parse_why, sizeof parse_why) != 0) {
    snprintf(why, whylen, "%s: %s", path, parse_why);
    rc = -1;
  }
  free(text);
  return rc;
}
