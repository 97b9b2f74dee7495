/* scene.c — reading scene files with inih (see scene.h). */
#define _POSIX_C_SOURCE 200809L
#include "scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "common.h"
#include "options.h"

typedef struct {
  scene *sc;
  char msg[256];
  char bad_section[72];    /* an unknown section, to be named at its header's line */
} loader;

static const char *const model_keys[] = {"gamma", "h", "dn", "b", "Lambda", "model", "eyelet-radius", NULL};
static const char *const accuracy_keys[] = {"rtol", "atol", "method", "accuracy", "integrator", "clock", NULL};
static const char *const trace_keys[] = {"param", "from", "to", "delta0", "l0", "pe", "delta0-guess",
                                         "start-pe", "switch", "max-points", "h0", "h-min", "h-max", NULL};
static const char *const folds_keys[] = {"fold", "param", "from", "to", "start-delta0", "steps", NULL};
static const char *const shapes_keys[] = {"delta0", "l0", "pe", "delta0-guess", "l0-max", "shape-points",
                                          "crossings", NULL};

static int member(const char *key, const char *const *set)
{
  for (; *set; set++)
    if (strcmp(key, *set) == 0) return 1;
  return 0;
}

static int is_model_or_accuracy_key(const char *key)
{
  return member(key, model_keys) || member(key, accuracy_keys);
}

static int add(scene_kv *kv, int *n, const char *key, const char *value)
{
  if (*n >= SCENE_MAX_KEYS) return -1;
  snprintf(kv[*n].key, sizeof kv[*n].key, "%s", key);
  snprintf(kv[*n].value, sizeof kv[*n].value, "%s", value);
  (*n)++;
  return 0;
}

