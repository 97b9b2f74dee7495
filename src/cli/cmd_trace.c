/* cmd_trace.c — `balloon trace`: a whole solution curve by pseudo-arclength,
 * every fold (in Δ0, p_e and the continued parameter) and branch point
 * located, written to DIR/branch.csv and DIR/special.json. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "atomic.h"
#include "balloon/curve.h"
#include "balloon/trace.h"
#include "balloon/status.h"
#include "commands.h"
#include "common.h"
#include "options.h"
#include "report.h"
#include "scene.h"

static const char *const CMD = "trace";

typedef enum { P_DELTA0, P_L0, P_PE, P_MODEL } param_kind;

typedef struct {
  cli_common c;
  cli_target t;             /* --delta0, --l0, --pe, --delta0-guess */
  balloon_trace_opts o;     /* the library's options, its defaults first */
  param_kind kind;
  balloon_param q;
  const char *param_name;
  double from, to;
  int has_from, has_to;
  int has_h0, has_h_min, has_h_max;
  int has_start_pe;
  double start_pe;
  const char *guess_path, *out_dir;
  int progress;
} request;

/* --param NAME */
static int param_option(const char *cmd, const char *name, const char *value, void *request_)
{
  (void)name;
  request *rq = request_;
  rq->param_name = value;
  if (strcmp(value, "delta0") == 0) rq->kind = P_DELTA0;
  else if (strcmp(value, "l0") == 0) rq->kind = P_L0;
  else if (strcmp(value, "pe") == 0) rq->kind = P_PE;
  else {
    const int q = balloon_param_of(value);
    if (q < 0) {
      cli_bad_choice(cmd, "--param", value, (const char *const[]){"delta0", "l0", "pe", "gamma", "h", "dn", "b",
                                                                  "Lambda", "eyelet-radius", NULL});
      return -1;
    }
    rq->kind = P_MODEL;
    rq->q = (balloon_param)q;
  }
  return 1;
}

static const char head[] = "usage: balloon trace [MODEL] --param NAME --from X --to Y [--out DIR] [OPTIONS]\n\n";

static const cli_opt what_opts[] = {
  CLI_HEADING("what to trace:"),
  CLI_CALL("param", param_option, "NAME", "delta0 | l0 | pe, or a model parameter gamma | h | dn | b |\n"
           "Lambda | eyelet-radius (then hold --delta0, --l0 or --pe fixed)"),
  CLI_NUMBER("from", request, from, CLI_GIVEN(request, has_from), -HUGE_VAL, HUGE_VAL, "X",
             "start where NAME = X"),
  CLI_NUMBER("to", request, to, CLI_GIVEN(request, has_to), -HUGE_VAL, HUGE_VAL, "Y",
             "stop where it reaches Y, however often it turns back on the way"),
  CLI_END,
};

static const cli_opt target_opts[] = {
  CLI_CALL("delta0", cli_target_call, "X", "with a model parameter: the Δ0 held fixed"),
  CLI_CALL("l0", cli_target_call, "X", "with a model parameter: the l0 held fixed"),
  CLI_CALL("pe", cli_target_call, "X", "with a model parameter: the p_e held fixed"),
  CLI_CALL("delta0-guess", cli_target_call, "Y", "starting at a tension: the balloon with Δ0 nearest Y"),
  CLI_END,
};

