/* cmd_plot.c — `balloon plot`: pictures of traced curves.
 *
 * Reads one or more trace folders (branch.csv, special.json, run.json)
 * and draws one quantity against another for each, folds, branch points
 * and stability changes marked (a trace --stability's unstable rows
 * dashed), with axes, labels and a legend, as PNG and SVG through
 * PLplot's cairo devices; or, with --gif, each CSV a frame of an animated
 * GIF (PLplot's mem device, giflib), on axes fixed over the frames.  Each
 * picture is written to a temporary name and renamed, so an interrupted
 * run leaves no broken file. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>
#include <plplot.h>

#include "atomic.h"
#include "commands.h"
#include "optable.h"
#include "options.h"
#ifdef BALLOON_HAVE_GIF
#include "gif.h"
#endif

static const char *const CMD = "plot";

typedef struct {
  double *x, *y;
  int *branch;
  int *stable;       /* 1 stable, 0 unstable (a mode grows), 2 unresolved (none shown to grow, some
                        mode not resolved), −1 unknown (no such column, or its spectrum failed) */
  size_t n;
  double *cx, *cy;   /* stability changes: real (a real eigenvalue through 0) ... */
  size_t nc;
  double *hx, *hy;   /* ... Hopf (a pair across the imaginary axis) ... */
  size_t nh;
  double *kx, *ky;   /* ... and Krein (two pairs colliding on it, drag-free) */
  size_t nk;
  double *fx, *fy;   /* folds */
  size_t nf;
  double *bx, *by;   /* branch points */
  size_t nb;
  char *text;        /* with a column "text": each row's (TEXT_LEN each, "" for none), written at its point */
  char label[256];
} series;

enum { TEXT_LEN = 16 };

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

/* An operand: a CSV file, or a folder holding file (NULL: the first of
 * the tool's CSVs it has).  dir gets the folder its special.json and
 * run.json would be in. */
static int resolve(const char *arg, const char *file, char *path, size_t plen, char *dir, size_t dlen)
{
  struct stat st;
  if (stat(arg, &st) != 0) {
    cli_error(CMD, "%s: %s", arg, strerror(errno));
    return -1;
  }
  if (!S_ISDIR(st.st_mode)) {
    snprintf(path, plen, "%s", arg);
    snprintf(dir, dlen, "%s", arg);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0';
    else snprintf(dir, dlen, ".");
    return 0;
  }
  snprintf(dir, dlen, "%s", arg);
  static const char *const known[] = {"branch.csv", "folds.csv", "shape.csv", NULL};
  for (int k = 0; file ? k == 0 : known[k] != NULL; k++) {
    snprintf(path, plen, "%s/%s", arg, file ? file : known[k]);
    if (access(path, F_OK) == 0) return 0;
  }
  if (file) cli_error(CMD, "%s: no %s in this folder", arg, file);
  else cli_error(CMD, "%s: no branch.csv, folds.csv or shape.csv in this folder", arg);
  return -1;
}

static void free_series(series *s);

static int read_series(const char *arg, const char *file, const char *xs, const char *ys,
                       const char *label, series *s)
{
  char path[4400], dir[4200];
  memset(s, 0, sizeof *s);
  if (resolve(arg, file, path, sizeof path, dir, sizeof dir) != 0) return -1;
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
  const int cs = column_of(line, "stable"), cu = column_of(line, "unstable_count"), ct = column_of(line, "text");
  if (cx < 0 || cy < 0) {
    line[strcspn(line, "\r\n")] = '\0';
    cli_error(CMD, "%s: no column '%s'; its columns: %s", path, cx < 0 ? xs : ys, line);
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
      s->stable = realloc(s->stable, cap * sizeof *s->stable);
      if (ct >= 0) s->text = realloc(s->text, cap * TEXT_LEN);
      if (!s->x || !s->y || !s->branch || !s->stable || (ct >= 0 && !s->text)) {
        cli_error(CMD, "%s: out of memory", path);
        fclose(fp);
        free_series(s);
        return -1;
      }
    }
    double v[64];
    int empty[64], k = 0;
    /* fields split by hand: an empty one (a failed spectrum's) is a field too */
    for (char *tok = line; tok && k < 64; k++) {
      char *comma = strchr(tok, ',');
      if (comma) *comma = '\0';
      empty[k] = tok[strspn(tok, " \r\n")] == '\0';
      v[k] = strtod(tok, NULL);
      if (k == ct) snprintf(s->text + s->n * TEXT_LEN, TEXT_LEN, "%.*s", (int)strcspn(tok, "\r\n"), tok);
      tok = comma ? comma + 1 : NULL;
    }
    if (k <= cx || k <= cy || (cb >= 0 && k <= cb)) {
      cli_error(CMD, "%s:%d: too few columns", path, lineno);
      fclose(fp);
      free_series(s);
      return -1;
    }
    /* the data before PLplot sees them: finite numbers, a branch a whole number */
    if (!isfinite(v[cx]) || !isfinite(v[cy]) || empty[cx] || empty[cy]) {
      cli_error(CMD, "%s:%d: '%s' and '%s' must be finite numbers", path, lineno, xs, ys);
      fclose(fp);
      free_series(s);
      return -1;
    }
    if (cb >= 0 && !(v[cb] >= 0.0 && v[cb] <= 1e6 && v[cb] == floor(v[cb]))) {
      cli_error(CMD, "%s:%d: 'branch' must be a whole number from 0 to 1e6", path, lineno);
      fclose(fp);
      free_series(s);
      return -1;
    }
    s->x[s->n] = v[cx];
    s->y[s->n] = v[cy];
    s->branch[s->n] = cb >= 0 ? (int)v[cb] : 0;
    s->stable[s->n] = cs < 0 || cs >= k || empty[cs] || cu < 0 || cu >= k || v[cu] < 0.0 ? -1
                    : v[cs] != 0.0 ? 1 : v[cu] > 0.0 ? 0 : 2;
    s->n++;
  }
  fclose(fp);
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  json_t *sp = NULL;
  if (strcmp(base, "branch.csv") == 0) {
    snprintf(path, sizeof path, "%s/special.json", dir);
    sp = json_load_file(path, 0, NULL);
  }
  size_t i;
  json_t *o;
  json_array_foreach(sp, i, o) {
    json_t *jx = json_object_get(o, xs), *jy = json_object_get(o, ys);
    if (!json_is_number(jx) || !json_is_number(jy)) continue;
    const char *type = json_string_value(json_object_get(o, "type"));
    const int bp = type && strcmp(type, "branch_point") == 0, sc = type && strcmp(type, "stability_change") == 0;
    const char *kind = sc ? json_string_value(json_object_get(o, "kind")) : NULL;
    const int hopf = kind && strcmp(kind, "hopf") == 0, krein = kind && strcmp(kind, "krein") == 0;
    double **px = bp ? &s->bx : hopf ? &s->hx : krein ? &s->kx : sc ? &s->cx : &s->fx;
    double **py = bp ? &s->by : hopf ? &s->hy : krein ? &s->ky : sc ? &s->cy : &s->fy;
    size_t *cnt = bp ? &s->nb : hopf ? &s->nh : krein ? &s->nk : sc ? &s->nc : &s->nf;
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
      /* no run.json: the file's or folder's own name */
      char name[4200];
      snprintf(name, sizeof name, "%s", arg);
      size_t l = strlen(name);
      while (l > 1 && name[l - 1] == '/') name[--l] = '\0';
      const char *b = strrchr(name, '/');
      snprintf(s->label, sizeof s->label, "%s", b ? b + 1 : name);
    }
    json_decref(run);
  }
  return 0;
}

