// The scene around the arm: obstacle discs (drawn where the camera puts
// them, under or over the arm, part of background.png), the camera chosen
// from the motion when the render section leaves it unset, and the shapes of
// the arm's proximal end (render.base_end).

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

// A camera for the base ends: 0.5 mm/px, so r(0) = 20 px and the default
// mantle's semi-axes 40 and 28 px; a flat tank and flat skin, so a colour
// depends on the geometry alone; no noise.
RenderParameters BaseEndRender(const std::string& end) {
  RenderParameters render;
  render.meters_per_pixel = 0.0005;
  render.base_px = {200, 240};
  render.sensor_noise_sigma = 0;
  render.textured_background = false;
  render.skin_texture = false;
  render.suckers = 0;
  render.format = "png";
  render.base_end = end;
  return render;
}

// One frame of a straight arm along lab `angle`, and what it is compared with.
struct StraightArmFrame {
  cv::Mat frame, background;
  Eigen::Vector2d base_px, tangent_px, left_px;  // the base, the arm's direction and its lab-left, in pixels.
  ArmOutline outline;                            // as drawn.
};
StraightArmFrame FilmStraightArm(const RenderParameters& render, double angle = 0.0) {
  const RodParameters rod;
  std::mt19937_64 rng(render.seed);
  const FrameRenderer renderer(rod, render, {}, rng);
  const ArmPose pose = InterpolatePose(ArcArm(rod.length_m, 0, 0, 0.1, 1, angle), 0);
  const Camera& camera = renderer.camera();
  StraightArmFrame filmed;
  filmed.frame = renderer.Render({pose}, {}, 1.0, 3);
  filmed.background = renderer.background();
  filmed.base_px = camera.PixelFromLab(Eigen::Vector2d::Zero());
  filmed.tangent_px = (camera.PixelFromLab({std::cos(angle), std::sin(angle)}) - filmed.base_px).normalized();
  filmed.left_px = (camera.PixelFromLab({-std::sin(angle), std::cos(angle)}) - filmed.base_px).normalized();
  filmed.outline = renderer.Outline(pose);
  return filmed;
}

// How far the frame is from the empty scene at `p` [grey levels].
double ChangeAt(const StraightArmFrame& filmed, const Eigen::Vector2d& p) {
  return cv::norm(PixelAt(filmed.frame, p) - PixelAt(filmed.background, p));
}

double CoverageArea(const ArmOutline& outline, cv::Size image) {
  return cv::sum(RenderCoverageMask(outline, image, 4))[0];
}

TEST(BaseEnd, CutEndsTheBodyFlatAtTheBase) {
  const StraightArmFrame cut = FilmStraightArm(BaseEndRender("cut"));
  const Eigen::Vector2d& t = cut.tangent_px;
  EXPECT_EQ(ChangeAt(cut, cut.base_px - t), 0.0);  // the pixel just behind the base: the tank.
  EXPECT_GT(ChangeAt(cut, cut.base_px + t), 30);
  EXPECT_EQ(cut.outline.center_px.front(), cut.base_px);
  EXPECT_FALSE(cut.outline.round_base);
  EXPECT_FALSE(cut.outline.mantle);
}

TEST(BaseEnd, RoundCapsTheBaseWithAHalfDiscOfTheBaseRadius) {
  const StraightArmFrame round = FilmStraightArm(BaseEndRender("round"));
  const StraightArmFrame cut = FilmStraightArm(BaseEndRender("cut"));
  const double r0 = RodParameters{}.base_radius_m / 0.0005;  // 20 px.
  const Eigen::Vector2d &t = round.tangent_px, &n = round.left_px;
  for (double slant : {0.0, 0.7, -0.7}) {
    const Eigen::Vector2d back = -(std::cos(slant) * t + std::sin(slant) * n);
    EXPECT_GT(ChangeAt(round, round.base_px + 0.9 * r0 * back), 30) << slant;
    EXPECT_EQ(ChangeAt(round, round.base_px + 1.1 * r0 * back), 0.0) << slant;
    EXPECT_EQ(ChangeAt(cut, cut.base_px + 0.9 * r0 * back), 0.0) << slant;
  }
  // The cap adds pi r(0)^2 / 2 to the body.
  const double added = CoverageArea(round.outline, round.frame.size()) - CoverageArea(cut.outline, cut.frame.size());
  std::cout << "round cap: " << added << " px^2, half disc " << 0.5 * std::numbers::pi * r0 * r0 << "\n";
  EXPECT_NEAR(added / (0.5 * std::numbers::pi * r0 * r0), 1.0, 0.01);
  // Its pixels are the skin at s = 0.
  const cv::Rect roi = round.outline.Bounds(round.frame.size());
  const cv::Mat coverage = RasterizeArmCoverage(round.outline, roi, 4);
  cv::Mat s_m, w;
  MaterialCoordinates(round.outline, roi, coverage, s_m, w);
  for (double back : {2.0, 10.0, 18.0}) {
    const Eigen::Vector2d p = round.base_px - back * t + 5 * n;
    EXPECT_EQ(s_m.at<float>(static_cast<int>(p.y()) - roi.y, static_cast<int>(p.x()) - roi.x), 0.0f) << back;
  }
}

