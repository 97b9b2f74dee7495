/* record.c — a solution, a spectrum and a trace's special points as the
 * JSON records of solve, stability and special.json (record.h). */
#include "record.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/curve.h"
#include "balloon/settings.h"
#include "balloon/status.h"

json_t *balloon_record_parameters(const balloon_model *m)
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

/* how the final Newton shot: once over the string, or over segments */
static json_t *shooting_json(const balloon_solution *sol)
{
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
  return sh;
}

/* how the shots were made: quadrature of the first integral (no ODE), or
 * CVODES with sensitivities; with auto, the choice for this model and the
 * shots that fell back */
static json_t *cost_json(balloon_solver *s, const balloon_solution *sol, double seconds, long fallbacks)
{
  const balloon_model *m = balloon_solver_model(s);
  const balloon_sens_method method = balloon_solver_method(s);
  const balloon_shooter *sh = balloon_solver_shooter(s);
  const char *kind = balloon_sens_method_kind(method, m);
  const int quad = strcmp(kind, "quadrature") == 0;
  json_t *cost = json_object();
  json_object_set_new(cost, "rtol", json_real(balloon_solver_rtol(s)));
  json_object_set_new(cost, "atol", json_real(balloon_solver_atol(s)));
  json_object_set_new(cost, "method", json_string(kind));
  json_object_set_new(cost, "chosen", json_string(method == BALLOON_SENS_AUTO
                                                     ? (quad ? "auto: drag-free, quadrature" : "auto: drag, shooting")
                                                     : "given (--method)"));
  if (fallbacks > 0) json_object_set_new(cost, "fallbacks", json_integer(fallbacks));
  json_object_set_new(cost, "sensitivities",
                      json_string(quad ? "quadrature" : method == BALLOON_SENS_CVODES ? "cvodes" : "variational"));
  json_object_set_new(cost, "integrator", json_string(balloon_integrator_name(balloon_shooter_integrator(sh))));
  json_object_set_new(cost, "clock", json_string(balloon_clock_name(balloon_shooter_clock(sh))));
  json_object_set_new(cost, "shots", json_integer(sol->shots));
  json_object_set_new(cost, "steps", json_integer(sol->steps));
  json_object_set_new(cost, "seconds", json_real(seconds));
  return cost;
}

json_t *balloon_record_solution(balloon_solver *s, const balloon_solution *sol, const balloon_profile *pr,
                                double seconds, long fallbacks)
{
  const balloon_model *m = balloon_solver_model(s);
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
  json_object_set_new(j, "parameters", balloon_record_parameters(m));
  json_object_set_new(j, "shooting", shooting_json(sol));
  json_object_set_new(j, "cost", cost_json(s, sol, seconds, fallbacks));
  return j;
}

json_t *balloon_record_error(const balloon_error_estimate *e)
{
  json_t *err = json_object();
  if (!e->have) return err;
  json_object_set_new(err, "pe", json_real(e->pe));
  json_object_set_new(err, "l0", json_real(e->l0));
  json_object_set_new(err, "delta0", json_real(e->delta0));
  json_object_set_new(err, "alpha", json_real(e->alpha));
  json_object_set_new(err, "beta", json_real(e->beta));
  return err;
}

json_t *balloon_record_mode(const balloon_mode *m)
{
  json_t *e = json_object();
  json_object_set_new(e, "re", json_real(m->re));
  json_object_set_new(e, "im", json_real(m->im));
  json_object_set_new(e, "error", json_real(m->error));
  json_object_set_new(e, "kind", json_string(balloon_mode_kind_name(m->kind)));
  json_object_set_new(e, "nodes", json_integer(m->nodes));
  return e;
}

/* the modes, each with the second method's answer where it was asked */
static json_t *eigenvalues_json(const balloon_mode *md, int count, const balloon_mode_check *checks)
{
  json_t *ev = json_array();
  for (int k = 0; k < count; k++) {
    json_t *e = balloon_record_mode(&md[k]);
    if (checks && checks[k].checked) {
      json_t *c = json_object();
      json_object_set_new(c, "re", json_real(checks[k].re));
      json_object_set_new(c, "im", json_real(checks[k].im));
      json_object_set_new(c, "difference", checks[k].status == BALLOON_OK ? json_real(checks[k].difference) : json_null());
      json_object_set_new(e, "shooting", c);
      json_object_set_new(e, "confirmed", json_boolean(checks[k].confirmed));
    }
    json_array_append_new(ev, e);
  }
  return ev;
}

/* the resolved modes past the lowest with Re σ > −eps; a growing one there
 * makes the balloon unstable too */
static int window_json(json_t *j, balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *o,
                       const balloon_spectrum_info *in, double eps)
{
  balloon_mode *wm = NULL;
  int n = 0, grow = 0, unres = 0;
  const int ws = balloon_spectrum_window(s, shot, o, in->count, eps, &wm, &n, &grow, &unres);
  json_t *win = json_array();
  for (int k = 0; k < n; k++) json_array_append_new(win, balloon_record_mode(&wm[k]));
  json_object_set_new(j, "window", win);
  json_object_set_new(j, "window_eps", json_real(eps));
  json_object_set_new(j, "window_unresolved", json_integer(unres));
  if (grow) {
    json_object_set_new(j, "unstable_count", json_integer(in->unstable + grow));
    json_object_set_new(j, "stable", json_false());
  }
  free(wm);
  return ws;
}

