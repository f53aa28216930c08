// Tracking without a background image and without motion: a single image
// file (a still photograph) and a clip in which nothing moves are segmented
// frame by frame from the frame itself (the per-frame colour model), and the
// centerline is held to the truth: rendered frames on textured scenes, and a
// photo-like arm drawn here with a known centerline.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/io/session_io.h"
#include "core/polyline.h"
#include "core/scenario.h"
#include "core/trajectory.h"
#include "synth/renderer.h"
#include "tests/testing/bending_arm.h"
#include "tests/testing/truth.h"
#include "tracking/tracking.h"

namespace octoarm::tracking {
namespace {

namespace fs = std::filesystem;

constexpr char kPerFrameModel[] = "none: per-frame colour model (GrabCut)";
// The bounds of a still frame's centerline against the truth [px].
constexpr double kMeanBoundPx = 2.0;
constexpr double kTipBoundPx = 6.0;

// One pose of a bending arm (curvature bump at `bend` of the length, plus a
// uniform bend), lab frame, base at 0: a one-frame trajectory.
ArmTrajectory BentArm(double length_m, double bend, double bump_per_m, double uniform_per_m) {
  ArmTrajectory trajectory;
  trajectory.s_m = testing::ArcLengthGrid(length_m);
  trajectory.frames.push_back(testing::ArmFromCurvature(
      trajectory.s_m,
      [&](double s) {
        return bump_per_m * std::exp(-std::pow((s - bend * length_m) / (0.15 * length_m), 2)) + uniform_per_m;
      },
      0, 0, 0));
  return trajectory;
}

struct StillResult {
  testing::CenterlineError error;
  bool ok = false;
  std::string reason, background, video_kind;
  int frames = 0, ok_frames = 0;
};

void Print(const std::string& label, const StillResult& r) {
  std::printf("[%s] %s, %s input: %d/%d ok | mean %.2f px | tip %.2f px (along %+.2f) | base %.2f px%s%s\n",
              label.c_str(), r.background.c_str(), r.video_kind.c_str(), r.ok_frames, r.frames, r.error.MeanPx(),
              r.error.tip_px, r.error.tip_along_px, r.error.base_px, r.ok ? "" : " | ", r.reason.c_str());
}

// Tracks `session` and measures every frame against `truth_px`; the worst frame's figures are kept.
StillResult TrackAgainst(const Session& session, const MarkerTable* marks,
                         const std::vector<std::vector<Eigen::Vector2d>>& truth_px) {
  TrackingOptions options;
  options.threads = 2;
  const TrackingResult result = TrackArm(session, marks, options, "");
  StillResult out;
  out.background = result.summary.background;
  out.video_kind = result.summary.video_kind;
  out.frames = result.summary.frames;
  out.ok_frames = result.summary.ok_frames;
  out.ok = out.frames > 0 && out.ok_frames == out.frames;
  double worst = -1;
  for (const TrackedFrame& frame : result.track.frames) {
    if (!frame.ok) {
      out.reason = frame.reason;
      continue;
    }
    const testing::CenterlineError e = testing::CompareCenterline(frame.centerline_px, truth_px.at(frame.index));
    if (std::max(e.MeanPx() / kMeanBoundPx, e.tip_px / kTipBoundPx) > worst) {
      worst = std::max(e.MeanPx() / kMeanBoundPx, e.tip_px / kTipBoundPx);
      out.error = e;
    }
  }
  return out;
}

void ExpectWithinBounds(const StillResult& r) {
  EXPECT_EQ(r.background, kPerFrameModel);
  EXPECT_TRUE(r.ok) << r.reason;
  EXPECT_LE(r.error.MeanPx(), kMeanBoundPx);
  EXPECT_LE(r.error.tip_px, kTipBoundPx);
  EXPECT_LE(r.error.base_px, 1.5);
}

class StillFrame : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("octoarm_still_frame_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override {
    if (!std::getenv("OCTOARM_KEEP_TEST_SESSIONS")) fs::remove_all(folder_);
  }

