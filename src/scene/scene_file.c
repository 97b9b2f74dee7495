/* scene_file.c — reading scene files with inih (see scene_file.h).
 *
 * inih parses; a reader of ours feeds it one whole line at a time, so it
 * knows every line's number, hashes the bytes, refuses a line too long for
 * inih's buffer instead of letting inih split it, and checks each
 * [SECTION] header as it passes (an empty unknown section is still an
 * error).  It hands inih each header as "[#K]", K the header's index, so
 * a curve name of any length survives inih's fixed section buffer. */
#define _POSIX_C_SOURCE 200809L
#include "scene_file.h"

#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "balloon/settings.h"
#include "balloon/status.h"

enum { MAX_LINE = 65536, MAX_SECTIONS = 256 };

typedef struct {
  char name[160];          /* as written between the brackets, trimmed */
  int line;
} section;

typedef struct {
  scene *sc;
  FILE *fp;
  char *buf;
  size_t cap;
  int lineno;              /* of the line last handed to inih */
  unsigned long long hash;
  section sections[MAX_SECTIONS];
  int nsections;
  int scene_lines[9];      /* where [scene]'s keys stood, for repeats */
  char msg[1400];          /* the first error, ours or the handler's */
  int msg_line;
} loader;

static const char *const *const model_keys = balloon_model_setting_names;
static const char *const *const accuracy_keys = balloon_accuracy_setting_names;
static const char *const trace_keys[] = {"param", "from", "to", "delta0", "l0", "pe", "delta0-guess",
                                         "start-pe", "switch", "max-points", "h0", "h-min", "h-max",
                                         "stability-points-cap", NULL};
static const char *const folds_keys[] = {"fold", "param", "from", "to", "start-delta0", "start-pe",
                                         "delta0-guess", "steps", NULL};
static const char *const shapes_keys[] = {"delta0", "l0", "pe", "delta0-guess", "l0-max", "shape-points",
                                          "crossings", NULL};
static const char *const simulate_keys[] = {"delta0", "l0", "pe", "delta0-guess", "turns", "nodes", "samples",
                                            "snapshots", "disturb", "ramp", "motion-rtol", "motion-atol", "solver", "history", "animate",
                                            NULL};
static const char *const map_keys[] = {"param", "from", "to", "seed", "seed-from", "seed-to", "steps", "max-step", "samples",
                                       NULL};
static const char *const scene_keys[] = {"title", "kind", "x", "y", "xlim", "ylim", "legend", "stability", NULL};
static const char *const legend_places[] = {"auto", "top-left", "top-right", "bottom-left", "bottom-right",
                                            "outside", "none", NULL};

/* The columns each kind's curves write (plus, for trace and folds, the
 * continued model parameter, which every curve must then have). */
static const char *const branch_columns[] = {"branch", "delta0", "pe", "lambda_e", "l0", "l1", "alpha", "beta",
                                             "r_max", "lambda_max", "axis_crossings", "newton_iterations",
                                             "pe_error", "lambda_min", "delta1", NULL};
static const char *const stability_columns[] = {"stable", "unstable_count", "max_re", "omega", NULL};
static const char *const folds_columns[] = {"delta0", "pe", "lambda_e", "l0", "alpha", "beta", "error", NULL};
static const char *const map_columns[] = {"branch", "delta0", "pe", "omega", "error", NULL};
static const char *const shape_columns[] = {"s", "x", "y", "z", "r", "lambda", "p", NULL};
static const char *const series_columns[] = {"t", "turns", "pe", "r_max", "lambda_max", "energy", "axis_crossings",
                                             "distance", "h", "l0", "Lambda_max", "front", "steps", NULL};

/* Each kind: its name in a scene, the command its curves run, the file
 * they write, their own keys and that file's columns. */
static const struct {
  const char *name, *command, *output;
  const char *const *keys, *const *columns;
} kinds[] = {
  [SCENE_TRACE] = {"trace", "trace", "branch.csv", trace_keys, branch_columns},
  [SCENE_FOLDS] = {"folds", "folds", "folds.csv", folds_keys, folds_columns},
  [SCENE_SHAPES] = {"shapes", "solve", "shape.csv", shapes_keys, shape_columns},
  [SCENE_SIMULATE] = {"simulate", "simulate", "series.csv", simulate_keys, series_columns},
  [SCENE_MAP] = {"map", "folds", "map.csv", map_keys, map_columns},   /* folds --map */
};