json_t *balloon_record_stability(balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *o,
                                 const balloon_mode *md, const balloon_spectrum_info *in, double window_eps,
                                 int *window_status)
{
  const balloon_model *m = balloon_solver_model(s);
  json_t *j = json_object();
  json_object_set_new(j, "pe", json_real(shot->pe));
  json_object_set_new(j, "delta0", json_real(balloon_delta0_of_l0(m, shot->l0)));
  json_object_set_new(j, "l0", json_real(shot->l0));
  json_object_set_new(j, "alpha", json_real(shot->alpha));
  json_object_set_new(j, "stable", json_boolean(in->stable));
  json_object_set_new(j, "unstable_count", json_integer(in->unstable));
  json_object_set_new(j, "unresolved", json_integer(in->unresolved));
  json_object_set_new(j, "max_re", json_real(in->max_re));
  const int lead = in->leading;   /* the mode that grows fastest, or −1 */
  json_object_set_new(j, "growth_rate", lead >= 0 ? json_real(md[lead].re) : json_real(0.0));
  json_object_set_new(j, "frequency", lead >= 0 ? json_real(fabs(md[lead].im)) : json_null());
  balloon_mode_check *checks = calloc((size_t)(in->count > 0 ? in->count : 1), sizeof *checks);
  int unconfirmed = 0;
  if (checks) balloon_spectrum_confirm(s, shot, md, in->count, checks, &unconfirmed);
  json_t *ev = eigenvalues_json(md, in->count, checks);
  free(checks);
  json_object_set_new(j, "unconfirmed", json_integer(unconfirmed));
  const int ws = isnan(window_eps) ? BALLOON_OK : window_json(j, s, shot, o, in, window_eps);
  if (window_status) *window_status = ws;
  json_object_set_new(j, "eigenvalues", ev);
  json_object_set_new(j, "points", json_integer(in->points));
  json_object_set_new(j, "rtol", json_real(balloon_solver_rtol(s)));
  json_object_set_new(j, "parameters", balloon_record_parameters(m));
  return j;
}

/* a stability change's own fields */
static void change_json(json_t *j, const balloon_trace_special *s)
{
  json_object_set_new(j, "kind", json_string(balloon_change_kind_name(s->kind)));
  json_object_set_new(j, "located", json_boolean(s->located));
  json_object_set_new(j, "frequency", json_real(s->frequency));
  json_object_set_new(j, "growth_rate", json_real(s->growth_rate));
  json_object_set_new(j, "unstable_before", json_integer(s->unstable_before));
  json_object_set_new(j, "unstable_after", json_integer(s->unstable_after));
  json_object_set_new(j, "mode", json_integer(s->mode));
  json_object_set_new(j, "mode_shape", s->mode ? json_string(balloon_mode_kind_name(s->mode_kind)) : json_null());
  if (s->kind != BALLOON_CHANGE_HOPF || s->criticality_status < 0) return;
  const balloon_criticality *c = &s->criticality;
  if (s->criticality_status != BALLOON_OK) {
    json_object_set_new(j, "criticality", json_null());
    json_object_set_new(j, "criticality_why", json_string(balloon_strerror(s->criticality_status)));
    return;
  }
  json_object_set_new(j, "criticality", json_string(balloon_criticality_name(c->kind)));
  if (c->kind == BALLOON_CRITICALITY_NONSMOOTH) {
    json_object_set_new(j, "criticality_why", json_string(c->why));
    return;
  }
  json_object_set_new(j, "lyapunov", json_real(c->lyapunov));
  json_object_set_new(j, "lyapunov_error", json_real(c->error));
  json_object_set_new(j, "lyapunov_elements", json_integer(c->elements));
}

json_t *balloon_record_specials(const balloon_trace *t)
{
  const int has_q = balloon_curve_layout_of(balloon_trace_curve(t)).q >= 0;
  const char *name = balloon_trace_param_name(t);
  json_t *list = json_array();
  for (size_t i = 0; i < balloon_trace_specials(t); i++) {
    const balloon_trace_special *s = balloon_trace_special_at(t, i);
    json_t *j = json_object();
    json_object_set_new(j, "type", json_string(balloon_special_type_name(s->type)));
    json_object_set_new(j, "parameter", json_string(s->parameter));
    json_object_set_new(j, "delta0", json_real(s->delta0));
    json_object_set_new(j, "pe", json_real(s->pe));
    json_object_set_new(j, "lambda_e", json_real(s->lambda_e));
    json_object_set_new(j, "l0", json_real(s->l0));
    json_object_set_new(j, "alpha", json_real(s->alpha));
    json_object_set_new(j, "beta", json_real(s->beta));
    if (has_q) json_object_set_new(j, name, json_real(s->q));
    json_object_set_new(j, "value", json_real(s->value));
    json_object_set_new(j, "error", json_real(s->error));
    json_object_set_new(j, "row", json_integer((json_int_t)s->row));
    json_object_set_new(j, "branch", json_integer(s->branch));
    json_object_set_new(j, "axis_crossings", json_integer(s->axis_crossings));
    json_object_set_new(j, "evaluations", json_integer(s->evaluations));
    if (s->type == BALLOON_SPECIAL_STABILITY_CHANGE) change_json(j, s);
    json_array_append_new(list, j);
  }
  return list;
}