static void free_series(series *s)
{
  free(s->x); free(s->y); free(s->branch); free(s->stable); free(s->fx); free(s->fy); free(s->bx); free(s->by);
  free(s->cx); free(s->cy); free(s->hx); free(s->hy); free(s->kx); free(s->ky); free(s->text);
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
  if (strcmp(col, "re") == 0) return "growth rate Re #gs";
  if (strcmp(col, "im") == 0) return "frequency Im #gs";
  if (strcmp(col, "phi") == 0) return "mode shape #gf";
  if (strcmp(col, "z") == 0) return "height z";
  if (strcmp(col, "x") == 0) return "x";
  if (strcmp(col, "gamma") == 0) return "#gg";
  if (strcmp(col, "Lambda") == 0) return "#gL";
  if (strcmp(col, "turns") == 0) return "turns";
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
  /* (PLplot refuses a window whose width is not a finite number: ±1e308) */
  if (*end || end == b || !(r->hi > r->lo) || !isfinite(r->lo) || !isfinite(r->hi) || !isfinite(r->hi - r->lo) ||
      !(r->hi - r->lo > 1e-300 * fmax(1.0, fmax(fabs(r->lo), fabs(r->hi)))))
    goto bad;
  r->set = 1;
  return 0;
bad:
  cli_error(CMD, "%s: expected LO:HI with LO < HI, both finite and HI − LO a finite width, got '%s'", opt, text);
  return -1;
}

/* Where the legend goes; the box it takes (fractions of the viewport) and
 * how many points of the data it covers. */
typedef enum { LEG_AUTO, LEG_TOP_LEFT, LEG_TOP_RIGHT, LEG_BOTTOM_LEFT, LEG_BOTTOM_RIGHT, LEG_OUTSIDE, LEG_NONE } legend_place;
static const char *const legend_names[] = {"auto", "top-left", "top-right", "bottom-left", "bottom-right", "outside",
                                           "none", NULL};

typedef struct {
  legend_place place;
  double lw, lh;           /* its size, from pllegend */
  long covered, points;    /* data points (sampled along the curves) under it */
  int below;               /* outside, below the axes (else outside on the right) */
  double ax_w, ax_h;       /* the axes' size (fractions of the page) */
} legend_info;

/* the corner box in world coordinates of a w × h legend (viewport fractions) */
static void corner_box(legend_place p, double w, double h, const double win[4], double box[4])
{
  const double off = 0.02;
  double fx0 = p == LEG_TOP_LEFT || p == LEG_BOTTOM_LEFT ? off : 1.0 - off - w;
  double fy0 = p == LEG_BOTTOM_LEFT || p == LEG_BOTTOM_RIGHT ? off : 1.0 - off - h;
  box[0] = win[0] + fx0 * (win[1] - win[0]);
  box[1] = win[0] + (fx0 + w) * (win[1] - win[0]);
  box[2] = win[2] + fy0 * (win[3] - win[2]);
  box[3] = win[2] + (fy0 + h) * (win[3] - win[2]);
}

typedef struct {
  double box[4];           /* x0, x1, y0, y1 */
  long in, all;
} tally;

static void tally_point(tally *t, double x, double y)
{
  t->all++;
  t->in += x >= t->box[0] && x <= t->box[1] && y >= t->box[2] && y <= t->box[3];
}

/* data points inside box: every point, 4 samples along each segment, the
 * markers; their total into *total (if not NULL) */
static long count_in(const series *ss, int ns, const double box[4], long *total)
{
  tally t = {{box[0], box[1], box[2], box[3]}, 0, 0};
  for (int k = 0; k < ns; k++) {
    const series *s = &ss[k];
    for (size_t i = 0; i < s->n; i++) {
      tally_point(&t, s->x[i], s->y[i]);
      if (i + 1 < s->n && s->branch[i + 1] == s->branch[i])
        for (int j = 1; j < 5; j++)
          tally_point(&t, s->x[i] + (s->x[i + 1] - s->x[i]) * j / 5.0, s->y[i] + (s->y[i + 1] - s->y[i]) * j / 5.0);
    }
    for (size_t i = 0; i < s->nf; i++) tally_point(&t, s->fx[i], s->fy[i]);
    for (size_t i = 0; i < s->nb; i++) tally_point(&t, s->bx[i], s->by[i]);
  }
  if (total) *total = t.all;
  return t.in;
}

static int is_length(const char *col)
{
  return strcmp(col, "x") == 0 || strcmp(col, "y") == 0 || strcmp(col, "z") == 0 || strcmp(col, "r") == 0;
}

/* PLplot's Hershey markers: open circle (points), asterisk (fold), open
 * square (branch point), open triangle (a real stability change), open
 * diamond (a Hopf point), open star (a Krein collision) */
static const char SYM_POINT[] = "#(840)", SYM_FOLD[] = "#(728)", SYM_BRANCH[] = "#(841)", SYM_CHANGE[] = "#(842)",
                  SYM_HOPF[] = "#(843)", SYM_KREIN[] = "#(844)";

