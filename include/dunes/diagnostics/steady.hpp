#pragma once
// When a dune has stopped changing (the plateau criterion of physics.md §8.3, made numerical).
//
// A series is steady at time t when, over the trailing window [t - window, t], every sample lies
// within a relative band `tolerance` of its settled value f_s, the mean over the newest quarter
// of the window: max |f - f_s| <= tolerance |f_s|.
// The development time is then the start of the plateau: when the last series entered its band
// for good (so it may reach back before the window). That entry lies between two samples, the
// last one outside the band and the first one inside; it is placed where the straight line
// between them crosses the band's edge, so that it does not move with the sampling interval by
// whole samples. A NaN sample is never in a band, so a caller marks samples that must not count
// as steady with NaN (an entry after a NaN sample is placed at the first sample inside).
#include <optional>
#include <span>
#include <vector>

namespace dunes {

struct SteadyCriterion {
  double window;    // s
  double tolerance; // relative half-width of the band
};

struct Plateau {
  double detected;     // s, the first time the window criterion holds for every series
  double start;        // s, when the last series entered its final band: the development time
  double first_sample; // s, the first sample of the plateau (start <= first_sample)
  // s, the interval between the samples the entry lies between (0: in the band from the first
  // sample on): the resolution of `start`.
  double resolution;
};

// Looks for the first plateau shared by all `series` (each sampled at `times`, increasing),
// considering only samples at or after `from`.
std::optional<Plateau> find_plateau(std::span<const double> times,
                                    std::span<const std::vector<double>> series,
                                    const SteadyCriterion& criterion, double from);

// How full the window is: the time over which every series has stayed in the band around its
// settled value up to the newest sample, over the window (0 to 1; 1 once the window is covered,
// which is when a plateau can be found). For the progress of a steady phase.
double band_fill(std::span<const double> times, std::span<const std::vector<double>> series,
                 const SteadyCriterion& criterion, double from);

} // namespace dunes
