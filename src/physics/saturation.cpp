#include "dunes/physics/saturation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "dunes/base/largest.hpp"

namespace dunes {

namespace {
double weight_of(double eps, SaturationScheme scheme) {
  return scheme == SaturationScheme::exponential ? -std::expm1(-eps) : eps / (1.0 + eps);
}
} // namespace

double relaxation_weight(const SaturationSettings& s) {
  return weight_of(s.cells_per_length, s.scheme);
}

double deposition_weight(const SaturationSettings& s) {
  return s.deposition_cells_per_length > 0.0 ? weight_of(s.deposition_cells_per_length, s.scheme)
                                             : relaxation_weight(s);
}

namespace {

// The rows of one interleaved sweep: their saturated fluxes, the weight each cell applies when it
// erodes (beta faded on a thin cover, §4.4; null: never faded) and their faces.
template <std::size_t K> struct SweepRows {
  std::array<const double*, K> q_sat, eroding_weight;
  std::array<double*, K> q;
};

// The weights of a sweep: beta where a cell erodes (faded on a thin cover when `fades`), beta_dep
// where it gains sand.
struct SweepWeights {
  double beta, beta_dep;
  bool fades;
};

// One upwind sweep of K rows from their q[0]: q[i+1] = q[i] + w (q_s - q[i]) with w = beta (or
// the faded weight) where the cell erodes, beta_dep where it gains sand. Returns d q[n] / d q[0]
// of each row (the sweep is affine in q[0] as long as no cell switches between erosion and
// deposition). The K recurrences are independent, so interleaving them hides each one's latency.
template <std::size_t K>
std::array<double, K> sweep(const SweepRows<K>& rows, std::size_t n, const SweepWeights& ws) {
  std::array<double, K> q_in, gain;
  for (std::size_t k = 0; k < K; ++k) {
    q_in[k] = rows.q[k][0];
    gain[k] = 1.0;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < K; ++k) {
      const double target = rows.q_sat[k][i];
      const double w =
          target > q_in[k] ? (ws.fades ? rows.eroding_weight[k][i] : ws.beta) : ws.beta_dep;
      q_in[k] += w * (target - q_in[k]);
      rows.q[k][i + 1] = q_in[k];
      gain[k] *= 1.0 - w;
    }
  return gain;
}

// One row alone has no other recurrence to hide its latency behind. Where its cell is bare (the
// eroding weight is 0: no cover, §4.4) and the flux is below saturation, the recurrence leaves the
// flux exactly as it is (q + 0 (q_s − q) = q, the gain times 1), so such a stretch is written
// without it: the same bits, at a compare a cell. On a flume's ring, mostly bare floor, that is
// most of the row.
template <>
std::array<double, 1> sweep<1>(const SweepRows<1>& rows, std::size_t n, const SweepWeights& ws) {
  const double *q_sat = rows.q_sat[0], *eroding = rows.eroding_weight[0];
  double* q = rows.q[0];
  double q_in = q[0], gain = 1.0;
  // A bare cell under a flux below its (finite) saturation; an infinite q_s is left to the
  // recurrence, whose 0 * inf makes the NaN it should.
  auto passes_on = [&](std::size_t i) {
    return eroding[i] == 0.0 && q_sat[i] > q_in && q_sat[i] < HUGE_VAL;
  };
  for (std::size_t i = 0; i < n;) {
    const double target = q_sat[i];
    if (ws.fades && passes_on(i)) {
      q_in += 0.0; // as the recurrence leaves it: a -0 becomes +0
      for (; i < n && passes_on(i); ++i)
        q[i + 1] = q_in;
      continue;
    }
    const double w = target > q_in ? (ws.fades ? eroding[i] : ws.beta) : ws.beta_dep;
    q_in += w * (target - q_in);
    q[i + 1] = q_in;
    gain *= 1.0 - w;
    ++i;
  }
  return {gain};
}

// Rows relaxed together: enough independent recurrences to fill the pipelines.
constexpr std::size_t interleaved_rows = relaxed_together;

// Sweeps the rows listed in `active` (at most interleaved_rows of them).
std::array<double, interleaved_rows> sweep_listed(std::span<const std::size_t> active,
                                                  std::span<const double* const> q_sat,
                                                  std::span<const double* const> eroding_weight,
                                                  std::span<double* const> q, std::size_t n,
                                                  const SweepWeights& ws) {
  std::array<double, interleaved_rows> gain{};
  auto run = [&]<std::size_t K>(std::integral_constant<std::size_t, K>) {
    SweepRows<K> rows;
    for (std::size_t k = 0; k < K; ++k) {
      rows.q_sat[k] = q_sat[active[k]];
      rows.eroding_weight[k] = eroding_weight[active[k]];
      rows.q[k] = q[active[k]];
    }
    const auto g = sweep(rows, n, ws);
    std::copy(g.begin(), g.end(), gain.begin());
  };
  switch (active.size()) {
  case 1:
    run(std::integral_constant<std::size_t, 1>{});
    break;
  case 2:
    run(std::integral_constant<std::size_t, 2>{});
    break;
  case 3:
    run(std::integral_constant<std::size_t, 3>{});
    break;
  default:
    run(std::integral_constant<std::size_t, 4>{});
    break;
  }
  return gain;
}

} // namespace

std::size_t relax_flux_work_size(std::size_t nx) {
  return interleaved_rows * nx;
}

void relax_flux_rows(std::span<const double> q_sat, std::span<const double> cover, std::size_t nx,
                     const SaturationSettings& s, bool periodic, double influx, std::span<double> q,
                     std::span<double> work) {
  const std::size_t n_rows = q_sat.size() / nx;
  const double beta = relaxation_weight(s);
  const double ramp = std::max(s.erosion_ramp, 1e-300);
  const bool fades = !cover.empty();
  const SweepWeights ws{beta, deposition_weight(s), fades};
  for (std::size_t first = 0; first < n_rows; first += interleaved_rows) {
    const std::size_t count = std::min(interleaved_rows, n_rows - first);
    std::array<const double*, interleaved_rows> row_q_sat{}, row_weight{};
    std::array<double*, interleaved_rows> row_q{};
    std::array<std::size_t, interleaved_rows> active{};
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t r = first + k;
      row_q_sat[k] = q_sat.data() + r * nx;
      row_q[k] = q.data() + r * (nx + 1);
      active[k] = k;
      if (fades) { // erosion on a thin cover fades out (§4.4)
        double* w = work.data() + k * nx;
        const double* c = cover.data() + r * nx;
        for (std::size_t i = 0; i < nx; ++i)
          w[i] = c[i] < ramp ? beta * (std::max(0.0, c[i]) / ramp) : beta;
        row_weight[k] = w;
      }
    }
    if (!periodic) {
      for (std::size_t k = 0; k < count; ++k)
        row_q[k][0] = influx;
      sweep_listed(std::span(active).first(count), row_q_sat, row_weight, row_q, nx, ws);
      continue;
    }
    // Ring: q[0] = q[n] is solved for by Newton steps on the periodicity condition, from the flux
    // leaving the last cell (close to its saturated value); one affine sweep closes it (§10.3).
    // A ring row without sand carries no flux. (Over bare floor every constant flux up to q_s
    // is a fixed point of the sweep, since erosion is off there; the one the Newton steps would
    // pick is the saturated flux, sand moving round a ring that holds none.)
    std::array<double, interleaved_rows> scale{};
    std::size_t n_active = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const double* c = cover.data() + (first + k) * nx;
      if (fades && std::none_of(c, c + nx, [](double v) { return v > 0.0; })) {
        std::fill(row_q[k], row_q[k] + nx + 1, 0.0);
        continue;
      }
      scale[k] = largest_magnitude({row_q_sat[k], nx});
      row_q[k][0] = row_q_sat[k][nx - 1];
      active[n_active++] = k;
    }
    for (int pass = 0; pass < 6 && n_active > 0; ++pass) {
      const auto gain =
          sweep_listed(std::span(active).first(n_active), row_q_sat, row_weight, row_q, nx, ws);
      std::size_t still = 0;
      for (std::size_t a = 0; a < n_active; ++a) {
        double* row = row_q[active[a]];
        const double mismatch = row[nx] - row[0];
        if (std::abs(mismatch) <= 1e-15 * scale[active[a]] || gain[a] >= 1.0 - 1e-14)
          continue; // converged: this row's faces are final
        row[0] += mismatch / (1.0 - gain[a]);
        active[still++] = active[a];
      }
      n_active = still;
    }
    for (std::size_t k = 0; k < count; ++k)
      row_q[k][0] = row_q[k][nx]; // one face: the ring's sand budget closes to round-off
  }
}

void relax_flux(std::span<const double> q_sat, std::span<const double> cover,
                const SaturationSettings& s, bool periodic, double influx, std::span<double> q) {
  std::vector<double> work(relax_flux_work_size(q_sat.size()));
  relax_flux_rows(q_sat, cover, q_sat.size(), s, periodic, influx, q, work);
}

} // namespace dunes