char *balloon_record_text(const json_t *j)
{
  return json_dumps(j, JSON_INDENT(2) | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
}

/* the trace's configuration's getters (they read, do not change, it) */
static balloon_solver *config_of(const balloon_trace *t) { return (balloon_solver *)balloon_trace_config(t); }

/* where the time went: the starting solve, the path (folds and branches
 * included, and the folds alone), and the wait for the rows after it */
static json_t *timing_json(const balloon_trace_cost *c)
{
  json_t *tm = json_object();
  json_object_set_new(tm, "start", json_real(c->start_seconds));
  json_object_set_new(tm, "path", json_real(c->path_seconds));
  json_object_set_new(tm, "folds", json_real(c->fold_seconds));
  json_object_set_new(tm, "rows_after_path", json_real(c->rows_seconds));
  return tm;
}

static json_t *stability_json(const balloon_trace *t, const balloon_trace_opts *o, const balloon_trace_cost *c)
{
  json_t *st = json_object();
  json_object_set_new(st, "modes", json_integer(o->stability_modes));
  json_object_set_new(st, "points", json_integer(o->stability_points));
  json_object_set_new(st, "rows_failed", json_integer(c->stability_failed));
  json_object_set_new(st, "rows_unresolved", json_integer((json_int_t)balloon_trace_unresolved_rows(t)));
  json_object_set_new(st, "points_cap", json_integer(o->stability_max_points));
  json_object_set_new(st, "count_noise", json_integer(c->stability_noise));
  json_object_set_new(st, "splits", json_integer(c->stability_splits));
  json_object_set_new(st, "tangencies", json_integer(c->stability_tangencies));
  json_object_set_new(st, "tangencies_unresolved", json_integer(c->stability_tangencies_unresolved));
  json_object_set_new(st, "seconds", json_real(c->stability_seconds));
  json_object_set_new(st, "criticality", json_boolean(o->criticality));
  json_object_set_new(st, "criticality_seconds", json_real(c->criticality_seconds));
  return st;
}

json_t *balloon_record_trace_run(const balloon_trace *t)
{
  const balloon_trace_end end = balloon_trace_end_of(t);
  const balloon_trace_cost c = balloon_trace_cost_of(t);
  const balloon_trace_spec *sp = balloon_trace_spec_of(t);
  const balloon_trace_opts *o = balloon_trace_opts_of(t);
  balloon_solver *s = config_of(t);
  const balloon_model *m = balloon_solver_model(s);
  const balloon_sens_method method = balloon_solver_method(s);
  const double rtol = balloon_solver_rtol(s);
  json_t *meta = json_object();
  json_object_set_new(meta, "program", json_string("balloon " BALLOON_LIB_VERSION));
  json_object_set_new(meta, "complete", json_boolean(balloon_trace_end_complete(end)));
  json_object_set_new(meta, "end", json_string(balloon_trace_end_name(end)));
  json_object_set_new(meta, "reached", json_real(balloon_trace_reached(t)));
  json_object_set_new(meta, "param", json_string(balloon_trace_param_name(t)));
  json_object_set_new(meta, "from", json_real(sp->from));
  json_object_set_new(meta, "to", json_real(sp->to));
  json_object_set_new(meta, "points", json_integer((json_int_t)balloon_trace_rows(t)));
  json_object_set_new(meta, "evaluations", json_integer(c.evaluations));
  json_object_set_new(meta, "seconds", json_real(c.seconds));
  json_object_set_new(meta, "timing", timing_json(&c));
  json_object_set_new(meta, "shots", json_integer(c.shots));
  json_object_set_new(meta, "steps", json_integer(c.steps));
  json_object_set_new(meta, "rtol", json_real(rtol));
  json_object_set_new(meta, "atol", json_real(balloon_solver_atol(s)));
  json_object_set_new(meta, "path_rtol", json_real(c.path_rtol));
  if (c.lost_path_rtol > 0.0) json_object_set_new(meta, "path_rtol_given_up", json_real(c.lost_path_rtol));
  if (c.path_rtol > rtol) {
    json_t *rf = json_object();
    json_object_set_new(rf, "threads", json_integer(o->threads));
    json_object_set_new(rf, "rows", json_integer((json_int_t)balloon_trace_rows(t)));
    json_object_set_new(rf, "evaluations", json_integer(c.refine_evaluations));
    json_object_set_new(rf, "shots", json_integer(c.refine_shots));
    json_object_set_new(meta, "refine", rf);
  }
  json_object_set_new(meta, "method", json_string(o->segments ? "shooting" : balloon_sens_method_kind(method, m)));
  json_object_set_new(meta, "sensitivities", json_string(balloon_sens_method_name(method)));
  json_object_set_new(meta, "clock", json_string(balloon_clock_name(balloon_shooter_clock(balloon_solver_shooter(s)))));
  /* the continuation shoots once over the string, or over segments */
  json_object_set_new(meta, "shooting", json_string(o->segments ? "multiple" : "single"));
  json_object_set_new(meta, "segments", json_integer(o->segments ? o->segments : 1));
  if (o->stability) json_object_set_new(meta, "stability", stability_json(t, o, &c));
  json_object_set_new(meta, "parameters", balloon_record_parameters(m));
  return meta;
}

int balloon_record_branch_csv(const balloon_trace *t, FILE *fp)
{
  const int has_q = balloon_curve_layout_of(balloon_trace_curve(t)).q >= 0;
  const int stability = balloon_trace_opts_of(t)->stability;
  fprintf(fp, "branch,delta0,pe,lambda_e,l0,l1,alpha,beta,r_max,lambda_max,axis_crossings,newton_iterations,pe_error,"
          "lambda_min,delta1");
  if (has_q) fprintf(fp, ",%s", balloon_trace_param_name(t));
  if (stability) fprintf(fp, ",stable,unstable_count,max_re,omega,leading_mode,unresolved");
  fputc('\n', fp);
  for (size_t i = 0; i < balloon_trace_rows(t); i++) {
    const balloon_trace_row *r = balloon_trace_row_at(t, i);
    fprintf(fp, "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d,%.17g,%.17g,%.17g", r->branch,
            r->delta0, r->pe, r->lambda_e, r->l0, r->l1, r->alpha, r->beta, r->r_max, r->lambda_max,
            r->axis_crossings, r->newton_iterations, r->pe_error, r->lambda_min, r->delta1);
    if (has_q) fprintf(fp, ",%.17g", r->q);
    if (stability) {
      /* a row whose spectrum failed: unstable_count −1, no numbers */
      const balloon_row_stability *st = &r->stability;
      if (st->unstable < 0) fprintf(fp, ",,-1,,,,");
      else fprintf(fp, ",%d,%d,%.17g,%.17g,%s,%d", st->stable, st->unstable, st->max_re, st->omega,
                   balloon_mode_kind_name(st->kind), st->unresolved);
    }
    fputc('\n', fp);
  }
  return ferror(fp) ? -1 : 0;
}

/* ---- a simulation ---------------------------------------------------------------- */

static const double two_pi = 6.28318530717958647692;

void balloon_record_series_header(FILE *fp)
{
  fprintf(fp, "t,turns,pe,r_max,lambda_max,energy,axis_crossings,distance,h,l0,Lambda_max,front,steps\n");
}

void balloon_record_series_row(FILE *fp, const double v[BALLOON_SERIES_COLUMNS])
{
  fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%ld\n", v[0], v[1], v[2], v[3],
          v[4], v[5], (int)v[6], v[7], v[8], v[9], v[10], v[11], (long)v[12]);
}

