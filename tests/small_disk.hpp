#pragma once
// A small tmpfs, mounted in a user and mount namespace of its own, for full-disk tests.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "scratch_files.hpp"

namespace dunes::test {

// Runs `commands` (sh) with a tmpfs of `size` (e.g. "400k") mounted at `dir`, and returns their
// output, which ends with "status=S" (S: the last command's); none where mounting is not
// permitted (the test then skips).
inline std::optional<std::string> on_small_disk(const std::filesystem::path& dir,
                                                const std::string& size,
                                                const std::string& commands) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path script =
      write_file(dir.string() + ".sh", "mount -t tmpfs -o size=" + size + " tmpfs " + dir.string() +
                                           " || exit 99\n" + commands + "\necho status=$?\n");
  FILE* pipe = popen(("unshare -rm sh " + script.string() + " 2>&1").c_str(), "r");
  std::string text;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe))
    text += buffer;
  if (pclose(pipe) != 0)
    return std::nullopt;
  return text;
}

} // namespace dunes::test
