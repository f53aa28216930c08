#pragma once
// Tracking-internal: renders single frames of a synthetic session in memory
// (used by RenderSession, the benchmark and tests that need images).

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <vector>

#include "core/camera.h"
#include "core/scenario.h"
#include "synth/raster.h"
#include "synth/render.h"
#include "synth/renderer.h"
#include "synth/texture.h"

namespace octoarm::synth {

class FrameRenderer {
 public:
  // Draws the static scene, the skin and the flicker phase from `rng`, in
  // that order. `obstacles` (lab discs) are filmed as grey stones through the
  // arm's camera, their look drawn from a generator of their own seeded by
  // render.seed, so they leave every other random choice unchanged.
  FrameRenderer(const RodParameters& rod, const RenderParameters& render,
                const std::vector<double>& marker_arclengths_m, std::mt19937_64& rng,
                const std::vector<Obstacle>& obstacles = {});

  const Camera& camera() const { return camera_; }
  // The empty scene, obstacles included: CV_8UC3, no noise, no flicker.
  const cv::Mat& background() const { return background_; }

  // Illumination gain at video time t: 1 + a sin(2 pi f t + phase).
  double GainAt(double t_s) const;

  // One BGR CV_8UC3 frame. `exposure` holds one pose per motion-blur sample
  // (one pose: no blur); `distractor_px` is empty or holds one centre per
  // sample. Sensor noise is read from a pool drawn at construction, at
  // offsets drawn from `noise_seed` per fixed image stripe, so the frame does
  // not depend on the number of threads.
  // Thread-safe: scratch buffers are per thread.
  cv::Mat Render(const std::vector<ArmPose>& exposure, const std::vector<Eigen::Vector2d>& distractor_px, double gain,
                 std::uint64_t noise_seed) const;
  // The same into `out`, whose buffer is reused when it has the frame's size.
  void Render(const std::vector<ArmPose>& exposure, const std::vector<Eigen::Vector2d>& distractor_px, double gain,
              std::uint64_t noise_seed, cv::Mat& out) const;

  // Composite the arm (coverage-weighted skin, its base end shaped as
  // render.base_end says, the mantle over it) or the distractor into a
  // CV_32FC3 canvas whose pixel (0, 0) is image pixel `origin`.
  void DrawArm(const ArmPose& pose, cv::Mat& canvas, cv::Point origin = {0, 0}) const;
  void DrawDistractor(const Eigen::Vector2d& center_px, cv::Mat& canvas, cv::Point origin = {0, 0}) const;
  void DrawObstacles(cv::Mat& canvas, cv::Point origin = {0, 0}) const;
  // Image pixels each can touch (clipped to the image).
  cv::Rect ArmBounds(const ArmPose& pose) const;
  // The arm as drawn: ProjectArm through this camera with render.base_end.
  ArmOutline Outline(const ArmPose& pose) const;
  cv::Rect DistractorBounds(const Eigen::Vector2d& center_px) const;

 private:
  void DrawMantle(const EllipsePx& mantle, cv::Mat& canvas, cv::Point origin) const;

  RodParameters rod_;
  RenderParameters render_;
  Camera camera_;
  cv::Mat background_;
  cv::Mat background_f32_;
  std::vector<ObstacleImage> obstacles_;  // those in view.
  cv::Mat scene_f32_;                     // the scene without obstacles, when they are drawn over the arm.
  SkinTexture skin_;
  std::optional<MantleTexture> mantle_;  // base_end "body" only.
  double flicker_phase_rad_ = 0.0;
  cv::Mat noise_pool_;  // 1 x n CV_32F standard normal values.
};

}  // namespace octoarm::synth
