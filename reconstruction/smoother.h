#pragma once
// One frame's smoothing problem (private to the stage): the discretised
// planar rod, the data of one frame, and the solve of Kim et al.'s planar
// cost over the element angles (see reconstruction.h), by Ceres or by the
// chain solver (chain_solver.cc).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/centerline.h"
#include "core/scenario.h"
#include "reconstruction/reconstruction.h"

namespace octoarm::reconstruction {

// The rod on N uniform elements. Curvature points sit at s = 0 (base,
// Voronoi length h/2) and at the interior nodes s = k h, k = 1..N-1.
struct RodGrid {
  int elements = 0;
  double length_m = 0.0;
  double element_length_m = 0.0;
  std::vector<double> bending_stiffness_n_m2;  // EI at the N curvature points.
  double mean_bending_stiffness_n_m2 = 0.0;    // over the arm.

  static RodGrid Make(const RodParameters& rod, int elements);
};

// The arm's unknowns in one frame: base tangent and element angles; and
// where its base is, which the frame's fit takes as given (the data are
// fitted relative to it).
struct FrameState {
  double base_angle_rad = 0.0;
  std::vector<double> theta_rad;                     // N element angles.
  Eigen::Vector2d base_m = Eigen::Vector2d::Zero();  // lab frame.
};

struct MarkObservation {
  int marker = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double arclength_m = 0.0;
};

// A frame's data as the solver sees it.
struct FrameData {
  std::vector<Eigen::Vector2d> points_m;  // centerline points averaged in runs.
  std::vector<int> point_counts;          // tracked points in each average.
  std::vector<MarkObservation> marks;
  // The rod's rest shape as angles (the base's, then the N elements'):
  // the prior's terms measure the departure of the angles from it, each
  // curvature from the rest shape's. Empty: straight.
  std::vector<double> rest_angles_rad;
};

// A tracked frame's centerline points averaged in runs of consecutive
// points, at most `max_points` runs (no marks).
FrameData CenterlineData(const TrackedFrame& frame, int max_points);
// The frame's marks whose marker has an arc length in `arclengths_m` (per id).
std::vector<MarkObservation> MarkObservations(const TrackedFrame& frame,
                                              const std::vector<std::optional<double>>& arclengths_m);

struct FrameWeights {
  double chi_c_n_per_m = 0.0;  // per tracked point.
  double chi_r_n_per_m = 0.0;  // per mark.
  double chi_u_n_m4 = 0.0;
  // Tracked points per metre of centerline (FreeBaseLayerLength).
  double centerline_points_per_m = 0.0;
  // Moment-free tip: kappa(L) = 0 closes the smoothness term at the tip
  // (one more difference, from the last curvature point to the tip).
  bool free_tip = false;
  RobustLoss centerline_loss = RobustLoss::kHuber, mark_loss = RobustLoss::kHuber;
  double centerline_loss_m = 0.0;  // loss scale as a distance (one tracked point).
  double mark_loss_m = 0.0;
};

struct FrameSolve {
  FrameState state;
  double cost = 0.0;  // J at `state` (Ceres' convention: 1/2 sum rho(|r|^2)).
  int iterations = 0;
  std::string termination;  // Ceres' names: CONVERGENCE, NO_CONVERGENCE, FAILURE.
  bool converged = false;
};

// Solves one frame from `initial` with options.method. The base angle
// stays at initial.base_angle_rad unless fit_base_angle.
FrameSolve SolveFrame(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                      const FrameState& initial, bool fit_base_angle, const SolverOptions& options);
FrameSolve SolveFrameCeres(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                           const FrameState& initial, bool fit_base_angle, const SolverOptions& options);
FrameSolve SolveFrameChain(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                           const FrameState& initial, bool fit_base_angle, const SolverOptions& options);

// `weights` with the marks left out (chi_r 0), as the weight choice fits.
inline FrameWeights CenterlineOnly(FrameWeights weights) {
  weights.chi_r_n_per_m = 0.0;
  return weights;
}

// The leverage of each centerline point of `data` (in its order) on the
// fit `state`, the marks left out: the diagonal of the hat matrix of the
// model linearised there, so their sum is the fit's degrees of freedom.
// Empty when the model is not positive definite.
std::vector<double> CenterlineLeverages(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                                        const FrameState& state, bool fit_base_angle);

// A centerline-only solve for the weight choice (the marks left out): the
// fit, and with `influence` each centerline point's signed distance to it
// and leverage there (CenterlineLeverages; both empty where the leverages
// are not defined).
struct PilotSolve {
  FrameSolve solve;
  std::vector<double> residual_m;
  std::vector<double> leverage;
};
// As SolveFrame from `initial`, or from `alternative` (when given) where J
// is lower there.
PilotSolve SolvePilotFrame(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                           const FrameState& initial, const FrameState* alternative, bool fit_base_angle,
                           const SolverOptions& options, bool influence);
PilotSolve SolvePilotFrameChain(const RodGrid& grid, const FrameData& data, const FrameWeights& weights,
                                const FrameState& initial, const FrameState* alternative, bool fit_base_angle,
                                const SolverOptions& options, bool influence);

// J at `state` (as FrameSolve::cost).
double FrameCost(const RodGrid& grid, const FrameData& data, const FrameWeights& weights, const FrameState& state);

// The rod's nodes and element tangents in one state (base at the origin),
// summed as the cost functions sum them: positions from it cost O(1) each
// instead of O(N), and the nearest element is searched with bounds on
// blocks of elements.
struct RodShape {
  double element_length_m = 0.0;
  std::vector<Eigen::Vector2d> node_m;   // N + 1.
  std::vector<Eigen::Vector2d> tangent;  // N unit tangents.

