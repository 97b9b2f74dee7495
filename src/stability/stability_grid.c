/* stability_grid.c — the staggered Chebyshev collocation of the linearised
 * motion (stability_internal.h): the steady balloon landed on at the
 * points, the discrete operator K, and the condensation of the interfaces
 * between subdomains.
 *
 * In each subdomain [a, b] of N intervals φ lives on the Lobatto points
 * x_j = cos(jπ/N) and q = δT = A φ' on the Gauss points x_k =
 * cos((2k + 1)π/(2N)) (s = a + (b − a)(1 − x)/2); at a Lobatto point inside
 * it the motion reads
 *   (D_GL q)_i − Jtt_i (I_GL q)_i − Jtr_i φ_i = σ² φ_i + σ (G + C1)_i φ_i,
 * q_g = A_g (D_LG φ)_g, D_LG the derivative of φ's interpolant at the Gauss
 * points, D_GL and I_GL the derivative and the value of q's interpolant at
 * the Lobatto points.  At an interface q is continuous, (I_GL q)_left(b) =
 * (I_GL q)_right(a): equations without σ, which give the interface's φ in
 * terms of the others (static condensation). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "shoot_dense.h"
#include "stability_internal.h"

static const double pi = 3.14159265358979323846;

extern void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);
extern void dgetrs_(const char *trans, const int *n, const int *nrhs, const double *a, const int *lda,
                    const int *ipiv, double *b, const int *ldb, int *info);

static double lobatto_x(int N, int j) { return cos(pi * j / N); }
static double gauss_x(int N, int k) { return cos(pi * (2 * k + 1) / (2.0 * N)); }

/* ---- the steady balloon at the points ------------------------------------- */

