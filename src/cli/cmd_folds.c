/* cmd_folds.c — `balloon folds`: continue a fold of the p_e–Δ0 curve in a
 * second parameter (the minimum eyelet tension as γ, b, h or d_n varies).
 *
 * Natural continuation in the parameter q: at each new q the fold is
 * predicted by extrapolating the last two, put on the curve, and located
 * again on the curve at that q (tracer steps until the tangent's component
 * changes sign, then Brent; see continuation/locate.h).  It cannot pass a
 * point where the fold curve itself turns back in q (a cusp). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <jansson.h>

#include "atomic.h"
#include "balloon/curve.h"
#include "balloon/status.h"
#include "balloon/folds.h"
#include "commands.h"
#include "common.h"
#include "cont/branch.h"
#include "cont/foldcont.h"
#include "jobs.h"
#include "options.h"
#include "report.h"
#include "pictures.h"
#include "scene.h"

static const char *const CMD = "folds";

typedef struct {
  cli_common c;
  int fold;                 /* FOLD_PE, FOLD_DELTA0 or FOLD_HOPF */
  const char *param_name, *out_dir;
  balloon_param q;
  double from, to, start_delta0;
  int has_from, has_to, has_fold;
  long steps;
  double max_step;          /* --fold hopf's */
  int has_max_step, map;
  double seed_from, seed_to, seed;   /* --map's */
  int has_seed, samples, mode_index, has_mode;
  int has_start_pe, has_start_shot;
  double start_pe;
  cli_target t;             /* --delta0-guess */
  const char *guess_path;
  balloon_shot start_shot;  /* a fold of a trace (--from-special) */
} request;

/* --param NAME: a model parameter */
static int param_option(const char *cmd, const char *name, const char *value, void *request_)
{
  (void)name;
  request *rq = request_;
  const int q = balloon_param_of(value);
  if (q < 0) {
    cli_bad_choice(cmd, "--param", value, (const char *const[]){"gamma", "h", "dn", "b", "Lambda", "eyelet-radius", NULL});
    return -1;
  }
  rq->q = (balloon_param)q;
  rq->param_name = value;
  return 1;
}

static const char head[] = "usage: balloon folds [MODEL] (--fold pe|delta0 | --from-special F --index K | --map) --param NAME --from X --to Y [--out DIR]\n\n";
enum { FOLD_DELTA0, FOLD_PE, FOLD_HOPF, FOLD_KREIN };
static const char *const fold_kinds[] = {"pe", "delta0", "hopf", "krein", NULL};
static const int fold_values[] = {FOLD_PE, FOLD_DELTA0, FOLD_HOPF, FOLD_KREIN};

