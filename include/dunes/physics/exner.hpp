#pragma once
// Mass conservation, physics.md §5.1 and §10.4: dh/dt = -(q[j+1] - q[j]) / dx with bulk face
// fluxes q (m^2/s), so that the sum of h dx changes only through the boundary faces.
#include <span>

namespace dunes {

// dh_i/dt from face fluxes q[0..n].
void exner_tendency(std::span<const double> q, double dx, std::span<double> dhdt);

// Limits the face fluxes of a flow in +x so that an explicit step of length dt cannot take any
// cell below its non-erodible floor: q[i+1] <= q[i] + cover_i dx / dt. Fluxes are only reduced,
// so the update stays conservative; on a ring the wrap face is revisited until it agrees.
// Returns the number of faces limited.
std::size_t limit_to_sand_cover(std::span<double> q, std::span<const double> cover, double dx,
                                double dt, bool periodic);

// Sand moves with the flow: the x-face fluxes of a flow in `direction` (+1 or -1) that point
// against it are set to zero (physics.md §10.8: the implicit solve of a Rosenbrock stage, whose
// kernel is not positive, can leave such fluxes at the foot of a steep change, and the limiter
// above watches only the downstream face of a cell). A stopped flow (0) leaves them as they are.
void keep_along_flow(std::span<double> q, int direction);

// The same for the rows of a sliced bed (faces nx + 1 per row, cells nx per row), each row
// limited exactly as limit_to_sand_cover would; rows are swept several at a time.
std::size_t limit_rows_to_sand_cover(std::span<double> q, std::span<const double> cover,
                                     std::size_t nx, double dx, double dt, bool periodic);

} // namespace dunes