  RodShape() = default;
  RodShape(const RodGrid& grid, const std::vector<double>& theta_rad) { Set(grid, theta_rad); }
  void Set(const RodGrid& grid, const std::vector<double>& theta_rad);
  int elements() const { return static_cast<int>(tangent.size()); }
  // The element a tracked point is pulled to (centerline_distance_cost.h:
  // the first of the nearest); `hint`, an element likely near (the
  // previous point's), only speeds the search up.
  int NearestElement(const Eigen::Vector2d& point_m, int hint = -1) const;
  // The signed distance of a tracked point to the rod (SignedDistance);
  // `hint` as for NearestElement, set to the point's nearest element.
  double CenterlineResidual(const Eigen::Vector2d& point_m, int* hint = nullptr) const;
  // Position at arc length s (clamped to the arm).
  Eigen::Vector2d PositionAt(double s_m) const;
};

// Node positions (N + 1, base at the origin).
void NodePositions(const RodGrid& grid, const FrameState& state, std::vector<double>& x_m, std::vector<double>& y_m);
// Position at arc length s (clamped to the arm).
Eigen::Vector2d PositionAt(const RodGrid& grid, const FrameState& state, double s_m);
// Signed distance of `point_m` to the arm as the centerline residual sees it.
double CenterlineResidual(const RodGrid& grid, const FrameState& state, const Eigen::Vector2d& point_m);
// Arc length of the point of the arm nearest to `point_m`, and that distance.
double NearestArclength(const RodGrid& grid, const FrameState& state, const Eigen::Vector2d& point_m,
                        double* distance_m = nullptr);
// The same on the arm's nodes as NodeMatrix gives them, for many points.
Eigen::Matrix2Xd NodeMatrix(const RodGrid& grid, const FrameState& state);
double NearestArclength(const RodGrid& grid, const Eigen::Matrix2Xd& nodes, const Eigen::Vector2d& point_m,
                        double* distance_m = nullptr);

// Element angles from a tracked polyline (base to tip): the direction of
// the polyline around each element's midpoint, unwrapped; beyond the end of
// a short polyline the last direction is held.
FrameState StateFromPolyline(const RodGrid& grid, const std::vector<Eigen::Vector2d>& polyline_m);

}  // namespace octoarm::reconstruction
