// Micro-benchmarks of the beam element kernel (beams/beam_element.hpp,
// docs/formulation.md (2.9)–(2.12)): beam_element_forces of one 2-node and one 3-node
// element at a fixed deformed state, residual only and residual + tangent.
#include <benchmark/benchmark.h>

#include <array>

#include "beams/beam_element.hpp"

namespace bc {
namespace {

/// Straight element of length 1.5 along global z, deformed by fixed displacements
/// and increments of moderate size, with one sub-step already committed.
template <int NumNodes>
struct DeformedElement {
  BeamElementState state;
  SectionStiffness stiffness;
  std::array<Vec3, NumNodes> positions;
  std::array<Vec3, NumNodes> alphas;

  DeformedElement() {
    std::array<Mat3, NumNodes> rotations;
    rotations.fill(Mat3::Identity());
    const std::array<double, 3> fractions = {0.0, 1.0, 0.5};
    for (int i = 0; i < NumNodes; ++i) positions[i] = Vec3(0.0, 0.0, 1.5 * fractions[i]);
    state = initial_beam_element_state<NumNodes>(positions, rotations);
    for (int i = 0; i < NumNodes; ++i) alphas[i] = Vec3(0.05 * i, -0.1, 0.02 * (i + 1));
    commit_beam_element_state<NumNodes>(state, alphas);
    for (int i = 0; i < NumNodes; ++i) {
      positions[i] += Vec3(0.01 * (i + 1), -0.02 * i, 0.003);
      alphas[i] = Vec3(0.2 - 0.1 * i, 0.1 * i, -0.15);
    }
    stiffness.strain = Vec3(1.1e9, 1.1e9, 1.4e10);
    stiffness.curvature = Vec3(1.5e7, 5.9e7, 3.3e7);
  }
};

template <int NumNodes>
void beam_element_forces_benchmark(benchmark::State& benchmark_state, bool with_tangent) {
  const DeformedElement<NumNodes> element;
  BeamElementResult<NumNodes> result;
  for (auto _ : benchmark_state) {
    beam_element_forces<NumNodes>(element.state, element.stiffness, element.positions,
                                  element.alphas, with_tangent, result);
    benchmark::DoNotOptimize(result);
    benchmark::ClobberMemory();
  }
}

void BM_BeamElementForcesLinearResidual(benchmark::State& state) {
  beam_element_forces_benchmark<2>(state, false);
}
void BM_BeamElementForcesLinearTangent(benchmark::State& state) {
  beam_element_forces_benchmark<2>(state, true);
}
void BM_BeamElementForcesQuadraticResidual(benchmark::State& state) {
  beam_element_forces_benchmark<3>(state, false);
}
void BM_BeamElementForcesQuadraticTangent(benchmark::State& state) {
  beam_element_forces_benchmark<3>(state, true);
}

BENCHMARK(BM_BeamElementForcesLinearResidual);
BENCHMARK(BM_BeamElementForcesLinearTangent);
BENCHMARK(BM_BeamElementForcesQuadraticResidual);
BENCHMARK(BM_BeamElementForcesQuadraticTangent);

}  // namespace
}  // namespace bc
