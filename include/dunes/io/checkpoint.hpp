#pragma once
// Checkpoints (`[output] checkpoint_every`, `checkpoint_wall_every`, docs/checkpoints.md): one
// netCDF file holding every value a restart needs to continue bit for bit (an Archive, see
// base/archive.hpp) and the scene's parameters that decide the trajectory. It is written to a
// temporary file beside its place and renamed there, so the file at that place is always one
// whole checkpoint, even when the run is killed while writing.
#include <string>

#include "dunes/base/archive.hpp"
#include "dunes/io/scene.hpp"

namespace dunes {

// Where a run's checkpoint goes: output.checkpoint_file, or "<output file>.ckpt".
std::string checkpoint_path(const SceneParams& p, const std::string& output_path);

// Every parameter of the scene as "section.key = value" lines, but those that leave the
// trajectory as it is: the output file, the checkpoint file, the progress and checkpoint
// intervals and the step budget time.max_steps. Two scenes with the same fingerprint compute
// the same run (as far as both go).
std::string trajectory_fingerprint(const Scene& scene);

// A new identifier of a run (32 hexadecimal digits), for its output and its checkpoints.
std::string new_run_id();

void write_checkpoint(const std::string& path, const Archive& archive, const Scene& scene,
                      const std::string& run_id = {});

// The archive of the checkpoint at `path`, for a restart of `scene`: throws SceneError (naming
// the file and the first parameter that differs) when the checkpoint is of another scene, and
// nc::Error when the file cannot be read. `run_id`, if given, gets the identifier of the run.
Archive read_checkpoint(const std::string& path, const Scene& scene, std::string* run_id = nullptr);

} // namespace dunes
