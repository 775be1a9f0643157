#pragma once
// Transverse transport between the slices of a sliced model, physics.md §4.3, §6.4 and §7: a
// diffusion of the bed across the flow, either linear, q_y = -D dh/dy, or proportional to the
// local streamwise flux, q_y = -q (u_th/u*) (dh/dy) / mu (bedload deflected by the lateral
// slope). Face fluxes keep it exactly conservative.
//
// Layout: ny rows (slices) of nx cells, row j at y = (j + 1/2) dy; y-face j (0..ny) lies between
// rows j-1 and j. Walls carry no flux; on a periodic y axis face 0 and face ny are the same face.
#include <cstddef>
#include <span>

namespace dunes {

enum class TransverseLaw { linear, flux_proportional };

struct TransverseSettings {
  TransverseLaw law;
  double diffusivity; // D (m^2/s) of the linear law
  double deflection;  // (u_th/u*)/mu of the flux-proportional law: D = deflection |q|
  double dy;          // slice spacing (m)
  bool periodic;      // periodic in y, or walls
};

// Transverse face fluxes qy ((ny+1) x nx, m^2/s, positive towards +y) of the bed h (ny x nx).
// `flux` (ny x nx) is the magnitude of the streamwise bulk flux at cells (flux-proportional law).
void transverse_fluxes(std::span<const double> h, std::span<const double> flux, std::size_t nx,
                       const TransverseSettings& s, std::span<double> qy);

// Adds -(qy[j+1] - qy[j]) / dy to dhdt (ny x nx).
void add_transverse_tendency(std::span<const double> qy, std::size_t nx, double dy,
                             std::span<double> dhdt);

// The non-erodible floor across the slices (physics.md §4.4): scales the transverse fluxes qy down
// where a cell would give more across the slices, in a step of dt (s), than it has left after the
// streamwise part of the step: its cover h - floor plus dt
// times its streamwise net inflow from the x-face fluxes qx (ny x (nx+1), spacing dx). The
// outgoing fluxes of a cell shrink together, to a hair below what it has; each face has one
// donor, so the update stays conservative, and ignoring transverse inflow keeps it safe.
// `share` (ny x nx) is scratch: the factor of each donor.
void limit_transverse_outflow(std::span<const double> h, std::span<const double> floor,
                              std::span<const double> qx, double dx, double dt, std::size_t nx,
                              const TransverseSettings& s, std::span<double> qy,
                              std::span<double> share);

// The largest diffusivity the fluxes use (m^2/s), and the explicit step it allows: the
// transverse modes are real and negative, down to -4 D / dy^2, and SSP-RK3 is stable on the
// negative real axis to 2.51.
double largest_diffusivity(std::span<const double> flux, const TransverseSettings& s);
double transverse_stable_step(double diffusivity, double dy);

} // namespace dunes
