#pragma once
// The tracking tests' scene: a greenish-grey floor with a stone, and an arm
// whose proximal part lies still beside the stone while its distal part
// sweeps.

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

namespace octoarm::tracking {

inline const cv::Scalar kScene(110, 140, 120);   // BGR: greenish grey.
inline const cv::Scalar kStone(175, 165, 150);   // bluish grey, far from the scene and the arm.
inline const cv::Scalar kArm(60, 85, 175);       // reddish skin...
inline const cv::Scalar kSucker(235, 235, 230);  // ...with pale suckers: a wide per-channel spread.
inline const cv::Point kStoneCenter(60, 50);
inline constexpr int kStoneRadius = 9;

// The scene with a stone, and an arm whose proximal part (x < 75, rows
// 60-80) lies still beside the stone in every sample while its distal part
// sweeps. Suckers make the arm's colours as spread as a real arm's.
inline std::vector<cv::Mat> StoneSceneSamples(int count) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 3.0);
  std::vector<cv::Mat> samples;
  for (int k = 0; k < count; ++k) {
    cv::Mat image(120, 200, CV_8UC3, kScene);
    cv::circle(image, kStoneCenter, kStoneRadius, kStone, cv::FILLED, cv::LINE_8);
    cv::rectangle(image, cv::Point(0, 60), cv::Point(75, 80), kArm, cv::FILLED);
    const double angle = -0.5 + 1.0 * k / (count - 1);
    const cv::Point2f joint(75, 70);
    const cv::Point2f tip =
        joint + 100.0f * cv::Point2f(static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle)));
    cv::line(image, joint, tip, kArm, 16, cv::LINE_8);
    for (int x = 8; x < 75; x += 10) cv::circle(image, cv::Point(x, 70), 4, kSucker, cv::FILLED, cv::LINE_8);
    for (int d = 10; d < 100; d += 10) {
      cv::circle(image, joint + static_cast<float>(d) * (tip - joint) / 100.0f, 4, kSucker, cv::FILLED, cv::LINE_8);
    }
    cv::Mat grain(image.size(), CV_16SC3);
    for (int y = 0; y < grain.rows; ++y) {
      for (int x = 0; x < grain.cols; ++x) {
        for (int c = 0; c < 3; ++c) grain.at<cv::Vec3s>(y, x)[c] = static_cast<short>(std::lround(noise(rng)));
      }
    }
    cv::Mat noisy;
    image.convertTo(noisy, CV_16SC3);
    noisy += grain;
    noisy.convertTo(image, CV_8UC3);
    samples.push_back(image);
  }
  return samples;
}

}  // namespace octoarm::tracking