static const cli_opt folds_opts[] = {
  CLI_HEADING("what to continue:"),
  {CLI_OPT_CHOICE, "fold", offsetof(request, fold), offsetof(request, has_fold), 0, 0, fold_kinds, fold_values,
   NULL, "pe|delta0|hopf|krein", "the kind of fold: a minimum of p_e (where left and right\n"
   "solutions meet) or a turning point in Δ0; or a Hopf point or Krein\n"
   "collision of a trace --stability (with --from-special): its\n"
   "stability boundary"},
  CLI_CALL("param", param_option, "NAME", "gamma | h | dn | b | Lambda | eyelet-radius"),
  CLI_NUMBER("from", request, from, CLI_GIVEN(request, has_from), -HUGE_VAL, HUGE_VAL, "X",
             "the parameter's range from X (the model starts at X) ..."),
  CLI_NUMBER("to", request, to, CLI_GIVEN(request, has_to), -HUGE_VAL, HUGE_VAL, "Y", "... to Y"),
  CLI_DELTA0("start-delta0", request, start_delta0, CLI_NO_FLAG, "D",
             "trace from the straight string at Δ0 = D [-0.7] to the first\nsuch fold"),
  CLI_POSITIVE("start-pe", request, start_pe, CLI_GIVEN(request, has_start_pe), "P",
               "or start from the balloon with p_e = P (the one nearest\n"
               "--delta0-guess Y) and take the nearest such fold along its branch"),
  CLI_STRING("guess", request, guess_path, "FILE", "or start from a solve's JSON, likewise"),
  CLI_INT("mode-index", request, mode_index, CLI_GIVEN(request, has_mode), 0, 11, "K",
          "with --guess: the stability boundary of that balloon's mode K (stability's order)"),
  {CLI_OPT_IGNORE, "from-special", 0, CLI_NO_FLAG, 0, 0, NULL, NULL, NULL, "FILE",
   "with --index K: or continue fold K (from 0) of a trace's\n"
   "special.json; the model, --fold and --from default to that\n"
   "trace's (its run.json beside FILE); options given here override"},
  CLI_IGNORE("index"),   /* read before parsing, with --from-special (special_args) */
  CLI_LONG("steps", request, steps, CLI_NO_FLAG, 1, 1000000, "N", "parameter steps at most [400]"),
  CLI_FLAG("map", request, map, "or every fold and stability change of the curve at --seed\n"
           "(traced with --stability over --seed-from .. --seed-to): DIR/map.csv, map.png"),
  CLI_NUMBER("seed", request, seed, CLI_GIVEN(request, has_seed), -HUGE_VAL, HUGE_VAL, "Q",
             "--map: the seed curve at NAME = Q [--from], followed both ways"),
  CLI_DELTA0("seed-from", request, seed_from, CLI_NO_FLAG, "D", "--map: the seed curve from Δ0 = D [-0.8] ..."),
  CLI_DELTA0("seed-to", request, seed_to, CLI_NO_FLAG, "D", "... to D [0.45]"),
  CLI_INT("samples", request, samples, CLI_NO_FLAG, 0, 64, "K", "--map: its regions labelled from K sample curves [5]"),
  CLI_NUMBER("max-step", request, max_step, CLI_GIVEN(request, has_max_step), 1e-4, 1.0, "H", "--fold hopf|krein, --map: a step at most, in the plane of the\n"
             "parameter over its range and Δ0 over 0.25 [0.1]"),
  CLI_STRING("out", request, out_dir, "DIR", "write DIR/folds.csv (boundary.csv, map.csv) and DIR/run.json [folds]"),
  CLI_HEADING("\nexit: 0 the whole range; 2 bad input; 3 no starting fold, or the fold was lost\n"
              "      (the rows up to there are written); 4 the output cannot be written;\n"
              "      5 --steps ran out before --to (the rows up to there are written)"),
  CLI_END,
};

static const cli_opt guess_opts[] = {
  CLI_CALL("delta0-guess", cli_target_call, "Y", NULL),
  CLI_END,
};

static const cli_table tables[] = {
  {cli_common_opts, offsetof(request, c)},
  {folds_opts, 0},
  {guess_opts, offsetof(request, t)},
  {NULL, 0},
};

/* --from-special's fold, found before parsing (a Hopf point's frequency) */
static int have_special;
static balloon_shot special_shot;
static double special_omega;

