/* test_continuation.c — the generic layer on problems with exact answers:
 * the Bratu problem by shooting (fold λ_c = 3.513830719125161 where
 * u'(0) = 4), and the algebraic system
 *   F = (−2x₁ + x₂ + α e^{x₁}, x₁ − 2x₂ + α e^{x₂})
 * (fold at α = 1/e, x = (1, 1); pitchfork at α = 3e⁻³, x = (3, 3)), and
 * refining a point traced on a perturbed copy of it (cont_refine). */
#include "check.h"
#include "problems.h"

#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "cont/locate.h"
#include "cont/refine.h"
#include "cont/tracer.h"

/* ---- the algebraic system ---------------------------------------------- */


/* second derivatives along v: H[:, j] = Σ_l v_l ∂²F/∂u_l∂u_j */
static int alg_fuu(const double *u, const double *v, double *H, void *params)
{
  (void)params;
  double e1 = exp(u[0]), e2 = exp(u[1]), a = u[2];
  /* F1_x1x1 = a e1, F1_x1a = e1; F2_x2x2 = a e2, F2_x2a = e2 */
  H[0] = v[0] * a * e1 + v[2] * e1;  H[1] = 0.0;                      /* column x1 */
  H[2] = 0.0;                        H[3] = v[1] * a * e2 + v[2] * e2; /* column x2 */
  H[4] = v[0] * e1;                  H[5] = v[1] * e2;                 /* column α */
  return 0;
}

static const cont_problem alg = {.n = 3, .fdf = alg_fdf, .fuu = alg_fuu};

/* trace from x = 0, α = 0 upward in α; locate the fold in α and the branch
 * point on the symmetric branch; switch onto the asymmetric branch */
static void algebraic_fold_and_pitchfork(void **state)
{
  (void)state;
  cont_tracer_opts o = cont_tracer_defaults();
  o.ftol = 1e-14;
  o.accept = 1e-12;
  o.h_max = 0.2;
  cont_tracer *tr = cont_tracer_create(&alg, &o);
  const double u0[3] = {0, 0, 0}, dir[3] = {0, 0, 1};
  assert_ok(cont_tracer_start(tr, u0, dir));
  int k_alpha = 2, folds = 0, bps = 0;
  cont_located bp, loc;
  assert_ok(cont_located_init(&bp, &alg));
  assert_ok(cont_located_init(&loc, &alg));
  cont_point fold;
  assert_ok(cont_point_init(&fold, &alg));
  for (int i = 0; i < 400 && cont_tracer_point(tr)->u[0] < 4.0; i++) {
    assert_ok(cont_tracer_step(tr));
    const cont_point *a = cont_tracer_previous(tr), *b = cont_tracer_point(tr);
    if ((a->t[2] > 0) != (b->t[2] > 0)) {
      assert_ok(cont_locate(tr, a, b, cont_test_fold, &k_alpha, 1e-14, &loc));
      assert_close(loc.at.u[2], exp(-1.0), 1e-12);
      assert_close(loc.at.u[0], 1.0, 1e-7);    /* x is flat in α there: √ of the error */
      /* Newton on the minimally augmented system finds x itself to round-off */
      cont_fold_stats st;
      assert_ok(cont_fold_newton(tr, k_alpha, a, &fold, &st));
      assert_close(fold.u[2], exp(-1.0), 1e-15);
      assert_close(fold.u[0], 1.0, 1e-12);
      assert_close(fold.u[1], 1.0, 1e-12);
      folds++;
    }
    if ((a->det > 0) != (b->det > 0)) {
      assert_ok(cont_locate(tr, a, b, cont_test_branch, NULL, 1e-14, &loc));
      assert_close(loc.at.u[0], 3.0, 1e-9);
      assert_close(loc.at.u[1], 3.0, 1e-9);
      assert_close(loc.at.u[2], 3.0 * exp(-3.0), 1e-10);
      cont_located_copy(&bp, &loc);
      bps++;
    }
  }
  assert_int_equal(folds, 1);
  assert_int_equal(bps, 1);

  /* both sides of the pitchfork leave the symmetric branch, x₁ − x₂ = ±… */
  for (int side = -1; side <= 1; side += 2) {
    double us[3], ds[3];
    assert_ok(cont_switch(tr, &bp, 0.05, side, us, ds));
    cont_tracer *t2 = cont_tracer_create(&alg, &o);
    assert_ok(cont_tracer_start(t2, us, ds));
    for (int i = 0; i < 10; i++) assert_ok(cont_tracer_step(t2));
    const cont_point *q = cont_tracer_point(t2);
    double F[2];
    alg_fdf(q->u, F, NULL, NULL);
    assert_true(fabs(F[0]) < 1e-12 && fabs(F[1]) < 1e-12);
    assert_true(fabs(q->u[0] - q->u[1]) > 0.1);      /* off the symmetric branch */
    cont_tracer_free(t2);
  }
  cont_located_free(&bp);
  cont_located_free(&loc);
  cont_point_free(&fold);
  cont_tracer_free(tr);
}

