#include "dunes/app/bmi.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

#include "dunes/app/fields.hpp"
#include "dunes/app/memory_budget.hpp"
#include "dunes/app/run.hpp"
#include "dunes/diagnostics/shape.hpp"
#include "dunes/diagnostics/timescale.hpp"
#include "dunes/integrators/explicit.hpp"
#include "dunes/io/param_table.hpp"
#include "dunes/model/model.hpp"
#include "dunes/observers/diagnostics_sampler.hpp"
#include "dunes/simulation/simulation.hpp"

namespace dunes {

namespace {

enum GridId : int { cells_grid = 0, faces_grid = 1, scalar_grid = 2 };

bool is_variable(const FieldInfo& f) {
  return f.bmi != BmiRole::none;
}
bool is_input(const FieldInfo& f) {
  return f.bmi == BmiRole::input_output;
}

std::vector<std::string> names_of(bool (*keep)(const FieldInfo&)) {
  std::vector<std::string> names;
  for (const auto& f : output_fields())
    if (keep(f))
      names.emplace_back(f.csdms_name);
  return names;
}

std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string number(double v) {
  return format_value(Value(v));
}

// The field a variable name stands for.
const FieldInfo& variable(std::string_view name) {
  for (const auto& f : output_fields())
    if (is_variable(f) && (f.csdms_name == name || is_other_name(f, name, true)))
      return f;
  throw std::invalid_argument("dunes BMI: no variable named '" + std::string(name) +
                              "'; the variables are " + listed(names_of(is_variable)));
}

const FieldInfo& input(std::string_view name) {
  const FieldInfo& f = variable(name);
  if (!is_input(f))
    throw std::invalid_argument("dunes BMI: " + std::string(name) +
                                " is an output and cannot be set; the inputs are " +
                                listed(names_of(is_input)));
  return f;
}

// The scene parameter a scalar input stands for: its type and allowed values.
const ParamSpec& parameter_of(const FieldInfo& f) {
  const std::size_t dot = f.parameter.find('.');
  const ParamSpec* spec =
      dot == std::string_view::npos
          ? nullptr
          : find_parameter(f.parameter.substr(0, dot), f.parameter.substr(dot + 1));
  if (spec == nullptr)
    throw std::logic_error("field table: " + std::string(f.csdms_name) +
                           " names no scene parameter ('" + std::string(f.parameter) + "')");
  return *spec;
}

bool is_integer(const FieldInfo& f) {
  return !f.parameter.empty() && parameter_of(f).kind == Kind::integer;
}

int grid_of(const FieldInfo& f) {
  switch (f.location) {
  case FieldLocation::cell:
    return cells_grid;
  case FieldLocation::face:
    return faces_grid;
  case FieldLocation::series:
    return scalar_grid;
  }
  return scalar_grid;
}

std::size_t checked_index(const FieldInfo& f, int index, std::size_t size) {
  if (index < 0 || static_cast<std::size_t>(index) >= size)
    throw std::out_of_range("dunes BMI: index " + std::to_string(index) + " of " +
                            std::string(f.csdms_name) + " is outside [0, " + std::to_string(size) +
                            ")");
  return static_cast<std::size_t>(index);
}

// Element k of an untyped BMI buffer of the variable's type, as a double, and back.
double element(const FieldInfo& f, const void* buffer, std::size_t k) {
  return is_integer(f) ? static_cast<const int*>(buffer)[k] : static_cast<const double*>(buffer)[k];
}
void put_element(const FieldInfo& f, void* buffer, std::size_t k, double v) {
  if (is_integer(f))
    static_cast<int*>(buffer)[k] = static_cast<int>(v);
  else
    static_cast<double*>(buffer)[k] = v;
}

[[noreturn]] void not_for_these_grids(const char* function) {
  throw std::logic_error(std::string("dunes BMI: ") + function +
                         " is not used by the grids of this model (uniform_rectilinear and "
                         "scalar); use GetGridShape, GetGridSpacing and GetGridOrigin");
}

} // namespace

struct BmiDunes::Running {
  Scene scene;
  // With a schedule: the run `dunes run` wires, stepped by pausing its simulation.
  std::unique_ptr<SceneRun> scheduled;
  // Without one: a model and a simulation of their own, whose flow the driver sets, and the
  // diagnostics, not attached, to measure the bed on demand.
  struct Own {
    std::unique_ptr<SlicedModel> model;
    std::unique_ptr<Simulation> sim;
    std::unique_ptr<DiagnosticsSampler> dune;
  } driver;
  SlicedModel& model;
  Simulation& sim;
  DiagnosticsSampler& dune;
  bool finished = false;     // the schedule has ended
  bool ended = false;        // EndRun: its output is complete
  std::vector<double> left;  // the bed as the last update or set left it
  double next_step = 0.0;    // s, the length of the next Update
  std::vector<double> slope; // degree, of the current bed
  std::function<bool()> interrupted;
  double interrupt_every = 0.1; // s of wall-clock time

