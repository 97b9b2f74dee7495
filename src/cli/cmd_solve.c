/* cmd_solve.c — `balloon solve`: one steady balloon (or, with --all, every
 * balloon found) as JSON on stdout; errors on stderr with a non-zero exit. */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <unistd.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic.h"
#include "balloon/profile.h"
#include "balloon/find.h"
#include "balloon/solve.h"
#include "balloon/status.h"
#include "commands.h"
#include "common.h"
#include "options.h"
#include "report.h"
#include "scene.h"

static const char *const CMD = "solve";

typedef struct {
  cli_common c;
  cli_target t;             /* --delta0, --l0, --pe, --delta0-guess */
  int all;
  double l0_max;
  const char *guess_path, *shape_path;
  long shape_points;
  long crossings;          /* with --pe: keep the family with this many axis crossings (−1: any) */
  int shooting;            /* balloon_shooting */
  long segments;
  double max_growth;
  int progress;
} request;

static const char head[] =
  "usage: balloon solve [MODEL] (--delta0 X | --l0 X | --pe X [--delta0-guess Y] [--all])\n"
  "                     [--guess FILE] [--rtol X] [--atol X] [--shape FILE]\n"
  "\n";

static const cli_opt target_opts[] = {
  CLI_HEADING("what to find:"),
  CLI_CALL("delta0", cli_target_call, "X", "undeformed length parameter Δ0 = (l0 − h)/l0 < 1: find p_e,\n"
           "on the branch reached from the straight string by letting l0 out"),
  CLI_CALL("l0", cli_target_call, "X", "the same, giving l0 itself"),
  CLI_CALL("pe", cli_target_call, "X", "eyelet tension: find l0 (all balloons by an angle scan)"),
  CLI_CALL("delta0-guess", cli_target_call, "Y", "with --pe: report the balloon whose Δ0 is nearest Y\n"
           "[default: the shortest string]"),
  CLI_END,
};

static const char *const shootings[] = {"single", "multiple", "auto", NULL};
static const int shooting_values[] = {BALLOON_SHOOTING_SINGLE, BALLOON_SHOOTING_MULTIPLE, BALLOON_SHOOTING_AUTO};

static const cli_opt solve_opts[] = {
  CLI_FLAG("all", request, all, "a JSON array of every balloon found: with --pe by the angle\n"
           "scan; with --delta0/--l0 on the families that scan meets at\n"
           "stretch 1.5 and 2, traced through their folds to λ_e = 4"),
  CLI_LONG("crossings", request, crossings, CLI_NO_FLAG, 0, 1000, "K",
          "with --pe: only the family whose string crosses the axis K times"),
  CLI_POSITIVE("l0-max", request, l0_max, CLI_NO_FLAG, "X", "with --pe: longest string the scan explores; with --all:\n"
               "and the families are followed to [4h]"),
  CLI_STRING("guess", request, guess_path, "FILE", "start Newton from a previous solve's JSON, then step to the target"),
  CLI_HEADING("shooting (the final Newton; the search itself shoots once over the string):"),
  CLI_CHOICE("shooting", request, shooting, shootings, shooting_values, "S",
             "single | multiple | auto [single]: auto cuts the string into\n"
             "segments when single shooting's growth exceeds --max-growth\n"
             "or its Newton does not converge"),
  CLI_LONG("segments", request, segments, CLI_NO_FLAG, 2, 256, "M", "segments of multiple shooting, 2..256 [about 4 per loop, ≥ 4]"),
  CLI_POSITIVE("max-growth", request, max_growth, CLI_NO_FLAG, "G", "auto's limit on the growth of single shooting [100]"),
  CLI_HEADING("output:"),
  CLI_STRING("shape", request, shape_path, "FILE", "write the shape as CSV s,x,y,z,r,lambda,p (with --all: FILE-K)"),
  CLI_LONG("shape-points", request, shape_points, CLI_NO_FLAG, 2, 1000000, "N", "uniform samples in the shape [201]"),
  CLI_FLAG("progress", request, progress, "progress of a long search on stderr [when stderr is a terminal]"),
  CLI_HEADING("\nexit: 0 a balloon (JSON on stdout); 2 bad input; 3 no balloon, or no convergence\n"
              "      (said on stderr with the residual reached, nothing on stdout); 4 --shape\n"
              "      cannot be written"),
  CLI_END,
};

static const cli_table tables[] = {
  {cli_common_opts, offsetof(request, c)},
  {scene_opts, 0},
  {target_opts, offsetof(request, t)},
  {solve_opts, 0},
  {NULL, 0},
};

