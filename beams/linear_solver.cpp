#include "beams/linear_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseLU>
#include <vector>

namespace bc {

struct SymmetricLinearSolver::Impl {
  Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  Eigen::LDLT<Eigen::MatrixXd> dense;
  std::vector<int> outer, inner;  // sparsity pattern of the last analysis
  bool analysed = false;
  enum class Active { none, ldlt, lu, dense } active = Active::none;

  bool same_pattern(const Eigen::SparseMatrix<double>& m) const {
    if (!analysed || static_cast<std::size_t>(m.nonZeros()) != inner.size() ||
        static_cast<std::size_t>(m.outerSize() + 1) != outer.size()) {
      return false;
    }
    for (Eigen::Index j = 0; j <= m.outerSize(); ++j) {
      if (m.outerIndexPtr()[j] != outer[j]) return false;
    }
    for (Eigen::Index k = 0; k < m.nonZeros(); ++k) {
      if (m.innerIndexPtr()[k] != inner[k]) return false;
    }
    return true;
  }
  void remember_pattern(const Eigen::SparseMatrix<double>& m) {
    outer.assign(m.outerIndexPtr(), m.outerIndexPtr() + m.outerSize() + 1);
    inner.assign(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
    analysed = true;
  }
};

SymmetricLinearSolver::SymmetricLinearSolver(int dense_limit)
    : impl_(std::make_unique<Impl>()), dense_limit_(dense_limit) {}

SymmetricLinearSolver::~SymmetricLinearSolver() = default;

bool SymmetricLinearSolver::factorize(const Eigen::SparseMatrix<double>& matrix) {
  Impl& s = *impl_;
  s.active = Impl::Active::none;
  if (matrix.rows() == 0) return true;
  if (matrix.rows() <= dense_limit_) {
    s.dense.compute(Eigen::MatrixXd(matrix));
    if (s.dense.info() == Eigen::Success) {
      s.active = Impl::Active::dense;
      method_ = "dense_ldlt";
      return true;
    }
  }
  Eigen::SparseMatrix<double> compressed = matrix;
  compressed.makeCompressed();
  if (!s.same_pattern(compressed)) {
    s.ldlt.analyzePattern(compressed);
    s.remember_pattern(compressed);
    ++pattern_analyses_;
  }
  s.ldlt.factorize(compressed);
  if (s.ldlt.info() == Eigen::Success) {
    s.active = Impl::Active::ldlt;
    method_ = "cholmod_ldlt";
    return true;
  }
  s.lu.compute(compressed);
  if (s.lu.info() == Eigen::Success) {
    s.active = Impl::Active::lu;
    method_ = "sparse_lu";
    return true;
  }
  return false;
}

bool SymmetricLinearSolver::solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) {
  Impl& s = *impl_;
  switch (s.active) {
    case Impl::Active::dense: solution = s.dense.solve(rhs); break;
    case Impl::Active::ldlt: solution = s.ldlt.solve(rhs); break;
    case Impl::Active::lu: solution = s.lu.solve(rhs); break;
    case Impl::Active::none:
      if (rhs.size() != 0) return false;
      solution.resize(0);
      return true;
  }
  return solution.allFinite();
}

}  // namespace bc