  Running(const Scene& s, const BmiOutput& output)
      : scene(s), scheduled(scheduled_run(s, output)), driver(scheduled ? Own{} : own_of(s)),
        model(scheduled ? scheduled->simulation().model() : *driver.model),
        sim(scheduled ? scheduled->simulation() : *driver.sim),
        dune(scheduled ? scheduled->diagnostics() : *driver.dune), slope(model.cells()) {
    refresh();
  }

  static std::unique_ptr<SceneRun> scheduled_run(const Scene& s, const BmiOutput& output) {
    if (s.params.schedule.empty()) {
      if (!output.path.empty())
        throw SceneError(s.source + ": writing a run to " + output.path +
                         " needs the scene's [[flow.phase]] schedule; without one the driver "
                         "sets the flow and the model has no phases to record");
      return nullptr;
    }
    RunOptions options;
    options.output_path = output.path;
    options.output_name = "output";
    options.overwrite = output.overwrite;
    options.command_line = "dunes BMI: " + s.source;
    options.progress = false;
    options.write_output = !output.path.empty();
    options.checkpoints = false;
    return std::make_unique<SceneRun>(s, options);
  }
  static Own own_of(const Scene& s) {
    if (s.params.model.flow.spin_up_time > 0.0) // its relaxation runs from phase to phase
      throw SceneError(s.source +
                       ": [flow] spin_up_time = " + number(s.params.model.flow.spin_up_time) +
                       " s: a flow history follows the scene's [[flow.phase]] schedule; without "
                       "one the driver sets u* at every update (remove the key, or add a "
                       "schedule)");
    InitialBed b = initial_bed(s);
    Own o;
    o.model = std::make_unique<SlicedModel>(s.params.model, b.floor);
    const SimulationSettings settings = simulation_settings(s.params, b);
    o.sim = std::make_unique<Simulation>(*o.model, State{.h = std::move(b.h)}, settings);
    o.dune = std::make_unique<DiagnosticsSampler>(s.params, *o.model);
    return o;
  }

  // Refuses to step a bed that a write through GetValuePtr left non-finite or below the floor
  // (in the cells written: the model's own bed may lie below it by round-off).
  void check_bed() const {
    const std::vector<double>& h = sim.state().h;
    for (std::size_t i = 0; i < h.size(); ++i)
      if (h[i] != left[i] && !(std::isfinite(h[i]) && h[i] >= model.floor()[i]))
        throw std::invalid_argument(
            "dunes BMI: the bed (" + std::string(field_info("h").csdms_name) + ") holds " +
            number(h[i]) + " m at cell " + std::to_string(i) +
            ", written through its pointer: it must be finite and not below the non-erodible "
            "floor (" +
            number(model.floor()[i]) + " m there); nothing was stepped");
  }

