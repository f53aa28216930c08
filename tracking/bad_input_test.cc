// Bad input gives a clear error naming the file (and frame) or a flagged
// frame, never a crash; the per-frame status reasons on purpose-made
// frames and the options' errors, with their exact texts.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "tracking/segmenter.h"
#include "tracking/tracker.h"
#include "tracking/tracking.h"
#include "tracking/video_source.h"

namespace octoarm::tracking {
namespace {

namespace fs = std::filesystem;

// A plain scene (BGR) and an arm: a polyline drawn as overlapping discs
// whose radius tapers from `base_radius` to 2 px, in a colour far from the scene's.
const cv::Scalar kScene(90, 120, 100), kArm(70, 90, 180);
constexpr int kWidth = 320, kHeight = 240;

cv::Mat Scene() { return cv::Mat(kHeight, kWidth, CV_8UC3, kScene); }

cv::Mat DrawArm(const std::vector<cv::Point2d>& path, double base_radius) {
  cv::Mat image = Scene();
  double total = 0;
  for (std::size_t i = 1; i < path.size(); ++i) total += cv::norm(path[i] - path[i - 1]);
  double s = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double length = cv::norm(path[i + 1] - path[i]);
    for (double t = 0; t <= length; t += 0.5) {
      const cv::Point2d p = path[i] + (path[i + 1] - path[i]) * (t / length);
      const double r = base_radius + (2.0 - base_radius) * (s + t) / total;
      cv::circle(image, cv::Point(cv::saturate_cast<int>(p.x * 16), cv::saturate_cast<int>(p.y * 16)),
                 cv::saturate_cast<int>(r * 16), kArm, cv::FILLED, cv::LINE_AA, 4);
    }
    s += length;
  }
  return image;
}

class StatusTest : public ::testing::Test {
 protected:
  StatusTest()
      : segmenter_(Scene(), base_, SegmenterOptions{}),
        tracker_(segmenter_, SegmenterOptions{}, base_, CenterlineOptions{}, {}) {}
  TrackedFrame Track(const cv::Mat& image, const std::vector<Mark>& marks = {}) {
    VideoFrame frame;
    frame.index = 3;
    frame.image = image;
    return tracker_.Track(frame, 0.1, marks, false, BaseSeed{base_, false, "session"}).frame;
  }
  const Eigen::Vector2d base_{60, 200};
  Segmenter segmenter_;
  FrameTracker tracker_;
};

TEST_F(StatusTest, StraightArmIsOk) {
  const TrackedFrame frame = Track(DrawArm({{60, 200}, {260, 200}}, 10));
  EXPECT_TRUE(frame.ok) << frame.reason;
  ASSERT_FALSE(frame.centerline_px.empty());
  EXPECT_NEAR(frame.centerline_px.front().x(), 60, 1.0);
  EXPECT_NEAR(frame.centerline_px.back().x(), 260, 3.0);
  EXPECT_NEAR(frame.centerline_px.back().y(), 200, 1.0);
}

TEST_F(StatusTest, EmptySceneIsArmNotFound) {
  const TrackedFrame frame = Track(Scene());
  EXPECT_FALSE(frame.ok);
  EXPECT_EQ(frame.reason, "arm not found");
}

TEST_F(StatusTest, ArmRunningOffTheImageTouchesTheBorder) {
  const TrackedFrame frame = Track(DrawArm({{60, 200}, {200, 120}, {360, 60}}, 10));
  EXPECT_FALSE(frame.ok);
  EXPECT_EQ(frame.reason, "touches the image border");
}

TEST_F(StatusTest, LoopCrossesItself) {
  // Out to the right, up, back left over the arm's own start, and down across it.
  const TrackedFrame frame = Track(DrawArm({{60, 200}, {220, 200}, {220, 80}, {120, 80}, {120, 230}}, 10));
  EXPECT_FALSE(frame.ok);
  EXPECT_EQ(frame.reason.rfind("crosses itself (", 0), 0u) << frame.reason;
}

TEST_F(StatusTest, MarkFarFromTheArmDisagreesWithTheMarks) {
  Mark near{3, 0, Eigen::Vector2d(110, 201), 1.0};
  Mark far{3, 4, Eigen::Vector2d(160, 160), 1.0};  // 40 px above the arm's centreline at y = 200.
  const TrackedFrame frame = Track(DrawArm({{60, 200}, {260, 200}}, 10), {near, far});
  EXPECT_FALSE(frame.ok);
  const std::string prefix = "disagrees with the marks: marker 4 at (160.0, 160.0) px is ";
  ASSERT_EQ(frame.reason.rfind(prefix, 0), 0u) << frame.reason;
  EXPECT_NEAR(std::stod(frame.reason.substr(prefix.size())), 40.0, 1.0) << frame.reason;
}

TEST_F(StatusTest, MarkOutsideTheImageIsFlagged) {
  Mark outside{3, 2, Eigen::Vector2d(-50, 10), 1.0};
  const TrackedFrame frame = Track(DrawArm({{60, 200}, {260, 200}}, 10), {outside});
  EXPECT_FALSE(frame.ok);
  EXPECT_EQ(frame.reason, "mark outside the image: marker 2 at (-50.0, 10.0) px, image 320x240");
}

TEST_F(StatusTest, BaseMarkOutsideTheImageIsFlaggedAsTheBase) {
  const FrameTracker tracker(segmenter_, SegmenterOptions{}, base_, CenterlineOptions{}, {0});
  VideoFrame video_frame;
  video_frame.index = 3;
  video_frame.image = DrawArm({{60, 200}, {260, 200}}, 10);
  const Mark outside{3, 0, Eigen::Vector2d(-12, 200), 1.0};
  const TrackedFrame frame =
      tracker.Track(video_frame, 0.1, {outside}, false, BaseSeed{outside.position_px, false, "mark"}).frame;
  EXPECT_FALSE(frame.ok);
  EXPECT_EQ(frame.reason, "base mark outside the image: marker 0 (arc length 0) at (-12.0, 200.0) px, image 320x240");
}

TEST_F(StatusTest, FrameThatDidNotDecodeIsFlagged) {
  VideoFrame frame;
  frame.index = 5;
  frame.error = "frame 5: failed to decode";
  const TrackedFrame out = tracker_.Track(frame, 0.5, {}, false, BaseSeed{base_, false, "session"}).frame;
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.reason, "frame failed to decode: frame 5: failed to decode");
}

