// The background estimated from the video (tracking/segmenter.h) next to an
// arm that never leaves it: a stone touching the arm's base in every sample
// stays in the background (the colour models are histograms, so a colour
// far from both the arm's and the scene's usual ones is not taken for arm),
// while the part of the scene the arm covers in every sample is filled from
// its surroundings.

#include "tracking/segmenter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

namespace octoarm::tracking {
namespace {

const cv::Scalar kScene(110, 140, 120);   // BGR: greenish grey.
const cv::Scalar kStone(175, 165, 150);   // bluish grey, far from the scene and the arm.
const cv::Scalar kArm(60, 85, 175);       // reddish skin...
const cv::Scalar kSucker(235, 235, 230);  // ...with pale suckers: a wide per-channel spread.
const cv::Point kStoneCenter(60, 50);
constexpr int kStoneRadius = 9;

// The scene with a stone, and an arm whose proximal part (x < 75, rows
// 60-80) lies still beside the stone in every sample while its distal part
// sweeps. Suckers make the arm's colours as spread as a real arm's.
std::vector<cv::Mat> Samples(int count) {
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

// The checks on an estimated background; `colour` maps a BGR colour to the image's.
void ExpectStoneKeptAndBaseFilled(const cv::Mat& background, const std::function<cv::Scalar(cv::Scalar)>& colour) {
  auto distance = [&](const cv::Point& p, const cv::Scalar& expected) {
    const cv::Scalar c = colour(expected);
    double sum = 0;
    for (int k = 0; k < background.channels(); ++k) {
      const double v = background.channels() == 1 ? background.at<std::uint8_t>(p) : background.at<cv::Vec3b>(p)[k];
      sum += (v - c[k]) * (v - c[k]);
    }
    return std::sqrt(sum);
  };
  // The stone's visible part (above the arm's edge at row 60).
  int stone = 0, kept = 0;
  for (int y = kStoneCenter.y - kStoneRadius + 2; y < 58; ++y) {
    for (int x = kStoneCenter.x - kStoneRadius + 2; x <= kStoneCenter.x + kStoneRadius - 2; ++x) {
      if (std::hypot(x - kStoneCenter.x, y - kStoneCenter.y) > kStoneRadius - 2) continue;
      ++stone;
      kept += distance(cv::Point(x, y), kStone) < 15.0;
    }
  }
  ASSERT_GT(stone, 50);
  EXPECT_GE(kept, 0.9 * stone) << kept << " of " << stone << " stone pixels kept";
  // Under the arm's still part: the scene, not the arm.
  for (const cv::Point p : {cv::Point(20, 70), cv::Point(40, 65), cv::Point(65, 75)}) {
    EXPECT_LT(distance(p, kScene), 25.0) << "at " << p;
  }
}

TEST(EstimateBackground, KeepsAStoneBesideTheArmAndFillsWhatTheArmAlwaysCovers) {
  const cv::Mat background = EstimateBackground(Samples(21), Eigen::Vector2d(0, 70), {});
  ExpectStoneKeptAndBaseFilled(background, [](cv::Scalar c) { return c; });
}

TEST(EstimateBackground, TheSameInGrey) {
  std::vector<cv::Mat> grey;
  for (const cv::Mat& sample : Samples(21)) {
    cv::Mat g;
    cv::cvtColor(sample, g, cv::COLOR_BGR2GRAY);
    grey.push_back(g);
  }
  const cv::Mat background = EstimateBackground(grey, Eigen::Vector2d(0, 70), {});
  ASSERT_EQ(background.channels(), 1);
  ExpectStoneKeptAndBaseFilled(background, [](cv::Scalar c) {
    return cv::Scalar(0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2]);  // OpenCV's BGR to grey.
  });
}

// Without noise, a pixel that shows the scene in two thirds of the samples
// or more is the scene exactly, whether the number of samples is odd or
// even, below, at or above a power of two (the per-pixel medians' networks
// are built for the count). The scene is textured, the arm a bar that sweeps from a
// base always covered; around the joint, where the bar covers nearly half
// the samples, the estimate fills the arm at its base from its surroundings.
TEST(EstimateBackground, TheSceneExactlyWhereMostSamplesShowIt) {
  cv::Mat scene(120, 200, CV_8UC3);
  cv::RNG texture(11);
  texture.fill(scene, cv::RNG::UNIFORM, cv::Scalar(90, 120, 100), cv::Scalar(130, 160, 140));
  const cv::Rect base(0, 62, 30, 16);
  for (int count : {13, 17, 31, 32, 33, 40}) {
    std::vector<cv::Mat> samples;
    cv::Mat covered(scene.size(), CV_32S, cv::Scalar(0));
    for (int k = 0; k < count; ++k) {
      cv::Mat arm = cv::Mat::zeros(scene.size(), CV_8U);
      cv::rectangle(arm, base, cv::Scalar(255), cv::FILLED);
      const double angle = -0.6 + 1.2 * k / (count - 1);
      const cv::Point2f joint(30, 70);
      const cv::Point2f tip =
          joint + 150.0f * cv::Point2f(static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle)));
      cv::line(arm, joint, tip, cv::Scalar(255), 12, cv::LINE_8);
      cv::Mat image = scene.clone();
      image.setTo(kArm, arm);
      samples.push_back(image);
      cv::add(covered, cv::Scalar(1), covered, arm);
    }
    const cv::Mat background = EstimateBackground(samples, Eigen::Vector2d(2, 70), {});
    ASSERT_FALSE(background.empty()) << count << " samples";
    // The base's surroundings are filled from the scene around them: left out.
    cv::Mat near_base = cv::Mat::zeros(scene.size(), CV_8U);
    cv::rectangle(near_base, cv::Rect(base.x - 10, base.y - 10, base.width + 20, base.height + 20), cv::Scalar(255),
                  cv::FILLED);
    int checked = 0, exact = 0;
    for (int y = 0; y < scene.rows; ++y) {
      for (int x = 0; x < scene.cols; ++x) {
        if (near_base.at<std::uint8_t>(y, x) || 3 * covered.at<int>(y, x) >= count) continue;
        ++checked;
        exact += background.at<cv::Vec3b>(y, x) == scene.at<cv::Vec3b>(y, x);
      }
    }
    ASSERT_GT(checked, scene.rows * scene.cols / 2);
    EXPECT_EQ(exact, checked) << count << " samples";
  }
}

