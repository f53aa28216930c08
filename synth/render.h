#pragma once
// The `render` section of a scenario: how `octoarm synth` films a simulated
// arm (camera, appearance, marks). Every field has a documented default;
// files are read by synth/render_io.h, the renderer is synth/.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace octoarm::synth {

struct MarkingParameters {
  // Arc lengths [m] of the suckers chosen as markers (ids base to tip);
  // empty: every `marker_spacing_m` from `first_marker_m`, ending at least
  // half a spacing before the tip.
  std::vector<double> arclengths_m;
  double first_marker_m = 0.02;    // arc length [m] of the first default marker.
  double marker_spacing_m = 0.02;  // arc length [m] between default markers.
  double noise_px = 0.0;           // sigma [px] of the Gaussian displacement of each mark, per axis.
  double drop_probability = 0.0;   // chance that a mark is missing in a frame.
  std::string layout = "simple";   // "simple" (frame,marker,x_px,y_px) or "deeplabcut".

  // The markers' arc lengths [m] for an arm of `arm_length_m`, base to tip.
  std::vector<double> ArcLengths(double arm_length_m) const {
    if (!arclengths_m.empty()) return arclengths_m;
    std::vector<double> s;
    for (int k = 0;; ++k) {
      // Rounded to 1e-12 m so 0.02 + 5 * 0.02 is written as 0.12, not 0.12000000000000001.
      const double value = std::round((first_marker_m + k * marker_spacing_m) * 1e12) / 1e12;
      if (value > arm_length_m - 0.5 * marker_spacing_m) break;
      s.push_back(value);
    }
    return s;
  }
};

// The camera a FrameRenderer uses for an unset meters_per_pixel or base_px.
inline constexpr double kDefaultMetersPerPixel = 0.0005;
inline Eigen::Vector2d DefaultBasePx() { return {80, 300}; }

struct RenderParameters {
  int width_px = 640;   // image width.
  int height_px = 480;  // image height.
  double fps = 30;      // video frame rate [1/s]; simulation frames are interpolated in time.
  // The camera's scale [m/px] and the image of the lab origin (the arm's base
  // at t = 0) [px]. Unset: RenderSession chooses them from the motion so the
  // whole movement is in the picture (FrameMotion, synth/renderer.h); a
  // FrameRenderer built with them unset films with kDefaultMetersPerPixel and DefaultBasePx().
  std::optional<double> meters_per_pixel;
  std::optional<Eigen::Vector2d> base_px;
  Eigen::Vector2d base_direction_px = {1, 0};  // lab x (the arm's rest direction) in the image; any length.
  std::uint64_t seed = 1;                      // seeds every random choice (texture, noise, marks, distractor).
  std::string format = "mp4";                  // "mp4" (OpenCV FFmpeg backend) or "png" (an image sequence).
  int supersample = 4;                  // anti-aliasing: coverage sampled on a grid this many times finer per axis.
  bool textured_background = true;      // low-frequency blotches and stones; false: a flat grey tank.
  int stones = 5;                       // static stones / clutter on the background.
  bool skin_texture = true;             // mottled skin; false: a flat arm colour.
  int suckers = 30;                     // pale suckers along one side, at fixed material points (plus one per marker).
  double sensor_noise_sigma = 2.0;      // sigma of the Gaussian sensor noise [grey levels of 255].
  double flicker_amplitude = 0.0;       // relative illumination change, gain 1 + a sin(2 pi f t + phase).
  double flicker_frequency_hz = 1.0;    // flicker frequency f [Hz].
  int motion_blur_samples = 1;          // > 1: average that many sub-frame renders over the exposure.
  double motion_blur_exposure = 0.5;    // shutter-open time as a fraction of the frame interval.
  bool distractor = false;              // a moving object that never touches the arm.
  double distractor_radius_px = 10;     // the distractor's radius [px].
  double distractor_clearance_px = 10;  // least gap [px] between the distractor and the arm in every frame.
  bool write_background = true;         // background.png (the empty scene) in the session.
  bool obstacles_above_arm = false;     // the scene's obstacle discs drawn over the arm; false: under it.
  // The arm's proximal end; the truth's s = 0 is the rod's base in every case.
  //   "cut":   the body cut flat across the base.
  //   "round": a half disc of radius r(0) behind the base.
  //   "body":  a mantle ellipse over the arm's root, moving and turning with
  //            the base; with the default offset the arm leaves it at the base.
  //   "edge":  the arm continues straight behind the base until it leaves the image.
  std::string base_end = "cut";
  // The mantle's semi-axes [m]: along the base's tangent and across it.
  Eigen::Vector2d body_radii_m = {0.02, 0.014};
  // The mantle's centre relative to the base [m], along the base's tangent and
  // to its left; unset: BodyOffset().
  std::optional<Eigen::Vector2d> body_offset_m;
  MarkingParameters marks;

  // The mantle's centre offset; unset: one semi-axis behind the base, so the
  // base lies on the ellipse at the end of its major axis.
  Eigen::Vector2d BodyOffset() const { return body_offset_m.value_or(Eigen::Vector2d(-body_radii_m.x(), 0.0)); }
};

// The values render.base_end takes.
inline constexpr const char* kBaseEnds[] = {"cut", "round", "body", "edge"};

}  // namespace octoarm::synth
