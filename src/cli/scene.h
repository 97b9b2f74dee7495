/* scene.h — scene files: everything a run needs, in commented INI.
 *
 *   [scene]     title, kind (trace | folds | shapes), x, y, xlim, ylim
 *   [model]     gamma h dn b Lambda model eyelet-radius   (defaults for every curve)
 *   [accuracy]  rtol atol method
 *   [curve NAME]  label, model keys (override), and the options of the
 *               curve's command (trace, folds or solve --shape)
 *
 * A scene becomes command lines: each key is the long option of the same
 * name, so a scene says nothing the command line could not.  Unknown
 * sections and keys, and keys that do not belong to the scene's kind,
 * are errors naming the file and line (inih reports the line of the
 * first line its handler refuses). */
#ifndef BALLOON_CLI_SCENE_H
#define BALLOON_CLI_SCENE_H

#include <stddef.h>

enum { SCENE_MAX_CURVES = 16, SCENE_MAX_KEYS = 48 };

typedef struct {
  char key[40];
  char value[200];
  int line;                      /* where it stands in the file */
} scene_kv;

typedef struct {
  char name[64];
  int line;                      /* of its [curve NAME] header */
  char label[128];
  scene_kv kv[SCENE_MAX_KEYS];   /* model keys and the command's own options */
  int nkv;
} scene_curve;

typedef enum { SCENE_TRACE, SCENE_FOLDS, SCENE_SHAPES } scene_kind;

typedef struct {
  char path[1024];
  char name[128];                /* file name without .ini */
  char title[200];
  scene_kind kind;
  char x[40], y[40], xlim[64], ylim[64];
  scene_kv common[SCENE_MAX_KEYS];   /* [model] and [accuracy] */
  int ncommon;
  scene_curve curves[SCENE_MAX_CURVES];
  int ncurves;
  unsigned long long hash;       /* FNV-1a of the file's bytes */
} scene;

/* Parse path; 0, or −1 with "FILE:LINE: message" in err. */
int scene_load(const char *path, scene *sc, char *err, size_t errlen);

/* The subcommand a curve of this scene runs. */
const char *scene_command(const scene *sc);

/* `--scene FILE [--curve NAME]` on a command line: the arguments rewritten
 * as argv[0], then the scene's options ([model], [accuracy], and the named
 * curve's — the first by default — those of its model always, its others
 * when the scene is for this command), then the rest of the user's
 * arguments, which getopt reads later and so override the scene.
 * Returns 0 and *out (malloc'ed, NULL-terminated; free with scene_free_args)
 * or −1 with the message printed.  Without --scene, *out is NULL. */
int scene_args(const char *cmd, int argc, char **argv, int *out_argc, char ***out);
void scene_free_args(int argc, char **argv);

/* usage text for --scene and --curve */
extern const char scene_usage[];

/* run(argc, argv) with a --scene's options put in front (see scene_args). */
int scene_run(const char *cmd, int argc, char **argv, int (*run)(int, char **));

#endif
