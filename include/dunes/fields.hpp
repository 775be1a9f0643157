#pragma once
// The table of output fields: each declared once with its name, units and meaning. It drives the
// netCDF variables and their attributes (io/output.hpp).
#include <span>
#include <string_view>

namespace dunes {

enum class FieldLocation { cell, face, series };

struct FieldInfo {
  std::string_view name;
  std::string_view units;
  std::string_view long_name;
  FieldLocation location;
  std::string_view standard_name = ""; // CF standard name where one exists
};

// Every field a profile run writes, in output order.
std::span<const FieldInfo> output_fields();

// The entry for `name`; throws std::out_of_range naming it if there is none.
const FieldInfo& field_info(std::string_view name);

} // namespace dunes
