#pragma once
// The 2D profile model h(x): the state's tendency for a given flow, and the projections applied
// after a step (avalanches). It owns no time loop: a Simulation drives it (simulation.hpp).
//
// Every kernel works for a flow in +x. A flow in -x is computed by mirroring the profile, running
// the same kernels and mirroring the results back (physics.md §2.1, §10.6), which makes a
// reversed run the exact mirror image of a forward one.
#include <cstddef>
#include <span>
#include <vector>

#include "dunes/grid.hpp"
#include "dunes/params.hpp"
#include "dunes/physics/avalanche.hpp"
#include "dunes/physics/bubble.hpp"
#include "dunes/physics/saturation.hpp"
#include "dunes/physics/shear.hpp"
#include "dunes/physics/transport.hpp"

namespace dunes {

struct Flow {
  double u_star = 0.0; // m/s
  int direction = 1;   // +1, -1, or 0 for stopped flow
};

// What a flux evaluation saw, kept for output and diagnostics (lab frame).
struct FluxFields {
  std::vector<double> tau;     // bed shear stress (Pa), cells
  std::vector<double> surface; // surface seen by the flow h_s (m), cells
  std::vector<double> q;       // bulk flux (m^2/s), faces 0..nx, positive in +x
  std::size_t bubbles = 0;
};

class ProfileModel {
public:
  ProfileModel(const ModelParams& params, std::vector<double> floor);

  const Grid1D& grid() const { return grid_; }
  const ModelParams& params() const { return params_; }
  std::span<const double> floor() const { return floor_; }
  const Flow& flow() const { return flow_; }
  void set_flow(const Flow& flow);

  // Face fluxes q[0..nx] (m^2/s, +x positive) of the profile h for the current flow, limited so
  // that a step of length dt leaves no cell below the floor (dt <= 0: no limit). Also records
  // tau, h_s and q in fields().
  void face_fluxes(std::span<const double> h, double dt, std::span<double> q);

  // Applies the floor limit of face_fluxes to fluxes evaluated with dt <= 0.
  void limit_fluxes(std::span<const double> h, double dt, std::span<double> q);

  // dh/dt (m/s) from face fluxes (physics.md §5.1).
  void tendency(std::span<const double> q, std::span<double> dhdt) const;

  // Post-step projection: avalanche relaxation (physics.md §5.2).
  AvalancheReport relax(std::span<double> h) const;

  // The explicit step (s) at which the linearised scheme sits at `fraction` of its stability
  // limit for the stresses of the last evaluation (see physics/stability.hpp).
  double stable_step(double fraction) const;

  const FluxFields& fields() const { return fields_; }
  const Scales& scales() const { return scales_; }
  const SaturatedFlux& saturated_flux() const { return q_sat_law_; }

private:
  // Fluxes for a flow in +x of the profile h over the floor `floor` (both in the flow's frame).
  void fluxes_along_flow(std::span<const double> h, std::span<const double> floor, double dt,
                         std::span<double> q);

  ModelParams params_;
  Grid1D grid_;
  std::vector<double> floor_;
  std::vector<double> floor_mirrored_;
  Flow flow_;
  Scales scales_;
  SaturatedFlux q_sat_law_;
  ShearKernel shear_;
  BubbleSettings bubble_;
  SaturationSettings saturation_;
  AvalancheSettings avalanche_;
  double radius_per_Qtau_ = 0.0; // spectral radius of the linear operator per unit Q_tau (1/s)

  FluxFields fields_;
  // Work buffers in the flow's frame, allocated once.
  std::vector<double> h_flow_, surface_, tau_hat_, tau_, q_sat_, cover_;
  std::vector<unsigned char> in_bubble_;
};

} // namespace dunes
