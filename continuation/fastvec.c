/* fastvec.c — SUNDIALS's serial N_Vector with its arithmetic compiled here.
 *
 * Debian's libsundials-nvecserial 6.4 is built without optimisation: every
 * element of every vector operation goes through the stack (see its
 * disassembly), and on the 4- to 28-component vectors of a balloon shot the vector
 * operations took most of a trace's time (docs/continuation.md measures it).  The
 * vectors made here are the library's own serial vectors — same content,
 * N_VGetArrayPointer, clone and destroy — with the arithmetic operations
 * CVODES and KINSOL call replaced by the same loops compiled with our flags,
 * and the fused operations (linear combination, scale-add-multi, …) that the
 * serial vector leaves off by default provided, so that CVODES makes one
 * call where it made one per vector.  Every operation keeps the semantics
 * the SUNDIALS documentation gives it (operands may alias, element-wise). */
#include "fastvec.h"

#include <math.h>

#include <nvector/nvector_serial.h>

/* The element-wise loops the integrators call most (linear sums: CVODE's
 * predictor alone makes q(q + 1)/2 a step) in AVX2 where the machine has
 * it, chosen when the library loads: each element is the same product and
 * sum either way, to the last bit. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define WIDE __attribute__((target_clones("avx2", "default")))
#else
#define WIDE
#endif

static inline sunindextype len(N_Vector v) { return NV_LENGTH_S(v); }
static inline double *dat(N_Vector v) { return NV_DATA_S(v); }

WIDE static void linearsum(double a, N_Vector x, double b, N_Vector y, N_Vector z)
{
  const double *xd = dat(x), *yd = dat(y);
  double *zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

static void constant(double c, N_Vector z)
{
  double *zd = dat(z);
  for (sunindextype i = 0, n = len(z); i < n; i++) zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z)
{
  const double *xd = dat(x), *yd = dat(y);
  double *zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; i++) zd[i] = xd[i] * yd[i];
}

static void divide(N_Vector x, N_Vector y, N_Vector z)
{
  const double *xd = dat(x), *yd = dat(y);
  double *zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; i++) zd[i] = xd[i] / yd[i];
}

WIDE static void scale(double c, N_Vector x, N_Vector z)
{
  const double *xd = dat(x);
  double *zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; i++) zd[i] = c * xd[i];
}

static void absolute(N_Vector x, N_Vector z)
{
  const double *xd = dat(x);
  double *zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; i++) zd[i] = fabs(xd[i]);
}

static void inv(N_Vector x, N_Vector z)
{
  const double *xd = dat(x);
  double *zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; i++) zd[i] = 1.0 / xd[i];
}

static void addconst(N_Vector x, double b, N_Vector z)
{
  const double *xd = dat(x);
  double *zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; i++) zd[i] = xd[i] + b;
}

static double dotprod(N_Vector x, N_Vector y)
{
  const double *xd = dat(x), *yd = dat(y);
  double s = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; i++) s += xd[i] * yd[i];
  return s;
}

static double maxnorm(N_Vector x)
{
  const double *xd = dat(x);
  double m = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; i++) {
    double a = fabs(xd[i]);
    if (a > m) m = a;
  }
  return m;
}

static double wsqrsum(N_Vector x, N_Vector w)
{
  const double *xd = dat(x), *wd = dat(w);
  double s = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; i++) {
    double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static double wsqrsummask(N_Vector x, N_Vector w, N_Vector id)
{
  const double *xd = dat(x), *wd = dat(w), *md = dat(id);
  double s = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; i++)
    if (md[i] > 0.0) {
      double p = xd[i] * wd[i];
      s += p * p;
    }
  return s;
}

static double wrmsnorm(N_Vector x, N_Vector w) { return sqrt(wsqrsum(x, w) / (double)len(x)); }

static double wrmsnormmask(N_Vector x, N_Vector w, N_Vector id)
{
  return sqrt(wsqrsummask(x, w, id) / (double)len(x));
}

static double vmin(N_Vector x)
{
  const double *xd = dat(x);
  double m = xd[0];
  for (sunindextype i = 1, n = len(x); i < n; i++)
    if (xd[i] < m) m = xd[i];
  return m;
}

static double wl2norm(N_Vector x, N_Vector w) { return sqrt(wsqrsum(x, w)); }

static double l1norm(N_Vector x)
{
  const double *xd = dat(x);
  double s = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; i++) s += fabs(xd[i]);
  return s;
}

static void compare(double c, N_Vector x, N_Vector z)
{
  const double *xd = dat(x);
  double *zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; i++) zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static booleantype invtest(N_Vector x, N_Vector z)
{
  const double *xd = dat(x);
  double *zd = dat(z);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0, n = len(x); i < n; i++) {
    if (xd[i] == 0.0) ok = SUNFALSE;
    else zd[i] = 1.0 / xd[i];
  }
  return ok;
}

/* z = Σ c_i X_i; z may be X[0] (each element is read before it is written) */
static int linearcombination(int nv, double *c, N_Vector *X, N_Vector z)
{
  double *zd = dat(z);
  const sunindextype n = len(z);
  if (nv == 1) {
    scale(c[0], X[0], z);
    return 0;
  }
  if (nv == 2) {
    linearsum(c[0], X[0], c[1], X[1], z);
    return 0;
  }
  for (sunindextype j = 0; j < n; j++) {
    double s = 0.0;
    for (int i = 0; i < nv; i++) s += c[i] * dat(X[i])[j];
    zd[j] = s;
  }
  return 0;
}

