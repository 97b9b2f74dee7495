/* common.c — the shared model and accuracy options (see common.h). */
#include "common.h"

#include <stdio.h>
#include <string.h>

#include "options.h"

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

void cli_common_init(cli_common *c)
{
  memset(c, 0, sizeof *c);
  balloon_model_default(&c->model);
  c->rtol = 1e-8;
  c->method = BALLOON_SENS_AUTO;
  c->clock = BALLOON_CLOCK_TENSION;
}

int cli_common_option(const char *cmd, const char *name, const char *value, cli_common *c)
{
  if (strcmp(name, "accuracy") == 0) {
    static const struct { const char *name; double rtol; } presets[] = {
      {"fast", 1e-5}, {"default", 1e-8}, {"high", 1e-10}, {"max", 1e-12}};
    for (size_t k = 0; k < sizeof presets / sizeof *presets; k++)
      if (strcmp(value, presets[k].name) == 0) {
        c->preset_rtol = presets[k].rtol;
        return 1;
      }
    cli_bad_choice(cmd, "--accuracy", value, (const char *const[]){"fast", "default", "high", "max", NULL});
    return -1;
  }
  if (strcmp(name, "rtol") == 0) {
    c->has_rtol = 1;
    if (!cli_number(cmd, "--rtol", value, &c->rtol)) return -1;
    if (!(c->rtol >= 1e-14 && c->rtol <= 1e-2)) {
      cli_error(cmd, "--rtol: must lie in [1e-14, 1e-2], got '%s'", value);
      return -1;
    }
    return 1;
  }
  if (strcmp(name, "atol") == 0) {
    if (!cli_number(cmd, "--atol", value, &c->atol)) return -1;
    if (!(c->atol > 0.0 && c->atol <= 1e-2)) {
      cli_error(cmd, "--atol: must lie in (0, 1e-2], got '%s'", value);
      return -1;
    }
    c->has_atol = 1;
    return 1;
  }
  if (strcmp(name, "integrator") == 0) {
    if (strcmp(value, "adams") == 0) c->integrator = BALLOON_ADAMS;
    else if (strcmp(value, "bdf") == 0) c->integrator = BALLOON_BDF;
    else {
      cli_bad_choice(cmd, "--integrator", value, (const char *const[]){"adams", "bdf", NULL});
      return -1;
    }
    return 1;
  }
  if (strcmp(name, "quadrature-nodes") == 0) {
    long n;
    if (!cli_int(cmd, "--quadrature-nodes", value, 2, 128, &n)) return -1;
    c->quadrature_nodes = (int)n;
    return 1;
  }
  if (strcmp(name, "clock") == 0) {
    if (strcmp(value, "tension") == 0) c->clock = BALLOON_CLOCK_TENSION;
    else if (strcmp(value, "s") == 0) c->clock = BALLOON_CLOCK_ARCLENGTH;
    else {
      cli_bad_choice(cmd, "--clock", value, (const char *const[]){"tension", "s", NULL});
      return -1;
    }
    return 1;
  }
  if (strcmp(name, "method") == 0) {
    if (strcmp(value, "variational") == 0) c->method = BALLOON_SENS_VARIATIONAL;
    else if (strcmp(value, "cvodes") == 0) c->method = BALLOON_SENS_CVODES;
    else if (strcmp(value, "quadrature") == 0) c->method = BALLOON_SENS_QUADRATURE;
    else if (strcmp(value, "auto") == 0) c->method = BALLOON_SENS_AUTO;
    else {
      cli_bad_choice(cmd, "--method", value, (const char *const[]){"auto", "variational", "cvodes", "quadrature", NULL});
      return -1;
    }
    return 1;
  }
  return cli_model_option(cmd, name, value, &c->model) == 1 ? 1 : -1;
}

int cli_common_finish(const char *cmd, cli_common *c)
{
  const char *why;
  if (balloon_model_check(&c->model, &why) != 0) {
    cli_error(cmd, "%s", why);
    return -1;
  }
  /* a preset sets what was not given explicitly; Newton's tolerance
   * (rtol times the string's length) and the fold locator's (its error
   * estimate includes 50 rtol, balloon_location_error, trace.h) follow rtol */
  if (c->method == BALLOON_SENS_QUADRATURE && !balloon_model_planar(&c->model)) {
    cli_error(cmd, "--method quadrature: drag-free models only (d_n = 0, --model planar or auto), got d_n = %g%s; "
              "with drag shoot (--method variational)", c->model.dn, c->model.kind == BALLOON_KIND_DRAG ? ", --model drag" : "");
    return -1;
  }
  if (c->preset_rtol > 0.0 && !c->has_rtol) c->rtol = c->preset_rtol;
  if (!c->has_atol) c->atol = 1e-2 * c->rtol;
  return 0;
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
  balloon_solver *s = balloon_solver_create(&c->model, c->method);
  if (!s) {
    cli_error(cmd, "out of memory");
    return NULL;
  }
  balloon_shooter_set_integrator(balloon_solver_shooter(s), c->integrator);
  balloon_shooter_set_clock(balloon_solver_shooter(s), c->clock);
  balloon_shooter_set_quadrature_nodes(balloon_solver_shooter(s), c->quadrature_nodes);
  balloon_solver_set_tolerances(s, c->rtol, c->atol, 0.0);
  return s;
}