void balloon_record_snapshots_header(FILE *fp) { fprintf(fp, "t,s,x,y,z,vx,vy,vz,Lambda\n"); }

void balloon_record_snapshot_rows(FILE *fp, double t, int nodes, const double *nodes8)
{
  for (int i = 0; i < nodes; i++) {
    const double *o = nodes8 + (size_t)BALLOON_SNAPSHOT_COLUMNS * (size_t)i;
    fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, o[0], o[1], o[2], o[3], o[4], o[5], o[6],
            o[7]);
  }
}

int balloon_record_events_csv(const balloon_motion *mo, FILE *fp)
{
  fprintf(fp, "kind,t,turns,located,t_from,s,x,y,z,axis_crossings_before,axis_crossings_after\n");
  for (int k = 0; k < balloon_motion_event_count(mo); k++) {
    const balloon_motion_event *ev = balloon_motion_event_at(mo, k);
    fprintf(fp, "%s,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d\n", balloon_motion_event_kind_name(ev->kind),
            ev->t, ev->t / two_pi, ev->located, ev->t_from, ev->s, ev->r[0], ev->r[1], ev->r[2], ev->loops_before,
            ev->loops_after);
  }
  return ferror(fp) ? -1 : 0;
}

/* a loop-count change for run.json */
static json_t *event_json(const balloon_motion_event *ev)
{
  json_t *j = json_object();
  json_object_set_new(j, "t", json_real(ev->t));
  json_object_set_new(j, "turns", json_real(ev->t / two_pi));
  json_object_set_new(j, "located", json_boolean(ev->located));
  if (ev->located) json_object_set_new(j, "s", json_real(ev->s));
  else json_object_set_new(j, "t_from", json_real(ev->t_from));
  json_object_set_new(j, "axis_crossings_before", json_integer(ev->loops_before));
  json_object_set_new(j, "axis_crossings_after", json_integer(ev->loops_after));
  return j;
}

/* what the string was disturbed by: the amplitude, and the shape or the mode */
static json_t *disturbance_json(const balloon_simulation *sim, const char *shape_name)
{
  const balloon_simulation_spec *sp = balloon_simulation_spec_of(sim);
  json_t *d = json_object();
  if (sp->amplitude == 0.0) return d;
  json_object_set_new(d, "amplitude", json_real(sp->amplitude));
  if (sp->shape_s) {
    if (shape_name) json_object_set_new(d, "shape", json_string(shape_name));
    json_object_set_new(d, "shape_points", json_integer((json_int_t)sp->shape_n));
    return d;
  }
  double re, im;
  balloon_simulation_mode_sigma(sim, &re, &im);
  if (sp->mode >= 0) json_object_set_new(d, "mode", json_integer(sp->mode));
  json_object_set_new(d, "mode_re", json_real(re));
  json_object_set_new(d, "mode_im", json_real(im));
  return d;
}

