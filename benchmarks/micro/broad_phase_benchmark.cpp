// Cost of the FCL broad phase (formulations/search/broad_phase.hpp) on an N × N
// weave of straight fibres: N along x at z = 0, N along y at z = 0.1, 0.5 m apart,
// each fibre 0.5 N m long, quadratic elements, circular section R = 0.05 (fibres touch
// at the crossings), margin 0.02 m.
//   BM_BroadPhaseUpdateWeave, BM_BroadPhaseMovedBeyondMargin: N = 4 … 32 fibres each
//     way with 15 elements per fibre. One iteration = update (boxes, tree refit,
//     candidate list) for a state alternating between the rest state and a seeded
//     random perturbation of up to 1 cm, so the tree really changes.
//   BM_BroadPhaseBuild, BM_BroadPhaseQuery, BM_BroadPhaseMovedBeyondMarginScaled: about
//     10³, 10⁴ and 10⁵ elements, N fibres each way with N elements of 0.5 m each (so
//     every crossing lies mid-element and the number of candidates per element stays
//     ~½ at every size). Build = construction (boxes, tree, first candidate list);
//     query = update as above. Counters: elements, candidates, per_element (time per
//     element) and allocs_per_eval (heap allocations per build / update).
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "benchmarks/micro/allocation_counter.hpp"
#include "formulations/search/broad_phase.hpp"

namespace bc {
namespace {

constexpr double kSpacing = 0.5;
constexpr int kElementsPerFibre = 15;

Model woven_fibres(int fibres_each_way, int elements_per_fibre = kElementsPerFibre) {
  Model model;
  model.materials.push_back(Material{"steel", 2.0e11, 0.3});
  model.sections.push_back(NamedSection{"fibre", SuperellipseSection(0.05, 0.05, 2.0)});
  const double length = kSpacing * fibres_each_way;
  for (int k = 0; k < fibres_each_way; ++k) {
    const double offset = kSpacing * (k + 0.5);
    add_straight_beam(model, "weft", Vec3(0.0, offset, 0.0), Vec3(length, offset, 0.0),
                      elements_per_fibre, ElementType::quadratic, 0, 0, Vec3::UnitZ());
    add_straight_beam(model, "warp", Vec3(offset, 0.0, 0.1), Vec3(offset, length, 0.1),
                      elements_per_fibre, ElementType::quadratic, 0, 0, Vec3::UnitZ());
  }
  return model;
}

// The rest state perturbed by a seeded random displacement of up to 1 cm per node.
ModelState perturbed_state(const Model& model, const ModelState& rest) {
  ModelState perturbed = rest;
  std::mt19937 generator(42);
  std::uniform_real_distribution<double> jiggle(-0.01, 0.01);
  for (int node = 0; node < static_cast<int>(model.nodes.size()); ++node) {
    for (int k = 0; k < 3; ++k) perturbed.increment(kDofsPerNode * node + k) = jiggle(generator);
  }
  return perturbed;
}

// A weave of about `elements` elements: N fibres each way with N elements each.
Model scaled_weave(int elements) {
  const int fibres = static_cast<int>(std::lround(std::sqrt(0.5 * elements)));
  return woven_fibres(fibres, fibres);
}

void per_element(benchmark::State& bench, const Model& model) {
  const double elements = static_cast<double>(model.elements.size());
  bench.counters["elements"] = elements;
  bench.counters["per_element"] = benchmark::Counter(
      elements, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_BroadPhaseUpdateWeave(benchmark::State& bench) {
  const int fibres = static_cast<int>(bench.range(0));
  const Model model = woven_fibres(fibres);
  BroadPhase broad_phase(model, 0.02);
  const ModelState rest = initial_state(model);
  const ModelState perturbed = perturbed_state(model, rest);
  bool use_perturbed = false;
  const AllocationProbe probe;
  for (auto _ : bench) {
    broad_phase.update(model, use_perturbed ? perturbed : rest);
    benchmark::DoNotOptimize(broad_phase.candidates().data());
    use_perturbed = !use_perturbed;
  }
  probe.report(bench);
  bench.counters["elements"] = static_cast<double>(model.elements.size());
  bench.counters["candidates"] = static_cast<double>(broad_phase.candidates().size());
}
BENCHMARK(BM_BroadPhaseUpdateWeave)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Arg(32)
    ->Unit(benchmark::kMicrosecond);

void BM_BroadPhaseMovedBeyondMargin(benchmark::State& bench) {
  const int fibres = static_cast<int>(bench.range(0));
  const Model model = woven_fibres(fibres);
  const BroadPhase broad_phase(model, 0.02);
  const ModelState rest = initial_state(model);
  const AllocationProbe probe;
  for (auto _ : bench) benchmark::DoNotOptimize(broad_phase.moved_beyond_margin(model, rest));
  probe.report(bench);
  bench.counters["nodes"] = static_cast<double>(model.nodes.size());
}
BENCHMARK(BM_BroadPhaseMovedBeyondMargin)->Arg(4)->Arg(32)->Unit(benchmark::kMicrosecond);

void BM_BroadPhaseBuild(benchmark::State& bench) {
  const Model model = scaled_weave(static_cast<int>(bench.range(0)));
  std::size_t candidates = 0;
  const AllocationProbe probe;
  for (auto _ : bench) {
    const BroadPhase broad_phase(model, 0.02);
    candidates = broad_phase.candidates().size();
    benchmark::DoNotOptimize(broad_phase.candidates().data());
  }
  probe.report(bench);
  per_element(bench, model);
  bench.counters["candidates"] = static_cast<double>(candidates);
}
BENCHMARK(BM_BroadPhaseBuild)
    ->ArgName("elements")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);

void BM_BroadPhaseQuery(benchmark::State& bench) {
  const Model model = scaled_weave(static_cast<int>(bench.range(0)));
  BroadPhase broad_phase(model, 0.02);
  const ModelState rest = initial_state(model);
  const ModelState perturbed = perturbed_state(model, rest);
  broad_phase.update(model, perturbed);
  broad_phase.update(model, rest);
  bool use_perturbed = true;
  const AllocationProbe probe;
  for (auto _ : bench) {
    broad_phase.update(model, use_perturbed ? perturbed : rest);
    benchmark::DoNotOptimize(broad_phase.candidates().data());
    use_perturbed = !use_perturbed;
  }
  probe.report(bench);
  per_element(bench, model);
  bench.counters["candidates"] = static_cast<double>(broad_phase.candidates().size());
}
BENCHMARK(BM_BroadPhaseQuery)
    ->ArgName("elements")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);

void BM_BroadPhaseMovedBeyondMarginScaled(benchmark::State& bench) {
  const Model model = scaled_weave(static_cast<int>(bench.range(0)));
  const BroadPhase broad_phase(model, 0.02);
  const ModelState rest = initial_state(model);
  const AllocationProbe probe;
  for (auto _ : bench) benchmark::DoNotOptimize(broad_phase.moved_beyond_margin(model, rest));
  probe.report(bench);
  per_element(bench, model);
}
BENCHMARK(BM_BroadPhaseMovedBeyondMarginScaled)
    ->ArgName("elements")
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace bc