static int by_s(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static int on_crossing(void *ctx, const balloon_sample *smp)
{
  grid_cuts *c = ctx;
  /* with drag the string passes near the axis rather than through it:
   * |n| has a sharp minimum there, at a minimum of ρ */
  if (c->n >= GRID_MAX_CUTS) return 0;
  if (c->drag && (smp->kind == BALLOON_SAMPLE_AXIS || smp->kind == BALLOON_SAMPLE_RHO_MIN)) {
    const double rho = hypot(smp->r[0], smp->r[1]);
    if (rho < GRID_NEAR_AXIS) c->s[c->n++] = smp->s;
    else if (rho < GRID_SOFT_AXIS && c->soft_n < GRID_MAX_CUTS) c->soft_s[c->soft_n++] = smp->s;
  }
  /* the law's kink: the compliance jumps there (virgin to softened) */
  if (smp->kind == BALLOON_SAMPLE_KINK) c->s[c->n++] = smp->s;
  return 0;
}

typedef struct {
  grid *g;
  const int *is_gauss, *index;   /* per point of the merged list */
  int filled;
  lin_ctx lin;
} filling;

static int on_point(void *ctx, const balloon_sample *smp)
{
  filling *f = ctx;
  if (smp->kind != BALLOON_SAMPLE_GRID) return 0;
  const int i = f->filled++;
  lin_point *pt = f->is_gauss[i] ? &f->g->gau[f->index[i]] : &f->g->lob[f->index[i]];
  return lin_point_at(&f->lin, smp->r, smp->T, pt);
}

void grid_free(grid *g)
{
  free(g->N);
  free(g->first_l);
  free(g->first_g);
  free(g->a);
  free(g->b);
  free(g->s_l);
  free(g->s_g);
  free(g->lob);
  free(g->gau);
  memset(g, 0, sizeof *g);
}

int grid_find_cuts(balloon_solver *sv, const balloon_shot *shot, grid_cuts *cuts)
{
  if (cuts->found) return BALLOON_OK;
  const balloon_model *m = balloon_solver_model(sv);
  cuts->n = cuts->soft_n = 0;
  cuts->drag = m->dn != 0.0;
  if (!cuts->dense && !(cuts->dense = calloc(1, sizeof *cuts->dense))) return BALLOON_ENOMEM;
  /* the shot, for the cuts (from drag and a fixed Λ only: on_crossing) or
   * for the steps it keeps; neither without drag and softening by a fixed
   * Λ, shooting by quadrature (the grid is then filled by its own shot) */
  balloon_shooter *sh = balloon_solver_shooter(sv);
  const int cuts_wanted = m->dn != 0.0 || (m->b > 0.0 && m->lambda_mode == BALLOON_LAMBDA_FIXED);
  if (cuts_wanted || balloon_shoot_keeps_steps(sh)) {
    const int rc = balloon_shoot_dense(sh, shot, on_crossing, cuts, cuts->dense);
    if (rc != BALLOON_OK) return rc;
    qsort(cuts->s, (size_t)cuts->n, sizeof cuts->s[0], by_s);
    qsort(cuts->soft_s, (size_t)cuts->soft_n, sizeof cuts->soft_s[0], by_s);
  }
  cuts->found = 1;
  return BALLOON_OK;
}

void grid_cuts_free(grid_cuts *cuts)
{
  if (cuts->dense) shot_dense_free(cuts->dense);
  free(cuts->dense);
  memset(cuts, 0, sizeof *cuts);
}

/* the intervals of a piece of length len of [0, l0] at about N in all */
/* A floor of points, at resolution N: the floor at N ≤ 32, and in
 * proportion above (so that the checking resolution 1.5 N refines a
 * piece at the floor as it refines the rest: the two resolutions then
 * differ everywhere, and their difference is an error estimate there
 * too; at a fixed floor a softened piece sat at it at both, and its error
 * went unseen). */
static int floor_at(int floor, int N) { return N <= 32 ? floor : (floor * N + 31) / 32; }

static int piece_points(int N, double len, double l0) { return (int)ceil(N * len / l0); }

/* [a, b] of n intervals as the parts equal subdomains g->…[D …): the new D */
static int equal_parts(grid *g, int D, double a, double b, int n, int parts)
{
  for (int q = 0; q < parts; q++, D++) {
    g->a[D] = q == 0 ? a : g->b[D - 1];
    g->b[D] = q + 1 == parts ? b : a + (b - a) * (q + 1) / parts;
    g->N[D] = (n + parts - 1) / parts;
  }
  return D;
}

int grid_fill(balloon_solver *sv, const balloon_shot *shot, int N, const grid_cuts *cuts, grid *g)
{
  memset(g, 0, sizeof *g);
  const balloon_model *m = balloon_solver_model(sv);
  balloon_shooter *sh = balloon_solver_shooter(sv);
  const double l0 = shot->l0;
  g->l0 = l0;
  /* the subdomains' ends: the near-axis passes (drag) and the crossings
   * of a fixed Λ (softened); one within 1e-6 l0 of an end or of the last
   * is no new subdomain */
  if (!cuts->found) return BALLOON_EINVAL;
  double cut[GRID_MAX_CUTS + 2];
  int C = 0;
  cut[0] = 0.0;
  for (int k = 0; k < cuts->n; k++)
    if (cuts->s[k] - cut[C] > 1e-6 * l0 && l0 - cuts->s[k] > 1e-6 * l0) cut[++C] = cuts->s[k];
  cut[++C] = l0;
  /* each piece [cut_k, cut_k+1] of n_k = ⌈N len/l0⌉ intervals, if more
   * than GRID_SPLIT_ABOVE, cut at the soft ends inside it, and each part
   * of n intervals in ⌈n/P⌉ equal subdomains (P = GRID_SUBDOMAIN_POINTS) */
  /* subdomains at most: each part ⌈n/P⌉ ≤ n/P + 1 of them, the parts at
   * most C (soft_n + 1), their n adding to N and the floors at most */
  const int parts = C * (cuts->soft_n + 1), floor = floor_at(GRID_SOFT_MIN_POINTS, N);
  const int cap = 2 * (parts + C + 2) + (N + parts * floor) / GRID_SUBDOMAIN_POINTS + 2;
  g->N = malloc(sizeof(int) * (size_t)cap);
  g->first_l = malloc(sizeof(int) * (size_t)cap);
  g->first_g = malloc(sizeof(int) * (size_t)cap);
  g->a = malloc(sizeof(double) * (size_t)cap);
  g->b = malloc(sizeof(double) * (size_t)cap);
  if (!g->N || !g->first_l || !g->first_g || !g->a || !g->b) return BALLOON_ENOMEM;
  int D = 0;
  for (int k = 0; k < C; k++) {
    if (piece_points(N, cut[k + 1] - cut[k], l0) <= GRID_SPLIT_ABOVE) {
      D = equal_parts(g, D, cut[k], cut[k + 1], piece_points(N, cut[k + 1] - cut[k], l0), 1);
      continue;
    }
    double from = cut[k];
    for (int q = 0; q <= cuts->soft_n; q++) {
      const double to = q < cuts->soft_n ? cuts->soft_s[q] : cut[k + 1];
      if (q < cuts->soft_n && !(to - from > 1e-6 * l0 && cut[k + 1] - to > 1e-6 * l0)) continue;
      int n = piece_points(N, to - from, l0);
      if (n < floor_at(GRID_SOFT_MIN_POINTS, N)) n = floor_at(GRID_SOFT_MIN_POINTS, N);
      D = equal_parts(g, D, from, to, n, (n + GRID_SUBDOMAIN_POINTS - 1) / GRID_SUBDOMAIN_POINTS);
      from = to;
    }
  }
  g->D = D;
  int nl = 1, ng = 0;
  for (int k = 0; k < D; k++) {
    if (g->N[k] < floor_at(8, N)) g->N[k] = floor_at(8, N);
    g->first_l[k] = nl - 1;
    g->first_g[k] = ng;
    nl += g->N[k];
    ng += g->N[k];
  }
  g->nl = nl;
  g->ng = ng;
  g->s_l = malloc(sizeof(double) * (size_t)nl);
  g->s_g = malloc(sizeof(double) * (size_t)ng);
  g->lob = malloc(sizeof(lin_point) * (size_t)nl);
  g->gau = malloc(sizeof(lin_point) * (size_t)ng);
  const int np = nl + ng;
  double *s = malloc(sizeof(double) * (size_t)np);
  int *is_gauss = malloc(sizeof(int) * 2 * (size_t)np), *index = is_gauss ? is_gauss + np : NULL;
  int rc = BALLOON_ENOMEM;
  if (g->s_l && g->s_g && g->lob && g->gau && s && is_gauss) {
    /* the merged list, in s: L0, G0, L1, G1, …, G_{N−1}, L_N per subdomain */
    int i = 0;
    g->s_l[0] = 0.0;
    s[i] = 0.0;
    is_gauss[i] = 0;
    index[i++] = 0;
    for (int k = 0; k < D; k++) {
      const int Nk = g->N[k];
      const double a = g->a[k], len = g->b[k] - g->a[k];
      for (int j = 0; j < Nk; j++) {
        const int gi = g->first_g[k] + j, li = g->first_l[k] + j + 1;
        g->s_g[gi] = a + 0.5 * len * (1.0 - gauss_x(Nk, j));
        g->s_l[li] = j + 1 == Nk ? g->b[k] : a + 0.5 * len * (1.0 - lobatto_x(Nk, j + 1));
        s[i] = g->s_g[gi];
        is_gauss[i] = 1;
        index[i++] = gi;
        s[i] = g->s_l[li];
        is_gauss[i] = 0;
        index[i++] = li;
      }
    }
    filling f = {.g = g, .is_gauss = is_gauss, .index = index, .filled = 0};
    lin_ctx_init(&f.lin, m, shot->pe);
    /* from the cuts' shot's steps; without them (the quadrature method), by a shot landing on each */
    if (cuts->dense && cuts->dense->nsteps > 0 && !cuts->dense->failed) {
      rc = BALLOON_OK;
      for (int q = 0; q < np && rc == BALLOON_OK; q++) {
        balloon_sample smp = {.s = s[q], .kind = BALLOON_SAMPLE_GRID};
        rc = shot_dense_at(cuts->dense, s[q], smp.r, smp.T);
        if (rc == BALLOON_OK) rc = on_point(&f, &smp);
      }
    } else {
      rc = balloon_shoot_at(sh, shot, np, s, on_point, &f);
    }
    if (rc == BALLOON_OK && f.filled != np) rc = BALLOON_EINTEGRATE;
    /* the tension change is needed at the Gauss points: a finite slope there */
    for (int k = 0; rc == BALLOON_OK && k < ng; k++)
      if (!(g->gau[k].dlam > 0.0)) rc = BALLOON_EINVAL;
  }
  free(s);
  free(is_gauss);
  return rc;
}

/* ---- the discrete operator -------------------------------------------------- */

/* Rows: the Lagrange interpolant through (x_j, w_j) evaluated (or, with
 * deriv, differentiated) at the targets y_i; (ny × nx), column-major. */
static void bary(int nx, const double *x, const double *w, int ny, const double *y, int deriv, double *M)
{
  for (int i = 0; i < ny; i++) {
    double den = 0.0, S = 0.0;
    for (int j = 0; j < nx; j++) {
      den += w[j] / (y[i] - x[j]);
      S += 1.0 / (y[i] - x[j]);
    }
    for (int j = 0; j < nx; j++) {
      const double L = w[j] / (y[i] - x[j]) / den;
      M[i + (size_t)ny * j] = deriv ? L * (S - 1.0 / (y[i] - x[j])) : L;
    }
  }
}

void discrete_free(discrete *d)
{
  free(d->node);
  free(d->Gp);
  free(d->inode);
  free(d->R);
  free(d->first);
  free(d->Kf);
  free(d->K);
  memset(d, 0, sizeof *d);
}

int discrete_condense(discrete *d)
{
  if (d->K) return BALLOON_OK;
  const int m = d->m, mi = d->mi, M = m + mi;
  d->K = malloc(sizeof(double) * (size_t)(m > 0 ? m : 1) * (m > 0 ? m : 1));
  if (!d->K) return BALLOON_ENOMEM;
  /* K = K_bb + K_bi R */
  for (int c = 0; c < m; c++)
    for (int r = 0; r < m; r++) {
      double sum = 0.0;
      for (int q = 0; q < mi; q++) sum += d->Kf[r + (size_t)M * (m + q)] * d->R[q + (size_t)mi * c];
      d->K[r + (size_t)m * c] = d->Kf[r + (size_t)M * c] + sum;
    }
  return BALLOON_OK;
}

/* (AVX2 where the machine has it, chosen when the program loads: the
 * sums are the same products added in the same order either way) */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
int discretise(const grid *g, discrete *d)
{
  memset(d, 0, sizeof *d);
  const int nl = g->nl;
  /* each Lobatto point's role: −1 an end, else its unknown point (the
   * subdomains' inside first, the interfaces after) */
  int *role = malloc(sizeof(int) * (size_t)nl);
  if (!role) return BALLOON_ENOMEM;
  const int nb = nl - 1 - g->D, ni = g->D - 1, nu = nb + ni, M = 3 * nu;
  d->m = 3 * nb;
  d->mi = 3 * ni;
  d->node = malloc(sizeof(int) * (size_t)(nb > 0 ? nb : 1));
  d->inode = malloc(sizeof(int) * (size_t)(ni > 0 ? ni : 1));
  d->Gp = malloc(sizeof(double) * 9 * (size_t)(nb > 0 ? nb : 1));
  double *Kf = calloc((size_t)M * M, sizeof(double));
  int maxN = 0;
  for (int k = 0; k < g->D; k++) maxN = g->N[k] > maxN ? g->N[k] : maxN;
  const int ml = maxN + 1;
  double *xl = malloc(sizeof(double) * 4 * (size_t)ml), *DLG = malloc(sizeof(double) * (size_t)ml * ml);
  double *DGL = malloc(sizeof(double) * (size_t)ml * ml), *IGL = malloc(sizeof(double) * (size_t)ml * ml);
  double *W = malloc(sizeof(double) * 9 * (size_t)ml), *A = malloc(sizeof(double) * 9 * (size_t)ml);
  double *DLGt = malloc(sizeof(double) * (size_t)ml * ml), *WD = malloc(sizeof(double) * 9 * (size_t)ml);
  int rc = BALLOON_ENOMEM;
  if (!d->node || !d->inode || !d->Gp || !Kf || !xl || !DLG || !DGL || !IGL || !W || !A || !DLGt || !WD) goto done;
  {
    int ib = 0, ii = nb;
    for (int j = 0; j < nl; j++) role[j] = -1;
    for (int k = 0; k < g->D; k++) {
      for (int j = 1; j < g->N[k]; j++) {
        const int gj = g->first_l[k] + j;
        d->node[ib] = gj;
        role[gj] = ib++;
      }
      if (k + 1 < g->D) {
        const int gj = g->first_l[k] + g->N[k];
        d->inode[ii - nb] = gj;
        role[gj] = ii++;
      }
    }
  }
  for (int k = 0; k < g->D; k++) {
    const int N = g->N[k], n1 = N + 1;
    double *wl = xl + ml, *xg = wl + ml, *wg = xg + ml;
    for (int j = 0; j < n1; j++) {
      xl[j] = lobatto_x(N, j);
      wl[j] = ((j % 2) ? -1.0 : 1.0) * ((j == 0 || j == N) ? 0.5 : 1.0);
    }
    for (int j = 0; j < N; j++) {
      xg[j] = gauss_x(N, j);
      wg[j] = ((j % 2) ? -1.0 : 1.0) * sin(pi * (2 * j + 1) / (2.0 * N));
    }
    bary(n1, xl, wl, N, xg, 1, DLG);   /* N × n1 */
    bary(N, xg, wg, n1, xl, 1, DGL);   /* n1 × N */
    bary(N, xg, wg, n1, xl, 0, IGL);   /* n1 × N */
    const double ds = -2.0 / (g->b[k] - g->a[k]);   /* d/ds = −(2/len) d/dx */
    for (size_t e = 0; e < (size_t)N * n1; e++) {
      DLG[e] *= ds;
      DGL[e] *= ds;
    }
    for (int j = 0; j < N; j++)
      for (int jl = 0; jl < n1; jl++) DLGt[jl + (size_t)n1 * j] = DLG[j + (size_t)N * jl];
    /* A at the subdomain's Gauss points: g (I − t tᵀ) + (1/∂λ/∂p) t tᵀ */
    for (int j = 0; j < N; j++) {
      const lin_point *p = &g->gau[g->first_g[k] + j];
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++)
          A[9 * j + a + 3 * c] = (a == c ? p->g : 0.0) + (1.0 / p->dlam - p->g) * p->t[a] * p->t[c];
    }
    for (int i = 0; i < n1; i++) {
      const int gi = g->first_l[k] + i, row = role[gi];
      if (row < 0) continue;                        /* an end of the string */
      const int inside = i > 0 && i < N;
      const double sign = inside || i == N ? 1.0 : -1.0;   /* interface: left's q − right's q */
      const lin_point *p = &g->lob[gi];
      /* W_ig: the row's weight on q_g (q_g = A_g (D_LG φ)_g) */
      for (int j = 0; j < N; j++) {
        const double *Aj = A + 9 * j;
        for (int a = 0; a < 3; a++)
          for (int c = 0; c < 3; c++) {
            double w;
            if (inside) {
              double JA = 0.0;
              for (int b = 0; b < 3; b++) JA += p->Jtt[a + 3 * b] * Aj[b + 3 * c];
              w = DGL[i + (size_t)n1 * j] * Aj[a + 3 * c] - IGL[i + (size_t)n1 * j] * JA;
            } else {
              w = sign * IGL[i + (size_t)n1 * j] * Aj[a + 3 * c];
            }
            W[9 * j + a + 3 * c] = w;
          }
      }
      /* the row's blocks Σ_j W_j D_LG(j, jl): nine rows of Wᵀ D_LG, summed
       * along contiguous rows of D_LG's transpose */
      memset(WD, 0, sizeof(double) * 9 * (size_t)n1);
      for (int j = 0; j < N; j++) {
        const double *Wj = W + 9 * j, *Dj = DLGt + (size_t)n1 * j;
        for (int e = 0; e < 9; e++) {
          const double w = Wj[e];
          double *out = WD + (size_t)n1 * e;
          for (int jl = 0; jl < n1; jl++) out[jl] += w * Dj[jl];
        }
      }
      for (int jl = 0; jl < n1; jl++) {
        const int col = role[g->first_l[k] + jl];
        if (col < 0) continue;
        for (int a = 0; a < 3; a++)
          for (int c = 0; c < 3; c++) Kf[(3 * row + a) + (size_t)M * (3 * col + c)] += WD[(size_t)n1 * (a + 3 * c) + jl];
      }
      if (inside) {
        for (int a = 0; a < 3; a++)
          for (int c = 0; c < 3; c++) Kf[(3 * row + a) + (size_t)M * (3 * row + c)] -= p->Jtr[a + 3 * c];
        static const double G[9] = {0, 2, 0, -2, 0, 0, 0, 0, 0};   /* G u = 2 (−u_y, u_x, 0), column-major */
        for (int e = 0; e < 9; e++) d->Gp[9 * row + e] = G[e] + p->C1[e];
      }
    }
  }
  /* the interfaces' φ: R = −K_ii⁻¹ K_ib */
  const int m = d->m, mi = d->mi;
  d->Kf = Kf;
  Kf = NULL;
  d->D = g->D;
  d->first = malloc(sizeof(int) * (size_t)(g->D + 1));
  d->R = malloc(sizeof(double) * (size_t)(mi > 0 ? mi : 1) * (m > 0 ? m : 1));
  if (!d->first || !d->R) goto done;
  d->first[0] = 0;
  for (int k = 0; k < g->D; k++) d->first[k + 1] = d->first[k] + 3 * (g->N[k] - 1);
  rc = BALLOON_OK;
  if (mi > 0) {
    double *Kii = malloc(sizeof(double) * (size_t)mi * mi);
    int *piv = malloc(sizeof(int) * (size_t)mi), info = 0;
    if (!Kii || !piv) {
      free(Kii);
      free(piv);
      rc = BALLOON_ENOMEM;
      goto done;
    }
    for (int c = 0; c < mi; c++)
      for (int r = 0; r < mi; r++) Kii[r + (size_t)mi * c] = d->Kf[(m + r) + (size_t)M * (m + c)];
    for (int c = 0; c < m; c++)
      for (int r = 0; r < mi; r++) d->R[r + (size_t)mi * c] = -d->Kf[(m + r) + (size_t)M * c];
    dgetrf_(&mi, &mi, Kii, &mi, piv, &info);
    if (info == 0) dgetrs_("N", &mi, &m, Kii, &mi, piv, d->R, &mi, &info);
    if (info != 0) rc = BALLOON_ENOCONV;
    free(Kii);
    free(piv);
  }
done:
  free(role);
  free(Kf);
  free(xl);
  free(DLG);
  free(DGL);
  free(IGL);
  free(W);
  free(A);
  free(DLGt);
  free(WD);
  return rc;
}

void discrete_expand(const discrete *d, const grid *g, const double complex *phi_b, double complex *phi)
{
  for (int j = 0; j < 3 * g->nl; j++) phi[j] = 0.0;
  const int nb = d->m / 3, ni = d->mi / 3;
  for (int q = 0; q < nb; q++)
    for (int a = 0; a < 3; a++) phi[3 * d->node[q] + a] = phi_b[3 * q + a];
  for (int q = 0; q < ni; q++)
    for (int a = 0; a < 3; a++) {
      double complex sum = 0.0;
      for (int c = 0; c < d->m; c++) sum += d->R[(3 * q + a) + (size_t)d->mi * c] * phi_b[c];
      phi[3 * d->inode[q] + a] = sum;
    }
}
