/* solve_all.c — every balloon of one length: the families found by the
 * angle scan at a few tensions, each traced in l0 both ways (pseudo-
 * arclength, continuation/), and every crossing of the target l0 located.
 *
 * Drag-free families are separate U-shaped curves, one per number of axis
 * crossings; with drag they join.  Either way a family that has a balloon
 * with one of the scan's tensions (those of stretch 1.5 and 2) is followed through all its folds, up to λ_e = 4 on
 * each arm (beyond the model's range of 3; the arms climb on toward
 * asymptotes of infinite tension), or to the longest string the scan
 * explores (l0_max, 4h by default): with drag the families join into one
 * curve that winds on to ever longer strings of ever more loops (measured
 * at γ = 33, d_n = 1, Λ = 2: past l0 = 80 in 2,000 rows, 40 s of shots of
 * strings no balloon of a length below l0_max needs).  A seed that a trace has already passed
 * through is not traced again. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/curve.h"
#include "balloon/solve.h"
#include "balloon/status.h"
#include "cont/branch.h"

/* the same balloon reached along two traces agrees to the integration's
 * accuracy, not to the last digit */
static int same(const balloon_solution *a, const balloon_solution *b, double tol)
{
  return fabs(a->shot.pe - b->shot.pe) < tol * (1.0 + a->shot.pe)
      && fabs(a->shot.alpha - b->shot.alpha) < tol
      && fabs(remainder(a->shot.beta - b->shot.beta, 2.0 * 3.14159265358979323846)) < tol;
}

static void add(balloon_solution *list, int max, int *count, const balloon_solution *x, double tol)
{
  for (int k = 0; k < *count; k++)
    if (same(&list[k], x, tol)) return;
  if (*count < max) list[(*count)++] = *x;
}

static int by_pe(const void *a, const void *b)
{
  double x = ((const balloon_solution *)a)->shot.pe, y = ((const balloon_solution *)b)->shot.pe;
  return (x > y) - (x < y);
}

/* The traces' observer: every crossing of the target length polished and
 * kept, every passage through a scan tension remembered (a seed there is
 * on a curve already traced), and the branch stopped past λ_e = 4. */
enum { MAXSEEN = 512 };
typedef struct {
  balloon_solver *s;
  balloon_curve *curve;
  double l0;
  const double *pe_scan;
  balloon_solution *list;
  int max, *count;
  struct { int t; double l0, alpha; } seen[MAXSEEN];
  int nseen;
  double l0_max;            /* an arm stops past the longest string the scan explores */
} families;

static int at_length(void *ctx, const cont_special *sp)
{
  families *f = ctx;
  balloon_solution x = {0};
  balloon_curve_unpack(f->curve, sp->loc->at.u, &x.shot);
  x.shot.l0 = f->l0;
  /* polish on the exact length with the solver's own Newton */
  if (balloon_solver_newton_single(f->s, BALLOON_FIX_L0, &x) == BALLOON_OK) {
    balloon_shot_canonical(balloon_solver_model(f->s), &x.shot);
    add(f->list, f->max, f->count, &x, fmax(1e-6, 1e3 * balloon_solver_rtol(f->s)));
  }
  return 0;
}

static int family_row(void *ctx, const cont_row *r)
{
  families *f = ctx;
  if (balloon_solver_interrupted(f->s)) return 1;   /* stops the branch */
  if (!r->prev) return 0;
  const balloon_curve_layout at = balloon_curve_layout_of(f->curve);
  const cont_point *a = r->prev, *b = r->pt;
  /* where this curve passes a scan tension, a seed there is on it */
  for (int tt = 0; tt < 2; tt++)
    if ((a->u[at.pe] > f->pe_scan[tt]) != (b->u[at.pe] > f->pe_scan[tt]) && f->nseen < MAXSEEN) {
      double w = (f->pe_scan[tt] - a->u[at.pe]) / (b->u[at.pe] - a->u[at.pe]);
      f->seen[f->nseen].t = tt;
      f->seen[f->nseen].l0 = a->u[at.l0] + w * (b->u[at.l0] - a->u[at.l0]);
      f->seen[f->nseen].alpha = a->u[at.alpha] + w * (b->u[at.alpha] - a->u[at.alpha]);
      f->nseen++;
    }
  const double lambda_stop = 4.0;
  return balloon_model_eyelet_stretch(balloon_curve_model(f->curve), b->u[at.pe]) > lambda_stop ||
         b->u[at.l0] > f->l0_max;
}

