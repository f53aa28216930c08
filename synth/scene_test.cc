// The scene around the arm: obstacle discs (drawn where the camera puts
// them, under or over the arm, part of background.png) and the camera chosen
// from the motion when the render section leaves it unset.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "core/io/session_io.h"
#include "synth/frame_renderer.h"
#include "synth/renderer.h"
#include "tests/testing/temp_dir.h"

namespace octoarm::synth {
namespace {

namespace fs = std::filesystem;
using octoarm::testing::TempDir;

// An arm of constant curvature k0 + k1 t, pointing along `angle` from a base
// at base0 + base_velocity t, sampled every dt.
ArmTrajectory ArcArm(double length, double k0, double k1, double dt, int frames, double angle = 0.0,
                     Eigen::Vector2d base_velocity = Eigen::Vector2d::Zero()) {
  ArmTrajectory trajectory;
  constexpr int kElements = 60;
  for (int i = 0; i <= kElements; ++i) trajectory.s_m.push_back(length * i / kElements);
  for (int f = 0; f < frames; ++f) {
    ArmFrame frame;
    frame.t_s = f * dt;
    const double k = k0 + k1 * frame.t_s;
    for (double s : trajectory.s_m) {
      const Eigen::Vector2d local = std::abs(k) < 1e-12
                                        ? Eigen::Vector2d(s, 0.0)
                                        : Eigen::Vector2d(std::sin(k * s) / k, (1 - std::cos(k * s)) / k);
      const Eigen::Vector2d p = Eigen::Rotation2Dd(angle) * local + frame.t_s * base_velocity;
      frame.x_m.push_back(p.x());
      frame.y_m.push_back(p.y());
      frame.kappa_per_m.push_back(k);
    }
    trajectory.frames.push_back(std::move(frame));
  }
  return trajectory;
}

// A quiet camera: no noise, flicker or texture clutter to confuse a pixel comparison.
RenderParameters QuietRender() {
  RenderParameters render;
  render.width_px = 320;
  render.height_px = 240;
  render.meters_per_pixel = 0.001;
  render.base_px = {40, 160};
  render.sensor_noise_sigma = 0;
  render.format = "png";
  return render;
}

cv::Vec3d PixelAt(const cv::Mat& image, const Eigen::Vector2d& p) {
  return cv::Vec3d(image.at<cv::Vec3b>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x()))));
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(Scene, AnObstacleIsAGreyStoneWhereTheCameraPutsIt) {
  const RodParameters rod;
  const RenderParameters render = QuietRender();
  const Obstacle disc{{0.1, 0.06}, 0.015};  // beside the straight arm, clear of it.
  std::mt19937_64 rng_a(render.seed), rng_b(render.seed);
  const FrameRenderer empty(rod, render, render.marks.ArcLengths(rod.length_m), rng_a);
  const FrameRenderer scene(rod, render, render.marks.ArcLengths(rod.length_m), rng_b, {disc});
  const ArmPose straight = InterpolatePose(ArcArm(rod.length_m, 0, 0, 0.1, 1), 0);
  const cv::Mat without = empty.Render({straight}, {}, 1.0, 3);
  const cv::Mat with = scene.Render({straight}, {}, 1.0, 3);
  const Eigen::Vector2d centre = scene.camera().PixelFromLab(disc.center_m);
  const double radius_px = disc.radius_m / *render.meters_per_pixel;
  EXPECT_EQ(centre, Eigen::Vector2d(140, 100));  // (40 + 100, 160 - 60).
  const cv::Vec3d stone = PixelAt(with, centre);
  const double change = cv::norm(stone - PixelAt(without, centre));
  std::cout << "disc centre " << stone << " over the tank's " << PixelAt(without, centre) << ": change " << change
            << " grey levels\n";
  EXPECT_GT(change, 30);
  // Grey: the channels within a few levels of each other, a mid-to-light stone.
  EXPECT_LT(std::abs(stone[0] - stone[2]), 20);
  EXPECT_GT(stone[1], 100);
  EXPECT_LT(stone[1], 200);
  // Shaded: brighter towards the upper left than towards the lower right.
  const Eigen::Vector2d diagonal = 0.6 * radius_px * Eigen::Vector2d(1, 1).normalized();
  const double lit = cv::sum(PixelAt(with, centre - diagonal))[0], dark = cv::sum(PixelAt(with, centre + diagonal))[0];
  std::cout << "upper-left " << lit << ", lower-right " << dark << " (sum of BGR)\n";
  EXPECT_GT(lit, dark + 30);
  // Anti-aliased: partly covered pixels along the edge, and nothing changed beyond it.
  cv::Mat diff;
  cv::absdiff(with, without, diff);
  int edge = 0, outside = 0;
  for (int y = 0; y < diff.rows; ++y) {
    for (int x = 0; x < diff.cols; ++x) {
      const double r = (Eigen::Vector2d(x, y) - centre).norm();
      const bool changed = diff.at<cv::Vec3b>(y, x) != cv::Vec3b(0, 0, 0);
      if (r > radius_px + 1) outside += changed;
      if (std::abs(r - radius_px) < 0.5) {
        const cv::Vec3d p(with.at<cv::Vec3b>(y, x)), bg(without.at<cv::Vec3b>(y, x)), in = stone;
        edge += cv::norm(p - bg) > 3 && cv::norm(p - in) > 3;  // neither the tank nor the stone: a blend.
      }
    }
  }
  std::cout << edge << " blended edge pixels, " << outside << " changed pixels outside the disc\n";
  EXPECT_GT(edge, 20);
  EXPECT_EQ(outside, 0);
  // The empty scene holds the stone, and the frame is that scene where the arm is not.
  EXPECT_EQ(PixelAt(scene.background(), centre), stone);
  // The same seed draws the same stone.
  std::mt19937_64 rng_c(render.seed);
  const FrameRenderer again(rod, render, render.marks.ArcLengths(rod.length_m), rng_c, {disc});
  EXPECT_EQ(cv::norm(again.background(), scene.background(), cv::NORM_INF), 0.0);
}

