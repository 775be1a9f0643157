// The streamwise half of a flux evaluation of the sliced model (model.hpp): the surface the flow
// sees, its stress, the saturated flux and its relaxation along the flow, and the floor limit.
#include "dunes/model/model.hpp"

#include <algorithm>

#include "dunes/physics/exner.hpp"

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
    parallel_for(ny_, [&](std::size_t j) {
      bubbles_of_slice_[j] = separation_envelope(
          h.subspan(j * nx, nx), dx, periodic, bubble_, std::span(surface).subspan(j * nx, nx),
          std::span(in_bubble_).subspan(j * nx, nx),
          brinks_.empty() ? std::span<const unsigned char>{}
                          : std::span<const unsigned char>(brinks_).subspan(j * nx, nx));
    });
    for (const std::size_t count : bubbles_of_slice_)
      fields_.bubbles += count;
  } else {
    std::copy(h.begin(), h.end(), surface.begin());
    std::fill(in_bubble_.begin(), in_bubble_.end(), 0);
  }
  // The x part of the perturbation lands in tau, which becomes the stress cell by cell below.
  closure_->perturbation(surface, tau);

  // §4.1, §4.4: the flux entering an open domain.
  const double influx =
      recirculates() ? inlet_flux_ : params_.flow.influx_fraction * q_sat_law_(scales_.tau0, 0.0);
  // The rest cell by cell and slice by slice, a few slices at a time, so that their values stay
  // in cache from the stress to the limited fluxes; the blocks on the run's threads.
  fit_scratch();
  parallel_for(blocks(), [&](std::size_t block) {
    const std::size_t first = block * rows_per_block;
    fluxes_of_rows(first, std::min(rows_per_block, ny_ - first), h, floor, influx, dt, qx);
  });
}

void SlicedModel::fluxes_of_rows(std::size_t first, std::size_t rows, std::span<const double> h,
                                 std::span<const double> floor, double influx, double dt,
                                 std::span<double> qx) {
  const std::size_t nx = grid_.nx, begin = first * nx, n = rows * nx;
  const double dx = grid_.dx, tau0 = scales_.tau0;
  const bool periodic = grid_.periodic();
  const auto tau = std::span(fields_.tau).subspan(begin, n);
  const auto in_bubble = std::span(in_bubble_).subspan(begin, n);
  BlockScratch& scratch = scratch_.mine();
  const auto q_sat = std::span(scratch.q_sat).first(n);
  const auto faces = qx.subspan(first * (nx + 1), rows * (nx + 1));
  // §2.1, §2.4: the stress that drives transport, over its perturbation (in place: a field
  // fewer).
  closure_->stress_of_rows(first, rows, tau0, in_bubble, tau);

  // §4.2-4.3: saturated flux with the slope of the bed along the flow (over the slopes, in
  // place), then its part along x (all of it but with the full closure).
  for (std::size_t r = 0; r < rows; ++r) {
    const auto row = q_sat.subspan(r * nx, nx);
    bed_slopes(h.subspan(begin + r * nx, nx), dx, periodic, row);
    q_sat_law_(tau.subspan(r * nx, nx), row, row);
  }
  sand_cover_of_rows(first, rows, h, floor);
  closure_->flux_along_stress(first, rows, tau0, tau, q_sat);
  // §4.1, §4.4: relaxation towards saturation along the flow.
  relax_flux_rows(q_sat, std::span(scratch.cover).first(n), nx, saturation_, periodic, influx,
                  faces, scratch.relax_work);
  if (dt > 0.0)
    limit_to_cover(first, rows, dt, qx);
}

void SlicedModel::limit_along_flow(std::span<const double> h, double dt, std::span<double> qx) {
  // h and qx in the flow's frame; the floor too.
  const auto& floor = flow_.direction > 0 ? floor_ : floor_mirrored_;
  fit_scratch();
  parallel_for(blocks(), [&](std::size_t block) {
    const std::size_t first = block * rows_per_block;
    const std::size_t rows = std::min(rows_per_block, ny_ - first);
    sand_cover_of_rows(first, rows, h, floor);
    limit_to_cover(first, rows, dt, qx);
  });
}

void SlicedModel::sand_cover_of_rows(std::size_t first, std::size_t rows, std::span<const double> h,
                                     std::span<const double> floor) {
  const std::size_t begin = first * grid_.nx, n = rows * grid_.nx;
  const auto cover = std::span(scratch_.mine().cover).first(n);
  for (std::size_t c = 0; c < n; ++c)
    cover[c] = h[begin + c] - floor[begin + c];
}

void SlicedModel::limit_to_cover(std::size_t first, std::size_t rows, double dt,
                                 std::span<double> qx) {
  const std::size_t nx = grid_.nx;
  limit_rows_to_sand_cover(qx.subspan(first * (nx + 1), rows * (nx + 1)),
                           std::span(scratch_.mine().cover).first(rows * nx), nx, grid_.dx, dt,
                           grid_.periodic());
}

} // namespace dunes
