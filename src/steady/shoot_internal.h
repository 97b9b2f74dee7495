/* shoot_internal.h — what the shot's files share: the shooter's state, a
 * CVODES instance and the options of one run.  The entry points are each
 * with its file: shoot_core.h (the CVODES core), shoot_quadrature.h (the
 * drag-free quadrature), shoot_dense.h (a shot's steps kept); shoot.c
 * (the kinds of shot) calls all three, the core calls the dense output,
 * and none calls back.  Private to libballoon. */
#ifndef BALLOON_SHOOT_INTERNAL_H
#define BALLOON_SHOOT_INTERNAL_H

#include <stdbool.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "balloon/shoot.h"
#include "rhs.h"
#include "shoot_dense.h"

enum { MAX_STATES = BALLOON_MAX_STATES, MAX_ROOTS = 5, CLOCKED = BALLOON_NSENS + 1, CLOCKED_L1 = 2 * (BALLOON_NSENS + 1),
       NINST = CLOCKED_L1 + 1 };

typedef enum { ROOT_KINK, ROOT_GROUND, ROOT_SIGMA, ROOT_AXIS, ROOT_TARGET } root_kind;

typedef struct balloon_quadrature balloon_quadrature;   /* shoot_quadrature.c */

typedef struct {
  void *cv;
  int n, ns;               /* states and sensitivities it was built for */
  int clocked;             /* steps in τ, with s as state n */
  int l1;                  /* clocked, no sensitivities, l1 = ∫ λ ds as state n + 1 */
  N_Vector y;
  N_Vector *yS;            /* cvodes method only */
  SUNNonlinearSolver nls, nlsS;
  SUNMatrix A;             /* BDF only: Newton's matrix and its solver */
  SUNLinearSolver LS;
  int nroots;
  N_Vector q;              /* quadrature l1 = ∫ λ ds, sampled shots only */
  int quad_on;
} instance;

struct balloon_shooter {
  SUNContext ctx;
  const balloon_model *model;
  balloon_sens_method method;
  balloon_integrator integrator;
  double rtol, atol;
  instance inst[NINST];     /* by sensitivity count, the clocked ones from CLOCKED on, and
                               CLOCKED_L1: clocked with l1 as a state */
  balloon_clock clock;

  /* the shot in progress */
  balloon_rhs rhs;
  int n, ns;
  balloon_param q_of[BALLOON_NSENS];       /* sensitivity column → quantity */
  balloon_param_dir term[BALLOON_NSENS];
  root_kind roots[MAX_ROOTS];
  int nroots;
  int rhs_status;
  int clocked;                            /* this shot steps in τ */
  int l1_state;                           /* ... and carries l1 as state n + 1 */
  double inv_pe;                          /* 1/p_e: ds/dτ = p/p_e */
  double s_target;                        /* ROOT_TARGET: the next s to stop at */
  shot_dense *dense;                      /* the shot's steps kept here (from the root function), or NULL */
  void *dense_cv;                         /* (its CVODES instance) */
  double cache_y[MAX_STATES];             /* cvodes method: f and fS share loc */
  balloon_local cache_loc;
  int cache_valid;

  /* second-order shots: the first np columns are S_i (i over p_e, α, β),
   * the next np the Z_j = ∂S_v/∂p_j along S_v = Σ v_i S_i */
  int np2;                                /* np, or 0 for an ordinary shot */
  double vdir[4];                         /* v over the first-order columns */
  /* each column's parameter part (Λ's dependence on p_e, or on q; γ, d_n,
   * b when q is one of them), v's combination of them, and μ_vj =
   * ∂(v's Λ part)/∂p_j */
  balloon_param_dir pdir[4], pv;
  double mu_vj[4];
  int pidx[4];                            /* column → index in (p_e, α, β, q) */

  long shots, steps;

  balloon_quadrature *quad;               /* the quadrature method's state, on first use */
  int quad_nodes;
  long quad_shots, quad_fallbacks;
};

/* The variational equations integrate a shot's sensitivities unless the
 * method is CVODES's module (the quadrature method's second-order shots
 * and segments are variational). */
static inline bool shoot_variational(const balloon_shooter *sh) { return sh->method != BALLOON_SENS_CVODES; }

/* What a shot is run for: exactly one kind, each with its own fields (a
 * tagged union: no combination of flags that no caller asks for). */
typedef enum {
  RUN_ENDS,                /* the end state and the first-order sensitivities asked */
  RUN_SECOND,              /* and a second-order directional derivative */
  RUN_SEGMENT,             /* a segment from a given state and sensitivity columns */
  RUN_TO_GROUND,           /* on to the ground (z = 0) */
  RUN_SAMPLED              /* samples along the string */
} run_kind;

typedef struct {           /* RUN_SAMPLED */
  int n;                   /* grid points (at least 2) */
  const double *grid;      /* their values of s when not uniform (first 0, last l0), or NULL */
  int kinks;               /* a sample at each crossing of Λ too */
  balloon_sample_fn fn;
  void *ctx;
  double *l1;              /* the deformed length ∫ λ ds, or NULL */
  shot_dense *dense;       /* every step kept (shoot_dense.h), or NULL */
} run_samples;

typedef struct {           /* RUN_SEGMENT (the shot's l0 is its length) */
  const double *y0;        /* its start state */
  int ncols;               /* its sensitivity columns */
  const double (*S0)[6];
  const double *dLambda;
  balloon_segment_result *out;
} run_segment;

typedef struct {
  run_kind kind;
  union {
    balloon_shot_second *second;   /* RUN_SECOND: v and its outputs */
    run_segment seg;
    run_samples samples;
  } u;
} run_opts;

/* the samples a shot takes, or NULL (not RUN_SAMPLED) */
static inline const run_samples *run_sampling(const run_opts *o)
{
  return o->kind == RUN_SAMPLED ? &o->u.samples : NULL;
}

#endif
