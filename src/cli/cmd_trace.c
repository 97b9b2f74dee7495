/* cmd_trace.c — `balloon trace`: a whole solution curve by pseudo-arclength,
 * every fold (in Δ0, p_e and the continued parameter) and branch point
 * located, written to DIR/branch.csv and DIR/special.json. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

#include "atomic.h"
#include "balloon/curve.h"
#include "balloon/curve_stability.h"
#include "balloon/status.h"
#include "commands.h"
#include "common.h"
#include "cont/branch.h"
#include "options.h"
#include "report.h"
#include "scene.h"

static const char *const CMD = "trace";

static void usage(FILE *fp)
{
  fputs("usage: balloon trace [MODEL] --param NAME --from X --to Y [--out DIR] [OPTIONS]\n"
        "\n", fp);
  fputs(cli_common_usage, fp);
  fputs(scene_usage, fp);
  fputs("what to trace:\n"
        "  --param NAME      delta0 | l0 | pe, or a model parameter gamma | h | dn | b |\n"
        "                    Lambda | eyelet-radius (then hold --delta0, --l0 or --pe fixed)\n"
        "  --from X --to Y   start where NAME = X; stop where it reaches Y, however often\n"
        "                    it turns back on the way\n"
        "  --delta0 X | --l0 X | --pe X   with a model parameter: the quantity held fixed\n"
        "  --delta0-guess Y  starting at a tension: the balloon with Δ0 nearest Y\n"
        "  --guess FILE      start from a previous solve's JSON\n"
        "  --start-pe P      start from the balloon with p_e = P (nearest --delta0-guess),\n"
        "                    stepped to --from along its branch\n"
        "  --switch          also trace the branches leaving every branch point\n"
        "  --segments M      trace by multiple shooting over M segments (2..256; with\n"
        "                    --param delta0, l0 or pe) [single shooting]\n"
        "accuracy of the path:\n"
        "  --path-rtol X     follow the curve at this looser integrator tolerance and\n"
        "                    correct every row, fold and branch point at --rtol\n"
        "                    [--rtol: the path is the rows]; 1e-5 to 1e-6 is fastest\n"
        "                    for --rtol below 1e-9, where the path still follows the curve\n"
        "  --threads N       rows corrected by N threads in all (N − 1 while the path\n"
        "                    goes on); with --stability, N ≥ 2 computes each spectrum's\n"
        "                    two resolutions at once; the rows are the same for any N\n"
        "                    [the cores, ≤ 8]\n"
        "stability (docs/stability.md):\n"
        "  --stability       the leading spectrum of every row (branch.csv: stable,\n"
        "                    unstable_count, max_re, omega) and every change of stability\n"
        "                    located between rows (special.json: stability_change, kind\n"
        "                    real | hopf | krein); not with --path-rtol or --segments\n"
        "  --stability-modes K   leading modes per row, by |σ| [12]\n"
        "  --stability-points N  Chebyshev intervals to start from [32]\n"
        "  --stability-tol X     raise them (× 1.5) until each mode's error is below\n"
        "                    X (1 + |σ|); 0: keep them [1e-6]\n"
        "  --stability-max-points N   but not past N [108]; a row still above X has its\n"
        "                    modes counted unresolved (stable 0)\n"
        "steps and output:\n"
        "  --max-points N    point budget per branch [2000]\n"
        "  --h0 X --h-min X --h-max X   arclength steps [0.05, 1e-7, 1]\n"
        "  --out DIR         write DIR/branch.csv and DIR/special.json [trace]\n"
        "  --progress        progress on stderr (default: when stderr is a terminal)\n", fp);
}

enum {
  O_PARAM = 256, O_FROM, O_TO, O_DELTA0, O_L0, O_PE, O_DELTA0_GUESS, O_GUESS, O_SWITCH,
  O_MAX_POINTS, O_H0, O_HMIN, O_HMAX, O_OUT, O_PROGRESS, O_START_PE, O_PATH_RTOL, O_THREADS, O_SEGMENTS,
  O_STABILITY, O_STABILITY_MODES, O_STABILITY_POINTS, O_STABILITY_TOL, O_STABILITY_MAX_POINTS, O_HELP
};

static const struct option long_opts[] = {
  CLI_COMMON_OPTIONS,
  {"param", required_argument, NULL, O_PARAM},
  {"from", required_argument, NULL, O_FROM},
  {"to", required_argument, NULL, O_TO},
  {"delta0", required_argument, NULL, O_DELTA0},
  {"l0", required_argument, NULL, O_L0},
  {"pe", required_argument, NULL, O_PE},
  {"delta0-guess", required_argument, NULL, O_DELTA0_GUESS},
  {"guess", required_argument, NULL, O_GUESS},
  {"switch", no_argument, NULL, O_SWITCH},
  {"max-points", required_argument, NULL, O_MAX_POINTS},
  {"h0", required_argument, NULL, O_H0},
  {"h-min", required_argument, NULL, O_HMIN},
  {"h-max", required_argument, NULL, O_HMAX},
  {"out", required_argument, NULL, O_OUT},
  {"progress", no_argument, NULL, O_PROGRESS},
  {"start-pe", required_argument, NULL, O_START_PE},
  {"path-rtol", required_argument, NULL, O_PATH_RTOL},
  {"threads", required_argument, NULL, O_THREADS},
  {"segments", required_argument, NULL, O_SEGMENTS},
  {"stability", no_argument, NULL, O_STABILITY},
  {"stability-modes", required_argument, NULL, O_STABILITY_MODES},
  {"stability-points", required_argument, NULL, O_STABILITY_POINTS},
  {"stability-tol", required_argument, NULL, O_STABILITY_TOL},
  {"stability-max-points", required_argument, NULL, O_STABILITY_MAX_POINTS},
  {"help", no_argument, NULL, O_HELP},
  {"scene", required_argument, NULL, 1},
  {"curve", required_argument, NULL, 1},
  {NULL, 0, NULL, 0},
};

typedef enum { P_DELTA0, P_L0, P_PE, P_MODEL } param_kind;

typedef struct {
  cli_common c;
  param_kind kind;
  balloon_param q;
  const char *param_name;
  double from, to;
  int has_from, has_to;
  cli_target t;             /* --delta0, --l0, --pe, --delta0-guess */
  int has_start_pe;
  double start_pe;
  const char *guess_path, *out_dir;
  int switch_branches, progress;
  long max_points;
  double h0, h_min, h_max;
  double path_rtol;         /* the path's tolerance (0: the default) */
  double lost_path_rtol;    /* a first path's, given up (0: none) */
  long threads;
  long segments;            /* multiple shooting over this many (0: single shooting) */
  int stability;            /* --stability */
  long stability_modes, stability_points;
  double stability_tol;
  long stability_max_points;
} request;

