#include "dunes/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dunes/physics/exner.hpp"
#include "dunes/physics/stability.hpp"

namespace dunes {

namespace {
double tan_deg(double deg) {
  return std::tan(deg * std::numbers::pi / 180.0);
}
} // namespace

ProfileModel::ProfileModel(const ModelParams& params, std::vector<double> floor)
    : params_(params), grid_(params.grid.nx, params.grid.length, params.grid.boundary),
      floor_(std::move(floor)), floor_mirrored_(floor_), scales_(derive_scales(params)),
      q_sat_law_(params),
      shear_(grid_.nx, grid_.dx, grid_.periodic(), params.shear.A, params.shear.B),
      bubble_{tan_deg(params.shear.separation_angle_deg), params.shear.reattachment_slope},
      saturation_{grid_.dx / scales_.saturation_length, params.transport.scheme,
                  params.transport.floor_ramp_diameters * params.grains.diameter},
      avalanche_{tan_deg(params.avalanche.static_angle_deg),
                 tan_deg(params.avalanche.dynamic_angle_deg), params.avalanche.max_sweeps} {
  const std::size_t n = grid_.nx;
  if (floor_.size() != n)
    throw std::invalid_argument("ProfileModel: the floor has the wrong number of cells");
  mirror_cells(floor_mirrored_);
  fields_.tau.assign(n, 0.0);
  fields_.surface.assign(n, 0.0);
  fields_.q.assign(n + 1, 0.0);
  for (auto* v : {&h_flow_, &surface_, &tau_hat_, &tau_, &q_sat_, &cover_})
    v->assign(n, 0.0);
  in_bubble_.assign(n, 0);
  set_flow({params.flow.u_star, params.flow.direction});
}

void ProfileModel::set_flow(const Flow& flow) {
  flow_ = flow;
  scales_ = derive_scales(params_, flow.u_star);
  const double slope_term =
      params_.transport.slope_correction && scales_.tau0 > 0.0
          ? scales_.tau_threshold / (scales_.tau0 * params_.transport.slope_mu)
          : 0.0;
  const LinearBed unit{params_.shear.A, params_.shear.B, 1.0, scales_.saturation_length,
                       slope_term};
  radius_per_Qtau_ = spectral_radius(unit, grid_.nx, grid_.dx, relaxation_weight(saturation_));
}

void ProfileModel::face_fluxes(std::span<const double> h, double dt, std::span<double> q) {
  if (flow_.direction == 0 || flow_.u_star <= 0.0) {
    // Stopped flow: no stress, no transport (avalanches still act, see relax()).
    std::fill(q.begin(), q.end(), 0.0);
    std::fill(fields_.tau.begin(), fields_.tau.end(), 0.0);
    std::copy(h.begin(), h.end(), fields_.surface.begin());
    std::fill(fields_.q.begin(), fields_.q.end(), 0.0);
    fields_.bubbles = 0;
    return;
  }
  if (flow_.direction > 0) {
    fluxes_along_flow(h, floor_, dt, q);
    std::copy(tau_.begin(), tau_.end(), fields_.tau.begin());
    std::copy(surface_.begin(), surface_.end(), fields_.surface.begin());
  } else {
    std::copy(h.begin(), h.end(), h_flow_.begin());
    mirror_cells(h_flow_);
    fluxes_along_flow(h_flow_, floor_mirrored_, dt, q);
    mirror_face_fluxes(q);
    std::reverse_copy(tau_.begin(), tau_.end(), fields_.tau.begin());
    std::reverse_copy(surface_.begin(), surface_.end(), fields_.surface.begin());
  }
  std::copy(q.begin(), q.end(), fields_.q.begin());
}

void ProfileModel::fluxes_along_flow(std::span<const double> h, std::span<const double> floor,
                                     double dt, std::span<double> q) {
  const std::size_t n = grid_.nx;
  const double dx = grid_.dx;
  const bool periodic = grid_.periodic();

  // §3: the surface the flow sees, then §2.1: its stress.
  if (params_.shear.bubble) {
    fields_.bubbles = separation_envelope(h, dx, periodic, bubble_, surface_, in_bubble_);
  } else {
    std::copy(h.begin(), h.end(), surface_.begin());
    std::fill(in_bubble_.begin(), in_bubble_.end(), 0);
    fields_.bubbles = 0;
  }
  shear_.perturbation(surface_, tau_hat_);
  total_shear_stress(scales_.tau0, tau_hat_, in_bubble_, tau_);

  // §4.2-4.3: saturated flux with the slope of the bed along the flow (central differences;
  // one-sided at the ends of an open domain).
  for (std::size_t i = 0; i < n; ++i) {
    q_sat_[i] = q_sat_law_(tau_[i], bed_slope(h, i, dx, periodic));
    cover_[i] = h[i] - floor[i];
  }

  // §4.1, §4.4: relaxation towards saturation along the flow, then the floor limit (§10.4).
  const double influx = params_.flow.influx_fraction * q_sat_law_(scales_.tau0, 0.0);
  relax_flux(q_sat_, cover_, saturation_, periodic, influx, q);
  if (dt > 0.0)
    limit_to_sand_cover(q, cover_, dx, dt, periodic);
}

void ProfileModel::limit_fluxes(std::span<const double> h, double dt, std::span<double> q) {
  if (flow_.direction == 0 || dt <= 0.0)
    return;
  const std::size_t n = grid_.nx;
  const bool forward = flow_.direction > 0;
  const auto& floor = forward ? floor_ : floor_mirrored_;
  std::copy(h.begin(), h.end(), h_flow_.begin());
  if (!forward) {
    mirror_cells(h_flow_);
    mirror_face_fluxes(q);
  }
  for (std::size_t i = 0; i < n; ++i)
    cover_[i] = h_flow_[i] - floor[i];
  limit_to_sand_cover(q, cover_, grid_.dx, dt, grid_.periodic());
  if (!forward)
    mirror_face_fluxes(q);
  std::copy(q.begin(), q.end(), fields_.q.begin());
}

void ProfileModel::tendency(std::span<const double> q, std::span<double> dhdt) const {
  exner_tendency(q, grid_.dx, dhdt);
}

AvalancheReport ProfileModel::relax(std::span<double> h) const {
  if (!params_.avalanche.enabled)
    return {};
  if (flow_.direction >= 0)
    return relax_avalanches(h, floor_, grid_.dx, grid_.periodic(), avalanche_);
  // In the flow's frame, so that a reversed run stays the exact mirror of a forward one.
  mirror_cells(h);
  const AvalancheReport r =
      relax_avalanches(h, floor_mirrored_, grid_.dx, grid_.periodic(), avalanche_);
  mirror_cells(h);
  return r;
}

double ProfileModel::stable_step(double fraction) const {
  if (flow_.direction == 0 || flow_.u_star <= 0.0)
    return std::numeric_limits<double>::infinity();
  double steepest_response = 0.0;
  for (double t : fields_.tau)
    steepest_response = std::max(steepest_response, q_sat_law_.derivative(t));
  const double radius = scales_.tau0 * steepest_response * radius_per_Qtau_;
  if (radius <= 0.0)
    return std::numeric_limits<double>::infinity();
  return fraction * ssprk3_stability_radius / radius;
}

} // namespace dunes
