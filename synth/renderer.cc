#include "synth/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <random>

#include "core/analysis/bend.h"
#include "core/check.h"
#include "core/error.h"
#include "core/io/session_io.h"
#include "core/io/trajectory_io.h"
#include "core/polyline.h"
#include "synth/frame_renderer.h"
#include "synth/render_io.h"

namespace fs = std::filesystem;

namespace octoarm::synth {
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
  OptionsCheck("rod").Positive("length", rod.length_m);
  OptionsCheck("render")
      .Positive("width", render.width_px)
      .Positive("height", render.height_px)
      .Positive("fps", render.fps)
      .Require(render.format == "mp4" || render.format == "png", "format", render.format, "mp4 or png")
      .AtLeast("supersample", render.supersample, 1)
      .AtLeast("motion_blur_samples", render.motion_blur_samples, 1);
  if (render.meters_per_pixel) OptionsCheck("render").Positive("meters_per_pixel", *render.meters_per_pixel);
  const bool known_end = std::find(std::begin(kBaseEnds), std::end(kBaseEnds), render.base_end) != std::end(kBaseEnds);
  OptionsCheck("render").Require(known_end, "base_end", render.base_end, "cut, round, body or edge");
  if (render.base_end == "body") {
    // The mantle must be wider than the arm it hides the root of.
    OptionsCheck("render")
        .Positive("body_radii_m[0]", render.body_radii_m.x())
        .Require(render.body_radii_m.y() > rod.base_radius_m, "body_radii_m[1]", render.body_radii_m.y(),
                 "> rod.base_radius = " + FormatNumber(rod.base_radius_m));
  }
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

// The least gap [px] between a disc and the arm's body (the body taken as a
// chain of capsules of the larger end radius, the mantle as its
// circumscribed disc: never closer than the truth).
double GapToArm(const Eigen::Vector2d& center_px, double radius_px, const ArmOutline& outline) {
  double gap = std::numeric_limits<double>::infinity();
  if (outline.mantle) {
    gap = (center_px - outline.mantle->center_px).norm() - outline.mantle->radii_px.maxCoeff() - radius_px;
  }
  for (std::size_t i = 0; i + 1 < outline.center_px.size(); ++i) {
    const double r = std::max(outline.radius_px[i], outline.radius_px[i + 1]);
    const SegmentProjection nearest = ProjectOntoSegment(center_px, outline.center_px[i], outline.center_px[i + 1]);
    gap = std::min(gap, std::sqrt(nearest.squared_distance) - r - radius_px);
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

// Motion-blur sample times, `samples` per frame centred on its time.
std::vector<double> ExposureTimes(const std::vector<double>& times, const RenderParameters& render) {
  const int samples = render.motion_blur_samples;
  std::vector<double> sample_times;
  for (double t : times) {
    for (int j = 0; j < samples; ++j) {
      const double offset = samples == 1 ? 0.0 : (static_cast<double>(j) / (samples - 1) - 0.5);
      sample_times.push_back(t + offset * render.motion_blur_exposure / render.fps);
    }
  }
  return sample_times;
}

// The marks a person would have placed: the true sucker positions, noisy,
// some dropped. Every draw is made whether or not the mark is dropped, so the
// noise of one mark does not depend on the fate of another.
struct DrawnMarks {
  io::MarkGrid marked;                                 // what markers.csv holds.
  std::vector<std::vector<Eigen::Vector2d>> truth_px;  // where the suckers are.
};
DrawnMarks DrawMarks(const std::vector<ArmPose>& poses, const std::vector<double>& marker_s, const Camera& camera,
                     const RenderParameters& render, std::mt19937_64& rng, SynthSummary& summary) {
  DrawnMarks marks;
  marks.marked.assign(poses.size(), std::vector<std::optional<Eigen::Vector2d>>(marker_s.size()));
  marks.truth_px.resize(poses.size());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    for (std::size_t m = 0; m < marker_s.size(); ++m) {
      const Eigen::Vector2d truth_px = camera.PixelFromLab(PointAt(poses[k], marker_s[m]));
      marks.truth_px[k].push_back(truth_px);
      const bool dropped = unit(rng) < render.marks.drop_probability;
      const double dx = gaussian(rng), dy = gaussian(rng);
      const Eigen::Vector2d marked = truth_px + render.marks.noise_px * Eigen::Vector2d(dx, dy);
      const bool inside = marked.x() >= -0.5 && marked.y() >= -0.5 && marked.x() < render.width_px - 0.5 &&
                          marked.y() < render.height_px - 0.5;
      if (!dropped && inside) marks.marked[k][m] = marked;
      (!dropped && inside ? summary.marks_written : summary.marks_dropped) += 1;
    }
  }
  return marks;
}

// truth.json's frame k: the rendered arm, its true marks and bend point.
nlohmann::json TruthFrame(int k, double t_s, const ArmPose& pose, const Camera& camera,
                          const std::vector<Eigen::Vector2d>& marks_px,
                          const std::optional<DistractorPath>& distractor) {
  std::vector<Eigen::Vector2d> centerline_px;
  for (std::size_t i = 0; i < pose.s_m.size(); ++i)
    centerline_px.push_back(camera.PixelFromLab({pose.x_m[i], pose.y_m[i]}));
  nlohmann::json frame = {{"index", k},
                          {"t", pose.t_s},
                          {"x", pose.x_m},
                          {"y", pose.y_m},
                          {"kappa", pose.kappa_per_m},
                          {"centerline_px", PixelList(centerline_px)},
                          {"markers_px", PixelList(marks_px)}};
  if (distractor) {
    const Eigen::Vector2d p = distractor->At(t_s);
    frame["distractor_px"] = {p.x(), p.y()};
  }
  const BendPoint point = FindBendPoint(pose);
  const Eigen::Vector2d point_px = camera.PixelFromLab(point.position_m);
  frame["bend"] = {{"s", point.s_m},
                   {"x", point.position_m.x()},
                   {"y", point.position_m.y()},
                   {"kappa", point.kappa_per_m},
                   {"px", {point_px.x(), point_px.y()}}};
  return frame;
}

// truth.json: the rendered arm per video frame, and the true bend-speed
// profile, measured by core/analysis/bend exactly as the pipeline measures
// the reconstruction (so at the video's frame rate).
nlohmann::json TruthJson(const ArmTrajectory& trajectory, const std::vector<double>& times,
                         const std::vector<ArmPose>& poses, const RodParameters& rod, const RenderParameters& render,
                         const Camera& camera, const std::vector<double>& marker_s, const DrawnMarks& marks,
                         const std::optional<DistractorPath>& distractor, const std::vector<Obstacle>& obstacles) {
  nlohmann::json frames = nlohmann::json::array();
  for (std::size_t k = 0; k < poses.size(); ++k) {
    frames.push_back(TruthFrame(static_cast<int>(k), times[k], poses[k], camera, marks.truth_px[k], distractor));
  }
  // Without a bend (or with too few frames for the low-pass) the track is
  // empty and bend_note says why.
  const BendTrack bend = TrackFilmedBend(trajectory, times);
  std::vector<double> radius_m;
  for (double s : trajectory.s_m) radius_m.push_back(rod.RadiusAt(s));
  nlohmann::json truth = {
      {"fps", render.fps},
      {"width", render.width_px},
      {"height", render.height_px},
      {"meters_per_pixel", camera.meters_per_pixel()},
      {"base_px", {camera.base_px().x(), camera.base_px().y()}},
      {"base_direction_px", {render.base_direction_px.x(), render.base_direction_px.y()}},
      {"arm_length", rod.length_m},
      {"s", trajectory.s_m},
      {"radius", radius_m},
      {"marker_arclengths", marker_s},
      {"distractor_radius_px", distractor ? nlohmann::json(render.distractor_radius_px) : nlohmann::json(nullptr)},
      {"frames", std::move(frames)},
      {"bend", io::BendToJson(bend)},
      {"bend_note", bend.reason},
      {"render", RenderToJson(render)}};
  if (!obstacles.empty()) {
    // Where the scene's obstacle discs are in the image.
    nlohmann::json discs = nlohmann::json::array();
    for (const Obstacle& obstacle : obstacles) {
      const Eigen::Vector2d center_px = camera.PixelFromLab(obstacle.center_m);
      discs.push_back({{"center_px", {center_px.x(), center_px.y()}},
                       {"radius_px", obstacle.radius_m / camera.meters_per_pixel()}});
    }
    truth["obstacles_px"] = std::move(discs);
  }
  return truth;
}

// session.json as a person writes it, naming the files written beside it.
Session SessionFile(const std::string& video, const RodParameters& rod, const RenderParameters& render,
                    const Camera& camera, const std::vector<double>& marker_s, const SynthOptions& options) {
  Session session;
  session.video = video;
  session.fps = render.fps;
  session.meters_per_pixel = camera.meters_per_pixel();
  session.base_px = camera.base_px();
  session.base_direction_px = render.base_direction_px;
  session.arm_length_m = rod.length_m;
  session.markers = "markers.csv";
  session.marker_arclengths_m = marker_s;
  if (render.write_background) session.background = "background.png";
  session.simulation = options.simulation;
  return session;
}

// The arm at every motion-blur sample time (`samples` per video frame).
struct Exposures {
  std::vector<double> times_s;
  std::vector<ArmPose> poses;
  std::vector<ArmOutline> outlines;  // the poses in pixels.
};
Exposures SampleExposures(const ArmTrajectory& trajectory, const std::vector<double>& times, const RodParameters& rod,
                          const RenderParameters& render, const Camera& camera) {
  Exposures exposures;
  exposures.times_s = ExposureTimes(times, render);
  for (double t : exposures.times_s) {
    exposures.poses.push_back(InterpolatePose(trajectory, t));
    exposures.outlines.push_back(ProjectArm(exposures.poses.back(), rod, camera, render));
  }
  return exposures;
}

// Renders and writes every video frame, drawing one noise seed per frame from `rng`.
struct FilmedVideo {
  std::string video;  // the path session.json names.
  std::string codec;
};
FilmedVideo FilmFrames(const FrameRenderer& renderer, const Exposures& exposures, const std::vector<double>& times,
                       const std::optional<DistractorPath>& distractor, const RenderParameters& render,
                       const fs::path& folder, const SynthOptions& options, std::mt19937_64& rng) {
  const int frame_count = static_cast<int>(times.size());
  const int samples = render.motion_blur_samples;
  FrameSink sink(folder, render);
  cv::Mat image;
  for (int k = 0; k < frame_count; ++k) {
    const std::vector<ArmPose> exposure(exposures.poses.begin() + k * samples,
                                        exposures.poses.begin() + (k + 1) * samples);
    std::vector<Eigen::Vector2d> distractor_px;
    for (int j = 0; distractor && j < samples; ++j) {
      distractor_px.push_back(distractor->At(exposures.times_s[k * samples + j]));
    }
    const std::uint64_t noise_seed = rng();
    renderer.Render(exposure, distractor_px, renderer.GainAt(times[k]), noise_seed, image);
    sink.Write(image);
    if (options.progress) options.progress(k + 1, frame_count);
  }
  const std::string video = sink.Commit();
  return {video, sink.codec()};
}

// markers.csv and, when asked for, background.png; their paths go in `files`.
void WriteMarksAndBackground(const DrawnMarks& marks, const FrameRenderer& renderer, const RenderParameters& render,
                             const fs::path& folder, SynthSession& files) {
  files.markers = (folder / "markers.csv").string();
  io::WriteFileAtomic(files.markers,
                      io::MarkersCsv(marks.marked, render.marks.layout == "deeplabcut" ? io::MarkerLayout::kDeepLabCut
                                                                                       : io::MarkerLayout::kSimple));
  if (!render.write_background) return;
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", renderer.background(), png)) throw std::runtime_error("cannot encode background.png");
  files.background = (folder / "background.png").string();
  io::WriteFileAtomic(files.background, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace

SynthSummary RenderSession(const ArmTrajectory& trajectory, const RodParameters& rod, const RenderParameters& requested,
                           const std::string& session_folder, const SynthOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CheckInputs(trajectory, rod, requested);
  const RenderParameters render = FrameMotion(requested, trajectory, rod, options.obstacles);
  const fs::path folder(session_folder);
  fs::create_directories(folder);
  // A folder being re-rendered must not look complete until it is again.
  fs::remove(folder / "session.json");

  // One generator for everything, drawn in a fixed order: background, skin,
  // flicker phase, distractor path, marks, then one noise seed per frame.
  std::mt19937_64 rng(render.seed);
  const std::vector<double> marker_s = render.marks.ArcLengths(rod.length_m);
  const FrameRenderer renderer(rod, render, marker_s, rng, options.obstacles);
  const Camera& camera = renderer.camera();

  const std::vector<double> times = VideoFrameTimes(trajectory, render.fps);
  const Exposures exposures = SampleExposures(trajectory, times, rod, render, camera);
  std::vector<ArmPose> poses;
  for (double t : times) poses.push_back(InterpolatePose(trajectory, t));
  std::optional<DistractorPath> distractor;
  if (render.distractor) distractor = PlanDistractor(exposures.times_s, exposures.outlines, render, rng);
  SynthSummary summary;
  const DrawnMarks marks = DrawMarks(poses, marker_s, camera, render, rng, summary);
  const FilmedVideo filmed = FilmFrames(renderer, exposures, times, distractor, render, folder, options, rng);

  summary.files.folder = folder.string();
  summary.files.video = (folder / (render.format == "png" ? kFramesFolder : kVideoFile)).string();
  WriteMarksAndBackground(marks, renderer, render, folder, summary.files);
  summary.files.truth = (folder / "truth.json").string();
  io::WriteJsonOutput(
      summary.files.truth, "truth",
      TruthJson(trajectory, times, poses, rod, render, camera, marker_s, marks, distractor, options.obstacles),
      options.inputs);
  // session.json last: its presence means the folder is complete.
  io::WriteSessionFile(folder, SessionFile(filmed.video, rod, render, camera, marker_s, options));
  summary.files.session_json = (folder / "session.json").string();

  summary.frames = static_cast<int>(times.size());
  summary.codec = filmed.codec;
  summary.distractor = distractor.has_value();
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace octoarm::synth
