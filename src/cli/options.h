/* options.h — strict parsing of command-line values, with messages that
 * name the option at fault. */
#ifndef BALLOON_CLI_OPTIONS_H
#define BALLOON_CLI_OPTIONS_H

#include <stdbool.h>
#include <stddef.h>

/* Print "balloon CMD: MESSAGE" on stderr (printf-style). */
void cli_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* While buf is set (not NULL), cli_error writes MESSAGE into it instead
 * (to check a scene's values with the command line's own rules). */
void cli_error_capture(char *buf, size_t len);

/* Parse a finite number; on failure print an error naming opt and return false. */
bool cli_number(const char *cmd, const char *opt, const char *text, double *out);

/* A number > 0; a Δ0 (a number < 1).  Messages name opt. */
bool cli_positive(const char *cmd, const char *opt, const char *text, double *out);
bool cli_delta0(const char *cmd, const char *opt, const char *text, double *out);

/* Which balloon a command is about: --delta0, --l0, --pe, --delta0-guess,
 * as solve and trace both take them. */
typedef struct {
  int has_delta0, has_l0, has_pe, has_delta0_guess;
  double delta0, l0, pe, delta0_guess;
} cli_target;

/* Parse one of those options (by its long name) into t: 1 done, 0 not one
 * of them, −1 a bad value (message printed). */
int cli_target_option(const char *cmd, const char *name, const char *value, cli_target *t);

/* Parse an integer in [lo, hi]. */
bool cli_int(const char *cmd, const char *opt, const char *text, long lo, long hi, long *out);

/* getopt_long's ':' (a value is missing) or '?' (unknown option): say so,
 * with the nearest of opts' long names when there is one near. */
struct option;
void cli_bad_option(const char *cmd, int c, char **argv, const struct option *opts);

/* "OPT: expected a, b or c, got 'x'", with the nearest choice if one is near. */
void cli_bad_choice(const char *cmd, const char *opt, const char *value, const char *const *choices);

/* 0 when getopt left no operands, else print the first and return −1. */
int cli_no_operands(const char *cmd, int argc, char **argv);

/* The checks of outdir.h (src/files/), their line said: an output folder
 * made, writable and its names regular files or absent; 0 or −1. */
int cli_output_dir(const char *cmd, const char *opt, const char *dir, const char *const *names);

/* One run at a time in an output folder (outdir_lock): 0, or −1 said. */
int cli_lock_dir(const char *cmd, const char *opt, const char *dir, int *fd);
/* The same lock held until the program ends (a command's whole run). */
int cli_hold_dir(const char *cmd, const char *opt, const char *dir);

/* An output file, likewise (outdir_check_file). */
int cli_output_file(const char *cmd, const char *opt, const char *path);

/* "--KEY", malloc'ed (NULL if memory runs out): a scene's key as the
 * long option of the same name. */
char *cli_option_name(const char *key);

/* The nearest of the NULL-terminated words to word (at most two edits
 * away, or a prefix), or NULL: for "did you mean ...?". */
const char *cli_suggest(const char *word, const char *const *words);

/* Monotonic wall time in seconds. */
double cli_now(void);

/* Exit codes of the balloon program. */
enum { EXIT_USAGE = 2, EXIT_NOSOLVE = 3, EXIT_IO = 4, EXIT_PARTIAL = 5 };

#endif