/* The legend's entries: one per curve (at most 16) and the styles' and
 * markers' (at most 7), each in its colour for line and marker. */
enum { MAX_LEGEND = 16 + 7 };
typedef struct {
  PLINT opts[MAX_LEGEND], colors[MAX_LEGEND], lstyles[MAX_LEGEND], symnum[MAX_LEGEND];
  PLFLT widths[MAX_LEGEND], symscales[MAX_LEGEND];
  const char *texts[MAX_LEGEND], *symbols[MAX_LEGEND];
  int n;
} legend;

static void legend_add(legend *lg, PLINT opt, PLINT color, PLINT lstyle, PLFLT width, const char *symbol,
                       const char *text)
{
  const int k = lg->n++;
  lg->opts[k] = opt;
  lg->colors[k] = color;
  lg->lstyles[k] = lstyle;
  lg->widths[k] = width;
  lg->symscales[k] = 1.0;
  lg->symnum[k] = 1;
  lg->symbols[k] = symbol;
  lg->texts[k] = text;
}

/* a readable palette on white: index 1 black for axes, then curve colours */
static const unsigned char palette[][3] = {{255, 255, 255}, {0, 0, 0}, {31, 119, 180}, {214, 39, 40}, {44, 160, 44},
                                           {148, 103, 189}, {255, 127, 14}, {140, 86, 75}, {227, 119, 194},
                                           {215, 215, 215}};
enum { PALETTE = sizeof palette / sizeof palette[0], FRAME_W = 900, FRAME_H = 650 };

/* A GIF's palette: the plot's colours first, then TINTS blends of each
 * with the white ground, for cairo's antialiased edges (matched to the
 * nearest, a line's edge takes a paler shade of its own colour, not a
 * neighbouring hue) */
enum { TINTS = 24, GIF_COLOURS = PALETTE + (PALETTE - 1) * TINTS };

static void gif_palette(unsigned char out[GIF_COLOURS][3])
{
  memcpy(out, palette, sizeof palette);
  int k = PALETTE;
  for (int c = 1; c < PALETTE; c++)
    for (int t = 1; t <= TINTS; t++) {
      const double w = (double)t / (TINTS + 1);   /* the colour's share */
      for (int a = 0; a < 3; a++) out[k][a] = (unsigned char)lround(w * palette[c][a] + (1.0 - w) * 255.0);
      k++;
    }
}

/* The picture on device into file, or with mem (FRAME_W × FRAME_H RGB,
 * white) into memory by PLplot's mem device */
/* The window of the curves ss: the given ranges, else the data's with a
 * margin (3 % in x, 5 % in y) */
static void window_of(const series *ss, int ns, range xr, range yr, double win[4])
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
  win[0] = xmin - dx;
  win[1] = xmax + dx;
  win[2] = ymin - dy;
  win[3] = ymax + dy;
}

/* Whether the curves ss can be drawn in their window (the given ranges,
 * else the data's): some point to draw, and a window PLplot can scale (a
 * finite width, within ±1e300: PLplot's own arithmetic overflows past it
 * and draws a broken picture).  0, or EXIT_USAGE with the column said. */
static int drawable(const series *ss, int ns, range xr, range yr, const char *xs, const char *ys)
{
  size_t points = 0;
  for (int k = 0; k < ns; k++) points += ss[k].n;
  if (points == 0) {
    cli_error(CMD, "nothing to draw: %s %s no rows of data", ns > 1 ? "the files" : ss[0].label,
              ns > 1 ? "have" : "has");
    return EXIT_USAGE;
  }
  double win[4];
  window_of(ss, ns, xr, yr, win);
  for (int a = 0; a < 2; a++) {
    const double lo = win[2 * a], hi = win[2 * a + 1];
    if (!(isfinite(hi - lo) && fabs(lo) <= 1e300 && fabs(hi) <= 1e300)) {
      cli_error(CMD, "'%s' runs from %g to %g: too wide to draw (a window within ±1e300 of finite width); "
                "give --%s", a ? ys : xs, lo, hi, a ? "ylim" : "xlim");
      return EXIT_USAGE;
    }
  }
  return 0;
}

/* The rows start..end−1 of a branch lo..hi−1 drawn as a smooth curve
 * through them (branch.csv's rows unchanged): a centripetal Catmull–Rom
 * spline in the window's own proportions, each row's tangent from its
 * neighbours on the branch (beyond the run too, so that the runs of one
 * branch join smoothly), SMOOTH pieces between rows; it passes through
 * every row and, centripetal, never loops or overshoots into a cusp.
 * Straight where two rows coincide. */
enum { SMOOTH = 8 };

static void smooth_line(const double *x, const double *y, size_t lo, size_t hi, size_t start, size_t end,
                        const double win[4])
{
  const size_t n = end - start;
  if (n < 3 && hi - lo < 3) {
    plline((PLINT)n, (PLFLT *)x + start, (PLFLT *)y + start);
    return;
  }
  const double sx = 1.0 / (win[1] - win[0]), sy = 1.0 / (win[3] - win[2]);
  double *px = malloc(sizeof(double) * (SMOOTH * n + 1)), *py = malloc(sizeof(double) * (SMOOTH * n + 1));
  if (!px || !py) {
    free(px);
    free(py);
    plline((PLINT)n, (PLFLT *)x + start, (PLFLT *)y + start);
    return;
  }
  size_t m = 0;
  for (size_t i = start; i + 1 < end; i++) {
    /* P0 P1 P2 P3 around the piece P1 → P2, the ends mirrored */
    const size_t i1 = i, i2 = i + 1;
    double P[4][2] = {{x[i1], y[i1]}, {x[i1], y[i1]}, {x[i2], y[i2]}, {x[i2], y[i2]}};
    if (i1 > lo) P[0][0] = x[i1 - 1], P[0][1] = y[i1 - 1];
    else P[0][0] = 2 * x[i1] - x[i2], P[0][1] = 2 * y[i1] - y[i2];
    if (i2 + 1 < hi) P[3][0] = x[i2 + 1], P[3][1] = y[i2 + 1];
    else P[3][0] = 2 * x[i2] - x[i1], P[3][1] = 2 * y[i2] - y[i1];
    double t[4] = {0.0};
    int degenerate = 0;
    for (int j = 1; j < 4; j++) {
      const double d = hypot((P[j][0] - P[j - 1][0]) * sx, (P[j][1] - P[j - 1][1]) * sy);
      t[j] = t[j - 1] + sqrt(d);
      degenerate |= !(d > 0.0) || !isfinite(d);
    }
    px[m] = x[i1];
    py[m++] = y[i1];
    if (degenerate) continue;   /* a straight piece */
    for (int k = 1; k < SMOOTH; k++) {
      const double tt = t[1] + (t[2] - t[1]) * k / SMOOTH;
      double out[2];
      for (int a = 0; a < 2; a++) {   /* Barry and Goldman's pyramid */
        const double A1 = ((t[1] - tt) * P[0][a] + (tt - t[0]) * P[1][a]) / (t[1] - t[0]);
        const double A2 = ((t[2] - tt) * P[1][a] + (tt - t[1]) * P[2][a]) / (t[2] - t[1]);
        const double A3 = ((t[3] - tt) * P[2][a] + (tt - t[2]) * P[3][a]) / (t[3] - t[2]);
        const double B1 = ((t[2] - tt) * A1 + (tt - t[0]) * A2) / (t[2] - t[0]);
        const double B2 = ((t[3] - tt) * A2 + (tt - t[1]) * A3) / (t[3] - t[1]);
        out[a] = ((t[2] - tt) * B1 + (tt - t[1]) * B2) / (t[2] - t[1]);
      }
      px[m] = out[0];
      py[m++] = out[1];
    }
  }
  px[m] = x[end - 1];
  py[m++] = y[end - 1];
  plline((PLINT)m, px, py);
  free(px);
  free(py);
}

