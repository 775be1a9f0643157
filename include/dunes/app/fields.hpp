#pragma once
// The table of output fields: each declared once with its name, units and meaning. It drives the
// netCDF variables and their attributes (io/output.hpp) and the variables of the BMI (bmi.hpp).
#include <span>
#include <string_view>
#include <vector>

namespace dunes {

enum class FieldLocation { cell, face, series };

// How a field's values are stored: real numbers, small integers (an index, a sign), or counts
// that may pass 2^31 (64-bit integers).
enum class FieldType { real, integer, count };

// How the BMI exchanges a field: not at all, read only, or read and set by a driver.
enum class BmiRole { none, output, input_output };

struct FieldInfo {
  std::string_view name;
  std::string_view units;
  std::string_view long_name; // short: xarray and plotting tools label axes with it
  FieldLocation location;
  std::string_view comment = ""; // what the short name leaves out (CF attribute `comment`)
  FieldType type = FieldType::real;
  // flag_values and flag_meanings of a field whose values are named (CF), e.g. "-1 0 1" and
  // "against_x stopped along_x"; empty for others.
  std::string_view flag_values = "";
  std::string_view flag_meanings = "";
  bool sliced_only = false;            // a profile (one slice) has no value of it: not written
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

// A phase's summary, one value per flow phase: a variable along the output's dimension
// flow_phase, written when the phase ends (observers/phase_book.hpp); NaN until then.
struct PhaseFieldInfo {
  std::string_view name; // the variable's name, "phase_..."
  std::string_view units;
  std::string_view long_name;
  std::string_view comment = "";
  FieldType type = FieldType::real;
  bool sliced_only = false;
};

// Every phase summary a run writes, in output order.
std::span<const PhaseFieldInfo> phase_fields();

// The field's other_names, one by one.
std::vector<std::string_view> other_names_of(const FieldInfo& f);
// Whether `name` is one of the field's other_names (`csdms_only`: one of the CSDMS form).
bool is_other_name(const FieldInfo& f, std::string_view name, bool csdms_only = false);

// The entry that `name` names by its netCDF name, CSDMS name, alias or one of its other names;
// null if none does.
const FieldInfo* find_field(std::string_view name);

} // namespace dunes
