/* balloon_trace.c — the balloon library from an install: solve the
 * drag-free balloon at Δ0 = −0.7 (γ = 33, h = 10), trace its p_e–Δ0 curve
 * to Δ0 = 0 with the branch driver, and check the fold in p_e it finds
 * (11.7249 at Δ0 = −0.3827, docs/continuation.md).
 *   cc balloon_trace.c $(pkg-config --cflags --libs balloon) */
#include <balloon/balloon.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static double fold_pe = NAN;

static int on_special(void *ctx, const cont_special *sp)
{
  const balloon_curve_layout *at = ctx;
  if (sp->kind == CONT_SPECIAL_FOLD && sp->k == at->pe) fold_pe = sp->loc->at.u[at->pe];
  return 0;
}

int main(void)
{
  balloon_model m;
  balloon_model_default(&m);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution sol;
  if (!s || balloon_solve_l0(s, balloon_l0_of_delta0(&m, -0.7), &sol) != BALLOON_OK) return 1;
  balloon_curve *c = balloon_curve_create(s, BALLOON_NONE, BALLOON_FIX_L0, 0.0, NULL, NULL);
  balloon_curve_layout at = balloon_curve_layout_of(c);
  cont_branch_opts o = cont_branch_defaults();
  o.param = at.l0;                                   /* run in l0, to Δ0 = 0 */
  o.target = balloon_l0_of_delta0(&m, 0.0);
  o.tracer.ftol = 1e-8;                              /* the solver's rtol */
  o.tracer.accept = 1e-6;
  o.tracer.folds = cont_unknowns_none();             /* folds in p_e and l0 (the driver locates */
  cont_unknowns_add(&o.tracer.folds, at.pe);         /* the tracer's set unless told otherwise) */
  cont_unknowns_add(&o.tracer.folds, at.l0);
  cont_observer obs = {NULL, on_special, &at};
  cont_branch *br = cont_branch_create(balloon_curve_problem(c), &o, &obs);
  const int n = balloon_curve_problem(c)->n;   /* the curve's unknowns: size u from the problem */
  double *u = calloc(2 * (size_t)n, sizeof(double)), *dir = u ? u + n : NULL;
  if (!u || balloon_curve_pack(c, &sol.shot, u) != BALLOON_OK) return 1;
  dir[at.l0] = 1.0;
  if (!br || cont_branch_start(br, u, dir) != CONT_OK || cont_branch_run(br) != CONT_OK) return 1;
  free(u);
  printf("balloon %s: %ld rows, ended at the %s; fold in p_e at %.6f\n", BALLOON_VERSION_STRING,
         cont_branch_stats_of(br).rows, cont_end_name(cont_branch_end(br)), fold_pe);
  int ok = cont_branch_end(br) == CONT_END_TARGET && fabs(fold_pe - 11.724888) < 1e-5;
  cont_branch_free(br);
  balloon_curve_free(c);
  balloon_solver_free(s);
  return ok ? 0 : 1;
}
