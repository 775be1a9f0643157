#include "dunes/observers/checkpointer.hpp"

#include "dunes/io/checkpoint.hpp"
#include "dunes/simulation/simulation.hpp"

namespace dunes {

Checkpointer::Checkpointer(Simulation& sim, std::string path, const Scene& scene,
                           std::string run_id)
    : sim_(sim), path_(std::move(path)), scene_(scene), run_id_(std::move(run_id)) {}

void Checkpointer::keep(std::string name, std::function<void(Archive&)> each) {
  parts_.emplace_back(std::move(name), std::move(each));
}

void Checkpointer::attach(double interval, double wall_seconds) {
  sim_.on_checkpoint(interval, wall_seconds, [this](Simulation&, CheckpointReason) { write(); });
}

// The loaded loop takes the state as its last good one: the state comes first.
void Checkpointer::archive(Archive& a) {
  a.part("state", sim_.state(), [](Archive& part, State& st) { for_each_field(st, part); });
  a.part("simulation", sim_, [](Archive& part, Simulation& s) { s.serialize(part); });
  for (auto& [name, each] : parts_)
    a.part(name, each, [](Archive& part, std::function<void(Archive&)>& f) { f(part); });
}

void Checkpointer::write() {
  Archive a = Archive::saving();
  archive(a);
  write_checkpoint(path_, a, scene_, run_id_);
}

void Checkpointer::restore(Archive& checkpoint) {
  archive(checkpoint);
}

} // namespace dunes