  // Renders one pose as a one-image session without background (the frame
  // a PNG, session.video naming it) and tracks it.
  StillResult RenderAndTrack(const std::string& name, const ArmTrajectory& pose, const synth::RenderParameters& base) {
    synth::RenderParameters render = base;
    render.format = "png";
    render.write_background = false;
    const RodParameters rod;
    const fs::path folder = folder_ / name;
    const synth::SynthSummary summary = synth::RenderSession(pose, rod, render, folder.string());
    EXPECT_EQ(summary.frames, 1);
    const fs::path photo = folder / "photo.png";
    fs::rename(folder / "frames" / "frame_00000.png", photo);
    Session session = io::LoadSession(folder.string());
    session.video = photo.string();
    EXPECT_FALSE(session.background.has_value());
    const MarkerTable marks = io::LoadMarkers(*session.markers);
    const nlohmann::json truth = testing::LoadTruth(folder.string());
    const StillResult r = TrackAgainst(session, &marks, {testing::TrueCenterlinePx(truth.at("frames").at(0))});
    Print(name, r);
    return r;
  }

  fs::path folder_;
};

// ------------------------------------------------------------ rendered still frames

TEST_F(StillFrame, RenderedBentArmsOnTexturedScenes) {
  struct Case {
    std::string name;
    double bend, bump, uniform;
    std::uint64_t seed;
    int stones;
    Eigen::Vector2d base_px;
    Eigen::Vector2d direction;
  };
  const std::vector<Case> cases = {
      {"bend_mid", 0.5, 14.0, 2.0, 3, 5, {80, 300}, {1, 0}},
      {"bend_distal", 0.8, 16.0, 1.0, 5, 8, {80, 300}, {1, 0}},
      {"curl_up", 0.6, 10.0, -6.0, 9, 6, {100, 380}, {1, -0.4}},
      {"from_top", 0.4, -12.0, -2.0, 21, 7, {320, 40}, {0, 1}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    synth::RenderParameters render;
    render.seed = c.seed;
    render.stones = c.stones;
    render.base_px = c.base_px;
    render.base_direction_px = c.direction;
    const RodParameters rod;
    const StillResult r = RenderAndTrack(c.name, BentArm(rod.length_m, c.bend, c.bump, c.uniform), render);
    EXPECT_EQ(r.video_kind, "image");
    ExpectWithinBounds(r);
  }
}

// ------------------------------------------------------------ a drawn photograph

// A photo-like frame: a tapered arm with suckers bulging from one side,
// mottled skin and a thin curled tip, on a non-uniform textured scene.
struct DrawnPhoto {
  cv::Mat image;                            // BGR.
  std::vector<Eigen::Vector2d> centerline;  // the curve drawn along, base to tip [px].
  std::vector<Eigen::Vector2d> marks;       // points on the centerline, as a marker would place them.
};

// The scene: a brightness gradient, soft blotches of sand and weed colours, a few pebbles.
cv::Mat Scene(cv::Size size, std::mt19937& rng) {
  cv::Mat scene(size, CV_32FC3);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const float g = 0.75f + 0.35f * x / size.width + 0.1f * y / size.height;
      scene.at<cv::Vec3f>(y, x) = cv::Vec3f(120 * g, 140 * g, 125 * g);
    }
  }
  std::uniform_real_distribution<double> unit(0, 1);
  cv::Mat blotches(size, CV_32FC3, cv::Scalar::all(0));
  for (int k = 0; k < 60; ++k) {
    const cv::Point c(static_cast<int>(unit(rng) * size.width), static_cast<int>(unit(rng) * size.height));
    const cv::Scalar colour(unit(rng) * 50 - 25, unit(rng) * 50 - 25, unit(rng) * 50 - 25);
    cv::circle(blotches, c, static_cast<int>(10 + 35 * unit(rng)), colour, cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(blotches, blotches, cv::Size(0, 0), 8);
  scene += blotches;
  for (int k = 0; k < 25; ++k) {
    const cv::Point c(static_cast<int>(unit(rng) * size.width), static_cast<int>(unit(rng) * size.height));
    const double shade = 150 + 60 * unit(rng);
    cv::ellipse(scene, c, cv::Size(static_cast<int>(2 + 5 * unit(rng)), static_cast<int>(2 + 4 * unit(rng))),
                180 * unit(rng), 0, 360, cv::Scalar(shade, shade * 0.95, shade * 0.9), cv::FILLED, cv::LINE_AA);
  }
  return scene;
}

// Centerline: from the base along `heading`, curvature growing towards the tip (a curl).
std::vector<Eigen::Vector2d> CurlingCurve(const Eigen::Vector2d& base, double heading, double length_px, double curl) {
  std::vector<Eigen::Vector2d> points;
  const int n = 400;
  const double ds = length_px / n;
  double theta = heading;
  Eigen::Vector2d p = base;
  for (int i = 0; i <= n; ++i) {
    points.push_back(p);
    const double u = static_cast<double>(i) / n;
    const double kappa = (0.002 + curl * std::pow(u, 3)) / 1.0;  // [1/px]
    theta += kappa * ds;
    p += ds * Eigen::Vector2d(std::cos(theta), std::sin(theta));
  }
  return points;
}

DrawnPhoto DrawPhoto(cv::Size size, const Eigen::Vector2d& base, double heading, double length_px, double curl,
                     double base_radius_px, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  DrawnPhoto photo;
  cv::Mat canvas = Scene(size, rng);
  photo.centerline = CurlingCurve(base, heading, length_px, curl);
  const std::vector<Eigen::Vector2d>& c = photo.centerline;
  const double tip_radius = 1.2;
  auto radius = [&](std::size_t i) {
    const double u = static_cast<double>(i) / (c.size() - 1);
    return tip_radius + (base_radius_px - tip_radius) * std::pow(1 - u, 1.3);
  };
  // Coverage at 4x, then averaged down: anti-aliased edges as a camera gives them.
  constexpr int kSuper = 4;
  cv::Mat skin_cover(size * kSuper, CV_8U, cv::Scalar(0)), sucker_cover(size * kSuper, CV_8U, cv::Scalar(0));
  auto at = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround((p.x() + 0.5) * kSuper - 0.5)),
                     static_cast<int>(std::lround((p.y() + 0.5) * kSuper - 0.5)));
  };
  for (std::size_t i = 0; i < c.size(); ++i) {
    cv::circle(skin_cover, at(c[i]), static_cast<int>(std::lround(radius(i) * kSuper)), cv::Scalar(255), cv::FILLED);
  }
  // Suckers: bumps on one side (its normal), every few px, over the proximal 85 %.
  for (std::size_t i = 6; i < c.size() * 85 / 100; i += 9) {
    const Eigen::Vector2d t = (c[i + 1] - c[i - 1]).normalized();
    const Eigen::Vector2d normal(-t.y(), t.x());
    const double r = radius(i);
    const Eigen::Vector2d centre = c[i] + normal * (0.85 * r);
    const int sucker_r = static_cast<int>(std::lround(0.38 * r * kSuper));
    cv::circle(skin_cover, at(centre), sucker_r, cv::Scalar(255), cv::FILLED);
    cv::circle(sucker_cover, at(centre), static_cast<int>(sucker_r * 0.7), cv::Scalar(255), cv::FILLED);
  }
  cv::Mat skin, sucker;
  cv::resize(skin_cover, skin, size, 0, 0, cv::INTER_AREA);
  cv::resize(sucker_cover, sucker, size, 0, 0, cv::INTER_AREA);
  // Mottled skin: a reddish brown with low-frequency variation.
  cv::Mat mottle(size, CV_32F);
  cv::randn(mottle, 0, 1);
  cv::GaussianBlur(mottle, mottle, cv::Size(0, 0), 2.5);
  cv::normalize(mottle, mottle, -1, 1, cv::NORM_MINMAX);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const float a = skin.at<std::uint8_t>(y, x) / 255.0f, b = sucker.at<std::uint8_t>(y, x) / 255.0f;
      if (a == 0) continue;
      const float m = 18 * mottle.at<float>(y, x);
      cv::Vec3f colour(70 + m, 90 + m, 175 + m);                                         // skin.
      colour = (1 - b) * colour + b * cv::Vec3f(190 + m / 3, 200 + m / 3, 215 + m / 3);  // pale sucker rims.
      cv::Vec3f& pixel = canvas.at<cv::Vec3f>(y, x);
      pixel = (1 - a) * pixel + a * colour;
    }
  }
  cv::Mat noise(size, CV_32FC3);
  cv::randn(noise, 0, 3.0);
  canvas += noise;
  canvas.convertTo(photo.image, CV_8UC3);
  for (double f : {0.15, 0.3, 0.45, 0.6, 0.75}) photo.marks.push_back(c[static_cast<std::size_t>(f * (c.size() - 1))]);
  return photo;
}

