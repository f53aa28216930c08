#include "core/polyline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace octoarm {
namespace {

using Vec = Eigen::Vector2d;

TEST(ProjectOntoSegment, InsideBeyondEitherEndAndOnADegenerateSegment) {
  const SegmentProjection inside = ProjectOntoSegment({1, 2}, {0, 0}, {4, 0});
  EXPECT_DOUBLE_EQ(inside.fraction, 0.25);
  EXPECT_DOUBLE_EQ(inside.squared_distance, 4.0);
  EXPECT_EQ(inside.nearest, Vec(1, 0));
  EXPECT_DOUBLE_EQ(ProjectOntoSegment({-3, 4}, {0, 0}, {4, 0}).fraction, 0.0);
  EXPECT_DOUBLE_EQ(ProjectOntoSegment({-3, 4}, {0, 0}, {4, 0}).squared_distance, 25.0);
  EXPECT_DOUBLE_EQ(ProjectOntoSegment({7, 4}, {0, 0}, {4, 0}).fraction, 1.0);
  const SegmentProjection point = ProjectOntoSegment({3, 4}, {0, 0}, {0, 0});
  EXPECT_EQ(point.fraction, 0.0);
  EXPECT_DOUBLE_EQ(point.squared_distance, 25.0);
}

TEST(ProjectOntoPolyline, TheNearestSegmentAndTheProximalOneOnATie) {
  const std::vector<Vec> l_shape = {{0, 0}, {2, 0}, {2, 2}};
  const PolylineProjection p = ProjectOntoPolyline(Vec(3, 1.5), l_shape);
  EXPECT_EQ(p.segment, 1);
  EXPECT_DOUBLE_EQ(p.fraction, 0.75);
  EXPECT_DOUBLE_EQ(p.distance, 1.0);
  // The corner (2, 0) lies on both segments, at distance 0: the first one wins the tie.
  EXPECT_EQ(ProjectOntoPolyline(Vec(2, 0), l_shape).segment, 0);
  EXPECT_DOUBLE_EQ(ProjectOntoPolyline(Vec(2, 0), l_shape).fraction, 1.0);
  // A NaN point is nearer to no segment: the start is returned, never a segment before it.
  const PolylineProjection undefined = ProjectOntoPolyline(Vec(std::nan(""), 0), l_shape);
  EXPECT_EQ(undefined.segment, 0);
  EXPECT_EQ(undefined.fraction, 0.0);

  Eigen::Matrix2Xd columns(2, 3);
  columns << 0, 2, 2, 0, 0, 2;
  const PolylineProjection q = ProjectOntoPolyline(Vec(3, 1.5), columns);
  EXPECT_EQ(q.segment, 1);
  EXPECT_DOUBLE_EQ(q.distance, 1.0);
}

TEST(ProjectOntoPolyline, OnePointAndNone) {
  const PolylineProjection one = ProjectOntoPolyline(Vec(3, 4), std::vector<Vec>{{0, 0}});
  EXPECT_EQ(one.segment, 0);
  EXPECT_DOUBLE_EQ(one.distance, 5.0);
  const PolylineProjection none = ProjectOntoPolyline(Vec(3, 4), std::vector<Vec>{});
  EXPECT_EQ(none.segment, -1);
  EXPECT_EQ(none.distance, std::numeric_limits<double>::infinity());
}

TEST(Polyline, LengthResampleAndCut) {
  const std::vector<Vec> l_shape = {{0, 0}, {3, 0}, {3, 1}};
  EXPECT_DOUBLE_EQ(PolylineLength(l_shape), 4.0);
  const std::vector<Vec> five = ResampleUniform(l_shape, 5);
  ASSERT_EQ(five.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    // Arc length k along the L.
    const Vec expected = k <= 3 ? Vec(k, 0) : Vec(3, k - 3);
    EXPECT_NEAR((five[k] - expected).norm(), 0.0, 1e-12) << k;
  }
  const std::vector<Vec> cut = CutPolyline(l_shape, 2.0);
  ASSERT_EQ(cut.size(), 3u);
  EXPECT_NEAR((cut[1] - Vec(1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((cut[2] - Vec(2, 0)).norm(), 0.0, 1e-12);
  // Shorter than the cut: all of it, resampled to its own point count.
  const std::vector<Vec> whole = CutPolyline({{0, 0}, {1, 0}, {4, 0}}, 10.0);
  ASSERT_EQ(whole.size(), 3u);
  EXPECT_NEAR((whole[1] - Vec(2, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(whole[2], Vec(4, 0));
}

}  // namespace
}  // namespace octoarm
