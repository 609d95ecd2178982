// The inverse of a tree's joint-space mass matrix, column by column, from the
// factorization M = L^T L whose L keeps the sparsity the branches give M (Featherstone,
// "Efficient factorization of the joint-space inertia matrix for branched kinematic
// trees", 2005): row i of L is nonzero only at i's ancestor dofs. For a humanoid this is a
// small fraction of a dense Cholesky, and a column of M^-1 costs a pass up one branch
// and one down the tree.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace cpgwalk::sim {

class TreeMassFactor {
 public:
  /// `dof_parent[i]` < i is dof i's parent dof (-1 at the root): a floating base's six
  /// dofs form a chain, then each joint hangs on its parent body's last dof.
  explicit TreeMassFactor(std::vector<int> dof_parent) : parent_(std::move(dof_parent)) {}

  /// Factors M (symmetric positive definite, zero wherever the tree says so). Returns
  /// false if M is not positive definite.
  bool compute(const Eigen::MatrixXd& mass);
  /// x = M^-1 e_dof.
  void solve_unit(int dof, Eigen::Ref<Eigen::VectorXd> x) const;

 private:
  std::vector<int> parent_;
  Eigen::MatrixXd l_;  // lower triangle: L
};

}  // namespace cpgwalk::sim
