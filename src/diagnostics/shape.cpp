#include "dunes/diagnostics/shape.hpp"

#include "dunes/base/grid.hpp"
#include "dunes/diagnostics/subcell.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dunes {

DuneShape measure_shape(std::span<const double> h, std::span<const double> floor, double dx,
                        bool periodic, int direction, double edge_height) {
  const long n = static_cast<long>(h.size());
  DuneShape s;
  double thinnest = h[0] - floor[0];
  for (long i = 0; i < n; ++i)
    thinnest = std::min(thinnest, h[i] - floor[i]);
  s.base = std::max(0.0, thinnest);
  auto thickness = [&](long i) {
    const long j = (i % n + n) % n;
    return h[j] - floor[j] - s.base;
  };
  long top = 0;
  for (long i = 1; i < n; ++i)
    if (thickness(i) > thickness(top))
      top = i;
  const double peak = thickness(top);
  if (!(peak > edge_height))
    return s;
  s.found = true;

  // Crest by a parabola through the highest cell and its neighbours.
  double offset = 0.0;
  s.height = peak;
  if (periodic || (top > 0 && top + 1 < n)) {
    const SubcellPeak vertex = parabolic_peak(thickness(top - 1), peak, thickness(top + 1));
    offset = vertex.offset;
    s.height = vertex.value;
  }
  const double crest = (static_cast<double>(top) + 0.5 + offset) * dx;

  // Walk from the crest to where the sand drops below the edge height, in one direction.
  auto toe = [&](long step) {
    long i = top;
    for (long walked = 0; walked < n; ++walked) {
      const long next = i + step;
      if (!periodic && (next < 0 || next >= n))
        return (static_cast<double>(i) + 0.5 + 0.5 * double(step)) * dx; // domain edge
      const double e0 = thickness(i), e1 = thickness(next);
      if (e1 < edge_height) {
        const double frac = edge_crossing(e0, e1, edge_height);
        return (static_cast<double>(i) + 0.5 + frac * double(step)) * dx;
      }
      i = next;
    }
    return (static_cast<double>(i) + 0.5) * dx; // sand everywhere: the whole ring
  };
  const double left = toe(-1), right = toe(+1);
  s.length = right - left;
  if (direction >= 0) {
    s.upstream_x = left;
    s.downstream_x = right;
    s.stoss = crest - left;
  } else {
    s.upstream_x = right;
    s.downstream_x = left;
    s.stoss = right - crest;
  }
  const double L = static_cast<double>(n) * dx;
  s.crest_x = periodic ? std::fmod(crest + L, L) : crest;
  return s;
}

void slope_angles(std::span<const double> h, double dx, bool periodic, std::span<double> out) {
  for (std::size_t i = 0; i < h.size(); ++i)
    out[i] = std::atan(bed_slope(h, i, dx, periodic)) * 180.0 / std::numbers::pi;
}

double sand_volume(std::span<const double> h, std::span<const double> floor, double dx) {
  double sum = 0.0, carry = 0.0; // Kahan summation
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double y = (h[i] - floor[i]) - carry;
    const double t = sum + y;
    carry = (t - sum) - y;
    sum = t;
  }
  return sum * dx;
}

} // namespace dunes
