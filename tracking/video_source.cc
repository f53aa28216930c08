#include "tracking/video_source.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <regex>

#include "core/error.h"
#include "core/log/logging.h"

namespace fs = std::filesystem;

namespace octoarm::tracking {
namespace {

// Smallest frame the segmenter can work on (morphology, border margins).
constexpr int kMinFrameSidePx = 8;
// A video read fails this many times in a row: treat it as its end.
constexpr int kMaxConsecutiveDecodeFailures = 5;
// Pages a TIFF reader decodes per call (imreadmulti re-opens the file each call).
constexpr int kTiffChunkPages = 16;

bool IsImageFile(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  static const char* kImageExtensions[] = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm", ".webp"};
  return std::any_of(std::begin(kImageExtensions), std::end(kImageExtensions), [&](const char* e) { return ext == e; });
}

bool IsTiff(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".tif" || ext == ".tiff";
}

std::string SizeText(cv::Size size) { return std::to_string(size.width) + "x" + std::to_string(size.height); }

void CheckFrameSize(const std::string& path, cv::Size size) {
  if (size.width < kMinFrameSidePx || size.height < kMinFrameSidePx) {
    throw InputError(path, "frame size " + SizeText(size) + " px is too small to track (need at least " +
                               std::to_string(kMinFrameSidePx) + "x" + std::to_string(kMinFrameSidePx) + ")");
  }
}

void CheckRange(const std::string& path, const FrameRange& range, std::optional<int> frame_count) {
  if (frame_count && range.first >= *frame_count) {
    throw InputError(path, "frames.first = " + std::to_string(range.first) + " is past the end of the video (" +
                               std::to_string(*frame_count) + " frames)");
  }
}

// The last frame of the range, resolved against the frame count when it is known.
std::optional<int> ResolveLast(const FrameRange& range, std::optional<int> frame_count) {
  if (!frame_count) return range.last >= 0 ? std::optional<int>(range.last) : std::nullopt;
  if (range.last < 0 || range.last >= *frame_count) return *frame_count - 1;
  return range.last;
}

// ---------------------------------------------------------------- image lists

// Folders and printf patterns: a sorted list of files, frame k = file k.
class ImageListSource : public VideoSource {
 public:
  ImageListSource(const std::string& path, const std::string& kind, std::vector<std::string> files,
                  const FrameRange& range)
      : files_(std::move(files)) {
    info_.path = path;
    info_.kind = kind;
    info_.frame_count = static_cast<int>(files_.size());
    if (files_.empty()) throw InputError(path, "no image files found");
    CheckRange(path, range, info_.frame_count);
    info_.first = range.first;
    info_.last = ResolveLast(range, info_.frame_count);
    next_ = info_.first;
    VideoFrame first = Read(info_.first);
    if (first.image.empty()) throw InputError(files_[info_.first], first.error);
    CheckFrameSize(files_[info_.first], first.image.size());
    info_.size = first.image.size();
    info_.channels = first.image.channels();
  }

  bool Next(VideoFrame& frame) override {
    if (next_ > *info_.last) return false;
    frame = Read(next_++);
    return true;
  }

  std::vector<VideoFrame> ReadSample(const std::vector<int>& indices) override {
    std::vector<VideoFrame> out;
    for (int index : indices) {
      VideoFrame frame = Read(index);
      if (!frame.image.empty()) out.push_back(std::move(frame));
    }
    return out;
  }

