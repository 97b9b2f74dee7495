/* curve_stability.c — stability along a traced balloon curve: each row's
 * leading spectrum, and each change in the number of growing modes
 * located between two rows (curve_stability.h). */
#include "balloon/curve_stability.h"

#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "mode_tracks.h"
#include "solver_twin.h"
#include "stability_internal.h"

const char *balloon_change_kind_name(balloon_change_kind kind)
{
  switch (kind) {
  case BALLOON_CHANGE_REAL: return "real";
  case BALLOON_CHANGE_HOPF: return "hopf";
  case BALLOON_CHANGE_KREIN: return "krein";
  }
  return "?";
}

/* The refined eigenvalue's secant stops at steps below TRACK_TOL (1 + |σ|):
 * ψ is then good to far better than the location needs (sigma_tol 1e-9
 * in the chord parameter times ψ's slope, 1e-2 to 1 here). */
#define TRACK_TOL 1e-11
/* The secant's first point is refined to START_TOL only: its secant step
 * from the collocation's eigenvalue (within about 1e-7 of the true one,
 * the step's own start 1e-6 off it) is then within about 1e-12, and only
 * the next point's τ hangs on it; the change's own point is refined to
 * TRACK_TOL */
#define START_TOL 1e-5
/* The collocation's eigenvalue in ψ with drag (a single resolution, its
 * own error about 1e-7 of |σ|) needs Arnoldi's residuals no tighter */
#define PSI_RITZ_TOL 1e-9

/* A row's eigenvalues (to o->tol, their errors from a second resolution)
 * need Arnoldi's residuals to a thousandth of it, no tighter */
static double row_ritz_tol(const balloon_stability_opts *o) { return fmax(ARNOLDI_TOL, 1e-3 * o->tol); }

/* The collocation stage's evaluations kept (for the crossing eigenvalue's
 * slope along the chord at its final bracket) */
enum { SEEN = 8 };

struct balloon_stability_watch {
  balloon_curve *curve;
  balloon_stability_opts o;
  int modes;
  spectrum cur, last;       /* this row's and the last row's */
  int have_last_row;
  spectrum last2;           /* the row before the last (its tracks), and where it lies */
  double *last2_u;
  int have_last2;
  long tangencies, tangencies_unresolved;   /* steps split for a track's vertex near the axis; left so */
  int next_id;              /* the next new mode track's number (from 1) */
  balloon_mode *scratch;    /* the test function's spectra */
  /* the test function's target: the collision point i omega (or 0) */
  balloon_change_kind kind;
  double omega;
  double last_re, last_im;  /* ψ's eigenvalue at its last evaluation */
  int have_last;            /* (in this change's location) */
  enum { PSI_COLLOCATION, PSI_TRACK, PSI_REFINE } psi_mode;   /* with drag (psi_drag) */
  int points;               /* with drag: ψ's collocation resolution */
  int failed;               /* a spectrum inside the locator failed */
  long noise;               /* count changes taken for noise */
  int track;                /* split steps that could hide two changes (with drag) [1] */
  cont_point last_pt;       /* a count change left for the next row to decide: the row before it */
  spectrum pending_A;       /* and that row's spectrum */
  int have_last_pt, pending;
  int psi_points;           /* drag-free ψ's last evaluation: the resolution it answered at */
  long splits, failed_splits;   /* steps split so, and splits without a spectrum */
  int row_points;           /* the rows' starting resolution: the last row's (0: o.points) */
  double complex slope;     /* det M's slope at ψ's last refined eigenvalue (0: none) */
  const cont_chord *stage;  /* the collocation stage's chord (its evaluations are kept), or NULL */
  struct { double tau; double complex sigma; } seen[SEEN];
  int nseen;
  /* the spectrum at a change, computed on another thread (on the curve
   * solver's twin) while the secant refines the change */
  spectrum ahead;
  pthread_t ahead_thread;
  int ahead_state;          /* 0 none, 1 running, 2 done (ahead_rc) */
  int ahead_rc;
  balloon_solver *ahead_solver;
  balloon_shot ahead_shot;
  balloon_stability_opts ahead_o;
};

balloon_stability_watch *balloon_stability_watch_create(balloon_curve *c, const balloon_stability_opts *o, int modes,
                                                        int *status, const char **why)
{
  int st = !c || modes < 2 || modes > 400 ? BALLOON_EINVAL : BALLOON_OK;
  if (status) *status = st;
  if (why) *why = !c ? "c: no curve" : st ? "modes: out of 2..400" : NULL;
  if (st) return NULL;
  balloon_stability_watch *w = calloc(1, sizeof *w);
  if (status && !w) *status = BALLOON_ENOMEM;
  if (why && !w) *why = "out of memory";
  if (!w) return NULL;
  w->curve = c;
  w->o = o ? *o : balloon_stability_defaults();
  w->o.shapes = 0;
  w->modes = modes;
  w->track = 1;
  w->cur.md = calloc((size_t)modes, sizeof *w->cur.md);
  w->last.md = calloc((size_t)modes, sizeof *w->last.md);
  w->scratch = calloc((size_t)modes, sizeof *w->scratch);
  w->ahead.md = calloc((size_t)modes, sizeof *w->ahead.md);
  w->cur.id = calloc((size_t)modes, sizeof *w->cur.id);
  w->last.id = calloc((size_t)modes, sizeof *w->last.id);
  w->last2.md = calloc((size_t)modes, sizeof *w->last2.md);
  w->last2.id = calloc((size_t)modes, sizeof *w->last2.id);
  w->last2_u = calloc((size_t)balloon_curve_problem(c)->n, sizeof *w->last2_u);
  w->next_id = 1;
  if (!w->cur.md || !w->last.md || !w->scratch || !w->ahead.md || !w->cur.id || !w->last.id || !w->last2.md ||
      !w->last2.id || !w->last2_u) {
    balloon_stability_watch_free(w);
    if (status) *status = BALLOON_ENOMEM;
    if (why) *why = "out of memory";
    return NULL;
  }
  return w;
}

