/* folds.h — a fold of the p_e–Δ0 curve followed in a second parameter,
 * with the command line's policy: the object under `balloon folds`.
 *
 * What it owns: the first fold (from the straight string at a Δ0, up the
 * branch to the first fold of the kind asked; or the fold nearest a
 * balloon you give, or the balloon of a tension, along its branch either
 * way, holding and stepping along the other of p_e and l0), then the
 * fold followed in the parameter q by natural continuation
 * (<cont/foldcont.h>), each fold accepted only near its prediction (not
 * a jump to another fold), each with its error (balloon_location_error).
 * NULL options are the command line's defaults.
 *
 * Life cycle: create, run (or start, then iterate until it stops
 * returning CONT_CONTINUE), read the folds and how it ended, free. */
#ifndef BALLOON_FOLDS_H
#define BALLOON_FOLDS_H

#include <stddef.h>

#include "balloon/curve.h"
#include "balloon/solve.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  BALLOON_FOLD_IN_PE,       /* a minimum of p_e: where left and right balloons meet */
  BALLOON_FOLD_IN_DELTA0    /* a turning point in Δ0 (l0) */
} balloon_fold_kind;

typedef enum {
  BALLOON_FOLDS_FROM_STRAIGHT,   /* up from the straight string at start_delta0 */
  BALLOON_FOLDS_FROM_SHOT,       /* the fold nearest spec.shot along its branch */
  BALLOON_FOLDS_FROM_PE          /* the fold nearest the balloon of tension start_pe */
} balloon_folds_start;

typedef struct {
  balloon_fold_kind fold;
  balloon_param q;          /* the second parameter (a model parameter) */
  double from, to;          /* its range; the model starts at from */
  balloon_folds_start start;
  double start_delta0;      /* BALLOON_FOLDS_FROM_STRAIGHT [−0.7 by balloon_folds_spec_default] */
  balloon_shot shot;        /* BALLOON_FOLDS_FROM_SHOT */
  double start_pe;          /* BALLOON_FOLDS_FROM_PE ... */
  int has_delta0_guess;     /* ... the balloon nearest this Δ0 */
  double delta0_guess;
} balloon_folds_spec;

/* A spec with the command line's start: from the straight string at Δ0 = −0.7. */
balloon_folds_spec balloon_folds_spec_default(balloon_fold_kind fold, balloon_param q, double from, double to);

typedef struct {
  long max_steps;           /* parameter steps at most [400] */
} balloon_folds_opts;

balloon_folds_opts balloon_folds_defaults(void);

/* One fold on the curve (folds.csv's columns). */
typedef struct {
  double q, delta0, pe, lambda_e, l0, alpha, beta;
  double error;             /* the located value's (p_e or Δ0) error bound */
} balloon_fold_row;

typedef enum {
  BALLOON_FOLDS_END_NONE = -1,
  BALLOON_FOLDS_END_COMPLETE,   /* q reached to */
  BALLOON_FOLDS_END_STEPS,      /* max_steps ran out first: the rows so far */
  BALLOON_FOLDS_END_LOST,       /* the fold was lost (the fold curve may turn back in q) */
  BALLOON_FOLDS_END_NO_START,   /* no first fold: balloon_folds_why says what failed */
  BALLOON_FOLDS_END_FAILED      /* a fold without a profile, or no memory */
} balloon_folds_end;

/* Why there was no first fold. */
typedef enum {
  BALLOON_FOLDS_NO_BALLOON,     /* the starting balloon was not found (status: its solve's) */
  BALLOON_FOLDS_NO_FOLD_NEAR,   /* no fold of the kind near the starting balloon */
  BALLOON_FOLDS_NO_FOLD_ON_BRANCH   /* none on the branch up from the straight string */
} balloon_folds_why;

typedef struct balloon_folds balloon_folds;

/* A fold curve of s's model and configuration (s is cloned).  NULL with
 * *status BALLOON_EINVAL (why: the field at fault) or BALLOON_ENOMEM. */
balloon_folds *balloon_folds_create(const balloon_solver *s, const balloon_folds_spec *spec,
                                    const balloon_folds_opts *opts, int *status, const char **why);
void balloon_folds_free(balloon_folds *f);

/* The first fold: BALLOON_OK, or a status (balloon_folds_why says which
 * stage failed; the starting balloon at balloon_folds_start_shot). */
int balloon_folds_start_run(balloon_folds *f);
/* The whole fold curve: BALLOON_OK with the end in balloon_folds_end_of
 * (complete, steps, lost), or the first failure. */
int balloon_folds_run(balloon_folds *f);

size_t balloon_folds_rows(const balloon_folds *f);
const balloon_fold_row *balloon_folds_row_at(const balloon_folds *f, size_t i);
balloon_folds_end balloon_folds_end_of(const balloon_folds *f);
balloon_folds_why balloon_folds_why_of(const balloon_folds *f);
const balloon_shot *balloon_folds_start_shot(const balloon_folds *f);
/* the first fold (after start_run), q reached, the tracer's evaluations */
const balloon_fold_row *balloon_folds_first(const balloon_folds *f);
double balloon_folds_reached(const balloon_folds *f);
long balloon_folds_evaluations(const balloon_folds *f);
/* the model the fold curve started from (q at from) */
const balloon_folds_spec *balloon_folds_spec_of(const balloon_folds *f);

/* How it ended, in words naming q and where, with st (balloon_folds_run's
 * status) where it says more ("" when it got to q = to). */
const char *balloon_folds_why_text(const balloon_folds *f, int st);
const balloon_model *balloon_folds_model(const balloon_folds *f);

#ifdef __cplusplus
}
#endif

#endif
