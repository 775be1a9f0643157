#include "dunes/physics/transverse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dunes/base/largest.hpp"
#include "dunes/base/parallel.hpp"
#include "dunes/base/vectorised.hpp"

namespace dunes {

namespace {
// Diffusivity at a y-face from the cells on either side (m^2/s).
DUNES_INLINED inline double face_diffusivity(const TransverseSettings& s, double flux_a,
                                             double flux_b) {
  if (s.law == TransverseLaw::linear)
    return s.diffusivity;
  return s.deflection * 0.5 * (std::abs(flux_a) + std::abs(flux_b));
}
} // namespace

void transverse_fluxes(std::span<const double> h, std::span<const double> flux, std::size_t nx,
                       const TransverseSettings& s, std::span<double> qy) {
  const std::size_t ny = h.size() / nx;
  const double inv_dy = 1.0 / s.dy;
  // Faces 1 .. ny - 1, each from its two rows; ranges of them on the run's threads.
  parallel_ranges(ny > 0 ? ny - 1 : 0, [=](std::size_t begin, std::size_t end) {
    vectorised([=]() DUNES_INLINED {
      for (std::size_t j = begin + 1; j < end + 1; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
          const std::size_t a = (j - 1) * nx + i, b = j * nx + i;
          qy[j * nx + i] = -face_diffusivity(s, flux[a], flux[b]) * (h[b] - h[a]) * inv_dy;
        }
    });
  });
  for (std::size_t i = 0; i < nx; ++i) {
    double wrap = 0.0;
    if (s.periodic && ny > 1) {
      const std::size_t a = (ny - 1) * nx + i, b = i;
      wrap = -face_diffusivity(s, flux[a], flux[b]) * (h[b] - h[a]) * inv_dy;
    }
    qy[i] = wrap;
    qy[ny * nx + i] = wrap;
  }
}

void add_transverse_tendency(std::span<const double> qy, std::size_t nx, double dy,
                             std::span<double> dhdt) {
  const std::size_t ny = dhdt.size() / nx;
  const double inv_dy = 1.0 / dy;
  vectorised([=]() DUNES_INLINED {
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        dhdt[j * nx + i] -= (qy[(j + 1) * nx + i] - qy[j * nx + i]) * inv_dy;
  });
}

namespace {
DUNES_INLINED inline double positive_part(double v) {
  return v > 0.0 ? v : 0.0; // a plain select, unlike std::max, so that loops vectorise
}

// What cell c may give (m) and what its outgoing transverse fluxes would take (m) in a step of
// dt: `cover` (m) above the floor, `net_inflow` the streamwise net inflow (m^2/s), `down` and
// `up` the fluxes (m^2/s) on its faces j and j + 1; dt/dx and dt/dy (s/m) come in precomputed
// so that no cell needs a division for them (the limited share still takes one).
struct Outflow {
  double budget, wanted;
};
DUNES_INLINED inline Outflow outflow(double cover, double net_inflow, double dt_over_dx,
                                     double dt_over_dy, double down, double up) {
  const double out = positive_part(-down) + positive_part(up); // over faces j and j + 1
  return {positive_part(cover + net_inflow * dt_over_dx), out * dt_over_dy};
}
} // namespace

void limit_transverse_outflow(std::span<const double> h, std::span<const double> floor,
                              std::span<const double> qx, double dx, double dt, std::size_t nx,
                              const TransverseSettings& s, std::span<double> qy,
                              std::span<double> share) {
  const std::size_t ny = h.size() / nx;
  const double dt_over_dx = dt / dx, dt_over_dy = dt / s.dy;
  // Each face has one donor, the slice below it for a flux towards +y and the slice above
  // otherwise; faces 0 and ny wrap round on a periodic y axis and carry nothing with walls.
  auto scale_face = [=](std::size_t j) DUNES_INLINED {
    const std::size_t below = (j == 0 ? ny : j) - 1, above = j == ny ? 0 : j;
    const double* from_below = share.data() + below * nx;
    const double* from_above = share.data() + above * nx;
    double* face = qy.data() + j * nx;
    for (std::size_t i = 0; i < nx; ++i) { // a zero flux stays zero (the factors are finite)
      const double below_factor = from_below[i], above_factor = from_above[i];
      face[i] *= face[i] > 0.0 ? below_factor : above_factor;
    }
  };
  // Ranges of rows on the run's threads; a face between two ranges waits for both (below).
  auto rows = [=](std::size_t begin, std::size_t end) {
    vectorised([=]() DUNES_INLINED { // bound by the divisions
      for (std::size_t j = begin; j < end; ++j) {
        const double* cover_top = h.data() + j * nx;
        const double* cover_bottom = floor.data() + j * nx;
        const double* faces_x = qx.data() + j * (nx + 1);
        const double* faces_y = qy.data() + j * nx; // faces j, then j + 1 at nx further
        double* factor = share.data() + j * nx;
        // Every cell at once: a branch-free loop that vectorises (the quotient of a cell that gives
        // nothing is computed and discarded).
        for (std::size_t i = 0; i < nx; ++i) {
          const Outflow o = outflow(cover_top[i] - cover_bottom[i], faces_x[i] - faces_x[i + 1],
                                    dt_over_dx, dt_over_dy, faces_y[i], faces_y[i + nx]);
          factor[i] = o.wanted > o.budget ? (1.0 - 1e-12) * o.budget / o.wanted : 1.0;
        }
        // Face j has both its donors' factors now, and slice j has read it unscaled: scaling it
        // while the rows are still in cache saves a second pass over the field.
        if (j > begin)
          scale_face(j);
      }
    });
  };
  const std::size_t ranges = parallel_ranges(ny, rows);
  for (std::size_t r = 1; r < ranges; ++r)
    scale_face(range_start(ny, ranges, r));
  scale_face(0);
  scale_face(ny);
  // On a periodic y axis faces 0 and ny are one face with one donor, so both copies were
  // scaled alike and still agree.
}

double largest_diffusivity(std::span<const double> flux, const TransverseSettings& s) {
  if (s.law == TransverseLaw::linear)
    return s.diffusivity;
  return s.deflection * largest_magnitude(flux);
}

double transverse_stable_step(double diffusivity, double dy) {
  if (!(diffusivity > 0.0))
    return std::numeric_limits<double>::infinity();
  return 2.51 * dy * dy / (4.0 * diffusivity);
}

} // namespace dunes
