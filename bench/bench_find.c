/* bench_find.c — a solve as a C program makes it (balloon_find and the
 * balloon's profile at 201 points, a solver made for each), the baseline
 * of bench_python.py, which makes the same solves from Python.
 *
 *   build/bench/bench_find            medians in µs, one line a case
 *
 * The cases are bench_python.py's: the virgin single-loop balloon of a
 * tension (drag-free: the quadrature), the balloon of a length reached
 * from the straight string, and the drag balloon of a tension. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>

#include "balloon/find.h"
#include "balloon/profile.h"
#include "balloon/status.h"
#include "timing.h"

enum { REPEAT = 201 };

typedef struct {
  const char *name;
  double dn, Lambda;        /* Lambda 0: λ_e */
  int by_pe;
  double value, guess;
} bench_case;

static int solve_once(const bench_case *c)
{
  balloon_model m;
  balloon_model_default(&m);
  m.dn = c->dn;
  if (c->Lambda > 0.0) {
    m.lambda_mode = BALLOON_LAMBDA_FIXED;
    m.Lambda = c->Lambda;
  }
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);
  balloon_solver_set_tolerances(s, 1e-8, 1e-10, 0.0);
  balloon_find_spec spec = c->by_pe ? balloon_find_pe(c->value) : balloon_find_l0(c->value);
  if (c->by_pe) {
    spec.has_delta0_guess = 1;
    spec.delta0_guess = c->guess;
  }
  balloon_found f;
  int st = balloon_find(s, &spec, &f);
  balloon_profile prof;
  if (st == BALLOON_OK) st = balloon_profile_of(balloon_solver_shooter(s), &m, &f.solutions[0].shot, 201, &prof, NULL, NULL);
  balloon_found_free(&f);
  balloon_solver_free(s);
  return st;
}

int main(void)
{
  const bench_case cases[] = {
    {"pe 15, delta0_guess -0.676", 0.0, 0.0, 1, 15.0, -0.676},
    {"delta0 -0.5 (l0 20/3)", 0.0, 0.0, 0, 10.0 / 1.5, 0.0},
    {"drag: pe 7, delta0_guess 0.23, dn 1, Lambda 2", 1.0, 2.0, 1, 7.0, 0.23},
  };
  for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
    double t[REPEAT];
    for (int r = 0; r < REPEAT; r++) {
      const double t0 = bench_now();
      if (solve_once(&cases[k]) != BALLOON_OK) {
        fprintf(stderr, "bench_find: %s did not solve\n", cases[k].name);
        return 1;
      }
      t[r] = bench_now() - t0;
    }
    printf("%s: %.1f us\n", cases[k].name, 1e6 * bench_median(t, REPEAT));
  }
  return 0;
}
