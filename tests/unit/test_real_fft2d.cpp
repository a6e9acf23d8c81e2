// The padded FFT engine (substrate/real_fft2d.h): its sizes and its pruned transforms.
#include "substrate/real_fft2d.h"

#include <fftw3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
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

TEST(RealFft2d, AForwardIntoItsOwnSpectrumIsTheForwardIntoSpecBitForBit) {
  // FftPlane keeps each force's load spectrum in a buffer of make_spectrum() that the pruned
  // forward writes directly (FFTW's new-array execution of the same plans).
  ds::RealFft2d fft(40, 36);
  const int rows_in = 15;
  std::vector<double> input(static_cast<std::size_t>(rows_in) * fft.nx());
  for (std::size_t q = 0; q < input.size(); ++q) input[q] = std::cos(0.37 * q) + 1e-3 * q;
  std::copy(input.begin(), input.end(), fft.real());
  fft.forward_rows(rows_in);
  const std::vector<std::complex<double>> expected(fft.spec(), fft.spec() + fft.n_spec());
  std::fill(fft.spec(), fft.spec() + fft.n_spec(), std::complex<double>(7.0, -7.0));
  ds::RealFft2d::Spectrum own = fft.make_spectrum();
  std::copy(input.begin(), input.end(), fft.real());
  fft.forward_rows(rows_in, own.get());
  for (std::size_t q = 0; q < fft.n_spec(); ++q) {
    ASSERT_EQ(own[q], expected[q]) << q;
    ASSERT_EQ(fft.spec()[q], std::complex<double>(7.0, -7.0)) << q;  // spec() untouched
  }
  // A buffer aligned otherwise than spec() is refused (FFTW would run the plans wrong); an FFTW
  // built without SIMD has one alignment class only, and then nothing is to refuse.
  std::vector<std::complex<double>> plain(fft.n_spec() + 1);
  double* odd_d = reinterpret_cast<double*>(plain.data()) + 1;
  std::complex<double>* odd = reinterpret_cast<std::complex<double>*>(odd_d);
  if (fftw_alignment_of(odd_d) != fftw_alignment_of(reinterpret_cast<double*>(fft.spec()))) {
    EXPECT_THROW(fft.forward_rows(rows_in, odd), std::invalid_argument);
  }
}

TEST(RealFft2d, AnAssignedProductIsTheAccumulatedOneAfterAClear) {
  ds::RealFft2d fft(12, 10);
  const std::size_t n = fft.n_spec();
  std::vector<double> kernel(n);
  std::vector<std::complex<double>> ckernel(n), load(n);
  for (std::size_t q = 0; q < n; ++q)
    kernel[q] = 0.5 + std::sin(1.1 * q), ckernel[q] = {kernel[q], -0.25 * kernel[q]}, load[q] = {std::cos(0.3 * q), 0.2 * q};
  for (int variant = 0; variant < 3; ++variant) {
    const auto product = [&](bool assign) {
      if (variant == 2) fft.accumulate(ckernel.data(), load.data(), assign);
      else fft.accumulate(kernel.data(), variant == 1, load.data(), assign);
    };
    fft.clear_spec();
    product(false);
    product(false);  // twice: the sum of two terms
    const std::vector<std::complex<double>> added(fft.spec(), fft.spec() + n);
    std::fill(fft.spec(), fft.spec() + n, std::complex<double>(1e300, 1e300));  // not read by an assign
    product(true);
    product(false);
    for (std::size_t q = 0; q < n; ++q) ASSERT_EQ(fft.spec()[q], added[q]) << variant << " " << q;
  }
  // sum_products: no active force leaves the spectrum zero.
  std::fill(fft.spec(), fft.spec() + n, std::complex<double>(3.0, 3.0));
  const bool none[3] = {false, false, false};
  fft.sum_products(none, 3, [&](int, bool) { FAIL() << "no force is active"; });
  for (std::size_t q = 0; q < n; ++q) ASSERT_EQ(fft.spec()[q], std::complex<double>(0.0, 0.0));
}
