/* scene.c — a scene's options on a command line (see scene.h); the
 * scene files themselves are libballoon's (src/scene/scene_file.c). */
#define _POSIX_C_SOURCE 200809L
#include "scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "options.h"

int scene_push_kv(jobs_argv *a, const scene_kv *kv)
{
  /* a flag: KEY = false (or 0) gives nothing, anything else the bare option */
  const int flag = balloon_scene_flag_key(kv->key);
  if (flag && !balloon_scene_flag_on(kv)) return 0;
  return jobs_argv_push(a, cli_option_name(kv->key)) | (flag ? 0 : jobs_argv_push(a, strdup(kv->value)));
}

/* argv[k] is an option (of the tables) that takes the next word as its value */
static int takes_value(const cli_table *tables, const char *arg)
{
  if (!tables || strncmp(arg, "--", 2) != 0 || strchr(arg, '=')) return 0;
  return cli_tables_value(tables, arg + 2);
}

/* --scene or --curve at argv[k], as an option (not another option's value) */
static int scene_word(char **argv, int k, const char *word, const int *is_value)
{
  return !is_value[k] && strcmp(argv[k], word) == 0;
}

int scene_args(const char *cmd, int argc, char **argv, int *out_argc, char ***out, const cli_table *tables)
{
  *out = NULL;
  const char *path = NULL, *curve = NULL;
  /* which words are an option's value (the word after --out is a path,
   * even "--scene"), up to a "--" */
  int *is_value = calloc((size_t)argc + 1, sizeof *is_value);
  if (!is_value) return -1;
  for (int k = 1; k < argc; k++) {
    if (is_value[k]) continue;
    if (strcmp(argv[k], "--") == 0) {
      for (int j = k; j < argc; j++) is_value[j] = 1;
      break;
    }
    if ((strcmp(argv[k], "--scene") == 0 || strcmp(argv[k], "--curve") == 0 || takes_value(tables, argv[k])) &&
        k + 1 < argc)
      is_value[k + 1] = 1;
  }
  int rc = 0;
  for (int k = 1; k < argc && rc == 0; k++) {
    const int scene = scene_word(argv, k, "--scene", is_value), curve_word = scene_word(argv, k, "--curve", is_value);
    if ((scene || curve_word) && k + 1 == argc) {
      cli_error(cmd, "%s: needs a value", argv[k]);
      rc = -1;
    } else if (scene) {
      path = argv[k + 1];
    } else if (curve_word) {
      curve = argv[k + 1];
    }
  }
  if (rc) {
    free(is_value);
    return rc;
  }
  if (!path) {
    free(is_value);
    if (curve) {
      cli_error(cmd, "--curve needs --scene");
      return -1;
    }
    return 0;
  }
  scene *sc = malloc(sizeof *sc);
  char err[1400];
  const scene_curve *c = NULL;
  rc = -1;
  if (!sc || balloon_scene_load(path, sc, err, sizeof err) != 0) {
    cli_error(cmd, "--scene: %s", sc ? err : "out of memory");
    goto done;
  }
  for (int k = 0; k < sc->ncurves && !c; k++)
    if (!curve || strcmp(sc->curves[k].name, curve) == 0) c = &sc->curves[k];
  if (!c) {
    cli_error(cmd, "--curve: no [curve %s] in %s", curve, path);
    goto done;
  }
  const int own = strcmp(balloon_scene_command(sc), cmd) == 0;
  /* a curve of another command's scene: its own keys refused, named */
  char keys[600] = "";
  size_t n = 0;
  for (int k = 0; k < c->nkv && !own; k++)
    if (!balloon_scene_common_key(c->kv[k].key) && n < sizeof keys)
      n += (size_t)snprintf(keys + n, sizeof keys - n, "%s%s", n ? ", " : "", c->kv[k].key);
  if (n) {
    cli_error(cmd, "--scene: %s:%d: [curve %s] is for 'balloon %s' (a %s scene): its %s would "
              "not be used; give %s's own options, or run 'balloon %s --scene'", path, c->line, c->name,
              balloon_scene_command(sc), balloon_scene_kind_name(sc->kind), keys, cmd, balloon_scene_command(sc));
    goto done;
  }
  jobs_argv a = {0};
  int bad = jobs_argv_push(&a, strdup(argv[0]));
  for (int k = 0; k < sc->ncommon; k++) bad |= scene_push_kv(&a, &sc->common[k]);
  for (int k = 0; k < c->nkv; k++) bad |= scene_push_kv(&a, &c->kv[k]);
  if (own && balloon_scene_option(sc)) bad |= jobs_argv_push(&a, strdup(balloon_scene_option(sc)));
  for (int k = 1; k < argc; k++) {
    if (scene_word(argv, k, "--scene", is_value) || scene_word(argv, k, "--curve", is_value)) k++;
    else bad |= jobs_argv_push(&a, strdup(argv[k]));
  }
  if (bad) {
    cli_error(cmd, "out of memory");
    jobs_argv_free(&a);
    goto done;
  }
  *out_argc = a.n;
  *out = a.v;
  rc = 0;
done:
  free(sc);
  free(is_value);
  return rc;
}

void scene_free_args(int argc, char **argv)
{
  if (!argv) return;
  for (int k = 0; k < argc; k++) free(argv[k]);
  free(argv);
}

int scene_run(const char *cmd, int argc, char **argv, int (*run)(int, char **), const cli_table *tables)
{
  int n;
  char **v;
  if (scene_args(cmd, argc, argv, &n, &v, tables) != 0) return EXIT_USAGE;
  if (!v) return run(argc, argv);
  int rc = run(n, v);
  scene_free_args(n, v);
  return rc;
}

const cli_opt scene_opts[] = {
  CLI_HEADING("scene:"),
  {CLI_OPT_IGNORE, "scene", 0, CLI_NO_FLAG, 0, 0, NULL, NULL, NULL, "FILE",
   "take options from a scene file (data/scenes/); options given\nhere override it"},
  {CLI_OPT_IGNORE, "curve", 0, CLI_NO_FLAG, 0, 0, NULL, NULL, NULL, "NAME", "which [curve NAME] of the scene [the first]"},
  CLI_END,
};
