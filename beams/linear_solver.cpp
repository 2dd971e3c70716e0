#include "beams/linear_solver.hpp"

#include <cholmod.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <vector>

namespace bc {

std::optional<LinearOrdering> linear_ordering_from_name(std::string_view name) {
  if (name == "auto") return LinearOrdering::automatic;
  if (name == "amd") return LinearOrdering::amd;
  if (name == "metis") return LinearOrdering::metis;
  if (name == "nesdis") return LinearOrdering::nesdis;
  return std::nullopt;
}

const char* linear_ordering_name(LinearOrdering ordering) {
  switch (ordering) {
    case LinearOrdering::automatic: return "auto";
    case LinearOrdering::amd: return "amd";
    case LinearOrdering::metis: return "metis";
    case LinearOrdering::nesdis: return "nesdis";
  }
  return "auto";
}

namespace {

const char* cholmod_ordering_name(int ordering) {
  switch (ordering) {
    case CHOLMOD_NATURAL: return "natural";
    case CHOLMOD_GIVEN: return "given";
    case CHOLMOD_AMD: return "amd";
    case CHOLMOD_METIS: return "metis";
    case CHOLMOD_NESDIS: return "nesdis";
    case CHOLMOD_COLAMD: return "colamd";
    case CHOLMOD_POSTORDERED: return "postordered";
    default: return "unknown";
  }
}

// CHOLMOD's view of a compressed column matrix of which the lower triangle is
// read (stype −1); no copy.
cholmod_sparse lower_view(const Eigen::SparseMatrix<double>& matrix) {
  cholmod_sparse a{};
  a.nrow = static_cast<std::size_t>(matrix.rows());
  a.ncol = static_cast<std::size_t>(matrix.cols());
  a.nzmax = static_cast<std::size_t>(matrix.nonZeros());
  a.p = const_cast<int*>(matrix.outerIndexPtr());
  a.i = const_cast<int*>(matrix.innerIndexPtr());
  a.nz = nullptr;
  a.x = const_cast<double*>(matrix.valuePtr());
  a.z = nullptr;
  a.stype = -1;
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  return a;
}

// One CHOLMOD factorization: its common block (settings, workspace), the factor
// of the last analysed pattern and the solve's workspace, all kept between calls
// (a refactorization or solve of the same size allocates nothing).
class CholmodFactorization {
 public:
  CholmodFactorization(LinearOrdering ordering, bool supernodal) {
    cholmod_start(&common_);
    common_.final_asis = 1;  // keep the factor as computed (LDLᵀ simplicial, LLᵀ supernodal)
    common_.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    common_.print = 0;
    switch (ordering) {
      case LinearOrdering::automatic: break;  // nmethods = 0: CHOLMOD's default strategy
      case LinearOrdering::amd: use_only(CHOLMOD_AMD); break;
      case LinearOrdering::metis: use_only(CHOLMOD_METIS); break;
      case LinearOrdering::nesdis: use_only(CHOLMOD_NESDIS); break;
    }
  }
  ~CholmodFactorization() {
    if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
    if (x_ != nullptr) cholmod_free_dense(&x_, &common_);
    if (y_ != nullptr) cholmod_free_dense(&y_, &common_);
    if (e_ != nullptr) cholmod_free_dense(&e_, &common_);
    cholmod_finish(&common_);
  }
  CholmodFactorization(const CholmodFactorization&) = delete;
  CholmodFactorization& operator=(const CholmodFactorization&) = delete;

  bool analysed() const { return factor_ != nullptr; }
  void forget() {
    if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
  }

  bool analyse(const Eigen::SparseMatrix<double>& matrix, LinearSolverStatistics& statistics) {
    forget();
    cholmod_sparse a = lower_view(matrix);
    factor_ = cholmod_analyze(&a, &common_);
    if (factor_ == nullptr) return false;
    ++statistics.analyses;
    const int selected = std::clamp(common_.selected, 0, CHOLMOD_MAXMETHODS);
    statistics.ordering = cholmod_ordering_name(common_.method[selected].ordering);
    statistics.factor_nonzeros = common_.lnz;
    statistics.factor_flops = common_.fl;
    return true;
  }

  /// False if not positive definite (LLᵀ) or a zero pivot (LDLᵀ).
  bool factorize(const Eigen::SparseMatrix<double>& matrix) {
    cholmod_sparse a = lower_view(matrix);
    if (!cholmod_factorize(&a, factor_, &common_)) return false;
    return factor_->minor == factor_->n;
  }

  bool solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) {
    cholmod_dense b{};
    b.nrow = b.nzmax = b.d = static_cast<std::size_t>(rhs.size());
    b.ncol = 1;
    b.x = const_cast<double*>(rhs.data());
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_solve2(CHOLMOD_A, factor_, &b, nullptr, &x_, nullptr, &y_, &e_, &common_)) {
      return false;
    }
    solution.resize(rhs.size());
    const double* x = static_cast<const double*>(x_->x);
    std::copy(x, x + rhs.size(), solution.data());
    return true;
  }

