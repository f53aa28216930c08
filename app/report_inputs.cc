#include "app/report_inputs.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/core/version.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "compare/report.h"
#include "compare/vega.h"
#include "core/camera.h"
#include "core/io/json_reader.h"
#include "core/io/output_writer.h"
#include "core/io/scenario_io.h"
#include "core/io/stage_io.h"
#include "core/io/tracking_io.h"
#include "core/io/trajectory_io.h"
#include "core/log/logging.h"
#include "tracking/video_source.h"

namespace fs = std::filesystem;

namespace octoarm::app {
namespace {

// At most this many frames on the slider, and this wide: a page stays a few MB.
constexpr int kMaxFrames = 60;
constexpr int kFrameWidthPx = 320;

std::string Base64(const std::vector<unsigned char>& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned value =
        bytes[i] << 16 | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) | (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += kAlphabet[value >> 18 & 63];
    out += kAlphabet[value >> 12 & 63];
    out += i + 1 < bytes.size() ? kAlphabet[value >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[value & 63] : '=';
  }
  return out;
}

// The position in `times` (ascending) nearest to `t_s`; the first of a tie.
std::size_t Nearest(const std::vector<double>& times, double t_s) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (std::abs(times[i] - t_s) < std::abs(times[best] - t_s)) best = i;
  }
  return best;
}

void Polyline(cv::Mat& image, const std::vector<cv::Point2d>& points, const cv::Scalar& color, int thickness) {
  std::vector<cv::Point> pixels;
  for (const cv::Point2d& p : points) pixels.emplace_back(cvRound(p.x * 4), cvRound(p.y * 4));  // 2 bits sub-pixel
  if (pixels.size() >= 2) cv::polylines(image, pixels, false, color, thickness, cv::LINE_AA, 2);
}

// What the report draws of the video side, read from tracking.json and
// reconstruction.json in two passes each (times first, then the frames
// needed), so that a long recording's frames are never held whole: the
// reconstruction's kymograph frames, and up to kMaxFrames video frames
// evenly over the span both the video and the simulation cover (the video's
// alone when they do not overlap) with the reconstructed frame nearest each.
struct VideoSide {
  ArmTrajectory kymograph;  // every compare::KymographStride-th reconstructed frame.
  double kappa_max = 0;     // the largest |kappa| of all reconstructed frames.
  std::vector<TrackedFrame> tracked;
  std::vector<ArmFrame> reconstructed;  // nearest each tracked frame in time.
  std::string no_frames;                // why there are no video frames, when tracking.json cannot be read.
};

VideoSide ReadVideoSide(const fs::path& tracking_file, const fs::path& reconstruction_file,
                        const ArmTrajectory& simulation, double simulation_start_s) {
  VideoSide side;
  std::vector<double> arm_times;
  io::ReadTrajectoryFrames(reconstruction_file.string(),
                           [&](ArmFrame&& frame, std::size_t) { arm_times.push_back(frame.t_s); });
  std::vector<double> track_times;
  if (!fs::exists(tracking_file)) side.no_frames = "no " + tracking_file.string();
  try {
    if (!arm_times.empty() && side.no_frames.empty()) {
      io::ReadTrackFrames(tracking_file.string(), [&](TrackedFrame&& frame) { track_times.push_back(frame.t_s); });
    }
  } catch (const std::exception& e) {
    // The frames illustrate; a track that cannot be read costs them, not the report.
    side.no_frames = e.what();
    track_times.clear();
  }
  // The tracked frames at evenly spaced times, each once, and the reconstructed frame nearest each.
  std::vector<std::size_t> tracked, reconstructed;
  if (!track_times.empty()) {
    double t0 = arm_times.front(), t1 = arm_times.back();
    if (!simulation.frames.empty()) {
      const double s0 = std::max(t0, simulation.frames.front().t_s + simulation_start_s);
      const double s1 = std::min(t1, simulation.frames.back().t_s + simulation_start_s);
      if (s1 > s0) t0 = s0, t1 = s1;
    }
    for (int k = 0; k < kMaxFrames; ++k) {
      const std::size_t i = Nearest(track_times, t0 + (t1 - t0) * k / (kMaxFrames - 1));
      if (tracked.empty() || tracked.back() != i) tracked.push_back(i);
    }
    for (std::size_t i : tracked) reconstructed.push_back(Nearest(arm_times, track_times[i]));
  }
  const std::size_t stride = compare::KymographStride(arm_times.size());
  std::map<std::size_t, ArmFrame> nearest;
  side.kymograph.s_m = io::ReadTrajectoryFrames(reconstruction_file.string(), [&](ArmFrame&& frame, std::size_t k) {
    for (double kappa : frame.kappa_per_m) {
      if (std::isfinite(kappa)) side.kappa_max = std::max(side.kappa_max, std::abs(kappa));
    }
    if (std::find(reconstructed.begin(), reconstructed.end(), k) != reconstructed.end()) nearest[k] = frame;
    if (k % stride == 0) side.kymograph.frames.push_back(std::move(frame));
  });
  for (std::size_t k : reconstructed) side.reconstructed.push_back(nearest.at(k));
  if (!tracked.empty()) {
    std::map<std::size_t, TrackedFrame> chosen;
    std::size_t position = 0;
    io::ReadTrackFrames(tracking_file.string(), [&](TrackedFrame&& frame) {
      if (std::find(tracked.begin(), tracked.end(), position) != tracked.end()) chosen[position] = std::move(frame);
      ++position;
    });
    for (std::size_t i : tracked) side.tracked.push_back(chosen.at(i));
  }
  return side;
}

