#pragma once
// A session folder: one video of an arm and what is known about it
// (SPEC.md, "A session folder"). Paths here are resolved (absolute or
// relative to the working directory), not as written in session.json.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace octoarm {

struct FrameRange {
  int first = 0;
  int last = -1;  // -1: the last frame of the video.
};

// What the user says of the arm's base (session.json `base`): decide from
// the video, a base that holds still, or one that moves.
enum class BaseMode { kAuto, kFixed, kMoves };

// As session.json writes it: "auto", "fixed" or "moves".
constexpr const char* BaseModeName(BaseMode mode) {
  return mode == BaseMode::kFixed ? "fixed" : mode == BaseMode::kMoves ? "moves" : "auto";
}

struct Session {
  std::string folder;         // the session folder.
  std::string video;          // a video file, an image folder, a printf pattern or a multi-page TIFF.
  std::optional<double> fps;  // unset: the video's own frame rate.
  double meters_per_pixel = 0.0;
  Eigen::Vector2d base_px = Eigen::Vector2d::Zero();
  BaseMode base = BaseMode::kAuto;
  // Unit vector: the lab x axis (SPEC.md "Lab frame"); unset: the image's +x.
  std::optional<Eigen::Vector2d> base_direction_px;
  double arm_length_m = 0.0;
  FrameRange frames;
  std::optional<std::string> markers;       // markers.csv (simple or DeepLabCut layout).
  std::vector<double> marker_arclengths_m;  // per marker id, base to tip; empty: estimate.
  std::optional<std::string> background;    // image of the empty scene.
  std::optional<std::string> simulation;    // a scenario file or a simulation folder.
};

// One mark: where a person (or DeepLabCut) put sucker `marker` in `frame`.
struct Mark {
  int frame = 0;
  int marker = 0;  // id, base (0) to tip.
  Eigen::Vector2d position_px = Eigen::Vector2d::Zero();
  double likelihood = 1.0;  // DeepLabCut's confidence; 1 for hand marks.
};

struct MarkerTable {
  std::vector<Mark> marks;         // sorted by frame, then marker.
  int marker_count = 0;            // number of distinct ids (max id + 1).
  std::vector<std::string> names;  // DeepLabCut body-part names by id; empty for the simple layout.
};

}  // namespace octoarm
