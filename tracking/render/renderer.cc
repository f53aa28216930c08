#include "tracking/render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/bend.h"
#include "core/error.h"
#include "core/io/render_io.h"
#include "core/io/trajectory_io.h"
#include "tracking/render/frame_renderer.h"

namespace fs = std::filesystem;

namespace octoarm::tracking {
namespace {

constexpr char kVideoFile[] = "video.mp4";
constexpr char kFramesFolder[] = "frames";
constexpr char kFramePattern[] = "frame_%05d.png";

void CheckInputs(const ArmTrajectory& trajectory, const RodParameters& rod, const RenderParameters& render) {
  if (trajectory.s_m.size() < 2) throw InputError("trajectory", "needs at least two arc lengths in s");
  if (trajectory.frames.empty()) throw InputError("trajectory", "has no frames");
  for (std::size_t k = 0; k < trajectory.frames.size(); ++k) {
    const ArmFrame& frame = trajectory.frames[k];
    if (frame.x_m.size() != trajectory.s_m.size() || frame.y_m.size() != trajectory.s_m.size()) {
      throw InputError("trajectory", "frame " + std::to_string(k) + ": x and y need one value per arc length");
    }
    if (k > 0 && !(frame.t_s > trajectory.frames[k - 1].t_s)) {
      throw InputError("trajectory", "frame " + std::to_string(k) + ": times must increase");
    }
  }
  if (!(rod.length_m > 0)) throw InputError("rod", "length must be > 0");
  if (render.width_px <= 0 || render.height_px <= 0) throw InputError("render", "image size must be > 0");
  if (!(render.fps > 0)) throw InputError("render.fps", "must be > 0");
  if (render.format != "mp4" && render.format != "png") throw InputError("render.format", "expected mp4 or png");
  if (render.supersample < 1) throw InputError("render.supersample", "must be >= 1");
  if (render.motion_blur_samples < 1) throw InputError("render.motion_blur_samples", "must be >= 1");
}

// Where the distractor is: a straight drift at constant speed, reflected at
// the image borders (a triangle wave per axis).
struct DistractorPath {
  Eigen::Vector2d start_px;
  Eigen::Vector2d velocity_px_per_s;
  double t0_s = 0.0;
  Eigen::Vector2d low_px, high_px;

