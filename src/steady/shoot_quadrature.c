/* shoot_quadrature.c — drag-free shots by quadrature of the first integral
 * (docs/model.md, "Drag-free balloons by quadrature").
 *
 * Without drag the balloon is planar, T_z = −p_e cos α is constant and
 * the first integral fixes the tension by the distance from the axis:
 *   I(p) = ∫_p^{p_e} λ(q) dq = x²/2,      T_x² = p² − T_z².
 * With p_z = |T_z| and Δ = p_e − p_z, the phase θ along the string,
 *   p = p_z + Δ cos²θ,   x = √(2Λ̄Δ) sin θ,   T_x = √(Δ(p + p_z)) cos θ,
 * Λ̄ = I(p)/(p_e − p) the mean stretch over [p, p_e], takes the string
 * from the fixed eyelet (θ = 0) out to its widest point (θ = π/2),
 * through the axis (θ = π), and so on; in it
 *   ds/dθ = √2 p/√((p + p_z) Λ̄),   dz/dθ = √2 λ T_z/√((p + p_z) Λ̄),
 * smooth functions of cos²θ: no square-root end point, the same integral
 * in every quarter loop.  Each is interpolated on Chebyshev–Lobatto points
 * of the quarter [0, π/2] (split where p crosses the kink p_Λ of a fixed
 * Λ), the nodes doubled until the coefficients' tail is below the
 * tolerance; s(θ) and z(θ) are its exact antiderivatives, and the end of
 * the string is the θ where s = l0.
 *
 * Every quantity is a dual number: its value and its derivatives by p_e,
 * α, γ, b, Λ and θ, carried through the material law (balloon_stretch_of's
 * derivatives, Λ = λ_e's dependence on p_e and γ) and the quadrature, so
 * the end state's derivatives are those of the computed map itself (exact
 * to round-off), as the continuation's Newton needs.
 *
 * Λ̄: for the virgin law in closed form, without cancellation,
 *   Λ̄ = λ_e − (3/γ) δ λ⁴ (1/2 + 1/(λ² λ_e)) / D²,   D = λ² + (λ_e + λ)/λ_e²,
 * δ = p_e − p; with softening (or ∂/∂b asked for) by Gauss–Legendre over
 * q ∈ [p, p_e], split at a fixed Λ's p_Λ, and in τ with q = p_Λ − (p_Λ −
 * p)τ² below a kink (with Λ = λ_e, p_e itself), where λ is smooth in
 * √(p_Λ − q), not in q. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "shoot_quadrature.h"

static const double pi = 3.14159265358979323846;

/* ---- dual numbers ----------------------------------------------------------- */

enum { D_PE, D_ALPHA, D_GAMMA, D_B, D_LAMBDA, D_THETA, ND };

typedef struct {
  double v, d[ND];
} qd;

static inline qd qd_c(double v)
{
  qd r = {v, {0.0}};
  return r;
}

static inline qd qd_var(double v, int k)
{
  qd r = qd_c(v);
  r.d[k] = 1.0;
  return r;
}

static inline qd qd_add(qd a, qd b)
{
  a.v += b.v;
  for (int i = 0; i < ND; i++) a.d[i] += b.d[i];
  return a;
}

static inline qd qd_sub(qd a, qd b)
{
  a.v -= b.v;
  for (int i = 0; i < ND; i++) a.d[i] -= b.d[i];
  return a;
}

static inline qd qd_scale(qd a, double s)
{
  a.v *= s;
  for (int i = 0; i < ND; i++) a.d[i] *= s;
  return a;
}

static inline qd qd_mul(qd a, qd b)
{
  qd r;
  r.v = a.v * b.v;
  for (int i = 0; i < ND; i++) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}

static inline qd qd_div(qd a, qd b)
{
  qd r;
  const double inv = 1.0 / b.v;
  r.v = a.v * inv;
  for (int i = 0; i < ND; i++) r.d[i] = (a.d[i] - r.v * b.d[i]) * inv;
  return r;
}

/* f(a) with f' = df: the chain rule */
static inline qd qd_chain(qd a, double f, double df)
{
  qd r;
  r.v = f;
  for (int i = 0; i < ND; i++) r.d[i] = df * a.d[i];
  return r;
}

static inline qd qd_sqrt(qd a)
{
  const double r = sqrt(a.v);
  return qd_chain(a, r, r > 0.0 ? 0.5 / r : 0.0);
}

static inline qd qd_cos(qd a) { return qd_chain(a, cos(a.v), -sin(a.v)); }
static inline qd qd_sin(qd a) { return qd_chain(a, sin(a.v), cos(a.v)); }

/* Σ w_j f_j over duals */
static qd qd_dot(const double *w, const qd *f, int n)
{
  qd r = qd_c(0.0);
  for (int j = 0; j < n; j++) {
    r.v += w[j] * f[j].v;
    for (int i = 0; i < ND; i++) r.d[i] += w[j] * f[j].d[i];
  }
  return r;
}

/* a dual of value v whose derivatives are Σ a_k x_k' (the chain rule with
 * the partials a_k worked out by hand: fewer operations than the general
 * ones above, where every node of the quadrature pays them) */
static inline qd qd_lin1(double v, double a, const qd *x)
{
  qd r;
  r.v = v;
  for (int i = 0; i < ND; i++) r.d[i] = a * x->d[i];
  return r;
}

static inline qd qd_lin2(double v, double a, const qd *x, double b, const qd *y)
{
  qd r;
  r.v = v;
  for (int i = 0; i < ND; i++) r.d[i] = a * x->d[i] + b * y->d[i];
  return r;
}

static inline qd qd_lin3(double v, double a, const qd *x, double b, const qd *y, double c, const qd *z)
{
  qd r;
  r.v = v;
  for (int i = 0; i < ND; i++) r.d[i] = a * x->d[i] + b * y->d[i] + c * z->d[i];
  return r;
}

