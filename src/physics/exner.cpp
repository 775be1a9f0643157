#include "dunes/physics/exner.hpp"

#include <algorithm>
#include <array>

#include "dunes/base/vectorised.hpp"

namespace dunes {

void exner_tendency(std::span<const double> q, double dx, std::span<double> dhdt) {
  const double inv_dx = 1.0 / dx;
  vectorised([=]() DUNES_INLINED {
    for (std::size_t i = 0; i < dhdt.size(); ++i)
      dhdt[i] = -(q[i + 1] - q[i]) * inv_dx;
  });
}

namespace {

// One sweep along the flow of `Rows` rows side by side (independent chains, so that the serial
// dependence of a face on the face before does not stall): face i + 1 may carry at most what
// face i brings plus the cover of cell i. Returns the number of faces lowered.
template <std::size_t Rows>
std::size_t sweep_rows(const std::array<double*, Rows>& q,
                       const std::array<const double*, Rows>& cover, std::size_t n, double budget) {
  std::array<double, Rows> before;
  for (std::size_t r = 0; r < Rows; ++r)
    before[r] = q[r][0];
  std::size_t limited = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t r = 0; r < Rows; ++r) {
      const double cap = before[r] + std::max(0.0, cover[r][i]) * budget;
      const double wanted = q[r][i + 1];
      const bool over = wanted > cap;
      const double face = over ? std::max(0.0, cap) : wanted;
      q[r][i + 1] = face;
      before[r] = face;
      limited += over;
    }
  return limited;
}

// One row alone (the floor limit of §4.4): where its cell is bare (no cover) and the flux does
// not grow across it, the face keeps what it wants (its cap is exactly the face before), so such
// a stretch is passed at a compare a cell instead of the recurrence's latency, with the same
// bits. On a flume's ring, mostly bare floor, that is most of the row.
template <>
std::size_t sweep_rows<1>(const std::array<double*, 1>& rows,
                          const std::array<const double*, 1>& covers, std::size_t n,
                          double budget) {
  double* q = rows[0];
  const double* cover = covers[0];
  std::size_t limited = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (i < n && cover[i] <= 0.0 && q[i + 1] <= q[i])
      ++i;
    if (i == n)
      break;
    const double cap = q[i] + std::max(0.0, cover[i]) * budget;
    if (q[i + 1] > cap) {
      q[i + 1] = std::max(0.0, cap);
      ++limited;
    }
  }
  return limited;
}

// On a ring the wrap face is both the first and the last: it is set to what the sweep left at
// the end and the row swept again until the two agree (at most once per face).
std::size_t settle_ring(std::span<double> q, std::span<const double> cover, double budget) {
  const std::size_t n = cover.size();
  std::size_t limited = 0;
  for (std::size_t pass = 0; pass < n && q[0] != q[n]; ++pass) {
    q[0] = q[n];
    limited += sweep_rows<1>({q.data()}, {cover.data()}, n, budget);
  }
  return limited;
}

} // namespace

void keep_along_flow(std::span<double> q, int direction) {
  if (direction > 0)
    for (double& f : q)
      f = std::max(f, 0.0);
  else if (direction < 0)
    for (double& f : q)
      f = std::min(f, 0.0);
}

std::size_t limit_to_sand_cover(std::span<double> q, std::span<const double> cover, double dx,
                                double dt, bool periodic) {
  return limit_rows_to_sand_cover(q, cover, cover.size(), dx, dt, periodic);
}

std::size_t limit_rows_to_sand_cover(std::span<double> q, std::span<const double> cover,
                                     std::size_t nx, double dx, double dt, bool periodic) {
  constexpr std::size_t side_by_side = 4;
  const std::size_t rows = cover.size() / nx;
  // A hair below the exact bound so that rounding in h + dt dh/dt cannot cross the floor.
  const double budget = (1.0 - 1e-12) * dx / dt;
  auto faces = [&](std::size_t j) { return q.data() + j * (nx + 1); };
  auto cells = [&](std::size_t j) { return cover.data() + j * nx; };
  std::size_t limited = 0, j = 0;
  for (; j + side_by_side <= rows; j += side_by_side)
    limited +=
        sweep_rows<side_by_side>({faces(j), faces(j + 1), faces(j + 2), faces(j + 3)},
                                 {cells(j), cells(j + 1), cells(j + 2), cells(j + 3)}, nx, budget);
  for (; j < rows; ++j)
    limited += sweep_rows<1>({faces(j)}, {cells(j)}, nx, budget);
  if (periodic)
    for (j = 0; j < rows; ++j)
      limited += settle_ring(q.subspan(j * (nx + 1), nx + 1), cover.subspan(j * nx, nx), budget);
  return limited;
}

} // namespace dunes