void balloon_stability_watch_free(balloon_stability_watch *w)
{
  if (!w) return;
  if (w->have_last_pt) cont_point_free(&w->last_pt);
  free(w->pending_A.md);
  free(w->cur.md);
  free(w->last.md);
  free(w->cur.id);
  free(w->last.id);
  free(w->last2.md);
  free(w->last2.id);
  free(w->last2_u);
  free(w->scratch);
  free(w->ahead.md);
  free(w);
}

long balloon_stability_watch_noise(const balloon_stability_watch *w) { return w->noise; }
long balloon_stability_watch_splits(const balloon_stability_watch *w) { return w->splits; }
long balloon_stability_watch_tangencies(const balloon_stability_watch *w, long *unresolved)
{
  if (unresolved) *unresolved = w->tangencies_unresolved;
  return w->tangencies;
}
void balloon_stability_watch_set_tracking(balloon_stability_watch *w, int on) { w->track = on != 0; }

int balloon_stability_change_init(balloon_stability_change *ch, balloon_curve *c)
{
  memset(ch, 0, sizeof *ch);
  return cont_located_init(&ch->loc, balloon_curve_problem(c));
}

void balloon_stability_change_free(balloon_stability_change *ch) { cont_located_free(&ch->loc); }

/* the spectrum of the curve's balloon at u, with options o (a single
 * resolution converged by Arnoldi to ritz_tol), into md and *in */
static int spectrum_at(balloon_stability_watch *w, const double *u, const balloon_stability_opts *o, double ritz_tol,
                       balloon_mode *md, balloon_spectrum_info *in, balloon_shot *shot)
{
  balloon_curve_shot_at(w->curve, u, shot);
  return spectrum_compute(balloon_curve_solver(w->curve), shot, o, ritz_tol, md, w->modes, in);
}

/* the leading mode: the growing one that grows fastest, else the one of
 * largest Re σ (beyond the errors; the lowest |σ| among equals) */
static int leading(const balloon_mode *md, const balloon_spectrum_info *in)
{
  if (in->leading >= 0) return in->leading;
  int best = 0;
  for (int k = 1; k < in->count; k++)
    if (md[k].re > md[best].re + fmax(1e-12, fmax(md[k].error, md[best].error))) best = k;
  return best;
}

/* the collocation stage's eigenvalue at pt (w->last_re, last_im) kept */
static void seen_keep(balloon_stability_watch *w, const cont_point *pt)
{
  if (!w->stage) return;
  const int k = w->nseen++ % SEEN;
  w->seen[k].tau = cont_chord_param(w->stage, pt);
  w->seen[k].sigma = w->last_re + I * w->last_im;
}

/* the collocation stage's eigenvalue kept at chord parameter tau: 1, or 0 */
static int seen_at(const balloon_stability_watch *w, double tau, double complex *sigma)
{
  for (int k = 0; k < w->nseen && k < SEEN; k++)
    if (w->seen[k].tau == tau) {
      *sigma = w->seen[k].sigma;
      return 1;
    }
  return 0;
}

/* With drag, ψ = Re σ of the crossing eigenvalue, taken in one of three
 * ways (the watch's psi_mode):
 *   PSI_COLLOCATION  the collocation's eigenvalue nearest the crossing i ω,
 *                    at a single resolution (the rows');
 *   PSI_TRACK        refined by shooting on det M(σ) (to TRACK_TOL, whatever
 *                    the collocation's resolution) from ψ's last eigenvalue,
 *                    no collocation: for points close together;
 *   PSI_REFINE       the collocation's, refined by shooting (from ψ's last
 *                    eigenvalue when the collocation's is near it). */
/* ψ's eigenvalue at the balloon of shot refined by shooting on det M(σ)
 * from (re, im), its secant's steps to tol (with det M's slope at ψ's last
 * refined eigenvalue): kept, in last_re and last_im, when it lies near ψ's
 * last eigenvalue (the same mode); 1, or 0 */
static int refine(balloon_stability_watch *w, const balloon_shot *shot, double re, double im, double tol)
{
  const double complex last = w->last_re + I * w->last_im;
  if (spectrum_shoot(balloon_curve_solver(w->curve), shot, &re, &im, NULL, &w->slope, tol) != BALLOON_OK ||
      !(cabs(re + I * im - last) < 0.1 * (1.0 + w->omega)))
    return 0;
  w->last_re = re;
  w->last_im = fabs(im);
  if (im < 0.0) w->slope = 0.0;   /* (det M's slope at the conjugate) */
  return 1;
}

/* the refined ψ at pt from start, to tol (PSI_TRACK's, from a start of
 * the caller's); NAN when it fails */
static double refined_at(balloon_stability_watch *w, const cont_point *pt, double complex start, double tol)
{
  balloon_shot shot;
  balloon_curve_shot_at(w->curve, pt->u, &shot);
  if (!refine(w, &shot, creal(start), cimag(start), tol)) {
    w->failed = 1;
    return NAN;
  }
  return w->last_re;
}

static double psi_drag(balloon_stability_watch *w, const cont_point *pt)
{
  if (w->psi_mode == PSI_TRACK)
    return w->have_last ? refined_at(w, pt, w->last_re + I * w->last_im, TRACK_TOL) : NAN;
  balloon_mode *md = w->scratch;
  balloon_spectrum_info in;
  balloon_shot shot;
  balloon_stability_opts o = w->o;
  o.resolutions = 1;
  o.tol = 0.0;
  o.points = w->points;
  if (spectrum_at(w, pt->u, &o, PSI_RITZ_TOL, md, &in, &shot) != BALLOON_OK) {
    w->failed = 1;
    return NAN;
  }
  const int best = nearest_upper(md, in.count, I * w->omega);
  if (best < 0) return NAN;
  const double complex z = sigma_of(&md[best]);
  /* PSI_REFINE: from the last refined eigenvalue when the collocation's is near it */
  double re = w->last_re, im = w->last_im;
  if (w->psi_mode == PSI_COLLOCATION || !w->have_last ||
      !(cabs(w->last_re + I * w->last_im - z) < 0.02 * (1.0 + w->omega))) {
    re = md[best].re;
    im = md[best].im;
    w->slope = 0.0;   /* (not the last eigenvalue's) */
  }
  w->last_re = md[best].re;
  w->last_im = fabs(md[best].im);
  w->have_last = 1;
  if (w->psi_mode == PSI_COLLOCATION) {
    seen_keep(w, pt);
    return md[best].re;
  }
  refine(w, &shot, re, im, TRACK_TOL);   /* (failing that, the collocation's stands) */
  return w->last_re;
}

