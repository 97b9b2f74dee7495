/* cmd_stability.c — `balloon stability`: the spectrum of one steady
 * balloon's small motions, as JSON on stdout (stability.h). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "atomic.h"
#include "balloon/stability.h"
#include "balloon/status.h"
#include "commands.h"
#include "common.h"
#include "options.h"
#include "pictures.h"
#include "report.h"

static const char *const CMD = "stability";

typedef struct {
  cli_common c;
  cli_target t;
  const char *guess_path;
  long modes, points, cap;
  double tol;
  const char *modes_path, *plot_path;
  int method;               /* balloon_spectrum_method */
  double window;            /* --window EPS, or NAN */
} request;

static const char head[] =
  "usage: balloon stability [MODEL] (--delta0 D | --l0 L | --pe P [--delta0-guess D] | --guess FILE)\n"
  "                         [--count K] [--points N] [--modes FILE] [--plot FILE]\n"
  "\n"
  "The lowest K modes of the balloon's small motions (σ: growth rate re,\n"
  "frequency im, per unit t = Ω t̃), each with its error (its distance to the\n"
  "nearest eigenvalue at 1.5 times the resolution), whether it is mainly\n"
  "in-plane, out-of-plane or axial, and its nodes; `stable` when none grows\n"
  "and every one is resolved: the points are raised until each error is\n"
  "below 1e-6 (1 + |σ|) (`unresolved` counts those above it at --points-cap).\n"
  "Every growing mode and the lowest pair are computed again by a second,\n"
  "independent method (shooting on det M(σ) = 0): `shooting`, `confirmed`.\n"
  "Drag and drag-free, virgin and softened balloons (Λ = λ_e or fixed).\n"
  "\n";

static const cli_opt target_opts[] = {
  CLI_HEADING("which balloon:"),
  CLI_CALL("delta0", cli_target_call, "D", "(or --l0 L) the one reached from the straight string at that length"),
  CLI_CALL("l0", cli_target_call, "L", NULL),
  CLI_CALL("pe", cli_target_call, "P", "(with --delta0-guess D) the one of that eyelet tension nearest Δ0 = D"),
  CLI_CALL("delta0-guess", cli_target_call, "D", NULL),
  CLI_END,
};

static const char *const spectra[] = {"leading", "all", NULL};
static const int spectrum_values[] = {BALLOON_SPECTRUM_LEADING, BALLOON_SPECTRUM_ALL};

static int window_option(const char *cmd, const char *name, const char *value, void *request_)
{
  (void)name;
  request *rq = request_;
  if (!cli_number(cmd, "--window", value, &rq->window) || !(rq->window >= 0.0)) {
    cli_error(cmd, "--window: a damping rate ε >= 0, got '%s'", value);
    return -1;
  }
  return 1;
}

static const cli_opt stability_opts[] = {
  CLI_STRING("guess", request, guess_path, "FILE", "a solve's JSON (its p_e, α, l0), corrected at fixed l0"),
  CLI_HEADING("spectrum:"),
  CLI_LONG("count", request, modes, CLI_NO_FLAG, 1, 1000, "K", "how many, by increasing |σ| [20]"),
  CLI_LONG("points", request, points, CLI_NO_FLAG, 8, 400, "N", "Chebyshev intervals to start from, 8..400 [32]"),
  CLI_NUMBER("tol", request, tol, CLI_NO_FLAG, 0, 1e-2, "X",
             "raise them (× 1.5) until each mode's error is below X (1 + |σ|);\n"
             "0: keep them [1e-6]"),
  CLI_LONG("points-cap", request, cap, CLI_NO_FLAG, 8, 400, "N",
           "but not past N [108] (the check, at 1.5 times, may pass it); a mode\n"
           "still above X is counted unresolved"),
  CLI_CHOICE("spectrum", request, method, spectra, spectrum_values, "S",
             "leading (shift-invert Arnoldi) | all (dgeev, every eigenvalue\n"
             "of the discretisation) [leading]"),
  CLI_CALL("window", window_option, "EPS", "also every resolved mode beyond the lowest K with Re σ > −EPS\n"
           "(the whole discretisation's, by dgeev): `window`; a growing\n"
           "one there makes the balloon unstable too"),
  CLI_HEADING("output:"),
  CLI_STRING("modes", request, modes_path, "FILE", "every mode's shape (CSV: mode, re, im, kind, s, x_re, y_re,\n"
             "z_re, x_im, y_im, z_im; max |φ| = 1)"),
  CLI_STRING("plot", request, plot_path, "FILE", "pictures: FILE-spectrum (Im σ against Re σ) and FILE-mode\n"
             "(the leading mode's main component along s), PNG and SVG,\n"
             "with the CSVs they are drawn from"),
  CLI_END,
};

static const cli_table tables[] = {
  {cli_common_opts, offsetof(request, c)},
  {target_opts, offsetof(request, t)},
  {stability_opts, 0},
  {NULL, 0},
};