  // Before each step: whether the interrupt check says stop (called every interrupt_every s).
  std::function<bool(const Simulation&)> interrupt_poll(bool& stopped) {
    if (!interrupted)
      return {};
    return [this, &stopped, last = std::chrono::steady_clock::now()](const Simulation&) mutable {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last).count() < interrupt_every)
        return false;
      last = now;
      stopped = interrupted();
      return stopped;
    };
  }

  void refuse_flow_under_schedule(const FieldInfo& f) const {
    if (scheduled && f.location == FieldLocation::series)
      throw std::invalid_argument("dunes BMI: " + std::string(f.csdms_name) +
                                  " is set by the [[flow.phase]] schedule of " + scene.source +
                                  "; remove the schedule to set the flow from the driver");
  }

  void refuse_after_the_end() const {
    if (finished)
      throw std::logic_error("dunes BMI: the schedule of " + scene.source +
                             " ended at t = " + number(sim.state().time) +
                             " s (at its last phase's end, or where the guard stopped it); "
                             "there is nothing more to step");
  }

  // The schedule until the simulation pauses or ends; a run the guard stopped has ended too.
  void run_scheduled() {
    try {
      scheduled->run();
    } catch (...) {
      finished = true;
      throw;
    }
    finished = !sim.paused();
  }

  std::vector<double>& bed() { return sim.state().h; }

  // The fields, and the next step, of the current bed and flow: the simulation's stepper finds
  // the step from the bed's fluxes, which leaves the model's fields at them.
  void refresh() {
    next_step = sim.next_step();
    left = bed();
    const Grid1D& grid = model.grid();
    for (std::size_t j = 0; j < model.slices(); ++j)
      slope_angles(std::span(bed()).subspan(j * grid.nx, grid.nx), grid.dx, grid.periodic(),
                   std::span(slope).subspan(j * grid.nx, grid.nx));
  }

  std::size_t grid_size(int grid) const {
    const std::size_t nx = model.grid().nx, ny = model.slices();
    switch (grid) {
    case cells_grid:
      return ny * nx;
    case faces_grid:
      return ny * (nx + 1);
    case scalar_grid:
      return 1;
    }
    throw std::invalid_argument("dunes BMI: no grid " + std::to_string(grid) +
                                "; the grids are 0 (cells), 1 (x-faces) and 2 (scalar)");
  }
  std::size_t size_of(const FieldInfo& f) const { return grid_size(grid_of(f)); }

  void require_rectilinear(int grid, const char* function) const {
    grid_size(grid); // refuses an unknown grid
    if (grid == scalar_grid)
      throw std::logic_error(std::string("dunes BMI: ") + function + ": grid " +
                             std::to_string(grid) +
                             " is the scalar grid, which has no shape, spacing or origin");
  }

  // The model's own storage of an array variable. The output fields are recomputed from the bed
  // (refresh), so handing them out mutable, as the BMI's untyped pointers are, changes nothing.
  std::span<double> array(const FieldInfo& f) {
    const FluxFields& fields = model.fields();
    auto own = [](const std::vector<double>& v) {
      return std::span<double>(const_cast<double*>(v.data()), v.size());
    };
    if (f.name == "h")
      return bed();
    if (f.name == "h_flow")
      return own(fields.surface);
    if (f.name == "tau")
      return own(fields.tau);
    if (f.name == "q")
      return own(fields.q);
    if (f.name == "slope_angle")
      return slope;
    throw std::logic_error("dunes BMI: no storage for " + std::string(f.csdms_name));
  }

  double scalar(const FieldInfo& f) const {
    const ParamSpec& spec = parameter_of(f);
    if (spec.name() == "flow.u_star")
      return model.flow().u_star;
    if (spec.name() == "flow.direction")
      return model.flow().direction;
    throw std::logic_error("dunes BMI: no value for " + std::string(f.csdms_name));
  }

  double value(const FieldInfo& f, std::size_t i) {
    return f.location == FieldLocation::series ? scalar(f) : array(f)[i];
  }

  // Refuses a value an input cannot take, before anything changes.
  void check(const FieldInfo& f, std::size_t i, double v) const {
    if (f.location != FieldLocation::series) {
      const double floor = model.floor()[i];
      if (!std::isfinite(v) || v < floor)
        throw std::invalid_argument("dunes BMI: " + std::string(f.csdms_name) + "[" +
                                    std::to_string(i) + "] = " + number(v) +
                                    " m: the bed must be finite and not below the "
                                    "non-erodible floor (" +
                                    number(floor) + " m there)");
      return;
    }
    const ParamSpec& spec = parameter_of(f);
    if (!spec.range.contains(v) || (spec.kind == Kind::integer && v != std::floor(v)))
      throw std::invalid_argument("dunes BMI: " + std::string(f.csdms_name) + " = " + number(v) +
                                  " is not allowed: it must be " + spec.allowed() +
                                  " (scene parameter " + spec.name() + ")");
  }

  void set(const FieldInfo& f, std::size_t i, double v) {
    if (f.location != FieldLocation::series) {
      array(f)[i] = v;
      return;
    }
    Flow flow = model.flow();
    if (parameter_of(f).name() == "flow.u_star")
      flow.u_star = v;
    else
      flow.direction = static_cast<int>(v);
    model.set_flow(flow);
  }
};