/* ψ at a point of the curve (see curve_stability.h): with drag psi_drag;
 * without drag the collocation converges fast, and the two colliding
 * eigenvalues are its */
/* drag-free ψ with the spectrum's options o; the resolution it answered at into *points */
static double psi_collision(balloon_stability_watch *w, const cont_point *pt, const balloon_stability_opts *o)
{
  balloon_mode *md = w->scratch;
  balloon_spectrum_info in;
  balloon_shot shot;
  if (spectrum_at(w, pt->u, o, ARNOLDI_TOL, md, &in, &shot) != BALLOON_OK) {
    w->failed = 1;
    return NAN;
  }
  w->psi_points = in.points;
  /* drag-free: the two nearest the collision (in the upper half plane
   * for a Krein collision) */
  double complex mean = 0.0;
  const double psi = collision_psi(md, in.count, I * w->omega, w->kind == BALLOON_CHANGE_KREIN, &mean);
  w->last_re = creal(mean);
  w->last_im = cimag(mean);
  return psi;
}

static double psi(const cont_point *pt, void *ctx)
{
  balloon_stability_watch *w = ctx;
  if (balloon_curve_model(w->curve)->dn != 0.0) return psi_drag(w, pt);
  return psi_collision(w, pt, &w->o);
}

/* Drag-free, a change located on the collocation's ψ (psi0 at the zero,
 * at the resolution `points` that resolved its modes): the
 * discretisation's share of its error, in l0.  ψ at the zero from 1.5
 * times that resolution, moved to zero along
 * ψ's slope between the rows a and b (ψ = pa, pb there), twice: the
 * difference of two resolutions underestimates the coarser's error
 * (measured on the Λ = 1.3 family's Krein change: 1.5–2 times,
 * docs/stability.md); at most the rows' bracket. */
static double discretisation_share(balloon_stability_watch *w, const cont_located *loc, double psi0, int points,
                                   const cont_point *a, const cont_point *b, double pa, double pb)
{
  const balloon_curve_layout at = balloon_curve_layout_of(w->curve);
  balloon_stability_opts fine = w->o;
  fine.points = points + points / 2;
  fine.tol = 0.0;
  if (isnan(psi0) || fine.points > BALLOON_MAX_POINTS) return 0.0;
  const double psi_fine = psi_collision(w, &loc->at, &fine);
  w->failed = 0;
  const double dpsi = fabs(pb - pa), dl0 = fabs(b->u[at.l0] - a->u[at.l0]);
  if (!(dpsi > 0.0) || isnan(psi_fine)) return 0.0;
  const double rows = fmax(fabs(a->u[at.l0] - loc->at.u[at.l0]), fabs(b->u[at.l0] - loc->at.u[at.l0]));
  return fmin(2.0 * fabs(psi_fine - psi0) * dl0 / dpsi, rows);
}

/* the modes a change moves on each side of the axis: with drag one (a
 * real eigenvalue, a Hopf pair's member in each half plane), without two
 * (the spectrum is symmetric under σ → −σ) */
static int change_members(const balloon_stability_watch *w) { return balloon_curve_model(w->curve)->dn != 0.0 ? 1 : 2; }

/* growing modes of sp other than the changes' (z: their eigenvalues at
 * the changes; members: of_changes') */
static int others_growing(const spectrum *sp, const double complex *z, int nz, int members)
{
  int n = 0;
  for (int k = 0; k < sp->in.count; k++) n += sp->md[k].growing && !tracks_of_changes(sp, k, z, nz, members);
  return n;
}

/* the change between spectra A and B (its kind and the test function's
 * target), the modes nearest the excluded eigenvalues (changes located
 * already at the bracket's ends, and their conjugates) left out */
static void classify_change(balloon_stability_watch *w, const spectrum *A, const spectrum *B,
                            const double complex *excluded, int nexcluded, balloon_stability_change *ch)
{
  /* which side is unstable: the rows' counts; for a change beside ones
   * located already (excluded), the growing modes other than theirs, which
   * is this change's own direction where theirs move the counts too */
  int after = B->in.unstable > A->in.unstable;
  if (nexcluded > 0) {
    const int members = change_members(w);
    const int oa = others_growing(A, excluded, nexcluded, members), ob = others_growing(B, excluded, nexcluded, members);
    if (oa != ob) after = ob > oa;
  }
  const spectrum *U = after ? B : A, *S = after ? A : B;
  /* the mode that crossed: a growing one on the unstable side whose
   * nearest mode on the other side does not grow (the one nearest the
   * axis among them); failing that, the growing one nearest the axis */
  int k = -1, k_any = -1;
  for (int j = 0; j < U->in.count; j++) {
    const balloon_mode *m = &U->md[j];
    if (!m->growing) continue;
    if (tracks_of_changes(U, j, excluded, nexcluded, change_members(w))) continue;
    if (k_any < 0 || m->re < U->md[k_any].re) k_any = j;
    int near = -1;
    for (int q = 0; q < S->in.count; q++)
      if (near < 0 || cabs(sigma_of(m) - sigma_of(&S->md[q])) < cabs(sigma_of(m) - sigma_of(&S->md[near])))
        near = q;
    if (near >= 0 && !S->md[near].growing && (k < 0 || m->re < U->md[k].re)) k = j;
  }
  if (k < 0) k = k_any;
  const double re = k >= 0 ? U->md[k].re : 0.0, im = k >= 0 ? fabs(U->md[k].im) : 0.0;
  const int drag = balloon_curve_model(w->curve)->dn != 0.0;
  ch->kind = im <= 1e-6 * (1.0 + fabs(re)) ? BALLOON_CHANGE_REAL : drag ? BALLOON_CHANGE_HOPF : BALLOON_CHANGE_KREIN;
  ch->unstable_before = A->in.unstable;
  ch->unstable_after = B->in.unstable;
  ch->direction = after ? 1 : -1;
  w->kind = ch->kind;
  w->omega = ch->kind == BALLOON_CHANGE_REAL ? 0.0 : im;
}