static inline qd qd_lin4(double v, double a, const qd *x, double b, const qd *y, double c, const qd *z, double e,
                         const qd *w)
{
  qd r;
  r.v = v;
  for (int i = 0; i < ND; i++) r.d[i] = a * x->d[i] + b * y->d[i] + c * z->d[i] + e * w->d[i];
  return r;
}

/* ---- the shot's quantities ---------------------------------------------------- */

enum { NMAX = 128, GMAX = 68, NPIECE = 2 };
enum { G_S, G_Z, G_L, NG };   /* the integrands: ds/dθ, dz/dθ, dl1/dθ = λ ds/dθ */

/* One interval of the quarter loop [0, π/2] in θ: its Chebyshev–Lobatto
 * samples θ_j = a + (b − a)(1 + t_j)/2, t_j = cos(jπ/n), j = 0..n. */
typedef struct {
  qd a, b;
  int n;
  qd f[NG][NMAX + 1];
  double c[NG][NMAX + 2];    /* the values' Chebyshev coefficients */
  double C[NG][NMAX + 3];    /* their antiderivative's, from t = −1 */
  bool have_c[NG];           /* (made on first use but for s's) */
  qd total[NG];              /* ∫_a^b */
} piece;

/* cos(kπ/n), k = 0..2n − 1: a table for each power of two n = 2..NMAX
 * (the adaptive counts), made on first use, and one for another n */
enum { NPOW = 7 };   /* 2, 4, …, 128 */
typedef struct {
  double pow2[NPOW][2 * NMAX];
  double sinq[NPOW][NMAX + 1], cosq[NPOW][NMAX + 1];   /* at θ_j = (π/4)(1 + cos(jπ/n)) */
  double *dct[NPOW];        /* (n + 1)², row k: the coefficient c_k's weights on f_j */
  double *cc[NPOW];         /* n + 1: Clenshaw–Curtis, ∫_{−1}^{1} of the interpolant = Σ cc_j f_j */
  int have[NPOW];
  int n;                    /* another n (a fixed --quadrature-nodes): its tables */
  double c[2 * NMAX];
  double *dct_n, *cc_n;
} cos_table;

static const double *cos_of(cos_table *t, int n)
{
  for (int e = 0; e < NPOW; e++)
    if (n == 2 << e) {
      if (!t->have[e]) {
        for (int k = 0; k < 2 * n; k++) t->pow2[e][k] = cos(pi * k / n);
        for (int j = 0; j <= n; j++) {
          t->sinq[e][j] = sin(0.25 * pi * (1.0 + t->pow2[e][j]));
          t->cosq[e][j] = cos(0.25 * pi * (1.0 + t->pow2[e][j]));
        }
        t->have[e] = 1;
      }
      return t->pow2[e];
    }
  if (t->n != n) {
    for (int k = 0; k < 2 * n; k++) t->c[k] = cos(pi * k / n);
    t->n = n;
    free(t->dct_n);
    free(t->cc_n);
    t->dct_n = t->cc_n = NULL;
  }
  return t->c;
}

/* the slots of n's matrix and weights: a power of two's, or the other n's
 * (emptied when that n changes) */
static void slots_of(cos_table *t, int n, double ***dct, double ***cc)
{
  for (int e = 0; e < NPOW; e++)
    if (n == 2 << e) {
      *dct = &t->dct[e];
      *cc = &t->cc[e];
      return;
    }
  cos_of(t, n);   /* (t->n becomes n) */
  *dct = &t->dct_n;
  *cc = &t->cc_n;
}

/* The matrix of c = M f (coefficients below): c_k = (2/n) κ_k Σ_j ν_j f_j
 * cos(jkπ/n), κ, ν = ½ at the ends; made on first use, NULL without memory */
static const double *dct_of(cos_table *t, int n)
{
  double **dct, **cc;
  slots_of(t, n, &dct, &cc);
  if (!*dct) {
    const double *cosn = cos_of(t, n);
    double *M = malloc(sizeof(double) * (size_t)(n + 1) * (n + 1));
    if (!M) return NULL;
    for (int k = 0; k <= n; k++)
      for (int j = 0; j <= n; j++)
        M[(size_t)k * (n + 1) + j] = (k == 0 || k == n ? 1.0 : 2.0) * (j == 0 || j == n ? 0.5 : 1.0) / n
                                   * cosn[(j * k) % (2 * n)];
    *dct = M;
  }
  return *dct;
}

struct balloon_quadrature {
  int nodes;                 /* fixed Chebyshev intervals per piece (0: adaptive) */
  /* Gauss–Legendre on [0, 1] for Λ̄ */
  int m;
  double tau[GMAX], w[GMAX];
  /* the shot */
  const balloon_model *model;
  balloon_material mat;
  int general;               /* Λ̄ by Gauss in q, else the virgin closed form */
  int kink;                  /* a fixed Λ whose p_Λ lies inside (p_z, p_e) */
  qd gamma, b, Lambda, pLambda;
  qd pe, Tz, pz, Delta, rootDelta, lambda_e;
  qd upper;                  /* ∫_{p_Λ}^{p_e} λ dq when kink */
  double guess;              /* the last λ: a warm start for λ(p) */
  double tol;
  int npiece;
  piece pc[NPIECE];
  long evals;
  bool want_l1;              /* the deformed length's integrand too (sampled shots) */
  cos_table cosn;
  /* the last weights of integral_weights and what they were for */
  int w_n;
  double w_t, wt[NMAX + 1];
};

balloon_quadrature *quadrature_create(int nodes)
{
  balloon_quadrature *q = calloc(1, sizeof *q);
  if (q) q->nodes = nodes;
  return q;
}

void quadrature_free(balloon_quadrature *q)
{
  if (!q) return;
  for (int e = 0; e < NPOW; e++) {
    free(q->cosn.dct[e]);
    free(q->cosn.cc[e]);
  }
  free(q->cosn.dct_n);
  free(q->cosn.cc_n);
  free(q);
}