static int parse(int argc, char **argv, request *rq)
{
  memset(rq, 0, sizeof *rq);
  cli_common_init(&rq->c);
  rq->max_points = 2000;
  rq->h0 = 0.05;
  rq->h_min = 1e-7;
  rq->h_max = 1.0;
  rq->out_dir = "trace";
  rq->stability_modes = 12;
  rq->stability_points = 32;
  rq->stability_tol = 1e-6;
  rq->stability_max_points = 108;
  /* every core the machine has online, up to 8: batch's curves never
   * refine rows (scenes have no path-rtol), so this cannot oversubscribe
   * them */
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  rq->threads = cores < 1 ? 1 : cores > 8 ? 8 : cores;
  rq->progress = isatty(2);
  opterr = 0;
  optind = 1;
  int c, idx;
  while ((c = getopt_long(argc, argv, ":h", long_opts, &idx)) != -1) {
    switch (c) {
    case CLI_COMMON:
      if (cli_common_option(CMD, long_opts[idx].name, optarg, &rq->c) < 0) return -1;
      break;
    case O_PARAM:
      rq->param_name = optarg;
      if (strcmp(optarg, "delta0") == 0) rq->kind = P_DELTA0;
      else if (strcmp(optarg, "l0") == 0) rq->kind = P_L0;
      else if (strcmp(optarg, "pe") == 0) rq->kind = P_PE;
      else {
        int q = balloon_param_of(optarg);
        if (q < 0) {
          cli_bad_choice(CMD, "--param", optarg, (const char *const[]){"delta0", "l0", "pe", "gamma", "h", "dn", "b",
                                                                      "Lambda", "eyelet-radius", NULL});
          return -1;
        }
        rq->kind = P_MODEL;
        rq->q = (balloon_param)q;
      }
      break;
    case O_FROM:
      if (!cli_number(CMD, "--from", optarg, &rq->from)) return -1;
      rq->has_from = 1;
      break;
    case O_TO:
      if (!cli_number(CMD, "--to", optarg, &rq->to)) return -1;
      rq->has_to = 1;
      break;
    case O_DELTA0: case O_L0: case O_PE: case O_DELTA0_GUESS:
      if (cli_target_option(CMD, long_opts[idx].name, optarg, &rq->t) < 0) return -1;
      break;
    case O_GUESS: rq->guess_path = optarg; break;
    case O_START_PE:
      if (!cli_positive(CMD, "--start-pe", optarg, &rq->start_pe)) return -1;
      rq->has_start_pe = 1;
      break;
    case O_SWITCH: rq->switch_branches = 1; break;
    case O_PROGRESS: rq->progress = 1; break;
    case O_OUT: rq->out_dir = optarg; break;
    case O_MAX_POINTS:
      if (!cli_int(CMD, "--max-points", optarg, 2, 10000000, &rq->max_points)) return -1;
      break;
    case O_H0: if (!cli_positive(CMD, "--h0", optarg, &rq->h0)) return -1; break;
    case O_HMIN: if (!cli_positive(CMD, "--h-min", optarg, &rq->h_min)) return -1; break;
    case O_HMAX: if (!cli_positive(CMD, "--h-max", optarg, &rq->h_max)) return -1; break;
    case O_PATH_RTOL:
      if (!cli_number(CMD, "--path-rtol", optarg, &rq->path_rtol)) return -1;
      if (!(rq->path_rtol >= 1e-14 && rq->path_rtol <= 1e-2)) {
        cli_error(CMD, "--path-rtol: must lie in [1e-14, 1e-2], got '%s'", optarg);
        return -1;
      }
      break;
    case O_THREADS:
      if (!cli_int(CMD, "--threads", optarg, 1, 64, &rq->threads)) return -1;
      break;
    case O_SEGMENTS:
      if (!cli_int(CMD, "--segments", optarg, 2, 256, &rq->segments)) return -1;
      break;
    case O_STABILITY: rq->stability = 1; break;
    case O_STABILITY_MODES:
      if (!cli_int(CMD, "--stability-modes", optarg, 2, 400, &rq->stability_modes)) return -1;
      break;
    case O_STABILITY_POINTS:
      if (!cli_int(CMD, "--stability-points", optarg, 8, 400, &rq->stability_points)) return -1;
      break;
    case O_STABILITY_MAX_POINTS:
      if (!cli_int(CMD, "--stability-max-points", optarg, 8, 400, &rq->stability_max_points)) return -1;
      break;
    case O_STABILITY_TOL:
      if (!cli_number(CMD, "--stability-tol", optarg, &rq->stability_tol)) return -1;
      if (!(rq->stability_tol >= 0.0 && rq->stability_tol <= 1e-2)) {
        cli_error(CMD, "--stability-tol: must lie in [0, 1e-2], got '%s'", optarg);
        return -1;
      }
      break;
    case O_HELP: case 'h':
      usage(stdout);
      return 1;
    default:
      cli_bad_option(CMD, c, argv, long_opts);
      return -1;
    }
  }
  if (cli_no_operands(CMD, argc, argv) != 0) return -1;
  if (!rq->param_name) { cli_error(CMD, "--param is required"); return -1; }
  if (!rq->has_from || !rq->has_to) { cli_error(CMD, "--from and --to are required"); return -1; }
  if (rq->from == rq->to) { cli_error(CMD, "--from and --to must differ"); return -1; }
  if (rq->h_min > rq->h0 || rq->h0 > rq->h_max) {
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
      rq->c.model.kind = BALLOON_KIND_DRAG;   /* the 6-state model all along, even at d_n = 0 */
    }
    /* the model starts at --from */
    if (cli_common_param_range(CMD, rq->param_name, rq->from, rq->to, &rq->c) != 0) return -1;
  } else if (fixed) {
    cli_error(CMD, "--delta0/--l0/--pe hold a quantity fixed while a model parameter moves; "
              "with --param %s use --from", rq->param_name);
    return -1;
  }
  if (cli_common_finish(CMD, &rq->c) != 0) return -1;
  /* by default the path is the rows.  A loose path is faster on every
   * benchmark curve below rtol 1e-9, but it must still follow the curve:
   * at 1e-6 the drag curve's γ-continuation past γ = 160, where the curve
   * is flat, wanders and misses the fold at γ = 163.27 (continuation.md),
   * so the choice is the user's */
  if (rq->path_rtol == 0.0) rq->path_rtol = rq->c.rtol;
  if (rq->path_rtol < rq->c.rtol) {
    cli_error(CMD, "--path-rtol: the path cannot be followed more tightly than the rows are "
              "corrected (--rtol %g), got %g", rq->c.rtol, rq->path_rtol);
    return -1;
  }
  if (rq->segments && rq->kind == P_MODEL) {
    cli_error(CMD, "--segments: multiple shooting traces the p_e–Δ0 curve (--param delta0, l0 or pe), "
              "not --param %s", rq->param_name);
    return -1;
  }
  if (rq->segments && rq->c.method == BALLOON_SENS_QUADRATURE) {
    cli_error(CMD, "--segments: --method quadrature integrates nothing to cut into segments; give one or the other");
    return -1;
  }
  if (rq->segments && rq->path_rtol > rq->c.rtol) {
    cli_error(CMD, "--segments: a loose path (--path-rtol) is single shooting's; give one or the other");
    return -1;
  }
  if (rq->stability && (rq->segments || rq->path_rtol > rq->c.rtol)) {
    cli_error(CMD, "--stability: the spectrum is taken on the rows as traced; not with %s",
              rq->segments ? "--segments" : "--path-rtol");
    return -1;
  }
  if (rq->t.has_delta0) {
    rq->t.l0 = balloon_l0_of_delta0(&rq->c.model, rq->t.delta0);
    rq->t.has_l0 = 1;
  }
  return 0;
}