json_t *balloon_record_simulation_run(balloon_simulation *sim, balloon_solver *s, const balloon_solution *start,
                                      const char *shape_name, double seconds)
{
  balloon_motion *mo = balloon_simulation_motion(sim);
  const balloon_simulation_spec *sp = balloon_simulation_spec_of(sim);
  const balloon_motion_info *in = balloon_simulation_info(sim);
  json_t *run = json_object();
  json_object_set_new(run, "complete", json_boolean(balloon_simulation_complete(sim)));
  json_object_set_new(run, "t_end", json_real(in->t));
  json_object_set_new(run, "turns", json_real(in->t / two_pi));
  json_object_set_new(run, "elements", json_integer(sp->motion.elements));
  /* the law's Λ at the start (Λ = λ_e: the discrete string's first element's stretch) */
  json_object_set_new(run, "Lambda", json_real(balloon_motion_Lambda(mo, 0)));
  balloon_profile prof;
  if (start && balloon_profile_of(balloon_solver_shooter(s), balloon_solver_model(s), &start->shot, 101, &prof, NULL,
                                  NULL) == BALLOON_OK)
    json_object_set_new(run, "start", balloon_record_solution(s, start, &prof, 0.0, 0));
  json_object_set_new(run, "disturbance", disturbance_json(sim, shape_name));
  /* the loop-count changes (without events, each to the row it was seen at) */
  json_t *events = json_array();
  long passages = 0;
  for (int k = 0; k < balloon_motion_event_count(mo); k++) {
    const balloon_motion_event *ev = balloon_motion_event_at(mo, k);
    if (ev->kind == BALLOON_EVENT_LOOPS) json_array_append_new(events, event_json(ev));
    else ++passages;
  }
  json_object_set_new(run, "events", events);
  if (sp->motion.events) json_object_set_new(run, "axis_passages", json_integer(passages));
  json_object_set_new(run, "energy_start", json_real(balloon_simulation_energy_start(sim)));
  json_object_set_new(run, "energy_end", json_real(in->energy));
  json_t *cost = json_object();
  json_object_set_new(cost, "rtol", json_real(sp->motion.rtol));
  json_object_set_new(cost, "atol", json_real(sp->motion.atol));
  json_object_set_new(cost, "solver", json_string(sp->motion.solver == BALLOON_MOTION_DENSE ? "dense" : "klu"));
  json_object_set_new(cost, "steps", json_integer(in->steps));
  json_object_set_new(cost, "jacobians", json_integer(in->jacobians));
  json_object_set_new(cost, "seconds", json_real(seconds));
  json_object_set_new(cost, "integration_seconds", json_real(balloon_simulation_integration_seconds(sim)));
  json_object_set_new(run, "cost", cost);
  return run;
}

/* ---- a solve's record read back ------------------------------------------------- */

static int get_number(json_t *obj, const char *key, double *out)
{
  json_t *v = json_object_get(obj, key);
  if (!json_is_number(v)) return -1;
  *out = json_number_value(v);
  return isfinite(*out) ? 0 : -1;
}

