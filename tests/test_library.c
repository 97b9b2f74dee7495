/* test_library.c — the toolkit as a library: libcont's branch driver,
 * sparse problems, options by name, fold continuation, and the balloon
 * API's guarantees (the curve owns its model, one status space,
 * validating setters, version macros).
 *
 * Problems with exact answers:
 *   - the algebraic system F = (−2x₁ + x₂ + α e^{x₁}, x₁ − 2x₂ + α e^{x₂}):
 *     fold at α = 1/e, x = (1, 1); pitchfork at α = 3e⁻³, x = (3, 3);
 *   - Bratu by Numerov (N interior points), dense and sparse: the same curve;
 *   - F = λ − q x² + x⁴: a fold in λ at x² = q/2, λ = q²/4, for every q. */
#include "check.h"
#include "problems.h"

#include <stdlib.h>
#include <string.h>

#include "balloon/balloon.h"

/* ---- the algebraic system ---------------------------------------------- */


static const cont_problem alg = {.n = 3, .fdf = alg_fdf};

typedef struct {
  int folds, bps, rows[8], branches;
  double fold_alpha, bp_alpha;
} alg_seen;

static int alg_row(void *ctx, const cont_row *r)
{
  alg_seen *s = ctx;
  if (r->branch < 8) s->rows[r->branch]++;
  if (r->branch + 1 > s->branches) s->branches = r->branch + 1;
  return 0;
}

static int alg_special(void *ctx, const cont_special *sp)
{
  alg_seen *s = ctx;
  if (sp->kind == CONT_SPECIAL_FOLD && sp->k == 2 && sp->branch == 0) {
    s->folds++;
    s->fold_alpha = sp->loc->at.u[2];
  }
  if (sp->kind == CONT_SPECIAL_BRANCH_POINT && sp->branch == 0) {
    s->bps++;
    s->bp_alpha = sp->loc->at.u[2];
  }
  return 0;
}

/* the driver traces the symmetric branch from α = 0 (x = 0) in x₁ to
 * x₁ = 4, locating the fold at α = 1/e and the pitchfork at α = 3e⁻³, and
 * follows both halves of the asymmetric branch through it; driven by
 * cont_branch_iterate, it gives the same as cont_branch_run */
/* the driver on the algebraic system, tight: u_0 from 0 to 4 */
static cont_branch_opts alg_opts(void)
{
  cont_branch_opts o = cont_branch_defaults();
  o.tracer.ftol = 1e-14;
  o.tracer.accept = 1e-12;
  o.tracer.h_max = 0.2;
  o.param = 0;
  o.target = 4.0;
  return o;
}

static void driver_fold_and_pitchfork(void **state)
{
  (void)state;
  cont_branch_opts o = alg_opts();
  o.switch_branches = 1;
  o.folds = cont_unknowns_none();
  cont_unknowns_add(&o.folds, 2);
  const double u0[3] = {0, 0, 0}, dir[3] = {0, 0, 1};
  alg_seen a = {0}, b = {0};
  cont_observer obs = {alg_row, alg_special, &a};
  cont_branch *br = cont_branch_create(&alg, &o, &obs);
  assert_non_null(br);
  assert_ok(cont_branch_start(br, u0, dir));
  assert_ok(cont_branch_run(br));
  assert_int_equal(cont_branch_end(br), CONT_END_TARGET);
  assert_int_equal(a.folds, 1);
  assert_int_equal(a.bps, 1);
  assert_close(a.fold_alpha, exp(-1.0), 1e-12);
  assert_close(a.bp_alpha, 3.0 * exp(-3.0), 1e-10);
  assert_int_equal(a.branches, 3);              /* the symmetric branch and both asymmetric halves */
  assert_true(a.rows[1] > 3 && a.rows[2] > 3);
  const cont_branch_stats st = cont_branch_stats_of(br);
  assert_int_equal(st.branches, 3);
  assert_int_equal(st.rows, a.rows[0] + a.rows[1] + a.rows[2]);
  /* the caller's own loop, restarting the same driver */
  obs.ctx = &b;
  cont_branch_free(br);
  br = cont_branch_create(&alg, &o, &obs);
  assert_ok(cont_branch_start(br, u0, dir));
  int rc, iterations = 0;
  while ((rc = cont_branch_iterate(br)) == CONT_CONTINUE) iterations++;
  assert_ok(rc);
  assert_true(iterations >= a.rows[0]);
  assert_memory_equal(a.rows, b.rows, sizeof a.rows);
  assert_true(a.fold_alpha == b.fold_alpha && a.bp_alpha == b.bp_alpha);
  cont_branch_free(br);
}

static int stop_at_third(void *ctx, const cont_row *r)
{
  (void)ctx;
  return r->index == 2;
}

