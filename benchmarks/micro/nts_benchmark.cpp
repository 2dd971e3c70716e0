// Micro-benchmarks of the node-to-surface pair kernel
// (formulations/node_to_surface/nts_pair_kernel.hpp) on the MS-MS benchmark's pair
// (benchmark_pair.hpp; A is the slave): n_ζ × n_θ = 4 × 8, 8 × 16 and 16 × 32 slave
// points per element, enclosure test, projections, residual and tangent. Warm start:
// every point continues from its history (a Newton iteration of a continuing contact);
// cold start: no history (a new pair). Counters: slave points, projections solved,
// active points, and the time per slave point (the benchmark's time / slave points).
// With 4 × 8 points on this 2 m element no slave point reaches B (active = 0): a coarse
// grid misses a crossing narrower than its spacing.
#include <benchmark/benchmark.h>

#include <vector>

#include "benchmarks/micro/benchmark_pair.hpp"
#include "formulations/node_to_surface/nts_pair_kernel.hpp"

namespace bc {
namespace {

// ε_p = ε/ℓ² with the MS-MS benchmark's ε = 1e5 N/m and ℓ = 0.2 m (docs/formulation.md (11.15)).
constexpr double kPressurePenalty = 1e5 / (0.2 * 0.2);

NtsElement at_rest(const ElementSurfaceNodes& nodes) {
  NtsElement element;
  element.nodes = nodes;
  element.position_converged = nodes.position;
  return element;
}

void report(benchmark::State& state, const NtsSlaveGrid& grid, const NtsPairResult& result) {
  const double points = grid.point_count();
  state.counters["slave_points"] = points;
  state.counters["projected"] = result.projected;
  state.counters["active"] = static_cast<double>(result.active.size());
  state.counters["time_per_point"] = benchmark::Counter(
      points, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_NtsPairKernelWarmStart(benchmark::State& state) {
  const BenchmarkPair pair;
  const NtsSlaveGrid grid = make_nts_slave_grid(pair.section_a, static_cast<int>(state.range(0)),
                                                static_cast<int>(state.range(1)), ZetaRule::gauss);
  const NtsElement a = at_rest(pair.a);
  const NtsElement b = at_rest(pair.b);
  const NtsProjectionOptions options;
  NtsPairResult result;
  nts_pair_kernel(a, grid, b, kPressurePenalty, {}, options, true, result);
  std::vector<NtsPointHistory> histories;
  for (const NtsPointState& s : result.points) histories.push_back({s.c, s.valid, s.active});
  for (auto _ : state) {
    nts_pair_kernel(a, grid, b, kPressurePenalty, histories, options, true, result);
    benchmark::DoNotOptimize(result.tangent.data());
  }
  report(state, grid, result);
}
BENCHMARK(BM_NtsPairKernelWarmStart)->Args({4, 8})->Args({8, 16})->Args({16, 32});

void BM_NtsPairKernelColdStart(benchmark::State& state) {
  const BenchmarkPair pair;
  const NtsSlaveGrid grid = make_nts_slave_grid(pair.section_a, static_cast<int>(state.range(0)),
                                                static_cast<int>(state.range(1)), ZetaRule::gauss);
  const NtsElement a = at_rest(pair.a);
  const NtsElement b = at_rest(pair.b);
  const NtsProjectionOptions options;
  NtsPairResult result;
  for (auto _ : state) {
    nts_pair_kernel(a, grid, b, kPressurePenalty, {}, options, true, result);
    benchmark::DoNotOptimize(result.tangent.data());
  }
  report(state, grid, result);
}
BENCHMARK(BM_NtsPairKernelColdStart)->Args({4, 8})->Args({8, 16})->Args({16, 32});

}  // namespace
}  // namespace bc
