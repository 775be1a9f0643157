#pragma once
// The central slice of a sliced bed: the mean profile over the slices within a band of given
// width around the dune's centre line, which the reference study compares with a 2D dune
// (physics.md §8.3; 10 grain diameters wide by default). For a single slice it is that slice.
#include <cstddef>
#include <span>
#include <vector>

namespace dunes {

class CentralSlice {
public:
  // ny slices of width dy (m); the band of `band_width` (m) centred on y = `centre` (m). At
  // least the slice holding the centre is taken.
  CentralSlice(std::size_t nx, std::size_t ny, double dy, double centre, double band_width);
  // The mean profile of the band (nx cells) of a field of ny x nx cells.
  std::span<const double> profile(std::span<const double> field);
  std::size_t first() const { return first_; }
  std::size_t count() const { return count_; }

private:
  std::size_t nx_, first_, count_;
  std::vector<double> mean_;
};

} // namespace dunes
