/* stability_internal.h — the linearised motion's coefficients at one state
 * of a steady balloon, shared by the collocation (stability.c) and the
 * shooting method (stability_shoot.c); internal to src/.
 *
 * In first-order form, with u the displacement and q = δT the change of
 * the tension vector, a mode u e^{σt} obeys (docs/model.md, "Linear
 * stability")
 *   (u, q)' = J (u, q) + (0, σ² u + σ (G + C1) u),
 * J the Jacobian of the steady right-hand side (r, T)' = f (rhs.c) with
 * l0 and Λ held:
 *   u' = Jrt q        (the compliance ∂r'/∂T = (λ/p)(I − t tᵀ) + ∂λ/∂p t tᵀ),
 *   q' = Jtr u + Jtt q  (−(u_x, u_y, 0) and the drag's change with r and r'),
 * G u = 2 e_z × u (Coriolis) and C1 = ∂(drag)/∂w the drag's change with the
 * string's velocity w = r_t + e_z × r:
 *   C1 u = c (|n| δn + (n·δn) n/|n|),  δn = λ² u − (r'·u) r',
 * which tends to 0 with |n| (|n| n is once, not twice, differentiable at
 * n = 0: at the fixed eyelet and along an on-axis string its linearisation
 * is 0). */
#ifndef BALLOON_STABILITY_INTERNAL_H
#define BALLOON_STABILITY_INTERNAL_H

#include <complex.h>

#include "balloon/model.h"
#include "balloon/solve.h"
#include "balloon/stability.h"
#include "rhs.h"

typedef struct {
  balloon_model model;      /* the solver's, in the 6-state layout */
  balloon_rhs rhs;          /* reads model: never copy a lin_ctx */
  double pe;                /* the balloon's eyelet tension */
} lin_ctx;

void lin_ctx_init(lin_ctx *c, const balloon_model *m, double pe);

/* The local quantities of the 6-state y = (r, T) (and, if ydot is not
 * NULL, the steady right-hand side): BALLOON_OK or a status.  With
 * softening and Λ = λ_e the fixed eyelet sits at the law's kink: there,
 * and wherever p is within round-off (1e-12) of p_e, the compliance ∂λ/∂p is the
 * softened side's limit 0 (the side the string unloads on; the two sides
 * differ at the one point s = 0 only, which the continuous problem does
 * not see, while an integrator flipping between them stalls). */
int lin_local(lin_ctx *c, const double *y, balloon_local *loc, double *ydot);

/* out = J (u, q) for the 6-vector uq (real). */
void lin_apply(const lin_ctx *c, const balloon_local *loc, const double *y, const double *uq, double *out);

/* out = C1 u (real). */
void lin_drag_velocity(const lin_ctx *c, const balloon_local *loc, const double *u, double *out);

/* The coefficients at one point, 3 × 3 column-major. */
typedef struct {
  double t[3];              /* unit tangent */
  double g, dlam;           /* p/λ and ∂λ/∂p (0 where the law's slope is infinite) */
  double Jtr[9], Jtt[9], C1[9];
} lin_point;

int lin_point_at(lin_ctx *c, const double *r, const double *T, lin_point *pt);

/* ---- the collocation (stability_grid.c) ------------------------------------ */

/* The steady balloon at the points of a staggered Chebyshev collocation
 * on [0, l0], split into subdomains where the string passes the axis
 * (with drag: a minimum of ρ below 0.25; there |n| → 0 and the drag's
 * linearisation, ∝ |n|, has a kink or a sharp bend, which one polynomial
 * resolves only slowly, and Chebyshev points crowd at a subdomain's ends):
 * in each, its Lobatto points (shared with the neighbours at the ends) and
 * its Gauss points.  Where the stretch crosses a fixed Λ (softening) the
 * law's kink makes the compliance jump: it is split there too. */
typedef struct {
  int D;                    /* subdomains */
  int *N;                   /* D: each one's intervals */
  int *first_l, *first_g;   /* D: its first Lobatto and Gauss point (global index) */
  double *a, *b;            /* D: its ends */
  int nl, ng;               /* Lobatto and Gauss points in all */
  double *s_l, *s_g;
  lin_point *lob, *gau;
  double l0;
} grid;

/* With drag, a minimum of ρ below GRID_NEAR_AXIS ends a subdomain. */
#define GRID_NEAR_AXIS 0.25
/* A piece between two such ends of more than GRID_SPLIT_ABOVE intervals
 * is cut further: at the minima of ρ below GRID_SOFT_AXIS (with drag;
 * each part at least GRID_SOFT_MIN_POINTS), and each part into equal
 * subdomains of at most GRID_SUBDOMAIN_POINTS.  The operator's blocks
 * stay small (its LU costs Σ N_k³, not N³); up to 64 intervals a smooth
 * string keeps one polynomial's faster convergence (docs/stability.md,
 * "Subdomains"). */
#define GRID_SPLIT_ABOVE 64
#define GRID_SOFT_AXIS 1.0
#define GRID_SOFT_MIN_POINTS 16
#define GRID_SUBDOMAIN_POINTS 36