static int parse(int argc, char **argv, request *rq)
{
  memset(rq, 0, sizeof *rq);
  cli_common_init(&rq->c);
  rq->start_delta0 = balloon_folds_spec_default(BALLOON_FOLD_IN_PE, BALLOON_GAMMA, 0.0, 1.0).start_delta0;
  rq->steps = balloon_folds_defaults().max_steps;
  rq->max_step = balloon_boundary_defaults().max_step;
  const balloon_map_spec ms = balloon_map_spec_default(BALLOON_GAMMA, 0.0, 1.0);
  rq->seed_from = ms.delta0_from;
  rq->seed_to = ms.delta0_to;
  rq->samples = balloon_map_defaults().samples;
  rq->out_dir = "folds";
  const int rc = cli_parse(CMD, argc, argv, tables, rq, head);
  if (rc != 0) return rc;
  if (rq->has_mode && (!rq->guess_path || rq->has_fold)) { cli_error(CMD, "--mode-index: with --guess FILE, not --fold"); return -1; }
  if (!(rq->has_fold || rq->map || rq->has_mode) || !rq->param_name) { cli_error(CMD, "--fold (or --map) and --param are required"); return -1; }
  if (rq->map && (rq->has_fold || have_special)) { cli_error(CMD, "--map: every fold of the seed, not --fold or --from-special"); return -1; }
  if (!rq->has_from || !rq->has_to || rq->from == rq->to) {
    cli_error(CMD, "--from and --to are required and must differ");
    return -1;
  }
  if (rq->q == BALLOON_LAMBDA && rq->c.model.lambda_mode != BALLOON_LAMBDA_FIXED) {
    cli_error(CMD, "--param Lambda: give a numeric --Lambda (with Λ = λ_e, Λ is not free)");
    return -1;
  }
  if (rq->has_start_pe + (rq->guess_path != NULL) + have_special > 1) {
    cli_error(CMD, "give only one of --start-pe, --guess and --from-special");
    return -1;
  }
  if (rq->t.has_delta0_guess && !rq->has_start_pe) {
    cli_error(CMD, "--delta0-guess picks among the balloons of --start-pe: it needs --start-pe");
    return -1;
  }
  const int change = rq->fold == FOLD_HOPF || rq->fold == FOLD_KREIN;
  if (rq->has_max_step && !change && !rq->map && !rq->has_mode) { cli_error(CMD, "--max-step: a stability boundary's, not a fold's"); return -1; }
  if (change && !have_special) {
    cli_error(CMD, "--fold %s: a stability change of a trace --stability, --from-special FILE --index K", fold_kinds[rq->fold]);
    return -1;
  }
  rq->has_start_shot = have_special;
  rq->start_shot = special_shot;
  if (rq->q == BALLOON_DN) rq->c.model.kind = BALLOON_KIND_DRAG;
  if (cli_common_param_range(CMD, rq->param_name, rq->from, rq->to, &rq->c) != 0) return -1;
  return cli_common_finish(CMD, &rq->c);
}

/* --from-special FILE --index K: the trace's model (its run.json beside
 * FILE), the fold's kind and --from as options put before the user's,
 * which override them; the fold's balloon kept as the start.  0 with *out
 * NULL when neither option is given; −1 with the message said. */
static int special_args(int argc, char **argv, int *out_argc, char ***out)
{
  *out = NULL;
  const char *file = NULL, *index = NULL, *param = NULL;
  int has_from = 0;
  for (int k = 1; k < argc; k++) {
    const int last = k + 1 == argc;
    if (strcmp(argv[k], "--from-special") == 0 || strcmp(argv[k], "--index") == 0 || strcmp(argv[k], "--param") == 0) {
      if (last) {
        cli_error(CMD, "%s: needs a value", argv[k]);
        return -1;
      }
      if (argv[k][2] == 'f') file = argv[k + 1];
      else if (argv[k][2] == 'i') index = argv[k + 1];
      else param = argv[k + 1];
      k++;
    } else if (strcmp(argv[k], "--from") == 0) {
      has_from = 1;
    }
  }
  if (!file && !index) return 0;
  if (!file || !index) {
    cli_error(CMD, file ? "--from-special needs --index K (which of its entries)" : "--index needs --from-special FILE");
    return -1;
  }
  long K;
  if (!cli_int(CMD, "--index", index, 0, 1000000, &K)) return -1;
  balloon_fold_start fs;
  char why[4400];
  int which;
  if (balloon_record_read_fold(file, K, &fs, &which, why, sizeof why) != 0) {
    if (which) cli_error(CMD, "--index %ld: %s", K, why);
    else cli_error(CMD, "--from-special: %s", why);
    return -1;
  }
  jobs_argv a = {0};
  int bad = jobs_argv_push(&a, strdup(argv[0]));
  const char *from = NULL;
  for (int j = 0; j < fs.n; j++) {
    bad |= jobs_argv_push(&a, cli_option_name(fs.name[j])) | jobs_argv_push(&a, strdup(fs.value[j]));
    if (param && strcmp(param, fs.name[j]) == 0) from = fs.value[j];
  }
  bad |= jobs_argv_push(&a, strdup("--fold")) | jobs_argv_push(&a, strdup(fs.fold));
  char *end = NULL;
  const double from_value = from ? strtod(from, &end) : NAN;
  if (!has_from && from && end != from && *end == '\0' && isfinite(from_value))   /* a number (Λ may be "eyelet") */
    bad |= jobs_argv_push(&a, strdup("--from")) | jobs_argv_push(&a, strdup(from));
  for (int k = 1; k < argc; k++) bad |= jobs_argv_push(&a, strdup(argv[k]));
  if (bad) {
    cli_error(CMD, "out of memory");
    jobs_argv_free(&a);
    return -1;
  }
  *out = a.v;
  *out_argc = a.n;
  have_special = 1;
  special_shot = fs.shot;
  special_omega = fs.omega;
  return 0;
}