static const cli_opt trace_opts[] = {
  CLI_STRING("guess", request, guess_path, "FILE", "start from a previous solve's JSON"),
  CLI_POSITIVE("start-pe", request, start_pe, CLI_GIVEN(request, has_start_pe), "P",
               "start from the balloon with p_e = P (nearest --delta0-guess),\n"
               "stepped to --from along its branch"),
  CLI_FLAG("switch", request, o.switch_branches, "also trace the branches leaving every branch point"),
  CLI_INT("segments", request, o.segments, CLI_NO_FLAG, 2, 256, "M",
          "trace by multiple shooting over M segments (2..256; with\n"
          "--param delta0, l0 or pe) [single shooting]"),
  CLI_HEADING("accuracy of the path:"),
  CLI_NUMBER("path-rtol", request, o.path_rtol, CLI_NO_FLAG, 1e-14, 1e-2, "X",
             "follow the curve at this looser integrator tolerance and\n"
             "correct every row, fold and branch point at --rtol\n"
             "[--rtol: the path is the rows]; 1e-5 to 1e-6 is fastest\n"
             "for --rtol below 1e-9, where the path still follows the curve"),
  CLI_INT("threads", request, o.threads, CLI_NO_FLAG, 1, 64, "N",
          "rows corrected by N threads in all (N − 1 while the path\n"
          "goes on); with --stability, N ≥ 2 computes each spectrum's\n"
          "two resolutions at once; the same rows for any N [the cores, ≤ 8]"),
  CLI_HEADING("stability (docs/stability.md):"),
  CLI_FLAG("stability", request, o.stability,
           "the leading spectrum of every row (branch.csv: stable,\n"
           "unstable_count, max_re, omega) and every change of stability\n"
           "located between rows (special.json: stability_change, kind\n"
           "real | hopf | krein); not with --path-rtol or --segments"),
  CLI_INT("stability-count", request, o.stability_modes, CLI_NO_FLAG, 2, 400, "K",
          "leading modes per row, by |σ| [12] (stability's --count)"),
  CLI_INT("stability-modes", request, o.stability_modes, CLI_NO_FLAG, 2, 400, "K", NULL),   /* (its old name) */
  CLI_INT("stability-points", request, o.stability_points, CLI_NO_FLAG, 8, 400, "N",
          "Chebyshev intervals to start from [32]"),
  CLI_NUMBER("stability-tol", request, o.stability_tol, CLI_NO_FLAG, 0, 1e-2, "X",
             "raise them (× 1.5) until each mode's error is below\n"
             "X (1 + |σ|); 0: keep them [1e-6]"),
  CLI_INT("stability-points-cap", request, o.stability_max_points, CLI_NO_FLAG, 8, 400, "N",
          "but not past N [108] (the check, at 1.5 times, may pass it); a row\n"
          "still above X has its modes counted unresolved (stable 0)"),
  CLI_INT("stability-max-points", request, o.stability_max_points, CLI_NO_FLAG, 8, 400, "N", NULL),   /* (old name) */
  CLI_INT("criticality", request, o.criticality, CLI_NO_FLAG, 0, 1, "0|1",
          "each Hopf point's first Lyapunov coefficient, on the motion model [1]"),
  CLI_HEADING("steps and output:"),
  CLI_LONG("max-points", request, o.max_points, CLI_NO_FLAG, 2, 10000000, "N", "point budget per branch [2000]"),
  CLI_POSITIVE("h0", request, o.h0, CLI_GIVEN(request, has_h0), "X", "first arclength step [0.05]"),
  CLI_POSITIVE("h-min", request, o.h_min, CLI_GIVEN(request, has_h_min), "X", "least arclength step [1e-7]"),
  CLI_POSITIVE("h-max", request, o.h_max, CLI_GIVEN(request, has_h_max), "X",
               "largest arclength step [1] (the steps not given fit the ones given)"),
  CLI_STRING("out", request, out_dir, "DIR", "write DIR/branch.csv and DIR/special.json [trace]"),
  CLI_FLAG("progress", request, progress, "progress on stderr (default: when stderr is a terminal)"),
  CLI_END,
};

static const cli_table tables[] = {
  {cli_common_opts, offsetof(request, c)},
  {scene_opts, 0},
  {what_opts, 0},
  {target_opts, offsetof(request, t)},
  {trace_opts, 0},
  {NULL, 0},
};

