/* motion.c — the string in motion by the method of lines (motion.h): the
 * discrete right-hand side and its exact block-tridiagonal Jacobian, the
 * discrete steady state (Newton, KLU), and CVODE BDF over them. */
#include "balloon/motion.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "balloon/stability.h"
#include "balloon/status.h"
#include "motion_internal.h"

balloon_motion_opts balloon_motion_defaults(void)
{
  balloon_motion_opts o = {0};
  o.elements = 200;
  o.rtol = 1e-6;
  o.atol = 0.0;   /* the rtol */
  o.solver = BALLOON_MOTION_KLU;
  o.max_order = 2;
  return o;
}

typedef struct { double t; int k; } found_root;   /* a root of event function k */

struct balloon_motion {
  balloon_model model;
  balloon_material mat;     /* Λ resolved at the start, held */
  balloon_material *emat;   /* history: each element's, its Λ the largest stretch it has seen (or NULL) */
  balloon_motion_opts o;
  int N, n;                 /* elements; states 6 (N − 1) */
  double h0, l00;           /* the starting eyelet height and length */
  double t;
  double *start;            /* (N + 1) × 3: the starting positions */
  double *pos;              /* (N + 1) × 3 scratch: every node's position */
  double *T, *K;            /* per element: tension vector (3), stiffness (9) */
  double *blk;              /* per interior node: ∂a/∂r_{i−1}, ∂a/∂r_i, ∂a/∂r_{i+1}, ∂a/∂v_i (4 × 9) */
  SUNContext ctx;
  void *cv;
  N_Vector y;
  SUNMatrix A;
  SUNLinearSolver LS;
  long jacobians;
  /* opts.events: the event functions at t_checked and scratch (2 (N − 1)),
   * the segments' dot products (N − 1), the roots found in a step, the
   * log, the loop count */
  double *g_old, *g_new, *dot_old, *dot_new, t_checked;
  found_root *found;
  N_Vector ytmp;
  balloon_motion_event *ev;
  int nev, cap;
  int loops;
};

/* ---- geometry at time t ---------------------------------------------------------- */

static double ramp(double from, double to, double t, double over)
{
  if (!(over > 0.0)) return to;
  const double f = t >= over ? 1.0 : t <= 0.0 ? 0.0 : t / over;
  return from + (to - from) * f;
}

static double height_at(const balloon_motion *mo, double t)
{
  return mo->o.ramp_h ? ramp(mo->h0, mo->o.h_to, t, mo->o.ramp_time) : mo->h0;
}

static double length_at(const balloon_motion *mo, double t)
{
  return mo->o.ramp_l0 ? ramp(mo->l00, mo->o.l0_to, t, mo->o.ramp_time) : mo->l00;
}

/* every node's position into mo->pos: the eyelets and the interior from y */
static void gather(balloon_motion *mo, double t, const double *y)
{
  double *r = mo->pos;
  r[0] = 0.0;
  r[1] = 0.0;
  r[2] = height_at(mo, t);
  for (int i = 1; i < mo->N; i++) memcpy(r + 3 * i, y + 6 * (i - 1), 3 * sizeof(double));
  r[3 * mo->N] = mo->model.eyelet_radius;
  r[3 * mo->N + 1] = 0.0;
  r[3 * mo->N + 2] = 0.0;
}

/* element e's stretch |r_e − r_{e−1}|/h from the positions r (gather's) */
static double element_stretch(const double *r, int e, double hs)
{
  const double *a = r + 3 * (e - 1), *b = r + 3 * e;
  return sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2])) / hs;
}

/* element e's law: its own with history, else the string's */
static const balloon_material *element_law(const balloon_motion *mo, int e)
{
  return mo->emat ? &mo->emat[e] : &mo->mat;
}

/* element e (1..N): tension vector T_e and stiffness K_e = ∂T_e/∂d_e */
static void element(const balloon_material *mat, const double *d, double hs, double *T, double *K)
{
  const double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), lambda = len / hs;
  if (!(lambda > 1.0)) {   /* slack: no compression */
    memset(T, 0, 3 * sizeof(double));
    if (K) memset(K, 0, 9 * sizeof(double));
    return;
  }
  const double p = balloon_tension(mat, lambda);
  double slope = balloon_tension_slope(mat, lambda);
  if (!isfinite(slope)) slope = 1e8 * mat->gamma;   /* λ = Λ⁻ exactly: the √ law's vertical tangent */
  const double u[3] = {d[0] / len, d[1] / len, d[2] / len};
  for (int a = 0; a < 3; a++) T[a] = p * u[a];
  if (!K) return;
  const double g = p / len, k = slope / hs;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) K[3 * a + b] = g * ((a == b) - u[a] * u[b]) + k * u[a] * u[b];
}

/* the drag at a node, D = c |n| n, c = d_n/(16λ³), n = |r'|² w − (r'·w) r',
 * and (with Dw, Dr not NULL) ∂D/∂w and ∂D/∂r' (3 × 3, row-major) */
static void drag(double dn, const double *rp, const double *w, double *D, double *Dw, double *Dr)
{
  const double l2 = rp[0] * rp[0] + rp[1] * rp[1] + rp[2] * rp[2], l = sqrt(l2);
  const double rw = rp[0] * w[0] + rp[1] * w[1] + rp[2] * w[2];
  double n[3];
  for (int a = 0; a < 3; a++) n[a] = l2 * w[a] - rw * rp[a];
  const double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), c = dn / (16.0 * l2 * l);
  for (int a = 0; a < 3; a++) D[a] = c * nn * n[a];
  if (!Dw) return;
  /* M = ∂(|n| n)/∂n = |n| I + n nᵀ/|n| (0 at n = 0) */
  double M[9], Nw[9], Nr[9];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      M[3 * a + b] = nn > 0.0 ? nn * (a == b) + n[a] * n[b] / nn : 0.0;
      Nw[3 * a + b] = l2 * (a == b) - rp[a] * rp[b];                           /* ∂n/∂w */
      Nr[3 * a + b] = 2.0 * w[a] * rp[b] - rw * (a == b) - rp[a] * w[b];       /* ∂n/∂r' */
    }
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double sw = 0.0, sr = 0.0;
      for (int k = 0; k < 3; k++) {
        sw += M[3 * a + k] * Nw[3 * k + b];
        sr += M[3 * a + k] * Nr[3 * k + b];
      }
      Dw[3 * a + b] = c * sw;
      /* ∂c/∂r' = −3c r'ᵀ/λ² */
      Dr[3 * a + b] = c * sr - 3.0 * c / l2 * nn * n[a] * rp[b];
    }
}

