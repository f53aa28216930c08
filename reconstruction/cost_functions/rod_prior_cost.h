#pragma once
// The rod's prior (elastic and smoothness terms, elastic_cost.h and
// smoothness_cost.h) gathered into one Ceres residual block over the base
// angle (block of size 1) and the N element angles (block of size N).
//
// Every term is linear in the angles, r_i = a_i . x with x = (base, theta),
// so the prior is the quadratic form 1/2 x^T A^T A x. The per-point
// functors stay the single source of the formulas: Finalize() evaluates
// each of them with ceres::Jet to get its row a_i, and factors
// A^T A = U^T U (Cholesky). The block's residuals are then U x: N + 1 rows
// with the same cost as the 2N rows of A, which halves the work of the
// dense normal equations. The form is singular along a rigid rotation of
// all angles; a relative 1e-12 on the diagonal makes it factorable without
// measurably penalising the absolute angle.

#include <ceres/cost_function.h>
#include <ceres/jet.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "reconstruction/cost_functions/elastic_cost.h"
#include "reconstruction/cost_functions/smoothness_cost.h"

namespace octoarm::reconstruction {

class RodPriorCost : public ceres::CostFunction {
 public:
  explicit RodPriorCost(int elements) : elements_(elements) {
    mutable_parameter_block_sizes()->push_back(1);
    mutable_parameter_block_sizes()->push_back(elements);
    set_num_residuals(elements + 1);
  }

  // Angle index -1 is the base angle, 0..N-1 the element angles.
  void AddElastic(const ElasticCost& term, int angle_a, int angle_b) { elastic_.push_back({term, {angle_a, angle_b}}); }
  void AddSmoothness(const SmoothnessCost& term, int angle_a, int angle_b, int angle_c) {
    smoothness_.push_back({term, {angle_a, angle_b, angle_c}});
  }

  // Calls add(i, j, a_i a_j) for every pair of coefficients of every term
  // (angle indices -1..N-1, both orders): the entries of A^T A.
  template <typename Add>
  void ForEachProduct(Add add) const {
    using Jet3 = ceres::Jet<double, 3>;
    auto accumulate = [&](const Jet3& r, const int* index, int count) {
      for (int i = 0; i < count; ++i) {
        for (int j = 0; j < count; ++j) add(index[i], index[j], r.v[i] * r.v[j]);
      }
    };
    auto seed = [](int slot) {
      Jet3 j(0.0);
      j.v[slot] = 1.0;
      return j;
    };
    for (const auto& [term, index] : elastic_) {
      const Jet3 a = seed(0), b = seed(1);
      Jet3 r;
      term(&a, &b, &r);
      accumulate(r, index.data(), 2);
    }
    for (const auto& [term, index] : smoothness_) {
      const Jet3 a = seed(0), b = seed(1), c = seed(2);
      Jet3 r;
      term(&a, &b, &c, &r);
      accumulate(r, index.data(), 3);
    }
  }

  // The ridge added to every diagonal entry of A^T A, given its largest.
  static double Ridge(double max_diagonal) {
    const double ridge = 1e-12 * max_diagonal;
    return ridge > 0 ? ridge : 1e-300;
  }

  // Builds U from the terms added; call after the last Add and before Evaluate.
  void Finalize() {
    const int size = elements_ + 1;
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(size, size);
    ForEachProduct([&](int i, int j, double v) { normal(i + 1, j + 1) += v; });
    normal.diagonal().array() += Ridge(normal.diagonal().maxCoeff());
    const Eigen::LLT<Eigen::MatrixXd> llt(normal);
    // A sum of squares fails to factor only when a term is not finite: a
    // negative or non-finite EI or chi_u under the square root.
    if (llt.info() != Eigen::Success) {
      throw InputError("reconstruction",
                       "the rod prior does not factor (bending stiffness or chi_u negative or not finite)");
    }
    factor_ = llt.matrixU();
  }

  // The residuals U x measure the departure from these angles (base, then
  // the N elements; empty: zero), a rest shape.
  void SetRest(const std::vector<double>& rest_angles_rad) {
    if (!rest_angles_rad.empty() && static_cast<int>(rest_angles_rad.size()) != elements_ + 1) {
      throw InputError("reconstruction", "the rest shape needs " + std::to_string(elements_ + 1) + " angles, got " +
                                             std::to_string(rest_angles_rad.size()));
    }
    rest_ = rest_angles_rad;
  }

  // The angles whose residuals are `white` (N + 1 of them): U^-1 white,
  // less the rigid rotation the prior does not see (the mean angle). With
  // white drawn from N(0, tau^2 I) they are a draw from the prior at
  // temperature tau^2 (density exp(-J_prior / tau^2)); call after Finalize.
  Eigen::VectorXd AnglesOfResiduals(const Eigen::VectorXd& white) const {
    Eigen::VectorXd x = factor_.triangularView<Eigen::Upper>().solve(white);
    x.array() -= x.mean();
    return x;
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int size = elements_ + 1;
    Eigen::VectorXd x(size);
    x(0) = parameters[0][0];
    x.tail(elements_) = Eigen::Map<const Eigen::VectorXd>(parameters[1], elements_);
    if (!rest_.empty()) x -= Eigen::Map<const Eigen::VectorXd>(rest_.data(), size);
    Eigen::Map<Eigen::VectorXd>(residuals, size).noalias() = factor_.triangularView<Eigen::Upper>() * x;
    if (jacobians == nullptr) return true;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    if (jacobians[0] != nullptr) Eigen::Map<Eigen::VectorXd>(jacobians[0], size) = factor_.col(0);
    if (jacobians[1] != nullptr) Eigen::Map<RowMajor>(jacobians[1], size, elements_) = factor_.rightCols(elements_);
    return true;
  }

 private:
  const int elements_;
  std::vector<std::pair<ElasticCost, std::array<int, 2>>> elastic_;
  std::vector<std::pair<SmoothnessCost, std::array<int, 3>>> smoothness_;
  Eigen::MatrixXd factor_;  // U, (N + 1) x (N + 1) upper triangular.
  std::vector<double> rest_;
};

}  // namespace octoarm::reconstruction
