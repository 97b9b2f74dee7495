/* test_fastvec.c — the toolkit's vector arithmetic (continuation/fastvec.c)
 * against SUNDIALS's own serial vector, operation by operation, on vectors
 * of the lengths a shot uses, with the operands aliased as CVODES aliases
 * them (z = x, Z_i = Y_i, z = X[0]). */
#include "check.h"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "fastvec.h"

enum { NV = 4 };

static SUNContext ctx;

static void fill(N_Vector v, int seed)
{
  double *d = N_VGetArrayPointer(v);
  for (long i = 0; i < N_VGetLength(v); i++) d[i] = sin(1.3 * (double)(i + 1) * (seed + 1)) + 0.1 * seed;
}

static void assert_same(N_Vector a, N_Vector b, const char *what)
{
  const double *x = N_VGetArrayPointer(a), *y = N_VGetArrayPointer(b);
  for (long i = 0; i < N_VGetLength(a); i++)
    if (!(fabs(x[i] - y[i]) <= 1e-15 * (1.0 + fabs(y[i]))))
      fail_msg("%s: element %ld is %.17g, the library's %.17g", what, i, x[i], y[i]);
}

/* one operation on both kinds of vector, the results compared */
static void compare_ops(long n)
{
  N_Vector f[NV], s[NV], fz, sz;
  for (int k = 0; k < NV; k++) {
    f[k] = cont_fastvec_new(n, ctx);
    s[k] = N_VNew_Serial(n, ctx);
    fill(f[k], k);
    fill(s[k], k);
  }
  fz = N_VClone(f[0]);   /* a clone keeps the fast operations */
  sz = N_VClone(s[0]);
  assert_ptr_equal(fz->ops->nvlinearsum, f[0]->ops->nvlinearsum);
  assert_ptr_not_equal(fz->ops->nvlinearsum, sz->ops->nvlinearsum);

  N_VLinearSum(0.7, f[1], -1.3, f[2], fz);
  N_VLinearSum(0.7, s[1], -1.3, s[2], sz);
  assert_same(fz, sz, "linear sum");
  N_VLinearSum(1.0, f[1], 1.0, f[2], f[1]);        /* z = x, as in the Nordsieck predictor */
  N_VLinearSum(1.0, s[1], 1.0, s[2], s[1]);
  assert_same(f[1], s[1], "linear sum in place");
  N_VScale(-2.5, f[2], fz);
  N_VScale(-2.5, s[2], sz);
  assert_same(fz, sz, "scale");
  N_VProd(f[1], f[2], fz);
  N_VProd(s[1], s[2], sz);
  assert_same(fz, sz, "product");
  N_VDiv(f[1], f[3], fz);
  N_VDiv(s[1], s[3], sz);
  assert_same(fz, sz, "division");
  N_VAbs(f[2], fz);
  N_VAbs(s[2], sz);
  assert_same(fz, sz, "abs");
  N_VInv(f[3], fz);
  N_VInv(s[3], sz);
  assert_same(fz, sz, "inverse");
  N_VAddConst(f[2], 0.25, fz);
  N_VAddConst(s[2], 0.25, sz);
  assert_same(fz, sz, "add constant");
  N_VCompare(0.5, f[2], fz);
  N_VCompare(0.5, s[2], sz);
  assert_same(fz, sz, "compare");
  N_VConst(3.0, fz);
  N_VConst(3.0, sz);
  assert_same(fz, sz, "constant");

  assert_rel(N_VDotProd(f[1], f[2]), N_VDotProd(s[1], s[2]), 1e-14, 1.0);
  assert_rel(N_VMaxNorm(f[2]), N_VMaxNorm(s[2]), 1e-15, 1.0);
  assert_rel(N_VWrmsNorm(f[1], f[3]), N_VWrmsNorm(s[1], s[3]), 1e-14, 1.0);
  assert_rel(N_VWL2Norm(f[1], f[3]), N_VWL2Norm(s[1], s[3]), 1e-14, 1.0);
  assert_rel(N_VL1Norm(f[1]), N_VL1Norm(s[1]), 1e-14, 1.0);
  assert_rel(N_VMin(f[2]), N_VMin(s[2]), 0.0, 1.0);
  N_VCompare(0.5, f[3], fz);                         /* a mask of 0s and 1s */
  N_VCompare(0.5, s[3], sz);
  assert_rel(N_VWrmsNormMask(f[1], f[2], fz), N_VWrmsNormMask(s[1], s[2], sz), 1e-14, 1.0);
  assert_int_equal(N_VInvTest(f[2], fz), N_VInvTest(s[2], sz));

  /* fused: z = Σ c_i X_i with z = X[0]; Z_i = a_i x + Y_i with Z_i = Y_i */
  double c[3] = {0.5, -1.25, 2.0};
  N_Vector X1[3] = {f[1], f[2], f[3]}, X2[3] = {s[1], s[2], s[3]};
  N_VLinearCombination(3, c, X1, f[1]);
  N_VLinearCombination(3, c, X2, s[1]);
  assert_same(f[1], s[1], "linear combination onto X[0]");
  N_Vector Y1[2] = {f[2], f[3]}, Y2[2] = {s[2], s[3]};
  N_VScaleAddMulti(2, c, f[0], Y1, Y1);
  N_VScaleAddMulti(2, c, s[0], Y2, Y2);
  assert_same(f[2], s[2], "scale-add-multi, first");
  assert_same(f[3], s[3], "scale-add-multi, second");
  double d1[2], d2[2];
  N_VDotProdMulti(2, f[0], Y1, d1);
  N_VDotProdMulti(2, s[0], Y2, d2);
  assert_rel(d1[1], d2[1], 1e-14, 1.0);
  double n1[2], n2[2];
  N_Vector W1[2] = {f[0], f[0]}, W2[2] = {s[0], s[0]};
  N_VWrmsNormVectorArray(2, Y1, W1, n1);
  N_VWrmsNormVectorArray(2, Y2, W2, n2);
  assert_rel(n1[0], n2[0], 1e-14, 1.0);
  assert_rel(n1[1], n2[1], 1e-14, 1.0);

  for (int k = 0; k < NV; k++) {
    N_VDestroy(f[k]);
    N_VDestroy(s[k]);
  }
  N_VDestroy(fz);
  N_VDestroy(sz);
}

static void same_as_the_library(void **state)
{
  (void)state;
  const long lengths[] = {1, 4, 6, 12, 18, 24, 28, 255};
  for (size_t i = 0; i < sizeof lengths / sizeof *lengths; i++) compare_ops(lengths[i]);
}

int main(void)
{
  if (SUNContext_Create(NULL, &ctx) != 0) return 1;
  const struct CMUnitTest tests[] = {cmocka_unit_test(same_as_the_library)};
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  SUNContext_Free(&ctx);
  return rc;
}
