/* plot_main.c — balloon-plot, the program behind `balloon plot`.
 *
 * Plotting is a program of its own so that only it loads PLplot and the
 * libraries PLplot pulls in (cairo, freetype, qhull, …): `balloon` execs
 * it for `plot`, and every other command starts without them (measured:
 * 1.8 ms of a 5 ms start-up). */
#include <stdio.h>

#include "commands.h"

int main(int argc, char **argv)
{
  /* PLplot never reads stdin (it asks there for a device or a file name
   * it does not like) */
  if (!freopen("/dev/null", "r", stdin)) return 4;
  argv[0] = "plot";
  return cmd_plot(argc, argv);
}
