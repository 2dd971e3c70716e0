// The element pair shared by every contact-kernel micro-benchmark
// (contact_kernels_benchmark.cpp): A along x, deformed, elliptic 0.2 × 0.1 (n = 2); B
// crossing above it at `angle` (1.2 rad unless stated), superelliptic 0.15 × 0.1
// (n = 2.5), deformed; at 1.2 rad their surfaces overlap by about 15 mm (axis distance
// 0.185 against b_A + b_B = 0.2).
//
// Two views of the same pair: the end nodes of the two surfaces (ElementSurfaceNodes, for
// MS-MS and node-to-surface) and a two-element Model, one linear element per beam, whose
// reference (= converged = current) node positions are those end nodes (element 0 = A,
// element 1 = B, for the centerline formulations: point-to-point, line-to-line and
// all-angle, which see the sections through their equivalent radius, the smaller
// semi-axis 0.1 m by default, so the centerlines come ~20 mm too close).
#pragma once

#include <cmath>

#include "beams/model.hpp"
#include "beams/model_state.hpp"
#include "beams/rotation.hpp"
#include "beams/superellipse_section.hpp"
#include "formulations/msms/beam_surface.hpp"
#include "formulations/search/broad_phase.hpp"
#include "formulations/search/centerline.hpp"

namespace bc {

struct BenchmarkPair {
  SuperellipseSection section_a{0.2, 0.1, 2.0};
  SuperellipseSection section_b{0.15, 0.1, 2.5};
  ElementSurfaceNodes a, b;
  Model model;
  ModelState state;
  CandidatePair candidate{0, 1};

  explicit BenchmarkPair(double angle = 1.2) {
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

    model.materials.push_back(Material{"steel", 2.0e11, 0.3});
    model.sections.push_back(NamedSection{"a", section_a});
    model.sections.push_back(NamedSection{"b", section_b});
    add_straight_beam(model, "a", a.position[0], a.position[1], 1, ElementType::linear, 0, 0,
                      Vec3::UnitZ());
    add_straight_beam(model, "b", b.position[0], b.position[1], 1, ElementType::linear, 1, 0,
                      Vec3::UnitZ());
    state = initial_state(model);
  }
  // Not copyable: the nodes point at the sections above.
  BenchmarkPair(const BenchmarkPair&) = delete;
  BenchmarkPair& operator=(const BenchmarkPair&) = delete;

  Centerline<2> centerline_a() const { return element_centerline<2>(model, state, 0); }
  Centerline<2> centerline_b() const { return element_centerline<2>(model, state, 1); }
};

}  // namespace bc
