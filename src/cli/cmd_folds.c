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
#include "balloon/trace.h"
#include "commands.h"
#include "common.h"
#include "cont/branch.h"
#include "cont/foldcont.h"
#include "options.h"
#include "report.h"

static const char *const CMD = "folds";

typedef struct {
  cli_common c;
  int fold_pe;              /* 1: fold in p_e; 0: in Δ0 */
  const char *param_name, *out_dir;
  balloon_param q;
  double from, to, start_delta0;
  int has_from, has_to, has_fold;
  long steps;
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

static const char head[] = "usage: balloon folds [MODEL] --fold pe|delta0 --param NAME --from X --to Y [--out DIR]\n\n";
static const char *const fold_kinds[] = {"pe", "delta0", NULL};
static const int fold_pe_values[] = {1, 0};

static const cli_opt folds_opts[] = {
  CLI_HEADING("what to continue:"),
  {CLI_OPT_CHOICE, "fold", offsetof(request, fold_pe), offsetof(request, has_fold), 0, 0, fold_kinds, fold_pe_values,
   NULL, "pe|delta0", "the kind of fold: a minimum of p_e (where left and right\n"
   "solutions meet) or a turning point in Δ0"},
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
  {CLI_OPT_IGNORE, "from-special", 0, CLI_NO_FLAG, 0, 0, NULL, NULL, NULL, "FILE",
   "with --index K: or continue fold K (from 0) of a trace's\n"
   "special.json; the model, --fold and --from default to that\n"
   "trace's (its run.json beside FILE); options given here override"},
  CLI_IGNORE("index"),   /* read before parsing, with --from-special (special_args) */
  CLI_LONG("steps", request, steps, CLI_NO_FLAG, 1, 1000000, "N", "parameter steps at most [400]"),
  CLI_STRING("out", request, out_dir, "DIR", "write DIR/folds.csv and DIR/run.json [folds]"),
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

/* --from-special's fold, found before parsing */
static int have_special;
static balloon_shot special_shot;

static int parse(int argc, char **argv, request *rq)
{
  memset(rq, 0, sizeof *rq);
  cli_common_init(&rq->c);
  rq->start_delta0 = -0.7;
  rq->steps = 400;
  rq->out_dir = "folds";
  const int rc = cli_parse(CMD, argc, argv, tables, rq, head);
  if (rc != 0) return rc;
  if (!rq->has_fold || !rq->param_name) { cli_error(CMD, "--fold and --param are required"); return -1; }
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
  rq->has_start_shot = have_special;
  rq->start_shot = special_shot;
  if (rq->q == BALLOON_DN) rq->c.model.kind = BALLOON_KIND_DRAG;
  if (cli_common_param_range(CMD, rq->param_name, rq->from, rq->to, &rq->c) != 0) return -1;
  return cli_common_finish(CMD, &rq->c);
}

static char *dup_num(double v)
{
  char buf[64];
  snprintf(buf, sizeof buf, "%.17g", v);
  return strdup(buf);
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
  json_error_t je;
  json_t *sp = json_load_file(file, 0, &je);
  if (!sp) {
    cli_error(CMD, "--from-special: %s:%d: %s", file, je.line, je.text);
    return -1;
  }
  int rc = -1;
  json_t *run = NULL;
  json_t *e = json_is_array(sp) ? json_array_get(sp, (size_t)K) : NULL;
  const char *type = json_string_value(json_object_get(e, "type"));
  const char *kind = json_string_value(json_object_get(e, "parameter"));
  double pe = json_number_value(json_object_get(e, "pe")), l0 = json_number_value(json_object_get(e, "l0"));
  if (!json_is_array(sp)) {
    cli_error(CMD, "--from-special: %s: expected the JSON array of a trace's special.json", file);
  } else if (!e) {
    if (json_array_size(sp) == 0) cli_error(CMD, "--index %ld: %s has no special points", K, file);
    else cli_error(CMD, "--index %ld: %s has %zu special points (0 to %zu)", K, file, json_array_size(sp),
                   json_array_size(sp) - 1);
  } else if (!type || strcmp(type, "fold") != 0 || !kind || (strcmp(kind, "pe") != 0 && strcmp(kind, "delta0") != 0)) {
    cli_error(CMD, "--index %ld: entry %ld of %s is a %s%s%s: folds continues a fold in pe or delta0", K, K, file,
              type ? type : "thing without a type", kind && type && strcmp(type, "fold") == 0 ? " in " : "",
              kind && type && strcmp(type, "fold") == 0 ? kind : "");
  } else if (!(pe > 0.0) || !(l0 > 0.0) || !json_is_number(json_object_get(e, "alpha"))) {
    cli_error(CMD, "--index %ld: entry %ld of %s has no balloon (pe, l0, alpha)", K, K, file);
  } else {
    char dir[4200];
    snprintf(dir, sizeof dir, "%s", file);
    char *slash = strrchr(dir, '/');
    snprintf(slash ? slash + 1 : dir, sizeof dir - (size_t)(slash ? slash + 1 - dir : 0), "run.json");
    run = json_load_file(dir, 0, &je);
    json_t *par = json_object_get(run, "parameters");
    if (!json_is_object(par)) {
      cli_error(CMD, "--from-special: %s: no trace run.json with its parameters beside %s", dir, file);
    } else {
      /* the model at the fold: the trace's, with its continued parameter at the fold's value */
      const char *traced = json_string_value(json_object_get(run, "param"));
      static const char *const names[] = {"gamma", "h", "dn", "b", "Lambda", "eyelet-radius"};
      static const char *const keys[] = {"gamma", "h", "dn", "b", "Lambda", "eyelet_radius"};
      char **v = calloc((size_t)argc + 20, sizeof *v);
      int n = 0;
      v[n++] = strdup(argv[0]);
      double from = NAN;
      for (int j = 0; j < 6; j++) {
        json_t *x = json_object_get(par, keys[j]);
        if (traced && strcmp(traced, names[j]) == 0 && json_is_number(json_object_get(e, traced)))
          x = json_object_get(e, traced);
        if (!x) continue;
        v[n++] = cli_option_name(names[j]);
        v[n++] = json_is_string(x) ? strdup(json_string_value(x)) : dup_num(json_number_value(x));
        if (param && strcmp(param, names[j]) == 0 && json_is_number(x)) from = json_number_value(x);
      }
      v[n++] = strdup("--fold");
      v[n++] = strdup(kind);
      if (!has_from && isfinite(from)) {
        v[n++] = strdup("--from");
        v[n++] = dup_num(from);
      }
      for (int k = 1; k < argc; k++) v[n++] = strdup(argv[k]);
      v[n] = NULL;
      *out = v;
      *out_argc = n;
      have_special = 1;
      special_shot.pe = pe;
      special_shot.l0 = l0;
      special_shot.alpha = json_number_value(json_object_get(e, "alpha"));
      special_shot.beta = json_number_value(json_object_get(e, "beta"));
      rc = 0;
    }
  }
  json_decref(run);
  json_decref(sp);
  return rc;
}

static int run(int argc, char **argv);

int cmd_folds(int argc, char **argv)
{
  int n;
  char **v;
  have_special = 0;
  if (special_args(argc, argv, &n, &v) != 0) return EXIT_USAGE;
  if (!v) return run(argc, argv);
  int rc = run(n, v);
  for (int k = 0; k < n; k++) free(v[k]);
  free(v);
  return rc;
}

/* The straight-string search: the branch driver up in l0 from the start,
 * stopping at the first fold in u_k it locates, or where the branch runs
 * off to unbounded tension (λ_e > 30). */
typedef struct {
  const balloon_curve *curve;
  cont_located *fold;
  int found;
} first_search;

static int search_row(void *ctx, const cont_row *r)
{
  const first_search *f = ctx;
  const balloon_curve_layout at = balloon_curve_layout_of(f->curve);
  return r->index > 0 && balloon_model_eyelet_stretch(balloon_curve_model(f->curve), r->pt->u[at.pe]) > BALLOON_LAMBDA_RUNAWAY;
}

static int search_special(void *ctx, const cont_special *sp)
{
  first_search *f = ctx;
  cont_located_copy(f->fold, sp->loc);
  f->found = 1;
  return 1;
}

/* The first fold of the request's kind: from its start (a trace's fold, a
 * tension, a guess: the nearest fold along the branch either way), or up
 * in Δ0 from the straight string at --start-delta0. */
static int first_fold(const request *rq, balloon_solver *s, cont_tracer *tr, balloon_curve *curve, int k,
                      cont_located *fold)
{
  const balloon_model *m = balloon_curve_model(curve);
  const balloon_curve_layout at = balloon_curve_layout_of(curve);
  balloon_solution sol;
  memset(&sol, 0, sizeof sol);
  int st;
  double u[BALLOON_CURVE_MAX_N], dir[BALLOON_CURVE_MAX_N] = {0};
  /* at (or near) a fold in u_k, u_k is a poor thing to hold or to step
   * along: hold and step along the other of p_e and l0 */
  dir[k == at.l0 ? at.pe : at.l0] = 1.0;
  const balloon_fix hold = k == at.l0 ? BALLOON_FIX_PE : BALLOON_FIX_L0;
  if (rq->has_start_shot || rq->guess_path || rq->has_start_pe) {
    if (rq->has_start_shot) {
      sol.shot = rq->start_shot;
      st = balloon_solver_newton(s, hold, &sol);
    } else if (rq->guess_path) {
      char err[512];
      if (report_read_guess(rq->guess_path, &sol.shot, err, sizeof err) != 0) {
        cli_error(CMD, "--guess: %s", err);
        return EXIT_USAGE;
      }
      st = balloon_solver_newton(s, hold, &sol);
    } else {
      st = balloon_solve_pe_nearest(s, rq->start_pe, rq->t.has_delta0_guess, rq->t.delta0_guess, &sol);
    }
    if (st != BALLOON_OK) {
      cli_error(CMD, "no starting balloon at %s = %g: %s", rq->param_name, rq->from, balloon_strerror(st));
      return EXIT_NOSOLVE;
    }
    balloon_curve_pack(curve, &sol.shot, u);
    if (cont_fold_near(tr, u, dir, k, 60, fold) == CONT_OK) return 0;
    cli_error(CMD, "no fold in %s near the starting balloon (p_e = %.6g, Δ0 = %.6g) at %s = %g",
              rq->fold_pe ? "p_e" : "delta0", sol.shot.pe, balloon_delta0_of_l0(m, sol.shot.l0), rq->param_name,
              rq->from);
    return EXIT_NOSOLVE;
  }
  memset(dir, 0, sizeof dir);
  dir[at.l0] = 1.0;
  st = balloon_solve_l0(s, balloon_l0_of_delta0(m, rq->start_delta0), &sol);
  if (st != BALLOON_OK) {
    cli_error(CMD, "no starting balloon at Δ0 = %g: %s (start from a fold a trace found instead: --from-special "
              "DIR/special.json --index K, or from --start-pe)", rq->start_delta0, balloon_strerror(st));
    return EXIT_NOSOLVE;
  }
  balloon_curve_pack(curve, &sol.shot, u);
  cont_branch_opts bo = cont_branch_defaults();
  bo.tracer = *cont_tracer_options(tr);
  bo.folds = cont_unknowns_none();
  cont_unknowns_add(&bo.folds, k);
  bo.fold_floor = 0.0;        /* any sign change of t_k */
  bo.branch_points = 0;
  bo.max_points = 4001;       /* 4000 steps */
  first_search f = {curve, fold, 0};
  cont_observer obs = {search_row, search_special, &f};
  cont_branch *br = cont_branch_create(cont_tracer_problem(tr), &bo, &obs);
  if (br && cont_branch_start(br, u, dir) == CONT_OK) cont_branch_run(br);
  cont_branch_free(br);
  if (f.found) return 0;
  cli_error(CMD, "no fold in %s on the branch from the straight string at %s = %g",
            rq->fold_pe ? "p_e" : "delta0", rq->param_name, rq->from);
  return EXIT_NOSOLVE;
}

/* The fold curve's rows, as the continuation finds them. */
typedef struct {
  const request *rq;
  balloon_curve *curve;
  FILE *fp;
  int k, written;
  double last_u[BALLOON_CURVE_MAX_N];
} fold_rows;

static void set_param(void *ctx, double value)
{
  fold_rows *fr = ctx;
  balloon_curve_set(fr->curve, fr->rq->q, value);
}

/* the fold found from the prediction is the one followed, not a jump to
 * another: within 0.5 in l0, and 20 % (+ 0.5) in p_e */
static int same_fold(void *ctx, const double *pred, const cont_located *fold)
{
  const fold_rows *fr = ctx;
  const balloon_curve_layout at = balloon_curve_layout_of(fr->curve);
  return fabs(fold->at.u[at.l0] - pred[at.l0]) < 0.5 && fabs(fold->at.u[at.pe] - pred[at.pe]) < 0.2 * pred[at.pe] + 0.5;
}

static int write_fold(void *ctx, double qcur, const cont_located *cur)
{
  fold_rows *fr = ctx;
  const balloon_curve_layout at = balloon_curve_layout_of(fr->curve);
  const balloon_model *m = balloon_curve_model(fr->curve);
  const int k = fr->k;
  balloon_profile prof;
  if (balloon_curve_profile(fr->curve, cur->at.u, &prof) != BALLOON_OK) {
    cli_error(CMD, "no profile of the fold at %s = %.6g", fr->rq->param_name, qcur);
    return BALLOON_EINTEGRATE;
  }
  double l0 = cur->at.u[at.l0], spread = fabs(cur->lo.u[k] - cur->hi.u[k]);
  double value = cur->at.u[k];
  if (!fr->rq->fold_pe) {
    spread *= m->h / (l0 * l0);
    value = (l0 - m->h) / l0;
  }
  fprintf(fr->fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.3e\n", qcur, (l0 - m->h) / l0,
          cur->at.u[at.pe], prof.lambda_e, l0, cur->at.u[at.alpha],
          at.beta >= 0 ? cur->at.u[at.beta] : 0.0,
          balloon_location_error(spread, fr->rq->c.rtol, value,
                                strcmp(balloon_sens_method_kind(fr->rq->c.method, m), "quadrature") == 0));
  fr->written++;
  memcpy(fr->last_u, cur->at.u, sizeof(double) * (size_t)cur->at.n);
  return 0;
}

static int run(int argc, char **argv)
{
  request rq;
  int pr = parse(argc, argv, &rq);
  if (pr != 0) return pr > 0 ? 0 : EXIT_USAGE;
  static const char *const outputs[] = {"folds.csv", "run.json", NULL};
  if (cli_output_dir(CMD, "--out", rq.out_dir, outputs) != 0) return EXIT_IO;
  const double t0 = cli_now();
  balloon_solver *s = cli_common_solver(CMD, &rq.c);
  if (!s) return EXIT_NOSOLVE;
  balloon_curve *curve = balloon_curve_create(s, BALLOON_NONE, BALLOON_FIX_L0, 0.0);
  cont_located fold = {0};
  cont_tracer *tr = NULL;
  int rc = EXIT_NOSOLVE;
  if (!curve || cont_located_init(&fold, balloon_curve_problem(curve)) != CONT_OK) {
    cli_error(CMD, "out of memory");
    goto out;
  }
  const balloon_model *m = balloon_curve_model(curve);
  const balloon_curve_layout at = balloon_curve_layout_of(curve);
  const cont_problem *prob = balloon_curve_problem(curve);
  const int k = rq.fold_pe ? at.pe : at.l0;
  const cont_tracer_opts o = balloon_curve_tracer_opts(curve, rq.c.rtol);
  tr = cont_tracer_create(prob, &o);
  if (!tr) {
    cli_error(CMD, "out of memory");
    goto out;
  }
  if ((rc = first_fold(&rq, s, tr, curve, k, &fold)) != 0) goto out;
  const double first_delta0 = (fold.at.u[at.l0] - m->h) / fold.at.u[at.l0], first_pe = fold.at.u[at.pe];

  /* natural continuation of the fold in q */
  char path[4200];
  snprintf(path, sizeof path, "%s/folds.csv", rq.out_dir);
  atomic_file af;
  int aerr = atomic_open(&af, path);
  if (aerr != 0) {
    cli_error(CMD, "--out: cannot write '%s': %s", path, atomic_strerror(aerr));
    rc = EXIT_IO;
    goto out;
  }
  fprintf(af.fp, "%s,delta0,pe,lambda_e,l0,alpha,beta,error\n", rq.param_name);
  fold_rows fr = {&rq, curve, af.fp, k, 0, {0}};
  cont_foldcont_opts fo = cont_foldcont_defaults();
  fo.k = k;
  fo.from = rq.from;
  fo.to = rq.to;
  fo.max_steps = rq.steps;
  fo.set = set_param;
  fo.accept = same_fold;
  fo.fold = write_fold;
  fo.ctx = &fr;
  double qcur = rq.from;
  const int fc = cont_foldcont_run(tr, &fold, &fo, &qcur);
  rc = 0;
  if (fc == CONT_CONTINUE) {
    cli_error(CMD, "incomplete: stopped after --steps %ld at %s = %.6g, before %s = %.6g (run.json: complete "
              "false); raise --steps", rq.steps, rq.param_name, qcur, rq.param_name, rq.to);
    rc = EXIT_PARTIAL;
  } else if (fc != CONT_OK) {
    if (fc == CONT_ENOCONV)
      cli_error(CMD, "lost the fold at %s = %.6g (the fold curve may turn back in %s here)",
                rq.param_name, qcur, rq.param_name);
    rc = EXIT_NOSOLVE;
  }
  if (atomic_commit(&af) != 0) {
    cli_error(CMD, "--out: cannot write '%s'", path);
    rc = EXIT_IO;
  }
  json_t *meta = json_object();
  json_object_set_new(meta, "program", json_string("balloon " BALLOON_VERSION));
  json_object_set_new(meta, "fold", json_string(rq.fold_pe ? "pe" : "delta0"));
  json_object_set_new(meta, "param", json_string(rq.param_name));
  json_object_set_new(meta, "from", json_real(rq.from));
  json_object_set_new(meta, "to", json_real(rq.to));
  json_object_set_new(meta, "folds", json_integer(fr.written));
  json_object_set_new(meta, "rtol", json_real(rq.c.rtol));
  json_object_set_new(meta, "evaluations", json_integer(cont_tracer_evals(tr)));
  json_object_set_new(meta, "complete", json_boolean(rc == 0));
  json_object_set_new(meta, "reached", json_real(qcur));
  json_object_set_new(meta, "seconds", json_real(cli_now() - t0));
  balloon_model started = *m;          /* the model the run started from */
  *balloon_param_slot(&started, rq.q) = rq.from;
  json_object_set_new(meta, "parameters", report_parameters(&started));
  snprintf(path, sizeof path, "%s/run.json", rq.out_dir);
  const int written = rc == 0 || rc == EXIT_NOSOLVE || rc == EXIT_PARTIAL;
  if (written && report_write_json(path, meta) != 0) {
    cli_error(CMD, "--out: cannot write '%s'", path);
    rc = EXIT_IO;
  }
  json_decref(meta);
  if (written && rc != EXIT_IO)
    printf("folds: %d folds in %s from %s = %.8g to %.8g%s, %.2f s; in %s/\n  first: delta0 = %.10g, pe = %.10g\n"
           "  last:  delta0 = %.10g, pe = %.10g\n", fr.written, rq.fold_pe ? "p_e" : "delta0", rq.param_name, rq.from,
           qcur, rc == 0 ? "" : rc == EXIT_PARTIAL ? " (incomplete)" : " (lost there)", cli_now() - t0, rq.out_dir,
           first_delta0, first_pe, (fr.last_u[at.l0] - m->h) / fr.last_u[at.l0], fr.last_u[at.pe]);
out:
  cont_located_free(&fold);
  cont_tracer_free(tr);
  balloon_curve_free(curve);
  balloon_solver_free(s);
  return rc;
}
