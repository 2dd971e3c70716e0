// The crossing cantilevers' reference with the contact point off the crossing
// (docs/formulation.md (7.4b)–(7.4d), benchmarks/harness/analytic.hpp):
//  - at small angles it is the leading-order closed form (7.4);
//  - for circles at 90° its point and force are the first-order estimates worked by
//    hand from the bending slopes and the section radius;
//  - MS-MS, which finds the closest point of the deformed superelliptic surfaces,
//    agrees with it where (7.4) is off by percents: flat faces (n = 10, 20) at 90°,
//    whose contact moves towards a corner of the faces' overlap;
//  - with the clamps on one side the point moves far off the crossing (0.1 m at 3°,
//    F 30 % above (7.4)), and MS-MS follows it;
//  - MS-MS agrees with it on crossings of other sections, angles, meshes and penalties
//    than the repository's scenes (a fixed set drawn once at random);
//  - MS-MS with every guard on (face points (5.17)) converges on flat-faced crossings
//    from 0.5° to 45° where one point per pair fails, within 2 % of it;
//  - a point beyond the beams (clamps on the same side at 0.1°) and a penalty ≤ 0 are
//    rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "benchmarks/harness/analytic.hpp"
#include "benchmarks/harness/scene.hpp"

#include "tests/support/scene_press.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

using test_support::press;
using test_support::ScenePress;

Scene stress_scene(const std::string& name) {
  return read_scene(scene_path("stress/" + name + ".toml"));
}

TEST(CrossingContactTest, AtSmallAnglesItIsTheLeadingOrderForm) {
  for (const char* name : {"crossing_angle/circular_1deg", "crossing_angle/elliptic_1deg",
                           "crossing_angle/circular_0p1deg"}) {
    SCOPED_TRACE(name);
    const CrossingCantilevers g = crossing_cantilevers(stress_scene(name));
    const CrossingContact contact = crossing_cantilevers_contact(g, 1e8);
    const double leading = crossing_cantilevers_force(g, 1e8);
    EXPECT_NEAR(contact.force, leading, 1e-7 * leading);
    EXPECT_NEAR(contact.axial_a, g.length_a, 1e-6);
    EXPECT_NEAR(contact.axial_b, g.length_b, 1e-6);
    EXPECT_LT(std::abs(contact.lateral_a), 1e-6);
  }
}

// At 90° (t_A = e_x, t_B = e_y) the tilt of the gap is F (s_A, s_B) with the axial
// slopes s = L²/(2 E I₁) + 1/(2 k G A) at the load points; a circle of radius R
// balances it at the lateral offsets y_A = −R F s_B, y_B = R F s_A (its slope is y/R),
// so each beam is loaded |y| nearer its clamp: to first order the compliance drops by
// c'(L) (|y_A| + |y_B|), c'(L) = L²/(E I₁) + 1/(k G A), and each section's top lies
// y²/(2R) below its ridge there, which takes y²/R off the overlap δ₀.
TEST(CrossingContactTest, CirclesAtNinetyDegreesMoveByRadiusTimesSlope) {
  const Scene scene = stress_scene("crossing_angle/circular_90deg");
  const CrossingCantilevers g = crossing_cantilevers(scene);
  const double penalty = 1e8;
  const CrossingContact contact = crossing_cantilevers_contact(g, penalty);
  const double leading = crossing_cantilevers_force(g, penalty);
  const CrossingCantilever& a = g.beam_a;
  const double radius = a.a;
  const double slope = g.length_a * g.length_a / (2.0 * a.bending) + 0.5 / a.shear;
  const double offset = radius * leading * slope;
  EXPECT_NEAR(contact.lateral_a, -offset, 1e-3 * offset);
  EXPECT_NEAR(contact.lateral_b, offset, 1e-3 * offset);
  EXPECT_NEAR(contact.axial_a, g.length_a - offset, 1e-3 * offset);
  EXPECT_NEAR(contact.axial_b, g.length_b - offset, 1e-3 * offset);
  const double derivative = g.length_a * g.length_a / a.bending + 1.0 / a.shear;
  const double relative =
      derivative * 2.0 * offset / (g.compliance_a + g.compliance_b + 1.0 / penalty) -
      offset * offset / radius / g.overlap;
  EXPECT_NEAR(contact.force / leading - 1.0, relative, 0.02 * relative);
  EXPECT_GT(relative, 4e-5);
}

