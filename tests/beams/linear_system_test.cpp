// The reduced tangent's persistent pattern (beams/system_assembly.hpp,
// ReducedTangent) against Eigen's setFromTriplets, and the linear solver's
// orderings and factorizations (beams/linear_solver.hpp) against each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "beams/linear_solver.hpp"
#include "beams/system_assembly.hpp"

namespace bc {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// Dense symmetric blocks on overlapping DOF sets, as elements and contact pairs
// add them: a chain of 12-DOF blocks, plus blocks coupling distant DOFs.
Triplets blocks(int dofs, int couplings, unsigned seed, double shift) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::uniform_int_distribution<int> dof(0, dofs - 1);
  Triplets triplets;
  auto add_block = [&](const std::vector<int>& at) {
    Eigen::MatrixXd b(at.size(), at.size());
    for (Eigen::Index i = 0; i < b.rows(); ++i)
      for (Eigen::Index j = 0; j <= i; ++j) b(i, j) = b(j, i) = value(random);
    b.diagonal().array() += shift;
    for (std::size_t j = 0; j < at.size(); ++j)
      for (std::size_t i = 0; i < at.size(); ++i) triplets.emplace_back(at[i], at[j], b(i, j));
  };
  for (int start = 0; start + 12 <= dofs; start += 6) {
    std::vector<int> at(12);
    for (int k = 0; k < 12; ++k) at[k] = start + k;
    add_block(at);
  }
  for (int c = 0; c < couplings; ++c) {
    std::vector<int> at;
    while (at.size() < 6) {
      const int d = dof(random);
      if (std::find(at.begin(), at.end(), d) == at.end()) at.push_back(d);
    }
    add_block(at);
  }
  return triplets;
}

// Free-DOF map with every `every`-th DOF constrained.
std::vector<int> free_index(int dofs, int every, int& free_count) {
  std::vector<int> index(dofs, -1);
  free_count = 0;
  for (int d = 0; d < dofs; ++d) {
    if (d % every != 0) index[d] = free_count++;
  }
  return index;
}

Eigen::SparseMatrix<double> reference(const Triplets& triplets, const std::vector<int>& index,
                                      int free_count, bool lower_only) {
  Triplets reduced;
  for (const auto& t : triplets) {
    const int r = index[t.row()], c = index[t.col()];
    if (r >= 0 && c >= 0 && (!lower_only || r >= c)) reduced.emplace_back(r, c, t.value());
  }
  Eigen::SparseMatrix<double> m(free_count, free_count);
  m.setFromTriplets(reduced.begin(), reduced.end());
  m.makeCompressed();
  return m;
}

void expect_identical(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  ASSERT_EQ(a.nonZeros(), b.nonZeros());
  ASSERT_TRUE(a.isCompressed());
  for (Eigen::Index j = 0; j <= a.outerSize(); ++j) {
    ASSERT_EQ(a.outerIndexPtr()[j], b.outerIndexPtr()[j]) << "column start " << j;
  }
  for (Eigen::Index k = 0; k < a.nonZeros(); ++k) {
    ASSERT_EQ(a.innerIndexPtr()[k], b.innerIndexPtr()[k]) << "entry " << k;
    ASSERT_EQ(a.valuePtr()[k], b.valuePtr()[k]) << "entry " << k;  // bit for bit
  }
}

TEST(ReducedTangent, EqualsSetFromTripletsExactlyFullAndLower) {
  for (const bool lower : {false, true}) {
    const int dofs = 600;
    int free_count = 0;
    const std::vector<int> index = free_index(dofs, 7, free_count);
    const Triplets triplets = blocks(dofs, 80, 1u, 3.0);
    ReducedTangent tangent(lower);
    EXPECT_TRUE(tangent.assemble(triplets, index, free_count, 1));
    expect_identical(tangent.matrix(), reference(triplets, index, free_count, lower));
    EXPECT_EQ(tangent.pattern_version(), 1u);
  }
}

TEST(ReducedTangent, SamePatternScattersNewValuesWithoutRebuilding) {
  const int dofs = 400;
  int free_count = 0;
  const std::vector<int> index = free_index(dofs, 5, free_count);
  ReducedTangent tangent;
  ASSERT_TRUE(tangent.assemble(blocks(dofs, 40, 2u, 3.0), index, free_count, 1));
  const double* values = tangent.matrix().valuePtr();
  const int* inner = tangent.matrix().innerIndexPtr();
  // Same (row, column) sequence, other values (the seed of the coupling DOFs is
  // the same, the values differ through the shift): scattered into the same storage.
  Triplets next = blocks(dofs, 40, 2u, 3.0);
  for (auto& t : next) t = Eigen::Triplet<double>(t.row(), t.col(), 2.5 * t.value() - 0.25);
  EXPECT_FALSE(tangent.assemble(next, index, free_count, 1));
  EXPECT_EQ(tangent.pattern_version(), 1u);
  EXPECT_EQ(tangent.matrix().valuePtr(), values);
  EXPECT_EQ(tangent.matrix().innerIndexPtr(), inner);
  expect_identical(tangent.matrix(), reference(next, index, free_count, true));
}

