#pragma once
// Tracking-internal: which colours are the arm's rather than the scene's,
// for the background estimate (tracking/background_model.h).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace octoarm::tracking {

// Colour histograms of the arm (accumulated where it was seen) and of the
// background (`image` where `skip` is 0), 4 bits per channel (6 for grey):
// Armlike() where the arm's normalised histogram is the larger. Histograms,
// not Gaussians: the arm is several colours (skin, pale suckers) and so is
// the scene (stones, sand); a Gaussian hands every colour far from both
// means to the wider model, which is the textured arm's, and a stone next
// to the base would be taken for arm. A colour never seen on the arm is
// not arm.
class ColourHistogram {
 public:
  explicit ColourHistogram(int channels)
      : channels_(std::min(channels, 3)),
        bits_(channels == 1 ? 6 : 4),
        counts_(std::size_t{1} << (bits_ * channels_), 0.0) {}
  std::size_t Bin(const std::uint8_t* pixel) const {
    std::size_t bin = 0;
    for (int c = 0; c < channels_; ++c) bin |= static_cast<std::size_t>(pixel[c] >> (8 - bits_)) << (bits_ * c);
    return bin;
  }
  void Add(const std::uint8_t* pixel) {
    counts_[Bin(pixel)] += 1;
    total_ += 1;
  }
  // Whole counts: the sum does not depend on the order of addition.
  void Add(const ColourHistogram& other) {
    for (std::size_t bin = 0; bin < counts_.size(); ++bin) counts_[bin] += other.counts_[bin];
    total_ += other.total_;
  }
  double Frequency(std::size_t bin) const { return total_ > 0 ? counts_[bin] / total_ : 0.0; }
  std::size_t bins() const { return counts_.size(); }
  bool empty() const { return total_ == 0; }

 private:
  int channels_, bits_;
  std::vector<double> counts_;
  double total_ = 0;
};

// The arm's binning and, per bin, whether its colour is more the arm's.
struct ColourModels {
  ColourHistogram arm;
  std::vector<char> armlike;
  bool Armlike(const std::uint8_t* pixel) const { return armlike[arm.Bin(pixel)]; }
};

// The models of `arm` and of the scene: `image` where `skip` is 0.
ColourModels FitColourModels(const ColourHistogram& arm, const cv::Mat& image, const cv::Mat& skip);

// 255 where the colour of `image` is more the arm's than the background's.
cv::Mat ArmlikePixels(const ColourModels& models, const cv::Mat& image);

}  // namespace octoarm::tracking
