#pragma once
// A run's checkpoints (io/checkpoint.hpp, docs/checkpoints.md): written on the [output]
// schedule, when a stop was requested and when the guard stopped the run (simulation.hpp's
// on_checkpoint), and read back for a restart. A checkpoint holds the state ("state"), the loop
// ("simulation") and the parts kept here, each saved and loaded by its owner's serialize.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "dunes/base/archive.hpp"

namespace dunes {

class Simulation;
struct Scene;

class Checkpointer {
public:
  // `run_id`: the identifier of the run's output (OutputWriter's RunInfo), in every checkpoint.
  Checkpointer(Simulation& sim, std::string path, const Scene& scene, std::string run_id = {});
  Checkpointer(const Checkpointer&) = delete; // the attached callback holds `this`
  Checkpointer& operator=(const Checkpointer&) = delete;

  // A part of every checkpoint, under the observer's checkpoint_part.
  template <class Observer> void keep(Observer& observer) {
    keep(Observer::checkpoint_part, [&observer](Archive& a) { observer.serialize(a); });
  }
  void keep(std::string name, std::function<void(Archive&)> each);

  // Registers with the simulation: a checkpoint every `interval` s of simulated time and every
  // `wall_seconds` of wall-clock time (0: never), and when the run stops early.
  void attach(double interval, double wall_seconds);
  void write();                      // a checkpoint now, at the path
  void restore(Archive& checkpoint); // loads every part, the state first

private:
  void archive(Archive& a);

  Simulation& sim_;
  std::string path_;
  const Scene& scene_;
  std::string run_id_;
  std::vector<std::pair<std::string, std::function<void(Archive&)>>> parts_;
};

} // namespace dunes