/* ends: max_points, the observer's stop, a start that fails */
static void driver_ends(void **state)
{
  (void)state;
  cont_branch_opts o = cont_branch_defaults();
  o.param = 0;
  o.target = 4.0;
  o.max_points = 5;
  const double u0[3] = {0, 0, 0}, dir[3] = {0, 0, 1};
  alg_seen a = {0};
  cont_observer obs = {alg_row, NULL, &a};
  cont_branch *br = cont_branch_create(&alg, &o, &obs);
  assert_ok(cont_branch_start(br, u0, dir));
  assert_ok(cont_branch_run(br));
  assert_int_equal(cont_branch_end(br), CONT_END_MAX_POINTS);
  assert_int_equal(a.rows[0], 5);
  assert_string_equal(cont_end_name(CONT_END_MAX_POINTS), "max-points");
  cont_branch_free(br);
  o.max_points = 100;
  cont_observer stop = {stop_at_third, NULL, NULL};
  br = cont_branch_create(&alg, &o, &stop);
  assert_ok(cont_branch_start(br, u0, dir));
  assert_ok(cont_branch_run(br));
  assert_int_equal(cont_branch_end(br), CONT_END_STOPPED);
  assert_int_equal(cont_branch_stats_of(br).rows, 3);
  /* no curve through a point where F cannot be evaluated */
  const double bad[3] = {NAN, 0, 0};
  assert_true(cont_branch_start(br, bad, dir) != CONT_OK);
  assert_int_equal(cont_branch_end(br), CONT_END_STUCK);
  assert_ok(cont_branch_run(br));
  cont_branch_free(br);
}

/* options by name and the checks of options and problems */
static void options_checked(void **state)
{
  (void)state;
  cont_branch_opts o = cont_branch_defaults();
  assert_ok(cont_branch_opts_set(&o, "h_max", 0.3));
  assert_close(o.tracer.h_max, 0.3, 0.0);
  assert_ok(cont_branch_opts_set(&o, "max_points", 77));
  assert_int_equal(o.max_points, 77);
  assert_ok(cont_branch_opts_set(&o, "target", NAN));
  assert_int_equal(cont_branch_opts_set(&o, "max_points", 2.5), CONT_EINVAL);
  assert_int_equal(cont_branch_opts_set(&o, "h_min", -1.0), CONT_EINVAL);
  assert_int_equal(cont_branch_opts_set(&o, "no_such_option", 1.0), CONT_EINVAL);
  int names = 0;
  for (const char *const *n = cont_branch_opts_names(); *n; n++) {
    cont_branch_opts d = cont_branch_defaults();
    names++;
    assert_true(cont_branch_opts_set(&d, *n, 1.0) == CONT_OK || cont_branch_opts_set(&d, *n, 0.0) == CONT_OK);
  }
  assert_true(names >= 20);
  const char *why = NULL;
  cont_tracer_opts t = cont_tracer_defaults();
  t.h_min = 2.0 * t.h0;
  assert_int_equal(cont_tracer_check(&t, &why), CONT_EINVAL);
  assert_non_null(why);
  assert_null(cont_tracer_create(&alg, &t));
  o = cont_branch_defaults();
  o.param = 3;                                    /* the algebraic system has 3 unknowns */
  assert_int_equal(cont_branch_check(&o, &alg, &why), CONT_EINVAL);
  assert_null(cont_branch_create(&alg, &o, NULL));
  /* a pattern whose rows leave the matrix is refused */
  const long colptr[4] = {0, 1, 2, 4}, rowind[4] = {0, 1, 0, 2};
  const cont_pattern bad = {4, colptr, rowind};
  cont_problem p = alg;
  p.pattern = &bad;
  assert_null(cont_tracer_create(&p, NULL));
}

/* ---- Bratu by Numerov, dense and sparse ---------------------------------- */

enum { NB = 30 };
static const double hb = 1.0 / (NB + 1);
static long b_colptr[NB + 2], b_rowind[4 * NB - 2];
static cont_pattern b_pattern;

static void bratu_F(const double *x, double *F)
{
  const double lam = x[NB], c = hb * hb / 12.0;
  for (int i = 0; i < NB; i++) {
    const double um = i > 0 ? x[i - 1] : 0.0, up = i < NB - 1 ? x[i + 1] : 0.0;
    F[i] = um - 2.0 * x[i] + up + c * lam * (exp(um) + 10.0 * exp(x[i]) + exp(up));
  }
}

/* ∂F_i/∂x_j, 0 outside the tridiagonal and the λ column */
static double bratu_J(const double *x, int i, int j)
{
  const double lam = x[NB], c = hb * hb / 12.0;
  if (j == NB) {
    const double um = i > 0 ? x[i - 1] : 0.0, up = i < NB - 1 ? x[i + 1] : 0.0;
    return c * (exp(um) + 10.0 * exp(x[i]) + exp(up));
  }
  if (abs(i - j) > 1) return 0.0;
  return (i == j ? -2.0 : 1.0) + c * lam * (i == j ? 10.0 : 1.0) * exp(x[j]);
}

static int bratu_dense(const double *x, double *F, double *J, void *params)
{
  (void)params;
  bratu_F(x, F);
  if (J)
    for (int j = 0; j <= NB; j++)
      for (int i = 0; i < NB; i++) J[i + NB * j] = bratu_J(x, i, j);
  return 0;
}

static int bratu_sparse(const double *x, double *F, double *J, void *params)
{
  (void)params;
  bratu_F(x, F);
  if (J)
    for (int j = 0; j <= NB; j++)
      for (long k = b_colptr[j]; k < b_colptr[j + 1]; k++) J[k] = bratu_J(x, (int)b_rowind[k], j);
  return 0;
}