static int spectrum_keep(spectrum *sp, int modes)
{
  sp->md = malloc(sizeof *sp->md * (size_t)modes);
  return sp->md ? BALLOON_OK : BALLOON_ENOMEM;
}

/* the row spectrum at u into *sp */
static int spectrum_into(balloon_stability_watch *w, const double *u, spectrum *sp)
{
  balloon_shot shot;
  return spectrum_at(w, u, &w->o, row_ritz_tol(&w->o), sp->md, &sp->in, &shot);
}

static void *ahead_job(void *arg)
{
  balloon_stability_watch *w = arg;
  w->ahead_rc = spectrum_compute(w->ahead_solver, &w->ahead_shot, &w->ahead_o, row_ritz_tol(&w->ahead_o), w->ahead.md,
                                 w->modes, &w->ahead.in);
  return NULL;
}

/* the row spectrum at u into w->ahead, on another thread when one can be
 * had (the twin then holds u's model: the curve's solver is free to move) */
static void ahead_start(balloon_stability_watch *w, const double *u)
{
  balloon_curve_shot_at(w->curve, u, &w->ahead_shot);
  w->ahead_o = w->o;
  w->ahead_o.threads = 1;
  w->ahead_solver = balloon_solver_twin(balloon_curve_solver(w->curve));
  if (w->ahead_solver && pthread_create(&w->ahead_thread, NULL, ahead_job, w) == 0) w->ahead_state = 1;
}

/* BALLOON_OK when w->ahead holds the spectrum started */
static int ahead_join(balloon_stability_watch *w)
{
  if (w->ahead_state == 1) {
    pthread_join(w->ahead_thread, NULL);
    w->ahead_state = 2;
  }
  return w->ahead_state == 2 ? w->ahead_rc : BALLOON_ENOTFOUND;
}

/* The collocation-only stage's ψ at an end pt of the bracket: from the
 * end's own spectrum sp when that is at the stage's resolution (its first
 * resolution is then the very spectrum ψ would compute), else computed */
static double psi_end(balloon_stability_watch *w, const cont_point *pt, const spectrum *sp)
{
  const int best = sp->in.points == w->points ? nearest_upper(sp->md, sp->in.count, I * w->omega) : -1;
  if (best < 0) return psi(pt, w);
  w->last_re = sp->md[best].re;
  w->last_im = fabs(sp->md[best].im);
  w->have_last = 1;
  seen_keep(w, pt);
  return w->last_re;
}

/* A side of ψ's zero: its nearest point so far (chord parameter t, ψ = f,
 * the refined eigenvalue sigma there) */
typedef struct {
  cont_point *pt;
  double t, f;              /* f NAN: none yet */
  double complex sigma;
} side;

/* pt kept as the nearest point on its side of the zero (n: ψ < 0, p: ψ > 0) when it is */
static void bracket_keep(const cont_point *pt, double t, double f, double complex sigma, side *n, side *p)
{
  side *sd = f < 0.0 ? n : f > 0.0 ? p : NULL;
  if (!sd || !(isnan(sd->f) || fabs(f) < fabs(sd->f))) return;
  cont_point_copy(sd->pt, pt);
  sd->t = t;
  sd->f = f;
  sd->sigma = sigma;
}

/* the change at at (its bracket lo, hi; the crossing eigenvalue sigma
 * there), the evaluations more than the collocation stage's */
static void located(balloon_stability_change *ch, const cont_point *at, const cont_point *lo, const cont_point *hi,
                    double complex sigma, int evaluations)
{
  ch->re = creal(sigma);
  ch->im = cimag(sigma);
  cont_point_copy(&ch->loc.at, at);
  cont_point_copy(&ch->loc.lo, lo);
  cont_point_copy(&ch->loc.hi, hi);
  ch->loc.evaluations += evaluations;
}

/* The collocation-only stage stops at COLLOCATION_TOL in the chord
 * parameter: its zero is the collocation's, within about 1e-6 of the true
 * one, so a finer one would be computed only to be moved by the secant. */
#define COLLOCATION_TOL 1e-6

/* With drag, in two stages: Brent on ψ from the collocation alone (at the
 * rows' resolution, its eigenvalue within about 1e-6 of the true one), to
 * COLLOCATION_TOL (cont_locate_near: no last step to bracket it), then the
 * secant method on ψ with its eigenvalue refined by shooting, from that
 * zero with the collocation's slope there (a step or two: the two ψ differ
 * by a smooth function of the size of the collocation's error).  1 when
 * located (ch->loc.at the zero; lo and hi the same point, the zero within
 * the secant's next step, below sigma_tol, of it, or where ψ is at its
 * noise the bracket's ends; re and im the refined eigenvalue there); 0 to
 * fall back to Brent on the refined ψ throughout. */
