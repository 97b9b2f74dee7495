/* report.c — JSON and CSV output of solutions, and guesses read back. */
#include "report.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "atomic.h"
#include "balloon/status.h"

typedef struct {
  FILE *fp;
} csv_sink;

static int write_row(void *ctx, const balloon_sample *smp)
{
  csv_sink *c = ctx;
  double rho = hypot(smp->r[0], smp->r[1]);
  fprintf(c->fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", smp->s, smp->r[0], smp->r[1],
          smp->r[2], rho, smp->lambda, smp->p);
  return 0;
}

int report_profile(balloon_shooter *sh, const balloon_model *m, const balloon_shot *shot,
                   int points, const char *shape_path, balloon_profile *out)
{
  if (!shape_path) return balloon_profile_of(sh, m, shot, points, out, NULL, NULL);
  atomic_file af;
  if (atomic_open(&af, shape_path) != 0) return BALLOON_EIO;
  csv_sink c = {af.fp};
  fprintf(c.fp, "s,x,y,z,r,lambda,p\n");
  int st = balloon_profile_of(sh, m, shot, points, out, write_row, &c);
  if (st != BALLOON_OK) {
    atomic_abort(&af);
    return st;
  }
  return atomic_commit(&af) == 0 ? BALLOON_OK : BALLOON_EIO;
}

json_t *report_solution(const balloon_model *m, const balloon_solution *sol,
                        const balloon_profile *pr, const report_meta *meta)
{
  const balloon_shot *x = &sol->shot;
  const bool planar = balloon_model_planar(m);
  json_t *j = json_object();
  json_object_set_new(j, "pe", json_real(x->pe));
  json_object_set_new(j, "lambda_e", json_real(pr->lambda_e));
  json_object_set_new(j, "l0", json_real(x->l0));
  json_object_set_new(j, "delta0", json_real(balloon_delta0_of_l0(m, x->l0)));
  json_object_set_new(j, "l1", json_real(pr->l1));
  json_object_set_new(j, "delta1", json_real(pr->delta1));
  json_object_set_new(j, "alpha", json_real(x->alpha));
  json_object_set_new(j, "beta", json_real(planar ? 0.0 : x->beta));
  json_object_set_new(j, "r_max", json_real(pr->r_max));
  json_object_set_new(j, "lambda_min", json_real(pr->lambda_min));
  json_object_set_new(j, "lambda_max", json_real(pr->lambda_max));
  json_object_set_new(j, "axis_crossings", json_integer(pr->axis_crossings));
  json_object_set_new(j, "newton_iterations", json_integer(sol->newton_iterations));
  json_object_set_new(j, "residual", json_real(sol->residual));
  json_object_set_new(j, "first_integral_drift", json_real(pr->first_integral_drift));
  json_object_set_new(j, "model", json_string(planar ? "planar" : "drag"));
  json_object_set_new(j, "outside_model_range", json_boolean(pr->outside_model));

  json_object_set_new(j, "parameters", report_parameters(m));

  json_t *sh = json_object();
  json_object_set_new(sh, "method", json_string(sol->segments > 1 ? "multiple" : "single"));
  json_object_set_new(sh, "segments", json_integer(sol->segments > 1 ? sol->segments : 1));
  json_object_set_new(sh, "reason", json_string(balloon_shooting_why_name(sol->why)));
  if (isfinite(sol->growth)) json_object_set_new(sh, "growth", json_real(sol->growth));
  if (sol->segments > 1) {
    if (isfinite(sol->continuity)) json_object_set_new(sh, "continuity", json_real(sol->continuity));
    if (isfinite(sol->single_residual))
      json_object_set_new(sh, "single_shot_residual", json_real(sol->single_residual));
  }
  json_object_set_new(j, "shooting", sh);

  json_t *cost = json_object();
  json_object_set_new(cost, "rtol", json_real(meta->rtol));
  json_object_set_new(cost, "atol", json_real(meta->atol));
  /* how the shots were made: quadrature of the first integral (no ODE), or
   * CVODES with sensitivities; with auto, the choice for this model and the
   * shots that fell back */
  const int quad = strcmp(balloon_sens_method_kind(meta->method, m), "quadrature") == 0;
  json_object_set_new(cost, "method", json_string(balloon_sens_method_kind(meta->method, m)));
  json_object_set_new(cost, "chosen", json_string(meta->method == BALLOON_SENS_AUTO
                                                     ? (quad ? "auto: drag-free, quadrature" : "auto: drag, shooting")
                                                     : "given (--method)"));
  if (meta->fallbacks > 0) json_object_set_new(cost, "fallbacks", json_integer(meta->fallbacks));
  json_object_set_new(cost, "sensitivities",
                      json_string(quad ? "quadrature" : meta->method == BALLOON_SENS_CVODES ? "cvodes" : "variational"));
  json_object_set_new(cost, "integrator", json_string(balloon_integrator_name(meta->integrator)));
  json_object_set_new(cost, "clock", json_string(balloon_clock_name(meta->clock)));
  json_object_set_new(cost, "shots", json_integer(sol->shots));
  json_object_set_new(cost, "steps", json_integer(sol->steps));
  json_object_set_new(cost, "seconds", json_real(meta->seconds));
  json_object_set_new(j, "cost", cost);
  return j;
}

