// Certificate of the gap of one active MS-MS contact by an independent distance
// computation (docs/formulation.md §7, "Certificate of an MS-MS gap", (7.10)–(7.12)).
//
// The two elements' surfaces (3.6) are rebuilt at the committed state. Then:
//   * both elements straight with equal end rotations (middle node of a 3-node
//     element within 1e-9 L of the chord, end rotation tensors equal within 1e-9):
//     each is an exact section prism with the support function (7.5) ("prism_gjk");
//   * otherwise each lateral surface is tessellated into 2 n_θ n_ζ triangles whose
//     vertices lie on Γ, within δ (7.10) of Γ. When the convex hulls of the vertex
//     sets are apart: FCL's BVH distance (OBBRSS) of the two meshes
//     ("tessellation_bvh"), certified to δ_A + δ_B. Otherwise the signed gap of
//     the hulls ("tessellation_hull"), each hull within δ + h (7.11) of its body.
// Signed gap of two convex bodies (7.12): FCL's GJKDistance when they are apart;
// when they overlap, the maximum over unit v of −h_A(v) − h_B(−v) by ascent on
// the sphere (a certified lower bound of the signed gap, equal to it at the
// maximum). FCL's EPA is never called: it aborts in ComputeVisiblePatch on some
// overlapping near-parallel bodies (the hulls of the paper's case 2 did), so no
// contact is skipped for being parallel.
//
// Units: lengths in metres.
#pragma once

#include <string>
#include <string_view>

#include "beams/model.hpp"
#include "beams/model_state.hpp"
#include "formulations/contact_formulation.hpp"
#include "formulations/msms/msms_contact.hpp"

namespace bc {

enum class CertificateMethod { skipped, prism_gjk, tessellation_bvh, tessellation_hull };
inline constexpr int kCertificateMethodCount = 4;
std::string_view to_string(CertificateMethod method);

struct CertificateSettings {
  int theta_points = 96;             ///< n_θ, triangles around the section, ≥ 8
  int zeta_points = 16;              ///< n_ζ, stations along the element, ≥ 1
  double straight_tolerance = 1e-9;  ///< relative: chord deviation / L, rotation difference
  /// Slack for the MS-MS local solve and GJK, relative to the larger section
  /// bounding radius: added to every tolerance.
  double solver_slack = 1e-8;
  /// The element surfaces the contacts were computed on ([contact.msms] surface).
  MsmsSurface surface = MsmsSurface::chord;
};

struct ContactCertificate {
  CertificateMethod method = CertificateMethod::skipped;
  double independent_gap = 0.0;  ///< signed, negative in penetration [m]
  double disagreement = 0.0;     ///< |gap_msms − independent_gap| [m]
  double tolerance = 0.0;        ///< the certificate's error bound [m]
  std::string skipped_reason;    ///< set when method == skipped
  bool checked() const { return method != CertificateMethod::skipped; }
  bool above_tolerance() const { return checked() && !(disagreement <= tolerance); }
};

/// Certify one MS-MS contact. `state` is the committed state (its increments are
/// used as well, so any state works). Ring points of the multi-point MS-MS (report.point
/// > 0) are skipped: their gap is at a fixed ζ_A, not the pair's closest approach. Never throws for
/// a valid report; a report naming elements outside the model throws std::invalid_argument.
ContactCertificate certify_msms_contact(const Model& model, const ModelState& state,
                                        const ContactReport& report,
                                        const CertificateSettings& settings = {});

/// Tessellation error bound δ (7.10) of one element's surface with end rotations
/// R1, R2 for n_θ × n_ζ cells [m].
double tessellation_error_bound(const SuperellipseSection& section, const Mat3& r1, const Mat3& r2,
                                int theta_points, int zeta_points);

}  // namespace bc