static void bratu_pattern(void)
{
  long k = 0;
  for (int j = 0; j < NB; j++) {
    b_colptr[j] = k;
    for (int i = j - 1; i <= j + 1; i++)
      if (i >= 0 && i < NB) b_rowind[k++] = i;
  }
  b_colptr[NB] = k;
  for (int i = 0; i < NB; i++) b_rowind[k++] = i;
  b_colptr[NB + 1] = k;
  b_pattern = (cont_pattern){k, b_colptr, b_rowind};
}

/* the same curve, tangents, dets' signs and fold either way; the sparse
 * Jacobian expands to the dense one; refining works on both */
static void sparse_equals_dense(void **state)
{
  (void)state;
  bratu_pattern();
  cont_problem pd = {.n = NB + 1, .fdf = bratu_dense};
  cont_problem ps = {.n = NB + 1, .fdf = bratu_sparse, .pattern = &b_pattern};
  assert_int_equal(cont_problem_jacobian_size(&ps), 4 * NB - 2);
  cont_tracer_opts o = cont_tracer_defaults();
  o.ftol = 1e-12;
  o.accept = 1e-10;
  o.folds = cont_unknowns_none();
  cont_unknowns_add(&o.folds, NB);
  cont_tracer *td = cont_tracer_create(&pd, &o), *ts = cont_tracer_create(&ps, &o);
  assert_non_null(td);
  assert_non_null(ts);
  double u0[NB + 1] = {0}, dir[NB + 1] = {0};
  dir[NB] = 1.0;
  assert_ok(cont_tracer_start(td, u0, dir));
  assert_ok(cont_tracer_start(ts, u0, dir));
  double worst = 0.0;
  int folds = 0;
  cont_located fd, fs;
  assert_ok(cont_located_init(&fd, &pd));
  assert_ok(cont_located_init(&fs, &ps));
  double *Jd = malloc(sizeof(double) * NB * (NB + 1));
  for (int step = 0; step < 60; step++) {
    assert_ok(cont_tracer_step(td));
    assert_ok(cont_tracer_step(ts));
    const cont_point *a = cont_tracer_point(td), *b = cont_tracer_point(ts);
    for (int j = 0; j <= NB; j++) {
      worst = fmax(worst, fabs(a->u[j] - b->u[j]));
      worst = fmax(worst, fabs(a->t[j] - b->t[j]));
    }
    assert_true((a->det > 0) == (b->det > 0));
    assert_rel(a->det, b->det, 1e-8, 0.0);
    cont_problem_dense_jacobian(&ps, b->J, Jd);
    for (int k = 0; k < NB * (NB + 1); k++) assert_close(Jd[k], a->J[k], 1e-12 * (1.0 + fabs(a->J[k])));
    const cont_point *pa = cont_tracer_previous(td), *pb = cont_tracer_previous(ts);
    if ((pa->t[NB] > 0) != (a->t[NB] > 0)) {
      assert_true((pb->t[NB] > 0) != (b->t[NB] > 0));
      assert_ok(cont_locate_fold(td, pa, a, NB, &fd));
      assert_ok(cont_locate_fold(ts, pb, b, NB, &fs));
      assert_close(fd.at.u[NB], fs.at.u[NB], 1e-12);
      assert_close(fs.at.u[NB], 3.513830719125161, 1e-5);   /* Numerov at N = 30: O(h⁴) */
      folds++;
    }
  }
  print_message("# dense and sparse Bratu (n = %d): largest difference of points and tangents %.1e\n", NB + 1,
                worst);
  assert_true(worst < 1e-10);
  assert_int_equal(folds, 1);
  /* refining a point of the sparse curve (KLU inside) */
  cont_refiner r;
  const cont_point *pt = cont_tracer_point(ts);
  assert_ok(cont_refine(&r, &ps, pt, pt->t, NULL));
  cont_refiner_free(&r);
  free(Jd);
  cont_located_free(&fd);
  cont_located_free(&fs);
  cont_tracer_free(td);
  cont_tracer_free(ts);
}

/* ---- a fold followed in a second parameter -------------------------------- */

static double q_now;

static int quartic_fdf(const double *u, double *F, double *J, void *params)
{
  (void)params;
  const double x = u[0], lam = u[1];
  F[0] = lam - q_now * x * x + x * x * x * x;
  if (J) {
    J[0] = -2.0 * q_now * x + 4.0 * x * x * x;
    J[1] = 1.0;
  }
  return 0;
}

static void set_q(void *ctx, double q)
{
  (void)ctx;
  q_now = q;
}

typedef struct { int n; double worst; } fold_check;

static int check_fold(void *ctx, double q, const cont_located *f)
{
  fold_check *c = ctx;
  c->n++;
  c->worst = fmax(c->worst, fabs(f->at.u[1] - q * q / 4.0));
  c->worst = fmax(c->worst, fabs(f->at.u[0] - sqrt(q / 2.0)));
  return 0;
}

