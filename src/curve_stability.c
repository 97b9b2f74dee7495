/* curve_stability.c — stability along a traced balloon curve: each row's
 * leading spectrum, and each change in the number of growing modes
 * located between two rows (curve_stability.h). */
#include "balloon/curve_stability.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"

const char *balloon_change_kind_name(balloon_change_kind kind)
{
  switch (kind) {
  case BALLOON_CHANGE_REAL: return "real";
  case BALLOON_CHANGE_HOPF: return "hopf";
  case BALLOON_CHANGE_KREIN: return "krein";
  }
  return "?";
}

struct balloon_stability_watch {
  balloon_curve *curve;
  balloon_stability_opts o;
  int modes;
  balloon_mode *md, *prev;  /* this row's modes and the last row's */
  balloon_spectrum_info in, in_prev;
  int have_prev;
  /* the test function's target: the collision point i omega (or 0) */
  balloon_change_kind kind;
  double omega;
  double last_re, last_im;  /* ψ's eigenvalue at its last evaluation */
  int have_last;            /* (in this change's location) */
  int failed;               /* a spectrum inside the locator failed */
  long noise;               /* count changes taken for noise */
};

balloon_stability_watch *balloon_stability_watch_create(balloon_curve *c, const balloon_stability_opts *o, int modes)
{
  if (!c || modes < 2 || modes > 400) return NULL;
  balloon_stability_watch *w = calloc(1, sizeof *w);
  if (!w) return NULL;
  w->curve = c;
  w->o = o ? *o : balloon_stability_defaults();
  w->o.shapes = 0;
  w->modes = modes;
  w->md = calloc((size_t)modes, sizeof *w->md);
  w->prev = calloc((size_t)modes, sizeof *w->prev);
  if (!w->md || !w->prev) {
    balloon_stability_watch_free(w);
    return NULL;
  }
  return w;
}

void balloon_stability_watch_free(balloon_stability_watch *w)
{
  if (!w) return;
  free(w->md);
  free(w->prev);
  free(w);
}

long balloon_stability_watch_noise(const balloon_stability_watch *w) { return w->noise; }

int balloon_stability_change_init(balloon_stability_change *ch, balloon_curve *c)
{
  memset(ch, 0, sizeof *ch);
  return cont_located_init(&ch->loc, balloon_curve_problem(c));
}

void balloon_stability_change_free(balloon_stability_change *ch) { cont_located_free(&ch->loc); }

/* the spectrum of the curve's balloon at u, with options o, into w->md */
static int spectrum_at(balloon_stability_watch *w, const double *u, const balloon_stability_opts *o,
                       balloon_spectrum_info *in, balloon_shot *shot)
{
  balloon_curve_unpack(w->curve, u, shot);
  return balloon_spectrum(balloon_curve_solver(w->curve), shot, o, w->md, w->modes, in);
}

static double complex sigma_of(const balloon_mode *m) { return m->re + I * m->im; }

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

/* ψ at a point of the curve (see curve_stability.h).  With drag the
 * crossing eigenvalue is refined by the second method (shooting on
 * det M(σ), to 1e-10 whatever the collocation's resolution) from the
 * collocation's nearest one at a single resolution; without drag the
 * collocation converges fast, and the two colliding eigenvalues are its */
static double psi(const cont_point *pt, void *ctx)
{
  balloon_stability_watch *w = ctx;
  balloon_spectrum_info in;
  balloon_shot shot;
  balloon_solver *s = balloon_curve_solver(w->curve);
  const int drag = balloon_curve_model(w->curve)->dn != 0.0;
  balloon_stability_opts o = w->o;
  if (drag) {
    o.resolutions = 1;
    o.tol = 0.0;
  }
  if (spectrum_at(w, pt->u, &o, &in, &shot) != BALLOON_OK) {
    w->failed = 1;
    return NAN;
  }
  const double complex target = I * w->omega;
  if (drag) {   /* the eigenvalue nearest the crossing (upper half plane): its Re σ */
    int best = -1;
    for (int k = 0; k < in.count; k++)
      if (w->md[k].im >= 0.0 && (best < 0 || cabs(sigma_of(&w->md[k]) - target) < cabs(sigma_of(&w->md[best]) - target)))
        best = k;
    if (best < 0) return NAN;
    /* the start: ψ's last refined eigenvalue when the collocation's is near it
     * (Brent's points lie close together), else the collocation's */
    double re = w->md[best].re, im = w->md[best].im;
    if (w->have_last && cabs(w->last_re + I * w->last_im - sigma_of(&w->md[best])) < 0.02 * (1.0 + w->omega)) {
      re = w->last_re;
      im = w->last_im;
    }
    if (balloon_spectrum_shoot(s, &shot, &re, &im, NULL) == BALLOON_OK &&
        cabs(re + I * im - sigma_of(&w->md[best])) < 0.1 * (1.0 + w->omega)) {
      w->md[best].re = re;   /* (the refined value, for the change's report) */
      w->md[best].im = im;
    }
    w->last_re = w->md[best].re;
    w->last_im = fabs(w->md[best].im);
    w->have_last = 1;
    return w->md[best].re;
  }
  /* drag-free: the two nearest the collision (in the upper half plane
   * for a Krein collision) */
  int a = -1, b = -1;
  for (int k = 0; k < in.count; k++) {
    if (w->kind == BALLOON_CHANGE_KREIN && w->md[k].im < 0.0) continue;
    const double d = cabs(sigma_of(&w->md[k]) - target);
    if (a < 0 || d < cabs(sigma_of(&w->md[a]) - target)) {
      b = a;
      a = k;
    } else if (b < 0 || d < cabs(sigma_of(&w->md[b]) - target)) {
      b = k;
    }
  }
  if (a < 0 || b < 0) return NAN;
  const double complex d = sigma_of(&w->md[a]) - sigma_of(&w->md[b]);
  w->last_re = fmax(w->md[a].re, w->md[b].re);
  w->last_im = 0.5 * fabs(w->md[a].im + w->md[b].im);
  return creal(d * d);
}

