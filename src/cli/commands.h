/* commands.h — the subcommands of `balloon`; each takes argv from its own name. */
#ifndef BALLOON_CLI_COMMANDS_H
#define BALLOON_CLI_COMMANDS_H

int cmd_solve(int argc, char **argv);
int cmd_trace(int argc, char **argv);
int cmd_folds(int argc, char **argv);
int cmd_stability(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_batch(int argc, char **argv);
int cmd_simulate(int argc, char **argv);

#endif
