/* solve.h — steady balloons: Newton on the shooting residual, and the
 * strategies that find a balloon without a guessed angle.
 *
 * The shooting residual is R = r(l0) − (ρ_e, 0, 0), ρ_e the rotating eyelet's
 * radius (1 unless the scene says otherwise; planar: its x and z
 * components).  The unknowns are the four shot inputs u = (p_e, α, β, l0)
 * less β when planar, less the one that is fixed: l0 (given Δ0 or l0) or
 * p_e (given the eyelet tension).  Newton runs in KINSOL with the exact
 * Jacobian from the shot's forward sensitivities.
 *
 * Strategies (docs/guide.md tells their limits):
 *  - balloon_solve_l0: start from the nearly straight string at small l0
 *    and step l0 toward the target, as a string that starts taut and is
 *    let out would go;
 *  - balloon_solve_pe: scan the launch angle α at the given p_e, shooting
 *    down to the rotating eyelet's plane, and refine every root (with drag:
 *    from the drag-free roots, stepping d_n up to its value);
 *  - balloon_solver_newton / balloon_solver_step: from a given guess.
 *
 * The strategies shoot once over the whole string (single shooting); the
 * final Newton of balloon_solver_newton may instead cut the string into
 * segments (multiple shooting, src/steady/multishoot.c): on request, or
 * automatically when single shooting amplifies perturbations of the
 * launch too much or does not converge. */
#ifndef BALLOON_SOLVE_H
#define BALLOON_SOLVE_H

#include "balloon/model.h"
#include "balloon/residual.h"
#include "balloon/shoot.h"