/* f(t, y) into ydot; with jac, the blocks into mo->blk */
static int evaluate(balloon_motion *mo, double t, const double *y, double *ydot, int jac)
{
  const int N = mo->N;
  const double hs = length_at(mo, t) / N, dn = mo->model.dn;
  gather(mo, t, y);
  const double *r = mo->pos;
  for (int e = 1; e <= N; e++) {
    double d[3];
    for (int a = 0; a < 3; a++) d[a] = r[3 * e + a] - r[3 * (e - 1) + a];
    element(element_law(mo, e), d, hs, mo->T + 3 * e, jac ? mo->K + 9 * e : NULL);
  }
  for (int i = 1; i < N; i++) {
    const double *ri = r + 3 * i, *v = y + 6 * (i - 1) + 3;
    const double *Tl = mo->T + 3 * i, *Tr = mo->T + 3 * (i + 1);
    double acc[3] = {(Tr[0] - Tl[0]) / hs + 2.0 * v[1] + ri[0], (Tr[1] - Tl[1]) / hs - 2.0 * v[0] + ri[1],
                     (Tr[2] - Tl[2]) / hs};
    double Dw[9], Dr[9];
    if (dn > 0.0) {
      double rp[3], w[3] = {v[0] - ri[1], v[1] + ri[0], v[2]}, D[3];
      for (int a = 0; a < 3; a++) rp[a] = (r[3 * (i + 1) + a] - r[3 * (i - 1) + a]) / (2.0 * hs);
      drag(dn, rp, w, D, jac ? Dw : NULL, jac ? Dr : NULL);
      for (int a = 0; a < 3; a++) acc[a] -= D[a];
    }
    if (ydot) {
      memcpy(ydot + 6 * (i - 1), v, 3 * sizeof(double));
      memcpy(ydot + 6 * (i - 1) + 3, acc, 3 * sizeof(double));
    }
    if (!jac) continue;
    double *Am = mo->blk + 36 * i, *A0 = Am + 9, *Ap = Am + 18, *B = Am + 27;
    const double *Kl = mo->K + 9 * i, *Kr = mo->K + 9 * (i + 1);
    for (int k = 0; k < 9; k++) {
      Am[k] = Kl[k] / hs;
      Ap[k] = Kr[k] / hs;
      A0[k] = -(Kl[k] + Kr[k]) / hs;
      B[k] = 0.0;
    }
    A0[0] += 1.0;   /* the centrifugal (x, y, 0) */
    A0[4] += 1.0;
    B[1] = 2.0;     /* −2 e_z × v = (2 v_y, −2 v_x, 0) */
    B[3] = -2.0;
    if (dn > 0.0) {
      /* w = v + e_z × r: ∂w/∂r = E = [[0, −1, 0], [1, 0, 0], [0, 0, 0]] */
      for (int a = 0; a < 3; a++) {
        A0[3 * a + 0] -= Dw[3 * a + 1];
        A0[3 * a + 1] += Dw[3 * a + 0];
        for (int b = 0; b < 3; b++) {
          B[3 * a + b] -= Dw[3 * a + b];
          Ap[3 * a + b] -= Dr[3 * a + b] / (2.0 * hs);
          Am[3 * a + b] += Dr[3 * a + b] / (2.0 * hs);
        }
      }
    }
  }
  if (jac) mo->jacobians++;
  return 0;
}

/* ---- CVODE's callbacks ----------------------------------------------------------- */

static int cv_rhs(sunrealtype t, N_Vector Y, N_Vector Ydot, void *data)
{
  return evaluate(data, t, N_VGetArrayPointer(Y), N_VGetArrayPointer(Ydot), 0);
}

/* the value of ∂f_j/∂y_k's entry (row a, column c of the 6 × 6 block) */
static double block_entry(const balloon_motion *mo, int j, int k, int a, int c)
{
  if (a < 3) return j == k && c == a + 3 ? 1.0 : 0.0;       /* ṙ = v */
  const double *blk = mo->blk + 36 * j;
  const int row = a - 3;
  if (c >= 3) return j == k ? blk[27 + 3 * row + (c - 3)] : 0.0;
  const double *M = k == j - 1 ? blk : k == j ? blk + 9 : blk + 18;
  return M[3 * row + c];
}

/* The blocks of nb rows and columns (6: the whole Jacobian; 3: from row 3
 * on, the accelerations by the positions, for the steady state's Newton)
 * as CSC: column (k, c) holds the rows of block rows k − 1, k, k + 1
 * (those that exist) */
static void fill_sparse(const balloon_motion *mo, SUNMatrix J, int nb, int row0)
{
  sunindextype *colptr = SUNSparseMatrix_IndexPointers(J), *rowval = SUNSparseMatrix_IndexValues(J);
  sunrealtype *val = SUNSparseMatrix_Data(J);
  const int N = mo->N;
  sunindextype nz = 0;
  for (int k = 1; k < N; k++)
    for (int c = 0; c < nb; c++) {
      colptr[nb * (k - 1) + c] = nz;
      for (int j = k - 1; j <= k + 1; j++) {
        if (j < 1 || j > N - 1) continue;
        for (int a = 0; a < nb; a++) {
          rowval[nz] = nb * (j - 1) + a;
          val[nz] = block_entry(mo, j, k, row0 + a, c);
          nz++;
        }
      }
    }
  colptr[nb * (N - 1)] = nz;
}

/* entries of fill_sparse's pattern */
static sunindextype nonzeros(int N, int nb) { return (sunindextype)nb * nb * (3 * (N - 1) - 2); }

/* the Jacobian into J (n × n, column-major, zeroed here) */
static void fill_dense(const balloon_motion *mo, double *J)
{
  const size_t n = (size_t)mo->n;
  memset(J, 0, sizeof(double) * n * n);
  for (int j = 1; j < mo->N; j++)
    for (int k = j - 1; k <= j + 1; k++) {
      if (k < 1 || k > mo->N - 1) continue;
      for (int a = 0; a < 6; a++)
        for (int c = 0; c < 6; c++) J[(size_t)(6 * (k - 1) + c) * n + 6 * (j - 1) + a] = block_entry(mo, j, k, a, c);
    }
}

static int cv_jac(sunrealtype t, N_Vector Y, N_Vector fy, SUNMatrix J, void *data, N_Vector t1, N_Vector t2,
                  N_Vector t3)
{
  (void)fy; (void)t1; (void)t2; (void)t3;
  balloon_motion *mo = data;
  evaluate(mo, t, N_VGetArrayPointer(Y), NULL, 1);
  if (mo->o.solver == BALLOON_MOTION_DENSE) fill_dense(mo, SM_DATA_D(J));   /* (column-major, n × n) */
  else fill_sparse(mo, J, 6, 0);
  return 0;
}

/* ---- events -------------------------------------------------------------------- */

