#include "tree_mass_factor.h"

#include <cmath>

namespace cpgwalk::sim {

bool TreeMassFactor::compute(const Eigen::MatrixXd& mass) {
  l_ = mass;
  const int n = static_cast<int>(parent_.size());
  // From the leaves up: dof k's row is final once its descendants have been folded in.
  for (int k = n - 1; k >= 0; --k) {
    if (!(l_(k, k) > 0.0)) return false;
    l_(k, k) = std::sqrt(l_(k, k));
    for (int i = parent_[k]; i >= 0; i = parent_[i]) l_(k, i) /= l_(k, k);
    for (int i = parent_[k]; i >= 0; i = parent_[i]) {
      for (int j = i; j >= 0; j = parent_[j]) l_(i, j) -= l_(k, i) * l_(k, j);
    }
  }
  return true;
}

void TreeMassFactor::solve_unit(int dof, Eigen::Ref<Eigen::VectorXd> x) const {
  const int n = static_cast<int>(parent_.size());
  // L^T y = e_dof: y is nonzero only on the dof's branch to the root.
  x.setZero();
  x[dof] = 1.0;
  for (int i = dof; i >= 0; i = parent_[i]) {
    x[i] /= l_(i, i);
    for (int j = parent_[i]; j >= 0; j = parent_[j]) x[j] -= l_(i, j) * x[i];
  }
  // L x = y, from the root down.
  for (int i = 0; i < n; ++i) {
    for (int j = parent_[i]; j >= 0; j = parent_[j]) x[i] -= l_(i, j) * x[j];
    x[i] /= l_(i, i);
  }
}

}  // namespace cpgwalk::sim
