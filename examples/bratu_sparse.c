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

enum { N = 200 };                 /* interior points; unknowns u_1..u_N, λ */
static const double h = 1.0 / (N + 1);
static long colptr[N + 2], rowind[4 * N - 2];

/* F_i = u_{i−1} − 2u_i + u_{i+1} + (h²λ/12)(e^{u_{i−1}} + 10 e^{u_i} + e^{u_{i+1}}), u_0 = u_{N+1} = 0 */
static int bratu_fdf(const double *x, double *F, double *J, void *params)
{
  (void)params;
  const double lam = x[N], c = h * h / 12.0;
  for (int i = 0; i < N; i++) {
    const double um = i > 0 ? x[i - 1] : 0.0, up = i < N - 1 ? x[i + 1] : 0.0;
    F[i] = um - 2.0 * x[i] + up + c * lam * (exp(um) + 10.0 * exp(x[i]) + exp(up));
  }
  if (!J) return 0;
  long k = 0;
  for (int j = 0; j < N; j++) {         /* column u_j: rows j−1, j, j+1 */
    const double e = c * lam * exp(x[j]);
    if (j > 0) J[k++] = 1.0 + e;
    J[k++] = -2.0 + 10.0 * e;
    if (j < N - 1) J[k++] = 1.0 + e;
  }
  for (int i = 0; i < N; i++) {         /* column λ: every row */
    const double um = i > 0 ? x[i - 1] : 0.0, up = i < N - 1 ? x[i + 1] : 0.0;
    J[k++] = c * (exp(um) + 10.0 * exp(x[i]) + exp(up));
  }
  return 0;
}

/* H[i + N j] = Σ_l v_l ∂²F_i/∂x_l∂x_j (dense N × (N + 1)) */
static int bratu_fuu(const double *x, const double *v, double *H, void *params)
{
  (void)params;
  const double lam = x[N], c = h * h / 12.0;
  for (long k = 0; k < (long)N * (N + 1); k++) H[k] = 0.0;
  for (int i = 0; i < N; i++)
    for (int j = i - 1; j <= i + 1; j++) {
      if (j < 0 || j >= N) continue;
      const double w = j == i ? 10.0 : 1.0, e = c * w * exp(x[j]);
      H[i + (long)N * j] = v[j] * lam * e + v[N] * e;
      H[i + (long)N * N] += v[j] * e;
    }
  return 0;
}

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
  long k = 0;
  for (int j = 0; j < N; j++) {
    colptr[j] = k;
    for (int i = j - 1; i <= j + 1; i++)
      if (i >= 0 && i < N) rowind[k++] = i;
  }
  colptr[N] = k;
  for (int i = 0; i < N; i++) rowind[k++] = i;
  colptr[N + 1] = k;
  const cont_pattern pattern = {k, colptr, rowind};
  cont_problem p = {.n = N + 1, .fdf = bratu_fdf, .fuu = bratu_fuu, .pattern = &pattern};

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
  o.folds = o.tracer.folds;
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
         "%.15f (Newton's error estimate %.1e; exact %.15f, difference %.2e), %ld evaluations\n", CONT_VERSION, N,
         pattern.nnz, (long)N * (N + 1), st.rows, cont_end_name(cont_branch_end(br)), fold_lambda, fold_error,
         lambda_c, fold_lambda - lambda_c, st.evaluations);
  const int ok = cont_branch_end(br) == CONT_END_TARGET && fabs(fold_lambda - lambda_c) < 1e-7;
  cont_branch_free(br);
  free(u0);
  free(dir);
  return ok ? 0 : 1;
}
