#include "dunes/physics/transforms.hpp"

#include <fftw3.h>

#include <algorithm>
#include <new>
#include <stdexcept>

namespace dunes {

void FftwFree::operator()(void* p) const {
  fftw_free(p);
}

FftwArray<double> fftw_reals(std::size_t n) {
  auto* p = fftw_alloc_real(std::max<std::size_t>(1, n));
  if (!p)
    throw std::bad_alloc();
  std::fill(p, p + n, 0.0);
  return FftwArray<double>(p);
}

FftwArray<std::complex<double>> fftw_complexes(std::size_t n) {
  auto* p =
      reinterpret_cast<std::complex<double>*>(fftw_alloc_complex(std::max<std::size_t>(1, n)));
  if (!p)
    throw std::bad_alloc();
  std::fill(p, p + n, std::complex<double>{});
  return FftwArray<std::complex<double>>(p);
}

namespace {
fftw_complex* as_fftw(std::complex<double>* p) {
  return reinterpret_cast<fftw_complex*>(p);
}

void destroy(void* plan) {
  if (plan)
    fftw_destroy_plan(static_cast<fftw_plan>(plan));
}
} // namespace

RowTransforms::RowTransforms(std::size_t n, std::size_t rows, std::size_t rows_per_chunk,
                             bool measure_plans)
    : n_(n), rows_per_chunk_(std::max<std::size_t>(1, std::min(rows, rows_per_chunk))),
      chunks_((rows + rows_per_chunk_ - 1) / rows_per_chunk_),
      real_(fftw_reals(chunks_ * rows_per_chunk_ * n)),
      spectrum_(fftw_complexes(chunks_ * rows_per_chunk_ * modes())) {
  const int size = static_cast<int>(n_), m = static_cast<int>(modes());
  const int howmany = static_cast<int>(rows_per_chunk_);
  const unsigned flags = measure_plans ? FFTW_MEASURE : FFTW_ESTIMATE;
  forward_ = fftw_plan_many_dft_r2c(1, &size, howmany, real_.get(), nullptr, 1, size,
                                    as_fftw(spectrum_.get()), nullptr, 1, m, flags);
  backward_ = fftw_plan_many_dft_c2r(1, &size, howmany, as_fftw(spectrum_.get()), nullptr, 1, m,
                                     real_.get(), nullptr, 1, size, flags);
  if (!forward_ || !backward_) {
    destroy(forward_);
    destroy(backward_);
    throw std::runtime_error("FFTW could not plan the shear transform");
  }
  // Planning may have written anything there; the padding rows must stay zero.
  std::fill(real_.get(), real_.get() + chunks_ * rows_per_chunk_ * n_, 0.0);
  // Chunks after the first start rows_per_chunk rows on: FFTW needs them aligned like chunk 0.
  if (chunks_ > 1 &&
      (fftw_alignment_of(real_.get() + rows_per_chunk_ * n_) != fftw_alignment_of(real_.get()) ||
       fftw_alignment_of(reinterpret_cast<double*>(spectrum_.get() + rows_per_chunk_ * modes())) !=
           fftw_alignment_of(reinterpret_cast<double*>(spectrum_.get())))) {
    destroy(forward_);
    destroy(backward_);
    throw std::runtime_error("the shear transform's chunks are not aligned alike");
  }
}

RowTransforms::~RowTransforms() {
  destroy(forward_);
  destroy(backward_);
}

void RowTransforms::forward(std::size_t chunk) {
  const std::size_t first = chunk * rows_per_chunk_;
  fftw_execute_dft_r2c(static_cast<fftw_plan>(forward_), real_.get() + first * n_,
                       as_fftw(spectrum_.get() + first * modes()));
}

void RowTransforms::backward(std::size_t chunk) {
  backward_from(spectrum_.get(), chunk);
}

void RowTransforms::backward_from(std::complex<double>* spectrum, std::size_t chunk) {
  const std::size_t first = chunk * rows_per_chunk_;
  fftw_execute_dft_c2r(static_cast<fftw_plan>(backward_), as_fftw(spectrum + first * modes()),
                       real_.get() + first * n_);
}

ColumnTransforms::ColumnTransforms(std::size_t n, std::size_t columns_per_chunk, bool measure_plans)
    : n_(n), columns_(std::max<std::size_t>(1, columns_per_chunk)) {
  const int size = static_cast<int>(n_), howmany = static_cast<int>(columns_);
  const unsigned flags = measure_plans ? FFTW_MEASURE : FFTW_ESTIMATE;
  const auto plan_buffer = buffer();
  auto* b = as_fftw(plan_buffer.get());
  forward_ = fftw_plan_many_dft(1, &size, howmany, b, nullptr, 1, size, b, nullptr, 1, size,
                                FFTW_FORWARD, flags);
  backward_ = fftw_plan_many_dft(1, &size, howmany, b, nullptr, 1, size, b, nullptr, 1, size,
                                 FFTW_BACKWARD, flags);
  if (!forward_ || !backward_) {
    destroy(forward_);
    destroy(backward_);
    throw std::runtime_error("FFTW could not plan the 2D shear transform");
  }
}

ColumnTransforms::~ColumnTransforms() {
  destroy(forward_);
  destroy(backward_);
}

void ColumnTransforms::forward(std::complex<double>* buffer) const {
  fftw_execute_dft(static_cast<fftw_plan>(forward_), as_fftw(buffer), as_fftw(buffer));
}

void ColumnTransforms::backward(std::complex<double>* buffer) const {
  fftw_execute_dft(static_cast<fftw_plan>(backward_), as_fftw(buffer), as_fftw(buffer));
}

} // namespace dunes
