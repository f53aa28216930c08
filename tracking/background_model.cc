#include "tracking/background_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "tracking/colour_model.h"
#include "tracking/segmenter.h"
#include "tracking/video_source.h"

namespace octoarm::tracking {
namespace {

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

// Grows the arm's masks over its soft edges.
const cv::Mat& GrowKernel() {
  static const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5));
  return kernel;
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

}  // namespace

// The window is the range [s, s + 2 x window] of brightness sums, s a
// sample's, holding the most samples (ties: the lowest s). Blocks of pixels
// go through sorting networks together (the same comparisons for every
// pixel, so they vectorise): the sums are sorted to find the window; each
// channel's median is the middle wire of a network over all samples, the
// ones outside the window replaced by as many values below and above every
// value as leave the window's median (the upper one for an even count) in
// the middle.
cv::Mat PixelBackground(const std::vector<cv::Mat>& frames, const std::vector<cv::Mat>* exclude, double window,
                        cv::Mat* known, const cv::Mat* previous, const cv::Mat* exclude_any) {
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

}  // namespace octoarm::tracking