static int locate_drag(balloon_stability_watch *w, cont_tracer *tr, const cont_point *a, const spectrum *A,
                       const cont_point *b, const spectrum *B, double sigma_tol, balloon_stability_change *ch)
{
  const cont_problem *p = cont_tracer_problem(tr);
  cont_chord c = {0};
  cont_point P0 = {0}, P1 = {0}, Pn = {0}, Pp = {0};   /* the secant's last two; its best bracket's ends */
  cont_located in_bracket = {0};
  int ok = 0, evaluations = 0;
  const double omega = w->omega;
  if (cont_chord_init(&c, tr, a, b) != CONT_OK || cont_point_init(&P0, p) || cont_point_init(&P1, p) ||
      cont_point_init(&Pn, p) || cont_point_init(&Pp, p) || cont_located_init(&in_bracket, p))
    goto done;
  w->psi_mode = PSI_COLLOCATION;
  w->failed = 0;
  w->have_last = 0;
  w->slope = 0.0;
  w->stage = &c;
  w->nseen = 0;
  const double pa = psi_end(w, a, A), pb = psi_end(w, b, B);
  if (w->failed || !(pa * pb < 0.0)) goto done;
  if (cont_locate_near(tr, a, b, pa, pb, psi, w, fmax(sigma_tol, COLLOCATION_TOL), &ch->loc) != CONT_OK || w->failed)
    goto done;
  w->stage = NULL;
  /* the spectrum at the zero for the other modes (changes_between), beside
   * the secant: the zero moves by about 1e-6, the crossing mode is left
   * out there */
  ahead_start(w, ch->loc.at.u);
  /* the secant on the refined ψ, its first step with the collocation's
   * slope across the stage's final bracket; each point's eigenvalue
   * started from the last one's along dσ/dτ (the collocation's at first,
   * then the refined ones'), in one shot when that start is within
   * TRACK_TOL */
  cont_point_copy(&P0, &ch->loc.at);
  double t0 = cont_chord_param(&c, &P0);
  const double t_hi = cont_chord_param(&c, &ch->loc.hi);
  const double slope = (ch->loc.psi_hi - ch->loc.psi_lo) / (t_hi - t0);
  double complex s_at, s_hi, dsigma = isfinite(slope) ? slope : 0.0;
  if (seen_at(w, t0, &s_at) && seen_at(w, t_hi, &s_hi)) {
    w->last_re = creal(s_at);   /* the start: the collocation's at the zero */
    w->last_im = cimag(s_at);
    dsigma = (s_hi - s_at) / (t_hi - t0);
  }
  w->psi_mode = PSI_TRACK;
  w->omega = w->last_im;   /* the crossing eigenvalue's frequency there */
  double f0 = refined_at(w, &P0, w->last_re + I * w->last_im, START_TOL);
  double complex sigma0 = w->last_re + I * w->last_im;
  double t1 = t0 - f0 / (isfinite(slope) && slope != 0.0 ? slope : pb - pa);
  /* the nearest points on either side of the zero among the secant's; its
   * first step's slope (far above ψ's noise) */
  side neg = {&Pn, NAN, NAN, 0.0}, pos = {&Pp, NAN, NAN, 0.0};
  double first_slope = NAN, noise = 0.0;
  if (isfinite(f0)) bracket_keep(&P0, t0, f0, sigma0, &neg, &pos);
  /* converged when the next step would be below sigma_tol (superlinear:
   * t1 is then within about that step of the zero) */
  for (int it = 0; it < 8 && isfinite(f0) && !w->failed; it++) {
    if (!(t1 >= 0.0 && t1 <= 1.0) || cont_chord_point(&c, t1, &P1) != CONT_OK) break;
    evaluations++;
    const double f1 = refined_at(w, &P1, sigma0 + dsigma * (t1 - t0), TRACK_TOL);
    if (!isfinite(f1) || w->failed || f1 == f0) break;
    const double complex sigma1 = w->last_re + I * w->last_im;
    bracket_keep(&P1, t1, f1, sigma1, &neg, &pos);
    const double t2 = t1 - f1 * (t1 - t0) / (f1 - f0);
    if (it == 0) first_slope = (f1 - f0) / (t1 - t0);
    if (fabs(t2 - t1) <= sigma_tol || f1 == 0.0) {
      ok = 1;
      break;
    }
    /* no longer converging, the zero bracketed, |ψ| within ten times the
     * curve's tolerance: ψ at its noise, about |f1| */
    if (fabs(f1) >= 0.5 * fabs(f0) && !isnan(neg.f) && !isnan(pos.f) &&
        fabs(f1) <= 10.0 * balloon_solver_rtol(balloon_curve_solver(w->curve)) * (1.0 + cabs(sigma1))) {
      noise = fabs(f1);
      break;
    }
    dsigma = (sigma1 - sigma0) / (t1 - t0);
    t0 = t1;
    f0 = f1;
    sigma0 = sigma1;
    cont_point_swap(&P0, &P1);
    t1 = t2;
  }
  if (ok) {
    /* the zero within the next step, below sigma_tol, of P1: no bracket
     * (the last two points are a step apart, far more than the error) */
    located(ch, &P1, &P1, &P1, w->last_re + I * w->last_im, evaluations);
  } else if (!isnan(neg.f) && !isnan(pos.f) && !w->failed && pos.t != neg.t) {
    /* ψ at the level of its noise (the curve's points, so the balloons and
     * their eigenvalues, are as accurate as its tolerance: at 1e-8 ψ can
     * wander by a few 1e-9, and where it crosses slowly that is 1e-7 in τ):
     * the zero is known to the noise's width in τ, 2 |noise| / slope.  A
     * bracket as narrow is the location (its end of smaller |ψ| the point);
     * a wider one, Brent on the refined ψ inside it to that width */
    const double width = fabs(pos.t - neg.t);
    const double known = fmax(sigma_tol, isfinite(first_slope) ? 2.0 * noise / fabs(first_slope) : 0.0);
    const side *best = fabs(neg.f) <= fabs(pos.f) ? &neg : &pos;
    if (width <= known) {
      ok = 1;
      located(ch, best->pt, &Pn, &Pp, best->sigma, evaluations);
    } else if (cont_locate_from(tr, &Pn, &Pp, neg.f, pos.f, psi, w, fmin(0.5, known / width), &in_bracket) ==
                   CONT_OK &&
               !w->failed && !isnan(psi(&in_bracket.at, w))) {
      ok = 1;
      located(ch, &in_bracket.at, &in_bracket.lo, &in_bracket.hi, w->last_re + I * w->last_im,
              evaluations + in_bracket.evaluations + 1);
    }
  }
done:
  w->omega = omega;
  w->stage = NULL;
  cont_chord_free(&c);
  cont_point_free(&P0);
  cont_point_free(&P1);
  cont_point_free(&Pn);
  cont_point_free(&Pp);
  cont_located_free(&in_bracket);
  return ok;
}

