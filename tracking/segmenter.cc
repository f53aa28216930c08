#include "tracking/segmenter.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

namespace octoarm::tracking {
namespace {

// A component smaller than a disc of radius 3 px cannot be thinned into a path.
constexpr double kMinArmAreaPx = 28.0;
// Margin [px] around the component's bounding box kept for the later stages.
constexpr int kRoiMarginPx = 3;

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

// ------------------------------------------------------------ the per-frame colour model

// Definite foreground: a disc of `radius` around `centre` (the arm is at
// least that wide there); pixels already definite background stay so.
void SeedForeground(cv::Mat& mask, const Eigen::Vector2d& centre, int radius) {
  cv::circle(mask, cv::Point(static_cast<int>(std::lround(centre.x())), static_cast<int>(std::lround(centre.y()))),
             radius, cv::Scalar(cv::GC_FGD), cv::FILLED, cv::LINE_8);
}

}  // namespace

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
