// balloon_cpp.cpp — the libraries from C++: the published drag-free balloon
// at p_e = 15 (docs/model.md: Δ0 = −0.676) by the angle scan, and a problem of
// the program's own (the circle x² + y² = 1, with a lambda as its residual)
// traced with libcont's branch driver round through its two folds in y.
//   c++ balloon_cpp.cpp $(pkg-config --cflags --libs balloon)
#include <balloon/balloon.h>
#include <cont/cont.h>

#include <cmath>
#include <cstdio>
#include <vector>

int main()
{
  balloon_model m;
  balloon_model_default(&m);
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_VARIATIONAL);
  balloon_solution sol;
  if (!s || balloon_solve_pe_nearest(s, 15.0, 1, -0.676, &sol) != BALLOON_OK) return 1;
  const double delta0 = balloon_delta0_of_l0(&m, sol.shot.l0);
  std::printf("balloon %s from C++: p_e = 15, delta0 = %.6f (docs/model.md: -0.676)\n", BALLOON_VERSION_STRING, delta0);
  balloon_solver_free(s);

  cont_problem circle{};
  circle.n = 2;
  circle.fdf = [](const double *u, double *F, double *J, void *) -> int {
    F[0] = u[0] * u[0] + u[1] * u[1] - 1.0;
    if (J) {
      J[0] = 2.0 * u[0];
      J[1] = 2.0 * u[1];
    }
    return 0;
  };
  // round the circle from (1, 0) until the observer has seen both folds in y
  cont_branch_opts o = cont_branch_defaults();
  o.tracer.ftol = 1e-13;
  o.tracer.accept = 1e-12;
  o.tracer.h_max = 0.2;
  std::vector<double> folds;
  cont_observer obs{};
  obs.special = [](void *ctx, const cont_special *sp) -> int {
    auto *seen = static_cast<std::vector<double> *>(ctx);
    if (sp->kind == CONT_SPECIAL_FOLD && sp->k == 1) seen->push_back(sp->loc->at.u[0]);
    return seen->size() == 2;   // non-zero: the branch ends here
  };
  obs.ctx = &folds;
  cont_branch *br = cont_branch_create(&circle, &o, &obs);
  const double u0[2] = {1.0, 0.0}, dir[2] = {0.0, 1.0};
  if (!br || cont_branch_start(br, u0, dir) != CONT_OK || cont_branch_run(br) != CONT_OK) return 1;
  std::printf("libcont from C++: the circle traced (end: %s), folds in y at x =", cont_end_name(cont_branch_end(br)));
  for (double x : folds) std::printf(" %.15f", x);
  std::printf("\n");
  const bool ok = std::fabs(delta0 + 0.676) < 5e-4 && folds.size() == 2 && std::fabs(folds[0]) < 1e-12
                  && std::fabs(folds[1]) < 1e-12 && cont_branch_end(br) == CONT_END_STOPPED;
  cont_branch_free(br);
  return ok ? 0 : 1;
}
