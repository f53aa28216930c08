// The chain solver against Ceres on the same frame problems: the same cost
// J at any state, and the same optimum.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reconstruction/frame_terms.h"
#include "reconstruction/reconstruction.h"
#include "reconstruction/smoother.h"
#include "reconstruction/testing/synthetic_track.h"

namespace octoarm::reconstruction {
namespace {

RodParameters Rod() {
  RodParameters rod;  // Table I, tapered.
  rod.length_m = 0.2;
  return rod;
}

// Frames of the travelling bend (1 px centerline noise, 2 px marks, one mark
// 30 px off in the middle frame) with weights of the size the weight choice
// gives them: sigma_c 0.5 mm, sigma_m 1 mm, chi_r = chi_c (sigma_c/sigma_m)^2.
struct Frames {
  testing::TravellingBendOptions options;
  testing::SyntheticTrack synth;
  RodGrid grid;
  FrameWeights weights;
  std::vector<FrameData> data;

  explicit Frames(RobustLoss loss, bool free_tip, double chi_c = 4e3) {
    options.fps = 10;  // 31 frames over the whole movement.
    synth = testing::MakeTravellingBendTrack(options);
    grid = RodGrid::Make(Rod(), 100);
    const double sigma_c = 0.0005, sigma_m = 0.001;
    weights.chi_c_n_per_m = chi_c;
    weights.chi_r_n_per_m = chi_c * std::pow(sigma_c / sigma_m, 2);
    const double length = 0.1 * grid.length_m;
    weights.chi_u_n_m4 = grid.mean_bending_stiffness_n_m2 * length * length;
    weights.free_tip = free_tip;
    weights.centerline_loss = weights.mark_loss = loss;
    weights.centerline_loss_m = 3 * sigma_c;
    weights.mark_loss_m = 2 * sigma_m;
    for (const TrackedFrame& frame : synth.track.frames) {
      FrameData d = CenterlineData(frame, 50);
      std::vector<std::optional<double>> arclengths(synth.marker_arclengths_m.begin(), synth.marker_arclengths_m.end());
      d.marks = MarkObservations(frame, arclengths);
      data.push_back(d);
    }
  }
  FrameState Initial(int f) const { return StateFromPolyline(grid, synth.track.frames[f].centerline_m); }
};

SolverOptions Method(FrameSolver method, int max_iterations = 50) {
  SolverOptions options;
  options.method = method;
  options.max_iterations = max_iterations;
  return options;
}

// A smooth curl of 0.3 rad over the arm as frame f's rest shape (a
// bootstrap replicate's prior, PriorDraw).
void CurlTheRestShape(Frames& frames, std::size_t f) {
  std::vector<double>& rest = frames.data[f].rest_angles_rad;
  rest.assign(frames.grid.elements + 1, 0.0);
  for (int k = 0; k <= frames.grid.elements; ++k) rest[k] = 0.3 * std::sin(0.05 * k + 0.1 * static_cast<double>(f));
}

TEST(ChainSolver, CostIsCeresCostAtAnyState) {
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    Frames frames(loss, true);
    // Frame 30 on a rest shape.
    CurlTheRestShape(frames, 30);
    for (int f : {0, 15, 30}) {
      // The tracked polyline's own angles, perturbed: far from the optimum,
      // with points beyond the loss scales.
      FrameState state = frames.Initial(f);
      for (std::size_t k = 0; k < state.theta_rad.size(); ++k) state.theta_rad[k] += 0.05 * std::sin(0.3 * k);
      const FrameSolve ceres =
          SolveFrame(frames.grid, frames.data[f], frames.weights, state, true, Method(FrameSolver::kCeres, 0));
      const FrameSolve chain =
          SolveFrame(frames.grid, frames.data[f], frames.weights, state, true, Method(FrameSolver::kChain, 0));
      EXPECT_EQ(chain.iterations, 0);
      EXPECT_NEAR(chain.cost, ceres.cost, 1e-12 * ceres.cost) << "frame " << f;
    }
  }
}

SolverOptions Tight(FrameSolver method) {
  SolverOptions options = Method(method, 500);
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  return options;
}

double MaxNodeDistance(const Frames& frames, const FrameState& a, const FrameState& b) {
  const RodShape shape_a(frames.grid, a.theta_rad), shape_b(frames.grid, b.theta_rad);
  double d = 0.0;
  for (std::size_t k = 0; k < shape_a.node_m.size(); ++k)
    d = std::max(d, (shape_a.node_m[k] - shape_b.node_m[k]).norm());
  return d;
}

// The two solvers' solutions of one frame are the same optimum: J within
// `relative`, and the same arm, to 0.05 sigma_c (25 um) at every node (the
// free tip is held by little more than the smoothness term, so J changes
// little along it).
void ExpectSameOptimum(const Frames& frames, std::size_t f, const FrameSolve& ceres, const FrameSolve& chain,
                       double relative) {
  const std::string where = "frame " + std::to_string(f);
  EXPECT_EQ(chain.termination, "CONVERGENCE") << where;
  EXPECT_EQ(ceres.termination, "CONVERGENCE") << where;
  EXPECT_NEAR(chain.cost, ceres.cost, relative * ceres.cost) << where;
  EXPECT_LT(MaxNodeDistance(frames, ceres.state, chain.state), 2.5e-5) << where;
}

struct Case {
  RobustLoss loss = RobustLoss::kHuber;
  bool free_tip = true;
  bool fit_base_angle = true;
  bool marks = true;
  bool rest_shape = false;       // CurlTheRestShape on every frame.
  bool free_base_layer = false;  // the elastic term left out near the free base (FreeBaseLayerLength).
};

// Every frame solved to tight tolerances by both from the same start (the
// previous frame's Ceres solution): the optimum to 1e-9 in J.
void ExpectSameTightOptimum(const Case& c) {
  Frames frames(c.loss, c.free_tip);
  if (!c.marks) frames.weights.chi_r_n_per_m = 0;
  if (c.free_base_layer) {
    frames.weights.centerline_points_per_m = 1.0 / (0.5 * frames.grid.element_length_m);
    EXPECT_GT(FreeBaseLayerLength(frames.grid, frames.weights), 2 * frames.grid.element_length_m);
  }
  FrameState start = frames.Initial(0);
  if (!c.fit_base_angle) start.base_angle_rad = frames.options.base_angle_rad;
  for (std::size_t f = 0; f < frames.data.size(); ++f) {
    if (c.rest_shape) CurlTheRestShape(frames, f);
    const FrameSolve ceres =
        SolveFrame(frames.grid, frames.data[f], frames.weights, start, c.fit_base_angle, Tight(FrameSolver::kCeres));
    const FrameSolve chain =
        SolveFrame(frames.grid, frames.data[f], frames.weights, start, c.fit_base_angle, Tight(FrameSolver::kChain));
    ExpectSameOptimum(frames, f, ceres, chain, 1e-9);
    if (!c.fit_base_angle) {
      EXPECT_EQ(chain.state.base_angle_rad, frames.options.base_angle_rad);
    }
    start = ceres.state;
  }
}

TEST(ChainSolver, ReachesCeresOptimumWithHuberLoss) { ExpectSameTightOptimum({}); }

TEST(ChainSolver, ReachesCeresOptimumWithCauchyLoss) { ExpectSameTightOptimum({.loss = RobustLoss::kCauchy}); }
TEST(ChainSolver, ReachesCeresOptimumWithoutLoss) { ExpectSameTightOptimum({.loss = RobustLoss::kNone}); }
TEST(ChainSolver, ReachesCeresOptimumWithTheNaturalTip) { ExpectSameTightOptimum({.free_tip = false}); }
TEST(ChainSolver, ReachesCeresOptimumWithTheBaseAngleHeld) { ExpectSameTightOptimum({.fit_base_angle = false}); }
TEST(ChainSolver, ReachesCeresOptimumOnTheCenterlineAlone) { ExpectSameTightOptimum({.marks = false}); }
TEST(ChainSolver, ReachesCeresOptimumOnARestShape) { ExpectSameTightOptimum({.rest_shape = true}); }
TEST(ChainSolver, ReachesCeresOptimumWithoutTheElasticTermAtAFreeBase) {
  ExpectSameTightOptimum({.free_base_layer = true});
}

// As the stage runs them: default tolerances, each solver warm-started
// from its own previous frame: J within 1e-6.
void ExpectSameWarmStartedCosts(RobustLoss loss) {
  const Frames frames(loss, true);
  FrameState ceres_start = frames.Initial(0), chain_start = ceres_start;
  for (std::size_t f = 0; f < frames.data.size(); ++f) {
    const FrameSolve ceres =
        SolveFrame(frames.grid, frames.data[f], frames.weights, ceres_start, true, Method(FrameSolver::kCeres));
    const FrameSolve chain =
        SolveFrame(frames.grid, frames.data[f], frames.weights, chain_start, true, Method(FrameSolver::kChain));
    ExpectSameOptimum(frames, f, ceres, chain, 1e-6);
    ceres_start = ceres.state;
    chain_start = chain.state;
  }
}

TEST(ChainSolver, WarmStartedSolvesMatchCeresWithHuberLoss) { ExpectSameWarmStartedCosts(RobustLoss::kHuber); }
TEST(ChainSolver, WarmStartedSolvesMatchCeresWithCauchyLoss) { ExpectSameWarmStartedCosts(RobustLoss::kCauchy); }

TEST(ChainSolver, StopsAtTheIterationLimit) {
  const Frames frames(RobustLoss::kHuber, true);
  const FrameSolve solve = SolveFrame(frames.grid, frames.data[15], frames.weights, frames.Initial(15), true,
                                      Method(FrameSolver::kChain, 1));
  EXPECT_EQ(solve.iterations, 1);
  EXPECT_EQ(solve.termination, "NO_CONVERGENCE");
  EXPECT_FALSE(solve.converged);
}

// The whole stage with either solver: the weights it chooses (bisection
// decisions, marker arc lengths, noise) and the arm it outputs.
TEST(ChainSolver, TheStageChoosesTheSameWeightsAndArmAsWithCeres) {
  testing::TravellingBendOptions o;
  o.fps = 15;
  const testing::SyntheticTrack synth = testing::MakeTravellingBendTrack(o);
  ReconstructionOptions options;
  options.solver.method = FrameSolver::kCeres;
  const ReconstructionResult ceres = Reconstruct(synth.track, Rod(), {}, o.base_angle_rad, options);
  options.solver.method = FrameSolver::kChain;
  const ReconstructionResult chain = Reconstruct(synth.track, Rod(), {}, o.base_angle_rad, options);
  // The weight choice's fits stop at a relative change of J of 1e-5, where
  // the two solvers' fits differ; the minimum of the flat cross-validation
  // moves by about 1 % with them.
  EXPECT_NEAR(*chain.summary.chi_c_n_per_m, *ceres.summary.chi_c_n_per_m, 0.03 * *ceres.summary.chi_c_n_per_m);
  EXPECT_NEAR(*chain.summary.chi_r_n_per_m, *ceres.summary.chi_r_n_per_m, 0.03 * *ceres.summary.chi_r_n_per_m);
  ASSERT_EQ(chain.summary.marker_arclengths_m.size(), ceres.summary.marker_arclengths_m.size());
  for (std::size_t id = 0; id < ceres.summary.marker_arclengths_m.size(); ++id) {
    EXPECT_NEAR(*chain.summary.marker_arclengths_m[id], *ceres.summary.marker_arclengths_m[id], 1e-5) << id;
  }
  const ArmTrajectory chain_arm = chain.arm.Trajectory(), ceres_arm = ceres.arm.Trajectory();
  ASSERT_EQ(chain_arm.frames.size(), ceres_arm.frames.size());
  double worst_m = 0.0;
  for (std::size_t f = 0; f < ceres_arm.frames.size(); ++f) {
    for (std::size_t k = 0; k < ceres_arm.s_m.size(); ++k) {
      worst_m = std::max(worst_m, std::hypot(chain_arm.frames[f].x_m[k] - ceres_arm.frames[f].x_m[k],
                                             chain_arm.frames[f].y_m[k] - ceres_arm.frames[f].y_m[k]));
    }
  }
  EXPECT_LT(worst_m, 2.5e-5);  // 0.05 sigma_c
}

// Centerline points lying on a bent arm of 20 elements (at element
// midpoints, some averages of several tracked points), so every residual is
// zero there and J's Hessian is the Gauss-Newton matrix A itself.
struct PointsOnTheArm {
  RodGrid grid = RodGrid::Make(Rod(), 20);
  FrameState arm{0.2, std::vector<double>(20)};
  FrameData data;
  FrameWeights weights;

