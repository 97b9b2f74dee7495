/* pictures.c — the pictures commands ask of `balloon plot` (see pictures.h). */
#define _GNU_SOURCE
#include "pictures.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic.h"
#include "balloon/simulation.h"
#include "balloon/stability.h"

static const double pi = 3.14159265358979323846;

int pictures_draw(char *const *args, int quiet)
{
  char why[512];
  return jobs_spawn("/proc/self/exe", args, quiet ? JOBS_TO_NULL : JOBS_TO_STDERR, NULL, why, sizeof why) == 0 ? 0
                                                                                                                : -1;
}

void pictures_frames_init(pictures_frames *f)
{
  f->box[0] = f->box[1] = 0.0;
  f->box[2] = INFINITY;
  f->box[3] = -INFINITY;
  f->n = 0;
}

/* frame k's file in DIR/frames: NAME-NNNN followed by ext */
static void frame_path(char *path, size_t size, const char *dir, const char *name, int k, const char *ext)
{
  snprintf(path, size, "%s/frames/%s-%04d%s", dir, name, k, ext);
}

/* frame k's title */
static void frame_title(char *title, size_t size, double t)
{
  snprintf(title, size, "t = %.3f turns", t / (2.0 * pi));
}

int pictures_frame_csv(pictures_frames *f, const char *dir, int nodes, const double *snapshot)
{
  char path[4400];
  frame_path(path, sizeof path, dir, "frame", f->n++, ".csv");
  atomic_file af;
  if (atomic_open_here(&af, path) != 0) return -1;
  fprintf(af.fp, "s,x,y,z\n");
  double *box = f->box;
  for (int i = 0; i < nodes; i++) {
    const double *o = snapshot + (size_t)BALLOON_SNAPSHOT_COLUMNS * (size_t)i;
    fprintf(af.fp, "%.17g,%.17g,%.17g,%.17g\n", o[0], o[1], o[2], o[3]);
    box[0] = fmax(box[0], fabs(o[1]));
    box[1] = fmax(box[1], fabs(o[2]));
    box[2] = fmin(box[2], o[3]);
    box[3] = fmax(box[3], o[3]);
  }
  return atomic_commit(&af) == 0 ? 0 : -1;
}

/* the windows of every frame: x and y both in ±R, z over the run's range */
typedef struct { char xy[64], z[64]; } windows;

static windows windows_of(const double box[4])
{
  windows w;
  const double R = 1.05 * fmax(box[0], box[1]);
  snprintf(w.xy, sizeof w.xy, "%.6g:%.6g", -R, R);
  snprintf(w.z, sizeof w.z, "%.6g:%.6g", box[2] - 0.05 * R, box[3] + 0.05 * R);
  return w;
}

int pictures_animation(const pictures_frames *f, const char *dir, const double *times)
{
  const double *box = f->box;
  const int n = f->n;
  windows w = windows_of(box);
  char out[4400];
  snprintf(out, sizeof out, "%s/animation", dir);
  /* the view from above, unless the string never leaves its plane (a
   * drag-free balloon moved in its plane: a flat line there); one that
   * leaves it by less than a twentieth of its width, y magnified to fit
   * (the view's title says its scales are unequal) */
  const int flat = !(box[1] > 1e-9 * fmax(1.0, box[0]));
  const double R = 1.05 * fmax(box[0], box[1]);
  const int thin = !flat && box[1] < 0.05 * R;
  char y2[64];
  snprintf(y2, sizeof y2, "%.6g:%.6g", -1.1 * box[1], 1.1 * box[1]);
  char *fixed[] = {"balloon", "plot", "--gif", "--x", "x", "--y", "z", "--xlim", w.xy, "--ylim", w.z, "--out", out,
                   "--x2", "x", "--y2", "y", "--xlim2", w.xy, "--ylim2", thin ? y2 : w.xy, "--aspect2", "auto"};
  const size_t nfixed = sizeof fixed / sizeof fixed[0] - (flat ? 10 : thin ? 0 : 2);
  enum { TITLE = 64, PATH = 4400 };
  char **a = calloc(nfixed + 3 * (size_t)n + 1, sizeof *a);
  char *text = malloc((size_t)n * (TITLE + PATH));
  if (!a || !text) {
    free(a);
    free(text);
    return -1;
  }
  memcpy(a, fixed, sizeof fixed);
  size_t m = nfixed;
  for (int k = 0; k < n; k++) {   /* each frame's title, then the frames */
    char *title = text + (size_t)k * (TITLE + PATH), *csv = title + TITLE;
    frame_title(title, TITLE, times[k]);
    frame_path(csv, PATH, dir, "frame", k, ".csv");
    a[m++] = "--label";
    a[m++] = title;
  }
  for (int k = 0; k < n; k++) a[m++] = text + (size_t)k * (TITLE + PATH) + TITLE;
  a[m] = NULL;
  const int rc = pictures_draw(a, 1);
  free(a);
  free(text);
  return rc;
}

