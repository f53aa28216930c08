#include "tracking/segmenter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "tracking/video_source.h"

namespace octoarm::tracking {
namespace {

// A component smaller than a disc of radius 3 px cannot be thinned into a path.
constexpr double kMinArmAreaPx = 28.0;
// Grid step [px] of the pixels that estimate a frame's brightness gain.
constexpr int kGainGridPx = 4;
// Margin [px] around the component's bounding box kept for the later stages.
constexpr int kRoiMarginPx = 3;

// Grid points kGainGridPx / 2 + i * kGainGridPx within `extent` pixels.
int GridCount(int extent) { return extent > kGainGridPx / 2 ? (extent - kGainGridPx / 2 - 1) / kGainGridPx + 1 : 0; }

// Motion in the samples: a grid pixel moved when a sample leaves its temporal
// median by more than this many noise sigmas, and by at least the level
// [grey levels]; the samples move when this many grid pixels did (and at
// least this fraction of the grid).
constexpr double kMotionNoiseSigmas = 6.0;
constexpr double kMinMotionLevel = 12.0;
constexpr std::ptrdiff_t kMinMovedGridPixels = 8;
constexpr double kMinMovedFraction = 0.0005;
// The base stands out of an estimated background when the median of the
// difference over the disc of this radius [px] at the base exceeds the
// scene's noise by at least this many grey levels (and noise_sigmas sigmas).
constexpr double kBaseDiscPx = 2.0;
constexpr double kMinBaseContrast = 4.0;

// The per-frame colour model's seeds. Definite arm: discs of this radius [px]
// at the base and at each mark (the arm is wider than 2 x 2 px there).
constexpr int kSeedRadiusPx = 2;
// Definite scene: a strip of this width [px] along the image border, except
// within this fraction of the image diagonal of the base (the arm enters the
// image there) and within kSeedClearPx of a mark.
constexpr int kBorderStripPx = 2;
constexpr double kBorderClearFraction = 0.1;
constexpr double kSeedClearPx = 12.0;
// The mask's smoothed image is 0 outside the arm and 255 inside; its edge,
// where the extractor places it, is half way.
constexpr double kMaskEdgeLevel = 127.5;

// Median of the ratio frame / background over a sparse grid: the arm covers
// a small part of the image, so the median follows the illumination only.
double BrightnessGain(const cv::Mat& frame, const cv::Mat& background) {
  std::vector<float> ratios;
  ratios.reserve((frame.rows / kGainGridPx + 1) * (frame.cols / kGainGridPx + 1));
  const int channels = frame.channels();
  for (int y = kGainGridPx / 2; y < frame.rows; y += kGainGridPx) {
    const std::uint8_t* f = frame.ptr<std::uint8_t>(y);
    const std::uint8_t* b = background.ptr<std::uint8_t>(y);
    for (int x = kGainGridPx / 2; x < frame.cols; x += kGainGridPx) {
      int sf = 0, sb = 0;
      for (int c = 0; c < channels; ++c) {
        sf += f[x * channels + c];
        sb += b[x * channels + c];
      }
      // Very dark pixels carry no brightness information.
      if (sb >= 8 * channels) ratios.push_back(static_cast<float>(sf) / static_cast<float>(sb));
    }
  }
  if (ratios.empty()) return 1.0;
  auto middle = ratios.begin() + ratios.size() / 2;
  std::nth_element(ratios.begin(), middle, ratios.end());
  return *middle;
}

// max over channels of |frame - gain * background|: each channel's difference
// is proportional to the arm's coverage of a pixel, so the maximum is too
// (anti-aliased edges stay linear), and no channel's contrast is averaged away.
// Vectorised cv:: operations; the scratch planes are per thread and reused.
cv::Mat Difference(const cv::Mat& frame, const cv::Mat& background, double gain) {
  thread_local cv::Mat scaled, absolute;
  thread_local std::vector<cv::Mat> planes;
  const cv::Mat* reference = &background;
  if (gain != 1.0) {
    background.convertTo(scaled, -1, gain);
    reference = &scaled;
  }
  cv::Mat out;
  if (frame.channels() == 1) {
    cv::absdiff(frame, *reference, out);
    return out;
  }
  cv::absdiff(frame, *reference, absolute);
  cv::split(absolute, planes);
  cv::max(planes[0], planes[1], out);
  for (std::size_t c = 2; c < planes.size(); ++c) cv::max(out, planes[c], out);
  return out;
}

std::vector<double> Histogram(const cv::Mat& image) {
  std::vector<double> histogram(256, 0.0);
  std::vector<std::uint32_t> counts(256, 0);
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) ++counts[row[x]];
  }
  for (int i = 0; i < 256; ++i) histogram[i] = counts[i];
  return histogram;
}

// The per-frame threshold: Otsu splits the difference histogram into
// background and arm; the threshold is Otsu's, or lower when the background
// class is tight: `noise_sigmas` of its standard deviations above its mean.
// A low threshold keeps the thin, low-contrast tip; the centre of a chord
// across the arm is unbiased by the level anyway (both edges move alike).
double ChooseThreshold(const cv::Mat& difference, double noise_sigmas) {
  const std::vector<double> histogram = Histogram(difference);
  const int otsu = OtsuThreshold(histogram);
  double weight = 0, sum = 0, sum2 = 0;
  for (int i = 0; i <= otsu; ++i) {
    weight += histogram[i];
    sum += i * histogram[i];
    sum2 += static_cast<double>(i) * i * histogram[i];
  }
  if (weight == 0) return std::max(1, otsu);
  const double mean = sum / weight;
  const double sigma = std::sqrt(std::max(0.0, sum2 / weight - mean * mean));
  return std::max(1.0, std::min<double>(otsu, mean + noise_sigmas * std::max(sigma, 0.5)));
}

cv::Mat SmoothedDifference(const cv::Mat& frame, const cv::Mat& background, double gain, int blur_px) {
  cv::Mat difference = Difference(frame, background, gain);
  if (blur_px > 1) cv::GaussianBlur(difference, difference, cv::Size(blur_px, blur_px), 0);
  return difference;
}

