#include "app/session_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include "app/progress.h"
#include "app/report_inputs.h"
#include "app/scenario_file.h"
#include "app/session_index.h"
#include "app/session_simulation.h"
#include "app/simulation_run.h"
#include "app/stage_cache.h"
#include "app/stage_files.h"
#include "compare/report.h"
#include "core/error.h"
#include "core/frame_spool.h"
#include "core/io/interrupt.h"
#include "core/io/scenario_io.h"
#include "core/io/session_io.h"
#include "core/io/stage_io.h"
#include "core/io/tracking_io.h"
#include "core/io/trajectory_io.h"
#include "core/log/logging.h"
#include "reconstruction/reconstruction.h"
#include "tracking/tracking.h"

namespace fs = std::filesystem;

namespace octoarm::app {

SessionInputs LoadSessionInputs(const std::string& folder) {
  SessionInputs inputs;
  inputs.session = io::LoadSession(folder);
  const Session& s = inputs.session;
  inputs.records.push_back(io::DescribeInput(fs::path(folder) / "session.json"));
  // An image pattern names many files: its folder is hashed instead.
  const fs::path video = s.video.find('%') != std::string::npos ? fs::path(s.video).parent_path() : fs::path(s.video);
  inputs.records.push_back(io::DescribeInput(video));
  if (s.markers) {
    inputs.marks = io::LoadMarkers(*s.markers);
    inputs.records.push_back(io::DescribeInput(*s.markers));
    if (const std::string warning = io::MarkersWithoutArclength(s, *inputs.marks); !warning.empty()) {
      log::Warning("{}", warning);
    }
  }
  if (s.background) inputs.records.push_back(io::DescribeInput(*s.background));
  return inputs;
}

namespace {

StageKey TrackingKey(const SessionInputs& inputs) { return {inputs.records, nlohmann::json::object()}; }

// The reconstruction's inputs: the session's, the tracking, and the scenario
// whose rod it fits (SessionRod).
StageKey ReconstructionKey(const SessionInputs& inputs, const fs::path& tracking_file,
                           const reconstruction::ReconstructionOptions& options) {
  StageKey key{inputs.records, ReconstructionOptionsJson(options)};
  key.inputs.push_back(io::DescribeInput(tracking_file));
  const std::optional<std::string>& scenario = inputs.session.simulation;
  if (scenario && fs::is_regular_file(*scenario)) key.inputs.push_back(io::DescribeInput(*scenario));
  return key;
}

}  // namespace

void TrackSession(const SessionInputs& inputs, const fs::path& out, bool overlay, bool quiet) {
  tracking::TrackingOptions options;
  ProgressLine progress(!quiet);
  const auto start = std::chrono::steady_clock::now();
  options.progress = [&](int done, int total) {
    // Cleared at the last frame, before the stage logs its summary.
    if (done == total) {
      progress.Finish();
      return;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = done / std::max(1e-9, seconds);
    progress.Update(total > 0 ? fmt::format("tracking frame {} / {}, {:.0f} frames/s", done, total, rate)
                              : fmt::format("tracking frame {}, {:.0f} frames/s", done, rate));
  };
  // The overlay is written under a temporary name and renamed when whole,
  // like every output: an interrupted or failed run leaves no half video.
  if (overlay) fs::create_directories(out);
  const io::PendingFile overlay_file(out, "overlay.mp4");
  tracking::TrackedVideo result;
  try {
    result = tracking::TrackArmFrames(inputs.session, inputs.marks ? &*inputs.marks : nullptr, options,
                                      overlay ? overlay_file.path() : "");
  } catch (...) {
    std::error_code ignored;
    fs::remove(overlay_file.path(), ignored);
    throw;
  }
  if (overlay && fs::exists(overlay_file.path())) fs::rename(overlay_file.path(), out / "overlay.mp4");
  progress.Finish();
  const tracking::TrackingSummary& summary = result.summary;
  const StageKey key = TrackingKey(inputs);
  WriteStageOutput(out / "tracking.json", "tracking", WithStageOptions(TrackingBody(result), key), key.inputs);
  if (summary.ok_frames == 0) log::Warning("no frame of {} could be tracked", inputs.session.folder);
}

RodParameters SessionRod(const Session& session) {
  RodParameters rod;
  if (session.simulation && fs::is_regular_file(*session.simulation)) {
    rod = LoadScenarioFile(*session.simulation).scenario.rod;
  }
  rod.length_m = session.arm_length_m;
  return rod;
}

fs::path EnsureTracking(const SessionInputs& inputs, const fs::path& out, bool quiet, Reuse reuse) {
  const fs::path file = out / "tracking.json";
  if (IsCurrent(file, TrackingKey(inputs), reuse) && (reuse != Reuse::kIfCurrent || fs::exists(out / "overlay.mp4"))) {
    log::Info("{} is up to date", file.string());
  } else {
    TrackSession(inputs, out, /*overlay=*/true, quiet);
  }
  return file;
}

namespace {

// The reconstruction from `tracking_file` into out/reconstruction.json,
// recorded under `key` (ReconstructionKey of that tracking file).
void ReconstructFromTracking(const SessionInputs& inputs, const fs::path& out, const fs::path& tracking_file,
                             const reconstruction::ReconstructionOptions& options, const StageKey& key) {
  // The tracked frames are read once and kept in a temporary file: the
  // reconstruction passes over them a few times, and an hour's recording
  // does not fit in memory as a track.
  TrackedFrameSpool track;
  io::ReadTrackFrames(tracking_file.string(), [&track](TrackedFrame&& frame) { track.Add(frame); });
  const Session& session = inputs.session;
  // The base tangent is measured in every frame: a real arm's base turns.
  const reconstruction::ReconstructionResult result = reconstruction::Reconstruct(
      track.Frames(), SessionRod(session), session.marker_arclengths_m, /*base_angle_rad=*/std::nullopt, options);
  const reconstruction::ReconstructionSummary& summary = result.summary;
  if (result.arm.frames.empty()) {
    throw std::runtime_error(inputs.session.folder + ": nothing could be reconstructed (" + summary.message + ")");
  }
  WriteStageOutput(out / "reconstruction.json", "reconstruction", WithStageOptions(ReconstructionBody(result), key),
                   key.inputs);
}

}  // namespace

void ReconstructSession(const SessionInputs& inputs, const fs::path& out,
                        const reconstruction::ReconstructionOptions& options, bool quiet, Reuse tracking_reuse) {
  const fs::path tracking_file = EnsureTracking(inputs, out, quiet, tracking_reuse);
  ReconstructFromTracking(inputs, out, tracking_file, options, ReconstructionKey(inputs, tracking_file, options));
}

fs::path EnsureReconstruction(const SessionInputs& inputs, const fs::path& out, bool quiet, Reuse reuse) {
  const fs::path file = out / "reconstruction.json";
  const fs::path tracking_file = EnsureTracking(inputs, out, quiet, reuse);
  const StageKey key = ReconstructionKey(inputs, tracking_file, {});
  if (IsCurrent(file, key, reuse)) {
    log::Info("{} is up to date", file.string());
  } else {
    ReconstructFromTracking(inputs, out, tracking_file, {}, key);
  }
  return file;
}

namespace {

// The simulation.json to compare with, simulating the session's scenario
// when needed, with its output at the video's frame interval.
fs::path SimulationFile(const SessionInputs& inputs, const fs::path& out, const SimulationSource& source, bool quiet,
                        Reuse reuse, double frame_interval_s) {
  if (source.sim_dir) {
    const fs::path file = fs::path(*source.sim_dir) / "simulation.json";
    if (!fs::exists(file)) throw InputError("--sim " + *source.sim_dir, "no simulation.json in this folder");
    return file;
  }
  return EnsureSessionSimulation(inputs.session, out, source.overrides, quiet, reuse, frame_interval_s);
}

}  // namespace

SessionComparison CompareSession(const SessionInputs& inputs, const fs::path& out, const SimulationSource& source,
                                 bool quiet, const StageReuse& reuse, double band_level) {
  const fs::path reconstruction_file = EnsureReconstruction(inputs, out, quiet, reuse.upstream);
  const BendTrack experiment = io::LoadBend(reconstruction_file.string());
  if (const std::string reason = NotComparedReason(experiment); !reason.empty()) return {std::nullopt, reason};
  // The track's frame rate (the session's fps, else the video's) sets the
  // interval exactly, as `simulate --session` sets it from the session's;
  // the band bootstraps the track itself.
  const fs::path tracking_file = out / "tracking.json";
  std::optional<CenterlineTrack> track;
  if (band_level > 0) track = io::LoadTrack(tracking_file.string());
  const double fps = track ? track->fps : io::ReadTrackFrames(tracking_file.string(), [](TrackedFrame&&) {});
  const fs::path simulation_file = SimulationFile(inputs, out, source, quiet, reuse.upstream, 1 / fps);
  // The simulation is measured over the frames of the video's main bend
  // segment: the same frames, the same filter edges.
  std::vector<double> main_times;
  for (std::size_t k = 0; k < experiment.t_s.size(); ++k) {
    if (experiment.segment[k] == experiment.main_segment) main_times.push_back(experiment.t_s[k]);
  }
  const BendTrack simulated = compare::MeasureSimulation(io::LoadTrajectory(simulation_file.string()), main_times,
                                                         source.simulation_start_s, simulation_file.string());
  const compare::ComparisonOptions options;
  const compare::Comparison comparison = compare::CompareProfiles(experiment, simulated, options);
  if (!comparison.result) {
    throw InputError(inputs.session.folder, "nothing to compare: " + comparison.reason +
                                                " (video: " + reconstruction_file.string() +
                                                ", simulation: " + simulation_file.string() + ")");
  }
  compare::ComparisonResult result = *comparison.result;
  const StageKey key{{io::DescribeInput(reconstruction_file), io::DescribeInput(simulation_file)},
                     {{"comparison", ComparisonOptionsJson(options)},
                      {"simulation_start", source.simulation_start_s},
                      {"simulation_measured", "at the video's frame times"},
                      {"band", band_level},
                      {"band_replicates", kBandReplicates},
                      {"fit", source.fit != nullptr}}};
  if (IsCurrent(out / "comparison.json", key, reuse.own) && fs::exists(out / "report.html")) {
    log::Info("{} is up to date", (out / "comparison.json").string());
    return {result, ""};
  }
  if (band_level > 0) {
    result.band = VideoBand(inputs.session, *track, reconstruction_file, result.experiment, band_level, options, quiet);
    result.metrics.inside_band_fraction =
        compare::InsideBandFraction(*result.band, result.experiment, result.simulation, source.simulation_start_s);
  }
  io::WriteJsonOutput(out / "comparison.json", "comparison", WithStageOptions(ComparisonBody(result), key).fields,
                      key.inputs);

  WriteSessionReport(inputs, out, reconstruction_file, simulation_file, experiment, simulated, result, source);
  std::string name = fs::path(inputs.session.folder).filename().string();
  if (name.empty()) name = inputs.session.folder;
  log::Info("compare {}: correlation {:.3f}, NRMSE {:.3f}, peak speed video {:.3f} m/s, simulation {:.3f} m/s", name,
            result.metrics.correlation, result.metrics.nrmse, result.experiment.peak_speed_m_per_s,
            result.simulation.peak_speed_m_per_s);
  return {result, ""};
}

}  // namespace octoarm::app
