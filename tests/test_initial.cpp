#include <gtest/gtest.h>

#include <numeric>

#include "dunes/initial.hpp"

using namespace dunes;

TEST(Initial, HeapFromMassHoldsThatMass) {
  // §8.2: 2 kg in a 0.09 m channel at phi = 0.6 is 14800 mm^2 of cross-section.
  EXPECT_NEAR(heap_cross_section(2.0, 2500.0, 0.6, 0.09), 14.8e-3, 0.1e-3);
  InitialParams p;
  p.shape = InitialShape::heap;
  p.mass = 2.0;
  p.height = 0.073;
  const GrainParams g;
  const HeapShape heap = heap_shape(p, g);
  EXPECT_NEAR(0.5 * heap.height * heap.length, heap_cross_section(2.0, 2500.0, 0.6, 0.09), 1e-12);
  const Grid1D grid(4096, 6.0, Boundary::periodic);
  const InitialBed bed = make_initial_bed(grid, p, g);
  const double area = std::accumulate(bed.h.begin(), bed.h.end(), 0.0) * grid.dx;
  EXPECT_NEAR(area / heap_cross_section(2.0, 2500.0, 0.6, 0.09), 1.0, 1e-3);
}

TEST(Initial, ShapesSitOnTheFloor) {
  const Grid1D grid(1000, 10.0, Boundary::periodic);
  InitialParams p;
  p.shape = InitialShape::gaussian;
  p.height = 1.0;
  p.length = 1.0;
  p.sand_thickness = 0.1;
  InitialBed bed = make_initial_bed(grid, p, GrainParams{});
  EXPECT_NEAR(*std::max_element(bed.h.begin(), bed.h.end()), 1.1, 1e-4);
  EXPECT_NEAR(bed.h.front(), 0.1, 1e-10); // the hill's tail: exp(-25)
  p.shape = InitialShape::sinusoid;
  p.amplitude = 0.01;
  p.wavelength = 2.0;
  bed = make_initial_bed(grid, p, GrainParams{});
  EXPECT_NEAR(std::accumulate(bed.h.begin(), bed.h.end(), 0.0) / 1000.0, 0.1, 1e-12);
  for (double f : bed.floor)
    EXPECT_EQ(f, 0.0);
}
