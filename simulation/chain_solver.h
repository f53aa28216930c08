#pragma once
// O(n) linear algebra of the reduced-coordinate chain.
//
// With element angles theta_j as coordinates, the node velocities are
// y = J w, y_{i+1} = y_i + h b_j w_j (b_j the element normal), and every
// matrix the integrator needs has the form
//     A = J^T W J + T
// with W block-diagonal over the nodes (2 x 2 per node: mass, damping, drag
// and contact Jacobians) and T tridiagonal over the elements (rotational
// inertia and damping, bending stiffness). A is dense, but A x = J^T F + G
// is the discrete two-point boundary-value problem
//     h b_j . f_j + (T x)_j = G_j,   f_j = sum_{i > j} (W_i y_i - F_i),
// which a backward sweep from the free tip (an articulated-body-like Riccati
// recursion carrying f_j = P_j y_{j+1} + q_j x_j + c_j) and a forward sweep
// from the clamp solve exactly in O(n).

#include <Eigen/Core>
#include <vector>

namespace octoarm::simulation {

// The chain's geometry for the products and solves: element angles through
// their cosines and sines, and the element length.
struct ChainGeometry {
  const Eigen::VectorXd* cos_theta = nullptr;
  const Eigen::VectorXd* sin_theta = nullptr;
  double h_m = 0.0;
  int n() const { return static_cast<int>(cos_theta->size()); }
};

// y = J w: node values (2 x (n+1), node 0 zero) from element rates (n).
void ApplyJacobian(const ChainGeometry& chain, const Eigen::VectorXd& w, Eigen::Matrix2Xd* y);
// out = J^T lambda: element values (n) from node values (2 x (n+1); node 0 ignored).
void ApplyJacobianTranspose(const ChainGeometry& chain, const Eigen::Matrix2Xd& lambda, Eigen::VectorXd* out);

// Solves (J^T W J + T) x = J^T F + G in O(n). `node_weight` has n + 1
// entries (entry 0 unused); T is given by its diagonal (n) and symmetric
// off-diagonal T_{j,j+1} (n - 1). The scratch vectors are resized on first
// use. Returns false if a pivot is not positive-finite (A not positive
// definite), leaving x unspecified.
class ChainSolver {
 public:
  bool Solve(const ChainGeometry& chain, const std::vector<Eigen::Matrix2d>& node_weight,
             const Eigen::VectorXd& t_diagonal, const Eigen::VectorXd& t_off_diagonal, const Eigen::Matrix2Xd& node_rhs,
             const Eigen::VectorXd& element_rhs, Eigen::VectorXd* x);

 private:
  Eigen::Matrix2Xd alpha_;
  Eigen::VectorXd beta_, gamma_;
};

}  // namespace octoarm::simulation
