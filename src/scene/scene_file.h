/* scene_file.h — scene files: everything a run needs, in commented INI
 * (libballoon's reader, shared by `balloon batch`, `--scene` and the
 * Python module's run_scene; not installed).
 *
 *   [scene]     title, kind (trace | folds | shapes | simulate | map), x, y, xlim, ylim, legend,
 *               stability (true | false: a trace scene's curves with --stability)
 *   [model]     gamma h dn b Lambda model eyelet-radius   (defaults for every curve)
 *   [accuracy]  rtol atol method accuracy integrator clock
 *   [curve NAME]  label, model keys (override), and the options of the
 *               curve's command (trace, folds, solve --shape or simulate)
 *
 * A scene becomes command lines: each key is the long option of the same
 * name, so a scene says nothing the command line could not.  The loader
 * stops at the first error and names its file and line: an unknown
 * section (even an empty one), an unknown or repeated key, a key that does
 * not belong to the scene's kind, a value the command line would refuse,
 * a plot column the scene's curves do not write, a name that is not a
 * plain name, a value too long to keep.  Nothing is cut short or dropped. */
#ifndef BALLOON_SCENE_FILE_H
#define BALLOON_SCENE_FILE_H

#include <stddef.h>
#include <stdio.h>

enum { SCENE_MAX_CURVES = 16, SCENE_MAX_KEYS = 48 };

typedef struct {
  char key[40];
  char value[256];
  int line;                      /* where it stands in the file */
} scene_kv;

typedef struct {
  char name[128];
  int line;                      /* of its [curve NAME] header */
  char label[256];
  scene_kv kv[SCENE_MAX_KEYS];   /* model keys and the command's own options */
  int nkv;
} scene_curve;

typedef enum { SCENE_TRACE, SCENE_FOLDS, SCENE_SHAPES, SCENE_SIMULATE, SCENE_MAP } scene_kind;

typedef struct {
  char path[1024];
  char name[256];                /* file name without .ini: a plain name */
  char title[256];
  scene_kind kind;
  char x[40], y[40], xlim[64], ylim[64];
  char legend[16];               /* where the legend goes ("" = the plot's choice) */
  int stability;                 /* stability = true: trace every curve with --stability
                                    (its unstable parts drawn dashed) */
  int x_line, y_line;
  scene_kv common[SCENE_MAX_KEYS];   /* [model] and [accuracy] */
  int ncommon;
  scene_curve curves[SCENE_MAX_CURVES];
  int ncurves;
  unsigned long long hash;       /* FNV-1a of the file's bytes */
} scene;

/* Parse path; 0, or −1 with "FILE:LINE: message" (or "FILE: message") in err. */
int balloon_scene_load(const char *path, scene *sc, char *err, size_t errlen);

/* The same from an open stream, path used for the name and in messages
 * (the fuzzing harness reads from memory through fmemopen). */
int balloon_scene_load_stream(FILE *fp, const char *path, scene *sc, char *err, size_t errlen);

/* Whether s can name a folder below the output: not empty, not . or ..,
 * no '/', no control characters. */
int balloon_scene_plain_name(const char *s);

/* A flag key's value (switch = true | false | 0 | anything else): on unless false or 0;
 * and whether a key is a flag (switch, history): an option without a value. */
int balloon_scene_flag_on(const scene_kv *kv);
int balloon_scene_flag_key(const char *key);

/* The subcommand a curve of this scene runs, and the file it writes (in
 * its folder: branch.csv, folds.csv, shape.csv or series.csv). */
const char *balloon_scene_command(const scene *sc);
const char *balloon_scene_output(const scene *sc);
/* The option the scene itself adds to its curves' command lines, or NULL:
 * "--stability" for a trace scene with stability = true, "--map" for a map
 * scene (its command is folds). */
const char *balloon_scene_option(const scene *sc);

/* Whether key is a [model] or [accuracy] key (balloon/settings.h's names);
 * the name of a kind in a scene file (trace, folds, shapes, simulate). */
int balloon_scene_common_key(const char *key);
const char *balloon_scene_kind_name(scene_kind k);

#endif
