#pragma once
// Tracking-internal: the background the segmenter subtracts. The session's
// image of the empty scene, or an estimate from sample frames of the video:
// a per-pixel temporal median that leaves out where the arm was seen and
// what has its colour (tracking/colour_model.h), and fills from around what
// the arm covers in every sample.

#include <Eigen/Core>
#include <opencv2/core.hpp>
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

// The estimate's steps.

// Per pixel, the background from `frames` (skipping pixels where
// `exclude[k]` is set, when given): the per-channel median of the samples in
// the densest brightness window of half-width `window` (on the sum of the
// channels). The background holds still, so its samples agree within the
// noise; an arm lying over the pixel in many samples moves and changes, so
// its samples spread. Where the arm covers a pixel in most samples a plain
// median would take the arm's colour (a ghost); the densest window does
// not, unless the arm held still there. `known` (CV_32S) counts the samples
// used; a pixel that every sample excludes counts 0 and keeps 0 (or
// `previous`'s value).
//
// `previous` and `exclude_any` (both or neither): the result of a call
// without `exclude`, and the union of `exclude`; pixels no sample excludes
// are copied from `previous` (the same result, not recomputed).
cv::Mat PixelBackground(const std::vector<cv::Mat>& frames, const std::vector<cv::Mat>* exclude, double window,
                        cv::Mat* known, const cv::Mat* previous = nullptr, const cv::Mat* exclude_any = nullptr);

// Fills the pixels of `image` where `unknown` is set from the known pixels
// around them, ring by ring inwards: each pass gives the unknown pixels next
// to known ones the mean of their known 3x3 neighbours. Unchanged when every
// pixel is unknown (nothing to fill from).
void FillUnknown(cv::Mat& image, const cv::Mat& unknown);

}  // namespace octoarm::tracking