int balloon_record_read_fold(const char *path, long index, balloon_fold_start *out, int *which, char *err,
                             size_t errlen)
{
  memset(out, 0, sizeof *out);
  *which = 0;
  json_error_t je;
  json_t *sp = json_load_file(path, 0, &je), *run = NULL;
  if (!sp) {
    snprintf(err, errlen, "%s:%d: %s", path, je.line, je.text);
    return -1;
  }
  int rc = -1;
  json_t *e = json_is_array(sp) && index >= 0 ? json_array_get(sp, (size_t)index) : NULL;
  const char *type = json_string_value(json_object_get(e, "type"));
  const char *kind = json_string_value(json_object_get(e, "parameter"));
  const int fold = type && strcmp(type, "fold") == 0;
  /* a real stability change: a zero eigenvalue of the motion about the
   * balloon, so a singular steady Jacobian at its fixed l0: the fold in
   * delta0 (l0) there, continued as one */
  const char *change = type && strcmp(type, "stability_change") == 0 ? json_string_value(json_object_get(e, "kind")) : NULL;
  const int real_change = change && strcmp(change, "real") == 0;
  const int boundary = change && (strcmp(change, "hopf") == 0 || strcmp(change, "krein") == 0);
  if (real_change) kind = "delta0";
  if (boundary) kind = change;
  const double omega = json_number_value(json_object_get(e, "frequency"));
  double pe = json_number_value(json_object_get(e, "pe")), l0 = json_number_value(json_object_get(e, "l0"));
  if (!json_is_array(sp)) {
    snprintf(err, errlen, "%s: expected the JSON array of a trace's special.json", path);
  } else if (!e) {
    *which = 1;
    if (json_array_size(sp) == 0) snprintf(err, errlen, "%s has no special points", path);
    else snprintf(err, errlen, "%s has %zu special points (0 to %zu)", path, json_array_size(sp), json_array_size(sp) - 1);
  } else if (change && !real_change && !boundary) {
    *which = 1;
    snprintf(err, errlen, "entry %ld of %s is a %s stability change: a fold, a real stability change (a fold in "
             "delta0), a Hopf point or a Krein collision is continued", index, path, change);
  } else if (boundary && !(omega > 0.0)) {
    *which = 1;
    snprintf(err, errlen, "entry %ld of %s is a %s point without its frequency", index, path, change);
  } else if (!(fold || real_change || boundary) || !kind ||
             (strcmp(kind, "pe") != 0 && strcmp(kind, "delta0") != 0 && !boundary)) {
    *which = 1;
    snprintf(err, errlen, "entry %ld of %s is a %s%s%s: a fold in pe or delta0, or a real stability change, is continued",
             index, path, type ? type : "thing without a type", kind && fold ? " in " : "", kind && fold ? kind : "");
  } else if (!(pe > 0.0) || !(l0 > 0.0) || !json_is_number(json_object_get(e, "alpha"))) {
    *which = 1;
    snprintf(err, errlen, "entry %ld of %s has no balloon (pe, l0, alpha)", index, path);
  } else {
    /* run.json beside it (a path too long for that is said, not cut) */
    char dir[4200];
    const char *slash = strrchr(path, '/');
    const int base = slash ? (int)(slash + 1 - path) : 0;
    if (snprintf(dir, sizeof dir, "%.*srun.json", base, path) >= (int)sizeof dir) {
      snprintf(err, errlen, "%s: a path too long to look for run.json beside it", path);
      json_decref(sp);
      return -1;
    }
    run = json_load_file(dir, 0, &je);
    json_t *par = json_object_get(run, "parameters");
    if (!json_is_object(par)) {
      snprintf(err, errlen, "%s: no trace run.json with its parameters beside %s", dir, path);
    } else {
      /* the model at the fold: the trace's (run.json's parameters, by the
       * settings' names with '_' for '-'), its traced parameter at the fold's value */
      const char *traced = json_string_value(json_object_get(run, "param"));
      for (const char *const *name = balloon_model_setting_names; *name && out->n < BALLOON_FOLD_SETTINGS; name++) {
        char key[sizeof out->name[0]];
        snprintf(key, sizeof key, "%s", *name);
        for (char *c = key; *c; c++)
          if (*c == '-') *c = '_';
        json_t *x = json_object_get(par, key);
        if (traced && strcmp(traced, *name) == 0 && json_is_number(json_object_get(e, traced)))
          x = json_object_get(e, traced);
        if (!x) continue;
        snprintf(out->name[out->n], sizeof out->name[0], "%s", *name);
        if (json_is_string(x)) snprintf(out->value[out->n], sizeof out->value[0], "%s", json_string_value(x));
        else snprintf(out->value[out->n], sizeof out->value[0], "%.17g", json_number_value(x));
        out->n++;
      }
      snprintf(out->fold, sizeof out->fold, "%s", kind);
      out->omega = boundary ? omega : 0.0;
      out->shot = (balloon_shot){pe, json_number_value(json_object_get(e, "alpha")),
                                 json_number_value(json_object_get(e, "beta")), l0};
      rc = 0;
    }
  }
  json_decref(run);
  json_decref(sp);
  return rc;
}

int balloon_record_read_guess(const char *path, balloon_shot *shot, char *err, size_t errlen)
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


/* ---- a fold or a Hopf point followed in a second parameter --------------- */

int balloon_record_folds_csv(const balloon_folds *f, const char *param, FILE *fp)
{
  fprintf(fp, "%s,delta0,pe,lambda_e,l0,alpha,beta,error\n", param);
  for (size_t i = 0; i < balloon_folds_rows(f); i++) {
    const balloon_fold_row *r = balloon_folds_row_at(f, i);
    fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.3e\n", r->q, r->delta0, r->pe, r->lambda_e, r->l0,
            r->alpha, r->beta, r->error);
  }
  return ferror(fp) ? -1 : 0;
}

int balloon_record_boundary_csv(const balloon_boundary *b, const char *param, FILE *fp)
{
  fprintf(fp, "%s,delta0,pe,lambda_e,l0,alpha,beta,omega,error,%s_error,others_unstable,lyapunov,lyapunov_error,"
          "criticality\n", param, param);
  for (size_t i = 0; i < balloon_boundary_rows(b); i++) {
    const balloon_boundary_row *r = balloon_boundary_row_at(b, i);
    fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.3e,%.3e", r->q, r->delta0, r->pe, r->lambda_e, r->l0,
            r->alpha, r->beta, r->omega, r->error, r->q_error);
    if (r->others_unstable >= -1) fprintf(fp, ",%d", r->others_unstable);
    else fputc(',', fp);   /* (not asked) */
    const balloon_criticality *c = &r->criticality;
    if (r->criticality_status < 0) fputs(",,,\n", fp);   /* not asked */
    else if (r->criticality_status != BALLOON_OK) fputs(",,,failed\n", fp);
    else if (c->kind == BALLOON_CRITICALITY_NONSMOOTH) fputs(",,,nonsmooth\n", fp);
    else fprintf(fp, ",%.17g,%.3e,%s\n", c->lyapunov, c->error, balloon_criticality_name(c->kind));
  }
  return ferror(fp) ? -1 : 0;
}