static int run(int argc, char **argv);

int cmd_folds(int argc, char **argv)
{
  int n;
  char **v;
  have_special = 0;
  if (special_args(argc, argv, &n, &v) != 0) return EXIT_USAGE;
  if (!v) return run(argc, argv);
  const int rc = run(n, v);
  scene_free_args(n, v);
  return rc;
}

/* ---- the fold curve, by the library --------------------------------------------- */

/* DIR/NAME written by the record's writer (NAME.csv) or as JSON: 0, or EXIT_IO said */
static int write_out(const request *rq, const char *name, int (*csv)(const void *, const char *, FILE *),
                     const void *obj, json_t *json)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", rq->out_dir, name);
  atomic_file af;
  int rc = json ? report_write_json(path, json) : atomic_open_here(&af, path);
  if (!json && rc == 0) {
    csv(obj, rq->param_name, af.fp);
    rc = atomic_commit(&af);
  }
  if (rc != 0) cli_error(CMD, "--out: cannot write '%s': %s", path, json || rc != ATOMIC_ELINK ? atomic_last_reason()
                                                                                          : atomic_strerror(rc));
  return rc ? EXIT_IO : 0;
}

static int folds_csv(const void *f, const char *param, FILE *fp) { return balloon_record_folds_csv(f, param, fp); }
static int boundary_csv(const void *b, const char *param, FILE *fp) { return balloon_record_boundary_csv(b, param, fp); }
static int map_all(const void *m, const char *param, FILE *fp) { return balloon_record_map_csv(m, param, -1, fp); }
static int map_folds(const void *m, const char *param, FILE *fp) { return balloon_record_map_csv(m, param, 0, fp); }
static int map_hopf(const void *m, const char *param, FILE *fp) { return balloon_record_map_csv(m, param, 1, fp); }
static int map_labels(const void *m, const char *param, FILE *fp) { return balloon_record_map_labels_csv(m, param, fp); }
static int map_regions(const void *m, const char *param, FILE *fp) { return balloon_record_map_regions_csv(m, param, fp); }

