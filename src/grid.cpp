#include "dunes/grid.hpp"

#include <algorithm>
#include <stdexcept>

namespace dunes {

Grid1D::Grid1D(std::size_t n, double length_m, Boundary b)
    : nx(n), dx(length_m / static_cast<double>(n)), boundary(b) {
  if (n < 4 || !(length_m > 0.0))
    throw std::invalid_argument("Grid1D needs at least 4 cells and a positive length");
}

void mirror_cells(std::span<double> cells) {
  std::reverse(cells.begin(), cells.end());
}

void mirror_face_fluxes(std::span<double> faces) {
  std::reverse(faces.begin(), faces.end());
  for (double& q : faces)
    q = -q;
}

} // namespace dunes
