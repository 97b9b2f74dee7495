/* record.h — libballoon's answers as the records every face writes: a
 * solution, a spectrum and a trace's special points as JSON objects with
 * the field names and order of `balloon solve`, `balloon stability` and
 * special.json (docs/guide.md).  The command line prints them; the Python
 * module hands them to the user as dicts.  Not installed: its types are
 * jansson's. */
#ifndef BALLOON_RECORD_H
#define BALLOON_RECORD_H

#include <jansson.h>

#include "balloon/boundary.h"
#include "balloon/find.h"
#include "balloon/folds.h"
#include "balloon/map.h"
#include "balloon/profile.h"
#include "balloon/solve.h"
#include "balloon/stability.h"
#include "balloon/simulation.h"
#include "balloon/trace.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The model's parameters (gamma, h, dn, b, Lambda — "eyelet" or a number
 * — and eyelet_radius). */
json_t *balloon_record_parameters(const balloon_model *m);

/* One balloon found by s (its model, tolerances, method, integrator and
 * clock), with its profile pr: solve's JSON object; seconds and fallbacks
 * go into its cost. */
json_t *balloon_record_solution(balloon_solver *s, const balloon_solution *sol, const balloon_profile *pr,
                                double seconds, long fallbacks);

/* A balloon's error estimate (empty when there is none). */
json_t *balloon_record_error(const balloon_error_estimate *e);

/* One mode: re, im, error, kind, nodes. */
json_t *balloon_record_mode(const balloon_mode *m);

/* The spectrum md[0 .. in->count) of the balloon shot, found with o by s:
 * `balloon stability`'s JSON without its "seconds".  The modes that
 * decide stability are checked by the second method
 * (balloon_spectrum_confirm); with window_eps ≥ 0 (NAN: not) the resolved
 * modes past them with Re σ > −window_eps are added
 * (balloon_spectrum_window), *window_status (if not NULL) its status. */
json_t *balloon_record_stability(balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *o,
                                 const balloon_mode *md, const balloon_spectrum_info *in, double window_eps,
                                 int *window_status);

/* special.json: one object per special point of the trace. */
json_t *balloon_record_specials(const balloon_trace *t);

/* run.json of a trace: how it ended, where the time and the shots went,
 * the tolerances and the model it started from. */
json_t *balloon_record_trace_run(const balloon_trace *t);

/* branch.csv: its header and a line per row (17 digits), into fp.  0, or
 * −1 when fp reports a write error. */
int balloon_record_branch_csv(const balloon_trace *t, FILE *fp);

/* A simulation's files: series.csv (its header, a row of
 * balloon_simulation_series' values), snapshots.csv (its header, a
 * snapshot's nodes at time t), events.csv (every event of the motion). */
void balloon_record_series_header(FILE *fp);
void balloon_record_series_row(FILE *fp, const double v[BALLOON_SERIES_COLUMNS]);
void balloon_record_snapshots_header(FILE *fp);
void balloon_record_snapshot_rows(FILE *fp, double t, int nodes, const double *nodes8);
int balloon_record_events_csv(const balloon_motion *mo, FILE *fp);   /* 0, or −1 on a write error */

/* run.json of a simulation: complete, t_end, turns, elements, Lambda, the
 * start (s's record of it; start NULL: none), the disturbance (shape_name: the shape's
 * file, NULL for a mode), the loop-count changes, the axis passages (with
 * events), the energies and the cost (seconds: the whole run's). */
json_t *balloon_record_simulation_run(balloon_simulation *sim, balloon_solver *s, const balloon_solution *start,
                                      const char *shape_name, double seconds);

/* A solve's record read back as a start: pe, alpha, beta (0 when absent)
 * and l0 from the JSON object at path (or the first of an array), as
 * `balloon solve` writes it.  0, or −1 with the reason in err
 * ("PATH:LINE: ...", "PATH: no number 'pe' in the guess"). */
int balloon_record_read_guess(const char *path, balloon_shot *shot, char *err, size_t errlen);