TEST(BaseEnd, BodyHidesTheArmsRootUnderAMantleThatTurnsWithTheBase) {
  const double angle = 0.5;
  const StraightArmFrame body = FilmStraightArm(BaseEndRender("body"), angle);
  const StraightArmFrame cut = FilmStraightArm(BaseEndRender("cut"), angle);
  const Eigen::Vector2d &t = body.tangent_px, &n = body.left_px;
  const double a = 0.02 / 0.0005, b = 0.014 / 0.0005;  // the default semi-axes: 40 and 28 px.
  // Centred one semi-axis behind the base (the default offset), the major axis along the base's tangent.
  const Eigen::Vector2d centre = body.base_px - a * t;
  ASSERT_TRUE(body.outline.mantle);
  EXPECT_LT((body.outline.mantle->center_px - centre).norm(), 1e-9);
  EXPECT_LT((body.outline.mantle->axis_px - t).norm(), 1e-9);
  // Unlike the tank, and not part of the empty scene.
  std::cout << "mantle centre " << PixelAt(body.frame, centre) << " over the tank's "
            << PixelAt(body.background, centre) << "\n";
  EXPECT_GT(ChangeAt(body, centre), 30);
  EXPECT_EQ(cv::norm(body.background, cut.background, cv::NORM_INF), 0.0);
  // a along the tangent, b across it.
  for (const Eigen::Vector2d& axis : {Eigen::Vector2d(-a * t), Eigen::Vector2d(b * n), Eigen::Vector2d(-b * n)}) {
    const Eigen::Vector2d unit = axis.normalized();
    EXPECT_GT(ChangeAt(body, centre + axis - 2 * unit), 20) << axis.transpose();
    EXPECT_EQ(ChangeAt(body, centre + axis + 2 * unit), 0.0) << axis.transpose();
  }
  // Its area is pi a b.
  const cv::Rect roi = body.outline.mantle->Bounds(body.frame.size());
  const double area = cv::sum(RasterizeEllipseCoverage(*body.outline.mantle, roi, 4))[0] / 255;
  std::cout << "mantle: " << area << " px^2, pi a b " << std::numbers::pi * a * b << "\n";
  EXPECT_NEAR(area / (std::numbers::pi * a * b), 1.0, 0.01);
  // The root is hidden: behind the base, along the axis to the mantle's far
  // end, the mantle's colour (a dome's, the same at the point mirrored
  // through the centre), neither the tank nor the arm.
  const cv::Vec3d arm = PixelAt(cut.frame, cut.base_px + 10 * t);
  for (double d = 2; d <= 2 * a - 2; d += 4) {
    const Eigen::Vector2d p = body.base_px - d * t;
    EXPECT_GT(ChangeAt(body, p), 20) << d;
    EXPECT_GT(cv::norm(PixelAt(body.frame, p) - arm), 12) << d;
    EXPECT_LT(cv::norm(PixelAt(body.frame, p) - PixelAt(body.frame, 2 * centre - p)), 8) << d;
  }
  EXPECT_EQ(ChangeAt(body, body.base_px - (2 * a + 2) * t), 0.0);  // nothing of the arm behind the mantle.
  // Just behind the base, beside the axis, the mantle is narrower than the
  // arm: the arm's sides run on into it, where a cut end would show the tank.
  for (double across : {-15.0, 15.0}) {
    const Eigen::Vector2d p = body.base_px - 3 * t + across * n;
    EXPECT_GT(ChangeAt(body, p), 20) << across;
    EXPECT_EQ(ChangeAt(cut, p), 0.0) << across;
  }
  // Where the arm leaves the mantle it is the arm as filmed without one.
  for (double across : {-15.0, 0.0, 15.0}) {
    const Eigen::Vector2d p = body.base_px + 3 * t + across * n;
    EXPECT_LT(cv::norm(PixelAt(body.frame, p) - PixelAt(cut.frame, p)), 2) << across;
  }
}