/* node i's distance from the axis (node at's taken as rho_at) */
static double rho_of(const double *r, int i, int at, double rho_at)
{
  return i == at ? rho_at : hypot(r[3 * i], r[3 * i + 1]);
}

/* the loop count of the positions r: interior minima of ρ below 1/2
 * (node at's ρ taken as rho_at; at < 0: none) */
static int loop_count(const double *r, int N, int at, double rho_at)
{
  int count = 0;
  for (int i = 1; i < N; i++) {
    const double rho = rho_of(r, i, at, rho_at);
    if (rho < 0.5 && rho < rho_of(r, i - 1, at, rho_at) && rho <= rho_of(r, i + 1, at, rho_at)) count++;
  }
  return count;
}

/* The event functions at the positions r, K = 2 (N − 1) of them: for
 * k < N − 1 segment e = k + 2's (segment 1 starts on the axis, at the
 * fixed eyelet) cross product x_{e−1} y_e − y_{e−1} x_e, zero when its
 * projection lies on a line through the axis; then ρ_i − 1/2 for the
 * interior nodes i = k − (N − 2). */
static double event_value(const double *r, int N, int k)
{
  if (k < N - 1) {
    const double *a = r + 3 * (k + 1), *b = r + 3 * (k + 2);
    return a[0] * b[1] - a[1] * b[0];
  }
  const int i = k - (N - 2);
  return hypot(r[3 * i], r[3 * i + 1]) - 0.5;
}

/* segment e = k + 2's dot product x_{e−1} x_e + y_{e−1} y_e: negative
 * when the axis lies between its ends' projections */
static double segment_dot(const double *r, int k)
{
  const double *a = r + 3 * (k + 1), *b = r + 3 * (k + 2);
  return a[0] * b[0] + a[1] * b[1];
}

/* all of them into g (K) and the segments' dot products into dot (N − 1) */
static void event_functions(const balloon_motion *mo, const double *r, double *g, double *dot)
{
  const int N = mo->N;
  for (int k = 0; k < 2 * (N - 1); k++) g[k] = event_value(r, N, k);
  for (int k = 0; k < N - 1; k++) dot[k] = segment_dot(r, k);
}

/* the positions at t (within the last step) from CVODE's dense output */
static int positions_at(balloon_motion *mo, double t)
{
  if (CVodeGetDky(mo->cv, t, 0, mo->ytmp) != CV_SUCCESS) return BALLOON_EINTEGRATE;
  gather(mo, t, N_VGetArrayPointer(mo->ytmp));
  return BALLOON_OK;
}

/* event function k at t */
static int event_at(balloon_motion *mo, int k, double t, double *g)
{
  if (positions_at(mo, t) != BALLOON_OK) return BALLOON_EINTEGRATE;
  *g = event_value(mo->pos, mo->N, k);
  return BALLOON_OK;
}

/* the root of event function k in [a, b] (ga, gb of opposite signs, or gb
 * = 0) by the Illinois method on the dense output, to the bracket's
 * round-off */
static int event_root(balloon_motion *mo, int k, double a, double ga, double b, double gb, double *root)
{
  int side = 0;
  for (int it = 0; it < 100 && gb != 0.0 && b - a > 4.0 * DBL_EPSILON * fmax(1.0, fabs(b)); it++) {
    double c = b - gb * (b - a) / (gb - ga), gc;
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    if (event_at(mo, k, c, &gc) != BALLOON_OK) return BALLOON_EINTEGRATE;
    if ((gc > 0.0) == (gb > 0.0)) {   /* the root in [a, c] */
      b = c;
      gb = gc;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = c;
      ga = gc;
      if (side == 1) gb *= 0.5;
      side = 1;
    }
  }
  *root = b;
  return BALLOON_OK;
}

static int by_time(const void *x, const void *y)
{
  const found_root *a = x, *b = y;
  return (a->t > b->t) - (a->t < b->t);
}

static int log_event(balloon_motion *mo, const balloon_motion_event *e)
{
  if (mo->nev == mo->cap) {
    const int cap = mo->cap ? 2 * mo->cap : 16;
    balloon_motion_event *grown = realloc(mo->ev, sizeof *grown * (size_t)cap);
    if (!grown) return BALLOON_ENOMEM;
    mo->ev = grown;
    mo->cap = cap;
  }
  mo->ev[mo->nev++] = *e;
  return BALLOON_OK;
}

/* The events in (t_checked, t]: every event function that changes sign
 * there (a segment's only with the axis between its ends at either end),
 * located, then taken in the order of time: a passage through the axis
 * where the axis lies between the ends at the root; a loop-count change
 * where the node's crossing of ρ = 1/2 changes the count. */
static int check_events(balloon_motion *mo, double t)
{
  const int N = mo->N, K = 2 * (N - 1);
  if (!(t > mo->t_checked)) return BALLOON_OK;
  if (positions_at(mo, t) != BALLOON_OK) return BALLOON_EINTEGRATE;
  event_functions(mo, mo->pos, mo->g_new, mo->dot_new);
  int nf = 0;
  for (int k = 0; k < K; k++) {
    const double ga = mo->g_old[k], gb = mo->g_new[k];
    if (ga == 0.0 || !(gb == 0.0 || (ga > 0.0) != (gb > 0.0))) continue;
    if (k < N - 1 && !(mo->dot_old[k] < 0.0 || mo->dot_new[k] < 0.0)) continue;
    if (event_root(mo, k, mo->t_checked, ga, t, gb, &mo->found[nf].t) != BALLOON_OK) return BALLOON_EINTEGRATE;
    mo->found[nf++].k = k;
  }
  qsort(mo->found, (size_t)nf, sizeof *mo->found, by_time);
  const double hs = length_at(mo, t) / N;
  for (int q = 0; q < nf; q++) {
    const double tr = mo->found[q].t;
    const int k = mo->found[q].k;
    if (positions_at(mo, tr) != BALLOON_OK) return BALLOON_EINTEGRATE;
    const double *r = mo->pos;
    balloon_motion_event ev = {BALLOON_EVENT_AXIS, tr, 1, tr, 0.0, {0}, mo->loops, mo->loops};
    if (k < N - 1) {
      if (!(segment_dot(r, k) < 0.0)) continue;   /* the line through the ends, not the segment */
      const double *a = r + 3 * (k + 1), *b = r + 3 * (k + 2);
      const double ra = hypot(a[0], a[1]), rb = hypot(b[0], b[1]), f = ra / (ra + rb);
      ev.s = hs * (k + 1 + f);
      for (int c = 0; c < 3; c++) ev.r[c] = a[c] + f * (b[c] - a[c]);
    } else {
      const int i = k - (N - 2);
      /* the count just after: the node on the side it is going to */
      const int count = loop_count(r, N, i, mo->g_new[k] < 0.0 ? nextafter(0.5, 0.0) : 0.5);
      if (count == mo->loops) continue;
      ev.kind = BALLOON_EVENT_LOOPS;
      ev.s = hs * i;
      memcpy(ev.r, r + 3 * i, sizeof ev.r);
      ev.loops_after = count;
      mo->loops = count;
    }
    if (log_event(mo, &ev) != BALLOON_OK) return BALLOON_ENOMEM;
  }
  double *swap = mo->g_old;
  mo->g_old = mo->g_new;
  mo->g_new = swap;
  swap = mo->dot_old;
  mo->dot_old = mo->dot_new;
  mo->dot_new = swap;
  mo->t_checked = t;
  return BALLOON_OK;
}