 private:
  VideoFrame Read(int index) const {
    VideoFrame frame;
    frame.index = index;
    const std::string& file = files_[index];
    if (fs::exists(file) && fs::file_size(file) == 0) {
      frame.error = "frame " + std::to_string(index) + ": " + file + " is empty (0 bytes)";
      return frame;
    }
    cv::Mat image = cv::imread(file, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
    if (image.empty()) {
      frame.error = "frame " + std::to_string(index) + ": cannot decode " + file;
      return frame;
    }
    frame.image = ToWorkingImage(image);
    if (!info_.size.empty() && frame.image.size() != info_.size) {
      frame.error = "frame " + std::to_string(index) + ": " + file + " is " + SizeText(frame.image.size()) +
                    ", the first frame " + SizeText(info_.size);
      frame.image.release();
    }
    return frame;
  }

  std::vector<std::string> files_;
  int next_ = 0;
};

std::vector<std::string> ListFolder(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && IsImageFile(entry.path())) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end(), NaturalLess);
  return files;
}

// Files matching a printf pattern with one integer conversion (%d, %4d, %04d),
// ordered by their number; a gap in the numbering is reported, not a stop.
std::vector<std::string> ListPattern(const std::string& pattern) {
  const fs::path as_path(pattern);
  const std::string name = as_path.filename().string();
  const std::regex conversion("%(0?)([0-9]*)d");
  std::smatch match;
  if (!std::regex_search(name, match, conversion)) {
    throw InputError(pattern, "an image pattern needs one integer conversion such as %04d");
  }
  auto escape = [](const std::string& text) {
    static const std::regex special(R"([.^$|()\[\]{}*+?\\])");
    return std::regex_replace(text, special, R"(\$&)");
  };
  const std::string prefix = match.prefix().str(), suffix = match.suffix().str();
  if (suffix.find('%') != std::string::npos) throw InputError(pattern, "an image pattern may hold one conversion only");
  const std::string digits =
      match[2].length() > 0 && match[1].length() > 0 ? "[0-9]{" + match[2].str() + "}" : "[0-9]+";
  const std::regex file_regex(escape(prefix) + "(" + digits + ")" + escape(suffix));
  std::vector<std::pair<long long, std::string>> numbered;
  const fs::path folder = as_path.parent_path().empty() ? fs::path(".") : as_path.parent_path();
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string file = entry.path().filename().string();
    std::smatch m;
    if (entry.is_regular_file() && std::regex_match(file, m, file_regex)) {
      numbered.emplace_back(std::stoll(m[1].str()), entry.path().string());
    }
  }
  std::sort(numbered.begin(), numbered.end());
  std::vector<std::string> files;
  for (std::size_t i = 0; i < numbered.size(); ++i) {
    if (i > 0 && numbered[i].first != numbered[i - 1].first + 1) {
      log::Warning("{}: numbering jumps from {} to {}; frames are counted in file order", pattern,
                   numbered[i - 1].first, numbered[i].first);
    }
    files.push_back(numbered[i].second);
  }
  return files;
}

// ----------------------------------------------------------------- multi-page TIFF

class TiffSource : public VideoSource {
 public:
  TiffSource(const std::string& path, const FrameRange& range) {
    info_.path = path;
    const int pages = static_cast<int>(cv::imcount(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR));
    if (pages <= 0) throw InputError(path, "cannot read the TIFF (no decodable page)");
    // A single page is a still image, like any other one-image file.
    info_.kind = pages == 1 ? "image" : "tiff";
    info_.frame_count = pages;
    CheckRange(path, range, info_.frame_count);
    info_.first = range.first;
    info_.last = ResolveLast(range, info_.frame_count);
    next_ = info_.first;
    std::vector<VideoFrame> first = ReadPages(info_.first, 1);
    if (first.empty() || first[0].image.empty()) {
      throw InputError(path, "cannot decode page " + std::to_string(info_.first) + " of the TIFF");
    }
    CheckFrameSize(path, first[0].image.size());
    info_.size = first[0].image.size();
    info_.channels = first[0].image.channels();
  }

  bool Next(VideoFrame& frame) override {
    if (next_ > *info_.last) return false;
    if (chunk_position_ >= chunk_.size()) {
      chunk_ = ReadPages(next_, std::min(kTiffChunkPages, *info_.last - next_ + 1));
      chunk_position_ = 0;
    }
    frame = std::move(chunk_[chunk_position_++]);
    ++next_;
    return true;
  }

  std::vector<VideoFrame> ReadSample(const std::vector<int>& indices) override {
    std::vector<VideoFrame> out;
    for (int index : indices) {
      std::vector<VideoFrame> page = ReadPages(index, 1);
      if (!page.empty() && !page[0].image.empty()) out.push_back(std::move(page[0]));
    }
    return out;
  }

