/* multishoot.c — multiple shooting: the string cut into M segments of equal
 * undeformed length, Newton on the launch unknowns and the M − 1 interior
 * states together, with the block-sparse Jacobian factored by KLU.
 *
 * Unknowns  u = (launch unknowns; Y_1, …, Y_{M−1}), the launch unknowns
 * being those of single shooting (p_e, α, β, l0 less the fixed one, less β
 * when planar) and Y_k the state (r, T) at s_k = k l0/M.  Rows:
 *   C_k = φ_k(Y_{k−1}) − Y_k,   k = 1 … M−1   (continuity, n rows each)
 *   B   = the first 2 or 3 components of φ_M(Y_{M−1}) − (ρ_e, 0, 0)
 * with Y_0 the launch state y(0; p_e, α, β) and φ_k the flow over l0/M
 * (the ODEs are autonomous).  Columns:
 *   ∂C_1/∂(p_e, α, β) = Φ_1 ∂y(0)/∂(p_e, α, β) (+ the Λ = λ_e term for p_e),
 *   ∂C_k/∂p_e        = ∂φ_k/∂Λ · dλ_e/dp_e          (Λ = λ_e only),
 *   ∂C_k/∂l0         = y'(s_k⁻)/M,
 *   ∂C_k/∂Y_{k−1}    = Φ_k,   ∂C_k/∂Y_k = −I,
 * Φ_k the state-transition matrix of segment k.  Each segment's
 * sensitivities grow only over l0/M, which is the point of the method.
 * The first segment integrates the launch columns Φ_1 ∂y(0)/∂u directly,
 * not Φ_1: at the eyelet x = y = 0 the drag's |n| n is not twice
 * differentiable, and perturbing the start position there (as Φ_1's
 * columns would) makes the integrator crawl; the launch fixes r(0).
 * One walk over this structure (jacobian_walk) writes both the sparsity
 * pattern and the values, so the two cannot disagree. */
#include "multishoot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "cont/newton.h"

typedef struct {
  const balloon_model *m;
  balloon_shooter *sh;
  int n, neq, M;            /* states, boundary rows, segments */
  int nact;                 /* launch unknowns */
  int active[4];            /* which of BALLOON_U_* they are */
  balloon_shot fixed;       /* the launch values that are not unknowns */
  int eyelet;               /* Λ = λ_e: p_e enters every segment */
  balloon_segment_result *seg;
  int status;               /* why the last evaluation failed */
} ms_system;

static int size_of(const ms_system *ms) { return ms->nact + ms->n * (ms->M - 1); }

/* the launch shot (p_e, α, β, l0) that u describes */
static balloon_shot launch_of(const ms_system *ms, const double *u)
{
  balloon_shot x = ms->fixed;
  double *field[4] = {&x.pe, &x.alpha, &x.beta, &x.l0};
  for (int j = 0; j < ms->nact; j++) *field[ms->active[j]] = u[j];
  return x;
}

/* Rows of segment k (1-based) start at n(k−1); the last has neq rows. */
static int rows_of(const ms_system *ms, int k) { return k == ms->M ? ms->neq : ms->n; }

/* Integrate every segment (with state-transition matrices when stm). */
static int shoot_all(ms_system *ms, const double *u, int stm)
{
  const balloon_shot launch = launch_of(ms, u), *x = &launch;
  if (!(x->pe > 0.0) || !(x->l0 > 0.0)) return BALLOON_EINVAL;
  double y0[6], dy0[3][6];
  balloon_launch_state(ms->m, x, y0, dy0);
  const double len = x->l0 / ms->M;
  const double dle = ms->eyelet ? balloon_eyelet_stretch_of(ms->m->gamma, x->pe).dpe : 0.0;
  /* segment 1: the launch columns (p_e, α, β among the unknowns); later
   * segments: the identity, then p_e through Λ = λ_e */
  double S1[3][6], dL1[3], Sk[BALLOON_NSENS][6] = {{0}}, dLk[BALLOON_NSENS] = {0};
  int n1 = 0, nk = 0;
  for (int j = 0; j < ms->nact; j++) {
    const int which = ms->active[j];
    if (which == BALLOON_U_L0) continue;
    memcpy(S1[n1], dy0[which], sizeof S1[n1]);
    dL1[n1++] = which == BALLOON_U_PE ? dle : 0.0;
  }
  for (int i = 0; i < ms->n; i++) Sk[nk++][i] = 1.0;
  if (ms->eyelet && ms->active[0] == BALLOON_U_PE) dLk[nk++] = dle;
  for (int k = 1; k <= ms->M; k++) {
    const double *start = k == 1 ? y0 : u + ms->nact + ms->n * (k - 2);
    int st = k == 1 ? balloon_shoot_segment(ms->sh, x->pe, start, len, stm ? n1 : 0,
                                            (const double(*)[6])S1, dL1, &ms->seg[0])
                    : balloon_shoot_segment(ms->sh, x->pe, start, len, stm ? nk : 0,
                                            (const double(*)[6])Sk, dLk, &ms->seg[k - 1]);
    if (st != BALLOON_OK) return st;
  }
  return BALLOON_OK;
}