/* the step of 1, 2 or 5 times a power of ten at or above x */
static double nice_step(double x)
{
  const double p = pow(10.0, floor(log10(x)));
  return x <= p ? p : x <= 2.0 * p ? 2.0 * p : x <= 5.0 * p ? 5.0 * p : 10.0 * p;
}

static void draw(const char *device, const char *file, unsigned char *mem, series *ss, int ns, const char *xs,
                 const char *ys, const char *title, range xr, range yr, int equal, int markers, legend_info *leg)
{
  double win[4];
  window_of(ss, ns, xr, yr, win);
  if (mem) {
    plsdev("memcairo");   /* cairo's antialiased text and lines, as the PNGs have */
    plsmem(FRAME_W, FRAME_H, mem);
  } else {
    plsdev(device);
    plsfnam(file);
    plsetopt("geometry", "900x650");
  }
  plscolbg(255, 255, 255);
  plinit();
  for (int c = 0; c < PALETTE; c++) plscol0(c, palette[c][0], palette[c][1], palette[c][2]);
  plcol0(1);
  plschr(0.0, 1.1);

  /* the legend's entries, and an estimate of its size (viewport fractions,
   * measured on this geometry: pllegend reports the true size after) */
  legend lg = {.n = 0};
  size_t longest = 0;
  int any_bp = 0, any_fold = 0, any_unstable = 0, any_unresolved = 0, any_change = 0, any_hopf = 0, any_krein = 0;
  for (int k = 0; k < ns; k++) {
    legend_add(&lg, markers ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE, 2 + k % 7, 1, 2.0, markers ? SYM_POINT : "",
               ss[k].label);
    size_t len = 0;   /* printed characters: PLplot escapes (#g, #d, #u, #(nnn)) take none or one */
    for (const char *c = ss[k].label; *c; c++) {
      if (c[0] == '#' && c[1] == '(') { c = strchr(c, ')') ? strchr(c, ')') : c + strlen(c) - 1; len++; }
      else if (c[0] == '#' && c[1]) { c++; len += c[0] == 'g'; }
      else len++;
    }
    if (len > longest) longest = len;
    any_bp |= ss[k].nb > 0;
    any_fold |= ss[k].nf > 0;
    any_change |= ss[k].nc > 0;
    any_hopf |= ss[k].nh > 0;
    any_krein |= ss[k].nk > 0;
    for (size_t i = 0; i < ss[k].n; i++) {
      any_unstable |= ss[k].stable[i] == 0;
      any_unresolved |= ss[k].stable[i] == 2;
    }
  }
  /* the line styles' and the markers' own entries, in black */
  if (any_unstable) legend_add(&lg, PL_LEGEND_LINE, 1, 2, 2.0, "", "unstable");
  if (any_unresolved) legend_add(&lg, PL_LEGEND_LINE, 1, 1, 0.6, "", "stability unresolved");
  if (any_fold) legend_add(&lg, PL_LEGEND_SYMBOL, 1, 1, 1.0, SYM_FOLD, "fold");
  if (any_bp) legend_add(&lg, PL_LEGEND_SYMBOL, 1, 1, 1.0, SYM_BRANCH, "branch point");
  if (any_change) legend_add(&lg, PL_LEGEND_SYMBOL, 1, 1, 1.0, SYM_CHANGE, "real stability change");
  if (any_hopf) legend_add(&lg, PL_LEGEND_SYMBOL, 1, 1, 1.0, SYM_HOPF, "Hopf point");
  if (any_krein) legend_add(&lg, PL_LEGEND_SYMBOL, 1, 1, 1.0, SYM_KREIN, "Krein collision");
  const int nl = lg.n;
  /* measured on the standard viewport of 900x650: 0.19 + 0.011 per
   * character wide, 0.071 per entry high; 10 % to spare */
  const double est_w = 1.1 * (0.19 + 0.0112 * (double)longest), est_h = 1.1 * (0.01 + 0.071 * nl);
  /* the axes: the standard viewport, at equal scales when asked (the
   * estimate above is for the standard one: scaled to this) */
  pladv(0);
  plvsta();
  PLFLT vx0, vx1, vy0, vy1, sw, sh;
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  sw = vx1 - vx0;
  sh = vy1 - vy0;
  const PLFLT std_x0 = vx0, std_y0 = vy0, std_y1 = vy1;   /* its margins hold the axes' labels */
  if (equal) {
    plvpas(vx0, vx1, vy0, vy1, (win[3] - win[2]) / (win[1] - win[0]));
    plgvpd(&vx0, &vx1, &vy0, &vy1);
  }
  const double fit_w = est_w * sw / (vx1 - vx0), fit_h = est_h * sh / (vy1 - vy0);
  if (leg->place == LEG_AUTO) {
    /* the corner whose box covers no data (fewest if every one does);
     * outside the axes when none is free */
    static const legend_place order[] = {LEG_TOP_RIGHT, LEG_TOP_LEFT, LEG_BOTTOM_RIGHT, LEG_BOTTOM_LEFT};
    long best = -1;
    for (int c = 0; c < 4; c++) {
      double box[4];
      corner_box(order[c], fit_w, fit_h, win, box);
      long n = count_in(ss, ns, box, NULL);
      if (best < 0 || n < best) {
        best = n;
        leg->place = order[c];
      }
    }
    if (best > 0 || fit_w > 0.96 || fit_h > 0.96) leg->place = LEG_OUTSIDE;
  }
  /* outside: on the right, the axes narrowed by its estimated width and a
   * margin, where that leaves them at least half the page wide; a wider one
   * (a long label) goes below the x axis's title, in as many columns as
   * fit, the axes raised by its height. The standard viewport's margins
   * are kept for the labels either way. */
  int below = 0, below_cols = 1, below_rows = 1;
  double below_off = 0.0;
  if (leg->place == LEG_OUTSIDE) {
    const double right = fmin(0.8, 0.97 - 0.03 - est_w * sw);
    /* (axes at equal scales narrower than the page keep their width beside it) */
    if (right - std_x0 >= 0.5 || (equal && vx1 - vx0 <= right - std_x0)) {
      plvpor(std_x0, right, std_y0, std_y1);
    } else {
      below = 1;
      below_cols = (int)fmax(1.0, fmin((double)nl, floor(0.97 / (1.4 * est_w * sw))));   /* columns spaced wider than the estimate */
      below_rows = (nl + below_cols - 1) / below_cols;
      const double leg_h = 1.1 * (0.01 + 0.071 * below_rows) * sh;
      const double y0 = fmin(std_y0 + leg_h + 0.02, 0.5 * (std_y0 + std_y1));
      plvpor(std_x0, std_x0 + sw, y0, std_y1);
      below_off = (std_y0 - 0.01) / (std_y1 - y0);   /* the x axis's labels, in the axes' heights */
    }
    if (equal) {
      plgvpd(&vx0, &vx1, &vy0, &vy1);
      plvpas(vx0, vx1, vy0, vy1, (win[3] - win[2]) / (win[1] - win[0]));
    }
  }
  plwind(win[0], win[1], win[2], win[3]);
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  leg->below = below;
  leg->ax_w = vx1 - vx0;
  leg->ax_h = vy1 - vy0;
  /* a narrow panel (an equal-scale side view) takes fewer x labels than
   * PLplot's own choice, which would run into each other: about one a
   * 25th of the page's width, at least two intervals */
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  const double xtick = vx1 - vx0 < 0.3 ? nice_step((win[1] - win[0]) / fmax(2.0, (vx1 - vx0) / 0.04)) : 0.0;
  plcol0(9);
  plbox("g", xtick, 0, "g", 0.0, 0);   /* a light grid under the curves */
  plcol0(1);
  plbox("bcnst", xtick, 0, "bcnstv", 0.0, 0);
  pllab(axis_title(xs), axis_title(ys), title ? title : "");
  for (int k = 0; k < ns; k++) {
    plcol0(2 + k % 7);
    plwidth(2.0);
    /* one line per branch (switched branches are separate pieces), in
     * runs of one stability: solid where stable (or unknown), dashed where
     * a mode grows, thin where unresolved; a run reaches the first point
     * of the next */
    if (markers) plstring((PLINT)ss[k].n, ss[k].x, ss[k].y, SYM_POINT);
    size_t start = 0, branch_lo = 0;
    for (size_t i = 1; i <= ss[k].n && !markers; i++) {
      const int new_branch = i == ss[k].n || ss[k].branch[i] != ss[k].branch[start];
      const int new_style = !new_branch && ss[k].stable[i] != ss[k].stable[start];
      if (!new_branch && !new_style) continue;
      const size_t end = new_style ? i + 1 : i;
      size_t branch_hi = end;   /* the branch's own end, for the tangents at the run's */
      while (branch_hi < ss[k].n && ss[k].branch[branch_hi] == ss[k].branch[start]) branch_hi++;
      pllsty(ss[k].stable[start] == 0 ? 2 : 1);
      plwidth(ss[k].stable[start] == 2 ? 0.6 : 2.0);
      smooth_line(ss[k].x, ss[k].y, branch_lo, branch_hi, start, end, win);
      if (new_branch) branch_lo = i;
      start = i;
    }
    pllsty(1);
    plwidth(1.0);
    for (size_t i = 0; ss[k].text && i < ss[k].n; i++)   /* a row's text beside its point */
      if (ss[k].text[i * TEXT_LEN] && ss[k].x[i] >= win[0] && ss[k].x[i] <= win[1] && ss[k].y[i] >= win[2] &&
          ss[k].y[i] <= win[3]) {
        plschr(0.0, 0.7);
        plptex(ss[k].x[i], ss[k].y[i], 1.0, 0.0, -0.15, ss[k].text + i * TEXT_LEN);
        plschr(0.0, 1.1);
      }
    if (ss[k].nf) plstring((PLINT)ss[k].nf, ss[k].fx, ss[k].fy, SYM_FOLD);
    if (ss[k].nb) plstring((PLINT)ss[k].nb, ss[k].bx, ss[k].by, SYM_BRANCH);
    if (ss[k].nc) plstring((PLINT)ss[k].nc, ss[k].cx, ss[k].cy, SYM_CHANGE);
    if (ss[k].nh) plstring((PLINT)ss[k].nh, ss[k].hx, ss[k].hy, SYM_HOPF);
    if (ss[k].nk) plstring((PLINT)ss[k].nk, ss[k].kx, ss[k].ky, SYM_KREIN);
  }
  leg->lw = leg->lh = 0.0;
  leg->covered = 0;
  count_in(ss, ns, win, &leg->points);
  if (leg->place != LEG_NONE) {
    PLFLT lw, lh;
    plcol0(1);
    const int two = nl > 7;   /* many curves: two smaller columns */
    PLINT pos = below ? PL_POSITION_OUTSIDE | PL_POSITION_BOTTOM
              : leg->place == LEG_OUTSIDE ? PL_POSITION_OUTSIDE | PL_POSITION_RIGHT
              : (leg->place == LEG_TOP_LEFT || leg->place == LEG_BOTTOM_LEFT ? PL_POSITION_LEFT : PL_POSITION_RIGHT)
                | (leg->place == LEG_BOTTOM_LEFT || leg->place == LEG_BOTTOM_RIGHT ? PL_POSITION_BOTTOM : PL_POSITION_TOP)
                | PL_POSITION_INSIDE;
    const int nrow = below ? below_rows : two ? (nl + 1) / 2 : 0;
    const int ncol = below ? below_cols : two ? 2 : 0;
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, pos, below ? 0.0 : 0.02,
             below ? below_off : 0.02, two ? 0.05 : 0.1, 0, 1, 1, nrow, ncol, nl, lg.opts, 1.0, two ? 0.6 : 0.9, two ? 1.6 : 2.0, 0.0, lg.colors,
             lg.texts, lg.colors, NULL, NULL, NULL, lg.colors, lg.lstyles, lg.widths, lg.colors, lg.symscales,
             lg.symnum, lg.symbols);
    leg->lw = lw;
    leg->lh = lh;
    if (leg->place != LEG_OUTSIDE) {
      double box[4];
      corner_box(leg->place, lw, lh, win, box);
      leg->covered = count_in(ss, ns, box, NULL);
    }
  }
  plend();
}