// Flat faces at 90°: the bending slopes tilt A's top and B's bottom against each other,
// and the closest point moves to where the faint rounding of the n = 10 or 20 section
// balances the tilt, about half-way to a corner of the faces' overlap; (7.4) misses
// this by 4 and 6 %, MS-MS finds it.
TEST(CrossingContactTest, MsmsFindsTheFlatFacesContactOffTheCrossing) {
  for (const auto& [name, leading_off] :
       {std::pair{"flat_faces/n10_90deg", 0.035}, std::pair{"flat_faces/n20_90deg", 0.055}}) {
    SCOPED_TRACE(name);
    const Scene scene = stress_scene(name);
    const CrossingCantilevers g = crossing_cantilevers(scene);
    const CrossingContact contact = crossing_cantilevers_contact(g, 1e8);
    const double leading = crossing_cantilevers_force(g, 1e8);
    EXPECT_GT(contact.force / leading - 1.0, leading_off);
    const ScenePress run = press(scene);
    ASSERT_TRUE(run.result.converged) << run.result.failure;
    const double force = run.force_on_a.norm();
    EXPECT_NEAR(force, contact.force, 5e-4 * contact.force) << "(7.4): " << leading;
    EXPECT_NEAR(run.point_a.x(), contact.point.x(), 1e-3);
    EXPECT_NEAR(run.point_a.y(), contact.point.y(), 1e-3);
  }
}

// Every scene the suites compare against the closed form has a solution of (7.4d),
// for the penalties they run; at angles ≤ 10° of the circular and elliptic sweeps with
// the clamps on opposite sides it differs from (7.4) by less than 10⁻⁵, at 90° by more
// (the tilt grows as sin(θ/2)); with the clamps on the same side it grows as θ falls.
TEST(CrossingContactTest, SolvesForEverySceneTheSuitesCompareWithIt) {
  int scenes = 0;
  for (const char* suite : {"stress", "validation", "accuracy", "default"}) {
    const std::string text =
        read_text(std::string(BEAMCONTACT_SOURCE_DIR "/benchmarks/suites/") + suite + ".toml");
    std::size_t at = 0;
    while ((at = text.find("[[reference]]\nscene = \"", at)) != std::string::npos) {
      at += 23;
      const std::string name = text.substr(at, text.find('"', at) - at);
      const std::size_t next = text.find("[[reference]]", at);
      if (text.substr(at, next - at).find("analytic = \"crossing_cantilevers\"") ==
          std::string::npos) {
        continue;
      }
      SCOPED_TRACE(std::string(suite) + ": " + name);
      ++scenes;
      const CrossingCantilevers g = crossing_cantilevers(read_scene(scene_path(name)));
      for (const double penalty : {1e3, 1e8, 1e12}) {
        const double leading = crossing_cantilevers_force(g, penalty);
        double force = 0.0;
        EXPECT_NO_THROW(force = crossing_cantilevers_contact(g, penalty).force);
        EXPECT_TRUE(std::isfinite(force) && force > 0.0) << force;
        const bool small_angle_sweep = name.find("crossing_angle/") != std::string::npos &&
                                       name.find("same_side") == std::string::npos &&
                                       name.find("90deg") == std::string::npos &&
                                       name.find("30deg") == std::string::npos;
        if (small_angle_sweep) {
          EXPECT_NEAR(force, leading, 1e-5 * leading);
        }
      }
    }
  }
  EXPECT_GE(scenes, 30);
}

// A crossing-cantilever scene of the stress scenes' form (benchmarks/scenes/stress/
// generate.py, crossing_scene): A along x over 1.2 m, B at `degrees` in plan with its
// clamp on the far side, both crossing at 0.98 m from their clamps, the given section
// and mesh, an initial gap of 2 mm and B's clamp pushed down by 2 mm + `overlap`.
struct Crossing {
  double degrees, a, b, n;
  int elements;
  double overlap, penalty;
  std::string msms_table = "";  ///< lines of [contact.msms]
};

