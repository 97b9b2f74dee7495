/* common.h — the options every subcommand shares: the model (--gamma --h
 * --dn --b --Lambda --model --eyelet-radius) and the accuracy (--rtol
 * --atol --method), parsed into one struct. */
#ifndef BALLOON_CLI_COMMON_H
#define BALLOON_CLI_COMMON_H


#include "balloon/model.h"
#include "balloon/settings.h"
#include "balloon/solve.h"
#include "balloon/shoot.h"
#include "optable.h"
#include "options.h"

/* The model and accuracy options, libballoon's settings (settings.h):
 * their rules and messages are the library's, shared with scenes and the
 * Python module. */
typedef balloon_settings cli_common;

/* The shared options' tables (optable.h): the model and accuracy, over a
 * cli_common; the balloon named (--delta0, --l0, --pe, --delta0-guess),
 * over a cli_target, without usage text (each command says what they
 * mean to it). */
extern const cli_opt cli_common_opts[];
extern const cli_opt cli_target_opts[];

/* The target options' parser, for a command's own table of them (with
 * its own usage text; the table's offset is the cli_target's). */
int cli_target_call(const char *cmd, const char *name, const char *value, void *target);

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
 * by s: 0, or the exit status with the reason said (EXIT_USAGE: the guess
 * cannot be read; EXIT_NOSOLVE: "FAILURE: the solve's status"). */
int cli_find_balloon(const char *cmd, const cli_target *target, const char *guess_path, balloon_solver *s,
                     balloon_solution *sol, const char *failure);

/* A search from the straight string that ended at its branch's fold or
 * runaway (BALLOON_EFOLD, BALLOON_EUNBOUNDED), said as "PREFIX: where, and
 * the way round": 1, or 0 for any other status (nothing said). */
int cli_say_branch_end(const char *cmd, const char *prefix, int st, const balloon_model *m,
                       const balloon_solution *sol);

/* The target options name exactly one balloon (one of --delta0, --l0,
 * --pe, --guess; --delta0-guess only with --pe): 0, or −1 said. */
int cli_target_check(const char *cmd, const cli_target *target, const char *guess_path);

#endif
