// The streamwise half of a flux evaluation of the sliced model (model.hpp): the surface the flow
// sees, its stress, the saturated flux and its relaxation along the flow, and the floor limit.
#include "dunes/model.hpp"

#include <algorithm>
#include <cmath>

#include "dunes/physics/exner.hpp"
#include "dunes/vectorised.hpp"

namespace dunes {

void SlicedModel::fluxes_along_flow(std::span<const double> h, std::span<const double> floor,
                                    double dt, std::span<double> qx) {
  const std::size_t nx = grid_.nx;
  const double dx = grid_.dx;
  const bool periodic = grid_.periodic();
  // The stress and the surface go straight into fields_ (in the flow's frame until face_fluxes
  // mirrors them back).
  auto& surface = fields_.surface;
  auto& tau = fields_.tau;

  // §3: the surface the flow sees, slice by slice, then §2.1: its stress, all slices at once.
  fields_.bubbles = 0;
  if (params_.shear.bubble) {
    for (std::size_t j = 0; j < ny_; ++j)
      fields_.bubbles += separation_envelope(h.subspan(j * nx, nx), dx, periodic, bubble_,
                                             std::span(surface).subspan(j * nx, nx),
                                             std::span(in_bubble_).subspan(j * nx, nx));
  } else {
    std::copy(h.begin(), h.end(), surface.begin());
    std::fill(in_bubble_.begin(), in_bubble_.end(), 0);
  }
  // The perturbations land in tau (and, with the full kernel, tau_hat_y in deflection_), which
  // become the stress cell by cell below.
  if (full())
    shear2d_->perturbation(surface, tau, deflection_);
  else
    shear_.perturbation(surface, tau);

  // §4.1, §4.4: the flux entering an open domain.
  const double influx =
      recirculates() ? inlet_flux_ : params_.flow.influx_fraction * q_sat_law_(scales_.tau0, 0.0);
  // The rest cell by cell and slice by slice, a few slices at a time, so that their values stay
  // in cache from the stress to the limited fluxes.
  for (std::size_t first = 0; first < ny_; first += relaxed_together) {
    const std::size_t rows = std::min(relaxed_together, ny_ - first);
    fluxes_of_rows(first, rows, h, floor, influx, dt, qx);
  }
}

void SlicedModel::fluxes_of_rows(std::size_t first, std::size_t rows, std::span<const double> h,
                                 std::span<const double> floor, double influx, double dt,
                                 std::span<double> qx) {
  const std::size_t nx = grid_.nx, begin = first * nx, n = rows * nx;
  const double dx = grid_.dx, tau0 = scales_.tau0;
  const bool periodic = grid_.periodic();
  const auto tau = std::span(fields_.tau).subspan(begin, n);
  const auto in_bubble = std::span(in_bubble_).subspan(begin, n);
  const auto q_sat = std::span(q_sat_).subspan(begin, n);
  const auto cover = std::span(cover_).subspan(begin, n);
  const auto faces = qx.subspan(first * (nx + 1), rows * (nx + 1));
  if (full()) {
    // §2.4: both components; the stress magnitude drives transport along the stress vector.
    const auto deflection = std::span(deflection_).subspan(begin, n);
    // cos of the stress's angle to x waits in q_sat_y until the saturated flux is split below.
    const auto cos_angle = std::span(q_sat_y_).subspan(begin, n);
    vectorised([=]() DUNES_INLINED { // bound by the square roots and divisions
      for (std::size_t c = 0; c < n; ++c) {
        const double tx = tau0 * (1.0 + tau[c]), ty = tau0 * deflection[c];
        const bool moving = !in_bubble[c] && tx > 0.0;
        // A stress is far from overflow, so the plain norm serves (std::hypot does not vectorise).
        const double magnitude = std::sqrt(tx * tx + ty * ty);
        tau[c] = moving ? magnitude : 0.0;
        // sin of the stress's angle to x: bounded where tau_x is small (the lee), where tan is not
        deflection[c] = moving ? ty / magnitude : 0.0;
        cos_angle[c] = moving ? tx / magnitude : 1.0;
      }
    });
  } else {
    total_shear_stress(tau0, in_bubble, tau);
  }

  // §4.2-4.3: saturated flux with the slope of the bed along the flow (the slopes are put in
  // q_sat first); with the full kernel a flux along the stress vector, both components.
  for (std::size_t r = 0; r < rows; ++r) {
    const auto row = q_sat.subspan(r * nx, nx);
    bed_slopes(h.subspan(begin + r * nx, nx), dx, periodic, row);
    q_sat_law_(tau.subspan(r * nx, nx), row, row);
  }
  for (std::size_t c = 0; c < n; ++c)
    cover[c] = h[begin + c] - floor[begin + c];
  if (full()) {
    const auto deflection = std::span(deflection_).subspan(begin, n);
    const auto q_sat_y = std::span(q_sat_y_).subspan(begin, n);
    for (std::size_t c = 0; c < n; ++c) {
      const double cos_angle = q_sat_y[c];
      q_sat_y[c] = q_sat[c] * deflection[c];
      q_sat[c] *= cos_angle;
    }
    // The y component, relaxed along the flow without the floor's erosion ramp (it never
    // erodes); its value at cells feeds the y-faces.
    const auto faces_y = std::span(q_y_faces_).subspan(first * (nx + 1), rows * (nx + 1));
    relax_flux_rows(q_sat_y, {}, nx, saturation_, periodic, 0.0, faces_y, relax_work_);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t i = 0; i < nx; ++i)
        deflection[r * nx + i] = 0.5 * (faces_y[r * (nx + 1) + i] + faces_y[r * (nx + 1) + i + 1]);
  }
  // §4.1, §4.4: relaxation towards saturation along the flow.
  relax_flux_rows(q_sat, cover, nx, saturation_, periodic, influx, faces, relax_work_);
  if (dt > 0.0)
    limit_to_cover(first, rows, dt, qx);
}

void SlicedModel::limit_along_flow(std::span<const double> h, double dt, std::span<double> qx) {
  // h and qx in the flow's frame; the floor too.
  const auto& floor = flow_.direction > 0 ? floor_ : floor_mirrored_;
  for (std::size_t c = 0; c < cells(); ++c)
    cover_[c] = h[c] - floor[c];
  limit_to_cover(0, ny_, dt, qx);
}

void SlicedModel::limit_to_cover(std::size_t first, std::size_t rows, double dt,
                                 std::span<double> qx) {
  const std::size_t nx = grid_.nx;
  limit_rows_to_sand_cover(qx.subspan(first * (nx + 1), rows * (nx + 1)),
                           std::span(cover_).subspan(first * nx, rows * nx), nx, grid_.dx, dt,
                           grid_.periodic());
}

} // namespace dunes
