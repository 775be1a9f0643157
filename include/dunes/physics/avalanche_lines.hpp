#pragma once
// Avalanches of one row solved directly, physics.md §5.2: the state the pairwise exchanges
// converge to. A connected run of exchanges ends with every pair in it at exactly the dynamic
// drop s = ℓ tan θ_dyn, so the relaxed face is a straight line of that slope over the cells the
// avalanche reached, holding their sand:
//
//     h'_j = T − s j,   j = 0 .. m − 1 from the face's top,   T = (Σ h_j + s m (m − 1)/2) / m,
//
// and the cells it reached are those whose pair with the face's top or toe would otherwise stay
// steeper than s. Each face is grown from a steep pair one cell at a time at whichever end is
// still too steep, so a row costs O(cells) instead of the many sweeps the exchanges need to
// converge (their error falls by a factor of about 1 − π²/m² a sweep on a face of m cells).
#include <span>

namespace dunes {

struct RowLines {
  double moved = 0.0; // half the sum of |h' − h| (m): the sand moved, as the exchanges count it
  bool left_steep = false; // a face that would have gone below the floor was left to the exchanges
};

// Relaxes every face of the row h (m) steeper than `drop` between neighbours (m) to lines of that
// drop, over the floor; a periodic row's faces may cross its seam. Left as they were, with
// `left_steep` set: a face whose line would take a cell below its floor, one that would go all
// round a ring, and whatever eight passes over the row (a line may steepen its neighbour) leave.
RowLines relax_row_to_lines(std::span<double> h, std::span<const double> floor, double drop,
                            bool periodic);

} // namespace dunes