/* A fold of a trace read back as the start of its continuation in a
 * second parameter: entry index of the trace's special.json at path (a
 * fold in pe or delta0, a real stability change as the fold in delta0 it
 * sits on, or a Hopf point), and the model the trace had there (its run.json
 * beside path, the traced parameter at the fold's value).  Each setting
 * by its option's name, its value as text (17 significant digits, or a
 * choice such as "eyelet"), for balloon_settings. */
enum { BALLOON_FOLD_SETTINGS = 8 };   /* at least balloon_model_setting_names' */
typedef struct {
  balloon_shot shot;        /* the fold's balloon */
  char fold[8];             /* its kind: "pe", "delta0", "hopf" or "krein" */
  double omega;             /* a Hopf point's (a Krein collision's) frequency */
  int n;                    /* settings */
  char name[BALLOON_FOLD_SETTINGS][16];   /* balloon_model_setting_names': "gamma", "Lambda", "eyelet-radius", … */
  char value[BALLOON_FOLD_SETTINGS][40];
} balloon_fold_start;

/* 0; or −1 with the reason in err and in *which what it concerns: 0 the
 * file (its JSON, or no run.json beside it), 1 the index (no such entry,
 * not a fold in pe or delta0 or a stability change that can be followed,
 * no balloon). */
int balloon_record_read_fold(const char *path, long index, balloon_fold_start *out, int *which, char *err,
                             size_t errlen);

/* A fold continuation's folds.csv (a column named param, then delta0, pe,
 * lambda_e, l0, alpha, beta, error) and a Hopf boundary's boundary.csv
 * (the same, omega before error, PARAM_error after it): 0, or −1 on a
 * write error. */
int balloon_record_folds_csv(const balloon_folds *f, const char *param, FILE *fp);
int balloon_record_boundary_csv(const balloon_boundary *b, const char *param, FILE *fp);

/* A Hopf boundary's special.json: its generalised Hopf points (where the
 * first Lyapunov coefficient changes sign; interpolated, "located": false)
 * and its end ("type": "end", complete, why). */
json_t *balloon_record_boundary_specials(const balloon_boundary *b, const char *param);

/* Their run.json: what was followed ("fold": "pe", "delta0" or "hopf"),
 * param, from, to, the points, rtol, evaluations, complete, reached,
 * seconds, and the model at q = from. */
json_t *balloon_record_folds_run(const balloon_folds *f, const char *param, double from, double to, double rtol,
                                 int complete, double seconds);
json_t *balloon_record_boundary_run(const balloon_boundary *b, const char *param, double from, double to,
                                    double rtol, int complete, double seconds);

/* A map's labels: map-labels.csv, a row per label (balloon_map_label's
 * fields, agrees: the check's count the label's, every mode resolved);
 * map-regions.csv, each label as a segment for the picture (x: its q,
 * sheet k moved k BALLOON_MAP_SHEET_SHIFT of the range to the right;
 * Δ0 over the stretch; branch its index, stable, unstable_count, sheet,
 * and text, the count, at its middle where the stretch is at least
 * BALLOON_MAP_TEXT_SPAN of the seed's Δ0 range long). */
int balloon_record_map_labels_csv(const balloon_map *m, const char *param, FILE *fp);
int balloon_record_map_regions_csv(const balloon_map *m, const char *param, FILE *fp);

/* A map's map.csv: branch (the curve's index), kind (balloon_map_kind_name),
 * a column named param, delta0, pe, omega, error; only the folds' curves
 * (which 0), the Hopf boundaries' (1), or all (−1).  0, or −1 on a write
 * error. */
int balloon_record_map_csv(const balloon_map *m, const char *param, int which, FILE *fp);

/* Its run.json: the range, the seed's Δ0 range and its points, every curve
 * (kind, the seed's entry, its points, how it ended, why), rtol, seconds,
 * and the model at q = from. */
json_t *balloon_record_map_run(const balloon_map *m, const char *param, double rtol);

/* Dump j as text: 2-space indent, 17 significant digits, keys in order
 * (free() it). */
char *balloon_record_text(const json_t *j);

#ifdef __cplusplus
}
#endif

#endif