int balloon_solve_l0_all(balloon_solver *s, double l0, balloon_solution *list, int max, int *count)
{
  if (!(l0 > 0.0) || !isfinite(l0)) return BALLOON_EINVAL;
  *count = 0;
  balloon_model *m = balloon_solver_model(s);
  enum { MAXSEED = 64 };
  balloon_solution seeds[MAXSEED];
  int cst;
  balloon_curve *curve = balloon_curve_create(s, BALLOON_NONE, BALLOON_FIX_L0, 0.0, &cst, NULL);
  if (!curve) return cst;
  const balloon_curve_layout at = balloon_curve_layout_of(curve);
  /* seeds: the balloons at the tensions of stretch 1.5 and 2 (every
   * drag-free family dips below one of them: the single-loop minimum is
   * near stretch 1.5, the many-loop families' minima far below it) */
  const double stretches[2] = {1.5, 2.0};
  double pe_scan[2];
  for (int t = 0; t < 2; t++) pe_scan[t] = m->gamma / 3.0 * (stretches[t] - 1.0 / (stretches[t] * stretches[t]));
  /* each family traced both ways in l0, 3000 steps at most, its crossings
   * of l0 located as events; no folds or branch points located */
  cont_branch_opts bo = cont_branch_defaults();
  bo.tracer = balloon_curve_tracer_opts(curve, balloon_solver_rtol(s));
  bo.folds = cont_unknowns_none();
  bo.branch_points = 0;
  bo.max_points = 3001;
  const cont_event_at length = {at.l0, l0};
  bo.events = &length;
  bo.nevents = 1;
  families *f = calloc(1, sizeof *f);
  cont_observer obs = {family_row, at_length, f};
  cont_branch *br = f ? cont_branch_create(balloon_curve_problem(curve), &bo, &obs) : NULL;
  if (!br) {
    free(f);
    balloon_curve_free(curve);
    return BALLOON_ENOMEM;
  }
  f->s = s;
  f->curve = curve;
  f->l0_max = balloon_solver_l0_max(s);
  f->l0 = l0;
  f->pe_scan = pe_scan;
  f->list = list;
  f->max = max;
  f->count = count;
  for (int t = 0; t < 2; t++) {
    int nseed = 0;
    if (balloon_solve_pe(s, pe_scan[t], seeds, MAXSEED, &nseed) != BALLOON_OK) continue;
    for (int k = 0; k < nseed && !balloon_solver_interrupted(s); k++) {
      balloon_solver_report(s, "tracing the families", 0.5 * (t + (double)k / nseed));
      int visited = 0;
      for (int j = 0; j < f->nseen && !visited; j++)
        visited = f->seen[j].t == t && fabs(f->seen[j].l0 - seeds[k].shot.l0) < 1e-3 * seeds[k].shot.l0
               && fabs(remainder(f->seen[j].alpha - seeds[k].shot.alpha, 3.14159265358979)) < 1e-3;
      if (visited) continue;
      for (int way = -1; way <= 1; way += 2) {
        double u[BALLOON_CURVE_MAX_N], dir[BALLOON_CURVE_MAX_N] = {0};
        balloon_curve_pack(curve, &seeds[k].shot, u);
        dir[at.l0] = way;
        if (cont_branch_start(br, u, dir) == CONT_OK) cont_branch_run(br);
      }
    }
  }
  cont_branch_free(br);
  free(f);
  balloon_curve_free(curve);
  if (balloon_solver_interrupted(s)) return BALLOON_EINTERRUPTED;
  qsort(list, (size_t)*count, sizeof *list, by_pe);
  return *count > 0 ? BALLOON_OK : BALLOON_ENOTFOUND;
}