// The video frames of `side`, with the tracked centerline, the
// reconstructed arm (its outline, of the radii of `rod`) and the marks
// drawn on.
std::vector<compare::ReportFrame> VideoFrames(const SessionInputs& inputs, const VideoSide& side,
                                              const RodParameters& rod) {
  const std::vector<double>& s_m = side.kymograph.s_m;
  std::vector<compare::ReportFrame> frames;
  if (side.tracked.empty()) return frames;
  std::vector<int> indices;
  for (const TrackedFrame& t : side.tracked) indices.push_back(t.index);
  const std::unique_ptr<tracking::VideoSource> video =
      tracking::VideoSource::Open(inputs.session.video, inputs.session.frames);
  const std::vector<tracking::VideoFrame> images = video->ReadSample(indices);
  const Session& session = inputs.session;
  const Camera camera(session.meters_per_pixel, session.base_px,
                      session.base_direction_px.value_or(Eigen::Vector2d(1, 0)));
  for (const tracking::VideoFrame& image : images) {
    const auto it = std::find(indices.begin(), indices.end(), image.index);
    if (it == indices.end() || image.image.empty()) continue;
    const TrackedFrame& t = side.tracked[static_cast<std::size_t>(it - indices.begin())];
    const ArmFrame& reconstructed = side.reconstructed[static_cast<std::size_t>(it - indices.begin())];
    cv::Mat bgr = tracking::ToWorkingImage(image.image);
    if (bgr.channels() == 1) cv::cvtColor(bgr, bgr, cv::COLOR_GRAY2BGR);
    const double zoom = static_cast<double>(kFrameWidthPx) / bgr.cols;
    cv::resize(bgr, bgr, cv::Size(kFrameWidthPx, std::max(1, cvRound(bgr.rows * zoom))), 0, 0, cv::INTER_AREA);
    std::vector<cv::Point2d> centerline, left, right;
    for (const Eigen::Vector2d& p : t.centerline_px) centerline.emplace_back(p.x() * zoom, p.y() * zoom);
    // The reconstruction as the arm's outline r +- radius n: its centerline
    // lies on the tracked one, the outline shows both.
    for (std::size_t i = 0; i < reconstructed.x_m.size() && i < reconstructed.theta_rad.size(); ++i) {
      const Eigen::Vector2d r(reconstructed.x_m[i], reconstructed.y_m[i]);
      const Eigen::Vector2d n(-std::sin(reconstructed.theta_rad[i]), std::cos(reconstructed.theta_rad[i]));
      const double radius = rod.RadiusAt(s_m[i]);
      for (auto [side, sign] : {std::pair{&left, 1.0}, std::pair{&right, -1.0}}) {
        const Eigen::Vector2d p = camera.PixelFromLab(r + sign * radius * n);
        side->emplace_back(p.x() * zoom, p.y() * zoom);
      }
    }
    Polyline(bgr, left, cv::Scalar(0, 140, 255), 2);
    Polyline(bgr, right, cv::Scalar(0, 140, 255), 2);
    Polyline(bgr, centerline, cv::Scalar(60, 200, 60), 2);
    for (const FrameMark& mark : t.marks) {
      cv::circle(bgr, cv::Point(cvRound(mark.position_px.x() * zoom), cvRound(mark.position_px.y() * zoom)), 3,
                 cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
    }
    std::vector<unsigned char> jpeg;
    cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 80});
    frames.push_back({t.t_s, Base64(jpeg)});
  }
  return frames;
}

std::string Vector(const Eigen::Vector2d& v) { return fmt::format("({:.4g}, {:.4g})", v.x(), v.y()); }

}  // namespace

