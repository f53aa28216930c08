// `octoarm reconstruct SESSION`: the smooth arm, its curvature, bend point
// and bend speed from the tracked centerlines and marks (reconstruction/),
// written as reconstruction.json. Tracks first when --out has no tracking.json.

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "app/session_run.h"
#include "core/io/output_writer.h"
#include "core/io/tracking_io.h"
#include "core/io/trajectory_io.h"
#include "core/logging.h"
#include "reconstruction/reconstruction.h"

namespace fs = std::filesystem;

namespace octoarm::app {
namespace {

// NaN marks "not defined" inside the stage; files say it with null.
nlohmann::json NumberOrNull(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }

nlohmann::json NumbersOrNull(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(NumberOrNull(v));
  return out;
}

const char* SourceName(reconstruction::WeightSource source) {
  return source == reconstruction::WeightSource::kUser ? "user" : "data";
}

}  // namespace

int RunReconstruct(int argc, char** argv) {
  CLI::App app("Reconstruct the smooth arm (curvature, bend point, bend speed) of a session; writes "
               "reconstruction.json into --out, tracking first when --out has no tracking.json.",
               "octoarm reconstruct");
  CommonOptions common;
  std::string folder;
  reconstruction::ReconstructionOptions options;
  double chi_r = 0, chi_c = 0, chi_u = 0, temporal = -1;
  app.add_option("session", folder, "session folder")->required();
  app.add_option("--chi-r", chi_r, "weight of the marks [N/m] (default: chosen from the data)");
  app.add_option("--chi-c", chi_c, "weight of the tracked centerline [N/m] (default: chosen from the data)");
  app.add_option("--chi-u", chi_u, "weight of the curvature smoothness [N m^4] (default: chosen from the data)");
  app.add_option("--temporal-smoothing", temporal, "temporal smoothing time scale [s] (default: the stage's)");
  app.add_option("--elements", options.elements, "rod elements of the reconstruction")->capture_default_str();
  SetUpCommand(app, common, "octoarm reconstruct data/sessions/clean --out runs/clean");
  return RunCommand(app, common, argc, argv, [&] {
    if (app.count("--chi-r")) options.chi_r_n_per_m = chi_r;
    if (app.count("--chi-c")) options.chi_c_n_per_m = chi_c;
    if (app.count("--chi-u")) options.chi_u_n_m4 = chi_u;
    if (app.count("--temporal-smoothing")) options.temporal_smoothing_s = temporal;
    std::string error;
    if (!options.Check(&error)) throw std::invalid_argument("reconstruction options: " + error);

    const SessionInputs inputs = LoadSessionInputs(folder);
    const fs::path out = common.out;
    const fs::path tracking_file = out / "tracking.json";
    CenterlineTrack track;
    if (fs::exists(tracking_file)) {
      track = io::LoadTrack(tracking_file.string());
      log::Info("using {}", tracking_file.string());
    } else {
      track = TrackSession(inputs, out, /*overlay=*/true, common.quiet);
    }
    const Session& session = inputs.session;
    // With a given base direction the lab x axis is that direction: base angle 0.
    const std::optional<double> base_angle =
        session.base_direction_px ? std::optional<double>(0.0) : std::nullopt;
    const reconstruction::ReconstructionResult result =
        reconstruction::Reconstruct(track, SessionRod(session), session.marker_arclengths_m, base_angle, options);
    const reconstruction::ReconstructionSummary& summary = result.summary;
    if (result.arm.frames.empty()) {
      throw std::runtime_error(folder + ": nothing could be reconstructed (" + summary.message + ")");
    }

    nlohmann::json body = io::TrajectoryToJson(result.arm);
    for (std::size_t k = 0; k < result.arm.frames.size(); ++k) {
      nlohmann::json& frame = body["frames"][k];
      frame["index"] = result.frame_index[k];
      frame["bridged"] = static_cast<bool>(result.bridged[k]);
      frame["fit_rms"] = NumberOrNull(result.fit_rms_m[k]);
    }
    body["bend"] = io::BendToJson(result.bend);
    if (!summary.bend_message.empty()) body["bend"]["message"] = summary.bend_message;
    body["summary"] = {{"chi_r", summary.chi_r_n_per_m},
                       {"chi_c", summary.chi_c_n_per_m},
                       {"chi_u", summary.chi_u_n_m4},
                       {"chi_r_source", SourceName(summary.chi_r_source)},
                       {"chi_c_source", SourceName(summary.chi_c_source)},
                       {"chi_u_source", SourceName(summary.chi_u_source)},
                       {"centerline_noise", summary.centerline_noise_m},
                       {"mark_noise", summary.mark_noise_m},
                       {"discrepancy_ratio", summary.discrepancy_ratio},
                       {"weight_rule", summary.weight_rule},
                       {"marker_arclengths", NumbersOrNull(summary.marker_arclengths_m)},
                       {"marker_arclengths_estimated", summary.marker_arclengths_estimated},
                       {"frames_fitted", summary.frames_fitted},
                       {"frames_bridged", summary.frames_bridged},
                       {"frames_skipped", summary.frames_skipped},
                       {"frames_unconverged", summary.frames_unconverged},
                       {"wall_seconds", summary.wall_time_s}};
    std::vector<io::InputRecord> records = inputs.records;
    records.push_back(io::DescribeInput(tracking_file));
    io::WriteJsonOutput(out / "reconstruction.json", "reconstruction", std::move(body), records);
    std::printf("%s\n", (out / "reconstruction.json").string().c_str());
    return kExitSuccess;
  });
}

}  // namespace octoarm::app