/* ---- Bratu by shooting ---------------------------------------------------- */

typedef struct {
  SUNContext ctx;
  void *cv;
  N_Vector y;
  SUNNonlinearSolver nls;
} bratu;

/* y = (u, v, u_s, v_s, u_λ, v_λ, u_ss, v_ss, u_sλ, v_sλ, u_λλ, v_λλ);
 * λ rides in user data */
static int bratu_rhs(sunrealtype x, N_Vector Y, N_Vector Yd, void *data)
{
  (void)x;
  double lam = *(double *)data, *y = N_VGetArrayPointer(Y), *d = N_VGetArrayPointer(Yd);
  double e = exp(y[0]), us = y[2], ul = y[4];
  d[0] = y[1];
  d[1] = -lam * e;
  d[2] = y[3];
  d[3] = -lam * e * us;
  d[4] = y[5];
  d[5] = -e - lam * e * ul;
  d[6] = y[7];
  d[7] = -lam * e * (us * us + y[6]);
  d[8] = y[9];
  d[9] = -e * us - lam * e * (us * ul + y[8]);
  d[10] = y[11];
  d[11] = -2.0 * e * ul - lam * e * (ul * ul + y[10]);
  return 0;
}

static double bratu_lambda;

static int bratu_fdf(const double *u, double *F, double *J, void *params)
{
  bratu *b = params;
  double *y = N_VGetArrayPointer(b->y);
  double y0[12] = {0, u[0], 0, 1, 0, 0, 0, 0, 0, 0, 0, 0};
  memcpy(y, y0, sizeof y0);
  bratu_lambda = u[1];
  CVodeReInit(b->cv, 0.0, b->y);
  CVodeSetUserData(b->cv, &bratu_lambda);
  CVodeSetStopTime(b->cv, 1.0);
  double t;
  if (CVode(b->cv, 1.0, b->y, &t, CV_NORMAL) < 0) return 1;
  F[0] = y[0];
  if (J) {
    J[0] = y[2];   /* ∂u(1)/∂s */
    J[1] = y[4];   /* ∂u(1)/∂λ */
  }
  return 0;
}

static int bratu_fuu(const double *u, const double *v, double *H, void *params)
{
  bratu *b = params;
  double F[1];
  if (bratu_fdf(u, F, NULL, b) != 0) return 1;
  const double *y = N_VGetArrayPointer(b->y);
  H[0] = v[0] * y[6] + v[1] * y[8];    /* ∂/∂s of v·∇u(1) */
  H[1] = v[0] * y[8] + v[1] * y[10];   /* ∂/∂λ */
  return 0;
}

