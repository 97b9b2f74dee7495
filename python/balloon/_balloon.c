/* _balloon.c — the Python module's C half: libballoon's objects behind
 * CPython's C API, numpy arrays out (python/balloon/__init__.py is the
 * face a user sees: names, defaults, checks and exceptions).
 *
 * Every call takes the configuration as a dict the Python half has
 * checked (cfg: the model and the accuracy; see solver_of), releases the
 * GIL while libballoon computes, and raises through the Python half's
 * error factory (set_error_factory) with the library's status, so each
 * status has its exception.  Records (a solution, a spectrum, special
 * points) come as libballoon's own JSON text (record.h): the same fields
 * and order as the command line's. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/balloon.h"
#include "balloon/find.h"
#include "balloon/folds.h"
#include "balloon/boundary.h"
#include "balloon/map.h"
#include "balloon/motion.h"
#include "balloon/settings.h"
#include "balloon/simulation.h"
#include "balloon/stability.h"
#include "balloon/trace.h"
#include "record.h"
#include "scene_file.h"
#include "shape_file.h"

/* ---- errors ------------------------------------------------------------------ */

static PyObject *error_factory;   /* f(status, message, info dict) -> exception instance */

/* Raise the exception for status, with message and info (a dict, stolen;
 * NULL: empty).  Always NULL. */
static PyObject *raise_status(int status, const char *message, PyObject *info)
{
  if (!info) info = PyDict_New();
  if (!info) return NULL;
  if (!error_factory) {
    PyErr_SetString(PyExc_RuntimeError, message);
    Py_DECREF(info);
    return NULL;
  }
  PyObject *exc = PyObject_CallFunction(error_factory, "isO", status, message, info);
  Py_DECREF(info);
  if (!exc) return NULL;
  PyErr_SetObject((PyObject *)Py_TYPE(exc), exc);
  Py_DECREF(exc);
  return NULL;
}

static PyObject *set_error_factory(PyObject *self, PyObject *f)
{
  (void)self;
  Py_XDECREF(error_factory);
  Py_INCREF(f);
  error_factory = f;
  Py_RETURN_NONE;
}

/* ---- reading the Python half's dicts ------------------------------------------- */

/* d[key] as a double / long; -1 with an exception when missing or of the wrong type */
static int get_double(PyObject *d, const char *key, double *out)
{
  PyObject *v = PyDict_GetItemString(d, key);
  if (!v) {
    PyErr_Format(PyExc_KeyError, "internal: '%s' missing", key);
    return -1;
  }
  *out = PyFloat_AsDouble(v);
  return (*out == -1.0 && PyErr_Occurred()) ? -1 : 0;
}

static int get_long(PyObject *d, const char *key, long *out)
{
  PyObject *v = PyDict_GetItemString(d, key);
  if (!v) {
    PyErr_Format(PyExc_KeyError, "internal: '%s' missing", key);
    return -1;
  }
  *out = PyLong_AsLong(v);
  return (*out == -1 && PyErr_Occurred()) ? -1 : 0;
}

static int get_int(PyObject *d, const char *key, int *out)
{
  long v;
  if (get_long(d, key, &v) != 0) return -1;
  *out = (int)v;
  return 0;
}

/* d[key] is None or absent: 0; a number: 1 with *out; -1 on error */
static int get_optional(PyObject *d, const char *key, double *out)
{
  PyObject *v = PyDict_GetItemString(d, key);
  if (!v || v == Py_None) return 0;
  *out = PyFloat_AsDouble(v);
  return (*out == -1.0 && PyErr_Occurred()) ? -1 : 1;
}

/* a shot (pe, alpha, beta, l0) */
static int get_shot(PyObject *v, balloon_shot *x)
{
  if (!PyArg_ParseTuple(v, "dddd", &x->pe, &x->alpha, &x->beta, &x->l0)) return -1;
  return 0;
}

/* The model and the solver of cfg: gamma, h, dn, b, Lambda (None: λ_e),
 * eyelet_radius, kind; rtol, atol, method, integrator, clock,
 * quadrature_nodes (the command line's cli_common_solver).  NULL with an
 * exception (ValueError naming the parameter, from balloon_model_check). */
static balloon_solver *solver_of(PyObject *cfg)
{
  if (!PyDict_Check(cfg)) {
    PyErr_SetString(PyExc_TypeError, "internal: cfg is a dict");
    return NULL;
  }
  balloon_model m;
  balloon_model_default(&m);
  double rtol, atol, Lambda;
  int kind, method, integrator, clock, nodes;
  if (get_double(cfg, "gamma", &m.gamma) || get_double(cfg, "h", &m.h) || get_double(cfg, "dn", &m.dn) ||
      get_double(cfg, "b", &m.b) || get_double(cfg, "eyelet_radius", &m.eyelet_radius) || get_int(cfg, "kind", &kind) ||
      get_double(cfg, "rtol", &rtol) || get_double(cfg, "atol", &atol) || get_int(cfg, "method", &method) ||
      get_int(cfg, "integrator", &integrator) || get_int(cfg, "clock", &clock) ||
      get_int(cfg, "quadrature_nodes", &nodes))
    return NULL;
  const int has_lambda = get_optional(cfg, "Lambda", &Lambda);
  if (has_lambda < 0) return NULL;
  m.lambda_mode = has_lambda ? BALLOON_LAMBDA_FIXED : BALLOON_LAMBDA_EYELET;
  if (has_lambda) m.Lambda = Lambda;
  m.kind = (balloon_kind)kind;
  const char *why;
  if (balloon_model_check(&m, &why) != BALLOON_OK) {
    raise_status(BALLOON_EINVAL, why, NULL);
    return NULL;
  }
  balloon_solver *s = balloon_solver_create(&m, (balloon_sens_method)method);
  if (!s) {
    PyErr_NoMemory();
    return NULL;
  }
  balloon_shooter *sh = balloon_solver_shooter(s);
  balloon_shooter_set_integrator(sh, (balloon_integrator)integrator);
  balloon_shooter_set_clock(sh, (balloon_clock)clock);
  balloon_shooter_set_quadrature_nodes(sh, nodes);
  if (balloon_solver_set_tolerances(s, rtol, atol, 0.0) != BALLOON_OK) {
    balloon_solver_free(s);
    raise_status(BALLOON_EINVAL, "rtol or atol out of range", NULL);
    return NULL;
  }
  return s;
}

/* JSON text (libballoon's record) as a Python str; the record freed */
static PyObject *record_str(json_t *j)
{
  char *text = balloon_record_text(j);
  json_decref(j);
  if (!text) return PyErr_NoMemory();
  PyObject *s = PyUnicode_FromString(text);
  free(text);
  return s;
}

/* what write(ctx, fp) writes, as a str (a FILE* into memory) */
static PyObject *text_written(int (*write)(void *ctx, FILE *fp), void *ctx)
{
  char *buf = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&buf, &len);
  if (!fp) return PyErr_NoMemory();
  const int rc = write(ctx, fp);
  fclose(fp);
  PyObject *text = rc == 0 && buf ? PyUnicode_FromStringAndSize(buf, (Py_ssize_t)len) : PyErr_NoMemory();
  free(buf);
  return text;
}

/* ---- solve ------------------------------------------------------------------- */

typedef struct {
  double *rows;             /* n × 7: s, x, y, z, r, lambda, p */
  size_t n, cap;
} shape_rows;

static int shape_row(void *ctx, const balloon_sample *smp)
{
  shape_rows *sr = ctx;
  if (sr->n == sr->cap) {
    const size_t cap = sr->cap ? 2 * sr->cap : 256;
    double *grown = realloc(sr->rows, sizeof(double) * 7 * cap);
    if (!grown) return -1;
    sr->rows = grown;
    sr->cap = cap;
  }
  double *r = sr->rows + 7 * sr->n++;
  r[0] = smp->s;
  r[1] = smp->r[0];
  r[2] = smp->r[1];
  r[3] = smp->r[2];
  r[4] = hypot(smp->r[0], smp->r[1]);
  r[5] = smp->lambda;
  r[6] = smp->p;
  return 0;
}