/* ---- the starting balloon ------------------------------------------------- */

static int start_balloon(const request *rq, balloon_solver *s, balloon_solution *sol)
{
  const balloon_model *m = balloon_solver_model(s);
  memset(sol, 0, sizeof *sol);
  int st;
  double l0_from = rq->kind == P_DELTA0 ? balloon_l0_of_delta0(m, rq->from) : rq->from;
  if (rq->guess_path || rq->has_start_pe) {
    if (rq->guess_path) {
      char err[512];
      if (report_read_guess(rq->guess_path, &sol->shot, err, sizeof err) != 0) {
        cli_error(CMD, "--guess: %s", err);
        return -2;
      }
    } else {
      st = balloon_solve_pe_nearest(s, rq->start_pe, rq->t.has_delta0_guess, rq->t.delta0_guess, sol);
      if (st != BALLOON_OK) return st;
    }
    balloon_fix fix = (rq->kind == P_PE || (rq->kind == P_MODEL && rq->t.has_pe)) ? BALLOON_FIX_PE : BALLOON_FIX_L0;
    st = balloon_solver_newton(s, fix, sol);
    double target = rq->kind == P_PE ? rq->from : rq->kind == P_MODEL ? (rq->t.has_pe ? rq->t.pe : rq->t.l0) : l0_from;
    if (st == BALLOON_OK) st = balloon_solver_step(s, fix, target, sol);
    return st;
  }
  if (rq->kind == P_DELTA0 || rq->kind == P_L0) return balloon_solve_l0(s, l0_from, sol);
  if (rq->kind == P_MODEL && rq->t.has_l0) return balloon_solve_l0(s, rq->t.l0, sol);
  double pe = rq->kind == P_PE ? rq->from : rq->t.pe;
  return balloon_solve_pe_nearest(s, pe, rq->t.has_delta0_guess, rq->t.delta0_guess, sol);
}

/* ---- rows and special points ---------------------------------------------- */

typedef struct {
  int branch;
  double u[BALLOON_CURVE_MAX_N];
  balloon_profile prof;
  int iterations;
  long job;                 /* its refinement at --rtol, or −1: already there */
  double pe_correction;     /* |the refinement's last correction of p_e| */
  balloon_row_stability stab;   /* with --stability */
} row;

typedef struct {
  row *rows;
  size_t n, cap;
  json_t *special;
} trace_log;

/* A row at pt, on the curve c it was computed on.  A row the driver gave
 * the pool (job ≥ 0) takes its profile from the refinement; any other
 * takes it on c now. */
static int add_row(trace_log *log, balloon_curve *c, const cont_point *pt, int branch, long job)
{
  if (log->n == log->cap) {
    size_t cap = log->cap ? 2 * log->cap : 256;
    row *r = realloc(log->rows, cap * sizeof *r);
    if (!r) return BALLOON_ENOMEM;
    log->rows = r;
    log->cap = cap;
  }
  row *r = &log->rows[log->n];
  r->branch = branch;
  /* the curve's own unknowns (multiple shooting's interior states are not kept) */
  memcpy(r->u, pt->u, sizeof(double) * (size_t)balloon_curve_layout_of(c).n);
  r->iterations = pt->iterations;
  r->pe_correction = 0.0;
  r->job = job;
  memset(&r->stab, 0, sizeof r->stab);
  if (job < 0) {
    int st = balloon_curve_profile(c, pt->u, &r->prof);
    if (st != BALLOON_OK) return st;
  }
  log->n++;
  return BALLOON_OK;
}

