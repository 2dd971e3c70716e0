// Micro-benchmarks of every formulation's per-pair evaluation on one and the same
// crossing pair (benchmark_pair.hpp), residual and tangent included:
//   msms              msms_pair_kernel (formulations/msms/msms_pair_kernel.hpp, §4–§5)
//   point_to_point    ptp_pair_kernel (ptp_pair_kernel.hpp, §9), and the formulation's
//                     point evaluation add_point_to_point_point (history, contribution)
//   line_to_line      LineToLineIntegrator::evaluate (ltl_contact.hpp, §10): segmentation
//                     and 4 segments × 2, 5 or 10 Gauss points
//   all_angle         AllAnglePairEvaluator::evaluate (all_angle_contact.hpp, §10): at the
//                     pair's 1.2 rad only the point part acts (ω = 1); "blended" is the same
//                     pair turned to 15°, ω = 0.5, line and point parts both evaluated
//   node_to_surface   nts_pair_kernel (nts_pair_kernel.hpp, §11), A the slave, 4 × 8,
//                     8 × 16 and 16 × 32 slave points
//   msms ring point   msms_ring_pair_kernel (msms_multi_point.hpp, (5.12)–(5.14)): one ring
//                     point of the multi-point MS-MS on the pair turned to 1° (near-parallel)
// and building blocks: the MS-MS local solve, its global fallback (4.22)–(4.23) and
// one superellipse point.
// "warm": every point starts from the history of the previous evaluation (a Newton
// iteration of a continuing contact); "cold": no history (a new pair, chord guesses).
// Settings: the formulations' defaults for [contact] penalty ε = 1e5 N/m (as read by
// their own settings readers), except node-to-surface's ε_p = ε/ℓ² given directly.
//
// Counters: points (evaluated contact points: 1 for msms and point_to_point, the Gauss
// points, the slave points), active (points carrying force), per_point and per_active
// (time per evaluated / per active point; per_active only when some point acts),
// local_iterations where there is one local problem, allocs_per_eval (heap allocations per
// evaluation, allocation_counter.hpp). The time per pair is the benchmark's own time.
#include <benchmark/benchmark.h>

#include <numbers>
#include <string>
#include <vector>

#include "benchmarks/micro/allocation_counter.hpp"
#include "benchmarks/micro/benchmark_pair.hpp"
#include "formulations/all_angle/all_angle_contact.hpp"
#include "formulations/line_to_line/ltl_contact.hpp"
#include "formulations/msms/msms_global_search.hpp"
#include "formulations/msms/msms_multi_point.hpp"
#include "formulations/msms/msms_pair_kernel.hpp"
#include "formulations/node_to_surface/nts_pair_kernel.hpp"
#include "formulations/point_to_point/ptp_contact.hpp"
#include "formulations/point_to_point/ptp_pair_kernel.hpp"
#include "formulations/registry.hpp"