/* an n × cols array copied from data */
static PyObject *array_of(const double *data, npy_intp n, npy_intp cols)
{
  npy_intp dims[2] = {n, cols};
  PyObject *a = cols > 0 ? PyArray_SimpleNew(2, dims, NPY_DOUBLE) : PyArray_SimpleNew(1, dims, NPY_DOUBLE);
  if (!a) return NULL;
  if (n > 0) memcpy(PyArray_DATA((PyArrayObject *)a), data, sizeof(double) * (size_t)n * (size_t)(cols > 0 ? cols : 1));
  return a;
}

/* what a failed solve reached, for the exception */
static PyObject *reached_info(const balloon_model *m, const balloon_solution *sol)
{
  if (!sol) return PyDict_New();
  return Py_BuildValue("{s:d,s:i,s:d,s:d,s:d,s:d}", "residual", sol->residual, "newton_iterations",
                       sol->newton_iterations, "pe", sol->shot.pe, "l0", sol->shot.l0, "delta0",
                       balloon_delta0_of_l0(m, sol->shot.l0), "alpha", sol->shot.alpha);
}

/* A long search's interrupt hook (balloon_solver_set_interrupt): the GIL
 * taken a moment to run Python's signal handlers; Ctrl-C leaves its
 * KeyboardInterrupt set and stops the search. */
static int python_interrupt(void *ctx)
{
  (void)ctx;
  PyGILState_STATE g = PyGILState_Ensure();
  const int stop = PyErr_CheckSignals() != 0;
  PyGILState_Release(g);
  return stop;
}

/* solve(cfg, spec) -> [(record text, shape array), ...] */
static PyObject *py_solve(PyObject *self, PyObject *args)
{
  (void)self;
  PyObject *cfg, *spec_d;
  if (!PyArg_ParseTuple(args, "O!O!", &PyDict_Type, &cfg, &PyDict_Type, &spec_d)) return NULL;
  balloon_find_spec spec;
  int target_pe, all, crossings, shape_points, shooting, segments;
  double value, max_growth, l0_max, guess_delta0;
  if (get_int(spec_d, "target_pe", &target_pe) || get_double(spec_d, "value", &value) || get_int(spec_d, "all", &all) ||
      get_int(spec_d, "crossings", &crossings) || get_int(spec_d, "shape_points", &shape_points) ||
      get_int(spec_d, "shooting", &shooting) || get_int(spec_d, "segments", &segments) ||
      get_double(spec_d, "max_growth", &max_growth) || get_double(spec_d, "l0_max", &l0_max))
    return NULL;
  spec = target_pe ? balloon_find_pe(value) : balloon_find_l0(value);
  spec.all = all;
  spec.crossings = crossings;
  const int hg = get_optional(spec_d, "delta0_guess", &guess_delta0);
  if (hg < 0) return NULL;
  spec.has_delta0_guess = hg;
  spec.delta0_guess = hg ? guess_delta0 : 0.0;
  PyObject *guess = PyDict_GetItemString(spec_d, "guess");
  if (guess && guess != Py_None) {
    if (get_shot(guess, &spec.guess) != 0) return NULL;
    spec.has_guess = 1;
  }
  balloon_solver *s = solver_of(cfg);
  if (!s) return NULL;
  balloon_solver_set_shooting(s, (balloon_shooting)shooting, segments, max_growth);
  if (l0_max > 0.0) balloon_solver_set_l0_max(s, l0_max);
  balloon_solver_set_interrupt(s, python_interrupt, NULL);
  balloon_found found;
  int st;
  Py_BEGIN_ALLOW_THREADS
  st = balloon_find(s, &spec, &found);
  Py_END_ALLOW_THREADS
  PyObject *out = NULL;
  if (st == BALLOON_EINTERRUPTED && PyErr_Occurred()) goto done;   /* the KeyboardInterrupt */
  if (st != BALLOON_OK) {
    raise_status(st, balloon_strerror(st), reached_info(balloon_solver_model(s), found.solutions));
    goto done;
  }
  out = PyList_New(0);
  for (int k = 0; out && k < found.n; k++) {
    balloon_profile prof;
    shape_rows sr = {0};
    Py_BEGIN_ALLOW_THREADS
    st = balloon_profile_of(balloon_solver_shooter(s), balloon_solver_model(s), &found.solutions[k].shot, shape_points,
                            &prof, shape_row, &sr);
    Py_END_ALLOW_THREADS
    if (st != BALLOON_OK) {
      free(sr.rows);
      Py_CLEAR(out);
      raise_status(st, "the profile of the solution failed", NULL);
      break;
    }
    json_t *j = balloon_record_solution(s, &found.solutions[k], &prof, found.seconds, found.fallbacks);
    json_object_set_new(j, "error_estimate", balloon_record_error(&found.errors[k]));
    PyObject *text = record_str(j), *shape = array_of(sr.rows, (npy_intp)sr.n, 7);
    free(sr.rows);
    PyObject *item = text && shape ? PyTuple_Pack(2, text, shape) : NULL;
    Py_XDECREF(text);
    Py_XDECREF(shape);
    if (!item || PyList_Append(out, item) != 0) Py_CLEAR(out);
    Py_XDECREF(item);
  }
done:
  balloon_found_free(&found);
  balloon_solver_free(s);
  return out;
}

/* ---- stability ------------------------------------------------------------------ */

/* stability(cfg, shot, opts) -> (record text, [shape arrays] or None) */
static PyObject *py_stability(PyObject *self, PyObject *args)
{
  (void)self;
  PyObject *cfg, *shot_t, *od;
  if (!PyArg_ParseTuple(args, "O!OO!", &PyDict_Type, &cfg, &shot_t, &PyDict_Type, &od)) return NULL;
  balloon_shot shot;
  if (get_shot(shot_t, &shot) != 0) return NULL;
  balloon_stability_opts o = balloon_stability_resolved();
  int count, method, shapes;
  double window = NAN;
  if (get_int(od, "count", &count) || get_int(od, "points", &o.points) || get_double(od, "tol", &o.tol) ||
      get_int(od, "points_cap", &o.max_points) || get_int(od, "method", &method) || get_int(od, "shapes", &shapes))
    return NULL;
  if (get_optional(od, "window", &window) < 0) return NULL;
  o.method = (balloon_spectrum_method)method;
  o.shapes = shapes;
  balloon_solver *s = solver_of(cfg);
  if (!s) return NULL;
  balloon_mode *md = calloc((size_t)count, sizeof *md);
  if (!md) {
    balloon_solver_free(s);
    return PyErr_NoMemory();
  }
  balloon_spectrum_info in = {0};
  int st, ws = BALLOON_OK;
  json_t *j = NULL;
  Py_BEGIN_ALLOW_THREADS
  st = balloon_spectrum(s, &shot, &o, md, count, &in);
  if (st == BALLOON_OK) j = balloon_record_stability(s, &shot, &o, md, &in, window, &ws);
  Py_END_ALLOW_THREADS
  PyObject *out = NULL;
  if (st != BALLOON_OK) {
    raise_status(st, "no spectrum", NULL);
  } else {
    if (ws != BALLOON_OK) json_object_set_new(j, "window_status", json_string(balloon_strerror(ws)));
    PyObject *text = record_str(j), *modes = Py_None;
    Py_INCREF(Py_None);
    if (shapes) {
      Py_DECREF(modes);
      modes = PyList_New(0);
      for (int k = 0; modes && k < in.count; k++) {
        PyObject *a = array_of(md[k].shape, in.shape_points, 7);
        if (!a || PyList_Append(modes, a) != 0) Py_CLEAR(modes);
        Py_XDECREF(a);
      }
    }
    if (text && modes) out = PyTuple_Pack(2, text, modes);
    Py_XDECREF(text);
    Py_XDECREF(modes);
  }
  balloon_modes_free(md, in.count);
  free(md);
  balloon_solver_free(s);
  return out;
}

/* ---- trace ---------------------------------------------------------------------- */

typedef struct {
  PyObject_HEAD
  balloon_trace *t;
  int busy;                 /* a call is computing (another thread may not enter) */
  int started;
  int status;               /* the last iterate's */
} TraceObject;