  Eigen::Vector2d At(double t_s) const {
    Eigen::Vector2d p = start_px + (t_s - t0_s) * velocity_px_per_s;
    for (int axis = 0; axis < 2; ++axis) {
      const double span = high_px[axis] - low_px[axis];
      double u = std::fmod(p[axis] - low_px[axis], 2 * span);
      if (u < 0) u += 2 * span;
      p[axis] = low_px[axis] + (u <= span ? u : 2 * span - u);
    }
    return p;
  }
};

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double length2 = d.squaredNorm();
  const double u = length2 > 0 ? std::clamp((p - a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (p - a - u * d).norm();
}

// The least gap [px] between a disc and the arm's body (the body taken as a
// chain of capsules of the larger end radius: never closer than the truth).
double GapToArm(const Eigen::Vector2d& center_px, double radius_px, const ArmOutline& outline) {
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < outline.center_px.size(); ++i) {
    const double r = std::max(outline.radius_px[i], outline.radius_px[i + 1]);
    gap = std::min(gap, DistanceToSegment(center_px, outline.center_px[i], outline.center_px[i + 1]) - r - radius_px);
  }
  return gap;
}

// Tries random drifts until one keeps its clearance from the arm at every
// rendered instant; nullopt when none of them does.
std::optional<DistractorPath> PlanDistractor(const std::vector<double>& times_s,
                                             const std::vector<ArmOutline>& outlines, const RenderParameters& render,
                                             std::mt19937_64& rng) {
  const double r = render.distractor_radius_px;
  DistractorPath path;
  path.low_px = Eigen::Vector2d(r + 1, r + 1);
  path.high_px = Eigen::Vector2d(render.width_px - r - 2, render.height_px - r - 2);
  if (!(path.high_px.x() > path.low_px.x() && path.high_px.y() > path.low_px.y())) return std::nullopt;
  path.t0_s = times_s.front();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int kAttempts = 500;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    path.start_px = path.low_px + (path.high_px - path.low_px).cwiseProduct(Eigen::Vector2d(unit(rng), unit(rng)));
    const double speed = 20 + 60 * unit(rng);
    const double angle = 2 * std::numbers::pi * unit(rng);
    path.velocity_px_per_s = speed * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    bool clear = true;
    for (std::size_t k = 0; k < times_s.size() && clear; ++k) {
      clear = GapToArm(path.At(times_s[k]), r, outlines[k]) >= render.distractor_clearance_px;
    }
    if (clear) return path;
  }
  return std::nullopt;
}

std::string FormatPixel(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4f", value);
  return text;
}

// One drawn mark per (frame, marker); a dropped mark has no position.
struct DrawnMark {
  bool present = false;
  Eigen::Vector2d position_px = Eigen::Vector2d::Zero();
};

std::string MarkersCsv(const std::vector<std::vector<DrawnMark>>& marks, const std::string& layout) {
  std::string csv;
  const std::size_t markers = marks.empty() ? 0 : marks.front().size();
  if (layout == "deeplabcut") {
    // DeepLabCut's three header rows; a dropped mark leaves its x, y and likelihood cells empty.
    std::string scorer = "scorer", bodyparts = "bodyparts", coords = "coords";
    for (std::size_t m = 0; m < markers; ++m) {
      for (const char* axis : {"x", "y", "likelihood"}) {
        scorer += ",octoarm_synth";
        bodyparts += ",sucker" + std::to_string(m);
        coords += std::string(",") + axis;
      }
    }
    csv = scorer + "\n" + bodyparts + "\n" + coords + "\n";
    for (std::size_t k = 0; k < marks.size(); ++k) {
      csv += std::to_string(k);
      for (const DrawnMark& mark : marks[k]) {
        if (!mark.present) {
          csv += ",,,";
          continue;
        }
        csv += ',';
        csv += FormatPixel(mark.position_px.x());
        csv += ',';
        csv += FormatPixel(mark.position_px.y());
        csv += ",1";
      }
      csv += "\n";
    }
    return csv;
  }
  csv = "frame,marker,x_px,y_px\n";
  for (std::size_t k = 0; k < marks.size(); ++k) {
    for (std::size_t m = 0; m < marks[k].size(); ++m) {
      const DrawnMark& mark = marks[k][m];
      csv += std::to_string(k);
      csv += ',';
      csv += std::to_string(m);
      csv += ',';
      if (mark.present) {
        csv += FormatPixel(mark.position_px.x());
        csv += ',';
        csv += FormatPixel(mark.position_px.y());
      } else {
        csv += ',';
      }
      csv += '\n';
    }
  }
  return csv;
}

// Writes frames under a temporary name and moves them into place on
// Commit(); destroyed uncommitted, it removes what it wrote.
class FrameSink {
 public:
  FrameSink(const fs::path& folder, const RenderParameters& render) : folder_(folder), png_(render.format == "png") {
    if (png_) {
      temp_ = folder / (std::string(".") + kFramesFolder + ".partial");
      fs::remove_all(temp_);
      fs::create_directories(temp_);
      codec_ = "png";
      return;
    }
    // FFmpeg picks the container from the extension, so the temporary keeps ".mp4".
    temp_ = folder / ".video.partial.mp4";
    const cv::Size size(render.width_px, render.height_px);
    for (const char* codec : {"avc1", "mp4v"}) {
      const int fourcc = cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
      if (writer_.open(temp_.string(), cv::CAP_FFMPEG, fourcc, render.fps, size, true)) {
        codec_ = codec;
        break;
      }
    }
    if (!writer_.isOpened()) {
      throw std::runtime_error(temp_.string() + ": OpenCV's FFmpeg backend cannot write MP4 (tried avc1, mp4v)");
    }
  }
  ~FrameSink() {
    if (committed_) return;
    writer_.release();
    std::error_code ignored;
    fs::remove_all(temp_, ignored);
  }

  void Write(const cv::Mat& frame) {
    if (png_) {
      char name[64];
      std::snprintf(name, sizeof(name), kFramePattern, count_);
      const fs::path file = temp_ / name;
      if (!cv::imwrite(file.string(), frame)) throw std::runtime_error(file.string() + ": cannot write the frame");
    } else {
      writer_.write(frame);
    }
    ++count_;
  }

  // Moves the frames into place; returns the path session.json names.
  std::string Commit() {
    fs::path final_path;
    std::string video;
    if (png_) {
      final_path = folder_ / kFramesFolder;
      video = std::string(kFramesFolder) + "/" + kFramePattern;
    } else {
      writer_.release();
      if (!fs::exists(temp_) || fs::file_size(temp_) == 0) {
        throw std::runtime_error(temp_.string() + ": the video writer produced no file");
      }
      final_path = folder_ / kVideoFile;
      video = kVideoFile;
    }
    fs::remove_all(final_path);
    fs::rename(temp_, final_path);
    committed_ = true;
    return video;
  }

  const std::string& codec() const { return codec_; }