cv::Mat CleanMask(const cv::Mat& difference, double threshold) {
  cv::Mat binary;
  cv::threshold(difference, binary, threshold, 255, cv::THRESH_BINARY);
  // Closing with a 3x3 cross bridges one-pixel cracks. No opening: it would
  // cut the tip (under 3 px wide), and specks off the arm are dropped anyway
  // when the component at the base is chosen.
  static const cv::Mat cross = cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3));
  cv::morphologyEx(binary, binary, cv::MORPH_CLOSE, cross);
  return binary;
}

// The comparators (a < b: the smaller value to a) of Batcher's odd-even
// merge sort of `n` values. Padded to a power of two, with the comparators
// that touch a padding wire dropped (padding sorts last, as +infinity).
std::vector<std::pair<int, int>> SortingNetwork(int n) {
  int size = 1;
  while (size < n) size <<= 1;
  std::vector<std::pair<int, int>> network;
  for (int p = 1; p < size; p <<= 1) {
    for (int k = p; k >= 1; k >>= 1) {
      for (int j = k % p; j + k < size; j += 2 * k) {
        for (int i = 0; i < std::min(k, size - j - k); ++i) {
          if ((i + j) / (2 * p) == (i + j + k) / (2 * p) && i + j + k < n) network.emplace_back(i + j, i + j + k);
        }
      }
    }
  }
  return network;
}

// The comparators of `network` on which the value sorted to `wire` depends.
std::vector<std::pair<int, int>> SelectionNetwork(const std::vector<std::pair<int, int>>& network, int n, int wire) {
  std::vector<char> needed(n, 0);
  needed[wire] = 1;
  std::vector<std::pair<int, int>> selection;
  for (auto it = network.rbegin(); it != network.rend(); ++it) {
    if (!needed[it->first] && !needed[it->second]) continue;
    needed[it->first] = needed[it->second] = 1;
    selection.push_back(*it);
  }
  std::reverse(selection.begin(), selection.end());
  return selection;
}

// Pixels that go through the networks together.
constexpr int kNetworkBlock = 64;

// Applies `network` to `values` (row k, kNetworkBlock long: wire k, one column per pixel).
void ApplyNetwork(const std::vector<std::pair<int, int>>& network, std::int16_t* values) {
  for (const auto& [a, b] : network) {
    std::int16_t* __restrict low = values + a * kNetworkBlock;
    std::int16_t* __restrict high = values + b * kNetworkBlock;
    for (int x = 0; x < kNetworkBlock; ++x) {
      const std::int16_t u = low[x], v = high[x];
      low[x] = u < v ? u : v;
      high[x] = u < v ? v : u;
    }
  }
}

// The temporal noise of the samples: 1.4826 x the median over a sparse grid
// of each pixel's median absolute deviation over time, on the sum of the
// channels. Most pixels show the background, so this is the sensor noise
// (plus what brightness normalisation left of the flicker).
double TemporalNoise(const std::vector<cv::Mat>& frames) {
  const int channels = frames.front().channels();
  const int grid_rows = GridCount(frames.front().rows), grid_cols = GridCount(frames.front().cols);
  std::vector<double> deviations(static_cast<std::size_t>(grid_rows) * grid_cols);
  const int n = static_cast<int>(frames.size());
  const std::vector<std::pair<int, int>> median = SelectionNetwork(SortingNetwork(n), n, n / 2);
  // Grid rows in parallel, blocks of grid points through the median's network.
  cv::parallel_for_(cv::Range(0, grid_rows), [&](const cv::Range& range) {
    std::vector<std::int16_t> sums(n * kNetworkBlock), values(n * kNetworkBlock);
    std::array<std::int16_t, kNetworkBlock> middle;
    for (int row = range.start; row < range.end; ++row) {
      const int y = kGainGridPx / 2 + row * kGainGridPx;
      for (int col0 = 0; col0 < grid_cols; col0 += kNetworkBlock) {
        for (int k = 0; k < n; ++k) {
          const std::uint8_t* r = frames[k].ptr<std::uint8_t>(y);
          for (int q = 0; q < kNetworkBlock; ++q) {
            const int x = kGainGridPx / 2 + std::min(col0 + q, grid_cols - 1) * kGainGridPx;
            int sum = 0;
            for (int c = 0; c < channels; ++c) sum += r[x * channels + c];
            sums[k * kNetworkBlock + q] = static_cast<std::int16_t>(sum);
          }
        }
        values = sums;
        ApplyNetwork(median, values.data());
        std::copy_n(values.begin() + (n / 2) * kNetworkBlock, kNetworkBlock, middle.begin());
        for (int k = 0; k < n; ++k) {
          for (int q = 0; q < kNetworkBlock; ++q) {
            const int d = sums[k * kNetworkBlock + q] - middle[q];
            values[k * kNetworkBlock + q] = static_cast<std::int16_t>(d < 0 ? -d : d);
          }
        }
        ApplyNetwork(median, values.data());
        for (int q = 0; q < kNetworkBlock && col0 + q < grid_cols; ++q)
          deviations[static_cast<std::size_t>(row) * grid_cols + col0 + q] = values[(n / 2) * kNetworkBlock + q];
      }
    }
  });
  if (deviations.empty()) return 0.0;
  std::nth_element(deviations.begin(), deviations.begin() + deviations.size() / 2, deviations.end());
  return 1.4826 * deviations[deviations.size() / 2];
}

