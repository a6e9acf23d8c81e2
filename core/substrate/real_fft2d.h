// The one padded real 2-D FFT engine of the FFT planes (FftPlane, LayerFftPlane,
// LayerCorrectionGrid): its size, a fast FFTW size at or above the size each caller needs for a
// linear (zero-padded) or a periodic convolution; the FFTW buffers and plans,
// made once (FFTW_ESTIMATE: quick to plan and deterministic); forward and inverse transforms; the
// spectral multiply-accumulate of a kernel and a load spectrum; and the crop of the inverse onto
// an output window. A zero-padded convolution may prune: forward transforms of inputs whose rows
// beyond the first few are zero, inverse transforms of which only a band of rows is read (a row
// pass fewer over the rest: a third to two fifths of a 250^2 transform saved).
//
// Layout: row-major, y rows of nx() reals (x fastest); the spectrum has nxc() = nx() / 2 + 1
// columns. Inverse transforms are not normalized (divide by n_real(), or fold 1/n_real() into the
// kernel, as the callers do).
#pragma once

#include <complex>
#include <cstddef>
#include <memory>

namespace depostress {

class RealFft2d {
 public:
  // Sizes at least min_nx x min_ny points.
  RealFft2d(int min_nx, int min_ny);
  ~RealFft2d();
  RealFft2d(const RealFft2d&) = delete;
  RealFft2d& operator=(const RealFft2d&) = delete;

  // Smallest n' >= n with only the factors 2, 3, 5, 7 (fast FFTW sizes), or the power of two
  // above n when it is within 6 % (FFTW_ESTIMATE's transforms of 256 points are 15-20 % faster
  // than of 250 here, verification/benchmarks/RESULTS.md).
  static int fast_size(int n);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nxc() const { return nx_ / 2 + 1; }
  std::size_t n_real() const { return static_cast<std::size_t>(nx_) * ny_; }
  std::size_t n_spec() const { return static_cast<std::size_t>(nxc()) * ny_; }

  double* real() { return real_; }
  std::complex<double>* spec() { return spec_; }

  void forward();  // real() -> spec()
  void inverse();  // spec() -> real(), not normalized
  // The pruned pair (plans made on first use, kept for their row counts): forward_rows takes
  // rows >= rows_in of real() as zero without reading them; inverse_rows leaves only rows
  // [row0, row0 + rows) of real() valid. Both change spec() as forward / inverse do.
  void forward_rows(int rows_in);
  void inverse_rows(int row0, int rows);
  // A spectrum of n_spec() entries aligned as spec() is (FFTW's new-array rule): the forward
  // transform can write one directly (no copy out of spec()).
  struct FftwFree {
    void operator()(std::complex<double>* p) const;
  };
  using Spectrum = std::unique_ptr<std::complex<double>[], FftwFree>;
  Spectrum make_spectrum() const;
  // forward_rows with the spectrum written to `out` (from make_spectrum()); spec() untouched.
  void forward_rows(int rows_in, std::complex<double>* out);
  void clear_spec();
  // spec() += kernel * load over the spectrum, or spec() = kernel * load with `assign` (the first
  // term of a sum: no clear_spec() and no read of spec()). The kernel holds one double per entry:
  // its transform is purely real, or purely imaginary (an odd kernel: entry k stands for i k).
  void accumulate(const double* kernel, bool imaginary, const std::complex<double>* load, bool assign = false);
  void accumulate(const std::complex<double>* kernel, const std::complex<double>* load, bool assign = false);
  // spec() = the sum of the products of the forces f < n with active[f]: product(f, assign) makes
  // f's by accumulate(..., assign), assign true for the first; zero when no force is active.
  template <class Product>
  void sum_products(const bool* active, int n, Product&& product) {
    bool first = true;
    for (int f = 0; f < n; ++f)
      if (active[f]) product(f, first), first = false;
    if (first) clear_spec();
  }
  // out[(j * nx + i) * stride] = scale * real()[(j + y0) * nx() + (i + x0)] for i < nx, j < ny.
  void crop(int x0, int y0, int nx, int ny, double scale, double* out, std::size_t stride) const;

 private:
  int nx_ = 0, ny_ = 0;
  double* real_ = nullptr;
  std::complex<double>* spec_ = nullptr;
  void* forward_ = nullptr;  // fftw_plan
  void* inverse_ = nullptr;
  // Pruned plans: rows along x of the first rows_in_ rows, columns along y (forward and
  // backward), rows along x of [row0_out_, row0_out_ + rows_out_).
  int rows_in_ = -1, row0_out_ = -1, rows_out_ = -1;
  void* rows_forward_ = nullptr;
  void* columns_forward_ = nullptr;
  void* columns_backward_ = nullptr;
  void* rows_backward_ = nullptr;
};

}  // namespace depostress