static json_t *add_special(trace_log *log, balloon_curve *c, const request *rq, const char *type,
                           const char *parameter, const cont_located *loc, int component, int branch)
{
  const balloon_curve_layout at = balloon_curve_layout_of(c);
  balloon_shot shot;
  balloon_curve_unpack(c, loc->at.u, &shot);
  balloon_profile pr;
  if (balloon_curve_profile(c, loc->at.u, &pr) != BALLOON_OK) {
    /* no profile, no entry: a special point is reported with its balloon or not at all */
    cli_error(CMD, "note: the %s in %s at p_e = %.6g has no profile; left out of special.json", type, parameter,
              shot.pe);
    return NULL;
  }
  json_t *j = json_object();
  json_object_set_new(j, "type", json_string(type));
  json_object_set_new(j, "parameter", json_string(parameter));
  double h = balloon_curve_model(c)->h;
  json_object_set_new(j, "delta0", json_real((shot.l0 - h) / shot.l0));
  json_object_set_new(j, "pe", json_real(shot.pe));
  json_object_set_new(j, "lambda_e", json_real(pr.lambda_e));
  json_object_set_new(j, "l0", json_real(shot.l0));
  json_object_set_new(j, "alpha", json_real(shot.alpha));
  json_object_set_new(j, "beta", json_real(shot.beta));
  if (at.q >= 0) json_object_set_new(j, rq->param_name, json_real(loc->at.u[at.q]));
  /* error: the locator's spread in the located value plus the
   * integration's share (report_location_error) */
  double spread, value;
  if (component >= 0) {
    spread = fabs(loc->lo.u[component] - loc->hi.u[component]);
    value = loc->at.u[component];
    if (component == at.l0 && strcmp(parameter, "delta0") == 0) {
      spread *= h / (value * value);
      value = (value - h) / value;
    }
  } else {
    spread = 0.0;
    value = 0.0;
    for (int k = 0; k < at.n; k++) {   /* the balloon's own quantities */
      spread = fmax(spread, fabs(loc->lo.u[k] - loc->hi.u[k]));
      value = fmax(value, fabs(loc->at.u[k]));
    }
  }
  json_object_set_new(j, "value", json_real(value));
  /* (multiple shooting's segments are shot) */
  const int quadrature =
    !rq->segments && strcmp(balloon_sens_method_kind(rq->c.method, balloon_curve_model(c)), "quadrature") == 0;
  json_object_set_new(j, "error", json_real(report_location_error(spread, rq->c.rtol, value, quadrature)));
  /* the nearer of the last two rows */
  size_t nearest = log->n ? log->n - 1 : 0;
  if (log->n >= 2) {
    double d1 = 0.0, d2 = 0.0;
    for (int k = 0; k < at.n; k++) {
      d1 += pow(log->rows[log->n - 1].u[k] - loc->at.u[k], 2);
      d2 += pow(log->rows[log->n - 2].u[k] - loc->at.u[k], 2);
    }
    if (d2 < d1) nearest = log->n - 2;
  }
  json_object_set_new(j, "row", json_integer((json_int_t)nearest));
  json_object_set_new(j, "branch", json_integer(branch));
  json_object_set_new(j, "axis_crossings", json_integer(pr.axis_crossings));
  json_object_set_new(j, "evaluations", json_integer(loc->evaluations));
  json_array_append_new(log->special, j);
  return j;
}

/* ---- the branch driver's observer ------------------------------------------ */

/* How the trace's first branch ended (run.json's "end" names them). */
typedef enum { END_TARGET, END_POINTS, END_RUNAWAY, END_STUCK, END_LEFT, END_EDGE } trace_end;

/* The closed end of a continued parameter's domain, where a branch can
 * end (d_n, b, the eyelet radius ≥ 0; Λ ≥ 1); NAN where there is none. */
static double domain_edge(balloon_param q)
{
  switch (q) {
  case BALLOON_DN: case BALLOON_B: case BALLOON_EYELET_RADIUS: return 0.0;
  case BALLOON_LAMBDA: return 1.0;
  default: return NAN;
  }
}

enum { MAX_CHANGES = 8 };   /* stability changes located between two rows */

/* the driver's rows and special points, kept in the log */
typedef struct {
  const request *rq;
  balloon_curve *curve;     /* the path's curve (its layout and model) */
  trace_log *log;
  long points;              /* rows on the branch being traced */
  int row_failed;           /* a row could not be kept (no profile, no memory) */
  int runaway;              /* the branch ran off to unbounded tension */
  balloon_stability_watch *watch;   /* --stability, else NULL */
  balloon_stability_change changes[MAX_CHANGES];   /* between two rows */
  cont_branch *const *br;   /* the driver (its tracer locates stability changes) */
  int stability_failed;     /* rows whose spectrum failed */
  double stability_seconds;
} tracing;

static const char *component_name(const tracing *t, int k)
{
  const balloon_curve_layout at = balloon_curve_layout_of(t->curve);
  if (k == at.l0) return "delta0";
  if (k == at.pe) return "pe";
  return t->rq->param_name;
}

static void progress(const tracing *t, const cont_point *pt, int done)
{
  if (!t->rq->progress) return;
  if (!done && t->points % 10) return;
  const balloon_curve_layout at = balloon_curve_layout_of(t->curve);
  double h = balloon_curve_model(t->curve)->h;
  fprintf(stderr, "\rtrace: %6ld points, delta0 = %9.5f, pe = %10.5f", t->points,
          (pt->u[at.l0] - h) / pt->u[at.l0], pt->u[at.pe]);
  if (done) fputc('\n', stderr);
}

/* --stability: the row's spectrum, and a change since the last row located
 * (special.json: stability_change) */
static void row_stability(tracing *t, const cont_row *r)
{
  int nchanges = 0;
  const double t0 = cli_now();
  row *w = &t->log->rows[t->log->n - 1];
  const int st = balloon_stability_row(t->watch, cont_branch_tracer(*t->br), r->prev, r->pt, 1e-9, &w->stab,
                                       t->changes, MAX_CHANGES, &nchanges);
  t->stability_seconds += cli_now() - t0;
  if (st != BALLOON_OK) {
    w->stab = (balloon_row_stability){0, -1, 0, NAN, NAN};
    t->stability_failed++;
    return;
  }
  const balloon_curve_layout at = balloon_curve_layout_of(t->curve);
  for (int k = 0; k < nchanges; k++) {
    const balloon_stability_change *ch = &t->changes[k];
    json_t *j = add_special(t->log, t->curve, t->rq, "stability_change", "delta0", &ch->loc, at.l0, r->branch);
    if (!j) continue;
    json_object_set_new(j, "kind", json_string(balloon_change_kind_name(ch->kind)));
    json_object_set_new(j, "located", json_boolean(ch->located));
    json_object_set_new(j, "frequency", json_real(ch->im));
    json_object_set_new(j, "growth_rate", json_real(ch->re));
    json_object_set_new(j, "unstable_before", json_integer(ch->unstable_before));
    json_object_set_new(j, "unstable_after", json_integer(ch->unstable_after));
  }
}