static void residual(const ms_system *ms, const double *u, double *F)
{
  const double target[3] = {ms->m->eyelet_radius, 0.0, 0.0};
  for (int k = 1; k <= ms->M; k++) {
    const double *end = ms->seg[k - 1].y;
    double *row = F + ms->n * (k - 1);
    if (k < ms->M) {
      const double *Yk = u + ms->nact + ms->n * (k - 1);
      for (int i = 0; i < ms->n; i++) row[i] = end[i] - Yk[i];
    } else {
      for (int i = 0; i < ms->neq; i++) row[i] = end[i] - target[i];
    }
  }
}

/* The Jacobian column by column: writes colptr/rowind when given, values
 * when vals is given (segments must then hold their Φ_k).  Returns nnz. */
static long jacobian_walk(const ms_system *ms, long *colptr, long *rowind, double *vals)
{
  const int n = ms->n, M = ms->M, N = size_of(ms);
  long k_nz = 0;
#define EMIT(row, value)                      \
  do {                                        \
    if (rowind) rowind[k_nz] = (row);         \
    if (vals) vals[k_nz] = (value);           \
    k_nz++;                                   \
  } while (0)
  for (int c = 0; c < N; c++) {
    if (colptr) colptr[c] = k_nz;
    if (c < ms->nact) {
      const int which = ms->active[c];
      for (int k = 1; k <= M; k++) {
        const balloon_segment_result *g = &ms->seg[k - 1];
        const int r0 = n * (k - 1), nr = rows_of(ms, k);
        const int enters = which == BALLOON_U_L0 || k == 1 || (which == BALLOON_U_PE && ms->eyelet);
        if (!enters) continue;
        for (int i = 0; i < nr; i++) {
          double v = 0.0;
          if (vals)
            v = which == BALLOON_U_L0 ? g->f[i] / M
              : k == 1 ? g->S[c][i]      /* Φ_1 ∂y(0)/∂u, integrated as such */
                       : g->S[n][i];     /* p_e through Λ = λ_e */
          EMIT(r0 + i, v);
        }
      }
    } else {
      /* Y_k, component i: −1 in C_k, Φ_{k+1} column i in the next block */
      const int k = 1 + (c - ms->nact) / n, i = (c - ms->nact) % n;
      EMIT(n * (k - 1) + i, -1.0);
      const balloon_segment_result *g = &ms->seg[k];
      for (int r = 0; r < rows_of(ms, k + 1); r++) EMIT(n * k + r, vals ? g->S[i][r] : 0.0);
    }
  }
  if (colptr) colptr[N] = k_nz;
#undef EMIT
  return k_nz;
}

static int ms_fdf(const double *u, double *F, double *J, void *params)
{
  ms_system *ms = params;
  int st = shoot_all(ms, u, J != NULL);
  if (st != BALLOON_OK) {
    ms->status = st;
    return 1;
  }
  residual(ms, u, F);
  if (J) jacobian_walk(ms, NULL, NULL, J);
  return 0;
}

static int ms_f(const double *u, double *F, void *params) { return ms_fdf(u, F, NULL, params); }

/* Interior states of the guess: a sampled single shot at the nodes. */
typedef struct {
  const ms_system *ms;
  double *u;
  int next;                 /* next grid point (0 is the launch) */
} guess_ctx;

static int take_node(void *ctx, const balloon_sample *smp)
{
  guess_ctx *g = ctx;
  if (smp->kind != BALLOON_SAMPLE_GRID) return 0;
  const int k = g->next++;
  if (k < 1 || k >= g->ms->M) return 0;
  double *Y = g->u + g->ms->nact + g->ms->n * (k - 1);
  if (g->ms->n == 4) {
    Y[0] = smp->r[0]; Y[1] = smp->r[2]; Y[2] = smp->T[0]; Y[3] = smp->T[2];
  } else {
    for (int i = 0; i < 3; i++) { Y[i] = smp->r[i]; Y[3 + i] = smp->T[i]; }
  }
  return 0;
}

struct balloon_multishoot {
  ms_system sys;
  long nnz;
  long *colptr, *rowind;
};

void balloon_multishoot_free(balloon_multishoot *h)
{
  if (!h) return;
  free(h->sys.seg);
  free(h->colptr);
  free(h->rowind);
  free(h);
}

/* The system of segments with the launch unknowns less the held ones:
 * square when one of p_e, l0 is held, a curve's (one more unknown than
 * rows) when neither is. */
