#include "dunes/run.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "dunes/io/output.hpp"
#include "dunes/io/param_table.hpp"
#include "dunes/io/profile_reader.hpp"
#include "dunes/physics/saturation.hpp"
#include "dunes/progress.hpp"
#include "dunes/simulation.hpp"

namespace dunes {

InitialBed initial_bed(const Scene& scene) {
  const auto& p = scene.params;
  const Grid1D grid(p.model.grid.nx, p.model.grid.length, p.model.grid.boundary);
  InitialBed bed = make_initial_bed(grid, p.initial, p.model.grains);
  if (p.initial.shape == InitialShape::file)
    bed.h = read_profile(p.initial.file, p.initial.time_index, grid).h;
  return bed;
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

namespace {
SimulationSettings settings_of(const SceneParams& p) {
  SimulationSettings s;
  s.end_time = p.time.duration;
  s.control.cfl = p.time.cfl;
  s.control.max_dh = p.time.max_dh_diameters * p.model.grains.diameter;
  s.control.max_dt = p.time.max_dt;
  s.max_steps = p.time.max_steps;
  return s;
}
} // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  const auto& p = scene.params;
  InitialBed bed = initial_bed(scene);
  ProfileModel model(p.model, bed.floor);
  const Grid1D& grid = model.grid();

  RunSummary summary;
  summary.output_path = options.output_path.empty() ? p.output.file : options.output_path;
  summary.initial_volume = sand_volume(bed.h, bed.floor, grid.dx);
  OutputWriter writer(summary.output_path, grid, bed.floor, scene,
                      {options.command_line, options.overwrite});

  State state;
  state.h = std::move(bed.h);
  Simulation sim(model, std::move(state), settings_of(p));

  std::vector<double> q(grid.nx + 1);
  sim.every(p.output.every, [&](Simulation& s) {
    const auto& st = s.state();
    s.model().face_fluxes(st.h, 0.0, q); // the fields of the state being written
    const auto& f = s.model().fields();
    Snapshot snap;
    snap.time = st.time;
    snap.h = st.h;
    snap.h_flow = f.surface;
    snap.tau = f.tau;
    snap.q = f.q;
    snap.flow_direction = s.model().flow().direction;
    snap.u_star = s.model().flow().u_star;
    snap.sand_volume = sand_volume(st.h, s.model().floor(), grid.dx);
    snap.sand_in = st.sand_in;
    snap.sand_out = st.sand_out;
    snap.dt = s.last_step().dt;
    snap.steps = static_cast<double>(st.steps);
    writer.write(snap);
  });
  Progress progress(p.time.duration, stderr);
  if (options.progress)
    sim.every_wall(p.output.progress_every, [&](Simulation& s) { progress.update(s); });

  sim.run();
  if (options.progress)
    progress.finish(sim);

  const auto& st = sim.state();
  summary.end_time = st.time;
  summary.steps = st.steps;
  summary.wall_seconds = sim.wall_seconds();
  summary.final_volume = sand_volume(st.h, model.floor(), grid.dx);
  summary.sand_in = st.sand_in;
  summary.sand_out = st.sand_out;
  const double balance =
      summary.final_volume - summary.initial_volume - summary.sand_in + summary.sand_out;
  summary.mass_error =
      summary.initial_volume > 0.0 ? std::abs(balance) / summary.initial_volume : std::abs(balance);
  summary.records = writer.records();
  return summary;
}

std::string describe_scene(const Scene& scene) {
  const auto& m = scene.params.model;
  std::ostringstream out;
  out << "# " << scene.source << ": effective parameters\n";
  std::string section;
  for (const auto& spec : parameter_table()) {
    if (spec.section != section) {
      section = std::string(spec.section);
      out << "\n[" << section << "]\n";
    }
    out << spec.key << " = " << format_value(spec.get(scene.params));
    if (!spec.units.empty() && spec.units != "1")
      out << "  # " << spec.units;
    out << "\n";
  }
  const Scales s = derive_scales(m);
  const SaturatedFlux law(m);
  const Grid1D grid(m.grid.nx, m.grid.length, m.grid.boundary);
  const double q0 = law(s.tau0, 0.0);
  out << "\n# derived scales\n";
  out << "L_drag = " << s.drag_length << " m  (s d)\n";
  out << "L_sat = " << s.saturation_length << " m  (" << s.saturation_length / s.drag_length
      << " L_drag, " << s.saturation_length / grid.dx << " cells)\n";
  out << "dx = " << grid.dx << " m\n";
  out << "shields_number = " << s.shields << "  (threshold " << m.transport.threshold_shields
      << ", u*/u_t = " << (s.u_threshold > 0 ? m.flow.u_star / s.u_threshold : 0.0) << ")\n";
  out << "Re_star = " << m.flow.u_star * m.grains.diameter / m.flow.viscosity << "\n";
  out << "tau0 = " << s.tau0 << " Pa, tau_threshold = " << s.tau_threshold << " Pa\n";
  out << "q_sat_flat = " << q0 << " m2/s (bulk volume per unit width)\n";
  // The stability step on a flat bed, from the linearised scheme.
  ProfileModel model(m, std::vector<double>(grid.nx, 0.0));
  std::vector<double> flat(grid.nx, 1.0), q(grid.nx + 1);
  model.face_fluxes(flat, 0.0, q);
  out << "stability_step_flat_bed = " << model.stable_step(1.0) << " s  (SSP-RK3 limit; runs use "
      << scene.params.time.cfl << " of it)\n";
  return out.str();
}

} // namespace dunes
