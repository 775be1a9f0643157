#pragma once
// The FFTW transforms of the shear kernels (shear.hpp, shear2d.hpp), made for threads: a batch of
// rows, or of columns of a 2D spectrum, is transformed chunk by chunk with one plan made for one
// chunk. Every row (column) is then transformed by the same plan, so the round-off of a row does
// not depend on how many rows there are beside it or on which thread takes its chunk
// (base/parallel.hpp); FFTW's new-array execute is the one call it allows from several threads.
#include <complex>
#include <cstddef>
#include <memory>

namespace dunes {

// Memory from fftw_malloc (aligned for its SIMD code), freed with fftw_free.
struct FftwFree {
  void operator()(void* p) const;
};
template <class T> using FftwArray = std::unique_ptr<T[], FftwFree>;
FftwArray<double> fftw_reals(std::size_t n);                   // throws std::bad_alloc
FftwArray<std::complex<double>> fftw_complexes(std::size_t n); // throws std::bad_alloc

// Real transforms of `rows` rows of n values (r2c forward, c2r backward, unnormalised), in
// chunks of rows_per_chunk rows. The buffers hold whole chunks (the last one padded with rows of
// zeros): row r starts at real() + r n and at spectrum() + r modes().
class RowTransforms {
public:
  RowTransforms(std::size_t n, std::size_t rows, std::size_t rows_per_chunk, bool measure_plans);
  ~RowTransforms();
  RowTransforms(const RowTransforms&) = delete;
  RowTransforms& operator=(const RowTransforms&) = delete;

  std::size_t modes() const { return n_ / 2 + 1; }
  std::size_t chunks() const { return chunks_; }
  std::size_t rows_per_chunk() const { return rows_per_chunk_; }
  double* real() { return real_.get(); }
  std::complex<double>* spectrum() { return spectrum_.get(); }

  // The rows of chunk c, real() to spectrum() (forward) or back (backward; destroys the
  // chunk's spectrum), or from `spectrum` laid out like spectrum() (another spectrum of as many
  // rows) into real().
  void forward(std::size_t chunk);
  void backward(std::size_t chunk);
  void backward_from(std::complex<double>* spectrum, std::size_t chunk);

private:
  std::size_t n_, rows_per_chunk_, chunks_;
  FftwArray<double> real_;
  FftwArray<std::complex<double>> spectrum_;
  void* forward_ = nullptr;  // fftw_plan of chunk 0
  void* backward_ = nullptr; // fftw_plan of chunk 0
};

// Complex transforms of length n over columns_per_chunk columns side by side, in a buffer of the
// caller's (from fftw_complexes, columns_per_chunk x n, column after column): the y transforms of
// a 2D spectrum, whose columns the caller gathers into such a buffer, one per worker.
class ColumnTransforms {
public:
  ColumnTransforms(std::size_t n, std::size_t columns_per_chunk, bool measure_plans);
  ~ColumnTransforms();
  ColumnTransforms(const ColumnTransforms&) = delete;
  ColumnTransforms& operator=(const ColumnTransforms&) = delete;

  // A buffer for one chunk.
  FftwArray<std::complex<double>> buffer() const { return fftw_complexes(n_ * columns_); }
  // In place: e^{-iky} (forward) or e^{+iky} (backward), unnormalised.
  void forward(std::complex<double>* buffer) const;
  void backward(std::complex<double>* buffer) const;

private:
  std::size_t n_, columns_;
  void* forward_ = nullptr;
  void* backward_ = nullptr;
};

} // namespace dunes
