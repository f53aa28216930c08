#pragma once
// Long-format CSV tables beside a stage's JSON output, one observation per
// row, for tools that read a table in one line (pandas.read_csv, R's
// read.csv): docs/formats.md, "Tables".
//
//   simulation.json, reconstruction.json ->
//     <stem>_bend.csv        t, s, x, y, s_peak, kappa, segment, main, the bend speeds
//     <stem>_kappa.csv       [frame,] t, s, kappa
//     <stem>_centerline.csv  [frame,] t, s, x, y, theta[, u]
//   tracking.json ->
//     tracking_centerline.csv  frame, t, ok, point, x_px, y_px, x, y
//     tracking_marks.csv       frame, t, marker, x_px, y_px, x, y, likelihood

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/centerline.h"
#include "core/trajectory.h"

namespace octoarm::io {

// The tables of the output `body` (the JSON written to `json_path`, before
// its common fields) and of `arm` (its `s` and `frames`, written without a
// JSON tree, a frame at a time; `frame_index`: the `frame` column, a reconstruction's) that
// there is data for, written atomically beside `json_path`; returns their
// paths. Undefined values are empty cells; numbers as io::WriteJsonOutput
// writes them with `significant_digits`.
// `track`: tracking.json's frames, for its two tables.
std::vector<std::filesystem::path> WriteTables(const std::filesystem::path& json_path, const nlohmann::json& body,
                                               int significant_digits = 0, const ArmFrames* arm = nullptr,
                                               const std::vector<int>* frame_index = nullptr,
                                               const FrameSequence<TrackedFrame>* track = nullptr);

}  // namespace octoarm::io
