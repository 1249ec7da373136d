/* crossdyn: whether values are finite, in one vectorised sweep
 * (finite_impl.h). */
#include <stdint.h>
#include <string.h>

#include "core/finite_impl.h"
#include "core/simd_impl.h"

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("tree-vectorize")
#endif

/* A double is finite iff its exponent bits are not all ones; read as
 * integers, so that no branch ends the loop and it vectorises. */
XD_VECTOR_CLONES
static long any_nonfinite(const double *restrict x, size_t n,
                          uint64_t limit) {
  long bad = 0;
  for (size_t i = 0; i < n; ++i) {
    uint64_t b;
    memcpy(&b, &x[i], sizeof b);
    bad |= (b & ~(UINT64_C(1) << 63)) >= limit;
  }
  return bad;
}

enum { XD_EXP_ALL = 0x7ff };

int xd_all_finite(const double *x, size_t n) {
  return !any_nonfinite(x, n, (uint64_t)XD_EXP_ALL << 52);
}

int xd_all_squarable(const double *x, size_t n) {
  /* |x| < 2^511: x^2 < 2^1022 */
  return !any_nonfinite(x, n, (uint64_t)(1023 + 511) << 52);
}