#ifdef BALLOON_HAVE_GIF
/* --gif's frames: n CSV (or folders) read as (xs, ys), and with xs2 a
 * second view (xs2, ys2) of each; each view's axes fixed over the frames
 * (its limits, or the range of them all with draw()'s margins) */
typedef struct {
  series *ss;
  int read;
  range xr, yr;
  int equal;
  int c0, c1;   /* the columns of its pictures kept: the first frame's ink and a margin */
} view;

static int view_read(view *v, char **paths, int n, const char *file, const char *xs, const char *ys)
{
  v->ss = calloc((size_t)n, sizeof *v->ss);
  if (!v->ss) {
    cli_error(CMD, "out of memory");
    return EXIT_USAGE;
  }
  for (; v->read < n; v->read++)
    if (read_series(paths[v->read], file, xs, ys, NULL, &v->ss[v->read]) != 0) return EXIT_USAGE;
  if (drawable(v->ss, n, v->xr, v->yr, xs, ys) != 0) return EXIT_USAGE;
  double win[4];   /* the window of all the frames, fixed for each */
  window_of(v->ss, n, v->xr, v->yr, win);
  v->xr = (range){win[0], win[1], 1};
  v->yr = (range){win[2], win[3], 1};
  return 0;
}

static void view_free(view *v)
{
  for (int k = 0; k < v->read; k++) free_series(&v->ss[k]);
  free(v->ss);
}

