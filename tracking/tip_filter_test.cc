// The in-order tip check (tracking/tip_filter.h): a one-frame excess of
// length is cut back to what the neighbours predict; steady lengthening,
// pixel noise and short tips are left alone.

#include "tracking/tip_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/check.h"
#include "core/error.h"
#include "core/polyline.h"
#include "core/statistics.h"

namespace octoarm::tracking {
namespace {

// Per frame a centerline length [px]; nullopt: a frame without a centerline.
using Lengths = std::vector<std::optional<double>>;

// Runs the filter over `lengths` and returns the final lengths, in order.
Lengths Filter(const Lengths& lengths, TipFilter& filter) {
  Lengths out;
  for (const std::optional<double>& length : lengths) {
    filter.Add(length);
    while (const auto decided = filter.Decide(false)) out.push_back(decided->length_px);
  }
  while (const auto decided = filter.Decide(true)) out.push_back(decided->length_px);
  return out;
}

// The length the filter decides now; -1 (and a test failure) when it must
// wait or decides a frame without a centerline.
double DecidedLength(TipFilter& filter, bool at_end) {
  const std::optional<TipFilter::Decision> decision = filter.Decide(at_end);
  EXPECT_TRUE(decision && decision->length_px);
  return decision && decision->length_px ? *decision->length_px : -1.0;
}

// Lengths with Gaussian noise that every platform draws alike: OpenCV's
// generator (std::normal_distribution differs between standard libraries).
Lengths NoisyLengths(int frames, double mean, double slope, double sigma, unsigned seed) {
  cv::RNG rng(seed);
  Lengths lengths;
  for (int f = 0; f < frames; ++f) lengths.push_back(mean + slope * f + rng.gaussian(sigma));
  return lengths;
}

// The largest mean of the symmetric pairs around frame f (what a cut frame gets).
double LargestPairMean(const Lengths& lengths, int f) {
  double largest = -1e300;
  for (int k = 1; k <= TipFilter::kLookahead; ++k)
    largest = std::max(largest, 0.5 * (*lengths[f - k] + *lengths[f + k]));
  return largest;
}

TEST(TipFilter, CutsAOneFrameExcessBackToTheNeighbours) {
  Lengths lengths = NoisyLengths(30, 400.0, 0.0, 0.7, 1);
  *lengths[7] += 10.0;
  TipFilter filter({});
  const Lengths out = Filter(lengths, filter);
  ASSERT_EQ(out.size(), lengths.size());
  EXPECT_EQ(filter.trimmed(), 1);
  ASSERT_TRUE(out[7].has_value());
  EXPECT_DOUBLE_EQ(*out[7], LargestPairMean(lengths, 7));
  for (std::size_t f = 0; f < lengths.size(); ++f) {
    if (f != 7) {
      EXPECT_EQ(out[f], lengths[f]) << "frame " << f;
    }
  }
}

TEST(TipFilter, ACorrectTipBesideALostOneIsNotCut) {
  // Frame 1 lost 20 px of its tip: the predictions built from it are short,
  // but a frame is cut only when it exceeds every pair's prediction.
  Lengths lengths = NoisyLengths(30, 400.0, 0.0, 0.5, 2);
  *lengths[1] -= 20.0;
  *lengths[15] -= 150.0;
  TipFilter filter({});
  EXPECT_EQ(Filter(lengths, filter), lengths);
  EXPECT_EQ(filter.trimmed(), 0);
}

TEST(TipFilter, TheFirstAndLastTwoFramesAreNeverCut) {
  // Fewer than two symmetric pairs: no safe prediction.
  Lengths lengths = NoisyLengths(20, 300.0, 0.0, 0.5, 2);
  for (int f : {0, 1, 18, 19}) *lengths[f] += 10.0;
  TipFilter filter({});
  EXPECT_EQ(Filter(lengths, filter), lengths);
}

TEST(TipFilter, NothingIsCutBeforeTheNoiseIsKnown) {
  // Six frames give only two noise samples (kMinDeviations is 5).
  const Lengths lengths = {400.0, 400.5, 399.5, 420.0, 400.2, 399.8};
  TipFilter filter({});
  EXPECT_EQ(Filter(lengths, filter), lengths);
}

TEST(TipFilter, LeavesSteadyLengtheningAndNoiseAlone) {
  // An arm that elongates by 6 px per frame (an extension of 45 % over the
  // second at 30 frames/s), with 1 px of length noise.
  const Lengths lengths = NoisyLengths(60, 400.0, 6.0, 1.0, 3);
  TipFilter filter({});
  EXPECT_EQ(Filter(lengths, filter), lengths);
  EXPECT_EQ(filter.trimmed(), 0);
}

TEST(TipFilter, TheNoiseScaleIsThatOfTheNearestPairDeviation) {
  // 2e5 frames of unit white noise: MadSigma of each frame's deviation from
  // the nearest of its kLookahead pair means. The constant is Gaussian
  // noise's (0.523); this sample gives 0.528: within 0.01 (2 %, a 2 %
  // change of the threshold).
  const Lengths lengths = NoisyLengths(200000, 0.0, 0.0, 1.0, 11);
  std::vector<double> deviations;
  for (std::size_t f = TipFilter::kLookahead; f + TipFilter::kLookahead < lengths.size(); ++f) {
    double nearest = 1e300;
    for (std::size_t k = 1; k <= TipFilter::kLookahead; ++k) {
      const double d = *lengths[f] - 0.5 * (*lengths[f - k] + *lengths[f + k]);
      if (std::abs(d) < std::abs(nearest)) nearest = d;
    }
    deviations.push_back(nearest);
  }
  EXPECT_NEAR(MadSigma(deviations), TipFilter::kNearestDeviationSpread, 0.01);
}

TEST(TipFilter, WhiteLengthNoiseIsNeverCut) {
  // 20000 frames of 1 px length noise: the threshold (5 sigma of a pair
  // deviation, 6.1 px) must come from a well-scaled noise figure; at the
  // scale of the bare nearest-pair MAD (0.52 sigma) 9 of them are cut.
  const Lengths lengths = NoisyLengths(20000, 400.0, 0.0, 1.0, 9);
  TipFilterOptions options;
  options.floor_px = 0.0;  // the noise figure alone decides.
  TipFilter filter(options);
  Filter(lengths, filter);
  EXPECT_EQ(filter.trimmed(), 0);
}

TEST(TipFilter, LeavesAShortTipAlone) {
  Lengths lengths = NoisyLengths(30, 400.0, 0.0, 0.7, 4);
  *lengths[12] -= 20.0;  // the tip lost for a frame: nothing to restore it from.
  TipFilter filter({});
  EXPECT_EQ(Filter(lengths, filter), lengths);
}

TEST(TipFilter, TheThresholdFollowsTheVideosOwnNoise) {
  // 4 px of length noise: a 10 px excess is within 5 sigma and stays.
  Lengths lengths = NoisyLengths(60, 400.0, 0.0, 4.0, 5);
  lengths[30] = 0.5 * (*lengths[29] + *lengths[31]) + 10.0;
  TipFilter filter({});
  const Lengths out = Filter(lengths, filter);
  EXPECT_EQ(out[30], lengths[30]);
}

TEST(TipFilter, FramesWithoutACenterlineNeitherPredictNorGetCut) {
  Lengths lengths = NoisyLengths(20, 400.0, 0.0, 0.5, 6);
  lengths[9] = std::nullopt;
  *lengths[10] += 10.0;  // predicted by the pairs (8, 12) and (7, 13).
  TipFilter filter({});
  const Lengths out = Filter(lengths, filter);
  EXPECT_FALSE(out[9].has_value());
  ASSERT_TRUE(out[10].has_value());
  EXPECT_DOUBLE_EQ(*out[10], std::max(0.5 * (*lengths[8] + *lengths[12]), 0.5 * (*lengths[7] + *lengths[13])));
}

TEST(TipFilter, DisabledKeepsEveryLength) {
  Lengths lengths = NoisyLengths(20, 400.0, 0.0, 0.5, 7);
  *lengths[7] += 20.0;
  TipFilterOptions options;
  options.enabled = false;
  TipFilter filter(options);
  EXPECT_EQ(Filter(lengths, filter), lengths);
}

TEST(TipFilter, DecidesOnceItsLookAheadAndTheNoiseAreKnown) {
  // The first decision needs the deviations of kMinDeviations frames (the
  // first frame has no symmetric pair, so frames 1 .. kMinDeviations), the
  // last of which needs its own kLookahead successors.
  TipFilter filter({});
  const std::size_t first = TipFilter::kMinDeviations + TipFilter::kLookahead + 1;
  for (std::size_t f = 0; f < first - 1; ++f) {
    filter.Add(100.0);
    EXPECT_FALSE(filter.Decide(false).has_value()) << "after frame " << f;
  }
  filter.Add(100.0);
  EXPECT_EQ(DecidedLength(filter, false), 100.0);
  for (std::size_t f = 1; f + TipFilter::kLookahead < first; ++f) EXPECT_EQ(DecidedLength(filter, false), 100.0);
  EXPECT_FALSE(filter.Decide(false).has_value());
  for (int k = 0; k < TipFilter::kLookahead; ++k) EXPECT_EQ(DecidedLength(filter, true), 100.0);
  EXPECT_FALSE(filter.Decide(true).has_value());
}

TEST(TipFilter, FramesWithoutCenterlinesDoNotPileUp) {
  // The noise is never measured; decisions still come, at most
  // kMaxWaiting frames behind.
  TipFilter filter({});
  std::size_t decided = 0;
  for (int f = 0; f < 100; ++f) {
    filter.Add(std::nullopt);
    while (const auto decision = filter.Decide(false)) {
      EXPECT_FALSE(decision->length_px.has_value());
      ++decided;
    }
    EXPECT_LE(static_cast<std::size_t>(f + 1) - decided, TipFilter::kMaxWaiting + 1) << "after frame " << f;
  }
}

TEST(TipFilter, AShortVideoIsDecidedAtItsEnd) {
  TipFilter filter({});
  for (int f = 0; f < 3; ++f) filter.Add(100.0);
  EXPECT_FALSE(filter.Decide(false).has_value());
  for (int f = 0; f < 3; ++f) EXPECT_EQ(DecidedLength(filter, true), 100.0);
  EXPECT_FALSE(filter.Decide(true).has_value());
}

TEST(TipFilter, OptionErrorsNameTheField) {
  auto error = [](const TipFilterOptions& options) -> std::string {
    try {
      options.Check(OptionsCheck("tracking options").Member("tip_filter"));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  TipFilterOptions options;
  EXPECT_EQ(error(options), "");
  options.sigmas = 0;
  EXPECT_EQ(error(options), "tracking options: tip_filter.sigmas: must be > 0, got 0");
  options = {};
  options.floor_px = -1;
  EXPECT_EQ(error(options), "tracking options: tip_filter.floor_px: must be >= 0, got -1");
}

TEST(CutPolyline, CutsAtTheArcLengthAndKeepsThePointCount) {
  // A quarter circle of radius 100 px in 0.5 px steps (a tracked centerline
  // is dense and smooth): cut at 100 px of arc, i.e. at 1 rad.
  constexpr double kRadius = 100.0;
  std::vector<Eigen::Vector2d> arc;
  for (int i = 0; i <= 314; ++i) {
    const double a = 0.005 * i;
    arc.emplace_back(kRadius * std::sin(a), kRadius * (1 - std::cos(a)));
  }
  const std::vector<Eigen::Vector2d> cut = CutPolyline(arc, 100.0);
  ASSERT_EQ(cut.size(), arc.size());
  EXPECT_EQ(cut.front(), arc.front());
  EXPECT_LT((cut.back() - Eigen::Vector2d(kRadius * std::sin(1.0), kRadius * (1 - std::cos(1.0)))).norm(),
            1e-3);  // chords vs arc
  EXPECT_NEAR(PolylineLength(cut), 100.0, 1e-3);
  const double spacing = 100.0 / (cut.size() - 1);
  for (std::size_t i = 1; i < cut.size(); ++i) EXPECT_NEAR((cut[i] - cut[i - 1]).norm(), spacing, 1e-4);
}

TEST(CutPolyline, BeyondTheEndKeepsTheLine) {
  const std::vector<Eigen::Vector2d> line = {{0, 0}, {1, 0}, {2, 0}};
  EXPECT_EQ(CutPolyline(line, 5.0), line);
}

}  // namespace
}  // namespace octoarm::tracking