/* Where the string is cut into subdomains (before the equal cuts), and
 * the steady balloon at every s: found by one shot whose steps are kept
 * (shoot_dense.h), the same at every resolution. */
enum { GRID_MAX_CUTS = 64 };
typedef struct shot_dense shot_dense;
typedef struct {
  int found;                /* 0: not yet (zero the struct before grid_find_cuts) */
  shot_dense *dense;        /* the shot's steps (grid_cuts_free) */
  int drag;
  int n;                    /* ends of subdomains at every resolution: near-axis passes, kinks */
  double s[GRID_MAX_CUTS];
  int soft_n;               /* with drag, the minima of ρ below GRID_SOFT_AXIS (and not below
                               GRID_NEAR_AXIS): ends of subdomains in a piece cut anyway */
  double soft_s[GRID_MAX_CUTS];
} grid_cuts;

/* cuts, unless found already; the cuts are then read only (by any thread) */
int grid_find_cuts(balloon_solver *sv, const balloon_shot *shot, grid_cuts *cuts);
void grid_cuts_free(grid_cuts *cuts);

/* About N intervals in all (each subdomain at least 8), on cuts found */
int grid_fill(balloon_solver *sv, const balloon_shot *shot, int N, const grid_cuts *cuts, grid *g);
void grid_free(grid *g);

/* The discrete problem σ² φ + σ Gp φ − K φ = 0 on the unknowns: φ at the
 * Lobatto points inside the subdomains (the ends are fixed, the
 * interfaces' φ follows from the continuity of q = δT there, φ_i = R φ).
 * K = K_bb + K_bi R is the operator condensed on the unknowns; Kf is the
 * whole one, the unknowns first (subdomain by subdomain: K_bb is block
 * diagonal), the interfaces after (K_ii block tridiagonal; interface j
 * couples subdomains j and j + 1). */
typedef struct {
  int m;                    /* 3 × the unknown points */
  int *node;                /* m/3: each unknown point's Lobatto index */
  double *Gp;               /* the 3 × 3 blocks of G + C1, one per unknown point */
  int mi;                   /* 3 × the interfaces */
  int *inode;               /* mi/3: their Lobatto indices */
  double *R;                /* mi × m */
  int D;                    /* subdomains */
  int *first;               /* D + 1: each subdomain's first unknown row (3 × its first point) */
  double *Kf;               /* (m + mi) × (m + mi) */
  double *K;                /* m × m, NULL until discrete_condense */
} discrete;

int discretise(const grid *g, discrete *d);
/* d->K, the condensed operator (for dgeev; the shift-invert works on Kf's blocks) */
int discrete_condense(discrete *d);
void discrete_free(discrete *d);

/* φ at every Lobatto point (0 at the two ends) from the unknowns' φ_b */
void discrete_expand(const discrete *d, const grid *g, const double complex *phi_b, double complex *phi);

/* ---- the second method (stability_shoot.c) ---------------------------------- */

/* balloon_spectrum_shoot (which takes tol 1e-13), converged when the
 * secant's next step is below tol (1 + |σ|); its first step Newton's with
 * *slope ≈ f'(σ) if slope is not NULL and *slope finite and nonzero (a
 * neighbouring point's: one shot fewer), and the last secant slope
 * returned in *slope */
int spectrum_shoot(balloon_solver *s, const balloon_shot *shot, double *re, double *im, double *step,
                   double complex *slope, double tol);

/* ---- eigenvalues (stability_eigen.c) --------------------------------------- */

/* Eigenvalues and (if asked) each one's φ on the unknowns, complex. */
typedef struct {
  int count;
  double *wr, *wi;          /* count */
  double *err;              /* count: the method's own error estimate (0 for dgeev) */
  double complex *U;        /* m × count, or NULL */
} eigs;

void eigs_free(eigs *e);

/* every eigenvalue, by dgeev on the companion matrix (condenses d) */
int all_eigen(discrete *d, int vectors, eigs *e);

/* Arnoldi's residual tolerance for eigenvalues reported (relative, 1 + |σ|) */
#define ARNOLDI_TOL 1e-11

/* the want nearest σ = 0 (and the last one's conjugate), by shift-invert
 * Arnoldi, converged to Ritz residuals below tol (1 + |σ|): ARNOLDI_TOL,
 * or looser for a resolution that only checks another */
int leading_eigen(const discrete *d, int want, int vectors, double tol, eigs *e);

/* ---- the spectrum (stability.c) ------------------------------------------------ */

/* balloon_spectrum, the eigenvalues it reports converged by Arnoldi to
 * ritz_tol (balloon_spectrum's: ARNOLDI_TOL), a resolution that only
 * checks them to the looser of ritz_tol and a thousandth of opts->tol */
int spectrum_compute(balloon_solver *s, const balloon_shot *shot, const balloon_stability_opts *opts, double ritz_tol,
                     balloon_mode *modes, int max, balloon_spectrum_info *info);

#endif