/* --map: every fold and Hopf point of the seed curve followed, by the library: the exit status */
static int run_map(const request *rq)
{
  const balloon_map_spec spec = {rq->q, rq->from, rq->to, rq->has_seed ? rq->seed : rq->from, rq->seed_from, rq->seed_to};
  balloon_map_opts o = balloon_map_defaults();   /* (threads: the cores; samples: the library's) */
  o.max_steps = rq->steps, o.max_step = rq->max_step, o.samples = rq->samples;
  balloon_solver *s = cli_common_solver(CMD, &rq->c);
  int st = s ? BALLOON_OK : BALLOON_ENOMEM;
  const char *why = "out of memory";
  balloon_map *m = s ? balloon_map_create(s, &spec, &o, &st, &why) : NULL;
  balloon_solver_free(s);
  if (m && (st = balloon_map_run(m)) != BALLOON_OK) why = balloon_strerror(st);
  int rc = !m && st == BALLOON_EINVAL ? EXIT_USAGE : st != BALLOON_OK ? EXIT_NOSOLVE : 0;
  if (rc) cli_error(CMD, "%s%s", m ? "the seed curve: " : "", why);
  json_t *meta = rc ? NULL : balloon_record_map_run(m, rq->param_name, rq->c.rtol), *seed = NULL;
  if (!rc && (write_out(rq, "map.csv", map_all, m, NULL) || write_out(rq, "map-folds.csv", map_folds, m, NULL) ||
              write_out(rq, "map-hopf.csv", map_hopf, m, NULL) || write_out(rq, "map-labels.csv", map_labels, m, NULL) ||
              write_out(rq, "map-regions.csv", map_regions, m, NULL) ||
              write_out(rq, "special.json", NULL, NULL, seed = balloon_record_specials(balloon_map_seed(m))) ||
              write_out(rq, "run.json", NULL, NULL, meta)))
    rc = EXIT_IO;
  json_decref(meta);
  json_decref(seed);
  if (!rc && pictures_map(rq->out_dir, rq->param_name) != 0) cli_error(CMD, "warning: the map's picture could not be drawn");
  for (size_t k = 0; !rc && k < balloon_map_curves(m); k++) {
    const balloon_map_curve *c = balloon_map_curve_at(m, k);
    if (!k) printf("folds: a map of %zu curves in %s from %g to %g, %.1f s; in %s/\n", balloon_map_curves(m),
                   rq->param_name, rq->from, rq->to, balloon_map_seconds(m), rq->out_dir);
    printf("  %-11s (entry %zu): %zu points%s%s\n", balloon_map_kind_name(c->kind), c->entry, c->count, *c->why ? "; " : "",
           c->why);
  }
  balloon_map_free(m);
  return rc;
}

/* --guess FILE --mode-index K: the boundary's start from that balloon's mode (the library's) */
static int from_mode(request *rq)
{
  char err[512];
  const char *why = "out of memory";
  balloon_boundary_spec sp = {0};
  balloon_solver *s = cli_common_solver(CMD, &rq->c);
  int st = !s ? BALLOON_ENOMEM : balloon_record_read_guess(rq->guess_path, &rq->start_shot, err, sizeof err) != 0 ? -1
           : balloon_boundary_spec_from_mode(s, &rq->start_shot, rq->mode_index, &sp, &why);
  balloon_solver_free(s);
  if (st) cli_error(CMD, "%s%s", st < 0 ? "--guess: " : "", st < 0 ? err : st == BALLOON_EINVAL || !s ? why : balloon_strerror(st));
  special_omega = sp.omega, rq->fold = sp.krein ? FOLD_KREIN : FOLD_HOPF;
  return st;
}