/* the event functions' start (after the steady state, a disturbance) */
static void events_restart(balloon_motion *mo)
{
  gather(mo, mo->t, N_VGetArrayPointer(mo->y));
  mo->loops = loop_count(mo->pos, mo->N, -1, 0.0);
  if (!mo->g_old) return;
  event_functions(mo, mo->pos, mo->g_old, mo->dot_old);
  mo->t_checked = mo->t;
}

const char *balloon_motion_event_kind_name(balloon_motion_event_kind kind)
{
  return kind == BALLOON_EVENT_AXIS ? "axis" : kind == BALLOON_EVENT_LOOPS ? "loops" : "?";
}

int balloon_motion_event_count(const balloon_motion *mo) { return mo->nev; }

const balloon_motion_event *balloon_motion_event_at(const balloon_motion *mo, int k)
{
  return k >= 0 && k < mo->nev ? &mo->ev[k] : NULL;
}

static void quiet(int code, const char *module, const char *fn, char *msg, void *data)
{
  (void)code; (void)module; (void)fn; (void)msg; (void)data;
}

/* ---- the discrete steady state ---------------------------------------------------- */

static int take_grid(void *ctx, const balloon_sample *smp)
{
  double **cursor = ctx;
  if (smp->kind != BALLOON_SAMPLE_GRID) return 0;
  memcpy(*cursor, smp->r, 3 * sizeof(double));
  *cursor += 3;
  return 0;
}

/* the largest acceleration in f (the steady state's residual) */
static double acceleration_max(const balloon_motion *mo, const double *f)
{
  double res = 0.0;
  for (int i = 1; i < mo->N; i++)
    for (int a = 0; a < 3; a++) res = fmax(res, fabs(f[6 * (i - 1) + 3 + a]));
  return res;
}

/* With softening and Λ = λ_e the discrete string's Λ is its first
 * element's stretch (docs/model.md's Λ = λ_e, λ at the fixed eyelet: that
 * element's stretch is λ(h/2) = λ_e + O(h²), λ' being 0 on the axis),
 * tied to the iterate while the steady state is sought and held after.
 * That element then sits on the virgin side of its kink, where its law
 * is smooth (Λ a few ulps below its stretch, so that it stays there in
 * round-off); the others lie below Λ. */
static int Lambda_tied(const balloon_motion *mo)
{
  return mo->model.b > 0.0 && mo->model.lambda_mode == BALLOON_LAMBDA_EYELET;
}

static void tie_Lambda(balloon_motion *mo, const double *y)
{
  gather(mo, 0.0, y);
  const double lambda1 = element_stretch(mo->pos, 1, length_at(mo, 0.0) / mo->N);
  balloon_material_init(&mo->mat, mo->mat.gamma, mo->mat.b, fmax(1.0, lambda1 * (1.0 - 4.0 * DBL_EPSILON)));
  for (int e = 0; mo->emat && e <= mo->N; e++) mo->emat[e] = mo->mat;
}

/* the tied Λ's column of the steady Jacobian, c = ∂a/∂Λ (m = 3 (N − 1)):
 * c_i = (∂T_{i+1}/∂Λ − ∂T_i/∂Λ)/h, ∂T_e/∂Λ = ∂p/∂Λ (λ_e) t_e; its row is
 * ∂Λ/∂r_1 = t_1/h (node 1's three entries) */
static void Lambda_column(balloon_motion *mo, double *c, double *g)
{
  const int N = mo->N;
  const double hs = length_at(mo, 0.0) / N, *r = mo->pos;
  double dT_left[3] = {0.0, 0.0, 0.0};   /* element 1's: 0, at its kink's virgin side */
  for (int e = 1; e <= N; e++) {
    const double lambda = element_stretch(r, e, hs);
    double dT[3] = {0.0, 0.0, 0.0};
    const double dp = lambda > 1.0 ? balloon_tension_dLambda(&mo->mat, lambda) : 0.0;
    for (int a = 0; a < 3; a++) {
      const double t = (r[3 * e + a] - r[3 * (e - 1) + a]) / (lambda * hs);
      if (e == 1) g[a] = t / hs;
      dT[a] = isfinite(dp) ? dp * t : 0.0;
    }
    if (e >= 2)
      for (int a = 0; a < 3; a++) c[3 * (e - 2) + a] = (dT[a] - dT_left[a]) / hs;
    memcpy(dT_left, dT, sizeof dT);
  }
}

/* Newton on a(r, v = 0) = 0 over the interior positions, from y's, the
 * position blocks of the Jacobian factored by KLU (with a tied Λ, the
 * rank-one change c gᵀ by Sherman–Morrison: two solves) */
