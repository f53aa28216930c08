#pragma once
// Tracking-internal: background subtraction and binarization. Each frame is
// scaled to the background's brightness (flicker), differenced, thresholded
// by Otsu, cleaned by morphology, and reduced to the connected component at
// the arm's base with its holes filled. Without a background (a still
// photograph, or a clip in which the arm holds still), each frame is
// segmented from itself: a per-frame colour model of arm and scene (GrabCut)
// seeded at the base, the marks and the image border.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "tracking/background_model.h"  // the background subtracted: the session's image or the estimate.
#include "tracking/tracking.h"

namespace octoarm::tracking {

// The connected component at the base: the arm, holes filled.
struct ArmComponent {
  cv::Rect roi;                // the component's bounding box plus a margin, frame pixels.
  cv::Mat mask;                // CV_8U 0/255 over `roi`: the component, holes filled.
  cv::Mat difference;          // CV_8U over `roi`: the smoothed difference image.
  double largest_hole_px = 0;  // area of the largest hole that was filled.
  // Largest distance from the base of a component pixel on the image border, when one is.
  std::optional<double> border_distance_from_base_px;
  std::vector<std::vector<cv::Point>> outline;  // outer contour(s), frame pixels.
};

// The `background` of the tracking summary when frames are segmented without one.
inline constexpr char kPerFrameColourModel[] = "none: per-frame colour model (GrabCut)";

struct Segmentation {
  // On the difference image: foreground above. With the per-frame colour
  // model the difference image is the smoothed mask and this is half its range.
  double threshold = 0;
  double gain = 1;                  // brightness scale applied to the background.
  std::optional<ArmComponent> arm;  // nullopt: no component large enough near the base.
};

class Segmenter {
 public:
  // An empty `background`: every frame is segmented by its own colour model.
  Segmenter(cv::Mat background, const Eigen::Vector2d& base_px, const SegmenterOptions& options);

  // Thread-safe (const, no shared scratch). `marks` (with a likelihood of at
  // least `min_mark_likelihood`) seed the per-frame colour model; background
  // subtraction does not use them.
  Segmentation Segment(const cv::Mat& frame, const std::vector<Mark>& marks = {}, double min_mark_likelihood = 0) const;

  const cv::Mat& background() const { return background_; }

 private:
  // GrabCut on the frame, seeded with the arm at the base and the marks and
  // the scene along the image border; the difference image is the smoothed mask.
  Segmentation SegmentByColour(const cv::Mat& frame, const std::vector<Mark>& marks, double min_mark_likelihood) const;

  // The component `label` of `labels` (frame size), whose bounding box is `box`.
  ArmComponent Component(const cv::Mat& labels, int label, const cv::Rect& box, const cv::Mat& difference) const;

  cv::Mat background_;
  Eigen::Vector2d base_px_;
  SegmenterOptions options_;
  double search_radius_px_;
};

// The segmenter's steps, which the background estimate repeats on its samples.

// Grid step [px] of the sparse grid of pixels that estimates a frame's
// brightness gain (and the scene's noise in the background estimate).
inline constexpr int kGainGridPx = 4;
// Grid points kGainGridPx / 2 + i * kGainGridPx within `extent` pixels.
inline int GridCount(int extent) {
  return extent > kGainGridPx / 2 ? (extent - kGainGridPx / 2 - 1) / kGainGridPx + 1 : 0;
}

// Median of the ratio frame / background over the sparse grid: the arm
// covers a small part of the image, so the median follows the illumination only.
double BrightnessGain(const cv::Mat& frame, const cv::Mat& background);

// max over channels of |frame - gain * background|, smoothed by a Gaussian
// of side `blur_px` (1: none).
cv::Mat SmoothedDifference(const cv::Mat& frame, const cv::Mat& background, double gain, int blur_px);

// The per-frame threshold: Otsu splits the difference histogram into
// background and arm; the threshold is Otsu's, or lower when the background
// class is tight: `noise_sigmas` of its standard deviations above its mean.
// A low threshold keeps the thin, low-contrast tip; the centre of a chord
// across the arm is unbiased by the level anyway (both edges move alike).
double ChooseThreshold(const cv::Mat& difference, double noise_sigmas);

// 255 where `difference` exceeds `threshold`, one-pixel cracks closed.
cv::Mat CleanMask(const cv::Mat& difference, double threshold);

// The label of the component with a pixel nearest to `base` within `radius`; 0: none.
int LabelNearBase(const cv::Mat& labels, const Eigen::Vector2d& base, double radius);

// Otsu's threshold of a 256-bin histogram: the level t maximising the
// between-class variance of {<= t} and {> t}.
int OtsuThreshold(const std::vector<double>& histogram);

}  // namespace octoarm::tracking