static int parse(int argc, char **argv, request *rq)
{
  memset(rq, 0, sizeof *rq);
  cli_common_init(&rq->c);
  rq->o = balloon_trace_defaults();
  rq->out_dir = "trace";
  rq->progress = isatty(2);
  const int rc = cli_parse(CMD, argc, argv, tables, rq, head);
  if (rc != 0) return rc;
  if (!rq->param_name) { cli_error(CMD, "--param is required"); return -1; }
  if (!rq->has_from || !rq->has_to) { cli_error(CMD, "--from and --to are required"); return -1; }
  if (rq->from == rq->to) { cli_error(CMD, "--from and --to must differ"); return -1; }
  if (balloon_trace_fit_steps(&rq->o, rq->has_h0, rq->has_h_min, rq->has_h_max) != BALLOON_OK) {
    cli_error(CMD, "steps: need --h-min <= --h0 <= --h-max");
    return -1;
  }
  if (rq->kind == P_DELTA0 && (rq->from >= 1.0 || rq->to >= 1.0)) {
    cli_error(CMD, "--from/--to: Δ0 must be < 1");
    return -1;
  }
  if ((rq->kind == P_L0 || rq->kind == P_PE) && (rq->from <= 0.0 || rq->to <= 0.0)) {
    cli_error(CMD, "--from/--to: %s must be > 0", rq->param_name);
    return -1;
  }
  int fixed = rq->t.has_delta0 + rq->t.has_l0 + rq->t.has_pe;
  if (rq->kind == P_MODEL) {
    if (fixed != 1) {
      cli_error(CMD, "--param %s: hold exactly one of --delta0, --l0, --pe fixed", rq->param_name);
      return -1;
    }
    if (rq->q == BALLOON_LAMBDA && rq->c.model.lambda_mode != BALLOON_LAMBDA_FIXED) {
      cli_error(CMD, "--param Lambda: give a numeric --Lambda (with Λ = λ_e, Λ is not free)");
      return -1;
    }
    if (rq->q == BALLOON_DN) {
      if (rq->c.method == BALLOON_SENS_QUADRATURE) {
        cli_error(CMD, "--param dn: --method quadrature is for drag-free models; continue d_n by shooting "
                  "(--method variational)");
        return -1;
      }
      if (rq->c.model.kind == BALLOON_KIND_PLANAR) {
        cli_error(CMD, "--param dn: the planar model has no drag");
        return -1;
      }
    }
    /* the model starts at --from */
    if (cli_common_param_range(CMD, rq->param_name, rq->from, rq->to, &rq->c) != 0) return -1;
  } else if (fixed) {
    cli_error(CMD, "--delta0/--l0/--pe hold a quantity fixed while a model parameter moves; "
              "with --param %s use --from", rq->param_name);
    return -1;
  }
  if (cli_common_finish(CMD, &rq->c) != 0) return -1;
  /* by default the path is the rows (o.path_rtol 0).  A loose path is
   * faster on every benchmark curve below rtol 1e-9, but it must still
   * follow the curve: at 1e-6 the drag curve's γ-continuation past
   * γ = 160, where the curve is flat, wanders and misses the fold at
   * γ = 163.27 (continuation.md), so the choice is the user's */
  const int loose = rq->o.path_rtol > rq->c.rtol;
  if (rq->o.path_rtol > 0.0 && rq->o.path_rtol < rq->c.rtol) {
    cli_error(CMD, "--path-rtol: the path cannot be followed more tightly than the rows are "
              "corrected (--rtol %g), got %g", rq->c.rtol, rq->o.path_rtol);
    return -1;
  }
  if (rq->o.segments && rq->kind == P_MODEL) {
    cli_error(CMD, "--segments: multiple shooting traces the p_e–Δ0 curve (--param delta0, l0 or pe), "
              "not --param %s", rq->param_name);
    return -1;
  }
  if (rq->o.segments && rq->c.method == BALLOON_SENS_QUADRATURE) {
    cli_error(CMD, "--segments: --method quadrature integrates nothing to cut into segments; give one or the other");
    return -1;
  }
  if (rq->o.segments && loose) {
    cli_error(CMD, "--segments: a loose path (--path-rtol) is single shooting's; give one or the other");
    return -1;
  }
  if (rq->o.stability && (rq->o.segments || loose)) {
    cli_error(CMD, "--stability: the spectrum is taken on the rows as traced; not with %s",
              rq->o.segments ? "--segments" : "--path-rtol");
    return -1;
  }
  if (rq->t.has_delta0) {
    rq->t.l0 = balloon_l0_of_delta0(&rq->c.model, rq->t.delta0);
    rq->t.has_l0 = 1;
  }
  return 0;
}

/* ---- the trace, by the library ---------------------------------------------- */

