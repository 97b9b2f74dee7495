/* common.c — the shared model and accuracy options (see common.h). */
#include "common.h"

#include <stdio.h>
#include <string.h>

#include "options.h"
#include "balloon/status.h"

static int common_call(const char *cmd, const char *name, const char *value, void *c)
{
  return cli_common_option(cmd, name, value, c);
}

int cli_target_call(const char *cmd, const char *name, const char *value, void *t)
{
  return cli_target_option(cmd, name, value, t);
}

const cli_opt cli_common_opts[] = {
  CLI_HEADING("model (defaults in brackets):"),
  CLI_CALL("gamma", common_call, "X", "stiffness over inertia γ = Y/(ρa²Ω²) [33]"),
  CLI_CALL("h", common_call, "X", "eyelet height H/a [10]"),
  CLI_CALL("dn", common_call, "X", "drag coefficient d_n [0]; d_n > 0 selects the non-planar model"),
  CLI_CALL("b", common_call, "X", "softening parameter b [0 = virgin]"),
  CLI_CALL("Lambda", common_call, "X|eyelet", "maximum previous stretch Λ [eyelet: Λ = λ_e]"),
  CLI_CALL("eyelet-radius", common_call, "X", "radius of the rotating eyelet, units of a [1]"),
  CLI_CALL("model", common_call, "M", "auto | planar | drag [auto]"),
  CLI_HEADING("accuracy:"),
  CLI_CALL("accuracy", common_call, "P", "fast | default | high | max: rtol 1e-5, 1e-8, 1e-10, 1e-12, with\n"
           "Newton and fold location set to match (--rtol/--atol override)"),
  CLI_CALL("rtol", common_call, "X", "integrator relative tolerance [1e-8]; Newton stops at rtol"),
  CLI_CALL("atol", common_call, "X", "integrator absolute tolerance [rtol/100]"),
  CLI_CALL("method", common_call, "M", "auto | variational | cvodes | quadrature [auto]: variational\n"
           "and cvodes shoot (CVODES with sensitivities); quadrature\n"
           "(drag-free only) takes the first integral's two\n"
           "quadratures, no ODE; auto is quadrature without drag and\n"
           "variational with it (JSON cost: method, chosen)"),
  CLI_CALL("quadrature-nodes", common_call, "N", "with --method quadrature: N Chebyshev intervals per piece\n"
           "of the quarter loop (2..128) [doubled from 8 until the\n"
           "interpolants' tails are below rtol/10]"),
  CLI_CALL("integrator", common_call, "I", "adams | bdf [adams]"),
  CLI_CALL("clock", common_call, "C", "what Adams steps in: tension (dτ = (p_e/p) ds, even steps\n"
           "through the widest point) | s [tension]"),
  CLI_END,
};

const cli_opt cli_target_opts[] = {
  CLI_CALL("delta0", cli_target_call, "X", NULL),
  CLI_CALL("l0", cli_target_call, "X", NULL),
  CLI_CALL("pe", cli_target_call, "X", NULL),
  CLI_CALL("delta0-guess", cli_target_call, "Y", NULL),
  CLI_END,
};

void cli_common_init(cli_common *c) { balloon_settings_init(c); }

int cli_common_option(const char *cmd, const char *name, const char *value, cli_common *c)
{
  char why[1200];
  const int st = balloon_settings_set(c, name, value, why, sizeof why);
  if (st == BALLOON_EINVAL) cli_error(cmd, "%s", why);
  return st == BALLOON_OK ? 1 : -1;
}

int cli_common_finish(const char *cmd, cli_common *c)
{
  char why[1200];
  if (balloon_settings_finish(c, why, sizeof why) == BALLOON_OK) return 0;
  cli_error(cmd, "%s", why);
  return -1;
}

int cli_common_param_range(const char *cmd, const char *name, double from, double to, cli_common *c)
{
  const double ends[2] = {to, from};      /* `from` last: it is the one kept */
  const char *opts[2] = {"--to", "--from"};
  for (int k = 0; k < 2; k++) {
    char v[64], msg[512] = "";
    snprintf(v, sizeof v, "%.17g", ends[k]);
    cli_common probe = *c;
    cli_error_capture(msg, sizeof msg);
    int rc = cli_common_option(cmd, name, v, k == 1 ? c : &probe);
    cli_error_capture(NULL, 0);
    if (rc < 0) {
      cli_error(cmd, "%s %s: as %s, %s", opts[k], v, name, msg);
      return -1;
    }
  }
  return 0;
}

balloon_solver *cli_common_solver(const char *cmd, const cli_common *c)
{
  balloon_solver *s = balloon_settings_solver(c);
  if (!s) cli_error(cmd, "out of memory");
  return s;
}
