#include "dunes/fields.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace dunes {

namespace {
constexpr std::array fields{
    FieldInfo{"h", "m", "bed elevation above the datum of the non-erodible floor",
              FieldLocation::cell},
    FieldInfo{"h_flow", "m", "surface seen by the flow: bed or separation-bubble envelope",
              FieldLocation::cell},
    FieldInfo{"tau", "Pa", "bed shear stress", FieldLocation::cell},
    FieldInfo{"q", "m2 s-1", "sand flux per unit width, bulk volume, positive along +x",
              FieldLocation::face},
    FieldInfo{"flow_direction", "1", "flow direction sign s_f (+1 along +x, -1, 0 stopped)",
              FieldLocation::series},
    FieldInfo{"u_star", "m s-1", "undisturbed shear velocity", FieldLocation::series},
    FieldInfo{"sand_volume", "m2", "sand volume above the floor per unit width (bulk)",
              FieldLocation::series},
    FieldInfo{"sand_in", "m2", "cumulative sand volume per unit width entered (bulk)",
              FieldLocation::series},
    FieldInfo{"sand_out", "m2", "cumulative sand volume per unit width left (bulk)",
              FieldLocation::series},
    FieldInfo{"dt", "s", "last time step", FieldLocation::series},
    FieldInfo{"steps", "1", "time steps taken", FieldLocation::series},
};
} // namespace

std::span<const FieldInfo> output_fields() {
  return fields;
}

const FieldInfo& field_info(std::string_view name) {
  for (const auto& f : fields)
    if (f.name == name)
      return f;
  throw std::out_of_range("no output field named '" + std::string(name) + "'");
}

} // namespace dunes