// Per pixel, the background from `frames` (skipping pixels where
// `exclude[k]` is set, when given): the per-channel median of the samples in
// the densest brightness window of half-width `window` (on the sum of the
// channels). The background holds still, so its samples agree within the
// noise; an arm lying over the pixel in many samples moves and changes, so
// its samples spread. Where the arm covers a pixel in most samples a plain
// median would take the arm's colour (a ghost); the densest window does
// not, unless the arm held still there. `known` counts the samples used.
//
// `previous` and `exclude_any` (both or neither): the result of a call
// without `exclude`, and the union of `exclude`; pixels no sample excludes
// are copied from `previous` (the same result, not recomputed).
//
// The window is the range [s, s + 2 x window] of brightness sums, s a
// sample's, holding the most samples (ties: the lowest s). Blocks of pixels
// go through sorting networks together (the same comparisons for every
// pixel, so they vectorise): the sums are sorted to find the window; each
// channel's median is the middle wire of a network over all samples, the
// ones outside the window replaced by as many values below and above every
// value as leave the window's median (the upper one for an even count) in
// the middle.
cv::Mat PixelBackground(const std::vector<cv::Mat>& frames, const std::vector<cv::Mat>* exclude, double window,
                        cv::Mat* known, const cv::Mat* previous = nullptr, const cv::Mat* exclude_any = nullptr) {
  const cv::Mat& first = frames.front();
  const int channels = first.channels();
  const int n = static_cast<int>(frames.size());
  CV_Assert(n < 16384);
  cv::Mat out = previous ? previous->clone() : cv::Mat(first.size(), first.type(), cv::Scalar::all(0));
  if (known) *known = cv::Mat(first.size(), CV_32S, cv::Scalar(n));
  constexpr std::int16_t kAbsent = INT16_MAX;       // an excluded sample's sum: sorts last.
  constexpr std::int16_t kBelow = 0, kAbove = 257;  // channel values are stored + 1.
  constexpr std::int16_t kMember = -1;
  const int width = window > 0 ? static_cast<int>(std::min(2 * window, 32767.0)) : 32767;
  const std::vector<std::pair<int, int>> sort = SortingNetwork(n);
  const std::vector<std::pair<int, int>> median = SelectionNetwork(sort, n, n / 2);
  constexpr int kBlock = kNetworkBlock;
  const auto width16 = static_cast<std::int16_t>(width);
  // Rows in parallel (each pixel is independent; the result does not depend on the split).
  cv::parallel_for_(cv::Range(0, first.rows), [&](const cv::Range& range) {
    std::vector<std::int16_t> sums(n * kBlock), sorted(n * kBlock), values(n * kBlock), padding(n * kBlock);
    alignas(16) std::array<std::int16_t, kBlock> count, best, low_left, in_window;
    std::array<int, kBlock> columns;
    std::vector<const std::uint8_t*> rows(n), excluded(n);
    for (int y = range.start; y < range.end; ++y) {
      std::uint8_t* o = out.ptr<std::uint8_t>(y);
      const std::uint8_t* any = exclude_any ? exclude_any->ptr<std::uint8_t>(y) : nullptr;
      for (int k = 0; k < n; ++k) {
        rows[k] = frames[k].ptr<std::uint8_t>(y);
        excluded[k] = exclude ? (*exclude)[k].ptr<std::uint8_t>(y) : nullptr;
      }
      for (int x = 0; x < first.cols;) {
        // The block: the next pixels to compute, the last repeated to fill it.
        int m = 0;
        for (; x < first.cols && m < kBlock; ++x) {
          if (!any || any[x]) columns[m++] = x;
        }
        if (m == 0) continue;
        for (int q = m; q < kBlock; ++q) columns[q] = columns[m - 1];
        for (int k = 0; k < n; ++k) {
          std::int16_t* s = sums.data() + k * kBlock;
          for (int q = 0; q < kBlock; ++q) {
            const int x_q = columns[q];
            if (excluded[k] && excluded[k][x_q]) {
              s[q] = kAbsent;
              continue;
            }
            const std::uint8_t* v = rows[k] + x_q * channels;
            int sum = 0;
            for (int c = 0; c < channels; ++c) sum += v[c];
            s[q] = static_cast<std::int16_t>(sum);
          }
        }
        std::copy(sums.begin(), sums.end(), sorted.begin());
        ApplyNetwork(sort, sorted.data());
        // The densest window: per start i, the samples from i within `width`.
        count.fill(0);
        best.fill(0);
        for (int i = 0; i < n; ++i) {
          const std::int16_t* __restrict s_i = sorted.data() + i * kBlock;
          in_window.fill(0);
          for (int k = i; k < n; ++k) {
            const std::int16_t* __restrict s_k = sorted.data() + k * kBlock;
            for (int q = 0; q < kBlock; ++q) {
              const auto d = static_cast<std::int16_t>(s_k[q] - s_i[q]);
              in_window[q] = static_cast<std::int16_t>(in_window[q] + (d <= width16 ? 1 : 0));
            }
          }
          for (int q = 0; q < kBlock; ++q) {
            const bool better = (s_i[q] != kAbsent) & (in_window[q] > count[q]);
            count[q] = better ? in_window[q] : count[q];
            best[q] = better ? s_i[q] : best[q];
          }
        }
        if (known) {
          for (int q = 0; q < m; ++q) {
            int present = 0;
            for (int k = 0; k < n; ++k) present += sums[k * kBlock + q] != kAbsent;
            known->at<int>(y, columns[q]) = present;
          }
        }
        // Per sample: in the window (kMember), else the padding that keeps
        // the window's median on the middle wire.
        for (int q = 0; q < kBlock; ++q) low_left[q] = static_cast<std::int16_t>(n / 2 - count[q] / 2);
        for (int k = 0; k < n; ++k) {
          const std::int16_t* __restrict s = sums.data() + k * kBlock;
          std::int16_t* __restrict p = padding.data() + k * kBlock;
          for (int q = 0; q < kBlock; ++q) {
            const bool member = (s[q] != kAbsent) & (s[q] >= best[q]) & (s[q] - best[q] <= width16);
            const bool below = !member & (low_left[q] > 0);
            low_left[q] = static_cast<std::int16_t>(low_left[q] - (below ? 1 : 0));
            p[q] = member ? kMember : below ? kBelow : kAbove;
          }
        }
        for (int c = 0; c < channels; ++c) {
          for (int k = 0; k < n; ++k) {
            const std::uint8_t* row = rows[k] + c;
            std::int16_t* v = values.data() + k * kBlock;
            for (int q = 0; q < kBlock; ++q) v[q] = row[columns[q] * channels];
          }
          for (int j = 0; j < n * kBlock; ++j) values[j] = padding[j] == kMember ? values[j] + 1 : padding[j];
          ApplyNetwork(median, values.data());
          const std::int16_t* middle = values.data() + (n / 2) * kBlock;
          for (int q = 0; q < m; ++q) {
            if (count[q] > 0) o[columns[q] * channels + c] = static_cast<std::uint8_t>(middle[q] - 1);
          }
        }
      }
    }
  });
  return out;
}