static int steady_state(balloon_motion *mo, double *y)
{
  const int N = mo->N, m = 3 * (N - 1), tied = Lambda_tied(mo);
  SUNMatrix A = SUNSparseMatrix(m, m, nonzeros(N, 3), CSC_MAT, mo->ctx);
  N_Vector x = N_VNew_Serial(m, mo->ctx), b = N_VNew_Serial(m, mo->ctx);
  N_Vector z = tied ? N_VNew_Serial(m, mo->ctx) : NULL, c = tied ? N_VNew_Serial(m, mo->ctx) : NULL;
  SUNLinearSolver LS = A && x ? SUNLinSol_KLU(x, A, mo->ctx) : NULL;
  double *f = malloc(sizeof(double) * (size_t)mo->n);
  int rc = BALLOON_ENOMEM;
  if (!A || !x || !b || !LS || !f || (tied && (!z || !c)) || SUNLinSolInitialize(LS) != 0) goto done;
  rc = BALLOON_ENOCONV;
  for (int i = 1; i < N; i++) memset(y + 6 * (i - 1) + 3, 0, 3 * sizeof(double));
  double last = INFINITY;
  for (int it = 0; it < 40; it++) {
    if (tied) tie_Lambda(mo, y);
    evaluate(mo, 0.0, y, f, 1);
    const double res = acceleration_max(mo, f);
    /* converged, or at round-off: (T_{i+1} − T_i)/h loses digits as
     * N² (8e-10 at N = 800), where Newton stops gaining */
    if (res <= 1e-11 * mo->mat.gamma || (res <= 1e-6 * mo->mat.gamma && res >= 0.5 * last)) {
      rc = BALLOON_OK;
      break;
    }
    last = res;
    fill_sparse(mo, A, 3, 3);
    double *bv = N_VGetArrayPointer(b);
    for (int i = 1; i < N; i++)
      for (int a = 0; a < 3; a++) bv[3 * (i - 1) + a] = -f[6 * (i - 1) + 3 + a];
    if (SUNLinSolSetup(LS, A) != 0 || SUNLinSolSolve(LS, A, x, b, 0.0) != 0) break;
    if (tied) {
      double g[3] = {0.0, 0.0, 0.0};
      Lambda_column(mo, N_VGetArrayPointer(c), g);
      if (SUNLinSolSolve(LS, A, z, c, 0.0) != 0) break;
      double *xv = N_VGetArrayPointer(x);
      const double *zv = N_VGetArrayPointer(z);
      const double gx = g[0] * xv[0] + g[1] * xv[1] + g[2] * xv[2], gz = g[0] * zv[0] + g[1] * zv[1] + g[2] * zv[2];
      for (int k = 0; k < m; k++) xv[k] -= zv[k] * gx / (1.0 + gz);
    }
    /* the step, halved until the residual falls (a fixed Λ crossed inside
     * the string puts elements at the law's kink, where p' is unbounded
     * on one side and a full step may throw them across) */
    const double *dx = N_VGetArrayPointer(x);
    double scale = 1.0, trial = INFINITY;
    for (int h = 0; h < 30; h++, scale *= 0.5) {
      for (int i = 1; i < N; i++)
        for (int a = 0; a < 3; a++) y[6 * (i - 1) + a] += scale * dx[3 * (i - 1) + a];
      if (tied) tie_Lambda(mo, y);
      evaluate(mo, 0.0, y, f, 0);
      trial = acceleration_max(mo, f);
      if (trial < res) break;
      for (int i = 1; i < N; i++)   /* back, and half as far */
        for (int a = 0; a < 3; a++) y[6 * (i - 1) + a] -= scale * dx[3 * (i - 1) + a];
    }
    if (!(trial < res)) {   /* no step lowers it: at the law's kink (an element at λ = Λ), accepted when small */
      if (res <= 1e-6 * mo->mat.gamma) rc = BALLOON_OK;
      break;
    }
  }
  if (tied) tie_Lambda(mo, y);
done:
  free(f);
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  if (x) N_VDestroy(x);
  if (b) N_VDestroy(b);
  if (z) N_VDestroy(z);
  if (c) N_VDestroy(c);
  return rc;
}

/* ---- life cycle ---------------------------------------------------------------- */

void balloon_motion_free(balloon_motion *mo)
{
  if (!mo) return;
  if (mo->cv) CVodeFree(&mo->cv);
  if (mo->LS) SUNLinSolFree(mo->LS);
  if (mo->A) SUNMatDestroy(mo->A);
  if (mo->y) N_VDestroy(mo->y);
  if (mo->ctx) SUNContext_Free(&mo->ctx);
  free(mo->start);
  free(mo->pos);
  free(mo->T);
  free(mo->K);
  free(mo->blk);
  free(mo->emat);
  free(mo->g_old);
  free(mo->g_new);
  free(mo->dot_old);
  free(mo->dot_new);
  free(mo->found);
  if (mo->ytmp) N_VDestroy(mo->ytmp);
  free(mo->ev);
  free(mo);
}

balloon_motion *balloon_motion_create(const balloon_model *m, const balloon_shot *steady, const balloon_motion_opts *opts,
                                      int *status)
{
  balloon_motion_opts o = opts ? *opts : balloon_motion_defaults();
  if (o.atol == 0.0) o.atol = o.rtol;
  *status = BALLOON_EINVAL;
  if (o.elements < 4 || o.elements > 100000 || !(o.rtol > 0.0 && o.rtol < 1.0) || !(o.atol > 0.0) || o.max_order < 1 ||
      o.max_order > 5)
    return NULL;
  if ((o.ramp_h && !(o.h_to > 0.0)) || (o.ramp_l0 && !(o.l0_to > 0.0)) || !(o.ramp_time >= 0.0)) return NULL;
  *status = BALLOON_ENOMEM;
  balloon_motion *mo = calloc(1, sizeof *mo);
  if (!mo) return NULL;
  mo->model = *m;
  mo->mat = balloon_model_material(m, steady->pe);
  mo->o = o;
  mo->N = o.elements;
  mo->n = 6 * (mo->N - 1);
  mo->h0 = m->h;
  mo->l00 = steady->l0;
  const int N = mo->N;
  mo->start = malloc(sizeof(double) * 3 * (size_t)(N + 1));
  mo->pos = malloc(sizeof(double) * 3 * (size_t)(N + 1));
  mo->T = malloc(sizeof(double) * 3 * (size_t)(N + 1));
  mo->K = malloc(sizeof(double) * 9 * (size_t)(N + 1));
  mo->blk = calloc(36 * (size_t)(N + 1), sizeof(double));
  if (o.history && m->b > 0.0) {   /* (without softening Λ changes nothing) */
    mo->emat = malloc(sizeof *mo->emat * (size_t)(N + 1));
    if (!mo->emat) goto fail;
    for (int e = 0; e <= N; e++) mo->emat[e] = mo->mat;
  }
  if (!mo->start || !mo->pos || !mo->T || !mo->K || !mo->blk || SUNContext_Create(NULL, &mo->ctx) != 0) goto fail;
  mo->y = N_VNew_Serial(mo->n, mo->ctx);
  if (!mo->y) goto fail;
  /* the steady balloon at the nodes, by a shot */
  {
    double *s = malloc(sizeof(double) * (size_t)(N + 1));
    balloon_shooter *sh = balloon_shooter_create(&mo->model, balloon_model_planar(m) ? BALLOON_SENS_AUTO
                                                                                     : BALLOON_SENS_VARIATIONAL);
    int rc = s && sh ? BALLOON_OK : BALLOON_ENOMEM;
    if (rc == BALLOON_OK) {
      balloon_shooter_set_tolerances(sh, 1e-11, 1e-13);
      for (int i = 0; i <= N; i++) s[i] = steady->l0 * i / N;
      s[N] = steady->l0;
      double *cursor = mo->start;
      rc = balloon_shoot_at(sh, steady, N + 1, s, take_grid, &cursor);
    }
    free(s);
    balloon_shooter_free(sh);
    if (rc != BALLOON_OK) {
      *status = rc;
      goto fail;
    }
  }
  double *y = N_VGetArrayPointer(mo->y);
  for (int i = 1; i < N; i++) {
    memcpy(y + 6 * (i - 1), mo->start + 3 * i, 3 * sizeof(double));
    memset(y + 6 * (i - 1) + 3, 0, 3 * sizeof(double));
  }
  int rc = steady_state(mo, y);
  if (rc != BALLOON_OK) {
    *status = rc;
    goto fail;
  }
  gather(mo, 0.0, y);
  memcpy(mo->start, mo->pos, sizeof(double) * 3 * (size_t)(N + 1));
  /* CVODE BDF, the exact Jacobian, KLU or dense LU */
  mo->cv = CVodeCreate(CV_BDF, mo->ctx);
  if (!mo->cv || CVodeInit(mo->cv, cv_rhs, 0.0, mo->y) != CV_SUCCESS) goto fail;
  CVodeSetUserData(mo->cv, mo);
  CVodeSetErrHandlerFn(mo->cv, quiet, NULL);
  CVodeSStolerances(mo->cv, o.rtol, o.atol);
  CVodeSetMaxNumSteps(mo->cv, 10000000);
  /* BDF's orders 3–5 are unstable on part of the imaginary axis: the
   * string's undamped high-frequency modes sit there, and their errors
   * grow until the steps shrink to resolve them (at N = 200, 43000 steps
   * for ten turns against 1000 at order 2, measured) */
  CVodeSetMaxOrd(mo->cv, o.max_order);
  if (o.solver == BALLOON_MOTION_DENSE) {
    mo->A = SUNDenseMatrix(mo->n, mo->n, mo->ctx);
    mo->LS = mo->A ? SUNLinSol_Dense(mo->y, mo->A, mo->ctx) : NULL;
  } else {
    mo->A = SUNSparseMatrix(mo->n, mo->n, nonzeros(N, 6), CSC_MAT, mo->ctx);
    mo->LS = mo->A ? SUNLinSol_KLU(mo->y, mo->A, mo->ctx) : NULL;
  }
  if (!mo->LS || CVodeSetLinearSolver(mo->cv, mo->LS, mo->A) != CV_SUCCESS || CVodeSetJacFn(mo->cv, cv_jac) != CV_SUCCESS)
    goto fail;
  if (o.events) {
    const size_t K = 2 * (size_t)(N - 1);
    mo->g_old = malloc(sizeof(double) * K);
    mo->g_new = malloc(sizeof(double) * K);
    mo->dot_old = malloc(sizeof(double) * K / 2);
    mo->dot_new = malloc(sizeof(double) * K / 2);
    mo->found = malloc(sizeof *mo->found * K);
    mo->ytmp = N_VClone(mo->y);
    if (!mo->g_old || !mo->g_new || !mo->dot_old || !mo->dot_new || !mo->found || !mo->ytmp) goto fail;
  }
  events_restart(mo);
  *status = BALLOON_OK;
  return mo;
fail:
  balloon_motion_free(mo);
  return NULL;
}

