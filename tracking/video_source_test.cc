// Inputs of every kind, and bad input as clear errors or flagged frames.

#include "tracking/video_source.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"

namespace octoarm::tracking {
namespace {

namespace fs = std::filesystem;

class VideoSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("octoarm_video_source_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  // A 32x24 grey frame whose pixel (0, 0) holds `value`.
  static cv::Mat Frame(int value) {
    cv::Mat image(24, 32, CV_8UC3, cv::Scalar(100, 100, 100));
    image.at<cv::Vec3b>(0, 0) = cv::Vec3b(value, value, value);
    return image;
  }
  fs::path dir_;
};

std::string ErrorOf(const std::string& path) {
  try {
    VideoSource::Open(path, FrameRange{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(NaturalLess, OrdersNumbersByValue) {
  EXPECT_TRUE(NaturalLess("img2.png", "img10.png"));
  EXPECT_FALSE(NaturalLess("img10.png", "img2.png"));
  EXPECT_TRUE(NaturalLess("a1b2", "a1b10"));
  EXPECT_TRUE(NaturalLess("frame_0009", "frame_0010"));
}

TEST_F(VideoSourceTest, MissingFileNamesThePath) {
  const std::string error = ErrorOf(Path("nope.mp4"));
  EXPECT_NE(error.find("nope.mp4"), std::string::npos) << error;
  EXPECT_NE(error.find("not found"), std::string::npos) << error;
}

TEST_F(VideoSourceTest, ZeroByteFileIsAnError) {
  std::ofstream(Path("empty.mp4")).close();
  const std::string error = ErrorOf(Path("empty.mp4"));
  EXPECT_NE(error.find("empty.mp4"), std::string::npos) << error;
  EXPECT_NE(error.find("0 bytes"), std::string::npos) << error;
}

TEST_F(VideoSourceTest, GarbageFileIsAnError) {
  std::ofstream(Path("garbage.mp4")) << std::string(5000, 'x');
  const std::string error = ErrorOf(Path("garbage.mp4"));
  EXPECT_NE(error.find("garbage.mp4"), std::string::npos) << error;
}

TEST_F(VideoSourceTest, OnePixelVideoIsAnError) {
  fs::create_directories(dir_ / "tiny");
  cv::imwrite(Path("tiny/f0.png"), cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)));
  const std::string error = ErrorOf(Path("tiny"));
  EXPECT_NE(error.find("1x1"), std::string::npos) << error;
}

TEST_F(VideoSourceTest, FolderInNaturalOrderWithABrokenFrameFlagged) {
  fs::create_directories(dir_ / "frames");
  for (int k : {0, 1, 2, 10}) cv::imwrite(Path("frames/img" + std::to_string(k) + ".png"), Frame(k));
  std::ofstream(Path("frames/img3.png")) << "not a png";  // a frame that fails to decode
  std::unique_ptr<VideoSource> source = VideoSource::Open(Path("frames"), FrameRange{});
  EXPECT_EQ(source->info().frame_count, 5);
  EXPECT_EQ(source->info().size, cv::Size(32, 24));
  std::vector<int> values;
  VideoFrame frame;
  while (source->Next(frame)) values.push_back(frame.image.empty() ? -1 : frame.image.at<cv::Vec3b>(0, 0)[0]);
  EXPECT_EQ(values, (std::vector<int>{0, 1, 2, -1, 10}));
}

TEST_F(VideoSourceTest, PatternStartingAtTenAndRange) {
  fs::create_directories(dir_ / "seq");
  for (int k = 10; k < 16; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "seq/frame_%04d.png", k);
    cv::imwrite(Path(name), Frame(k));
  }
  std::unique_ptr<VideoSource> source = VideoSource::Open(Path("seq/frame_%04d.png"), FrameRange{2, 4});
  std::vector<int> indices, values;
  VideoFrame frame;
  while (source->Next(frame)) {
    indices.push_back(frame.index);
    values.push_back(frame.image.at<cv::Vec3b>(0, 0)[0]);
  }
  EXPECT_EQ(indices, (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(values, (std::vector<int>{12, 13, 14}));
}

TEST_F(VideoSourceTest, MultiPageTiff) {
  std::vector<cv::Mat> pages = {Frame(5), Frame(6), Frame(7)};
  ASSERT_TRUE(cv::imwritemulti(Path("stack.tif"), pages));
  std::unique_ptr<VideoSource> source = VideoSource::Open(Path("stack.tif"), FrameRange{});
  EXPECT_EQ(source->info().frame_count, 3);
  EXPECT_EQ(source->info().kind, "tiff");
  std::vector<int> values;
  VideoFrame frame;
  while (source->Next(frame)) values.push_back(frame.image.at<cv::Vec3b>(0, 0)[0]);
  EXPECT_EQ(values, (std::vector<int>{5, 6, 7}));
}

// A photograph is a clip of one frame, whatever its format; the session gives the frame rate.
TEST_F(VideoSourceTest, OneImageFileIsAOneFrameClip) {
  for (const std::string name : {"photo.png", "photo.jpg", "photo.bmp", "photo.tif", "PHOTO.PNG"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(cv::imwrite(Path(name), Frame(200)));
    std::unique_ptr<VideoSource> source = VideoSource::Open(Path(name), FrameRange{});
    EXPECT_EQ(source->info().kind, "image");
    EXPECT_EQ(source->info().frame_count, 1);
    EXPECT_EQ(source->info().first, 0);
    EXPECT_EQ(source->info().last, 0);
    EXPECT_FALSE(source->info().fps.has_value());
    EXPECT_EQ(source->info().size, cv::Size(32, 24));
    EXPECT_EQ(source->info().channels, 3);
    VideoFrame frame;
    ASSERT_TRUE(source->Next(frame));
    EXPECT_EQ(frame.index, 0);
    EXPECT_NEAR(frame.image.at<cv::Vec3b>(0, 0)[0], 200, 8);  // jpg is lossy.
    EXPECT_FALSE(source->Next(frame));
    const std::vector<VideoFrame> sample = source->ReadSample({0});
    ASSERT_EQ(sample.size(), 1u);
    EXPECT_EQ(sample[0].image.size(), cv::Size(32, 24));
  }
}

TEST_F(VideoSourceTest, OneGreyImageKeepsOneChannel) {
  ASSERT_TRUE(cv::imwrite(Path("grey.png"), cv::Mat(24, 32, CV_8UC1, cv::Scalar(77))));
  std::unique_ptr<VideoSource> source = VideoSource::Open(Path("grey.png"), FrameRange{});
  EXPECT_EQ(source->info().kind, "image");
  EXPECT_EQ(source->info().channels, 1);
}

TEST_F(VideoSourceTest, OneImagePastItsOnlyFrameIsAnError) {
  ASSERT_TRUE(cv::imwrite(Path("still.png"), Frame(1)));
  try {
    VideoSource::Open(Path("still.png"), FrameRange{1, -1});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames.first = 1"), std::string::npos) << e.what();
  }
}

TEST_F(VideoSourceTest, UndecodableImageFileNamesIt) {
  std::ofstream(Path("broken.png")) << "not a png";
  const std::string error = ErrorOf(Path("broken.png"));
  EXPECT_NE(error.find("broken.png"), std::string::npos) << error;
}

TEST_F(VideoSourceTest, RangePastTheEndIsAnError) {
  fs::create_directories(dir_ / "two");
  cv::imwrite(Path("two/a0.png"), Frame(0));
  cv::imwrite(Path("two/a1.png"), Frame(1));
  try {
    VideoSource::Open(Path("two"), FrameRange{5, -1});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames.first = 5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace octoarm::tracking