static int parse(int argc, char **argv, request *rq)
{
  memset(rq, 0, sizeof *rq);
  cli_common_init(&rq->c);
  rq->modes = 20;
  rq->window = NAN;
  const balloon_stability_opts d = balloon_stability_resolved();
  rq->points = d.points;
  rq->tol = d.tol;
  rq->cap = d.max_points;
  const int rc = cli_parse(CMD, argc, argv, tables, rq, head);
  if (rc != 0) return rc;
  if (cli_target_check(CMD, &rq->t, rq->guess_path) != 0) return -1;
  if (cli_common_finish(CMD, &rq->c) != 0) return -1;
  if (rq->modes_path && cli_output_file(CMD, "--modes", rq->modes_path) != 0) return -1;
  if (rq->plot_path) {
    char png[4200];
    snprintf(png, sizeof png, "%s-spectrum.png", rq->plot_path);
    if (cli_output_file(CMD, "--plot", png) != 0) return -1;
  }
  return 0;
}

/* --modes: every mode's shape, one row per mode and point */
static int write_modes(const char *path, const balloon_mode *md, const balloon_spectrum_info *in)
{
  atomic_file af;
  if (atomic_open(&af, path) != 0) return -1;
  fprintf(af.fp, "mode,re,im,kind,s,x_re,y_re,z_re,x_im,y_im,z_im\n");
  for (int k = 0; k < in->count; k++)
    for (int j = 0; j < in->shape_points; j++) {
      const double *r = md[k].shape + 7 * j;
      fprintf(af.fp, "%d,%.17g,%.17g,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", k, md[k].re, md[k].im,
              balloon_mode_kind_name(md[k].kind), r[0], r[1], r[2], r[3], r[4], r[5], r[6]);
    }
  return atomic_commit(&af) == 0 ? 0 : -1;
}

int cmd_stability(int argc, char **argv)
{
  request rq;
  const int pr = parse(argc, argv, &rq);
  if (pr != 0) return pr > 0 ? 0 : EXIT_USAGE;
  const double t0 = cli_now();
  balloon_solver *s = cli_common_solver(CMD, &rq.c);
  if (!s) return EXIT_NOSOLVE;
  balloon_solution sol;
  const int found = cli_find_balloon(CMD, &rq.t, rq.guess_path, s, &sol, "no balloon");
  if (found != 0) {
    balloon_solver_free(s);
    return found;
  }
  balloon_stability_opts o = balloon_stability_resolved();
  o.points = (int)rq.points;
  o.tol = rq.tol;
  o.max_points = (int)rq.cap;
  o.method = rq.method;
  o.shapes = rq.modes_path || rq.plot_path;
  balloon_mode *md = calloc((size_t)rq.modes, sizeof *md);
  balloon_spectrum_info in = {0};
  int st = md ? balloon_spectrum(s, &sol.shot, &o, md, (int)rq.modes, &in) : BALLOON_ENOMEM;
  if (st != BALLOON_OK) {
    cli_error(CMD, "no spectrum: %s", balloon_strerror(st));
    free(md);
    balloon_solver_free(s);
    return EXIT_NOSOLVE;
  }
  int ws;
  json_t *j = balloon_record_stability(s, &sol.shot, &o, md, &in, rq.window, &ws);
  if (in.unresolved && rq.tol > 0.0)
    cli_error(CMD, "note: %d of the %d modes are not resolved at %d points, --points-cap %ld reached (error above "
              "1e-6 (1 + |sigma|)); not called stable: raise --points-cap", in.unresolved, in.count, in.points, rq.cap);
  else if (in.unresolved)
    cli_error(CMD, "note: %d of the %d modes are not resolved at --points %ld (error above 1e-6 (1 + |sigma|)); "
              "not called stable: raise --points, or give --tol", in.unresolved, in.count, rq.points);
  if (ws != BALLOON_OK) cli_error(CMD, "note: --window: no whole spectrum: %s", balloon_strerror(ws));
  json_object_set_new(j, "seconds", json_real(cli_now() - t0));
  /* the shapes and pictures before the JSON: a failure to write them is the answer's */
  int rc = 0;
  if (rq.modes_path && write_modes(rq.modes_path, md, &in) != 0) {
    cli_error(CMD, "--modes: cannot write '%s': %s", rq.modes_path, atomic_last_reason());
    rc = EXIT_IO;
  }
  if (rc == 0 && rq.plot_path && pictures_spectrum(rq.plot_path, md, &in) != 0) {
    cli_error(CMD, "--plot: cannot draw '%s-spectrum' and '%s-mode' (balloon plot failed, or no PLplot)",
              rq.plot_path, rq.plot_path);
    rc = EXIT_IO;
  }
  if (rc == 0) rc = report_print(CMD, j) == 0 ? 0 : EXIT_IO;
  json_decref(j);
  balloon_modes_free(md, in.count);
  free(md);
  balloon_solver_free(s);
  return rc;
}