#ifdef __cplusplus
extern "C" {
#endif


typedef struct balloon_solver balloon_solver;

/* The solver keeps its own copy of the model (balloon_solver_model).  Its
 * shooter steps in the tension clock (balloon_shooter_set_clock on
 * balloon_solver_shooter changes that). */
balloon_solver *balloon_solver_create(const balloon_model *m, balloon_sens_method method);
void balloon_solver_free(balloon_solver *s);

/* A new solver with s's model and configuration (method, tolerances,
 * integrator, clock, shooting, l0_max; not its progress hook). */
balloon_solver *balloon_solver_clone(const balloon_solver *s);

balloon_model *balloon_solver_model(balloon_solver *s);
balloon_shooter *balloon_solver_shooter(balloon_solver *s);
balloon_sens_method balloon_solver_method(const balloon_solver *s);
double balloon_solver_rtol(const balloon_solver *s);

/* The size of the solver's end-position error in units of rtol at (p_e,
 * l0), which Newton's tolerances are multiplied by: the model's
 * (balloon_model_residual_scale: about the deformed length) for shooting,
 * 1 for the quadrature, whose error does not grow along the string. */
double balloon_solver_residual_scale(const balloon_solver *s, double pe, double l0);
double balloon_solver_atol(const balloon_solver *s);

/* Integrator tolerances and the Newton residual tolerance (0: rtol).  The
 * setters return BALLOON_OK, or BALLOON_EINVAL (changing nothing) for a
 * value out of range: 0 < rtol < 1, atol > 0, ftol ≥ 0. */
int balloon_solver_set_tolerances(balloon_solver *s, double rtol, double atol, double ftol);

/* Largest undeformed length the p_e scan explores (default 4h; 0: the
 * default), and the families of balloon_solve_l0_all are followed to. */
int balloon_solver_set_l0_max(balloon_solver *s, double l0_max);
double balloon_solver_l0_max(const balloon_solver *s);

/* A long search (the angle scan, the families of balloon_solve_l0_all)
 * tells fn how far it has come: a stage's name and the fraction done. */
typedef void (*balloon_progress_fn)(void *ctx, const char *stage, double fraction);
void balloon_solver_set_progress(balloon_solver *s, balloon_progress_fn fn, void *ctx);
void balloon_solver_report(balloon_solver *s, const char *stage, double fraction);

/* A long search (the angle scan, the families of balloon_solve_l0_all,
 * the steps toward a target) asks fn between its steps whether to stop
 * (the caller's Ctrl-C, say); once it says so (non-zero) the search
 * returns BALLOON_EINTERRUPTED.  balloon_solver_interrupted asks fn
 * (latched: 1 from then on, until the next set_interrupt).  A clone has
 * no hook. */
typedef int (*balloon_interrupt_fn)(void *ctx);
void balloon_solver_set_interrupt(balloon_solver *s, balloon_interrupt_fn fn, void *ctx);
int balloon_solver_interrupted(balloon_solver *s);

/* The most axis crossings the p_e scan looks for: a tension whose
 * balloons must cross more often (balloon_model_crossings_min) is refused
 * at once with BALLOON_ETOOMANY.  Below p_e's least value
 * (balloon_model_pe_min) the scan returns BALLOON_EIMPOSSIBLE at once. */
enum { BALLOON_MAX_CROSSINGS = 1000 };

/* How balloon_solver_newton shoots (default: single).  segments ≥ 2 is M
 * for multiple shooting (0: a quarter of the loop length π√(p_e/λ_e) per
 * segment, at least 4, at most 256); auto switches to it when the growth
 * (balloon_solution.growth) exceeds max_growth (≤ 0: 100) or when single
 * shooting does not converge.  The growth is
 *   G = max_j σ_j max_i |∂R_i/∂u_j| / max(1, λ_e l0),
 * σ = p_e, 1, 1, l0 for u = p_e, α, β, l0: how much a relative change of a
 * launch unknown moves the far end, relative to the string's length
 * (about 1 for a straight string; measured 1–3 on the paper's curves). */
int balloon_solver_set_shooting(balloon_solver *s, balloon_shooting mode, int segments, double max_growth);
balloon_shooting balloon_solver_shooting(const balloon_solver *s);
const char *balloon_shooting_why_name(balloon_shooting_why why);

/* The growth G at the balloon x (one shot with sensitivities); NaN if the
 * shot fails.  fix says which launch unknowns count, as in Newton. */
double balloon_solver_growth(balloon_solver *s, balloon_fix fix, const balloon_shot *x);

/* Newton from sol->shot, holding l0 or p_e at its value there, with the
 * solver's shooting (sol->segments and sol->why tell which was used). */
int balloon_solver_newton(balloon_solver *s, balloon_fix fix, balloon_solution *sol);

/* The same by single shooting, whatever the solver's shooting; sets
 * sol->growth.  The strategies use it. */
int balloon_solver_newton_single(balloon_solver *s, balloon_fix fix, balloon_solution *sol);

/* From a solution, step the fixed quantity (l0 or p_e) to target. */
int balloon_solver_step(balloon_solver *s, balloon_fix fix, double target, balloon_solution *sol);

/* The balloon at undeformed length l0 reached from the straight string. */
int balloon_solve_l0(balloon_solver *s, double l0, balloon_solution *sol);


/* Index of the balloon in list (sorted by l0) whose Δ0 is nearest delta0;
 * with use_delta0 = 0 the first, the shortest string. */
int balloon_nearest_delta0(const balloon_model *m, const balloon_solution *list, int n, int use_delta0,
                           double delta0);

/* The balloon of p_e = pe nearest to Δ0 = delta0 (with use_delta0 = 0:
 * the shortest string), by the angle scan. */
int balloon_solve_pe_nearest(balloon_solver *s, double pe, int use_delta0, double delta0,
                             balloon_solution *sol);

/* Every balloon found with eyelet tension pe and l0 ≤ l0_max, sorted by l0:
 * up to max of them into list, their number into *count. */
int balloon_solve_pe(balloon_solver *s, double pe, balloon_solution *list, int max, int *count);

/* Shoot, then balloon_residual_rows (for tests and continuation). */
int balloon_residual(balloon_solver *s, const balloon_shot *shot, double R[3], double J[3][4]);

#ifdef __cplusplus
}
#endif

#endif
