#pragma once
// The error band of a video's bend-speed profile: the reconstruction's
// uncertainty by a residual bootstrap from its fit
// (reconstruction::BootstrapBendTracks), drawn as compare::BandOf draws
// it. Shared by `compare` and `run`.

#include <CLI/CLI.hpp>
#include <filesystem>

#include "compare/compare.h"
#include "core/centerline.h"
#include "core/session.h"

namespace octoarm::app {

// The band's default level and the replicates it is drawn from.
inline constexpr double kDefaultBandLevel = 0.9;
inline constexpr int kBandReplicates = 100;

// `--band LEVEL` on `app`, into `level`: in [0, 1), 0 for none.
void AddBandOption(CLI::App& app, double& level);

// The band at `level` around `video` (the compared profile of
// `reconstruction_file`): the fitted arm it records measured again
// kBandReplicates times, with `track`'s (its tracking.json) residuals to it
// moved between frames and its sigma_m on the marks, and reconstructed with
// the weights, temporal smoothing, marker arc lengths and element count that
// reconstruction.json records.
// Deterministic (fixed seeds). Throws InputError naming the file and field
// when reconstruction.json lacks one.
compare::SpeedBand VideoBand(const Session& session, const CenterlineTrack& track,
                             const std::filesystem::path& reconstruction_file, const compare::SpeedProfile& video,
                             double level, const compare::ComparisonOptions& options, bool quiet);

}  // namespace octoarm::app
