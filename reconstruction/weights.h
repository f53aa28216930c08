#pragma once
// Choosing the weights of the smoothing cost from the data (private to the
// stage). sigma_c comes from the tracked centerlines themselves; chi_c by
// the discrepancy principle on pilot frames fitted to the centerline alone:
// the largest regularisation whose residuals are no larger than the noise.
// The marker arc lengths and the mark noise sigma_m come from the same
// centerline-only fits.

#include <functional>
#include <optional>
#include <vector>

#include "core/centerline.h"
#include "reconstruction/smoother.h"

namespace octoarm::reconstruction {

// A track's own metres per pixel, known from the two copies of its
// centerline: the median ratio of their segment lengths over its first
// frames (a thousand segments are plenty). Frames are added in order; the
// ones after that are ignored.
class PixelScale {
 public:
  void Add(const TrackedFrame& frame);
  bool full() const { return ratios_.size() > 1000; }
  double MetersPerPixel() const;  // 0 when unknown.

 private:
  std::vector<double> ratios_;
};
// The PixelScale of a whole track.
double MetersPerPixel(const CenterlineTrack& track);

// sigma_c [m]: a difference-based estimate over `frames` (Gasser, Sroka
// and Jennen-Steinmetz 1986: the second difference of a densely sampled
// smooth curve is almost zero along the normal, that of white noise has
// variance 6 sigma^2; MAD instead of RMS so outlying points do not count).
// Not below floor_px pixels (at the track's own metres per pixel, e.g.
// MetersPerPixel(track)); 1e-4 of the arm length when neither gives a
// positive value.
double EstimateCenterlineNoise(const CenterlineTrack& track, const std::vector<int>& frames, double floor_px,
                               double meters_per_pixel, double arm_length_m);

// Robust RMS of the centerline residuals of `states` over `data`, each in
// units of its noise (an average of m points has sigma_c / sqrt(m)): 1 when
// the fits leave exactly the noise.
double DiscrepancyRatio(const RodGrid& grid, const std::vector<FrameData>& data, const std::vector<FrameState>& states,
                        double sigma_c_m);

// The discrepancy principle (Morozov): the weight at which `ratio(weight)`,
// residual over noise and falling as the weight grows, crosses 1. Bisection
// in log10(weight) over [log10_low, log10_high], `halvings` steps; the
// bracket's midpoint.
double WeightByDiscrepancy(const std::function<double(double weight)>& ratio, double log10_low, double log10_high,
                           int halvings);

// Frames fitted to their tracked centerline alone (no marks), as the weight
// choice fits them.
struct CenterlineFit {
  const RodGrid& grid;
  FrameWeights weights;  // all but chi_c, which each Fit sets.
  bool fit_base_angle = false;
  SolverOptions limits;
  double sigma_c_m = 0.0;

  // Fits data[i] from states[i] (replaced by the fit) at centerline weight
  // chi_c; returns the fits' DiscrepancyRatio. `in_sequence` (frames in
  // time order): each frame starts from the previous frame's fit where J
  // is lower there than at states[i].
  double Fit(const std::vector<FrameData>& data, std::vector<FrameState>& states, double chi_c,
             bool in_sequence = false) const;
};

// chi_c [N/m] by the discrepancy principle on `data`: each bisection step
// refits `states` from the previous step's fits. The bracket is the beam
// stiffness EI/L^3 times 1e-2 to 1e12; 7 halvings of its 14 decades leave
// chi_c within 13 %.
double ChooseCenterlineWeight(const CenterlineFit& fit, const std::vector<FrameData>& data,
                              std::vector<FrameState>& states);

struct MarkerArclengths {
  std::vector<std::optional<double>> arclengths_m;  // per marker id; unset: never seen.
  std::vector<int> samples;                         // per id, frames in the median.
};

// Each marker's arc length: the median over `frames` of its marks' nearest
// arc length on the fits `states` (one per frame). Measured along the
// inextensible model, not along the tracked polyline, whose length pixel
// noise inflates. Ids 0 .. marker_count - 1.
MarkerArclengths EstimateMarkerArclengths(const RodGrid& grid, const CenterlineTrack& track,
                                          const std::vector<int>& frames, const std::vector<FrameState>& states,
                                          int marker_count);

// sigma_m [m]: the robust spread of the mark residual components on the
// fits `states` of `frames` (kMadToSigma x their median absolute value);
// not below sigma_c, and sigma_c without marks.
double MarkNoise(const RodGrid& grid, const CenterlineTrack& track, const std::vector<int>& frames,
                 const std::vector<FrameState>& states, const std::vector<std::optional<double>>& arclengths_m,
                 double sigma_c_m);

}  // namespace octoarm::reconstruction
