#pragma once
// Wiring of one run: scene -> initial bed -> model -> simulation with its observers (observers/:
// diagnostics, output records, phase book, checkpoints) and progress. The CLI, tests and
// benchmarks use these; the physics knows nothing of them.
#include <csignal>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dunes/diagnostics/tracker.hpp"
#include "dunes/io/scene.hpp"
#include "dunes/model/initial.hpp"
#include "dunes/model/model.hpp"
#include "dunes/simulation/simulation.hpp"

namespace dunes {

class DiagnosticsSampler;

struct RunOptions {
  std::string output_path;  // empty: the scene's output.file
  bool overwrite = false;   // replace an existing output file
  std::string command_line; // recorded in the output
  bool progress = true;     // progress lines on stderr
  // Set (e.g. by a signal handler) to end the run cleanly: the current phase ends where it is,
  // with a checkpoint and a final record. May be null.
  const volatile std::sig_atomic_t* stop = nullptr;
  // Ends the run as `stop` does after the first step that reaches this time (s).
  double stop_at = std::numeric_limits<double>::infinity();
  // A checkpoint to continue from (io/checkpoint.hpp); empty: start from the scene's bed.
  std::string restart = {};
  // Called after every step, before the run's own checks (tests break the state with it).
  std::function<void(Simulation&)> after_step = {};
  std::string progress_label = {}; // put before each progress line (may be empty)
  // false: no output file, records or phase book (a coupler's model without one, bmi.hpp)
  bool write_output = true;
  // false: no checkpoints, not even at a stop (a coupler's model, which has no --restart)
  bool checkpoints = true;
  std::string output_name = "-o"; // what messages call output_path (the caller's word for it)
};

struct RunSummary {
  double end_time = 0.0; // s
  long steps = 0;
  double wall_seconds = 0.0;
  double initial_volume = 0.0; // m^2 per unit width for a profile, m^3 for a sliced bed
  double final_volume = 0.0;
  double sand_in = 0.0, sand_out = 0.0;
  double mass_error = 0.0; // |V - V0 - in + out| / V0
  std::string output_path;
  std::size_t records = 0;
  std::vector<PhaseSummary> phases;
  std::vector<double> horn_development_times; // s per phase from the horn length (NaN: none)
  std::size_t cells = 0;
  std::size_t slices = 1;
  bool interrupted = false; // ended by RunOptions::stop before the schedule's end
};

// The initial bed of a scene, read from initial.file where the scene says so.
InitialBed initial_bed(const Scene& scene);

// The step control and guards of a scene's [time] section, and the frame (grid.follow_dune)
// that keeps the initial bed's sand centroid.
SimulationSettings simulation_settings(const SceneParams& p, const InitialBed& bed);
// The largest bed change of one step (m): time.max_dh_repose_fraction of one cell's rise at the
// dynamic angle, min(dx, dy) tan(theta_dyn) (physics.md §10.4).
double bed_change_bound(const SceneParams& p);

// One run of a scene wired as `dunes run` wires it: the model, the simulation with the scene's
// schedule, the diagnostics and (options.write_output) the output's records and phase book, the
// checkpoints (options.checkpoints) and the progress lines (options.progress). run_scene runs
// it to its end; a coupler (bmi.hpp) steps its simulation with Simulation::pause_at.
class SceneRun {
public:
  SceneRun(const Scene& scene, const RunOptions& options);
  ~SceneRun();
  SceneRun(const SceneRun&) = delete; // the attached callbacks hold its parts
  SceneRun& operator=(const SceneRun&) = delete;

  Simulation& simulation();
  DiagnosticsSampler& diagnostics();
  // Simulation::run(); the output is closed whole if it throws.
  void run();
  // Closes the output (once) and sums the run up; the phases are those the output's phase book
  // kept (none without an output).
  RunSummary finish();

private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
};

RunSummary run_scene(const Scene& scene, const RunOptions& options);

// The reversal of a schedule: the first phase after the first whose flow is against the first
// one's, steady or not (none after a stopped first phase). Every summary of a run (the printed
// one, compare, sweeps) takes its reversal from here.
std::optional<std::size_t> reversal_phase(const std::vector<PhaseSummary>& phases);

// Development (the first phase) and reversal (reversal_phase), as T/t_c of each, T_rev/T_dev,
// and the same from the horn length; NaN where a phase is absent or never became steady.
struct CycleTimes {
  double dev = std::numeric_limits<double>::quiet_NaN();
  double rev = std::numeric_limits<double>::quiet_NaN();
  double rev_over_dev = std::numeric_limits<double>::quiet_NaN(); // T_rev / T_dev (s / s)
  double dev_horns = std::numeric_limits<double>::quiet_NaN();
  double rev_horns = std::numeric_limits<double>::quiet_NaN();
  double rev_over_dev_horns = std::numeric_limits<double>::quiet_NaN(); // (s / s)
  // s: the intervals between the diagnostics samples T_dev and T_rev were interpolated between
  double dev_resolution = std::numeric_limits<double>::quiet_NaN();
  double rev_resolution = std::numeric_limits<double>::quiet_NaN();
};
CycleTimes cycle_times(const RunSummary& s);

// What `dunes check` prints: the effective parameters and the derived scales.
std::string describe_scene(const Scene& scene);
// What `dunes check --toml` prints: the effective scene as a scene file that reads back to the
// same parameters (initial.file absolute; keys derived from others, or not used, as comments).
std::string scene_toml(const Scene& scene);
// What `dunes check` warns of: a grid with fewer than 2 cells per saturation length, a moving
// flow (or phase) below the transport threshold.
std::vector<std::string> scene_warnings(const Scene& scene);

} // namespace dunes
