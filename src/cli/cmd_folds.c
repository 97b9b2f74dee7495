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
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <jansson.h>

#include "atomic.h"
#include "balloon/curve.h"
#include "balloon/status.h"
#include "commands.h"
#include "common.h"
#include "locate.h"
#include "options.h"
#include "report.h"

static const char *const CMD = "folds";

static void usage(FILE *fp)
{
  fputs("usage: balloon folds [MODEL] --fold pe|delta0 --param NAME --from X --to Y [--out DIR]\n"
        "\n", fp);
  fputs(cli_common_usage, fp);
  fputs("what to continue:\n"
        "  --fold pe|delta0  the kind of fold: a minimum of p_e (where left and right\n"
        "                    solutions meet) or a turning point in Δ0\n"
        "  --param NAME      gamma | h | dn | b | Lambda | eyelet-radius\n"
        "  --from X --to Y   the parameter's range (the model starts at X)\n"
        "  --start-delta0 D  trace from the straight string at Δ0 = D [-0.7] to the first\n"
        "                    such fold\n"
        "  --steps N         parameter steps at most [400]\n"
        "  --out DIR         write DIR/folds.csv and DIR/run.json [folds]\n", fp);
}

enum { O_FOLD = 256, O_PARAM, O_FROM, O_TO, O_START, O_STEPS, O_OUT, O_HELP };

static const struct option long_opts[] = {
  CLI_COMMON_OPTIONS,
  {"fold", required_argument, NULL, O_FOLD},
  {"param", required_argument, NULL, O_PARAM},
  {"from", required_argument, NULL, O_FROM},
  {"to", required_argument, NULL, O_TO},
  {"start-delta0", required_argument, NULL, O_START},
  {"steps", required_argument, NULL, O_STEPS},
  {"out", required_argument, NULL, O_OUT},
  {"help", no_argument, NULL, O_HELP},
  {NULL, 0, NULL, 0},
};

typedef struct {
  cli_common c;
  int fold_pe;              /* 1: fold in p_e; 0: in Δ0 */
  const char *param_name, *out_dir;
  balloon_param q;
  double from, to, start_delta0;
  int has_from, has_to, has_fold;
  long steps;
} request;

static int parse(int argc, char **argv, request *rq)
{
  memset(rq, 0, sizeof *rq);
  cli_common_init(&rq->c);
  rq->start_delta0 = -0.7;
  rq->steps = 400;
  rq->out_dir = "folds";
  opterr = 0;
  optind = 1;
  int c, idx;
  while ((c = getopt_long(argc, argv, ":h", long_opts, &idx)) != -1) {
    switch (c) {
    case CLI_COMMON:
      if (cli_common_option(CMD, long_opts[idx].name, optarg, &rq->c) < 0) return -1;
      break;
    case O_FOLD:
      if (strcmp(optarg, "pe") == 0) rq->fold_pe = 1;
      else if (strcmp(optarg, "delta0") == 0) rq->fold_pe = 0;
      else {
        cli_error(CMD, "--fold: expected pe or delta0, got '%s'", optarg);
        return -1;
      }
      rq->has_fold = 1;
      break;
    case O_PARAM: {
      int q = balloon_param_of(optarg);
      if (q < 0) {
        cli_error(CMD, "--param: expected gamma, h, dn, b, Lambda or eyelet-radius, got '%s'", optarg);
        return -1;
      }
      rq->q = (balloon_param)q;
      rq->param_name = optarg;
      break;
    }
    case O_FROM:
      if (!cli_number(CMD, "--from", optarg, &rq->from)) return -1;
      rq->has_from = 1;
      break;
    case O_TO:
      if (!cli_number(CMD, "--to", optarg, &rq->to)) return -1;
      rq->has_to = 1;
      break;
    case O_START:
      if (!cli_delta0(CMD, "--start-delta0", optarg, &rq->start_delta0)) return -1;
      break;
    case O_STEPS:
      if (!cli_int(CMD, "--steps", optarg, 1, 1000000, &rq->steps)) return -1;
      break;
    case O_OUT: rq->out_dir = optarg; break;
    case O_HELP: case 'h': usage(stdout); return 1;
    default:
      cli_bad_option(CMD, c, argv, long_opts);
      return -1;
    }
  }
  if (cli_no_operands(CMD, argc, argv) != 0) return -1;
  if (!rq->has_fold || !rq->param_name) { cli_error(CMD, "--fold and --param are required"); return -1; }
  if (!rq->has_from || !rq->has_to || rq->from == rq->to) {
    cli_error(CMD, "--from and --to are required and must differ");
    return -1;
  }
  if (rq->q == BALLOON_Q_LAMBDA && rq->c.model.lambda_mode != BALLOON_LAMBDA_FIXED) {
    cli_error(CMD, "--param Lambda: give a numeric --Lambda (with Λ = λ_e, Λ is not free)");
    return -1;
  }
  if (rq->q == BALLOON_Q_DN) rq->c.model.kind = BALLOON_KIND_DRAG;
  if (cli_common_param_range(CMD, rq->param_name, rq->from, rq->to, &rq->c) != 0) return -1;
  return cli_common_finish(CMD, &rq->c);
}

