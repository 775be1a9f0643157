#include "dunes/initial.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dunes {

double heap_cross_section(double mass, double grain_density, double packing, double width) {
  return mass / (grain_density * packing * width);
}

HeapShape heap_shape(const InitialParams& p, const GrainParams& g) {
  if (p.mass <= 0.0)
    return {p.height, p.length};
  const double area = heap_cross_section(p.mass, g.density, g.packing, p.channel_width);
  if (p.height > 0.0)
    return {p.height, 2.0 * area / p.height};
  return {2.0 * area / p.length, p.length};
}

InitialBed make_initial_bed(const Grid1D& grid, const InitialParams& p, const GrainParams& g) {
  InitialBed bed;
  bed.floor.assign(grid.nx, 0.0);
  bed.h.assign(grid.nx, p.sand_thickness);
  const double centre = p.centre > 0.0 ? p.centre : 0.5 * grid.length();
  for (std::size_t i = 0; i < grid.nx; ++i) {
    const double x = grid.x_centre(i);
    double extra = 0.0;
    switch (p.shape) {
    case InitialShape::flat:
    case InitialShape::file:
      break;
    case InitialShape::heap: {
      const HeapShape heap = heap_shape(p, g);
      const double half = 0.5 * heap.length;
      extra = std::max(0.0, heap.height * (1.0 - std::abs(x - centre) / half));
      break;
    }
    case InitialShape::gaussian: {
      const double u = (x - centre) / p.length;
      extra = p.height * std::exp(-u * u);
      break;
    }
    case InitialShape::sinusoid:
      extra = p.amplitude * std::cos(2.0 * std::numbers::pi * x / p.wavelength);
      break;
    }
    bed.h[i] += extra;
  }
  return bed;
}

} // namespace dunes
