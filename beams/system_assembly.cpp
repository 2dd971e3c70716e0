#include "beams/system_assembly.hpp"

#include <algorithm>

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

bool ReducedTangent::assemble(const std::vector<Eigen::Triplet<double>>& triplets,
                              std::span<const int> free_index, int free_count, int free_set_id) {
  bool same = version_ != 0 && free_set_id != 0 && free_set_id == free_set_id_ &&
              matrix_.rows() == free_count && triplets.size() == rows_.size();
  for (std::size_t k = 0; same && k < triplets.size(); ++k) {
    same = triplets[k].row() == rows_[k] && triplets[k].col() == cols_[k];
  }
  if (!same) {
    rebuild(triplets, free_index, free_count);
    free_set_id_ = free_set_id;
  }
  // Duplicates are summed in the order of the triplets, as setFromTriplets does
  // (0 + v1 + v2 + … equals v1 + v2 + … exactly).
  double* values = matrix_.valuePtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  for (std::size_t k = 0; k < triplets.size(); ++k) {
    if (slots_[k] >= 0) values[slots_[k]] += triplets[k].value();
  }
  return !same;
}

void ReducedTangent::rebuild(const std::vector<Eigen::Triplet<double>>& triplets,
                             std::span<const int> free_index, int free_count) {
  const std::size_t count = triplets.size();
  rows_.resize(count);
  cols_.resize(count);
  slots_.resize(count);
  // Column counts of the kept entries (duplicates included), then their rows
  // bucketed by column, then each column sorted and made unique in place.
  std::vector<int> start(static_cast<std::size_t>(free_count) + 1, 0);
  for (std::size_t k = 0; k < count; ++k) {
    rows_[k] = triplets[k].row();
    cols_[k] = triplets[k].col();
    const int row = free_index[static_cast<std::size_t>(rows_[k])];
    const int col = free_index[static_cast<std::size_t>(cols_[k])];
    const bool kept = row >= 0 && col >= 0 && (!lower_only_ || row >= col);
    slots_[k] = kept ? col : -1;  // the column for now
    if (kept) ++start[static_cast<std::size_t>(col) + 1];
  }
  for (int c = 0; c < free_count; ++c) start[c + 1] += start[c];
  std::vector<int> bucket(static_cast<std::size_t>(start[free_count]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < count; ++k) {
    if (slots_[k] < 0) continue;
    bucket[static_cast<std::size_t>(fill[slots_[k]]++)] =
        free_index[static_cast<std::size_t>(rows_[k])];
  }
  std::vector<int> outer(static_cast<std::size_t>(free_count) + 1, 0);
  int nonzeros = 0;
  for (int c = 0; c < free_count; ++c) {
    int* begin = bucket.data() + start[c];
    int* end = bucket.data() + start[c + 1];
    std::sort(begin, end);
    end = std::unique(begin, end);
    outer[c] = nonzeros;
    nonzeros += static_cast<int>(end - begin);
    fill[c] = static_cast<int>(end - begin);  // unique count of column c
  }
  outer[free_count] = nonzeros;
  matrix_.resize(free_count, free_count);
  matrix_.resizeNonZeros(nonzeros);
  std::copy(outer.begin(), outer.end(), matrix_.outerIndexPtr());
  int* inner = matrix_.innerIndexPtr();
  for (int c = 0; c < free_count; ++c) {
    std::copy(bucket.data() + start[c], bucket.data() + start[c] + fill[c], inner + outer[c]);
  }
  for (std::size_t k = 0; k < count; ++k) {
    if (slots_[k] < 0) continue;
    const int col = slots_[k];
    const int row = free_index[static_cast<std::size_t>(rows_[k])];
    const int* begin = inner + outer[col];
    const int* end = inner + outer[col + 1];
    slots_[k] = static_cast<int>(std::lower_bound(begin, end, row) - inner);
  }
  ++version_;
}

}  // namespace bc
