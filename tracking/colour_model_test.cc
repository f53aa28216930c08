// The colour model (tracking/colour_model.h): on a synthetic image of a
// two-coloured scene and a two-coloured arm, the arm's colours are found
// and the scene's rejected, also a scene colour the arm shows now and then;
// a colour seen on neither is not arm.

#include "tracking/colour_model.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace octoarm::tracking {
namespace {

const cv::Scalar kSand(150, 170, 180);    // BGR.
const cv::Scalar kStone(170, 120, 90);    // bluish.
const cv::Scalar kSkin(60, 85, 175);      // reddish.
const cv::Scalar kSucker(235, 235, 230);  // pale.

// The arm's histogram from the pixels where `arm` is set.
ColourHistogram ArmColours(const cv::Mat& image, const cv::Mat& arm) {
  ColourHistogram colours(image.channels());
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if (arm.at<std::uint8_t>(y, x)) colours.Add(image.ptr<std::uint8_t>(y) + x * image.channels());
    }
  }
  return colours;
}

// Sand with stones; a skin-coloured bar with pale suckers and, where it
// is thin, a few sand pixels showing through (`arm` marks the bar).
cv::Mat Scene(cv::Mat& arm) {
  cv::Mat image(80, 120, CV_8UC3, kSand);
  for (int x = 10; x < 120; x += 25) cv::circle(image, cv::Point(x, 15), 7, kStone, cv::FILLED);
  arm = cv::Mat::zeros(image.size(), CV_8U);
  cv::rectangle(arm, cv::Rect(0, 40, 110, 16), cv::Scalar(255), cv::FILLED);
  image.setTo(kSkin, arm);
  for (int x = 6; x < 110; x += 12) cv::circle(image, cv::Point(x, 48), 3, kSucker, cv::FILLED);
  image(cv::Rect(100, 40, 4, 2)).setTo(kSand);
  return image;
}

TEST(ColourModel, FindsTheArmsColoursAndRejectsTheScenes) {
  cv::Mat arm;
  const cv::Mat image = Scene(arm);
  const ColourModels models = FitColourModels(ArmColours(image, arm), image, arm);
  const cv::Mat armlike = ArmlikePixels(models, image);
  ASSERT_EQ(armlike.type(), CV_8U);
  // Exactly the bar's skin and suckers; not the sand (also where it shows
  // through the bar: far more of it lies outside), nor the stones.
  cv::Mat expected = arm.clone();
  expected(cv::Rect(100, 40, 4, 2)).setTo(0);
  EXPECT_EQ(cv::countNonZero(armlike != expected), 0);
  // A colour on neither is not the arm's.
  const cv::Vec3b green(0, 255, 0);
  EXPECT_FALSE(models.Armlike(green.val));
  const cv::Vec3b skin(60, 85, 175);
  EXPECT_TRUE(models.Armlike(skin.val));
}

// 6 bits for grey: levels 4 apart are told apart.
TEST(ColourModel, GreyLevelsFourApart) {
  cv::Mat image(40, 60, CV_8UC1, cv::Scalar(108));
  cv::Mat arm = cv::Mat::zeros(image.size(), CV_8U);
  arm.rowRange(15, 25).setTo(255);
  image.setTo(104, arm);
  const cv::Mat armlike = ArmlikePixels(FitColourModels(ArmColours(image, arm), image, arm), image);
  EXPECT_EQ(cv::countNonZero(armlike != arm), 0);
}

// Histograms add by whole counts; frequencies are the normalised counts.
TEST(ColourHistogram, FrequenciesOfAddedHistograms) {
  ColourHistogram a(3), b(3);
  const cv::Vec3b skin(60, 85, 175), sucker(235, 235, 230);
  a.Add(skin.val);
  a.Add(skin.val);
  b.Add(skin.val);
  b.Add(sucker.val);
  a.Add(b);
  EXPECT_EQ(a.bins(), 4096u);
  EXPECT_DOUBLE_EQ(a.Frequency(a.Bin(skin.val)), 0.75);
  EXPECT_DOUBLE_EQ(a.Frequency(a.Bin(sucker.val)), 0.25);
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(ColourHistogram(1).empty());
  EXPECT_EQ(ColourHistogram(1).bins(), 64u);
}

}  // namespace
}  // namespace octoarm::tracking
