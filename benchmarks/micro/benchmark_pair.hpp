// The element pair shared by the contact-kernel micro-benchmarks (msms_benchmark.cpp,
// nts_benchmark.cpp): A along x, deformed, elliptic 0.2 × 0.1 (n = 2); B crossing above
// it at 1.2 rad, superelliptic 0.15 × 0.1 (n = 2.5), deformed; their surfaces overlap
// by about 15 mm (axis distance 0.185 against b_A + b_B = 0.2).
#pragma once

#include <cmath>

#include "beams/rotation.hpp"
#include "beams/superellipse_section.hpp"
#include "formulations/msms/beam_surface.hpp"

namespace bc {

struct BenchmarkPair {
  SuperellipseSection section_a{0.2, 0.1, 2.0};
  SuperellipseSection section_b{0.15, 0.1, 2.5};
  ElementSurfaceNodes a, b;

  BenchmarkPair() {
    const double angle = 1.2;
    const Vec3 tb(std::cos(angle), std::sin(angle), 0.0);
    const Vec3 top(0.0, 0.0, 0.185);
    Mat3 frame_a;
    frame_a << Vec3::UnitY(), Vec3::UnitZ(), Vec3::UnitX();
    Mat3 frame_b;
    frame_b << Vec3::UnitZ().cross(tb), Vec3::UnitZ(), tb;
    a.position = {Vec3(-1.1, 0.0, 0.0), Vec3(0.9, 0.0, 0.01)};
    a.rotation_converged = {frame_a, rotation_about_axis(Vec3::UnitX(), 0.05) * frame_a};
    a.alpha = {Vec3(0.01, -0.02, 0.015), Vec3(-0.01, 0.02, 0.0)};
    a.section = &section_a;
    b.position = {top - 0.8 * tb, top + 1.2 * tb};
    b.rotation_converged = {frame_b, rotation_about_axis(tb, -0.04) * frame_b};
    b.alpha = {Vec3(0.0, 0.01, -0.02), Vec3(0.02, 0.0, 0.01)};
    b.section = &section_b;
  }
  // Not copyable: the nodes point at the sections above.
  BenchmarkPair(const BenchmarkPair&) = delete;
  BenchmarkPair& operator=(const BenchmarkPair&) = delete;
};

}  // namespace bc
