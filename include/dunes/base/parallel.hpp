#pragma once
// Threads within one run: loops over independent pieces of work (blocks of rows, rows, chunks of
// a transform's columns) split over the run's worker threads, each worker taking one contiguous
// range of the pieces (src/parallel.cpp: a pool of threads made once).
//
// Results are the same bits for any thread count, because
//   - a piece is computed by the same code and the same FFTW plan whichever thread takes it;
//   - a piece writes only its own cells, faces or modes, and reads only what no piece writes;
//   - nothing sums floating-point values across pieces (the largest of several values and
//     counts of cells are exact in any order).
// tests/test_parallel.cpp checks this on every fidelity. A process's worker count is set by its
// driver (`dunes run --threads N`); sweeps run their members as processes instead.
//
// Why a pool of its own rather than OpenMP: a worker that waits for the others yields its core
// after a short spin. OpenMP's default waits spin for milliseconds, and on cores shared with
// other processes (a sweep, a second run) a step then took ten times as long on two threads as on
// one; here it costs at most the spin.
#include <algorithm>
#include <cstddef>
#include <span>
#include <type_traits>
#include <vector>

namespace dunes {

// The threads a parallel_for uses (1: the calling thread alone, the default).
int worker_threads();
// Sets the worker count (at least 1). Not from inside a parallel_for.
void set_worker_threads(int n);
// The calling thread's index among the workers of the parallel_for it runs in (0 outside one).
std::size_t worker_index();
// Whether the calling thread runs inside a parallel_for.
bool in_parallel_loop();

// The first index of range r of `ranges` near-equal contiguous ranges of [0, count).
inline std::size_t range_start(std::size_t count, std::size_t ranges, std::size_t r) {
  return count * r / ranges;
}

namespace detail {
// Runs body(range_begin, range_end) for worker_threads() ranges of [0, count), one per worker.
void run_ranges(std::size_t count, void (*call)(const void* body, std::size_t, std::size_t),
                const void* body);
} // namespace detail

// body(begin, end) for contiguous ranges that cover [0, count), one range per worker (a single
// range [0, count) with one worker, or inside another parallel_for, so that a worker's index,
// and its scratch, stays its own). For passes whose pieces meet at range boundaries (a face
// between two rows) the caller finishes the boundaries after it. Returns the ranges' number.
// The body must not throw.
template <class Body> std::size_t parallel_ranges(std::size_t count, Body&& body) {
  if (worker_threads() <= 1 || count <= 1 || in_parallel_loop()) {
    body(std::size_t(0), count);
    return 1;
  }
  using B = std::remove_reference_t<Body>;
  detail::run_ranges(
      count,
      [](const void* b, std::size_t begin, std::size_t end) {
        (*static_cast<B*>(const_cast<void*>(b)))(begin, end);
      },
      &body);
  return std::min<std::size_t>(static_cast<std::size_t>(worker_threads()), count);
}

// body(i) for every i in [0, count), split as parallel_ranges splits it.
template <class Body> void parallel_for(std::size_t count, Body&& body) {
  parallel_ranges(count, [&body](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      body(i);
  });
}

// Copies `from` into `to` (as long), in ranges over the workers.
template <class T> void parallel_copy(std::span<const T> from, std::span<T> to) {
  parallel_ranges(from.size(), [&](std::size_t begin, std::size_t end) {
    std::copy(from.begin() + static_cast<std::ptrdiff_t>(begin),
              from.begin() + static_cast<std::ptrdiff_t>(end),
              to.begin() + static_cast<std::ptrdiff_t>(begin));
  });
}

// The scratch of each worker: one T per worker thread, so that concurrent pieces never share a
// buffer. `fit` grows it to the current worker count (an allocation only when that grows, never
// inside a parallel_for); `mine` is the calling worker's.
template <class T> class PerWorker {
public:
  template <class Make> void fit(Make make) {
    while (items_.size() < static_cast<std::size_t>(worker_threads()))
      items_.push_back(make());
  }
  T& mine() { return items_[worker_index()]; }

private:
  std::vector<T> items_;
};

} // namespace dunes
