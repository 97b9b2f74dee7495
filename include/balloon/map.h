/* map.h — the operating window in two parameters: every fold and Hopf
 * point of one seed curve followed as a second parameter q moves, with the
 * command line's policy: the object under `balloon folds --map`.
 *
 * The seed is the p_e–Δ0 curve at q = seed, traced with its stability
 * (balloon_trace, the command line's options) over a Δ0 range; each of
 * its folds (in p_e and in Δ0) is followed by balloon_folds and each
 * located Hopf point by balloon_boundary, from q = seed to q = to and to
 * q = from.  A real stability change sits on a fold in Δ0 and is that
 * fold's curve; a Hopf boundary that turns back and returns to q = seed at
 * another Hopf point of the seed is that point's too (followed once).  Krein points
 * (without drag) are not followed.  The curves are followed on
 * `threads` threads.
 *
 * Life cycle: create, run, read the curves and their rows, free. */
#ifndef BALLOON_MAP_H
#define BALLOON_MAP_H

#include <stddef.h>

#include "balloon/curve.h"
#include "balloon/solve.h"
#include "balloon/trace.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  balloon_param q;          /* the second parameter */
  double from, to;          /* its range */
  double seed;              /* the seed curve's q: each curve followed from there to q = to, and
                               (a seed inside the range) to q = from [from] */
  double delta0_from, delta0_to;   /* the seed curve's Δ0 range [−0.8, 0.45] */
} balloon_map_spec;

/* A spec with the seed's range of the command line: Δ0 from −0.8 to 0.45 (Fig. 3). */
balloon_map_spec balloon_map_spec_default(balloon_param q, double from, double to);

typedef struct {
  long max_steps;           /* each curve's steps at most [400] */
  double max_step;          /* a boundary's step at most (balloon_boundary_opts) [0.1] */
  int threads;              /* curves followed at once [0: the cores online, at most 8] */
  int samples;              /* the plane's regions labelled from this many sample curves (the
                               seed's p_e–Δ0 curve traced with stability at q evenly inside the
                               range) [5; 0: none] */
} balloon_map_opts;

balloon_map_opts balloon_map_defaults(void);

typedef enum { BALLOON_MAP_FOLD_PE, BALLOON_MAP_FOLD_DELTA0, BALLOON_MAP_HOPF, BALLOON_MAP_KREIN } balloon_map_kind;

/* "fold-pe", "fold-delta0", "hopf", "krein". */
const char *balloon_map_kind_name(balloon_map_kind kind);

/* A Hopf or Krein curve: a stability boundary (not a fold). */
static inline int balloon_map_boundary(balloon_map_kind kind)
{
  return kind == BALLOON_MAP_HOPF || kind == BALLOON_MAP_KREIN;
}

/* One curve: what it follows (the seed's special point `entry`, its
 * index in the seed's special.json), its rows (first .. first + count of
 * balloon_map_row_at), and how it ended (balloon_folds_end or
 * balloon_boundary_end, as the kind says; why in words, "" at q = to). */
typedef struct {
  balloon_map_kind kind;
  size_t entry;
  double to;                /* followed from the seed toward this end of the range */
  size_t first, count;
  int end;
  char why[256];
} balloon_map_curve;

/* One point of a curve (map.csv's columns after the curve's index). */
typedef struct {
  size_t curve;
  double q, delta0, pe, omega;   /* omega: a Hopf point's (0 for a fold) */
  double error;             /* the located value's error (a fold's in p_e or Δ0; a Hopf point's in Δ0) */
} balloon_map_row;

/* A point of codimension two where two curves of one sheet meet (the same
 * balloon on both, p_e within 1e-3 relative): two Hopf boundaries
 * crossing (a double Hopf point: two pairs on the axis at once, omega and
 * omega2), or a Hopf boundary crossing a fold in Δ0 (a fold–Hopf point: a
 * zero eigenvalue and a pair at once), found where their polylines cross
 * and interpolated there, not located; or two folds of a kind ending
 * together (a cusp, where they meet and vanish: their last points).
 * resolution: the longer of the two segments in Δ0 (the interpolation's
 * scale; a cusp's, the distance between the two ends). */
