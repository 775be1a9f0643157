// libFuzzer target: any bytes as an initial-profile file for a 16-cell grid. A profile is read
// with finite heights, or refused with a SceneError; anything else is a finding. Seed it with a
// dunes output of nx = 16 over 1.6 m.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "dunes/io/profile_reader.hpp"
#include "dunes/io/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/dunes_libfuzzer_" + std::to_string(getpid()) + ".nc";
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  const dunes::Grid1D grid(16, 1.6, dunes::Boundary::periodic);
  try {
    const dunes::ReadProfile p = dunes::read_profile(path, -1, grid);
    for (double h : p.h)
      if (!std::isfinite(h))
        std::abort();
  } catch (const dunes::SceneError&) {
  }
  return 0;
}
