// Cost of the FCL broad phase (formulations/search/broad_phase.hpp) on an N × N
// weave of straight fibres: N along x at z = 0, N along y at z = 0.1, 0.5 m apart,
// each fibre 0.5 N m long with 15 quadratic elements, circular section R = 0.05
// (fibres touch at the crossings), margin 0.02 m. One iteration = update (boxes,
// tree refit, candidate list) for a state alternating between the rest state and
// a seeded random perturbation of up to 1 cm, so the tree really changes.
#include <random>

#include <benchmark/benchmark.h>

#include "formulations/search/broad_phase.hpp"

namespace bc {
namespace {

constexpr double kSpacing = 0.5;
constexpr int kElementsPerFibre = 15;

Model woven_fibres(int fibres_each_way) {
  Model model;
  model.materials.push_back(Material{"steel", 2.0e11, 0.3});
  model.sections.push_back(NamedSection{"fibre", SuperellipseSection(0.05, 0.05, 2.0)});
  const double length = kSpacing * fibres_each_way;
  for (int k = 0; k < fibres_each_way; ++k) {
    const double offset = kSpacing * (k + 0.5);
    add_straight_beam(model, "weft", Vec3(0.0, offset, 0.0), Vec3(length, offset, 0.0),
                      kElementsPerFibre, ElementType::quadratic, 0, 0, Vec3::UnitZ());
    add_straight_beam(model, "warp", Vec3(offset, 0.0, 0.1), Vec3(offset, length, 0.1),
                      kElementsPerFibre, ElementType::quadratic, 0, 0, Vec3::UnitZ());
  }
  return model;
}

void BM_BroadPhaseUpdateWeave(benchmark::State& bench) {
  const int fibres = static_cast<int>(bench.range(0));
  const Model model = woven_fibres(fibres);
  BroadPhase broad_phase(model, 0.02);
  const ModelState rest = initial_state(model);
  ModelState perturbed = rest;
  std::mt19937 generator(42);
  std::uniform_real_distribution<double> jiggle(-0.01, 0.01);
  for (int node = 0; node < static_cast<int>(model.nodes.size()); ++node) {
    for (int k = 0; k < 3; ++k) perturbed.increment(kDofsPerNode * node + k) = jiggle(generator);
  }
  bool use_perturbed = false;
  for (auto _ : bench) {
    broad_phase.update(model, use_perturbed ? perturbed : rest);
    benchmark::DoNotOptimize(broad_phase.candidates().data());
    use_perturbed = !use_perturbed;
  }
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
  for (auto _ : bench) benchmark::DoNotOptimize(broad_phase.moved_beyond_margin(model, rest));
  bench.counters["nodes"] = static_cast<double>(model.nodes.size());
}
BENCHMARK(BM_BroadPhaseMovedBeyondMargin)->Arg(4)->Arg(32)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace bc
