#include "synth/renderer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "core/camera.h"
#include "core/error.h"
#include "core/io/session_io.h"
#include "core/polyline.h"
#include "synth/frame_renderer.h"
#include "synth/raster.h"
#include "tests/testing/input_error.h"
#include "tests/testing/temp_dir.h"

namespace octoarm::synth {
namespace {

namespace fs = std::filesystem;
using octoarm::testing::TempDir;

// An arc of constant curvature k from the origin along lab x: exact positions.
Eigen::Vector2d ArcPoint(double s, double k) {
  if (std::abs(k) < 1e-12) return {s, 0.0};
  return {std::sin(k * s) / k, (1 - std::cos(k * s)) / k};
}

// Arms of constant curvature kappa(t) = k0 + k1 t, rotated by `angle` about
// the base, sampled every dt on `elements` elements.
ArmTrajectory CircularArm(double length, int elements, double k0, double k1, double dt, int frames,
                          double angle = 0.0) {
  ArmTrajectory trajectory;
  for (int i = 0; i <= elements; ++i) trajectory.s_m.push_back(length * i / elements);
  const Eigen::Rotation2Dd rotation(angle);
  for (int f = 0; f < frames; ++f) {
    ArmFrame frame;
    frame.t_s = f * dt;
    const double k = k0 + k1 * frame.t_s;
    for (double s : trajectory.s_m) {
      const Eigen::Vector2d p = rotation * ArcPoint(s, k);
      frame.x_m.push_back(p.x());
      frame.y_m.push_back(p.y());
      frame.theta_rad.push_back(angle + k * s);
      frame.kappa_per_m.push_back(k);
    }
    trajectory.frames.push_back(std::move(frame));
  }
  return trajectory;
}

// A travelling bend: kappa(s, t) = K exp(-(s - sb(t))^2 / (2 w^2)) with
// sb = sb0 + v t. theta is its closed-form integral (erf); positions are
// integrated by the midpoint rule on 400 steps per element.
double BumpCentre(double t) { return 0.05 + 0.05 * t; }
ArmTrajectory BumpArm(double length, int elements, double dt, int frames) {
  constexpr double kPeak = 30.0, kWidth = 0.012;
  ArmTrajectory trajectory;
  for (int i = 0; i <= elements; ++i) trajectory.s_m.push_back(length * i / elements);
  for (int f = 0; f < frames; ++f) {
    ArmFrame frame;
    frame.t_s = f * dt;
    const double sb = BumpCentre(frame.t_s);
    auto theta = [&](double s) {
      const double scale = kWidth * std::sqrt(2.0);
      return kPeak * kWidth * std::sqrt(std::numbers::pi / 2) * (std::erf((s - sb) / scale) + std::erf(sb / scale));
    };
    Eigen::Vector2d p(0, 0);
    for (int i = 0; i <= elements; ++i) {
      const double s = trajectory.s_m[i];
      if (i > 0) {
        constexpr int kSteps = 400;
        const double a = trajectory.s_m[i - 1], h = (s - a) / kSteps;
        for (int j = 0; j < kSteps; ++j) {
          const double mid = theta(a + (j + 0.5) * h);
          p += h * Eigen::Vector2d(std::cos(mid), std::sin(mid));
        }
      }
      frame.x_m.push_back(p.x());
      frame.y_m.push_back(p.y());
      frame.theta_rad.push_back(theta(s));
      frame.kappa_per_m.push_back(kPeak * std::exp(-(s - sb) * (s - sb) / (2 * kWidth * kWidth)));
    }
    trajectory.frames.push_back(std::move(frame));
  }
  return trajectory;
}

// A quiet scene (no noise, flicker or blur), small and quick to render.
RenderParameters SmallRender() {
  RenderParameters render;
  render.width_px = 200;
  render.height_px = 150;
  render.meters_per_pixel = 0.002;
  render.base_px = {40, 110};
  render.format = "png";
  return render;
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The body's projected area in pixels: the normal sweep of the centerline,
// integral of 2 r(s) ds = L (r0 + rL) for the linear taper, plus the tip's half disc.
double ProjectedAreaPx(const RodParameters& rod, double meters_per_pixel) {
  const double area_m2 = rod.length_m * (rod.base_radius_m + rod.tip_radius_m) +
                         0.5 * std::numbers::pi * rod.tip_radius_m * rod.tip_radius_m;
  return area_m2 / (meters_per_pixel * meters_per_pixel);
}

TEST(Renderer, CoverageAreaMatchesProjectedBodyArea) {
  RodParameters rod;  // Table I: L = 0.2 m, r = 10 mm to 1 mm.
  const double mpp = 0.0005;
  struct Case {
    double kappa;
    double angle;
    Eigen::Vector2d direction;
  };
  for (const Case& c :
       {Case{0.0, 0.0, {1, 0}}, Case{8.0, 0.0, {1, 0}}, Case{25.0, 0.3, {1, 1}}, Case{-15.0, 0.0, {0.3, -1}}}) {
    const ArmTrajectory arm = CircularArm(rod.length_m, 100, c.kappa, 0.0, 0.1, 1, c.angle);
    const Camera camera(mpp, {500, 500}, c.direction);
    const ArmOutline outline = ProjectArm(InterpolatePose(arm, 0.0), rod, camera);
    for (int supersample : {1, 4}) {
      // 1000 x 1000 px: the 400 px arm is in view whichever way it points.
      const cv::Mat mask = RenderCoverageMask(outline, cv::Size(1000, 1000), supersample);
      ASSERT_EQ(
          cv::sum(mask.row(0))[0] + cv::sum(mask.row(999))[0] + cv::sum(mask.col(0))[0] + cv::sum(mask.col(999))[0],
          0.0);
      const double area = cv::sum(mask)[0];
      const double expected = ProjectedAreaPx(rod, mpp);
      const double error = area / expected - 1;
      std::cout << "kappa " << c.kappa << " supersample " << supersample << ": area " << area << " px^2, expected "
                << expected << ", error " << 100 * error << " %\n";
      EXPECT_LT(std::abs(error), 0.02);
      if (supersample == 4) {
        // Anti-aliased: the edge has fractional coverage.
        int partial = 0;
        for (int y = 0; y < mask.rows; ++y) {
          for (int x = 0; x < mask.cols; ++x) partial += mask.at<float>(y, x) > 0.01f && mask.at<float>(y, x) < 0.99f;
        }
        EXPECT_GT(partial, 400);
      }
    }
  }
}

TEST(Renderer, PngFramesAreByteIdenticalForASeed) {
  const TempDir temp;
  const RodParameters rod;
  const ArmTrajectory arm = CircularArm(rod.length_m, 60, 0.0, 12.0, 0.01, 21);
  RenderParameters render = SmallRender();
  render.sensor_noise_sigma = 3;
  render.flicker_amplitude = 0.1;
  render.motion_blur_samples = 3;
  render.distractor = true;
  render.distractor_radius_px = 5;
  render.marks.noise_px = 1.5;
  render.marks.drop_probability = 0.3;
  render.seed = 42;
  const SynthSummary first = RenderSession(arm, rod, render, (temp.path() / "a").string());
  const SynthSummary second = RenderSession(arm, rod, render, (temp.path() / "b").string());
  render.seed = 43;
  RenderSession(arm, rod, render, (temp.path() / "c").string());
  ASSERT_EQ(first.frames, 7);  // 0.2 s at 30 fps.
  EXPECT_EQ(first.codec, "png");
  EXPECT_TRUE(first.distractor);
  for (int k = 0; k < first.frames; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "frames/frame_%05d.png", k);
    const std::string a = ReadBytes(temp.path() / "a" / name);
    ASSERT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, ReadBytes(temp.path() / "b" / name)) << name;
    EXPECT_NE(a, ReadBytes(temp.path() / "c" / name)) << name << ": another seed must give another frame";
  }
  for (const char* file : {"markers.csv", "truth.json", "background.png", "session.json"}) {
    EXPECT_EQ(ReadBytes(temp.path() / "a" / file), ReadBytes(temp.path() / "b" / file)) << file;
  }
}

TEST(Renderer, MarkErrorMatchesRequestedNoise) {
  const TempDir temp;
  const RodParameters rod;
  // 10 s at 30 fps, simulation frames at the video times, so the true marks are the analytic arc.
  const double k0 = 4.0, k1 = 1.0;
  const ArmTrajectory arm = CircularArm(rod.length_m, 100, k0, k1, 1.0 / 30, 301);
  RenderParameters render = SmallRender();
  render.format = "mp4";
  render.sensor_noise_sigma = 0;
  render.marks.noise_px = 2.0;
  render.marks.drop_probability = 0.2;
  const SynthSummary summary = RenderSession(arm, rod, render, temp.path().string());
  ASSERT_EQ(summary.frames, 301);
  const MarkerTable table = io::LoadMarkers(summary.files.markers);
  const std::vector<double> s = render.marks.ArcLengths(rod.length_m);
  ASSERT_EQ(s.size(), 9u);  // 0.02, 0.04, ..., 0.18 m.
  const Camera camera(*render.meters_per_pixel, *render.base_px, render.base_direction_px);
  double sum_abs = 0, sum_dx = 0, sum_dy = 0;
  for (const Mark& mark : table.marks) {
    const double t = mark.frame / 30.0;
    const Eigen::Vector2d truth = camera.PixelFromLab(ArcPoint(s[mark.marker], k0 + k1 * t));
    const Eigen::Vector2d error = mark.position_px - truth;
    sum_abs += error.norm();
    sum_dx += error.x();
    sum_dy += error.y();
  }
  const double n = static_cast<double>(table.marks.size());
  const double total = 301.0 * 9;
  EXPECT_EQ(summary.marks_written, static_cast<int>(n));
  EXPECT_EQ(summary.marks_written + summary.marks_dropped, static_cast<int>(total));
  // Drops: binomial(2709, 0.2), four standard deviations.
  const double kept = n / total;
  EXPECT_NEAR(kept, 0.8, 4 * std::sqrt(0.16 / total));
  // |error| of a 2D Gaussian is Rayleigh: mean sigma sqrt(pi / 2), sd sigma sqrt((4 - pi) / 2).
  const double sigma = render.marks.noise_px;
  const double mean_abs = sum_abs / n;
  const double expected = sigma * std::sqrt(std::numbers::pi / 2);
  const double standard_error = sigma * std::sqrt((4 - std::numbers::pi) / 2) / std::sqrt(n);
  std::cout << n << " marks, mean |error| " << mean_abs << " px, expected " << expected << " (ratio "
            << mean_abs / expected << ", standard error " << standard_error << ")\n";
  EXPECT_NEAR(mean_abs, expected, 4 * standard_error);
  EXPECT_NEAR(sum_dx / n, 0.0, 4 * sigma / std::sqrt(n));
  EXPECT_NEAR(sum_dy / n, 0.0, 4 * sigma / std::sqrt(n));
}

TEST(Renderer, DeepLabCutLayoutHoldsTheSameMarks) {
  const TempDir temp;
  const RodParameters rod;
  const ArmTrajectory arm = CircularArm(rod.length_m, 50, 5.0, 5.0, 0.05, 11);
  RenderParameters render = SmallRender();
  render.marks.noise_px = 1;
  render.marks.drop_probability = 0.3;
  const SynthSummary simple = RenderSession(arm, rod, render, (temp.path() / "simple").string());
  render.marks.layout = "deeplabcut";
  const SynthSummary dlc = RenderSession(arm, rod, render, (temp.path() / "dlc").string());
  const MarkerTable a = io::LoadMarkers(simple.files.markers);
  const MarkerTable b = io::LoadMarkers(dlc.files.markers);
  ASSERT_EQ(a.marks.size(), b.marks.size());
  ASSERT_GT(a.marks.size(), 0u);
  EXPECT_LT(static_cast<int>(a.marks.size()), 16 * 9);  // some were dropped.
  EXPECT_EQ(b.names.front(), "sucker0");
  for (std::size_t i = 0; i < a.marks.size(); ++i) {
    EXPECT_EQ(a.marks[i].frame, b.marks[i].frame);
    EXPECT_EQ(a.marks[i].marker, b.marks[i].marker);
    EXPECT_EQ(a.marks[i].position_px, b.marks[i].position_px);
  }
}

TEST(Renderer, TruthCenterlinePixelsMapBackToLab) {
  const TempDir temp;
  const RodParameters rod;
  // Simulation frames every 10 ms, video at 30 fps: most video frames fall between two.
  const double dt = 0.01, k0 = 2.0, k1 = 20.0;
  const ArmTrajectory arm = CircularArm(rod.length_m, 80, k0, k1, dt, 51, 0.2);
  RenderParameters render = SmallRender();
  render.base_direction_px = {0.8, -0.6};
  const SynthSummary summary = RenderSession(arm, rod, render, temp.path().string());
  const nlohmann::json truth = ReadJson(summary.files.truth);
  EXPECT_EQ(truth["schema"], "octoarm.truth/1");
  const Camera camera(*render.meters_per_pixel, *render.base_px, render.base_direction_px);
  const nlohmann::json& frames = truth["frames"];
  ASSERT_EQ(frames.size(), 16u);  // 0 .. 0.5 s at 30 fps.
  double worst_round_trip = 0, worst_interpolation = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double t = frames[k]["t"];
    EXPECT_NEAR(t, k / 30.0, 1e-12);
    // The expected pose: linear in time between the two hand-made frames around t.
    const int a = std::min(static_cast<int>(std::floor(t / dt + 1e-9)), 49);
    const double w = (t - a * dt) / dt;
    for (std::size_t i = 0; i < arm.s_m.size(); ++i) {
      const Eigen::Vector2d lab(frames[k]["x"][i], frames[k]["y"][i]);
      const Eigen::Vector2d pixel(frames[k]["centerline_px"][i][0], frames[k]["centerline_px"][i][1]);
      worst_round_trip = std::max(worst_round_trip, (camera.LabFromPixel(pixel) - lab).norm());
      const Eigen::Vector2d expected((1 - w) * arm.frames[a].x_m[i] + w * arm.frames[a + 1].x_m[i],
                                     (1 - w) * arm.frames[a].y_m[i] + w * arm.frames[a + 1].y_m[i]);
      worst_interpolation = std::max(worst_interpolation, (lab - expected).norm());
      EXPECT_NEAR(frames[k]["kappa"][i].get<double>(), k0 + k1 * t, 1e-9);
    }
  }
  std::cout << "worst camera round trip " << worst_round_trip << " m, worst interpolation error " << worst_interpolation
            << " m\n";
  EXPECT_LT(worst_round_trip, 1e-9);
  EXPECT_LT(worst_interpolation, 1e-12);
  // Frame 3 (t = 0.1 s) is a simulation frame: exactly the analytic arc, rotated by 0.2 rad.
  for (std::size_t i = 0; i < arm.s_m.size(); ++i) {
    const Eigen::Vector2d expected = Eigen::Rotation2Dd(0.2) * ArcPoint(arm.s_m[i], k0 + k1 * 0.1);
    EXPECT_NEAR(frames[3]["x"][i].get<double>(), expected.x(), 1e-12);
    EXPECT_NEAR(frames[3]["y"][i].get<double>(), expected.y(), 1e-12);
  }
}