 private:
  fs::path folder_;
  bool png_;
  fs::path temp_;
  cv::VideoWriter writer_;
  std::string codec_;
  int count_ = 0;
  bool committed_ = false;
};

nlohmann::json PixelList(const std::vector<Eigen::Vector2d>& points) {
  nlohmann::json list = nlohmann::json::array();
  for (const Eigen::Vector2d& p : points) list.push_back({p.x(), p.y()});
  return list;
}

}  // namespace

SynthSummary RenderSession(const ArmTrajectory& trajectory, const RodParameters& rod, const RenderParameters& render,
                           const std::string& session_folder, const SynthOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckInputs(trajectory, rod, render);
  const fs::path folder(session_folder);
  fs::create_directories(folder);
  // A folder being re-rendered must not look complete until it is again.
  fs::remove(folder / "session.json");

  // One generator for everything, drawn in a fixed order: background, skin,
  // flicker phase, distractor path, marks, then one noise seed per frame.
  std::mt19937_64 rng(render.seed);
  const std::vector<double> marker_s = render.marks.ArcLengths(rod.length_m);
  const FrameRenderer renderer(rod, render, marker_s, rng);
  const Camera& camera = renderer.camera();

  const std::vector<double> times = VideoFrameTimes(trajectory, render.fps);
  const int frame_count = static_cast<int>(times.size());
  const int samples = render.motion_blur_samples;
  // Motion-blur sample times, centred on each frame's time.
  std::vector<double> sample_times;
  for (double t : times) {
    for (int j = 0; j < samples; ++j) {
      const double offset = samples == 1 ? 0.0 : (static_cast<double>(j) / (samples - 1) - 0.5);
      sample_times.push_back(t + offset * render.motion_blur_exposure / render.fps);
    }
  }
  std::vector<ArmPose> sample_poses;
  std::vector<ArmOutline> sample_outlines;
  sample_poses.reserve(sample_times.size());
  for (double t : sample_times) {
    sample_poses.push_back(InterpolatePose(trajectory, t));
    sample_outlines.push_back(ProjectArm(sample_poses.back(), rod, camera));
  }
  std::vector<ArmPose> poses;
  for (double t : times) poses.push_back(InterpolatePose(trajectory, t));

  std::optional<DistractorPath> distractor;
  if (render.distractor) distractor = PlanDistractor(sample_times, sample_outlines, render, rng);

  // Marks: every draw is made whether or not the mark is dropped, so the
  // noise of one mark does not depend on the fate of another.
  SynthSummary summary;
  std::vector<std::vector<DrawnMark>> marks(frame_count, std::vector<DrawnMark>(marker_s.size()));
  std::vector<std::vector<Eigen::Vector2d>> true_marks(frame_count);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  for (int k = 0; k < frame_count; ++k) {
    for (std::size_t m = 0; m < marker_s.size(); ++m) {
      const Eigen::Vector2d truth_px = camera.PixelFromLab(PointAt(poses[k], marker_s[m]));
      true_marks[k].push_back(truth_px);
      const bool dropped = unit(rng) < render.marks.drop_probability;
      const double dx = gaussian(rng), dy = gaussian(rng);
      const Eigen::Vector2d marked = truth_px + render.marks.noise_px * Eigen::Vector2d(dx, dy);
      const bool inside = marked.x() >= -0.5 && marked.y() >= -0.5 && marked.x() < render.width_px - 0.5 &&
                          marked.y() < render.height_px - 0.5;
      marks[k][m] = {!dropped && inside, marked};
      (marks[k][m].present ? summary.marks_written : summary.marks_dropped) += 1;
    }
  }

  FrameSink sink(folder, render);
  cv::Mat image;
  for (int k = 0; k < frame_count; ++k) {
    const std::vector<ArmPose> exposure(sample_poses.begin() + k * samples, sample_poses.begin() + (k + 1) * samples);
    std::vector<Eigen::Vector2d> distractor_px;
    if (distractor) {
      for (int j = 0; j < samples; ++j) distractor_px.push_back(distractor->At(sample_times[k * samples + j]));
    }
    const std::uint64_t noise_seed = rng();
    renderer.Render(exposure, distractor_px, renderer.GainAt(times[k]), noise_seed, image);
    sink.Write(image);
    if (options.progress) options.progress(k + 1, frame_count);
  }
  const std::string video = sink.Commit();

  summary.files.folder = folder.string();
  summary.files.video = (folder / (render.format == "png" ? kFramesFolder : kVideoFile)).string();
  summary.files.markers = (folder / "markers.csv").string();
  io::WriteFileAtomic(summary.files.markers, MarkersCsv(marks, render.marks.layout));
  if (render.write_background) {
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", renderer.background(), png)) throw std::runtime_error("cannot encode background.png");
    summary.files.background = (folder / "background.png").string();
    io::WriteFileAtomic(summary.files.background, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  }

  // truth.json: the rendered arm per video frame, and the bend point over time.
  nlohmann::json frames = nlohmann::json::array();
  ArmTrajectory filmed;  // the arm at the video's frame times, for the bend-speed profile.
  filmed.s_m = trajectory.s_m;
  for (int k = 0; k < frame_count; ++k) {
    const ArmPose& pose = poses[k];
    std::vector<Eigen::Vector2d> centerline_px;
    for (std::size_t i = 0; i < pose.s_m.size(); ++i) centerline_px.push_back(camera.PixelFromLab({pose.x_m[i], pose.y_m[i]}));
    nlohmann::json frame = {{"index", k},
                            {"t", pose.t_s},
                            {"x", pose.x_m},
                            {"y", pose.y_m},
                            {"kappa", pose.kappa_per_m},
                            {"centerline_px", PixelList(centerline_px)},
                            {"markers_px", PixelList(true_marks[k])}};
    if (distractor) {
      const Eigen::Vector2d p = distractor->At(times[k]);
      frame["distractor_px"] = {p.x(), p.y()};
    }
    const BendPoint point = FindBendPoint(pose);
    const Eigen::Vector2d point_px = camera.PixelFromLab(point.position_m);
    frame["bend"] = {{"s", point.s_m},
                     {"x", point.position_m.x()},
                     {"y", point.position_m.y()},
                     {"kappa", point.kappa_per_m},
                     {"px", {point_px.x(), point_px.y()}}};
    frames.push_back(std::move(frame));
    ArmFrame arm;
    arm.t_s = pose.t_s;
    arm.x_m = pose.x_m;
    arm.y_m = pose.y_m;
    arm.kappa_per_m = pose.kappa_per_m;
    filmed.frames.push_back(std::move(arm));
  }
  // The true bend-speed profile, measured by core/bend exactly as the
  // pipeline measures the reconstruction (so at the video's frame rate).
  nlohmann::json bend = nullptr;
  std::string bend_note;
  try {
    bend = io::BendToJson(TrackBend(filmed));
  } catch (const std::invalid_argument& e) {
    bend_note = e.what();  // e.g. too few frames for the low-pass filter.
  }
  std::vector<double> radius_m;
  for (double s : trajectory.s_m) radius_m.push_back(rod.RadiusAt(s));
  nlohmann::json truth = {{"fps", render.fps},
                          {"width", render.width_px},
                          {"height", render.height_px},
                          {"meters_per_pixel", render.meters_per_pixel},
                          {"base_px", {render.base_px.x(), render.base_px.y()}},
                          {"base_direction_px", {render.base_direction_px.x(), render.base_direction_px.y()}},
                          {"arm_length", rod.length_m},
                          {"s", trajectory.s_m},
                          {"radius", radius_m},
                          {"marker_arclengths", marker_s},
                          {"distractor_radius_px", distractor ? nlohmann::json(render.distractor_radius_px) : nlohmann::json(nullptr)},
                          {"frames", std::move(frames)},
                          {"bend", std::move(bend)},
                          {"bend_note", bend_note},
                          {"render", io::RenderToJson(render)}};
  summary.files.truth = (folder / "truth.json").string();
  io::WriteJsonOutput(summary.files.truth, "truth", std::move(truth), options.inputs);

  // session.json last: its presence means the folder is complete. It is an
  // input file of the video side (strictly validated), so it carries only
  // the SPEC's keys and is not stamped like an output.
  nlohmann::json session = {{"schema", "octoarm.session/1"},
                            {"video", video},
                            {"fps", render.fps},
                            {"meters_per_pixel", render.meters_per_pixel},
                            {"base_px", {render.base_px.x(), render.base_px.y()}},
                            {"base_direction_px", {render.base_direction_px.x(), render.base_direction_px.y()}},
                            {"arm_length", rod.length_m},
                            {"frames", {{"first", 0}, {"last", -1}}},
                            {"markers", "markers.csv"},
                            {"marker_arclengths", marker_s}};
  if (render.write_background) session["background"] = "background.png";
  if (options.simulation) session["simulation"] = *options.simulation;
  io::CheckAllFinite(session);
  summary.files.session_json = (folder / "session.json").string();
  io::WriteFileAtomic(summary.files.session_json, session.dump(2) + "\n");

  summary.frames = frame_count;
  summary.codec = sink.codec();
  summary.distractor = distractor.has_value();
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace octoarm::tracking
