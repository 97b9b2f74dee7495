/* curve_pool.c — a trace's rows refined onto a balloon curve at a tighter
 * tolerance: the balloon workers of a cont_pool (see curve.h). */
#include "balloon/curve.h"

#include <math.h>
#include <stdlib.h>

#include "balloon/status.h"

typedef struct {
  const balloon_solver *fine;
  balloon_param q;
  balloon_fix fix;
  double fixed_value;
} pool_ctx;

typedef struct {
  balloon_curve *curve;
  double rtol, atol;        /* the rows' tolerances, before row_tightening */
} worker;

static void *worker_create(void *ctx, int k)
{
  (void)k;
  const pool_ctx *pc = ctx;
  worker *w = calloc(1, sizeof *w);
  if (!w) return NULL;
  w->curve = balloon_curve_create(pc->fine, pc->q, pc->fix, pc->fixed_value, NULL, NULL);
  if (!w->curve) {
    free(w);
    return NULL;
  }
  w->rtol = balloon_solver_rtol(pc->fine);
  w->atol = balloon_solver_atol(pc->fine);
  return w;
}

static void worker_destroy(void *state)
{
  worker *w = state;
  balloon_curve_free(w->curve);
  free(w);
}

static const cont_problem *worker_problem(void *state) { return balloon_curve_problem(((worker *)state)->curve); }

/* How much tighter than the rows' rtol a row's shots go: a shot's end
 * position carries an error of about rtol times the deformed length,
 * which λ_e l0 bounds (λ ≤ λ_e), and its p_e error grows with it.  Plain
 * shots at rtol/10 kept within the rows' pe_error on the planar branch
 * (λ_e l0 ≤ 101) but missed it by up to 2.6 times on the softened branch's
 * run to unbounded tension (b = 0.527, λ_e 25–30, λ_e l0 ≈ 280; within
 * 0.5 of it with this factor, measured against solves at rtol 1e-14). */
static double row_tightening(worker *w, const double *u)
{
  balloon_shot shot;
  balloon_curve_shot_at(w->curve, u, &shot);
  const balloon_model *m = balloon_curve_model(w->curve);
  balloon_material mat = balloon_model_material(m, shot.pe);
  balloon_stretch st;
  if (balloon_stretch_of(&mat, shot.pe, 0.0, &st) != BALLOON_OK) return 1.0;
  return fmax(1.0, st.lambda * shot.l0 / 50.0);
}

static void worker_prepare(void *state, const double *u)
{
  worker *w = state;
  balloon_solver *s = balloon_curve_solver(w->curve);
  const double tighter = row_tightening(w, u);
  if (balloon_solver_rtol(s) != w->rtol / tighter)
    balloon_solver_set_tolerances(s, w->rtol / tighter, w->atol / tighter, 0.0);
}

/* the first chord evaluation a plain shot, the rest sampled ones (so the
 * settling one leaves the profile) */
static void worker_evaluation(void *state, int done)
{
  balloon_curve_sample_residuals(((worker *)state)->curve, done > 0);
}

static int worker_keep(void *state, const double *u, void *extra)
{
  return balloon_curve_profile(((worker *)state)->curve, u, extra);
}

cont_pool *balloon_curve_pool(const balloon_solver *fine, balloon_param q, balloon_fix fix, double fixed_value,
                              int threads)
{
  /* the workers copy what they need of it at create */
  pool_ctx pc = {fine, q, fix, fixed_value};
  cont_pool_worker hooks = {worker_create, worker_destroy, worker_problem, worker_prepare, worker_evaluation,
                            worker_keep, sizeof(balloon_profile), &pc};
  cont_pool_opts o = cont_pool_defaults();
  o.threads = threads;
  /* settled when the next chord step would move the row by less than the
   * evaluations' own noise (fine's rtol is the trace's --rtol / 10): after
   * one step from a path at 1e-8 the next asks for 1–25 rtol at rtol 1e-13,
   * and no further step makes it smaller.  That last step is applied. */
  o.refine.tol = 1000.0 * balloon_solver_rtol(fine);
  o.fallback.ftol = balloon_solver_rtol(fine);   /* as balloon_curve_tracer_opts (no steps: no folds) */
  o.fallback.accept = 100.0 * balloon_solver_rtol(fine);
  o.fallback.newton_max = 8;
  return cont_pool_create(&hooks, &o);
}

void balloon_curve_pool_counts(const cont_pool *pool, long *shots, long *steps)
{
  long sh = 0, st = 0;
  for (int k = 0; k < cont_pool_threads(pool); k++) {
    long a, b;
    worker *w = cont_pool_state(pool, k);
    balloon_shooter_counts(balloon_solver_shooter(balloon_curve_solver(w->curve)), &a, &b);
    sh += a;
    st += b;
  }
  if (shots) *shots = sh;
  if (steps) *steps = st;
}
