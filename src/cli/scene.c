/* scene.c — reading scene files with inih (see scene.h). */
#define _POSIX_C_SOURCE 200809L
#include "scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

typedef struct {
  scene *sc;
  char msg[256];
} loader;

static const char *const model_keys[] = {"gamma", "h", "dn", "b", "Lambda", "model", "eyelet-radius", NULL};
static const char *const accuracy_keys[] = {"rtol", "atol", "method", NULL};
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
  /* where each [curve NAME] header stands, for messages about its values */
  static char headers[SCENE_MAX_CURVES * 4][72];
  static int header_lines[SCENE_MAX_CURVES * 4];
  int nh = 0, lineno = 0;
  while (fgets(line, sizeof line, fp) && nh < SCENE_MAX_CURVES * 4) {
    lineno++;
    if (strncmp(line, "[curve ", 7) == 0) {
      char *end = strchr(line, ']');
      if (end) {
        *end = '\0';
        snprintf(headers[nh], sizeof headers[nh], "%.70s", line + 7);
        header_lines[nh++] = lineno;
      }
    }
  }
  rewind(fp);
  loader L = {sc, ""};
  int rc = ini_parse_file(fp, handler, &L);
  fclose(fp);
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
      if (strcmp(headers[j], sc->curves[k].name) == 0 && !sc->curves[k].line) sc->curves[k].line = header_lines[j];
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

static int is_model_or_accuracy(const char *key)
{
  return member(key, model_keys) || member(key, accuracy_keys);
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
    if (own || is_model_or_accuracy(c->kv[k].key)) push_opt(v, &n, &c->kv[k]);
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
