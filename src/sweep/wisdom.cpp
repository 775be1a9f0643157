// FFTW wisdom shared by the processes of a sweep. FFTW_MEASURE picks an algorithm by timing it,
// so two processes may transform the same size differently and differ in the last bits; with one
// wisdom file every worker, shard and MPI rank makes the same plans.
#include <fftw3.h>

#include <filesystem>
#include <set>
#include <string>
#include <tuple>
#include <unistd.h>

#include "dunes/io/scene.hpp"
#include "dunes/model.hpp"
#include "dunes/run.hpp"
#include "dunes/sweep.hpp"

namespace dunes::sweep {

namespace fs = std::filesystem;

namespace {
fs::path wisdom_path(const Spec& spec) {
  return fs::path(spec.output_dir) / "fftw.wisdom";
}
} // namespace

void load_wisdom(const Spec& spec) {
  const fs::path path = wisdom_path(spec);
  if (fs::exists(path) && !fftw_import_wisdom_from_filename(path.c_str()))
    throw SceneError(path.string() + ": not an FFTW wisdom file; remove it to plan afresh");
}

void prepare_wisdom(const Spec& spec, const std::vector<Member>& members) {
  if (fs::exists(wisdom_path(spec))) {
    load_wisdom(spec);
    return;
  }
  // One model per distinct transform: the plans depend on the sizes and the shear fidelity.
  std::set<std::tuple<std::size_t, std::size_t, int, bool>> planned;
  for (const auto& member : members) {
    const Scene scene = load_scene(spec.scene_path, member.overrides);
    const auto& m = scene.params.model;
    if (!planned
             .emplace(m.grid.nx, m.slices.ny, static_cast<int>(m.grid.boundary),
                      m.slices.full_shear)
             .second)
      continue;
    try {
      const SlicedModel model(m, initial_bed(scene).floor);
    } catch (const std::exception&) {
      // e.g. an unreadable initial profile: the member's own run fails and is recorded.
    }
  }
  fs::create_directories(spec.output_dir);
  // Written aside and renamed, so that shards starting together never read half a file.
  const fs::path part = wisdom_path(spec).string() + "." + std::to_string(getpid());
  if (!fftw_export_wisdom_to_filename(part.c_str()))
    throw SceneError(part.string() + ": cannot write the FFTW wisdom");
  fs::rename(part, wisdom_path(spec));
}

} // namespace dunes::sweep
