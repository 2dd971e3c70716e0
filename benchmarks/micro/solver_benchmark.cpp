// Micro-benchmarks of one Newton iteration K Δ = −R of the static solver
// (beams/static_solver.hpp, docs/formulation.md (2.19); the solver: (2.19)–(2.27))
// without contact, split into its two phases:
//   assembly      bc::internal::assemble_beams into a SystemAssembly with the tangent, then
//                 the sparse matrix built from the triplets;
//   linear solve  bc::SymmetricLinearSolver factorize + solve of the tangent reduced
//                 to the free DOFs (all DOFs of supported nodes removed), with the
//                 fill-reducing analysis reused as in the Newton loop.
// Models: paper cantilever case 1 (benchmarks/scenes/paper/cantilever_case1.toml,
// contact off; also with a dense LDLᵀ for comparison) and one straight clamped
// beam of 10 000 quadratic or linear elements. Every model is evaluated at a
// deformed state: a seeded random increment of the DOFs, small relative to the
// node spacing. Counters: dofs and nonzeros of the matrix handled (all DOFs for
// the assembly, the free DOFs for the solve), elements; kernels_us and
// sparse_build_us split the assembly's wall time per iteration; the solve's label
// names the factorization used and relative_residual checks its solution.
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "beams/linear_solver.hpp"
#include "beams/model.hpp"
#include "beams/model_state.hpp"
#include "beams/static_solver.hpp"
#include "beams/system_assembly.hpp"
#include "benchmarks/harness/provenance.hpp"
#include "benchmarks/harness/scene.hpp"

