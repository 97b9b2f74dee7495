/* bratu_sparse.c — a user's own boundary-value problem traced with libcont
 * alone: the Bratu problem u'' + λ eᵘ = 0, u(0) = u(1) = 0, by Numerov's
 * fourth-order finite differences on N = 200 interior points, with a
 * sparse Jacobian (tridiagonal in u, a dense λ column: 4N − 2 nonzeros of
 * N (N + 1)) that the tracer factors with KLU.  The curve is traced from
 * u = 0, λ = 0 through its fold, which is located by Newton on the minimally
 * augmented system (the problem gives its second derivatives) and checked
 * against the exact λ_c = 3.513830719125161 (Numerov's error is O(h⁴)).
 *   cc bratu_sparse.c $(pkg-config --cflags --libs cont) -lm */
#include <cont/cont.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bratu_numerov.h"   /* the problem: residual, sparse Jacobian, second derivatives */

enum { N = 200 };            /* interior points; unknowns u_1..u_N, λ */

static double fold_lambda = NAN, fold_error = NAN;

static int on_special(void *ctx, const cont_special *sp)
{
  (void)ctx;
  if (sp->kind != CONT_SPECIAL_FOLD || sp->k != N) return 0;
  fold_lambda = sp->loc->at.u[N];
  fold_error = fabs(sp->loc->lo.u[N] - sp->loc->hi.u[N]);
  return 0;
}

int main(void)
{
  bratu b;
  if (bratu_init(&b, N) != 0) return 1;
  const cont_problem p = bratu_problem(&b, 1, 1);   /* sparse, with second derivatives */

  /* the branch driver: from u = 0, λ = 0 up the lower branch, through
   * the fold and on along the upper one until the middle value u(1/2)
   * reaches 4; folds located in λ */
  cont_branch_opts o = cont_branch_defaults();
  o.param = N / 2;                     /* u_{N/2+1}, at x = 1/2 + h/2 */
  o.target = 4.0;
  o.tracer.ftol = 1e-12;
  o.tracer.accept = 1e-10;
  o.tracer.h_max = 0.5;
  o.tracer.folds = cont_unknowns_none();
  cont_unknowns_add(&o.tracer.folds, N);
  o.branch_points = 0;
  o.max_points = 500;
  cont_observer obs = {NULL, on_special, NULL};
  double *u0 = calloc(N + 1, sizeof(double)), *dir = calloc(N + 1, sizeof(double));
  dir[N] = 1.0;
  cont_branch *br = cont_branch_create(&p, &o, &obs);
  if (!br || cont_branch_start(br, u0, dir) != CONT_OK || cont_branch_run(br) != CONT_OK) return 1;
  const cont_branch_stats st = cont_branch_stats_of(br);
  const double lambda_c = 3.513830719125161;
  printf("libcont %s: Bratu by Numerov, N = %d, %ld nonzeros of %ld: %ld rows to the %s, fold at lambda = "
         "%.15f (Newton's error estimate %s 1e-12; exact %.15f, difference %.2e), %ld evaluations\n", CONT_VERSION, N,
         b.pattern.nnz, (long)N * (N + 1), st.rows, cont_end_name(cont_branch_end(br)), fold_lambda,
         fold_error < 1e-12 ? "below" : "above", lambda_c, fold_lambda - lambda_c, st.evaluations);
  const int ok = cont_branch_end(br) == CONT_END_TARGET && fabs(fold_lambda - lambda_c) < 1e-7 && fold_error < 1e-12;
  cont_branch_free(br);
  bratu_free(&b);
  free(u0);
  free(dir);
  return ok ? 0 : 1;
}
