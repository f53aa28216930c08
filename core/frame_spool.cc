#include "core/frame_spool.h"

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace octoarm {

struct TrackedFrameSpool::File {
  std::FILE* stream = nullptr;
  std::string text;  // one frame's record, reused.
  ~File() {
    if (stream) std::fclose(stream);
  }
};

namespace {

template <typename T>
void Put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}
void PutString(std::string& out, const std::string& text) {
  Put(out, static_cast<std::uint64_t>(text.size()));
  out += text;
}
void PutPoints(std::string& out, const std::vector<Eigen::Vector2d>& points) {
  Put(out, static_cast<std::uint64_t>(points.size()));
  out.append(reinterpret_cast<const char*>(points.data()), points.size() * sizeof(Eigen::Vector2d));
}

// Reads a record back field by field; a short read is a broken spool.
class Reader {
 public:
  explicit Reader(std::FILE* stream) : stream_(stream) {}
  void Bytes(void* to, std::size_t size) {
    if (size && std::fread(to, 1, size, stream_) != size) throw std::runtime_error("the frame spool file is cut short");
  }
  template <typename T>
  T Get() {
    T value;
    Bytes(&value, sizeof value);
    return value;
  }
  std::string String() {
    std::string text(Get<std::uint64_t>(), '\0');
    Bytes(text.data(), text.size());
    return text;
  }
  void Points(std::vector<Eigen::Vector2d>& points) {
    points.resize(Get<std::uint64_t>());
    Bytes(points.data(), points.size() * sizeof(Eigen::Vector2d));
  }

 private:
  std::FILE* stream_;
};

void ReadFrame(Reader& in, TrackedFrame& frame) {
  frame.index = in.Get<int>();
  frame.t_s = in.Get<double>();
  frame.ok = in.Get<bool>();
  frame.reason = in.String();
  in.Points(frame.centerline_px);
  in.Points(frame.centerline_m);
  frame.marks.resize(in.Get<std::uint64_t>());
  for (FrameMark& mark : frame.marks) mark = in.Get<FrameMark>();
  frame.base_px = in.Get<Eigen::Vector2d>();
  frame.base_source = in.String();
  frame.tip_cut_px = in.Get<double>();
}

}  // namespace

TrackedFrameSpool::TrackedFrameSpool() : file_(std::make_unique<File>()) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path();
  std::string name = (folder / "octoarm-frames-XXXXXX").string();
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    throw std::runtime_error("cannot make a temporary file in " + folder.string() + ": " + std::strerror(errno));
  }
  ::unlink(name.c_str());
  file_->stream = fdopen(fd, "w+b");
  if (!file_->stream) {
    ::close(fd);
    throw std::runtime_error("cannot open a temporary file in " + folder.string());
  }
}

TrackedFrameSpool::~TrackedFrameSpool() = default;
TrackedFrameSpool::TrackedFrameSpool(TrackedFrameSpool&&) noexcept = default;
TrackedFrameSpool& TrackedFrameSpool::operator=(TrackedFrameSpool&&) noexcept = default;

void TrackedFrameSpool::Add(const TrackedFrame& frame) {
  std::string& out = file_->text;
  out.clear();
  Put(out, frame.index);
  Put(out, frame.t_s);
  Put(out, frame.ok);
  PutString(out, frame.reason);
  PutPoints(out, frame.centerline_px);
  PutPoints(out, frame.centerline_m);
  Put(out, static_cast<std::uint64_t>(frame.marks.size()));
  for (const FrameMark& mark : frame.marks) Put(out, mark);
  Put(out, frame.base_px);
  PutString(out, frame.base_source);
  Put(out, frame.tip_cut_px);
  if (std::fwrite(out.data(), 1, out.size(), file_->stream) != out.size()) {
    throw std::runtime_error("cannot write the frame spool file (temporary directory full?)");
  }
  ++size_;
}

FrameSequence<TrackedFrame> TrackedFrameSpool::Frames() const {
  return FrameSequence<TrackedFrame>(size_, [this](const FrameSequence<TrackedFrame>::Visit& visit) {
    std::FILE* stream = file_->stream;
    if (std::fflush(stream) != 0 || std::fseek(stream, 0, SEEK_SET) != 0) {
      throw std::runtime_error("cannot read the frame spool file back");
    }
    Reader in(stream);
    TrackedFrame frame;
    for (std::size_t k = 0; k < size_; ++k) {
      ReadFrame(in, frame);
      visit(k, frame);
    }
    std::fseek(stream, 0, SEEK_END);
  });
}

}  // namespace octoarm
