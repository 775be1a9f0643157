#include "dunes/app/fields.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace dunes {

namespace {
constexpr std::array fields{
    FieldInfo{"h", "m", "bed elevation above the datum of the non-erodible floor",
              FieldLocation::cell, "", "bed_surface__elevation", BmiRole::input_output, "",
              "bed_elevation", "topographic__elevation"},
    FieldInfo{"h_flow", "m", "surface seen by the flow: bed or separation-bubble envelope",
              FieldLocation::cell, "", "flow_bottom_surface__elevation", BmiRole::output, "",
              "flow_surface_elevation"},
    FieldInfo{"tau", "Pa", "bed shear stress", FieldLocation::cell, "",
              "bed_surface_flow__shear_stress", BmiRole::output, "", "shear_stress"},
    FieldInfo{"q", "m2 s-1",
              "sand flux per unit width, bulk volume, positive along +x (of the recorded state, "
              "before a step's floor limit)",
              FieldLocation::face, "", "bed_sand__bulk_volume_flux_per_unit_width", BmiRole::output,
              "", "sand_flux"},
    FieldInfo{"flow_direction", "1", "flow direction sign s_f (+1 along +x, -1, 0 stopped)",
              FieldLocation::series, "", "bed_surface_flow__x_direction_sign",
              BmiRole::input_output, "flow.direction", "direction"},
    // A speed: the magnitude, whose sign is flow_direction (CSDMS: a velocity is a vector).
    FieldInfo{"u_star", "m s-1", "undisturbed shear velocity", FieldLocation::series, "",
              "bed_surface_flow__shear_speed", BmiRole::input_output, "flow.u_star", "shear_speed",
              "bed_surface_flow__shear_velocity shear_velocity"},
    FieldInfo{"sand_volume", "m2", "sand volume above the floor per unit width (bulk)",
              FieldLocation::series},
    FieldInfo{"sand_in", "m2", "cumulative sand volume per unit width entered (bulk)",
              FieldLocation::series},
    FieldInfo{"sand_out", "m2", "cumulative sand volume per unit width left (bulk)",
              FieldLocation::series},
    FieldInfo{
        "frame_offset", "m",
        "lab position of the frame's origin (grid.follow_dune; x + frame_offset is in the lab)",
        FieldLocation::series},
    FieldInfo{"dt", "s", "last time step", FieldLocation::series},
    FieldInfo{"steps", "1", "time steps taken", FieldLocation::series},
    FieldInfo{"flux_evaluations", "1",
              "evaluations of the sand flux (right-hand sides) taken, rejected steps included",
              FieldLocation::series},
    FieldInfo{"slope_angle", "degree", "bed slope angle, positive rising along +x",
              FieldLocation::cell, "", "bed_surface__slope_angle", BmiRole::output, "",
              "bed_slope_angle"},
    FieldInfo{"phase", "1", "index of the flow phase the record belongs to (from 1)",
              FieldLocation::series},
    FieldInfo{"t_c", "s",
              "time scale t_c of the phase (physics.md §8.1), from its developed length",
              FieldLocation::series},
    FieldInfo{"t_over_tc", "1", "time since the phase began over the phase's t_c",
              FieldLocation::series},
    FieldInfo{"crest_height", "m", "crest height Z above the base level", FieldLocation::series},
    FieldInfo{"dune_length", "m", "dune length L between the toes", FieldLocation::series},
    FieldInfo{"stoss_length", "m", "stoss length L_stoss, upstream toe to crest",
              FieldLocation::series},
    FieldInfo{"Z_over_L", "1", "aspect ratio Z/L", FieldLocation::series},
    FieldInfo{"Lstoss_over_L", "1", "stoss fraction L_stoss/L", FieldLocation::series},
    FieldInfo{"crest_position", "m", "crest position X, unwrapped on a ring",
              FieldLocation::series},
    FieldInfo{"displacement", "m", "crest displacement along +x since the phase began",
              FieldLocation::series},
    FieldInfo{"migration_speed", "m s-1", "crest speed along +x over the steady window",
              FieldLocation::series},
    FieldInfo{"turnover_time", "s", "dune length over migration speed", FieldLocation::series},
    FieldInfo{"horn_length", "m",
              "barchan horn length, mean of both horns from the crest along the flow (sliced)",
              FieldLocation::series},
    FieldInfo{"horn_length_over_Ldrag", "1", "horn length over the drag length s d (sliced)",
              FieldLocation::series},
    FieldInfo{"dune_width", "m", "width of the dune's footprint across the flow (sliced)",
              FieldLocation::series},
    FieldInfo{"static_fraction_never_eroded", "1",
              "fraction of the phase's initial sand below the lowest surface reached since",
              FieldLocation::series},
    FieldInfo{"static_fraction_overlap", "1",
              "overlap of the phase's initial and current profiles superposed at the crest, over "
              "the initial area",
              FieldLocation::series},
};
} // namespace

std::string_view to_string(FieldLocation location) {
  switch (location) {
  case FieldLocation::cell:
    return "cell";
  case FieldLocation::face:
    return "face";
  case FieldLocation::series:
    return "series";
  }
  return "";
}

std::string_view to_string(BmiRole role) {
  switch (role) {
  case BmiRole::none:
    return "none";
  case BmiRole::output:
    return "output";
  case BmiRole::input_output:
    return "input_output";
  }
  return "";
}

std::span<const FieldInfo> output_fields() {
  return fields;
}

const FieldInfo& field_info(std::string_view name) {
  for (const auto& f : fields)
    if (f.name == name)
      return f;
  throw std::out_of_range("no output field named '" + std::string(name) + "'");
}

std::vector<std::string_view> other_names_of(const FieldInfo& f) {
  std::vector<std::string_view> names;
  for (std::string_view rest = f.other_names; !rest.empty();) {
    const std::size_t space = rest.find(' ');
    names.push_back(rest.substr(0, space));
    rest = space == std::string_view::npos ? std::string_view() : rest.substr(space + 1);
  }
  return names;
}

bool is_other_name(const FieldInfo& f, std::string_view name, bool csdms_only) {
  if (name.empty() || (csdms_only && name.find("__") == std::string_view::npos))
    return false;
  const auto names = other_names_of(f);
  return std::find(names.begin(), names.end(), name) != names.end();
}

const FieldInfo* find_field(std::string_view name) {
  if (name.empty())
    return nullptr;
  for (const auto& f : fields)
    if (f.name == name || f.csdms_name == name || f.alias == name || is_other_name(f, name))
      return &f;
  return nullptr;
}

} // namespace dunes