static balloon_multishoot *create(balloon_shooter *sh, const balloon_model *m, balloon_fix hold, int segments,
                                  const balloon_shot *fixed)
{
  if (segments < 2 || segments > BALLOON_MULTISHOOT_MAX) return NULL;
  balloon_multishoot *h = calloc(1, sizeof *h);
  if (!h) return NULL;
  ms_system *ms = &h->sys;
  ms->m = m;
  ms->sh = sh;
  ms->n = balloon_model_states(m);
  int eq[3];
  ms->neq = balloon_residual_components(m, eq);
  ms->M = segments;
  ms->eyelet = m->lambda_mode == BALLOON_LAMBDA_EYELET;
  ms->fixed = *fixed;
  if (balloon_model_planar(m)) ms->fixed.beta = 0.0;
  ms->nact = balloon_launch_unknowns(m, hold, ms->active);
  const int N = size_of(ms);
  ms->seg = calloc((size_t)segments, sizeof *ms->seg);
  h->colptr = calloc((size_t)N + 1, sizeof(long));
  if (!ms->seg || !h->colptr) goto fail;
  h->nnz = jacobian_walk(ms, h->colptr, NULL, NULL);
  if (!(h->rowind = calloc((size_t)h->nnz, sizeof(long)))) goto fail;
  jacobian_walk(ms, h->colptr, h->rowind, NULL);
  return h;
fail:
  balloon_multishoot_free(h);
  return NULL;
}

balloon_multishoot *balloon_multishoot_create(balloon_shooter *sh, const balloon_model *m, balloon_fix fix,
                                              int segments, const balloon_shot *fixed)
{
  return create(sh, m, fix, segments, fixed);
}

balloon_multishoot *balloon_multishoot_create_curve(balloon_shooter *sh, const balloon_model *m, int segments)
{
  const balloon_shot none = {0.0, 0.0, 0.0, 0.0};
  return create(sh, m, BALLOON_FIX_NONE, segments, &none);
}

int balloon_multishoot_size(const balloon_multishoot *h) { return size_of(&h->sys); }

int balloon_multishoot_rows(const balloon_multishoot *h) { return h->sys.neq + h->sys.n * (h->sys.M - 1); }

cont_pattern balloon_multishoot_pattern(const balloon_multishoot *h)
{
  cont_pattern p = {h->nnz, h->colptr, h->rowind};
  return p;
}

int balloon_multishoot_guess(balloon_multishoot *h, const balloon_shot *shot, double *u)
{
  const ms_system *ms = &h->sys;
  const double launch[4] = {shot->pe, shot->alpha, shot->beta, shot->l0};
  for (int j = 0; j < ms->nact; j++) u[j] = launch[ms->active[j]];
  guess_ctx gc = {ms, u, 0};
  return balloon_shoot_sampled(ms->sh, shot, ms->M + 1, take_node, &gc, NULL);
}

int balloon_multishoot_eval(balloon_multishoot *h, const double *u, double *F, double *J)
{
  h->sys.status = BALLOON_OK;
  if (ms_fdf(u, F, J, &h->sys) != 0) return h->sys.status;
  return BALLOON_OK;
}


int balloon_multishoot_newton(balloon_shooter *sh, const balloon_model *m, balloon_fix fix, int segments,
                              const cont_newton_opts *opts, balloon_solution *sol, double *continuity)
{
  balloon_multishoot *h = balloon_multishoot_create(sh, m, fix, segments, &sol->shot);
  if (!h) return segments < 2 || segments > BALLOON_MULTISHOOT_MAX ? BALLOON_EINVAL : BALLOON_ENOMEM;
  ms_system *ms = &h->sys;
  const int N = size_of(ms);
  const cont_pattern pattern = balloon_multishoot_pattern(h);
  double *u = calloc((size_t)N, sizeof(double));
  cont_newton *nw = cont_newton_create_sparse(N, &pattern);
  int st = BALLOON_ENOMEM;
  if (!u || !nw) goto done;
  st = balloon_multishoot_guess(h, &sol->shot, u);
  if (st != BALLOON_OK) goto done;

  cont_system sys = {N, ms_f, ms_fdf, ms, &pattern};
  cont_newton_stats ns;
  ms->status = BALLOON_OK;
  int cs = cont_newton_solve(nw, &sys, u, opts, &ns);
  sol->newton_iterations = ns.iterations;
  sol->residual = ns.residual;
  if (cs != CONT_OK) {
    st = cs == CONT_EFUNC && ms->status != BALLOON_OK ? ms->status : BALLOON_ENOCONV;
    goto done;
  }
  sol->shot = launch_of(ms, u);
  if (!(sol->shot.pe > 0.0) || !(sol->shot.l0 > 0.0)) {
    st = BALLOON_ENOCONV;
    goto done;
  }
  /* the continuity rows of Newton's last residual, which was at the answer */
  const double *F = cont_newton_residual(nw);
  if (continuity) {
    *continuity = F ? 0.0 : NAN;
    for (int i = 0; F && i < ms->n * (ms->M - 1); i++) *continuity = fmax(*continuity, fabs(F[i]));
  }
  st = BALLOON_OK;
done:
  cont_newton_free(nw);
  free(u);
  balloon_multishoot_free(h);
  return st;
}