/* 0: parsed; 1: --help shown; -1: error printed */
static int parse(int argc, char **argv, request *rq)
{
  memset(rq, 0, sizeof *rq);
  cli_common_init(&rq->c);
  rq->shape_points = 201;
  rq->crossings = -1;
  rq->segments = 0;
  rq->max_growth = 0.0;   /* the library's [100] */
  rq->progress = isatty(2);
  const int rc = cli_parse(CMD, argc, argv, tables, rq, head);
  if (rc != 0) return rc;
  if (cli_common_finish(CMD, &rq->c) != 0) return -1;
  if (rq->c.method == BALLOON_SENS_QUADRATURE && (rq->shooting != BALLOON_SHOOTING_SINGLE || rq->segments)) {
    cli_error(CMD, "%s: --method quadrature integrates nothing to cut into segments; give one or the other",
              rq->segments ? "--segments" : "--shooting");
    return -1;
  }
  int targets = rq->t.has_delta0 + rq->t.has_l0 + rq->t.has_pe;
  if (targets > 1) {
    cli_error(CMD, "give only one of --delta0, --l0 and --pe");
    return -1;
  }
  if (targets == 0 && !rq->guess_path) {
    cli_error(CMD, "nothing to solve for: give --delta0, --l0, --pe or --guess");
    return -1;
  }
  if (rq->all && !rq->t.has_pe && !rq->t.has_delta0 && !rq->t.has_l0) {
    cli_error(CMD, "--all lists the balloons of one eyelet tension or length: give --pe, --delta0 or --l0");
    return -1;
  }
  if (rq->all && rq->guess_path) {
    cli_error(CMD, "--all scans for every balloon: it takes no --guess");
    return -1;
  }
  if (rq->crossings >= 0 && !rq->t.has_pe) {
    cli_error(CMD, "--crossings picks a family among the balloons of one eyelet tension: it needs --pe");
    return -1;
  }
  if (rq->l0_max > 0.0 && !rq->t.has_pe && !rq->all) {
    cli_error(CMD, "--l0-max bounds the scan over one eyelet tension, and the families of --all: it needs --pe "
              "or --all");
    return -1;
  }
  if (rq->all && rq->t.has_delta0_guess) {
    cli_error(CMD, "--delta0-guess picks one balloon and --all lists every one: give only one of them");
    return -1;
  }
  if (rq->t.has_delta0_guess && !rq->t.has_pe) {
    cli_error(CMD, "--delta0-guess picks among the balloons of one eyelet tension: it needs --pe");
    return -1;
  }
  if (rq->t.has_delta0) {
    rq->t.l0 = balloon_l0_of_delta0(&rq->c.model, rq->t.delta0);
    rq->t.has_l0 = 1;
  }
  return 0;
}

/* Explain a failed solve on stderr: the cause, and what was reached. */
static void explain(const request *rq, int st, const balloon_solution *sol, double l0_max)
{
  const balloon_model *m = &rq->c.model;
  switch (st) {
  case BALLOON_EFOLD: cli_say_branch_end(CMD, "no convergence", st, m, sol); break;
  case BALLOON_EUNBOUNDED: cli_say_branch_end(CMD, "no balloon", st, m, sol); break;
  case BALLOON_ENOTFOUND:
    if (!rq->t.has_pe)
      cli_error(CMD, "no balloon with l0 = %.6g (Δ0 = %.6g) and λ_e <= 4 found on the families met at "
                "stretch 1.5 and 2", rq->t.l0, balloon_delta0_of_l0(m, rq->t.l0));
    else if (rq->crossings >= 0)
      cli_error(CMD, "no balloon with p_e = %.6g and %ld axis crossings found for l0 <= %.6g", rq->t.pe,
                rq->crossings, l0_max);
    else
      cli_error(CMD, "no balloon with p_e = %.6g found for l0 <= %.6g", rq->t.pe,
                l0_max);
    break;
  case BALLOON_EIMPOSSIBLE:
    cli_error(CMD, "no balloon: with p_e = %.6g the tension would vanish before the string reaches the rotating "
              "eyelet (the first integral needs p_e >= %.6g at eyelet radius %g)", rq->t.pe,
              balloon_model_pe_min(m), m->eyelet_radius);
    break;
  case BALLOON_ETOOMANY:
    cli_error(CMD, "no search: a balloon with p_e = %.6g and h = %g would cross the axis at least %.0f times; the "
              "angle scan follows at most %d", rq->t.pe, m->h, balloon_model_crossings_min(m, rq->t.pe),
              BALLOON_MAX_CROSSINGS);
    break;
  case BALLOON_ENOCONV:
    if (!isfinite(sol->residual))
      /* no number to converge from: the shot's end is not finite there */
      cli_error(CMD, "no convergence: the residual is not a finite number at the start (p_e = %.6g, l0 = %.6g)%s",
                sol->shot.pe, sol->shot.l0,
                m->lambda_mode == BALLOON_LAMBDA_FIXED && m->Lambda > 3.0
                  ? "; --Lambda is far outside the law's range 1 < λ <= 3, where the softened law overflows"
                  : "; the model's numbers overflow there");
    else
      cli_error(CMD, "no convergence: Newton's method stopped with residual %.3e after %d iterations",
                sol->residual, sol->newton_iterations);
    break;
  default:
    cli_error(CMD, "no convergence: %s", balloon_strerror(st));
    break;
  }
}