/* Z_i = a_i x + Y_i; Z_i may be Y_i, and x is read once per element */
WIDE static int scaleaddmulti(int nv, double *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
  const double *xd = dat(x);
  const sunindextype n = len(x);
  for (sunindextype j = 0; j < n; j++) {
    const double xj = xd[j];
    for (int i = 0; i < nv; i++) dat(Z[i])[j] = a[i] * xj + dat(Y[i])[j];
  }
  return 0;
}

static int dotprodmulti(int nv, N_Vector x, N_Vector *Y, double *d)
{
  for (int i = 0; i < nv; i++) d[i] = dotprod(x, Y[i]);
  return 0;
}

static int linearsumvectorarray(int nv, double a, N_Vector *X, double b, N_Vector *Y, N_Vector *Z)
{
  for (int i = 0; i < nv; i++) linearsum(a, X[i], b, Y[i], Z[i]);
  return 0;
}

static int scalevectorarray(int nv, double *c, N_Vector *X, N_Vector *Z)
{
  for (int i = 0; i < nv; i++) scale(c[i], X[i], Z[i]);
  return 0;
}

static int constvectorarray(int nv, double c, N_Vector *Z)
{
  for (int i = 0; i < nv; i++) constant(c, Z[i]);
  return 0;
}

static int wrmsnormvectorarray(int nv, N_Vector *X, N_Vector *W, double *nrm)
{
  for (int i = 0; i < nv; i++) nrm[i] = wrmsnorm(X[i], W[i]);
  return 0;
}

static int wrmsnormmaskvectorarray(int nv, N_Vector *X, N_Vector *W, N_Vector id, double *nrm)
{
  for (int i = 0; i < nv; i++) nrm[i] = wrmsnormmask(X[i], W[i], id);
  return 0;
}

/* Z[j][i] = a_j X[i] + Y[j][i] */
static int scaleaddmultivectorarray(int nvec, int nsum, double *a, N_Vector *X, N_Vector **Y, N_Vector **Z)
{
  for (int i = 0; i < nvec; i++) {
    const double *xd = dat(X[i]);
    for (sunindextype k = 0, n = len(X[i]); k < n; k++) {
      const double xk = xd[k];
      for (int j = 0; j < nsum; j++) dat(Z[j][i])[k] = a[j] * xk + dat(Y[j][i])[k];
    }
  }
  return 0;
}

/* Z[i] = Σ_j c_j X[j][i] */
static int linearcombinationvectorarray(int nvec, int nsum, double *c, N_Vector **X, N_Vector *Z)
{
  for (int i = 0; i < nvec; i++) {
    double *zd = dat(Z[i]);
    for (sunindextype k = 0, n = len(Z[i]); k < n; k++) {
      double s = 0.0;
      for (int j = 0; j < nsum; j++) s += c[j] * dat(X[j][i])[k];
      zd[k] = s;
    }
  }
  return 0;
}

static booleantype invtestlocal(N_Vector x, N_Vector z) { return invtest(x, z); }

N_Vector cont_fastvec_new(long n, SUNContext ctx)
{
  N_Vector v = N_VNew_Serial((sunindextype)n, ctx);
  if (!v) return NULL;
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linearsum;
  o->nvconst = constant;
  o->nvprod = prod;
  o->nvdiv = divide;
  o->nvscale = scale;
  o->nvabs = absolute;
  o->nvinv = inv;
  o->nvaddconst = addconst;
  o->nvdotprod = dotprod;
  o->nvmaxnorm = maxnorm;
  o->nvwrmsnorm = wrmsnorm;
  o->nvwrmsnormmask = wrmsnormmask;
  o->nvmin = vmin;
  o->nvwl2norm = wl2norm;
  o->nvl1norm = l1norm;
  o->nvcompare = compare;
  o->nvinvtest = invtest;
  /* constrmask and minquotient (constraints; unused here) stay the library's */
  o->nvlinearcombination = linearcombination;
  o->nvscaleaddmulti = scaleaddmulti;
  o->nvdotprodmulti = dotprodmulti;
  o->nvlinearsumvectorarray = linearsumvectorarray;
  o->nvscalevectorarray = scalevectorarray;
  o->nvconstvectorarray = constvectorarray;
  o->nvwrmsnormvectorarray = wrmsnormvectorarray;
  o->nvwrmsnormmaskvectorarray = wrmsnormmaskvectorarray;
  o->nvscaleaddmultivectorarray = scaleaddmultivectorarray;
  o->nvlinearcombinationvectorarray = linearcombinationvectorarray;
  o->nvdotprodlocal = dotprod;
  o->nvmaxnormlocal = maxnorm;
  o->nvminlocal = vmin;
  o->nvl1normlocal = l1norm;
  o->nvinvtestlocal = invtestlocal;
  o->nvwsqrsumlocal = wsqrsum;
  o->nvwsqrsummasklocal = wsqrsummask;
  return v;
}
