#pragma once
// The names a scene gives the values of its choice keys: one table of name–value pairs per enum,
// and per key that chooses one of the two values of a bool. Reading a scene, writing its values
// (`dunes check`, the output's attributes), the documentation and the errors' allowed values all
// take the names from here, so an enumerator's place in its enum means nothing to a scene.
#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "dunes/base/params.hpp"

namespace dunes {

template <class E> struct Named {
  std::string_view name;
  E value;
};

inline constexpr auto accuracy_names =
    std::to_array<Named<Accuracy>>({{"custom", Accuracy::custom},
                                    {"fast", Accuracy::fast},
                                    {"balanced", Accuracy::balanced},
                                    {"accurate", Accuracy::accurate}});
inline constexpr auto boundary_names =
    std::to_array<Named<Boundary>>({{"periodic", Boundary::periodic}, {"open", Boundary::open}});
// slices.boundary: SliceParams::periodic.
inline constexpr auto slice_boundary_names =
    std::to_array<Named<bool>>({{"walls", false}, {"periodic", true}});
inline constexpr auto coupling_names =
    std::to_array<Named<Coupling>>({{"none", Coupling::none},
                                    {"linear", Coupling::linear},
                                    {"flux_proportional", Coupling::flux_proportional}});
// slices.shear: SliceParams::full_shear.
inline constexpr auto slice_shear_names =
    std::to_array<Named<bool>>({{"slices", false}, {"full", true}});
inline constexpr auto fluid_names =
    std::to_array<Named<Fluid>>({{"water", Fluid::water}, {"air", Fluid::air}});
inline constexpr auto full_shear_kernel_names = std::to_array<Named<FullShearKernel>>(
    {{"geometrical", FullShearKernel::geometrical}, {"weng", FullShearKernel::weng}});
inline constexpr auto transport_law_names = std::to_array<Named<TransportLaw>>(
    {{"mpm", TransportLaw::mpm}, {"aeolian", TransportLaw::aeolian}});
inline constexpr auto saturation_scheme_names = std::to_array<Named<SaturationScheme>>(
    {{"exponential", SaturationScheme::exponential},
     {"implicit_upwind", SaturationScheme::implicit_upwind}});
inline constexpr auto integrator_names =
    std::to_array<Named<Integrator>>({{"ssp_rk3", Integrator::ssp_rk3},
                                      {"heun_euler", Integrator::heun_euler},
                                      {"bogacki_shampine", Integrator::bogacki_shampine},
                                      {"dormand_prince", Integrator::dormand_prince},
                                      {"ros2", Integrator::ros2}});
inline constexpr auto initial_shape_names =
    std::to_array<Named<InitialShape>>({{"flat", InitialShape::flat},
                                        {"heap", InitialShape::heap},
                                        {"gaussian", InitialShape::gaussian},
                                        {"sinusoid", InitialShape::sinusoid},
                                        {"file", InitialShape::file},
                                        {"cone", InitialShape::cone},
                                        {"gaussian_hill", InitialShape::gaussian_hill}});

// The value called `name`, or nothing if none is.
template <class E, std::size_t N>
constexpr std::optional<E> value_named(const std::array<Named<E>, N>& names,
                                       std::string_view name) {
  for (const auto& n : names)
    if (n.name == name)
      return n.value;
  return std::nullopt;
}

// The name of `value`; every value has one (tests/test_choice_names.cpp).
template <class E, std::size_t N>
std::string_view name_of(const std::array<Named<E>, N>& names, E value) {
  for (const auto& n : names)
    if (n.value == value)
      return n.name;
  throw std::out_of_range("a choice without a name: " + std::to_string(static_cast<long>(value)));
}

} // namespace dunes