static void bratu_fold(void **state)
{
  (void)state;
  bratu b;
  SUNContext_Create(NULL, &b.ctx);
  b.y = N_VNew_Serial(12, b.ctx);
  N_VConst(0.0, b.y);
  b.cv = CVodeCreate(CV_ADAMS, b.ctx);
  CVodeInit(b.cv, bratu_rhs, 0.0, b.y);
  CVodeSStolerances(b.cv, 1e-13, 1e-15);
  CVodeSetMaxNumSteps(b.cv, 100000);
  b.nls = SUNNonlinSol_FixedPoint(b.y, 0, b.ctx);
  CVodeSetNonlinearSolver(b.cv, b.nls);

  const cont_problem p = {.n = 2, .fdf = bratu_fdf, .fuu = bratu_fuu, .params = &b};
  cont_tracer_opts o = cont_tracer_defaults();
  o.ftol = 1e-13;
  o.accept = 1e-11;
  cont_tracer *tr = cont_tracer_create(&p, &o);
  const double u0[2] = {0.5, 0.5}, dir[2] = {1, 1};
  assert_ok(cont_tracer_start(tr, u0, dir));
  int k_lambda = 1, found = 0;
  cont_located loc;
  cont_point fold;
  assert_ok(cont_located_init(&loc, &p));
  assert_ok(cont_point_init(&fold, &p));
  for (int i = 0; i < 300 && !found; i++) {
    assert_ok(cont_tracer_step(tr));
    const cont_point *a = cont_tracer_previous(tr), *c = cont_tracer_point(tr);
    if ((a->t[1] > 0) != (c->t[1] > 0)) {
      assert_ok(cont_locate(tr, a, c, cont_test_fold, &k_lambda, 1e-10, &loc));
      print_message("# Bratu fold: lambda = %.15f, u'(0) = %.12f, %d corrections, spread %.1e\n",
                    loc.at.u[1], loc.at.u[0], loc.evaluations, fabs(loc.lo.u[1] - loc.hi.u[1]));
      assert_close(loc.at.u[1], 3.513830719125161, 1e-9);
      assert_close(loc.at.u[0], 4.0, 1e-6);
      /* and by Newton on the minimally augmented system, from the far end
       * of the step (not from Brent's answer): quadratic convergence */
      cont_fold_stats st;
      assert_ok(cont_fold_newton(tr, k_lambda, c, &fold, &st));
      print_message("# Bratu fold by Newton: lambda = %.15f, u'(0) = %.12f, %d iterations, residuals",
                    fold.u[1], fold.u[0], st.iterations);
      for (int r = 0; r < st.nresiduals; r++) print_message(" %.1e", st.residuals[r]);
      print_message("\n");
      assert_close(fold.u[1], 3.513830719125161, 1e-11);
      assert_close(fold.u[0], 4.0, 1e-6);
      assert_true(st.iterations <= 6);
      found = 1;
    }
  }
  assert_true(found);
  cont_located_free(&loc);
  cont_point_free(&fold);
  cont_tracer_free(tr);
  CVodeFree(&b.cv);
  SUNNonlinSolFree(b.nls);
  N_VDestroy(b.y);
  SUNContext_Free(&b.ctx);
}

/* the curve and its fold are the same traced either way */
static void algebraic_reversible(void **state)
{
  (void)state;
  cont_tracer_opts o = cont_tracer_defaults();
  o.ftol = 1e-14;
  o.accept = 1e-12;
  double fold[2];
  const double starts[2][3] = {{0, 0, 0}, {2, 2, 2 * exp(-2.0)}};
  const double dirs[2][3] = {{0, 0, 1}, {-1, -1, 0}};
  for (int run = 0; run < 2; run++) {
    cont_tracer *tr = cont_tracer_create(&alg, &o);
    assert_ok(cont_tracer_start(tr, starts[run], dirs[run]));
    int k = 2;
    fold[run] = NAN;
    for (int i = 0; i < 200 && isnan(fold[run]); i++) {
      assert_ok(cont_tracer_step(tr));
      const cont_point *a = cont_tracer_previous(tr), *b = cont_tracer_point(tr);
      if ((a->t[2] > 0) != (b->t[2] > 0)) {
        cont_located loc;
        assert_ok(cont_located_init(&loc, &alg));
        assert_ok(cont_locate(tr, a, b, cont_test_fold, &k, 1e-14, &loc));
        fold[run] = loc.at.u[2];
        cont_located_free(&loc);
      }
    }
    cont_tracer_free(tr);
  }
  assert_close(fold[0], fold[1], 1e-13);
}