// Fills the pixels of `image` where `unknown` is set from the known pixels
// around them, ring by ring inwards: each pass gives the unknown pixels next
// to known ones the mean of their known 3x3 neighbours.
void FillUnknown(cv::Mat& full_image, const cv::Mat& full_unknown) {
  if (cv::countNonZero(full_unknown) == 0) return;
  if (cv::countNonZero(full_unknown) == static_cast<int>(full_unknown.total())) return;  // nothing to fill from.
  // Only the unknown pixels' bounding box and its 1-px ring take part: each
  // pass reads the 3x3 neighbours of unknown pixels only. The views keep the
  // image's own border (reflected) where the box meets it.
  cv::Rect box = cv::boundingRect(full_unknown);
  box = cv::Rect(box.x - 1, box.y - 1, box.width + 2, box.height + 2) &
        cv::Rect(0, 0, full_unknown.cols, full_unknown.rows);
  cv::Mat image = full_image(box);
  const cv::Mat unknown = full_unknown(box).clone();
  cv::Mat weight;
  cv::Mat known = unknown == 0;
  known.convertTo(weight, CV_32F, 1.0 / 255.0);
  cv::Mat value;
  image.convertTo(value, CV_32F);
  std::vector<cv::Mat> planes;
  cv::split(value, planes);
  for (cv::Mat& plane : planes) plane = plane.mul(weight);
  cv::Mat remaining = unknown.clone();
  while (cv::countNonZero(remaining) > 0) {
    cv::Mat weight_sum;
    cv::boxFilter(weight, weight_sum, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false);
    const cv::Mat ready = (weight_sum > 0.5f) & remaining;
    for (cv::Mat& plane : planes) {
      cv::Mat sum;
      cv::boxFilter(plane, sum, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false);
      cv::Mat mean = sum / cv::max(weight_sum, 1e-6f);
      mean.copyTo(plane, ready);
    }
    weight.setTo(1.0f, ready);
    remaining.setTo(0, ready);
  }
  cv::merge(planes, value);
  value.convertTo(image, image.type());
}

// The label of the component with a pixel nearest to `base` within `radius`; 0: none.
int LabelNearBase(const cv::Mat& labels, const Eigen::Vector2d& base, double radius) {
  const int x0 = std::max(0, static_cast<int>(std::floor(base.x() - radius)));
  const int x1 = std::min(labels.cols - 1, static_cast<int>(std::ceil(base.x() + radius)));
  const int y0 = std::max(0, static_cast<int>(std::floor(base.y() - radius)));
  const int y1 = std::min(labels.rows - 1, static_cast<int>(std::ceil(base.y() + radius)));
  int best = 0;
  double best_d2 = radius * radius;
  for (int y = y0; y <= y1; ++y) {
    const int* row = labels.ptr<int>(y);
    for (int x = x0; x <= x1; ++x) {
      if (row[x] == 0) continue;
      const double d2 = (x - base.x()) * (x - base.x()) + (y - base.y()) * (y - base.y());
      if (d2 <= best_d2) {
        best_d2 = d2;
        best = row[x];
      }
    }
  }
  return best;
}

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

ColourModels FitColourModels(const ColourHistogram& arm, const cv::Mat& image, const cv::Mat& skip) {
  const int channels = image.channels();
  ColourHistogram background(channels);
  CV_Assert(background.bins() == arm.bins());
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* v = image.ptr<std::uint8_t>(y);
    const std::uint8_t* k = skip.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (!k[x]) background.Add(v + x * channels);
    }
  }
  ColourModels models{arm, std::vector<char>(arm.bins())};
  for (std::size_t bin = 0; bin < arm.bins(); ++bin)
    models.armlike[bin] = arm.Frequency(bin) > background.Frequency(bin);
  return models;
}

// Grows the arm's masks over its soft edges.
const cv::Mat& GrowKernel() {
  static const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  return kernel;
}

// 255 where the colour of `image` is more the arm's than the background's.
cv::Mat ArmlikePixels(const ColourModels& models, const cv::Mat& image) {
  const int channels = image.channels();
  cv::Mat armlike(image.size(), CV_8U);
  for (int y = 0; y < image.rows; ++y) {
    const std::uint8_t* v = image.ptr<std::uint8_t>(y);
    std::uint8_t* a = armlike.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) a[x] = models.Armlike(v + x * channels) ? 255 : 0;
  }
  return armlike;
}

// Every sample scaled to the median brightness of the samples (flicker).
std::vector<cv::Mat> NormalizeBrightness(const std::vector<cv::Mat>& samples) {
  std::vector<double> levels;
  for (const cv::Mat& frame : samples) {
    const cv::Scalar mean = cv::mean(frame);
    levels.push_back(mean[0] + mean[1] + mean[2]);
  }
  std::vector<double> sorted = levels;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double reference = sorted[sorted.size() / 2];
  std::vector<cv::Mat> normalized(samples.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(samples.size())), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k)
      samples[k].convertTo(normalized[k], -1, reference / std::max(1e-6, levels[k]));
  });
  return normalized;
}