/* A row: into the log (its profile on the curve it lies on: the problem's
 * params are the curve); past a branch's first row, the branch stops where
 * it runs off to unbounded tension (λ_e > 30). */
static int on_row(void *ctx, const cont_row *r)
{
  tracing *t = ctx;
  t->points = r->index + 1;
  if (add_row(t->log, r->on->params, r->pt, r->branch, r->job) != BALLOON_OK) {
    t->row_failed = 1;
    return 1;
  }
  if (t->watch) row_stability(t, r);
  if (r->index == 0) return 0;
  progress(t, r->pt, r->last);
  const balloon_curve_layout at = balloon_curve_layout_of(t->curve);
  if (!r->last && balloon_model_eyelet_stretch(balloon_curve_model(t->curve), r->pt->u[at.pe]) > BALLOON_LAMBDA_RUNAWAY) {
    t->runaway = 1;
    return 1;
  }
  return 0;
}

static int on_special(void *ctx, const cont_special *sp)
{
  tracing *t = ctx;
  if (sp->kind == CONT_SPECIAL_FOLD)
    add_special(t->log, sp->on->params, t->rq, "fold", component_name(t, sp->k), sp->loc, sp->k, sp->branch);
  else if (sp->kind == CONT_SPECIAL_BRANCH_POINT)
    add_special(t->log, sp->on->params, t->rq, "branch_point", t->rq->param_name, sp->loc, -1, sp->branch);
  return 0;
}

/* ---- output ------------------------------------------------------------------ */

static int write_csv(const char *path, const trace_log *log, balloon_curve *c, const request *rq)
{
  atomic_file af;
  if (atomic_open(&af, path) != 0) return -1;
  const balloon_curve_layout at = balloon_curve_layout_of(c);
  FILE *fp = af.fp;
  fprintf(fp, "branch,delta0,pe,lambda_e,l0,l1,alpha,beta,r_max,lambda_max,axis_crossings,newton_iterations,pe_error,"
          "lambda_min,delta1");
  if (at.q >= 0) fprintf(fp, ",%s", rq->param_name);
  if (rq->stability) fprintf(fp, ",stable,unstable_count,max_re,omega");
  fputc('\n', fp);
  for (size_t i = 0; i < log->n; i++) {
    const row *r = &log->rows[i];
    double l0 = r->u[at.l0], h = at.q >= 0 && rq->q == BALLOON_H ? r->u[at.q] : rq->c.model.h;
    fprintf(fp, "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d", r->branch,
            (l0 - h) / l0, r->u[at.pe], r->prof.lambda_e, l0, r->prof.l1, r->u[at.alpha],
            at.beta >= 0 ? r->u[at.beta] : 0.0, r->prof.r_max, r->prof.lambda_max,
            r->prof.axis_crossings, r->iterations);
    /* a bound on p_e's error, 100 rtol |p_e|: rows re-converged at rtol
     * 1e-12 missed by 2–41 rtol on the planar branch (most on the climb
     * to the asymptote), at most 11 rtol on the drag curve (accuracy.md);
     * solve measures its own, a trace would pay a shot or two per row;
     * a row refined at --rtol (--path-rtol) adds its last correction */
    fprintf(fp, ",%.17g,%.17g,%.17g", 100.0 * rq->c.rtol * fabs(r->u[at.pe]) + r->pe_correction,
            r->prof.lambda_min, r->prof.delta1);
    if (at.q >= 0) fprintf(fp, ",%.17g", r->u[at.q]);
    if (rq->stability) {
      /* a row whose spectrum failed: unstable_count −1, no numbers */
      if (r->stab.unstable < 0) fprintf(fp, ",,-1,,");
      else fprintf(fp, ",%d,%d,%.17g,%.17g", r->stab.stable, r->stab.unstable, r->stab.max_re, r->stab.omega);
    }
    fputc('\n', fp);
  }
  return atomic_commit(&af) == 0 ? 0 : -1;
}

/* What the trace found, on stdout: where it went and every special point. */
static void summary(const request *rq, const trace_log *log, const char *end, double reached, double seconds)
{
  size_t nsp = json_array_size(log->special);
  printf("trace: %zu points, %s from %.6g to %.6g (%s), %zu special points, %.2f s; in %s/\n", log->n,
         rq->param_name, rq->from, reached, end, nsp, seconds, rq->out_dir);
  size_t i;
  json_t *o;
  json_array_foreach(log->special, i, o) {
    printf("  %-12s in %-13s delta0 = %-12.8g pe = %-12.8g", json_string_value(json_object_get(o, "type")),
           json_string_value(json_object_get(o, "parameter")), json_number_value(json_object_get(o, "delta0")),
           json_number_value(json_object_get(o, "pe")));
    json_t *q = json_object_get(o, rq->param_name);
    if (rq->kind == P_MODEL && json_is_number(q)) printf(" %s = %.8g", rq->param_name, json_number_value(q));
    printf("  (error %.2g)\n", json_number_value(json_object_get(o, "error")));
  }
}

static int run(int argc, char **argv);

/* --scene FILE [--curve NAME]: the scene's options first, the user's after */
int cmd_trace(int argc, char **argv) { return scene_run(CMD, argc, argv, run); }

static int trace_once(request rq, int *path_lost);

static int run(int argc, char **argv)
{
  request rq;
  int pr = parse(argc, argv, &rq);
  if (pr != 0) return pr > 0 ? 0 : EXIT_USAGE;
  /* the output can be written: found now, not after the curve */
  static const char *const outputs[] = {"branch.csv", "special.json", "run.json", NULL};
  if (cli_output_dir(CMD, "--out", rq.out_dir, outputs) != 0) return EXIT_IO;
  /* A loose path must still follow the curve; where it did not, some row
   * cannot be corrected onto the tight curve (on a flat stretch it can
   * wander past a fold), and the curve is traced again at --rtol
   * throughout, which is what the user gets, with a note */
  int path_lost = 0;
  int rc = trace_once(rq, rq.path_rtol > rq.c.rtol ? &path_lost : NULL);
  if (path_lost) {
    cli_error(CMD, "note: a row could not be corrected from the path at --path-rtol %g (it strayed from "
              "the curve); traced again at --rtol %g throughout", rq.path_rtol, rq.c.rtol);
    rq.lost_path_rtol = rq.path_rtol;
    rq.path_rtol = rq.c.rtol;
    rc = trace_once(rq, NULL);
  }
  return rc;
}