namespace bc {
namespace {

/// A model at a deformed state, with its free-DOF map.
struct DeformedModel {
  Model model;
  ModelState state;
  std::vector<int> free_index;  ///< global DOF → reduced index, −1 on supported nodes
  int free_count = 0;
};

/// Random increment: displacements uniform in ±displacement, Rodrigues components
/// in ±rotation (seeded), then the free-DOF map of the supported nodes.
void deform(DeformedModel& deformed, double displacement, double rotation) {
  deformed.state = initial_state(deformed.model);
  std::mt19937 generator(20240613);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int dof = 0; dof < deformed.model.dof_count(); ++dof) {
    deformed.state.increment[dof] =
        (dof % kDofsPerNode < 3 ? displacement : rotation) * unit(generator);
  }
  std::vector<char> held(deformed.model.nodes.size(), 0);
  for (const Support& support : deformed.model.supports) held[support.node] = 1;
  deformed.free_index.assign(deformed.model.dof_count(), -1);
  deformed.free_count = 0;
  for (int dof = 0; dof < deformed.model.dof_count(); ++dof) {
    if (!held[dof / kDofsPerNode]) deformed.free_index[dof] = deformed.free_count++;
  }
}

std::unique_ptr<DeformedModel> make_case1() {
  Scene scene = read_scene(data_directory() / "scenes" / "paper" / "cantilever_case1.toml");
  scene.contact.formulation = "none";
  auto deformed = std::make_unique<DeformedModel>();
  deformed->model = std::move(scene.model);
  deform(*deformed, 1e-3, 1e-3);  // elements of 0.2 m
  return deformed;
}

/// Straight beam of 10 000 elements along x, 100 m long (element length 0.01 m),
/// circular steel section of radius 0.005, clamped at the start.
std::unique_ptr<DeformedModel> make_long_beam(ElementType type) {
  auto deformed = std::make_unique<DeformedModel>();
  Model& model = deformed->model;
  model.materials.push_back({"steel", 2.0e11, 0.3});
  model.sections.push_back({"circle", SuperellipseSection(0.005, 0.005, 2.0)});
  add_straight_beam(model, "long", Vec3::Zero(), Vec3(100.0, 0.0, 0.0), 10000, type, 0, 0,
                    Vec3::UnitZ());
  Support clamp;
  clamp.node = model.beams[0].nodes.front();
  clamp.dofs.fill(true);
  model.supports.push_back(clamp);
  deform(*deformed, 1e-5, 1e-3);
  return deformed;
}

const DeformedModel& case1() {
  static const std::unique_ptr<DeformedModel> model = make_case1();
  return *model;
}
const DeformedModel& long_beam(ElementType type) {
  static const std::unique_ptr<DeformedModel> quadratic = make_long_beam(ElementType::quadratic);
  static const std::unique_ptr<DeformedModel> linear = make_long_beam(ElementType::linear);
  return type == ElementType::quadratic ? *quadratic : *linear;
}

/// The tangent and residual of the deformed model reduced to its free DOFs.
void reduced_system(const DeformedModel& deformed, Eigen::SparseMatrix<double>& matrix,
                    Eigen::VectorXd& rhs) {
  SystemAssembly assembly(deformed.model.dof_count());
  assembly.clear(true);
  internal::assemble_beams(deformed.model, deformed.state, assembly);
  std::vector<Eigen::Triplet<double>> reduced;
  reduced.reserve(assembly.triplets().size());
  for (const auto& t : assembly.triplets()) {
    const int row = deformed.free_index[t.row()];
    const int col = deformed.free_index[t.col()];
    if (row >= 0 && col >= 0) reduced.emplace_back(row, col, t.value());
  }
  matrix.resize(deformed.free_count, deformed.free_count);
  matrix.setFromTriplets(reduced.begin(), reduced.end());
  matrix.makeCompressed();
  rhs.resize(deformed.free_count);
  for (int dof = 0; dof < deformed.model.dof_count(); ++dof) {
    const int r = deformed.free_index[dof];
    if (r >= 0) rhs[r] = -assembly.residual()[dof];
  }
}

void assembly_benchmark(benchmark::State& benchmark_state, const DeformedModel& deformed) {
  using Clock = std::chrono::steady_clock;
  SystemAssembly assembly(deformed.model.dof_count());
  Eigen::Index nonzeros = 0;
  // Warm-up: the triplet list reaches its final capacity (kept by clear()), as it
  // does after the first iteration of a solve.
  internal::assemble_beams(deformed.model, deformed.state, assembly);
  double kernel_seconds = 0.0, sparse_seconds = 0.0;
  for (auto _ : benchmark_state) {
    const auto start = Clock::now();
    assembly.clear(true);
    internal::assemble_beams(deformed.model, deformed.state, assembly);
    const auto kernels_done = Clock::now();
    const Eigen::SparseMatrix<double> tangent = assembly.tangent();
    nonzeros = tangent.nonZeros();
    benchmark::DoNotOptimize(tangent.valuePtr());
    benchmark::ClobberMemory();
    kernel_seconds += std::chrono::duration<double>(kernels_done - start).count();
    sparse_seconds += std::chrono::duration<double>(Clock::now() - kernels_done).count();
  }
  benchmark_state.counters["dofs"] = deformed.model.dof_count();
  benchmark_state.counters["nonzeros"] = static_cast<double>(nonzeros);
  benchmark_state.counters["elements"] = static_cast<double>(deformed.model.elements.size());
  // Wall-clock split per iteration: element kernels + triplets, then the sparse build.
  benchmark_state.counters["kernels_us"] =
      benchmark::Counter(1e6 * kernel_seconds, benchmark::Counter::kAvgIterations);
  benchmark_state.counters["sparse_build_us"] =
      benchmark::Counter(1e6 * sparse_seconds, benchmark::Counter::kAvgIterations);
}

void linear_solve_benchmark(benchmark::State& benchmark_state, const DeformedModel& deformed,
                            int dense_limit) {
  Eigen::SparseMatrix<double> matrix;
  Eigen::VectorXd rhs, solution;
  reduced_system(deformed, matrix, rhs);
  SymmetricLinearSolver solver(dense_limit);
  if (!solver.factorize(matrix) || !solver.solve(rhs, solution)) {
    benchmark_state.SkipWithError("the reduced tangent could not be factorized");
    return;
  }
  const std::string method = solver.method();
  for (auto _ : benchmark_state) {
    const bool ok = solver.factorize(matrix) && solver.solve(rhs, solution);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(solution.data());
    benchmark::ClobberMemory();
  }
  const double residual = (matrix * solution - rhs).norm() / rhs.norm();
  benchmark_state.counters["dofs"] = static_cast<double>(matrix.rows());
  benchmark_state.counters["nonzeros"] = static_cast<double>(matrix.nonZeros());
  benchmark_state.counters["relative_residual"] = residual;
  benchmark_state.SetLabel(method);
}

void BM_Case1Assembly(benchmark::State& state) { assembly_benchmark(state, case1()); }
void BM_Case1LinearSolveCholmod(benchmark::State& state) {
  linear_solve_benchmark(state, case1(), 0);
}
void BM_Case1LinearSolveDense(benchmark::State& state) {
  linear_solve_benchmark(state, case1(), case1().free_count);
}
void BM_LongBeamQuadraticAssembly(benchmark::State& state) {
  assembly_benchmark(state, long_beam(ElementType::quadratic));
}
void BM_LongBeamQuadraticLinearSolve(benchmark::State& state) {
  linear_solve_benchmark(state, long_beam(ElementType::quadratic), 0);
}
void BM_LongBeamLinearAssembly(benchmark::State& state) {
  assembly_benchmark(state, long_beam(ElementType::linear));
}
void BM_LongBeamLinearLinearSolve(benchmark::State& state) {
  linear_solve_benchmark(state, long_beam(ElementType::linear), 0);
}

BENCHMARK(BM_Case1Assembly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Case1LinearSolveCholmod)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Case1LinearSolveDense)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LongBeamQuadraticAssembly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LongBeamQuadraticLinearSolve)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LongBeamLinearAssembly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LongBeamLinearLinearSolve)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bc