/* From a point on the curve, step along it (either way) until the
 * tangent's k-th component changes sign, then locate the fold. */
static int fold_near(cont_tracer *tr, const double *u, const double *dir, int k, cont_located *out)
{
  for (int way = 1; way >= -1; way -= 2) {
    double d[CONT_MAX_N];
    const int n = cont_tracer_problem(tr)->n;
    for (int j = 0; j < n; j++) d[j] = way * dir[j];
    if (cont_tracer_start(tr, u, d) != CONT_OK) return CONT_ENOCONV;
    double t0 = fabs(cont_tracer_point(tr)->t[k]);
    for (int step = 0; step < 60; step++) {
      if (cont_tracer_step(tr) != CONT_OK) break;
      const cont_point *a = cont_tracer_previous(tr), *b = cont_tracer_point(tr);
      if ((a->t[k] > 0.0) != (b->t[k] > 0.0)) return cont_locate_fold(tr, a, b, k, out);
      if (step == 1 && fabs(b->t[k]) > t0) break;   /* going away from it: turn round */
    }
  }
  return CONT_ENOCONV;
}

int cmd_folds(int argc, char **argv)
{
  request rq;
  int pr = parse(argc, argv, &rq);
  if (pr != 0) return pr > 0 ? 0 : EXIT_USAGE;
  if (cli_make_dirs(rq.out_dir) != 0) {
    cli_error(CMD, "--out: cannot create '%s': %s", rq.out_dir, strerror(errno));
    return EXIT_IO;
  }
  balloon_solver *s = cli_common_solver(CMD, &rq.c);
  if (!s) return EXIT_NOSOLVE;
  balloon_model *m = balloon_solver_model(s);
  double *q = balloon_param_slot(m, rq.q);

  balloon_solution sol;
  int st = balloon_solve_l0(s, balloon_l0_of_delta0(m, rq.start_delta0), &sol);
  if (st != BALLOON_OK) {
    cli_error(CMD, "no starting balloon at Δ0 = %g: %s", rq.start_delta0, balloon_strerror(st));
    balloon_solver_free(s);
    return EXIT_NOSOLVE;
  }
  balloon_curve *curve = balloon_curve_create(s, BALLOON_Q_NONE, BALLOON_FIX_L0, 0.0);
  const balloon_curve_layout at = balloon_curve_layout_of(curve);
  const cont_problem *prob = balloon_curve_problem(curve);
  const int n = prob->n, k = rq.fold_pe ? at.pe : at.l0;
  cont_tracer_opts o = cont_tracer_defaults();
  o.ftol = rq.c.rtol;
  o.accept = 100.0 * rq.c.rtol;   /* the residual's noise floor: 10–20 rtol at rtol 1e-12 (as solve) */
  o.fold_mask = 1u << at.pe | 1u << at.l0;
  cont_tracer *tr = cont_tracer_create(prob, &o);

  /* the first fold of the kind asked for, going up in Δ0 */
  double u[CONT_MAX_N], dir[CONT_MAX_N] = {0};
  balloon_curve_pack(curve, &sol.shot, u);
  dir[at.l0] = 1.0;
  cont_located fold;
  int found = 0;
  if (cont_tracer_start(tr, u, dir) == CONT_OK)
    for (int i = 0; i < 4000 && !found; i++) {
      if (cont_tracer_step(tr) != CONT_OK) break;
      const cont_point *a = cont_tracer_previous(tr), *b = cont_tracer_point(tr);
      if ((a->t[k] > 0.0) != (b->t[k] > 0.0)) found = cont_locate_fold(tr, a, b, k, &fold) == CONT_OK;
      if (balloon_model_eyelet_stretch(m, b->u[at.pe]) > 30.0) break;
    }
  if (!found) {
    cli_error(CMD, "no fold in %s on the branch from the straight string at %s = %g",
              rq.fold_pe ? "p_e" : "delta0", rq.param_name, rq.from);
    cont_tracer_free(tr);
    balloon_curve_free(curve);
    balloon_solver_free(s);
    return EXIT_NOSOLVE;
  }

  /* natural continuation of the fold in q */
  char path[4200];
  snprintf(path, sizeof path, "%s/folds.csv", rq.out_dir);
  atomic_file af;
  if (atomic_open(&af, path) != 0) {
    cli_error(CMD, "--out: cannot write '%s'", path);
    return EXIT_IO;
  }
  fprintf(af.fp, "%s,delta0,pe,lambda_e,l0,alpha,beta,error\n", rq.param_name);
  double qs[2] = {rq.from, rq.from}, us[2][CONT_MAX_N];
  int have = 0, rc = 0, written = 0;
  double span = rq.to - rq.from, dq = span / 50.0, qcur = rq.from;
  cont_located cur = fold;
  for (long step = 0;; step++) {
    /* record the fold at qcur */
    balloon_profile prof;
    balloon_curve_profile(curve, cur.at.u, &prof);
    double l0 = cur.at.u[at.l0], spread = fabs(cur.lo.u[k] - cur.hi.u[k]);
    double value = cur.at.u[k];
    if (!rq.fold_pe) {
      spread *= m->h / (l0 * l0);
      value = (l0 - m->h) / l0;
    }
    fprintf(af.fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.3e\n", qcur, (l0 - m->h) / l0,
            cur.at.u[at.pe], prof.lambda_e, l0, cur.at.u[at.alpha],
            at.beta >= 0 ? cur.at.u[at.beta] : 0.0, report_location_error(spread, rq.c.rtol, value));
    written++;
    qs[0] = qs[1];
    memcpy(us[0], us[1], sizeof us[0]);
    qs[1] = qcur;
    memcpy(us[1], cur.at.u, sizeof us[1]);
    have++;
    if (qcur == rq.to || step >= rq.steps) break;
    /* next q; shrink the step until the fold is found again */
    int ok = 0;
    while (!ok && fabs(dq) > 1e-6 * fabs(span)) {
      double qn = (span > 0 ? fmin(qcur + dq, rq.to) : fmax(qcur + dq, rq.to));
      double pred[CONT_MAX_N];
      for (int j = 0; j < n; j++)
        pred[j] = have >= 2 ? us[1][j] + (us[1][j] - us[0][j]) * (qn - qs[1]) / (qs[1] - qs[0]) : us[1][j];
      *q = qn;
      if (fold_near(tr, pred, cur.chord, k, &fold) == CONT_OK
          && fabs(fold.at.u[at.l0] - pred[at.l0]) < 0.5 && fabs(fold.at.u[at.pe] - pred[at.pe]) < 0.2 * pred[at.pe] + 0.5) {
        ok = 1;
        cur = fold;
        qcur = qn;
        dq *= 1.3;
        if (fabs(dq) > fabs(span) / 10.0) dq = span / 10.0;
      } else {
        *q = qcur;
        dq *= 0.5;
      }
    }
    if (!ok) {
      cli_error(CMD, "lost the fold at %s = %.6g (the fold curve may turn back in %s here)",
                rq.param_name, qcur, rq.param_name);
      rc = EXIT_NOSOLVE;
      break;
    }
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
  json_object_set_new(meta, "folds", json_integer(written));
  json_object_set_new(meta, "rtol", json_real(rq.c.rtol));
  json_object_set_new(meta, "evaluations", json_integer(cont_tracer_evals(tr)));
  snprintf(path, sizeof path, "%s/run.json", rq.out_dir);
  if (rc == 0 && report_write_json(path, meta) != 0) {
    cli_error(CMD, "--out: cannot write '%s'", path);
    rc = EXIT_IO;
  }
  json_decref(meta);
  cont_tracer_free(tr);
  balloon_curve_free(curve);
  balloon_solver_free(s);
  return rc;
}
