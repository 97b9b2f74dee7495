/* bench_sparse.c — what a sparse Jacobian buys: the Bratu problem by
 * Numerov (examples/bratu_numerov.h) traced from λ = 0 through its fold
 * to u(1/2) = 4 by the branch driver, with the Jacobian dense (LU of
 * (N+1)², the dense tracer) and sparse (KLU), N = 50 … 1600 (dense only to
 * 400: at 800 it takes 95 s a trace); median wall time of 5 runs, both
 * located folds printed (Brent's, without second derivatives).  Never
 * fails on timing. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>

#include "bratu_numerov.h"
#include "timing.h"

static double fold;

static int on_special(void *ctx, const cont_special *sp)
{
  const bratu *b = ctx;
  if (sp->kind == CONT_SPECIAL_FOLD && sp->k == b->N) fold = sp->loc->at.u[b->N];
  return 0;
}

/* one trace: its wall time, the fold into *f, the rows into *rows */
static double trace(bratu *b, int sparse, double *f, long *rows)
{
  const cont_problem p = bratu_problem(b, sparse, 0);
  cont_branch_opts o = cont_branch_defaults();
  o.param = b->N / 2;
  o.target = 4.0;
  o.tracer.ftol = 1e-12;
  o.tracer.accept = 1e-10;
  o.tracer.h_max = 0.5;
  o.tracer.folds = cont_unknowns_none();
  cont_unknowns_add(&o.tracer.folds, b->N);
  o.folds = o.tracer.folds;
  o.branch_points = 0;
  cont_observer obs = {NULL, on_special, b};
  double *u0 = calloc((size_t)b->N + 1, sizeof(double)), *dir = calloc((size_t)b->N + 1, sizeof(double));
  dir[b->N] = 1.0;
  fold = NAN;
  const double t0 = bench_now();
  cont_branch *br = cont_branch_create(&p, &o, &obs);
  if (br && cont_branch_start(br, u0, dir) == CONT_OK) cont_branch_run(br);
  const double t = bench_now() - t0;
  *f = fold;
  *rows = br ? cont_branch_stats_of(br).rows : 0;
  cont_branch_free(br);
  free(u0);
  free(dir);
  return t;
}

int main(void)
{
  printf("Bratu by Numerov through its fold, branch driver, median of 5 runs\n");
  printf("%6s %8s %6s %12s %12s %8s   %s\n", "N", "nonzeros", "rows", "dense s", "sparse s", "ratio", "folds (dense, sparse)");
  const int Ns[] = {50, 100, 200, 400, 800, 1600};
  for (size_t c = 0; c < sizeof Ns / sizeof *Ns; c++) {
    bratu b;
    if (bratu_init(&b, Ns[c]) != 0) return 1;
    double td[5], ts[5], fd = NAN, fs = NAN;
    long rows = 0;
    const int dense = b.N <= 400;
    for (int r = 0; r < 5; r++) {
      td[r] = dense ? trace(&b, 0, &fd, &rows) : NAN;
      ts[r] = trace(&b, 1, &fs, &rows);
    }
    qsort(td, 5, sizeof *td, bench_cmp);
    qsort(ts, 5, sizeof *ts, bench_cmp);
    if (dense)
      printf("%6d %8ld %6ld %12.4f %12.4f %8.1f   %.15f %.15f\n", b.N, b.pattern.nnz, rows, td[2], ts[2],
             td[2] / ts[2], fd, fs);
    else
      printf("%6d %8ld %6ld %12s %12.4f %8s   %17s %.15f\n", b.N, b.pattern.nnz, rows, "-", ts[2], "-", "-", fs);
    bratu_free(&b);
  }
  return 0;
}
