#include <random>

#include "core/random.h"
#include "reconstruction/reconstruction.h"

namespace octoarm::reconstruction {

std::vector<BendTrack> BootstrapBendTracks(const CenterlineTrack& track, const RodParameters& rod,
                                           const std::vector<double>& marker_arclengths_m,
                                           const ReconstructionOptions& options, const BootstrapNoise& noise,
                                           int replicates, std::uint64_t seed,
                                           const std::function<void(int, int)>& progress) {
  ReconstructionOptions replicate_options = options;
  replicate_options.log_summary = false;
  std::vector<BendTrack> bends;
  bends.reserve(static_cast<std::size_t>(std::max(0, replicates)));
  for (int r = 0; r < replicates; ++r) {
    // One generator per replicate: replicate r is the same whatever else is drawn.
    std::mt19937_64 rng(seed + static_cast<std::uint64_t>(r));
    CenterlineTrack noisy = track;
    for (TrackedFrame& frame : noisy.frames) {
      for (Eigen::Vector2d& p : frame.centerline_m) {
        p += noise.centerline_m * Eigen::Vector2d(GaussianDraw(rng), GaussianDraw(rng));
      }
      for (FrameMark& mark : frame.marks) {
        mark.position_m += noise.mark_m * Eigen::Vector2d(GaussianDraw(rng), GaussianDraw(rng));
      }
    }
    bends.push_back(Reconstruct(noisy, rod, marker_arclengths_m, std::nullopt, replicate_options).bend);
    if (progress) progress(r + 1, replicates);
  }
  return bends;
}

}  // namespace octoarm::reconstruction