 private:
  // Always returns `count` frames; pages that fail to decode carry an error.
  std::vector<VideoFrame> ReadPages(int start, int count) const {
    std::vector<cv::Mat> mats;
    bool ok = false;
    try {
      ok = cv::imreadmulti(info_.path, mats, start, count, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
    } catch (const cv::Exception&) {
      ok = false;
    }
    std::vector<VideoFrame> frames(count);
    for (int k = 0; k < count; ++k) {
      frames[k].index = start + k;
      if (ok && k < static_cast<int>(mats.size()) && !mats[k].empty()) {
        frames[k].image = ToWorkingImage(mats[k]);
        if (!info_.size.empty() && frames[k].image.size() != info_.size) {
          frames[k].error = "frame " + std::to_string(start + k) + ": page is " + SizeText(frames[k].image.size()) +
                            ", the first page " + SizeText(info_.size);
          frames[k].image.release();
        }
      } else {
        frames[k].error = "frame " + std::to_string(start + k) + ": cannot decode the TIFF page";
      }
    }
    return frames;
  }

  std::vector<VideoFrame> chunk_;
  std::size_t chunk_position_ = 0;
  int next_ = 0;
};

// ----------------------------------------------------------------- video files

cv::VideoCapture OpenCapture(const std::string& path) {
  cv::VideoCapture capture;
  try {
    capture.open(path, cv::CAP_FFMPEG);
  } catch (const cv::Exception& e) {
    throw InputError(path, std::string("cannot open the video: ") + e.what());
  }
  if (!capture.isOpened()) {
    throw InputError(path,
                     "cannot open the video with OpenCV's FFmpeg backend (not a video, an unsupported "
                     "codec, or a truncated file)");
  }
  return capture;
}

class CaptureSource : public VideoSource {
 public:
  CaptureSource(const std::string& path, const FrameRange& range) : capture_(OpenCapture(path)) {
    info_.path = path;
    info_.kind = "video";
    const double fps = capture_.get(cv::CAP_PROP_FPS);
    if (fps > 0 && fps <= 1e4) info_.fps = fps;
    const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    if (count > 0) info_.frame_count = static_cast<int>(count);
    CheckRange(path, range, info_.frame_count);
    info_.first = range.first;
    info_.last = ResolveLast(range, info_.frame_count);
    // Decode up to the first frame of the range (grab only: no colour conversion).
    for (position_ = 0; position_ < info_.first; ++position_) {
      if (!capture_.grab()) {
        throw InputError(path, "the video ends at frame " + std::to_string(position_) +
                                   ", before frames.first = " + std::to_string(info_.first));
      }
    }
    if (!ReadOne(pending_)) {
      throw InputError(
          path, "no frame could be decoded at frame " + std::to_string(info_.first) + " (empty or truncated video)");
    }
    CheckFrameSize(path, pending_.image.size());
    info_.size = pending_.image.size();
    info_.channels = pending_.image.channels();
    has_pending_ = true;
  }

  bool Next(VideoFrame& frame) override {
    if (has_pending_) {
      frame = std::move(pending_);
      has_pending_ = false;
      return true;
    }
    if (finished_ || (info_.last && position_ > *info_.last)) return false;
    const int expected = position_;
    if (ReadOne(frame)) return true;
    // A failed read before the container's last frame: a frame that did not
    // decode. Flag it and try the next; several in a row mean the data ends.
    ++consecutive_failures_;
    const bool before_the_end = info_.frame_count && expected < *info_.frame_count;
    if (before_the_end && consecutive_failures_ < kMaxConsecutiveDecodeFailures) {
      frame = VideoFrame();
      frame.index = expected;
      frame.error = "frame " + std::to_string(expected) + ": failed to decode";
      ++position_;
      return true;
    }
    if (before_the_end) {
      log::Warning("{}: the video stops decoding at frame {} of {} (truncated?)", info_.path, expected,
                   *info_.frame_count);
    }
    finished_ = true;
    return false;
  }

