/* cmd_plot.c — `balloon plot`: pictures of traced curves.
 *
 * Reads one or more trace folders (branch.csv, special.json, run.json)
 * and draws one quantity against another for each, folds and branch
 * points marked, with axes, labels and a legend, as PNG and SVG through
 * PLplot's cairo devices.  Each picture is written to a temporary name
 * and renamed, so an interrupted run leaves no broken file. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>
#include <plplot.h>

#include "commands.h"
#include "options.h"

static const char *const CMD = "plot";

static void usage(FILE *fp)
{
  fputs("usage: balloon plot [--x COLUMN] [--y COLUMN] [--title T] [--label L]... --out FILE DIR...\n"
        "\n"
        "  DIR...          trace folders (from `balloon trace --out DIR`)\n"
        "  --file NAME     the CSV in each folder [branch.csv; folds.csv, shape.csv]\n"
        "  --x, --y        its columns to plot [delta0, pe]\n"
        "  --label L       legend entry for the next DIR (default: from its run.json)\n"
        "  --title T       title over the plot\n"
        "  --xlim LO:HI, --ylim LO:HI   the window [the data's range]\n"
        "  --out FILE      the picture without extension: writes FILE.png and FILE.svg\n", fp);
}

typedef struct {
  double *x, *y;
  int *branch;
  size_t n;
  double *fx, *fy;   /* folds */
  size_t nf;
  double *bx, *by;   /* branch points */
  size_t nb;
  char label[256];
} series;

static int column_of(const char *header, const char *name)
{
  int k = 0;
  const char *p = header;
  size_t len = strlen(name);
  while (*p) {
    const char *e = strchr(p, ',');
    size_t l = e ? (size_t)(e - p) : strcspn(p, "\r\n");
    if (l == len && strncmp(p, name, len) == 0) return k;
    if (!e) break;
    p = e + 1;
    k++;
  }
  return -1;
}

static int read_series(const char *dir, const char *file, const char *xs, const char *ys,
                       const char *label, series *s)
{
  char path[4200];
  memset(s, 0, sizeof *s);
  snprintf(path, sizeof path, "%s/%s", dir, file);
  FILE *fp = fopen(path, "r");
  if (!fp) {
    cli_error(CMD, "%s: %s", path, strerror(errno));
    return -1;
  }
  char line[8192];
  if (!fgets(line, sizeof line, fp)) {
    cli_error(CMD, "%s: empty", path);
    fclose(fp);
    return -1;
  }
  int cx = column_of(line, xs), cy = column_of(line, ys), cb = column_of(line, "branch");
  if (cx < 0 || cy < 0) {
    cli_error(CMD, "%s: no column '%s'", path, cx < 0 ? xs : ys);
    fclose(fp);
    return -1;
  }
  size_t cap = 0;
  int lineno = 1;
  while (fgets(line, sizeof line, fp)) {
    lineno++;
    if (s->n == cap) {
      cap = cap ? 2 * cap : 1024;
      s->x = realloc(s->x, cap * sizeof *s->x);
      s->y = realloc(s->y, cap * sizeof *s->y);
      s->branch = realloc(s->branch, cap * sizeof *s->branch);
    }
    double v[64];
    int k = 0;
    for (char *tok = strtok(line, ","); tok && k < 64; tok = strtok(NULL, ",")) v[k++] = strtod(tok, NULL);
    if (k <= cx || k <= cy) {
      cli_error(CMD, "%s:%d: too few columns", path, lineno);
      fclose(fp);
      return -1;
    }
    s->x[s->n] = v[cx];
    s->y[s->n] = v[cy];
    s->branch[s->n] = cb >= 0 ? (int)v[cb] : 0;
    s->n++;
  }
  fclose(fp);
  snprintf(path, sizeof path, "%s/special.json", dir);
  json_t *sp = json_load_file(path, 0, NULL);
  size_t i;
  json_t *o;
  json_array_foreach(sp, i, o) {
    json_t *jx = json_object_get(o, xs), *jy = json_object_get(o, ys);
    if (!json_is_number(jx) || !json_is_number(jy)) continue;
    int bp = strcmp(json_string_value(json_object_get(o, "type")), "branch_point") == 0;
    double **px = bp ? &s->bx : &s->fx, **py = bp ? &s->by : &s->fy;
    size_t *cnt = bp ? &s->nb : &s->nf;
    *px = realloc(*px, (*cnt + 1) * sizeof **px);
    *py = realloc(*py, (*cnt + 1) * sizeof **py);
    (*px)[*cnt] = json_number_value(jx);
    (*py)[*cnt] = json_number_value(jy);
    (*cnt)++;
  }
  json_decref(sp);
  if (label) {
    snprintf(s->label, sizeof s->label, "%s", label);
  } else {
    snprintf(path, sizeof path, "%s/run.json", dir);
    json_t *run = json_load_file(path, 0, NULL);
    json_t *par = json_object_get(run, "parameters");
    if (par) {
      json_t *L = json_object_get(par, "Lambda");
      char lam[32];
      if (json_is_string(L)) snprintf(lam, sizeof lam, "#gL = #gl#de#u");
      else snprintf(lam, sizeof lam, "#gL = %g", json_number_value(L));
      snprintf(s->label, sizeof s->label, "#gg = %g, b = %g, d#dn#u = %g, %s",
               json_number_value(json_object_get(par, "gamma")), json_number_value(json_object_get(par, "b")),
               json_number_value(json_object_get(par, "dn")), lam);
    } else {
      snprintf(s->label, sizeof s->label, "%s", dir);
    }
    json_decref(run);
  }
  return 0;
}