void WriteSessionReport(const SessionInputs& inputs, const fs::path& out, const fs::path& reconstruction_file,
                        const fs::path& simulation_file, const BendTrack& experiment_bend,
                        const BendTrack& simulation_bend, const compare::ComparisonResult& result,
                        const SimulationSource& source) {
  const auto start = std::chrono::steady_clock::now();
  const ArmTrajectory simulation_arm = io::LoadTrajectory(simulation_file.string());
  const VideoSide video_side =
      ReadVideoSide(out / "tracking.json", reconstruction_file, simulation_arm, source.simulation_start_s);
  compare::ReportInputs report;
  report.title = fs::path(inputs.session.folder).filename().string();
  if (report.title.empty()) report.title = inputs.session.folder;
  report.comparison = &result;
  report.experiment_arm = &video_side.kymograph;
  report.experiment_kappa_max = video_side.kappa_max;
  report.simulation_arm = &simulation_arm;
  report.experiment_bend = &experiment_bend;
  report.simulation_bend = &simulation_bend;
  report.fit = source.fit;
  report.simulation_start_s = source.simulation_start_s;

  // The simulated scene, from the resolved scenario simulation.json holds.
  std::optional<Scenario> scenario;
  try {
    const nlohmann::json simulation_json = io::ReadJsonFile(simulation_file.string(), simulation_file.string());
    if (simulation_json.contains("scenario")) {
      scenario = io::ParseScenario(simulation_json["scenario"], {simulation_file.string() + " scenario", {}});
      report.rod = scenario->rod;
      report.obstacles = scenario->obstacles;
      report.target = scenario->target;
    }
  } catch (const std::exception& e) {
    // The scene illustrates: without it the simulated arm is drawn with Table I's radii and nothing around it.
    log::Warning("report.html of {} draws the simulated arm without its scenario: {}", report.title, e.what());
  }
  try {
    if (!video_side.no_frames.empty()) throw std::runtime_error(video_side.no_frames);
    report.frames = VideoFrames(inputs, video_side, SessionRod(inputs.session));
  } catch (const std::exception& e) {
    // The frames illustrate; a video that cannot be read again costs them, not the report.
    log::Warning("report.html of {} shows no video frames: {}", report.title, e.what());
  }

  for (const fs::path& file : {out / "tracking.json", reconstruction_file, simulation_file}) {
    if (!fs::exists(file)) continue;
    if (std::optional<StageSummary> stage = io::LoadStage(file.string())) report.stages.push_back(*stage);
  }
  report.provenance.push_back({"session", inputs.session.folder});
  std::vector<io::InputRecord> records = inputs.records;
  for (const fs::path& file : {out / "tracking.json", reconstruction_file, simulation_file}) {
    if (fs::exists(file)) records.push_back(io::DescribeInput(file));
  }
  for (const io::InputRecord& record : records) report.provenance.push_back({record.path, "SHA-256 " + record.sha256});
  const Session& session = inputs.session;
  report.provenance.push_back(
      {"camera",
       fmt::format("{:.4g} m/px, base at {} px, base direction {} px", session.meters_per_pixel,
                   Vector(session.base_px), Vector(session.base_direction_px.value_or(Eigen::Vector2d(1, 0))))});
  report.provenance.push_back({"arm length", fmt::format("{:.4g} m", session.arm_length_m)});
  if (scenario) {
    std::string control = "passive";
    if (scenario->control) control = fmt::format("mu_tilde {:.4g} 1/m", scenario->control->mu_tilde_per_m);
    std::string target = "none";
    if (scenario->target) {
      target = scenario->target->AtInfinity()
                   ? fmt::format("at infinity, slope {:.4g}", *scenario->target->at_infinity_slope)
                   : fmt::format("{} m, velocity {} m/s", Vector(scenario->target->position_m),
                                 Vector(scenario->target->velocity_m_per_s));
    }
    report.provenance.push_back(
        {"scenario (resolved)",
         fmt::format("{}: rod L {:.4g} m, radius {:.4g} to {:.4g} m, E {:.4g} Pa, damping {:.4g}; control {}; target "
                     "{}; {} obstacles; {:.4g} s every {:.4g} s",
                     scenario->name, scenario->rod.length_m, scenario->rod.base_radius_m, scenario->rod.tip_radius_m,
                     scenario->rod.youngs_modulus_pa, scenario->rod.damping, control, target,
                     scenario->obstacles.size(), scenario->time.duration_s, scenario->time.output_interval_s)});
  }
  if (source.simulation_start_s != 0)
    report.provenance.push_back({"simulation t = 0", fmt::format("video t = {:.4g} s", source.simulation_start_s)});
  report.provenance.push_back({"plots", compare::PlotLibraryVersions()});
  report.provenance.push_back({"OpenCV (video frames)", CV_VERSION});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.provenance.push_back({"report assembled in", fmt::format("{:.2f} s", seconds)});
  io::WriteFileAtomic(out / "report.html", compare::RenderReportHtml(report));
}

}  // namespace octoarm::app
