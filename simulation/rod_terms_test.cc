// Every force and couple of the discrete rod (rod_model.h) against its
// closed form with the paper's numbers written out here (Table I, App. A,
// eqs. 2 and 5-7), each term's derivative as the implicit integrator uses it
// against central differences of the term, and a power balance over a short
// free motion that ties the forces to the energies.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <vector>

#include "simulation/control.h"
#include "simulation/integrator.h"
#include "simulation/rod_model.h"
#include "simulation/testing_cases.h"

namespace octoarm::simulation {
namespace {

constexpr double kPiTest = 3.14159265358979323846;

// Table I, written out rather than read from the defaults.
constexpr double kLength = 0.2;            // L0 [m]
constexpr double kBaseRadius = 0.01;       // [m]
constexpr double kTipRadius = 0.001;       // [m]
constexpr double kYoungs = 1e4;            // E [Pa]
constexpr double kZeta = 0.01;             // [kg/s]
constexpr double kWaterDensity = 1022;     // [kg/m^3]
constexpr double kTangentialDrag = 0.155;  // c_tan
constexpr double kNormalDrag = 5.065;      // c_per

constexpr int kElements = 20;
constexpr double kH = kLength / kElements;

double Radius(double s) { return kTipRadius * s / kLength + kBaseRadius * (1 - s / kLength); }
// EI = E A^2 / (4 pi) = E pi r^4 / 4.
double BendingStiffness(double s) { return kYoungs * kPiTest * std::pow(Radius(s), 4) / 4; }

// The Table I arm with 20 elements; no fluid, control or target unless a
// test adds them.
Scenario Arm() {
  Scenario s = testing::PaperArm("rod_terms");
  s.rod.elements = kElements;
  s.fluid.reset();
  s.control.reset();
  s.target.reset();
  return s;
}

struct Evaluation {
  RodModel model;
  RodEval eval;
};

Evaluation EvaluateAt(const Scenario& scenario, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  Evaluation e{RodModel::FromScenario(scenario), {}};
  e.eval.Resize(e.model.n);
  Evaluate(e.model, e.model.BaseAt(0.0), q, v, 0.0, &e.eval);
  return e;
}

// Element angles of a smooth, not quite circular bend.
Eigen::VectorXd BentAngles() {
  Eigen::VectorXd q(kElements);
  for (int j = 0; j < kElements; ++j) q[j] = 0.3 + 1.5 * std::sin(0.1 * j) + 0.02 * j * j / kElements;
  return q;
}

TEST(RodTerms, TableOneIsTheDefaultArmAndFluid) {
  const RodParameters rod;
  EXPECT_EQ(rod.length_m, kLength);
  EXPECT_EQ(rod.base_radius_m, kBaseRadius);
  EXPECT_EQ(rod.tip_radius_m, kTipRadius);
  EXPECT_EQ(rod.density_kg_per_m3, 1042);
  EXPECT_EQ(rod.youngs_modulus_pa, kYoungs);
  EXPECT_EQ(rod.damping, kZeta);
  const FluidParameters fluid;
  EXPECT_EQ(fluid.density_kg_per_m3, kWaterDensity) << "App. A / Table I water density";
  EXPECT_EQ(fluid.c_tan, kTangentialDrag) << "Table I tangential drag coefficient";
  EXPECT_EQ(fluid.c_per, kNormalDrag) << "Table I normal drag coefficient";
  // I = A^2 / (4 pi) of the tapered section, at both ends and inside.
  for (double s : {0.0, 0.07, kLength}) {
    EXPECT_NEAR(rod.BendingStiffnessAt(s), BendingStiffness(s), 1e-12 * BendingStiffness(s)) << "s = " << s;
  }
}

// m = EI kappa at every couple point (the clamp's Voronoi length h/2), none
// at the free tip, and the element torque the difference of the couples at
// its ends.
TEST(RodTerms, ElasticCoupleIsBendingStiffnessTimesCurvature) {
  const Eigen::VectorXd q = BentAngles();
  const Evaluation e = EvaluateAt(Arm(), q, Eigen::VectorXd::Zero(kElements));
  for (int k = 0; k < kElements; ++k) {
    const double s = k * kH;
    const double kappa = (q[k] - (k == 0 ? 0.0 : q[k - 1])) / (k == 0 ? kH / 2 : kH);
    const double expected = BendingStiffness(s) * kappa;
    EXPECT_NEAR(e.eval.couple_n_m[k], expected, 1e-12 * std::abs(expected) + 1e-18) << "couple point " << k;
  }
  EXPECT_EQ(e.eval.couple_n_m[kElements], 0.0) << "the free tip carries no couple";
  for (int j = 0; j < kElements; ++j) {
    const double expected = e.eval.couple_n_m[j + 1] - e.eval.couple_n_m[j];
    EXPECT_NEAR(e.eval.torque_n_m[j], expected, 1e-15) << "element " << j;
  }
}

// The elastic torque is the force of the elastic energy: minus its gradient
// in the element angles.
TEST(RodTerms, ElasticTorqueIsMinusTheGradientOfTheElasticEnergy) {
  const Scenario scenario = Arm();
  const Eigen::VectorXd q = BentAngles(), v = Eigen::VectorXd::Zero(kElements);
  const Evaluation e = EvaluateAt(scenario, q, v);
  const double step = 1e-6;
  for (int j = 0; j < kElements; ++j) {
    Eigen::VectorXd plus = q, minus = q;
    plus[j] += step;
    minus[j] -= step;
    const Evaluation ep = EvaluateAt(scenario, plus, v), em = EvaluateAt(scenario, minus, v);
    const double gradient =
        (ComputeEnergy(ep.model, plus, v, ep.eval).elastic_j - ComputeEnergy(em.model, minus, v, em.eval).elastic_j) /
        (2 * step);
    EXPECT_NEAR(e.eval.torque_n_m[j], -gradient, 1e-6 * std::abs(gradient) + 1e-12) << "element " << j;
  }
}

// The bending stiffness the integrator's Newton matrix carries
// (integrator.h: M + d dt C + (d dt)^2 K): K = -d torque / d theta is the
// tridiagonal K_jj = EI_j / l_j + EI_{j+1} / l_{j+1}, K_{j,j+1} =
// -EI_{j+1} / l_{j+1}; checked here by central differences of the torque.
TEST(RodTerms, ElasticTorqueDerivativeIsTheTridiagonalBendingStiffness) {
  const Scenario scenario = Arm();
  const Eigen::VectorXd q = BentAngles(), v = Eigen::VectorXd::Zero(kElements);
  const double step = 1e-6;
  auto stiffness_over_length = [](int k) { return BendingStiffness(k * kH) / (k == 0 ? kH / 2 : kH); };
  for (int j = 0; j < kElements; ++j) {
    Eigen::VectorXd plus = q, minus = q;
    plus[j] += step;
    minus[j] -= step;
    const Eigen::VectorXd column =
        -(EvaluateAt(scenario, plus, v).eval.torque_n_m - EvaluateAt(scenario, minus, v).eval.torque_n_m) / (2 * step);
    for (int i = 0; i < kElements; ++i) {
      double expected = 0;
      if (i == j) expected = stiffness_over_length(j) + (j + 1 < kElements ? stiffness_over_length(j + 1) : 0.0);
      if (i == j + 1) expected = -stiffness_over_length(j + 1);
      if (i + 1 == j) expected = -stiffness_over_length(j);
      EXPECT_NEAR(column[i], expected, 1e-6 * stiffness_over_length(0)) << "K(" << i << ", " << j << ")";
    }
  }
}

// With that stiffness in its matrix, the integrator's Newton iteration on a
// step far longer than the stiffest bending period converges as Newton's
// method does: a few iterations per stage.
TEST(RodTerms, IntegratorConvergesInFewNewtonIterationsOnAStiffStep) {
  Scenario scenario = Arm();
  scenario.rod.damping = 0;
  const RodModel model = RodModel::FromScenario(scenario);
  Eigen::VectorXd q(kElements);
  for (int j = 0; j < kElements; ++j) q[j] = 0.01 * std::sin(0.3 * j);
  TrBdf2Integrator integrator(model, {});
  ASSERT_TRUE(integrator.Initialize(0.0, q, Eigen::VectorXd::Zero(kElements)));
  // The shortest bending period, 2 pi / ((pi / h)^2 sqrt(EI / (rho A))) at
  // the base, is about 4 ms.
  ASSERT_TRUE(integrator.Attempt(0.01, false) == StepStatus::kAccepted)
      << "the Newton iteration of a 10 ms step did not converge in " << IntegratorSettings{}.max_newton_iterations
      << " iterations per stage";
  std::printf("Newton iterations of a 10 ms step: %d\n", integrator.last_newton_iterations());
  EXPECT_LE(integrator.last_newton_iterations(), 8) << "two stages of a 10 ms step";
}

// Damping of eq. (2), -zeta r_t and -zeta theta_t per unit length, as the
// scenario's damping model distributes it: the paper's literal form (zeta
// times the cell and element length) and the default scaled one (zeta
// times the integral of A(s)/A(0) over the node's cell, of I(s)/I(0) over
// the element).
struct DampingCase {
  DampingModel model;
  const char* name;
  friend std::ostream& operator<<(std::ostream& os, const DampingCase& c) { return os << c.name; }
};

class DampingTerms : public ::testing::TestWithParam<DampingCase> {};

double IntegralOfRadiusPower(double a, double b, int power) {
  // r is linear in s: int_a^b r^p ds = (r_a^(p+1) - r_b^(p+1)) / ((p + 1) (r_a - r_b)) (b - a).
  const double ra = Radius(a), rb = Radius(b);
  return (std::pow(ra, power + 1) - std::pow(rb, power + 1)) / ((power + 1) * (ra - rb)) * (b - a);
}

TEST_P(DampingTerms, NodeForceAndElementCoupleOpposeTheVelocity) {
  Scenario scenario = Arm();
  scenario.rod.damping_model = GetParam().model;
  const bool scaled = GetParam().model == DampingModel::kInertiaScaled;
  const Eigen::VectorXd q = BentAngles();
  Eigen::VectorXd v(kElements);
  for (int j = 0; j < kElements; ++j) v[j] = 0.4 * std::cos(0.2 * j) - 0.1;
  // Straight angles: no elastic torque, so the torque is the damping couple alone.
  const Eigen::VectorXd straight = Eigen::VectorXd::Zero(kElements);
  const Evaluation e = EvaluateAt(scenario, straight, v);
  for (int j = 0; j < kElements; ++j) {
    const double a = j * kH, b = a + kH;
    const double per_length = scaled ? IntegralOfRadiusPower(a, b, 4) / std::pow(kBaseRadius, 4) : kH;
    const double expected = -kZeta * per_length * v[j];
    EXPECT_NEAR(e.eval.torque_n_m[j], expected, 1e-12 * std::abs(expected) + 1e-18) << "element " << j;
  }
  const Evaluation bent = EvaluateAt(scenario, q, v);
  for (int i = 1; i <= kElements; ++i) {
    const double a = (i - 0.5) * kH, b = std::min((i + 0.5) * kH, kLength);
    const double per_length = scaled ? IntegralOfRadiusPower(a, b, 2) / std::pow(kBaseRadius, 2) : b - a;
    const Eigen::Vector2d expected = -kZeta * per_length * bent.eval.velocity_m_per_s.col(i);
    EXPECT_NEAR((bent.eval.node_force_n.col(i) - expected).norm(), 0.0, 1e-12 * expected.norm() + 1e-18)
        << "node " << i << ": " << bent.eval.node_force_n.col(i).transpose() << " vs " << expected.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(RodTerms, DampingTerms,
                         ::testing::Values(DampingCase{DampingModel::kPaper, "Paper"},
                                           DampingCase{DampingModel::kInertiaScaled, "InertiaScaled"}),
                         [](const ::testing::TestParamInfo<DampingCase>& info) { return info.param.name; });

// App. A at a node of a straight arm at angle 0.7 rad, moving along its
// tangent a or its normal b: f = -1/2 rho_w (2 pi r) c_tan v1 |v1| a, or
// -1/2 rho_w (2 r) c_per v2 |v2| b, per unit length (times the node's cell).
// The damping is off so the drag stands alone.
Eigen::Vector2d DragAt(int node, const Eigen::Vector2d& velocity, Eigen::Vector2d* tangent) {
  Scenario scenario = Arm();
  scenario.rod.damping = 0;
  scenario.fluid = FluidParameters{};
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(kElements, 0.7);
  Evaluation e = EvaluateAt(scenario, q, Eigen::VectorXd::Zero(kElements));
  e.eval.velocity_m_per_s.col(node) = velocity;
  ComputeForces(e.model, Eigen::VectorXd::Zero(kElements), &e.eval);
  *tangent = e.eval.tangent.col(node);
  return e.eval.node_force_n.col(node);
}

TEST(RodTerms, TangentialDragIsAppendixAWithTheTableOneCoefficient) {
  for (int node : {3, 11, kElements}) {
    const double cell = node == kElements ? kH / 2 : kH;
    for (double v1 : {0.05, -0.2}) {
      Eigen::Vector2d a;
      const Eigen::Vector2d force = DragAt(node, Eigen::Vector2d::Zero(), &a);
      ASSERT_EQ(force.norm(), 0.0);
      const Eigen::Vector2d drag = DragAt(node, v1 * Eigen::Vector2d(std::cos(0.7), std::sin(0.7)), &a);
      const double r = Radius(node * kH);
      const Eigen::Vector2d expected = -0.5 * kWaterDensity * 2 * kPiTest * r * kTangentialDrag * v1 * std::abs(v1) *
                                       cell * Eigen::Vector2d(std::cos(0.7), std::sin(0.7));
      EXPECT_NEAR((drag - expected).norm(), 0.0, 1e-12 * expected.norm())
          << "node " << node << ", v1 = " << v1 << ": drag " << drag.transpose() << ", App. A " << expected.transpose()
          << " (ratio " << drag.norm() / expected.norm() << ")";
    }
  }
}

TEST(RodTerms, NormalDragIsAppendixAWithTheTableOneCoefficient) {
  const Eigen::Vector2d b(-std::sin(0.7), std::cos(0.7));
  for (int node : {3, 11, kElements}) {
    const double cell = node == kElements ? kH / 2 : kH;
    for (double v2 : {0.05, -0.2}) {
      Eigen::Vector2d a;
      const Eigen::Vector2d drag = DragAt(node, v2 * b, &a);
      const double r = Radius(node * kH);
      const Eigen::Vector2d expected = -0.5 * kWaterDensity * 2 * r * kNormalDrag * v2 * std::abs(v2) * cell * b;
      EXPECT_NEAR((drag - expected).norm(), 0.0, 1e-12 * expected.norm())
          << "node " << node << ", v2 = " << v2 << ": drag " << drag.transpose() << ", App. A " << expected.transpose()
          << " (ratio " << drag.norm() / expected.norm() << ")";
    }
  }
}

// A velocity with both components: the drags add, each along its own axis.
TEST(RodTerms, ObliqueDragIsTheSumOfItsTangentialAndNormalParts) {
  const Eigen::Vector2d a(std::cos(0.7), std::sin(0.7)), b(-std::sin(0.7), std::cos(0.7));
  const int node = 8;
  const double v1 = 0.12, v2 = -0.07, r = Radius(node * kH);
  Eigen::Vector2d tangent;
  const Eigen::Vector2d drag = DragAt(node, v1 * a + v2 * b, &tangent);
  EXPECT_NEAR((tangent - a).norm(), 0.0, 1e-15);
  const Eigen::Vector2d expected =
      -0.5 * kWaterDensity * kH *
      (2 * kPiTest * r * kTangentialDrag * v1 * std::abs(v1) * a + 2 * r * kNormalDrag * v2 * std::abs(v2) * b);
  EXPECT_NEAR((drag - expected).norm(), 0.0, 1e-12 * expected.norm())
      << drag.transpose() << " vs " << expected.transpose();
}

// eqs. (5)-(7) on a straight arm along e1 with the target at (0.1, 0.05) m:
// s_bar = 0.1 m, sin(alpha_i) = 0.05 / |rho_i| (the target to the left of
// every tangent), mu = mu_tilde EI(s) times the smoothed indicator (quintic
// smootherstep over the indicator width), u = -mu sin(alpha); the couple at
// each couple point is u there (no curvature), the torque its difference.
double Smootherstep(double s, double s_bar, double width) {
  const double x = std::clamp((s_bar + width / 2 - s) / width, 0.0, 1.0);
  return x * x * x * (10 - 15 * x + 6 * x * x);
}

TEST(RodTerms, ControlCoupleIsMinusGainTimesSineOfTheBearing) {
  Scenario scenario = Arm();
  scenario.control = ControlParameters{};
  scenario.control->mu_tilde_per_m = 30;
  scenario.control->indicator_width_m = 0.02;
  scenario.target = TargetParameters{};
  scenario.target->position_m = Eigen::Vector2d(0.1, 0.05);
  const Evaluation e = EvaluateAt(scenario, Eigen::VectorXd::Zero(kElements), Eigen::VectorXd::Zero(kElements));
  EXPECT_NEAR(e.eval.s_bar_m, 0.1, 1e-15);
  Eigen::VectorXd u(kElements + 1);
  for (int i = 0; i <= kElements; ++i) {
    const double s = i * kH;
    const double sin_alpha = 0.05 / std::hypot(0.1 - s, 0.05);
    EXPECT_NEAR(e.eval.sin_alpha[i], sin_alpha, 1e-14) << "node " << i;
    u[i] = -30 * BendingStiffness(s) * Smootherstep(s, 0.1, 0.02) * sin_alpha;
    EXPECT_NEAR(e.eval.u_n_m[i], u[i], 1e-12 * std::abs(u[0])) << "node " << i << " (s = " << s << ")";
  }
  // Passive beyond s_bar + width / 2, fully active below s_bar - width / 2.
  EXPECT_EQ(e.eval.u_n_m[12], 0.0);
  EXPECT_LT(e.eval.u_n_m[8], 0.0);
  for (int k = 0; k < kElements; ++k) EXPECT_NEAR(e.eval.couple_n_m[k], u[k], 1e-12 * std::abs(u[0])) << k;
  for (int j = 0; j < kElements; ++j) {
    const double expected = (j + 1 < kElements ? u[j + 1] : 0.0) - u[j];
    EXPECT_NEAR(e.eval.torque_n_m[j], expected, 1e-12 * std::abs(u[0])) << "element " << j;
  }
}

// A bearing on the other side and one on the same line: the sign follows
// the side the target is on, and no couple without a bearing.
TEST(RodTerms, ControlCoupleFollowsTheSideOfTheTarget) {
  const Eigen::Vector2d a(std::cos(0.4), std::sin(0.4));
  const Bearing right = BearingTo(a, Eigen::Vector2d::Zero(), Eigen::Vector2d(1, -0.3));
  EXPECT_NEAR(right.sin_alpha, (a.x() * -0.3 - a.y() * 1) / std::hypot(1, 0.3), 1e-15);
  const Bearing ahead = BearingTo(a, Eigen::Vector2d::Zero(), 2 * a);
  EXPECT_NEAR(ahead.sin_alpha, 0.0, 1e-15);
  EXPECT_NEAR(ahead.cos_alpha, 1.0, 1e-15);
}

// -dF/dv, the damping and drag Jacobian of every node the integrator's
// matrix carries, against central differences of the node force in the
// node's velocity (the tangent held, as the force's own velocity argument).
TEST(RodTerms, NodeDampingJacobianIsTheDerivativeOfDampingAndDrag) {
  Scenario scenario = Arm();
  scenario.fluid = FluidParameters{};
  const Eigen::VectorXd q = BentAngles();
  Eigen::VectorXd v(kElements);
  for (int j = 0; j < kElements; ++j) v[j] = 0.8 * std::sin(0.5 * j + 0.2);
  Evaluation e = EvaluateAt(scenario, q, v);
  const double step = 1e-7;
  for (int i = 1; i <= kElements; ++i) {
    const Eigen::Matrix2d jacobian = e.eval.node_damping_jacobian[i];
    const Eigen::Vector2d velocity = e.eval.velocity_m_per_s.col(i);
    Eigen::Matrix2d numeric;
    for (int c = 0; c < 2; ++c) {
      Evaluation plus = e, minus = e;
      plus.eval.velocity_m_per_s(c, i) += step;
      minus.eval.velocity_m_per_s(c, i) -= step;
      ComputeForces(plus.model, v, &plus.eval);
      ComputeForces(minus.model, v, &minus.eval);
      numeric.col(c) = -(plus.eval.node_force_n.col(i) - minus.eval.node_force_n.col(i)) / (2 * step);
    }
    EXPECT_LT((jacobian - numeric).norm(), 1e-6 * numeric.norm())
        << "node " << i << " at velocity " << velocity.transpose() << "\nJacobian\n"
        << jacobian << "\ncentral differences\n"
        << numeric;
    EXPECT_EQ(e.eval.node_stiffness_jacobian[i], Eigen::Matrix2d::Zero()) << "no position dependence without contact";
  }
}

// The penalty contact of a disc against one segment: its force k depth
// along the outward normal, shared by the segment's nodes in proportion to
// the foot's position, and its stiffness and damping Jacobians the
// derivatives for a common move of the two nodes along the normal.
TEST(RodTerms, ContactForceAndItsJacobiansAgainstCentralDifferences) {
  Scenario scenario = Arm();
  scenario.rod.damping = 0;
  const double depth = 2e-4;
  const int segment = 6;  // nodes 6 and 7, the foot 30 % along.
  const double s_foot = (segment + 0.3) * kH;
  const double radius = 0.002;
  Obstacle disc;
  disc.radius_m = radius;
  disc.center_m = Eigen::Vector2d(s_foot, -(radius + Radius(s_foot) - depth));
  scenario.obstacles = {disc};
  Evaluation e{RodModel::FromScenario(scenario), {}};
  e.model.contact_stiffness_n_per_m = 50;
  e.model.contact_damping_ratio = 1;
  e.eval.Resize(kElements);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(kElements);
  Evaluate(e.model, e.model.BaseAt(0.0), zero, zero, 0.0, &e.eval);
  ASSERT_EQ(e.eval.active_contacts, 1);
  const Eigen::Vector2d normal(0, 1);
  const double share[2] = {0.7, 0.3};
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector2d expected = share[side] * 50 * depth * normal;
    EXPECT_NEAR((e.eval.node_force_n.col(segment + side) - expected).norm(), 0.0, 1e-9 * expected.norm())
        << "node " << segment + side;
  }
  const double step = 1e-8;
  auto moved = [&](double dy, double dvy) {
    Evaluation m = e;
    for (int i = 0; i <= kElements; ++i) {
      m.eval.position_m(1, i) += dy;
      m.eval.velocity_m_per_s(1, i) += dvy;
    }
    ComputeForces(m.model, zero, &m.eval);
    return m;
  };
  const Evaluation up = moved(step, 0), down = moved(-step, 0);
  const Evaluation faster = moved(0, step), slower = moved(0, -step);
  for (int i : {segment, segment + 1}) {
    const Eigen::Vector2d stiffness = -(up.eval.node_force_n.col(i) - down.eval.node_force_n.col(i)) / (2 * step);
    EXPECT_LT((e.eval.node_stiffness_jacobian[i] * normal - stiffness).norm(), 1e-6 * stiffness.norm())
        << "node " << i << ": " << (e.eval.node_stiffness_jacobian[i] * normal).transpose() << " vs "
        << stiffness.transpose();
    const Eigen::Vector2d damping = -(faster.eval.node_force_n.col(i) - slower.eval.node_force_n.col(i)) / (2 * step);
    EXPECT_LT((e.eval.node_damping_jacobian[i] * normal - damping).norm(), 1e-6 * damping.norm())
        << "node " << i << ": " << (e.eval.node_damping_jacobian[i] * normal).transpose() << " vs "
        << damping.transpose();
  }
}

// Over a short free motion of the passive arm in water (damping and drag),
// elastic + kinetic energy + the work the dissipative forces have done stays
// what the arm started with, to the integrator's accuracy: the forces are
// the energy's and the dissipation is what damping and drag take.
TEST(RodTerms, PowerBalanceOverAFreeMotion) {
  Scenario scenario = Arm();
  scenario.fluid = FluidParameters{};
  scenario.initial = testing::HairpinBend();
  const RodModel model = RodModel::FromScenario(scenario);
  const Eigen::VectorXd q0 = model.InitialAngles(scenario.initial);
  TrBdf2Integrator integrator(model, {.tolerance_m = 1e-9});
  ASSERT_TRUE(integrator.Initialize(0.0, q0, Eigen::VectorXd::Zero(kElements)));
  RodEval eval;
  eval.Resize(kElements);
  // Power taken by damping and drag at the integrator's state.
  auto state = [&](double* dissipation_w) {
    Evaluate(model, integrator.base(), integrator.q(), integrator.v(), integrator.t_s(), &eval);
    double power = 0;
    for (int i = 1; i <= kElements; ++i) power -= eval.node_force_n.col(i).dot(eval.velocity_m_per_s.col(i));
    for (int j = 0; j < kElements; ++j) power += model.element_damping_n_m_s[j] * integrator.v()[j] * integrator.v()[j];
    *dissipation_w = power;
    return ComputeEnergy(model, integrator.q(), integrator.v(), eval);
  };
  double power = 0;
  const RodEnergy initial = state(&power);
  ASSERT_GT(initial.elastic_j, 0);
  double dissipated = 0, max_error = 0, kinetic_peak = 0;
  const double dt = 2e-5;
  for (int step = 0; step < 2500; ++step) {
    const double before = power;
    ASSERT_EQ(integrator.Attempt(dt, false), StepStatus::kAccepted) << "step " << step;
    integrator.Commit();
    const RodEnergy energy = state(&power);
    dissipated += 0.5 * (before + power) * dt;
    kinetic_peak = std::max(kinetic_peak, energy.kinetic_j);
    max_error = std::max(max_error, std::abs(energy.Total() + dissipated - initial.Total()));
  }
  std::printf("initial %.4g J, dissipated %.4g J over 50 ms, kinetic peak %.4g J, worst balance error %.3g J\n",
              initial.Total(), dissipated, kinetic_peak, max_error);
  EXPECT_GT(dissipated, 0.1 * initial.Total()) << "the motion is not one the dissipation can be seen in";
  EXPECT_LT(max_error, 1e-6 * initial.Total()) << "elastic + kinetic energy + dissipated work drifted by " << max_error
                                               << " J from the initial " << initial.Total() << " J";
}

}  // namespace
}  // namespace octoarm::simulation