TEST(Renderer, TruthBendPointFollowsTheCurvaturePeak) {
  const TempDir temp;
  const RodParameters rod;
  const ArmTrajectory arm = BumpArm(rod.length_m, 100, 0.01, 201);  // the peak travels 0.05 -> 0.15 m in 2 s.
  RenderParameters render = SmallRender();
  render.format = "mp4";
  const SynthSummary summary = RenderSession(arm, rod, render, temp.path().string());
  const nlohmann::json truth = ReadJson(summary.files.truth);
  double worst = 0;
  for (const nlohmann::json& frame : truth["frames"]) {
    const double t = frame["t"];
    worst = std::max(worst, std::abs(frame["bend"]["s"].get<double>() - BumpCentre(t)));
  }
  std::cout << "worst bend arc-length error " << worst << " m (grid 0.002 m)\n";
  EXPECT_LT(worst, 2e-4);  // a tenth of the grid spacing.
  ASSERT_TRUE(truth["bend"]["main_segment"].is_number()) << truth["bend_note"];
  EXPECT_EQ(truth["bend_note"], "");
  EXPECT_EQ(truth["bend"]["t"].size(), truth["frames"].size());
  EXPECT_TRUE(truth["bend"].contains("speed_filtered"));
}

TEST(Renderer, SessionFolderLoadsAndVideoReadsBack) {
  const TempDir temp;
  const RodParameters rod;
  const ArmTrajectory arm = CircularArm(rod.length_m, 50, 0.0, 10.0, 0.02, 26);
  for (const char* format : {"mp4", "png"}) {
    RenderParameters render = SmallRender();
    render.format = format;
    render.width_px = 160;
    render.height_px = 120;
    render.base_px = {20, 90};
    const fs::path folder = temp.path() / format;
    SynthOptions options;
    options.simulation = "scenario.json";
    temp.Write(std::string(format) + "/scenario.json", "{}");
    const SynthSummary summary = RenderSession(arm, rod, render, folder.string(), options);
    EXPECT_EQ(summary.frames, 16);  // 0.5 s at 30 fps.
    const Session session = io::LoadSession(folder.string());
    EXPECT_EQ(session.fps, 30.0);
    EXPECT_EQ(session.meters_per_pixel, *render.meters_per_pixel);
    EXPECT_EQ(session.base_px, *render.base_px);
    EXPECT_DOUBLE_EQ(session.arm_length_m, rod.length_m);
    EXPECT_EQ(session.marker_arclengths_m, render.marks.ArcLengths(rod.length_m));
    ASSERT_TRUE(session.background);
    ASSERT_TRUE(session.simulation);
    ASSERT_TRUE(session.markers);
    const cv::Mat background = cv::imread(*session.background);
    EXPECT_EQ(background.size(), cv::Size(160, 120));
    cv::VideoCapture capture(session.video);
    ASSERT_TRUE(capture.isOpened()) << session.video;
    int frames = 0;
    cv::Mat image;
    while (capture.read(image)) {
      EXPECT_EQ(image.size(), cv::Size(160, 120));
      ++frames;
    }
    EXPECT_EQ(frames, 16) << format;
    // Nothing temporary is left behind.
    for (const auto& entry : fs::directory_iterator(folder)) {
      EXPECT_NE(entry.path().filename().string().front(), '.') << entry.path();
    }
  }
}

