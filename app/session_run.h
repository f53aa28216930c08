#pragma once
// The video side of a session for the commands: reading its inputs once,
// provenance records, and tracking with tracking.json and overlay.mp4
// written into the output folder. Shared by `track`, `reconstruct` (which
// tracks first when tracking.json is missing), `compare` and `run`.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/session_simulation.h"
#include "app/stage_cache.h"
#include "app/video_band.h"
#include "compare/compare.h"
#include "compare/report.h"
#include "core/centerline.h"
#include "core/io/output_writer.h"
#include "core/io/overrides.h"
#include "core/scenario.h"
#include "core/session.h"
#include "reconstruction/reconstruction.h"

namespace octoarm::app {

struct SessionInputs {
  Session session;
  std::optional<MarkerTable> marks;
  std::vector<io::InputRecord> records;  // session.json, video, markers, background.
};

// Loads and validates SESSION (session.json, markers). Throws InputError.
SessionInputs LoadSessionInputs(const std::string& folder);

// Tracks the session, writes `out/tracking.json` (and `out/overlay.mp4`
// unless `overlay` is false).
void TrackSession(const SessionInputs& inputs, const std::filesystem::path& out, bool overlay, bool quiet);

// out/tracking.json, tracked first (with overlay) unless `reuse` keeps the
// one there (kIfCurrent also wants its overlay.mp4).
std::filesystem::path EnsureTracking(const SessionInputs& inputs, const std::filesystem::path& out, bool quiet,
                                     Reuse reuse);

// Reconstructs the session into `out/reconstruction.json` from
// `out/tracking.json`, tracking first when `tracking_reuse` does not keep it
// (stale or missing). Throws when no frame can be reconstructed.
void ReconstructSession(const SessionInputs& inputs, const std::filesystem::path& out,
                        const reconstruction::ReconstructionOptions& options, bool quiet,
                        Reuse tracking_reuse = Reuse::kIfInputsCurrent);

// out/reconstruction.json (and its tracking.json), remade unless `reuse`
// keeps them; a remade reconstruction has the default options.
std::filesystem::path EnsureReconstruction(const SessionInputs& inputs, const std::filesystem::path& out, bool quiet,
                                           Reuse reuse = Reuse::kIfInputsCurrent);

// What the video is compared with: an existing simulation folder (--sim),
// else the session's `simulation` field, with `overrides` (--set) applied
// when that field names a scenario.
struct SimulationSource {
  std::optional<std::string> sim_dir;
  std::vector<io::Override> overrides;
  // Set when sim_dir holds a fit: the report's fit section, and the video
  // time of the simulation's t = 0.
  const compare::FitReport* fit = nullptr;
  double simulation_start_s = 0;
};

// Compares the session's reconstruction (made first when `out` has none)
// with a simulation: `sim_dir`/simulation.json when given, else the
// session's `simulation` field (a simulation folder, or a scenario that is
// simulated into `out/simulation.json`). Writes `out/comparison.json` and
// `out/report.html`. A video without a bend speed (one image, a still arm)
// is an outcome: no result, `not_compared` says why, nothing simulated.
// Throws InputError when the two bend tracks cannot be compared otherwise.
struct SessionComparison {
  std::optional<compare::ComparisonResult> result;
  std::string not_compared;
};
// What CompareSession keeps: upstream outputs (tracking, reconstruction, a
// simulated scenario) and its own (comparison.json with report.html).
struct StageReuse {
  Reuse upstream = Reuse::kIfInputsCurrent;
  Reuse own = Reuse::kNever;
};
// `band_level` in (0, 1) draws the video profile's band at that level
// (app/video_band.h) and the simulation's share inside it; 0 draws none.
SessionComparison CompareSession(const SessionInputs& inputs, const std::filesystem::path& out,
                                 const SimulationSource& source, bool quiet, const StageReuse& reuse = {},
                                 double band_level = kDefaultBandLevel);

// The arm model for reconstruction: the rod of the session's scenario when
// `simulation` names a scenario file, else Table I; its length is the
// session's arm_length either way.
RodParameters SessionRod(const Session& session);

}  // namespace octoarm::app
