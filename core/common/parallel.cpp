#include "common/parallel.h"

#include "common/simd_clones.h"

namespace depostress {

DEPOSTRESS_SIMD_CLONES double fixed_order_sum(const double* a, long n) {
  double acc[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  long i = 0;
  for (; i + 8 <= n; i += 8)
    for (int l = 0; l < 8; ++l) acc[l] += a[i + l];  // lane l sums a[l], a[l + 8], ...
  for (int l = 0; i < n; ++i, ++l) acc[l] += a[i];
  return ((acc[0] + acc[4]) + (acc[2] + acc[6])) + ((acc[1] + acc[5]) + (acc[3] + acc[7]));
}

}  // namespace depostress