/* where u lies along the chord from → to: (u − from)·(to − from),
 * unweighted (for ordering points of one step) */
static double along(const cont_point *from, const cont_point *to, const double *u)
{
  double d = 0.0;
  for (int c = 0; c < from->n; c++) d += (u[c] - from->u[c]) * (to->u[c] - from->u[c]);
  return d;
}

enum { MAX_DEPTH = 3 };
/* one tree of changes_between: one change a level, two sides a level down */
enum { TREE_CHANGES = (2 << MAX_DEPTH) - 1 };

/* The changes between a and b (spectra A and B, counts different) into
 * changes[*n..max): one located by ψ's zero; then, on either side of it,
 * those left where the growing modes other than the crossing one differ
 * between the bracket's end and the row (to a depth of MAX_DEPTH). */
static int changes_between(balloon_stability_watch *w, cont_tracer *tr, const cont_point *a, const spectrum *A,
                           const cont_point *b, const spectrum *B, double sigma_tol, balloon_stability_change *changes,
                           int max, int *n, int depth, const double complex *excluded)
{
  if (*n >= max) return BALLOON_OK;
  balloon_stability_change *ch = &changes[*n];
  classify_change(w, A, B, excluded, depth, ch);
  ch->discretisation_l0 = 0.0;
  const int drag = balloon_curve_model(w->curve)->dn != 0.0;
  w->points = A->in.points > B->in.points ? A->in.points : B->in.points;
  w->ahead_state = 0;
  ch->located = drag && locate_drag(w, tr, a, A, b, B, sigma_tol, ch);
  const int ahead = ahead_join(w) == BALLOON_OK && ch->located;
  w->psi_mode = PSI_REFINE;
  w->failed = 0;
  w->have_last = 0;
  w->slope = 0.0;
  const double pa = ch->located ? 0.0 : psi(a, w), pb = ch->located ? 0.0 : psi(b, w);
  if (!ch->located && !w->failed && pa * pb < 0.0 &&
      cont_locate_from(tr, a, b, pa, pb, psi, w, sigma_tol, &ch->loc) == CONT_OK && !w->failed) {
    ch->located = 1;
    /* the eigenvalue at the change: ψ's at the zero */
    const double psi0 = psi(&ch->loc.at, w);
    if (!isnan(psi0)) {
      ch->re = w->last_re;
      ch->im = w->last_im;
    }
    /* (ψ and its resolution at the zero, just taken) */
    if (!drag) ch->discretisation_l0 = discretisation_share(w, &ch->loc, psi0, w->psi_points, a, b, pa, pb);
  }
  if (!ch->located) {
    if (A->in.unresolved || B->in.unresolved) {
      /* no sign change, and a spectrum with modes it does not resolve:
       * the count moved with a mode at its error's edge, not with the balloon */
      w->noise++;
      return BALLOON_OK;
    }
    cont_point_copy(&ch->loc.at, b);   /* bracketed by a and b */
    cont_point_copy(&ch->loc.lo, a);
    cont_point_copy(&ch->loc.hi, b);
    ch->loc.evaluations = 0;
    ch->re = 0.0;
    ch->im = w->omega;
    (*n)++;
    return BALLOON_OK;
  }
  (*n)++;
  /* a zero between rows that do not resolve their modes is not called
   * located: the count it explains is as uncertain as they are (its point
   * is kept, bracketed by them) */
  if (A->in.unresolved || B->in.unresolved) ch->located = 0;
  if (depth >= MAX_DEPTH || *n >= max) return BALLOON_OK;
  /* the rest: at the zero the crossing mode is within the location's
   * accuracy of the axis, so only the other modes are compared, there
   * with each row's */
  const double complex z = ch->re + I * ch->im;
  spectrum X = {0};
  const cont_located *loc = &ch->loc;
  const cont_problem *p = balloon_curve_problem(w->curve);
  cont_point lo = {0}, hi = {0};
  int rc = spectrum_keep(&X, w->modes);
  if (rc == BALLOON_OK && (cont_point_init(&lo, p) || cont_point_init(&hi, p))) rc = BALLOON_ENOMEM;
  if (rc == BALLOON_OK) {
    /* the bracket's end on a's side by the projection on the chord a → b
     * (cont_locate's lo is its best point, on either side) */
    const double dlo = along(a, b, loc->lo.u), dhi = along(a, b, loc->hi.u);
    cont_point_copy(&lo, dlo <= dhi ? &loc->lo : &loc->hi);
    cont_point_copy(&hi, dlo <= dhi ? &loc->hi : &loc->lo);
  }
  if (rc == BALLOON_OK && ahead) {
    memcpy(X.md, w->ahead.md, sizeof *X.md * (size_t)w->modes);
    X.in = w->ahead.in;
  }
  if (rc == BALLOON_OK && (ahead || spectrum_into(w, loc->at.u, &X) == BALLOON_OK)) {
    /* the changes located so far at this bracket's ends, this one last */
    double complex below[MAX_DEPTH + 1];
    for (int e = 0; e < depth; e++) below[e] = excluded[e];
    below[depth] = z;
    const int members = change_members(w);
    const int others = others_growing(&X, below, depth + 1, members);
    if (others != others_growing(A, below, depth + 1, members))
      rc = changes_between(w, tr, a, A, &lo, &X, sigma_tol, changes, max, n, depth + 1, below);
    if (rc == BALLOON_OK && others != others_growing(B, below, depth + 1, members))
      rc = changes_between(w, tr, &hi, &X, b, B, sigma_tol, changes, max, n, depth + 1, below);
  }
  cont_point_free(&lo);
  cont_point_free(&hi);
  free(X.md);
  return rc;
}

