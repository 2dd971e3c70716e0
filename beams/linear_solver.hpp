// Linear solve of the reduced (free-DOF) tangent system K Δ = −r of a Newton
// iteration. The tangent is symmetric (beam energy Hessian, symmetric penalty
// contact tangent, symmetrized moment load stiffness) but with contact and large
// rotations it can be indefinite, so the primary path is CHOLMOD's simplicial
// LDLᵀ (no definiteness required, fill-reducing ordering computed once per
// sparsity pattern and reused). Above `supernodal_above` unknowns CHOLMOD's
// supernodal LLᵀ is tried first (BLAS-3 on dense fronts; it needs K positive
// definite, and a failed LLᵀ falls back to the simplicial LDLᵀ of the same K).
// If LDLᵀ meets a zero pivot the solve falls back to Eigen's sparse LU. Systems
// up to `dense_limit` unknowns may use a dense LDLᵀ with pivoting.
//
// Only the lower triangle of K is read (CHOLMOD's stype −1): the caller may store
// K in full or its lower triangle alone (ReducedTangent, system_assembly.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Dense>
#include <Eigen/Sparse>

namespace bc {

/// Fill-reducing ordering of the sparse factorization (CHOLMOD's `method[0].ordering`).
enum class LinearOrdering {
  automatic,  ///< CHOLMOD's default choice: AMD, and METIS as well when AMD's fill is poor
  amd,        ///< approximate minimum degree only
  metis,      ///< METIS nested dissection (METIS_NodeND on the pattern of K)
  nesdis,     ///< CHOLMOD's own nested dissection (METIS bisection + constrained AMD)
};

/// "auto", "amd", "metis", "nesdis"; std::nullopt for any other name.
std::optional<LinearOrdering> linear_ordering_from_name(std::string_view name);
const char* linear_ordering_name(LinearOrdering ordering);

struct LinearSolverSettings {
  LinearOrdering ordering = LinearOrdering::automatic;
  /// Supernodal LLᵀ (falling back to simplicial LDLᵀ) for systems of at least this
  /// many unknowns; 0: never.
  int supernodal_above = 0;
  /// Dense LDLᵀ for systems of at most this many unknowns; 0: never.
  int dense_limit = 0;
};

/// Counts over the life of a solver, and what the last analysis chose.
struct LinearSolverStatistics {
  int factorizations = 0;        ///< calls of factorize with a non-empty system
  int analyses = 0;              ///< symbolic analyses (one per new sparsity pattern and kind)
  int supernodal_attempts = 0;   ///< supernodal LLᵀ factorizations tried
  int supernodal_failures = 0;   ///< of these, not positive definite: fell back to LDLᵀ
  int lu_fallbacks = 0;          ///< LDLᵀ met a zero pivot: sparse LU used
  std::string ordering;          ///< ordering of the last analysis ("amd", "metis", ...)
  double factor_nonzeros = 0.0;  ///< nonzeros of L of the last analysis
  double factor_flops = 0.0;     ///< CHOLMOD's flop count of the last analysis
};

class SymmetricLinearSolver {
 public:
  explicit SymmetricLinearSolver(int dense_limit = 0);
  explicit SymmetricLinearSolver(const LinearSolverSettings& settings);
  ~SymmetricLinearSolver();
  SymmetricLinearSolver(const SymmetricLinearSolver&) = delete;
  SymmetricLinearSolver& operator=(const SymmetricLinearSolver&) = delete;

  /// Factorize K (compressed column storage; only its lower triangle is read).
  /// `pattern_version`: a number that changes whenever the sparsity pattern does
  /// (ReducedTangent::pattern_version); without it the pattern is compared with
  /// the last analysed one entry by entry. Returns false if K is singular.
  bool factorize(const Eigen::SparseMatrix<double>& matrix,
                 std::optional<std::uint64_t> pattern_version = std::nullopt);
  /// Solve K x = rhs with the last factorization; false on non-finite output.
  bool solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution);
  /// What the last factorization used ("cholmod_ldlt", "cholmod_supernodal_llt",
  /// "sparse_lu", "dense_ldlt").
  const std::string& method() const { return method_; }
  int pattern_analyses() const { return statistics_.analyses; }
  const LinearSolverStatistics& statistics() const { return statistics_; }
  const LinearSolverSettings& settings() const { return settings_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  LinearSolverSettings settings_;
  std::string method_;
  LinearSolverStatistics statistics_;
};

}  // namespace bc
