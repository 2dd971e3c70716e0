// MS-MS local problem over a seeded random sweep of straight superelliptical element
// pairs (docs/formulation.md §4, "The pose sweep"): every solve either agrees with the
// exact gap of the unbounded prisms (tests/support/prism_gap_oracle.hpp, (4.19)–(4.21))
// or carries a status that explains why it may not, and every `converged` solution has
// a zero scaled residual at the returned point. Separated and penetrating poses, n from
// 2 to 20, a/b from 1 to 5, crossing angles from 90° down to 0.1° and parallel, each
// solved without history, by continuation from a perturbed root and from the exact root.
#include "formulations/msms/msms_contact.hpp"
#include "formulations/msms/msms_local_problem.hpp"
#include "formulations/msms/msms_local_problem_internal.hpp"
#include "formulations/search/convex_distance.hpp"
#include "tests/support/prism_gap_oracle.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace bc {
namespace {

using test_support::PrismGapReference;
using test_support::StraightPrism;

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;
constexpr int kPoses = 10000;
constexpr std::uint64_t kSeed = 20261220;
// Agreement of the gap with the oracle, relative to the section size ℓ of the pair.
constexpr double kGapTolerance = 1e-9;
// A pose counts as "inside" when both true contact points have |ζ| ≤ this, as
// "outside" when one has |ζ| ≥ kOutsideZeta (beyond 1 + ζ_pn = 1.1, (6.5)).
constexpr double kInsideZeta = 0.95;
constexpr double kOutsideZeta = 1.2;

// Distributions written out (independent of the standard library's implementations).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}
int uniform_index(std::mt19937_64& rng, int count) {
  return std::min(count - 1, static_cast<int>(uniform01(rng) * count));
}
Vec3 unit_vector(std::mt19937_64& rng) {
  const double z = uniform(rng, -1.0, 1.0);
  const double phi = uniform(rng, 0.0, 2.0 * kPi);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}
// Section frame with axis e3 = t and e1 at a random angle about it.
Mat3 random_frame(std::mt19937_64& rng, const Vec3& t) {
  const Vec3 u = t.unitOrthogonal();
  const Vec3 w = t.cross(u);
  const double twist = uniform(rng, 0.0, 2.0 * kPi);
  Mat3 frame;
  frame.col(0) = std::cos(twist) * u + std::sin(twist) * w;
  frame.col(1) = t.cross(frame.col(0));
  frame.col(2) = t;
  return frame;
}

// Angle buckets of the summary table (degrees, upper bounds inclusive); the last is parallel.
constexpr std::array<double, 8> kBucketHigh{90.0, 30.0, 10.0, 5.0, 2.0, 1.0, 0.5, 0.0};
constexpr std::array<double, 8> kBucketLow{30.0, 10.0, 5.0, 2.0, 1.0, 0.5, 0.1, 0.0};
constexpr std::array<const char*, 8> kBucketName{"90-30", "30-10", "10-5",    "5-2",
                                                 "2-1",   "1-0.5", "0.5-0.1", "parallel"};

struct SectionPalette {
  std::vector<std::unique_ptr<SuperellipseSection>> sections;
  SectionPalette() {
    // The torsion constant makes a section costly to build: a palette, not one per pose.
    for (double n : {2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0}) {
      for (double ratio : {1.0, 1.5, 2.0, 3.0, 4.0, 5.0}) {
        sections.push_back(std::make_unique<SuperellipseSection>(0.1 * ratio, 0.1, n));
      }
    }
  }
};

struct Pose {
  int bucket = 0;
  double angle = 0.0;  // rad
  bool inside = true;  // both true contact points well inside (else: one well outside)
  StraightPrism a, b;
  const SuperellipseSection* section_a = nullptr;
  const SuperellipseSection* section_b = nullptr;
  PrismGapReference reference;
  double size = 0.0;                                               // ℓ
  double built_gap = 0.0, built_zeta_a = 0.0, built_zeta_b = 0.0;  // crossing: as constructed
};

ElementSurfaceNodes nodes_of(const StraightPrism& prism, const SuperellipseSection* section) {
  ElementSurfaceNodes nodes;
  nodes.position = {prism.centre - prism.half_length * prism.frame.col(2),
                    prism.centre + prism.half_length * prism.frame.col(2)};
  nodes.rotation_converged = {prism.frame, prism.frame};
  nodes.alpha = {Vec3::Zero(), Vec3::Zero()};
  nodes.section = section;
  return nodes;
}

StraightPrism prism_of(const SuperellipseSection& section, const Mat3& frame, double half_length) {
  StraightPrism prism;
  prism.frame = frame;
  prism.half_length = half_length;
  prism.a = section.a();
  prism.b = section.b();
  prism.n = section.n();
  return prism;
}

// Signed magnitude 10^U(−5, 0) of a separated gap or a penetration depth.
double log_uniform_fraction(std::mt19937_64& rng) {
  return std::pow(10.0, uniform(rng, -5.0, 0.0));
}

Pose make_pose(std::mt19937_64& rng, const SectionPalette& palette, int index) {
  Pose pose;
  pose.bucket = index % static_cast<int>(kBucketHigh.size());
  const bool parallel = kBucketHigh[pose.bucket] == 0.0;
  pose.angle =
      parallel ? 0.0
               : kDegree * kBucketLow[pose.bucket] *
                     std::pow(kBucketHigh[pose.bucket] / kBucketLow[pose.bucket], uniform01(rng));
  const int count = static_cast<int>(palette.sections.size());
  pose.section_a = palette.sections[uniform_index(rng, count)].get();
  pose.section_b = palette.sections[uniform_index(rng, count)].get();
  pose.size = std::max(
      {pose.section_a->a(), pose.section_a->b(), pose.section_b->a(), pose.section_b->b()});
  const Vec3 ta = unit_vector(rng);
  const Vec3 w = ta.unitOrthogonal();
  const double spin = uniform(rng, 0.0, 2.0 * kPi);
  const Vec3 across = std::cos(spin) * w + std::sin(spin) * ta.cross(w);
  Vec3 tb = std::cos(pose.angle) * ta + std::sin(pose.angle) * across;
  if (parallel && uniform01(rng) < 0.5) tb = -ta;  // B numbered against A
  const double ha = uniform(rng, 1.5, 6.0) * pose.size;
  const double hb = uniform(rng, 1.5, 6.0) * pose.size;
  pose.a = prism_of(*pose.section_a, random_frame(rng, ta), ha);
  pose.b = prism_of(*pose.section_b, random_frame(rng, tb.normalized()), hb);
  const bool penetrating = uniform01(rng) < 0.5;
  if (parallel) {
    const Vec3 u = random_frame(rng, ta).col(0);
    const double reach = u.dot(test_support::section_support(pose.a, u)) +
                         u.dot(test_support::section_support(pose.b, u));
    const double spread = penetrating ? uniform(rng, 0.4, 1.0) : uniform(rng, 1.0, 1.3);
    const double axial = uniform(rng, -0.5, 0.5) * std::min(ha, hb);
    pose.b.centre = spread * reach * u + axial * ta;
    pose.reference = test_support::parallel_prism_gap(pose.a, pose.b);
    const double overlap_middle = 0.5 * (std::max(-ha, axial - hb) + std::min(ha, axial + hb));
    pose.reference.zeta_a = overlap_middle / ha;
    pose.reference.zeta_b = (tb.dot(ta) > 0.0 ? 1.0 : -1.0) * (overlap_middle - axial) / hb;
    return pose;
  }
  Vec3 m = ta.cross(tb).normalized();
  if (uniform01(rng) < 0.5) m = -m;
  double zeta_a = uniform(rng, -kInsideZeta, kInsideZeta);
  double zeta_b = uniform(rng, -kInsideZeta, kInsideZeta);
  if (uniform01(rng) < 0.15) {
    pose.inside = false;
    const double out = (uniform01(rng) < 0.5 ? -1.0 : 1.0) * uniform(rng, kOutsideZeta, 2.0);
    const int which = uniform_index(rng, 3);
    if (which != 1) zeta_a = out;
    if (which != 0) zeta_b = (uniform01(rng) < 0.5 ? -1.0 : 1.0) * uniform(rng, kOutsideZeta, 2.0);
  }
  const Vec3 pa = test_support::section_support(pose.a, m);
  const Vec3 pb = test_support::section_support(pose.b, -m);
  const double reach = std::min(m.dot(pa), -m.dot(pb));
  const double gap = penetrating ? -0.6 * reach * log_uniform_fraction(rng)
                                 : 0.5 * pose.size * log_uniform_fraction(rng);
  const Vec3 point_b = zeta_a * ha * ta + pa + gap * m;
  pose.b.centre = point_b - pb - zeta_b * hb * tb;
  pose.reference = test_support::crossing_prism_gap(pose.a, pose.b);
  pose.built_gap = gap;
  pose.built_zeta_a = zeta_a;
  pose.built_zeta_b = zeta_b;
  return pose;
}

enum class Start { scratch, continuation, exact };
constexpr std::array<const char*, 3> kStartName{"scratch", "continuation", "exact"};

// The outcome of one solve: "agree" or the reason of the disagreement.
enum class Outcome {
  agree,                // status converged / near_parallel, r = 0, gap = reference
  outside_agree,        // true point outside, status outside_element
  other_root,           // parallel penetration: another critical point of the 2-D problem
  converged_residual,   // `converged` with a non-zero residual at the returned point
  converged_wrong_gap,  // `converged`, r = 0, wrong gap
  acting_wrong,         // near_parallel acting with a wrong gap
  lost_contact,         // true point inside, no acting/agreeing result (status explains)
  wrong_in_outside,     // true point outside but the solution reports a contact
};
constexpr int kOutcomeCount = 8;
constexpr std::array<const char*, kOutcomeCount> kOutcomeName{
    "agree",          "outside_agree", "other_root",   "converged_residual",
    "conv_wrong_gap", "acting_wrong",  "lost_contact", "wrong_in_outside"};
bool is_failure(Outcome outcome) {
  return outcome != Outcome::agree && outcome != Outcome::outside_agree &&
         outcome != Outcome::other_root;
}

double scaled_residual(const BeamSurface& a, const BeamSurface& b, const Eigen::Vector4d& c) {
  const internal::MsmsLocalEvaluation ev = internal::evaluate_msms_local(a, b, c);
  return internal::msms_column_scaling(ev).cwiseProduct(ev.residual).cwiseAbs().maxCoeff();
}

double residual_tolerance(const BeamSurface& a, const BeamSurface& b, const Eigen::Vector4d& c,
                          const MsmsLocalOptions& options, double size) {
  return std::max(options.tolerance * size,
                  64.0 * std::numeric_limits<double>::epsilon() *
                      (a.position(c[0], c[1]).norm() + b.position(c[2], c[3]).norm()));
}

Outcome judge(const Pose& pose, const BeamSurface& a, const BeamSurface& b,
              const MsmsLocalSolution& s, const MsmsLocalOptions& options) {
  const double residual = scaled_residual(a, b, s.c);
  const bool zero_residual = residual <= residual_tolerance(a, b, s.c, options, pose.size);
  const double tolerance = kGapTolerance * pose.size;
  const bool right_gap = std::abs(s.gap - pose.reference.gap) <= tolerance;
  if (s.status == LocalStatus::converged && !zero_residual) return Outcome::converged_residual;
  if (!pose.inside) {
    if (s.status == LocalStatus::outside_element) return Outcome::outside_agree;
    return s.in_contact || s.status == LocalStatus::converged ? Outcome::wrong_in_outside
                                                              : Outcome::lost_contact;
  }
  const bool solved = s.status == LocalStatus::converged ||
                      (s.status == LocalStatus::near_parallel && zero_residual);
  if (solved && right_gap) return Outcome::agree;
  if (solved && pose.angle == 0.0) {
    for (double other : pose.reference.other_maxima) {
      if (std::abs(s.gap - other) <= tolerance) return Outcome::other_root;
    }
  }
  if (s.status == LocalStatus::converged) return Outcome::converged_wrong_gap;
  if (solved && s.in_contact) return Outcome::acting_wrong;
  return Outcome::lost_contact;
}

struct Tally {
  std::array<std::array<std::array<int, kLocalStatusCount>, 3>, 8> status{};
  std::array<std::array<std::array<int, kOutcomeCount>, 3>, 8> outcome{};
  int converged = 0;
  double worst_converged_residual = 0.0;  // / tolerance
  double worst_agree_gap_error = 0.0;     // / ℓ
  int global_searches = 0;                // the fallback (4.22)–(4.24) was called
  int global_recoveries = 0;              // and replaced the local Newton's result
  int global_recoveries_disagreeing = 0;  // of those, not agreeing with the oracle
};

int status_index(LocalStatus status) { return static_cast<int>(status); }

// A reproducible record of one disagreement.
std::string describe(int index, Start start, const Pose& pose, const MsmsLocalSolution& s,
                     Outcome outcome) {
  std::ostringstream text;
  text << std::setprecision(6) << "pose " << index << " (" << kStartName[static_cast<int>(start)]
       << "): " << kOutcomeName[static_cast<int>(outcome)] << ", status " << to_string(s.status)
       << ", angle " << pose.angle / kDegree << " deg, n " << pose.section_a->n() << "/"
       << pose.section_b->n() << ", a/b " << pose.section_a->a() / pose.section_a->b() << "/"
       << pose.section_b->a() / pose.section_b->b() << ", gap " << s.gap << " vs "
       << pose.reference.gap << " (l = " << pose.size << "), zeta " << s.c[0] << ", " << s.c[2]
       << " vs " << pose.reference.zeta_a << ", " << pose.reference.zeta_b << ", iterations "
       << s.iterations << ", nA.nB " << s.normal_a.dot(s.normal_b) << ", mu "
       << s.near_parallel_measure << ", r = 0 " << s.residual_converged << ", acts "
       << s.in_contact;
  return text.str();
}

TEST(MsmsPoseSweepTest, OracleReproducesTheConstructedPoses) {
  // The crossing poses are built from a chosen gap and contact point; the oracle must
  // give them back, and GJK on the finite prisms must bracket the separated ones.
  SectionPalette palette;
  std::mt19937_64 rng(kSeed + 1);
  int checked_gjk = 0;
  for (int index = 0; index < 400; ++index) {
    const Pose pose = make_pose(rng, palette, index);
    if (pose.angle == 0.0) continue;
    const double gap_tolerance = 1e-12 * pose.size;
    // Conditioning of the axial positions: about 1/sin(angle).
    const double zeta_tolerance = 1e-13 / std::sin(pose.angle);
    EXPECT_NEAR(pose.reference.gap, pose.built_gap, gap_tolerance) << index;
    EXPECT_NEAR(pose.reference.zeta_a, pose.built_zeta_a, zeta_tolerance) << index;
    EXPECT_NEAR(pose.reference.zeta_b, pose.built_zeta_b, zeta_tolerance) << index;
    if (!pose.inside) continue;
    if (pose.reference.gap > 0.0) {
      PrismGeometry a, b;
      for (auto [geometry, prism] : {std::pair{&a, &pose.a}, std::pair{&b, &pose.b}}) {
        geometry->start = prism->centre - prism->half_length * prism->frame.col(2);
        geometry->end = prism->centre + prism->half_length * prism->frame.col(2);
        geometry->rotation = prism->frame;
        geometry->a = prism->a;
        geometry->b = prism->b;
        geometry->n = prism->n;
      }
      const ConvexDistanceResult gjk = convex_prism_distance(a, b);
      ASSERT_TRUE(gjk.ok && gjk.separated) << index;
      EXPECT_GE(pose.reference.gap, gjk.lower_bound - gap_tolerance) << index;
      EXPECT_LE(pose.reference.gap, gjk.distance + 1e-10 * pose.size) << index;
      ++checked_gjk;
    }
    EXPECT_LE(std::abs(pose.reference.zeta_a), kInsideZeta + 1e-9) << index;
    EXPECT_LE(std::abs(pose.reference.zeta_b), kInsideZeta + 1e-9) << index;
  }
  EXPECT_GT(checked_gjk, 100);
  // Parallel: concentric equal circles overlap by the diameter; offset circles exactly.
  StraightPrism a;
  a.a = a.b = 0.1;
  StraightPrism b = a;
  b.centre = Vec3(0.3, 0.4, 0.7);
  EXPECT_NEAR(test_support::parallel_prism_gap(a, b).gap, 0.5 - 0.2, 1e-15);
  b.centre = Vec3(0.03, 0.04, -0.2);
  EXPECT_NEAR(test_support::parallel_prism_gap(a, b).gap, 0.05 - 0.2, 1e-15);
  // Two squares (n large) side by side, offset along a face normal: the face gap.
  a.n = b.n = 20.0;
  b.centre = Vec3(0.25, 0.0, 0.0);
  EXPECT_NEAR(test_support::parallel_prism_gap(a, b).gap, 0.05, 1e-12);
}

TEST(MsmsPoseSweepTest, EverySolveAgreesWithTheExactGapOrExplainsWhy) {
  SectionPalette palette;
  std::mt19937_64 rng(kSeed);
  MsmsLocalOptions options;
  options.zeta_tolerance = kPossibleNeighbourZeta;
  options.global_fallback = true;  // (4.22)–(4.24), off by default in the contact
  Tally tally;
  std::vector<std::string> failures;           // crossing axes: none allowed
  std::vector<std::string> parallel_failures;  // parallel axes: the known limitation below
  for (int index = 0; index < kPoses; ++index) {
    const Pose pose = make_pose(rng, palette, index);
    const ElementSurfaceNodes na = nodes_of(pose.a, pose.section_a);
    const ElementSurfaceNodes nb = nodes_of(pose.b, pose.section_b);
    const BeamSurface a(na);
    const BeamSurface b(nb);
    const Eigen::Vector4d exact(pose.reference.zeta_a, pose.reference.theta_a,
                                pose.reference.zeta_b, pose.reference.theta_b);
    const Eigen::Vector4d perturbation(uniform(rng, -0.2, 0.2), uniform(rng, -0.15, 0.15),
                                       uniform(rng, -0.2, 0.2), uniform(rng, -0.15, 0.15));
    for (Start start : {Start::scratch, Start::continuation, Start::exact}) {
      if (start != Start::scratch && !pose.inside) continue;
      Eigen::Vector4d c0 = msms_initial_guess(na, nb);
      bool was_penetrating = false;
      if (start != Start::scratch) {
        c0 = start == Start::exact ? exact : Eigen::Vector4d(exact + perturbation);
        c0[1] = wrap_angle(c0[1]);
        c0[3] = wrap_angle(c0[3]);
        was_penetrating = pose.reference.gap < 0.0;
      }
      const MsmsLocalSolution s = solve_msms_local_problem(na, nb, c0, was_penetrating, options);
      const Outcome outcome = judge(pose, a, b, s, options);
      const int k = static_cast<int>(start);
      ++tally.status[pose.bucket][k][status_index(s.status)];
      ++tally.outcome[pose.bucket][k][static_cast<int>(outcome)];
      if (s.status == LocalStatus::converged) {
        ++tally.converged;
        tally.worst_converged_residual = std::max(
            tally.worst_converged_residual,
            scaled_residual(a, b, s.c) / residual_tolerance(a, b, s.c, options, pose.size));
      }
      if (outcome == Outcome::agree) {
        tally.worst_agree_gap_error =
            std::max(tally.worst_agree_gap_error, std::abs(s.gap - pose.reference.gap) / pose.size);
      }
      tally.global_searches += s.global_search ? 1 : 0;
      tally.global_recoveries += s.global_search_recovered ? 1 : 0;
      tally.global_recoveries_disagreeing += s.global_search_recovered && is_failure(outcome);
      if (is_failure(outcome)) {
        (pose.angle == 0.0 ? parallel_failures : failures)
            .push_back(describe(index, start, pose, s, outcome));
      }
    }
  }
  std::ostringstream table;
  table << "MS-MS pose sweep, " << kPoses << " poses (seed " << kSeed << ")\n";
  table << std::left << std::setw(9) << "angle" << std::setw(13) << "start";
  for (LocalStatus status : kAllLocalStatuses) table << std::setw(20) << to_string(status);
  table << "| ";
  for (int o = 0; o < kOutcomeCount; ++o) table << std::setw(19) << kOutcomeName[o];
  table << "\n";
  for (std::size_t bucket = 0; bucket < kBucketHigh.size(); ++bucket) {
    for (int k = 0; k < 3; ++k) {
      table << std::setw(9) << kBucketName[bucket] << std::setw(13) << kStartName[k];
      for (LocalStatus status : kAllLocalStatuses) {
        table << std::setw(20) << tally.status[bucket][k][status_index(status)];
      }
      table << "| ";
      for (int o = 0; o < kOutcomeCount; ++o) table << std::setw(19) << tally.outcome[bucket][k][o];
      table << "\n";
    }
  }
  table << "converged solves " << tally.converged << ", worst scaled residual / tolerance "
        << tally.worst_converged_residual << "; worst |gap error|/l of agreeing solves "
        << tally.worst_agree_gap_error << "\n"
        << "global fallback: called " << tally.global_searches << ", recovered "
        << tally.global_recoveries << " (disagreeing " << tally.global_recoveries_disagreeing
        << ")\n"
        << "disagreements: crossing axes " << failures.size() << ", parallel axes "
        << parallel_failures.size() << " (known limitation)\n";
  std::cout << table.str();
  for (std::size_t k = 0; k < failures.size() && k < 40; ++k) std::cout << failures[k] << "\n";
  for (std::size_t k = 0; k < parallel_failures.size() && k < 10; ++k) {
    std::cout << parallel_failures[k] << "\n";
  }
  EXPECT_LE(tally.worst_converged_residual, 1.0);
  EXPECT_TRUE(failures.empty()) << failures.size() << " unexplained disagreements";
  // The global fallback (4.22)–(4.24) is called on the solves Newton fails and what it
  // returns agrees with the oracle: without it 51 parallel solves were lost, with it 9.
  EXPECT_GE(tally.global_recoveries, 40);
  EXPECT_EQ(tally.global_recoveries_disagreeing, 0);
  // Known limitation (docs/formulation.md §4, "The pose sweep"): penetrating parallel
  // pairs without history whose least-penetration root is reached from none of the
  // starts end on a deeper root (`near_parallel`, acting) or, after the fallback,
  // still without one. None of these is `converged` (the residual check above). The
  // count depends on the compiler's floating point: of 3750 parallel solves, 65 without
  // the fallback and 23 with it (14 deeper roots, 9 lost) with GCC 12 -O3; 27 with it
  // with clang 14 -O1 and the sanitizers (the crossing-axes count was 0 there too). The
  // ceiling holds both and may only go down.
  EXPECT_LE(parallel_failures.size(), 30u) << "parallel: " << parallel_failures.size();
}

}  // namespace
}  // namespace bc
