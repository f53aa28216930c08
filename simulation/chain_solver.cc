#include "simulation/chain_solver.h"

#include <cmath>

namespace octoarm::simulation {

void ApplyJacobian(const ChainGeometry& chain, const Eigen::VectorXd& w, Eigen::Matrix2Xd* y) {
  const int n = chain.n();
  const double h = chain.h_m;
  const Eigen::VectorXd& c = *chain.cos_theta;
  const Eigen::VectorXd& s = *chain.sin_theta;
  y->resize(2, n + 1);
  double yx = 0.0, yy = 0.0;
  (*y)(0, 0) = 0.0;
  (*y)(1, 0) = 0.0;
  for (int j = 0; j < n; ++j) {
    yx -= h * s[j] * w[j];
    yy += h * c[j] * w[j];
    (*y)(0, j + 1) = yx;
    (*y)(1, j + 1) = yy;
  }
}

void ApplyJacobianTranspose(const ChainGeometry& chain, const Eigen::Matrix2Xd& lambda, Eigen::VectorXd* out) {
  const int n = chain.n();
  const double h = chain.h_m;
  const Eigen::VectorXd& c = *chain.cos_theta;
  const Eigen::VectorXd& s = *chain.sin_theta;
  out->resize(n);
  // f_j = sum over the nodes distal to element j.
  double fx = 0.0, fy = 0.0;
  for (int j = n - 1; j >= 0; --j) {
    fx += lambda(0, j + 1);
    fy += lambda(1, j + 1);
    (*out)[j] = h * (-s[j] * fx + c[j] * fy);
  }
}

bool ChainSolver::Solve(const ChainGeometry& chain, const std::vector<Eigen::Matrix2d>& node_weight,
                        const Eigen::VectorXd& t_diagonal, const Eigen::VectorXd& t_off_diagonal,
                        const Eigen::Matrix2Xd& node_rhs, const Eigen::VectorXd& element_rhs, Eigen::VectorXd* x) {
  const int n = chain.n();
  const double h = chain.h_m;
  const Eigen::VectorXd& cs = *chain.cos_theta;
  const Eigen::VectorXd& sn = *chain.sin_theta;
  alpha_.resize(2, n);
  beta_.resize(n);
  gamma_.resize(n);

  // Backward sweep. Invariant at element j: f_j = P y_{j+1} + q x_j + c, and
  // x_{j+1} = alpha_{j+1} . y_{j+1} + beta_{j+1} x_j + gamma_{j+1}.
  Eigen::Matrix2d p = node_weight[n];
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  Eigen::Vector2d c = -node_rhs.col(n);
  for (int j = n - 1; j >= 0; --j) {
    const Eigen::Vector2d hb(-h * sn[j], h * cs[j]);
    const Eigen::Vector2d p_hb = p * hb;
    const double upper = j + 1 < n ? t_off_diagonal[j] : 0.0;
    const double lower = j > 0 ? t_off_diagonal[j - 1] : 0.0;
    double pivot = hb.dot(p_hb) + hb.dot(q) + t_diagonal[j];
    Eigen::Vector2d a = p.transpose() * hb;
    double g = element_rhs[j] - hb.dot(c);
    if (upper != 0.0) {
      pivot += upper * (alpha_.col(j + 1).dot(hb) + beta_[j + 1]);
      a += upper * alpha_.col(j + 1);
      g -= upper * gamma_[j + 1];
    }
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
    alpha_.col(j) = -a / pivot;
    beta_[j] = -lower / pivot;
    gamma_[j] = g / pivot;
    if (j > 0) {
      // Fold element j and node j into the relation for f_{j-1}.
      const Eigen::Vector2d gj = p_hb + q;
      p += node_weight[j] + gj * alpha_.col(j).transpose();
      q = gj * beta_[j];
      c += -node_rhs.col(j) + gj * gamma_[j];
    }
  }

  // Forward sweep from the clamp, y_0 = 0.
  x->resize(n);
  Eigen::Vector2d y = Eigen::Vector2d::Zero();
  double x_prev = 0.0;
  for (int j = 0; j < n; ++j) {
    const double xj = alpha_.col(j).dot(y) + beta_[j] * x_prev + gamma_[j];
    (*x)[j] = xj;
    y += Eigen::Vector2d(-h * sn[j], h * cs[j]) * xj;
    x_prev = xj;
  }
  return true;
}

}  // namespace octoarm::simulation
