// The certificate of an MS-MS gap (formulations/search/contact_certificate.hpp,
// docs/formulation.md (7.10)–(7.12)) on configurations whose exact gap is known:
// straight crossing circular and elliptic prisms (separated and overlapping),
// overlapping parallel prisms (where FCL's EPA aborts), and a twisted element,
// whose surface (3.6) at mid-element has the radius r cos(φ/2).
#include "formulations/search/contact_certificate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "beams/model.hpp"
#include "beams/model_state.hpp"

namespace bc {
namespace {

constexpr double kLength = 2.0;

// Beam "a" along x through the origin, beam "b" along `b_direction` through
// (0, 0, height), one linear element each; sections (a, b) with b along global z.
Model crossing_model(double semi_a, double semi_b, double height, const Vec3& b_direction) {
  Model model;
  model.materials.push_back({"steel", 2.0e11, 0.3});
  model.sections.push_back({"section", SuperellipseSection(semi_a, semi_b, 2.0)});
  add_straight_beam(model, "a", Vec3(-0.5 * kLength, 0.0, 0.0), Vec3(0.5 * kLength, 0.0, 0.0), 1,
                    ElementType::linear, 0, 0, Vec3::UnitZ());
  const Vec3 centre(0.0, 0.0, height);
  add_straight_beam(model, "b", centre - 0.5 * kLength * b_direction,
                    centre + 0.5 * kLength * b_direction, 1, ElementType::linear, 0, 0,
                    Vec3::UnitZ());
  return model;
}

ContactReport report_at_centre(double gap, double top_of_a, double height, double bottom_of_b) {
  ContactReport report;
  report.beam_a = 0;
  report.element_a = 0;
  report.beam_b = 1;
  report.element_b = 0;
  report.gap = gap;
  report.point_a = Vec3(0.0, 0.0, top_of_a);
  report.point_b = Vec3(0.0, 0.0, height - bottom_of_b);
  return report;
}

TEST(ContactCertificateTest, StraightCrossingPrismsGiveTheExactGap) {
  for (const double semi_b : {0.1, 0.06}) {  // circular, elliptic (b along z)
    for (const double exact_gap : {0.01, -0.004}) {
      const double semi_a = 0.1;
      const double height = 2.0 * semi_b + exact_gap;
      const Model model = crossing_model(semi_a, semi_b, height, Vec3::UnitY());
      const ModelState state = initial_state(model);
      const ContactCertificate certificate =
          certify_msms_contact(model, state, report_at_centre(exact_gap, semi_b, height, semi_b));
      ASSERT_EQ(certificate.method, CertificateMethod::prism_gjk) << certificate.skipped_reason;
      EXPECT_NEAR(certificate.independent_gap, exact_gap, 1e-10) << semi_b;
      EXPECT_LT(certificate.tolerance, 1e-8);
      EXPECT_FALSE(certificate.above_tolerance());
      // A wrong MS-MS gap is caught.
      const ContactCertificate wrong = certify_msms_contact(
          model, state, report_at_centre(exact_gap + 1e-6, semi_b, height, semi_b));
      EXPECT_TRUE(wrong.above_tolerance());
      EXPECT_NEAR(wrong.disagreement, 1e-6, 1e-10);
    }
  }
}

TEST(ContactCertificateTest, OverlappingParallelPrismsAreCertifiedWithoutEpa) {
  const double radius = 0.1;
  const double exact_gap = -0.002;
  const double height = 2.0 * radius + exact_gap;
  const Model model = crossing_model(radius, radius, height, Vec3::UnitX());
  const ModelState state = initial_state(model);
  const ContactCertificate certificate =
      certify_msms_contact(model, state, report_at_centre(exact_gap, radius, height, radius));
  ASSERT_EQ(certificate.method, CertificateMethod::prism_gjk) << certificate.skipped_reason;
  EXPECT_NEAR(certificate.independent_gap, exact_gap, 1e-10);
  EXPECT_FALSE(certificate.above_tolerance());
}

TEST(ContactCertificateTest, TwistedElementIsCertifiedWithinTheTessellationBound) {
  const double radius = 0.1;
  const double twist = 0.3;  // rotation of a's second node about its axis [rad]
  const double mid_radius = radius * std::cos(0.5 * twist);
  for (const double exact_gap : {0.005, -0.001}) {
    const double height = mid_radius + radius + exact_gap;
    const Model model = crossing_model(radius, radius, height, Vec3::UnitY());
    ModelState state = initial_state(model);
    const int node = model.beams[0].nodes.back();
    state.rotation_converged[node] =
        Eigen::AngleAxisd(twist, Vec3::UnitX()).toRotationMatrix() * state.rotation_converged[node];
    const ContactCertificate certificate =
        certify_msms_contact(model, state, report_at_centre(exact_gap, mid_radius, height, radius));
    ASSERT_TRUE(certificate.checked()) << certificate.skipped_reason;
    EXPECT_EQ(certificate.method, exact_gap > 0.0 ? CertificateMethod::tessellation_bvh
                                                  : CertificateMethod::tessellation_hull);
    EXPECT_LE(certificate.disagreement, certificate.tolerance) << exact_gap;
    EXPECT_FALSE(certificate.above_tolerance());
    if (exact_gap > 0.0) {
      // Separated: the mesh distance, within δ_A + δ_B of the surfaces (7.10).
      EXPECT_LT(certificate.tolerance, 2e-3 * radius);
      EXPECT_GT(certificate.disagreement, 0.0);
    } else {
      // Overlapping: the hull of a twisted circular element is the full cylinder of
      // radius r, so the certified value is a bound, r (1 − cos(φ/2)) deeper.
      EXPECT_NEAR(certificate.independent_gap, exact_gap - (radius - mid_radius), 2e-3 * radius);
    }
  }
}

TEST(ContactCertificateTest, TessellationBoundShrinksQuadraticallyWithTheGrid) {
  const SuperellipseSection circle(0.1, 0.1, 2.0);
  const Mat3 identity = Mat3::Identity();
  const double coarse = tessellation_error_bound(circle, identity, identity, 48, 16);
  const double fine = tessellation_error_bound(circle, identity, identity, 96, 16);
  // Untwisted circle: 1.25 r Δθ²/8, the chordal deviation r(1 − cos(Δθ/2)) with a margin.
  const double d_theta = 2.0 * std::numbers::pi / 48.0;
  EXPECT_NEAR(coarse, 1.25 * 0.1 * d_theta * d_theta / 8.0, 1e-12);
  EXPECT_GT(coarse, 0.1 * (1.0 - std::cos(0.5 * d_theta)));
  EXPECT_NEAR(fine / coarse, 0.25, 1e-12);
}

TEST(ContactCertificateTest, BeyondAnElementEndIsSkippedWithAReason) {
  const Model model = crossing_model(0.1, 0.1, 0.21, Vec3::UnitY());
  ContactReport report = report_at_centre(0.01, 0.1, 0.21, 0.1);
  report.zeta_a = 1.02;
  const ContactCertificate certificate = certify_msms_contact(model, initial_state(model), report);
  EXPECT_FALSE(certificate.checked());
  EXPECT_FALSE(certificate.above_tolerance());
  EXPECT_NE(certificate.skipped_reason.find("element end"), std::string::npos);
}

// A ring point (multi-point MS-MS, point > 0) carries the gap of A's section at a fixed
// ζ_A, not the pair's closest approach: skipped with that reason, never a disagreement,
// while the same report as the pair's single point (point 0) is checked.
TEST(ContactCertificateTest, RingPointsAreSkippedWithAReason) {
  const Model model = crossing_model(0.1, 0.1, 0.21, Vec3::UnitY());
  ContactReport report = report_at_centre(0.01, 0.1, 0.21, 0.1);
  EXPECT_TRUE(certify_msms_contact(model, initial_state(model), report).checked());
  report.point = 2;
  const ContactCertificate ring = certify_msms_contact(model, initial_state(model), report);
  EXPECT_FALSE(ring.checked());
  EXPECT_FALSE(ring.above_tolerance());
  EXPECT_NE(ring.skipped_reason.find("ring point"), std::string::npos);
}

}  // namespace
}  // namespace bc