/* the columns with ink (not white) in a FRAME_W × FRAME_H picture, 24
 * pixels to spare each side */
static void ink_columns(const unsigned char *rgb, int *c0, int *c1)
{
  int lo = FRAME_W, hi = -1;
  for (int y = 0; y < FRAME_H; y++)
    for (int x = 0; x < FRAME_W; x++) {
      const unsigned char *p = rgb + 3 * ((size_t)FRAME_W * y + x);
      if (p[0] != 255 || p[1] != 255 || p[2] != 255) {
        if (x < lo) lo = x;
        if (x > hi) hi = x;
      }
    }
  *c0 = hi < 0 ? 0 : (lo - 24 > 0 ? lo - 24 : 0);
  *c1 = hi < 0 ? FRAME_W : (hi + 25 < FRAME_W ? hi + 25 : FRAME_W);
}

/* --gif: frame k of each view drawn (its title labels[k], or title), the
 * views' inked columns side by side, into FILE.gif */
static int animate(const char *out, char **paths, int n, const char *file, const char *xs, const char *ys,
                   const char *xs2, const char *ys2, const char **labels, int nlabels, const char *title,
                   const range lim[4], int aspect, int aspect2, int delay)
{
  char path[4200], why[256];
  snprintf(path, sizeof path, "%s.gif", out);
  if (cli_output_file(CMD, "--out", path) != 0) return EXIT_IO;
  const int nv = xs2 ? 2 : 1;
  view v[2] = {{.xr = lim[0], .yr = lim[1]}, {.xr = lim[2], .yr = lim[3]}};
  v[0].equal = aspect >= 0 ? aspect : is_length(xs) && is_length(ys);
  if (nv == 2) v[1].equal = aspect2 >= 0 ? aspect2 : aspect >= 0 ? aspect : is_length(xs2) && is_length(ys2);
  int rc = view_read(&v[0], paths, n, file, xs, ys);
  if (rc == 0 && nv == 2) rc = view_read(&v[1], paths, n, file, xs2, ys2);
  unsigned char *rgb[2] = {malloc(3 * (size_t)FRAME_W * FRAME_H), malloc(3 * (size_t)FRAME_W * FRAME_H)};
  unsigned char *frame = malloc(3 * (size_t)FRAME_W * FRAME_H * nv);
  if (rc == 0 && (!rgb[0] || !rgb[1] || !frame)) {
    cli_error(CMD, "out of memory");
    rc = EXIT_USAGE;
  }
  atomic_file af;
  int opened = 0, W = 0;
  gif_writer *g = NULL;
  legend_info leg = {.place = LEG_NONE};
  for (int k = 0; k < n && rc == 0; k++) {
    const char *t = k < nlabels && labels[k][0] ? labels[k] : title;
    for (int q = 0; q < nv; q++) {
      memset(rgb[q], 255, 3 * (size_t)FRAME_W * FRAME_H);
      /* two views: each its own name after the frame's title */
      char named[512];
      const char *vx = q ? xs2 : xs, *vy = q ? ys2 : ys;
      const char *view_name = strcmp(vx, "x") == 0 && strcmp(vy, "z") == 0   ? "side"
                              : strcmp(vx, "x") == 0 && strcmp(vy, "y") == 0 ? "from above"
                                                                             : NULL;
      /* lengths at unequal scales: said, not passed off as the shape */
      const char *scales = is_length(vx) && is_length(vy) && !v[q].equal ? " (scales unequal)" : "";
      if (nv == 2 && view_name)
        snprintf(named, sizeof named, "%s%s%s%s", t ? t : "", t && t[0] ? ", " : "", view_name, scales);
      else if (nv == 2) snprintf(named, sizeof named, "%s%s%s against %s", t ? t : "", t && t[0] ? ", " : "", vy, vx);
      draw(NULL, NULL, rgb[q], &v[q].ss[k], 1, vx, vy, nv == 2 ? named : t, v[q].xr, v[q].yr, v[q].equal, 0, &leg);
      if (k == 0) ink_columns(rgb[q], &v[q].c0, &v[q].c1);
    }
    if (k == 0) {
      for (int q = 0; q < nv; q++) W += v[q].c1 - v[q].c0;
      if (atomic_open(&af, path) != 0) {
        cli_error(CMD, "--out: cannot write '%s'", path);
        rc = EXIT_IO;
        break;
      }
      opened = 1;
      unsigned char colours[GIF_COLOURS][3];
      gif_palette(colours);
      if (!(g = gif_open(af.fp, W, FRAME_H, &colours[0][0], GIF_COLOURS, delay, why, sizeof why))) {
        cli_error(CMD, "--gif: %s", why);
        rc = EXIT_IO;
        break;
      }
    }
    for (int y = 0; y < FRAME_H; y++) {
      unsigned char *row = frame + 3 * (size_t)W * y;
      for (int q = 0; q < nv; q++) {
        const size_t w = (size_t)(v[q].c1 - v[q].c0);
        memcpy(row, rgb[q] + 3 * ((size_t)FRAME_W * y + v[q].c0), 3 * w);
        row += 3 * w;
      }
    }
    if (gif_frame(g, frame) != 0) {
      cli_error(CMD, "--out: cannot write '%s'", path);
      rc = EXIT_IO;
    }
  }
  const long unmatched = g ? gif_unmatched(g) : 0;
  /* the file: whole, or not at all */
  if (g && gif_close(g) != 0 && rc == 0) {
    cli_error(CMD, "--out: cannot write '%s'", path);
    rc = EXIT_IO;
  }
  if (opened && rc == 0 && atomic_commit(&af) != 0) {
    cli_error(CMD, "--out: cannot write '%s'", path);
    rc = EXIT_IO;
  } else if (opened && rc != 0) {
    atomic_abort(&af);
  }
  if (rc == 0)
    printf("plot: %s: %d frames of %d x %d (%d view%s), %.2f s each; %ld pixels off the palette (the nearest "
           "colour taken)\n", path, n, W, FRAME_H, nv, nv > 1 ? "s" : "", delay / 100.0, unmatched);
  for (int q = 0; q < nv; q++) view_free(&v[q]);
  free(rgb[0]);
  free(rgb[1]);
  free(frame);
  return rc;
}
#endif