/* ---- one trace ----------------------------------------------------------------- */

/* Everything one trace holds: the path's solver (the start's too) and
 * curve, the fine side's at --rtol and the row pool (with --path-rtol),
 * the driver, and what they found. */
typedef struct {
  const request *rq;
  cli_common coarse;        /* the path's tolerances */
  int refine;               /* the path is looser than the rows */
  balloon_solver *s, *sf;
  balloon_curve *curve, *fine;
  cont_pool *pool;
  cont_branch *br;
  cont_branch_opts bo;
  balloon_curve_layout at;
  trace_log log;
  tracing t;
  trace_end end;
  double reached;           /* the first branch's last row's value of the traced parameter */
  double t0, t_start, t_path, t_rows;
  long ref_shots, ref_steps, ref_evals;
} trace_run;

static void tear_down(trace_run *r)
{
  json_decref(r->log.special);
  free(r->log.rows);
  if (r->t.watch)
    for (int k = 0; k < MAX_CHANGES; k++) balloon_stability_change_free(&r->t.changes[k]);
  balloon_stability_watch_free(r->t.watch);
  cont_branch_free(r->br);
  cont_pool_free(r->pool);
  balloon_curve_free(r->fine);
  balloon_solver_free(r->sf);
  balloon_curve_free(r->curve);
  balloon_solver_free(r->s);
}

/* The path's curve at --path-rtol; the fine side's at --rtol (none when
 * the path is the rows) and the pool that refines the rows; the driver
 * configured for the request.  0, or the exit status with the message
 * said. */
static int set_up(trace_run *r)
{
  const request *rq = r->rq;
  const balloon_fix fix = rq->t.has_pe ? BALLOON_FIX_PE : BALLOON_FIX_L0;
  const balloon_param q = rq->kind == P_MODEL ? rq->q : BALLOON_NONE;
  const double fixed_value = rq->t.has_pe ? rq->t.pe : rq->t.l0;
  r->curve = rq->segments ? balloon_curve_create_multiple(r->s, (int)rq->segments)
                          : balloon_curve_create(r->s, q, fix, fixed_value);
  r->sf = r->refine ? cli_common_solver(CMD, &rq->c) : NULL;
  r->fine = r->refine && r->sf ? balloon_curve_create(r->sf, q, fix, fixed_value) : NULL;
  /* rows are corrected by shots without sensitivities in the tension
   * clock (curve_pool.c).  At rtol/10 the planar branch's rows land within
   * 1.5e-12 of an independent reference at rtol 1e-13, where the
   * variational shots of a trace at --rtol throughout land within 7.8e-12
   * (accuracy.md) */
  cli_common rows = rq->c;
  rows.rtol = 0.1 * rq->c.rtol;
  rows.atol = 0.1 * rq->c.atol;
  balloon_solver *srows = r->refine ? cli_common_solver(CMD, &rows) : NULL;
  r->pool = srows ? balloon_curve_pool(srows, q, fix, fixed_value, (int)rq->threads) : NULL;
  balloon_solver_free(srows);
  if (!r->curve || (r->refine && (!r->fine || !r->pool))) {
    cli_error(CMD, "out of memory (or no thread) for %s", r->curve ? "correcting rows at --rtol" : "the curve");
    return EXIT_NOSOLVE;
  }
  const balloon_curve_layout at = r->at = balloon_curve_layout_of(r->curve);
  const balloon_model *m = balloon_curve_model(r->curve);
  /* the driver: the path at --path-rtol, folds, branch points and the
   * last row at --rtol, the other rows refined by the pool */
  cont_branch_opts *bo = &r->bo;
  *bo = cont_branch_defaults();
  bo->tracer = balloon_curve_tracer_opts(r->curve, r->coarse.rtol);
  bo->tracer.h0 = rq->h0;
  bo->tracer.h_min = rq->h_min;
  bo->tracer.h_max = rq->h_max;
  bo->folds = bo->tracer.folds;
  bo->fine_tracer = bo->tracer;
  bo->fine_tracer.ftol = rq->c.rtol;
  bo->fine_tracer.accept = 100.0 * rq->c.rtol;
  bo->fine = r->fine ? balloon_curve_problem(r->fine) : NULL;
  bo->pool = r->pool;
  bo->param = rq->kind == P_PE ? at.pe : rq->kind == P_MODEL ? at.q : at.l0;
  bo->target = rq->kind == P_DELTA0 ? balloon_l0_of_delta0(m, rq->to) : rq->to;
  bo->from = rq->kind == P_DELTA0 ? balloon_l0_of_delta0(m, rq->from) : rq->from;
  bo->edge = at.q == bo->param ? domain_edge(rq->q) : NAN;
  bo->end_tol = 1e-6 * fmax(1.0, fabs(rq->to - rq->from));
  bo->max_points = rq->max_points;
  bo->switch_branches = rq->switch_branches;
  bo->switch_eps = rq->h0;
  r->t = (tracing){.rq = rq, .curve = r->curve, .log = &r->log, .br = &r->br};
  if (rq->stability) {
    balloon_stability_opts so = balloon_stability_defaults();
    so.points = (int)rq->stability_points;
    so.tol = rq->stability_tol;
    so.max_points = (int)rq->stability_max_points;
    so.threads = rq->threads >= 2 ? 2 : 1;   /* each row's two resolutions at once */
    r->t.watch = balloon_stability_watch_create(r->curve, &so, (int)rq->stability_modes);
    int ok = r->t.watch != NULL;
    for (int k = 0; k < MAX_CHANGES; k++) ok = balloon_stability_change_init(&r->t.changes[k], r->curve) == BALLOON_OK && ok;
    if (!ok) {
      for (int k = 0; k < MAX_CHANGES; k++) balloon_stability_change_free(&r->t.changes[k]);
      balloon_stability_watch_free(r->t.watch);
      r->t.watch = NULL;
      cli_error(CMD, "out of memory for --stability");
      return EXIT_NOSOLVE;
    }
  }
  const cont_observer obs = {on_row, on_special, &r->t};
  r->br = cont_branch_create(balloon_curve_problem(r->curve), bo, &obs);
  if (!r->br) {
    cli_error(CMD, "out of memory for the branch driver");
    return EXIT_NOSOLVE;
  }
  return 0;
}

