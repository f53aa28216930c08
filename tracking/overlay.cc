#include "tracking/overlay.h"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace octoarm::tracking {
namespace {

constexpr int kShift = 4;  // sub-pixel drawing: coordinates in 1/16 px.

cv::Point Fixed(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x() * (1 << kShift))), static_cast<int>(std::lround(p.y() * (1 << kShift)))};
}

}  // namespace

cv::Mat DrawOverlay(const cv::Mat& image, cv::Size size, const TrackedFrame& frame,
                    const std::vector<std::vector<cv::Point>>& outline) {
  cv::Mat canvas;
  if (image.empty()) {
    canvas = cv::Mat::zeros(size, CV_8UC3);
  } else if (image.channels() == 1) {
    cv::cvtColor(image, canvas, cv::COLOR_GRAY2BGR);
  } else {
    canvas = image.clone();
  }
  const cv::Scalar outline_colour = frame.ok ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 0, 255);
  cv::polylines(canvas, outline, true, outline_colour, 1, cv::LINE_AA);
  if (frame.centerline_px.size() >= 2) {
    std::vector<cv::Point> line;
    for (const Eigen::Vector2d& p : frame.centerline_px) line.push_back(Fixed(p));
    cv::polylines(canvas, line, false, cv::Scalar(0, 230, 255), 1, cv::LINE_AA, kShift);
    cv::circle(canvas, Fixed(frame.centerline_px.front()), 3 << kShift, cv::Scalar(255, 255, 0), cv::FILLED,
               cv::LINE_AA, kShift);
  }
  for (const FrameMark& mark : frame.marks) {
    cv::circle(canvas, Fixed(mark.position_px), 3 << kShift, cv::Scalar(255, 0, 255), 1, cv::LINE_AA, kShift);
    cv::putText(canvas, std::to_string(mark.marker),
                cv::Point(static_cast<int>(mark.position_px.x()) + 4, static_cast<int>(mark.position_px.y()) - 4),
                cv::FONT_HERSHEY_PLAIN, 0.8, cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
  }
  std::string text = "frame " + std::to_string(frame.index) + (frame.ok ? "  ok" : "  " + frame.reason);
  if (frame.tip_cut_px > 0) text += fmt::format("  (tip cut {:.1f} px)", frame.tip_cut_px);
  cv::putText(canvas, text, cv::Point(6, 16), cv::FONT_HERSHEY_PLAIN, 1.0, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(canvas, text, cv::Point(6, 16), cv::FONT_HERSHEY_PLAIN, 1.0,
              frame.ok ? cv::Scalar(255, 255, 255) : cv::Scalar(80, 80, 255), 1, cv::LINE_AA);
  return canvas;
}

OverlayWriter::OverlayWriter(const std::string& path, double fps, cv::Size size, const std::string& codec)
    : size_(size) {
  if (codec.size() != 4) throw InputError(path, "overlay codec must be a four-character code, got '" + codec + "'");
  const int fourcc = cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
  // Odd sizes are rejected by some encoders: the frame is padded to even.
  const cv::Size even(size.width + size.width % 2, size.height + size.height % 2);
  writer_.open(path, cv::CAP_FFMPEG, fourcc, fps, even, true);
  if (!writer_.isOpened()) throw InputError(path, "cannot open the overlay video for writing (codec " + codec + ")");
}

void OverlayWriter::Write(const cv::Mat& image, const TrackedFrame& frame,
                          const std::vector<std::vector<cv::Point>>& outline) {
  cv::Mat canvas = DrawOverlay(image, size_, frame, outline);
  if (canvas.cols % 2 || canvas.rows % 2) {
    cv::copyMakeBorder(canvas, canvas, 0, canvas.rows % 2, 0, canvas.cols % 2, cv::BORDER_CONSTANT);
  }
  writer_.write(canvas);
  ++frames_written_;
}

}  // namespace octoarm::tracking
