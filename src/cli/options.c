/* options.c — number parsing and error messages for the command line. */
#define _POSIX_C_SOURCE 200809L
#include "options.h"

#include <errno.h>
#include <getopt.h>
#include <time.h>
#include <unistd.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <stddef.h>
#include <string.h>

#include "outdir.h"
#include "balloon/settings.h"
#include "balloon/status.h"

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
  /* the message whole (never cut), its control bytes shown as \xNN: a
   * scene file's or an argument's own bytes do not reach the terminal raw */
  va_start(ap, fmt);
  const int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  char small[1024], *msg = n >= 0 && (size_t)n < sizeof small ? small : malloc(n >= 0 ? (size_t)n + 1 : 1);
  if (!msg || n < 0) {
    fprintf(stderr, "balloon %s: (out of memory for the message)\n", cmd);
    return;
  }
  va_start(ap, fmt);
  vsnprintf(msg, (size_t)n + 1, fmt, ap);
  va_end(ap);
  fprintf(stderr, "balloon %s: ", cmd);
  for (const unsigned char *c = (const unsigned char *)msg; *c; c++) {
    if ((*c < 0x20 && *c != '\t') || *c == 0x7f) fprintf(stderr, "\\x%02x", *c);
    else fputc(*c, stderr);
  }
  fputc('\n', stderr);
  if (msg != small) free(msg);
}

bool cli_number(const char *cmd, const char *opt, const char *text, double *out)
{
  char why[600];
  if (balloon_text_number(opt, text, out, why, sizeof why) == BALLOON_OK) return true;
  cli_error(cmd, "%s", why);
  return false;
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
  char why[600];
  if (balloon_text_integer(opt, text, lo, hi, out, why, sizeof why) == BALLOON_OK) return true;
  cli_error(cmd, "%s", why);
  return false;
}

void cli_bad_option(const char *cmd, int c, char **argv, const struct option *opts)
{
  const char *arg = argv[optind - 1];
  if (c == ':') {
    cli_error(cmd, "%s: needs a value", arg);
    return;
  }
  /* the nearest long option, for a slip of the finger */
  const char *names[128];
  int n = 0;
  for (; opts && opts->name && n < 127; opts++) names[n++] = opts->name;
  names[n] = NULL;
  char word[64];
  snprintf(word, sizeof word, "%s", arg + strspn(arg, "-"));
  word[strcspn(word, "=")] = '\0';
  const char *near = n ? cli_suggest(word, names) : NULL;
  if (near)
    cli_error(cmd, "unknown option '%s' (did you mean --%s? see 'balloon %s --help')", arg, near, cmd);
  else
    cli_error(cmd, "unknown option '%s' (see 'balloon %s --help')", arg, cmd);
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

/* a check of outdir.h said: its status */
static int said(const char *cmd, int rc, const char *why)
{
  if (rc != 0) cli_error(cmd, "%s", why);
  return rc;
}

int cli_output_dir(const char *cmd, const char *opt, const char *dir, const char *const *names)
{
  char why[9000];
  return said(cmd, outdir_check(opt, dir, names, why, sizeof why), why);
}

int cli_output_file(const char *cmd, const char *opt, const char *path)
{
  char why[9000];
  return said(cmd, outdir_check_file(opt, path, why, sizeof why), why);
}

char *cli_option_name(const char *key)
{
  size_t len = strlen(key) + 3;
  char *opt = malloc(len);
  if (opt) snprintf(opt, len, "--%s", key);
  return opt;
}

const char *cli_suggest(const char *word, const char *const *words) { return balloon_text_suggest(word, words); }

void cli_bad_choice(const char *cmd, const char *opt, const char *value, const char *const *choices)
{
  char why[1200];
  int k;
  if (balloon_text_choice(opt, value, choices, &k, why, sizeof why) != BALLOON_OK) cli_error(cmd, "%s", why);
}

int cli_hold_dir(const char *cmd, const char *opt, const char *dir)
{
  int fd;   /* held until the program ends (the kernel releases it then) */
  return cli_lock_dir(cmd, opt, dir, &fd);
}

int cli_lock_dir(const char *cmd, const char *opt, const char *dir, int *fd)
{
  char why[9000];
  return said(cmd, outdir_lock(opt, dir, fd, why, sizeof why), why);
}