static void fold_continuation(void **state)
{
  (void)state;
  cont_problem p = {.n = 2, .fdf = quartic_fdf};
  cont_tracer_opts o = cont_tracer_defaults();
  o.ftol = 1e-14;
  o.accept = 1e-13;
  o.h_max = 0.1;
  cont_tracer *tr = cont_tracer_create(&p, &o);
  q_now = 1.0;
  const double x0 = 0.55, u0[2] = {x0, x0 * x0 - x0 * x0 * x0 * x0}, dir[2] = {1.0, 0.0};
  cont_located first;
  assert_ok(cont_located_init(&first, &p));
  assert_ok(cont_fold_near(tr, u0, dir, 1, 60, &first));
  assert_close(first.at.u[1], 0.25, 1e-10);
  fold_check c = {0, 0.0};
  cont_foldcont_opts fo = cont_foldcont_defaults();
  fo.k = 1;
  fo.from = 1.0;
  fo.to = 3.0;
  fo.set = set_q;
  fo.fold = check_fold;
  fo.ctx = &c;
  double reached = 0.0;
  assert_ok(cont_foldcont_run(tr, &first, &fo, &reached));
  print_message("# fold of lambda - q x^2 + x^4 followed from q = 1 to %g: %d folds, largest miss %.1e\n", reached,
                c.n, c.worst);
  assert_close(reached, 3.0, 0.0);
  assert_true(c.n >= 10);
  assert_true(c.worst < 1e-9);
  fo.max_steps = 3;                /* too few steps: said so */
  q_now = 1.0;
  c.n = 0;
  assert_int_equal(cont_foldcont_run(tr, &first, &fo, &reached), CONT_CONTINUE);
  assert_int_equal(c.n, 4);
  cont_located_free(&first);
  cont_tracer_free(tr);
}

/* A zero of a test function followed in q: ψ = x − c q on the quartic's
 * curve, zero at x = c q, λ = q x² − x⁴ exactly.  ψ is NaN when asked at
 * a point further than 0.05 in x from the last it answered at (as a
 * tracked eigenvalue that cannot follow a long step): cont_zero_near
 * steps shorter there rather than give up. */
typedef struct { double c, last_x, worst; int n, nans; } zero_check;

static double psi_line(const cont_point *pt, void *ctx)
{
  zero_check *z = ctx;
  if (fabs(pt->u[0] - z->last_x) > 0.05) {
    z->nans++;
    return NAN;
  }
  z->last_x = pt->u[0];
  return pt->u[0] - z->c * q_now;
}

static int check_zero(void *ctx, double q, const cont_located *f)
{
  zero_check *z = ctx;
  const double x = z->c * q;
  z->n++;
  z->worst = fmax(z->worst, fmax(fabs(f->at.u[0] - x), fabs(f->at.u[1] - (q * x * x - x * x * x * x))));
  return 0;
}

static void zero_continuation(void **state)
{
  (void)state;
  cont_problem p = {.n = 2, .fdf = quartic_fdf};
  cont_tracer_opts o = cont_tracer_defaults();
  o.ftol = 1e-14;
  o.accept = 1e-13;
  o.h_max = 0.3;
  cont_tracer *tr = cont_tracer_create(&p, &o);
  q_now = 1.0;
  zero_check z = {0.3, 0.1, 0.0, 0, 0};
  const double x0 = 0.1, u0[2] = {x0, x0 * x0 - x0 * x0 * x0 * x0}, dir[2] = {1.0, 0.0};
  cont_located first;
  assert_ok(cont_located_init(&first, &p));
  assert_ok(cont_zero_near(tr, u0, dir, psi_line, &z, 1e-12, 60, &first));
  assert_close(first.at.u[0], 0.3, 1e-10);
  cont_foldcont_opts fo = cont_foldcont_defaults();
  fo.psi = psi_line;
  fo.psi_tol = 1e-12;
  fo.from = 1.0;
  fo.to = 3.0;
  fo.set = set_q;
  fo.fold = check_zero;
  fo.ctx = &z;
  double reached = 0.0;
  assert_ok(cont_foldcont_run(tr, &first, &fo, &reached));
  print_message("# zero of x - 0.3 q on lambda = q x^2 - x^4 followed from q = 1 to %g: %d points, largest miss "
                "%.1e, %d steps too long for psi\n", reached, z.n, z.worst, z.nans);
  assert_close(reached, 3.0, 0.0);
  assert_true(z.n >= 10);
  assert_true(z.worst < 1e-9);
  assert_true(z.nans > 0);   /* (the retries were needed, and they sufficed) */
  cont_located_free(&first);
  cont_tracer_free(tr);
}

/* ---- the balloon API -------------------------------------------------------- */

/* continuing in d_n from 0 with the default (AUTO) kind: the curve fixes the
 * drag system (with β) at create, every step converges, and the caller's
 * solver keeps its model */
static int fold_pe_of(void *ctx, const cont_special *sp)
{
  if (sp->kind == CONT_SPECIAL_FOLD && sp->k == 0) *(double *)ctx = sp->loc->at.u[0];
  return 0;
}

static int last_q(void *ctx, const cont_row *r)
{
  double *q = ctx;
  q[0] = r->pt->u[(int)q[1]];
  return 0;
}