static int handler(void *user, const char *section, const char *key, const char *value)
{
  loader *L = user;
  scene *sc = L->sc;
  if (strcmp(section, "scene") == 0) {
    if (strcmp(key, "title") == 0) snprintf(sc->title, sizeof sc->title, "%s", value);
    else if (strcmp(key, "x") == 0) snprintf(sc->x, sizeof sc->x, "%s", value);
    else if (strcmp(key, "y") == 0) snprintf(sc->y, sizeof sc->y, "%s", value);
    else if (strcmp(key, "xlim") == 0) snprintf(sc->xlim, sizeof sc->xlim, "%s", value);
    else if (strcmp(key, "ylim") == 0) snprintf(sc->ylim, sizeof sc->ylim, "%s", value);
    else if (strcmp(key, "kind") == 0) {
      if (strcmp(value, "trace") == 0) sc->kind = SCENE_TRACE;
      else if (strcmp(value, "folds") == 0) sc->kind = SCENE_FOLDS;
      else if (strcmp(value, "shapes") == 0) sc->kind = SCENE_SHAPES;
      else {
        snprintf(L->msg, sizeof L->msg, "kind must be trace, folds or shapes, not '%s'", value);
        return 0;
      }
    } else {
      snprintf(L->msg, sizeof L->msg, "unknown key '%s' in [scene]", key);
      return 0;
    }
    return 1;
  }
  if (strcmp(section, "model") == 0 || strcmp(section, "accuracy") == 0) {
    const char *const *set = section[0] == 'm' ? model_keys : accuracy_keys;
    if (!member(key, set)) {
      snprintf(L->msg, sizeof L->msg, "unknown key '%s' in [%s]", key, section);
      return 0;
    }
    if (add(sc->common, &sc->ncommon, key, value) != 0) {
      snprintf(L->msg, sizeof L->msg, "too many keys");
      return 0;
    }
    return 1;
  }
  if (strncmp(section, "curve ", 6) == 0 && section[6]) {
    const char *name = section + 6;
    scene_curve *c = NULL;
    for (int k = 0; k < sc->ncurves; k++)
      if (strcmp(sc->curves[k].name, name) == 0) c = &sc->curves[k];
    if (!c) {
      if (sc->ncurves >= SCENE_MAX_CURVES) {
        snprintf(L->msg, sizeof L->msg, "at most %d curves in a scene", SCENE_MAX_CURVES);
        return 0;
      }
      if (strspn(name, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") != strlen(name)) {
        snprintf(L->msg, sizeof L->msg, "curve name '%s': use letters, digits, '.', '_', '-'", name);
        return 0;
      }
      c = &sc->curves[sc->ncurves++];
      snprintf(c->name, sizeof c->name, "%s", name);
    }
    if (strcmp(key, "label") == 0) {
      snprintf(c->label, sizeof c->label, "%s", value);
      return 1;
    }
    const char *const *own = sc->kind == SCENE_TRACE ? trace_keys : sc->kind == SCENE_FOLDS ? folds_keys : shapes_keys;
    if (!member(key, model_keys) && !member(key, accuracy_keys) && !member(key, own)) {
      snprintf(L->msg, sizeof L->msg, "unknown key '%s' in [%s] for a %s scene", key, section,
               sc->kind == SCENE_TRACE ? "trace" : sc->kind == SCENE_FOLDS ? "folds" : "shapes");
      return 0;
    }
    if (add(c->kv, &c->nkv, key, value) != 0) {
      snprintf(L->msg, sizeof L->msg, "too many keys in [%s]", section);
      return 0;
    }
    return 1;
  }
  snprintf(L->msg, sizeof L->msg, "unknown section [%s]", section);
  snprintf(L->bad_section, sizeof L->bad_section, "%s", section);
  return 0;
}

/* Values: the model's and accuracy's through the same parser as the
 * command line (so the same rules), numbers as numbers, names from their
 * lists.  The message names the file and the key's line. */
static const char *const number_keys[] = {"from", "to", "delta0", "l0", "pe", "delta0-guess", "start-pe",
                                          "h0", "h-min", "h-max", "start-delta0", "l0-max", NULL};
static const char *const integer_keys[] = {"max-points", "steps", "shape-points", "crossings", NULL};

static int check_value(const scene *sc, const scene_kv *kv, char *err, size_t errlen)
{
  char where[1100];
  snprintf(where, sizeof where, "%s:%d", sc->path, kv->line);
  if (is_model_or_accuracy_key(kv->key)) {
    cli_common probe;
    cli_common_init(&probe);
    char msg[512] = "";
    cli_error_capture(msg, sizeof msg);
    int rc = cli_common_option(where, kv->key, kv->value, &probe);
    cli_error_capture(NULL, 0);
    if (rc < 0) {
      snprintf(err, errlen, "%s: %s", where, msg);
      return -1;
    }
    return 0;
  }
  if (member(kv->key, number_keys) || member(kv->key, integer_keys)) {
    char *end;
    double v = strtod(kv->value, &end);
    if (end == kv->value || *end || v != v || (member(kv->key, integer_keys) && v != (long)v)) {
      snprintf(err, errlen, "%s: '%s' needs a %s, not '%s'", where, kv->key,
               member(kv->key, integer_keys) ? "whole number" : "number", kv->value);
      return -1;
    }
  }
  return 0;
}

static int scene_check_values(const scene *sc, char *err, size_t errlen)
{
  for (int i = 0; i < sc->ncommon; i++)
    if (check_value(sc, &sc->common[i], err, errlen) != 0) return -1;
  for (int k = 0; k < sc->ncurves; k++)
    for (int i = 0; i < sc->curves[k].nkv; i++)
      if (check_value(sc, &sc->curves[k].kv[i], err, errlen) != 0) return -1;
  return 0;
}

int scene_load(const char *path, scene *sc, char *err, size_t errlen)
{
  memset(sc, 0, sizeof *sc);
  snprintf(sc->path, sizeof sc->path, "%s", path);
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  snprintf(sc->name, sizeof sc->name, "%s", base);
  char *dot = strrchr(sc->name, '.');
  if (dot && strcmp(dot, ".ini") == 0) *dot = '\0';
  strcpy(sc->x, "delta0");
  strcpy(sc->y, "pe");
  sc->kind = SCENE_TRACE;

  FILE *fp = fopen(path, "r");
  if (!fp) {
    snprintf(err, errlen, "%s: cannot open", path);
    return -1;
  }
  /* the kind decides which keys a curve may have: read [scene] kind first */
  char line[512];
  unsigned long long h = 1469598103934665603ull;
  int in_scene = 0;
  while (fgets(line, sizeof line, fp)) {
    for (const char *p = line; *p; p++) h = (h ^ (unsigned char)*p) * 1099511628211ull;
    if (line[0] == '[') in_scene = strncmp(line, "[scene]", 7) == 0;
    if (in_scene && strncmp(line, "kind", 4) == 0) {
      if (strstr(line, "folds")) sc->kind = SCENE_FOLDS;
      else if (strstr(line, "shapes")) sc->kind = SCENE_SHAPES;
    }
  }
  sc->hash = h;
  rewind(fp);
  /* where each [SECTION] header stands, for messages about its values
   * (inih reports a bad section at its first key) */
  static char headers[SCENE_MAX_CURVES * 4][72];
  static int header_lines[SCENE_MAX_CURVES * 4];
  /* and where each key stands: section (as inih names it), key, line */
  enum { MAX_LINES = 1024 };
  static char where_sec[MAX_LINES][72], where_key[MAX_LINES][40];
  static int where_line[MAX_LINES];
  int nh = 0, nw = 0, lineno = 0;
  char cur[72] = "";
  while (fgets(line, sizeof line, fp)) {
    lineno++;
    char *p = line + strspn(line, " \t");
    if (*p == '[') {
      char *end = strchr(p, ']');
      if (end) {
        *end = '\0';
        snprintf(cur, sizeof cur, "%.70s", p + 1);
        if (nh < SCENE_MAX_CURVES * 4) {
          snprintf(headers[nh], sizeof headers[nh], "%s", cur);
          header_lines[nh++] = lineno;
        }
      }
    } else if (*p && *p != ';' && *p != '#' && strchr(p, '=') && nw < MAX_LINES) {
      size_t k = strcspn(p, " \t=");
      snprintf(where_sec[nw], sizeof where_sec[nw], "%s", cur);
      snprintf(where_key[nw], sizeof where_key[nw], "%.*s", (int)(k < 39 ? k : 39), p);
      where_line[nw++] = lineno;
    }
  }
  rewind(fp);
  loader L = {sc, "", ""};
  int rc = ini_parse_file(fp, handler, &L);
  fclose(fp);
  if (rc > 0 && L.bad_section[0])
    for (int j = 0; j < nh; j++)
      if (strcmp(headers[j], L.bad_section) == 0) {
        rc = header_lines[j];
        break;
      }
  if (rc > 0) {
    snprintf(err, errlen, "%s:%d: %s", path, rc, L.msg[0] ? L.msg : "syntax error");
    return -1;
  }
  if (rc < 0) {
    snprintf(err, errlen, "%s: cannot read", path);
    return -1;
  }
  for (int k = 0; k < sc->ncurves; k++)
    for (int j = 0; j < nh; j++)
      if (strncmp(headers[j], "curve ", 6) == 0 && strcmp(headers[j] + 6, sc->curves[k].name) == 0 && !sc->curves[k].line)
        sc->curves[k].line = header_lines[j];
  for (int w = 0; w < nw; w++) {
    scene_kv *kv = NULL;
    int n = 0;
    if (strcmp(where_sec[w], "model") == 0 || strcmp(where_sec[w], "accuracy") == 0) {
      kv = sc->common;
      n = sc->ncommon;
    } else if (strncmp(where_sec[w], "curve ", 6) == 0) {
      for (int k = 0; k < sc->ncurves; k++)
        if (strcmp(sc->curves[k].name, where_sec[w] + 6) == 0) {
          kv = sc->curves[k].kv;
          n = sc->curves[k].nkv;
        }
    }
    for (int i = 0; i < n; i++)
      if (strcmp(kv[i].key, where_key[w]) == 0 && !kv[i].line) kv[i].line = where_line[w];
  }
  if (scene_check_values(sc, err, errlen) != 0) return -1;
  if (sc->ncurves == 0) {
    snprintf(err, errlen, "%s: no [curve NAME] section", path);
    return -1;
  }
  return 0;
}

const char *scene_command(const scene *sc)
{
  return sc->kind == SCENE_TRACE ? "trace" : sc->kind == SCENE_FOLDS ? "folds" : "solve";
}

static void push_opt(char **v, int *n, const scene_kv *kv)
{
  size_t len = strlen(kv->key) + 3;
  char *opt = malloc(len);
  snprintf(opt, len, "--%s", kv->key);
  v[(*n)++] = opt;
  if (strcmp(kv->key, "switch") != 0) v[(*n)++] = strdup(kv->value);
}

int scene_args(const char *cmd, int argc, char **argv, int *out_argc, char ***out)
{
  *out = NULL;
  const char *path = NULL, *curve = NULL;
  for (int k = 1; k + 1 < argc; k++) {
    if (strcmp(argv[k], "--scene") == 0) path = argv[k + 1];
    if (strcmp(argv[k], "--curve") == 0) curve = argv[k + 1];
  }
  for (int k = 1; k < argc; k++)
    if ((strcmp(argv[k], "--scene") == 0 || strcmp(argv[k], "--curve") == 0) && k + 1 == argc) {
      fprintf(stderr, "balloon %s: %s: needs a value\n", cmd, argv[k]);
      return -1;
    }
  if (!path) {
    if (curve) {
      fprintf(stderr, "balloon %s: --curve needs --scene\n", cmd);
      return -1;
    }
    return 0;
  }
  static scene sc;
  char err[1400];
  if (scene_load(path, &sc, err, sizeof err) != 0) {
    fprintf(stderr, "balloon %s: --scene: %s\n", cmd, err);
    return -1;
  }
  const scene_curve *c = &sc.curves[0];
  if (curve) {
    c = NULL;
    for (int k = 0; k < sc.ncurves; k++)
      if (strcmp(sc.curves[k].name, curve) == 0) c = &sc.curves[k];
    if (!c) {
      fprintf(stderr, "balloon %s: --curve: no [curve %s] in %s\n", cmd, curve, path);
      return -1;
    }
  }
  const int own = strcmp(scene_command(&sc), cmd) == 0;
  char **v = calloc((size_t)(argc + 2 * (sc.ncommon + c->nkv) + 2), sizeof *v);
  int n = 0;
  v[n++] = strdup(argv[0]);
  for (int k = 0; k < sc.ncommon; k++) push_opt(v, &n, &sc.common[k]);
  for (int k = 0; k < c->nkv; k++)
    if (own || is_model_or_accuracy_key(c->kv[k].key)) push_opt(v, &n, &c->kv[k]);
  for (int k = 1; k < argc; k++) {
    if (strcmp(argv[k], "--scene") == 0 || strcmp(argv[k], "--curve") == 0) {
      k++;
      continue;
    }
    v[n++] = strdup(argv[k]);
  }
  v[n] = NULL;
  *out_argc = n;
  *out = v;
  return 0;
}

void scene_free_args(int argc, char **argv)
{
  if (!argv) return;
  for (int k = 0; k < argc; k++) free(argv[k]);
  free(argv);
}

int scene_run(const char *cmd, int argc, char **argv, int (*run)(int, char **))
{
  int n;
  char **v;
  if (scene_args(cmd, argc, argv, &n, &v) != 0) return EXIT_USAGE;
  if (!v) return run(argc, argv);
  int rc = run(n, v);
  scene_free_args(n, v);
  return rc;
}

const char scene_usage[] =
  "scene:\n"
  "  --scene FILE      take options from a scene file (data/scenes/); options given\n"
  "                    here override it\n"
  "  --curve NAME      which [curve NAME] of the scene [the first]\n";