int pictures_frame_views(const pictures_frames *f, const char *dir, const double *times)
{
  windows w = windows_of(f->box);
  for (int k = 0; k < f->n; k++) {
    char csv[4400], side[4400], top[4400], title[128];
    frame_path(csv, sizeof csv, dir, "frame", k, ".csv");
    frame_path(side, sizeof side, dir, "side", k, "");
    frame_path(top, sizeof top, dir, "top", k, "");
    frame_title(title, sizeof title, times[k]);
    char *a[] = {"balloon", "plot", "--x", "x", "--y", "z", "--xlim", w.xy, "--ylim", w.z, "--legend", "none",
                 "--title", title, "--out", side, csv, NULL};
    char *b[] = {"balloon", "plot", "--x", "x", "--y", "y", "--xlim", w.xy, "--ylim", w.xy, "--legend", "none",
                 "--title", title, "--out", top, csv, NULL};
    if (pictures_draw(a, 1) != 0 || pictures_draw(b, 1) != 0) return -1;
  }
  return 0;
}

int pictures_series(const char *dir)
{
  char csv[4300], out[4300];
  snprintf(csv, sizeof csv, "%s/series.csv", dir);
  snprintf(out, sizeof out, "%s/series", dir);
  char *a[] = {"balloon", "plot", "--x", "turns", "--y", "pe", "--aspect", "auto", "--legend", "none",
               "--title", "eyelet tension in motion", "--out", out, csv, NULL};
  return pictures_draw(a, 0);
}

/* a frame's own name: frame-NNNN.csv, side-NNNN or top-NNNN .png/.svg */
static int is_frame(const char *n)
{
  int k;
  char ext[8];
  const int picture = sscanf(n, "side-%4d.%7s", &k, ext) == 2 || sscanf(n, "top-%4d.%7s", &k, ext) == 2;
  return (sscanf(n, "frame-%4d.%7s", &k, ext) == 2 && strcmp(ext, "csv") == 0) ||
         (picture && (strcmp(ext, "png") == 0 || strcmp(ext, "svg") == 0));
}

void pictures_remove_frames(const char *dir)
{
  char path[4300];
  snprintf(path, sizeof path, "%s/frames", dir);
  struct stat lst;
  if (lstat(path, &lst) != 0 || !S_ISDIR(lst.st_mode)) return;   /* (a link there is refused later, never entered) */
  DIR *d = opendir(path);
  if (!d) return;
  struct dirent *e;
  while ((e = readdir(d))) {
    if (!is_frame(e->d_name)) continue;
    char f[4600];
    snprintf(f, sizeof f, "%s/%s", path, e->d_name);
    unlink(f);
  }
  closedir(d);
}

/* an option and its value pushed on a (push_set: only when the value is set) */
static int push_pair(jobs_argv *a, const char *name, const char *value)
{
  return jobs_argv_push(a, strdup(name)) | jobs_argv_push(a, strdup(value));
}

