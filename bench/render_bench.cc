// Rendering speed of synthetic sessions at 640x480.
// Renders frames in memory, without encoding, with the default appearance
// (textured background, mottled skin, suckers, 4x4 supersampling, sensor
// noise) plus flicker; items_per_second is frames per second.

#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/core/utility.hpp>
#include <random>

#include "synth/frame_renderer.h"

namespace {

using octoarm::ArmFrame;
using octoarm::ArmTrajectory;

// A bending arm: curvature growing from base to tip and in time.
ArmTrajectory BendingArm(const octoarm::RodParameters& rod, int frames) {
  ArmTrajectory trajectory;
  const int elements = rod.elements;
  for (int i = 0; i <= elements; ++i) trajectory.s_m.push_back(rod.length_m * i / elements);
  for (int f = 0; f < frames; ++f) {
    ArmFrame frame;
    frame.t_s = f / 30.0;
    double theta = 0, x = 0, y = 0;
    for (int i = 0; i <= elements; ++i) {
      const double s = trajectory.s_m[i];
      const double kappa = (4 + 20 * s / rod.length_m) * std::sin(0.5 * frame.t_s + 0.3);
      if (i > 0) {
        const double ds = s - trajectory.s_m[i - 1];
        theta += kappa * ds;
        x += ds * std::cos(theta);
        y += ds * std::sin(theta);
      }
      frame.x_m.push_back(x);
      frame.y_m.push_back(y);
      frame.theta_rad.push_back(theta);
      frame.kappa_per_m.push_back(kappa);
    }
    trajectory.frames.push_back(std::move(frame));
  }
  return trajectory;
}

void RenderFrames(benchmark::State& state, int blur_samples, int threads = -1) {
  // -1: OpenCV's default pool (both cores); 1: this thread only, a figure that
  // does not depend on what else the machine runs.
  const int previous_threads = cv::getNumThreads();
  cv::setNumThreads(threads < 0 ? previous_threads : threads);
  const octoarm::RodParameters rod;
  octoarm::synth::RenderParameters render;  // 640 x 480, supersample 4, noise 2 grey levels.
  render.flicker_amplitude = 0.05;
  render.motion_blur_samples = blur_samples;
  std::mt19937_64 rng(render.seed);
  const octoarm::synth::FrameRenderer renderer(rod, render, render.marks.ArcLengths(rod.length_m), rng);
  constexpr int kFrames = 90;
  const ArmTrajectory arm = BendingArm(rod, kFrames);
  std::vector<std::vector<octoarm::synth::ArmPose>> poses(kFrames);
  for (int k = 0; k < kFrames; ++k) {
    for (int j = 0; j < blur_samples; ++j) {
      poses[k].push_back(octoarm::synth::InterpolatePose(arm, (k + 0.1 * j) / 30.0));
    }
  }
  int k = 0;
  cv::Mat frame;
  for (auto _ : state) {
    renderer.Render(poses[k % kFrames], {}, renderer.GainAt(k / 30.0), rng(), frame);
    benchmark::DoNotOptimize(frame.data);
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
  cv::setNumThreads(previous_threads);
}

void BM_Render640x480(benchmark::State& state) { RenderFrames(state, 1); }
void BM_Render640x480OneThread(benchmark::State& state) { RenderFrames(state, 1, 1); }
void BM_Render640x480MotionBlur3(benchmark::State& state) { RenderFrames(state, 3); }

BENCHMARK(BM_Render640x480)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render640x480OneThread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render640x480MotionBlur3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