Session StillSession(const std::string& video, const Eigen::Vector2d& base_px) {
  Session session;
  session.video = video;
  session.fps = 30;
  session.meters_per_pixel = 0.0005;
  session.base_px = base_px;
  session.arm_length_m = 0.2;
  return session;
}

MarkerTable MarksTable(const std::vector<Eigen::Vector2d>& marks, int frames) {
  MarkerTable table;
  for (int f = 0; f < frames; ++f) {
    for (std::size_t m = 0; m < marks.size(); ++m) table.marks.push_back({f, static_cast<int>(m), marks[m], 1.0});
  }
  table.marker_count = static_cast<int>(marks.size());
  return table;
}

struct PhotoCase {
  std::string name;
  Eigen::Vector2d base;
  double heading, length_px, curl, base_radius_px;
  unsigned seed;
};

const std::vector<PhotoCase> kPhotoCases = {
    {"photo_right", {0, 260}, -0.25, 420, 0.045, 11, 1},
    {"photo_diagonal", {40, 470}, -0.8, 380, 0.06, 9, 2},
    {"photo_down", {330, 0}, 1.9, 330, -0.05, 10, 3},
};

TEST_F(StillFrame, DrawnPhotographWithSuckersAndACurledTip) {
  for (const PhotoCase& c : kPhotoCases) {
    SCOPED_TRACE(c.name);
    const DrawnPhoto photo =
        DrawPhoto(cv::Size(640, 480), c.base, c.heading, c.length_px, c.curl, c.base_radius_px, c.seed);
    const std::string file = (folder_ / (c.name + ".jpg")).string();
    ASSERT_TRUE(cv::imwrite(file, photo.image, {cv::IMWRITE_JPEG_QUALITY, 92}));
    const MarkerTable marks = MarksTable(photo.marks, 1);
    const StillResult r = TrackAgainst(StillSession(file, c.base), &marks, {photo.centerline});
    Print(c.name, r);
    EXPECT_EQ(r.video_kind, "image");
    ExpectWithinBounds(r);
  }
}

