#pragma once
// The dune model behind the Basic Model Interface 2.0 (bmi_interface.hpp): a scene file becomes a
// model and a simulation (run.hpp), and a driver steps it, reads its fields and sets its bed and
// its flow between steps, e.g. to reverse the flow or vary it in time.
//
// Variables are the fields of the field table (fields.hpp) with a BMI role, named by their CSDMS
// Standard Names; units and meanings are the table's, the allowed values of an input that stands
// for a scene parameter are the parameter table's (io/param_table.hpp). An unknown name throws
// std::invalid_argument naming it and listing the valid ones.
//
// Grids: 0 is the cells, uniform_rectilinear of shape [ny, nx], nodes at the cell centres; 1 is
// the x-faces, shape [ny, nx + 1], nodes at the faces (on a ring face 0 and face nx are the same
// face and hold the same value); 2 is the scalar grid of the flow. A profile is one slice of unit
// width. Arrays are contiguous and row-major: slice j holds elements [j n, (j + 1) n).
//
// Time is in seconds from 0 to time.duration. GetTimeStep() is the simulation's stepper's next
// step (Stepper::next_step, simulation/stepper.hpp), which follows the state: the length the
// next Update() takes with SSP-RK3, a bound that an adaptive integrator's error control keeps
// below. The fields (shear stress, flux, flow surface) are those of the current bed and flow;
// they are recomputed after every Update, UpdateUntil and SetValue.
//
// GetValuePtr gives the model's own storage of the array variables: the bed, which a driver may
// change through it (keeping it finite and above the non-erodible floor: SetValue checks this,
// a write through the pointer does not, and the fields follow only at the next update), and the
// output fields, which are recomputed and meant to be read. The scalar flow inputs have no
// pointer: the model checks them when they are set. A bed written through the pointer is checked
// at the next update, which refuses it (std::invalid_argument) before it steps.
//
// A scene with a [[flow.phase]] schedule follows it, through the run that `dunes run` wires
// (run.hpp, SceneRun): its phases, their flows and ends (steady phases included), with the
// diagnostics and, if asked, the output file of `dunes run`. The schedule sets the flow, so the
// flow inputs cannot be set; UpdateUntil(t) stops at the schedule's end if that comes first, and
// an update after the end is refused (std::logic_error). Update() takes one step, which the
// schedule's events (records, diagnostics samples, phase ends) may shorten.
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <stdexcept>

#include "dunes/app/bmi_interface.hpp"
#include "dunes/io/scene.hpp"

namespace dunes {

// The dune diagnostics of the model's bed (diagnostics/tracker.hpp), in SI units. With a
// schedule they are those of the run's last diagnostics sample (`time`); without one, of the
// current bed, facing the last moving flow.
struct BmiDiagnostics {
  double time = 0.0;           // s, of the sample
  std::size_t phase = 0;       // the current phase, from 1 (0: no schedule)
  std::size_t phases = 0;      // the schedule's phases (0: none)
  double phase_start = 0.0;    // s
  bool steady = false;         // the current phase has reached its plateau (never without one)
  bool finished = false;       // the schedule has ended
  bool found = false;          // a dune stands above diagnostics.edge_diameters
  double crest_height = 0.0;   // Z (m)
  double dune_length = 0.0;    // L (m)
  double stoss_length = 0.0;   // L_stoss (m)
  double crest_position = 0.0; // m (unwrapped on a ring with a schedule)
  double t_c = 0.0;            // s, from the current length and flow (physics.md §8.1)
};

// Where a model with a schedule writes its run (the output of `dunes run`): empty, nowhere.
struct BmiOutput {
  std::string path;
  bool overwrite = false;
};

// UpdateUntil was ended by the interrupt check (SetInterruptCheck): the model is at its last
// whole step.
class BmiInterrupted : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

class BmiDunes final : public BmiInterface {
public:
  BmiDunes();
  ~BmiDunes() override;
  BmiDunes(BmiDunes&&) noexcept;
  BmiDunes& operator=(BmiDunes&&) noexcept;

  // A scene file (TOML). Without a [[flow.phase]] schedule its flow is the initial flow, which
  // the driver sets between updates; with one, the model follows the schedule.
  void Initialize(std::string config_file) override;
  // The same from a parsed scene (a text, overrides); a scene with a schedule may write its run
  // to `output` (a scene without one is refused then: SceneError).
  void InitializeScene(const Scene& scene, const BmiOutput& output = {});
  void Update() override;
  void UpdateUntil(double time) override;
  void Finalize() override;

  std::string GetComponentName() override;
  int GetInputItemCount() override;
  int GetOutputItemCount() override;
  std::vector<std::string> GetInputVarNames() override;
  std::vector<std::string> GetOutputVarNames() override;

  int GetVarGrid(std::string name) override;
  std::string GetVarType(std::string name) override;
  std::string GetVarUnits(std::string name) override;
  int GetVarItemsize(std::string name) override;
  int GetVarNbytes(std::string name) override;
  std::string GetVarLocation(std::string name) override;

  double GetCurrentTime() override;
  double GetStartTime() override;
  double GetEndTime() override;
  std::string GetTimeUnits() override;
  double GetTimeStep() override;

  void GetValue(std::string name, void* dest) override;
  void* GetValuePtr(std::string name) override;
  void GetValueAtIndices(std::string name, void* dest, int* inds, int count) override;
  void SetValue(std::string name, void* src) override;
  void SetValueAtIndices(std::string name, int* inds, int count, void* src) override;

  int GetGridRank(const int grid) override;
  int GetGridSize(const int grid) override;
  std::string GetGridType(const int grid) override;
  void GetGridShape(const int grid, int* shape) override;
  void GetGridSpacing(const int grid, double* spacing) override;
  void GetGridOrigin(const int grid, double* origin) override;

  // Not used by uniform rectilinear and scalar grids: they throw std::logic_error.
  void GetGridX(const int grid, double* x) override;
  void GetGridY(const int grid, double* y) override;
  void GetGridZ(const int grid, double* z) override;
  int GetGridNodeCount(const int grid) override;
  int GetGridEdgeCount(const int grid) override;
  int GetGridFaceCount(const int grid) override;
  void GetGridEdgeNodes(const int grid, int* edge_nodes) override;
  void GetGridFaceEdges(const int grid, int* face_edges) override;
  void GetGridFaceNodes(const int grid, int* face_nodes) override;
  void GetGridNodesPerFace(const int grid, int* nodes_per_face) override;

  // Beyond the BMI: the dune diagnostics, the non-erodible floor (m, on grid 0), and a check
  // that UpdateUntil calls between steps, at most every `wall_seconds` s of wall-clock time; when
  // it returns true, UpdateUntil ends at the last whole step and throws BmiInterrupted.
  BmiDiagnostics Diagnostics();
  std::span<const double> Floor();
  void SetInterruptCheck(std::function<bool()> interrupted, double wall_seconds);
  // With a schedule, ends its run as Finalize does (and as `dunes run` ends at a stop: the
  // current phase's final record and summary, the output closed) but keeps the model's storage
  // for the views of it; no more updates are taken. Finalize calls it.
  void EndRun();

private:
  struct Running; // the scene, model and simulation between Initialize and Finalize
  Running& running();
  std::unique_ptr<Running> run_;
};

} // namespace dunes
