#include "dunes/base/params.hpp"

namespace dunes {

namespace {

// Sand in air (physics.md §9.1): the keys whose default differs from water's.
SceneParams air_defaults() {
  SceneParams p;
  ModelParams& m = p.model;
  m.grid.length = 200.0;
  m.slices.width = 50.0;
  m.grains.diameter = 250e-6;
  m.grains.density = 2650.0;
  m.grains.packing = 0.6226;
  m.flow.fluid = Fluid::air;
  m.flow.density = 1.225;
  m.flow.viscosity = 1.5e-5;
  m.flow.u_star = 0.4;
  m.flow.u_threshold_tc = 0.2;
  m.shear.A = 5.0;
  m.shear.B = 0.55;
  m.shear.separation_angle_deg = 30.0;
  m.transport.law = TransportLaw::aeolian;
  m.transport.threshold_shields = 0.00774;
  m.transport.slope_mu = 0.6;
  m.transport.saturation_length_drag = 2.2;
  m.avalanche.static_angle_deg = 34.0;
  m.avalanche.dynamic_angle_deg = 33.0;
  p.time.duration = 86400.0;
  p.time.max_dt = 3600.0;
  p.time.absolute_tolerance = 1e-4;
  p.initial.shape = InitialShape::gaussian;
  p.initial.height = 5.0;
  p.initial.length = 20.0;
  p.initial.channel_width = 1.0;
  p.initial.amplitude = 1e-3;
  p.initial.wavelength = 20.0;
  p.output.every = 3600.0;
  return p;
}

} // namespace

SceneParams default_parameters(Fluid fluid) {
  return fluid == Fluid::air ? air_defaults() : SceneParams{};
}

} // namespace dunes
