#include "formulations/search/crossing_guard.hpp"

#include <algorithm>
#include <cmath>

namespace bc {
namespace {

constexpr int kNewtonSteps = 8;
constexpr double kNoSide = 1e-9;

double clamp_unit(double x) { return std::clamp(x, -1.0, 1.0); }

}  // namespace

template <int NA, int NB>
CenterlineSeparation centerline_separation(const Centerline<NA>& a, const Centerline<NB>& b) {
  const Eigen::Vector2d start =
      chord_closest_parameters(a.nodes[0], a.nodes[1], b.nodes[0], b.nodes[1]);
  double s = start[0], t = start[1];
  if constexpr (NA == 3 || NB == 3) {
    // Projected Newton on f(s, t) = ½ |x_A(s) − x_B(t)|² over the box [−1, 1]²: a
    // variable on a bound whose gradient points outwards stays there.
    for (int step = 0; step < kNewtonSteps; ++step) {
      const CenterlinePoint<NA> pa = a.evaluate(s);
      const CenterlinePoint<NB> pb = b.evaluate(t);
      const Vec3 d = pa.position - pb.position;
      const double gs = d.dot(pa.tangent), gt = -d.dot(pb.tangent);
      const double hss = pa.tangent.squaredNorm() + d.dot(pa.curvature);
      const double htt = pb.tangent.squaredNorm() - d.dot(pb.curvature);
      const double hst = -pa.tangent.dot(pb.tangent);
      const bool fix_s = (s <= -1.0 && gs > 0.0) || (s >= 1.0 && gs < 0.0);
      const bool fix_t = (t <= -1.0 && gt > 0.0) || (t >= 1.0 && gt < 0.0);
      double ds = 0.0, dt = 0.0;
      if (fix_s && fix_t) break;
      if (fix_s || fix_t) {
        const double h = fix_s ? htt : hss;
        const double g = fix_s ? gt : gs;
        if (!(h > 0.0)) break;
        (fix_s ? dt : ds) = -g / h;
      } else {
        const double det = hss * htt - hst * hst;
        // Singular or indefinite: parallel or near-degenerate curves keep the iterate.
        if (!(hss > 0.0) || !(det > 1e-12 * hss * htt)) break;
        ds = -(htt * gs - hst * gt) / det;
        dt = -(hss * gt - hst * gs) / det;
      }
      const double s_new = clamp_unit(s + ds), t_new = clamp_unit(t + dt);
      const double moved = std::max(std::abs(s_new - s), std::abs(t_new - t));
      s = s_new;
      t = t_new;
      if (!(moved > 1e-12)) break;
    }
  }
  CenterlineSeparation separation;
  separation.s = s;
  separation.t = t;
  separation.vector = a.position(s) - b.position(t);
  return separation;
}

template CenterlineSeparation centerline_separation<2, 2>(const Centerline<2>&,
                                                          const Centerline<2>&);
template CenterlineSeparation centerline_separation<2, 3>(const Centerline<2>&,
                                                          const Centerline<3>&);
template CenterlineSeparation centerline_separation<3, 2>(const Centerline<3>&,
                                                          const Centerline<2>&);
template CenterlineSeparation centerline_separation<3, 3>(const Centerline<3>&,
                                                          const Centerline<3>&);

CenterlineSeparation element_separation(const Model& model, const ModelState& state, int element_a,
                                        int element_b, Configuration configuration, bool chords) {
  if (chords) {
    return centerline_separation(element_centerline<2>(model, state, element_a, configuration),
                                 element_centerline<2>(model, state, element_b, configuration));
  }
  return with_node_counts(
      model.elements[element_a].type, model.elements[element_b].type, [&](auto na, auto nb) {
        return centerline_separation(
            element_centerline<decltype(na)::value>(model, state, element_a, configuration),
            element_centerline<decltype(nb)::value>(model, state, element_b, configuration));
      });
}

CrossingTest centerline_crossing(const Vec3& before, const Vec3& now, double reach) {
  CrossingTest test;
  const Vec3 change = now - before;
  const double length2 = change.squaredNorm();
  const double tau = length2 > 0.0 ? std::clamp(-before.dot(change) / length2, 0.0, 1.0) : 0.0;
  test.closest = (before + tau * change).norm();
  // Below 10⁻⁹ of the contact distance the centerlines intersect to round-off: no side.
  test.crossed = before.norm() > kNoSide * reach && before.dot(now) < 0.0 && test.closest < reach;
  return test;
}

bool at_beam_end(const Model& model, int element, double xi) {
  const Element& e = model.elements[element];
  const int last = static_cast<int>(model.beams[e.beam].elements.size()) - 1;
  return (xi <= -1.0 && e.index_in_beam == 0) || (xi >= 1.0 && e.index_in_beam == last);
}

bool crossing_testable(const Model& model, int element_a, int element_b,
                       const CenterlineSeparation& before, const CenterlineSeparation& now) {
  const auto inside = [](const CenterlineSeparation& d) {
    return std::abs(d.s) < 1.0 && std::abs(d.t) < 1.0;
  };
  return !at_beam_end(model, element_a, before.s) && !at_beam_end(model, element_a, now.s) &&
         !at_beam_end(model, element_b, before.t) && !at_beam_end(model, element_b, now.t) &&
         (inside(before) || inside(now));
}

}  // namespace bc
