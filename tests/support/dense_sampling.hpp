// Brute-force distance between two section prisms (formulations/search/convex_distance.hpp)
// by dense sampling: a test oracle for the GJK distance and the local problems,
// not part of the program.
//
// Dense sampling (the brute-force cross-check, (7.7)): sample lateral surface and both
// caps of each prism on a grid, take the closest pair of samples; optionally
// zoom in around the best pair. Sampled points lie on the bodies, so the sampled
// distance is never below the exact one, and exceeds it by at most the sum of the
// two covering radii of the (first, global) grid.
//
#pragma once

#include "formulations/search/convex_distance.hpp"

namespace bc::test_support {

struct SampledDistanceResult {
  double distance = 0.0;         ///< after the zoom-in refinements [m]
  double coarse_distance = 0.0;  ///< of the global grid [m]
  double covering_radius_a =
      0.0;  ///< every point of A's surface is this close to a global sample [m]
  double covering_radius_b = 0.0;
  Vec3 point_a = Vec3::Zero();
  Vec3 point_b = Vec3::Zero();
};

/// Brute-force distance between the surfaces (lateral surface and both end caps)
/// of two section prisms; meaningful for separated prisms.
/// @param samples      samples around the section; axial and radial counts follow
///                     from the same spacing. Cost ~ (samples² · length / perimeter)².
/// @param refinements  zoom-in passes on a grid of ±2 cells around the best pair
///                     (each with the same sample counts); 0 for none
SampledDistanceResult dense_sampled_distance(const PrismGeometry& a, const PrismGeometry& b,
                                             int samples, int refinements = 0);

}  // namespace bc::test_support
