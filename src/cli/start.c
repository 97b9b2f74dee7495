/* start.c — what the commands that start from one balloon share (see
 * common.h): the balloon the target options or a solve's JSON name. */
#include "common.h"

#include <stdio.h>
#include <string.h>

#include "balloon/status.h"
#include "options.h"
#include "report.h"

int cli_find_balloon(const char *cmd, const cli_target *t, const char *guess_path, balloon_solver *s,
                     balloon_solution *sol, const char *failure)
{
  const balloon_model *m = balloon_solver_model(s);
  memset(sol, 0, sizeof *sol);
  int st;
  if (guess_path) {
    char err[512];
    if (balloon_record_read_guess(guess_path, &sol->shot, err, sizeof err) != 0) {
      cli_error(cmd, "--guess: %s", err);
      return EXIT_USAGE;
    }
    st = balloon_solver_newton(s, BALLOON_FIX_L0, sol);
  } else if (t->has_pe) {
    st = balloon_solve_pe_nearest(s, t->pe, t->has_delta0_guess, t->delta0_guess, sol);
  } else {
    st = balloon_solve_l0(s, t->has_l0 ? t->l0 : balloon_l0_of_delta0(m, t->delta0), sol);
  }
  if (st == BALLOON_OK) return 0;
  if (!cli_say_branch_end(cmd, failure, st, m, sol)) cli_error(cmd, "%s: %s", failure, balloon_strerror(st));
  return EXIT_NOSOLVE;
}

int cli_say_branch_end(const char *cmd, const char *prefix, int st, const balloon_model *m, const balloon_solution *sol)
{
  if (st == BALLOON_EFOLD)
    cli_error(cmd, "%s: the branch from the straight string folds back at l0 = %.6g (Δ0 = %.6g, p_e = %.6g) before "
              "reaching the target; try --pe with --delta0-guess, or --guess", prefix, sol->shot.l0,
              balloon_delta0_of_l0(m, sol->shot.l0), sol->shot.pe);
  else if (st == BALLOON_EUNBOUNDED)
    cli_error(cmd, "%s: the branch from the straight string runs off to unbounded tension near l0 = %.6g "
              "(Δ0 = %.6g) before reaching the target; try --pe with --delta0-guess", prefix, sol->shot.l0,
              balloon_delta0_of_l0(m, sol->shot.l0));
  else
    return 0;
  return 1;
}

int cli_target_check(const char *cmd, const cli_target *t, const char *guess_path)
{
  if (t->has_delta0 + t->has_l0 + t->has_pe + (guess_path != NULL) != 1) {
    cli_error(cmd, "give exactly one of --delta0, --l0, --pe and --guess");
    return -1;
  }
  if (t->has_delta0_guess && !t->has_pe) {
    cli_error(cmd, "--delta0-guess picks among the balloons of --pe: it needs --pe");
    return -1;
  }
  return 0;
}