static int plot(int argc, char **argv, const char **labels);

int cmd_plot(int argc, char **argv)
{
  const char **labels = calloc((size_t)argc + 1, sizeof *labels);
  if (!labels) {
    cli_error(CMD, "out of memory");
    return EXIT_USAGE;
  }
  const int rc = plot(argc, argv, labels);
  free(labels);
  return rc;
}

/* ---- the command ------------------------------------------------------------ */

typedef struct {
  const char *xs, *ys, *title, *out, *file, *xs2, *ys2;
  const char **labels;
  int nlabels, gif, markers, aspect;   /* aspect −1: by the columns */
  int aspect2;                         /* --gif's second view's (−1: as aspect) */
  int place;                /* legend_place */
  long delay;
  range xr, yr, xr2, yr2;
} plot_request;

static int label_option(const char *cmd, const char *name, const char *value, void *rq_)
{
  (void)cmd;
  (void)name;
  plot_request *rq = rq_;
  rq->labels[rq->nlabels++] = value;
  return 1;
}

#define RANGE_OPTION(fn, opt, field)                                                    \
  static int fn(const char *cmd, const char *name, const char *value, void *rq_)        \
  {                                                                                     \
    (void)cmd;                                                                          \
    (void)name;                                                                         \
    return parse_range(opt, value, &((plot_request *)rq_)->field) == 0 ? 1 : -1;        \
  }
RANGE_OPTION(xlim_option, "--xlim", xr)
RANGE_OPTION(ylim_option, "--ylim", yr)
RANGE_OPTION(xlim2_option, "--xlim2", xr2)
RANGE_OPTION(ylim2_option, "--ylim2", yr2)

static const char head[] =
  "usage: balloon plot [--x COLUMN] [--y COLUMN] [--title T] [--label L]... --out FILE (DIR|CSV)...\n"
  "\n"
  "  DIR...            folders the tool wrote: trace (branch.csv, special.json), folds\n"
  "                    (folds.csv) or a batch curve of shapes (shape.csv)\n"
  "  CSV...            or CSV files themselves (a solve --shape, a branch.csv)\n";
static const char *const aspects[] = {"equal", "auto", NULL};
static const int aspect_values[] = {1, 0};
static const int legend_values[] = {LEG_AUTO, LEG_TOP_LEFT, LEG_TOP_RIGHT, LEG_BOTTOM_LEFT, LEG_BOTTOM_RIGHT,
                                    LEG_OUTSIDE, LEG_NONE};

static const cli_opt plot_opts[] = {
  CLI_STRING("file", plot_request, file, "NAME", "the CSV in each folder [the first of branch.csv, folds.csv, shape.csv]"),
  CLI_STRING("x", plot_request, xs, "COLUMN", "its column along x [delta0]"),
  CLI_STRING("y", plot_request, ys, "COLUMN", "and along y [pe]"),
  CLI_CALL("label", label_option, "L", "legend entry for the next curve (empty, or none: from its run.json)"),
  CLI_STRING("title", plot_request, title, "T", "title over the plot"),
  CLI_CALL("xlim", xlim_option, "LO:HI", "the window in x [the data's range]"),
  CLI_CALL("ylim", ylim_option, "LO:HI", "and in y"),
  CLI_CHOICE("legend", plot_request, place, legend_names, legend_values, "WHERE",
             "auto | top-left | top-right | bottom-left | bottom-right | outside |\n"
             "none [auto: the corner that covers no data, else outside]"),
  CLI_CHOICE("aspect", plot_request, aspect, aspects, aspect_values, "A",
             "equal | auto [equal when both columns are lengths: x, y, z, r]"),
  CLI_CHOICE("aspect2", plot_request, aspect2, aspects, aspect_values, "A",
             "--gif's second view's [as --aspect]: auto with --ylim2 magnifies\n"
             "a view that would be a flat line (its title says so)"),
  CLI_FLAG("markers", plot_request, markers, "points, not lines (a spectrum, say)"),
  CLI_STRING("out", plot_request, out, "FILE", "the picture without extension: writes FILE.png and FILE.svg"),
  CLI_FLAG("gif", plot_request, gif, "each CSV a frame of an animated GIF, FILE.gif, on the axes of\n"
           "them all (or --xlim/--ylim); --label L: a frame's title"),
  CLI_STRING("x2", plot_request, xs2, "COLUMN", "with --gif, a second view of each frame beside the first ..."),
  CLI_STRING("y2", plot_request, ys2, "COLUMN", "... its y column"),
  CLI_CALL("xlim2", xlim2_option, "LO:HI", "its window in x"),
  CLI_CALL("ylim2", ylim2_option, "LO:HI", "and in y"),
  CLI_LONG("delay", plot_request, delay, CLI_NO_FLAG, 1, 65535, "CS", "a GIF frame's time, hundredths of a second [10]"),
  CLI_END,
};