/* The request as the library's spec and options. */
static void to_library(const request *rq, const balloon_shot *guess, balloon_trace_spec *sp, balloon_trace_opts *o)
{
  memset(sp, 0, sizeof *sp);
  sp->axis = rq->kind == P_DELTA0 ? BALLOON_TRACE_DELTA0
             : rq->kind == P_L0   ? BALLOON_TRACE_L0
             : rq->kind == P_PE   ? BALLOON_TRACE_PE
                                  : BALLOON_TRACE_MODEL;
  sp->q = rq->kind == P_MODEL ? rq->q : BALLOON_NONE;
  sp->from = rq->from;
  sp->to = rq->to;
  sp->hold = rq->t.has_pe ? BALLOON_FIX_PE : BALLOON_FIX_L0;
  sp->held = rq->t.has_pe ? rq->t.pe : rq->t.l0;
  sp->start = guess ? BALLOON_START_SHOT : rq->has_start_pe ? BALLOON_START_PE : BALLOON_START_AT_FROM;
  if (guess) sp->shot = *guess;
  sp->start_pe = rq->start_pe;
  sp->has_delta0_guess = rq->t.has_delta0_guess;
  sp->delta0_guess = rq->t.delta0_guess;
  *o = rq->o;
}

/* progress on stderr, every tenth row (and the last, by the caller) */
static void progress(const balloon_trace *t, size_t i)
{
  const balloon_trace_row *w = balloon_trace_row_at(t, i);
  if (w) fprintf(stderr, "\rtrace: %6zu points, delta0 = %9.5f, pe = %10.5f", i + 1, w->delta0, w->pe);
}

static int on_row(void *ctx, const balloon_trace *t, size_t i)
{
  (void)ctx;
  if (i % 10 == 0) progress(t, i);
  return 0;
}

/* ---- output ------------------------------------------------------------------ */

static int write_csv(const char *path, const balloon_trace *t)
{
  atomic_file af;
  if (atomic_open_here(&af, path) != 0) return -1;
  balloon_record_branch_csv(t, af.fp);   /* a write error: the commit finds it, and its reason */
  return atomic_commit(&af) == 0 ? 0 : -1;
}

/* branch.csv, special.json and run.json: 0 or EXIT_IO with the message said. */
static int write_outputs(const balloon_trace *t, const request *rq)
{
  char path[4200];
  int rc = 0;
  snprintf(path, sizeof path, "%s/branch.csv", rq->out_dir);
  if (write_csv(path, t) != 0) rc = EXIT_IO;
  if (rc == 0) {
    json_t *sp = balloon_record_specials(t);
    snprintf(path, sizeof path, "%s/special.json", rq->out_dir);
    if (report_write_json(path, sp) != 0) rc = EXIT_IO;
    json_decref(sp);
  }
  if (rc == 0) {
    json_t *meta = balloon_record_trace_run(t);
    snprintf(path, sizeof path, "%s/run.json", rq->out_dir);
    if (report_write_json(path, meta) != 0) rc = EXIT_IO;
    json_decref(meta);
  }
  if (rc) cli_error(CMD, "--out: cannot write '%s': %s", path, atomic_last_reason());
  return rc;
}

/* How the first branch ended, said on stderr when it is not the target:
 * 0, EXIT_PARTIAL (--max-points) or EXIT_NOSOLVE (stuck). */
static int say_end(const balloon_trace *t, const request *rq)
{
  const double pe = balloon_trace_reached_pe(t), reached = balloon_trace_reached(t);
  switch (balloon_trace_end_of(t)) {
  case BALLOON_TRACE_END_TARGET: case BALLOON_TRACE_END_LEFT: case BALLOON_TRACE_END_NONE: return 0;
  case BALLOON_TRACE_END_MAX_POINTS:
    /* a partial curve: written, but not the whole of what was asked */
    cli_error(CMD, "incomplete: stopped after --max-points %ld at %s = %.6g, before %s = %.6g (run.json: "
              "complete false); raise --max-points or --h-max", rq->o.max_points, rq->param_name, reached,
              rq->param_name, rq->to);
    return EXIT_PARTIAL;
  case BALLOON_TRACE_END_RUNAWAY:
    /* a real end of the branch (its tension grows without bound), not a
     * failure: the curve up to there is written and is an answer */
    cli_error(CMD, "stopped: the branch runs off to unbounded tension (lambda_e > %g) at %s = %.6g "
              "(p_e = %.6g), before %s = %.6g", BALLOON_LAMBDA_RUNAWAY, rq->param_name, reached, pe,
              rq->param_name, rq->to);
    return 0;
  case BALLOON_TRACE_END_EDGE:
    /* like a runaway, a real end: the branch leaves the parameter's domain */
    cli_error(CMD, "stopped: the branch reaches the edge of %s's domain (%s = %g) at p_e = %.6g, "
              "before %s = %.6g", rq->param_name, rq->param_name, balloon_param_edge(rq->q), pe, rq->param_name,
              rq->to);
    return 0;
  case BALLOON_TRACE_END_STUCK: case BALLOON_TRACE_END_STOPPED:
    if (balloon_trace_rows(t) == 0) {
      cli_error(CMD, "no convergence: the starting balloon found at %s = %.6g is not a point the curve's "
                "corrector accepts (residual %.3e): branch.csv has no rows", rq->param_name, rq->from,
                balloon_trace_last_residual(t));
      return EXIT_NOSOLVE;
    }
    cli_error(CMD, "no convergence: the step fell below --h-min at %s = %.6g (p_e = %.6g), "
              "residual %.3e; written so far: %zu points", rq->param_name, reached, pe,
              balloon_trace_last_residual(t), balloon_trace_rows(t));
    return EXIT_NOSOLVE;
  }
  return 0;
}