TEST(Scene, TheArmPassesInFrontOfAnObstacleUnlessItIsDrawnAboveTheArm) {
  const RodParameters rod;
  RenderParameters render = QuietRender();
  const Obstacle disc{{0.1, 0.0}, 0.015};  // on the straight arm's centerline.
  const ArmPose straight = InterpolatePose(ArcArm(rod.length_m, 0, 0, 0.1, 1), 0);
  auto frame_and_scene = [&](bool above, const std::vector<Obstacle>& obstacles) {
    render.obstacles_above_arm = above;
    std::mt19937_64 rng(render.seed);
    const FrameRenderer renderer(rod, render, render.marks.ArcLengths(rod.length_m), rng, obstacles);
    return std::pair{renderer.Render({straight}, {}, 1.0, 3), renderer.background()};
  };
  const auto [arm_only, tank] = frame_and_scene(false, {});
  const auto [under, under_scene] = frame_and_scene(false, {disc});
  const auto [over, over_scene] = frame_and_scene(true, {disc});
  const Eigen::Vector2d crossing(140, 160);  // the arm's centerline at s = 0.1 m, the disc's centre.
  const cv::Vec3d arm = PixelAt(arm_only, crossing), stone = PixelAt(under_scene, crossing);
  std::cout << "at the crossing: arm " << arm << ", stone " << stone << ", under " << PixelAt(under, crossing)
            << ", above " << PixelAt(over, crossing) << "\n";
  ASSERT_GT(cv::norm(arm - stone), 30);
  EXPECT_EQ(PixelAt(under, crossing), arm);
  EXPECT_EQ(PixelAt(over, crossing), stone);
  // Either way the empty scene is the same: tank and stone, no arm.
  EXPECT_EQ(cv::norm(under_scene, over_scene, cv::NORM_INF), 0.0);
  EXPECT_EQ(PixelAt(over, {140, 60}), PixelAt(tank, {140, 60}));  // far from both.
}