/* Trace from the start: 0, or EXIT_NOSOLVE (out of memory). */
static int drive(trace_run *r, const balloon_solution *start)
{
  const int n = balloon_curve_problem(r->curve)->n, k = r->bo.param;
  double *u0 = calloc(2 * (size_t)n, sizeof(double)), *dir = u0 ? u0 + n : NULL;
  if (!u0) {
    cli_error(CMD, "out of memory");
    return EXIT_NOSOLVE;
  }
  const int packed = balloon_curve_pack(r->curve, &start->shot, u0);
  if (packed != BALLOON_OK) {
    cli_error(CMD, "no starting balloon for the segments: %s", balloon_strerror(packed));
    free(u0);
    return EXIT_NOSOLVE;
  }
  dir[k] = r->bo.target > u0[k] ? 1.0 : -1.0;
  r->t_start = cli_now();
  int rc = 0;
  if (cont_branch_start(r->br, u0, dir) == CONT_OK && cont_branch_run(r->br) == CONT_ENOMEM) {
    cli_error(CMD, "out of memory while tracing");
    rc = EXIT_NOSOLVE;
  }
  free(u0);
  switch (cont_branch_end(r->br)) {
  case CONT_END_TARGET: r->end = END_TARGET; break;
  case CONT_END_MAX_POINTS: r->end = END_POINTS; break;
  case CONT_END_STOPPED: r->end = r->t.runaway && !r->t.row_failed ? END_RUNAWAY : END_STUCK; break;
  case CONT_END_LEFT: r->end = END_LEFT; break;
  case CONT_END_EDGE: r->end = END_EDGE; break;
  case CONT_END_STUCK: case CONT_END_NONE: r->end = END_STUCK; break;
  }
  r->t_path = cli_now();
  return rc;
}

/* The rows at --rtol: wait for their refinement and take it.  0, or
 * EXIT_NOSOLVE when a row could not be corrected (the path strayed from
 * the curve: with path_lost, *path_lost is set and nothing said). */
static int take_rows(trace_run *r, int *path_lost)
{
  if (!r->pool) return 0;
  cont_pool_finish(r->pool);
  balloon_curve_pool_counts(r->pool, &r->ref_shots, &r->ref_steps);
  r->ref_evals = cont_pool_evaluations(r->pool);
  const int n = r->at.n;
  for (size_t i = 0; i < r->log.n; i++) {
    row *w = &r->log.rows[i];
    if (w->job < 0) continue;
    const cont_pool_result *res = cont_pool_result_of(r->pool, w->job);
    if (res->status != BALLOON_OK) {
      if (path_lost) *path_lost = 1;
      else cli_error(CMD, "no convergence: row %zu could not be corrected at --rtol %g (residual %.3e)", i,
                     r->rq->c.rtol, res->residual);
      return EXIT_NOSOLVE;
    }
    memcpy(w->u, res->u, sizeof(double) * (size_t)n);
    w->prof = *(const balloon_profile *)res->extra;
    w->pe_correction = fabs(res->correction[r->at.pe]);
  }
  return 0;
}

static const char *const end_names[] = {"target", "max-points", "runaway", "stuck", "left", "edge"};

/* run.json: how the trace ended, where the time and the shots went, the
 * tolerances and the model. */
static json_t *run_json(const trace_run *r)
{
  const request *rq = r->rq;
  const trace_end end = r->end;
  const int complete = end == END_TARGET || end == END_LEFT || end == END_RUNAWAY || end == END_EDGE;
  json_t *meta = json_object();
  json_object_set_new(meta, "program", json_string("balloon " BALLOON_VERSION));
  json_object_set_new(meta, "complete", json_boolean(complete));
  json_object_set_new(meta, "end", json_string(end_names[end]));
  json_object_set_new(meta, "reached", json_real(r->reached));
  json_object_set_new(meta, "param", json_string(rq->param_name));
  json_object_set_new(meta, "from", json_real(rq->from));
  json_object_set_new(meta, "to", json_real(rq->to));
  json_object_set_new(meta, "points", json_integer((json_int_t)r->log.n));
  json_object_set_new(meta, "evaluations", json_integer(cont_tracer_evals(cont_branch_tracer(r->br))));
  json_object_set_new(meta, "seconds", json_real(cli_now() - r->t0));
  /* where the time went: the starting solve, the path (folds and branches
   * included, and the folds alone), and the wait for the rows after it */
  json_t *tm = json_object();
  json_object_set_new(tm, "start", json_real(r->t_start - r->t0));
  json_object_set_new(tm, "path", json_real(r->t_path - r->t_start));
  json_object_set_new(tm, "folds", json_real(cont_branch_stats_of(r->br).fold_seconds));
  json_object_set_new(tm, "rows_after_path", json_real(r->t_rows - r->t_path));
  json_object_set_new(meta, "timing", tm);
  /* every solver's shots: the start's, the path's, the fine side's and the pool's */
  long shots = r->ref_shots, steps = r->ref_steps;
  balloon_solver *solvers[4] = {r->s, balloon_curve_solver(r->curve), r->sf, r->fine ? balloon_curve_solver(r->fine) : NULL};
  for (int k = 0; k < 4; k++) {
    if (!solvers[k]) continue;
    long a, b;
    balloon_shooter_counts(balloon_solver_shooter(solvers[k]), &a, &b);
    shots += a;
    steps += b;
  }
  json_object_set_new(meta, "shots", json_integer(shots));
  json_object_set_new(meta, "steps", json_integer(steps));
  json_object_set_new(meta, "rtol", json_real(rq->c.rtol));
  json_object_set_new(meta, "atol", json_real(rq->c.atol));
  json_object_set_new(meta, "path_rtol", json_real(r->coarse.rtol));
  if (rq->lost_path_rtol > 0.0) json_object_set_new(meta, "path_rtol_given_up", json_real(rq->lost_path_rtol));
  if (r->refine) {
    json_t *rf = json_object();
    json_object_set_new(rf, "threads", json_integer(rq->threads));
    json_object_set_new(rf, "rows", json_integer((json_int_t)r->log.n));
    json_object_set_new(rf, "evaluations", json_integer(r->ref_evals));
    json_object_set_new(rf, "shots", json_integer(r->ref_shots));
    json_object_set_new(meta, "refine", rf);
  }
  json_object_set_new(meta, "method",
                      json_string(rq->segments ? "shooting" : balloon_sens_method_kind(rq->c.method, &rq->c.model)));
  json_object_set_new(meta, "sensitivities", json_string(balloon_sens_method_name(rq->c.method)));
  json_object_set_new(meta, "clock", json_string(balloon_clock_name(rq->c.clock)));
  /* the continuation shoots once over the string, or over --segments */
  json_object_set_new(meta, "shooting", json_string(rq->segments ? "multiple" : "single"));
  json_object_set_new(meta, "segments", json_integer(rq->segments ? rq->segments : 1));
  if (rq->stability) {
    json_t *st = json_object();
    json_object_set_new(st, "modes", json_integer(rq->stability_modes));
    json_object_set_new(st, "points", json_integer(rq->stability_points));
    json_object_set_new(st, "rows_failed", json_integer(r->t.stability_failed));
    json_object_set_new(st, "count_noise", json_integer(balloon_stability_watch_noise(r->t.watch)));
    json_object_set_new(st, "seconds", json_real(r->t.stability_seconds));
    json_object_set_new(meta, "stability", st);
  }
  json_object_set_new(meta, "parameters", report_parameters(&rq->c.model));
  return meta;
}