// Where the arm is seen in each sample against `first` (dilated for its
// soft edges); the colours of its inside (eroded) go to `arm_colours`.
std::vector<cv::Mat> ArmInSamples(const std::vector<cv::Mat>& normalized, const cv::Mat& first,
                                  const SegmenterOptions& options, ColourHistogram& arm_colours) {
  const int channels = first.channels();
  std::vector<cv::Mat> arm(normalized.size());
  std::vector<ColourHistogram> colours(normalized.size(), ColourHistogram(channels));
  // Samples in parallel (each is independent).
  cv::parallel_for_(cv::Range(0, static_cast<int>(normalized.size())), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) {
      const cv::Mat difference = SmoothedDifference(normalized[k], first, 1.0, options.blur_px);
      const double t = ChooseThreshold(difference, options.noise_sigmas);
      const cv::Mat mask = CleanMask(difference, t);
      cv::Mat core;
      cv::erode(mask, core, GrowKernel());
      for (int y = 0; y < core.rows; ++y) {
        const std::uint8_t* m = core.ptr<std::uint8_t>(y);
        const std::uint8_t* v = normalized[k].ptr<std::uint8_t>(y);
        for (int x = 0; x < core.cols; ++x) {
          if (!m[x]) continue;
          colours[k].Add(v + x * channels);
        }
      }
      cv::dilate(mask, arm[k], GrowKernel());
    }
  });
  for (const ColourHistogram& c : colours) arm_colours.Add(c);
  return arm;
}

// Per sample, the pixels to leave out of the background: where the arm was
// seen, and regions of the arm's colour; `exclude_any` is their union. And
// in `uncovered`, the pixels to leave out where the arm usually lies: all
// but those that differ from the first median (seen) without the arm's
// colour (regions not grown).
std::vector<cv::Mat> SeenOrArmColoured(const std::vector<cv::Mat>& normalized, const std::vector<cv::Mat>& arm,
                                       const ColourModels& models, cv::Mat& exclude_any,
                                       std::vector<cv::Mat>& uncovered) {
  std::vector<cv::Mat> exclude(normalized.size());
  uncovered.assign(normalized.size(), cv::Mat());
  exclude_any = cv::Mat::zeros(normalized.front().size(), CV_8U);
  cv::parallel_for_(cv::Range(0, static_cast<int>(normalized.size())), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) {
      cv::Mat armlike = ArmlikePixels(models, normalized[k]);
      // Colour alone is noisy pixel by pixel: an opening keeps arm-sized regions only.
      cv::morphologyEx(armlike, armlike, cv::MORPH_OPEN, GrowKernel());
      uncovered[k] = armlike | ~arm[k];
      cv::dilate(armlike, armlike, GrowKernel());
      exclude[k] = arm[k] | armlike;
    }
  });
  for (const cv::Mat& e : exclude) exclude_any |= e;
  return exclude;
}

// Adds to `unknown` the pixels of `background` that show the arm itself:
// classified as arm rather than background by the two colour histograms
// (the arm's from where it was seen, the background's from the rest), and
// connected to the base.
void AddArmAtTheBase(const cv::Mat& background, const ColourHistogram& arm_colours, const Eigen::Vector2d& base_px,
                     double base_search_fraction, cv::Mat& unknown) {
  cv::Mat armlike = ArmlikePixels(FitColourModels(arm_colours, background, unknown), background);
  armlike |= unknown;
  cv::Mat labels;
  cv::connectedComponents(armlike, labels, 8, CV_32S);
  const double radius = base_search_fraction * std::hypot(background.cols, background.rows);
  const int label = LabelNearBase(labels, base_px, radius);
  if (label > 0) unknown |= labels == label;
}

// ------------------------------------------------------------ whether the samples give the empty scene

// Whether anything moves in the (brightness-normalised) samples: some pixels
// of a sparse grid leave their temporal median by more than the noise
// allows, in the channel that changes most. The noise is measured the same
// way (the median over the grid of each pixel's median deviation), so a
// clip whose only change is sensor noise or flicker does not move.
bool SomethingMoves(const std::vector<cv::Mat>& normalized) {
  const cv::Mat& first = normalized.front();
  const int channels = first.channels();
  const std::size_t n = normalized.size();
  const int grid_rows = GridCount(first.rows), grid_cols = GridCount(first.cols);
  std::vector<double> typical(static_cast<std::size_t>(grid_rows) * grid_cols), largest(typical.size());
  const std::vector<std::pair<int, int>> median =
      SelectionNetwork(SortingNetwork(static_cast<int>(n)), static_cast<int>(n), static_cast<int>(n / 2));
  // Grid rows in parallel, blocks of grid points through the median's network.
  cv::parallel_for_(cv::Range(0, grid_rows), [&](const cv::Range& range) {
    std::vector<std::int16_t> values(n * kNetworkBlock), sorted(n * kNetworkBlock), deviation(n * kNetworkBlock);
    for (int row = range.start; row < range.end; ++row) {
      const int y = kGainGridPx / 2 + row * kGainGridPx;
      for (int col0 = 0; col0 < grid_cols; col0 += kNetworkBlock) {
        std::fill(deviation.begin(), deviation.end(), std::int16_t{0});
        for (int c = 0; c < channels; ++c) {
          for (std::size_t k = 0; k < n; ++k) {
            const std::uint8_t* r = normalized[k].ptr<std::uint8_t>(y);
            for (int q = 0; q < kNetworkBlock; ++q) {
              const int x = kGainGridPx / 2 + std::min(col0 + q, grid_cols - 1) * kGainGridPx;
              values[k * kNetworkBlock + q] = r[x * channels + c];
            }
          }
          sorted = values;
          ApplyNetwork(median, sorted.data());
          const std::int16_t* middle = sorted.data() + (n / 2) * kNetworkBlock;
          for (std::size_t j = 0; j < n * kNetworkBlock; ++j) {
            const int d = values[j] - middle[j % kNetworkBlock];
            deviation[j] = std::max<std::int16_t>(deviation[j], static_cast<std::int16_t>(d < 0 ? -d : d));
          }
        }
        for (int q = 0; q < kNetworkBlock && col0 + q < grid_cols; ++q) {
          std::int16_t most = 0;
          for (std::size_t k = 0; k < n; ++k) most = std::max(most, deviation[k * kNetworkBlock + q]);
          largest[static_cast<std::size_t>(row) * grid_cols + col0 + q] = most;
        }
        ApplyNetwork(median, deviation.data());
        for (int q = 0; q < kNetworkBlock && col0 + q < grid_cols; ++q)
          typical[static_cast<std::size_t>(row) * grid_cols + col0 + q] = deviation[(n / 2) * kNetworkBlock + q];
      }
    }
  });
  if (typical.empty()) return false;
  std::nth_element(typical.begin(), typical.begin() + typical.size() / 2, typical.end());
  const double noise = 1.4826 * typical[typical.size() / 2];
  // Far out of the noise (several sigmas beyond the largest of the samples'
  // deviations that noise gives), and more than compression jitter.
  const double level = std::max(kMinMotionLevel, kMotionNoiseSigmas * noise);
  const auto moved = std::count_if(largest.begin(), largest.end(), [&](double d) { return d > level; });
  return moved >=
         std::max<std::ptrdiff_t>(kMinMovedGridPixels, static_cast<std::ptrdiff_t>(kMinMovedFraction * largest.size()));
}