/* P_m(x) and P_m'(x) by the three-term recurrence */
static double legendre(int m, double x, double *dp)
{
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= m; k++) {
    const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  *dp = m * (x * p1 - p0) / (x * x - 1.0);
  return p1;
}

/* Gauss–Legendre nodes and weights on [0, 1], m of them, by Newton on P_m. */
static void gauss_legendre(int m, double *tau, double *w)
{
  for (int i = 0; i < (m + 1) / 2; i++) {
    double x = cos(pi * (i + 0.75) / (m + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; it++) {
      const double step = legendre(m, x, &dp) / dp;
      x -= step;
      if (fabs(step) < 1e-16) break;
    }
    legendre(m, x, &dp);   /* P_m' at the node itself */
    const double wi = 1.0 / ((1.0 - x * x) * dp * dp);   /* 2/(…) on [−1, 1], halved */
    tau[i] = 0.5 * (1.0 - x);
    tau[m - 1 - i] = 0.5 * (1.0 + x);
    w[i] = w[m - 1 - i] = wi;
  }
}

/* λ(p) as a dual: the law's derivatives at fixed p times the parameters' */
static int stretch(balloon_quadrature *Q, qd p, qd *out)
{
  balloon_stretch st;
  const int rc = balloon_stretch_of(&Q->mat, p.v, Q->guess, &st);
  if (rc != BALLOON_OK) return rc;
  Q->guess = st.lambda;
  Q->evals++;
  out->v = st.lambda;
  for (int i = 0; i < ND; i++)
    out->d[i] = st.dp * p.d[i] + st.dgamma * Q->gamma.d[i] + st.db * Q->b.d[i] + st.dLambda * Q->Lambda.d[i];
  return BALLOON_OK;
}

/* The mean of λ over [lo, hi]: Σ ω_i λ(lo + (hi − lo) τ_i); with the law's
 * kink at hi (the softened side below p_Λ, where λ = Λ − w² and w is
 * smooth in √(p_Λ − q), not in q), in q = hi − (hi − lo) τ²:
 * Σ ω_i 2τ_i λ(hi − (hi − lo) τ_i²) */
static int mean_over(balloon_quadrature *Q, qd lo, qd hi, bool kink_at_hi, qd *out)
{
  const qd span = qd_sub(hi, lo);
  *out = qd_c(0.0);
  for (int i = 0; i < Q->m; i++) {
    qd l;
    const double t = Q->tau[i];
    const qd q = kink_at_hi ? qd_sub(hi, qd_scale(span, t * t)) : qd_add(lo, qd_scale(span, t));
    const int rc = stretch(Q, q, &l);
    if (rc != BALLOON_OK) return rc;
    *out = qd_add(*out, qd_scale(l, kink_at_hi ? 2.0 * t * Q->w[i] : Q->w[i]));
  }
  return BALLOON_OK;
}

/* Λ̄ = (1/δ) ∫_p^{p_e} λ dq at p = p_e − δ, λ = λ(p) */
static int mean_stretch(balloon_quadrature *Q, qd p, qd delta, qd lambda, qd *out)
{
  if (!Q->general) {
    /* Λ̄ = L − δ K, K = (3/γ) λ⁴ B/D², B = 1/2 + 1/(λ² L), D = λ² + (L + λ)/L²,
     * L = λ_e; dK/K = −dγ/γ + 4 dλ/λ + dB/B − 2 dD/D */
    const double L = Q->lambda_e.v, l = lambda.v, g = Q->gamma.v, dl = delta.v, l2 = l * l, iL = 1.0 / L;
    const double e = 1.0 / (l2 * L), B = 0.5 + e, D = l2 + (L + l) * iL * iL, iD = 1.0 / D;
    const double K = 3.0 / g * l2 * l2 * B * iD * iD;
    const double dB_dl = -2.0 * e / l, dB_dL = -e * iL;            /* ∂B/∂λ, ∂B/∂L */
    const double dD_dl = 2.0 * l + iL * iL, dD_dL = iL * iL - 2.0 * (L + l) * iL * iL * iL;
    const double rl = 4.0 / l + dB_dl / B - 2.0 * dD_dl * iD;       /* ∂ ln K/∂λ */
    const double rL = dB_dL / B - 2.0 * dD_dL * iD;                 /* ∂ ln K/∂L */
    *out = qd_lin4(L - dl * K, 1.0 - dl * K * rL, &Q->lambda_e, -dl * K * rl, &lambda, dl * K / g, &Q->gamma, -K,
                   &delta);
    return BALLOON_OK;
  }
  if (Q->kink && p.v < Q->pLambda.v) {
    /* [p, p_Λ] softened, [p_Λ, p_e] virgin: each smooth */
    qd lower;
    const int rc = mean_over(Q, p, Q->pLambda, true, &lower);
    if (rc != BALLOON_OK) return rc;
    *out = qd_div(qd_add(qd_mul(lower, qd_sub(Q->pLambda, p)), Q->upper), delta);
    return BALLOON_OK;
  }
  if (delta.v == 0.0) {
    *out = lambda;
    return BALLOON_OK;
  }
  /* Λ = λ_e: the kink at p_e */
  return mean_over(Q, p, Q->pe, Q->model->lambda_mode == BALLOON_LAMBDA_EYELET, out);
}

/* The integrands and the state at phase θ. */
typedef struct {
  qd f[NG];
  qd x, Tx, p, lambda;
} node;

static int node_at_sc(balloon_quadrature *Q, qd theta, double s, double c, node *out)
{
  const double Dv = Q->Delta.v, c2 = c * c, s2 = s * s;
  /* p = p_z + Δ cos²θ, δ = p_e − p = Δ sin²θ */
  const qd p = qd_lin3(Q->pz.v + Dv * c2, 1.0, &Q->pz, c2, &Q->Delta, -2.0 * Dv * c * s, &theta);
  const qd delta = qd_lin2(Dv * s2, s2, &Q->Delta, 2.0 * Dv * s * c, &theta);
  qd lambda, mean;
  int rc = stretch(Q, p, &lambda);
  if (rc == BALLOON_OK) rc = mean_stretch(Q, p, delta, lambda, &mean);
  if (rc != BALLOON_OK) return rc;
  const qd w = qd_add(p, Q->pz);
  if (!(w.v > 0.0) || !(mean.v > 0.0)) return BALLOON_ESLACK;
  /* root = √(2/((p + p_z) Λ̄)) */
  const double rv = sqrt(2.0 / (w.v * mean.v));
  const qd root = qd_lin2(rv, -0.5 * rv / w.v, &w, -0.5 * rv / mean.v, &mean);
  const double l = lambda.v, Tz = Q->Tz.v, fs = p.v * rv;
  out->f[G_S] = qd_lin2(fs, rv, &p, p.v, &root);
  out->f[G_Z] = qd_lin3(l * Tz * rv, Tz * rv, &lambda, l * rv, &Q->Tz, l * Tz, &root);
  out->f[G_L] = qd_lin2(l * fs, fs, &lambda, l, &out->f[G_S]);
  /* x = √(2Λ̄) √Δ sin θ, T_x = √Δ √(p + p_z) cos θ */
  const double m2 = sqrt(2.0 * mean.v), rd = Q->rootDelta.v, sw = sqrt(w.v);
  const qd m2d = qd_lin1(m2, 1.0 / m2, &mean), swd = qd_lin1(sw, 0.5 / sw, &w);
  out->x = qd_lin3(m2 * rd * s, rd * s, &m2d, m2 * s, &Q->rootDelta, m2 * rd * c, &theta);
  out->Tx = qd_lin3(rd * sw * c, sw * c, &Q->rootDelta, rd * c, &swd, -rd * sw * s, &theta);
  out->p = p;
  out->lambda = lambda;
  return BALLOON_OK;
}

static int node_at(balloon_quadrature *Q, qd theta, node *out)
{
  return node_at_sc(Q, theta, sin(theta.v), cos(theta.v), out);
}

/* ---- Chebyshev interpolation on a piece ----------------------------------------- */

/* the node θ_j of a piece of n intervals */
static qd piece_node(const piece *P, int j, const double *cosn)
{
  const double t = cosn[j];
  return qd_add(P->a, qd_scale(qd_sub(P->b, P->a), 0.5 * (1.0 + t)));
}

/* the values' coefficients, f ≈ Σ c_k T_k(t): c = M f (dct_of) */
static int coefficients(const qd *f, int n, cos_table *table, double *c)
{
  const double *M = dct_of(table, n);
  if (!M) return BALLOON_ENOMEM;
  double v[NMAX + 1];
  for (int j = 0; j <= n; j++) v[j] = f[j].v;
  for (int k = 0; k <= n; k++) {
    const double *row = M + (size_t)k * (n + 1);
    double sum = 0.0;
    for (int j = 0; j <= n; j++) sum += row[j] * v[j];
    c[k] = sum;
  }
  c[n + 1] = 0.0;
  return BALLOON_OK;
}

/* Σ c_k T_k(t) (Clenshaw) */
static double cheb_value(const double *c, int n, double t)
{
  double b1 = 0.0, b2 = 0.0;
  for (int k = n; k >= 1; k--) {
    const double b0 = c[k] + 2.0 * t * b1 - b2;
    b2 = b1;
    b1 = b0;
  }
  return c[0] + t * b1 - b2;
}

/* ∫_{−1}^{t} Σ c_k T_k = Σ C_k T_k (n + 2 of them): C_1 = c_0 − c_2/2,
 * C_k = (c_{k−1} − c_{k+1})/(2k), C_0 making it vanish at −1 */
static void cheb_antiderivative(const double *c, int n, double *C)
{
  C[1] = c[0] - 0.5 * (n >= 2 ? c[2] : 0.0);
  for (int k = 2; k <= n + 1; k++) C[k] = ((k - 1 <= n ? c[k - 1] : 0.0) - (k + 1 <= n ? c[k + 1] : 0.0)) / (2.0 * k);
  double at_minus = 0.0;
  for (int k = 1; k <= n + 1; k++) at_minus += (k % 2 ? -1.0 : 1.0) * C[k];
  C[0] = -at_minus;
}

/* weights w_j with ∫_{−1}^{t} of the interpolant = Σ w_j f_j (the
 * transposes of the two maps above) */
static int integral_weights(int n, cos_table *table, double t, double *w)
{
  double T[NMAX + 3], h[NMAX + 3], e[NMAX + 2];
  T[0] = 1.0;
  T[1] = t;
  for (int k = 2; k <= n + 1; k++) T[k] = 2.0 * t * T[k - 1] - T[k - 2];
  for (int k = 1; k <= n + 1; k++) h[k] = T[k] - (k % 2 ? -1.0 : 1.0);
  /* e_j = ∂F/∂c_j */
  for (int j = 0; j <= n; j++) {
    double v = 0.0;
    if (j == 0) v = h[1];
    else {
      v = h[j + 1] / (2.0 * (j + 1));
      if (j == 2) v -= 0.5 * h[1];
      else if (j >= 3) v -= h[j - 1] / (2.0 * (j - 1));
    }
    e[j] = v;
  }
  const double *M = dct_of(table, n);
  if (!M) return BALLOON_ENOMEM;
  for (int j = 0; j <= n; j++) w[j] = 0.0;   /* w = Mᵀ e */
  for (int k = 0; k <= n; k++) {
    const double *row = M + (size_t)k * (n + 1), ek = e[k];
    for (int j = 0; j <= n; j++) w[j] += ek * row[j];
  }
  return BALLOON_OK;
}

/* Clenshaw–Curtis weights, ∫_{−1}^{1} of the interpolant = Σ w_j f_j,
 * w_j = (2/n) ν_j Σ_{k even} κ_k cos(jkπ/n) 2/(1 − k²): made once per n,
 * NULL without memory */
static const double *cc_of(cos_table *table, int n)
{
  double **dct, **cc;
  slots_of(table, n, &dct, &cc);
  if (!*cc) {
    const double *cosn = cos_of(table, n);
    double *w = malloc(sizeof(double) * (size_t)(n + 1));
    if (!w) return NULL;
    for (int j = 0; j <= n; j++) {
      const double nu = j == 0 || j == n ? 0.5 : 1.0;
      double sum = 0.0;
      for (int k = 0; k <= n; k += 2) {
        const double kappa = k == 0 || k == n ? 0.5 : 1.0;
        sum += kappa * cosn[(j * k) % (2 * n)] * 2.0 / (1.0 - (double)k * k);
      }
      w[j] = 2.0 * nu * sum / n;
    }
    *cc = w;
  }
  return *cc;
}

/* the coefficients' tail, |c_n| and |c_{n−1}| (each O(n)), relative to the
 * largest sample (|c_k| ≤ 2 max |f|) */
static double tail(const qd *f, int n, const double *cosn)
{
  double big = 0.0, last = 0.5 * (f[0].v + (n % 2 ? -f[n].v : f[n].v)), next = 0.5 * (f[0].v - (n % 2 ? -f[n].v : f[n].v));
  for (int j = 0; j <= n; j++) big = fmax(big, fabs(f[j].v));
  for (int j = 1, a = n, b = n - 1; j < n; j++) {
    last += f[j].v * cosn[a];
    next += f[j].v * cosn[b];
    if ((a += n) >= 2 * n) a -= 2 * n;
    if ((b += n - 1) >= 2 * n) b -= 2 * n;
  }
  return big > 0.0 ? fmax(fabs(last), 2.0 * fabs(next)) / n / big : 0.0;
}

/* Sample a piece, doubling its intervals until the tails are below the
 * tolerance (or at the fixed count). */
static int piece_fill(balloon_quadrature *Q, piece *P)
{
  /* 8 intervals reach 1e-7 on the paper's balloons, 16 about 1e-14 on
   * the ordinary ones: below 1e-9 start at 16 */
  int n = Q->nodes > 0 ? Q->nodes : Q->tol < 1e-9 ? 16 : 8, have = 0;
  for (;;) {
    /* new nodes: all of them, or the odd ones after a doubling */
    const double *cosn = cos_of(&Q->cosn, n);
    /* the whole quarter: its nodes' sines and cosines from the table */
    int e = -1;
    if (Q->npiece == 1)
      for (int k = 0; k < NPOW; k++)
        if (n == 2 << k) e = k;
    for (int j = 0; j <= n; j++) {
      if (have && j % 2 == 0) continue;
      node nd;
      const qd theta = piece_node(P, j, cosn);
      const int rc = e >= 0 ? node_at_sc(Q, theta, Q->cosn.sinq[e][j], Q->cosn.cosq[e][j], &nd) : node_at(Q, theta, &nd);
      if (rc != BALLOON_OK) return rc;
      for (int g = 0; g < NG; g++) P->f[g][j] = nd.f[g];
    }
    P->n = n;
    if (Q->nodes > 0) break;
    if (fmax(tail(P->f[G_S], n, cosn), tail(P->f[G_Z], n, cosn)) <= Q->tol) break;
    /* not resolved by NMAX intervals (a near-singular integrand: softening
     * with Λ = λ_e and b → 0, or a nearly slack widest point): a failed shot */
    if (2 * n > NMAX) return BALLOON_EINTEGRATE;
    /* spread the samples to the even places of 2n */
    for (int g = 0; g < NG; g++)
      for (int j = n; j >= 0; j--) P->f[g][2 * j] = P->f[g][j];
    n *= 2;
    have = 1;
  }
  const double *w = cc_of(&Q->cosn, n);
  if (!w || coefficients(P->f[G_S], n, &Q->cosn, P->c[G_S]) != BALLOON_OK) return BALLOON_ENOMEM;
  cheb_antiderivative(P->c[G_S], n, P->C[G_S]);
  P->have_c[G_S] = true;
  P->have_c[G_Z] = P->have_c[G_L] = false;
  const qd half = qd_scale(qd_sub(P->b, P->a), 0.5);
  for (int g = 0; g < (Q->want_l1 ? NG : G_L); g++) P->total[g] = qd_mul(half, qd_dot(w, P->f[g], n + 1));
  return BALLOON_OK;
}

/* g's coefficients on piece P */
static const double *coef(balloon_quadrature *Q, piece *P, int g)
{
  if (!P->have_c[g]) {
    (void)coefficients(P->f[g], P->n, &Q->cosn, P->c[g]);   /* (P->n's matrix made by piece_fill) */
    cheb_antiderivative(P->c[g], P->n, P->C[g]);
    P->have_c[g] = true;
  }
  return P->c[g];
}

/* the interpolant of g's samples at t: by its coefficients when they are
 * made, else barycentric on the Lobatto points (O(n) either way) */
static double interpolant(balloon_quadrature *Q, const piece *P, int g, double t)
{
  const int n = P->n;
  if (P->have_c[g]) return cheb_value(P->c[g], n, t);
  const double *cosn = cos_of(&Q->cosn, n);
  double num = 0.0, den = 0.0;
  for (int j = 0; j <= n; j++) {
    const double d = t - cosn[j];
    if (d == 0.0) return P->f[g][j].v;
    const double w = (j % 2 ? -1.0 : 1.0) * (j == 0 || j == n ? 0.5 : 1.0) / d;
    num += w * P->f[g][j].v;
    den += w;
  }
  return num / den;
}

/* the piece holding φ ∈ [0, π/2], and the integral of g up to its start */
static int piece_of(balloon_quadrature *Q, double phi)
{
  int i = 0;
  while (i + 1 < Q->npiece && phi > Q->pc[i].b.v) i++;
  return i;
}

/* ∫_0^φ of g over the quarter, φ ∈ [0, π/2]: the value */
static double quarter_value(balloon_quadrature *Q, int g, double phi)
{
  const int i = piece_of(Q, phi);
  double sum = 0.0;
  for (int k = 0; k < i; k++) sum += Q->pc[k].total[g].v;
  piece *P = &Q->pc[i];
  const double half = 0.5 * (P->b.v - P->a.v), t = (phi - P->a.v) / half - 1.0;
  coef(Q, P, g);
  return sum + half * cheb_value(P->C[g], P->n + 1, t);
}

/* g's integrand (its interpolant) at φ */
static double quarter_rate(balloon_quadrature *Q, int g, double phi)
{
  piece *P = &Q->pc[piece_of(Q, phi)];
  const double half = 0.5 * (P->b.v - P->a.v);
  return interpolant(Q, P, g, (phi - P->a.v) / half - 1.0);
}

/* the same as a dual in φ and the parameters */
static qd quarter_dual(balloon_quadrature *Q, int g, qd phi)
{
  const int i = piece_of(Q, phi.v);
  qd sum = qd_c(0.0);
  for (int k = 0; k < i; k++) sum = qd_add(sum, Q->pc[k].total[g]);
  piece *P = &Q->pc[i];
  const qd half = qd_scale(qd_sub(P->b, P->a), 0.5);
  const qd t = qd_sub(qd_div(qd_sub(phi, P->a), half), qd_c(1.0));
  if (Q->w_n != P->n || Q->w_t != t.v) {
    (void)integral_weights(P->n, &Q->cosn, t.v, Q->wt);   /* (its matrix made by piece_fill) */
    Q->w_n = P->n;
    Q->w_t = t.v;
  }
  qd F = qd_dot(Q->wt, P->f[g], P->n + 1);
  const double rate = interpolant(Q, P, g, t.v);   /* dF/dt */
  for (int k = 0; k < ND; k++) F.d[k] += rate * t.d[k];
  return qd_add(sum, qd_mul(half, F));
}

static qd quarter_total_dual(balloon_quadrature *Q, int g)
{
  qd sum = qd_c(0.0);
  for (int k = 0; k < Q->npiece; k++) sum = qd_add(sum, Q->pc[k].total[g]);
  return sum;
}

static double quarter_total(balloon_quadrature *Q, int g) { return quarter_total_dual(Q, g).v; }

/* ∫_0^θ of g, any θ ≥ 0: whole half loops (each twice the quarter), then
 * the quarter or its mirror (the integrands are even about π/2) */
static double global_value(balloon_quadrature *Q, int g, double theta)
{
  const double k = floor(theta / pi), phi = theta - k * pi, quarter = quarter_total(Q, g);
  const double base = 2.0 * k * quarter;
  return phi <= 0.5 * pi ? base + quarter_value(Q, g, phi) : base + 2.0 * quarter - quarter_value(Q, g, pi - phi);
}

static double global_rate(balloon_quadrature *Q, int g, double theta)
{
  const double phi = theta - floor(theta / pi) * pi;
  return quarter_rate(Q, g, phi <= 0.5 * pi ? phi : pi - phi);
}

static qd global_dual(balloon_quadrature *Q, int g, qd theta)
{
  const double k = floor(theta.v / pi);
  const qd phi = qd_sub(theta, qd_c(k * pi)), quarter = quarter_total_dual(Q, g);
  const qd base = qd_scale(quarter, 2.0 * k);
  if (phi.v <= 0.5 * pi) return qd_add(base, quarter_dual(Q, g, phi));
  return qd_sub(qd_add(base, qd_scale(quarter, 2.0)), quarter_dual(Q, g, qd_sub(qd_c(pi), phi)));
}

/* φ ∈ [0, π/2] with ∫_0^φ g = r (g monotone: its integrand of one sign):
 * Newton safeguarded by bisection */
static double quarter_solve(balloon_quadrature *Q, int g, double r)
{
  const double total = quarter_total(Q, g);
  double lo = 0.0, hi = 0.5 * pi, phi = 0.5 * pi * fmin(1.0, fmax(0.0, r / total));
  for (int it = 0; it < 100; it++) {
    const double F = quarter_value(Q, g, phi) - r;
    if (fabs(F) <= 1e-16 * fabs(total)) break;   /* at round-off */
    const double rate = quarter_rate(Q, g, phi);
    /* the side of the root: F has the sign of the rate beyond it */
    if ((F > 0.0) == (rate > 0.0)) hi = phi;
    else lo = phi;
    double next = rate != 0.0 ? phi - F / rate : 0.5 * (lo + hi);
    if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
    const double step = fabs(next - phi);
    phi = next;
    if (step <= 4e-16 * pi || hi - lo <= 4e-16 * pi) break;
  }
  return phi;
}

/* θ ≥ 0 with ∫_0^θ g = target */
static double global_solve(balloon_quadrature *Q, int g, double target)
{
  const double half = 2.0 * quarter_total(Q, g);
  const double k = floor(target / half), r = target - k * half;
  if (fabs(r) <= 0.5 * fabs(half)) return k * pi + quarter_solve(Q, g, r);
  return k * pi + pi - quarter_solve(Q, g, half - r);
}

/* ---- a shot ------------------------------------------------------------------ */

/* The launch and the material as duals, and the quarter loop sampled. */
static int prepare(balloon_quadrature *Q, const balloon_model *m, const balloon_shot *shot, bool want_db, double rtol,
                   bool want_l1)
{
  Q->want_l1 = want_l1;
  const bool eyelet = m->lambda_mode == BALLOON_LAMBDA_EYELET;
  Q->model = m;
  Q->mat = balloon_model_material(m, shot->pe);
  Q->mat.want_db = want_db;
  Q->guess = 0.0;
  Q->evals = 0;
  Q->tol = fmax(0.1 * rtol, 2e-15);
  Q->general = m->b > 0.0 || want_db;
  Q->gamma = qd_var(m->gamma, D_GAMMA);
  Q->b = qd_var(m->b, D_B);
  if (eyelet) {
    const balloon_eyelet_stretch es = balloon_eyelet_stretch_of(m->gamma, shot->pe);
    Q->Lambda = qd_c(es.lambda_e);
    Q->Lambda.d[D_PE] = es.dpe;
    Q->Lambda.d[D_GAMMA] = es.dgamma;
  } else {
    Q->Lambda = qd_var(m->Lambda, D_LAMBDA);
  }
  /* p_Λ = (γ/3)(Λ − Λ⁻²), the virgin tension at Λ */
  Q->pLambda = qd_scale(qd_mul(Q->gamma, qd_sub(Q->Lambda, qd_div(qd_c(1.0), qd_mul(Q->Lambda, Q->Lambda)))), 1.0 / 3.0);
  Q->pe = qd_var(shot->pe, D_PE);
  const qd alpha = qd_var(shot->alpha, D_ALPHA), ca = qd_cos(alpha), sa = qd_sin(alpha);
  const qd half = qd_scale(alpha, 0.5);
  Q->Tz = qd_scale(qd_mul(Q->pe, ca), -1.0);
  /* Δ = p_e − |T_z| and √Δ with the sign of sin α, smooth through α = 0
   * (the straight string): 2 p_e sin²(α/2), or 2 p_e cos²(α/2) past π/2 */
  const qd two_pe = qd_scale(Q->pe, 2.0), root_two_pe = qd_sqrt(two_pe);
  if (ca.v >= 0.0) {
    const qd sh = qd_sin(half);
    Q->pz = qd_mul(Q->pe, ca);
    Q->Delta = qd_mul(two_pe, qd_mul(sh, sh));
    Q->rootDelta = qd_mul(root_two_pe, sh);
  } else {
    const qd ch = qd_cos(half);
    Q->pz = qd_scale(qd_mul(Q->pe, ca), -1.0);
    Q->Delta = qd_mul(two_pe, qd_mul(ch, ch));
    Q->rootDelta = qd_scale(qd_mul(root_two_pe, ch), (ch.v < 0.0) == (sa.v < 0.0) ? 1.0 : -1.0);
  }
  if (!(Q->pz.v > 0.0)) return BALLOON_ESLACK;   /* a horizontal launch: slack at the widest point */
  /* Gauss–Legendre for Λ̄ over [p, p_e]: 16 points reach about 1e-11, 28
   * round-off on the published softened balloons */
  const int mq = Q->nodes > 0 ? (Q->nodes / 2 + 4 > GMAX ? GMAX : Q->nodes / 2 + 4 < 8 ? 8 : Q->nodes / 2 + 4)
               : Q->tol < 1e-10 ? 32 : Q->tol < 1e-7 ? 20 : 12;
  if (Q->general && Q->m != mq) {
    Q->m = mq;
    gauss_legendre(Q->m, Q->tau, Q->w);
  }
  int rc = stretch(Q, Q->pe, &Q->lambda_e);
  if (rc != BALLOON_OK) return rc;
  Q->kink = Q->general && !eyelet && Q->pz.v < Q->pLambda.v && Q->pLambda.v < Q->pe.v;
  Q->npiece = 1;
  Q->pc[0].a = qd_c(0.0);
  Q->pc[0].b = qd_c(0.5 * pi);
  if (Q->kink) {
    qd mean;
    rc = mean_over(Q, Q->pLambda, Q->pe, false, &mean);
    if (rc != BALLOON_OK) return rc;
    Q->upper = qd_mul(mean, qd_sub(Q->pe, Q->pLambda));
    /* θ_Λ: cos² θ_Λ = (p_Λ − p_z)/Δ */
    const qd u = qd_sqrt(qd_div(qd_sub(Q->pLambda, Q->pz), Q->Delta));
    const qd theta = qd_chain(u, acos(u.v), -1.0 / sqrt(1.0 - u.v * u.v));
    Q->npiece = 2;
    Q->pc[0].b = theta;
    Q->pc[1].a = theta;
    Q->pc[1].b = qd_c(0.5 * pi);
  }
  for (int k = 0; k < Q->npiece; k++)
    if ((rc = piece_fill(Q, &Q->pc[k])) != BALLOON_OK) return rc;
  return BALLOON_OK;
}

/* the state at phase θ (values only) */
static int sample_at(balloon_quadrature *Q, double theta, double s, balloon_sample_kind kind, balloon_sample *out)
{
  node nd;
  const int rc = node_at(Q, qd_c(theta), &nd);
  if (rc != BALLOON_OK) return rc;
  out->s = s;
  out->r[0] = nd.x.v;
  out->r[1] = 0.0;
  out->r[2] = Q->model->h + global_value(Q, G_Z, theta);
  out->T[0] = nd.Tx.v;
  out->T[1] = 0.0;
  out->T[2] = Q->Tz.v;
  out->p = nd.p.v;
  out->lambda = nd.lambda.v;
  out->kind = kind;
  return BALLOON_OK;
}

/* The end of the string at phase θ (the shot's end): its state, its slope
 * dr/ds, and the derivatives of r there by the parameters asked for in
 * mask, s = l0 held (θ moves with them by −(∂s/∂q)/(ds/dθ)). */
static int finish_at(balloon_quadrature *Q, double theta, double s_end, unsigned mask, balloon_shot_result *out)
{
  const double rate = global_rate(Q, G_S, theta);
  const qd S = global_dual(Q, G_S, qd_c(theta));
  qd th = qd_var(theta, D_THETA);
  for (int k = 0; k < D_THETA; k++) th.d[k] = -S.d[k] / rate;
  node nd;
  const int rc = node_at(Q, th, &nd);
  if (rc != BALLOON_OK) return rc;
  const qd z = global_dual(Q, G_Z, th);
  memset(out, 0, sizeof *out);
  out->r[0] = nd.x.v;
  out->r[2] = Q->model->h + z.v;
  out->T[0] = nd.Tx.v;
  out->T[2] = Q->Tz.v;
  out->slope[0] = nd.x.d[D_THETA] / rate;
  out->slope[2] = z.d[D_THETA] / rate;
  static const struct { balloon_param q; int d; } by[] = {
    {BALLOON_PE, D_PE}, {BALLOON_ALPHA, D_ALPHA}, {BALLOON_GAMMA, D_GAMMA}, {BALLOON_B, D_B}, {BALLOON_LAMBDA, D_LAMBDA}};
  for (size_t i = 0; i < sizeof by / sizeof by[0]; i++) {
    if (!(mask & BALLOON_SENS_BIT(by[i].q))) continue;
    out->dr[by[i].q][0] = nd.x.d[by[i].d];
    out->dr[by[i].q][2] = z.d[by[i].d];
  }
  if (mask & BALLOON_SENS_BIT(BALLOON_H)) out->dr[BALLOON_H][2] = 1.0;
  out->s_end = s_end;
  out->steps = Q->evals;
  return BALLOON_OK;
}

int quadrature_run(balloon_shooter *sh, balloon_quadrature *Q, const balloon_shot *shot, unsigned mask,
                   const run_opts *o, balloon_shot_result *out)
{
  const balloon_model *m = sh->model;
  const run_samples *to = run_sampling(o);
  if (!balloon_model_planar(m)) return BALLOON_EINVAL;
  if (!(shot->pe > 0.0) || !(shot->l0 > 0.0) || !isfinite(shot->alpha)) return BALLOON_EINVAL;
  int rc = prepare(Q, m, shot, (mask & BALLOON_SENS_BIT(BALLOON_B)) != 0, sh->rtol, to && to->l1);
  if (rc != BALLOON_OK) return rc;
  const double l0 = shot->l0;
  const double theta_end = global_solve(Q, G_S, l0);
  if (o->kind == RUN_TO_GROUND) {
    /* z falls only while T_z < 0 */
    double theta = theta_end, s = l0;
    if (Q->Tz.v < 0.0) {
      const double theta_g = global_solve(Q, G_Z, -m->h);
      if (theta_g < theta_end) {
        theta = theta_g;
        s = global_value(Q, G_S, theta_g);
      }
    }
    rc = finish_at(Q, theta, s, 0, out);
    if (rc != BALLOON_OK) return rc;
    return out->r[2] <= 0.0 || fabs(out->r[2]) < 1e-9 ? BALLOON_OK : BALLOON_ENOTFOUND;
  }
  if (to) {
    /* the grid, the extrema of ρ (θ = π/2 + kπ), the axis crossings
     * (θ = kπ, k ≥ 1) and the kinks (on request), in order of θ */
    const double theta_kink = Q->kink ? Q->pc[0].b.v : -1.0;
    const int loops = Q->rootDelta.v != 0.0;   /* the straight string has none */
    int gi = 0;
    double next_event = 0.5 * pi, next_kink = theta_kink;
    int event_k = 1;   /* the events' counter: odd π/2 (ρ max), even π/2 (axis) */
    int kink_k = 0, solved = -1;
    double s_grid = 0.0, th_grid = 0.0;
    while (gi < to->n) {
      if (solved != gi) {   /* the grid point's phase, once */
        s_grid = gi == to->n - 1 ? l0 : to->grid ? to->grid[gi] : l0 * gi / (to->n - 1);
        th_grid = gi == 0 ? 0.0 : gi == to->n - 1 ? theta_end : global_solve(Q, G_S, s_grid);
        solved = gi;
      }
      balloon_sample smp;
      if (loops && next_event < th_grid && (!to->kinks || !Q->kink || next_event <= next_kink)) {
        const double s = global_value(Q, G_S, next_event);
        if (event_k % 2) {
          if ((rc = sample_at(Q, next_event, s, BALLOON_SAMPLE_RHO_MAX, &smp)) || (rc = to->fn(to->ctx, &smp))) break;
        } else {
          if ((rc = sample_at(Q, next_event, s, BALLOON_SAMPLE_RHO_MIN, &smp)) || (rc = to->fn(to->ctx, &smp))) break;
          smp.kind = BALLOON_SAMPLE_AXIS;
          if ((rc = to->fn(to->ctx, &smp))) break;
        }
        event_k++;
        next_event = 0.5 * pi * event_k;
        continue;
      }
      if (to->kinks && Q->kink && next_kink < th_grid) {
        if ((rc = sample_at(Q, next_kink, global_value(Q, G_S, next_kink), BALLOON_SAMPLE_KINK, &smp)) ||
            (rc = to->fn(to->ctx, &smp)))
          break;
        kink_k++;   /* θ_Λ, π − θ_Λ, π + θ_Λ, 2π − θ_Λ, … */
        next_kink = (kink_k / 2 + (kink_k % 2)) * pi + (kink_k % 2 ? -theta_kink : theta_kink);
        continue;
      }
      if ((rc = sample_at(Q, th_grid, s_grid, BALLOON_SAMPLE_GRID, &smp)) || (rc = to->fn(to->ctx, &smp))) break;
      gi++;
    }
    if (rc == BALLOON_OK && to->l1) *to->l1 = global_value(Q, G_L, theta_end);
    return rc;
  }
  return finish_at(Q, theta_end, l0, mask, out);
}

long quadrature_evals(const balloon_quadrature *q) { return q->evals; }