json_t *report_parameters(const balloon_model *m)
{
  json_t *par = json_object();
  json_object_set_new(par, "gamma", json_real(m->gamma));
  json_object_set_new(par, "h", json_real(m->h));
  json_object_set_new(par, "dn", json_real(m->dn));
  json_object_set_new(par, "b", json_real(m->b));
  if (m->lambda_mode == BALLOON_LAMBDA_EYELET)
    json_object_set_new(par, "Lambda", json_string("eyelet"));
  else
    json_object_set_new(par, "Lambda", json_real(m->Lambda));
  json_object_set_new(par, "eyelet_radius", json_real(m->eyelet_radius));
  return par;
}

static int get_number(json_t *obj, const char *key, double *out)
{
  json_t *v = json_object_get(obj, key);
  if (!json_is_number(v)) return -1;
  *out = json_number_value(v);
  return isfinite(*out) ? 0 : -1;
}

int report_read_guess(const char *path, balloon_shot *shot, char *err, size_t errlen)
{
  json_error_t je;
  json_t *root = json_load_file(path, 0, &je);
  if (!root) {
    if (je.line > 0)
      snprintf(err, errlen, "%s:%d: %s", path, je.line, je.text);
    else
      snprintf(err, errlen, "%s: %s", path, je.text);
    return -1;
  }
  json_t *obj = json_is_array(root) ? json_array_get(root, 0) : root;
  int rc = 0;
  const char *missing = NULL;
  if (!json_is_object(obj)) {
    snprintf(err, errlen, "%s: expected a JSON object written by 'balloon solve'", path);
    rc = -1;
  } else if (get_number(obj, "pe", &shot->pe)) missing = "pe";
  else if (get_number(obj, "alpha", &shot->alpha)) missing = "alpha";
  else if (get_number(obj, "l0", &shot->l0)) missing = "l0";
  else if (get_number(obj, "beta", &shot->beta)) shot->beta = 0.0;
  if (missing) {
    snprintf(err, errlen, "%s: no number '%s' in the guess", path, missing);
    rc = -1;
  }
  json_decref(root);
  return rc;
}

int report_print(json_t *j)
{
  int rc = json_dumpf(j, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
  fputc('\n', stdout);
  return rc;
}

int report_write_json(const char *path, json_t *j)
{
  atomic_file af;
  if (atomic_open_here(&af, path) != 0) return -1;
  if (json_dumpf(j, af.fp, JSON_INDENT(2) | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER) != 0) {
    atomic_abort(&af);
    return -1;
  }
  fputc('\n', af.fp);
  return atomic_commit(&af) == 0 ? 0 : -1;
}