typedef enum {
  BALLOON_MAP_DOUBLE_HOPF, BALLOON_MAP_FOLD_HOPF, BALLOON_MAP_CUSP,
  BALLOON_MAP_GENERALISED_HOPF   /* on one Hopf boundary (curve = curve2), where its first Lyapunov
                                    coefficient changes sign: located by the boundary (boundary.h) */
} balloon_map_point_kind;

/* "double-hopf", "fold-hopf", "cusp", "generalised-hopf". */
const char *balloon_map_point_kind_name(balloon_map_point_kind kind);

typedef struct {
  balloon_map_point_kind kind;
  size_t curve, curve2;     /* the two curves */
  double q, delta0, pe, omega, omega2;
  double resolution;
  int located;              /* (a generalised Hopf point's, as its boundary says) */
} balloon_map_point;

/* A region's label: a stretch of one sample curve (at q) on one sheet
 * where every row has the same number of growing modes, every mode
 * resolved.  The sheets are the curve's pieces between its folds in Δ0
 * (sheet 0 from the seed range's delta0_from end; one (q, Δ0) may lie on
 * several sheets), so a label holds on its sheet only.  It is checked at
 * the stretch's middle row by a spectrum of that balloon with `balloon
 * stability`'s options (balloon_stability_resolved): check_unstable its
 * count (−1: failed), check_resolved whether every mode was resolved. */
typedef struct {
  size_t sample;            /* which sample curve (0 .. samples − 1) */
  double q;
  int sheet;
  double delta0_from, delta0_to;   /* the stretch's first and last rows */
  size_t rows;
  int unstable;
  double delta0, pe;        /* the middle row's balloon */
  int check_unstable, check_resolved;
} balloon_map_label;

/* The sample curves: each one's q, and how its trace ended (status
 * BALLOON_OK and end; else the status that stopped it). */
typedef struct {
  double q;
  int status;
  balloon_trace_end end;
  size_t rows, labels;
} balloon_map_sample;

/* The check found the label's count, every mode resolved. */
static inline int balloon_map_label_agrees(const balloon_map_label *l)
{
  return l->check_unstable == l->unstable && l->check_resolved;
}

/* In the map's picture each sheet k of a sample is drawn k times this
 * fraction of the range to the right of its q (sheets of one q side by
 * side). */
#define BALLOON_MAP_SHEET_SHIFT 0.005
/* and the count is written on a stretch at least this fraction of the seed's Δ0 range long */
#define BALLOON_MAP_TEXT_SPAN 0.015

typedef struct balloon_map balloon_map;

size_t balloon_map_labels(const balloon_map *m);
const balloon_map_label *balloon_map_label_at(const balloon_map *m, size_t i);
size_t balloon_map_samples(const balloon_map *m);
const balloon_map_sample *balloon_map_sample_at(const balloon_map *m, size_t i);

size_t balloon_map_points(const balloon_map *m);
const balloon_map_point *balloon_map_point_at(const balloon_map *m, size_t i);

/* NULL with *status BALLOON_EINVAL and *why the field at fault ("q", "from,
 * to", "seed", "delta0_from, delta0_to", "max_steps", "max_step", "threads", or the
 * model's), or BALLOON_ENOMEM. */
balloon_map *balloon_map_create(const balloon_solver *s, const balloon_map_spec *spec, const balloon_map_opts *opts,
                                int *status, const char **why);
void balloon_map_free(balloon_map *m);

/* The seed traced, then every curve followed and the sample curves
 * traced and labelled: BALLOON_OK (a curve that failed says so in its
 * end, a sample in its status), or the seed's failure (its status). */
int balloon_map_run(balloon_map *m);

const balloon_trace *balloon_map_seed(const balloon_map *m);   /* after run: the seed's rows and special points */
size_t balloon_map_curves(const balloon_map *m);
const balloon_map_curve *balloon_map_curve_at(const balloon_map *m, size_t i);
size_t balloon_map_rows(const balloon_map *m);
const balloon_map_row *balloon_map_row_at(const balloon_map *m, size_t i);
const balloon_model *balloon_map_model(const balloon_map *m);   /* at q = seed */
const balloon_map_spec *balloon_map_spec_of(const balloon_map *m);
double balloon_map_seconds(const balloon_map *m);   /* the whole run's wall time */

#ifdef __cplusplus
}
#endif

#endif
