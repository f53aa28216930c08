#include "tracking/tip_filter.h"

#include <algorithm>
#include <cmath>

#include "core/statistics.h"

namespace octoarm::tracking {

void TipFilterOptions::Check(const OptionsCheck& check) const {
  check.Positive("sigmas", sigmas).NonNegative("floor_px", floor_px);
}

void TipFilter::Add(std::optional<double> length_px) {
  lengths_.push_back(length_px);
  raw_.push_back(length_px);
  // The frame whose look-ahead is now complete: its deviation from the
  // nearest of its pairs' means. The nearest, so that a cut-worthy length
  // in one neighbour does not inflate the noise figure of the frames
  // beside it (the scale in Decide() undoes the bias of taking it).
  const long f = static_cast<long>(raw_.size()) - 1 - kLookahead;
  if (f < 0 || !raw_[f]) return;
  std::optional<double> deviation;
  for (long k = 1; k <= kLookahead; ++k) {
    if (f - k < 0 || !raw_[f - k] || !raw_[f + k]) continue;
    const double d = *raw_[f] - 0.5 * (*raw_[f - k] + *raw_[f + k]);
    if (!deviation || std::abs(d) < std::abs(*deviation)) deviation = d;
  }
  if (!deviation) return;
  deviations_.push_back(*deviation);
  if (deviations_.size() > kNoiseWindow) deviations_.pop_front();
}

std::optional<TipFilter::Decision> TipFilter::Decide(bool at_end) {
  if (next_ >= lengths_.size()) return std::nullopt;
  const std::size_t waiting = lengths_.size() - next_;
  if (!at_end &&
      (next_ + kLookahead >= lengths_.size() || (deviations_.size() < kMinDeviations && waiting <= kMaxWaiting))) {
    return std::nullopt;
  }
  const std::size_t f = next_++;
  const std::optional<double> length = lengths_[f];
  // Too few frames to know the noise: nothing is cut.
  if (!options_.enabled || !length || deviations_.size() < kMinDeviations) return Decision{length};
  auto at = [&](long k) { return k >= 0 && k < static_cast<long>(lengths_.size()) ? lengths_[k] : std::nullopt; };
  const long i = static_cast<long>(f);
  // Predictions that a steady lengthening or shortening does not bias: the
  // means of symmetric pairs. At least two, which share no frame: one
  // neighbour that lost its tip spoils one prediction, and a frame is cut
  // only when it exceeds all of them (so the first and last two frames,
  // and frames beside several without a centerline, are never cut).
  std::vector<double> predictions;
  for (long k = 1; k <= kLookahead; ++k) {
    if (at(i - k) && at(i + k)) predictions.push_back(0.5 * (*at(i - k) + *at(i + k)));
  }
  if (predictions.size() < 2) return Decision{length};
  // One length's noise from the deviations' robust spread (MAD about their median).
  const double sigma = MadSigma({deviations_.begin(), deviations_.end()}) / kNearestDeviationSpread;
  const double threshold = std::max(options_.floor_px, options_.sigmas * sigma * std::sqrt(1.5));
  const double cut_to = *std::max_element(predictions.begin(), predictions.end());
  if (*length - cut_to <= threshold) return Decision{length};
  lengths_[f] = cut_to;
  ++trimmed_;
  return Decision{cut_to};
}

}  // namespace octoarm::tracking