 private:
  void use_only(int ordering) {
    common_.nmethods = 1;
    common_.method[0].ordering = ordering;
    common_.postorder = 1;
  }

  cholmod_common common_;
  cholmod_factor* factor_ = nullptr;
  cholmod_dense* x_ = nullptr;
  cholmod_dense* y_ = nullptr;
  cholmod_dense* e_ = nullptr;
};

}  // namespace

struct SymmetricLinearSolver::Impl {
  explicit Impl(LinearOrdering ordering)
      : ldlt(ordering, /*supernodal=*/false), llt(ordering, /*supernodal=*/true) {}

  CholmodFactorization ldlt;
  CholmodFactorization llt;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  Eigen::LDLT<Eigen::MatrixXd> dense;
  // The pattern the factorizations were analysed for: a version number given by
  // the caller, or a copy of the pattern when the caller gives none.
  std::optional<std::uint64_t> version;
  std::vector<int> outer, inner;
  bool ldlt_current = false;  // ldlt analysed for the current pattern
  bool llt_current = false;
  enum class Active { none, ldlt, llt, lu, dense } active = Active::none;

  bool same_pattern(const Eigen::SparseMatrix<double>& m) const {
    if (static_cast<std::size_t>(m.nonZeros()) != inner.size() ||
        static_cast<std::size_t>(m.outerSize() + 1) != outer.size()) {
      return false;
    }
    return std::equal(outer.begin(), outer.end(), m.outerIndexPtr()) &&
           std::equal(inner.begin(), inner.end(), m.innerIndexPtr());
  }
  void remember_pattern(const Eigen::SparseMatrix<double>& m) {
    outer.assign(m.outerIndexPtr(), m.outerIndexPtr() + m.outerSize() + 1);
    inner.assign(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
  }
};

SymmetricLinearSolver::SymmetricLinearSolver(int dense_limit)
    : SymmetricLinearSolver(LinearSolverSettings{.dense_limit = dense_limit}) {}

SymmetricLinearSolver::SymmetricLinearSolver(const LinearSolverSettings& settings)
    : impl_(std::make_unique<Impl>(settings.ordering)), settings_(settings) {}

SymmetricLinearSolver::~SymmetricLinearSolver() = default;

bool SymmetricLinearSolver::factorize(const Eigen::SparseMatrix<double>& matrix,
                                      std::optional<std::uint64_t> pattern_version) {
  Impl& s = *impl_;
  s.active = Impl::Active::none;
  if (matrix.rows() == 0) return true;
  ++statistics_.factorizations;
  if (matrix.rows() <= settings_.dense_limit) {
    // Eigen::LDLT reads the lower triangle only, as CHOLMOD does.
    s.dense.compute(Eigen::MatrixXd(matrix));
    if (s.dense.info() == Eigen::Success) {
      s.active = Impl::Active::dense;
      method_ = "dense_ldlt";
      return true;
    }
  }
  if (!matrix.isCompressed()) {
    Eigen::SparseMatrix<double> compressed = matrix;
    compressed.makeCompressed();
    return factorize(compressed, std::nullopt);
  }
  const bool same = pattern_version ? s.version == pattern_version
                                    : (!s.version && !s.inner.empty() && s.same_pattern(matrix));
  if (!same) {
    s.ldlt_current = s.llt_current = false;
    s.ldlt.forget();
    s.llt.forget();
    s.version = pattern_version;
    if (pattern_version) {
      s.outer.clear();
      s.inner.clear();
    } else {
      s.remember_pattern(matrix);
    }
  }
  if (settings_.supernodal_above > 0 && matrix.rows() >= settings_.supernodal_above) {
    if (!s.llt_current) s.llt_current = s.llt.analyse(matrix, statistics_);
    if (s.llt_current) {
      ++statistics_.supernodal_attempts;
      if (s.llt.factorize(matrix)) {
        s.active = Impl::Active::llt;
        method_ = "cholmod_supernodal_llt";
        return true;
      }
      ++statistics_.supernodal_failures;
    }
  }
  if (!s.ldlt_current) s.ldlt_current = s.ldlt.analyse(matrix, statistics_);
  if (s.ldlt_current && s.ldlt.factorize(matrix)) {
    s.active = Impl::Active::ldlt;
    method_ = "cholmod_ldlt";
    return true;
  }
  ++statistics_.lu_fallbacks;
  const Eigen::SparseMatrix<double> full = matrix.selfadjointView<Eigen::Lower>();
  s.lu.compute(full);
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
    case Impl::Active::ldlt:
      if (!s.ldlt.solve(rhs, solution)) return false;
      break;
    case Impl::Active::llt:
      if (!s.llt.solve(rhs, solution)) return false;
      break;
    case Impl::Active::lu: solution = s.lu.solve(rhs); break;
    case Impl::Active::none:
      if (rhs.size() != 0) return false;
      solution.resize(0);
      return true;
  }
  return solution.allFinite();
}

}  // namespace bc