// The median of `image` over the disc of `radius` around `centre` (clipped to the image).
double MedianInDisc(const cv::Mat& image, const Eigen::Vector2d& centre, double radius) {
  std::vector<std::uint8_t> values;
  const int x0 = std::max(0, static_cast<int>(std::floor(centre.x() - radius)));
  const int x1 = std::min(image.cols - 1, static_cast<int>(std::ceil(centre.x() + radius)));
  const int y0 = std::max(0, static_cast<int>(std::floor(centre.y() - radius)));
  const int y1 = std::min(image.rows - 1, static_cast<int>(std::ceil(centre.y() + radius)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (std::hypot(x - centre.x(), y - centre.y()) <= radius) values.push_back(image.at<std::uint8_t>(y, x));
    }
  }
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// Whether the difference image at the base of one sample stands out of the
// scene's noise (below); `grid` is scratch.
bool BaseStandsOutOf(const cv::Mat& frame, const cv::Mat& background, const Eigen::Vector2d& base_px,
                     const SegmenterOptions& options, std::vector<float>& grid) {
  const double gain = options.normalize_illumination ? BrightnessGain(frame, background) : 1.0;
  const cv::Mat difference = SmoothedDifference(frame, background, gain, options.blur_px);
  grid.clear();
  for (int y = kGainGridPx / 2; y < difference.rows; y += kGainGridPx) {
    for (int x = kGainGridPx / 2; x < difference.cols; x += kGainGridPx)
      grid.push_back(difference.at<std::uint8_t>(y, x));
  }
  std::nth_element(grid.begin(), grid.begin() + grid.size() / 2, grid.end());
  const double median = grid[grid.size() / 2];
  for (float& v : grid) v = std::abs(v - static_cast<float>(median));
  std::nth_element(grid.begin(), grid.begin() + grid.size() / 2, grid.end());
  const double sigma = std::max(0.5, 1.4826 * grid[grid.size() / 2]);
  const double contrast = MedianInDisc(difference, base_px, kBaseDiscPx);
  return contrast > median + std::max(kMinBaseContrast, options.noise_sigmas * sigma);
}

// Whether the arm at its base stands out of `background` in most samples:
// the difference image (as Segment computes it) at the base is above the
// scene's noise, `noise_sigmas` robust sigmas of the difference over a
// sparse grid above its median. An estimate that kept the arm (it held
// still at the base) differs from the frames there by noise only. The first
// sample (the range's first frame) counts on its own: `base_px` is the base
// there, while a base that moves leaves it in later samples.
bool BaseStandsOut(const cv::Mat& background, const std::vector<cv::Mat>& samples, const Eigen::Vector2d& base_px,
                   const SegmenterOptions& options) {
  std::vector<char> stands_out(samples.size(), 0);
  cv::parallel_for_(cv::Range(0, static_cast<int>(samples.size())), [&](const cv::Range& range) {
    std::vector<float> grid;
    for (int k = range.start; k < range.end; ++k)
      stands_out[k] = BaseStandsOutOf(samples[k], background, base_px, options, grid);
  });
  const auto standing_out = std::count(stands_out.begin(), stands_out.end(), 1);
  return stands_out.front() || 2 * standing_out > static_cast<std::ptrdiff_t>(samples.size());
}

// ------------------------------------------------------------ the per-frame colour model

// Definite foreground: a disc of `radius` around `centre` (the arm is at
// least that wide there); pixels already definite background stay so.
void SeedForeground(cv::Mat& mask, const Eigen::Vector2d& centre, int radius) {
  cv::circle(mask, cv::Point(static_cast<int>(std::lround(centre.x())), static_cast<int>(std::lround(centre.y()))),
             radius, cv::Scalar(cv::GC_FGD), cv::FILLED, cv::LINE_8);
}

}  // namespace

void SegmenterOptions::Check(const OptionsCheck& check) const {
  check.AtLeast("background_samples", background_samples, 3)
      .Require(blur_px >= 1 && blur_px % 2 == 1, "blur_px", blur_px, "odd and >= 1")
      .Positive("noise_sigmas", noise_sigmas)
      .Require(base_search_fraction > 0 && base_search_fraction <= 1, "base_search_fraction", base_search_fraction,
               "in (0, 1]")
      .AtLeast("colour_model_iterations", colour_model_iterations, 1);
}

int OtsuThreshold(const std::vector<double>& histogram) {
  double total = 0, sum = 0;
  for (int i = 0; i < 256; ++i) {
    total += histogram[i];
    sum += i * histogram[i];
  }
  double weight_low = 0, sum_low = 0, best = -1;
  int threshold = 0;
  for (int t = 0; t < 255; ++t) {
    weight_low += histogram[t];
    sum_low += t * histogram[t];
    const double weight_high = total - weight_low;
    if (weight_low == 0 || weight_high == 0) continue;
    const double mean_low = sum_low / weight_low, mean_high = (sum - sum_low) / weight_high;
    const double between = weight_low * weight_high * (mean_low - mean_high) * (mean_low - mean_high);
    if (between > best) {
      best = between;
      threshold = t;
    }
  }
  return threshold;
}

cv::Mat LoadBackgroundImage(const std::string& path, cv::Size frame_size, int channels) {
  cv::Mat image = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  if (image.empty()) throw InputError(path, "cannot read the background image");
  image = ToWorkingImage(image);
  if (image.size() != frame_size) {
    throw InputError(path, "the background is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                               " px, the video " + std::to_string(frame_size.width) + "x" +
                               std::to_string(frame_size.height));
  }
  if (image.channels() != channels) cv::cvtColor(image, image, channels == 1 ? cv::COLOR_BGR2GRAY : cv::COLOR_GRAY2BGR);
  return image;
}