// A short clip whose arm lies in one place in most samples and a few pixels
// beside it in the rest (its still part, rows 60-80, in 16 of 21 samples;
// rows 63-83 in 5): the strip it uncovers there (rows 60-62) shows the
// scene only in samples where it lies within 3 px of the arm. The estimate
// there is those samples' scene, not a fill from around (which leaves a
// ghost beside the arm in the frames that show the scene).
TEST(EstimateBackground, TheSceneBesideAnArmThatLiesThereInMostSamples) {
  cv::Mat scene(120, 200, CV_8UC3);
  cv::RNG texture(5);
  texture.fill(scene, cv::RNG::UNIFORM, cv::Scalar(90, 120, 100), cv::Scalar(130, 160, 140));
  constexpr int kCount = 21;
  std::vector<cv::Mat> samples;
  for (int k = 0; k < kCount; ++k) {
    const int top = k % 4 == 1 && k < 20 ? 63 : 60;  // samples 1, 5, 9, 13, 17.
    cv::Mat image = scene.clone();
    cv::rectangle(image, cv::Point(0, top), cv::Point(110, top + 20), kArm, cv::FILLED);
    const double angle = -0.5 + 1.0 * k / (kCount - 1);
    const cv::Point2f joint(110, top + 10);
    const cv::Point2f tip =
        joint + 80.0f * cv::Point2f(static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle)));
    cv::line(image, joint, tip, kArm, 16, cv::LINE_8);
    samples.push_back(image);
  }
  const cv::Mat background = EstimateBackground(samples, Eigen::Vector2d(2, 72), {});
  ASSERT_FALSE(background.empty());
  int checked = 0, scene_kept = 0;
  for (int y = 60; y < 63; ++y) {
    for (int x = 40; x < 95; ++x) {
      ++checked;
      const cv::Vec3b a = background.at<cv::Vec3b>(y, x), b = scene.at<cv::Vec3b>(y, x);
      scene_kept += std::abs(a[0] - b[0]) <= 2 && std::abs(a[1] - b[1]) <= 2 && std::abs(a[2] - b[2]) <= 2;
    }
  }
  EXPECT_GE(scene_kept, 0.95 * checked) << scene_kept << " of " << checked << " strip pixels are the scene";
}