static int member(const char *key, const char *const *set)
{
  for (; *set; set++)
    if (strcmp(key, *set) == 0) return 1;
  return 0;
}

static int index_of(const char *key, const char *const *set)
{
  for (int k = 0; set[k]; k++)
    if (strcmp(key, set[k]) == 0) return k;
  return -1;
}

int balloon_scene_common_key(const char *key)
{
  return member(key, model_keys) || member(key, accuracy_keys);
}

int balloon_scene_plain_name(const char *s)
{
  if (!s[0] || strcmp(s, ".") == 0 || strcmp(s, "..") == 0) return 0;
  for (const unsigned char *p = (const unsigned char *)s; *p; p++)
    if (*p == '/' || *p < 0x20 || *p == 0x7f) return 0;
  return 1;
}

static int fail(loader *L, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(loader *L, int line, const char *fmt, ...)
{
  if (L->msg[0]) return 0;                 /* the first error is the one told */
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(L->msg, sizeof L->msg, fmt, ap);
  va_end(ap);
  L->msg_line = line;
  return 0;
}

/* text into a fixed field, or an error: nothing is cut short */
static int keep(loader *L, char *dst, size_t cap, const char *value, const char *what)
{
  if (strlen(value) >= cap) return fail(L, L->lineno, "%s is longer than %zu characters", what, cap - 1);
  memcpy(dst, value, strlen(value) + 1);
  return 1;
}

static char *trim(char *s)
{
  while (isspace((unsigned char)*s)) s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
  return s;
}

/* inih's reader: one whole line into str (num bytes), or NULL to stop. */
static char *read_line(char *str, int num, void *stream)
{
  loader *L = stream;
  if (L->msg[0]) return NULL;
  ssize_t len = getline(&L->buf, &L->cap, L->fp);
  if (len < 0) return NULL;
  L->lineno++;
  for (ssize_t k = 0; k < len; k++) L->hash = (L->hash ^ (unsigned char)L->buf[k]) * 1099511628211ull;
  if ((size_t)len != strlen(L->buf)) {
    fail(L, L->lineno, "a NUL byte in the line");
    return NULL;
  }
  if (len + 2 >= num) {
    fail(L, L->lineno, "line longer than %d characters", num - 3);
    return NULL;
  }
  char *p = L->buf;
  if (L->lineno == 1 && strncmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;
  while (isspace((unsigned char)*p)) p++;
  if (*p != '[') {
    memcpy(str, L->buf, (size_t)len + 1);
    return str;
  }
  /* a section header: check it, and hand it on as [#K] */
  char *end = strchr(p, ']');
  if (!end) {
    fail(L, L->lineno, "a section header needs its closing ']'");
    return NULL;
  }
  char *rest = trim(end + 1);
  if (*rest && *rest != ';' && *rest != '#') {
    fail(L, L->lineno, "text after the section header: '%s'", rest);
    return NULL;
  }
  *end = '\0';
  char *name = trim(p + 1);
  const int is_curve = strncmp(name, "curve", 5) == 0 && (name[5] == '\0' || isspace((unsigned char)name[5]));
  char *cn = is_curve ? trim(name + 5) : NULL;
  if (is_curve) {
    if (!*cn) {
      fail(L, L->lineno, "[curve NAME] needs a name");
      return NULL;
    }
    if (strlen(cn) > 100) {
      fail(L, L->lineno, "curve name '%.40s...' is longer than 100 characters", cn);
      return NULL;
    }
    if (strspn(cn, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") != strlen(cn)
        || !balloon_scene_plain_name(cn)) {
      fail(L, L->lineno, "curve name '%s': use letters, digits, '.', '_', '-' (and not . or ..)", cn);
      return NULL;
    }
  } else if (strcmp(name, "scene") != 0 && strcmp(name, "model") != 0 && strcmp(name, "accuracy") != 0) {
    fail(L, L->lineno, "unknown section [%s]: expected [scene], [model], [accuracy] or [curve NAME]", name);
    return NULL;
  }
  if (L->nsections >= MAX_SECTIONS) {
    fail(L, L->lineno, "more than %d sections", MAX_SECTIONS);
    return NULL;
  }
  section *s = &L->sections[L->nsections];
  if (is_curve) snprintf(s->name, sizeof s->name, "curve %s", cn);
  else snprintf(s->name, sizeof s->name, "%s", name);
  s->line = L->lineno;
  snprintf(str, (size_t)num, "[#%d]\n", L->nsections++);
  return str;
}

static int add(loader *L, scene_kv *kv, int *n, const char *key, const char *value, const char *where)
{
  for (int k = 0; k < *n; k++)
    if (strcmp(kv[k].key, key) == 0)
      return fail(L, L->lineno, "'%s' given twice in [%s] (first at line %d)", key, where, kv[k].line);
  if (*n >= SCENE_MAX_KEYS) return fail(L, L->lineno, "more than %d keys in [%s]", SCENE_MAX_KEYS, where);
  if (strlen(key) >= sizeof kv[*n].key) return fail(L, L->lineno, "unknown key '%.60s' in [%s]", key, where);
  snprintf(kv[*n].key, sizeof kv[*n].key, "%s", key);
  if (!keep(L, kv[*n].value, sizeof kv[*n].value, value, "the value")) return 0;
  kv[*n].line = L->lineno;
  (*n)++;
  return 1;
}

static int scene_key(loader *L, const char *key, const char *value)
{
  scene *sc = L->sc;
  int k = index_of(key, scene_keys);
  if (k < 0)
    return fail(L, L->lineno, "unknown key '%s' in [scene]: expected title, kind, x, y, xlim, ylim, legend or "
                "stability", key);
  if (L->scene_lines[k])
    return fail(L, L->lineno, "'%s' given twice in [scene] (first at line %d)", key, L->scene_lines[k]);
  L->scene_lines[k] = L->lineno;
  switch (k) {
  case 0: return keep(L, sc->title, sizeof sc->title, value, "the title");
  case 1:
    for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++)
      if (strcmp(value, kinds[k].name) == 0) {
        sc->kind = (scene_kind)k;
        return 1;
      }
    return fail(L, L->lineno, "kind must be trace, folds, shapes, simulate or map, not '%s'", value);
  case 2: sc->x_line = L->lineno; return keep(L, sc->x, sizeof sc->x, value, "the column name");
  case 3: sc->y_line = L->lineno; return keep(L, sc->y, sizeof sc->y, value, "the column name");
  case 4: return keep(L, sc->xlim, sizeof sc->xlim, value, "xlim");
  case 5: return keep(L, sc->ylim, sizeof sc->ylim, value, "ylim");
  case 7:
    if (strcmp(value, "true") == 0) sc->stability = 1;
    else if (strcmp(value, "false") == 0) sc->stability = 0;
    else return fail(L, L->lineno, "stability must be true or false, not '%s'", value);
    return 1;
  default:
    if (!member(value, legend_places))
      return fail(L, L->lineno, "legend must be auto, top-left, top-right, bottom-left, bottom-right, outside "
                  "or none, not '%s'", value);
    return keep(L, sc->legend, sizeof sc->legend, value, "legend");
  }
}

static int handler(void *user, const char *section_alias, const char *key, const char *value)
{
  loader *L = user;
  scene *sc = L->sc;
  if (section_alias[0] != '#') return fail(L, L->lineno, "a key before any [section]: '%s'", key);
  const section *sec = &L->sections[atoi(section_alias + 1)];
  const char *name = sec->name;
  if (strcmp(name, "scene") == 0) return scene_key(L, key, value);
  if (strcmp(name, "model") == 0 || strcmp(name, "accuracy") == 0) {
    if (!member(key, name[0] == 'm' ? model_keys : accuracy_keys))
      return fail(L, L->lineno, "unknown key '%s' in [%s]", key, name);
    return add(L, sc->common, &sc->ncommon, key, value, name);
  }
  /* a curve */
  const char *cname = name + 6;
  scene_curve *c = NULL;
  for (int k = 0; k < sc->ncurves; k++)
    if (strcmp(sc->curves[k].name, cname) == 0) c = &sc->curves[k];
  if (!c) {
    if (sc->ncurves >= SCENE_MAX_CURVES)
      return fail(L, L->lineno, "more than %d curves in a scene", SCENE_MAX_CURVES);
    c = &sc->curves[sc->ncurves++];
    snprintf(c->name, sizeof c->name, "%s", cname);
    c->line = sec->line;
  } else if (c->line != sec->line) {
    return fail(L, sec->line, "[%s] given twice (first at line %d)", name, c->line);
  }
  if (strcmp(key, "label") == 0) {
    if (c->label[0]) return fail(L, L->lineno, "'label' given twice in [%s]", name);
    return keep(L, c->label, sizeof c->label, value, "the label");
  }
  return add(L, c->kv, &c->nkv, key, value, name);   /* judged by the kind once it is known */
}

/* Values: the model's and accuracy's through the same parser as the
 * command line (so the same rules), numbers as numbers, whole numbers
 * as the command line reads them, names from their lists. */
static const char *const number_keys[] = {"from", "to", "delta0", "l0", "pe", "delta0-guess", "start-pe",
                                          "h0", "h-min", "h-max", "start-delta0", "l0-max", "turns", "disturb",
                                          "motion-rtol", "motion-atol", NULL};
static const char *const integer_keys[] = {"max-points", "steps", "shape-points", "crossings", "nodes", "samples",
                                           "snapshots", NULL};

static int check_value(const scene *sc, const scene_kv *kv, char *err, size_t errlen)
{
  char where[1100];
  snprintf(where, sizeof where, "%s:%d", sc->path, kv->line);
  if (balloon_scene_common_key(kv->key)) {
    balloon_settings probe;
    balloon_settings_init(&probe);
    char msg[512] = "";
    if (balloon_settings_set(&probe, kv->key, kv->value, msg, sizeof msg) != BALLOON_OK) {
      snprintf(err, errlen, "%s: %s", where, msg);
      return -1;
    }
    return 0;
  }
  char *end;
  errno = 0;
  if (member(kv->key, integer_keys)) {
    long v = strtol(kv->value, &end, 10);
    (void)v;
    if (end == kv->value || *end || errno == ERANGE) {
      snprintf(err, errlen, "%s: '%s' needs a whole number, not '%s'", where, kv->key, kv->value);
      return -1;
    }
  } else if (member(kv->key, number_keys)) {
    double v = strtod(kv->value, &end);
    if (end == kv->value || *end || errno == ERANGE || v != v) {
      snprintf(err, errlen, "%s: '%s' needs a number, not '%s'", where, kv->key, kv->value);
      return -1;
    }
  }
  return 0;
}

const char *balloon_scene_kind_name(scene_kind k) { return kinds[k].name; }

static const scene_kv *find_kv(const scene_curve *c, const char *key)
{
  for (int i = 0; i < c->nkv; i++)
    if (strcmp(c->kv[i].key, key) == 0) return &c->kv[i];
  return NULL;
}

static void list_into(char *dst, size_t cap, const char *const *set, const char *extra)
{
  size_t n = 0;
  dst[0] = '\0';
  for (int k = 0; set[k]; k++) n += (size_t)snprintf(dst + n, n < cap ? cap - n : 0, "%s%s", k ? ", " : "", set[k]);
  if (extra && n < cap) snprintf(dst + n, cap - n, ", %s", extra);
}

/* the plot's columns must be ones every curve writes */
static int check_column(const scene *sc, const char *col, int line, const char *which, char *err, size_t errlen)
{
  const char *const *set = kinds[sc->kind].columns;
  if (member(col, set)) return 0;
  if (sc->kind == SCENE_TRACE && sc->stability && member(col, stability_columns)) return 0;
  /* the continued parameter's column, when every curve continues it */
  const char *param = NULL;
  int every = (sc->kind == SCENE_TRACE || sc->kind == SCENE_FOLDS || sc->kind == SCENE_MAP) && sc->ncurves > 0;
  for (int k = 0; k < sc->ncurves && every; k++) {
    const scene_kv *p = find_kv(&sc->curves[k], "param");
    if (!p || (param && strcmp(p->value, param) != 0)) every = 0;
    else param = p->value;
  }
  if (every && param && strcmp(col, param) == 0) return 0;   /* (delta0, l0, pe are columns already) */
  char cols[600];
  list_into(cols, sizeof cols, set, every && param && !member(param, set) ? param : NULL);
  char where[1100];
  if (line) snprintf(where, sizeof where, "%s:%d", sc->path, line);
  else snprintf(where, sizeof where, "%s: [scene] (by default)", sc->path);
  snprintf(err, errlen, "%s: %s = %s: no such column in a %s scene's %s; its columns: %s", where, which,
           col, balloon_scene_kind_name(sc->kind), kinds[sc->kind].output, cols);
  return -1;
}

static int scene_check(const scene *sc, const loader *L, char *err, size_t errlen)
{
  if (sc->ncurves == 0) {
    char have[600] = "";
    size_t n = 0;
    for (int k = 0; k < L->nsections && n < sizeof have; k++)
      n += (size_t)snprintf(have + n, sizeof have - n, "%s[%s]", n ? ", " : "", L->sections[k].name);
    snprintf(err, errlen, "%s: no [curve NAME] section (its sections: %s)", sc->path, n ? have : "none");
    return -1;
  }
  for (int j = 0; j < L->nsections; j++) {
    if (strncmp(L->sections[j].name, "curve ", 6) != 0) continue;
    int found = 0;
    for (int k = 0; k < sc->ncurves; k++) found |= strcmp(sc->curves[k].name, L->sections[j].name + 6) == 0;
    if (!found) {
      snprintf(err, errlen, "%s:%d: [%s] is empty: a curve needs its options", sc->path, L->sections[j].line,
               L->sections[j].name);
      return -1;
    }
  }
  const char *const *own = kinds[sc->kind].keys;
  for (int k = 0; k < sc->ncurves; k++) {
    const scene_curve *c = &sc->curves[k];
    for (int i = 0; i < c->nkv; i++)
      if (!balloon_scene_common_key(c->kv[i].key) && !member(c->kv[i].key, own)) {
        snprintf(err, errlen, "%s:%d: unknown key '%s' in [curve %s] for a %s scene", sc->path, c->kv[i].line,
                 c->kv[i].key, c->name, balloon_scene_kind_name(sc->kind));
        return -1;
      }
  }
  /* what a curve cannot do without, refused when the scene is read (not
   * found by the curve's command after the others are computed) */
  static const char *const trace_needs[] = {"param", "from", "to", NULL};
  static const char *const folds_needs[] = {"fold", "param", "from", "to", NULL};
  const char *const *needs = sc->kind == SCENE_TRACE || sc->kind == SCENE_MAP ? trace_needs
                             : sc->kind == SCENE_FOLDS                       ? folds_needs
                                                                             : NULL;
  for (int k = 0; needs && k < sc->ncurves; k++) {
    const scene_curve *c = &sc->curves[k];
    for (int q = 0; needs[q]; q++) {
      int has = 0;
      for (int i = 0; i < c->nkv; i++) has |= strcmp(c->kv[i].key, needs[q]) == 0;
      if (!has) {
        snprintf(err, errlen, "%s:%d: [curve %s] has no '%s': a %s curve needs %s", sc->path, c->line, c->name,
                 needs[q], balloon_scene_kind_name(sc->kind), sc->kind == SCENE_FOLDS ? "fold, param, from and to" : "param, from and to");
        return -1;
      }
    }
  }
  for (int i = 0; i < sc->ncommon; i++)
    if (check_value(sc, &sc->common[i], err, errlen) != 0) return -1;
  for (int k = 0; k < sc->ncurves; k++)
    for (int i = 0; i < sc->curves[k].nkv; i++)
      if (check_value(sc, &sc->curves[k].kv[i], err, errlen) != 0) return -1;
  if (check_column(sc, sc->x, sc->x_line, "x", err, errlen) != 0) return -1;
  if (check_column(sc, sc->y, sc->y_line, "y", err, errlen) != 0) return -1;
  return 0;
}

int balloon_scene_load_stream(FILE *fp, const char *path, scene *sc, char *err, size_t errlen)
{
  memset(sc, 0, sizeof *sc);
  if (strlen(path) >= sizeof sc->path) {
    snprintf(err, errlen, "%.60s...: the path is longer than %zu characters", path, sizeof sc->path - 1);
    return -1;
  }
  snprintf(sc->path, sizeof sc->path, "%s", path);
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  size_t blen = strlen(base);
  if (blen > 4 && strcmp(base + blen - 4, ".ini") == 0) blen -= 4;
  if (blen >= sizeof sc->name) {
    snprintf(err, errlen, "%s: the file name is longer than %zu characters", path, sizeof sc->name - 1);
    return -1;
  }
  memcpy(sc->name, base, blen);
  sc->name[blen] = '\0';
  if (!balloon_scene_plain_name(sc->name)) {
    snprintf(err, errlen, "%s: the scene's name '%s' (its file name without .ini) must be a plain name: not "
             "empty, . or .., no '/' or control characters", path, sc->name);
    return -1;
  }
  strcpy(sc->x, "delta0");
  strcpy(sc->y, "pe");
  sc->kind = SCENE_TRACE;

  /* inih's own limits, set for the whole program (only the main thread
   * loads scenes): stop at the first error, a line buffer of 64 KiB,
   * no continuation lines (an indented line is a line of its own) */
  ini_stop_on_first_error = 1;
  ini_use_stack = 0;
  ini_allow_realloc = 0;
  ini_max_line = MAX_LINE;
  ini_initial_alloc = MAX_LINE;
  ini_allow_multiline = 0;
  loader *L = calloc(1, sizeof *L);
  if (!L) {
    snprintf(err, errlen, "%s: out of memory", path);
    return -1;
  }
  L->sc = sc;
  L->fp = fp;
  L->hash = 1469598103934665603ull;
  int rc = ini_parse_stream(read_line, L, handler, L);
  int bad_read = ferror(fp);
  free(L->buf);
  sc->hash = L->hash;
  int ret = 0;
  if (L->msg[0]) {
    snprintf(err, errlen, "%s:%d: %s", path, L->msg_line, L->msg);
    ret = -1;
  } else if (rc > 0) {
    snprintf(err, errlen, "%s:%d: syntax error: expected KEY = VALUE, [SECTION], or a comment (; or #)", path, rc);
    ret = -1;
  } else if (rc < 0 || bad_read) {
    snprintf(err, errlen, "%s: cannot read: %s", path, strerror(errno ? errno : EIO));
    ret = -1;
  } else {
    /* the kind's own default columns where the scene names none */
    if (!sc->x_line && sc->kind == SCENE_SHAPES) strcpy(sc->x, "x");
    if (!sc->y_line && sc->kind == SCENE_SHAPES) strcpy(sc->y, "z");
    if (!sc->x_line && sc->kind == SCENE_SIMULATE) strcpy(sc->x, "turns");
    if (!sc->y_line && sc->kind == SCENE_MAP) strcpy(sc->y, "delta0");
    if (!sc->x_line && (sc->kind == SCENE_FOLDS || sc->kind == SCENE_MAP)) {
        const scene_kv *p = find_kv(&sc->curves[0], "param");
        if (p && strlen(p->value) < sizeof sc->x) strcpy(sc->x, p->value);
    }
    ret = scene_check(sc, L, err, errlen);
  }
  free(L);
  return ret;
}

int balloon_scene_load(const char *path, scene *sc, char *err, size_t errlen)
{
  FILE *fp = fopen(path, "r");
  if (!fp) {
    memset(sc, 0, sizeof *sc);
    snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
    return -1;
  }
  int rc = balloon_scene_load_stream(fp, path, sc, err, errlen);
  fclose(fp);
  return rc;
}

const char *balloon_scene_command(const scene *sc) { return kinds[sc->kind].command; }

const char *balloon_scene_output(const scene *sc) { return kinds[sc->kind].output; }

const char *balloon_scene_option(const scene *sc)
{
  return sc->kind == SCENE_MAP ? "--map" : sc->kind == SCENE_TRACE && sc->stability ? "--stability" : NULL;
}

int balloon_scene_flag_on(const scene_kv *kv)
{
  return strcmp(kv->value, "false") != 0 && strcmp(kv->value, "0") != 0;
}

int balloon_scene_flag_key(const char *key)
{
  return strcmp(key, "switch") == 0 || strcmp(key, "history") == 0 || strcmp(key, "animate") == 0;
}