// ------------------------------------------------------------------ options

TEST(TrackingOptionsCheck, ErrorsNameTheFieldItsValueAndTheRule) {
  struct Case {
    std::function<void(TrackingOptions&)> change;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](TrackingOptions& o) { o.segmenter.background_samples = 2; },
       "tracking options: segmenter.background_samples: must be >= 3, got 2"},
      {[](TrackingOptions& o) { o.segmenter.blur_px = 4; },
       "tracking options: segmenter.blur_px: must be odd and >= 1, got 4"},
      {[](TrackingOptions& o) { o.segmenter.noise_sigmas = 0; },
       "tracking options: segmenter.noise_sigmas: must be > 0, got 0"},
      {[](TrackingOptions& o) { o.segmenter.base_search_fraction = 1.5; },
       "tracking options: segmenter.base_search_fraction: must be in (0, 1], got 1.5"},
      {[](TrackingOptions& o) { o.centerline.spur_radii = -1; },
       "tracking options: centerline.spur_radii: must be >= 0, got -1"},
      {[](TrackingOptions& o) { o.centerline.tip_inset_radii = 3; },
       "tracking options: centerline.tip_inset_radii: must be in [0, 2], got 3"},
      {[](TrackingOptions& o) { o.centerline.points = 1; }, "tracking options: centerline.points: must be >= 2, got 1"},
      {[](TrackingOptions& o) { o.centerline.mark_tolerance_radii = 0; },
       "tracking options: centerline.mark_tolerance_radii: must be > 0, got 0"},
      {[](TrackingOptions& o) { o.centerline.min_mark_likelihood = 1.2; },
       "tracking options: centerline.min_mark_likelihood: must be in [0, 1], got 1.2"},
      {[](TrackingOptions& o) { o.tip_filter.sigmas = -2; },
       "tracking options: tip_filter.sigmas: must be > 0, got -2"},
      {[](TrackingOptions& o) { o.threads = -1; }, "tracking options: threads: must be >= 0, got -1"},
      {[](TrackingOptions& o) { o.queue_frames = 0; }, "tracking options: queue_frames: must be >= 1, got 0"},
      {[](TrackingOptions& o) { o.overlay_codec = "h264x"; },
       "tracking options: overlay_codec: must be a four-character code, got 'h264x'"},
      {[](TrackingOptions& o) { o.base_motion_radii = 0; }, "tracking options: base_motion_radii: must be > 0, got 0"},
      {[](TrackingOptions& o) { o.base_passes = 0; }, "tracking options: base_passes: must be >= 1, got 0"},
  };
  EXPECT_NO_THROW(TrackingOptions{}.Check());
  for (const Case& c : cases) {
    TrackingOptions options;
    c.change(options);
    try {
      options.Check();
      ADD_FAILURE() << "no error; expected: " << c.message;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

// ------------------------------------------------------------------ files

class BadFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("octoarm_bad_input_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  Session SessionFor(const std::string& video) const {
    Session session;
    session.folder = dir_.string();
    session.video = video;
    session.fps = 10.0;
    session.meters_per_pixel = 0.001;
    session.base_px = Eigen::Vector2d(60, 200);
    session.base_direction_px = Eigen::Vector2d(1, 0);
    return session;
  }
  // The message of the InputError TrackArm throws; "" when it does not throw.
  std::string TrackError(const Session& session) const {
    try {
      TrackArm(session, nullptr, TrackingOptions{}, "");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

// An MJPG AVI of 10 frames of the straight arm whose 6th frame's JPEG bytes
// are zeroed: FFmpeg's read() fails on that frame only (checked on Debian 12,
// FFmpeg 5.1), and the tracker flags it and goes on.
TEST_F(BadFileTest, FrameThatFailsToDecodeMidVideoIsFlagged) {
  const std::string path = Path("arm.avi");
  {
    cv::VideoWriter writer(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(kWidth, kHeight), true);
    ASSERT_TRUE(writer.isOpened());
    const cv::Mat arm = DrawArm({{60, 200}, {260, 200}}, 10);
    for (int k = 0; k < 10; ++k) writer.write(arm);
  }
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::vector<std::size_t> starts;  // JPEG start-of-image markers FF D8 FF.
  for (std::size_t i = 0; i + 2 < bytes.size(); ++i) {
    if (static_cast<unsigned char>(bytes[i]) == 0xFF && static_cast<unsigned char>(bytes[i + 1]) == 0xD8 &&
        static_cast<unsigned char>(bytes[i + 2]) == 0xFF) {
      starts.push_back(i);
    }
  }
  ASSERT_EQ(starts.size(), 10u);
  // Up to the next frame's RIFF chunk header (8 bytes: '00dc' + size).
  for (std::size_t i = starts[5]; i < starts[6] - 8; ++i) bytes[i] = 0;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;

  Session session = SessionFor(path);
  const std::string background = Path("background.png");
  cv::imwrite(background, Scene());
  session.background = background;
  const TrackingResult result = TrackArm(session, nullptr, TrackingOptions{}, "");
  ASSERT_EQ(result.track.frames.size(), 10u);
  for (const TrackedFrame& frame : result.track.frames) {
    if (frame.index == 5) {
      EXPECT_FALSE(frame.ok);
      EXPECT_EQ(frame.reason, "frame failed to decode: frame 5: failed to decode");
    } else {
      EXPECT_TRUE(frame.ok) << "frame " << frame.index << ": " << frame.reason;
    }
  }
  EXPECT_EQ(result.summary.decode_errors, 1);
  EXPECT_EQ(result.summary.ok_frames, 9);
  EXPECT_EQ(result.summary.reasons.at("frame failed to decode"), 1);
}

// The committed clean sample cut in half: its index (moov) is at the end, so
// FFmpeg cannot open what is left.
TEST_F(BadFileTest, TruncatedMp4IsAnErrorNamingTheFile) {
  std::string bytes;
  {
    std::ifstream in("data/sessions/clean/video.mp4", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 1000u);
  const std::string path = Path("truncated.mp4");
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const std::string error = TrackError(SessionFor(path));
  EXPECT_EQ(error, path +
                       ": cannot open the video with OpenCV's FFmpeg backend (not a video, an unsupported codec, "
                       "or a truncated file)");
}

TEST_F(BadFileTest, ZeroByteVideoIsAnErrorNamingTheFile) {
  const std::string path = Path("empty.mp4");
  std::ofstream(path).close();
  EXPECT_EQ(TrackError(SessionFor(path)), path + ": the video file is empty (0 bytes)");
}

TEST_F(BadFileTest, MissingVideoIsAnErrorNamingTheFile) {
  const std::string path = Path("missing.mp4");
  EXPECT_EQ(TrackError(SessionFor(path)), path + ": video not found");
}

// OpenCV's VideoWriter refuses a 1x1 frame with every codec, so the 1x1
// video is made by the ffmpeg program (FFV1) when it is installed, and is a 1x1
// image sequence as well (the same size check, through TrackArm).
TEST_F(BadFileTest, OnePixelVideoIsAnErrorNamingTheFile) {
  std::vector<std::string> videos;
  fs::create_directories(dir_ / "tiny");
  for (int k = 0; k < 3; ++k)
    cv::imwrite(Path("tiny/f" + std::to_string(k) + ".png"), cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)));
  videos.push_back(Path("tiny"));
  // FFV1 in Matroska; lavfi's colour source cannot start at 1x1, hence the scale.
  const std::string avi = Path("tiny.mkv");
  const std::string command =
      "ffmpeg -loglevel quiet -y -f lavfi -i color=c=red:s=2x2:r=10:d=0.3 -vf scale=1:1 -c:v ffv1 '" + avi +
      "' >/dev/null 2>&1";
  if (std::system(command.c_str()) == 0 && fs::exists(avi)) videos.push_back(avi);
  std::printf("1x1 inputs: %zu (%s)\n", videos.size(),
              videos.size() > 1 ? "image sequence and FFV1 video" : "image sequence; ffmpeg could not make the video");
  for (const std::string& video : videos) {
    Session session = SessionFor(video);
    session.base_px = Eigen::Vector2d(0, 0);
    EXPECT_EQ(TrackError(session), video + (video == avi ? "" : "/f0.png") +
                                       ": frame size 1x1 px is too small to track (need at least 8x8)");
  }
}

}  // namespace
}  // namespace octoarm::tracking