  std::vector<VideoFrame> ReadSample(const std::vector<int>& indices) override {
    // Sequential grab() through an independent capture: seeking in long-GOP
    // codecs decodes from the previous key frame anyway and is not exact.
    std::vector<VideoFrame> out;
    if (indices.empty()) return out;
    cv::VideoCapture capture = OpenCapture(info_.path);
    int position = 0;
    for (int index : indices) {
      while (position < index && capture.grab()) ++position;
      if (position != index || !capture.grab()) break;
      ++position;
      cv::Mat image;
      if (!capture.retrieve(image) || image.empty()) continue;
      VideoFrame frame;
      frame.index = index;
      frame.image = ToWorkingImage(image);
      if (frame.image.size() == info_.size) out.push_back(std::move(frame));
    }
    return out;
  }

 private:
  bool ReadOne(VideoFrame& frame) {
    cv::Mat image;
    bool ok = false;
    try {
      ok = capture_.read(image);
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (!ok || image.empty()) return false;
    frame = VideoFrame();
    frame.index = position_++;
    frame.image = ToWorkingImage(image);
    consecutive_failures_ = 0;
    if (!info_.size.empty() && frame.image.size() != info_.size) {
      frame.error = "frame " + std::to_string(frame.index) + ": size changed to " + SizeText(frame.image.size());
      frame.image.release();
    }
    return true;
  }

  cv::VideoCapture capture_;
  VideoFrame pending_;
  bool has_pending_ = false;
  bool finished_ = false;
  int position_ = 0;
  int consecutive_failures_ = 0;
};

}  // namespace

bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i_end = i, j_end = j;
      while (i_end < a.size() && std::isdigit(static_cast<unsigned char>(a[i_end]))) ++i_end;
      while (j_end < b.size() && std::isdigit(static_cast<unsigned char>(b[j_end]))) ++j_end;
      // Compare the numbers by value: strip leading zeros, then length, then digits.
      std::size_t ia = i, jb = j;
      while (ia + 1 < i_end && a[ia] == '0') ++ia;
      while (jb + 1 < j_end && b[jb] == '0') ++jb;
      if (i_end - ia != j_end - jb) return i_end - ia < j_end - jb;
      const int cmp = a.compare(ia, i_end - ia, b, jb, j_end - jb);
      if (cmp != 0) return cmp < 0;
      if (i_end - i != j_end - j) return i_end - i < j_end - j;  // "01" after "1"
      i = i_end;
      j = j_end;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

cv::Mat ToWorkingImage(const cv::Mat& image) {
  cv::Mat out = image;
  if (out.depth() != CV_8U) {
    double low = 0, high = 0;
    cv::minMaxLoc(out.reshape(1), &low, &high);
    // 16-bit and float images keep their relative brightness: scale the full range of the type.
    const double full = out.depth() == CV_16U ? 65535.0 : out.depth() == CV_16S ? 32767.0 : (high <= 1.0 ? 1.0 : high);
    out.convertTo(out, CV_8U, 255.0 / full);
  }
  if (out.channels() == 4) {
    cv::cvtColor(out, out, cv::COLOR_BGRA2BGR);
  } else if (out.channels() == 2) {
    std::vector<cv::Mat> planes;
    cv::split(out, planes);
    out = planes[0];
  }
  return out;
}

std::unique_ptr<VideoSource> VideoSource::Open(const std::string& path, const FrameRange& range) {
  if (path.find('%') != std::string::npos) {
    return std::make_unique<ImageListSource>(path, "pattern", ListPattern(path), range);
  }
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "video not found");
  if (fs::is_directory(path, ec)) return std::make_unique<ImageListSource>(path, "folder", ListFolder(path), range);
  if (fs::file_size(path, ec) == 0) throw InputError(path, "the video file is empty (0 bytes)");
  if (IsTiff(path)) return std::make_unique<TiffSource>(path, range);
  // One image file (a photograph): a clip of one frame.
  if (IsImageFile(path)) return std::make_unique<ImageListSource>(path, "image", std::vector<std::string>{path}, range);
  return std::make_unique<CaptureSource>(path, range);
}

}  // namespace octoarm::tracking