TEST(Renderer, DistractorKeepsClearOfTheArm) {
  const TempDir temp;
  const RodParameters rod;
  const ArmTrajectory arm = CircularArm(rod.length_m, 60, -5.0, 10.0, 0.02, 101);  // sweeps through 2 s.
  RenderParameters render = SmallRender();
  render.format = "mp4";
  render.distractor = true;
  render.distractor_radius_px = 6;
  render.distractor_clearance_px = 5;
  const SynthSummary summary = RenderSession(arm, rod, render, temp.path().string());
  ASSERT_TRUE(summary.distractor);
  const nlohmann::json truth = ReadJson(summary.files.truth);
  double least_gap = 1e9;
  Eigen::Vector2d first(truth["frames"][0]["distractor_px"][0], truth["frames"][0]["distractor_px"][1]);
  double travelled = 0;
  for (const nlohmann::json& frame : truth["frames"]) {
    const Eigen::Vector2d d(frame["distractor_px"][0], frame["distractor_px"][1]);
    travelled = std::max(travelled, (d - first).norm());
    const nlohmann::json& c = frame["centerline_px"];
    for (std::size_t i = 0; i + 1 < c.size(); ++i) {
      const Eigen::Vector2d a(c[i][0], c[i][1]), b(c[i + 1][0], c[i + 1][1]);
      const double body_px = rod.RadiusAt(arm.s_m[i]) / *render.meters_per_pixel;  // the wider end.
      least_gap = std::min(
          least_gap, std::sqrt(ProjectOntoSegment(d, a, b).squared_distance) - body_px - render.distractor_radius_px);
    }
  }
  std::cout << "least gap between distractor and arm " << least_gap << " px, travelled " << travelled << " px\n";
  EXPECT_GE(least_gap, render.distractor_clearance_px);
  EXPECT_GT(travelled, 10);
}