// Samples in which the arm never moves: `count` copies of sample 0 of
// Samples() with fresh noise; with `moving_pebble`, a dark pebble rolls
// along the bottom of the scene, far from the arm.
std::vector<cv::Mat> StillSamples(int count, bool moving_pebble) {
  const cv::Mat still = Samples(2).front();
  cv::RNG rng(3);
  std::vector<cv::Mat> samples;
  for (int k = 0; k < count; ++k) {
    cv::Mat frame = still.clone();
    if (moving_pebble) cv::circle(frame, cv::Point(20 + 8 * k, 108), 6, cv::Scalar(30, 40, 40), cv::FILLED);
    cv::Mat noise(frame.size(), CV_16SC3), wide;
    rng.fill(noise, cv::RNG::NORMAL, 0, 3.0);
    frame.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(frame, CV_8UC3);
    samples.push_back(frame);
  }
  return samples;
}

TEST(EstimateBackground, NoneFromASingleFrame) {
  EXPECT_TRUE(EstimateBackground({Samples(2).front()}, Eigen::Vector2d(0, 70), {}).empty());
}

TEST(EstimateBackground, NoneWhenNothingMoves) {
  EXPECT_TRUE(EstimateBackground(StillSamples(15, false), Eigen::Vector2d(0, 70), {}).empty());
}

TEST(EstimateBackground, NoneWhenTheArmHoldsStillWhileSomethingElseMoves) {
  EXPECT_TRUE(EstimateBackground(StillSamples(15, true), Eigen::Vector2d(0, 70), {}).empty());
}

// Without a background the frame's own colour model finds the arm: its
// still part and its sweep, suckers included, and not the stone beside it.
TEST(Segmenter, PerFrameColourModelWithoutBackground) {
  const cv::Mat frame = Samples(21)[10];  // the distal part straight along +x.
  const Segmenter segmenter(cv::Mat(), Eigen::Vector2d(0, 70), {});
  std::vector<Mark> marks;
  for (double x : {40.0, 110.0, 150.0}) marks.push_back({0, static_cast<int>(marks.size()), {x, 70.0}, 1.0});
  for (const std::vector<Mark>& seeds : {marks, std::vector<Mark>{}}) {
    SCOPED_TRACE(seeds.size());
    const Segmentation segmentation = segmenter.Segment(frame, seeds);
    ASSERT_TRUE(segmentation.arm.has_value());
    const ArmComponent& arm = *segmentation.arm;
    auto inside = [&](int x, int y) {
      const cv::Point p = cv::Point(x, y) - arm.roi.tl();
      return arm.roi.contains(cv::Point(x, y)) && arm.mask.at<std::uint8_t>(p) == 255;
    };
    for (int x = 2; x < 170; x += 8) EXPECT_TRUE(inside(x, 70)) << "arm at x = " << x;
    for (int x = 2; x < 170; x += 8) EXPECT_FALSE(inside(x, 52)) << "scene at x = " << x;
    EXPECT_FALSE(inside(kStoneCenter.x, kStoneCenter.y - 4));
    // The difference image is the smoothed mask: full inside, empty outside.
    EXPECT_EQ(arm.difference.size(), arm.mask.size());
    EXPECT_EQ(arm.difference.at<std::uint8_t>(cv::Point(100, 70) - arm.roi.tl()), 255);
  }
}

}  // namespace
}  // namespace octoarm::tracking