BmiDunes::BmiDunes() = default;
BmiDunes::~BmiDunes() = default;
BmiDunes::BmiDunes(BmiDunes&&) noexcept = default;
BmiDunes& BmiDunes::operator=(BmiDunes&&) noexcept = default;

BmiDunes::Running& BmiDunes::running() {
  if (!run_)
    throw std::logic_error("dunes BMI: the model is not initialized: call Initialize(scene file) "
                           "first (again after Finalize)");
  return *run_;
}

void BmiDunes::Initialize(std::string config_file) {
  InitializeScene(load_scene(config_file));
}

void BmiDunes::InitializeScene(const Scene& scene, const BmiOutput& output) {
  // Before anything of the scene's size is built: FFTW's planner aborts, and HDF5 crashes, when
  // an allocation fails inside them (as for `dunes run`, app/memory_budget.hpp).
  require_memory(memory_budget(scene.params.model, worker_threads()));
  std::function<bool()> interrupted;
  double every = 0.1;
  if (run_) { // the interrupt check belongs to the driver, not to the scene
    interrupted = run_->interrupted;
    every = run_->interrupt_every;
  }
  run_.reset(); // an output the last scene wrote is closed before a new one may replace it
  run_ = std::make_unique<Running>(scene, output);
  run_->interrupted = std::move(interrupted);
  run_->interrupt_every = every;
}

void BmiDunes::Update() {
  Running& r = running();
  r.check_bed();
  if (r.scheduled) {
    r.refuse_after_the_end();
    const long steps = r.sim.state().steps;
    r.sim.pause_at(std::numeric_limits<double>::infinity(),
                   [steps](const Simulation& s) { return s.state().steps > steps; });
    r.run_scheduled();
  } else {
    r.sim.step();
  }
  r.refresh();
}

void BmiDunes::UpdateUntil(double time) {
  Running& r = running();
  const double now = r.sim.state().time;
  if (!std::isfinite(time) || time < now - 1e-12 * std::max(1.0, std::abs(now)))
    throw std::invalid_argument("dunes BMI: UpdateUntil(" + number(time) +
                                " s) is not a finite time at or after the current time " +
                                number(now) + " s");
  if (!(time > now))
    return;
  r.check_bed();
  bool interrupted = false;
  if (r.scheduled) {
    r.refuse_after_the_end();
    r.sim.pause_at(time, r.interrupt_poll(interrupted));
    r.run_scheduled();
  } else {
    // The steps Simulation::run takes through a phase of its own, with the interrupt check
    // between them (the driver's flow is the phase's).
    const auto poll = r.interrupt_poll(interrupted);
    while (r.sim.state().time + 1e-12 * std::max(1.0, std::abs(time)) < time &&
           !(poll && poll(r.sim)))
      r.sim.step(time);
  }
  if (!interrupted && !r.finished)
    r.sim.state().time = time; // exactly, whatever the round-off of now + (time - now)
  r.refresh();
  if (interrupted)
    throw BmiInterrupted("dunes BMI: UpdateUntil(" + number(time) + " s) was interrupted at t = " +
                         number(r.sim.state().time) + " s, after a whole step");
}

void BmiDunes::EndRun() {
  if (!run_ || !run_->scheduled || run_->ended)
    return;
  Running& r = *run_;
  r.ended = true;
  // Ended as `dunes run` ends at a stop: the current phase's final record and summary.
  if (!r.finished) {
    r.finished = true;
    r.sim.pause_at(std::numeric_limits<double>::infinity());
    r.sim.request_stop();
    r.scheduled->run();
  }
  r.scheduled->finish();
}

void BmiDunes::Finalize() {
  EndRun();
  run_.reset();
}

