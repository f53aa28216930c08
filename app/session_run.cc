#include "app/session_run.h"

#include "core/io/scenario_io.h"
#include "core/io/session_io.h"
#include "core/io/tracking_io.h"
#include "core/logging.h"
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
  }
  if (s.background) inputs.records.push_back(io::DescribeInput(*s.background));
  return inputs;
}

CenterlineTrack TrackSession(const SessionInputs& inputs, const fs::path& out, bool overlay, bool quiet) {
  tracking::TrackingOptions options;
  options.progress = !quiet;
  const fs::path overlay_path = out / "overlay.mp4";
  if (overlay) fs::create_directories(out);
  const tracking::TrackingResult result = tracking::TrackArm(
      inputs.session, inputs.marks ? &*inputs.marks : nullptr, options, overlay ? overlay_path.string() : "");
  nlohmann::json body = io::TrackToJson(result.track);
  const tracking::TrackingSummary& summary = result.summary;
  nlohmann::json reasons = nlohmann::json::object();
  for (const auto& [reason, count] : summary.reasons) reasons[reason] = count;
  body["summary"] = {{"frames", summary.frames},
                     {"ok_frames", summary.ok_frames},
                     {"reasons", reasons},
                     {"decode_errors", summary.decode_errors},
                     {"video_kind", summary.video_kind},
                     {"background", summary.background},
                     {"mean_threshold", summary.mean_threshold},
                     {"base_direction_px", {summary.base_direction_px.x(), summary.base_direction_px.y()}},
                     {"base_direction_fitted", summary.base_direction_fitted},
                     {"wall_seconds", summary.wall_seconds},
                     {"frames_per_second", summary.frames_per_second}};
  io::WriteJsonOutput(out / "tracking.json", "tracking", std::move(body), inputs.records);
  if (summary.ok_frames == 0) log::Warning("no frame of {} could be tracked", inputs.session.folder);
  return result.track;
}

RodParameters SessionRod(const Session& session) {
  RodParameters rod;
  if (session.simulation && fs::is_regular_file(*session.simulation)) {
    rod = io::LoadScenario(*session.simulation).rod;
  }
  rod.length_m = session.arm_length_m;
  return rod;
}

}  // namespace octoarm::app
