#pragma once
// The simulation a session's video is compared with, when its `simulation`
// field names a scenario: simulated into out/simulation.json with what made
// it (the scenario file, the resolved scenario) recorded for reuse. Shared
// by `simulate --session`, `compare` and `run`.

#include <filesystem>
#include <optional>
#include <vector>

#include "app/stage_cache.h"
#include "core/io/overrides.h"
#include "core/session.h"

namespace octoarm::app {

// Without a simulation to compare with, the ways to get one.
inline constexpr char kNoSimulationRemedy[] =
    "no simulation to compare with: name a scenario in this field, or fit one to the video "
    "(octoarm fit SESSION --params control.mu_tilde,target.position, or octoarm run --fit ...); "
    "compare also takes --sim SIM_DIR";

// The simulation.json of the session's `simulation` field: that folder's
// when it names a simulation folder, else its scenario (with `overrides`,
// --set) simulated into out/simulation.json unless `reuse` keeps the one
// there; with `frame_interval_s`, its output every video frame interval
// (what compare measures it at), else at the scenario's own. Throws
// InputError naming session.json's field; a diverged simulation throws
// after reporting it.
std::filesystem::path EnsureSessionSimulation(const Session& session, const std::filesystem::path& out,
                                              const std::vector<io::Override>& overrides, bool quiet, Reuse reuse,
                                              std::optional<double> frame_interval_s = std::nullopt);

}  // namespace octoarm::app
