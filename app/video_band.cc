#include "app/video_band.h"

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/progress.h"
#include "app/session_run.h"
#include "core/error.h"
#include "core/io/tracking_io.h"
#include "core/log/logging.h"
#include "reconstruction/reconstruction.h"

namespace octoarm::app {
namespace {

// reconstruction.json's `summary.<field>` (or `stage_options.<field>`), a number.
double NumberField(const nlohmann::json& doc, const std::string& object, const std::string& field,
                   const std::string& file) {
  const auto& o = doc.at(object);
  if (!o.contains(field) || !o.at(field).is_number()) {
    throw InputError(file + ": " + object + "." + field, "a number is needed to draw the band");
  }
  return o.at(field).get<double>();
}

}  // namespace

void AddBandOption(CLI::App& app, double& level) {
  app.add_option("--band", level,
                 "level of the error band around the video's bend-speed profile (a bootstrap of the "
                 "reconstruction over its measured noise); 0: none")
      ->default_val(kDefaultBandLevel)
      ->check([](const std::string& text) -> std::string {
        const double value = std::strtod(text.c_str(), nullptr);
        return value >= 0 && value < 1 ? "" : "must be in [0, 1), got " + text;
      });
}

compare::SpeedBand VideoBand(const Session& session, const std::filesystem::path& tracking_file,
                             const std::filesystem::path& reconstruction_file, const compare::SpeedProfile& video,
                             double level, const compare::ComparisonOptions& options, bool quiet) {
  const std::string file = reconstruction_file.string();
  nlohmann::json doc;
  try {
    std::ifstream(reconstruction_file) >> doc;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, std::string("cannot be read: ") + e.what());
  }
  for (const char* object : {"summary", "stage_options"}) {
    if (!doc.contains(object) || !doc.at(object).is_object()) throw InputError(file + ": " + object, "missing");
  }
  reconstruction::ReconstructionOptions fixed;
  fixed.elements = static_cast<int>(NumberField(doc, "stage_options", "elements", file));
  fixed.chi_c_n_per_m = NumberField(doc, "summary", "chi_c", file);
  fixed.chi_r_n_per_m = NumberField(doc, "summary", "chi_r", file);
  fixed.chi_u_n_m4 = NumberField(doc, "summary", "chi_u", file);
  fixed.temporal_smoothing_s = NumberField(doc, "summary", "temporal_smoothing", file);
  reconstruction::BootstrapNoise noise;
  noise.centerline_m = NumberField(doc, "summary", "centerline_noise", file);
  const nlohmann::json& mark_noise = doc.at("summary").value("mark_noise", nlohmann::json());
  noise.mark_m = mark_noise.is_number() ? mark_noise.get<double>() : 0.0;
  // A marker never seen has no arc length and no mark to move: any value in range serves.
  std::vector<double> arclengths;
  for (const nlohmann::json& s : doc.at("summary").value("marker_arclengths", nlohmann::json::array())) {
    arclengths.push_back(s.is_number() ? s.get<double>() : 0.0);
  }
  const CenterlineTrack track = io::LoadTrack(tracking_file.string());
  ProgressLine progress(!quiet);
  const std::vector<BendTrack> replicates = reconstruction::BootstrapBendTracks(
      track, SessionRod(session), arclengths, fixed, noise, kBandReplicates, /*seed=*/1, [&](int done, int total) {
        progress.Update("band: replicate " + std::to_string(done) + " / " + std::to_string(total));
      });
  progress.Finish();
  compare::SpeedBand band = compare::BandOf(video, replicates, level, options);
  log::Debug("band at {}: {} replicates, {} of {} profile times", level, kBandReplicates, band.t_s.size(),
             video.t_s.size());
  return band;
}

}  // namespace octoarm::app