/* ---- access ------------------------------------------------------------------- */

int balloon_motion_nodes(const balloon_motion *mo) { return mo->N + 1; }
double balloon_motion_s(const balloon_motion *mo, int i) { return length_at(mo, mo->t) * i / mo->N; }
int balloon_motion_states(const balloon_motion *mo) { return mo->n; }
const double *balloon_motion_state(const balloon_motion *mo) { return N_VGetArrayPointer(mo->y); }

void balloon_motion_positions(const balloon_motion *mo, double *r)
{
  balloon_motion *w = (balloon_motion *)mo;   /* (gather's scratch) */
  gather(w, mo->t, N_VGetArrayPointer(mo->y));
  memcpy(r, mo->pos, sizeof(double) * 3 * (size_t)(mo->N + 1));
}

void balloon_motion_velocities(const balloon_motion *mo, double *v)
{
  const double *y = N_VGetArrayPointer(mo->y);
  memset(v, 0, sizeof(double) * 3 * (size_t)(mo->N + 1));
  for (int i = 1; i < mo->N; i++) memcpy(v + 3 * i, y + 6 * (i - 1) + 3, 3 * sizeof(double));
}

/* every number of the state y finite */
static int state_finite(const balloon_motion *mo, const double *y)
{
  for (int k = 0; k < 6 * (mo->N - 1); k++)
    if (!isfinite(y[k])) return 0;
  return 1;
}

/* every element of the state y stretched (λ > 1: none slack, none inverted) */
static int state_taut(balloon_motion *mo, const double *y)
{
  const int N = mo->N;
  const double hs = length_at(mo, mo->t) / N;
  gather(mo, mo->t, y);
  for (int e = 1; e <= N; e++)
    if (!(element_stretch(mo->pos, e, hs) > 1.0)) return 0;
  return 1;
}

int balloon_motion_disturb(balloon_motion *mo, const double *dr, const double *dv)
{
  double *y = N_VGetArrayPointer(mo->y);
  const size_t n = 6 * (size_t)(mo->N - 1);
  double *was = malloc(sizeof(double) * (n ? n : 1));
  if (!was) return BALLOON_ENOMEM;
  memcpy(was, y, sizeof(double) * n);
  for (int i = 1; i < mo->N; i++)
    for (int a = 0; a < 3; a++) {
      if (dr) y[6 * (i - 1) + a] += dr[3 * i + a];
      if (dv) y[6 * (i - 1) + 3 + a] += dv[3 * i + a];
    }
  /* a start that is not finite (its numbers, its energy, its tension), or
   * slackens or inverts an element, is refused, the state left as it was */
  int ok = state_finite(mo, y) && state_taut(mo, y);
  if (ok) {
    balloon_motion_info in;
    balloon_motion_info_of(mo, &in);
    ok = isfinite(in.energy) && isfinite(in.pe) && isfinite(in.lambda_max);   /* (the law's energy overflows past ~1e100) */
  }
  if (!ok) memcpy(y, was, sizeof(double) * n);
  free(was);
  if (!ok) return BALLOON_EINVAL;
  events_restart(mo);   /* (the disturbance's own change is no event) */
  return CVodeReInit(mo->cv, mo->t, mo->y) == CV_SUCCESS ? BALLOON_OK : BALLOON_EINTEGRATE;
}

/* history: each element's Λ raised to its stretch where that is larger
 * (the law is the virgin one there, so p does not jump: only its future
 * unloading is softer) */
static void raise_history(balloon_motion *mo)
{
  const int N = mo->N;
  const double hs = length_at(mo, mo->t) / N;
  gather(mo, mo->t, N_VGetArrayPointer(mo->y));
  for (int e = 1; e <= N; e++) {
    const double lambda = element_stretch(mo->pos, e, hs);
    if (lambda > mo->emat[e].Lambda) balloon_material_init(&mo->emat[e], mo->mat.gamma, mo->mat.b, lambda);
  }
}

