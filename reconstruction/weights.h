#pragma once
// Choosing the weights of the smoothing cost from the data (private to the
// stage). sigma_c comes from the tracked centerlines themselves; chi_c by
// generalised cross-validation of pilot frames fitted to the centerline
// alone: the weight whose fits are expected nearest to the arm itself.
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

// The minimum of `score` over x = log10(weight) in [low, high]: from
// `start`, steps of `step` downhill until the score rises, then the vertex
// of the parabola through the lowest point and its neighbours (within
// them). A bound is the answer when the score falls all the way to it.
double MinimizeInLog10(const std::function<double(double log10_weight)>& score, double start, double step, double low,
                       double high);

// Frames fitted to their tracked centerline alone (no marks), as the weight
// choice fits them.
struct CenterlineFit {
  const RodGrid& grid;
  FrameWeights weights;  // all but chi_c, which each Fit sets.
  bool fit_base_angle = false;
  SolverOptions limits;
  double sigma_c_m = 0.0;

  // `weights` with chi_c set and the marks out.
  FrameWeights At(double chi_c) const;
  // Fits data[i] from states[i] (replaced by the fit) at centerline weight
  // chi_c; returns the fits' DiscrepancyRatio. `in_sequence` (frames in
  // time order): each frame starts from the previous frame's fit where J
  // is lower there than at states[i].
  double Fit(const std::vector<FrameData>& data, std::vector<FrameState>& states, double chi_c,
             bool in_sequence = false) const;
  // Fits data[i] from states[i] or starts[i], whichever has the lower J at
  // chi_c (states[i] replaced by the fit); returns the fits' generalised
  // cross-validation (Craven and Wahba 1979): n sum psi(z_j) /
  // (n - sum H_jj)^2 over their n centerline points, z_j a point's residual
  // as one tracked point's (an average of m points times sqrt(m)),
  // psi(z) = min(z^2, c^2) with c three robust standard deviations of these
  // z (an outlier counts as a point there), H_jj its leverage
  // (CenterlineLeverages). Up to a factor, an estimate of the fits' mean
  // squared error against the arm itself; sigma_c does not enter it.
  // Infinite where a leverage is not defined.
  double CrossValidate(const std::vector<FrameData>& data, const std::vector<FrameState>& starts,
                       std::vector<FrameState>& states, double chi_c) const;
};

// chi_c [N/m] minimising CrossValidate of fits to `data` (from `states`,
// replaced by the fits at the last weight tried). Each weight tried starts
// every frame from the lower J of its fit at the previous weight and its
// start in `states`, so a fit caught in a worse local minimum at one weight
// is not carried to the next. The search runs in steps of half a decade from
// 1e5 EI/L^3 within 1e-2 to 1e12 EI/L^3 (EI the mean bending stiffness).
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