Scene crossing_scene(const Crossing& c) {
  const double pi = std::acos(-1.0);
  const double theta = c.degrees * pi / 180.0;
  const double length = 0.98, total = 1.2, z = 2.0 * c.b + 0.002;
  const double tx = -std::cos(theta), ty = std::sin(theta);
  const double sx = length - length * tx, sy = -length * ty;
  char text[4096];
  std::snprintf(text, sizeof text,
                "[scene]\nname = \"crossing\"\n\n"
                "[[material]]\nname = \"steel\"\nE = 2e11\nnu = 0.3\n\n"
                "[[section]]\nname = \"s\"\na = %.17g\nb = %.17g\nn = %.17g\nshear_factor = 0.9\n\n"
                "[[beam]]\nname = \"A\"\nstart = [0.0, 0.0, 0.0]\nend = [%.17g, 0.0, 0.0]\n"
                "elements = %d\nelement_type = \"quadratic\"\nsection = \"s\"\n"
                "material = \"steel\"\nb_axis = [0.0, 0.0, 1.0]\n\n"
                "[[beam]]\nname = \"B\"\nstart = [%.17g, %.17g, %.17g]\n"
                "end = [%.17g, %.17g, %.17g]\nelements = %d\nelement_type = \"quadratic\"\n"
                "section = \"s\"\nmaterial = \"steel\"\nb_axis = [0.0, 0.0, 1.0]\n\n"
                "[[support]]\nnode = \"A.start\"\ndofs = \"all\"\n\n"
                "[[support]]\nnode = \"B.start\"\ndofs = \"all\"\ndriven = true\n\n"
                "[solver]\nmax_iterations = 20\n\n"
                "[[step]]\nname = \"press\"\nend_time = 1.0\nsubsteps = 4\nadaptive = true\n"
                "max_bisections = 3\n  [[step.motion]]\n  node = \"B.start\"\n"
                "  displacement = [0.0, 0.0, %.17g]\n\n"
                "[contact]\nformulation = \"msms\"\npenalty = %.17g\n\n[contact.msms]\n%s\n"
                "[output]\nvtk = false\n",
                c.a, c.b, c.n, total, c.elements, sx, sy, z, sx + total * tx, sy + total * ty, z,
                c.elements, -(0.002 + c.overlap), c.penalty, c.msms_table.c_str());
  return parse_scene(text, "crossing.toml");
}

// With both clamps on one side the two slopes add up and do not cancel as θ falls:
// at 3° the elliptic crossing's point lies 0.1 m before the crossing and F is 30 %
// above (7.4); MS-MS follows it.
TEST(CrossingContactTest, MsmsFollowsThePointFarOffTheCrossingWithTheClampsOnOneSide) {
  for (const auto& [name, above] : {std::pair{"crossing_angle/same_side_elliptic_3deg", 0.2},
                                    std::pair{"crossing_angle/same_side_elliptic_10deg", 0.01},
                                    std::pair{"crossing_angle/same_side_circular_10deg", 0.005}}) {
    SCOPED_TRACE(name);
    const Scene scene = stress_scene(name);
    const CrossingCantilevers g = crossing_cantilevers(scene);
    const double reference = crossing_cantilevers_contact(g, 1e8).force;
    EXPECT_GT(reference / crossing_cantilevers_force(g, 1e8) - 1.0, above);
    const ScenePress run = press(scene);
    ASSERT_TRUE(run.result.converged) << run.result.failure;
    EXPECT_NEAR(run.force_on_a.norm(), reference, 2e-4 * reference);
  }
}

// Drawn once from n ∈ {2, …, 12}, a/b from 1/3 to 3, θ log-uniform in [1°, 90°],
// 12 to 45 elements, δ₀ from 0.3 to 2 mm, ε from 10⁷ to 10⁹ N/m, and kept where MS-MS
// converges (its failures there are near-parallel flat sections, θ ≤ 4°): tall and
// flat sections, 6.6° to 85°. The two flat ones (a/b ≈ 1.8 and 2.9, n = 12) are 2 %
// above (7.4).
TEST(CrossingContactTest, MsmsAgreesOnOtherSectionsAnglesAndMeshes) {
  const Crossing cases[] = {
      {40.27, 0.0387, 0.0693, 3.0, 12, 0.000922, 1e7},
      {6.56, 0.0222, 0.0657, 4.0, 30, 0.000558, 1e8},
      {73.66, 0.0202, 0.01153, 12.0, 30, 0.001106, 1e7},
      {59.81, 0.0396, 0.088, 6.0, 30, 0.001659, 1e7},
      {14.28, 0.019, 0.0567, 8.0, 45, 0.001671, 1e7},
      {51.64, 0.027, 0.0093, 12.0, 30, 0.001869, 1e7},
      {68.55, 0.0226, 0.0181, 8.0, 30, 0.000543, 1e7},
      {19.95, 0.037, 0.0689, 8.0, 45, 0.00178, 1e9},
      {38.78, 0.0377, 0.0151, 2.0, 12, 0.001705, 1e9},
      {77.97, 0.0154, 0.008, 4.0, 45, 0.00199, 1e8},
  };
  for (const Crossing& c : cases) {
    SCOPED_TRACE("θ = " + std::to_string(c.degrees) + "°, n = " + std::to_string(c.n) +
                 ", a = " + std::to_string(c.a) + ", b = " + std::to_string(c.b));
    const Scene scene = crossing_scene(c);
    const CrossingCantilevers g = crossing_cantilevers(scene);
    const double reference = crossing_cantilevers_contact(g, c.penalty).force;
    const ScenePress run = press(scene);
    ASSERT_TRUE(run.result.converged) << run.result.failure;
    EXPECT_NEAR(run.force_on_a.norm(), reference, 5e-4 * reference)
        << "(7.4): " << crossing_cantilevers_force(g, c.penalty);
    if (c.n == 12.0) {
      EXPECT_GT(reference / crossing_cantilevers_force(g, c.penalty), 1.01);
    }
  }
}

