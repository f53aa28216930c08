#pragma once
// index.html over a folder of session results, read from the files each
// session's stages wrote (comparison.json, reconstruction.json), and, when
// the folder holds a sweep.csv, the sweep's plot below it. Shared by `run`
// and `index` (the workflow's last step), so both write the same page.

#include <filesystem>
#include <string>
#include <vector>

#include "compare/report.h"
#include "core/analysis/bend.h"

namespace octoarm::app {

// Why the video's bend track cannot be compared; empty when it can (one
// image or a still arm has no bend speed).
std::string NotComparedReason(const BendTrack& experiment);

// The index row of a session's output folder `folder`, linked as
// `link_prefix`/report.html: not compared when its reconstruction has no
// bend speed, else its comparison.json's numbers; failed (row.error) when a
// file is missing or unreadable.
compare::IndexRow ReadIndexRow(const std::filesystem::path& folder, const std::string& name,
                               const std::string& link_prefix);

// The summary figure index.html plots over a sweep by default.
inline constexpr char kDefaultSweepFigure[] = "final_distance_to_target";

// Writes out/index.html: `rows`, then the plot of out/sweep.csv's
// `sweep_figure` when out holds one. Returns the page's path.
std::filesystem::path WriteIndex(const std::filesystem::path& out, const std::vector<compare::IndexRow>& rows,
                                 const std::string& sweep_figure = kDefaultSweepFigure);

}  // namespace octoarm::app