static void shape_name(const char *path, int k, char *out, size_t len)
{
  const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
  if (dot && (!slash || dot > slash))
    snprintf(out, len, "%.*s-%d%s", (int)(dot - path), path, k, dot);
  else
    snprintf(out, len, "%s-%d", path, k);
}

/* progress of a long search: one line on stderr, rewritten, then erased */
static void show_progress(void *ctx, const char *stage, double fraction)
{
  (void)ctx;
  if (fraction < 0.0) fprintf(stderr, "\r\033[K");
  else fprintf(stderr, "\rsolve: %s %3.0f%%\033[K", stage, 100.0 * fraction);
}

static int run(int argc, char **argv);

/* --scene FILE [--curve NAME]: the scene's options first, the user's after */
int cmd_solve(int argc, char **argv) { return scene_run(CMD, argc, argv, run, tables); }

static int run(int argc, char **argv)
{
  request rq;
  int pr = parse(argc, argv, &rq);
  if (pr != 0) return pr > 0 ? 0 : EXIT_USAGE;
  balloon_find_spec spec = rq.t.has_pe ? balloon_find_pe(rq.t.pe) : balloon_find_l0(rq.t.has_l0 ? rq.t.l0 : 0.0);
  spec.all = rq.all;
  spec.has_delta0_guess = rq.t.has_delta0_guess;
  spec.delta0_guess = rq.t.delta0_guess;
  spec.crossings = (int)rq.crossings;
  if (rq.guess_path) {
    char err[512];
    if (balloon_record_read_guess(rq.guess_path, &spec.guess, err, sizeof err) != 0) {
      cli_error(CMD, "--guess: %s", err);
      return EXIT_USAGE;
    }
    spec.has_guess = 1;
  }
  /* the output can be written: found now, not after the solve */
  if (rq.shape_path && cli_output_file(CMD, "--shape", rq.shape_path) != 0) return EXIT_IO;
  balloon_solver *s = cli_common_solver(CMD, &rq.c);
  if (!s) return EXIT_NOSOLVE;
  if (rq.progress) balloon_solver_set_progress(s, show_progress, NULL);
  balloon_solver_set_shooting(s, rq.shooting, (int)rq.segments, rq.max_growth);
  if (rq.l0_max > 0.0) balloon_solver_set_l0_max(s, rq.l0_max);
  const balloon_model *m = balloon_solver_model(s);
  balloon_found found;
  int st = balloon_find(s, &spec, &found);
  if (rq.progress) show_progress(NULL, "", -1.0);
  balloon_solver_set_progress(s, NULL, NULL);
  if (st != BALLOON_OK) {
    if (found.solutions) explain(&rq, st, &found.solutions[0], balloon_solver_l0_max(s));
    else cli_error(CMD, "%s", balloon_strerror(st));
    balloon_found_free(&found);
    balloon_solver_free(s);
    return EXIT_NOSOLVE;
  }
  json_t *out = rq.all ? json_array() : NULL;
  int rc = 0;
  for (int k = 0; k < found.n && rc == 0; k++) {
    balloon_profile prof;
    char path[4200];
    const char *shape = rq.shape_path;
    if (shape && rq.all) {
      shape_name(rq.shape_path, k + 1, path, sizeof path);
      shape = path;
    }
    st = report_profile(balloon_solver_shooter(s), m, &found.solutions[k].shot, (int)rq.shape_points, shape, &prof);
    if (st != BALLOON_OK) {
      if (st == BALLOON_EIO) {
        cli_error(CMD, "--shape: cannot write '%s': %s", shape, atomic_last_reason());
        rc = EXIT_IO;
      } else {
        cli_error(CMD, "profile of the solution failed: %s", balloon_strerror(st));
        rc = EXIT_NOSOLVE;
      }
      break;
    }
    json_t *j = balloon_record_solution(s, &found.solutions[k], &prof, found.seconds, found.fallbacks);
    if (prof.outside_model)
      cli_error(CMD, "warning: %s outside the model's range 1 < λ <= 3 (λ_e = %.6g, least stretch %.6g): "
                "an extrapolation", rq.all ? "a balloon is" : "the balloon is", prof.lambda_e, prof.lambda_min);
    json_object_set_new(j, "error_estimate", balloon_record_error(&found.errors[k]));
    if (rq.all) json_array_append_new(out, j);
    else out = j;
  }
  if (rc == 0 && report_print(CMD, out) != 0) rc = EXIT_IO;
  json_decref(out);
  balloon_found_free(&found);
  balloon_solver_free(s);
  return rc;
}
