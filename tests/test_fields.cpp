// The field table: every field's names (netCDF name, CSDMS name, alias) find it and no other.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "dunes/app/fields.hpp"

using namespace dunes;

namespace {
// Every name of a field: its netCDF name, CSDMS name, alias and other names.
std::vector<std::string_view> names_of(const FieldInfo& f) {
  std::vector<std::string_view> names{f.name, f.csdms_name, f.alias};
  for (std::string_view other : other_names_of(f))
    names.push_back(other);
  return names;
}
} // namespace

TEST(Fields, EveryNameFindsItsField) {
  for (const auto& f : output_fields())
    for (std::string_view name : names_of(f))
      if (!name.empty()) {
        ASSERT_NE(find_field(name), nullptr) << name;
        EXPECT_EQ(find_field(name)->name, f.name) << name;
      }
  EXPECT_EQ(find_field("bed_elevation")->csdms_name, "bed_surface__elevation");
  EXPECT_EQ(find_field("tau")->alias, "shear_stress");
}

TEST(Fields, OtherNamesFindTheirFieldAndOnlyCsdmsFormsCountForTheBmi) {
  // Landlab's name of the bed, and the earlier names of the shear speed (a magnitude: CSDMS's
  // velocity is a vector).
  EXPECT_EQ(find_field("topographic__elevation")->name, "h");
  EXPECT_EQ(find_field("bed_surface_flow__shear_velocity")->name, "u_star");
  EXPECT_EQ(find_field("shear_velocity")->name, "u_star");
  EXPECT_EQ(field_info("u_star").csdms_name, "bed_surface_flow__shear_speed");
  EXPECT_TRUE(is_other_name(field_info("u_star"), "bed_surface_flow__shear_velocity", true));
  EXPECT_FALSE(is_other_name(field_info("u_star"), "shear_velocity", true));
  EXPECT_FALSE(is_other_name(field_info("u_star"), "shear", false)); // whole names only
  EXPECT_FALSE(is_other_name(field_info("u_star"), "", false));
  EXPECT_EQ(other_names_of(field_info("u_star")),
            (std::vector<std::string_view>{"bed_surface_flow__shear_velocity", "shear_velocity"}));
}

TEST(Fields, NamesAreUnambiguous) {
  std::map<std::string_view, std::string_view> owner;
  for (const auto& f : output_fields())
    for (std::string_view name : names_of(f))
      if (!name.empty()) {
        EXPECT_EQ(owner.emplace(name, f.name).first->second, f.name) << name;
      }
}

TEST(Fields, UnknownAndEmptyNamesFindNothing) {
  EXPECT_EQ(find_field("bed_height"), nullptr);
  EXPECT_EQ(find_field(""), nullptr); // fields without a CSDMS name or alias are not matched
  EXPECT_THROW(field_info("bed_height"), std::out_of_range);
}

TEST(Fields, EveryBmiVariableHasACsdmsNameAndAnAlias) {
  for (const auto& f : output_fields())
    if (f.bmi != BmiRole::none) {
      EXPECT_FALSE(f.csdms_name.empty()) << f.name;
      EXPECT_FALSE(f.alias.empty()) << f.name;
    }
}

TEST(Fields, EnumeratorNames) {
  EXPECT_EQ(to_string(FieldLocation::cell), "cell");
  EXPECT_EQ(to_string(FieldLocation::face), "face");
  EXPECT_EQ(to_string(FieldLocation::series), "series");
  EXPECT_EQ(to_string(BmiRole::none), "none");
  EXPECT_EQ(to_string(BmiRole::output), "output");
  EXPECT_EQ(to_string(BmiRole::input_output), "input_output");
}