/* branch.csv, special.json and run.json: 0 or EXIT_IO with the message said. */
static int write_outputs(trace_run *r)
{
  const request *rq = r->rq;
  char path[4200];
  int rc = 0;
  snprintf(path, sizeof path, "%s/branch.csv", rq->out_dir);
  if (write_csv(path, &r->log, r->curve, rq) != 0) rc = EXIT_IO;
  if (rc == 0) {
    snprintf(path, sizeof path, "%s/special.json", rq->out_dir);
    if (report_write_json(path, r->log.special) != 0) rc = EXIT_IO;
  }
  if (rc == 0) {
    json_t *meta = run_json(r);
    snprintf(path, sizeof path, "%s/run.json", rq->out_dir);
    if (report_write_json(path, meta) != 0) rc = EXIT_IO;
    json_decref(meta);
  }
  if (rc) cli_error(CMD, "--out: cannot write '%s'", path);
  return rc;
}

/* How the first branch ended, said on stderr when it is not the target:
 * 0, EXIT_PARTIAL (--max-points) or EXIT_NOSOLVE (stuck). */
static int say_end(const trace_run *r)
{
  const request *rq = r->rq;
  const cont_point *last = cont_branch_last(r->br);
  const double pe = last->u[r->at.pe];
  switch (r->end) {
  case END_TARGET: case END_LEFT: return 0;
  case END_POINTS:
    /* a partial curve: written, but not the whole of what was asked */
    cli_error(CMD, "incomplete: stopped after --max-points %ld at %s = %.6g, before %s = %.6g (run.json: "
              "complete false); raise --max-points or --h-max", rq->max_points, rq->param_name, r->reached,
              rq->param_name, rq->to);
    return EXIT_PARTIAL;
  case END_RUNAWAY:
    /* a real end of the branch (its tension grows without bound), not a
     * failure: the curve up to there is written and is an answer */
    cli_error(CMD, "stopped: the branch runs off to unbounded tension (lambda_e > %g) at %s = %.6g "
              "(p_e = %.6g), before %s = %.6g", BALLOON_LAMBDA_RUNAWAY, rq->param_name, r->reached, pe,
              rq->param_name, rq->to);
    return 0;
  case END_EDGE:
    /* like a runaway, a real end: the branch leaves the parameter's domain */
    cli_error(CMD, "stopped: the branch reaches the edge of %s's domain (%s = %g) at p_e = %.6g, "
              "before %s = %.6g", rq->param_name, rq->param_name, domain_edge(rq->q), pe, rq->param_name, rq->to);
    return 0;
  case END_STUCK:
    cli_error(CMD, "no convergence: the step fell below --h-min at %s = %.6g (p_e = %.6g), "
              "residual %.3e; written so far: %zu points", rq->param_name, r->reached, pe, last->residual,
              r->log.n);
    return EXIT_NOSOLVE;
  }
  return 0;
}

/* One trace of the request, written to its --out folder.  With path_lost,
 * a row that cannot be corrected writes nothing and sets *path_lost. */
static int trace_once(request rq, int *path_lost)
{
  /* the path at --path-rtol (atol in the same ratio to it), the rows,
   * folds and branch points at --rtol */
  trace_run r = {.rq = &rq, .coarse = rq.c, .refine = rq.path_rtol > rq.c.rtol, .t0 = cli_now()};
  r.coarse.rtol = rq.path_rtol;
  r.coarse.atol = rq.c.atol * (rq.path_rtol / rq.c.rtol);
  r.log.special = json_array();
  r.s = cli_common_solver(CMD, &r.coarse);
  if (!r.s) {
    tear_down(&r);
    return EXIT_NOSOLVE;
  }
  balloon_solution sol;
  int rc = start_balloon(&rq, r.s, &sol);
  if (rc != BALLOON_OK) {
    if (rc != -2) cli_error(CMD, "no starting balloon: %s", balloon_strerror(rc));
    tear_down(&r);
    return rc == -2 ? EXIT_USAGE : EXIT_NOSOLVE;
  }
  rc = set_up(&r);
  if (rc == 0) rc = drive(&r, &sol);
  if (rc == 0) rc = take_rows(&r, path_lost);
  if (rc == 0) {
    r.t_rows = cli_now();
    /* the first branch's last row (the tracer's own last point may lie
     * past the target, which the last row was corrected back onto) */
    const int k = r.bo.param;
    r.reached = cont_branch_last(r.br)->u[k];
    for (size_t i = r.log.n; i-- > 0;)
      if (r.log.rows[i].branch == 0) {
        r.reached = r.log.rows[i].u[k];
        break;
      }
    const double h = balloon_curve_model(r.curve)->h;
    if (rq.kind == P_DELTA0) r.reached = (r.reached - h) / r.reached;
    rc = write_outputs(&r);
    if (rc == 0) rc = say_end(&r);
    if (rc != EXIT_IO) summary(&rq, &r.log, end_names[r.end], r.reached, cli_now() - r.t0);
  }
  tear_down(&r);
  return rc;
}