json_t *balloon_record_boundary_specials(const balloon_boundary *b, const char *param)
{
  json_t *list = json_array();
  for (size_t i = 0; i < balloon_boundary_points(b); i++) {
    const balloon_boundary_point *g = balloon_boundary_point_at(b, i);
    json_t *j = json_object();
    json_object_set_new(j, "type", json_string(balloon_boundary_point_kind_name(g->kind)));
    json_object_set_new(j, param, json_real(g->q));
    json_object_set_new(j, "delta0", json_real(g->delta0));
    json_object_set_new(j, "pe", json_real(g->pe));
    json_object_set_new(j, "omega", json_real(g->omega));
    if (g->kind == BALLOON_BOUNDARY_DOUBLE_HOPF) json_object_set_new(j, "omega2", json_real(g->omega2));
    json_object_set_new(j, "row", json_integer((json_int_t)g->row));
    json_object_set_new(j, "located", json_boolean(g->located));
    json_object_set_new(j, "resolution", json_real(g->resolution));
    json_array_append_new(list, j);
  }
  const size_t n = balloon_boundary_rows(b);
  if (n > 0) {   /* where it ends, and why (a domain's edge, ω → 0, turned back) */
    const balloon_boundary_row *r = balloon_boundary_row_at(b, n - 1);
    const char *why = balloon_boundary_why(b);
    json_t *j = json_object();
    json_object_set_new(j, "type", json_string("end"));
    json_object_set_new(j, param, json_real(r->q));
    json_object_set_new(j, "delta0", json_real(r->delta0));
    json_object_set_new(j, "pe", json_real(r->pe));
    json_object_set_new(j, "omega", json_real(r->omega));
    json_object_set_new(j, "complete", json_boolean(balloon_boundary_end_of(b) == BALLOON_BOUNDARY_END_COMPLETE));
    json_object_set_new(j, "why", json_string(why[0] ? why : "reached the end of the range"));
    json_array_append_new(list, j);
  }
  return list;
}

/* the fields a fold's and a boundary's run.json share */
static json_t *continued_run(const char *fold, const char *param, double from, double to, size_t points, double rtol,
                             long evaluations, int complete, double reached, double seconds, const balloon_model *m)
{
  json_t *meta = json_object();
  json_object_set_new(meta, "program", json_string("balloon " BALLOON_LIB_VERSION));
  json_object_set_new(meta, "fold", json_string(fold));
  json_object_set_new(meta, "param", json_string(param));
  json_object_set_new(meta, "from", json_real(from));
  json_object_set_new(meta, "to", json_real(to));
  json_object_set_new(meta, "folds", json_integer((json_int_t)points));
  json_object_set_new(meta, "rtol", json_real(rtol));
  json_object_set_new(meta, "evaluations", json_integer(evaluations));
  json_object_set_new(meta, "complete", json_boolean(complete));
  json_object_set_new(meta, "reached", json_real(reached));
  json_object_set_new(meta, "seconds", json_real(seconds));
  json_object_set_new(meta, "parameters", balloon_record_parameters(m));
  return meta;
}

json_t *balloon_record_folds_run(const balloon_folds *f, const char *param, double from, double to, double rtol,
                                 int complete, double seconds)
{
  const char *fold = balloon_folds_spec_of(f)->fold == BALLOON_FOLD_IN_PE ? "pe" : "delta0";
  return continued_run(fold, param, from, to, balloon_folds_rows(f), rtol, balloon_folds_evaluations(f), complete,
                       balloon_folds_reached(f), seconds, balloon_folds_model(f));
}

json_t *balloon_record_boundary_run(const balloon_boundary *b, const char *param, double from, double to,
                                    double rtol, int complete, double seconds)
{
  json_t *meta = continued_run(balloon_boundary_spec_of(b)->krein ? "krein" : "hopf", param, from, to, balloon_boundary_rows(b), rtol,
                               balloon_boundary_evaluations(b), complete, balloon_boundary_reached(b), seconds,
                               balloon_boundary_model(b));
  json_object_set_new(meta, "shots", json_integer(balloon_boundary_shots(b)));
  return meta;
}

/* ---- a map: every fold and Hopf point of a seed followed ------------------ */

int balloon_record_map_csv(const balloon_map *m, const char *param, int which, FILE *fp)
{
  fprintf(fp, "branch,kind,%s,delta0,pe,omega,error\n", param);
  for (size_t i = 0; i < balloon_map_rows(m); i++) {
    const balloon_map_row *r = balloon_map_row_at(m, i);
    const balloon_map_kind kind = balloon_map_curve_at(m, r->curve)->kind;
    if (which >= 0 && balloon_map_boundary(kind) != (which == 1)) continue;
    fprintf(fp, "%zu,%s,%.17g,%.17g,%.17g,%.17g,%.3e\n", r->curve, balloon_map_kind_name(kind), r->q, r->delta0, r->pe,
            r->omega, r->error);
  }
  return ferror(fp) ? -1 : 0;
}