  explicit PointsOnTheArm(double youngs_modulus_pa = 1e4) {
    RodParameters rod = Rod();
    rod.youngs_modulus_pa = youngs_modulus_pa;
    grid = RodGrid::Make(rod, 20);
    for (int k = 0; k < 20; ++k) arm.theta_rad[k] = 0.2 + 0.06 * k;
    for (int j = 0; j < 60; ++j) {
      const double s = (j / 3 + 0.25 + 0.25 * (j % 3)) * grid.element_length_m;
      data.points_m.push_back(PositionAt(grid, arm, s));
      data.point_counts.push_back(1 + j % 4);
    }
    weights.chi_c_n_per_m = 300.0;
    weights.chi_u_n_m4 = youngs_modulus_pa > 1 ? grid.mean_bending_stiffness_n_m2 * 0.02 * 0.02 : 0.0;
    weights.free_tip = true;
    weights.centerline_loss_m = 1.5e-3;
  }
};

// The leverages by brute force: A by central differences of J, each
// residual's Jacobian row by central differences of its weighted signed
// distance, then g^T A^-1 g.
std::vector<double> DenseLeverages(const PointsOnTheArm& p, bool fit_base_angle) {
  const int first = fit_base_angle ? 0 : 1, size = 21 - first;
  const auto with = [&](const std::vector<std::pair<int, double>>& moves) {
    FrameState state = p.arm;
    for (const auto& [i, d] : moves) (i == 0 ? state.base_angle_rad : state.theta_rad[i - 1]) += d;
    return state;
  };
  const double e = 1e-4;
  const auto cost = [&](const FrameState& state) { return FrameCost(p.grid, p.data, p.weights, state); };
  Eigen::MatrixXd a(size, size);
  for (int i = 0; i < size; ++i) {
    for (int j = 0; j < size; ++j) {
      const int u = i + first, v = j + first;
      a(i, j) = (cost(with({{u, e}, {v, e}})) - cost(with({{u, e}, {v, -e}})) - cost(with({{u, -e}, {v, e}})) +
                 cost(with({{u, -e}, {v, -e}}))) /
                (4 * e * e);
    }
  }
  const Eigen::LDLT<Eigen::MatrixXd> solver(a);
  std::vector<double> leverage;
  for (std::size_t j = 0; j < p.data.points_m.size(); ++j) {
    const double sqrt_w = std::sqrt(p.weights.chi_c_n_per_m * p.data.point_counts[j]);
    Eigen::VectorXd g(size);
    for (int i = 0; i < size; ++i) {
      g(i) = sqrt_w *
             (CenterlineResidual(p.grid, with({{i + first, e}}), p.data.points_m[j]) -
              CenterlineResidual(p.grid, with({{i + first, -e}}), p.data.points_m[j])) /
             (2 * e);
    }
    leverage.push_back(g.dot(solver.solve(g)));
  }
  return leverage;
}

TEST(CenterlineLeverages, AreTheHatMatrixDiagonalOfTheDenseProblem) {
  const PointsOnTheArm p;
  for (bool fit_base_angle : {true, false}) {
    const std::vector<double> leverage = CenterlineLeverages(p.grid, p.data, p.weights, p.arm, fit_base_angle);
    const std::vector<double> dense = DenseLeverages(p, fit_base_angle);
    ASSERT_EQ(leverage.size(), dense.size());
    for (std::size_t j = 0; j < dense.size(); ++j) {
      EXPECT_NEAR(leverage[j], dense[j], 1e-5) << "point " << j << (fit_base_angle ? ", base angle fitted" : "");
    }
  }
}

TEST(CenterlineLeverages, SumToTheAnglesFittedWhenTheRodIsLimp) {
  // Without stiffness (E = 1e-12 Pa, no smoothness term) nothing but the
  // data constrains the angles: 60 points fit the 20 element angles with
  // that many degrees of freedom. The base tangent reaches the points only
  // through the stiffness, so fitting it adds none. The stiff arm of
  // Table I fits fewer.
  const PointsOnTheArm limp(1e-12);
  for (bool fit_base_angle : {true, false}) {
    const std::vector<double> leverage =
        CenterlineLeverages(limp.grid, limp.data, limp.weights, limp.arm, fit_base_angle);
    double sum = 0.0;
    for (double h : leverage) sum += h;
    EXPECT_NEAR(sum, 20.0, 1e-3);
  }
  const PointsOnTheArm stiff;
  const std::vector<double> leverage = CenterlineLeverages(stiff.grid, stiff.data, stiff.weights, stiff.arm, true);
  double sum = 0.0;
  for (double h : leverage) sum += h;
  EXPECT_LT(sum, 15.0);
  EXPECT_GT(sum, 1.0);
}

}  // namespace
}  // namespace octoarm::reconstruction
