#pragma once
// Synthetic sessions with ground truth (`octoarm synth`): films a simulated
// arm into a complete session folder (SPEC.md) plus truth.json. The camera is
// core/camera.h, the same model the tracker inverts. OpenCV stays behind this
// header; the frame-level renderer is synth/frame_renderer.h.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/io/output_writer.h"
#include "core/scenario.h"
#include "core/trajectory.h"
#include "synth/render.h"

namespace octoarm::synth {

// The arm at one instant, sampled on the trajectory's s grid.
struct ArmPose {
  double t_s = 0.0;
  std::vector<double> s_m;          // arc lengths, base to tip.
  std::vector<double> x_m, y_m;     // centerline, lab frame.
  std::vector<double> kappa_per_m;  // curvature; zeros when the trajectory has none.
};

// Video frame times: t0, t0 + 1/fps, ... up to the last simulation frame.
std::vector<double> VideoFrameTimes(const ArmTrajectory& trajectory, double fps);

// The pose at `t_s`, linear in time between the two simulation frames around
// it (positions and curvature interpolated node by node; clamped outside the
// simulated interval). Exact at the simulation's own frame times.
ArmPose InterpolatePose(const ArmTrajectory& trajectory, double t_s);

// The centerline point at arc length `s_m` (linear between nodes).
Eigen::Vector2d PointAt(const ArmPose& pose, double s_m);

// Where the arm bends most: the curvature peak of the largest |kappa|, placed
// at the centroid of its top (core/analysis/bend.h's InteriorCurvaturePeak,
// default BendOptions); an end node when the maximum is there.
struct BendPoint {
  double s_m = 0.0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double kappa_per_m = 0.0;  // signed peak curvature (CurvaturePeak::kappa_per_m; the end node's kappa there).
};
BendPoint FindBendPoint(const ArmPose& pose);

// Files of a written session (absolute or as given, folder-joined).
struct SynthSession {
  std::string folder;
  std::string session_json;
  std::string video;       // video.mp4, or the frames/ folder of an image sequence.
  std::string markers;     // markers.csv.
  std::string truth;       // truth.json.
  std::string background;  // background.png; empty when not written.
};

struct SynthOptions {
  // Written as session.json's "simulation" (a path relative to the session
  // folder, or absolute); unset: the field is omitted.
  std::optional<std::string> simulation;
  // Provenance recorded in truth.json's `inputs` (e.g. the scenario file).
  std::vector<io::InputRecord> inputs;
  // Called after every rendered frame with (frames done, frames total).
  std::function<void(int, int)> progress;
  // The scene's rigid discs (the scenario's `obstacles`), filmed as stones
  // under the arm (over it with render.obstacles_above_arm) and shown in background.png.
  std::vector<Obstacle> obstacles;
};

struct SynthSummary {
  SynthSession files;
  int frames = 0;
  std::string codec;  // "avc1" or "mp4v" (MP4), or "png".
  int marks_written = 0;
  int marks_dropped = 0;    // by drop_probability or because the mark left the image.
  bool distractor = false;  // a distractor was requested and a clear path was found.
  double wall_seconds = 0.0;
};

// The camera that keeps the whole movement in the picture: `render` with an
// unset meters_per_pixel and base_px chosen, set ones kept exactly. The box
// to show is the bounding box, along the image axes, of every frame's
// centerline and every obstacle disc, widened on each side by 8 % of its
// larger side and at least by the arm's base radius. Neither set: the scale
// that fits the box in width_px x height_px, the box centred. Only
// meters_per_pixel set: the box centred at that scale. Only base_px set: the
// largest scale (fewest metres per pixel) that fits the box with the lab
// origin at base_px, as far as a base_px on or beyond the border allows.
// base_direction_px and the image size are kept. With render.base_end
// "body" the box also holds every frame's mantle (its circumscribed disc).
// With "edge" and base_px unset, the lab origin goes on the border behind
// base_direction_px (x = 0 or width - 1 when the direction is nearer the
// image x axis, else y = 0 or height - 1), centred along it as the box allows;
// the scale, unless set, is the one that fits the box's part in front of that border.
RenderParameters FrameMotion(const RenderParameters& render, const ArmTrajectory& trajectory, const RodParameters& rod,
                             const std::vector<Obstacle>& obstacles = {});

// Renders `trajectory` (from simulation::Simulate, or built by hand) into
// `session_folder` (created if missing): session.json, video.mp4 or
// frames/frame_%05d.png, markers.csv, background.png (optional) and
// truth.json, the camera chosen by FrameMotion. Every random choice comes from one std::mt19937_64 seeded with
// render.seed, so a seed gives byte-identical PNG frames. The video is
// written under a temporary name and renamed at the end; session.json is
// written last. Throws InputError for unusable parameters (e.g. an empty
// trajectory) and std::runtime_error when a file cannot be written.
SynthSummary RenderSession(const ArmTrajectory& trajectory, const RodParameters& rod, const RenderParameters& render,
                           const std::string& session_folder, const SynthOptions& options = {});

}  // namespace octoarm::synth