/* after an advance from t_from to mo->t: a loop-count change no root
 * explained (without opts.events: any), recorded unlocated */
static int unexplained_change(balloon_motion *mo, double t_from)
{
  gather(mo, mo->t, N_VGetArrayPointer(mo->y));
  const int count = loop_count(mo->pos, mo->N, -1, 0.0);
  if (count == mo->loops) return BALLOON_OK;
  balloon_motion_event ev = {BALLOON_EVENT_LOOPS, mo->t, 0, t_from, 0.0, {0}, mo->loops, count};
  mo->loops = count;
  return log_event(mo, &ev);
}

int balloon_motion_advance(balloon_motion *mo, double t)
{
  if (!(t > mo->t)) return t == mo->t ? BALLOON_OK : BALLOON_EINVAL;
  const double t_from = mo->t;
  sunrealtype reached = mo->t;
  if (!mo->emat && !mo->g_old) {
    const int flag = CVode(mo->cv, t, mo->y, &reached, CV_NORMAL);
    mo->t = reached;
    if (flag >= 0 && !state_finite(mo, N_VGetArrayPointer(mo->y))) return BALLOON_EINTEGRATE;
    return flag < 0 ? BALLOON_EINTEGRATE : unexplained_change(mo, t_from);
  }
  /* history: step by step to t, Λ raised after each; events: step by step
   * (the steps CV_NORMAL takes: past t, then interpolated), each step's
   * events located on its dense output */
  if (mo->emat) CVodeSetStopTime(mo->cv, t);
  sunrealtype tn = mo->t;
  CVodeGetCurrentTime(mo->cv, &tn);
  for (;;) {
    if (mo->g_old && check_events(mo, fmin(tn, t)) != BALLOON_OK) return BALLOON_EINTEGRATE;
    if (tn >= t) break;
    const int flag = CVode(mo->cv, t, mo->y, &reached, CV_ONE_STEP);
    if (flag < 0) return BALLOON_EINTEGRATE;
    tn = reached;
    if (mo->emat) {
      mo->t = reached;
      raise_history(mo);
    }
  }
  if (CVodeGetDky(mo->cv, t, 0, mo->y) != CV_SUCCESS) return BALLOON_EINTEGRATE;
  mo->t = t;
  if (!state_finite(mo, N_VGetArrayPointer(mo->y))) return BALLOON_EINTEGRATE;   /* left the finite numbers */
  return unexplained_change(mo, t_from);
}

double balloon_motion_Lambda(const balloon_motion *mo, int e)
{
  return mo->emat && e >= 1 && e <= mo->N ? mo->emat[e].Lambda : mo->mat.Lambda;
}

void balloon_motion_info_of(const balloon_motion *mo, balloon_motion_info *in)
{
  balloon_motion *w = (balloon_motion *)mo;
  const int N = mo->N;
  const double *y = N_VGetArrayPointer(mo->y);
  const double l0 = length_at(mo, mo->t), hs = l0 / N;
  evaluate(w, mo->t, y, NULL, 0);   /* the element tensions, positions */
  const double *r = mo->pos;
  memset(in, 0, sizeof *in);
  in->t = mo->t;
  in->h = height_at(mo, mo->t);
  in->l0 = l0;
  double p[2];
  for (int e = 1; e <= 2; e++) {
    const double *T = mo->T + 3 * e;
    p[e - 1] = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]);
  }
  in->pe = 1.5 * p[0] - 0.5 * p[1];
  double energy = 0.0;
  for (int e = 1; e <= N; e++) {
    const double lambda = element_stretch(r, e, hs);
    in->lambda_max = fmax(in->lambda_max, lambda);
    if (lambda > 1.0) energy += hs * balloon_tension_work(element_law(mo, e), 1.0, lambda);
  }
  for (int i = 0; i <= N; i++) {
    const double rho = hypot(r[3 * i], r[3 * i + 1]);
    in->r_max = fmax(in->r_max, rho);
    double dd = 0.0;
    for (int a = 0; a < 3; a++) dd += (r[3 * i + a] - mo->start[3 * i + a]) * (r[3 * i + a] - mo->start[3 * i + a]);
    in->distance = fmax(in->distance, sqrt(dd));
    if (i > 0 && i < N) {
      const double *v = y + 6 * (i - 1) + 3;
      energy += hs * (0.5 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) - 0.5 * rho * rho);
    }
  }
  in->axis_crossings = loop_count(r, N, -1, 0.0);
  in->energy = energy;
  in->Lambda_max = mo->mat.Lambda;
  for (int e = 1; mo->emat && e <= N; e++) {
    in->Lambda_max = fmax(in->Lambda_max, mo->emat[e].Lambda);
    if (mo->emat[e].Lambda > mo->mat.Lambda) in->front = hs * e;
  }
  long steps = 0;
  CVodeGetNumSteps(mo->cv, &steps);
  in->steps = steps;
  in->jacobians = mo->jacobians;
}

int balloon_motion_rhs(balloon_motion *mo, double t, const double *y, double *ydot)
{
  return evaluate(mo, t, y, ydot, 0) == 0 ? BALLOON_OK : BALLOON_EINVAL;
}

int balloon_motion_jacobian(balloon_motion *mo, double t, const double *y, double *J)
{
  evaluate(mo, t, y, NULL, 1);
  fill_dense(mo, J);
  return BALLOON_OK;
}

void motion_jacobian_band(balloon_motion *mo, const double *y, double *ab, int ldab, int off)
{
  evaluate(mo, mo->t, y, NULL, 1);
  for (int j = 1; j < mo->N; j++)
    for (int k = j - 1; k <= j + 1; k++) {
      if (k < 1 || k > mo->N - 1) continue;
      for (int a = 0; a < 6; a++)
        for (int c = 0; c < 6; c++) {
          const int row = 6 * (j - 1) + a, col = 6 * (k - 1) + c;
          ab[off + row - col + (size_t)col * ldab] = block_entry(mo, j, k, a, c);
        }
    }
}