static int push_set(jobs_argv *a, const char *name, const char *value)
{
  return value[0] ? push_pair(a, name, value) : 0;
}

/* A map's region labels in its legend: sample curves' stretches, the
 * number of growing modes written on each, a sheet beside the last */
#define REGIONS_LABEL "growing modes on sample curves (dashed: unstable; sheets side by side)"

/* A map scene's figure: each curve's folds and stability boundaries in
 * colours of their own (its map-folds.csv and map-hopf.csv), labelled so,
 * and its region labels (map-regions.csv) */
static int map_scene_args(jobs_argv *a, const scene *sc, const char *out)
{
  int bad = 0;
  for (int k = 0; k < sc->ncurves; k++) {
    const char *l = sc->curves[k].label;
    bad |= jobs_argv_push(a, strdup("--label")) | jobs_argv_push(a, jobs_str("%s%sfolds", l, *l ? ": " : ""));
    bad |= jobs_argv_push(a, strdup("--label")) |
           jobs_argv_push(a, jobs_str("%s%sstability boundaries", l, *l ? ": " : ""));
    bad |= jobs_argv_push(a, strdup("--label")) | jobs_argv_push(a, jobs_str("%s%s" REGIONS_LABEL, l, *l ? ": " : ""));
  }
  bad |= jobs_argv_push(a, strdup("--out")) | jobs_argv_push(a, jobs_str("%s/%s/figure", out, sc->name));
  bad |= jobs_argv_push(a, strdup("--"));
  for (int k = 0; k < sc->ncurves; k++)
    for (int f = 0; f < 3; f++)
      bad |= jobs_argv_push(a, jobs_str("%s/%s/curves/%s/map-%s.csv", out, sc->name, sc->curves[k].name,
                                        f == 2 ? "regions" : f ? "hopf" : "folds"));
  return bad;
}

int pictures_scene_args(jobs_argv *a, const char *self, const scene *sc, const char *out)
{
  int bad = jobs_argv_push(a, strdup(self)) | jobs_argv_push(a, strdup("plot"));
  if (sc->kind == SCENE_MAP) {
    bad |= push_pair(a, "--x", sc->x) | push_pair(a, "--y", sc->y) | push_set(a, "--title", sc->title);
    bad |= push_set(a, "--xlim", sc->xlim) | push_set(a, "--ylim", sc->ylim) | push_set(a, "--legend", sc->legend);
    return bad | map_scene_args(a, sc, out) ? -1 : 0;
  }
  bad |= push_pair(a, "--file", balloon_scene_output(sc)) | push_pair(a, "--x", sc->x) | push_pair(a, "--y", sc->y);
  bad |= push_set(a, "--title", sc->title) | push_set(a, "--xlim", sc->xlim) | push_set(a, "--ylim", sc->ylim);
  bad |= push_set(a, "--legend", sc->legend);
  /* a label for every curve, in order (plot pairs them by position; an
   * empty one is the curve's default) */
  for (int k = 0; k < sc->ncurves; k++)
    bad |= jobs_argv_push(a, strdup("--label")) | jobs_argv_push(a, strdup(sc->curves[k].label));
  bad |= jobs_argv_push(a, strdup("--out")) | jobs_argv_push(a, jobs_str("%s/%s/figure", out, sc->name));
  bad |= jobs_argv_push(a, strdup("--"));   /* the folders after it: a path that starts with '-' is no option */
  for (int k = 0; k < sc->ncurves; k++)
    bad |= jobs_argv_push(a, jobs_str("%s/%s/curves/%s", out, sc->name, sc->curves[k].name));
  return bad ? -1 : 0;
}

