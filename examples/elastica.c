/* elastica.c — Euler buckling with libcont alone: the pinned–pinned
 * elastica θ'' + P sin θ = 0, θ'(0) = θ'(1) = 0 (θ the tangent's angle, P
 * the load), by second-order differences on N + 1 nodes (dense Jacobian,
 * n = N + 2 unknowns).  The straight strut θ = 0 is traced in P; its
 * branch points are located and checked against the discrete problem's
 * exact ones, P_k = 4N² sin²(kπ/2N) (→ (kπ)², Euler's loads), and the
 * buckled branch switched onto at the first is checked against the exact
 * elastica: at the end angle θ₀, P = 4 K(sin²(θ₀/2))² (K the complete
 * elliptic integral), to the differences' O(h²).
 *   cc elastica.c $(pkg-config --cflags --libs cont) -lm */
#include <cont/cont.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { N = 80 };                  /* nodes 0..N; unknowns θ_0..θ_N, P */
static const double h = 1.0 / N;
static const double pi = 3.14159265358979323846;

/* F_i = θ_{i−1} − 2θ_i + θ_{i+1} + h² P sin θ_i, with θ_{−1} = θ_1, θ_{N+1} = θ_{N−1} */
static int elastica_fdf(const double *x, double *F, double *J, void *params)
{
  (void)params;
  const int m = N + 1;
  const double P = x[N + 1];
  for (int i = 0; i <= N; i++) {
    const double tm = i > 0 ? x[i - 1] : x[1], tp = i < N ? x[i + 1] : x[N - 1];
    F[i] = tm - 2.0 * x[i] + tp + h * h * P * sin(x[i]);
  }
  if (!J) return 0;
  for (long k = 0; k < (long)m * (m + 1); k++) J[k] = 0.0;
  for (int i = 0; i <= N; i++) {
    J[i + m * i] = -2.0 + h * h * P * cos(x[i]);
    if (i > 0) J[i + m * (i - 1)] += i == N ? 2.0 : 1.0;
    if (i < N) J[i + m * (i + 1)] += i == 0 ? 2.0 : 1.0;
    J[i + m * (N + 1)] = h * h * sin(x[i]);
  }
  return 0;
}

/* K(m) by the arithmetic–geometric mean: π / (2 AGM(1, √(1 − m))) */
static double ellip_K(double m)
{
  double a = 1.0, b = sqrt(1.0 - m);
  for (int i = 0; i < 60 && fabs(a - b) > 1e-16 * a; i++) {
    const double c = 0.5 * (a + b);
    b = sqrt(a * b);
    a = c;
  }
  return pi / (2.0 * a);
}

typedef struct {
  int nbp;
  double bp[8];
  double worst_buckled;     /* largest relative miss of P against the exact elastica */
  long buckled_rows;
} found;

static int on_special(void *ctx, const cont_special *sp)
{
  found *f = ctx;
  if (sp->kind == CONT_SPECIAL_BRANCH_POINT && sp->branch == 0 && f->nbp < 8) f->bp[f->nbp++] = sp->loc->at.u[N + 1];
  return 0;
}

static int on_row(void *ctx, const cont_row *r)
{
  found *f = ctx;
  /* the branch switched onto at the first branch point: buckled in one half-wave */
  if (r->branch != 1 || fabs(r->pt->u[0]) < 0.05) return 0;
  const double theta0 = fabs(r->pt->u[0]), P = r->pt->u[N + 1], exact = pow(2.0 * ellip_K(pow(sin(theta0 / 2), 2)), 2);
  f->worst_buckled = fmax(f->worst_buckled, fabs(P - exact) / exact);
  f->buckled_rows++;
  return 0;
}

int main(void)
{
  cont_problem p = {.n = N + 2, .fdf = elastica_fdf};
  cont_branch_opts o = cont_branch_defaults();
  o.param = N + 1;               /* in P, from 1 to 100 (past (3π)² = 88.8) */
  o.target = 100.0;
  o.tracer.ftol = 1e-12;
  o.tracer.accept = 1e-10;
  o.tracer.h_max = 2.0;
  o.folds = cont_unknowns_none();
  o.switch_branches = 1;         /* and the buckled branches through every branch point */
  o.max_branch_points = 1;       /* (the first: Euler's) */
  o.max_points = 400;
  o.switch_eps = 0.05;
  found f = {0};
  cont_observer obs = {on_row, on_special, &f};
  cont_branch *br = cont_branch_create(&p, &o, &obs);
  double *u0 = calloc(N + 2, sizeof(double)), *dir = calloc(N + 2, sizeof(double));
  u0[N + 1] = 1.0;
  dir[N + 1] = 1.0;
  if (!br || cont_branch_start(br, u0, dir) != CONT_OK || cont_branch_run(br) != CONT_OK) return 1;
  int ok = f.nbp == 3 && cont_branch_end(br) == CONT_END_TARGET;
  printf("libcont %s: elastica, N = %d: %d branch points on the straight strut\n", CONT_VERSION, N, f.nbp);
  for (int k = 1; k <= f.nbp; k++) {
    const double discrete = pow(2.0 * N * sin(k * pi / (2.0 * N)), 2), euler = pow(k * pi, 2);
    printf("  P_%d = %.12f  (discrete exact %.12f, difference %.1e; Euler (k pi)^2 = %.6f)\n", k, f.bp[k - 1],
           discrete, f.bp[k - 1] - discrete, euler);
    ok = ok && fabs(f.bp[k - 1] - discrete) < 1e-8 * discrete;
  }
  printf("  buckled branch: %ld rows, P within %.2e (relative) of the exact elastica's\n", f.buckled_rows,
         f.worst_buckled);
  ok = ok && f.buckled_rows > 10 && f.worst_buckled < 2e-3;
  cont_branch_free(br);
  free(u0);
  free(dir);
  return ok ? 0 : 1;
}
