// Micro-benchmarks of the MS-MS per-pair kernel (formulations/msms/msms_pair_kernel.hpp):
// one penetrating pair of deformed elliptic / superelliptic elements (benchmark_pair.hpp),
// local solve + residual + tangent, warm start (start = converged c*, as in a Newton iteration of
// a continuing contact) and cold start (msms_initial_guess, a new pair).
#include <benchmark/benchmark.h>

#include <cmath>

#include "benchmarks/micro/benchmark_pair.hpp"
#include "formulations/msms/msms_pair_kernel.hpp"

namespace bc {
namespace {

void BM_MsmsPairKernelWarmStart(benchmark::State& state) {
  const BenchmarkPair pair;
  MsmsPairResult result;
  const MsmsLocalOptions options;
  msms_pair_kernel(pair.a, pair.b, 1e5, msms_initial_guess(pair.a, pair.b), false, options, true,
                   result);
  if (!result.active) state.SkipWithError("benchmark pair is not in contact");
  const Eigen::Vector4d converged = result.local.c;
  for (auto _ : state) {
    msms_pair_kernel(pair.a, pair.b, 1e5, converged, true, options, true, result);
    benchmark::DoNotOptimize(result.tangent.data());
  }
  state.counters["local_iterations"] = result.local.iterations;
}
BENCHMARK(BM_MsmsPairKernelWarmStart);

void BM_MsmsPairKernelColdStart(benchmark::State& state) {
  const BenchmarkPair pair;
  MsmsPairResult result;
  const MsmsLocalOptions options;
  for (auto _ : state) {
    const Eigen::Vector4d start = msms_initial_guess(pair.a, pair.b);
    msms_pair_kernel(pair.a, pair.b, 1e5, start, false, options, true, result);
    benchmark::DoNotOptimize(result.tangent.data());
  }
  if (!result.active) state.SkipWithError("benchmark pair is not in contact");
  state.counters["local_iterations"] = result.local.iterations;
}
BENCHMARK(BM_MsmsPairKernelColdStart);

void BM_MsmsLocalSolveWarmStart(benchmark::State& state) {
  const BenchmarkPair pair;
  const MsmsLocalOptions options;
  const MsmsLocalSolution first =
      solve_msms_local_problem(pair.a, pair.b, msms_initial_guess(pair.a, pair.b), false, options);
  for (auto _ : state) {
    MsmsLocalSolution s = solve_msms_local_problem(pair.a, pair.b, first.c, true, options);
    benchmark::DoNotOptimize(s.gap);
  }
}
BENCHMARK(BM_MsmsLocalSolveWarmStart);

void BM_SuperellipsePoint(benchmark::State& state) {
  const SuperellipseSection section(0.15, 0.1, 2.5);
  double theta = 0.3;
  for (auto _ : state) {
    SectionPoint p = section.point(theta);
    benchmark::DoNotOptimize(p.c.data());
    theta += 1e-9;
  }
}
BENCHMARK(BM_SuperellipsePoint);

}  // namespace
}  // namespace bc
