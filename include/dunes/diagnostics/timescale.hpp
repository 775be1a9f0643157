#pragma once
// The reference study's time scale, physics.md §8.1:
//   t_c = L_eq (rho_p/rho_f)(rho_p/rho_f - 1) g d / (u*^2 - u_th^2)^(3/2),
// with L_eq the length of the developed dune and u_th the threshold of the study (0.007 m/s in
// the flume), which is not the transport threshold of the model.

namespace dunes {

// t_c (s); infinite when u* <= u_th.
double time_scale_tc(double L_eq, double density_ratio, double diameter, double u_star,
                     double u_threshold);

} // namespace dunes