TEST(BaseEnd, EdgeCarriesTheArmOutThroughTheImageBorder) {
  for (const Eigen::Vector2d& direction : {Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 0.4)}) {
    RenderParameters render = BaseEndRender("edge");
    render.base_px = Eigen::Vector2d(0, 240);
    render.base_direction_px = direction;
    const StraightArmFrame edge = FilmStraightArm(render);
    render.base_end = "cut";
    const StraightArmFrame cut = FilmStraightArm(render);
    const cv::Mat mask = RenderCoverageMask(edge.outline, edge.frame.size(), 4);
    const cv::Mat cut_mask = RenderCoverageMask(cut.outline, cut.frame.size(), 4);
    // The border column is arm at the base's row; cut, only its inner half is.
    EXPECT_EQ(mask.at<float>(240, 0), 1.0f) << direction.transpose();
    EXPECT_NEAR(cut_mask.at<float>(240, 0), 0.5f, 0.01) << direction.transpose();
    EXPECT_GT(ChangeAt(edge, {0, 240}), 30) << direction.transpose();
    // The continued piece starts beyond the border, behind the base (s < 0).
    EXPECT_LT(edge.outline.center_px.front().x(), -0.5);
    EXPECT_LT(edge.outline.s_m.front(), 0.0);
    // In front of the base the body is the same.
    EXPECT_EQ(cv::norm(mask.colRange(20, mask.cols), cut_mask.colRange(20, mask.cols), cv::NORM_INF), 0.0);
  }
}

TEST(BaseEnd, EdgeFramingPutsTheBaseOnTheBorderTheArmEntersThrough) {
  const RodParameters rod;
  const ArmTrajectory arm = ArcArm(rod.length_m, 0, 6, 0.05, 21);  // curls left by up to 1.2 rad.
  RenderParameters render;                                         // 640 x 480, camera unset.
  render.base_end = "edge";
  struct Case {
    Eigen::Vector2d direction;
    int axis;  // the image axis the base is pinned on.
    double border;
  };
  for (const Case& c : {Case{{1, 0}, 0, 0}, Case{{-1, 0.3}, 0, 639}, Case{{0, -1}, 1, 479}, Case{{0.3, 1}, 1, 0}}) {
    render.base_direction_px = c.direction;
    const RenderParameters framed = FrameMotion(render, arm, rod);
    ASSERT_TRUE(framed.base_px && framed.meters_per_pixel);
    EXPECT_EQ((*framed.base_px)[c.axis], c.border) << c.direction.transpose();
    // The whole movement in front of the border is in the picture, and fills it.
    const Camera camera(*framed.meters_per_pixel, *framed.base_px, c.direction);
    Eigen::Vector2d low(1e9, 1e9), high(-1e9, -1e9);
    for (const ArmFrame& frame : arm.frames) {
      for (std::size_t i = 0; i < frame.x_m.size(); ++i) {
        const Eigen::Vector2d p = camera.PixelFromLab({frame.x_m[i], frame.y_m[i]});
        low = low.cwiseMin(p);
        high = high.cwiseMax(p);
      }
    }
    std::cout << c.direction.transpose() << ": base " << framed.base_px->transpose() << ", " << *framed.meters_per_pixel
              << " m/px, the arm spans [" << low.transpose() << "] to [" << high.transpose() << "]\n";
    EXPECT_GE(low.minCoeff(), -0.5) << c.direction.transpose();
    EXPECT_LE(high.x(), 639.5) << c.direction.transpose();
    EXPECT_LE(high.y(), 479.5) << c.direction.transpose();
    EXPECT_GT(std::max((high.x() - low.x()) / 640, (high.y() - low.y()) / 480), 0.6) << c.direction.transpose();
  }
  // A given base_px is kept.
  render.base_px = Eigen::Vector2d(10, 200);
  EXPECT_EQ(*FrameMotion(render, arm, rod).base_px, Eigen::Vector2d(10, 200));
}

TEST(BaseEnd, SessionBaseIsTheRodsBaseAndTheFramingHoldsTheMantle) {
  const TempDir temp;
  const RodParameters rod;
  const ArmTrajectory arm = ArcArm(rod.length_m, 0, 4, 0.05, 3);
  RenderParameters render;  // camera unset.
  render.format = "png";
  render.fps = 20;
  for (const char* end : {"body", "edge"}) {
    render.base_end = end;
    RenderSession(arm, rod, render, (temp.path() / end).string());
    const Session session = io::LoadSession((temp.path() / end).string());
    const nlohmann::json truth = ReadJson(temp.path() / end / "truth.json");
    const nlohmann::json& first = truth["frames"][0]["centerline_px"][0];
    EXPECT_LT((Eigen::Vector2d(first[0], first[1]) - session.base_px).norm(), 1e-9) << end;
    EXPECT_EQ(truth["render"]["base_end"], end);
  }
  // The mantle reaches two semi-axes behind the base: the framing keeps it in view.
  const Session body = io::LoadSession((temp.path() / "body").string());
  const Camera camera(body.meters_per_pixel, body.base_px, {1, 0});
  const double back_px = camera.PixelFromLab({-2 * render.body_radii_m.x(), 0}).x();
  std::cout << "body: base " << body.base_px.transpose() << ", the mantle's far end at x = " << back_px << "\n";
  EXPECT_GT(back_px, 0);
  EXPECT_EQ(io::LoadSession((temp.path() / "edge").string()).base_px.x(), 0.0);
}

}  // namespace
}  // namespace octoarm::synth