TEST(Renderer, SkinTextureMovesWithTheMaterial) {
  // The same arm rotated rigidly about its base: a material point keeps its colour.
  RodParameters rod;
  RenderParameters render;
  render.sensor_noise_sigma = 0;
  std::mt19937_64 rng(5);
  const FrameRenderer renderer(rod, render, render.marks.ArcLengths(rod.length_m), rng);
  const double angle = 0.35;
  const ArmTrajectory straight = CircularArm(rod.length_m, 100, 6.0, 0.0, 0.1, 1, 0.0);
  const ArmTrajectory turned = CircularArm(rod.length_m, 100, 6.0, 0.0, 0.1, 1, angle);
  const cv::Mat a = renderer.Render({InterpolatePose(straight, 0)}, {}, 1.0, 1);
  const cv::Mat b = renderer.Render({InterpolatePose(turned, 0)}, {}, 1.0, 1);
  const Camera& camera = renderer.camera();
  double same = 0, image_fixed = 0;
  int count = 0;
  for (double s = 0.02; s < 0.17; s += 0.005) {
    for (double across : {-0.5, 0.0, 0.5}) {
      // Material point (s, across * r(s)) on the arc of curvature 6, in both poses.
      const double k = 6.0, r = rod.RadiusAt(s) * across;
      const Eigen::Vector2d normal(-std::sin(k * s), std::cos(k * s));
      const Eigen::Vector2d lab = ArcPoint(s, k) + r * normal;
      const Eigen::Vector2d pa = camera.PixelFromLab(lab);
      const Eigen::Vector2d pb = camera.PixelFromLab(Eigen::Rotation2Dd(angle) * lab);
      const cv::Vec3b ca =
          a.at<cv::Vec3b>(static_cast<int>(std::lround(pa.y())), static_cast<int>(std::lround(pa.x())));
      const cv::Vec3b cb =
          b.at<cv::Vec3b>(static_cast<int>(std::lround(pb.y())), static_cast<int>(std::lround(pb.x())));
      const cv::Vec3b cfixed =
          b.at<cv::Vec3b>(static_cast<int>(std::lround(pa.y())), static_cast<int>(std::lround(pa.x())));
      same += cv::norm(cv::Vec3d(ca) - cv::Vec3d(cb));
      image_fixed += cv::norm(cv::Vec3d(ca) - cv::Vec3d(cfixed));
      ++count;
    }
  }
  std::cout << "mean colour change at material points " << same / count << ", at image points " << image_fixed / count
            << " (grey levels)\n";
  // Rounding to the nearest pixel moves the sample by up to 0.7 px; the skin varies over millimetres.
  EXPECT_LT(same / count, 6.0);
  EXPECT_GT(image_fixed / count, 3 * same / count);
}

