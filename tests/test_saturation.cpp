// Flux saturation on a ring (physics/saturation.hpp): the periodicity closure, and a ring without
// sand, where the closure alone would leave any flux up to q_s circulating.
#include <gtest/gtest.h>

#include <vector>

#include "dunes/physics/saturation.hpp"

using namespace dunes;

namespace {
const SaturationSettings settings{0.5, SaturationScheme::exponential, 1.15e-3};
} // namespace

TEST(Saturation, ARingWithoutSandCarriesNoFlux) {
  const std::vector<double> q_sat(64, 8.8e-4), bare(64, 0.0);
  std::vector<double> q(65, 1.0);
  relax_flux(q_sat, bare, settings, true, 0.0, q);
  for (double v : q)
    EXPECT_EQ(v, 0.0);
}

TEST(Saturation, OneSandyCellPinsTheRingsFlux) {
  // Sand in one cell only: the flux round the ring is the saturated one (the sweep's fixed point
  // is unique once a cell can exchange sand), and the ring closes on one face.
  const std::vector<double> q_sat(64, 8.8e-4);
  std::vector<double> cover(64, 0.0), q(65, 0.0);
  cover[10] = 0.01;
  relax_flux(q_sat, cover, settings, true, 0.0, q);
  EXPECT_EQ(q[0], q[64]);
  for (double v : q)
    EXPECT_NEAR(v, 8.8e-4, 1e-18);
}

TEST(Saturation, AnOpenDomainWithoutSandPassesItsInfluxOn) {
  const std::vector<double> q_sat(64, 8.8e-4), bare(64, 0.0);
  std::vector<double> q(65, 1.0);
  relax_flux(q_sat, bare, settings, false, 2e-4, q);
  for (double v : q)
    EXPECT_EQ(v, 2e-4); // erosion is off on bare floor, and nothing is deposited below q_s
}
