// Flux saturation on a ring (physics/saturation.hpp): the periodicity closure, and a ring without
// sand, where the closure alone would leave any flux up to q_s circulating.
#include <gtest/gtest.h>

#include <cmath>
#include <span>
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

namespace {
// The ring's exact answer, independently of relax_flux's Newton closure: the flux leaving the
// last cell enters the first, swept round the ring until it repeats.
std::vector<double> ring_by_fixed_point(const std::vector<double>& q_sat,
                                        const std::vector<double>& cover,
                                        const SaturationSettings& s) {
  const double beta = relaxation_weight(s), beta_dep = deposition_weight(s);
  const std::size_t n = q_sat.size();
  std::vector<double> q(n + 1, q_sat[n - 1]);
  for (int round = 0; round < 5000; ++round) {
    q[0] = q[n];
    for (std::size_t i = 0; i < n; ++i) {
      const double faded = cover[i] < s.erosion_ramp ? beta * cover[i] / s.erosion_ramp : beta;
      const double w = q_sat[i] > q[i] ? faded : beta_dep;
      q[i + 1] = q[i] + w * (q_sat[i] - q[i]);
    }
  }
  return q;
}

// A sinusoidal q_s round a ring long against L_sat (gain round it ~0.3, so the closure has work
// to do), with a band of thin cover where the flux crosses q_s: cells there switch between
// erosion and deposition as the guessed q[0] moves.
struct Ring {
  SaturationSettings settings{0.02, SaturationScheme::exponential, 1e-3};
  std::vector<double> q_sat, cover;
  explicit Ring(std::size_t n, double thin_from, double thin_to, double phase = 0.0)
      : q_sat(n), cover(n, 0.05) {
    for (std::size_t i = 0; i < n; ++i) {
      const double x = static_cast<double>(i) / static_cast<double>(n);
      q_sat[i] = 1e-4 * (1.0 + 0.5 * std::sin(2.0 * 3.141592653589793 * (x + phase)));
      if (x >= thin_from && x < thin_to)
        cover[i] = 0.4e-3;
    }
  }
};
} // namespace

namespace {
// relax_flux on the ring against its fixed point, face by face, and the ring closed on one face.
void expect_exact_ring_flux(const Ring& ring) {
  const auto expected = ring_by_fixed_point(ring.q_sat, ring.cover, ring.settings);
  std::vector<double> q(ring.q_sat.size() + 1, 0.0);
  relax_flux(ring.q_sat, ring.cover, ring.settings, true, 0.0, q);
  EXPECT_EQ(q.front(), q.back());
  for (std::size_t i = 0; i < q.size(); ++i)
    EXPECT_NEAR(q[i], expected[i], 1e-15 * 1.5e-4) << "face " << i;
}
} // namespace

TEST(Saturation, ARingClosesOnItsExactPeriodicFlux) {
  for (const Ring& ring :
       {Ring(64, 0.0, 0.0), Ring(64, 0.2, 0.45), Ring(64, 0.0, 1.0), Ring(200, 0.1, 0.6, 0.3)})
    expect_exact_ring_flux(ring);
}

TEST(Saturation, ARingWithItsOwnDepositionLengthClosesOnItsExactPeriodicFlux) {
  for (Ring ring : {Ring(64, 0.0, 0.0), Ring(200, 0.1, 0.6, 0.3)}) {
    ring.settings.deposition_cells_per_length = 0.005; // L_dep = 4 L_sat
    expect_exact_ring_flux(ring);
  }
}

TEST(Saturation, TheFluxGrowsOverLSatAndDecaysOverTheDepositionLength) {
  // q_s = Q on the first half, 0 on the second (thick sand): the exponential scheme is exact,
  // q = Q (1 - exp(-x/L_sat)), then q(x_m) exp(-(x - x_m)/L_dep).
  const std::size_t n = 200;
  const double Q = 1e-4, eps = 0.05, eps_dep = 0.0125; // L_dep = 4 L_sat, in cells
  std::vector<double> q_sat(n, 0.0), q(n + 1, 0.0);
  std::fill(q_sat.begin(), q_sat.begin() + n / 2, Q);
  const SaturationSettings s{eps, SaturationScheme::exponential, 1e-3, eps_dep};
  relax_flux(q_sat, {}, s, false, 0.0, q);
  const double q_mid = Q * (1.0 - std::exp(-eps * static_cast<double>(n / 2)));
  for (std::size_t i = 0; i <= n / 2; ++i)
    EXPECT_NEAR(q[i], Q * (1.0 - std::exp(-eps * static_cast<double>(i))), 1e-17) << i;
  for (std::size_t i = n / 2; i <= n; ++i)
    EXPECT_NEAR(q[i], q_mid * std::exp(-eps_dep * static_cast<double>(i - n / 2)), 1e-17) << i;
}

