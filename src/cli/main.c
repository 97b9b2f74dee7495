/* main.c — the `balloon` program: dispatch to a subcommand. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "commands.h"
#include "options.h"

static void usage(FILE *fp)
{
  fputs("usage: balloon COMMAND [OPTIONS]\n"
        "\n"
        "commands:\n"
        "  solve     find a steady balloon (one JSON object on stdout)\n"
        "  trace     follow a solution curve through its folds (CSV + JSON in a folder)\n"
        "  folds     continue a fold in a second parameter (CSV in a folder)\n"
        "  stability the spectrum of one balloon's small motions (JSON on stdout)\n"
        "  simulate  a balloon in motion: disturbed, or ramped through a fold (a folder)\n"
        "  plot      pictures (PNG and SVG) of traced curves, folds marked\n"
        "  batch     the paper's figures from scene files, in parallel\n"
        "  version   print the program version\n"
        "\n"
        "'balloon COMMAND --help' lists a command's options.\n", fp);
}

/* `balloon plot` is balloon-plot, next to this program (plot_main.c):
 * exec it with argv = {"plot", options…}. */
static int run_plot(char **argv)
{
#ifdef BALLOON_HAVE_PLOT
  char path[4096];
  ssize_t n = readlink("/proc/self/exe", path, sizeof path - 16);
  if (n > 0) path[n] = '\0';
  char *slash = n > 0 ? strrchr(path, '/') : NULL;
  if (slash) {
    strcpy(slash + 1, "balloon-plot");
    execv(path, argv);
    fprintf(stderr, "balloon plot: cannot run %s: %s\n", path, strerror(errno));
  } else {
    fprintf(stderr, "balloon plot: cannot find this program's folder: %s\n", strerror(errno));
  }
  return EXIT_USAGE;
#else
  (void)argv;
  fprintf(stderr, "balloon plot: this balloon was built without PLplot (apt-get install libplplot-dev "
                  "plplot-driver-cairo, then rebuild)\n");
  return EXIT_USAGE;
#endif
}

int main(int argc, char **argv)
{
  if (argc < 2) {
    usage(stderr);
    return EXIT_USAGE;
  }
  const char *cmd = argv[1];
  if (strcmp(cmd, "solve") == 0) return cmd_solve(argc - 1, argv + 1);
  if (strcmp(cmd, "trace") == 0) return cmd_trace(argc - 1, argv + 1);
  if (strcmp(cmd, "folds") == 0) return cmd_folds(argc - 1, argv + 1);
  if (strcmp(cmd, "stability") == 0) return cmd_stability(argc - 1, argv + 1);
  if (strcmp(cmd, "batch") == 0) return cmd_batch(argc - 1, argv + 1);
  if (strcmp(cmd, "simulate") == 0) return cmd_simulate(argc - 1, argv + 1);
  if (strcmp(cmd, "plot") == 0) return run_plot(argv + 1);
  if (strcmp(cmd, "version") == 0 || strcmp(cmd, "--version") == 0) {
    printf("balloon %s\n", BALLOON_VERSION);
    return 0;
  }
  if (strcmp(cmd, "help") == 0 || strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
    /* `balloon help COMMAND` is `balloon COMMAND --help` */
    if (argc >= 3 && strcmp(cmd, "help") == 0) {
      static const char *const known[] = {"solve", "trace", "folds", "stability", "simulate", "plot", "batch", NULL};
      for (int k = 0; known[k]; k++)
        if (strcmp(argv[2], known[k]) == 0) {
          char *v[] = {argv[2], "--help", NULL};
          return main(3, (char *[]){argv[0], v[0], v[1], NULL});
        }
      fprintf(stderr, "balloon help: unknown command '%s'\n", argv[2]);
      usage(stderr);
      return EXIT_USAGE;
    }
    usage(stdout);
    return 0;
  }
  static const char *const commands[] = {"solve", "trace", "folds", "stability", "simulate", "plot", "batch", "version",
                                         "help", NULL};
  const char *near = cli_suggest(cmd, commands);
  if (near) {
    fprintf(stderr, "balloon: unknown command '%s' (did you mean '%s'?)\n", cmd, near);
    return EXIT_USAGE;
  }
  fprintf(stderr, "balloon: unknown command '%s'\n", cmd);
  usage(stderr);
  return EXIT_USAGE;
}
