#include "dunes/io/param_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "dunes/io/choice_names.hpp"

namespace dunes {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
Range positive(double max = inf) {
  return {0.0, max, true, false};
}
Range non_negative(double max = inf) {
  return {0.0, max, false, false};
}
Range closed(double lo, double hi) {
  return {lo, hi, false, false};
}
// 0 (none, or derived from other keys), or a value in [lo, hi]: a value between would be
// meaningless (a subnormal interval would make a loop of 1e300 steps).
Range zero_or(double lo, double hi) {
  return {lo, hi, false, false, true};
}

// The smallest values that mean something (a value below would be round-off, or a loop without
// end): times in s, lengths in m, and tolerances.
constexpr double shortest_time = 1e-6;      // s of simulated time: a microsecond
constexpr double shortest_wall_time = 1e-3; // s of wall-clock time
constexpr double shortest_length = 1e-6;    // m: a micron, below the finest silt
constexpr double narrowest_domain = 1e-3;   // m: a millimetre, a few grains
constexpr double smallest_fraction = 1e-6;  // of a grain diameter, a step limit or a t_c

// The helpers below leave a key's defaults empty: with_defaults() reads them from the
// parameters' own (params.hpp), so that the table shows them without holding a second copy.

// Set and get of a member that holds the value as the table's type T (double, bool, string).
template <class T, class Access> auto setter(Access access) {
  return [access](SceneParams& p, const Value& v) { access(p) = std::get<T>(v); };
}
template <class Access> auto getter(Access access) {
  return [access](const SceneParams& p) { return Value(access(const_cast<SceneParams&>(p))); };
}

template <class Access>
ParamSpec real(std::string_view section, std::string_view key, std::string_view units, Range range,
               std::string_view meaning, std::string_view ref, Access access) {
  return {.section = section,
          .key = key,
          .kind = Kind::real,
          .units = units,
          .range = range,
          .meaning = meaning,
          .reference = ref,
          .set = setter<double>(access),
          .get = getter(access)};
}

template <class Access>
ParamSpec boolean(std::string_view section, std::string_view key, std::string_view meaning,
                  std::string_view ref, Access access) {
  return {.section = section,
          .key = key,
          .kind = Kind::boolean,
          .meaning = meaning,
          .reference = ref,
          .set = setter<bool>(access),
          .get = getter(access)};
}

template <class Access>
ParamSpec text(std::string_view section, std::string_view key, std::string_view meaning,
               Access access) {
  return {.section = section,
          .key = key,
          .kind = Kind::text,
          .meaning = meaning,
          .set = setter<std::string>(access),
          .get = getter(access)};
}

// A member of any integer type, held by the table as a long.
template <class Access>
ParamSpec integer(std::string_view section, std::string_view key, std::string_view units,
                  Range range, std::string_view meaning, std::string_view ref, Access access) {
  return {.section = section,
          .key = key,
          .kind = Kind::integer,
          .units = units,
          .range = range,
          .meaning = meaning,
          .reference = ref,
          .set =
              [access](SceneParams& p, const Value& v) {
                using T = std::remove_reference_t<decltype(access(p))>;
                access(p) = static_cast<T>(std::get<long>(v));
              },
          .get =
              [access](const SceneParams& p) {
                return Value(static_cast<long>(access(const_cast<SceneParams&>(p))));
              }};
}

// A member that takes one of the values of `names` (io/choice_names.hpp), by its name.
template <class E, std::size_t N, class Access>
ParamSpec choice(std::string_view section, std::string_view key,
                 const std::array<Named<E>, N>& names, std::string_view meaning,
                 std::string_view ref, Access access) {
  std::vector<std::string_view> choices;
  for (const auto& n : names)
    choices.push_back(n.name);
  return {.section = section,
          .key = key,
          .kind = Kind::choice,
          .choices = std::move(choices),
          .meaning = meaning,
          .reference = ref,
          .set =
              [access, &names](SceneParams& p, const Value& v) {
                access(p) = value_named(names, std::get<std::string>(v)).value();
              },
          .get =
              [access, &names](const SceneParams& p) {
                return Value(std::string(name_of(names, access(const_cast<SceneParams&>(p)))));
              }};
}

// Each key's defaults for water and for air, as the parameters of each fluid have them (with one
// phase, for the keys of a phase to read).
std::vector<ParamSpec> with_defaults(std::vector<ParamSpec> table) {
  SceneParams water = default_parameters(Fluid::water), air = default_parameters(Fluid::air);
  water.schedule.emplace_back();
  air.schedule.emplace_back();
  for (auto& spec : table) {
    spec.water_default = spec.get(water);
    spec.air_default = spec.get(air);
  }
  return table;
}

std::vector<ParamSpec> build_table() {
  // clang-format off
  return {
    // [grid]
    integer("grid", "nx", "1", closed(8, 1 << 24),
            "number of cells along x", "§10.7",
            [](SceneParams& p) -> std::size_t& { return p.model.grid.nx; }),
    real("grid", "length", "m", closed(narrowest_domain, 1e6),
         "domain length along x (the flume's circumference on a ring)", "§9.1",
         [](SceneParams& p) -> double& { return p.model.grid.length; }),
    choice("grid", "accuracy", accuracy_names,
           "resolution preset instead of grid.nx: the next power of two of cells giving dx <= "
           "L_sat/2, L_sat/4 or L_sat/8 (flume case c, 1024/2048/4096 cells, against 8192 at a "
           "quarter of the step: final profile 1.1/1.2/0.7 %, T/t_c within 0.8/0.4/0.3 %, wall "
           "3/8/32 s; docs/performance.md)",
           "§10", [](SceneParams& p) -> Accuracy& { return p.model.grid.accuracy; }),
    choice("grid", "boundary", boundary_names,
           "periodic ring, or open with upwind influx and free outflow", "§10.2",
           [](SceneParams& p) -> Boundary& { return p.model.grid.boundary; }),
    boolean("grid", "follow_dune",
            "open bed: the frame moves with the dune by whole cells, keeping the sand's centroid "
            "where it began (x stays the frame's; the series frame_offset gives its lab position)",
            "§7", [](SceneParams& p) -> bool& { return p.model.grid.follow_dune; }),
    // [slices]: a sliced bed h(x, y) (physics.md §6.4, §7)
    integer("slices", "ny", "1", closed(1, 65536),
            "number of slices across the flow (1: the 2D profile model)", "§6.4",
            [](SceneParams& p) -> std::size_t& { return p.model.slices.ny; }),
    real("slices", "width", "m", closed(narrowest_domain, 1e6), "domain width across the flow",
         "§7", [](SceneParams& p) -> double& { return p.model.slices.width; }),
    choice("slices", "boundary", slice_boundary_names,
           "across the flow: closed walls or periodic", "§7",
           [](SceneParams& p) -> bool& { return p.model.slices.periodic; }),
    choice("slices", "coupling", coupling_names,
           "transverse transport: none, D d2h/dy2, or q_y = -q (u_th/u*) (dh/dy)/mu", "§4.3, §7",
           [](SceneParams& p) -> Coupling& { return p.model.slices.coupling; }),
    choice("slices", "shear", slice_shear_names,
           "shear stress: the 1D kernel on each slice (sliced 3D), or the 2D kernel with tau_y "
           "and the flux along the stress vector, both components relaxed over L_sat (full 3D)",
           "§2.4, §7", [](SceneParams& p) -> bool& { return p.model.slices.full_shear; }),
    real("slices", "diffusivity", "m2 s-1", non_negative(1e3),
         "D of the linear coupling", "§6.4",
         [](SceneParams& p) -> double& { return p.model.slices.diffusivity; }),
    // [grains]
    real("grains", "diameter", "m", closed(shortest_length, 0.1),
         "grain diameter d", "§9",
         [](SceneParams& p) -> double& { return p.model.grains.diameter; }),
    real("grains", "density", "kg m-3", positive(25000.0),
         "grain density rho_p", "§9",
         [](SceneParams& p) -> double& { return p.model.grains.density; }),
    real("grains", "packing", "1", {0.0, 1.0, true, false},
         "bulk packing fraction phi of the bed", "§5.1",
         [](SceneParams& p) -> double& { return p.model.grains.packing; }),
    // [flow]
    choice("flow", "fluid", fluid_names,
           "the fluid; it selects the defaults of every other key (water: flume, air: aeolian)",
           "§9", [](SceneParams& p) -> Fluid& { return p.model.flow.fluid; }),
    real("flow", "density", "kg m-3", positive(25000.0),
         "fluid density rho_f", "§9",
         [](SceneParams& p) -> double& { return p.model.flow.density; }),
    real("flow", "viscosity", "m2 s-1", positive(1.0),
         "kinematic viscosity nu (reported in Re*)", "§9",
         [](SceneParams& p) -> double& { return p.model.flow.viscosity; }),
    real("flow", "u_star", "m s-1", non_negative(10.0),
         "shear velocity of the undisturbed flow u*", "§2.1",
         [](SceneParams& p) -> double& { return p.model.flow.u_star; }),
    integer("flow", "direction", "1", closed(-1, 1),
            "flow direction s_f: +1 along +x, -1 along -x, 0 stopped (only avalanches act)",
            "§2.1", [](SceneParams& p) -> int& { return p.model.flow.direction; }),
    real("flow", "angle_deg", "degree", closed(-360.0, 360.0),
         "axis of the flow, from +x towards +y; direction runs along it. Other than a multiple "
         "of 180 only on a doubly periodic full 3D bed without a separation bubble",
         "§7.1", [](SceneParams& p) -> double& { return p.model.flow.angle_deg; }),
    real("flow", "u_threshold_tc", "m s-1", non_negative(10.0),
         "threshold shear velocity u_th used only in the time scale t_c", "§8.1",
         [](SceneParams& p) -> double& { return p.model.flow.u_threshold_tc; }),
    real("flow", "influx_fraction", "1", non_negative(10.0),
         "open domain: upwind influx over the flat-bed saturated flux", "§10.2",
         [](SceneParams& p) -> double& { return p.model.flow.influx_fraction; }),
    boolean("flow", "recirculate",
            "open domain: the sand leaving downwind enters upwind in the next step, spread evenly "
            "across the width (a dune fed by the field it sheds into; replaces influx_fraction)",
            "§7",
            [](SceneParams& p) -> bool& { return p.model.flow.recirculate; }),
    real("flow", "spin_up_time", "s", zero_or(shortest_time, 1e6),
         "response time of the channel flow to its drive at u_star under quadratic wall friction "
         "(spin-up from rest reaches tanh(1) = 76 % of u* after it; spin-down and reversal follow "
         "the same friction length, spin_up_time * u_star); 0: the flow follows its drive at once",
         "§2.5", [](SceneParams& p) -> double& { return p.model.flow.spin_up_time; }),
    integer("flow", "repeat", "1", closed(1, 10000),
            "times the [[flow.phase]] schedule's phases from flow.repeat_from on run, one cycle "
            "after the other (alternating or periodic flows); the effective scene lists them all",
            "", [](SceneParams& p) -> long& { return p.repeat; }),
    integer("flow", "repeat_from", "1", closed(1, 10000),
            "the first phase (from 1) of the schedule's repeated cycle; the phases before it run "
            "once (a development before the periodic regime)",
            "", [](SceneParams& p) -> long& { return p.repeat_from; }),
    // [shear]
    real("shear", "A", "1", positive(100.0),
         "symmetric shear coefficient A of tau_hat1 = A(|k| + iBk) h", "§2.1, §2.3",
         [](SceneParams& p) -> double& { return p.model.shear.A; }),
    real("shear", "B", "1", non_negative(10.0),
         "asymmetric shear coefficient B (shifts the stress maximum upwind)", "§2.1, §2.3",
         [](SceneParams& p) -> double& { return p.model.shear.B; }),
    boolean("shear", "bubble", "separation bubble in the lee of slip faces", "§3",
            [](SceneParams& p) -> bool& { return p.model.shear.bubble; }),
    real("shear", "separation_angle_deg", "degree", {0.0, 90.0, true, true},
         "lee slope angle above which the flow separates at a brink (below the static angle)",
         "§3",
         [](SceneParams& p) -> double& { return p.model.shear.separation_angle_deg; }),
    real("shear", "persistence_angle_deg", "degree", {0.0, 90.0, false, true},
         "hysteresis of separation: a brink of the last step keeps its bubble while its lee stays "
         "steeper than this angle (below separation_angle_deg); 0: no hysteresis",
         "§3.1", [](SceneParams& p) -> double& { return p.model.shear.persistence_angle_deg; }),
    real("shear", "reattachment_slope", "1", positive(2.0),
         "c, steepest slope of the separating streamline", "§3",
         [](SceneParams& p) -> double& { return p.model.shear.reattachment_slope; }),
    choice("shear", "full_kernel", full_shear_kernel_names,
           "symbol of the full 3D model (slices.shear = \"full\"): constant A, B, or Weng's "
           "with coefficients from z0 mode by mode (A and B then unused there)",
           "§2.2, §2.4",
           [](SceneParams& p) -> FullShearKernel& { return p.model.shear.full_kernel; }),
    real("shear", "roughness_length", "m", zero_or(1e-9, 1.0),
         "z0 of Weng's kernel; 0 takes d/30", "§2.2, §2.3",
         [](SceneParams& p) -> double& { return p.model.shear.roughness_length; }),
    boolean("shear", "inscribed_band",
            "the full 3D kernel makes no stress at wavenumbers on or outside the ellipse inscribed "
            "in the grid's band, (kx dx/pi)^2 + (ky dy/pi)^2 >= 1: the corner modes, which a flow "
            "at an angle does not damp, and the Nyquist modes, which two flows' kernels treat "
            "differently",
            "§2.6", [](SceneParams& p) -> bool& { return p.model.shear.inscribed_band; }),
    // [transport]
    choice("transport", "law", transport_law_names,
           "saturated flux law: Meyer-Peter-Mueller bedload, or linear in tau - tau_t", "§4.2",
           [](SceneParams& p) -> TransportLaw& { return p.model.transport.law; }),
    real("transport", "threshold_shields", "1", non_negative(10.0),
         "transport threshold Shields number theta_t (not the u_th of t_c)", "§4.2",
         [](SceneParams& p) -> double& { return p.model.transport.threshold_shields; }),
    real("transport", "mpm_coefficient", "1", positive(1000.0),
         "prefactor of Phi = C (theta - theta_t)^n", "§4.2",
         [](SceneParams& p) -> double& { return p.model.transport.mpm_coefficient; }),
    real("transport", "mpm_exponent", "1", closed(1.0, 3.0),
         "exponent n of the bedload law", "§4.2",
         [](SceneParams& p) -> double& { return p.model.transport.mpm_exponent; }),
    real("transport", "aeolian_coefficient", "1", positive(1000.0),
         "Omega of q_s/Q = Omega sqrt(theta_t)(theta - theta_t)", "§4.2",
         [](SceneParams& p) -> double& { return p.model.transport.aeolian_coefficient; }),
    real("transport", "slope_mu", "1", positive(10.0),
         "friction mu of the slope threshold tau_t (1 + dh/dx / mu)", "§4.3",
         [](SceneParams& p) -> double& { return p.model.transport.slope_mu; }),
    boolean("transport", "slope_correction",
            "raise the threshold on uphill slopes", "§4.3",
            [](SceneParams& p) -> bool& { return p.model.transport.slope_correction; }),
    real("transport", "saturation_length_drag", "1", closed(smallest_fraction, 1000.0),
         "saturation length in drag lengths, L_sat / L_drag", "§4.1",
         [](SceneParams& p) -> double& { return p.model.transport.saturation_length_drag; }),
    real("transport", "saturation_length", "m", zero_or(shortest_length, 1e4),
         "saturation length L_sat; 0 takes saturation_length_drag L_drag", "§4.1",
         [](SceneParams& p) -> double& { return p.model.transport.saturation_length; }),
    real("transport", "deposition_length_drag", "1", zero_or(smallest_fraction, 1000.0),
         "deposition length in drag lengths, over which the flux decays where it exceeds q_s "
         "(the bed gains sand); 0 takes L_sat (one length for erosion and deposition)",
         "§4.5", [](SceneParams& p) -> double& { return p.model.transport.deposition_length_drag; }),
    choice("transport", "scheme", saturation_scheme_names,
           "upwind integration of the saturation equation", "§10.3",
           [](SceneParams& p) -> SaturationScheme& { return p.model.transport.scheme; }),
    real("transport", "floor_ramp_diameters", "1", closed(smallest_fraction, 1000.0),
         "sand cover (in d) over the floor below which erosion fades to zero", "§4.4",
         [](SceneParams& p) -> double& { return p.model.transport.floor_ramp_diameters; }),
    // [avalanche]
    boolean("avalanche", "enabled", "relax slopes steeper than the static angle",
            "§5.2", [](SceneParams& p) -> bool& { return p.model.avalanche.enabled; }),
    real("avalanche", "static_angle_deg", "degree", {0.0, 90.0, true, true},
         "static angle of repose: steeper slopes avalanche (glass beads in water / sand in air)",
         "§5.2", [](SceneParams& p) -> double& { return p.model.avalanche.static_angle_deg; }),
    real("avalanche", "dynamic_angle_deg", "degree", {0.0, 90.0, true, true},
         "dynamic angle of repose: avalanches relax slopes down to it", "§5.2",
         [](SceneParams& p) -> double& { return p.model.avalanche.dynamic_angle_deg; }),
    integer("avalanche", "max_sweeps", "1", closed(1, 1000000),
            "most exchange sweeps per step, after each row's faces are relaxed as lines", "§5.2",
            [](SceneParams& p) -> int& { return p.model.avalanche.max_sweeps; }),
    // [time]
    real("time", "duration", "s", closed(shortest_time, 1e12),
         "simulated time of the run", "",
         [](SceneParams& p) -> double& { return p.time.duration; }),
    real("time", "cfl", "1", closed(smallest_fraction, 1.0),
         "time step as a fraction of the linear stability limit of SSP-RK3", "§10.4",
         [](SceneParams& p) -> double& { return p.time.cfl; }),
    real("time", "max_dh_repose_fraction", "1", closed(smallest_fraction, 1e3),
         "largest bed change in one step, as a fraction of one cell's rise at the dynamic angle "
         "(the smaller of dx and dy times tan avalanche.dynamic_angle_deg)",
         "§10.4", [](SceneParams& p) -> double& { return p.time.max_dh_repose_fraction; }),
    real("time", "max_dt", "s", closed(shortest_time, 1e9), "longest time step", "§10.4",
         [](SceneParams& p) -> double& { return p.time.max_dt; }),
    integer("time", "max_steps", "1", closed(1, 1e15),
            "guard: most time steps of a run", "",
            [](SceneParams& p) -> long& { return p.time.max_steps; }),
    choice("time", "integrator", integrator_names,
           "time stepping: SSP-RK3 at time.cfl of its stability limit, an adaptive embedded "
           "Runge-Kutta pair with error control (orders 2(1), 3(2), 5(4)), or the linearly "
           "implicit Rosenbrock-W scheme ROS2 with error control, free of the streamwise fast-wave "
           "limit",
           "§10.4, §10.8",
           [](SceneParams& p) -> Integrator& { return p.time.integrator; }),
    real("time", "relative_tolerance", "1", {1e-12, 1.0, false, true},
         "relative error per step of the adaptive integrators and ros2", "§10.4",
         [](SceneParams& p) -> double& { return p.time.relative_tolerance; }),
    real("time", "absolute_tolerance", "m", closed(1e-15, 1.0),
         "absolute bed error per step of the adaptive integrators and ros2", "§10.4",
         [](SceneParams& p) -> double& { return p.time.absolute_tolerance; }),
    // [initial]
    choice("initial", "shape", initial_shape_names,
           "initial bed: flat sand, triangular heap, Gaussian ridge, sinusoid, a netCDF file; on "
           "a sliced bed also a cone or a round Gaussian hill",
           "", [](SceneParams& p) -> InitialShape& { return p.initial.shape; }),
    real("initial", "height", "m", zero_or(shortest_length, 1e4),
         "heap or hill height (0: from mass and length)", "",
         [](SceneParams& p) -> double& { return p.initial.height; }),
    real("initial", "length", "m", zero_or(shortest_length, 1e6),
         "heap base length, or Gaussian width L of exp(-(x/L)^2) (0: from mass and height)", "",
         [](SceneParams& p) -> double& { return p.initial.length; }),
    real("initial", "mass", "kg", non_negative(1e12),
         "heap mass, with channel_width and packing (0: from height and length)", "§8.2",
         [](SceneParams& p) -> double& { return p.initial.mass; }),
    real("initial", "channel_width", "m", closed(narrowest_domain, 1e6),
         "channel width that turns a heap's mass into a cross-section", "§8.2",
         [](SceneParams& p) -> double& { return p.initial.channel_width; }),
    real("initial", "centre", "m", non_negative(1e6),
         "position of the heap's or hill's crest (0: the middle of the domain)", "",
         [](SceneParams& p) -> double& { return p.initial.centre; }),
    real("initial", "centre_y", "m", non_negative(1e6),
         "position across the flow of a cone or hill (0: the middle)", "",
         [](SceneParams& p) -> double& { return p.initial.centre_y; }),
    real("initial", "radius", "m", zero_or(shortest_length, 1e6),
         "cone base radius, or the hill's width L of exp(-(r/L)^2) (0: from volume)", "",
         [](SceneParams& p) -> double& { return p.initial.radius; }),
    real("initial", "volume", "m3", non_negative(1e12),
         "cone bulk volume, with its height (0: from radius and height)", "",
         [](SceneParams& p) -> double& { return p.initial.volume; }),
    real("initial", "sand_thickness", "m", non_negative(1e4),
         "uniform sand layer on the non-erodible floor", "§4.4",
         [](SceneParams& p) -> double& { return p.initial.sand_thickness; }),
    real("initial", "amplitude", "m", non_negative(1e4),
         "sinusoid amplitude", "§6",
         [](SceneParams& p) -> double& { return p.initial.amplitude; }),
    real("initial", "wavelength", "m", closed(shortest_length, 1e6),
         "sinusoid wavelength (a whole number of them must fit a ring)", "§6",
         [](SceneParams& p) -> double& { return p.initial.wavelength; }),
    text("initial", "file", "netCDF output of an earlier run to start from (shape = \"file\")",
         [](SceneParams& p) -> std::string& { return p.initial.file; }),
    integer("initial", "time_index", "1", closed(-1, 1e15),
            "record of that file to start from (-1: the last)", "",
            [](SceneParams& p) -> long& { return p.initial.time_index; }),
    integer("initial", "phase", "1", closed(0, 1e6),
            "start from the last record of this flow phase of that file (0: use time_index)", "",
            [](SceneParams& p) -> long& { return p.initial.phase; }),
    real("initial", "noise", "m", non_negative(1e4),
         "amplitude of a white noise added to the initial bed, uniform in [-noise, noise] per "
         "cell and kept above the floor, which adds sand where the cover is thinner than it "
         "(seeds the instability of a flat bed; 0: none)",
         "§6.7", [](SceneParams& p) -> double& { return p.initial.noise; }),
    integer("initial", "seed", "1", closed(0, 16777215),
            "seed of that noise (below 2^24): the same seed gives the same bed on any machine",
            "",
            [](SceneParams& p) -> long& { return p.initial.seed; }),
    // [[flow.phase]]: one table per phase of a schedule; each sets exactly one end.
    integer("flow.phase", "direction", "1", closed(-1, 1),
            "flow direction of the phase: +1, -1 or 0 (stopped)", "§2.1",
            [](SceneParams& p) -> int& { return p.schedule.back().direction; }),
    real("flow.phase", "u_star", "m s-1", {-1.0, 10.0, false, false},
         "shear velocity of the phase (-1: flow.u_star)", "§2.1",
         [](SceneParams& p) -> double& { return p.schedule.back().u_star; }),
    real("flow.phase", "angle_deg", "degree", closed(-360.0, 360.0),
         "axis of the phase's flow (unset: flow.angle_deg)", "§7.1",
         [](SceneParams& p) -> double& { return p.schedule.back().angle_deg; }),
    real("flow.phase", "duration", "s", closed(shortest_time, 1e12), "the phase lasts this long",
         "", [](SceneParams& p) -> double& { return p.schedule.back().duration; }),
    real("flow.phase", "end_time", "s", closed(shortest_time, 1e12),
         "the phase ends at this time since the run began", "",
         [](SceneParams& p) -> double& { return p.schedule.back().end_time; }),
    real("flow.phase", "duration_tc", "1", closed(smallest_fraction, 1e9),
         "the phase lasts this many t_c (t_c from the dune length when the phase starts)",
         "§8.1", [](SceneParams& p) -> double& { return p.schedule.back().duration_tc; }),
    boolean("flow.phase", "steady",
            "the phase ends when the dune is steady (see [diagnostics]); needs max_duration",
            "§8.3", [](SceneParams& p) -> bool& { return p.schedule.back().steady; }),
    real("flow.phase", "max_duration", "s", closed(shortest_time, 1e12),
         "guard: longest duration of a steady phase", "",
         [](SceneParams& p) -> double& { return p.schedule.back().max_duration; }),
    // [diagnostics]
    real("diagnostics", "central_slice_diameters", "1", closed(smallest_fraction, 1e9),
         "width (in d) of the central slice whose profile a sliced bed reports", "§8.3",
         [](SceneParams& p) -> double& { return p.diagnostics.central_slice_diameters; }),
    real("diagnostics", "edge_diameters", "1", closed(smallest_fraction, 1e6),
         "height (in d) above the base level where a dune's edges are placed", "§8.3",
         [](SceneParams& p) -> double& { return p.diagnostics.edge_diameters; }),
    real("diagnostics", "steady_window_tc", "1", closed(smallest_fraction, 1e6),
         "steady when Z/L, L_stoss/L and the followed sand stay in their band over this many t_c",
         "§8.3",
         [](SceneParams& p) -> double& { return p.diagnostics.steady_window_tc; }),
    real("diagnostics", "steady_tolerance", "1", closed(1e-12, 1.0),
         "relative half-width of the band of the steady criterion", "§8.3",
         [](SceneParams& p) -> double& { return p.diagnostics.steady_tolerance; }),
    boolean("diagnostics", "steady_sand",
            "the followed sand must stay in its band too; false: a dune that loses sand at a "
            "steady shape (an open bed without influx) is steady when Z/L and L_stoss/L are",
            "§8.3", [](SceneParams& p) -> bool& { return p.diagnostics.steady_sand; }),
    real("diagnostics", "every", "s", zero_or(shortest_time, 1e12),
         "simulated time between diagnostic samples (0: t_c / 1000 of each phase, t_c from the "
         "dune length when the phase starts, or output.every in a phase without a dune or below "
         "threshold; "
         "the development time is interpolated between samples)",
         "§8.3",
         [](SceneParams& p) -> double& { return p.diagnostics.every; }),
    // [output]
    text("output", "file", "netCDF output file (the -o option overrides it)",
         [](SceneParams& p) -> std::string& { return p.output.file; }),
    real("output", "every", "s", closed(shortest_time, 1e12),
         "simulated time between output records", "",
         [](SceneParams& p) -> double& { return p.output.every; }),
    real("output", "progress_every", "s", closed(shortest_wall_time, 1e9),
         "wall-clock time between progress lines", "",
         [](SceneParams& p) -> double& { return p.output.progress_every; }),
    real("output", "checkpoint_every", "s", zero_or(shortest_time, 1e12),
         "simulated time between checkpoints, from which `dunes run --restart` continues the "
         "run exactly (0: none; a stop by signal or by the guard writes one too)", "",
         [](SceneParams& p) -> double& { return p.output.checkpoint_every; }),
    real("output", "checkpoint_wall_every", "s", zero_or(shortest_wall_time, 1e9),
         "wall-clock time between checkpoints (0: none)", "",
         [](SceneParams& p) -> double& { return p.output.checkpoint_wall_every; }),
    text("output", "checkpoint_file",
         "checkpoint file (empty: the output file's name with .ckpt appended)",
         [](SceneParams& p) -> std::string& { return p.output.checkpoint_file; }),
    integer("output", "deflate_level", "1", closed(0, 9),
            "zlib compression level of the output's fields (0: none; 1 compresses a flume's "
            "output several-fold at a small cost in time, higher levels gain little)", "",
            [](SceneParams& p) -> int& { return p.output.deflate_level; }),
  };
  // clang-format on
}

// Edit distance counting a swap of neighbours as one edit (optimal string alignment).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t w = b.size() + 1;
  std::vector<std::size_t> d((a.size() + 1) * w);
  for (std::size_t i = 0; i <= a.size(); ++i)
    d[i * w] = i;
  for (std::size_t j = 0; j <= b.size(); ++j)
    d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
      std::size_t v = std::min(
          {d[(i - 1) * w + j] + 1, d[i * w + j - 1] + 1, d[(i - 1) * w + j - 1] + (same ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        v = std::min(v, d[(i - 2) * w + j - 2] + 1);
      d[i * w + j] = v;
    }
  return d[a.size() * w + b.size()];
}

// Letters two words share (as multisets): breaks ties between equally distant names.
std::size_t shared_letters(std::string_view a, std::string_view b) {
  std::array<int, 256> count{};
  for (unsigned char c : a)
    ++count[c];
  std::size_t shared = 0;
  for (unsigned char c : b)
    if (count[c]-- > 0)
      ++shared;
  return shared;
}

template <class Names>
std::optional<std::string> closest(std::string_view word, const Names& names) {
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1, best_shared = 0;
  for (std::string_view name : names) {
    const std::size_t d = edit_distance(word, name), shared = shared_letters(word, name);
    if (d < best_distance || (d == best_distance && best && shared > best_shared)) {
      best_distance = d;
      best_shared = shared;
      best = std::string(name);
    }
  }
  return best;
}

} // namespace

bool Range::contains(double v) const {
  if (std::isnan(v))
    return false;
  if (or_zero && v == 0.0)
    return true;
  const bool above = min_open ? v > min : v >= min;
  const bool below = max_open ? v < max : v <= max;
  return above && below && std::isfinite(v);
}

std::string Range::describe() const {
  auto num = [](double v) {
    if (std::isinf(v))
      return std::string(v > 0 ? "inf" : "-inf");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  return std::string(min_open ? "(" : "[") + num(min) + ", " + num(max) + (max_open ? ")" : "]");
}

std::string ParamSpec::name() const {
  return std::string(section) + "." + std::string(key);
}

std::string output_name(const ParamSpec& spec) {
  std::string name = "param_" + spec.name();
  for (char& c : name)
    if (c == '.')
      c = '_';
  return name;
}

Value phase_value(const ParamSpec& spec, const SceneParams& p, std::size_t k) {
  SceneParams one; // the phase alone, so the table's accessors see it as the last one
  one.schedule = {p.schedule.at(k)};
  return spec.get(one);
}

std::string ParamSpec::allowed() const {
  switch (kind) {
  case Kind::boolean:
    return "true or false";
  case Kind::integer:
    return "an integer in " + range.describe();
  case Kind::real: {
    std::string out = range.or_zero ? "0 or a finite number in " : "a finite number in ";
    out += range.describe();
    if (!units.empty() && units != "1") { // "1": dimensionless, nothing to say
      out += ' ';
      out += units;
    }
    return out;
  }
  case Kind::text:
    return "a string without control characters";
  case Kind::choice: {
    std::string out = "one of";
    for (auto c : choices)
      out += " \"" + std::string(c) + "\"";
    return out;
  }
  }
  return "";
}

std::span<const ParamSpec> parameter_table() {
  static const std::vector<ParamSpec> table = with_defaults(build_table());
  return table;
}

const ParamSpec* find_parameter(std::string_view section, std::string_view key) {
  for (const auto& p : parameter_table())
    if (p.section == section && p.key == key)
      return &p;
  return nullptr;
}

std::optional<PhaseKeyName> phase_key_name(std::string_view name) {
  constexpr std::string_view prefix = "flow.phase[";
  if (!name.starts_with(prefix))
    return std::nullopt;
  const auto close = name.find("].", prefix.size());
  if (close == std::string_view::npos)
    return std::nullopt;
  const auto digits = name.substr(prefix.size(), close - prefix.size());
  if (digits.empty() || digits.size() > 6 ||
      digits.find_first_not_of("0123456789") != std::string_view::npos)
    return std::nullopt;
  std::size_t phase = 0;
  for (char c : digits)
    phase = 10 * phase + static_cast<std::size_t>(c - '0');
  return PhaseKeyName{phase, name.substr(close + 2)};
}

const ParamSpec* find_named_parameter(std::string_view name) {
  if (const auto parts = phase_key_name(name))
    return find_parameter("flow.phase", parts->key);
  const auto dot = name.find('.');
  if (dot == std::string_view::npos)
    return nullptr;
  const ParamSpec* spec = find_parameter(name.substr(0, dot), name.substr(dot + 1));
  return spec && !is_phase_key(*spec) ? spec : nullptr;
}

bool is_section(std::string_view section) {
  for (const auto& p : parameter_table())
    if (p.section == section)
      return true;
  return false;
}

namespace {
// Keys of earlier versions and what took their place, for the message that refuses them.
struct ReplacedKey {
  std::string_view section, key, message;
};
constexpr std::array replaced_keys{
    ReplacedKey{"time", "max_dh_diameters",
                "was replaced by 'max_dh_repose_fraction', the bed-change bound as a fraction of "
                "one cell's rise at the dynamic angle rather than in grain diameters (physics.md "
                "section 10.4)"},
};
} // namespace

std::optional<std::string> replaced_key(std::string_view section, std::string_view key) {
  for (const auto& r : replaced_keys)
    if (r.section == section && r.key == key)
      return std::string(r.message);
  return std::nullopt;
}

std::optional<std::string> suggest_key(std::string_view section, std::string_view key) {
  std::vector<std::string_view> keys;
  for (const auto& p : parameter_table())
    if (p.section == section)
      keys.push_back(p.key);
  if (auto k = closest(key, keys))
    return k;
  // The key may belong to another section.
  for (const auto& p : parameter_table())
    if (p.key == key)
      return p.name();
  return std::nullopt;
}

std::optional<std::string> suggest_section(std::string_view section) {
  std::vector<std::string_view> sections;
  for (const auto& p : parameter_table())
    if (std::find(sections.begin(), sections.end(), p.section) == sections.end())
      sections.push_back(p.section);
  return closest(section, sections);
}

std::string format_value(const Value& v) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(long i) const { return std::to_string(i); }
    std::string operator()(double d) const {
      char buf[40];
      for (int digits = 15; digits <= 17; ++digits) { // shortest form that reads back exactly
        std::snprintf(buf, sizeof buf, "%.*g", digits, d);
        if (std::strtod(buf, nullptr) == d)
          break;
      }
      std::string s = buf;
      if (s.find_first_of(".eEn") == std::string::npos)
        s += ".0";
      return s;
    }
    std::string operator()(const std::string& s) const { // a TOML basic string
      std::string out = "\"";
      for (const char c : s) {
        if (c == '"' || c == '\\') {
          out += '\\';
          out += c;
        } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          char code[8];
          std::snprintf(code, sizeof code, "\\u%04X", static_cast<unsigned>(c));
          out += code;
        } else {
          out += c;
        }
      }
      return out + "\"";
    }
  };
  return std::visit(Visitor{}, v);
}

bool is_phase_key(const ParamSpec& spec) {
  return spec.section == "flow.phase";
}

} // namespace dunes