static void curve_owns_model(void **state)
{
  (void)state;
  balloon_model m;
  balloon_model_default(&m);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution sol;
  assert_ok(balloon_solve_l0(s, balloon_l0_of_delta0(&m, 0.0), &sol));
  balloon_curve *c = balloon_curve_create(s, BALLOON_DN, BALLOON_FIX_L0, sol.shot.l0, NULL, NULL);
  assert_non_null(c);
  const balloon_curve_layout at = balloon_curve_layout_of(c);
  assert_true(at.beta >= 0 && at.q >= 0);
  assert_int_equal(balloon_curve_model(c)->kind, BALLOON_KIND_DRAG);
  cont_branch_opts o = cont_branch_defaults();
  o.tracer.ftol = 1e-8;
  o.tracer.accept = 1e-6;
  o.param = at.q;
  o.target = 0.1;
  o.branch_points = 0;
  double u[BALLOON_CURVE_MAX_N], dir[BALLOON_CURVE_MAX_N] = {0};
  balloon_curve_pack(c, &sol.shot, u);
  assert_close(u[at.q], 0.0, 0.0);
  dir[at.q] = 1.0;
  double q[2] = {NAN, at.q};
  cont_observer obs = {last_q, NULL, q};
  cont_branch *br = cont_branch_create(balloon_curve_problem(c), &o, &obs);
  assert_ok(cont_branch_start(br, u, dir));
  assert_ok(cont_branch_run(br));
  assert_int_equal(cont_branch_end(br), CONT_END_TARGET);
  assert_close(q[0], 0.1, 1e-12);            /* the last row lies on d_n = 0.1 */
  assert_true(cont_branch_stats_of(br).rows >= 3);
  /* the caller's model is as it was */
  assert_int_equal(balloon_solver_model(s)->kind, BALLOON_KIND_AUTO);
  assert_close(balloon_solver_model(s)->dn, 0.0, 0.0);
  /* the continued parameter cannot be set from outside; another can, in range */
  assert_int_equal(balloon_curve_set(c, BALLOON_DN, 0.5), BALLOON_EINVAL);
  assert_int_equal(balloon_curve_set(c, BALLOON_GAMMA, -1.0), BALLOON_EINVAL);
  assert_ok(balloon_curve_set(c, BALLOON_GAMMA, 40.0));
  assert_close(balloon_curve_model(c)->gamma, 40.0, 0.0);
  assert_close(balloon_solver_model(s)->gamma, 33.0, 0.0);
  cont_branch_free(br);
  balloon_curve_free(c);
  /* Λ is no parameter when Λ = λ_e; d_n none of the planar kind */
  /* refused, and said why: the one constructor style (status, why) */
  int st = BALLOON_OK;
  const char *why = NULL;
  assert_null(balloon_curve_create(s, BALLOON_LAMBDA, BALLOON_FIX_L0, 8.0, &st, &why));
  assert_int_equal(st, BALLOON_EINVAL);
  assert_non_null(strstr(why, "Lambda"));
  balloon_solver_model(s)->kind = BALLOON_KIND_PLANAR;
  assert_null(balloon_curve_create(s, BALLOON_DN, BALLOON_FIX_L0, 8.0, &st, &why));
  assert_non_null(strstr(why, "planar"));
  assert_null(balloon_curve_create_multiple(s, 1, &st, &why));
  assert_int_equal(st, BALLOON_EINVAL);
  assert_non_null(strstr(why, "segments"));
  assert_null(balloon_stability_watch_create(NULL, NULL, 12, &st, &why));
  assert_int_equal(st, BALLOON_EINVAL);
  balloon_solver_free(s);
}

/* the p_e–Δ0 curve by multiple shooting: a sparse problem of one more
 * unknown than rows, its exact Jacobian against central differences, and
 * traced through the planar fold in p_e, which it finds where single
 * shooting does */