TEST(Saturation, ADepositionLengthEqualToLSatChangesNoBit) {
  const Ring ring(200, 0.1, 0.6, 0.3);
  SaturationSettings same = ring.settings;
  same.deposition_cells_per_length = same.cells_per_length;
  std::vector<double> a(201), b(201);
  relax_flux(ring.q_sat, ring.cover, ring.settings, true, 0.0, a);
  relax_flux(ring.q_sat, ring.cover, same, true, 0.0, b);
  EXPECT_EQ(a, b);
}

TEST(Saturation, RowsRelaxedTogetherEqualEachRowAlone) {
  // Five rows: the interleaved sweeps take four, then one; the rows differ in where they switch.
  const std::size_t nx = 64, rows = 5;
  std::vector<double> q_sat, cover;
  for (std::size_t r = 0; r < rows; ++r) {
    const Ring ring(nx, 0.1 * static_cast<double>(r), 0.2 + 0.15 * static_cast<double>(r),
                    0.1 * static_cast<double>(r));
    q_sat.insert(q_sat.end(), ring.q_sat.begin(), ring.q_sat.end());
    cover.insert(cover.end(), ring.cover.begin(), ring.cover.end());
  }
  const SaturationSettings s = Ring(nx, 0, 0).settings;
  for (const bool periodic : {true, false}) {
    std::vector<double> together(rows * (nx + 1)), work(relax_flux_work_size(nx));
    relax_flux_rows(q_sat, cover, nx, s, periodic, 3e-5, together, work);
    for (std::size_t r = 0; r < rows; ++r) {
      std::vector<double> alone(nx + 1);
      relax_flux(std::span(q_sat).subspan(r * nx, nx), std::span(cover).subspan(r * nx, nx), s,
                 periodic, 3e-5, alone);
      for (std::size_t i = 0; i <= nx; ++i)
        ASSERT_EQ(together[r * (nx + 1) + i], alone[i]) << "row " << r << " face " << i;
    }
  }
}

TEST(Saturation, ABareStretchPassesTheFluxOnAsTheRecurrenceDoes) {
  // Rows with a band of bare floor (no cover: erosion off) where the flux is below q_s, which a
  // row swept alone passes without the recurrence: its faces equal those of the same rows swept
  // side by side (which take the recurrence everywhere) bit for bit, and a ring still closes on
  // its fixed point.
  const std::size_t nx = 96, rows = 5;
  std::vector<double> q_sat, cover;
  std::vector<Ring> bare;
  for (std::size_t r = 0; r < rows; ++r) {
    Ring ring(nx, 0.0, 0.0, 0.1 * static_cast<double>(r));
    const std::size_t from = 10 + 7 * r, to = 60 + 5 * r;
    std::fill(ring.cover.begin() + std::ptrdiff_t(from), ring.cover.begin() + std::ptrdiff_t(to),
              0.0);
    q_sat.insert(q_sat.end(), ring.q_sat.begin(), ring.q_sat.end());
    cover.insert(cover.end(), ring.cover.begin(), ring.cover.end());
    bare.push_back(ring);
  }
  const SaturationSettings s = bare.front().settings;
  for (const bool periodic : {true, false}) {
    std::vector<double> together(rows * (nx + 1)), work(relax_flux_work_size(nx));
    relax_flux_rows(q_sat, cover, nx, s, periodic, 3e-5, together, work);
    for (std::size_t r = 0; r < rows; ++r) {
      std::vector<double> alone(nx + 1);
      relax_flux(bare[r].q_sat, bare[r].cover, s, periodic, 3e-5, alone);
      for (std::size_t i = 0; i <= nx; ++i)
        ASSERT_EQ(together[r * (nx + 1) + i], alone[i]) << "row " << r << " face " << i;
    }
  }
  expect_exact_ring_flux(bare.back());
}
