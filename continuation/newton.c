/* newton.c — KINSOL driving Newton's method with an exact, cached Jacobian.
 *
 * KINSOL asks for F and for J separately; the problem gives both at once.
 * Each residual call therefore evaluates fdf and keeps J, keyed by the
 * exact u, and the Jacobian call that follows at the same u is free.
 * KINSetMaxSetupCalls(1) makes every iteration a full Newton step with a
 * fresh Jacobian.  Sparse systems go to KLU, which keeps its symbolic
 * analysis from one Jacobian to the next. */
#include "cont/newton.h"

#include "fastvec.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

struct cont_newton {
  int n;
  SUNContext ctx;
  void *kin;
  N_Vector u, scale, constraints;
  int constrained;          /* constraints set on KINSOL now */
  SUNMatrix J;
  SUNLinearSolver LS;
  const cont_system *sys;
  double *u_cached, *J_cached, *F_cached;
  long nnz;                 /* sparse: the pattern, else 0 */
  long *colptr, *rowind;
  int cached;
  long evals;
};

const char *cont_strerror(int status)
{
  switch ((cont_status)status) {
  case CONT_OK: return "success";
  case CONT_EFUNC: return "the residual could not be evaluated";
  case CONT_ENOCONV: return "Newton's method did not converge";
  case CONT_ENOMEM: return "out of memory";
  case CONT_EINVAL: return "invalid argument";
  case CONT_CONTINUE: return "not done yet";
  }
  return "unknown status";
}

cont_newton_opts cont_newton_defaults(void)
{
  cont_newton_opts o = {1e-10, 1e-8, 1e-14, 0.0, 40, 1, NULL};
  return o;
}

static void quiet(int code, const char *module, const char *fn, char *msg, void *data)
{
  (void)code; (void)module; (void)fn; (void)msg; (void)data;
}

static void quiet_info(const char *module, const char *fn, char *msg, void *data)
{
  (void)module; (void)fn; (void)msg; (void)data;
}

static int eval(cont_newton *nw, const double *u)
{
  const int n = nw->n;
  if (nw->cached && memcmp(u, nw->u_cached, sizeof(double) * n) == 0) return 0;
  nw->evals++;
  nw->cached = 0;
  if (nw->sys->fdf(u, nw->F_cached, nw->J_cached, nw->sys->params) != 0) return 1;
  memcpy(nw->u_cached, u, sizeof(double) * n);
  nw->cached = 1;
  return 0;
}

static int kin_f(N_Vector U, N_Vector F, void *data)
{
  cont_newton *nw = data;
  if (eval(nw, N_VGetArrayPointer(U))) return 1;
  memcpy(N_VGetArrayPointer(F), nw->F_cached, sizeof(double) * nw->n);
  return 0;
}

static int kin_jac(N_Vector U, N_Vector F, SUNMatrix J, void *data, N_Vector t1, N_Vector t2)
{
  (void)F; (void)t1; (void)t2;
  cont_newton *nw = data;
  if (eval(nw, N_VGetArrayPointer(U))) return 1;
  if (nw->nnz) {
    /* KINSOL zeroes the matrix, pattern included, before each call */
    sunindextype *ptr = SUNSparseMatrix_IndexPointers(J), *ind = SUNSparseMatrix_IndexValues(J);
    for (int j = 0; j <= nw->n; j++) ptr[j] = nw->colptr[j];
    for (long k = 0; k < nw->nnz; k++) ind[k] = nw->rowind[k];
    memcpy(SUNSparseMatrix_Data(J), nw->J_cached, sizeof(double) * (size_t)nw->nnz);
    return 0;
  }
  for (int j = 0; j < nw->n; j++)
    memcpy(SUNDenseMatrix_Column(J, j), nw->J_cached + (size_t)nw->n * j, sizeof(double) * nw->n);
  return 0;
}

static cont_newton *create(int n, const cont_pattern *pattern)
{
  cont_newton *nw = calloc(1, sizeof *nw);
  if (!nw) return NULL;
  nw->n = n;
  nw->nnz = pattern ? pattern->nnz : 0;
  nw->u_cached = calloc((size_t)n, sizeof(double));
  nw->F_cached = calloc((size_t)n, sizeof(double));
  nw->J_cached = calloc(pattern ? (size_t)pattern->nnz : (size_t)n * n, sizeof(double));
  if (!nw->u_cached || !nw->F_cached || !nw->J_cached) goto fail;
  if (pattern) {
    nw->colptr = malloc(sizeof(long) * (size_t)(n + 1));
    nw->rowind = malloc(sizeof(long) * (size_t)pattern->nnz);
    if (!nw->colptr || !nw->rowind) goto fail;
    memcpy(nw->colptr, pattern->colptr, sizeof(long) * (size_t)(n + 1));
    memcpy(nw->rowind, pattern->rowind, sizeof(long) * (size_t)pattern->nnz);
  }
  if (SUNContext_Create(NULL, &nw->ctx) != 0) goto fail;
  nw->u = cont_fastvec_new(n, nw->ctx);
  nw->scale = cont_fastvec_new(n, nw->ctx);
  nw->constraints = cont_fastvec_new(n, nw->ctx);
  nw->J = pattern ? SUNSparseMatrix(n, n, pattern->nnz, CSC_MAT, nw->ctx) : SUNDenseMatrix(n, n, nw->ctx);
  if (!nw->u || !nw->scale || !nw->constraints || !nw->J) goto fail;
  N_VConst(0.0, nw->u);
  N_VConst(1.0, nw->scale);
  nw->LS = pattern ? SUNLinSol_KLU(nw->u, nw->J, nw->ctx) : SUNLinSol_Dense(nw->u, nw->J, nw->ctx);
  nw->kin = KINCreate(nw->ctx);
  if (!nw->LS || !nw->kin) goto fail;
  if (KINInit(nw->kin, kin_f, nw->u) != KIN_SUCCESS) goto fail;
  if (KINSetLinearSolver(nw->kin, nw->LS, nw->J) != KIN_SUCCESS) goto fail;
  KINSetJacFn(nw->kin, kin_jac);
  KINSetUserData(nw->kin, nw);
  KINSetErrHandlerFn(nw->kin, quiet, NULL);
  KINSetInfoHandlerFn(nw->kin, quiet_info, NULL);
  KINSetPrintLevel(nw->kin, 0);
  KINSetMaxSetupCalls(nw->kin, 1);
  return nw;
fail:
  cont_newton_free(nw);
  return NULL;
}

