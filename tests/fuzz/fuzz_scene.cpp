// libFuzzer target: any bytes as a scene. A scene is accepted with every parameter in its range,
// or refused with a SceneError; anything else (another exception, a crash) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "dunes/io/param_table.hpp"
#include "dunes/io/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const dunes::Scene scene = dunes::parse_scene(text, "fuzz.toml");
    for (const auto& spec : dunes::parameter_table()) {
      if (dunes::is_phase_key(spec) || spec.kind != dunes::Kind::real)
        continue;
      if (!spec.range.contains(std::get<double>(spec.get(scene.params))))
        std::abort(); // accepted a value outside its range
    }
  } catch (const dunes::SceneError& e) {
    if (std::string(e.what()).empty())
      std::abort();
  }
  return 0; // any other exception escapes: libFuzzer reports it
}