static void multiple_shooting_curve(void **state)
{
  (void)state;
  for (int drag = 0; drag <= 1; drag++) {
    balloon_model m;
    balloon_model_default(&m);
    if (drag) m.dn = 0.05;
    balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
    balloon_solver_set_tolerances(s, 1e-10, 1e-12, 0.0);
    balloon_solution sol;
    assert_ok(balloon_solve_l0(s, balloon_l0_of_delta0(&m, -0.45), &sol));
    balloon_curve *c = balloon_curve_create_multiple(s, 6, NULL, NULL);
    assert_non_null(c);
    assert_int_equal(balloon_curve_segments(c), 6);
    const cont_problem *p = balloon_curve_problem(c);
    const int n = p->n, rows = n - 1, states = drag ? 6 : 4;
    assert_int_equal(n, (drag ? 4 : 3) + states * 5);
    assert_non_null(p->pattern);
    double *u = calloc((size_t)n, sizeof(double)), *up = calloc((size_t)n, sizeof(double));
    double *F = calloc((size_t)rows, sizeof(double)), *Fp = calloc((size_t)rows, sizeof(double));
    double *Fm = calloc((size_t)rows, sizeof(double)), *J = calloc((size_t)p->pattern->nnz, sizeof(double));
    double *Jd = calloc((size_t)rows * n, sizeof(double));
    assert_ok(balloon_curve_pack(c, &sol.shot, u));
    assert_ok(p->fdf(u, F, J, p->params));
    for (int i = 0; i < rows; i++) assert_true(fabs(F[i]) < 1e-7);   /* the solution, segment by segment */
    cont_problem_dense_jacobian(p, J, Jd);
    double worst = 0.0;
    for (int j = 0; j < n; j++) {
      const double e = 1e-6 * (1.0 + fabs(u[j]));
      memcpy(up, u, sizeof(double) * n);
      up[j] += e;
      assert_ok(p->fdf(up, Fp, NULL, p->params));
      up[j] -= 2 * e;
      assert_ok(p->fdf(up, Fm, NULL, p->params));
      for (int i = 0; i < rows; i++) {
        const double fd = (Fp[i] - Fm[i]) / (2 * e);
        worst = fmax(worst, fabs(Jd[i + rows * j] - fd) / (1.0 + fabs(fd)));
      }
    }
    print_message("# multiple-shooting curve (%s, n = %d, %ld nonzeros): Jacobian against differences %.1e\n",
                  drag ? "drag" : "planar", n, p->pattern->nnz, worst);
    assert_true(worst < 1e-5);
    /* the fold in p_e, single and multiple shooting */
    double fold[2];
    for (int multiple = 0; multiple <= 1; multiple++) {
      balloon_curve *cv = multiple ? c : balloon_curve_create(s, BALLOON_NONE, BALLOON_FIX_L0, 0.0, NULL, NULL);
      const balloon_curve_layout at = balloon_curve_layout_of(cv);
      cont_branch_opts o = cont_branch_defaults();
      o.tracer = balloon_curve_tracer_opts(cv, 1e-10);
      o.folds = cont_unknowns_none();
      cont_unknowns_add(&o.folds, at.pe);
      o.param = at.l0;
      o.target = balloon_l0_of_delta0(&m, -0.2);
      o.branch_points = 0;
      double pe = NAN;
      cont_observer obs = {NULL, fold_pe_of, &pe};
      const cont_problem *pv = balloon_curve_problem(cv);
      double *v = calloc((size_t)pv->n, sizeof(double)), *dir = calloc((size_t)pv->n, sizeof(double));
      assert_ok(balloon_curve_pack(cv, &sol.shot, v));
      dir[at.l0] = 1.0;
      cont_branch *br = cont_branch_create(pv, &o, &obs);
      assert_ok(cont_branch_start(br, v, dir));
      assert_ok(cont_branch_run(br));
      assert_int_equal(cont_branch_end(br), CONT_END_TARGET);
      fold[multiple] = pe;
      cont_branch_free(br);
      free(v);
      free(dir);
      if (!multiple) balloon_curve_free(cv);
    }
    print_message("#   fold in p_e: single %.12f, multiple %.12f\n", fold[0], fold[1]);
    assert_rel(fold[1], fold[0], 1e-7, 1.0);
    free(u); free(up); free(F); free(Fp); free(Fm); free(J); free(Jd);
    balloon_curve_free(c);
    balloon_solver_free(s);
  }
}

/* one status space, one strerror; setters that validate; the version */
static void api_statuses_and_setters(void **state)
{
  (void)state;
  assert_true(BALLOON_EINVAL >= 100 && BALLOON_ETOOMANY > BALLOON_EINVAL);
  assert_true((int)BALLOON_OK == (int)CONT_OK);
  assert_string_equal(balloon_strerror(CONT_ENOCONV), cont_strerror(CONT_ENOCONV));
  assert_string_equal(balloon_strerror(BALLOON_ESLACK), "the tension vanished (slack string)");
  assert_string_equal(balloon_strerror(12345), "unknown status");
  balloon_model m;
  balloon_model_default(&m);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  assert_int_equal(balloon_solver_set_tolerances(s, -1.0, 1e-10, 0.0), BALLOON_EINVAL);
  assert_int_equal(balloon_solver_set_tolerances(s, 1e-8, NAN, 0.0), BALLOON_EINVAL);
  assert_close(balloon_solver_rtol(s), 1e-8, 0.0);
  assert_ok(balloon_solver_set_tolerances(s, 1e-9, 1e-11, 0.0));
  assert_close(balloon_solver_rtol(s), 1e-9, 0.0);
  assert_int_equal(balloon_solver_set_l0_max(s, -3.0), BALLOON_EINVAL);
  assert_int_equal(balloon_solver_set_shooting(s, (balloon_shooting)7, 0, 0.0), BALLOON_EINVAL);
  assert_int_equal(balloon_shooter_set_clock(balloon_solver_shooter(s), (balloon_clock)9), BALLOON_EINVAL);
  assert_int_equal(balloon_shooter_set_integrator(balloon_solver_shooter(s), (balloon_integrator)9), BALLOON_EINVAL);
  /* the clone has the configuration */
  balloon_solver *c = balloon_solver_clone(s);
  assert_close(balloon_solver_rtol(c), 1e-9, 0.0);
  assert_close(balloon_solver_atol(c), 1e-11, 0.0);
  assert_int_equal(balloon_shooter_clock(balloon_solver_shooter(c)), BALLOON_CLOCK_TENSION);
  balloon_solver_free(c);
  balloon_solver_free(s);
  assert_string_equal(balloon_version(), BALLOON_VERSION_STRING);
  assert_true(CONT_VERSION_NUMBER == 10000 * CONT_VERSION_MAJOR + 100 * CONT_VERSION_MINOR + CONT_VERSION_PATCH);
  /* a failed shot names CVODES's flag */
  balloon_shooter *sh = balloon_shooter_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_shot_result res;
  const balloon_shot huge = {15.0, 0.5, 0.0, 1e9};
  (void)balloon_last_sundials_flag();
  assert_int_equal(balloon_shoot(sh, &huge, 0, &res), BALLOON_EINTEGRATE);   /* a billion units of string */
  assert_string_equal(balloon_last_sundials_flag(), "CV_TOO_MUCH_WORK");
  assert_string_equal(balloon_last_sundials_flag(), "");                     /* read once */
  balloon_shooter_free(sh);
}