/* the algebraic system with a systematic error of 1e-6 (as a loose
 * integration tolerance would give): F + 1e-6 (sin x₁, cos x₂) */
static int alg_coarse_fdf(const double *u, double *F, double *J, void *params)
{
  alg_fdf(u, F, J, params);
  F[0] += 1e-6 * sin(u[0]);
  F[1] += 1e-6 * cos(u[1]);
  if (J) {
    J[0] += 1e-6 * cos(u[0]);
    J[3] -= 1e-6 * sin(u[1]);
  }
  return 0;
}

static const cont_problem alg_coarse = {.n = 3, .fdf = alg_coarse_fdf};

/* Points traced on the coarse copy, refined on the exact system: F = 0 to
 * round-off in two or three evaluations, on the hyperplane asked for (α
 * held, or across the tangent); on the symmetric branch x = α eˣ exactly.
 * A Jacobian three times too large contracts by only 2/3 a step: no
 * settling within max_evals, said so. */
static void refine_chord(void **state)
{
  (void)state;
  cont_tracer_opts o = cont_tracer_defaults();
  o.ftol = 1e-13;
  o.accept = 1e-12;
  o.h_max = 0.1;
  cont_tracer *tr = cont_tracer_create(&alg_coarse, &o);
  const double u0[3] = {0, 0, 0}, dir[3] = {0, 0, 1};
  assert_ok(cont_tracer_start(tr, u0, dir));
  const double e_alpha[3] = {0, 0, 1};
  for (int i = 0; i < 6; i++) {
    assert_ok(cont_tracer_step(tr));
    const cont_point *pt = cont_tracer_point(tr);
    double F[2];
    alg_fdf(pt->u, F, NULL, NULL);
    assert_true(fmax(fabs(F[0]), fabs(F[1])) > 1e-8);   /* the coarse point is off the exact curve */
    for (int side = 0; side < 2; side++) {
      const double *normal = side == 0 ? e_alpha : pt->t;
      cont_refiner r;
      assert_int_equal(cont_refine(&r, &alg, pt, normal, NULL), CONT_OK);
      assert_true(r.evaluations >= 2 && r.evaluations <= 3);
      double u[3];
      for (int j = 0; j < 3; j++) u[j] = r.u[j] - r.correction[j];
      alg_fdf(u, F, NULL, NULL);
      assert_true(fmax(fabs(F[0]), fabs(F[1])) <= 1e-14);
      double off = 0.0;
      for (int j = 0; j < 3; j++) off += normal[j] * (u[j] - pt->u[j]);
      assert_close(off, 0.0, 1e-15);
      assert_close(u[0], u[1], 1e-14);                    /* the symmetric branch */
      assert_close(u[0], u[2] * exp(u[0]), 1e-14);
      cont_refiner_free(&r);
    }
    cont_point bad;
    assert_ok(cont_point_init(&bad, &alg));
    cont_point_copy(&bad, pt);
    for (int j = 0; j < 6; j++) bad.J[j] *= 3.0;
    cont_refiner r;
    cont_refine_opts ro = cont_refine_defaults();
    ro.tol = 1e-12;
    assert_int_equal(cont_refine(&r, &alg, &bad, e_alpha, &ro), CONT_ENOCONV);
    assert_int_equal(r.evaluations, ro.max_evals);
    cont_refiner_free(&r);
    cont_point_free(&bad);
  }
  cont_tracer_free(tr);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(algebraic_fold_and_pitchfork),
    cmocka_unit_test(algebraic_reversible),
    cmocka_unit_test(bratu_fold),
    cmocka_unit_test(refine_chord),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
