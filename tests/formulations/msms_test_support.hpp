// Test support shared by the MS-MS kernel tests: straight undeformed element surfaces.
#pragma once

#include "beams/rotation.hpp"
#include "beams/superellipse_section.hpp"
#include "formulations/msms/beam_surface.hpp"

namespace bc {

/// Straight undeformed element from p1 to p2; section e1 along `e1_hint` (made
/// perpendicular to the axis), then turned by `twist` about the axis.
inline ElementSurfaceNodes straight_element(const Vec3& p1, const Vec3& p2, const Vec3& e1_hint,
                                            double twist, const SuperellipseSection& section) {
  const Vec3 e3 = (p2 - p1).normalized();
  const Vec3 e1 = (e1_hint - e1_hint.dot(e3) * e3).normalized();
  Mat3 frame;
  frame.col(0) = e1;
  frame.col(1) = e3.cross(e1);
  frame.col(2) = e3;
  frame = rotation_about_axis(e3, twist) * frame;
  ElementSurfaceNodes nodes;
  nodes.position = {p1, p2};
  nodes.rotation_converged = {frame, frame};
  nodes.alpha = {Vec3::Zero(), Vec3::Zero()};
  nodes.section = &section;
  return nodes;
}

}  // namespace bc