static void trace_dealloc(TraceObject *self)
{
  balloon_trace_free(self->t);
  Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Trace(cfg, spec, opts) */
static int trace_init(TraceObject *self, PyObject *args, PyObject *kw)
{
  (void)kw;
  PyObject *cfg, *sd, *od;
  if (!PyArg_ParseTuple(args, "O!O!O!", &PyDict_Type, &cfg, &PyDict_Type, &sd, &PyDict_Type, &od)) return -1;
  if (self->t) {
    PyErr_SetString(PyExc_RuntimeError, "a Trace is made once");
    return -1;
  }
  balloon_trace_spec sp;
  memset(&sp, 0, sizeof sp);
  int axis, q, hold, start;
  double guess;
  if (get_int(sd, "axis", &axis) || get_int(sd, "q", &q) || get_double(sd, "from", &sp.from) ||
      get_double(sd, "to", &sp.to) || get_int(sd, "hold", &hold) || get_double(sd, "held", &sp.held) ||
      get_int(sd, "start", &start) || get_double(sd, "start_pe", &sp.start_pe))
    return -1;
  sp.axis = (balloon_trace_axis)axis;
  sp.q = (balloon_param)q;
  sp.hold = (balloon_fix)hold;
  sp.start = (balloon_trace_start)start;
  PyObject *shot = PyDict_GetItemString(sd, "shot");
  if (shot && shot != Py_None && get_shot(shot, &sp.shot) != 0) return -1;
  const int hg = get_optional(sd, "delta0_guess", &guess);
  if (hg < 0) return -1;
  sp.has_delta0_guess = hg;
  sp.delta0_guess = hg ? guess : 0.0;
  balloon_trace_opts o = balloon_trace_defaults();
  long max_points;
  if (get_double(od, "path_rtol", &o.path_rtol) || get_double(od, "h0", &o.h0) || get_double(od, "h_min", &o.h_min) ||
      get_double(od, "h_max", &o.h_max) || get_long(od, "max_points", &max_points) ||
      get_int(od, "switch_branches", &o.switch_branches) || get_int(od, "threads", &o.threads) ||
      get_int(od, "segments", &o.segments) || get_int(od, "stability", &o.stability) ||
      get_int(od, "stability_count", &o.stability_modes) || get_int(od, "stability_points", &o.stability_points) ||
      get_double(od, "stability_tol", &o.stability_tol) ||
      get_int(od, "stability_points_cap", &o.stability_max_points) || get_int(od, "criticality", &o.criticality))
    return -1;
  o.max_points = max_points;
  int given_h0, given_h_min, given_h_max;
  if (get_int(od, "given_h0", &given_h0) || get_int(od, "given_h_min", &given_h_min) ||
      get_int(od, "given_h_max", &given_h_max))
    return -1;
  if (balloon_trace_fit_steps(&o, given_h0, given_h_min, given_h_max) != BALLOON_OK) {
    raise_status(BALLOON_EINVAL, "h0: steps need h_min <= h0 <= h_max", NULL);
    return -1;
  }
  balloon_solver *s = solver_of(cfg);
  if (!s) return -1;
  int st = BALLOON_OK;
  const char *why = NULL;
  self->t = balloon_trace_create(s, &sp, &o, NULL, &st, &why);
  balloon_solver_free(s);
  if (!self->t) {
    if (st == BALLOON_EINVAL) raise_status(st, why ? why : "invalid", NULL);
    else PyErr_NoMemory();
    return -1;
  }
  return 0;
}

static int trace_enter(TraceObject *self)
{
  if (!self->t) {
    PyErr_SetString(PyExc_RuntimeError, "the Trace is not made");
    return -1;
  }
  if (self->busy) {
    PyErr_SetString(PyExc_RuntimeError, "this trace is computing in another thread");
    return -1;
  }
  self->busy = 1;
  return 0;
}

/* raise the failure of a trace's start or step */
static PyObject *trace_failure(TraceObject *self, int st, int starting)
{
  if (starting) return raise_status(st, "no starting balloon", NULL);
  double residual = NAN;
  const size_t row = balloon_trace_failed_row(self->t, &residual);
  return raise_status(st, st == BALLOON_ENOMEM ? "out of memory while tracing" : "a row could not be corrected",
                      Py_BuildValue("{s:n,s:d}", "row", (Py_ssize_t)row, "residual", residual));
}

/* step() -> True while there is more, False at the end (the first call finds the start) */
static PyObject *trace_step(TraceObject *self, PyObject *unused)
{
  (void)unused;
  if (trace_enter(self) != 0) return NULL;
  int st;
  const int starting = !self->started;
  Py_BEGIN_ALLOW_THREADS
  st = starting ? balloon_trace_start_run(self->t) : balloon_trace_iterate(self->t);
  Py_END_ALLOW_THREADS
  self->busy = 0;
  self->status = st;
  if (starting && st == BALLOON_OK) {
    self->started = 1;
    Py_RETURN_TRUE;
  }
  if (st == CONT_CONTINUE) Py_RETURN_TRUE;
  if (st == BALLOON_OK) Py_RETURN_FALSE;
  return trace_failure(self, st, starting);
}

static PyObject *trace_nrows(TraceObject *self, PyObject *unused)
{
  (void)unused;
  return PyLong_FromSize_t(self->t ? balloon_trace_rows(self->t) : 0);
}

/* the columns of branch.csv */
enum { TRACE_COLUMNS = 23 };
static const char *const trace_columns[TRACE_COLUMNS] = {
  "branch", "delta0", "pe", "lambda_e", "l0", "l1", "alpha", "beta", "r_max", "lambda_max", "axis_crossings",
  "newton_iterations", "pe_error", "lambda_min", "delta1", "q", "stable", "unstable_count", "max_re", "omega",
  "unresolved", "leading_mode", "stability_failed"};

static double column_value(const balloon_trace_row *r, int c)
{
  const balloon_row_stability *s = &r->stability;
  const int failed = s->unstable < 0;
  switch (c) {
  case 0: return r->branch;
  case 1: return r->delta0;
  case 2: return r->pe;
  case 3: return r->lambda_e;
  case 4: return r->l0;
  case 5: return r->l1;
  case 6: return r->alpha;
  case 7: return r->beta;
  case 8: return r->r_max;
  case 9: return r->lambda_max;
  case 10: return r->axis_crossings;
  case 11: return r->newton_iterations;
  case 12: return r->pe_error;
  case 13: return r->lambda_min;
  case 14: return r->delta1;
  case 15: return r->q;
  case 16: return failed ? NAN : s->stable;
  case 17: return s->unstable;
  case 18: return failed ? NAN : s->max_re;
  case 19: return failed ? NAN : s->omega;
  case 20: return failed ? NAN : s->unresolved;
  case 21: return failed ? -1 : (double)s->kind;
  default: return failed;
  }
}

/* columns(first) -> dict of arrays over rows first.. (the C structs read
 * straight into numpy, no Python object per row) */
static PyObject *trace_columns_of(TraceObject *self, PyObject *args)
{
  Py_ssize_t first = 0;
  if (!PyArg_ParseTuple(args, "|n", &first)) return NULL;
  const size_t n = self->t ? balloon_trace_rows(self->t) : 0;
  if (first < 0 || (size_t)first > n) first = (Py_ssize_t)n;
  const npy_intp m = (npy_intp)(n - (size_t)first);
  PyObject *d = PyDict_New();
  for (int c = 0; d && c < TRACE_COLUMNS; c++) {
    PyObject *a = PyArray_SimpleNew(1, (npy_intp[]){m}, NPY_DOUBLE);
    if (!a) {
      Py_CLEAR(d);
      break;
    }
    double *v = PyArray_DATA((PyArrayObject *)a);
    for (npy_intp i = 0; i < m; i++) v[i] = column_value(balloon_trace_row_at(self->t, (size_t)first + (size_t)i), c);
    if (PyDict_SetItemString(d, trace_columns[c], a) != 0) Py_CLEAR(d);
    Py_DECREF(a);
  }
  return d;
}

static PyObject *trace_specials(TraceObject *self, PyObject *unused)
{
  (void)unused;
  if (!self->t) Py_RETURN_NONE;
  return record_str(balloon_record_specials(self->t));
}

/* run_record() -> run.json's text; branch_csv() -> branch.csv's (libballoon's records) */
static PyObject *trace_run_record(TraceObject *self, PyObject *unused)
{
  (void)unused;
  if (!self->t) Py_RETURN_NONE;
  return record_str(balloon_record_trace_run(self->t));
}

static int write_branch_csv(void *t, FILE *fp) { return balloon_record_branch_csv(t, fp); }

static PyObject *trace_branch_csv(TraceObject *self, PyObject *unused)
{
  (void)unused;
  if (!self->t) Py_RETURN_NONE;
  return text_written(write_branch_csv, self->t);
}

/* info() -> dict: end, complete, reached, param, dropped, cost, stable intervals */
static PyObject *trace_info(TraceObject *self, PyObject *unused)
{
  (void)unused;
  if (!self->t) Py_RETURN_NONE;
  const balloon_trace *t = self->t;
  const balloon_trace_end end = balloon_trace_end_of(t);
  const balloon_trace_cost c = balloon_trace_cost_of(t);
  PyObject *cost = Py_BuildValue(
    "{s:d,s:d,s:d,s:d,s:d,s:l,s:l,s:l,s:l,s:l,s:d,s:l,s:l,s:d,s:d}", "seconds", c.seconds, "start_seconds",
    c.start_seconds, "path_seconds", c.path_seconds, "fold_seconds", c.fold_seconds, "rows_seconds", c.rows_seconds,
    "evaluations", c.evaluations, "shots", c.shots, "steps", c.steps, "refine_evaluations", c.refine_evaluations,
    "refine_shots", c.refine_shots, "stability_seconds", c.stability_seconds, "stability_failed", c.stability_failed,
    "stability_noise", c.stability_noise, "path_rtol", c.path_rtol, "lost_path_rtol", c.lost_path_rtol);
  const size_t ni = balloon_trace_stable_intervals(t, NULL, 0);
  balloon_stable_interval *iv = ni ? calloc(ni, sizeof *iv) : NULL;
  PyObject *ivs = PyList_New(0);
  if (iv) balloon_trace_stable_intervals(t, iv, ni);
  for (size_t k = 0; iv && ivs && k < ni; k++) {
    PyObject *e = Py_BuildValue("{s:d,s:d,s:d,s:d,s:d,s:d,s:O,s:O,s:n}", "from", iv[k].from, "to", iv[k].to,
                                "delta0_from", iv[k].delta0_from, "delta0_to", iv[k].delta0_to, "pe_from",
                                iv[k].pe_from, "pe_to", iv[k].pe_to, "from_change",
                                iv[k].from_change ? Py_True : Py_False, "to_change",
                                iv[k].to_change ? Py_True : Py_False, "rows", (Py_ssize_t)iv[k].rows);
    if (!e || PyList_Append(ivs, e) != 0) Py_CLEAR(ivs);
    Py_XDECREF(e);
  }
  free(iv);
  PyObject *dropped = PyList_New(0);
  for (size_t k = 0; dropped && k < balloon_trace_dropped(t); k++) {
    const balloon_trace_special *d = balloon_trace_dropped_at(t, k);
    PyObject *e = Py_BuildValue("{s:s,s:s,s:d}", "type", balloon_special_type_name(d->type), "parameter",
                                d->parameter, "pe", d->pe);
    if (!e || PyList_Append(dropped, e) != 0) Py_CLEAR(dropped);
    Py_XDECREF(e);
  }
  if (!cost || !ivs || !dropped) {
    Py_XDECREF(cost);
    Py_XDECREF(ivs);
    Py_XDECREF(dropped);
    return NULL;
  }
  return Py_BuildValue("{s:s,s:O,s:d,s:d,s:d,s:s,s:N,s:N,s:N}", "end", balloon_trace_end_name(end), "complete",
                       balloon_trace_end_complete(end) ? Py_True : Py_False, "reached", balloon_trace_reached(t),
                       "reached_pe", balloon_trace_reached_pe(t), "last_residual", balloon_trace_last_residual(t),
                       "param", balloon_trace_param_name(t), "cost", cost, "stable", ivs, "dropped", dropped);
}

static PyMethodDef trace_methods[] = {
  {"step", (PyCFunction)trace_step, METH_NOARGS, "start, or one step: True while there is more"},
  {"nrows", (PyCFunction)trace_nrows, METH_NOARGS, "rows so far"},
  {"columns", (PyCFunction)trace_columns_of, METH_VARARGS, "branch.csv's columns from row first on, as arrays"},
  {"specials", (PyCFunction)trace_specials, METH_NOARGS, "special.json's text"},
  {"info", (PyCFunction)trace_info, METH_NOARGS, "the end, the cost and the stable stretches"},
  {"run_record", (PyCFunction)trace_run_record, METH_NOARGS, "run.json's text"},
  {"branch_csv", (PyCFunction)trace_branch_csv, METH_NOARGS, "branch.csv's text"},
  {NULL, NULL, 0, NULL},
};

static PyTypeObject TraceType = {
  PyVarObject_HEAD_INIT(NULL, 0)
  .tp_name = "balloon._balloon.Trace",
  .tp_basicsize = sizeof(TraceObject),
  .tp_dealloc = (destructor)trace_dealloc,
  .tp_flags = Py_TPFLAGS_DEFAULT,
  .tp_doc = "libballoon's trace object (balloon_trace_*): use balloon.trace",
  .tp_methods = trace_methods,
  .tp_init = (initproc)trace_init,
  .tp_new = PyType_GenericNew,
};

/* ---- folds ----------------------------------------------------------------------- */

/* folds(cfg, spec) -> (rows array (n × 8: q, delta0, pe, lambda_e, l0, alpha, beta, error), end, why) */
static PyObject *py_folds(PyObject *self, PyObject *args)
{
  (void)self;
  PyObject *cfg, *sd;
  if (!PyArg_ParseTuple(args, "O!O!", &PyDict_Type, &cfg, &PyDict_Type, &sd)) return NULL;
  int fold, q, start;
  double from, to, start_delta0, start_pe, guess;
  long max_steps;
  if (get_int(sd, "fold", &fold) || get_int(sd, "q", &q) || get_double(sd, "from", &from) ||
      get_double(sd, "to", &to) || get_int(sd, "start", &start) || get_double(sd, "start_delta0", &start_delta0) ||
      get_double(sd, "start_pe", &start_pe) || get_long(sd, "max_steps", &max_steps))
    return NULL;
  balloon_folds_spec sp = balloon_folds_spec_default((balloon_fold_kind)fold, (balloon_param)q, from, to);
  sp.start = (balloon_folds_start)start;
  sp.start_delta0 = start_delta0;
  sp.start_pe = start_pe;
  const int hg = get_optional(sd, "delta0_guess", &guess);
  if (hg < 0) return NULL;
  sp.has_delta0_guess = hg;
  sp.delta0_guess = hg ? guess : 0.0;
  PyObject *shot = PyDict_GetItemString(sd, "shot");
  if (shot && shot != Py_None && get_shot(shot, &sp.shot) != 0) return NULL;
  balloon_folds_opts o = balloon_folds_defaults();
  o.max_steps = max_steps;
  balloon_solver *s = solver_of(cfg);
  if (!s) return NULL;
  int st = BALLOON_OK;
  const char *why = NULL;
  balloon_folds *f = balloon_folds_create(s, &sp, &o, &st, &why);
  balloon_solver_free(s);
  if (!f) return st == BALLOON_EINVAL ? raise_status(st, why ? why : "invalid", NULL) : PyErr_NoMemory();
  Py_BEGIN_ALLOW_THREADS
  st = balloon_folds_run(f);
  Py_END_ALLOW_THREADS
  PyObject *out = NULL;
  const balloon_folds_end end = balloon_folds_end_of(f);
  if (st != BALLOON_OK && balloon_folds_rows(f) == 0) {
    raise_status(st, end == BALLOON_FOLDS_END_NO_START ? "no first fold" : "the fold curve failed",
                 Py_BuildValue("{s:i}", "stage", (int)balloon_folds_why_of(f)));
  } else {
    const size_t n = balloon_folds_rows(f);
    double *rows = malloc(sizeof(double) * 8 * (n ? n : 1));
    for (size_t i = 0; rows && i < n; i++) {
      const balloon_fold_row *r = balloon_folds_row_at(f, i);
      const double v[8] = {r->q, r->delta0, r->pe, r->lambda_e, r->l0, r->alpha, r->beta, r->error};
      memcpy(rows + 8 * i, v, sizeof v);
    }
    PyObject *a = rows ? array_of(rows, (npy_intp)n, 8) : PyErr_NoMemory();
    free(rows);
    if (a) out = Py_BuildValue("(Nii)", a, (int)end, st);
  }
  balloon_folds_free(f);
  return out;
}

/* boundary(cfg, spec) -> (rows array (n × 13: q, delta0, pe, lambda_e, l0, alpha, beta, omega, error,
 * q_error, lyapunov, lyapunov_error, others_unstable), end, status, why, points of codimension two): a
 * Hopf point's stability boundary (balloon_boundary) */
static PyObject *py_boundary(PyObject *self, PyObject *args)
{
  (void)self;
  PyObject *cfg, *sd;
  if (!PyArg_ParseTuple(args, "O!O!", &PyDict_Type, &cfg, &PyDict_Type, &sd)) return NULL;
  int q;
  balloon_boundary_spec sp;
  balloon_boundary_opts o = balloon_boundary_defaults();
  if (get_int(sd, "q", &q) || get_double(sd, "from", &sp.from) || get_double(sd, "to", &sp.to) ||
      get_double(sd, "omega", &sp.omega) || get_long(sd, "max_steps", &o.max_steps) ||
      get_double(sd, "max_step", &o.max_step) || get_int(sd, "krein", &sp.krein) ||
      get_shot(PyDict_GetItemString(sd, "shot"), &sp.shot) != 0)
    return NULL;
  sp.q = (balloon_param)q;
  balloon_solver *s = solver_of(cfg);
  if (!s) return NULL;
  int st = BALLOON_OK;
  const char *why = NULL;
  balloon_boundary *b = balloon_boundary_create(s, &sp, &o, &st, &why);
  balloon_solver_free(s);
  if (!b) return st == BALLOON_EINVAL ? raise_status(st, why ? why : "invalid", NULL) : PyErr_NoMemory();
  Py_BEGIN_ALLOW_THREADS
  st = balloon_boundary_run(b);
  Py_END_ALLOW_THREADS
  PyObject *out = NULL;
  const size_t n = balloon_boundary_rows(b);
  if (n == 0) {
    raise_status(st != BALLOON_OK ? st : BALLOON_ENOTFOUND, balloon_boundary_why(b), NULL);
  } else {
    double *rows = malloc(sizeof(double) * 13 * n);
    for (size_t i = 0; rows && i < n; i++) {
      const balloon_boundary_row *r = balloon_boundary_row_at(b, i);
      const balloon_criticality *c = &r->criticality;
      const int has = r->criticality_status == BALLOON_OK && c->kind != BALLOON_CRITICALITY_NONSMOOTH;
      const double v[13] = {r->q, r->delta0, r->pe, r->lambda_e, r->l0, r->alpha, r->beta, r->omega, r->error, r->q_error,
                            has ? c->lyapunov : NAN, has ? c->error : NAN,
                            r->others_unstable >= -1 ? r->others_unstable : NAN};
      memcpy(rows + 13 * i, v, sizeof v);
    }
    PyObject *a = rows ? array_of(rows, (npy_intp)n, 13) : PyErr_NoMemory();
    free(rows);
    PyObject *gh = a ? PyList_New(0) : NULL;   /* (q, delta0, pe, omega, row, resolution, located, type, omega2) */
    for (size_t k = 0; gh && k < balloon_boundary_points(b); k++) {
      const balloon_boundary_point *g = balloon_boundary_point_at(b, k);
      PyObject *t = Py_BuildValue("(ddddndOsd)", g->q, g->delta0, g->pe, g->omega, (Py_ssize_t)g->row, g->resolution,
                                  g->located ? Py_True : Py_False, balloon_boundary_point_kind_name(g->kind), g->omega2);
      if (!t || PyList_Append(gh, t) != 0) Py_CLEAR(gh);
      Py_XDECREF(t);
    }
    if (a && gh) out = Py_BuildValue("(NiisN)", a, (int)balloon_boundary_end_of(b), st, balloon_boundary_why(b), gh);
    else Py_XDECREF(a);
  }
  balloon_boundary_free(b);
  return out;
}

/* map(cfg, spec) -> (rows array (n × 6: curve, q, delta0, pe, omega, error), run): balloon_map; run its
 * run.json as the command line writes it (libballoon's record: the curves and the points of codimension two) */
static PyObject *py_map(PyObject *self, PyObject *args)
{
  (void)self;
  PyObject *cfg, *sd;
  const char *param;
  if (!PyArg_ParseTuple(args, "O!O!s", &PyDict_Type, &cfg, &PyDict_Type, &sd, &param)) return NULL;
  int q;
  balloon_map_spec sp;
  balloon_map_opts o = balloon_map_defaults();
  if (get_int(sd, "q", &q) || get_double(sd, "from", &sp.from) || get_double(sd, "to", &sp.to) ||
      get_double(sd, "seed", &sp.seed) || get_double(sd, "delta0_from", &sp.delta0_from) ||
      get_double(sd, "delta0_to", &sp.delta0_to) || get_long(sd, "max_steps", &o.max_steps) ||
      get_double(sd, "max_step", &o.max_step) || get_int(sd, "samples", &o.samples))
    return NULL;
  sp.q = (balloon_param)q;
  balloon_solver *s = solver_of(cfg);
  if (!s) return NULL;
  const double rtol = balloon_solver_rtol(s);
  int st = BALLOON_OK;
  const char *why = NULL;
  balloon_map *m = balloon_map_create(s, &sp, &o, &st, &why);
  balloon_solver_free(s);
  if (!m) return st == BALLOON_EINVAL ? raise_status(st, why ? why : "invalid", NULL) : PyErr_NoMemory();
  Py_BEGIN_ALLOW_THREADS
  st = balloon_map_run(m);
  Py_END_ALLOW_THREADS
  PyObject *out = NULL;
  if (st != BALLOON_OK) {
    raise_status(st, "the seed curve", NULL);
  } else {
    const size_t n = balloon_map_rows(m);
    double *rows = malloc(sizeof(double) * 6 * (n ? n : 1));
    for (size_t i = 0; rows && i < n; i++) {
      const balloon_map_row *r = balloon_map_row_at(m, i);
      const double v[6] = {(double)r->curve, r->q, r->delta0, r->pe, r->omega, r->error};
      memcpy(rows + 6 * i, v, sizeof v);
    }
    PyObject *a = rows ? array_of(rows, (npy_intp)n, 6) : PyErr_NoMemory();
    free(rows);
    PyObject *run = a ? record_str(balloon_record_map_run(m, param, rtol)) : NULL;
    const size_t nl = balloon_map_labels(m);   /* map-labels.csv's columns */
    double *lab = malloc(sizeof(double) * 12 * (nl ? nl : 1));
    for (size_t i = 0; lab && i < nl; i++) {
      const balloon_map_label *l = balloon_map_label_at(m, i);
      const double v[12] = {(double)l->sample, l->q, l->sheet, l->delta0_from, l->delta0_to, (double)l->rows,
                            l->unstable, l->delta0, l->pe, l->check_unstable, l->check_resolved,
                            balloon_map_label_agrees(l)};
      memcpy(lab + 12 * i, v, sizeof v);
    }
    PyObject *la = a && run ? (lab ? array_of(lab, (npy_intp)nl, 12) : PyErr_NoMemory()) : NULL;
    free(lab);
    if (a && run && la) out = Py_BuildValue("(NNN)", a, run, la);
    else {
      Py_XDECREF(a);
      Py_XDECREF(run);
    }
  }
  balloon_map_free(m);
  return out;
}

/* ---- simulate -------------------------------------------------------------------- */

typedef struct {
  PyObject_HEAD
  balloon_simulation *sim;
  balloon_solver *s;
  double *shape[7];         /* the disturbance shape's arrays: s, dx, dy, dz, vx, vy, vz (the spec points at them) */
  double *series, *snaps, *snap_t;   /* the rows and snapshots so far */
  long nseries, nsnap, cap_series, cap_snap;
  int busy;
} SimulationObject;

static void simulation_dealloc(SimulationObject *self)
{
  balloon_simulation_free(self->sim);
  balloon_solver_free(self->s);
  for (int c = 0; c < 7; c++) free(self->shape[c]);
  free(self->series);
  free(self->snaps);
  free(self->snap_t);
  Py_TYPE(self)->tp_free((PyObject *)self);
}

static int get_array(PyObject *d, const char *key, size_t *n, double **out)
{
  PyObject *v = PyDict_GetItemString(d, key);
  *out = NULL;
  if (!v || v == Py_None) return 0;
  PyArrayObject *a = (PyArrayObject *)PyArray_FROMANY(v, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
  if (!a) return -1;
  *n = (size_t)PyArray_DIM(a, 0);
  *out = malloc(sizeof(double) * (*n ? *n : 1));
  if (*out) memcpy(*out, PyArray_DATA(a), sizeof(double) * *n);
  Py_DECREF(a);
  if (!*out) PyErr_NoMemory();
  return *out ? 0 : -1;
}

/* the spec from the Python half's dict; the shape's arrays kept in self */
static int simulation_spec_of(SimulationObject *self, PyObject *od, balloon_simulation_spec *sp)
{
  *sp = balloon_simulation_defaults();
  balloon_motion_opts *mo = &sp->motion;
  int solver;
  if (get_int(od, "nodes", &mo->elements) || get_double(od, "motion_rtol", &mo->rtol) ||
      get_double(od, "motion_atol", &mo->atol) || get_int(od, "solver", &solver) ||
      get_int(od, "history", &mo->history) || get_int(od, "events", &mo->events) || get_int(od, "ramp_h", &mo->ramp_h) ||
      get_int(od, "ramp_l0", &mo->ramp_l0) || get_double(od, "h_to", &mo->h_to) || get_double(od, "l0_to", &mo->l0_to) ||
      get_double(od, "ramp_time", &mo->ramp_time) || get_double(od, "turns", &sp->turns) ||
      get_double(od, "disturb", &sp->amplitude) || get_long(od, "samples", &sp->samples) ||
      get_long(od, "snapshots", &sp->snapshots) || get_int(od, "disturb_mode", &sp->mode))
    return -1;
  mo->solver = (balloon_motion_solver)solver;
  static const char *const cols[7] = {"shape_s", "dx", "dy", "dz", "vx", "vy", "vz"};
  for (int c = 0; c < 7; c++) {
    size_t n = 0;
    if (get_array(od, cols[c], &n, &self->shape[c]) != 0) return -1;
    if (c == 0) sp->shape_n = n;
    else if (self->shape[c] && n != sp->shape_n) {
      PyErr_Format(PyExc_ValueError, "disturb_shape: column %s has %zu values, s has %zu", cols[c], n, sp->shape_n);
      return -1;
    }
  }
  sp->shape_s = self->shape[0];
  for (int c = 0; c < 6; c++) sp->shape_cols[c] = self->shape[c + 1];
  return 0;
}

/* Simulation(cfg, shot, opts): the discrete string at the balloon, disturbed */
static int simulation_init(SimulationObject *self, PyObject *args, PyObject *kw)
{
  (void)kw;
  PyObject *cfg, *shot_t, *od;
  if (!PyArg_ParseTuple(args, "O!OO!", &PyDict_Type, &cfg, &shot_t, &PyDict_Type, &od)) return -1;
  if (self->sim) {
    PyErr_SetString(PyExc_RuntimeError, "a Simulation is made once");
    return -1;
  }
  balloon_shot shot;
  balloon_simulation_spec sp;
  if (get_shot(shot_t, &shot) != 0 || simulation_spec_of(self, od, &sp) != 0) return -1;
  if (!(self->s = solver_of(cfg))) return -1;
  int st = BALLOON_OK;
  const char *why = NULL;
  Py_BEGIN_ALLOW_THREADS
  self->sim = balloon_simulation_create(self->s, &shot, &sp, &st);
  if (self->sim) st = balloon_simulation_disturb(self->sim, &why);
  Py_END_ALLOW_THREADS
  if (st != BALLOON_OK) {
    raise_status(st, why ? why : !self->sim ? "the discrete string" : "the disturbance", NULL);
    return -1;
  }
  return 0;
}

/* the row just made (and its snapshot when due) kept */
static int simulation_keep(SimulationObject *self)
{
  const int n = balloon_simulation_nodes(self->sim);
  if (self->nseries == self->cap_series) {
    const long cap = self->cap_series ? 2 * self->cap_series : 256;
    double *g = realloc(self->series, sizeof(double) * BALLOON_SERIES_COLUMNS * (size_t)cap);
    if (!g) return -1;
    self->series = g;
    self->cap_series = cap;
  }
  balloon_simulation_series(self->sim, self->series + BALLOON_SERIES_COLUMNS * self->nseries++);
  if (!balloon_simulation_snapshot_due(self->sim)) return 0;
  if (self->nsnap == self->cap_snap) {
    const long cap = self->cap_snap ? 2 * self->cap_snap : 16;
    double *g = realloc(self->snaps, sizeof(double) * BALLOON_SNAPSHOT_COLUMNS * (size_t)n * (size_t)cap);
    double *t = g ? realloc(self->snap_t, sizeof(double) * (size_t)cap) : NULL;
    if (g) self->snaps = g;
    if (!t) return -1;
    self->snap_t = t;
    self->cap_snap = cap;
  }
  balloon_simulation_snapshot(self->sim, self->snaps + (size_t)BALLOON_SNAPSHOT_COLUMNS * (size_t)n * (size_t)self->nsnap);
  self->snap_t[self->nsnap++] = balloon_simulation_info(self->sim)->t;
  return 0;
}

/* run() -> dict: series (rows × 13), snapshot_t, snapshots (k × nodes × 8), events, and what the run found;
 * Ctrl-C stops it between rows (KeyboardInterrupt) */
static PyObject *simulation_run(SimulationObject *self, PyObject *unused)
{
  (void)unused;
  if (!self->sim || self->busy || self->nseries) {
    PyErr_SetString(PyExc_RuntimeError, "a Simulation runs once, in one thread");
    return NULL;
  }
  self->busy = 1;
  int st = BALLOON_OK;
  if (simulation_keep(self) != 0) goto nomem;
  while (balloon_simulation_row(self->sim) < balloon_simulation_rows(self->sim)) {
    Py_BEGIN_ALLOW_THREADS
    st = balloon_simulation_step(self->sim);
    Py_END_ALLOW_THREADS
    if (st == BALLOON_EINTEGRATE) break;
    if (simulation_keep(self) != 0) goto nomem;
    if (PyErr_CheckSignals() != 0) {
      self->busy = 0;
      return NULL;
    }
  }
  self->busy = 0;
  balloon_motion *mo = balloon_simulation_motion(self->sim);
  const balloon_motion_info *in = balloon_simulation_info(self->sim);
  const int n = balloon_simulation_nodes(self->sim);
  PyObject *events = PyList_New(0);
  for (int k = 0; events && k < balloon_motion_event_count(mo); k++) {
    const balloon_motion_event *ev = balloon_motion_event_at(mo, k);
    PyObject *e = Py_BuildValue("{s:s,s:d,s:O,s:d,s:d,s:(ddd),s:i,s:i}", "kind", balloon_motion_event_kind_name(ev->kind),
                                "t", ev->t, "located", ev->located ? Py_True : Py_False, "t_from", ev->t_from, "s",
                                ev->s, "r", ev->r[0], ev->r[1], ev->r[2], "loops_before", ev->loops_before,
                                "loops_after", ev->loops_after);
    if (!e || PyList_Append(events, e) != 0) Py_CLEAR(events);
    Py_XDECREF(e);
  }
  npy_intp sdims[3] = {self->nsnap, n, BALLOON_SNAPSHOT_COLUMNS};
  PyObject *snap_a = PyArray_SimpleNew(3, sdims, NPY_DOUBLE);
  if (snap_a)
    memcpy(PyArray_DATA((PyArrayObject *)snap_a), self->snaps,
           sizeof(double) * BALLOON_SNAPSHOT_COLUMNS * (size_t)n * (size_t)self->nsnap);
  PyObject *series_a = array_of(self->series, self->nseries, BALLOON_SERIES_COLUMNS);
  PyObject *t_a = array_of(self->snap_t, self->nsnap, 0);
  double re, im;
  balloon_simulation_mode_sigma(self->sim, &re, &im);
  if (events && snap_a && series_a && t_a)
    return Py_BuildValue("{s:N,s:N,s:N,s:N,s:d,s:O,s:d,s:d,s:d,s:l,s:l,s:i,s:s}", "series", series_a, "snapshot_t", t_a,
                         "snapshots", snap_a, "events", events, "energy_start",
                         balloon_simulation_energy_start(self->sim), "complete",
                         balloon_simulation_complete(self->sim) ? Py_True : Py_False, "mode_re", re, "mode_im", im,
                         "Lambda", balloon_motion_Lambda(mo, 0), "steps", in->steps, "jacobians", in->jacobians,
                         "elements", balloon_simulation_spec_of(self->sim)->motion.elements, "failure",
                         st == BALLOON_EINTEGRATE ? balloon_strerror(st) : "");
  Py_XDECREF(events);
  Py_XDECREF(snap_a);
  Py_XDECREF(series_a);
  Py_XDECREF(t_a);
  return NULL;
nomem:
  self->busy = 0;
  return PyErr_NoMemory();
}

static int write_series(void *ctx, FILE *fp)
{
  SimulationObject *self = ctx;
  balloon_record_series_header(fp);
  for (long k = 0; k < self->nseries; k++) balloon_record_series_row(fp, self->series + BALLOON_SERIES_COLUMNS * k);
  return ferror(fp) ? -1 : 0;
}

static int write_snapshots(void *ctx, FILE *fp)
{
  SimulationObject *self = ctx;
  const int n = balloon_simulation_nodes(self->sim);
  balloon_record_snapshots_header(fp);
  for (long k = 0; k < self->nsnap; k++)
    balloon_record_snapshot_rows(fp, self->snap_t[k], n, self->snaps + (size_t)BALLOON_SNAPSHOT_COLUMNS * (size_t)n * (size_t)k);
  return ferror(fp) ? -1 : 0;
}

static int write_events_csv(void *ctx, FILE *fp)
{
  return balloon_record_events_csv(balloon_simulation_motion(((SimulationObject *)ctx)->sim), fp);
}

/* files() -> (series.csv, snapshots.csv, events.csv) as `balloon simulate` writes them */
static PyObject *simulation_files(SimulationObject *self, PyObject *unused)
{
  (void)unused;
  if (!self->sim) Py_RETURN_NONE;
  return Py_BuildValue("(NNN)", text_written(write_series, self), text_written(write_snapshots, self),
                       text_written(write_events_csv, self));
}

/* run_record(seconds) -> run.json's text without its "start" (the Python half adds the Solution's) */
static PyObject *simulation_run_record(SimulationObject *self, PyObject *args)
{
  double seconds;
  if (!PyArg_ParseTuple(args, "d", &seconds)) return NULL;
  if (!self->sim) Py_RETURN_NONE;
  return record_str(balloon_record_simulation_run(self->sim, self->s, NULL, NULL, seconds));
}

static PyMethodDef simulation_methods[] = {
  {"run", (PyCFunction)simulation_run, METH_NOARGS, "integrate to the end: the series and snapshots"},
  {"files", (PyCFunction)simulation_files, METH_NOARGS, "series.csv, snapshots.csv, events.csv"},
  {"run_record", (PyCFunction)simulation_run_record, METH_VARARGS, "run.json's text, without the start"},
  {NULL, NULL, 0, NULL},
};

static PyTypeObject SimulationType = {
  PyVarObject_HEAD_INIT(NULL, 0)
  .tp_name = "balloon._balloon.Simulation",
  .tp_basicsize = sizeof(SimulationObject),
  .tp_dealloc = (destructor)simulation_dealloc,
  .tp_flags = Py_TPFLAGS_DEFAULT,
  .tp_doc = "libballoon's simulation object (balloon_simulation_*): use balloon.simulate",
  .tp_methods = simulation_methods,
  .tp_init = (initproc)simulation_init,
  .tp_new = PyType_GenericNew,
};

/* ---- scenes ---------------------------------------------------------------------- */

static PyObject *kv_list(const scene_kv *kv, int n)
{
  PyObject *l = PyList_New(0);
  for (int k = 0; l && k < n; k++) {
    PyObject *e = Py_BuildValue("(ssi)", kv[k].key, kv[k].value, kv[k].line);
    if (!e || PyList_Append(l, e) != 0) Py_CLEAR(l);
    Py_XDECREF(e);
  }
  return l;
}

/* scene(path) -> dict: the scene file read by libballoon's reader (its
 * checks and messages: InvalidError "FILE:LINE: ...") */
static PyObject *py_scene(PyObject *self, PyObject *args)
{
  (void)self;
  const char *path;
  if (!PyArg_ParseTuple(args, "s", &path)) return NULL;
  scene *sc = malloc(sizeof *sc);
  if (!sc) return PyErr_NoMemory();
  char err[1400];
  int rc;
  Py_BEGIN_ALLOW_THREADS
  rc = balloon_scene_load(path, sc, err, sizeof err);
  Py_END_ALLOW_THREADS
  if (rc != 0) {
    free(sc);
    return raise_status(BALLOON_EINVAL, err, NULL);
  }
  PyObject *curves = PyList_New(0);
  for (int k = 0; curves && k < sc->ncurves; k++) {
    const scene_curve *c = &sc->curves[k];
    PyObject *e = Py_BuildValue("{s:s,s:s,s:i,s:N}", "name", c->name, "label", c->label, "line", c->line, "keys",
                                kv_list(c->kv, c->nkv));
    if (!e || PyList_Append(curves, e) != 0) Py_CLEAR(curves);
    Py_XDECREF(e);
  }
  PyObject *out = curves ? Py_BuildValue("{s:s,s:s,s:s,s:s,s:s,s:s,s:s,s:s,s:s,s:O,s:N,s:N}", "path", sc->path,
                                         "name", sc->name, "title", sc->title, "kind", balloon_scene_kind_name(sc->kind),
                                         "command", balloon_scene_command(sc), "x", sc->x, "y", sc->y, "xlim", sc->xlim,
                                         "ylim", sc->ylim, "stability", sc->stability ? Py_True : Py_False, "common",
                                         kv_list(sc->common, sc->ncommon), "curves", curves)
                         : NULL;
  free(sc);
  return out;
}

/* ---- settings -------------------------------------------------------------------- */

/* settings([(name, text), ...]) -> cfg: the model and accuracy by
 * libballoon's rules (settings.h), finished; InvalidError with the
 * library's message for a value it refuses */
static PyObject *py_settings(PyObject *self, PyObject *list)
{
  (void)self;
  PyObject *seq = PySequence_Fast(list, "settings: a list of (name, text)");
  if (!seq) return NULL;
  balloon_settings c;
  balloon_settings_init(&c);
  char why[1200];
  int st = BALLOON_OK;
  for (Py_ssize_t k = 0; st == BALLOON_OK && k < PySequence_Fast_GET_SIZE(seq); k++) {
    const char *name, *text;
    if (!PyArg_ParseTuple(PySequence_Fast_GET_ITEM(seq, k), "ss", &name, &text)) {
      Py_DECREF(seq);
      return NULL;
    }
    st = balloon_settings_set(&c, name, text, why, sizeof why);
    if (st == BALLOON_ENOTFOUND) snprintf(why, sizeof why, "--%s: not a setting", name);
  }
  Py_DECREF(seq);
  if (st == BALLOON_OK) st = balloon_settings_finish(&c, why, sizeof why);
  if (st != BALLOON_OK) return raise_status(BALLOON_EINVAL, why, NULL);
  const balloon_model *m = &c.model;
  PyObject *lambda = m->lambda_mode == BALLOON_LAMBDA_FIXED ? PyFloat_FromDouble(m->Lambda) : (Py_INCREF(Py_None), Py_None);
  return Py_BuildValue("{s:d,s:d,s:d,s:d,s:N,s:d,s:i,s:d,s:d,s:i,s:i,s:i,s:i,s:O}", "gamma", m->gamma, "h", m->h, "dn",
                       m->dn, "b", m->b, "Lambda", lambda, "eyelet_radius", m->eyelet_radius, "kind", (int)m->kind,
                       "rtol", c.rtol, "atol", c.atol, "method", (int)c.method, "integrator", (int)c.integrator,
                       "clock", (int)c.clock, "quadrature_nodes", c.quadrature_nodes, "planar",
                       balloon_model_planar(m) ? Py_True : Py_False);
}

/* ---- files the command line reads: a solve's JSON, a disturbance's shape ------------ */

/* read_guess(path) -> (pe, alpha, beta, l0) (libballoon's reader) */
static PyObject *py_read_guess(PyObject *self, PyObject *args)
{
  (void)self;
  const char *path;
  if (!PyArg_ParseTuple(args, "s", &path)) return NULL;
  balloon_shot shot;
  char err[1200];
  if (balloon_record_read_guess(path, &shot, err, sizeof err) != 0) return raise_status(BALLOON_EINVAL, err, NULL);
  return Py_BuildValue("(dddd)", shot.pe, shot.alpha, shot.beta, shot.l0);
}

/* read_fold(path, index) -> ((pe, alpha, beta, l0), fold, ((name, value), ...), omega): a trace's fold
 * (or Hopf point, fold "hopf" with its frequency)
 * and the trace's model there (libballoon's reader); its errors name from_special or index */
static PyObject *py_read_fold(PyObject *self, PyObject *args)
{
  (void)self;
  const char *path;
  long index;
  if (!PyArg_ParseTuple(args, "sl", &path, &index)) return NULL;
  balloon_fold_start fs;
  char err[4400], msg[4500];
  int which;
  if (balloon_record_read_fold(path, index, &fs, &which, err, sizeof err) != 0) {
    snprintf(msg, sizeof msg, "%s: %s", which ? "index" : "from_special", err);
    return raise_status(BALLOON_EINVAL, msg, NULL);
  }
  PyObject *settings = PyTuple_New(fs.n);
  if (!settings) return NULL;
  for (int j = 0; j < fs.n; j++) {
    PyObject *pair = Py_BuildValue("(ss)", fs.name[j], fs.value[j]);
    if (!pair) {
      Py_DECREF(settings);
      return NULL;
    }
    PyTuple_SET_ITEM(settings, j, pair);
  }
  return Py_BuildValue("((dddd)sNd)", fs.shot.pe, fs.shot.alpha, fs.shot.beta, fs.shot.l0, fs.fold, settings, fs.omega);
}

/* spec_from_mode(cfg, shot, k) -> (omega, krein): a boundary's start from a balloon's mode k
 * (balloon_boundary_spec_from_mode) */
static PyObject *py_spec_from_mode(PyObject *self, PyObject *args)
{
  (void)self;
  PyObject *cfg, *shot_t;
  int k;
  if (!PyArg_ParseTuple(args, "O!Oi", &PyDict_Type, &cfg, &shot_t, &k)) return NULL;
  balloon_shot shot;
  if (get_shot(shot_t, &shot) != 0) return NULL;
  balloon_solver *s = solver_of(cfg);
  if (!s) return NULL;
  balloon_boundary_spec sp = {0};
  const char *why = NULL;
  int st;
  Py_BEGIN_ALLOW_THREADS
  st = balloon_boundary_spec_from_mode(s, &shot, k, &sp, &why);
  Py_END_ALLOW_THREADS
  balloon_solver_free(s);
  if (st != BALLOON_OK) return raise_status(st, why ? why : "the balloon's spectrum", NULL);
  return Py_BuildValue("(di)", sp.omega, sp.krein);
}

/* shape_file(path) -> {"s": array, "dx": ..., ...} (the columns present) */
static PyObject *py_shape_file(PyObject *self, PyObject *args)
{
  (void)self;
  const char *path;
  if (!PyArg_ParseTuple(args, "s", &path)) return NULL;
  balloon_shape_table t;
  char why[4600];
  int rc;
  Py_BEGIN_ALLOW_THREADS
  rc = balloon_shape_read(path, &t, why, sizeof why);
  Py_END_ALLOW_THREADS
  if (rc != 0) return raise_status(BALLOON_EINVAL, why, NULL);
  static const char *const names[7] = {"s", "dx", "dy", "dz", "vx", "vy", "vz"};
  const double *cols[7] = {t.s, t.d[0], t.d[1], t.d[2], t.v[0], t.v[1], t.v[2]};
  PyObject *d = PyDict_New();
  for (int c = 0; d && c < 7; c++) {
    if (!cols[c]) continue;
    PyObject *a = array_of(cols[c], (npy_intp)t.n, 0);
    if (!a || PyDict_SetItemString(d, names[c], a) != 0) Py_CLEAR(d);
    Py_XDECREF(a);
  }
  balloon_shape_table_free(&t);
  return d;
}

/* ---- small things ------------------------------------------------------------------ */

static PyObject *py_strerror(PyObject *self, PyObject *args)
{
  (void)self;
  int st;
  if (!PyArg_ParseTuple(args, "i", &st)) return NULL;
  return PyUnicode_FromString(balloon_strerror(st));
}

static PyObject *py_param_of(PyObject *self, PyObject *args)
{
  (void)self;
  const char *name;
  if (!PyArg_ParseTuple(args, "s", &name)) return NULL;
  return PyLong_FromLong(balloon_param_of(name));
}

/* model_check(cfg) -> None, or raises (the model's own message) */
static PyObject *py_model_check(PyObject *self, PyObject *cfg)
{
  (void)self;
  balloon_solver *s = solver_of(cfg);
  if (!s) return NULL;
  const double pe_min = balloon_model_pe_min(balloon_solver_model(s));
  balloon_solver_free(s);
  return PyFloat_FromDouble(pe_min);
}

static PyMethodDef methods[] = {
  {"set_error_factory", set_error_factory, METH_O, "the Python half's exception factory"},
  {"solve", py_solve, METH_VARARGS, "balloon_find: [(record, shape)]"},
  {"stability", py_stability, METH_VARARGS, "balloon_spectrum: (record, shapes)"},
  {"folds", py_folds, METH_VARARGS, "balloon_folds: (rows, end, status)"},
  {"boundary", py_boundary, METH_VARARGS, "balloon_boundary: (rows, end, status, why, points)"},
  {"spec_from_mode", py_spec_from_mode, METH_VARARGS, "balloon_boundary_spec_from_mode: (omega, krein)"},
  {"map", py_map, METH_VARARGS, "balloon_map: (rows, run.json's text)"},
  {"settings", py_settings, METH_O, "balloon_settings: the model and accuracy by name, checked"},
  {"scene", py_scene, METH_VARARGS, "balloon_scene_load: the scene as a dict"},
  {"read_guess", py_read_guess, METH_VARARGS, "a solve's JSON read back: its shot"},
  {"read_fold", py_read_fold, METH_VARARGS, "a trace's fold read back: its shot, kind and the trace's model"},
  {"shape_file", py_shape_file, METH_VARARGS, "a disturbance shape's CSV: its columns"},
  {"strerror", py_strerror, METH_VARARGS, "balloon_strerror"},
  {"param_of", py_param_of, METH_VARARGS, "balloon_param_of"},
  {"model_check", py_model_check, METH_O, "check a configuration; the least eyelet tension"},
  {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_balloon", "libballoon's C half", -1, methods,
                                    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__balloon(void)
{
  import_array();
  if (PyType_Ready(&TraceType) < 0 || PyType_Ready(&SimulationType) < 0) return NULL;
  PyObject *m = PyModule_Create(&module);
  if (!m) return NULL;
  Py_INCREF(&TraceType);
  if (PyModule_AddObject(m, "Trace", (PyObject *)&TraceType) < 0) {
    Py_DECREF(&TraceType);
    Py_DECREF(m);
    return NULL;
  }
  Py_INCREF(&SimulationType);
  if (PyModule_AddObject(m, "Simulation", (PyObject *)&SimulationType) < 0) {
    Py_DECREF(&SimulationType);
    Py_DECREF(m);
    return NULL;
  }
  PyModule_AddIntConstant(m, "OK", BALLOON_OK);
  PyModule_AddIntConstant(m, "NONE", BALLOON_NONE);
  PyModule_AddStringConstant(m, "version", balloon_version());
  return m;
}
