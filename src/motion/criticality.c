/* criticality.c — the first Lyapunov coefficient of a Hopf point on the
 * N-element motion model (criticality.h): the generic normal form
 * (hopf_form.c) on the model's banded Jacobian, at N and N/2. */
#include "balloon/criticality.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "balloon/status.h"
#include "each.h"
#include "hopf_form.h"
#include "motion_internal.h"

const char *balloon_criticality_name(balloon_criticality_kind k)
{
  switch (k) {
  case BALLOON_SUPERCRITICAL: return "supercritical";
  case BALLOON_SUBCRITICAL: return "subcritical";
  case BALLOON_CRITICALITY_UNDECIDED: return "undecided";
  case BALLOON_CRITICALITY_NONSMOOTH: return "nonsmooth";
  }
  return "?";
}

balloon_criticality_opts balloon_criticality_defaults(void)
{
  balloon_criticality_opts o = {.elements = 80, .max_elements = 2560, .tol = 1e-2, .atol = 0.0};
  return o;
}

static int band_of(void *ctx, const double *y, double *ab, int ldab, int off)
{
  motion_jacobian_band(ctx, y, ab, ldab, off);
  return 0;
}

/* the largest node displacement over a period of Re(d e^{iθ}): at node i,
 * max_θ |Re(d_i e^{iθ})|² = (|d_i|² + |d_i · d_i|) / 2 */
static double largest_displacement(void *ctx, const double complex *d)
{
  const int nodes = balloon_motion_states(ctx) / 6;
  double big = 0.0;
  for (int i = 0; i < nodes; i++) {
    const double complex *di = d + 6 * i;
    double nn = 0.0;
    double complex dd = 0.0;
    for (int a = 0; a < 3; a++) {
      nn += creal(di[a] * conj(di[a]));
      dd += di[a] * di[a];
    }
    big = fmax(big, 0.5 * (nn + cabs(dd)));
  }
  return sqrt(big);
}

int balloon_motion_hopf_at(balloon_motion *mo, double re, double im, double *mode, balloon_motion_hopf *out)
{
  *out = (balloon_motion_hopf){0};
  const double *y0 = balloon_motion_state(mo);
  out->why = motion_nonsmooth(mo, y0);
  if (out->why) return BALLOON_OK;
  hopf_system sys = {.n = balloon_motion_states(mo), .kl = MOTION_BAND, .ku = MOTION_BAND, .jacobian = band_of,
                     .size = largest_displacement, .ctx = mo, .eps = 1e-3};
  hopf_form h;
  const int rc = hopf_form_at(&sys, y0, re + I * fabs(im), &h);
  if (rc == HOPF_ENOMEM) return BALLOON_ENOMEM;
  if (rc != HOPF_OK) return BALLOON_ENOCONV;
  out->re = creal(h.sigma);
  out->im = cimag(h.sigma);
  out->c1_re = creal(h.c1);
  out->c1_im = cimag(h.c1);
  out->c1_error = h.c1_error;
  out->lyapunov = creal(h.c1) / cimag(h.sigma);
  out->residual = h.residual;
  for (int k = 0; mode && k < sys.n; k++) {
    mode[k] = creal(h.q[k]);
    mode[sys.n + k] = cimag(h.q[k]);
    mode[2 * sys.n + k] = creal(h.p[k]);
    mode[3 * sys.n + k] = cimag(h.p[k]);
  }
  hopf_form_free(&h);
  /* another pair than the one asked for (the model's lies O(1/N²) from the spectrum's) */
  if (!(fabs(out->re - re) + fabs(out->im - fabs(im)) <= 0.05 * (1.0 + fabs(im)))) return BALLOON_ENOCONV;
  return BALLOON_OK;
}

/* the pair's normal form on the N-element model of the balloon shot */
static int at_elements(const balloon_model *m, const balloon_shot *shot, int N, double re, double im,
                       balloon_motion_hopf *out)
{
  balloon_motion_opts mo_o = balloon_motion_defaults();
  mo_o.elements = N;
  int st;
  balloon_motion *mo = balloon_motion_create(m, shot, &mo_o, &st);
  if (!mo) return st;
  st = balloon_motion_hopf_at(mo, re, im, NULL, out);
  balloon_motion_free(mo);
  return st;
}

int balloon_criticality_at(const balloon_model *m, const balloon_shot *shot, double re, double im,
                           const balloon_criticality_opts *o, balloon_criticality *out)
{
  const balloon_criticality_opts opts = o ? *o : balloon_criticality_defaults();
  *out = (balloon_criticality){0};
  if (opts.elements < 8 || opts.max_elements < opts.elements || !(opts.tol > 0.0) || !(opts.atol >= 0.0))
    return BALLOON_EINVAL;
  balloon_motion_hopf fine, coarse;
  int N = opts.elements;
  int st = at_elements(m, shot, N / 2, re, im, &coarse);
  if (st != BALLOON_OK) return st;
  for (;;) {
    st = at_elements(m, shot, N, re, im, &fine);
    if (st != BALLOON_OK && N > opts.elements) break;   /* the last refinement's answer stands */
    if (st != BALLOON_OK) return st;
    if (fine.why || coarse.why) {
      out->kind = BALLOON_CRITICALITY_NONSMOOTH;
      out->why = fine.why ? fine.why : coarse.why;
      out->elements = N;
      return BALLOON_OK;
    }
    /* second order in 1/N: l1(N) + (l1(N) − l1(N/2))/3, the correction its error */
    const double change = (fine.lyapunov - coarse.lyapunov) / 3.0;
    out->elements = N;
    out->re = fine.re;
    out->im = fine.im;
    out->lyapunov = fine.lyapunov + change;
    out->lyapunov_coarse = coarse.lyapunov;
    out->c1_re = fine.c1_re + (fine.c1_re - coarse.c1_re) / 3.0;
    out->error = fabs(change) + fine.c1_error / fine.im;
    if (!isfinite(out->error)) out->error = INFINITY;
    if (out->error <= fmax(opts.tol * fabs(out->lyapunov), opts.atol) || 2 * N > opts.max_elements) break;
    coarse = fine;
    N *= 2;
  }
  out->kind = fabs(out->lyapunov) <= out->error ? BALLOON_CRITICALITY_UNDECIDED
              : out->lyapunov < 0.0             ? BALLOON_SUPERCRITICAL
                                                : BALLOON_SUBCRITICAL;
  return BALLOON_OK;
}

/* ---- many points on threads ---------------------------------------------------- */

typedef struct {
  const balloon_hopf_point *pts;
  const balloon_criticality_opts *o;
  balloon_criticality *out;
  int *st;
} many_job;

static void one_of_many(void *ctx, int k)
{
  const many_job *j = ctx;
  const balloon_hopf_point *p = &j->pts[k];
  j->st[k] = balloon_criticality_at(&p->model, &p->shot, p->re, p->im, j->o, &j->out[k]);
}

void balloon_criticality_many(int count, const balloon_hopf_point *pts, const balloon_criticality_opts *o, int threads,
                              balloon_criticality *out, int *st)
{
  many_job j = {pts, o, out, st};
  balloon_each(count, threads, one_of_many, &j);
}
