#pragma once
// Scenes: TOML files in SI units, checked against the parameter table (io/param_table.hpp).
// Every error names the file, line, key and the allowed values.
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "dunes/base/params.hpp"

namespace dunes {

// A scene that cannot be used as written. The message is complete; the CLI exits with status 2.
class SceneError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct Scene {
  SceneParams params;
  std::string source;                     // file name, or "<string>"
  std::string text;                       // the scene as written
  std::vector<std::string> overrides;     // --set arguments, as given
  std::vector<std::string> explicit_keys; // "section.key" set by the file or an override

  // "section.key = value" for every parameter, effective values, in table order.
  std::vector<std::pair<std::string, std::string>> effective() const;
  // The same values, typed (a choice as its name), for a caller that has no use for their text.
  std::vector<std::pair<std::string, std::variant<bool, long, double, std::string>>>
  effective_values() const;
};

// Parses and checks a scene; `overrides` are "section.key=value" strings with the same checks.
Scene parse_scene(const std::string& text, const std::string& source,
                  const std::vector<std::string>& overrides = {});
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

} // namespace dunes
