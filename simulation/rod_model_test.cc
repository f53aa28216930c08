// The element-to-node rule of the discretisation (rod_model.h): node angles
// for the output frames and node tangents for the dynamics, the same rule
// but for the tip.
#include "simulation/rod_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "simulation/testing_cases.h"

namespace octoarm::simulation {
namespace {

RodModel FourElements() {
  Scenario s = testing::BendFormation();
  s.rod.elements = 4;
  s.initial.base_angle_rad = 0.1;
  return RodModel::FromScenario(s);
}

TEST(NodeAngles, ClampAtTheBaseMeanInsideAndTheTipByItsRule) {
  const RodModel model = FourElements();
  Eigen::VectorXd q(4);
  q << 0.2, 0.4, 0.7, 1.5;
  const std::vector<double> last = NodeAngles(model, model.base_angle_rad, q, NodeTip::kLastElement);
  ASSERT_EQ(last.size(), 5u);
  EXPECT_EQ(last[0], 0.1);
  EXPECT_DOUBLE_EQ(last[1], 0.3);
  EXPECT_DOUBLE_EQ(last[2], 0.55);
  EXPECT_DOUBLE_EQ(last[3], 1.1);
  EXPECT_EQ(last[4], 1.5);
  // kappa falling linearly from 8 1/m to 0 over the last half element of
  // h = 0.05 m turns the tangent by h kappa / 8 = 0.05 rad.
  const std::vector<double> turned = NodeAngles(model, model.base_angle_rad, q, NodeTip::kHalfElementTurn, 8.0);
  EXPECT_DOUBLE_EQ(turned[4], 1.55);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(turned[i], last[i]);
}

TEST(NodeAngles, KinematicsTangentsAreTheirUnitVectorsWithTheLastElementAtTheTip) {
  const RodModel model = FourElements();
  Eigen::VectorXd q(4);
  q << 0.2, -0.4, 2.0, 3.0;
  RodEval eval;
  eval.Resize(model.n);
  ComputeKinematics(model, model.BaseAt(0.0), q, Eigen::VectorXd::Zero(4), &eval);
  const std::vector<double> theta = NodeAngles(model, model.base_angle_rad, q, NodeTip::kLastElement);
  for (int i = 0; i <= model.n; ++i) {
    EXPECT_NEAR(eval.tangent(0, i), std::cos(theta[i]), 1e-15) << "node " << i;
    EXPECT_NEAR(eval.tangent(1, i), std::sin(theta[i]), 1e-15) << "node " << i;
  }
  // Curvature at the couple points, none at the free tip.
  EXPECT_DOUBLE_EQ(eval.kappa_per_m[0], (0.2 - 0.1) / 0.025);
  EXPECT_DOUBLE_EQ(eval.kappa_per_m[2], (2.0 + 0.4) / 0.05);
  EXPECT_EQ(eval.kappa_per_m[4], 0.0);
}

}  // namespace
}  // namespace octoarm::simulation