/* The PNG and the SVG of the curves, written atomically; what was drawn said: 0 or an exit status. */
static int pictures(const plot_request *rq, char **paths, int ns)
{
  const int equal = rq->aspect >= 0 ? rq->aspect : is_length(rq->xs) && is_length(rq->ys);
  /* PLplot keeps a file name of at most 255 characters and asks for one
   * on stdin past it: a name that long is refused here */
  if (strlen(rq->out) + 32 > 255) {
    cli_error(CMD, "--out: '%.40s…' is %zu characters; at most 223 (PLplot's limit, with the temporary's suffix)",
              rq->out, strlen(rq->out));
    return EXIT_USAGE;
  }
  /* the pictures can be written: found now, not by PLplot's exit */
  char png[4200];
  snprintf(png, sizeof png, "%s.png", rq->out);
  if (cli_output_file(CMD, "--out", png) != 0) return EXIT_IO;
  series ss[16];
  for (int k = 0; k < ns; k++)
    if (read_series(paths[k], rq->file, rq->xs, rq->ys, k < rq->nlabels && rq->labels[k][0] ? rq->labels[k] : NULL,
                    &ss[k]) != 0) {
      for (int j = 0; j < k; j++) free_series(&ss[j]);
      return EXIT_USAGE;
    }
  int rc = drawable(ss, ns, rq->xr, rq->yr, rq->xs, rq->ys);
  if (rc != 0) {
    for (int k = 0; k < ns; k++) free_series(&ss[k]);
    return rc;
  }
  legend_info leg = {.place = (legend_place)rq->place};
  const char *ext[2] = {"png", "svg"}, *dev[2] = {"pngcairo", "svgcairo"};
  for (int f = 0; f < 2 && rc == 0; f++) {
    char final[4200], tmp[4300];
    snprintf(final, sizeof final, "%s.%s", rq->out, ext[f]);
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld.%s", rq->out, (long)getpid(), ext[f]);
    atomic_pending(tmp);   /* an interrupt removes it */
    /* the second picture keeps the first's place */
    draw(dev[f], tmp, NULL, ss, ns, rq->xs, rq->ys, rq->title, rq->xr, rq->yr, equal, rq->markers, &leg);
    const int moved = access(tmp, F_OK) == 0 && rename(tmp, final) == 0;
    atomic_pending(NULL);
    if (!moved) {
      cli_error(CMD, "--out: cannot write '%s'", final);
      unlink(tmp);
      rc = EXIT_IO;
    }
  }
  if (rc == 0)
    printf("plot: %s.png, %s.svg: %d curves, %s, legend %s%s (%.3f x %.3f of the axes) covering %ld of %ld data "
           "points; axes %.2f x %.2f of the page\n", rq->out, rq->out, ns, equal ? "equal scales" : "scales to fit",
           legend_names[leg.place], leg.below ? " below" : "", leg.lw, leg.lh, leg.covered, leg.points, leg.ax_w,
           leg.ax_h);
  for (int k = 0; k < ns && rc == 0; k++) printf("  curve %d: %s\n", k + 1, ss[k].label);
  for (int k = 0; k < ns; k++) free_series(&ss[k]);
  return rc;
}

static int plot(int argc, char **argv, const char **labels)
{
  plot_request rq = {.xs = "delta0", .ys = "pe", .labels = labels, .aspect = -1, .aspect2 = -1, .place = LEG_AUTO,
                     .delay = 10};
  const cli_table tables[] = {{plot_opts, 0}, {NULL, 0}};
  int first;
  const int pr = cli_parse_operands(CMD, argc, argv, tables, &rq, head, &first);
  if (pr != 0) return pr > 0 ? 0 : EXIT_USAGE;
  const int ns = argc - first;
  if (!rq.out || ns < 1) {
    cli_error(CMD, "give --out FILE and at least one folder or CSV file");
    return EXIT_USAGE;
  }
  if (rq.nlabels > ns) {
    cli_error(CMD, "--label: %d labels for %d %s", rq.nlabels, ns, rq.gif ? "frames" : "curves");
    return EXIT_USAGE;
  }
  if (rq.gif) {
#ifdef BALLOON_HAVE_GIF
    if (rq.markers) {
      cli_error(CMD, "--gif: frames are drawn as lines (--markers is for pictures)");
      return EXIT_USAGE;
    }
    if (!rq.xs2 != !rq.ys2) {
      cli_error(CMD, "--gif: a second view needs both --x2 and --y2");
      return EXIT_USAGE;
    }
    const range lim[4] = {rq.xr, rq.yr, rq.xr2, rq.yr2};
    return animate(rq.out, argv + first, ns, rq.file, rq.xs, rq.ys, rq.xs2, rq.ys2, labels, rq.nlabels, rq.title, lim,
                   rq.aspect, rq.aspect2, (int)rq.delay);
#else
    cli_error(CMD, "--gif: this build has no GIF encoder (giflib, Debian's libgif-dev)");
    return EXIT_USAGE;
#endif
  }
  if (rq.xs2 || rq.ys2 || rq.xr2.set || rq.yr2.set || rq.aspect2 >= 0) {
    cli_error(CMD, "--x2/--y2/--xlim2/--ylim2/--aspect2: a second view is for --gif");
    return EXIT_USAGE;
  }
  if (ns > 16) {
    cli_error(CMD, "at most 16 curves in one picture, got %d", ns);
    return EXIT_USAGE;
  }
  return pictures(&rq, argv + first, ns);
}