BmiDiagnostics BmiDunes::Diagnostics() {
  Running& r = running();
  BmiDiagnostics d;
  const Simulation& sim = r.sim;
  if (r.scheduled) {
    const auto& samples = r.dune.tracker().samples();
    d.phase = sim.phase() + 1;
    d.phases = sim.phase_count();
    d.phase_start = sim.phase_start();
    d.finished = r.finished;
    d.steady = r.dune.tracker().steady_now();
    if (!samples.empty()) { // the run's own last sample: asking adds none to its series
      const DuneSample& s = samples.back();
      d.time = s.time;
      d.found = s.shape.found;
      d.crest_height = s.shape.height;
      d.dune_length = s.shape.length;
      d.stoss_length = s.shape.stoss;
      d.crest_position = s.crest_position;
      d.t_c = s.t_c;
    }
    return d;
  }
  const DuneShape shape = r.dune.shape_now(sim);
  const TrackerSettings& t = r.dune.settings();
  d.time = sim.state().time;
  d.found = shape.found;
  d.crest_height = shape.height;
  d.dune_length = shape.length;
  d.stoss_length = shape.stoss;
  d.crest_position = shape.crest_x;
  d.t_c = time_scale_tc(shape.length, t.density_ratio, t.diameter, sim.model().flow().u_star,
                        t.u_threshold_tc);
  return d;
}

std::span<const double> BmiDunes::Floor() {
  return running().model.floor();
}

void BmiDunes::SetInterruptCheck(std::function<bool()> interrupted, double wall_seconds) {
  Running& r = running();
  r.interrupted = std::move(interrupted);
  r.interrupt_every = wall_seconds;
}

std::string BmiDunes::GetComponentName() {
  return "dunes";
}
int BmiDunes::GetInputItemCount() {
  return static_cast<int>(GetInputVarNames().size());
}
int BmiDunes::GetOutputItemCount() {
  return static_cast<int>(GetOutputVarNames().size());
}
std::vector<std::string> BmiDunes::GetInputVarNames() {
  return names_of(is_input);
}
std::vector<std::string> BmiDunes::GetOutputVarNames() {
  return names_of(is_variable);
}

int BmiDunes::GetVarGrid(std::string name) {
  return grid_of(variable(name));
}
std::string BmiDunes::GetVarType(std::string name) {
  return is_integer(variable(name)) ? "int" : "double";
}
std::string BmiDunes::GetVarUnits(std::string name) {
  return std::string(variable(name).units);
}
int BmiDunes::GetVarItemsize(std::string name) {
  return is_integer(variable(name)) ? static_cast<int>(sizeof(int))
                                    : static_cast<int>(sizeof(double));
}
int BmiDunes::GetVarNbytes(std::string name) {
  return GetVarItemsize(name) * static_cast<int>(running().size_of(variable(name)));
}
std::string BmiDunes::GetVarLocation(std::string name) {
  variable(name);
  return "node"; // each grid's nodes are where its values sit
}

double BmiDunes::GetCurrentTime() {
  return running().sim.state().time;
}
double BmiDunes::GetStartTime() {
  return 0.0;
}
double BmiDunes::GetEndTime() {
  Running& r = running();
  if (!r.scheduled)
    return r.scene.params.time.duration;
  if (r.finished)
    return r.sim.state().time;
  // The latest end the schedule allows: steady phases at their guards (none for duration_tc).
  double end = 0.0;
  for (const auto& ph : r.scene.params.schedule)
    switch (ph.end) {
    case PhaseEnd::duration:
      end += ph.duration;
      break;
    case PhaseEnd::end_time:
      end = ph.end_time;
      break;
    case PhaseEnd::steady:
      end += ph.max_duration;
      break;
    case PhaseEnd::duration_tc:
      return std::numeric_limits<double>::infinity();
    }
  return end;
}
std::string BmiDunes::GetTimeUnits() {
  return "s";
}
double BmiDunes::GetTimeStep() {
  return running().next_step;
}

void BmiDunes::GetValue(std::string name, void* dest) {
  const FieldInfo& f = variable(name);
  Running& r = running();
  for (std::size_t i = 0, n = r.size_of(f); i < n; ++i)
    put_element(f, dest, i, r.value(f, i));
}