namespace bc {
namespace {

enum class Start { warm, cold };

// [contact] penalty ε [N/m] of every benchmark; ℓ = 0.2 m is the larger semi-axis.
constexpr double kPenalty = 1e5;
// ε_p = ε/ℓ² of node-to-surface (docs/formulation.md (11.15)).
constexpr double kPressurePenalty = kPenalty / (0.2 * 0.2);
// The blended all-angle pair: 15° between the axes, half-way between φ_l = 10° and φ_p = 20°.
constexpr double kBlendedAngle = 15.0 * std::numbers::pi / 180.0;

void report(benchmark::State& state, int points, int active) {
  state.counters["points"] = points;
  state.counters["active"] = active;
  state.counters["per_point"] = benchmark::Counter(
      points, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (active > 0) {
    state.counters["per_active"] = benchmark::Counter(
        active, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  }
}

// The settings a formulation reads from an otherwise empty [contact.<name>] table (plus
// `extra` keys), with [contact] penalty = kPenalty.
template <class Settings, class Read>
Settings read_settings(const Model& model, const std::string& name, Read read,
                       const FormulationTable& extra = {}) {
  ContactSettings contact;
  contact.formulation = name;
  contact.penalty = kPenalty;
  const FormulationEntry* entry = find_formulation(name);
  const SettingsReader reader(extra, "contact." + name, entry->setting_keys);
  return read(model, contact, reader);
}

FormulationTable gauss_points_table(int gauss_points) {
  FormulationTable table;
  table["gauss_points"] = SettingValue{static_cast<long long>(gauss_points), 0};
  return table;
}

// A PairEvaluation with its contribution sink, reused between evaluations as the
// contact manager does (formulations/element_pair_contact.hpp).
struct Evaluation {
  std::vector<ContactPointContribution> sink;
  PairEvaluation out;
  explicit Evaluation(int capacity) { sink.reserve(capacity); }
  void reset(const BenchmarkPair& pair) {
    sink.clear();
    out.reset(&sink, true);
    out.dof_count = ElementPairContact::displacement_dofs(pair.model, 0, out.dofs, 0);
    out.dof_count += ElementPairContact::displacement_dofs(pair.model, 1, out.dofs, out.dof_count);
  }
  int active() const { return static_cast<int>(sink.size()); }
};

// Time `evaluate(previous histories)` warm (from the histories of a first evaluation)
// or cold (no history), with the allocation probe and the point counters.
template <class Evaluate>
void time_pair_evaluations(benchmark::State& state, Start start, Evaluation& evaluation,
                           const Evaluate& evaluate) {
  const std::vector<ContactPointHistory> none;
  evaluate(none);
  if (evaluation.active() == 0) state.SkipWithError("benchmark pair is not in contact");
  const std::vector<ContactPointHistory> previous = evaluation.out.histories;
  int points = 0;
  for (const int count : evaluation.out.status_counts()) points += static_cast<int>(count);
  const AllocationProbe probe;
  for (auto _ : state) {
    evaluate(start == Start::warm ? previous : none);
    benchmark::DoNotOptimize(evaluation.sink.data());
  }
  probe.report(state);
  report(state, points, evaluation.active());
}

// ---------------------------------------------------------------------------- MS-MS

void BM_Msms(benchmark::State& state, Start start) {
  const BenchmarkPair pair;
  MsmsPairResult result;
  const MsmsLocalOptions options;
  msms_pair_kernel(pair.a, pair.b, kPenalty, msms_initial_guess(pair.a, pair.b), false, options,
                   true, result);
  if (!result.active) state.SkipWithError("benchmark pair is not in contact");
  const Eigen::Vector4d converged = result.local.c;
  const AllocationProbe probe;
  for (auto _ : state) {
    if (start == Start::warm) {
      msms_pair_kernel(pair.a, pair.b, kPenalty, converged, true, options, true, result);
    } else {
      msms_pair_kernel(pair.a, pair.b, kPenalty, msms_initial_guess(pair.a, pair.b), false, options,
                       true, result);
    }
    benchmark::DoNotOptimize(result.tangent.data());
  }
  probe.report(state);
  report(state, 1, result.active ? 1 : 0);
  state.counters["local_iterations"] = result.local.iterations;
}
BENCHMARK_CAPTURE(BM_Msms, warm, Start::warm);
BENCHMARK_CAPTURE(BM_Msms, cold, Start::cold);

// One ring point (ζ_A = −0.25, ring 1 of 4) of the pair turned to 1°, where the multi-point
// MS-MS carries it with ring points only (λ = 1 below 2°).
void BM_MsmsRingPoint(benchmark::State& state, Start start) {
  const BenchmarkPair pair(std::numbers::pi / 180.0);
  const double zeta = msms_ring_zeta(1, 4);
  MsmsPairResult result;
  const MsmsLocalOptions options;
  msms_ring_pair_kernel(pair.a, pair.b, kPenalty, zeta,
                        msms_ring_initial_guess(pair.a, pair.b, zeta), options, true, result);
  if (!result.active) state.SkipWithError("benchmark ring point is not in contact");
  const Eigen::Vector4d converged = result.local.c;
  const AllocationProbe probe;
  for (auto _ : state) {
    const Eigen::Vector4d from =
        start == Start::warm ? converged : msms_ring_initial_guess(pair.a, pair.b, zeta);
    msms_ring_pair_kernel(pair.a, pair.b, kPenalty, zeta, from, options, true, result);
    benchmark::DoNotOptimize(result.tangent.data());
  }
  probe.report(state);
  report(state, 1, result.active ? 1 : 0);
  state.counters["local_iterations"] = result.local.iterations;
}
BENCHMARK_CAPTURE(BM_MsmsRingPoint, warm, Start::warm);
BENCHMARK_CAPTURE(BM_MsmsRingPoint, cold, Start::cold);

// ------------------------------------------------------------------- point-to-point

PtpSettings ptp_settings(const Model& model) {
  return read_settings<PtpSettings>(model, "point_to_point", &read_ptp_settings);
}

double equivalent(const Model& model, int section, EquivalentRadius rule) {
  return equivalent_radius(model.sections[section].section, rule);
}

void BM_PointToPointKernel(benchmark::State& state, Start start) {
  const BenchmarkPair pair;
  const PtpSettings settings = ptp_settings(pair.model);
  const Centerline<2> a = pair.centerline_a();
  const Centerline<2> b = pair.centerline_b();
  const double radius_a = equivalent(pair.model, 0, settings.radius);
  const double radius_b = equivalent(pair.model, 1, settings.radius);
  PtpPairResult<2, 2> result;
  const Eigen::Vector2d chord =
      chord_closest_parameters(a.nodes[0], a.nodes[1], b.nodes[0], b.nodes[1]);
  ptp_pair_kernel(a, b, radius_a, radius_b, settings.penalty.value, chord, settings.local, true,
                  result);
  if (!result.active) state.SkipWithError("benchmark pair is not in contact");
  const Eigen::Vector2d converged = result.local.c;
  const AllocationProbe probe;
  for (auto _ : state) {
    const Eigen::Vector2d from =
        start == Start::warm
            ? converged
            : chord_closest_parameters(a.nodes[0], a.nodes[1], b.nodes[0], b.nodes[1]);
    ptp_pair_kernel(a, b, radius_a, radius_b, settings.penalty.value, from, settings.local, true,
                    result);
    benchmark::DoNotOptimize(result.tangent.data());
  }
  probe.report(state);
  report(state, 1, result.active ? 1 : 0);
  state.counters["local_iterations"] = result.local.iterations;
}
BENCHMARK_CAPTURE(BM_PointToPointKernel, warm, Start::warm);
BENCHMARK_CAPTURE(BM_PointToPointKernel, cold, Start::cold);

void BM_PointToPointPair(benchmark::State& state, Start start) {
  const BenchmarkPair pair;
  const PtpSettings settings = ptp_settings(pair.model);
  const double radius_a = equivalent(pair.model, 0, settings.radius);
  const double radius_b = equivalent(pair.model, 1, settings.radius);
  Evaluation evaluation(1);
  const auto evaluate = [&](const ContactPointHistory* before) {
    evaluation.reset(pair);
    evaluation.out.histories.assign(1, ContactPointHistory{});
    add_point_to_point_point<2, 2>(pair.model, pair.state, pair.candidate, before, radius_a,
                                   radius_b, settings.penalty.value, settings.local, true, 1.0, 0,
                                   evaluation.out);
  };
  evaluate(nullptr);
  if (evaluation.active() != 1) state.SkipWithError("benchmark pair is not in contact");
  const ContactPointHistory history = evaluation.out.histories.front();
  const AllocationProbe probe;
  for (auto _ : state) {
    evaluate(start == Start::warm ? &history : nullptr);
    benchmark::DoNotOptimize(evaluation.sink.data());
  }
  probe.report(state);
  report(state, 1, evaluation.active());
}
BENCHMARK_CAPTURE(BM_PointToPointPair, warm, Start::warm);
BENCHMARK_CAPTURE(BM_PointToPointPair, cold, Start::cold);

// --------------------------------------------------------------------- line-to-line

void BM_LineToLine(benchmark::State& state, Start start) {
  const BenchmarkPair pair;
  const LineToLineIntegrator integrator(
      pair.model, read_settings<LtlSettings>(pair.model, "line_to_line", &read_ltl_settings,
                                             gauss_points_table(static_cast<int>(state.range(0)))));
  const int capacity = integrator.point_capacity();
  Evaluation evaluation(capacity);
  const auto evaluate = [&](const std::vector<ContactPointHistory>& previous) {
    evaluation.reset(pair);
    evaluation.out.histories.assign(capacity, ContactPointHistory{});
    integrator.evaluate(pair.model, pair.state, pair.candidate, previous, true, 1.0, 0,
                        evaluation.out);
  };
  time_pair_evaluations(state, start, evaluation, evaluate);
}
BENCHMARK_CAPTURE(BM_LineToLine, warm, Start::warm)->ArgName("gauss")->Arg(2)->Arg(5)->Arg(10);
BENCHMARK_CAPTURE(BM_LineToLine, cold, Start::cold)->ArgName("gauss")->Arg(2)->Arg(5)->Arg(10);

// ------------------------------------------------------------------------ all-angle

void all_angle(benchmark::State& state, Start start, double angle) {
  const BenchmarkPair pair(angle);
  const AllAnglePairEvaluator evaluator(
      pair.model,
      read_settings<AllAngleSettings>(pair.model, "all_angle", &read_all_angle_settings));
  const int capacity = evaluator.point_capacity();
  Evaluation evaluation(capacity);
  const auto evaluate = [&](const std::vector<ContactPointHistory>& previous) {
    evaluation.reset(pair);
    evaluator.evaluate(pair.model, pair.state, pair.candidate, previous, true, evaluation.out);
  };
  time_pair_evaluations(state, start, evaluation, evaluate);
}

void BM_AllAngle(benchmark::State& state, Start start) { all_angle(state, start, 1.2); }
BENCHMARK_CAPTURE(BM_AllAngle, warm, Start::warm);
BENCHMARK_CAPTURE(BM_AllAngle, cold, Start::cold);

void BM_AllAngleBlended(benchmark::State& state, Start start) {
  all_angle(state, start, kBlendedAngle);
}
BENCHMARK_CAPTURE(BM_AllAngleBlended, warm, Start::warm);
BENCHMARK_CAPTURE(BM_AllAngleBlended, cold, Start::cold);

// ------------------------------------------------------------------ node-to-surface

NtsElement at_rest(const ElementSurfaceNodes& nodes) {
  NtsElement element;
  element.nodes = nodes;
  element.position_converged = nodes.position;
  return element;
}

void BM_NodeToSurface(benchmark::State& state, Start start) {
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
  const std::vector<NtsPointHistory> none;
  const std::vector<NtsPointHistory>& previous = start == Start::warm ? histories : none;
  const AllocationProbe probe;
  for (auto _ : state) {
    nts_pair_kernel(a, grid, b, kPressurePenalty, previous, options, true, result);
    benchmark::DoNotOptimize(result.tangent.data());
  }
  probe.report(state);
  report(state, grid.point_count(), static_cast<int>(result.active.size()));
  state.counters["projected"] = result.projected;
}
BENCHMARK_CAPTURE(BM_NodeToSurface, warm, Start::warm)
    ->ArgNames({"n_zeta", "n_theta"})
    ->Args({4, 8})
    ->Args({8, 16})
    ->Args({16, 32})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_NodeToSurface, cold, Start::cold)
    ->ArgNames({"n_zeta", "n_theta"})
    ->Args({4, 8})
    ->Args({8, 16})
    ->Args({16, 32})
    ->Unit(benchmark::kMicrosecond);

// ------------------------------------------------------------------ building blocks

void BM_MsmsLocalSolveWarm(benchmark::State& state) {
  const BenchmarkPair pair;
  const MsmsLocalOptions options;
  const MsmsLocalSolution first =
      solve_msms_local_problem(pair.a, pair.b, msms_initial_guess(pair.a, pair.b), false, options);
  const AllocationProbe probe;
  for (auto _ : state) {
    MsmsLocalSolution s = solve_msms_local_problem(pair.a, pair.b, first.c, true, options);
    benchmark::DoNotOptimize(s.gap);
  }
  probe.report(state);
}
BENCHMARK(BM_MsmsLocalSolveWarm);

// The global fallback of the MS-MS local problem on the benchmark pair (called only
// when the local Newton is distrusted, (4.24)): DIRECT-L and BOBYQA on (4.22), and
// one evaluation of the signed distance (4.23) it is made of.
void BM_MsmsGlobalStart(benchmark::State& state) {
  const BenchmarkPair pair;
  const BeamSurface a(pair.a), b(pair.b);
  int evaluations = 0;
  for (auto _ : state) {
    const MsmsGlobalStart start = msms_global_start(a, b, 1.1);
    benchmark::DoNotOptimize(start.c.data());
    evaluations = start.evaluations;
  }
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_MsmsGlobalStart)->Unit(benchmark::kMicrosecond);

void BM_MsmsSurfaceProjection(benchmark::State& state) {
  const BenchmarkPair pair;
  const BeamSurface a(pair.a), b(pair.b);
  const Vec3 p = a.position(0.1, 1.0);
  const AllocationProbe probe;
  for (auto _ : state) {
    const SurfaceProjection projection = project_on_surface(b, p, 1.1);
    benchmark::DoNotOptimize(projection.signed_distance);
  }
  probe.report(state);
}
BENCHMARK(BM_MsmsSurfaceProjection);

void BM_SuperellipsePoint(benchmark::State& state) {
  const SuperellipseSection section(0.15, 0.1, 2.5);
  double theta = 0.3;
  const AllocationProbe probe;
  for (auto _ : state) {
    SectionPoint p = section.point(theta);
    benchmark::DoNotOptimize(p.c.data());
    theta += 1e-9;
  }
  probe.report(state);
}
BENCHMARK(BM_SuperellipsePoint);

}  // namespace
}  // namespace bc