TEST(Renderer, RejectsUnusableInput) {
  const TempDir temp;
  const RodParameters rod;
  ArmTrajectory empty;
  EXPECT_THROW(RenderSession(empty, rod, SmallRender(), temp.path().string()), InputError);
  ArmTrajectory ragged = CircularArm(rod.length_m, 10, 0, 0, 0.1, 2);
  ragged.frames[1].x_m.pop_back();
  EXPECT_THROW(RenderSession(ragged, rod, SmallRender(), temp.path().string()), InputError);
  EXPECT_FALSE(fs::exists(temp.path() / "session.json"));
}

TEST(Renderer, NamesTheParameterOutOfRange) {
  const TempDir temp;
  RodParameters rod;
  const ArmTrajectory arm = CircularArm(rod.length_m, 10, 0, 0, 0.1, 2);
  auto error_of = [&](const RodParameters& r, const RenderParameters& render) {
    return octoarm::testing::InputErrorOf([&] { RenderSession(arm, r, render, temp.path().string()); });
  };
  RenderParameters render = SmallRender();
  render.fps = 0;
  EXPECT_EQ(error_of(rod, render), "render: fps: must be > 0, got 0");
  render = SmallRender();
  render.format = "gif";
  EXPECT_EQ(error_of(rod, render), "render: format: must be mp4 or png, got gif");
  render = SmallRender();
  render.motion_blur_samples = 0;
  EXPECT_EQ(error_of(rod, render), "render: motion_blur_samples: must be >= 1, got 0");
  render = SmallRender();
  render.base_end = "flat";
  EXPECT_EQ(error_of(rod, render), "render: base_end: must be cut, round, body or edge, got flat");
  render.base_end = "body";
  render.body_radii_m = {0.02, 0.009};
  EXPECT_EQ(error_of(rod, render), "render: body_radii_m[1]: must be > rod.base_radius = 0.01, got 0.009");
  render.body_radii_m = {0, 0.02};
  EXPECT_EQ(error_of(rod, render), "render: body_radii_m[0]: must be > 0, got 0");
  rod.length_m = -0.2;
  EXPECT_EQ(error_of(rod, SmallRender()), "rod: length: must be > 0, got -0.2");
}

}  // namespace
}  // namespace octoarm::synth