int pictures_spectrum(const char *base, const balloon_mode *md, const balloon_spectrum_info *in)
{
  char csv[4200], grow[4200], out[4200], title[256];
  snprintf(csv, sizeof csv, "%s-spectrum.csv", base);
  snprintf(grow, sizeof grow, "%s-spectrum-growing.csv", base);
  /* every mode, and the growing ones again in a file of their own: drawn
   * in a colour of their own */
  atomic_file af;
  for (int f = 0; f < 2; f++) {
    if (f == 1 && in->unstable == 0) break;
    if (atomic_open(&af, f ? grow : csv) != 0) return -1;
    fprintf(af.fp, "re,im,error\n");
    for (int k = 0; k < in->count; k++)
      if (!f || md[k].growing) fprintf(af.fp, "%.17g,%.17g,%.17g\n", md[k].re, md[k].im, md[k].error);
    if (atomic_commit(&af) != 0) return -1;
  }
  if (in->unstable == 0) unlink(grow);   /* an earlier run's */
  snprintf(out, sizeof out, "%s-spectrum", base);
  snprintf(title, sizeof title, "the lowest %d modes: %d growing", in->count, in->unstable);
  char *a1[] = {"balloon", "plot", "--x", "re", "--y", "im", "--markers", "--aspect", "auto", "--title", title, "--out",
                out, "--legend", "none", csv, NULL, NULL, NULL, NULL, NULL, NULL};
  if (in->unstable) {   /* the legend says which are which */
    char *with[] = {"auto", "--label", "modes", "--label", "growing", csv, grow};
    memcpy(a1 + 14, with, sizeof with);
  }
  if (pictures_draw(a1, 0) != 0) return -1;
  const int k = in->leading >= 0 ? in->leading : 0;
  const balloon_mode *m = &md[k];
  /* the main component: the largest in modulus */
  int comp = 0;
  double big[3] = {0.0, 0.0, 0.0};
  for (int j = 0; j < in->shape_points; j++)
    for (int a = 0; a < 3; a++) big[a] = fmax(big[a], hypot(m->shape[7 * j + 1 + a], m->shape[7 * j + 4 + a]));
  for (int a = 1; a < 3; a++)
    if (big[a] > big[comp]) comp = a;
  snprintf(csv, sizeof csv, "%s-mode.csv", base);
  if (atomic_open(&af, csv) != 0) return -1;
  fprintf(af.fp, "s,phi\n");
  for (int j = 0; j < in->shape_points; j++) fprintf(af.fp, "%.17g,%.17g\n", m->shape[7 * j], m->shape[7 * j + 1 + comp]);
  if (atomic_commit(&af) != 0) return -1;
  snprintf(out, sizeof out, "%s-mode", base);
  snprintf(title, sizeof title, "mode %d: #gs = %.6g %+.6gi, %s, %d nodes (its %c component)", k, m->re, m->im,
           balloon_mode_kind_name(m->kind), m->nodes, "xyz"[comp]);
  char *a2[] = {"balloon", "plot", "--x", "s", "--y", "phi", "--aspect", "auto", "--legend", "none",
                "--title", title, "--out", out, csv, NULL};
  return pictures_draw(a2, 0);
}


int pictures_map(const char *dir, const char *param)
{
  char folds[4300], hopf[4300], regions[4300], out[4300], title[160];
  snprintf(folds, sizeof folds, "%s/map-folds.csv", dir);
  snprintf(hopf, sizeof hopf, "%s/map-hopf.csv", dir);
  snprintf(regions, sizeof regions, "%s/map-regions.csv", dir);
  snprintf(out, sizeof out, "%s/map", dir);
  snprintf(title, sizeof title, "folds and stability boundaries in the (%s, #gD#d0#u) plane", param);
  char p[64];
  snprintf(p, sizeof p, "%s", param);
  char *a[] = {"balloon", "plot", "--x", p, "--y", "delta0", "--aspect", "auto", "--title", title, "--label", "folds",
               "--label", "stability boundaries", "--label", REGIONS_LABEL, "--out", out, "--", folds, hopf, regions,
               NULL};
  return pictures_draw(a, 0);
}