/* ---- tracking: two changes between two rows ----------------------------------

   Counting the growing modes at the rows cannot see a mode that goes
   unstable and comes back between them, nor one mode going unstable while
   another comes back: the counts agree.  Each mode of
   the later row is matched to the earlier row's nearest eigenvalue (in
   the upper half plane: a pair by its upper member); one whose Re σ
   changed sign (beyond the errors) while the count did not, or one that kept the
   sign of its Re σ but moved further than its two distances to the axis
   together could have crossed it and come back (to cross and return it
   must travel at least |Re σ_a| + |Re σ_b|; the path is taken as its
   chord: half that threshold split 0.3 s more steps on the Fig. 3 curve
   for the same changes on every curve of tests/stability_matrix.py).  Such a step is split at its chord's
   midpoint, the spectrum taken there, and each half is a step of its own:
   located as usual where the count moved, split again (SPLIT_DEPTH) where
   it could still hide a pair.  With drag only: without it the stable
   modes lie on the imaginary axis, and the changes are collisions there
   (Krein), which the count sees. */
enum { SPLIT_DEPTH = 2 };
_Static_assert(BALLOON_STABILITY_ROW_CHANGES >= (1 << SPLIT_DEPTH) * TREE_CHANGES,
               "every leaf of the splits one tree of changes");

/* B's mode k's mode in A: the one of its track (both tracked), else the nearest */
static int same_mode(const spectrum *A, const spectrum *B, int k)
{
  for (int j = 0; A->id && B->id && B->id[k] && j < A->in.count; j++)
    if (A->id[j] == B->id[k] && A->md[j].im >= 0.0) return j;
  return nearest_upper(A->md, A->in.count, sigma_of(&B->md[k]));
}

/* could a mode of B have crossed the axis and come back since A? */
static int may_hide_pair(const spectrum *A, const spectrum *B)
{
  for (int k = 0; k < B->in.count; k++) {
    const balloon_mode *b = &B->md[k];
    if (b->im < 0.0 || !balloon_mode_resolved(b)) continue;
    const int j = same_mode(A, B, k);
    if (j < 0 || !balloon_mode_resolved(&A->md[j])) continue;
    const double ra = A->md[j].re, rb = b->re;
    const double margin = fmax(A->md[j].error, b->error);
    /* crossed, and the counts agree: another mode crossed the other way */
    if ((ra > 0.0) != (rb > 0.0)) {
      if (fabs(ra) > margin && fabs(rb) > margin) return 1;
      continue;
    }
    if (cabs(sigma_of(b) - sigma_of(&A->md[j])) > fabs(ra) + fabs(rb) + margin) return 1;
  }
  return 0;
}

static double distance(const cont_point *a, const double *u)
{
  double d = 0.0;
  for (int c = 0; c < a->n; c++) d += (u[c] - a->u[c]) * (u[c] - a->u[c]);
  return sqrt(d);
}

/* The step a → b (spectra A and B, their counts equal), split where it
 * could hide a pair of changes (or, with force, where the tracks' Re σ
 * through the rows may touch the axis); the changes found into
 * changes[*n ..). */
static int split_step(balloon_stability_watch *w, cont_tracer *tr, const cont_point *a, const spectrum *A,
                      const cont_point *b, const spectrum *B, double sigma_tol, balloon_stability_change *changes,
                      int max, int *n, int depth, int force)
{
  if (depth >= SPLIT_DEPTH || *n >= max || !(force || may_hide_pair(A, B))) {
    if (force && depth >= SPLIT_DEPTH) w->tangencies_unresolved++;   /* still near the axis at the last split */
    return BALLOON_OK;
  }
  const cont_problem *p = balloon_curve_problem(w->curve);
  cont_chord ch;
  cont_point m = {0};
  spectrum M = {0};
  int rc = spectrum_keep(&M, w->modes);
  if (rc == BALLOON_OK && A->id && B->id && !(M.id = calloc((size_t)w->modes, sizeof *M.id))) rc = BALLOON_ENOMEM;
  if (rc == BALLOON_OK && cont_point_init(&m, p) != CONT_OK) rc = BALLOON_ENOMEM;
  if (rc == BALLOON_OK && cont_chord_init(&ch, tr, a, b) != CONT_OK) rc = BALLOON_ENOMEM;
  else if (rc == BALLOON_OK) {
    w->splits++;
    if (cont_chord_point(&ch, 0.5, &m) != CONT_OK || spectrum_into(w, m.u, &M) != BALLOON_OK) {
      w->failed_splits++;   /* no point or no spectrum there: the step stands as the count says */
    } else if (M.in.unstable != A->in.unstable) {
      rc = changes_between(w, tr, a, A, &m, &M, sigma_tol, changes, max, n, 0, NULL);
      if (rc == BALLOON_OK) rc = changes_between(w, tr, &m, &M, b, B, sigma_tol, changes, max, n, 0, NULL);
    } else {
      /* the halves: where the tracks' quadratic through a, m, b has its vertex near the axis */
      int near1 = 0, near2 = 0;
      if (M.id) {
        tracks_match(A, &M, 1, NULL);
        const double xm = distance(a, m.u), xb = xm + distance(&m, b->u);
        near1 = tracks_tangent_within(A, 0.0, &M, xm, B, xb, 0.0, xm);
        near2 = tracks_tangent_within(A, 0.0, &M, xm, B, xb, xm, xb);
      }
      rc = split_step(w, tr, a, A, &m, &M, sigma_tol, changes, max, n, depth + 1, near1);
      if (rc == BALLOON_OK) rc = split_step(w, tr, &m, &M, b, B, sigma_tol, changes, max, n, depth + 1, near2);
    }
    cont_chord_free(&ch);
  }
  cont_point_free(&m);
  free(M.md);
  free(M.id);
  return rc;
}

/* Several changes between two rows, in the order of the curve: each
 * one's counts those between the changes, not its bracket's (both of a
 * pair crossing between two rows had been reported 0 -> 4): from the
 * first row's count, each change moves it by its kind's size (1 real, 2
 * a pair) in its own direction.  Where that does not end at the second
 * row's count, or a change has no direction, the counts are left as
 * found. */
static void counts_between(balloon_stability_change *changes, int n, int first, int last)
{
  if (n < 2) return;
  int c = first;
  for (int k = 0; k < n; k++) c += changes[k].direction * (changes[k].kind == BALLOON_CHANGE_REAL ? 1 : 2);
  if (c != last) return;
  c = first;
  for (int k = 0; k < n; k++) {
    changes[k].unstable_before = c;
    c += changes[k].direction * (changes[k].kind == BALLOON_CHANGE_REAL ? 1 : 2);
    changes[k].unstable_after = c;
  }
}

