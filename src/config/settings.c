/* settings.c — the model and accuracy options by name, and the text
 * helpers behind every face's messages (settings.h). */
#include "balloon/settings.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"

const char *const balloon_model_setting_names[] = {"gamma", "h", "dn", "b", "Lambda", "model", "eyelet-radius", NULL};
const char *const balloon_accuracy_setting_names[] = {"rtol", "atol", "method", "accuracy", "integrator", "clock",
                                                      "quadrature-nodes", NULL};

/* why ← the message; BALLOON_EINVAL */
static int refuse(char *why, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int refuse(char *why, size_t len, const char *fmt, ...)
{
  if (why && len) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, len, fmt, ap);
    va_end(ap);
  }
  return BALLOON_EINVAL;
}

int balloon_text_number(const char *opt, const char *text, double *out, char *why, size_t whylen)
{
  char *end;
  errno = 0;
  const double v = strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v))
    return refuse(why, whylen, "%s: expected a number, got '%s'", opt, text);
  *out = v;
  return BALLOON_OK;
}

int balloon_text_integer(const char *opt, const char *text, long lo, long hi, long *out, char *why, size_t whylen)
{
  char *end;
  errno = 0;
  const long v = strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || v < lo || v > hi)
    return refuse(why, whylen, "%s: expected a whole number from %ld to %ld, got '%s'", opt, lo, hi, text);
  *out = v;
  return BALLOON_OK;
}

static size_t edit_distance(const char *a, const char *b)
{
  const size_t la = strlen(a), lb = strlen(b);
  if (la > 60 || lb > 60) return 99;
  size_t d[61][61];
  for (size_t i = 0; i <= la; i++) d[i][0] = i;
  for (size_t j = 0; j <= lb; j++) d[0][j] = j;
  for (size_t i = 1; i <= la; i++)
    for (size_t j = 1; j <= lb; j++) {
      const size_t sub = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
      const size_t del = d[i - 1][j] + 1, ins = d[i][j - 1] + 1;
      d[i][j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
    }
  return d[la][lb];
}

const char *balloon_text_suggest(const char *word, const char *const *words)
{
  const char *best = NULL;
  size_t bd = 3;
  const size_t n = strlen(word);
  for (; *words; words++) {
    size_t d = edit_distance(word, *words);
    if (n >= 3 && strncmp(word, *words, n) == 0) d = 1;   /* a prefix */
    if (d < bd) {
      bd = d;
      best = *words;
    }
  }
  return best;
}

int balloon_text_choice(const char *opt, const char *text, const char *const *choices, int *index, char *why,
                        size_t whylen)
{
  int count = 0;
  for (; choices[count]; count++)
    if (strcmp(text, choices[count]) == 0) {
      *index = count;
      return BALLOON_OK;
    }
  char list[512];
  size_t n = 0;
  list[0] = '\0';
  for (int k = 0; k < count && n < sizeof list; k++)
    n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", k == 0 ? "" : k == count - 1 ? " or " : ", ", choices[k]);
  const char *near = balloon_text_suggest(text, choices);
  if (near) return refuse(why, whylen, "%s: expected %s, got '%s' (did you mean '%s'?)", opt, list, text, near);
  return refuse(why, whylen, "%s: expected %s, got '%s'", opt, list, text);
}

void balloon_settings_init(balloon_settings *c)
{
  memset(c, 0, sizeof *c);
  balloon_model_default(&c->model);
  c->rtol = 1e-8;
  c->method = BALLOON_SENS_AUTO;
  c->clock = BALLOON_CLOCK_TENSION;
}

/* Λ: "eyelet" or a number ≥ 1 */
static int set_lambda(balloon_model *m, const char *value, char *why, size_t len)
{
  if (strcmp(value, "eyelet") == 0) {
    m->lambda_mode = BALLOON_LAMBDA_EYELET;
    return BALLOON_OK;
  }
  char *end;
  strtod(value, &end);
  int k;
  if (end == value || *end)
    return balloon_text_choice("--Lambda", value, (const char *const[]){"eyelet", "a number >= 1", NULL}, &k, why, len);
  double v;
  if (balloon_text_number("--Lambda", value, &v, why, len) != BALLOON_OK) return BALLOON_EINVAL;
  if (!(v >= 1.0)) return refuse(why, len, "--Lambda: must be 'eyelet' or a number >= 1, got '%s'", value);
  m->lambda_mode = BALLOON_LAMBDA_FIXED;
  m->Lambda = v;
  return BALLOON_OK;
}

/* a model setting: BALLOON_OK, BALLOON_EINVAL, or BALLOON_ENOTFOUND */
static int set_model(balloon_model *m, const char *name, const char *value, char *why, size_t len)
{
  if (strcmp(name, "Lambda") == 0) return set_lambda(m, value, why, len);
  if (strcmp(name, "model") == 0) {
    static const char *const kinds[] = {"auto", "planar", "drag", NULL};
    static const balloon_kind values[] = {BALLOON_KIND_AUTO, BALLOON_KIND_PLANAR, BALLOON_KIND_DRAG};
    int k;
    if (balloon_text_choice("--model", value, kinds, &k, why, len) != BALLOON_OK) return BALLOON_EINVAL;
    m->kind = values[k];
    return BALLOON_OK;
  }
  static const struct {
    const char *name;
    size_t offset;
    int positive;   /* > 0, else ≥ 0 */
  } table[] = {
    {"gamma", offsetof(balloon_model, gamma), 1},
    {"h", offsetof(balloon_model, h), 1},
    {"dn", offsetof(balloon_model, dn), 0},
    {"b", offsetof(balloon_model, b), 0},
    {"eyelet-radius", offsetof(balloon_model, eyelet_radius), 0},
  };
  for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
    if (strcmp(name, table[i].name) != 0) continue;
    char opt[40];
    snprintf(opt, sizeof opt, "--%s", name);
    double v;
    if (balloon_text_number(opt, value, &v, why, len) != BALLOON_OK) return BALLOON_EINVAL;
    if (table[i].positive ? !(v > 0.0) : !(v >= 0.0))
      return refuse(why, len, "%s: must be a number %s 0, got '%s'", opt, table[i].positive ? ">" : ">=", value);
    *(double *)((char *)m + table[i].offset) = v;
    return BALLOON_OK;
  }
  return BALLOON_ENOTFOUND;
}

