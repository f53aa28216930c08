#pragma once
// Everything report.html shows of one compared session, gathered from the
// session and the stage files in the output folder: both arms and bend
// tracks, video frames with what was tracked drawn on them, the simulated
// scene, and the provenance (inputs with SHA-256, versions, parameters).

#include <filesystem>

#include "app/session_run.h"
#include "compare/compare.h"

namespace octoarm::app {

// Writes `out`/report.html for a comparison of the session's reconstruction
// (`reconstruction_file`) with `simulation_file`. The video frames need
// `out`/tracking.json (which frame is which, the tracked centerlines and
// marks): without it, or when the video cannot be read again, the page has
// no frames and says so in a warning.
// `experiment_bend` and `simulation_bend` are the two files' bend tracks (io::LoadBend), as compared.
void WriteSessionReport(const SessionInputs& inputs, const std::filesystem::path& out,
                        const std::filesystem::path& reconstruction_file, const std::filesystem::path& simulation_file,
                        const BendTrack& experiment_bend, const BendTrack& simulation_bend,
                        const compare::ComparisonResult& result, const SimulationSource& source);

}  // namespace octoarm::app
