#include "substrate/real_fft2d.h"

#include <fftw3.h>

#include <algorithm>
#include <stdexcept>

namespace depostress {

int RealFft2d::fast_size(int n) {
  int power = 1;
  while (power < n) power *= 2;
  for (int m = std::max(n, 1);; ++m) {
    int r = m;
    for (int f : {2, 3, 5, 7})
      while (r % f == 0) r /= f;
    if (r == 1) return power <= 1.06 * n ? power : m;
  }
}

RealFft2d::RealFft2d(int min_nx, int min_ny) : nx_(fast_size(min_nx)), ny_(fast_size(min_ny)) {
  real_ = fftw_alloc_real(n_real());
  spec_ = reinterpret_cast<std::complex<double>*>(fftw_alloc_complex(n_spec()));
  if (!real_ || !spec_) throw std::bad_alloc();
  auto* spec = reinterpret_cast<fftw_complex*>(spec_);
  forward_ = fftw_plan_dft_r2c_2d(ny_, nx_, real_, spec, FFTW_ESTIMATE);
  inverse_ = fftw_plan_dft_c2r_2d(ny_, nx_, spec, real_, FFTW_ESTIMATE);
}

RealFft2d::~RealFft2d() {
  for (void* p : {forward_, inverse_, rows_forward_, columns_forward_, columns_backward_, rows_backward_})
    if (p) fftw_destroy_plan(static_cast<fftw_plan>(p));
  fftw_free(real_);
  fftw_free(spec_);
}

void RealFft2d::forward() { fftw_execute(static_cast<fftw_plan>(forward_)); }
void RealFft2d::inverse() { fftw_execute(static_cast<fftw_plan>(inverse_)); }
void RealFft2d::forward_rows(int rows_in) { forward_rows(rows_in, spec_); }

void RealFft2d::FftwFree::operator()(std::complex<double>* p) const { fftw_free(p); }

RealFft2d::Spectrum RealFft2d::make_spectrum() const {
  Spectrum s(reinterpret_cast<std::complex<double>*>(fftw_alloc_complex(n_spec())));
  if (!s) throw std::bad_alloc();
  return s;
}

void RealFft2d::forward_rows(int rows_in, std::complex<double>* out) {
  if (rows_in < 1 || rows_in > ny_) throw std::invalid_argument("RealFft2d::forward_rows: rows outside the grid");
  if (fftw_alignment_of(reinterpret_cast<double*>(out)) != fftw_alignment_of(reinterpret_cast<double*>(spec_)))
    throw std::invalid_argument("RealFft2d::forward_rows: the output is not aligned as spec() (make_spectrum())");
  auto* spec = reinterpret_cast<fftw_complex*>(spec_);
  const int n_x[1] = {nx_}, n_y[1] = {ny_}, nc = nxc();
  if (rows_in != rows_in_) {
    if (rows_forward_) fftw_destroy_plan(static_cast<fftw_plan>(rows_forward_));
    rows_forward_ = fftw_plan_many_dft_r2c(1, n_x, rows_in, real_, nullptr, 1, nx_, spec, nullptr, 1, nc, FFTW_ESTIMATE);
    rows_in_ = rows_in;
  }
  if (!columns_forward_)
    columns_forward_ = fftw_plan_many_dft(1, n_y, nc, spec, nullptr, nc, 1, spec, nullptr, nc, 1, FFTW_FORWARD, FFTW_ESTIMATE);
  // The plans were made on spec(); FFTW's new-array execution runs them on `out` (same
  // alignment, same in-placeness), with the same arithmetic.
  auto* o = reinterpret_cast<fftw_complex*>(out);
  fftw_execute_dft_r2c(static_cast<fftw_plan>(rows_forward_), real_, o);
  std::fill(out + static_cast<std::size_t>(rows_in) * nc, out + n_spec(), std::complex<double>(0.0, 0.0));
  fftw_execute_dft(static_cast<fftw_plan>(columns_forward_), o, o);
}

void RealFft2d::inverse_rows(int row0, int rows) {
  if (row0 < 0 || rows < 1 || row0 + rows > ny_) throw std::invalid_argument("RealFft2d::inverse_rows: rows outside the grid");
  auto* spec = reinterpret_cast<fftw_complex*>(spec_);
  const int n_x[1] = {nx_}, n_y[1] = {ny_}, nc = nxc();
  if (!columns_backward_)
    columns_backward_ = fftw_plan_many_dft(1, n_y, nc, spec, nullptr, nc, 1, spec, nullptr, nc, 1, FFTW_BACKWARD, FFTW_ESTIMATE);
  if (row0 != row0_out_ || rows != rows_out_) {
    if (rows_backward_) fftw_destroy_plan(static_cast<fftw_plan>(rows_backward_));
    rows_backward_ = fftw_plan_many_dft_c2r(1, n_x, rows, spec + static_cast<std::size_t>(row0) * nc, nullptr, 1, nc,
                                            real_ + static_cast<std::size_t>(row0) * nx_, nullptr, 1, nx_, FFTW_ESTIMATE);
    row0_out_ = row0, rows_out_ = rows;
  }
  fftw_execute(static_cast<fftw_plan>(columns_backward_));
  fftw_execute(static_cast<fftw_plan>(rows_backward_));
}

void RealFft2d::clear_spec() { std::fill(spec_, spec_ + n_spec(), std::complex<double>(0.0, 0.0)); }

void RealFft2d::accumulate(const double* kernel, bool imaginary, const std::complex<double>* load, bool assign) {
  const std::size_t n = n_spec();
  std::complex<double>* s = spec_;
  if (imaginary) {
    // (i k) (a + i b) = -k b + i k a
    if (assign) {
      for (std::size_t q = 0; q < n; ++q) s[q] = std::complex<double>(-kernel[q] * load[q].imag(), kernel[q] * load[q].real());
    } else {
      for (std::size_t q = 0; q < n; ++q) s[q] += std::complex<double>(-kernel[q] * load[q].imag(), kernel[q] * load[q].real());
    }
  } else if (assign) {
    for (std::size_t q = 0; q < n; ++q) s[q] = kernel[q] * load[q];
  } else {
    for (std::size_t q = 0; q < n; ++q) s[q] += kernel[q] * load[q];
  }
}

void RealFft2d::accumulate(const std::complex<double>* kernel, const std::complex<double>* load, bool assign) {
  const std::size_t n = n_spec();
  if (assign) {
    for (std::size_t q = 0; q < n; ++q) spec_[q] = kernel[q] * load[q];
  } else {
    for (std::size_t q = 0; q < n; ++q) spec_[q] += kernel[q] * load[q];
  }
}

void RealFft2d::crop(int x0, int y0, int nx, int ny, double scale, double* out, std::size_t stride) const {
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      out[(static_cast<std::size_t>(j) * nx + i) * stride] = scale * real_[static_cast<std::size_t>(j + y0) * nx_ + (i + x0)];
}

}  // namespace depostress
