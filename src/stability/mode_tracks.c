/* mode_tracks.c — mode tracks along a curve and the quadratic through a
 * track's Re σ at three points (mode_tracks.h). */
#include "mode_tracks.h"

#include <math.h>
#include <stddef.h>

int nearest_upper(const balloon_mode *md, int count, double complex z)
{
  int best = -1;
  for (int k = 0; k < count; k++)
    if (md[k].im >= 0.0 && (best < 0 || cabs(sigma_of(&md[k]) - z) < cabs(sigma_of(&md[best]) - z))) best = k;
  return best;
}

/* the distance from mode j of sp to its nearest other mode in the closed upper half plane */
static double separation(const spectrum *sp, int j)
{
  double sep = INFINITY;
  const double complex z = sigma_of(&sp->md[j]);
  for (int q = 0; q < sp->in.count; q++) {
    if (q == j || sp->md[q].im < 0.0) continue;
    sep = fmin(sep, cabs(sigma_of(&sp->md[q]) - z));
  }
  return sep;
}

enum { MAX_MODES = 400 };   /* balloon_stability_watch_create's bound */

void tracks_match(const spectrum *A, spectrum *B, int continued, int *next_id)
{
  const int nb = B->in.count, na = continued && A->id ? A->in.count : 0;
  for (int k = 0; k < nb; k++) B->id[k] = 0;
  unsigned char used_a[MAX_MODES] = {0};
  double reach[MAX_MODES];   /* how far each of A's modes may move and still be told from its neighbours */
  for (int j = 0; j < na && j < MAX_MODES; j++) reach[j] = 0.5 * separation(A, j);
  for (;;) {   /* the nearest unmatched pair, until none is close enough */
    int bk = -1, bj = -1;
    double best = INFINITY;
    for (int k = 0; k < nb; k++) {
      if (B->id[k] || B->md[k].im < 0.0) continue;
      for (int j = 0; j < na && j < MAX_MODES; j++) {
        if (used_a[j] || A->md[j].im < 0.0 || !A->id[j]) continue;
        const double d = cabs(sigma_of(&B->md[k]) - sigma_of(&A->md[j]));
        if (d < best && d < reach[j]) {
          best = d;
          bk = k;
          bj = j;
        }
      }
    }
    if (bk < 0) break;
    B->id[bk] = A->id[bj];
    used_a[bj] = 1;
  }
  for (int k = 0; k < nb; k++)
    if (!B->id[k] && B->md[k].im >= 0.0 && next_id) B->id[k] = (*next_id)++;
  for (int k = 0; k < nb; k++)   /* a lower member: its conjugate's */
    if (B->md[k].im < 0.0) {
      const int j = nearest_upper(B->md, nb, conj(sigma_of(&B->md[k])));
      B->id[k] = j >= 0 ? B->id[j] : next_id ? (*next_id)++ : 0;
    }
}

void tracks_of(const spectrum *A, const spectrum *B, double re, double im, int *mode, balloon_mode_kind *kind)
{
  const double complex z = re + I * im;
  const spectrum *best_sp = NULL;
  int best = -1;
  for (int s = 0; s < 2; s++) {
    const spectrum *sp = s ? B : A;
    if (!sp || !sp->id) continue;
    const int j = nearest_upper(sp->md, sp->in.count, z);
    if (j >= 0 && (best < 0 || cabs(sigma_of(&sp->md[j]) - z) < cabs(sigma_of(&best_sp->md[best]) - z))) {
      best = j;
      best_sp = sp;
    }
  }
  *mode = best >= 0 ? best_sp->id[best] : 0;
  *kind = best >= 0 ? best_sp->md[best].kind : BALLOON_MODE_IN_PLANE;
}

/* the mode of sp on track id (a pair's upper member), or −1 */
static int on_track(const spectrum *sp, int id)
{
  for (int k = 0; k < sp->in.count; k++)
    if (sp->id[k] == id && sp->md[k].im >= 0.0) return k;
  return -1;
}

int tracks_tangent_within(const spectrum *P0, double x0, const spectrum *P1, double x1, const spectrum *P2, double x2,
                          double lo, double hi)
{
  if (!P0->id || !P1->id || !P2->id || !(x0 < x1 && x1 < x2)) return 0;
  for (int k = 0; k < P2->in.count; k++) {
    const balloon_mode *c = &P2->md[k];
    if (c->im < 0.0 || !P2->id[k] || !balloon_mode_resolved(c)) continue;
    const int j1 = on_track(P1, P2->id[k]), j0 = on_track(P0, P2->id[k]);
    if (j1 < 0 || j0 < 0 || !balloon_mode_resolved(&P1->md[j1]) || !balloon_mode_resolved(&P0->md[j0])) continue;
    const double r0 = P0->md[j0].re, r1 = P1->md[j1].re, r2 = c->re;
    if ((r0 > 0.0) != (r1 > 0.0) || (r1 > 0.0) != (r2 > 0.0)) continue;   /* a sign change: the count's or the split's */
    const double margin = fmax(P0->md[j0].error, fmax(P1->md[j1].error, c->error));
    /* p(x) = r1 + d12 (x − x1) + c2 (x − x1)(x − x2), by divided differences */
    const double d01 = (r1 - r0) / (x1 - x0), d12 = (r2 - r1) / (x2 - x1), c2 = (d12 - d01) / (x2 - x0);
    if (c2 == 0.0) continue;
    const double xs = 0.5 * (x1 + x2) - d12 / (2.0 * c2);   /* p'(xs) = 0 */
    if (!(xs > lo && xs < hi)) continue;
    const double v = r1 + d12 * (xs - x1) + c2 * (xs - x1) * (xs - x2);
    if ((v > 0.0) != (r1 > 0.0) || fabs(v) <= margin) return 1;
  }
  return 0;
}

/* whether mode j of sp is among the members modes of sp nearest z (the earlier of equals first) */
static int among_nearest(const spectrum *sp, int j, double complex z, int members)
{
  const double d = cabs(sigma_of(&sp->md[j]) - z);
  int nearer = 0;
  for (int k = 0; k < sp->in.count; k++) {
    const double dk = cabs(sigma_of(&sp->md[k]) - z);
    nearer += dk < d || (dk == d && k < j);
  }
  return nearer < members;
}

int tracks_of_changes(const spectrum *sp, int j, const double complex *z, int nz, int members)
{
  for (int e = 0; e < nz; e++)
    if (among_nearest(sp, j, z[e], members) || among_nearest(sp, j, conj(z[e]), members)) return 1;
  return 0;
}

double collision_psi(const balloon_mode *md, int count, double complex target, int upper, double complex *mean)
{
  int a = -1, b = -1;
  for (int k = 0; k < count; k++) {
    if (upper && md[k].im < 0.0) continue;
    const double d = cabs(sigma_of(&md[k]) - target);
    if (a < 0 || d < cabs(sigma_of(&md[a]) - target)) {
      b = a;
      a = k;
    } else if (b < 0 || d < cabs(sigma_of(&md[b]) - target)) {
      b = k;
    }
  }
  if (a < 0 || b < 0) return NAN;
  const double complex d = sigma_of(&md[a]) - sigma_of(&md[b]);
  *mean = fmax(md[a].re, md[b].re) + I * 0.5 * fabs(md[a].im + md[b].im);
  return creal(d * d);
}
