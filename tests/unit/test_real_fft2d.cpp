// The padded FFT engine (substrate/real_fft2d.h): its sizes and its pruned transforms.
#include "substrate/real_fft2d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ds = depostress;

TEST(RealFft2d, FastSizesAre7SmoothOrANearPowerOfTwo) {
  EXPECT_EQ(ds::RealFft2d::fast_size(1), 1);
  EXPECT_EQ(ds::RealFft2d::fast_size(121), 128);  // 5.8 % above 121: within 6 %, taken (not 125)
  EXPECT_EQ(ds::RealFft2d::fast_size(249), 256);  // 2.8 % above: the power of two (was 250)
  EXPECT_EQ(ds::RealFft2d::fast_size(241), 243);  // 256 is 6.2 % above: 3^5
  EXPECT_EQ(ds::RealFft2d::fast_size(97), 98);    // 2 7^2; 128 is far
  EXPECT_EQ(ds::RealFft2d::fast_size(11), 12);
  for (int n = 1; n < 600; ++n) {
    const int m = ds::RealFft2d::fast_size(n);
    EXPECT_GE(m, n);
    int r = m;
    for (int f : {2, 3, 5, 7})
      while (r % f == 0) r /= f;
    EXPECT_EQ(r, 1) << n;
  }
}

TEST(RealFft2d, PrunedTransformsAreTheFullOnesOnTheirRows) {
  // A 30 x 27 request (sizes 30 x 27): input rows 0..10 nonzero, output rows 6..18 read.
  ds::RealFft2d full(30, 27), pruned(30, 27);
  ASSERT_EQ(full.ny(), 27);
  const int rows_in = 11, row0 = 6, rows = 13;
  std::vector<double> input(full.n_real(), 0.0);
  for (int j = 0; j < rows_in; ++j)
    for (int i = 0; i < full.nx(); ++i) input[j * full.nx() + i] = std::sin(0.7 * i + 1.3 * j) + 0.1 * i * j;
  std::copy(input.begin(), input.end(), full.real());
  std::copy(input.begin(), input.end(), pruned.real());
  for (int j = rows_in; j < pruned.ny(); ++j)  // never read by forward_rows
    for (int i = 0; i < pruned.nx(); ++i) pruned.real()[j * pruned.nx() + i] = 1e300;
  for (int pass = 0; pass < 2; ++pass) {  // the second reuses the plans
    std::copy(input.begin(), input.begin() + rows_in * full.nx(), pruned.real());
    std::copy(input.begin(), input.end(), full.real());
    full.forward(), pruned.forward_rows(rows_in);
    double peak = 0.0, worst = 0.0;
    for (std::size_t q = 0; q < full.n_spec(); ++q)
      peak = std::max(peak, std::abs(full.spec()[q])), worst = std::max(worst, std::abs(full.spec()[q] - pruned.spec()[q]));
    EXPECT_LT(worst, 1e-13 * peak);
    full.inverse(), pruned.inverse_rows(row0, rows);
    peak = worst = 0.0;
    for (int j = row0; j < row0 + rows; ++j)
      for (int i = 0; i < full.nx(); ++i) {
        const std::size_t q = static_cast<std::size_t>(j) * full.nx() + i;
        peak = std::max(peak, std::abs(full.real()[q]));
        worst = std::max(worst, std::abs(full.real()[q] - pruned.real()[q]));
      }
    EXPECT_LT(worst, 1e-13 * peak);
    EXPECT_NEAR(full.real()[row0 * full.nx() + 3] / full.n_real(), input[row0 * full.nx() + 3], 1e-12);
  }
  EXPECT_THROW(pruned.forward_rows(0), std::invalid_argument);
  EXPECT_THROW(pruned.inverse_rows(20, 9), std::invalid_argument);
}