/* ---- test functions of the caller's own (cont_test) --------------------- */

/* the line x = 0.2 λ, traced in λ from 0 to 1 in steps of 0.25 */
static int line_fdf(const double *u, double *F, double *J, void *params)
{
  (void)params;
  F[0] = u[1] - 0.2 * u[0];
  if (J) {
    J[0] = -0.2;
    J[1] = 1.0;
  }
  return 0;
}

static const cont_problem line = {.n = 2, .fdf = line_fdf};

typedef struct {
  int count[4];             /* specials by component */
  double at[4][4];          /* their λ */
  int rows;
  int parity_row, parity_last, have_parity;
} line_seen;

static int line_row(void *ctx, const cont_row *r)
{
  (void)r;
  ((line_seen *)ctx)->rows++;
  return 0;
}

static int line_special(void *ctx, const cont_special *sp)
{
  line_seen *s = ctx;
  if (sp->kind == CONT_SPECIAL_TEST && sp->k >= 0 && sp->k < 4 && s->count[sp->k] < 4)
    s->at[sp->k][s->count[sp->k]++] = sp->loc->at.u[0];
  return 0;
}

/* two zeros, λ = 0.3 and 0.9, in components that change places past λ = 0.6 */
static int two_eval(void *ctx, const cont_point *pt, double *psi)
{
  line_seen *s = ctx;
  const int parity = pt->u[0] > 0.6;
  s->parity_last = parity;
  if (!s->have_parity) {
    s->parity_row = parity;
    s->have_parity = 1;
  }
  psi[parity] = pt->u[0] - 0.3;
  psi[1 - parity] = pt->u[0] - 0.9;
  return 0;
}

static int two_match(void *ctx, int *from)
{
  line_seen *s = ctx;
  const int swapped = s->parity_last != s->parity_row;
  from[0] = swapped ? 1 : 0;
  from[1] = swapped ? 0 : 1;
  s->parity_row = s->parity_last;
  return 0;
}

/* ψ = (λ − 0.6)² − 0.01²: a pair of zeros inside one step */
static int pair_eval(void *ctx, const cont_point *pt, double *psi)
{
  (void)ctx;
  psi[0] = (pt->u[0] - 0.6) * (pt->u[0] - 0.6) - 1e-4;
  return 0;
}

static int pair_slope(void *ctx, const cont_point *pt, double *dpsi)
{
  (void)ctx;
  dpsi[0] = 2.0 * (pt->u[0] - 0.6) * pt->t[0];
  return 0;
}

static int short_steps(void *ctx, cont_tracer *tr, const cont_point *prev, const cont_point *pt, cont_test_report *rep)
{
  (void)ctx;
  (void)tr;
  (void)prev;
  (void)pt;
  cont_test_limit_step(rep, 0.05);
  return 0;
}

static line_seen trace_line(const cont_test *test, double h_max)
{
  line_seen seen = {0};
  cont_test t = *test;
  if (!t.ctx) t.ctx = &seen;
  cont_branch_opts o = cont_branch_defaults();
  o.param = 0;
  o.target = 1.0;
  o.tracer.h0 = o.tracer.h_max = h_max;
  o.branch_points = 0;
  o.folds = cont_unknowns_none();
  o.tracer.folds = o.folds;
  o.tests = &t;
  o.ntests = 1;
  const cont_observer obs = {line_row, line_special, &seen};
  cont_branch *br = cont_branch_create(&line, &o, &obs);
  assert_non_null(br);
  const double u0[2] = {0, 0}, dir[2] = {1, 0};
  assert_ok(cont_branch_start(br, u0, dir));
  assert_ok(cont_branch_run(br));
  assert_int_equal(cont_branch_end(br), CONT_END_TARGET);
  cont_branch_free(br);
  return seen;
}

