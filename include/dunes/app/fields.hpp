#pragma once
// The table of output fields: each declared once with its name, units and meaning. It drives the
// netCDF variables and their attributes (io/output.hpp) and the variables of the BMI (bmi.hpp).
#include <span>
#include <string_view>
#include <vector>

namespace dunes {

enum class FieldLocation { cell, face, series };

// How the BMI exchanges a field: not at all, read only, or read and set by a driver.
enum class BmiRole { none, output, input_output };

struct FieldInfo {
  std::string_view name;
  std::string_view units;
  std::string_view long_name;
  FieldLocation location;
  std::string_view standard_name = ""; // CF standard name where one exists
  std::string_view csdms_name = "";    // CSDMS Standard Name: the field's BMI variable name
  BmiRole bmi = BmiRole::none;
  std::string_view parameter = ""; // scene parameter "section.key" a BMI input stands for
  std::string_view alias = "";     // a descriptive short name for scripts (e.g. the Python layer)
  // More names the field answers to, separated by spaces, listed nowhere: another framework's
  // (Landlab's topographic__elevation) and earlier ones. Those of the CSDMS form
  // (object__quantity, with "__") the BMI takes too.
  std::string_view other_names = "";
};

// The names of the enumerators: "cell", "face", "series"; "none", "output", "input_output".
std::string_view to_string(FieldLocation location);
std::string_view to_string(BmiRole role);

// Every field a profile run writes, in output order.
std::span<const FieldInfo> output_fields();

// The entry for `name`; throws std::out_of_range naming it if there is none.
const FieldInfo& field_info(std::string_view name);

// The field's other_names, one by one.
std::vector<std::string_view> other_names_of(const FieldInfo& f);
// Whether `name` is one of the field's other_names (`csdms_only`: one of the CSDMS form).
bool is_other_name(const FieldInfo& f, std::string_view name, bool csdms_only = false);

// The entry that `name` names by its netCDF name, CSDMS name, alias or one of its other names;
// null if none does.
const FieldInfo* find_field(std::string_view name);

} // namespace dunes