cv::Mat EstimateBackground(const std::vector<cv::Mat>& samples, const Eigen::Vector2d& base_px,
                           const SegmenterOptions& options) {
  CV_Assert(!samples.empty());
  // One sample, or samples in which nothing moves, show the arm where it
  // lies: no estimate can remove it.
  if (samples.size() < 2) return cv::Mat();
  // 1. Bring every sample to a common brightness (flicker), then a first median.
  const std::vector<cv::Mat> normalized = NormalizeBrightness(samples);
  if (!SomethingMoves(normalized)) return cv::Mat();
  // The window: 3 noise sigmas, at least a grey level per channel.
  const double window = std::max<double>(samples.front().channels(), 3.0 * TemporalNoise(normalized));
  const cv::Mat first = PixelBackground(normalized, nullptr, window, nullptr);

  // 2. Where the arm is seen in each sample, and its colour there.
  ColourHistogram arm_colours(first.channels());
  const std::vector<cv::Mat> arm = ArmInSamples(normalized, first, options, arm_colours);

  // 3. The median again, without the arm. Where the arm covers a pixel in
  // most samples, the first median there is the arm's colour: the samples
  // that show the background differ from it and are excluded, the ones that
  // show the arm do not, and the arm would stay in the background as a
  // ghost. So a sample's pixel is also excluded when its colour is the
  // arm's rather than the background's (models as in step 4); a pixel whose
  // every sample is arm-coloured (arm-like texture, or the arm near its base
  // in every sample) keeps the difference-only median and step 4 decides.
  cv::Mat seen = cv::Mat::zeros(first.size(), CV_8U);
  for (const cv::Mat& a : arm) seen |= a;
  cv::Mat known;
  cv::Mat background = PixelBackground(normalized, &arm, window, &known, &first, &seen);
  cv::Mat unknown = known == 0;
  // Where the arm lies in most samples and the others show the scene just
  // beside it (a short clip, its arm mostly in one place), those samples
  // are left out too: they differ from the arm-coloured first median, and
  // the growths over the arm's soft edges reach them. Their colour still
  // tells the scene from the arm: where the estimate is unknown or
  // arm-coloured, the median of the samples that differ from the first
  // median without the arm's colour (regions not grown) is the scene
  // uncovered. Filling from around instead leaves a ghost beside the arm in
  // the frames that show the scene there. (Pale suckers of an arm that
  // never leaves a pixel do not differ from the first median: left out.)
  cv::Mat recovered = cv::Mat::zeros(first.size(), CV_8U);
  if (!arm_colours.empty()) {
    const ColourModels models = FitColourModels(arm_colours, first, seen);
    cv::Mat exclude_any;
    std::vector<cv::Mat> uncovered;
    const std::vector<cv::Mat> exclude = SeenOrArmColoured(normalized, arm, models, exclude_any, uncovered);
    cv::Mat known_by_colour;
    const cv::Mat by_colour = PixelBackground(normalized, &exclude, window, &known_by_colour, &first, &exclude_any);
    by_colour.copyTo(background, known_by_colour > 0);
    unknown &= known_by_colour == 0;
    cv::Mat suspect = ArmlikePixels(models, background);
    cv::morphologyEx(suspect, suspect, cv::MORPH_OPEN, GrowKernel());
    suspect |= unknown;
    cv::Mat known_by_colour_alone;
    const cv::Mat by_colour_alone =
        PixelBackground(normalized, &uncovered, window, &known_by_colour_alone, &background, &suspect);
    recovered = suspect & (known_by_colour_alone > 0);
    by_colour_alone.copyTo(background, recovered);
    unknown &= ~recovered;
  }

  // 4. Pixels covered in every sample show the arm itself; the fill grows
  // over their soft edges, but not over the scene recovered beside them.
  if (!arm_colours.empty()) AddArmAtTheBase(background, arm_colours, base_px, options.base_search_fraction, unknown);
  cv::dilate(unknown, unknown, GrowKernel());
  unknown &= ~recovered;
  FillUnknown(background, unknown);
  // 5. The arm held still at its base (something else moved): the estimate kept it.
  if (!BaseStandsOut(background, samples, base_px, options)) return cv::Mat();
  return background;
}

Segmenter::Segmenter(cv::Mat background, const Eigen::Vector2d& base_px, const SegmenterOptions& options)
    : background_(std::move(background)), base_px_(base_px), options_(options) {
  search_radius_px_ = options_.base_search_fraction * std::hypot(background_.cols, background_.rows);
}