json_t *balloon_record_map_run(const balloon_map *m, const char *param, double rtol)
{
  json_t *meta = json_object(), *curves = json_array();
  json_object_set_new(meta, "program", json_string("balloon " BALLOON_LIB_VERSION));
  const balloon_map_spec *sp = balloon_map_spec_of(m);
  json_object_set_new(meta, "map", json_string(param));
  json_object_set_new(meta, "from", json_real(sp->from));
  json_object_set_new(meta, "to", json_real(sp->to));
  json_object_set_new(meta, "seed", json_real(sp->seed));
  json_object_set_new(meta, "seed_delta0", json_pack("[ff]", sp->delta0_from, sp->delta0_to));
  for (size_t i = 0; i < balloon_map_curves(m); i++) {
    const balloon_map_curve *c = balloon_map_curve_at(m, i);
    json_t *o = json_object();
    json_object_set_new(o, "kind", json_string(balloon_map_kind_name(c->kind)));
    json_object_set_new(o, "entry", json_integer((json_int_t)c->entry));
    json_object_set_new(o, "to", json_real(c->to));
    json_object_set_new(o, "points", json_integer((json_int_t)c->count));
    json_object_set_new(o, "reached", c->count ? json_real(balloon_map_row_at(m, c->first + c->count - 1)->q)
                                               : json_null());
    json_object_set_new(o, "why", json_string(c->why));
    json_array_append_new(curves, o);
  }
  json_object_set_new(meta, "curves", curves);
  json_t *points = json_array();
  for (size_t i = 0; i < balloon_map_points(m); i++) {
    const balloon_map_point *p = balloon_map_point_at(m, i);
    json_t *o = json_object();
    json_object_set_new(o, "type", json_string(balloon_map_point_kind_name(p->kind)));
    json_object_set_new(o, "curves", json_pack("[II]", (json_int_t)p->curve, (json_int_t)p->curve2));
    json_object_set_new(o, param, json_real(p->q));
    json_object_set_new(o, "delta0", json_real(p->delta0));
    json_object_set_new(o, "pe", json_real(p->pe));
    if (p->kind != BALLOON_MAP_CUSP) json_object_set_new(o, "omega", json_real(p->omega));
    if (p->kind == BALLOON_MAP_DOUBLE_HOPF) json_object_set_new(o, "omega2", json_real(p->omega2));
    json_object_set_new(o, "located", json_boolean(p->located));
    json_object_set_new(o, "resolution", json_real(p->resolution));
    json_array_append_new(points, o);
  }
  json_object_set_new(meta, "points", points);
  json_t *samples = json_array();
  size_t agree = 0;
  for (size_t i = 0; i < balloon_map_labels(m); i++) agree += balloon_map_label_agrees(balloon_map_label_at(m, i));
  for (size_t i = 0; i < balloon_map_samples(m); i++) {
    const balloon_map_sample *sm = balloon_map_sample_at(m, i);
    json_t *o = json_object();
    json_object_set_new(o, param, json_real(sm->q));
    json_object_set_new(o, "status", json_string(sm->status == BALLOON_OK ? "ok" : balloon_strerror(sm->status)));
    if (sm->status == BALLOON_OK) json_object_set_new(o, "end", json_string(balloon_trace_end_name(sm->end)));
    json_object_set_new(o, "rows", json_integer((json_int_t)sm->rows));
    json_object_set_new(o, "labels", json_integer((json_int_t)sm->labels));
    json_array_append_new(samples, o);
  }
  json_object_set_new(meta, "samples", samples);
  json_object_set_new(meta, "labels", json_integer((json_int_t)balloon_map_labels(m)));
  json_object_set_new(meta, "labels_checked_agree", json_integer((json_int_t)agree));
  json_object_set_new(meta, "seed_points", json_integer((json_int_t)balloon_trace_rows(balloon_map_seed(m))));
  json_object_set_new(meta, "rtol", json_real(rtol));
  json_object_set_new(meta, "seconds", json_real(balloon_map_seconds(m)));
  json_object_set_new(meta, "parameters", balloon_record_parameters(balloon_map_model(m)));
  return meta;
}

int balloon_record_map_labels_csv(const balloon_map *m, const char *param, FILE *fp)
{
  fprintf(fp, "sample,%s,sheet,delta0_from,delta0_to,rows,unstable,delta0,pe,check_unstable,check_resolved,agrees\n",
          param);
  for (size_t i = 0; i < balloon_map_labels(m); i++) {
    const balloon_map_label *l = balloon_map_label_at(m, i);
    fprintf(fp, "%zu,%.17g,%d,%.17g,%.17g,%zu,%d,%.17g,%.17g,%d,%d,%d\n", l->sample, l->q, l->sheet, l->delta0_from,
            l->delta0_to, l->rows, l->unstable, l->delta0, l->pe, l->check_unstable, l->check_resolved,
            balloon_map_label_agrees(l));
  }
  return ferror(fp) ? -1 : 0;
}

int balloon_record_map_regions_csv(const balloon_map *m, const char *param, FILE *fp)
{
  const balloon_map_spec *sp = balloon_map_spec_of(m);
  const double shift = BALLOON_MAP_SHEET_SHIFT * fabs(sp->to - sp->from);
  fprintf(fp, "%s,delta0,branch,stable,unstable_count,sheet,text\n", param);
  for (size_t i = 0; i < balloon_map_labels(m); i++) {
    const balloon_map_label *l = balloon_map_label_at(m, i);
    const double x = l->q + l->sheet * shift, y[3] = {l->delta0_from, 0.5 * (l->delta0_from + l->delta0_to), l->delta0_to};
    for (int k = 0; k < 3; k++) {
      fprintf(fp, "%.17g,%.17g,%zu,%d,%d,%d,", x, y[k], i, l->unstable == 0, l->unstable, l->sheet);
      if (k == 1 && fabs(l->delta0_to - l->delta0_from) >= BALLOON_MAP_TEXT_SPAN * fabs(sp->delta0_to - sp->delta0_from))
        fprintf(fp, "%d", l->unstable);   /* (on a stretch long enough to hold it) */
      fputc('\n', fp);
    }
  }
  return ferror(fp) ? -1 : 0;
}