static void free_series(series *s)
{
  free(s->x); free(s->y); free(s->branch); free(s->fx); free(s->fy); free(s->bx); free(s->by);
}

/* axis titles in PLplot's escape syntax for the usual columns */
static const char *axis_title(const char *col)
{
  if (strcmp(col, "delta0") == 0) return "#gD#d0#u";
  if (strcmp(col, "pe") == 0) return "eyelet tension p#de#u";
  if (strcmp(col, "lambda_e") == 0) return "eyelet stretch #gl#de#u";
  if (strcmp(col, "l0") == 0) return "l#d0#u";
  if (strcmp(col, "l1") == 0) return "l#d1#u";
  if (strcmp(col, "alpha") == 0) return "#ga";
  if (strcmp(col, "beta") == 0) return "#gb";
  if (strcmp(col, "r_max") == 0) return "r#dmax#u";
  if (strcmp(col, "lambda") == 0) return "stretch #gl";
  if (strcmp(col, "r") == 0) return "radial distance r";
  if (strcmp(col, "s") == 0) return "s";
  if (strcmp(col, "z") == 0) return "height z";
  if (strcmp(col, "x") == 0) return "x";
  if (strcmp(col, "gamma") == 0) return "#gg";
  return col;
}

typedef struct { double lo, hi; int set; } range;

static int parse_range(const char *opt, const char *text, range *r)
{
  char *end;
  r->lo = strtod(text, &end);
  if (*end != ':' || end == text) goto bad;
  const char *b = end + 1;
  r->hi = strtod(b, &end);
  if (*end || end == b || !(r->hi > r->lo) || !isfinite(r->lo) || !isfinite(r->hi)) goto bad;
  r->set = 1;
  return 0;
bad:
  cli_error(CMD, "%s: expected LO:HI with LO < HI, got '%s'", opt, text);
  return -1;
}

static void draw(const char *device, const char *file, series *ss, int ns, const char *xs,
                 const char *ys, const char *title, range xr, range yr)
{
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (int k = 0; k < ns; k++)
    for (size_t i = 0; i < ss[k].n; i++) {
      xmin = fmin(xmin, ss[k].x[i]); xmax = fmax(xmax, ss[k].x[i]);
      ymin = fmin(ymin, ss[k].y[i]); ymax = fmax(ymax, ss[k].y[i]);
    }
  double dx = 0.03 * (xmax - xmin + 1e-12), dy = 0.05 * (ymax - ymin + 1e-12);
  if (xr.set) { xmin = xr.lo; xmax = xr.hi; dx = 0.0; }
  if (yr.set) { ymin = yr.lo; ymax = yr.hi; dy = 0.0; }
  plsdev(device);
  plsfnam(file);
  plsetopt("geometry", "900x650");
  plscolbg(255, 255, 255);
  plinit();
  /* a readable palette on white: index 1 black for axes, then curve colours */
  static const int pal[][3] = {{255, 255, 255}, {0, 0, 0}, {31, 119, 180}, {214, 39, 40}, {44, 160, 44},
                               {148, 103, 189}, {255, 127, 14}, {140, 86, 75}, {227, 119, 194},
                               {215, 215, 215}};
  for (int c = 0; c < 10; c++) plscol0(c, pal[c][0], pal[c][1], pal[c][2]);
  plcol0(1);
  plschr(0.0, 1.1);
  plenv(xmin - dx, xmax + dx, ymin - dy, ymax + dy, 0, 0);
  plcol0(9);
  plbox("g", 0.0, 0, "g", 0.0, 0);   /* a light grid under the curves */
  plcol0(1);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  pllab(axis_title(xs), axis_title(ys), title ? title : "");
  PLINT colors[16], lstyles[16], sym_colors[16], opts[16];
  PLFLT widths[16], symscales[16];
  PLINT symnum[16];
  const char *texts[16], *symbols[16];
  int nl = 0;
  for (int k = 0; k < ns && k < 14; k++) {
    plcol0(2 + k % 7);
    plwidth(2.0);
    /* one line per branch (switched branches are separate pieces) */
    size_t start = 0;
    for (size_t i = 1; i <= ss[k].n; i++)
      if (i == ss[k].n || ss[k].branch[i] != ss[k].branch[start]) {
        plline((PLINT)(i - start), ss[k].x + start, ss[k].y + start);
        start = i;
      }
    plwidth(1.0);
    if (ss[k].nf) plstring((PLINT)ss[k].nf, ss[k].fx, ss[k].fy, "#(728)");   /* filled circle */
    if (ss[k].nb) plstring((PLINT)ss[k].nb, ss[k].bx, ss[k].by, "#(841)");   /* filled square */
    opts[nl] = PL_LEGEND_LINE;
    colors[nl] = 2 + k % 7;
    lstyles[nl] = 1;
    widths[nl] = 2.0;
    sym_colors[nl] = 1;
    symscales[nl] = 1.0;
    symnum[nl] = 1;
    symbols[nl] = "";
    texts[nl++] = ss[k].label;
  }
  int any_bp = 0, any_fold = 0;
  for (int k = 0; k < ns; k++) {
    any_bp |= ss[k].nb > 0;
    any_fold |= ss[k].nf > 0;
  }
  if (any_fold) {
    opts[nl] = PL_LEGEND_SYMBOL;
    colors[nl] = 1; lstyles[nl] = 1; widths[nl] = 1.0; sym_colors[nl] = 1;
    symscales[nl] = 1.0; symnum[nl] = 1; symbols[nl] = "#(728)"; texts[nl++] = "fold";
  }
  if (any_bp) {
    opts[nl] = PL_LEGEND_SYMBOL;
    colors[nl] = 1; lstyles[nl] = 1; widths[nl] = 1.0; sym_colors[nl] = 1;
    symscales[nl] = 1.0; symnum[nl] = 1; symbols[nl] = "#(841)"; texts[nl++] = "branch point";
  }
  PLFLT lw, lh;
  plcol0(1);
  /* many curves: two smaller columns, so the legend hides less of them */
  const int two = nl > 7;
  pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP | PL_POSITION_RIGHT
           | PL_POSITION_INSIDE, 0.02, 0.02, two ? 0.05 : 0.1, 0, 1, 1, two ? (nl + 1) / 2 : 0, two ? 2 : 0,
           nl, opts, 1.0, two ? 0.6 : 0.9, two ? 1.6 : 2.0, 1.0,
           colors, texts, colors, NULL, NULL, NULL, colors, lstyles, widths, sym_colors, symscales,
           symnum, symbols);
  (void)sym_colors;
  plend();
}