/* A Hopf point's stability boundary (--fold hopf), by the library: the exit status */
static int run_boundary(const request *rq, double t0)
{
  const balloon_boundary_spec spec = {rq->q, rq->from, rq->to, rq->start_shot, special_omega, rq->fold == FOLD_KREIN};
  balloon_boundary_opts o = balloon_boundary_defaults();   /* (criticality too: the library's) */
  o.max_steps = rq->steps, o.max_step = rq->max_step;
  balloon_solver *s = cli_common_solver(CMD, &rq->c);
  if (!s) return EXIT_NOSOLVE;
  int st;
  const char *why;
  balloon_boundary *b = balloon_boundary_create(s, &spec, &o, &st, &why);
  balloon_solver_free(s);
  if (!b) {
    cli_error(CMD, "%s", st == BALLOON_EINVAL ? why : "out of memory");
    return st == BALLOON_EINVAL ? EXIT_USAGE : EXIT_NOSOLVE;
  }
  st = balloon_boundary_run(b);
  const size_t n = balloon_boundary_rows(b);
  const balloon_boundary_end end = balloon_boundary_end_of(b);
  const int whole = end == BALLOON_BOUNDARY_END_COMPLETE || end == BALLOON_BOUNDARY_END_BACK;
  int rc = whole ? 0 : end == BALLOON_BOUNDARY_END_STEPS ? EXIT_PARTIAL : EXIT_NOSOLVE;
  if (end != BALLOON_BOUNDARY_END_COMPLETE)
    cli_error(CMD, "%s%s%s%s", rc ? "" : "note: ", balloon_boundary_why(b), st ? ": " : "", st ? balloon_strerror(st) : "");
  json_t *meta = balloon_record_boundary_run(b, rq->param_name, rq->from, rq->to, rq->c.rtol, rc == 0, cli_now() - t0),
         *sp = balloon_record_boundary_specials(b, rq->param_name);
  if (n && (write_out(rq, "boundary.csv", boundary_csv, b, NULL) || write_out(rq, "special.json", NULL, NULL, sp) ||
            write_out(rq, "run.json", NULL, NULL, meta)))
    rc = EXIT_IO;
  json_decref(meta), json_decref(sp);
  for (size_t k = 0; n && rc != EXIT_IO && k < 2; k++) {   /* the first point and the last */
    const balloon_boundary_row *r = balloon_boundary_row_at(b, k ? n - 1 : 0);
    if (!k) printf("folds: %zu %s points from %s = %.8g to %.8g%s, %.2f s; in %s/\n", n, spec.krein ? "Krein" : "Hopf",
                   rq->param_name, rq->from, balloon_boundary_reached(b), whole ? "" : " (not to --to)", cli_now() - t0, rq->out_dir);
    printf("  %s delta0 = %.10g, pe = %.10g, omega = %.8g\n", k ? "last: " : "first:", r->delta0, r->pe, r->omega);
  }
  for (size_t k = 0; rc != EXIT_IO && k < balloon_boundary_points(b); k++) {   /* (special.json has them) */
    const balloon_boundary_point *g = balloon_boundary_point_at(b, k);
    printf("  %s point at %s = %.8g, delta0 = %.8g%s\n", balloon_boundary_point_kind_name(g->kind), rq->param_name, g->q,
           g->delta0, g->located ? "" : " (interpolated)");
  }
  balloon_boundary_free(b);
  return rc;
}

