/* fuzz_shape.c — libFuzzer harness for the disturbance-shape reader
 * (src/scene/shape_file.c, `simulate --disturb-shape`).
 *
 * Every input is a CSV file's bytes, handed over without a terminating
 * NUL.  The reader must never crash, leak or read out of bounds (ASan,
 * UBSan); a refusal must say why; an accepted table must have at least two
 * points, s strictly increasing and finite values, and interpolate within
 * its values.  Build and run: tests/fuzz/run [SECONDS]. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/motion.h"
#include "shape_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  char *copy = malloc(size ? size : 1);   /* exactly size bytes: a read past them is ASan's */
  if (!copy) return 0;
  memcpy(copy, data, size);
  balloon_shape_table t;
  char why[256] = "";
  if (balloon_shape_parse(copy, size, &t, why, sizeof why) != 0) {
    if (!why[0]) {
      fprintf(stderr, "a refusal without a reason\n");
      abort();
    }
  } else {
    if (t.n < 2) abort();
    for (size_t i = 0; i < t.n; i++) {
      if (!isfinite(t.s[i]) || (i > 0 && !(t.s[i] > t.s[i - 1]))) abort();
      for (int c = 0; c < 6; c++) {
        const double *v = c < 3 ? t.d[c] : t.v[c - 3];
        if (v && !isfinite(v[i])) abort();
      }
    }
    const double mid = 0.5 * (t.s[0] + t.s[t.n - 1]);
    for (int c = 0; c < 6; c++) {
      const double *v = c < 3 ? t.d[c] : t.v[c - 3];
      const double at = balloon_shape_at(t.n, t.s, v, mid);
      if (!v) {
        if (at != 0.0) abort();
        continue;
      }
      double lo = INFINITY, hi = -INFINITY;
      for (size_t i = 0; i < t.n; i++) {
        lo = fmin(lo, v[i]);
        hi = fmax(hi, v[i]);
      }
      if (!(at >= lo - 1e-12 * fabs(lo) && at <= hi + 1e-12 * fabs(hi))) abort();
    }
    balloon_shape_table_free(&t);
  }
  free(copy);
  return 0;
}