TEST(ReducedTangent, NewPatternOrNewConstraintsRebuild) {
  const int dofs = 400;
  int free_count = 0;
  const std::vector<int> index = free_index(dofs, 5, free_count);
  ReducedTangent tangent;
  tangent.assemble(blocks(dofs, 40, 3u, 3.0), index, free_count, 1);
  const Triplets other = blocks(dofs, 41, 3u, 3.0);  // one more coupling block
  EXPECT_TRUE(tangent.assemble(other, index, free_count, 1));
  EXPECT_EQ(tangent.pattern_version(), 2u);
  expect_identical(tangent.matrix(), reference(other, index, free_count, true));
  int fewer = 0;
  const std::vector<int> index2 = free_index(dofs, 3, fewer);
  EXPECT_TRUE(tangent.assemble(other, index2, fewer, 2));
  EXPECT_EQ(tangent.pattern_version(), 3u);
  expect_identical(tangent.matrix(), reference(other, index2, fewer, true));
  // Triplets reordered: the same matrix, but the slots belong to the old order.
  Triplets reversed(other.rbegin(), other.rend());
  EXPECT_TRUE(tangent.assemble(reversed, index2, fewer, 2));
  EXPECT_EQ(tangent.pattern_version(), 4u);
  const Eigen::SparseMatrix<double> expected = reference(reversed, index2, fewer, true);
  EXPECT_TRUE(tangent.matrix().isApprox(expected, 1e-15));
}

// Every ordering and factorization solves K x = b to round-off: the solutions
// agree with each other and with a dense LDLᵀ to a relative 1e-10.
void expect_all_options_agree(double shift, bool expect_supernodal_failures) {
  const int dofs = 900;
  int free_count = 0;
  const std::vector<int> index = free_index(dofs, 11, free_count);
  ReducedTangent tangent;
  tangent.assemble(blocks(dofs, 150, 4u, shift), index, free_count, 1);
  const Eigen::SparseMatrix<double>& k = tangent.matrix();
  Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(free_count, -1.0, 2.0);
  const Eigen::SparseMatrix<double> full = k.selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd expected = Eigen::MatrixXd(full).ldlt().solve(rhs);
  const double scale = expected.norm();
  for (const LinearOrdering ordering : {LinearOrdering::automatic, LinearOrdering::amd,
                                        LinearOrdering::metis, LinearOrdering::nesdis}) {
    for (const int supernodal_above : {0, 1}) {
      SCOPED_TRACE(std::string(linear_ordering_name(ordering)) +
                   (supernodal_above ? " supernodal" : " simplicial"));
      SymmetricLinearSolver solver(
          LinearSolverSettings{.ordering = ordering, .supernodal_above = supernodal_above});
      for (int repeat = 0; repeat < 2; ++repeat) {  // refactorization of the same pattern
        ASSERT_TRUE(solver.factorize(k, tangent.pattern_version()));
        Eigen::VectorXd x;
        ASSERT_TRUE(solver.solve(rhs, x));
        EXPECT_LE((x - expected).norm(), 1e-10 * scale);
        EXPECT_LE((full * x - rhs).norm(), 1e-10 * rhs.norm());
      }
      const LinearSolverStatistics& stats = solver.statistics();
      EXPECT_EQ(stats.factorizations, 2);
      EXPECT_EQ(stats.lu_fallbacks, 0);
      if (supernodal_above) {
        EXPECT_EQ(stats.supernodal_attempts, 2);
        EXPECT_EQ(stats.supernodal_failures, expect_supernodal_failures ? 2 : 0);
        EXPECT_EQ(stats.analyses, expect_supernodal_failures ? 2 : 1);
        EXPECT_EQ(solver.method(),
                  expect_supernodal_failures ? "cholmod_ldlt" : "cholmod_supernodal_llt");
      } else {
        EXPECT_EQ(stats.supernodal_attempts, 0);
        EXPECT_EQ(stats.analyses, 1);
        EXPECT_EQ(solver.method(), "cholmod_ldlt");
      }
      if (ordering != LinearOrdering::automatic) {
        EXPECT_EQ(stats.ordering, linear_ordering_name(ordering));
      }
      EXPECT_GT(stats.factor_nonzeros, 0.0);
    }
  }
}

TEST(SymmetricLinearSolver, OrderingsAndFactorizationsAgreeOnPositiveDefinite) {
  expect_all_options_agree(/*shift=*/40.0, /*expect_supernodal_failures=*/false);
}

TEST(SymmetricLinearSolver, IndefiniteFallsBackFromSupernodalToLdlt) {
  expect_all_options_agree(/*shift=*/0.5, /*expect_supernodal_failures=*/true);
}

TEST(SymmetricLinearSolver, FullStorageReadsTheLowerTriangleAndComparesPatterns) {
  const int dofs = 300;
  int free_count = 0;
  const std::vector<int> index = free_index(dofs, 4, free_count);
  ReducedTangent lower(true), full(false);
  const Triplets triplets = blocks(dofs, 30, 5u, 30.0);
  lower.assemble(triplets, index, free_count, 1);
  full.assemble(triplets, index, free_count, 1);
  const Eigen::VectorXd rhs = Eigen::VectorXd::Ones(free_count);
  SymmetricLinearSolver a, b;
  Eigen::VectorXd xa, xb;
  ASSERT_TRUE(a.factorize(lower.matrix(), lower.pattern_version()) && a.solve(rhs, xa));
  ASSERT_TRUE(b.factorize(full.matrix()) && b.solve(rhs, xb));  // pattern compared entry-wise
  ASSERT_TRUE(b.factorize(full.matrix()) && b.solve(rhs, xb));
  EXPECT_EQ(b.pattern_analyses(), 1);
  EXPECT_EQ(xa, xb);  // CHOLMOD reads the same lower triangle: the same arithmetic
}

TEST(SymmetricLinearSolver, OrderingNames) {
  for (const LinearOrdering ordering : {LinearOrdering::automatic, LinearOrdering::amd,
                                        LinearOrdering::metis, LinearOrdering::nesdis}) {
    EXPECT_EQ(linear_ordering_from_name(linear_ordering_name(ordering)), ordering);
  }
  EXPECT_FALSE(linear_ordering_from_name("colamd").has_value());
}

}  // namespace
}  // namespace bc