/* a choice among names into an enum's values */
static int set_choice(const char *opt, const char *value, const char *const *names, const int *values, int *out,
                      char *why, size_t len)
{
  int k;
  if (balloon_text_choice(opt, value, names, &k, why, len) != BALLOON_OK) return BALLOON_EINVAL;
  *out = values[k];
  return BALLOON_OK;
}

int balloon_settings_set(balloon_settings *c, const char *name, const char *value, char *why, size_t len)
{
  if (strcmp(name, "accuracy") == 0) {
    static const char *const presets[] = {"fast", "default", "high", "max", NULL};
    static const double rtols[] = {1e-5, 1e-8, 1e-10, 1e-12};
    int k;
    if (balloon_text_choice("--accuracy", value, presets, &k, why, len) != BALLOON_OK) return BALLOON_EINVAL;
    c->preset_rtol = rtols[k];
    return BALLOON_OK;
  }
  if (strcmp(name, "rtol") == 0) {
    c->has_rtol = 1;
    if (balloon_text_number("--rtol", value, &c->rtol, why, len) != BALLOON_OK) return BALLOON_EINVAL;
    if (!(c->rtol >= 1e-14 && c->rtol <= 1e-2))
      return refuse(why, len, "--rtol: must lie in [1e-14, 1e-2], got '%s'", value);
    return BALLOON_OK;
  }
  if (strcmp(name, "atol") == 0) {
    if (balloon_text_number("--atol", value, &c->atol, why, len) != BALLOON_OK) return BALLOON_EINVAL;
    if (!(c->atol > 0.0 && c->atol <= 1e-2)) return refuse(why, len, "--atol: must lie in (0, 1e-2], got '%s'", value);
    c->has_atol = 1;
    return BALLOON_OK;
  }
  if (strcmp(name, "quadrature-nodes") == 0) {
    long n;
    if (balloon_text_integer("--quadrature-nodes", value, 2, 128, &n, why, len) != BALLOON_OK) return BALLOON_EINVAL;
    c->quadrature_nodes = (int)n;
    return BALLOON_OK;
  }
  if (strcmp(name, "integrator") == 0)
    return set_choice("--integrator", value, (const char *const[]){"adams", "bdf", NULL},
                      (const int[]){BALLOON_ADAMS, BALLOON_BDF}, (int *)&c->integrator, why, len);
  if (strcmp(name, "clock") == 0)
    return set_choice("--clock", value, (const char *const[]){"tension", "s", NULL},
                      (const int[]){BALLOON_CLOCK_TENSION, BALLOON_CLOCK_ARCLENGTH}, (int *)&c->clock, why, len);
  if (strcmp(name, "method") == 0)
    return set_choice("--method", value, (const char *const[]){"auto", "variational", "cvodes", "quadrature", NULL},
                      (const int[]){BALLOON_SENS_AUTO, BALLOON_SENS_VARIATIONAL, BALLOON_SENS_CVODES,
                                    BALLOON_SENS_QUADRATURE},
                      (int *)&c->method, why, len);
  return set_model(&c->model, name, value, why, len);
}

int balloon_settings_finish(balloon_settings *c, char *why, size_t len)
{
  const char *w;
  if (balloon_model_check(&c->model, &w) != BALLOON_OK) return refuse(why, len, "%s", w);
  if (c->method == BALLOON_SENS_QUADRATURE && !balloon_model_planar(&c->model))
    return refuse(why, len,
                  "--method quadrature: drag-free models only (d_n = 0, --model planar or auto), got d_n = %g%s; "
                  "with drag shoot (--method variational)",
                  c->model.dn, c->model.kind == BALLOON_KIND_DRAG ? ", --model drag" : "");
  /* a preset sets what was not given explicitly; Newton's tolerance
   * (rtol times the string's length) and the fold locator's (its error
   * estimate includes 50 rtol, balloon_location_error, trace.h) follow rtol */
  if (c->preset_rtol > 0.0 && !c->has_rtol) c->rtol = c->preset_rtol;
  if (!c->has_atol) c->atol = 1e-2 * c->rtol;
  return BALLOON_OK;
}

balloon_solver *balloon_settings_solver(const balloon_settings *c)
{
  balloon_solver *s = balloon_solver_create(&c->model, c->method);
  if (!s) return NULL;
  balloon_shooter *sh = balloon_solver_shooter(s);
  balloon_shooter_set_integrator(sh, c->integrator);
  balloon_shooter_set_clock(sh, c->clock);
  balloon_shooter_set_quadrature_nodes(sh, c->quadrature_nodes);
  balloon_solver_set_tolerances(s, c->rtol, c->atol, 0.0);
  return s;
}