TEST(Scene, BackgroundPngHoldsTheObstacles) {
  const TempDir temp;
  const RodParameters rod;
  const ArmTrajectory arm = ArcArm(rod.length_m, 0, 10, 0.05, 5);
  SynthOptions options;
  RenderSession(arm, rod, QuietRender(), (temp.path() / "empty").string(), options);
  options.obstacles = {{{0.15, -0.05}, 0.012}, {{0.05, 0.07}, 0.01}};
  RenderSession(arm, rod, QuietRender(), (temp.path() / "stones").string(), options);
  const cv::Mat empty = cv::imread((temp.path() / "empty" / "background.png").string());
  const cv::Mat stones = cv::imread((temp.path() / "stones" / "background.png").string());
  const nlohmann::json truth = ReadJson(temp.path() / "stones" / "truth.json");
  ASSERT_EQ(truth["obstacles_px"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const Eigen::Vector2d centre(truth["obstacles_px"][k]["center_px"][0], truth["obstacles_px"][k]["center_px"][1]);
    EXPECT_NEAR(truth["obstacles_px"][k]["radius_px"].get<double>(), options.obstacles[k].radius_m / 0.001, 1e-9);
    EXPECT_GT(cv::norm(PixelAt(stones, centre) - PixelAt(empty, centre)), 30) << "obstacle " << k;
  }
  EXPECT_EQ(PixelAt(stones, {300, 20}), PixelAt(empty, {300, 20}));
  EXPECT_FALSE(ReadJson(temp.path() / "empty" / "truth.json").contains("obstacles_px"));
}

// The least distance of any truth centerline point of any frame to the
// image border (negative: outside).
double LeastBorderDistance(const nlohmann::json& truth) {
  const double width = truth["width"], height = truth["height"];
  double least = 1e9;
  for (const nlohmann::json& frame : truth["frames"]) {
    for (const nlohmann::json& p : frame["centerline_px"]) {
      const double x = p[0], y = p[1];
      least = std::min({least, x + 0.5, width - 0.5 - x, y + 0.5, height - 0.5 - y});
    }
  }
  return least;
}

TEST(Scene, AnUnsetCameraKeepsTheWholeMovementInThePicture) {
  const TempDir temp;
  const RodParameters rod;
  RenderParameters render;  // 640 x 480, camera unset.
  render.format = "png";
  render.sensor_noise_sigma = 0;
  render.fps = 10;
  struct Case {
    const char* name;
    ArmTrajectory arm;
    std::vector<Obstacle> obstacles;
  };
  const double up = std::numbers::pi / 2;
  const std::vector<Case> cases = {
      // Like data/scenarios/hole.json: straight up through a gap between two discs, then bending left.
      {"hole", ArcArm(rod.length_m, 0, 6, 0.05, 61, up), {{{-0.022, 0.08}, 0.015}, {{0.022, 0.08}, 0.015}}},
      // Like data/scenarios/obstacle.json: along x, curling up towards a target, a disc beside its path.
      {"obstacle", ArcArm(rod.length_m, 0, 8, 0.05, 61), {{{0.16, 0.045}, 0.015}}},
      // A base that drifts: the box of every frame covers it.
      {"moving_base", ArcArm(rod.length_m, 2, 4, 0.05, 41, 0.3, {0.05, -0.04}), {}},
  };
  for (const Case& c : cases) {
    SynthOptions options;
    options.obstacles = c.obstacles;
    RenderSession(c.arm, rod, render, (temp.path() / c.name).string(), options);
    const nlohmann::json truth = ReadJson(temp.path() / c.name / "truth.json");
    const Session session = io::LoadSession((temp.path() / c.name).string());
    const double mpp = truth["meters_per_pixel"];
    const double least = LeastBorderDistance(truth);
    // The arm's thickest part (its base) is in view too.
    const double base_radius_px = rod.base_radius_m / mpp;
    double low_x = 1e9, high_x = -1e9, low_y = 1e9, high_y = -1e9;
    for (const nlohmann::json& frame : truth["frames"]) {
      for (const nlohmann::json& p : frame["centerline_px"]) {
        low_x = std::min(low_x, p[0].get<double>());
        high_x = std::max(high_x, p[0].get<double>());
        low_y = std::min(low_y, p[1].get<double>());
        high_y = std::max(high_y, p[1].get<double>());
      }
    }
    const double fill = std::max((high_x - low_x) / 640, (high_y - low_y) / 480);
    std::cout << c.name << ": " << mpp << " m/px, base " << session.base_px.transpose() << ", least border distance "
              << least << " px (base radius " << base_radius_px << " px), the arm spans " << 100 * fill
              << " % of the image\n";
    EXPECT_EQ(truth["width"], 640);
    EXPECT_EQ(truth["height"], 480);
    EXPECT_GE(least, base_radius_px) << c.name;
    EXPECT_GT(fill, 0.6) << c.name;  // framed, not lost in a wide view.
    for (const nlohmann::json& disc : truth.value("obstacles_px", nlohmann::json::array())) {
      const double x = disc["center_px"][0], y = disc["center_px"][1], r = disc["radius_px"];
      EXPECT_TRUE(x - r > 0 && x + r < 639 && y - r > 0 && y + r < 479) << c.name;
    }
    // session.json's base_px is the image of the base at t = 0.
    const nlohmann::json& first = truth["frames"][0]["centerline_px"][0];
    EXPECT_LT((Eigen::Vector2d(first[0], first[1]) - session.base_px).norm(), 1e-9) << c.name;
    EXPECT_EQ(session.meters_per_pixel, mpp);
  }
}

TEST(Scene, AGivenCameraIsHonouredExactly) {
  const TempDir temp;
  const RodParameters rod;
  const ArmTrajectory arm = ArcArm(rod.length_m, 0, 6, 0.05, 21, std::numbers::pi / 2);  // leaves this view.
  RenderParameters render;
  render.format = "png";
  render.fps = 10;
  render.meters_per_pixel = 0.0005;
  render.base_px = Eigen::Vector2d(80.25, 300.5);
  render.base_direction_px = {0.6, 0.8};
  RenderSession(arm, rod, render, (temp.path() / "both").string());
  Session session = io::LoadSession((temp.path() / "both").string());
  EXPECT_EQ(session.meters_per_pixel, 0.0005);
  EXPECT_EQ(session.base_px, Eigen::Vector2d(80.25, 300.5));
  EXPECT_EQ(session.base_direction_px.value_or(Eigen::Vector2d::Zero()), Eigen::Vector2d(0.6, 0.8));
  EXPECT_EQ(ReadJson(temp.path() / "both" / "truth.json")["render"]["meters_per_pixel"], 0.0005);

  // Only the scale: kept, the movement centred.
  render.base_px.reset();
  render.meters_per_pixel = 0.0007;
  render.base_direction_px = {1, 0};
  RenderSession(arm, rod, render, (temp.path() / "scale").string());
  session = io::LoadSession((temp.path() / "scale").string());
  EXPECT_EQ(session.meters_per_pixel, 0.0007);
  EXPECT_GE(LeastBorderDistance(ReadJson(temp.path() / "scale" / "truth.json")), rod.base_radius_m / 0.0007);

  // Only the base: kept, the scale fitted around it.
  render.meters_per_pixel.reset();
  render.base_px = Eigen::Vector2d(400, 450);
  RenderSession(arm, rod, render, (temp.path() / "base").string());
  session = io::LoadSession((temp.path() / "base").string());
  EXPECT_EQ(session.base_px, Eigen::Vector2d(400, 450));
  const double least = LeastBorderDistance(ReadJson(temp.path() / "base" / "truth.json"));
  std::cout << "base given: " << session.meters_per_pixel << " m/px, least border distance " << least << " px\n";
  EXPECT_GE(least, rod.base_radius_m / session.meters_per_pixel);
}

}  // namespace
}  // namespace octoarm::synth
