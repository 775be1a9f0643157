#pragma once
// The one table of scene parameters: name, section, type, units, defaults (for water and for
// air, as params.hpp has them), allowed range, meaning and physics.md section. It drives the
// scene checks, `dunes check`, the output metadata and the documentation.
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dunes/base/params.hpp"

namespace dunes {

using Value = std::variant<bool, long, double, std::string>;

enum class Kind { boolean, integer, real, text, choice };

struct Range {
  double min = -1e300, max = 1e300;
  bool min_open = false, max_open = false;
  bool or_zero = false; // 0 (the key's "none" or "derived") is allowed besides the range
  bool contains(double v) const;
  std::string describe() const; // e.g. "(0, 0.1]" (without the 0 of or_zero)
};

struct ParamSpec {
  std::string_view section;
  std::string_view key;
  Kind kind;
  std::string_view units{};
  Value water_default{}; // the defaults, as params.hpp has them
  Value air_default{};
  Range range{};                           // integer and real
  std::vector<std::string_view> choices{}; // choice: the names of its values
  std::string_view meaning;
  std::string_view reference{}; // physics.md section
  std::function<void(SceneParams&, const Value&)> set;
  std::function<Value(const SceneParams&)> get;

  std::string name() const;    // "section.key"
  std::string allowed() const; // human description of the allowed values
};

std::span<const ParamSpec> parameter_table();
const ParamSpec* find_parameter(std::string_view section, std::string_view key);
// By full name: "section.key", or "flow.phase[K].key" for a key of the schedule's phase K (K
// digits; whether the scene has that phase is the scene's check).
const ParamSpec* find_named_parameter(std::string_view name);
// The parts of a phase key's full name "flow.phase[K].key" (K from 1, at most six digits), or
// nothing if `name` is not of that form.
struct PhaseKeyName {
  std::size_t phase;
  std::string_view key;
};
std::optional<PhaseKeyName> phase_key_name(std::string_view name);
bool is_section(std::string_view section);

// What replaced a key of an earlier version ("was replaced by ..."), or nothing for a key that
// never was one.
std::optional<std::string> replaced_key(std::string_view section, std::string_view key);

// The closest known name to a misspelt one (edit distance), or nothing if none is close.
std::optional<std::string> suggest_key(std::string_view section, std::string_view key);
std::optional<std::string> suggest_section(std::string_view section);

// A value as the scene file would write it (strings quoted, reals round-tripping).
std::string format_value(const Value& v);

// Keys of a [[flow.phase]] table act on the last phase of SceneParams::schedule.
bool is_phase_key(const ParamSpec& spec);
// The value of a phase key for the schedule's phase k (from 0).
Value phase_value(const ParamSpec& spec, const SceneParams& p, std::size_t k);

// A parameter's name in the output, CF-safe (letters, digits, underscores): "param_grid_nx" for
// grid.nx, "param_flow_phase_u_star" for the phases' u_star (a variable along flow_phase).
std::string output_name(const ParamSpec& spec);

} // namespace dunes
