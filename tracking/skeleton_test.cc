// Thin() against cv::ximgproc::thinning: the same pixels on random blobs and
// rendered-arm-like masks, both methods.
#include "tracking/skeleton.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

namespace octoarm::tracking {
namespace {

cv::Mat Reference(const cv::Mat& mask, ThinningMethod method) {
  cv::Mat padded, thin;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::ximgproc::thinning(
      padded, thin,
      method == ThinningMethod::kGuoHall ? cv::ximgproc::THINNING_GUOHALL : cv::ximgproc::THINNING_ZHANGSUEN);
  return thin(cv::Rect(1, 1, mask.cols, mask.rows)).clone();
}

TEST(Thin, MatchesXimgprocOnRandomMasks) {
  cv::RNG rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    cv::Mat mask = cv::Mat::zeros(60 + trial, 80, CV_8U);
    for (int k = 0; k < 6; ++k) {
      const cv::Point a(rng.uniform(0, mask.cols), rng.uniform(0, mask.rows));
      const cv::Point b(rng.uniform(0, mask.cols), rng.uniform(0, mask.rows));
      cv::line(mask, a, b, cv::Scalar(255), rng.uniform(1, 12));
      cv::circle(mask, a, rng.uniform(1, 8), cv::Scalar(255), cv::FILLED);
    }
    if (trial % 3 == 0) {  // speckle and holes touching the edges.
      for (int k = 0; k < 200; ++k) mask.at<std::uint8_t>(rng.uniform(0, mask.rows), rng.uniform(0, mask.cols)) ^= 255;
    }
    for (ThinningMethod method : {ThinningMethod::kZhangSuen, ThinningMethod::kGuoHall}) {
      const cv::Mat expected = Reference(mask, method);
      const cv::Mat actual = Thin(mask, method);
      ASSERT_EQ(cv::countNonZero(expected != actual), 0) << "trial " << trial;
    }
  }
}

TEST(Thin, EmptyAndFull) {
  for (ThinningMethod method : {ThinningMethod::kZhangSuen, ThinningMethod::kGuoHall}) {
    cv::Mat empty = cv::Mat::zeros(5, 7, CV_8U);
    EXPECT_EQ(cv::countNonZero(Thin(empty, method)), 0);
    cv::Mat full(9, 11, CV_8U, cv::Scalar(255));
    EXPECT_EQ(cv::countNonZero(Thin(full, method) != Reference(full, method)), 0);
  }
}

}  // namespace
}  // namespace octoarm::tracking
