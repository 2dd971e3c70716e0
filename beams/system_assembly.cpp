#include "beams/system_assembly.hpp"

namespace bc {

SystemAssembly::SystemAssembly(int dof_count) : residual_(Eigen::VectorXd::Zero(dof_count)) {}

void SystemAssembly::clear(bool with_tangent) {
  residual_.setZero();
  triplets_.clear();
  with_tangent_ = with_tangent;
}

void SystemAssembly::add_residual(std::span<const int> dofs,
                                  const Eigen::Ref<const Eigen::VectorXd>& r) {
  for (std::size_t i = 0; i < dofs.size(); ++i)
    residual_[dofs[i]] += r[static_cast<Eigen::Index>(i)];
}

void SystemAssembly::add(std::span<const int> dofs, const Eigen::Ref<const Eigen::VectorXd>& r,
                         const Eigen::Ref<const Eigen::MatrixXd>& k) {
  add_residual(dofs, r);
  if (!with_tangent_) return;
  const Eigen::Index size = static_cast<Eigen::Index>(dofs.size());
  for (Eigen::Index j = 0; j < size; ++j) {
    for (Eigen::Index i = 0; i < size; ++i) {
      triplets_.emplace_back(dofs[i], dofs[j], k(i, j));
    }
  }
}

Eigen::SparseMatrix<double> SystemAssembly::tangent() const {
  Eigen::SparseMatrix<double> matrix(dof_count(), dof_count());
  matrix.setFromTriplets(triplets_.begin(), triplets_.end());
  return matrix;
}

}  // namespace bc
