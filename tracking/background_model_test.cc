// The background model (tracking/background_model.h): the per-pixel
// background of a moving blob's samples, the fill of what no sample shows,
// and the estimate from the video next to an arm that never leaves it: a
// stone touching the arm's base in every sample stays in the background
// (the colour models are histograms, so a colour far from both the arm's
// and the scene's usual ones is not taken for arm), while the part of the
// scene the arm covers in every sample is filled from its surroundings.

#include "tracking/background_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "tracking/test_scenes.h"

namespace octoarm::tracking {
namespace {

// `count` samples of `scene` with an arm-coloured disc that crosses it, 12 px
// per sample (each pixel is covered in at most two samples), and the
// rectangle `still` (when not empty) covered in every sample. `masks` (when
// given): per sample, 255 where the blobs lie.
std::vector<cv::Mat> MovingBlob(const cv::Mat& scene, int count, const cv::Rect& still, std::vector<cv::Mat>* masks) {
  std::vector<cv::Mat> samples;
  for (int k = 0; k < count; ++k) {
    cv::Mat blob = cv::Mat::zeros(scene.size(), CV_8U);
    cv::circle(blob, cv::Point(10 + 12 * k, 30 + 3 * k), 9, cv::Scalar(255), cv::FILLED, cv::LINE_8);
    if (!still.empty()) cv::rectangle(blob, still, cv::Scalar(255), cv::FILLED);
    cv::Mat image = scene.clone();
    image.setTo(cv::Scalar(60, 85, 175), blob);
    samples.push_back(image);
    if (masks) masks->push_back(blob);
  }
  return samples;
}

cv::Mat TexturedScene() {
  cv::Mat scene(90, 200, CV_8UC3);
  cv::RNG texture(17);
  texture.fill(scene, cv::RNG::UNIFORM, cv::Scalar(90, 120, 100), cv::Scalar(130, 160, 140));
  return scene;
}

// Without noise the background's samples of a pixel agree exactly, and the
// disc's, at most two of 15, never outnumber them: the true scene everywhere,
// also where the disc passed.
TEST(PixelBackground, TheTrueSceneWhereAMovingBlobPassed) {
  const cv::Mat scene = TexturedScene();
  const std::vector<cv::Mat> samples = MovingBlob(scene, 15, cv::Rect(), nullptr);
  cv::Mat known;
  const cv::Mat background = PixelBackground(samples, nullptr, 3.0, &known);
  cv::Mat differs;
  cv::compare(background, scene, differs, cv::CMP_NE);
  EXPECT_EQ(cv::countNonZero(differs.reshape(1)), 0);
  EXPECT_EQ(cv::countNonZero(known != 15), 0);
}

// With the blobs excluded, `known` counts the samples that show the scene;
// the square covered in every sample is unknown (0, left at 0), and the
// rest is the true scene.
TEST(PixelBackground, CountsTheSamplesThatShowTheSceneAndZeroWhereNoneDoes) {
  const cv::Mat scene = TexturedScene();
  const cv::Rect still(150, 60, 20, 15);
  std::vector<cv::Mat> masks;
  const std::vector<cv::Mat> samples = MovingBlob(scene, 15, still, &masks);
  cv::Mat known;
  const cv::Mat background = PixelBackground(samples, &masks, 3.0, &known);
  cv::Mat expected_known(scene.size(), CV_32S, cv::Scalar(15));
  for (const cv::Mat& mask : masks) cv::subtract(expected_known, cv::Scalar(1), expected_known, mask);
  EXPECT_EQ(cv::countNonZero(known != expected_known), 0);
  EXPECT_EQ(cv::countNonZero(known(still)), 0);
  EXPECT_EQ(cv::countNonZero(known == 0), still.area());
  cv::Mat expected = scene.clone();
  expected(still).setTo(cv::Scalar::all(0));
  cv::Mat differs;
  cv::compare(background, expected, differs, cv::CMP_NE);
  EXPECT_EQ(cv::countNonZero(differs.reshape(1)), 0);
}

// The unknown square is filled from the scene around it: a uniform scene
// exactly, a two-tone scene within its two colours; known pixels stay.
TEST(FillUnknown, FillsWhatNoSampleShowsFromAround) {
  cv::Mat image(60, 80, CV_8UC3, cv::Scalar(100, 150, 200));
  const cv::Rect hole(30, 20, 12, 9);
  cv::Mat unknown = cv::Mat::zeros(image.size(), CV_8U);
  unknown(hole).setTo(255);
  cv::Mat filled = image.clone();
  filled(hole).setTo(cv::Scalar(60, 85, 175));
  FillUnknown(filled, unknown);
  cv::Mat differs;
  cv::compare(filled, image, differs, cv::CMP_NE);
  EXPECT_EQ(cv::countNonZero(differs.reshape(1)), 0);

  cv::Mat two_tone = image.clone();
  two_tone.colRange(36, 80).setTo(cv::Scalar(20, 40, 60));
  cv::Mat before = two_tone.clone();
  two_tone(hole).setTo(cv::Scalar(255, 255, 255));
  FillUnknown(two_tone, unknown);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b v = two_tone.at<cv::Vec3b>(y, x);
      if (!hole.contains(cv::Point(x, y))) {
        EXPECT_EQ(v, before.at<cv::Vec3b>(y, x)) << "known pixel (" << x << ", " << y << ")";
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(v[c], std::min(before.at<cv::Vec3b>(0, 0)[c], before.at<cv::Vec3b>(0, 79)[c]));
        EXPECT_LE(v[c], std::max(before.at<cv::Vec3b>(0, 0)[c], before.at<cv::Vec3b>(0, 79)[c]));
      }
    }
  }
}

// Nothing to fill from: the image as it was.
TEST(FillUnknown, LeavesAnImageWithNothingKnown) {
  cv::Mat image(20, 30, CV_8UC3, cv::Scalar(1, 2, 3));
  FillUnknown(image, cv::Mat(image.size(), CV_8U, cv::Scalar(255)));
  cv::Mat differs;
  cv::compare(image, cv::Mat(image.size(), CV_8UC3, cv::Scalar(1, 2, 3)), differs, cv::CMP_NE);
  EXPECT_EQ(cv::countNonZero(differs.reshape(1)), 0);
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
  const cv::Mat background = EstimateBackground(StoneSceneSamples(21), Eigen::Vector2d(0, 70), {});
  ExpectStoneKeptAndBaseFilled(background, [](cv::Scalar c) { return c; });
}

TEST(EstimateBackground, TheSameInGrey) {
  std::vector<cv::Mat> grey;
  for (const cv::Mat& sample : StoneSceneSamples(21)) {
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
// StoneSceneSamples() with fresh noise; with `moving_pebble`, a dark pebble rolls
// along the bottom of the scene, far from the arm.
std::vector<cv::Mat> StillSamples(int count, bool moving_pebble) {
  const cv::Mat still = StoneSceneSamples(2).front();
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
  EXPECT_TRUE(EstimateBackground({StoneSceneSamples(2).front()}, Eigen::Vector2d(0, 70), {}).empty());
}

TEST(EstimateBackground, NoneWhenNothingMoves) {
  EXPECT_TRUE(EstimateBackground(StillSamples(15, false), Eigen::Vector2d(0, 70), {}).empty());
}

TEST(EstimateBackground, NoneWhenTheArmHoldsStillWhileSomethingElseMoves) {
  EXPECT_TRUE(EstimateBackground(StillSamples(15, true), Eigen::Vector2d(0, 70), {}).empty());
}

}  // namespace
}  // namespace octoarm::tracking
