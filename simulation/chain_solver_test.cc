// The O(n) chain recursion against a dense assembly of the same matrix, and
// the chain Jacobian against finite differences of the node positions.
#include "simulation/chain_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace octoarm::simulation {
namespace {

struct RandomChain {
  explicit RandomChain(int n, unsigned seed) : rng(seed) {
    std::uniform_real_distribution<double> angle(-3.0, 3.0), unit(0.0, 1.0);
    theta.resize(n);
    for (int j = 0; j < n; ++j) theta[j] = angle(rng);
    cos_theta = theta.array().cos();
    sin_theta = theta.array().sin();
    chain.cos_theta = &cos_theta;
    chain.sin_theta = &sin_theta;
    chain.h_m = 0.2 / n;
  }
  // Dense J: node i (rows 2i, 2i+1) from element j < i.
  Eigen::MatrixXd DenseJacobian() const {
    const int n = static_cast<int>(theta.size());
    Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(2 * (n + 1), n);
    for (int i = 1; i <= n; ++i)
      for (int j = 0; j < i; ++j) {
        jac(2 * i, j) = -chain.h_m * sin_theta[j];
        jac(2 * i + 1, j) = chain.h_m * cos_theta[j];
      }
    return jac;
  }
  std::mt19937 rng;
  Eigen::VectorXd theta, cos_theta, sin_theta;
  ChainGeometry chain;
};

// Node positions by cumulative sums, computed here independently.
Eigen::VectorXd Positions(const Eigen::VectorXd& theta, double h) {
  const int n = static_cast<int>(theta.size());
  Eigen::VectorXd r = Eigen::VectorXd::Zero(2 * (n + 1));
  for (int j = 0; j < n; ++j) {
    r[2 * (j + 1)] = r[2 * j] + h * std::cos(theta[j]);
    r[2 * (j + 1) + 1] = r[2 * j + 1] + h * std::sin(theta[j]);
  }
  return r;
}

TEST(ChainSolver, JacobianIsTheDerivativeOfNodePositions) {
  RandomChain c(12, 3);
  const Eigen::MatrixXd jac = c.DenseJacobian();
  const double eps = 1e-7;
  for (int j = 0; j < 12; ++j) {
    Eigen::VectorXd plus = c.theta, minus = c.theta;
    plus[j] += eps;
    minus[j] -= eps;
    const Eigen::VectorXd fd = (Positions(plus, c.chain.h_m) - Positions(minus, c.chain.h_m)) / (2 * eps);
    EXPECT_LT((fd - jac.col(j)).norm(), 1e-8) << "element " << j;
  }
  // The O(n) products agree with the dense matrix.
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(12, -1.0, 2.0);
  Eigen::Matrix2Xd y;
  ApplyJacobian(c.chain, w, &y);
  const Eigen::VectorXd dense = jac * w;
  for (int i = 0; i <= 12; ++i) EXPECT_NEAR((y.col(i) - dense.segment<2>(2 * i)).norm(), 0.0, 1e-14);
  Eigen::Matrix2Xd lambda = Eigen::Matrix2Xd::Random(2, 13);
  lambda.col(0).setZero();
  Eigen::VectorXd jt;
  ApplyJacobianTranspose(c.chain, lambda, &jt);
  const Eigen::VectorXd lambda_flat = Eigen::Map<const Eigen::VectorXd>(lambda.data(), 26);
  EXPECT_LT((jt - jac.transpose() * lambda_flat).norm(), 1e-14);
}

TEST(ChainSolver, SolveMatchesDenseFactorisation) {
  for (int n : {2, 3, 10, 57}) {
    RandomChain c(n, 7 + n);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Eigen::Matrix2d> weight(n + 1, Eigen::Matrix2d::Zero());
    Eigen::MatrixXd w_dense = Eigen::MatrixXd::Zero(2 * (n + 1), 2 * (n + 1));
    for (int i = 1; i <= n; ++i) {
      Eigen::Matrix2d b = Eigen::Matrix2d::Random();
      weight[i] = b * b.transpose() + 0.1 * Eigen::Matrix2d::Identity();  // SPD, anisotropic like drag.
      w_dense.block<2, 2>(2 * i, 2 * i) = weight[i];
    }
    Eigen::VectorXd diag(n), off(std::max(n - 1, 1));
    Eigen::MatrixXd t_dense = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j) {
      diag[j] = 2.5 + unit(c.rng);
      t_dense(j, j) = diag[j];
      if (j + 1 < n) {
        off[j] = -unit(c.rng);
        t_dense(j, j + 1) = t_dense(j + 1, j) = off[j];
      }
    }
    const Eigen::MatrixXd jac = c.DenseJacobian();
    const Eigen::MatrixXd a = jac.transpose() * w_dense * jac + t_dense;
    Eigen::Matrix2Xd node_rhs = Eigen::Matrix2Xd::Random(2, n + 1);
    node_rhs.col(0).setZero();
    const Eigen::VectorXd element_rhs = Eigen::VectorXd::Random(n);
    const Eigen::VectorXd rhs =
        jac.transpose() * Eigen::Map<const Eigen::VectorXd>(node_rhs.data(), 2 * (n + 1)) + element_rhs;
    const Eigen::VectorXd expected = a.ldlt().solve(rhs);
    ChainSolver solver;
    Eigen::VectorXd x;
    ASSERT_TRUE(solver.Solve(c.chain, weight, diag, off, node_rhs, element_rhs, &x));
    EXPECT_LT((x - expected).norm(), 1e-9 * (1.0 + expected.norm())) << "n = " << n;
    EXPECT_LT((a * x - rhs).norm(), 1e-9 * rhs.norm()) << "n = " << n;
  }
}

}  // namespace
}  // namespace octoarm::simulation
