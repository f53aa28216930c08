#include "app/video_band.h"

#include <cstdlib>

#include "app/progress.h"
#include "app/session_run.h"
#include "core/error.h"
#include "core/io/json_reader.h"
#include "core/io/trajectory_io.h"
#include "core/log/logging.h"
#include "reconstruction/reconstruction.h"

namespace octoarm::app {

void AddBandOption(CLI::App& app, double& level) {
  app.add_option("--band", level,
                 "level of the error band around the video's bend-speed profile (a bootstrap of the "
                 "reconstruction from its fit, its residuals and its frame-to-frame jitter, fitted as "
                 "posterior draws); 0: none")
      ->default_val(kDefaultBandLevel)
      ->check([](const std::string& text) -> std::string {
        const double value = std::strtod(text.c_str(), nullptr);
        return value >= 0 && value < 1 ? "" : "must be in [0, 1), got " + text;
      });
}

compare::SpeedBand VideoBand(const Session& session, const CenterlineTrack& track,
                             const std::filesystem::path& reconstruction_file, const compare::SpeedProfile& video,
                             double level, const compare::ComparisonOptions& options, bool quiet) {
  const std::string file = reconstruction_file.string();
  // The summary and options only: the frames are parsed past, never held
  // (io::LoadTrajectory reads them below).
  const nlohmann::json doc = io::ReadJsonFileStreaming(file, file, "frames", [](const nlohmann::json&, std::size_t) {});
  const io::JsonSource source{file, {}};
  io::JsonObject top(io::JsonValue(doc, source, ""));
  io::JsonObject summary(top.Required("summary"));
  io::JsonObject stage_options(top.Required("stage_options"));
  reconstruction::ReconstructionOptions fixed;
  fixed.elements = stage_options.Required("elements").Integer();
  fixed.chi_c_n_per_m = summary.Required("chi_c").Number();
  fixed.chi_r_n_per_m = summary.Required("chi_r").Number();
  fixed.chi_u_n_m4 = summary.Required("chi_u").Number();
  fixed.temporal_smoothing_s = summary.Required("temporal_smoothing").Number();
  // The noise levels the reconstruction measured (null or absent: unknown).
  auto number = [](io::JsonObject& object, const std::string& key) -> std::optional<double> {
    const std::optional<io::JsonValue> value = object.Optional(key);
    return value && !value->IsNull() ? std::optional<double>(value->Number()) : std::nullopt;
  };
  reconstruction::ReconstructionSummary measured;
  measured.centerline_noise_m = number(summary, "centerline_noise");
  measured.mark_noise_m = number(summary, "mark_noise");
  if (const std::optional<io::JsonValue> dof = summary.Optional("chi_c_dof"); dof && !dof->IsNull()) {
    io::JsonObject fits(*dof);
    measured.chi_c_points = number(fits, "points");
    measured.chi_c_hat_trace = number(fits, "degrees_of_freedom");
    measured.fit_noise_m = number(fits, "noise");
  }
  // A marker never seen has no arc length and no mark to move: any value in range serves.
  std::vector<double> arclengths;
  if (const std::optional<io::JsonValue> given = summary.Optional("marker_arclengths")) {
    for (const io::JsonValue& s : given->Array()) arclengths.push_back(s.IsNull() ? 0.0 : s.Number());
  }
  ProgressLine progress(!quiet);
  const std::vector<BendTrack> replicates = reconstruction::BootstrapBendTracks(
      track, io::LoadTrajectory(file), SessionRod(session), arclengths, fixed,
      reconstruction::BootstrapNoiseOf(measured), kBandReplicates,
      /*seed=*/1, [&](int done, int total) {
        progress.Update("band: replicate " + std::to_string(done) + " / " + std::to_string(total));
      });
  progress.Finish();
  compare::SpeedBand band = compare::BandOf(video, replicates, level, options);
  log::Debug("band at {}: {} replicates, {} of {} profile times", level, kBandReplicates, band.t_s.size(),
             video.t_s.size());
  return band;
}

}  // namespace octoarm::app
