// Linear solve of the reduced (free-DOF) tangent system K Δ = −r of a Newton
// iteration. The tangent is symmetric (beam energy Hessian, symmetric penalty
// contact tangent, symmetrized moment load stiffness) but with contact and large
// rotations it can be indefinite, so the primary path is CHOLMOD's simplicial
// LDLᵀ (no definiteness required, fill-reducing ordering computed once per
// sparsity pattern and reused). If LDLᵀ meets a zero pivot the solve falls back
// to Eigen's sparse LU. Systems up to `dense_limit` unknowns may use a dense LDLᵀ
// with pivoting (Bunch–Kaufman style via Eigen::LDLT).
#pragma once

#include <memory>
#include <string>

#include <Eigen/Dense>
#include <Eigen/Sparse>

namespace bc {

class SymmetricLinearSolver {
 public:
  explicit SymmetricLinearSolver(int dense_limit = 0);
  ~SymmetricLinearSolver();
  SymmetricLinearSolver(const SymmetricLinearSolver&) = delete;
  SymmetricLinearSolver& operator=(const SymmetricLinearSolver&) = delete;

  /// Factorize K (full symmetric storage). Returns false if K is singular.
  bool factorize(const Eigen::SparseMatrix<double>& matrix);
  /// Solve K x = rhs with the last factorization; false on non-finite output.
  bool solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution);
  /// What the last factorization used ("cholmod_ldlt", "sparse_lu", "dense_ldlt").
  const std::string& method() const { return method_; }
  int pattern_analyses() const { return pattern_analyses_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int dense_limit_;
  std::string method_;
  int pattern_analyses_ = 0;
};

}  // namespace bc
