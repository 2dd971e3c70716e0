// The global residual vector and sparse tangent of one Newton iteration.
// Element kernels and contact formulations add dense blocks addressed by global
// DOF indices (model.hpp); the static solver reduces them to the free DOFs.
// Sign convention: residual = internal forces + contact forces − external loads.
#pragma once

#include <cstdint>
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

/// The tangent reduced to the free DOFs, in compressed column storage, kept
/// between Newton iterations. While the assembled entries come in the same
/// sequence of (row, column) as last time and the free DOFs are the same, the
/// values are scattered into the stored pattern through a slot per entry: no
/// allocation, no sort, no copy. Otherwise the pattern (sorted, duplicates
/// summed, the same matrix as Eigen's setFromTriplets gives) and the slot map are
/// rebuilt and pattern_version() changes. With `lower_only` the strict upper
/// triangle is left out (the linear solver reads the lower triangle only).
class ReducedTangent {
 public:
  explicit ReducedTangent(bool lower_only = true) : lower_only_(lower_only) {}

  /// free_index: global DOF → reduced index, −1 if constrained; free_count: the
  /// number of free DOFs; free_set_id: changes whenever free_index does (any id
  /// not used before; 0 forces a comparison-free rebuild). Returns true if the
  /// pattern was rebuilt.
  bool assemble(const std::vector<Eigen::Triplet<double>>& triplets,
                std::span<const int> free_index, int free_count, int free_set_id);

  const Eigen::SparseMatrix<double>& matrix() const { return matrix_; }
  /// Changes with every rebuild of the pattern (starts at 1 after the first).
  std::uint64_t pattern_version() const { return version_; }
  bool lower_only() const { return lower_only_; }

 private:
  void rebuild(const std::vector<Eigen::Triplet<double>>& triplets, std::span<const int> free_index,
               int free_count);

  bool lower_only_;
  Eigen::SparseMatrix<double> matrix_;
  std::vector<int> rows_, cols_;  // the (row, column) sequence the slots belong to
  std::vector<int> slots_;        // per assembled entry: index into the values, −1: dropped
  int free_set_id_ = 0;
  std::uint64_t version_ = 0;
};

}  // namespace bc