cont_newton *cont_newton_create(int n) { return create(n, NULL); }

cont_newton *cont_newton_create_sparse(int n, const cont_pattern *pattern)
{
  if (!pattern || pattern->nnz <= 0 || pattern->colptr[n] != pattern->nnz) return NULL;
  return create(n, pattern);
}

void cont_newton_free(cont_newton *nw)
{
  if (!nw) return;
  if (nw->kin) KINFree(&nw->kin);
  if (nw->LS) SUNLinSolFree(nw->LS);
  if (nw->J) SUNMatDestroy(nw->J);
  if (nw->u) N_VDestroy(nw->u);
  if (nw->scale) N_VDestroy(nw->scale);
  if (nw->constraints) N_VDestroy(nw->constraints);
  if (nw->ctx) SUNContext_Free(&nw->ctx);
  free(nw->u_cached);
  free(nw->F_cached);
  free(nw->J_cached);
  free(nw->colptr);
  free(nw->rowind);
  free(nw);
}

static double max_abs(const double *v, int n)
{
  double m = 0.0;
  for (int i = 0; i < n; i++) {
    double a = fabs(v[i]);
    if (!(a <= m)) m = a;     /* NaN propagates */
  }
  return m;
}

int cont_newton_solve(cont_newton *nw, const cont_system *sys, double *u,
                      const cont_newton_opts *opts, cont_newton_stats *stats)
{
  if (sys->n != nw->n || (sys->pattern != NULL) != (nw->nnz != 0)) return CONT_EINVAL;
  if (sys->pattern && (sys->pattern->nnz != nw->nnz
                       || memcmp(sys->pattern->colptr, nw->colptr, sizeof(long) * (size_t)(nw->n + 1))
                       || memcmp(sys->pattern->rowind, nw->rowind, sizeof(long) * (size_t)nw->nnz)))
    return CONT_EINVAL;
  cont_newton_opts o = opts ? *opts : cont_newton_defaults();
  nw->sys = sys;
  nw->cached = 0;
  nw->evals = 0;
  memcpy(N_VGetArrayPointer(nw->u), u, sizeof(double) * nw->n);
  KINSetFuncNormTol(nw->kin, o.ftol);
  KINSetScaledStepTol(nw->kin, o.steptol);
  KINSetNumMaxIters(nw->kin, o.max_iter);
  KINSetMaxNewtonStep(nw->kin, o.max_step > 0.0 ? o.max_step : 0.0);
  if (o.constraints) {
    memcpy(N_VGetArrayPointer(nw->constraints), o.constraints, sizeof(double) * nw->n);
    KINSetConstraints(nw->kin, nw->constraints);
    nw->constrained = 1;
  } else if (nw->constrained) {
    KINSetConstraints(nw->kin, NULL);   /* KINSOL keeps the last ones: remove them */
    nw->constrained = 0;
  }
  int flag = KINSol(nw->kin, nw->u, o.linesearch ? KIN_LINESEARCH : KIN_NONE, nw->scale, nw->scale);
  long nni = 0;
  KINGetNumNonlinSolvIters(nw->kin, &nni);
  memcpy(u, N_VGetArrayPointer(nw->u), sizeof(double) * nw->n);

  /* The computed residual carries the problem's own evaluation error
   * (for shooting: the integrator's).  An iteration that stalls at that
   * floor, below opts->accept, has converged as far as it can. */
  int status;
  double res = INFINITY;
  if (eval(nw, u) == 0) res = max_abs(nw->F_cached, nw->n);
  if (res <= o.accept)
    status = CONT_OK;
  else if (flag == KIN_SYSFUNC_FAIL || flag == KIN_FIRST_SYSFUNC_ERR || flag == KIN_REPTD_SYSFUNC_ERR)
    status = CONT_EFUNC;
  else
    status = CONT_ENOCONV;
  if (stats) {
    stats->iterations = (int)nni;
    stats->evals = nw->evals;
    stats->residual = res;
    stats->kinsol_flag = flag;
  }
  return status;
}


const double *cont_newton_jacobian(const cont_newton *nw) { return nw->cached ? nw->J_cached : NULL; }
const double *cont_newton_residual(const cont_newton *nw) { return nw->cached ? nw->F_cached : NULL; }
