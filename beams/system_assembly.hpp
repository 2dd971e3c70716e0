// The global residual vector and sparse tangent of one Newton iteration.
// Element kernels and contact formulations add dense blocks addressed by global
// DOF indices (model.hpp); the static solver reduces them to the free DOFs.
// Sign convention: residual = internal forces + contact forces − external loads.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Sparse>

namespace bc {

class SystemAssembly {
 public:
  explicit SystemAssembly(int dof_count);

  /// Zero the residual and drop all tangent entries (keeps the memory).
  void clear(bool with_tangent);
  bool with_tangent() const { return with_tangent_; }
  int dof_count() const { return static_cast<int>(residual_.size()); }

  /// Add a residual block r and (if assembling the tangent) a tangent block K
  /// at the global DOFs `dofs`. Sizes: r has dofs.size() rows, K is square.
  /// Every entry of K is kept (zeros too), so the sequence of tangent entries
  /// depends only on which blocks are added, not on the state: the solver reuses
  /// the sparsity pattern while that sequence is unchanged.
  void add(std::span<const int> dofs, const Eigen::Ref<const Eigen::VectorXd>& r,
           const Eigen::Ref<const Eigen::MatrixXd>& k);
  void add_residual(std::span<const int> dofs, const Eigen::Ref<const Eigen::VectorXd>& r);

  Eigen::VectorXd& residual() { return residual_; }
  const Eigen::VectorXd& residual() const { return residual_; }
  /// The assembled tangent (duplicates summed).
  Eigen::SparseMatrix<double> tangent() const;
  const std::vector<Eigen::Triplet<double>>& triplets() const { return triplets_; }

 private:
  Eigen::VectorXd residual_;
  std::vector<Eigen::Triplet<double>> triplets_;
  bool with_tangent_ = true;
};

}  // namespace bc
