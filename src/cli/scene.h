/* scene.h — `--scene FILE [--curve NAME]` on a command line: a scene's
 * options (libballoon's scene reader, scene_file.h) put in front of the
 * user's. */
#ifndef BALLOON_CLI_SCENE_H
#define BALLOON_CLI_SCENE_H

#include "jobs.h"
#include "optable.h"
#include "scene_file.h"

/* `--scene FILE [--curve NAME]` on a command line: the arguments rewritten
 * as argv[0], then the scene's options ([model], [accuracy], and the named
 * curve's — the first by default), then the rest of the user's arguments,
 * which getopt reads later and so override the scene.  A curve of a scene
 * for another command (a trace scene given to solve, say) lends only its
 * model and accuracy; its own keys would be dropped, so that is an error
 * naming them.  Returns 0 and *out (malloc'ed, NULL-terminated; free with
 * scene_free_args) or −1 with the message printed.  Without --scene, *out
 * is NULL.  With the command's option tables (may be NULL), a word that
 * is another option's value (`--out --scene`) is not taken for --scene. */
int scene_args(const char *cmd, int argc, char **argv, int *out_argc, char ***out, const cli_table *tables);
void scene_free_args(int argc, char **argv);

/* A scene's KEY = VALUE as options pushed on a: "--KEY VALUE", a flag's
 * bare "--KEY" (nothing when it is off).  0, or −1 when memory ran out. */
int scene_push_kv(jobs_argv *a, const scene_kv *kv);

/* usage text for --scene and --curve */
extern const cli_opt scene_opts[];

/* run(argc, argv) with a --scene's options put in front (see scene_args). */
int scene_run(const char *cmd, int argc, char **argv, int (*run)(int, char **), const cli_table *tables);

#endif