// Without marks the base alone seeds the arm.
TEST_F(StillFrame, DrawnPhotographWithoutMarks) {
  const PhotoCase& c = kPhotoCases.front();
  const DrawnPhoto photo =
      DrawPhoto(cv::Size(640, 480), c.base, c.heading, c.length_px, c.curl, c.base_radius_px, c.seed);
  const std::string file = (folder_ / "unmarked.png").string();
  ASSERT_TRUE(cv::imwrite(file, photo.image));
  const StillResult r = TrackAgainst(StillSession(file, c.base), nullptr, {photo.centerline});
  Print("photo_unmarked", r);
  ExpectWithinBounds(r);
}

// ------------------------------------------------------------ a still clip

// Several frames of the same scene with fresh sensor noise and a little
// flicker (and, with `pebble`, a pebble rolling across the scene far from
// the arm); the arm does not move and there is no background.
StillResult TrackStillClip(const fs::path& frames, bool pebble) {
  const PhotoCase& c = kPhotoCases[1];
  const DrawnPhoto photo =
      DrawPhoto(cv::Size(640, 480), c.base, c.heading, c.length_px, c.curl, c.base_radius_px, c.seed);
  fs::create_directories(frames);
  constexpr int kFrames = 4;
  cv::RNG rng(5);
  for (int k = 0; k < kFrames; ++k) {
    cv::Mat noise(photo.image.size(), CV_16SC3), frame;
    rng.fill(noise, cv::RNG::NORMAL, 0, 2.0);
    photo.image.convertTo(frame, CV_16SC3, 1.0 + 0.02 * (k % 2));
    if (pebble) cv::circle(frame, cv::Point(380 + 60 * k, 420), 12, cv::Scalar(40, 60, 60), cv::FILLED, cv::LINE_AA);
    frame += noise;
    frame.convertTo(frame, CV_8UC3);
    EXPECT_TRUE(cv::imwrite((frames / ("frame_" + std::to_string(k) + ".png")).string(), frame));
  }
  const MarkerTable marks = MarksTable(photo.marks, kFrames);
  const StillResult r = TrackAgainst(StillSession(frames.string(), c.base), &marks,
                                     std::vector<std::vector<Eigen::Vector2d>>(kFrames, photo.centerline));
  EXPECT_EQ(r.frames, kFrames);
  EXPECT_EQ(r.video_kind, "folder");
  return r;
}

// Nothing moves: no background can be estimated.
TEST_F(StillFrame, StillClipWithoutBackground) {
  const StillResult r = TrackStillClip(folder_ / "still_clip", false);
  Print("still_clip", r);
  ExpectWithinBounds(r);
}

// Something else moves, the arm does not: the estimate keeps the arm, which
// then does not stand out of it at the base.
TEST_F(StillFrame, StillArmInAClipWhereSomethingElseMoves) {
  const StillResult r = TrackStillClip(folder_ / "still_arm", true);
  Print("still_arm_moving_pebble", r);
  ExpectWithinBounds(r);
}

}  // namespace
}  // namespace octoarm::tracking
