#include "formulations/search/contact_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <ccd/ccd.h>
#include <ccd/vec3.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/detail/convexity_based_algorithm/gjk_libccd.h>
#include <fcl/narrowphase/distance.h>

#include "formulations/msms/beam_surface.hpp"
#include "formulations/msms/msms_contact.hpp"
#include "formulations/search/convex_distance.hpp"

namespace bc {
namespace {

struct ElementGeometry {
  BeamSurface surface;
  bool straight = false;  ///< an exact section prism
  double length = 0.0;
};

ElementGeometry element_geometry(const Model& model, const ModelState& state, int beam,
                                 int element_in_beam, double straight_tolerance,
                                 MsmsSurface surface) {
  if (beam < 0 || beam >= static_cast<int>(model.beams.size()) || element_in_beam < 0 ||
      element_in_beam >= static_cast<int>(model.beams[beam].elements.size())) {
    throw std::invalid_argument("certify_msms_contact: no element " +
                                std::to_string(element_in_beam) + " in beam " +
                                std::to_string(beam));
  }
  const int element = model.beams[beam].elements[element_in_beam];
  ElementGeometry geometry{BeamSurface(element_surface_nodes(model, state, element, surface))};
  const Vec3 start = geometry.surface.axis_point(-1.0);
  const Vec3 end = geometry.surface.axis_point(1.0);
  geometry.length = (end - start).norm();
  bool on_chord = geometry.length > 0.0;
  const Element& e = model.elements[element];
  if (on_chord && e.type == ElementType::quadratic && e.nodes[2] >= 0) {
    const Vec3 middle = state.position(e.nodes[2]);
    const Vec3 axis = (end - start) / geometry.length;
    const Vec3 offset = middle - start;
    on_chord = (offset - offset.dot(axis) * axis).norm() <= straight_tolerance * geometry.length;
  }
  const double rotation_difference =
      (geometry.surface.rotation(1) - geometry.surface.rotation(0)).norm();
  // The Hermite axis (3.13) is straight only if the directors lie along the chord too.
  const bool axis_on_chord =
      surface == MsmsSurface::chord ||
      (on_chord && (geometry.surface.rotation(0).col(2) - (end - start) / geometry.length).norm() <=
                       straight_tolerance);
  geometry.straight = on_chord && axis_on_chord && rotation_difference <= straight_tolerance;
  return geometry;
}

struct VertexSet {
  std::vector<Vec3> points;
};

Vec3 vertex_support(const VertexSet& set, const Vec3& direction) {
  const Vec3* best = &set.points.front();
  double best_value = best->dot(direction);
  for (const Vec3& point : set.points) {
    const double value = point.dot(direction);
    if (value > best_value) {
      best_value = value;
      best = &point;
    }
  }
  return *best;
}

void vertex_support_for_ccd(const void* obj, const ccd_vec3_t* direction, ccd_vec3_t* support) {
  const Vec3 point = vertex_support(*static_cast<const VertexSet*>(obj),
                                    Vec3(direction->v[0], direction->v[1], direction->v[2]));
  ccdVec3Set(support, point.x(), point.y(), point.z());
}

void prism_support_for_ccd(const void* obj, const ccd_vec3_t* direction, ccd_vec3_t* support) {
  const Vec3 point = prism_support(*static_cast<const PrismGeometry*>(obj),
                                   Vec3(direction->v[0], direction->v[1], direction->v[2]));
  ccdVec3Set(support, point.x(), point.y(), point.z());
}

struct SignedGap {
  bool ok = false;
  bool separated = false;
  double value = 0.0;    ///< signed gap [m]
  double bracket = 0.0;  ///< separated: GJK upper bound − certified lower bound [m]
};

// Signed distance of two convex bodies, (7.12): for every unit v,
//   f(v) = v·(s_B(−v) − s_A(v)) = −h_A(v) − h_B(−v) ≤ signed distance,
// with equality at the maximizing v, for separated and overlapping bodies alike.
// Separated (FCL's GJKDistance, which never enters EPA): the distance, bracketed by
// the best f. Overlapping: −depth = max f, by ascent on the sphere from `starts`
// (the gradient of f is the tangential part of w = s_B(−v) − s_A(v)); the result is
// a certified lower bound of the signed gap, the gap itself at the maximum.
template <typename SupportA, typename SupportB>
SignedGap signed_gap(void* body_a, ccd_support_fn ccd_a, void* body_b, ccd_support_fn ccd_b,
                     const SupportA& support_a, const SupportB& support_b, std::vector<Vec3> starts,
                     double tolerance) {
  constexpr unsigned int kMaxGjkIterations = 1000;
  constexpr int kMaxIterations = 200;
  constexpr int kMaxHalvings = 40;
  SignedGap result;
  double distance = 0.0;
  fcl::Vector3d point_a = fcl::Vector3d::Zero();
  fcl::Vector3d point_b = fcl::Vector3d::Zero();
  result.separated = fcl::detail::GJKDistance<double>(
      body_a, ccd_a, body_b, ccd_b, kMaxGjkIterations, tolerance, &distance, &point_a, &point_b);
  if (result.separated) {
    if (!std::isfinite(distance) || !(distance >= 0.0)) return result;
    const Vec3 gap = point_b - point_a;
    if (gap.norm() > 0.0) starts.insert(starts.begin(), gap.normalized());
  }
  const auto f = [&](const Vec3& v, Vec3& w) {
    w = support_b(-v) - support_a(v);
    return v.dot(w);
  };
  // Ascent from every start (f may have several local maxima on the sphere); the
  // step adapts: doubled after a success, halved until f grows, the turn ≤ 0.5 rad.
  double best = -std::numeric_limits<double>::infinity();
  for (const Vec3& start : starts) {
    Vec3 v = start;
    Vec3 w;
    double value = f(v, w);
    double step = std::numeric_limits<double>::infinity();
    for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
      const Vec3 tangential = w - w.dot(v) * v;
      const double slope = tangential.norm();
      if (!(slope > 1e-15 * std::max(1.0, w.norm()))) break;
      step = std::min(step, 0.5 / slope);
      bool improved = false;
      for (int halving = 0; halving < kMaxHalvings && !improved; ++halving) {
        const Vec3 trial = (v + step * tangential).normalized();
        Vec3 trial_w;
        const double trial_value = f(trial, trial_w);
        if (trial_value > value) {
          v = trial;
          w = trial_w;
          value = trial_value;
          improved = true;
        } else {
          step *= 0.5;
        }
      }
      if (!improved) break;
      step *= 2.0;
    }
    best = std::max(best, value);
  }
  if (result.separated) {
    result.value = distance;
    result.bracket = std::isfinite(best) ? std::max(0.0, distance - best) : 0.0;
    result.ok = true;
    return result;
  }
  result.ok = std::isfinite(best);
  result.value = std::min(best, 0.0);
  return result;
}

// Vertices Γ(ζ_j, θ_i), ζ_j = −1 + 2j/n_ζ (j = 0..n_ζ), θ_i = 2πi/n_θ, row-major in j.
VertexSet tessellate(const BeamSurface& surface, int theta_points, int zeta_points) {
  VertexSet set;
  set.points.reserve(static_cast<std::size_t>((zeta_points + 1) * theta_points));
  for (int j = 0; j <= zeta_points; ++j) {
    const double zeta = -1.0 + 2.0 * j / zeta_points;
    for (int i = 0; i < theta_points; ++i) {
      set.points.push_back(surface.position(zeta, 2.0 * std::numbers::pi * i / theta_points));
    }
  }
  return set;
}

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> mesh_model(const VertexSet& set, int theta_points,
                                                        int zeta_points) {
  std::vector<fcl::Vector3d> points(set.points.begin(), set.points.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(static_cast<std::size_t>(2 * theta_points * zeta_points));
  for (int j = 0; j < zeta_points; ++j) {
    for (int i = 0; i < theta_points; ++i) {
      const int next = (i + 1) % theta_points;
      const auto index = [&](int jj, int ii) {
        return static_cast<std::size_t>(jj * theta_points + ii);
      };
      triangles.emplace_back(index(j, i), index(j, next), index(j + 1, next));
      triangles.emplace_back(index(j, i), index(j + 1, next), index(j + 1, i));
    }
  }
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel();
  model->addSubModel(points, triangles);
  model->endModel();
  return model;
}

double mesh_distance(const VertexSet& a, const VertexSet& b, int theta_points, int zeta_points) {
  const fcl::CollisionObjectd object_a(mesh_model(a, theta_points, zeta_points));
  const fcl::CollisionObjectd object_b(mesh_model(b, theta_points, zeta_points));
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(&object_a, &object_b, request, result);
  return result.min_distance;
}

// Hausdorff distance of hull(element body) and the body, (7.11): ½ ‖R2 − R1‖ max|c|.
double hull_excess(const BeamSurface& surface) {
  return 0.5 * (surface.rotation(1) - surface.rotation(0)).norm() *
         surface.section().bounding_radius();
}

}  // namespace

std::string_view to_string(CertificateMethod method) {
  switch (method) {
    case CertificateMethod::skipped: return "skipped";
    case CertificateMethod::prism_gjk: return "prism_gjk";
    case CertificateMethod::tessellation_bvh: return "tessellation_bvh";
    case CertificateMethod::tessellation_hull: return "tessellation_hull";
  }
  return "unknown";
}

double tessellation_error_bound(const SuperellipseSection& section, const Mat3& r1, const Mat3& r2,
                                int theta_points, int zeta_points) {
  // max |c'| and |c''| sampled 16 times per cell, with a 25 % margin.
  constexpr int kSamplesPerCell = 16;
  double c1_max = 0.0;
  double c2_max = 0.0;
  const int samples = kSamplesPerCell * theta_points;
  for (int k = 0; k < samples; ++k) {
    const SectionPoint point = section.point(2.0 * std::numbers::pi * k / samples);
    c1_max = std::max(c1_max, point.c1.norm());
    c2_max = std::max(c2_max, point.c2.norm());
  }
  const double mixed = 1.25 * 0.5 * (r2 - r1).norm() * c1_max;  // |Γ,ζθ| ≤ ½‖R2 − R1‖ |c'|
  const double around = 1.25 * c2_max;  // |Γ,θθ| ≤ ‖Q(ζ)‖ |c''| ≤ |c''|
  const double d_zeta = 2.0 / zeta_points;
  const double d_theta = 2.0 * std::numbers::pi / theta_points;
  return (around * d_theta * d_theta + 2.0 * mixed * d_zeta * d_theta) / 8.0;
}

ContactCertificate certify_msms_contact(const Model& model, const ModelState& state,
                                        const ContactReport& report,
                                        const CertificateSettings& settings) {
  if (report.point > 0) {
    // A ring point of the multi-point MS-MS (5.12): its gap is that of A's section at a
    // fixed ζ_A, not the pair's closest approach, which is what this certificate computes.
    ContactCertificate skipped;
    skipped.skipped_reason =
        "ring point (its gap is at a fixed zeta_A, docs/formulation.md (5.12))";
    return skipped;
  }
  const ElementGeometry a = element_geometry(model, state, report.beam_a, report.element_a,
                                             settings.straight_tolerance, settings.surface);
  const ElementGeometry b = element_geometry(model, state, report.beam_b, report.element_b,
                                             settings.straight_tolerance, settings.surface);
  ContactCertificate certificate;
  const auto skip = [&](std::string reason) {
    certificate.method = CertificateMethod::skipped;
    certificate.skipped_reason = std::move(reason);
    return certificate;
  };
  if (!std::isfinite(report.gap)) return skip("non-finite MS-MS gap");
  if (std::abs(report.zeta_a) > 1.0 || std::abs(report.zeta_b) > 1.0) {
    return skip("contact point beyond an element end (possible-neighbour band)");
  }
  if (!(a.length > 0.0) || !(b.length > 0.0)) return skip("degenerate element chord");

  const double radius =
      std::max(a.surface.section().bounding_radius(), b.surface.section().bounding_radius());
  const double slack = settings.solver_slack * radius;
  const Vec3 axis_a = (a.surface.axis_point(1.0) - a.surface.axis_point(-1.0)) / a.length;
  const Vec3 axis_b = (b.surface.axis_point(1.0) - b.surface.axis_point(-1.0)) / b.length;
  std::vector<Vec3> starts;
  const Vec3 offset = report.point_b - report.point_a;
  if (offset.norm() > 0.0) starts.push_back(offset.normalized());
  const Vec3 cross = axis_a.cross(axis_b);
  if (cross.norm() > 0.0) starts.push_back(cross.normalized());
  const Vec3 centres = b.surface.axis_point(report.zeta_b) - a.surface.axis_point(report.zeta_a);
  const Vec3 across = centres - centres.dot(axis_a) * axis_a;
  if (across.norm() > 0.0) starts.push_back(across.normalized());
  const auto finish = [&](CertificateMethod method, double gap, double tolerance) {
    if (!std::isfinite(gap) || !std::isfinite(tolerance)) {
      return skip("non-finite independent gap");
    }
    certificate.method = method;
    certificate.independent_gap = gap;
    certificate.disagreement = std::abs(report.gap - gap);
    certificate.tolerance = tolerance;
    return certificate;
  };

  if (a.straight && b.straight) {
    const auto prism = [](const ElementGeometry& g) {
      const SuperellipseSection& section = g.surface.section();
      return PrismGeometry{g.surface.axis_point(-1.0),
                           g.surface.axis_point(1.0),
                           g.surface.rotation(0),
                           section.a(),
                           section.b(),
                           section.n()};
    };
    PrismGeometry prism_a = prism(a);
    PrismGeometry prism_b = prism(b);
    const SignedGap gap = signed_gap(
        &prism_a, &prism_support_for_ccd, &prism_b, &prism_support_for_ccd,
        [&](const Vec3& v) { return prism_support(prism_a, v); },
        [&](const Vec3& v) { return prism_support(prism_b, v); }, starts, 1e-12 * radius);
    if (!gap.ok) return skip("GJK / support ascent did not converge on the prisms");
    return finish(CertificateMethod::prism_gjk, gap.value, slack + gap.bracket);
  }

  const int theta_points = std::max(8, settings.theta_points);
  const int zeta_points = std::max(1, settings.zeta_points);
  VertexSet vertices_a = tessellate(a.surface, theta_points, zeta_points);
  VertexSet vertices_b = tessellate(b.surface, theta_points, zeta_points);
  const double delta = tessellation_error_bound(a.surface.section(), a.surface.rotation(0),
                                                a.surface.rotation(1), theta_points, zeta_points) +
                       tessellation_error_bound(b.surface.section(), b.surface.rotation(0),
                                                b.surface.rotation(1), theta_points, zeta_points);
  const SignedGap hull = signed_gap(
      &vertices_a, &vertex_support_for_ccd, &vertices_b, &vertex_support_for_ccd,
      [&](const Vec3& v) { return vertex_support(vertices_a, v); },
      [&](const Vec3& v) { return vertex_support(vertices_b, v); }, starts, 1e-12 * radius);
  if (!hull.ok) return skip("GJK / support ascent did not converge on the tessellation hulls");
  if (hull.separated) {
    const double surface_distance =
        mesh_distance(vertices_a, vertices_b, theta_points, zeta_points);
    if (surface_distance > 0.0) {
      return finish(CertificateMethod::tessellation_bvh, surface_distance, delta + slack);
    }
  }
  return finish(CertificateMethod::tessellation_hull, hull.value,
                delta + hull_excess(a.surface) + hull_excess(b.surface) + slack + hull.bracket);
}

}  // namespace bc