/* What the trace found, on stdout: where it went and every special point. */
static void summary(const balloon_trace *t, const request *rq, double seconds)
{
  const size_t nsp = balloon_trace_specials(t);
  if (balloon_trace_rows(t) == 0) {
    printf("trace: 0 points, %s from %.6g (%s), nothing traced, %.2f s\n", rq->param_name, rq->from,
           balloon_trace_end_name(balloon_trace_end_of(t)), seconds);
    return;
  }
  printf("trace: %zu points, %s from %.6g to %.6g (%s), %zu special points, %.2f s; in %s/\n",
         balloon_trace_rows(t), rq->param_name, rq->from, balloon_trace_reached(t),
         balloon_trace_end_name(balloon_trace_end_of(t)), nsp, seconds, rq->out_dir);
  for (size_t i = 0; i < nsp; i++) {
    const balloon_trace_special *s = balloon_trace_special_at(t, i);
    printf("  %-12s in %-13s", balloon_special_type_name(s->type), s->parameter);
    if (rq->kind == P_L0) printf(" l0 = %-12.8g", s->l0);   /* the traced quantity first */
    else if (rq->kind == P_MODEL && isfinite(s->q)) printf(" %s = %-12.8g", rq->param_name, s->q);
    printf(" delta0 = %-12.8g pe = %-12.8g  (error %.2g)", s->delta0, s->pe, s->error);
    if (s->type == BALLOON_SPECIAL_STABILITY_CHANGE) {
      printf(": %s, %d -> %d growing", balloon_change_kind_name(s->kind), s->unstable_before, s->unstable_after);
      if (s->kind != BALLOON_CHANGE_REAL) printf(", frequency %.6g", s->frequency);
      if (s->mode) printf(", mode %d (%s)", s->mode, balloon_mode_kind_name(s->mode_kind));
      if (!s->located) printf(" (bracketed, not located)");
      const balloon_criticality *c = &s->criticality;   /* (nonsmooth: no l1) */
      if (s->kind == BALLOON_CHANGE_HOPF && s->criticality_status == BALLOON_OK)
        printf(c->kind == BALLOON_CRITICALITY_NONSMOOTH ? ", %s" : ", %s (l1 %.4g +- %.1g)",
               balloon_criticality_name(c->kind), c->lyapunov, c->error);
    }
    putchar('\n');
  }
  /* where the balloons are stable */
  const size_t ni = balloon_trace_stable_intervals(t, NULL, 0);
  if (!rq->o.stability) return;
  balloon_stable_interval *iv = ni ? calloc(ni, sizeof *iv) : NULL;
  if (ni && !iv) return;
  balloon_trace_stable_intervals(t, iv, ni);
  printf("stable: %s\n", ni ? "" : "nowhere on the first branch");
  for (size_t k = 0; k < ni; k++) {
    printf("  %s from %.8g to %.8g (delta0 %.8g to %.8g, pe %.8g to %.8g)", rq->param_name, iv[k].from, iv[k].to,
           iv[k].delta0_from, iv[k].delta0_to, iv[k].pe_from, iv[k].pe_to);
    if (!iv[k].from_change || !iv[k].to_change)
      printf(" [%s%s%s at a row]", iv[k].from_change ? "" : "start", !iv[k].from_change && !iv[k].to_change ? ", " : "",
             iv[k].to_change ? "" : "end");
    putchar('\n');
  }
  free(iv);
}