/* The row's spectrum, from the last row's resolution: a neighbour along
 * the curve needs about the same, and the levels below it (N, 1.5 N, …
 * from o.points) would be computed only to be refused.  One level lower
 * for the next row when every error at this one's first level is a
 * thousandth of the tolerance (the need has fallen); any row that needs
 * more climbs as before.  A row is then resolved at the same level as
 * from o.points, or at one above (more accurate) where the need fell. */
static int row_spectrum(balloon_stability_watch *w, const double *u, spectrum *sp)
{
  balloon_stability_opts o = w->o;
  if (w->row_points > o.points && o.tol > 0.0) o.points = w->row_points;
  balloon_shot shot;
  const int rc = spectrum_at(w, u, &o, row_ritz_tol(&o), sp->md, &sp->in, &shot);
  w->row_points = 0;
  if (rc != BALLOON_OK || !(o.tol > 0.0)) return rc;
  double worst = 0.0;
  for (int k = 0; k < sp->in.count; k++)
    worst = fmax(worst, sp->md[k].error / (1.0 + hypot(sp->md[k].re, sp->md[k].im)));
  /* over-resolved at its first level: the level below, on the sequence N, N + N/2, … from w->o.points */
  int start = sp->in.points;
  if (start == o.points && worst < 1e-3 * o.tol)
    for (int N = w->o.points; N + N / 2 <= sp->in.points; N += N / 2) start = N;
  w->row_points = start;
  return rc;
}

int balloon_stability_row(balloon_stability_watch *w, cont_tracer *tr, const cont_point *prev, const cont_point *pt,
                          double sigma_tol, balloon_row_stability *out, balloon_stability_change *changes, int max,
                          int *nchanges)
{
  *nchanges = 0;
  spectrum *cur = &w->cur;
  int rc = row_spectrum(w, pt->u, cur);
  if (rc != BALLOON_OK) {
    w->have_last_row = 0;
    return rc;
  }
  tracks_match(&w->last, cur, prev && w->have_last_row, &w->next_id);
  const int lead = leading(cur->md, &cur->in);
  *out = (balloon_row_stability){cur->in.stable, cur->in.unstable, cur->in.unresolved, cur->md[lead].re,
                                 fabs(cur->md[lead].im), cur->md[lead].kind, cur->id[lead]};
  const int drag = balloon_curve_model(w->curve)->dn != 0.0;
  /* a count change taken for noise because this row does not resolve
   * its modes (a row landing on a change, its crossing mode within its
   * error of the axis) is decided at the next row: compared with the row
   * before the noise, across both steps */
  const spectrum *A = &w->last;
  const cont_point *row_before = prev;   /* (prev may stand for the row before an unresolved one, below) */
  if (prev && w->pending) {
    prev = &w->last_pt;
    A = &w->pending_A;
  }
  /* the count came back: the row before was a flip of a mode at its error's edge after all */
  if (w->pending && cur->in.unstable == A->in.unstable) w->noise++;
  w->pending = 0;
  const long noise_before = w->noise;
  if (prev && w->have_last_row && changes && max > 0 && tr &&
      (cur->in.unstable != A->in.unstable || (drag && w->track))) {
    if (cur->in.unstable != A->in.unstable)
      rc = changes_between(w, tr, prev, A, pt, cur, sigma_tol, changes, max, nchanges, 0, NULL);
    else {
      /* a track's Re σ through the last three rows with its vertex in this step near the axis */
      int near = 0;
      if (A == &w->last && w->have_last2) {
        const double x0 = -distance(prev, w->last2_u), x2 = distance(prev, pt->u);
        near = tracks_tangent_within(&w->last2, x0, A, 0.0, cur, x2, 0.0, x2);
      }
      w->tangencies += near;
      rc = split_step(w, tr, prev, A, pt, cur, sigma_tol, changes, max, nchanges, 0, near);
    }
    if (rc != BALLOON_OK) return rc;
    if (w->noise > noise_before && *nchanges == 0 && cur->in.unresolved && A != &w->pending_A) {
      /* kept for the next row (above): the row before, and its spectrum */
      if (!w->have_last_pt) {
        if (cont_point_init(&w->last_pt, balloon_curve_problem(w->curve)) != CONT_OK ||
            spectrum_keep(&w->pending_A, w->modes) != BALLOON_OK)
          return BALLOON_ENOMEM;
        w->have_last_pt = 1;
      }
      cont_point_copy(&w->last_pt, prev);
      memcpy(w->pending_A.md, A->md, sizeof *A->md * (size_t)w->modes);
      w->pending_A.in = A->in;
      w->pending = 1;
      w->noise--;   /* (not noise yet: the next row decides) */
    }
    /* in the order of the curve: by the projection on the chord prev → pt */
    for (int i = 1; i < *nchanges; i++)
      for (int j = i; j > 0; j--) {
        if (along(prev, pt, changes[j - 1].loc.at.u) <= along(prev, pt, changes[j].loc.at.u)) break;
        const balloon_stability_change t = changes[j];
        changes[j] = changes[j - 1];
        changes[j - 1] = t;
      }
    counts_between(changes, *nchanges, A->in.unstable, cur->in.unstable);
    for (int i = 0; i < *nchanges; i++)
      tracks_of(&w->last, cur, changes[i].re, changes[i].im, &changes[i].mode, &changes[i].mode_kind);
  }
  /* this row becomes the last, the last the one before */
  if (row_before && w->have_last_row) {
    const spectrum t2 = w->last2;
    w->last2 = w->last;
    w->last = t2;
    memcpy(w->last2_u, row_before->u, sizeof *w->last2_u * (size_t)row_before->n);
    w->have_last2 = 1;
  } else {
    w->have_last2 = 0;
  }
  const spectrum t = w->last;
  w->last = *cur;
  *cur = t;
  w->have_last_row = 1;
  return BALLOON_OK;
}