int cmd_plot(int argc, char **argv)
{
  static const struct option opts[] = {
    {"x", required_argument, NULL, 'x'}, {"y", required_argument, NULL, 'y'},
    {"title", required_argument, NULL, 't'}, {"label", required_argument, NULL, 'l'},
    {"out", required_argument, NULL, 'o'}, {"xlim", required_argument, NULL, 'X'},
    {"ylim", required_argument, NULL, 'Y'}, {"file", required_argument, NULL, 'f'},
    {"help", no_argument, NULL, 'h'}, {NULL, 0, NULL, 0}};
  range xr = {0, 0, 0}, yr = {0, 0, 0};
  const char *xs = "delta0", *ys = "pe", *title = NULL, *out = NULL, *file = "branch.csv";
  const char *labels[64] = {0};
  int nlabels = 0, c, idx;
  opterr = 0;
  optind = 1;
  while ((c = getopt_long(argc, argv, ":h", opts, &idx)) != -1) {
    switch (c) {
    case 'x': xs = optarg; break;
    case 'y': ys = optarg; break;
    case 't': title = optarg; break;
    case 'l': if (nlabels < 64) labels[nlabels++] = optarg; break;
    case 'o': out = optarg; break;
    case 'f': file = optarg; break;
    case 'X': if (parse_range("--xlim", optarg, &xr) != 0) return EXIT_USAGE; break;
    case 'Y': if (parse_range("--ylim", optarg, &yr) != 0) return EXIT_USAGE; break;
    case 'h': usage(stdout); return 0;
    default: cli_bad_option(CMD, c, argv, opts); return EXIT_USAGE;
    }
  }
  int ns = argc - optind;
  if (!out || ns < 1) {
    cli_error(CMD, "give --out FILE and at least one trace folder");
    return EXIT_USAGE;
  }
  if (ns > 14) {
    cli_error(CMD, "at most 14 curves in one picture, got %d", ns);
    return EXIT_USAGE;
  }
  series ss[14];
  for (int k = 0; k < ns; k++)
    if (read_series(argv[optind + k], file, xs, ys, k < nlabels ? labels[k] : NULL, &ss[k]) != 0) {
      for (int j = 0; j < k; j++) free_series(&ss[j]);
      return EXIT_USAGE;
    }
  int rc = 0;
  const char *ext[2] = {"png", "svg"}, *dev[2] = {"pngcairo", "svgcairo"};
  for (int f = 0; f < 2 && rc == 0; f++) {
    char final[4200], tmp[4300];
    snprintf(final, sizeof final, "%s.%s", out, ext[f]);
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld.%s", out, (long)getpid(), ext[f]);
    draw(dev[f], tmp, ss, ns, xs, ys, title, xr, yr);
    if (access(tmp, F_OK) != 0 || rename(tmp, final) != 0) {
      cli_error(CMD, "--out: cannot write '%s'", final);
      unlink(tmp);
      rc = EXIT_IO;
    }
  }
  for (int k = 0; k < ns; k++) free_series(&ss[k]);
  return rc;
}