void* BmiDunes::GetValuePtr(std::string name) {
  const FieldInfo& f = variable(name);
  if (f.location == FieldLocation::series)
    throw std::invalid_argument("dunes BMI: " + std::string(f.csdms_name) +
                                " is a scalar the model checks when it is set, so it has no "
                                "pointer: use GetValue and SetValue");
  return running().array(f).data();
}

void BmiDunes::GetValueAtIndices(std::string name, void* dest, int* inds, int count) {
  const FieldInfo& f = variable(name);
  Running& r = running();
  const std::size_t n = r.size_of(f);
  for (std::size_t k = 0; k < static_cast<std::size_t>(std::max(count, 0)); ++k)
    put_element(f, dest, k, r.value(f, checked_index(f, inds[k], n)));
}

void BmiDunes::SetValue(std::string name, void* src) {
  const FieldInfo& f = input(name);
  Running& r = running();
  r.refuse_flow_under_schedule(f);
  const std::size_t n = r.size_of(f);
  for (std::size_t i = 0; i < n; ++i)
    r.check(f, i, element(f, src, i));
  for (std::size_t i = 0; i < n; ++i)
    r.set(f, i, element(f, src, i));
  r.refresh();
}

void BmiDunes::SetValueAtIndices(std::string name, int* inds, int count, void* src) {
  const FieldInfo& f = input(name);
  Running& r = running();
  r.refuse_flow_under_schedule(f);
  const std::size_t n = r.size_of(f), m = static_cast<std::size_t>(std::max(count, 0));
  for (std::size_t k = 0; k < m; ++k)
    r.check(f, checked_index(f, inds[k], n), element(f, src, k));
  for (std::size_t k = 0; k < m; ++k)
    r.set(f, static_cast<std::size_t>(inds[k]), element(f, src, k));
  r.refresh();
}

int BmiDunes::GetGridRank(const int grid) {
  running().grid_size(grid); // refuses an unknown grid
  return grid == scalar_grid ? 0 : 2;
}
int BmiDunes::GetGridSize(const int grid) {
  return static_cast<int>(running().grid_size(grid));
}
std::string BmiDunes::GetGridType(const int grid) {
  running().grid_size(grid); // refuses an unknown grid
  return grid == scalar_grid ? "scalar" : "uniform_rectilinear";
}

void BmiDunes::GetGridShape(const int grid, int* shape) {
  Running& r = running();
  r.require_rectilinear(grid, "GetGridShape");
  shape[0] = static_cast<int>(r.model.slices());
  shape[1] = static_cast<int>(r.model.grid().nx + (grid == faces_grid ? 1 : 0));
}
void BmiDunes::GetGridSpacing(const int grid, double* spacing) {
  Running& r = running();
  r.require_rectilinear(grid, "GetGridSpacing");
  spacing[0] = r.model.slice_width();
  spacing[1] = r.model.grid().dx;
}
void BmiDunes::GetGridOrigin(const int grid, double* origin) {
  Running& r = running();
  r.require_rectilinear(grid, "GetGridOrigin");
  origin[0] = 0.5 * r.model.slice_width();
  origin[1] = grid == faces_grid ? 0.0 : 0.5 * r.model.grid().dx;
}

void BmiDunes::GetGridX(const int, double*) {
  not_for_these_grids("GetGridX");
}
void BmiDunes::GetGridY(const int, double*) {
  not_for_these_grids("GetGridY");
}
void BmiDunes::GetGridZ(const int, double*) {
  not_for_these_grids("GetGridZ");
}
int BmiDunes::GetGridNodeCount(const int) {
  not_for_these_grids("GetGridNodeCount");
}
int BmiDunes::GetGridEdgeCount(const int) {
  not_for_these_grids("GetGridEdgeCount");
}
int BmiDunes::GetGridFaceCount(const int) {
  not_for_these_grids("GetGridFaceCount");
}
void BmiDunes::GetGridEdgeNodes(const int, int*) {
  not_for_these_grids("GetGridEdgeNodes");
}
void BmiDunes::GetGridFaceEdges(const int, int*) {
  not_for_these_grids("GetGridFaceEdges");
}
void BmiDunes::GetGridFaceNodes(const int, int*) {
  not_for_these_grids("GetGridFaceNodes");
}
void BmiDunes::GetGridNodesPerFace(const int, int*) {
  not_for_these_grids("GetGridNodesPerFace");
}

} // namespace dunes
