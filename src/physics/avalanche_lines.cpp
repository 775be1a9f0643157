#include "dunes/physics/avalanche_lines.hpp"

#include <cmath>
#include <cstddef>

namespace dunes {

namespace {

// A pair is steep when it exceeds the drop by more than the exchanges' own tolerance (a relative
// 1e-9, physics.md §5.2), so that a line's rounding never starts another face.
constexpr double tolerance = 1e-9;

// The cells of one row by position, wrapping on a ring.
struct RowWalk {
  std::span<double> h;
  std::span<const double> floor;
  bool periodic;
  long n() const { return static_cast<long>(h.size()); }
  bool exists(long p) const { return periodic || (p >= 0 && p < n()); }
  std::size_t cell(long p) const { return static_cast<std::size_t>(((p % n()) + n()) % n()); }
};

// The face whose top is at position `top` and which falls along d by more than `drop` in its
// first pair: grown to the line that holds its sand and meets its neighbours within the drop,
// then written, unless a cell of it would go below its floor or it would go all round a ring
// (an open row's face may span the whole row).
// Returns the number of cells of the face (0: left as it was) and adds the sand moved.
long relax_face(const RowWalk& w, long top, int d, double drop, double& moved, bool& left) {
  const double steep = drop * (1.0 + tolerance);
  long m = 2;
  double sum = w.h[w.cell(top)] + w.h[w.cell(top + d)];
  auto first = [&] { return (sum + drop * 0.5 * double(m) * double(m - 1)) / double(m); };
  for (bool grown = true; grown;) {
    grown = false;
    if (w.periodic && m >= w.n()) { // a face all round a ring has no top or toe
      left = true;
      return 0;
    }
    const double T = first(), toe = T - drop * double(m - 1);
    const long above = top - d, below = top + d * m;
    if (w.exists(above) && w.h[w.cell(above)] - T > steep) {
      top = above;
      sum += w.h[w.cell(top)];
      ++m;
      grown = true;
    } else if (w.exists(below) && toe - w.h[w.cell(below)] > steep) {
      sum += w.h[w.cell(below)];
      ++m;
      grown = true;
    }
  }
  const double T = first();
  for (long j = 0; j < m; ++j) {
    const std::size_t c = w.cell(top + d * j);
    if (T - drop * double(j) < w.floor[c] && T - drop * double(j) < w.h[c]) {
      left = true; // the exchanges give only what a cell has above its floor
      return 0;
    }
  }
  for (long j = 0; j < m; ++j) {
    double& hc = w.h[w.cell(top + d * j)];
    const double line = T - drop * double(j);
    moved += 0.5 * std::abs(line - hc);
    hc = line;
  }
  return m;
}

} // namespace

RowLines relax_row_to_lines(std::span<double> h, std::span<const double> floor, double drop,
                            bool periodic) {
  RowLines r;
  const RowWalk w{h, floor, periodic};
  const long n = w.n();
  if (n < 2)
    return r;
  const double steep = drop * (1.0 + tolerance);
  const long pairs = periodic ? n : n - 1;
  // A ring is scanned from just after a pair that is not steep, so that no face starts behind
  // the scan; a line written may steepen its neighbours, which the next pass sees.
  constexpr int passes = 8;
  for (int pass = 0; pass < passes; ++pass) {
    long start = 0;
    if (periodic)
      for (long p = 0; p < n; ++p)
        if (std::abs(h[w.cell(p + 1)] - h[w.cell(p)]) <= steep) {
          start = p + 1;
          break;
        }
    bool any = false;
    for (long k = 0; k < pairs; ++k) { // a face's own pairs are at the drop now: passed at once
      const long a = start + k;
      const double fall = h[w.cell(a)] - h[w.cell(a + 1)];
      long cells = 0;
      if (fall > steep)
        cells = relax_face(w, a, +1, drop, r.moved, r.left_steep);
      else if (-fall > steep)
        cells = relax_face(w, a + 1, -1, drop, r.moved, r.left_steep);
      any = any || cells > 0;
    }
    if (!any)
      return r;
  }
  r.left_steep = true; // the last pass still wrote a face: what it steepened is the exchanges'
  return r;
}

} // namespace dunes