static int run(int argc, char **argv);

/* --scene FILE [--curve NAME]: the scene's options first, the user's after */
int cmd_trace(int argc, char **argv) { return scene_run(CMD, argc, argv, run, tables); }

static int run(int argc, char **argv)
{
  const double t0 = cli_now();
  request rq;
  int pr = parse(argc, argv, &rq);
  if (pr != 0) return pr > 0 ? 0 : EXIT_USAGE;
  /* the output can be written: found now, not after the curve */
  static const char *const outputs[] = {"branch.csv", "special.json", "run.json", NULL};
  if (cli_output_dir(CMD, "--out", rq.out_dir, outputs) != 0) return EXIT_IO;
  if (cli_hold_dir(CMD, "--out", rq.out_dir) != 0) return EXIT_IO;   /* one run at a time there */
  balloon_shot guess;
  if (rq.guess_path) {
    char err[512];
    if (balloon_record_read_guess(rq.guess_path, &guess, err, sizeof err) != 0) {
      cli_error(CMD, "--guess: %s", err);
      return EXIT_USAGE;
    }
  }
  balloon_trace_spec spec;
  balloon_trace_opts o;
  to_library(&rq, rq.guess_path ? &guess : NULL, &spec, &o);
  balloon_solver *s = cli_common_solver(CMD, &rq.c);
  if (!s) return EXIT_NOSOLVE;
  const balloon_trace_observer obs = {rq.progress ? on_row : NULL, NULL, NULL};
  int st;
  const char *why;
  balloon_trace *t = balloon_trace_create(s, &spec, &o, &obs, &st, &why);
  balloon_solver_free(s);
  if (!t) {
    if (st == BALLOON_EINVAL) cli_error(CMD, "%s: %s", why, balloon_strerror(st));
    else cli_error(CMD, "out of memory for the trace");
    return st == BALLOON_EINVAL ? EXIT_USAGE : EXIT_NOSOLVE;
  }
  int rc = balloon_trace_start_run(t);
  if (rc != BALLOON_OK) {
    cli_error(CMD, "no starting balloon: %s", balloon_strerror(rc));
    balloon_trace_free(t);
    return EXIT_NOSOLVE;
  }
  while ((rc = balloon_trace_iterate(t)) == CONT_CONTINUE) {
  }
  if (rq.progress) {
    progress(t, balloon_trace_rows(t) - 1);
    fputc('\n', stderr);
  }
  const balloon_trace_cost c = balloon_trace_cost_of(t);
  if (c.lost_path_rtol > 0.0)
    cli_error(CMD, "note: a row could not be corrected from the path at --path-rtol %g (it strayed from "
              "the curve); traced again at --rtol %g throughout", c.lost_path_rtol, rq.c.rtol);
  const size_t unresolved = balloon_trace_unresolved_rows(t);
  if (unresolved > 0)
    cli_error(CMD, "note: %zu of the %zu rows have modes not resolved at --stability-points-cap %d (errors above "
              "%g (1 + |sigma|)): not called stable, and a change among them is bracketed at best (branch.csv: "
              "unresolved); raise --stability-points-cap", unresolved, balloon_trace_rows(t),
              rq.o.stability_max_points, rq.o.stability_tol);
  for (size_t i = 0; i < balloon_trace_dropped(t); i++) {
    const balloon_trace_special *d = balloon_trace_dropped_at(t, i);
    cli_error(CMD, "note: the %s in %s at p_e = %.6g has no profile; left out of special.json",
              balloon_special_type_name(d->type), d->parameter, d->pe);
  }
  int exit_code;
  if (rc == BALLOON_ENOMEM) {
    cli_error(CMD, "out of memory while tracing");
    exit_code = EXIT_NOSOLVE;
  } else if (rc != BALLOON_OK) {
    double residual;
    const size_t i = balloon_trace_failed_row(t, &residual);
    cli_error(CMD, "no convergence: row %zu could not be corrected at --rtol %g (residual %.3e)", i, rq.c.rtol,
              residual);
    exit_code = EXIT_NOSOLVE;
  } else {
    exit_code = write_outputs(t, &rq);
    if (exit_code == 0) exit_code = say_end(t, &rq);
    if (exit_code != EXIT_IO) summary(t, &rq, cli_now() - t0);
  }
  balloon_trace_free(t);
  return exit_code;
}
