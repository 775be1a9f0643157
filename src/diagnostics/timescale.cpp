#include "dunes/diagnostics/timescale.hpp"

#include <cmath>
#include <limits>

namespace dunes {

double time_scale_tc(double L_eq, double s, double d, double u_star, double u_th) {
  const double excess = u_star * u_star - u_th * u_th;
  if (!(excess > 0.0))
    return std::numeric_limits<double>::infinity();
  constexpr double g = 9.81;
  return L_eq * s * (s - 1.0) * g * d / std::pow(excess, 1.5);
}

} // namespace dunes
