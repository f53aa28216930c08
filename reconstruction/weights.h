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

// One frame's centerline points on a centerline-only fit: each point's
// signed residual as one tracked point's (an average of m points times
// sqrt(m)) and the sum of their leverages (CenterlineLeverages), the fit's
// degrees of freedom.
struct FrameInfluence {
  std::vector<double> residual_m;
  double hat_trace = 0.0;
  bool defined = true;  // false where a leverage is not defined.
};

// What generalised cross-validation (Craven and Wahba 1979) weighs over a
// set of frames' fits: n sum psi(z_j) / (n - sum H_jj)^2 over their n
// centerline points, psi(z) = min(z^2, c^2) with c (clip_m) three robust
// standard deviations of these z unless given (an outlier counts as a point
// there). Up to a factor, an estimate of the fits' mean squared error
// against the arm itself; sigma_c does not enter it.
struct CrossValidation {
  double points = 0.0;      // n.
  double hat_trace = 0.0;   // tr H, the fits' degrees of freedom.
  double squares_m2 = 0.0;  // sum psi(z_j).
  double clip_m = 0.0;      // c.
  double score = 0.0;       // infinite where a leverage is not defined or tr H >= n.

  double ResidualDof() const { return points - hat_trace; }
};
// `clip_m` 0: three robust standard deviations of these residuals.
CrossValidation CrossValidationOf(const std::vector<FrameInfluence>& frames, double clip_m = 0.0);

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
  // chi_c; returns the influence of the frames `influence_of` (indices into
  // data, ascending), in their order. `in_sequence` (frames in time order):
  // each frame starts from the previous frame's fit where J is lower there
  // than at states[i].
  std::vector<FrameInfluence> Fit(const std::vector<FrameData>& data, std::vector<FrameState>& states, double chi_c,
                                  bool in_sequence = false, const std::vector<int>& influence_of = {}) const;
  // Fits data[i] from states[i] or starts[i], whichever has the lower J at
  // chi_c (states[i] replaced by the fit); returns the fits' generalised
  // cross-validation (CrossValidationOf).
  CrossValidation CrossValidate(const std::vector<FrameData>& data, const std::vector<FrameState>& starts,
                                std::vector<FrameState>& states, double chi_c) const;
};

// The weight ChooseCenterlineWeight chose, and why.
struct CenterlineWeight {
  double chi_c_n_per_m = 0.0;
  double gcv_chi_c_n_per_m = 0.0;  // GCV's own minimum.
  double gcv_noise_m = 0.0;        // GCV's noise estimate there, sqrt(sum psi / (n - tr H)).
  double gcv_residual_dof = 0.0;   // n - tr H there.
  double noise_threshold = 0.0;    // ChiSquareQuantile(level, d) / d, d = max(n - tr H, floor).
  bool floor_applies = false;      // (gcv_noise_m / sigma_c)^2 < noise_threshold.
  bool floor_bound = false;        // chi_c lowered to keep n - tr H at the floor.
};

// chi_c [N/m] minimising CrossValidate of fits to `data` (from `states`,
// replaced by the fits at the last weight tried). GCV needs no noise level,
// but its fits imply one, sum psi / (n - tr H) per residual degree of
// freedom. Where that lies significantly below sigma_c^2 (fit.sigma_c_m, the
// noise the tracked points are trusted to: d estimate / sigma_c^2 below the
// `level` quantile of chi-square with d degrees of freedom, d = n - tr H but
// at least the floor's min_residual_dof_fraction n, since an interpolating
// fit leaves too few to test anything), GCV has taken smooth tracking errors for the arm, or had no
// noise to weigh, and the residual degrees of freedom n - tr H are then
// held at least min_residual_dof_fraction n (tr H grows with chi_c: the
// weight where n - tr H meets the floor, when GCV's lies above it). Each
// weight tried starts every frame from the lower J of its fit at
// the previous weight and its start in `states`, so a fit caught in a worse
// local minimum at one weight is not carried to the next. The search runs in
// steps of half a decade from 1e5 EI/L^3 within 1e-2 to 1e12 EI/L^3 (EI the
// mean bending stiffness).
CenterlineWeight ChooseCenterlineWeight(const CenterlineFit& fit, const std::vector<FrameData>& data,
                                        std::vector<FrameState>& states, double min_residual_dof_fraction,
                                        double level);

// The test of a base that turns: the same frames fitted at one chi_c with
// the base angle free in each frame and held at one angle. With
// sigma^2 = S_free / (n - tr H_free), the held fits' excess
// (S_held - S_free) / sigma^2 is chi-square with tr H_free - tr H_held
// degrees of freedom when the held angle is right (the likelihood-ratio
// test of nested models); the base turns when it exceeds that
// distribution's 1 - level quantile. Both sums of squares are winsorised
// at the free fits' clip.
struct BaseTurnTest {
  double statistic = 0.0;  // (S_held - S_free) / sigma^2.
  double dof = 0.0;        // tr H_free - tr H_held, at least 1.
  double threshold = 0.0;  // ChiSquareQuantile(1 - level, dof).
  bool turns = false;      // statistic > threshold.
};
BaseTurnTest TestBaseTurn(const CrossValidation& free, const CrossValidation& held, double level);

// The p quantile of the chi-square distribution with `dof` degrees of
// freedom (Wilson and Hilferty 1931: the cube root of chi^2 / dof is nearly
// normal; within 1 % of the exact quantile for dof >= 1 and p <= 0.999).
double ChiSquareQuantile(double p, double dof);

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
