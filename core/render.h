#pragma once
// The `render` section of a scenario: how `octoarm synth` films a simulated
// arm (camera, appearance, marks). Every field has a documented default;
// files are read by core/io/render_io.h.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace octoarm {

struct MarkingParameters {
  // Arc lengths [m] of the suckers chosen as markers (ids base to tip);
  // empty: every `marker_spacing_m` from `first_marker_m`.
  std::vector<double> arclengths_m;
  double first_marker_m = 0.02;
  double marker_spacing_m = 0.02;
  double noise_px = 0.0;          // sigma of the Gaussian displacement of each mark.
  double drop_probability = 0.0;  // chance that a mark is missing in a frame.
  std::string layout = "simple";  // "simple" (frame,marker,x_px,y_px) or "deeplabcut".
};

struct RenderParameters {
  int width_px = 640;
  int height_px = 480;
  double fps = 30;                    // video frame rate; simulation frames are interpolated in time.
  double meters_per_pixel = 0.0005;
  Eigen::Vector2d base_px = {80, 300};
  Eigen::Vector2d base_direction_px = {1, 0};
  std::uint64_t seed = 1;
  std::string format = "mp4";         // "mp4" (OpenCV FFmpeg backend) or "png" (an image sequence).
  int supersample = 4;                // anti-aliasing factor per axis.
  bool textured_background = true;    // low-frequency blotches and a few stones.
  int stones = 5;
  bool skin_texture = true;           // mottled skin.
  int suckers = 30;                   // pale suckers along one side, at fixed material points.
  double sensor_noise_sigma = 2.0;    // grey levels (of 255).
  double flicker_amplitude = 0.0;     // relative illumination change.
  double flicker_frequency_hz = 1.0;
  int motion_blur_samples = 1;        // > 1: average that many sub-frame renders.
  bool distractor = false;            // a moving object that never touches the arm.
  bool write_background = true;       // background.png in the session.
  MarkingParameters marks;
};

}  // namespace octoarm
