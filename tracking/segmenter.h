#pragma once
// Tracking-internal: background subtraction and binarization. The background is the session's image of the empty scene
// or an estimate from the video; each frame is scaled to the background's brightness (flicker), differenced,
// thresholded by Otsu, cleaned by morphology, and reduced to the connected component at the arm's base with its holes
// filled. Without a background (a still photograph, or a clip in which the arm holds still), each frame is segmented
// from itself: a per-frame colour model of arm and scene (GrabCut) seeded at the base, the marks and the image border.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracking/tracking.h"

namespace octoarm::tracking {

// Loads the background image; throws InputError naming the file when it
// cannot be read or its size differs from the video's.
cv::Mat LoadBackgroundImage(const std::string& path, cv::Size frame_size, int channels);

// The empty scene estimated from sample frames (8-bit, their channels):
// a per-pixel temporal median of brightness-normalised frames, recomputed
// without the pixels where the arm was seen; pixels the arm covers in every
// sample (near the base) are recognised by their arm-like appearance,
// connected to `base_px`, and filled from the surrounding background.
// Empty when the samples cannot give the empty scene: fewer than two,
// nothing moves in them, or the arm at `base_px` does not stand out of the
// estimate in most of them (it held still there, and the estimate kept it).
cv::Mat EstimateBackground(const std::vector<cv::Mat>& samples, const Eigen::Vector2d& base_px,
                           const SegmenterOptions& options);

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

// Otsu's threshold of a 256-bin histogram: the level t maximising the
// between-class variance of {<= t} and {> t}.
int OtsuThreshold(const std::vector<double>& histogram);

}  // namespace octoarm::tracking
