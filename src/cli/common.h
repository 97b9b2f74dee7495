/* common.h — the options every subcommand shares: the model (--gamma --h
 * --dn --b --Lambda --model --eyelet-radius) and the accuracy (--rtol
 * --atol --method), parsed into one struct. */
#ifndef BALLOON_CLI_COMMON_H
#define BALLOON_CLI_COMMON_H

#include <getopt.h>

#include "balloon/model.h"
#include "balloon/solve.h"
#include "balloon/shoot.h"
#include "options.h"

typedef struct {
  balloon_model model;
  double rtol, atol;
  int has_rtol, has_atol;
  double preset_rtol;      /* from --accuracy (0: none) */
  balloon_sens_method method;
  balloon_integrator integrator;
  balloon_clock clock;
  int quadrature_nodes;    /* --quadrature-nodes (0: adaptive) */
} cli_common;

/* getopt_long entries for the shared options, all with val = CLI_COMMON */
enum { CLI_COMMON = 200 };
#define CLI_COMMON_OPTIONS                                                       \
  {"gamma", required_argument, NULL, CLI_COMMON},                                \
  {"h", required_argument, NULL, CLI_COMMON},                                    \
  {"dn", required_argument, NULL, CLI_COMMON},                                   \
  {"b", required_argument, NULL, CLI_COMMON},                                    \
  {"Lambda", required_argument, NULL, CLI_COMMON},                               \
  {"model", required_argument, NULL, CLI_COMMON},                                \
  {"eyelet-radius", required_argument, NULL, CLI_COMMON},                        \
  {"rtol", required_argument, NULL, CLI_COMMON},                                 \
  {"atol", required_argument, NULL, CLI_COMMON},                                 \
  {"method", required_argument, NULL, CLI_COMMON},                               \
  {"accuracy", required_argument, NULL, CLI_COMMON},                             \
  {"integrator", required_argument, NULL, CLI_COMMON},                           \
  {"clock", required_argument, NULL, CLI_COMMON},                                \
  {"quadrature-nodes", required_argument, NULL, CLI_COMMON}

/* getopt_long entries for the options that name the balloon (cli_target,
 * options.h): --delta0, --l0, --pe, --delta0-guess, all with val = CLI_TARGET */
enum { CLI_TARGET = 201 };
#define CLI_TARGET_OPTIONS                                                       \
  {"delta0", required_argument, NULL, CLI_TARGET},                               \
  {"l0", required_argument, NULL, CLI_TARGET},                                   \
  {"pe", required_argument, NULL, CLI_TARGET},                                   \
  {"delta0-guess", required_argument, NULL, CLI_TARGET}

/* usage text for them */
extern const char cli_common_usage[];

void cli_common_init(cli_common *c);

/* Parse one shared option: 1 if valid, −1 (message printed) if not. */
int cli_common_option(const char *cmd, const char *name, const char *value, cli_common *c);

/* A model parameter continued from `from` to `to`: set the model to from,
 * and check both ends with the option's own rules; messages name --from
 * or --to.  0 or −1. */
int cli_common_param_range(const char *cmd, const char *name, double from, double to, cli_common *c);

/* After all options: check the model as a whole, default atol. 0 or −1. */
int cli_common_finish(const char *cmd, cli_common *c);

/* A solver for the options: model, sensitivity method, integrator and
 * tolerances; NULL (with "out of memory" said) if it cannot be made. */
balloon_solver *cli_common_solver(const char *cmd, const cli_common *c);

/* The balloon the target options (or a solve's JSON at guess_path) name,
 * by s: BALLOON_OK, a status, or −2 when the guess cannot be read (said). */
int cli_find_balloon(const char *cmd, const cli_target *target, const char *guess_path, balloon_solver *s,
                     balloon_solution *sol);

/* The target options name exactly one balloon (one of --delta0, --l0,
 * --pe, --guess; --delta0-guess only with --pe): 0, or −1 said. */
int cli_target_check(const char *cmd, const cli_target *target, const char *guess_path);

/* Run `balloon ARGS…` (args[0] the program's name, NULL-terminated) as a
 * child, its report on stderr (quiet: nowhere, its errors still on
 * stderr): 0 when it exits 0 (the pictures). */
int cli_run_plot(char *const *args, int quiet);

#endif
