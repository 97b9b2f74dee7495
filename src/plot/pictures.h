/* pictures.h — the pictures other commands ask of `balloon plot`: each
 * drawn by a child running this program's `plot` (only that child loads
 * PLplot).  A motion's frames (the string at every snapshot, as CSV, then
 * side and top views on common axes), its animation (one GIF of both
 * views), the eyelet tension's series, a spectrum and its leading mode,
 * and a scene's figure's command line for batch. */
#ifndef BALLOON_PLOT_PICTURES_H
#define BALLOON_PLOT_PICTURES_H

#include "balloon/stability.h"
#include "jobs.h"
#include "scene_file.h"

/* Run `balloon ARGS…` (args[0] the program's name, NULL-terminated) as a
 * child, its report on stderr (quiet: nowhere, its errors still on
 * stderr): 0 when it exits 0. */
int pictures_draw(char *const *args, int quiet);

/* The frames' common window: |x| max, |y| max, z min, z max over every
 * frame written. */
typedef struct {
  double box[4];
  int n;                  /* frames written */
} pictures_frames;

void pictures_frames_init(pictures_frames *f);

/* Frame f->n: a snapshot's nodes (nodes rows of BALLOON_SNAPSHOT_COLUMNS:
 * s, x, y, z first) into DIR/frames/frame-NNNN.csv, atomically; 0 or −1. */
int pictures_frame_csv(pictures_frames *f, const char *dir, int nodes, const double *snapshot);

/* Every frame's side (x–z) and top (x–y) view, DIR/frames/side-NNNN and
 * top-NNNN, on the same axes, titled by times[k] (in units of 1/Ω). */
int pictures_frame_views(const pictures_frames *f, const char *dir, const double *times);

/* DIR/animation.gif: the frames' side and top views, each frame titled;
 * the top view left out for a string that never leaves its plane. */
int pictures_animation(const pictures_frames *f, const char *dir, const double *times);

/* The most frames an animation takes. */
enum { PICTURES_ANIMATE_MAX = 2000 };

/* DIR/series.png: the eyelet tension of DIR/series.csv against turns. */
int pictures_series(const char *dir);

/* Remove the frames of an earlier run from DIR/frames (frame-NNNN.csv,
 * side-NNNN and top-NNNN pictures): a shorter run's would sit beside a
 * longer one's.  Nothing else there is touched. */
void pictures_remove_frames(const char *dir);

/* `stability --plot BASE`: BASE-spectrum.{csv,png,svg} (every mode, the
 * growing ones in a colour of their own) and BASE-mode.{csv,png,svg} (the
 * leading mode, or the lowest: its main component, the phase turned so
 * that the largest value is real); md with their shapes.  0 or −1. */
int pictures_spectrum(const char *base, const balloon_mode *md, const balloon_spectrum_info *in);

/* `folds --map`'s DIR/map.{png,svg}: delta0 against the parameter, the
 * folds' curves (DIR/map-folds.csv) and the Hopf boundaries'
 * (DIR/map-hopf.csv) each in a colour, a line per curve.  0 or −1. */
int pictures_map(const char *dir, const char *param);

/* A scene's figure: `SELF plot` with the scene's axes, limits, legend and
 * a label per curve, drawing OUT/NAME/figure from every curve's folder.
 * 0, or −1 when memory ran out. */
int pictures_scene_args(jobs_argv *a, const char *self, const scene *sc, const char *out);

#endif