Segmentation Segmenter::Segment(const cv::Mat& input, const std::vector<Mark>& marks,
                                double min_mark_likelihood) const {
  if (background_.empty()) return SegmentByColour(input, marks, min_mark_likelihood);
  Segmentation out;
  cv::Mat frame = input;
  if (frame.channels() != background_.channels()) {
    cv::cvtColor(input, frame, background_.channels() == 1 ? cv::COLOR_BGR2GRAY : cv::COLOR_GRAY2BGR);
  }
  out.gain = options_.normalize_illumination ? BrightnessGain(frame, background_) : 1.0;
  const cv::Mat difference = SmoothedDifference(frame, background_, out.gain, options_.blur_px);
  out.threshold = ChooseThreshold(difference, options_.noise_sigmas);
  const cv::Mat binary = CleanMask(difference, out.threshold);

  cv::Mat labels, stats, centroids;
  cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  const int label = LabelNearBase(labels, base_px_, search_radius_px_);
  if (label == 0 || stats.at<int>(label, cv::CC_STAT_AREA) < kMinArmAreaPx) return out;
  const cv::Rect box(stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
                     stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
  out.arm = Component(labels, label, box, difference);
  return out;
}

// GrabCut (Rother et al. 2004) rather than watershed or a fixed colour
// classifier: the arm and the scene are each several colours (skin, pale
// suckers; sand, stones, blotches), which GrabCut's two Gaussian mixtures
// hold, re-estimated from its own labelling so the few seed pixels only
// start them; and its contrast-weighted smoothness term puts the boundary
// on the colour change between arm and scene, not on the strongest edge of
// either texture (where a watershed of the gradient floods to) nor pixel by
// pixel (where a classifier leaves speckle and gaps).
Segmentation Segmenter::SegmentByColour(const cv::Mat& input, const std::vector<Mark>& marks,
                                        double min_mark_likelihood) const {
  Segmentation out;
  cv::Mat frame = input;
  if (frame.channels() == 1) cv::cvtColor(input, frame, cv::COLOR_GRAY2BGR);
  const double diagonal = std::hypot(frame.cols, frame.rows);

  // Seeds: the arm at the base and the marks; the scene along the image border.
  std::vector<Eigen::Vector2d> arm_seeds = {base_px_};
  for (const Mark& mark : marks) {
    const Eigen::Vector2d& p = mark.position_px;
    if (mark.likelihood >= min_mark_likelihood && p.x() >= 0 && p.y() >= 0 && p.x() <= frame.cols - 1 &&
        p.y() <= frame.rows - 1) {
      arm_seeds.push_back(p);
    }
  }
  cv::Mat mask(frame.size(), CV_8U, cv::Scalar(cv::GC_PR_BGD));
  const double base_clear = kBorderClearFraction * diagonal;
  auto scene_seed = [&](int x, int y) {
    const Eigen::Vector2d p(x, y);
    if ((p - base_px_).norm() <= base_clear) return;
    for (std::size_t k = 1; k < arm_seeds.size(); ++k) {
      if ((p - arm_seeds[k]).norm() <= kSeedClearPx) return;
    }
    mask.at<std::uint8_t>(y, x) = cv::GC_BGD;
  };
  for (int y = 0; y < frame.rows; ++y) {
    for (int x = 0; x < frame.cols; ++x) {
      const bool border = x < kBorderStripPx || y < kBorderStripPx || x >= frame.cols - kBorderStripPx ||
                          y >= frame.rows - kBorderStripPx;
      if (border) scene_seed(x, y);
    }
  }
  // Probable arm: the disc around the base within which the arm is searched
  // for. It starts the arm's colour model with more pixels than the seeds
  // give (the arm's colours near the base, with some of the scene's, which
  // the iterations hand back); then the definite seeds.
  const double search_radius = options_.base_search_fraction * diagonal;
  cv::circle(mask, cv::Point(static_cast<int>(std::lround(base_px_.x())), static_cast<int>(std::lround(base_px_.y()))),
             static_cast<int>(std::lround(search_radius)), cv::Scalar(cv::GC_PR_FGD), cv::FILLED, cv::LINE_8);
  for (const Eigen::Vector2d& p : arm_seeds) SeedForeground(mask, p, kSeedRadiusPx);

  cv::Mat scene_model, arm_model;
  cv::grabCut(frame, mask, cv::Rect(), scene_model, arm_model, options_.colour_model_iterations, cv::GC_INIT_WITH_MASK);
  cv::Mat binary = (mask & 1) != 0;  // GC_FGD and GC_PR_FGD are the odd labels.

  cv::Mat labels, stats, centroids;
  cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  const int label = LabelNearBase(labels, base_px_, search_radius);
  if (label == 0 || stats.at<int>(label, cv::CC_STAT_AREA) < kMinArmAreaPx) return out;
  const cv::Rect box(stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
                     stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
  out.arm = Component(labels, label, box, cv::Mat());
  // The extractor's difference image: the arm's mask (holes filled), smoothed
  // like a difference image, with its edge at the threshold. Its ridge falls
  // at the arm's end as a difference image's does.
  out.arm->mask.copyTo(out.arm->difference);
  if (options_.blur_px > 1) {
    cv::GaussianBlur(out.arm->difference, out.arm->difference, cv::Size(options_.blur_px, options_.blur_px), 0);
  }
  out.threshold = kMaskEdgeLevel;
  return out;
}

ArmComponent Segmenter::Component(const cv::Mat& labels, int label, const cv::Rect& box,
                                  const cv::Mat& difference) const {
  ArmComponent arm;
  arm.roi = cv::Rect(box.x - kRoiMarginPx, box.y - kRoiMarginPx, box.width + 2 * kRoiMarginPx,
                     box.height + 2 * kRoiMarginPx) &
            cv::Rect(0, 0, labels.cols, labels.rows);
  cv::Mat component = labels(arm.roi) == label;

  // Holes (pale suckers, texture) are filled; the largest is kept for the
  // self-crossing test (a loop of the arm encloses background).
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(component.clone(), contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  arm.mask = cv::Mat::zeros(arm.roi.size(), CV_8U);
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] >= 0) {
      arm.largest_hole_px = std::max(arm.largest_hole_px, cv::contourArea(contours[i]));
      continue;
    }
    cv::drawContours(arm.mask, contours, static_cast<int>(i), cv::Scalar(255), cv::FILLED);
    std::vector<cv::Point> outline = contours[i];
    for (cv::Point& p : outline) p += arm.roi.tl();
    arm.outline.push_back(std::move(outline));
  }
  if (!difference.empty()) arm.difference = difference(arm.roi).clone();

  // Border contact: the farthest component pixel from the base on the image edge.
  if (box.x == 0 || box.y == 0 || box.x + box.width == labels.cols || box.y + box.height == labels.rows) {
    auto visit = [&](int x, int y) {
      if (labels.at<int>(y, x) != label) return;
      const double distance = std::hypot(x - base_px_.x(), y - base_px_.y());
      arm.border_distance_from_base_px = std::max(arm.border_distance_from_base_px.value_or(distance), distance);
    };
    for (int x = 0; x < labels.cols; ++x) {
      visit(x, 0);
      visit(x, labels.rows - 1);
    }
    for (int y = 0; y < labels.rows; ++y) {
      visit(0, y);
      visit(labels.cols - 1, y);
    }
  }
  return arm;
}

}  // namespace octoarm::tracking
