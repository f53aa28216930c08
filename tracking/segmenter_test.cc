// The segmenter (tracking/segmenter.h) without a background: the frame's
// own colour model.

#include "tracking/segmenter.h"

#include <gtest/gtest.h>

#include <vector>

#include "tracking/test_scenes.h"

namespace octoarm::tracking {
namespace {

// Without a background the frame's own colour model finds the arm: its
// still part and its sweep, suckers included, and not the stone beside it.
TEST(Segmenter, PerFrameColourModelWithoutBackground) {
  const cv::Mat frame = StoneSceneSamples(21)[10];  // the distal part straight along +x.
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