static void test_functions(void **state)
{
  (void)state;
  /* vector-valued, re-ordered between rows: with match, one zero each, where they are */
  line_seen s = trace_line(&(cont_test){.dim = 2, .eval = two_eval, .match = two_match}, 0.25);
  assert_int_equal(s.count[0] + s.count[1], 2);
  assert_true(s.rows >= 5 && s.rows <= 7);
  const double z0 = s.count[0] ? s.at[0][0] : s.at[1][0], z1 = s.count[1] ? s.at[1][s.count[1] - 1] : s.at[0][1];
  assert_close(fmin(z0, z1), 0.3, 1e-10);
  assert_close(fmax(z0, z1), 0.9, 1e-10);
  /* without match, the swap past λ = 0.6 looks like two more sign changes */
  s = trace_line(&(cont_test){.dim = 2, .eval = two_eval}, 0.25);
  assert_true(s.count[0] + s.count[1] > 2);
  /* a pair of zeros inside one step: missed by the signs at the rows alone, found with slopes */
  s = trace_line(&(cont_test){.dim = 1, .eval = pair_eval}, 0.25);
  assert_int_equal(s.count[0], 0);
  s = trace_line(&(cont_test){.dim = 1, .eval = pair_eval, .slope = pair_slope}, 0.25);
  assert_int_equal(s.count[0], 2);
  assert_close(s.at[0][0], 0.59, 1e-10);
  assert_close(s.at[0][1], 0.61, 1e-10);
  /* a test that asks for shorter steps gets them */
  const int coarse = trace_line(&(cont_test){.dim = 0, .row = short_steps}, 10.0).rows;
  s = trace_line(&(cont_test){.dim = 0, .row = short_steps}, 0.25);
  assert_true(s.rows >= 20 && coarse >= 20);
  /* a test with nothing to run is refused */
  cont_branch_opts o = cont_branch_defaults();
  const cont_test none = {.dim = 0};
  o.tests = &none;
  o.ntests = 1;
  const char *why = NULL;
  assert_int_equal(cont_branch_check(&o, &line, &why), CONT_EINVAL);
  assert_non_null(strstr(why, "tests"));
}

/* sets of unknowns: "all but k" for any n, lists that say when they are full */
static void unknown_sets(void **state)
{
  (void)state;
  cont_unknowns s = cont_unknowns_all();
  assert_ok(cont_unknowns_remove(&s, 150, 201));   /* the old set stayed "all" past 9 unknowns, silently */
  assert_false(cont_unknowns_has(&s, 150));
  assert_true(cont_unknowns_has(&s, 0) && cont_unknowns_has(&s, 200) && cont_unknowns_has(&s, 100000));
  assert_ok(cont_unknowns_add(&s, 150));
  assert_true(cont_unknowns_has(&s, 150));
  for (int k = 0; k < CONT_MAX_WATCH; k++) assert_ok(cont_unknowns_remove(&s, k, 201));
  assert_int_equal(cont_unknowns_remove(&s, 99, 201), CONT_EINVAL);   /* the list left out is full: said */
  assert_true(cont_unknowns_has(&s, 99));
  s = cont_unknowns_none();
  for (int k = 0; k < CONT_MAX_WATCH; k++) assert_ok(cont_unknowns_add(&s, 10 * k));
  assert_int_equal(cont_unknowns_add(&s, 7), CONT_EINVAL);
  assert_false(cont_unknowns_has(&s, 7));
  assert_ok(cont_unknowns_add(&s, 10));   /* already there */
  assert_ok(cont_unknowns_remove(&s, 10, 0));
  assert_false(cont_unknowns_has(&s, 10));
  assert_int_equal(cont_unknowns_add(&s, -1), CONT_EINVAL);
  const cont_unknowns all = cont_unknowns_all();
  assert_false(cont_unknowns_has(&all, -1) || cont_unknowns_has(&s, -3));
  /* the driver locates the tracer's folds unless told otherwise: the
   * algebraic system's fold in alpha (u_2) with only tracer.folds set, none
   * with the tracer watching u_0 alone */
  for (int watch = 0; watch < 2; watch++) {
    cont_branch_opts o = alg_opts();
    o.branch_points = 0;
    o.tracer.folds = cont_unknowns_none();
    cont_unknowns_add(&o.tracer.folds, watch ? 2 : 0);
    const double u0[3] = {0, 0, 0}, dir[3] = {0, 0, 1};
    alg_seen a = {0};
    cont_observer obs = {alg_row, alg_special, &a};
    cont_branch *br = cont_branch_create(&alg, &o, &obs);
    assert_non_null(br);
    assert_ok(cont_branch_start(br, u0, dir));
    assert_ok(cont_branch_run(br));
    assert_int_equal(a.folds, watch ? 1 : 0);
    if (watch) assert_close(a.fold_alpha, exp(-1.0), 1e-12);
    cont_branch_free(br);
  }
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(driver_fold_and_pitchfork),
    cmocka_unit_test(driver_ends),
    cmocka_unit_test(options_checked),
    cmocka_unit_test(sparse_equals_dense),
    cmocka_unit_test(fold_continuation),
    cmocka_unit_test(zero_continuation),
    cmocka_unit_test(curve_owns_model),
    cmocka_unit_test(multiple_shooting_curve),
    cmocka_unit_test(api_statuses_and_setters),
    cmocka_unit_test(test_functions),
    cmocka_unit_test(unknown_sets),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
