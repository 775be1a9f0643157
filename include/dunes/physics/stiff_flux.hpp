#pragma once
// The linearly implicit face flux of a Rosenbrock-W stage, physics.md §10.8:
//   p = (I + g dt G D)^{-1} q,   in Fourier  p_hat(k) = q_hat(k) / (1 + i g dt omega_d(k)),
// for the streamwise face fluxes q of every row (flow in +x), where D is the Exner divergence
// and G the face-flux response of the flat bed linearised as in §6.3, so that -D G is the
// operator whose symbol is -i omega_d(k) (stability.hpp). Applied to fluxes rather than to
// tendencies, a stage stays in conservative face-flux form: D p is the stage's tendency
// (W^{-1} D q = D (I + g dt G D)^{-1} q), so sand is conserved exactly and the floor limiter of
// §4.4 acts on p as on any flux.
//
// A ring transforms its nx faces as they are (face nx is face 0). An open domain's nx + 1 faces
// are extended evenly about both ends to a period of 2 nx, so that a uniform flux stays uniform
// (omega_d(0) = 0) and no jump is made at the boundary faces; the upwind face keeps its flux, the
// influx the scene prescribes.
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "dunes/physics/stability.hpp"
#include "dunes/physics/transforms.hpp"

namespace dunes {

class StiffFluxSolve {
public:
  StiffFluxSolve(std::size_t nx, std::size_t rows, double dx, bool periodic);

  // The flat bed of the current flow per unit Q_tau (bed.Q_tau is ignored) and the relaxation
  // weight beta of the scheme (§6.3): the symbol omega_d(k) / Q_tau, recomputed only when they
  // differ from the last call's (a flow's change), so that a step computes no symbol.
  void set_bed(const LinearBed& unit_bed, double beta);
  // p = (I + g_dt G D)^{-1} q in place on the x-faces of every row (nx + 1 per row), for the
  // flat bed of set_bed with Q_tau (m^2/s) and g_dt = g dt (s). g_dt Q_tau = 0 leaves q as it is.
  void solve(std::span<double> faces, double Q_tau, double g_dt);

private:
  void solve_chunk(std::size_t chunk, std::span<double> faces, double scale);
  std::size_t nx_, rows_, n_fft_;
  bool periodic_;
  double dx_;
  RowTransforms transforms_;
  LinearBed bed_{0.0, 0.0, 0.0, 0.0, 0.0};
  double beta_ = -1.0;                        // none yet
  std::vector<std::complex<double>> i_omega_; // i omega_d(k) / Q_tau of each mode (1/s per m^2/s)
};

} // namespace dunes