/* the change between the last row (w->prev) and this one (w->md) */
static void classify_change(balloon_stability_watch *w, balloon_stability_change *ch)
{
  const int after = w->in.unstable > w->in_prev.unstable;   /* the unstable side is this row */
  const balloon_mode *md = after ? w->md : w->prev;
  const balloon_spectrum_info *in = after ? &w->in : &w->in_prev;
  /* the mode that crossed: a growing one on the unstable side whose
   * nearest mode on the other side does not grow (the one nearest the
   * axis among them); failing that, the growing one nearest the axis */
  const balloon_mode *other = after ? w->prev : w->md;
  const balloon_spectrum_info *oin = after ? &w->in_prev : &w->in;
  int k = -1, k_any = -1;
  for (int j = 0; j < in->count; j++) {
    if (!md[j].growing) continue;
    if (k_any < 0 || md[j].re < md[k_any].re) k_any = j;
    int near = -1;
    for (int q = 0; q < oin->count; q++)
      if (near < 0 || cabs(sigma_of(&md[j]) - sigma_of(&other[q])) < cabs(sigma_of(&md[j]) - sigma_of(&other[near])))
        near = q;
    if (near >= 0 && !other[near].growing && (k < 0 || md[j].re < md[k].re)) k = j;
  }
  if (k < 0) k = k_any;
  const double re = k >= 0 ? md[k].re : 0.0, im = k >= 0 ? fabs(md[k].im) : 0.0;
  const int drag = balloon_curve_model(w->curve)->dn != 0.0;
  ch->kind = im <= 1e-6 * (1.0 + fabs(re)) ? BALLOON_CHANGE_REAL : drag ? BALLOON_CHANGE_HOPF : BALLOON_CHANGE_KREIN;
  w->kind = ch->kind;
  w->omega = ch->kind == BALLOON_CHANGE_REAL ? 0.0 : im;
}

int balloon_stability_row(balloon_stability_watch *w, cont_tracer *tr, const cont_point *prev, const cont_point *pt,
                          double sigma_tol, balloon_row_stability *out, balloon_stability_change *change, int *changed)
{
  *changed = 0;
  balloon_shot shot;
  int rc = spectrum_at(w, pt->u, &w->o, &w->in, &shot);
  if (rc != BALLOON_OK) {
    w->have_prev = 0;
    return rc;
  }
  const int lead = leading(w->md, &w->in);
  *out = (balloon_row_stability){w->in.stable, w->in.unstable, w->in.unresolved, w->md[lead].re, fabs(w->md[lead].im)};
  if (prev && w->have_prev && w->in.unstable != w->in_prev.unstable && change && tr) {
    *changed = 1;
    classify_change(w, change);
    change->unstable_before = w->in_prev.unstable;
    change->unstable_after = w->in.unstable;
    /* ψ at both rows, then its zero between them; the row's own modes
     * are kept aside (ψ overwrites w->md) */
    balloon_mode *keep = malloc(sizeof *keep * (size_t)w->modes);
    if (!keep) return BALLOON_ENOMEM;
    memcpy(keep, w->md, sizeof *keep * (size_t)w->modes);
    const balloon_spectrum_info keep_in = w->in;
    w->failed = 0;
    w->have_last = 0;
    const double pa = psi(prev, w), pb = psi(pt, w);
    change->located = 0;
    if (!w->failed && pa * pb < 0.0 &&
        cont_locate(tr, prev, pt, psi, w, sigma_tol, &change->loc) == CONT_OK && !w->failed) {
      change->located = 1;
      /* the eigenvalue at the change: ψ's at the zero */
      if (!isnan(psi(&change->loc.at, w))) {
        change->re = w->last_re;
        change->im = w->last_im;
      }
    }
    if (!change->located && (w->in.unresolved || w->in_prev.unresolved)) {
      /* no sign change, and a row with modes it does not resolve: the
       * count moved with a mode at its error's edge, not with the balloon */
      *changed = 0;
      w->noise++;
    } else if (!change->located) {   /* bracketed by the rows */
      cont_point_copy(&change->loc.at, pt);
      cont_point_copy(&change->loc.lo, prev);
      cont_point_copy(&change->loc.hi, pt);
      change->loc.evaluations = 0;
      change->re = 0.0;
      change->im = w->omega;
    }
    memcpy(w->md, keep, sizeof *keep * (size_t)w->modes);
    w->in = keep_in;
    free(keep);
  }
  /* this row becomes the last */
  balloon_mode *t = w->prev;
  w->prev = w->md;
  w->md = t;
  w->in_prev = w->in;
  w->have_prev = 1;
  return BALLOON_OK;
}