// MS-MS with every guard on (ring points blended from 11° to 20°, face points on flat
// pairs up to 60°, the global fallback) on flat-faced crossings the repository's scenes
// do not contain, where the single point's local problem fails (n = 20 at 12° and 15°)
// or failed inside a narrower face-point blend (n = 14 and the 2:1 section at 12°), and
// from 0.5° to 45°. The face points spread the contact over the faces' overlap with an
// area penalty, softer than one point's ε, so the force falls below the one-point
// closed form (7.4d) as the overlap shrinks: measured −6.1e-4 to −1.9e-3 at 12° and
// 15°, −1.4e-2 at 45°; at 0.5°, where the patch runs along the beams, +2.4e-3.
TEST(CrossingContactTest, MsmsWithEveryGuardConvergesOnFlatFacesAtAnyAngle) {
  const std::string every_guard =
      "multi_point = 4\nface_points = 32\nmulti_point_full_angle = 11.0\n"
      "multi_point_off_angle = 20.0\nglobal_fallback = true\n";
  const Crossing cases[] = {
      {12.0, 0.03, 0.03, 20.0, 30, 0.001, 1e8, every_guard},
      {15.0, 0.03, 0.03, 20.0, 30, 0.001, 1e8, every_guard},
      {12.0, 0.03, 0.03, 14.0, 30, 0.001, 1e8, every_guard},
      {12.0, 0.04, 0.02, 10.0, 30, 0.001, 1e8, every_guard},
      {0.5, 0.03, 0.03, 20.0, 30, 0.001, 1e8, every_guard},
      {45.0, 0.03, 0.03, 8.0, 30, 0.001, 1e8, every_guard},
  };
  for (const Crossing& c : cases) {
    SCOPED_TRACE("θ = " + std::to_string(c.degrees) + "°, n = " + std::to_string(c.n) +
                 ", a = " + std::to_string(c.a) + ", b = " + std::to_string(c.b));
    const Scene scene = crossing_scene(c);
    const double reference =
        crossing_cantilevers_contact(crossing_cantilevers(scene), c.penalty).force;
    const ScenePress run = press(scene);
    ASSERT_TRUE(run.result.converged) << run.result.failure;
    EXPECT_NEAR(run.force_on_a.norm(), reference, 2e-2 * reference);
  }
  // The same n = 20 crossing at 12° with one point per pair stops.
  const Crossing single{12.0, 0.03, 0.03, 20.0, 30, 0.001, 1e8};
  EXPECT_FALSE(press(crossing_scene(single)).result.converged);
}

// With both clamps on the same side the slopes add up and the point moves by about
// 2 φ h/θ² (docs/formulation.md): at 0.1° that is beyond the beams, which (7.4d) says
// rather than answer; a penalty ≤ 0 is rejected too.
TEST(CrossingContactTest, RejectsWhatItCannotAnswer) {
  const CrossingCantilevers same_side =
      crossing_cantilevers(stress_scene("crossing_angle/same_side_circular_0p1deg"));
  try {
    crossing_cantilevers_contact(same_side, 1e8);
    ADD_FAILURE() << "the point of the same-side crossing at 0.1° is not on the beams";
  } catch (const std::invalid_argument& error) {
    const std::string what = error.what();
    EXPECT_TRUE(what.find("beyond") != std::string::npos ||
                what.find("not found") != std::string::npos)
        << what;
  }
  const CrossingCantilevers g = crossing_cantilevers(stress_scene("crossing_angle/circular_90deg"));
  EXPECT_THROW(crossing_cantilevers_contact(g, 0.0), std::invalid_argument);
  EXPECT_THROW(crossing_cantilevers_contact(g, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace bc