static int run(int argc, char **argv)
{
  request rq;
  int pr = parse(argc, argv, &rq);
  if (pr != 0) return pr > 0 ? 0 : EXIT_USAGE;
  static const char *const outputs[] = {"folds.csv", "boundary.csv", "run.json", "map.csv", "map-folds.csv",
                                        "map-hopf.csv", "map-labels.csv", "map-regions.csv", "special.json", NULL};
  if (cli_output_dir(CMD, "--out", rq.out_dir, outputs) != 0) return EXIT_IO;
  if (cli_hold_dir(CMD, "--out", rq.out_dir) != 0) return EXIT_IO;   /* one run at a time there */
  const double t0 = cli_now();
  if (rq.has_mode && from_mode(&rq) != 0) return EXIT_USAGE;
  if (rq.fold == FOLD_HOPF || rq.fold == FOLD_KREIN || rq.has_mode) return run_boundary(&rq, t0);
  if (rq.map) return run_map(&rq);
  balloon_folds_spec spec = balloon_folds_spec_default(rq.fold == FOLD_PE ? BALLOON_FOLD_IN_PE : BALLOON_FOLD_IN_DELTA0, rq.q,
                                                       rq.from, rq.to);
  spec.start_delta0 = rq.start_delta0;
  if (rq.has_start_shot || rq.guess_path) {
    spec.start = BALLOON_FOLDS_FROM_SHOT;
    spec.shot = rq.start_shot;
    char err[512];
    if (rq.guess_path && balloon_record_read_guess(rq.guess_path, &spec.shot, err, sizeof err) != 0) {
      cli_error(CMD, "--guess: %s", err);
      return EXIT_USAGE;
    }
  } else if (rq.has_start_pe) {
    spec.start = BALLOON_FOLDS_FROM_PE;
    spec.start_pe = rq.start_pe;
    spec.has_delta0_guess = rq.t.has_delta0_guess;
    spec.delta0_guess = rq.t.delta0_guess;
  }
  balloon_folds_opts o = balloon_folds_defaults();
  o.max_steps = rq.steps;
  balloon_solver *s = cli_common_solver(CMD, &rq.c);
  if (!s) return EXIT_NOSOLVE;
  int st;
  const char *why;
  balloon_folds *f = balloon_folds_create(s, &spec, &o, &st, &why);
  balloon_solver_free(s);
  if (!f) {
    if (st == BALLOON_EINVAL) cli_error(CMD, "%s", why);
    else cli_error(CMD, "out of memory");
    return st == BALLOON_EINVAL ? EXIT_USAGE : EXIT_NOSOLVE;
  }
  st = balloon_folds_run(f);
  const double reached = balloon_folds_reached(f);
  const balloon_folds_end end = balloon_folds_end_of(f);
  if (end == BALLOON_FOLDS_END_NO_START || end == BALLOON_FOLDS_END_STEPS || end == BALLOON_FOLDS_END_LOST ||
      end == BALLOON_FOLDS_END_FAILED)
    cli_error(CMD, "%s%s", balloon_folds_why_text(f, st),
              end == BALLOON_FOLDS_END_STEPS ? "; raise --steps"
              : end == BALLOON_FOLDS_END_NO_START && balloon_folds_why_of(f) == BALLOON_FOLDS_NO_BALLOON &&
                  !(rq.has_start_pe || rq.guess_path || rq.has_start_shot)
                ? " (--from-special DIR/special.json --index K, or --start-pe)" : "");
  if (end == BALLOON_FOLDS_END_NO_START) {
    balloon_folds_free(f);
    return EXIT_NOSOLVE;
  }
  int rc = end == BALLOON_FOLDS_END_STEPS ? EXIT_PARTIAL : end == BALLOON_FOLDS_END_LOST || end ==
           BALLOON_FOLDS_END_FAILED ? EXIT_NOSOLVE : 0;
  const int wrote = write_out(&rq, "folds.csv", folds_csv, f, NULL);
  if (wrote) rc = wrote;
  const size_t n = balloon_folds_rows(f);
  json_t *meta = balloon_record_folds_run(f, rq.param_name, rq.from, rq.to, rq.c.rtol, rc == 0, cli_now() - t0);
  const int written = rc == 0 || rc == EXIT_NOSOLVE || rc == EXIT_PARTIAL;
  if (written && write_out(&rq, "run.json", NULL, NULL, meta) != 0) rc = EXIT_IO;
  json_decref(meta);
  const balloon_fold_row *first = balloon_folds_first(f), *last = n ? balloon_folds_row_at(f, n - 1) : first;
  if (written && rc != EXIT_IO)
    printf("folds: %zu folds in %s from %s = %.8g to %.8g%s, %.2f s; in %s/\n  first: delta0 = %.10g, pe = %.10g\n"
           "  last:  delta0 = %.10g, pe = %.10g\n", n, rq.fold == FOLD_PE ? "p_e" : "delta0", rq.param_name, rq.from,
           reached, rc == 0 ? "" : rc == EXIT_PARTIAL ? " (incomplete)" : " (lost there)", cli_now() - t0, rq.out_dir,
           first->delta0, first->pe, last->delta0, last->pe);
  balloon_folds_free(f);
  return rc;
}
