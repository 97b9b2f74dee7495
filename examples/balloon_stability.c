/* balloon_stability.c — stability from an install: the spectrum of one
 * two-loop balloon (γ = 33, h = 10, drag-free), then the family from p_e =
 * 4.1 to 9 traced with a stability watch on every row, which locates the
 * Krein collision (flutter ends at Δ0 = −0.0890694, frequency 0.336) and
 * the divergence at the fold in Δ0 (docs/stability.md).
 *   cc balloon_stability.c $(pkg-config --cflags --libs balloon) -lm */
#include <balloon/balloon.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct {
  balloon_stability_watch *watch;
  balloon_stability_change change[4];   /* the changes between two rows */
  cont_branch *br;
  int krein, real;
} watching;

static int on_row(void *ctx, const cont_row *r)
{
  watching *w = ctx;
  balloon_row_stability st;
  int n = 0;
  if (balloon_stability_row(w->watch, cont_branch_tracer(w->br), r->prev, r->pt, 1e-9, &st, w->change, 4, &n) !=
      BALLOON_OK)
    return 1;
  for (int k = 0; k < n; k++) {
    const balloon_stability_change *ch = &w->change[k];
    if (!ch->located) continue;
    if (ch->kind == BALLOON_CHANGE_KREIN) w->krein++;
    if (ch->kind == BALLOON_CHANGE_REAL) w->real++;
    printf("%s change: %d -> %d growing, frequency %.6f\n", balloon_change_kind_name(ch->kind), ch->unstable_before,
           ch->unstable_after, ch->im);
  }
  return 0;
}

int main(void)
{
  balloon_model m;
  balloon_model_default(&m);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution sol;
  if (!s || balloon_solve_pe_nearest(s, 7.0, 1, -0.2, &sol) != BALLOON_OK) return 1;
  /* one balloon: between the family's folds, a real pair ±0.0699 */
  balloon_mode md[8];
  balloon_spectrum_info in;
  if (balloon_spectrum(s, &sol.shot, NULL, md, 8, &in) != BALLOON_OK) return 1;
  printf("p_e 7, delta0 %.6f: %d growing, leading sigma %.6f%+.6fi\n", balloon_delta0_of_l0(&m, sol.shot.l0),
         in.unstable, md[in.leading].re, md[in.leading].im);
  int ok = in.unstable == 1 && fabs(md[in.leading].re - 0.0699) < 1e-3;
  /* the family from p_e 4.1 to 9, a watch on every row */
  if (balloon_solve_pe_nearest(s, 4.1, 1, -0.07, &sol) != BALLOON_OK) return 1;
  balloon_curve *c = balloon_curve_create(s, BALLOON_NONE, BALLOON_FIX_L0, 0.0, NULL, NULL);
  const balloon_curve_layout at = balloon_curve_layout_of(c);
  watching w = {0};
  w.watch = balloon_stability_watch_create(c, NULL, 12, NULL, NULL);
  if (!w.watch) return 1;
  for (int k = 0; k < 4; k++)
    if (balloon_stability_change_init(&w.change[k], c) != BALLOON_OK) return 1;
  cont_branch_opts o = cont_branch_defaults();
  o.tracer = balloon_curve_tracer_opts(c, balloon_solver_rtol(s));
  o.param = at.pe;
  o.target = 9.0;
  const cont_observer obs = {on_row, NULL, &w};
  w.br = cont_branch_create(balloon_curve_problem(c), &o, &obs);
  const int n = balloon_curve_problem(c)->n;   /* the curve's unknowns: size u from the problem */
  double *u = calloc(2 * (size_t)n, sizeof(double)), *dir = u ? u + n : NULL;
  if (!u || balloon_curve_pack(c, &sol.shot, u) != BALLOON_OK) return 1;
  dir[at.pe] = 1.0;
  if (!w.br || cont_branch_start(w.br, u, dir) != CONT_OK || cont_branch_run(w.br) != CONT_OK) return 1;
  free(u);
  ok = ok && w.krein == 1 && w.real == 1;
  printf("%s: %d Krein collision, %d divergence\n", ok ? "ok" : "WRONG", w.krein, w.real);
  cont_branch_free(w.br);
  for (int k = 0; k < 4; k++) balloon_stability_change_free(&w.change[k]);
  balloon_stability_watch_free(w.watch);
  balloon_curve_free(c);
  balloon_solver_free(s);
  return ok ? 0 : 1;
}