const char *motion_nonsmooth(balloon_motion *mo, const double *y)
{
  const int N = mo->N;
  const double hs = length_at(mo, mo->t) / N;
  gather(mo, mo->t, y);
  const double *r = mo->pos;
  if (Lambda_tied(mo)) return "softened with Lambda = lambda_e: the string's first element sits at the law's kink";
  double last = 0.0;
  for (int e = 1; e <= N; e++) {
    const double lambda = element_stretch(r, e, hs);
    if (!(lambda > 1.0)) return "an element is slack: the law's kink at stretch 1";
    const double side = lambda - element_law(mo, e)->Lambda;
    if (mo->model.b > 0.0 && e > 1 && (side == 0.0 || (side > 0.0) != (last > 0.0)))
      return "the stretch crosses the fixed Lambda inside the string: elements beside the law's kink";
    last = side;
  }
  for (int i = 1; mo->model.dn > 0.0 && i < N; i++) {
    const double *ri = r + 3 * i, *v = y + 6 * (i - 1) + 3;
    double rp[3], w[3] = {v[0] - ri[1], v[1] + ri[0], v[2]}, n[3];
    for (int a = 0; a < 3; a++) rp[a] = (r[3 * (i + 1) + a] - r[3 * (i - 1) + a]) / (2.0 * hs);
    const double l2 = rp[0] * rp[0] + rp[1] * rp[1] + rp[2] * rp[2], rw = rp[0] * w[0] + rp[1] * w[1] + rp[2] * w[2];
    for (int a = 0; a < 3; a++) n[a] = l2 * w[a] - rw * rp[a];
    if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0) return "the drag |n| n at a node where n = 0 (not twice differentiable)";
  }
  return NULL;
}

/* φ's component c (0..5: Re x, y, z, Im x, y, z) at s by cubic Lagrange
 * interpolation on the four collocation points around it (rows of 7:
 * s, Re φ, Im φ, s ascending; repeated s at subdomain interfaces skipped) */
static double shape_at(const double *shape, int np, double s, int c)
{
  int j = 0;
  while (j + 1 < np && shape[7 * (j + 1)] < s) j++;
  int idx[4], k = 0;
  for (int q = j - 1; q <= j + 2 && k < 4; q++) {
    if (q < 0 || q >= np) continue;
    if (k > 0 && shape[7 * q] == shape[7 * idx[k - 1]]) continue;
    idx[k++] = q;
  }
  double v = 0.0;
  for (int a = 0; a < k; a++) {
    double w = 1.0;
    for (int b = 0; b < k; b++)
      if (b != a) w *= (s - shape[7 * idx[b]]) / (shape[7 * idx[a]] - shape[7 * idx[b]]);
    v += w * shape[7 * idx[a] + 1 + c];
  }
  return v;
}

int balloon_motion_disturb_mode(balloon_motion *mo, balloon_solver *s, const balloon_shot *shot, double A, int mode,
                                double *re, double *im)
{
  balloon_stability_opts o = balloon_stability_defaults();
  o.shapes = 1;
  o.points = 128;
  balloon_mode md[8];
  balloon_spectrum_info in;
  int st = balloon_spectrum(s, shot, &o, md, 8, &in);
  if (st != BALLOON_OK) return st;
  if (mode >= in.count) {   /* (not silently another) */
    balloon_modes_free(md, in.count);
    return BALLOON_EINVAL;
  }
  const int k = mode >= 0 ? mode : in.leading >= 0 ? in.leading : 0;
  const balloon_mode *m = &md[k];
  const int N = mo->N, np = in.shape_points;
  double *dr = calloc(3 * (size_t)(N + 1), sizeof(double)), *dv = calloc(3 * (size_t)(N + 1), sizeof(double));
  st = dr && dv ? BALLOON_OK : BALLOON_ENOMEM;
  if (st == BALLOON_OK) {
    /* the shape lives on the steady string's [0, l0]: the nodes at their share of it */
    for (int i = 1; i < N; i++) {
      const double si = shot->l0 * i / N;
      for (int c = 0; c < 3; c++) {
        const double pr = shape_at(m->shape, np, si, c), pi_ = shape_at(m->shape, np, si, 3 + c);
        dr[3 * i + c] = A * pr;
        dv[3 * i + c] = A * (m->re * pr - m->im * pi_);
      }
    }
    if (re) *re = m->re;
    if (im) *im = m->im;
    st = balloon_motion_disturb(mo, dr, dv);
  }
  free(dr);
  free(dv);
  balloon_modes_free(md, in.count);
  return st;
}

/* ---- a disturbance given as a shape ------------------------------------------ */

double balloon_shape_at(size_t n, const double *s, const double *v, double x)
{
  if (!v) return 0.0;
  size_t lo = 0, hi = n - 1;
  if (x <= s[0]) return v[0];
  if (x >= s[hi]) return v[hi];
  while (hi - lo > 1) {
    const size_t mid = lo + (hi - lo) / 2;
    if (s[mid] <= x) lo = mid;
    else hi = mid;
  }
  const double f = (0.5 * x - 0.5 * s[lo]) / (0.5 * s[hi] - 0.5 * s[lo]);   /* (halves: no overflow) */
  return (1.0 - f) * v[lo] + f * v[hi];   /* (no overflow for any finite values) */
}

int balloon_motion_disturb_shape(balloon_motion *mo, double l0, size_t n, const double *s, const double *const cols[6],
                                 double A, const char **why)
{
  const char *dummy;
  if (!why) why = &dummy;
  *why = NULL;
  if (n < 1 || !s || s[0] > 1e-6 * l0 || s[n - 1] < l0 * (1.0 - 1e-6)) {
    *why = "s does not run over the string's [0, l0]";
    return BALLOON_EINVAL;
  }
  const int N = balloon_motion_nodes(mo) - 1;
  double *dr = calloc(3 * (size_t)(N + 1), sizeof(double)), *dv = calloc(3 * (size_t)(N + 1), sizeof(double));
  if (!dr || !dv) {
    free(dr);
    free(dv);
    return BALLOON_ENOMEM;
  }
  /* the nodes at s_i = l0 i/N on the steady string */
  double most_d = 0.0, most_v = 0.0;
  for (int i = 1; i < N; i++) {
    const double si = l0 * i / N;
    for (int c = 0; c < 3; c++) {
      dr[3 * i + c] = balloon_shape_at(n, s, cols[c], si);
      dv[3 * i + c] = balloon_shape_at(n, s, cols[3 + c], si);
    }
    most_d = fmax(most_d, hypot(hypot(dr[3 * i], dr[3 * i + 1]), dr[3 * i + 2]));
    most_v = fmax(most_v, hypot(hypot(dv[3 * i], dv[3 * i + 1]), dv[3 * i + 2]));
  }
  const double most = most_d > 0.0 ? most_d : most_v;
  int rc = BALLOON_OK;
  if (!(most > 0.0)) {
    *why = "the shape is zero at every node";
    rc = BALLOON_EINVAL;
  } else if (!(most >= DBL_MIN) || !isfinite(A / most)) {
    *why = "the shape's largest value is too small to scale (below the least normal number)";
    rc = BALLOON_EINVAL;
  } else {
    for (size_t k = 0; k < 3 * (size_t)(N + 1); k++) {
      dr[k] *= A / most;
      dv[k] *= A / most;
    }
    rc = balloon_motion_disturb(mo, dr, dv);   /* (EINVAL, why NULL: the start refused) */
  }
  free(dr);
  free(dv);
  return rc;
}
