#include "core/camera.h"

#include <gtest/gtest.h>

#include <random>

namespace octoarm {
namespace {

TEST(Camera, LabAxesMapAsSpecSays) {
  // Base at (40, 200) px, arm pointing right, 0.5 mm per pixel.
  const Camera camera(0.0005, {40, 200}, {1, 0});
  EXPECT_TRUE(camera.PixelFromLab({0, 0}).isApprox(Eigen::Vector2d(40, 200)));
  // 1 cm along the arm = 20 px right; 1 cm to its left = 20 px up the image.
  EXPECT_TRUE(camera.PixelFromLab({0.01, 0}).isApprox(Eigen::Vector2d(60, 200)));
  EXPECT_TRUE(camera.PixelFromLab({0, 0.01}).isApprox(Eigen::Vector2d(40, 180)));
  // An arm pointing down the image: its left is image +x.
  const Camera down(0.001, {0, 0}, {0, 5});
  EXPECT_TRUE(down.PixelFromLab({0, 0.01}).isApprox(Eigen::Vector2d(10, 0)));
}

TEST(Camera, RoundTripIsExact) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    const Camera camera(1e-4 + 1e-3 * (u(rng) + 1), {300 * u(rng), 300 * u(rng)}, {u(rng), u(rng) + 1.5});
    const Eigen::Vector2d lab(0.2 * u(rng), 0.2 * u(rng));
    EXPECT_LT((camera.LabFromPixel(camera.PixelFromLab(lab)) - lab).norm(), 1e-12);
    const Eigen::Vector2d pixel(640 * u(rng), 480 * u(rng));
    EXPECT_LT((camera.PixelFromLab(camera.LabFromPixel(pixel)) - pixel).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace octoarm
