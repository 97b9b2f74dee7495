/* options.c — number parsing and error messages for the command line. */
#define _POSIX_C_SOURCE 200809L
#include "options.h"

#include <errno.h>
#include <getopt.h>
#include <sys/stat.h>
#include <time.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <stddef.h>
#include <string.h>

static char *capture;
static size_t capture_len;

void cli_error_capture(char *buf, size_t len)
{
  capture = buf;
  capture_len = len;
}

void cli_error(const char *cmd, const char *fmt, ...)
{
  va_list ap;
  if (capture) {
    va_start(ap, fmt);
    vsnprintf(capture, capture_len, fmt, ap);
    va_end(ap);
    return;
  }
  fprintf(stderr, "balloon %s: ", cmd);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
}

bool cli_number(const char *cmd, const char *opt, const char *text, double *out)
{
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v)) {
    cli_error(cmd, "%s: expected a number, got '%s'", opt, text);
    return false;
  }
  *out = v;
  return true;
}

bool cli_positive(const char *cmd, const char *opt, const char *text, double *out)
{
  if (!cli_number(cmd, opt, text, out)) return false;
  if (*out > 0.0) return true;
  cli_error(cmd, "%s: must be a number > 0, got '%s'", opt, text);
  return false;
}

bool cli_delta0(const char *cmd, const char *opt, const char *text, double *out)
{
  if (!cli_number(cmd, opt, text, out)) return false;
  if (*out < 1.0) return true;
  cli_error(cmd, "%s: must be < 1 (Δ0 = (l0 − h)/l0), got '%s'", opt, text);
  return false;
}

bool cli_int(const char *cmd, const char *opt, const char *text, long lo, long hi, long *out)
{
  char *end;
  errno = 0;
  long v = strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
    cli_error(cmd, "%s: expected a whole number from %ld to %ld, got '%s'", opt, lo, hi, text);
    return false;
  }
  *out = v;
  return true;
}

int cli_model_option(const char *cmd, const char *name, const char *value, balloon_model *m)
{
  double v;
  if (strcmp(name, "Lambda") == 0) {
    if (strcmp(value, "eyelet") == 0) {
      m->lambda_mode = BALLOON_LAMBDA_EYELET;
      return 1;
    }
    if (!cli_number(cmd, "--Lambda", value, &v)) return -1;
    if (!(v >= 1.0)) {
      cli_error(cmd, "--Lambda: must be 'eyelet' or a number >= 1, got '%s'", value);
      return -1;
    }
    m->lambda_mode = BALLOON_LAMBDA_FIXED;
    m->Lambda = v;
    return 1;
  }
  if (strcmp(name, "model") == 0) {
    if (strcmp(value, "auto") == 0) m->kind = BALLOON_KIND_AUTO;
    else if (strcmp(value, "planar") == 0) m->kind = BALLOON_KIND_PLANAR;
    else if (strcmp(value, "drag") == 0) m->kind = BALLOON_KIND_DRAG;
    else {
      cli_error(cmd, "--model: expected auto, planar or drag, got '%s'", value);
      return -1;
    }
    return 1;
  }
  static const struct {
    const char *name;
    size_t offset;
    bool positive;   /* > 0, else ≥ 0 */
  } table[] = {
    {"gamma", offsetof(balloon_model, gamma), true},
    {"h", offsetof(balloon_model, h), true},
    {"dn", offsetof(balloon_model, dn), false},
    {"b", offsetof(balloon_model, b), false},
    {"eyelet-radius", offsetof(balloon_model, eyelet_radius), false},
  };
  for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
    if (strcmp(name, table[i].name) != 0) continue;
    char opt[40];
    snprintf(opt, sizeof opt, "--%s", name);
    if (!cli_number(cmd, opt, value, &v)) return -1;
    if (table[i].positive ? !(v > 0.0) : !(v >= 0.0)) {
      cli_error(cmd, "%s: must be a number %s 0, got '%s'", opt, table[i].positive ? ">" : ">=", value);
      return -1;
    }
    *(double *)((char *)m + table[i].offset) = v;
    return 1;
  }
  return 0;
}

void cli_bad_option(const char *cmd, int c, char **argv)
{
  if (c == ':')
    cli_error(cmd, "%s: needs a value", argv[optind - 1]);
  else
    cli_error(cmd, "unknown option '%s' (see 'balloon %s --help')", argv[optind - 1], cmd);
}

int cli_no_operands(const char *cmd, int argc, char **argv)
{
  if (optind >= argc) return 0;
  cli_error(cmd, "unexpected argument '%s'", argv[optind]);
  return -1;
}

double cli_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int cli_make_dirs(const char *dir)
{
  char buf[4200];
  if (strlen(dir) >= sizeof buf) {
    errno = ENAMETOOLONG;
    return -1;
  }
  strcpy(buf, dir);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
      *p = '/';
    }
  return mkdir(buf, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

int cli_target_option(const char *cmd, const char *name, const char *value, cli_target *t)
{
  if (strcmp(name, "delta0") == 0) {
    if (!cli_delta0(cmd, "--delta0", value, &t->delta0)) return -1;
    t->has_delta0 = 1;
  } else if (strcmp(name, "l0") == 0) {
    if (!cli_positive(cmd, "--l0", value, &t->l0)) return -1;
    t->has_l0 = 1;
  } else if (strcmp(name, "pe") == 0) {
    if (!cli_positive(cmd, "--pe", value, &t->pe)) return -1;
    t->has_pe = 1;
  } else if (strcmp(name, "delta0-guess") == 0) {
    if (!cli_number(cmd, "--delta0-guess", value, &t->delta0_guess)) return -1;
    t->has_delta0_guess = 1;
  } else {
    return 0;
  }
  return 1;
}
